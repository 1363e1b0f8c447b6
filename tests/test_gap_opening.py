"""Phases next to a recording gap that cuts into them: a slow opening, a wingsuit's exit, a hop and pop's exit.

The logs are tests/data's with rows taken out, or kinematic ones
(:func:`tests.test_tracks_phases.profile`); the true instants are read by
hand from the rows (tests/test_tracks_real.py) or are the ones laid out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.phases import NoJumpError, find_phases
from paratrooper.logs.tracks import read_track
from tests.test_log_edges import base_parts, written
from tests.test_tracks_phases import climb_to, const, decaying, freefall, opening, profile, without

DATA = Path(__file__).parent / "data"

#: The wingsuit BASE jump's deploy, read from its rows: the speed holds 53.3 m/s to 08:03:50.8 and falls faster
#: at every fix from 08:03:51.4, t = 91.8 s (tests/test_tracks_real.py). Its opening is slow: the speed falls
#: from 53 to 11 m/s over 8.4 s, its sink from 19 to 0.3 m/s over the first 3.4 s (the jumper pitched up level),
#: its deceleration over 2 m/s² from 92.0 s to 100.4 s.
BASE_DEPLOY = 91.8
#: Its fixes are 0.2 s apart; a gap of 15 rows is one of 3.2 s.
BASE_STEP = 0.2
GAP_ROWS = 15


def base_cut(folder: Path, after: float):
    """The phases of the wingsuit BASE jump with GAP_ROWS rows taken out from `after` [s] past its deploy."""
    _, rows = base_parts()
    first = round((BASE_DEPLOY + after) / BASE_STEP) + 1  # data row i is at t = 0.2·i s: the gap starts after `after`
    path = written(folder, [r for i, r in enumerate(rows) if not first <= i < first + GAP_ROWS])
    return find_phases(read_track(path))


#: The gap's start past the deploy [s]: 2, 3 and 5 s of the opening seen before it, its sink brought down to
#: 3.3, 0.5 and 0.3 m/s from the 18.2 m/s where the deceleration passed 2 m/s².
AFTER = [2.0, 3.0, 5.0]


#: Gaps that start 0.4-1.6 s past the deploy [s]: too little of the opening before them to tell it from a flare
#: (the sink brought down by a fifth or less), so the deploy is put in the gap.
EARLY = [0.4, 1.0, 1.6]


@pytest.fixture(scope="module")
def cuts(tmp_path_factory):
    """The phases of the jump cut at each of AFTER and EARLY, by the cut's start past the deploy."""
    return {after: base_cut(tmp_path_factory.mktemp("opening"), after) for after in AFTER + EARLY}


@pytest.mark.parametrize("after", AFTER)
def test_a_gap_inside_a_slow_opening_leaves_the_deploy_observed(cuts, after):
    # the opening under way before the gap, seen for 1.8 s or more: the deploy is among the fixes before it (it was
    # put in the gap, 3.6-6.6 s late, its earliest bound at the gap's start)
    assert cuts[after].deploy.status == "observed"


@pytest.mark.parametrize("after", AFTER)
def test_a_gap_inside_a_slow_opening_leaves_the_deploy_where_the_rows_show_it(cuts, after):
    # the deploy is the fix before the deceleration passed 2 m/s², which the centred window (±0.5 s) sees up to its
    # half-width early or late
    assert cuts[after].deploy.t == pytest.approx(BASE_DEPLOY, abs=0.5)


@pytest.mark.parametrize("after", EARLY)
def test_a_gap_early_in_a_slow_opening_puts_the_deploy_in_it(cuts, after):
    assert cuts[after].deploy.status == "in_gap"


@pytest.mark.parametrize("after", EARLY)
def test_a_gap_early_in_a_slow_opening_has_bounds_from_the_slowing_before_it(cuts, after):
    # the fixes before the gap slow already: the earliest bound is the fix before that slowing, where the deploy
    # is when observed (it was the gap's start, 0.4-1.6 s after the deploy, and the bounds missed it)
    assert cuts[after].deploy.earliest <= BASE_DEPLOY + 1e-6


