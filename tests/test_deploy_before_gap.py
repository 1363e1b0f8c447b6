"""A deploy in a recording gap after a slowing that is no opening: a freeflyer's change of position, a wingsuit's flare.

The logs are kinematic (:func:`tests.test_tracks_phases.profile`): the
vertical and horizontal speeds given piecewise, the altitude integrated from
them. A freeflyer at 65 m/s slows at 2.5 m/s² to 57 m/s, as 24-08-03's did
before its pull, and opens some seconds later; a wingsuit flares, its speed
going into height. A recording gap from the end of that slowing over the
deploy holds the deploy: what is seen before the gap is no opening.
"""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import read_track
from tests.test_tracks_phases import EXIT_T, STEP, G, climb_to, const, decaying, freefall, opening, profile, without

#: The freeflyer's slowing: from its terminal speed to 57 m/s at 2.5 m/s² [m/s], [m/s²], [s].
FAST, SLOW, RATE = 65.0, 57.0, 2.5
SLOWING = (FAST - SLOW) / RATE
#: Free fall before the slowing [s]: 40 s is 6 terminal time constants (v_t/g = 6.6 s), at 65 m/s to 1e-5.
FALL = 40.0
EXIT_ALTITUDE = 4000.0
GROUND = 30.0
CANOPY_DESCENT = 6.0


def lost(pieces) -> float:
    """The altitude `profile` integrates the `pieces` to lose [m]: its sum of the vertical speed times the step."""
    return sum(float(np.sum(vd(np.arange(0.0, d - 1e-9, STEP)))) * STEP for d, vd, _ in pieces)


def soft_opening(v_start: float, v_canopy: float = 6.0, time: float = 2.5):
    """A speed [m/s] from `v_start` to `v_canopy` as ``exp(−(τ/time)²)``: an opening's, its deceleration from 0.

    From 57 m/s, 5 m/s lost at 0.8 s and slowing at 4.8 m/s² over the second before: the shared logs' openings
    had lost 3-8 m/s by then, slowing at 3.4-7.5 m/s².
    """
    return lambda tau: v_canopy + (v_start - v_canopy) * np.exp(-((tau / time) ** 2))


def landed(before, fall, shape=opening) -> list:
    """`before` and `fall` (the pieces from the exit to the deploy), then an opening, the canopy to the ground, a stop.

    The opening (`shape`: :func:`~tests.test_tracks_phases.opening`, relaxing over 1.2 s, or
    :func:`soft_opening`) takes both speeds to the canopy's, 6 m/s down and 10 forward.
    """
    duration, vd, vh = fall[-1]
    end = np.array(duration - STEP)
    opened = (8.0, shape(float(vd(end))), shape(float(vh(end)), 10.0))
    left = EXIT_ALTITUDE - GROUND - lost([*fall, opened])
    canopy = (left / CANOPY_DESCENT, const(CANOPY_DESCENT), const(10.0))
    return [*before, *fall, opened, canopy, (30.0, const(0.0), const(0.0))]


def aircraft() -> list:
    """The climb to the exit altitude and 30 s of level flight at 40 m/s: the exit at `EXIT_T`."""
    return [*climb_to(EXIT_ALTITUDE, ground=GROUND), (30.0, const(0.0), const(40.0))]


def freeflyer(steady: float, shape=opening) -> tuple[list, float]:
    """A freeflyer's jump slowing from 65 to 57 m/s, opening (`shape`) `steady` seconds later, and its deploy [s]."""
    fall = [
        (FALL, freefall(0.0, FAST), decaying(40.0, 5.0, 3.0)),
        (SLOWING, lambda tau: FAST - RATE * tau, const(3.0)),
        (steady, const(SLOW), const(3.0)),
    ]
    return landed(aircraft(), fall, shape), EXIT_T + FALL + SLOWING + steady


