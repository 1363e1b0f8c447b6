"""Drag and wind from a logged free fall: GEKKO estimation (IMODE 5) on the package's equations of motion.

The free fall of a log is fitted by weighted least squares: the measured
positions (north, east, altitude) and velocities (north, east, down) are
GEKKO controlled variables with ``FSTATUS = 1`` and the squared-error
objective ``EV_TYPE = 2``; the jumper's drag area per unit mass
``k = C_D·S/m`` and the wind are ``FV`` with ``STATUS = 1``, and the state
at the start of the segment is estimated with them (its variables are free
at the first time point), since the first fix is as noisy as any other. The
equations are :func:`paratrooper.model.equations.declare_motion` per unit
mass with the vector drag law, the drag coefficient ``½·ρ(y)·k`` with the
ISA density at the fitted altitude: the ICAO troposphere's law itself where
the free fall stays below 11 km (:func:`troposphere_density`), a GEKKO cubic
spline through :func:`paratrooper.physics.atmosphere.density_table` above.

Three fits share that model:

* constant drag and constant wind, with standard errors;
* constant drag and a wind that varies with altitude, one value per band
  (linear between band centres, as a wind table);
* a drag that changes with time, an ``MV`` that may move once a second with
  a move penalty ``DCOST``, which shows the jumper's body-position changes.

Why squared error
-----------------
GPS fixes have nearly Gaussian errors and no gross outliers once the poor
fixes are dropped (:data:`paratrooper.io.tracks.QUALITY`), and the
least-squares optimum is what the standard errors below assume. The l1-norm
(``EV_TYPE = 1``, with its dead-band ``MEAS_GAP``) rejects outliers better
but has no such covariance; it would suit logs with glitches.

Standard errors
---------------
From the residuals and the sensitivities: the Jacobian ``J`` of the fitted
trajectory with respect to the estimated quantities (drag, wind, initial
state) is taken by central differences of GEKKO simulations at the
optimum, and the covariance is the sandwich
``A⁻¹ B A⁻¹·n/(n − p)`` with ``A = Σ JᵀWJ`` and ``B`` the Newey-West
estimate of the scores' covariance ``Σ (JᵀWr)(JᵀWr)ᵀ`` with lags out to the
residuals' correlation time [1]_ [2]_. With white noise it is the usual
Gauss-Newton covariance; GPS errors are correlated over seconds, and the
lags widen the errors accordingly. The weights ``W`` are the inverse squares
of the receiver's median reported accuracies over the segment; they only
make the fit efficient, the sandwich keeps the errors right when they are off.

References
----------
.. [1] Seber, G. A. F., & Wild, C. J. (1989). *Nonlinear Regression*. Wiley,
   sections 2.1 and 5.5.
.. [2] Newey, W. K., & West, K. D. (1987). A simple, positive semi-definite,
   heteroskedasticity and autocorrelation consistent covariance matrix.
   *Econometrica*, 55(3), 703-708.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Sequence
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.io.files import json_text, write_output
from paratrooper.io.tracks import Track
from paratrooper.jump import Jump
from paratrooper.model.build import SPLINE_SPACING
from paratrooper.model.equations import declare_motion
from paratrooper.model.session import GekkoSession, SolveGroup
from paratrooper.model.settings import GekkoOptions
from paratrooper.physics.atmosphere import ISA_HIGH, ISA_LOW, density_table, isa_density

#: Shortest free fall that is fitted [s]: the drag shows only once the speed has grown.
MIN_DURATION = 10.0
#: The fitted segment ends this long before the deploy [s]: the pilot chute is out before the deceleration shows.
DEPLOY_MARGIN = 1.0
#: Gravitational acceleration of the fit, the package's default jump's [m/s²].
GRAVITY = 9.81
#: The time-varying drag may move once per this many seconds [s] ...
MOVE_INTERVAL = 1.0
#: ... and a move of this fraction of the constant drag costs as much as one standard
#: deviation of misfit: the move penalty is ``DCOST = 1/MOVE_SCALE²`` on the drag
#: relative to the constant fit. Body-position changes move the drag by tens of
#: per cent within a second or two and pay it easily; noise moves it by about 1 %.
MOVE_SCALE = 0.05
#: Default height of the altitude bands of the banded wind [m].
BAND_HEIGHT = 500.0
#: The drag is estimated relative to a starting value, within these factors of it: IPOPT
#: pushes a starting point away from its bounds by 1 % of its scale, and bounds of
#: 1e-5 to 1 m²/kg on the drag itself moved its start from 0.007 to 0.01 and slowed
#: the solve from 4 s to over 60 s.
RELATIVE_BOUNDS = (0.05, 20.0)
#: Default most IPOPT iterations of one solve (the fits here take 5 to 31) ...
MAX_ITERATIONS = 500
#: ... and most seconds (APMonitor's ``MAX_TIME``; a jump's default).
MAX_TIME = 300.0
#: Spacing of the sensitivities' simulation grid [s].
JACOBIAN_GRID = 1.0
#: Collocation nodes per interval between fixes and solver tolerance of every model here.
#: Three nodes per 0.2-s interval are 1.1 cm and 6e-4 m/s off scipy's DOP853 after a
#: 54-s free fall (measured; 2e-5 m with six), against GPS errors of metres.
NODES = 3
TOLERANCE = 1e-8
#: Solver tolerance of the sensitivities' simulations.
SIMULATION_TOLERANCE = 1e-10

#: Threads of a fit by default: this one, the banded wind's, and one for the sensitivities and the holdout.
WORKERS = 3

#: Measured channels, with their model variable and the column of a Track.
CHANNELS: tuple[str, ...] = ("north", "east", "altitude", "vel_north", "vel_east", "vel_down")
#: Weights without accuracy columns: position 3 m, velocity 0.5 m/s.
DEFAULT_SIGMA = {"position": 3.0, "velocity": 0.5}


class FitError(Exception):
    """The log cannot be fitted as asked (a free fall too short, no horizontal data)."""


@dataclass(frozen=True)
class Estimate:
    """A fitted quantity and its standard error (None when not computed)."""

    value: float
    stderr: float | None = None


@dataclass(frozen=True)
class Series:
    """Positions [m] and velocities [m/s] at times ``t`` [s since the log's first fix]."""

    t: np.ndarray
    north: np.ndarray
    east: np.ndarray
    altitude: np.ndarray
    vel_north: np.ndarray
    vel_east: np.ndarray
    vel_down: np.ndarray

    def channel(self, name: str) -> np.ndarray:
        """The array of one of :data:`CHANNELS`."""
        return np.asarray(getattr(self, name))

    def to_dict(self) -> dict[str, Any]:
        """``t`` and the channels as arrays."""
        return {"t": self.t, **{c: self.channel(c) for c in CHANNELS}}


@dataclass(frozen=True)
class BandedWind:
    """A wind that varies with altitude, fitted with a constant drag.

    ``north[i]``, ``east[i]`` are the wind toward north and east at
    ``altitude[i]`` (band centres) [m/s], linear between them and held
    beyond them.
    """

    altitude: tuple[float, ...]
    north: tuple[Estimate, ...]
    east: tuple[Estimate, ...]
    drag_area_per_mass: Estimate
    rms: dict[str, float]
    band_height: float


@dataclass(frozen=True)
class VaryingDrag:
    """A drag area per unit mass that changes with time, fitted with a constant wind."""

    t: np.ndarray
    drag_area_per_mass: np.ndarray
    wind_north: float
    wind_east: float
    rms: dict[str, float]
    move_interval: float
    move_scale: float


@dataclass(frozen=True)
class Holdout:
    """The fitted model's prediction of the held-out end of the free fall, against the log.

    Errors are predicted minus measured: ``altitude`` [m] and ``vertical_speed`` [m/s]
    each as ``{"rms", "max", "end"}`` (``max`` the largest magnitude, ``end`` at the last fix).
    """

    t_start: float
    t_end: float
    points: int
    altitude: dict[str, float]
    vertical_speed: dict[str, float]
    predicted: Series
    measured: Series


@dataclass(frozen=True)
class FitResult:
    """A fitted free fall.

    Attributes
    ----------
    segment : (float, float)
        Start and end of the fitted fixes [s since the log's first valid fix].
    points : int
        Fixes fitted.
    drag_area_per_mass : Estimate
        ``C_D·S/m`` [m²/kg].
    mass, drag_area
        The mass given [kg] and ``C_D·S`` [m²], or None without a mass.
    wind_north, wind_east : Estimate
        Wind toward north and east over the free fall [m/s].
    initial : dict of str to Estimate
        The estimated state at the segment's start (the :data:`CHANNELS`).
    rms : dict of str to float
        Residual RMS of each channel, ``altitude`` [m] and ``vertical_speed`` [m/s] among them.
    sigma : dict of str to float
        Measurement standard deviations that weighted the channels.
    correlation_lags : int
        Lags of the Newey-West estimate (fixes).
    measured, fitted : Series
        The fitted fixes and the model at them.
    banded, varying, holdout
        The other fits, when asked for.
    elapsed : float
        Wall time of the whole fit [s].
    """

    segment: tuple[float, float]
    points: int
    drag_area_per_mass: Estimate
    mass: float | None
    drag_area: Estimate | None
    wind_north: Estimate
    wind_east: Estimate
    initial: dict[str, Estimate]
    rms: dict[str, float]
    sigma: dict[str, float]
    correlation_lags: int
    measured: Series = field(repr=False)
    fitted: Series = field(repr=False)
    gravity: float = GRAVITY
    banded: BandedWind | None = None
    varying: VaryingDrag | None = None
    holdout: Holdout | None = None
    elapsed: float = 0.0

    stderr_method = (
        "residuals and sensitivities: Gauss-Newton sandwich with Newey-West lags over the residuals' "
        "correlation time; sensitivities by forward differences of GEKKO simulations"
    )

    @property
    def residuals(self) -> dict[str, np.ndarray]:
        """Fitted minus measured, per channel."""
        return {c: self.fitted.channel(c) - self.measured.channel(c) for c in CHANNELS}

    def to_dict(self, series: bool = True) -> dict[str, Any]:
        """Everything as plain values: the layout of ``paratrooper fit --json``."""

        def est(e: Estimate | None) -> dict[str, Any] | None:
            return None if e is None else {"value": e.value, "stderr": e.stderr}

        out: dict[str, Any] = {
            "segment": {"t_start": self.segment[0], "t_end": self.segment[1]},
            "points": self.points,
            "drag_area_per_mass": est(self.drag_area_per_mass),
            "mass": self.mass,
            "drag_area": est(self.drag_area),
            "wind": {"north": est(self.wind_north), "east": est(self.wind_east)},
            "initial": {k: est(v) for k, v in self.initial.items()},
            "rms": dict(self.rms),
            "sigma": dict(self.sigma),
            "stderr_method": self.stderr_method,
            "correlation_lags": self.correlation_lags,
            "gravity": self.gravity,
            "units": {
                "t": "s since the log's first valid fix",
                "drag_area_per_mass": "m^2/kg",
                "drag_area": "m^2",
                "wind": "m/s toward north and east",
                "altitude": "m above mean sea level",
                "north, east": "m from the log's first valid fix",
            },
        }
        b = self.banded
        out["banded_wind"] = (
            None
            if b is None
            else {
                "altitude": list(b.altitude),
                "north": [est(e) for e in b.north],
                "east": [est(e) for e in b.east],
                "drag_area_per_mass": est(b.drag_area_per_mass),
                "rms": dict(b.rms),
                "band_height": b.band_height,
            }
        )
        v = self.varying
        out["varying_drag"] = (
            None
            if v is None
            else {
                "t": v.t,
                "drag_area_per_mass": v.drag_area_per_mass,
                "wind": {"north": v.wind_north, "east": v.wind_east},
                "rms": dict(v.rms),
                "move_interval": v.move_interval,
                "move_penalty": f"DCOST = 1/{v.move_scale:g}^2 on the drag relative to the constant fit",
            }
        )
        h = self.holdout
        out["holdout"] = (
            None
            if h is None
            else {
                "t_start": h.t_start,
                "t_end": h.t_end,
                "points": h.points,
                "altitude_error": dict(h.altitude),
                "vertical_speed_error": dict(h.vertical_speed),
            }
        )
        if series:
            out["series"] = {"measured": self.measured.to_dict(), "fitted": self.fitted.to_dict()}
            if h is not None:
                out["holdout"]["predicted"] = h.predicted.to_dict()
        out["elapsed"] = self.elapsed
        return out

    def to_json(self, path: str | Path | None = None, series: bool = True) -> str:
        """Strict JSON (no NaN or Infinity: null); written atomically to `path` if given."""
        text = json_text(self.to_dict(series))
        if path is not None:
            write_output(path, lambda f: f.write(text + "\n"))
        return text


def segment(exit_t: float, deploy_t: float) -> tuple[float, float]:
    """The fitted free fall: from the exit to :data:`DEPLOY_MARGIN` before the deploy [s]."""
    return exit_t, deploy_t - DEPLOY_MARGIN


# -- the fit ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Setup:
    """What every model of one fit shares: gravity [m/s²], the density's altitudes [m], the solver's limits, its runs."""

    gravity: float
    heights: tuple[float, float]
    max_time: float
    max_iter: int
    jobs: SolveGroup = field(default_factory=SolveGroup, compare=False)

    def session(self, what: str, imode: int = 5) -> GekkoSession:
        """A GEKKO session of this fit, in its group: an IMODE 5 estimation (squared error), or an IMODE 7 simulation."""
        estimate = imode == 5
        options = GekkoOptions(
            imode=imode,
            nodes=NODES,
            tolerance=TOLERANCE if estimate else SIMULATION_TOLERANCE,
            max_time=self.max_time,
            max_iter=self.max_iter,
            ev_type=2 if estimate else None,
        )
        return GekkoSession(options, label=what, group=self.jobs)


@dataclass(frozen=True)
class _Data:
    """The fixes of a segment, as the model sees them (time from the segment's start)."""

    t0: float
    tau: np.ndarray
    values: dict[str, np.ndarray]
    sigma: dict[str, float]
    origin: dict[str, float]

    def series(self, values: dict[str, np.ndarray] | None = None, t: np.ndarray | None = None) -> Series:
        """`values` (default the fixes), positions relative to the segment's first fix, as a Series on the log's axes."""
        values = self.values if values is None else values
        times = self.t0 + self.tau if t is None else t
        return Series(times, *(np.asarray(values[c]) + self.origin.get(c, 0.0) for c in CHANNELS))


def fit_freefall(
    track: Track,
    t_start: float,
    t_end: float,
    *,
    mass: float | None = None,
    holdout: float = 0.0,
    band_height: float | None = BAND_HEIGHT,
    varying: bool = True,
    gravity: float = GRAVITY,
    stderr: bool = True,
    max_time: float = MAX_TIME,
    max_iter: int = MAX_ITERATIONS,
    workers: int = WORKERS,
) -> FitResult:
    """Fit drag and wind to the free fall of `track` between `t_start` and `t_end`.

    Parameters
    ----------
    track : Track
        The log, with horizontal positions and velocities.
    t_start, t_end : float
        The free fall [s since the first valid fix] (see :func:`segment`).
    mass : float, optional
        Jumper and equipment [kg]: the drag area ``C_D·S`` is reported too.
    holdout : float
        Seconds at the end of the free fall left out of the fit and predicted [s].
    band_height : float or None
        Height of the altitude bands of the banded wind [m]; None fits no banded wind.
    varying : bool
        Also fit a drag that changes with time.
    gravity : float
        Gravitational acceleration [m/s²].
    stderr : bool
        Compute the standard errors (the sensitivities take a second or so).
    max_time : float
        Longest time one GEKKO solve may take [s].
    max_iter : int
        Most IPOPT iterations of one solve.
    workers : int
        Threads that run the fits' GEKKO solves side by side (each in its own
        ``apm`` process): the banded wind, the sensitivities and the holdout's
        prediction beside the constant and varying fits. 1 runs them one after
        another in this thread. The results are the same either way.

    Returns
    -------
    FitResult

    Raises
    ------
    ParameterError
        If an argument is invalid.
    FitError
        If the free fall is shorter than :data:`MIN_DURATION` (after the
        holdout), or the log has no horizontal positions and velocities.
    SolveError
        If a GEKKO solve fails; nothing is returned and no run folder is left.
    """
    began = _time.perf_counter()
    _check(t_start, t_end, mass, holdout, band_height, gravity)
    from paratrooper.validation import check_limited, check_whole

    check_limited("max_time", max_time)
    check_whole("max_iter", max_iter)
    check_whole("workers", workers)
    if not track.has_horizontal:
        raise FitError(
            "the log has no horizontal positions and velocities (lat, lon, velN, velE): the wind cannot be fitted"
        )
    fit_end = t_end - holdout
    duration = fit_end - t_start
    if duration < MIN_DURATION:
        what = f"{t_end - t_start:.1f} s of free fall" + (f" less {holdout:g} s held out" if holdout else "")
        raise FitError(f"the free fall is too short to fit: {what}, at least {MIN_DURATION:g} s are needed")
    data = _data(track, t_start, fit_end)
    if data.tau.size < 20:
        raise FitError(f"the free fall has {data.tau.size} valid fixes: at least 20 are needed")
    heights = _density_range(track.altitude[(track.t >= t_start) & (track.t <= t_end)])
    setup = _Setup(gravity=gravity, heights=heights, max_time=max_time, max_iter=max_iter)
    guess = _guess(data, gravity)
    knots = _knots(data.values["altitude"], band_height) if band_height is not None else []
    # The banded fit and the sensitivities are independent of the fits in this thread:
    # they run beside them, each GEKKO solve in its own apm process.
    pool: Executor = ThreadPoolExecutor(max_workers=workers - 1) if workers > 1 else _InThisThread()
    started: list[Future] = []
    with pool:
        try:
            banded_job = None
            if len(knots) >= 2 and band_height is not None:
                banded_job = pool.submit(_banded_fit, data, guess, knots, band_height, setup, stderr)
                started.append(banded_job)
            with _Estimator(data, guess, setup) as estimator:
                const = estimator.constant()
                theta = np.array(
                    [const["k"], const["wind_north"], const["wind_east"], *(const["initial"][c] for c in CHANNELS)]
                )
                jacobian_job = pool.submit(_jacobian, data, theta, (), setup) if stderr else None
                held_job = (
                    pool.submit(_predict, track, data, theta, const["model"], t_end, setup) if holdout > 0 else None
                )
                started += [job for job in (jacobian_job, held_job) if job is not None]
                varying_fit = estimator.varying(const) if varying else None
            jacobian = None if jacobian_job is None else jacobian_job.result()
            held = None if held_job is None else held_job.result()
            banded_fit = None if banded_job is None else banded_job.result()
        except BaseException:
            setup.jobs.stop(started)  # the other threads' solves too, at once (their folders go as they end)
            raise
    fitted = data.series(const["model"])
    residual = {c: const["model"][c] - data.values[c] for c in CHANNELS}
    covariance, lags = (None, 0)
    if jacobian is not None:
        covariance, lags = _covariance(jacobian, residual, data.sigma)
    errors = _stderrs(covariance, theta.size)
    k = Estimate(float(theta[0]), errors[0])
    return FitResult(
        segment=(float(data.t0 + data.tau[0]), float(data.t0 + data.tau[-1])),
        points=int(data.tau.size),
        drag_area_per_mass=k,
        mass=mass,
        drag_area=None if mass is None else Estimate(k.value * mass, None if k.stderr is None else k.stderr * mass),
        wind_north=Estimate(float(theta[1]), errors[1]),
        wind_east=Estimate(float(theta[2]), errors[2]),
        initial={
            c: Estimate(float(theta[3 + i]) + data.origin.get(c, 0.0), errors[3 + i]) for i, c in enumerate(CHANNELS)
        },
        rms=_rms(residual),
        sigma=dict(data.sigma),
        correlation_lags=lags,
        measured=data.series(),
        fitted=fitted,
        gravity=gravity,
        banded=banded_fit,
        varying=varying_fit,
        holdout=held,
        elapsed=_time.perf_counter() - began,
    )


class _InThisThread(Executor):
    """An executor that runs each job at once in the calling thread (a fit with ``workers=1``)."""

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # raised where the result is asked for, as in a pool (Ctrl-C is raised at once)
            future.set_exception(exc)
        return future


def _check(t_start: float, t_end: float, mass: float | None, holdout: float, band_height, gravity: float) -> None:
    from paratrooper.validation import check_limited, check_number

    check_number("t_start", t_start, "s")
    check_number("t_end", t_end, "s", low=t_start)
    if mass is not None:
        check_limited("mass", mass)
    check_number("holdout", holdout, "s", low=0.0, low_inclusive=True)
    if band_height is not None:
        check_limited("band_height", band_height)
    check_limited("gravity", gravity)


def _data(track: Track, t_start: float, t_end: float) -> _Data:
    """The fixes in ``[t_start, t_end]`` and the channels' weights."""
    part = track.between(t_start, t_end)
    values = {c: np.asarray(getattr(part, c), dtype=float) for c in CHANNELS}
    # horizontal positions from the segment's first fix: the solver scales its variables
    # by their starting values, and kilometres of offset would swamp metres of fit
    origin = {"north": float(values["north"][0]), "east": float(values["east"][0])}
    values["north"] = values["north"] - origin["north"]
    values["east"] = values["east"] - origin["east"]
    return _Data(t0=float(part.t[0]), tau=part.t - part.t[0], values=values, sigma=_sigma(part), origin=origin)


def _sigma(part: Track) -> dict[str, float]:
    """Measurement standard deviations of each channel, from the receiver's median accuracies.

    ``hAcc`` is the horizontal accuracy, shared by two axes (``/√2``); ``sAcc``
    the 3D speed accuracy, shared by three (``/√3``). Floors of 0.3 m and
    0.05 m/s keep a receiver's optimism from giving one channel all the weight.
    """

    def median(values: np.ndarray, default: float) -> float:
        finite = values[np.isfinite(values)]
        return float(np.median(finite)) if finite.size else default

    position = DEFAULT_SIGMA["position"]
    velocity = DEFAULT_SIGMA["velocity"]
    horizontal = max(median(part.h_acc, position * math.sqrt(2.0)) / math.sqrt(2.0), 0.3)
    vertical = max(median(part.v_acc, position), 0.3)
    speed = max(median(part.s_acc, velocity * math.sqrt(3.0)) / math.sqrt(3.0), 0.05)
    return {
        "north": horizontal,
        "east": horizontal,
        "altitude": vertical,
        "vel_north": speed,
        "vel_east": speed,
        "vel_down": speed,
    }


def _density_range(altitude: np.ndarray) -> tuple[float, float]:
    """Altitudes the density spline must cover [m]."""
    low = max(float(np.min(altitude)) - 1000.0, ISA_LOW)
    high = min(float(np.max(altitude)) + 1000.0, ISA_HIGH)
    return low, high


def _guess(data: _Data, gravity: float) -> dict[str, float]:
    """Starting values: k from the fastest fall (terminal speed), the wind from the last horizontal velocities."""
    vd = data.values["vel_down"]
    i = int(np.argmax(vd))
    rho = float(isa_density(float(np.clip(data.values["altitude"][i], ISA_LOW, ISA_HIGH))))
    k = 2.0 * gravity / (rho * max(float(vd[i]), 10.0) ** 2)
    late = data.tau >= 0.5 * data.tau[-1]
    return {
        "k": k,
        "wind_north": float(np.mean(data.values["vel_north"][late])),
        "wind_east": float(np.mean(data.values["vel_east"][late])),
    }


def troposphere_density(altitude: Any) -> Any:
    """ICAO standard density in the troposphere at geometric `altitude` [m] (numbers, arrays or GEKKO expressions) [kg/m³].

    Notes
    -----
    With the geopotential height ``H = r₀·h/(r₀ + h)`` and ``T = T₀ − L·H``,

    .. math:: \\rho = \\rho_0\\,(1 - L H / T_0)^{g_0/(R L) - 1},

    ``T₀ = 288.15 K``, ``L = 0.0065 K/m``, ``ρ₀ = p₀/(R·T₀)`` with
    ``p₀ = 101 325 Pa``, ``g₀ = 9.80665 m/s²``, ``R = 287.05287 J/(kg·K)``,
    ``r₀ = 6 356 766 m``, valid from −5 km to 11 km geopotential height [1]_.
    It agrees with the ambiance package's ISA within 3e-7 of the density
    (measured from −5 km to 11 km).

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3,
       sections 2 and 3.
    """
    height = _EARTH_RADIUS * altitude / (_EARTH_RADIUS + altitude)
    return _RHO0 * (1.0 - _LAPSE * height / _T0) ** _EXPONENT


_EARTH_RADIUS, _T0, _LAPSE, _G0, _R = 6356766.0, 288.15, 0.0065, 9.80665, 287.05287
_RHO0 = 101325.0 / (_R * _T0)
_EXPONENT = _G0 / (_R * _LAPSE) - 1.0
#: Highest geometric altitude of the troposphere, 11 km geopotential [m].
TROPOPAUSE = _EARTH_RADIUS * 11000.0 / (_EARTH_RADIUS - 11000.0)


def _motion(m: Any, states: dict[str, Any], k: Any, wind: tuple[Any, Any], setup: _Setup, guess: Any) -> None:
    """The package's equations of motion per unit mass, with ``c = ½·ρ(y)·k`` (ISA density at the altitude).

    `guess` is the altitude at each time point, or at the first [m], for the density's starting values.
    """
    if setup.heights[1] <= TROPOPAUSE:
        # the law itself, an intermediate: the spline's object, read again at every
        # collocation node, cost APMonitor 0.2 s a solve and the solver a variable per node
        rho = m.Intermediate(troposphere_density(states["altitude"]))
    else:
        altitudes, densities = density_table(setup.heights[0], setup.heights[1], SPLINE_SPACING)
        # the density starts at the ISA value of the logged altitudes: a constant start put
        # the spline's equations 0.3 kg/m³ off at the bottom of a free fall
        rho = m.Var(value=np.interp(np.asarray(guess, dtype=float), altitudes, densities))
        m.cspline(states["altitude"], rho, altitudes, densities, bound_x=False)
    declare_motion(
        m,
        x=states["north"],
        y=states["altitude"],
        vx=states["vel_north"],
        vy=states["vel_up"],
        z=states["east"],
        vz=states["vel_east"],
        mass=1.0,
        gravity=setup.gravity,
        drag=0.5 * rho * k,
        law="vector",
        wind=wind,
    )


def _measured_states(m: Any, data: _Data) -> dict[str, Any]:
    """The state variables as CVs carrying the fixes (``FSTATUS = 1``), free at the first point."""
    states: dict[str, Any] = {}
    for c in CHANNELS:
        values = data.values[c]
        name = "vel_up" if c == "vel_down" else c
        cv = m.CV(value=-values if c == "vel_down" else values, fixed_initial=False)
        cv.FSTATUS = 1
        cv.STATUS = 0
        cv.WMEAS = 1.0 / data.sigma[c] ** 2
        cv.WMODEL = 0.0
        states[name] = cv
    return states


def _fv(m: Any, value: float, lower: float | None = None, upper: float | None = None) -> Any:
    fv = m.FV(value=value, lb=lower, ub=upper)
    fv.STATUS = 1
    return fv


class _Estimator:
    """One IMODE 5 model of the free fall with constant wind, solved for the constant drag, then for a drag varying with time.

    The drag is ``k₀·q·r(t)``: ``q`` an FV (the constant drag relative to the
    starting value ``k₀``), ``r`` an MV with a move penalty (1 with
    ``STATUS = 0`` in the constant fit). The varying fit turns ``q`` off and
    ``r`` on and puts the fixes back into the measured variables (a solve
    leaves the model's values there); GEKKO starts it from the constant fit's
    solution (``TIME_SHIFT = 0``), which measured about five times faster
    than a fresh model.
    """

    def __init__(self, data: _Data, guess: dict[str, float], setup: _Setup):
        self.data, self.guess, self.setup = data, guess, setup
        self._session = setup.session("fit of constant drag and wind")
        m = self.m = self._session.gekko
        try:
            m.time = data.tau
            self.states = _measured_states(m, data)
            self.q = _fv(m, 1.0, *RELATIVE_BOUNDS)
            self.r = m.MV(value=1.0, lb=RELATIVE_BOUNDS[0], ub=RELATIVE_BOUNDS[1])
            self.r.STATUS = 0
            self.r.DCOST = 1.0 / MOVE_SCALE**2
            step = float(np.median(np.diff(data.tau)))
            self.r.MV_STEP_HOR = max(1, round(MOVE_INTERVAL / step))
            self.wind = [_fv(m, guess["wind_north"]), _fv(m, guess["wind_east"])]
            altitude = data.values["altitude"]
            _motion(m, self.states, guess["k"] * self.q * self.r, (self.wind[0], self.wind[1]), setup, altitude)
        except BaseException:
            self._session.close()
            raise

    def __enter__(self) -> _Estimator:
        return self

    def __exit__(self, *exc: object) -> None:
        self._session.close()

    def _solve(self, what: str) -> dict[str, np.ndarray]:
        _reload(self.states, self.data)
        self._session.solve(what=what)
        self.m.options.TIME_SHIFT = 0  # the next solve starts from this one's answer, over the same horizon
        return _model_values(self.states)

    def constant(self) -> dict[str, Any]:
        """Constant drag and wind, and the initial state."""
        model = self._solve("fit of constant drag and wind")
        return {
            "q": float(self.q.NEWVAL),
            "k": self.guess["k"] * float(self.q.NEWVAL),
            "wind_north": float(self.wind[0].NEWVAL),
            "wind_east": float(self.wind[1].NEWVAL),
            "initial": {c: float(model[c][0]) for c in CHANNELS},
            "model": model,
        }

    def varying(self, const: dict[str, Any]) -> VaryingDrag:
        """A drag that may move once per :data:`MOVE_INTERVAL` with a move penalty, and a constant wind."""
        self.q.STATUS = 0
        self.q.value = const["q"]
        self.r.STATUS = 1
        model = self._solve("fit of a drag that changes with time")
        drag = self.guess["k"] * const["q"] * np.array(list(self.r.value), dtype=float)
        residual = {c: model[c] - self.data.values[c] for c in CHANNELS}
        # the MV's first value is the state before the segment, not a fitted value
        return VaryingDrag(
            t=self.data.t0 + self.data.tau[1:],
            drag_area_per_mass=drag[1:],
            wind_north=float(self.wind[0].NEWVAL),
            wind_east=float(self.wind[1].NEWVAL),
            rms=_rms(residual),
            move_interval=MOVE_INTERVAL,
            move_scale=MOVE_SCALE,
        )


def _reload(states: dict[str, Any], data: _Data) -> None:
    """Put the fixes into the measured variables (after a solve they hold the model's values)."""
    for c in CHANNELS:
        name = "vel_up" if c == "vel_down" else c
        states[name].value = -data.values[c] if c == "vel_down" else data.values[c]


def _model_values(states: dict[str, Any]) -> dict[str, np.ndarray]:
    """The solved model at the fixes, per channel."""
    model = {c: np.array(list(states[c].value), dtype=float) for c in states}
    model["vel_down"] = -model.pop("vel_up")
    return model


def _banded_fit(
    data: _Data, guess: dict[str, float], knots: Sequence[float], band_height: float, setup: _Setup, stderr: bool
) -> BandedWind:
    """The banded fit and its standard errors, from the starting values of the constant fit."""
    return _banded_result(data, _fit_banded(data, guess, knots, setup), band_height, setup, stderr)


def _fit_banded(data: _Data, const: dict[str, Any], knots: Sequence[float], setup: _Setup) -> dict[str, Any]:
    """Constant drag and a wind per band, in a model of its own started from `const` (``k`` and the winds).

    In the constant fit's model the band winds' variables and equations, even
    held fixed, made its solve three times slower; apart, the three fits cost
    less than together, and the banded one runs beside the others, started
    from the same guess as the constant fit (from the constant fit's answer it
    took 21 to 27 IPOPT iterations, from the guess 28 to 31: less than the
    constant fit's whole time, which it would wait for).
    """
    with setup.session("fit of constant drag and banded wind") as session:
        m = session.gekko
        m.time = data.tau
        states = _measured_states(m, data)
        q = _fv(m, 1.0, *RELATIVE_BOUNDS)
        north = [_fv(m, const["wind_north"]) for _ in knots]
        east = [_fv(m, const["wind_east"]) for _ in knots]
        wind = _band_wind(m, _band_weights(data.values["altitude"], knots), north, east)
        _motion(m, states, const["k"] * q, wind, setup, data.values["altitude"])
        session.solve()
        model = _model_values(states)
        return {
            "k": const["k"] * float(q.NEWVAL),
            "north": [float(v.NEWVAL) for v in north],
            "east": [float(v.NEWVAL) for v in east],
            "initial": {c: float(model[c][0]) for c in CHANNELS},
            "model": model,
            "knots": list(knots),
        }


def _banded_result(data: _Data, banded: dict[str, Any], band_height: float, setup: _Setup, stderr: bool) -> BandedWind:
    """The banded fit with its standard errors."""
    knots = banded["knots"]
    n = len(knots)
    theta = np.array([banded["k"], *banded["north"], *banded["east"], *(banded["initial"][c] for c in CHANNELS)])
    residual = {c: banded["model"][c] - data.values[c] for c in CHANNELS}
    errors: list[float | None] = [None] * theta.size
    if stderr:
        covariance, _ = _covariance(_jacobian(data, theta, knots, setup), residual, data.sigma)
        errors = _stderrs(covariance, theta.size)
    return BandedWind(
        altitude=tuple(knots),
        north=tuple(Estimate(float(theta[1 + i]), errors[1 + i]) for i in range(n)),
        east=tuple(Estimate(float(theta[1 + n + i]), errors[1 + n + i]) for i in range(n)),
        drag_area_per_mass=Estimate(float(theta[0]), errors[0]),
        rms=_rms(residual),
        band_height=band_height,
    )


def _rms(residual: dict[str, np.ndarray]) -> dict[str, float]:
    out = {c: float(np.sqrt(np.mean(residual[c] ** 2))) for c in CHANNELS}
    out["vertical_speed"] = out["vel_down"]
    return out


# -- sensitivities and covariance ---------------------------------------------------------------------


def _band_weights(altitude: np.ndarray, knots: Sequence[float]) -> np.ndarray:
    """Weights of linear interpolation between `knots` at each `altitude`, held beyond them: shape (knots, times)."""
    eye = np.eye(len(knots))
    return np.array([np.interp(altitude, knots, eye[i]) for i in range(len(knots))])


def _start(value: Any) -> float:
    """The starting value of a number or of a GEKKO FV."""
    if isinstance(value, (int, float, np.floating)):
        return float(value)
    return float(next(iter(value.value)))


def _band_wind(m: Any, weights: np.ndarray, north: Sequence[Any], east: Sequence[Any]) -> tuple[Any, Any]:
    """Wind toward north and east: linear between band centres, held beyond (a wind table), at the logged altitudes.

    The interpolation weights are GEKKO parameters of time, taken at the
    measured altitude of each fix rather than at the model's: in a free fall
    the two differ by a few metres, a wind error below 0.01 m/s for any wind
    shear of the atmosphere, and the fit stays smooth in its unknowns (the
    kinks of a table written in the model's altitude stalled IPOPT).
    """
    params = [m.Param(value=w) for w in weights]
    # the winds are variables tied to the band values by linear equations: the drag's
    # second derivatives then involve two winds, not every band value
    start_n = weights.T @ np.array([_start(v) for v in north])
    start_e = weights.T @ np.array([_start(v) for v in east])
    wn, we = m.Var(value=start_n), m.Var(value=start_e)
    m.Equation(wn == sum(p * v for p, v in zip(params, north, strict=True)))
    m.Equation(we == sum(p * v for p, v in zip(params, east, strict=True)))
    return wn, we


def _simulate(
    tau: np.ndarray, thetas: Sequence[np.ndarray], weights: np.ndarray | None, setup: _Setup
) -> list[dict[str, np.ndarray]]:
    """Simulate each parameter vector (one model, independent copies; IMODE 7) at times `tau`.

    A vector is ``[k, wind..., north₀, east₀, altitude₀, vel_north₀, vel_east₀, vel_down₀]``,
    the wind being ``(north, east)`` or, with band `weights` (:func:`_band_weights` at
    `tau`), the north values then the east values at the band centres.
    """
    nw = 2 if weights is None else 2 * weights.shape[0]
    with setup.session("simulation of the fitted free fall", imode=7) as session:
        m = session.gekko
        m.time = tau
        copies = []
        for theta in thetas:
            start = theta[1 + nw :]
            states = {}
            for c, value in zip(CHANNELS, start, strict=True):
                name = "vel_up" if c == "vel_down" else c
                states[name] = m.Var(value=-value if c == "vel_down" else value)
            if weights is not None:
                n = weights.shape[0]
                wind = _band_wind(
                    m, weights, [float(v) for v in theta[1 : 1 + n]], [float(v) for v in theta[1 + n : 1 + 2 * n]]
                )
            else:
                wind = (float(theta[1]), float(theta[2]))
            _motion(m, states, float(theta[0]), wind, setup, float(start[2]))
            copies.append(states)
        session.solve()
        out = []
        for states in copies:
            values = {c: np.array(list(states[c].value), dtype=float) for c in states}
            values["vel_down"] = -values.pop("vel_up")
            out.append(values)
    return out


def _steps(theta: np.ndarray, nw: int) -> np.ndarray:
    """Difference steps: 0.1 % of k, 0.01 m/s of wind, 0.01 m and 0.001 m/s of the initial state."""
    return np.concatenate([[1e-3 * abs(theta[0])], np.full(nw, 1e-2), np.full(3, 1e-2), np.full(3, 1e-3)])


def _jacobian(data: _Data, theta: np.ndarray, knots: Sequence[float], setup: _Setup) -> dict[str, np.ndarray]:
    """d(model channel)/d(theta) at the fixes, by forward differences on a grid of at most 1 s.

    Forward differences are within about 0.1 % of central ones here (measured
    on a 60-s free fall), well inside what a standard error needs, for half
    the simulations; the sensitivities change over the 5-s time constant of
    a free fall, so linear interpolation from 1-s nodes costs under 1 %.
    """
    nw = 2 * max(len(knots), 1)
    h = _steps(theta, nw)
    step = max(float(np.median(np.diff(data.tau))), 1e-3)
    stride = max(1, round(JACOBIAN_GRID / step))
    grid = data.tau[::stride]
    if grid[-1] != data.tau[-1]:
        grid = np.append(grid, data.tau[-1])
    thetas = [theta]
    for i in range(theta.size):
        e = np.zeros(theta.size)
        e[i] = h[i]
        thetas.append(theta + e)
    weights = None
    if knots:
        weights = _band_weights(np.interp(grid, data.tau, data.values["altitude"]), knots)
    runs = _simulate(grid, thetas, weights, setup)
    jac = {}
    for c in CHANNELS:
        columns = [(runs[1 + i][c] - runs[0][c]) / h[i] for i in range(theta.size)]
        jac[c] = np.column_stack([np.interp(data.tau, grid, col) for col in columns])
    return jac


def _covariance(
    jacobian: dict[str, np.ndarray], residual: dict[str, np.ndarray], sigma: dict[str, float]
) -> tuple[np.ndarray | None, int]:
    """Sandwich covariance with Newey-West lags over the residuals' correlation time, and the lags."""
    n, p = jacobian[CHANNELS[0]].shape
    a = np.zeros((p, p))
    scores = np.zeros((n, p))
    standardized = []
    for c in CHANNELS:
        j, w = jacobian[c], 1.0 / sigma[c] ** 2
        a += w * j.T @ j
        scores += (w * residual[c])[:, None] * j
        standardized.append(residual[c] / sigma[c])
    lags = _correlation_lags(np.array(standardized))
    b = scores.T @ scores
    for lag in range(1, lags + 1):
        weight = 1.0 - lag / (lags + 1.0)
        s = scores[lag:].T @ scores[:-lag]
        b += weight * (s + s.T)
    try:
        inverse = np.linalg.inv(a)
    except np.linalg.LinAlgError:
        return None, lags
    return inverse @ b @ inverse * n / max(n - p, 1), lags


def _correlation_lags(standardized: np.ndarray) -> int:
    """Lags until the residuals' mean autocorrelation first falls below 0.1 (at most a quarter of them)."""
    e = standardized - standardized.mean(axis=1, keepdims=True)
    n = e.shape[1]
    var = np.sum(e * e, axis=1)
    for lag in range(1, n // 4):
        rho = np.mean(np.sum(e[:, lag:] * e[:, :-lag], axis=1) / var)
        if rho < 0.1:
            return lag - 1
    return n // 4


def _stderrs(covariance: np.ndarray | None, p: int) -> list[float | None]:
    if covariance is None:
        return [None] * p
    diag = np.diag(covariance)
    return [float(math.sqrt(v)) if v >= 0 and math.isfinite(v) else None for v in diag]


# -- the other fits -----------------------------------------------------------------------------------


def _knots(altitude: np.ndarray, band_height: float) -> list[float]:
    """Band centres over the fitted altitudes, from the bottom up."""
    low, high = float(np.min(altitude)), float(np.max(altitude))
    bands = max(1, math.ceil((high - low) / band_height - 1e-9))
    edges = np.linspace(low, high, bands + 1)
    return [float(v) for v in 0.5 * (edges[:-1] + edges[1:])]


def _predict(
    track: Track, data: _Data, theta: np.ndarray, model: dict[str, np.ndarray], t_to: float, setup: _Setup
) -> Holdout:
    """Simulate the fitted model from the fit's last fix over the held-out fixes that follow it."""
    start = float(data.t0 + data.tau[-1])
    held = track.between(start, t_to)
    held = held.between(float(held.t[held.t > start][0]), t_to)
    tau = np.concatenate([[0.0], held.t - start])
    state = np.array([model[c][-1] for c in CHANNELS])
    run = _simulate(tau, [np.concatenate([theta[:3], state])], None, setup)[0]
    predicted = data.series({c: run[c][1:] for c in CHANNELS}, held.t)
    measured = Series(held.t, *(np.asarray(getattr(held, c), dtype=float) for c in CHANNELS))

    def errors(name: str) -> dict[str, float]:
        e = predicted.channel(name) - measured.channel(name)
        return {"rms": float(np.sqrt(np.mean(e**2))), "max": float(np.max(np.abs(e))), "end": float(e[-1])}

    return Holdout(
        t_start=float(held.t[0]),
        t_end=float(held.t[-1]),
        points=int(held.t.size),
        altitude=errors("altitude"),
        vertical_speed=errors("vel_down"),
        predicted=predicted,
        measured=measured,
    )


def fitted_jump(
    fit: FitResult,
    *,
    name: str,
    deploy_altitude: float,
    ground_elevation: float,
    canopy_descent_rate: float,
    fill_time: float,
    banded: bool = True,
) -> Jump:
    """A jump for :func:`paratrooper.simulate` from a fit and the log's phases.

    The exit is the fitted state at the segment's start: its altitude, and
    its horizontal speed as the aircraft speed along the jump's track (its
    direction, the heading, turns the wind into the jump's axes; the fitted
    vertical speed at exit is dropped, as a jump leaves a level aircraft).
    The drag area is ``k·m`` with the fit's mass (the jump's default 80 kg
    without one: the free fall depends on ``k`` alone). The wind is the
    banded wind as a wind table held at its end values down to the ground and
    up to the exit, or the constant wind. The canopy is a lumped drag
    ``m·g/v_c²`` from the log's canopy descent rate ``v_c``, opening over the
    log's opening time, deployed at the log's deploy altitude.

    Returns
    -------
    Jump
        Validated: a :class:`~paratrooper.errors.ParameterError` says what of the log does not make a jump.
    """
    from paratrooper.jump import Jump as _Jump
    from paratrooper.physics.wind import WindTable

    mass = fit.mass if fit.mass is not None else _Jump().mass
    north, east = fit.initial["vel_north"].value, fit.initial["vel_east"].value
    heading = math.atan2(east, north)
    c, s = math.cos(heading), math.sin(heading)

    def along(wn: float, we: float) -> tuple[float, float]:
        return wn * c + we * s, we * c - wn * s

    altitude = fit.initial["altitude"].value
    wind: dict[str, Any]
    if banded and fit.banded is not None:
        b = fit.banded
        pairs = [along(n.value, e.value) for n, e in zip(b.north, b.east, strict=True)]
        heights = [ground_elevation, *b.altitude, max(altitude, b.altitude[-1]) + 1.0]
        xs = [pairs[0][0], *(p[0] for p in pairs), pairs[-1][0]]
        zs = [pairs[0][1], *(p[1] for p in pairs), pairs[-1][1]]
        wind = {"wind_table": WindTable(tuple(heights), tuple(xs), tuple(zs))}
    else:
        wx, wz = along(fit.wind_north.value, fit.wind_east.value)
        wind = {"wind_x": wx, "wind_z": wz}
    return _Jump(
        name=name,
        altitude=altitude,
        aircraft_speed=math.hypot(north, east),
        mass=mass,
        gravity=fit.gravity,
        drag_freefall=None,
        freefall_drag_area=fit.drag_area_per_mass.value * mass,
        drag_open=mass * fit.gravity / canopy_descent_rate**2,
        deploy_time=None,
        deploy_altitude=deploy_altitude,
        fill_time=min(max(fill_time, 0.0), 60.0),
        duration=math.inf,
        ground_elevation=ground_elevation,
        atmosphere="isa",
        drag_law="vector",
        **wind,
    )
