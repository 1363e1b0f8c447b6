"""An altitude or a velocity glitch beside a recording gap is dropped, and a real change across a gap is kept.

Across a recording gap a glitch can be within a body's reach of the fix
across the gap: an altitude 3000 m above the fix 12.2 s before it is
246 m/s, under the 500 m/s no body flies faster than, and a velocity
100 m/s off it is 0.8 g, under 11 g. Only the fix on the glitch's other
side, 0.2 s away, tells it. Kept, the altitude glitch made the log's note
say its altitude changes 6.2 times as fast as velD. The damaged logs are
the Loen BASE log's rows with a 12.2-s gap cut out of its wingsuit flight;
what is expected is read from its rows here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.tracks import TrackNote, read_track
from tests.test_log_edges import base_parts, written
from tests.test_log_replay_gap import COLUMNS, GAP, cell, fix_times, stamp

#: The glitches: 1 to 3 fixes right after the gap (data rows 400 on), 1 to 3 right before it (to data row 339).
GLITCHES = [[400], [400, 401], [400, 401, 402], [339], [338, 339], [337, 338, 339]]
IDS = ["1 after", "2 after", "3 after", "1 before", "2 before", "3 before"]
#: How far the altitude glitches are raised [m]: 3000 m in 0.2 s is 15 km/s, in 12.2 s 246 m/s.
RAISED = 3000.0
#: How far the velocity glitches are off [m/s]: 100 m/s in 0.2 s is 51 g, in 0.4 s 25 g, in 12.2 s 0.8 g.
OFF = 100.0


def changed(row: str, column: str, by: float) -> str:
    """A data row with its value in `column` changed by `by`."""
    parts = row.split(",")
    j = COLUMNS.index(column)
    parts[j] = f"{float(parts[j]) + by:.3f}"
    return ",".join(parts)


def gap_log(folder: Path, column: str, by: float, glitches: list[int] | range) -> Path:
    """BASE without the rows of GAP, its data rows `glitches` with `column` changed by `by`."""
    _, rows = base_parts()
    kept = [changed(row, column, by) if i in glitches else row for i, row in enumerate(rows) if i not in GAP]
    return written(folder, kept, "gap.CSV")


def expected_times(glitches: list[int]) -> np.ndarray:
    """The UTC times of BASE's usable fixes, without the rows of GAP or `glitches`."""
    _, rows = base_parts()
    return fix_times([row for i, row in enumerate(rows) if i not in GAP and i not in glitches])


def dropped_note(notes: tuple[TrackNote, ...], what: str) -> str:
    """The one note of rows dropped `what`."""
    (note,) = [note.message for note in notes if what in note.message]
    return note


# -- an altitude glitch beside a gap ------------------------------------------------------------------------


@pytest.mark.parametrize("glitches", GLITCHES, ids=IDS)
def test_an_altitude_glitch_beside_a_recording_gap_is_dropped_and_nothing_else(tmp_path, glitches):
    track = read_track(gap_log(tmp_path, "hMSL", RAISED, glitches))
    np.testing.assert_array_equal(track.utc, expected_times(glitches))


@pytest.mark.parametrize("glitches", [[400], [339]], ids=["after", "before"])
def test_an_altitude_glitch_beside_a_recording_gap_leaves_no_mismatch_note(tmp_path, glitches):
    # kept, the glitch was the least-squares scale of the altitude's rate on velD: 6.237 after, -7.139 before
    track = read_track(gap_log(tmp_path, "hMSL", RAISED, glitches))
    assert [note.message for note in track.notes if note.kind == "mismatch"] == []


@pytest.mark.parametrize(("glitch", "far", "other"), [(400, "after", 339), (339, "before", 400)])
def test_an_altitude_glitch_beside_a_recording_gap_is_noted_by_the_fix_it_is_too_far_from(tmp_path, glitch, far, other):
    # the fix across the gap is within 500 m/s of the glitch; the fix on its other side, 0.2 s away, is not, and
    # is as far from the one across the gap as their rows' altitudes say
    _, rows = base_parts()
    near = glitch + 1 if far == "after" else glitch - 1
    apart = abs(float(cell(rows[near], "hMSL")) - float(cell(rows[other], "hMSL")))
    across = "before" if far == "after" else "after"
    note = dropped_note(read_track(gap_log(tmp_path, "hMSL", RAISED, [glitch])).notes, "no logger can record")
    assert note.endswith(f"faster than 500 m/s from the one {far}, which is {apart:.0f} m from the one {across})")


