"""A weather profile's fields, and a wind's turn and altitude, refused by name when they are not what they must be."""

from __future__ import annotations

import math

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.physics.wind import LogProfile, UniformWind, VeeredWind, WindTable
from paratrooper.weather import Profile

COLUMNS = dict(
    pressure=(90000.0, 80000.0),
    altitude=(1000.0, 2000.0),
    wind_north=(1.0, 2.0),
    wind_east=(1.0, 2.0),
    temperature=(280.0, 273.0),
    density=(90000 / 287.05 / 280, 80000 / 287.05 / 273),
)
TABLE = WindTable((0.0, 1000.0), (1.0, 2.0), (0.0, -1.0), "w.csv")


@pytest.mark.parametrize(
    ("column", "value", "message"),
    [
        ("pressure", 5.0, "column 'pressure' must be a list of numbers"),
        ("pressure", ("a", "b"), "column 'pressure' must hold numbers only, got 'a'"),
        ("pressure", np.ones((2, 2)), "column 'pressure' must hold numbers only, got array"),
        ("wind_north", None, "column 'wind_north' must be a list of numbers"),
        ("wind_north", (True, False), "column 'wind_north' must hold numbers only, got True"),
        ("density", np.array(1.2), "column 'density' must be a list of numbers"),
        ("temperature", (280.0, math.inf), "column 'temperature' must hold finite numbers only"),
    ],
)
def test_a_column_that_is_not_a_list_of_numbers_is_refused_naming_it(column, value, message):
    with pytest.raises(ParameterError, match=r"^weather: ") as caught:
        Profile(**{**COLUMNS, column: value})
    assert message in caught.value.message


def test_a_column_holding_nan_is_refused_naming_it_and_the_file():
    with pytest.raises(
        ParameterError, match=r"^weather: column 'wind_east' in 'era5.nc' must hold finite numbers only$"
    ):
        Profile(**{**COLUMNS, "wind_east": (1.0, math.nan)}, source="era5.nc")


@pytest.mark.parametrize(
    ("field", "value", "allowed"),
    [
        ("lat", "x", "a latitude from -90 to 90"),
        ("lat", 200.0, "a latitude from -90 to 90"),
        ("lat", True, "a latitude from -90 to 90"),
        ("lat", None, "a latitude from -90 to 90"),
        ("lon", 181.0, "a longitude from -180 to 180"),
        ("lon", math.inf, "a longitude from -180 to 180"),
        ("member", -3.5, "a whole number"),
        ("member", True, "a whole number"),
        ("member", "1", "a whole number"),
        ("notes", "abc", "a list of str"),
        ("notes", (1,), "a list of str"),
        ("notes", None, "a list of str"),
        ("file_times", "2020-02-22T06:00Z", "a list of str"),
        ("file_times", ("2020-02-22T06:00Z", "later"), "an ISO 8601 time"),
        ("time", "noon", "an ISO 8601 time"),
        ("time", None, "an ISO 8601 time"),
        ("grid_spacing", (0.25,), "two numbers"),
        ("grid_spacing", "ab", "two numbers"),
        ("grid_spacing", (-0.25, 0.25), "a finite number >= 0"),
        ("grid_spacing", (0.25, True), "a finite number >= 0"),
        ("source", 3, "a str"),
    ],
)
def test_a_field_that_is_not_what_it_must_be_is_refused_naming_it(field, value, allowed):
    with pytest.raises(ParameterError) as caught:
        Profile(**COLUMNS, **{field: value})
    assert caught.value.parameter == field
    assert allowed in caught.value.message


def test_the_fields_readers_give_are_kept():
    profile = Profile(
        **COLUMNS,
        source="era5.nc",
        lat=np.float64(47.5),
        lon=-180.0,
        time="2020-02-22T06:00:00Z",
        member=np.int64(-3),  # a file numbers its members as it will
        file_times=["2020-02-22T00:00:00Z", "2020-02-22T06:00:00Z"],
        grid_spacing=(0.25, math.nan),  # an axis of one point has no spacing
        notes=["density: p/(R·T) of dry air (the file has no humidity)"],
    )
    assert (profile.lat, profile.lon, profile.member) == (47.5, -180.0, -3)
    assert type(profile.member) is int
    assert profile.file_times == ("2020-02-22T00:00:00Z", "2020-02-22T06:00:00Z")
    assert profile.grid_spacing[0] == 0.25
    assert math.isnan(profile.grid_spacing[1])
    assert profile.notes == ("density: p/(R·T) of dry air (the file has no humidity)",)


