"""Drop planning: the release point for a target, a stick of jumpers, and the chance each lands on the drop zone.

:func:`plan_drop` answers the planner's question, the inverse of
:func:`paratrooper.simulate`: where must the aircraft release the jumpers so
that they land on a target given in latitude and longitude. It simulates the
nominal jump once, places the computed air release point (CARP) so that the
nominal landing falls on the target, spreads a stick of jumpers along the
track, and, given a drop zone and uncertain inputs, runs a Monte Carlo
(:func:`paratrooper.run_dispersion`) for the probability that each jumper
lands inside it.

Notes
-----
**Release point.** The wind depends on altitude only, so the landing point
relative to the exit point, ``L = (x_L, z_L)`` in the track frame, does not
depend on where the exit is. The CARP is the point ``P`` from which the
geodesic of length ``|L|`` leaving at azimuth ``ψ + atan2(z_L, x_L)`` (``ψ``
the true track at ``P``) ends on the target: it is found by a fixed-point
iteration on that azimuth (:mod:`paratrooper.io.geo`), to 1e-9 degrees.

**Forward throw and drift.** The forward throw ``F`` is the landing offset of
the same jump in still air, leaving with the jumper's air-relative exit
velocity ``u₀ = (V − w_x, −w_z)`` at the exit altitude: what the aircraft's
airspeed gives the jumper. The drift is the rest, ``D = L − F``: what the
wind adds. In a uniform wind the motion relative to the air is that of the
still-air jump, so ``D = w·T`` exactly, ``T`` the time from exit to landing.

**Rule of thumb.** Beside them, the US Army's ``D = K·A·V`` [1]_: drift in
metres, ``K = 3.0`` for personnel parachutes, ``A`` the drop altitude above
the ground in hundreds of feet, ``V`` the mean wind in knots (here the
altitude average of the wind vector from the ground to the exit). It is a
static-line rule (the canopy opens at once); it is reported for comparison
and nothing is fitted to it. ``K = 3.0`` in these units is the drift of a
canopy descending at ``0.3048·100/(3.0·0.514444)`` = 5.23 m/s.

**Probabilities.** Each sample of the dispersion is a landing offset; jumper
``i`` of a stick leaving at ``e_i`` lands at ``e_i + R_i·o_k`` for sample
``k`` (``R_i`` the rotation by the track there). The share of samples
inside the drop zone estimates the jumper's probability ``p``; its 95 %
interval is Wilson's score interval [2]_, [3]_,

.. math::

    \\frac{\\hat p + z^2/2n}{1 + z^2/n} \\pm
    \\frac{z}{1 + z^2/n}\\sqrt{\\frac{\\hat p(1-\\hat p)}{n} + \\frac{z^2}{4n^2}},
    \\qquad z = 1.959964,

(``scipy.stats.binomtest``), which, unlike the normal approximation, stays inside [0, 1] and is not empty
at ``p̂ = 0`` or 1. Every jumper is taken as an independent draw of the same
uncertain jump; the samples that did not land (invalid or failed) are
counted and left out. The release window is the range of green-light times
(the whole stick shifted along the track) over which every jumper's
estimate stays at or above ``min_probability``.

References
----------
.. [1] Headquarters, Department of the Army (2003). FM 3-21.220 (FM 57-220),
   Static Line Parachuting Techniques and Training, Washington, DC: the
   release-point rule ``D = KAV`` for ground-marked and verbally initiated
   releases. The constants are as the US Army's static-line and pathfinder
   manuals (FM 3-21.220, FM 3-21.38) quote the rule; the paragraph itself
   was not read for this module (see ``docs/planning.md``).
.. [2] Wilson, E. B. (1927). Probable inference, the law of succession, and
   statistical inference. Journal of the American Statistical Association,
   22(158), 209-212.
.. [3] Brown, L. D., Cai, T. T., & DasGupta, A. (2001). Interval estimation
   for a binomial proportion. Statistical Science, 16(2), 101-133.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from paratrooper.angles import compass, signed
from paratrooper.errors import ParameterError
from paratrooper.io.geo import (
    MAX_TRACK_LATITUDE,
    GeoPoint,
    MapFeature,
    TrackFrame,
    along_track,
    check_heading,
    check_track_point,
    destination,
    ellipse_points,
    feature,
    inside,
    inverse,
    polygon_ring,
)
from paratrooper.physics.atmosphere import SEA_LEVEL_DENSITY
from paratrooper.physics.glide import FOOT, KNOT
from paratrooper.physics.presets import canopy_descent
from paratrooper.planning.footprint import STATUSES
from paratrooper.records import ReadOnly
from paratrooper.validation import (
    LIMITS,
    check_limited,
    check_runner,
    check_sequence,
    check_whole,
    is_real,
    kind_shown,
    number_shown,
    shown,
)

if TYPE_CHECKING:
    from paratrooper.planning.dispersion import DispersionResult

#: K of the rule D = K·A·V for personnel parachutes [m per (100 ft · knot)].
KAV_K_PERSONNEL = 3.0
#: K-freefall of the jumpmasters' HARP method [m per (1000 ft · knot)] (Garmin's Jumpmaster manuals).
K_FREEFALL = 3.0
#: The rule D = K·A·V is a static-line rule: it is shown for a jump whose canopy deploys within this
#: time of the exit [s] (a static-line opening is counted as 4 s from the exit for the T-10).
STATIC_LINE_DEPLOY = 4.0
#: Height above the ground at which the ground wind is taken [m] (the standard anemometer height).
SURFACE_WIND_HEIGHT = 10.0
#: Confidence level of the drop-zone probabilities' Wilson interval [-].
CONFIDENCE = 0.95
#: Below this [degrees] a release point's azimuth error that stops falling is the geodesic's rounding (find_carp).
ROUNDED_AZIMUTH = 1e-7
#: A release point whose azimuth error has stopped falling and moves it across the track by less than this [m]
#: has converged (find_carp): the 1e-8° of its tolerance across 100 km; a throw of millimetres (an aircraft at
#: 1 mm/s) has azimuths that round to more than ROUNDED_AZIMUTH, and was refused as lying at the pole.
MISS_ACROSS = 1.7e-5
#: Statuses of a dispersion's samples that reached the ground but did not land under the canopy: each is
#: counted as a miss of the drop zone (:func:`stick_probabilities`).
UNSAFE = ("no canopy", "hard landing")
#: Green-light scan: grid step [s], and the tolerance of the window's edges [s].
WINDOW_STEP = 0.1
WINDOW_TOL = 1e-3
#: Times a sweep plans at once (:func:`plan_sweep`): two, so that one time's work outside the
#: executor (its nominal jump, its still-air twin, its release point) overlaps the next one's samples.
SWEEP_AHEAD = 2


def wind_vector(jump: Any, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
    """The jump's wind toward +x and +z [m/s] at `altitude` above sea level [m]."""
    from paratrooper.physics.wind import wind_at

    return wind_at(jump, altitude)


def ground_speed(jump: Any, airspeed: float, altitude: float | None = None) -> float:
    """The aircraft's ground speed along its track [m/s] for a true airspeed [m/s] in the jump's wind at exit.

    `altitude` [m] is the pass's, where the aircraft flies it above the jump's exit (a load's highest
    group); default the jump's exit altitude.

    Notes
    -----
    The aircraft holds its track by crabbing into the cross wind: its air
    velocity ``a`` (``|a|`` the true airspeed) plus the wind ``w`` is its
    ground velocity, which lies along the track, ``(V, 0)``. So
    ``(V − w_x)² + w_z² = |a|²`` and ``V = w_x + sqrt(|a|² − w_z²)``. The
    jumper leaves with the aircraft's velocity: ``V`` over the ground,
    ``(V − w_x, −w_z)`` (of magnitude the airspeed) relative to the air.

    Raises
    ------
    ParameterError
        If the cross wind is at least the airspeed (the track cannot be
        held) or the ground speed would not be positive.
    """
    from paratrooper.gekko.build import check_jump

    check_jump(jump)
    tas = check_limited("airspeed", airspeed, key="aircraft_airspeed")
    if altitude is None:
        level, where = jump.exit.altitude, "the exit altitude"
    else:
        # an exit's range, above the jump's ground: 1e300 overflowed a log profile's wind and blamed the airspeed
        level = check_limited("altitude", altitude, low=jump.ground_elevation)
        where = f"the pass altitude {level:g} m"
    wx, wz = (float(v) for v in wind_vector(jump, level))
    if abs(wz) >= tas:
        raise ParameterError(
            "airspeed",
            f"the cross wind at {where} ({abs(wz):.2f} m/s) is at least the airspeed ({tas:g} m/s): "
            "the aircraft cannot hold its track",
        )
    speed = wx + tas * math.sqrt(1.0 - (wz / tas) ** 2)  # scaled: 1e-300 squared is 0, and no head wind stopped it
    if speed <= 0:
        raise ParameterError(
            "airspeed",
            f"the head wind at {where} ({-wx:.2f} m/s) stops the aircraft (ground speed {speed:.2f} m/s)",
        )
    fastest = LIMITS["aircraft_speed"].high
    if speed > fastest:  # named by the airspeed typed, not by the ground speed computed from it
        raise ParameterError(
            "airspeed",
            f"the tail wind at {where} ({wx:.2f} m/s) makes the ground speed {speed:.2f} m/s, above the "
            f"{fastest:g} m/s an aircraft's ground speed may be",
        )
    return speed


