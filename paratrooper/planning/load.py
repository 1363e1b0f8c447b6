"""The drop zone's load: mixed groups on one pass, separated at opening.

:func:`plan_load` answers the spotter's question for a load of groups that
leave the same aircraft on one pass: in which order do they exit, how long
after one another, from where does the first leave, and how far apart do
they open. Each group is a jump of its own (its exit and opening heights,
its free-fall drag area, mass and canopy), simulated to the ground in the
day's winds with :func:`paratrooper.simulate`; the groups' throws then place
their openings along the jump run.

Notes
-----
**Throws.** In winds that depend on altitude only, a group's opening point
relative to its exit, ``o = (x_o, z_o)`` in the track frame, does not depend
on where it exits. A group leaving ``t`` seconds after the first, from an
aircraft moving at ground speed ``V`` along the jump run, opens at
``(V·t + x_o, z_o)`` from the first exit point.

**Exit order.** The groups exit in increasing order of ``x_o``: the group
whose opening falls farthest back from its exit point leaves first. Then
the openings come in the order of the exits along the jump run, and each
delay buys separation at the aircraft's ground speed, never against the
throw of the group before. On a jump run flown into the upper wind the
slow-falling groups (belly, students, tandems) are blown farthest back and
leave first, the fast-falling ones (freeflyers) after them, which is the
order the USPA's Skydiver's Information Manual gives for such winds [1]_;
in a tailwind aloft the rule reverses it, as the physics asks.

**Exit delays.** Group ``i`` leaves at the earliest ``t_i ≥ t_{i−1} + Δt``
(``Δt`` the least exit interval, by default the drop zones' common 5 s [2]_:
one group leaves the door after another, never with it) that puts its opening at least ``S`` (the separation) ahead
of every earlier group's along the jump run, or ``S`` away from it where the
cross-track offsets ``Δz`` alone keep them apart:

.. math::

    t_i = \\max\\Big(t_{i-1} + \\Delta t,\\; \\max_{j<i}\\; t_j +
    \\frac{x_{o,j} - x_{o,i} + \\sqrt{\\max(S^2 - \\Delta z_{ij}^2, 0)}}{V}\\Big).

The separation reported is the horizontal distance between consecutive
openings; it is at least ``S`` by construction, and the check is made
again on the placed points.

**Wingsuits.** A wingsuit group's free fall is a glide: a gliding canopy of
its glide ratio and airspeed (:meth:`Group.wing`), flown on the package's
own equations from just after the exit, on its ``flight_heading`` until its
cross-track distance reaches ``lateral_offset``, where its turn onto the jump
run's direction begins (the parallel leg farther off by the turn's radius), down to its opening height; its canopy then flies from the
opening point. It exits after the other groups, at the least delay that
keeps every sample of its whole flight ``S`` from every earlier opening.

**The pass.** The jump run is placed so that the mean of the groups' nominal
landing points lies on the target (the first exit is found as the CARP of
that mean offset, :func:`paratrooper.planning.plan.find_carp`). A group
whose nominal landing then falls farther from the target than
``max_landing_distance`` cannot be separated on this pass: the plan warns
and says what would help (another pass, a jump run across the wind, a
faster ground speed).

**Alike groups.** Groups that differ in their names only fly one nominal
flight, and the distinct flights are flown side by side; a group whose
dispersion draws the same samples as another's (the same jump once the
drawn inputs are laid over it, on the same seed) takes that dispersion's
rows instead of simulating them again. Each group's probability is still
of its own exit point.

References
----------
.. [1] United States Parachute Association, Skydiver's Information Manual,
   section 5-7 (exit separation): separation by time that depends on the
   upper winds and on the groups' fall rates.
.. [2] S. Geens, "Exit Separation", Australian Parachute Federation,
   Instructor A thesis: "5 seconds is fine" as the common answer to how
   long to wait between exits, which the thesis shows is not a separation
   by itself (it depends on the ground speed and the groups' falls).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import pickle
import unicodedata
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from paratrooper.angles import compass, shown_heading
from paratrooper.errors import ParameterError
from paratrooper.io.geo import GeoPoint, MapFeature, TrackFrame, along_track, check_heading, feature, inverse
from paratrooper.physics.atmosphere import SEA_LEVEL_DENSITY, STANDARD_GRAVITY
from paratrooper.physics.drag import balancing_drag_area
from paratrooper.physics.glide import MIN_GLIDE_RATIO
from paratrooper.records import read_only
from paratrooper.scenario.schema import LOAD_KEYS
from paratrooper.validation import (
    LIMITS,
    check_kind,
    check_limited,
    check_number,
    check_switch,
    check_whole,
    is_real,
    known_names,
    shown,
)

if TYPE_CHECKING:
    from paratrooper.planning.dispersion import DispersionResult
    from paratrooper.planning.plan import DropZone, Probability, Sampling

#: The kinds of group a load may hold.
KINDS: tuple[str, ...] = ("belly", "freefly", "tracking", "wingsuit", "tandem", "student", "hop-and-pop", "static-line")

#: Reference terminal speed [m/s] at sea level (ISA, 1.225 kg/m³) and mass [kg] of each kind,
#: from which its default free-fall drag area is computed (:func:`default_drag_area`). Belly:
#: the commonly quoted 120 mph of a stable belly-to-earth fall; freefly: 160 mph, inside the
#: 150-180 mph quoted for head-down and sit flying; a tandem pair under its drogue falls at
#: belly speed at the pair's mass. Tracking and wingsuit have none (:data:`NO_DEFAULT_DRAG`).
REFERENCE_FALL: dict[str, tuple[float, float]] = {
    "belly": (53.6, 85.0),
    "student": (53.6, 85.0),
    "hop-and-pop": (53.6, 85.0),
    "static-line": (53.6, 85.0),
    "freefly": (71.5, 85.0),
    "tandem": (53.6, 180.0),
}
#: The kinds with no default free-fall drag area, each with why: a group of one gives its own, or is refused.
NO_DEFAULT_DRAG: dict[str, str] = {
    "tracking": "the model has no lift",
    "wingsuit": "it depends on the suit",
}
#: Default least horizontal distance between consecutive openings [m].
DEFAULT_SEPARATION = 300.0
#: Default least time between consecutive groups' exits [s]: the drop zones' common "5 seconds" (Geens, References),
#: a floor under the delay the separation asks for (the time a group takes to clear the door), never a
#: separation by itself.
DEFAULT_EXIT_INTERVAL = 5.0
#: Keys of a group table besides the jump's own canopy and mass keys.
GROUP_KEYS: tuple[str, ...] = (
    "name",
    "kind",
    "jumpers",
    "exit_altitude",
    "opening_altitude",
    "freefall_drag_area",
    "mass",
    "glide_ratio",
    "airspeed",
    "flight_heading",
    "lateral_offset",
)
#: What a wingsuit group gives, for messages.
WINGSUIT_KEYS_HELP = (
    "glide_ratio [-], airspeed [m/s, horizontal, at sea level], flight_heading [degrees from the jump run, "
    "+ to the right], lateral_offset [m]"
)
#: The least airspeed a wingsuit group may give [m/s, horizontal]: wingsuits glide at some 25 to 50 m/s,
#: far above a gliding canopy's least (0.1 m/s), at which a wing's "flight" lasted hours and its
#: planning minutes. A floor well under any suit, not a suit's speed.
WINGSUIT_MIN_AIRSPEED = 10.0
#: The fastest sink [m/s] a wingsuit group's airspeed over its glide ratio may give: a belly flyer's free
#: fall at sea level (about 55 m/s); a wing that sinks faster is no wing (wingsuits sink at 10 to 25 m/s).
WINGSUIT_MAX_SINK = 60.0
#: A wingsuit's largest rate of turn [degrees/s], for the turn of its flight pattern onto the jump run's
#: direction. An assumption: a quarter turn in 6 s; the turn takes a small part of a 60-s flight.
WINGSUIT_TURN_RATE = 15.0
#: When a wingsuit's wing starts to fly after the exit [s], and how long it takes to reach its glide [s]:
#: assumptions (no source measured), a few seconds of the flight.
WINGSUIT_START = 0.5
WINGSUIT_BUILD = 5.0
#: Step of the scan for a wingsuit group's exit delay [s], and the longest delay tried [s].
DELAY_STEP = 0.1
MAX_DELAY = 300.0
#: Time step of a wingsuit's flown path [s], the points at which its separation from the openings is checked.
PATH_STEP = 1.0
#: When a static-line group's canopy deploys [s after its exit]: at once, the line opening the pack as
#: the jumper leaves (the package's static-line jump; :data:`paratrooper.planning.plan.STATIC_LINE_DEPLOY`
#: bounds it), the canopy's fill time after it. Its opening is the line's, not a height the group picks.
STATIC_LINE_DEPLOY_TIME = 0.0
#: Jump keys a group may set as in a scenario (its canopy).
CANOPY_KEYS: tuple[str, ...] = ("canopy_diameter", "canopy_cd", "glide_canopy", "drag_open", "fill_time", "added_mass")


def default_drag_area(kind: str) -> float:
    """The default free-fall drag area of one jumper of `kind` [m²]: ``2·m·g/(ρ₀·v_t²)`` of its reference fall."""
    if kind not in REFERENCE_FALL:
        raise ParameterError("freefall_drag_area", f"a {kind} group has no default: give freefall_drag_area [m²]")
    speed, mass = REFERENCE_FALL[kind]
    return balancing_drag_area(mass, STANDARD_GRAVITY, SEA_LEVEL_DENSITY, speed)


def default_mass(kind: str) -> float:
    """The default all-up mass of one jumper (a tandem: the pair) of `kind` [kg]."""
    return REFERENCE_FALL.get(kind, (0.0, 85.0))[1]


def _canopy_pairs(canopy: Any, where: str) -> tuple[tuple[str, Any], ...]:
    """A group's canopy keys as the tuple of (key, value) pairs it keeps: from a table (a dict) or such pairs."""
    allowed = "a table of canopy keys (a dict, or (key, value) pairs)"
    if isinstance(canopy, Mapping):
        pairs = list(canopy.items())
    elif isinstance(canopy, (list, tuple)) and all(isinstance(p, (list, tuple)) and len(p) == 2 for p in canopy):
        pairs = [tuple(p) for p in canopy]
    else:
        raise ParameterError("groups", f"{where}: canopy must be {allowed}, got {shown(canopy)}")
    if not all(isinstance(k, str) for k, _ in pairs):
        raise ParameterError("groups", f"{where}: canopy must be {allowed} whose keys are names")
    return tuple((k, v) for k, v in pairs)


