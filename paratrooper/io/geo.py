"""Geographic coordinates: the jump's local metres on the WGS84 ellipsoid, GeoJSON and KML.

The simulation works in flat local metres: ``x`` along the aircraft's true
track, ``z`` to the right of it, from the exit point. This module places
those metres on the WGS84 ellipsoid and reads and writes the exchange
formats a planner uses (GeoJSON, KML).

Conventions
-----------
A point ``(x, z)`` of a frame with origin ``O`` and true track ``ψ`` lies at
the geodesic distance ``d = hypot(x, z)`` from ``O`` along the initial
azimuth ``α = ψ + atan2(z, x)`` (degrees clockwise from true north). This is
the azimuthal equidistant projection about ``O``: distances and azimuths
from the origin are kept exactly, which is what a flat simulation means on
the ellipsoid (the metres a jumper travels are metres over the ground).
Its east and north metres are ``e = d·sin α``, ``n = d·cos α``, so that

.. math::

    e = x \\sin ψ + z \\cos ψ, \\qquad n = x \\cos ψ - z \\sin ψ .

The geodesics are solved by :class:`pyproj.Geod` on WGS84, which is
Karney's algorithm [1]_ (PROJ's port of GeographicLib): exact to a few
nanometres, vectorised, and well-behaved near the antipode, where
Vincenty's iteration fails to converge.

**One local frame.** This azimuthal equidistant frame is the package's only
local map frame: the jump's frames (:class:`TrackFrame`) and a GPS log's east
and north (:func:`east_north`, used by :mod:`paratrooper.logs.tracks`) are both
it. A tangent-plane east-north-up frame was not chosen: its ground distances
fall short of the geodesic by ``d³/(3R²)`` (8.2 mm at 10 km, 6.6 cm at
20 km), against the 1 cm asked of every distance here, while the azimuthal
equidistant frame keeps every distance and azimuth from its origin exact,
which is what a flat simulation means on the ellipsoid. Heights do not
enter: a point is a latitude and a longitude, and distances are on the
ellipsoid (the ground elevation, a few hundred metres, would scale them by
under 1e-4).

Longitudes are from -180 to 180 in every output. A line or polygon that
crosses the 180° meridian is cut there in GeoJSON (RFC 7946, section
3.1.9: :func:`cut_at_antimeridian`); the HTML map instead draws every
longitude within 180° of the map's centre (:func:`unwrapped`), so that it
goes the short way round.

References
----------
.. [1] Karney, C. F. F. (2013). Algorithms for geodesics. Journal of
   Geodesy, 87(1), 43-55. https://doi.org/10.1007/s00190-012-0578-z
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path, PurePath
from typing import Any

import numpy as np

from paratrooper.angles import compass, signed
from paratrooper.errors import ParameterError
from paratrooper.io.files import Target, read_text
from paratrooper.validation import (
    check_heading,
    check_kind,
    counted,
    file_text,
    is_real,
    kind_shown,
    number_array,
    shown,
)  # the one heading rule, also taken from here by the CLI

#: Vertices of an ellipse polygon (the last repeats the first).
ELLIPSE_VERTICES = 73
#: Farthest latitude of a point that carries a true track (an exit, an opening
#: point, a drop's target: a :class:`TrackFrame`'s origin) [degrees]. A true
#: track turns by about ``d/p`` radians over a distance ``d`` flown across the
#: meridians at ``p`` from a pole, and has no meaning at the pole: at 89° (111 km
#: from the pole) a 10-km run-in turns by 5°; nearer, the release point's search
#: fails (measured: no convergence at 89.99° with a 1-km throw).
MAX_TRACK_LATITUDE = 89.0


def check_latitude(name: str, value: Any) -> float:
    """`value` as a latitude [degrees, -90 to 90], or a :class:`ParameterError` naming `name`."""
    return _check_range(name, value, -90.0, 90.0, "a latitude from -90 to 90 [degrees]")


def check_longitude(name: str, value: Any) -> float:
    """`value` as a longitude [degrees, -180 to 180], or a :class:`ParameterError` naming `name`."""
    return _check_range(name, value, -180.0, 180.0, "a longitude from -180 to 180 [degrees]")


def check_track_point(name: str, lat: Any, lon: Any) -> GeoPoint:
    """A point that carries a true track, as a :class:`GeoPoint`: latitude within ±:data:`MAX_TRACK_LATITUDE`.

    The one pole rule of every subcommand (``--exit``, ``--open-at``,
    ``plan --target``) and of :func:`paratrooper.plan_drop`'s target; `name`
    names the error. (The frames made from them, about a release point a
    little nearer the pole, are not refused.)
    """
    allowed = f"a latitude from -{MAX_TRACK_LATITUDE:g} to {MAX_TRACK_LATITUDE:g} [degrees]: a true track has no meaning at a pole"
    latitude = _check_range(f"{name} latitude", lat, -MAX_TRACK_LATITUDE, MAX_TRACK_LATITUDE, allowed)
    return GeoPoint(latitude, check_longitude(f"{name} longitude", lon))


def _check_range(name: str, value: Any, low: float, high: float, allowed: str) -> float:
    if not is_real(value):  # a text "6.99" was said to be out of the range it is in
        raise ParameterError(name, f"must be a number, {allowed}, got {shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an int beyond any float is beyond the range too
        number = math.inf
    if not (math.isfinite(number) and low <= number <= high):
        raise ParameterError(name, f"must be {allowed}, got {shown(value)}")
    return number


@dataclass(frozen=True)
class GeoPoint:
    """A point on the WGS84 ellipsoid.

    Parameters
    ----------
    lat : float
        Geodetic latitude [degrees, -90 to 90].
    lon : float
        Longitude [degrees, -180 to 180].
    """

    lat: float
    lon: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "lat", check_latitude("lat", self.lat))
        object.__setattr__(self, "lon", check_longitude("lon", self.lon))

    def to_dict(self) -> dict[str, float]:
        """``{"lat": ..., "lon": ...}``."""
        return {"lat": self.lat, "lon": self.lon}


#: The WGS84 ellipsoid's equatorial radius [m] and flattening [-]: the geodesics' (:func:`_geod`) and the metres
#: of a degree's (:func:`metres_per_degree`).
WGS84_RADIUS = 6_378_137.0
WGS84_FLATTENING = 1.0 / 298.257223563


def _geod() -> Any:
    import pyproj

    # the ellipsoid by its two numbers, not pyproj's name for it: metres_per_degree, without pyproj, uses the same
    return pyproj.Geod(a=WGS84_RADIUS, f=WGS84_FLATTENING)


def destination(origin: GeoPoint, distance: Any, azimuth: Any) -> tuple[np.ndarray, np.ndarray]:
    """Latitudes and longitudes [degrees] at `distance` [m] along the geodesic leaving `origin` at `azimuth` [degrees true].

    Karney's direct solution; negative distances go the other way.
    """
    lat, lon, _ = _forward(origin, distance, azimuth)
    return lat, lon


def _forward(origin: GeoPoint, distance: Any, azimuth: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Latitudes, longitudes and back azimuths (at each point, toward `origin`) [degrees] of the direct problem."""
    d, a = np.broadcast_arrays(np.asarray(distance, dtype=float), np.asarray(azimuth, dtype=float))
    shape = d.shape
    d, a = d.ravel(), a.ravel()
    lon, lat, back = _geod().fwd(np.full(d.shape, origin.lon), np.full(d.shape, origin.lat), a, d)
    lon = signed(np.asarray(lon, dtype=float))  # 180 itself written as -180: one spelling
    lon = np.where(d == 0.0, origin.lon, lon)
    lat = np.where(d == 0.0, origin.lat, np.asarray(lat, dtype=float))
    return lat.reshape(shape), lon.reshape(shape), np.asarray(back, dtype=float).reshape(shape)


