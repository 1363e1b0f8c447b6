"""``paratrooper guide`` on the map: targets in latitude/longitude, GeoJSON, KML, the HTML map, bad input.

Every expected position is placed with geographiclib's own Python geodesics
(Karney's algorithm), not with the package's frame (PROJ's C port of it,
through pyproj):
a local point ``(x, z)`` of an opening ``O`` with true heading ``H`` is
``Direct(O, azimuth H + atan2(z, x), distance hypot(x, z))``. The two
solutions agree to 2e-7 m at 20 km (``tests/test_geo.py``), so 1 cm is a
tolerance with four orders of magnitude to spare.
"""

from __future__ import annotations

import json
import math
import re
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper.cli.main import main

WGS84 = Geodesic.WGS84
OPEN = (45.0, 7.0)
HEADING = 30.0
#: An MC-6 opening 300 m up in a wind of (2, −1) m/s relative to the heading: 59.7 s under canopy,
#: 307 m through the air; the reachable target is inside the area, the other 600 m beyond it.
FLIGHT = ["guide", "--canopy", "mc6", "--open-altitude", "300", "--wind-x", "2", "--wind-z", "-1"]
REACHABLE = (150.0, 100.0)
OUT_OF_REACH = (900.0, 0.0)
#: Agreement asked of every position on the map [m].
CM = 0.01


def on_map(x: float, z: float, origin=OPEN, heading=HEADING) -> tuple[float, float]:
    """Latitude and longitude of a local point, by geographiclib's direct geodesic."""
    g = WGS84.Direct(*origin, heading + math.degrees(math.atan2(z, x)), math.hypot(x, z))
    return g["lat2"], g["lon2"]


def local(lat: float, lon: float, origin=OPEN, heading=HEADING) -> tuple[float, float]:
    """Local metres of a point, by geographiclib's inverse geodesic."""
    g = WGS84.Inverse(*origin, lat, lon)
    a = math.radians(g["azi1"] - heading)
    return g["s12"] * math.cos(a), g["s12"] * math.sin(a)


def apart(a: tuple[float, float], b: tuple[float, float]) -> float:
    """Geodesic distance between two (lat, lon) points [m]."""
    return WGS84.Inverse(a[0], a[1], b[0], b[1])["s12"]


def strict_json(text: str):
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def geo_argv(target, folder, *more):
    lat, lon = on_map(*target)
    argv = [*FLIGHT, "--open-at", *map(repr, OPEN), "--heading", repr(HEADING), "--target-at", repr(lat), repr(lon)]
    outputs = ["--json", str(folder / "g.json"), "--geojson", str(folder / "g.geojson")]
    outputs += ["--kml", str(folder / "g.kml"), "--map", str(folder / "g.html")]
    return [*argv, *outputs, *more]


