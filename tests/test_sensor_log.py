"""FlySight 2 SENSOR.CSV: its lines held to their $COL widths, its cut last line, its time order, its clock."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import (
    BARO_LIMITS,
    GPS_EPOCH,
    SECONDS_PER_WEEK,
    SensorLog,
    format_flysight,
    read_track,
    write_flysight,
)
from tests.test_log_edges import sensor_track
from tests.test_tracks import fixes, sensor_lines

#: The firmware's $COL line of the IMU records (flysight/flysight-2-firmware, FlySight/log.c): 8 columns.
IMU_COLUMNS = "$COL,IMU,time,wx,wy,wz,ax,ay,az,temperature"
#: Index in sensor_lines(fixes(50)) of the $IMU line of fix 20: after $FLYS, $DATA and ten $TIME lines.
IMU_20 = 12 + 20


def with_imu_columns(lines: list[str]) -> list[str]:
    """`lines` of a SENSOR.CSV with the firmware's $COL,IMU line after the $FLYS line (line 2)."""
    return [lines[0], IMU_COLUMNS, *lines[1:]]


def logger_time(line: str) -> float:
    """The logger time of a sensor line [s]."""
    return float(line.split(",")[1])


def text_of(lines: list[str]) -> str:
    return "\n".join(lines) + "\n"


# -- lines held to the width of their $COL line, as a track's rows are to its header ---------------------


def test_an_imu_line_with_more_cells_than_its_col_line_is_dropped(tmp_path):
    # a 15-g reading with two cells too many, 1 ms after the sample of fix 20: its values were read and the
    # opening's IMU peak load was this 15 g
    lines = with_imu_columns(sensor_lines(fixes(50)))
    after = IMU_20 + 1
    lines.insert(after + 1, f"$IMU,{logger_time(lines[after]) + 0.001:.3f},0,0,0,15.0,0,0,25.0,99,98")
    track = read_track(sensor_track(tmp_path, text_of(lines)))
    assert track.sensor is not None
    assert_allclose(track.sensor.specific_force, 1.0)


def test_an_imu_line_with_more_cells_is_counted_with_its_line_and_width(tmp_path):
    lines = with_imu_columns(sensor_lines(fixes(50)))
    after = IMU_20 + 1
    lines.insert(after + 1, f"$IMU,{logger_time(lines[after]) + 0.001:.3f},0,0,0,15.0,0,0,25.0,99,98")
    track = read_track(sensor_track(tmp_path, text_of(lines)))
    (note,) = [n for n in track.notes if n.kind == "malformed"]
    assert note.rows == 1
    assert f"line {after + 2} has 10 cells, its $COL,IMU line (line 2) names 8" in note.message


def test_an_imu_line_with_too_few_cells_is_counted_as_the_wrong_number_of_cells(tmp_path):
    lines = sensor_lines(fixes(50))
    lines.insert(IMU_20 + 1, f"$IMU,{logger_time(lines[IMU_20]) + 0.001:.3f},0,0,0,15.5")
    track = read_track(sensor_track(tmp_path, text_of(lines)))
    (note,) = [n.message for n in track.notes if n.kind == "malformed"]
    assert f"line {IMU_20 + 2} has 5 cells, the firmware's $COL,IMU line names 8" in note


def test_an_imu_line_with_too_few_cells_is_not_called_one_that_is_not_a_number(tmp_path):
    lines = sensor_lines(fixes(50))
    lines.insert(IMU_20 + 1, f"$IMU,{logger_time(lines[IMU_20]) + 0.001:.3f},0,0,0,15.5")
    track = read_track(sensor_track(tmp_path, text_of(lines)))
    assert not [n for n in track.notes if "not a number" in n.message]


# -- a cut last line: noted as a track's is ---------------------------------------------------------------


def test_a_sensor_log_cut_in_its_last_line_says_so_as_a_track_does(tmp_path):
    lines = sensor_lines(fixes(50))
    track = read_track(sensor_track(tmp_path, text_of(lines) + "$IMU,"))
    (note,) = [n for n in track.notes if n.kind == "truncated"]
    assert note.message.endswith(f"SENSOR.CSV' (line {len(lines) + 1}) is truncated: 1 of 8 cells")


def test_a_sensor_log_cut_in_its_last_line_keeps_the_lines_before(tmp_path):
    track = read_track(sensor_track(tmp_path, text_of(sensor_lines(fixes(50))) + "$IMU,"))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 50


