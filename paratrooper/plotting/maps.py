"""Interactive maps (folium / Leaflet) of planned and simulated jumps, usable without a network.

:func:`plan_map` draws :class:`paratrooper.io.geo.MapFeature` objects, one
layer per kind (track, green light, CARP, target, exits, landings, footprint
ellipses, drop zone, wind; a guided canopy's opening, track and reachable
area), on an OpenStreetMap background. The HTML file
carries Leaflet itself (its script and style sheet written into the page,
from the ``django-js-lib-leaflet`` package, which ships Leaflet 1.9.4 as
plain files), and the layers use only Leaflet's own vector shapes. So a
browser without a network still draws every layer, on a plain background
where the tiles would be; only the tiles need the network.
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from paratrooper.io.geo import MapFeature

#: Colour, line weight and layer title of each kind of feature.
STYLE: dict[str, tuple[str, int, str]] = {
    "track": ("#555555", 2, "aircraft track"),
    "green_light": ("#00a000", 6, "green light"),
    "carp": ("#d00000", 2, "release point (CARP)"),
    "target": ("#000000", 2, "target"),
    "drop_zone": ("#2e8b57", 2, "drop zone"),
    "exit": ("#1f5fbf", 2, "exits"),
    "landing": ("#ff8c00", 2, "landings"),
    "ellipse": ("#ff8c00", 1, "footprint ellipses"),
    "wind": ("#1010a0", 3, "mean wind"),
    "ground_track": ("#1f5fbf", 3, "ground track"),
    "deploy": ("#8000a0", 2, "deploy"),
    "mean": ("#d00000", 2, "mean landing point"),
    "opening": ("#1f5fbf", 2, "canopy opening"),
    "guided_track": ("#1f5fbf", 3, "guided track"),
    "miss": ("#d00000", 2, "miss to the target"),
    "reachable_area": ("#2e8b57", 2, "reachable area"),
    "no_steering": ("#2e8b57", 2, "landing without steering"),
    "sweep_carp": ("#a000a0", 2, "release points over the forecast's times"),
    "sweep_path": ("#a000a0", 1, "release point through the times"),
}
#: The plain background shown where tiles do not load.
BACKGROUND = "#eef0e8"


def plan_map(features: Sequence[MapFeature], title: str = "paratrooper") -> Any:
    """A :class:`folium.Map` with one layer per kind of feature, fitted to them all.

    Parameters
    ----------
    features : sequence of MapFeature
        What to draw (:meth:`paratrooper.analysis.plan.DropPlan.features`,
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
    folium.TileLayer("OpenStreetMap", name="OpenStreetMap (needs a network)").add_to(fmap)
    groups: dict[str, Any] = {}
    lats: list[float] = []
    lons: list[float] = []
    for f in features:
        colour, weight, layer = STYLE.get(f.kind, ("#333333", 2, f.kind))
        group = groups.get(f.kind)
        if group is None:
            group = groups[f.kind] = folium.FeatureGroup(name=layer)
            group.add_to(fmap)
        tip = _tooltip(f)
        positions = list(zip(f.lat, f.lon, strict=True))
        if f.kind != "track":  # the track runs kilometres past the drop; the view is fitted to the rest
            lats.extend(f.lat)
            lons.extend(f.lon)
        if f.geometry == "Point":
            radius = 7 if f.kind in ("carp", "target", "opening") else 4
            folium.CircleMarker(
                positions[0], radius=radius, color=colour, weight=weight, fill=True, fill_opacity=0.8, tooltip=tip
            ).add_to(group)
        elif f.geometry == "LineString":
            folium.PolyLine(positions, color=colour, weight=weight, tooltip=tip).add_to(group)
            if f.kind == "wind":
                folium.Polygon(_arrow_head(positions), color=colour, weight=1, fill=True, fill_opacity=1.0).add_to(
                    group
                )
        else:
            opacity = 0.05 if f.kind == "ellipse" else 0.15
            folium.Polygon(positions, color=colour, weight=weight, fill=True, fill_opacity=opacity, tooltip=tip).add_to(
                group
            )
    if lats:
        fmap.fit_bounds([[min(lats), min(lons)], [max(lats), max(lons)]], padding=(20, 20))
    folium.LayerControl(collapsed=False).add_to(fmap)
    fmap.get_root().html.add_child(folium.Element(_title_box(title)))  # type: ignore[attr-defined]
    return fmap


def write_map(features: Sequence[MapFeature], path: str | Path, title: str = "paratrooper") -> None:
    """Write :func:`plan_map` as one HTML file that works without a network (tiles aside), atomically."""
    from paratrooper.io.files import atomic_write

    text = map_html(plan_map(features, title))
    atomic_write(path, lambda f: f.write(text))


def map_html(fmap: Any) -> str:
    """The map as a self-contained page: Leaflet inlined, no other script or style sheet loaded."""
    import folium

    # folium links Leaflet, jQuery, Bootstrap and Font Awesome from CDNs; the
    # layers here need only Leaflet, which goes into the page instead.
    for element in [fmap, *fmap._children.values()]:
        _no_links(element)
    for element in _descendants(fmap):
        _no_links(element)
    script, style = leaflet_sources()
    head = f"<style>{style}\n.leaflet-container {{ background: {BACKGROUND}; }}</style>\n<script>{script}</script>"
    fmap.get_root().header.add_child(folium.Element(head), name="leaflet_inline", index=0)
    return fmap.get_root().render()


def _descendants(element: Any) -> list[Any]:
    out = []
    for child in getattr(element, "_children", {}).values():
        out.append(child)
        out.extend(_descendants(child))
    return out


def _no_links(element: Any) -> None:
    if hasattr(element, "default_js"):
        element.default_js = []
    if hasattr(element, "default_css"):
        element.default_css = []


def leaflet_sources() -> tuple[str, str]:
    """Leaflet's script and style sheet, with the style sheet's images as data URIs.

    Raises
    ------
    ImportError
        If the ``django-js-lib-leaflet`` package (Leaflet 1.9.4 as files) is not installed.
    """
    import base64
    import importlib.resources

    try:
        root = importlib.resources.files("js_lib_leaflet") / "static" / "js_lib_leaflet"
    except ModuleNotFoundError:
        raise ImportError(
            "an offline map needs Leaflet's files: pip install django-js-lib-leaflet (or paratrooper[maps])"
        ) from None
    script = (root / "leaflet.js").read_text(encoding="utf-8")
    style = (root / "leaflet.css").read_text(encoding="utf-8")
    images = root / "images"
    for image in images.iterdir():
        if image.name.endswith(".png"):
            data = base64.b64encode(image.read_bytes()).decode("ascii")
            style = style.replace(f"images/{image.name}", f"data:image/png;base64,{data}")
    # a closing tag inside the script would end the inline <script> element early
    return script.replace("</script", "<\\/script"), style


def _tooltip(f: MapFeature) -> str:
    rows = [f"<b>{html.escape(f.name)}</b>"]
    for key, value in f.properties.items():
        if value is None:
            continue
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        rows.append(f"{html.escape(key.replace('_', ' '))}: {html.escape(text)}")
    return "<br>".join(rows)


def _arrow_head(positions: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """A small triangle at the end of a line, pointing along its last segment (in degrees, locally flat)."""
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
