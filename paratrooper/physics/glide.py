"""Gliding (steerable) canopies: trim airspeed, glide ratio and a turn-rate limit.

A steerable canopy is modelled at its trim point, as a glider in steady
flight: the jumper moves through the air at a horizontal airspeed ``V`` in
the direction of the heading ``ψ`` and sinks at ``s = V/E`` (``E`` the glide
ratio), and the air moves with the wind ``w``:

.. math::

    \\dot x = V\\cos ψ + w_x, \\qquad \\dot z = V\\sin ψ + w_z,
    \\qquad \\dot y = -s, \\qquad |\\dot ψ| \\le r_{max}.

The heading is measured from ``+x`` (the aircraft's track) toward ``+z``
(right of it), so that it is the compass heading relative to the track.

A :class:`GlideCanopy` is a :class:`~paratrooper.physics.canopy.Canopy`, so
a :class:`~paratrooper.Jump` can carry one: the runner then flies it, after
the free fall, as a point mass with lift and drag whose steady glide is the
trim point above, on the canopy's heading programme
(:mod:`paratrooper.gekko.glide`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from paratrooper.errors import ParameterError
from paratrooper.lazy import CachedState
from paratrooper.physics.atmosphere import SEA_LEVEL_DENSITY, STANDARD_GRAVITY
from paratrooper.physics.canopy import MAX_FILL_TIME, Canopy, fill_setting
from paratrooper.physics.drag import DragArea
from paratrooper.validation import (
    MAX_PROGRAMME_ROWS,
    check_limited,
    check_number,
    is_real,
    known_names,
    number_array,
    set_number,
    shown,
)

#: One knot [m/s] and one foot [m], for the cited numbers of the presets.
KNOT = 1852.0 / 3600.0
FOOT = 0.3048
MPH = 0.44704
#: One kilometre per hour [m/s], exact (1000 m in 3600 s): Skyderby's speeds, weather files' winds.
KM_PER_HOUR = 1000.0 / 3600.0
#: One pound [kg] (exact by definition), for the cited all-up weights of the presets.
POUND = 0.45359237


#: The largest heading of a programme, a constant or a row's, either way round [degrees]: a thousand turns,
#: the limit itself allowed. A heading winds on through a spiral (a fitted canopy flight's reached -3693° in
#: 111 rows); 1e9 degrees failed in the solve. One limit for both: a constant was held to (-3600, 3600], and
#: the same heading given as a row was taken.
MAX_PROGRAMME_HEADING = 360_000.0
#: How far a programme may turn beyond the canopy's turn rate [-, relative]: an optimiser's bounds hold to its
#: tolerances (IPOPT relaxes each bound by 1e-8 of it, and the collocation's headings between nodes follow), and
#: the guidance's own programme turned 2.5e-8 faster than the MC-6's 72 degrees/s, which refused it. A millionth
#: of the rate is no turn a canopy tells from its own.
TURN_RATE_SLACK = 1e-6
#: The fastest airspeed a gliding canopy is taken at, trim or full brakes [m/s], as given or as a jump's mass flies it.
MAX_AIRSPEED = 100.0
#: The heaviest reference mass of a gliding canopy [kg], as given or as a jump's weight loads it (:meth:`GlideCanopy.loaded`).
MAX_REFERENCE_MASS = 1000.0


def _said(value: float, up: bool) -> float:
    """`value` to four significant digits, rounded up (a lower bound) or down (an upper one), so the bound said holds.

    A bound of 0 or below, not finite, or too small for its step to be a float (a subnormal reference mass's
    masses, which underflow), is said as it is.
    """
    if not (math.isfinite(value) and value > 0.0):
        return value
    step = 10.0 ** (math.floor(math.log10(value)) - 3)
    if step == 0.0:
        return value
    return (math.ceil(value / step) if up else math.floor(value / step)) * step


def heading_table(programme: Any, max_turn_rate: float | None = None) -> NDArray[np.float64]:
    """A heading programme as rows ``[t, degrees]``, times increasing, none before 0 [s] (the first heading is held until the first row).

    Parameters
    ----------
    programme : float or sequence of [t, degrees]
        A constant heading [degrees from +x toward +z], or rows of the time
        [s] (a jump's since full inflation, the end of its fill; a guidance
        flight's since its start) and the heading [degrees], linear between
        rows and held before the first and after the last. Each heading is from
        ``-MAX_PROGRAMME_HEADING`` to ``MAX_PROGRAMME_HEADING``
        (:data:`MAX_PROGRAMME_HEADING`, a thousand turns either way).
    max_turn_rate : float, optional
        Largest rate of turn [degrees/s] the programme may ask for.

    Raises
    ------
    ParameterError
        Naming ``heading_programme``, if the programme is malformed or turns
        faster than `max_turn_rate`.
    """
    if is_real(programme):
        most = MAX_PROGRAMME_HEADING
        heading = check_number("heading_programme", programme, "degrees", low=-most, low_inclusive=True, high=most)
        return np.array([[0.0, heading]])
    allowed = "a heading [degrees] or rows [t, degrees] with times increasing, none before 0 [s]"
    table = number_array(programme)  # not text ("9_0" was flown as 90°), booleans or a masked row
    if table is None:
        raise ParameterError("heading_programme", f"must be {allowed}, got {shown(programme)}")
    if table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 1 or not np.all(np.isfinite(table)):
        raise ParameterError("heading_programme", f"must be {allowed}, got {shown(programme)}")
    if np.any(np.abs(table[:, 1]) > MAX_PROGRAMME_HEADING):  # 1e9 degrees failed after the solve
        k = int(np.argmax(np.abs(table[:, 1]) > MAX_PROGRAMME_HEADING))
        raise ParameterError(
            "heading_programme",
            f"headings must be from -{MAX_PROGRAMME_HEADING:g} to {MAX_PROGRAMME_HEADING:g} [degrees], "
            f"got {table[k, 1]:g} in row {k + 1}",
        )
    if table.shape[0] > MAX_PROGRAMME_ROWS:
        raise ParameterError(
            "heading_programme",
            f"has {table.shape[0]} rows, at most {MAX_PROGRAMME_ROWS} (each row is a point of the glide's solve)",
        )
    if table[0, 0] < 0.0:
        raise ParameterError("heading_programme", f"must be {allowed}: its first time is {table[0, 0]:g} s")
    if np.any(np.diff(table[:, 0]) <= 0.0):
        k = int(np.argmax(np.diff(table[:, 0]) <= 0.0)) + 1
        raise ParameterError(
            "heading_programme",
            f"must be {allowed}: row {k + 1}'s time {table[k, 0]:g} s does not follow row {k}'s, {table[k - 1, 0]:g} s",
        )
    if max_turn_rate is not None and table.shape[0] > 1:
        rates = np.abs(np.diff(table[:, 1]) / np.diff(table[:, 0]))
        if np.max(rates) > max_turn_rate * (1.0 + TURN_RATE_SLACK):
            k = int(np.argmax(rates))
            raise ParameterError(
                "heading_programme",
                f"turns at {rates[k]:.3g} degrees/s from t = {table[k, 0]:g} s, more than the canopy's "
                f"max_turn_rate of {max_turn_rate:g} degrees/s",
            )
    return table


#: The least airspeed of a gliding canopy [m/s]: far below any canopy's (5 to 25 m/s), and above where the
#: drag area's cube of the airspeed underflows.
MIN_AIRSPEED = 0.1
#: The least glide ratio of a gliding canopy [-]: below a round canopy's fitted as gliding (0.058 for the
#: synthetic logs of a round canopy, whose glide is 0), and far above where the sink rate ``V/G`` overflows
#: (a glide ratio of 1e-297 did): at most 100 m/s over it, 10 km/s.
MIN_GLIDE_RATIO = 0.01
#: The largest glide ratio of a gliding canopy, trim or full brakes [-]. Fabric wings glide little: a
#: skydiving ram-air about 3 (Meyer & Poynter, *The Skydiving Handbook*, ch. 6), a paraglider 8 to 9 for
#: the lower-rated wings (EN A, B) and up to about 11 for the best competition wings ("Glide ratio",
#: https://paraglidingabc.com/vocabulary.html; Wikipedia, *Paragliding*: about 11:1 for modern competition
#: models, against a hang glider's 15:1); 12 leaves the best paraglider a margin. The presets' jumps solve
#: up to it: the MC-6's with the report's deploy at 62.6 m/s and its 3-s fill landed at 10 and 12 (56 and
#: 71 s of solve) and failed in the inflation at 20 (after 19 s) and 30. Not every canopy changed to such
#: a glide does (docs/gliding_jump.md, the opening): a wing opened at free-fall speed ``U`` lifts about
#: ``(U/u_0)²`` times the weight while its drag is ``1/E`` of that, so the MC-6's slow trim (3.8 m/s at
#: 80 kg) opened at once fails from 9 on (it lands at 7 and 8; filled in 1 to 3 s it lands at 12).
MAX_GLIDE_RATIO = 12.0


#: The words of a jump's mass refused for the masses a gliding canopy flies (:meth:`GlideCanopy.loaded`), by which
#: the callers that set the canopy, not the mass, are named (:func:`~paratrooper.scenario.file.default_mass_left_out`).
MASS_RANGE_OF = "for the glide canopy"


@dataclass(frozen=True)
class GlideCanopy(CachedState, Canopy):
    """A steerable canopy flown at its trim point, with optional brakes.

    Parameters
    ----------
    airspeed : float
        Horizontal airspeed with the brakes off, at `reference_density` [m/s].
    glide_ratio : float
        Horizontal over vertical air-relative speed with the brakes off,
        :data:`MIN_GLIDE_RATIO` to :data:`MAX_GLIDE_RATIO` [-].
    max_turn_rate : float
        Largest rate of turn [degrees/s]; ``360/max_turn_rate`` is the time
        of a full turn.
    reference_density : float
        Air density at which `airspeed` (and `brake_airspeed`) are given [kg/m³].
    roll_time : float
        Time the canopy takes from straight flight to its full turn rate [s];
        0 (the default) lets the turn rate change at once. A limit of the
        guidance (:func:`paratrooper.guide`), which changes the turn rate
        no faster; :func:`paratrooper.simulate` flies a heading programme's
        turn rates as given (the command line refuses ``--roll-time`` there).
    brakes : float
        Brake setting from 0 (off) to 1 (full brakes) [-].
    brake_airspeed : float or None
        Horizontal airspeed at full brakes, at `reference_density` [m/s];
        None for a canopy without brakes (then `brakes` must be 0).
    brake_glide_ratio : float or None
        Glide ratio at full brakes, in the range of `glide_ratio` [-]; given
        with `brake_airspeed`.
    name : str
        A label for messages and outputs.
    reference_mass : float
        Suspended mass (jumper and equipment) for which the speeds are given
        [kg]; a jump of another mass flies at ``sqrt(m/m_ref)`` times them.
        Only a jump uses it (:attr:`drag`); the guidance flies the speeds as given.
    heading_programme : float or tuple of (t, degrees)
        What the jumper flies in a simulated jump: a constant heading
        [degrees from +x toward +z], or rows of the time since full
        inflation (the end of the fill) [s] and the heading [degrees], linear between rows
        (:func:`heading_table`); at most `max_turn_rate`. The guidance finds
        its own programme and does not use it.
    fill_time : float
        Time the canopy takes to inflate, from line stretch (the deploy) to
        full flight [s], 0 to 60; 0 (the default) opens it at once. Each
        preset has its own (see the presets). A jump flies the heading
        programme from the end of the fill (see the Notes).
    added_mass : float
        0: the quasi-steady glide carries no added air mass [kg].

    Notes
    -----
    In steady gliding flight lift and drag balance the weight, so the
    dynamic pressure ``½ρv²`` is fixed by the wing loading and the trim
    lift coefficient: at another density the speeds scale as

    .. math::

        V(ρ) = V_0\\sqrt{ρ_0/ρ}, \\qquad s(ρ) = s_0\\sqrt{ρ_0/ρ},

    with the glide ratio unchanged [1]_. The brakes interpolate the speed
    polar linearly between the trim point ``(V_0, V_0/E_0)`` and the full
    brake point ``(V_b, V_b/E_b)``: ``V = V_0 + b(V_b − V_0)``,
    ``s = s_0 + b(s_b − s_0)``.

    The model is quasi-steady: the canopy reaches its trim speeds at once,
    and a turn does not change the sink rate (a real canopy sinks faster in
    a turn [2]_). Both are fair for guidance over minutes, not for the last
    seconds of a landing flare.

    In a jump the canopy is a lift and a drag on the point mass: with
    ``u_0 = sqrt(V² + s²)`` the trim airspeed at ``ρ_0`` and ``W_0 = m_ref·g_0``,

    .. math::

        C_D S = \\frac{2 W_0 s}{ρ_0 u_0^3}, \\qquad C_L S = E\\,C_D S,

    so that the drag ``½ρ C_D S u²`` along the air-relative velocity and
    the lift ``½ρ C_L S u²`` across it balance the weight at the trim point
    (drag over lift is ``s/V``, the glide angle); a mass ``m`` then trims at
    ``sqrt(m/m_ref)`` times the speeds, as a heavier wing loading does.

    During the fill, ``s`` seconds after the deploy, the drag area grows from
    the free fall's to the canopy's and the lift grows with it, both by the
    round canopy's inflation fraction ``f(s) = (s/t_f)^j``
    (:func:`~paratrooper.physics.canopy.inflation_fraction`, Pflanz's law
    with ``j = 2`` [3]_):

    .. math::

        (C_D S)(s) = (C_D S)_{ff} + f(s)\\,[C_D S - (C_D S)_{ff}], \\qquad
        (C_L S)(s) = f(s)\\,E\\,C_D S,

    so the force is the free fall's at the deploy and the gliding canopy's
    at ``s = t_f``. Drag and lift grow together because a slider keeps the
    canopy's spreading (its drag area) in step with the pressurisation of
    its cells (its airfoil, hence its lift) [4]_ [5]_. The jumper does not
    steer while the canopy fills: the heading is held at the programme's
    first heading, whose clock starts at full inflation, where the canopy
    first flies as a wing (and where the guidance starts, at its trim point).

    References
    ----------
    .. [1] Anderson, J. D. (1999). *Aircraft Performance and Design*.
       McGraw-Hill, section 5.5 (gliding flight: the equilibrium glide
       speed varies as ``sqrt(2W/(ρ S C_L))`` at a given glide angle).
    .. [2] Meyer, J., & Poynter, D. *The Skydiving Handbook*, chapter 6,
       Canopy Performance (descent rate increases in a turn).
    .. [3] Knacke, T. W. (1992). *Parachute Recovery Systems Design
       Manual*, NWC TP 6575. Para Publishing, ISBN 0-915516-85-3.
       Pflanz's method, Fig. 5-51, p. 5-59.
    .. [4] Potvin, J., Peek, G., & Brocato, B. (2001). Modeling the
       inflation of ram-air parachutes reefed with sliders. *Journal of
       Aircraft* 38(5), 818–827 (sliders delay the canopy-spreading stage
       of the inflation). http://pcprg.com/ipms.htm
    .. [5] "Why your canopy is slapping you around", dropzone.com (a
       ram-air opening is cell inflation and bottom-skin spreading; the
       slider syncs the two).
       https://www.dropzone.com/articles/gear/why-your-canopy-is-slapping-you-around-r1002/
    """

    airspeed: float
    glide_ratio: float
    max_turn_rate: float
    reference_density: float = SEA_LEVEL_DENSITY
    roll_time: float = 0.0
    brakes: float = 0.0
    brake_airspeed: float | None = None
    brake_glide_ratio: float | None = None
    name: str = "glide"
    reference_mass: float = 80.0
    heading_programme: Any = 0.0
    fill_time: float = 0.0
    added_mass: float = 0.0

    kind: ClassVar[str] = "glide"

    def __post_init__(self) -> None:
        def number(name: str, unit: str, **limits: Any) -> None:
            set_number(self, name, unit, **limits)

        # no canopy flies at under 0.1 m/s, and below it the drag area's u³ underflows to 0 (1e-112 m/s did)
        number("airspeed", "m/s", low=MIN_AIRSPEED, low_inclusive=True, high=MAX_AIRSPEED)
        number("glide_ratio", "-", low=MIN_GLIDE_RATIO, low_inclusive=True, high=MAX_GLIDE_RATIO)
        number("max_turn_rate", "degrees/s", low=0.0, high=720.0)
        # an air's density, by the air density's range: 5e-324 took a glide ratio of inf, named glide_ratio
        object.__setattr__(
            self, "reference_density", check_limited("reference_density", self.reference_density, key="air_density")
        )
        number("roll_time", "s", low=0.0, low_inclusive=True, high=60.0)
        number("brakes", "-", low=0.0, low_inclusive=True, high=1.0)
        if (self.brake_airspeed is None) != (self.brake_glide_ratio is None):
            missing = "brake_glide_ratio" if self.brake_glide_ratio is None else "brake_airspeed"
            raise ParameterError(missing, "brake_airspeed and brake_glide_ratio go together: give both")
        if self.brake_airspeed is not None:
            number("brake_airspeed", "m/s", low=MIN_AIRSPEED, low_inclusive=True, high=MAX_AIRSPEED)
            number("brake_glide_ratio", "-", low=MIN_GLIDE_RATIO, low_inclusive=True, high=MAX_GLIDE_RATIO)
            if self.brake_airspeed > self.airspeed:
                # brakes pull the trailing edge down: more drag, a slower flight (a faster full-brake point
                # flew an MC-6 4.8 km where it glides 1.3 km)
                raise ParameterError(
                    "brake_airspeed",
                    f"must be at most the trim airspeed ({self.airspeed:g} m/s): brakes slow a canopy, got "
                    f"{self.brake_airspeed:g} m/s",
                )
        elif self.brakes != 0.0:
            raise ParameterError("brakes", "needs the full-brake point: give brake_airspeed and brake_glide_ratio")
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", f"must be a non-empty string, got {shown(self.name)}")
        number("reference_mass", "kg", low=0.0, high=MAX_REFERENCE_MASS)
        table = heading_table(self.heading_programme, self.max_turn_rate)
        constant = table.shape[0] == 1 and table[0, 0] == 0.0 and not isinstance(self.heading_programme, (list, tuple))
        programme = float(table[0, 1]) if constant else tuple((float(t), float(h)) for t, h in table)
        object.__setattr__(self, "heading_programme", programme)
        if isinstance(self.fill_time, str):
            # Knacke's estimate is a round canopy's, from its diameter
            raise ParameterError(
                "fill_time",
                f"must be a number of seconds (0, or 0.1 to {MAX_FILL_TIME:g}) for a gliding canopy, got {self.fill_time!r}",
            )
        object.__setattr__(self, "fill_time", float(fill_setting(self.fill_time, auto=False)))
        if self.added_mass != 0.0 or isinstance(self.added_mass, bool):
            raise ParameterError("added_mass", f"must be 0 for a gliding canopy, got {self.added_mass!r}")
        object.__setattr__(self, "added_mass", 0.0)

    @functools.cached_property
    def heading(self) -> NDArray[np.float64]:
        """The heading programme as rows ``[t, degrees]`` (one row for a constant heading), read-only."""
        # kept: scipy's flight of a guided canopy reads it at every evaluation of its rates, and checking
        # the programme each time was a quarter of a guidance's time
        table = heading_table(self.heading_programme)
        table.setflags(write=False)
        return table

    def turned(self, degrees: float) -> GlideCanopy:
        """The canopy with every heading of its programme turned by `degrees` (from +x toward +z).

        The same flight seen in axes turned by ``-degrees``: a plan's still-air
        twin leaves along the air-relative exit velocity, and its canopy must
        fly the headings the windy jump's flies, not theirs turned by the crab.
        """
        programme = self.heading_programme
        if isinstance(programme, tuple):
            return self.with_(heading_programme=tuple((t, h + degrees) for t, h in programme))
        return self.with_(heading_programme=float(programme) + degrees)

    @property
    def drag(self) -> DragArea:
        """Drag area ``C_D·S`` of the canopy and jumper [m²] (see the Notes)."""
        v, s = self.trim
        u3 = math.hypot(v, s) ** 3
        weight = self.reference_mass * STANDARD_GRAVITY
        return DragArea(2.0 * weight * s / (self.reference_density * u3), parameter="glide_ratio")

    @property
    def lift_to_drag(self) -> float:
        """Lift over drag at the brake setting, the glide ratio ``V/s`` of :attr:`trim` [-]."""
        v, s = self.trim
        return v / s

    @classmethod
    def from_value(cls, value: Any) -> GlideCanopy:
        """A canopy from a preset's name, a table of fields (``preset`` and changes to it), or a canopy.

        The layout of a scenario's ``glide_canopy`` (``"mc6"``, or a table
        with ``preset = "ram-air"``, ``max_turn_rate = 30``, ...).
        """
        if isinstance(value, GlideCanopy):
            return value
        if isinstance(value, str):
            if value not in PRESETS:
                raise ParameterError("glide_canopy", f"must be one of {', '.join(PRESETS)} or a table, got {value!r}")
            return PRESETS[value]
        if not isinstance(value, dict):
            raise ParameterError("glide_canopy", f"must be a preset's name or a table of its fields, got {value!r}")
        fields = dict(value)
        known = {f.name for f in dataclasses.fields(cls)} | {"preset"}
        unknown = sorted(set(fields) - known)
        if unknown:
            raise ParameterError(
                f"glide_canopy.{unknown[0]}", f"is not a gliding canopy's field; {known_names(unknown[0], known)}"
            )
        preset = fields.pop("preset", None)
        if preset is not None:
            if not isinstance(preset, str) or preset not in PRESETS:
                # the value is already in a table: the key at fault is the preset, whose only choices are names
                raise ParameterError("glide_canopy.preset", f"must be one of {', '.join(PRESETS)}, got {shown(preset)}")
            return PRESETS[preset].with_(**fields)
        for name in ("airspeed", "glide_ratio", "max_turn_rate"):
            if name not in fields:
                raise ParameterError(f"glide_canopy.{name}", f"is needed (or give a preset: {', '.join(PRESETS)})")
        return cls(**fields)

    @property
    def sink_rate(self) -> float:
        """Sink rate with the brakes off at `reference_density` [m/s]: ``V_0/E_0``."""
        return self.airspeed / self.glide_ratio

    @property
    def trim(self) -> tuple[float, float]:
        """Horizontal airspeed and sink rate at the brake setting, at `reference_density` [m/s]."""
        if self.brake_airspeed is None or self.brake_glide_ratio is None or self.brakes == 0.0:
            return self.airspeed, self.sink_rate
        b = self.brakes
        sink_b = self.brake_airspeed / self.brake_glide_ratio
        return self.airspeed + b * (self.brake_airspeed - self.airspeed), self.sink_rate + b * (sink_b - self.sink_rate)

    @property
    def turn_rate(self) -> float:
        """`max_turn_rate` in radians per second [rad/s]."""
        return math.radians(self.max_turn_rate)

    def speeds(self, density: Any) -> tuple[Any, Any]:
        """Horizontal airspeed and sink rate [m/s] at air `density` [kg/m³] (numbers or arrays).

        ``V = V_b·sqrt(ρ_0/ρ)`` and ``s = s_b·sqrt(ρ_0/ρ)``, ``(V_b, s_b)`` being :attr:`trim`.
        """
        scale = np.sqrt(self.reference_density / np.asarray(density, dtype=float))
        v, s = self.trim
        if scale.ndim == 0:
            return v * float(scale), s * float(scale)
        return v * scale, s * scale

    def declare(self, m: Any, density: Any) -> tuple[Any, Any]:
        """GEKKO expressions of the airspeed and sink rate for a `density` expression (or a number)."""
        v, s = self.trim
        if is_real(density):
            return self.speeds(float(density))
        scale = m.Intermediate(m.sqrt(self.reference_density / density))
        return v * scale, s * scale

    def loaded(self, mass: float, gravity: float) -> GlideCanopy:
        """The canopy as a jumper of `mass` [kg] flies it under `gravity` [m/s²]: speeds ``sqrt(m·g/(m_ref·g_0))`` times.

        The same drag area and lift (:attr:`drag`), so the same canopy in a
        jump; its speeds are those the guidance then flies. The speeds are
        rated for `reference_mass` under standard gravity ``g_0``
        (:data:`~paratrooper.physics.atmosphere.STANDARD_GRAVITY`, as a
        canopy's rating is), while a jump flies under its own `gravity` (the
        report's 9.81 m/s² by default): the loaded canopy's reference mass is
        the jump's weight over ``g_0``, ``m·g/g_0``. The jump (its
        ``__post_init__``) and a result's steady descent both load the canopy
        here, so they refuse the same masses.

        Raises
        ------
        ParameterError
            Naming ``mass``, with the masses this canopy flies under
            `gravity`, for a loaded canopy faster than :data:`MAX_AIRSPEED`,
            slower than :data:`MIN_AIRSPEED` or heavier than
            :data:`MAX_REFERENCE_MASS`.
        """
        mass = check_number("mass", mass, "kg", low=0.0)
        weight = mass * check_number("gravity", gravity, "m/s²", low=0.0)
        rated = self.reference_mass * STANDARD_GRAVITY
        k = math.sqrt(weight / rated)
        slowest = self.airspeed if self.brake_airspeed is None else self.brake_airspeed
        if not (
            MIN_AIRSPEED <= k * slowest
            and k * self.airspeed <= MAX_AIRSPEED
            and weight <= MAX_REFERENCE_MASS * STANDARD_GRAVITY
        ):
            # the loaded canopy's own checks named reference_mass (a key never typed, g-scaled) or airspeed,
            # after the solve; the bounds are the jump's mass, which the speeds scale as sqrt(m)
            low = (MIN_AIRSPEED / slowest) ** 2 * rated / gravity
            high = min((MAX_AIRSPEED / self.airspeed) ** 2 * rated, MAX_REFERENCE_MASS * STANDARD_GRAVITY) / gravity
            raise ParameterError(
                "mass",
                f"must be from {_said(low, up=True):g} to {_said(high, up=False):g} kg {MASS_RANGE_OF} "
                f"{self.name!r}, got {mass:g} kg: its speeds ({self.airspeed:g} m/s at reference_mass "
                f"{self.reference_mass:g} kg) scale as sqrt(mass/reference_mass), to at most {MAX_AIRSPEED:g} m/s, "
                f"and it carries at most {MAX_REFERENCE_MASS:g} kg",
            )
        brake = None if self.brake_airspeed is None else k * self.brake_airspeed
        return self.with_(airspeed=k * self.airspeed, brake_airspeed=brake, reference_mass=weight / STANDARD_GRAVITY)

    def steady_descent(self, mass: float, gravity: float, density: float) -> float:
        """The sink rate [m/s] in steady gliding flight of `mass` [kg] under `gravity` [m/s²] in air of `density` [kg/m³].

        The trim point's sink at the brake setting, scaled by
        ``sqrt(m·g/(m_ref·g₀))`` for the wing loading (:meth:`loaded`) and by
        ``sqrt(ρ_0/ρ)`` for the density (:meth:`speeds`): lift and drag
        together balance the weight, so a glide's sink is not the drag-only
        ``sqrt(m·g/c)`` of a round canopy.
        """
        density = check_number("density", density, "kg/m³", low=0.0)
        return float(self.loaded(mass, gravity).speeds(density)[1])

    def with_(self, **changes: Any) -> GlideCanopy:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The fields as plain values (a table programme as lists)."""
        data = dataclasses.asdict(self)
        if isinstance(self.heading_programme, tuple):
            data["heading_programme"] = [list(row) for row in self.heading_programme]
        return data