@dataclass(frozen=True)
class Group:
    """One group of a load: who they are, how high they leave and open, how they fall.

    Parameters
    ----------
    name : str
        The group's name, for the outputs.
    kind : str
        One of :data:`KINDS`.
    jumpers : int
        How many leave together (a tandem counts one per pair).
    opening_altitude : float or None
        Opening height above the ground [m]; None for a static-line group only, whose static line
        deploys its canopy at the exit (:data:`STATIC_LINE_DEPLOY_TIME`).
    exit_altitude : float or None
        Exit height above the ground [m]; None: the plan's.
    freefall_drag_area : float or None
        Free-fall drag area ``C_D·S`` of one jumper [m²]; None: the kind's default (:func:`default_drag_area`).
    mass : float or None
        All-up mass of one jumper [kg]; None: the kind's default.
    canopy : dict
        Canopy keys as in a scenario (``canopy_diameter``, ``canopy_cd``, ``glide_canopy``, ...).
    """

    name: str
    kind: str
    jumpers: int
    opening_altitude: float | None = None
    exit_altitude: float | None = None
    freefall_drag_area: float | None = None
    mass: float | None = None
    canopy: tuple[tuple[str, Any], ...] = ()
    glide_ratio: float | None = None
    airspeed: float | None = None
    flight_heading: float | None = None
    lateral_offset: float | None = None

    def __post_init__(self) -> None:
        where = f"group {self.name!r}"
        if (
            not isinstance(self.name, str)
            or not self.name.strip()
            or not self.name.isprintable()
            or self.name != self.name.strip()
        ):
            # a newline in it split the plan's table of groups, and 'a' and 'a ' were two groups the table showed alike
            raise ParameterError(
                "groups",
                "every group needs a name (a non-empty string of printable characters, without spaces at its ends), "
                f"got {shown(self.name)}",
            )
        if self.kind not in KINDS:
            raise ParameterError("groups", f"{where}: kind must be one of {', '.join(KINDS)}; got {self.kind!r}")
        if self.kind == "wingsuit":
            for key in ("glide_ratio", "airspeed", "lateral_offset"):
                if getattr(self, key) is None:
                    raise ParameterError("groups", f"{where}: a wingsuit group needs {key} (see {WINGSUIT_KEYS_HELP})")
            h = 90.0 if self.flight_heading is None else self.flight_heading  # across the jump run, to the right
            if not is_real(h) or not -180.0 <= h <= 180.0:
                raise ParameterError(
                    "groups", f"{where}: flight_heading must be from -180 to 180 [degrees from the jump run], got {h!r}"
                )
            object.__setattr__(self, "flight_heading", float(h))
        else:
            for key in ("glide_ratio", "airspeed", "flight_heading", "lateral_offset"):
                if getattr(self, key) is not None:
                    raise ParameterError("groups", f"{where}: {key} is for a wingsuit group only")
        if self.kind == "static-line" and self.opening_altitude is not None:
            # a 4,000-m exit "opening at 1,000 m" was a 54-s free fall on a static line
            raise ParameterError(
                "groups",
                f"{where}: a static-line group gives no opening_altitude: its static line deploys the canopy "
                f"at the exit (got {self.opening_altitude!r})",
            )
        if self.kind != "static-line" and self.opening_altitude is None:
            raise ParameterError("groups", f"{where}: needs opening_altitude [m above the ground]")
        try:  # the one rule of --jumpers: TOML's 1.0 is a float, and the number is whole
            object.__setattr__(self, "jumpers", check_whole("jumpers", self.jumpers))
        except ParameterError as exc:
            raise ParameterError("groups", f"{where}: jumpers {exc.message}") from None
        # heights above the ground to the jump's own highest exit, as the plan's --exit-height; a wing's glide
        # ratio and airspeed from the least a gliding canopy flies with, since the wing is one
        top = LIMITS["altitude"].high
        for key, low, high, unit in (
            ("opening_altitude", None, top, "m above the ground"),
            ("exit_altitude", None, top, "m above the ground"),
            ("freefall_drag_area", None, 10.0, "m²"),
            ("mass", None, 500.0, "kg"),
            ("glide_ratio", MIN_GLIDE_RATIO, 10.0, "-"),
            ("airspeed", WINGSUIT_MIN_AIRSPEED, 100.0, "m/s"),
            ("lateral_offset", None, 10000.0, "m"),
        ):
            value = getattr(self, key)
            if value is None:
                continue
            number = is_real(value)
            if not number or not ((0 < value) if low is None else (low <= value)) or not value <= high:
                above = "> 0" if low is None else f">= {low:g}"
                raise ParameterError(
                    "groups", f"{where}: {key} must be a finite number {above} and <= {high:g} [{unit}], got {value!r}"
                )
            object.__setattr__(self, key, float(value))
        if self.kind == "wingsuit":
            sink = float(self.airspeed) / float(self.glide_ratio)  # type: ignore[arg-type]
            if sink > WINGSUIT_MAX_SINK:
                # glide_ratio 0.01 at 40 m/s: a 4000-m/s sink, a fall faster than with no drag at all
                raise ParameterError(
                    "groups",
                    f"{where}: airspeed {self.airspeed:g} m/s over glide_ratio {self.glide_ratio:g} is a sink of "
                    f"{sink:.0f} m/s, faster than a belly flyer falls ({WINGSUIT_MAX_SINK:g} m/s): no wing flies so",
                )
        if self.kind in NO_DEFAULT_DRAG and self.freefall_drag_area is None:
            raise ParameterError(
                "groups", f"{where}: a {self.kind} group needs freefall_drag_area [m²] ({NO_DEFAULT_DRAG[self.kind]})"
            )
        opening = self.opening_altitude
        if self.exit_altitude is not None and opening is not None and self.exit_altitude <= opening:
            raise ParameterError(
                "groups",
                f"{where}: the opening altitude ({self.opening_altitude:g} m) must be below the exit altitude "
                f"({self.exit_altitude:g} m)",
            )
        object.__setattr__(self, "canopy", _canopy_pairs(self.canopy, where))
        for key, _value in self.canopy:
            if key not in CANOPY_KEYS:
                raise ParameterError(
                    "groups", f"{where}: unknown key {key!r}; {known_names(key, GROUP_KEYS + CANOPY_KEYS)}"
                )

    @property
    def drag_area(self) -> float:
        """The free-fall drag area of one jumper [m²]."""
        return self.freefall_drag_area if self.freefall_drag_area is not None else default_drag_area(self.kind)

    @property
    def jumper_mass(self) -> float:
        """The all-up mass of one jumper [kg]."""
        return self.mass if self.mass is not None else default_mass(self.kind)

    def jump(self, base: Any, exit_height: float) -> Any:
        """The group's nominal jump: `base` with this group's exit, opening, drag, mass and canopy.

        `exit_height` is the plan's exit height above the ground [m], used when the group gives none.
        """
        from paratrooper.scenario.file import apply_layer
        from paratrooper.scenario.jump import Jump

        ground = base.ground_elevation
        top = self.exit_altitude if self.exit_altitude is not None else exit_height
        if self.exit_altitude is not None:  # the plan's own exit height is the plan's to check
            from paratrooper.planning.plan import check_exit_height

            try:
                check_exit_height("exit_altitude", top, ground)
            except ParameterError as exc:
                raise ParameterError("groups", f"group {self.name!r}: exit_altitude {exc.message}") from None
        if self.opening_altitude is not None and top <= self.opening_altitude:
            raise ParameterError(
                "groups",
                f"group {self.name!r}: the opening altitude ({self.opening_altitude:g} m) must be below the exit "
                f"altitude ({top:g} m above the ground)",
            )
        # a static line deploys by time, which clears the base's pull altitude (schema.cleared_by)
        pull = (
            {"deploy_time": STATIC_LINE_DEPLOY_TIME}
            if self.opening_altitude is None
            else {"deploy_altitude": ground + self.opening_altitude}
        )
        canopy = dict(self.canopy)
        if canopy.get("glide_canopy") is not None:
            # the load's fill time and added mass are its own canopy's ('auto', Knacke's estimate for a round
            # one, was blamed on the group): the group's gliding canopy opens as it does, unless the group says
            canopy.setdefault("fill_time", 0.0)
            canopy.setdefault("added_mass", "auto")
        layer = {
            "altitude": ground + top,
            **pull,
            "freefall_drag_area": self.drag_area,
            "mass": self.jumper_mass,
            "duration": math.inf,
            "name": self.name,
            **canopy,
        }
        if canopy.get("glide_canopy") is not None and base.drag_law == "component":
            layer["drag_law"] = "vector"  # a gliding canopy flies on the vector law, as with --canopy
        try:
            jump = Jump.from_dict(apply_layer(base.to_dict(), layer))
        except ParameterError as exc:
            raise ParameterError("groups", f"group {self.name!r}: {self._bound_said(exc, base, layer)}") from None
        if self.kind == "wingsuit" and self.flight_heading is not None:  # its wing too, before any solve
            self.wing(jump, self.flight_heading)
        return jump

    def _bound_said(self, exc: ParameterError, base: Any, layer: dict[str, Any]) -> str:
        """`exc` as the group's refusal: a gliding canopy's bound the load's gravity set (the group's canopy flies
        its mass under the default one) says so (:func:`~paratrooper.scenario.file.glide_bound_setter`); it was
        "mass: must be from 313.9 kg", of a mass the group does not give."""
        from paratrooper.scenario.file import apply_layer, glide_bound_setter
        from paratrooper.scenario.jump import REPORT_JUMP, Jump

        if self.mass is not None or base.gravity == REPORT_JUMP.gravity:
            return str(exc)  # a mass the group gives is itself out of range; under the default gravity, the canopy's
        default = {**base.to_dict(), "gravity": REPORT_JUMP.gravity}
        if glide_bound_setter(exc, [("gravity", lambda: Jump.from_dict(apply_layer(default, layer)))]) is None:
            return str(exc)
        return f"the load's gravity of {base.gravity:g} m/s² leaves its mass out of range ({exc.message})"

    def wing(self, jump: Any, programme: Any) -> Any:
        """A wingsuit's free fall as a jump: its glide flown on `programme` down to its opening, where it "lands".

        The wing is a gliding canopy (:class:`~paratrooper.physics.glide.GlideCanopy`)
        of the group's glide ratio and airspeed at the jumper's mass, flown
        from :data:`WINGSUIT_START` after the exit, its lift built over
        :data:`WINGSUIT_BUILD`; the jump's ground is put at the opening
        height, so its landing is the opening point.
        """
        from paratrooper.physics.glide import GlideCanopy
        from paratrooper.scenario.file import apply_layer
        from paratrooper.scenario.jump import Jump

        assert self.airspeed is not None
        assert self.glide_ratio is not None
        try:
            wing = GlideCanopy(
                airspeed=self.airspeed,
                glide_ratio=self.glide_ratio,
                max_turn_rate=WINGSUIT_TURN_RATE,
                name=f"{self.name} (wing)",
                reference_mass=self.jumper_mass,
                heading_programme=programme,
                fill_time=WINGSUIT_BUILD,
            )
            layer = {
                "glide_canopy": wing,
                "deploy_time": WINGSUIT_START,
                "deploy_altitude": None,
                "ground_elevation": jump.flat["deploy_altitude"],
                "drag_law": "vector",
                # the wing builds its lift over its own time; the day's fill time (a scenario's "auto", Knacke's
                # for a round canopy) is its canopy's, and would replace the wing's
                "fill_time": 0.0,
            }
            return Jump.from_dict(apply_layer(jump.to_dict(), layer))
        except ParameterError as exc:
            raise ParameterError("groups", f"group {self.name!r}: {exc}") from None


