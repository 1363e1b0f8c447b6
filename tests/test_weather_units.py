"""A weather file's stated units honoured or refused, a hole in its times, a sounding too far off, a grid across
180°, and the point's longitude as every subcommand takes it.

Each variant is the ERA5 excerpt rewritten here in other units by the test's own constants (from their
sources, not imported), and must read as the excerpt does by the independent reading of test_weather.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from paratrooper.errors import ParameterError, WeatherError
from paratrooper.weather import describe, read_profile
from tests.optional import needs
from tests.test_tracks_cli import one_line, run

pytestmark = needs("xarray")

from tests.test_weather import G0, OLD, _variant, by_hand  # noqa: E402  (needs xarray)

SOUNDING = OLD.parent / "wyoming-sounding.txt"  # Payerne 46.81 N 6.94 E, 2020-02-22 12 UTC
KNOT = 1852.0 / 3600.0  # m/s, exact: the international nautical mile (1852 m) per hour
KM_PER_HOUR = 1000.0 / 3600.0  # m/s, exact
ZERO_CELSIUS = 273.15  # K, exact: t/°C = T/K − 273.15 (BIPM, SI Brochure, 9th ed., §2.3.1)
#: A point between grid points and a time between file times: every weight is used.
POINT = {"lat": 46.6, "lon": 8.6, "time": "2020-02-22T09:00Z"}


@pytest.fixture(scope="module")
def expected():
    return by_hand(OLD, **POINT)


def _with(var: str, scale: float, offset: float, units: str):
    """The excerpt with `var`'s values v written as v·scale + offset, in `units`."""

    def change(ds):
        attrs = {**ds[var].attrs, "units": units}
        ds[var] = ds[var] * scale + offset
        ds[var].attrs = attrs
        return ds

    return change


# --- 1. the units a file states -------------------------------------------------------------------


@pytest.mark.parametrize("units", ["m", "gpm"])
def test_a_geopotential_height_in_metres_gives_the_altitudes_of_the_geopotential(tmp_path, expected, units):
    # H = Φ/g0 (WMO's geopotential metre): the same levels, not altitudes 9.8 times too low
    path = _variant(tmp_path, "gh.nc", _with("z", 1.0 / G0, 0.0, units))
    profile = read_profile(path, **POINT)
    np.testing.assert_allclose(profile.altitude, expected["altitude"], rtol=0, atol=1e-6)


@pytest.mark.parametrize(("units", "scale"), [("knots", 1 / KNOT), ("kt", 1 / KNOT), ("km/h", 1 / KM_PER_HOUR)])
def test_a_wind_in_knots_or_km_per_hour_is_read_in_metres_per_second(tmp_path, expected, units, scale):
    change_u, change_v = _with("u", scale, 0.0, units), _with("v", scale, 0.0, units)
    path = _variant(tmp_path, "wind.nc", lambda ds: change_v(change_u(ds)))
    profile = read_profile(path, **POINT)
    # rounding of v/KNOT·KNOT in 64 bits: ~1e-15 m/s
    np.testing.assert_allclose(profile.wind_east, expected["wind_east"], rtol=0, atol=1e-9)


def test_a_wind_in_knots_says_so_in_the_notes(tmp_path):
    path = _variant(tmp_path, "kt.nc", _with("u", 1 / KNOT, 0.0, "knots"))
    assert "u: from 'knots' to m/s" in read_profile(path, **POINT).notes


@pytest.mark.parametrize("units", ["degC", "C", "Celsius"])
def test_a_temperature_in_celsius_is_read_in_kelvin(tmp_path, expected, units):
    # the excerpt holds levels above and below 0 °C: both are converted, neither refused
    path = _variant(tmp_path, "c.nc", _with("t", 1.0, -ZERO_CELSIUS, units))
    profile = read_profile(path, **POINT)
    np.testing.assert_allclose(profile.temperature, expected["temperature"], rtol=0, atol=1e-9)


@pytest.mark.parametrize("units", ["K", ""])
def test_a_temperature_in_celsius_labelled_kelvin_or_unlabelled_is_refused(tmp_path, units):
    # a warm profile (every level 20 K warmer, all above 0 °C) would have passed as Kelvin
    path = _variant(tmp_path, "k.nc", _with("t", 1.0, 20.0 - ZERO_CELSIUS, units))
    with pytest.raises(
        WeatherError, match=r"^weather: '.*k.nc': 't' \(.*\) is \d+\.\d\d K at \d+ hPa, outside the air's 100 to 350 K"
    ):
        read_profile(path, **POINT)