def inverse(origin: GeoPoint, lat: Any, lon: Any) -> tuple[np.ndarray, np.ndarray]:
    """Geodesic distance [m] and initial azimuth at `origin` [degrees true, 0 to 360] to each point.

    Karney's inverse solution. A point at the origin has distance 0 and azimuth 0.
    """
    la, lo = np.broadcast_arrays(np.asarray(lat, dtype=float), np.asarray(lon, dtype=float))
    shape = la.shape
    la, lo = la.ravel(), lo.ravel()
    azimuth, _, distance = _geod().inv(np.full(la.shape, origin.lon), np.full(la.shape, origin.lat), lo, la)
    distance = np.asarray(distance, dtype=float)
    azimuth = np.where(distance == 0.0, 0.0, compass(np.asarray(azimuth, dtype=float)))
    return distance.reshape(shape), azimuth.reshape(shape)


def east_north(origin: GeoPoint, lat: Any, lon: Any) -> tuple[np.ndarray, np.ndarray]:
    """East and north [m] of points in the local frame about `origin` (azimuthal equidistant: see the module)."""
    distance, azimuth = inverse(origin, lat, lon)
    a = np.radians(azimuth)
    return distance * np.sin(a), distance * np.cos(a)


def from_east_north(origin: GeoPoint, east: Any, north: Any) -> tuple[np.ndarray, np.ndarray]:
    """Latitudes and longitudes [degrees] of east, north [m] about `origin`: the inverse of :func:`east_north`."""
    e, n = np.broadcast_arrays(np.asarray(east, dtype=float), np.asarray(north, dtype=float))
    return destination(origin, np.hypot(e, n), np.degrees(np.arctan2(e, n)))


def metres_per_degree(latitude: Any) -> tuple[np.ndarray, np.ndarray]:
    """The metres of a degree of latitude (north) and of longitude (east) at each `latitude` [degrees] on WGS84.

    The ellipsoid's meridian radius ``M = a(1 − e²)/W³`` and the parallel's
    ``N·cos φ = a·cos φ/W``, with ``W = √(1 − e² sin² φ)``, over a radian:
    the scale of the local frame at a point, in closed form. A log's
    velocities are held against its positions' rates with it
    (:func:`paratrooper.logs.tracks._velocity_mismatch`) without pyproj,
    which reading a log does not load.
    """
    phi = np.radians(np.asarray(latitude, dtype=float))
    e2 = WGS84_FLATTENING * (2.0 - WGS84_FLATTENING)
    w = np.sqrt(1.0 - e2 * np.sin(phi) ** 2)
    per_radian = math.pi / 180.0
    return per_radian * WGS84_RADIUS * (1.0 - e2) / w**3, per_radian * WGS84_RADIUS * np.cos(phi) / w


