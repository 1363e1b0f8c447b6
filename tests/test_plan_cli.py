"""``paratrooper plan`` and the map outputs of simulate and dispersion, end to end in subprocesses."""

import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

#: A quick plan: fast fidelity, a uniform wind, pull at 1500 m above a 200-m ground.
BASE = [
    "plan",
    "--target-at", "45.0", "7.0",
    "--heading", "30",
    "--drag-law", "vector",
    "--wind-x", "3", "--wind-z", "2",
    "--deploy-altitude", "1700", "--ground-elevation", "200",
    "--fidelity", "fast",
]  # fmt: skip
MC = ["--dz-radius", "800", "--vary", "wind-scale=normal:1:0.3", "--samples", "4", "--seed", "1", "--workers", "2"]


def strict_json(path):
    def refuse(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(path.read_text(), parse_constant=refuse)


@pytest.mark.slow
def test_plan_writes_json_geojson_kml_and_map(cli, tmp_path):
    outputs = ["--json", "p.json", "--geojson", "p.geojson", "--kml", "p.kml", "--map", "p.html"]
    args = [*BASE, "--jumpers", "4", "--exit-interval", "1", *MC, "--min-probability", "0.5", "--max-drift", "2000"]
    proc = cli([*args, *outputs])
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"^CARP 4\d\.\d+, 6\.\d+: \d+\.\d m from the target, bearing \d+\.\d° true$", proc.stdout, re.M)
    assert "GO: " in proc.stdout
    data = strict_json(tmp_path / "p.json")
    for key in ("lat", "lon", "distance", "bearing"):
        assert isinstance(data["carp"][key], float)
    for key in ("drift", "forward_throw", "kav"):
        assert isinstance(data[key]["distance"], float)
    assert [j["exit"]["t"] for j in data["jumpers"]] == [0.0, 1.0, 2.0, 3.0]
    for j in data["jumpers"]:
        assert set(j["exit"]) == {"t", "lat", "lon"}
        assert set(j["landing"]) == {"lat", "lon"}
        assert 0.0 <= j["probability"] <= 1.0
    assert data["green_light"]["start"] == -1.5
    assert data["green_light"]["end"] == 1.5
    assert data["release_window"]["start"] <= -1.5 <= data["release_window"]["end"]
    kinds = {f["properties"]["kind"] for f in strict_json(tmp_path / "p.geojson")["features"]}
    assert kinds == {"track", "green_light", "carp", "target", "drop_zone", "exit", "landing", "ellipse", "wind"}
    ET.parse(tmp_path / "p.kml")
    page = (tmp_path / "p.html").read_text()
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=", page)  # nothing to fetch but the tiles
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.geojson", "p.html", "p.json", "p.kml"]


@pytest.mark.parametrize("option", ["--json", "--geojson"])
def test_plan_writes_one_output_to_the_standard_output_and_its_report_to_the_standard_error(cli, tmp_path, option):
    # as simulate, dispersion, fit and track do: the standard output carries that output alone
    proc = cli([*BASE, option, "-", "--kml", "p.kml"])
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    if option == "--json":
        assert set(data["carp"]) >= {"lat", "lon", "distance", "bearing"}
    else:
        assert data["type"] == "FeatureCollection"
    assert re.search(r"^CARP 4\d\.\d+, 6\.\d+: ", proc.stderr, re.M)
    assert "wrote p.kml" in proc.stderr.splitlines()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.kml"]


def test_plan_takes_one_output_on_the_standard_output(cli, tmp_path):
    proc = cli([*BASE, "--json", "-", "--geojson", "-"])
    assert proc.returncode == 2
    assert proc.stderr == "paratrooper: error: --geojson: only one output can be the standard output; --json is\n"
    assert proc.stdout == ""
    proc = cli([*BASE, "--kml", "-"])
    assert proc.returncode == 2
    assert proc.stderr == "paratrooper: error: --kml: cannot be the standard output '-': give a file name\n"
    assert list(tmp_path.iterdir()) == []


def test_plan_without_a_drop_zone(cli, tmp_path):
    args = [*BASE, "--airspeed", "50", "--max-ground-wind", "2", "--jumpers", "2", "--json", "p.json"]
    proc = cli([*args, "--geojson", "p.geojson"])
    assert proc.returncode == 1, proc.stderr  # NO-GO: its outputs written, and `plan ... && drop` does not drop
    assert "from true airspeed 50 m/s" in proc.stdout
    assert "NO-GO: ground wind 3.606 m/s <= 2 (fails)" in proc.stdout.splitlines()
    data = strict_json(tmp_path / "p.json")
    assert data["aircraft"]["air_exit_speed"] == pytest.approx(50.0, rel=1e-12)
    assert set(data["carp"]) >= {"lat", "lon", "distance", "bearing"}
    assert {"drift", "forward_throw", "kav"} <= set(data)
    assert [set(j["exit"]) for j in data["jumpers"]] == [{"t", "lat", "lon"}] * 2
    assert [j["probability"] for j in data["jumpers"]] == [None, None]
    assert (data["green_light"]["start"], data["green_light"]["end"]) == (-0.5, 0.5)
    kinds = {f["properties"]["kind"] for f in strict_json(tmp_path / "p.geojson")["features"]}
    assert kinds == {"track", "green_light", "carp", "target", "exit", "landing", "wind"}