def run_cli(argv, folder, capsys):
    """Run the command line with its GEKKO folders in `folder`; fail if one is left behind."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(tempfile, "tempdir", str(folder))
        status = main(argv)
    out = capsys.readouterr().out if capsys is not None else ""
    left = [p.name for p in folder.iterdir() if "gk_model" in p.name]
    assert not left, left
    return status, out


def fly(tmp_path_factory, name, argv, status=0):
    """Run the command line once for a module's tests: its output folder and what it printed.

    `status` is the exit status the run must end with: 1 for a target out of reach.
    """
    import contextlib
    import io

    folder = tmp_path_factory.mktemp(name)
    gekko = tmp_path_factory.mktemp(f"gekko_{name}")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        ended, _ = run_cli(argv(folder), gekko, None)
    assert ended == status
    return folder, out.getvalue()


@pytest.fixture(scope="module")
def reached(tmp_path_factory):
    """One guided flight to a reachable target given by latitude/longitude, with a 3-direction area."""
    return fly(tmp_path_factory, "reached", lambda folder: geo_argv(REACHABLE, folder, "--reachable-area", "3"))


@pytest.fixture(scope="module")
def missed(tmp_path_factory):
    """A guided flight to a target beyond the reachable area."""
    return fly(tmp_path_factory, "missed", lambda folder: geo_argv(OUT_OF_REACH, folder), status=1)


def features(folder, kind):
    data = strict_json((folder / "g.geojson").read_text())
    return [f for f in data["features"] if f["properties"]["kind"] == kind]


# --- the target given by latitude and longitude ---------------------------------------------


class Reached(BaseException):
    """Raised in place of the solve: carries the target it was given."""


@pytest.mark.parametrize(
    ("origin", "heading", "target"),
    [
        (OPEN, HEADING, REACHABLE),
        ((51.5, -0.1), 0.0, (-2500.0, 4000.0)),
        ((-33.9, 151.2), 270.0, (800.0, -300.0)),
        ((64.8, 179.99), 100.0, (1500.0, 900.0)),  # across the antimeridian
        ((-78.0, 166.0), 359.0, (-12000.0, -7000.0)),
    ],
)
def test_target_in_latitude_longitude_is_the_local_point_geographiclib_gives(origin, heading, target, monkeypatch):
    import paratrooper.gekko.guide as guidance

    lat, lon = on_map(*target, origin=origin, heading=heading)
    expected = local(lat, lon, origin=origin, heading=heading)

    def solve(flight, aim, **kwargs):
        raise Reached(aim)

    monkeypatch.setattr(guidance, "guide", solve)
    argv = [*FLIGHT, "--open-at", *map(repr, origin), "--heading", repr(heading)]
    with pytest.raises(Reached) as given:
        main([*argv, "--target-at", repr(lat), repr(lon)])
    x, z = given.value.args[0]
    assert math.hypot(x - expected[0], z - expected[1]) < CM
    assert math.hypot(x - target[0], z - target[1]) < CM


@pytest.mark.slow  # over 3 s on one core
def test_target_in_latitude_longitude_lands_where_the_same_target_in_metres_does(reached, tmp_path, capsys):
    folder, _ = reached
    geo = strict_json((folder / "g.json").read_text())
    lat, lon = on_map(*REACHABLE)
    x, z = local(lat, lon)
    out = tmp_path / "local.json"
    status, _ = run_cli([*FLIGHT, "--target", repr(x), repr(z), "--json", str(out)], tmp_path, capsys)
    assert status == 0
    metres = strict_json(out.read_text())
    # the same target to 1e-8 m gives the same solve: the landings agree to the solver's convergence
    assert geo["landing"]["x"] == pytest.approx(metres["landing"]["x"], abs=1e-3)
    assert geo["landing"]["z"] == pytest.approx(metres["landing"]["z"], abs=1e-3)
    assert geo["reachable"] is True
    assert metres["reachable"] is True


# --- the JSON and the printed report --------------------------------------------------------


def test_json_keeps_its_keys_and_gains_the_latitudes_and_longitudes(reached):
    folder, _ = reached
    data = strict_json((folder / "g.json").read_text())
    assert data["reachable"] is True
    assert set(data["landing"]) >= {"t", "x", "z"}
    assert data["miss_distance"] < 1.0
    assert data["heading"]
    assert [row for row in data["heading"] if len(row) != 2] == []
    assert len(data["reachable_area"]) == 3
    geo = data["geographic"]
    assert geo["opening"] == {"lat": OPEN[0], "lon": OPEN[1]}
    assert geo["heading"] == HEADING
    land = data["landing"]
    assert apart((geo["landing"]["lat"], geo["landing"]["lon"]), on_map(land["x"], land["z"])) < CM
    tx, tz = data["target"]
    assert apart((geo["target"]["lat"], geo["target"]["lon"]), on_map(tx, tz)) < CM
    assert apart((geo["target"]["lat"], geo["target"]["lon"]), on_map(*REACHABLE)) < CM
    for (x, z), p in zip(data["reachable_area"], geo["reachable_area"]):
        assert apart((p["lat"], p["lon"]), on_map(x, z)) < CM
    true = [[t, (HEADING + h) % 360.0] for t, h in data["heading"]]
    np.testing.assert_allclose(geo["true_heading"], true, rtol=0, atol=1e-9)


def test_report_prints_the_target_and_the_landing_in_latitude_longitude(reached):
    folder, out = reached
    geo = strict_json((folder / "g.json").read_text())["geographic"]
    target = f"target at {geo['target']['lat']:.6f}, {geo['target']['lon']:.6f}"
    landing = f"at {geo['landing']['lat']:.6f}, {geo['landing']['lon']:.6f}"
    lines = out.splitlines()
    assert any(line.startswith(target) for line in lines), out
    assert any(line.startswith("landing t =") and landing in line for line in lines), out
    assert "heading [deg true]" in out


# --- GeoJSON, KML, HTML ---------------------------------------------------------------------


def test_geojson_landing_is_the_json_landing_and_the_local_landing(reached):
    folder, _ = reached
    data = strict_json((folder / "g.json").read_text())
    (landing,) = features(folder, "landing")
    lon, lat = landing["geometry"]["coordinates"]
    geo = data["geographic"]["landing"]
    assert apart((lat, lon), (geo["lat"], geo["lon"])) < CM
    land = data["landing"]
    assert apart((lat, lon), on_map(land["x"], land["z"])) < CM


def test_geojson_has_the_opening_the_target_and_the_track(reached):
    folder, _ = reached
    data = strict_json((folder / "g.json").read_text())
    (opening,) = features(folder, "opening")
    assert opening["geometry"]["coordinates"] == [OPEN[1], OPEN[0]]
    (target,) = features(folder, "target")
    lon, lat = target["geometry"]["coordinates"]
    assert apart((lat, lon), on_map(*REACHABLE)) < CM
    (track,) = features(folder, "guided_track")
    assert track["geometry"]["type"] == "LineString"
    positions = track["geometry"]["coordinates"]
    trajectory = data["trajectory"]
    assert len(positions) == len(trajectory["x"])
    for (lon, lat), x, z in zip(positions, trajectory["x"], trajectory["z"]):
        assert apart((lat, lon), on_map(x, z)) < CM
    assert features(folder, "miss") == []


def test_geojson_reachable_area_is_a_closed_ring_on_the_json_points(reached):
    folder, _ = reached
    data = strict_json((folder / "g.json").read_text())
    (area,) = features(folder, "reachable_area")
    assert area["geometry"]["type"] == "Polygon"
    (ring,) = area["geometry"]["coordinates"]
    assert ring[0] == ring[-1]
    assert len(ring) == len(data["reachable_area"]) + 1
    # the ring winds counter-clockwise on the map (RFC 7946, 3.1.6). x along the track and z to its right are
    # (north, east) turned, a mirror of (east, north): points counter-clockwise in (x, z) are reversed on the map
    points = data["reachable_area"]
    mirrored = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(points, points[1:] + points[:1], strict=True)) > 0.0
    order = [points[0], *points[:0:-1]] if mirrored else points
    for (lon, lat), (x, z) in zip(ring, order):
        lx, lz = local(lat, lon)
        assert math.hypot(lx - x, lz - z) < CM


def test_out_of_reach_shows_the_nearest_point_and_the_miss(missed):
    folder, out = missed
    data = strict_json((folder / "g.json").read_text())
    assert data["reachable"] is False
    assert "NOT reachable" in out
    (landing,) = features(folder, "landing")
    assert "nearest reachable point" in landing["properties"]["name"]
    (miss,) = features(folder, "miss")
    (a_lon, a_lat), (b_lon, b_lat) = miss["geometry"]["coordinates"]
    assert [a_lon, a_lat] == landing["geometry"]["coordinates"]
    assert apart((b_lat, b_lon), on_map(*OUT_OF_REACH)) < CM
    assert apart((a_lat, a_lon), (b_lat, b_lon)) == pytest.approx(data["miss_distance"], abs=CM)


def test_kml_is_xml_with_one_placemark_per_feature(reached):
    folder, _ = reached
    root = ET.parse(folder / "g.kml").getroot()
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    placemarks = root.findall(".//k:Placemark", ns)
    count = len(strict_json((folder / "g.geojson").read_text())["features"])
    assert len(placemarks) == count
    landing = next(p for p in placemarks if p.find("k:name", ns).text == "landing")
    lon, lat = (float(v) for v in landing.find(".//k:coordinates", ns).text.strip().split(",")[:2])
    geo = strict_json((folder / "g.json").read_text())["geographic"]["landing"]
    assert apart((lat, lon), (geo["lat"], geo["lon"])) < CM


def test_html_map_loads_nothing_from_the_network(reached):
    folder, _ = reached
    page = (folder / "g.html").read_text()
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=", page)  # Leaflet is in the page
    assert "L.polygon" in page
    assert "guided track" in page


def test_html_map_draws_every_feature_in_a_browser_without_a_network(reached, tmp_path):
    from .test_plan_map import CHROMIUM, loaded

    if CHROMIUM is None:
        pytest.skip("needs Debian's chromium (apt-get install -y chromium) to load the map")
    folder, _ = reached
    errors, shapes, dom = loaded((folder / "g.html").read_text(), tmp_path)
    assert errors == []
    assert shapes == len(strict_json((folder / "g.geojson").read_text())["features"])
    for layer in ("canopy opening", "guided track", "target", "reachable area", "the wind's drift alone"):
        assert layer in dom  # listed in the layer control


# --- bad input ------------------------------------------------------------------------------

SOUNDING = "altitude,speed,direction\n0,4,250\n1000,9,268\n"
LOCAL = ["guide", "--open-altitude", "300", "--target", "100", "50"]
GEO = ["guide", "--open-altitude", "300", "--open-at", "45", "7", "--heading", "30"]


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        ([*LOCAL, "--geojson", "o.geojson"], "--geojson"),
        ([*LOCAL, "--kml", "o.kml"], "--kml"),
        ([*LOCAL, "--map", "o.html"], "--map"),
        ([*LOCAL, "--target-at", "45", "7"], "--target-at"),
        (["guide", "--open-altitude", "300", "--target-at", "45", "7"], "--target-at"),
        ([*GEO, "--target", "1", "2", "--target-at", "45.001", "7"], "--target-at"),
        (
            ["guide", "--open-altitude", "300", "--open-at", "91", "7", "--heading", "0", "--target", "1", "2"],
            "--open-at",
        ),
        (
            ["guide", "--open-altitude", "300", "--open-at", "45", "181", "--heading", "0", "--target", "1", "2"],
            "--open-at",
        ),
        ([*GEO, "--target-at", "-90.5", "7"], "--target-at"),
        ([*GEO, "--target-at", "45", "-180.1"], "--target-at"),
        ([*GEO, "--target-at", "nan", "7"], "--target-at"),
        ([*GEO, "--target-at", "-45", "-173"], "--target-at"),  # the antipode
        (["guide", "--open-altitude", "300", "--open-at", "45", "7", "--target", "1", "2"], "--heading"),
        (
            ["guide", "--open-altitude", "300", "--open-at", "45", "7", "--heading", "361", "--target", "1", "2"],
            "--heading",
        ),
        ([*LOCAL, "--heading", "90"], "--heading"),
        ([*GEO, "--start", "1", "2", "--target", "1", "2"], "--start"),
        ([*GEO, "--target", "1", "2", "--map", "o.txt"], "--map"),
        ([*GEO, "--target", "1", "2", "--json", "same.out", "--geojson", "same.out"], "--geojson"),
        ([*GEO, "--target", "1", "2", "--kml", "w.csv", "--wind-table", "w.csv"], "--kml"),
        ([*GEO, "--target", "1", "2", "--map", "missing/o.html"], "--map"),
        ([*GEO, "--target", "1", "2", "--geojson", "folder"], "--geojson"),
        ([*LOCAL, "--wind-table", "w.csv"], "--heading"),  # a speed,direction table needs the true heading
        ([*GEO, "--target", "1", "2", "--figures", "same.out", "--json", "same.out"], "--figures"),
    ],
)
def test_bad_geographic_input_exits_2_in_one_line_before_any_solve(argv, option, tmp_path, monkeypatch, capsys):
    import paratrooper.gekko.guide as guidance

    def never(*args, **kwargs):
        raise AssertionError("a solve began")

    monkeypatch.setattr(guidance, "guide", never)
    monkeypatch.setattr(guidance, "reachable_area", never)
    (tmp_path / "w.csv").write_text(SOUNDING)
    (tmp_path / "folder").mkdir()
    monkeypatch.chdir(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    status, _ = run_cli(argv, tmp_path, None)
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"paratrooper: error: {option}"), err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert (tmp_path / "w.csv").read_text() == SOUNDING


def test_a_speed_direction_wind_table_takes_the_heading(tmp_path, monkeypatch):
    """The sounding's wind, turned by --heading, is the one the solve is given."""
    import paratrooper.gekko.guide as guidance

    def solve(flight, aim, **kwargs):
        raise Reached(flight)

    monkeypatch.setattr(guidance, "guide", solve)
    (tmp_path / "w.csv").write_text(SOUNDING)
    with pytest.raises(Reached) as given:
        main([*GEO, "--target", "1", "2", "--wind-table", str(tmp_path / "w.csv")])
    flight = given.value.args[0]
    wx, wz = flight.wind_at(np.array([0.0, 1000.0]))
    # 4 m/s from 250° true and 9 m/s from 268° true, on a track of 30° true
    for speed, direction, x, z in zip((4.0, 9.0), (250.0, 268.0), wx, wz):
        relative = math.radians(direction - 30.0)
        assert x == pytest.approx(-speed * math.cos(relative), abs=1e-12)
        assert z == pytest.approx(-speed * math.sin(relative), abs=1e-12)
