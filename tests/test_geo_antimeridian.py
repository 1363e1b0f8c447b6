"""Positions, GeoJSON and the HTML map across the 180° meridian and near the poles.

Positions are checked against geographiclib (Karney's own Python code,
independent of PROJ's C port that the package calls through pyproj); the
cut of a line at the antimeridian against geographiclib's geodesic line and
a root search of its own; a cut polygon's area against the uncut one.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic
from numpy.testing import assert_allclose

from paratrooper.cli.main import main
from paratrooper.errors import ParameterError
from paratrooper.io.geo import (
    GeoPoint,
    TrackFrame,
    cut_at_antimeridian,
    cut_ring_at_antimeridian,
    east_north,
    ellipse_points,
    feature,
    from_east_north,
    inside,
    to_geojson,
    unwrapped,
)
from paratrooper.plotting.maps import arrow_head, map_centre, plan_map

WGS84 = Geodesic.WGS84
#: Places where a naive longitude or azimuth goes wrong: both sides of the antimeridian, near both poles.
ORIGINS = [(45.0, 179.99), (-33.0, -179.995), (0.0, 180.0), (88.9, 10.0), (-88.9, -170.0), (45.0, 7.0)]


@pytest.mark.parametrize(("lat", "lon"), ORIGINS)
def test_frame_positions_agree_with_geographiclib(lat, lon):
    frame = TrackFrame(GeoPoint(lat, lon), 30.0)
    x = np.array([0.0, 1500.0, -2500.0, 20000.0, 300.0])
    z = np.array([0.0, 700.0, 400.0, -5000.0, -9000.0])
    la, lo = frame.to_geodetic(x, z)
    for i in range(1, x.size):
        g = WGS84.Direct(lat, lon, 30.0 + np.degrees(np.arctan2(z[i], x[i])), float(np.hypot(x[i], z[i])))
        assert la[i] == pytest.approx(g["lat2"], abs=1e-11)
        # the same longitude, written from -180 to 180
        assert (lo[i] - g["lon2"] + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-11)
        assert -180.0 <= lo[i] < 180.0
    back_x, back_z = frame.from_geodetic(la, lo)
    assert_allclose(back_x, x, atol=1e-6)  # a micrometre: the geodesic is solved to nanometres
    assert_allclose(back_z, z, atol=1e-6)


@pytest.mark.parametrize(("lat", "lon"), ORIGINS)
def test_east_north_is_the_azimuthal_equidistant_frame(lat, lon):
    origin = GeoPoint(lat, lon)
    g = WGS84.Direct(lat, lon, 250.0, 3000.0)
    east, north = east_north(origin, g["lat2"], g["lon2"])
    assert float(np.hypot(east, north)) == pytest.approx(3000.0, abs=1e-6)
    assert float(np.degrees(np.arctan2(east, north))) % 360.0 == pytest.approx(250.0, abs=1e-9)
    la, lo = from_east_north(origin, east, north)
    assert float(la) == pytest.approx(g["lat2"], abs=1e-11)
    assert (float(lo) - g["lon2"] + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-11)


def _crossing_latitude(lat0, lon0, lat1, lon1):
    """Where geographiclib's geodesic from point 0 to point 1 meets the 180° meridian: bisection on its arc."""
    line = WGS84.InverseLine(lat0, lon0, lat1, lon1)
    low, high = 0.0, line.s13
    for _ in range(80):
        mid = 0.5 * (low + high)
        lon = line.Position(mid, Geodesic.LONGITUDE | Geodesic.LATITUDE | Geodesic.LONG_UNROLL)["lon2"]
        if (lon - 180.0) * (lon0 + ((lon1 - lon0 + 180.0) % 360.0 - 180.0) - 180.0) < 0.0:
            low = mid
        else:
            high = mid
    return line.Position(0.5 * (low + high))["lat2"]


def test_a_line_across_the_antimeridian_is_cut_on_the_geodesic():
    lat, lon = [45.0, 45.01, 45.03], [179.98, -179.99, -179.95]
    pieces = cut_at_antimeridian(lat, lon)
    assert len(pieces) == 2
    assert pieces[0][0] == [179.98, 45.0]
    assert pieces[0][-1][0] == 180.0
    assert pieces[1][0][0] == -180.0
    assert pieces[1][-1] == [-179.95, 45.03]
    crossing = _crossing_latitude(45.0, 179.98, 45.01, -179.99)
    assert pieces[0][-1][1] == pytest.approx(crossing, abs=1e-12)
    assert pieces[1][0][1] == pieces[0][-1][1]


