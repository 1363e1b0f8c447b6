"""Logs whose records a logger cannot have written as read: an IMU or barometer value beyond its range, an
altitude no body reaches, a record type's columns or units declared twice, a column named twice, a clock set
back."""

from __future__ import annotations

import math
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
    assert [n.message for n in track.notes if n.kind == "out_of_order"] == [
        "1 row goes back in time: dropped (first: line 403)"  # the repeated fix, data row 400
    ]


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


@pytest.mark.parametrize("seconds", [-30, -3600])
def test_a_clock_set_back_in_flight_moves_the_utc_times_after_it_on(tmp_path, seconds):
    # the landing's UTC time is the unshifted log's: behind the exit's, as logged, it would be no time of day
    whole = find_jumps(read_track(BASE))[0]
    (jump,) = find_jumps(read_track(shifted(tmp_path, seconds)))
    assert jump.landing.time == whole.landing.time


def test_a_clock_set_back_on_the_ground_is_refused_naming_its_line(tmp_path):
    # after the landing (BASE's data row 850 on, lines 853 on): nothing says how much time passed
    with pytest.raises(ParameterError) as info:
        read_track(shifted(tmp_path, -3600, row=850))
    assert "the clock goes back by 3599.8 s at line 853 (after line 852) and stays behind to the end" in str(info.value)


def test_a_clock_set_back_on_the_ground_is_refused_as_one_line_about_the_log(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(shifted(tmp_path, -3600, row=850))
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)


# -- a fix whose altitude no body can reach: away from both neighbours faster than 500 m/s, dropped -------


def spiked(folder: Path, change: dict[int, float]) -> Path:
    """A FlySight 1 log of fixes(50) (0.2 s apart, 4000 m descending at 20 m/s) with these fixes' altitudes raised [m]."""
    f = fixes(50)
    altitude = f["altitude"].copy()
    for i, rise in change.items():
        altitude[i] += rise
    path = folder / "spike.CSV"
    write_flysight(path, format_flysight(**{**f, "altitude": altitude}))
    return path


@pytest.mark.parametrize("rise", [2000.0, -3000.0, 46000.0])
def test_a_fix_whose_altitude_jumps_away_and_back_is_dropped(tmp_path, rise):
    assert read_track(spiked(tmp_path, {20: rise})).size == 49


def test_a_fix_whose_altitude_jumps_away_and_back_is_counted_naming_its_line(tmp_path):
    # fix 20 (line 23) is at 3920 m: 5920 m is 1996 m above fix 19 (3924 m) and 2004 m above fix 21 (3916 m)
    track = read_track(spiked(tmp_path, {20: 2000.0}))
    (note,) = [n.message for n in track.notes if n.kind == "impossible"]
    assert note == (
        "1 row dropped with a value no logger can record (first: line 23: altitude 5920 m is 1996 m above the fix "
        "0.2 s before and 2004 m above the fix 0.2 s after: faster than 500 m/s both ways)"
    )


def test_a_step_of_the_altitude_is_kept(tmp_path):
    # from fix 20 on, 2000 m higher: away from one neighbour only, which a real step of the datum can be
    assert read_track(spiked(tmp_path, {i: 2000.0 for i in range(20, 50)})).size == 50


def test_a_fix_away_from_its_neighbours_within_what_a_logger_records_but_off_its_velocity_is_dropped(tmp_path):
    # 90 m in 0.2 s is 450 m/s, under the 500 m/s a receiver records, but its velD says it fell on: it was kept
    track = read_track(spiked(tmp_path, {20: 90.0}))
    assert track.size == 49
    assert any("off the logged velocity" in n.message for n in track.notes)


# -- $UNIT lines: one per record type, as $COL lines ------------------------------------------------------

GNSS_UNITS = "$UNIT,GNSS,,deg,deg,m,m/s,m/s,m/s,m,m,m/s,"


def test_a_track_declaring_its_gnss_units_twice_alike_is_read_in_them(tmp_path):
    track = read_track(track_file(tmp_path, track_lines([GNSS_UNITS], after=4)), sensor=False)
    assert track.altitude[0] == 4000.0


