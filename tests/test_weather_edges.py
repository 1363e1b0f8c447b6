"""Weather at its edges: times numpy cannot hold, a table continued far above its top, file data no jump
may fly in, options that the file replaces, a point just outside the grid, and outputs all written or none."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import OutputError, ParameterError, WeatherError
from paratrooper.physics.atmosphere import TabulatedAtmosphere
from paratrooper.weather import describe, read_profile
from tests.optional import Lazy, needs
from tests.test_atmosphere_table import LAPSE, R0, R, hydrostatic
from tests.test_tracks_cli import one_line, run
from tests.test_weather_use_cli import JUMP

pytestmark = needs("xarray")
xr = Lazy("xarray")

from tests.test_weather import OLD, _variant  # noqa: E402  (needs xarray)

DATA = Path(__file__).parent / "data"
SOUNDING = DATA / "wyoming-sounding.txt"
#: A point and a time inside the excerpt (46.25 to 46.75 N, 8.5 to 9 E; 06, 12 and 13 UTC).
AT = ("--at", "46.6", "8.6")
TIME = "2020-02-22T12:00Z"
#: The ICAO standard atmosphere's tropopause temperature [K] (Doc 7488/3, Table D), written here.
TROPOPAUSE = 216.65
#: A jump at the excerpt's point, and a canopy opening there, each before its solve.
SIMULATE = ["simulate", *JUMP, "--exit", "46.6", "8.6", "--altitude", "3000", "--ground-elevation", "500"]
GUIDE = ["guide", "--open-at", "46.6", "8.6", "--heading", "40", "--open-altitude", "1000", "--ground-elevation", "500"]


def refused(capsys, tmp_path, *argv) -> str:
    """The one line of a refusal: exit status 2, no traceback and no output file written."""
    out = tmp_path / "out.json"
    status, _, err = run(capsys, *argv, "--json", out)
    assert status == 2, err
    assert not out.exists()
    return one_line(err)


# --- 1. times beyond numpy's nanoseconds ------------------------------------------------------------


@pytest.mark.parametrize("time", ["2604-09-12T06:00Z", "1582-10-10T00:00Z"])
def test_weather_refuses_a_time_numpy_would_wrap_naming_the_time_typed(tmp_path, capsys, time):
    line = refused(capsys, tmp_path, "weather", OLD, *AT, "--time", time)
    assert line == (
        f"paratrooper: error: --time: {time[:-1]}:00Z is outside the times of {str(OLD)!r}: "
        "2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z"
    )


def test_simulate_refuses_the_same_time_in_the_same_words(tmp_path, capsys):
    line = refused(capsys, tmp_path, *SIMULATE, "--weather", OLD, "--time", "2604-09-12T06:00Z")
    assert line == (
        f"paratrooper: error: --time: 2604-09-12T06:00:00Z is outside the times of {str(OLD)!r}: "
        "2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z"
    )


def test_a_sounding_at_a_time_numpy_would_wrap_is_refused(tmp_path, capsys):
    # a sounding is used at any time (its note says how far off): the time must still be the one asked
    line = refused(capsys, tmp_path, "weather", SOUNDING, *AT, "--time", "2604-09-12T06:00Z")
    assert line.startswith("paratrooper: error: --time: 2604-09-12T06:00:00Z is outside the times a weather file")


def test_the_reader_refuses_a_time_beyond_nanoseconds_instead_of_wrapping_it():
    from paratrooper.weather.read import parse_time

    with pytest.raises(WeatherError, match=r"^time: 2604-09-12T06:00:00Z is outside"):
        parse_time("2604-09-12T06:00Z")


def test_the_reader_keeps_the_last_second_nanoseconds_hold():
    from paratrooper.weather.read import parse_time

    assert parse_time("2262-04-11T23:47:16Z") == np.datetime64("2262-04-11T23:47:16", "ns")


@pytest.mark.parametrize(
    ("text", "moment"),
    [
        ("2020-02-22T24:00Z", "2020-02-23T00:00"),
        ("2020-02-22T24:00:00", "2020-02-23T00:00"),
        ("2020-02-28T24:00:00.000Z", "2020-02-29T00:00"),  # 2020 is a leap year
        ("2020-12-31T24:00+02:00", "2020-12-31T22:00"),
    ],
)
def test_iso_8601s_end_of_day_is_the_next_days_midnight(text, moment):
    # ISO 8601 writes the end of a day as 24:00; Python's reader refused it
    from paratrooper.weather.read import parse_time

    assert parse_time(text) == np.datetime64(moment, "ns")


@pytest.mark.parametrize("text", ["2020-02-22T24:01Z", "2020-02-22T24:00:01Z", "2020-02-30T24:00Z"])
def test_a_time_past_the_end_of_a_day_is_still_refused(text):
    from paratrooper.weather.read import parse_time

    with pytest.raises(WeatherError, match="must be an ISO 8601 time"):
        parse_time(text)


def test_the_sweeps_times_follow_the_readers_rule():
    from datetime import datetime, timezone

    from paratrooper.weather.use import parse_time

    assert parse_time("2020-02-22T24:00Z", "--times") == datetime(2020, 2, 23, tzinfo=timezone.utc)
    with pytest.raises(ParameterError, match="^--times: must be an ISO 8601 time"):
        parse_time("2020-02-22T25:00Z", "--times")


def _time_units(tmp_path, units: str, shift: int = 0) -> Path:
    """The excerpt with its time coordinate's units made `units` and `shift` added to its values, nothing else changed."""
    netCDF4 = pytest.importorskip("netCDF4")
    path = tmp_path / "times.nc"
    shutil.copyfile(OLD, path)
    with netCDF4.Dataset(path, "a") as ds:
        ds["time"].setncattr("units", units)
        ds["time"][:] = ds["time"][:] + shift
    return path


