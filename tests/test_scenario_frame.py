"""A scenario's heading beside winds along and across a track: the winds' frame, which no other track may turn.

``paratrooper fit --scenario-out`` writes the wind it measured as components
along and across the log's track, and that track as the scenario's
``heading``. Planned at another track, the components were read against it,
and the measured wind turned with the aircraft.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import pytest

from paratrooper.cli.main import main

DATA = Path(__file__).parent / "data"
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


def test_a_scenarios_heading_beside_no_wind_is_the_aircrafts_track_in_simulate_too(tmp_path, capsys):
    # it was refused as applying to nothing: the file plan and guide fly was refused by simulate, and a calm
    # written as a table of zeros was taken while wind_x = 0 was not
    path = scenario(tmp_path, "heading = 90.0\n" + COMMON)
    assert main(["simulate", "--scenario", path, "--fidelity", "fast", "--quiet"]) == 0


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


def landing(capsys, argv):
    """The landing point [m] of `argv` (a dispersion's statistics), from its JSON."""
    assert main([*argv, "--fidelity", "fast", "--quiet", "--json", "-"]) == 0, capsys.readouterr().err
    data = json.loads(capsys.readouterr().out)
    if "statistics" in data:  # a dispersion's: its mean landing point
        return data["statistics"]
    return data["landing"]["x"], data["landing"]["z"]


@pytest.mark.parametrize("command", ["simulate", "dispersion"])
@pytest.mark.parametrize(
    "winds",
    [INLINE, "wind_x = 10.0\n", 'wind_table = "comp.csv"\n'],
    ids=["inline table", "uniform", "component table file"],
)
def test_typed_winds_over_a_scenarios_framed_components_replace_them_off_the_map(tmp_path, capsys, command, winds):
    # measured before: "heading in day.toml: applies to a speed,direction wind table file or a jump on the map" (a
    # saved fit's scenario took no typed wind), and a component table file's layout still read and refused
    (tmp_path / "comp.csv").write_text("altitude,wind_x,wind_z\n0,10,0\n6000,10,0\n")
    framed = scenario(tmp_path, "heading = 90.0\n" + COMMON + winds)
    plain = tmp_path / "plain.toml"
    plain.write_text(COMMON)
    typed = ["--wind-x", "3", "--wind-z", "1"]
    if command == "dispersion":
        typed += ["--samples", "2", "--seed", "1", "--vary", "mass=uniform:70:90"]
    assert landing(capsys, [command, "--scenario", framed, *typed]) == landing(
        capsys, [command, "--scenario", str(plain), *typed]
    )


@pytest.mark.parametrize(
    ("value", "shown"),
    [
        ("400.0", "400.0"),
        ("nan", "nan"),
        ("-10.0", "-10.0"),
        ('"abc"', "'abc'"),
        ("true", "True"),
        ("[30.0]", "[30.0]"),
    ],
)
@pytest.mark.parametrize("winds", [INLINE, "wind_x = 4.0\n"], ids=["inline table", "uniform"])
@pytest.mark.parametrize("where", [["simulate"], ["plan", "--target-at", "45", "7"]], ids=["simulate", "plan"])
def test_a_scenarios_heading_beside_components_is_held_to_the_heading_rule(
    tmp_path, capsys, value, shown, winds, where
):
    # measured before: each accepted, and flown, beside component winds (plan: "--heading: give the aircraft's
    # true track", an option nobody typed)
    path = scenario(tmp_path, f"heading = {value}\n" + COMMON + winds)
    assert main([*where, "--scenario", path, "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.strip() == (
        f"paratrooper: error: heading in {path}: must be a finite number >= 0 and <= 360 [degrees], got {shown}"
    )


@pytest.mark.parametrize(
    ("key", "message"),
    [
        ('wind_tabel = "comp.csv"', "wind_tabel in {path}: is not a jump parameter; did you mean wind_table"),
        ("windx = 5.0", "windx in {path}: is not a jump parameter; did you mean wind_x"),
        ('wind_x = "abc"', "wind_x in {path}: must be a finite number"),
    ],
)
def test_a_misspelt_wind_beside_a_heading_is_named_not_the_heading(tmp_path, capsys, key, message):
    # measured before: "heading in day.toml: applies to a speed,direction wind table file or a jump on the map"
    path = scenario(tmp_path, "heading = 30.0\n" + COMMON + key + "\n")
    assert main(["simulate", "--scenario", path, "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: " + message.format(path=path))


def test_a_typed_weather_flies_on_a_scenarios_heading_as_on_a_typed_one(tmp_path, capsys):
    # measured before: "heading in day.toml: applies to ... a jump on the map", though --weather needs the track
    weather = ["--weather", str(DATA / "era5-euroc-excerpt.nc"), "--time", "2022-10-14T12:00Z", "--at", "39.5", "-8.5"]
    framed = scenario(tmp_path, "heading = 40.0\naltitude = 4000.0\n" + COMMON + INLINE)
    plain = tmp_path / "plain.toml"
    plain.write_text("altitude = 4000.0\n" + COMMON)
    assert landing(capsys, ["simulate", "--scenario", framed, *weather]) == landing(
        capsys, ["simulate", "--scenario", str(plain), *weather, "--heading", "40"]
    )


def test_a_scenario_written_from_a_jump_keeps_the_track_its_winds_are_along(tmp_path, capsys):
    # measured before: write_jump(load_jump("examples/windy.toml")) wrote the winds along 30° without the heading,
    # and `plan --heading 120` on it turned them with the aircraft: drift toward 183.4° for the file's 93.4°
    from paratrooper.scenario.file import load_jump, write_jump

    examples = Path(__file__).parent.parent / "examples"
    jump = load_jump(examples / "windy.toml", mass=95.0)
    assert jump.exit.heading == 30.0
    written = tmp_path / "heavier.toml"
    write_jump(jump, written)
    assert load_jump(written) == dataclasses.replace(jump, origin=None)
    plan = ["plan", "--target-at", "45", "7", "--fidelity", "fast", "--quiet"]

    def drift(*argv):
        assert main([*plan, *argv]) == 0, capsys.readouterr().err
        found = re.search(r"wind drift: ([\d.]+) m toward ([\d.]+)°", capsys.readouterr().out)
        assert found is not None
        return found.groups()

    assert drift("--scenario", str(written)) == drift("--scenario", str(examples / "windy.toml"), "--mass", "95")
    assert main([*plan, "--scenario", str(written), "--heading", "120"]) == 2
    assert "would turn the scenario's winds, which are along and across its own heading 30°" in capsys.readouterr().err


@pytest.mark.parametrize("heading", [400.0, -1.0, math.nan, "30"])
def test_a_jumps_heading_is_held_to_the_heading_rule(heading):
    from paratrooper import Jump, ParameterError

    with pytest.raises(ParameterError, match=r"^heading: must be a "):
        Jump(heading=heading)


def test_a_library_plan_at_another_track_than_the_jumps_winds_is_refused():
    # the command line's rule (a typed --heading against the scenario's own) held by plan_drop too: the jump's
    # winds along 30° were flown along 120° without a word
    from paratrooper import ParameterError
    from paratrooper.io.geo import GeoPoint
    from paratrooper.planning.plan import plan_drop
    from paratrooper.scenario.file import load_jump

    jump = load_jump(Path(__file__).parent.parent / "examples" / "windy.toml")
    with pytest.raises(ParameterError) as info:
        plan_drop(jump, GeoPoint(45.0, 7.0), 120.0)
    assert info.value.parameter == "heading"
    assert info.value.message.startswith(
        "would turn the jump's winds, which are along and across its own heading 30°, with the aircraft"
    )


def test_a_heading_given_to_load_jump_is_a_typed_heading(tmp_path):
    # measured before: load_jump("examples/windy.toml", heading=200) kept the table's components on 30° and said 200°,
    # and plan_drop flew them 170° off; a written file's components were relabelled the same way
    from paratrooper import ParameterError
    from paratrooper.physics.wind import read_wind_table
    from paratrooper.scenario.file import load_jump, write_jump

    examples = Path(__file__).parent.parent / "examples"
    turned = load_jump(examples / "windy.toml", heading=200.0)
    assert turned.exit.heading == 200.0
    assert turned.flat["wind_table"] == read_wind_table(examples / "sounding.csv", 200.0)
    written = tmp_path / "written.toml"
    write_jump(load_jump(examples / "windy.toml"), written)
    for refused in (lambda: load_jump(written, heading=200.0), lambda: load_jump(written).with_(heading=200.0)):
        with pytest.raises(ParameterError, match=r"^heading: would turn the jump's winds|^heading: would turn the sc"):
            refused()
    assert load_jump(written).with_(heading=200.0, wind_x=3.0).exit.heading == 200.0  # new winds, on the new track


def test_a_new_heading_over_a_jumps_winds_must_come_with_all_new_winds(tmp_path):
    # measured before: with_(heading=200, wind_x=0) kept wind_z across 30° as across 200°, and with_(heading=None)
    # kept the winds without their track, and plan_drop then flew them on any heading
    from paratrooper import ParameterError
    from paratrooper.scenario.file import load_jump

    day = tmp_path / "a.toml"
    day.write_text('wind_x = 5.0\nwind_z = 2.0\nheading = 30.0\ndeploy_altitude = 1000.0\ndrag_law = "vector"\n')
    jump = load_jump(day)
    with pytest.raises(ParameterError, match=r"^heading: would turn the jump's winds"):
        jump.with_(heading=200.0, wind_x=0.0)
    with pytest.raises(ParameterError, match=r"^heading: would leave the jump's winds \(wind_x, wind_z\)"):
        jump.with_(heading=None)
    assert jump.with_(heading=200.0, wind_x=1.0, wind_z=0.0).exit.heading == 200.0
    for bad in ("abc", True, math.nan):
        with pytest.raises(ParameterError, match=r"^heading: must be a finite number >= 0 and <= 360"):
            load_jump(day, heading=bad)


@pytest.mark.parametrize("typed", ["nan", "-5"])
def test_a_typed_heading_is_held_to_its_range_before_the_scenarios_frame(tmp_path, capsys, typed):
    # measured before: "--heading: would turn the scenario's winds" for NaN, where plan said the range
    path = scenario(tmp_path, "heading = 30.0\n" + COMMON + "wind_x = 5.0\n")
    assert main(["simulate", "--scenario", path, "--heading", typed, "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --heading: must be a finite number >= 0 and <= 360")


def test_a_scenarios_bad_heading_is_named_by_the_file_under_a_typed_heading(tmp_path, capsys):
    # measured before: "--heading: must be ..., got 400.0", the 200 typed blamed for the file's 400
    path = scenario(tmp_path, "heading = 400.0\n" + COMMON + "wind_x = 5.0\n")
    assert main(["simulate", "--scenario", path, "--heading", "200", "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: heading in {path}: must be a finite number")


def test_winds_given_to_load_jump_with_a_heading_replace_the_files_as_typed_winds_do(tmp_path):
    # measured before: refused, "would turn the scenario's winds", while with_() and the command line took it
    from paratrooper.scenario.file import load_jump

    day = tmp_path / "a.toml"
    day.write_text('wind_x = 5.0\nwind_z = 2.0\nheading = 30.0\ndeploy_altitude = 1000.0\ndrag_law = "vector"\n')
    jump = load_jump(day, heading=200.0, wind_x=1.0, wind_z=1.0)
    assert (jump.exit.heading, jump.flat["wind_x"], jump.flat["wind_z"]) == (200.0, 1.0, 1.0)


CALM_TABLES = {
    "file": 'wind_table = "calm.csv"\n',
    "inline": "[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [0.0, 0.0]\nwind_z = [0.0, 0]\n",
}


@pytest.mark.parametrize("table", CALM_TABLES.values(), ids=CALM_TABLES.keys())
def test_a_calm_wind_table_beside_a_scenarios_heading_flies_on_any_track(tmp_path, capsys, table):
    # measured before: refused, "--heading: would turn the scenario's winds", where wind_x = 0 flies on any
    from paratrooper.scenario.file import load_jump

    (tmp_path / "calm.csv").write_text("altitude,wind_x,wind_z\n0,0,0\n6000,0,0\n")
    path = scenario(tmp_path, "heading = 30.0\n" + COMMON + table)
    assert load_jump(path, heading=200.0).exit.heading == 200.0
    assert load_jump(path).with_(heading=200.0).exit.heading == 200.0
    args = ["plan", "--scenario", path, "--target-at", "45", "7", "--heading", "200", "--fidelity", "fast", "--quiet"]
    assert main(args) == 0
    assert "wind drift: 0.0 m" in capsys.readouterr().out


def test_a_wind_table_of_zeros_is_a_calm():
    from paratrooper.physics.wind import WindTable

    assert WindTable((0.0, 100.0), (0.0, 0.0), (0.0, 0.0)).is_calm
    assert not WindTable((0.0, 100.0), (0.0, 0.0), (0.0, 0.1)).is_calm
    assert not WindTable((0.0, 100.0), (-0.1, 0.0), (0.0, 0.0)).is_calm


@pytest.mark.parametrize(
    "winds",
    [INLINE, "wind_x = 3.0\n", 'wind_table = "comp.csv"\n', ""],
    ids=["inline table", "uniform", "component table file", "calm"],
)
def test_a_typed_heading_off_the_map_over_a_scenario_without_one_is_refused_whatever_writes_its_winds(
    tmp_path, capsys, winds
):
    # measured before: the inline table, wind_x and a calm took --heading 120 without a word (it did nothing), and
    # the component table file was refused in other words
    (tmp_path / "comp.csv").write_text("altitude,wind_x,wind_z\n0,3,1\n5000,5,2\n")
    path = scenario(tmp_path, COMMON + winds)
    assert main(["simulate", "--scenario", path, "--heading", "120", "--fidelity", "fast"]) == 2
    err = capsys.readouterr().err.splitlines()
    # the component table file is refused as its reader refuses a heading, the others by the command line's rule
    assert len(err) == 1
    assert err[0].startswith("paratrooper: error: --heading: applies to a speed,direction wind table")


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        ('wind_table = "missing.csv"\n', "wind_table", "missing.csv' does not exist"),
        ('wind_table = "bad.csv"\n', "wind_table", "bad.csv' has columns altitude, speed; "),
        ('wind_tabel = "bad.csv"\n', "wind_tabel", "is not a jump parameter; did you mean wind_table"),
    ],
    ids=["missing table", "bad table", "misspelt key"],
)
def test_a_scenarios_own_fault_under_a_typed_heading_is_named_by_the_scenario(tmp_path, capsys, text, key, words):
    # measured before: "--wind-table: file ... does not exist" (an option not typed), and the misspelt key hidden
    # behind "--heading: applies to a speed,direction wind table or --exit only"
    (tmp_path / "bad.csv").write_text("altitude,speed\n0,1\n")
    path = scenario(tmp_path, COMMON + text)
    assert main(["simulate", "--scenario", path, "--heading", "45", "--fidelity", "fast"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"paratrooper: error: {key} in {path}: ")
    assert words in err


@pytest.mark.parametrize("value", ["true", '"60"', "-5.0"])
def test_a_scenarios_bad_value_under_a_related_typed_option_is_the_scenarios(tmp_path, capsys, value):
    # measured before: "--duration: 5 leaves the --deploy-time out of range (..., got True): give --deploy-time too"
    path = scenario(tmp_path, f"deploy_time = {value}\n")
    assert main(["simulate", "--scenario", path, "--duration", "5", "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: deploy_time in {path}: must be a finite number")


@pytest.mark.parametrize(
    ("text", "key"),
    [("mass = -1\n", "mass"), ('wind_x = "a"\n', "wind_x"), ("[numerics]\nfidelty = 1\n", "numerics.fidelty")],
    ids=["mass", "wind_x", "numerics"],
)
def test_a_scenarios_bad_value_under_a_typed_heading_is_named_by_the_scenario(tmp_path, capsys, text, key):
    # measured before: "--heading: applies to a speed,direction wind table or --exit only", the file's fault hidden
    path = scenario(tmp_path, COMMON + text)
    assert main(["simulate", "--scenario", path, "--heading", "45", "--fidelity", "fast"]) == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: {key} in {path}: ")


@pytest.mark.parametrize("command", ["simulate", "plan"])
@pytest.mark.parametrize(
    ("text", "typed", "said"),
    [
        # measured before: "--altitude: 900 leaves the --deploy-altitude out of range (... > 0 and <= 900 [m], got
        # -5)"; the pull is below the ground, which nobody typed, whatever the exit
        ("altitude = 3000\ndeploy_altitude = -5\n", ["--altitude", "900"], "deploy_altitude in {path}: must be a"),
        # measured before: "--ground-elevation: 6000 leaves the --altitude out of range", an option nobody typed
        (
            "altitude = 100\n",
            ["--ground-elevation", "6000"],
            "--ground-elevation: 6000 leaves the altitude in {path} out",
        ),
    ],
    ids=["pull below the ground", "exit below a typed ground"],
)
def test_a_scenarios_value_out_of_a_bound_is_named_by_who_set_the_bound(tmp_path, capsys, command, text, typed, said):
    path = scenario(tmp_path, text)
    argv = [command, "--scenario", path, *typed, "--fidelity", "fast"]
    if command == "plan":
        argv += ["--target-at", "45", "7", "--heading", "0"]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: {said.format(path=path)}")
