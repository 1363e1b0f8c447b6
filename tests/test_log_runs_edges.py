"""Runs of velD readings 30 m/s off at a log's ends, and small clock steps the altitude's errors hide.

Inside a log such a run is held against its two neighbours
(tests/test_log_velocity_runs.py); at an end it has one. Kept, the last 2 to
20 readings of the Loen BASE log cut 10 s after its landing, 30 m/s off, put
the landing nowhere: the log seemed to end still descending. The altitude
over the run, a few metres from the neighbour's reading carried on, is 9 m
or more off the readings' own integral (two readings at 5 Hz), beyond what
11 g within each 0.2-s step and three stated accuracies (vAcc 0.9 m) allow. The damaged logs are the Loen
BASE log's rows (FlySight 1) and the FlySight 2 wingsuit excerpt's
(tests/data); what is expected is read from their undamaged rows.

A clock stepped on by 1 or 2 s under the canopy put the landing late by the
step: the altitude's 6 m/s down is within its stated accuracies of one
spacing's descent, but the positions, 9.5 m/s over the ground with hAcc
0.45 m, did not move for the rest of the step. On a 1-Hz log a 0.4-s step
is no gap at all (1.4 s, under 1.5 spacings), and 60 m/s of free fall loses
one second's descent across it, not 1.4 seconds'.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import CLOCK_FRACTION, GLITCH_RUN, Track, read_track
from tests.test_log_clock_small import J3_V_ACC, gnss_rows, read_lines, wingsuit_lines
from tests.test_log_edges import BASE, base_parts, shifted, written
from tests.test_log_end_runs import LANDING
from tests.test_log_gap_spikes import changed
from tests.test_log_replay_gap import fix_times

#: How far the readings are off [m/s]: 30 m/s in 0.2 s is 15 g, in 1 s 3 g, within a body's reach either way.
OFF = 30.0
#: The last data row of BASE cut 10 s after its landing (50 rows at 5 Hz).
CUT = LANDING + 50
#: A data row of BASE under its canopy (t = 119 s; the opening at 92 s, the landing at 140 s).
AIR = 600
#: BASE's and the FlySight 2 excerpt's spacing of fixes [s].
SPACING = 0.2
#: The cell of velD in a FlySight 2 $GNSS row ($GNSS, time, lat, lon, hMSL, velN, velE, velD, ...).
VEL_D = 7
#: The note of a run dropped as a velocity its path does not follow, up to its first line.
DROPPED = "rows dropped with a velocity its path does not follow"


def base_cut(last: int) -> list[str]:
    """BASE's data rows up to and with data row `last`."""
    _, rows = base_parts()
    return rows[: last + 1]


def damaged_end(folder: Path, rows: list[str], count: int, by: float) -> Track:
    """The track of a FlySight 1 log of `rows` with the velD of its last `count` rows changed by `by`."""
    start = len(rows) - count
    return read_track(written(folder, [changed(row, "velD", by) if i >= start else row for i, row in enumerate(rows)]))


def fs2_damaged_start(folder: Path, count: int, by: float) -> Track:
    """The FlySight 2 excerpt's track with the velD of its first `count` $GNSS rows changed by `by`."""
    lines = wingsuit_lines()
    for k in gnss_rows(lines)[:count]:
        cells = lines[k].split(",")
        cells[VEL_D] = f"{float(cells[VEL_D]) + by:.3f}"
        lines[k] = ",".join(cells)
    return read_lines(folder, lines)


def impossible(track: Track) -> list[str]:
    """The track's notes of fixes dropped as no body's."""
    return [note.message for note in track.notes if note.kind == "impossible"]


def landing_time(track: Track) -> np.datetime64:
    """The UTC time of the one jump's landing in `track` [ms]."""
    phases = find_phases(track)
    assert phases.landing is not None
    return np.datetime64(phases.landing.time.rstrip("Z"), "ms")


# -- a run at the log's end: dropped, the landing found where the undamaged log has it -------------------------


@pytest.mark.parametrize("count", [2, 5, 10, GLITCH_RUN])
@pytest.mark.parametrize("by", [OFF, -OFF])
def test_a_run_of_velocity_glitches_at_the_log_end_is_dropped_and_nothing_else(tmp_path, count, by):
    rows = base_cut(CUT)
    track = damaged_end(tmp_path, rows, count, by)
    np.testing.assert_array_equal(track.utc, fix_times(rows[:-count]))


