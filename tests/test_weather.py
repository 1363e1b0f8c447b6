"""Reading weather files: ERA5 NetCDF in both CDS layouts against an independent reading, the grid's
conventions, members, humidity, and every error one line naming the file or the parameter."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError, WeatherError
from paratrooper.weather import describe, read_profile
from paratrooper.weather.grids import _check_classic_length
from tests.optional import Lazy, needs

from .conftest import ROOT

pytestmark = needs("xarray")
xr = Lazy("xarray")

DATA = Path(__file__).parent / "data"
#: Excerpts of the shared ERA5 files (tests/data/README.md): the older and the newer CDS layout.
OLD = DATA / "era5-bella-lui-excerpt.nc"
NEW = DATA / "era5-euroc-excerpt.nc"
SHARED = Path("/work/shared/data/weather")

# The independent reading's constants, written here from their sources, not imported.
G0 = 9.80665  # standard gravity, m/s² (CGPM 1901; ICAO Doc 7488/3)
R0 = 6356766.0  # ICAO Earth radius of the geopotential height, m
R_AIR = 287.05287  # gas constant of dry air, J/(kg·K) (ICAO Doc 7488/3)


def by_hand(path: Path, lat: float, lon: float, time: str, member: int | None = None) -> dict[str, np.ndarray]:
    """The profile read with xarray alone, and interpolated here with numpy: the test's own reading.

    Bilinear in latitude and longitude on each pressure level, linear in time
    between the two nearest times, z/g0 to geometric altitude, ρ = p/(R·T).
    """
    with xr.open_dataset(path) as ds:
        tname = "valid_time" if "valid_time" in ds.dims else "time"
        lname = "pressure_level" if "pressure_level" in ds.dims else "level"
        if member is not None:
            ds = ds.sel(number=member)
        times = ds[tname].values
        t = np.datetime64(time.replace("Z", ""), "ns")
        later = int(np.argmax(times >= t))
        earlier = later if times[later] == t else later - 1
        w_t = 0.0 if earlier == later else (t - times[earlier]) / (times[later] - times[earlier])
        lats = ds.latitude.values.astype(float)
        lons = ds.longitude.values.astype(float)
        # the two grid latitudes around lat, whatever their order
        below = lats[lats <= lat].max()
        above = lats[lats >= lat].min()
        west = lons[lons <= lon].max()
        east = lons[lons >= lon].min()
        a = 0.0 if above == below else (lat - below) / (above - below)
        b = 0.0 if east == west else (lon - west) / (east - west)
        out = {}
        for var in ("z", "t", "u", "v"):
            field = ds[var]

            def corner(la, lo, i, f=field):
                return f.isel({tname: i}).sel(latitude=la, longitude=lo).values.astype(float)

            at = []
            for i in (earlier, later):
                at.append(
                    (1 - a) * (1 - b) * corner(below, west, i)
                    + (1 - a) * b * corner(below, east, i)
                    + a * (1 - b) * corner(above, west, i)
                    + a * b * corner(above, east, i)
                )
            out[var] = (1 - w_t) * at[0] + w_t * at[1]
        pressure = ds[lname].values.astype(float) * 100.0
    height = out["z"] / G0
    altitude = R0 * height / (R0 - height)
    order = np.argsort(altitude)
    return {
        "pressure": pressure[order],
        "altitude": altitude[order],
        "wind_north": out["v"][order],
        "wind_east": out["u"][order],
        "temperature": out["t"][order],
        "density": (pressure / (R_AIR * out["t"]))[order],
    }


def assert_matches(profile, expected) -> None:
    """Altitude to 1e-6 m, wind to 1e-9 m/s, temperature to 1e-9 K, density to 1e-12.

    The two readings do the same arithmetic in another order: measured on these points and the
    shared files, at most 1.5e-11 m, 3.6e-15 m/s, 1.1e-13 K and 5.6e-16 in density (rounding), so
    these bounds leave four orders of magnitude for other platforms and still catch a weight or
    a constant off by a part in a million.
    """
    np.testing.assert_array_equal(profile.pressure, expected["pressure"])
    np.testing.assert_allclose(profile.altitude, expected["altitude"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(profile.wind_north, expected["wind_north"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(profile.wind_east, expected["wind_east"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(profile.temperature, expected["temperature"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(profile.density, expected["density"], rtol=1e-12, atol=0)


POINTS = [
    (OLD, 46.6, 8.6, "2020-02-22T09:00Z"),  # between grid points and between times
    (OLD, 46.5, 8.75, "2020-02-22T12:00Z"),  # on a grid point, at a file time
    (OLD, 46.3, 8.95, "2020-02-22T12:45Z"),  # near the excerpt's corner, between 12:00 and 13:00
    (NEW, 39.41, -8.37, "2022-10-14T12:20Z"),
    (NEW, 39.7, -8.3, "2022-10-14T13:00Z"),
]


@pytest.mark.parametrize(("path", "lat", "lon", "time"), POINTS)
def test_profile_matches_an_independent_reading(path, lat, lon, time):
    profile = read_profile(path, lat=lat, lon=lon, time=time)
    assert_matches(profile, by_hand(path, lat, lon, time))


def test_profile_is_lowest_first_and_says_what_it_did():
    profile = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    np.testing.assert_array_less(0.0, np.diff(profile.altitude))
    assert profile.pressure[0] == 100000.0
    assert profile.time == "2020-02-22T09:00:00Z"
    assert profile.file_times == ("2020-02-22T06:00:00Z", "2020-02-22T12:00:00Z", "2020-02-22T13:00:00Z")
    assert profile.grid_spacing == (0.25, 0.25)
    assert profile.member is None
    notes = "\n".join(profile.notes)
    assert "linear between 2020-02-22T06:00:00Z and 2020-02-22T12:00:00Z (weights 0.5/0.5)" in notes
    assert "bilinear between latitudes" in notes
    assert "dry air" in notes


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared weather files are not here")
@pytest.mark.parametrize(
    ("name", "lat", "lon", "time"),
    [
        ("bella_lui_weather_data_ERA5.nc", 46.93, 8.21, "2020-02-22T15:30Z"),
        ("bella_lui_weather_data_ERA5.nc", 47.99, 9.99, "2020-02-22T00:00Z"),
        ("euroc_2022_all_windows.nc", 39.39, -8.29, "2022-10-13T10:30Z"),
        ("euroc_2022_all_windows.nc", 39.01, -8.99, "2022-10-17T17:00Z"),
    ],
)
def test_shared_files_match_an_independent_reading(name, lat, lon, time):
    profile = read_profile(SHARED / name, lat=lat, lon=lon, time=time)
    assert_matches(profile, by_hand(SHARED / name, lat, lon, time))


def _variant(tmp_path: Path, name: str, change) -> Path:
    with xr.open_dataset(OLD) as ds:
        out = change(ds.load())
    for var in out.data_vars.values():  # as 64-bit floats, not packed again as the excerpt is
        var.encoding = {}
    path = tmp_path / name
    out.to_netcdf(path)
    return path


def test_latitude_order_and_longitude_convention_do_not_change_the_profile(tmp_path):
    base = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    south_first = _variant(tmp_path, "south.nc", lambda ds: ds.isel(latitude=slice(None, None, -1)))
    east = _variant(tmp_path, "east.nc", lambda ds: ds.assign_coords(longitude=ds.longitude - 360.0))
    for path in (south_first, east):
        other = read_profile(path, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
        np.testing.assert_allclose(other.altitude, base.altitude, rtol=1e-12)
        np.testing.assert_allclose(other.wind_east, base.wind_east, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(other.temperature, base.temperature, rtol=1e-12)


def test_a_grid_in_0_360_takes_a_western_longitude(tmp_path):
    west = _variant(tmp_path, "west.nc", lambda ds: ds.assign_coords(longitude=ds.longitude - 10.0 + 360.0))
    # the excerpt's 8.5..9.0 E moved to 358.5..359.0: -1.4 E is 358.6 there
    base = read_profile(OLD, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    other = read_profile(west, lat=46.6, lon=-1.4, time="2020-02-22T09:00Z")
    np.testing.assert_allclose(other.wind_north, base.wind_north, rtol=1e-9, atol=1e-12)
    assert other.lon == pytest.approx(-1.4)
    assert any("-1.4 is 358.6 in the file's longitudes" in n for n in other.notes), other.notes


def test_expver_as_a_dimension_takes_the_layer_that_has_values(tmp_path):
    def split(ds):
        era5 = ds.copy(deep=True)
        era5t = ds.copy(deep=True)
        for var in ("z", "t", "u", "v"):  # ERA5 holds the first two times, ERA5T the last two (off by 1)
            era5[var][2:] = np.nan
            era5t[var] = era5t[var] + 1.0
            era5t[var][:1] = np.nan
        return xr.concat([era5, era5t], dim=xr.DataArray([1, 5], dims="expver", name="expver"))

    both = _variant(tmp_path, "expver.nc", split)
    # 12:00 is in both: ERA5's is taken; 13:00 only in ERA5T
    for time, shift in (("2020-02-22T06:00Z", 0.0), ("2020-02-22T12:00Z", 0.0), ("2020-02-22T13:00Z", 1.0)):
        base = read_profile(OLD, lat=46.6, lon=8.6, time=time)
        other = read_profile(both, lat=46.6, lon=8.6, time=time)
        np.testing.assert_allclose(other.wind_east, np.asarray(base.wind_east) + shift, rtol=1e-12, atol=1e-12)


def test_specific_humidity_gives_the_virtual_temperature_density(tmp_path):
    q = 0.008  # kg/kg, a humid low level

    def humid(ds):
        return ds.assign(q=(ds.t.dims, np.full(ds.t.shape, q), {"standard_name": "specific_humidity", "units": "1"}))

    moist = _variant(tmp_path, "q.nc", humid)
    profile = read_profile(moist, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
    dry = read_profile(OLD, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
    # T_v = T (1 + 0.6078 q), Wallace & Hobbs (2006) eq. 3.60 with ε = 0.622
    virtual = np.asarray(dry.temperature) * (1.0 + (1.0 / 0.622 - 1.0) * q)
    np.testing.assert_allclose(profile.density, np.asarray(dry.pressure) / (R_AIR * virtual), rtol=1e-4)
    assert any("virtual temperature" in n for n in profile.notes), profile.notes


def _members(tmp_path: Path) -> Path:
    def stack(ds):
        members = [ds + k for k in range(3)]  # member k: every field shifted by k
        return xr.concat(members, dim=xr.DataArray([0, 1, 2], dims="number", name="number"))

    return _variant(tmp_path, "members.nc", stack)


def test_members_are_listed_chosen_and_checked(tmp_path):
    path = _members(tmp_path)
    assert describe(path).members == (0, 1, 2)
    base = read_profile(OLD, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
    second = read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z", member=2)
    np.testing.assert_allclose(second.wind_east, np.asarray(base.wind_east) + 2.0, rtol=0, atol=1e-9)
    assert second.member == 2
    first = read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
    assert first.member == 0
    assert any("3 members (0 to 2); 0 used" in n for n in first.notes), first.notes
    with pytest.raises(WeatherError, match=r"^member: .* has members 0 to 2, not 7$"):
        read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z", member=7)


def test_describe_says_what_a_file_holds():
    info = describe(NEW)
    assert info.format == "netcdf"
    assert info.times == ("2022-10-14T12:00:00Z", "2022-10-14T13:00:00Z")
    assert info.members == ()
    assert info.latitude == (39.25, 39.75)
    assert info.longitude == (-8.75, -8.25)
    assert info.spacing == (0.25, 0.25)
    assert set(info.variables) == {"z", "t", "u", "v"}
    assert len(info.levels) == 37
    assert info.levels[0] == 100000.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"lat": 47.0}, r"^lat: 47 is outside the latitudes of '.*era5-bella-lui-excerpt.nc', 46.25 to 46.75$"),
        ({"lon": 8.0}, r"^lon: 8 is outside the longitudes of '.*', 8.5 to 9$"),
        ({"lat": 91.0}, r"^lat: must be a number from -90 to 90 \[deg\], got 91.0$"),
        (
            {"time": "2020-02-22T05:59Z"},
            r"^time: 2020-02-22T05:59:00Z is outside the times of '.*': "
            r"it holds 2020-02-22T06:00:00Z to 2020-02-22T13:00:00Z$",
        ),
        ({"time": "yesterday"}, r"^time: must be an ISO 8601 time"),
        ({"member": 1}, r"^member: '.*' has no ensemble members; leave out the member$"),
        # a file numbers its members as it will: -1 is refused as the member it does not have
        ({"member": -1}, r"^member: '.*' has no ensemble members; leave out the member$"),
        ({"member": 1.5}, r"^member: must be a whole number, got 1.5$"),
    ],
)
def test_bad_point_time_or_member_is_one_line(kwargs, message):
    args = {"lat": 46.5, "lon": 8.75, "time": "2020-02-22T12:00Z", **kwargs}
    with pytest.raises(WeatherError, match=message) as caught:
        read_profile(OLD, **args)
    assert isinstance(caught.value, ParameterError)
    assert "\n" not in str(caught.value)


def test_a_file_without_wind_is_refused(tmp_path):
    calm = _variant(tmp_path, "nowind.nc", lambda ds: ds.drop_vars(["u", "v"]))
    with pytest.raises(WeatherError, match=r"^weather: '.*nowind.nc' has no wind \(u and v on pressure levels\)"):
        read_profile(calm, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")


def test_unreadable_files_are_one_line_naming_them(tmp_path):
    # the netCDF library reads a cut classic file's missing data as zeros: its header says how long it is
    truncated = tmp_path / "cut.nc"
    truncated.write_bytes(NEW.read_bytes()[:3000])
    headless = tmp_path / "head.nc"
    headless.write_bytes(NEW.read_bytes()[:200])
    # a byte short: its last variable needs no padding, so the byte is data (read before as the padding)
    byte_short = tmp_path / "short.nc"
    byte_short.write_bytes(NEW.read_bytes()[:-1])
    hdf5 = _variant(tmp_path, "whole4.nc", lambda ds: ds)
    cut4 = tmp_path / "cut4.nc"
    cut4.write_bytes(hdf5.read_bytes()[:3000])
    text = tmp_path / "notes.txt"
    text.write_text("winds were light\n")
    cases = [
        (
            truncated,
            r"^weather: '.*cut.nc' is truncated: its NetCDF header places data up to byte 13712, the file has 3000$",
        ),
        (headless, r"^weather: '.*head.nc' is truncated or corrupted: its NetCDF header is incomplete$"),
        (
            byte_short,
            r"^weather: '.*short.nc' is truncated: its NetCDF header places data up to byte 13712, the file has 13711$",
        ),
        (cut4, r"^weather: cannot read '.*cut4.nc' as NetCDF, it may be truncated or corrupted: "),
        (text, r"^weather: '.*notes.txt' is not a NetCDF, GRIB or University of Wyoming TEXT:LIST sounding file$"),
        (tmp_path / "missing.nc", r"^weather: file '.*missing.nc' does not exist$"),
        (tmp_path, r"^weather: '.*' is a folder, expected a weather file$"),
    ]
    for path, message in cases:
        with pytest.raises(WeatherError, match=message) as caught:
            read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
        assert "\n" not in str(caught.value)


def test_without_the_extra_the_error_names_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "netCDF4", None)  # as if not installed
    with pytest.raises(WeatherError, match=r"pip install 'paratrooper\[weather\]'"):
        read_profile(OLD, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")


def test_import_paratrooper_loads_no_weather_library():
    code = (
        "import json, sys\nimport paratrooper, paratrooper.weather, paratrooper.cli.main\n"
        "print(json.dumps(sorted({m.split('.')[0] for m in sys.modules})))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    loaded = set(json.loads(out.splitlines()[-1]))
    for name in ("xarray", "cfgrib", "netCDF4", "eccodes", "gribapi", "h5py"):
        assert name not in loaded
    assert "numpy" in loaded  # the check sees what is imported


def test_between_levels_pressure_is_exact_in_an_isothermal_layer():
    from paratrooper.weather.interpolate import between_levels

    # hydrostatic and isothermal: p = p0 exp(-g0 (h - h0) / (R T)), a straight line in ln p
    temperature, p0 = 250.0, 80000.0
    levels = np.array([1000.0, 3000.0])
    pressure = p0 * np.exp(-G0 * (levels - 1000.0) / (R_AIR * temperature))
    h = np.array([1000.0, 1500.0, 2750.0, 3000.0])
    expected = p0 * np.exp(-G0 * (h - 1000.0) / (R_AIR * temperature))
    np.testing.assert_allclose(between_levels(levels, pressure, h, log=True), expected, rtol=1e-13)
    # the wind is linear in altitude
    assert between_levels(levels, [2.0, 6.0], 1500.0) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="outside the profile's levels, 1000.0 to 3000.0 m"):
        between_levels(levels, [2.0, 6.0], 999.0)


# The standard atmosphere's troposphere, written here from ICAO Doc 7488/3 (eqs. 8, 12, 13), not imported.
T0, P0, LAPSE = 288.15, 101325.0, 0.0065


def standard_at_pressure(pressure: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The troposphere's geometric altitude [m] and temperature [K] where its pressure is `pressure` [Pa]."""
    height = T0 / LAPSE * (1.0 - (pressure / P0) ** (LAPSE * R_AIR / G0))
    return R0 * height / (R0 - height), T0 - LAPSE * height


