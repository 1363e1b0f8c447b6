"""A jump: an immutable, validated composition of small physical value objects.

A :class:`Jump` is made of its exit (:class:`Exit`), the jumper and their
free-fall drag (:class:`~paratrooper.physics.drag.Jumper`), the canopy
(:mod:`paratrooper.physics.canopy`), the deployment triggers
(:mod:`paratrooper.physics.triggers`), the atmosphere
(:mod:`paratrooper.physics.atmosphere`), the wind
(:mod:`paratrooper.physics.wind`), gravity, the ground, the duration and the
numerical settings. Each object validates itself; the jump checks how they
fit together.

A jump can also be given by its flat parameters, the keys of a scenario
file and the names of the command-line options (``altitude``, ``mass``,
``drag_freefall``, ``canopy_diameter``, ``deploy_time``, ``wind_x``, ...;
:data:`FLAT_PARAMETERS`). ``Jump(mass=90.0)``, :meth:`Jump.from_dict` and
:func:`dataclasses.replace` accept them; they are checked by the rules of
the scenario schema (:mod:`paratrooper.scenario.schema`), and read back from
the objects as one view (:attr:`Jump.flat`). A flat name read as an
attribute (``jump.mass``) still works, with a
:class:`~paratrooper.errors.FlatParameterWarning` naming the composed
attribute to read (``jump.jumper.mass``). All quantities are SI. A variant of a jump is made with
:func:`dataclasses.replace`, which validates the new values again.
"""

from __future__ import annotations

import contextvars
import dataclasses
import functools
import math
import types
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, TypeVar

from paratrooper.errors import FlatParameterWarning, ParameterError
from paratrooper.lazy import CachedState
from paratrooper.physics.atmosphere import (
    ATMOSPHERES,
    ISA_HIGH,
    Atmosphere,
    ConstantAtmosphere,
    StandardAtmosphere,
    TabulatedAtmosphere,
)
from paratrooper.physics.canopy import Canopy, LumpedCanopy, RoundCanopy
from paratrooper.physics.drag import DragArea, Jumper, LumpedDrag, steady_speed
from paratrooper.physics.glide import GlideCanopy
from paratrooper.physics.gravity import GRAVITY_MODELS
from paratrooper.physics.state import State
from paratrooper.physics.triggers import Trigger, normalize_triggers
from paratrooper.physics.wind import (
    LogProfile,
    PowerProfile,
    UniformWind,
    VeeredWind,
    Wind,
    WindTable,
    check_profile_heights,
)
from paratrooper.scenario import schema
from paratrooper.scenario.schema import DRAG_LAWS, FIDELITIES, PARAMETERS, SETTINGS
from paratrooper.validation import (
    LIMITS,
    check_heading,
    check_kind,
    check_number,
    check_run_length,
    file_text,
    is_real,
    known_names,
    shown,
)

__all__ = [
    "ATMOSPHERES",
    "DRAG_LAWS",
    "FIDELITIES",
    "FLAT_ATTRIBUTES",
    "FLAT_PARAMETERS",
    "GRAVITY_MODELS",
    "REPORT_JUMP",
    "Exit",
    "Fidelity",
    "Jump",
    "Numerics",
    "inert_parameters",
    "jump_inputs",
    "output_step_unused",
]

Fidelity = Literal["accurate", "fast", "report"]
T = TypeVar("T")


@dataclass(frozen=True)
class Numerics:
    """Numerical settings of a simulation.

    Parameters
    ----------
    fidelity : {"accurate", "fast", "report"}
        ``"accurate"`` (default) uses a grid refined after each event and
        6 collocation nodes per element, and agrees with the closed form to
        better than 1 mm and 1 mm/s. ``"fast"`` is for when only the events
        and the landing matter (a dispersion): the same nodes, elements up
        to 20 s in a uniform wind, each phase in one solve (a free fall in
        120-s pieces), and output samples only at the grid points; its
        landings agree with ``"accurate"`` to 0.35 mm in uniform winds,
        profiles and soundings (under short tables of strong shear ``"fast"``
        was within 2.2 mm of scipy and ``"accurate"`` up to 1.2 cm;
        measured, see the Validation page of the documentation). ``"report"`` reproduces the 2021
        report's discretisation (one uniform grid, the drag array stepping
        inside an interval, 2 nodes) and therefore its printed numbers.
    output_step : float
        Spacing of the output samples [s]. The deploy instant and the end
        are always output as well. ``"fast"`` keeps its grid's samples and
        takes none (:attr:`uses_output_step`): another than the default is
        refused there.
    max_time : float
        Longest time one GEKKO solve may take [s] (APMonitor's ``MAX_TIME``);
        a solve that takes longer fails. A jump is a few solves of under a
        second to a few seconds each.
    max_iter : int
        Most solver iterations of one solve (APMonitor's ``MAX_ITER``, whose
        default 250 this keeps).

    Raises
    ------
    ParameterError
        Naming the field: a value outside its range, or an `output_step`
        other than the default under a fidelity that takes none
        (:func:`output_step_unused`).

    Notes
    -----
    The allowed ranges are in :data:`paratrooper.validation.LIMITS`.
    """

    fidelity: Fidelity = "accurate"
    output_step: float = 1.0
    max_time: float = 300.0
    max_iter: int = 250

    def __post_init__(self) -> None:
        for name, setting in SETTINGS.items():
            object.__setattr__(self, name, setting.check(getattr(self, name)))
        # the library's rule of a keyword that changes nothing, as the command line refuses --output-step under
        # fast: Numerics("fast", output_step=0.5) ran on fast's own samples without a word. The default is no
        # choice (a dataclass cannot tell it from one given), so a jump's to_dict() reads back
        if not self.uses_output_step and self.output_step != SETTINGS["output_step"].default:
            raise ParameterError("output_step", output_step_unused(self.fidelity, UNUSED_INSTEAD))

    @property
    def uses_output_step(self) -> bool:
        """Whether the run outputs a sample every `output_step`: every fidelity but ``fast``, whose samples are its grid's."""
        return self.fidelity not in OWN_SAMPLES

    def at(self, fidelity: Fidelity) -> Numerics:
        """These numerics at `fidelity`, the output step back at its default if that fidelity takes none.

        Parameters
        ----------
        fidelity : {"accurate", "fast", "report"}
            The fidelity of the copy.

        Returns
        -------
        Numerics
            A copy with `fidelity`; its `max_time` and `max_iter` are these.

        Notes
        -----
        For a run that chooses the fidelity itself (a dispersion's samples
        at ``fast``): the jump's own output step is then no choice of the
        user's about that run, and :class:`Numerics` would refuse it there.
        """
        step = SETTINGS["output_step"].default if fidelity in OWN_SAMPLES else self.output_step
        return dataclasses.replace(self, fidelity=fidelity, output_step=step)


