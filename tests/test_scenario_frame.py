"""A scenario's heading beside winds along and across a track: the winds' frame, which no other track may turn.

``paratrooper fit --scenario-out`` writes the wind it measured as components
along and across the log's track, and that track as the scenario's
``heading``. Planned at another track, the components were read against it,
and the measured wind turned with the aircraft.
"""

from __future__ import annotations

import math
import re

import pytest

from paratrooper.cli.main import main

INLINE = "[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [10.0, 10.0]\nwind_z = [0.0, 0.0]\n"
COMMON = 'drag_law = "vector"\nduration = inf\ndeploy_altitude = 1000.0\ndeploy_time = false\n'


def scenario(tmp_path, text):
    path = tmp_path / "day.toml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    "winds",
    [INLINE, "wind_x = 10.0\n", 'wind_table = "comp.csv"\n'],
    ids=["inline table", "uniform", "component table file"],
)
def test_a_scenarios_heading_beside_its_components_is_their_frame_in_simulate(tmp_path, capsys, winds):
    # measured before: refused, "heading: applies to a speed,direction wind table file or a jump on the map"
    (tmp_path / "comp.csv").write_text("altitude,wind_x,wind_z\n0,10,0\n6000,10,0\n")
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON + winds)
    assert main(["simulate", "--scenario", path, "--fidelity", "fast"]) == 0
    assert "landing" in capsys.readouterr().out


def test_a_scenarios_heading_beside_no_wind_is_still_refused_where_it_does_nothing(tmp_path, capsys):
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON)
    assert main(["simulate", "--scenario", path, "--fidelity", "fast"]) == 2
    assert "applies to a speed,direction wind table file or a jump on the map" in capsys.readouterr().err


@pytest.mark.parametrize("typed", [[], ["--heading", "90"], ["--heading", "90.004"]], ids=["none", "same", "rounded"])
def test_a_plan_flies_the_components_along_the_scenarios_heading(tmp_path, capsys, typed):
    # a wind of 10 m/s along a track of 90°: toward the east, whatever track is typed to the hundredth
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON + INLINE)
    assert main(["plan", "--scenario", path, "--target-at", "45", "7", *typed, "--fidelity", "fast", "--quiet"]) == 0
    found = re.search(r"wind drift: [\d.]+ m toward ([\d.]+)°", capsys.readouterr().out)
    assert found is not None
    assert math.isclose(float(found.group(1)), 90.0, abs_tol=0.05)  # printed to a tenth of a degree


@pytest.mark.parametrize("winds", [INLINE, "wind_x = 10.0\n"], ids=["inline table", "uniform"])
def test_a_plan_at_another_track_than_the_scenarios_components_is_refused(tmp_path, capsys, winds):
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON + winds)
    argv = ["plan", "--scenario", path, "--target-at", "45", "7", "--heading", "270", "--fidelity", "fast"]
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == (
        "paratrooper: error: --heading: would turn the scenario's winds, which are along and across its own heading "
        "90°, with the aircraft: leave the heading out, or give the winds on the map (a speed,direction wind table)"
    )


@pytest.mark.parametrize(
    ("typed", "toward"),
    [
        (["--wind-table", "polar.csv"], 90.0),  # 5 m/s from 270°
        (["--wind-x", "3"], 270.0),  # along the typed track of 270°
        (["--wind-table", "comp.csv"], 270.0),  # 5 m/s along it
    ],
    ids=["speed,direction table", "wind-x", "component table"],
)
def test_winds_typed_over_the_scenarios_components_fly_at_any_track(tmp_path, capsys, monkeypatch, typed, toward):
    # measured before: refused as turning the scenario's winds, which the typed ones replace
    monkeypatch.chdir(tmp_path)
    (tmp_path / "polar.csv").write_text("altitude,speed,direction\n0,5,270\n6000,5,270\n")
    (tmp_path / "comp.csv").write_text("altitude,wind_x,wind_z\n0,5,0\n6000,5,0\n")
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON + INLINE)
    argv = ["plan", "--scenario", path, "--target-at", "45", "7", "--heading", "270", *typed]
    assert main([*argv, "--fidelity", "fast", "--quiet"]) == 0
    found = re.search(r"wind drift: [\d.]+ m toward ([\d.]+)°", capsys.readouterr().out)
    assert found is not None
    assert math.isclose(float(found.group(1)), toward, abs_tol=0.05)


def test_a_typed_component_table_beside_a_scenarios_heading_is_along_it(tmp_path, capsys):
    # measured before: "heading in day.toml: applies to a speed,direction wind table only" in simulate
    (tmp_path / "comp.csv").write_text("altitude,wind_x,wind_z\n0,5,0\n6000,5,0\n")
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON + INLINE)
    status = main(["simulate", "--scenario", path, "--wind-table", str(tmp_path / "comp.csv"), "--fidelity", "fast"])
    assert status == 0