# -- a velocity glitch beside a gap -------------------------------------------------------------------------


@pytest.mark.parametrize("column", ["velN", "velE", "velD"])
@pytest.mark.parametrize("glitches", [[400], [400, 401], [339], [338, 339]], ids=IDS[:2] + IDS[3:5])
def test_a_velocity_glitch_beside_a_recording_gap_is_dropped_and_nothing_else(tmp_path, column, glitches):
    track = read_track(gap_log(tmp_path, column, OFF, glitches))
    np.testing.assert_array_equal(track.utc, expected_times(glitches))


def test_a_velocity_glitch_after_a_recording_gap_is_noted_by_the_fix_after_it(tmp_path):
    # line 343 is data row 400 with the 60 rows of GAP cut out before it; the positions' rate is taken from it to
    # the fix after it, line 344, not across the gap
    _, rows = base_parts()
    apart = abs(float(cell(rows[401], "velN")) - float(cell(rows[339], "velN")))
    note = dropped_note(read_track(gap_log(tmp_path, "velN", OFF, [400])).notes, "no body reaches")
    said = (
        f"more than 11 g changes a velocity in the time from the one after, which is {apart:.1f} m/s off the one "
        "before, and the positions' rate north from line 343 to 344 is"
    )
    assert said in note


# -- a real change across a gap: kept -----------------------------------------------------------------------


#: Stretches of BASE cut out: its opening (deploy at data row 459), its landing (data row 700).
REAL_GAPS = {"opening": range(440, 480), "landing": range(600, 720)}


@pytest.mark.parametrize("cut", REAL_GAPS)
def test_an_opening_or_a_landing_in_a_recording_gap_keeps_every_fix(tmp_path, cut):
    # the velocity falls from free flight to a canopy's, or to rest, across the gap, and stays there
    _, rows = base_parts()
    kept = [row for i, row in enumerate(rows) if i not in REAL_GAPS[cut]]
    np.testing.assert_array_equal(read_track(written(tmp_path, kept, "cut.CSV")).utc, fix_times(kept))


@pytest.mark.parametrize("rise", [150.0, RAISED])
def test_an_altitude_step_across_a_recording_gap_that_the_fixes_after_it_keep_is_kept(tmp_path, rise):
    # within 500 m/s of the fix before the gap, and the fixes after it agree with each other: the step may be
    # real, and nothing says which side of it is wrong
    _, rows = base_parts()
    after = range(GAP.stop, len(rows))
    track = read_track(gap_log(tmp_path, "hMSL", rise, after))
    np.testing.assert_array_equal(track.utc, expected_times([]))


def test_an_altitude_step_across_a_recording_gap_keeps_its_fixes_beside_a_glitch_after_it(tmp_path):
    # the fixes after the gap 150 m higher, and the fourth of them (data row 403) 3000 m higher still: the glitch,
    # 0.2 s from a fix on either side, is dropped, and the fixes between the gap and it are kept
    _, rows = base_parts()
    kept = [
        changed(row, "hMSL", 150.0 + (RAISED if i == 403 else 0.0)) if i >= GAP.stop else row
        for i, row in enumerate(rows)
        if i not in GAP
    ]
    track = read_track(written(tmp_path, kept, "step.CSV"))
    np.testing.assert_array_equal(track.utc, expected_times([403]))


def test_the_cut_log_has_the_gap_the_glitches_are_beside():
    # the gap is 12.2 s: data row 339's stamp to data row 400's
    _, rows = base_parts()
    gap = (stamp(cell(rows[GAP.stop], "time")) - stamp(cell(rows[GAP.start - 1], "time"))) / np.timedelta64(1, "ms")
    assert gap == 12200
