"""A few rows of a log dated ahead, the clock jumping forward, and one velocity reading no body reaches.

Rows dated ahead of the rows on either side, which run on without them, are
dropped up to a second of fixes (and refused, so described, beyond); a clock
jump taken out of ``t`` is taken out of the UTC times too; a velocity
component that leaves both neighbours faster than the hardest opening
changes a velocity, where the altitude or the positions do not follow it,
is dropped.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.phases import find_jumps
from paratrooper.logs.tracks import read_track
from tests.test_log_edges import BASE, base_parts, shifted, written
from tests.test_log_rows_a import with_v_speed
from tests.test_log_units import skyderby

DATA = Path(__file__).parent / "data"
#: Standard gravity [m/s²] (CGPM 1901), and the velocity change [m/s] 11 g (a personnel canopy's 10-g opening
#: limit, with the weight on top) makes in BASE's 0.2 s between fixes: the bound of a reading against a neighbour.
G = 9.80665
REACH = 11 * G * 0.2


def dated_later(folder: Path, rows: range, seconds: int) -> Path:
    """BASE with its data rows `rows` stamped `seconds` later than logged, the others as logged."""
    _, lines = base_parts()
    out = list(lines)
    for i in rows:
        stamp, rest = out[i].split(",", 1)
        moved = np.datetime64(stamp.rstrip("Z")) + np.timedelta64(seconds, "s")
        out[i] = f"{np.datetime_as_string(moved, unit='ms')}Z,{rest}"
    return written(folder, out)


def without(folder: Path, rows: range) -> Path:
    """BASE without its data rows `rows`."""
    _, lines = base_parts()
    return written(folder, [line for i, line in enumerate(lines) if i not in rows], "without.CSV")


# -- a few rows dated ahead of the rows on either side: dropped, the rest of the log as logged ----------------

# BASE's data row 400 is in the wingsuit's flight (19 m/s down), rows 150 and 850 at rest on the ground before
# the exit and after the landing (where a clock set back for good is refused: nothing says how much time passed);
# 5 rows are BASE's second of fixes (1 s, 5 Hz)
AHEAD = [(400, 2), (400, 3), (400, 5), (150, 2), (850, 2), (150, 5)]


@pytest.mark.parametrize(("row", "count"), AHEAD)
def test_a_few_rows_dated_an_hour_ahead_leave_the_times_of_the_log_without_them(tmp_path, row, count):
    rows = range(row, row + count)
    track = read_track(dated_later(tmp_path, rows, 3600))
    np.testing.assert_array_equal(track.t, read_track(without(tmp_path, rows)).t)


@pytest.mark.parametrize(("row", "count"), AHEAD)
def test_a_few_rows_dated_an_hour_ahead_leave_the_utc_of_the_log_without_them(tmp_path, row, count):
    rows = range(row, row + count)
    track = read_track(dated_later(tmp_path, rows, 3600))
    np.testing.assert_array_equal(track.utc, read_track(without(tmp_path, rows)).utc)


@pytest.mark.parametrize(("row", "count"), AHEAD)
def test_a_few_rows_dated_an_hour_ahead_are_noted_as_out_of_order(tmp_path, row, count):
    track = read_track(dated_later(tmp_path, range(row, row + count), 3600))
    assert [n.message for n in track.notes if n.kind == "out_of_order"] == [
        f"{count} rows go ahead in time of the rows on either side: dropped (first: line {row + 3})"
    ]


def test_a_few_rows_dated_ahead_are_no_clock_step(tmp_path):
    track = read_track(dated_later(tmp_path, range(400, 402), 3600))
    assert [n.message for n in track.notes if n.kind == "clock"] == []


def test_more_than_a_second_of_rows_dated_ahead_on_the_ground_is_refused_naming_them(tmp_path):
    # data rows 150 to 159 are lines 153 to 162; the first is 0.2 s after line 152 as logged, 3600.2 s dated
    with pytest.raises(ParameterError) as info:
        read_track(dated_later(tmp_path, range(150, 160), 3600))
    assert "lines 153 to 162 (10 rows) jump 3600.2 s ahead of line 152, and line 163 after them runs on from it" in (
        str(info.value)
    )


def test_more_than_a_second_of_rows_dated_ahead_on_the_ground_is_refused_as_one_line_about_the_log(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(dated_later(tmp_path, range(150, 160), 3600))
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)


def test_more_than_a_second_of_rows_dated_ahead_in_flight_keeps_the_utc_of_the_log(tmp_path):
    # kept, the clock going ahead and back across them, both steps taken out; each step is given the time the
    # descent takes to lose its altitude, 3.9 m at 19 m/s, the 0.2 s between fixes to 3 ms of altitude noise
    track = read_track(dated_later(tmp_path, range(400, 410), 3600))
    off = np.abs((track.utc - read_track(BASE).utc) / np.timedelta64(1, "ms"))
    assert off.max() <= 10.0


# -- a clock jumping forward: taken out of the UTC times as out of t ------------------------------------------


@pytest.mark.parametrize("seconds", [30, 3600, 365 * 86400])
def test_a_clock_jump_forward_in_flight_leaves_the_deploys_time_of_day(tmp_path, seconds):
    whole = find_jumps(read_track(BASE))[0]
    jump = find_jumps(read_track(shifted(tmp_path, seconds)))[0]
    # BASE's own deploy, at 08:03:51.400 (91.8 s), after the jump at 79.8 s; the time the gap is given is the
    # 0.2 s between fixes to 3 ms (the altitude's noise over the descent rate)
    off = (np.datetime64(jump.deploy.time.rstrip("Z")) - np.datetime64(whole.deploy.time.rstrip("Z"))) / np.timedelta64(
        1, "ms"
    )
    assert abs(off) <= 10.0


def test_a_clock_jump_forward_is_noted_as_moving_the_utc_back(tmp_path):
    (note,) = [n for n in read_track(shifted(tmp_path, 3600)).notes if n.kind == "clock"]
    assert note.message.endswith("the times after it, and their UTC, are moved back")


# -- a velocity reading no body reaches between its neighbours: dropped -----------------------------------------

COLUMNS = {"velN": 4, "velE": 5, "velD": 6}


def with_velocity(folder: Path, values: dict[int, tuple[str, float]]) -> Path:
    """BASE with its data rows' velocity cells set: {row: (column, value [m/s])}."""
    _, lines = base_parts()
    out = list(lines)
    for i, (column, value) in values.items():
        cells = out[i].split(",")
        cells[COLUMNS[column]] = f"{value:.2f}"
        out[i] = ",".join(cells)
    return written(folder, out)