@dataclass(frozen=True)
class Load:
    """The groups of one pass and the separation their openings need.

    Parameters
    ----------
    groups : tuple of Group
        In the order given (the plan chooses the exit order).
    separation : float
        Least horizontal distance between consecutive groups' openings [m].
    exit_interval : float
        Least time between consecutive groups' exits [s] (:data:`DEFAULT_EXIT_INTERVAL`).
    """

    groups: tuple[Group, ...]
    separation: float = DEFAULT_SEPARATION
    exit_interval: float = DEFAULT_EXIT_INTERVAL

    def __post_init__(self) -> None:
        if not isinstance(self.groups, (list, tuple)) or not all(isinstance(g, Group) for g in self.groups):
            raise ParameterError("groups", f"must be a sequence of Group, got {shown(self.groups)}")
        object.__setattr__(self, "groups", tuple(self.groups))  # a list left the frozen load unhashable
        if not self.groups:
            raise ParameterError("groups", "a load needs at least one [[groups]] table")
        # as they are seen: an 'é' written as one character and as 'e' and its accent are one name on the screen
        names = [unicodedata.normalize("NFC", g.name) for g in self.groups]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ParameterError("groups", f"group names must differ; {', '.join(map(repr, twice))} is given twice")
        s = self.separation
        if not is_real(s) or not (0 < s <= 10000):
            raise ParameterError("separation", f"must be a number > 0 and <= 10000 [m], got {s!r}")
        object.__setattr__(self, "separation", float(s))
        object.__setattr__(
            self, "exit_interval", check_limited("exit_interval", self.exit_interval, key="group_exit_interval")
        )


def load_from_table(table: dict[str, Any], source: str = "groups") -> Load:
    """A :class:`Load` from a TOML table: ``separation``, ``exit_interval`` and ``[[groups]]`` (the file layout)."""
    if not isinstance(table, dict):
        raise ParameterError("groups", f"{source}: must be a table")
    unknown = sorted(set(table) - {*LOAD_KEYS, "groups"})
    if unknown:
        raise ParameterError(
            "groups", f"{source}: unknown key {unknown[0]!r}; {known_names(unknown[0], (*LOAD_KEYS, 'groups'))}"
        )
    raw = table.get("groups")
    if not isinstance(raw, list) or not all(isinstance(g, dict) for g in raw):
        raise ParameterError("groups", f"{source}: needs [[groups]] tables")
    groups = []
    for i, g in enumerate(raw):
        bad = sorted(set(g) - set(GROUP_KEYS) - set(CANOPY_KEYS))
        if bad:
            raise ParameterError(
                "groups",
                f"{source}: group {i + 1}{_named(g)}: unknown key {bad[0]!r}; "
                f"{known_names(bad[0], GROUP_KEYS + CANOPY_KEYS)}",
            )
        # a static line deploys its canopy at the exit: the one kind with no opening height
        needs = ("name", "kind", "jumpers") + (() if g.get("kind") == "static-line" else ("opening_altitude",))
        for need in needs:
            if need not in g:
                raise ParameterError("groups", f"{source}: group {i + 1} needs {need!r}")
        with in_group(source, i, g["name"]):
            groups.append(
                Group(
                    name=g["name"],
                    kind=g["kind"],
                    jumpers=g["jumpers"],
                    opening_altitude=g.get("opening_altitude"),
                    exit_altitude=g.get("exit_altitude"),
                    freefall_drag_area=g.get("freefall_drag_area"),
                    mass=g.get("mass"),
                    canopy=tuple((k, v) for k, v in g.items() if k in CANOPY_KEYS),
                    glide_ratio=g.get("glide_ratio"),
                    airspeed=g.get("airspeed"),
                    flight_heading=g.get("flight_heading"),
                    lateral_offset=g.get("lateral_offset"),
                )
            )
    try:
        return Load(tuple(groups), **{k: table[k] for k in LOAD_KEYS if k in table})
    except ParameterError as exc:
        if exc.parameter == "groups" and source != "groups":  # the load's own refusal (two groups of one name)
            raise ParameterError("groups", f"{source}: {exc.message}") from None
        if exc.parameter not in LOAD_KEYS:
            raise
        raise ParameterError("groups", f"{source}: {exc.parameter}: {exc.message}") from None