def test_a_line_that_stays_on_one_side_is_one_piece():
    assert cut_at_antimeridian([1.0, 2.0], [179.0, 179.5]) == [[[179.0, 1.0], [179.5, 2.0]]]


def test_a_westward_crossing_is_cut_the_other_way():
    pieces = cut_at_antimeridian([10.0, 10.0], [-179.99, 179.99])
    assert [p[-1][0] for p in pieces] == [-180.0, 179.99]
    assert pieces[1][0][0] == 180.0


def test_a_polygon_across_the_antimeridian_becomes_two_that_cover_it():
    import shapely

    frame = TrackFrame(GeoPoint(-20.0, 179.995), 0.0)
    ring = ellipse_points((0.0, 0.0), np.diag([600.0**2, 300.0**2]), 2.0)
    lat, lon = frame.to_geodetic(ring[:, 0], ring[:, 1])
    rings = cut_ring_at_antimeridian(list(lat), list(lon))
    assert len(rings) == 2
    for r in rings:
        assert r[0] == r[-1]
        longitudes = [p[0] for p in r]
        assert max(longitudes) - min(longitudes) < 1.0  # no edge round the globe
    whole = shapely.Polygon(np.column_stack([unwrapped(lon, 180.0), lat])).area
    parts = sum(shapely.Polygon([(unwrapped(x, 180.0), y) for x, y in r]).area for r in rings)
    assert parts == pytest.approx(whole, rel=1e-9)


def test_a_cap_is_one_valid_polygon_wherever_its_ring_begins():
    # measured before: a ring begun at -135° gave two parts sharing the meridian -135 (shapely: self-intersection)
    import shapely

    rings = cut_ring_at_antimeridian([80.0] * 5, [-135.0, -45.0, 45.0, 135.0, -135.0])
    assert len(rings) == 1
    assert shapely.Polygon(rings[0]).is_valid


@pytest.mark.parametrize(("lat", "pole"), [(80.0, 90.0), (-80.0, -90.0)])
def test_a_ring_round_a_pole_bounds_the_cap_beyond_it(lat, pole):
    # measured before: the ring round the pole vanished ([]) without a word
    import shapely

    rings = cut_ring_at_antimeridian([lat] * 5, [10.0, 100.0, -170.0, -80.0, 10.0])
    cap = shapely.union_all([shapely.Polygon(r) for r in rings])
    # the cap between the ring's latitude and the pole, over every longitude: 360° × 10° on the map
    assert cap.area == pytest.approx(3600.0, rel=1e-12)
    assert cap.contains(shapely.Point(0.0, (lat + pole) / 2))
    assert not cap.contains(shapely.Point(0.0, lat - np.sign(lat) * 5.0))


@pytest.mark.parametrize("cut", [cut_at_antimeridian, cut_ring_at_antimeridian])
@pytest.mark.parametrize(
    ("lat", "lon", "said"),
    [
        ([0.0, np.nan], [179.0, -179.0], r"^lat: must be finite and from -90 to 90 \[degrees\], got lat\[1\] = nan$"),
        ([0.0, 0.0], [179.0, 540.0], r"^lon: must be finite and from -180 to 180 \[degrees\], got lon\[1\] = 540.0$"),
        ([0.0, 0.0], [179.0], r"^lon: must hold one longitude per latitude \(2\), got 1$"),
    ],
    ids=["nan", "beyond 180", "lengths"],
)
def test_the_cuts_refuse_positions_that_are_not_on_the_earth(cut, lat, lon, said):
    # measured before: NaN written as null inside a position, a longitude of 540 written as it was
    with pytest.raises(ParameterError, match=said):
        cut(lat, lon)


def test_a_ring_that_crosses_itself_across_the_antimeridian_is_cut_not_an_internal_error():
    import shapely

    # the bow tie a reachable area's boundary made when one of its points was solved 45 deg ahead
    # of its direction: GEOS's intersection raised a TopologyException on it
    lat = [45.0095, 44.9966, 44.9871, 45.0000, 45.0036, 45.0130, 45.0095]
    lon = [-179.9875, -179.9826, -179.9959, -179.9820, 179.9809, 179.9942, -179.9875]
    rings = cut_ring_at_antimeridian(lat, lon)
    assert rings
    for r in rings:
        assert r[0] == r[-1]
        assert shapely.Polygon(r).is_valid  # each piece a simple ring on its own side
        assert all(-180.0 <= x <= 180.0 for x, _ in r)


