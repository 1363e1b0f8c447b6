"""The phases of a logged jump: exit, deploy, opening, landing, and what kind of jump it was.

:func:`find_jumps` reads every jump of a :class:`~paratrooper.logs.tracks.Track`
(:func:`find_phases` the first) with a few physical tests, each robust to
what real logs hold. The thresholds and the logs they were checked on are
on the documentation's "Real jumps" page.

exit
    The first moment the jumper falls freely. Three tests, the earliest wins:

    * *fast*: within :data:`EXIT_WINDOW` the vertical speed grows by at least
      :data:`EXIT_RISE` (a mean downward acceleration of 0.4 g) to at least
      :data:`EXIT_MIN_DOWN`, and stays that high for :data:`EXIT_HOLD` more.
      A body leaving an aircraft, a balloon or a cliff accelerates downward at
      nearly 1 g for its first seconds; an aircraft, climbing or descending,
      is held up by its wing, and a climb that levels off ends near 0 m/s,
      not falling.
    * *slow*: the same rise within :data:`SLOW_EXIT_WINDOW`, with the mean
      specific force (aerodynamic force over weight) under
      :data:`SLOW_EXIT_FORCE`: a wingsuit or a jumper leaving a slow aircraft
      whose vertical speed grows at 1.3-4 m/s² is below its flying speed, so
      its air carries less than its weight, while an aircraft pushing over
      into a descent still carries 0.85 g or more (and a rise of 10 m/s in
      5 s is a push-over of 0.2 g held for 5 s).
    * *across a gap*: the fixes after a recording gap of at least
      :data:`PHASE_GAP` fall (at least :data:`EXIT_RISE` faster than before it,
      and holding), or lose energy as a body out of the aircraft does (the
      total-energy sink of :data:`ENERGY_RISE`; a wingsuit's fall grows
      slowly: :func:`_sinks_across`), while those before it did not: the exit
      lies in the gap.

    A log whose first fixes already fall faster than
    :data:`AIRCRAFT_MAX_DESCENT` began after the exit: the exit is reported
    as before the log, at its first fix. The exit instant is where a straight
    line through the first seconds of the fall meets the vertical speed
    before it (in a 1-Hz log, the line through the fall's first two fixes,
    and never before the last fix at the aircraft's speed); in a gap, it is
    where a fall from the aircraft's altitude and speed before the gap, with
    the terminal speed seen after it, reaches the altitude after it
    (:func:`~paratrooper.physics.closed_form.vertical_fall`).
deploy and opening
    Canopy flight is the first time after exit when the speed falls below
    half its free-fall peak and below :data:`CANOPY_SPEED`, stays below 1.2
    times that for :data:`CANOPY_HOLD` of recorded time (a recording gap
    counted as one fix spacing) and descends meanwhile (at least
    :data:`CANOPY_MIN_DESCENT` on average, never climbing): a wingsuit's
    flare slows it as much, but climbs, and speeds up again. A wind behind
    the canopy keeps its ground speed over those bounds: canopy flight is
    also a descent under :data:`MAX_CANOPY_DESCENT` held for
    :data:`CANOPY_SINK_HOLD` within :data:`OPENING_BACK` of a fall at
    :data:`FALL_SEEN` (the vertical speed, which no steady wind changes),
    taken when the speed's test finds nothing as early. Going back from
    the opening's peak deceleration, the deploy is where the deceleration
    first exceeded :data:`DECELERATION`, the load over :data:`OPENING_LOAD`
    bridging where the ground speed levels (a canopy's surge forward with a
    tailwind); going forward, the opening ends at
    the first fix from which the speed falls by less than that over the next
    second, and the canopy flight has settled where the vertical speed does
    too (``t_settled``). The peak is looked for from :data:`OPENING_BACK` before the first
    fix of canopy flight to 3 s after its hold. When the speed falls across a recording gap, the deploy lies in
    the gap, at the time that accounts for the altitude lost across it.
landing
    The first lasting stop after the opening: vertical speed under
    :data:`STOP_VERTICAL` and horizontal speed under :data:`STOP_HORIZONTAL`
    for :data:`STOP_HOLD`; the landing instant is the touchdown before it,
    where the vertical motion stopped (after a swoop the jumper may slide or
    run on for some seconds). A swoop ends in such a stop; a recording that
    ends in the air has none. The next jump of the log is searched for after
    that stop.
ground
    The median altitude over the first :data:`STOP_HOLD` after landing or,
    with no landing, over the first stop before the exit (the logger
    switched on at the airfield).
kind
    See :func:`classify`.

A boundary in a recording gap is reported with ``status = "in_gap"``, its
bounds (``earliest``, ``latest``: the gap's ends, or a latest before the
gap's end that the fall after a long gap allows) and the estimate between
them; it is never moved to the gap's end. Derivatives are slopes of straight lines
fitted over :data:`SMOOTHING` around each fix (over one fix spacing where
that is longer, so that a window holds three fixes), on the fixes' own
times, so that gaps are not bridged by assuming anything about the missing
fixes. A log whose fixes are more than :data:`MAX_SPACING` apart (their
median) is refused: the exit's windows cannot hold the two spacings they
need.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.logs.signals import SMOOTHING, running_mean, smoothed_derivative, smoothing_of, spacing, window_slope
from paratrooper.logs.tracks import PHYSICAL_LIMITS, TIME_RESOLUTION, Track, check_track, gap_steps
from paratrooper.physics.atmosphere import SEA_LEVEL_DENSITY, STANDARD_GRAVITY, isa_density
from paratrooper.physics.closed_form import time_to_speed, vertical_fall
from paratrooper.records import ReadOnly
from paratrooper.validation import check_kind, check_sequence, counted

#: The GNSS altitude's noise [m] allowed beyond the height a body's speed at its exit can climb
#: (``v²/2g``) before a "free fall" that rises above its exit is no fall: the receivers' vAcc in free fall
#: is 1-25 m in the shipped logs.
CLIMB_NOISE = 25.0
#: Exit test: a rise of the vertical speed of at least EXIT_RISE [m/s] within EXIT_WINDOW [s] ...
EXIT_RISE = 10.0
EXIT_WINDOW = 2.5
#: ... and stay that high for EXIT_HOLD more [s].
EXIT_HOLD = 2.5
#: ... to at least this vertical speed [m/s]: an aircraft levelling off from a climb ends near 0.
EXIT_MIN_DOWN = 5.0
#: The slow exit: the same rise within SLOW_EXIT_WINDOW [s], the mean specific force under SLOW_EXIT_FORCE [g].
SLOW_EXIT_WINDOW = 5.0
SLOW_EXIT_FORCE = 0.8
#: A fall found at the end of a gap that is already this much faster [m/s] than the aircraft before the gap
#: began in the gap (an aircraft's vertical speed wanders by 1-2 m/s over seconds; the fixes' noise is 0.1-0.5).
EXIT_EVIDENT = 3.0
#: The energy exit: the total-energy sink ``v_d − V·(dV/dt)/g`` (what a glider's compensated variometer
#: reads: the loss of height and speed energy, over g [m/s]) rising by ENERGY_RISE [m/s] within EXIT_WINDOW
#: and holding for EXIT_HOLD. Out of the aircraft, without thrust, a body loses (D/W)·V of it: 19 m/s for a
#: belly flyer at 40 m/s, 40 m/s for a wingsuit at 65 m/s, whose vertical speed rises slowly. An aircraft
#: changes its own by at most :data:`AIRCRAFT_SINK_CHANGE`, and by seconds, not at once.
#: The speed must stay at CANOPY_SPEED or more meanwhile: a canopy's opening loses as much energy.
ENERGY_RISE = 15.0
#: The most an aircraft changes its total-energy sink by [m/s]: its thrust's power over its weight, (T/W)·V ≈
#: 0.25·40 m/s.
AIRCRAFT_SINK_CHANGE = 10.0
#: Faster than this downward [m/s] no aircraft carrying jumpers descends: a log that starts so began after the exit.
AIRCRAFT_MAX_DESCENT = 25.0
#: Recording gaps at least this long [s] can hold a phase boundary (shorter ones are within a fix or two),
#: if they are gaps at all: longer than GAP_FACTOR times the usual spacing (a 1-Hz log's 1 s is none).
PHASE_GAP = 1.0
#: Longest recording gap [s] after an exit's hold that the first fix after it may span (:func:`_holds`): a fall
#: goes on for tens of seconds, and a fix 10 s on still falls; longer, it may be the canopy's.
HOLD_ACROSS = 10.0
#: Gaps longer than this [s] are too long to assume the aircraft kept its vertical speed across them:
#: the exit in such a gap is placed from the fall's speed after it, not from the altitude lost, when
#: that speed says when the fall began (:data:`SPEED_TIMES_EXIT`).
GAP_ALTITUDE_LIMIT = 30.0
#: The terminal speed of a fall after a gap is its largest vertical speed over 10 s, raised by this
#: fraction [-]: the fixes' noise and a fall still speeding up leave it that close below the terminal.
TERMINAL_MARGIN = 0.01
#: The fall's speed ``v`` after a gap places the exit only while a :data:`TERMINAL_MARGIN` error of the
#: terminal speed ``v_t`` moves the time fallen, ``(v_t/g)·artanh(v/v_t)``, by at most this [s]: by
#: ``(v_t/g)·0.01/(1 − (v/v_t)²)``, 0.5 s for a belly flyer 10 s into the fall (v/v_t = 0.94), 2-3 s
#: at terminal speed, where the speed only bounds the time and the altitude lost places the exit better.
SPEED_TIMES_EXIT = 1.0
#: ... and only while the fixes after the gap still speed up as that fall would: over SPEED_GAIN_TIME [s]
#: they gain at least SPEED_GAIN_SHARE of the ``v_t·tanh(g·T/v_t + artanh(v/v_t)) − v`` it gains (0.94 of
#: it on a synthetic belly fall 10 s after the exit, 0.66 and 0.88 on two shared logs cut so; half leaves
#: room for the fixes' noise and the density's change): a jumper who has slowed from a faster position
#: since (24-08-10 cut 29 s after its exit: 0.30) or falls at terminal speed (J3 so: below 0) fell longer.
SPEED_GAIN_TIME = 3.0
SPEED_GAIN_SHARE = 0.5
#: Deceleration that marks the start and end of the opening [m/s²].
DECELERATION = 2.0
#: An opening begun before a recording gap: the slowing up to the gap's edge has taken the sink rate under
#: LEVELLED times its rate where the slowing began [-]. A wingsuit BASE jump's opening levels the fall, its sink
#: from 18.2 m/s to 0.3 m/s (0.02) within 3.2 s, and under 0.25 of it from 1.6 s on; a wingsuit's flare before
#: its pull keeps 0.33 or more (a skyderby log's, 25.6 to 8.5 m/s; a synthetic one 20 to 8, 0.4), a freeflyer's
#: change of position 0.88 (65 to 57 m/s).
LEVELLED = 0.25
#: The most of an opening [s] that a recording gap can follow and the deploy still be left in the gap: the fixes
#: before it show no opening begun (:func:`_opening_begun`), and a slowing there, of an opening or not, bounds the
#: deploy from its start (:func:`_run_into`). The Loen wingsuit BASE opening, the slowest of the logs, is
#: told apart 2 s after its deploy, and not 1.6 s after it; a ram-air's, 2.4 to 4.4 s long, sooner.
OPENING_SEEN = 2.0
#: Canopy flight: the speed under half its free-fall peak and under CANOPY_SPEED [m/s] ...
CANOPY_SPEED = 25.0
#: ... staying under 1.2 times that for CANOPY_HOLD [s], descending at CANOPY_MIN_DESCENT [m/s] or more
#: on average and never climbing (1-s means). A ram-air canopy flies at 10-20 m/s and sinks at 2.5-8 m/s
#: (25-30 m/s only in a diving turn, which comes after its first canopy flight); a wingsuit flies at 30-60
#: m/s (30-35 m/s low down, where the air is dense, in the labelled logs): the absolute bound keeps a
#: wingsuit's flight from looking like a canopy, the descent its flare.
CANOPY_HOLD = 5.0
CANOPY_MIN_DESCENT = 2.0
#: The fastest median descent [m/s] of the canopy flight of a jump: a reserve canopy is certified to
#: descend at most 24 ft/s (7.3 m/s) at sea level at its rated weight (FAA TSO-C23f, by SAE AS8015B), 9 m/s
#: at 4 km up; a canopy flight whose median is faster is no canopy's (an altitude in feet descends at
#: 3.28 times its rate, 16-20 m/s).
MAX_CANOPY_DESCENT = 12.0
#: A canopy flight recorded for less than this [s] and cut before its landing is the end of an opening's slowing,
#: not a canopy's descent (nor an altitude in feet): a canopy flight lasts minutes (J3's speed settles 15 s
#: after the opening's end, its median over the first 8 s 12.3 m/s, over 9 s 11.9).
CANOPY_MEASURED = 30.0
#: Canopy flight in a wind, told by the vertical speed, which no horizontal wind changes: a fall at
#: FALL_SEEN [m/s] or more within OPENING_BACK before it, then, for CANOPY_SINK_HOLD [s] of recorded time,
#: a descent under MAX_CANOPY_DESCENT (1-s means) at a speed under WINDY_CANOPY_SPEED. Downwind the ground
#: speed of a canopy is its airspeed and the wind's: J4's canopy at 17 m/s with 10 m/s more wind behind it
#: never flew under CANOPY_SPEED for CANOPY_HOLD, and its deploy was put 7 s late at a turn (85 s late, and
#: the jump a wingsuit's, with 15 m/s across J6). A wingsuit sinks as slowly, for seconds, after pulling
#: out of a dive (the shared Skyderby log: 5 to 13 m/s for 8 s at 52-58 m/s after 61 m/s down), never for
#: CANOPY_SINK_HOLD; a canopy sinks so for minutes.
FALL_SEEN = 25.0
#: How long before the first fix of canopy flight [s] its opening's peak deceleration is looked for.
OPENING_BACK = 10.0
#: A load [g] no free fall bears for long and every opening passes near its peak: the deploy is walked back
#: through it as through a deceleration over :data:`DECELERATION`.
OPENING_LOAD = 2.0
#: The load [g] an opening's deceleration holds while a wind dips its ground speed's fall under
#: :data:`DECELERATION`, for at most DIP_SPAN [s] (see :func:`_dip_bridged`).
DIP_LOAD = 1.3
DIP_SPAN = 2.0
#: How long a canopy's slow descent is held [s], counted in recorded time (see :data:`FALL_SEEN`).
CANOPY_SINK_HOLD = 20.0
#: The ground speed [m/s] a canopy told by its descent stays under: its airspeed and a strong wind's.
WINDY_CANOPY_SPEED = 40.0
#: The longest a jump can last [s], and so the longest recording gap that can lie inside one: from the highest
#: altitude a receiver records to the lowest (:data:`~paratrooper.logs.tracks.PHYSICAL_LIMITS`, 50 km to
#: -500 m) at the slowest descent of canopy flight (:data:`CANOPY_MIN_DESCENT`), 25,250 s (7 h). Jumps are
#: looked for on either side of a longer gap, never across it: the fixes after a gap of a day or a year
#: (a logger's clock set wrong, logs run together) are not the same fall as those before it.
JUMP_GAP = (PHYSICAL_LIMITS["altitude"][1] - PHYSICAL_LIMITS["altitude"][0]) / CANOPY_MIN_DESCENT
#: The most of gravity a fall's acceleration is taken to be [-] when a terminal speed is read from it
#: (:func:`_deploy_in_gap`): at 0.99 the terminal speed is ten times the vertical speed, a fall's 5 m/s
#: half a second after its exit going to 50 m/s.
MAX_FALL_SHARE = 0.99
#: The slowest a body falls freely [m/s], in sea-level air: the slowest belly flyers' 53 m/s at 3 km
#: (:data:`FREEFLY_SPEED`), 45.7 m/s at 1.225 kg/m³. At the terminal speed ``v_t`` of its position a body's
#: drag is ``(v/v_t)²`` weights, and at speed ``v`` in air of density ρ no body position gives more than
#: ``(v/SLOWEST_FALL)²·ρ/ρ₀``: more slows a fall as an opening does. 0.6-0.8 s after their deploy the shared
#: logs' openings at 44-50 m/s had 1.25-1.76 weights where this allows 0.84-1.05 (skydive_4976 of the
#: labelled logs 1.16-1.22 at 51 m/s, 1.11 allowed); a belly flyer braking 2 s before the pull (24-08-03:
#: 53 to 51 m/s, 1.20-1.24 weights where this allows 1.12-1.13) has as much as an opening's start, and is
#: taken for one. Slower than 45.7 m/s at sea level (53 at 3 km) this allows less than the weight, and the test
#: is then :func:`_opening_under_way`'s other one, more drag than the weight: a wingsuit's or a tracking suit's
#: drag is no belly flyer's, and a flare, its speed going into height, has less.
SLOWEST_FALL = 53.0 * math.sqrt(float(isa_density(3000.0)) / SEA_LEVEL_DENSITY)
#: Deploy to canopy flight of a ram-air canopy [s] (2-5 s; 1.8-4.8 s in the shared logs), used to place
#: a deploy inside a recording gap.
OPENING_TIME = 3.0
#: A stop: vertical speed [m/s] and horizontal speed [m/s] below these ...
STOP_VERTICAL = 1.0
STOP_HORIZONTAL = 3.0
#: ... for this long [s], the speeds averaged over ±STOP_SMOOTHING [s], or ± one fix spacing where that is
#: longer, so that a mean holds three fixes (a logger on a jumper at rest still reads up to 1 m/s at single
#: fixes: 1.3 m/s on J3 thinned to one fix every 1.2 s, whose landing a lone fix put 7.8 s late).
STOP_HOLD = 10.0
STOP_SMOOTHING = 1.0
#: A fix at rest vertically within this height [m] of the ground is on it: the last metre of a flare and a
#: receiver's vertical error (FlySight's vAcc, 2-5 m); a canopy sinks at 2.5 m/s or more anywhere higher.
LANDED_HEIGHT = 5.0

#: The sparsest usual spacing of a log's fixes [s] (their median) whose jumps are found: the exit's rise
#: within EXIT_WINDOW, seen over 0.8 of it, needs two spacings in the window. Measured on the shared logs
#: thinned to every 5th and 6th fix (1 and 1.2 s): exits within 1.3 s, deploys 1.8 s, landings 1.2 s of the
#: whole logs'; at 1.4 s, one spacing in the window, no fast exit is seen and exits came up to 206 s
#: early; at 2 s a wingsuit's 1.8-s opening is lost in the derivatives' 4-s window (its deploy 8.6 s early,
#: at its flare) and J6's exit came 7.8 s early (docs: "Logs of one fix a second, and sparser").
MAX_SPACING = 0.5 * EXIT_WINDOW

#: Kinds of jump :func:`classify` names.
KINDS = ("belly", "freefly", "tracking", "wingsuit", "base", "hop-and-pop", "unknown")
#: A belly flyer's terminal speed [m/s]: 53-58 m/s (the freefly rule below).
BELLY_TERMINAL = 55.0
#: A free fall shorter than this [s] never reaches a stable body position: a hop and pop. It is the time
#: a belly flyer takes to reach 90 % of its terminal speed, (v_t/g)·artanh(0.9).
HOP_TIME = BELLY_TERMINAL / STANDARD_GRAVITY * math.atanh(0.9)
#: Seconds of stable free fall needed to name its flight [s].
STABLE_MIN = 3.0
#: Glide ratios (horizontal over vertical ground speed) at and above which a flight is a wingsuit's
#: (1.8-3 for wingsuits; trackers reach 0.6-1.1; wind adds ±0.5 at a wingsuit's 20 m/s of descent) ...
WINGSUIT_GLIDE = 1.5
#: ... or tracking: a belly flyer drifting with a wind of 25 m/s has 0.45 at 55 m/s of descent.
TRACKING_GLIDE = 0.5
#: Sea-level-equivalent vertical speed v·√(ρ/ρ₀) [m/s] at and above which a non-gliding fall is freefly
#: (head-down, sit): belly flyers fall at 53-58 m/s, freeflyers at 67-80 m/s at 3 km, where ρ = 0.91 kg/m³;
#: the boundary 62 m/s there is 54 m/s at sea level.
FREEFLY_SPEED = 54.0
#: Horizontal speed [m/s] below which the logger was not in flight before the exit (aircraft fly 30-60 m/s;
#: a jumper runs at up to 8 m/s to a cliff's edge) ...
AT_REST_SPEED = 10.0
#: ... over this long before the exit [s] ...
AT_REST_TIME = 30.0
#: ... and not climbing or descending over this long before that [s] (else a helicopter or a balloon) ...
AT_REST_LOOKBACK = 300.0
#: ... and at most this far above the landing [m]: a cliff's exit stands at most about 1.3 km above its foot
#: (the Troll Wall's 1.1 km, Great Trango's 1.3-km face), a jump's landing lower still; a log that starts in a
#: hover (no climb in it) 4 km above its landing was "at rest on the ground"
HIGHEST_CLIFF = 3000.0


class NoJumpError(ValueError):
    """The log holds no jump (no exit, or no free fall after it).

    A ValueError, as every refusal of an input is: a caller catching ValueError catches it.
    """


@dataclass(frozen=True)
class Moment:
    """One instant of the log.

    Attributes
    ----------
    t : float
        Seconds since the log's first valid fix [s]: the best estimate when
        the instant is not observed.
    time : str or None
        UTC time, ISO 8601 (None for a log timed in seconds).
    altitude : float
        Altitude above mean sea level [m].
    height : float or None
        Height above the ground [m], when the ground elevation is known.
    vertical_speed : float
        Downward speed [m/s].
    horizontal_speed : float or None
        Horizontal ground speed [m/s] (None without horizontal velocities).
    status : str
        ``"observed"`` (between fixes at most :data:`PHASE_GAP` apart),
        ``"in_gap"`` (inside a recording gap: `earliest` and `latest` bound
        it, the gap's ends or a latest the fall after it allows, and `t` is
        the estimate from the physics on either side),
        ``"before_log"`` (before the first fix, which `t` is) or, for a peak
        speed, ``"at_gap"`` (a fix at the edge of a recording gap in the free
        fall is as fast as the fastest, to its speed accuracy, and the peak
        may lie in the gap: the speed is a lower bound, `earliest` and
        `latest` the gap's ends).
    earliest, latest : float or None
        Bounds of the instant when it is not observed [s] (None: unbounded).
    """

    t: float
    time: str | None
    altitude: float
    height: float | None
    vertical_speed: float
    horizontal_speed: float | None
    status: str = "observed"
    earliest: float | None = None
    latest: float | None = None


@dataclass(frozen=True)
class LoggedOpening:
    """The canopy opening of a logged jump, from deploy to canopy flight (a simulation's is :class:`paratrooper.scenario.results.Opening`).

    Attributes
    ----------
    t_start, t_end : float
        Deploy (the deceleration begins) and the end of the inflation, where
        the speed no longer falls [s].
    t_settled : float or None
        Canopy flight settled [s]: where neither the speed nor the sink still
        falls, at `t_end` or after it (a ram-air canopy trades sink for forward
        speed as it pitches to its trim after inflating). None if not found.
    duration : float
        ``t_end - t_start`` [s].
    t_peak : float
        Time of the peak deceleration in the track [s].
    peak_drag_g : float
        Peak specific force from the track's velocities [g]: ``|dv/dt − g|/g₀``,
        the aerodynamic force over the weight: the load the jumper feels, what
        ``peak_drag_g`` is in a simulation's opening. It is not
        the deceleration ``−d|v|/dt``, which has gravity in it.
    peak_drag_g_imu : float or None
        The same measured by the IMU (an accelerometer reads the specific
        force) between deploy and canopy flight [g].
    t_peak_imu : float or None
        When the IMU saw it [s].
    pressure_altitude : float or None
        ICAO pressure altitude at the deploy from the logger's barometer [m]
        (FlySight 2's SENSOR.CSV), beside the GPS altitude of the deploy.
    unseen : float
        The time from `t_start` to `t_end` in recording gaps of
        :data:`PHASE_GAP` or more [s]: no fix saw that part of the opening,
        so ``peak_drag_g`` is the most the fixes saw (the peak may be in
        a gap; smoothed one-sided at the gap's edges, it is no bound on the
        whole log's either way) and `t_start`, when the deploy is in a gap,
        an estimate.
    """

    t_start: float
    t_end: float
    duration: float
    t_peak: float
    peak_drag_g: float
    peak_drag_g_imu: float | None
    t_peak_imu: float | None
    pressure_altitude: float | None = None
    t_settled: float | None = None
    unseen: float = 0.0


@dataclass(frozen=True)
class KindEvidence(ReadOnly):
    """What the kind of a jump was named from (see :func:`classify`).

    Attributes
    ----------
    exit_from : str
        ``"aircraft"``, ``"hovering"`` (a helicopter or a balloon),
        ``"ground"`` (a cliff, a building) or ``"unknown"``: see
        :func:`exit_platform`.
    speed_before_exit : float or None
        Median horizontal ground speed over the 5 s before the exit [m/s].
    freefall_time : float
        Exit to deploy [s].
    stable_time : float
        Seconds of free fall from :data:`HOP_TIME` after the exit to 1 s before
        the deploy, the fixes the flight is named from [s].
    vertical_speed, horizontal_speed : float or None
        Their medians over those fixes [m/s].
    vertical_speed_sea_level : float or None
        Median of ``v·√(ρ(h)/ρ₀)``, the vertical speed the same body would
        have at sea level (ISA density) [m/s].
    glide_ratio : float or None
        Median of horizontal over vertical ground speed.
    fractions : dict
        Share of those fixes flown as ``belly``, ``freefly``, ``tracking``, ``wingsuit``.
    reason : str
        One line: why this kind.
    """

    exit_from: str
    speed_before_exit: float | None
    freefall_time: float
    stable_time: float
    vertical_speed: float | None
    horizontal_speed: float | None
    vertical_speed_sea_level: float | None
    glide_ratio: float | None
    fractions: dict[str, float]
    reason: str


@dataclass(frozen=True)
class JumpPhases:
    """The phases of one logged jump; times in seconds since the first valid fix.

    Attributes
    ----------
    exit : Moment
        Leaving the aircraft (or the object).
    deploy : Moment
        Where the opening begins (what :func:`paratrooper.simulate` calls the deploy).
    opening : LoggedOpening
        Deploy to canopy flight, and its peak load.
    landing : Moment or None
        The first lasting stop on the ground, None if the log ends before it.
    ground_elevation : float or None
        Altitude of the ground [m]: at the landing, or at the take-off without one
        (a rest more than :data:`CLIMB_NOISE` below the exit, and that the fall
        never goes that far below: a rest at the exit's altitude is a cliff's
        top, one above the canopy's fixes a rest on the way up, and either
        leaves the ground unknown).
    ground_source : str or None
        ``"landing"``, ``"take-off"`` or None.
    freefall_time : float
        Deploy minus exit [s] (a lower bound when the exit is before the log).
    peak_vertical_speed : Moment
        The highest vertical speed from the exit to the opening's peak
        drag: the free fall's, which a short fall still gains for a fix or
        two after its deploy.
    canopy_descent_rate : float or None
        Median vertical speed under the open canopy, from the opening's end to
        the landing (or the end of the log) [m/s].
    log_end : float
        Time of the last fix [s].
    kind : str
        One of :data:`KINDS` (see :func:`classify`).
    kind_evidence : KindEvidence or None
        What the kind was named from.
    """

    exit: Moment
    deploy: Moment
    opening: LoggedOpening
    landing: Moment | None
    ground_elevation: float | None
    ground_source: str | None
    freefall_time: float
    peak_vertical_speed: Moment
    canopy_descent_rate: float | None
    log_end: float
    kind: str = "unknown"
    kind_evidence: KindEvidence | None = field(default=None, compare=False)

    def to_dict(self) -> dict[str, Any]:
        """The phases as plain values (``None`` for what is not known)."""
        return asdict(self)


def specific_force(track: Track) -> np.ndarray:
    """Magnitude of the acceleration minus gravity at each fix, from the track's velocities [g].

    Without horizontal velocities only the vertical component is used (or,
    with a horizontal speed but no direction, its rate of change).
    """
    t = track.t
    w = smoothing_of(t)
    a_down = smoothed_derivative(t, track.vel_down, w)
    vertical = a_down - STANDARD_GRAVITY
    if not track.has_horizontal:
        if track.ground_speed is not None:
            # a speed without its direction: the along-track acceleration, turns unseen
            return np.hypot(smoothed_derivative(t, track.ground_speed, w), vertical) / STANDARD_GRAVITY
        return np.abs(vertical) / STANDARD_GRAVITY
    a_north = smoothed_derivative(t, track.vel_north, w)
    a_east = smoothed_derivative(t, track.vel_east, w)
    return np.sqrt(a_north**2 + a_east**2 + vertical**2) / STANDARD_GRAVITY


@dataclass(frozen=True)
class _Signals:
    """What every test reads, computed once per log."""

    t: np.ndarray
    vd: np.ndarray
    speed: np.ndarray
    horizontal: np.ndarray | None
    force: np.ndarray
    decel: np.ndarray
    ahead: np.ndarray
    slowing: np.ndarray  # the speed falling as in an opening, the second before each fix, own side of a gap (_slowing)
    opening: np.ndarray  # ... and slowed by a canopy: an opening under way there (_opening_under_way)
    rise: np.ndarray  # the vertical speed's rise over the second before each fix, its own side of a gap [m/s²]
    sink_ahead: np.ndarray  # the vertical speed's fall over the second after each fix [m/s²]
    gap_after: np.ndarray  # True at the last fix before a gap of PHASE_GAP or more
    recorded: np.ndarray  # the time recorded up to each fix, a gap counted as one spacing (_recorded) [s]
    energy_sink: np.ndarray  # total-energy sink v_d − V·(dV/dt)/g, 1-s means [m/s]
    spacing: float  # the usual spacing of the fixes: their median [s]

    @classmethod
    def of(cls, track: Track) -> _Signals:
        t = track.t
        speed = track.speed
        gap_after = _gap_after(t)
        w = smoothing_of(t)
        decel = -smoothed_derivative(t, speed, w)
        rise = -_behind(t, track.vel_down, 2.0 * w)
        falling = _behind(t, speed, 2.0 * w)
        slowing = _slowing(falling, rise)
        return cls(
            t=t,
            vd=track.vel_down,
            speed=speed,
            horizontal=track.horizontal_speed,
            force=specific_force(track),
            decel=decel,
            ahead=-window_slope(t, speed, 0.0, 2.0 * w),
            slowing=slowing,
            opening=_opening_under_way(track.vel_down, speed, track.altitude, falling, slowing),
            rise=rise,
            sink_ahead=-window_slope(t, track.vel_down, 0.0, 2.0 * w),
            gap_after=gap_after,
            recorded=_recorded(t),
            energy_sink=running_mean(t, _energy_sink(track.vel_down, speed, decel), w),
            spacing=spacing(t),
        )


def _behind(t: np.ndarray, speed: np.ndarray, window: float) -> np.ndarray:
    """The speed's fall rate over the `window` [s] before each fix [m/s²]: the slope of its fixes there, or, for a
    fix with fewer than three in it (one or two after a recording gap), the secant from the last fix before them.

    One fix has no slope, and two 0.2 s apart one of their noise; from the
    secant across the gap they are seen slowing when the speed fell across
    it (a fix under the canopy between two gaps, 15 m/s down against 45 in
    the free fall, was taken as not yet slowing, and the deploy put in the
    gap after it; two free-fall fixes between two gaps, 0.5 m/s apart, were
    taken as slowing at 2.4 m/s², and the deploy in the gap after them was
    missed). Any speed: the vertical's gives its rise.
    """
    behind = -window_slope(t, speed, window, 0.0)
    held = np.arange(t.size) - np.searchsorted(t, t - window, side="left") + 1
    few = np.flatnonzero((held < 3) & (np.arange(t.size) >= held))
    before = few - held[few]
    behind[few] = (speed[before] - speed[few]) / (t[few] - t[before])
    return behind


def _slowing(falling: np.ndarray, rise: np.ndarray) -> np.ndarray:
    """Whether the speed falls as an opening's over the second before each fix, from the speed's fall and the
    vertical speed's rise there [m/s²] (:func:`_behind`'s rates).

    The speed falls by more than :data:`DECELERATION` per second, and the
    vertical speed does not rise as fast: after an exit the speed falls as
    the drag takes the aircraft's away, the fall speeding up at nearly 1 g
    (a hop and pop with a gap from 0.6 s after its exit had its opening
    taken as under way before the gap, and its deploy put 0.2 s after the
    exit, as observed).
    """
    return (falling > DECELERATION) & (rise < DECELERATION)


def _opening_under_way(
    vd: np.ndarray, speed: np.ndarray, altitude: np.ndarray, falling: np.ndarray, slowing: np.ndarray
) -> np.ndarray:
    """Whether an opening is under way over the second before each fix, from the vertical speed, the speed [m/s],
    the altitude [m], the speed's fall there [m/s²] and whether it falls as an opening's (:func:`_slowing`).

    The speed falls so, and what slows it is a canopy: the speed is already
    under :data:`CANOPY_SPEED`, or the drag (:func:`_drag_ratio`) is more
    than the weight and more than any body falling freely has at that speed
    (:data:`SLOWEST_FALL`). Taken for an opening, a freeflyer's slowing
    from 65 to 57 m/s before a 20-s gap over the deploy (24-08-03:
    2.4-3.2 m/s², a drag of up to 1.31 weights where a belly flyer's body
    gives 1.36-1.42) puts the deploy where it began, 12.6 s early, as
    observed, and a wingsuit's flare (58 to 46 m/s at up to 6.6 m/s², its
    drag 0.6-0.96 weights: the speed goes into height) 6.8 s early.
    """
    drag = _drag_ratio(vd, speed, falling)
    free = speed**2 * standard_density(altitude) / (SEA_LEVEL_DENSITY * SLOWEST_FALL**2)
    return slowing & ((speed < CANOPY_SPEED) | (drag > np.maximum(free, 1.0)))


def _energy_sink(vd: np.ndarray, speed: np.ndarray, decel: np.ndarray) -> np.ndarray:
    """The total-energy sink ``v_d + V·a/g`` [m/s] of the vertical speed, the speed [m/s] and its deceleration [m/s²].

    What a glider's compensated variometer reads: the height and speed
    energy lost per second over the weight, the drag's power over the
    weight, ``(D/W)·V``.
    """
    return vd + speed * decel / STANDARD_GRAVITY


def _drag_ratio(vd: np.ndarray, speed: np.ndarray, decel: np.ndarray) -> np.ndarray:
    """The drag over the weight [-] from the vertical speed, the speed [m/s] and its deceleration [m/s²] (0 at rest).

    Along the flight path ``dV/dt = g·v_d/V − D/m``: the energy sink
    (:func:`_energy_sink`) over the speed. A fall at its terminal speed has
    1, a glide its ``v_d/V``, a fall in a vacuum 0. The ground speed stands
    for the airspeed: a horizontal wind of 10 m/s makes a vertical fall at
    its terminal 55 m/s read 0.98 weights.
    """
    sink = _energy_sink(vd, speed, decel)
    return np.divide(sink, speed, out=np.zeros_like(sink), where=speed > 0.0)


def _gap_after(t: np.ndarray) -> np.ndarray:
    """True at the last fix before a recording gap that can hold a phase boundary.

    A gap as the track notes them (over GAP_FACTOR times the usual spacing)
    and :data:`PHASE_GAP` or more: a 1-Hz log's spacing is no gap.
    """
    out = np.zeros(t.size, dtype=bool)
    out[:-1] = (np.diff(t) >= PHASE_GAP) & gap_steps(t)
    return out


@dataclass(frozen=True)
class _Boundary:
    """A phase boundary: the first fix on its far side, the instant, and how it is known."""

    index: int
    t: float
    status: str = "observed"
    earliest: float | None = None
    latest: float | None = None
    altitude: float | None = None
    vertical_speed: float | None = None


def _inside_gap(t: np.ndarray, gap_after: np.ndarray, b: _Boundary) -> _Boundary:
    """`b`, in the recording gap its instant lies inside, bounded by the gap's ends, if an observed one does.

    An instant found from the fixes on one side (the line through a fall's
    first fixes, back to where it starts) can lie inside a gap before them:
    no fix saw it (a hop and pop's exit 1.1 s into a 2.2-s gap was
    "observed" at 820.9 s, with no bounds).
    """
    if b.status != "observed":
        return b
    i = int(np.searchsorted(t, b.t))  # the first fix at or after the instant
    if 0 < i < t.size and gap_after[i - 1] and t[i - 1] < b.t < t[i]:
        return replace(b, status="in_gap", earliest=float(t[i - 1]), latest=float(t[i]))
    return b


def find_phases(track: Track) -> JumpPhases:
    """Find the exit, deploy, opening and landing of the first jump in `track`.

    Parameters
    ----------
    track : Track
        The log (:func:`paratrooper.logs.tracks.read_track`).

    Returns
    -------
    JumpPhases
        The phases, with the heights above the ground where it is known.

    Raises
    ------
    NoJumpError
        If the log holds no free fall, or one that never reaches canopy flight, or one whose deploy is not
        below its exit (no fall climbs: the altitude is not what its column says), or has too few fixes for one.
    """
    return next(_jumps(track))


def find_jumps(track: Track) -> tuple[JumpPhases, ...]:
    """Every jump in `track`, in order: each one searched for after the previous one's landing.

    A recording gap longer than :data:`JUMP_GAP` ends the search before it,
    and it begins again after it: no jump spans such a gap.

    Raises
    ------
    NoJumpError
        If the log holds no jump at all (as :func:`find_phases`).
    """
    return tuple(_jumps(track))


def _jumps(track: Track) -> Iterator[JumpPhases]:
    """The jumps of `track`, found one after the other (raises NoJumpError at the end if there was none)."""
    check_track(track)  # a path was an AttributeError from inside ('str' object has no attribute 't')
    stretches = _stretches(track)
    first_error: NoJumpError | None = None
    found = False
    for stretch in stretches:
        signals = _Signals.of(stretch)
        here = 0
        start: int | None = 0
        # the first search always runs, so that a stretch without a jump says why
        while start is not None and (here == 0 or start < stretch.size - 10):
            began = start
            try:
                phases, start = _jump(stretch, signals, began)
            except _NoFall as exc:
                # a glitch of the altitude in a climb (a log without velD differentiates it) is no jump: the
                # search goes on after it, and says why it found none if it finds none
                if first_error is None and here == 0:
                    first_error = exc
                # on past where this search began, whatever the error says: a resume at or before it looped
                start = max(exc.resume, began + 1)
                continue
            except NoJumpError as exc:
                if first_error is None and here == 0:
                    first_error = exc
                break
            here += 1
            found = True
            yield phases
    if not found:
        assert first_error is not None  # every stretch was searched and said why it holds none
        if len(stretches) > 1:
            raise NoJumpError(
                f"{first_error} (searched on either side of {counted(len(stretches) - 1, 'recording gap')} "
                f"longer than {JUMP_GAP:.0f} s, which no jump can span)"
            )
        raise first_error


class _NoFall(NoJumpError):
    """A "free fall" that climbs to its deploy: no jump, and the search resumes at fix `resume`."""

    def __init__(self, message: str, resume: int) -> None:
        super().__init__(message)
        self.resume = resume


def _stretches(track: Track) -> list[Track]:
    """`track` cut at its recording gaps longer than :data:`JUMP_GAP`, each part on the same time axis."""
    t = track.t
    cuts = np.flatnonzero(np.diff(t) > JUMP_GAP)
    if not cuts.size:
        return [track]
    starts = np.concatenate([[0], cuts + 1])
    ends = np.concatenate([cuts, [t.size - 1]])
    return [track.between(float(t[a]), float(t[b])) for a, b in zip(starts, ends, strict=True)]


def _jump(track: Track, s: _Signals, start: int) -> tuple[JumpPhases, int | None]:
    """The first jump at or after fix `start`, and the fix from which to look for the next (None: no more)."""
    t, vd = s.t, s.vd
    if t.size - start < 10:
        raise NoJumpError(f"the log has {counted(t.size - start, 'valid fix', 'valid fixes')}: too few for a jump")
    # fixes 5 s apart gave J4 an exit 59 s early, where the aircraft levelled off, and a deploy 420 m high
    if s.spacing > MAX_SPACING + TIME_RESOLUTION:
        raise NoJumpError(
            f"the log's fixes are {s.spacing:.3g} s apart (the median spacing): too sparse to place a jump's exit, "
            f"deploy and landing, which the rules do at spacings up to {MAX_SPACING:g} s"
        )
    exit_ = _inside_gap(t, s.gap_after, _find_exit(track, s, start))
    i_exit = exit_.index
    canopy = _canopy_index(t, s.speed, vd, i_exit)
    if canopy is None:
        raise NoJumpError(
            f"a free fall starts at t = {exit_.t:.1f} s but the log never shows canopy flight after it "
            "(it ends in free fall, or the speed never drops below half its peak)"
        )
    deploy, i_peak, i_end, i_settled = _opening(track, s, canopy, exit_)
    deploy = _inside_gap(t, s.gap_after, deploy)
    i_deploy = deploy.index
    landing, stop = _landing(track, s, i_end)
    ground, source = _ground(t, track, stop, i_exit, start)
    if landing is not None and landing.status == "in_gap" and ground is not None:
        landing = _landing_in_gap(track, landing, ground)
    descent_rate = None
    last = landing.index if landing is not None else t.size - 1
    under_canopy = (t >= t[i_end]) & (t <= t[last])
    # a log that ends within CANOPY_MEASURED of the opening's end holds the end of the slowing, not a canopy's
    # descent (J3 cut 2-8 s after it: 11.9-14 m/s, refused as an altitude in feet above 12): not known
    if under_canopy.sum() >= 3 and (landing is not None or t[last] - t[i_end] >= CANOPY_MEASURED):
        descent_rate = float(np.median(vd[under_canopy]))
        if descent_rate > MAX_CANOPY_DESCENT:
            raise NoJumpError(
                f"the canopy flight found from t = {t[i_end]:.1f} s descends at {descent_rate:.1f} m/s (median), "
                f"faster than any canopy a jumper lands under ({MAX_CANOPY_DESCENT:g} m/s): is the altitude in "
                "metres, and its vertical speed that of a body?"
            )
    # up to the opening's peak drag, not the deploy: a short fall still speeds up at the deploy and for the fix or
    # two until the canopy bites (a hop-and-pop's fastest fix is the deploy's own or after it), and by the peak drag
    # the opening has taken the speed well down
    ff = slice(i_exit, max(i_peak + 1, i_exit + 1))
    i_vmax = i_exit + int(np.argmax(vd[ff]))
    peak = _peak_by_gap(track, s.gap_after, i_vmax, ff)
    imu_peak, imu_t = _imu_peak(track, deploy.t - 1.0, t[i_end] + 1.0)
    opening = LoggedOpening(
        t_start=deploy.t,
        t_end=float(t[i_end]),
        duration=float(t[i_end] - deploy.t),
        t_peak=float(t[i_peak]),
        peak_drag_g=float(np.max(s.force[i_deploy : i_end + 1])),
        peak_drag_g_imu=imu_peak,
        t_peak_imu=imu_t,
        pressure_altitude=_pressure_altitude(track, deploy.t),
        t_settled=float(t[i_settled]),
        unseen=_unseen(t, s.gap_after, deploy.t, float(t[i_end])),
    )

    def moment(b: _Boundary) -> Moment:
        when = b.t
        altitude = float(np.interp(when, t, track.altitude)) if b.altitude is None else b.altitude
        horizontal = None
        if s.horizontal is not None:
            k = b.index if b.status != "observed" else None
            horizontal = float(s.horizontal[k] if k is not None else np.interp(when, t, s.horizontal))
        speed = float(np.interp(when, t, vd)) if b.vertical_speed is None else b.vertical_speed
        return Moment(
            t=when,
            time=track.utc_at(when),
            altitude=altitude,
            height=None if ground is None else altitude - ground,
            vertical_speed=speed,
            horizontal_speed=horizontal,
            status=b.status,
            earliest=b.earliest,
            latest=b.latest,
        )

    exit_moment = moment(exit_)
    deploy_moment = moment(deploy)
    between = (t > exit_.t) & (t < deploy.t)
    exit_speed = math.hypot(exit_moment.vertical_speed, exit_moment.horizontal_speed or 0.0)
    # the most a body can climb above its exit: all its speed there turned into height, and the fixes' noise
    can_climb = exit_speed**2 / (2.0 * STANDARD_GRAVITY) + CLIMB_NOISE
    climbed = float(np.max(track.altitude[between]) - exit_moment.altitude) if between.any() else -math.inf
    if deploy_moment.altitude >= exit_moment.altitude or climbed > can_climb:
        # no body falls upward: the exit tests fired on the wobbles of a climb or a rest, as they do on speeds
        # differentiated from an altitude in feet (3.28 times too fast) or a noisy one (a glitch of 30 m in a
        # climb, the aircraft climbing 2 km more before the real exit); the "jump" is nonsense
        raise _NoFall(
            f"the free fall found from t = {exit_.t:.1f} s to the deploy at t = {deploy.t:.1f} s climbs from an "
            f"altitude of {exit_moment.altitude:.0f} to {deploy_moment.altitude:.0f}, which no fall does: the exit "
            "found is no exit (is the altitude in metres, and its vertical speed that of a body?)",
            exit_.index + 1,
        )
    phases = JumpPhases(
        exit=exit_moment,
        deploy=deploy_moment,
        opening=opening,
        landing=moment(landing) if landing is not None else None,
        ground_elevation=ground,
        ground_source=source,
        freefall_time=float(deploy.t - exit_.t),
        peak_vertical_speed=moment(peak),
        canopy_descent_rate=descent_rate,
        log_end=float(t[-1]),
    )
    kind, evidence = classify(track, phases, start)
    phases = JumpPhases(**{**{f: getattr(phases, f) for f in _FIELDS}, "kind": kind, "kind_evidence": evidence})
    return phases, stop


_FIELDS = tuple(f for f in JumpPhases.__dataclass_fields__ if f not in ("kind", "kind_evidence"))


def _find_exit(track: Track, s: _Signals, start: int) -> _Boundary:
    """The exit of the first jump at or after `start` (see the module notes)."""
    t, vd = s.t, s.vd
    n = t.size
    if start == 0 and _begins_under_canopy(s):
        return _exit_after_canopy_start(track, s)
    if start == 0:
        first = t <= t[0] + EXIT_HOLD
        if float(np.median(vd[first])) >= AIRCRAFT_MAX_DESCENT:
            return _Boundary(0, float(t[0]), "before_log", None, float(t[0]))
    # gaps of PHASE_GAP or more inside a window: its rise is the gap test's
    marks = np.concatenate([[0], np.cumsum(s.gap_after)])
    index = np.arange(n)
    candidates: list[tuple[int, int]] = []
    for window, slow in ((EXIT_WINDOW, False), (SLOW_EXIT_WINDOW, True)):
        later = np.searchsorted(t, t + window, side="right") - 1
        ok = (index >= start) & (vd[later] - vd >= EXIT_RISE) & (vd[later] >= EXIT_MIN_DOWN)
        ok &= (t[later] - t) >= 0.8 * window
        ok &= marks[later] - marks[index] == 0
        if slow:
            sums = np.concatenate([[0.0], np.cumsum(s.force)])
            mean_force = (sums[later + 1] - sums[index]) / (later + 1 - index)
            ok &= mean_force < SLOW_EXIT_FORCE
            # a body out of an aircraft that still climbs is pulled down by its weight and its drag, at more
            # than 1 g: its climb turns into a fall within a second or two (the fast test's); a climb turned
            # into a descent over seconds is the aircraft pushing over. The slow rise starts from level flight
            # or a descent (within the fixes' noise, STOP_VERTICAL).
            ok &= vd >= -STOP_VERTICAL
        candidates += [(int(i), int(later[i])) for i in np.flatnonzero(ok)]
    candidates.sort()
    found: list[tuple[float, int]] = []
    for i, k in candidates:
        if _holds(t, vd, k, vd[i] + EXIT_RISE) and not _under_canopy_before(s, i):
            found.append((_exit_time(t, vd, i), i))
            break
    energy = _energy_exit(s, start, marks)
    if energy is not None and not _under_canopy_before(s, energy[1]):
        found.append(energy)
    observed = min(found)[1] if found else None
    in_gap = None
    for gap in np.flatnonzero(s.gap_after[start:]) + start:
        a = int(gap)
        if observed is not None and a >= observed:
            break
        b = a + 1
        base = _before(t, vd, a)
        falls = vd[b] - base >= EXIT_RISE and vd[b] >= EXIT_MIN_DOWN and _holds(t, vd, b, base + EXIT_RISE)
        falls = falls and _fall_fits_gap(track, a)
        # or they lose energy as a body out of the aircraft, their vertical speed still growing slowly (a wingsuit's:
        # 3.9 m/s down after a 2-s gap over the exit, from 1.0 before it, had its exit put at the deploy, 125 s late)
        falls = falls or _sinks_across(track, s, a)
        # or the fall found starts at the gap's end already under way: it began in the gap
        begun = observed is not None and t[observed] <= t[b] + SMOOTHING and vd[b] - base >= EXIT_EVIDENT
        # or the fall is under way before the gap and the canopy after it (a hop and pop opening in the gap):
        # the fixes before it cannot hold the rise for EXIT_HOLD, and a spiral under the canopy 50 s later
        # was taken for the exit
        # and the fixes after it are slower than a canopy's speed or still slowing down, as an opening's: a
        # receiver's glitch before a gap (J6 at 1 Hz: 3 to 10 m/s in the second before a 2-s gap, 6 m/s after
        # it at 52 m/s, level) looks like a fall's start, and the exit was put 8 to 10 s early
        # (slower after the gap, or an opening still under way there: a hop and pop 0.6 s out, at 6 m/s, is
        # past 20 m/s while its canopy opens after a 4-s gap)
        rise = _fall_before_gap(t, vd, a)
        cut = rise is not None and (vd[b] < vd[a] or s.ahead[b] > DECELERATION)
        cut = cut and (s.speed[b] < CANOPY_SPEED or s.ahead[b] > DECELERATION)
        if falls or begun or cut:
            in_gap = int(a)
            break
        if rise is None and _fall_unseen(track, s, a):  # a fall seen before the gap is not unseen
            lost, _, _ = _across_gap(track, a)
            _, still = _stops(t, track)
            landed = _first_lasting(t, still, b, n)
            raise _NoFall(
                f"the recording gap from t = {t[a]:.1f} s to {t[b]:.1f} s holds a whole free fall, its exit and its "
                f"opening: {lost:.0f} m lost in {t[b] - t[a]:.1f} s, faster than a canopy descends "
                f"({MAX_CANOPY_DESCENT:g} m/s), from an aircraft's flight to a canopy's; the log has no fix "
                "of it",
                n if landed is None else landed + 1,
            )
    if in_gap is not None:
        # `rise` is the fall before this gap, as the loop found it
        if rise is not None and s.gap_after[rise:in_gap].any():
            # the fall's start is across an earlier gap: its fixes do not show when, and the exit is in that gap
            # (24-08-10 with two fixes falling at 15 m/s between two 4-s gaps had it at the aircraft's last fix,
            # 3 s early, as observed)
            return _exit_in_gap(track, s, rise + int(np.argmax(s.gap_after[rise:in_gap])))
        if rise is not None:
            when = _exit_time(t, vd, rise)
            return _Boundary(max(rise, int(np.searchsorted(t, when))), when)
        exit_ = _exit_in_gap(track, s, in_gap)
        left = _left_level(t, vd, in_gap)
        if left is not None and exit_.earliest is not None and t[left] < exit_.earliest:
            # the fixes before the gap already fall faster than the aircraft, too slowly for the fast exit's rate
            # (a wingsuit's, 1.6 to 5.1 m/s over the second before a 2-s gap): the fall may have begun at the
            # last of them at its speed, before the gap (bounded by the gap, the exit was 0.9 s before them)
            exit_ = replace(exit_, earliest=float(t[left]))
        return exit_
    if start == 0 and _begins_gliding(s):
        # begun in a glide (a wingsuit's) that no aircraft is told apart from: the first canopy flight says
        # it was one, unless a fall is found well before it (the surges of an opening are no exit)
        canopy = _canopy_index(t, s.speed, vd, 0)
        if canopy is not None and (not found or min(found)[0] >= t[canopy] - 10.0):
            return _Boundary(0, float(t[0]), "before_log", None, float(t[0]))
    if found:
        when, i = min(found)
        if i == 0 and vd[0] >= EXIT_MIN_DOWN:
            return _Boundary(0, float(t[0]), "before_log", None, float(t[0]))
        return _Boundary(max(i, int(np.searchsorted(t, when))), when)
    back = _exit_before_opening(track, s, start)
    if back is not None:
        return back
    peak = float(np.max(vd[start:]))
    raise NoJumpError(
        f"no jump found: the vertical speed never rises by {EXIT_RISE:g} m/s within {EXIT_WINDOW:g} s "
        f"(or {SLOW_EXIT_WINDOW:g} s below {SLOW_EXIT_FORCE:g} g) and stays up for {EXIT_HOLD:g} s more, "
        f"nor the total-energy sink by {ENERGY_RISE:g} m/s; its peak is {peak:.1f} m/s"
    )


def _energy_exit(s: _Signals, start: int, marks: np.ndarray) -> tuple[float, int] | None:
    """The exit by the total-energy sink (see :data:`ENERGY_RISE`): its instant and first fix, or None.

    The hold (:func:`_sink_hold_end`) starts at the end of the window of the
    rise, or, for a window starting at a recording gap's end, where the sink
    first reached the rise in it. The instant is where the sink (1-s means)
    crosses half-way between its level over the 3 s before
    (:func:`_sink_before`) and its level over the hold.
    """
    t, te = s.t, s.energy_sink
    n = t.size
    index = np.arange(n)
    later = np.searchsorted(t, t + EXIT_WINDOW, side="right") - 1
    c = np.concatenate([[0.0], np.cumsum(te)])
    lo = np.searchsorted(t, t - 3.0, side="left")
    base = (c[index + 1] - c[lo]) / (index + 1 - lo)
    ok = (index >= start) & (te[later] - base >= ENERGY_RISE) & ((t[later] - t) >= 0.8 * EXIT_WINDOW)
    ok &= marks[later] - marks[index] == 0
    for i in np.flatnonzero(ok):
        k = int(later[i])
        if i > 0 and s.gap_after[i - 1]:
            # the window starts at the gap's end, not where the rise began, and its end may be past the sink's
            # peak, where a wingsuit slowed to its glide loses less: the hold starts where the rise reached
            # ENERGY_RISE (#RWL with 1.2 s cut ending 0.3-0.7 s before its exit had its exit put at the deploy)
            k = int(i) + int(np.argmax(te[i : k + 1] - base[i] >= ENERGY_RISE))
        end = _sink_hold_end(s, k)
        if end is None:
            continue
        # the mean found the candidates; the median, which one glitch does not move, decides
        before = _sink_before(s, int(i))
        held = float(np.min(te[k : end + 1]))
        if held < before + ENERGY_RISE or held < ENERGY_RISE:
            continue
        # a glider out of an aircraft keeps flying fast; a canopy opening, which loses as much, does not
        if np.min(s.speed[i : end + 1]) < CANOPY_SPEED:
            continue
        level = 0.5 * (before + float(np.median(te[k : end + 1])))
        j = int(i) + int(np.argmax(te[i:] >= level))
        if j == 0:
            return float(t[0]), 0
        when = float(np.interp(level, [te[j - 1], te[j]], [t[j - 1], t[j]])) if te[j] > te[j - 1] else float(t[j])
        return when, j
    return None


def _sink_before(s: _Signals, i: int) -> float:
    """The total-energy sink before fix `i` [m/s]: its median over the 3 s up to it, which one glitch does not move.

    At least ``-AIRCRAFT_SINK_CHANGE``: no aircraft gains energy faster, and
    a level below it is its speed's noise (J6 at 1 Hz: -40 m/s over the 3 s
    before a 2-s gap, its speed read 56, 65 and 75 m/s; the aircraft's
    15 m/s after the gap, slowing for the jump run, was taken for a body
    out of it, and the exit put 7.7 s early).
    """
    level = float(np.median(s.energy_sink[(s.t >= s.t[i] - 3.0) & (s.t <= s.t[i])]))
    return max(level, -AIRCRAFT_SINK_CHANGE)


def _sink_hold_end(s: _Signals, k: int) -> int | None:
    """The last fix of the total-energy sink's hold from fix `k` (see :data:`ENERGY_RISE`), or None if it cannot hold.

    The hold lasts :data:`EXIT_HOLD`, or more than one fix reaches in a
    sparse log: the sink at a fix is a mean over ±w of slopes over ±w
    (``w`` from :func:`~paratrooper.logs.signals.smoothing_of`), so one
    glitch moves it for ``4w``, 2 s at 5 Hz but 4 s at 1 Hz, longer than
    EXIT_HOLD (J6 at 1.2 s: a glitch of its speed after a gap held the sink
    for 2.5 s, and the exit was put 7 s early in the aircraft; held across
    the gap at 1 Hz, 10 s early). It has no recording gap in it (what no fix
    saw did not hold), and its fixes span 0.8 of it at least.
    """
    t = s.t
    hold = max(EXIT_HOLD, 4.0 * smoothing_of(t) + s.spacing)
    end = int(np.searchsorted(t, t[k] + hold, side="right")) - 1
    if s.gap_after[k:end].any() or t[end] - t[k] < 0.8 * hold:
        return None
    return end


def _sinks_across(track: Track, s: _Signals, a: int) -> bool:
    """Whether the fixes after the gap after fix `a` lose energy as a body out of the aircraft does, those before it not.

    Over the hold from the first fix after the gap (:func:`_sink_hold_end`),
    flying at :data:`CANOPY_SPEED` or more, the total-energy sink is
    :data:`ENERGY_RISE` above its level before the gap (:func:`_sink_before`)
    on the whole (its median), and never within :data:`AIRCRAFT_SINK_CHANGE`
    of it; the altitude lost across the gap is one a fall can lose
    (:func:`_fall_fits_gap`).

    The energy test's own hold begins as its rise reaches the threshold,
    near the sink's peak, and all of it must stay ENERGY_RISE up. Across a
    gap the hold begins at the gap's end, up to seconds after the exit,
    where a wingsuit slowed to its glide loses less (labelled log #RWL 3.5 s
    out of a 62-m/s aircraft: 13.5 m/s more than the aircraft, #703 5 s out
    of a 52-m/s one: 13.8), while its vertical speed has grown by a few m/s
    only. The hold's least sink still keeps out a receiver's glitch: a speed
    reading 10 m/s fast for the first 0.8 s after a gap raises the sink for
    most of the hold's fixes, not for its last ones.
    """
    b = a + 1
    end = _sink_hold_end(s, b)
    if end is None or np.min(s.speed[b : end + 1]) < CANOPY_SPEED:
        return False
    before = _sink_before(s, a)
    held = s.energy_sink[b : end + 1]
    level = float(np.median(held))
    risen = level >= before + ENERGY_RISE and level >= ENERGY_RISE
    return risen and float(np.min(held)) >= before + AIRCRAFT_SINK_CHANGE and _fall_fits_gap(track, a)


def _begins_gliding(s: _Signals) -> bool:
    """Whether the log begins in fast, descending flight: speed at least CANOPY_SPEED, sinking EXIT_MIN_DOWN or more."""
    first = s.t <= s.t[0] + EXIT_HOLD
    return bool(np.median(s.speed[first]) >= CANOPY_SPEED and np.median(s.vd[first]) >= EXIT_MIN_DOWN)


def _under_canopy_before(s: _Signals, i: int) -> bool:
    """Whether the CANOPY_HOLD before a fall found at fix `i` is canopy flight: slower than CANOPY_SPEED, sinking CANOPY_MIN_DESCENT or more.

    A fall that starts from canopy flight is a spiral or a swoop under the
    canopy, no exit (a hop and pop whose exit and opening were both in a
    recording gap had its spiral 50 s later taken for a tracking jump).
    """
    # ending EXIT_WINDOW before the fix: a rise is found up to that much after it began
    end = float(s.t[i]) - EXIT_WINDOW
    return _canopy_between(s, end - CANOPY_HOLD, end)


def _canopy_between(s: _Signals, start: float, end: float) -> bool:
    """Whether the fixes from `start` to `end` [s] fly as under a canopy: slower than CANOPY_SPEED, sinking CANOPY_MIN_DESCENT or more.

    The fixes must cover 0.8 of the span at least (the rule of a hold).
    """
    inside = (s.t >= start) & (s.t <= end)
    if not inside.any() or s.t[inside][-1] - s.t[inside][0] < 0.8 * (end - start):
        return False
    return bool(np.all(s.speed[inside] < CANOPY_SPEED) and np.median(s.vd[inside]) >= CANOPY_MIN_DESCENT)


def _begins_under_canopy(s: _Signals) -> bool:
    """Whether the log begins in canopy flight: for CANOPY_HOLD, slower than CANOPY_SPEED, sinking CANOPY_MIN_DESCENT or more.

    No aircraft carrying jumpers flies so slowly while it descends (a
    Cessna 182 stalls near 25 m/s): the logger was switched on under an open
    canopy, after the exit and the opening.
    """
    return _canopy_between(s, float(s.t[0]), float(s.t[0]) + CANOPY_HOLD)


def _exit_after_canopy_start(track: Track, s: _Signals) -> _Boundary:
    """The exit of the first jump after the landing of a log begun under an open canopy.

    The canopy flight it begins with is no jump's: its exit and opening are
    before the log, and a swoop or a spiral in it is no free fall (it was
    taken for a wingsuit's, "deployed" 3 m above the ground).
    """
    t = s.t
    _, still = _stops(t, track)
    stop = _first_lasting(t, still, 0, t.size)
    begun = (
        f"the log begins under an open canopy (slower than {CANOPY_SPEED:g} m/s, sinking "
        f"{float(np.median(s.vd[t <= t[0] + CANOPY_HOLD])):.1f} m/s): its exit and opening are before its first fix"
    )
    if stop is None:
        raise NoJumpError(f"{begun}, and it never lands")
    try:
        return _find_exit(track, s, stop)
    except NoJumpError as exc:
        raise NoJumpError(f"{begun}; after its landing at t = {t[stop]:.1f} s, {exc}") from None


#: The fallback exit: the end of the last LEVEL_TIME [s] of level flight, climb or rest before a canopy
#: opening (see :func:`_exit_before_opening`).
LEVEL_TIME = 10.0


def _exit_before_opening(track: Track, s: _Signals, start: int) -> _Boundary | None:
    """When no test found an exit, the exit found back from the canopy opening, or None.

    A glider that starts flying as it leaves (a wingsuit off a cliff, or out of
    a slow aircraft) may show none of the tests' signs. Its opening does show:
    from the first canopy flight, go back to the last :data:`LEVEL_TIME` of
    flight or rest that did not descend (2-s means of the vertical speed
    under :data:`STOP_VERTICAL`; a wingsuit's flare levels off for a second or
    two, not ten). The exit is at its end, if a fall of at least
    :data:`EXIT_RISE` follows it before the canopy.
    """
    t, vd = s.t, s.vd
    canopy = _canopy_index(t, s.speed, vd, start)
    if canopy is None:
        return None
    level = running_mean(t, vd, 1.0) < STOP_VERTICAL
    run_end = None
    i = canopy
    while i > start:
        if level[i]:
            j = i
            while j > start and level[j - 1] and not s.gap_after[j - 1]:
                j -= 1
            if t[i] - t[j] >= LEVEL_TIME:
                run_end = i
                break
            i = j
        i -= 1
    if run_end is None or t[canopy] - t[run_end] < 3.0:
        return None
    if np.max(vd[run_end:canopy]) < vd[run_end] + EXIT_RISE:
        return None
    if s.gap_after[run_end]:
        # the rest ends at a recording gap: the fall began in it
        return _exit_in_gap(track, s, run_end)
    return _Boundary(run_end, _exit_time(t, vd, run_end))


def _across_gap(track: Track, a: int) -> tuple[float, float, float]:
    """The altitude lost [m] across the gap after fix `a`, the gap's length [s], and the two fixes' vertical accuracy [m] (10 m each where the log does not say)."""
    b = a + 1
    accuracy = track.v_acc[[a, b]]
    slack = float(np.sum(np.where(np.isfinite(accuracy), accuracy, 10.0)))
    return float(track.altitude[a] - track.altitude[b]), float(track.t[b] - track.t[a]), slack


def _fall_fits_gap(track: Track, a: int) -> bool:
    """Whether the altitude lost across the gap after fix `a` is one a fall can lose.

    A body that leaves an aircraft and falls freely speeds up towards its
    terminal speed (a wingsuit may dive faster for a while, then pull out):
    across the gap it descends no faster on average than the fastest
    vertical speed at the gap's ends and over the 10 s after it, give or take
    the two fixes' vertical accuracy (:func:`_across_gap`).
    A log that claims more (a cold start's fixes 3 km off) holds no exit there.
    """
    t = track.t
    b = a + 1
    lost, span, slack = _across_gap(track, a)
    after = (t >= t[b]) & (t <= t[b] + 10.0)
    fastest = max(float(track.vel_down[a]), float(np.max(track.vel_down[after])))
    return lost <= fastest * span + slack


def _fall_unseen(track: Track, s: _Signals, a: int) -> bool:
    """Whether the gap after fix `a` holds a whole free fall: from an aircraft's flight to a canopy's, losing more than a canopy can.

    A canopy descends at most :data:`MAX_CANOPY_DESCENT`; across the gap the
    altitude falls faster than that, give or take the two fixes' vertical
    accuracy, and the flight before it is an aircraft's, not a spiral's
    under the canopy: it descends slower than :data:`EXIT_MIN_DOWN`, or
    flies faster than :data:`CANOPY_SPEED` and descends slower than
    :data:`MAX_CANOPY_DESCENT` (an aircraft letting down at 5-6 m/s),
    while the flight after it is a canopy's (or an opening's, canopy flight
    within :data:`OPENING_TIME`): the exit and the
    opening are both in the gap (a hop and pop whose GPS lost its fix from
    the door to the open canopy), and no fix shows the fall
    (:func:`_across_gap`; the caller asks only where :func:`_fall_before_gap`
    finds no fall begun before the gap).
    """
    t = s.t
    b = a + 1
    lost, span, slack = _across_gap(track, a)
    if lost <= MAX_CANOPY_DESCENT * span + slack:
        return False
    ta, tb = float(t[a]), float(t[b])
    before = (t >= ta - CANOPY_HOLD) & (t <= ta)
    # canopy flight after the gap, or an opening still under way at its end and canopy flight after it (the hop
    # and pop with 12 s cut from 6 s before its exit, slowing from 27 to 17 m/s after the gap, had its exit put in
    # the aircraft 4 s before the gap, as observed)
    opened = _canopy_between(s, tb, tb + CANOPY_HOLD) or (
        s.ahead[b] > DECELERATION and _canopy_between(s, tb + OPENING_TIME, tb + OPENING_TIME + CANOPY_HOLD)
    )
    # taken for no aircraft's, an aircraft letting down at 5-6 m/s left a hop and pop with 6 s cut over its exit
    # to the fallback (the end of its level flight, 10 s before the gap, as observed)
    sink, speed = float(np.median(s.vd[before])), float(np.median(s.speed[before]))
    aircraft = sink < EXIT_MIN_DOWN or (speed > CANOPY_SPEED and sink < MAX_CANOPY_DESCENT)
    return aircraft and opened


def _holds(t: np.ndarray, vd: np.ndarray, k: int, level: float) -> bool:
    """Whether the vertical speed stays at `level` or above for EXIT_HOLD from fix `k` (the hold spanning it).

    A recording gap inside the hold is spanned by the first fix after it, within :data:`HOLD_ACROSS` of the
    hold's end: a fix alone between two 3-s gaps after the exit held nothing, and the exit was put in the second
    gap, 5 s late (or, with 5-s gaps, no jump was found).
    """
    end = int(np.searchsorted(t, t[k] + EXIT_HOLD, side="right")) - 1
    if t[end] - t[k] < 0.8 * EXIT_HOLD and end + 1 < t.size and t[end + 1] <= t[k] + EXIT_HOLD + HOLD_ACROSS:
        end += 1
    return bool(t[end] - t[k] >= 0.8 * EXIT_HOLD and np.min(vd[k : end + 1]) >= level)


def _before(t: np.ndarray, vd: np.ndarray, i: int) -> float:
    """Median vertical speed over the 3 s up to fix `i` (at `i` alone if fewer than 3 fixes)."""
    before = (t >= t[i] - 3.0) & (t <= t[i])
    return float(np.median(vd[before])) if before.sum() >= 3 else float(vd[i])


def _left_level(t: np.ndarray, vd: np.ndarray, a: int) -> int | None:
    """The last fix at the aircraft's speed before fixes up to `a` already :data:`EXIT_EVIDENT` faster, or None.

    The aircraft's speed is its slowest over the :data:`EXIT_WINDOW` twice
    over up to `a`; the fixes at it are those within :data:`STOP_VERTICAL`
    of it, and fix `a` descends at :data:`EXIT_MIN_DOWN` or more.
    """
    before = np.flatnonzero((t >= t[a] - 2.0 * EXIT_WINDOW) & (t <= t[a]))
    slowest = int(before[np.argmin(vd[before])])
    level = float(vd[slowest])
    if vd[a] - level < EXIT_EVIDENT or vd[a] < EXIT_MIN_DOWN:
        return None
    at_level = np.flatnonzero(vd[slowest : a + 1] - level <= STOP_VERTICAL) + slowest
    return int(at_level[-1])


def _fall_before_gap(t: np.ndarray, vd: np.ndarray, a: int) -> int | None:
    """The last fix at the aircraft's speed before a fall that the fixes before the gap after `a` show, or None.

    The fixes up to the gap are already :data:`EXIT_EVIDENT` faster than the
    aircraft (its slowest over the :data:`EXIT_WINDOW` twice over before the
    gap), and rise over the last second before it at the fast exit's rate or
    more (:data:`EXIT_RISE` within :data:`EXIT_WINDOW`, 0.4 g; an aircraft
    pushing over does 0.25 g), to a descent of :data:`EXIT_MIN_DOWN` or more,
    as the fast test's: the body left before the gap, and the fixes show
    when, so the exit is not in the gap (a gap from 1 s after a belly exit
    put it there, 1.3 s late and 8 m low). An aircraft levelling off from a
    climb ends near 0 (J6 pushing over from a 7.5-m/s climb at 0.5 g, level
    at the last fix before a 31-s gap, had its exit put there, 26 s early).
    """
    i = _left_level(t, vd, a)
    if i is None:
        return None
    # the rate over the last second before the gap, or since the fall began if later
    j = max(i, int(np.searchsorted(t, t[a] - 1.0)))
    if j >= a or (vd[a] - vd[j]) / (t[a] - t[j]) < EXIT_RISE / EXIT_WINDOW:
        return None
    return i


def _exit_in_gap(track: Track, s: _Signals, a: int) -> _Boundary:
    """The exit inside the gap after fix `a`: where a fall from the aircraft's state reaches the state after it.

    The aircraft keeps its altitude rate of fix `a`; from the exit the body
    falls under quadratic drag with the terminal speed the fixes after the gap
    show (their largest vertical speed over 10 s, :func:`~paratrooper.physics.closed_form.vertical_fall`);
    the exit is where that fall reaches the altitude of the first fix after
    the gap. Over a gap longer than :data:`GAP_ALTITUDE_LIMIT` the aircraft's
    altitude is not known, and the exit is placed from the fall's vertical
    speed after the gap, as long as that speed tells the time fallen
    (:data:`SPEED_TIMES_EXIT`). A fall already at its terminal speed after the
    gap is placed from the altitude lost, as over a shorter gap, if a fall
    from the aircraft's rate can lose it; if not (the aircraft climbed 3.6 km
    in labelled log 2154's 685-s gap), the speed only bounds it, and the exit
    is the latest it can be (its ``latest``).
    """
    t, vd, h = s.t, s.vd, track.altitude
    b = a + 1
    ta, tb = float(t[a]), float(t[b])
    after = (t >= tb) & (t <= tb + 10.0)
    vt = max(float(np.max(vd[after])), float(vd[b])) * (1.0 + TERMINAL_MARGIN)
    va = float(vd[a])
    ratio = min(max(float(vd[b]) / vt, 0.0), 0.99)
    timed = vt / STANDARD_GRAVITY * TERMINAL_MARGIN / (1.0 - ratio**2) <= SPEED_TIMES_EXIT
    soon = (t >= tb) & (t <= tb + SPEED_GAIN_TIME)
    if timed and np.count_nonzero(soon) >= 3:
        expected = float(vertical_fall(SPEED_GAIN_TIME, float(vd[b]), vt, STANDARD_GRAVITY)[0]) - float(vd[b])
        gained = float(np.polyfit(t[soon], vd[soon], 1)[0]) * SPEED_GAIN_TIME
        timed = gained >= SPEED_GAIN_SHARE * expected

    def miss(te: float) -> float:
        return float(h[a] - va * (te - ta) - vertical_fall(tb - te, va, vt, STANDARD_GRAVITY)[1] - h[b])

    lo, hi = ta, tb
    # over a long gap the altitude lost places the exit only if the aircraft's rate, held across it, does not
    # lose it all (a fall must have): the rate before 2154's 685-s gap, held across it, put the exit at -2763 m
    # after a climb to 6199 m. A fall from the gap's start losing a little less than the log (8 m of 2856 over
    # 58 s, its terminal speed read from 0.4 s of fall before the deploy) puts it there, not where the speed
    # after the gap bounds it: that was 43 s later and 2300 m lower
    fell = miss(hi) > 0.0
    if tb - ta <= GAP_ALTITUDE_LIMIT or (not timed and fell):
        te = _root(miss, lo, hi)
    else:
        # the fall's time from the aircraft's speed to the speed after the gap: its time if the speed is still
        # growing there (timed), else the least it took, and the exit the latest it can be
        te = min(max(tb - time_to_speed(va, float(vd[b]), vt, STANDARD_GRAVITY), ta), tb)
        # the aircraft's altitude is not known either: from the fall after the gap; untimed, te is the latest
        latest = tb if timed else te
        return _Boundary(
            b, te, "in_gap", ta, latest, float(h[b] + vertical_fall(tb - te, 0.0, vt, STANDARD_GRAVITY)[1]), 0.0
        )
    # the fixes before the gap may fall faster and faster already, the exit up to EXIT_WINDOW before it, where the
    # fast exit would be seen (bounded from the gap's start, J3's, 24-08-10's, 4976's and #RWL's exits with a gap
    # from 0.1-1.0 s after them were left out by 0.2-1.0 s)
    onset = _run_into(s, a, vd, rising=True, span=EXIT_WINDOW)
    # beyond the fixes' noise (0.1-0.5 m/s): an aircraft's wandering sink widened the bounds of exits in its gap
    onset = onset if vd[a] - vd[onset] > STOP_VERTICAL else a
    earliest = _onset_bound(s, a, onset, 0)
    return _Boundary(b, te, "in_gap", min(earliest, ta), tb, float(h[a] - va * (te - ta)), va)


def _exit_time(t: np.ndarray, vd: np.ndarray, i: int) -> float:
    """The exit instant: the early free fall's straight line met with the vertical speed before it.

    The line is fitted over a second either side of where the vertical speed
    is half-way up its first :data:`EXIT_RISE`, through the fixes between 2 m/s
    and 12 m/s above the speed before the rise; it is where the fall runs at
    nearly 1 g, and clear of the noise of the last seconds in the aircraft.
    Where fewer than three fixes lie there (a 1-Hz log crosses those 10 m/s
    in one or two fixes), see :func:`_sparse_exit_time`.
    """
    before = (t >= t[i] - 3.0) & (t < t[i])
    base = float(np.median(vd[before])) if before.sum() >= 3 else float(vd[i])
    j = i + int(np.argmax(vd[i:] >= base + 0.5 * EXIT_RISE))
    window = (t >= t[j] - 1.0) & (t <= t[j] + 1.0) & (vd >= base + 2.0) & (vd <= base + 12.0)
    if window.sum() < 3:
        # the fall's start at `i` was the first fix of a window up to SLOW_EXIT_WINDOW long: at 1 Hz it was
        # reported there, 1.5 to 3.6 s early, where the jumper still stood or sat in the aircraft
        return _sparse_exit_time(t, vd, i, j, base)
    slope, intercept = np.polyfit(t[window], vd[window], 1)
    if slope <= 0:
        return float(t[i])
    # the meeting point is kept within the fixes around the rise
    return float(np.clip((base - intercept) / slope, t[i], t[j]))


def _sparse_exit_time(t: np.ndarray, vd: np.ndarray, i: int, j: int, base: float) -> float:
    """The exit instant from the first two fixes of the fall, for fixes too sparse for :func:`_exit_time`'s line.

    The last fix before the half-way fix `j` under 2 m/s above `base` (the
    aircraft's or the ground's vertical speed before the rise) is the last
    one before the fall, ``a``: at nearly 1 g the fall passes 2 m/s within
    0.2 s. The straight line through the next two fixes, both in the fall's
    first :data:`EXIT_WINDOW` (a belly exit's vertical speed grows at a
    steady 7-9 m/s² up to 25 m/s in the shared logs), meets `base` at the
    exit, which is kept between ``a`` and the fix after it: never where the
    fixes still show the aircraft's speed (a receiver's error of 3-5 m/s at
    one fix of the fall, as J6's, would put the line's meeting seconds
    early). Without such fixes, the start of the rise, fix `i`.
    """
    below = np.flatnonzero(vd[i:j] < base + 2.0)
    if below.size == 0:
        return float(t[i])
    a = i + int(below[-1])
    if a + 2 >= t.size or t[a + 2] - t[a] > EXIT_WINDOW + 2.0 * TIME_RESOLUTION:
        return float(t[i])
    slope = float(vd[a + 2] - vd[a + 1]) / float(t[a + 2] - t[a + 1])
    if slope <= 0.0:
        return float(t[i])
    return float(np.clip(t[a + 1] - (vd[a + 1] - base) / slope, t[a], t[a + 1]))


def _recorded(t: np.ndarray) -> np.ndarray:
    """The time recorded up to each fix [s]: the clock's, with each recording gap counted as one usual spacing.

    A gap as the track notes them (over
    :func:`~paratrooper.logs.tracks.gap_steps`).
    The windows of the opening are measured on it, so that a gap inside one
    does not push the fixes on its far side out of it.
    """
    return np.concatenate([[0.0], np.cumsum(np.where(gap_steps(t), spacing(t), np.diff(t)))])


def _canopy_index(t: np.ndarray, speed: np.ndarray, vd: np.ndarray, i_exit: int) -> int | None:
    """First fix of canopy flight after the exit, or None.

    The hold of :data:`CANOPY_HOLD` is counted in recorded time: a recording
    gap (a spacing over :data:`~paratrooper.logs.tracks.GAP_FACTOR` times the
    median) counts as one median spacing, and the hold goes on with the
    fixes after the gap, which must hold as well. A few
    fixes of canopy flight between two gaps are then its first fixes, as
    they are: counted in clock time, their hold would end in the second gap,
    too short, and the opening would be looked for after it, in the canopy
    flight (the deploy reported 25 s late and 280 m low, as observed).
    """
    start = int(np.searchsorted(t, t[i_exit] + 2.0))
    if start >= t.size:
        return None
    peak = np.maximum.accumulate(speed[i_exit:])[start - i_exit :]
    threshold = np.minimum(0.5 * peak, CANOPY_SPEED)
    low = speed[start:] < threshold
    sinking = running_mean(t, vd, 0.5)
    recorded = _recorded(t)
    by_speed = None
    for j in np.flatnonzero(low):
        i = start + int(j)
        end = int(np.searchsorted(recorded, recorded[i] + CANOPY_HOLD, side="right"))
        hold = slice(i, end)
        if not np.all(speed[hold] < 1.2 * threshold[j]):
            continue
        if not (recorded[end - 1] - recorded[i] >= 0.8 * CANOPY_HOLD or end == t.size):
            continue
        if np.mean(vd[hold]) >= CANOPY_MIN_DESCENT and np.min(sinking[hold]) > -STOP_VERTICAL:
            by_speed = i
            break
    by_sink = _canopy_by_sink(t, speed, vd, sinking, recorded, start)
    # the speed's test where a wind does not hide the canopy (it is the earlier in still air, by up to a spacing)
    if by_speed is not None and (by_sink is None or t[by_speed] <= t[by_sink] + CANOPY_HOLD):
        return by_speed
    return by_sink


def _canopy_by_sink(
    t: np.ndarray, speed: np.ndarray, vd: np.ndarray, sinking: np.ndarray, recorded: np.ndarray, start: int
) -> int | None:
    """First fix from `start` of canopy flight told by the vertical speed (see :data:`CANOPY_SINK_HOLD`), or None.

    `sinking` is the vertical speed's 1-s means and `recorded` the time
    recorded up to each fix (:func:`_recorded`).
    """
    slow = (sinking < MAX_CANOPY_DESCENT) & (speed < WINDY_CANOPY_SPEED)
    fell = vd >= FALL_SEEN
    fell_at = np.where(fell, np.arange(t.size), -1)
    last_fall = np.maximum.accumulate(fell_at)
    after_fall = (last_fall >= 0) & (recorded - recorded[np.maximum(last_fall, 0)] <= OPENING_BACK)
    for i in np.flatnonzero((slow & after_fall)[start:]) + start:
        end = int(np.searchsorted(recorded, recorded[i] + CANOPY_SINK_HOLD, side="right"))
        hold = slice(int(i), end)
        if recorded[end - 1] - recorded[i] < 0.8 * CANOPY_SINK_HOLD or not np.all(slow[hold]):
            continue
        if np.mean(vd[hold]) >= CANOPY_MIN_DESCENT and np.min(sinking[hold]) > -STOP_VERTICAL:
            return int(i)
    return None


def _opening(track: Track, s: _Signals, canopy: int, exit_: _Boundary) -> tuple[_Boundary, int, int, int]:
    """The deploy, the peak deceleration, the end of the inflation and the settled canopy flight.

    `decel` is the deceleration over centred windows, `ahead` over the second
    after each fix: the inflation ends at the first fix after the peak from
    which the speed no longer falls by more than :data:`DECELERATION` over the
    next second (a centred window would put it half a window late), and the
    canopy flight has settled at the first fix from there from which the
    vertical speed does not either: as a ram-air canopy pitches to its trim
    after inflating, it trades sink for forward speed, the speed level while
    the sink still falls by 3-5 m/s² (#RWL of the labelled logs: 12 to 4 m/s
    over 4 s after the speed has settled), and the labels put its flight
    after that. The peak is looked for from 10 s before the first fix of
    canopy flight to 3 s after its hold, in recorded time (:func:`_recorded`):
    a slow glider (a tracking suit at 23 m/s, base_3407) passes the canopy
    test before it opens, and its opening's deceleration follows within
    seconds; an opening seen up to a long recording gap, canopy flight after
    it, is within reach (counted on the clock, J3 with 13 s cut from 1 s after
    its deploy had its "deploy" put at a turn under the canopy 21 s later).
    A deploy never comes before the exit.

    Back from the peak, the deploy is the fix before the deceleration first
    exceeded the threshold. A recording gap met on the way back holds the
    deploy unless the fixes before it show an opening begun
    (:func:`_opening_begun`): then it began before the gap, and the walk
    goes on there. A slowing there that is no canopy's (a freeflyer's change
    of position, a wingsuit's flare) leaves the deploy in the gap.
    """
    t, decel, ahead = s.t, s.decel, s.ahead
    first = max(exit_.index, int(np.searchsorted(t, exit_.t, side="right")))
    gap = _deploy_gap(s, canopy, first)
    low = first if gap is None else gap + 1
    recorded = s.recorded
    late = recorded[canopy] + CANOPY_HOLD + 3.0
    window = np.flatnonzero(
        (recorded >= recorded[canopy] - OPENING_BACK) & (recorded <= late) & (np.arange(t.size) >= low)
    )
    if window.size == 0:
        window = np.array([canopy])
    i_peak = int(window[np.argmax(decel[window])])
    i_end = i_peak
    while i_end < t.size - 1 and ahead[i_end] > DECELERATION:
        i_end += 1
    i_end = max(i_end, canopy)
    i_settled = i_end
    while i_settled < t.size - 1 and (ahead[i_settled] > DECELERATION or s.sink_ahead[i_settled] > DECELERATION):
        i_settled += 1
    if gap is not None:
        return _deploy_in_gap(track, s, gap, canopy, exit_.t), i_peak, i_end, i_settled
    i_deploy = i_peak
    while i_deploy > first + 1:
        k = i_deploy - 1
        # at the last fix before a gap, an opening begun there (a centred window there holds one side only, and
        # its slope the noise of its last fixes: 2.9 m/s² on J6 2 s before its deploy, 1.0 in the whole log)
        # the ground speed's fall dips where a canopy's surge forward meets a tailwind (the speed level for 0.4 s
        # of a 16 m/s canopy's opening with 10 m/s behind it, the deploy put 2.4 s late); the load does not
        if (not _opening_begun(s, k)) if s.gap_after[k] else (decel[k] <= DECELERATION and s.force[k] <= OPENING_LOAD):
            bridged = None if s.gap_after[k] else _dip_bridged(s, k, first)
            if bridged is None:
                break
            k = bridged
        i_deploy = k
    if i_deploy - 1 >= first and s.gap_after[i_deploy - 1]:
        # slowing after the gap and no opening before it: the opening began in it (one step back put the deploy at
        # the gap's start as observed, 2 s early on J3 with 2.4 s cut from 2 s before it)
        return _deploy_in_gap(track, s, i_deploy - 1, canopy, exit_.t), i_peak, i_end, i_settled
    # the fix where the deceleration is first above the threshold is one step after it started, where the
    # window is SMOOTHING wide; a window widened to hold fixes a spacing apart already rises up to a spacing
    # early, and the step back put the deploys of J3, J4 and J6 thinned to 1-1.2 s 1.6-2.2 s early
    if smoothing_of(t) <= SMOOTHING:
        i_deploy = max(i_deploy - 1, first)
    return _Boundary(i_deploy, float(t[i_deploy])), i_peak, i_end, i_settled


def _dip_bridged(s: _Signals, k: int, first: int) -> int | None:
    """The fix before `k`, on its side of any gap, where the opening's deceleration is over the threshold again, or None.

    Back from fix `k` (not after `first`) over at most :data:`DIP_SPAN` of
    fixes all bearing more than :data:`DIP_LOAD`: an opening's load holds
    through its whole deceleration, which a wind dips in the ground speed
    (a hop and pop's opening with 15 m/s across its surge: its ground speed
    slowed by under 2 m/s² for 1.6 s, at 1.3-1.4 g, and its deploy was put
    2.2 s late). A fall's load is its weight's, 1 g (1.0 to 1.3 in its
    fixes' noise).
    """
    t = s.t
    j = k
    while j > first and not s.gap_after[j - 1] and t[k] - t[j - 1] <= DIP_SPAN and s.force[j] > DIP_LOAD:
        j -= 1
        if s.decel[j] > DECELERATION:
            return j
    return None


def _opening_begun(s: _Signals, a: int) -> bool:
    """Whether the fixes up to `a`, the last before a recording gap, show an opening begun before the gap.

    An opening is under way at `a` (:func:`_opening_under_way`), or the
    speed still falls by more than :data:`DECELERATION` there, at the end
    of a slowing that has either taken the speed under :data:`CANOPY_SPEED`
    with a drag over the weight (:func:`_drag_ratio`), the sink rising as
    the canopy pitches the jumper under it (a wingsuit from 35 to 25 m/s
    over 1.4 s, its sink from 7 to 17 m/s, which the test for an exit's
    slowing leaves out), or has levelled the fall, its sink brought under
    :data:`LEVELLED` times its rate where the slowing began (a wingsuit BASE
    jump's opening, 18 to 0.3 m/s): no flare before a pull, no change of a
    freeflyer's position, slows either so much. The slowing's run is the
    fixes before `a` slowing so, on its side of any other gap. Taken for
    no opening, a slow opening with a gap 2-5 s after its start had its
    deploy put in the gap, 3.6-6.6 s late, bounded from the gap's start.
    """
    vd, speed, decel = s.vd, s.speed, s.decel
    if s.opening[a]:
        return True
    if decel[a] <= DECELERATION:
        return False
    begin = _slowing_start(s, a)
    if begin == a:
        return False
    drag = _drag_ratio(vd[a : a + 1], speed[a : a + 1], decel[a : a + 1])[0]
    under_canopy = speed[a] < CANOPY_SPEED and drag > 1.0
    # a fall's sink, not an aircraft's: out of a level aircraft the speed falls as the drag takes its away
    levelled = vd[begin] >= EXIT_MIN_DOWN and np.min(vd[begin : a + 1]) < LEVELLED * vd[begin]
    return bool(under_canopy or levelled)


def _slowing_start(s: _Signals, a: int) -> int:
    """The first of the fixes up to `a` whose speed falls by more than :data:`DECELERATION`, on `a`'s side of any gap (`a` when none before it does)."""
    begin = a
    while begin > 0 and not s.gap_after[begin - 1] and s.decel[begin - 1] > DECELERATION:
        begin -= 1
    return begin


def _run_into(s: _Signals, a: int, values: np.ndarray, rising: bool, span: float, falling_only: bool = False) -> int:
    """The first fix of the run of fixes up to `a` over which `values` rise (or fall) from each to the next.

    At most `span` [s] before `a`, on `a`'s side of any gap, and, with
    `falling_only`, over fixes falling at :data:`EXIT_MIN_DOWN` or more; `a`
    without such a run. The first fix is where the change began, the last
    before it.
    """
    t = s.t
    k = a
    while k > 0 and not s.gap_after[k - 1] and t[a] - t[k - 1] <= span:
        step = values[k] - values[k - 1]
        if (step <= 0.0 if rising else step >= 0.0) or (falling_only and s.vd[k - 1] < EXIT_MIN_DOWN):
            break
        k -= 1
    return k


def _onset_bound(s: _Signals, a: int, onset: int, first: int) -> float:
    """The earliest an instant in the gap after fix `a` can be, a change having begun at fix `onset` before it.

    From the fix before `onset`, as an observed instant is put (the
    centred window's step back), but not across a gap nor before fix
    `first`; the gap's start without a change before it.
    """
    if onset < a and onset > 0 and not s.gap_after[onset - 1]:
        onset -= 1
    return float(s.t[max(onset, first)])


def _deploy_gap(s: _Signals, canopy: int, first: int) -> int | None:
    """The last fix before a recording gap in which the opening began, or None.

    A candidate gap: the speed falls across it by 5 m/s or more (beyond the
    fixes' noise), the fixes before it show no opening begun
    (:func:`_opening_begun`) and, if the speed falls there all the same
    (a freeflyer's change of position, a wingsuit's flare), the fixes after
    it fly at a canopy's speed (under :data:`CANOPY_SPEED`: across a shorter
    gap the slowing may go on, and the opening come after it, as after a gap
    of 1.2 s in a wingsuit's flare 5 s before its deploy), it
    ends at most 3 s after canopy flight is reached and at most 10 s of recorded time
    before it, and either the speed falls across it by more than
    :data:`DECELERATION` per second (a gap within the opening), or the speed
    still falls by more than that after it (the opening under way at its end),
    or the first fix after it is already the first of canopy flight: from
    free fall before the gap to canopy flight after it, the whole opening is
    in the gap, however long (a 20-s gap over a ram-air opening loses 32 m/s,
    1.6 m/s², and the opening must not be replaced by a turn under the canopy
    after it). Of the candidates, the opening is in the one across which the
    speed falls most: an opening loses 30-45 m/s, a canopy pitching to its
    trim after it or a jumper slowing before the pull 10 or so (a fix under
    the canopy between two gaps of 24-08-10, 15 m/s down against 45 in the
    free fall, had its deploy put in the second gap, 8 s late and 215 m low).
    """
    t, speed, recorded = s.t, s.speed, s.recorded
    best: int | None = None
    for a in np.flatnonzero(s.gap_after[first : canopy + 1])[::-1] + first:
        b = a + 1
        if recorded[b] < recorded[canopy] - 10.0:
            break
        drop = speed[a] - speed[b]
        if drop < 5.0 or _opening_begun(s, int(a)) or (s.slowing[a] and speed[b] >= CANOPY_SPEED):
            continue
        # the opening under way at the gap's end: it began in the gap, however long (an average over a
        # 10-s gap of a 3-s opening is below the threshold)
        if drop >= DECELERATION * (t[b] - t[a]) or b == canopy or s.ahead[b] > DECELERATION:
            if best is None or drop > speed[best] - speed[best + 1]:
                best = int(a)
    return best


def _deploy_in_gap(track: Track, s: _Signals, a: int, canopy: int, exit_t: float) -> _Boundary:
    """The deploy inside the gap after fix `a`, from the altitude lost across the gap (the exit at `exit_t` [s]).

    Notes
    -----
    From fix `a` the body falls under quadratic drag from its vertical speed
    there, ``v_a``, toward the terminal speed ``v_t`` (:func:`~paratrooper.physics.closed_form.vertical_fall`)
    until the deploy ``t_d``; its vertical speed then falls linearly over
    :data:`OPENING_TIME` ``T`` to the canopy's descent rate ``v_c``, which it
    keeps. The deploy is the ``t_d`` at which the altitude so lost by the
    gap's end ``t_b`` is the altitude lost across the gap; the later the
    deploy, the more is lost, so there is one (the gap's start when the
    altitude lost is no more than a deploy there loses). ``v_t`` is the one whose drag
    gives the vertical acceleration ``a`` over the second before the gap,
    ``v_t = v_a/√(1 − a/g)`` (``a/g`` in 0 to :data:`MAX_FALL_SHARE`): a fall
    at its terminal speed, or a wingsuit's steady glide, keeps ``v_a``; a hop
    and pop 2 s after its exit, at 18 m/s and 8.7 m/s², speeds up toward
    55 m/s (held at 18 m/s, a gap from there lost too little before any
    deploy, which was put at the gap's end; toward the free fall's fastest
    speed, a wingsuit BASE jump's glide at 12 m/s sped up toward its dive's,
    and its deploy came 3 s early).
    """
    t, vd, h = s.t, s.vd, track.altitude
    b = a + 1
    ta, tb = float(t[a]), float(t[b])
    va = float(vd[a])
    under = (t >= t[canopy]) & (t <= t[canopy] + 5.0)
    vc = float(np.median(vd[under]))
    # the terminal speed whose drag gives the fall's acceleration before the gap, dv/dt = g(1 − v²/v_t²)
    rising = float(s.rise[a]) if t[a] > exit_t else 0.0
    share = min(max(rising / STANDARD_GRAVITY, 0.0), MAX_FALL_SHARE)
    vt = max(va, 1.0) / math.sqrt(1.0 - share) * (1.0 + TERMINAL_MARGIN)
    lost = float(h[a] - h[b])

    def miss(td: float) -> float:
        tau = td - ta
        speed, fallen = vertical_fall(tau, va, vt, STANDARD_GRAVITY)
        v_deploy = float(speed)
        opening = min(OPENING_TIME, tb - td)
        opened = v_deploy * opening - (v_deploy - vc) * opening**2 / (2.0 * OPENING_TIME)
        return float(fallen) + opened + vc * max(tb - td - OPENING_TIME, 0.0) - lost

    if va - vc > 1.0:
        td = _root(miss, ta, tb)
    else:
        td = 0.5 * (ta + tb)
    speed, fallen = vertical_fall(td - ta, va, vt, STANDARD_GRAVITY)
    # the fixes before the gap may slow already (a fall's speed falling), too little to be taken for an opening
    # begun (_opening_begun): the opening may have begun with that slowing, up to OPENING_SEEN before the gap
    # (bounded from the gap's start, the deploys of J3, J4, J6, 24-08-10 and the Loen wingsuit with a gap from
    # 0.4-1.6 s after them were left out by 0.2-1.6 s)
    onset = _run_into(s, a, s.speed, rising=False, span=OPENING_SEEN, falling_only=True)
    earliest = _onset_bound(s, a, onset, int(np.searchsorted(t, exit_t)))
    return _Boundary(b, td, "in_gap", earliest, tb, float(h[a] - fallen), float(speed))


def _root(f: Callable[[float], float], lo: float, hi: float) -> float:
    """The root of `f`, rising from `lo` to `hi`, by bisection; `lo` or `hi` when `f` has no sign change there."""
    if f(lo) >= 0.0:
        return lo
    if f(hi) <= 0.0:
        return hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def _unseen(t: np.ndarray, gap_after: np.ndarray, start: float, end: float) -> float:
    """The time from `start` to `end` [s] inside the recording gaps that `gap_after` marks."""
    a = np.flatnonzero(gap_after)
    lo, hi = np.maximum(t[a], start), np.minimum(t[a + 1], end)
    return float(np.sum(np.clip(hi - lo, 0.0, None)))


def _stops(t: np.ndarray, track: Track) -> tuple[np.ndarray, np.ndarray]:
    """Whether each fix is at rest vertically, and at rest altogether (1-s means of the speeds)."""
    w = _stop_smoothing(t)
    vertical = np.abs(running_mean(t, track.vel_down, w)) < STOP_VERTICAL
    still = vertical.copy()
    if track.has_horizontal:
        horizontal = np.hypot(running_mean(t, track.vel_north, w), running_mean(t, track.vel_east, w))
        still &= horizontal < STOP_HORIZONTAL
    elif track.horizontal_speed is not None:
        still &= running_mean(t, track.horizontal_speed, w) < STOP_HORIZONTAL
    return vertical, still


def _stop_smoothing(t: np.ndarray) -> float:
    """Half-width of the stops' means [s]: :data:`STOP_SMOOTHING`, or one fix spacing where that is longer (three fixes a mean)."""
    return max(STOP_SMOOTHING, smoothing_of(t))


def _first_lasting(t: np.ndarray, still: np.ndarray, start: int, stop: int) -> int | None:
    """First index in ``[start, stop)`` that begins STOP_HOLD seconds at rest, or None.

    A stop that lasts to the last fix of the log, or to a recording gap,
    counts when it is at least a third of STOP_HOLD long: a recording
    switched off (or paused, or another recording after it in the file) soon
    after landing. Passed over, the landing was the first fix after the gap,
    416 s late and 17 m high, as if observed.
    """
    moving = np.flatnonzero(~still)
    gap_after = _gap_after(t)
    for i in np.flatnonzero(still[start:stop]) + start:
        end = np.searchsorted(t, t[i] + STOP_HOLD, side="right")
        k = np.searchsorted(moving, i)
        rests = k >= moving.size or moving[k] >= end
        if not rests:
            continue
        if t[end - 1] - t[i] >= 0.8 * STOP_HOLD:
            return int(i)
        if end == t.size and stop == t.size and t[-1] - t[i] >= STOP_HOLD / 3:
            return int(i)
        if end < t.size and gap_after[end - 1] and t[end - 1] - t[i] >= STOP_HOLD / 3:
            return int(i)
    return None


def _landing(track: Track, s: _Signals, i_end: int) -> tuple[_Boundary | None, int | None]:
    """Touchdown and the first fix of the first lasting stop after the opening (None, None if none).

    The touchdown is where the vertical motion stopped before that stop: after
    a swoop the jumper may slide or run for some seconds. When the fix before
    it is still descending and a recording gap lies between them, the
    touchdown is in the gap.
    """
    t = s.t
    vertical, still = _stops(t, track)
    stop = _first_lasting(t, still, i_end, t.size)
    # at rest vertically up to a recording gap (walking off the landing before the log paused): the
    # landing is before the gap, not at the first stop after it; or up to the log's end, with no stop
    # at all (sliding out of a swoop when the log was switched off: J4 at 1 Hz was at rest vertically for
    # its last 7 s, still for 3, and its landing "not recorded")
    settled = _first_lasting(t, vertical, i_end, t.size)
    if settled is not None and (stop is None or (settled < stop and s.gap_after[settled:stop].any())):
        stop = settled
    if stop is None:
        return None, None

    def stopped_at(k: int) -> int:
        """Back from fix `k` at rest to where the vertical motion stopped, never across a gap."""
        while k > i_end + 1 and vertical[k - 1] and not s.gap_after[k - 1]:
            k -= 1
        # the 1-s means lag the touchdown by up to a second: step back over the fixes that are at rest one
        # by one
        candidate = k
        while (
            k > i_end + 1
            and abs(track.vel_down[k - 1]) < STOP_VERTICAL
            and t[candidate] - t[k - 1] <= 2.0 * _stop_smoothing(t)
            and not s.gap_after[k - 1]
        ):
            k -= 1
        return k

    touchdown = stopped_at(stop)
    a = touchdown - 1
    if a > i_end and s.gap_after[a]:
        ground = _rest_altitude(t, track, stop)
        if track.vel_down[a] < STOP_VERTICAL and abs(float(track.altitude[a]) - ground) <= LANDED_HEIGHT:
            # down before the gap, sliding or walking on: the touchdown is before it (put at the gap's end,
            # J3's with 13 s cut from its touchdown was 13 s late, as observed)
            return _Boundary(stopped_at(a), float(t[stopped_at(a)])), stop
        return _Boundary(touchdown, float(t[touchdown]), "in_gap", float(t[a]), float(t[touchdown])), stop
    return _Boundary(touchdown, float(t[touchdown])), stop


def _peak_by_gap(track: Track, gap_after: np.ndarray, i_vmax: int, searched: slice) -> _Boundary:
    """The peak vertical speed's fix `i_vmax`, ``"at_gap"`` if a recording gap in the fixes `searched` may hide a faster one.

    A gap may hide it when a fix at its edge is as fast as the peak to
    twice the receiver's stated speed accuracy there (``sAcc``; exactly,
    without one): the fall may have sped up in the gap. J3 with 30 s cut
    from its free fall read 55.0 m/s at the gap's start, 56.8 in the whole
    log; J4 with 15 s cut, 58.24 m/s a fix before the gap's 58.21, 58.4 in it.
    The bounds are that gap's ends.
    """
    t, vd = track.t, track.vel_down
    top = float(vd[i_vmax])
    best = None
    for k in np.flatnonzero(gap_after[searched.start : searched.stop - 1]) + searched.start:
        for edge in (int(k), int(k) + 1):
            accuracy = float(track.s_acc[edge]) if math.isfinite(float(track.s_acc[edge])) else 0.0
            if vd[edge] >= top - 2.0 * accuracy and (best is None or vd[edge] > vd[best[1]]):
                best = (int(k), edge)
    if best is None:
        return _Boundary(i_vmax, float(t[i_vmax]))
    k = best[0]
    return _Boundary(i_vmax, float(t[i_vmax]), "at_gap", float(t[k]), float(t[k + 1]))


def _landing_in_gap(track: Track, landing: _Boundary, ground: float) -> _Boundary:
    """The touchdown in the gap before fix ``landing.index``: the descent before it carried on to the ground."""
    a = landing.index - 1
    low, high = float(track.t[a]), float(track.t[landing.index])
    # a fix before the gap that no longer descends (a flare) would carry on to the ground at no rate at all
    rate = max(float(track.vel_down[a]), CANOPY_MIN_DESCENT)
    when = low + max(float(track.altitude[a]) - ground, 0.0) / rate
    return _Boundary(landing.index, min(max(when, low), high), "in_gap", low, high, ground, 0.0)


def _ground(
    t: np.ndarray, track: Track, stop: int | None, i_exit: int, start: int = 0
) -> tuple[float | None, str | None]:
    """Ground elevation [m] and where it came from."""
    if stop is not None:
        return _rest_altitude(t, track, stop), "landing"
    first = _first_lasting(t, _stops(t, track)[1], start, i_exit)
    if first is None:
        return None, None
    rest = _rest_altitude(t, track, first)
    if float(track.altitude[i_exit]) - rest <= CLIMB_NOISE:
        # a rest at the exit's own altitude is what the jump was left from (a cliff, a hovering helicopter), not
        # the ground it fell to: a BASE jump's log cut before its landing had every height below it negative
        return None, None
    if float(np.min(track.altitude[i_exit:])) < rest - CLIMB_NOISE:
        # the jump went on below it: a rest on the way up (a trailhead before a hike, a stair's landing), not the
        # ground it came down to (the deploy of a hike's log cut under the canopy was 85 m below its "ground")
        return None, None
    return rest, "take-off"


def _rest_altitude(t: np.ndarray, track: Track, i: int) -> float:
    """The altitude of a rest that begins at fix `i` [m]: the median over its :data:`STOP_HOLD`."""
    return float(np.median(track.altitude[(t >= t[i]) & (t <= t[i] + STOP_HOLD)]))


def _pressure_altitude(track: Track, t: float) -> float | None:
    """The barometer's pressure altitude at time `t` [m], when the log has a barometer sample within a second."""
    sensor = track.sensor
    if sensor is None or sensor.baro_t.size == 0:
        return None
    k = int(np.argmin(np.abs(sensor.baro_t - t)))
    if abs(sensor.baro_t[k] - t) > 1.0:
        return None
    return float(np.interp(t, sensor.baro_t, sensor.pressure_altitude))


def _imu_peak(track: Track, t0: float, t1: float) -> tuple[float | None, float | None]:
    """Peak IMU specific force over ``[t0, t1]`` [g] and its time, when the log has an IMU."""
    sensor = track.sensor
    if sensor is None or sensor.imu_t.size == 0:
        return None, None
    inside = np.flatnonzero((sensor.imu_t >= t0) & (sensor.imu_t <= t1))
    if inside.size == 0:
        return None, None
    force = sensor.specific_force
    k = int(inside[np.argmax(force[inside])])
    return float(force[k]), float(sensor.imu_t[k])


def check_phases(phases: Any, name: str = "phases") -> JumpPhases:
    """`phases` if it is one jump's :class:`JumpPhases`, else a TypeError naming `name` (:func:`check_kind`).

    :func:`find_jumps` gives a tuple of them, easily passed where one is
    taken: it failed inside, ``'tuple' object has no attribute 'exit'``.
    """
    return check_kind(phases, JumpPhases, name, "the JumpPhases of one jump (find_phases, or one of find_jumps')")


def classify(track: Track, phases: JumpPhases, start: int = 0) -> tuple[str, KindEvidence]:
    """Name the kind of a jump (one of :data:`KINDS`) from its exit and free fall, with the evidence.

    The first rule that holds names it:

    1. ``base``: the exit was from the ground (see :func:`exit_platform`): a
       cliff, a building, a bridge.
    2. ``hop-and-pop``: a free fall shorter than :data:`HOP_TIME`.
    3. ``unknown``: under :data:`STABLE_MIN` of stable free fall to name.
    4. The flight most of the stable free fall was flown in, fix by fix:
       ``wingsuit`` at a glide ratio (horizontal over vertical ground speed)
       of :data:`WINGSUIT_GLIDE` or more, ``tracking`` at
       :data:`TRACKING_GLIDE` or more, else ``freefly`` at a sea-level-
       equivalent vertical speed of :data:`FREEFLY_SPEED` or more (a
       terminal speed scales as ``1/√ρ``), else ``belly`` (a tandem pair
       under its drogue falls at a belly flyer's speed, and is ``belly``).

    Ground speeds are used, so the wind is in the glide ratio: the bounds
    leave room for it (see the constants).
    """
    check_track(track)
    check_phases(phases)
    t, vd = track.t, track.vel_down
    horizontal = track.horizontal_speed
    exit_t = phases.exit.t
    exit_from, speed_before = exit_platform(track, phases.exit, start, landing=phases.landing)
    stable = (t >= exit_t + HOP_TIME) & (t <= phases.deploy.t - 1.0) & (vd > 1.0)
    stable_time = float(np.count_nonzero(stable)) * spacing(t)
    fractions = dict.fromkeys(("belly", "freefly", "tracking", "wingsuit"), 0.0)
    medians: dict[str, float | None] = dict.fromkeys(("vd", "vh", "sea", "glide"), None)
    if stable.any():
        v = vd[stable]
        sea = v * np.sqrt(standard_density(track.altitude[stable]) / SEA_LEVEL_DENSITY)
        medians["vd"], medians["sea"] = float(np.median(v)), float(np.median(sea))
        modes = np.where(sea >= FREEFLY_SPEED, "freefly", "belly").astype(object)
        if horizontal is not None:
            glide = horizontal[stable] / v
            medians["vh"], medians["glide"] = float(np.median(horizontal[stable])), float(np.median(glide))
            modes = np.where(glide >= TRACKING_GLIDE, "tracking", modes)
            modes = np.where(glide >= WINGSUIT_GLIDE, "wingsuit", modes)
        for name in fractions:
            fractions[name] = float(np.mean(modes == name))
    if exit_from == "ground":
        kind, reason = "base", f"at rest on the ground before the exit ({AT_REST_TIME:g} s under {AT_REST_SPEED:g} m/s)"
    elif phases.freefall_time < HOP_TIME:
        kind, reason = "hop-and-pop", f"{phases.freefall_time:.1f} s of free fall, under {HOP_TIME:.1f} s"
    elif stable_time < STABLE_MIN:
        kind, reason = "unknown", f"{stable_time:.1f} s of stable free fall, under {STABLE_MIN:g} s"
    else:
        kind = max(fractions, key=lambda k: fractions[k])
        reason = f"{kind} for {100 * fractions[kind]:.0f} % of {stable_time:.1f} s of stable free fall"
    evidence = KindEvidence(
        exit_from=exit_from,
        speed_before_exit=speed_before,
        freefall_time=phases.freefall_time,
        stable_time=stable_time,
        vertical_speed=medians["vd"],
        horizontal_speed=medians["vh"],
        vertical_speed_sea_level=medians["sea"],
        glide_ratio=medians["glide"],
        fractions=fractions,
        reason=reason,
    )
    return kind, evidence


def exit_platform(
    track: Track, exit_: Moment, start: int = 0, *, landing: Moment | None = None
) -> tuple[str, float | None]:
    """What the jumper left, and the median horizontal ground speed over the 5 s before [m/s] (None if unknown).

    ``"aircraft"``: moving at :data:`AT_REST_SPEED` or faster over those 5 s.
    ``"ground"``: slower (1-s means) and vertically under 1.5 m/s for the
    :data:`AT_REST_TIME` before the exit, without climbing or descending at
    1.5 m/s or more (5-s means) over the :data:`AT_REST_LOOKBACK` before
    that, and at most :data:`HIGHEST_CLIFF` above the `landing` (without
    one, above the lowest fix after the exit): a cliff, a building or a
    bridge, reached on foot or by road.
    ``"hovering"``: at rest like that, but after such a climb, or higher: a
    helicopter or a balloon (a cable car ridden up within minutes of the
    exit looks the same). ``"unknown"``: the exit is before the log, after a
    gap longer than :data:`GAP_ALTITUDE_LIMIT`, or the log has no
    horizontal speeds.
    """
    check_track(track)
    check_kind(exit_, Moment, "exit_", "a Moment (a JumpPhases' exit)")
    if landing is not None:
        check_kind(landing, Moment, "landing", "a Moment (a JumpPhases' landing) or None")
    t, vd = track.t, track.vel_down
    horizontal = track.horizontal_speed
    if horizontal is None or exit_.status == "before_log":
        return "unknown", None
    edge = exit_.t if exit_.earliest is None else exit_.earliest
    if exit_.earliest is not None and exit_.t - exit_.earliest > GAP_ALTITUDE_LIMIT:
        return "unknown", None
    index = np.arange(t.size)
    last = (t >= edge - 6.0) & (t < edge - 1.0) & (index >= start)
    if last.sum() < 3:
        return "unknown", None
    speed_before = float(np.median(horizontal[last]))
    if speed_before >= AT_REST_SPEED:
        return "aircraft", speed_before
    before = (t >= edge - AT_REST_TIME) & (t < edge - 1.0) & (index >= start)
    spans = t[before][-1] - t[before][0] >= 0.8 * (AT_REST_TIME - 1.0)
    still = np.max(running_mean(t, horizontal, 1.0)[before]) < AT_REST_SPEED
    still &= np.max(np.abs(running_mean(t, vd, 1.0)[before])) < 1.5
    if not (spans and still):
        return "unknown", speed_before
    earlier = (t >= edge - AT_REST_TIME - AT_REST_LOOKBACK) & (t < edge - AT_REST_TIME) & (index >= start)
    climbed = earlier.any() and np.max(np.abs(running_mean(t, vd, 2.5)[earlier])) >= 1.5
    after = track.altitude[t > exit_.t]
    lowest = landing.altitude if landing is not None else (float(np.min(after)) if after.size else exit_.altitude)
    return ("hovering" if climbed or exit_.altitude - lowest > HIGHEST_CLIFF else "ground"), speed_before


def standard_density(altitude: np.ndarray) -> np.ndarray:
    """ICAO standard-atmosphere density [kg/m³] at geometric altitudes [m], held at the ends of its range.

    :func:`paratrooper.physics.atmosphere.isa_density` (each fix by its
    layer's law) of the altitudes clipped to the ICAO range; NaN where an
    altitude is missing.
    """
    from paratrooper.physics.atmosphere import ISA_HIGH, ISA_LOW, isa_density

    heights = np.clip(np.asarray(altitude, dtype=float), ISA_LOW, ISA_HIGH)
    density = np.full(heights.shape, np.nan)
    known = np.isfinite(heights)
    density[known] = isa_density(heights[known])
    return density


# -- on the map --------------------------------------------------------------------------------------------

#: Most vertices of one log's ground track on a map (a 2-hour 5-Hz log has 36,000 fixes).
MAP_POINTS = 4000


def track_features(track: Track, jumps: Any = (), name: str | None = None) -> list[Any]:
    """A log on the map: its ground track, and the exit, deploy and landing of each of its `jumps`.

    Parameters
    ----------
    track : Track
        The log; one without positions gives no features.
    jumps : sequence of JumpPhases
        Its jumps (:func:`find_jumps`).
    name : str, optional
        The log's label (default: its file name).

    Returns
    -------
    list of :class:`paratrooper.io.geo.MapFeature`
        The ground track (every fix, or every k-th to keep at most
        :data:`MAP_POINTS`), then a point per phase boundary with its time,
        altitude, height, kind and status (a boundary in a recording gap is
        drawn where the straight line between the gap's fixes is at its
        estimated time, and says so).
    """
    from paratrooper.io.geo import feature

    check_track(track)
    jumps = check_sequence("jumps", jumps, "JumpPhases (find_jumps)")
    for i, jump in enumerate(jumps):  # 'x' was taken letter by letter, and failed on 'str' has no 'exit'
        check_phases(jump, f"jumps[{i}]")
    if not track.has_horizontal or track.size == 0:
        return []
    label = Path(track.source).name if name is None else name
    step = max(1, -(-track.size // MAP_POINTS))
    out = [
        feature(
            "ground_track",
            "LineString",
            track.latitude[::step],
            track.longitude[::step],
            label,
            log=track.source,
            fixes=track.size,
        )
    ]
    for number, jump in enumerate(jumps, 1):
        where = f"{label}, jump {number}" if len(jumps) > 1 else label
        moments = [("exit", jump.exit), ("deploy", jump.deploy)]
        if jump.landing is not None:
            moments.append(("landing", jump.landing))
        for kind, moment in moments:
            lat = float(np.interp(moment.t, track.t, track.latitude))
            lon = float(np.interp(moment.t, track.t, track.longitude))
            out.append(
                feature(
                    kind,
                    "Point",
                    [lat],
                    [lon],
                    f"{kind}: {where}",
                    t=moment.t,
                    time=moment.time,
                    altitude=moment.altitude,
                    height=moment.height,
                    status=moment.status,
                    jump_kind=jump.kind,
                )
            )
    return out
