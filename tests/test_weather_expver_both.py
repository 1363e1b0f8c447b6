"""ERA5 and ERA5T side by side on an ``expver`` dimension: the final ERA5 is read where both hold a value,
whichever slice comes first; each slice where only it holds one; unknown or unstated codes are refused.

The files are built here from the EuRoC excerpt (tests/data/README.md), and each value read is checked
against the value written into the file, at a grid point and a time of the file (weights 1 and 0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.errors import WeatherError
from paratrooper.weather import read_profile
from tests.optional import Lazy, needs

pytestmark = needs("xarray")
xr = Lazy("xarray")

NEW = Path(__file__).parent / "data" / "era5-euroc-excerpt.nc"
LAT, LON = 39.5, -8.5  # a grid point of the excerpt
TIMES = ("2022-10-14T12:00Z", "2022-10-14T13:00Z")  # its two times
SHIFT = 5.0  # m/s added to ERA5T's winds, so that the two slices differ
#: The codes as the CDS writes them: strings in its newer files, integers in its older ones.
CODES = {"string": ("0001", "0005"), "integer": (1, 5)}


def _era5() -> xr.Dataset:
    with xr.open_dataset(NEW) as ds:
        era5 = ds.drop_vars("expver").load()
    for var in era5.data_vars.values():  # written as 64-bit floats: the values put in are the values held
        var.encoding = {}
        var.values = var.values.astype(float)
    return era5


def _write(tmp_path: Path, name: str, slices: list[xr.Dataset], codes: list | None, fmt: str = "NETCDF4") -> Path:
    dim = "expver" if codes is None else xr.DataArray(codes, dims="expver", name="expver")
    path = tmp_path / name
    xr.concat(slices, dim=dim).to_netcdf(path, format=fmt)
    return path


def _era5t(era5: xr.Dataset) -> xr.Dataset:
    return era5.assign(u=era5.u + SHIFT, v=era5.v + SHIFT)


def _expected(ds: xr.Dataset, var: str, time: str, pressure_pa: np.ndarray) -> np.ndarray:
    """`var` of `ds` (what was written) at the grid point and `time`, on the profile's levels [Pa]."""
    column = ds[var].sel(valid_time=np.datetime64(time.replace("Z", ""), "ns"), latitude=LAT, longitude=LON)
    return column.sel(pressure_level=np.asarray(pressure_pa) / 100.0).values


@pytest.mark.parametrize("kind", sorted(CODES))
@pytest.mark.parametrize("era5_first", [True, False], ids=["era5-first", "era5t-first"])
@pytest.mark.parametrize("fmt", ["NETCDF4", "NETCDF3_64BIT"])
def test_where_both_hold_values_the_final_era5_is_read(tmp_path, kind, era5_first, fmt):
    era5 = _era5()
    era5t = _era5t(era5)
    final, preliminary = CODES[kind]
    slices, codes = ([era5, era5t], [final, preliminary]) if era5_first else ([era5t, era5], [preliminary, final])
    path = _write(tmp_path, "both.nc", slices, codes, fmt)
    for time in TIMES:
        profile = read_profile(path, lat=LAT, lon=LON, time=time)
        for var, read in (("u", profile.wind_east), ("v", profile.wind_north)):
            np.testing.assert_allclose(read, _expected(era5, var, time, profile.pressure), rtol=1e-12, atol=1e-12)
            # and not ERA5T's, which differs by SHIFT at every level
            assert np.all(np.abs(np.asarray(read) - _expected(era5t, var, time, profile.pressure)) > SHIFT / 2)
        assert any("ERA5 and ERA5T side by side" in n for n in profile.notes), profile.notes


@pytest.mark.parametrize("era5_first", [True, False], ids=["era5-first", "era5t-first"])
def test_each_slice_is_read_where_only_it_holds_values(tmp_path, era5_first):
    era5 = _era5()
    era5t = _era5t(era5)
    held_era5, held_era5t = era5.copy(deep=True), era5t.copy(deep=True)
    for var in ("z", "t", "u", "v"):  # ERA5 holds 12 UTC, ERA5T 13 UTC, NaN in the other, as the CDS writes them
        held_era5[var][1:] = np.nan
        held_era5t[var][:1] = np.nan
    slices, codes = (
        ([held_era5, held_era5t], ["0001", "0005"]) if era5_first else ([held_era5t, held_era5], ["0005", "0001"])
    )
    path = _write(tmp_path, "split.nc", slices, codes)
    for time, source in ((TIMES[0], era5), (TIMES[1], era5t)):
        profile = read_profile(path, lat=LAT, lon=LON, time=time)
        np.testing.assert_allclose(
            profile.wind_east, _expected(source, "u", time, profile.pressure), rtol=1e-12, atol=1e-12
        )
        np.testing.assert_allclose(
            profile.wind_north, _expected(source, "v", time, profile.pressure), rtol=1e-12, atol=1e-12
        )
        assert len(profile.pressure) == era5.sizes["pressure_level"]


def test_the_command_line_prints_the_final_era5(tmp_path, capsys):
    era5 = _era5()
    path = _write(tmp_path, "reversed.nc", [_era5t(era5), era5], ["0005", "0001"])
    status = main(["weather", str(path), "--at", str(LAT), str(LON), "--time", TIMES[0]])
    out = capsys.readouterr().out
    assert status == 0
    row = next(line for line in out.splitlines() if line.split() and line.split()[0] == "1000.0")
    east = float(row.split()[3])  # p, altitude, north, east
    assert east == pytest.approx(float(_expected(era5, "u", TIMES[0], np.array([100000.0]))[0]), abs=0.006)


@pytest.mark.parametrize(
    ("codes", "shown"),
    [
        (["0007", "0001"], "'0007', '0001'"),  # a code the reader does not know
        (["0001", "0001"], "'0001', '0001'"),  # one code twice
        ([1, 7], "1, 7"),
        (None, "no 'expver' variable"),  # slices without codes
    ],
)
def test_slices_whose_codes_do_not_say_which_is_final_are_refused(tmp_path, codes, shown):
    era5 = _era5()
    path = _write(tmp_path, "unknown.nc", [_era5t(era5), era5], codes)
    with pytest.raises(WeatherError) as caught:
        read_profile(path, lat=LAT, lon=LON, time=TIMES[0])
    message = str(caught.value)
    assert "unknown.nc" in message, message
    assert shown in message, message
    assert "\n" not in message


def test_one_slice_is_read_whatever_its_code(tmp_path):
    era5 = _era5()
    path = _write(tmp_path, "one.nc", [era5], ["0011"])
    profile = read_profile(path, lat=LAT, lon=LON, time=TIMES[0])
    np.testing.assert_allclose(
        profile.wind_east, _expected(era5, "u", TIMES[0], profile.pressure), rtol=1e-12, atol=1e-12
    )
    assert not any("ERA5T" in n for n in profile.notes), profile.notes