def test_a_profile_without_its_place_or_time_keeps_the_defaults():
    profile = Profile(**COLUMNS)
    assert math.isnan(profile.lat)
    assert math.isnan(profile.lon)
    assert (profile.source, profile.time, profile.member, profile.file_times, profile.grid_spacing, profile.notes) == (
        "",
        "",
        None,
        (),
        None,
        (),
    )
    assert profile == Profile(**{k: list(v) for k, v in COLUMNS.items()})


@pytest.mark.parametrize("columns", ["abc", [["a"] * 2] * 6, np.ones((6, 2), dtype=bool), [[1.0, 2.0], [1.0]]])
def test_columns_that_are_no_array_of_numbers_are_refused(columns):
    with pytest.raises(ParameterError, match=r"^weather: needs 6 rows of numbers"):
        Profile.from_columns(columns)


def test_from_columns_reads_an_array_of_the_columns():
    rows = np.array([COLUMNS[name] for name in COLUMNS])
    assert Profile.from_columns(rows, source="f.nc") == Profile(**COLUMNS, source="f.nc")


@pytest.mark.parametrize("wind", [TABLE, UniformWind(3.0, -1.0), LogProfile(3.0, 1.0)])
@pytest.mark.parametrize(
    ("scale", "angle", "name", "allowed"),
    [
        (-1.0, 0.0, "scale", "a finite number >= 0"),
        ("1", 0.0, "scale", "a finite number >= 0"),
        (math.nan, 0.0, "scale", "a finite number >= 0"),
        (1.0, "0", "angle", "a finite number"),
        (1.0, math.inf, "angle", "a finite number"),
    ],
)
def test_a_wind_is_not_turned_by_a_negative_scale_or_what_is_no_number(wind, scale, angle, name, allowed):
    with pytest.raises(ParameterError) as caught:
        wind.turned(scale, angle)
    assert caught.value.parameter == name
    assert allowed in caught.value.message


def test_a_reversed_wind_is_a_turn_of_180_degrees():
    turned = TABLE.turned(2.0, 180.0)
    assert np.allclose(turned.wind_x, (-2.0, -4.0))
    assert np.allclose(turned.wind_z, (0.0, 2.0))
    assert TABLE.turned(0.0, 0.0).wind_x == (0.0, 0.0)
    assert VeeredWind(TABLE, 0.5, 90.0).at(500.0) == TABLE.turned(0.5, 90.0).at(500.0)


@pytest.mark.parametrize("altitude", [math.nan, np.float64("nan"), np.array([500.0, math.nan]), math.inf, -math.inf])
def test_a_table_is_not_asked_at_an_altitude_that_is_not_finite(altitude):
    with pytest.raises(ParameterError, match=r"^altitude: must be a finite number or array of numbers \[m\]"):
        TABLE.at(altitude)


def test_a_table_at_finite_altitudes_is_as_it_was():
    assert TABLE.at(500.0) == (1.5, -0.5)
    assert TABLE.at(-100.0) == (1.0, 0.0)
    assert TABLE.at(5000.0) == (2.0, -1.0)
    x, z = TABLE.at(np.array([0.0, 250.0, 1000.0]))
    assert np.array_equal(x, [1.0, 1.25, 2.0])
    assert np.array_equal(z, [0.0, -0.25, -1.0])
    x, z = TABLE.at(np.array([]))
    assert x.size == 0
    assert z.size == 0


@pytest.mark.parametrize("altitude", [float("nan"), [100.0, float("nan")], float("inf")])
def test_every_wind_refuses_an_altitude_that_is_not_finite(altitude):
    # measured before: a uniform wind answered its wind at nan, a profile nan
    from paratrooper.physics.wind import PowerProfile, UniformWind

    for wind in (UniformWind(1.0, 2.0), PowerProfile(5.0, 0.0)):
        with pytest.raises(ParameterError, match="^altitude: must be a finite number"):
            wind.at(altitude)


def test_a_wind_tables_scale_that_takes_its_winds_out_of_range_is_named():
    # measured before: "wind_table: wind_x must be from -150 to 150", the table blamed for the scale
    from paratrooper.physics.wind import WindTable

    table = WindTable((0.0, 1000.0), (1.0, 2.0), (0.0, 0.0))
    with pytest.raises(ParameterError, match=r"^scale: 1e\+300 takes the table's winds out of range"):
        table.turned(1e300, 0.0)
