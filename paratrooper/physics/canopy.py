"""Canopy physics: drag area, sizing, descent rate and inflation.

Plain functions on floats (and, for :func:`inflation_fraction`, arrays), and
the canopies of a jump as value objects built on them: :class:`RoundCanopy`
(a round canopy of a given size and drag coefficient) and
:class:`LumpedCanopy` (a canopy known only by its lumped drag coefficient, as
in the report). Both are :class:`Canopy`: what the runner asks of a canopy is
its open drag, its fill time and its inflation law; a gliding canopy joins as
another subclass. Every input is validated, and a bad one raises
:class:`ParameterError` naming the argument.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.physics.drag import DragArea, LumpedDrag, balancing_drag_area, steady_speed
from paratrooper.validation import check_limited, check_number

#: Longest fill time a canopy may be given [s].
MAX_FILL_TIME = 60.0

# Knacke, T. W. (1992), Parachute Recovery Systems Design Manual, NWC TP 6575
# (Para Publishing, ISBN 0-915516-85-3), Table 5-6, p. 5-44: the fill time is
# t_f = n·D0/v with the canopy fill constant n = 8 for solid flat circular
# canopies (stated for about 45–150 m/s at line stretch).
#: Canopy fill constant ``n`` of a solid flat circular canopy [-].
FILL_CONSTANT: float = 8.0

# Knacke (1992), NWC TP 6575, Pflanz's method, Fig. 5-51, p. 5-59: the drag
# area grows as (CdS)(t)/(CdS)_0 = (t/t_f)^j with j = 2 for solid cloth
# canopies.
#: Exponent ``j`` of the drag-area growth during inflation [-].
INFLATION_EXPONENT: float = 2.0


# The canopy's added (apparent) mass: the air it carries along, a
# hemispheroid of inflated radius R and height h, m_a = k_a·ρ·(2/3)·π·R²·h:
# the form RocketPy 1.13 uses (Parachute.added_mass_coefficient, Flight.u_dot_parachute),
# with k_a = 1.068·(1 − 1.465λ − 0.25975λ² + 1.2626λ³) from the geometric
# porosity λ (1.000 at its default λ = 0.0432), h = R, and R from the drag area
# with a drag coefficient of 1.4 on the inflated (projected) area, that of a
# hemispherical canopy (NASA SP-8066, as RocketPy cites it).
#: Added-mass coefficient ``k_a`` of the canopy's hemispheroid of air [-].
ADDED_MASS_COEFFICIENT: float = 1.0
#: Drag coefficient on the inflated canopy's projected area, from which its radius follows [-].
INFLATED_CD: float = 1.4


def _positive(name: str, value: Any, unit: str) -> float:
    return check_number(name, value, unit, low=0.0)


def _balance_inputs(mass: float, gravity: float, density: float, cd: float) -> tuple[float, float, float, float]:
    """The weight–drag balance's inputs of :func:`size_canopy` and :func:`descent_rate`, validated in this order."""
    return (
        _positive("mass", mass, "kg"),
        _positive("gravity", gravity, "m/s²"),
        _positive("density", density, "kg/m³"),
        _positive("cd", cd, "-"),
    )


def drag_area(diameter: float, cd: float) -> float:
    """Drag area ``C_D·S`` of a round canopy.

    Parameters
    ----------
    diameter : float
        Nominal canopy diameter ``D`` [m].
    cd : float
        Drag coefficient ``C_D`` referred to the nominal area [-].

    Returns
    -------
    float
        Drag area [m²].

    Notes
    -----
    ``C_D·S = C_D·π·D²/4``, the nominal area ``S`` being that of a disc of
    diameter ``D``.
    """
    diameter = _positive("diameter", diameter, "m")
    cd = _positive("cd", cd, "-")
    return cd * math.pi * diameter**2 / 4.0