def _named(group: Mapping[str, Any]) -> str:
    """A group's name for a message, as :func:`in_group` gives it (`` ('tandem')``), or nothing without one."""
    name = group.get("name")
    return f" ({name!r})" if isinstance(name, str) else ""


@contextlib.contextmanager
def in_group(source: str, index: int, name: Any) -> Iterator[None]:
    """Errors in the block are a group's of the file `source`: named by the file, the group and the key."""
    try:
        yield
    except ParameterError as exc:
        if exc.parameter == "groups":  # the group's own refusal, which names the group: a file named before it
            if source == "groups":
                raise
            raise ParameterError("groups", f"{source}: {exc.message}") from None
        key = exc.parameter.removeprefix("--").replace("-", "_")
        raise ParameterError("groups", f"{source}: group {index + 1} ({name!r}): {key}: {exc.message}") from None


def read_load(path: str | Path) -> Load:
    """A load from a TOML file of ``separation`` and ``[[groups]]`` tables."""
    from paratrooper.scenario.file import read_scenario

    return load_from_table(read_scenario(path, "groups"), str(path))


def _hashable(value: Any) -> Any:
    """`value` as it hashes: a mapping as the tuple of its sorted items, a tuple member by member."""
    if isinstance(value, Mapping):
        return tuple(sorted((k, _hashable(v)) for k, v in value.items()))
    if type(value) is tuple:
        return tuple(_hashable(v) for v in value)
    return value


def _plain(value: Any) -> Any:
    """`value` with its read-only mappings as plain dicts, for :meth:`GroupPlan.to_dict`."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    return value


@dataclass(frozen=True)
class GroupPlan:
    """One group's place in the pass.

    Attributes
    ----------
    group : Group
    order : int
        Its place in the exit order, from 0.
    exit_time : float
        Its exit, from the first group's exit [s].
    exit : GeoPoint
    throw : tuple of float
        Its opening relative to its exit ``(x, z)`` in the track frame [m].
    opening_time : float
        Its opening, from the first group's exit [s].
    opening : GeoPoint
    opening_height : float
        Above the ground [m].
    landing : GeoPoint
        Its nominal landing point.
    landing_offset : tuple of float
        Its landing relative to its exit ``(x, z)`` [m].
    separation_to_previous : float or None
        Horizontal distance from the previous group's opening [m]; None for the first.
    probability : Probability or None
        Of landing in the drop zone, from its own dispersion.
    dispersion_mean : tuple of float or None
        The dispersion's mean landing relative to the exit ``(x, z)`` [m], beside the nominal `landing_offset`.
    flight : (tuple of float, tuple of float) or None
        A wingsuit's free-fall flight from exit to opening, latitudes and longitudes [degrees], at 1-s samples.
    index : int
        Its place in the load's groups as given.
    canopy_descent : mapping or None
        The steady descent under its canopy at its own mass in the ground's air, beside a preset's source
        (:func:`paratrooper.physics.presets.canopy_descent`), read-only (a
        :class:`~paratrooper.records.FrozenDict`; :meth:`to_dict` gives a plain dict).
    """

    group: Group
    order: int
    exit_time: float
    exit: GeoPoint
    throw: tuple[float, float]
    opening_time: float
    opening: GeoPoint
    opening_height: float
    landing: GeoPoint
    landing_offset: tuple[float, float]
    separation_to_previous: float | None
    probability: Probability | None = None
    dispersion_mean: tuple[float, float] | None = None
    flight: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    index: int = 0
    canopy_descent: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        # a result's table read-only, as a DropPlan's, so that the frozen plan cannot be edited through it
        if self.canopy_descent is not None:
            object.__setattr__(self, "canopy_descent", read_only(self.canopy_descent))

    def __hash__(self) -> int:
        """A hash of the compared fields, the read-only tables by their items (a FrozenDict has none of its own)."""
        return hash(tuple(_hashable(getattr(self, f.name)) for f in dataclasses.fields(self) if f.compare))

    def to_dict(self) -> dict[str, Any]:
        """The group's plan as plain values (the JSON layout)."""
        p = self.probability
        return {
            "name": self.group.name,
            "kind": self.group.kind,
            "jumpers": self.group.jumpers,
            "exit": {"t": self.exit_time, "lat": self.exit.lat, "lon": self.exit.lon},
            "opening": {
                "t": self.opening_time,
                "lat": self.opening.lat,
                "lon": self.opening.lon,
                "altitude": self.opening_height,
            },
            "landing": {"lat": self.landing.lat, "lon": self.landing.lon},
            "probability": None if p is None else p.estimate,
            "probability_interval": None if p is None else list(p.interval),
            "probability_samples": None if p is None else p.n,
            "separation_to_previous": self.separation_to_previous,
            "throw": {"x": self.throw[0], "z": self.throw[1]},
            "freefall_drag_area": self.group.drag_area,
            "mass": self.group.jumper_mass,
            "landing_offset": {"x": self.landing_offset[0], "z": self.landing_offset[1]},
            "canopy_descent": _plain(self.canopy_descent),
            "dispersion_mean_landing_offset": None
            if self.dispersion_mean is None
            else {"x": self.dispersion_mean[0], "z": self.dispersion_mean[1]},
        }


@dataclass(frozen=True)
class LoadPlan:
    """The plan of a load: the jump run, the exit order and each group's exit, opening and landing.

    Attributes
    ----------
    target : GeoPoint
    heading : float
        The jump run's true track [degrees].
    heading_rule : str
        ``"given"`` or ``"into the upper wind"``.
    ground_speed : float
        The aircraft's ground speed on the jump run [m/s].
    start : GeoPoint
        Where the first group leaves (the green light comes on).
    separation : float
        The separation asked for [m].
    exit_interval : float
        The least time between consecutive exits [s].
    groups : tuple of GroupPlan
        In the order of exit.
    warnings : tuple of str
    order_rule : str
        The rule the exit order follows.
    second_pass : LoadPlan or None
        The groups that could not be separated on this pass, planned on a
        second pass over the target (``plan_load(..., second_pass=True)``).
    exit_descent_rate : float
        The jumpers' speed downward at exit [m/s] (the jump's
        ``exit_descent_rate``): 0 from a level aircraft, below 0 climbing.
    """

    target: GeoPoint
    heading: float
    heading_rule: str
    ground_speed: float
    start: GeoPoint
    separation: float
    groups: tuple[GroupPlan, ...]
    warnings: tuple[str, ...]
    order_rule: str
    second_pass: LoadPlan | None = None
    exit_descent_rate: float = 0.0
    exit_interval: float = DEFAULT_EXIT_INTERVAL

    def to_dict(self) -> dict[str, Any]:
        """The plan as plain values (the JSON layout); a second pass's under ``second_pass`` (null if none)."""
        end = self.groups[-1].exit
        return {
            "target": self.target.to_dict(),
            "jump_run": {
                "start": self.start.to_dict(),
                "end": end.to_dict(),
                "heading": self.heading,
                "heading_rule": self.heading_rule,
                "ground_speed": self.ground_speed,
                "exit_descent_rate": self.exit_descent_rate,
            },
            "separation": self.separation,
            "exit_interval": self.exit_interval,
            "order_rule": self.order_rule,
            "groups": [g.to_dict() for g in self.groups],
            "warnings": list(self.warnings),
            "second_pass": None if self.second_pass is None else self.second_pass.to_dict(),
        }

    def features(self) -> list[MapFeature]:
        """The plan on the map: the jump run, each group's exit, opening (with its separation circle) and landing."""
        out = [
            feature("target", "Point", [self.target.lat], [self.target.lon], "target"),
            feature(
                "track",
                "LineString",
                [self.start.lat, self.groups[-1].exit.lat],
                [self.start.lon, self.groups[-1].exit.lon],
                f"jump run, true track {self.heading:.0f}°",
            ),
        ]
        for g in self.groups:
            name = g.group.name
            out.append(feature("exit", "Point", [g.exit.lat], [g.exit.lon], f"{name}: exit at t = {g.exit_time:.1f} s"))
            out.append(
                feature(
                    "opening",
                    "Point",
                    [g.opening.lat],
                    [g.opening.lon],
                    f"{name}: opening at {g.opening_height:.0f} m",
                )
            )
            ring = TrackFrame(g.opening, self.heading)
            angles = np.linspace(0.0, 2.0 * math.pi, 73)
            lat, lon = ring.to_geodetic(self.separation / 2 * np.cos(angles), self.separation / 2 * np.sin(angles))
            # a kind of its own: "ellipse" is a footprint's (planning.md), which this circle is not
            out.append(feature("separation", "Polygon", lat, lon, f"{name}: half the separation about its opening"))
            out.append(feature("landing", "Point", [g.landing.lat], [g.landing.lon], f"{name}: nominal landing"))
            if g.flight is not None:
                out.append(feature("ground_track", "LineString", g.flight[0], g.flight[1], f"{name}: wingsuit flight"))
        if self.second_pass is not None:
            for f in self.second_pass.features()[1:]:  # the target is drawn once
                out.append(dataclasses.replace(f, name=f"second pass: {f.name}"))
        return out


