"""The scenario schema: every parameter of a jump, once.

:data:`PARAMETERS` is one table of the flat parameters of a jump, in the
order a scenario file holds them, and :data:`SETTINGS` the numerical
settings of its ``[numerics]`` table. Each :class:`Parameter` carries its
name (the scenario key; its option is the name with dashes, ``--deploy-time``),
its value in the report's jump, whether it may be absent, the bounds it
takes from the other parameters (a deploy altitude lies between the ground
and the exit), and the help text of its option. Its range and unit are
:data:`paratrooper.validation.LIMITS` ``[name]``, the one table of ranges.

From this table come the checks of the flat parameters (:func:`check`),
the reading and writing of absent values in TOML (:func:`from_toml`,
:func:`to_toml`), the layering of a scenario over the report's jump
(:data:`ALTERNATIVES`), and the command-line options
(:mod:`paratrooper.cli.options`). The rules that tie several parameters
together (exactly one free-fall drag, a canopy given one way) stay with the
jump (:mod:`paratrooper.scenario.jump`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from paratrooper.errors import ParameterError
from paratrooper.physics.atmosphere import ATMOSPHERES, TabulatedAtmosphere
from paratrooper.physics.gravity import GRAVITY_MODELS
from paratrooper.physics.wind import WIND_PROFILES
from paratrooper.validation import LIMITS, check_limited, check_point, check_whole, is_real, shown

__all__ = [
    "ALTERNATIVES",
    "DRAG_LAWS",
    "FIDELITIES",
    "FLIGHT",
    "OPTIONAL",
    "PARAMETERS",
    "SECTIONS",
    "SETTINGS",
    "Parameter",
    "check",
    "defaults",
    "from_toml",
    "to_toml",
]

FIDELITIES: tuple[str, ...] = ("accurate", "fast", "report")
DRAG_LAWS: tuple[str, ...] = ("component", "vector")


@dataclass(frozen=True)
class Parameter:
    """One parameter of a scenario: a key of its file and an option of the command line.

    Attributes
    ----------
    name : str
        The scenario key and the name a :class:`~paratrooper.errors.ParameterError` gives;
        the option is ``--`` and the name with dashes.
    default : object
        Its value in the report's jump; None is "not given".
    help : str
        What it is, for the option's help (the unit is added to a number's).
    kind : {"number", "whole", "choice", "table", "text", "settings"}
        A number or a whole number (checked against
        :data:`~paratrooper.validation.LIMITS`), one of `choices`, a table (an
        object, a file or an inline TOML table), the jump's name, or the
        ``[numerics]`` table.
    optional : bool
        Whether it may be absent (None; ``key = false`` in a scenario file).
    choices : tuple of str
        The values a choice takes, and its option offers.
    also : tuple of str
        Values a choice also takes in a file, which its option does not offer
        (``atmosphere = "table"``, beside an ``atmosphere_table``).
    word : (str, object) or None
        A word the option takes for a value, and the value it stands for
        (``("ground", inf)`` for the duration).
    above, below : str or None
        Parameters whose values bound this one, below (exclusive) and above:
        the exit is above the ground, a deploy altitude below the exit.
    tied : tuple of str
        Other parameters whose values bound this one by a rule of the jump
        (a deploy time before the end of the run): an error about this one
        is theirs when only they were given.
    own_check : bool
        The value is checked by the object it builds, whose rule owns its
        word (a canopy's ``fill_time = "auto"``), not by :func:`check`.
    option : bool
        Whether the command line has it as an option of every jump.
    count : int
        How many numbers it is: 1, or 2 for a point ``(x, z)``.
    composed : str or None
        Where a :class:`~paratrooper.scenario.jump.Jump` holds it among its
        composed objects (``"exit.altitude"``); None for a parameter read from
        several (``jump.flat['wind_x']``) or a field of the jump itself.
    """

    name: str
    default: Any
    help: str
    kind: str = "number"
    optional: bool = False
    choices: tuple[str, ...] = ()
    also: tuple[str, ...] = ()
    word: tuple[str, Any] | None = None
    above: str | None = None
    below: str | None = None
    tied: tuple[str, ...] = ()
    own_check: bool = False
    option: bool = True
    count: int = 1
    composed: str | None = None

    @property
    def unit(self) -> str:
        """The unit of a number: its range's in :data:`~paratrooper.validation.LIMITS`."""
        limit = LIMITS.get(self.name)
        return "-" if limit is None else limit.unit

    @property
    def flag(self) -> str:
        """The option's spelling, ``--deploy-time``."""
        return "--" + self.name.replace("_", "-")

    @property
    def bounded_by(self) -> tuple[str, ...]:
        """The parameters whose values bound this one (:attr:`below`, :attr:`above`, :attr:`tied`)."""
        return tuple(o for o in (self.below, self.above, *self.tied) if o is not None)

    @property
    def metavar(self) -> str:
        """The option's placeholder: the unit in capitals (``M_S``), with the word (``S|ground``)."""
        shown = self.unit.upper().replace("/", "_").replace("²", "2").replace("³", "3")
        return shown if self.word is None else f"{shown}|{self.word[0]}"

    def check(self, value: Any, values: dict[str, Any] | None = None) -> Any:
        """`value` checked by this parameter's rule; `values` are the other parameters, for the bounds they set.

        Raises
        ------
        ParameterError
            Naming this parameter, with its range.
        """
        if value is None and self.optional:
            return None
        if self.word is not None and isinstance(value, str) and value == self.word[0]:
            return self.word[1]  # the word itself, in a file too: a JSON summary cannot write inf, and says "ground"
        if self.word is not None:
            word = self.word[1]
            # numpy's infinity is the word's number too (np.float64("inf") was "not a finite number"); True is not 1
            same = is_real(value) if is_real(word) else type(value) is type(word)
            if same and value == word:
                return float(value) if is_real(value) else value
        if self.kind == "choice":
            allowed = (*self.choices, *self.also)
            if value not in allowed:
                raise ParameterError(self.name, f"must be one of {', '.join(allowed)}, got {shown(value)}")
            return value
        if self.count > 1:
            return check_point(self.name, value, self.unit)
        if self.kind == "whole":
            return check_whole(self.name, value)
        if self.kind != "number" or self.own_check:
            return value
        bounds: dict[str, Any] = {}
        if self.above is not None and values is not None:
            bounds["low"] = values[self.above]
        if self.below is not None and values is not None:
            bounds["high"] = values[self.below]
        try:
            return check_limited(self.name, value, self.unit, **bounds)
        except ParameterError as exc:
            if self.word is None:
                raise
            # the word's value too (the duration's inf: 'ground', or inf in a TOML file)
            rule, got = exc.message.rsplit(", got ", 1)
            word, stands = self.word
            raise ParameterError(self.name, f"{rule}, or {word!r} (in a TOML file also {stands}), got {got}") from None


def worded(values: dict[str, Any]) -> dict[str, Any]:
    """`values` (flat parameters) with each value a word stands for written as the word (the duration's inf as ``ground``).

    JSON has no infinity: a jump to the ground's duration was written ``null``, which no jump reads back.
    """
    out = dict(values)
    for name, value in values.items():
        parameter = PARAMETERS.get(name)
        word = None if parameter is None else parameter.word
        if word is not None and is_real(word[1]) and is_real(value) and value == word[1]:
            out[name] = word[0]
    return out


P = Parameter
#: The flat parameters of a jump, in the order of a scenario file, with their value in the report's jump.
PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in (
        P("altitude", 5000.0, "exit altitude", above="ground_elevation", composed="exit.altitude"),
        P("aircraft_speed", 50.0, "aircraft speed at exit", composed="exit.speed"),
        P(
            "heading",
            None,
            "the aircraft's true track: the direction of x on the map, and of the winds given along and across it",
            optional=True,
            option=False,
            composed="exit.heading",
        ),
        P(
            "exit_descent_rate",
            0.0,
            "the jumper's speed downward at exit (0 from a level aircraft, below 0 out of a climbing one)",
            composed="exit.descent_rate",
        ),
        P("mass", 80.0, "mass of jumper and equipment", composed="jumper.mass"),
        P("gravity", 9.81, "gravitational acceleration"),
        P(
            "gravity_model",
            "constant",
            "constant gravity (default) or falling as the inverse square of the distance from the Earth's centre",
            kind="choice",
            choices=GRAVITY_MODELS,
        ),
        P("drag_freefall", 0.2, "lumped free-fall drag coefficient c", optional=True),
        P("drag_open", 10.0, "lumped open-canopy drag coefficient c", optional=True),
        P("freefall_drag_area", None, "free-fall drag area Cd·S of the jumper", optional=True),
        P("canopy_diameter", None, "nominal canopy diameter", optional=True),
        P("canopy_cd", None, "canopy drag coefficient", optional=True),
        P(
            "glide_canopy",
            None,
            "a gliding canopy: a preset's name or a table",
            kind="table",
            optional=True,
            option=False,
        ),
        P("deploy_time", 60.0, "time after exit when the canopy is deployed", optional=True, tied=("duration",)),
        P(
            "deploy_altitude",
            None,
            "altitude at which the jumper pulls",
            optional=True,
            above="ground_elevation",
            below="altitude",
        ),
        P(
            "aad_altitude",
            None,
            "altitude at which the automatic activation device fires",
            optional=True,
            above="ground_elevation",
            below="altitude",
        ),
        P(
            "duration",
            90.0,
            "longest simulated time [s], or 'ground' to run until touchdown",
            word=("ground", math.inf),
        ),
        P("ground_elevation", 0.0, "altitude of the ground"),
        P(
            "atmosphere",
            "constant",
            "air density for drag areas: constant or the ICAO standard atmosphere",
            kind="choice",
            choices=ATMOSPHERES,
            also=(TabulatedAtmosphere.kind,),
            composed="air.kind",
        ),
        P("air_density", 1.225, "air density of the constant atmosphere"),
        P(
            "atmosphere_table",
            None,
            "the atmosphere as a table: columns altitude,temperature,pressure,density [m, K, Pa, kg/m³]",
            kind="table",
            optional=True,
        ),
        P(
            "fill_time",
            0.0,
            "canopy fill time [s]: 0 opens at once, 'auto' uses Knacke's estimate",
            word=("auto", "auto"),
            own_check=True,
            composed="canopy.fill_time",
        ),
        P(
            "added_mass",
            "auto",
            "the open canopy's added air mass [kg]: 'auto' (default) from its size, 0 to leave it out",
            word=("auto", "auto"),
            own_check=True,
            composed="canopy.added_mass",
        ),
        P(
            "drag_law",
            "component",
            "drag per axis (the report's) or along the velocity",
            kind="choice",
            choices=DRAG_LAWS,
        ),
        P(
            "wind_x",
            None,
            "wind toward +x, along the track (at the reference height of a profile)",
            optional=True,
        ),
        P("wind_z", None, "wind toward +z, right of the track (at the reference height of a profile)", optional=True),
        P(
            "wind_profile",
            "uniform",
            "wind with height: uniform (default), power law or log law",
            kind="choice",
            choices=WIND_PROFILES,
        ),
        P("wind_reference_height", 10.0, "height above the ground of the profile's reference wind (default 10)"),
        P("wind_exponent", 1.0 / 7.0, "exponent of the power-law profile (default 1/7)"),
        P("wind_roughness", 0.03, "roughness length of the log profile (default 0.03)"),
        P(
            "wind_table",
            None,
            "wind against altitude: columns altitude,wind_x,wind_z or altitude,speed,direction (with --heading)",
            kind="table",
            optional=True,
        ),
        P("wind_scale", 1.0, "factor on the whole wind, e.g. a forecast's speed error (default 1)"),
        P("wind_turn", 0.0, "veer of the whole wind, clockwise from above (default 0)"),
        P("name", "jump", "a label used in messages and outputs", kind="text", option=False),
        P("numerics", None, "the numerical settings", kind="settings", option=False),
    )
}
#: The numerical settings of a scenario's ``[numerics]`` table, each an option of every jump.
SETTINGS: dict[str, Parameter] = {
    p.name: p
    for p in (
        P(
            "fidelity",
            "accurate",
            "accurate (every output sample within 1 mm; simulate's default), fast (events and landing "
            "only; dispersion's default, and plan's for its samples) or report (the report's own grid)",
            kind="choice",
            choices=FIDELITIES,
        ),
        P("output_step", 1.0, "spacing of the output samples"),
        P("max_time", 300.0, "longest time one GEKKO solve may take"),
        P("max_iter", 250, "most solver iterations of one GEKKO solve", kind="whole"),
    )
}
#: The canopy flight's own parameters, beside its jump's (:class:`paratrooper.gekko.guide.Flight`),
#: and the guidance's target: ``guide``'s options for the opening and the target. The flight's air, wind, ground, mass
#: and gravity are the jump's (:data:`PARAMETERS`), its solver limits the settings' (:data:`SETTINGS`).
FLIGHT: dict[str, Parameter] = {
    p.name: p
    for p in (
        P("open_altitude", None, "height of the opening above the ground", option=False),
        P("start", (0.0, 0.0), "opening point in local metres (default 0 0)", count=2, option=False),
        P("open_heading", 0.0, "heading at opening from +x toward +z (default 0)", option=False),
        P("final_approach", 0.0, "straight final into the wind, the last seconds of the flight", option=False),
        P("target", None, "target on the ground, in local metres", count=2, option=False),
    )
}
del P

