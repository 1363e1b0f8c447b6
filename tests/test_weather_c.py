"""A typed --weather in place of a scenario's own wind, the asked time in a refusal as it was typed, the file
named alike in every refusal, and the UDUNITS spellings of a wind's units.

The references are the test's own: the excerpt read with xarray alone (test_weather.by_hand), and written
here as the wind and atmosphere tables the same jump flies without the file.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.weather import read_profile
from paratrooper.weather.units import UNITS, unit_key
from tests.optional import needs
from tests.test_tracks_cli import one_line, run

pytestmark = needs("xarray")

from tests.test_weather import NEW, OLD, by_hand  # noqa: E402  (needs xarray)
from tests.test_weather_units import KM_PER_HOUR, KNOT, POINT, _daytime, _variant, _with  # noqa: E402

DATA = Path(__file__).parent / "data"
SOUNDING = DATA / "wyoming-sounding.txt"  # Payerne, 2020-02-22 12 UTC, 491 to 9015 m (tests/data/README)
#: The jump of examples/windy.toml, its canopy's and jumper's drag as areas, under its own wind table
#: (examples/sounding.csv's rows), which stops at 5500 m.
SCENARIO = """name = "short wind"
drag_freefall = false
drag_open = false
deploy_time = false
freefall_drag_area = 0.5
canopy_diameter = 7.0
canopy_cd = 0.56
deploy_altitude = 1500.0
drag_law = "vector"
wind_table = "short.csv"
heading = 40.0
"""
SHORT = "altitude,speed,direction\n0,4.0,250\n300,7.0,258\n4000,17.0,287\n5500,20.0,290\n"
#: Over the excerpt of ERA5 (39.25 to 39.75 N, 8.75 to 8.25 W, 12 and 13 UTC of 2022-10-14), above the
#: scenario's table.
OVER_EUROC = ["--exit", "39.45", "-8.3", "--altitude", "6000", "--ground-elevation", "100"]
EUROC_TIME = "2022-10-14T12:00Z"


def _scenario(folder: Path) -> Path:
    (folder / "short.csv").write_text(SHORT)
    path = folder / "short.toml"
    path.write_text(SCENARIO)
    return path


# --- 1. a typed --weather in place of the scenario's wind table ------------------------------------------


def _tables(folder: Path, lat: float, lon: float, time: str) -> tuple[Path, Path]:
    """The excerpt over the point, read by the test with xarray, as a speed,direction wind table and an atmosphere table."""
    p = by_hand(NEW, lat, lon, time)
    wind, air = folder / "wind.csv", folder / "air.csv"
    rows = zip(*(p[k].tolist() for k in ("altitude", "wind_north", "wind_east")))
    wind.write_text(
        "altitude,speed,direction\n"
        + "".join(f"{h!r},{math.hypot(n, e)!r},{math.degrees(math.atan2(-e, -n)) % 360!r}\n" for h, n, e in rows)
    )
    rows = zip(*(p[k].tolist() for k in ("altitude", "temperature", "pressure", "density")))
    air.write_text(
        "altitude,temperature,pressure,density\n" + "".join(f"{a!r},{b!r},{c!r},{d!r}\n" for a, b, c, d in rows)
    )
    return wind, air


@pytest.mark.slow
def test_a_typed_weather_flies_an_exit_above_the_scenarios_wind_table_in_the_files_wind(tmp_path, capsys):
    scenario = _scenario(tmp_path)
    common = ["--duration", "ground", "--fidelity", "fast"]
    weather = tmp_path / "weather.json"
    status, _, err = run(
        capsys, "simulate", "--scenario", scenario, *OVER_EUROC, *common,
        "--weather", NEW, "--time", EUROC_TIME, "--json", weather,
    )  # fmt: skip
    assert status == 0, err
    # the same jump without the scenario, in the file's wind and air as the test reads them
    wind, air = _tables(tmp_path, 39.45, -8.3, EUROC_TIME)
    typed = ["--freefall-drag-area", "0.5", "--canopy-diameter", "7", "--canopy-cd", "0.56"]
    typed += ["--deploy-altitude", "1500", "--drag-law", "vector", "--heading", "40"]
    tables = tmp_path / "tables.json"
    status, _, err = run(
        capsys, "simulate", *typed, *OVER_EUROC, *common,
        "--wind-table", wind, "--atmosphere-table", air, "--json", tables,
    )  # fmt: skip
    assert status == 0, err
    a, b = (json.loads(p.read_text())["landing"] for p in (weather, tables))
    # the two readings agree to 1e-9 m/s (test_weather.assert_matches): the landings to the solver's rounding
    assert math.hypot(a["x"] - b["x"], a["z"] - b["z"]) < 0.01


#: Each subcommand taking --weather, at the sounding's station (its lowest level is its ground, 491 m).
COMMANDS = {
    "simulate": ["simulate", "--exit", "46.81", "6.94"],
    "plan": ["plan", "--target-at", "46.81", "6.94"],
    "dispersion": ["dispersion", "--exit", "46.81", "6.94", "--vary", "wind-scale=normal:1:0.1", "--samples", "2"],
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_weather_below_the_exit_is_refused_naming_the_weather_not_the_table_it_replaces(tmp_path, capsys, command):
    scenario = _scenario(tmp_path)
    line = one_line(
        run(
            capsys, *COMMANDS[command], "--scenario", scenario, "--altitude", "9500", "--ground-elevation", "491",
            "--weather", SOUNDING, "--time", "2020-02-22T12:00Z",
        )[2]
    )  # fmt: skip
    assert line == (
        f"paratrooper: error: --weather: the profile of {str(SOUNDING)!r} reaches 9015 m, below the exit altitude "
        "9500 m: it must reach the exit"
    )


def test_a_typed_wind_table_beside_a_typed_weather_is_refused_as_given_not_as_too_short(tmp_path, capsys):
    (tmp_path / "short.csv").write_text(SHORT)
    typed = ["--freefall-drag-area", "0.5", "--canopy-diameter", "7", "--canopy-cd", "0.56", "--heading", "40"]
    status, _, err = run(
        capsys, "simulate", *typed, *OVER_EUROC, "--drag-law", "vector", "--wind-table", tmp_path / "short.csv",
        "--weather", NEW, "--time", EUROC_TIME,
    )  # fmt: skip
    assert status == 2, err
    assert one_line(err) == "paratrooper: error: --weather: gives the wind and the atmosphere: leave --wind-table out"


# --- 2. the asked time as it was typed, and the file named alike -------------------------------------------


def _refusal(capsys, path: Path, time: str) -> str:
    status, _, err = run(capsys, "weather", path, "--at", "46.6", "8.6", "--time", time)
    assert status == 2, err
    return one_line(err)


def test_a_time_half_a_second_after_the_files_last_is_refused_as_typed(tmp_path, capsys):
    # the excerpt of bella_lui holds 06, 12 and 13 UTC: 13:00:00.5 is after its last time
    path = _variant(tmp_path, "three.nc", lambda ds: ds)
    assert _refusal(capsys, path, "2020-02-22T13:00:00.5Z") == (
        f"paratrooper: error: --time: 2020-02-22T13:00:00.5Z is outside the times of {str(path)!r}: "
        "2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z"
    )


@pytest.mark.parametrize("time", ["2020-02-22T17:00:00.5Z", "2020-02-22T20:00:00Z", "2020-02-22T17:00:00.001Z"])
def test_a_time_in_a_hole_is_refused_as_typed_naming_the_file_by_its_path(tmp_path, capsys, time):
    # the file's 17:00 is read; a time after it, by a second's fraction or by hours, is in the night's hole
    path = _variant(tmp_path, "day.nc", _daytime)
    assert _refusal(capsys, path, time) == (
        f"paratrooper: error: --time: {time} falls in a hole in the times of {str(path)!r}: between "
        "2020-02-22T17:00:00Z and 2020-02-23T10:00:00Z, 17 h apart, more than 2 times its usual step of 1 h"
    )


def test_the_files_own_time_is_read(tmp_path):
    path = _variant(tmp_path, "day.nc", _daytime)
    profile = read_profile(path, lat=46.6, lon=8.6, time="2020-02-22T17:00:00Z")
    assert profile.time == "2020-02-22T17:00:00Z"


def test_a_profile_between_two_times_says_its_time_to_the_fraction_asked(tmp_path):
    path = _variant(tmp_path, "day.nc", _daytime)
    profile = read_profile(path, lat=46.6, lon=8.6, time="2020-02-22T16:30:00.25Z")
    assert profile.time == "2020-02-22T16:30:00.25Z"


def test_a_member_the_file_lacks_is_refused_naming_the_file_by_its_path(tmp_path, capsys):
    path = _variant(tmp_path, "three.nc", lambda ds: ds)
    status, _, err = run(capsys, "weather", path, "--at", "46.6", "8.6", "--time", "2020-02-22T12:00Z", "--member", "3")
    assert status == 2, err
    assert one_line(err) == f"paratrooper: error: --member: {str(path)!r} has no ensemble members: give no member"


# --- 3. the UDUNITS spellings of a wind's units --------------------------------------------------------------


@pytest.fixture(scope="module")
def expected():
    return by_hand(OLD, **POINT)


SPEEDS = [
    *[(u, 1.0) for u in ("meter second-1", "metre second-1", "meters second-1", "meter/second", "meters/second")],
    *[(u, 1.0) for u in ("meters per second", "metres per second", "m s^-1", "m s**-1", "m.s**-1", "m·s⁻¹")],
    *[(u, 1.0) for u in ("m s-1", "m/s", "metre/second", "m*s-1")],
    *[(u, KNOT) for u in ("knot", "knots", "kt", "international_knot", "knot_international", "nautical_mile/hour")],
    *[(u, KM_PER_HOUR) for u in ("km/h", "km h-1", "km.h**-1", "kilometre/hour", "kilometers per hour", "km hr-1")],
]


@pytest.mark.parametrize(("units", "factor"), SPEEDS)
def test_a_wind_in_any_udunits_spelling_of_its_unit_is_read_in_metres_per_second(tmp_path, expected, units, factor):
    change_u, change_v = _with("u", 1.0 / factor, 0.0, units), _with("v", 1.0 / factor, 0.0, units)
    path = _variant(tmp_path, "wind.nc", lambda ds: change_v(change_u(ds)))
    profile = read_profile(path, **POINT)
    # rounding of v/factor·factor in 64 bits: ~1e-15 m/s
    np.testing.assert_allclose(profile.wind_east, expected["wind_east"], rtol=0, atol=1e-9)


@pytest.mark.parametrize("units", ["ms-1", "m s", "m/s/s", "meter", "furlongs per fortnight", "m/1.5"])
def test_a_wind_in_units_that_are_no_speed_or_no_udunits_spelling_is_refused(tmp_path, capsys, units):
    # "ms-1" is per millisecond to UDUNITS, not metres per second
    path = _variant(tmp_path, "wind.nc", _with("u", 1.0, 0.0, units))
    status, _, err = run(capsys, "weather", path, "--at", "46.6", "8.6", "--time", "2020-02-22T09:00Z")
    assert status == 2, err
    assert one_line(err).startswith(f"paratrooper: error: weather: {str(path)!r}: 'u' is in units {units!r}")


@pytest.mark.parametrize("role", list(UNITS))
def test_every_spelling_in_the_units_table_is_one_its_lookup_can_reach(role):
    # a key that unit_key rewrites is never looked up: a spelling listed and still refused
    unreachable = [key for key in UNITS[role] if unit_key(key) != key]
    assert unreachable == []