@dataclass(frozen=True)
class TrackFrame:
    """The jump's local frame on the ellipsoid: an origin and the aircraft's true track there.

    Parameters
    ----------
    origin : GeoPoint
        Where ``x = z = 0`` is (the exit point, or the target).
    heading : float
        The aircraft's true track at the origin, the direction of ``+x``
        [degrees clockwise from true north, 0 to 360].
    """

    origin: GeoPoint
    heading: float

    def __post_init__(self) -> None:
        if not isinstance(self.origin, GeoPoint):
            raise ParameterError("origin", f"must be a GeoPoint, got {self.origin!r}")
        object.__setattr__(self, "heading", check_heading("heading", self.heading))

    def to_geodetic(self, x: Any, z: Any) -> tuple[np.ndarray, np.ndarray]:
        """Latitudes and longitudes [degrees] of local points ``(x, z)`` [m]."""
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        azimuth = self.heading + np.degrees(np.arctan2(z, x))
        return destination(self.origin, np.hypot(x, z), azimuth)

    def from_geodetic(self, lat: Any, lon: Any) -> tuple[np.ndarray, np.ndarray]:
        """Local ``(x, z)`` [m] of points given by latitude and longitude [degrees]."""
        distance, azimuth = inverse(self.origin, lat, lon)
        relative = np.radians(azimuth - self.heading)
        return distance * np.cos(relative), distance * np.sin(relative)

    def point(self, x: float, z: float) -> GeoPoint:
        """One local point as a :class:`GeoPoint`."""
        lat, lon = self.to_geodetic(x, z)
        return GeoPoint(float(lat), float(lon))


