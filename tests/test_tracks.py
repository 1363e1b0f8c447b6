"""Reading GPS logs: FlySight 1, FlySight 2, plain CSV, their sensor logs, and bad files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import (
    GPS_EPOCH,
    SECONDS_PER_WEEK,
    format_flysight,
    geodetic_from_local,
    local_east_north,
    read_track,
    write_flysight,
)

REFERENCE = (56.18, 9.04)


def fixes(n: int = 50, start: str = "2022-06-23T15:16:47.000", north_speed: float = 10.0):
    """n fixes 0.2 s apart moving north-east (at `north_speed` north) and descending: utc and the columns of a log."""
    t = np.arange(n) * 0.2
    utc = np.datetime64(start) + np.round(t * 1000).astype("timedelta64[ms]")
    east, north = 5.0 * t, north_speed * t
    lat, lon = geodetic_from_local(east, north, REFERENCE)
    altitude = 4000.0 - 20.0 * t
    return {
        "utc": utc,
        "latitude": lat,
        "longitude": lon,
        "altitude": altitude,
        "vel_north": np.full(n, north_speed),
        "vel_east": np.full(n, 5.0),
        "vel_down": np.full(n, 20.0),
        "h_acc": np.full(n, 2.0),
        "v_acc": np.full(n, 3.0),
        "s_acc": np.full(n, 0.5),
        "satellites": np.full(n, 12),
    }


def write(tmp_path, text: str, name: str = "log.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("version", [1, 2])
def test_flysight_round_trip(tmp_path, version):
    f = fixes()
    path = write(tmp_path, format_flysight(**f, version=version))
    track = read_track(path)
    assert track.format == f"flysight{version}"
    assert track.size == 50
    assert_allclose(track.t, np.arange(50) * 0.2, atol=1e-9)
    assert_allclose(track.altitude, f["altitude"], atol=5e-4)
    assert_allclose(track.vel_down, 20.0)
    # positions come back to 1 cm (7 decimals of a degree) about the first fix
    assert_allclose(track.north, 10.0 * track.t, atol=0.02)
    assert_allclose(track.east, 5.0 * track.t, atol=0.02)
    assert track.utc_at(0.0) == "2022-06-23T15:16:47.000Z"
    assert track.notes == ()


def test_local_coordinates_agree_with_geographiclib():
    """East and north (the one local frame) against distances and azimuths on the ellipsoid (geographiclib)."""
    from geographiclib.geodesic import Geodesic

    lat = np.array([56.19, 56.17, 56.185])
    lon = np.array([9.05, 9.02, 9.04])
    east, north = local_east_north(lat, lon, REFERENCE)
    for i in range(lat.size):
        g = Geodesic.WGS84.Inverse(REFERENCE[0], REFERENCE[1], lat[i], lon[i])
        azimuth = math.radians(g["azi1"])
        # over 1.5 km the plane and the ellipsoid differ by s³/R² ≈ 1e-4 m
        assert_allclose([east[i], north[i]], [g["s12"] * math.sin(azimuth), g["s12"] * math.cos(azimuth)], atol=2e-3)


def test_geodetic_from_local_inverts_local_east_north():
    east, north = np.array([0.0, 1500.0, -800.0]), np.array([0.0, -300.0, 2500.0])
    lat, lon = geodetic_from_local(east, north, REFERENCE)
    e2, n2 = local_east_north(lat, lon, REFERENCE)
    assert_allclose(e2, east, atol=1e-6)
    assert_allclose(n2, north, atol=1e-6)


def test_flysight1_without_heading_columns(tmp_path):
    # 10 rows, the fewest a log may have (MIN_READABLE)
    text = (
        "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,gpsFix,numSV\n"
        ",(deg),(deg),(m),(m/s),(m/s),(m/s),(m),(m),(m/s),,\n"
        "2017-06-05T08:02:19.40Z,61.8849391,6.8325482,1001.463,-0.11,0.01,-0.31,3.4,6.5,0.50,3,7\n"
        "2017-06-05T08:02:19.60Z,61.8849425,6.8325602,1001.445,-0.10,-0.01,-0.23,2.5,3.3,0.72,3,7\n"
    ) + "".join(
        f"2017-06-05T08:02:{20 + i}.00Z,61.8849425,6.8325602,1001.445,-0.10,-0.01,-0.23,2.5,3.3,0.72,3,7\n"
        for i in range(8)
    )
    track = read_track(write(tmp_path, text))
    assert track.format == "flysight1"
    assert_allclose(track.t[:3], [0.0, 0.2, 0.6])
    assert_allclose(track.vel_down[:2], [-0.31, -0.23])


def test_plain_csv_in_seconds_with_altitude_only(tmp_path):
    text = "time,altitude\n0,1000\n1,990\n2,970\n3,940\n4,900\n5,850\n6,790\n7,720\n8,640\n9,550\n"
    track = read_track(write(tmp_path, text))
    assert track.format == "csv"
    assert not track.has_utc
    assert not track.has_horizontal
    assert track.utc_at(1.0) is None
    # centred differences of the altitude: (970 − 1000)/2 at t = 1, one-sided at the ends
    assert_allclose(track.vel_down, [10.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0, 90.0])
    assert [n.kind for n in track.notes] == ["derived"]


def test_plain_csv_with_time_zones(tmp_path):
    text = (
        "time,hMSL,lat,lon,velN,velE,velD\n"
        "2024-01-01T13:00:00+01:00,1000,50.0,3.0,0,0,5\n"
        "2024-01-01T12:00:01Z,995,50.0,3.0,0,0,5\n"
        "2024-01-01T12:00:02,990,50.0,3.0,0,0,5\n"
    ) + "".join(f"2024-01-01T12:00:0{i}Z,990,50.0,3.0,0,0,5\n" for i in range(3, 10))
    track = read_track(write(tmp_path, text))
    assert_allclose(track.t[:3], [0.0, 1.0, 2.0])
    assert track.utc_at(2.0) == "2024-01-01T12:00:02.000Z"


@pytest.mark.parametrize(
    ("n", "one", "many", "text"),
    [
        (1, "row", None, "1 row"),
        (2, "row", None, "2 rows"),
        (0, "row", None, "0 rows"),
        (3, "row goes", "rows go", "3 rows go"),
    ],
)
def test_a_count_is_worded_for_its_number(n, one, many, text):
    from paratrooper.validation import counted

    assert counted(n, one, many) == text


def test_two_rows_back_in_time_and_two_repeated_are_counted_in_the_plural(tmp_path):
    order = list(range(40))
    order[10], order[11] = 11, 10
    order[20], order[21] = 21, 20
    order.insert(30, 29)
    order.insert(35, 33)
    g = {k: np.asarray(v)[order] for k, v in fixes(40).items()}
    kinds = {n.kind: n for n in read_track(write(tmp_path, format_flysight(**g))).notes}
    # the file's lines: a header and a units row, then row k on line k + 3
    assert kinds["out_of_order"].message == "2 rows go back in time: dropped (first: line 14)"
    assert kinds["duplicate"].message == "2 rows repeat the time of the row before: dropped (first: line 33)"


def test_poor_fixes_duplicates_order_and_gaps_are_reported_not_interpolated(tmp_path):
    f = fixes(40)
    f["h_acc"][:3] = 120.0  # poor fixes at the start: t counts from the first good one
    f["satellites"][10] = 3
    order = list(range(40))
    order[20], order[21] = 21, 20  # one row back in time
    order.insert(30, 29)  # a duplicated time
    del order[34:37]  # a gap of 0.8 s
    g = {k: np.asarray(v)[order] for k, v in f.items()}
    track = read_track(write(tmp_path, format_flysight(**g)))
    kinds = {n.kind: n for n in track.notes}
    assert kinds["poor_fix"].rows == 4
    assert kinds["out_of_order"].rows == 1
    assert kinds["out_of_order"].message == "1 row goes back in time: dropped (first: line 24)"
    assert kinds["duplicate"].rows == 1
    assert kinds["duplicate"].message == "1 row repeats the time of the row before: dropped (first: line 33)"
    assert track.t[0] == 0.0
    assert track.utc_at(0.0) == "2022-06-23T15:16:47.600Z"
    np.testing.assert_array_less(0.0, np.diff(track.t))
    # the rows dropped leave gaps too (t from the first good fix, 0.6 s into the file)
    gaps = track.gaps
    assert_allclose(gaps, [(1.2, 1.6), (3.2, 3.6), (5.8, 6.6)], atol=1e-9)
    # nothing was filled in: no fix inside the gap
    assert not np.any((track.t > gaps[-1][0] + 1e-9) & (track.t < gaps[-1][1] - 1e-9))


def test_truncated_last_line_is_dropped_with_a_note(tmp_path):
    text = format_flysight(**fixes(11))
    text = text[: text.rstrip().rfind(",") - 3]  # the last line cut mid-way
    track = read_track(write(tmp_path, text))
    assert track.size == 10
    assert [n.kind for n in track.notes] == ["truncated"]


def sensor_lines(f, imu_delay: float = 0.0, imu=lambda i: "0,0,0,0,0,1") -> list[str]:
    """A SENSOR.CSV for the fixes `f` (:func:`fixes`): a $TIME line every 5 fixes, then an $IMU (its six
    readings `imu(i)`, `imu_delay` [s] after fix ``i``) and a $BARO line at each fix."""
    utc = f["utc"].astype("datetime64[ms]").astype(np.int64) / 1000.0
    offset = -1.7e9  # logger seconds minus UTC seconds
    lines = ["$FLYS,1", "$DATA"]
    for i in range(0, utc.size, 5):
        gps = utc[i] - GPS_EPOCH
        week = math.floor(gps / SECONDS_PER_WEEK)
        lines.append(f"$TIME,{utc[i] + offset:.3f},{gps - week * SECONDS_PER_WEEK:.3f},{week}")
    lines += [f"$IMU,{utc[i] + offset + imu_delay:.3f},{imu(i)},20" for i in range(utc.size)]
    lines += [f"$BARO,{utc[i] + offset:.3f},{60000 + i},20" for i in range(utc.size)]
    return lines


def test_sensor_log_is_put_on_the_track_clock(tmp_path):
    f = fixes(50)
    folder = tmp_path / "24-08-03"
    folder.mkdir()
    write_flysight(folder / "TRACK.CSV", format_flysight(**f, version=2))
    lines = sensor_lines(f, 0.05, lambda i: f"0,0,0,0.1,0.2,{0.5 + i / 100:.3f}")
    write(folder, "\n".join(lines) + "\n", "SENSOR.CSV")
    track = read_track(folder / "TRACK.CSV")
    s = track.sensor
    assert s is not None
    assert_allclose(s.imu_t, track.t + 0.05, atol=1e-6)
    assert_allclose(s.baro_t, track.t, atol=1e-6)
    assert_allclose(s.specific_force[10], math.sqrt(0.1**2 + 0.2**2 + 0.6**2))
    assert read_track(folder / "TRACK.CSV", sensor=False).sensor is None


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "is empty"),
        ("\n \n", "is empty"),
        ("\x89PNG\r\n\x1a\n", "is not a FlySight 1, FlySight 2 or plain CSV log"),
        ("a,b,c\n1,2,3\n", "is not a FlySight 1, FlySight 2 or plain CSV log"),
        ("time,hMSL\n", "has a header but no data rows"),
        ("time,hMSL\n0,100\n1,abc\n2,90\n", "line 3: hMSL 'abc' is not a finite number"),
        ("time,hMSL\n0,100\n1,nan\n", "line 3: hMSL 'nan' is not a finite number"),
        ("time,hMSL\n0,100\n1\n2,90\n", "line 3 has 1 cells, the header names 2"),
        ("time,hMSL\n0,100\nnoon,90\n", "line 3: time 'noon' is not a number of seconds"),
        ("time,hMSL\n2024-01-01T12:00:00Z,100\nyesterday,90\n", "line 3: time 'yesterday' is not an ISO 8601 time"),
        ("$FLYS,1\n$VAR,FIRMWARE_VER,x\n$DATA\n", "has no \\$GNSS fixes"),
        ("$FLYS,1\n$DATA\n$IMU,1.0,0,0,0,0,0,1,20\n", "looks like a SENSOR.CSV"),
        (
            "time,hMSL,gpsFix,numSV\n2024-01-01T12:00:00Z,100,0,0\n2024-01-01T12:00:01Z,100,2,3\n",
            "has no valid fix \\(2 rows: 2 not a 3D fix; 2 fewer than 4 satellites\\)",
        ),
    ],
)
def test_bad_logs_raise_one_clear_error(tmp_path, text, match):
    with pytest.raises(ParameterError, match=match) as info:
        read_track(write(tmp_path, text))
    assert info.value.parameter == "log"
    assert "\n" not in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        read_track(tmp_path / "none.csv")


def test_a_sensor_log_given_by_its_path_with_nothing_readable_is_refused(tmp_path):
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**fixes(10), version=2))
    path = write(tmp_path, "$FLYS,1\n$DATA\n$TIME,1.0,2.0,3\n$IMU,1.0,0,0,0,x,0,1,20\n", "S.CSV")
    with pytest.raises(ParameterError, match="no \\$BARO or \\$IMU line can be read") as info:
        read_track(tmp_path / "TRACK.CSV", sensor=path)
    assert info.value.parameter == "sensor"


def test_a_sensor_log_whose_clock_misses_the_track_is_not_used_and_said_so(tmp_path):
    # its $TIME an hour off: its samples all fell outside the track, and its peak vanished without a word
    f = fixes(50)
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**f, version=2))
    lines = []
    for line in sensor_lines(f):
        tag, *cells = line.split(",")
        if tag == "$TIME":  # the same logger second an hour later in GPS time
            cells[1] = f"{float(cells[1]) + 3600.0:.3f}"
        lines.append(",".join([tag, *cells]))
    write(tmp_path, "\n".join(lines) + "\n", "SENSOR.CSV")
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is None
    (note,) = [n for n in track.notes if n.kind == "sensor"]
    assert note.message.endswith("its $TIME lines do not match the track, and it is not used")


def test_sensor_log_without_gps_time_is_not_used(tmp_path):
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**fixes(10), version=2))
    write(tmp_path, "$FLYS,1\n$DATA\n$IMU,1.0,0,0,0,0,0,1,20\n", "SENSOR.CSV")
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is None
    assert [n.kind for n in track.notes] == ["sensor"]


# -- bad rows: dropped and counted, never a refusal of the whole log ----------------------------------


def lines_of(version=1, n=50):
    text = format_flysight(**fixes(n), version=version)
    return text.splitlines()


def body_start(lines):
    return next(i for i, line in enumerate(lines) if line.startswith("$GNSS") or line[:2] == "20")


def strict_read(path):
    """Read with every warning an error: no numpy overflow or invalid-value warnings."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return read_track(path)


