"""GRIB files written here with eccodes from known fields: read back exactly, the same profile from
NOAA's layout (``gh``, 0..360 longitudes, forecast steps) as from ECMWF's (``z``, signed longitudes,
analysis times), u and v on different levels, and corrupted files as one line naming them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import WeatherError
from paratrooper.weather import describe, read_profile

eccodes = pytest.importorskip("eccodes")

SHARED = Path("/work/shared/data/weather")
G0 = 9.80665  # m/s², standard gravity
R0 = 6356766.0  # m, the ICAO Earth radius of the geopotential height
LEVELS = (1000, 850, 700, 500, 400)  # hPa


def field(short: str, level: int, k: int, lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    """A known field on the grid (lat, signed lon [deg]) at level [hPa] and time index k."""
    la, lo = np.meshgrid(lat, (lon + 180.0) % 360.0 - 180.0, indexing="ij")
    # a standard-atmosphere height of the level, tilted across the grid and rising with time
    height = 44330.8 * (1.0 - (level / 1013.25) ** 0.190263)
    if short in ("z", "gh"):
        h = height + 8.0 * (la - 45.0) - 3.0 * lo + 5.0 * k
        return h * G0 if short == "z" else h
    if short == "t":
        return 288.15 - 0.0065 * height + 0.2 * (la - 45.0) + 0.1 * lo + 0.5 * k
    if short == "u":
        return 5.0 + height / 500.0 + 0.3 * lo - 0.2 * la + k
    if short == "v":
        return -2.0 + height / 1000.0 + 0.1 * la * lo / 10.0 - k
    raise ValueError(short)


def write_grib(path: Path, edition: int, lat, lon, messages, centre: str = "ecmf") -> None:
    """Messages ``(short, level, date, hour, step, values)`` on a regular latitude-longitude grid."""
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    with open(path, "wb") as f:
        for short, level, date, hour, step, values in messages:
            h = eccodes.codes_grib_new_from_samples(f"regular_ll_pl_grib{edition}")
            eccodes.codes_set(h, "centre", centre)
            eccodes.codes_set(h, "Ni", lon.size)
            eccodes.codes_set(h, "Nj", lat.size)
            eccodes.codes_set(h, "latitudeOfFirstGridPointInDegrees", lat[0])
            eccodes.codes_set(h, "latitudeOfLastGridPointInDegrees", lat[-1])
            eccodes.codes_set(h, "longitudeOfFirstGridPointInDegrees", lon[0])
            eccodes.codes_set(h, "longitudeOfLastGridPointInDegrees", lon[-1])
            eccodes.codes_set(h, "iDirectionIncrementInDegrees", abs(lon[1] - lon[0]))
            eccodes.codes_set(h, "jDirectionIncrementInDegrees", abs(lat[1] - lat[0]))
            eccodes.codes_set(h, "jScansPositively", int(lat[1] > lat[0]))
            eccodes.codes_set(h, "dataDate", date)
            eccodes.codes_set(h, "dataTime", hour * 100)
            if step:
                eccodes.codes_set(h, "stepRange", str(step))
            eccodes.codes_set(h, "typeOfLevel", "isobaricInhPa")
            eccodes.codes_set(h, "level", level)
            eccodes.codes_set(h, "shortName", short)
            if edition == 2:  # IEEE 64-bit values: written and read back bit for bit
                eccodes.codes_set(h, "packingType", "grid_ieee")
                eccodes.codes_set(h, "precision", 2)
            eccodes.codes_set_values(h, np.ascontiguousarray(values, dtype=float).ravel())
            eccodes.codes_write(h, f)
            eccodes.codes_release(h)


#: ECMWF's layout: latitudes north to south, longitudes -10..10, two analysis times 6 h apart.
ERA5_LAT = np.arange(50.0, 39.9, -2.5)
ERA5_LON = np.arange(-10.0, 10.1, 2.5)
#: NOAA's: latitudes south to north, global longitudes 0..357.5, one run's steps 0 and 6 h.
GFS_LAT = np.arange(40.0, 50.1, 2.5)
GFS_LON = np.arange(0.0, 360.0, 2.5)


def era5_grib(path: Path, edition: int = 1, levels=None) -> Path:
    levels = levels or {s: LEVELS for s in ("z", "t", "u", "v")}
    messages = [
        (s, p, 20200222, hour, 0, field(s, p, k, ERA5_LAT, ERA5_LON))
        for k, hour in enumerate((0, 6))
        for s, ps in levels.items()
        for p in ps
    ]
    write_grib(path, edition, ERA5_LAT, ERA5_LON, messages)
    return path


def gfs_grib(path: Path) -> Path:
    messages = [
        (s, p, 20200222, 0, 6 * k, field(s, p, k, GFS_LAT, GFS_LON))
        for k in (0, 1)
        for s in ("gh", "t", "u", "v")
        for p in LEVELS
    ]
    write_grib(path, 2, GFS_LAT, GFS_LON, messages, centre="kwbc")
    return path


@pytest.fixture(scope="module")
def era5(tmp_path_factory) -> Path:
    return era5_grib(tmp_path_factory.mktemp("grib") / "era5.grib2", edition=2)


@pytest.fixture(scope="module")
def gfs(tmp_path_factory) -> Path:
    return gfs_grib(tmp_path_factory.mktemp("grib") / "gfs.grib2")


def test_grib2_reads_back_exactly_at_a_grid_point(era5):
    path = era5
    profile = read_profile(path, lat=45.0, lon=2.5, time="2020-02-22T06:00Z")
    lat, lon = np.array([45.0]), np.array([2.5])
    known = {s: np.array([field(s, p, 1, lat, lon)[0, 0] for p in LEVELS]) for s in ("z", "t", "u", "v")}
    assert profile.pressure == tuple(100.0 * p for p in LEVELS)
    assert profile.wind_east == tuple(known["u"])
    assert profile.wind_north == tuple(known["v"])
    assert profile.temperature == tuple(known["t"])
    height = known["z"] / G0
    np.testing.assert_allclose(profile.altitude, R0 * height / (R0 - height), rtol=1e-15)


def test_grib1_reads_back_to_its_packing(tmp_path):
    path = era5_grib(tmp_path / "era5.grib1", edition=1)
    profile = read_profile(path, lat=45.0, lon=2.5, time="2020-02-22T00:00Z")
    lat, lon = np.array([45.0]), np.array([2.5])
    for short, column in (("u", profile.wind_east), ("v", profile.wind_north), ("t", profile.temperature)):
        for p, value in zip(LEVELS, column):
            whole = field(short, p, 0, ERA5_LAT, ERA5_LON)
            step = (whole.max() - whole.min()) / 2**24  # simple packing, 24 bits a value
            assert abs(value - field(short, p, 0, lat, lon)[0, 0]) <= step


def test_gfs_layout_gives_the_profile_of_the_era5_layout(era5, gfs):
    # -1.3 E lies between GFS's 357.5 and 0 (the ring closes) and between ERA5's -2.5 and 0
    for lat, lon, time in ((46.1, -1.3, "2020-02-22T02:15Z"), (41.0, 7.4, "2020-02-22T06:00Z")):
        a = read_profile(era5, lat=lat, lon=lon, time=time)
        b = read_profile(gfs, lat=lat, lon=lon, time=time)
        for name in ("pressure", "altitude", "wind_north", "wind_east", "temperature", "density"):
            np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=1e-12, err_msg=name)
    b = read_profile(gfs, lat=46.1, lon=-1.3, time="2020-02-22T02:15Z")
    assert any("-1.3 is 358.7 in the file's longitudes" in n for n in b.notes), b.notes
    assert any("geopotential height gh" in n for n in b.notes), b.notes


def test_profile_between_grid_points_is_bilinear_and_linear_in_time(era5):
    profile = read_profile(era5, lat=46.0, lon=1.0, time="2020-02-22T01:30Z")
    # the known fields are bilinear in (lat, lon) and linear in time: the interpolation is exact for them
    lat, lon = np.array([46.0]), np.array([1.0])
    expected = [0.75 * field("u", p, 0, lat, lon)[0, 0] + 0.25 * field("u", p, 1, lat, lon)[0, 0] for p in LEVELS]
    np.testing.assert_allclose(profile.wind_east, expected, rtol=1e-12)


def test_u_and_v_on_different_levels_use_the_levels_both_have(tmp_path):
    levels = {"z": LEVELS, "t": LEVELS, "u": LEVELS, "v": (1000, 700, 500)}
    path = era5_grib(tmp_path / "uv.grib", edition=2, levels=levels)
    profile = read_profile(path, lat=45.0, lon=0.0, time="2020-02-22T00:00Z")
    assert profile.pressure == (100000.0, 70000.0, 50000.0)
    lat, lon = np.array([45.0]), np.array([0.0])
    assert profile.wind_east == tuple(field("u", p, 0, lat, lon)[0, 0] for p in (1000, 700, 500))
    note = next(n for n in profile.notes if n.startswith("levels:"))
    assert "u 5, v 3" in note
    assert "used the 3 they all have: 1000, 700, 500 hPa" in note


def test_two_downloads_on_different_grids_joined_into_one_file_are_refused_by_both_readers(era5, gfs, tmp_path):
    # measured before: described with one field's grid and times, the other's levels "missing";
    # read, "fewer than two pressure levels that u, v, t, z all have"
    path = tmp_path / "joined.grib2"
    path.write_bytes(era5.read_bytes() + gfs.read_bytes())
    wanted = (
        f"weather: {str(path)!r} holds 'z', 't', 'u', 'v' on a regular_ll grid of 9×5 points "
        "(50 to 40°N, 350 to 10°E) and 'gh', 't', 'u', 'v' on a regular_ll grid of 144×5 points "
        "(40 to 50°N, 0 to 357.5°E): "
        "a file of one grid is read (two downloads joined into one? read each file apart)"
    )
    for read in (describe, lambda p: read_profile(p, lat=45.0, lon=0.0, time="2020-02-22T00:00Z")):
        with pytest.raises(WeatherError) as info:
            read(path)
        assert str(info.value) == wanted


def test_describe_a_grib_forecast(gfs):
    info = describe(gfs)
    assert info.format == "grib"
    assert info.times == ("2020-02-22T00:00:00Z", "2020-02-22T06:00:00Z")
    assert info.longitude == (0.0, 357.5)
    assert info.spacing == (2.5, 2.5)
    assert info.members == ()


def first_length(whole: bytes) -> int:
    """The length of a GRIB file's first message, from its section 0."""
    return int.from_bytes(whole[8:16], "big") if whole[7] == 2 else int.from_bytes(whole[4:7], "big")