def along_track(origin: GeoPoint, heading: float, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points `s` [m] along the geodesic through `origin` with true track `heading` (negative: behind it).

    Returns
    -------
    lat, lon : ndarray
        The points [degrees].
    track : ndarray
        The true track of the geodesic at each point [degrees, 0 to 360]:
        the aircraft's heading there, which turns with the meridians'
        convergence (by ``Δλ·sin φ``, 0.02° over 2.5 km at 45°).
    """
    s = np.asarray(s, dtype=float)
    lat, lon, back = _forward(origin, s, np.full(s.shape, float(heading)))
    # pyproj's back azimuth is the geodesic's own azimuth at each point turned by 180°, behind the origin too
    return lat, lon, np.where(s == 0, compass(heading), compass(np.asarray(back, dtype=float) + 180.0))


def inside(polygon: Any, x: Any, y: Any) -> np.ndarray:
    """Whether points ``(x, y)`` lie in a polygon of the plane, its boundary included: the package's one rule.

    Parameters
    ----------
    polygon : array of shape (n, 2)
        The vertices, in order (closed or not), in the same flat coordinates
        as the points (local metres).
    x, y : array_like
        The points.

    Returns
    -------
    ndarray of bool, the shape of the points.

    Notes
    -----
    :func:`shapely.intersects_xy`: inside or on an edge, so that a point on a
    drop zone's boundary counts as in it, as on a circular zone's.
    """
    import shapely

    px, py = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    shape = shapely.Polygon(np.asarray(polygon, dtype=float))
    return np.asarray(shapely.intersects_xy(shape, px, py), dtype=bool)


def ellipse_points(center: tuple[float, float], cov: np.ndarray, k: float) -> np.ndarray:
    """The kσ ellipse ``(p − c)ᵀ Σ⁻¹ (p − c) = k²`` as closed local points ``(x, z)`` [m], shape (n, 2)."""
    values, vectors = np.linalg.eigh(np.asarray(cov, dtype=float))
    values = np.clip(values, 0.0, None)
    theta = np.linspace(0.0, 2.0 * math.pi, ELLIPSE_VERTICES)
    circle = np.column_stack([np.cos(theta), np.sin(theta)])
    points = np.asarray(center, dtype=float) + k * (circle * np.sqrt(values)) @ vectors.T
    points[-1] = points[0]
    return points


# --- drop zones ----------------------------------------------------------------------------


def read_polygon(path: str | Path, parameter: str = "dz_polygon") -> tuple[GeoPoint, ...]:
    """The outer ring of the polygon in a GeoJSON file, as points (the closing point not repeated).

    The file holds a Polygon geometry, a Feature with one, or a
    FeatureCollection with exactly one polygon feature. Positions are
    ``[longitude, latitude]`` (RFC 7946, section 3.1.1).

    Raises
    ------
    ParameterError
        If the file cannot be read or is not JSON, holds no single polygon,
        the polygon has holes, or its ring does not close or has fewer than
        3 distinct points.
    """
    # read by the name as given: read_text refuses one that names a folder ('zone.geojson/'), which a Path drops
    text = read_text(path, parameter, "utf-8-sig")  # a BOM (some Windows editors write one) is dropped
    where = repr(str(Path(path)))
    try:
        # every number a float: an integer of thousands of digits would pass Python's cap on its digits, or
        # overflow the float of its check, where a float is inf and refused as any other not finite
        data = json.loads(text, parse_int=float)
    except json.JSONDecodeError as exc:
        raise ParameterError(parameter, f"{where} is not JSON: {exc.msg} at line {exc.lineno}") from None
    except RecursionError:  # json decodes nested arrays by recursion: no GeoJSON polygon nests that deep
        raise ParameterError(parameter, f"{where} nests arrays or objects too deep for a GeoJSON polygon") from None
    geometry = _one_polygon(data, where, parameter)
    rings = geometry.get("coordinates")
    if not isinstance(rings, list) or not rings or not isinstance(rings[0], list):
        raise ParameterError(parameter, f"{where}: a Polygon's coordinates must be a list of rings")
    if len(rings) > 1:  # an inner ring would be a hole the zone's probability must leave out: not silently dropped
        raise ParameterError(
            parameter, f"{where}: a drop-zone polygon with holes (inner rings) is not taken; give its outer ring only"
        )
    return polygon_ring(rings[0], parameter, where)


def polygon_ring(
    ring: Sequence[Any], parameter: str = "dz_polygon", where: str = "the polygon"
) -> tuple[GeoPoint, ...]:
    """Check a closed ring of ``[lon, lat]`` positions and return its points without the closing one."""
    points = []
    for i, position in enumerate(ring):
        if not isinstance(position, (list, tuple)) or len(position) < 2:
            raise ParameterError(parameter, f"{where}: position {i} must be [longitude, latitude], got {position!r}")
        lon = check_longitude(f"{parameter} position {i} longitude", position[0])
        lat = check_latitude(f"{parameter} position {i} latitude", position[1])
        points.append((lon, lat))
    if len(points) < 2 or points[0] != points[-1]:
        raise ParameterError(parameter, f"{where}: the ring must close (its last position repeats its first)")
    distinct = list(dict.fromkeys(points[:-1]))
    if len(distinct) < 3:
        raise ParameterError(
            parameter, f"{where}: a drop-zone polygon needs at least 3 distinct points, got {len(distinct)}"
        )
    import shapely

    # longitudes about the first point's, so that a zone across the 180th meridian is one piece
    lon0 = points[0][0]
    flat = [(lon0 + signed(lon - lon0), lat) for lon, lat in points]
    if not shapely.LinearRing(flat).is_simple:  # a ring that crosses itself has no inside to land in
        raise ParameterError(
            parameter, f"{where}: the ring crosses itself; give a drop-zone polygon whose edges do not cross"
        )
    return tuple(GeoPoint(lat, lon) for lon, lat in points[:-1])


#: The GeoJSON geometries a drop zone is read from.
_POLYGONS = ("Polygon", "MultiPolygon")


def _one_polygon(data: Any, where: str, parameter: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ParameterError(parameter, f"{where} must hold a GeoJSON object")
    kind = data.get("type")
    if kind == "Polygon":
        return data
    if kind == "MultiPolygon":  # a zone across the 180th meridian, cut there as RFC 7946 asks (the package's own)
        return _joined(data, where, parameter)
    if kind == "Feature":
        geometry = data.get("geometry")
        # RFC 7946 (section 3.2) lets a Feature be "unlocated", its geometry null: it was "must hold a GeoJSON
        # object", as if the file were not GeoJSON
        if geometry is None:
            raise ParameterError(
                parameter,
                f"{where} holds a Feature with no geometry (null): a drop zone needs a Polygon or MultiPolygon geometry",
            )
        if not isinstance(geometry, dict) or geometry.get("type") not in _POLYGONS:
            got = geometry.get("type") if isinstance(geometry, dict) else geometry
            raise ParameterError(
                parameter, f"{where} holds a Feature whose geometry is not a Polygon or MultiPolygon, got {shown(got)}"
            )
        return _one_polygon(geometry, where, parameter)
    if kind == "FeatureCollection":
        given = data.get("features")
        features = [f for f in given if isinstance(f, dict)] if isinstance(given, list) else []
        # a geometry that is no object (a list, a number) is no polygon: it was an AttributeError
        polygons = [
            f for f in features if isinstance(f.get("geometry"), dict) and f["geometry"].get("type") in _POLYGONS
        ]
        if len(polygons) != 1:
            unlocated = sum(f.get("geometry") is None for f in features)
            why = f" ({counted(unlocated, 'feature has', 'features have')} no geometry)" if unlocated else ""
            raise ParameterError(
                parameter,
                f"{where} must hold exactly one Polygon or MultiPolygon feature, found {len(polygons)}{why}",
            )
        return _one_polygon(polygons[0]["geometry"], where, parameter)
    raise ParameterError(
        parameter, f"{where} must hold a GeoJSON Polygon, MultiPolygon, Feature or FeatureCollection, got {kind!r}"
    )


def _joined(data: dict[str, Any], where: str, parameter: str) -> dict[str, Any]:
    """A MultiPolygon's parts joined into one Polygon across the 180th meridian, or a ParameterError.

    Each part is moved by a whole turn to lie beside the first; their union must be one polygon without holes
    (two zones apart are no drop zone).
    """
    import shapely

    parts = data.get("coordinates")
    if not isinstance(parts, list) or not parts:
        raise ParameterError(parameter, f"{where}: a MultiPolygon's coordinates must be a list of polygons")
    shapes = []
    lon0: float | None = None
    for part in parts:
        if not isinstance(part, list) or not part or not isinstance(part[0], list):
            raise ParameterError(parameter, f"{where}: a MultiPolygon's polygons must be lists of rings")
        if len(part) > 1:
            raise ParameterError(
                parameter,
                f"{where}: a drop-zone polygon with holes (inner rings) is not taken; give its outer ring only",
            )
        points = polygon_ring(part[0], parameter, where)
        lons = np.array([p.lon for p in points])
        lon0 = float(lons[0]) if lon0 is None else lon0
        shift = 360.0 * round((float(np.mean(lons)) - lon0) / 360.0)
        shapes.append(shapely.Polygon(np.column_stack([lons - shift, [p.lat for p in points]])))
    union = shapely.union_all(shapes)
    if not isinstance(union, shapely.Polygon) or len(union.interiors) > 0:
        raise ParameterError(
            parameter,
            f"{where}: a MultiPolygon is taken as one drop zone cut at the 180th meridian; its parts are not one",
        )
    ring = [[float(signed(x)), float(y)] for x, y in shapely.Polygon(union.exterior).exterior.coords]
    return {"type": "Polygon", "coordinates": [ring]}


# --- GeoJSON and KML -----------------------------------------------------------------------


@dataclass(frozen=True)
class MapFeature:
    """One thing to draw: a point, a line or a polygon, with its kind and a label.

    Parameters
    ----------
    kind : str
        What it is (``"track"``, ``"carp"``, ``"exit"``, ``"landing"``, ...):
        the layer it goes in.
    geometry : {"Point", "LineString", "Polygon"}
    lat, lon : tuple of float
        The vertices [degrees]; a polygon's ring is closed.
    name : str
        A label.
    properties : dict
        More plain values (numbers, strings) for the GeoJSON properties and the map's tooltips.
    """

    kind: str
    geometry: str
    lat: tuple[float, ...]
    lon: tuple[float, ...]
    name: str
    properties: dict[str, Any]

    def positions(self) -> list[list[float]]:
        """GeoJSON positions ``[lon, lat]``."""
        return [[lo, la] for la, lo in zip(self.lat, self.lon, strict=True)]


def feature(kind: str, geometry: str, lat: Any, lon: Any, name: str, **properties: Any) -> MapFeature:
    """A :class:`MapFeature` from arrays; a polygon's ring is closed if it is not."""
    la = tuple(float(v) for v in np.ravel(lat))
    lo = tuple(float(v) for v in np.ravel(lon))
    if geometry == "Polygon" and (la[0], lo[0]) != (la[-1], lo[-1]):
        la, lo = (*la, la[0]), (*lo, lo[0])
    # a log's path the file system could not decode (a Latin-1 name) is no text a KML or a map can hold
    texts = {k: file_text(str(v)) if isinstance(v, (str, PurePath)) else v for k, v in properties.items()}
    return MapFeature(kind, geometry, la, lo, file_text(name), texts)


def unwrapped(lon: Any, centre: float) -> np.ndarray:
    """Longitudes [degrees] moved by whole turns to lie within 180° of `centre` (the short way round from it)."""
    return centre + signed(np.asarray(lon, dtype=float) - centre)


def _check_positions(lat: Sequence[float], lon: Sequence[float]) -> None:
    """Refuse vertices that are not one finite latitude [-90, 90] and longitude [-180, 180] each [degrees].

    A NaN was written as ``null`` inside a position, a longitude of 540 outside RFC 7946's range.
    """
    la, lo = number_array(lat), number_array(lon)
    for name, values, bound in (("lat", la, 90.0), ("lon", lo, 180.0)):
        if values is None or values.ndim != 1 or values.size == 0:
            raise ParameterError(
                name, f"must be a sequence of numbers [degrees], got {shown(lat if name == 'lat' else lon)}"
            )
        bad = ~(np.isfinite(values) & (np.abs(values) <= bound))
        if bad.any():
            i = int(np.argmax(bad))
            raise ParameterError(
                name,
                f"must be finite and from -{bound:g} to {bound:g} [degrees], got {name}[{i}] = {float(values[i])!r}",
            )
    if la is not None and lo is not None and la.size != lo.size:
        raise ParameterError("lon", f"must hold one longitude per latitude ({la.size}), got {lo.size}")


def _continuous(lon: Sequence[float]) -> np.ndarray:
    """Longitudes [degrees] of a path, each step taken the short way round: no jump of 360° across 180°."""
    lo = np.asarray(lon, dtype=float)
    return np.concatenate([[lo[0]], lo[0] + np.cumsum(signed(np.diff(lo)))])


def _meridian_crossing(lat0: float, lon0: float, lat1: float, lon1: float, edge: float) -> float:
    """The latitude [degrees] where the geodesic from (lat0, lon0) to (lat1, lon1) meets the meridian `edge`.

    The longitudes are unwrapped (``lon0 < edge < lon1`` or the reverse); the
    crossing is found by bisection along the geodesic (60 halvings: to the
    last bit of a segment's length).
    """
    start = GeoPoint(lat0, signed(lon0))
    (length,), (azimuth,) = inverse(start, [lat1], [signed(lon1)])
    low, high = 0.0, float(length)
    for _ in range(60):
        mid = 0.5 * (low + high)
        _, lon = destination(start, mid, azimuth)
        if (float(unwrapped(lon, lon0)) - edge) * (lon1 - edge) < 0.0:  # not yet across
            low = mid
        else:
            high = mid
    return float(destination(start, 0.5 * (low + high), azimuth)[0])


def cut_at_antimeridian(lat: Sequence[float], lon: Sequence[float]) -> list[list[list[float]]]:
    """A line's vertices as pieces of ``[lon, lat]`` positions, cut where it crosses the 180° meridian.

    RFC 7946, section 3.1.9: a line that crosses the antimeridian is cut
    there, each piece ending on it (at 180 or -180), so that no piece jumps
    from +179.99 to -179.99. A segment crosses when its longitudes differ by
    more than 180° (it goes the short way round); the crossing latitude is
    the geodesic's. A line that does not cross is one piece.

    Raises
    ------
    ParameterError
        For positions that are not finite latitudes [-90, 90] and
        longitudes [-180, 180] [degrees], one of each per vertex.
    """
    _check_positions(lat, lon)
    lat, lon = [float(v) for v in lat], [float(v) for v in lon]  # np.float32 is no JSON number
    pieces: list[list[list[float]]] = [[[lon[0], lat[0]]]]
    for i in range(1, len(lat)):
        lo0, la0 = pieces[-1][-1]  # a vertex on the meridian is written on the side its piece is on
        lo1 = float(unwrapped(lon[i], lo0))
        if abs(lo1) > 180.0:
            edge = math.copysign(180.0, lo1)
            # a segment from a vertex on the meridian crosses it there
            crossing = la0 if abs(lo0) == 180.0 else _meridian_crossing(la0, lo0, lat[i], lo1, edge)
            if [edge, crossing] != pieces[-1][-1]:
                pieces[-1].append([edge, crossing])
            pieces.append([[-edge, crossing], [lon[i], lat[i]]])
        else:
            pieces[-1].append([math.copysign(180.0, lo1) if abs(lon[i]) == 180.0 else lon[i], lat[i]])
    # a line from a vertex on the meridian to one across it began with a piece of that one point
    kept = [piece for piece in pieces if any(position != piece[0] for position in piece)]
    return kept or pieces[:1]


def cut_ring_at_antimeridian(lat: Sequence[float], lon: Sequence[float]) -> list[list[list[float]]]:
    """A closed ring as one or more closed rings of ``[lon, lat]``, cut along the 180° meridian.

    The ring is unwrapped about its first vertex, split by the meridian it
    crosses (with shapely), and the part beyond it moved by a whole turn
    (RFC 7946, section 3.1.9). A ring that does not cross is returned as it is.
    A ring that winds once round a pole (its longitudes turn by 360°) bounds
    the cap beyond it: it is closed along the pole's latitude before the cut.

    Raises
    ------
    ParameterError
        As :func:`cut_at_antimeridian`.
    """
    _check_positions(lat, lon)
    if len({(float(a), float(b)) for a, b in zip(lat, lon, strict=True)}) < 3:
        raise ParameterError("lat", f"a ring must have at least 3 distinct vertices, got {len(lat)} positions")
    continuous = _continuous(lon)
    ys = np.asarray(lat, dtype=float)
    if lat[0] == lat[-1] and lon[0] == lon[-1]:
        # the steps' sum misses a whole number of turns by its rounding: a ring not quite closed again
        continuous[-1] = continuous[0] + 360.0 * round((continuous[-1] - continuous[0]) / 360.0)
    winds = abs(continuous[-1] - continuous[0]) > 180.0
    if winds:
        # a closed ring whose longitudes turn by a whole turn encloses a pole: it vanished in the cut
        pole = 90.0 if ys.mean() > 0.0 else -90.0
        continuous = np.concatenate([continuous, [continuous[-1], continuous[0]]])
        ys = np.concatenate([ys, [pole, pole]])
    elif continuous.min() >= -180.0 and continuous.max() <= 180.0:
        # a vertex on the meridian is written on its ring's side: a box from 170 to -180 was written 350° wide
        return [
            [
                [math.copysign(180.0, float(c)) if abs(float(a)) == 180.0 else float(a), float(b)]
                for a, b, c in zip(lon, lat, continuous, strict=True)
            ]
        ]
    import shapely

    edge = 180.0 if continuous.max() > 180.0 else -180.0
    shape = shapely.Polygon(np.column_stack([continuous, ys]))
    if not shape.is_valid:  # a ring that crosses itself: GEOS cannot intersect it, its valid parts can be
        shape = shapely.make_valid(shape)
    west = shapely.box(edge - 360.0, -90.0, edge, 90.0)
    east = shapely.box(edge, -90.0, edge + 360.0, 90.0)
    rings = []
    for half, shift in ((west, 0.0), (east, -360.0)) if edge > 0 else ((west, 360.0), (east, 0.0)):
        part = shape.intersection(half)
        for polygon in getattr(part, "geoms", [part]):
            # the cut's rounding leaves slivers of no area beside the parts (1e-28 degrees² of 3e-5)
            if isinstance(polygon, shapely.Polygon) and polygon.area > 1e-9 * shape.area:
                xy = np.asarray(polygon.exterior.coords)
                rings.append([[float(x + shift), float(y)] for x, y in xy])
    if winds and len(rings) > 1:
        # a cap's two parts, moved back, meet along the meridian where the ring began: two polygons sharing an
        # edge are no valid MultiPolygon (shapely: self-intersection); joined, they are one cap from -180 to 180
        joined = shapely.union_all([shapely.Polygon(r) for r in rings])
        if isinstance(joined, shapely.Polygon):
            return [[[float(x), float(y)] for x, y in joined.exterior.coords]]
    return rings


def cut_geometry(f: MapFeature) -> tuple[str, Any]:
    """A feature's GeoJSON geometry type and coordinates, cut at the 180° meridian: the one cut of every map file.

    A line or polygon that crosses the 180° meridian becomes a
    MultiLineString or MultiPolygon cut there (:func:`cut_at_antimeridian`,
    :func:`cut_ring_at_antimeridian`); positions are ``[lon, lat]``.
    """
    if f.geometry == "Point":
        return "Point", f.positions()[0]
    if f.geometry == "LineString":
        return _line(f)
    rings = [] if _no_area(f.lat, f.lon) else [r for r in cut_ring_at_antimeridian(f.lat, f.lon) if _twice_area(r)]
    if not rings:
        # a ring of no area (the ellipse of landings that spread along one line) bounds nothing: its line, not lost
        return _line(f)
    rings = [_counterclockwise(ring) for ring in rings]
    return ("Polygon", [rings[0]]) if len(rings) == 1 else ("MultiPolygon", [[ring] for ring in rings])


def _line(f: MapFeature) -> tuple[str, Any]:
    """A line's geometry cut at 180°; a line of one position is its point (RFC 7946 asks two or more of a line)."""
    pieces = [piece for piece in cut_at_antimeridian(f.lat, f.lon) if len(piece) >= 2]
    if not pieces:
        return "Point", f.positions()[0]
    return ("LineString", pieces[0]) if len(pieces) == 1 else ("MultiLineString", pieces)


def _no_area(lat: Sequence[float], lon: Sequence[float]) -> bool:
    """Whether the ring through (`lat`, `lon`) [degrees] encloses no area, judged before any cut at 180°.

    Its longitudes are unwrapped about the first, so a ring across the
    meridian is one ring; its area is "none" under a millionth of its
    extent squared: an ellipse some 500 m long and under a millimetre wide
    is a line on any map (cut at 180°, such a sliver lost most of its
    length to the cut's rounding).
    """
    x = _continuous(lon)
    y = np.asarray(lat, dtype=float)
    extent = float(np.ptp(x) ** 2 + np.ptp(y) ** 2)
    return abs(_twice_area(np.column_stack([x, y]).tolist())) <= 1e-6 * extent


def _twice_area(ring: list[list[float]]) -> float:
    """Twice the signed (shoelace) area of closed ring ``[lon, lat]``: positive counter-clockwise [degrees²]."""
    x, y = np.asarray(ring, dtype=float).T
    return float(np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]))


