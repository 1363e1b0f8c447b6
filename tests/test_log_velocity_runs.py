"""Velocity glitches in runs, or beside a recording gap, are dropped; a log's end longer than a glitch is refused.

A run of 3 or 4 fixes whose velD is 100 m/s off, while the altitude
descends as before, is no body's: kept, it was the jump's peak vertical
speed. Two fixes 40 m/s off beside a recording gap are the same glitch as
without the gap (40 m/s in 0.2 s is 20 g), and are dropped as it is.

A run of fixes at a log's first or last fixes, moved 3.3 km north or raised
2500 m, is dropped as a glitch while it holds at most GLITCH_RUN fixes
(tests/test_log_end_runs.py). One fix more is no receiver's glitch, and no
body's path either: 3.3 km in 0.2 s is 17 km/s. The damaged logs are the
Loen BASE log's rows; the line numbers expected are read from its rows.
"""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper.logs.tracks import GLITCH_RUN, read_track
from tests.test_log_edges import base_parts, written
from tests.test_log_end_runs import damaged, end_rows, expected_times, line, refusal
from tests.test_log_gap_spikes import changed, gap_log
from tests.test_log_gap_spikes import expected_times as gap_times
from tests.test_tracks_cli import one_line, run

#: One fix more than a glitch's longest run.
LONGER = GLITCH_RUN + 1


def step_lines(end: str) -> tuple[int, int]:
    """The file's lines of the two fixes either side of the step into a LONGER-fix run at `end`."""
    rows = end_rows(end, LONGER)
    return (line(rows[0] - 1), line(rows[0])) if end == "last" else (line(rows[-1]), line(rows[-1] + 1))


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
def test_an_end_longer_than_a_glitch_is_refused_as_two_recordings(tmp_path, what, end):
    message = refusal(damaged(tmp_path, end_rows(end, LONGER), what))
    assert message.endswith("two recordings interleaved into one file; give each its own file")


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
def test_the_refusal_of_an_end_says_how_many_fixes_it_holds(tmp_path, what, end):
    message = refusal(damaged(tmp_path, end_rows(end, LONGER), what))
    assert f"the {end} {LONGER} fixes of " in message


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
def test_the_refusal_of_an_end_names_the_lines_of_the_step(tmp_path, what, end):
    before, after = step_lines(end)
    message = refusal(damaged(tmp_path, end_rows(end, LONGER), what))
    assert f"from line {before} to line {after}" in message


@pytest.mark.parametrize(("what", "far"), [("position", "3.3"), ("altitude", "2500 m")])
def test_the_refusal_of_an_end_says_how_far_the_step_is(tmp_path, what, far):
    # 0.03 degrees of latitude is 3.34 km; the fixes' own motion over 0.2 s at the landing is metres
    message = refusal(damaged(tmp_path, end_rows("last", LONGER), what))
    assert f"a step of {far}" in message


def test_an_end_longer_than_a_glitch_on_the_command_line_is_one_line_and_status_2(tmp_path, capsys):
    status, _, err = run(capsys, "track", damaged(tmp_path, end_rows("last", LONGER), "position"))
    assert status == 2
    assert "cut off by a step of" in one_line(err)


# -- velocity glitches in runs, and beside a recording gap --------------------------------------------------


#: How far the run's velD is off [m/s]: 100 m/s over 0.8 s is 13 g, while the altitude descends as before.
RUN_OFF = 100.0
#: How far the glitches beside a gap are off [m/s]: 40 m/s in 0.2 s is 20 g, in 0.4 s 10 g.
GAP_OFF = 40.0


@pytest.mark.parametrize("rows", [range(380, 383), range(380, 384)], ids=["3 fixes", "4 fixes"])
def test_a_run_of_velocity_glitches_the_altitude_does_not_follow_is_dropped_and_nothing_else(tmp_path, rows):
    # BASE's data rows 380 on are in its wingsuit flight, velD about 25 m/s
    _, lines = base_parts()
    path = written(
        tmp_path, [changed(row, "velD", RUN_OFF) if i in rows else row for i, row in enumerate(lines)], "v.CSV"
    )
    np.testing.assert_array_equal(read_track(path).utc, expected_times(rows))


def test_two_velocity_glitches_before_a_recording_gap_are_dropped_and_nothing_else(tmp_path):
    # BASE's data rows 338 and 339, the last before its 12.2-s gap
    glitches = [338, 339]
    track = read_track(gap_log(tmp_path, "velD", GAP_OFF, glitches))
    np.testing.assert_array_equal(track.utc, gap_times(glitches))


# -- runs of moderate velocity glitches: the path, over the whole run, does not follow them -------------------

#: A moderate glitch [m/s]: 30 m/s in 0.2 s is 15 g, but on a 5-Hz log it moves the altitude 3 to 6 m a step,
#: within three of the excerpt's stated vertical accuracies (about 0.9 m each); over a run of two, 12 m.
MODERATE = 30.0


@pytest.mark.parametrize("count", [2, 5, 10, GLITCH_RUN])
@pytest.mark.parametrize(("column", "by"), [("velD", MODERATE), ("velD", -MODERATE), ("velN", MODERATE)])
def test_a_run_of_moderate_velocity_glitches_the_path_does_not_follow_is_dropped_and_nothing_else(
    tmp_path, column, by, count
):
    # kept, 2 to 20 readings of velD 30-60 m/s high made J3's peak vertical speed 86 to 116 m/s for 57
    rows = range(380, 380 + count)
    _, lines = base_parts()
    path = written(tmp_path, [changed(row, column, by) if i in rows else row for i, row in enumerate(lines)], "v.CSV")
    np.testing.assert_array_equal(read_track(path).utc, expected_times(rows))


def test_a_run_of_moderate_velocity_glitches_is_noted_as_a_velocity_its_path_does_not_follow(tmp_path):
    rows = range(380, 382)
    _, lines = base_parts()
    path = written(tmp_path, [changed(row, "velD", MODERATE) if i in rows else row for i, row in enumerate(lines)])
    notes = [n for n in read_track(path).notes if n.kind == "impossible"]
    assert [(n.rows, n.message.split(" (first:")[0]) for n in notes] == [
        (2, "2 rows dropped with a velocity its path does not follow")
    ]


@pytest.mark.parametrize("count", [5, GLITCH_RUN])
@pytest.mark.parametrize("by", [20.0, -20.0])
def test_a_run_of_velocity_readings_stepped_within_11_g_the_path_does_not_follow_is_dropped(tmp_path, by, count):
    # 20 m/s in 0.2 s is 10 g, within a body's reach, so no step of the velocity told the run: kept, 20 readings
    # 20 m/s fast made J3's peak vertical speed 74.6 m/s for 56.8; over the run the altitude is 80 m off them
    rows = range(380, 380 + count)
    _, lines = base_parts()
    path = written(tmp_path, [changed(row, "velD", by) if i in rows else row for i, row in enumerate(lines)], "v.CSV")
    np.testing.assert_array_equal(read_track(path).utc, expected_times(rows))