def mean_wind(
    jump: Any, points: int = 2001, low: float | None = None, high: float | None = None
) -> tuple[float, float]:
    """The wind vector averaged over altitude from `low` to `high` [m] (default the ground to the exit) [m/s].

    Toward +x and +z, by the trapezoidal rule on `points` altitudes.
    """
    low = jump.ground_elevation if low is None else low
    high = jump.exit.altitude if high is None else high
    h = np.linspace(low, high, points)
    wx, wz = wind_vector(jump, h)
    step = np.diff(h)
    span = h[-1] - h[0]
    return float(np.sum((wx[1:] + wx[:-1]) * step) / (2 * span)), float(np.sum((wz[1:] + wz[:-1]) * step) / (2 * span))


def exit_fall(rate: float, prefix: str = "") -> str:
    """How the jumper leaves vertically at `rate` [m/s] downward, for a plan's text: nothing from a level aircraft.

    `prefix` is put before it (what the speed before it is, such as ``" horizontally"``).
    """
    if rate == 0.0:
        return ""
    return f"{prefix}, {'falling' if rate > 0 else 'climbing'} at {abs(rate):.2f} m/s (exit_descent_rate)"


def kav(jump: Any, heading: float) -> dict[str, Any]:
    """The rule of thumb ``D = K·A·V`` for the jump's wind: distance [m], its direction, and its terms.

    ``A`` is the exit height above the ground in hundreds of feet and ``V``
    the altitude-averaged wind in knots; the drift points downwind.
    """
    from paratrooper.validation import check_heading

    heading = check_heading("heading", heading)  # 10**400 was an OverflowError in the bearing
    wx, wz = mean_wind(jump)
    speed = math.hypot(wx, wz)
    a = (jump.exit.altitude - jump.ground_elevation) / (100.0 * FOOT)
    v = speed / KNOT
    toward = compass(heading + math.degrees(math.atan2(wz, wx))) if speed > 0 else None
    return {
        "distance": KAV_K_PERSONNEL * a * v,
        "bearing": toward,
        "K": KAV_K_PERSONNEL,
        "A_hundreds_of_feet": a,
        "V_knots": v,
        "mean_wind": speed,
        "source": "US Army FM 3-21.220, Static Line Parachuting Techniques and Training: D = K·A·V, K = 3.0 (personnel)",
    }


def k_open(canopy: Any, mass: float, gravity: float) -> float:
    """K-open of a canopy [m per (1000 ft · knot)]: the drift per thousand feet and knot at its sea-level descent.

    ``K = 1000 ft · 1 kn / v`` with ``v`` the steady descent rate of `mass`
    [kg] under `gravity` [m/s²] in sea-level air (1.225 kg/m³): the K of a
    canopy is the wind drift per unit of the rule's units, which is how the
    jumpmasters' K of a canopy is defined (a canopy is labelled with it).
    """
    return 1000.0 * FOOT * KNOT / canopy.steady_descent(mass, gravity, SEA_LEVEL_DENSITY)


def harp_rule(jump: Any, heading: float, opening: float, method: str) -> dict[str, Any]:
    """The jumpmasters' K-factor drift for a HALO (free fall, then canopy) or HAHO (canopy from the exit) jump.

    Parameters
    ----------
    jump : Jump
    heading : float
        The true track the jump's winds are given against [degrees].
    opening : float
        The altitude of the opening [m] (the deploy).
    method : str
        ``"HALO"``: free-fall drift ``K_ff·A_ff·V_ff`` over the exit to the
        opening plus canopy drift ``K_open·A_c·V_c`` over the opening to the
        ground; ``"HAHO"``: canopy drift over the whole height.

    Returns
    -------
    dict
        ``distance`` [m] and ``bearing`` [degrees] of the summed drift,
        ``K_freefall``, ``K_open``, each layer's ``A`` [thousands of feet]
        and ``V`` [knots], ``method`` and ``source``.

    Notes
    -----
    ``D = K·A·V``, ``D`` in metres, ``A`` the layer's height in thousands of
    feet, ``V`` its altitude-averaged wind in knots, the drift downwind;
    ``K_ff`` = :data:`K_FREEFALL` = 3.0 is the drift of a fall at
    ``1000·0.3048·0.514444/3`` = 52.3 m/s, a belly fall's terminal speed;
    ``K_open`` is :func:`k_open` of the jump's canopy at its mass.
    """
    ground, top = jump.ground_elevation, jump.exit.altitude
    k_canopy = k_open(jump.canopy, jump.jumper.mass, jump.gravity)
    layers = [("canopy", k_canopy, ground, top if method == "HAHO" else opening)]
    if method == "HALO":
        layers.insert(0, ("freefall", K_FREEFALL, opening, top))
    dx = dz = 0.0
    terms: dict[str, Any] = {}
    for name, k, low, high in layers:
        wx, wz = mean_wind(jump, low=low, high=high) if high > low else (0.0, 0.0)
        speed = math.hypot(wx, wz)
        a = (high - low) / (1000.0 * FOOT)
        d = k * a * speed / KNOT
        if speed > 0:
            dx, dz = dx + d * wx / speed, dz + d * wz / speed
        terms[name] = {"K": k, "A_thousands_of_feet": a, "V_knots": speed / KNOT, "distance": d}
    distance = math.hypot(dx, dz)
    return {
        "method": method,
        "distance": distance,
        "bearing": compass(heading + math.degrees(math.atan2(dz, dx))) if distance > 0 else None,
        "K_freefall": K_FREEFALL if method == "HALO" else None,
        "K_open": k_canopy,
        "layers": terms,
        "source": "jumpmasters' HARP method as in Garmin's Jumpmaster (K-freefall 3.0, K-open by canopy); "
        "FM 3-05.211's paragraph was not read",
    }