def _counterclockwise(ring: list[list[float]]) -> list[list[float]]:
    """`ring` (closed, ``[lon, lat]``) wound counter-clockwise: RFC 7946, section 3.1.6's right-hand rule.

    The sign of the shoelace area tells the winding; the ring is reversed if
    it is clockwise (a ring of no area is left as it is).
    """
    return ring[::-1] if _twice_area(ring) < 0.0 else ring


def to_geojson(features: Sequence[MapFeature]) -> dict[str, Any]:
    """The features as a GeoJSON FeatureCollection (RFC 7946), positions ``[lon, lat]``, cut by :func:`cut_geometry`."""
    out = []
    for f in check_kind(features, (list, tuple), "features", "a list of MapFeature"):
        check_kind(f, MapFeature, "features", "a list of MapFeature")
        kind, coordinates = cut_geometry(f)
        props = {"kind": f.kind, "name": f.name, **f.properties}
        out.append({"type": "Feature", "properties": props, "geometry": {"type": kind, "coordinates": coordinates}})
    return {"type": "FeatureCollection", "features": out}


def write_geojson(features: Sequence[MapFeature], path: str | Path | Target) -> None:
    """Write the features as strict GeoJSON (no NaN: a missing number is null), atomically."""
    from paratrooper.io.files import atomic_write, json_text

    text = json_text(to_geojson(features), indent=1)
    atomic_write(path, lambda f: f.write(text + "\n"))