#: Fill time of the presets [s]: an assumption, not a cited number. No
#: source found gives the time from line stretch to full inflation of
#: either canopy. What bounds it: a static-line opening is counted as 4 s
#: from the exit for the T-10 and 6 s for the T-11 (Army Times, 2009), the
#: fall to line stretch included; seven openings in the package's FlySight
#: logs of skydives last 1.8 to 4.8 s from the first deceleration to canopy
#: flight (measured, docs/guidance.md), the slowing after full inflation
#: included.
ASSUMED_FILL_TIME = 3.0

#: The heaviest all-up mass an MC-6 is taken to carry [kg]: 400 lb, the capacity of the T-11-series
#: harness the MC-6 system uses (Army Times, 2009; the TM read gives no weights).
MC6_HEAVIEST = 400.0 * POUND

#: An MC-6-like round steerable canopy. US Army TM 10-1670-327-23&P (MC-6
#: Personnel Parachute System, Theory of Operation): a forward speed of 10
#: knots, a rate of descent of 14.5 to 18.5 ft/s with the jumper's total weight
#: and the drop altitude, and a full 360-degree turn in 5 seconds. The TM gives
#: no weights: the heaviest jumper (:data:`MC6_HEAVIEST`) is put at the top of
#: the range, 18.5 ft/s in sea-level air, so that the sink rate here, the middle
#: of the range (16.5 ft/s), holds at ``MC6_HEAVIEST·(16.5/18.5)²`` = 144.3 kg
#: (its reference mass) and the bottom, 14.5 ft/s, at 111.5 kg: one drag area
#: spans the TM's range over 111-181 kg at sea level
#: (:data:`paratrooper.physics.presets.SOURCES`). The forward speed is taken at
#: the reference mass. Its fill time is :data:`ASSUMED_FILL_TIME`.
MC6 = GlideCanopy(
    airspeed=10.0 * KNOT,
    glide_ratio=(10.0 * KNOT) / (16.5 * FOOT),
    max_turn_rate=360.0 / 5.0,
    name="MC-6",
    reference_mass=MC6_HEAVIEST * (16.5 / 18.5) ** 2,
    fill_time=ASSUMED_FILL_TIME,
)