@pytest.mark.parametrize("lon0", [7.0, 179.995], ids=["one-ring", "cut-at-the-antimeridian"])
@pytest.mark.parametrize("clockwise", [True, False])
def test_geojson_polygons_wind_counterclockwise(lon0, clockwise):
    # RFC 7946, section 3.1.6: an exterior ring follows the right-hand rule (shapely says which way it winds)
    import shapely

    frame = TrackFrame(GeoPoint(-20.0, lon0), 0.0)
    ring = ellipse_points((0.0, 0.0), np.diag([600.0**2, 300.0**2]), 2.0)
    lat, lon = frame.to_geodetic(ring[:, 0], ring[:, 1])
    if clockwise != (not shapely.LinearRing(np.column_stack([unwrapped(lon, 180.0), lat])).is_ccw):
        lat, lon = lat[::-1], lon[::-1]
    geometry = to_geojson([feature("area", "Polygon", list(lat), list(lon), "area")])["features"][0]["geometry"]
    polygons = [geometry["coordinates"]] if geometry["type"] == "Polygon" else geometry["coordinates"]
    assert len(polygons) == (1 if lon0 == 7.0 else 2)
    assert [shapely.LinearRing(p[0]).is_ccw for p in polygons] == [True] * len(polygons)


@pytest.mark.parametrize("lon0", [7.0, 179.995], ids=["one-piece", "cut-at-the-antimeridian"])
def test_an_ellipse_of_no_area_is_written_as_its_line_not_an_invalid_polygon(lon0):
    # landings that spread along one line only (one varied wind component): the ellipse's minor axis is 0
    import shapely
    from shapely.geometry import shape

    frame = TrackFrame(GeoPoint(-20.0, lon0), 90.0)  # the major axis east-west, across 180° in the second case
    ring = ellipse_points((0.0, 0.0), np.diag([600.0**2, 0.0]), 2.0)
    lat, lon = frame.to_geodetic(ring[:, 0], ring[:, 1])
    geometry = to_geojson([feature("ellipse", "Polygon", list(lat), list(lon), "2-sigma")])["features"][0]["geometry"]
    assert geometry["type"] == ("LineString" if lon0 == 7.0 else "MultiLineString")
    assert shapely.is_valid(shape(geometry))
    pieces = [geometry["coordinates"]] if geometry["type"] == "LineString" else geometry["coordinates"]
    # every vertex of the ring is kept (a cut adds its crossing points to both pieces)
    assert sum(len(p) for p in pieces) >= len(ring)


def test_geojson_of_a_crossing_track_is_a_multilinestring_without_a_jump():
    frame = TrackFrame(GeoPoint(45.0, -179.995), 90.0)
    lat, lon = frame.to_geodetic(np.linspace(-3000.0, 1000.0, 41), np.zeros(41))
    data = to_geojson([feature("track", "LineString", lat, lon, "track")])
    geometry = data["features"][0]["geometry"]
    assert geometry["type"] == "MultiLineString"
    for piece in geometry["coordinates"]:
        steps = np.abs(np.diff([p[0] for p in piece]))
        assert steps.max() < 0.01
        assert [p[0] for p in piece if not -180.0 <= p[0] <= 180.0] == []


def _kml_lines(path) -> dict[str, list[list[tuple[float, float]]]]:
    """Every placemark's lines and rings in a KML file, by name, read with ElementTree (not simplekml)."""
    import xml.etree.ElementTree as ET

    ns = {"k": "http://www.opengis.net/kml/2.2"}
    out: dict[str, list[list[tuple[float, float]]]] = {}
    for mark in ET.parse(path).getroot().iter("{http://www.opengis.net/kml/2.2}Placemark"):
        name = mark.findtext("k:name", namespaces=ns)
        for coordinates in mark.iter("{http://www.opengis.net/kml/2.2}coordinates"):
            points = [tuple(map(float, c.split(",")[:2])) for c in coordinates.text.split()]
            out.setdefault(name, []).append(points)
    return out