def wilson_interval(hits: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Wilson's score interval for a binomial proportion, `hits` of `n` (95 % by default); NaN for no trials.

    ``scipy.stats.binomtest(hits, n).proportion_ci(confidence, method="wilson")``.
    """
    if n <= 0:
        return math.nan, math.nan
    from scipy.stats import binomtest

    ci = binomtest(int(hits), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


def check_exit_height(parameter: str, height: float, ground: float | None = None) -> float:
    """The exit height [m] above the ground as a float; refused if not above it, or (over a `ground` [m]) above the highest exit.

    The range is said in heights above the ground, as the height is given:
    the highest exit altitude above sea level (:data:`~paratrooper.validation.LIMITS`) less the ground's.
    """
    top = LIMITS["altitude"].high
    if ground is not None:  # 10**400 or "5" failed in the arithmetic below, True was a ground of 1 m
        ground = check_limited("ground_elevation", ground)
    if not is_real(height):  # a string failed on math.isfinite
        raise ParameterError(parameter, f"must be a finite number > 0 [m] above the ground, got {shown(height)}")
    try:
        number = float(height)
    except OverflowError:  # an int beyond any float: beyond every height
        number = math.inf
    said = number_shown(height)  # as given: a Fraction's :g failed
    if ground is None:  # the ground is not known yet: the height's sign, the rest once the jump is built
        if not (math.isfinite(number) and number > 0):
            raise ParameterError(parameter, f"must be a finite number > 0 [m] above the ground, got {said}")
        return number
    highest = top - ground
    if not (math.isfinite(number) and 0 < number <= highest):
        raise ParameterError(
            parameter,
            f"must be a finite number > 0 and <= {highest:g} [m] above the ground (at {ground:g} m; an exit is at "
            f"most {top:g} m above sea level), got {said}",
        )
    return number


#: What a stick's or a load's warning of no drop zone asks for: a drop zone's probability is of drawn landings.
DROP_ZONE_ADVICE = "give a drop zone, with uncertain inputs to draw the landings from"


@dataclass(frozen=True)
class DropZone:
    """Where the jumpers should land: a circle about the target, or a polygon.

    Parameters
    ----------
    radius : float or None
        Radius of a circular drop zone centred on the target [m].
    polygon : tuple of GeoPoint or None
        The vertices of a polygonal drop zone (not closed: the last is joined
        to the first): at least 3 distinct points, on a ring that does not
        cross itself (:func:`~paratrooper.io.geo.polygon_ring`, the check of
        a ring read from a file).
    """

    radius: float | None = None
    polygon: tuple[GeoPoint, ...] | None = None

    def __post_init__(self) -> None:
        if (self.radius is None) == (self.polygon is None):
            raise ParameterError("dz_radius", "give exactly one of a drop-zone radius and a drop-zone polygon")
        if self.radius is not None:
            object.__setattr__(self, "radius", check_limited("dz_radius", self.radius))
        else:
            if not isinstance(self.polygon, (list, tuple)):
                raise ParameterError("dz_polygon", f"must be a list of GeoPoint, got {type(self.polygon).__name__}")
            points = tuple(self.polygon)
            wrong = next((p for p in points if not isinstance(p, GeoPoint)), None)
            if wrong is not None:  # a (lat, lon) pair was told it made too few points
                raise ParameterError(
                    "dz_polygon", f"must be a list of GeoPoint(lat, lon), got a point {type(wrong).__name__} {wrong!r}"
                )
            if len(points) < 3:
                raise ParameterError("dz_polygon", f"needs at least 3 points, got {len(points)}")
            # the one rule of a drop-zone ring, a file's or not: a repeated point, a line or a bow-tie holds no
            # landing, and a plan over it would give a probability of 0 without saying why
            ring = [(p.lon, p.lat) for p in points]
            polygon_ring([*ring, ring[0]], "dz_polygon")
            object.__setattr__(self, "polygon", points)

    def local_polygon(self, target: GeoPoint) -> np.ndarray:
        """The polygon's vertices as east, north metres about `target` (azimuthal equidistant), shape (n, 2)."""
        assert self.polygon is not None
        d, a = inverse(target, [p.lat for p in self.polygon], [p.lon for p in self.polygon])
        a = np.radians(a)
        return np.column_stack([d * np.sin(a), d * np.cos(a)])

    def contains(self, target: GeoPoint, east: np.ndarray, north: np.ndarray) -> np.ndarray:
        """Whether points given as east, north metres about `target` lie inside (boundary included for a circle)."""
        if self.radius is not None:
            return np.hypot(east, north) <= self.radius
        return inside(self.local_polygon(target), east, north)

    def check_holds(self, target: GeoPoint, parameter: str = "dz_polygon") -> None:
        """Refuse a polygon that does not hold `target` (its boundary counts as in it), naming `parameter`.

        A plan aims every landing at the target, so a zone beside it could
        only be missed; the usual cause is a GeoJSON ring written
        ``[latitude, longitude]`` instead of RFC 7946's ``[longitude, latitude]``.
        """
        if self.polygon is None or bool(self.contains(target, np.zeros(1), np.zeros(1))[0]):
            return
        import shapely

        gap = shapely.Polygon(self.local_polygon(target)).exterior.distance(shapely.Point(0.0, 0.0))
        far = f"{gap:.0f} m" if gap < 10_000 else f"{gap / 1000:.0f} km"
        raise ParameterError(
            parameter,
            f"the target {target.lat:g}, {target.lon:g} is outside the drop zone ({far} from its nearest edge): "
            "give a polygon that holds the target (GeoJSON positions are [longitude, latitude])",
        )

    def extent(self, target: GeoPoint) -> float:
        """The largest distance of the drop zone's boundary from the target [m]."""
        if self.radius is not None:
            return self.radius
        return float(np.max(np.hypot(*self.local_polygon(target).T)))

    def to_dict(self) -> dict[str, Any]:
        if self.radius is not None:
            return {"kind": "circle", "radius": self.radius}
        assert self.polygon is not None
        return {"kind": "polygon", "points": [p.to_dict() for p in self.polygon]}


@dataclass(frozen=True)
class Sampling:
    """How a plan estimates its drop-zone probabilities: the zone, the uncertain inputs, and the dispersion's run.

    :func:`plan_drop` and :func:`paratrooper.planning.load.plan_load` take it
    as ``sampling=``, or its fields as keywords of their own (a keyword
    replaces the record's field).

    Parameters
    ----------
    drop_zone : DropZone, optional
        The zone whose landing probability is estimated (with `uncertainty`).
    uncertainty : dict, optional
        Distributions by jump parameter, as for :func:`paratrooper.run_dispersion`.
    samples : int
        Samples of the dispersion, at ``fast`` fidelity (default 200).
    seed : int or numpy.random.Generator, optional
        Seed of the dispersion's generator: a whole number from 0 to
        :data:`~paratrooper.validation.MAX_SEED`, or a generator.
    workers : int, optional
        Threads of the default pool (default: the number of cores).
    executor : concurrent.futures.Executor, optional
        Runs the samples (e.g. a Dask ``Client.get_executor()``).
    progress : callable, optional
        Called with the number of solves done: the samples, then the
        reachable area's flights counted on after them.
    """

    drop_zone: DropZone | None = None
    uncertainty: dict[str, Any] | None = None
    samples: int = 200
    seed: int | np.random.Generator | None = None
    workers: int | None = None
    executor: Executor | None = None
    progress: Callable[[int], None] | None = None

    def __post_init__(self) -> None:
        from paratrooper.planning.dispersion import check_seed
        from paratrooper.planning.uncertainty import check_uncertainty

        if self.drop_zone is not None and not isinstance(self.drop_zone, DropZone):
            # a radius alone, as --dz-radius takes it, failed on a float's missing check_holds
            raise ParameterError(
                "drop_zone",
                f"must be a DropZone (DropZone(radius=...) or a polygon) or None, got {shown(self.drop_zone)}",
            )
        if self.uncertainty is not None:
            check_uncertainty(self.uncertainty)
        check_whole("samples", self.samples)
        # named as the plan takes it (the dispersion's is rng), with no dispersion too; a whole float as its int
        object.__setattr__(self, "seed", check_seed("seed", self.seed))
        if self.workers is not None:
            check_whole("workers", self.workers)
        check_runner(self.executor, progress=self.progress)

    @classmethod
    def given(cls, sampling: Sampling | None, keywords: dict[str, Any]) -> Sampling:
        """`sampling` (default: none) with `keywords` replacing its fields; another name is a TypeError, as in a call."""
        if sampling is not None and not isinstance(sampling, Sampling):
            raise ParameterError("sampling", f"must be a Sampling or None, got {shown(sampling)}")
        return dataclasses.replace(sampling if sampling is not None else cls(), **keywords)


@dataclass(frozen=True)
class Probability:
    """A jumper's probability of landing in the drop zone: hits of n landed samples, and Wilson's 95 % interval."""

    hits: int
    n: int

    @property
    def estimate(self) -> float:
        return self.hits / self.n if self.n else math.nan

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.hits, self.n)

    def to_dict(self) -> dict[str, Any]:
        low, high = self.interval
        return {"estimate": self.estimate, "low": low, "high": high, "hits": self.hits, "n": self.n}


@dataclass(frozen=True)
class StickJumper:
    """One jumper of the stick: exit time from the first exit [s], exit and landing points, the track at exit [degrees]."""

    index: int
    t: float
    exit: GeoPoint
    track: float
    landing: GeoPoint
    probability: Probability | None = None


