"""A wingsuit's exit inside a short recording gap, seen after it by the energy its fixes lose, not by their fall.

The logs are kinematic ones (:func:`tests.test_tracks_phases.profile`): a
climb, a jump run, a wingsuit's flight, an opening, a canopy descent and a
stop; the true instants are the pieces' ends. Out of the aircraft a wingsuit
keeps most of its speed and sinks slowly at first: the fixes after a gap of
2.2-3.2 s over the exit fall no more than 3 m/s faster than the aircraft
did, while the total-energy sink ``v_d − V·(dV/dt)/g`` is 15-20 m/s above
the aircraft's.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import read_track
from tests.test_tracks_phases import STEP, climb_to, const, decaying, opening, profile, standard_jump, without

#: The jump run [m/s]: the aircraft's speed and its letting down. A Skyderby wingsuit log's aircraft (#RWL
#: 13-41-49) flew at 62 m/s, 0.6-1.4 m/s down; another's (#703 14-41-39) at 52 m/s.
AIRSPEED, RUN_SINK = 52.0, 1.5
#: The wingsuit's flight [m/s]: its horizontal speed falls from the aircraft's towards GLIDE with a time
#: constant of SPEED_TIME [s] (#703: 51.6 m/s at its exit, 42.6 m/s 2.5 s later), its vertical speed grows
#: from the aircraft's towards SINK as ``tanh(τ/SINK_TIME)``: at most 1.7 m/s², never 10 m/s within 5 s, as
#: the slow exit's test would need (#703: 0.6 m/s at its exit, 3.1 m/s 2.5 s later).
GLIDE, SINK = 25.0, 22.0
SPEED_TIME, SINK_TIME = 4.0, 12.0
#: The flight's length [s], the exit to the deploy.
FLIGHT = 90.0
#: The exit [s from the log's start]: a minute on the ground, the climb from 30 m to 4000 m at 5 m/s, 30 s of run.
EXIT = 60.0 + 3970.0 / 5.0 + 30.0
#: How far the exit of the whole log may be from the true one [s]: the total-energy sink's rise is found in
#: its 1-s means, whose crossing half-way up lies within half that window of the rise.
EXIT_ERROR = 0.5


def sink(tau: np.ndarray) -> np.ndarray:
    """The wingsuit's vertical speed [m/s] at `tau` [s] after the exit."""
    return RUN_SINK + (SINK - RUN_SINK) * np.tanh(tau / SINK_TIME)


def lost(vertical_speed: Callable[[np.ndarray], np.ndarray], duration: float) -> float:
    """The height [m] lost over `duration` [s] at `vertical_speed` [m/s] (a function of the time), fix by fix."""
    tau = np.arange(0.0, duration - 1e-9, STEP)
    return float(np.sum(vertical_speed(tau)) * STEP)


def wingsuit_jump() -> str:
    """The log's text: the canopy descends at 6 m/s to the ground it took off from, 30 m."""
    flight, opened = (
        (FLIGHT, sink, decaying(AIRSPEED, SPEED_TIME, GLIDE)),
        (8.0, opening(SINK, 6.0), opening(GLIDE, 10.0)),
    )
    canopy = (4000.0 - 30.0 * RUN_SINK - lost(sink, FLIGHT) - lost(opened[1], opened[0]) - 30.0) / 6.0
    text, _ = profile(
        [
            *climb_to(4000.0),
            (30.0, const(RUN_SINK), const(AIRSPEED)),
            flight,
            opened,
            (canopy, const(6.0), const(10.0)),
            (30.0, const(0.0), const(0.0)),
        ]
    )
    return text


def cut(text: str, start: float, length: float) -> str:
    """A log's text without its rows timed from `start` [s] for `length` [s] (the row at the end kept)."""
    return without(text, (start, start + length - 0.5 * STEP))


def test_the_whole_logs_wingsuit_exit_is_where_it_leaves(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(wingsuit_jump(), encoding="utf-8")
    assert find_phases(read_track(path)).exit.t == pytest.approx(EXIT, abs=EXIT_ERROR)


#: The gaps [s]: their start before the exit and the time whose rows are taken out. The first fixes after them,
#: 1.0-1.6 s after the exit, fall at 3.2-4.2 m/s, 1.7-2.7 m/s faster than the aircraft.
GAPS = [(2.0, 3.0), (1.0, 2.0), (0.5, 2.0)]


@pytest.fixture(scope="module", params=GAPS, ids=[f"{before}s-before-{length}s" for before, length in GAPS])
def cut_exit(request, tmp_path_factory):
    before, length = request.param
    path = tmp_path_factory.mktemp("wingsuit") / "log.csv"
    path.write_text(cut(wingsuit_jump(), EXIT - before, length), encoding="utf-8")
    return find_phases(read_track(path)).exit


def test_a_wingsuits_exit_in_a_short_gap_is_in_the_gap(cut_exit):
    # the exit was put where the climb ended, 29 s early, as observed
    assert cut_exit.status == "in_gap"


def test_a_wingsuits_exit_in_a_short_gap_has_bounds_that_hold_it(cut_exit):
    # an observed instant is its own bounds
    earliest = cut_exit.t if cut_exit.earliest is None else cut_exit.earliest
    latest = cut_exit.t if cut_exit.latest is None else cut_exit.latest
    assert earliest <= EXIT <= latest


#: Gaps that end before the exit [s]: their start before it and the time whose rows are taken out. The first
#: fixes after them are the aircraft's, 0.8-1.0 s before it.
EARLIER = [(2.0, 1.2), (3.0, 2.0)]


@pytest.mark.parametrize(("before", "length"), EARLIER)
def test_a_wingsuits_exit_soon_after_a_gap_is_where_it_leaves(tmp_path, before, length):
    # the energy test's window starts at the gap's end: the hold from its end, 2.5 s on, fell into the glide's
    # lower sink, and the exit was put where the climb ended, 29 s early
    path = tmp_path / "log.csv"
    path.write_text(cut(wingsuit_jump(), EXIT - before, length), encoding="utf-8")
    assert find_phases(read_track(path)).exit.t == pytest.approx(EXIT, abs=EXIT_ERROR)


#: A receiver's speed reading SPIKE [m/s] too fast for the first GLITCH_TIME [s] of fixes after a GAP-s [s]
#: recording gap in the aircraft, GAP_BEFORE [s] before a belly exit (J6 at 1 Hz: 58 m/s before a gap, 73 m/s
#: after it).
SPIKE, GLITCH_TIME, GAP, GAP_BEFORE = 10.0, 0.8, 2.0, 14.0


def glitched_speed(tau: np.ndarray) -> np.ndarray:
    """The aircraft's speed [m/s] as read at `tau` [s] into its 30-s run: 40 m/s, and the spike after the gap."""
    after = 30.0 - GAP_BEFORE + GAP
    return np.where((tau >= after) & (tau < after + GLITCH_TIME), 40.0 + SPIKE, 40.0)


def test_a_speed_glitch_after_a_gap_in_the_aircraft_is_no_exit(tmp_path):
    # the spike's fall back raises the total-energy sink for a second after the gap, most of the hold's fixes
    # at 5 Hz, as an exit's would; the hold's last fixes are the aircraft's again
    text, _ = profile(standard_jump([*climb_to(4000.0), (30.0, const(0.0), glitched_speed)]))
    path = tmp_path / "log.csv"
    path.write_text(cut(text, EXIT - GAP_BEFORE, GAP), encoding="utf-8")
    assert find_phases(read_track(path)).exit.t == pytest.approx(EXIT, abs=EXIT_ERROR)