def test_kml_of_a_crossing_line_and_polygon_is_cut_as_the_geojson_is(tmp_path):
    """KML of lines and polygons across the 180° meridian: the GeoJSON's pieces, each within 1° of longitude."""
    pytest.importorskip("simplekml")
    from paratrooper.io.geo import write_kml

    frame = TrackFrame(GeoPoint(45.0, -179.995), 90.0)
    lat, lon = frame.to_geodetic(np.linspace(-3000.0, 1000.0, 41), np.zeros(41))
    ring = ellipse_points((0.0, 0.0), np.diag([600.0**2, 300.0**2]), 2.0)
    rlat, rlon = frame.to_geodetic(ring[:, 0], ring[:, 1])
    near = TrackFrame(GeoPoint(45.0, 7.0), 90.0)
    nlat, nlon = near.to_geodetic(np.linspace(0.0, 1000.0, 5), np.zeros(5))
    features = [
        feature("track", "LineString", lat, lon, "track"),
        feature("ellipse", "Polygon", rlat, rlon, "ellipse"),
        feature("ground_track", "LineString", nlat, nlon, "uncut"),
    ]
    write_kml(features, tmp_path / "p.kml")
    drawn = _kml_lines(tmp_path / "p.kml")
    geojson = {f["properties"]["name"]: f["geometry"] for f in to_geojson(features)["features"]}
    assert len(drawn["track"]) == 2
    assert len(drawn["ellipse"]) == 2
    assert len(drawn["uncut"]) == 1
    for name, pieces in drawn.items():
        for piece in pieces:
            longitudes = [p[0] for p in piece]
            assert max(longitudes) - min(longitudes) < 1.0, name  # no edge round the globe
    track = geojson["track"]["coordinates"]
    assert [[list(p) for p in piece] for piece in drawn["track"]] == track
    assert drawn["track"][0][-1][0] == 180.0
    assert drawn["track"][1][0][0] == -180.0


def test_the_one_point_in_polygon_rule_counts_the_boundary_in():
    square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    got = inside(square, [0.5, 1.5, 0.5, 1.0, 0.0], [0.5, 0.5, -0.1, 0.5, 0.0])
    assert got.tolist() == [True, False, False, True, True]


# --- the HTML map --------------------------------------------------------------------------------


def _features_across():
    frame = TrackFrame(GeoPoint(45.0, -179.995), 90.0)
    target = frame.to_geodetic(0.0, 0.0)
    return [
        feature("track", "LineString", *frame.to_geodetic(np.linspace(-6000, 2000, 9), np.zeros(9)), "track"),
        feature("carp", "Point", *frame.to_geodetic(-900.0, 0.0), "CARP"),
        feature("target", "Point", *target, "target"),
        feature("wind", "LineString", *frame.to_geodetic([-600.0, 0.0], [0.0, 0.0]), "wind"),
    ]


def test_the_map_is_drawn_about_its_drop_the_short_way_round():
    features = _features_across()
    centre = map_centre(features)
    assert centre == pytest.approx(features[1].lon[0])  # the CARP, west of 180
    for f in features:
        lon = unwrapped(f.lon, centre)
        np.testing.assert_array_less(np.abs(lon - centre), 1.0, err_msg=f.kind)


def test_the_wind_arrow_points_the_way_the_wind_blows():
    wind = _features_across()[3]  # blowing east, toward the target, across 180
    lon = unwrapped(wind.lon, wind.lon[0])
    tip, left, right = arrow_head(list(zip(wind.lat, lon, strict=True)))
    assert tip[1] > wind.lon[0]  # east of the arrow's start
    assert tip[1] > left[1]
    assert tip[1] > right[1]


def test_the_map_names_no_host_but_the_tiles_and_the_attribution_links():
    from paratrooper.plotting.maps import map_html

    page = map_html(plan_map(_features_across(), "across"))
    hosts = set(re.findall(r"url\(\s*['\"]?(https?://[^/'\")]+)", page))
    assert hosts == set()  # a style sheet's font or image from a CDN (Bootstrap's glyphicons were)
    assert "tile.openstreetmap.org" in page


def test_the_maps_bounds_hold_the_drop_not_the_globe():
    html = plan_map(_features_across(), "across").get_root().render()
    south_west, north_east = re.search(r"fitBounds\(\s*(\[\[.*?\]\])", html, re.S).group(1).split("], [")
    west = float(south_west.split(",")[1])
    east = float(north_east.split(",")[1].rstrip("]"))
    assert 0.0 < east - west < 0.05  # a few kilometres, not 360 degrees
    assert west < 180.0 < east  # across the meridian, as one span


