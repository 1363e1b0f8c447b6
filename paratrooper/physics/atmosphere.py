"""Air density: a constant value, or the ICAO standard atmosphere.

Each atmosphere is a small value object that gives its density in numpy
(:meth:`~ConstantAtmosphere.density`) and declares it on a GEKKO model
(:meth:`~ConstantAtmosphere.declare`). The standard atmosphere is written
once, as the law of each of its layers over an operations namespace
(:func:`layer_density`: numpy or ``math`` for numbers, the GEKKO model for
GEKKO expressions), from the constants and the layer table of ICAO Doc
7488/3; the tests check it against the independent ``ambiance`` package
and the published tables.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.physics.algebra import minus
from paratrooper.physics.tables import layer_lines, line_at
from paratrooper.validation import (
    check_cell,
    check_column,
    check_limited,
    check_number,
    check_rows,
    number_array,
    shown,
    source_where,
)

__all__ = [
    "ATMOSPHERES",
    "ISA_HIGH",
    "ISA_LAYERS",
    "ISA_LOW",
    "SPLINE_SPACING",
    "Atmosphere",
    "ConstantAtmosphere",
    "IsaLayer",
    "StandardAtmosphere",
    "TabulatedAtmosphere",
    "declare_isa_density",
    "density_table",
    "equivalent_airspeed",
    "geometric_altitude",
    "geopotential_height",
    "isa_density",
    "isa_layer",
    "isa_temperature",
    "jump_density",
    "layer_density",
    "pressure_altitude",
    "read_atmosphere_table",
    "speed_of_sound",
]

#: The kinds of atmosphere, as the ``atmosphere`` parameter names them.
ATMOSPHERES: tuple[str, ...] = ("constant", "isa")
#: Spacing of the knots of the standard atmosphere's GEKKO density spline [m].
#: Measured against scipy with ambiance at every step (a jump with drag areas,
#: a pull at 1500 m and Knacke's fill, in a uniform wind): landing within
#: 3e-7 m with 100-m knots, 1.3e-4 m with 250-m knots; the solves are faster
#: than with 50-m knots, as APMonitor's time grows with them.
SPLINE_SPACING = 100.0

#: Lowest geometric altitude the ICAO standard atmosphere (and ``ambiance``) covers [m].
ISA_LOW: float = -5004.0
#: Highest geometric altitude the ICAO standard atmosphere (and ``ambiance``) covers [m].
ISA_HIGH: float = 81020.0


def _altitudes(name: str, altitude: Any, bounded: bool = True) -> np.ndarray:
    """`altitude` as a float array inside the ISA range (`bounded`), or a :class:`ParameterError` naming `name`.

    Read by :func:`~paratrooper.validation.number_array`: numpy took ``"100"``
    for 100 m and computed a masked altitude as if it were given.
    """
    allowed = (
        f"a finite number or array of numbers from {ISA_LOW:g} to {ISA_HIGH:g} [m]"
        if bounded
        else "a finite number or array of numbers [m]"
    )
    heights = number_array(altitude)
    if heights is None:
        raise ParameterError(name, f"must be {allowed}, got {shown(altitude)}")
    if heights.size and not np.all(np.isfinite(heights)):
        raise ParameterError(name, f"must be {allowed}, got a value that is not finite")
    if bounded and heights.size and (heights.min() < ISA_LOW or heights.max() > ISA_HIGH):
        bad = heights.min() if heights.min() < ISA_LOW else heights.max()
        raise ParameterError(name, f"must be {allowed}, got {bad:g} m")
    return heights


def isa_density(altitude: Any) -> float | np.ndarray:
    """Air density of the ICAO standard atmosphere at geometric altitude(s).

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m], from -5004 m to
        81020 m (the range of the ICAO table).

    Returns
    -------
    float or numpy.ndarray
        Density [kg/m³]: a float for a scalar `altitude`, otherwise an array
        of the same shape.

    Raises
    ------
    ParameterError
        ``"altitude"`` if a value is not a finite number or lies outside
        the ICAO range.

    Notes
    -----
    The law of the layer that holds each altitude (:func:`layer_density`):
    the geometric height ``h`` becomes the geopotential height
    ``H = r₀·h/(r₀ + h)`` (``r₀ = 6 356 766 m``), the layer's temperature is
    ``T = T_b + β·(H − H_b)`` and the density follows from the hydrostatic
    equation with ``ρ = p/(R·T)``, ``R = 287.052 87 J/(kg·K)``. At sea level
    ``ρ₀ = 101 325/(287.052 87 × 288.15) = 1.225 kg/m³``. It agrees with the
    ``ambiance`` package [2]_ to 1e-12 above sea level and 5e-7 below it
    (ambiance bases its lowest layer on the pressure printed for −5 km), and
    with the ICAO table [1]_ to its printed digits (tested).

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere (extended
       to 80 kilometres (262 500 feet))*, Doc 7488/3, 3rd ed. International
       Civil Aviation Organization, Montréal.
    .. [2] Dettmann, A. *ambiance: A full implementation of the ICAO
       standard atmosphere 1993*. Airinnova AB.
       https://github.com/airinnova/ambiance
    """
    return _by_layer(_altitudes("altitude", altitude), layer_density)


def _by_layer(heights: np.ndarray, law: Any) -> float | np.ndarray:
    """``law(h, layer, np)`` at each of `heights` [m], in the layer that holds it: a float for a 0-d array."""
    if heights.ndim == 0:
        return float(law(float(heights), isa_layer(float(heights)), math))
    out = np.empty(heights.shape)
    index = np.searchsorted(_TOPS, geopotential_height(heights), side="left").clip(0, len(ISA_LAYERS) - 1)
    for i in np.unique(index).tolist():
        inside = index == i
        out[inside] = law(heights[inside], ISA_LAYERS[i], np)
    return out


def density_table(low: float, high: float, spacing: float = 50.0) -> tuple[np.ndarray, np.ndarray]:
    """ICAO standard-atmosphere densities on an evenly spaced altitude grid.

    The table is meant to feed a GEKKO cubic spline (``m.cspline``) for a
    density that varies with altitude.

    Parameters
    ----------
    low : float
        Lowest geometric altitude of the table [m], at least -5004 m.
    high : float
        Highest geometric altitude of the table [m], more than `low` and at
        most 81020 m.
    spacing : float
        Largest spacing between neighbouring altitudes [m].

    Returns
    -------
    altitudes : numpy.ndarray
        Evenly spaced altitudes from `low` to `high`, both included [m].
    densities : numpy.ndarray
        :func:`isa_density` at each altitude [kg/m³].

    Raises
    ------
    ParameterError
        Naming `low`, `high` or `spacing` if it is invalid.

    Notes
    -----
    The number of intervals is ``n = ceil((high − low)/spacing)`` (at least
    one), so the actual spacing ``(high − low)/n`` is at most `spacing`,
    and equal to it when `spacing` divides the range.

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3.
    """
    low = check_number("low", low, "m", low=ISA_LOW, low_inclusive=True, high=ISA_HIGH)
    high = check_number("high", high, "m", low=ISA_LOW, low_inclusive=True, high=ISA_HIGH)
    if high <= low:
        raise ParameterError("high", f"must be more than low = {low:g} m, got {high:g} m")
    spacing = check_number("spacing", spacing, "m", low=0.0)
    # The small shrink keeps e.g. 5000/50 from rounding up to 101 intervals.
    intervals = max(1, math.ceil((high - low) / spacing * (1.0 - 1e-12)))
    altitudes = np.linspace(low, high, intervals + 1)
    return altitudes, np.asarray(isa_density(altitudes))


# ICAO Doc 7488/3 (1993), Table A and §2: the constants of the standard
# atmosphere and the temperature profile as straight lines in geopotential height.
#: Standard acceleration of gravity g₀ [m/s²] (it defines the geopotential height).
ISA_G0: float = 9.80665
#: Specific gas constant of air R [J/(kg·K)].
ISA_R: float = 287.05287
#: Standard gravity [m/s²] (CGPM 1901), the ISA's g₀: the one with which a reference mass weighs.
STANDARD_GRAVITY: float = ISA_G0
#: Sea-level density of the standard atmosphere ρ₀ [kg/m³] (Table A: 1.2250; 101 325 Pa/(R·288.15 K)).
SEA_LEVEL_DENSITY: float = 1.225
#: Ratio of specific heats of air κ [-].
ISA_KAPPA: float = 1.4
#: Nominal Earth radius r₀ of the geopotential height [m].
ISA_EARTH_RADIUS: float = 6356766.0
#: Layers as (base geopotential height [m], lapse rate β [K/m], base pressure [Pa]),
#: from sea level up (Doc 7488/3, Table D: the base pressures as printed there,
#: 6 significant figures); the lowest layer holds down to -5 km, the last up to 80 km.
_LAYERS: tuple[tuple[float, float, float], ...] = (
    (0.0, -0.0065, 1.01325e5),
    (11000.0, 0.0, 2.26320e4),
    (20000.0, 0.001, 5.47487e3),
    (32000.0, 0.0028, 8.68014e2),
    (47000.0, 0.0, 1.10906e2),
    (51000.0, -0.0028, 6.69384e1),
    (71000.0, -0.002, 3.95639e0),
)
_TOP: float = 80000.0


@dataclass(frozen=True)
class IsaLayer:
    """One layer of the ICAO standard atmosphere, where the temperature is linear in geopotential height.

    Attributes
    ----------
    base, top : float
        Geopotential heights of the layer's base and top [m].
    lapse : float
        Temperature gradient β = dT/dH [K/m] (negative: cooling with height).
    temperature, pressure, density : float
        Values at the base [K], [Pa], [kg/m³].
    """

    base: float
    top: float
    lapse: float
    temperature: float
    pressure: float
    density: float

    @property
    def top_altitude(self) -> float:
        """Geometric altitude of the layer's top [m] (:func:`geometric_altitude` of :attr:`top`)."""
        return float(geometric_altitude(self.top))

    def temperature_at(self, height: Any) -> Any:
        """Temperature ``T = T_b + β·(H − H_b)`` at geopotential height(s) `height` [m] in this layer [K]."""
        return self.temperature + self.lapse * minus(height, self.base)

    def density_at(self, height: Any, ops: Any = np) -> Any:
        """Density at geopotential height(s) `height` in this layer [kg/m³].

        `height` may be a number, an array or a GEKKO expression; `ops` is
        where ``exp`` comes from: numpy (default) or ``math`` for numbers,
        the GEKKO model for an expression.

        Notes
        -----
        ``ρ = ρ_b·(T/T_b)^(−g₀/(β·R) − 1)`` with ``T = T_b + β·(H − H_b)``
        where β ≠ 0, and ``ρ = ρ_b·exp(−g₀·(H − H_b)/(R·T_b))`` in an isothermal layer: the
        hydrostatic equation with ``ρ = p/(R·T)`` (Doc 7488/3, eqs. 12 to 14).
        """
        if self.lapse == 0.0:
            return self.density * ops.exp(-ISA_G0 * minus(height, self.base) / (ISA_R * self.temperature))
        ratio = 1.0 + self.lapse * minus(height, self.base) / self.temperature
        return self.density * ratio ** (-ISA_G0 / (self.lapse * ISA_R) - 1.0)