#: The fidelities whose output samples are their grid's own, so that an output step changes nothing there.
OWN_SAMPLES: tuple[str, ...] = ("fast",)


#: How the library's refusal of an unused output step (:func:`output_step_unused`) asks for the fidelity that uses it.
UNUSED_INSTEAD = "the fidelity 'accurate'"


def output_step_unused(fidelity: str, instead: str) -> str:
    """The message refusing an output step under `fidelity`, which keeps samples of its own (:data:`OWN_SAMPLES`).

    The one wording of the rule, for the library (:class:`Numerics`) and the
    command line (``--output-step``).

    Parameters
    ----------
    fidelity : str
        The fidelity that takes no output step (``"fast"``).
    instead : str
        How to ask for the fidelity that does: ``"the fidelity 'accurate'"``,
        or the option ``"--fidelity accurate"``.

    Returns
    -------
    str
        The message, without the parameter's name.
    """
    return (
        f"spaces the output samples, and the {fidelity!r} fidelity keeps its own (its grid's): it changes nothing "
        f"in this run; give {instead} for samples at every output step"
    )


@dataclass(frozen=True)
class Exit:
    """Where and how the jumper leaves the aircraft.

    Parameters
    ----------
    altitude : float
        Exit altitude above sea level [m] (above the jump's ground).
    speed : float
        Horizontal speed of the aircraft along its track, and so of the
        jumper at exit [m/s], at least 0.
    descent_rate : float
        The jumper's speed downward at exit [m/s]: 0 from a level aircraft
        (the default); a jump replayed from a log that begins in free fall
        starts with the fall of its first fix; below 0 out of a climbing
        aircraft. From −50 to 200.
    heading : float or None
        The aircraft's true track [degrees, 0 to 360]: where the jump's x
        axis points on the map, and so the frame of winds given along and
        across it (a scenario's ``heading``); None where the jump is not
        placed. The motion does not depend on it: a scenario written from
        the jump keeps it, so that its winds are not read along another track.

    Raises
    ------
    ParameterError
        ``"altitude"``, ``"aircraft_speed"``, ``"exit_descent_rate"`` or ``"heading"``.
    """

    altitude: float = 5000.0
    speed: float = 50.0
    descent_rate: float = 0.0
    heading: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "altitude", PARAMETERS["altitude"].check(self.altitude))
        object.__setattr__(self, "speed", PARAMETERS["aircraft_speed"].check(self.speed))
        object.__setattr__(self, "descent_rate", PARAMETERS["exit_descent_rate"].check(self.descent_rate))
        if self.heading is not None:
            object.__setattr__(self, "heading", check_heading("heading", self.heading))

    def state(self, t: float = 0.0) -> State:
        """The jumper's state at exit, at time `t` [s]: at the origin, along the track, falling at the descent rate."""
        t = check_number("t", t, "s")  # "a" and NaN were a state's time
        return State(t=t, x=0.0, y=self.altitude, vx=self.speed, vy=0.0 - self.descent_rate)  # +0.0 when level


#: The flat parameters of a jump, in the order of a scenario file, with their
#: value in the report's jump (:data:`paratrooper.scenario.schema.PARAMETERS`). ``None`` is "not given".
FLAT_PARAMETERS: dict[str, Any] = schema.defaults()
#: Flat parameters that may be absent (``None``); a scenario writes ``key = false`` for that.
OPTIONAL_PARAMETERS: tuple[str, ...] = schema.OPTIONAL
#: The fields of :class:`Jump` (its composed values).
_FIELDS = (
    "exit",
    "jumper",
    "canopy",
    "triggers",
    "air",
    "wind",
    "gravity",
    "ground_elevation",
    "duration",
    "drag_law",
    "name",
    "numerics",
    "gravity_model",
)
_SHARED = ("gravity", "ground_elevation", "duration", "drag_law", "name", "numerics", "gravity_model")
#: The flat parameters that are not fields of a jump, read as attributes for
#: compatibility only (``jump.mass``, with a :class:`~paratrooper.errors.FlatParameterWarning`).
FLAT_ATTRIBUTES: frozenset[str] = frozenset(name for name in FLAT_PARAMETERS if name not in _FIELDS)


def _instead(name: str) -> str:
    """What to read in place of the flat attribute `name`: the composed one, or the flat view."""
    composed = PARAMETERS[name].composed
    return f"jump.{composed}" if composed is not None else f"jump.flat[{name!r}]"


def _check_flat(d: dict[str, Any], given: Any = ()) -> None:
    """The checks of the flat parameters, with the messages a user of files and options sees.

    Each parameter is checked by its rule in the schema
    (:func:`paratrooper.scenario.schema.check`), so that an error names the
    flat parameter with its full range (``altitude: must be > ground``); then
    the rules that tie parameters together.
    """
    _check_atmosphere_table(d)
    schema.check(d)
    if (d["drag_freefall"] is None) == (d["freefall_drag_area"] is None):
        raise ParameterError(
            "drag_freefall", "give exactly one of drag_freefall (lumped c [kg/m]) and freefall_drag_area [m²]"
        )
    sized = (d["canopy_diameter"] is not None, d["canopy_cd"] is not None)
    if sized[0] != sized[1]:
        missing = "canopy_cd" if sized[0] else "canopy_diameter"
        raise ParameterError(missing, "canopy_diameter and canopy_cd go together: give both")
    if d["glide_canopy"] is not None:
        _check_glide(d, sized[0], "fill_time" in given)
    elif (d["drag_open"] is None) == (not sized[0]):
        raise ParameterError(
            "drag_open",
            "give exactly one of drag_open (lumped c [kg/m]), canopy_diameter with canopy_cd, and glide_canopy",
        )
    check_profile_heights(d["wind_reference_height"], d["wind_roughness"])
    table = d["wind_table"]
    if isinstance(table, dict):
        table = d["wind_table"] = _from_table(WindTable, "wind_table", table)
    if table is not None:
        if not isinstance(table, WindTable):
            raise ParameterError("wind_table", f"must be a WindTable, got {table!r}")
        if d["wind_x"] is not None or d["wind_z"] is not None or d["wind_profile"] != "uniform":
            raise ParameterError(
                "wind_table", "give either a wind table or wind_x/wind_z (uniform or a profile), not both"
            )


