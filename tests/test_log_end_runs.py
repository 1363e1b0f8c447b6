"""A glitch's run at an end of a log is dropped, and two recordings in blocks or 30 m apart are refused.

A run of a few fixes at a log's end, or at its first valid fixes, moved
3.3 km or raised 2500 m, is as far from the fixes beside it as a glitch in
the middle of the log; kept, it is a spike on the map, and near the
landing it makes the positions look as if they contradicted velN/velE.
Two recordings interleaved in blocks of time are runs of fixes that the
log leaves and comes back to, longer than a receiver's glitch: dropped as
glitches, each recording would lose its blocks to the other's. A copy of a
log 30 m higher and 0.1 s later, interleaved row by row, is 300 m/s from
it, under the 500 m/s a receiver records, but no body's path bends 30 m
off the line between two fixes 0.2 s apart. The damaged logs are the Loen
BASE log's rows; what is expected is read from its rows here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import GLITCH_RUN, read_track
from tests.test_log_edges import DATA, base_parts, written
from tests.test_log_gap_spikes import changed, dropped_note
from tests.test_log_interleaved import NORTH, moved
from tests.test_log_replay_gap import fix_times, stamp, usable
from tests.test_tracks_cli import one_line, run

#: How far the altitude glitches are raised [m]: 2500 m in 0.2 s is 12.5 km/s.
RAISED = 2500.0
#: BASE's data row of its landing (as tests/test_log_gap_spikes.py has it).
LANDING = 700


def glitched(row: str, what: str) -> str:
    """Data row `row` with its position moved 3.3 km north (`what` ``"position"``) or its altitude raised."""
    return moved(row, 0.0, NORTH) if what == "position" else changed(row, "hMSL", RAISED)


def end_rows(end: str, length: int) -> range:
    """BASE's first `length` usable data rows (`end` ``"first"``: its data row 0 is no usable fix) or its last."""
    _, rows = base_parts()
    if end == "last":
        return range(len(rows) - length, len(rows))
    first = next(i for i, row in enumerate(rows) if usable(row))
    return range(first, first + length)


def damaged(folder: Path, rows: range, what: str, kept: int | None = None) -> Path:
    """BASE's first `kept` data rows (all without it), its data rows `rows` glitched as `what` says."""
    _, lines = base_parts()
    lines = lines[:kept]
    return written(folder, [glitched(row, what) if i in rows else row for i, row in enumerate(lines)], "end.CSV")


def expected_times(rows: range, kept: int | None = None) -> np.ndarray:
    """The UTC times of BASE's usable fixes among its first `kept` data rows, without `rows`."""
    _, lines = base_parts()
    return fix_times([row for i, row in enumerate(lines[:kept]) if i not in rows])


def line(row: int) -> int:
    """The file's line number of data row `row`: the header and units rows come first."""
    return row + 3


# -- a run at an end of the log: dropped ---------------------------------------------------------------------


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
@pytest.mark.parametrize("length", [3, 10, GLITCH_RUN])
def test_a_run_of_glitches_at_an_end_of_the_log_is_dropped_and_nothing_else(tmp_path, what, end, length):
    rows = end_rows(end, length)
    track = read_track(damaged(tmp_path, rows, what))
    np.testing.assert_array_equal(track.utc, expected_times(rows))


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
def test_a_run_of_glitches_at_an_end_is_counted_from_its_first_line(tmp_path, what, end):
    rows = end_rows(end, 3)
    note = dropped_note(read_track(damaged(tmp_path, rows, what)).notes, "no logger can record")
    assert note.startswith(f"3 rows dropped with a value no logger can record (first: line {line(rows[0])}: {what} ")


@pytest.mark.parametrize("what", ["position", "altitude"])
@pytest.mark.parametrize("end", ["first", "last"])
def test_a_run_of_glitches_at_an_end_is_noted_by_the_fix_on_its_one_side(tmp_path, what, end):
    # the fix beside the run: the one before it at the log's end, the one after it at the first valid fixes
    rows = end_rows(end, 3)
    _, lines = base_parts()
    side, way = (rows[0] - 1, "before") if end == "last" else (rows[-1] + 1, "after")
    seconds = abs(stamp(lines[side].split(",")[0]) - stamp(lines[rows[0]].split(",")[0])) / np.timedelta64(1, "s")
    note = dropped_note(read_track(damaged(tmp_path, rows, what)).notes, "no logger can record")
    assert f" the fix {seconds:.1f} s {way}: faster than 500 m/s from it)" in note


@pytest.mark.parametrize("what", ["position", "altitude"])
def test_a_run_of_glitches_at_the_end_of_a_log_cut_at_the_landing_leaves_the_rest_read(tmp_path, what):
    # kept, three positions 3.3 km off put the positions 86 % off velN/velE, and the log is refused as velN/velE
    # they contradict; three altitudes 2500 m up are a spike at the landing
    rows = range(LANDING - 3, LANDING)
    track = read_track(damaged(tmp_path, rows, what, kept=LANDING))
    np.testing.assert_array_equal(track.utc, expected_times(rows, kept=LANDING))