def _layers() -> tuple[IsaLayer, ...]:
    """The layers with their base values; base temperatures follow from the lapse rates."""
    layers = []
    temperature = 288.15
    for i, (base, lapse, pressure) in enumerate(_LAYERS):
        top = _LAYERS[i + 1][0] if i + 1 < len(_LAYERS) else _TOP
        layers.append(IsaLayer(base, top, lapse, temperature, pressure, pressure / (ISA_R * temperature)))
        temperature += lapse * (top - base)
    return tuple(layers)


#: The seven layers of the ICAO standard atmosphere up to 80 km geopotential height.
ISA_LAYERS: tuple[IsaLayer, ...] = _layers()
#: Their tops [m geopotential], for a search.
_TOPS = np.array([layer.top for layer in ISA_LAYERS])


def geopotential_height(altitude: Any) -> Any:
    """Geopotential height ``H = r₀·h/(r₀ + h)`` of geometric altitude `altitude` [m] (numbers or GEKKO)."""
    return ISA_EARTH_RADIUS * altitude / (ISA_EARTH_RADIUS + altitude)


def geometric_altitude(height: Any) -> Any:
    """Geometric altitude ``h = r₀·H/(r₀ − H)`` of geopotential height `height` [m], the inverse of :func:`geopotential_height`.

    A weather file's geopotential ``Φ`` [m²/s²] is the geopotential height
    ``H = Φ/g₀`` times ``g₀`` (:data:`ISA_G0`); ``r₀`` is :data:`ISA_EARTH_RADIUS`
    (ICAO Doc 7488/3, eq. 8 solved for ``h``). At 5 km, ``h − H = 3.9 m``.
    """
    return ISA_EARTH_RADIUS * height / (ISA_EARTH_RADIUS - height)


