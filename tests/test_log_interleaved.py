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
    assert "position 3.34 km from the fix 0.1 s before and 3.35 km from the one 0.1 s after" in note.message


def test_the_shipped_log_has_no_fix_away():
    # 864 of its 865 rows: one is a poor fix
    assert read_track(BASE).t.size == 864