def test_a_file_without_temperature_takes_the_standard_one_at_each_levels_pressure_altitude(tmp_path):
    cold = _variant(tmp_path, "not.nc", lambda ds: ds.drop_vars(["t"]))
    profile = read_profile(cold, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    expected = by_hand(OLD, 46.6, 8.6, "2020-02-22T09:00Z")
    _, temperature = standard_at_pressure(np.asarray(profile.pressure))
    np.testing.assert_allclose(profile.altitude, expected["altitude"], rtol=0, atol=1.0)  # the file's z still
    np.testing.assert_allclose(profile.wind_east, expected["wind_east"], rtol=0, atol=0.05)
    np.testing.assert_allclose(profile.temperature, temperature, rtol=0, atol=1e-9)
    # ρ = p/(R·T): the standard atmosphere's density at the level's pressure
    np.testing.assert_allclose(profile.density, np.asarray(profile.pressure) / (R_AIR * temperature), rtol=1e-12)
    assert any(n.startswith("temperature: the file has none (t)") for n in profile.notes), profile.notes


def test_a_file_without_geopotential_puts_each_level_at_its_pressure_altitude(tmp_path):
    flat = _variant(tmp_path, "noz.nc", lambda ds: ds.drop_vars(["z"]))
    profile = read_profile(flat, lat=46.6, lon=8.6, time="2020-02-22T09:00Z")
    expected = by_hand(OLD, 46.6, 8.6, "2020-02-22T09:00Z")
    altitude, _ = standard_at_pressure(np.asarray(profile.pressure))
    np.testing.assert_allclose(profile.altitude, altitude, rtol=0, atol=1e-6)
    np.testing.assert_allclose(profile.temperature, expected["temperature"], rtol=0, atol=0.05)  # the file's t
    assert any(n.startswith("altitude: the file has no geopotential (z or gh)") for n in profile.notes), profile.notes
    assert not any(n.startswith("temperature:") for n in profile.notes)


def test_pressure_altitude_is_the_published_standard_atmosphere():
    from paratrooper.physics.atmosphere import geopotential_height, pressure_altitude

    # ICAO Doc 7488/3 (and the U.S. Standard Atmosphere 1976, the same below 32 km): the geopotential
    # heights of the standard isobaric surfaces, to the metre
    table = {850: 1457.0, 700: 3012.0, 500: 5574.0, 300: 9164.0, 200: 11784.0, 100: 16180.0, 50: 20576.0}
    hpa = np.array(list(table))
    heights = geopotential_height(pressure_altitude(100.0 * hpa))
    np.testing.assert_allclose(heights, list(table.values()), rtol=0, atol=1.0)
    assert pressure_altitude(P0) == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ParameterError, match=r"^pressure: must be from "):
        pressure_altitude(0.1)