def isa_layer(altitude: float) -> IsaLayer:
    """The ICAO layer that holds geometric altitude `altitude` [m] going down (a boundary belongs to the layer below).

    Raises
    ------
    ParameterError
        ``"altitude"`` outside -5004 m to 81 020 m.
    """
    if not (isinstance(altitude, float) and ISA_LOW <= altitude <= ISA_HIGH):  # a float in range needs no checks
        altitude = float(_altitudes("altitude", altitude))
    height = geopotential_height(altitude)
    for layer in ISA_LAYERS:
        if height <= layer.top:
            return layer
    return ISA_LAYERS[-1]


def layer_density(altitude: Any, layer: IsaLayer, ops: Any = np) -> Any:
    """The ICAO density [kg/m³] at geometric altitude `altitude` [m] by the law of `layer`: numbers or GEKKO.

    The one formula of the standard atmosphere's density, for every side
    of the package: numbers (`ops` numpy or ``math``), and GEKKO
    expressions (`ops` the model, `altitude` its variable), where it is
    exact as long as the model stays in `layer` (below its base the
    expression continues the layer's law).

    Parameters
    ----------
    altitude : float, array or GEKKO expression
        Geometric altitude above mean sea level [m].
    layer : IsaLayer
        The layer (:func:`isa_layer`; the troposphere is ``ISA_LAYERS[0]``,
        up to its :attr:`~IsaLayer.top_altitude`).
    ops : module or GEKKO
        Where ``exp`` comes from.

    Returns
    -------
    float, array or GEKKO expression
        Density [kg/m³].

    Notes
    -----
    ``H = r₀·h/(r₀ + h)`` (:func:`geopotential_height`) and the layer's law
    of :meth:`IsaLayer.density_at`. In the troposphere this is
    ``ρ = ρ₀·(1 − L·H/T₀)^(g₀/(R·L) − 1)``, ``T₀ = 288.15 K``,
    ``L = 0.0065 K/m``, ``ρ₀ = 101 325 Pa/(R·T₀)``.

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3, sections 2 and 3.
    """
    return layer.density_at(geopotential_height(altitude), ops)


def declare_isa_density(m: Any, y: Any, layer: IsaLayer) -> Any:
    """The ICAO density at the model's altitude `y` as a GEKKO intermediate, exact within `layer`.

    Parameters
    ----------
    m : GEKKO
        The model.
    y : GEKKO Var
        Geometric altitude above sea level [m].
    layer : IsaLayer
        The layer the model's altitudes stay in (:func:`isa_layer`); below
        its base the expression continues the layer's law, so the caller
        keeps a model inside one layer.

    Returns
    -------
    GEKKO Intermediate
        Density [kg/m³].

    Notes
    -----
    :func:`layer_density` with the model as the operations. Measured
    against a cubic spline through the table at 100-m knots on the ISA
    jump at ``fast`` fidelity: the same landing to 1e-6 m, with one solver
    variable fewer at every node and no spline to evaluate.
    """
    return m.Intermediate(layer_density(y, layer, m))


def isa_temperature(altitude: Any) -> float | np.ndarray:
    """Temperature of the ICAO standard atmosphere at geometric altitude(s) `altitude` [m] [K].

    Raises
    ------
    ParameterError
        ``"altitude"`` as for :func:`isa_density`.
    """
    return _by_layer(
        _altitudes("altitude", altitude), lambda h, layer, ops: layer.temperature_at(geopotential_height(h))
    )


def pressure_altitude(pressure: Any) -> float | np.ndarray:
    """The pressure altitude of `pressure` [Pa]: the geometric altitude [m] where the ICAO standard atmosphere has it.

    The inverse of the standard atmosphere's pressure, layer by layer: what an
    altimeter set to 1013.25 hPa reads.

    Raises
    ------
    ParameterError
        ``"pressure"`` for a pressure that is not a positive number or lies
        outside the standard atmosphere's, from -5004 m to 81 020 m.

    Notes
    -----
    In a layer of base geopotential height ``H_b``, temperature ``T_b``,
    pressure ``p_b`` and lapse rate ``β``, the hydrostatic pressure
    ``p = p_b·(1 + β·(H − H_b)/T_b)^(−g₀/(β·R))`` (``p = p_b·exp(−g₀·(H − H_b)/(R·T_b))``
    where ``β = 0``) solved for ``H``:
    ``H = H_b + (T_b/β)·((p/p_b)^(−β·R/g₀) − 1)``, or
    ``H = H_b − (R·T_b/g₀)·ln(p/p_b)``; then ``h = r₀·H/(r₀ − H)``
    (:func:`geometric_altitude`).

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3, eqs. (8), (12) and (13).
    """
    p = np.asarray(pressure, dtype=float)
    bases = np.array([layer.pressure for layer in ISA_LAYERS])
    highest = ISA_LAYERS[-1].pressure * float(
        (
            1.0
            + ISA_LAYERS[-1].lapse * (geopotential_height(ISA_HIGH) - ISA_LAYERS[-1].base) / ISA_LAYERS[-1].temperature
        )
        ** (-ISA_G0 / (ISA_LAYERS[-1].lapse * ISA_R))
    )
    lowest = ISA_LAYERS[0].pressure * float(
        (1.0 + ISA_LAYERS[0].lapse * geopotential_height(ISA_LOW) / ISA_LAYERS[0].temperature)
        ** (-ISA_G0 / (ISA_LAYERS[0].lapse * ISA_R))
    )
    if not np.all(np.isfinite(p)) or np.any(p < highest) or np.any(p > lowest):
        raise ParameterError(
            "pressure",
            f"must be from {highest:.4g} Pa to {lowest:.6g} Pa (the standard atmosphere's), got {pressure!r}",
        )
    # the layer whose base pressure is the first at or below p (the troposphere below sea level too)
    index = (np.searchsorted(-bases, -p, side="right") - 1).clip(0, len(ISA_LAYERS) - 1)
    height = np.empty(p.shape)
    for i in np.unique(index).tolist():
        inside = index == i
        layer = ISA_LAYERS[i]
        ratio = p[inside] / layer.pressure
        if layer.lapse == 0.0:
            height[inside] = layer.base - ISA_R * layer.temperature / ISA_G0 * np.log(ratio)
        else:
            height[inside] = layer.base + layer.temperature / layer.lapse * (
                ratio ** (-layer.lapse * ISA_R / ISA_G0) - 1.0
            )
    out = np.asarray(geometric_altitude(height), dtype=float)
    return float(out) if out.ndim == 0 else out