def test_a_run_of_glitches_at_the_end_of_a_log_cut_at_the_landing_leaves_no_mismatch_note(tmp_path):
    track = read_track(damaged(tmp_path, range(LANDING - 3, LANDING), "position", kept=LANDING))
    assert [note.message for note in track.notes if note.kind == "mismatch"] == []


def test_a_glitch_run_as_long_as_a_glitch_is_inside_the_log_is_dropped(tmp_path):
    rows = range(400, 400 + GLITCH_RUN)
    track = read_track(damaged(tmp_path, rows, "position"))
    np.testing.assert_array_equal(track.utc, expected_times(rows))


# -- runs longer than a glitch, or many: two recordings, refused ---------------------------------------------


def blocks(folder: Path, rows: int) -> Path:
    """BASE with every other block of `rows` data rows moved 3.3 km north: two places, on one clock, in turns."""
    _, lines = base_parts()
    return written(folder, [moved(row, 0.0, NORTH) if (i // rows) % 2 else row for i, row in enumerate(lines)])


def refusal(path: Path) -> str:
    """The message read_track refuses `path` with."""
    with pytest.raises(ParameterError) as info:
        read_track(path)
    return str(info.value)


#: Blocks of 2, 5 and 10 s of BASE's 5-Hz fixes: 10 fixes each, a glitch's length but many of them, and longer.
BLOCKS = [10, 25, 50]


@pytest.mark.parametrize("rows", BLOCKS)
def test_two_places_in_blocks_are_refused_as_two_recordings(tmp_path, rows):
    # dropped as glitches, each place's blocks between the other's: 830, 775 and 700 of the 864 fixes
    message = refusal(blocks(tmp_path, rows))
    assert message.startswith("log: ")
    assert "two recordings interleaved into one file; give each its own file" in message


@pytest.mark.parametrize("rows", BLOCKS)
def test_the_refusal_of_blocks_says_how_long_the_runs_are(tmp_path, rows):
    # every run the log leaves and comes back to is one whole block
    assert f" runs of {rows} fixes" in refusal(blocks(tmp_path, rows))


def test_a_run_longer_than_a_glitch_inside_the_log_is_refused_naming_its_length(tmp_path):
    # 10 s of fixes 3.3 km off, the log on both sides of it: no receiver's glitch, and not dropped as one
    _, lines = base_parts()
    usable_fixes = int(sum(usable(row) for row in lines))
    message = refusal(damaged(tmp_path, range(400, 450), "position"))
    assert (
        f"the positions jump back and forth between two places: 50 of {usable_fixes} fixes, in 1 run of 50 fixes "
        f"(a receiver's glitch is at most {GLITCH_RUN})"
    ) in message


def test_two_places_in_blocks_on_the_command_line_are_one_line_and_status_2(tmp_path, capsys):
    status, _, err = run(capsys, "track", blocks(tmp_path, 25))
    assert status == 2
    assert "two recordings interleaved into one file" in one_line(err)


# -- two recordings 30 m apart in altitude, row by row: refused ----------------------------------------------


#: How much higher the second recording is [m], and how much later [s].
HIGHER = 30.0
LATER = 0.1


def raised_copy(folder: Path, rows: range | None = None) -> Path:
    """BASE and a copy of its data rows `rows` (all without it) HIGHER m up and LATER s on, in one file by time."""
    _, lines = base_parts()
    copied = lines if rows is None else lines[rows.start : rows.stop]
    copy = [changed(moved(row, LATER, 0.0), "hMSL", HIGHER) for row in copied]
    merged = sorted(lines + copy, key=lambda row: np.datetime64(row.split(",", 1)[0].rstrip("Z")))
    return written(folder, merged, "raised.CSV")


def test_two_recordings_30_m_apart_interleaved_are_refused_as_such(tmp_path):
    message = refusal(raised_copy(tmp_path))
    assert "the altitude jumps back and forth between two levels" in message


def test_the_refusal_of_two_levels_says_how_far_apart_they_are(tmp_path):
    # each recording's fixes are 30 m from the other's on both sides (the copy's own row 0.1 s before it), of
    # twice BASE's usable fixes
    _, lines = base_parts()
    fixes = 2 * int(sum(usable(row) for row in lines))
    assert f"of {fixes} fixes are {HIGHER:g} m (median) above or below both fixes beside them" in refusal(
        raised_copy(tmp_path)
    )


def test_a_few_rows_copied_30_m_higher_are_no_two_recordings(tmp_path):
    # four copies among BASE's rows: fewer fixes away than a log needs
    track = read_track(raised_copy(tmp_path, range(400, 404)))
    assert not any("interleaved" in note.message for note in track.notes)


# -- real logs: nothing in them is a glitch ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["skyderby-loen-jump.CSV", "skyderby-fs2-excerpt.CSV", "skyderby-warmup-excerpt.CSV"])
def test_the_shipped_logs_have_no_fix_dropped_as_a_glitch(name):
    # a wingsuit BASE jump, a wingsuit skydive's flight, opening and landing, a warm-up on the ground: no step of
    # theirs is one no body makes
    assert [note.message for note in read_track(DATA / name).notes if note.kind == "impossible"] == []