#: The excerpt's first time, 1053150, read as days since 1900-01-01 (its hours are 2020-02-22T06:00).
IN_DAYS = np.datetime_as_string(np.datetime64("1900-01-01", "D") + np.timedelta64(1053150, "D")) + "T00:00:00Z"
#: The times a weather file can be read at: those ``datetime64[ns]`` holds, to the whole second.
READABLE = "1677-09-21T00:12:44Z to 2262-04-11T23:47:16Z"


def test_a_file_whose_times_are_past_nanoseconds_is_refused_naming_its_time_coordinate(tmp_path):
    # its times wrapped round to NaT, and the file was said to have no time coordinate
    path = _time_units(tmp_path, "days since 1900-01-01")
    with pytest.raises(WeatherError) as caught:
        read_profile(path, lat=46.6, lon=8.6, time=TIME)
    assert str(caught.value) == (
        f"weather: '{path}': 'time': its times in 'days since 1900-01-01' are outside the times a weather file "
        f"can be read at, {READABLE}: its 1053150 at index 0 is {IN_DAYS}"
    )


def test_describe_refuses_a_file_whose_times_are_past_nanoseconds(tmp_path):
    # it described the file without its times line, silently
    path = _time_units(tmp_path, "days since 1900-01-01")
    with pytest.raises(WeatherError, match=r"'time': its times in 'days since 1900-01-01' are outside the times"):
        describe(path)


@pytest.mark.parametrize("point", [(), (*AT, "--time", TIME)], ids=["describe", "profile"])
def test_the_command_line_refuses_a_file_whose_times_are_past_nanoseconds(tmp_path, capsys, point):
    path = _time_units(tmp_path, "days since 1900-01-01")
    status, _, err = run(capsys, "weather", path, *point)
    assert status == 2
    assert one_line(err) == (
        f"paratrooper: error: weather: '{path}': 'time': its times in 'days since 1900-01-01' are outside the times "
        f"a weather file can be read at, {READABLE}: its 1053150 at index 0 is {IN_DAYS}"
    )