@pytest.mark.parametrize("count", [2, 5, 10, GLITCH_RUN])
@pytest.mark.parametrize("by", [OFF, -OFF])
def test_the_landing_of_a_log_cut_with_glitches_at_its_end_is_that_of_the_undamaged_log(tmp_path, count, by):
    # kept, the readings made the log end still descending (or climbing): no landing was found at all
    rows = base_cut(CUT)
    whole = landing_time(read_track(written(tmp_path, rows, "whole.CSV")))
    found = landing_time(damaged_end(tmp_path, rows, count, by))
    assert abs(float((found - whole) / np.timedelta64(1, "ms"))) <= SPACING * 1000.0


def test_a_run_at_the_log_end_is_noted_once_with_its_count(tmp_path):
    notes = impossible(damaged_end(tmp_path, base_cut(CUT), 5, OFF))
    assert [message.split(" (first:")[0] for message in notes] == [f"5 {DROPPED}"]


def test_the_note_of_a_run_at_the_log_end_says_no_fix_comes_after_it(tmp_path):
    (message,) = impossible(damaged_end(tmp_path, base_cut(CUT), 5, OFF))
    assert "the log's last fixes after it" in message


def test_a_run_at_the_end_of_a_log_cut_in_the_air_is_dropped_and_nothing_else(tmp_path):
    # under the canopy, descending at about 8 m/s: the readings 30 m/s off carry the altitude 40 m off in 1 s
    rows = base_cut(AIR)
    track = damaged_end(tmp_path, rows, 5, OFF)
    np.testing.assert_array_equal(track.utc, fix_times(rows[:-5]))


# -- a run at the log's start --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fs2_times(tmp_path_factory) -> np.ndarray:
    """The undamaged FlySight 2 excerpt's UTC times."""
    return read_lines(tmp_path_factory.mktemp("fs2"), wingsuit_lines()).utc


@pytest.mark.parametrize("count", [10, GLITCH_RUN])
@pytest.mark.parametrize("by", [OFF, -OFF])
def test_a_run_of_velocity_glitches_at_the_log_start_is_dropped_and_nothing_else(tmp_path, fs2_times, count, by):
    # the excerpt's first fixes state vAcc 6.3 m: a run of 2 or 5 is 12 or 30 m off, within three of them
    track = fs2_damaged_start(tmp_path, count, by)
    np.testing.assert_array_equal(track.utc, fs2_times[count:])


def test_the_note_of_a_run_at_the_log_start_says_no_fix_comes_before_it(tmp_path):
    (message,) = impossible(fs2_damaged_start(tmp_path, 10, OFF))
    assert "the log's first fixes before it" in message


# -- the undamaged logs: nothing dropped ---------------------------------------------------------------------


@pytest.mark.parametrize("last", [AIR, CUT, None], ids=["in the air", "after the landing", "whole"])
def test_the_undamaged_base_log_cut_anywhere_has_no_fix_dropped_as_no_body_s(tmp_path, last):
    _, rows = base_parts()
    assert impossible(read_track(written(tmp_path, rows if last is None else base_cut(last)))) == []


def test_the_undamaged_base_log_thinned_to_1_hz_has_no_fix_dropped_as_no_body_s(tmp_path):
    _, rows = base_parts()
    assert impossible(read_track(written(tmp_path, rows[::5]))) == []


def test_the_undamaged_fs2_excerpt_has_no_fix_dropped_as_no_body_s(tmp_path):
    assert impossible(read_lines(tmp_path, wingsuit_lines())) == []


def test_the_undamaged_fs2_excerpt_thinned_to_1_hz_has_no_fix_dropped_as_no_body_s(tmp_path):
    lines = wingsuit_lines()
    data = gnss_rows(lines)
    kept = set(data[::5])
    assert impossible(read_lines(tmp_path, [line for k, line in enumerate(lines) if k not in data or k in kept])) == []


# -- a clock stepped on under the canopy: the positions tell -------------------------------------------------


def clock_notes(track: Track) -> list[str]:
    """The track's notes on its clock."""
    return [note.message for note in track.notes if note.kind == "clock"]


@pytest.fixture(scope="module")
def base_track() -> Track:
    """The undamaged BASE log's track."""
    return read_track(BASE)


@pytest.mark.parametrize("seconds", [1, 2])
def test_a_clock_step_under_the_canopy_is_taken_out_of_the_times(tmp_path, base_track, seconds):
    # the step's time is the positions' move over the mean velocity: within CLOCK_FRACTION of the step of the truth
    track = read_track(shifted(tmp_path, seconds, row=AIR))
    np.testing.assert_allclose(track.t, base_track.t, rtol=0.0, atol=CLOCK_FRACTION * seconds)