@dataclass(frozen=True)
class Style:
    """How a kind of feature is drawn, on the HTML map and in KML.

    Attributes
    ----------
    colour : str
        ``#rrggbb``.
    weight : int
        Line width [pixels].
    title : str
        The layer's name.
    """

    colour: str
    weight: int
    title: str

    @property
    def kml_colour(self) -> str:
        """The colour as KML writes it: ``aabbggrr``, opaque."""
        r, g, b = self.colour[1:3], self.colour[3:5], self.colour[5:7]
        return f"ff{b}{g}{r}"


#: The one style table of every map output (:mod:`paratrooper.plotting.maps`, :func:`write_kml`), by feature kind.
STYLE: dict[str, Style] = {
    "track": Style("#555555", 2, "aircraft track"),
    "green_light": Style("#00a000", 6, "green light"),
    "carp": Style("#d00000", 2, "release point (CARP)"),
    "target": Style("#000000", 2, "target"),
    "drop_zone": Style("#2e8b57", 2, "drop zone"),
    "exit": Style("#1f5fbf", 2, "exits"),
    "landing": Style("#ff8c00", 2, "landings"),
    "ellipse": Style("#ff8c00", 1, "footprint ellipses"),
    "separation": Style("#1f5fbf", 1, "half the separation about each opening"),
    "wind": Style("#1010a0", 3, "mean wind"),
    "ground_track": Style("#1f5fbf", 3, "ground track"),
    "deploy": Style("#8000a0", 2, "deploy"),
    "mean": Style("#d00000", 2, "mean landing point"),
    "opening": Style("#1f5fbf", 2, "canopy opening"),
    "guided_track": Style("#1f5fbf", 3, "guided track"),
    "miss": Style("#d00000", 2, "miss to the target"),
    "reachable_area": Style("#2e8b57", 2, "reachable area"),
    "no_steering": Style("#2e8b57", 2, "the wind's drift alone"),
    "sweep_carp": Style("#a000a0", 2, "release points over the forecast's times"),
    "sweep_path": Style("#a000a0", 1, "release point through the times"),
}