def wingsuit() -> tuple[list, float]:
    """A wingsuit gliding at 50 m/s forward, 20 down, that flares for 3 s (to 44 forward, 8 down), opening 2 s later."""
    fall = [
        (FALL, lambda tau: 20.0 * np.tanh(G * tau / 20.0), const(50.0)),
        (3.0, lambda tau: 20.0 - 4.0 * tau, lambda tau: 50.0 - 2.0 * tau),
        (2.0, const(8.0), const(44.0)),
    ]
    return landed(aircraft(), fall), EXIT_T + FALL + 5.0


#: The last fix of the slowing (and of the flare), still slowing over the second before it: the fix before the gaps.
EDGE = EXIT_T + FALL + SLOWING - STEP
FLARE_EDGE = EXIT_T + FALL + 3.0 - STEP


def cut(folder, pieces, start: float, end: float):
    """The phases of the log of `pieces` with the rows timed from `start` to `end` [s from its start] cut out."""
    text, _ = profile(pieces, ground=GROUND)
    path = folder / "log.csv"
    path.write_text(without(text, (start, end)), encoding="utf-8")
    return find_phases(read_track(path)).deploy


@pytest.fixture(scope="module")
def gaps(tmp_path_factory):
    """The deploys found, and the true ones [s], of the cut logs, by name."""

    def found(name, pieces, deploy, start, end):
        return name, (cut(tmp_path_factory.mktemp(name), pieces, start, end), deploy)

    long_pieces, long_deploy = freeflyer(6.8)
    cases = [
        # a freeflyer opening 6.8 s after its slowing, a gap from the slowing's end to 10.2 s after the deploy
        ("long", long_pieces, long_deploy, EDGE + 0.1, long_deploy + 10.1),
        # opening 0.2 and 1.6 s after it, a gap to 1.4 s after the deploy
        *(
            (f"short {steady}", *freeflyer(steady), EDGE + 0.1, EXIT_T + FALL + SLOWING + steady + 1.3)
            for steady in (0.2, 1.6)
        ),
        # the wingsuit, a gap from its flare's end to 10.2 s after the deploy
        ("flare", *wingsuit(), FLARE_EDGE + 0.1, EXIT_T + FALL + 5.0 + 10.1),
    ]
    return dict(found(*case) for case in cases)


#: Each cut log's gap: the last fix before it and the first after it [s].
BOUNDS = {
    "long": (EDGE, EXIT_T + 50.0 + 10.2),
    "short 0.2": (EDGE, EXIT_T + FALL + SLOWING + 0.2 + 1.4),
    "short 1.6": (EDGE, EXIT_T + FALL + SLOWING + 1.6 + 1.4),
    "flare": (FLARE_EDGE, EXIT_T + FALL + 5.0 + 10.2),
}


@pytest.mark.parametrize("name", BOUNDS)
def test_a_deploy_in_a_gap_after_a_slowing_that_is_no_opening_is_in_the_gap(gaps, name):
    # the freeflyer's slowing has 1.2-1.25 weights of drag at 57.5 m/s, 1.5 km up, where a belly flyer's body
    # gives up to 1.37; the wingsuit's flare half its weight, its speed going into height: no canopy's. So are
    # 24-08-03 with 20 s cut from 10 s before its deploy (its freeflyer's slowing began 12.6 s before it),
    # 24-08-10 with 3 s cut from 1.6 s before it (2.6 s) and the skyderby wingsuit with 8 s cut around it (its
    # flare 6.8 s before it): taken for an opening, the slowing's start is the deploy, observed
    deploy, _ = gaps[name]
    assert deploy.status == "in_gap"


#: The most of an opening that a gap can follow with the deploy left in it [s]: 2 s after its deploy the slowest
#: of the logs' openings (the Loen wingsuit's) is told from any other slowing (tests/test_gap_opening.py).
OPENING_SEEN = 2.0


