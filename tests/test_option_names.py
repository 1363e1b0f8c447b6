"""Options by their names: given once, their hints from the subcommand typed, a target's two names.

``--target X Z`` is a local point in metres in ``dispersion`` and ``guide``;
``--target-at LAT LON`` is a latitude and longitude in every subcommand
(``plan``'s former ``--target`` is still taken, with a note).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import build_parser, main
from paratrooper.errors import ParameterError
from tests.test_hostile_round import no_solve, refused  # noqa: F401  (a fixture)


def parse_refused(argv: list[str], capsys) -> str:
    """The one line argparse's exit (status 2, as at the command line) printed for `argv`."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["size", "--mass", "80", "--mass", "90"],
            "paratrooper: error: --mass: given twice (--mass 80, then --mass 90): give it once",
        ),
        (
            ["size", "--mass=80", "--mass", "90"],
            "paratrooper: error: --mass: given twice (--mass 80, then --mass 90): give it once",
        ),
        (
            ["simulate", "--wind-x", "3", "--heading", "10", "--heading", "20"],
            "paratrooper: error: --heading: given twice (--heading 10, then --heading 20): give it once",
        ),
        (
            ["plan", "--target", "45", "7", "--target-at", "46", "7", "--heading", "3"],
            "paratrooper: error: --target-at: given twice (--target 45 7, then --target-at 46 7): give it once",
        ),
    ],
)
def test_an_option_given_twice_is_refused_naming_both(argv, line, capsys, no_solve):  # noqa: F811
    # argparse kept the last silently: --mass 80 --mass 90 was a 90-kg jump
    assert parse_refused(argv, capsys) == line


def test_an_option_made_to_be_repeated_is_still_taken_each_time():
    args = build_parser().parse_args(["dispersion", "--vary", "mass=normal:80:5", "--vary", "wind-x=normal:0:1"])
    assert args.vary == ["mass=normal:80:5", "wind-x=normal:0:1"]


def test_a_value_after_the_options_end_is_not_an_option_given_twice():
    # '--' ends the options: what follows is not looked at (and argparse refuses it as an extra argument)
    parser = build_parser()
    with pytest.raises(SystemExit) as stop:
        parser.parse_args(["size", "--mass", "80", "--", "--mass"])
    assert stop.value.code == 2


def test_the_hint_for_an_abbreviation_names_the_subcommands_own_options(capsys):
    # simulate has no --target-at: the hint must not offer another subcommand's option
    line = parse_refused(["simulate", "--target", "1", "2"], capsys)
    assert line == "paratrooper: error: unrecognized arguments: --target 1 2"
    line = parse_refused(["simulate", "--alt", "3000"], capsys)
    assert line.endswith("(--alt is not an option: options are taken by their whole names, such as --altitude)")


def test_plans_former_target_spelling_is_the_same_option_and_says_so(capsys):
    parser = build_parser()
    old = parser.parse_args(["plan", "--target", "45", "7", "--heading", "3"])
    new = parser.parse_args(["plan", "--target-at", "45", "7", "--heading", "3"])
    assert old.target_at == new.target_at == [45.0, 7.0]
    # an error is one line, naming the option as it was typed (the note comes once the inputs are checked)
    line = refused(["plan", "--target", "95", "7", "--heading", "3"], capsys)
    assert line.startswith("paratrooper: error: --target latitude: must be a latitude from -89 to 89"), line


