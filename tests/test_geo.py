"""Local metres on the ellipsoid, against geographiclib; drop-zone polygons; GeoJSON and KML."""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper import ParameterError
from paratrooper.io.geo import (
    GeoPoint,
    TrackFrame,
    along_track,
    check_heading,
    check_latitude,
    check_longitude,
    feature,
    inverse,
    metres_per_degree,
    read_polygon,
    to_geojson,
    write_geojson,
    write_kml,
)

WGS84 = Geodesic.WGS84
#: The contract: positions and distances within 1 cm over 20 km.
TOL = 0.01
#: Origins from the equator to 80° and across the antimeridian.
ORIGINS = [
    GeoPoint(0.0, 0.0),
    GeoPoint(45.0, 7.0),
    GeoPoint(-33.9, 151.2),
    GeoPoint(64.1, -21.9),
    GeoPoint(80.0, 179.9),
]
#: Local points (x, z) up to 20 km from the origin, in every direction.
RADII = np.array([1.0, 150.0, 2500.0, 9000.0, 20000.0])
ANGLES = np.radians(np.arange(0.0, 360.0, 22.5))
X = (RADII[:, None] * np.cos(ANGLES)).ravel()
Z = (RADII[:, None] * np.sin(ANGLES)).ravel()


@pytest.mark.parametrize("origin", ORIGINS, ids=str)
@pytest.mark.parametrize("heading", [0.0, 30.0, 271.5])
def test_local_points_are_geodesic_distance_and_azimuth_from_the_origin(origin, heading):
    lat, lon = TrackFrame(origin, heading).to_geodetic(X, Z)
    for x, z, la, lo in zip(X, Z, lat, lon):
        g = WGS84.Inverse(origin.lat, origin.lon, la, lo)
        assert g["s12"] == pytest.approx(math.hypot(x, z), abs=TOL)
        expected = heading + math.degrees(math.atan2(z, x))
        # the azimuth error, as a distance at the point
        assert math.radians((g["azi1"] - expected + 180) % 360 - 180) * g["s12"] == pytest.approx(0.0, abs=TOL)


@pytest.mark.parametrize("origin", ORIGINS, ids=str)
def test_local_points_land_where_geographiclib_puts_them(origin):
    heading = 47.0
    lat, lon = TrackFrame(origin, heading).to_geodetic(X, Z)
    for x, z, la, lo in zip(X, Z, lat, lon):
        g = WGS84.Direct(origin.lat, origin.lon, heading + math.degrees(math.atan2(z, x)), math.hypot(x, z))
        assert WGS84.Inverse(la, lo, g["lat2"], g["lon2"])["s12"] == pytest.approx(0.0, abs=TOL)


@pytest.mark.parametrize("origin", ORIGINS, ids=str)
def test_round_trip_within_a_centimetre(origin):
    frame = TrackFrame(origin, 123.0)
    x, z = frame.from_geodetic(*frame.to_geodetic(X, Z))
    error = np.hypot(x - X, z - Z)
    assert float(error.max()) < TOL


def test_inverse_matches_geographiclib():
    a = GeoPoint(45.0, 7.0)
    lat = np.array([45.1, 44.9, 45.0, 45.17])
    lon = np.array([7.0, 7.2, 6.75, 7.21])
    d, az = inverse(a, lat, lon)
    for di, ai, la, lo in zip(d, az, lat, lon):
        g = WGS84.Inverse(a.lat, a.lon, la, lo)
        assert di == pytest.approx(g["s12"], abs=TOL)
        assert ai == pytest.approx(g["azi1"] % 360, abs=1e-7)


@pytest.mark.parametrize("lat", [-89.0, -33.9, 0.0, 45.0, 61.9, 89.0])
@pytest.mark.parametrize("axis", [0, 1])
def test_the_metres_of_a_degree_are_geographiclibs_over_a_small_step(lat, axis):
    # a microdegree's geodesic, against the closed form of the meridian and the parallel's radii
    step = 1e-6
    to = (lat + step, 10.0) if axis == 0 else (lat, 10.0 + step)
    expected = WGS84.Inverse(lat, 10.0, *to)["s12"] / step
    assert metres_per_degree(np.array([lat]))[axis][0] == pytest.approx(expected, rel=1e-6)