def test_members_that_do_not_run_on_are_named_each(tmp_path):
    # members 5, 7 and 9: "5 to 9" named a range that holds 6, the member refused
    def stack(ds):
        members = [ds + k for k in range(3)]
        return xr.concat(members, dim=xr.DataArray([5, 7, 9], dims="number", name="number"))

    path = _variant(tmp_path, "odd.nc", stack)
    with pytest.raises(WeatherError, match=r"^member: .* has members 5, 7, 9, not 6$"):
        read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z", member=6)
    first = read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z")
    assert any("3 members (5, 7, 9); 5 used" in n for n in first.notes), first.notes


@pytest.mark.parametrize(
    ("members", "text"),
    [
        ((0, 1, 2), "0 to 2"),
        ((5, 7, 9), "5, 7, 9"),
        ((3, 4), "3, 4"),
        ((1,), "1"),
        (tuple(range(0, 40, 2)), "20 between 0 and 38, not all of them"),
    ],
)
def test_members_text(members, text):
    from paratrooper.weather.interpolate import members_text

    assert members_text(members) == text


@pytest.mark.parametrize(
    ("numbers", "said"),
    [
        # the second 1 was never drawn, though the file was said to hold 3 members
        ([1, 1, 2], r"'number' gives the member number 1 more than once: number each once$"),
        # read as 0, 1 and 2
        ([0.5, 1.5, 2.5], r"'number' numbers its members 0\.5, 1\.5, 2\.5: whole numbers only$"),
    ],
)
def test_member_numbers_are_whole_and_each_given_once(tmp_path, numbers, said):
    def stack(ds):
        members = [ds + k for k in range(3)]
        return xr.concat(members, dim=xr.DataArray(numbers, dims="number", name="number"))

    path = _variant(tmp_path, "bad.nc", stack)
    with pytest.raises(WeatherError, match=said):
        describe(path)