def test_a_track_declaring_its_gnss_units_twice_differently_is_refused_naming_both_lines(tmp_path):
    feet = GNSS_UNITS.replace(",m,m/s,m/s,m/s,", ",ft,m/s,m/s,m/s,")
    with pytest.raises(ParameterError) as info:
        read_track(track_file(tmp_path, track_lines([feet], after=4)), sensor=False)
    assert "lines 4 and 5 declare the units of its $GNSS records differently" in str(info.value)


def test_a_track_declaring_its_gnss_units_twice_differently_is_one_line_about_the_log(tmp_path):
    feet = GNSS_UNITS.replace(",m,m/s,m/s,m/s,", ",ft,m/s,m/s,m/s,")
    with pytest.raises(ParameterError) as info:
        read_track(track_file(tmp_path, track_lines([feet], after=4)), sensor=False)
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)


# -- $BARO: the LPS22HH's range (260-1260 hPa, -40 to 85 °C) and the units of its $UNIT line ----------------

#: The $BARO line of fix 20 in sensor_lines(fixes(50)): after the $IMU lines.
BARO_LINE_20 = SENSOR_HEAD + 50 + 20 + 1


def baro_with(i_bad: int, bad: str, head: tuple[str, ...] = ()) -> str:
    """A SENSOR.CSV for fixes(50) whose $BARO line of fix `i_bad` has `bad` (pressure,temperature), `head` after $FLYS."""
    lines = sensor_lines(fixes(50))
    k = next(j for j, line in enumerate(lines) if line.startswith("$BARO,")) + i_bad
    lines[k] = ",".join(lines[k].split(",")[:2]) + "," + bad
    return "\n".join(lines[:1] + list(head) + lines[1:]) + "\n"


#: Each record type's SENSOR.CSV with the readings `bad` at fix 20, that line's number, and its times' field.
RECORDS = {
    "IMU": (lambda bad: imu_with(20, bad), IMU_LINE_20, "imu_t"),
    "BARO": (lambda bad: baro_with(20, bad), BARO_LINE_20, "baro_t"),
}
#: Readings beyond the LSM6DSO's widest full scale and the LPS22HH's range, and what the note says of each.
BEYOND = [
    ("IMU", "0,0,0,0,0,500", "az 500 g is beyond ±16 g"),
    ("IMU", "2500,0,0,0,0,1", "wx 2500 deg/s is beyond ±2000 deg/s"),
    ("IMU", "0,0,0,0,0,1e308", "az 1e+308 g is beyond ±16 g"),
    ("IMU", "0,0,0,-1e30,0,1", "ax -1e+30 g is beyond ±16 g"),
    ("BARO", "0,20", "pressure 0 Pa is outside [26000, 126000] Pa"),
    ("BARO", "-100000,20", "pressure -100000 Pa is outside [26000, 126000] Pa"),
    ("BARO", "1e308,20", "pressure 1e+308 Pa is outside [26000, 126000] Pa"),
    ("BARO", "1018.1,20", "pressure 1018.1 Pa is outside [26000, 126000] Pa"),
    ("BARO", "60000,120", "temperature 120 °C is outside [-40, 85] °C"),
]


@pytest.mark.parametrize(("kind", "bad", "said"), BEYOND)
def test_a_sensor_line_beyond_the_sensors_range_is_dropped(tmp_path, kind, bad, said):
    text, _, times = RECORDS[kind]
    track = read_track(sensor_track(tmp_path, text(bad)))
    assert track.sensor is not None
    assert getattr(track.sensor, times).size == 49


@pytest.mark.parametrize(("kind", "bad", "said"), BEYOND)
def test_a_sensor_line_beyond_the_sensors_range_is_counted_naming_its_line(tmp_path, kind, bad, said):
    text, line, _ = RECORDS[kind]
    track = read_track(sensor_track(tmp_path, text(bad)))
    (note,) = [n for n in track.notes if n.kind == "impossible"]
    assert note.message.endswith(f"(first: line {line}: ${kind} {said})")


def test_baro_values_at_the_sensors_range_are_kept(tmp_path):
    text = baro_with(20, "26000,-40")
    track = read_track(sensor_track(tmp_path, text.replace(",60021,20\n", ",126000,85\n")))
    assert track.sensor is not None
    assert track.sensor.baro_t.size == 50