#: Alternative ways of giving the same thing: a layer (a scenario over the
#: report's jump, the options over the scenario) that sets a key of one
#: alternative clears what the layer below said for the other alternatives.
#: The ways of giving the jump's canopy: a lumped drag, a round canopy's size, a gliding canopy.
CANOPY_CHOICES: tuple[tuple[str, ...], ...] = (("drag_open",), ("canopy_diameter", "canopy_cd"), ("glide_canopy",))
ALTERNATIVES: tuple[tuple[tuple[str, ...], ...], ...] = (
    (("deploy_time",), ("deploy_altitude",)),
    (("drag_freefall",), ("freefall_drag_area",)),
    CANOPY_CHOICES,
    (("wind_x", "wind_z"), ("wind_table",)),
    (("atmosphere",), ("atmosphere_table",)),
)


#: The alternatives that also work together: a pull timer and a pull altitude are both triggers, the first
#: to fire deploying. A jump changed by keyword clears the other only where it is the report's default
#: (``Jump(deploy_altitude=1000)`` replaces the 60-s pull); one the user set stays (:class:`~paratrooper.Jump`).
COMBINED: frozenset[str] = frozenset({"deploy_time", "deploy_altitude"})


def cleared_by(keys: Any) -> dict[str, None]:
    """The parameters a layer giving `keys` clears: the other alternatives of each it gives (:data:`ALTERNATIVES`)."""
    keys = set(keys)
    cleared: dict[str, None] = {}
    for group in ALTERNATIVES:
        for chosen in group:
            if keys.intersection(chosen):
                for other in group:
                    if other is not chosen:
                        cleared.update(dict.fromkeys(k for k in other if k not in keys))
    return cleared