def test_along_track_follows_the_geodesic_and_turns_with_it():
    origin, heading = GeoPoint(45.0, 7.0), 60.0
    s = np.array([-20000.0, -500.0, 0.0, 700.0, 20000.0])
    lat, lon, track = along_track(origin, heading, s)
    for si, la, lo, tr in zip(s, lat, lon, track):
        g = WGS84.Direct(origin.lat, origin.lon, heading, si)
        assert WGS84.Inverse(la, lo, g["lat2"], g["lon2"])["s12"] == pytest.approx(0.0, abs=TOL)
        assert tr == pytest.approx(g["azi2"] % 360, abs=1e-7)
    # over 20 km at 45° the track turns by Δλ·sin φ (here about 0.15°): it is not held constant
    assert abs(track[-1] - heading) > 0.1


@pytest.mark.parametrize(
    ("check", "bad"),
    [(check_latitude, 90.5), (check_latitude, -91), (check_longitude, 180.01), (check_heading, 360.5)],
)
def test_angles_out_of_range_are_refused(check, bad):
    with pytest.raises(ParameterError, match="--x: must be"):
        check("--x", bad)
    with pytest.raises(ParameterError, match="^--x: must be .*, got nan$"):
        check("--x", math.nan)


def write(path, data):
    path.write_text(json.dumps(data))
    return path


SQUARE = [[7.0, 45.0], [7.01, 45.0], [7.01, 45.01], [7.0, 45.01], [7.0, 45.0]]