def test_a_time_coordinate_counted_from_year_1_gives_the_times_of_the_excerpt(tmp_path):
    # the reference date was made nanoseconds first, and year 1 wrapped round to 1754
    hours = int((np.datetime64("1900-01-01", "h") - np.datetime64("0001-01-01", "h")) / np.timedelta64(1, "h"))
    path = _time_units(tmp_path, "hours since 1-1-1 00:00:0.0", shift=hours)
    assert describe(path).times == describe(OLD).times


# --- 2. a table continued far above its top ---------------------------------------------------------


def _table(top_temperature: float) -> TabulatedAtmosphere:
    """Two rows, 0 and 4000 m, hydrostatic between them on the standard lapse, the top at `top_temperature`."""
    heights = (0.0, 4000.0)
    temps = (top_temperature - LAPSE * R0 * 4000.0 / (R0 + 4000.0), top_temperature)
    p_top = hydrostatic(4000.0, 101325.0, 0.0, lambda z: temps[0] + LAPSE * R0 * z / (R0 + z))
    pressures = (101325.0, p_top)
    return TabulatedAtmosphere(heights, temps, pressures, tuple(p / (R * t) for p, t in zip(pressures, temps)))


def _lapse_to_tropopause(table: TabulatedAtmosphere):
    top, t_top = table.altitudes[-1], table.temperatures[-1]
    return lambda z: max(t_top + LAPSE * (R0 * z / (R0 + z) - R0 * top / (R0 + top)), TROPOPAUSE)


@pytest.mark.parametrize("z", [15000.0, 40000.0, 80000.0])
def test_above_the_tropopause_the_temperature_stays_at_the_standard_tropopauses(z):
    table = _table(262.0)
    assert table.temperature(z) == pytest.approx(TROPOPAUSE, abs=1e-6)


@pytest.mark.parametrize("z", [15000.0, 40000.0, 80000.0])
def test_far_above_the_table_the_pressure_is_hydrostatic_on_the_lapse_then_isothermal(z):
    table = _table(262.0)
    expected = hydrostatic(z, table.pressures[-1], table.altitudes[-1], _lapse_to_tropopause(table))
    assert table.pressure(z) == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("z", [15000.0, 40000.0, 80000.0])
def test_far_above_the_table_the_density_is_its_pressure_over_r_t(z):
    table = _table(262.0)
    expected = hydrostatic(z, table.pressures[-1], table.altitudes[-1], _lapse_to_tropopause(table)) / (R * TROPOPAUSE)
    assert table.density(z) == pytest.approx(expected, rel=1e-6)


def test_the_density_at_the_top_of_the_standard_atmosphere_is_positive_as_an_array_too():
    # the arrays' path of the same continuation (a figure, a GEKKO guess), where 80 km once took log(<0)
    table = _table(262.0)
    assert np.all(table.density(np.array([20000.0, 80000.0])) > 0.0)


def test_a_top_row_colder_than_the_tropopause_is_isothermal_from_it():
    table = _table(205.0)
    top = table.altitudes[-1]
    expected = hydrostatic(20000.0, table.pressures[-1], top, lambda z: 205.0)
    assert table.pressure(20000.0) == pytest.approx(expected, rel=1e-6)


def test_the_continuation_starts_at_the_top_rows_own_temperature():
    table = _table(262.0)
    assert table.temperature(4000.0) == pytest.approx(262.0, abs=1e-6)


def test_the_note_says_where_the_lapse_stops():
    note = _table(262.0).outside(0.0, 5000.0)
    assert "constant once it is 216.65 K" in note


# --- 3 and 5. file data no jump may fly in ----------------------------------------------------------


def _negative_temperature(ds):
    ds["t"][dict(time=1)] = -5.0  # 12 UTC only
    return ds


def _fast_wind(speed: float):
    def change(ds):
        ds["u"][dict(level=5)] = speed
        return ds

    return change