def test_a_short_imu_line_that_is_not_the_files_last_is_counted_not_cut(tmp_path):
    # the last $IMU line, but $BARO lines follow it: no recording was cut there
    lines = sensor_lines(fixes(50))
    lines[IMU_20 + 29] = lines[IMU_20 + 29].rsplit(",", 4)[0]
    track = read_track(sensor_track(tmp_path, text_of(lines)))
    kinds = [(n.kind, n.rows) for n in track.notes if n.kind in ("truncated", "malformed")]
    assert kinds == [("malformed", 1)]


# -- the samples in the order of their times --------------------------------------------------------------


def appended_late(f: dict) -> list[str]:
    """A SENSOR.CSV for the fixes `f` with two $IMU lines of fixes 5 and 6 (0.1 s after them) appended at its end."""
    lines = sensor_lines(f)
    return lines + [f"$IMU,{logger_time(lines[12 + i]) + 0.1:.3f},0,0,0,0,0,1,20" for i in (5, 6)]


def test_a_sensor_log_ends_at_its_latest_sample_not_its_last_line(tmp_path):
    track = read_track(sensor_track(tmp_path, text_of(appended_late(fixes(50)))))
    assert track.sensor is not None
    assert track.sensor.imu_t[-1] == pytest.approx(track.t[-1], abs=1e-6)


def test_sensor_samples_appended_out_of_order_are_put_in_their_place(tmp_path):
    track = read_track(sensor_track(tmp_path, text_of(appended_late(fixes(50)))))
    assert track.sensor is not None
    assert track.sensor.imu_t.size == 52
    np.testing.assert_array_less(0.0, np.diff(track.sensor.imu_t))


# -- a clock that is not the track's: the barometer against the GPS altitude -----------------------------

#: The ICAO troposphere's p = 101325·(1 − H/44330.77)^(1/0.1902632) [Pa] at a geopotential pressure altitude H [m].
ICAO_BASE, ICAO_SCALE, ICAO_EXPONENT = 101325.0, 44330.77, 1.0 / 0.1902632
G = 9.80665


