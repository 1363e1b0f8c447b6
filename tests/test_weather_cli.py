"""``paratrooper weather`` on the command line: the table, strict JSON, a wind table that ``simulate``
reads back, the figure, the file description, and bad input as one line, exit status 2, nothing written."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.physics.wind import read_wind_table
from paratrooper.weather import read_profile
from tests.optional import needs
from tests.test_tracks_cli import one_line, run

pytestmark = needs("xarray")

DATA = Path(__file__).parent / "data"
OLD = DATA / "era5-bella-lui-excerpt.nc"
SOUNDING = DATA / "wyoming-sounding.txt"
POINT = ("--at", "46.6", "8.6", "--time", "2020-02-22T09:00Z")


def test_weather_prints_the_profile_and_writes_json_csv_and_figure(tmp_path, capsys):
    paths = {k: tmp_path / f"p.{k}" for k in ("json", "csv", "png")}
    status, out, err = run(
        capsys, "weather", OLD, *POINT, "--json", paths["json"], "--csv", paths["csv"], "--figure", paths["png"]
    )
    assert status == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("weather over 46.6, 8.6 at 2020-02-22T09:00:00Z from ")
    assert lines[1].split()[:3] == ["p", "[hPa]", "altitude"]
    assert lines[2].split()[0] == "1000.0"  # lowest level first
    assert any(line.startswith("note: time: linear between") for line in lines), lines
    data = json.loads(paths["json"].read_text(), parse_constant=lambda c: pytest.fail(f"not strict JSON: {c}"))
    profile = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    assert data["file"] == str(OLD)
    assert (data["lat"], data["lon"], data["time"], data["member"]) == (46.6, 8.6, "2020-02-22T09:00:00Z", None)
    assert [lv["altitude"] for lv in data["levels"]] == list(profile.altitude)
    assert set(data["levels"][0]) == {"pressure", "altitude", "wind_north", "wind_east", "temperature", "density"}
    assert data["times"] == list(profile.file_times)
    assert data["grid_spacing"] == [0.25, 0.25]
    assert data["notes"] == list(profile.notes)
    assert paths["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_wind_table_reads_back_as_the_profile(tmp_path, capsys):
    table = tmp_path / "wind.csv"
    status, _, err = run(capsys, "weather", OLD, *POINT, "--csv", table)
    assert status == 0, err
    profile = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    # a heading of 0 puts x toward the north and z toward the east
    north = read_wind_table(table, heading=0.0, on_map=True)
    np.testing.assert_allclose(north.altitude, profile.altitude, atol=1e-3)
    np.testing.assert_allclose(north.wind_x, profile.wind_north, atol=2e-4)
    np.testing.assert_allclose(north.wind_z, profile.wind_east, atol=2e-4)
    # heading east, the east wind is along the track and the north wind blows to its left (-z)
    east = read_wind_table(table, heading=90.0, on_map=True)
    np.testing.assert_allclose(east.wind_x, profile.wind_east, atol=2e-4)
    np.testing.assert_allclose(east.wind_z, -np.asarray(profile.wind_north), atol=2e-4)


def test_simulate_takes_the_wind_table_on_the_map(tmp_path, capsys):
    table = tmp_path / "wind.csv"
    assert run(capsys, "weather", OLD, *POINT, "--csv", table)[0] == 0
    status, out, err = run(
        capsys,
        "simulate",
        "--wind-table",
        table,
        "--exit",
        "46.6",
        "8.6",
        "--heading",
        "90",
        "--drag-law",
        "vector",
        "--fidelity",
        "fast",
        "--altitude",
        "3000",
        "--deploy-altitude",
        "1200",
        "--ground-elevation",
        "500",
        "--duration",
        "ground",
    )
    assert status == 0, err
    assert "landing" in out


def test_without_a_point_it_describes_the_file(capsys):
    status, out, err = run(capsys, "weather", OLD)
    assert status == 0, err
    assert out.splitlines() == [
        f"netcdf file {str(OLD)!r}",
        "times: 3, 2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z",
        "grid: latitudes 46.25 to 46.75, longitudes 8.5 to 9, spacing 0.25 by 0.25 deg",
        "levels: 14, 1000 to 600 hPa",
        "variables: z, t, u, v",
    ]


def test_json_to_standard_output_sends_the_table_to_standard_error(capsys):
    status, out, err = run(
        capsys, "weather", SOUNDING, "--at", "46.8", "6.9", "--time", "2020-02-22T12:00Z", "--json", "-"
    )
    assert status == 0, err
    assert json.loads(out)["grid_spacing"] is None
    assert "weather over 46.8, 6.9" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (("--at", "40", "8.6", "--time", "2020-02-22T09:00Z"), r"--at: 40 is outside the latitudes of"),
        (("--at", "46.6", "20", "--time", "2020-02-22T09:00Z"), r"--at: 20 is outside the longitudes of"),
        (
            ("--at", "46.6", "8.6", "--time", "2020-02-23T00:00Z"),
            r"--time: 2020-02-23T00:00:00Z is outside the times of .*: 2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z",
        ),
        (("--at", "46.6", "8.6", "--time", "noon"), r"--time: must be an ISO 8601 time"),
        ((*POINT, "--member", "4"), r"--member: .* has no ensemble members"),
        (("--at", "46.6", "8.6"), r"--time: is needed with --at"),
        ((*POINT, "--figure", "{tmp}/p.jpg"), r"--figure: must end in .png, .svg or .pdf"),
        (
            ("--json", "{tmp}/p.json"),
            r"--json: needs a point and a time, the profile's: give --at LAT LON and --time ISO \(without them",
        ),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, argv, message):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    status, out, err = run(capsys, "weather", OLD, *argv, "--csv", tmp_path / "w.csv")
    assert status == 2
    assert one_line(err).startswith("paratrooper: error: ")
    assert __import__("re").search(message, err), err
    assert list(tmp_path.iterdir()) == []


def test_a_file_that_is_not_weather_is_one_line(tmp_path, capsys):
    text = tmp_path / "notes.txt"
    text.write_text("light winds\n")
    status, _, err = run(capsys, "weather", text, *POINT, "--json", tmp_path / "p.json")
    assert status == 2
    assert one_line(err) == (
        f"paratrooper: error: weather: {str(text)!r} is not a NetCDF, GRIB or University of Wyoming "
        "TEXT:LIST sounding file"
    )
    assert not (tmp_path / "p.json").exists()


def test_an_output_that_is_the_input_is_refused_before_reading(capsys):
    status, _, err = run(capsys, "weather", OLD, *POINT, "--json", OLD)
    assert status == 2
    assert "is the input FILE" in one_line(err)


def test_the_figure_draws_speed_direction_and_temperature():
    from paratrooper.plotting.weather import plot_profile, plot_wind_direction

    profile = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    drawn = plot_profile(profile)
    speed = np.hypot(profile.wind_north, profile.wind_east)
    np.testing.assert_allclose(drawn["speed"]["line"].get_xdata(), speed)
    np.testing.assert_allclose(drawn["temperature"]["line"].get_ydata(), profile.altitude)
    direction = plot_wind_direction(profile)["points"].get_xdata()
    # the direction the wind blows from: the wind toward (n, e) comes from atan2(-e, -n)
    expected = [math.degrees(math.atan2(-e, -n)) % 360.0 for n, e in zip(profile.wind_north, profile.wind_east)]
    np.testing.assert_allclose(direction, expected, atol=1e-9)


def test_a_sweep_ending_years_after_the_file_names_its_times_not_every(capsys):
    # measured before: "--every: plans 70130 times, at most 169: give a longer --every", which --every was not typed
    # and a longer one does not bring the end into the file
    new = DATA / "era5-euroc-excerpt.nc"
    argv = ["plan", "--weather", new, "--target-at", "39.45", "-8.3", "--heading", "40", "--altitude", "3500"]
    status, out, err = run(
        capsys, *argv, "--ground-elevation", "100", "--times", "2022-10-14T12:00Z", "2030-10-14T13:00Z"
    )
    assert status == 2
    assert one_line(err) == (
        f"paratrooper: error: --times: 2030-10-14T13:00:00Z is outside the times of '{new}': "
        "2022-10-14T12:00:00Z to 2022-10-14T13:00:00Z"
    )


def test_a_scenarios_heading_turns_its_own_weather_files_winds_as_a_typed_one_does(tmp_path, capsys):
    # measured before: "heading in FILE: applies to a speed,direction wind table file or a jump on the map", and
    # without the key "--weather needs the aircraft's true track": only a typed --heading worked
    (tmp_path / "sc").mkdir()
    scenario = tmp_path / "sc" / "w.toml"
    scenario.write_text(
        f"drag_law = 'vector'\nheading = 30.0\naltitude = 4000.0\n[weather]\nfile = '{OLD}'\n"
        "time = '2020-02-22T06:00Z'\n",
        encoding="utf-8",
    )
    status, own, _ = run(capsys, "simulate", "--scenario", scenario, "--at", "46.5", "9")
    assert status == 0
    status, typed, _ = run(capsys, "simulate", "--scenario", scenario, "--at", "46.5", "9", "--heading", "30")
    assert status == 0
    assert own == typed


def scenario_refusal(tmp_path, capsys, text, command, *options):
    """The scenario file of `text`, and the one line by which `command` over it refuses (exit 2).

    A dispersion gets a parameter to vary and two samples.
    """
    scenario = tmp_path / "w.toml"
    scenario.write_text(text, encoding="utf-8")
    argv = [command, "--scenario", scenario, *options]
    if command == "dispersion":
        argv += ["--vary", "mass=normal:80:5", "--samples", "2"]
    status, _, err = run(capsys, *argv)
    assert status == 2
    return scenario, one_line(err)


@pytest.mark.parametrize("command", ["simulate", "dispersion"])
def test_a_scenarios_own_weather_without_a_track_is_named_as_the_scenarios(tmp_path, capsys, command):
    # measured before: "--heading: --weather needs the aircraft's true track", an option nobody typed
    text = f"drag_law = 'vector'\n[weather]\nfile = '{OLD}'\ntime = '2020-02-22T06:00Z'\n"
    scenario, line = scenario_refusal(tmp_path, capsys, text, command, "--at", "46.5", "9")
    assert line == (
        f"paratrooper: error: --heading: the [weather] of {scenario} needs the aircraft's true track, to turn the "
        "file's winds into the jump's axes: give --heading DEG (0 to 360), or heading in the scenario"
    )


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (("simulate", "--at", "46.5", "9", "--atmosphere", "isa"), "--atmosphere"),
        # measured before: "--wind-x: comes from the jump with --scenario: change it in the scenario file", whose
        # file then refused the key as its [weather]'s
        (("guide", "--exit", "46.5", "9", "--target-at", "46.51", "9", "--wind-x", "3"), "--wind-x"),
        (("guide", "--exit", "46.5", "9", "--target-at", "46.51", "9", "--air-density", "1.2"), "--air-density"),
    ],
)
def test_an_option_a_scenarios_own_weather_replaces_is_refused_naming_the_scenarios_weather(
    tmp_path, capsys, argv, option
):
    # measured before: "--weather: gives the wind and the atmosphere: leave --atmosphere out", an option nobody typed
    text = (
        f"drag_law = 'vector'\nheading = 30.0\ndeploy_altitude = 1000.0\ndeploy_time = false\n[weather]\n"
        f"file = '{OLD}'\ntime = '2020-02-22T06:00Z'\n"
    )
    scenario, line = scenario_refusal(tmp_path, capsys, text, *argv)
    assert line == (
        f"paratrooper: error: {option}: the [weather] of {scenario} gives the wind and the atmosphere: leave "
        f"{option} out"
    )


@pytest.mark.parametrize(
    ("command", "heading", "advice"),
    [
        ("guide", "heading = 30.0\n", "give --exit LAT LON"),
        ("dispersion", "heading = 30.0\n", "give --exit LAT LON"),
        ("guide", "", "give --exit LAT LON and --heading DEG (the aircraft's true track)"),
        ("dispersion", "", "give --exit LAT LON and --heading DEG (the aircraft's true track)"),
    ],
)
def test_a_target_on_the_map_without_the_exit_asks_for_the_heading_only_where_none_is_known(
    tmp_path, capsys, command, heading, advice
):
    # measured before: "give --exit LAT LON and --heading DEG" beside a scenario that sets the heading
    text = f"drag_law = 'vector'\n{heading}deploy_altitude = 1000.0\ndeploy_time = false\n"
    _, line = scenario_refusal(tmp_path, capsys, text, command, "--target-at", "46.51", "9")
    assert line == f"paratrooper: error: --target-at: needs the exit on the map: {advice}"


@pytest.mark.parametrize("typed", [("--member", "0"), ("--csv", "w.csv"), ("--figure", "w.png")])
def test_an_option_of_a_profile_without_its_point_is_named_as_typed(tmp_path, capsys, monkeypatch, typed):
    # measured before: "--at: --json, --csv, --figure and --member need a point ...", naming --at, which nobody typed
    monkeypatch.chdir(tmp_path)
    status, out, err = run(capsys, "weather", OLD, *typed)
    assert status == 2
    assert one_line(err) == (
        f"paratrooper: error: {typed[0]}: needs a point and a time, the profile's: give --at LAT LON and --time ISO "
        "(without them the file is described)"
    )
    assert list(tmp_path.iterdir()) == []