def test_plans_former_target_spelling_is_noted_once_the_inputs_are_checked(capsys, gekko_tmp):
    assert main(["plan", "--target", "45", "7", "--heading", "3", "--fidelity", "fast"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("note: plan's --target LAT LON is now --target-at"), err


PLAN_SHORT = ["plan", "--target-at", "45", "7", "--heading", "30", "--drag-law", "vector", "--samples", "3"]


# --- dispersion --target-at ----------------------------------------------------------------------

DISPERSION = ["dispersion", "--drag-law", "vector", "--fidelity", "fast", "--quiet", "--seed", "1", "--workers", "1"]
DISPERSION += ["--vary", "wind-x=normal:2:1", "--samples", "3"]


@pytest.mark.parametrize(
    ("extra", "line"),
    [
        (
            ["--target-at", "45.01", "7"],
            "paratrooper: error: --target-at: needs the exit on the map: give --exit LAT LON and --heading DEG (the "
            "aircraft's true track)",
        ),
        (
            ["--exit", "45", "7", "--heading", "30", "--target-at", "45.01", "7", "--target", "1", "2"],
            "paratrooper: error: --target-at: give either --target X Z (local metres) or --target-at LAT LON, not both",
        ),
        (
            ["--exit", "45", "7", "--heading", "30", "--target-at", "95", "7"],
            "paratrooper: error: --target-at latitude: must be a latitude from -90 to 90 [degrees], got 95.0",
        ),
    ],
)
def test_dispersions_target_at_is_refused_before_any_solve(extra, line, capsys, no_solve):  # noqa: F811
    assert refused([*DISPERSION, *extra], capsys) == line


def test_dispersions_target_at_is_at_most_1000_km_from_the_exit(capsys, no_solve):  # noqa: F811
    line = refused([*DISPERSION, "--exit", "45", "7", "--heading", "30", "--target-at", "-45", "7"], capsys)
    # 90 degrees of a meridian: about 10,000 km
    assert re.fullmatch(r"paratrooper: error: --target-at: is 99\d\d km from the exit; at most 1000 km", line), line


def test_dispersions_target_at_is_the_local_point_it_lies_at(tmp_path, capsys, gekko_tmp):
    from pyproj import Geod

    # 900 m along the track from the exit, by pyproj's direct problem: x = 900, z = 0 in the track frame
    lon, lat, _ = Geod(ellps="WGS84").fwd(7.0, 45.0, 30.0, 900.0)
    out = tmp_path / "d.json"
    argv = [
        *DISPERSION,
        "--exit",
        "45",
        "7",
        "--heading",
        "30",
        "--target-at",
        repr(lat),
        repr(lon),
        "--json",
        str(out),
    ]
    assert main(argv) == 0
    target = json.loads(out.read_text())["statistics"]["target"]
    assert target["x"] == pytest.approx(900.0, abs=1e-6)
    assert target["z"] == pytest.approx(0.0, abs=1e-6)


# --- a parameter given two ways ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["dispersion", "--samples", "3", "--mass", "90", "--vary", "mass=normal:80:5"],
            "paratrooper: error: --vary mass=normal:80:5: varies mass, which --mass gives too: give one "
            "(the distribution's centre is the nominal)",
        ),
        (
            [*PLAN_SHORT, "--wind-x", "5", "--vary", "wind-x=normal:0:1", "--dz-radius", "500"],
            "paratrooper: error: --vary wind-x=normal:0:1: varies wind_x, which --wind-x gives too: give one "
            "(the distribution's centre is the nominal)",
        ),
        (
            [
                "dispersion",
                "--drag-law",
                "vector",
                "--heading",
                "90",
                "--wind-x",
                "3",
                "--vary",
                "wind-speed=normal:10:1",
                "--vary",
                "wind-direction=normal:0:1",
            ],
            "paratrooper: error: --vary wind-direction=normal:0:1: varies the wind, which --wind-x gives too: give one",
        ),
        (
            ["simulate", "--canopy", "t10", "--drag-open", "5", "--drag-law", "vector"],
            "paratrooper: error: --drag-open: gives the canopy's drag, which --canopy t10 sets: give one of them",
        ),
        (
            ["plan", "--target-at", "45", "7", "--heading", "30", "--duration", "100"],
            "paratrooper: error: --duration: a plan runs every jump to the ground: leave --duration out (or 'ground')",
        ),
    ],
)
def test_a_parameter_given_two_ways_is_refused_naming_both(argv, line, capsys, no_solve):  # noqa: F811
    # each pair was taken, one of the two dropped without a word
    assert refused(argv, capsys) == line


def test_a_drawn_pull_altitude_replaces_the_reports_pull_timer_and_keeps_a_typed_one():
    from paratrooper.cli.options import jump_from_args, uncertain_base
    from paratrooper.planning.uncertainty import Uniform

    parser = build_parser()
    drawn = {"deploy_altitude": Uniform(1000.0, 2000.0)}
    args = parser.parse_args(["dispersion"])
    report = jump_from_args(args)
    assert report.flat["deploy_time"] == 60.0  # the report pulls by time
    # the 60-s timer fired first, at 1518 m, for every draw below it; --deploy-altitude clears it alike
    base = uncertain_base(args, report, drawn)
    assert base.flat["deploy_time"] is None
    assert base.flat["deploy_altitude"] == 1500.0  # the distribution's centre, the nominal jump's
    # a timer the user typed stays beside the drawn altitude: the first to fire deploys
    args = parser.parse_args(["dispersion", "--deploy-time", "50"])
    assert uncertain_base(args, jump_from_args(args), drawn).flat["deploy_time"] == 50.0


@pytest.mark.parametrize("command", ["dispersion", "plan"])
def test_plan_and_dispersion_are_not_bounded_by_simulates_duration(command):
    # a pull at 95 s was refused as 'after the end of the simulation (duration = 90 s)', a bound they do not have
    from paratrooper.cli import options

    parser = build_parser()
    where = ["--target-at", "45", "7", "--heading", "30"] if command == "plan" else []
    args = parser.parse_args([command, *where, "--deploy-time", "95", "--altitude", "8000"])
    jump = options.jump_from_args(args)
    assert jump.duration == math.inf
    assert jump.flat["deploy_time"] == 95.0


# --- a scenario's heading is the aircraft's track ------------------------------------------------

WINDY = str(Path(__file__).resolve().parent.parent / "examples" / "windy.toml")


def test_a_scenarios_heading_places_the_exit_on_the_map_as_heading_does():
    from paratrooper.cli.plan import exit_frame

    parser = build_parser()
    from_file = exit_frame(parser.parse_args(["dispersion", "--scenario", WINDY, "--exit", "45", "7"]))
    typed = exit_frame(parser.parse_args(["dispersion", "--scenario", WINDY, "--exit", "45", "7", "--heading", "50"]))
    assert from_file.heading == 30.0  # windy.toml: heading = 30.0, the aircraft's track
    assert typed.heading == 50.0  # the option over the file, as for every parameter