#: A student-size ram-air canopy in full flight. Meyer & Poynter, *The
#: Skydiving Handbook*, chapter 6 (Canopy Performance): about 20 mph forward
#: and a 3 to 1 glide ratio with the toggles up. Its turn rate, 45 degrees/s
#: (a full turn in 8 s), lies inside the ground-track turn rates sustained
#: for 3 s in five FlySight logs of ram-air canopy flights, 31 to 62
#: degrees/s (measured; see docs/guidance.md): a rate jumpers do fly.
#: Its fill time is :data:`ASSUMED_FILL_TIME`.
RAM_AIR = GlideCanopy(
    airspeed=20.0 * MPH,
    glide_ratio=3.0,
    max_turn_rate=45.0,
    name="ram-air",
    fill_time=ASSUMED_FILL_TIME,
)

#: A sport ram-air canopy, set from the canopy fits of the shared FlySight logs: the median airspeed
#: (14.83 m/s at sea level), glide ratio (2.61) and turn rate held for 3 s (27 degrees/s: what the
#: jumpers flew, not the canopy's limit) of six skydives' canopy flights, whose fits range over
#: 12.98-18.20 m/s and 2.20-2.68 (``python scripts/sport_canopy.py``; docs/validation.md). Not tuned
#: to any one log. The jumpers' masses are not known: the speeds are taken at 80 kg. Its fill time
#: is :data:`ASSUMED_FILL_TIME`.
SPORT = GlideCanopy(
    airspeed=14.83,
    glide_ratio=2.61,
    max_turn_rate=27.0,
    name="sport ram-air (median of the shared logs' fits)",
    reference_mass=80.0,
    fill_time=ASSUMED_FILL_TIME,
)

#: The presets by name, for the command line and scenario files.
PRESETS: dict[str, GlideCanopy] = {"mc6": MC6, "ram-air": RAM_AIR, "sport": SPORT}