def test_flysight2_negative_milliseconds_are_dropped(tmp_path):
    """FlySight 2 firmware writes some times as 10:46:51.-001Z: such a row is dropped and counted."""
    lines = lines_of(2)
    first = body_start(lines)
    for k in (first + 10, first + 30):
        cells = lines[k].split(",")
        cells[1] = cells[1][:20] + "-001Z"
        lines[k] = ",".join(cells)
    assert ".-001Z" in lines[first + 10]
    track = strict_read(write(tmp_path, "\n".join(lines) + "\n", "TRACK.CSV"))
    assert track.size == 48
    notes = [n for n in track.notes if n.kind == "malformed"]
    assert [n.rows for n in notes] == [2]
    assert "time" in notes[0].message
    assert f"line {first + 11}" in notes[0].message


@pytest.mark.parametrize(
    ("column", "value", "kind"),
    [
        (6, "", "malformed"),
        (6, "NaN", "malformed"),
        (3, "nan", "malformed"),
        (6, "1e308", "impossible"),
        (6, "-620.0", "impossible"),
        (3, "1e6", "impossible"),
        (1, "91.0", "impossible"),
        (7, "-2.0", "impossible"),
    ],
)
def test_unreadable_or_impossible_cells_drop_their_row(tmp_path, column, value, kind):
    lines = lines_of(1)
    first = body_start(lines)
    cells = lines[first + 20].split(",")
    cells[column] = value
    lines[first + 20] = ",".join(cells)
    track = strict_read(write(tmp_path, "\n".join(lines) + "\n"))
    assert track.size == 49
    assert [n.kind for n in track.notes if n.kind in ("malformed", "impossible")] == [kind]
    # the row's absence is a gap, not a fix made up
    assert track.gaps == ((3.8, 4.2),)
    assert np.isfinite(track.vel_down).all(), track.t[~np.isfinite(track.vel_down)]
    assert np.max(np.abs(track.vel_down)) < 500.0


