"""Rows dated ahead one at a time, apart in the log: each dropped as a lone one is.

The first of two such rows, dated past the place of the second, was kept as
the log's latest time, and the log after the second refused as behind it (a
clock set back); two rows apart, the row between them was taken for the one
out of order.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.tracks import read_track
from tests.test_log_edges import base_parts, written
from tests.test_log_rows_h import without

# BASE's data rows 150 and 850 are at rest on the ground before the exit and after the landing, 400 to 402 in
# the wingsuit's flight: each pair of rows dated later by the seconds given
APART = [
    ((150, 3600), (850, 3600)),
    ((400, 3600), (402, 3600)),
    ((150, 3600), (152, 3600)),
    ((400, 3600), (700, 60)),
    ((150, 3600), (850, 60)),
]


def dated_later_each(folder: Path, moves: tuple[tuple[int, int], ...]) -> Path:
    """BASE with each data row of `moves` stamped its seconds later than logged, the others as logged."""
    _, lines = base_parts()
    out = list(lines)
    for row, seconds in moves:
        stamp, rest = out[row].split(",", 1)
        moved = np.datetime64(stamp.rstrip("Z")) + np.timedelta64(seconds, "s")
        out[row] = f"{np.datetime_as_string(moved, unit='ms')}Z,{rest}"
    return written(folder, out)


@pytest.mark.parametrize("moves", APART)
def test_rows_dated_ahead_apart_leave_the_times_of_the_log_without_them(tmp_path, moves):
    track = read_track(dated_later_each(tmp_path, moves))
    rows = [row for row, _ in moves]
    np.testing.assert_array_equal(track.t, read_track(without(tmp_path, rows)).t)


@pytest.mark.parametrize("moves", APART)
def test_rows_dated_ahead_apart_are_noted_as_out_of_order(tmp_path, moves):
    track = read_track(dated_later_each(tmp_path, moves))
    assert [n.message for n in track.notes if n.kind == "out_of_order"] == [
        f"2 rows go ahead in time of the rows on either side: dropped (first: line {min(r for r, _ in moves) + 3})"
    ]
