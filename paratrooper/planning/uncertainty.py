"""Distributions of uncertain jump parameters, and how they are written.

A distribution is given on the command line as ``DIST:A:B`` (``--vary
wind-x=normal:0:2``) or in a scenario's ``[uncertainty]`` table, either as the
same string or as a table::

    [uncertainty]
    wind_x = "normal:0:2"
    deploy_time = { distribution = "uniform", low = 58, high = 62 }
    mass = { distribution = "normal", mean = 90, std = 8, low = 60, high = 130 }
    canopy_cd = { distribution = "choice", values = [0.52, 0.56, 0.60] }

Every distribution draws from an explicit :class:`numpy.random.Generator`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, dataclass, fields
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.validation import LIMITS, check_number, is_real, known_names, plain, set_number, shown

DISTRIBUTIONS = ("normal", "uniform", "choice")
#: Numeric jump parameters that may be varied, with their units.
VARIABLE: dict[str, str] = {
    "altitude": "m",
    "aircraft_speed": "m/s",
    "exit_descent_rate": "m/s",
    "mass": "kg",
    "gravity": "m/s²",
    "drag_freefall": "kg/m",
    "drag_open": "kg/m",
    "freefall_drag_area": "m²",
    "canopy_diameter": "m",
    "canopy_cd": "-",
    "deploy_time": "s",
    "deploy_altitude": "m",
    # a spread of the pull height around the jump's own (in a load, each group's own opening height)
    "deploy_offset": "m",
    "aad_altitude": "m",
    "ground_elevation": "m",
    "air_density": "kg/m³",
    "fill_time": "s",
    "wind_x": "m/s",
    "wind_z": "m/s",
    "wind_reference_height": "m",
    "wind_exponent": "-",
    "wind_roughness": "m",
    "wind_scale": "-",
    "wind_turn": "degrees",
    # a wind given as a speed and the true direction it blows from, with the track's heading
    "wind_speed": "m/s",
    "wind_direction": "degrees",
}
#: The pseudo-parameters that stand for (wind_x, wind_z).
POLAR_WIND = ("wind_speed", "wind_direction")
#: The uncertain parameters that are a wind of their own: a wind table or a weather file's wind they would replace.
VARIED_WINDS = ("wind_x", "wind_z", *POLAR_WIND)
#: The pseudo-parameter added to the jump's own pull altitude [m].
DEPLOY_OFFSET = "deploy_offset"
#: The pseudo-parameter of an ensemble's member: each sample draws one, with equal probability
#: (a :class:`Choice` of the member numbers, drawn in its sorted place with the others).
MEMBER = "member"
#: A truncated normal is drawn by rejection; a truncation that keeps less
#: than this share of the distribution is refused rather than looped on.
MIN_ACCEPTANCE = 1e-3


@dataclass(frozen=True)
class Normal:
    """Normal with `mean` and standard deviation `std`, optionally truncated to ``[low, high]``."""

    mean: float
    std: float
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        set_number(self, "mean", "-")
        set_number(self, "std", "-", low=0.0, low_inclusive=True)
        for name in ("low", "high"):
            value = getattr(self, name)
            # an infinite bound is no truncation, numpy's infinity too (np.float32's was "not a finite number")
            try:
                infinite = is_real(value) and math.isinf(value)
            except OverflowError:  # 10**400 is beyond any float and no infinity: check_number refuses it
                infinite = False
            object.__setattr__(self, name, float(value) if infinite else check_number(name, value, "-"))
        if not self.low <= self.mean <= self.high:
            raise ParameterError("normal", f"needs low <= mean <= high, got {self.low:g}, {self.mean:g}, {self.high:g}")
        if self.std > 0 and _normal_share(self) < MIN_ACCEPTANCE:
            raise ParameterError("normal", "truncation keeps too little of the distribution; widen low..high")

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.std == 0.0:
            return np.full(n, self.mean)
        out = np.empty(0)
        while out.size < n:
            draw = rng.normal(self.mean, self.std, size=max(2 * (n - out.size), 16))
            out = np.concatenate([out, draw[(draw >= self.low) & (draw <= self.high)]])
        return out[:n]

    @property
    def highest(self) -> float:
        """The largest value a draw can take (inf if untruncated above)."""
        return self.high

    @property
    def center(self) -> float:
        return self.mean

    @property
    def ends(self) -> tuple[float, ...]:
        """None: a normal's draws come near a bound only in its tails, and a truncation often lies where
        no draw goes (``fit``'s drag area, truncated at 0, 28 standard deviations below its mean); a draw
        beyond the parameter's range is an invalid sample, counted as such."""
        return ()


def _normal_share(d: Normal) -> float:
    def cdf(x: float) -> float:
        return 0.5 * math.erfc(-(x - d.mean) / (d.std * math.sqrt(2.0)))

    return cdf(d.high) - cdf(d.low)


@dataclass(frozen=True)
class Uniform:
    """Uniform on ``[low, high]``."""

    low: float
    high: float

    def __post_init__(self) -> None:
        set_number(self, "low", "-")
        set_number(self, "high", "-")
        if self.high < self.low:
            raise ParameterError("uniform", f"needs low <= high, got {self.low:g} and {self.high:g}")
        if not math.isfinite(self.high - self.low):  # numpy draws low + (high - low)·u
            raise ParameterError(
                "uniform", f"needs high - low to be a finite number, got {self.low:g} to {self.high:g}"
            )

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(self.low, self.high, size=n)

    @property
    def highest(self) -> float:
        """The largest value a draw can take."""
        return self.high

    @property
    def center(self) -> float:
        return 0.5 * self.low + 0.5 * self.high  # the sum of 1e308 and 1e308 overflowed to inf

    @property
    def ends(self) -> tuple[float, ...]:
        """The draws' bounds."""
        return (self.low, self.high)


@dataclass(frozen=True)
class Choice:
    """Each of `values` with equal probability."""

    values: tuple[float, ...]

    def __post_init__(self) -> None:
        # a mapping's keys were taken as the values, its weights dropped: a choice's values are equally likely
        scalar = np.ndim(self.values) == 0 and hasattr(self.values, "__array__")  # a 0-d array cannot be iterated
        if (
            isinstance(self.values, (str, bytes, Mapping, set, frozenset))
            or not hasattr(self.values, "__iter__")
            or scalar
        ):
            raise ParameterError("choice", f"needs a list of numbers (equally likely), got {shown(self.values)}")
        values = tuple(check_number("choice", v, "-") for v in self.values)
        if not values:
            raise ParameterError("choice", "needs at least one value")
        object.__setattr__(self, "values", values)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return np.asarray(self.values)[rng.integers(0, len(self.values), size=n)]

    @property
    def center(self) -> float:
        return self.values[0]

    @property
    def ends(self) -> tuple[float, ...]:
        """Every value a draw can take."""
        return self.values

    @property
    def highest(self) -> float:
        """The largest value a draw can take."""
        return max(self.values)


Distribution = Normal | Uniform | Choice
_CLASSES = {"normal": Normal, "uniform": Uniform, "choice": Choice}
#: The name of each kind of distribution, as ``--vary`` and ``[uncertainty]`` spell it.
DISTRIBUTION_NAMES = {cls: name for name, cls in _CLASSES.items()}


def check_uncertainty(uncertainty: Any) -> None:
    """Refuse `uncertainty` unless it maps names of parameters that can vary (or :data:`MEMBER`) to distributions.

    The one check of a dispersion's and a plan's `uncertainty` argument.

    Raises
    ------
    ParameterError
        Naming ``uncertainty`` (or the entry) and what it must be.
    """
    if not isinstance(uncertainty, Mapping):
        raise ParameterError(
            "uncertainty", f"must be a mapping of parameter names to distributions, got {shown(uncertainty)}"
        )
    for name, distribution in uncertainty.items():
        if name != MEMBER and (not isinstance(name, str) or parameter_name(name, "uncertainty") != name):
            raise ParameterError(
                "uncertainty",
                f"{name!r} is not a parameter that can vary: give it as {parameter_name(name, 'uncertainty')!r}",
            )
        if not isinstance(distribution, Distribution):
            raise ParameterError(
                f"uncertainty {name!r}", f"must be a Normal, Uniform or Choice distribution, got {shown(distribution)}"
            )


def parameter_name(text: str, where: str = "vary") -> str:
    """A parameter's name from an option spelling (``wind-x``) or a field name (``wind_x``); `where` names an error."""
    name = text.strip().replace("-", "_")
    if name not in VARIABLE:
        raise ParameterError(where, f"{text!r} is not a parameter that can vary; {known_names(text, VARIABLE)}")
    return name


def unit_of(name: str) -> str:
    """The unit of the parameter `name` (:data:`~paratrooper.validation.LIMITS`), for its distribution's messages."""
    limit = LIMITS.get("deploy_altitude" if name == DEPLOY_OFFSET else name)
    return "-" if limit is None else limit.unit


def _in_unit(exc: ParameterError, unit: str) -> str:
    """`exc`'s message with a distribution's number in `unit` (a distribution alone knows none: ``[-]``)."""
    return exc.message.replace("[-]", f"[{unit}]")


def parse_distribution(text: str, where: str = "vary", unit: str = "-") -> Distribution:
    """``normal:MEAN:STD[:LOW:HIGH]``, ``uniform:LOW:HIGH`` or ``choice:V1[:V2...]``, its numbers in `unit`."""
    typed, *numbers = text.strip().split(":")
    kind = typed.strip().lower()
    usage = "normal:MEAN:STD (optionally :LOW:HIGH), uniform:LOW:HIGH or choice:V1:V2:..."
    if kind not in _CLASSES:  # echoed as typed ('N', not 'n')
        raise ParameterError(
            where, f"distribution {typed.strip()!r} is not one of {', '.join(DISTRIBUTIONS)}; write {usage}"
        )
    try:
        values = [float(plain(v.strip())) for v in numbers]
    except ValueError:
        raise ParameterError(where, f"{text!r}: the numbers must be numbers; write {usage}") from None
    counts = {"normal": (2, 4), "uniform": (2,)}
    if (kind in counts and len(values) not in counts[kind]) or (kind == "choice" and not values):
        raise ParameterError(where, f"{text!r} has {len(values)} numbers; write {usage}")
    try:
        if kind == "choice":
            return Choice(tuple(values))
        return _CLASSES[kind](*values)
    except ParameterError as exc:
        raise ParameterError(where, f"{text!r}: {exc.parameter} {_in_unit(exc, unit)}") from None


def parse_vary(text: str) -> tuple[str, Distribution]:
    """One ``--vary PARAM=DIST:A:B`` into (parameter name, distribution)."""
    if "=" not in text:
        raise ParameterError("vary", f"{text!r} must be PARAM=DIST:A:B, e.g. wind-x=normal:0:2")
    name, spec = text.split("=", 1)
    parameter = parameter_name(name)
    return parameter, parse_distribution(spec, unit=unit_of(parameter))


def parse_varies(texts: Sequence[str]) -> dict[str, tuple[Distribution, str]]:
    """Every ``--vary PARAM=DIST:A:B`` by parameter name, with the text that gave it.

    A parameter given twice is refused with both texts named: the last one
    winning silently would fly a distribution the user did not mean.
    """
    found: dict[str, tuple[Distribution, str]] = {}
    for text in texts:
        name, distribution = parse_vary(text)
        if name in found:
            raise ParameterError(
                "--vary", f"{name.replace('_', '-')} is given twice: --vary {found[name][1]} and --vary {text}"
            )
        found[name] = (distribution, text)
    return found


def from_table(table: dict[str, Any]) -> dict[str, Distribution]:
    """A scenario's ``[uncertainty]`` table into distributions by parameter name."""
    if not isinstance(table, dict):
        raise ParameterError("uncertainty", f"must be a table, got {table!r}")
    out: dict[str, Distribution] = {}
    keys: dict[str, str] = {}
    for key, spec in table.items():
        where = f"uncertainty.{key}"
        name = parameter_name(key, where)
        if name in keys:
            raise ParameterError(where, f"is {keys[name]!r} again: give each parameter once")
        keys[name] = key
        if isinstance(spec, str):
            out[name] = parse_distribution(spec, where, unit_of(name))
            continue
        kind = spec.get("distribution") if isinstance(spec, dict) else None
        # the same words as the string form takes: "NORMAL" was refused here and taken in "NORMAL:80:5"
        cls = _CLASSES.get(kind.strip().lower()) if isinstance(kind, str) else None
        if cls is None:
            typed = f", got distribution = {shown(kind)}" if isinstance(spec, dict) and "distribution" in spec else ""
            raise ParameterError(
                where, f"must be 'DIST:A:B' or a table with distribution = {' | '.join(DISTRIBUTIONS)}{typed}"
            )
        allowed = {f.name for f in fields(cls)}
        args = {k: v for k, v in spec.items() if k != "distribution"}
        unknown = set(args) - allowed
        if unknown:
            raise ParameterError(
                where,
                f"unknown key {sorted(unknown)[0]!r} of {cls.__name__}; {known_names(sorted(unknown)[0], allowed)}",
            )
        try:
            out[name] = cls(**args)
        except TypeError:
            needed = [f.name for f in fields(cls) if f.default is MISSING and f.default_factory is MISSING]
            optional = sorted(allowed - set(needed))
            more = f" (optionally {', '.join(optional)})" if optional else ""
            missing = [n for n in needed if n not in args]
            raise ParameterError(
                where, f"{cls.__name__} needs {', '.join(needed)}{more}; missing {', '.join(missing)}"
            ) from None
        except ParameterError as exc:
            raise ParameterError(where, f"{exc.parameter} {_in_unit(exc, unit_of(name))}") from None
    return out


def polar_heading(uncertainty: Mapping[str, Any], heading: float | None) -> float | None:
    """`heading` if `uncertainty` varies a wind speed and direction, which it turns into components; else None.

    A plan always has the aircraft's track; a dispersion takes it only where it acts.
    """
    return heading if any(name in uncertainty for name in POLAR_WIND) else None


def check_polar(
    uncertainty: dict[str, Distribution], heading: float | None, where: Mapping[str, str] | None = None
) -> None:
    """A wind speed and direction come together, with the track's heading.

    `where` names each parameter's distribution by where it was given (``--vary TEXT``, a scenario's
    ``[uncertainty]``); the errors name the first of the wind's there (default ``vary``).
    """
    given = [name for name in POLAR_WIND if name in uncertainty]
    named = (where or {}).get(given[0], "vary") if given else "vary"
    # an option (--vary) spells the names as typed there; a scenario's [uncertainty] and the library by their keys
    sep = "-" if named.startswith("--") else "_"
    speed, direction, x, z = (f"wind{sep}{n}" for n in ("speed", "direction", "x", "z"))
    if given and len(given) != 2:
        raise ParameterError(named, f"{speed} and {direction} go together (a fixed one as choice:VALUE)")
    if given and ("wind_x" in uncertainty or "wind_z" in uncertainty):
        raise ParameterError(named, f"vary the wind as {x}/{z} or as {speed}/{direction}, not both")
    if given and heading is None:
        raise ParameterError("heading", "is needed to turn a wind speed and direction into x and z components")