def equivalent_airspeed(airspeed: Any, density: Any) -> Any:
    """Equivalent airspeed, the speed at sea level with the same dynamic pressure [m/s].

    Parameters
    ----------
    airspeed : float or array_like
        True airspeed [m/s].
    density : float or array_like
        Air density where it is flown [kg/m³].

    Notes
    -----
    ``EAS = TAS·sqrt(ρ/ρ₀)``, ρ₀ = :data:`SEA_LEVEL_DENSITY`: the drag, and
    so a canopy's opening load, grows with ``ρ·TAS²/2 = ρ₀·EAS²/2``, which
    is why parachutes are rated in knots of equivalent airspeed (KEAS).
    """
    return np.asarray(airspeed, dtype=float) * np.sqrt(np.asarray(density, dtype=float) / SEA_LEVEL_DENSITY)


def speed_of_sound(altitude: Any) -> float | np.ndarray:
    """Speed of sound of the ICAO standard atmosphere, ``a = sqrt(κ·R·T)``, at geometric altitude(s) [m/s].

    Parameters
    ----------
    altitude : float or array_like
        Geometric altitude above mean sea level [m], from -5004 m to 81020 m.

    Returns
    -------
    float or numpy.ndarray
        Speed of sound [m/s] (340.294 m/s at sea level).

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3, eq. (27).
    """
    sound = np.sqrt(ISA_KAPPA * ISA_R * np.asarray(isa_temperature(altitude)))
    return float(sound) if sound.ndim == 0 else sound


@dataclass(frozen=True)
class ConstantAtmosphere:
    """Air of the same density at every altitude.

    Parameters
    ----------
    air_density : float
        Air density ``ρ`` [kg/m³]; 1.225 is the ICAO standard sea-level value.

    Raises
    ------
    ParameterError
        ``"air_density"`` if it is not a finite number > 0.
    """

    air_density: float = 1.225

    #: The ``atmosphere`` parameter's name for this kind.
    kind: ClassVar[str] = "constant"

    def __post_init__(self) -> None:
        object.__setattr__(self, "air_density", check_limited("air_density", self.air_density, "kg/m³", low=0.0))

    def density(self, altitude: Any) -> float | np.ndarray:
        """Density [kg/m³] at `altitude` [m]: a float for a number, an array of its shape otherwise."""
        if isinstance(altitude, float) and math.isfinite(altitude):  # an integrator's every step
            return self.air_density
        heights = _altitudes("altitude", altitude, bounded=False)  # "x" and NaN had the density too
        if heights.ndim == 0:
            return self.air_density
        return np.full(heights.shape, self.air_density)

    def declare(
        self,
        m: Any,
        y: Any,
        *,
        span: tuple[float, float] | None = None,
        guess: float | None = None,
        layers: Any = None,
    ) -> float:
        """The density on a GEKKO model: the number ``ρ`` (the other arguments are unused)."""
        return self.air_density


@dataclass(frozen=True)
class StandardAtmosphere:
    """The ICAO standard atmosphere (1993).

    Notes
    -----
    In numpy the density is :func:`isa_density` at the altitude. On a GEKKO model it is the closed
    form of the layer the model stays in (:func:`declare_isa_density`), or,
    where it may cross layers, a variable tied to the altitude by a cubic
    spline (``m.cspline``) through :func:`density_table` at
    :data:`SPLINE_SPACING`; the spline's error, below 1e-5 relative between
    100-m knots, moved a landing by 3e-7 m (see :data:`SPLINE_SPACING`).
    Measured on the ISA jump at ``fast``: the closed form instead of the
    spline took 24 % off a sample's CPU time, the landing the same to 1e-6 m.

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere (extended
       to 80 kilometres (262 500 feet))*, Doc 7488/3, 3rd ed.
    """

    kind: ClassVar[str] = "isa"

    def density(self, altitude: Any) -> float | np.ndarray:
        """The density at `altitude` [m] [kg/m³]: :func:`isa_density` (a float for a number)."""
        if isinstance(altitude, float) and ISA_LOW <= altitude <= ISA_HIGH:
            # one altitude, as an integrator asks at every step: its layer's law, without the checks of arrays
            return layer_density(altitude, isa_layer(altitude), math)
        return isa_density(altitude)

    def declare(
        self, m: Any, y: Any, *, span: tuple[float, float], guess: float | None = None, layers: Any = None
    ) -> Any:
        """The density at altitude `y` on the GEKKO model `m`: its layer's exact law, or a spline variable.

        Where `span` lies in one layer of the atmosphere (any jump below
        11 km) the density is that layer's closed form, a GEKKO intermediate
        (:func:`declare_isa_density`); elsewhere a cubic spline through the
        table, whose knots smooth the kinks between layers.

        Parameters
        ----------
        m : GEKKO
            The model.
        y : GEKKO Var
            The altitude [m].
        span : (float, float)
            Lowest and highest altitude the spline covers [m]; the solution
            should stay inside (the spline extrapolates outside).
        guess : float, optional
            Initial value of the density variable [kg/m³] (default: at the top of `span`).
        layers : array_like, optional
            Unused (a table's layers, :meth:`TabulatedAtmosphere.declare`).

        Returns
        -------
        GEKKO Intermediate or Var
            The density [kg/m³].
        """
        # the span's margins past the jump's ends (a phase is solved past its event) stay in the ICAO table: a ground
        # at -4000 m, with 2000 m below it, was refused as an altitude of -6000 m the jump never has
        low, high = max(span[0], ISA_LOW), min(span[1], ISA_HIGH)
        layer = isa_layer(high)
        if isa_layer(low) is layer:
            return declare_isa_density(m, y, layer)
        heights, densities = density_table(low, high, SPLINE_SPACING)
        rho = m.Var(value=float(densities[-1]) if guess is None else guess)
        m.cspline(y, rho, heights, densities, bound_x=False)
        return rho


