"""--weather on the command line: the same landing as the profile's own tables, the outputs, the members, bad input."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.errors import ParameterError

DATA = Path(__file__).parent / "data"
SOUNDING = DATA / "wyoming-sounding.txt"  # Payerne, 2020-02-22 12 UTC, 491 to 9015 m (tests/data/README)
JUMP = [
    "--freefall-drag-area", "0.5", "--canopy-diameter", "7", "--canopy-cd", "0.56", "--deploy-altitude", "1500",
    "--duration", "ground", "--drag-law", "vector", "--fidelity", "fast", "--heading", "60",
]  # fmt: skip
# the report's lumped coefficients and pull time cleared, as a scenario writes `key = false`
SCENARIO = 'drag_freefall = false\ndrag_open = false\ndeploy_time = false\nname = "weather"\n'


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    """A small ERA5-like NetCDF written here: 3 members, 3 times 3 h apart, 6 levels, a 2×2 grid.

    Heights and temperatures are the ICAO standard atmosphere's at the levels (ambiance);
    the wind grows with height, each member adds 1.5 m/s toward the east and 1 toward the south,
    and each time 2 m/s more toward the east.
    """
    import pandas as pd
    import xarray as xr
    from ambiance import Atmosphere
    from scipy.optimize import brentq

    levels = np.array([1000.0, 925.0, 850.0, 700.0, 600.0, 500.0])
    h = np.array([brentq(lambda z, p=p: Atmosphere(z).pressure[0] - 100.0 * p, -1000.0, 9000.0) for p in levels])
    geopotential = 9.80665 * 6356766.0 * h / (6356766.0 + h)
    number = np.arange(3)
    shape = (3, 3, levels.size, 2, 2)

    def field(profile, per_member=0.0, per_time=0.0):
        values = np.broadcast_to(np.asarray(profile)[None, None, :, None, None], shape).copy()
        return (
            values + per_member * number[:, None, None, None, None] + per_time * np.arange(3)[None, :, None, None, None]
        )

    data = {
        "z": field(geopotential),
        "t": field(Atmosphere(h).temperature),
        "u": field(3.0 + 0.002 * h, 1.5, 2.0),
        "v": field(1.0 + 0.001 * h, -1.0),
    }
    dims = ("number", "time", "level", "latitude", "longitude")
    ds = xr.Dataset(
        {k: (dims, v) for k, v in data.items()},
        coords={
            "number": number,
            "time": pd.date_range("2021-06-01T06:00", periods=3, freq="3h"),
            "level": levels,
            "latitude": [45.25, 45.0],
            "longitude": [7.0, 7.25],
        },
    )
    path = tmp_path_factory.mktemp("weather") / "ensemble.nc"
    ds.to_netcdf(path)
    return path


def run(args, capsys):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def landing(path):
    return json.loads(Path(path).read_text())["landing"]


def test_simulate_under_weather_lands_where_its_own_tables_land(tmp_path, capsys, ensemble):
    from paratrooper.weather.use import load_profile

    out = tmp_path / "weather.json"
    where = ["--exit", "45.1", "7.1", "--altitude", "4000", "--ground-elevation", "300"]
    code, text, err = run(
        ["simulate", *JUMP, *where, "--weather", ensemble, "--time", "2021-06-01T07:30Z", "--member", "1",
         "--json", out],
        capsys,
    )  # fmt: skip
    assert code == 0, err
    block = json.loads(out.read_text())["parameters"]["weather"]
    assert block["file"] == str(ensemble)
    assert block["time"] == "2021-06-01T07:30:00Z"
    assert (block["lat"], block["lon"], block["member"]) == (45.1, 7.1, 1)
    assert "weather:" in text
    # the same profile, written by the test as a speed,direction wind table and an atmosphere table
    p = load_profile(ensemble, 45.1, 7.1, "2021-06-01T07:30Z", 1)
    wind, air = tmp_path / "wind.csv", tmp_path / "air.csv"
    rows = zip(p.altitude, p.wind_north, p.wind_east, strict=True)
    wind.write_text(
        "altitude,speed,direction\n"
        + "".join(f"{h!r},{math.hypot(n, e)!r},{math.degrees(math.atan2(-e, -n)) % 360!r}\n" for h, n, e in rows)
    )
    rows = zip(p.altitude, p.temperature, p.pressure, p.density, strict=True)
    air.write_text(
        "altitude,temperature,pressure,density\n" + "".join(f"{a!r},{b!r},{c!r},{d!r}\n" for a, b, c, d in rows)
    )
    tables = tmp_path / "tables.json"
    code, _, err = run(
        ["simulate", *JUMP, *where, "--wind-table", wind, "--atmosphere-table", air, "--json", tables], capsys
    )
    assert code == 0, err
    a, b = landing(out), landing(tables)
    assert math.hypot(a["x"] - b["x"], a["z"] - b["z"]) < 0.01


def test_a_scenario_names_its_weather(tmp_path, capsys):
    scenario = tmp_path / "jump.toml"
    scenario.write_text(SCENARIO + f'[weather]\nfile = "{SOUNDING.resolve()}"\ntime = "2020-02-22T12:00Z"\n')
    out = tmp_path / "out.json"
    args = ["simulate", "--scenario", scenario, *JUMP, "--exit", "46.81", "6.94", "--altitude", "3500"]
    code, text, err = run([*args, "--ground-elevation", "491", "--json", out], capsys)
    assert code == 0, err
    block = json.loads(out.read_text())["parameters"]["weather"]
    assert block["file"] == str(SOUNDING.resolve())
    assert block["member"] is None
    assert json.loads(out.read_text())["parameters"]["atmosphere"] == "table"


def test_a_typed_weather_says_which_of_the_scenarios_keys_it_replaces(tmp_path, capsys):
    # measured before: the scenario's wind_x = 3 was dropped without a word (a typed --weather wins over its keys)
    scenario = tmp_path / "jump.toml"
    scenario.write_text(SCENARIO + "wind_x = 3.0\n")
    args = ["simulate", "--scenario", scenario, *JUMP, "--exit", "46.81", "6.94", "--altitude", "3500"]
    code, text, err = run(
        [*args, "--ground-elevation", "491", "--weather", SOUNDING, "--time", "2020-02-22T12:00Z"], capsys
    )
    assert code == 0, err
    assert f"weather: --weather gives the wind and the atmosphere in place of wind_x of {scenario}" in text


def bad(tmp_path, capsys, args):
    out = tmp_path / "out.json"
    code, _, err = run([*args, "--json", out], capsys)
    assert code == 2
    assert not out.exists()
    assert len(err.strip().splitlines()) == 1
    return err


def test_a_sounding_below_the_exit_is_refused_naming_both_heights(tmp_path, capsys):
    err = bad(
        tmp_path,
        capsys,
        ["simulate", *JUMP, "--exit", "46.81", "6.94", "--altitude", "9500", "--ground-elevation", "491",
         "--weather", SOUNDING, "--time", "2020-02-22T12:00Z"],
    )  # fmt: skip
    assert "reaches 9015 m, below the exit altitude 9500 m" in err


@pytest.mark.parametrize(
    ("extra", "option", "words"),
    [
        (["--time", "2021-06-02T06:00Z"], "--time", "2021-06-01T06:00:00Z to 2021-06-01T12:00:00Z"),
        (["--time", "2021-06-01T07:00Z", "--member", "7"], "--member", "members 0 to 2, not 7"),
        ([], "--time", "give --time"),
    ],
)
def test_bad_weather_input_is_one_line_and_writes_nothing(tmp_path, capsys, ensemble, extra, option, words):
    args = ["simulate", *JUMP, "--exit", "45.1", "7.1", "--altitude", "4000", "--weather", ensemble, *extra]
    err = bad(tmp_path, capsys, args)
    assert f"error: {option}:" in err
    assert words in err


@pytest.mark.parametrize("command", ["weather", "simulate"])
@pytest.mark.parametrize("lat", ["90", "-89.5"])
def test_weather_read_at_a_pole_is_refused_as_every_point_is(tmp_path, capsys, command, lat):
    # measured before: --at 90 L accepted, and four longitudes gave four winds and four drifts at one point
    args = [command, SOUNDING, "--at", lat, "0", "--time", "2020-02-22T12:00Z"]
    if command == "simulate":
        args = ["simulate", *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000", "--ground-elevation", "491",
                "--weather", *args[1:]]  # fmt: skip
    err = bad(tmp_path, capsys, args)
    assert err.startswith(
        "paratrooper: error: --at latitude: must be a latitude from -89 to 89 [degrees]: a true track has no meaning "
        "at a pole, got "
    )


def test_members_of_a_file_without_them_are_refused(tmp_path, capsys):
    args = ["dispersion", *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000", "--ground-elevation", "491"]
    err = bad(tmp_path, capsys, [*args, "--weather", SOUNDING, "--time", "2020-02-22T12:00Z", "--members", "all"])
    assert "has no ensemble members" in err


@pytest.mark.parametrize(
    ("sweep", "option", "words"),
    [
        (["--times", "2021-06-01T09:00Z", "2021-06-01T06:00Z"], "--times", "must not be before START"),
        (
            ["--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "0h"],
            "--every",
            "must be a duration from 1 s",
        ),
        # a negative step looks like an option to argparse, which said "expected one argument"
        (
            ["--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "-1h"],
            "--every",
            "must be a positive duration such as 1h, 30min or 900s, got '-1h'",
        ),
        (["--times", "2021-06-01T06:00Z", "2021-06-01T19:00Z"], "--times", "outside the times"),
        # measured before: an empty step was taken as the default 1h
        (["--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", ""], "--every", "got ''"),
    ],
)
def test_bad_sweeps_are_one_line_and_write_nothing(tmp_path, capsys, ensemble, sweep, option, words):
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "4000", "--weather", ensemble, *sweep]
    err = bad(tmp_path, capsys, args)
    assert f"error: {option}:" in err
    assert words in err


def test_members_without_a_weather_file_ask_for_the_file_first(tmp_path, capsys):
    # with no drop zone either, the drop zone was asked for first: given, the file was asked for next
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "4000", "--members", "all"]
    err = bad(tmp_path, capsys, args)
    assert "error: --members: applies to a weather file: give --weather FILE" in err


def test_weather_without_the_extra_names_it(tmp_path, capsys, ensemble, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "netCDF4", None)  # as if paratrooper[weather] were not installed
    args = ["simulate", *JUMP, "--exit", "45.1", "7.1", "--altitude", "4000", "--weather", ensemble]
    err = bad(tmp_path, capsys, [*args, "--time", "2021-06-01T07:00Z"])
    assert "paratrooper[weather]" in err


@pytest.mark.slow
def test_a_dispersion_draws_the_members_the_same_for_any_workers(tmp_path, capsys, ensemble):
    args = ["dispersion", *JUMP, "--exit", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--time", "2021-06-01T07:30Z", "--members", "all", "--samples", "6", "--seed", "4"]
    tables = []
    for workers in ("1", "2"):
        csv, out = tmp_path / f"w{workers}.csv", tmp_path / f"w{workers}.json"
        code, text, err = run([*args, "--workers", workers, "--csv", csv, "--json", out], capsys)
        assert code == 0, err
        tables.append(csv.read_text())
    assert tables[0] == tables[1]
    header = tables[0].splitlines()[0].split(",")
    assert "member" in header
    # only the members vary: all the spread is the forecast's
    spread = json.loads(out.read_text())["weather"]["forecast_spread"]
    assert spread["share"] == pytest.approx(1.0, abs=1e-12)
    assert "forecast spread: 100 %" in text


def test_a_plan_whose_members_alone_vary_is_a_dispersion_of_the_members(tmp_path, capsys, ensemble):
    # with no --vary, the members are all that varies: "varying" joined the uncertainty, None, and crashed
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "1800", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--time", "2021-06-01T07:30Z", "--members", "all", "--dz-radius", "400"]
    code, text, err = run([*args, "--samples", "3", "--seed", "2", "--quiet"], capsys)
    assert code == 0, err
    assert text.splitlines()[0] == "dispersion: 3 samples, seed 2, varying member"


@pytest.mark.slow
def test_a_sweep_plans_every_time_on_the_map(tmp_path, capsys, ensemble):
    out, page, figure = tmp_path / "sweep.json", tmp_path / "sweep.html", tmp_path / "sweep.png"
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "3h"]
    args += ["--members", "all", "--jumpers", "3", "--dz-radius", "400", "--samples", "4", "--seed", "2"]
    code, text, err = run([*args, "--json", out, "--map", page, "--sweep-figure", figure], capsys)
    assert code == 0, err
    rows = json.loads(out.read_text())["sweep"]
    assert [r["time"] for r in rows] == ["2021-06-01T06:00:00Z", "2021-06-01T09:00:00Z"]
    for r in rows:
        assert set(r["carp"]) >= {"lat", "lon"}
        assert 0.0 <= r["probability"] <= 1.0
        assert r["green_light"]["start"] == pytest.approx(-1.0)
    assert rows[0]["carp"] != rows[1]["carp"]  # the wind changed between the times
    # the sweep's release points, drawn and named by their style's label (the page has no kind names)
    assert "release points over the forecast" in page.read_text()
    assert figure.stat().st_size > 0


def guide_args(height):
    """A canopy opening `height` [m] above Payerne's ground, heading east, in the sounding's weather."""
    where = ["--open-at", "46.81", "6.94", "--heading", "90", "--ground-elevation", "491"]
    weather = ["--weather", SOUNDING, "--time", "2020-02-22T12:00Z"]
    return ["guide", "--canopy", "mc6", "--open-altitude", height, *where, *weather, "--target", "300", "400"]


@pytest.mark.slow
def test_guide_flies_the_canopy_in_the_soundings_wind_and_air(tmp_path, capsys):
    out = tmp_path / "guide.json"
    code, text, err = run([*guide_args("1000"), "--json", out], capsys)
    data = json.loads(out.read_text())
    assert code == (0 if data["reachable"] else 1), err  # a target out of reach is the run's answer, exit 1
    assert data["weather"]["file"] == str(SOUNDING)
    assert data["flight"]["atmosphere"] == "table"
    assert "weather: sounding: station 06610 Payerne" in text


def test_guide_refuses_a_profile_below_the_opening(tmp_path, capsys):
    err = bad(tmp_path, capsys, guide_args("9000"))
    assert "reaches 9015 m, below the opening at 9491 m" in err


def test_guide_refuses_a_ground_far_below_the_soundings_lowest_level(tmp_path, capsys):
    # Payerne's lowest level is its ground, 491 m: without --ground-elevation the canopy flew 0 to 300 m
    # under the wind of 491 m, and no note said so
    where = ["--open-at", "46.8", "6.9", "--heading", "90", "--target", "50", "50", "--open-altitude", "300"]
    err = bad(tmp_path, capsys, ["guide", *where, "--weather", SOUNDING, "--time", "2020-02-22T12:00Z"])
    assert err.strip() == (
        f"paratrooper: error: --weather: the ground at 0.0 m is 491.0 m below the lowest level of the profile of "
        f"{str(SOUNDING)!r} (491.0 m): the wind is held at the lowest level's at most 250 m below it, farther down it is "
        "not known; give the ground's elevation (--ground-elevation)"
    )


def test_simulate_refuses_a_ground_far_below_the_soundings_lowest_level(tmp_path, capsys):
    args = ["simulate", *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000", "--ground-elevation", "240"]
    err = bad(tmp_path, capsys, [*args, "--weather", SOUNDING, "--time", "2020-02-22T12:00Z"])
    assert "--weather: the ground at 240.0 m is 251.0 m below the lowest level of the profile" in err


@pytest.mark.slow
def test_guide_says_the_wind_is_held_down_to_a_ground_below_the_lowest_level(tmp_path, capsys):
    where = ["--open-at", "46.8", "6.9", "--heading", "90", "--target", "50", "50", "--open-altitude", "300"]
    weather = ["--weather", SOUNDING, "--time", "2020-02-22T12:00Z", "--ground-elevation", "400"]
    out = tmp_path / "guide.json"
    code, text, err = run(["guide", *where, *weather, "--json", out], capsys)
    assert code == (0 if json.loads(out.read_text())["reachable"] else 1), err  # out of reach: exit 1
    assert (
        "weather: the wind below the lowest level (491.038 m) is held at its value there, down to the ground at 400 m"
        in text
    )


def test_a_varied_wind_beside_the_files_is_refused(tmp_path, capsys):
    args = ["dispersion", *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000", "--ground-elevation", "491"]
    err = bad(
        tmp_path, capsys, [*args, "--weather", SOUNDING, "--time", "2020-02-22T12:00Z", "--vary", "wind-x=normal:0:2"]
    )
    assert "--vary wind-x=normal:0:2: the weather file gives the wind: vary wind-scale and wind-turn" in err


def test_a_varied_polar_wind_beside_the_files_is_refused_as_every_varied_wind(tmp_path, capsys):
    # it blamed --heading, which was given: the polar wind's jump was built without the track the file needs
    args = ["dispersion", *JUMP, "--altitude", "3000", "--ground-elevation", "491"]  # --heading 60 in JUMP
    weather = ["--weather", SOUNDING, "--time", "2020-02-22T12:00Z", "--at", "46.81", "6.94"]
    polar = ["--vary", "wind-speed=normal:5:1", "--vary", "wind-direction=uniform:0:360"]
    err = bad(tmp_path, capsys, [*args, *weather, *polar])
    assert err.strip() == (
        "paratrooper: error: --vary wind-direction=uniform:0:360: the weather file gives the wind: vary wind-scale "
        "and wind-turn (its speed and direction error), not wind-direction, wind-speed"
    )


def test_a_scenarios_varied_wind_beside_the_files_is_named_in_the_file(tmp_path, capsys):
    # "--vary: ..." for an [uncertainty] table, no --vary typed
    scenario = tmp_path / "s.toml"
    scenario.write_text(SCENARIO + '[uncertainty]\nwind_x = "normal:0:2"\n')
    args = ["dispersion", "--scenario", str(scenario), *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000"]
    err = bad(
        tmp_path, capsys, [*args, "--ground-elevation", "491", "--weather", SOUNDING, "--time", "2020-02-22T12:00Z"]
    )
    assert err.startswith(f"paratrooper: error: uncertainty.wind_x in {scenario}: the weather file gives the wind")


def test_a_scenarios_weather_without_its_time_is_named_in_the_file(tmp_path, capsys):
    # "--time: --weather needs the time to read", neither typed
    scenario = tmp_path / "s.toml"
    scenario.write_text(SCENARIO + f'[weather]\nfile = "{SOUNDING.resolve()}"\n')
    args = ["simulate", "--scenario", str(scenario), *JUMP, "--exit", "46.81", "6.94", "--altitude", "3000"]
    err = bad(tmp_path, capsys, [*args, "--ground-elevation", "491"])
    assert err.startswith(f"paratrooper: error: [weather] of {scenario}: needs the time to read: give time = ")


def damaged_files(folder: Path, ensemble: Path) -> dict[str, tuple[Path, str, str]]:
    """Weather files that must be refused, written here, with the words of their one line and a time they hold."""
    import xarray as xr

    from tests.test_weather_grib import corrupted, era5_grib

    grib = era5_grib(folder / "whole.grib2", edition=2).read_bytes()
    out = {}
    for label, (data, words) in corrupted(grib).items():
        path = folder / f"{label.replace(' ', '-')}.grib2"
        path.write_bytes(data)
        out[label] = (path, words, "2020-02-22T00:00Z")
    cut = folder / "cut.nc"  # a NetCDF 4 (HDF5) file cut short
    cut.write_bytes(ensemble.read_bytes()[:4000])
    out["cut NetCDF 4"] = (cut, "as NetCDF, it may be truncated or corrupted", "2021-06-01T07:00Z")
    with xr.open_dataset(ensemble) as ds:
        calm = ds.drop_vars(["u", "v"]).load()
    calm_path = folder / "calm.nc"
    calm.to_netcdf(calm_path)
    out["no wind"] = (calm_path, "has no wind (u and v on pressure levels)", "2021-06-01T07:00Z")
    return out


@pytest.mark.parametrize("command", ["simulate", "weather"])
def test_damaged_or_windless_files_are_one_line_exit_2_and_nothing_written(tmp_path, capfd, ensemble, command):
    for label, (path, words, time) in damaged_files(tmp_path, ensemble).items():
        out = tmp_path / "out.json"
        if command == "simulate":
            args = ["simulate", *JUMP, "--exit", "45.1", "7.1", "--altitude", "4000", "--weather", path]
        else:
            args = ["weather", path, "--at", "45.1", "7.1"]
        code = main([str(a) for a in [*args, "--time", time, "--json", out]])
        err = capfd.readouterr().err  # the file descriptor's: what eccodes would write there too
        assert code == 2, label
        assert not out.exists(), label
        assert len(err.strip().splitlines()) == 1, (label, err)
        assert words in err, (label, err)
        assert err.startswith(
            "paratrooper: error: --weather: " if command == "simulate" else "paratrooper: error: weather: "
        )


def test_an_exit_outside_the_files_grid_is_one_line_naming_the_option(tmp_path, capsys, ensemble):
    args = ["simulate", *JUMP, "--exit", "50", "7.1", "--altitude", "4000", "--weather", ensemble]
    err = bad(tmp_path, capsys, [*args, "--time", "2021-06-01T07:00Z"])
    assert "error: --exit: 50 is outside the latitudes of" in err
    assert "45 to 45.25" in err


@pytest.mark.parametrize(
    "key", ["wind_x = 3.0", 'wind_profile = "power"', 'atmosphere = "constant"', "air_density = 0.5", "wind_z = 1.0"]
)
def test_a_scenarios_own_wind_or_atmosphere_beside_its_own_weather_is_refused(tmp_path, capsys, key):
    # the file's wind and atmosphere replaced it without a word: exit 0, the landing of the file alone
    scenario = tmp_path / "s.toml"
    text = SCENARIO + key + f'\n[weather]\nfile = "{SOUNDING.resolve()}"\ntime = "2020-02-22T12:00Z"\n'
    scenario.write_text(text)
    args = ["simulate", "--scenario", str(scenario), *JUMP, "--exit", "46.81", "6.94", "--altitude", "4000"]
    err = bad(tmp_path, capsys, [*args, "--ground-elevation", "491"])
    name = key.split(" ")[0]
    assert (
        err == f"paratrooper: error: {name} in {scenario}: [weather] gives the wind and the atmosphere: leave it out\n"
    )


def test_a_typed_weather_file_wins_over_a_scenarios_wind_and_atmosphere(tmp_path, capsys):
    # as every option wins over its key: a scenario of a jump in the standard atmosphere, flown in a file's weather
    scenario = tmp_path / "s.toml"
    scenario.write_text(SCENARIO + 'atmosphere = "isa"\nwind_x = 3.0\n')
    args = ["simulate", "--scenario", str(scenario), *JUMP, "--exit", "46.81", "6.94", "--altitude", "4000"]
    code, _, err = run(
        [*args, "--ground-elevation", "491", "--weather", str(SOUNDING), "--time", "2020-02-22T12:00Z"], capsys
    )
    assert code == 0, err


@pytest.mark.slow
def test_a_sweep_reports_its_samples_as_they_are_taken(tmp_path, capsys, ensemble, monkeypatch):
    # measured before: nothing on stderr until the first time was planned, a minute into the docs' sweep
    import paratrooper.cli.options as options

    monkeypatch.setattr(options, "PROGRESS_INTERVAL", 0.01)
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "3h"]
    args += ["--members", "all", "--dz-radius", "400", "--samples", "4", "--seed", "2"]
    code, _, err = run(args, capsys)
    assert code == 0, err
    assert "paratrooper: sweep: " in err
    assert " of 8 samples" in err


def test_an_airspeed_is_turned_into_a_ground_speed_in_the_weathers_wind(tmp_path, capsys):
    # measured before: the ground speed was worked out in the jump's wind before --weather replaced it (none
    # here: 45 m/s over the ground), and the jumper left at another speed through the air
    args = ["plan", "--target-at", "46.81", "6.94", *JUMP, "--altitude", "3500", "--ground-elevation", "491"]
    code, text, err = run([*args, "--weather", SOUNDING, "--time", "2020-02-22T12:00Z", "--airspeed", "45"], capsys)
    assert code == 0, err
    line = next(x for x in text.splitlines() if x.startswith("aircraft: "))
    assert "the jumper leaves at 45.00 m/s through the air" in line
    assert "ground speed 45.00 m/s" not in line


@pytest.mark.parametrize(("limit", "status"), [("0.01", 1), ("100", 0)])
def test_a_sweep_with_no_go_at_every_time_exits_1(tmp_path, capsys, ensemble, limit, status):
    # each time planned, its outputs written: a NO-GO at every time is the answer `plan ... && drop` must not pass
    out = tmp_path / "sweep.json"
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "3h"]
    code, text, err = run([*args, "--max-ground-wind", limit, "--json", out, "--quiet"], capsys)
    assert code == status, err
    decisions = [r["decision"] for r in json.loads(out.read_text())["sweep"]]
    assert decisions == (["NO-GO", "NO-GO"] if status else ["GO", "GO"])


def test_a_sweep_refused_at_a_time_is_the_runs_one_line(tmp_path, capsys, ensemble, monkeypatch):
    # measured before: the sweep's header and its weather lines were printed before a later time's refusal
    from paratrooper.errors import ParameterError
    from paratrooper.planning import plan

    def refused(*args, **kwargs):
        raise ParameterError("weather", "refused at the second time")

    monkeypatch.setattr(plan, "plan_sweep", refused)
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    args += ["--weather", ensemble, "--times", "2021-06-01T06:00Z", "2021-06-01T09:00Z", "--every", "3h", "--quiet"]
    code, text, err = run(args, capsys)
    assert code == 2
    assert text == ""
    assert err == "paratrooper: error: weather: refused at the second time\n"


def test_a_sweeps_ground_is_checked_at_every_time_before_any_is_planned(tmp_path, capsys):
    # measured before: 5 of 8 times planned, 38.7 s of solving, then the ground below the lowest level of the sixth
    # refused without its time (250.2 m printed "250 m below ..., at most 250 m")
    argv = [
        "plan", "--target-at", "46.5", "8.75", "--heading", "30", "--scenario", str(DATA.parent.parent / "examples" / "windy.toml"),
        "--weather", str(DATA / "era5-bella-lui-excerpt.nc"), "--altitude", "4000",
        "--times", "2020-02-22T11:00Z", "2020-02-22T12:00Z", "--fidelity", "fast",
    ]  # fmt: skip
    err = bad(tmp_path, capsys, argv)
    assert "sweep:" not in err
    assert err.startswith("paratrooper: error: --weather: at 2020-02-22T12:00:00Z: the ground at 0.0 m is 250.")


def test_a_sweep_of_one_time_says_one_time(tmp_path, capsys, ensemble):
    # measured before: "sweep: 1 times from ..."
    args = ["plan", *JUMP, "--target-at", "45.1", "7.1", "--altitude", "2500", "--ground-elevation", "300"]
    code, out, err = run([*args, "--weather", ensemble, "--times", "2021-06-01T06:00Z", "2021-06-01T06:00Z"], capsys)
    assert code == 0, err
    assert "sweep: 1 time from 2021-06-01T06:00" in out + err


WEATHER_SCENARIO = (
    'drag_law = "vector"\ncanopy_diameter = 7.0\ncanopy_cd = 0.56\ndeploy_altitude = 1000.0\nduration = inf\n'
    'heading = 250.0\naltitude = 4000.0\nname = "wh"\n[weather]\nfile = "{file}"\ntime = "2020-02-22T13:00Z"\n'
    '[numerics]\nfidelity = "fast"\n'
)


def test_load_jump_flies_a_scenarios_weather_at_a_point_as_the_command_line_does(tmp_path, capsys):
    # measured before: load_jump dropped the [weather] without a word, a calm day of constant air in its place
    from paratrooper import simulate
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "wh.toml"
    path.write_text(WEATHER_SCENARIO.format(file=Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"))
    with pytest.raises(ParameterError, match=r"^\[weather\] of .*wh.toml: needs the point to read its profile at"):
        load_jump(path)
    out = tmp_path / "cli.json"
    assert main(["simulate", "--scenario", str(path), "--at", "46.5", "8.75", "--json", str(out), "--quiet"]) == 0
    landing = simulate(load_jump(path, at=(46.5, 8.75))).landing
    assert json.loads(out.read_text())["landing"]["x"] == pytest.approx(landing.x, abs=1e-9)
    assert json.loads(out.read_text())["landing"]["z"] == pytest.approx(landing.z, abs=1e-9)


@pytest.mark.parametrize("override", [{"atmosphere": "isa"}, {"wind_x": 5.0}])
def test_load_jump_refuses_an_override_its_scenarios_weather_replaces(tmp_path, override):
    # measured before: taken and dropped without a word, the weather's wind and air flown instead
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "wh.toml"
    path.write_text(WEATHER_SCENARIO.format(file=Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"))
    (key,) = override
    with pytest.raises(
        ParameterError, match=rf"^{key}: the \[weather\] of .*wh.toml gives the wind and the atmosphere"
    ):
        load_jump(path, at=(46.5, 8.75), **override)


def test_load_jump_names_its_point_as_a_latitude_and_longitude(tmp_path):
    # measured before: "at: must be two numbers (x, z) [degrees]"
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "wh.toml"
    path.write_text(WEATHER_SCENARIO.format(file=Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"))
    with pytest.raises(
        ParameterError, match=r"^at: must be a \(latitude, longitude\) pair \[degrees\], got \(46.5,\)$"
    ):
        load_jump(path, at=(46.5,))


def test_load_jump_of_a_pipe_reads_what_it_holds_after_a_weather_refusal(tmp_path):
    # measured before: after a [weather] refused for its point, every later call on the pipe said the same of the
    # first text, and never read the pipe again
    import os
    import threading

    from paratrooper.scenario.file import load_jump

    fifo = tmp_path / "scenario"
    os.mkfifo(fifo)
    texts = [WEATHER_SCENARIO.format(file="x.nc"), 'name = "second"\nmass = 95.0\n']

    def write(text: str) -> None:
        with open(fifo, "w", encoding="utf-8") as f:
            f.write(text)

    writer = threading.Thread(target=write, args=(texts[0],))
    writer.start()
    with pytest.raises(ParameterError, match="needs the point to read its profile at"):
        load_jump(fifo)
    writer.join(timeout=10)
    writer = threading.Thread(target=write, args=(texts[1],))
    writer.start()
    assert load_jump(fifo).jumper.mass == 95.0
    writer.join(timeout=10)


@pytest.mark.parametrize(
    ("edit", "at", "named"),
    [
        ("", (0.0, 8.75), "at"),  # measured before: "lat: 0 is outside the latitudes of ..."
        ("", (46.5, 20.0), "at"),
        ('time = "2030-01-01T00:00Z"', (46.5, 8.75), "time in the [weather] of {path}"),  # was "time: ..."
        ("member = 3", (46.5, 8.75), "member in the [weather] of {path}"),  # was "member: ..."
    ],
)
def test_load_jump_names_a_weather_readers_refusal_by_its_point_or_the_tables_key(tmp_path, edit, at, named):
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "wh.toml"
    text = WEATHER_SCENARIO.format(file=Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc")
    if edit:
        key = edit.split(" ")[0]
        text = "\n".join(edit if line.startswith(f"{key} =") else line for line in text.splitlines()) + "\n"
        if f"\n{edit}\n" not in text:  # a key the table lacks: added to it, before [numerics]
            text = text.replace("[numerics]", f"{edit}\n[numerics]")
    path.write_text(text)
    with pytest.raises(ParameterError) as info:
        load_jump(path, at=at)
    assert info.value.parameter == named.format(path=path)


def test_load_jump_names_the_override_that_set_the_bound_a_files_value_breaks():
    # measured before: "deploy_altitude in examples/isa.toml: must be ... > 3000", the keyword given unnamed
    from paratrooper.scenario.file import load_jump

    isa = Path(__file__).resolve().parents[1] / "examples" / "isa.toml"
    with pytest.raises(ParameterError) as info:
        load_jump(isa, ground_elevation=3000.0)
    assert str(info.value) == (
        f"ground_elevation: 3000 leaves the deploy_altitude in {isa} out of range (must be a finite number > 3000 "
        "and <= 5000 [m], got 1500.0): give deploy_altitude too"
    )


@pytest.mark.parametrize(
    ("path", "said"),
    [
        ("examples/isa.toml\0x", r"^scenario: 'examples/isa.toml\\x00x' is not a file name: it holds a NUL character$"),
        ("", r"^scenario: must be a file name, got ''$"),  # was "'.' is a folder"
    ],
)
def test_load_jump_refuses_a_name_no_file_has_naming_the_scenario(path, said):
    # measured before: a bare ValueError "embedded null byte"
    from paratrooper.scenario.file import load_jump

    with pytest.raises(ParameterError, match=said):
        load_jump(path)