# BASE's data row 400 (line 403): velN -45.36, velE 24.71, velD 19.18, sAcc 0.15 m/s, between fixes 0.2 s away at
# -45.45/-45.14, 24.63/24.98, 19.22/19.28: each value below is 1.8 times REACH or more from both
GLITCHES = [("velD", 150.0), ("velD", 100.0), ("velD", -20.0), ("velD", -300.0), ("velN", 400.0), ("velE", -50.0)]


@pytest.mark.parametrize(("column", "value"), GLITCHES)
def test_a_velocity_no_body_reaches_between_its_neighbours_is_dropped(tmp_path, column, value):
    track = read_track(with_velocity(tmp_path, {400: (column, value)}))
    assert track.size == read_track(BASE).size - 1


@pytest.mark.parametrize(("column", "value"), GLITCHES)
def test_a_velocity_no_body_reaches_leaves_the_jump_as_it_was(tmp_path, column, value):
    whole = find_jumps(read_track(BASE))[0]
    jump = find_jumps(read_track(with_velocity(tmp_path, {400: (column, value)})))[0]
    assert jump.peak_vertical_speed == whole.peak_vertical_speed


def test_a_velocity_no_body_reaches_is_counted_naming_its_line(tmp_path):
    track = read_track(with_velocity(tmp_path, {400: ("velD", 150.0)}))
    (note,) = [n.message for n in track.notes if n.kind == "impossible"]
    # 150 - 19.22 and 150 - 19.28 m/s; the altitude descends (503.814 - 496.080) m over 0.4 s
    assert note == (
        "1 row dropped with a velocity no body reaches between its neighbours (first: line 403: velD 150.0 m/s is "
        "130.8 m/s off the fix 0.2 s before and 130.7 m/s off the one 0.2 s after, more than 11 g changes a velocity "
        "in those times, and the altitude's descent across them is 19.3 m/s)"
    )


