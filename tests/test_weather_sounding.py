"""University of Wyoming TEXT:LIST soundings: levels read as the rows say, by hand, and bad files as one line."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import WeatherError
from paratrooper.weather import describe, read_profile

SOUNDING = Path(__file__).parent / "data" / "wyoming-sounding.txt"
R0 = 6356766.0  # m, ICAO Earth radius of the geopotential height
KNOT = 1852.0 / 3600.0  # m/s
R_AIR = 287.05287  # J/(kg·K)


def profile(**kwargs):
    args = {"lat": 46.81, "lon": 6.94, "time": "2020-02-22T12:00Z", **kwargs}
    return read_profile(SOUNDING, **args)


def test_a_level_is_its_row():
    # the row " 850.0   1497   -1.9   -7.1     67   2.63    245     21  284.2  291.1  284.6"
    p = profile()
    i = p.pressure.index(85000.0)
    assert p.altitude[i] == pytest.approx(R0 * 1497.0 / (R0 - 1497.0), abs=1e-9)
    assert p.temperature[i] == pytest.approx(273.15 - 1.9, abs=1e-12)
    speed, source = 21 * KNOT, math.radians(245.0)  # from 245°: toward 65°, north-east
    assert p.wind_north[i] == pytest.approx(-speed * math.cos(source), abs=1e-12)
    assert p.wind_east[i] == pytest.approx(-speed * math.sin(source), abs=1e-12)
    w = 2.63e-3  # the mixing ratio, kg/kg; q = w/(1 + w), T_v = T(1 + 0.6078 q)
    virtual = (273.15 - 1.9) * (1.0 + 0.6078 * w / (1.0 + w))
    assert p.density[i] == pytest.approx(85000.0 / (R_AIR * virtual), rel=1e-5)


def test_levels_without_temperature_or_wind_are_dropped_and_said():
    p = profile()
    assert len(p.altitude) == 21  # 23 rows: 1000 hPa under the ground has a height only, 762 hPa no wind
    assert 100000.0 not in p.pressure
    assert 76200.0 not in p.pressure
    assert p.altitude[0] == pytest.approx(491.0, abs=0.1)  # the surface row first
    assert p.pressure[-1] == 30000.0
    assert "levels: 2 of 23 dropped, without a pressure, height, temperature or wind" in p.notes


def test_the_notes_say_how_far_the_station_and_its_time_are():
    p = profile(lat=46.5, lon=7.5, time="2020-02-22T13:30Z")
    note = next(n for n in p.notes if n.startswith("sounding:"))
    assert "station 06610 Payerne at 46.81, 6.94" in note
    assert "observed 2020-02-22T12:00:00Z, 1.5 h before the time asked" in note
    km = float(note.split(", ")[2].split(" km")[0])
    assert km == pytest.approx(54.9, abs=0.3)  # haversine on the mean radius: 54.96 km
    assert p.file_times == ("2020-02-22T12:00:00Z",)
    assert p.grid_spacing is None


@pytest.mark.parametrize(
    ("time", "said"),
    [("2020-02-22T10:00Z", "2.0 h after the time asked"), ("2020-02-22T12:00Z", "at the time asked")],
)
def test_the_note_says_whether_the_sounding_was_observed_before_or_after_the_time_asked(time, said):
    # it said '(-2.0 h from the time asked)' of a sounding observed 2 h after it
    note = next(n for n in profile(lat=46.5, lon=7.5, time=time).notes if n.startswith("sounding:"))
    assert f"observed 2020-02-22T12:00:00Z, {said}; used as it is" in note


def test_describe_a_sounding():
    info = describe(SOUNDING)
    assert info.format == "sounding"
    assert info.times == ("2020-02-22T12:00:00Z",)
    assert info.latitude == (46.81, 46.81)
    assert info.variables[:8] == ("PRES", "HGHT", "TEMP", "DWPT", "RELH", "MIXR", "DRCT", "SKNT")


def test_a_sounding_needs_no_weather_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)
    assert len(profile().altitude) == 21


def test_the_title_gives_the_time_without_the_station_block(tmp_path):
    text = SOUNDING.read_text()
    short = tmp_path / "short.txt"
    short.write_text(text.split("</PRE><H3>")[0] + "</PRE>\n")
    p = read_profile(short, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")
    assert p.file_times == ("2020-02-22T12:00:00Z",)
    np.testing.assert_array_equal(p.altitude, profile().altitude)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda t: t.replace("   TEMP   DWPT", "   TMPC   DWPT"), r"has no column TEMP: a sounding needs"),
        (
            lambda t: t.replace("  850.0   1497   -1.9", "  850.0   1497   -x.9"),
            r"line 17 of .*: '-x.9' is not a number",
        ),
        (
            lambda t: t.replace("Observation time: 200222/1200", "").replace("Observations at 12Z", "Observations"),
            r"gives no observation time",
        ),
    ],
)
def test_bad_soundings_are_one_line(tmp_path, change, message):
    bad = tmp_path / "bad.txt"
    bad.write_text(change(SOUNDING.read_text()))
    with pytest.raises(WeatherError, match=message) as caught:
        read_profile(bad, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")
    assert caught.value.parameter == "weather"
    assert "\n" not in str(caught.value)


def test_a_sounding_has_no_members():
    with pytest.raises(WeatherError, match=r"^member: .* is a sounding, it has no ensemble members$"):
        profile(member=0)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        # 200.5 °C (473.65 K) was read as air
        (
            lambda t: t.replace("  850.0   1497   -1.9", "  850.0   1497  200.5"),
            r"line 17 of '.*': 'TEMP' \(units '°C'\) is 473\.65 K at 850 hPa, outside the air's 100 to 350 K",
        ),
        (
            lambda t: t.replace("2.63    245     21", "2.63    400     21"),
            r"line 17 of '.*': DRCT is 400, it must be from 0 to 360 \[degrees\]",
        ),
        (
            lambda t: t.replace("2.63    245     21", "2.63    245    -21"),
            r"line 17 of '.*': SKNT is -21, it must be at least 0 \[knots\]",
        ),
        (
            lambda t: t.replace("  850.0   1497", "  850.0   1200"),
            r"line 17 of '.*': HGHT 1200 m is not above line 16's 1247 m: a sounding lists its levels from the lowest up",
        ),
        # a level at the height of the one below was dropped with a note: the layout's heights increase
        (
            lambda t: t.replace("  850.0   1497", "  850.0   1247"),
            r"line 17 of '.*': HGHT 1247 m is not above line 16's 1247 m",
        ),
        # 877 to 850 hPa 2 m thick: a height typed wrong, used as it was
        (
            lambda t: t.replace("  850.0   1497", "  850.0   1249"),
            r"line 17 of '.*': HGHT 1249 m is 2 m above line 16's, where 877 to 850 hPa at .* K are 2\d\d m thick",
        ),
        # heights in feet under a units row that says so: read as metres, 300 hPa at 30 km
        (
            lambda t: t.replace("    hPa     m      C", "    hPa    ft      C"),
            r"line 9 of '.*': HGHT is in 'ft'; a sounding's HGHT is read in 'm'",
        ),
    ],
)
def test_a_level_out_of_range_is_refused_naming_its_line(tmp_path, change, message):
    bad = tmp_path / "bad.txt"
    bad.write_text(change(SOUNDING.read_text()))
    with pytest.raises(WeatherError, match=rf"^weather: {message}") as caught:
        read_profile(bad, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        # 95 N gave "nan km from the point", and the sounding was used anywhere
        (
            lambda t: t.replace("Station latitude: 46.81", "Station latitude: 95.00"),
            r"line 38 of '.*': Station latitude '95\.00' must be a number from -90 to 90 \[deg\]$",
        ),
        (
            lambda t: t.replace("Station longitude: 6.94", "Station longitude: 400"),
            r"line 39 of '.*': Station longitude '400' must be a number from -180 to 360 \[deg\]$",
        ),
        (
            lambda t: t.replace("Station latitude: 46.81", "Station latitude: nan"),
            r"line 38 of '.*': Station latitude 'nan' must be a number from -90 to 90 \[deg\]$",
        ),
        # was "internal error: ValueError: Month out of range"
        (
            lambda t: t.replace("200222/1200", "209999/9999"),
            r"line 37 of '.*': Observation time '209999/9999' is not a time: month must be in 1\.\.12$",
        ),
        (
            lambda t: t.replace("200222/1200", "2002221200"),
            r"line 37 of '.*': Observation time '2002221200' is not YYMMDD/HHMM$",
        ),
        (
            lambda t: t.replace("200222/1200", "").replace("12Z 22 Feb", "12Z 30 Feb"),
            r"line 5 of '.*': the time '12Z 30 Feb 2020' is not a time: day is out of range for month$",
        ),
    ],
)
def test_a_station_position_or_time_that_is_none_is_refused_naming_its_line(tmp_path, change, message):
    bad = tmp_path / "bad.txt"
    bad.write_text(change(SOUNDING.read_text()))
    with pytest.raises(WeatherError, match=rf"^weather: {message}"):
        read_profile(bad, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")


def test_a_station_at_the_edge_of_the_longitudes_is_measured_from_the_point(tmp_path):
    # a station at 360 E (the top of the longitudes taken) is Greenwich, 0.5° west of the point at 0.5 E:
    # on WGS 84 that is N·cos(φ)·Δλ = 6388.8 km · cos 46.81° · 0.5° = 38.2 km
    edge = tmp_path / "edge.txt"
    edge.write_text(SOUNDING.read_text().replace("Station longitude: 6.94", "Station longitude: 360"))
    note = next(n for n in read_profile(edge, lat=46.81, lon=0.5, time="2020-02-22T12:00Z").notes if "km" in n)
    assert "at 46.81, 360, 38.2 km from the point" in note


def test_a_wind_from_the_north_written_360_is_read(tmp_path):
    north = tmp_path / "north.txt"
    north.write_text(SOUNDING.read_text().replace("2.63    245     21", "2.63    360     21"))
    p = read_profile(north, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")
    assert p.wind_north[p.pressure.index(85000.0)] == pytest.approx(-21 * KNOT, abs=1e-12)  # toward the south


def test_a_file_of_several_soundings_is_refused_naming_their_times(tmp_path):
    # the archive's page for a time range: the soundings one after another, the second at 00Z next day
    text = SOUNDING.read_text()
    second = text.replace("12Z 22 Feb 2020", "00Z 23 Feb 2020").replace("200222/1200", "200223/0000")
    second = second.replace("2.63    245     21", "2.63    065     50")
    both = tmp_path / "both.txt"
    both.write_text(text + second)
    expected = (
        f"weather: {str(both)!r} holds 2 soundings (2020-02-22T12:00:00Z, 2020-02-23T00:00:00Z): "
        "a sounding file holds one, save each of them in a file of its own"
    )
    with pytest.raises(WeatherError) as caught:
        read_profile(both, lat=46.81, lon=6.94, time="2020-02-23T00:00Z")
    assert str(caught.value) == expected
    with pytest.raises(WeatherError) as described:
        describe(both)
    assert str(described.value) == expected


def test_a_header_row_written_twice_is_still_one_sounding_with_a_bad_row(tmp_path):
    lines = SOUNDING.read_text().splitlines(keepends=True)
    twice = tmp_path / "twice.txt"
    twice.write_text("".join([*lines[:10], lines[7], *lines[10:]]))  # the header row again under itself
    with pytest.raises(WeatherError, match=r"^weather: line 11 of .*: 'PRES' is not a number$"):
        describe(twice)


def test_a_negative_mixing_ratio_is_dry_air(tmp_path):
    # -5 g/kg raised the level's density (a negative humidity): no air holds less than none
    wet = tmp_path / "wet.txt"
    wet.write_text(SOUNDING.read_text().replace("67   2.63    245", "67  -5.00    245"))
    dry = read_profile(wet, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")
    assert any("dry air at 1 levels without it" in n for n in dry.notes)
    i = int(np.argmin(np.abs(np.asarray(dry.pressure) - 85000.0)))
    # p/(R·T) of dry air, by hand: 85000 Pa at -1.9 °C
    assert dry.density[i] == pytest.approx(85000.0 / (287.05287 * (273.15 - 1.9)), rel=1e-9)


NOT_PATHS = pytest.mark.parametrize("path", [None, b"w.txt", 3], ids=["None", "bytes", "int"])
NO_FILE_NAME = r"^path: must be a file name \(a str or a path\), got "


@NOT_PATHS
def test_read_profile_refuses_a_path_that_is_no_file_name_naming_it(path):
    # measured before: pathlib's TypeError ("expected str, bytes or os.PathLike object, not NoneType"),
    # naming nothing; read_track and read_wind_table refuse the same by the same rule
    with pytest.raises(WeatherError, match=NO_FILE_NAME):
        read_profile(path, lat=46.81, lon=6.94, time="2020-02-22T12:00Z")


@NOT_PATHS
def test_a_weather_file_refuses_a_path_that_is_no_file_name_naming_it(path):
    from paratrooper.weather import WeatherFile

    with pytest.raises(WeatherError, match=NO_FILE_NAME):
        WeatherFile(path)


@NOT_PATHS
def test_describe_refuses_a_path_that_is_no_file_name_naming_it(path):
    with pytest.raises(WeatherError, match=NO_FILE_NAME):
        describe(path)


def test_a_soundings_observation_time_that_is_not_its_titles_is_refused_naming_both(tmp_path):
    # measured before: read as 00Z, its title's 12Z said nowhere: a time of 13:00Z then refused as 12 h late
    from paratrooper.errors import WeatherError
    from paratrooper.weather import read_profile

    text = (Path(__file__).parent / "data" / "wyoming-sounding.txt").read_text()
    assert "200222/1200" in text
    edited = tmp_path / "edited.txt"
    edited.write_text(text.replace("200222/1200", "200222/0000"))
    with pytest.raises(
        WeatherError, match=r"Observation time '200222/0000' is not the time of its title on line \d+, "
    ):
        read_profile(edited, lat=46.8, lon=6.9, time="2020-02-22T12:00Z")