def _corner(variable: str, value: float):
    def change(ds):
        ds[variable][dict(time=1, level=5, latitude=0, longitude=0)] = value
        return ds

    return change


def _pressure_rising(ds):
    ds["z"].values = ds["z"].values[:, ::-1]  # the heights of the levels in the opposite order
    return ds


BAD = {
    # a temperature no air has is refused as the file's before the table would refuse it
    "cold": (_negative_temperature, "'{path}': 't' (units 'K') is -5.00 K at "),
    # a grid point's wind no air has, named before it is blended with its neighbours
    "fast": (_fast_wind(500.0), "'{path}': 'u' is 500 m/s at 800 hPa at 2020-02-22T12:00:00Z at the grid point "),
    "1e308": (_fast_wind(1e308), "'{path}': 'u' is 1e+308 m/s at 800 hPa at 2020-02-22T12:00:00Z at the grid point "),
    # one grid point of the four around the point, at one level and time: blended with its neighbours, 0 K read
    # as a temperature that passed and 300 m/s as 85 m/s
    "corner-cold": (
        _corner("t", 0.0),
        "'{path}': 't' is 0 K at 800 hPa at 2020-02-22T12:00:00Z at the grid point 46.75, 8.5, outside the air's",
    ),
    "corner-fast": (
        _corner("u", 300.0),
        "'{path}': 'u' is 300 m/s at 800 hPa at 2020-02-22T12:00:00Z at the grid point 46.75, 8.5, outside the 150",
    ),
    # an infinite wind was taken as no value and its level dropped, while 9999 m/s was refused
    "corner-inf": (
        _corner("u", np.inf),
        "'{path}': 'u' is inf m/s at 800 hPa at 2020-02-22T12:00:00Z at the grid point 46.75, 8.5, outside the 150",
    ),
    # heights in the opposite order put 1000 hPa kilometres up: refused as the geopotential's
    "upside-down": (_pressure_rising, "'{path}': 'z' (units 'm**2 s**-2') puts 1000 hPa at "),
}


@pytest.mark.parametrize("label", sorted(BAD))
def test_weather_refuses_data_no_jump_may_fly_in_naming_the_file(tmp_path, capsys, label):
    change, words = BAD[label]
    path = _variant(tmp_path, f"{label}.nc", change)
    line = refused(capsys, tmp_path, "weather", path, *AT, "--time", TIME)
    assert line.startswith("paratrooper: error: weather: " + words.format(path=path)), line


@pytest.mark.parametrize("label", sorted(BAD))
def test_simulate_blames_weather_for_the_files_data(tmp_path, capsys, label):
    change, words = BAD[label]
    path = _variant(tmp_path, f"{label}.nc", change)
    line = refused(capsys, tmp_path, *SIMULATE, "--weather", path, "--time", TIME)
    assert line.startswith("paratrooper: error: --weather: " + words.format(path=path)), line


@pytest.mark.parametrize("label", ["cold", "fast"])
def test_guide_blames_weather_for_the_files_data(tmp_path, capsys, label):
    change, words = BAD[label]
    path = _variant(tmp_path, f"{label}.nc", change)
    line = refused(capsys, tmp_path, *GUIDE, "--target", "10", "10", "--weather", path, "--time", TIME)
    assert line.startswith("paratrooper: error: --weather: " + words.format(path=path)), line


def test_the_reader_refuses_a_negative_temperature_as_the_weathers():
    from paratrooper.weather import Profile

    with pytest.raises(ParameterError, match=r"^weather: temperature in 'f.nc' must be > 0"):
        Profile((1e5, 9e4), (100.0, 1000.0), (0.0, 0.0), (0.0, 0.0), (280.0, -5.0), (1.2, -60.0), source="f.nc")


