"""Drag and wind from a logged free fall: GEKKO estimation (IMODE 5) on the package's equations of motion.

The free fall of a log is fitted by weighted least squares: the measured
positions (north, east, altitude) and velocities (north, east, down) are
GEKKO controlled variables with ``FSTATUS = 1`` and the squared-error
objective ``EV_TYPE = 2``; the jumper's drag area per unit mass
``k = C_D·S/m`` and the wind are ``FV`` with ``STATUS = 1``, and the state
at the start of the segment is estimated with them (its variables are free
at the first time point), since the first fix is as noisy as any other. The
equations are :func:`paratrooper.physics.equations.declare_motion` per unit
mass with the vector drag law, the drag coefficient ``½·ρ(y)·k`` with the
ISA density at the fitted altitude, the package's standard atmosphere
(:class:`paratrooper.physics.atmosphere.StandardAtmosphere`): the closed form
of its lowest layer where the free fall stays below 11 km, a GEKKO cubic
spline above.

The state at the first fix
--------------------------
APMonitor leaves a horizon's first point out of its objective: the first
fix weighs nothing, and the state there is what the collocation equations of
the first interval make of the fitted state at the second fix. Those
equations, quadratic in the velocity through the drag, have other solutions
than the motion's, at speeds of the order of ``1/(½·ρ·k·Δt)`` (thousands of
m/s on a 1-Hz log), and the solver may stop on one with the same objective,
the same drag and the same wind. The fitted velocities are therefore bounded
by the package's limits of a jump (:func:`velocity_bounds`), and a fit that
ends at a bound, or whose start is not a state of its own motion, is refused
(:func:`_check_physical`).

Three fits share that model:

* constant drag and constant wind, with standard errors;
* constant drag and a wind that varies with altitude, one value per band
  (linear between band centres, as a wind table), by Gauss-Newton steps from
  the constant fit on the sensitivities (numbers, in scipy);
* a drag that changes with time, an ``MV`` that may move once a second with
  a move penalty ``DCOST``, which shows the jumper's body-position changes.

Why squared error
-----------------
GPS fixes have nearly Gaussian errors and no gross outliers once the poor
fixes are dropped (:data:`paratrooper.logs.tracks.QUALITY`), and the
least-squares optimum is what the standard errors below assume. The l1-norm
(``EV_TYPE = 1``, with its dead-band ``MEAS_GAP``) rejects outliers better
but has no such covariance; it would suit logs with glitches.

Standard errors
---------------
From the residuals and the sensitivities: the Jacobian ``J`` of the fitted
trajectory with respect to the estimated quantities (drag, wind, initial
state) is taken by forward differences at the optimum, every perturbed copy
flown by scipy's DOP853 on the same equations (:func:`_simulate`), and the covariance is the sandwich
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
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError, SolveError
from paratrooper.gekko.session import GekkoSession, SolveGroup
from paratrooper.gekko.settings import GekkoOptions
from paratrooper.io.files import json_text, strict, write_output
from paratrooper.logs.covariance import sandwich, stderrs
from paratrooper.logs.signals import spacing
from paratrooper.logs.tracks import Track, check_track, fastest_fall, gap_steps, horizontal_mismatch, track_files
from paratrooper.physics.atmosphere import (
    ISA_HIGH,
    ISA_LAYERS,
    ISA_LOW,
    STANDARD_GRAVITY,
    StandardAtmosphere,
    isa_density,
    layer_density,
)
from paratrooper.physics.closed_form import time_to_speed
from paratrooper.physics.equations import declare_motion, point_mass_rates
from paratrooper.records import ReadOnly
from paratrooper.validation import LIMITS, check_kind, check_switch

#: Shortest free fall that is fitted [s]: the drag shows only once the speed has grown.
MIN_DURATION = 10.0
#: Fewest fixes of a free fall that is fitted [-]: the state at exit, the drag and the wind are 9 unknowns.
MIN_FIXES = 20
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
#: Most a free fall flown again (:func:`predict_freefall`) goes beyond its segment, as a fraction of
#: the segment's duration [-]. The terminal speed goes as one over the square root of the drag, so a
#: fall four times as long to the segment's last altitude is one of 16 times the fitted drag, beyond
#: the difference between a head-down and a belly flyer (about 3 times); beyond it the simulation
#: only flies on below the ground (a 31-s segment extended 100 times ends 37 km under it).
MAX_EXTEND = 3.0
#: Largest ``C_D·S/m`` a free fall is flown again with [m²/kg]: the largest free-fall drag area of
#: ``LIMITS`` over its lightest mass (a drag only slows the fall; above it the integration grows stiff).
MAX_DRAG_AREA_PER_MASS = LIMITS["freefall_drag_area"].high / LIMITS["mass"].low
#: Fewest fixes each band of the banded wind holds [-]: a band's wind (2 unknowns) is seen only
#: through the jumper's velocity lagging behind it, and bands of fewer fixes are not told apart. On the
#: shared 5-Hz logs, bands of 14 to 15 fixes (150 m) left J4's Gauss-Newton steps unsettled after
#: :data:`BANDED_MAX_STEPS` and 10 fixes (100 m) all three's; 19 to 21 fixes (200 to 211 m) settled on
#: all. The cost grows as the bands squared (J3: 5 s at 20 fixes, 39 s at 5, over 200 s at 1).
MIN_BAND_FIXES = 20
#: The drag is estimated relative to a starting value, within these factors of it: IPOPT
#: pushes a starting point away from its bounds by 1 % of its scale, and bounds of
#: 1e-5 to 1 m²/kg on the drag itself moved its start from 0.007 to 0.01 and slowed
#: the solve from 4 s to over 60 s.
RELATIVE_BOUNDS = (0.05, 20.0)
#: Default most IPOPT iterations of one solve (the fits here take 5 to 31) ...
MAX_ITERATIONS = 500
#: ... and most seconds (APMonitor's ``MAX_TIME``; a jump's default).
MAX_TIME = 300.0
#: Collocation nodes per interval between fixes and solver tolerance of every model here.
#: Three nodes per 0.2-s interval are 1.1 cm and 6e-4 m/s off scipy's DOP853 after a
#: 54-s free fall (measured; 2e-5 m with six), against GPS errors of metres.
NODES = 3
TOLERANCE = 1e-8
#: Relative and absolute tolerances [-], [m, m/s] of the sensitivities' and predictions' integration
#: (:func:`_simulate`): 1e-10 of 4 km is 0.4 µm, against difference steps of 1 cm and 1 mm/s.
SIMULATION_RTOL = 1e-10
SIMULATION_ATOL = 1e-9

#: The banded fit's Gauss-Newton steps end when one moves no parameter by more than this share of its
#: scale (the norm of its weighted sensitivities: a share of its standard error under white noise) [-] ...
BANDED_STEP = 1e-2
#: ... and give up, the banded wind then a diagnostic, after this many steps, or when a step halved this
#: many times (a thousandth of it) still does not lower the weighted sum of squares. The falls the model
#: describes settle in 3 to 6 steps; Gauss-Newton slows down where the residuals are large (its JᵀJ leaves
#: out their curvature), as on the wingsuit logs, whose 30 steps did not settle either.
BANDED_MAX_STEPS = 12
BANDED_HALVINGS = 10

#: Threads of a fit by default: this one, the banded wind's, and one for the sensitivities and the holdout.
WORKERS = 3

#: Relative step of the drag's change between the halves of the free fall in its sensitivity [-].
SPLIT_STEP = 1e-3

# -- when the model does not describe the free fall (see :func:`adequacy`) ---------------------------
#: Residual RMS of the altitude or of the vertical speed, each fix's residual over the accuracy the
#: logger states for it (vAcc; sAcc/√3), above which the model does not describe the fall. A model
#: that holds leaves residuals of the order of the accuracy (a ratio about 1, more where the receiver is
#: optimistic or the jumper bobs in the air: 1.6 to 9 measured on belly free falls); ten times is an
#: order of magnitude beyond the logger, metres-to-tens-of-metres of missing physics.
MAX_ACCURACY_RATIO = 10.0
#: Longest correlation time of the standardized residuals [s] (their mean autocorrelation falls below
#: 1/e): GPS errors decorrelate within seconds (3 to 9 s measured on every shared log), a free fall's
#: own time constant ``v_t/g`` is 5 to 6 s, so residuals that stay alike for tens of seconds are the
#: model's, not the logger's.
MAX_CORRELATION_TIME = 20.0
#: Largest plausible wind [m/s]: 40 m/s (78 kn) is a jet-stream core's speed; jumps are not made in
#: it, and a fit that needs it is explaining the jumper's own horizontal flight as wind.
MAX_WIND = 40.0
#: Largest change of the drag between the two halves of the free fall, in its standard errors: beyond
#: three the body position (or the canopy's pilot chute) changed the drag, and one drag is not the jump's.
MAX_DRAG_CHANGE = 3.0
#: Largest glide ratio of the free fall relative to the fitted wind [-] (median over the fixes after
#: two time constants from the exit, when the throw from the aircraft has died away). The model has
#: drag and no lift: relative to the air a belly or freefly body drifts a few m/s against a fall of 50
#: (0.03 to 0.07 measured), while a tracking body glides at about 0.5 to 1 and a wingsuit at 2 to 3.
MAX_GLIDE_RATIO = 0.3
#: Largest vertical shear of the wind between neighbouring bands of the banded wind [1/s], beyond two
#: standard errors of the difference: moderate clear-air turbulence is forecast from 6 kn per 1000 ft
#: (0.01 1/s); twice that over hundreds of metres is rare outside jet-stream fronts, and band values
#: that jump further are the jumper's own motion read as wind.
MAX_SHEAR = 0.02

#: Largest miss of the fitted state at the second fix by the fitted state at the first flown over the
#: interval between them by scipy's DOP853 on the fit's equations, in the fixes' standard deviations
#: (the channel's weight) [-]. Measured on the shared logs: 0.002 or less on the 5-Hz belly falls, 0.11
#: to 0.22 on J6 kept at one fix a second, 1.2 and 2.6 on the 5-Hz wingsuit flights (a drag of 0.02 to
#: 0.1 m²/kg braking at 10 to 60 g over the first 0.2 s, which three nodes resolve least well); the
#: collocation's other solutions (module notes) miss by a thousand.
MAX_FIRST_STEP_MISS = 10.0

#: Measured channels, with their model variable and the column of a Track.
CHANNELS: tuple[str, ...] = ("north", "east", "altitude", "vel_north", "vel_east", "vel_down")
#: Weights without accuracy columns: position 3 m, velocity 0.5 m/s.
DEFAULT_SIGMA = {"position": 3.0, "velocity": 0.5}


class FitError(ValueError):
    """The log cannot be fitted as asked (a free fall too short, no horizontal data, a fit that is no jump's motion).

    A ValueError, as every refusal of an input is: the log is one the fit cannot take.
    """


@dataclass(frozen=True)
class Estimate:
    """A fitted quantity and its standard error (None when not computed)."""

    value: float
    stderr: float | None = None


@dataclass(frozen=True)
class Series(ReadOnly):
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
        """``t`` and the channels as lists of floats (None for a missing value)."""
        return strict({"t": self.t, **{c: self.channel(c) for c in CHANNELS}})


@dataclass(frozen=True)
class BandedWind:
    """A wind that varies with altitude, fitted with a constant drag.

    ``north[i]``, ``east[i]`` are the wind toward north and east at
    ``altitude[i]`` (band centres) [m/s], linear between them and held
    beyond them. ``band_height`` is the bands' height as fitted [m]: the
    fitted altitudes split evenly into the fewest bands no taller than the
    height asked (:func:`band_count`), so it is at most that.
    """

    altitude: tuple[float, ...]
    north: tuple[Estimate, ...]
    east: tuple[Estimate, ...]
    drag_area_per_mass: Estimate
    rms: dict[str, float]
    band_height: float
    adequate: bool = True
    reasons: tuple[str, ...] = ()


@dataclass(frozen=True)
class VaryingDrag(ReadOnly):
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

    Errors are predicted minus measured: ``altitude`` [m] and ``vertical_speed`` [m/s],
    the position toward ``north`` and ``east`` [m] and the ``horizontal`` distance
    between the predicted and the logged position [m], each as ``{"rms", "max", "end"}``
    (``max`` the largest magnitude, ``end`` at the last fix: for ``horizontal`` the miss
    of the held-out part's end point).
    """

    t_start: float
    t_end: float
    points: int
    altitude: dict[str, float]
    vertical_speed: dict[str, float]
    predicted: Series
    measured: Series
    north: dict[str, float] = field(default_factory=dict)
    east: dict[str, float] = field(default_factory=dict)
    horizontal: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class FitResult(ReadOnly):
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
    adequate : bool
        Whether the model describes the free fall (:func:`adequacy`). When it
        does not, the drag and the wind are what the model needed to come
        close to the log, not estimates of the jumper's drag or of the wind.
    reasons : tuple of str
        Why it does not, one sentence each (empty when adequate).
    checks : dict of str to float or None
        The measured quantities the adequacy is judged on (see :func:`adequacy`).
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
    elapsed: float = field(default=0.0, compare=False)  # how long the fit took is no part of what it found
    adequate: bool = True
    reasons: tuple[str, ...] = ()
    checks: dict[str, float | None] = field(default_factory=dict)
    #: The files fitted (the log, its sensor log), as absolute paths when they were read: no output of the fit
    #: is written over them (its JSON replaced the FlySight log it was fitted to). No part of what it found.
    files: tuple[str, ...] = field(default=(), compare=False, repr=False)

    stderr_method = (
        "residuals and sensitivities: Gauss-Newton sandwich with the prewhitened Newey-West long-run covariance "
        "of the scores (Andrews-Monahan); sensitivities by forward differences, integrated by scipy's DOP853"
    )

    @property
    def meaning(self) -> str:
        """``"estimates"``, or ``"what the model needed"`` when the model does not describe the fall."""
        return "estimates" if self.adequate else "what the model needed"

    @property
    def residuals(self) -> dict[str, np.ndarray]:
        """Fitted minus measured, per channel."""
        return {c: self.fitted.channel(c) - self.measured.channel(c) for c in CHANNELS}

    def to_dict(self, series: bool = True) -> dict[str, Any]:
        """Everything as plain values: the layout of ``paratrooper fit --json``.

        Arrays are lists, and a missing or infinite number is None (:func:`paratrooper.io.files.strict`).
        """

        def est(e: Estimate | None) -> dict[str, Any] | None:
            return None if e is None else {"value": e.value, "stderr": e.stderr}

        out: dict[str, Any] = {
            "adequate": self.adequate,
            "reasons": list(self.reasons),
            "meaning": self.meaning,
            "checks": dict(self.checks),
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
                "adequate": b.adequate,
                "reasons": list(b.reasons),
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
                "north_error": dict(h.north),
                "east_error": dict(h.east),
                "horizontal_error": dict(h.horizontal),
            }
        )
        if series:
            out["series"] = {"measured": self.measured.to_dict(), "fitted": self.fitted.to_dict()}
            if h is not None:
                out["holdout"]["predicted"] = h.predicted.to_dict()
        out["elapsed"] = self.elapsed
        return strict(out)

    def to_json(self, path: str | Path | None = None, series: bool = True) -> str:
        """Strict JSON (no NaN or Infinity: null); written atomically to `path` if given."""
        text = json_text(self.to_dict(series))
        if path is not None:
            # the log, then its sensor log (track_files)
            inputs = dict(zip(("fitted log", "fitted log's sensor log"), self.files, strict=False))
            write_output(path, lambda f: f.write(text + "\n"), option="path", inputs=inputs)
        return text