@pytest.mark.slow
def test_a_plan_across_the_antimeridian_writes_cut_lines_and_a_map_of_the_drop(tmp_path, capsys):
    geojson, page = tmp_path / "p.geojson", tmp_path / "p.html"
    argv = ["plan", "--target-at", "45", "-179.995", "--heading", "90", "--wind-x", "10", "--drag-law", "vector"]
    argv += ["--fidelity", "fast", "--geojson", str(geojson), "--map", str(page)]
    assert main(argv) == 0
    features = json.loads(geojson.read_text())["features"]
    kinds = {f["properties"]["kind"]: f["geometry"]["type"] for f in features}
    assert kinds["track"] == "MultiLineString"
    assert kinds["wind"] == "MultiLineString"
    for f in features:
        g = f["geometry"]
        lines = {"LineString": [g["coordinates"]], "MultiLineString": g["coordinates"]}.get(g["type"], [])
        for line in lines:
            assert np.abs(np.diff([p[0] for p in line])).max() < 1.0
    html = page.read_text()
    box = re.search(r"fitBounds\(\s*\[\[([^\]]*)\], \[([^\]]*)\]\]", html)
    west, east = float(box.group(1).split(",")[1]), float(box.group(2).split(",")[1])
    assert 0.0 < east - west < 0.1


@pytest.mark.slow
def test_a_map_across_the_antimeridian_loads_offline_and_draws_every_shape(tmp_path):
    from paratrooper.plotting.maps import write_map

    from .test_plan_map import CHROMIUM, loaded

    if CHROMIUM is None:
        pytest.skip("needs Debian's chromium (apt-get install -y chromium) to load the map")
    features = _features_across()
    page = tmp_path / "across.html"
    write_map(features, page, "across")
    errors, shapes, _ = loaded(page.read_text(), tmp_path)
    assert errors == []
    assert shapes == len(features) + 1  # the wind arrow has a head


def test_a_sliver_of_an_ellipse_across_180_degrees_is_its_whole_line():
    # 8 landings along one line: an ellipse 1024 m long and a tenth of a millimetre wide, cut as a polygon at
    # 180°, lost everything but a stub west of the meridian
    from paratrooper.io.geo import GeoPoint, TrackFrame, cut_geometry, ellipse_points, feature

    frame = TrackFrame(GeoPoint(45.0, 179.99), 90.0)
    ring = ellipse_points((1000.0, 0.0), np.diag([170.8**2, 1e-4**2]), 3)
    lat, lon = frame.to_geodetic(ring[:, 0], ring[:, 1])
    kind, pieces = cut_geometry(feature("ellipse", "Polygon", lat, lon, "3-sigma ellipse"))
    assert kind == "MultiLineString"
    east = [p for piece in pieces for p in piece if p[0] > 0]
    west = [p for piece in pieces for p in piece if p[0] < 0]
    # the line's two ends, 3 x 170.8 m either side of the mean at 1000 m east of 179.99 (geographiclib by hand:
    # 1 m of longitude at 45° is 1 / 78846.8 degrees)
    assert min(p[0] for p in east) == pytest.approx(179.99 + (1000.0 - 512.4) / 78846.8 * 1.0, abs=2e-5)
    assert max(p[0] for p in west) == pytest.approx(179.99 + (1000.0 + 512.4) / 78846.8 - 360.0, abs=2e-5)


def test_a_drop_zone_cut_at_the_antimeridian_reads_back_as_one_zone(tmp_path):
    # measured before: the package's own MultiPolygon drop zone refused as "--dz-polygon: must hold exactly
    # one Polygon feature, found 0"
    import shapely

    from paratrooper.io.geo import read_polygon

    lon = [179.9, -179.9, -179.9, 179.9, 179.9]
    lat = [-20.1, -20.1, -19.9, -19.9, -20.1]
    parts = cut_ring_at_antimeridian(lat, lon)
    assert len(parts) == 2
    path = tmp_path / "dz.geojson"
    feature = {
        "type": "Feature",
        "properties": {},
        "geometry": {"type": "MultiPolygon", "coordinates": [[p] for p in parts]},
    }
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [feature]}))
    zone = read_polygon(path)
    joined = shapely.Polygon([(unwrapped(p.lon, 180.0), p.lat) for p in zone])
    whole = shapely.Polygon(np.column_stack([unwrapped(lon, 180.0), lat]))
    assert joined.symmetric_difference(whole).area == pytest.approx(0.0, abs=1e-12)