def test_a_speed_no_logger_records_is_dropped(tmp_path):
    """Each component under 500 m/s, the speed over it (u-blox receivers stop at 500 m/s)."""
    lines = lines_of(1)
    first = body_start(lines)
    cells = lines[first + 5].split(",")
    cells[4], cells[5], cells[6] = "400.0", "300.0", "20.0"
    lines[first + 5] = ",".join(cells)
    track = strict_read(write(tmp_path, "\n".join(lines) + "\n"))
    assert track.size == 49
    assert "speed of 500 m/s" in next(n.message for n in track.notes if n.kind == "impossible")


@pytest.mark.parametrize("version", [1, 2])
def test_truncated_and_garbled_lines_inside_a_log_are_dropped(tmp_path, version):
    lines = lines_of(version)
    first = body_start(lines)
    lines[first + 12] = lines[first + 12][:25]  # cut mid-way, as a logger switched off and on
    lines[first + 13] = lines[first + 13][:40] + lines[first + 14]  # two lines run together
    track = strict_read(write(tmp_path, "\n".join(lines) + "\n", "TRACK.CSV" if version == 2 else "log.csv"))
    assert track.size == 48
    assert sum(n.rows for n in track.notes if n.kind == "malformed") == 2


def test_a_flysight2_line_without_its_tag_is_dropped(tmp_path):
    lines = lines_of(2)
    first = body_start(lines)
    lines[first + 3] = lines[first + 3][6:]
    track = strict_read(write(tmp_path, "\n".join(lines) + "\n", "TRACK.CSV"))
    assert track.size == 49
    assert [n.rows for n in track.notes if n.kind == "malformed"] == [1]


