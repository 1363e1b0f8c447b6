"""Wind: uniform, a boundary-layer profile, or a table of altitude against wind.

Conventions
-----------
The axes are those of the jump: ``x`` along the aircraft's ground track,
``y`` up (altitude above sea level), ``z`` to the right of the track, so
that ``(x, y, z)`` is right-handed. A wind vector ``(wind_x, wind_z)`` is the
direction the air moves *toward*, in m/s, with no vertical component.

A sounding gives a speed and the true direction the wind blows *from*
(meteorological convention, degrees clockwise from true north). With the
aircraft's true track ``ψ`` (``heading``), a wind of speed ``w`` from ``θ``
has the components

.. math::

    w_x = -w\\cos(θ - ψ), \\qquad w_z = -w\\sin(θ - ψ),

so a wind from dead ahead (``θ = ψ``) is a head wind ``w_x = -w``, and a
wind from the left of the track (``θ = ψ - 90°``) blows toward ``+z``.

The winds
---------
Each wind is a small frozen value object with the same three faces:
``at(y)`` gives the components in numpy, ``declare(m, y)`` gives them on a
GEKKO model as expressions of the altitude variable ``y``, and
``turned(scale, angle)`` gives the same wind scaled and veered (a forecast's
speed and direction error), which :class:`VeeredWind` records.

- :class:`UniformWind`: the same wind at every height.
- :class:`PowerProfile`, :class:`LogProfile`: a boundary-layer profile of
  the height above the ground.
- :class:`WindTable`: a table of altitudes, interpolated linearly and held at
  its end values outside its range.
- :class:`VeeredWind`: any of them scaled and veered.

The model of the wind is continuous in altitude. A profile, and a table of
a few gentle bends, are written in GEKKO with :func:`hinge`, a smooth ``max(u, 0)``,
so that the equations stay differentiable: the smoothing changes the wind by
at most ``SMOOTHING/2`` times the change of slope at a table row, which for
rows at least :data:`MIN_ROW_SPACING` apart is at most ``SMOOTHING/(2·MIN_ROW_SPACING)``
(5e-4) of the change of the wind across the thinnest layer. A table of many
rows (a real sounding), or one that bends more sharply than a model's
elements can follow (:data:`MAX_EXACT_BEND`), is written along the jump's
predicted path instead, as one quadratic of the altitude per grid element
(:meth:`WindTable.declare`), so that its cost does not grow with the number
of rows and the collocation is handed a wind it can follow.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.lazy import CachedState
from paratrooper.physics.algebra import minus, plus
from paratrooper.physics.tables import layer_lines, line_at
from paratrooper.validation import (
    LIMITS,
    MAX_WIND_ROWS,
    check_cell,
    check_column,
    check_heading,
    check_limited,
    check_number,
    check_rows,
    check_switch,
    number_array,
    rounded_up,
    shown,
    source_where,
)

if TYPE_CHECKING:
    from gekko import GEKKO

__all__ = [
    "MAX_EXACT_BEND",
    "MAX_EXACT_KINKS",
    "MAX_SHEAR",
    "MIN_ROW_SPACING",
    "SMOOTHING",
    "WIND_PROFILES",
    "LogProfile",
    "PowerProfile",
    "UniformWind",
    "VeeredWind",
    "Wind",
    "WindTable",
    "Windy",
    "components",
    "declare_wind",
    "fit_residual",
    "hinge",
    "project_quadratic",
    "read_wind_table",
    "table_bends",
    "table_kinks",
    "wind_at",
]

#: Wind profiles: ``uniform`` (the same wind at every height), ``power`` and ``log``.
WIND_PROFILES: tuple[str, ...] = ("uniform", "power", "log")
#: Width of the smooth corner of :func:`hinge` [m].
SMOOTHING = 1e-4
#: Headers a wind table may have: components, or a sounding's speed and direction.
COMPONENT_COLUMNS = ("altitude", "wind_x", "wind_z")
SOUNDING_COLUMNS = ("altitude", "speed", "direction")
#: A table with at most this many rows where its slope changes is declared
#: exactly, one :func:`hinge` per row; a longer one along the predicted path.
#: Each hinge is an intermediate at every collocation node, and a bend inside
#: an element is more than the collocation polynomials can follow: measured
#: on whole jumps against scipy (docs/wind_tables.md), one hinge per row
#: landed 0.5 to 1 mm off with 8 rows, 5 to 12 mm with 20, 2 to 5 cm with 50
#: to 200; the fit 2e-5 m with 8 to 20 rows and within 4 mm with 50 to 2000,
#: at no more cost. Every table of the examples and tests has at most 7
#: rows; those whose bends are gentle for the elements (:data:`MAX_EXACT_BEND`)
#: keep their numbers.
MAX_EXACT_KINKS = 8
#: A short table is declared with one hinge per row only while its bends are
#: gentle for the model's elements: ``Σ_i |Δs|_i·L_i·τ_i`` at most this [m],
#: ``|Δs|_i`` the change of slope of the wind [(m/s)/m] at the rows inside
#: element ``i`` of the predicted path, ``L_i`` its drop [m] and ``τ_i`` its
#: duration [s] (:meth:`WindTable.bend`); otherwise it is fitted along the path
#: as a long one. A bend inside an element departs from the element's straight
#: line by up to ``|Δs|·L``, which the collocation polynomials follow only in
#: part. Measured against scipy (whole jumps on 1-s elements, 6 nodes, one bend
#: moved through an element in steps of 1 m, in free fall at 62 m/s and under a
#: canopy at 9 m/s), the hinges' landing moved by up to 1.4 % of this sum (2.4 cm
#: for 1.77 m under the canopy, 1.5 cm for 1.25 m in free fall), so 0.3 m keeps
#: them within 4 mm. The tests' 5-row table sums 0.81 m over its free fall (with
#: its row at 2000 m moved to 2035 m its hinges landed 9.2 mm off) and is fitted
#: there: 1.2e-4 m off scipy instead of 2.9e-3 m, at the same CPU. The example
#: sounding's pieces sum at most 0.1 m, two 8-row soundings' 0.13 and 0.23 m: they
#: keep their hinges and their numbers. A layer of 4 m/s between rows 10 m apart
#: sums 50 m on a free fall's element, and its hinges landed 0.31 m off, fitted
#: 1.6e-4 m. The sum needs the predicted path of every solve of a short table
#: (about 4 ms, of solves of 100 ms and more).
MAX_EXACT_BEND = 0.3
#: The least spacing of a wind table's rows between which the wind changes [m].
#: Across a thinner layer the wind is not what the model can follow: the hinges'
#: smoothing (:data:`SMOOTHING`) moves the wind at a row by ``SMOOTHING/(2·g)``
#: of the change across a layer ``g`` thick, 5e-4 of it at 0.1 m but 5 % at 1 mm
#: and all of it below 0.1 mm, and the layer's slope, its change over ``g``,
#: scales the model's equations (rows 5e-324 m apart made the slopes overflow).
#: Measured with 4 m/s across the layer, whole jumps at both fidelities, the
#: layer in free fall or under the canopy: rows 0.1 m apart converged in every
#: case and, in free fall, landed as rows 1 cm apart did, within 2e-6 m (a
#: layer this thin is a step to the elements); rows 1 cm apart took 20 solves and 18 s at
#: ``accurate`` instead of 13 and 3 s, and did not converge where the layer was
#: below the free fall (hinges of 400 (m/s)/m); before the layer was fitted, rows
#: 1 mm apart did not converge at ``accurate``, 0.1 mm apart not at ``fast``.
#: A sounding's levels are metres to hundreds of metres apart (a 1-s radiosonde
#: climbs about 5 m a second, a pressure-level file's levels are 25 to 50 hPa
#: apart) and their heights are given to the metre or the decimetre, so a change
#: of the wind across less than 0.1 m is a typing error or a step, which rows
#: 0.1 m apart give as well. Rows closer than this with the same wind (a layer
#: of no shear, such as a ground row held at the lowest level's wind) bend
#: nothing and are taken.
MIN_ROW_SPACING = 0.1
#: The steepest shear between two rows [(m/s)/m]: a step of more than 15 m/s takes rows
#: ``change/MAX_SHEAR`` apart. Measured at ``accurate`` (jumps from 4 km, steps of -60 to 200 m/s
#: across rows 0.1 to 2 m apart, in free fall at 1500 m and under the canopy at 700-800 m): every
#: layer of up to 180 (m/s)/m converged (31 cases), one of four at 200 did not (-40 m/s across
#: 0.2 m), and a layer of 400 or more failed in 9 of 12 cases, the solve far from the layer (2.5 km
#: above it), where the hinges' terms of opposite slope cancel.
MAX_SHEAR = 150.0
#: Terms summed in one GEKKO intermediate when a long table is declared
#: exactly, so that no model line nears GEKKO's 15 000-character limit.
SUM_CHUNK = 100
#: Predicted altitudes closer than this are one knot of the fitted wind [m].
MIN_KNOT_GAP = 1e-3
#: The most characters of a table file's header that a message about its columns shows.
MAX_SHOWN_HEADER = 120
#: How far below a wind table's lowest row the ground may be [m], the wind held at that row's down to it
#: (as the table holds its end values), with a note. A pressure-level file's levels near the ground are
#: 25 hPa apart, 200 to 250 m: held over at most that, the wind is taken no farther from a row than such a
#: file's rows are from each other (and its lowest level, 1000 hPa, lies within 250 m of the sea under a
#: sea-level pressure up to 1030 hPa). Farther down the wind is no table's: a sounding's lowest level is its
#: station's ground, and a ground hundreds of metres below it is most often a ground elevation not given.
MAX_HELD_BELOW: float = 250.0


def held_below(lowest: float, ground: float, what: str) -> str | None:
    """The note that the wind below `what` (its lowest row or level, at `lowest` [m]) is held down to `ground` [m].

    None if the ground is not below it. The ground is at most
    :data:`MAX_HELD_BELOW` below it: the callers refuse a lower one.
    """
    if ground >= lowest:
        return None
    return f"the wind below {what} ({lowest:.6g} m) is held at its value there, down to the ground at {ground:.6g} m"


def heights(altitude: Any) -> np.ndarray:
    """`altitude` [m] as a float array, for a wind's :meth:`Wind.at`; a TypeError for what is not numbers.

    numpy reads ``"100"`` as 100 m and None as NaN: a wind asked at either
    answered as if a height were given. A height that is not finite is a
    :class:`ParameterError` naming ``"altitude"``, for every wind (a table's
    answer to nan was nan, a uniform wind's its wind).
    """
    h = number_array(altitude)
    if h is None:
        raise TypeError(f"altitude must be a number or an array of numbers [m], got {shown(altitude)}")
    if h.size and not np.all(np.isfinite(h)):
        raise ParameterError(
            "altitude", "must be a finite number or array of numbers [m], got a value that is not finite"
        )
    return h


def strongest(wind: Wind, low: float, high: float) -> tuple[float, float]:
    """The largest wind component [m/s] between altitudes `low` and `high` [m], and the altitude where it blows.

    A profile grows with height without bound (a log law with a 10-m
    roughness blew 2546 m/s at 5000 m), a table's largest is at a row, and a
    scale multiplies either: each is checked where the jump flies, against
    the components' own limit (:data:`~paratrooper.validation.LIMITS` ``["wind_x"]``).
    """
    base = wind.wind if isinstance(wind, VeeredWind) else wind
    h = np.linspace(low, high, 65)
    if isinstance(base, WindTable):
        rows = np.asarray(base.altitude, dtype=float)
        h = np.union1d(h, rows[(rows > low) & (rows < high)])
    x, z = base.at(h)
    if isinstance(wind, VeeredWind):  # turned here: the scaled wind itself is refused when it is made
        x, z = _rotate(wind.scale, wind.turn, x, z)
    component = np.maximum(np.abs(x), np.abs(z))
    i = int(np.argmax(component))
    return float(component[i]), float(h[i])


def hinge(u: Any, sqrt: Callable[[Any], Any] = np.sqrt) -> Any:
    """A smooth ``max(u, 0)``: ``(u + sqrt(u² + δ²))/2`` with ``δ = SMOOTHING``.

    `sqrt` is ``numpy.sqrt`` for numbers or a GEKKO model's ``sqrt`` for
    expressions, so one formula serves both.
    """
    return 0.5 * (u + sqrt(u * u + SMOOTHING**2))


def _rotate(scale: float, angle: float, wx: Any, wz: Any) -> tuple[Any, Any]:
    """``s·(w_x cos θ − w_z sin θ, w_x sin θ + w_z cos θ)`` for `angle` θ [degrees] clockwise from above."""
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    return scale * (c * wx - s * wz), scale * (s * wx + c * wz)


def _turn(scale: Any, angle: Any) -> tuple[float, float]:
    """:meth:`Wind.turned`'s `scale` and `angle` as floats, or a :class:`ParameterError` naming the one refused.

    The scale is :class:`VeeredWind`'s, at least 0: a negative one reverses the wind, which is a turn of 180°.
    """
    scale = check_limited("scale", scale, "-", low=0.0, low_inclusive=True)
    return scale, check_number("angle", angle, "degrees")


class Wind(CachedState, ABC):
    """What the models ask of a wind: its components in numpy and on a GEKKO model.

    Subclasses are frozen dataclasses.
    """

    #: The ``wind_profile`` parameter's name for the kind (tables: ``uniform``, as the scenario writes them).
    profile: ClassVar[str] = "uniform"

    @abstractmethod
    def at(self, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
        """Wind toward +x and +z [m/s] at `altitude` above sea level [m] (arrays of its shape)."""

    @abstractmethod
    def declare(self, m: GEKKO, y: Any, *, track: Any = None, layers: Any = None) -> tuple[Any, Any]:
        """Wind toward +x and +z on the GEKKO model `m` at altitude `y` (numbers or expressions).

        `track` is the predicted altitude at each of ``m.time`` (an array, or
        a callable returning one); only a table uses it, a long one or one that
        bends sharply for the elements (:data:`MAX_EXACT_BEND`). `layers`, for a
        grid with a point wherever the solution crosses a table's row: an
        altitude inside the table's layer of each element (one per grid
        point, for the element that starts there), where a table is one
        straight line.
        """

    @abstractmethod
    def turned(self, scale: float, angle: float) -> Wind:
        """The same wind scaled by `scale` [-, at least 0] and veered by `angle` [degrees, clockwise from above].

        A :class:`ParameterError` names ``"scale"`` if it is not a finite
        number >= 0 (a wind reversed is one veered by 180°), ``"angle"`` if
        it is not a finite number.
        """

    @property
    @abstractmethod
    def is_calm(self) -> bool:
        """Whether no wind blows (a zero uniform or profile wind, a table of zeros)."""

    @property
    @abstractmethod
    def has_cross_range(self) -> bool:
        """Whether the wind has a component across the track (along z) anywhere."""

    @property
    def varies(self) -> bool:
        """Whether the wind changes with height."""
        return False

    @property
    def needs_track(self) -> bool:
        """Whether :meth:`declare` wants the predicted path (`track`)."""
        return False

    def track_residual(self, track: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """This wind less what :meth:`declare` gives it along `track`, at the altitudes `at` [m/s].

        Zeros for a wind declared exactly; for a table fitted along the
        track, what the fit smooths away (:func:`fit_residual`).
        """
        zeros = np.zeros(np.shape(at))
        return zeros, zeros

    def on_ground(self, elevation: float) -> Wind:
        """This wind over ground at `elevation` [m] (a profile stands on it; others ignore it)."""
        return self


@dataclass(frozen=True)
class _Components(Wind):
    """A wind given by its components toward +x and +z [m/s], everywhere or at a reference height."""

    x: float = 0.0
    z: float = 0.0

    def _check_components(self) -> None:
        object.__setattr__(self, "x", check_limited("wind_x", self.x, "m/s"))
        object.__setattr__(self, "z", check_limited("wind_z", self.z, "m/s"))

    @property
    def is_calm(self) -> bool:
        return self.x == 0.0 and self.z == 0.0

    @property
    def has_cross_range(self) -> bool:
        return self.z != 0.0


@dataclass(frozen=True)
class UniformWind(_Components):
    """The same wind at every height.

    Parameters
    ----------
    x, z : float
        Wind toward +x (along the track) and +z (right of it) [m/s].

    Raises
    ------
    ParameterError
        ``"wind_x"`` or ``"wind_z"`` if not a finite number.
    """

    def __post_init__(self) -> None:
        self._check_components()

    def at(self, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
        h = heights(altitude)
        return np.full_like(h, self.x), np.full_like(h, self.z)

    def declare(self, m: GEKKO, y: Any, *, track: Any = None, layers: Any = None) -> tuple[Any, Any]:
        return self.x, self.z

    def turned(self, scale: float, angle: float) -> UniformWind:
        x, z = _rotate(*_turn(scale, angle), self.x, self.z)
        return UniformWind(x, z)


#: The reference height and roughness a profile has unless given others [m].
_PROFILE_DEFAULTS: dict[str, float] = {"reference_height": 10.0, "roughness": 0.03}


def check_profile_heights(reference_height: float, roughness: float) -> None:
    """Refuse a profile's roughness at or above its reference height, naming the one of the two that was given.

    A power law's reference height of 0.01 m was blamed on the roughness,
    which the user had not given (its default, 0.03 m, is the height below
    which the profile is held): the one left at its default is not named.
    """
    if roughness < reference_height:
        return
    if roughness == _PROFILE_DEFAULTS["roughness"] and reference_height != _PROFILE_DEFAULTS["reference_height"]:
        raise ParameterError(
            "wind_reference_height",
            f"must be above wind_roughness ({roughness:g} m, the height below which the profile is held), "
            f"got {reference_height:g} m",
        )
    raise ParameterError(
        "wind_roughness", f"must be below wind_reference_height ({reference_height:g} m), got {roughness:g} m"
    )


@dataclass(frozen=True)
class _Profile(_Components):
    """A boundary-layer profile: the reference wind times a shape of the height above the ground."""

    reference_height: float = field(default=_PROFILE_DEFAULTS["reference_height"], kw_only=True)
    roughness: float = field(default=_PROFILE_DEFAULTS["roughness"], kw_only=True)
    ground: float | None = field(default=None, kw_only=True)
    #: Whether the ground was the jump's (:meth:`on_ground` of a profile given none): it moves with the jump's.
    follows_ground: bool = field(default=False, kw_only=True, repr=False, compare=False)

    def _check(self) -> None:
        self._check_components()
        ref = check_limited("wind_reference_height", self.reference_height, "m", low=0.0)
        object.__setattr__(self, "reference_height", ref)
        object.__setattr__(self, "roughness", check_limited("wind_roughness", self.roughness, "m", low=0.0))
        check_profile_heights(ref, self.roughness)
        if self.ground is not None:
            object.__setattr__(self, "ground", check_limited("ground_elevation", self.ground, "m"))

    @abstractmethod
    def shape(self, height: Any, log: Callable[[Any], Any] = np.log, sqrt: Callable[[Any], Any] = np.sqrt) -> Any:
        """The wind over its reference wind at `height` above the ground [m] [-]."""

    @property
    def _ground(self) -> float:
        return 0.0 if self.ground is None else self.ground

    def _clamped(self, height: Any, sqrt: Callable[[Any], Any]) -> Any:
        """``max(h, z_0)``, smoothly (:func:`hinge`), so the profile is defined down to the ground and below."""
        return self.roughness + hinge(height - self.roughness, sqrt)

    def at(self, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
        shape = self.shape(heights(altitude) - self._ground)
        return self.x * shape, self.z * shape

    def declare(self, m: GEKKO, y: Any, *, track: Any = None, layers: Any = None) -> tuple[Any, Any]:
        shape = m.Intermediate(self.shape(y - self._ground, m.log, m.sqrt))
        return self.x * shape, self.z * shape

    def turned(self, scale: float, angle: float) -> _Profile:
        x, z = _rotate(*_turn(scale, angle), self.x, self.z)
        return dataclasses.replace(self, x=x, z=z)

    def on_ground(self, elevation: float) -> _Profile:
        if self.ground == elevation:
            return self
        if self.ground is None or self.follows_ground:  # a jump's ground changed (varied, with_) moves it along
            return dataclasses.replace(self, ground=elevation, follows_ground=True)
        if self.ground != elevation:
            raise ParameterError(
                "ground_elevation",
                f"the wind profile stands on ground at {self.ground:g} m but the jump's ground is at "
                f"{elevation:g} m; give the profile ground=None to put it on the jump's ground",
            )
        return self

    @property
    def varies(self) -> bool:
        return True


@dataclass(frozen=True)
class PowerProfile(_Profile):
    """A power-law wind profile, ``w(h) = w_r·(h/h_r)^α`` above the ground.

    Parameters
    ----------
    x, z : float
        Wind toward +x and +z at the reference height [m/s].
    reference_height : float, keyword-only
        Height above the ground ``h_r`` of the reference wind [m].
    roughness : float, keyword-only
        Height ``z_0`` below which the profile is held at its value there
        [m], so that the wind is defined down to the ground and below it.
    ground : float or None, keyword-only
        Altitude of the ground the profile stands on [m]; None puts it on
        the jump's ground (:meth:`on_ground`), 0 when used on its own.
    exponent : float, keyword-only
        Exponent ``α`` [-], from 0 (excluded) to 1; 1/7 is neutral air over open land.

    Raises
    ------
    ParameterError
        Naming ``wind_x``, ``wind_z``, ``wind_reference_height``,
        ``wind_roughness`` (also when not below the reference height) or
        ``wind_exponent``.

    Notes
    -----
    ``w(h) = w_r·(max(h, z_0)/h_r)^α``, the maximum written with
    :func:`hinge` in numpy and in GEKKO alike.

    References
    ----------
    .. [1] Peterson, E. W., & Hennessey, J. P. (1978). On the use of power
       laws for estimates of wind power potential. Journal of Applied
       Meteorology, 17(3), 390-394.
    """

    exponent: float = field(default=1.0 / 7.0, kw_only=True)

    profile: ClassVar[str] = "power"

    def __post_init__(self) -> None:
        self._check()
        object.__setattr__(self, "exponent", check_limited("wind_exponent", self.exponent, "-", low=0.0, high=1.0))

    def shape(self, height: Any, log: Callable[[Any], Any] = np.log, sqrt: Callable[[Any], Any] = np.sqrt) -> Any:
        return (self._clamped(height, sqrt) / self.reference_height) ** self.exponent


@dataclass(frozen=True)
class LogProfile(_Profile):
    """A logarithmic wind profile, ``w(h) = w_r·ln(h/z_0)/ln(h_r/z_0)`` above the ground.

    Parameters
    ----------
    x, z : float
        Wind toward +x and +z at the reference height [m/s].
    reference_height : float, keyword-only
        Height above the ground ``h_r`` of the reference wind [m].
    roughness : float, keyword-only
        Roughness length ``z_0`` [m] (0.03: open flat terrain); below it the
        wind is zero.
    ground : float or None, keyword-only
        Altitude of the ground the profile stands on [m]; None puts it on
        the jump's ground (:meth:`on_ground`), 0 when used on its own.

    Raises
    ------
    ParameterError
        Naming ``wind_x``, ``wind_z``, ``wind_reference_height`` or
        ``wind_roughness`` (also when not below the reference height).

    Notes
    -----
    ``w(h) = w_r·ln(max(h, z_0)/z_0)/ln(h_r/z_0)``, the maximum written with
    :func:`hinge` in numpy and in GEKKO alike.

    References
    ----------
    .. [1] Stull, R. B. (1988). An Introduction to Boundary Layer
       Meteorology. Kluwer, section 9.7.
    """

    profile: ClassVar[str] = "log"

    def __post_init__(self) -> None:
        self._check()

    def shape(self, height: Any, log: Callable[[Any], Any] = np.log, sqrt: Callable[[Any], Any] = np.sqrt) -> Any:
        return log(self._clamped(height, sqrt) / self.roughness) / math.log(self.reference_height / self.roughness)


def project_quadratic(knots: np.ndarray, altitude: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """L2 projection of a table's linear interpolant onto the continuous piecewise quadratics on `knots`.

    Parameters
    ----------
    knots : numpy.ndarray
        Increasing altitudes of the fit's knots [m], at least two.
    altitude, values : numpy.ndarray
        The table: increasing altitudes [m] and values, interpolated
        linearly and held at the end values outside.

    Returns
    -------
    ends : numpy.ndarray
        The fit's values at `knots`.
    middles : numpy.ndarray
        Its values half-way between consecutive knots.

    Notes
    -----
    With the quadratic Lagrange basis ``φ_k`` of the knots and the
    mid-points, the fit ``P = Σ c_k φ_k`` solves ``Σ_j (∫φ_k φ_j) c_j = ∫ T φ_k``
    for every ``k``, ``T`` being the table's interpolant: ``P`` keeps the
    integral of ``T`` against every continuous piecewise quadratic on the
    knots, so its mean over the whole range, and ``P = T`` where ``T`` is one
    straight line.
    The right-hand sides are exact (Simpson's rule on the pieces between
    knots and rows, where the integrand is cubic). On an element of length
    ``L`` the mass matrix is ``L/30·[[4, 2, −1], [2, 16, 2], [−1, 2, 4]]``;
    the mid-point values are eliminated element by element, which leaves a
    tridiagonal system for the knot values (``scipy.linalg.solve_banded``).
    """
    inside = altitude[(altitude > knots[0]) & (altitude < knots[-1])]
    points = np.union1d(knots, inside)
    lo, hi = points[:-1], points[1:]
    k = np.clip(np.searchsorted(knots, lo, side="right") - 1, 0, knots.size - 2)
    start, width = knots[k], knots[k + 1] - knots[k]

    def weighted(y: np.ndarray) -> np.ndarray:
        return np.interp(y, altitude, values) * np.stack(_quadratic_basis((y - start) / width))

    # Simpson's rule, exact for the cubic T·φ on each piece
    moments = (hi - lo) / 6.0 * (weighted(lo) + 4.0 * weighted(0.5 * (lo + hi)) + weighted(hi))
    n = knots.size - 1
    r_low, r_mid, r_high = (np.bincount(k, weights=moments[i], minlength=n) for i in range(3))
    widths = np.diff(knots)
    # mid-point row: L/30·(2 c_k + 16 m_k + 2 c_k+1) = r_mid; substituted into the knot rows
    rhs = np.zeros(knots.size)
    rhs[:-1] += r_low - r_mid / 8.0
    rhs[1:] += r_high - r_mid / 8.0
    diag = np.zeros(knots.size)
    diag[:-1] += widths / 8.0
    diag[1:] += widths / 8.0
    # the tridiagonal system in LAPACK's banded form: super-, main and sub-diagonal
    off = -widths / 24.0
    from scipy.linalg import solve_banded  # scipy loads when used: `import paratrooper` stays light

    ends = solve_banded((1, 1), np.array([np.concatenate([[0.0], off]), diag, np.concatenate([off, [0.0]])]), rhs)
    middles = (30.0 * r_mid / widths - 2.0 * ends[:-1] - 2.0 * ends[1:]) / 16.0
    return ends, middles


@dataclass(frozen=True)
class WindTable(Wind):
    """Wind components at a list of altitudes, interpolated linearly between them.

    Parameters
    ----------
    altitude : sequence of float
        Altitudes above sea level [m], strictly increasing; at least two.
        Consecutive rows between which the wind changes at least
        :data:`MIN_ROW_SPACING` (0.1 m) apart.
    wind_x, wind_z : sequence of float
        Wind toward ``+x`` (along the track) and ``+z`` (right of it) at each
        altitude [m/s].
    source : str or None
        Where the table came from (a file name), for messages and outputs.

    Raises
    ------
    ParameterError
        ``"wind_table"`` if a column is not a list of finite numbers, the
        columns differ in length, there are fewer than two rows or more than
        :data:`~paratrooper.validation.MAX_WIND_ROWS`, a value is outside its
        range in :data:`~paratrooper.validation.LIMITS` (``table_altitude``,
        ``wind_x``, ``wind_z``), the altitudes are not strictly increasing,
        or two consecutive rows between which the wind changes are less than
        :data:`MIN_ROW_SPACING` apart.

    Notes
    -----
    The table's wind is ``w(h) = w_0 + Σ_k Δs_k·max(h − h_k, 0)``, the
    linear interpolant written with the change of slope ``Δs_k`` at each
    row ``h_k`` (zero slope beyond the ends). :meth:`at` evaluates it in
    numpy (``numpy.interp``); :meth:`declare` writes it on a GEKKO model:
    exactly, with :func:`hinge` for each row, if at most
    :data:`MAX_EXACT_KINKS` rows change the slope and its bends are gentle
    for the model's elements (:data:`MAX_EXACT_BEND`), otherwise along the
    predicted path.

    Rows closer than :data:`MIN_ROW_SPACING` between which the wind changes
    are refused: across a thinner layer the hinges' smoothing, and the slope
    of the layer's line, are more than the model can follow (the constant's
    comment has the measurements). A step of the wind is two rows at least
    that far apart. Closer rows with the same wind are a layer of no shear,
    which bends nothing, and are taken.
    """

    altitude: tuple[float, ...]
    wind_x: tuple[float, ...]
    wind_z: tuple[float, ...]
    source: str | None = None
    #: The file read, as an absolute path when it was read (:func:`paratrooper.io.files.file_origin`), or None:
    #: the file no output may be written over (:func:`paratrooper.scenario.jump.jump_inputs`) wherever the
    #: process has moved since. No part of the table's value.
    origin: str | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        where = source_where(self.source, "wind_table")
        columns = {}
        for name in COMPONENT_COLUMNS:
            numbers = check_column("wind_table", name, getattr(self, name), where, too_many=": thin the sounding")
            columns[name] = numbers
            object.__setattr__(self, name, numbers)
        check_rows("wind_table", [len(v) for v in columns.values()], where)
        # the ranges of a uniform wind's components, and of the altitudes a sounding reaches
        for name, limit in (("altitude", "table_altitude"), ("wind_x", "wind_x"), ("wind_z", "wind_z")):
            low, high = LIMITS[limit].low, LIMITS[limit].high
            values = np.asarray(columns[name])
            i = _first_outside(values, low, high)
            if i is not None:
                raise ParameterError(
                    "wind_table",
                    f"{name}{where} must be from {low:g} to {high:g} [{LIMITS[limit].unit}]; "
                    f"row {i + 1} of the table has {values[i]:.6g}",
                )
        steps = np.diff(self.altitude)
        if np.any(steps <= 0):
            i = int(np.nonzero(steps <= 0)[0][0])
            what = "duplicated" if steps[i] == 0 else "not increasing"
            raise ParameterError(
                "wind_table",
                f"altitudes{where} must be strictly increasing; {self.altitude[i + 1]:g} m (row {i + 2} of the table) is {what}",
            )
        # rows written 0.1 m apart differ by a little less in floats (3000.1 - 3000 = 0.09999999999990905);
        # rows closer with the same wind are a layer of no shear, no bend for the model (a weather
        # file's ground row, held at its lowest level's wind, 4 cm below that level)
        change = np.hypot(np.diff(columns["wind_x"]), np.diff(columns["wind_z"]))
        need = np.maximum(MIN_ROW_SPACING, change / MAX_SHEAR)
        close = np.nonzero((steps < need * (1.0 - 1e-9)) & (change > 0.0))[0]
        if close.size:
            i = int(close[0])
            raise ParameterError(
                "wind_table",
                f"altitudes{where} must be at least {MIN_ROW_SPACING:g} m apart where the wind changes, and "
                f"1 m for each {MAX_SHEAR:g} m/s of the change; {self.altitude[i + 1]:.10g} m (row {i + 2} of the "
                f"table) is {steps[i]:.3g} m above {self.altitude[i]:.10g} m (row {i + 1}), the wind changing by "
                f"{change[i]:.3g} m/s: the model cannot follow it across so thin a layer; write this step as rows "
                f"{rounded_up(float(need[i])):g} m apart",
            )

    @functools.cached_property
    def _arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The columns as numpy arrays, made once (not fields: equality and the file layout are the tuples)."""
        return np.asarray(self.altitude), np.asarray(self.wind_x), np.asarray(self.wind_z)

    @functools.cached_property
    def _floats(self) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
        """The rows and each layer's slopes of both components as Python floats, made once."""
        h, wx, wz = self._arrays
        return (
            h.tolist(),
            wx.tolist(),
            wz.tolist(),
            (np.diff(wx) / np.diff(h)).tolist(),
            (np.diff(wz) / np.diff(h)).tolist(),
        )

    def at(self, altitude: Any) -> tuple[Any, Any]:
        """Wind components [m/s] at `altitude` [m], linear between rows, held outside them.

        Floats for a float altitude, as an integrator asks at every step
        (:func:`~paratrooper.physics.tables.line_at`: numpy's numbers, in
        floats); arrays of the altitudes' shape otherwise. A
        :class:`ParameterError` names ``"altitude"`` if one is not finite
        (nan, the interpolant's answer, is no wind), as an atmosphere's does.
        """
        if isinstance(altitude, float) and math.isfinite(altitude):
            h, wx, wz, sx, sz = self._floats
            return line_at(h, wx, sx, altitude), line_at(h, wz, sz, altitude)
        rows, along, across = self._arrays
        y = heights(altitude)
        return np.asarray(np.interp(y, rows, along)), np.asarray(np.interp(y, rows, across))

    def slopes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Knots and the change of slope of each component there, zero slope outside.

        The table is then ``w(h) = w_0 + Σ_k Δs_k · max(h - h_k, 0)``.
        """
        h = self._arrays[0]
        out = []
        for values in self._arrays[1:]:
            s = np.diff(values) / np.diff(h)
            out.append(np.diff(np.concatenate([[0.0], s, [0.0]])))
        return h, out[0], out[1]

    @property
    def kinks(self) -> int:
        """Number of rows where the slope of either component changes."""
        _, dx, dz = self.slopes()
        return int(np.count_nonzero((dx != 0.0) | (dz != 0.0)))

    def bend(self, track: np.ndarray, time: np.ndarray) -> float:
        """How sharply the table bends for the elements of a path: ``Σ_i |Δs|_i·L_i·τ_i`` [m].

        Parameters
        ----------
        track : numpy.ndarray
            The altitude at each grid point [m] (a phase's predicted path).
        time : numpy.ndarray
            The grid's times [s], one per point of `track`.

        Returns
        -------
        float
            Over the elements, the change of slope of the wind (both
            components, ``hypot(Δs_x, Δs_z)``) at the rows strictly inside
            each [(m/s)/m], times its drop ``L_i`` [m] and its duration
            ``τ_i`` [s]. A bend departs from the element's straight line by up
            to ``|Δs|·L``, over the element's time: this is the wind's
            departure that the collocation must follow, integrated over the
            path (:data:`MAX_EXACT_BEND`). A row at a grid point bends
            between elements and counts nothing.
        """
        knots, dx, dz = self.slopes()
        total = np.concatenate([[0.0], np.cumsum(np.hypot(dx, dz))])
        low, high = np.minimum(track[:-1], track[1:]), np.maximum(track[:-1], track[1:])
        # the rows strictly between an element's ends: those above `low` and below `high`
        inside = total[np.searchsorted(knots, high, side="left")] - total[np.searchsorted(knots, low, side="right")]
        return float(np.sum(np.maximum(inside, 0.0) * (high - low) * np.diff(time)))

    def _sharp_track(self, m: GEKKO, track: Any) -> np.ndarray | None:
        """The predicted path if this short table bends too sharply for `m`'s elements along it; None otherwise.

        None too where the path is not one finite altitude per grid point
        (the hinges then stand, as for a table declared without a track).
        The elements' durations are ``m.time``'s: on a model with a free end
        time that clock runs from 0 to 1, so the sum is the piece's over its
        duration, too small; a short table is solved there on a grid with a
        point at each of its rows (`layers`) unless the settings say otherwise
        (``table_rows``).
        """
        path = np.asarray(track() if callable(track) else track, dtype=float)
        time = np.asarray(m.time, dtype=float)
        if path.shape != time.shape or path.size < 2 or not np.all(np.isfinite(path)):
            return None
        return path if self.bend(path, time) > MAX_EXACT_BEND else None

    @property
    def needs_track(self) -> bool:
        return self.kinks > MAX_EXACT_KINKS

    def track_residual(self, track: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not self.needs_track:
            return super().track_residual(track, at)
        h, wx, wz = self._arrays
        return fit_residual(h, wx, track, at), fit_residual(h, wz, track, at)

    @property
    def is_calm(self) -> bool:
        # a table of zeros is a calm, on every track: beside a scenario's heading it barred every other
        return not (np.any(self._arrays[1] != 0.0) or np.any(self._arrays[2] != 0.0))

    @property
    def has_cross_range(self) -> bool:
        return bool(np.any(self._arrays[2] != 0.0))

    @property
    def varies(self) -> bool:
        return True

    def turned(self, scale: float, angle: float) -> WindTable:
        """The table with every row's wind scaled and veered (the interpolant is turned with it): :meth:`Wind.turned`."""
        scale, angle = _turn(scale, angle)
        wx, wz = _rotate(scale, angle, self._arrays[1], self._arrays[2])
        try:
            return WindTable(self.altitude, tuple(wx), tuple(wz), self.source, self.origin)
        except ParameterError as exc:  # the scale's fault, not the table's columns
            raise ParameterError("scale", f"{scale:g} takes the table's winds out of range: {exc.message}") from None

    def declare(self, m: GEKKO, y: Any, *, track: Any = None, layers: Any = None) -> tuple[Any, Any]:
        """The table's wind on the GEKKO model `m` at altitude `y`.

        Parameters
        ----------
        m : GEKKO
            The model, with its time grid set.
        y : GEKKO Var
            The altitude [m].
        track : array_like or callable, optional
            The predicted altitude at each point of ``m.time`` [m] (or a
            function returning it), used when the table is long
            (:attr:`needs_track`) or bends more sharply than the elements can
            follow (:data:`MAX_EXACT_BEND`).
        layers : array_like, optional
            For a grid with a point wherever the solution crosses a row: an
            altitude inside the table's layer of each element [m], one per
            grid point (for the element that starts there). The table is
            then each layer's straight line ``a_i + b_i·y``, its coefficients
            GEKKO parameters: exact between the points, two parameters per
            component whatever the number of rows.

        Returns
        -------
        (GEKKO expression, GEKKO expression)
            The wind toward +x and +z [m/s].

        Notes
        -----
        A table of at most :data:`MAX_EXACT_KINKS` slope changes whose bends
        along the `track` are gentle for the elements (:meth:`bend` at most
        :data:`MAX_EXACT_BEND`), or any table without a `track`, is
        ``w_0 + Σ_k Δs_k·hinge(y − h_k)``, one intermediate per row, summed
        :data:`SUM_CHUNK` rows at a time. A short table that bends more
        sharply (a thin layer across which the wind changes by metres a
        second: to the elements a step) is fitted along the track as a long
        one: its hinges are exact in the model, but a bend inside an element
        is more than the collocation polynomials can follow, and a layer of
        4 m/s between rows 10 m apart crossed in free fall landed 0.3 m off.

        A longer table is fitted along the track. The predicted altitudes
        ``Y_i`` at the grid times are the knots of a continuous piecewise
        quadratic ``P`` of the altitude, the L2 projection of the table
        (:func:`project_quadratic`, which keeps the integral of the wind
        against every continuous piecewise quadratic on the knots), and on each element the
        wind is ``A_i + (B_i + C_i·u)·u`` with ``u = y − Y_i``, that element's
        piece of ``P``, its coefficients GEKKO parameters (beyond the
        element, ``u`` outside ``[0, L]``, the piece goes on as its tangent,
        so that a first guess far from the track sees a bounded wind). GEKKO holds a
        parameter at its value at the start of an element on the element's
        interior nodes, and takes the next value at the end node, which
        ``P``'s continuity makes agree. The cost is that of a uniform wind
        whatever the number of rows, and only the rows the jump crosses
        enter the fit. The collocation polynomials cannot follow a wind that
        bends inside an element anyway: measured on whole jumps against
        scipy with the exact table, the fit landed within a few millimetres
        where one hinge per row was up to centimetres off, and a linear fit
        (two coefficients per element) 1 cm off for a table of a row every
        2.5 m (``docs/wind_tables.md``).
        """
        if layers is not None:
            return self._declare_layers(m, y, np.asarray(layers, dtype=float))
        if track is not None and self.needs_track:
            return self._declare_along(m, y, np.asarray(track() if callable(track) else track, dtype=float))
        if track is not None:
            sharp = self._sharp_track(m, track)
            if sharp is not None:
                return self._declare_along(m, y, sharp)
        knots, dx, dz = self.slopes()
        _, wx, wz = self._arrays
        rows = [
            (float(k), float(sx), float(sz)) for k, sx, sz in zip(knots, dx, dz, strict=True) if sx != 0.0 or sz != 0.0
        ]
        if len(rows) <= MAX_EXACT_KINKS:
            ex, ez = float(wx[0]), float(wz[0])
            for k, sx, sz in rows:
                u = m.Intermediate(hinge(minus(y, k), m.sqrt))
                ex, ez = plus(ex, sx * u), plus(ez, sz * u)
            return ex, ez
        hinges = [m.Intermediate(hinge(minus(y, k), m.sqrt)) for k, _, _ in rows]
        return (
            _chunked_sum(m, float(wx[0]), [sx for _, sx, _ in rows], hinges),
            _chunked_sum(m, float(wz[0]), [sz for _, _, sz in rows], hinges),
        )

    def _declare_layers(self, m: GEKKO, y: Any, layers: np.ndarray) -> tuple[Any, Any]:
        """The table as the straight line of each element's layer, its coefficients parameters (see :meth:`declare`).

        GEKKO holds a parameter at its value at the start of an element on
        the element's interior nodes and takes the next value at its end
        node; there the solution is at a row (or the grid's end), where the
        lines of the two layers meet.
        """
        size = len(m.time)
        if layers.shape != (size,) or not np.all(np.isfinite(layers)):
            raise ValueError(f"layers must hold one finite altitude per grid point ({size}), got shape {layers.shape}")
        out = []
        for values in self._arrays[1:]:
            # the line through the rows below and above each layer's altitude (level beyond the table)
            intercept, slope = layer_lines(self._arrays[0], values, layers)
            out.append(m.Param(value=intercept) + m.Param(value=slope) * y)
        return out[0], out[1]

    def _declare_along(self, m: GEKKO, y: Any, track: np.ndarray) -> tuple[Any, Any]:
        """The table fitted element by element along the predicted altitudes `track` (see :meth:`declare`)."""
        size = len(m.time)
        if track.shape != (size,) or not np.all(np.isfinite(track)):
            raise ValueError(f"track must hold one finite altitude per grid point ({size}), got shape {track.shape}")
        # knots: the predicted altitudes, increasing, without near-duplicates
        knots = np.sort(track)
        keep = np.concatenate([[True], np.diff(knots) > MIN_KNOT_GAP])
        knots = knots[keep]
        if knots.size < 2:
            knots = np.array([track[0] - 1.0, track[0] + 1.0])
        # each grid point carries the piece of the element that starts there (the last one its own)
        mid = 0.5 * (track + np.append(track[1:], track[-1]))
        piece = np.clip(np.searchsorted(knots, mid, side="right") - 1, 0, knots.size - 2)
        low, width = knots[piece], knots[piece + 1] - knots[piece]
        u = m.Intermediate(y - m.Param(value=low))
        # u held to the element, [0, L]: beyond it the piece goes on as its tangent,
        # so that an iterate far from the track (the first guess) sees no runaway square
        length = m.Param(value=width)
        inside = m.Intermediate(hinge(u, m.sqrt) - hinge(u - length, m.sqrt))
        out = []
        for values in self._arrays[1:]:
            ends, middles = project_quadratic(knots, self._arrays[0], values)
            c0, cm, c1 = ends[piece], middles[piece], ends[piece + 1]
            # c0·φ0 + cm·φm + c1·φ1 with x = u/L: 1 − 3x + 2x², 4x − 4x², −x + 2x²
            linear = (-3.0 * c0 + 4.0 * cm - c1) / width
            square = (2.0 * c0 - 4.0 * cm + 2.0 * c1) / width**2
            out.append(
                m.Param(value=c0) + m.Param(value=linear) * u + m.Param(value=square) * inside * (2 * u - inside)
            )
        return out[0], out[1]


def fit_residual(altitude: np.ndarray, values: np.ndarray, track: np.ndarray, at: np.ndarray) -> np.ndarray:
    """A table less its fit along `track` (:func:`project_quadratic`), at the altitudes `at`.

    Parameters
    ----------
    altitude, values : numpy.ndarray
        The table, as for :func:`project_quadratic`.
    track : numpy.ndarray
        The fit's knots [m], any order (a phase's predicted altitudes at its grid times).
    at : numpy.ndarray
        Altitudes [m] inside the knots' range.

    Returns
    -------
    numpy.ndarray
        ``T − P`` at `at`, in the values' unit: what the fit smooths away.
    """
    knots = np.unique(np.asarray(track, dtype=float))
    at = np.asarray(at, dtype=float)
    if knots.size < 2:
        return np.zeros_like(at)
    ends, middles = project_quadratic(knots, altitude, values)
    k = np.clip(np.searchsorted(knots, at, side="right") - 1, 0, knots.size - 2)
    low, middle, high = _quadratic_basis((at - knots[k]) / (knots[k + 1] - knots[k]))
    return np.interp(at, altitude, values) - (ends[k] * low + middles[k] * middle + ends[k + 1] * high)


def _quadratic_basis(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The quadratic Lagrange basis on an element at its fraction `x` [0 to 1]: its start's, middle's and end's."""
    return (1.0 - x) * (1.0 - 2.0 * x), 4.0 * x * (1.0 - x), x * (2.0 * x - 1.0)


def _chunked_sum(m: GEKKO, start: float, weights: list[float], terms: list[Any]) -> Any:
    """``start + Σ w_k·t_k`` as a sum of intermediates of :data:`SUM_CHUNK` terms each."""
    total: Any = start
    for i in range(0, len(terms), SUM_CHUNK):
        part: Any = 0.0
        for w, t in zip(weights[i : i + SUM_CHUNK], terms[i : i + SUM_CHUNK], strict=True):
            part = plus(part, w * t)
        total = plus(total, m.Intermediate(part))
    return total


@dataclass(frozen=True)
class VeeredWind(Wind):
    """A wind scaled and veered as a whole: a forecast's speed and direction error.

    Parameters
    ----------
    wind : Wind
        The forecast wind.
    scale : float
        Factor on the whole wind [-], at least 0.
    turn : float
        Veer, clockwise seen from above [degrees, -180 to 180].

    Raises
    ------
    ParameterError
        ``"scale"`` or ``"turn"`` if out of range; ``"wind"`` if `wind` is
        not a wind.

    Notes
    -----
    Veering by θ turns the direction the wind blows from, and so the vector,
    clockwise: ``(w_x, w_z) → s·(w_x cos θ − w_z sin θ, w_x sin θ + w_z cos θ)``.
    The map is linear, so the veered wind is the same kind of wind with
    turned components (:meth:`Wind.turned`): a table with turned rows, a
    profile with a turned reference wind.
    """

    wind: Wind
    scale: float = 1.0
    turn: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.wind, Wind) or isinstance(self.wind, VeeredWind):
            raise ParameterError("wind", f"must be a uniform wind, a profile or a table, got {self.wind!r}")
        # its own fields' names: a jump's flat wind_scale and wind_turn are checked, and named so, before it
        object.__setattr__(self, "scale", check_limited("scale", self.scale, "-", low=0.0, low_inclusive=True))
        angle = check_limited("turn", self.turn, "degrees", low=-180.0, low_inclusive=True, high=180.0)
        object.__setattr__(self, "turn", angle)

    @functools.cached_property
    def effective(self) -> Wind:
        """The scaled and veered wind itself (made once)."""
        return self.wind.turned(self.scale, self.turn)

    def at(self, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
        return self.effective.at(altitude)

    def declare(self, m: GEKKO, y: Any, *, track: Any = None, layers: Any = None) -> tuple[Any, Any]:
        return self.effective.declare(m, y, track=track, layers=layers)

    def turned(self, scale: float, angle: float) -> Wind:
        return self.effective.turned(scale, angle)

    def on_ground(self, elevation: float) -> VeeredWind:
        base = self.wind.on_ground(elevation)
        return self if base is self.wind else VeeredWind(base, self.scale, self.turn)

    @property
    def is_calm(self) -> bool:
        return self.scale == 0.0 or self.wind.is_calm

    @property
    def has_cross_range(self) -> bool:
        return not self.is_calm and self.effective.has_cross_range

    @property
    def varies(self) -> bool:
        return self.wind.varies

    @property
    def needs_track(self) -> bool:
        return self.wind.needs_track

    def track_residual(self, track: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.effective.track_residual(track, at)


def _first_outside(values: np.ndarray, low: float, high: float) -> int | None:
    """The index of the first of `values` outside ``[low, high]``; None when all are inside."""
    outside = np.nonzero((values < low) | (values > high))[0]
    return int(outside[0]) if outside.size else None


#: The columns of a weather profile's wind table (``paratrooper weather --csv``), read as a wind table and
#: as an atmosphere table: the reader allows them beside either layout.
PROFILE_TABLE_COLUMNS: tuple[tuple[str, str], ...] = (
    ("altitude", "m above sea level"),
    ("speed", "m/s"),
    ("direction", "degrees true, the direction the wind blows from"),
    ("wind_north", "m/s toward the north"),
    ("wind_east", "m/s toward the east"),
    ("temperature", "K"),
    ("pressure", "Pa"),
    ("density", "kg/m³"),
)


def read_wind_table(path: str | Path, heading: float | None = None, *, on_map: bool = False) -> WindTable:
    """Read a wind table from a CSV file.

    Parameters
    ----------
    path : str or Path
        A CSV file with a header row. Either ``altitude,wind_x,wind_z``
        (m, m/s, m/s: components toward +x and +z) or
        ``altitude,speed,direction`` (m, m/s, degrees true the wind blows
        from, as a sounding gives it), and optionally the columns a weather
        profile's table adds (:data:`PROFILE_TABLE_COLUMNS`:
        ``wind_north,wind_east,temperature,pressure,density``), which are not
        read; any other column is refused. Blank lines and lines starting with
        ``#`` are ignored. Altitudes are above sea
        level, on the jump's ``y`` axis.
    heading : float, optional
        The aircraft's true track [degrees, 0 to 360]: needed for a
        speed-and-direction table, refused for a component table.
    on_map : bool
        The heading also places the jump on the map (``plan``, ``--exit``):
        a component table then takes it without complaint and is kept as it is.

    Raises
    ------
    ParameterError
        Naming ``path`` if it is not a str or a path object. Naming
        ``wind_table``, if the file is missing, unreadable or larger than
        :data:`~paratrooper.io.files.MAX_INPUT_BYTES`, a column is missing or
        not read (the other layout's, an unknown one), a cell is not a number, the table has more than
        :data:`~paratrooper.validation.MAX_WIND_ROWS` rows, or the altitudes
        are not strictly increasing.
    """
    on_map = check_switch("on_map", on_map)  # "no" and "y" were taken by their truth
    from paratrooper.io.files import check_row_width, file_origin, unique_columns

    path, where, lines = _table_file(path)
    unique_columns(lines[0][1], where, f"its header (line {lines[0][0]})", "wind_table")
    if len(lines) - 1 > MAX_WIND_ROWS:  # before any cell is read as a number
        raise ParameterError(
            "wind_table", f"{where} has {len(lines) - 1} rows, at most {MAX_WIND_ROWS}: thin the sounding"
        )
    header = [h.strip().lower() for h in lines[0][1]]
    has_components = _layout(header, where) == "components"
    names = COMPONENT_COLUMNS if has_components else SOUNDING_COLUMNS
    # a column read by neither was dropped without a word (wind_x beside speed,direction, a typed wind_y);
    # the weather profile's own columns stay, its CSV being the atmosphere table too
    extras = [c for c, _ in PROFILE_TABLE_COLUMNS if c not in COMPONENT_COLUMNS + SOUNDING_COLUMNS]
    unused = next((c for c in header if c and c not in names and c not in extras), None)
    if unused is not None:
        shown = unused if len(unused) <= MAX_SHOWN_HEADER else unused[: MAX_SHOWN_HEADER - 3] + "..."
        raise ParameterError(
            "wind_table",
            f"{where} has column {shown!r} beside {','.join(names)}, which is not read; its header must name "
            f"altitude,wind_x,wind_z or altitude,speed,direction, and may add {','.join(extras)}",
        )
    index = [header.index(c) for c in names]
    table: dict[str, list[float]] = {c: [] for c in names}
    for number, row in lines[1:]:
        check_row_width(row, len(header), number, where, "wind_table")
        for name, i in zip(names, index, strict=True):
            table[name].append(check_cell("wind_table", row[i], name, number, where))
    if has_components:
        if heading is not None and not on_map:
            raise ParameterError("heading", "applies to a speed,direction wind table only; this table has components")
        return WindTable(
            tuple(table["altitude"]), tuple(table["wind_x"]), tuple(table["wind_z"]), str(path), file_origin(path)
        )
    if heading is None:
        raise ParameterError("heading", f"is needed to turn the speed,direction table {where} into x and z components")
    heading = check_heading("heading", heading)
    speed, direction = np.array(table["speed"]), np.array(table["direction"])
    fastest = LIMITS["wind_speed"].high  # named as the file has it
    for name, values, high, unit in (("speed", speed, fastest, "m/s"), ("direction", direction, 360.0, "degrees")):
        first = _first_outside(values, 0.0, high)
        if first is not None:
            raise ParameterError(
                "wind_table",
                f"{name} in {where} must be from 0 to {high:g} [{unit}]; line {lines[first + 1][0]} of the file "
                f"has {values[first]:g}",
            )
    wind_x, wind_z = components(speed, direction, heading)
    return WindTable(tuple(table["altitude"]), tuple(wind_x), tuple(wind_z), str(path), file_origin(path))


def _layout(header: list[str], where: str) -> str:
    """``"components"`` or ``"speed,direction"``: the layout a wind table's `header` (lower case) names.

    Raises
    ------
    ParameterError
        ``wind_table``, naming the file `where`, for a header of both layouts or of neither.
    """
    has_components = all(c in header for c in COMPONENT_COLUMNS)
    has_sounding = all(c in header for c in SOUNDING_COLUMNS)
    if has_components == has_sounding:
        listed = ", ".join(header) or "none"
        if len(listed) > MAX_SHOWN_HEADER:  # a header of 5000 characters made a message of as many
            listed = listed[: MAX_SHOWN_HEADER - 3] + "..."
        problem = "has both layouts" if has_components else f"has columns {listed}"
        raise ParameterError(
            "wind_table",
            f"{where} {problem}; its header must name altitude,wind_x,wind_z or altitude,speed,direction",
        )
    return "components" if has_components else "speed,direction"


def wind_table_layout(path: str | Path) -> str:
    """Whether the wind table file `path` gives ``"components"`` (along and across a track) or ``"speed,direction"``.

    A component table is in a jump's axes, which only a track places on
    the map: a plan that chooses its own track (a load's jump run into the
    upper wind) cannot read one.

    Raises
    ------
    ParameterError
        As :func:`read_wind_table`, for a file it cannot read or a header of neither layout.
    """
    _, where, lines = _table_file(path)
    return _layout([h.strip().lower() for h in lines[0][1]], where)


def _table_file(path: str | Path) -> tuple[Path, str, list[tuple[int, list[str]]]]:
    """A wind table file's path, its name for messages and its lines of cells (at least one), or a refusal.

    Raises
    ------
    ParameterError
        Naming ``path`` if it is not a str or a path object, ``wind_table``
        if the file cannot be read or holds no line.
    """
    from paratrooper.io.files import check_name, read_text, table_lines

    # None and bytes were pathlib's TypeError, naming nothing: read_track's rule
    check_name("path", path, "a file name")
    # read by the name as given: read_text refuses one that names a folder ('sounding.csv/'), which a Path drops
    lines = table_lines(read_text(path, "wind_table", "utf-8-sig"))
    path = Path(path)
    where = repr(str(path))
    if not lines:
        raise ParameterError("wind_table", f"{where} is empty")
    return path, where, lines


def components(speed: Any, direction: Any, heading: float) -> tuple[np.ndarray, np.ndarray]:
    """Wind toward +x and +z [m/s] from a speed [m/s], the direction it blows from and the track [degrees true]."""
    relative = np.radians(np.asarray(direction, dtype=float) - heading)
    speed = np.asarray(speed, dtype=float)
    return -speed * np.cos(relative), -speed * np.sin(relative)


def table_kinks(wind: Wind) -> np.ndarray | None:
    """Altitudes [m] of the rows where a wind table (scaled and veered or not) bends; None for any other wind.

    Between two of them the table's wind is a straight line in altitude
    (:meth:`WindTable.slopes`), outside them constant.
    """
    bends = table_bends(wind)
    return None if bends is None else bends[0]


def table_bends(wind: Wind) -> tuple[np.ndarray, np.ndarray] | None:
    """The rows where a wind table (scaled and veered or not) bends, and how much; None for any other wind.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray) or None
        The altitudes of :func:`table_kinks` [m] and, at each, the change of
        the wind's slope with altitude, both components together
        (``hypot(Δs_x, Δs_z)`` of :meth:`WindTable.slopes`) [1/s].
    """
    table = wind.effective if isinstance(wind, VeeredWind) else wind
    if not isinstance(table, WindTable):
        return None
    knots, dx, dz = table.slopes()
    bends = (dx != 0.0) | (dz != 0.0)
    return np.asarray(knots[bends], dtype=float), np.hypot(dx, dz)[bends]


class Windy(Protocol):
    """Anything that has a wind: a :class:`~paratrooper.scenario.jump.Jump` (written here, so that this module need not import it)."""

    @property
    def wind(self) -> Wind:
        """The wind."""


def wind_at(jump: Windy, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
    """The jump's wind toward +x and +z [m/s] at `altitude` above sea level [m] (``jump.wind.at``)."""
    return jump.wind.at(altitude)


def declare_wind(m: GEKKO, jump: Windy, y: Any, track: Any = None) -> tuple[Any, Any]:
    """GEKKO expressions of the jump's wind toward +x and +z at altitude `y` (``jump.wind.declare``)."""
    return jump.wind.declare(m, y, track=track)
