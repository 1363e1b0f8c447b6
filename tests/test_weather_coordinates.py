"""A NetCDF file's coordinates: a level, latitude or longitude repeated, out of order or not a number, and a
valid time held twice, refused in one line naming the file, the coordinate and the value; a grid written east
to west or across 0° read as the excerpt; the valid times of several runs read as the latest run's."""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest

from paratrooper.errors import WeatherError
from paratrooper.weather import describe, read_profile
from paratrooper.weather.interpolate import coordinate_fault
from tests.optional import Lazy, needs

pytestmark = needs("xarray")
xr = Lazy("xarray")

from tests.test_weather import OLD, _variant  # noqa: E402  (needs xarray)

#: Between grid points (latitudes 46.25 to 46.75, longitudes 8.5 to 9.0 in the excerpt), at one of its times.
POINT = {"lat": 46.6, "lon": 8.9, "time": "2020-02-22T12:00Z"}


def _coordinate(name: str, change):
    """The excerpt with the coordinate `name`'s values v replaced by change(v) (a copy, as floats)."""

    def rewrite(ds):
        values = np.array(ds[name].values, dtype=float)
        return ds.assign_coords({name: change(values)})

    return rewrite


def _set(index: int, value: float):
    def change(values):
        values[index] = value
        return values

    return change


def _swap(i: int, j: int):
    def change(values):
        values[[i, j]] = values[[j, i]]
        return values

    return change


def _refused(path) -> WeatherError:
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    return caught.value


@pytest.mark.parametrize(
    ("label", "name", "change", "said"),
    [
        # the excerpt's levels run 600, 650, 700, 750, ... hPa: 750 made 700 read as 13 levels, "700 hPa at 2614 m"
        ("level", "level", _set(3, 700.0), "its level coordinate 'level' repeats 700 at indices 2 and 3"),
        ("latitude", "latitude", _set(1, 46.75), "its latitude coordinate 'latitude' repeats 46.75 at indices 0 and 1"),
        (
            "longitude",
            "longitude",
            _set(2, 8.75),
            "its longitude coordinate 'longitude' repeats 8.75 at indices 1 and 2",
        ),
    ],
)
def test_a_coordinate_that_repeats_a_value_is_refused_naming_it(tmp_path, label, name, change, said):
    error = _refused(_variant(tmp_path, f"{label}.nc", _coordinate(name, change)))
    assert str(error) == f"weather: '{tmp_path / f'{label}.nc'}': {said}: its values must all differ"


@pytest.mark.parametrize(
    ("name", "said"),
    [
        ("latitude", "goes 46.5, 46.75, 46.25 at indices 0 to 2, down after going up"),
        # the tester's swap: 8.6 read between the wrong grid points, silently
        ("longitude", "goes 8.75, 8.5, 9 at indices 0 to 2, up after going down"),
        ("level", "goes 650, 600, 700 at indices 0 to 2, up after going down"),
    ],
)
def test_a_coordinate_out_of_order_is_refused_naming_it(tmp_path, name, said):
    path = _variant(tmp_path, "swapped.nc", _coordinate(name, _swap(0, 1)))
    error = _refused(path)
    assert str(error) == (
        f"weather: '{path}': its {name} coordinate '{name}' {said}: its values must increase or decrease along it"
    )


@pytest.mark.parametrize(("name", "value"), [("latitude", np.nan), ("longitude", np.inf), ("level", np.nan)])
def test_a_coordinate_that_is_not_a_number_is_refused_naming_it(tmp_path, name, value):
    # a NaN latitude was "'u' is on another grid than 'u'"
    path = _variant(tmp_path, "nan.nc", _coordinate(name, _set(1, value)))
    error = _refused(path)
    assert str(error) == (
        f"weather: '{path}': its {name} coordinate '{name}' holds {value} at index 1: its values must be finite numbers"
    )