def test_plan_flies_a_scenarios_heading(tmp_path, capsys, gekko_tmp):
    out = tmp_path / "p.json"
    assert main(["plan", "--scenario", WINDY, "--target-at", "45", "7", "--fidelity", "fast", "--json", str(out)]) == 0
    assert json.loads(out.read_text())["heading"] == 30.0


# --- parameters that change nothing -------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["simulate", "--wind-x", "5", "--wind-exponent", "0.3", "--drag-law", "vector"],
            "paratrooper: error: --wind-exponent: applies to the power-law wind profile (wind_profile power): "
            "it changes nothing in this jump",
        ),
        (
            ["simulate", "--wind-x", "5", "--wind-profile", "power", "--wind-roughness", "0.1", "--drag-law", "vector"],
            "paratrooper: error: --wind-roughness: applies to the log-law wind profile (wind_profile log): "
            "it changes nothing in this jump",
        ),
        (
            ["simulate", "--wind-turn", "90"],
            "paratrooper: error: --wind-turn: acts on the wind, and the jump has none: it changes nothing in this jump",
        ),
        (
            ["dispersion", "--drag-law", "vector", "--wind-x", "5", "--vary", "wind-roughness=uniform:0.01:0.1"],
            "paratrooper: error: --vary wind-roughness=uniform:0.01:0.1: varies wind_roughness, which applies to "
            "the log-law wind profile (wind_profile log): it changes nothing in this jump",
        ),
        # a profile of no wind: it was taken, and the jump flew in still air
        (
            ["simulate", "--wind-profile", "log", "--drag-law", "vector"],
            "paratrooper: error: --wind-profile: shapes the wind with height, and the jump has none: it changes "
            "nothing in this jump",
        ),
        (
            ["guide", "--canopy", "mc6", "--open-altitude", "1000", "--target", "300", "400", "--wind-profile", "log"],
            "paratrooper: error: --wind-profile: shapes the wind with height, and the jump has none: it changes "
            "nothing in this jump",
        ),
        (
            ["dispersion", "--vary", "wind-scale=normal:1:0.1"],
            "paratrooper: error: --vary wind-scale=normal:1:0.1: varies wind_scale, which acts on the wind, and the "
            "jump has none: it changes nothing in this jump",
        ),
    ],
)
def test_a_parameter_that_changes_nothing_is_refused(argv, line, capsys, no_solve):  # noqa: F811
    assert refused(argv, capsys) == line


def test_guides_wind_options_that_change_nothing_are_refused(capsys, no_solve):  # noqa: F811
    line = refused(["guide", "--open-altitude", "300", "--target", "1", "1", "--wind-scale", "2"], capsys)
    assert (
        line
        == "paratrooper: error: --wind-scale: acts on the wind, and the jump has none: it changes nothing in this jump"
    )


def test_a_scenario_key_that_changes_nothing_is_refused_naming_the_file(tmp_path, capsys, no_solve):  # noqa: F811
    path = tmp_path / "s.toml"
    path.write_text('wind_x = 3\ndrag_law = "vector"\nwind_exponent = 0.2\n')
    line = refused(["simulate", "--scenario", str(path)], capsys)
    assert line == (
        f"paratrooper: error: wind_exponent in {path}: applies to the power-law wind profile (wind_profile power): "
        "it changes nothing in this jump"
    )


def test_a_scale_of_a_varied_wind_is_taken():
    from paratrooper.cli.options import check_centres
    from paratrooper.planning.uncertainty import Normal
    from paratrooper.scenario.jump import REPORT_JUMP

    # the base has no wind, each sample its own: the scale acts on it
    uncertainty = {"wind_x": Normal(0.0, 1.0), "wind_scale": Normal(1.0, 0.1)}
    check_centres(
        REPORT_JUMP.with_(drag_law="vector"), uncertainty, {"wind_x": "--vary a", "wind_scale": "--vary b"}, None
    )


@pytest.mark.parametrize("typed", ["1_0", "٨٠", "８０", "1e_3"])
def test_a_number_is_typed_in_plain_digits(typed, capsys):
    # Python's float() reads these as numbers nobody typed: 10, 80, 80
    line = parse_refused(["size", "--mass", typed], capsys)
    assert line == f"paratrooper: error: --mass: must be a number, got {typed!r}"


LOEN = str(Path(__file__).resolve().parent / "data" / "skyderby-loen-jump.CSV")