def jump_profile(step: float = 0.2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times [s], altitudes [m] and downward speeds [m/s] of a jump: a climb at 8 m/s to 4000 m, a minute level,
    a belly free fall to 1100 m (terminal speed 55 m/s), an opening to 5 m/s in 4 s, the canopy to the ground at
    100 m, and half a minute there."""
    t = np.arange(0.0, 1200.0, step)
    climb_end = (4000.0 - 1500.0) / 8.0
    exit_t = climb_end + 60.0
    w = np.where(t < climb_end, -8.0, 0.0)
    fall = t >= exit_t
    w[fall] = 55.0 * np.tanh(G * (t[fall] - exit_t) / 55.0)
    h = 1500.0 - np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * step)])
    deploy = int(np.argmax(fall & (h < 1100.0)))
    opening = (t >= t[deploy]) & (t < t[deploy] + 4.0)
    w[opening] = 5.0 + (w[deploy] - 5.0) * (1.0 - (t[opening] - t[deploy]) / 4.0)
    w[t >= t[deploy] + 4.0] = 5.0
    h = 1500.0 - np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * step)])
    landed = h <= 100.0
    h[landed], w[landed] = 100.0, 0.0
    keep = t <= t[int(np.argmax(landed))] + 30.0
    return t[keep], h[keep], w[keep]


def jump_logs(folder, t, h, w, shift: float = 0.0, baro=None) -> None:
    """A FlySight 2 TRACK.CSV of the profile (t, h, w), and beside it a SENSOR.CSV of $BARO lines at its fixes, with
    pressures of the pressure altitudes `baro` (default `h`) and $TIME lines a second apart whose GPS times are
    `shift` [s] later than their logger times say."""
    n = t.size
    utc = np.datetime64("2024-08-10T07:00:00.000") + np.round(t * 1000).astype("timedelta64[ms]")
    write_flysight(
        folder / "TRACK.CSV",
        format_flysight(
            utc,
            np.full(n, 50.85),
            np.full(n, 3.15),
            h,
            np.zeros(n),
            np.zeros(n),
            w,
            np.full(n, 2.0),
            np.full(n, 3.0),
            np.full(n, 0.5),
            np.full(n, 12),
            version=2,
        ),
    )
    seconds = utc.astype("datetime64[ms]").astype(np.int64) / 1000.0
    logger = seconds - 1.7e9
    pressure = ICAO_BASE * (1.0 - (h if baro is None else baro) / ICAO_SCALE) ** ICAO_EXPONENT
    lines = ["$FLYS,1", "$DATA"]
    for i in range(n):
        if i % 5 == 0:
            gps = seconds[i] + shift - GPS_EPOCH
            week = math.floor(gps / SECONDS_PER_WEEK)
            lines.append(f"$TIME,{logger[i]:.3f},{gps - week * SECONDS_PER_WEEK:.3f},{week}")
        lines.append(f"$BARO,{logger[i]:.3f},{pressure[i]:.2f},20.0")
    (folder / "SENSOR.CSV").write_text(text_of(lines), encoding="utf-8")


def sensor_notes(track) -> list[str]:
    return [n.message for n in track.notes if n.kind == "sensor"]


@pytest.mark.parametrize("shift", [18.0, -18.0, 60.0])
def test_a_sensor_log_whose_clock_is_off_by_seconds_is_not_used(tmp_path, shift):
    # the GPS-UTC leap seconds (18 s) in its $TIME lines: the barometer read 900 m from the GPS at the deploy
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w, shift)
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is None


@pytest.mark.parametrize("shift", [18.0, -18.0, 60.0])
def test_a_sensor_log_whose_clock_is_off_says_by_how_much(tmp_path, shift):
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w, shift)
    (note,) = sensor_notes(read_track(tmp_path / "TRACK.CSV"))
    lag = float(re.search(r"fits the GPS altitude best moved ([-+][0-9.]+) s from where its \$TIME lines", note)[1])
    # the search's last grid step is at most 0.1 s, on fixes 0.2 s apart
    assert lag == pytest.approx(shift, abs=0.2)


def day_barometer(t: np.ndarray, h: np.ndarray, w: np.ndarray, lag: float) -> np.ndarray:
    """The pressure altitude [m] a barometer on the track's clock reads on a warm day of high pressure: 150 m below
    the GPS altitude at sea level, 8 % less change of it (air 8 % warmer than the standard's), `lag` [s] behind, and
    in free fall below it by the whole dynamic pressure, v²/2g (its worst case)."""
    return (np.interp(t - lag, t, h) - 150.0) / 1.08 - np.where(w > 10.0, w**2 / (2.0 * G), 0.0)


def test_a_sensor_log_on_the_tracks_clock_is_used_on_a_days_atmosphere(tmp_path):
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w, baro=day_barometer(t, h, w, 1.5))
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is not None


def test_a_sensor_log_on_the_tracks_clock_is_used_without_a_note(tmp_path):
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w, baro=day_barometer(t, h, w, 1.5))
    assert sensor_notes(read_track(tmp_path / "TRACK.CSV")) == []


def test_a_steady_descent_whose_lag_nothing_fixes_is_used(tmp_path):
    # the canopy flight alone, at a steady 5 m/s: a shift of the barometer is an offset there, and every lag
    # fits alike, the noise choosing one of them
    t = np.arange(0.0, 120.0, 0.2)
    h = 1000.0 - 5.0 * t
    noise = np.random.default_rng(1).normal(0.0, 0.5, t.size)
    jump_logs(tmp_path, t, h, np.full(t.size, 5.0), baro=h - 80.0 + noise)
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is not None


# -- the pressure altitude: the standard atmosphere's, over the barometer's range ---------------------------


def barometer(pressures) -> SensorLog:
    """A sensor log of barometer samples a second apart at `pressures` [Pa], without IMU samples."""
    pressure = np.asarray(pressures, dtype=float)
    n = pressure.size
    return SensorLog(
        baro_t=np.arange(float(n)),
        pressure=pressure,
        temperature=np.full(n, 20.0),
        imu_t=np.empty(0),
        acceleration=np.empty((0, 3)),
        rotation=np.empty((0, 3)),
        clock_offset=0.0,
        source="SENSOR.CSV",
    )


def test_every_pressure_the_reader_keeps_has_a_pressure_altitude():
    # the barometer's range, 260 to 1260 hPa (BARO_LIMITS), is -1.9 to 10.1 km in the standard atmosphere
    # (-5 to 81 km): no pressure of a log read has none
    assert np.all(np.isfinite(barometer(BARO_LIMITS["pressure"]).pressure_altitude))


def test_a_pressure_no_atmosphere_has_is_refused_not_an_altitude_of_nothing():
    # a pressure of 0 was an infinite pressure altitude, a negative one NaN, without a word
    with pytest.raises(ParameterError) as info:
        _ = barometer([101325.0, 0.0]).pressure_altitude
    assert info.value.parameter == "pressure"


def test_a_sensor_log_without_a_barometer_has_no_pressure_altitudes():
    assert barometer([]).pressure_altitude.shape == (0,)


@pytest.mark.parametrize(
    ("unit", "scale", "looks"),
    [("m/s^2", 1.0, "they look in g, not m/s²"), ("g", 9.80665, "they look in m/s², not g")],
    ids=["g labelled m/s2", "m/s2 labelled g"],
)
def test_an_imu_whose_specific_force_no_accelerometer_reads_is_not_used(tmp_path, unit, scale, looks):
    # measured before: taken as written, an opening of 0.40 g (22.19 g the other way) beside the track's 2.06 g
    f = fixes(50)
    folder = tmp_path / "24-08-03"
    folder.mkdir()
    write_flysight(folder / "TRACK.CSV", format_flysight(**f, version=2))
    lines = sensor_lines(f, 0.0, lambda i: f"0,0,0,0,0,{scale:g}")  # 1 g at rest, in its unit
    units = f"$UNIT,IMU,s,deg/s,deg/s,deg/s,{unit},{unit},{unit},deg C"
    (folder / "SENSOR.CSV").write_text(text_of([lines[0], units, *lines[1:]]), encoding="utf-8")
    track = read_track(folder / "TRACK.CSV")
    assert track.sensor is None
    assert any(looks in note for note in sensor_notes(track))


@pytest.mark.parametrize("noise", [0.0, 1.0])
def test_a_sensor_log_cut_before_the_exit_is_not_called_another_clocks(tmp_path, noise):
    # measured before, on a real FlySight 2 log whose SENSOR.CSV was cut during the climb: "fits the GPS altitude
    # best moved -12.6 s ... its clock is not the track's", though its $TIME lines were the track's own
    t, h, w = jump_profile()
    wobble = np.random.default_rng(3).normal(0.0, noise, t.size)
    jump_logs(tmp_path, t, h, w, baro=day_barometer(t, h, w, 1.5) + np.cumsum(wobble) * 0.05)
    sensor = tmp_path / "SENSOR.CSV"
    lines = sensor.read_text(encoding="utf-8").splitlines()
    climb_end = (4000.0 - 1500.0) / 8.0  # [s] of the profile, whose first fix is at its logger time `start`
    start = min(logger_time(line) for line in lines if line.startswith("$BARO"))
    cut = [line for line in lines if not line.startswith(("$BARO", "$TIME")) or logger_time(line) - start < climb_end]
    sensor.write_text(text_of(cut), encoding="utf-8")
    track = read_track(tmp_path / "TRACK.CSV")
    assert [note for note in sensor_notes(track) if "clock" in note] == []
    assert track.sensor is not None


@pytest.mark.parametrize("shift", [12.0, -12.0])
def test_a_sensor_log_on_another_clock_from_the_middle_of_the_free_fall_is_not_used(tmp_path, shift):
    # measured before: a real log's SENSOR.CSV kept from mid free fall, after its fastest descent, 12 s off,
    # was used without a word (a peak of 1.75 g for 3.91 g, the barometer 1680 m at a 999-m deploy)
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w, shift, baro=day_barometer(t, h, w, 1.5))
    sensor = tmp_path / "SENSOR.CSV"
    lines = sensor.read_text(encoding="utf-8").splitlines()
    deploy = float(t[int(np.argmax(w))])  # the fastest descent, where the opening starts
    start = min(logger_time(line) for line in lines if line.startswith("$BARO"))
    kept = [
        line for line in lines if not line.startswith(("$BARO", "$TIME")) or logger_time(line) - start > deploy - 5.0
    ]
    sensor.write_text(text_of(kept), encoding="utf-8")
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is None
    (note,) = sensor_notes(track)
    assert "its clock is not the track's" in note


@pytest.mark.parametrize(("tow", "week"), [("1e308", "-5"), ("604801", "2330"), ("100", "1e9")])
def test_time_lines_no_receiver_writes_are_dropped_in_a_short_note(tmp_path, tow, week):
    # measured before: "$TIME,<t>,1e308,-5" on every line put the sensor log 309 digits of seconds away in its note
    t, h, w = jump_profile()
    jump_logs(tmp_path, t, h, w)
    path = tmp_path / "SENSOR.CSV"
    lines = [
        ",".join([*line.split(",")[:2], tow, week]) if line.startswith("$TIME,") else line
        for line in path.read_text(encoding="utf-8").splitlines()
    ]
    path.write_text(text_of(lines), encoding="utf-8")
    track = read_track(tmp_path / "TRACK.CSV")
    assert track.sensor is None
    notes = sensor_notes(track)
    assert notes[-1].endswith("has no readable $TIME lines (no GPS time): the sensor log is not used")
    assert max(len(note) for note in notes) < 300