@pytest.mark.parametrize("name", BOUNDS)
def test_a_deploy_in_a_gap_after_a_slowing_is_bounded_from_its_last_two_seconds(gaps, name):
    # the slowings (2.6 s and 3 s) go on to the gap: an opening's first seconds look the same, so the deploy may be
    # in their last OPENING_SEEN, from the fix before (the observed deploy's convention). Bounded from the gap's
    # start before, as are 24-08-10's and J3's deploys with a gap from 0.4 s after them, 0.2-0.4 s late
    deploy, _ = gaps[name]
    assert deploy.earliest == pytest.approx(BOUNDS[name][0] - OPENING_SEEN - STEP, abs=1e-6)


@pytest.mark.parametrize("name", BOUNDS)
def test_a_deploy_in_a_gap_after_a_slowing_that_is_no_opening_is_before_the_gaps_end(gaps, name):
    deploy, _ = gaps[name]
    assert deploy.latest == pytest.approx(BOUNDS[name][1], abs=1e-6)


@pytest.mark.parametrize("name", BOUNDS)
def test_a_deploy_in_a_gap_after_a_slowing_that_is_no_opening_has_bounds_that_hold_it(gaps, name):
    deploy, truth = gaps[name]
    assert deploy.earliest <= truth <= deploy.latest


def test_a_deploy_in_a_long_gap_after_a_freeflyers_slowing_is_placed_by_the_altitude_lost(gaps):
    # the rule's opening is a linear fall of the speed over 3 s, which loses (v - v_c)·T/2 less than the free
    # fall would; the log's relaxes over τ = 1.2 s and loses (v - v_c)·τ less: T/2 - τ = 0.3 s early. The rule's
    # fall from the gap's edge at its 57.5 m/s, 0.5 m/s above the log's 57 over the 7 s to the deploy, loses
    # 3.5 m more, 0.07 s of the 51 m/s the deploy changes: 0.37 s early in all, the altitude's noise (0.3 m)
    # 0.01 s more
    deploy, truth = gaps["long"]
    assert deploy.t == pytest.approx(truth - 0.37, abs=0.05)


@pytest.fixture(scope="module", params=[(opening, 5.0), (opening, 34.0), (soft_opening, 5.0), (soft_opening, 34.0)])
def seen(request, tmp_path_factory):
    """A freeflyer's opening whose first 0.8 s are seen before a gap: the deploy found and the true one [s]."""
    shape, length = request.param
    pieces, truth = freeflyer(6.8, shape)
    return cut(tmp_path_factory.mktemp("seen"), pieces, truth + 0.9, truth + 0.9 + length), truth


def test_an_opening_seen_for_0_8_s_before_a_gap_has_its_deploy_seen(seen):
    # at the gap's edge the soft opening is at 52 m/s with 1.49 weights of drag, where no body falling freely
    # gives more than 1.18, the other at 33 m/s with 3.7
    deploy, _ = seen
    assert deploy.status == "observed"


def test_an_opening_seen_for_0_8_s_before_a_gap_has_its_deploy_where_it_began(seen):
    # the deploy is the fix before the deceleration passed 2 m/s², which the centred window (±0.5 s) sees up to its
    # half-width before an abrupt opening's start
    deploy, truth = seen
    assert deploy.t == pytest.approx(truth, abs=0.5)


#: Standard gravity [m/s²], by definition.
G0 = 9.80665


@pytest.mark.parametrize("share", [0.2, 0.6, 0.95])
def test_the_drag_of_a_fall_is_its_speed_over_its_terminal_speed_squared(share):
    # a vertical fall under quadratic drag: dv/dt = g·(1 − (v/v_t)²), so the drag over the weight is (v/v_t)²
    from paratrooper.logs.phases import _drag_ratio

    v = np.array([share * 55.0])
    decel = np.array([-G0 * (1.0 - share**2)])
    assert _drag_ratio(v, v, decel)[0] == pytest.approx(share**2, rel=1e-12)