def with_bad_times(lines, count):
    """The FlySight 1 `lines` with the times of their first `count` data rows malformed as FlySight 2 writes them."""
    first = body_start(lines)
    for k in range(first, first + count):
        cells = lines[k].split(",")
        cells[0] = "2022-06-23T15:16:47.-001Z"
        lines[k] = ",".join(cells)
    return lines


def test_a_log_with_too_little_left_is_refused_saying_how_much_was_read_and_why(tmp_path):
    lines = with_bad_times(lines_of(1, 15), 8)
    first = body_start(lines)
    lines[first + 8] = lines[first + 8][:20]
    with pytest.raises(ParameterError) as info:
        read_track(write(tmp_path, "\n".join(lines) + "\n"))
    message = str(info.value)
    assert info.value.parameter == "log"
    assert "only 6 of 15 data rows can be read" in message
    assert "8 rows with a time that cannot be read" in message
    assert "1 row with the wrong number of cells" in message
    assert "\n" not in message


# -- GPX and Skyderby's CSV ----------------------------------------------------------------------------


def gpx_text(f, drop_time=(), offset_hours=0):
    """A GPX file of the fixes `f`, written with gpxpy; the points in `drop_time` have no time."""
    import datetime

    import gpxpy.gpx

    gpx = gpxpy.gpx.GPX()
    track = gpxpy.gpx.GPXTrack()
    segment = gpxpy.gpx.GPXTrackSegment()
    gpx.tracks.append(track)
    track.segments.append(segment)
    zone = datetime.timezone(datetime.timedelta(hours=offset_hours))
    for i, stamp in enumerate(f["utc"].astype("datetime64[ms]").astype(datetime.datetime)):
        when = None if i in drop_time else (stamp + datetime.timedelta(hours=offset_hours)).replace(tzinfo=zone)
        segment.points.append(
            gpxpy.gpx.GPXTrackPoint(float(f["latitude"][i]), float(f["longitude"][i]), float(f["altitude"][i]), when)
        )
    return gpx.to_xml()