#: Keys of a load's table besides its ``[[groups]]`` (the fields of :class:`~paratrooper.planning.load.Load`
#: a file may give); in a scenario, only beside its ``[[groups]]``.
LOAD_KEYS: tuple[str, ...] = ("separation", "exit_interval")
#: A scenario's tables that are not the jump's parameters, and who reads each.
SECTIONS: dict[str, str] = {
    "uncertainty": "the dispersion's distributions (paratrooper.planning.uncertainty.from_table)",
    "weather": "the weather file (paratrooper.scenario.file.scenario_weather), laid over the jump by the command line",
    "groups": "a load's groups (paratrooper.planning.load.load_from_table)",
    "separation": "a load's separation (paratrooper.planning.load.load_from_table)",
    "exit_interval": "a load's least time between exits (paratrooper.planning.load.load_from_table)",
}
#: The parameters that may be absent (None); a scenario writes ``key = false`` for that.
OPTIONAL: tuple[str, ...] = tuple(name for name, p in PARAMETERS.items() if p.optional)
#: The order of the checks: the parameters whose bounds come from others after those others.
_ORDER = (
    *(p for p in PARAMETERS.values() if not (p.above or p.below)),
    *(p for p in PARAMETERS.values() if p.above or p.below),
)


def defaults() -> dict[str, Any]:
    """The flat parameters of the report's jump, in the order of :data:`PARAMETERS` (None: not given)."""
    return {name: p.default for name, p in PARAMETERS.items()}