#: The jump parameters every group sets for itself (:meth:`Group.jump`), with what they are to the group
#: (the exit height only where a group gives its own: otherwise every group leaves at the plan's).
GROUP_SET = {
    "deploy_altitude": "opening height",
    "freefall_drag_area": "free-fall drag area (its kind's by default)",
    "drag_freefall": "free-fall drag area (its kind's by default), from which its drag follows",
    "mass": "mass (its kind's by default)",
    "deploy_time": "opening by its opening_altitude",
}


def check_load_aad(load: Load, jump: Any) -> None:
    """Refuse an AAD of `jump` at or above a group's opening: it would fire first, and the group open there.

    Raises
    ------
    ParameterError
        Of ``aad_altitude``, naming the group.
    """
    aad = jump.flat["aad_altitude"]
    if aad is None:
        return
    height = aad - jump.ground_elevation
    for group in load.groups:
        if group.opening_altitude is not None and height >= group.opening_altitude:
            raise ParameterError(
                "aad_altitude",
                f"{height:g} m above the ground is at or above the opening altitude of group {group.name!r} "
                f"({group.opening_altitude:g} m): an AAD fires below the openings",
            )


def check_load_uncertainty(load: Load, uncertainty: Mapping[str, Any] | None) -> None:
    """Refuse a spread of a parameter that the groups of `load` set for themselves.

    A drawn value would replace every group's own alike (a tandem's mass or
    a student's opening height by one distribution), so each group's
    probability would come from jumps it does not fly. The opening height
    varies around each group's own with ``deploy_offset``; the exit height
    may vary when no group gives its own (every group leaves at the plan's).

    Raises
    ------
    ParameterError
        Of ``uncertainty``, naming the parameter and what each group sets.
    """
    # an AAD drawn for all would open every group at its draw, not at its own opening height
    set_here = {**GROUP_SET, "aad_altitude": GROUP_SET["deploy_time"]}
    if any(group.exit_altitude is not None for group in load.groups):
        set_here["altitude"] = "exit height (a group gives its own)"
    for group in load.groups:
        for key, _ in group.canopy:
            set_here.setdefault(key, f"{key} (group {group.name!r} sets it)")
    offset = (uncertainty or {}).get("deploy_offset")
    if offset is not None and offset.center != 0.0:
        raise ParameterError(
            "uncertainty",
            f"deploy_offset spreads each group's opening around its own height: its centre must be 0 m, got "
            f"{offset.center:g} (give the groups' opening_altitude at the centre)",
        )
    for key in sorted(uncertainty or {}):
        if key in set_here:
            instead = "; vary deploy_offset for a spread around each group's own" if key == "deploy_altitude" else ""
            raise ParameterError(
                "uncertainty",
                f"{key} cannot vary in a load of groups: each group has its own {set_here[key]}, which one "
                f"distribution would replace alike{instead}",
            )


def into_the_wind(jump: Any, altitude: float) -> float | None:
    """The track [degrees, relative to the jump's own +x] that flies into the wind at `altitude` [m]; None in calm air."""
    from paratrooper.planning.plan import wind_vector

    wx, wz = (float(v) for v in wind_vector(jump, altitude))
    if math.hypot(wx, wz) == 0.0:
        return None
    return math.degrees(math.atan2(wz, wx)) + 180.0


def plan_load(
    jump: Any,
    load: Load,
    target: GeoPoint,
    heading: float,
    *,
    jump_run: float | None = None,
    airspeed: float | None = None,
    exit_height: float | None = None,
    max_landing_distance: float | None = None,
    second_pass: bool = False,
    sampling: Sampling | None = None,
    **keywords: Any,
) -> LoadPlan:
    """Plan a load of groups on one pass over `target`.

    Parameters
    ----------
    jump : Jump
        The day's jump: its winds (along and across `heading`), atmosphere,
        ground elevation (the target's ground), aircraft ground speed along
        the track (``aircraft_speed``) and exit altitude; each group changes
        its own exit and opening heights, drag, mass and canopy.
    load : Load
        The groups and the separation.
    target : GeoPoint
        The drop zone's target, at most 89° from the equator (the pole rule of
        every subcommand: :func:`~paratrooper.io.geo.check_track_point`).
    heading : float
        The true track the jump's winds are given against [degrees].
    jump_run : float, optional
        The jump run's true track [degrees]; default: into the wind at the
        highest exit altitude.
    airspeed : float, optional
        The aircraft's true airspeed [m/s]: its ground speed on the jump run
        is then computed in the wind at the exit
        (:func:`paratrooper.planning.plan.ground_speed`); default: the jump's
        ``aircraft_speed`` is the ground speed on the jump run.
    exit_height : float, optional
        The exit height above the ground of the groups that give none [m];
        default: the jump's.
    max_landing_distance : float, optional
        A group whose nominal landing falls farther than this from the target
        cannot be separated on this pass [m]; default: the drop zone's
        extent, if any.
    second_pass : bool
        Plan the groups that cannot be separated on this pass on a second
        pass over the target (:attr:`LoadPlan.second_pass`), instead of
        raising.
    sampling : Sampling, optional
        As for :func:`paratrooper.planning.plan.plan_drop`
        (:class:`~paratrooper.planning.plan.Sampling`): with a drop zone and
        uncertain inputs, each group's probability of landing in it, from a
        dispersion of its own jump (the same seed for every group).
    **keywords
        :class:`~paratrooper.planning.plan.Sampling`'s fields, each replacing `sampling`'s.

    Raises
    ------
    SeparationError
        A group that cannot be separated on this pass (or, with
        `second_pass`, on the second): its nominal landing beyond
        `max_landing_distance`, or a wingsuit whose flight no exit delay keeps
        `separation` from the earlier openings; the message names the group
        and what would help.
    ParameterError
        Invalid inputs, or a group that cannot open (opening above its exit).
    SolveError
        If a group's nominal jump fails to solve.
    """
    from paratrooper.planning.plan import DROP_ZONE_ADVICE, Sampling, check_exit_height, check_target, ground_speed

    check_kind(load, Load, "load", "a Load (read_load(path), or Load(groups=(Group(...), ...)))")
    from paratrooper.gekko.build import check_jump

    check_jump(jump)  # None failed inside with an AttributeError
    sampling = Sampling.given(sampling, keywords)
    if exit_height is not None:
        # before the upper wind is looked up at it: a NaN there was blamed on the wind table's file
        exit_height = check_exit_height("exit_height", exit_height, jump.ground_elevation)
    if max_landing_distance is not None:
        # a NaN took no group for too far and dropped the warning that nothing checks the pass
        max_landing_distance = check_number("max_landing_distance", max_landing_distance, "m", low=0.0)
    second_pass = check_switch("second_pass", second_pass)  # "no" was a second pass
    check_load_uncertainty(load, sampling.uncertainty)
    if sampling.uncertainty:
        from paratrooper.planning.dispersion import check_replaced

        # the dispersion's own rule, before the nominal below: a drawn wind_x laid over the day's wind table would
        # plan the load in calm air
        check_replaced(jump, sampling.uncertainty)
    check_load_aad(load, jump)
    drop_zone = sampling.drop_zone
    heading = check_heading("heading", heading)
    from paratrooper.scenario.file import check_jump_track

    check_jump_track(jump, heading)
    if sampling.uncertainty:
        from paratrooper.planning.dispersion import nominal_jump
        from paratrooper.planning.uncertainty import DEPLOY_OFFSET

        # the day's nominal at the Monte Carlo's centre (a pull offset, of centre 0, moves each group's own)
        spread = {k: d for k, d in sampling.uncertainty.items() if k != DEPLOY_OFFSET}
        jump = nominal_jump(jump, spread, heading)
    target = check_target(target)
    if drop_zone is not None:
        drop_zone.check_holds(target)
    ground = jump.ground_elevation
    top = exit_height if exit_height is not None else jump.exit.altitude - ground
    tops = [g.exit_altitude if g.exit_altitude is not None else top for g in load.groups]
    if jump_run is None:
        into = into_the_wind(jump, ground + max(tops))
        turn = 0.0 if into is None else into
        rule = "no upper wind to fly into" if into is None else "into the upper wind"
    else:
        turn = check_heading("jump_run", jump_run) - heading
        rule = "given"
    track = compass(heading + turn)
    # the day's wind, given against `heading`, in the jump run's frame
    base = dataclasses.replace(jump, wind=jump.wind.turned(1.0, -turn)) if turn else jump
    if airspeed is not None:
        # in the wind where the pass is flown, level at the highest group's exit, as its heading is chosen: the
        # wind at the jump's exit below it made a ground speed 7.7 % too fast (a 13-m throw off at 5000 m)
        base = dataclasses.replace(base, aircraft_speed=ground_speed(base, airspeed, ground + max(tops)))
    speed = float(base.exit.speed)
    if not (math.isfinite(speed) and speed > 0):
        raise ParameterError("aircraft_speed", f"the ground speed on the jump run must be > 0 [m/s], got {speed:g}")

    jumps = [g.jump(base, top) for g in load.groups]
    flights = _flights(load.groups, jumps, sampling.workers)
    zone_reach = max_landing_distance
    if zone_reach is None and drop_zone is not None:
        zone_reach = drop_zone.extent(target)
    names = [g.name for g in load.groups]
    first, later = list(range(len(load.groups))), []
    while True:
        try:
            plans, warnings, start = _place(load, flights, first, target, track, speed, zone_reach)
            break
        except SeparationError as exc:
            if not second_pass or len(first) == 1:
                raise SeparationError(exc.group, exc.reason, FIXES[exc.fix] + SECOND_PASS) from None
            i = names.index(exc.group)
            first.remove(i)
            later.append(i)
    from paratrooper.physics.presets import canopy_descent, descent_warning

    def described(plans: list[GroupPlan], warnings: list[str]) -> list[GroupPlan]:
        out = []
        for g in plans:
            descent = canopy_descent(jumps[g.index])
            if (warning := descent_warning(descent)) is not None:
                warnings.append(f"{g.group.name!r}: {warning}")
            warnings.extend(f"{g.group.name!r}: {w}" for w in flights[g.index].warnings)
            out.append(dataclasses.replace(g, canopy_descent=descent))
        return out

    _check_poles(plans)
    plans = described(plans, warnings)
    warnings += _heights(plans, tops)
    second = None
    if later:
        try:
            plans2, warnings2, start2 = _place(load, flights, sorted(later), target, track, speed, zone_reach)
        except SeparationError as exc:
            raise SeparationError(exc.group, exc.reason + " (on the second pass too)", FIXES[exc.fix]) from None
        _check_poles(plans2)
        plans2 = described(plans2, warnings2)
        warnings2 += _heights(plans2, tops)
    if drop_zone is not None and sampling.uncertainty:
        dispersions: dict[Any, DispersionResult] = {}
        counted = len(plans) + (len(plans2) if later else 0)  # the groups whose samples the progress counts
        plans = _with_probabilities(
            plans, jumps, flights, target, drop_zone, sampling, track, dispersions, 0, counted, said=warnings
        )
        if later:
            plans2 = _with_probabilities(
                plans2, jumps, flights, target, drop_zone, sampling, track, dispersions, len(plans), counted, warnings2
            )
        warnings += _left_out(plans, sampling.samples)
        if later:
            warnings2 += _left_out(plans2, sampling.samples)
    common: dict[str, Any] = dict(
        target=target, heading=track, heading_rule=rule, ground_speed=speed, separation=load.separation,
        exit_interval=load.exit_interval, exit_descent_rate=base.exit.descent_rate,
        order_rule="increasing throw along the jump run (the opening farthest back from its exit leaves first)",
    )  # fmt: skip
    if zone_reach is None:
        # nothing bounds the pass: say how far it spreads, so that a load too long for one pass is seen
        farthest = max(float(inverse(target, g.landing.lat, g.landing.lon)[0]) for g in plans)
        warnings.append(
            f"no drop zone given: nothing checks that the load fits one pass "
            f"(the farthest nominal landing is {farthest:.0f} m from the target); {DROP_ZONE_ADVICE}"
        )
    if later:
        second = LoadPlan(start=start2, groups=tuple(plans2), warnings=tuple(warnings2), **common)
    return LoadPlan(start=start, groups=tuple(plans), warnings=tuple(warnings), second_pass=second, **common)