@pytest.mark.parametrize("offset_hours", [0, 2])
def test_gpx_track_is_read_with_velocities_from_positions(tmp_path, offset_hours):
    f = fixes()
    track = read_track(write(tmp_path, gpx_text(f, offset_hours=offset_hours), "log.gpx"))
    assert track.format == "gpx"
    assert track.size == 50
    assert track.utc_at(0.0) == "2022-06-23T15:16:47.000Z"
    # the motion is uniform: centred (and one-sided) differences give its velocity exactly, to the
    # positions' rounding (GPX keeps the coordinates as written, 1e-7 degrees and better)
    assert_allclose(track.vel_down, 20.0, atol=1e-3)
    assert_allclose(track.vel_north, 10.0, atol=0.02)
    assert_allclose(track.vel_east, 5.0, atol=0.02)
    assert sorted(n.kind for n in track.notes) == ["derived", "derived"]


def test_gpx_points_without_a_time_are_dropped_and_counted(tmp_path):
    track = read_track(write(tmp_path, gpx_text(fixes(), drop_time=(5, 6)), "log.gpx"))
    assert track.size == 48
    assert [n.rows for n in track.notes if n.kind == "malformed"] == [2]


def test_gpx_without_points_is_refused(tmp_path):
    text = '<?xml version="1.0"?>\n<gpx version="1.1" creator="x" xmlns="http://www.topografix.com/GPX/1/1"></gpx>\n'
    with pytest.raises(ParameterError, match="has no GPX track points") as info:
        read_track(write(tmp_path, text, "log.gpx"))
    assert info.value.parameter == "log"