@pytest.mark.parametrize(
    ("extra", "line"),
    [
        (
            ["--no-bands", "--band-height", "100"],
            "paratrooper: error: --band-height: sets the banded wind's bands, which --no-bands leaves out: give one",
        ),
        (["--scenario-out", "x.json"], "paratrooper: error: --scenario-out: must end in .toml, got 'x.json'"),
    ],
)
def test_fits_options_that_would_be_dropped_or_misread_are_refused(extra, line, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    got = refused(["fit", LOEN, *extra], capsys)
    assert got.startswith(line), got


def test_a_typed_heading_turns_a_scenarios_wind_table_over_the_scenarios_own():
    from paratrooper.cli.options import jump_from_args
    from paratrooper.physics.wind import read_wind_table

    parser = build_parser()
    sounding = Path(WINDY).parent / "sounding.csv"
    for typed in (["--heading", "200"], []):
        args = parser.parse_args(["simulate", "--scenario", WINDY, "--exit", "45", "7", *typed])
        table = jump_from_args(args).flat["wind_table"]
        heading = 200.0 if typed else 30.0  # the option, else the file's heading = 30
        expected = read_wind_table(sounding, heading, on_map=True)
        assert np.array_equal(table.wind_x, expected.wind_x), typed
        assert np.array_equal(table.wind_z, expected.wind_z), typed


def test_a_scenarios_heading_without_a_table_is_the_track_on_the_map(tmp_path):
    from paratrooper.cli.options import jump_from_args
    from paratrooper.cli.plan import exit_frame

    path = tmp_path / "hd.toml"
    path.write_text("heading = 30.0\nmass = 80.0\n")
    args = build_parser().parse_args(["simulate", "--scenario", str(path), "--exit", "45", "7"])
    assert jump_from_args(args).flat["mass"] == 80.0
    assert exit_frame(args).heading == 30.0


@pytest.mark.parametrize("text", ["normal:٨٠:1", "uniform:1_0:2_0", "choice:٨٠:9_0"])
def test_a_distributions_numbers_are_typed_in_plain_digits(text):
    from paratrooper.errors import ParameterError
    from paratrooper.planning.uncertainty import parse_distribution

    with pytest.raises(ParameterError, match="the numbers must be numbers"):
        parse_distribution(text)


def test_a_scenario_written_by_the_package_with_every_key_at_its_default_is_taken(tmp_path):
    # fit --scenario-out and write_jump write every parameter, the wind profile's shape at its defaults too
    from paratrooper.cli.options import jump_from_args
    from paratrooper.scenario.file import write_jump
    from paratrooper.scenario.jump import REPORT_JUMP

    path = tmp_path / "written.toml"
    write_jump(REPORT_JUMP.with_(wind_x=3.0, drag_law="vector"), path)
    assert "wind_exponent" in path.read_text()
    args = build_parser().parse_args(["simulate", "--scenario", str(path)])
    assert jump_from_args(args).flat["wind_x"] == 3.0


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--figure-format", "svg"],
        ["simulate", "--figure-format=svg"],
        ["guide", "--figure-format", "pdf"],
        ["track", "tests/data/skyderby-loen-jump.CSV", "--figure-format", "svg"],
        ["fit", "tests/data/skyderby-loen-jump.CSV", "--figure-format", "svg"],
    ],
)
def test_a_figure_format_without_figures_is_refused(argv, capsys, no_solve):  # noqa: F811
    # the format of files nobody asked for: it wrote nothing and said nothing
    line = parse_refused(argv, capsys)
    assert line.endswith(
        "error: --figure-format: is for --figures, which is not given: give --figures too, or leave --figure-format out"
    )


def test_a_figure_format_with_figures_writes_in_that_format(tmp_path, capsys):
    assert main(["simulate", "--fidelity", "report", "--figures", str(tmp_path), "--figure-format", "svg"]) == 0
    assert {p.suffix for p in tmp_path.iterdir()} == {".svg"}


@pytest.mark.parametrize(
    "vary",
    ["aad-altitude=uniform:300:700", "aad-altitude=normal:500:50:300:700", "aad-altitude=choice:400:1499"],
)
def test_a_spread_of_an_aad_that_never_fires_under_a_fixed_pull_is_refused(vary, capsys, no_solve):  # noqa: F811
    # every draw below the 1500-m pull: the AAD never fired, and 200 samples were the nominal 200 times
    line = refused(["dispersion", "--deploy-altitude", "1500", "--duration", "ground", "--vary", vary], capsys)
    assert line == (
        f"paratrooper: error: --vary {vary}: varies aad_altitude to at most "
        f"{vary.rsplit(':', 1)[1]} m, below the pull at 1500 m (deploy_altitude): the AAD never fires, "
        "and the spread changes nothing in this jump"
    )


def test_a_spread_of_an_aad_that_may_fire_first_is_taken(capsys):
    from paratrooper.cli.options import _check_aad_fires
    from paratrooper.planning.uncertainty import Uniform
    from paratrooper.scenario.jump import Jump

    jump = Jump.from_dict({"deploy_time": None, "deploy_altitude": 1500.0, "duration": math.inf})
    assert _check_aad_fires(jump, {"aad_altitude": Uniform(1000.0, 1700.0)}, {}) is None


def test_a_scenario_value_beside_its_own_uncertainty_of_another_centre_is_refused(tmp_path, capsys, no_solve):  # noqa: F811
    # the samples were centred on 0 while the file (and its JSON's base) said 2
    scenario = tmp_path / "u.toml"
    scenario.write_text('drag_law = "vector"\nwind_x = 2\n[uncertainty]\nwind_x = "normal:0:1"\n')
    line = refused(["dispersion", "--scenario", str(scenario), "--samples", "3"], capsys)
    assert line == (
        f"paratrooper: error: wind_x in {scenario}: is 2, and its [uncertainty] wind_x is centred on 0: give one "
        "(the distribution's centre is the nominal)"
    )