def corrupted(whole: bytes) -> dict[str, tuple[bytes, str]]:
    """Damaged copies of a GRIB file's bytes, and the start of what each must be refused with."""
    first = first_length(whole)
    low = 16 + 3 if whole[7] == 2 else 8 + 2  # the low byte of section 1's length (4 bytes in edition 2, 3 in 1)
    flipped = bytearray(whole)
    flipped[low] ^= 0xFF
    marker = bytearray(whole)
    marker[first - 4 : first] = b"7XX7"  # the first message's end marker
    return {
        "cut": (whole[: len(whole) - 300], "is truncated: its GRIB message"),
        "cut in the first": (whole[: first // 2], "is truncated: its GRIB message 1 at byte 0 is"),
        "flipped length": (bytes(flipped), "is corrupted: its GRIB message 1 at byte 0"),
        "no 7777": (bytes(marker), "is corrupted: its GRIB message 1 at byte 0 does not end in 7777"),
    }


@pytest.mark.parametrize("edition", [1, 2])
def test_corrupted_gribs_are_one_line_naming_the_message(tmp_path, edition):
    whole = era5_grib(tmp_path / "whole.grib", edition=edition).read_bytes()
    for label, (data, words) in corrupted(whole).items():
        bad = tmp_path / f"{label.replace(' ', '-')}.grib"
        bad.write_bytes(data)
        with pytest.raises(WeatherError, match=rf"^weather: '.*{bad.name}' {words}") as caught:
            read_profile(bad, lat=45.0, lon=0.0, time="2020-02-22T00:00Z")
        assert "\n" not in str(caught.value), label


def test_a_flipped_value_in_a_grib_is_read_as_another_value(era5, tmp_path):
    # GRIB has no checksum: a byte changed inside the packed values is a value, not damage
    data = bytearray(era5.read_bytes())
    end = data.find(b"7777")  # the first message (z at 1000 hPa, 00 UTC): its last value's last byte
    data[end - 1] ^= 0x01
    bad = tmp_path / "value.grib2"
    bad.write_bytes(bytes(data))
    good = read_profile(era5, lat=40.0, lon=10.0, time="2020-02-22T00:00Z")
    other = read_profile(bad, lat=40.0, lon=10.0, time="2020-02-22T00:00Z")
    assert other.altitude[0] != good.altitude[0]
    assert other.wind_east == good.wind_east


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared weather files are not here")
def test_shared_ensemble_grib_is_described_and_refused_for_want_of_wind():
    path = SHARED / "era5-levels-members.grib"
    info = describe(path)
    assert info.members == tuple(range(10))
    assert info.times[0] == "2017-01-01T00:00:00Z"
    with pytest.raises(WeatherError, match=r"has no wind \(u and v on pressure levels\); it holds z, t$"):
        read_profile(path, lat=45.0, lon=7.0, time="2017-01-01T06:00Z", member=3)


@pytest.mark.skipif(not SHARED.is_dir(), reason="the shared weather files are not here")
def test_shared_grib_of_winds_alone_takes_the_levels_both_have_and_the_standard_atmosphere():
    cfgrib = pytest.importorskip("cfgrib")
    path = SHARED / "uv_on_different_levels.grib"
    profile = read_profile(path, lat=45.0, lon=5.0, time="2017-10-18T18:00Z")  # a grid point, a file time
    assert profile.pressure == (100000.0, 70000.0, 50000.0)
    # cfgrib's own reading of the file: u and v in their two datasets, at the point and time
    read = {}
    for ds in cfgrib.open_datasets(str(path), backend_kwargs={"indexpath": ""}):
        for name in ("u", "v"):
            if name in ds:
                by_time = ds[name].swap_dims(step="valid_time")
                at = by_time.sel(latitude=45.0, longitude=5.0, valid_time=np.datetime64("2017-10-18T18:00"))
                read[name] = {float(p): float(at.sel(isobaricInhPa=p)) for p in at.isobaricInhPa.values}
    assert profile.wind_east == tuple(read["u"][p / 100.0] for p in profile.pressure)
    assert profile.wind_north == tuple(read["v"][p / 100.0] for p in profile.pressure)
    notes = "\n".join(profile.notes)
    assert "used the 3 they all have: 1000, 700, 500 hPa" in notes
    assert "altitude: the file has no geopotential (z or gh)" in notes
    assert "temperature: the file has none (t)" in notes


def test_two_runs_give_the_latest_run_at_a_valid_time_they_share(tmp_path):
    # runs at 00 and 06 UTC, steps 0 and 6 h: 06 UTC is the first run's forecast and the second's analysis
    lat, lon = np.array([45.0]), np.array([0.0])
    messages = []
    for run, hour in enumerate((0, 6)):
        for k, step in enumerate((0, 6)):
            for s in ("z", "t", "u", "v"):
                for p in (850, 700):
                    values = field(s, p, run + k, ERA5_LAT, ERA5_LON) + (100.0 * run if s == "u" else 0.0)
                    messages.append((s, p, 20200222, hour, step, values))
    path = tmp_path / "runs.grib2"
    write_grib(path, 2, ERA5_LAT, ERA5_LON, messages)
    assert describe(path).times == ("2020-02-22T00:00:00Z", "2020-02-22T06:00:00Z", "2020-02-22T12:00:00Z")
    profile = read_profile(path, lat=45.0, lon=0.0, time="2020-02-22T06:00Z")
    # the second run's u carries +100 m/s: its analysis, not the first run's forecast
    assert profile.wind_east == tuple(field("u", p, 1, lat, lon)[0, 0] + 100.0 for p in (850, 700))
    assert "time: the file holds some valid times from several runs; the latest run's used" in profile.notes


def test_a_grib_valid_past_nanoseconds_is_refused_naming_its_message(tmp_path):
    # 2300 was read as 1715 (numpy's nanoseconds wrap round): a file of one year described as of another
    messages = [
        (s, p, 23000222, 0, 0, field(s, p, 0, ERA5_LAT, ERA5_LON)) for s in ("z", "t", "u", "v") for p in LEVELS
    ]
    path = tmp_path / "2300.grib2"
    write_grib(path, 2, ERA5_LAT, ERA5_LON, messages)
    with pytest.raises(WeatherError) as caught:
        describe(path)
    assert str(caught.value) == (
        f"weather: '{path}': its GRIB message 1 at byte 0 is valid at 2300-02-22T00:00:00Z, outside the times a "
        "weather file can be read at, 1677-09-21T00:12:44Z to 2262-04-11T23:47:16Z"
    )


# --- bytes outside the messages, and messages repeated ----------------------------------------------


#: Bytes that are no GRIB message (an HTML error page a download saved, say), without the word GRIB.
JUNK = b"<html>Service unavailable</html>\n"
#: A point and a time of :func:`era5_grib`.
POINT = {"lat": 45.0, "lon": 0.0, "time": "2020-02-22T00:00Z"}


def stray(whole: bytes) -> dict[str, tuple[bytes, str]]:
    """A GRIB file's bytes with junk before, between and after its messages, and the note each must give."""
    first, n, end = first_length(whole), len(JUNK), len(whole)
    skipped = "are not part of any GRIB message; skipped, as ecCodes skips them"
    return {
        "before": (JUNK + whole, f"file: {n} bytes at byte 0, before message 1, {skipped}"),
        "between": (
            whole[:first] + JUNK + whole[first:],
            f"file: {n} bytes at byte {first}, between messages 1 and 2, {skipped}",
        ),
        "after": (whole + JUNK, f"file: {n} bytes at byte {end}, after message 40, the last, {skipped}"),
        "everywhere": (
            JUNK + whole[:first] + JUNK + whole[first:] + JUNK,
            f"file: {3 * n} bytes in 3 places are not part of any GRIB message (the first: {n} bytes at byte 0, "
            "before message 1); skipped, as ecCodes skips them",
        ),
    }


@pytest.mark.parametrize("edition", [1, 2])
@pytest.mark.parametrize("where", ["before", "between", "after", "everywhere"])
def test_bytes_outside_the_grib_messages_are_noted(tmp_path, edition, where):
    whole = era5_grib(tmp_path / "whole.grib", edition=edition)
    data, note = stray(whole.read_bytes())[where]
    junk = tmp_path / f"{where}.grib"
    junk.write_bytes(data)
    assert note in read_profile(junk, **POINT).notes


@pytest.mark.parametrize("where", ["before", "between", "after", "everywhere"])
def test_bytes_outside_the_grib_messages_leave_the_profile_as_it_was(era5, tmp_path, where):
    data, _ = stray(era5.read_bytes())[where]
    junk = tmp_path / f"{where}.grib2"
    junk.write_bytes(data)
    assert read_profile(junk, **POINT).wind_east == read_profile(era5, **POINT).wind_east


def test_a_clean_grib_has_no_note_of_its_bytes(era5):
    assert not any(n.startswith("file:") for n in read_profile(era5, **POINT).notes)


@pytest.mark.parametrize("junk", [JUNK * 20, b"GRIB? " + JUNK * 20], ids=["no word GRIB", "the word GRIB"])
def test_a_file_of_junk_alone_is_one_line_naming_it(tmp_path, junk):
    path = tmp_path / "junk.grib"
    path.write_bytes(junk)
    with pytest.raises(WeatherError, match=rf"^weather: '.*{path.name}' is ") as caught:
        read_profile(path, **POINT)
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("edition", [1, 2])
def test_a_concatenation_whose_last_message_is_cut_is_refused(tmp_path, edition):
    # a second download cut short: the messages before it are whole, the last one is not to be trusted
    whole = era5_grib(tmp_path / "whole.grib", edition=edition).read_bytes()
    cut = tmp_path / "cut.grib"
    cut.write_bytes(whole + whole[: first_length(whole) // 2])
    with pytest.raises(WeatherError, match=r"^weather: '.*cut.grib' is truncated: its GRIB message 41 at byte"):
        read_profile(cut, **POINT)


@pytest.mark.parametrize("edition", [1, 2])
def test_a_grib_repeated_whole_gives_the_profile_of_one_copy(tmp_path, edition):
    whole = era5_grib(tmp_path / "whole.grib", edition=edition)
    twice = tmp_path / "twice.grib"
    twice.write_bytes(whole.read_bytes() * 2)
    assert read_profile(twice, **POINT).wind_east == read_profile(whole, **POINT).wind_east


def test_a_grib_repeated_whole_says_so(era5, tmp_path):
    twice = tmp_path / "twice.grib2"
    twice.write_bytes(era5.read_bytes() * 2)
    note = (
        "file: 40 GRIB messages repeat earlier ones with the same values (the first, message 41, repeats "
        "message 1: 'z' at 1000 hPa at 2020-02-22T00:00:00Z); each read once"
    )
    assert note in read_profile(twice, **POINT).notes


def test_the_description_of_a_file_says_what_a_profile_of_it_notes_of_the_file(tmp_path):
    # measured before: the description silent on fields of different levels, messages repeated and bytes outside
    # the messages, which only a profile's notes said
    from paratrooper.weather import describe

    levels = {"z": LEVELS, "t": LEVELS, "u": LEVELS, "v": (1000, 700, 500)}
    path = era5_grib(tmp_path / "uv.grib", edition=2, levels=levels)
    odd = tmp_path / "odd.grib"
    odd.write_bytes(path.read_bytes() * 2 + JUNK)
    profile = read_profile(odd, **POINT)
    said = [n for n in profile.notes if n.startswith(("levels:", "file:"))]
    assert len(said) == 3  # the levels, the repeats, the junk
    assert list(describe(odd).notes) == said
    assert describe(path).notes == (next(n for n in said if n.startswith("levels:")),)


def one_message(path: Path, values: np.ndarray, centre: str = "ecmf") -> bytes:
    """The bytes of one edition-2 message of u at 850 hPa, 00 UTC, with `values` on the ERA5 grid."""
    write_grib(path, 2, ERA5_LAT, ERA5_LON, [("u", 850, 20200222, 0, 0, values)], centre=centre)
    return path.read_bytes()


#: The number of the message of u at 850 hPa, 00 UTC, in :func:`era5_grib` (z, t, u, v; 5 levels each).
U850 = 2 * len(LEVELS) + 2


def test_a_message_repeated_with_the_same_values_in_other_bytes_is_read_once(era5, tmp_path):
    # another centre's header, the same field: the values are what matters
    again = one_message(tmp_path / "again.grib2", field("u", 850, 0, ERA5_LAT, ERA5_LON), centre="kwbc")
    path = tmp_path / "again-appended.grib2"
    path.write_bytes(era5.read_bytes() + again)
    note = f"file: GRIB message 41 repeats message {U850} ('u' at 850 hPa at 2020-02-22T00:00:00Z) with the same values; read once"
    assert note in read_profile(path, **POINT).notes


def test_a_message_repeated_with_other_values_is_one_line_naming_both(era5, tmp_path):
    other = one_message(tmp_path / "other.grib2", field("u", 850, 0, ERA5_LAT, ERA5_LON) + 1.0)
    path = tmp_path / "other-appended.grib2"
    path.write_bytes(era5.read_bytes() + other)
    with pytest.raises(WeatherError) as caught:
        read_profile(path, **POINT)
    assert str(caught.value) == (
        f"weather: {str(path)!r} holds 'u' at 850 hPa at 2020-02-22T00:00:00Z twice with different values: "
        f"its GRIB messages {U850} and 41"
    )


def test_a_message_repeated_with_other_values_is_refused_even_where_it_is_not_read(era5, tmp_path):
    # the point's box does not need to include the differing value: the file cannot be trusted as a whole
    values = field("u", 850, 0, ERA5_LAT, ERA5_LON)
    values[0, 0] += 1.0  # 50 N, 10 W, far from the point
    path = tmp_path / "corner.grib2"
    path.write_bytes(era5.read_bytes() + one_message(tmp_path / "corner-one.grib2", values))
    with pytest.raises(WeatherError, match=rf"twice with different values: its GRIB messages {U850} and 41$"):
        read_profile(path, **POINT)


def as_member(data: bytes, number: int) -> bytes:
    """The edition-2 messages `data`, each made member `number` of a 10-member ensemble."""
    out = b""
    while data:
        h = eccodes.codes_new_from_message(data)
        length = eccodes.codes_get(h, "totalLength")
        eccodes.codes_set(h, "productDefinitionTemplateNumber", 1)
        eccodes.codes_set(h, "numberOfForecastsInEnsemble", 10)
        eccodes.codes_set(h, "perturbationNumber", number)
        out += eccodes.codes_get_message(h)
        eccodes.codes_release(h)
        data = data[length:]
    return out


def test_a_message_of_a_member_repeated_with_other_values_names_the_member(era5, tmp_path):
    whole = era5.read_bytes()
    other = one_message(tmp_path / "other.grib2", field("u", 850, 0, ERA5_LAT, ERA5_LON) + 1.0)
    path = tmp_path / "members.grib2"
    path.write_bytes(as_member(whole, 0) + as_member(whole, 1) + as_member(other, 1))
    with pytest.raises(
        WeatherError, match=rf"holds 'u' of member 1 at 850 hPa at 2020-02-22T00:00:00Z twice .* {40 + U850} and 81$"
    ):
        read_profile(path, **POINT, member=1)


def test_a_field_missing_at_one_level_and_time_is_named_by_both(tmp_path):
    # the file holds u at 850 hPa at 00 UTC but not at 06 UTC: the message names the level missing, not only the time
    messages = [
        (s, p, 20200222, hour, 0, field(s, p, k, ERA5_LAT, ERA5_LON))
        for k, hour in enumerate((0, 6))
        for s in ("z", "t", "u", "v")
        for p in LEVELS
        if (s, p, hour) != ("u", 850, 6)
    ]
    path = tmp_path / "hole.grib2"
    write_grib(path, 2, ERA5_LAT, ERA5_LON, messages)
    with pytest.raises(WeatherError, match=r"^time: '.*hole\.grib2' has no 'u' at 850 hPa at 2020-02-22T06:00:00Z, "):
        read_profile(path, lat=45.0, lon=0.0, time="2020-02-22T06:00Z")


@pytest.mark.parametrize("edition", [1, 2])
@pytest.mark.parametrize("before", [True, False])
def test_an_error_page_that_names_grib_is_stray_bytes_not_a_message(tmp_path, edition, before):
    # "is corrupted: its GRIB message 17 at byte 23057 has edition 113": ecCodes reads the file's 16 messages
    whole = era5_grib(tmp_path / "whole.grib", edition=edition).read_bytes()
    page = b"<html><body>Your GRIB request failed: try again</body></html>\n"
    path = tmp_path / "page.grib"
    path.write_bytes(page + whole if before else whole + page)
    profile = read_profile(path, **POINT)
    assert any(f"file: {len(page)} bytes at byte " in n for n in profile.notes)
    assert profile.wind_east == read_profile(tmp_path / "whole.grib", **POINT).wind_east


@pytest.mark.parametrize("text", ["notes about a GRIB file\n", "a sounding\nGRIB\n"], ids=["notes", "word alone"])
def test_a_text_that_says_grib_is_no_grib_file(tmp_path, text):
    # measured before: "is not a GRIB file: it holds no GRIB message" and "is truncated: its GRIB message 1 at
    # byte 11 ends in its first section", for text files that merely hold the word
    from paratrooper.weather.read import file_format

    path = tmp_path / "notes.txt"
    path.write_text(text)
    with pytest.raises(WeatherError, match=r"is not a NetCDF, GRIB or University of Wyoming TEXT:LIST sounding file$"):
        file_format(path)


@pytest.mark.parametrize(
    ("data", "least"),
    [
        (b"GRIB\x00\x00\x00\x01", 12),
        (b"GRIB\x00\x00\x02\x01", 12),
        (b"GRIB\x00\x00\x00\x02\x00\x00\x00\x00\x00\x00\x00\x00", 20),
    ],
    ids=["edition 1, length 0", "edition 1, length 2", "edition 2, length 0"],
)
def test_a_grib_message_shorter_than_its_own_frame_is_corrupted(tmp_path, data, least):
    # measured before: "internal error: OSError: [Errno 22] Invalid argument", a seek to before the message
    path = tmp_path / "short.grib"
    path.write_bytes(data)
    with pytest.raises(
        WeatherError,
        match=rf"is corrupted: its GRIB message 1 at byte 0 says it is \d bytes long, less than its indicator and its end \({least} bytes\)$",
    ):
        read_profile(path, lat=45.0, lon=0.0, time="2020-02-22T00:00Z")


# --- Gaussian grids ---------------------------------------------------------------------------------


def gaussian_grib(path: Path, sample: str) -> Path:
    """z, t, u and v at :data:`LEVELS` on the grid of eccodes' `sample`, each linear in latitude and longitude.

    A field linear in each is what bilinear interpolation gives back exactly between any four grid points,
    however unevenly the latitudes are spaced (a Gaussian grid's are).
    """
    with open(path, "wb") as f:
        for s in ("z", "t", "u", "v"):
            for p in LEVELS:
                h = eccodes.codes_grib_new_from_samples(sample)
                eccodes.codes_set(h, "dataDate", 20200222)
                eccodes.codes_set(h, "dataTime", 0)
                eccodes.codes_set(h, "typeOfLevel", "isobaricInhPa")
                eccodes.codes_set(h, "level", p)
                eccodes.codes_set(h, "shortName", s)
                eccodes.codes_set(h, "packingType", "grid_ieee")  # the values bit for bit
                eccodes.codes_set(h, "precision", 2)
                lat = np.asarray(eccodes.codes_get_array(h, "latitudes"), dtype=float)
                lon = np.asarray(eccodes.codes_get_array(h, "longitudes"), dtype=float)
                eccodes.codes_set_values(h, gaussian_field(s, p, lat, lon))
                eccodes.codes_write(h, f)
                eccodes.codes_release(h)
    return path


def gaussian_field(short: str, level: int, lat, lon):
    """A known field at level [hPa], linear in latitude and in longitude [deg, 0..360]."""
    height = 44330.8 * (1.0 - (level / 1013.25) ** 0.190263)
    return {
        "z": (height + 8.0 * (lat - 45.0)) * G0,
        "t": 288.15 - 0.0065 * height + 0.2 * (lat - 45.0),
        "u": 5.0 + height / 500.0 + 0.01 * lon,
        "v": -2.0 + 0.1 * lat,
    }[short]


def test_a_regular_gaussian_grid_is_read(tmp_path):
    # eccodes' N32 sample: 64 Gaussian latitudes, 128 longitudes, 2.8125° apart
    path = gaussian_grib(tmp_path / "gg.grib2", "regular_gg_pl_grib2")
    profile = read_profile(path, lat=45.3, lon=7.1, time="2020-02-22T00:00Z")
    np.testing.assert_allclose(profile.wind_north, [-2.0 + 0.1 * 45.3] * len(LEVELS), rtol=0, atol=1e-9)


def test_a_regular_gaussian_grids_latitudes_are_its_own(tmp_path):
    path = gaussian_grib(tmp_path / "gg.grib2", "regular_gg_pl_grib2")
    profile = read_profile(path, lat=45.3, lon=7.1, time="2020-02-22T00:00Z")
    # N32's Gaussian latitudes around 45.3 N (eccodes' own): not the 2.8125° of an even grid
    assert "horizontal: bilinear between latitudes 43.2542, 46.0447" in "\n".join(profile.notes)


@pytest.mark.parametrize(
    ("sample", "grid"), [("reduced_gg_pl_grib2", "reduced_gg"), ("rotated_ll_pl_grib2", "rotated_ll")]
)
def test_a_grid_that_is_not_read_is_refused_naming_it(tmp_path, sample, grid):
    # it was "holds no field on pressure levels: z, t, u, v", as if its fields were on no pressure level
    path = gaussian_grib(tmp_path / "other.grib2", sample)
    with pytest.raises(WeatherError) as caught:
        read_profile(path, lat=45.3, lon=7.1, time="2020-02-22T00:00Z")
    assert str(caught.value) == (
        f"weather: '{path}' has no wind (u and v on pressure levels); it holds z, t, u, v; 'z' is on a {grid} "
        "grid, which is not read: the reader takes regular latitude-longitude (regular_ll) and regular Gaussian "
        "(regular_gg) grids"
    )


def test_describe_refuses_a_reduced_gaussian_grid_in_one_line(tmp_path, capsys):
    from paratrooper.cli.main import main

    path = gaussian_grib(tmp_path / "rgg.grib2", "reduced_gg_pl_grib2")
    assert main(["weather", str(path)]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        f"paratrooper: error: weather: '{path}' holds no field on pressure levels: z, t, u, v; 'z' is on a "
        "reduced_gg grid, which is not read: the reader takes regular latitude-longitude (regular_ll) and regular "
        "Gaussian (regular_gg) grids"
    ]
