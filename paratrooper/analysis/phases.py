"""The phases of a logged jump: exit, deploy, opening, landing.

:func:`find_phases` reads them from a :class:`~paratrooper.io.tracks.Track`
with a few physical tests, each robust to what real logs hold:

exit
    The first moment the jumper falls freely: within :data:`EXIT_WINDOW`
    the vertical speed grows by at least :data:`EXIT_RISE`, a mean downward
    acceleration of 0.4 g, and stays that high for :data:`EXIT_HOLD` more.
    An aircraft, climbing or descending however steeply, is held up by its
    wing: its vertical speed changes by a few m/s over such a window, and a
    glitch of the receiver's velocity comes back down. A body leaving an
    aircraft or a cliff accelerates downward at nearly 1 g for its first
    seconds. The exit instant is where a straight line through the first
    seconds of that fall meets the vertical speed before it. Only the first
    jump of a log is found, so a swoop under the canopy, which can reach the
    same vertical speeds, is never taken for a free fall.
deploy and opening
    Canopy flight is the first time after exit when the speed falls below
    half its free-fall peak and below :data:`CANOPY_SPEED`, and stays below
    1.2 times that for :data:`CANOPY_HOLD`. Going back from the opening's peak deceleration,
    the deploy is where the deceleration first exceeded :data:`DECELERATION`;
    going forward, the opening ends at the first fix from which the speed
    falls by less than that over the next second.
landing
    The first lasting stop after the opening: vertical speed under
    :data:`STOP_VERTICAL` and horizontal speed under :data:`STOP_HORIZONTAL`
    for :data:`STOP_HOLD`; the landing instant is the touchdown before it,
    where the vertical motion stopped (after a swoop the jumper may slide or
    run on for some seconds). A swoop ends in such a stop; a recording that
    ends in the air has none.
ground
    The median altitude over the first :data:`STOP_HOLD` after landing or,
    with no landing, over the first stop before the exit (the logger
    switched on at the airfield).

Derivatives are slopes of straight lines fitted over :data:`SMOOTHING`
around each fix, on the fixes' own times, so that gaps are not bridged by
assuming anything about the missing fixes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from paratrooper.io.tracks import Track

#: Standard gravity, to express accelerations in g [m/s²].
G0 = 9.80665

#: Half-width of the window of the derivatives' straight-line fits [s].
SMOOTHING = 0.5
#: Exit test: a rise of the vertical speed of at least EXIT_RISE [m/s] within EXIT_WINDOW [s] ...
EXIT_RISE = 10.0
EXIT_WINDOW = 2.5
#: ... and stay that high for EXIT_HOLD more [s].
EXIT_HOLD = 2.5
#: Deceleration that marks the start and end of the opening [m/s²].
DECELERATION = 2.0
#: Canopy flight: the speed under half its free-fall peak and under CANOPY_SPEED [m/s] ...
CANOPY_SPEED = 30.0
#: ... staying under 1.2 times that for CANOPY_HOLD [s]. A ram-air canopy flies at
#: 10-20 m/s, a wingsuit at 40-60 m/s: the absolute bound keeps a wingsuit's
#: flight after a fast dive from looking like a canopy.
CANOPY_HOLD = 5.0
#: A stop: vertical speed [m/s] and horizontal speed [m/s] below these ...
STOP_VERTICAL = 1.0
STOP_HORIZONTAL = 3.0
#: ... for this long [s], the speeds averaged over ±STOP_SMOOTHING [s] (a logger
#: on a jumper at rest still reads up to 1 m/s at single fixes).
STOP_HOLD = 10.0
STOP_SMOOTHING = 1.0


class NoJumpError(Exception):
    """The log holds no jump (no exit, or no free fall after it)."""


@dataclass(frozen=True)
class Moment:
    """One instant of the log.

    Attributes
    ----------
    t : float
        Seconds since the log's first valid fix [s].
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
    """

    t: float
    time: str | None
    altitude: float
    height: float | None
    vertical_speed: float
    horizontal_speed: float | None


@dataclass(frozen=True)
class LoggedOpening:
    """The canopy opening of a logged jump, from deploy to canopy flight (a simulation's is :class:`paratrooper.io.results.Opening`).

    Attributes
    ----------
    t_start, t_end : float
        Deploy (the deceleration begins) and canopy flight reached [s].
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
    """

    t_start: float
    t_end: float
    duration: float
    t_peak: float
    peak_drag_g: float
    peak_drag_g_imu: float | None
    t_peak_imu: float | None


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
        Altitude of the ground [m]: at the landing, or at the take-off without one.
    ground_source : str or None
        ``"landing"``, ``"take-off"`` or None.
    freefall_time : float
        Deploy minus exit [s].
    peak_vertical_speed : Moment
        The highest vertical speed between exit and deploy.
    canopy_descent_rate : float or None
        Median vertical speed under the open canopy, from the opening's end to
        the landing (or the end of the log) [m/s].
    log_end : float
        Time of the last fix [s].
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

    def to_dict(self) -> dict[str, Any]:
        """The phases as plain values (``None`` for what is not known)."""
        return asdict(self)


def smoothed_derivative(t: np.ndarray, values: np.ndarray, half_width: float = SMOOTHING) -> np.ndarray:
    """Slope of the straight line fitted to `values` over ``[t_i − w, t_i + w]`` at each `t_i`.

    Parameters
    ----------
    t : ndarray
        Increasing times [s].
    values : ndarray
        Samples at those times.
    half_width : float
        Half-width ``w`` of the window [s].

    Returns
    -------
    ndarray
        The slopes [unit of `values` per second]; 0 where a window holds one sample.

    Notes
    -----
    Least squares on each window: ``s = (nΣtv − ΣtΣv)/(nΣt² − (Σt)²)``, from
    running sums (times taken from the first one, which keeps the sums well
    conditioned for logs of hours).
    """
    return window_slope(t, values, half_width, half_width)


def window_slope(t: np.ndarray, values: np.ndarray, before: float, after: float) -> np.ndarray:
    """Slope of the straight line fitted to `values` over ``[t_i − before, t_i + after]`` at each `t_i`.

    A one-sided window (``before = 0``) sees what follows a fix only, so that
    it tells where a change ends without the half-width's delay of a centred one.
    """
    t = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    tc = t - t[0]
    lo = np.searchsorted(t, t - before, side="left")
    hi = np.searchsorted(t, t + after, side="right")

    def window_sum(x: np.ndarray) -> np.ndarray:
        c = np.concatenate([[0.0], np.cumsum(x)])
        return c[hi] - c[lo]

    n = (hi - lo).astype(float)
    st, sv, stt, stv = window_sum(tc), window_sum(v), window_sum(tc * tc), window_sum(tc * v)
    den = n * stt - st * st
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = (n * stv - st * sv) / den
    return np.where(den > 1e-12, slope, 0.0)


def specific_force(track: Track) -> np.ndarray:
    """Magnitude of the acceleration minus gravity at each fix, from the track's velocities [g].

    Without horizontal velocities only the vertical component is used.
    """
    t = track.t
    a_down = smoothed_derivative(t, track.vel_down)
    vertical = a_down - G0
    if not track.has_horizontal:
        return np.abs(vertical) / G0
    a_north = smoothed_derivative(t, track.vel_north)
    a_east = smoothed_derivative(t, track.vel_east)
    return np.sqrt(a_north**2 + a_east**2 + vertical**2) / G0


def find_phases(track: Track) -> JumpPhases:
    """Find the exit, deploy, opening and landing of the first jump in `track`.

    Parameters
    ----------
    track : Track
        The log (:func:`paratrooper.io.tracks.read_track`).

    Returns
    -------
    JumpPhases
        The phases, with the heights above the ground where it is known.

    Raises
    ------
    NoJumpError
        If the log holds no free fall, or one that never reaches canopy flight.
    """
    t, vd = track.t, track.vel_down
    if t.size < 10:
        raise NoJumpError(f"the log has {t.size} valid fixes: too few for a jump")
    speed = track.speed
    force = specific_force(track)
    i_exit = _exit_index(t, vd)
    t_exit = _exit_time(t, vd, i_exit)
    canopy = _canopy_index(t, speed, i_exit)
    if canopy is None:
        raise NoJumpError(
            f"a free fall starts at t = {t_exit:.1f} s but the log never shows canopy flight after it "
            "(it ends in free fall, or the speed never drops below half its peak)"
        )
    decel = -smoothed_derivative(t, speed)
    ahead = -window_slope(t, speed, 0.0, 2.0 * SMOOTHING)
    i_peak, i_deploy, i_end = _opening_indices(t, decel, ahead, canopy, i_exit)
    landing_index, stop = _landing_index(t, track, i_end)
    ground, source = _ground(t, track, stop, i_exit)
    descent_rate = None
    last = landing_index if landing_index is not None else t.size - 1
    under_canopy = (t >= t[i_end]) & (t <= t[last])
    if under_canopy.sum() >= 3:
        descent_rate = float(np.median(vd[under_canopy]))
    ff = slice(i_exit, i_deploy + 1)
    i_vmax = i_exit + int(np.argmax(vd[ff]))
    imu_peak, imu_t = _imu_peak(track, t[i_deploy] - 1.0, t[i_end] + 1.0)
    opening = LoggedOpening(
        t_start=float(t[i_deploy]),
        t_end=float(t[i_end]),
        duration=float(t[i_end] - t[i_deploy]),
        t_peak=float(t[i_peak]),
        peak_drag_g=float(np.max(force[i_deploy : i_end + 1])),
        peak_drag_g_imu=imu_peak,
        t_peak_imu=imu_t,
    )

    def moment(i: int, at: float | None = None) -> Moment:
        when = float(t[i]) if at is None else at
        altitude = float(np.interp(when, t, track.altitude))
        horizontal = None
        if track.has_horizontal:
            horizontal = float(np.hypot(np.interp(when, t, track.vel_north), np.interp(when, t, track.vel_east)))
        return Moment(
            t=when,
            time=track.utc_at(when),
            altitude=altitude,
            height=None if ground is None else altitude - ground,
            vertical_speed=float(np.interp(when, t, vd)),
            horizontal_speed=horizontal,
        )

    return JumpPhases(
        exit=moment(i_exit, t_exit),
        deploy=moment(i_deploy),
        opening=opening,
        landing=moment(landing_index) if landing_index is not None else None,
        ground_elevation=ground,
        ground_source=source,
        freefall_time=float(t[i_deploy] - t_exit),
        peak_vertical_speed=moment(i_vmax),
        canopy_descent_rate=descent_rate,
        log_end=float(t[-1]),
    )


def _exit_index(t: np.ndarray, vd: np.ndarray) -> int:
    """Index of the first fix that starts a free fall (see the module notes)."""
    later = np.searchsorted(t, t + EXIT_WINDOW, side="right") - 1
    rise = vd[later] - vd
    # the window must really span EXIT_WINDOW (a gap does not make a fall) ...
    spans = (t[later] - t) >= 0.8 * EXIT_WINDOW
    # ... and the fall must last: a glitch of the receiver's velocity comes back down
    hold_end = np.searchsorted(t, t + EXIT_WINDOW + EXIT_HOLD, side="right") - 1
    candidates = np.flatnonzero((rise >= EXIT_RISE) & spans)
    for i in candidates:
        if t[hold_end[i]] - t[later[i]] < 0.8 * EXIT_HOLD:
            continue
        if np.min(vd[later[i] : hold_end[i] + 1]) >= vd[i] + EXIT_RISE:
            return int(i)
    peak = float(np.max(vd))
    raise NoJumpError(
        f"no jump found: the vertical speed never rises by {EXIT_RISE:g} m/s within {EXIT_WINDOW:g} s "
        f"and stays up for {EXIT_HOLD:g} s more; its peak is {peak:.1f} m/s"
    )


def _exit_time(t: np.ndarray, vd: np.ndarray, i: int) -> float:
    """The exit instant: the early free fall's straight line met with the vertical speed before it.

    The line is fitted over a second either side of where the vertical speed
    is half-way up its first :data:`EXIT_RISE`, through the fixes between 2 m/s
    and 12 m/s above the speed before the rise; it is where the fall runs at
    nearly 1 g, and clear of the noise of the last seconds in the aircraft.
    """
    before = (t >= t[i] - 3.0) & (t < t[i])
    base = float(np.median(vd[before])) if before.sum() >= 3 else float(vd[i])
    j = i + int(np.argmax(vd[i:] >= base + 0.5 * EXIT_RISE))
    window = (t >= t[j] - 1.0) & (t <= t[j] + 1.0) & (vd >= base + 2.0) & (vd <= base + 12.0)
    if window.sum() < 3:
        return float(t[i])
    slope, intercept = np.polyfit(t[window], vd[window], 1)
    if slope <= 0:
        return float(t[i])
    # the meeting point is kept within the fixes around the rise
    return float(np.clip((base - intercept) / slope, t[i], t[j]))


def _canopy_index(t: np.ndarray, speed: np.ndarray, i_exit: int) -> int | None:
    """First fix of canopy flight after the exit, or None."""
    start = int(np.searchsorted(t, t[i_exit] + 2.0))
    if start >= t.size:
        return None
    peak = np.maximum.accumulate(speed[i_exit:])[start - i_exit :]
    threshold = np.minimum(0.5 * peak, CANOPY_SPEED)
    low = speed[start:] < threshold
    for j in np.flatnonzero(low):
        i = start + int(j)
        hold = (t >= t[i]) & (t <= t[i] + CANOPY_HOLD)
        if np.all(speed[hold] < 1.2 * threshold[j]) and (t[hold][-1] - t[i] >= 0.8 * CANOPY_HOLD or hold[-1]):
            return i
    return None


def _opening_indices(
    t: np.ndarray, decel: np.ndarray, ahead: np.ndarray, canopy: int, i_exit: int
) -> tuple[int, int, int]:
    """Peak deceleration, deploy and end of the opening, around the first fix of canopy flight.

    `decel` is the deceleration over centred windows, `ahead` over the second
    after each fix: the opening ends at the first fix after the peak from which
    the speed no longer falls by more than :data:`DECELERATION` (a centred
    window would put it half a window late).
    """
    window = np.flatnonzero((t >= t[canopy] - 10.0) & (t <= t[canopy] + 3.0) & (np.arange(t.size) > i_exit))
    i_peak = int(window[np.argmax(decel[window])])
    i_deploy = i_peak
    while i_deploy > i_exit + 1 and decel[i_deploy - 1] > DECELERATION:
        i_deploy -= 1
    # the fix where the deceleration is first above the threshold is one step after it started
    i_deploy = max(i_deploy - 1, i_exit + 1)
    i_end = i_peak
    while i_end < t.size - 1 and ahead[i_end] > DECELERATION:
        i_end += 1
    return i_peak, i_deploy, max(i_end, canopy)


def running_mean(t: np.ndarray, values: np.ndarray, half_width: float) -> np.ndarray:
    """Mean of `values` over ``[t_i − w, t_i + w]`` at each `t_i`, on the fixes' own times."""
    lo = np.searchsorted(t, t - half_width, side="left")
    hi = np.searchsorted(t, t + half_width, side="right")
    c = np.concatenate([[0.0], np.cumsum(values)])
    return (c[hi] - c[lo]) / (hi - lo)


def _stops(t: np.ndarray, track: Track) -> tuple[np.ndarray, np.ndarray]:
    """Whether each fix is at rest vertically, and at rest altogether (1-s means of the speeds)."""
    vertical = np.abs(running_mean(t, track.vel_down, STOP_SMOOTHING)) < STOP_VERTICAL
    still = vertical.copy()
    if track.has_horizontal:
        horizontal = np.hypot(
            running_mean(t, track.vel_north, STOP_SMOOTHING), running_mean(t, track.vel_east, STOP_SMOOTHING)
        )
        still &= horizontal < STOP_HORIZONTAL
    return vertical, still


def _first_lasting(t: np.ndarray, still: np.ndarray, start: int, stop: int) -> int | None:
    """First index in ``[start, stop)`` that begins STOP_HOLD seconds at rest, or None.

    A stop that lasts to the last fix of the log counts when it is at least a
    third of STOP_HOLD long: a recording switched off soon after landing.
    """
    moving = np.flatnonzero(~still)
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
    return None


def _landing_index(t: np.ndarray, track: Track, i_end: int) -> tuple[int | None, int | None]:
    """Touchdown and the first fix of the first lasting stop after the opening (None, None if none).

    The touchdown is where the vertical motion stopped before that stop: after
    a swoop the jumper may slide or run for some seconds.
    """
    vertical, still = _stops(t, track)
    stop = _first_lasting(t, still, i_end, t.size)
    if stop is None:
        return None, None
    touchdown = stop
    while touchdown > i_end + 1 and vertical[touchdown - 1]:
        touchdown -= 1
    # the 1-s means lag the touchdown by up to a second: step back over the fixes
    # that are at rest one by one
    candidate = touchdown
    while (
        touchdown > i_end + 1
        and abs(track.vel_down[touchdown - 1]) < STOP_VERTICAL
        and t[candidate] - t[touchdown - 1] <= 2.0 * STOP_SMOOTHING
    ):
        touchdown -= 1
    return touchdown, stop


def _ground(t: np.ndarray, track: Track, stop: int | None, i_exit: int) -> tuple[float | None, str | None]:
    """Ground elevation [m] and where it came from."""
    if stop is not None:
        after = (t >= t[stop]) & (t <= t[stop] + STOP_HOLD)
        return float(np.median(track.altitude[after])), "landing"
    first = _first_lasting(t, _stops(t, track)[1], 0, i_exit)
    if first is not None:
        window = (t >= t[first]) & (t <= t[first] + STOP_HOLD)
        return float(np.median(track.altitude[window])), "take-off"
    return None, None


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