def test_a_temperature_in_kelvin_labelled_celsius_says_its_values_look_like_kelvin(tmp_path):
    # the message advised "a temperature in °C needs its units 'degC'", the units the file already had
    path = _variant(tmp_path, "degc.nc", _with("t", 1.0, 0.0, "degC"))
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    assert str(caught.value).endswith(
        "outside the air's 100 to 350 K: its values look like kelvin, while its units say 'degC'; "
        "a temperature in K needs its units 'K'"
    )


def test_a_temperature_in_kelvin_labelled_celsius_names_the_files_own_number(tmp_path):
    path = _variant(tmp_path, "degc.nc", _with("t", 1.0, 0.0, "degC"))
    with pytest.raises(
        WeatherError,
        match=r"^weather: '.*degc.nc': 't' \(units 'degC'\) is 5\d\d\.\d\d K \(2\d\d\.\d\d in the file\) at \d+ hPa, ",
    ):
        read_profile(path, **POINT)


@pytest.mark.parametrize(
    ("units", "said"),
    [("K", "while its units say 'K'"), ("", "while the file states no units (read as K)")],
)
def test_a_temperature_in_celsius_labelled_kelvin_says_its_values_look_like_celsius(tmp_path, units, said):
    path = _variant(tmp_path, "k.nc", _with("t", 1.0, 20.0 - ZERO_CELSIUS, units))
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    assert str(caught.value).endswith(
        f"outside the air's 100 to 350 K: its values look like °C, {said}; a temperature in °C needs its units 'degC'"
    )


def test_a_temperature_neither_kelvin_nor_celsius_advises_no_units(tmp_path):
    # a thousand times too warm is no unit's mistake the reader can name
    path = _variant(tmp_path, "mk.nc", _with("t", 1000.0, 0.0, "K"))
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    assert str(caught.value).endswith("outside the air's 100 to 350 K: its values are neither kelvin nor °C")


def test_pressure_levels_in_pascals_give_the_profile_of_hectopascals(tmp_path, expected):
    def pascals(ds):
        return ds.assign_coords(level=("level", ds.level.values * 100.0, {"units": "Pa"}))

    profile = read_profile(_variant(tmp_path, "pa.nc", pascals), **POINT)
    np.testing.assert_array_equal(profile.pressure, expected["pressure"])


@pytest.mark.parametrize(
    ("scale", "units", "said"),
    [(1.0, "Pa", "says Pa but its highest value is 1000"), (100.0, "hPa", "says hPa but its highest value is 100000")],
)
def test_a_level_coordinate_whose_values_contradict_its_units_is_refused_naming_it(tmp_path, scale, units, said):
    def relabel(ds):
        return ds.assign_coords(level=("level", ds.level.values * scale, {"units": units}))

    path = _variant(tmp_path, "levels.nc", relabel)
    with pytest.raises(WeatherError, match=rf"^weather: '.*levels.nc': its level coordinate 'level' {said}"):
        read_profile(path, **POINT)


@pytest.mark.parametrize(
    ("var", "units", "allowed"),
    [
        ("u", "furlongs/fortnight", "m s\\*\\*-1 \\(m/s\\), knots \\(kt\\) and km/h"),
        ("t", "degF", "K and degC \\(C, Celsius\\)"),
    ],
)
def test_a_fields_unknown_units_are_refused_naming_the_variable_and_the_allowed(tmp_path, var, units, allowed):
    path = _variant(tmp_path, "odd.nc", _with(var, 1.0, 0.0, units))
    with pytest.raises(WeatherError, match=rf"^weather: '.*odd.nc': '{var}' is in units '{units}', .*reads {allowed}$"):
        read_profile(path, **POINT)


def test_a_level_coordinates_unknown_units_are_refused(tmp_path):
    path = _variant(
        tmp_path, "atm.nc", lambda ds: ds.assign_coords(level=("level", ds.level.values / 1013.25, {"units": "atm"}))
    )
    with pytest.raises(WeatherError, match=r"its level coordinate 'level' is in units 'atm'.*reads Pa and hPa"):
        read_profile(path, **POINT)


