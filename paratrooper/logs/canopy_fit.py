"""Airspeed, sink rate and wind from a logged canopy flight: the wind circle.

Under a gliding canopy flown at its trim point (:class:`~paratrooper.physics.glide.GlideCanopy`)
the ground velocity of fix ``i`` is the air-relative velocity plus the wind,

.. math::

    \\mathbf v_i = \\mathbf w + V_0 f_i\\,(\\cos ψ_i, \\sin ψ_i), \\qquad
    v_{D,i} = s_0 f_i, \\qquad f_i = \\sqrt{ρ_0/ρ(h_i)},

with ``ψ_i`` the heading, ``V_0`` and ``s_0`` the airspeed and sink rate at
the reference density ``ρ_0`` (sea level of the ICAO standard atmosphere)
and ``ρ(h_i)`` the ISA density at the fix's altitude. Whatever the
headings, in a steady wind the ground velocities lie on a circle centred on
the wind, of radius the airspeed: the classic estimate of wind and true
airspeed from GPS velocities in turns [1]_ [2]_.

Why a circle fit and not GEKKO
------------------------------
The heading is unknown at every fix, so it is a free parameter per fix (a
free MV in a GEKKO IMODE 5 estimate with the wind and the airspeed as FVs).
Minimising over each free heading puts the model's velocity at the point of
the circle nearest the measured one: the least-squares estimate is then
exactly the geometric circle fit below, with three (or ``1 + 2·bands``)
unknowns and a closed-form Jacobian, solved by Gauss-Newton in a few
milliseconds, against a GEKKO problem with one variable per fix whose
headings are defined only modulo 2π. Positions add nothing: they are the
integral of the same velocities. The sink rate is a separate linear least
squares on the vertical velocities (no vertical wind is assumed).

Steady flight only
------------------
A real canopy flight holds more than trim flight: the brakes still set
after the opening, steep turns in which the canopy dives at two or three
times its sink rate, the landing's flare. The model holds none of them, so
fixes whose horizontal or vertical residual is beyond :data:`CLIP` robust
standard deviations (1.4826 times the median absolute residual) are set
aside and the fit repeated until the set stops changing (iterative sigma
clipping). Their number is reported. With Gaussian noise and trim flight,
3σ clipping sets aside 0.3 % of the fixes.

Separating wind from airspeed
-----------------------------
A straight flight gives ground velocities at one point of the circle: any
wind with ``|v − w| = V_0 f`` explains it, so wind and airspeed cannot be
told apart. They are reported as separated only if the headings (the
directions of ``v − w`` about the fitted wind) cover at least
:data:`MIN_ARC` degrees, the fitted airspeed stands clear of the noise (at
least :data:`MIN_RADIUS_TO_RMS` times the horizontal residual RMS: a
cluster of noisy velocities also fits a small circle through itself), and
the standard errors are finite. Otherwise the status is
``"not_separable"`` and only the sink rate is given.

Standard errors
---------------
From the residuals and the sensitivities: the Gauss-Newton sandwich with
the prewhitened Newey-West estimate of the scores' long-run covariance,
:func:`paratrooper.logs.covariance.sandwich`, the one the free-fall fit
uses: GPS velocity errors and gusts are correlated over seconds. The glide ratio's by the delta
method, ``E·sqrt((σ_V/V)² + (σ_s/s)²)``, the two coming from different
channels (horizontal and vertical velocities) taken as independent.

References
----------
.. [1] Lewis, G. (2003). Using GPS to determine pitot-static errors.
   National Test Pilot School, Mojave, CA (three or more legs at one
   airspeed: the ground velocities lie on a circle about the wind whose
   radius is the true airspeed).
.. [2] Kåsa, I. (1976). A circle fitting procedure and its error analysis.
   *IEEE Transactions on Instrumentation and Measurement*, IM-25(1), 8-14
   (the algebraic fit used as the starting point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paratrooper.angles import compass
from paratrooper.errors import ParameterError
from paratrooper.logs.covariance import sandwich, stderrs
from paratrooper.logs.fit import Estimate, FitError, FitResult, check_within
from paratrooper.logs.tracks import Track, check_track
from paratrooper.physics.atmosphere import ISA_HIGH, ISA_LOW, SEA_LEVEL_DENSITY, isa_density
from paratrooper.physics.glide import GlideCanopy
from paratrooper.records import ReadOnly

#: Shortest canopy flight fitted [s] and fewest fixes.
MIN_DURATION = 20.0
MIN_POINTS = 50
#: Fixes beyond this many robust standard deviations are not trim flight.
CLIP = 3.0
#: Headings must cover at least this arc about the fitted wind [degrees]. Over less than a
#: half circle the wind along the mean heading trades off against the airspeed.
MIN_ARC = 180.0
#: The fitted airspeed must be at least this many horizontal residual RMS.
MIN_RADIUS_TO_RMS = 3.0
#: Default height of the altitude bands of the banded canopy wind [m].
BAND_HEIGHT = 300.0
#: Fewest fixes of one band of the banded wind ...
MIN_BAND_POINTS = 25
#: ... and the arc its headings must cover [degrees]. The bands share one airspeed, known from
#: the whole flight: with the radius known, an arc of 90 degrees fixes the centre to within
#: 1.7 times the standard error a full circle of as many fixes gives (the smaller eigenvalue
#: of ``Σ u uᵀ`` over an arc ``α`` is ``n(1/2 − sin α/(2α))``).
MIN_BAND_ARC = 90.0
#: The turn rate of :meth:`CanopyFlightFit.glide_canopy` is the largest heading rate held over this long [s].
TURN_WINDOW = 3.0

#: Why a canopy flight's wind is not held against the free fall's (:func:`compare_winds` returns None for it).
NOT_COMPARED = "not compared, the free fall's fit is not adequate"
STATUSES = ("fitted", "not_separable")


@dataclass(frozen=True)
class CanopyBand:
    """The wind of one altitude band under the canopy (piecewise constant in altitude).

    Attributes
    ----------
    low, high : float
        Altitudes of the band's edges [m above mean sea level].
    altitude : float
        Mean altitude of its fixes used [m].
    points : int
        Fixes used.
    heading_arc : float
        Arc the headings cover in the band [degrees].
    north, east : Estimate or None
        Wind toward north and east [m/s]; None when the band's headings do not separate it.
    """

    low: float
    high: float
    altitude: float
    points: int
    heading_arc: float
    north: Estimate | None
    east: Estimate | None

    def to_dict(self) -> dict[str, Any]:
        """Plain values (``None`` for a band not separated)."""
        return {
            "low": self.low,
            "high": self.high,
            "altitude": self.altitude,
            "points": self.points,
            "heading_arc": self.heading_arc,
            "north": _est(self.north),
            "east": _est(self.east),
        }


@dataclass(frozen=True)
class CanopyFlightFit(ReadOnly):
    """Airspeed, sink rate and wind fitted to a logged canopy flight.

    Attributes
    ----------
    status : str
        ``"fitted"``, or ``"not_separable"`` when the headings do not separate wind from airspeed.
    reason : str
        One line saying why, for ``"not_separable"`` ("" otherwise).
    segment : (float, float)
        First and last fix of the flight [s since the log's first valid fix].
    altitude : (float, float)
        Lowest and highest altitude of the fixes used [m above mean sea level].
    points, rejected : int
        Fixes used, and fixes set aside as not trim flight.
    airspeed, sink_rate : Estimate or None
        Horizontal airspeed and sink rate at `reference_density` [m/s] (airspeed None when not separable).
    glide_ratio : Estimate or None
        ``airspeed/sink_rate`` [-].
    wind_north, wind_east : Estimate or None
        Constant wind toward north and east [m/s].
    rms : dict of str to float or None
        Residual RMS of the horizontal speed about the circle and of the vertical speed [m/s].
    heading_arc : float or None
        Arc the headings cover about the fitted wind [degrees].
    turn_rate : float or None
        Largest heading rate held over :data:`TURN_WINDOW` in trim flight [degrees/s].
    bands : tuple of CanopyBand
        The banded wind (with one airspeed), top band last; empty if not fitted.
    band_airspeed : Estimate or None
        The airspeed of the banded fit [m/s].
    correlation_lags : int
        Lags of the Newey-West estimate (fixes).
    reference_density : float
        Density of the reported speeds [kg/m³].
    """

    status: str
    reason: str
    segment: tuple[float, float]
    altitude: tuple[float, float]
    points: int
    rejected: int
    airspeed: Estimate | None
    sink_rate: Estimate
    glide_ratio: Estimate | None
    wind_north: Estimate | None
    wind_east: Estimate | None
    rms: dict[str, float | None]
    heading_arc: float | None
    turn_rate: float | None
    bands: tuple[CanopyBand, ...] = ()
    band_airspeed: Estimate | None = None
    correlation_lags: int = 0
    reference_density: float = SEA_LEVEL_DENSITY
    kept: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=bool), repr=False)

    stderr_method = (
        "residuals and sensitivities: Gauss-Newton sandwich with the prewhitened Newey-West long-run covariance "
        "of the scores (Andrews-Monahan); glide ratio by the delta method"
    )

    @property
    def separable(self) -> bool:
        """Whether wind and airspeed were told apart."""
        return self.status == "fitted"

    def glide_canopy(self, max_turn_rate: float | None = None, name: str = "fitted") -> GlideCanopy:
        """The fitted canopy for :func:`paratrooper.gekko.guide.guide` and ``paratrooper guide``.

        Parameters
        ----------
        max_turn_rate : float, optional
            Largest rate of turn [degrees/s]; default the log's :attr:`turn_rate`.

        Raises
        ------
        ParameterError
            If wind and airspeed were not separated, or no turn rate is known.
        """
        if self.airspeed is None or self.glide_ratio is None:
            raise ParameterError("canopy_flight", f"no airspeed was fitted: {self.reason}")
        rate = self.turn_rate if max_turn_rate is None else max_turn_rate
        if rate is None:
            raise ParameterError("max_turn_rate", "the log shows no turn: give the canopy's turn rate")
        return GlideCanopy(
            airspeed=self.airspeed.value,
            glide_ratio=self.glide_ratio.value,
            max_turn_rate=rate,
            reference_density=self.reference_density,
            name=name,
        )

    def guide_options(self) -> str | None:
        """The ``paratrooper guide`` options of :meth:`glide_canopy`, or None when there is none."""
        if self.airspeed is None or self.glide_ratio is None or self.turn_rate is None:
            return None
        return (
            f"--canopy glide --airspeed {self.airspeed.value:.2f} --glide-ratio {self.glide_ratio.value:.2f} "
            f"--max-turn-rate {self.turn_rate:.0f} --reference-density {self.reference_density:g}"
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain values: the ``canopy_flight`` of ``paratrooper fit --canopy-flight --json``."""
        canopy = None
        if self.airspeed is not None and self.turn_rate is not None:
            canopy = self.glide_canopy().to_dict()
        return {
            "status": self.status,
            "reason": self.reason,
            "segment": {"t_start": self.segment[0], "t_end": self.segment[1]},
            "altitude": {"low": self.altitude[0], "high": self.altitude[1]},
            "points": self.points,
            "rejected": self.rejected,
            "airspeed": _est(self.airspeed),
            "sink_rate": _est(self.sink_rate),
            "glide_ratio": _est(self.glide_ratio),
            "wind": {"north": _est(self.wind_north), "east": _est(self.wind_east)},
            "rms": dict(self.rms),
            "heading_arc": self.heading_arc,
            "turn_rate": self.turn_rate,
            "bands": [b.to_dict() for b in self.bands],
            "band_airspeed": _est(self.band_airspeed),
            "reference_density": self.reference_density,
            "stderr_method": self.stderr_method,
            "correlation_lags": self.correlation_lags,
            "glide_canopy": canopy,
            "guide_options": self.guide_options(),
            "units": {
                "airspeed, sink_rate, wind, rms": "m/s (airspeed and sink at reference_density)",
                "altitude": "m above mean sea level",
                "heading_arc": "degrees",
                "turn_rate": "degrees/s",
                "t": "s since the log's first valid fix",
            },
        }


def _est(e: Estimate | None) -> dict[str, Any] | None:
    return None if e is None else {"value": e.value, "stderr": e.stderr}


def canopy_segment(phases: Any) -> tuple[float, float]:
    """The canopy flight of a log's phases: from the opening's end to the landing (or the log's end) [s]."""
    from paratrooper.logs.phases import check_phases

    check_phases(phases)
    end = phases.landing.t if phases.landing is not None else phases.log_end
    return float(phases.opening.t_end), float(end)


# -- the fit ------------------------------------------------------------------------------------------


def fit_canopy_flight(
    track: Track,
    t_start: float,
    t_end: float,
    *,
    band_height: float | None = BAND_HEIGHT,
    reference_density: float = SEA_LEVEL_DENSITY,
) -> CanopyFlightFit:
    """Fit airspeed, sink rate and wind to the canopy flight of `track` between `t_start` and `t_end`.

    Parameters
    ----------
    track : Track
        The log, with horizontal velocities.
    t_start, t_end : float
        The canopy flight [s since the first valid fix] (see :func:`canopy_segment`).
    band_height : float or None
        Height of the altitude bands of the banded wind [m], from 10 to
        50 000 m (:data:`~paratrooper.validation.LIMITS` ``["band_height"]``, the
        free fall's range); None fits none. A canopy opens at most 50 km up
        (``LIMITS["open_altitude"]``), so one band of the most spans any
        flight, the constant wind; and the flight's bands, as many as its
        height over `band_height`, stay bounded. A band is fitted only if it
        holds :data:`MIN_BAND_POINTS` fixes over :data:`MIN_BAND_ARC` of
        headings: one of 10 m, 2 s at a sink of 5 m/s, holds them only in a
        log of more than 12 Hz.
    reference_density : float
        Density at which the airspeed and sink rate are reported [kg/m³].

    Returns
    -------
    CanopyFlightFit
        With status ``"not_separable"`` when the headings do not tell wind from airspeed.

    Raises
    ------
    TypeError
        If `track` is not a :class:`~paratrooper.logs.tracks.Track`.
    ParameterError
        If an argument is invalid, or the flight lies outside the log or
        starts before its first fix (naming ``t_start`` or ``t_end``, with
        the log's times: :func:`~paratrooper.logs.fit.check_within`, the free
        fall's rule).
    FitError
        If the flight is shorter than :data:`MIN_DURATION` or has fewer than
        :data:`MIN_POINTS` fixes, or the log has no horizontal velocities.
    """
    from paratrooper.validation import check_limited, check_number

    check_track(track)
    # the numbers as floats from here: a Fraction density failed in numpy's sqrt after the fit
    t_start = check_number("t_start", t_start, "s")
    t_end = check_number("t_end", t_end, "s", low=t_start)
    if band_height is not None:
        # bounded: a millimetre would make a 1-km flight a million bands, each looked at in turn
        band_height = check_limited("band_height", band_height)
    reference_density = check_number("reference_density", reference_density, "kg/m³", low=0.0, high=2.0)
    check_within(track, t_start, t_end)
    if not track.has_horizontal:
        raise FitError("the log has no horizontal velocities (velN, velE): the canopy's airspeed cannot be fitted")
    if t_end - t_start < MIN_DURATION:
        raise FitError(
            f"the canopy flight is too short to fit: {t_end - t_start:.1f} s, at least {MIN_DURATION:g} s are needed"
        )
    part = track.between(t_start, t_end)
    if part.size < MIN_POINTS:
        raise FitError(f"the canopy flight has {part.size} valid fixes: at least {MIN_POINTS} are needed")
    t = part.t
    vn, ve, vd = part.vel_north, part.vel_east, part.vel_down
    altitude = np.clip(part.altitude, ISA_LOW, ISA_HIGH)
    f = np.sqrt(reference_density / np.asarray(isa_density(altitude), dtype=float))
    kept, theta = _clipped_fit(vn, ve, vd, f)
    n_kept = int(kept.sum())
    sink, sink_err, lags_v = _sink(vd[kept], f[kept])
    common: dict[str, Any] = {
        "segment": (float(t[0]), float(t[-1])),
        "altitude": (float(np.min(part.altitude[kept])), float(np.max(part.altitude[kept]))),
        "points": n_kept,
        "rejected": int(kept.size - n_kept),
        "sink_rate": Estimate(sink, sink_err),
        "reference_density": reference_density,
        "kept": kept,
    }
    vertical_rms = float(np.sqrt(np.mean((vd[kept] - sink * f[kept]) ** 2)))
    if theta is None:
        return _not_separable("the ground velocities fit no circle (a straight flight)", common, vertical_rms)
    r, jac = _residual(theta, vn[kept], ve[kept], f[kept], None)
    rms_h = float(np.sqrt(np.mean(r**2)))
    arc = heading_arc(vn[kept] - theta[0], ve[kept] - theta[1])
    cov, lags = _covariance(jac, r)
    errors = stderrs(cov, 3)
    reason = ""
    if arc < MIN_ARC:
        reason = f"the headings cover {arc:.0f} degrees about the fitted wind, at least {MIN_ARC:g} are needed"
    elif theta[2] < MIN_RADIUS_TO_RMS * rms_h:
        reason = (
            f"the fitted airspeed {theta[2]:.2f} m/s is within {MIN_RADIUS_TO_RMS:g} times the residual RMS "
            f"{rms_h:.2f} m/s: the velocities are a cluster of noise, not a circle"
        )
    elif any(e is None for e in errors):
        reason = "the wind and airspeed's covariance is singular"
    if reason:
        return _not_separable(reason, common, vertical_rms, arc=arc)
    airspeed = Estimate(float(theta[2]), errors[2])
    ratio = airspeed.value / sink
    ratio_err = None
    if airspeed.stderr is not None and sink_err is not None:
        ratio_err = ratio * math.hypot(airspeed.stderr / airspeed.value, sink_err / sink)
    bands: tuple[CanopyBand, ...] = ()
    band_airspeed = None
    if band_height is not None:
        bands, band_airspeed = _fit_bands(part.altitude[kept], vn[kept], ve[kept], f[kept], theta, band_height)
    return CanopyFlightFit(
        status="fitted",
        reason="",
        airspeed=airspeed,
        glide_ratio=Estimate(ratio, ratio_err),
        wind_north=Estimate(float(theta[0]), errors[0]),
        wind_east=Estimate(float(theta[1]), errors[1]),
        rms={"horizontal_speed": rms_h, "vertical_speed": vertical_rms},
        heading_arc=arc,
        turn_rate=_turn_rate(t, vn - theta[0], ve - theta[1], kept),
        bands=bands,
        band_airspeed=band_airspeed,
        correlation_lags=max(lags, lags_v),
        **common,
    )


def _not_separable(
    reason: str, common: dict[str, Any], vertical_rms: float, arc: float | None = None
) -> CanopyFlightFit:
    return CanopyFlightFit(
        status="not_separable",
        reason=reason,
        airspeed=None,
        glide_ratio=None,
        wind_north=None,
        wind_east=None,
        rms={"horizontal_speed": None, "vertical_speed": vertical_rms},
        heading_arc=arc,
        turn_rate=None,
        **common,
    )


def heading_arc(dn: np.ndarray, de: np.ndarray) -> float:
    """Arc covered by the directions of the vectors ``(dn, de)``: 360° less the largest gap between them [degrees]."""
    if dn.size < 2:
        return 0.0
    psi = np.sort(compass(np.degrees(np.arctan2(de, dn))))
    gaps = np.diff(np.concatenate([psi, [psi[0] + 360.0]]))
    return float(360.0 - np.max(gaps))


def _algebraic(vn: np.ndarray, ve: np.ndarray, f: np.ndarray) -> np.ndarray | None:
    """Kåsa's algebraic circle fit (with the density factor folded in), the start of Gauss-Newton."""
    a = np.column_stack([vn, ve, np.ones_like(vn)])
    b = vn**2 + ve**2
    c, _, rank, _ = np.linalg.lstsq(a, b, rcond=None)
    if rank < 3:
        return None
    wn, we = 0.5 * c[0], 0.5 * c[1]
    r2 = c[2] + wn**2 + we**2
    if not r2 > 0:
        return None
    return np.array([wn, we, math.sqrt(r2) / float(np.mean(f))])


def _residual(
    theta: np.ndarray, vn: np.ndarray, ve: np.ndarray, f: np.ndarray, band: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """Distance to the circle, ``|v − w| − V_0 f``, and its Jacobian.

    `theta` is ``[w_n, w_e, V_0]``, or with `band` (each fix's band index)
    ``[V_0, w_n,1 … w_n,B, w_e,1 … w_e,B]``.
    """
    if band is None:
        wn, we, v0 = theta[0], theta[1], theta[2]
    else:
        nb = (theta.size - 1) // 2
        v0, wn, we = theta[0], theta[1 : 1 + nb][band], theta[1 + nb :][band]
    dn, de = vn - wn, ve - we
    d = np.maximum(np.hypot(dn, de), 1e-12)
    r = d - v0 * f
    if band is None:
        jac = np.column_stack([-dn / d, -de / d, -f])
    else:
        jac = np.zeros((vn.size, theta.size))
        rows = np.arange(vn.size)
        jac[:, 0] = -f
        jac[rows, 1 + band] = -dn / d
        jac[rows, 1 + nb + band] = -de / d
    return r, jac


def _gauss_newton(
    theta: np.ndarray, vn: np.ndarray, ve: np.ndarray, f: np.ndarray, band: np.ndarray | None = None
) -> np.ndarray | None:
    """Least squares of :func:`_residual` by Gauss-Newton with step halving; None if it does not converge."""
    r, jac = _residual(theta, vn, ve, f, band)
    cost = float(r @ r)
    for _ in range(100):
        step, *_ = np.linalg.lstsq(jac, -r, rcond=None)
        scale = 1.0
        while scale > 1e-6:
            trial = theta + scale * step
            rt, jt = _residual(trial, vn, ve, f, band)
            ct = float(rt @ rt)
            if ct <= cost:
                break
            scale *= 0.5
        else:
            return theta if np.all(np.isfinite(theta)) else None
        done = np.max(np.abs(trial - theta)) < 1e-9
        theta, r, jac, cost = trial, rt, jt, ct
        if done:
            break
    speed = theta[0] if band is not None else theta[2]
    if not np.all(np.isfinite(theta)) or speed <= 0:
        return None
    return theta


def _robust_sigma(r: np.ndarray) -> float:
    return 1.4826 * float(np.median(np.abs(r - np.median(r))))


def _clipped_fit(vn: np.ndarray, ve: np.ndarray, vd: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """The fixes of trim flight (iterative 3σ clipping of both channels) and the circle fitted to them."""
    kept = np.ones(vn.size, dtype=bool)
    theta = None
    for _ in range(20):
        sink = float(vd[kept] @ f[kept] / (f[kept] @ f[kept]))
        rv = vd - sink * f
        start = _algebraic(vn[kept], ve[kept], f[kept]) if theta is None else theta
        theta = None if start is None else _gauss_newton(start, vn[kept], ve[kept], f[kept])
        ok = np.abs(rv) <= CLIP * max(_robust_sigma(rv), 1e-6)
        if theta is not None:
            rh, _ = _residual(theta, vn, ve, f, None)
            ok &= np.abs(rh) <= CLIP * max(_robust_sigma(rh), 1e-6)
        if ok.sum() < MIN_POINTS or np.array_equal(ok, kept):
            break
        kept = ok
    return kept, theta


def _sink(vd: np.ndarray, f: np.ndarray) -> tuple[float, float | None, int]:
    """Sink rate at the reference density by least squares ``v_D = s_0 f``, its standard error and lags."""
    s0 = float(vd @ f / (f @ f))
    r = vd - s0 * f
    cov, lags = _covariance(-f[:, None], r)
    return s0, stderrs(cov, 1)[0], lags


def _covariance(jac: np.ndarray, r: np.ndarray) -> tuple[np.ndarray | None, int]:
    """Sandwich covariance of the least squares with residuals `r` and Jacobian `jac` (:func:`~paratrooper.logs.covariance.sandwich`), and its lags."""
    return sandwich(jac.T @ jac, r[:, None] * jac)


def _turn_rate(t: np.ndarray, dn: np.ndarray, de: np.ndarray, kept: np.ndarray) -> float | None:
    """Largest heading rate held over :data:`TURN_WINDOW` by fixes all in trim flight [degrees/s]."""
    from paratrooper.logs.phases import window_slope

    psi = np.degrees(np.unwrap(np.arctan2(de, dn)))
    rate = np.abs(window_slope(t, psi, 0.0, TURN_WINDOW))
    hi = np.searchsorted(t, t + TURN_WINDOW, side="right")
    bad = np.concatenate([[0], np.cumsum(~kept)])
    whole = (bad[hi] - bad[np.arange(t.size)] == 0) & (t[hi - 1] - t >= 0.8 * TURN_WINDOW)
    if not np.any(whole):
        return None
    best = float(np.max(rate[whole]))
    return best if best > 0 else None


def _fit_bands(
    altitude: np.ndarray, vn: np.ndarray, ve: np.ndarray, f: np.ndarray, theta: np.ndarray, band_height: float
) -> tuple[tuple[CanopyBand, ...], Estimate | None]:
    """A wind per altitude band with one airspeed; bands whose headings do not separate the wind are left out."""
    low, high = float(np.min(altitude)), float(np.max(altitude))
    count = max(1, math.ceil((high - low) / band_height - 1e-9))
    edges = np.linspace(low, high, count + 1)
    index = np.clip(np.searchsorted(edges, altitude, side="right") - 1, 0, count - 1)
    usable = []
    arcs = []
    for b in range(count):
        inside = index == b
        arc = heading_arc(vn[inside] - theta[0], ve[inside] - theta[1])
        arcs.append(arc)
        if inside.sum() >= MIN_BAND_POINTS and arc >= MIN_BAND_ARC:
            usable.append(b)
    estimates: dict[int, tuple[Estimate, Estimate]] = {}
    airspeed = None
    if usable:
        sel = np.isin(index, usable)
        band = np.searchsorted(usable, index[sel])
        nb = len(usable)
        start = np.concatenate([[theta[2]], np.full(nb, theta[0]), np.full(nb, theta[1])])
        fitted = _gauss_newton(start, vn[sel], ve[sel], f[sel], band)
        if fitted is not None:
            r, jac = _residual(fitted, vn[sel], ve[sel], f[sel], band)
            cov, _ = _covariance(jac, r)
            errors = stderrs(cov, fitted.size)
            airspeed = Estimate(float(fitted[0]), errors[0])
            for k, b in enumerate(usable):
                estimates[b] = (
                    Estimate(float(fitted[1 + k]), errors[1 + k]),
                    Estimate(float(fitted[1 + nb + k]), errors[1 + nb + k]),
                )
    bands = []
    for b in range(count):
        inside = index == b
        north, east = estimates.get(b, (None, None))
        bands.append(
            CanopyBand(
                low=float(edges[b]),
                high=float(edges[b + 1]),
                altitude=float(np.mean(altitude[inside])) if inside.any() else float(0.5 * (edges[b] + edges[b + 1])),
                points=int(inside.sum()),
                heading_arc=arcs[b],
                north=north,
                east=east,
            )
        )
    return tuple(bands), airspeed


# -- the canopy's wind against the free fall's --------------------------------------------------------


@dataclass(frozen=True)
class WindDifference:
    """Two winds and canopy minus free fall [m/s], with standard errors as if independent.

    Attributes
    ----------
    free_fall_altitude, canopy_altitude : float or None
        Altitudes the two winds are for [m] (None for a constant wind over its whole flight).
    free_fall, canopy : (Estimate, Estimate)
        Wind toward north and east.
    north, east : Estimate
        Canopy minus free fall; stderr ``sqrt(σ₁² + σ₂²)``.
    speed : float
        Magnitude of the difference [m/s].
    """

    free_fall_altitude: float | None
    canopy_altitude: float | None
    free_fall: tuple[Estimate, Estimate]
    canopy: tuple[Estimate, Estimate]
    north: Estimate
    east: Estimate
    speed: float

    def to_dict(self) -> dict[str, Any]:
        """Plain values."""
        return {
            "free_fall": {
                "altitude": self.free_fall_altitude,
                "north": _est(self.free_fall[0]),
                "east": _est(self.free_fall[1]),
            },
            "canopy": {"altitude": self.canopy_altitude, "north": _est(self.canopy[0]), "east": _est(self.canopy[1])},
            "difference": {"north": _est(self.north), "east": _est(self.east), "speed": self.speed},
        }


@dataclass(frozen=True)
class WindComparison:
    """The canopy flight's wind against the free fall's wind of the same log.

    Attributes
    ----------
    free_fall_altitude, canopy_altitude : (float, float)
        Altitude range of the two fits' fixes [m above mean sea level].
    overlap : (float, float) or None
        Where the ranges overlap; None when they do not (the usual case: the
        free fall ends at the deploy and the canopy flight begins after the opening).
    gap : float
        Lowest free-fall altitude less highest canopy altitude when they do not overlap, else 0 [m].
    constant : WindDifference
        The constant winds of the two fits.
    nearest : WindDifference or None
        The free fall's lowest band against the canopy's highest separated band, the heights
        closest to each other (the constant winds stand in for a fit without bands).
    """

    free_fall_altitude: tuple[float, float]
    canopy_altitude: tuple[float, float]
    overlap: tuple[float, float] | None
    gap: float
    constant: WindDifference
    nearest: WindDifference | None

    def to_dict(self) -> dict[str, Any]:
        """Plain values: the ``free_fall_comparison`` of the JSON."""
        return {
            "free_fall_altitude": {"low": self.free_fall_altitude[0], "high": self.free_fall_altitude[1]},
            "canopy_altitude": {"low": self.canopy_altitude[0], "high": self.canopy_altitude[1]},
            "overlap": None if self.overlap is None else {"low": self.overlap[0], "high": self.overlap[1]},
            "gap": self.gap,
            "constant": self.constant.to_dict(),
            "nearest": None if self.nearest is None else self.nearest.to_dict(),
        }


def _difference(
    ff: tuple[Estimate, Estimate], cf: tuple[Estimate, Estimate], h_ff: float | None, h_cf: float | None
) -> WindDifference:
    def minus(a: Estimate, b: Estimate) -> Estimate:
        err = None if a.stderr is None or b.stderr is None else math.hypot(a.stderr, b.stderr)
        return Estimate(a.value - b.value, err)

    north, east = minus(cf[0], ff[0]), minus(cf[1], ff[1])
    return WindDifference(h_ff, h_cf, ff, cf, north, east, math.hypot(north.value, east.value))


def compare_winds(canopy: CanopyFlightFit, free_fall: FitResult) -> WindComparison | None:
    """The canopy's wind against the free fall's, at the heights nearest each other.

    Returns None when the canopy fit did not separate the wind, or when the
    free fall's fit is not adequate: its wind is then what the model needed,
    not the air's, and a difference from it would read as a measurement.
    """
    if canopy.wind_north is None or canopy.wind_east is None or not free_fall.adequate:
        return None
    ff_alt = free_fall.measured.altitude
    ff_range = (float(np.min(ff_alt)), float(np.max(ff_alt)))
    cf_range = canopy.altitude
    low, high = max(ff_range[0], cf_range[0]), min(ff_range[1], cf_range[1])
    overlap = (low, high) if low <= high else None
    gap = 0.0 if overlap is not None else ff_range[0] - cf_range[1]
    constant = _difference(
        (free_fall.wind_north, free_fall.wind_east), (canopy.wind_north, canopy.wind_east), None, None
    )
    ff_band: tuple[float, Estimate, Estimate] = (ff_range[0], free_fall.wind_north, free_fall.wind_east)
    if free_fall.banded is not None:
        b = free_fall.banded
        i = int(np.argmin(b.altitude))
        ff_band = (b.altitude[i], b.north[i], b.east[i])
    cf_band: tuple[float, Estimate, Estimate] = (cf_range[1], canopy.wind_north, canopy.wind_east)
    separated = [(b.altitude, b.north, b.east) for b in canopy.bands if b.north is not None and b.east is not None]
    if separated:
        cf_band = max(separated, key=lambda b: b[0])
    nearest = _difference((ff_band[1], ff_band[2]), (cf_band[1], cf_band[2]), ff_band[0], cf_band[0])
    return WindComparison(ff_range, cf_range, overlap, gap, constant, nearest)


def canopy_table(fit: CanopyFlightFit, comparison: WindComparison | None = None) -> list[str]:
    """The canopy fit (and its comparison with the free fall) as text."""

    def est(e: Estimate | None, digits: int = 2) -> str:
        if e is None:
            return "-"
        if e.stderr is None:
            return f"{e.value:.{digits}f}"
        return f"{e.value:.{digits}f} ± {e.stderr:.{digits}f}"

    lines = [
        # the altitudes are the trim fixes' (the JSON's altitude), not the segment's ends: "1447.0 to 1575.4 s, 1095
        # to 311 m" read as the altitudes at those times, 1131 and 44 m
        f"canopy flight {fit.segment[0]:.1f} to {fit.segment[1]:.1f} s ({fit.points} trim fixes from "
        f"{fit.altitude[1]:.0f} to {fit.altitude[0]:.0f} m, {fit.rejected} set aside as not trim flight)",
        f"sink rate {est(fit.sink_rate)} m/s at {fit.reference_density:g} kg/m³",
    ]
    if not fit.separable:
        lines.append(f"wind and airspeed not separated: {fit.reason}")
        return lines
    lines += [
        f"airspeed {est(fit.airspeed)} m/s, glide ratio {est(fit.glide_ratio)} at {fit.reference_density:g} kg/m³; "
        f"headings over {fit.heading_arc:.0f}°, turn rate up to {fit.turn_rate or 0:.0f}°/s",
        f"wind under canopy toward north {est(fit.wind_north)} m/s, toward east {est(fit.wind_east)} m/s",
        f"residual RMS: horizontal speed {fit.rms['horizontal_speed']:.2f} m/s, "
        f"vertical speed {fit.rms['vertical_speed']:.2f} m/s",
    ]
    for b in fit.bands:
        wind = (
            f"toward north {est(b.north)}, toward east {est(b.east)} m/s"
            if b.north is not None
            else f"not separated (headings over {b.heading_arc:.0f}°)"
        )
        lines.append(f"  band {b.low:.0f}-{b.high:.0f} m ({b.points} fixes): {wind}")
    if comparison is not None:
        c, n = comparison.constant, comparison.nearest
        where = (
            f"overlapping {comparison.overlap[0]:.0f}-{comparison.overlap[1]:.0f} m"
            if comparison.overlap is not None
            else f"no overlap: the free fall ends {comparison.gap:.0f} m above the canopy flight"
        )
        lines.append(
            f"canopy minus free-fall wind ({where}): constant winds {est(c.north)} north, {est(c.east)} east m/s"
        )
        if n is not None:
            lines.append(
                f"  at the nearest heights ({n.free_fall_altitude:.0f} m in free fall, {n.canopy_altitude:.0f} m "
                f"under canopy): {est(n.north)} north, {est(n.east)} east m/s ({n.speed:.2f} m/s)"
            )
    options = fit.guide_options()
    if options is not None:
        lines.append(f"as a canopy for paratrooper guide: {options}")
    return lines
