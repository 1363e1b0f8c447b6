"""Interactive maps (folium / Leaflet) of planned and simulated jumps, usable without a network.

:func:`plan_map` draws :class:`paratrooper.io.geo.MapFeature` objects, one
layer per kind (track, green light, CARP, target, exits, landings, footprint
ellipses, drop zone, wind; a guided canopy's opening, track and reachable
area), on an OpenStreetMap background, in the styles of
:data:`paratrooper.io.geo.STYLE` (the KML's too). The HTML file carries
Leaflet itself: its script and style sheet, vendored with this package as
data (``paratrooper/plotting/leaflet``, Leaflet 1.9.4 under its BSD 2-Clause
licence), are written into the page, and the layers use only Leaflet's own
vector shapes. So a browser without a network still draws every layer, on a
plain background where the tiles would be; only the tiles need the network.

Anywhere on Earth: every longitude is drawn within 180° of the map's centre
(:func:`paratrooper.io.geo.unwrapped`), so that a drop across the 180°
meridian is framed, and its lines drawn, the short way round.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from paratrooper.io.files import Target
from paratrooper.io.geo import MapFeature, style, unwrapped

#: The Leaflet release vendored in ``paratrooper/plotting/leaflet``.
LEAFLET_VERSION = "1.9.4"
#: The plain background shown where tiles do not load.
BACKGROUND = "#eef0e8"


def plan_map(features: Sequence[MapFeature], title: str = "paratrooper") -> Any:
    """A :class:`folium.Map` with one layer per kind of feature, fitted to them all.

    Parameters
    ----------
    features : sequence of MapFeature
        What to draw (:meth:`paratrooper.planning.plan.DropPlan.features`,
        :func:`paratrooper.io.geo.jump_features`, ...).
    title : str
        A title shown in a box at the top of the map.

    Returns
    -------
    folium.Map
        The map; :func:`write_map` writes it as a self-contained page.
    """
    import folium

    fmap = folium.Map(tiles=None, control_scale=True, prefer_canvas=False)
    # folium links Leaflet, jQuery, Bootstrap and Font Awesome from CDNs; the
    # layers need only Leaflet, which map_html writes into the page instead
    fmap.default_js = []
    fmap.default_css = []
    # and it inlines Bootstrap's glyphicon rules, whose font a browser fetches from a CDN for a glyphicon marker;
    # the layers draw none (circle markers, lines, polygons): the page names no host but the tiles'
    fmap.glyphicons_css = ""
    folium.TileLayer("OpenStreetMap", name="OpenStreetMap (needs a network)").add_to(fmap)
    groups: dict[str, Any] = {}
    lats: list[float] = []
    lons: list[float] = []
    centre = map_centre(features)
    for f in features:
        look = style(f.kind)
        group = groups.get(f.kind)
        if group is None:
            group = groups[f.kind] = folium.FeatureGroup(name=look.title)
            group.add_to(fmap)
        tip = _tooltip(f)
        lon = [float(v) for v in unwrapped(f.lon, centre)]
        positions = list(zip(f.lat, lon, strict=True))
        if f.kind != "track":  # the track runs kilometres past the drop; the view is fitted to the rest
            lats.extend(f.lat)
            lons.extend(lon)
        colour, weight = look.colour, look.weight
        if f.geometry == "Point":
            radius = 7 if f.kind in ("carp", "target", "opening") else 4
            folium.CircleMarker(
                positions[0], radius=radius, color=colour, weight=weight, fill=True, fill_opacity=0.8, tooltip=tip
            ).add_to(group)
        elif f.geometry == "LineString":
            folium.PolyLine(positions, color=colour, weight=weight, tooltip=tip).add_to(group)
            if f.kind == "wind":
                folium.Polygon(arrow_head(positions), color=colour, weight=1, fill=True, fill_opacity=1.0).add_to(group)
        else:
            opacity = 0.05 if f.kind in ("ellipse", "separation") else 0.15
            folium.Polygon(positions, color=colour, weight=weight, fill=True, fill_opacity=opacity, tooltip=tip).add_to(
                group
            )
    if lats:
        fmap.fit_bounds(bounds(lats, lons), padding=(20, 20))
    folium.LayerControl(collapsed=False).add_to(fmap)
    fmap.get_root().html.add_child(folium.Element(_title_box(title)))  # type: ignore[attr-defined]
    return fmap


def map_centre(features: Sequence[MapFeature]) -> float:
    """The longitude the map is drawn about [degrees]: the first point that is not the aircraft's track.

    Every feature of a drop lies within a few tens of kilometres of it, so
    that each longitude moved within 180° of it keeps the features together.
    """
    for f in features:
        if f.kind != "track" and f.lon:
            return float(f.lon[0])
    return float(features[0].lon[0]) if features and features[0].lon else 0.0


def bounds(lats: Sequence[float], lons: Sequence[float]) -> list[list[float]]:
    """``[[south, west], [north, east]]`` [degrees] of points whose longitudes are already unwrapped."""
    return [[min(lats), min(lons)], [max(lats), max(lons)]]


def write_map(features: Sequence[MapFeature], path: str | Path | Target, title: str = "paratrooper") -> None:
    """Write :func:`plan_map` as one HTML file that works without a network (tiles aside), atomically."""
    from paratrooper.io.files import atomic_write

    text = map_html(plan_map(features, title))
    atomic_write(path, lambda f: f.write(text))


def map_html(fmap: Any) -> str:
    """The map as a self-contained page: Leaflet inlined, no other script or style sheet loaded."""
    import folium

    script, css = leaflet_sources()
    head = f"<style>{css}\n.leaflet-container {{ background: {BACKGROUND}; }}</style>\n<script>{script}</script>"
    fmap.get_root().header.add_child(folium.Element(head), name="leaflet_inline", index=0)
    return fmap.get_root().render()


def leaflet_sources() -> tuple[str, str]:
    """Leaflet's script and style sheet (the vendored copy), with the style sheet's images as data URIs."""
    import base64
    import importlib.resources

    root = importlib.resources.files("paratrooper.plotting") / "leaflet"
    script = (root / "leaflet.js").read_text(encoding="utf-8")
    css = (root / "leaflet.css").read_text(encoding="utf-8")
    for image in (root / "images").iterdir():
        if image.name.endswith(".png"):
            data = base64.b64encode(image.read_bytes()).decode("ascii")
            css = css.replace(f"images/{image.name}", f"data:image/png;base64,{data}")
    # a closing tag inside the script would end the inline <script> element early
    return script.replace("</script", "<\\/script"), css


def _tooltip(f: MapFeature) -> str:
    rows = [f"<b>{html.escape(f.name)}</b>"]
    for key, value in f.properties.items():
        if value is None:
            continue
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        rows.append(f"{html.escape(key.replace('_', ' '))}: {html.escape(text)}")
    return "<br>".join(rows)


def arrow_head(positions: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """A small triangle at the end of a line, pointing along its last segment (``(lat, lon)`` [degrees], locally flat).

    The longitudes must be unwrapped (no jump of 360° between the last two
    points): the head then points the way the line goes, the way the wind blows.
    """
    (la0, lo0), (la1, lo1) = positions[-2], positions[-1]
    k = math.cos(math.radians(la1))
    dx, dy = (lo1 - lo0) * k, la1 - la0
    length = math.hypot(dx, dy) or 1.0
    ux, uy = dx / length, dy / length
    size = 0.25 * length
    back = (la1 - size * uy, lo1 - size * ux / k)
    left = (back[0] + 0.5 * size * ux, back[1] - 0.5 * size * uy / k)
    right = (back[0] - 0.5 * size * ux, back[1] + 0.5 * size * uy / k)
    return [(la1, lo1), left, right]


def _title_box(title: str) -> str:
    return (
        '<div style="position: fixed; top: 10px; left: 60px; z-index: 1000; background: white; '
        'padding: 4px 10px; border: 1px solid #888; font: 14px sans-serif;">'
        f"{html.escape(title)}</div>"
    )