def test_a_scenario_value_at_its_uncertaintys_centre_is_taken(tmp_path):
    import argparse

    from paratrooper.cli.options import uncertainty_of
    from paratrooper.scenario.file import read_scenario

    scenario = tmp_path / "u.toml"
    scenario.write_text('drag_law = "vector"\nwind_x = 2\n[uncertainty]\nwind_x = "normal:2:1"\n')
    args = argparse.Namespace(scenario=scenario, vary=[])
    found, where = uncertainty_of(args, read_scenario(scenario))
    assert found["wind_x"].center == 2.0


@pytest.mark.parametrize("text", ["1e3", "1000.0", "1000"])
def test_a_whole_number_written_as_a_float_is_taken(text):
    assert build_parser().parse_args(["simulate", "--max-iter", text]).max_iter == 1000


def test_a_scenarios_whole_number_written_as_a_float_is_taken():
    from paratrooper.validation import check_whole

    # TOML's 1e3 is a float: "must be a whole number from 1 to 100000, got 1000.0" contradicted itself
    assert check_whole("max_iter", 1e3) == 1000
    with pytest.raises(ParameterError, match="must be a whole number from 1 to 100000, got 2.5"):
        check_whole("max_iter", 2.5)


def test_a_scenarios_weather_time_may_be_tomls_own_date_time(tmp_path):
    from paratrooper.scenario.file import scenario_weather

    scenario = tmp_path / "w.toml"
    scenario.write_text('[weather]\nfile = "f.nc"\ntime = 2022-10-14T12:00:00+02:00\n')
    assert scenario_weather(scenario)["time"] == "2022-10-14T10:00:00Z"
    scenario.write_text('[weather]\nfile = "f.nc"\ntime = 2022-10-14T10:00:00\n')  # local: UTC, as a string's
    assert scenario_weather(scenario)["time"] == "2022-10-14T10:00:00Z"


def test_a_scenarios_weather_file_is_named_as_the_scenario_gives_it(tmp_path, capsys, no_solve):  # noqa: F811
    # it said "--weather: file ... does not exist", an option nobody typed
    scenario = tmp_path / "w.toml"
    scenario.write_text('drag_law = "vector"\n[weather]\nfile = "nope.nc"\ntime = "2022-10-14T10:00Z"\n')
    line = refused(["simulate", "--scenario", str(scenario), "--heading", "30", "--exit", "39.45", "-8.3"], capsys)
    assert line.startswith(f"paratrooper: error: file in the [weather] of {scenario}: file ")


def test_an_exit_height_that_leaves_the_pull_out_of_range_is_named_as_typed(capsys, no_solve):  # noqa: F811
    # it blamed --altitude, which the user did not type, with the altitude it made (1400)
    argv = ["plan", "--scenario", "examples/windy.toml", "--heading", "30", "--target-at", "45", "7"]
    line = refused([*argv, "--ground-elevation", "500", "--exit-height", "900"], capsys)
    assert line.startswith(
        "paratrooper: error: --exit-height: 900 m above the ground leaves the deploy_altitude in examples/windy.toml "
        "out of range"
    )


def test_an_airspeed_whose_ground_speed_is_out_of_range_is_named_as_typed(capsys, no_solve):  # noqa: F811
    # it blamed --aircraft-speed with the ground speed computed from it (403.15), over a 400 limit
    argv = ["plan", "--scenario", "examples/windy.toml", "--heading", "30", "--target-at", "45", "7"]
    line = refused([*argv, "--ground-elevation", "0", "--airspeed", "400"], capsys)
    assert line.startswith("paratrooper: error: --airspeed: the tail wind at the exit altitude (3.59 m/s) makes ")


def test_a_drawn_canopy_cd_without_a_diameter_is_named_by_its_distribution(capsys, no_solve):  # noqa: F811
    # it blamed --canopy-diameter, which nobody typed: the draw cleared the report's lumped canopy drag
    line = refused(["dispersion", "--vary", "canopy-cd=choice:0.5:0.6", "--samples", "3"], capsys)
    assert line == (
        "paratrooper: error: --vary canopy-cd=choice:0.5:0.6: varies canopy_cd, which replaces the jump's "
        "drag_open: give --canopy-diameter too (canopy_diameter and canopy_cd go together)"
    )


def test_a_jump_with_no_trigger_is_not_blamed_on_a_typed_duration(tmp_path, capsys, no_solve):  # noqa: F811
    # it said "--duration: 50 leaves the --deploy-time out of range": nothing was out of range
    scenario = tmp_path / "none.toml"
    scenario.write_text("deploy_time = false\n")
    line = refused(["simulate", "--scenario", str(scenario), "--duration", "50"], capsys)
    assert line == (
        f"paratrooper: error: deploy_time in {scenario}: give a deploy trigger: deploy_time, deploy_altitude "
        "or aad_altitude"
    )


@pytest.mark.parametrize("command", ["simulate", "guide"])
def test_every_member_is_no_option_of_a_single_flight(command, capsys, no_solve):  # noqa: F811
    # simulate and guide fly one flight under one profile: they flew the first member and said "3 members"
    line = parse_refused([command, "--members", "all"], capsys)
    assert line == "paratrooper: error: unrecognized arguments: --members all"
    assert main([command, "--help"]) == 0
    assert "--members" not in capsys.readouterr().out