def jump_density(jump: Any, altitude: float) -> float:
    """Air density the jump's drag sees at `altitude` [m] [kg/m³] (its atmosphere's :meth:`density`)."""
    return float(jump.air.density(altitude))


# --- a tabulated atmosphere: a profile's levels, or a CSV table --------------------------------------------

#: The columns of an atmosphere table (a CSV file's header), with their units and the fields that hold them.
TABLE_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("altitude", "m", "altitudes"),
    ("temperature", "K", "temperatures"),
    ("pressure", "Pa", "pressures"),
    ("density", "kg/m³", "densities"),
)
#: The temperature gradient by which a table is continued beyond its ends: the standard
#: atmosphere's troposphere, β = −6.5 K/km in geopotential height [K/m].
TABLE_LAPSE: float = -0.0065
#: The lowest temperature a table's continuation above its top row reaches [K]: the standard
#: atmosphere's tropopause (its isothermal layer from 11 km), where its troposphere's lapse stops.
TABLE_TROPOPAUSE: float = ISA_LAYERS[1].temperature
#: Largest relative difference between a row's density and ``p/(R·T)`` of dry air: humidity
#: (virtual temperature) changes the density by about 2 % at most, a pressure in hPa by a factor 100.
TABLE_DENSITY_CHECK: float = 0.1
#: A level farther than this outside a GEKKO model's span [m] is folded into the straight line it
#: is there (its corner, ``SMOOTHING²/(4·d)`` wide at a distance ``d``, is below 1e-8 of a metre).
TABLE_FOLD: float = 1.0
#: Corners summed in one expression on a GEKKO model (about 80 characters each).
TABLE_CHUNK: int = 50
#: Width of the smooth corners of the table's interpolation [m] (the wind tables' :func:`~paratrooper.physics.wind.hinge`).
TABLE_SMOOTHING: float = 1e-4


#: The exponent of ``T/T_e`` in each column's continuation beyond a table's ends: none for the
#: temperature itself (its line), the hydrostatic ones for the pressure and the density (class Notes).
_TABLE_POWER: dict[str, float | None] = {
    "temperature": None,
    "pressure": -ISA_G0 / (TABLE_LAPSE * ISA_R),
    "density": -ISA_G0 / (TABLE_LAPSE * ISA_R) - 1.0,
}
#: The field of :class:`TabulatedAtmosphere` that holds each column.
_FIELD: dict[str, str] = {name: key for name, _, key in TABLE_COLUMNS}


def _corner(u: Any, sqrt: Any) -> Any:
    """A smooth ``max(u, 0)``, ``(u + sqrt(u² + δ²))/2`` with ``δ =`` :data:`TABLE_SMOOTHING` (numbers or GEKKO)."""
    return 0.5 * (u + sqrt(u * u + TABLE_SMOOTHING**2))