def _check_poles(plans: list[GroupPlan]) -> None:
    """Refuse a group's exit or opening nearer the pole than the pole rule's latitude (:data:`MAX_TRACK_LATITUDE`).

    The rule of a stick's every exit (:func:`~paratrooper.planning.plan.plan_drop`), for each group: only the
    green light was held to it, and a load's later exits and openings reached 89.0069°.
    """
    from paratrooper.io.geo import MAX_TRACK_LATITUDE

    for g in plans:
        for what, point in (("exit", g.exit), ("opening", g.opening)):
            if abs(point.lat) > MAX_TRACK_LATITUDE:
                raise ParameterError(
                    "target",
                    f"the {what} of group {g.group.name!r}, at latitude {point.lat:.6f}, is nearer the pole than "
                    f"{MAX_TRACK_LATITUDE:g}°, where a true track has no meaning: give a target farther from the pole",
                )


def _heights(plans: list[GroupPlan], tops: list[float]) -> list[str]:
    """A warning for the groups of one pass that leave below its highest exit: an aircraft flies a pass level."""
    highest = max(tops[g.index] for g in plans)
    low = [g for g in plans if tops[g.index] < highest]
    if not low:
        return []
    which = ", ".join(
        f"{g.group.name!r} leaves at {tops[g.index]:g} m ({g.exit_time:.1f} s into the pass)" for g in low
    )
    it, its = ("it", "its") if len(low) == 1 else ("them", "their")
    return [
        f"a pass is flown level, here at {highest:g} m above the ground: {which}; "
        f"fly {it} on a pass of {its} own at {its} height"
    ]


#: What helps a group that cannot be separated on this pass, by the reason.
FIXES = {
    "landing": "fly a jump run across the upper wind (--heading) or at a faster ground speed",
    "flight": "change its flight_heading or lateral_offset",
}
#: The other fix, when a second pass is not asked for.
SECOND_PASS = ", or fly it on a second pass (--second-pass)"


class SeparationError(ParameterError):
    """A group that cannot be separated on the pass planned: its name, the reason and what would help.

    Attributes
    ----------
    group : str
        The group's name.
    reason : str
        Why it cannot be separated.
    fix : str
        A key of :data:`FIXES`, or the full text of what would help.
    """

    def __init__(self, group: str, reason: str, fix: str) -> None:
        super().__init__("groups", f"group {group!r} cannot be separated on this pass: {reason}; {FIXES.get(fix, fix)}")
        self.group, self.reason, self.fix = group, reason, fix


