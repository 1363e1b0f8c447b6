"""Two recordings interleaved row by row 30 m apart horizontally are refused as two recordings.

A copy of a log 30 m east and 0.1 s later is 300 m/s from it, under the
500 m/s a receiver records, so no fix is a step no body makes; but no
body's path bends 30 m off the line between two fixes 0.2 s apart (11 g
bends it 0.54 m), as for a copy 30 m higher. Read as one log, the track
zigzags 30 m every 0.1 s. The damaged logs are the Loen BASE log's rows;
what is expected is read from its rows here, the distances along the WGS84
ellipsoid by geographiclib.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import read_track
from tests.test_log_edges import BASE, base_parts, written
from tests.test_tracks_cli import one_line, run

#: How far the second recording is [m], and how much later [s].
APART = 30.0
LATER = 0.1
#: The copy's direction from the log [degrees clockwise from north].
BEARINGS = {"east": 90.0, "north": 0.0}


def shifted(row: str, bearing: float) -> str:
    """A FlySight 1 data row stamped LATER s on and APART m further along `bearing` [°]."""
    stamp, lat, lon, rest = row.split(",", 3)
    when = np.datetime64(stamp.rstrip("Z")) + np.timedelta64(round(LATER * 1000), "ms")
    there = Geodesic.WGS84.Direct(float(lat), float(lon), bearing, APART)
    return f"{np.datetime_as_string(when, unit='ms')}Z,{there['lat2']:.7f},{there['lon2']:.7f},{rest}"


def copied(folder: Path, bearing: float, rows: range | None = None) -> Path:
    """BASE and a copy of its data rows `rows` (all without it) shifted, in one file sorted by time."""
    _, lines = base_parts()
    copy = [shifted(row, bearing) for row in (lines if rows is None else lines[rows.start : rows.stop])]
    merged = sorted(lines + copy, key=lambda row: np.datetime64(row.split(",", 1)[0].rstrip("Z")))
    return written(folder, merged, "near.CSV")


def refusal(path: Path) -> str:
    """The message read_track refuses `path` with."""
    with pytest.raises(ParameterError) as info:
        read_track(path)
    return str(info.value)


@pytest.mark.parametrize("bearing", BEARINGS.values(), ids=BEARINGS.keys())
def test_a_copy_30_m_away_interleaved_is_refused_as_two_recordings(tmp_path, bearing):
    message = refusal(copied(tmp_path, bearing))
    assert "two recordings interleaved into one file; give each its own file" in message


@pytest.mark.parametrize("bearing", BEARINGS.values(), ids=BEARINGS.keys())
def test_the_refusal_of_a_copy_30_m_away_says_the_positions_jump(tmp_path, bearing):
    assert "the positions jump back and forth between two places" in refusal(copied(tmp_path, bearing))


def test_the_refusal_of_a_copy_30_m_away_counts_both_recordings_fixes(tmp_path):
    # the copy of BASE's poor first row is as poor, and dropped with it
    fixes = 2 * read_track(BASE).t.size
    assert f" of {fixes} fixes are " in refusal(copied(tmp_path, BEARINGS["east"]))


def said_apart(message: str) -> float:
    """The median distance [m] of the fixes away from the line between their neighbours that `message` says."""
    found = re.search(r"fixes are ([0-9.]+) km \(median\) from the fixes on both sides of them", message)
    assert found, message
    return float(found.group(1)) * 1000.0


def base_steps() -> np.ndarray:
    """The distances [m] between BASE's successive usable rows (its first, a poor fix, left out)."""
    _, lines = base_parts()
    places = [(float(row.split(",")[1]), float(row.split(",")[2])) for row in lines[1:]]
    return np.array([Geodesic.WGS84.Inverse(*a, *b)["s12"] for a, b in zip(places[:-1], places[1:], strict=False)])


def test_the_refusal_of_a_copy_30_m_away_says_it_is_at_most_30_m_off(tmp_path):
    # each fix is APART from its own row or copy, which is an end of the segment between its neighbours; the
    # message's three digits are 0.05 m at 30 m
    assert said_apart(refusal(copied(tmp_path, BEARINGS["east"]))) <= APART + 0.05


def test_the_refusal_of_a_copy_30_m_away_says_it_is_30_m_less_a_step_off(tmp_path):
    # the segment between a fix's neighbours is one step of the log long, APART from the fix at its nearer end:
    # the fix is no nearer than APART less that step; the median of those over the log
    assert said_apart(refusal(copied(tmp_path, BEARINGS["east"]))) >= APART - float(np.median(base_steps())) - 0.05


def test_eleven_rows_copied_30_m_east_are_refused(tmp_path):
    # 11 copies and the 12 rows around and between them: more than 1 % of the 875 fixes, and ten or more
    message = refusal(copied(tmp_path, BEARINGS["east"], range(400, 411)))
    assert "the positions jump back and forth between two places" in message


def test_a_few_rows_copied_30_m_east_are_no_two_recordings(tmp_path):
    # four copies among BASE's rows: fewer fixes away than a log needs
    track = read_track(copied(tmp_path, BEARINGS["east"], range(400, 404)))
    assert not any("interleaved" in note.message for note in track.notes)


def test_a_copy_30_m_away_on_the_command_line_exits_with_status_2(tmp_path, capsys):
    status, _, _ = run(capsys, "track", copied(tmp_path, BEARINGS["east"]))
    assert status == 2


def test_a_copy_30_m_away_on_the_command_line_says_two_recordings(tmp_path, capsys):
    _, _, err = run(capsys, "track", copied(tmp_path, BEARINGS["east"]))
    assert "two recordings interleaved into one file" in one_line(err)