def in_hpa(unit: str) -> str:
    """A SENSOR.CSV for fixes(50) with a $UNIT,BARO line in `unit`, its pressures (60000 + i Pa) written in hPa."""
    lines = sensor_lines(fixes(50))
    for k, line in enumerate(lines):
        if line.startswith("$BARO,"):
            tag, time, pressure, temperature = line.split(",")
            lines[k] = f"{tag},{time},{float(pressure) / 100:.2f},{temperature}"
    return "\n".join([lines[0], f"$UNIT,BARO,s,{unit},deg C", *lines[1:]]) + "\n"


@pytest.mark.parametrize("unit", ["hPa", "mbar"])
def test_baro_pressures_in_hpa_by_their_unit_line_are_read_in_pa(tmp_path, unit):
    track = read_track(sensor_track(tmp_path, in_hpa(unit)))
    assert track.sensor is not None
    np.testing.assert_allclose(track.sensor.pressure, 60000.0 + np.arange(50), rtol=0, atol=1e-6)


def test_baro_pressures_in_hpa_by_their_unit_line_are_noted(tmp_path):
    track = read_track(sensor_track(tmp_path, in_hpa("hPa")))
    assert [n.message for n in track.notes if n.kind == "units"] == [
        "pressure in hPa (its $UNIT,BARO line, line 2): converted with 1 hPa = 100 Pa"
    ]


def test_a_sensor_log_with_a_baro_unit_the_reader_does_not_know_is_not_used_and_said_so(tmp_path):
    track = read_track(sensor_track(tmp_path, in_hpa("psi")))
    (note,) = [n.message for n in track.notes if n.kind == "sensor"]
    assert "column 'pressure' is in 'psi' (its $UNIT,BARO line, line 2), a unit the reader does not know" in note