@dataclass(frozen=True)
class DropPlan(ReadOnly):
    """A planned drop: the release point, its parts, the stick, and the drop-zone probabilities.

    Attributes
    ----------
    jump : Jump
        The nominal jump (its ``aircraft_speed`` is the ground speed along the track).
    target : GeoPoint
        The target (desired impact point).
    heading : float
        The aircraft's true track at the release point [degrees].
    airspeed : float or None
        The true airspeed it came from [m/s], if given.
    nominal : JumpResult
        The nominal jump, simulated to the ground.
    offset : tuple of float
        Landing point relative to the exit, ``(x, z)`` in the track frame [m].
    forward_throw, drift : tuple of float
        Its still-air and wind parts (module Notes) [m].
    air_exit_velocity : tuple of float
        The jumper's velocity relative to the air at exit ``(u_x, u_z)`` [m/s].
    carp : GeoPoint
        The computed air release point of the nominal jumper.
    carp_residual : float
        Geodesic distance from the nominal landing, placed from the CARP, to the target [m].
    jumpers : tuple of StickJumper
        The stick, centred on the target: jumper ``i`` leaves ``i·exit_interval`` after the first.
    green_light : tuple of float
        Start and end of the green light [s], relative to the aircraft passing over the CARP.
    kav : dict
        The rule of thumb ``D = K·A·V`` (:func:`kav`), with ``applies``
        (a round canopy deployed within :data:`STATIC_LINE_DEPLOY` of the exit,
        the static-line jumps the rule is for), ``deploy_time`` [s] and
        ``ratio_to_drift`` (the rule's distance over the computed wind drift).
    harp : dict
        The jumpmasters' K-factor drift of a free-fall (HALO) or high-opening
        (HAHO) jump (:func:`harp_rule`), with ``applies`` and
        ``ratio_to_drift``; ``{"method": None, "applies": False}`` for a
        static-line jump (:func:`jump_method`).
    ground_wind : float
        Wind speed 10 m above the ground [m/s].
    drop_zone : DropZone or None
    dispersion : DispersionResult or None
        The Monte Carlo behind the probabilities.
    release_window : tuple of float or None
        Earliest and latest green-light start [s, relative to passing over the
        CARP] keeping every jumper's probability at or above
        `min_probability`; None if no such time or no probabilities.
    min_probability : float or None
    checks : tuple of dict
        The go/no-go checks: ``name``, ``value``, ``limit``, ``ok``.
    reachable_area : ReachableArea or None
        A gliding canopy's reachable landing area from the nominal deploy,
        relative to the exit in the track frame [m]
        (:func:`paratrooper.gekko.guide.jump_reachable_area`).
    release_region : tuple of GeoPoint or None
        The release window of a steerable canopy: the exit points from
        which the target is reachable, the boundary polygon ``T − A``
        (``A`` the reachable area relative to the exit) on the ground.
    """

    jump: Any
    target: GeoPoint
    heading: float
    airspeed: float | None
    nominal: Any
    offset: tuple[float, float]
    forward_throw: tuple[float, float]
    drift: tuple[float, float]
    air_exit_velocity: tuple[float, float]
    carp: GeoPoint
    carp_residual: float
    exit_interval: float
    jumpers: tuple[StickJumper, ...]
    green_light: tuple[float, float]
    kav: dict[str, Any]
    ground_wind: float
    harp: dict[str, Any] = field(default_factory=dict)
    drop_zone: DropZone | None = None
    dispersion: DispersionResult | None = None
    release_window: tuple[float, float] | None = None
    min_probability: float | None = None
    checks: tuple[dict[str, Any], ...] = field(default=())
    reachable_area: Any = None
    release_region: tuple[GeoPoint, ...] | None = None

    @property
    def ground_speed(self) -> float:
        """The aircraft's ground speed along the track [m/s]."""
        return float(self.jump.exit.speed)

    @property
    def carp_polar(self) -> tuple[float, float]:
        """Distance [m] and bearing [degrees true] from the target to the CARP."""
        d, a = inverse(self.target, self.carp.lat, self.carp.lon)
        return float(d), float(a)

    @property
    def stick_length(self) -> float:
        """Geodesic distance between the first and last landing points [m]."""
        first, last = self.jumpers[0].landing, self.jumpers[-1].landing
        return float(inverse(first, last.lat, last.lon)[0])

    @property
    def warnings(self) -> tuple[str, ...]:
        """What the plan does not check, and what its nominal jump does that no parachute would, as sentences.

        A stick with no drop zone to land in; the nominal jump's own
        :attr:`~paratrooper.scenario.results.JumpResult.warnings`; the
        dispersion's samples that hit the ground under a canopy opened too
        low to slow them (``hard landing``), counted outside the drop zone.
        """
        found = [f"the nominal jump: {w}" for w in self.nominal.warnings]
        if self.dispersion is not None and (hard := hard_landings(self.dispersion)) is not None:
            found.append(hard)
        if self.drop_zone is None and len(self.jumpers) > 1:
            # as a load of groups warns: a 200-jumper stick at 10-s intervals spread over 99.5 km silently
            found.append(
                f"no drop zone given: nothing checks that the stick fits one (its landings spread over "
                f"{self.stick_length:.0f} m); {DROP_ZONE_ADVICE}"
            )
        return tuple(found)

    @property
    def decision(self) -> str:
        """``GO``, ``NO-GO``, or ``no limits given``."""
        if not self.checks:
            return "no limits given"
        return "GO" if all(c["ok"] for c in self.checks) else "NO-GO"

    def green_light_points(self) -> tuple[GeoPoint, GeoPoint]:
        """Where the aircraft is at the start and the end of the green light."""
        lat, lon, _ = along_track(self.carp, self.heading, np.asarray(self.green_light) * self.ground_speed)
        return GeoPoint(float(lat[0]), float(lon[0])), GeoPoint(float(lat[1]), float(lon[1]))

    def to_dict(self) -> dict[str, Any]:
        """The plan as plain values (the JSON layout)."""
        distance, bearing = self.carp_polar
        start, end = self.green_light_points()
        land = self.nominal.landing
        out: dict[str, Any] = {
            "target": {**self.target.to_dict(), "ground_elevation": self.jump.ground_elevation},
            "heading": self.heading,
            "exit_altitude": self.jump.exit.altitude,
            "exit_height": self.jump.exit.altitude - self.jump.ground_elevation,
            "aircraft": {
                "ground_speed": self.ground_speed,
                "airspeed": self.airspeed,
                "air_exit_speed": math.hypot(*self.air_exit_velocity),
                "exit_descent_rate": self.jump.exit.descent_rate,
            },
            "carp": {**self.carp.to_dict(), "distance": distance, "bearing": bearing, "residual": self.carp_residual},
            "landing_offset": _vector(self.offset, self.heading),
            "forward_throw": _vector(self.forward_throw, self.heading),
            "drift": _vector(self.drift, self.heading),
            "kav": self.kav,
            "harp": self.harp,
            "canopy_descent": canopy_descent(self.jump),
            "descent_time": land.t,
            "deploy": self._deploy(),
            "ground_wind": self.ground_wind,
            "stick_length": self.stick_length,
            "exit_interval": self.exit_interval,
            "green_light": {
                "start": self.green_light[0],
                "end": self.green_light[1],
                "duration": self.green_light[1] - self.green_light[0],
                "start_point": start.to_dict(),
                "end_point": end.to_dict(),
            },
            "jumpers": [
                {
                    "index": j.index,
                    "exit": {"t": j.t, **j.exit.to_dict()},
                    "landing": j.landing.to_dict(),
                    "probability": None if j.probability is None else j.probability.estimate,
                    "probability_interval": None if j.probability is None else list(j.probability.interval),
                    "hits": None if j.probability is None else j.probability.hits,
                }
                for j in self.jumpers
            ],
            "drop_zone": None if self.drop_zone is None else self.drop_zone.to_dict(),
            "min_probability": self.min_probability,
            "release_window": None,
            "go_no_go": {"decision": self.decision, "checks": list(self.checks)},
            "warnings": list(self.warnings),
        }
        if self.release_window is not None:
            a, b = self.release_window
            lat, lon, _ = along_track(self.carp, self.heading, np.asarray([a, b]) * self.ground_speed)
            out["release_window"] = {
                "start": a,
                "end": b,
                "start_point": {"lat": float(lat[0]), "lon": float(lon[0])},
                "end_point": {"lat": float(lat[1]), "lon": float(lon[1])},
            }
        if self.release_region is not None:
            out["reachable_area"] = self.reachable_area.points()
            out["release_region"] = [p.to_dict() for p in self.release_region]
        if self.dispersion is not None:
            d = self.dispersion
            counts = {s: int(np.sum(d.status == s)) for s in STATUSES}
            out["dispersion"] = {
                "samples": int(d.status.size),
                "seed": d.seed,
                "counts": counts,
                "interval": "Wilson score, 95 %",
                "varied": sorted(d.uncertainty),
            }
            from paratrooper.planning.dispersion import forecast_share

            share = forecast_share(d)
            if share is not None:
                out["dispersion"]["forecast_spread"] = share
        return out

    @property
    def worst_probability(self) -> float | None:
        """The lowest of the stick's probabilities of landing in the drop zone, or None without them."""
        found = [j.probability.estimate for j in self.jumpers if j.probability is not None]
        return min(found) if found else None

    def _deploy(self) -> dict[str, Any] | None:
        """The nominal deploy event (local to its exit at the CARP), with its latitude and longitude."""
        d = self.nominal.deploy
        if d is None:
            return None
        return {**d.to_dict(), **TrackFrame(self.carp, self.heading).point(d.x, d.z).to_dict()}

    def features(self) -> list[MapFeature]:
        """The plan on a map: track, green light, CARP, target, exits, landings, footprints, drop zone, wind."""
        out: list[MapFeature] = []
        gs = self.ground_speed
        reach = max(3000.0, 1.5 * self.carp_polar[0] + gs * (self.green_light[1] - self.green_light[0]))
        lat, lon, _ = along_track(self.carp, self.heading, np.linspace(-reach, reach, 61))
        out.append(feature("track", "LineString", lat, lon, "aircraft track", heading=self.heading, ground_speed=gs))
        lat, lon, _ = along_track(self.carp, self.heading, np.linspace(*self.green_light, 11) * gs)
        out.append(
            feature(
                "green_light", "LineString", lat, lon, "green light", start=self.green_light[0], end=self.green_light[1]
            )
        )
        distance, bearing = self.carp_polar
        out.append(
            feature("carp", "Point", [self.carp.lat], [self.carp.lon], "CARP", distance=distance, bearing=bearing)
        )
        out.append(feature("target", "Point", [self.target.lat], [self.target.lon], "target"))
        if self.drop_zone is not None:
            out.append(self._drop_zone_feature())
        cov, mean = self._footprint()
        for j in self.jumpers:
            p = None if j.probability is None else j.probability.estimate
            out.append(feature("exit", "Point", [j.exit.lat], [j.exit.lon], f"exit {j.index + 1}", t=j.t))
            out.append(
                feature("landing", "Point", [j.landing.lat], [j.landing.lon], f"landing {j.index + 1}", probability=p)
            )
            if cov is not None:
                frame = TrackFrame(j.exit, j.track)
                for k in (1, 2, 3):
                    ring = ellipse_points(mean, cov, k)
                    la, lo = frame.to_geodetic(ring[:, 0], ring[:, 1])
                    out.append(feature("ellipse", "Polygon", la, lo, f"jumper {j.index + 1} {k}-sigma", sigma=k))
        if self.release_region is not None:
            region = self.release_region
            lats, lons = [p.lat for p in region], [p.lon for p in region]
            out.append(feature("release_region", "Polygon", lats, lons, "release region (steerable canopy)"))
        out.append(self._wind_feature())
        return out

    def _footprint(self) -> tuple[np.ndarray | None, tuple[float, float]]:
        if self.dispersion is None:
            return None, (0.0, 0.0)
        ok = self.dispersion.ok
        x = self.dispersion.outputs["landing_x"][ok]
        z = self.dispersion.outputs["landing_z"][ok]
        if x.size < 3:
            return None, (0.0, 0.0)
        return np.cov(np.vstack([x, z]), ddof=1), (float(x.mean()), float(z.mean()))

    def _drop_zone_feature(self) -> MapFeature:
        dz = self.drop_zone
        assert dz is not None
        if dz.radius is not None:
            lat, lon = destination(self.target, np.full(73, dz.radius), np.linspace(0.0, 360.0, 73))
            return feature("drop_zone", "Polygon", lat, lon, "drop zone", radius=dz.radius)
        assert dz.polygon is not None
        return feature("drop_zone", "Polygon", [p.lat for p in dz.polygon], [p.lon for p in dz.polygon], "drop zone")

    def _wind_feature(self) -> MapFeature:
        speed = self.kav["mean_wind"]
        toward = self.kav["bearing"] or 0.0
        # the arrow ends on the target and is as long as the mean wind blows in 60 s (at least 100 m)
        length = max(100.0, 60.0 * speed)
        lat, lon = destination(self.target, [-length, 0.0], [toward, toward])
        return feature(
            "wind", "LineString", lat, lon, "mean wind", speed=speed, toward=toward, source="altitude average"
        )