def style(kind: str) -> Style:
    """The :data:`STYLE` of a kind of feature (a plain grey line for a kind it does not list)."""
    return STYLE.get(kind, Style("#333333", 2, kind.replace("_", " ")))


def write_kml(features: Sequence[MapFeature], path: str | Path | Target, name: str = "paratrooper") -> None:
    """Write the features as KML for Google Earth with simplekml, one folder per kind, atomically."""
    import simplekml

    from paratrooper.io.files import atomic_write

    kml = simplekml.Kml(name=name)
    folders: dict[str, Any] = {}
    for f in features:
        folder = folders.get(f.kind)
        if folder is None:
            folder = folders[f.kind] = kml.newfolder(name=style(f.kind).title)
        look = style(f.kind)
        colour, width = look.kml_colour, look.weight
        description = "\n".join(f"{k}: {_text(v)}" for k, v in f.properties.items())
        kind, coordinates = cut_geometry(f)  # a line or polygon across the 180° meridian: one piece each side
        if kind == "Point":
            point = folder.newpoint(name=f.name, coords=[tuple(coordinates)], description=description)
            point.style.iconstyle.color = colour
            continue
        single = not kind.startswith("Multi")
        holder = folder if single else folder.newmultigeometry(name=f.name, description=description)
        for part in [coordinates] if single else coordinates:
            if kind.endswith("LineString"):
                item = holder.newlinestring(coords=[tuple(c) for c in part])
            else:
                item = holder.newpolygon(outerboundaryis=[tuple(c) for c in part[0]])
        drawn = item if single else holder
        if single:
            drawn.name, drawn.description = f.name, description
        drawn.style.linestyle.color = colour
        drawn.style.linestyle.width = width
        if kind.endswith("Polygon"):
            drawn.style.polystyle.color = "40" + colour[2:]
    text = kml.kml()
    atomic_write(path, lambda fh: fh.write(text))