def lumped_drag(density: float, drag_area: float) -> float:
    """Lumped drag coefficient ``c`` of the force law ``F = c·v²``.

    Parameters
    ----------
    density : float
        Air density ``ρ`` [kg/m³].
    drag_area : float
        Drag area ``C_D·S`` [m²], e.g. from :func:`drag_area`.

    Returns
    -------
    float
        ``c`` [kg/m].

    Notes
    -----
    ``c = ½·ρ·C_D·S``, so that the drag force is ``F = ½·ρ·v²·C_D·S = c·v²``.
    """
    density = _positive("density", density, "kg/m³")
    drag_area = _positive("drag_area", drag_area, "m²")
    return 0.5 * density * drag_area


def size_canopy(mass: float, gravity: float, density: float, cd: float, descent_rate: float) -> float:
    """Nominal diameter of a round canopy for a given steady descent rate.

    Parameters
    ----------
    mass : float
        Suspended mass, jumper and equipment ``M`` [kg].
    gravity : float
        Gravitational acceleration ``g`` [m/s²].
    density : float
        Air density ``ρ`` [kg/m³].
    cd : float
        Canopy drag coefficient ``C_d`` [-].
    descent_rate : float
        Wanted steady descent rate ``v`` [m/s].

    Returns
    -------
    float
        Nominal diameter ``D`` [m].

    Notes
    -----
    At the steady descent rate the weight balances the drag (the report's
    eq. (6)):

    ``M·g = ½·ρ·v²·C_d·(π/4)·D²``, so ``D = sqrt(8·M·g/(π·ρ·C_d·v²))``.

    The report's inputs, 80 kg, 9.8 m/s², 1.1256 kg/m³, 0.56 and 8 m/s,
    give 7.04 m, which it rounds to 7 m.

    References
    ----------
    .. [1] Sharma, M. (2021). Prediction of Position and Velocity of a
       Paratrooper in 2D. Summer training report, ADRDE Agra, eq. (6).
    """
    mass, gravity, density, cd = _balance_inputs(mass, gravity, density, cd)
    area = balancing_drag_area(mass, gravity, density, _positive("descent_rate", descent_rate, "m/s"))
    return math.sqrt(4.0 * area / (math.pi * cd))  # the diameter of drag_area's disc


def descent_rate(mass: float, gravity: float, density: float, cd: float, diameter: float) -> float:
    """Steady descent rate under a round canopy of a given diameter.

    The inverse of :func:`size_canopy`.

    Parameters
    ----------
    mass : float
        Suspended mass ``M`` [kg].
    gravity : float
        Gravitational acceleration ``g`` [m/s²].
    density : float
        Air density ``ρ`` [kg/m³].
    cd : float
        Canopy drag coefficient ``C_d`` [-].
    diameter : float
        Nominal canopy diameter ``D`` [m].

    Returns
    -------
    float
        Steady descent rate ``v`` [m/s].

    Notes
    -----
    From ``M·g = ½·ρ·v²·C_d·(π/4)·D²`` (the report's eq. (6)),
    ``v = sqrt(8·M·g/(π·ρ·C_d·D²))``.

    References
    ----------
    .. [1] Sharma, M. (2021). Prediction of Position and Velocity of a
       Paratrooper in 2D. Summer training report, ADRDE Agra, eq. (6).
    """
    mass, gravity, density, cd = _balance_inputs(mass, gravity, density, cd)
    return steady_speed(mass, gravity, lumped_drag(density, drag_area(_positive("diameter", diameter, "m"), cd)))


def fill_time(diameter: float, speed: float, n: float = FILL_CONSTANT) -> float:
    """Canopy fill time from line stretch to full inflation.

    Parameters
    ----------
    diameter : float
        Nominal canopy diameter ``D0`` [m].
    speed : float
        Speed at line stretch ``v`` [m/s].
    n : float
        Canopy fill constant [-]; 8 for a solid flat circular canopy.

    Returns
    -------
    float
        Fill time ``t_f`` [s].

    Notes
    -----
    ``t_f = n·D0/v``.

    Knacke states ``n`` for speeds of about 45–150 m/s at line stretch;
    outside that range the result is an extrapolation.

    References
    ----------
    .. [1] Knacke, T. W. (1992). *Parachute Recovery Systems Design
       Manual*, NWC TP 6575. Para Publishing, Santa Barbara,
       ISBN 0-915516-85-3. Table 5-6, p. 5-44.
    """
    diameter = _positive("diameter", diameter, "m")
    speed = _positive("speed", speed, "m/s")
    n = _positive("n", n, "-")
    return n * diameter / speed