def _vector(v: tuple[float, float], heading: float) -> dict[str, float | None]:
    """A local horizontal vector as its components, length and bearing [degrees true]."""
    length = math.hypot(*v)
    bearing = compass(heading + math.degrees(math.atan2(v[1], v[0]))) if length > 0 else None
    return {"x": v[0], "z": v[1], "distance": length, "bearing": bearing}


def _still_air(jump: Any, speed: float, angle: float = 0.0) -> Any:
    """The jump with no wind, leaving at `speed` [m/s] along axes turned by `angle` [degrees] (the forward throw's).

    A gliding canopy flies the windy jump's headings: turned by ``-angle`` in
    these axes (a plan's drift in a cross wind took the aircraft's crab as the
    canopy's turn: 2281 m where the wind times the time was 2123 m).
    """
    from paratrooper.physics.glide import GlideCanopy

    still = dataclasses.replace(
        jump, wind_x=None, wind_z=None, wind_table=None, wind_profile="uniform", aircraft_speed=speed, name="still air"
    )
    if isinstance(still.canopy, GlideCanopy) and angle != 0.0:
        still = dataclasses.replace(still, canopy=still.canopy.turned(-angle))
    return still


def simulate_to_ground(jump: Any) -> Any:
    """`jump` simulated to the ground; refuses a jump that lands before its canopy opens."""
    from paratrooper.gekko.simulation import simulate

    result = simulate(jump)
    if result.landing is None:  # pragma: no cover - duration is infinite, so only a solver bound stops it
        raise ParameterError("altitude", f"the jump did not reach the ground (still {result.final.y:.1f} m up)")
    if result.deploy is None or result.impact is not None or result.hard_landing is not None:
        raise _unopened(jump, result)
    return result


def _unopened(jump: Any, result: Any) -> ParameterError:
    """The error of a planned jump that meets the ground before its canopy is open, naming its trigger.

    No plan is made for it: a landing before the canopy has filled is an
    impact, not a landing (the dispersion counts such a sample apart), and
    its release point would put a jumper on the target at free-fall speed.
    """
    flat, landed = jump.flat, result.landing.t
    if result.deploy is not None:  # opened, but not filled before the ground, or too low to slow the jumper
        name = {"time": "deploy_time", "aad": "aad_altitude"}.get(result.deploy.trigger or "", "deploy_altitude")
        return ParameterError(name, f"the canopy opens too low to land under: {result.impact or result.hard_landing}")
    ground = jump.ground_elevation
    reasons: list[tuple[str, str]] = []
    if flat["deploy_time"] is not None:
        reasons.append(
            ("deploy_time", f"the pull at {flat['deploy_time']:g} s comes after the landing, {landed:.1f} s")
        )
    for name, what in (("deploy_altitude", "the pull altitude"), ("aad_altitude", "the AAD's firing altitude")):
        if flat[name] is not None:
            reasons.append((name, f"{what}, {flat[name]:g} m, is not passed before the ground at {ground:g} m"))
    name = reasons[0][0] if reasons else "deploy_time"
    return ParameterError(name, "the canopy did not open before landing: " + "; ".join(text for _, text in reasons))


def hard_landings(dispersion: Any) -> str | None:
    """The warning of a dispersion's samples that hit the ground under a canopy opened too low to slow them, or None.

    They are counted outside the drop zone (status ``hard landing``), by a
    plan and by each group of a load.
    """
    from paratrooper.scenario.results import LANDING_SPEED_RATIO

    hard = dispersion.status == "hard landing"
    if not hard.any():
        return None
    fastest = float(np.nanmax(dispersion.outputs["landing_speed"][hard]))
    return (
        f"{int(hard.sum())} of {hard.size} samples hit the ground (at up to {fastest:.1f} m/s) faster downward than "
        f"{LANDING_SPEED_RATIO:g} times the canopy's steady descent: a canopy opened too low to slow the jumper, "
        "counted outside the drop zone (status 'hard landing')"
    )


def find_carp(target: GeoPoint, heading: float, offset: tuple[float, float], tol: float = 1e-8) -> GeoPoint:
    """The release point: where a jumper whose landing offset is `offset` [m] must leave to land on `target`.

    `heading` is the aircraft's true track at the release point [degrees].
    The geodesic from the release point of length ``|offset|`` must leave at
    azimuth ``heading + atan2(z, x)``; the azimuth from the target back to it
    is corrected until it does (a few iterations: the correction is the
    meridians' convergence between the two points), to `tol` [degrees]:
    1e-8° is 1.7e-5 m across 100 km, and the geodesic's azimuths are
    computed to about 1e-10° (measured: the correction settles there).
    """
    distance = math.hypot(*offset)
    if distance == 0.0:
        return target
    wanted = heading + math.degrees(math.atan2(offset[1], offset[0]))
    back = wanted + 180.0
    last = math.inf
    for _ in range(50):
        lat, lon = destination(target, distance, back)
        point = GeoPoint(float(lat), float(lon))
        leaves = float(inverse(point, target.lat, target.lon)[1])
        error = signed(wanted - leaves)
        # a short geodesic's azimuth is rounded to about 1e-9 degrees (measured 7e-10 at 350 m):
        # there the error stops falling, and the point is as good as the geodesic can say
        # stopped falling: the rounding of a short geodesic's azimuth, or of a throw of millimetres, whose azimuths
        # round to more than ROUNDED_AZIMUTH though the point moves by less than MISS_ACROSS
        stalled = abs(error) >= last and (
            abs(error) < ROUNDED_AZIMUTH or distance * math.radians(abs(error)) < MISS_ACROSS
        )
        if abs(error) < tol or stalled:
            if abs(point.lat) > MAX_TRACK_LATITUDE:
                # the exit a true track is flown to: the pole rule of --exit, for the point found
                raise ParameterError(
                    "target",
                    f"the release point, at latitude {point.lat:.6f}, is nearer the pole than {MAX_TRACK_LATITUDE:g}°, "
                    f"{distance:.0f} m from the target: a true track has no meaning there",
                )
            return point
        last = abs(error)
        back += error
    # it converges in 3-4 steps, except where a true track means nothing
    raise ParameterError(
        "target",
        f"no release point converged: it would lie at or past the pole, {distance:.0f} m from the target, where a "
        "true track has no meaning",
    )