def segment(exit_t: float, deploy_t: float) -> tuple[float, float]:
    """The fitted free fall: from the exit to :data:`DEPLOY_MARGIN` before the deploy [s].

    Parameters
    ----------
    exit_t, deploy_t : float
        The jump's exit and deploy [s since the log's first valid fix].

    Returns
    -------
    (float, float)
        The start and the end of the free fall to fit [s].

    Raises
    ------
    ParameterError
        Naming ``exit_t`` or ``deploy_t``, if it is not a finite number.
    FitError
        If that leaves less than :data:`MIN_DURATION` to fit, as
        :func:`fit_freefall` refuses a free fall too short: a deploy less
        than :data:`DEPLOY_MARGIN` after the exit (a hop and pop whose
        opening a recording gap hides) left a window ending before it began,
        refused as a bad ``t_end`` argument, not as the log's free fall.
    """
    from paratrooper.validation import check_number

    # a time that is no number is the caller's, not a free fall too short ("nan s of free fall")
    exit_t, deploy_t = check_number("exit_t", exit_t, "s"), check_number("deploy_t", deploy_t, "s")
    t_end = deploy_t - DEPLOY_MARGIN
    _check_duration(exit_t, t_end, deploy_t)
    return exit_t, t_end


# -- whether the model describes the free fall --------------------------------------------------------


#: The names of a fit's checks (:attr:`FitResult.checks`), which :func:`adequacy` judges.
CHECK_NAMES = (
    "altitude_accuracy_ratio",
    "vertical_speed_accuracy_ratio",
    "correlation_time",
    "wind_speed",
    "drag_change",
    "drag_change_stderr",
    "glide_ratio",
)


def adequacy(checks: dict[str, float | None], stated: dict[str, bool] | None = None) -> tuple[str, ...]:
    """Why the model does not describe a free fall, one sentence each; empty when it does.

    Parameters
    ----------
    checks : dict of str to float or None
        :attr:`FitResult.checks`: ``altitude_accuracy_ratio`` and
        ``vertical_speed_accuracy_ratio`` (RMS of each fix's residual over the
        logger's stated accuracy) [-], ``correlation_time`` [s], ``wind_speed``
        [m/s], ``drag_change`` and ``drag_change_stderr`` (the relative change
        of the drag between the halves of the fall) [-], ``glide_ratio`` [-].
        A None (not computed) is not judged.
    stated : dict of str to bool, optional
        Whether the log states each accuracy (``vAcc``, ``sAcc``): a log
        without the column is judged against the accuracy assumed for it, and
        said so. None: stated.

    Returns
    -------
    tuple of str
        One reason per test failed, with its threshold: :data:`MAX_ACCURACY_RATIO`,
        :data:`MAX_CORRELATION_TIME`, :data:`MAX_WIND`, :data:`MAX_DRAG_CHANGE`,
        :data:`MAX_GLIDE_RATIO`.

    Raises
    ------
    ParameterError
        ``checks`` if it is not a mapping of :data:`CHECK_NAMES` to numbers
        or None (``{"x": "y"}`` was judged adequate).
    """
    from paratrooper.validation import is_real, known_names, shown

    if not isinstance(checks, Mapping):
        raise ParameterError("checks", f"must be a mapping of check names to numbers, got {shown(checks)}")
    for name, value in checks.items():
        if name not in CHECK_NAMES:
            raise ParameterError("checks", f"{name!r} is no check of a fit; {known_names(str(name), CHECK_NAMES)}")
        if value is not None and not is_real(value):
            raise ParameterError("checks", f"{name} must be a number or None, got {shown(value)}")
    reasons = []
    for key, what, column in (
        ("altitude_accuracy_ratio", "altitude", "vAcc"),
        ("vertical_speed_accuracy_ratio", "vertical speed", "sAcc"),
    ):
        ratio = checks.get(key)
        if ratio is not None and ratio > MAX_ACCURACY_RATIO:
            given = "the accuracy the logger states" if (stated or {}).get(column, True) else "the accuracy assumed"
            source = column if (stated or {}).get(column, True) else f"the log has no {column}"
            reasons.append(
                f"the {what} residuals are {ratio:.1f} times {given} ({source}), more than {MAX_ACCURACY_RATIO:g}"
            )
    corr = checks.get("correlation_time")
    if corr is not None and corr > MAX_CORRELATION_TIME:
        reasons.append(
            f"the residuals stay correlated over {corr:.0f} s, more than {MAX_CORRELATION_TIME:g} s: "
            "the misfit is the model's, not the logger's"
        )
    wind = checks.get("wind_speed")
    if wind is not None and wind > MAX_WIND:
        reasons.append(
            f"the fitted wind is {wind:.1f} m/s, more than {MAX_WIND:g} m/s: the jumper's own horizontal flight read as wind"
        )
    change, err = checks.get("drag_change"), checks.get("drag_change_stderr")
    if change is not None and err is not None and err > 0 and abs(change) > MAX_DRAG_CHANGE * err:
        reasons.append(
            f"the drag changes by {100.0 * change:+.1f} ± {100.0 * err:.1f} % between the halves of the free fall, "
            f"{abs(change) / err:.1f} standard errors (at most {MAX_DRAG_CHANGE:g}): the body position changed"
        )
    glide = checks.get("glide_ratio")
    if glide is not None and glide > MAX_GLIDE_RATIO:
        reasons.append(
            f"the free fall glides at {glide:.2f} horizontally for 1 down through the air (at most "
            f"{MAX_GLIDE_RATIO:g}): a tracking or wingsuit flight, whose lift the model has not got"
        )
    return tuple(reasons)