def test_skyderby_csv_speeds_are_in_km_per_h(tmp_path):
    """Skyderby's export: time, hMSL and the horizontal and vertical (down) speeds in km/h, no direction."""
    rows = [f"2015-08-26T07:41:{32 + i}.00Z,{3000 - 20 * i:.2f},{144.0:.2f},{72.0:.2f}" for i in range(12)]
    track = strict_read(write(tmp_path, "time,hMSL,h_speed,v_speed\n" + "\n".join(rows) + "\n"))
    assert track.format == "skyderby"
    assert_allclose(track.vel_down, 20.0)
    assert_allclose(track.horizontal_speed, 40.0)
    assert_allclose(track.speed, np.hypot(40.0, 20.0))
    assert not track.has_horizontal


def test_sensor_pressure_altitude_is_the_icao_one(tmp_path):
    """Against the ICAO table (Doc 7488/3): the pressures at 0, 1, 3, 4 and 6 km geopotential, as geometric altitudes."""
    f = fixes(10)
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**f, version=2))
    utc = f["utc"].astype("datetime64[ms]").astype(np.int64) / 1000.0
    gps = utc[0] - GPS_EPOCH
    week = math.floor(gps / SECONDS_PER_WEEK)
    pressures = np.array([101325.0, 89874.6, 70108.5, 61640.2, 47181.0])
    lines = ["$FLYS,1", "$DATA", f"$TIME,{utc[0]:.3f},{gps - week * SECONDS_PER_WEEK:.3f},{week}"]
    lines += [f"$BARO,{utc[0] + i:.3f},{p:.1f},20" for i, p in enumerate(pressures)]
    write(tmp_path, "\n".join(lines) + "\n", "SENSOR.CSV")
    sensor = read_track(tmp_path / "TRACK.CSV").sensor
    # geometric h = r₀·H/(r₀ − H), r₀ = 6356766 m (Doc 7488/3, eq. 8): 1000.157 m for 1000 m geopotential, and
    # 5.7 m above it at 6 km, the GPS altitude's kind of height
    geopotential = np.array([0.0, 1000.0, 3000.0, 4000.0, 6000.0])
    expected = 6356766.0 * geopotential / (6356766.0 - geopotential)
    # the table's pressures are rounded to 0.1 Pa: 0.05 Pa is 0.005 m of altitude at 1 km (dh/dp = −R·T/(g₀·p))
    assert_allclose(sensor.pressure_altitude, expected, rtol=0.0, atol=0.01)