def check_target(target: Any) -> GeoPoint:
    """A drop's target as given to :func:`plan_drop` or :func:`~paratrooper.planning.load.plan_load`, checked.

    It must be a :class:`~paratrooper.io.geo.GeoPoint` within the one pole
    rule of every subcommand (:func:`~paratrooper.io.geo.check_track_point`:
    a latitude within ±89°); a :class:`ParameterError` naming ``target`` otherwise.
    """
    if not isinstance(target, GeoPoint):
        raise ParameterError("target", f"must be a GeoPoint, got {target!r}")
    check_track_point("target", target.lat, target.lon)
    return target


def plan_drop(
    jump: Any,
    target: GeoPoint,
    heading: float,
    *,
    jumpers: int = 1,
    exit_interval: float = 1.0,
    airspeed: float | None = None,
    min_probability: float | None = None,
    max_ground_wind: float | None = None,
    max_drift: float | None = None,
    reachable_area: int | None = None,
    members: Any = None,
    sampling: Sampling | None = None,
    **keywords: Any,
) -> DropPlan:
    """Plan a drop on `target`: the release point, the stick, and the drop-zone probabilities.

    Parameters
    ----------
    jump : Jump
        The nominal jump. Its ``ground_elevation`` is the target's ground,
        its ``aircraft_speed`` the ground speed along the track (use
        :func:`ground_speed` for a true airspeed), its winds along and
        across the track. It is simulated to the ground.
    target : GeoPoint
        The desired impact point.
    heading : float
        The aircraft's true track at the release point [degrees, 0 to 360].
    jumpers : int
        Jumpers in the stick (default 1).
    exit_interval : float
        Time between two exits [s] (default 1).
    airspeed : float, optional
        The true airspeed the ground speed came from [m/s]; only reported,
        but checked as :func:`ground_speed` checks it.
    min_probability : float, optional
        Every jumper's probability must stay at or above it in the release
        window; it is also a go/no-go check [-, 0 to 1].
    max_ground_wind : float, optional
        Go/no-go limit on the wind 10 m above the ground [m/s].
    max_drift : float, optional
        Go/no-go limit on the wind drift [m].
    reachable_area : int, optional
        For a gliding canopy: the directions of its reachable area from the
        nominal deploy, and from it the release region (:class:`DropPlan`).
    members : mapping of int to mapping, optional
        An ensemble's members (:data:`paratrooper.planning.dispersion.Members`):
        each sample draws one, on top of `uncertainty`; checked whether or
        not a dispersion runs.
    sampling : Sampling, optional
        The drop zone and the dispersion of its probabilities.
    **keywords
        :class:`Sampling`'s fields (``drop_zone``, ``uncertainty``,
        ``samples``, ``seed``, ``workers``, ``executor``, ``progress``), each
        replacing `sampling`'s.

    Raises
    ------
    ParameterError
        Invalid inputs, or an exit too low for the canopy to open.
    SolveError
        If the nominal jump's solve fails.
    """
    from paratrooper.gekko.build import check_jump
    from paratrooper.planning.dispersion import check_members, run_dispersion
    from paratrooper.planning.uncertainty import polar_heading

    check_jump(jump)  # a scenario's path or None failed inside with an AttributeError
    sampling = Sampling.given(sampling, keywords)
    drop_zone, uncertainty, executor, workers = (
        sampling.drop_zone,
        sampling.uncertainty,
        sampling.executor,
        sampling.workers,
    )
    heading = check_heading("heading", heading)
    from paratrooper.scenario.file import check_jump_track

    check_jump_track(jump, heading)
    target = check_target(target)
    if drop_zone is not None:
        drop_zone.check_holds(target)

    jumpers = check_whole("jumpers", jumpers)
    exit_interval = check_limited("exit_interval", exit_interval)
    if airspeed is not None:  # only reported, but written into the plan: the same range as ground_speed's
        airspeed = check_limited("airspeed", airspeed, key="aircraft_airspeed")
    if members is not None:  # checked even when no dispersion runs to use them
        check_members(jump, members)
    # as floats: a Fraction limit was written into the plan's JSON layout, which could not write it
    min_probability, max_ground_wind, max_drift = (
        None if value is None else check_limited(name, value)
        for name, value in (
            ("min_probability", min_probability),
            ("max_ground_wind", max_ground_wind),
            ("max_drift", max_drift),
        )
    )
    if min_probability is not None and drop_zone is None:
        # a go/no-go limit on a probability no run computes: ignored, the plan had no check and said nothing
        raise ParameterError("min_probability", "limits the drop-zone probability: give drop_zone and uncertainty")
    for name in ("deploy_altitude", "aad_altitude"):
        level = jump.flat[name]
        if level is not None and jump.exit.altitude <= level:
            raise ParameterError(
                "altitude",
                f"the exit ({jump.exit.altitude - jump.ground_elevation:g} m above the target's ground) must be above the "
                f"opening height ({level - jump.ground_elevation:g} m, {name.replace('_', '-')})",
            )
    if drop_zone is not None and not uncertainty and not members:
        # the command line says it in its options' words before it comes here (cli/plan.py)
        raise ParameterError(
            "uncertainty", "a drop-zone probability needs uncertain inputs: give uncertainty (and samples), or members"
        )
    jump = dataclasses.replace(jump, duration=math.inf)
    from paratrooper.planning.dispersion import check_replaced, nominal_jump

    if uncertainty:
        # the dispersion's own rule, before the nominal: a drawn wind_x over the day's wind table planned the drop in
        # calm air without a drop zone, and was refused only after the nominal's solve with one
        check_replaced(jump, uncertainty)
    if reachable_area is not None:
        from paratrooper.gekko.guide import gliding_canopy

        # before the nominal's solve and its still-air twin's (4 s of them, then the refusal)
        gliding_canopy(jump, "reachable_area")
        check_whole("reachable_area", reachable_area)
    sampled = jump  # the Monte Carlo's base: each sample lays its draws over it
    jump = nominal_jump(jump, uncertainty or {}, heading)
    nominal = simulate_to_ground(jump)
    land = nominal.landing
    offset = (float(land.x), float(land.z))
    wx, wz = (float(v) for v in wind_vector(jump, jump.exit.altitude))
    air = (jump.exit.speed - wx, -wz)
    if jump.has_wind:
        angle = math.atan2(air[1], air[0])
        still = simulate_to_ground(_still_air(jump, math.hypot(*air), math.degrees(angle)))
        # the still-air landing turned onto the air-relative exit velocity: its cross-track part too (a
        # gliding canopy's), which was left out and counted as the wind's drift
        sx, sz = float(still.landing.x), float(still.landing.z)
        c, s = math.cos(angle), math.sin(angle)
        forward = (sx * c - sz * s, sx * s + sz * c)
    else:
        forward = offset
    drift = (offset[0] - forward[0], offset[1] - forward[1])

    carp = find_carp(target, heading, offset)
    centre = (jumpers - 1) * exit_interval / 2.0
    times = np.arange(jumpers) * exit_interval
    lat, lon, track = along_track(carp, heading, (times - centre) * jump.exit.speed)
    beyond = np.flatnonzero(np.abs(lat) > MAX_TRACK_LATITUDE)
    if beyond.size:
        nearest = int(beyond[0])
        # the pole rule of the release point, for every exit of the stick (one crossed the pole, its landing
        # turned upwind by the reversed track)
        raise ParameterError(
            "jumpers",
            f"jumper {nearest + 1}'s exit, at latitude {float(lat[nearest]):.6f}, is nearer the pole than "
            f"{MAX_TRACK_LATITUDE:g}°, where a true track has no meaning: give fewer jumpers or a shorter exit interval",
        )
    stick = []
    for i in range(jumpers):
        exit_point = GeoPoint(float(lat[i]), float(lon[i]))
        landing = TrackFrame(exit_point, float(track[i])).point(*offset)
        stick.append(StickJumper(i, float(times[i]), exit_point, float(track[i]), landing))
    check = TrackFrame(carp, heading).point(*offset)
    residual = float(inverse(target, check.lat, check.lon)[0])

    surface = wind_vector(jump, jump.ground_elevation + SURFACE_WIND_HEIGHT)
    ground_wind = float(math.hypot(float(surface[0]), float(surface[1])))
    dispersion = None
    window = None
    if drop_zone is not None and (uncertainty or members):
        dispersion = run_dispersion(
            sampled,
            uncertainty or {},
            sampling.samples,
            sampling.seed,
            heading=polar_heading(uncertainty or {}, heading),
            workers=workers,
            executor=executor,
            progress=sampling.progress,
            fidelity="fast",
            members=members,
        )
        stick, window = stick_probabilities(
            stick, dispersion, target, drop_zone, jump.exit.speed, centre, min_probability
        )

    checks = []
    if max_ground_wind is not None:
        checks.append(
            {
                "name": "ground wind",
                "value": ground_wind,
                "limit": max_ground_wind,
                "unit": "m/s",
                "ok": ground_wind <= max_ground_wind,
            }
        )
    if max_drift is not None:
        d = math.hypot(*drift)
        checks.append({"name": "drift", "value": d, "limit": max_drift, "unit": "m", "ok": d <= max_drift})
    if min_probability is not None and dispersion is not None:
        worst = min(j.probability.estimate for j in stick if j.probability is not None)
        checks.append(
            {
                "name": "lowest probability",
                "value": worst,
                "limit": min_probability,
                "unit": "",
                "ok": worst >= min_probability,
            }
        )
    area = region = None
    if reachable_area is not None:
        from paratrooper.gekko.guide import canopy_flying, jump_reachable_area

        # its flights counted on after the samples: a plan of the area alone said nothing for minutes
        report = sampling.progress
        sampled_before = sampling.samples if dispersion is not None else 0
        area = jump_reachable_area(
            jump,
            canopy_flying(nominal, jump) or nominal.final,
            reachable_area,
            executor=executor,
            workers=workers,
            progress=None if report is None else (lambda done: report(sampled_before + done)),
        )
        # the target is reachable from exit P when T − P is in the area: P on T − A (find_carp per boundary point)
        region = tuple(find_carp(target, heading, (float(x), float(z))) for x, z in area.points())
    return DropPlan(
        jump=jump,
        target=target,
        heading=heading,
        airspeed=airspeed,
        nominal=nominal,
        offset=offset,
        forward_throw=forward,
        drift=drift,
        air_exit_velocity=air,
        carp=carp,
        carp_residual=residual,
        exit_interval=exit_interval,
        jumpers=tuple(stick),
        green_light=(-centre, centre),
        kav=_kav_beside(kav(jump, heading), nominal, drift, jump_method(jump, nominal)),
        harp=_harp_beside(jump, heading, nominal, drift, jump_method(jump, nominal)),
        ground_wind=ground_wind,
        drop_zone=drop_zone,
        dispersion=dispersion,
        release_window=window,
        min_probability=min_probability,
        checks=tuple(checks),
        reachable_area=area,
        release_region=region,
    )