def _place(
    load: Load,
    flights: list[_Flight],
    members: list[int],
    target: GeoPoint,
    track: float,
    speed: float,
    zone_reach: float | None,
) -> tuple[list[GroupPlan], list[str], GeoPoint]:
    """The groups `members` of `load` on one pass: their order, exit times and points, openings and landings.

    Raises
    ------
    SeparationError
        For the first group that cannot be separated on this pass (a wingsuit's
        flight that no delay keeps apart, or a landing beyond `zone_reach`).
    """
    groups = load.groups
    throws = {i: flights[i].throw for i in members}
    lands = {i: flights[i].landing for i in members}
    wings = [i for i in members if groups[i].kind == "wingsuit"]
    order = sorted((i for i in members if i not in wings), key=lambda i: (throws[i][0], i)) + wings
    times: list[float] = []
    sep = load.separation
    warnings: list[str] = []
    for k, i in enumerate(order):
        t = times[-1] + load.exit_interval if times else 0.0  # one group leaves the door after the other
        path = flights[i].path
        if path is not None:  # a wingsuit: its whole flight kept apart from the openings before it
            delay = _path_delay(path, [throws[j] for j in order[:k]], times, t, speed, sep)
            if delay is None:
                raise SeparationError(
                    groups[i].name,
                    f"its flight comes within {sep:g} m of an earlier group's opening for any exit delay up to "
                    f"{MAX_DELAY:g} s",
                    "flight",
                )
            times.append(delay)
            continue
        for m, j in enumerate(order[:k]):
            dz = throws[i][1] - throws[j][1]
            ahead = math.sqrt(max(sep * sep - dz * dz, 0.0))
            t = max(t, times[m] + (throws[j][0] - throws[i][0] + ahead) / speed)
        times.append(t)

    # the pass placed so that the groups' mean nominal landing is on the target (a wingsuit flies its own
    # pattern back to the drop zone: it counts only when the pass has nothing else)
    centred = [(k, i) for k, i in enumerate(order) if i not in wings] or list(enumerate(order))
    mean = (
        float(np.mean([speed * times[k] + lands[i][0] for k, i in centred])),
        float(np.mean([lands[i][1] for _, i in centred])),
    )
    from paratrooper.planning.plan import find_carp

    start = find_carp(target, track, mean)
    lat, lon, tracks = along_track(start, track, np.asarray(times) * speed)
    plans: list[GroupPlan] = []
    previous: GeoPoint | None = None
    for k, i in enumerate(order):
        frame = TrackFrame(GeoPoint(float(lat[k]), float(lon[k])), float(tracks[k]))
        opening = frame.point(*throws[i])
        landing = frame.point(*lands[i])
        gap = None if previous is None else float(inverse(previous, opening.lat, opening.lon)[0])
        path = flights[i].path
        flown = None
        if path is not None:
            la, lo = frame.to_geodetic(*path)
            flown = (tuple(float(v) for v in la), tuple(float(v) for v in lo))
        if gap is not None and gap < sep - 0.1:  # the placement on the ellipsoid moves points by millimetres only
            warnings.append(f"{groups[i].name!r} opens {gap:.0f} m from the group before it, under {sep:g} m")
        if zone_reach is not None:
            off = float(inverse(target, landing.lat, landing.lon)[0])
            if off > zone_reach and i in wings and len(centred) < len(order):
                # a wingsuit flies its own pattern back to the drop zone, as the pass's mean takes it: its modelled
                # straight flight landed 4 to 7 km off, and no wingsuit could be planned with other groups
                warnings.append(
                    f"{groups[i].name!r}: its modelled flight lands {off:.0f} m from the target, beyond the drop "
                    "zone: a wingsuit flies its own pattern back to it, which the plan does not model"
                )
            elif off > zone_reach:
                reach = f"{zone_reach:.3g}" if zone_reach < 1.0 else f"{zone_reach:.0f}"  # 0.001 was "0 m"
                raise SeparationError(
                    groups[i].name,
                    f"its nominal landing is {off:.0f} m from the target (more than {reach} m)",
                    "landing",
                )
        plans.append(
            GroupPlan(
                group=groups[i],
                order=k,
                exit_time=float(times[k]),
                exit=frame.origin,
                throw=throws[i],
                opening_time=float(times[k] + flights[i].opening_time),
                opening=opening,
                opening_height=float(flights[i].opening_altitude - flights[i].ground),
                landing=landing,
                landing_offset=lands[i],
                separation_to_previous=gap,
                flight=flown,
                index=i,
            )
        )
        previous = opening
    return plans, warnings, start


@dataclass(frozen=True)
class _Flight:
    """A group's flight relative to its exit point, in the jump run's frame [m], [s]."""

    throw: tuple[float, float]
    landing: tuple[float, float]
    opening_time: float
    opening_altitude: float
    ground: float
    path: tuple[np.ndarray, np.ndarray] | None = None
    #: A wingsuit's canopy flight from its opening, in the frame of its ground track there, turned by `turn` [degrees].
    canopy: Any = None
    turn: float = 0.0
    #: The nominal jump's warnings (:attr:`~paratrooper.scenario.results.JumpResult.warnings`).
    warnings: tuple[str, ...] = ()


def _alike(jump: Any) -> bytes:
    """What `jump` flies, to find the groups that fly alike: its pickle with its name (a label) blanked."""
    return pickle.dumps(dataclasses.replace(jump, name="group"))


def _flights(groups: tuple[Group, ...], jumps: list[Any], workers: int | None) -> list[_Flight]:
    """Each group's nominal flight (:func:`_flight`), flown once for all the groups whose jumps fly alike.

    Groups that differ in their names only (two belly groups of the same
    heights, drag, mass and canopy) have the same flight. The distinct
    flights are flown side by side, on `workers` threads (default: one per
    core; every solve is an ``apm`` process of its own), each as it is
    flown alone. A wingsuit's flight is its own (it flies its group's
    pattern). The first group in `groups` whose flight fails raises.
    """
    from concurrent.futures import ThreadPoolExecutor

    keys = [(g.name if g.kind == "wingsuit" else None, _alike(j)) for g, j in zip(groups, jumps, strict=True)]
    first: dict[tuple[str | None, bytes], int] = {}
    for i, key in enumerate(keys):
        first.setdefault(key, i)
    pool = ThreadPoolExecutor(max_workers=min(len(first), workers or os.cpu_count() or 1))
    try:
        flown = {key: pool.submit(_flight, groups[i], jumps[i]) for key, i in first.items()}
        return [flown[key].result() for key in keys]
    finally:  # on an error or Ctrl-C the flights running finish (their GEKKO folders removed), the rest are dropped
        pool.shutdown(wait=True, cancel_futures=True)


def _flight(group: Group, jump: Any) -> _Flight:
    """The group's nominal flight: its jump to the ground, or a wingsuit's glide and then its canopy."""
    from paratrooper.planning.plan import simulate_to_ground

    if group.kind != "wingsuit":
        try:
            r = simulate_to_ground(jump)
        except ParameterError as exc:  # the group's opening, not an option's
            raise ParameterError("groups", f"group {group.name!r}: {exc.message}") from None
        return _Flight(
            (float(r.deploy.x), float(r.deploy.z)),
            (float(r.landing.x), float(r.landing.z)),
            float(r.deploy.t),
            float(r.deploy.y),
            float(jump.ground_elevation),
            warnings=r.warnings,
        )
    from paratrooper.gekko.simulation import simulate

    psi = group.flight_heading
    # a wingsuit group's, set in its __post_init__
    assert psi is not None
    assert group.lateral_offset is not None
    wing = simulate(group.wing(jump, psi))
    if wing.landing is None:  # pragma: no cover - a glide to a finite ground always lands
        raise ParameterError("groups", f"group {group.name!r}: the wing did not reach its opening height")
    t, _, z = _flown_path(wing)
    side = np.abs(z)
    beyond = np.flatnonzero(side >= group.lateral_offset)
    if beyond.size and psi != 0.0:
        # turn onto the jump run's direction where the offset is reached
        k = int(beyond[0])
        t_turn = float(np.interp(group.lateral_offset, side[k - 1 : k + 1], t[k - 1 : k + 1])) if k else 0.0
        start = WINGSUIT_START + WINGSUIT_BUILD  # the programme's clock starts when the wing flies
        t0 = max(t_turn - start, 0.0)
        turn = abs(psi) / WINGSUIT_TURN_RATE
        programme = ((0.0, psi), (t0, psi), (t0 + turn, 0.0)) if t0 > 0 else ((0.0, psi), (turn, 0.0))
        wing = simulate(group.wing(jump, programme))
    end = wing.landing
    if end is None:  # pragma: no cover - a glide to a finite ground always lands
        raise ParameterError("groups", f"group {group.name!r}: the wing did not reach its opening height")
    beta = math.degrees(math.atan2(end.vz, end.vx))
    ground_speed = math.hypot(end.vx, end.vz)
    # the canopy from the opening point, in the frame of the wing's ground track there, level at the
    # wing's ground speed: the aircraft's descent rate at exit was the wing's start, not the canopy's
    from paratrooper.scenario.file import apply_layer
    from paratrooper.scenario.jump import Jump

    opening = {"altitude": jump.flat["deploy_altitude"], "aircraft_speed": ground_speed, "exit_descent_rate": 0.0}
    after = Jump.from_dict(
        apply_layer(
            dataclasses.replace(jump, wind=jump.wind.turned(1.0, -beta)).to_dict(), {**opening, "deploy_time": 0.0}
        )
    )
    try:
        canopy = simulate_to_ground(after)
    except ParameterError as exc:  # the group's opening, not an option's
        raise ParameterError("groups", f"group {group.name!r}: {exc.message}") from None
    c, s = math.cos(math.radians(beta)), math.sin(math.radians(beta))
    lx, lz = float(canopy.landing.x), float(canopy.landing.z)
    throw = (float(end.x), float(end.z))
    landing = (throw[0] + c * lx - s * lz, throw[1] + s * lx + c * lz)
    _, x, z = _flown_path(wing)
    return _Flight(
        throw,
        landing,
        float(end.t),
        float(jump.flat["deploy_altitude"]),
        float(jump.ground_elevation),
        (x, z),
        after,
        beta,
    )