def test_a_full_brake_point_without_brakes_is_refused_in_simulate_too(capsys, no_solve):  # noqa: F811
    line = refused(["simulate", "--canopy", "mc6", "--brake-airspeed", "2", "--brake-glide-ratio", "0.5"], capsys)
    assert line.startswith("paratrooper: error: --brake-airspeed: is the full-brake point, and the canopy flies")


def test_a_scenarios_heading_serves_the_weather_as_a_typed_one(tmp_path):
    # "--heading: --weather needs the aircraft's true track", with the track in the scenario
    from paratrooper.cli.options import jump_from_args

    scenario = tmp_path / "day.toml"
    scenario.write_text(
        'drag_law = "vector"\naltitude = 4000.0\ndeploy_time = false\ndeploy_altitude = 1500.0\nheading = 40.0\n'
    )
    argv = ["simulate", "--scenario", str(scenario), "--weather", "tests/data/era5-bella-lui-excerpt.nc"]
    argv += ["--time", "2020-02-22T12:00Z", "--exit", "46.6", "8.6", "--ground-elevation", "500"]
    turned = jump_from_args(build_parser().parse_args(argv))
    typed = jump_from_args(build_parser().parse_args([*argv, "--heading", "40"]))
    assert turned.flat["wind_table"] == typed.flat["wind_table"]


def test_a_loads_key_in_a_scenario_without_groups_is_refused(tmp_path, capsys, no_solve):  # noqa: F811
    # a stick's plan dropped the file's exit_interval of 7 s without a word
    scenario = tmp_path / "day.toml"
    scenario.write_text("exit_interval = 7.0\n")
    line = refused(["plan", "--scenario", str(scenario), "--target-at", "45", "7", "--heading", "30"], capsys)
    assert line == (
        f"paratrooper: error: exit_interval in {scenario}: is a load's, and the file has no [[groups]]: "
        "give the groups, or leave it out"
    )


@pytest.mark.parametrize(
    ("table", "key", "said"),
    [
        # a key's fault by the key, as "file in the [weather] of FILE" was; the table's own by the table
        ("member = 1.5", "member in the ", "must be a whole number, got 1.5"),
        ("time = 5", "time in the ", "must be an ISO 8601 time such as 2020-02-22T06:00Z, got 5"),
        ("members = 3", "", "unknown key 'members'; did you mean member? known: file, member, time"),
    ],
)
def test_a_scenarios_weather_table_is_named_with_its_file(tmp_path, table, key, said):
    from paratrooper.scenario.file import scenario_weather

    scenario = tmp_path / "w.toml"
    scenario.write_text(f'[weather]\nfile = "f.nc"\n{table}\n')
    where = re.escape(f"{key}[weather] of {scenario}")
    with pytest.raises(ParameterError, match=rf"^{where}: {re.escape(said)}$"):
        scenario_weather(scenario)


def test_a_scenarios_weather_file_that_names_a_folder_is_named_by_its_key(tmp_path):
    # measured before: "[weather] of FILE: file '...' names a folder", where every other fault of the file key
    # said "file in the [weather] of FILE"
    from paratrooper.scenario.file import scenario_weather

    scenario = tmp_path / "w.toml"
    scenario.write_text('[weather]\nfile = "f.nc/"\n')
    with pytest.raises(ParameterError, match=rf"^file in the {re.escape(f'[weather] of {scenario}')}: "):
        scenario_weather(scenario)


def test_a_scenarios_heading_turns_its_polar_wind_as_a_typed_one(tmp_path):
    # "heading in pw.toml: applies to a speed,direction wind table file or a jump on the map"
    polar = '[uncertainty]\nwind_speed = "normal:5:0.5"\nwind_direction = "normal:270:3"\n'
    own, typed = tmp_path / "own.toml", tmp_path / "typed.toml"
    own.write_text('drag_law = "vector"\nheading = 90.0\n' + polar)
    typed.write_text('drag_law = "vector"\n' + polar)
    runs = []
    for argv in (["--scenario", str(own)], ["--scenario", str(typed), "--heading", "90"]):
        out = tmp_path / f"{len(runs)}.json"
        assert main(["dispersion", *argv, "--samples", "2", "--seed", "1", "--quiet", "--json", str(out)]) == 0
        runs.append(json.loads(out.read_text())["statistics"]["landing"]["mean"])
    assert runs[0] == runs[1]


def test_a_scenarios_lone_wind_speed_is_named_by_its_uncertainty_table(tmp_path, capsys, no_solve):  # noqa: F811
    # it said "--vary: wind-speed and wind-direction go together", and no --vary was typed
    scenario = tmp_path / "u.toml"
    scenario.write_text('drag_law = "vector"\n[uncertainty]\nwind_speed = "normal:3:1"\n')
    line = refused(["dispersion", "--scenario", str(scenario), "--samples", "2"], capsys)
    assert line == (
        f"paratrooper: error: uncertainty.wind_speed in {scenario}: wind_speed and wind_direction go together "
        "(a fixed one as choice:VALUE)"
    )