@pytest.mark.parametrize("seconds", [1, 2])
def test_the_landing_after_a_clock_step_under_the_canopy_is_that_of_the_undamaged_log(tmp_path, base_track, seconds):
    # kept, the landing was late by the step
    whole = landing_time(base_track)
    found = landing_time(read_track(shifted(tmp_path, seconds, row=AIR)))
    assert abs(float((found - whole) / np.timedelta64(1, "ms"))) <= SPACING * 1000.0


def test_a_clock_step_under_the_canopy_is_noted_as_told_by_the_positions(tmp_path):
    (message,) = clock_notes(read_track(shifted(tmp_path, 2, row=AIR)))
    assert "the positions move" in message


@pytest.mark.parametrize("cut", [5, 10], ids=["1 s", "2 s"])
def test_fixes_cut_out_under_the_canopy_are_no_clock_step(tmp_path, cut):
    # time that passed: the positions move 9.5 m/s times the gap, not one spacing's 1.9 m
    _, rows = base_parts()
    assert clock_notes(read_track(written(tmp_path, rows[:AIR] + rows[AIR + cut :]))) == []


def test_positions_that_stay_where_the_altitude_lost_the_whole_gap_are_no_clock_step(tmp_path):
    # 2 s of fixes cut out, and the positions after it moved back by the 2 s they flew: the positions say one
    # spacing passed, the altitude 12.5 m of descent, where one spacing's is 1.1 m within three of its 0.75-m
    # accuracies (4.5 m): which is wrong no rule tells, and the times are kept
    _, rows = base_parts()
    cells = [rows[AIR].split(","), rows[AIR + 10].split(",")]
    shift = [float(cells[1][k]) - float(cells[0][k]) for k in (1, 2)]
    after = []
    for row in rows[AIR + 10 :]:
        parts = row.split(",")
        for k, by in zip((1, 2), shift, strict=True):
            parts[k] = f"{float(parts[k]) - by:.7f}"
        after.append(",".join(parts))
    assert clock_notes(read_track(written(tmp_path, rows[:AIR] + after))) == []


def test_the_undamaged_base_log_has_no_clock_step(base_track):
    assert clock_notes(base_track) == []


# -- a 0.4-s clock step in free fall on a 1-Hz log -----------------------------------------------------------

#: The fix after the step: the 1-Hz excerpt's fastest second of free fall, 59.8 m/s down (its fall before it
#: accelerates from 50 m/s, and the descents on either side of a step there differ by more than the 2.4 m that
#: CLOCK_FRACTION of 0.4 s at 60 m/s allows beyond two stated accuracies of 1 m).
FAST = np.datetime64("2023-07-29T13:51:56.400")
#: The clock's step [s]: 1.4 s between two fixes of a 1-Hz log is no recording gap (GAP_FACTOR 1.5).
SMALL = 0.4


def fs2_one_hertz() -> list[str]:
    """The FlySight 2 excerpt thinned to 1 Hz (every 5th $GNSS row), every fix stating J3's vertical accuracy."""
    lines = wingsuit_lines(J3_V_ACC)
    data = gnss_rows(lines)
    kept = set(data[::5])
    return [line for k, line in enumerate(lines) if k not in data or k in kept]


def fs2_stepped(lines: list[str], seconds: float) -> list[str]:
    """`lines` with every $GNSS row from :data:`FAST` on stamped `seconds` later."""
    out = list(lines)
    for k in gnss_rows(lines):
        if np.datetime64(lines[k].split(",")[1].rstrip("Z"), "ms") >= FAST:
            cells = lines[k].split(",")
            moved = np.datetime64(cells[1].rstrip("Z"), "ms") + np.timedelta64(round(seconds * 1000.0), "ms")
            cells[1] = np.datetime_as_string(moved, unit="ms") + "Z"
            out[k] = ",".join(cells)
    return out


@pytest.fixture(scope="module")
def one_hertz(tmp_path_factory) -> Track:
    """The undamaged 1-Hz excerpt's track."""
    return read_lines(tmp_path_factory.mktemp("hz"), fs2_one_hertz())


def test_a_small_clock_step_in_free_fall_on_a_1_hz_log_is_taken_out_of_the_times(tmp_path, one_hertz):
    track = read_lines(tmp_path, fs2_stepped(fs2_one_hertz(), SMALL))
    np.testing.assert_allclose(track.t, one_hertz.t, rtol=0.0, atol=CLOCK_FRACTION * SMALL)


def test_a_small_clock_step_on_a_1_hz_log_is_noted_as_a_step_no_gap(tmp_path):
    (message,) = clock_notes(read_lines(tmp_path, fs2_stepped(fs2_one_hertz(), SMALL)))
    assert "across its 1.4-s step the altitude changes" in message


def test_the_undamaged_1_hz_excerpt_has_no_clock_step(one_hertz):
    assert clock_notes(one_hertz) == []