def test_a_multipolygon_of_zones_apart_is_no_drop_zone(tmp_path):
    from paratrooper.io.geo import read_polygon

    square = lambda x: [[x, 0.0], [x + 0.1, 0.0], [x + 0.1, 0.1], [x, 0.1], [x, 0.0]]  # noqa: E731
    path = tmp_path / "dz.geojson"
    path.write_text(json.dumps({"type": "MultiPolygon", "coordinates": [[square(7.0)], [square(8.0)]]}))
    with pytest.raises(ParameterError, match="its parts are not one"):
        read_polygon(path)


def test_a_ring_across_the_antimeridian_leaves_no_sliver_of_no_area():
    # a reachable area's boundary about an opening at (10, 179.999) with an east wind of 2 m/s (its 8
    # farthest flights): measured before, a third polygon of 1e-28 degrees² beside the two halves,
    # left where the unwrapped ring was not quite closed again
    import shapely

    lat = [10.00385305442857, 10.003045862088111, 10.001116387117571, 9.999205945795271, 9.998420531420086]
    lat += [9.999205945795271, 10.001116387117571, 10.003045862088024, 10.00385305442857]
    lon = [179.99900000000002, -179.99903044650648, -179.99822252026038, -179.9990185117332, 179.99892421764326]
    lon += [179.9970185117332, 179.9962225202604, 179.99703044650647, 179.99900000000002]
    rings = cut_ring_at_antimeridian(lat, lon)
    assert len(rings) == 2
    whole = shapely.Polygon(np.column_stack([unwrapped(lon, 180.0), lat])).area
    parts = sum(shapely.Polygon([(unwrapped(x, 180.0), y) for x, y in r]).area for r in rings)
    assert parts == pytest.approx(whole, rel=1e-9)


@pytest.mark.parametrize(
    ("lat", "lon", "pieces"),
    [
        ([10.0, 10.0], [180.0, -179.0], [[[-180.0, 10.0], [-179.0, 10.0]]]),
        ([10.0, 10.0], [179.0, -180.0], [[[179.0, 10.0], [180.0, 10.0]]]),
        ([10.0, 10.0, 10.0], [179.0, -180.0, 179.5], [[[179.0, 10.0], [180.0, 10.0], [179.5, 10.0]]]),
        ([10.0, 11.0], [180.0, -180.0], [[[180.0, 10.0], [180.0, 11.0]]]),
    ],
    ids=["from the meridian", "to the meridian", "touching it", "along it"],
)
def test_a_line_with_a_vertex_on_the_meridian_has_no_piece_of_one_point(lat, lon, pieces):
    # measured before: [[180, 10], [180, 10]] (a piece of no length) and, along the meridian, two
    # pieces jumping 360 degrees
    assert cut_at_antimeridian(lat, lon) == pieces


def test_the_cut_writes_python_floats_that_json_can_write():
    # measured before: np.float32 positions passed through, and json.dumps could not write them
    pieces = cut_at_antimeridian(np.float32([10.0, 10.0]), np.float32([179.0, -179.0]))
    json.dumps(pieces)
    assert {type(v) for piece in pieces for position in piece for v in position} == {float}


def test_a_ring_of_two_points_is_refused_naming_it():
    # measured before: shapely's ValueError "A linearring requires at least 4 coordinates"
    with pytest.raises(ParameterError, match="^lat: a ring must have at least 3 distinct vertices, got 2 positions$"):
        cut_ring_at_antimeridian([0.0, 0.0], [179.0, -179.0])


@pytest.mark.parametrize(
    ("lon", "side"), [([170.0, -180.0, -180.0, 170.0], 180.0), ([-170.0, 180.0, 180.0, -170.0], -180.0)]
)
def test_a_ring_with_vertices_on_the_meridian_writes_them_on_its_side(lon, side):
    # measured before: the box from 170 to -180 was written [[170, 0], [170, 10], [-180, 10], [-180, 0]],
    # 350 degrees wide on any RFC 7946 map
    rings = cut_ring_at_antimeridian([0.0, 0.0, 10.0, 10.0], lon)
    assert len(rings) == 1
    assert sorted({x for x, _ in rings[0]}) == sorted({lon[0], side})


def test_a_line_of_one_position_is_written_as_its_point():
    # measured before: a LineString of one position, which RFC 7946 (section 3.1.4) does not allow
    from paratrooper.io.geo import feature, to_geojson

    geometry = to_geojson([feature("path", "LineString", [45.0], [7.0], "x")])["features"][0]["geometry"]
    assert geometry == {"type": "Point", "coordinates": [7.0, 45.0]}