def test_two_fixes_of_a_velocity_no_body_reaches_are_dropped(tmp_path):
    track = read_track(with_velocity(tmp_path, {400: ("velD", 150.0), 401: ("velD", 150.0)}))
    assert track.size == read_track(BASE).size - 2


def test_a_skyderby_v_speed_no_body_reaches_is_dropped(tmp_path):
    # 360 km/h (100 m/s) at row 400, between two at 19 m/s; no sAcc column: 5 m/s of accuracy each
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    path = with_v_speed(skyderby(tmp_path / "a", 3.6), lambda i, v: 360.0 if i == 400 else v)
    assert read_track(path).size == read_track(skyderby(tmp_path / "b", 3.6)).size - 1


def test_three_fixes_of_an_odd_velocity_the_altitude_does_not_follow_are_dropped(tmp_path):
    # a glitch is up to GLITCH_RUN fixes: measured before, three fixes of velD 150 m/s in a fall at 19 m/s, the
    # altitude unmoved, were kept as longer than a receiver's glitch (2), and the peak vertical speed was 150 m/s
    values = {i: ("velD", 150.0) for i in range(400, 403)}
    assert read_track(with_velocity(tmp_path, values)).size == read_track(BASE).size - 3


def test_a_velocity_away_from_its_neighbours_within_what_a_body_reaches_is_kept(tmp_path):
    # 1 m/s less than REACH above the fix's own 19.18: under REACH and the two fixes' 0.3 m/s from either neighbour
    track = read_track(with_velocity(tmp_path, {400: ("velD", 19.18 + REACH - 1.0)}))
    assert track.size == read_track(BASE).size


def test_a_velocity_away_from_its_neighbours_just_beyond_what_a_body_reaches_is_dropped(tmp_path):
    # 0.5 m/s over REACH and the two fixes' 0.3 m/s above the higher neighbour (19.28), and 0.7 m/s over REACH
    # from the altitude's 19.34 m/s across them
    track = read_track(with_velocity(tmp_path, {400: ("velD", 19.28 + REACH + 0.3 + 0.5)}))
    assert track.size == read_track(BASE).size - 1


def test_a_velocity_the_altitude_follows_is_kept(tmp_path):
    # velD 19.18 + 60 m/s at row 400, and the altitude from row 401 on 24 m lower: across rows 399 to 401 it then
    # descends at 19.3 + 60 m/s, as the reading says
    _, lines = base_parts()
    out = list(lines)
    cells = out[400].split(",")
    cells[COLUMNS["velD"]] = "79.18"
    out[400] = ",".join(cells)
    for i in range(401, len(out)):
        cells = out[i].split(",")
        cells[3] = f"{float(cells[3]) - 24.0:.3f}"
        out[i] = ",".join(cells)
    assert read_track(written(tmp_path, out)).size == read_track(BASE).size


@pytest.mark.parametrize("name", ["skyderby-loen-jump.CSV", "skyderby-fs2-excerpt.CSV", "skyderby-warmup-excerpt.CSV"])
def test_no_fix_of_a_real_log_is_dropped_for_its_velocity(name):
    # the real logs' largest step of a velocity component is 0.30 of its bound (J6's exit, 8.6 m/s in 0.2 s)
    track = read_track(DATA / name, sensor=False)
    assert [n.message for n in track.notes if "no body reaches" in n.message] == []