def test_a_sensor_log_with_a_baro_unit_the_reader_does_not_know_is_refused_given_by_its_path(tmp_path):
    write_flysight(tmp_path / "TRACK.CSV", format_flysight(**fixes(50), version=2))
    sensor = tmp_path / "S.CSV"
    sensor.write_text(in_hpa("psi"), encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        read_track(tmp_path / "TRACK.CSV", sensor=sensor)
    assert info.value.parameter == "sensor"


def test_a_sensor_log_declaring_its_baro_units_twice_differently_is_not_used_and_said_so(tmp_path):
    text = in_hpa("hPa").replace("$UNIT,BARO,s,hPa,deg C\n", "$UNIT,BARO,s,hPa,deg C\n$UNIT,BARO,s,Pa,deg C\n")
    track = read_track(sensor_track(tmp_path, text))
    (note,) = [n.message for n in track.notes if n.kind == "sensor"]
    assert "lines 2 and 3 declare the units of its $BARO records differently" in note


def test_imu_values_in_si_units_by_their_unit_line_are_read_in_g_and_deg_per_s(tmp_path):
    # rad/s and m/s^2 were read as deg/s and g: a 3.91-g opening showed 22.19 g, and its values were dropped
    # as beyond +-16 g. Fix 10: 1 rad/s on wx and 9.80665 m/s^2 (1 g, the firmware's g) on az
    unit = "$UNIT,IMU,s,rad/s,rad/s,rad/s,m/s^2,m/s^2,m/s^2,deg C"
    text = sensor_with([unit], imu=lambda i: "1,0,0,0,0,9.80665" if i == 10 else "0,0,0,0,0,9.80665")
    track = read_track(sensor_track(tmp_path, text))
    assert track.sensor is not None
    np.testing.assert_allclose(track.sensor.acceleration[10], [0.0, 0.0, 1.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(track.sensor.rotation[10], [180.0 / math.pi, 0.0, 0.0], rtol=0, atol=1e-9)


def test_an_imu_unit_the_reader_does_not_know_sets_the_sensor_log_aside(tmp_path):
    text = sensor_with(["$UNIT,IMU,s,rev/min,rev/min,rev/min,g,g,g,deg C"])
    track = read_track(sensor_track(tmp_path, text))
    (note,) = [n.message for n in track.notes if n.kind == "sensor"]
    assert "column 'wx' is in 'rev/min' (its $UNIT,IMU line, line 2), a unit the reader does not know" in note


def _imu_twice(second: str) -> str:
    """A SENSOR.CSV for fixes(50) whose 21st $IMU line is followed by one at its time with the readings `second`."""
    lines = sensor_lines(fixes(50))
    k = [i for i, line in enumerate(lines) if line.startswith("$IMU,")][20]
    time = lines[k].split(",")[1]
    return "\n".join([*lines[: k + 1], f"$IMU,{time},{second},20", *lines[k + 1 :]]) + "\n"


def test_an_imu_record_repeated_whole_is_read_once(tmp_path):
    track = read_track(sensor_track(tmp_path, _imu_twice("0,0,0,0,0,1")))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 50


def test_imu_records_at_one_time_that_disagree_are_dropped_and_said(tmp_path):
    # a file joined from two: both were kept, and an opening's peak load read off either
    track = read_track(sensor_track(tmp_path, _imu_twice("0,0,0,0,0,6")))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 49
    (note,) = [n.message for n in track.notes if "disagree" in n.message]
    assert note.startswith("2 rows dropped from ")
    assert "records at one time that disagree" in note


def test_a_header_naming_one_column_more_than_its_rows_is_not_called_a_truncated_line(tmp_path):
    # every row one cell short of the header: "...; the last line truncated", of a last line like the others
    (names, units), rows = base_parts()
    log = tmp_path / "extra.CSV"
    log.write_text("\n".join([names + ",extra", units, *rows]) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        read_track(log)
    assert "truncated" not in str(info.value)
    assert f"{len(rows)} rows with the wrong number of cells" in str(info.value)


@pytest.mark.parametrize("run", [2, 3, 8])
def test_a_run_of_fixes_whose_altitude_jumps_away_and_back_is_dropped(tmp_path, run):
    track = read_track(spiked(tmp_path, {i: 2000.0 for i in range(20, 20 + run)}))
    assert track.size == 50 - run


def test_a_run_of_fixes_away_and_back_is_named_by_the_fixes_on_its_two_sides(tmp_path):
    # fixes 20-22 (lines 23-25) 2000 m up: the first, 5920 m, is 1996 m above fix 19 and 2012 m above fix 23
    track = read_track(spiked(tmp_path, {i: 2000.0 for i in range(20, 23)}))
    (note,) = [n.message for n in track.notes if n.kind == "impossible"]
    assert note.startswith(
        "3 rows dropped with a value no logger can record (first: line 23: altitude 5920 m is 1996 m above the fix "
        "0.2 s before and 2012 m above the fix 0.6 s after: faster than 500 m/s both ways)"
    )


def test_a_run_longer_than_the_log_on_one_side_is_kept(tmp_path):
    # fixes 3-46 away from the rest: the three fixes on each side are too few to say the run is the wrong one
    assert read_track(spiked(tmp_path, {i: 2000.0 for i in range(3, 47)})).size == 50


def test_a_run_whose_two_sides_disagree_is_kept(tmp_path):
    # up 2000 m at fix 20, down 4000 m at fix 23: two steps, not a run away and back
    change = {**{i: 2000.0 for i in range(20, 23)}, **{i: -2000.0 for i in range(23, 50)}}
    assert read_track(spiked(tmp_path, change)).size == 50


def leaped(folder: Path, row: int = 400) -> Path:
    """BASE retimed so that its data rows from `row` on are the leap second 2016-12-31T23:59:60 and after it.

    The fixes are BASE's, 0.2 s apart: row `row` is 23:59:60.000, five rows later 2017-01-01T00:00:00.000.
    """
    _, rows = base_parts()
    out = []
    for k, line in enumerate(rows):
        _, rest = line.split(",", 1)
        ms = (k - row) * 200  # from the leap second's start
        if 0 <= ms < 1000:
            stamp = f"2016-12-31T23:59:60.{ms:03d}Z"
        else:
            moment = np.datetime64("2017-01-01T00:00:00.000") + np.timedelta64(ms - 1000 if ms >= 1000 else ms, "ms")
            stamp = np.datetime_as_string(moment, unit="ms") + "Z"
        out.append(f"{stamp},{rest}")
    return written(folder, out, "leap.CSV")


def test_a_leap_second_keeps_its_rows_and_the_second_it_lasted(tmp_path):
    # read as times that cannot be read, its five rows were dropped and the free fall lost a second
    whole = find_jumps(read_track(BASE))[0]
    track = read_track(leaped(tmp_path))
    assert track.size == read_track(BASE).size
    (jump,) = find_jumps(track)
    assert jump.freefall_time == pytest.approx(whole.freefall_time, abs=1e-9)
    (note,) = [n.message for n in track.notes if n.kind == "clock"]
    assert note == "5 rows in a leap second (23:59:60): counted in the elapsed time, its UTC written 23:59:59"


def stepped_back(folder: Path, row: int = 400, ms: int = 200) -> Path:
    """BASE with every data row from `row` on stamped `ms` earlier: one 0.2-s spacing, row `row` at row-1's time."""
    _, rows = base_parts()
    later = []
    for line in rows[row:]:
        stamp, rest = line.split(",", 1)
        moved = np.datetime64(stamp.rstrip("Z")) - np.timedelta64(ms, "ms")
        later.append(f"{np.datetime_as_string(moved, unit='ms')}Z,{rest}")
    return written(folder, rows[:row] + later, "back.CSV")


def test_a_clock_set_back_by_one_spacing_in_flight_keeps_the_fix_at_the_repeated_time(tmp_path):
    # the fix stamped with its predecessor's time was dropped as a repeated one
    whole = read_track(BASE)
    track = read_track(stepped_back(tmp_path))
    assert track.size == whole.size
    np.testing.assert_allclose(track.t, whole.t, rtol=0, atol=1e-9)
    (note,) = [n.message for n in track.notes if n.kind == "clock"]
    assert note.startswith("the clock goes back by one spacing (0.2 s) at line 403, after t = 79.8 s")


def test_a_fix_repeated_whole_at_its_predecessors_time_is_still_dropped(tmp_path):
    _, rows = base_parts()
    track = read_track(written(tmp_path, [*rows[:400], rows[399], *rows[400:]]))
    assert track.size == read_track(BASE).size
    assert [n.kind for n in track.notes if n.kind == "clock"] == []


# -- two CSV recordings joined, each with its header -----------------------------------------------------------


def _joined(folder: Path, second_header: list[str], columns: list[int]) -> Path:
    """BASE, then BASE a day later under `second_header` with its cells in the order `columns`, one file."""
    head, rows = base_parts()
    again = [",".join(row.replace("2017-06-05", "2017-06-06", 1).split(",")[k] for k in columns) for row in rows]
    path = folder / "joined.CSV"
    path.write_text("\n".join([*head, *rows, *second_header, *again]) + "\n", encoding="utf-8")
    return path


def test_a_csv_log_joined_to_one_of_another_column_order_is_refused_naming_both_headers(tmp_path):
    # measured before: the second recording's rows were read by the first header, its lat as lon, and its jump put
    # 5000 km off with exit status 0
    head, rows = base_parts()
    names = head[0].split(",")
    order = [0, 2, 1, *range(3, len(names))]
    path = _joined(tmp_path, [",".join(names[k] for k in order), head[1]], order)
    second = len(head) + len(rows) + 1
    with pytest.raises(ParameterError, match=rf"lines 1 and {second} declare the columns differently") as info:
        read_track(path)
    assert info.value.parameter == "log"


def test_a_csv_log_joined_to_the_next_days_under_its_own_header_reads_both_recordings(tmp_path):
    # measured before: the second header and units row were two rows dropped as unreadable, with a note
    head, rows = base_parts()
    track = read_track(_joined(tmp_path, head, list(range(len(head[0].split(","))))))
    alone = read_track(BASE)
    assert track.t.size == 2 * alone.t.size
    # each recording's own poor fixes, and nothing dropped for the header between them
    assert [(n.kind, n.rows) for n in track.notes if n.rows] == [(n.kind, 2 * n.rows) for n in alone.notes if n.rows]


def test_a_csv_log_joined_to_the_next_days_under_its_own_header_has_both_jumps(tmp_path):
    head, rows = base_parts()
    jumps = find_jumps(read_track(_joined(tmp_path, head, list(range(len(head[0].split(",")))))))
    whole = find_jumps(read_track(BASE))[0]
    assert [jump.freefall_time for jump in jumps] == pytest.approx([whole.freefall_time] * 2, abs=1e-9)