def inflation_fraction(s: Any, fill: float) -> float | np.ndarray:
    """Fraction of the full drag area reached a time `s` after deployment.

    Parameters
    ----------
    s : float or array_like
        Time since deployment [s]. Negative times (before deployment)
        give 0.
    fill : float
        Fill time ``t_f`` [s], e.g. from :func:`fill_time`.

    Returns
    -------
    float or numpy.ndarray
        ``(C_D S)(s)/(C_D S)_0`` in [0, 1] [-]: a float for a scalar `s`,
        otherwise an array of the same shape.

    Notes
    -----
    ``f(s) = clip(s/t_f, 0, 1)^j`` (Pflanz's drag-area growth
    ``(C_D S)(t)/(C_D S)_0 = (t/t_f)^j``, held at 0 before deployment and
    at 1 after full inflation), with ``j`` = :data:`INFLATION_EXPONENT`
    = 2 for solid cloth canopies.

    References
    ----------
    .. [1] Knacke, T. W. (1992). *Parachute Recovery Systems Design
       Manual*, NWC TP 6575. Para Publishing, ISBN 0-915516-85-3.
       Pflanz's method, Fig. 5-51, p. 5-59.
    """
    fill = _positive("fill", fill, "s")
    allowed = "a finite number or array of numbers [s]"
    if isinstance(s, (bool, np.bool_, str, bytes)):
        raise ParameterError("s", f"must be {allowed}, got {s!r}")
    try:
        times = np.asarray(s, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("s", f"must be {allowed}, got {s!r}") from None
    if np.asarray(s).dtype == np.bool_:
        raise ParameterError("s", f"must be {allowed}, got {s!r}")
    if not np.all(np.isfinite(times)):
        raise ParameterError("s", f"must be {allowed}, got a value that is not finite")
    fraction = np.clip(times / fill, 0.0, 1.0) ** INFLATION_EXPONENT
    if fraction.ndim == 0:
        return float(fraction)
    return fraction


def added_mass_volume(diameter: float, cd: float) -> float:
    """Volume of air ``V`` [m³] whose mass ``ρ·V`` the open canopy carries along (its added mass).

    Parameters
    ----------
    diameter : float
        Nominal canopy diameter ``D_0`` [m].
    cd : float
        Canopy drag coefficient on the nominal area [-].

    Returns
    -------
    float
        ``V = k_a·(2/3)·π·R³`` [m³], so that the added mass is ``m_a = ρ·V``.

    Notes
    -----
    The inflated canopy is taken as a hemisphere of radius ``R`` with
    ``π·R²·C_{D,p} = C_D·S``, ``C_{D,p}`` = :data:`INFLATED_CD` and
    ``S = π·D_0²/4``, and its added mass as ``k_a`` times the mass of the
    air in it, ``k_a`` = :data:`ADDED_MASS_COEFFICIENT`: the hemispheroid
    form ``m_a = k_a·ρ·(2/3)·π·R²·h`` (``h = R``) that RocketPy uses [1]_.
    For the 7-m canopy with ``C_D = 0.56``: ``R = 2.214 m``,
    ``V = 22.72 m³``, 24.0 kg of air at 1500 m.

    During inflation the drag area grows as ``f(t)`` (:func:`inflation_fraction`);
    at a constant ``C_{D,p}`` the radius grows as ``f^{1/2}``, so the added
    mass grows as ``f^{3/2}``.

    References
    ----------
    .. [1] RocketPy 1.13, ``rocketpy.Parachute`` (radius from ``cd_s`` with
       a drag coefficient of 1.4, height equal to the radius, added-mass
       coefficient 1.000 at the default porosity 0.0432) and
       ``Flight.u_dot_parachute``. https://github.com/RocketPy-Team/RocketPy
    """
    radius = math.sqrt(drag_area(diameter, cd) / (INFLATED_CD * math.pi))
    return ADDED_MASS_COEFFICIENT * (2.0 / 3.0) * math.pi * radius**3


def _added_mass_setting(value: Any) -> float | str:
    """A canopy's ``added_mass``: ``"auto"`` or a mass from 0 [kg]."""
    if isinstance(value, str):
        if value == "auto":
            return "auto"
        raise ParameterError("added_mass", f"must be 'auto' or a number of kg >= 0, got {value!r}")
    return check_limited("added_mass", value, "kg", low=0.0, low_inclusive=True)


def fill_setting(value: Any, *, auto: bool) -> float | str:
    """A canopy's ``fill_time``: ``"auto"`` (if allowed) or seconds from 0 to :data:`MAX_FILL_TIME`."""
    if value == "auto" and isinstance(value, str):
        if not auto:
            raise ParameterError("fill_time", "'auto' needs the canopy size: give canopy_diameter and canopy_cd")
        return "auto"
    try:
        number = check_limited("fill_time", value, "s", low=0.0, low_inclusive=True)
    except ParameterError as exc:
        if not auto:
            raise
        raise ParameterError("fill_time", f"must be 'auto' or {exc.message.removeprefix('must be ')}") from None
    if number > MAX_FILL_TIME:
        raise ParameterError(
            "fill_time", f"must be 'auto' or a number of seconds from 0 to {MAX_FILL_TIME:g} [s], got {value!r}"
        )
    return number


class Canopy(ABC):
    """What the runner asks of a canopy: its drag when open, its fill time, its inflation law.

    Subclasses are frozen dataclasses. The drag during inflation grows from
    the free-fall drag to :attr:`drag` as :meth:`inflation` of the time
    since deployment.
    """

    #: The canopy's kind, for messages.
    kind: ClassVar[str] = "canopy"
    fill_time: float | str
    added_mass: float | str

    @property
    @abstractmethod
    def drag(self) -> LumpedDrag | DragArea:
        """The drag of the open canopy (and the jumper under it)."""

    def fill(self, speed: float) -> float:
        """The fill time [s] for an airspeed `speed` at line stretch [m/s]."""
        return float(self.fill_time)

    def steady_descent(self, mass: float, gravity: float, density: float) -> float:
        """The steady descent rate [m/s] of `mass` [kg] under `gravity` [m/s²] in air of `density` [kg/m³].

        Notes
        -----
        The weight balances the drag, ``m·g = c·v²`` with ``c = A + B·ρ``
        (:attr:`drag`'s terms: a lumped coefficient, or ``½·ρ·C_D·S``), so
        ``v = sqrt(m·g/c)``.
        """
        a, b = self.drag.terms
        return steady_speed(
            _positive("mass", mass, "kg"),
            _positive("gravity", gravity, "m/s²"),
            a + b * _positive("density", density, "kg/m³"),
        )

    def inflation(self, s: Any, fill: float) -> float | np.ndarray:
        """Fraction of the open drag area reached `s` [s] after deployment, for fill time `fill` [s] [-]."""
        return inflation_fraction(s, fill)

    @property
    def added_mass_terms(self) -> tuple[float, float]:
        """``(A, B)`` with the open canopy's added mass ``m_a = A + B·ρ`` [kg], [m³].

        A mass given as a number is ``(m_a, 0)``; ``"auto"`` is none for a
        canopy without a size, ``(0, V)`` for a round one (:func:`added_mass_volume`).
        """
        if self.added_mass == "auto":
            return 0.0, 0.0
        return float(self.added_mass), 0.0


@dataclass(frozen=True)
class RoundCanopy(Canopy):
    """A round canopy of a given size and drag coefficient.

    Parameters
    ----------
    diameter : float
        Nominal diameter ``D_0`` [m]; the nominal area is ``S = π·D_0²/4``.
    cd : float
        Drag coefficient ``C_D`` on the nominal area [-].
    fill_time : float or "auto"
        Fill time [s] from 0 (opens in one step) to 60, or ``"auto"`` for
        Knacke's estimate ``t_f = n·D_0/v`` from the airspeed at line
        stretch (:func:`fill_time`).
    added_mass : float or "auto"
        The air the open canopy carries along [kg]: ``"auto"`` is
        ``ρ·V`` (:func:`added_mass_volume`), a number that mass at any
        altitude, 0 none.

    Raises
    ------
    ParameterError
        Naming ``canopy_diameter``, ``canopy_cd``, ``fill_time`` or ``added_mass``.

    Notes
    -----
    Open, the drag area is ``C_D·S = C_D·π·D_0²/4`` (:func:`drag_area`), and
    the lumped coefficient ``c = ½·ρ·C_D·S`` follows the local air density.
    During inflation the drag area grows as ``(s/t_f)^j``
    (:func:`inflation_fraction`).
    """

    diameter: float
    cd: float
    fill_time: float | str = 0.0
    added_mass: float | str = "auto"

    kind: ClassVar[str] = "round"

    def __post_init__(self) -> None:
        object.__setattr__(self, "diameter", check_limited("canopy_diameter", self.diameter, "m", low=0.0))
        object.__setattr__(self, "cd", check_limited("canopy_cd", self.cd, "-", low=0.0))
        object.__setattr__(self, "fill_time", fill_setting(self.fill_time, auto=True))
        object.__setattr__(self, "added_mass", _added_mass_setting(self.added_mass))

    @property
    def added_mass_terms(self) -> tuple[float, float]:
        """``(A, B)`` of the added mass ``m_a = A + B·ρ``: ``(0, V)`` for ``"auto"`` (:func:`added_mass_volume`)."""
        if self.added_mass == "auto":
            return 0.0, added_mass_volume(self.diameter, self.cd)
        return float(self.added_mass), 0.0

    @property
    def drag(self) -> DragArea:
        """The open canopy's drag area ``C_D·π·D_0²/4`` [m²]."""
        # the diameter's own range is checked above; the area it makes has none of its own
        return DragArea(drag_area(self.diameter, self.cd), parameter="canopy_diameter", limit="drag_area")

    def fill(self, speed: float) -> float:
        """The fill time [s]: the given one, or Knacke's ``n·D_0/v`` at airspeed `speed` [m/s] for ``"auto"``."""
        if self.fill_time == "auto":
            return fill_time(self.diameter, speed)
        return float(self.fill_time)


@dataclass(frozen=True)
class LumpedCanopy(Canopy):
    """A canopy known only by its lumped drag coefficient, as the report gives it.

    Parameters
    ----------
    c : float
        Lumped drag coefficient ``c`` with the canopy open [kg/m] (it holds
        the air density); the report's code uses 10.
    fill_time : float
        Fill time [s] from 0 (opens in one step, the report) to 60.
        ``"auto"`` is refused: Knacke's estimate needs the canopy's size.
    added_mass : float or "auto"
        The air the open canopy carries along [kg]: ``"auto"`` is none (the
        canopy has no size, so the report's jump is unchanged), a number
        that mass.

    Raises
    ------
    ParameterError
        Naming ``drag_open``, ``fill_time`` or ``added_mass``.
    """

    c: float = 10.0
    fill_time: float | str = 0.0
    added_mass: float | str = "auto"

    kind: ClassVar[str] = "lumped"

    def __post_init__(self) -> None:
        object.__setattr__(self, "c", check_limited("drag_open", self.c, "kg/m", low=0.0))
        object.__setattr__(self, "fill_time", fill_setting(self.fill_time, auto=False))
        object.__setattr__(self, "added_mass", _added_mass_setting(self.added_mass))

    @property
    def drag(self) -> LumpedDrag:
        """The open canopy's lumped coefficient [kg/m]."""
        return LumpedDrag(self.c, parameter="drag_open")