@dataclass(frozen=True)
class TabulatedAtmosphere:
    """An atmosphere given as a table of altitude, temperature, pressure and density (a forecast's levels).

    Parameters
    ----------
    altitudes : sequence of float
        Geometric altitudes above sea level [m], strictly increasing; at least two.
    temperatures : sequence of float
        Air temperature at each altitude [K], > 0.
    pressures : sequence of float
        Pressure at each altitude [Pa], > 0 and falling as the altitude rises.
    densities : sequence of float
        Air density at each altitude [kg/m³], > 0 and within 10 % of
        ``p/(R·T)`` (:data:`TABLE_DENSITY_CHECK`: humidity may lower it a little).
    source : str or None
        Where the table came from (a file name), for messages and outputs.

    Raises
    ------
    ParameterError
        ``"atmosphere_table"`` if a column is not a list of finite numbers,
        the columns differ in length, hold fewer than two rows or more than
        :data:`~paratrooper.validation.MAX_WIND_ROWS`, a temperature, pressure
        or density is not > 0, a density is far from ``p/(R·T)`` (a pressure
        in hPa), the altitudes do not increase, or the pressure does not fall
        as they rise.

    Notes
    -----
    **Between the rows** the temperature is linear in the altitude, and the
    pressure and the density are log-linear: ``ln ρ`` is the straight line
    between the rows' ``ln ρ_k``. That is the hydrostatic profile of a layer
    whose temperature changes little: with ``dp/dh = −ρ·g`` and ``ρ = p/(R·T)``
    an isothermal layer has ``ln ρ`` exactly linear in the height, and one of
    lapse rate β has ``ln ρ`` off the chord by at most
    ``(g/(R·T) + β/T)·β·Δh²/(8·T)``, 2e-5 over the 250 m between two levels
    of a 25-hPa forecast, while linear interpolation of ``ρ`` itself would be
    off by ``Δh²/(8·H_ρ²)`` = 1e-4 (``H_ρ ≈ 9 km``, the density's scale height).

    **Beyond the ends** the table is continued as the standard atmosphere's
    troposphere continues a layer: the temperature on the lapse rate
    β = :data:`TABLE_LAPSE` in geopotential height ``H``
    (:func:`geopotential_height`), ``T = T_e + β·(H − H_e)``, the pressure
    hydrostatic, ``p = p_e·(T/T_e)^(−g₀/(β·R))``, and the density
    ``ρ = ρ_e·(T/T_e)^(−g₀/(β·R) − 1)`` (ICAO Doc 7488/3, eqs. 12 to 14, from
    the end row ``e``). Above the top row the lapse stops where the
    temperature reaches the standard tropopause's, :data:`TABLE_TROPOPAUSE`
    (216.65 K; the top row's own temperature if it is colder), and the air
    is isothermal beyond, ``p = p_c·exp(−g₀·(H − H_c)/(R·T_c))``, as the
    standard atmosphere's stratosphere begins: the line alone would reach
    0 K some 40 km above a warm top row (and an integrator's trial step may
    ask that far), where no pressure or density follows.
    :meth:`outside` says when a jump uses it.

    **One formula** gives all three, in numpy and on a GEKKO model
    (:meth:`declare`): the piecewise-linear interpolant written with the
    change of slope ``c_k`` at each row, ``Σ c_k·max(h − h_k, 0)``, and the
    two continuations at ``min(h, h_0)`` and ``max(h, h_n)``, each ``max``
    smooth over :data:`TABLE_SMOOTHING` (1e-4 m): the smoothing changes
    ``ln ρ`` by less than 1e-9. On a model, a row farther than
    :data:`TABLE_FOLD` below the model's span is the straight line it is
    there, one above it nothing, so that only the rows the jump can cross
    cost a term; the terms are summed in intermediates of
    :data:`TABLE_CHUNK`. Measured on ERA5's 37 levels (13 crossed by a
    jump from 3500 m), a corner per row inside the one intermediate instead
    of an intermediate per row took a ``fast`` jump from 0.40 to 0.35 s of CPU.
    On a grid with a point wherever the solution crosses a row, each
    element stays in one layer, and the model declares that layer's own law
    instead (:meth:`_layered`: the same interpolant without the smoothing,
    its coefficients GEKKO parameters); under the same 37 levels a ``fast``
    sample of a dispersion took about 240 ms of CPU instead of 270 ms.
    In numbers the rows' corners are summed at once from coefficients made
    when the table is (``_lines``); one altitude, in floats, takes its
    layer's line by bisection and the smoothing of the rows about it
    (``_one_total``, the same sum to about 1e-15), and folds an end row
    farther than :data:`TABLE_FOLD` into its continuation's value, as a
    model's span does (1e-13 of the density from the arrays' sum): the
    predictions of a jump's crossings ask for hundreds of densities, and
    made from the table at every call they cost a ``fast`` sample under the
    37 levels 0.37 s of Python beside its 0.3 s of solves (1.5 ms a call
    then, 23 µs summed over the rows, 5.5 µs from the layer; measured with
    ``scripts/benchmark_weather_sweep.py``; with the ends folded, 2.9 µs
    against 4.6 µs a call of :meth:`density` inside a table of 37 rows).

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere (extended
       to 80 kilometres (262 500 feet))*, Doc 7488/3, 3rd ed.
    .. [2] Wallace, J. M., & Hobbs, P. V. (2006). *Atmospheric Science: An
       Introductory Survey*, 2nd ed. Academic Press, §3.2 (the hypsometric
       equation; virtual temperature).
    """

    altitudes: tuple[float, ...]
    temperatures: tuple[float, ...]
    pressures: tuple[float, ...]
    densities: tuple[float, ...]
    source: str | None = None
    #: The file read, as an absolute path when it was read (see :attr:`WindTable.origin
    #: <paratrooper.physics.wind.WindTable.origin>`), or None. No part of the table's value.
    origin: str | None = field(default=None, compare=False, repr=False)

    #: The ``atmosphere`` parameter's name for this kind.
    kind: ClassVar[str] = "table"
    #: Each column's interpolant, made once by ``__post_init__`` (see :meth:`_continued`).
    _lines: ClassVar[dict[str, tuple[np.ndarray, ...]]]
    #: The same as lists of floats, with each layer's slope, for one altitude (:meth:`_one_total`).
    _floats: ClassVar[dict[str, tuple[list[float], ...]]]

    def __post_init__(self) -> None:
        where = source_where(self.source, "atmosphere_table")
        sizes = []
        for name, _unit, key in TABLE_COLUMNS:
            numbers = check_column("atmosphere_table", name, getattr(self, key), where)
            object.__setattr__(self, key, numbers)
            sizes.append(len(numbers))
        check_rows("atmosphere_table", sizes, where)
        h, t, p, rho = (np.asarray(getattr(self, key), dtype=float) for _, _, key in TABLE_COLUMNS)
        for (name, unit, _), values in zip(TABLE_COLUMNS[1:], (t, p, rho), strict=True):
            if np.any(values <= 0.0):
                i = int(np.argmax(values <= 0.0))
                raise ParameterError(
                    "atmosphere_table",
                    f"{name}{where} must be > 0 at every row; at {h[i]:g} m it is {values[i]:g} {unit}",
                )
        if np.any(np.diff(h) <= 0):
            raise ParameterError("atmosphere_table", f"altitudes{where} must increase from the first row down")
        # the air's weight holds up the air above it (dp/dh = -rho*g): a pressure that does not fall
        # as the altitude rises is a column mixed up, or levels in the wrong order
        if np.any(np.diff(p) >= 0):
            i = int(np.argmax(np.diff(p) >= 0)) + 1
            raise ParameterError(
                "atmosphere_table",
                f"pressure{where} must fall as the altitude rises; at {h[i]:g} m it is {p[i]:g} Pa, "
                f"not below the {p[i - 1]:g} Pa at {h[i - 1]:g} m",
            )
        dry = p / (ISA_R * t)
        off = np.abs(rho / dry - 1.0)
        if np.any(off > TABLE_DENSITY_CHECK):
            i = int(np.argmax(off))
            raise ParameterError(
                "atmosphere_table",
                f"the density {rho[i]:g} kg/m³ at {h[i]:g} m{where} is far from p/(R·T) = {dry[i]:.4g} kg/m³: "
                "give the temperature in K, the pressure in Pa and the density in kg/m³",
            )
        # each column's interpolant, made once: (altitudes, temperatures, values, changes of slope),
        # and for one altitude in floats the same with each layer's slope (:meth:`_one_total`)
        lines, floats = {}, {}
        for column in ("temperature", "pressure", "density"):
            values = t if column == "temperature" else np.log(p if column == "pressure" else rho)
            slopes = np.diff(values) / np.diff(h)
            change = np.concatenate([[slopes[0]], np.diff(slopes), [-slopes[-1]]])
            lines[column] = (h, t, values, change)
            floats[column] = (h.tolist(), t.tolist(), values.tolist(), change.tolist(), slopes.tolist())
        object.__setattr__(self, "_lines", lines)
        object.__setattr__(self, "_floats", floats)

    # --- the one interpolation -------------------------------------------------------------

    def _continued(self, y: Any, column: str, ops: Any, span: tuple[float, float] | None = None) -> Any:
        """Temperature [K], ``ln p`` or ``ln ρ`` at altitude(s) `y`: the table's interpolant and its continuations.

        `ops` is numpy for numbers (then `y` is an array, and the result
        one of its shape), ``math`` for one number, or a GEKKO model for
        expressions (its ``sqrt``, ``log`` and ``Intermediate``); `span` folds the rows outside a
        model's altitudes (class Notes).
        """
        # one number in floats (the same IEEE arithmetic as numpy's scalars, without their overhead)
        rows: tuple[Any, ...] = self._floats[column][:4] if ops is math else self._lines[column]
        h, _, values, change = rows
        gekko = ops is not np and ops is not math
        wrap = ops.Intermediate if gekko else (lambda e: e)
        if span is None and ops is math:
            # one altitude is a span of its own: an end row farther than the fold is its continuation's
            # value there (its smoothing below 1e-12 of ln ρ), so inside the table no logarithm is taken
            span = (y, y)
        low, high = (-math.inf, math.inf) if span is None else (span[0] - TABLE_FOLD, span[1] + TABLE_FOLD)

        def law(z: Any, i: int) -> Any:
            return self._beyond(z, column, i, ops, rows)

        if ops is math:  # one number, as an integrator asks at every step
            total: Any = self._one_total(y, column)
        elif not gekko:  # numbers: the same corners, summed over the rows at once
            total = _corner(np.asarray(y, dtype=float)[..., None] - h, np.sqrt) @ change
        else:
            # rows below the span are one straight line there; rows above it are zero
            under = h <= low
            total = float(np.sum(change[under])) * y - float(np.sum(change[under] * h[under]))
            for n, k in enumerate(np.flatnonzero(~under & (h < high)), 1):
                total = total + change[k] * _corner(y - h[k], ops.sqrt)
                if n % TABLE_CHUNK == 0:  # so that no model line nears GEKKO's 15 000 characters
                    total = wrap(total)
        below = law(wrap(y - _corner(y - h[0], ops.sqrt)), 0) if h[0] > low else values[0]
        above = law(wrap(h[-1] + _corner(y - h[-1], ops.sqrt)), -1) if h[-1] < high else values[-1]
        return below + (above - values[-1]) + total

    def _beyond(self, z: Any, column: str, i: int, ops: Any, rows: tuple[Any, ...]) -> Any:
        """The continuation of `column` beyond end row `i` (0 or -1) at altitude `z`, equal to the row's value there.

        The standard atmosphere's lapse from that row (class Notes): the
        temperature on its line, ``ln p`` and ``ln ρ`` hydrostatic. `rows` are
        the column's ``(altitudes, temperatures, values, ...)``, `ops` as in :meth:`_continued`.
        """
        h, t, values = rows[0], rows[1], rows[2]
        up = geopotential_height(z) - geopotential_height(h[i])  # [m geopotential] from the row
        # above the top row the lapse holds down to the tropopause's temperature, isothermal beyond
        # (class Notes), so that far above a warm top the temperature never reaches 0 K; below the
        # first row the temperature only rises, and the lapse holds all the way
        coldest = min(float(t[i]), TABLE_TROPOPAUSE)
        reach = (float(t[i]) - coldest) / -TABLE_LAPSE  # how far above the row the lapse holds [m geopotential]
        lapsed: Any = up  # the climb on the lapse, and the climb in isothermal air above it
        isothermal: Any = None
        if i != 0 and reach > 0.0:
            isothermal = _corner(up - reach, ops.sqrt)  # smooth where it starts, as the rows' corners are
            lapsed = up - isothermal
        elif i != 0:  # a top row at the tropopause's temperature or colder: isothermal from it
            lapsed, isothermal = None, up
        power = _TABLE_POWER[column]
        # the exponent of T/T_e: 1 for the temperature itself (as its line), the hydrostatic one for p and ρ
        if power is None:
            return t[i] if lapsed is None else t[i] + TABLE_LAPSE * lapsed
        out = values[i] if lapsed is None else values[i] + power * ops.log(1.0 + TABLE_LAPSE * lapsed / t[i])
        # isothermal air: p and ρ fall alike, by e over each scale height R·T/g₀
        return out if isothermal is None else out - ISA_G0 * isothermal / (ISA_R * coldest)

    def _layered(self, m: Any, y: Any, layers: np.ndarray) -> Any:
        """``ln ρ`` on a model whose grid has a point at every row the solution crosses: each element's own layer.

        `layers` holds an altitude inside the layer of each element, one
        per grid point (for the element that starts there). In a layer
        between two rows ``ln ρ`` is the straight line ``a_i + b_i·y``
        between them, below the first row or above the last the
        continuation from that row (:meth:`_beyond`), switched on by a 0 or
        1 weight; the coefficients and the weights are GEKKO parameters.
        GEKKO holds a parameter at its value at the start of an element on
        its interior nodes and takes the next value at the end node, where
        the solution is at a row and the two layers' laws agree. This is
        :meth:`_continued`'s interpolant without its corners' smoothing,
        which changes ``ln ρ`` by less than 1e-9 (class Notes), at the cost
        of one straight line where the corners cost a square root for each
        row inside the model's span.
        """
        rows = self._lines["density"]
        h, values = rows[0], rows[2]
        level, slope = layer_lines(h, values, layers)
        log_rho: Any = m.Param(value=level) + m.Param(value=slope) * y
        for beyond, end in ((layers < h[0], 0), (layers >= h[-1], -1)):
            if np.any(beyond):
                log_rho = log_rho + m.Param(value=beyond.astype(float)) * (
                    self._beyond(y, "density", end, m, rows) - float(values[end])
                )
        return log_rho

    def _one_total(self, y: float, column: str) -> float:
        """The rows' corners ``Σ c_k·corner(y − h_k)`` of :meth:`_continued` at one altitude `y` [m], in floats.

        Each corner is ``max(u, 0)`` plus its smoothing ``δ²/(2·(√(u² + δ²) + |u|))``
        (``u = y − h_k``, ``δ`` = :data:`TABLE_SMOOTHING`). The ``max`` terms
        sum to the straight line of the layer that holds `y`
        (:func:`~paratrooper.physics.tables.line_at`). The smoothing is summed over
        the two rows on each side of `y`; a row farther off adds less than
        ``|c_k|·δ²/(4·|u|)``, 2.5e-13 of ``ln ρ`` for a change of slope of
        1e-4 /m at a row 1 m away (ERA5's rows are 200 m apart and more). A
        density at one altitude costs 5.5 µs so, 23 µs with the sum over
        every row in arrays (ERA5's 37 levels).
        """
        h, _, values, change, slopes = self._floats[column]
        k = bisect.bisect_right(h, y) - 1  # the layer of y: its line, and the rows about it for their smoothing
        total = line_at(h, values, slopes, y, k) - values[0]
        square = TABLE_SMOOTHING * TABLE_SMOOTHING
        for j in range(max(k - 1, 0), min(k + 3, len(h))):
            u = y - h[j]
            total += change[j] * (0.5 * square / (math.sqrt(u * u + square) + abs(u)))
        return total

    def _numbers(self, altitude: Any, column: str) -> float | np.ndarray:
        """:meth:`_continued` in numpy for a number or an array of altitudes [m]."""
        if isinstance(altitude, float) and ISA_LOW <= altitude <= ISA_HIGH:
            # one altitude, as an integrator asks at every step: in floats, without the checks of arrays
            h, _, values, _, _ = self._floats[column]
            if h[0] + TABLE_FOLD <= altitude <= h[-1] - TABLE_FOLD:
                # inside the table both continuations are folded (see _continued): its rows' corners alone
                value = values[0] + self._one_total(altitude, column)
            else:
                value = self._continued(altitude, column, math)
            value = value if column == "temperature" else math.exp(min(value, 700.0))
            if not math.isfinite(value) or value > 1e300:
                raise ParameterError("altitude", f"is too far above the table{self._where()} to continue it")
            return float(value)
        heights = _altitudes("altitude", altitude)
        out = np.asarray(self._continued(heights, column, np), dtype=float)
        if column != "temperature":
            out = np.exp(out)
        if not np.all(np.isfinite(out)):
            raise ParameterError("altitude", f"is too far above the table{self._where()} to continue it")
        return float(out) if heights.ndim == 0 else out

    def _where(self) -> str:
        return f" {self.source!r}" if self.source else ""

    # --- the atmosphere's faces --------------------------------------------------------------

    def density(self, altitude: Any) -> float | np.ndarray:
        """Density [kg/m³] at geometric `altitude` [m]: a float for a number, an array of its shape otherwise."""
        return self._numbers(altitude, "density")

    def temperature(self, altitude: Any) -> float | np.ndarray:
        """Temperature [K] at geometric `altitude` [m]."""
        return self._numbers(altitude, "temperature")

    def pressure(self, altitude: Any) -> float | np.ndarray:
        """Pressure [Pa] at geometric `altitude` [m]."""
        return self._numbers(altitude, "pressure")

    def declare(
        self, m: Any, y: Any, *, span: tuple[float, float], guess: float | None = None, layers: Any = None
    ) -> Any:
        """The density at altitude `y` on the GEKKO model `m`: ``exp`` of the table's ``ln ρ`` (class Notes).

        Parameters
        ----------
        m : GEKKO
            The model.
        y : GEKKO Var
            The altitude [m].
        span : (float, float)
            Lowest and highest altitude the model's solution may reach [m];
            rows outside it are folded (exactly, to 1e-8).
        guess : float, optional
            Unused: the density is an intermediate, not a variable.
        layers : array_like, optional
            For a grid with a point wherever the solution crosses a row of
            the table: an altitude inside the layer of each element [m], one
            per grid point (for the element that starts there). ``ln ρ`` is
            then each element's own layer's law (:meth:`_layered`).

        Returns
        -------
        GEKKO Intermediate
            The density [kg/m³].
        """
        if layers is not None:
            return m.Intermediate(m.exp(self._layered(m, y, np.asarray(layers, dtype=float))))
        return m.Intermediate(m.exp(self._continued(y, "density", m, span)))

    def outside(self, low: float, high: float) -> str | None:
        """A note for the user if altitudes `low` to `high` [m] leave the table; None if they stay inside."""
        h0, hn = self.altitudes[0], self.altitudes[-1]
        parts = []
        if low < h0:
            parts.append(f"below {h0:.0f} m")
        if high > hn:
            parts.append(f"above {hn:.0f} m")
        if not parts:
            return None
        floor = f", constant once it is {TABLE_TROPOPAUSE:g} K" if high > hn else ""
        return (
            f"the atmosphere table{self._where()} covers {h0:.0f} to {hn:.0f} m; "
            f"{' and '.join(parts)} the temperature follows the standard lapse rate "
            f"({TABLE_LAPSE * 1000:g} K/km{floor}) and the pressure is hydrostatic"
        )

    def rows(self) -> dict[str, list[float]]:
        """The table's columns by name (:data:`TABLE_COLUMNS`), as plain lists."""
        return {name: list(getattr(self, key)) for name, _, key in TABLE_COLUMNS}


