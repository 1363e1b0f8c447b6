"""Air density: a constant value, or the ICAO standard atmosphere.

Each atmosphere is a small value object that gives its density in numpy
(:meth:`~ConstantAtmosphere.density`) and declares it on a GEKKO model
(:meth:`~ConstantAtmosphere.declare`). The standard atmosphere comes from
the maintained ``ambiance`` package, which is imported only when it is
needed, so the rest of paratrooper works without it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.validation import check_limited, check_number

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
    "declare_isa_density",
    "density_table",
    "geometric_altitude",
    "geopotential_height",
    "isa_density",
    "isa_layer",
    "jump_density",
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


def _altitudes(name: str, altitude: Any) -> np.ndarray:
    """`altitude` as a float array inside the ISA range, or a :class:`ParameterError` naming `name`."""
    allowed = f"a finite number or array of numbers from {ISA_LOW:g} to {ISA_HIGH:g} [m]"
    if isinstance(altitude, (bool, np.bool_, str, bytes)):
        raise ParameterError(name, f"must be {allowed}, got {altitude!r}")
    try:
        heights = np.asarray(altitude, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be {allowed}, got {altitude!r}") from None
    if np.asarray(altitude).dtype == np.bool_:
        raise ParameterError(name, f"must be {allowed}, got {altitude!r}")
    if heights.size and not np.all(np.isfinite(heights)):
        raise ParameterError(name, f"must be {allowed}, got a value that is not finite")
    if heights.size and (heights.min() < ISA_LOW or heights.max() > ISA_HIGH):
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
        the ICAO range; ``"atmosphere"`` if ``ambiance`` is not installed.

    Notes
    -----
    ``ambiance`` converts the geometric height ``h`` to the geopotential
    height ``H = r₀·h/(r₀ + h)`` (``r₀ = 6 356 766 m``), takes the layer's
    temperature ``T = T_b + β·(H − H_b)`` and pressure (barometric formula,
    isothermal or with a constant lapse rate ``β``), and returns
    ``ρ = p/(R·T)`` with ``R = 287.052 87 J/(kg·K)``. At sea level this is
    ``ρ₀ = 101 325/(287.052 87 × 288.15) = 1.225 kg/m³``.

    References
    ----------
    .. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere (extended
       to 80 kilometres (262 500 feet))*, Doc 7488/3, 3rd ed. International
       Civil Aviation Organization, Montréal.
    .. [2] Dettmann, A. *ambiance: A full implementation of the ICAO
       standard atmosphere 1993*. Airinnova AB.
       https://github.com/airinnova/ambiance
    """
    heights = _altitudes("altitude", altitude)
    try:
        from ambiance import Atmosphere
    except ImportError:
        raise ParameterError("atmosphere", "'isa' needs the ambiance package: pip install ambiance") from None
    if heights.size == 0:
        return np.empty(heights.shape)
    density = np.asarray(Atmosphere(heights.ravel()).density, dtype=float).reshape(heights.shape)
    if heights.ndim == 0:
        return float(density)
    return density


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
    .. [2] Dettmann, A. *ambiance*. Airinnova AB.
       https://github.com/airinnova/ambiance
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

    def density_at(self, height: Any, exp: Any = np.exp) -> Any:
        """Density at geopotential height(s) `height` in this layer [kg/m³].

        `height` may be a number, an array or a GEKKO expression; for the
        latter pass the model's ``m.exp`` as `exp`.

        Notes
        -----
        ``ρ = ρ_b·(T/T_b)^(−g₀/(β·R) − 1)`` with ``T = T_b + β·(H − H_b)``
        where β ≠ 0, and ``ρ = ρ_b·exp(−g₀·(H − H_b)/(R·T_b))`` in an
        isothermal layer: the hydrostatic equation with ``ρ = p/(R·T)``
        (Doc 7488/3, eqs. 12 to 14).
        """
        if self.lapse == 0.0:
            return self.density * exp(-ISA_G0 * (height - self.base) / (ISA_R * self.temperature))
        ratio = 1.0 + self.lapse * (height - self.base) / self.temperature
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
    height = geopotential_height(float(_altitudes("altitude", altitude)))
    for layer in ISA_LAYERS:
        if height <= layer.top:
            return layer
    return ISA_LAYERS[-1]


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
    ``H = r₀·y/(r₀ + y)`` and the layer's law of :meth:`IsaLayer.density_at`.
    Measured against a cubic spline through ambiance at 100-m knots on the
    ISA jump at ``fast`` fidelity: the same landing to 1e-6 m, with one
    solver variable fewer at every node and no spline to evaluate.
    """
    return m.Intermediate(layer.density_at(geopotential_height(y), exp=m.exp))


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
    .. [2] Dettmann, A. *ambiance*. Airinnova AB. https://github.com/airinnova/ambiance
    """
    heights = _altitudes("altitude", altitude)
    try:
        from ambiance import Atmosphere
    except ImportError:
        raise ParameterError(
            "atmosphere", "the speed of sound needs the ambiance package: pip install ambiance"
        ) from None
    if heights.size == 0:
        return np.empty(heights.shape)
    sound = np.asarray(Atmosphere(heights.ravel()).speed_of_sound, dtype=float).reshape(heights.shape)
    return float(sound) if heights.ndim == 0 else sound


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
        if np.ndim(altitude) == 0:
            return self.air_density
        return np.full(np.shape(altitude), self.air_density)

    def declare(self, m: Any, y: Any, *, span: tuple[float, float] | None = None, guess: float | None = None) -> float:
        """The density on a GEKKO model: the number ``ρ`` (the other arguments are unused)."""
        return self.air_density


@dataclass(frozen=True)
class StandardAtmosphere:
    """The ICAO standard atmosphere (1993), from ``ambiance``.

    Notes
    -----
    In numpy the density is :func:`isa_density` at the altitude (or, for a
    number, its layer's law, the same). On a GEKKO model it is the closed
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
    .. [2] Dettmann, A. *ambiance: A full implementation of the ICAO
       standard atmosphere 1993*. https://github.com/airinnova/ambiance
    """

    kind: ClassVar[str] = "isa"

    def density(self, altitude: Any) -> float | np.ndarray:
        """The density at `altitude` [m] [kg/m³]: :func:`isa_density`, by its layer's law for a number.

        A scalar call of ambiance costs about 2 ms and the runner makes
        several a jump; the exact law of the altitude's layer
        (:meth:`IsaLayer.density_at`) is the same number to 1e-12 (tested).
        """
        if np.ndim(altitude) == 0 and not isinstance(altitude, (bool, str, bytes)):
            return float(isa_layer(altitude).density_at(geopotential_height(float(altitude))))
        return isa_density(altitude)

    def declare(self, m: Any, y: Any, *, span: tuple[float, float], guess: float | None = None) -> Any:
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

        Returns
        -------
        GEKKO Intermediate or Var
            The density [kg/m³].
        """
        layer = isa_layer(span[1])
        if isa_layer(span[0]) is layer:
            return declare_isa_density(m, y, layer)
        heights, densities = density_table(span[0], span[1], SPLINE_SPACING)
        rho = m.Var(value=float(densities[-1]) if guess is None else guess)
        m.cspline(y, rho, heights, densities, bound_x=False)
        return rho


#: An atmosphere: constant density, or the standard atmosphere.
Atmosphere = ConstantAtmosphere | StandardAtmosphere


def jump_density(jump: Any, altitude: float) -> float:
    """Air density the jump's drag sees at `altitude` [m] [kg/m³] (its atmosphere's :meth:`density`)."""
    return float(jump.air.density(altitude))