def _text(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def jump_features(result: Any, frame: TrackFrame) -> list[MapFeature]:
    """A simulated jump on the map: its ground track, exit, deploy and landing points."""
    # a JumpResult (simulate) by what it has: this module lies below the results it maps
    if not all(hasattr(result, name) for name in ("x", "z", "y", "jump", "deploy", "landing")):
        raise TypeError(f"result must be a JumpResult (simulate), got {kind_shown(result)}")
    check_kind(frame, TrackFrame, "frame", "a TrackFrame")
    lat, lon = frame.to_geodetic(result.x, result.z)
    out = [
        feature("ground_track", "LineString", lat, lon, "ground track", jump=result.jump.name),
        feature("exit", "Point", [frame.origin.lat], [frame.origin.lon], "exit", altitude=float(result.y[0])),
    ]
    if result.deploy is not None:
        d = result.deploy
        la, lo = frame.to_geodetic(d.x, d.z)
        out.append(feature("deploy", "Point", la, lo, "deploy", t=d.t, altitude=d.y, trigger=d.trigger))
    if result.landing is not None:
        land = result.landing
        la, lo = frame.to_geodetic(land.x, land.z)
        out.append(feature("landing", "Point", la, lo, "landing", t=land.t, speed=land.speed, drift=land.drift))
    return out