def test_a_geopotential_height_labelled_as_a_geopotential_is_refused(tmp_path):
    # read as z/g0 every level is at a tenth of its height: the lowest that is refused, 825 hPa (about 1.7 km
    # in the standard atmosphere, 0.18 km so read), is the first more than 25 % + 1 km from its standard height
    path = _variant(tmp_path, "z.nc", _with("z", 1.0 / G0, 0.0, "m**2 s**-2"))
    with pytest.raises(
        WeatherError, match=r"^weather: '.*z.nc': 'z' \(units 'm\*\*2 s\*\*-2'\) puts 825 hPa at 1\d\d m"
    ):
        read_profile(path, **POINT)


def test_the_command_line_refuses_a_unit_in_one_line(tmp_path, capsys):
    path = _variant(tmp_path, "odd.nc", _with("u", 1.0, 0.0, "furlongs/fortnight"))
    status, _, err = run(capsys, "weather", path, "--at", "46.6", "8.6", "--time", "2020-02-22T09:00Z")
    assert status == 2
    assert one_line(err).startswith(f"paratrooper: error: weather: '{path}': 'u' is in units 'furlongs/fortnight'")


# --- 2. a hole in the file's times ----------------------------------------------------------------


def _daytime(ds):
    """The excerpt's 13 UTC fields at 10 to 17 UTC of two days: hourly, with a 17-h hole each night."""
    hours = [f"2020-02-{day}T{hour:02d}:00" for day in (22, 23) for hour in range(10, 18)]
    return ds.isel(time=[2] * len(hours)).assign_coords(time=pd.to_datetime(hours))


def test_a_time_in_a_hole_of_the_files_times_is_refused_naming_both_times_and_the_step(tmp_path):
    path = _variant(tmp_path, "day.nc", _daytime)
    with pytest.raises(WeatherError) as caught:
        read_profile(path, lat=46.6, lon=8.6, time="2020-02-23T02:00Z")
    assert str(caught.value) == (
        f"time: 2020-02-23T02:00:00Z falls in a hole in the times of '{path}': between 2020-02-22T17:00:00Z and "
        "2020-02-23T10:00:00Z, 17 h apart, more than 2 times its usual step of 1 h"
    )


def test_a_time_between_two_hours_of_the_same_day_is_read(tmp_path):
    path = _variant(tmp_path, "day.nc", _daytime)
    profile = read_profile(path, lat=46.6, lon=8.6, time="2020-02-22T12:30Z")
    assert any(
        n.startswith("time: linear between 2020-02-22T12:00:00Z and 2020-02-22T13:00:00Z") for n in profile.notes
    )


def test_the_command_line_names_time_for_a_hole(tmp_path, capsys):
    path = _variant(tmp_path, "day.nc", _daytime)
    status, _, err = run(capsys, "weather", path, "--at", "46.6", "8.6", "--time", "2020-02-23T02:00Z")
    assert status == 2
    assert one_line(err).startswith("paratrooper: error: --time: 2020-02-23T02:00:00Z falls in a hole")


def test_a_file_missing_one_time_is_read_across_it(tmp_path):
    # 06 and 12 UTC with 13 UTC: steps 6 and 1 h, median 3.5 h; 6 h is within twice that
    assert read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z").time == "2020-02-22T09:00:00Z"


# --- 3. a sounding too far from the point or the time ---------------------------------------------


def test_a_sounding_far_from_the_point_is_refused(tmp_path):
    # 3.6° of latitude north of the station: 400 km (111.2 km per degree of a meridian at 47-50 N)
    with pytest.raises(
        WeatherError, match=r"^lat: the point 50.41, 6.94 is 400\.\d km from station 06610 Payerne of .*within 300 km"
    ):
        read_profile(SOUNDING, lat=50.41, lon=6.94, time="2020-02-22T12:00Z")


def test_a_sounding_within_the_distance_is_read():
    # 1.8° south: 200 km
    profile = read_profile(SOUNDING, lat=45.01, lon=6.94, time="2020-02-22T12:00Z")
    assert any("km from the point" in n for n in profile.notes)


@pytest.mark.parametrize(("time", "side"), [("2020-02-23T00:01Z", "before"), ("2020-02-21T23:59Z", "after")])
def test_a_sounding_more_than_12_h_from_the_time_is_refused(time, side):
    # 12 h 1 min: shown with the decimals that tell it from the limit, not as "12.0 h"
    with pytest.raises(
        WeatherError,
        match=rf"^time: the sounding of .* was observed 2020-02-22T12:00:00Z, 12\.02 h {side} .*within 12 h",
    ):
        read_profile(SOUNDING, lat=46.81, lon=6.94, time=time)