def test_positions_of_a_part_are_those_of_the_whole_however_they_were_computed():
    # east and north are computed when first read: a part computed on its own and a part cut from
    # the computed whole hold the same numbers, to the bit
    log = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"
    lazy = read_track(log).between(20.0, 60.0)
    whole = read_track(log)
    keep = (whole.t >= 20.0) & (whole.t <= 60.0)
    cut = whole.between(20.0, 60.0)
    assert np.array_equal(lazy.east, whole.east[keep])
    assert np.array_equal(lazy.north, whole.north[keep])
    assert np.array_equal(cut.east, whole.east[keep])
    assert np.array_equal(cut.north, whole.north[keep])


def test_a_refusal_counts_a_truncated_last_line_with_the_other_rows(tmp_path):
    """12 data rows: 8 with unreadable times, a short last line; 3 read, 12 in all, 9 dropped and why."""
    lines = with_bad_times(lines_of(1, 12), 8)
    lines[-1] = lines[-1][:20]
    with pytest.raises(ParameterError) as info:
        read_track(write(tmp_path, "\n".join(lines) + "\n"))
    message = str(info.value)
    assert "only 3 of 12 data rows can be read" in message
    assert "9 dropped: 8 rows with a time that cannot be read" in message
    assert message.endswith("; the last line truncated")


@pytest.mark.parametrize(
    ("limits", "said"),
    [
        ({"min_satellites": 30}, "fewer than 30 satellites"),
        ({"max_h_acc": 1.0, "max_s_acc": 0.01}, "hAcc over 1 m or sAcc over 0.01 m/s"),
    ],
)
def test_a_quality_limit_the_log_does_not_record_is_said_not_applied(tmp_path, limits, said):
    path = tmp_path / "alt.csv"
    path.write_text("time,altitude\n0,1000\n1,990\n2,970\n3,940\n4,900\n5,850\n6,790\n7,720\n8,640\n9,550\n")
    track = read_track(path, **limits)
    notes = [n.message for n in track.notes if n.kind == "ignored"]
    assert notes == [f"no fix is dropped for {said}: the log does not record it"]


def test_the_default_limits_on_a_log_without_accuracies_are_not_said(tmp_path):
    path = tmp_path / "alt.csv"
    path.write_text("time,altitude\n0,1000\n1,990\n2,970\n3,940\n4,900\n5,850\n6,790\n7,720\n8,640\n9,550\n")
    assert [n for n in read_track(path).notes if n.kind == "ignored"] == []


# -- a sensor log given by its path beside a log of any format, and the log's path -------------------


def log_without_sensor(tmp_path, fmt: str, f=None):
    """A log of the fixes `f` (:func:`fixes`) that no sensor log comes with: FlySight 1, GPX or plain CSV."""
    f = fixes(50) if f is None else f
    if fmt == "flysight1":
        return write(tmp_path, format_flysight(**f, version=1), "J3.CSV")
    if fmt == "gpx":
        return write(tmp_path, gpx_text(f), "log.gpx")
    # a plain CSV in seconds: no UTC time to put a sensor log's clock on
    rows = "".join(f"{0.2 * i:.1f},{a:.2f}\n" for i, a in enumerate(f["altitude"]))
    return write(tmp_path, "time,hMSL\n" + rows, "alt.csv")