def test_a_files_negative_member_number_can_be_asked_for(tmp_path):
    # members -3, 1, 2: the file's first was used, but --member -3 was "must be a whole number >= 0"
    def stack(ds):
        members = [ds + k for k in range(3)]
        return xr.concat(members, dim=xr.DataArray([-3, 1, 2], dims="number", name="number"))

    path = _variant(tmp_path, "neg.nc", stack)
    assert read_profile(path, lat=46.5, lon=8.75, time="2020-02-22T12:00Z", member=-3).member == -3


def test_a_level_of_infinite_geopotential_is_refused_without_numpys_warning(tmp_path):
    # measured before: "RuntimeWarning: invalid value encountered in divide" on stderr beside the note; then the
    # level was dropped as one with no value, but an infinite value is a damaged one, refused as 9999 m/s is
    import warnings

    def ninf(ds):
        z = ds.z.copy()
        z[:, 5, :, :] = -np.inf
        return ds.assign(z=z)

    path = _variant(tmp_path, "ninf.nc", ninf)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with pytest.raises(WeatherError) as caught:
            read_profile(path, lat=46.6, lon=8.6, time="2020-02-22T12:00Z")
    assert str(caught.value).startswith(f"weather: '{path}': 'z' is -inf m²/s² at 800 hPa at 2020-02-22T12:00:00Z")