def test_a_refused_coordinate_is_one_line_on_the_command_line(tmp_path, capsys):
    from paratrooper.cli.main import main

    path = _variant(tmp_path, "level.nc", _coordinate("level", _set(3, 700.0)))
    code = main(["weather", str(path), "--at", "46.6", "8.9", "--time", "2020-02-22T12:00Z"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip().splitlines() == [
        f"paratrooper: error: weather: '{path}': its level coordinate 'level' repeats 700 at indices 2 and 3: "
        "its values must all differ"
    ]


def test_a_repeated_time_of_one_run_is_refused_naming_it(tmp_path):
    # the excerpt's 06, 12 and 13 UTC, 13 made 12: it was read as "valid times from several runs"
    def repeat(ds):
        times = ds["time"].values.copy()
        times[2] = times[1]
        return ds.assign_coords(time=times)

    path = _variant(tmp_path, "times.nc", repeat)
    assert str(_refused(path)) == (
        f"weather: '{path}': its time coordinate 'time' repeats 2020-02-22T12:00:00Z at indices 1 and 2: "
        "a time is held once in the file (it is not several runs of a forecast)"
    )


def _time_missing(tmp_path, index: int):
    """The excerpt (times 06, 12 and 13 UTC, ``int32`` hours, no ``_FillValue``) with the time at `index` missing.

    netCDF4 writes a masked value as the type's default fill, -2147483647, and masks it when read: what a
    writer that lost the time leaves.
    """
    netCDF4 = pytest.importorskip("netCDF4")
    path = tmp_path / "time_missing.nc"
    shutil.copyfile(OLD, path)
    with netCDF4.Dataset(path, "a") as ds:
        ds["time"][index] = np.ma.masked
    return path


@pytest.mark.parametrize("index", [0, 1, 2])
def test_a_time_coordinate_holding_a_missing_value_is_refused_naming_it(tmp_path, index):
    # the missing 12 UTC was dropped without a word, with the note "valid times from several runs"
    path = _time_missing(tmp_path, index)
    assert str(_refused(path)) == (
        f"weather: '{path}': its time coordinate 'time' holds its missing value -2147483647 at index {index}: "
        "its values must all be given"
    )


def test_a_level_coordinate_holding_a_missing_value_names_it_as_the_time_does(tmp_path):
    # the excerpt's level is int32 without a _FillValue: a masked level is its default fill, read as NaN and
    # named "nan", a value the file does not hold
    netCDF4 = pytest.importorskip("netCDF4")
    path = tmp_path / "level_missing.nc"
    shutil.copyfile(OLD, path)
    with netCDF4.Dataset(path, "a") as ds:
        ds["level"][3] = np.ma.masked
    assert str(_refused(path)) == (
        f"weather: '{path}': its level coordinate 'level' holds its missing value -2147483647 at index 3: "
        "its values must all be given"
    )


def test_describe_refuses_a_time_coordinate_holding_a_missing_value(tmp_path):
    path = _time_missing(tmp_path, 1)
    with pytest.raises(
        WeatherError, match=r"its time coordinate 'time' holds its missing value -2147483647 at index 1"
    ):
        describe(path)


def _runs(tmp_path, valid):
    """The excerpt as two forecast runs (cfgrib's layout: ``valid_time(time, step)``) of valid times `valid`.

    Run 0 holds the excerpt's 06 and 12 UTC with 5 m/s more toward the east; run 1 its 12 and 13 UTC as
    they are. `valid` is the 2×2 table of valid times written to the file (the reader reads the valid
    time, not the step, so the step has no coordinate here).
    """
    with xr.open_dataset(OLD) as ds:
        ds = ds.load()
    picked = {0: ([0, 1], 5.0), 1: ([1, 2], 0.0)}
    fields = {}
    for name in ("z", "t", "u", "v"):
        runs = [ds[name].isel(time=index).values + (shift if name == "u" else 0.0) for index, shift in picked.values()]
        fields[name] = (("time", "step", "level", "latitude", "longitude"), np.stack(runs), ds[name].attrs)
    out = xr.Dataset(
        fields,
        coords={
            "time": pd.to_datetime(["2020-02-22T06:00", "2020-02-22T12:00"]),
            "valid_time": (("time", "step"), pd.to_datetime(valid).values.reshape(2, 2)),
            "level": ds["level"],
            "latitude": ds["latitude"],
            "longitude": ds["longitude"],
        },
    )
    path = tmp_path / "runs.nc"
    out.to_netcdf(path)
    return path


def test_the_valid_times_of_several_runs_are_the_latest_runs(tmp_path):
    path = _runs(tmp_path, ["2020-02-22T06:00", "2020-02-22T12:00", "2020-02-22T12:00", "2020-02-22T13:00"])
    profile = read_profile(path, **POINT)
    alone = read_profile(OLD, **POINT)
    np.testing.assert_array_equal(profile.wind_east, alone.wind_east)  # run 1's 12 UTC, not run 0's 5 m/s more


def test_the_valid_times_of_several_runs_are_said(tmp_path):
    path = _runs(tmp_path, ["2020-02-22T06:00", "2020-02-22T12:00", "2020-02-22T12:00", "2020-02-22T13:00"])
    notes = read_profile(path, **POINT).notes
    assert "time: the file holds some valid times from several runs; the latest run's used" in notes


def test_a_time_held_twice_by_one_run_is_refused(tmp_path):
    path = _runs(tmp_path, ["2020-02-22T06:00", "2020-02-22T06:00", "2020-02-22T12:00", "2020-02-22T13:00"])
    assert str(_refused(path)) == (
        f"weather: '{path}': its time coordinate 'valid_time' repeats 2020-02-22T06:00:00Z at indices 0 and 1 "
        "of its 'step' in one run (index 0 of its 'time'): a time is held once in each run"
    )


@pytest.mark.parametrize("lon", [8.6, 8.9])
def test_longitudes_written_east_to_west_give_the_profile_of_west_to_east(tmp_path, lon):
    # 8.9 (between 8.75 and 9.0, the grid's first longitude) was "outside the longitudes 8.5 to 9"
    path = _variant(tmp_path, "westward.nc", lambda ds: ds.isel(longitude=slice(None, None, -1)))
    where = {**POINT, "lon": lon}
    np.testing.assert_allclose(
        read_profile(path, **where).wind_east, read_profile(OLD, **where).wind_east, rtol=0, atol=1e-12
    )


def test_a_grid_across_0_in_0_to_360_is_in_order(tmp_path):
    # 8.5, 8.75, 9 E moved to 359.75, 0, 0.25: increasing eastward, though 0 is below 359.75
    path = _variant(tmp_path, "across0.nc", lambda ds: ds.assign_coords(longitude=[359.75, 0.0, 0.25]))
    moved = read_profile(path, **{**POINT, "lon": 0.15})  # 8.9 E moved by the same 8.75°
    np.testing.assert_allclose(moved.wind_east, read_profile(OLD, **POINT).wind_east, rtol=0, atol=1e-12)


def test_a_ring_of_longitudes_that_goes_round_twice_repeats_a_value():
    # a global grid that writes 0 E again as 360 (a cyclic point) holds it twice
    assert coordinate_fault([0.0, 120.0, 240.0, 360.0], period=360.0) == (
        "goes round the Earth more than once: 360 at index 3 is 0 at index 0 again, a value repeated"
    )


def test_a_ring_of_longitudes_once_round_is_a_coordinate():
    assert coordinate_fault([-180.0, -60.0, 60.0], period=360.0) is None


def _renamed(axis: str, new: str, attrs: dict[str, str]):
    """The excerpt with the coordinate `axis` (its variable and its dimension) renamed `new`, its attributes `attrs`."""

    def rewrite(ds):
        out = ds.rename({axis: new})
        out[new].attrs = attrs
        return out

    return rewrite


@pytest.mark.parametrize(
    ("axis", "new", "attrs"),
    [
        # the tester's file: "holds no field on pressure levels", its fields on pressure levels
        ("latitude", "la", {"standard_name": "latitude", "units": "degrees_north"}),
        ("latitude", "y", {"standard_name": "latitude"}),
        ("latitude", "y", {"units": "degree_N"}),
        ("longitude", "lo", {"standard_name": "longitude", "units": "degrees_east"}),
        ("longitude", "x", {"units": "degreesE"}),
        ("level", "p", {"standard_name": "air_pressure", "units": "hPa"}),
    ],
)
def test_a_coordinate_of_any_name_is_found_by_its_standard_name_or_units(tmp_path, axis, new, attrs):
    path = _variant(tmp_path, "renamed.nc", _renamed(axis, new, attrs))
    np.testing.assert_array_equal(read_profile(path, **POINT).wind_east, read_profile(OLD, **POINT).wind_east)


def test_a_coordinate_that_says_nothing_of_itself_is_named_as_missing(tmp_path):
    path = _variant(tmp_path, "y.nc", _renamed("latitude", "y", {}))
    with pytest.raises(WeatherError) as caught:
        describe(path)
    assert str(caught.value) == (
        f"weather: '{path}' holds no field on pressure levels: z, t, u, v; "
        "'z' is on (time, level, y, longitude), none of them a latitude coordinate"
    )


def test_a_rotated_grids_latitude_is_not_a_latitude(tmp_path):
    # CF's grid_latitude is in the rotated pole's frame: read as a latitude, every point would be elsewhere
    path = _variant(tmp_path, "rotated.nc", _renamed("latitude", "rlat", {"standard_name": "grid_latitude"}))
    with pytest.raises(WeatherError, match=r"none of them a latitude coordinate$"):
        read_profile(path, **POINT)


def test_a_level_dimension_without_its_coordinate_is_named_as_missing(tmp_path):
    path = _variant(tmp_path, "nolevel.nc", lambda ds: ds.drop_vars("level"))
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    assert str(caught.value) == (
        f"weather: '{path}' has no wind (u and v on pressure levels); it holds z, t, u, v; "
        "'z' is on (time, level, latitude, longitude), and its pressure-level dimension 'level' has no coordinate "
        "variable"
    )