def test_polygon_from_each_geojson_layout(tmp_path):
    geometry = {"type": "Polygon", "coordinates": [SQUARE]}
    layouts = [
        geometry,
        {"type": "Feature", "properties": {}, "geometry": geometry},
        {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": geometry}]},
    ]
    for i, data in enumerate(layouts):
        points = read_polygon(write(tmp_path / f"{i}.geojson", data))
        assert [(p.lon, p.lat) for p in points] == [tuple(c) for c in SQUARE[:-1]]


@pytest.mark.parametrize(
    ("ring", "message"),
    [
        (SQUARE[:-1], "must close"),
        ([[7.0, 45.0], [7.01, 45.0], [7.0, 45.0]], "at least 3 distinct points"),
        ([[7.0, 45.0], [7.01, 95.0], [7.01, 45.01], [7.0, 45.0]], "latitude: must be a latitude"),
        ([[7.0, 45.0], "x", [7.01, 45.01], [7.0, 45.0]], r"must be \[longitude, latitude\]"),
    ],
)
def test_bad_polygons_are_refused(tmp_path, ring, message):
    path = write(tmp_path / "dz.geojson", {"type": "Polygon", "coordinates": [ring]})
    with pytest.raises(ParameterError, match=message) as info:
        read_polygon(path, "--dz-polygon")
    assert info.value.parameter.startswith("--dz-polygon")


def test_a_polygon_with_a_hole_is_refused_not_read_as_its_outer_ring(tmp_path):
    hole = [[7.002, 45.002], [7.008, 45.002], [7.008, 45.008], [7.002, 45.008], [7.002, 45.002]]
    path = write(tmp_path / "dz.geojson", {"type": "Polygon", "coordinates": [SQUARE, hole]})
    with pytest.raises(ParameterError, match="with holes") as info:
        read_polygon(path, "--dz-polygon")
    assert info.value.parameter == "--dz-polygon"


def test_unreadable_polygon_files(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        read_polygon(tmp_path / "none.geojson")
    bad = tmp_path / "bad.geojson"
    bad.write_text("{not json")
    with pytest.raises(ParameterError, match="is not JSON"):
        read_polygon(bad)
    two = write(tmp_path / "two.geojson", {"type": "FeatureCollection", "features": []})
    with pytest.raises(ParameterError, match="exactly one Polygon"):
        read_polygon(two)


NO_GEOMETRY = {"type": "Feature", "properties": {}, "geometry": None}


def test_a_feature_without_a_geometry_is_said_to_have_none(tmp_path):
    # measured before: "'…/feat_nogeom.geojson' must hold a GeoJSON object", as if the file were not GeoJSON
    path = write(tmp_path / "feat_nogeom.geojson", NO_GEOMETRY)
    with pytest.raises(ParameterError) as info:
        read_polygon(path, "--dz-polygon")
    assert str(info.value) == (
        f"--dz-polygon: {str(path)!r} holds a Feature with no geometry (null): a drop zone needs a Polygon or "
        "MultiPolygon geometry"
    )


def test_a_feature_of_another_geometry_names_it(tmp_path):
    # measured before: "must hold a GeoJSON Polygon, MultiPolygon, Feature or FeatureCollection, got 'Point'",
    # of a file that holds a Feature
    point = {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [7.0, 45.0]}}
    with pytest.raises(
        ParameterError, match="holds a Feature whose geometry is not a Polygon or MultiPolygon, got 'Point'$"
    ):
        read_polygon(write(tmp_path / "point.geojson", point))


def test_a_collection_of_features_without_geometries_says_so(tmp_path):
    # measured before: "must hold exactly one Polygon feature, found 0", not saying why none was found
    path = write(tmp_path / "fc.geojson", {"type": "FeatureCollection", "features": [NO_GEOMETRY, NO_GEOMETRY]})
    with pytest.raises(
        ParameterError, match=r"exactly one Polygon or MultiPolygon feature, found 0 \(2 features have no geometry\)$"
    ):
        read_polygon(path)


@pytest.mark.parametrize("features", [[{"type": "Feature", "geometry": [1]}], 5])
def test_a_collection_of_features_that_are_not_geojson_objects_is_refused(tmp_path, features):
    # measured before: AttributeError "'list' object has no attribute 'get'", TypeError "'float' object is not
    # iterable"
    path = write(tmp_path / "fc.geojson", {"type": "FeatureCollection", "features": features})
    with pytest.raises(ParameterError, match="must hold exactly one Polygon or MultiPolygon feature, found 0$"):
        read_polygon(path)


def test_geojson_is_strict_and_lon_lat(tmp_path):
    features = [
        feature("carp", "Point", [45.0], [7.0], "CARP", distance=math.nan),
        feature("track", "LineString", [45.0, 45.1], [7.0, 7.1], "track"),
        feature("drop_zone", "Polygon", [45.0, 45.0, 45.01], [7.0, 7.01, 7.01], "dz"),
    ]
    path = tmp_path / "p.geojson"
    write_geojson(features, path)

    def refuse(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    data = json.loads(path.read_text(), parse_constant=refuse)
    kinds = [f["properties"]["kind"] for f in data["features"]]
    assert kinds == ["carp", "track", "drop_zone"]
    assert data["features"][0]["geometry"]["coordinates"] == [7.0, 45.0]
    assert data["features"][0]["properties"]["distance"] is None
    ring = data["features"][2]["geometry"]["coordinates"][0]
    assert ring[0] == ring[-1]  # closed as RFC 7946 asks
    assert to_geojson(features)["type"] == "FeatureCollection"


def test_kml_has_a_placemark_per_feature(tmp_path):
    features = [
        feature("carp", "Point", [45.0], [7.0], "CARP"),
        feature("track", "LineString", [45.0, 45.1], [7.0, 7.1], "track"),
        feature("drop_zone", "Polygon", [45.0, 45.0, 45.01], [7.0, 7.01, 7.01], "dz"),
    ]
    path = tmp_path / "p.kml"
    write_kml(features, path)
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(path).getroot()
    marks = root.findall(".//k:Placemark", ns)
    assert [m.find("k:name", ns).text for m in marks] == ["CARP", "track", "dz"]
    point = root.find(".//k:Point/k:coordinates", ns).text.strip()
    assert [float(v) for v in point.split(",")[:2]] == [7.0, 45.0]  # KML is lon,lat too


@pytest.mark.parametrize(
    ("degrees", "expected"), [(-1e-17, 0.0), (360.0, 0.0), (370.0, 10.0), (-10.0, 350.0), (719.5, 359.5)]
)
def test_a_direction_is_brought_into_0_to_360_and_never_reads_360(degrees, expected):
    from paratrooper.angles import compass

    # Python's own -1e-17 % 360.0 is 360.0
    assert compass(degrees) == expected
    assert compass(np.array([degrees])).tolist() == [expected]


@pytest.mark.parametrize(("degrees", "expected"), [(180.0, -180.0), (190.0, -170.0), (-190.0, 170.0), (-1e-17, 0.0)])
def test_a_turn_is_brought_into_minus_180_to_180(degrees, expected):
    from paratrooper.angles import signed

    assert signed(degrees) == expected


def test_a_position_given_as_text_is_said_to_be_no_number():
    # measured before: "must be a longitude from -180 to 180 [degrees], got '6.99'", a value in that range
    from paratrooper.io.geo import check_longitude

    with pytest.raises(
        ParameterError, match=r"^lon: must be a number, a longitude from -180 to 180 \[degrees\], got '6.99'$"
    ):
        check_longitude("lon", "6.99")


@pytest.mark.parametrize(
    ("degrees", "said"),
    [
        (-59.9, "at 59.9 deg left of track"),  # it was "-59.9 deg right of track"
        (59.9, "at 59.9 deg right of track"),
        (300.1, "at 59.9 deg left of track"),
        (0.0, "along the track"),
        (180.0, "back along the track"),
        (-179.9, "at 179.9 deg left of track"),
    ],
)
def test_a_direction_from_the_track_says_left_or_right(degrees, said):
    from paratrooper.angles import side_of_track

    assert side_of_track(degrees) == said