def test_an_atmosphere_table_whose_pressure_rises_is_refused():
    with pytest.raises(ParameterError, match=r"^atmosphere_table: pressure must fall as the altitude rises; at 1000"):
        TabulatedAtmosphere((0.0, 1000.0), (288.0, 281.5), (90000.0, 95000.0), (1.09, 1.18))


def _unfilled(tmp_path, name: str, change) -> Path:
    """The excerpt changed by `change`, written as 64-bit floats with no ``_FillValue`` (xarray writes NaN's otherwise)."""
    with xr.open_dataset(OLD) as ds:
        out = change(ds.load())
    for var in out.data_vars.values():
        var.encoding = {"_FillValue": None}
    path = tmp_path / name
    out.to_netcdf(path)
    return path


def _fill_value(path: Path, variable: str):
    netCDF4 = pytest.importorskip("netCDF4")
    with netCDF4.Dataset(path) as ds:
        return getattr(ds[variable], "_FillValue", None)


@pytest.mark.parametrize(
    ("variable", "value", "said"),
    [
        ("u", np.inf, "'u' is inf m/s"),
        ("v", -np.inf, "'v' is -inf m/s"),
        ("t", np.inf, "'t' is inf K"),
        ("z", -np.inf, "'z' is -inf m²/s²"),
    ],
)
def test_an_infinite_value_at_a_grid_point_is_refused_naming_where(tmp_path, variable, value, said):
    # inf is a damaged value, not a missing one: 9999 m/s there was refused, inf was a level dropped
    path = _unfilled(tmp_path, "inf.nc", _corner(variable, value))
    assert _fill_value(path, variable) is None
    with pytest.raises(WeatherError) as caught:
        read_profile(path, lat=46.6, lon=8.6, time=TIME)
    assert str(caught.value).startswith(
        f"weather: '{path}': {said} at 800 hPa at 2020-02-22T12:00:00Z at the grid point 46.75, 8.5, outside the "
    )


def test_a_nan_without_a_fill_value_is_no_value_and_its_level_is_dropped_naming_the_field(tmp_path):
    # NaN is the fill of floats that many writers use without saying so: the level is dropped, as for a
    # _FillValue, and the note names the field that has no value there
    path = _unfilled(tmp_path, "nan.nc", _corner("u", np.nan))
    assert _fill_value(path, "u") is None
    profile = read_profile(path, lat=46.6, lon=8.6, time=TIME)
    assert (
        "levels: dropped 800 hPa, where u has no value (missing or NaN) at a grid point around the point"
        in profile.notes
    )


def test_a_nan_without_a_fill_value_drops_only_its_level(tmp_path):
    path = _unfilled(tmp_path, "nan.nc", _corner("u", np.nan))
    profile = read_profile(path, lat=46.6, lon=8.6, time=TIME)
    assert 80000.0 not in profile.pressure
    assert len(profile.pressure) == 13


# --- 4, 6. options named as typed ----------------------------------------------------------------


def test_guide_names_open_at_for_a_point_outside_the_grid(tmp_path, capsys):
    argv = [a if a != "46.6" else "40" for a in GUIDE]
    line = refused(capsys, tmp_path, *argv, "--target", "10", "10", "--weather", OLD, "--time", TIME)
    assert line.startswith("paratrooper: error: --open-at: 40 is outside the latitudes of"), line


@pytest.mark.parametrize("command", ["simulate", "guide"])
def test_air_density_beside_weather_is_refused_as_the_other_atmospheres_are(tmp_path, capsys, command):
    argv = SIMULATE if command == "simulate" else [*GUIDE, "--target", "10", "10"]
    line = refused(capsys, tmp_path, *argv, "--weather", OLD, "--time", TIME, "--air-density", "0.5")
    assert line == "paratrooper: error: --weather: gives the wind and the atmosphere: leave --air-density out"


# --- 7. a point just outside the grid ---------------------------------------------------------------