def _checks(
    data: _Data,
    residual: dict[str, np.ndarray],
    theta: np.ndarray,
    jacobian: dict[str, np.ndarray] | None,
    gravity: float,
) -> dict[str, float | None]:
    """The quantities :func:`adequacy` judges, from the constant fit (``theta``, its residuals and sensitivities)."""

    def ratio(channel: str) -> float:
        return float(np.sqrt(np.mean((residual[channel] / data.accuracy[channel]) ** 2)))

    change, change_err = _drag_change(data, residual, jacobian, theta.size) if jacobian is not None else (None, None)
    return {
        "altitude_accuracy_ratio": ratio("altitude"),
        "vertical_speed_accuracy_ratio": ratio("vel_down"),
        "correlation_time": _correlation_time(data, residual),
        "wind_speed": float(math.hypot(theta[1], theta[2])),
        "drag_change": change,
        "drag_change_stderr": change_err,
        "glide_ratio": _glide_ratio(data, float(theta[1]), float(theta[2]), gravity),
    }


def _correlation_time(data: _Data, residual: dict[str, np.ndarray]) -> float:
    """Lag at which the standardized residuals' mean autocorrelation first falls below 1/e [s]."""
    e = np.array([residual[c] / data.sigma[c] for c in CHANNELS])
    e = e - e.mean(axis=1, keepdims=True)
    var = np.maximum(np.sum(e * e, axis=1), 1e-300)
    step = spacing(data.tau)
    n = e.shape[1]
    for lag in range(1, n // 2):
        if np.mean(np.sum(e[:, lag:] * e[:, :-lag], axis=1) / var) < 1.0 / math.e:
            return lag * step
    return (n // 2) * step


def _glide_ratio(data: _Data, wind_north: float, wind_east: float, gravity: float) -> float | None:
    """Median horizontal over vertical speed relative to the wind, after two time constants ``v/g`` from the start."""
    vd = data.values["vel_down"]
    settled = data.tau >= 2.0 * float(np.max(vd)) / gravity
    if np.count_nonzero(settled & (vd > 1.0)) < 5:
        return None
    keep = settled & (vd > 1.0)
    air = np.hypot(data.values["vel_north"][keep] - wind_north, data.values["vel_east"][keep] - wind_east)
    return float(np.median(air / vd[keep]))


def _drag_change(
    data: _Data, residual: dict[str, np.ndarray], jacobian: dict[str, np.ndarray], p: int
) -> tuple[float | None, float | None]:
    """The relative change ``δ`` of the drag from the middle of the fall on, and its standard error.

    One Gauss-Newton step from the constant fit's optimum with the sensitivity
    to ``δ`` (:func:`_jacobian` with ``split``) as one more column: at the
    optimum the other parameters' gradient is zero, so the step is the
    linearised least-squares estimate of ``δ`` with everything else refitted
    with it. Its standard error is the sandwich of ``δ`` alone with the other
    parameters partialled out (Frisch-Waugh-Lovell): the efficient score
    ``s_δ − A_δθ A_θθ⁻¹ s_θ`` of each fix and the Schur complement
    ``A_δδ − A_δθ A_θθ⁻¹ A_θδ`` into :func:`~paratrooper.logs.covariance.sandwich`,
    the same number as the full sandwich's for any kernel applied alike, but
    its prewhitening is then of one series, not of ten nearly collinear ones.
    """
    a, scores = _normal_terms(jacobian, residual, data.sigma, p + 1)
    try:
        projection = np.linalg.solve(a[:p, :p], a[:p, p])
    except np.linalg.LinAlgError:
        return None, None
    efficient = scores[:, p] - scores[:, :p] @ projection
    schur = float(a[p, p] - a[:p, p] @ projection)
    if not schur > 0:
        return None, None
    covariance, _ = sandwich(np.array([[schur]]), efficient[:, None])
    return float(-efficient.sum() / schur), stderrs(covariance, 1)[0]


def _banded_reasons(knots: Sequence[float], north: Sequence[Estimate], east: Sequence[Estimate]) -> tuple[str, ...]:
    """Why a banded wind is not a wind profile: a band above :data:`MAX_WIND`, or shear beyond :data:`MAX_SHEAR`."""
    reasons = []
    fastest = max(math.hypot(n.value, e.value) for n, e in zip(north, east, strict=True))
    if fastest > MAX_WIND:
        reasons.append(f"a band's wind is {fastest:.1f} m/s, more than {MAX_WIND:g} m/s")
    worst = 0.0
    for i in range(len(knots) - 1):
        dz = knots[i + 1] - knots[i]
        for a, b in ((north[i], north[i + 1]), (east[i], east[i + 1])):
            err = math.hypot(a.stderr or 0.0, b.stderr or 0.0)
            worst = max(worst, (abs(b.value - a.value) - 2.0 * err) / dz)
    if worst > MAX_SHEAR:
        reasons.append(
            f"neighbouring bands differ by {worst:.3f} m/s per metre beyond two standard errors, more than the "
            f"{MAX_SHEAR:g} 1/s winds aloft shear by: the jumper's own motion read as wind"
        )
    return tuple(reasons)


# -- the fit ------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Setup:
    """What every model of one fit shares: gravity [m/s²], the density's altitudes [m], the solver's limits, its runs."""

    gravity: float
    heights: tuple[float, float]
    max_time: float
    max_iter: int
    jobs: SolveGroup = field(default_factory=SolveGroup, compare=False)

    def session(self, what: str) -> GekkoSession:
        """A GEKKO session of this fit, in its group: an IMODE 5 estimation (squared error)."""
        options = GekkoOptions(
            imode=5,
            nodes=NODES,
            tolerance=TOLERANCE,
            max_time=self.max_time,
            max_iter=self.max_iter,
            ev_type=2,
            check_measurements=False,  # the fixes come all at once, in the model's data
            time_shift=0,  # the varying fit starts from the constant fit's answer, over the same horizon
        )
        return GekkoSession(options, label=what, group=self.jobs)

    @property
    def bounds(self) -> dict[str, tuple[float, float]]:
        """The fitted velocities' bounds over the density's altitudes (:func:`velocity_bounds`) [m/s]."""
        return velocity_bounds(self.heights[1])


def velocity_bounds(top: float) -> dict[str, tuple[float, float]]:
    """The lowest and highest velocity of a fitted free fall, by channel [m/s].

    Each horizontal component is within the fastest an aircraft drops a
    jumper at (the scenario's ``aircraft_speed``,
    :data:`paratrooper.validation.LIMITS`): a body with drag and no lift
    only slows from it toward the wind. The fall is at most the fastest a
    body falls at `top` (:func:`paratrooper.logs.tracks.fastest_fall`,
    which grows with the altitude), and rises no faster than a climbing
    aircraft (the lowest ``exit_descent_rate``).

    Parameters
    ----------
    top : float
        The highest altitude the fitted model may reach [m].

    Returns
    -------
    dict of str to (float, float)
        ``vel_north``, ``vel_east`` and ``vel_down`` (positive down).
    """
    horizontal = LIMITS["aircraft_speed"].high
    return {
        "vel_north": (-horizontal, horizontal),
        "vel_east": (-horizontal, horizontal),
        "vel_down": (LIMITS["exit_descent_rate"].low, float(fastest_fall(top))),
    }


@dataclass(frozen=True)
class _Data:
    """The fixes of a segment, as the model sees them (time from the segment's start)."""

    t0: float
    tau: np.ndarray
    values: dict[str, np.ndarray]
    sigma: dict[str, float]
    origin: dict[str, float]
    accuracy: dict[str, np.ndarray] = field(default_factory=dict)
    #: Whether the fixes state their accuracy, by column (``vAcc``, ``sAcc``).
    stated: dict[str, bool] = field(default_factory=dict)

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
    band_height: float | str | None = "auto",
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
        The last seconds of the free fall whose fixes are left out of the fit
        and predicted [s]: the fixes after ``t_end - holdout``. What is left
        must be at least :data:`MIN_DURATION` and :data:`MIN_FIXES` fixes,
        and at least one fix must be held out; 0 holds out none.
    band_height : float, "auto" or None
        Height of the altitude bands of the banded wind [m], at most: the
        fitted altitudes are split evenly into the fewest bands no taller
        (:func:`check_band_height` says which heights a free fall takes,
        and a height given that it does not take is refused); None fits no
        banded wind; ``"auto"`` (the default) :data:`BAND_HEIGHT` where the
        free fall takes it, and no banded wind where it is too short or too
        sparse for it (as the command line's default).
    varying : bool
        Also fit a drag that changes with time (True or False).
    gravity : float
        Gravitational acceleration [m/s²].
    stderr : bool
        Compute the standard errors (True or False; the sensitivities take a
        second or so).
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
    TypeError
        If `track` is not a :class:`~paratrooper.logs.tracks.Track` (a
        :class:`~paratrooper.logs.phases.JumpPhases` is not one:
        :func:`segment` gives the times from it).
    ParameterError
        If an argument is invalid, or the free fall lies outside the log or
        starts before its first fix (naming ``t_start`` or ``t_end``, with the
        log's times: :func:`check_within`), or the holdout leaves
        too little of a free fall long enough to fit, or holds out no fix
        (naming ``holdout``), or the band height gives fewer than two bands or
        bands of fewer than :data:`MIN_BAND_FIXES` fixes (naming ``band_height``).
    FitError
        If the free fall is shorter than :data:`MIN_DURATION` or has fewer
        than :data:`MIN_FIXES` fixes, whatever is held out, or the log has no
        horizontal positions and velocities; or if the constant fit is no
        jump's motion (:func:`_check_physical`: a velocity at its bound, a
        start faster than an aircraft or the fastest fall, or a start the
        equations of motion do not carry to the second fix), naming the log.
    SolveError
        If a GEKKO solve fails; nothing is returned and no run folder is left.
    """
    began = _time.perf_counter()
    check_track(track)
    auto = isinstance(band_height, str) and band_height == "auto"
    if isinstance(band_height, str) and not auto:
        raise ParameterError("band_height", f"must be a height [m], 'auto' or None, got {band_height!r}")
    # the numbers as floats from here: a Fraction mass was kept (the JSON could not write it), a float16 one
    # computed the drag area in half precision
    t_start, t_end, mass, holdout, checked_band, gravity = _check(
        t_start, t_end, mass, holdout, None if isinstance(band_height, str) else band_height, gravity
    )
    band_height = "auto" if auto else checked_band
    from paratrooper.validation import check_limited, check_whole

    max_time = check_limited("max_time", max_time)
    check_whole("max_iter", max_iter)
    check_whole("workers", workers)
    varying, stderr = check_switch("varying", varying), check_switch("stderr", stderr)
    check_within(track, t_start, t_end)
    check_falling(track, t_start, t_end)
    if not track.has_horizontal:
        raise FitError(
            "the log has no horizontal positions and velocities (lat, lon, velN, velE): the wind cannot be fitted"
        )
    contradicted = horizontal_mismatch(track)
    if contradicted is not None:
        # measured: J3 with velN and velE exchanged solved to the time limit (5 min) and failed
        raise FitError(
            f"{track.source}: {contradicted.message}: the wind cannot be fitted to them; correct the columns, "
            "or remove velN and velE to have the horizontal velocity taken from the positions"
        )
    fit_end = _fit_end(track, t_start, t_end, holdout)
    if auto:
        height, _ = default_bands(track, t_start, t_end, holdout)
    else:
        height = None if band_height is None else float(band_height)
        if height is not None:
            check_band_height(track, t_start, t_end, height, holdout)
    data = _data(track, t_start, fit_end)
    heights = _density_range(track.altitude[(track.t >= t_start) & (track.t <= t_end)])
    setup = _Setup(gravity=gravity, heights=heights, max_time=max_time, max_iter=max_iter)
    guess = _guess(data, gravity)
    knots = _knots(data.values["altitude"], height) if height is not None else []
    # From the constant fit on, the sensitivities, the holdout's prediction and the banded fit (numbers,
    # in scipy) run beside the fit of a varying drag (a GEKKO solve in its own apm process).
    pool: Executor = ThreadPoolExecutor(max_workers=workers - 1) if workers > 1 else _InThisThread()
    started: list[Future] = []
    with pool:
        pool.submit(_load_integrator)  # beside the constant fit's apm, which leaves this thread waiting
        try:
            with _Estimator(data, guess, setup) as estimator:
                const = estimator.constant()
                theta = np.array(
                    [const["k"], const["wind_north"], const["wind_east"], *(const["initial"][c] for c in CHANNELS)]
                )
                _check_physical(data, const["model"], theta, setup, track.source)
                jacobian_job = pool.submit(_jacobian, data, theta, (), setup, True) if stderr else None
                held_job = (
                    pool.submit(_predict, track, data, theta, const["model"], t_end, setup) if holdout > 0 else None
                )
                banded_job = None
                if len(knots) >= 2:  # as check_band_height asks; their centres are one band apart
                    banded_job = pool.submit(_banded_fit, data, theta, knots, knots[1] - knots[0], setup, stderr)
                started += [job for job in (jacobian_job, held_job, banded_job) if job is not None]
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
        covariance, lags = _covariance(jacobian, residual, data.sigma, theta.size)
    errors = stderrs(covariance, theta.size)
    k = Estimate(float(theta[0]), errors[0])
    checks = _checks(data, residual, theta, jacobian, gravity)
    reasons = adequacy(checks, data.stated)
    if banded_fit is not None:
        banded_fit = replace(
            banded_fit,
            adequate=not (reasons or banded_fit.reasons),
            reasons=(("the constant fit does not describe the free fall",) if reasons else ()) + banded_fit.reasons,
        )
    return FitResult(
        adequate=not reasons,
        reasons=reasons,
        checks=checks,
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
        files=track_files(track),
    )


#: The channels as a refusal names them, and their units.
_CHANNEL_NAMES = {
    "north": ("position north", "m"),
    "east": ("position east", "m"),
    "altitude": ("altitude", "m"),
    "vel_north": ("velocity north", "m/s"),
    "vel_east": ("velocity east", "m/s"),
    "vel_down": ("vertical speed", "m/s"),
}


def _check_physical(data: _Data, model: dict[str, np.ndarray], theta: np.ndarray, setup: _Setup, source: str) -> None:
    """Refuse a constant fit that is no jump's motion, before its standard errors and the other fits.

    Parameters
    ----------
    data : _Data
        The fitted fixes.
    model : dict of str to numpy.ndarray
        The fitted model at the fixes, per channel.
    theta : numpy.ndarray
        The fitted parameters (drag, wind, the state at the first fix), as :func:`_simulate` takes them.
    setup : _Setup
        The fit's gravity and bounds.
    source : str
        The log, as the refusal names it.

    Raises
    ------
    FitError
        If a fitted velocity ends at its bound (:func:`velocity_bounds`;
        within one standard deviation of a fix, where the fixes no longer tell
        it from the bound); if the fitted start moves faster horizontally than
        an aircraft drops a jumper, or falls faster than the fastest fall at
        its altitude; or if that start, flown to the second fix by the
        equations of motion, misses the fitted state there by more than
        :data:`MAX_FIRST_STEP_MISS` standard deviations: a solution of the
        solver's first interval, not of the motion (module notes).
    """
    fitted = f"the fit of {str(source)!r}"
    at = f"at t = {data.t0 + data.tau[0]:.1f} s"
    for c, (low, high) in setup.bounds.items():
        values, sigma = model[c], data.sigma[c]
        reached = (values >= high - sigma) | (values <= low + sigma)
        if reached.any():
            i = int(np.argmax(reached))
            upper = bool(values[i] >= high - sigma)
            if c != "vel_down":
                why = f"an aircraft drops a jumper at {high:g} m/s at most (aircraft_speed)"
            elif upper:
                why = f"no body falls faster at {setup.heights[1]:.0f} m (the fastest fall there)"
            else:
                why = f"a climbing aircraft rises at {-low:g} m/s at most (exit_descent_rate)"
            raise FitError(
                f"{fitted} ends at a bound of a jump's motion: its {_CHANNEL_NAMES[c][0]} reaches "
                f"{high if upper else low:+.1f} m/s at t = {data.t0 + data.tau[i]:.1f} s, and {why}: "
                "the fixes are no free fall the model can fit"
            )
    start = {c: float(model[c][0]) for c in CHANNELS}
    speed = math.hypot(start["vel_north"], start["vel_east"])
    fastest_aircraft = LIMITS["aircraft_speed"].high
    if speed > fastest_aircraft:
        raise FitError(
            f"{fitted} starts {at} at {speed:.1f} m/s horizontally, faster than an aircraft drops a jumper "
            f"(aircraft_speed at most {fastest_aircraft:g} m/s): the fixes are no free fall the model can fit"
        )
    fastest = float(fastest_fall(float(np.clip(start["altitude"], ISA_LOW, ISA_HIGH))))
    if start["vel_down"] > fastest:
        raise FitError(
            f"{fitted} starts {at} falling at {start['vel_down']:.1f} m/s at {start['altitude']:.0f} m, faster than "
            f"the fastest fall there ({fastest:.1f} m/s): the fixes are no free fall the model can fit"
        )
    flown = _simulate(data.tau[:2], [theta], setup.gravity, stopped=setup.jobs.stopped)[0]
    miss = {c: abs(float(flown[c][1] - model[c][1])) / data.sigma[c] for c in CHANNELS}
    worst = max(CHANNELS, key=lambda c: miss[c])
    if miss[worst] > MAX_FIRST_STEP_MISS:
        name, unit = _CHANNEL_NAMES[worst]
        raise FitError(
            f"{fitted} starts from no state of its own motion: its state {at}, flown by the equations of motion "
            f"to the next fix, misses the fitted {name} there by {miss[worst] * data.sigma[worst]:.1f} {unit} "
            f"({miss[worst]:.0f} times the fixes' accuracy, at most {MAX_FIRST_STEP_MISS:g}): the solver stopped "
            "on a solution of its first interval that is not the motion's"
        )


def _load_integrator() -> None:
    """Import scipy's integrator (:func:`_simulate`'s), so that a fit's worker thread can do it while ``apm`` runs.

    ``scipy.integrate`` brings ``scipy.special``, ``scipy.optimize`` and
    ``scipy.sparse`` with it: 0.6 to 0.8 s of CPU on the shared machine,
    more than a third of the constant fit's ``apm`` solve, during which the
    calling thread only waits.
    """
    import scipy.integrate  # noqa: F401


class _InThisThread(Executor):
    """An executor that runs each job at once in the calling thread (a fit with ``workers=1``)."""

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # raised where the result is asked for, as in a pool (Ctrl-C is raised at once)
            future.set_exception(exc)
        return future


def check_holdout(track: Track, t_start: float, t_end: float, holdout: float) -> None:
    """Refuse a `holdout` [s] the free fall from `t_start` to `t_end` [s] cannot take, before any solve (:func:`_fit_end`'s rule).

    A free fall too short to fit at all is left to :func:`fit_freefall`, which says so.
    """
    try:
        _fit_end(track, t_start, t_end, holdout)
    except FitError:
        return


def _fit_end(track: Track, t_start: float, t_end: float, holdout: float) -> float:
    """The end of the fitted fixes [s]: the free fall's end less the `holdout` [s], which holds out the fixes after it.

    Raises
    ------
    FitError
        If the free fall itself is too short to fit: under :data:`MIN_DURATION`
        or :data:`MIN_FIXES` fixes.
    ParameterError
        Naming ``holdout``, if the fall is long enough but what the holdout
        leaves is not, or if the holdout holds out no fix.
    """
    from paratrooper.validation import counted

    fixes = track.t[(track.t >= t_start) & (track.t <= t_end)]
    _check_duration(t_start, t_end)
    if fixes.size < MIN_FIXES:
        raise FitError(
            f"the free fall has {counted(fixes.size, 'valid fix', 'valid fixes')}: at least {MIN_FIXES} are needed"
        )
    fit_end = t_end - holdout
    left = fixes[fixes <= fit_end]
    if fit_end - t_start < MIN_DURATION or left.size < MIN_FIXES:
        raise ParameterError(
            "holdout",
            f"must leave at least {MIN_DURATION:g} s and {MIN_FIXES} fixes of the {t_end - t_start:.1f}-s free fall "
            f"({counted(fixes.size, 'fix', 'fixes')}) to fit, got {holdout:g} s, which leaves "
            f"{max(fit_end - t_start, 0.0):.1f} s ({counted(left.size, 'fix', 'fixes')})",
        )
    if holdout > 0.0 and left.size == fixes.size:
        raise ParameterError(
            "holdout",
            f"holds out no fix: the free fall's last fix is {t_end - fixes[-1]:.2f} s before its end, got {holdout:g} s",
        )
    return fit_end


def _check_duration(t_start: float, t_end: float, deploy_t: float | None = None) -> None:
    """Refuse a free fall from `t_start` to `t_end` [s] shorter than :data:`MIN_DURATION`: the one rule of a fall too short.

    `deploy_t` [s], when the window was made from a jump's deploy
    (:func:`segment`), is said too: the window leaves out the
    :data:`DEPLOY_MARGIN` before it, and a deploy closer than that to the
    exit leaves nothing to fit.

    Raises
    ------
    FitError
        If the free fall is too short to fit.
    """
    if t_end - t_start >= MIN_DURATION:
        return
    fitted = f"{max(t_end - t_start, 0.0):.1f} s of free fall"
    if deploy_t is not None:
        fitted += (
            f" to fit ({deploy_t - t_start:.1f} s from the exit to the deploy, less the {DEPLOY_MARGIN:g} s before it)"
        )
    raise FitError(f"the free fall is too short to fit: {fitted}, at least {MIN_DURATION:g} s are needed")


def _check(
    t_start: float, t_end: float, mass: float | None, holdout: float, band_height: float | None, gravity: float
) -> tuple[float, float, float | None, float, float | None, float]:
    """The fit's numbers, checked, as floats (None kept)."""
    from paratrooper.validation import check_limited, check_number

    t_start = check_number("t_start", t_start, "s")
    t_end = check_number("t_end", t_end, "s", low=t_start)
    if mass is not None:
        mass = check_limited("mass", mass)
    holdout = check_number("holdout", holdout, "s", low=0.0, low_inclusive=True)
    if band_height is not None:
        band_height = check_limited("band_height", band_height)
    return t_start, t_end, mass, holdout, band_height, check_limited("gravity", gravity)


def check_within(track: Track, t_start: float, t_end: float) -> None:
    """Refuse a flight from `t_start` to `t_end` [s] that is not within the log: the one rule of both fits' times.

    The free fall's (:func:`fit_freefall`) and the canopy flight's
    (:func:`~paratrooper.logs.canopy_fit.fit_canopy_flight`). Times beyond
    the log are a caller's mistake, not a flight the log is too poor to fit:
    a :class:`ParameterError` naming the time, not a :class:`FitError` of
    "0 valid fixes". A start before the log's first fix would take in what
    the log holds from its start (the climb in the aircraft), which no free
    fall is, and leave the fit to solve to its time limit and fail. An end
    after the log's last fix is the flight to the log's end.

    Raises
    ------
    ParameterError
        Naming ``track`` if it has no fixes, ``t_start`` (at or after the
        log's last fix, or before its first) or ``t_end`` (at or before the
        log's first fix), with the log's times.
    """
    if track.size == 0:  # a track cut to nothing (Track.between of no fix): its times were an IndexError
        raise ParameterError("track", "has no fixes: give a track holding the flight to fit")
    first, last = float(track.t[0]), float(track.t[-1])
    span = f"the log's fixes run from t = {first:.1f} to {last:.1f} s"
    if t_start >= last:
        raise ParameterError("t_start", f"must be before the log's last fix: {span}, got {t_start:g} s")
    if t_end <= first:
        raise ParameterError("t_end", f"must be after the log's first fix: {span}, got {t_end:g} s")
    if t_start < first:
        raise ParameterError("t_start", f"must be at or after the log's first fix: {span}, got {t_start:g} s")


#: The longest a free fall's first fixes keep a vertical speed under 1 m/s [s]: a body out of an aircraft falls
#: faster within 0.1 s (g), out of one climbing at 5 m/s within a second, a wingsuit's exit within the exit
#: test's window (:data:`paratrooper.logs.phases.EXIT_WINDOW`).
NOT_FALLING = 2.5


def check_falling(track: Track, t_start: float, t_end: float) -> None:
    """Refuse a span from `t_start` to `t_end` [s] that holds more than a free fall: the flight before or after it.

    A free fall's fixes before its peak speed do not keep from falling for
    more than :data:`NOT_FALLING` in all (the aircraft's climb or level
    flight before the exit), nor do its fixes slow after their peak to canopy flight (a speed
    under half the peak's and under
    :data:`paratrooper.logs.phases.CANOPY_SPEED`, as the phases tell it:
    past the deploy), and reach at least that speed (a span under the
    canopy alone has no free fall). A span from the climb to the deploy, or
    from the exit to the log's end, solved to the time limit (300 s) and
    failed.

    Raises
    ------
    ParameterError
        ``t_start`` for first fixes that do not fall or a span that never
        moves as fast as a free fall, ``t_end`` for canopy flight, with where.
    """
    from paratrooper.logs.phases import CANOPY_SPEED, SLOWEST_FALL

    inside = (track.t >= t_start) & (track.t <= t_end)
    t, vd = track.t[inside], track.vel_down[inside]
    if t.size < 2:
        return  # too few to fit at all: fit_freefall says so
    horizontal = track.horizontal_speed
    speed = vd if horizontal is None else np.hypot(vd, horizontal[inside])
    peak = int(np.argmax(speed))
    # from rest, the slowest free fall moves at the canopy's fastest within this long, with the still time allowed
    # before it: a span under the canopy (whose swoop may be as fast at its end) was solved for 10 to 18 s, then
    # refused at a bound, or fitted with a drag fifty times a body's
    reach = NOT_FALLING + time_to_speed(0.0, CANOPY_SPEED, SLOWEST_FALL, STANDARD_GRAVITY)
    fast = np.flatnonzero(speed >= CANOPY_SPEED)
    # each fix's time to the next, none across a recording gap: what the fall did in one is not shown
    dt = np.where(np.append(gap_steps(t), False), 0.0, np.diff(t, append=t[-1]))
    shown_time = float(np.sum(dt[: fast[0]])) if fast.size else math.inf
    if shown_time > reach:
        took = (
            f"move at {speed[peak]:.1f} m/s at most"
            if not fast.size
            else f"take {shown_time:.1f} s of fixes to move at {CANOPY_SPEED:g} m/s"
        )
        raise ParameterError(
            "t_start",
            f"the fixes from t = {t[0]:.1f} s {took}, where a free fall does within {reach:.1f} s of its exit: "
            "they start under a canopy, not at an exit",
        )
    # the time before the peak spent not falling (a wingsuit's flare before its deploy comes after it)
    still = vd[: peak + 1] < 1.0
    still_time = float(np.sum(dt[: peak + 1][still]))
    if still_time > NOT_FALLING:
        k = int(np.flatnonzero(still)[-1])
        raise ParameterError(
            "t_start",
            f"the fixes up to t = {t[k]:.1f} s do not fall for {still_time:.1f} s in all (under 1 m/s down): a free "
            "fall starts at its exit",
        )
    canopy = np.flatnonzero((speed[peak:] < 0.5 * speed[peak]) & (speed[peak:] < CANOPY_SPEED))
    if canopy.size:
        k = peak + int(canopy[0])
        raise ParameterError(
            "t_end",
            f"the fixes from t = {t[k]:.1f} s fly under a canopy (at {speed[k]:.1f} m/s, under half the peak "
            f"{speed[peak]:.1f}): a free fall ends at its deploy",
        )


def _data(track: Track, t_start: float, t_end: float) -> _Data:
    """The fixes in ``[t_start, t_end]`` and the channels' weights."""
    part = track.between(t_start, t_end)
    values = {c: np.asarray(getattr(part, c), dtype=float) for c in CHANNELS}
    # horizontal positions from the segment's first fix: the solver scales its variables
    # by their starting values, and kilometres of offset would swamp metres of fit
    origin = {"north": float(values["north"][0]), "east": float(values["east"][0])}
    values["north"] = values["north"] - origin["north"]
    values["east"] = values["east"] - origin["east"]
    sigma = _sigma(part)
    return _Data(
        t0=float(part.t[0]),
        tau=part.t - part.t[0],
        values=values,
        sigma=sigma,
        origin=origin,
        accuracy={
            "altitude": _accuracy(part.v_acc, 1.0, sigma["altitude"], 0.3),
            "vel_down": _accuracy(part.s_acc, math.sqrt(3.0), sigma["vel_down"], 0.05),
        },
        stated={"vAcc": bool(np.isfinite(part.v_acc).any()), "sAcc": bool(np.isfinite(part.s_acc).any())},
    )


def _accuracy(stated: np.ndarray, share: float, default: float, floor: float) -> np.ndarray:
    """Each fix's stated accuracy of one axis (`stated` over `share`, at least `floor`), `default` where none is stated."""
    values = np.asarray(stated, dtype=float) / share
    return np.where(np.isfinite(values), np.maximum(values, floor), default)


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


def _motion(m: Any, states: dict[str, Any], k: Any, wind: tuple[Any, Any], setup: _Setup) -> None:
    """The package's equations of motion per unit mass, with ``c = ½·ρ(y)·k`` (ISA density at the altitude).

    The density is the package's standard atmosphere on the model
    (:meth:`~paratrooper.physics.atmosphere.StandardAtmosphere.declare`): the
    closed form of the one ICAO layer a free fall below 11 km stays in, a
    cubic spline over the fall's altitudes otherwise.
    """
    rho = StandardAtmosphere().declare(m, states["altitude"], span=setup.heights)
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
        speed=False,  # the fit reads the states only
    )


def _measured_states(m: Any, data: _Data, bounds: dict[str, tuple[float | None, float | None]]) -> dict[str, Any]:
    """The state variables as CVs carrying the fixes (``FSTATUS = 1``), free at the first point.

    The channels of `bounds` are held within them as the CVs' ``LOWER`` and
    ``UPPER`` (None: no bound): the velocities within :func:`velocity_bounds`,
    the altitude below the top of the density's span.
    """
    states: dict[str, Any] = {}
    for c in CHANNELS:
        values = data.values[c]
        name = "vel_up" if c == "vel_down" else c
        bound: tuple[float | None, float | None] = bounds.get(c, (None, None))
        if c == "vel_down":  # the model's vertical velocity is upward
            low, high = bound
            bound = (None if high is None else -high, None if low is None else -low)
        cv = m.CV(value=-values if c == "vel_down" else values, fixed_initial=False, lb=bound[0], ub=bound[1])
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
        with self._session.closed_on_error():
            m.time = data.tau
            # the altitude below the top of the density's span: above it the ISA's power law has a negative base,
            # and a start short of the terminal speed sent IPOPT's first steps there (J4's first 13 s diverged).
            # No lower bound: the synthetic logs of seeds 118 and 133 then ran to the time limit
            self.states = _measured_states(m, data, {**setup.bounds, "altitude": (None, setup.heights[1])})
            self.q = _fv(m, 1.0, *RELATIVE_BOUNDS)
            self.r = m.MV(value=1.0, lb=RELATIVE_BOUNDS[0], ub=RELATIVE_BOUNDS[1])
            self.r.STATUS = 0
            self.r.DCOST = 1.0 / MOVE_SCALE**2
            step = spacing(data.tau)
            self.r.MV_STEP_HOR = max(1, round(MOVE_INTERVAL / step))
            self.wind = [_fv(m, guess["wind_north"]), _fv(m, guess["wind_east"])]
            _motion(m, self.states, guess["k"] * self.q * self.r, (self.wind[0], self.wind[1]), setup)

    def __enter__(self) -> _Estimator:
        return self

    def __exit__(self, *exc: object) -> None:
        self._session.close()

    def _solve(self, what: str) -> dict[str, np.ndarray]:
        _reload(self.states, self.data)
        self._session.solve(what=what)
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
    data: _Data, const: np.ndarray, knots: Sequence[float], band_height: float, setup: _Setup, stderr: bool
) -> BandedWind:
    """Constant drag and a wind per band, by Gauss-Newton from the constant fit `const` (its parameter vector).

    The model is the constant fit's with a wind table over the band centres
    (:func:`_simulate`);
    every step solves the weighted linear least-squares problem of the
    sensitivities (:func:`_sensitivities`, the same forward differences that
    give the standard errors), halved until the weighted sum of squares falls,
    until a step moves no parameter by more than :data:`BANDED_STEP` of its
    scale. Started from the constant fit, where the band winds all equal its
    wind, it converges in 3 to 6 steps on the shared logs; the standard errors
    come from the sensitivities at the optimum.

    Notes
    -----
    It replaced a GEKKO estimation of its own (IMODE 5, 28 to 31 IPOPT
    iterations from a cold start: 3.7 to 5.6 s of ``apm``, the largest part
    of a fit). Its band winds are within 0.3 of their standard errors of that
    fit's on J6 of the shared logs (the wind is taken at the model's altitude
    here, at the logged one there), its residual RMS 12.83 m against 12.87 m.
    """
    n = len(knots)
    theta = np.concatenate([[const[0]], np.full(n, const[1]), np.full(n, const[2]), const[3:]])
    weight = {c: 1.0 / data.sigma[c] for c in CHANNELS}

    def cost(model: dict[str, np.ndarray]) -> float:
        return float(sum(np.sum(((data.values[c] - model[c]) * weight[c]) ** 2) for c in CHANNELS))

    model, jac = _sensitivities(data, theta, knots, setup)
    converged = False
    for _ in range(BANDED_MAX_STEPS):
        rows = np.vstack([jac[c] * weight[c] for c in CHANNELS])
        rhs = np.concatenate([(data.values[c] - model[c]) * weight[c] for c in CHANNELS])
        scale = np.linalg.norm(rows, axis=0)
        scale[scale == 0.0] = 1.0
        step = np.linalg.lstsq(rows / scale, rhs, rcond=None)[0] / scale
        if np.max(np.abs(step) * scale) < BANDED_STEP:
            converged = True
            break
        before = cost(model)
        for halving in range(BANDED_HALVINGS):
            trial = theta + step
            trial[0] = max(trial[0], RELATIVE_BOUNDS[0] * const[0])
            # the full step is nearly always taken: fly it with its sensitivities, which the next step
            # needs, rather than alone and then again; a halved one alone, as it is more often refused
            if halving == 0:
                moved, moved_jac = _sensitivities(data, trial, knots, setup)
            else:
                moved, moved_jac = (
                    _simulate(data.tau, [trial], setup.gravity, knots, stopped=setup.jobs.stopped)[0],
                    None,
                )
            if cost(moved) < before:
                break
            step = 0.5 * step
        else:
            break
        theta = trial
        model, jac = (moved, moved_jac) if moved_jac is not None else _sensitivities(data, theta, knots, setup)
    residual = {c: model[c] - data.values[c] for c in CHANNELS}
    errors: list[float | None] = [None] * theta.size
    if stderr:
        covariance, _ = _covariance(jac, residual, data.sigma)
        errors = stderrs(covariance, theta.size)
    north = tuple(Estimate(float(theta[1 + i]), errors[1 + i]) for i in range(n))
    east = tuple(Estimate(float(theta[1 + n + i]), errors[1 + n + i]) for i in range(n))
    reasons = _banded_reasons(knots, north, east)
    if not converged:
        reasons += (
            f"its Gauss-Newton steps did not settle within {BANDED_MAX_STEPS} steps of {BANDED_HALVINGS} halvings: "
            "the values are the last step's, not an optimum",
        )
    return BandedWind(
        altitude=tuple(knots),
        north=north,
        east=east,
        drag_area_per_mass=Estimate(float(theta[0]), errors[0]),
        rms=_rms(residual),
        band_height=band_height,
        adequate=not reasons,
        reasons=reasons,
    )


def _rms(residual: dict[str, np.ndarray]) -> dict[str, float]:
    out = {c: float(np.sqrt(np.mean(residual[c] ** 2))) for c in CHANNELS}
    out["vertical_speed"] = out["vel_down"]
    return out


# -- sensitivities and covariance ---------------------------------------------------------------------


def _band_wind(values: np.ndarray, knots: np.ndarray) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The winds of copies with band values: a function of their altitudes [m] giving each copy's wind toward north and east [m/s].

    `values` (copies, 2·bands) holds each copy's band values, north then
    east, at `knots` [m], linear between them and held beyond. The two
    values around each altitude are taken directly, not through a matrix of
    weights over every band: the integrator asks at every stage of every
    step, and this is most of its right-hand side.
    """
    n = knots.size
    if n == 1:
        constant = (values[:, 0], values[:, 1])
        return lambda altitude: constant
    flat = np.ascontiguousarray(values, dtype=float).ravel()
    first = np.arange(values.shape[0]) * values.shape[1]  # where each copy's values start in `flat`
    widths = np.diff(knots)

    def at(altitude: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        j = np.minimum(np.maximum(np.searchsorted(knots, altitude, side="right") - 1, 0), n - 2)
        f = np.minimum(np.maximum((altitude - knots[j]) / widths[j], 0.0), 1.0)
        g = 1.0 - f
        i = first + j
        return flat[i] * g + flat[i + 1] * f, flat[i + n] * g + flat[i + n + 1] * f

    return at


def _start(value: Any) -> float:
    """The starting value of a number or of a GEKKO FV."""
    if isinstance(value, (int, float, np.floating)):
        return float(value)
    return float(next(iter(value.value)))


def _simulate(
    tau: np.ndarray,
    thetas: Sequence[np.ndarray],
    gravity: float,
    knots: Sequence[float] = (),
    split: float | None = None,
    splits: Sequence[bool] = (),
    stopped: Any = None,
) -> list[dict[str, np.ndarray]]:
    """Fly each parameter vector from ``tau[0]`` and give its channels at the times `tau` [s].

    `stopped` (a :class:`threading.Event`, the fit's :class:`~paratrooper.gekko.session.SolveGroup`'s)
    set ends it with :class:`~paratrooper.gekko.session.Stopped` before it
    integrates: the banded fit and the sensitivities run in threads, which
    a Ctrl-C cannot interrupt, for minutes on a log that fits badly.

    A vector is ``[k, wind..., north₀, east₀, altitude₀, vel_north₀, vel_east₀, vel_down₀]``,
    the wind being ``(north, east)`` or, with band centres `knots` [m], the north
    values then the east values there, linear between them in the altitude and
    held beyond (:func:`_band_wind`, at the model's altitude).
    The copies whose `splits` entry is true fly with ``k·(1 + SPLIT_STEP)`` after
    the time `split` [s].

    Notes
    -----
    The right-hand side is :func:`~paratrooper.physics.equations.point_mass_rates`
    per unit mass with ``c = ½·ρ(h)·k`` and the ISA density, the equations the
    GEKKO models declare (:func:`_motion`); the copies are one system of ``6·n``
    states, integrated by scipy's DOP853 at :data:`SIMULATION_RTOL`, so that one
    integration serves them all. It replaced GEKKO simulations (IMODE 7) of the
    copies on a 1-s grid, interpolated to the fixes, which cost 0.9 to 2.5 s of
    ``apm`` per fit and, through that interpolation, understated the drag's
    standard error by up to a tenth (see the documentation's "Speed").
    """
    from scipy.integrate import solve_ivp

    if stopped is not None and stopped.is_set():
        from paratrooper.gekko.session import Stopped

        raise Stopped("fit: stopped")
    table = np.asarray(thetas, dtype=float)
    count = table.shape[0]
    nw = table.shape[1] - 7
    values = table[:, 1 : 1 + nw]
    start = table[:, 1 + nw :]
    # the state (x, y, z, vx, vy, vz) of point_mass_rates: north, altitude, east and their rates
    y0 = np.concatenate([start[:, 0], start[:, 2], start[:, 1], start[:, 3], -start[:, 5], start[:, 4]])
    k_before = table[:, 0]
    flagged = np.zeros(count, dtype=bool)
    flagged[: len(splits)] = np.asarray(splits, dtype=bool)
    k_after = np.where(flagged, k_before * (1.0 + SPLIT_STEP), k_before)
    atmosphere = StandardAtmosphere()
    lowest = ISA_LAYERS[0]
    # a fall that starts in the lowest layer stays in it: its law, without the layer search at every step
    in_lowest = float(np.max(start[:, 2])) < lowest.top_altitude

    def density(h: np.ndarray) -> Any:
        return layer_density(h, lowest, np) if in_lowest else atmosphere.density(h)

    constant = (values[:, 0], values[:, 1])
    wind_at = _band_wind(values, np.asarray(knots, dtype=float)) if knots else None

    def rates(t: float, y: np.ndarray, k: np.ndarray) -> np.ndarray:
        state = y.reshape(6, count)
        wind = constant if wind_at is None else wind_at(state[1])
        drag = 0.5 * density(state[1]) * k
        return np.concatenate(point_mass_rates(np, state, mass=1.0, gravity=gravity, drag=drag, wind=wind))

    t0, t1 = float(tau[0]), float(tau[-1])
    pieces = [(t0, t1, k_before, tau >= t0)]
    if split is not None and flagged.any() and t0 < split < t1:
        pieces = [(t0, split, k_before, tau <= split), (split, t1, k_after, tau > split)]
    out = np.empty((6 * count, tau.size))
    y = y0
    for a, b, k, inside in pieces:
        times = tau[inside]
        if times[-1] < b:
            times = np.append(times, b)  # the state at the piece's end starts the next one
        run = solve_ivp(
            rates, (a, b), y, method="DOP853", t_eval=times, rtol=SIMULATION_RTOL, atol=SIMULATION_ATOL, args=(k,)
        )
        if not run.success:
            raise SolveError(f"the simulation of the fitted free fall failed: {run.message}")
        out[:, inside] = run.y[:, : int(np.count_nonzero(inside))]
        y = run.y[:, -1]
    state = out.reshape(6, count, tau.size)
    return [
        {
            "north": state[0, i],
            "east": state[2, i],
            "altitude": state[1, i],
            "vel_north": state[3, i],
            "vel_east": state[5, i],
            "vel_down": -state[4, i],
        }
        for i in range(count)
    ]


def _steps(theta: np.ndarray, nw: int) -> np.ndarray:
    """Difference steps: 0.1 % of k, 0.01 m/s of wind, 0.01 m and 0.001 m/s of the initial state."""
    return np.concatenate([[1e-3 * abs(theta[0])], np.full(nw, 1e-2), np.full(3, 1e-2), np.full(3, 1e-3)])


def _jacobian(
    data: _Data, theta: np.ndarray, knots: Sequence[float], setup: _Setup, split: bool = False
) -> dict[str, np.ndarray]:
    """d(model channel)/d(theta) at the fixes (:func:`_sensitivities`)."""
    return _sensitivities(data, theta, knots, setup, split)[1]


def _sensitivities(
    data: _Data, theta: np.ndarray, knots: Sequence[float], setup: _Setup, split: bool = False
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The model at the fixes, and d(model channel)/d(theta) there by forward differences of :func:`_simulate`.

    With `split`, one more column: the sensitivity to a relative change ``δ`` of
    the drag from the fix at the middle of the segment on (``k·(1 + δ)``
    in the second half), for :func:`_drag_change`; ``jac["split"]`` is that
    fix's time [s from the segment's start].

    Forward differences are within about 0.1 % of central ones here (measured
    on a 60-s free fall), well inside what a standard error needs, for half
    the simulations.
    """
    nw = 2 * max(len(knots), 1)
    h = _steps(theta, nw)
    tau = data.tau
    thetas = [theta]
    for i in range(theta.size):
        e = np.zeros(theta.size)
        e[i] = h[i]
        thetas.append(theta + e)
    steps = list(h)
    middle = float(tau[int(np.searchsorted(tau, 0.5 * tau[-1]))])
    if split:
        thetas.append(theta)
        steps.append(SPLIT_STEP)
    runs = _simulate(
        tau, thetas, setup.gravity, knots, middle, [False] * (len(thetas) - 1) + [split], stopped=setup.jobs.stopped
    )
    jac: dict[str, np.ndarray] = {}
    for c in CHANNELS:
        jac[c] = np.column_stack([(runs[1 + i][c] - runs[0][c]) / steps[i] for i in range(len(steps))])
    if split:
        jac["split"] = np.array(middle)
    return runs[0], jac


def _covariance(
    jacobian: dict[str, np.ndarray], residual: dict[str, np.ndarray], sigma: dict[str, float], p: int | None = None
) -> tuple[np.ndarray | None, int]:
    """The sandwich covariance of the first `p` columns (default all) of `jacobian`, and its lags.

    ``A = Σ_c J_cᵀ J_c/σ_c²`` and the scores ``Σ_c J_c r_c/σ_c²`` over the channels,
    into :func:`paratrooper.logs.covariance.sandwich`.
    """
    a, scores = _normal_terms(jacobian, residual, sigma, p)
    return sandwich(a, scores)


def _normal_terms(
    jacobian: dict[str, np.ndarray], residual: dict[str, np.ndarray], sigma: dict[str, float], p: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``A = Σ_c J_cᵀ J_c/σ_c²`` and the scores of each fix ``Σ_c J_c r_c/σ_c²`` (n, p)."""
    n, columns = jacobian[CHANNELS[0]].shape
    p = columns if p is None else p
    a = np.zeros((p, p))
    scores = np.zeros((n, p))
    for c in CHANNELS:
        j, w = jacobian[c][:, :p], 1.0 / sigma[c] ** 2
        a += w * j.T @ j
        scores += (w * residual[c])[:, None] * j
    return a, scores


# -- the other fits -----------------------------------------------------------------------------------


def _knots(altitude: np.ndarray, band_height: float) -> list[float]:
    """Band centres over the fitted altitudes, from the bottom up (:func:`band_count` bands)."""
    edges = _band_edges(altitude, band_height)
    return [float(v) for v in 0.5 * (edges[:-1] + edges[1:])]


def _band_counts(altitude: np.ndarray, band_height: float) -> np.ndarray:
    """The fitted fixes in each band of `band_height` [m] (:func:`_band_edges`), from the bottom up."""
    return np.histogram(altitude, _band_edges(altitude, band_height))[0]


def _band_edges(altitude: np.ndarray, band_height: float) -> np.ndarray:
    """The edges of the bands over the fitted altitudes [m], from the bottom up (:func:`band_count` bands)."""
    low, high = float(np.min(altitude)), float(np.max(altitude))
    return np.linspace(low, high, band_count(high - low, band_height) + 1)


def band_count(span: float, band_height: float) -> int:
    """The bands of the banded wind over `span` metres of fitted altitudes: the fewest no taller than `band_height` [m]."""
    return max(1, math.ceil(span / band_height - 1e-9))


def default_bands(track: Track, t_start: float, t_end: float, holdout: float = 0.0) -> tuple[float | None, str | None]:
    """The default band height for the free fall from `t_start` to `t_end` [s]: :data:`BAND_HEIGHT`, and None.

    The default is not asked for: a free fall too short or too sparse for
    it (:func:`check_band_height`) goes without a banded wind, and the
    second item says why (one refused a free fall of 294 m, naming a
    ``band_height`` nobody gave). :func:`fit_freefall`'s ``"auto"``, and the
    command line's default.
    """
    try:
        check_band_height(track, t_start, t_end, BAND_HEIGHT, holdout)
    except ParameterError as exc:
        if exc.parameter != "band_height":
            raise
        return None, exc.message
    return BAND_HEIGHT, None


def check_band_height(track: Track, t_start: float, t_end: float, band_height: float, holdout: float = 0.0) -> None:
    """Refuse a band height that the free fall between `t_start` and `t_end` [s] cannot be fitted with, before any solve.

    The fitted fixes (those up to ``t_end - holdout``) must make two bands at
    least (one band is the constant wind) of at least :data:`MIN_BAND_FIXES`
    fixes on average: the band height must be under the height they span and
    at least that height over ``floor(fixes / MIN_BAND_FIXES)`` bands, which
    grows with the descent rate and falls with the fix rate; and each band
    must hold :data:`MIN_BAND_FIXES` fixes (a recording gap in the free fall
    leaves a band empty, its wind unseen). A free fall too short to fit at
    all is left to :func:`fit_freefall`, which says so.

    Raises
    ------
    TypeError
        If `track` is not a :class:`~paratrooper.logs.tracks.Track`.
    ParameterError
        Naming ``band_height``, with the heights this free fall allows.
    """
    from paratrooper.validation import check_limited, counted

    check_track(track)
    check_limited("band_height", band_height)
    altitude = track.altitude[(track.t >= t_start) & (track.t <= t_end - holdout)]
    if altitude.size < MIN_FIXES:
        return
    span = float(np.max(altitude) - np.min(altitude))
    most = altitude.size // MIN_BAND_FIXES  # bands of MIN_BAND_FIXES fixes on average
    fixes = f"{counted(altitude.size, 'fix', 'fixes')} over {span:.0f} m"
    if most < 2:
        raise ParameterError(
            "band_height",
            f"the fitted free fall's {fixes} are too few for a banded wind (two bands of {MIN_BAND_FIXES} fixes): "
            "fit no banded wind",
        )
    bands = band_count(span, band_height)
    if bands < 2:
        raise ParameterError(
            "band_height",
            f"must be under the {span:.0f} m the fitted free fall spans (one band is no banded wind), "
            f"got {band_height:g} m",
        )
    # the most bands of which each holds MIN_BAND_FIXES: fewer than on average where the fall is fast (a band
    # crossed at terminal speed holds fewer fixes than one near the exit) or a recording gap leaves a band empty
    allowed = next((n for n in range(most, 1, -1) if _band_counts(altitude, span / n).min() >= MIN_BAND_FIXES), None)
    if allowed is None:
        # a recording gap in the free fall left a band's wind unseen at any height, and the Gauss-Newton steps
        # wandered (a band at 40 m/s, not settled) where a refusal is owed
        counts = _band_counts(altitude, band_height)
        edges = _band_edges(altitude, band_height)
        k = int(np.argmin(counts))
        raise ParameterError(
            "band_height",
            f"leaves the band from {edges[k]:.0f} to {edges[k + 1]:.0f} m of this free fall with "
            f"{counted(int(counts[k]), 'fix', 'fixes')}, and two bands already leave one with fewer than "
            f"{MIN_BAND_FIXES} (a recording gap in the free fall): fit no banded wind, got {band_height:g} m",
        )
    # the least height stated is the rule: rounded up to the decimetre (235.2 was taken under "at least 236 m")
    least = math.ceil(span / allowed * 10.0) / 10.0
    if bands > allowed or band_height < least or _band_counts(altitude, band_height).min() < MIN_BAND_FIXES:
        raise ParameterError(
            "band_height",
            f"must be at least {least:g} m for this free fall ({fixes}): each band's wind "
            f"needs {MIN_BAND_FIXES} fixes, got {band_height:g} m",
        )


def _predict(
    track: Track, data: _Data, theta: np.ndarray, model: dict[str, np.ndarray], t_to: float, setup: _Setup
) -> Holdout:
    """Simulate the fitted model from the fit's last fix over the held-out fixes that follow it."""
    start = float(data.t0 + data.tau[-1])
    held = track.between(start, t_to)
    held = held.between(float(held.t[held.t > start][0]), t_to)
    tau = np.concatenate([[0.0], held.t - start])
    state = np.array([model[c][-1] for c in CHANNELS])
    run = _simulate(tau, [np.concatenate([theta[:3], state])], setup.gravity, stopped=setup.jobs.stopped)[0]
    predicted = data.series({c: run[c][1:] for c in CHANNELS}, held.t)
    measured = Series(held.t, *(np.asarray(getattr(held, c), dtype=float) for c in CHANNELS))

    def summary(e: np.ndarray) -> dict[str, float]:
        return {"rms": float(np.sqrt(np.mean(e**2))), "max": float(np.max(np.abs(e))), "end": float(e[-1])}

    def errors(name: str) -> dict[str, float]:
        return summary(predicted.channel(name) - measured.channel(name))

    miss = np.hypot(predicted.north - measured.north, predicted.east - measured.east)
    return Holdout(
        north=errors("north"),
        east=errors("east"),
        horizontal=summary(miss),
        t_start=float(held.t[0]),
        t_end=float(held.t[-1]),
        points=int(held.t.size),
        altitude=errors("altitude"),
        vertical_speed=errors("vel_down"),
        predicted=predicted,
        measured=measured,
    )


def predict_freefall(
    fit: FitResult,
    drag_area_per_mass: float,
    *,
    extend: float = 0.5,
) -> Series:
    """The fitted free fall flown again with another drag, from the fitted state at its start, in its fitted wind.

    Parameters
    ----------
    fit : FitResult
        The fit whose initial state, constant wind and gravity are used.
    drag_area_per_mass : float
        ``C_D·S/m`` to fly with [m²/kg], more than 0 and at most
        :data:`MAX_DRAG_AREA_PER_MASS`.
    extend : float
        Simulate this fraction of the segment's duration beyond its end, so that a
        slower fall still reaches the segment's last altitude [-], from 0 to
        :data:`MAX_EXTEND`.

    Returns
    -------
    Series
        At the fit's fixes and then at the same spacing beyond them [s since the log's first valid fix].

    Raises
    ------
    ParameterError
        Naming ``drag_area_per_mass`` or ``extend``, outside their ranges, before any integration.
    SolveError
        If the integration fails.
    """
    from paratrooper.validation import check_number

    # a drag of 0 is a fall in a vacuum, a negative one speeds the fall up until the integration fails
    check_kind(fit, FitResult, "fit", "a FitResult (fit_freefall)")
    k = check_number("drag_area_per_mass", drag_area_per_mass, "m²/kg", low=0.0, high=MAX_DRAG_AREA_PER_MASS)
    extend = check_number("extend", extend, "-", low=0.0, low_inclusive=True, high=MAX_EXTEND)
    t = fit.measured.t
    step = spacing(t)
    # the fixes' spacing goes into the extension a whole number of times: 30 s at 0.2 s are 150 steps, not 149.99
    beyond = t[-1] + step * np.arange(1, math.floor(extend * (t[-1] - t[0]) / step + 1e-9) + 1)
    times = np.concatenate([t, beyond])
    start = [fit.initial[c].value for c in CHANNELS]
    origin = {"north": start[0], "east": start[1]}
    start[0] = start[1] = 0.0  # positions from the start, added back below
    theta = np.array([k, fit.wind_north.value, fit.wind_east.value, *start])
    run = _simulate(times - times[0], [theta], fit.gravity)[0]
    return Series(times, *(np.asarray(run[c]) + origin.get(c, 0.0) for c in CHANNELS))


def time_to_altitude(series: Series, altitude: float) -> float | None:
    """When `series` first comes down to `altitude` [s], linear between fixes; None if it never does."""
    below = np.nonzero(series.altitude <= altitude)[0]
    if below.size == 0:
        return None
    i = int(below[0])
    if i == 0:
        return float(series.t[0])
    h0, h1 = series.altitude[i - 1], series.altitude[i]
    return float(series.t[i - 1] + (series.t[i] - series.t[i - 1]) * (h0 - altitude) / (h0 - h1))