def jump_method(jump: Any, nominal: Any) -> str:
    """Which rule of thumb a jump is for: ``"static-line"``, ``"HAHO"`` or ``"HALO"``.

    A canopy deployed within :data:`STATIC_LINE_DEPLOY` of the exit opens at
    once: a round one is a static-line jump, a gliding one a high opening
    (HAHO); a later deploy follows a free fall (HALO, planned by the HARP).
    """
    if nominal.deploy.t <= STATIC_LINE_DEPLOY:
        return "HAHO" if jump.flat["glide_canopy"] is not None else "static-line"
    return "HALO"


def _kav_beside(rule: dict[str, Any], nominal: Any, drift: tuple[float, float], method: str) -> dict[str, Any]:
    """The rule of thumb with whether it is for this jump (a static-line opening) and its ratio to the physics."""
    return {
        **rule,
        "applies": method == "static-line",
        "deploy_time": float(nominal.deploy.t),
        "ratio_to_drift": _ratio_to_drift(rule, drift),
    }


def _ratio_to_drift(rule: dict[str, Any], drift: tuple[float, float]) -> float | None:
    """A rule of thumb's distance over the computed wind drift's length (None for no drift)."""
    d = math.hypot(*drift)
    return rule["distance"] / d if d > 0 else None


def _harp_beside(jump: Any, heading: float, nominal: Any, drift: tuple[float, float], method: str) -> dict[str, Any]:
    """The HARP/HAHO K-factor rule for a free-fall or high-opening jump (None otherwise), with its ratio."""
    if method == "static-line":
        return {"method": None, "applies": False}
    rule = harp_rule(jump, heading, float(nominal.deploy.y), method)
    return {**rule, "applies": True, "ratio_to_drift": _ratio_to_drift(rule, drift)}


def _east_north(target: GeoPoint, lat: Any, lon: Any) -> tuple[np.ndarray, np.ndarray]:
    """East and north metres about `target` (azimuthal equidistant)."""
    d, a = inverse(target, lat, lon)
    a = np.radians(a)
    return d * np.sin(a), d * np.cos(a)


def stick_probabilities(
    stick: list[StickJumper],
    dispersion: DispersionResult,
    target: GeoPoint,
    zone: DropZone,
    speed: float,
    centre: float,
    min_probability: float | None,
) -> tuple[list[StickJumper], tuple[float, float] | None]:
    """Each jumper's probability, and the release window, from the dispersion's landing offsets.

    Computed in the east-north plane about the target: each exit, the unit
    vector of the track there and the rotation of the offsets are taken from
    the geodesics, so the plane's only approximation is the curvature over a
    few kilometres (under 1 mm).
    """
    ok = dispersion.ok
    ox = dispersion.outputs["landing_x"][ok]
    oz = dispersion.outputs["landing_z"][ok]
    # a sample at the ground before its canopy opened, or under one opened too low to slow it, is a miss: the
    # probability is of landing under the canopy, the nominal's rule (simulate_to_ground)
    n = int(ox.size) + int(np.sum(np.isin(dispersion.status, UNSAFE)))
    if n == 0:
        raise ParameterError("vary", "no sample of the dispersion landed: no probability can be given")
    exits, rotations, directions = [], [], []
    for j in stick:
        e0, n0 = _east_north(target, j.exit.lat, j.exit.lon)
        la, lo = destination(j.exit, [1.0, 1.0], [j.track, j.track + 90.0])
        ea, na = _east_north(target, la, lo)
        along = np.array([ea[0] - e0, na[0] - n0])
        right = np.array([ea[1] - e0, na[1] - n0])
        exits.append(np.array([float(e0), float(n0)]))
        rotations.append(np.column_stack([along, right]))
        directions.append(along / np.hypot(*along))
    offsets = np.vstack([ox, oz])

    def landings(shift: float) -> list[np.ndarray]:
        out = []
        for e, rot, u in zip(exits, rotations, directions, strict=True):
            p = rot @ offsets + (e + speed * shift * u)[:, None]
            out.append(zone.contains(target, p[0], p[1]))
        return out

    hits = [int(np.sum(inside)) for inside in landings(0.0)]
    stick = [dataclasses.replace(j, probability=Probability(h, n)) for j, h in zip(stick, hits, strict=True)]
    if min_probability is None or ox.size == 0:  # no landing under the canopy: no window either
        return stick, None

    def good(shift: float) -> bool:
        return min(float(np.sum(inside)) / n for inside in landings(shift)) >= min_probability

    spread = float(np.max(np.hypot(ox - ox.mean(), oz - oz.mean())))
    span = (zone.extent(target) + spread + speed * centre + math.hypot(ox.mean(), oz.mean())) / speed + 1.0
    shifts = np.arange(-span, span + WINDOW_STEP / 2, WINDOW_STEP)
    flags = np.array([good(s) for s in shifts])
    if not flags.any():
        return stick, None
    runs = np.flatnonzero(np.diff(np.concatenate([[0], flags.astype(int), [0]])))
    starts, ends = runs[0::2], runs[1::2] - 1
    zero = int(np.argmin(np.abs(shifts)))
    pick = [k for k in range(starts.size) if starts[k] <= zero <= ends[k]]
    k = pick[0] if pick else int(np.argmax(ends - starts))
    low = _edge(good, shifts[starts[k]], shifts[starts[k] - 1] if starts[k] > 0 else None)
    high = _edge(good, shifts[ends[k]], shifts[ends[k] + 1] if ends[k] + 1 < shifts.size else None)
    return stick, (low - centre, high - centre)


def _edge(good: Callable[[float], bool], inside: float, outside: float | None) -> float:
    """Bisect between a shift that keeps the probabilities and one that does not, to :data:`WINDOW_TOL`."""
    if outside is None:
        return float(inside)
    a, b = float(inside), float(outside)
    while abs(b - a) > WINDOW_TOL:
        mid = 0.5 * (a + b)
        if good(mid):
            a = mid
        else:
            b = mid
    return a


