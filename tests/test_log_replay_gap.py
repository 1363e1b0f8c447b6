"""Rows of a log written again are repeats, and a glitch beside a recording gap is dropped.

A block of rows written a second time, as they were, steps back in time
and runs on as a clock set back does; taken for one, it would have every
later time moved on by the time the altitude's change across the step
takes to descend, though the altitude rises there. A position glitch just
after (or before) a recording gap is within a body's reach of the fix
across the gap, and only the fix on its other side tells it. The damaged
logs are the Loen BASE log's rows; what is expected is read from its rows
here.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.phases import find_jumps
from paratrooper.logs.tracks import QUALITY, read_track
from tests.test_log_edges import base_parts, shifted, written
from tests.test_log_interleaved import NORTH, moved

#: BASE's columns, as its header names them.
COLUMNS = "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,gpsFix,numSV".split(",")


def cell(row: str, name: str) -> str:
    """The cell of data row `row` in column `name`."""
    return row.split(",")[COLUMNS.index(name)]


def stamp(text: str) -> np.datetime64:
    """A UTC time as the log writes it (``2017-06-05T08:02:19.40Z``), to the millisecond."""
    return np.datetime64(text.rstrip("Z"), "ms")


def usable(row: str) -> bool:
    """Whether a data row is a usable fix by the reader's default limits (its first row is not: vAcc 65.7 m)."""
    return (
        cell(row, "gpsFix") in ("3", "4")
        and int(cell(row, "numSV")) >= QUALITY["min_satellites"]
        and float(cell(row, "hAcc")) <= QUALITY["max_h_acc"]
        and float(cell(row, "vAcc")) <= QUALITY["max_v_acc"]
        and float(cell(row, "sAcc")) <= QUALITY["max_s_acc"]
    )


def fix_times(rows: list[str]) -> np.ndarray:
    """The UTC times stamped on the usable rows, in their order."""
    return np.array([stamp(cell(row, "time")) for row in rows if usable(row)], dtype="datetime64[ms]")


# -- rows written again: dropped as repeats, no time moved ---------------------------------------------------

#: Where a block of rows is written again (after data row `at`) and how many rows: BASE's exit is at data
#: row 298, its deploy at 459 and its landing at 700; in the wingsuit's flight, under the canopy, on the ground
#: before the exit, and over the landing.
REPLAYS = [(400, 10), (400, 30), (500, 10), (200, 10), (720, 30)]


def replayed(folder: Path, at: int, count: int) -> Path:
    """BASE with its `count` data rows before data row `at` written again, as they were, after them."""
    _, rows = base_parts()
    return written(folder, rows[:at] + rows[at - count :], "replayed.CSV")


@pytest.mark.parametrize(("at", "count"), REPLAYS)
def test_rows_written_again_leave_every_fix_at_its_own_time(tmp_path, at, count):
    # as a clock set back, every time after the block would be twice its length late in the flight (1.8 s for
    # 10 rows), and the log refused on the ground
    _, rows = base_parts()
    track = read_track(replayed(tmp_path, at, count))
    np.testing.assert_array_equal(track.utc, fix_times(rows))


@pytest.mark.parametrize(("at", "count"), REPLAYS)
@pytest.mark.parametrize("phase", ["deploy", "landing"])
def test_rows_written_again_leave_the_phases_at_their_fixes_stamps(tmp_path, at, count, phase):
    # the deploy and the landing are at fixes: each is the UTC stamped on the row of its altitude
    _, rows = base_parts()
    moment = getattr(find_jumps(read_track(replayed(tmp_path, at, count)))[0], phase)
    (row,) = [row for row in rows if float(cell(row, "hMSL")) == moment.altitude]
    assert stamp(moment.time) == stamp(cell(row, "time"))


@pytest.mark.parametrize(("at", "count"), REPLAYS)
def test_rows_written_again_are_no_clock_set_back(tmp_path, at, count):
    track = read_track(replayed(tmp_path, at, count))
    assert [note.message for note in track.notes if note.kind == "clock"] == []


@pytest.mark.parametrize(("at", "count"), REPLAYS)
def test_rows_written_again_are_noted_as_dropped(tmp_path, at, count):
    # the last of them repeats the time of the row before the block; the others go back in time
    track = read_track(replayed(tmp_path, at, count))
    said = {note.kind: note.message for note in track.notes}
    assert said["out_of_order"] == f"{count - 1} rows go back in time: dropped (first: line {at + 3})"


def written_again_higher(folder: Path) -> Path:
    """BASE with its 30 data rows before data row 400 written again after them, their altitudes 1 cm higher."""
    _, rows = base_parts()
    again = []
    for row in rows[370:400]:
        parts = row.split(",")
        parts[COLUMNS.index("hMSL")] = f"{float(parts[COLUMNS.index('hMSL')]) + 0.01:.3f}"
        again.append(",".join(parts))
    return written(folder, rows[:400] + again + rows[400:], "again.CSV")