def _value_fields(cls: Any) -> list[dataclasses.Field[Any]]:
    """The fields of a table's class that are its value: a scenario's keys, what its dict holds.

    A field outside the value (a table's ``origin``, where its file was read:
    ``compare=False``) is neither: written out it made every scenario name a
    path of the machine that wrote it.
    """
    return [f for f in dataclasses.fields(cls) if f.init and f.compare]


def _table_values(table: Any) -> dict[str, Any]:
    """A wind or atmosphere table as the plain values of its :func:`_value_fields`."""
    return {f.name: getattr(table, f.name) for f in _value_fields(table)}


def _from_table(cls: type[T], name: str, table: dict[str, Any]) -> T:
    """An object from a scenario's inline table `name` (``[wind_table]``), its keys its fields.

    Raises
    ------
    ParameterError
        Naming the table, for a key it does not take or one it needs.
    """
    fields = _value_fields(cls)
    known = [f.name for f in fields]
    unknown = sorted(set(table) - set(known))
    if unknown:
        key = unknown[0]
        if name == "wind_table" and key in ("speed", "direction"):
            # a sounding's layout, which only a file gives: its heading turns it when it is read
            raise ParameterError(
                name,
                f"has no key {key!r}: an inline table gives components ({', '.join(known)}); "
                'a speed,direction table is a file (wind_table = "FILE.csv")',
            )
        raise ParameterError(name, f"has no key {key!r}; {known_names(key, known)}")
    needed = [f.name for f in fields if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
    missing = [key for key in needed if key not in table]
    if missing:
        raise ParameterError(name, f"needs {', '.join(missing)}")
    return cls(**table)


def _check_atmosphere_table(d: dict[str, Any]) -> None:
    """An atmosphere table (a :class:`TabulatedAtmosphere` or its fields) makes the atmosphere ``table``."""
    table = d["atmosphere_table"]
    if d["atmosphere"] is None:  # cleared by a layer that gives a table (paratrooper.scenario.schema.ALTERNATIVES)
        d["atmosphere"] = "constant"
    if isinstance(table, dict):
        table = d["atmosphere_table"] = _from_table(TabulatedAtmosphere, "atmosphere_table", table)
    if table is not None and not isinstance(table, TabulatedAtmosphere):
        raise ParameterError("atmosphere_table", f"must be a TabulatedAtmosphere, got {table!r}")
    if table is not None and d["atmosphere"] not in ("constant", TabulatedAtmosphere.kind):
        raise ParameterError("atmosphere_table", f"give either a table or atmosphere {d['atmosphere']!r}, not both")
    if table is None and d["atmosphere"] == TabulatedAtmosphere.kind:
        raise ParameterError("atmosphere", "'table' needs an atmosphere_table")
    if table is not None:
        d["atmosphere"] = TabulatedAtmosphere.kind


def check_no_added_mass(name: str, value: Any) -> None:
    """Refuse an added mass given for a gliding canopy (``'auto'`` and 0 are none), naming `name`.

    A gliding canopy's airspeed and glide ratio are measured with the air it
    carries, so it takes none; one given was dropped without a word.
    """
    if value not in ("auto", 0.0) or isinstance(value, bool):
        raise ParameterError(name, f"a gliding canopy takes none (its polar is measured with it): got {value!r}")


def _check_glide(d: dict[str, Any], sized: bool, fill_given: bool = False) -> None:
    """A gliding canopy (a preset's name, a table or a :class:`GlideCanopy`) in place of the round one.

    `fill_given`: the flat ``fill_time`` was given by keyword, and replaces the canopy's whatever it is.
    """
    if d["drag_open"] is not None or sized:
        raise ParameterError(
            "glide_canopy", "give either a gliding canopy or drag_open / canopy_diameter with canopy_cd, not both"
        )
    check_no_added_mass("added_mass", d["added_mass"])
    try:
        d["glide_canopy"] = GlideCanopy.from_value(d["glide_canopy"])
    except ParameterError as exc:
        name = exc.parameter if exc.parameter.startswith("glide_canopy") else f"glide_canopy.{exc.parameter}"
        raise exc.renamed(name) from None
    # the gliding canopy holds its own fill time; a flat one other than the default 0 replaces it, and one
    # given by keyword does even if 0 (opening at once: Jump(glide_canopy="mc6", fill_time=0) kept mc6's 3 s)
    if d["fill_time"] != 0.0 or fill_given:
        d["glide_canopy"] = d["glide_canopy"].with_(fill_time=d["fill_time"])


def _from_flat(d: dict[str, Any]) -> dict[str, Any]:
    """The composed values of a jump from its flat parameters (checked by :func:`_check_flat`)."""
    if d["freefall_drag_area"] is not None:
        free: LumpedDrag | DragArea = DragArea(d["freefall_drag_area"], parameter="freefall_drag_area")
    else:
        free = LumpedDrag(d["drag_freefall"], parameter="drag_freefall")
    canopy: Canopy
    if d["glide_canopy"] is not None:
        canopy = d["glide_canopy"]
    elif d["canopy_diameter"] is not None:
        canopy = RoundCanopy(d["canopy_diameter"], d["canopy_cd"], d["fill_time"], d["added_mass"])
    else:
        canopy = LumpedCanopy(d["drag_open"], d["fill_time"], d["added_mass"])
    air: Atmosphere = StandardAtmosphere() if d["atmosphere"] == "isa" else ConstantAtmosphere(d["air_density"])
    if d["atmosphere_table"] is not None:
        air = d["atmosphere_table"]
    x, z = d["wind_x"] or 0.0, d["wind_z"] or 0.0
    shape = {"reference_height": d["wind_reference_height"], "roughness": d["wind_roughness"]}
    wind: Wind
    if d["wind_table"] is not None:
        wind = d["wind_table"]
    elif d["wind_profile"] == "power":
        wind = PowerProfile(x, z, **shape, exponent=d["wind_exponent"])
    elif d["wind_profile"] == "log":
        wind = LogProfile(x, z, **shape)
    else:
        wind = UniformWind(x, z)
    if d["wind_scale"] != 1.0 or d["wind_turn"] != 0.0:
        wind = VeeredWind(wind, d["wind_scale"], d["wind_turn"])
        if d["wind_table"] is not None:
            try:  # the scaled table held to a table's rules when the jump is made, named as the jump's parameter
                wind.effective  # noqa: B018
            except ParameterError as exc:
                raise exc.renamed(
                    {"scale": "wind_scale", "turn": "wind_turn"}.get(exc.parameter, exc.parameter)
                ) from None
    triggers = normalize_triggers({k: d[k] for k in ("deploy_time", "deploy_altitude", "aad_altitude")})
    return {
        "exit": Exit(d["altitude"], d["aircraft_speed"], d["exit_descent_rate"], d["heading"]),
        "jumper": Jumper(d["mass"], free),
        "canopy": canopy,
        "triggers": triggers,
        "air": air,
        "wind": wind,
        **{k: d[k] for k in _SHARED},
    }


#: Why a wind refuses the report's drag law (a jump's, and a dispersion's that varies a wind).
WIND_NEEDS_VECTOR = (
    "wind needs the 'vector' law (drag along the velocity relative to the air); "
    "the report's 'component' law depends on the axes, so it has no relative-wind form"
)
#: The parameters that shape each wind profile, besides its name.
WIND_SHAPES: dict[str, tuple[str, ...]] = {
    "power": ("wind_exponent", "wind_reference_height"),
    "log": ("wind_roughness", "wind_reference_height"),
}
#: The parameters inert without a wind, that a drawn wind makes active (:func:`inert_parameters`).
WIND_ACTED_ON: tuple[str, ...] = (
    "wind_scale",
    "wind_turn",
    "wind_profile",
    "wind_exponent",
    "wind_roughness",
    "wind_reference_height",
)


def inert_beside(flat: Mapping[str, Any], drawn: Any = ()) -> dict[str, str]:
    """:func:`inert_parameters` of `flat`, less those a wind drawn for each sample (`drawn` holds the names drawn) makes act."""
    inert = inert_parameters(flat)
    if set(drawn) & {"wind_x", "wind_z", "wind_speed", "member"}:  # each sample has a wind of its own
        inert = {k: v for k, v in inert.items() if k not in WIND_ACTED_ON}
    return inert


def varies_nothing(name: str, reason: str) -> str:
    """The message of a parameter varied that changes nothing in the jump (:func:`inert_beside`)."""
    return f"varies {name}, which {reason}: it changes nothing in this jump"


def changes_nothing(reason: str) -> str:
    """The message of a parameter given that changes nothing in the jump (:func:`inert_parameters`)."""
    return f"{reason}: it changes nothing in this jump"


#: Set while :meth:`Jump.from_dict` reads a whole layout, whose keys are all given (:func:`_refuse_inert`).
_LAYOUT: contextvars.ContextVar[bool] = contextvars.ContextVar("paratrooper_jump_layout", default=False)


def _refuse_inert(flat: Mapping[str, Any], lower: Mapping[str, Any], data: Mapping[str, Any]) -> None:
    """Refuse a flat keyword given that changes nothing in the jump of `data` (the command line's rule).

    ``Jump(wind_x=3, wind_exponent=0.3)`` kept a uniform wind and dropped the
    exponent without a word, where the command line refuses it. A value the
    jump had already (`lower`) or the report's default is no choice: a
    jump's own :meth:`Jump.to_dict` gives every key back.
    """
    inert = inert_parameters(data)
    for name, value in flat.items():
        if name in inert and value is not None and value != lower.get(name) and value != PARAMETERS[name].default:
            raise ParameterError(name, changes_nothing(inert[name]))


def inert_parameters(flat: Mapping[str, Any]) -> dict[str, str]:
    """The parameters that change nothing in the jump of `flat` (:attr:`Jump.flat`), each with what it applies to.

    A profile's shape under another profile, a scale or veer of a wind
    that is not there, and a constant density under another atmosphere or
    beside lumped drag coefficients: given or varied, they leave every number as it was, which a user who
    gave them did not mean.
    """
    profile = flat["wind_profile"]
    inert = {}
    if profile != "power":
        inert["wind_exponent"] = "applies to the power-law wind profile (wind_profile power)"
    if profile != "log":
        inert["wind_roughness"] = "applies to the log-law wind profile (wind_profile log)"
    if profile == "uniform":
        inert["wind_reference_height"] = "applies to a power- or log-law wind profile"
    if flat["wind_table"] is None and not (flat["wind_x"] or flat["wind_z"]):
        for name in ("wind_scale", "wind_turn"):
            inert[name] = "acts on the wind, and the jump has none"
        if profile != "uniform":  # a profile shapes a wind with height: of no wind, none
            for name in ("wind_profile", *WIND_SHAPES[profile]):
                inert[name] = "shapes the wind with height, and the jump has none"
    if flat["atmosphere"] != "constant":
        inert["air_density"] = f"is the constant atmosphere's, and the jump's is {flat['atmosphere']!r}"
    elif flat["drag_freefall"] is not None and flat["drag_open"] is not None:
        # lumped coefficients c = ½ρC_D·S hold their density already, and a lumped canopy has no added mass
        inert["air_density"] = (
            "applies to drag given as areas (freefall_drag_area, canopy_diameter), and the jump's lumped "
            "coefficients already include the air density"
        )
    return inert


def _flat_wind(wind: Wind) -> dict[str, Any]:
    """The ``wind_*`` parameters of a wind (defaults for those that do not apply)."""
    out = {k: FLAT_PARAMETERS[k] for k in FLAT_PARAMETERS if k.startswith("wind_")}
    if isinstance(wind, VeeredWind):
        out.update(wind_scale=wind.scale, wind_turn=wind.turn)
        wind = wind.wind
    if isinstance(wind, WindTable):
        out["wind_table"] = wind
        return out
    if isinstance(wind, (UniformWind, PowerProfile, LogProfile)):
        if wind.x != 0.0 or wind.z != 0.0:
            out.update(wind_x=wind.x, wind_z=wind.z)
    if isinstance(wind, (PowerProfile, LogProfile)):
        out.update(
            wind_profile=wind.profile, wind_reference_height=wind.reference_height, wind_roughness=wind.roughness
        )
    if isinstance(wind, PowerProfile):
        out["wind_exponent"] = wind.exponent
    return out


#: Why an atmosphere is refused over lumped drag coefficients (:meth:`Jump.__post_init__`); a load's plan
#: knows it of its base jump, whose free fall no group flies (:mod:`paratrooper.cli.plan`).
AREAS_ONLY = (
    "applies to drag given as areas (freefall_drag_area, canopy_diameter); lumped coefficients already include the "
    "air density"
)


def _keep_frame(lower: dict[str, Any], flat: dict[str, Any]) -> None:
    """Refuse a new `heading` over a jump whose winds are along and across another, unless new winds come with it.

    ``load_jump(path, heading=200)`` and ``jump.with_(heading=200)`` said the
    jump was on track 200 while its winds stayed along the file's 30°, and a
    plan flew them 170° off (:func:`paratrooper.angles.check_frame`).
    """
    if "heading" not in flat or lower["heading"] is None:
        return
    new, own = flat["heading"], lower["heading"]
    # what of the old winds stays: a component given no new value (wind_x alone left wind_z on the old track)
    # beside no new table, or a table when no wind is given at all
    kept = [k for k in ("wind_x", "wind_z") if lower[k] and flat.get(k) is None and flat.get("wind_table") is None]
    table = lower["wind_table"]
    if table is not None and not table.is_calm and not {"wind_table", "wind_x", "wind_z"} & set(flat):
        kept.append("wind_table")
    if not kept:
        return
    if new is None:  # heading=None kept the winds and dropped their track: any plan then turned them
        raise ParameterError(
            "heading",
            f"would leave the jump's winds ({', '.join(kept)}), along and across its heading {own:g}°, without their "
            "track: give new winds with it, or keep the heading",
        )
    if is_real(new):
        from paratrooper.angles import check_frame

        check_frame(float(new), own, "the jump's winds")


def check_jump_keys(keys: Iterable[str], tables: Iterable[str] = ()) -> None:
    """Refuse a key that is no jump parameter (:meth:`Jump.from_dict`'s layout), the closest ones named.

    `tables` are the other keys of the file the keys come from (a scenario's
    ``[uncertainty]``, ``[weather]``, ``heading``): named among the closest,
    ``[unceratinty]`` was met with "did you mean duration?".

    Raises
    ------
    ParameterError
        Naming the key: a numerical setting given beside the parameters, not
        under ``numerics``, is said to be one.
    """
    known = set(FLAT_PARAMETERS)
    nknown = {f.name for f in dataclasses.fields(Numerics)}
    others = set(tables)
    for key in keys:
        if key in known or key in others:
            continue
        if key in nknown:  # a setting's name is known, one level down: "known: ..." did not say where
            raise ParameterError(key, "is a numerical setting: give it under numerics ([numerics] in a scenario)")
        raise ParameterError(key, f"is not a jump parameter; {known_names(key, (known - {'numerics'}) | others)}")


@dataclass(frozen=True, init=False)
class Jump(CachedState):
    """One paratrooper jump, from the exit to the ground.

    Altitudes are on one vertical axis ``y`` (above sea level); the ground is
    at `ground_elevation` on it.

    Parameters
    ----------
    exit : Exit
        Exit altitude [m], aircraft speed [m/s] and the jumper's descent rate at exit [m/s].
    jumper : Jumper
        Mass [kg] and free-fall drag (a lumped coefficient [kg/m] or a drag area [m²]).
    canopy : RoundCanopy, LumpedCanopy or GlideCanopy
        The canopy: its open drag, fill time and inflation law; a gliding
        canopy (:class:`~paratrooper.physics.glide.GlideCanopy`) also its
        lift and the heading programme the jumper flies under it.
    triggers : Trigger, or a sequence or mapping of triggers
        What deploys the canopy (:func:`paratrooper.physics.triggers.normalize_triggers`);
        the first trigger to fire deploys. At least one.
    air : ConstantAtmosphere, StandardAtmosphere or TabulatedAtmosphere
        The air density for drag given as areas.
    wind : Wind
        The wind (:mod:`paratrooper.physics.wind`); calm by default.
    gravity : float
        Gravitational acceleration [m/s²].
    ground_elevation : float
        Altitude of the ground [m], from -5000 to 20000.
    duration : float
        Longest simulated time after exit [s]; ``math.inf`` runs until
        touchdown. The run ends at touchdown or `duration`, whichever is first.
    drag_law : {"component", "vector"}
        ``"component"``: the report's drag on each axis, ``c·v_i·|v_i|``;
        ``"vector"``: drag along the velocity relative to the air, ``c·|u|·u_i``.
    name : str
        A label used in messages and outputs.
    numerics : Numerics
        Numerical settings.
    gravity_model : {"constant", "inverse-square"}
        ``"constant"``: `gravity` at every altitude; ``"inverse-square"``:
        ``gravity·(r₀/(r₀ + y))²`` with the ICAO Earth radius
        ``r₀ = 6 356 766 m`` (:func:`paratrooper.physics.gravity.gravity_at`),
        for jumps from high altitude.
    origin : str, optional
        The scenario file the jump was read from (set by
        :func:`~paratrooper.scenario.file.load_jump`): no output of the jump
        is written over it. No part of the jump's value (equality, hash,
        :meth:`to_dict`); kept by :meth:`with_`.
    **flat
        Flat parameters (:data:`FLAT_PARAMETERS`: ``altitude``,
        ``aircraft_speed``, ``mass``, ``drag_freefall``, ``drag_open``,
        ``freefall_drag_area``, ``canopy_diameter``, ``canopy_cd``,
        ``deploy_time``, ``deploy_altitude``, ``aad_altitude``,
        ``glide_canopy``, ``atmosphere``, ``air_density``, ``atmosphere_table``, ``fill_time``, ``added_mass``, ``wind_x``,
        ``wind_z``, ``wind_profile``, ``wind_reference_height``,
        ``wind_exponent``, ``wind_roughness``, ``wind_table``, ``wind_scale``,
        ``wind_turn``). They are laid over the flat parameters of the objects
        given (or of the defaults), and the objects are made again from the
        result, so ``dataclasses.replace(jump, wind_x=3.0)`` changes one
        parameter and checks the jump again. They read back from
        :attr:`flat`; one that does not apply to the objects (the exponent of a
        uniform wind, the constant density under the standard atmosphere)
        reads as its default.

    Raises
    ------
    ParameterError
        Naming the parameter (as a scenario file and the command line call
        it) and what is allowed.

    Notes
    -----
    The defaults are the report's jump (:data:`REPORT_JUMP`). The lumped
    coefficient folds air density, drag coefficient and area into one number:
    ``c = ½·ρ·C_D·S``. The report's text quotes 0.56 for the canopy: that is
    a canopy drag coefficient ``C_D``, not ``c``; its code uses ``c = 10``
    kg/m, which is what the default :class:`LumpedCanopy` uses.
    """

    exit: Exit
    jumper: Jumper
    canopy: Canopy
    triggers: tuple[Trigger, ...]
    air: Atmosphere
    wind: Wind
    gravity: float
    ground_elevation: float
    duration: float
    drag_law: str
    name: str
    numerics: Numerics = field(default_factory=Numerics)
    gravity_model: str = "constant"
    #: The scenario file the jump was read from, as an absolute path when it was read
    #: (:func:`paratrooper.scenario.file.load_jump`), or None: no output of the jump is written over it
    #: (:func:`jump_inputs`). No part of the jump's value: kept by ``with_``, left out of equality and to_dict.
    origin: str | None = field(default=None, compare=False, repr=False)

    def __init__(
        self,
        exit: Exit | None = None,
        jumper: Jumper | None = None,
        canopy: Canopy | None = None,
        triggers: Any = None,
        air: Atmosphere | None = None,
        wind: Wind | None = None,
        gravity: float = 9.81,
        ground_elevation: float = 0.0,
        duration: float = 90.0,
        drag_law: str = "component",
        name: str = "jump",
        numerics: Numerics | None = None,
        gravity_model: str = "constant",
        origin: str | None = None,
        **flat: Any,
    ) -> None:
        unknown = sorted(set(flat) - set(FLAT_PARAMETERS))
        if unknown:
            raise TypeError(f"Jump() got an unexpected keyword argument {unknown[0]!r}")
        values: dict[str, Any] = {
            "exit": Exit() if exit is None else exit,
            "jumper": Jumper() if jumper is None else jumper,
            "canopy": LumpedCanopy() if canopy is None else canopy,
            "triggers": (Trigger.at_time(60.0),) if triggers is None else triggers,
            "air": ConstantAtmosphere() if air is None else air,
            "wind": UniformWind() if wind is None else wind,
            "gravity": gravity,
            "ground_elevation": ground_elevation,
            "duration": duration,
            "drag_law": drag_law,
            "name": name,
            "numerics": Numerics() if numerics is None else numerics,
            "gravity_model": gravity_model,
        }
        _check_types(values)
        values["triggers"] = normalize_triggers(values["triggers"])
        if flat:
            lower = _flatten(values)
            # a quantity given one way replaces the one given another way below it, as a scenario's key
            # replaces the report's (deploy_altitude the 60-s pull, a drag area the lumped drag)
            cleared = schema.cleared_by(k for k, v in flat.items() if v is not None)
            # a trigger the jump was given stays beside the new one: a dispersion drawing the pull altitude
            # over Jump(deploy_time=30) dropped the 30-s pull, and every sample deployed at the altitude
            lower.update(
                {k: v for k, v in cleared.items() if k not in schema.COMBINED or lower[k] == PARAMETERS[k].default}
            )
            data = {**lower, **flat}
            _keep_frame(lower, flat)
            if flat.get("glide_canopy") is not None and "fill_time" not in flat:
                # the fill time below was the old canopy's: a new gliding canopy brings its own (with_ kept 3 s)
                data["fill_time"] = PARAMETERS["fill_time"].default
            _check_flat(data, () if _LAYOUT.get() else flat)
            if not _LAYOUT.get():
                _refuse_inert(flat, lower, data)
            values = _from_flat(data)
        for key in _FIELDS:
            object.__setattr__(self, key, values[key])
        check_kind(origin, (str, type(None)), "origin", "a scenario file's path (a str) or None")
        object.__setattr__(self, "origin", origin)
        self.__post_init__()

    def __post_init__(self) -> None:
        """How the objects fit together."""
        # the jump's own numbers and the bounds the ground and the exit set, by the schema's rules
        for name in ("gravity", "ground_elevation", "duration"):
            object.__setattr__(self, name, PARAMETERS[name].check(getattr(self, name)))
        ground = self.ground_elevation
        bounds = {"ground_elevation": ground, "altitude": self.exit.altitude}
        PARAMETERS["altitude"].check(self.exit.altitude, bounds)
        for trigger in self.triggers:
            if not trigger.is_time:
                PARAMETERS[trigger.parameter].check(trigger.value, bounds)
        for name in ("drag_law", "gravity_model"):
            PARAMETERS[name].check(getattr(self, name))
        for name in ("drag_freefall", "freefall_drag_area"):
            # a LumpedDrag or DragArea made by hand checks only that it is > 0: a 10 000 m² jumper was simulated
            if self.flat[name] is not None:
                PARAMETERS[name].check(self.flat[name])
        if isinstance(self.air, StandardAtmosphere) and self.exit.altitude > ISA_HIGH:
            raise ParameterError(
                "altitude",
                f"must be <= {ISA_HIGH:g} m, the top of the ICAO standard atmosphere, "
                f"with atmosphere 'isa', got {self.exit.altitude:g} m",
            )
        if not isinstance(self.air, ConstantAtmosphere) and not self.uses_density:
            air = "an atmosphere table" if self.air.kind == "table" else repr(self.air.kind)
            raise ParameterError("atmosphere", f"{air} {AREAS_ONLY}")
        object.__setattr__(self, "wind", self.wind.on_ground(ground))
        self.__dict__.pop("flat", None)  # read again from the wind on the ground
        self._check_wind_table()
        self._check_wind_aloft()
        if isinstance(self.canopy, GlideCanopy) and self.drag_law != "vector":
            raise ParameterError(
                "drag_law", "a gliding canopy needs the 'vector' law (drag and lift relative to the air)"
            )
        if isinstance(self.canopy, GlideCanopy):
            # the canopy as this jump's weight flies it: a result's summary loaded it first, after the solves
            self.canopy.loaded(self.jumper.mass, self.gravity)
        if self.has_wind and self.drag_law != "vector":
            raise ParameterError("drag_law", WIND_NEEDS_VECTOR)
        if not self.triggers:
            raise ParameterError("deploy_time", "give a deploy trigger: deploy_time, deploy_altitude or aad_altitude")
        if self.flat["deploy_time"] is not None and self.flat["deploy_time"] >= self.duration:
            raise ParameterError(
                "deploy_time",
                f"must be before the end of the simulation (duration = {self.duration:g} s), "
                f"got {self.flat['deploy_time']:g} s",
            )
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", f"must be a non-empty string, got {shown(self.name)}")
        if file_text(self.name) != self.name:  # no UTF-8 file holds it: its scenario was written and unreadable
            raise ParameterError("name", f"must be text without lone surrogates, got {shown(self.name)}")
        if self.numerics.fidelity == "report" and not self.is_report_model:
            raise ParameterError(
                "fidelity",
                "'report' reproduces the report's own model only: lumped drag, deploy by time, "
                "instant opening, component drag law, constant gravity; use 'accurate' for this jump",
            )
        self._check_run_length()

    def _check_run_length(self) -> None:
        from paratrooper.physics.atmosphere import jump_density  # it imports this module

        densest = jump_density(self, self.ground_elevation)
        falls = [math.sqrt(self.jumper.mass * self.gravity / self.drag_coefficient("freefall", densest))]
        glide = self.flat["glide_canopy"]
        if glide is not None:
            # a gliding canopy's lift carries the weight with its drag: its sink (GlideCanopy.steady_descent), not the
            # drag-only rate of its drag area, which was 4 times faster (and named canopy_diameter, never flown)
            falls.append(glide.steady_descent(self.jumper.mass, self.gravity, densest))
            drag = "glide_canopy"
        else:
            falls.append(math.sqrt(self.jumper.mass * self.gravity / self.drag_coefficient("open", densest)))
            drag = "drag_open" if self.flat["drag_open"] is not None else "canopy_diameter"
        slowest = min(falls)
        drop, one_grid = self.exit.altitude - self.ground_elevation, self.numerics.fidelity == "report"
        outputs = self.numerics.uses_output_step
        check_run_length(drop, slowest, self.duration, self.numerics.output_step, one_grid, drag, outputs)

    def _check_wind_aloft(self) -> None:
        """Refuse a wind that blows beyond the components' limit anywhere from the ground to the exit.

        Each component is checked where it is given, but a profile grows with
        height and a scale multiplies: a 20 m/s log-law wind blew 2546 m/s at
        5000 m, and the jump ran; a 150 m/s wind scaled by 10 was refused only
        when the wind was first used, blamed on wind_x.
        """
        from paratrooper.physics.wind import strongest

        if not self.has_wind:
            return
        limit = LIMITS["wind_x"]
        peak, height = strongest(self.wind, self.ground_elevation, self.exit.altitude)
        if peak <= limit.high:
            return
        beyond = f"beyond {limit.high:g} m/s ({limit.reason})"
        if isinstance(self.wind, VeeredWind) and self.wind.scale != 1.0:
            unscaled, _ = strongest(self.wind.wind, self.ground_elevation, self.exit.altitude)
            if unscaled <= limit.high:
                raise ParameterError(
                    "wind_scale",
                    f"scales the wind to {peak:.4g} m/s at {height:.0f} m, {beyond}; got {self.wind.scale:g}",
                )
        profile = self.flat["wind_profile"]
        raise ParameterError(
            "wind_profile",
            f"the {profile}-law profile blows {peak:.4g} m/s at {height:.0f} m, {beyond}: it grows with height "
            "without bound; give a smaller wind, exponent or roughness, or a wind table",
        )

    def _check_wind_table(self) -> None:
        from paratrooper.physics.wind import MAX_HELD_BELOW

        table = self.flat["wind_table"]
        if table is None:
            return
        # below its lowest row the table holds that row's wind, down to a ground at most MAX_HELD_BELOW below it
        if table.altitude[0] - MAX_HELD_BELOW > self.ground_elevation or table.altitude[-1] < self.exit.altitude:
            raise ParameterError(
                "wind_table",
                f"must span the ground ({self.ground_elevation:g} m) to the exit altitude ({self.exit.altitude:g} m), "
                f"its lowest row at most {MAX_HELD_BELOW:g} m above the ground; "
                f"it covers {table.altitude[0]:g} to {table.altitude[-1]:g} m",
            )

    @property
    def notes(self) -> tuple[str, ...]:
        """What the user should know of how the jump's inputs are taken: a wind table held below its rows, an atmosphere table left."""
        from paratrooper.physics.wind import held_below

        table, air = self.flat["wind_table"], self.flat["atmosphere_table"]
        notes = []
        if table is not None:
            notes.append(held_below(table.altitude[0], self.ground_elevation, "the wind table's lowest row"))
        if air is not None:  # a jump beyond its atmosphere table's rows was said only under a weather file
            notes.append(air.outside(self.ground_elevation, self.exit.altitude))
        return tuple(filter(None, notes))

    # --- the flat parameters, read from the objects -------------------------------------

    @functools.cached_property
    def flat(self) -> Mapping[str, Any]:
        """The flat parameters of the objects (:data:`FLAT_PARAMETERS`), read once, read-only.

        A variant is made with :meth:`with_` (a view that could be written
        would change what every later result says of its jump).

        A parameter that does not apply to the objects (the exponent of a
        uniform wind, the constant density under the standard atmosphere)
        reads as its default.
        """
        return types.MappingProxyType(_flatten({k: getattr(self, k) for k in _FIELDS}))

    def added_mass_terms(self) -> tuple[float, float]:
        """``(A, B)`` with the open canopy's added mass ``m_a = A + B·ρ`` [kg], [m³]: none for a lumped canopy."""
        return self.canopy.added_mass_terms

    if not TYPE_CHECKING:  # so that a type checker flags a flat name read inside the package

        def __getattr__(self, name: str) -> Any:
            """A flat parameter read as an attribute (``jump.mass``): its value, with a :class:`FlatParameterWarning`.

            One rule for every flat parameter of the schema that is not a
            field of the jump (:data:`FLAT_ATTRIBUTES`): the warning names
            where the composed objects hold it (the schema's
            ``Parameter.composed``, ``jump.jumper.mass``), or
            ``jump.flat[name]`` for one read from several.
            """
            if name not in FLAT_ATTRIBUTES:
                raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
            warnings.warn(f"Jump.{name} is deprecated: use {_instead(name)}", FlatParameterWarning, stacklevel=2)
            return self.flat[name]

    # --- derived values ------------------------------------------------------------------

    @property
    def uses_density(self) -> bool:
        """Whether any drag is given as an area, so that air density matters."""
        return self.jumper.drag.uses_density or self.canopy.drag.uses_density

    @property
    def is_report_model(self) -> bool:
        """Whether this jump uses only the report's model (so ``report`` fidelity applies)."""
        return (
            self.flat["drag_freefall"] is not None
            and self.flat["drag_open"] is not None
            and self.flat["deploy_time"] is not None
            and self.flat["deploy_altitude"] is None
            and self.flat["aad_altitude"] is None
            and self.canopy.fill_time == 0.0
            and self.canopy.added_mass_terms == (0.0, 0.0)  # the report's canopy carries no air
            and self.drag_law == "component"
            and self.gravity_model == "constant"
            and not self.has_wind
        )

    @property
    def has_wind(self) -> bool:
        """Whether any wind blows: a nonzero constant or profile wind, or a table, not scaled to zero."""
        return not self.wind.is_calm

    @property
    def has_cross_range(self) -> bool:
        """Whether the jumper can move off the track (along z): a gliding canopy, or a wind with a z component."""
        return isinstance(self.canopy, GlideCanopy) or (self.has_wind and self.wind.has_cross_range)

    def drag_terms(self, phase: str) -> tuple[float, float]:
        """``(A, B)`` with the phase's drag coefficient ``c = A + B·ρ`` [kg/m], [m²].

        `phase` is ``"freefall"`` or ``"open"``. A lumped coefficient gives
        ``(c, 0)``; a drag area gives ``(0, ½·C_D·S)``.
        """
        if phase not in ("freefall", "open"):  # "foo" and None were the open canopy's
            raise ParameterError("phase", f"must be 'freefall' or 'open', got {shown(phase)}")
        if phase == "freefall":
            return self.jumper.drag.terms
        return self.canopy.drag.terms

    def drag_coefficient(self, phase: str, density: float | None = None) -> float:
        """Lumped drag coefficient of a phase at `density` (default `air_density`) [kg/m]."""
        a, b = self.drag_terms(phase)
        return a + b * (self.flat["air_density"] if density is None else density)

    @property
    def terminal_speed_freefall(self) -> float:
        """Free-fall terminal speed ``sqrt(m·g/c)`` at `air_density` [m/s]."""
        return steady_speed(self.jumper.mass, self.gravity, self.drag_coefficient("freefall"))

    @property
    def terminal_speed_open(self) -> float:
        """Terminal descent rate under the open canopy ``sqrt(m·g/c)`` at `air_density` [m/s]."""
        return steady_speed(self.jumper.mass, self.gravity, self.drag_coefficient("open"))

    def with_(self, **changes: Any) -> Jump:
        """A copy with some parameters changed, flat or composed, validated again (:func:`dataclasses.replace`)."""
        return dataclasses.replace(self, **changes)

    # --- plain values --------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The flat parameters as plain values (:data:`FLAT_PARAMETERS` order), ``numerics`` as a nested dict."""
        data = dict(self.flat)
        for name in ("wind_table", "atmosphere_table"):
            if data[name] is not None:
                data[name] = _table_values(data[name])
        if data["glide_canopy"] is not None:
            data["glide_canopy"] = data["glide_canopy"].to_dict()
        data["numerics"] = dataclasses.asdict(self.numerics)
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Jump:
        """Make a jump from :meth:`to_dict`'s layout; unknown keys are an error."""
        if not isinstance(data, Mapping):  # a list was "cannot convert dictionary update sequence element"
            raise ParameterError("data", f"must be a mapping of jump parameters (to_dict's layout), got {shown(data)}")
        data = dict(data)
        numerics = data.pop("numerics", {})
        check_jump_keys(data)
        nknown = {f.name for f in dataclasses.fields(Numerics)}
        if isinstance(numerics, Numerics):
            numerics_obj = numerics
        elif isinstance(numerics, dict):
            for key in numerics:
                if key not in nknown:
                    raise ParameterError(f"numerics.{key}", f"is not a numerical setting; {known_names(key, nknown)}")
            try:
                numerics_obj = Numerics(**numerics)
            except ParameterError as exc:
                # the key as the layout gives it: a bare "fidelity" is no key of a jump's
                raise exc.renamed(f"numerics.{exc.parameter}") from None
        else:
            raise ParameterError("numerics", f"must be a table, got {shown(numerics)}")
        flat = {k: v for k, v in data.items() if k not in _SHARED}
        shared = {k: v for k, v in data.items() if k in _SHARED}
        # every key of the layout is there, the inert ones too (a jump of objects may hold a constant
        # density beside lumped drag): the jump written is the jump read, as the command line checks its own
        token = _LAYOUT.set(True)
        try:
            return cls(**shared, numerics=numerics_obj, **flat)
        finally:
            _LAYOUT.reset(token)


def jump_inputs(jump: Jump, *, scenario: bool = True) -> dict[str, str]:
    """The files `jump` was made from, by what they are to it: its scenario, its wind's and its air's, where any.

    No output of the jump may be written over one of them
    (:func:`paratrooper.io.files.write_output`): a result's CSV written
    to its own wind table's name replaced the sounding. Without `scenario`,
    the scenario file is not among them: a jump saved over the scenario it
    was read from (:func:`paratrooper.scenario.file.write_jump`) is a save.
    """
    wind = jump.wind.wind if isinstance(jump.wind, VeeredWind) else jump.wind
    files = {"file of the jump's scenario": jump.origin if scenario else None}
    for what, table in (("file of the jump's wind", wind), ("file of the jump's air", jump.air)):
        # where the file was when it was read: a name relative to a folder the process has left names another
        files[what] = getattr(table, "origin", None) or getattr(table, "source", None)
    return {what: path for what, path in files.items() if isinstance(path, str) and path}


def _check_types(values: dict[str, Any]) -> None:
    kinds: dict[str, tuple[type, ...]] = {
        "exit": (Exit,),
        "jumper": (Jumper,),
        "canopy": (Canopy,),
        "air": (ConstantAtmosphere, StandardAtmosphere, TabulatedAtmosphere),
        "wind": (Wind,),
        "numerics": (Numerics,),
    }
    for key, allowed in kinds.items():
        if not isinstance(values[key], allowed):
            names = " or ".join(t.__name__ for t in allowed)
            raise ParameterError(key, f"must be a {names} instance, got {values[key]!r}")


def _flatten(values: dict[str, Any]) -> dict[str, Any]:
    """The flat parameters of the composed `values` (the fields of a jump)."""
    jumper, canopy, air = values["jumper"], values["canopy"], values["air"]
    free = jumper.drag
    triggers = {t.kind: t.value for t in values["triggers"]}
    out = dict(FLAT_PARAMETERS)
    out.update(
        altitude=values["exit"].altitude,
        aircraft_speed=values["exit"].speed,
        heading=values["exit"].heading,
        exit_descent_rate=values["exit"].descent_rate,
        mass=jumper.mass,
        drag_freefall=free.c if isinstance(free, LumpedDrag) else None,
        freefall_drag_area=free.area if isinstance(free, DragArea) else None,
        drag_open=canopy.c if isinstance(canopy, LumpedCanopy) else None,
        canopy_diameter=canopy.diameter if isinstance(canopy, RoundCanopy) else None,
        canopy_cd=canopy.cd if isinstance(canopy, RoundCanopy) else None,
        glide_canopy=canopy if isinstance(canopy, GlideCanopy) else None,
        fill_time=canopy.fill_time,
        added_mass=canopy.added_mass,
        deploy_time=triggers.get("time"),
        deploy_altitude=triggers.get("altitude"),
        aad_altitude=triggers.get("aad"),
        atmosphere=air.kind,
        air_density=air.air_density if isinstance(air, ConstantAtmosphere) else FLAT_PARAMETERS["air_density"],
        atmosphere_table=air if isinstance(air, TabulatedAtmosphere) else None,
        **_flat_wind(values["wind"]),
        **{k: values[k] for k in _SHARED},
    )
    return out


#: The report's jump, as its code has it (g = 9.81 m/s², c = 0.2 → 10 kg/m at 60 s).
REPORT_JUMP = Jump(name="report")