#: The wingsuit's exit from its aircraft, read from its rows: the vertical speed leaves the aircraft's 0.8-1.6 m/s
#: at 13:51:44.0, t = 17.6 s (tests/test_tracks_real.py), and rises slowly, to 5.1 m/s at 13:51:45.0.
WINGSUIT_EXIT = 17.6


@pytest.fixture(scope="module")
def wingsuit_cut(tmp_path_factory):
    """The exit of the wingsuit jump with its rows from 13:51:45.2 to 13:51:47.0 taken out: a 2.2-s gap."""
    lines = (DATA / "skyderby-fs2-excerpt.CSV").read_text(encoding="utf-8").splitlines()
    cut = [f"2023-07-29T13:51:{s:06.3f}Z" for s in np.arange(45.2, 47.05, 0.2)]
    kept = [line for line in lines if not any(f",{stamp}," in line for stamp in cut)]
    path = tmp_path_factory.mktemp("wingsuit") / "TRACK.CSV"
    path.write_text("\n".join(kept) + "\n", encoding="utf-8")
    return find_phases(read_track(path)).exit


def test_a_wingsuit_exit_with_a_gap_one_second_after_it_is_in_the_gap(wingsuit_cut):
    # the fall speeds up at 3.5 m/s² over the second before the gap, slower than a belly exit's 4 m/s² or more
    assert wingsuit_cut.status == "in_gap"


def test_a_wingsuit_exit_with_a_gap_one_second_after_it_has_bounds_that_hold_it(wingsuit_cut):
    # the fixes before the gap already fall 4.6 m/s faster than the aircraft: the fall may have begun before it
    # (the bounds were the gap's, 18.6-20.8 s, 1 s after the exit)
    assert wingsuit_cut.earliest <= WINGSUIT_EXIT <= wingsuit_cut.latest


#: A hop and pop out of an aircraft that levels off at 1800 m, then lets down at 5.5 m/s and 41 m/s for 10 s:
#: 4 s of fall from there, an opening, the canopy to the ground.
LET_DOWN, AIRSPEED, LET_DOWN_TIME, FALL_TIME = 5.5, 41.0, 10.0, 4.0
#: The opening's time constant [s]: 24-08-04's still sank at 26 m/s 2 s into it.
OPENING_TIME = 3.0


def let_down_hop_and_pop() -> tuple[list, float]:
    """The pieces of the hop and pop out of the aircraft letting down, and its exit [s from the log's start]."""
    ff = freefall(LET_DOWN)
    forward = decaying(AIRSPEED, 5.0, 3.0)
    v_deploy, h_deploy = float(ff(np.array(FALL_TIME))), float(forward(np.array(FALL_TIME)))
    pieces = [
        *climb_to(1800.0),
        (20.0, const(0.0), const(AIRSPEED)),
        (LET_DOWN_TIME, const(LET_DOWN), const(AIRSPEED)),
        (FALL_TIME, ff, forward),
        (8.0, opening(v_deploy, time_constant=OPENING_TIME), opening(h_deploy, 10.0, OPENING_TIME)),
        (250.0, const(6.0), const(10.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    return pieces, 60.0 + 1770.0 / 5.0 + 20.0 + LET_DOWN_TIME


def test_a_gap_over_a_hop_and_pops_exit_from_a_letting_down_aircraft_is_named(tmp_path):
    # a 6-s gap from the exit: the free fall and the opening's start in it, the opening's end after it. The
    # aircraft's descent at 5.5 m/s was taken for no aircraft's, and the exit put where it levelled off, 10 s
    # before the gap, as observed
    pieces, exit_t = let_down_hop_and_pop()
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t + 0.1, exit_t + 6.1)), encoding="utf-8")
    with pytest.raises(NoJumpError, match="^the recording gap from t = .* holds a whole free fall"):
        find_phases(read_track(path))