@pytest.mark.parametrize(
    ("extra", "line"),
    [
        (["--brakes", "0.5"], "--brakes: needs the full-brake point: give --brake-airspeed and --brake-glide-ratio"),
        (
            ["--brakes", "0.5", "--brake-airspeed", "5"],
            "--brake-glide-ratio: --brake-airspeed and --brake-glide-ratio go together: give both",
        ),
    ],
)
def test_a_canopy_built_from_options_names_the_options(extra, line, capsys, no_solve):  # noqa: F811
    # the canopy's own words named its keys (brake_airspeed) to a user who typed options
    got = refused(
        ["guide", "--canopy", "ram-air", "--open-altitude", "1000", "--target", "1500", "300", *extra], capsys
    )
    assert got == f"paratrooper: error: {line}"


@pytest.mark.slow
def test_a_profile_is_taken_beside_a_wind_drawn_for_each_sample(capsys):
    # each sample has a wind of its own for the profile to shape
    argv = ["dispersion", "--drag-law", "vector", "--wind-profile", "power", "--vary", "wind-x=normal:3:1"]
    assert main([*argv, "--samples", "2", "--seed", "1", "--quiet", "--deploy-altitude", "1000"]) == 0


def test_a_wind_scale_is_taken_beside_a_wind_drawn_for_each_sample(capsys):
    # --wind-scale 2 --vary wind-x=... was refused: "acts on the wind, and the jump has none"
    argv = ["dispersion", "--drag-law", "vector", "--wind-scale", "2", "--vary", "wind-x=normal:3:1"]
    assert main([*argv, "--samples", "2", "--seed", "1", "--quiet", "--deploy-altitude", "1000"]) == 0


@pytest.mark.parametrize(
    ("argv", "hint"),
    [
        (
            ["plan", "--target-at", "45", "7", "--every", "1", "h"],
            "(--every takes one value, here '1': 'h' is left over)",
        ),
        (["simulate", "--mass=80", "kg"], "(--mass takes one value, here '80': 'kg' is left over)"),
        (["plan", "--target-at", "45", "7", "8"], "(--target-at takes 2 values, here '45 7': '8' is left over)"),
    ],
)
def test_a_word_left_over_after_an_options_values_is_named_with_the_option(capsys, argv, hint):
    line = parse_refused(argv, capsys)
    assert line.endswith(hint)


def test_a_word_after_a_switch_gets_no_hint(capsys):
    # --quiet takes no value: nothing is left over from it
    line = parse_refused(["simulate", "--quiet", "kg"], capsys)
    assert line == "paratrooper: error: unrecognized arguments: kg"


@pytest.mark.parametrize("word", ["--bogus", "-x"])
def test_an_unknown_option_after_a_value_is_not_called_left_over(capsys, word):
    # measured before: "--bogus (--altitude takes one value, here '4000': '--bogus' is left over)"
    line = parse_refused(["simulate", "--altitude", "4000", word], capsys)
    assert line == f"paratrooper: error: unrecognized arguments: {word}"


@pytest.mark.parametrize(
    ("text", "said"),
    [
        (
            "[glide_canopy]\nairsped = 10.0\n",
            "glide_canopy.airsped in {s}: is not a gliding canopy's field; did you mean airspeed",
        ),
        (
            '[weather]\nfile = "f.nc"\ntim = "2020-02-22T12:00Z"\n',
            "[weather] of {s}: unknown key 'tim'; did you mean time?",
        ),
        (
            "[uncertainty]\nmass = {distribution = 'uniform', lo = 70, high = 90}\n",
            "unknown key 'lo' of Uniform; did you mean low?",
        ),
    ],
    ids=["glide_canopy", "weather", "uncertainty"],
)
def test_a_misspelt_key_of_a_scenarios_table_is_met_with_the_closest_names(tmp_path, capsys, text, said):
    # measured before: the known keys listed, no "did you mean", as the jump's own keys have it
    scenario = tmp_path / "s.toml"
    scenario.write_text(text)
    assert main(["dispersion", "--scenario", str(scenario), "--samples", "2"]) == 2
    assert said.format(s=scenario) in capsys.readouterr().err


def test_a_misspelt_key_of_a_load_group_is_met_with_the_closest_names(tmp_path):
    from paratrooper.planning.load import load_from_table

    table = {"groups": [{"name": "a", "kind": "belly", "jumpers": 2, "opening_alt": 1000.0}]}
    with pytest.raises(
        ParameterError, match=r"group 1 \('a'\): unknown key 'opening_alt'; did you mean opening_altitude"
    ):
        load_from_table(table, "two.toml")


def test_two_groups_of_one_name_are_refused_naming_the_file(tmp_path):
    # measured before: "--groups: group names must differ; 'x' is given twice", the only refusal of a load file
    # that did not name it
    from paratrooper.planning.load import load_from_table

    group = {"name": "x", "kind": "belly", "jumpers": 2, "opening_altitude": 1000.0}
    with pytest.raises(ParameterError) as info:
        load_from_table({"groups": [group, dict(group)]}, "two.toml")
    assert info.value.message == "two.toml: group names must differ; 'x' is given twice"