def read_atmosphere_table(path: Any) -> TabulatedAtmosphere:
    """Read an atmosphere table from a CSV file.

    Parameters
    ----------
    path : str or Path
        A CSV file with a header row naming ``altitude,temperature,pressure,density``
        (m above sea level, K, Pa, kg/m³), in any order; other columns (a
        profile's winds) are ignored, and so are blank lines and lines starting with ``#``.

    Raises
    ------
    ParameterError
        ``"atmosphere_table"`` if the file is missing or unreadable, a column
        is missing, a cell is not a number, or the table is invalid
        (:class:`TabulatedAtmosphere`).
    """
    from pathlib import Path

    from paratrooper.io.files import check_row_width, file_origin, read_text, table_lines, unique_columns

    # read by the name as given: read_text refuses one that names a folder ('atm.csv/'), which a Path drops
    lines = table_lines(read_text(path, "atmosphere_table", "utf-8-sig"))
    path = Path(path)
    where = repr(str(path))
    if not lines:
        raise ParameterError("atmosphere_table", f"{where} is empty")
    unique_columns(lines[0][1], where, f"its header (line {lines[0][0]})", "atmosphere_table")
    header = [c.strip().lower() for c in lines[0][1]]
    names = [name for name, _, _ in TABLE_COLUMNS]
    missing = [name for name in names if name not in header]
    if missing:
        raise ParameterError(
            "atmosphere_table", f"{where} has no column {', '.join(missing)}; its header must name {','.join(names)}"
        )
    columns: dict[str, list[float]] = {name: [] for name in names}
    for number, row in lines[1:]:
        check_row_width(row, len(header), number, where, "atmosphere_table")
        for name in names:
            cell = row[header.index(name)]
            columns[name].append(check_cell("atmosphere_table", cell, name, number, where))
    h, t, p, rho = (tuple(columns[name]) for name in names)
    return TabulatedAtmosphere(h, t, p, rho, source=str(path), origin=file_origin(path))


#: An atmosphere: constant density, the standard atmosphere, or a table.
Atmosphere = ConstantAtmosphere | StandardAtmosphere | TabulatedAtmosphere