def dispersion_features(
    result: DispersionResult, frame: TrackFrame, target: tuple[float, float] | None = None
) -> list[MapFeature]:
    """A dispersion on the map from its exit point: each landing, the mean point, the 1-3σ ellipses, the target.

    `target` is a local point ``(x, z)`` [m], as for the footprint statistics.
    """
    ok = result.ok
    x = result.outputs["landing_x"][ok]
    z = result.outputs["landing_z"][ok]
    out = [feature("exit", "Point", [frame.origin.lat], [frame.origin.lon], "exit", heading=frame.heading)]
    if x.size:
        lat, lon = frame.to_geodetic(x, z)
        index = np.flatnonzero(ok)
        for i, la, lo in zip(index, lat, lon, strict=True):
            out.append(feature("landing", "Point", [la], [lo], f"sample {int(i)}"))
        mean = (float(x.mean()), float(z.mean()))
        la, lo = frame.to_geodetic(*mean)
        out.append(feature("mean", "Point", la, lo, "mean landing point", x=mean[0], z=mean[1]))
        if x.size >= 3:
            cov = np.cov(np.vstack([x, z]), ddof=1)
            for k in (1, 2, 3):
                ring = ellipse_points(mean, cov, k)
                la, lo = frame.to_geodetic(ring[:, 0], ring[:, 1])
                out.append(feature("ellipse", "Polygon", la, lo, f"{k}-sigma ellipse", sigma=k))
    if target is not None:
        la, lo = frame.to_geodetic(*target)
        out.append(feature("target", "Point", la, lo, "target", x=target[0], z=target[1]))
    return out


# --- a plan for every forecast time ------------------------------------------------------------------


@dataclass(frozen=True)
class PlanSweep:
    """The drop planned at each of a forecast's times (:func:`plan_sweep`).

    Attributes
    ----------
    times : tuple of str
        The times, ISO 8601 UTC.
    plans : tuple of DropPlan
        The plan at each time.
    seed : int or None
        The seed every time's dispersion drew from (the same draws at every
        time: common random numbers, so that a change from hour to hour is
        the weather's, not the sampling's).
    """

    times: tuple[str, ...]
    plans: tuple[DropPlan, ...]
    seed: int | None = None

    def rows(self) -> list[dict[str, Any]]:
        """One row per time: the JSON ``sweep`` layout."""
        out = []
        for time, plan in zip(self.times, self.plans, strict=True):
            d = plan.to_dict()
            out.append(
                {
                    "time": time,
                    "carp": {
                        "lat": plan.carp.lat,
                        "lon": plan.carp.lon,
                        **{k: d["carp"][k] for k in ("distance", "bearing")},
                    },
                    "green_light": d["green_light"],
                    "probability": plan.worst_probability,
                    "decision": plan.decision,
                    "descent_time": d["descent_time"],
                    "drift": d["drift"],
                    "ground_wind": d["ground_wind"],
                    "forecast_spread": d.get("dispersion", {}).get("forecast_spread"),
                }
            )
        return out

    def to_dict(self) -> dict[str, Any]:
        """The sweep as plain values: ``{"seed", "sweep": [...]}`` (:meth:`rows`)."""
        return {"seed": self.seed, "sweep": self.rows()}

    def features(self) -> list[MapFeature]:
        """The release points on the map, one per time, and the line through them in time order."""
        lats = [p.carp.lat for p in self.plans]
        lons = [p.carp.lon for p in self.plans]
        out = [
            feature(
                "sweep_carp",
                "Point",
                [p.carp.lat],
                [p.carp.lon],
                f"CARP at {t}",
                time=t,
                probability=p.worst_probability,
            )
            for t, p in zip(self.times, self.plans, strict=True)
        ]
        if len(self.plans) > 1:
            out.append(feature("sweep_path", "LineString", lats, lons, "CARP over the times"))
        return out


def _jump_at(jump_at: Callable[[str], tuple[Any, Any]], time: str) -> tuple[Any, Any]:
    """``jump_at(time)``, checked: a pair (jump, members) named as ``jump_at(time)`` gave it.

    Unpacked bare, 5 was "cannot unpack non-iterable int object", and a bad
    jump or members was refused naming ``jump`` or ``members``, no parameter
    of the sweep.
    """
    given = jump_at(time)
    where = f"jump_at({time!r})"
    if not isinstance(given, tuple) or len(given) != 2:
        got = f"a tuple of {len(given)}" if isinstance(given, tuple) else kind_shown(given)
        raise TypeError(f"{where} must give a pair (jump, members), got {got}")
    from paratrooper.gekko.build import check_jump
    from paratrooper.planning.dispersion import check_members

    jump, members = given
    check_jump(jump, f"{where}[0]")
    if members is not None:
        try:
            check_members(jump, members)
        except ParameterError as exc:  # 'members[3]' is jump_at(time)[1][3]
            raise exc.renamed(f"{where}[1]{exc.parameter.removeprefix('members')}") from None
    return jump, members


def plan_sweep(
    times: Any,
    jump_at: Callable[[str], tuple[Any, Any]],
    target: GeoPoint,
    heading: float,
    *,
    seed: int | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    planned: Callable[[int, DropPlan], None] | None = None,
    **options: Any,
) -> PlanSweep:
    """Plan the drop on `target` at each of `times`: the release point, the green light, the probabilities.

    Parameters
    ----------
    times : sequence of str
        The times, ISO 8601.
    jump_at : callable
        ``jump_at(time) -> (jump, members)``: the jump under that time's
        weather, and its ensemble's members or None; called once per time,
        in order, in the calling thread (a weather file is read there only),
        at most :data:`SWEEP_AHEAD` times ahead of the plans finished.
    target, heading
        As :func:`plan_drop`.
    seed : int, optional
        The seed of every time's dispersion: the same draws at each time.
    executor, workers
        Where the samples run; one pool of `workers` threads serves every time when no executor is given.
    progress : callable, optional
        Called with (time's index, samples done of that time).
    planned : callable, optional
        Called with (time's index, its plan) as each time's plan is done, in
        the order of `times`, in the calling thread.
    **options
        The rest of :func:`plan_drop`'s keywords (the stick, the drop zone, the uncertainty, the limits).

    Notes
    -----
    :data:`SWEEP_AHEAD` times are planned at once, each in a thread of its
    own that sends its samples to the one `executor`: while one time
    simulates its nominal jump and its still-air twin and finds its
    release point (work outside the executor), the samples of the next
    keep the executor's workers busy. Each time's plan is what
    :func:`plan_drop` gives it alone (its draws come from `seed`), so the
    sweep is the same whatever the workers and the times in flight.

    Raises
    ------
    DispersionInterrupted
        On Ctrl-C: the samples running are let finish (their GEKKO folders
        are removed), the rest cancelled.
    """
    from concurrent.futures import Future, ThreadPoolExecutor

    from paratrooper.planning.dispersion import DispersionInterrupted

    check_runner(executor, progress=progress, planned=planned)
    if not callable(jump_at):
        raise TypeError(f"jump_at must be a callable of a time giving (jump, members), got {kind_shown(jump_at)}")
    from paratrooper.weather.interpolate import check_time

    times = check_sequence("times", times, "ISO 8601 times")
    if not times:  # an empty sweep planned nothing and said nothing
        raise ParameterError("times", "must hold at least one time to plan")
    for time in times:  # before any solve: 'yesterday' was planned, and its figure failed on it
        check_time("times", time)
    own = executor is None and options.get("drop_zone") is not None
    pool = ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) if own else executor
    drivers = ThreadPoolExecutor(max_workers=SWEEP_AHEAD, thread_name_prefix="paratrooper-sweep")
    pending: list[Future[DropPlan]] = []
    plans: list[DropPlan] = []
    samples = int(options.get("samples", 200)) if options.get("drop_zone") is not None else 0
    done = [0] * len(times)

    def step(i: int) -> Callable[[int], None] | None:
        def report(count: int) -> None:
            done[i] = count
            if progress is not None:
                progress(i, count)

        return report

    def collect(plan: DropPlan) -> None:
        plans.append(plan)
        if planned is not None:
            planned(len(plans) - 1, plan)

    try:
        try:
            for i, time in enumerate(times):
                jump, members = _jump_at(jump_at, time)
                pending.append(
                    drivers.submit(
                        plan_drop,
                        jump,
                        target,
                        heading,
                        seed=seed,
                        executor=pool,
                        workers=workers,
                        progress=step(i),
                        members=members,
                        **options,
                    )
                )
                while len(pending) >= SWEEP_AHEAD:  # keep only SWEEP_AHEAD times' jumps and profiles in flight
                    collect(pending.pop(0).result())
            while pending:
                collect(pending.pop(0).result())
        except BaseException:
            for future in pending:
                future.cancel()
            if own and pool is not None:  # the running samples finish (and remove their folders), the rest stop
                pool.shutdown(wait=True, cancel_futures=True)
            drivers.shutdown(wait=True, cancel_futures=True)
            raise
    except KeyboardInterrupt as stop:
        if isinstance(stop, DispersionInterrupted):
            raise
        raise DispersionInterrupted(sum(done), samples * len(times)) from None
    finally:
        drivers.shutdown(wait=True)
        if own and pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    return PlanSweep(times, tuple(plans), seed)