@pytest.mark.parametrize(
    ("text", "meant"),
    [
        ('[unceratinty]\nmass = "normal:80:5"\n', "uncertainty"),
        ('[wether]\nfile = "x.nc"\n', "weather"),
        ('[numeric]\nfidelity = "fast"\n', "numerics"),
        ('[[gruops]]\nname = "a"\n', "groups"),
    ],
    ids=["uncertainty", "weather", "numerics", "groups"],
)
def test_a_misspelt_table_of_a_scenario_is_met_with_its_name(tmp_path, capsys, text, meant):
    # measured before: "[unceratinty] ... did you mean duration?", and no suggestion for the others
    scenario = tmp_path / "s.toml"
    scenario.write_text(text)
    assert main(["dispersion", "--scenario", str(scenario), "--samples", "2"]) == 2
    assert f"is not a jump parameter; did you mean {meant}" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("table", "said"),
    [
        ('["w.csv"]', "wind_table in {s}: must be a CSV file name (beside the scenario) or a [wind_table] table"),
        ('""', "wind_table in {s}: must be a file name, got ''"),
    ],
    ids=["a list", "empty"],
)
def test_a_scenarios_wind_table_of_the_wrong_kind_is_named_not_its_heading(tmp_path, capsys, table, said):
    # measured before: "heading in s.toml: applies to ..." for the list, and "'<folder>' is a folder" for ""
    scenario = tmp_path / "s.toml"
    scenario.write_text(f'heading = 30.0\ndrag_law = "vector"\nwind_table = {table}\n')
    assert main(["simulate", "--scenario", str(scenario)]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: " + said.format(s=scenario))


def test_an_unknown_key_of_a_load_group_names_the_group(tmp_path):
    # measured before: "group 3: unknown key 'colour'", where every other refusal of a group names it
    from paratrooper.planning.load import load_from_table

    table = {
        "groups": [{"name": "tandem", "kind": "tandem", "jumpers": 2, "opening_altitude": 1500.0, "colour": "red"}]
    }
    with pytest.raises(ParameterError, match=r"^groups: two.toml: group 1 \('tandem'\): unknown key 'colour'; "):
        load_from_table(table, "two.toml")


def test_an_option_of_another_subcommand_without_a_subcommand_says_the_options_are_simulates(capsys):
    # measured before: "unrecognized arguments: --target-at 45 7", with no word of the simulate it ran as
    assert parse_refused(["--target-at", "45", "7"], capsys) == (
        "paratrooper: error: unrecognized arguments: --target-at 45 7 (no subcommand given, so the options are "
        "simulate's; --target-at is an option of dispersion, plan and guide: name the subcommand first)"
    )
    # a misspelt option of simulate's is no other's: it was told to name a subcommand
    assert parse_refused(["--fidelty", "fast"], capsys) == "paratrooper: error: unrecognized arguments: --fidelty fast"
    # another subcommand's option has one hint: it was also "not an option: options are taken by their whole names"
    assert parse_refused(["--figure", "x"], capsys) == (
        "paratrooper: error: unrecognized arguments: --figure x (no subcommand given, so the options are "
        "simulate's; --figure is an option of dispersion and weather: name the subcommand first)"
    )


def test_a_dispersions_target_at_without_an_exit_is_refused_before_its_weather_is_read(capsys):
    # measured before: the weather file read at --target-at and refused for its profile, then for the drag law,
    # before the target was said to need the exit
    excerpt = Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"
    weather = ["--weather", str(excerpt), "--time", "2020-02-22T12:00Z"]
    argv = ["dispersion", *weather, "--vary", "mass=normal:80:5", "--target-at", "46", "8", "--heading", "30"]
    assert refused(argv, capsys) == "paratrooper: error: --target-at: needs the exit on the map: give --exit LAT LON"


@pytest.mark.parametrize(
    ("argv", "said"),
    [
        (["simulate", "--kml", "x.kml"], "--kml: needs the exit on the map: give --exit LAT LON and --heading DEG"),
        # measured before: "--heading: applies to a speed,direction wind table or --exit only: give --wind-table"
        (["simulate", "--heading", "30", "--kml", "x.kml"], "--kml: needs the exit on the map: give --exit LAT LON"),
        # measured before: "--exit: --geojson and --kml need the exit point: give --exit LAT LON and --heading"
        ([*DISPERSION, "--heading", "30", "--geojson", "x.json"], "--geojson: needs the exit on the map: give --exit"),
    ],
)
def test_a_map_output_without_the_exit_is_named_as_typed_and_asks_only_for_what_is_missing(argv, said, capsys):
    line = refused(argv, capsys)
    assert line.startswith(f"paratrooper: error: {said}")
    assert line.endswith("(the aircraft's true track)") == ("--heading" not in argv)


@pytest.mark.parametrize(
    ("argv", "status"),
    [(["--altitude", "abc"], 2), (["simulate", "--mass"], 2), (["track"], 2), (["nosuch"], 2), (["--version"], 0)],
)
def test_main_returns_the_parsers_status_as_every_other(argv, status, capsys):
    # measured before: argparse's refusals raised SystemExit(2) out of main(), where an out-of-range value returned 2;
    # a notebook's rc = main([...]) met an exception for one bad input and a status for the other
    assert main(argv) == status
    capsys.readouterr()