def polygon(tmp_path, ring):
    path = tmp_path / "dz.geojson"
    path.write_text(json.dumps({"type": "Polygon", "coordinates": [ring]}))
    return str(path)


def overridden(base, change):
    """`base` without the options `change` gives again (an option given twice is refused)."""
    kept, skipping = [], False
    for word in base:
        if word.startswith("--"):
            skipping = word in change
        if not skipping:
            kept.append(word)
    return kept


@pytest.mark.parametrize(
    ("change", "option"),
    [
        (["--target-at", "91", "7"], "--target-at latitude"),
        (["--target-at", "45", "-181"], "--target-at longitude"),
        (["--heading", "361"], "--heading"),
        (["--heading", "-1"], "--heading"),
        (["DZ_OPEN"], "--dz-polygon"),
        (["DZ_TWO"], "--dz-polygon"),
        (["--exit-height", "800", "--deploy-altitude", "1500", "--ground-elevation", "600"], "--exit-height"),
        (["--altitude", "1500"], "--altitude"),
        (["--airspeed", "50", "--aircraft-speed", "50"], "--airspeed"),
        (["--exit-height", "3000", "--altitude", "3200"], "--exit-height"),
        (["--airspeed", "2"], "--airspeed"),
        (["--jumpers", "0"], "--jumpers"),
        (["--dz-radius", "100"], "--vary"),
        (["--min-probability", "1.5", *MC], "--min-probability"),
        (["--map", "p.png"], "--map"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(cli, tmp_path, change, option):
    if change == ["DZ_OPEN"]:
        change = ["--dz-polygon", polygon(tmp_path, [[7, 45], [7.01, 45], [7.01, 45.01]]), *MC[2:]]
    if change == ["DZ_TWO"]:
        change = ["--dz-polygon", polygon(tmp_path, [[7, 45], [7.01, 45], [7, 45]]), *MC[2:]]
    before = set(tmp_path.iterdir())
    outputs = ["--json", "p.json", "--geojson", "p.geojson", "--kml", "p.kml"]
    if "--map" not in change:
        outputs += ["--map", "p.html"]
    proc = cli([*overridden(BASE, change), *change, *outputs])
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"paratrooper: error: {option}"), lines[0]
    assert "Traceback" not in proc.stderr
    assert set(tmp_path.iterdir()) == before


def test_a_plan_says_how_the_jumper_leaves_a_climbing_aircraft(cli, tmp_path):
    proc = cli([*BASE, "--exit-descent-rate", "-20", "--json", "p.json"])
    assert proc.returncode == 0, proc.stderr
    assert "m/s through the air horizontally, climbing at 20.00 m/s (exit_descent_rate)" in proc.stdout
    assert strict_json(tmp_path / "p.json")["aircraft"]["exit_descent_rate"] == -20.0


def test_exit_too_low_for_a_time_trigger(cli, tmp_path):
    # the report's jump pulls at 60 s; from 300 m it lands first
    args = ["plan", "--target-at", "45", "7", "--heading", "0", "--altitude", "300", "--json", "p.json"]
    proc = cli(args)
    assert proc.returncode == 2
    assert proc.stderr.startswith("paratrooper: error: --altitude: the canopy did not open before landing")
    assert list(tmp_path.iterdir()) == []


def test_simulate_puts_the_jump_on_the_map(cli, tmp_path):
    args = ["simulate", "--drag-law", "vector", "--wind-x", "2", "--wind-z", "1", "--duration", "ground"]
    args += ["--fidelity", "fast", "--exit", "45", "7", "--heading", "30", "--geojson", "s.geojson", "--kml", "s.kml"]
    proc = cli([*args, "--json", "s.json"])
    assert proc.returncode == 0, proc.stderr
    features = strict_json(tmp_path / "s.geojson")["features"]
    assert [f["properties"]["kind"] for f in features] == ["ground_track", "exit", "deploy", "landing"]
    assert features[1]["geometry"]["coordinates"] == [7.0, 45.0]
    geo = strict_json(tmp_path / "s.json")["geographic"]
    assert [geo["landing"]["lon"], geo["landing"]["lat"]] == features[3]["geometry"]["coordinates"]
    ET.parse(tmp_path / "s.kml")


def test_map_outputs_need_an_exit_point(cli, tmp_path):
    proc = cli(["simulate", "--geojson", "s.geojson"])
    assert proc.returncode == 2
    assert proc.stderr.startswith("paratrooper: error: --geojson: needs the exit on the map: give --exit LAT LON")
    assert list(tmp_path.iterdir()) == []


def test_dispersion_puts_the_landings_on_the_map(cli, tmp_path):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:2:1", "--samples", "6", "--seed", "1"]
    args += ["--exit", "45", "7", "--heading", "30", "--target", "900", "0", "--geojson", "d.geojson", "--quiet"]
    proc = cli([*args, "--json", "d.json"])
    assert proc.returncode == 0, proc.stderr
    features = strict_json(tmp_path / "d.geojson")["features"]
    geo = strict_json(tmp_path / "d.json")["geographic"]
    mean = [f for f in features if f["properties"]["kind"] == "mean"][0]["geometry"]["coordinates"]
    assert [geo["mean"]["lon"], geo["mean"]["lat"]] == mean
    kinds = [f["properties"]["kind"] for f in features]
    assert kinds.count("landing") == 6
    assert kinds.count("ellipse") == 3
    assert {"exit", "mean", "target"} <= set(kinds)


def test_map_libraries_load_only_when_used(subprocess_env, tmp_path):
    code = (
        "import sys, paratrooper, paratrooper.cli.main, paratrooper.cli.plan, paratrooper.planning.plan, "
        "paratrooper.io.geo; print(sorted(m for m in ('pyproj', 'folium', 'simplekml') if m in sys.modules))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=subprocess_env, cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


SIMULATE = ["simulate", "--drag-law", "vector", "--wind-x", "2", "--duration", "ground", "--fidelity", "fast"]
DISPERSION = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:2:1", "--samples", "2", "--seed", "1"]


@pytest.mark.parametrize(
    ("args", "outputs"),
    [
        (
            [*BASE, "--jumpers", "2"],
            {"--json": "p.json", "--geojson": "p.geojson", "--kml": "p.kml", "--map": "p.html"},
        ),
        (
            [*SIMULATE, "--exit", "45", "7", "--heading", "30"],
            {"--json": "s.json", "--geojson": "s.geojson", "--kml": "s.kml"},
        ),
        (
            [*DISPERSION, "--fidelity", "fast", "--exit", "45", "7", "--heading", "30", "--quiet"],
            {"--json": "d.json", "--geojson": "d.geojson", "--kml": "d.kml"},
        ),
    ],
    ids=["plan", "simulate", "dispersion"],
)
def test_each_output_is_checked_once_before_the_work_and_written_to_that_target(
    tmp_path, monkeypatch, capsys, args, outputs
):
    from paratrooper.cli.main import main
    from paratrooper.io import files

    checked = []
    check_outputs = files.check_outputs

    def counting(named, *rest, **kwargs):
        checked.extend(option for option, path in named.items() if path is not None)
        return check_outputs(named, *rest, **kwargs)

    monkeypatch.setattr(files, "check_outputs", counting)
    given = [str(a) for option, name in outputs.items() for a in (option, tmp_path / name)]
    assert main([*args, *given]) == 0, capsys.readouterr().err
    assert sorted(checked) == sorted(outputs)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(outputs.values())


@pytest.mark.parametrize(("option", "value"), [("--samples", "7"), ("--seed", "5"), ("--workers", "3")])
def test_a_plan_without_a_monte_carlo_refuses_its_settings(option, value, capsys):
    # measured before: exit 0 and a plain plan, the samples, seed and workers dropped without a word
    from paratrooper.cli.main import main

    status = main(["plan", "--target-at", "45", "7", "--heading", "30", option, value, "--quiet"])
    assert status == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: {option}: is for ")


@pytest.mark.parametrize(
    ("text", "named"),
    [("altitude = 1500.0\n", "altitude"), ("altitude = 1500.0\ndeploy_time = 100.0\n", "deploy_time")],
)
def test_a_scenarios_jump_that_lands_unopened_is_named_by_the_scenarios_key(tmp_path, capsys, text, named):
    # measured before: "--altitude: the canopy did not open before landing", the exit the scenario's, not typed
    from paratrooper.cli.main import main

    scenario = tmp_path / "low.toml"
    scenario.write_text('drag_law = "vector"\nwind_x = 3.0\n' + text)
    argv = ["plan", "--scenario", str(scenario), "--heading", "0", "--target-at", "45", "7", "--fidelity", "fast"]
    assert main([*argv, "--quiet"]) == 2
    assert capsys.readouterr().err.startswith(
        f"paratrooper: error: {named} in {scenario}: the canopy did not open before landing"
    )