@pytest.mark.parametrize("fmt", ["flysight1", "gpx", "csv"])
def test_a_missing_sensor_log_given_by_its_path_is_refused_whatever_the_logs_format(tmp_path, fmt):
    # measured before: a FlySight 1 log (a GPX, a plain CSV) read with sensor="nope.csv" gave no error, no
    # sensor log and no note; a FlySight 2 track refused it
    with pytest.raises(ParameterError, match=r"^sensor: file '.*nope\.csv' does not exist$"):
        read_track(log_without_sensor(tmp_path, fmt), sensor=tmp_path / "nope.csv")


def test_a_sensor_log_given_by_its_path_beside_a_flysight1_log_is_read_onto_its_clock(tmp_path):
    # measured before: the SENSOR.CSV was not read (track.sensor None, no note)
    f = fixes(50)
    sensor = write(tmp_path, "\n".join(sensor_lines(f, 0.05)) + "\n", "SENSOR.CSV")
    track = read_track(log_without_sensor(tmp_path, "flysight1", f), sensor=sensor)
    assert track.sensor is not None
    assert_allclose(track.sensor.imu_t, track.t + 0.05, atol=1e-6)


def test_a_sensor_log_given_by_its_path_beside_a_log_in_seconds_is_not_used_and_said_so(tmp_path):
    # measured before: no note (the file was never read); a log without UTC times cannot be paired with it
    f = fixes(50)
    sensor = write(tmp_path, "\n".join(sensor_lines(f)) + "\n", "SENSOR.CSV")
    track = read_track(log_without_sensor(tmp_path, "csv", f), sensor=sensor)
    assert track.sensor is None
    assert [n.message for n in track.notes if n.kind == "sensor"] == [
        "the track has no UTC times: the sensor log is not used"
    ]


@pytest.mark.parametrize(("path", "kind"), [(b"log.csv", "bytes"), (None, "NoneType"), (1, "int")])
def test_a_log_path_that_is_not_a_file_name_is_refused_naming_it(path, kind):
    # measured before: pathlib's "TypeError: argument should be a str or an os.PathLike object ..., not 'bytes'"
    with pytest.raises(ParameterError, match=f"^path: must be a file name \\(a str or a path\\), got {kind}$"):
        read_track(path)


def test_a_log_with_quoted_cells_reads_as_the_same_log_without_them(tmp_path):
    # RFC 4180: a spreadsheet's export or pandas' QUOTE_NONNUMERIC puts cells in double quotes; the header
    # '"time","lat",...' was refused as naming no columns
    text = format_flysight(**fixes(60))
    quoted = "\n".join(",".join(f'"{cell}"' for cell in line.split(",")) for line in text.splitlines()) + "\n"
    plain = read_track(write(tmp_path, text, "plain.csv"))
    track = read_track(write(tmp_path, quoted, "quoted.csv"))
    assert track.format == plain.format
    for name in ("t", "latitude", "longitude", "altitude", "vel_north", "vel_east", "vel_down"):
        np.testing.assert_array_equal(getattr(track, name), getattr(plain, name), err_msg=name)
    assert track.utc_at(0.0) == plain.utc_at(0.0)


def test_a_gpx_that_opens_with_a_comment_is_read_as_gpx(tmp_path):
    # measured before: "is not a FlySight 1, FlySight 2 or plain CSV log" (well-formed XML; gpxpy reads it)
    points = "".join(
        f'<trkpt lat="{45.0 + 1e-5 * i:.6f}" lon="7.000000"><ele>{4000.0 - 20.0 * i}</ele>'
        f"<time>2022-06-23T15:16:{47 + i // 5:02d}.{2 * (i % 5)}00Z</time></trkpt>\n"
        for i in range(30)
    )
    body = '<gpx version="1.1" creator="test"><trk><trkseg>\n' + points + "</trkseg></trk></gpx>\n"
    plain = read_track(write(tmp_path, '<?xml version="1.0"?>\n' + body, "plain.gpx"))
    commented = read_track(write(tmp_path, "<!-- exported by another tool -->\n" + body, "commented.gpx"))
    assert commented.format == plain.format == "gpx"
    np.testing.assert_array_equal(commented.altitude, plain.altitude)