def test_a_classic_file_written_as_a_stream_is_refused_not_read_as_four_billion_records(tmp_path):
    # measured before: the netCDF library took the stream's record count, 0xFFFFFFFF, as 4294967295 records and
    # allocated them: 2.5 GB and growing, deaf to SIGTERM, until killed
    from scipy.io import netcdf_file

    path = tmp_path / "stream.nc"
    with netcdf_file(path, "w", version=1) as f:
        f.createDimension("time", None)
        f.createDimension("level", 2)
        values = f.createVariable("t", "f4", ("time", "level"))
        values[:] = np.ones((3, 2), dtype="f4")
    data = bytearray(path.read_bytes())
    data[4:8] = b"\xff\xff\xff\xff"  # the format's "written as a stream": NC_STREAMING
    path.write_bytes(bytes(data))
    with pytest.raises(WeatherError, match=r"is a NetCDF file written as a stream, its record count not known"):
        describe(path)


@pytest.mark.parametrize("version", [1, 2], ids=["classic", "64-bit-offset"])
def test_a_classic_file_whose_header_is_megabytes_long_is_read(tmp_path, version):
    # measured before: a long history attribute (one line per command that made the file) put the header past the
    # 1 MiB read to check the file's length: "is truncated or corrupted: its NetCDF header is incomplete"
    from scipy.io import netcdf_file

    path = tmp_path / "long-history.nc"
    with netcdf_file(path, "w", version=version) as f:
        f.history = "x" * (3 << 20)
        f.createDimension("level", 2)
        values = f.createVariable("t", "f4", ("level",))
        values[:] = np.array([280.0, 270.0], dtype="f4")
    _check_classic_length(path)  # nothing refused
    whole = path.read_bytes()
    path.write_bytes(whole[: (2 << 20)])  # cut inside the history: the header itself is incomplete
    with pytest.raises(WeatherError, match=r"is truncated or corrupted: its NetCDF header is incomplete$"):
        _check_classic_length(path)
    path.write_bytes(whole[:-4])  # the data cut: the header is whole
    with pytest.raises(WeatherError, match=r"is truncated: its NetCDF header places data up to byte"):
        _check_classic_length(path)
