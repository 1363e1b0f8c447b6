"""Steps the logged velocity says the body did not make: blocks of another recording near by, velocity glitches.

A FlySight fix's altitude and velD are one GNSS solution, and so are its
position and velN/velE: over a step, the altitude changes by minus the
trapezoid of the two fixes' velD times the time between them, within their
stated accuracies and what 11 g changes the velocity in the step. Two
recordings interleaved in blocks 30 to 100 m apart step 150 to 500 m/s at
each block's edge, within the 500 m/s a receiver records, but the velocity
says the body moved a few metres. The damaged logs are the Loen BASE log's
rows (tests/data), changed here; what is expected is read from its rows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import synthetic_log
from tests.test_log_edges import base_parts, written
from tests.test_log_end_runs import damaged, end_rows
from tests.test_log_gap_spikes import changed
from tests.test_log_replay_gap import fix_times

#: The Loen log's data rows are 0.2 s apart, after its first (a poor fix, dropped): 5 rows a second.
RATE = 5
#: The changes of every other block: higher [m], or further north [m].
CHANGES = {"30 m higher": (30.0, 0.0), "100 m higher": (100.0, 0.0), "50 m north": (0.0, 50.0)}
#: Block lengths [s]: 10 to 150 fixes, each two to thirty times as long as a receiver's glitch can be but the first.
BLOCKS = [2.0, 10.0, 30.0]


def moved(row: str, up: float, north: float) -> str:
    """A FlySight 1 data row `up` m higher and `north` m further north (along the WGS84 ellipsoid)."""
    stamp, lat, lon, altitude, rest = row.split(",", 4)
    there = Geodesic.WGS84.Direct(float(lat), float(lon), 0.0, north)
    return f"{stamp},{there['lat2']:.7f},{there['lon2']:.7f},{float(altitude) + up:.3f},{rest}"


def blocks(folder: Path, seconds: float, change: tuple[float, float]) -> Path:
    """The Loen log with every other block of `seconds` of its data rows moved by `change` (up, north) [m]."""
    _, rows = base_parts()
    size = round(seconds * RATE)
    kept = [moved(row, *change) if (i // size) % 2 else row for i, row in enumerate(rows)]
    return written(folder, kept, "blocks.CSV")


def refusal(path: Path) -> ParameterError:
    """The error read_track refuses `path` with."""
    with pytest.raises(ParameterError) as info:
        read_track(path)
    return info.value


@pytest.mark.parametrize("seconds", BLOCKS)
@pytest.mark.parametrize("change", CHANGES.values(), ids=CHANGES.keys())
def test_blocks_of_another_recording_near_by_are_refused_as_two_recordings(tmp_path, change, seconds):
    message = str(refusal(blocks(tmp_path, seconds, change)))
    assert "two recordings interleaved into one file; give each its own file" in message


@pytest.mark.parametrize("change", CHANGES.values(), ids=CHANGES.keys())
def test_the_refusal_of_blocks_names_the_log(tmp_path, change):
    assert refusal(blocks(tmp_path, 10.0, change)).parameter == "log"


@pytest.mark.parametrize("change", CHANGES.values(), ids=CHANGES.keys())
def test_the_refusal_of_blocks_is_one_line(tmp_path, change):
    assert "\n" not in str(refusal(blocks(tmp_path, 10.0, change)))


@pytest.mark.parametrize(("change", "said"), [((100.0, 0.0), "100 m (median)"), ((0.0, 50.0), "0.05 km (median)")])
def test_the_refusal_of_blocks_says_how_far_they_are_off_the_logged_velocity(tmp_path, change, said):
    # each block's edge is the change, and the velocity logged on either side of it says the body moved on
    message = str(refusal(blocks(tmp_path, 10.0, change)))
    assert (
        f"{said} from the fixes on both sides of their runs, which agree, in steps off the logged velocity" in message
    )


def test_the_undamaged_log_reads_every_fix_but_its_poor_first(tmp_path):
    _, rows = base_parts()
    np.testing.assert_array_equal(read_track(written(tmp_path, rows)).utc, fix_times(rows[1:]))


def test_the_undamaged_log_has_no_step_off_its_velocity(tmp_path):
    _, rows = base_parts()
    assert not [n for n in read_track(written(tmp_path, rows)).notes if n.kind == "step"]


def test_the_undamaged_log_thinned_to_1_hz_reads_every_fix(tmp_path):
    _, rows = base_parts()
    thin = rows[1::RATE]
    np.testing.assert_array_equal(read_track(written(tmp_path, thin)).utc, fix_times(thin))


def test_one_block_as_long_as_the_log_either_side_of_it_is_kept(tmp_path):
    # 60-s blocks of the 173-s log: one block between two as long; which side is the log, no fix says
    _, rows = base_parts()
    np.testing.assert_array_equal(read_track(blocks(tmp_path, 60.0, (30.0, 0.0))).utc, fix_times(rows[1:]))


def test_one_block_as_long_as_the_log_either_side_of_it_is_noted(tmp_path):
    (note,) = [n for n in read_track(blocks(tmp_path, 60.0, (30.0, 0.0))).notes if n.kind == "step"]
    assert note.message.startswith("the altitude steps 2 times off the logged vertical speed")


def test_a_step_off_the_velocity_that_does_not_come_back_is_kept(tmp_path):
    # from data row 300 on, 30 m higher: a receiver's solution jumping as it reacquires
    _, rows = base_parts()
    kept = [moved(row, 30.0, 0.0) if i >= 300 else row for i, row in enumerate(rows)]
    np.testing.assert_array_equal(read_track(written(tmp_path, kept)).utc, fix_times(rows[1:]))


def test_a_step_off_the_velocity_that_does_not_come_back_is_noted_where_it_is(tmp_path):
    _, rows = base_parts()
    kept = [moved(row, 30.0, 0.0) if i >= 300 else row for i, row in enumerate(rows)]
    track = read_track(written(tmp_path, kept))
    (note,) = [n for n in track.notes if n.kind == "step"]
    # the step is from data row 299 to 300; the track's times start at data row 1
    assert (note.t_start, note.t_end) == (track.t[298], track.t[299])


@pytest.mark.parametrize("change", CHANGES.values(), ids=CHANGES.keys())
def test_a_glitch_of_10_fixes_near_by_and_back_is_dropped_and_nothing_else(tmp_path, change):
    # 2 s of another place, within a body's reach of the fixes either side, and back
    _, rows = base_parts()
    run = range(300, 310)
    kept = [moved(row, *change) if i in run else row for i, row in enumerate(rows)]
    expected = fix_times([row for i, row in enumerate(rows[1:], start=1) if i not in run])
    np.testing.assert_array_equal(read_track(written(tmp_path, kept)).utc, expected)


def test_a_glitch_of_10_fixes_near_by_and_back_is_noted_as_a_glitch_off_the_velocity(tmp_path):
    _, rows = base_parts()
    kept = [moved(row, 30.0, 0.0) if i in range(300, 310) else row for i, row in enumerate(rows)]
    (note,) = [n for n in read_track(written(tmp_path, kept)).notes if n.kind == "impossible"]
    assert note.message.startswith("10 rows dropped as a glitch off the logged velocity and back (first: line 303: ")


# -- a velocity glitch on a 1-Hz log: within 11 g over the 4 s across it, not followed by the altitude ---------

#: How far the glitch's velD is off [m/s]: 100 m/s changes the altitude's step by 100 m over 1 s, where 11 g
#: makes 27 m of it (A·Δt²/4) and the stated accuracies about 6 m; 11 g over the 4 s across it is 431 m/s.
OFF = 100.0
#: The glitch's fixes in the 1-Hz log: its seconds 80 to 82, in the wingsuit flight (velD about 20 m/s).
GLITCH = range(80, 83)


def thinned_glitch(folder: Path) -> tuple[Path, list[str]]:
    """The Loen log thinned to 1 Hz, velD of its fixes GLITCH raised by OFF, and the rows it holds."""
    _, rows = base_parts()
    thin = rows[1::RATE]
    return written(folder, [changed(row, "velD", OFF) if i in GLITCH else row for i, row in enumerate(thin)]), thin


def test_a_1_hz_velocity_glitch_the_altitude_does_not_follow_is_dropped_and_nothing_else(tmp_path):
    path, thin = thinned_glitch(tmp_path)
    expected = fix_times([row for i, row in enumerate(thin) if i not in GLITCH])
    np.testing.assert_array_equal(read_track(path).utc, expected)


def test_a_1_hz_velocity_glitch_is_noted(tmp_path):
    path, _ = thinned_glitch(tmp_path)
    (note,) = [n.message for n in read_track(path).notes if n.kind == "impossible"]
    assert note.startswith(f"{len(GLITCH)} rows dropped with a velocity its path does not follow")


# -- the altitude's refusals print metres as numbers are written ---------------------------------------------


def test_an_altitude_refusal_prints_metres_without_an_exponent(tmp_path):
    # the last LONGER fixes of test_log_end_runs' log 2500 m higher: a step of 2500 m, not "2.5e+03 m"
    message = str(refusal(damaged(tmp_path, end_rows("last", 25), "altitude")))
    assert "a step of 2500 m from line" in message


# -- noise as stated ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_a_log_with_noise_as_stated_loses_no_fix(tmp_path, seed):
    # white noise of the stated accuracies: a step's difference of two is 4.2 of its standard deviations
    # from the bound of 3 accuracies on each fix
    log = synthetic_log(seed=seed)
    path = tmp_path / "noise.CSV"
    path.write_text(log.text, encoding="utf-8")
    assert read_track(path).t.size == log.truth["t"].size


@pytest.mark.parametrize("seed", range(3))
def test_a_log_with_noise_as_stated_has_no_step_off_its_velocity(tmp_path, seed):
    path = tmp_path / "noise.CSV"
    path.write_text(synthetic_log(seed=seed).text, encoding="utf-8")
    assert not [n for n in read_track(path).notes if n.kind == "step"]