def test_rows_written_again_but_not_as_they_were_are_refused_naming_the_line(tmp_path):
    # no repeats, and across the step back the altitude rises 125.2 m (30 rows of a 19-to-25-m/s flight), 70 times
    # the two fixes' stated vertical accuracies (0.904 and 0.881 m), while it descends on both sides: counted as
    # 5.7 s of descent, it would make every later time 11.5 s late
    with pytest.raises(ParameterError) as info:
        read_track(written_again_higher(tmp_path))
    assert "the clock goes back by 5.8 s at line 403 (after line 402)" in str(info.value)


def test_rows_written_again_but_not_as_they_were_are_refused_saying_the_altitude_rises(tmp_path):
    _, rows = base_parts()
    rise = float(cell(rows[370], "hMSL")) + 0.01 - float(cell(rows[399], "hMSL"))
    with pytest.raises(ParameterError) as info:
        read_track(written_again_higher(tmp_path))
    assert f"the altitude, rising {rise:.1f} m across the step while descending on both sides" in str(info.value)


def test_rows_written_again_but_not_as_they_were_are_refused_in_one_line_about_the_log(tmp_path):
    with pytest.raises(ParameterError) as info:
        read_track(written_again_higher(tmp_path))
    assert (info.value.parameter, "\n" in str(info.value)) == ("log", False)


@pytest.mark.parametrize("seconds", [-30, 30])
def test_a_clock_note_gives_the_altitudes_change_with_its_sign(tmp_path, seconds):
    # BASE stamped `seconds` later from data row 400 on: across the step the altitude falls, from row 399's to 400's
    _, rows = base_parts()
    change = float(cell(rows[400], "hMSL")) - float(cell(rows[399], "hMSL"))
    (note,) = [note.message for note in read_track(shifted(tmp_path, seconds)).notes if note.kind == "clock"]
    assert f"the altitude changes by {change:+.1f} m" in note


# -- a glitch beside a recording gap: dropped, whichever side of it -----------------------------------------

#: The data rows cut out of BASE's flight: 12.2 s without a fix (t = 67.8 to 80.0 s), over which a body at
#: MAX_SPEED flies 6.1 km, further than the glitches' 3.3 km.
GAP = range(340, 400)


def gap_glitched(folder: Path, glitches: list[int]) -> Path:
    """BASE without the rows of GAP, its data rows `glitches` moved 3.3 km north, their times as logged."""
    _, rows = base_parts()
    kept = [moved(row, 0.0, NORTH) if i in glitches else row for i, row in enumerate(rows) if i not in GAP]
    return written(folder, kept, "gap.CSV")


#: The glitches: none, 1 to 3 fixes right after the gap, 1 to 3 right before it.
GLITCHES = [[], [400], [400, 401], [400, 401, 402], [339], [338, 339], [337, 338, 339]]


@pytest.mark.parametrize(
    "glitches", GLITCHES, ids=["none", "1 after", "2 after", "3 after", "1 before", "2 before", "3 before"]
)
def test_a_glitch_beside_a_recording_gap_is_dropped_and_nothing_else(tmp_path, glitches):
    # kept, 3.3 km off the track, the glitches would be the path a fit is held to
    _, rows = base_parts()
    expected = fix_times([row for i, row in enumerate(rows) if i not in GAP and i not in glitches])
    np.testing.assert_array_equal(read_track(gap_glitched(tmp_path, glitches)).utc, expected)


@pytest.mark.parametrize(("glitches", "line", "far"), [([400], 343, "after"), ([339], 342, "before")])
def test_a_glitch_beside_a_recording_gap_is_noted_by_the_fix_it_is_too_far_from(tmp_path, glitches, line, far):
    # line 343 is data row 400 with the 60 rows of GAP cut out before it, line 342 data row 339
    other = "before" if far == "after" else "after"
    track = read_track(gap_glitched(tmp_path, glitches))
    (note,) = [note.message for note in track.notes if "no logger can record" in note.message]
    said = (
        rf"line {line}: position [0-9.]+ km from the fix [0-9.]+ s before and [0-9.]+ km from the fix [0-9.]+ s "
        rf"after: faster than 500 m/s from the one {far}, which is [0-9.]+ km from the one {other}\)$"
    )
    assert re.search(said, note), note


@pytest.mark.parametrize(
    ("separated", "said"),
    [
        (True, "gliding under the canopy fit's wind, at the canopy fit's airspeed, flying the log's headings"),
        (
            False,
            "gliding under the free fall's lowest wind (the canopy fit did not separate wind and airspeed), at the "
            "median of the log's ground speeds less that wind, flying the log's headings",
        ),
    ],
    ids=["separated", "not separated"],
)
def test_a_scenarios_canopy_is_said_as_the_replay_makes_it(separated, said):
    # measured before: J3's scenario said "at the canopy fit's airspeed ... under the canopy fit's wind", which
    # its canopy fit did not give (wind and airspeed not separated)
    from types import SimpleNamespace

    from paratrooper.logs.fit import Estimate
    from paratrooper.logs.replay import canopy_said

    value = Estimate(5.0, 0.1) if separated else None
    canopy = SimpleNamespace(wind_north=value, wind_east=value, airspeed=value)
    assert canopy_said(canopy).startswith(said)
