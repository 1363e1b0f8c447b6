"""Logs whose records a logger cannot have written as read: an IMU value beyond its range, a record type
declared twice, a column named twice, a clock set back."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.phases import find_jumps
from paratrooper.logs.tracks import format_flysight, read_track, write_flysight
from tests.test_log_edges import BASE, base_parts, sensor_track, shifted, written
from tests.test_tracks import fixes, sensor_lines

#: Lines of sensor_lines(fixes(50)) before its first $IMU line: $FLYS, $DATA and ten $TIME lines.
SENSOR_HEAD = 12
#: The $IMU line of fix 20 in sensor_lines(fixes(50)).
IMU_LINE_20 = SENSOR_HEAD + 20 + 1


def imu_with(i_bad: int, bad: str, good: str = "0,0,0,0,0,1") -> str:
    """A SENSOR.CSV for fixes(50) whose $IMU line of fix `i_bad` has the readings `bad` (wx,wy,wz,ax,ay,az)."""
    return "\n".join(sensor_lines(fixes(50), imu=lambda i: bad if i == i_bad else good)) + "\n"


# -- an $IMU value beyond the LSM6DSO's widest full scale: dropped and counted --------------------------

BEYOND = [("0,0,0,0,0,500", "az 500 g is beyond ±16 g"), ("2500,0,0,0,0,1", "wx 2500 deg/s is beyond ±2000 deg/s")]


@pytest.mark.parametrize(("bad", "said"), BEYOND)
def test_an_imu_line_beyond_the_sensors_range_is_dropped(tmp_path, bad, said):
    track = read_track(sensor_track(tmp_path, imu_with(20, bad)))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 49


@pytest.mark.parametrize(("bad", "said"), BEYOND)
def test_an_imu_line_beyond_the_sensors_range_is_counted_naming_its_line(tmp_path, bad, said):
    track = read_track(sensor_track(tmp_path, imu_with(20, bad)))
    (note,) = [n for n in track.notes if n.kind == "impossible"]
    assert note.message.endswith(f"(first: line {IMU_LINE_20}: $IMU {said})")


def test_imu_lines_beyond_the_sensors_range_are_counted_together(tmp_path):
    lines = sensor_lines(fixes(50), imu=lambda i: "0,0,0,0,-40,1" if i in (20, 30) else "0,0,0,0,0,1")
    track = read_track(sensor_track(tmp_path, "\n".join(lines) + "\n"))
    assert [n.rows for n in track.notes if n.kind == "impossible"] == [2]


def test_imu_values_at_the_sensors_full_scale_are_kept(tmp_path):
    # the largest the firmware writes: 16 g and 2000 deg/s (a reading of -32768 with its axis's sign turned)
    track = read_track(sensor_track(tmp_path, imu_with(20, "-2000,2000,0,16,-16,1")))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 50


# -- $COL lines: one per record type; another record type's is accepted, the same one's again must agree ---

GNSS_COLUMNS = "$COL,GNSS,time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,numSV"


def track_lines(extra: list[str], after: int = 3) -> list[str]:
    """A FlySight 2 TRACK.CSV of fixes(50) with the `extra` lines after its first `after` lines ($COL is line 3)."""
    lines = format_flysight(**fixes(50), version=2).splitlines()
    return lines[:after] + extra + lines[after:]


def track_file(folder: Path, lines: list[str]) -> Path:
    path = folder / "TRACK.CSV"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_track_with_the_col_line_of_another_record_type_is_read(tmp_path):
    lines = [*track_lines(["$COL,EVNT,time,description", "$UNIT,EVNT,s,"]), "$EVNT,1.0,button"]
    track = read_track(track_file(tmp_path, lines), sensor=False)
    assert track.size == 50


def test_a_track_with_the_col_line_of_another_record_type_notes_its_records_ignored(tmp_path):
    lines = [*track_lines(["$COL,EVNT,time,description", "$UNIT,EVNT,s,"]), "$EVNT,1.0,button"]
    track = read_track(track_file(tmp_path, lines), sensor=False)
    assert [n.message for n in track.notes] == ["lines of other kinds ignored: 1 $EVNT"]


def test_a_track_declaring_its_gnss_columns_twice_alike_is_read(tmp_path):
    # a header written twice (two recordings joined) says nothing new
    track = read_track(track_file(tmp_path, track_lines([GNSS_COLUMNS], after=4)), sensor=False)
    assert track.size == 50


def test_a_track_declaring_its_gnss_columns_twice_differently_is_refused_naming_both_lines(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(track_file(tmp_path, track_lines(["$COL,GNSS,time,lat,lon,hMSL"], after=4)), sensor=False)
    assert "lines 3 and 5 declare the columns of its $GNSS records differently" in str(info.value)


def test_a_track_declaring_its_gnss_columns_twice_differently_is_one_line_about_the_log(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(track_file(tmp_path, track_lines(["$COL,GNSS,time,lat,lon,hMSL"], after=4)), sensor=False)
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)


#: The firmware's $COL lines of a SENSOR.CSV (flysight/flysight-2-firmware, FlySight/log.c), six record types.
SENSOR_COLUMNS = [
    "$COL,BARO,time,pressure,temperature",
    "$COL,HUM,time,humidity,temperature",
    "$COL,MAG,time,x,y,z,temperature",
    "$COL,IMU,time,wx,wy,wz,ax,ay,az,temperature",
    "$COL,TIME,time,tow,week",
    "$COL,VBAT,time,voltage",
]


def sensor_with(columns: list[str], imu=lambda i: "0,0,0,0,0,1") -> str:
    """A SENSOR.CSV for fixes(50) with these $COL lines after its $FLYS line."""
    lines = sensor_lines(fixes(50), imu=imu)
    return "\n".join(lines[:1] + columns + lines[1:]) + "\n"


def test_a_sensor_log_with_the_firmwares_six_col_lines_is_read(tmp_path):
    track = read_track(sensor_track(tmp_path, sensor_with(SENSOR_COLUMNS)))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 50


def test_a_sensor_logs_imu_records_are_read_by_their_col_line(tmp_path):
    # accelerations first, then rates: fix 10 has ax, ay, az = 0.1, 0.2, 0.6 g and rates of 300 deg/s
    columns = ["$COL,IMU,time,ax,ay,az,wx,wy,wz,temperature"]
    text = sensor_with(columns, imu=lambda i: "0.1,0.2,0.6,300,300,300" if i == 10 else "0,0,1,0,0,0")
    track = read_track(sensor_track(tmp_path, text))
    assert track.sensor is not None
    np.testing.assert_allclose(track.sensor.acceleration[10], [0.1, 0.2, 0.6])


def test_a_sensor_log_declaring_its_imu_columns_twice_differently_is_not_used_and_said_so(tmp_path):
    columns = [*SENSOR_COLUMNS, "$COL,IMU,time,ax,ay,az,wx,wy,wz,temperature"]
    track = read_track(sensor_track(tmp_path, sensor_with(columns)))
    (note,) = [n.message for n in track.notes if n.kind == "sensor"]
    assert "lines 5 and 8 declare the columns of its $IMU records differently" in note


def test_a_sensor_log_whose_imu_col_line_lacks_a_column_is_refused_given_by_its_path(tmp_path):
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**fixes(50), version=2))
    sensor = tmp_path / "S.CSV"
    sensor.write_text(sensor_with(["$COL,IMU,time,wx,wy,wz,ax,ay,temperature"]), encoding="utf-8")
    with pytest.raises(ParameterError, match="its \\$COL,IMU line \\(line 2\\) names no 'az' column") as info:
        read_track(tmp_path / "TRACK.CSV", sensor=sensor)
    assert info.value.parameter == "sensor"


# -- a column named twice in a header: refused, naming it and both its places -------------------------------


def test_a_flysight1_header_naming_a_column_twice_is_refused_naming_both_places(tmp_path):
    (header, units), rows = base_parts()
    twice = header.replace("hMSL,velN,velE,velD,hAcc", "hMSL,velN,velE,velD,hMSL")
    path = tmp_path / "log.CSV"
    path.write_text("\n".join([twice, units, *rows]) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        read_track(path)
    assert str(info.value) == (
        f"log: {str(path)!r}: its header (line 1) names the column 'hMSL' twice, as columns 4 and 8: "
        "each column must be named once"
    )


def test_a_skyderby_header_naming_a_column_twice_is_refused(tmp_path):
    rows = [f"2015-08-26T07:41:{32 + i}.00Z,{3000 - 20 * i:.2f},144.00,72.00,72.00" for i in range(12)]
    path = tmp_path / "log.csv"
    path.write_text("time,hMSL,h_speed,v_speed,v_speed\n" + "\n".join(rows) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="names the column 'v_speed' twice, as columns 4 and 5"):
        read_track(path)


def test_a_header_naming_a_column_twice_in_other_cases_is_refused(tmp_path):
    # the reader matches names in any case: HMSL and hMSL are one column to it
    rows = [f"{i},{3000 - 20 * i}" for i in range(12)]
    path = tmp_path / "log.csv"
    path.write_text("time,hMSL,HMSL\n" + "\n".join(f"{r},0" for r in rows) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="names the column 'HMSL' twice, as columns 2 and 3"):
        read_track(path)


def test_a_header_with_two_unnamed_columns_is_read(tmp_path):
    # an unnamed column is not read: two of them (trailing commas) name nothing twice
    rows = [f"{i},{3000 - 20 * i},," for i in range(12)]
    path = tmp_path / "log.csv"
    path.write_text("time,hMSL,,\n" + "\n".join(rows) + "\n", encoding="utf-8")
    assert read_track(path).size == 12


def test_a_flysight2_col_line_naming_a_column_twice_is_refused_naming_both_places(tmp_path):
    lines = [line.replace("velD,hAcc", "velD,hMSL") for line in track_lines([])]
    with pytest.raises(ParameterError, match="its \\$COL,GNSS line \\(line 3\\) names the column 'hMSL' twice, as "):
        read_track(track_file(tmp_path, lines), sensor=False)


def test_a_flysight2_col_line_naming_a_column_twice_names_its_places_among_the_records_cells(tmp_path):
    # time is the first cell of a $GNSS record: hMSL is its 4th, hAcc (renamed) its 8th
    lines = [line.replace("velD,hAcc", "velD,hMSL") for line in track_lines([])]
    with pytest.raises(ParameterError, match="as columns 4 and 8"):
        read_track(track_file(tmp_path, lines), sensor=False)


# -- the clock going back: a repeated fix is dropped alone; the clock set back is taken out or refused ------


def test_a_fix_repeated_from_a_minute_before_is_dropped_alone(tmp_path):
    _, rows = base_parts()
    whole = read_track(BASE)
    track = read_track(written(tmp_path, [*rows[:400], rows[100], *rows[400:]]))
    assert track.size == whole.size


def test_a_fix_repeated_from_a_minute_before_is_noted(tmp_path):
    _, rows = base_parts()
    track = read_track(written(tmp_path, [*rows[:400], rows[100], *rows[400:]]))
    assert [n.message for n in track.notes if n.kind == "out_of_order"] == ["1 row goes back in time: dropped"]


@pytest.mark.parametrize("seconds", [-30, -3600])
def test_a_clock_set_back_in_flight_keeps_every_fix(tmp_path, seconds):
    whole = read_track(BASE)
    assert read_track(shifted(tmp_path, seconds)).size == whole.size


@pytest.mark.parametrize("seconds", [-30, -3600])
def test_a_clock_set_back_in_flight_is_noted(tmp_path, seconds):
    track = read_track(shifted(tmp_path, seconds))
    (note,) = [n for n in track.notes if n.kind == "clock"]
    # BASE's data rows 399 and 400 (lines 402 and 403) are 0.2 s apart: stamped `seconds` earlier, the second is
    # -seconds - 0.2 s before the first; row 399 is 79.8 s after BASE's first valid fix
    assert note.message.startswith(f"the clock goes back by {-seconds - 0.2:.1f} s at line 403, after t = 79.8 s")


@pytest.mark.parametrize("seconds", [-30, -3600])
def test_a_clock_set_back_in_flight_is_not_counted_in_the_free_fall(tmp_path, seconds):
    whole = find_jumps(read_track(BASE))[0]
    (jump,) = find_jumps(read_track(shifted(tmp_path, seconds)))
    # as a forward jump: 3.9 m lost across it at 19 m/s, the 0.2 s between the fixes
    assert jump.freefall_time == pytest.approx(whole.freefall_time, abs=0.01)


def test_a_clock_set_back_on_the_ground_is_refused_naming_its_line(tmp_path):
    # after the landing (BASE's data row 850 on, lines 853 on): nothing says how much time passed
    with pytest.raises(ParameterError) as info:
        read_track(shifted(tmp_path, -3600, row=850))
    assert "the clock goes back by 3599.8 s at line 853 (after line 852) and stays behind to the end" in str(info.value)


def test_a_clock_set_back_on_the_ground_is_refused_as_one_line_about_the_log(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(shifted(tmp_path, -3600, row=850))
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)