def _flown_path(wing: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A wing's flight every :data:`PATH_STEP` from its exit and at its end: times [s], x and z [m].

    The cubic Hermite interpolant of its solved positions and velocities
    (``scipy.interpolate.CubicHermiteSpline``), so that the path's points
    are as close together whatever the fidelity's grid.
    """
    from scipy.interpolate import CubicHermiteSpline

    t = np.asarray(wing.t, dtype=float)
    times = np.union1d(np.arange(t[0], t[-1], PATH_STEP), [t[-1]])
    x = CubicHermiteSpline(t, wing.x, wing.vx)(times)
    z = CubicHermiteSpline(t, wing.z, wing.vz)(times)
    return times, x, z


def _path_delay(
    path: tuple[np.ndarray, np.ndarray],
    openings: list[tuple[float, float]],
    times: list[float],
    earliest: float,
    speed: float,
    sep: float,
) -> float | None:
    """The least exit delay from `earliest` [s] keeping a wingsuit's whole `path` `sep` [m] from every opening.

    `openings` are the earlier groups' throws, which left at `times`; all in
    the jump run's frame from their own exits. None if no delay up to
    :data:`MAX_DELAY` does.
    """
    px, pz = path
    points = np.array([[speed * t + x, z] for (x, z), t in zip(openings, times, strict=True)])
    for t in np.arange(earliest, MAX_DELAY + DELAY_STEP / 2, DELAY_STEP):
        if not points.size:
            return float(t)
        d = np.hypot((speed * t + px)[:, None] - points[:, 0], pz[:, None] - points[:, 1])
        if float(np.min(d)) >= sep:
            return float(t)
    return None


def _with_probabilities(
    plans: list[GroupPlan],
    jumps: list[Any],
    flights: list[_Flight],
    target: GeoPoint,
    zone: DropZone,
    sampling: Sampling,
    track: float,
    dispersions: dict[Any, DispersionResult],
    groups_done: int,
    groups: int,
    said: list[str] | None = None,
) -> list[GroupPlan]:
    """Each group's probability of landing in `zone`, from a dispersion of its own jump about its exit.

    A group's samples that landed hard (:func:`~paratrooper.planning.plan.hard_landings`) are said in `said`.

    `sampling` gives the uncertain inputs and the run (its drop zone is
    `zone`); the progress counts on from the `groups_done` groups' samples,
    of `groups` groups in all (both passes'), as a
    Ctrl-C's :class:`~paratrooper.planning.dispersion.DispersionInterrupted`
    counts them too.
    With a seed that draws the same samples at every call (not None, not a
    generator, whose streams are spawned a group each), a dispersion of a
    jump that flies as one already dispersed (:func:`_alike`: two groups of
    the same jump), on the same uncertainty, samples, seed and heading,
    draws that one's samples from the same first one (its warm starts'
    nominal jump) and is not run again: its result is the one kept in
    `dispersions`, the same rows. A wingsuit's canopy takes no
    ``deploy_offset``: it opens where its planned flight ends; nor does a
    static-line group's, deployed at the exit.

    A wingsuit's is the dispersion of its canopy flight from its planned
    opening point (:func:`_flight`): the pilot flies the pattern to that
    point, so the wing's flight is not a drift to be dispersed.
    """
    from paratrooper.planning.dispersion import DispersionInterrupted, repeated, run_dispersion
    from paratrooper.planning.plan import StickJumper, hard_landings, stick_probabilities
    from paratrooper.planning.uncertainty import DEPLOY_OFFSET, polar_heading

    out = []
    samples, seed, progress = sampling.samples, sampling.seed, sampling.progress
    for k, plan in enumerate(plans):
        before = (groups_done + k) * samples

        def step(n: int, before: int = before) -> None:
            if progress is not None:
                progress(before + n)

        flight = flights[plan.index]
        wing = flight.canopy is not None
        heading = track + flight.turn
        base = flight.canopy if wing else jumps[plan.index]
        base = dataclasses.replace(base, numerics=base.numerics.at("fast"))  # a jump's output step is not fast's
        uncertainty = dict(sampling.uncertainty or {})
        if wing or plan.group.opening_altitude is None:
            # a wingsuit opens where its planned flight ends, a static line at the exit: no pull height to spread
            uncertainty.pop(DEPLOY_OFFSET, None)
        key = None
        if seed is not None and not isinstance(seed, np.random.Generator):
            key = (_alike(base), pickle.dumps((heading, uncertainty, samples, seed)))
        if key in dispersions:
            result = dispersions[key]
            step(samples)
        else:
            rng = seed if not isinstance(seed, np.random.Generator) else seed.spawn(1)[0]
            # nothing drawn for this group (a static line's or a wing's, when only the pull height is spread):
            # its samples are its jump, each the same row, and run_dispersion refuses to solve it `samples`
            # times; solved once and counted as each, its probability is of as many samples as before
            once = not uncertainty
            try:
                result = run_dispersion(
                    base,
                    uncertainty,
                    1 if once else samples,
                    rng,
                    heading=polar_heading(uncertainty, heading),
                    workers=sampling.workers,
                    executor=sampling.executor,
                    progress=None if once else step,
                )
            except DispersionInterrupted as stop:  # counted as the progress counts: this group's of the load's
                raise DispersionInterrupted(before + stop.finished, groups * samples) from None
            if once:
                result = repeated(result, samples)
                step(samples)
            if key is not None:
                dispersions[key] = result
        if said is not None and (hard := hard_landings(result)) is not None:
            said.append(f"{plan.group.name!r}: {hard}")
        jumper = StickJumper(0, 0.0, plan.opening if wing else plan.exit, heading, plan.landing)
        probable, _ = stick_probabilities([jumper], result, target, zone, 1.0, 0.0, None)
        ok = result.ok
        lx, lz = float(np.mean(result.outputs["landing_x"][ok])), float(np.mean(result.outputs["landing_z"][ok]))
        if wing:  # the canopy's frame turned onto the jump run's, from the opening
            c, s = math.cos(math.radians(flight.turn)), math.sin(math.radians(flight.turn))
            lx, lz = plan.throw[0] + c * lx - s * lz, plan.throw[1] + s * lx + c * lz
        out.append(dataclasses.replace(plan, probability=probable[0].probability, dispersion_mean=(lx, lz)))
    return out


def _left_out(plans: list[GroupPlan], samples: int) -> list[str]:
    """A warning for each group whose probability is of fewer samples than were drawn, as the stick's line says."""
    out = []
    for g in plans:
        if g.probability is not None and g.probability.n < samples:
            out.append(
                f"{g.group.name!r}: P(in DZ) is of {g.probability.n} of its {samples} samples; the other "
                f"{samples - g.probability.n} were invalid inputs or failed solves, left out"
            )
    return out


def load_text(plan: LoadPlan) -> str:
    """The plan of a load as text: the jump run, then each group in the order of exit."""
    from paratrooper.planning.plan import exit_fall

    s = plan.start
    # each name whole: two names alike in their first 16 characters were two rows the table showed alike
    width = max([16, *(len(g.group.name) for g in plan.groups)])
    lines = [
        f"jump run: true track {shown_heading(plan.heading):.1f}° ({plan.heading_rule}), ground speed "
        f"{plan.ground_speed:.1f} m/s"
        f"{exit_fall(plan.exit_descent_rate)}; green light (first exit) at {s.lat:.6f}, {s.lon:.6f}",
        f"exit order: {plan.order_rule}; separation at least {plan.separation:g} m between openings, "
        f"at least {plan.exit_interval:g} s between exits",
        f"{'group':<{width}} {'kind':<11} {'n':>3} {'exit t [s]':>10} {'opens [m]':>9} {'open t [s]':>10} "
        f"{'sep [m]':>8} {'canopy [m/s]':>12}  P(in DZ)",
    ]
    for g in plan.groups:
        sep = "-" if g.separation_to_previous is None else f"{g.separation_to_previous:.0f}"
        p = "" if g.probability is None else f"{g.probability.estimate:.3f}"
        d = g.canopy_descent
        descent = "-" if d is None else f"{d['rate']:.2f}" + ("" if d["inside"] in (None, True) else " !")
        lines.append(
            f"{g.group.name:<{width}} {g.group.kind:<11} {g.group.jumpers:>3} {g.exit_time:>10.1f} "
            f"{g.opening_height:>9.0f} {g.opening_time:>10.1f} {sep:>8} {descent:>12}  {p}"
        )
    lines.append(
        "canopy: the steady descent under each group's canopy at its own mass in the ground's air"
        " (! a preset flown outside the masses it is set for)"
    )
    for w in plan.warnings:
        lines.append(f"warning: {w}")
    if plan.second_pass is not None:
        lines.append("second pass (the groups that cannot be separated on the first):")
        lines.append(load_text(plan.second_pass))
    return "\n".join(lines)
