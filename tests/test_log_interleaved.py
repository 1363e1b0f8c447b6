"""Two recordings interleaved into one file are refused as such, not as velN/velE the positions contradict.

Two logs' rows merged by time under one header jump between two places from
one row to the next. The refusal said the positions and velN/velE disagree
and advised removing the velocity columns, which would have made a velocity
of positions alternating between two receivers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import read_track
from tests.test_log_edges import BASE, base_parts, written
from tests.test_log_rows_h import without

#: The second recording's place: 0.03 degrees of latitude north of the first, 3.3 km.
NORTH = 0.03


def moved(row: str, seconds: float, north: float) -> str:
    """A FlySight 1 data row stamped `seconds` later and `north` degrees of latitude further north."""
    stamp, lat, rest = row.split(",", 2)
    when = np.datetime64(stamp.rstrip("Z")) + np.timedelta64(round(seconds * 1000), "ms")
    return f"{np.datetime_as_string(when, unit='ms')}Z,{float(lat) + north:.7f},{rest}"


def interleaved(folder: Path, first: int, last: int) -> Path:
    """BASE with a copy of its data rows `first` to `last` 3.3 km north, each 0.1 s after its row."""
    _, rows = base_parts()
    copy = [moved(row, 0.1, NORTH) for row in rows[first:last]]
    merged = sorted(rows + copy, key=lambda row: np.datetime64(row.split(",", 1)[0].rstrip("Z")))
    return written(folder, merged)


@pytest.mark.parametrize(("first", "last"), [(0, 864), (300, 400), (400, 411)])
def test_two_recordings_interleaved_are_refused_as_such(tmp_path, first, last):
    with pytest.raises(ParameterError) as info:
        read_track(interleaved(tmp_path, first, last))
    message = str(info.value)
    assert message.startswith("log: ")
    assert "two recordings interleaved into one file" in message
    assert "remove the velN" not in message


def test_the_refusal_counts_the_fixes_away_and_says_how_far(tmp_path):
    # rows 300-399 copied: each copy is away from the two originals around it, each original from its copies
    with pytest.raises(ParameterError) as info:
        read_track(interleaved(tmp_path, 300, 400))
    assert "199 of 964 fixes are 3.34 km (median) from the fixes on both sides of them" in str(info.value)


def test_fewer_fixes_away_than_a_log_needs_are_glitches_each_dropped(tmp_path):
    # four copies 0.1 s after their rows: seven fixes away from both neighbours, the copies and the three
    # originals between them, fewer than MIN_READABLE; the copies are dropped
    track = read_track(interleaved(tmp_path, 400, 404))
    assert not any("interleaved" in note.message for note in track.notes)
    np.testing.assert_array_equal(track.t, read_track(BASE).t)


def test_a_glitch_is_dropped_with_a_note_of_how_far_it_is(tmp_path):
    track = read_track(interleaved(tmp_path, 400, 401))
    (note,) = [n for n in track.notes if "no logger can record" in n.message]
    assert "position 3.34 km from the fix 0.1 s before and 3.35 km from the fix 0.1 s after" in note.message


def test_the_shipped_log_has_no_fix_away():
    # 864 of its 865 rows: one is a poor fix
    assert read_track(BASE).t.size == 864


def glitched(folder: Path, rows: range) -> Path:
    """BASE with its data rows `rows` moved 3.3 km north, their times as logged."""
    _, lines = base_parts()
    return written(folder, [moved(row, 0.0, NORTH) if i in rows else row for i, row in enumerate(lines)])


@pytest.mark.parametrize(
    "rows",
    [range(400, 402), range(400, 403), range(400, 410), range(864, 865), range(863, 865)],
    ids=["two", "three", "ten", "the last", "the last two"],
)
def test_glitches_in_a_row_or_at_the_end_are_dropped(tmp_path, rows):
    # measured before: runs of two or more, and the last fix, kept (a 3.3-km spike on the map, a false note)
    track = read_track(glitched(tmp_path, rows))
    np.testing.assert_array_equal(track.t, read_track(without(tmp_path, rows)).t)


def test_a_glitch_at_the_end_is_noted_by_its_one_side(tmp_path):
    track = read_track(glitched(tmp_path, range(864, 865)))
    (note,) = [n for n in track.notes if "no logger can record" in n.message]
    assert "line 867: position 3.34 km from the fix 0.2 s before: faster than 500 m/s from it" in note.message


def test_glitches_on_both_sides_of_a_gap_are_dropped(tmp_path):
    # rows 401-414 removed (2.8 s): the fixes either side of the gap moved north
    _, lines = base_parts()
    rows = [moved(row, 0.0, NORTH) if i in (400, 415) else row for i, row in enumerate(lines) if not 401 <= i < 415]
    track = read_track(written(tmp_path, rows))
    expected = read_track(without(tmp_path, range(400, 416)))
    np.testing.assert_array_equal(track.t, expected.t)


def test_two_recordings_on_one_clock_are_refused(tmp_path):
    # a copy of every row 3.3 km north at the same time: its rows were dropped as repeats of a time, and the
    # jump made of whichever row came first at each time (the poor fix is dropped before, with its copy)
    with pytest.raises(ParameterError) as info:
        read_track(interleaved_at(tmp_path, 0.0))
    message = str(info.value)
    assert "864 of 1728 rows repeat the time of the row before at another place, 3.34 km from it (median)" in message
    assert "two recordings on one clock merged into one file" in message


def test_rows_written_twice_as_they_were_are_repeats(tmp_path):
    _, rows = base_parts()
    track = read_track(written(tmp_path, sorted(rows + rows)))
    np.testing.assert_array_equal(track.t, read_track(BASE).t)


def interleaved_at(folder: Path, seconds: float) -> Path:
    """BASE and a copy of all its rows 3.3 km north, `seconds` later, in one file sorted by time."""
    _, rows = base_parts()
    merged = sorted(rows + [moved(row, seconds, NORTH) for row in rows], key=lambda r: r.split(",", 1)[0])
    return written(folder, merged)


def raised(folder: Path, rows: range, metres: float) -> Path:
    """BASE with the altitude (hMSL) of its data rows `rows` `metres` higher."""
    _, lines = base_parts()
    out = []
    for i, row in enumerate(lines):
        if i in rows:
            parts = row.split(",")
            parts[3] = f"{float(parts[3]) + metres:.3f}"
            row = ",".join(parts)
        out.append(row)
    return written(folder, out)


@pytest.mark.parametrize("metres", [800.0, -300.0])
def test_an_altitude_glitch_on_the_last_fix_is_dropped(tmp_path, metres):
    # measured before: kept, 800 m above the fix 0.2 s before it, with no note
    track = read_track(raised(tmp_path, range(864, 865), metres))
    np.testing.assert_array_equal(track.t, read_track(without(tmp_path, range(864, 865))).t)


def test_an_altitude_glitch_on_the_last_fix_is_noted_by_its_one_side(tmp_path):
    track = read_track(raised(tmp_path, range(864, 865), 800.0))
    (note,) = [n for n in track.notes if "no logger can record" in n.message]
    assert "m is 800 m above the fix 0.2 s before: faster than 500 m/s from it" in note.message