def test_a_point_just_outside_the_grid_is_printed_with_its_digits(tmp_path, capsys):
    line = refused(capsys, tmp_path, "weather", OLD, "--at", "46.7500001", "8.6", "--time", TIME)
    assert line.startswith("paratrooper: error: --at: 46.7500001 is outside the latitudes of"), line


@pytest.mark.parametrize(("lat", "lon", "word"), [("91", "8.6", "latitude"), ("46.6", "200", "longitude")])
def test_weathers_point_is_refused_in_the_words_of_simulates(lat, lon, word, tmp_path, capsys):
    # weather took longitudes up to 360 and said 'a number from -180 to 360 [deg]'; simulate's --at refuses 200
    weather = refused(capsys, tmp_path, "weather", OLD, "--at", lat, lon, "--time", TIME)
    simulate = refused(capsys, tmp_path, *SIMULATE, "--weather", OLD, "--time", TIME, "--at", lat, lon)
    assert weather == simulate
    assert weather.startswith(f"paratrooper: error: --at {word}: must be a {word} from"), weather


# --- 8. outputs all written or none -----------------------------------------------------------------


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_refused_output_leaves_no_other_written(tmp_path, capsys):
    json_path = tmp_path / "p.json"
    status, _, err = run(capsys, "weather", OLD, *AT, "--time", TIME, "--json", json_path, "--csv", "/dev/full")
    assert status == 1, err
    assert not json_path.exists()


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_refused_output_keeps_an_old_file_as_it_was(tmp_path, capsys):
    json_path = tmp_path / "p.json"
    json_path.write_text("old\n")
    run(capsys, "weather", OLD, *AT, "--time", TIME, "--json", json_path, "--csv", "/dev/full")
    assert json_path.read_text() == "old\n"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_refused_output_leaves_no_temporary_file(tmp_path, capsys):
    run(capsys, "weather", OLD, *AT, "--time", TIME, "--json", tmp_path / "p.json", "--csv", "/dev/full")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_write_outputs_names_the_output_refused(tmp_path):
    from paratrooper.io.files import check_outputs, write_outputs

    targets = check_outputs({"--json": tmp_path / "a.json", "--csv": "/dev/full"})
    with pytest.raises(OutputError, match=r"^--csv: cannot write '/dev/full'"):
        write_outputs([(targets[k], lambda f: f.write("x\n"), False) for k in ("--json", "--csv")])


def test_every_output_is_written_when_none_is_refused(tmp_path, capsys):
    paths = [tmp_path / "p.json", tmp_path / "p.csv", tmp_path / "p.svg"]
    status, _, err = run(capsys, "weather", OLD, *AT, "--time", TIME, "--json", paths[0], "--csv", paths[1],
                         "--figure", paths[2])  # fmt: skip
    assert status == 0, err
    assert sorted(tmp_path.iterdir()) == sorted(paths)


def test_a_missing_value_at_a_grid_point_of_no_weight_keeps_its_level(tmp_path):
    # measured before: the point on the complete 46.5° row lost its 850 hPa level to a NaN on the 46.75° row,
    # whose weight there is 0
    import xarray as xr

    excerpt = Path(__file__).parent / "data" / "era5-bella-lui-excerpt.nc"
    with xr.open_dataset(excerpt) as d:
        data = d.load()
    data["u"] = data.u.where(~((data.level == 850) & (data.latitude == 46.75)), np.nan)
    holed = tmp_path / "holed.nc"
    data.to_netcdf(holed)
    whole = read_profile(excerpt, lat=46.5, lon=8.6, time="2020-02-22T06:00Z")
    kept = read_profile(holed, lat=46.5, lon=8.6, time="2020-02-22T06:00Z")
    np.testing.assert_array_equal(kept.pressure, whole.pressure)
    np.testing.assert_array_equal(kept.wind_east, whole.wind_east)
    between = read_profile(holed, lat=46.6, lon=8.6, time="2020-02-22T06:00Z")  # the hole weighs here: dropped
    assert 85000.0 not in between.pressure