def check(values: dict[str, Any]) -> None:
    """Check every flat parameter of `values` in place, by its rule (:meth:`Parameter.check`).

    The parameters that bound others (the ground, the exit) are checked
    first, so that an error names the parameter given with its full range
    (``altitude: must be a finite number > ground``).
    """
    for p in _ORDER:
        values[p.name] = p.check(values[p.name], values)


#: The scenario keys that hold a CSV file's name (read beside the scenario) or a ``[KEY]`` table of these arrays
#: (the table's fields: an atmosphere table's arrays are plural, where its CSV's columns are not).
FILE_TABLES: dict[str, str] = {
    "wind_table": "altitude, wind_x, wind_z",
    "atmosphere_table": "altitudes, temperatures, pressures, densities",
}


def from_toml(table: dict[str, Any]) -> dict[str, Any]:
    """A scenario's keys with TOML's ``false`` for an absent optional parameter read as None.

    Raises
    ------
    ParameterError
        Naming a key of :data:`FILE_TABLES` that holds a number, a boolean,
        an array or a date: neither a file name nor a table.
    """
    import datetime as dt

    from paratrooper.validation import shown

    for key, columns in FILE_TABLES.items():
        value = table.get(key)
        # the class the jump wants ("must be a WindTable, got 5") is no word of a scenario's
        if value is not False and isinstance(value, (bool, int, float, list, dt.date, dt.time)):
            raise ParameterError(
                key,
                f"must be a CSV file name (beside the scenario) or a [{key}] table of {columns} arrays, "
                f"got {shown(value)}",
            )
    return {k: None if v is False and k in OPTIONAL else v for k, v in table.items()}


def to_toml(data: dict[str, Any]) -> dict[str, Any]:
    """Flat parameters as a scenario's keys (TOML has no null).

    An absent parameter is left out, or written ``false`` where the report's
    jump gives it (a scenario is laid over that jump); tables go last, as
    TOML asks, without their absent entries.
    """
    top: dict[str, Any] = {}
    tables: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, dict):
            tables[key] = {k: v for k, v in value.items() if v is not None}
        elif value is not None:
            top[key] = value
        elif PARAMETERS[key].default is not None:
            top[key] = False
    return {**top, **tables}