def test_a_sounding_11_h_from_the_time_is_read():
    assert read_profile(SOUNDING, lat=46.81, lon=6.94, time="2020-02-22T23:00Z").file_times == ("2020-02-22T12:00:00Z",)


def test_the_command_line_refuses_a_far_sounding_naming_at(tmp_path, capsys):
    status, _, err = run(capsys, "weather", SOUNDING, "--at", "10", "100", "--time", "2020-02-22T12:00Z")
    assert status == 2
    assert one_line(err).startswith("paratrooper: error: --at: the point 10, 100 is ")


def test_a_sounding_point_in_0_to_360_is_measured_from_the_same_point(tmp_path):
    # a station at 2.5 W asked at 357.5: the same meridian (the geodesic's reader takes -180 to 180)
    west = tmp_path / "west.txt"
    west.write_text(SOUNDING.read_text().replace("Station longitude: 6.94", "Station longitude: -2.5"))
    profile = read_profile(west, lat=46.81, lon=357.5, time="2020-02-22T12:00Z")
    assert any("at 46.81, -2.5, 0.0 km from the point" in n for n in profile.notes)


# --- 4. a grid across 180° ------------------------------------------------------------------------


def _across(ds):
    return ds.assign_coords(longitude=[179.75, -180.0, -179.75])  # 8.5, 8.75, 9 E moved across 180°


def test_a_point_outside_a_grid_across_180_names_its_real_span(tmp_path):
    path = _variant(tmp_path, "across.nc", _across)
    with pytest.raises(
        WeatherError, match=r"^lon: 0 is outside the longitudes of '.*', 179\.75 to -179\.75 across 180°$"
    ):
        read_profile(path, lat=46.6, lon=0.0, time="2020-02-22T09:00Z")


def test_describe_gives_a_grid_across_180_west_to_east(tmp_path):
    assert describe(_variant(tmp_path, "across.nc", _across)).longitude == (179.75, -179.75)


def test_a_point_on_a_grid_across_180_is_read_as_on_the_grid_it_was(tmp_path, expected):
    # 179.85 lies as far east of 179.75 as 8.6 of 8.5
    profile = read_profile(_variant(tmp_path, "across.nc", _across), lat=46.6, lon=179.85, time=POINT["time"])
    np.testing.assert_allclose(profile.wind_east, expected["wind_east"], rtol=0, atol=1e-9)


# --- 5. the point's longitude on the command line -----------------------------------------------


def test_the_command_line_takes_longitudes_from_minus_180_to_180_as_every_subcommand(tmp_path, capsys):
    status, _, err = run(capsys, "weather", OLD, "--at", "45", "357.5", "--time", "2020-02-22T09:00Z")
    assert status == 2
    assert (
        one_line(err) == "paratrooper: error: --at longitude: must be a longitude from -180 to 180 [degrees], got 357.5"
    )


def test_a_sweep_across_a_hole_is_refused_before_any_solve_naming_times(tmp_path, capsys, monkeypatch):
    # the sweep planned its first hour, then stopped on the hole, naming --time
    import paratrooper.gekko.simulation as simulation

    def solve(*args, **kwargs):
        raise AssertionError("a solve ran before the sweep's times were checked")

    monkeypatch.setattr(simulation, "simulate", solve)
    path = _variant(tmp_path, "day.nc", _daytime)
    status, _, err = run(
        capsys, "plan", "--weather", path, "--target-at", "46.6", "8.6", "--heading", "40",
        "--ground-elevation", "500", "--altitude", "4000", "--times", "2020-02-22T16:00Z", "2020-02-23T11:00Z",
    )  # fmt: skip
    assert status == 2
    assert one_line(err).startswith("paratrooper: error: --times: 2020-02-22T18:00:00Z falls in a hole")


def test_a_sweeps_end_off_its_steps_is_refused():
    from paratrooper.weather.use import sweep_times

    # both ends are planned: 10:00 to 11:00 every 90 min planned 10:00 alone
    with pytest.raises(ParameterError, match=r"^end: end \(2020-02-22T11:00:00Z\) is not a whole number of every"):
        sweep_times("2020-02-22T10:00Z", "2020-02-22T11:00Z", "90min")
    assert sweep_times("2020-02-22T10:00Z", "2020-02-22T11:00Z", "30min")[-1] == "2020-02-22T11:00:00Z"
