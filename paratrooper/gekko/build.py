"""GEKKO models of a jump: one phase with its drag law, or the report's whole jump.

:func:`build_model` declares one phase of a jump (free fall, inflation or
open canopy) from a start state; :func:`build_report_model` declares the
whole jump in one model with the drag a parameter at each grid time, as the
report's code does. Both only declare variables, parameters and equations
(through :func:`paratrooper.physics.equations.declare_motion`); solving is
:func:`paratrooper.solve`, and a model may be solved, changed and solved
again until it is closed.

The drag laws of the phases are small frozen values (:class:`SteadyDrag`,
:class:`InflationDrag`, :class:`ScheduledDrag`) that declare their
coefficient on a model and evaluate it in numpy, so the runner's rows at
events use the same law as the solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, Protocol

import numpy as np
from gekko import GEKKO
from numpy.typing import ArrayLike

from paratrooper.errors import ParameterError
from paratrooper.gekko.session import GekkoSession
from paratrooper.gekko.settings import Settings, chosen_settings
from paratrooper.physics.algebra import plus, times
from paratrooper.physics.atmosphere import SPLINE_SPACING as SPLINE_SPACING  # where the fit and guide take it
from paratrooper.physics.atmosphere import jump_density
from paratrooper.physics.equations import declare_motion
from paratrooper.physics.gravity import declare_gravity
from paratrooper.physics.predict import predict_altitudes
from paratrooper.physics.state import State
from paratrooper.scenario.jump import Jump
from paratrooper.validation import (
    LIMITS,
    MAX_GRID_POINTS,
    check_kind,
    check_limited,
    check_number,
    check_rows,
    check_switch,
    kind_shown,
    number_array,
    shown,
)

PHASES: tuple[str, ...] = ("freefall", "inflation", "open")


@dataclass
class Shared:
    """What the pieces of one model declare once and share, kept here and not on the GEKKO model.

    Attributes
    ----------
    time_scale : GEKKO Var or None
        With a free end, the duration ``T`` [s] (``dt/dτ = T``); None on a model in seconds.
    density : GEKKO quantity or None
        The air density [kg/m³], once declared.
    fraction : GEKKO Intermediate or None
        The inflation's drag-area fraction, once declared.
    lift : GEKKO Intermediate or None
        A gliding canopy's lift coefficient while it inflates [kg/m].
    air_layers : numpy.ndarray or None
        For a grid with a point at every row of the atmosphere table the
        solution crosses: an altitude inside each element's layer [m]
        (``build_model``'s `air_layers`).
    """

    time_scale: Any = None
    density: Any = None
    fraction: Any = None
    lift: Any = None
    air_layers: Any = None


class DragLaw(Protocol):
    """What a phase's drag law provides to the model builder and the runner."""

    @property
    def name(self) -> str:
        """The phase's name."""
        ...

    @property
    def knots(self) -> tuple[float, ...]:
        """Times [s] that must be grid points (where the law changes abruptly)."""
        ...

    @property
    def length(self) -> float:
        """How long the law applies from its start [s] (``math.inf``: until an event)."""
        ...

    def declare(self, m: GEKKO, jump: Jump, y: Any, start: State, time: np.ndarray, shared: Shared) -> Any:
        """The lumped drag coefficient [kg/m] as a GEKKO quantity on `m` (`shared`: the model's shared pieces)."""
        ...

    def added_mass(self, m: GEKKO, jump: Jump, y: Any, start: State, shared: Shared) -> Any:
        """The canopy's added air mass [kg] on `m` (0.0 where there is none)."""
        ...

    def added_mass_value(self, jump: Jump, t: float, y: float) -> float:
        """The same added mass [kg] at time `t` [s] and altitude `y` [m], in plain floats."""
        ...

    def value(self, jump: Jump, t: float, y: float) -> float:
        """The lumped drag coefficient [kg/m] at time `t` [s] and altitude `y` [m]."""
        ...

    def ground_drag(self, jump: Jump) -> float:
        """The coefficient [kg/m] that sets the phase's time scales, in the densest air of the jump."""
        ...

    def canopy_out(self, t: np.ndarray) -> np.ndarray:
        """Which of the times `t` [s] are after the deploy (where the opening load is taken)."""
        ...


def _terms(jump: Jump, phase: str) -> tuple[float, float]:
    """``(A, B)`` of the phase's drag ``c = A + B·ρ`` (see :meth:`Jump.drag_terms`)."""
    return jump.drag_terms(phase)


def _open_added_mass(m: GEKKO, jump: Jump, y: Any, start: State, growth: Any, shared: Shared) -> Any:
    """The open canopy's added mass ``(A + B·ρ)`` times `growth` on `m` [kg], 0.0 if it has none."""
    a, b = jump.added_mass_terms()
    if a == 0.0 and b == 0.0:
        return 0.0
    full = plus(a, b * _density(m, jump, y, start, shared)) if b else a
    return m.Intermediate(times(full, growth))


def _open_added_mass_value(jump: Jump, y: float, growth: float) -> float:
    """:func:`_open_added_mass` in plain floats at altitude `y` [m] [kg]."""
    a, b = jump.added_mass_terms()
    return (a + b * jump_density(jump, y)) * growth if a or b else 0.0


def _density(m: GEKKO, jump: Jump, y: Any, start: State, shared: Shared) -> Any:
    """Air density [kg/m³] on the model, declared by the jump's atmosphere, once per model.

    A number, the closed form of an ICAO layer, a spline in `y`, or a table's law in each element's layer. The
    jumper never climbs, so the model's altitudes lie between the start and
    the ground (less a margin: a phase is solved past its event).
    """
    if shared.density is None:
        span = (jump.ground_elevation - 2000.0, start.y + 500.0)
        guess = jump_density(jump, start.y)
        shared.density = jump.air.declare(m, y, span=span, guess=guess, layers=shared.air_layers)
    return shared.density


@dataclass(frozen=True)
class SteadyDrag:
    """The drag of free fall or of the open canopy: ``c = A + B·ρ(y)``.

    Parameters
    ----------
    name : {"freefall", "open"}
        The phase.
    """

    name: str
    knots: tuple[float, ...] = ()
    length: float = math.inf

    def __post_init__(self) -> None:
        if self.name not in ("freefall", "open"):
            raise ParameterError("phase", f"a steady drag law is 'freefall' or 'open', got {self.name!r}")

    def declare(self, m: GEKKO, jump: Jump, y: Any, start: State, time: np.ndarray, shared: Shared) -> Any:
        a, b = _terms(jump, self.name)
        if b == 0.0:
            return m.Const(value=a)
        return m.Intermediate(plus(a, b * _density(m, jump, y, start, shared)))

    def added_mass(self, m: GEKKO, jump: Jump, y: Any, start: State, shared: Shared) -> Any:
        if self.name == "freefall":
            return 0.0
        return _open_added_mass(m, jump, y, start, 1.0, shared)

    def added_mass_value(self, jump: Jump, t: float, y: float) -> float:
        return 0.0 if self.name == "freefall" else _open_added_mass_value(jump, y, 1.0)

    def value(self, jump: Jump, t: float, y: float) -> float:
        return jump.drag_coefficient(self.name, jump_density(jump, y))

    def ground_drag(self, jump: Jump) -> float:
        return jump.drag_coefficient(self.name, jump_density(jump, jump.ground_elevation))

    def canopy_out(self, t: np.ndarray) -> np.ndarray:
        return np.full(np.shape(t), self.name == "open")


def fill_time_at(jump: Jump, state: State) -> float:
    """The canopy's fill time [s] for a deploy in `state`.

    ``jump.canopy.fill_time`` when it is a number; for ``"auto"``, Knacke's
    ``t_f = n·D_0/v`` (:func:`paratrooper.physics.canopy.fill_time`) with
    ``v`` the speed relative to the air at line stretch, not over the ground.
    """
    if jump.canopy.fill_time != "auto":
        return float(jump.canopy.fill_time)
    from paratrooper.physics.canopy import fill_time
    from paratrooper.physics.wind import wind_at

    if jump.flat["canopy_diameter"] is None:
        raise ParameterError("fill_time", "'auto' needs the canopy size: give canopy_diameter and canopy_cd")
    wx, wz = (float(w) for w in wind_at(jump, state.y))
    airspeed = math.sqrt((state.vx - wx) ** 2 + state.vy**2 + (state.vz - wz) ** 2)
    return fill_time(jump.flat["canopy_diameter"], airspeed)


@dataclass(frozen=True)
class InflationDrag:
    """The drag of a canopy inflating from `deploy` [s] over `fill` [s].

    ``A`` and ``B`` of ``c = A + B·ρ`` grow from their free-fall to their open
    values as :func:`paratrooper.physics.canopy.inflation_fraction` of the
    time since deploy.
    """

    deploy: float
    fill: float
    name: str = "inflation"
    knots: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fill) and self.fill > 0.0):
            raise ParameterError("fill_time", f"inflation needs a fill time > 0 [s], got {self.fill!r}")

    @classmethod
    def at(cls, jump: Jump, deploy: State) -> InflationDrag:
        """The inflation after a deploy in state `deploy` (fill time from :func:`fill_time_at`)."""
        return cls(deploy=deploy.t, fill=fill_time_at(jump, deploy))

    @property
    def length(self) -> float:
        return self.fill

    def _fraction(self, t: Any) -> Any:
        from paratrooper.physics.canopy import INFLATION_EXPONENT

        return ((t - self.deploy) / self.fill) ** INFLATION_EXPONENT

    def declared_fraction(self, m: GEKKO, start: State, shared: Shared) -> Any:
        """The drag-area fraction on `m`, on a clock declared once per model (scaled with a free end)."""
        if shared.fraction is None:
            clock = m.Var(value=start.t)
            scale = shared.time_scale
            m.Equation(clock.dt() == (1 if scale is None else scale))
            shared.fraction = m.Intermediate(self._fraction(clock))
        return shared.fraction

    def added_mass(self, m: GEKKO, jump: Jump, y: Any, start: State, shared: Shared) -> Any:
        # a hemisphere's volume grows as the 3/2 power of its area
        return _open_added_mass(m, jump, y, start, self.declared_fraction(m, start, shared) ** 1.5, shared)

    def added_mass_value(self, jump: Jump, t: float, y: float) -> float:
        from paratrooper.physics.canopy import inflation_fraction

        return _open_added_mass_value(jump, y, float(inflation_fraction(t - self.deploy, self.fill)) ** 1.5)

    def declare(self, m: GEKKO, jump: Jump, y: Any, start: State, time: np.ndarray, shared: Shared) -> Any:
        (a0, b0), (a1, b1) = _terms(jump, "freefall"), _terms(jump, "open")
        fraction = self.declared_fraction(m, start, shared)
        a = plus(a0, (a1 - a0) * fraction)
        if b0 == 0.0 and b1 == 0.0:
            return m.Intermediate(a)
        return m.Intermediate(plus(a, plus(b0, (b1 - b0) * fraction) * _density(m, jump, y, start, shared)))

    def value(self, jump: Jump, t: float, y: float) -> float:
        from paratrooper.physics.canopy import inflation_fraction

        f = float(inflation_fraction(t - self.deploy, self.fill))
        rho = jump_density(jump, y)
        free, full = jump.drag_coefficient("freefall", rho), jump.drag_coefficient("open", rho)
        return free + (full - free) * f

    def ground_drag(self, jump: Jump) -> float:
        return jump.drag_coefficient("open", jump_density(jump, jump.ground_elevation))

    def canopy_out(self, t: np.ndarray) -> np.ndarray:
        return np.ones(np.shape(t), dtype=bool)


@dataclass(frozen=True)
class ScheduledDrag:
    """A lumped drag coefficient given at each grid time, as the report's code has it.

    GEKKO interpolates a parameter between grid points, so a step in the
    schedule is smeared over the element where it lies; the report's step
    (``c_freefall`` up to and including the deploy instant) is smeared over
    the element after it.

    Parameters
    ----------
    time : tuple of float
        The grid times [s].
    drag : tuple of float
        The coefficient at each of them [kg/m].
    deploy : float or None
        The deploy instant [s], a grid point (None: no deploy).
    """

    time: tuple[float, ...]
    drag: tuple[float, ...]
    deploy: float | None = None
    name: str = "report"
    length: float = math.inf

    @classmethod
    def report_step(cls, jump: Jump, time: ArrayLike) -> ScheduledDrag:
        """The report's schedule on `time`: ``c_freefall`` for ``t <= deploy_time``, ``c_open`` after."""
        if jump.flat["drag_freefall"] is None or jump.flat["drag_open"] is None or jump.flat["deploy_time"] is None:
            raise ParameterError(
                "drag", "the report's drag schedule needs drag_freefall, drag_open and deploy_time; give drag"
            )
        t = np.asarray(time, dtype=float)
        drag = np.where(t <= jump.flat["deploy_time"], jump.flat["drag_freefall"], jump.flat["drag_open"])
        return cls(tuple(t.tolist()), tuple(drag.tolist()), jump.flat["deploy_time"])

    @property
    def knots(self) -> tuple[float, ...]:
        return () if self.deploy is None else (self.deploy,)

    def declare(self, m: GEKKO, jump: Jump, y: Any, start: State, time: np.ndarray, shared: Shared) -> Any:
        return m.Param(value=np.interp(time, self.time, self.drag))

    def added_mass(self, m: GEKKO, jump: Jump, y: Any, start: State, shared: Shared) -> Any:
        return 0.0  # the report's lumped canopy has no size

    def added_mass_value(self, jump: Jump, t: float, y: float) -> float:
        return 0.0

    def value(self, jump: Jump, t: float, y: float) -> float:
        return float(np.interp(t, self.time, self.drag))

    def ground_drag(self, jump: Jump) -> float:
        # the slowest descent of the schedule: the time estimate to the ground is the longest
        return max(self.drag)

    def canopy_out(self, t: np.ndarray) -> np.ndarray:
        if self.deploy is None:
            return np.zeros(np.shape(t), dtype=bool)
        return np.asarray(t) > self.deploy


def phase_law(jump: Jump, phase: str, start: State) -> DragLaw:
    """The drag law of a phase by name; an inflation starts at `start` (its deploy)."""
    if phase == "inflation":
        return InflationDrag.at(jump, start)
    if phase in ("freefall", "open"):
        return SteadyDrag(phase)
    raise ParameterError("phase", f"must be one of {', '.join(PHASES)}, got {phase!r}")


@dataclass
class JumpModel:
    """A GEKKO model of a jump, with named handles on its variables.

    A notebook user may inspect it, change values or options (``model.mass.value
    = 90``, ``model.gekko.options.NODES = 3``, new equations on ``model.gekko``),
    solve it with :func:`paratrooper.solve`, change a value and solve it
    again: each solve starts from the last one's answer, over the same
    horizon. The discretisation (``NODES``, the grid) is fixed by the first
    solve; to change it, build a new model. GEKKO keeps a run folder for the
    model from when it is made and never removes it: :meth:`close` does, and
    so does leaving a ``with`` block; a model never closed has it removed when
    its GEKKO object is collected, or at the latest when the interpreter exits
    (:class:`~paratrooper.gekko.session.GekkoSession`).

    Attributes
    ----------
    gekko : GEKKO
        The model (always local, ``remote=False``).
    session : GekkoSession
        Its session (:mod:`paratrooper.gekko.session`): the folder, the options, the solve.
    jump : Jump
        The jump it was built from.
    settings : Settings
        The numerical settings it was declared with.
    law : DragLaw
        The drag law of the phase (or the report's schedule).
    x, y, vx, vy, v, Fx, Fy
        Position [m], velocity [m/s], speed [m/s] and drag-plus-gravity force
        components [N]; ``v`` is None for a model built with ``speed=False``.
    mass, gravity : GEKKO Const
        Mass [kg] and gravitational acceleration [m/s²]; set ``.value`` to change them.
    drag : GEKKO quantity
        The lumped drag coefficient [kg/m]: a ``Param`` at each grid time for
        the report's model, an expression of altitude and time otherwise.
    output : ndarray of int
        Indices of the output samples in ``gekko.time``.
    deploy : int or None
        Index of the deploy instant in ``gekko.time`` (the report's model).
    z, vz, Fz
        The cross-range axis, declared only when the jump has a cross-range
        wind (``jump.has_cross_range``); None otherwise.
    inertia : GEKKO Intermediate or None
        Mass the forces accelerate, the jumper and the canopy's added air
        [kg]; None when it is `mass`.
    end_time : GEKKO Var or None
        With a free end (``build_model(..., end_altitude=...)``), the
        duration ``T`` [s]: GEKKO's time runs from 0 to 1 and the time is
        ``start_time + τ·T``.
    start_time : float
        Time of the model's first point [s].
    """

    gekko: GEKKO
    session: GekkoSession
    jump: Jump
    settings: Settings
    law: Any
    x: Any
    y: Any
    vx: Any
    vy: Any
    v: Any
    Fx: Any
    Fy: Any
    mass: Any
    gravity: Any
    drag: Any
    output: np.ndarray
    deploy: int | None = None
    z: Any = None
    vz: Any = None
    Fz: Any = None
    inertia: Any = None
    end_time: Any = None
    start_time: float = 0.0
    #: ``(NODES, grid)`` of the first solve: a re-solve must keep them.
    solved_with: tuple[int, tuple[float, ...]] | None = field(default=None, repr=False)

    @property
    def time(self) -> np.ndarray:
        """The grid times [s] (with a free end, from the current value of the duration)."""
        tau = np.asarray(self.gekko.time, dtype=float)
        if self.end_time is None:
            return tau
        return self.start_time + tau * float(np.atleast_1d(np.asarray(self.end_time.value.value, dtype=float))[-1])

    @property
    def closed(self) -> bool:
        """Whether the run folder is removed (the model cannot be solved after)."""
        return self.session.closed

    def close(self) -> None:
        """Remove GEKKO's run folder. Safe to call more than once; the model cannot be solved after."""
        self.session.close()

    def __enter__(self) -> JumpModel:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def build_model(
    jump: Jump,
    time: ArrayLike,
    *,
    phase: str | DragLaw = "freefall",
    start: State | None = None,
    settings: Settings | None = None,
    end_altitude: float | None = None,
    wind_layers: ArrayLike | None = None,
    wind_track: ArrayLike | None = None,
    speed: bool = True,
    air_layers: ArrayLike | None = None,
) -> JumpModel:
    """Declare one phase of `jump` on the grid `time`.

    Parameters
    ----------
    jump : Jump
        The jump.
    time : array_like
        Grid times [s]: finite, strictly increasing, at least two;
        ``time[0]`` is the start (``start.t`` when `start` is given).
    phase : {"freefall", "inflation", "open"} or DragLaw
        The phase whose drag law to use. ``"inflation"`` starts the canopy's
        inflation at `start` (its deploy), with the jump's fill time. A drag
        law object (:class:`SteadyDrag`, :class:`InflationDrag`,
        :class:`ScheduledDrag`) may be given instead.
    start : State, optional
        State at ``time[0]`` (default: the exit, at ``time[0]``): finite, at
        or above the ground, each velocity component at most
        :data:`MAX_START_SPEED` either way.
    settings : Settings, optional
        Numerical settings (default: those of the jump's fidelity).
    end_altitude : float, optional
        End the model where the jumper reaches this altitude [m], below the
        start's: its duration is then solved for, and `time` gives only the
        grid's shape, scaled to the estimated duration ``time[-1] − time[0]``.
    wind_layers : array_like, optional
        For a grid with a point wherever the jumper crosses a row of the
        wind table: an altitude inside the table's layer of each element [m]
        (one per grid point, for the element that starts there). The table
        is then each layer's straight line, its coefficients GEKKO
        parameters (:meth:`paratrooper.physics.wind.WindTable.declare`).
    wind_track : array_like, optional
        The predicted altitude at each grid time [m], for a long wind table's
        fit along the path (default: integrated from `start` over `time`,
        :func:`paratrooper.physics.predict.predict_altitudes`, if the table
        asks for it).
    speed : bool
        Declare the speed over the ground on the model (``JumpModel.v``, an
        intermediate at every node). Without it :func:`~paratrooper.solve`
        takes the speed from the solved velocity at the grid points, and
        APMonitor evaluates one expression fewer at every node.
    air_layers : array_like, optional
        The same as `wind_layers` for a grid with a point wherever the
        jumper crosses a row of the atmosphere table: ``ln ρ`` is then each
        layer's own law, its coefficients GEKKO parameters
        (:meth:`paratrooper.physics.atmosphere.TabulatedAtmosphere.declare`).

    Returns
    -------
    JumpModel
        The unsolved model. Close it (or use it in a ``with`` block).

    Raises
    ------
    ParameterError
        Before anything is declared, naming the argument: a grid that is not
        finite, one-dimensional, strictly increasing, of at least two points
        and starting at ``start.t``; an `end_altitude` that is not a finite
        number below the start; layers or a track that do not hold one
        finite altitude per grid point; `settings` that are not a
        :class:`~paratrooper.gekko.settings.Settings`.
    TypeError
        If `jump` is not a :class:`~paratrooper.Jump` or `start` not a
        :class:`~paratrooper.physics.state.State`.

    Notes
    -----
    With `end_altitude`, GEKKO's time is ``τ = (t − t₀)/T`` from 0 to 1, the
    duration ``T`` a variable constant in time (``dT/dτ = 0``, its initial
    value free), every derivative multiplied by ``T``, and the altitude at
    ``τ = 1`` fixed: the equations stay square and the phase ends on its
    event, with no search for the crossing and no element to solve again.

    The equations are :func:`paratrooper.physics.equations.declare_motion`'s,
    with the drag coefficient ``c = A + B·ρ(y)`` of the phase
    (:meth:`Jump.drag_terms`): during inflation ``A`` and ``B`` grow from
    their free-fall to their open values as
    :func:`paratrooper.physics.canopy.inflation_fraction` of the time since
    deploy. With ``atmosphere="isa"`` the density ``ρ(y)`` is a GEKKO cubic
    spline through the ICAO standard atmosphere
    (:class:`paratrooper.physics.atmosphere.StandardAtmosphere`). ``IMODE = 4``
    (simultaneous dynamic simulation) with the nodes and tolerances of the
    settings.
    """
    check_jump(jump)
    speed = check_switch("speed", speed)  # "no" declared the speed
    if start is not None:
        _check_start(start, jump)
    where = "" if start is None else f"start.t = {start.t!r} s"
    time = check_grid(time, None if start is None else start.t, where)
    longest = LIMITS["duration"]
    if time[-1] - time[0] > longest.high:  # a grid of 1e5 s solved the jumper 6,259 km underground
        raise ParameterError(
            "time",
            f"spans {time[-1] - time[0]:g} s, longer than any jump: at most {longest.high:g} {longest.unit} "
            "(a duration's limit)",
        )
    start = jump.exit.state(float(time[0])) if start is None else start
    settings = chosen_settings(settings, jump.numerics.fidelity)
    if end_altitude is not None:
        end_altitude = check_number("end_altitude", end_altitude, "m")
        if end_altitude >= start.y:
            raise ParameterError(
                "end_altitude", f"must be below the start, at {start.y:g} m, got {shown(end_altitude)} m"
            )
        if end_altitude < jump.ground_elevation:  # it solved to 100 m underground, as a start there was refused
            raise ParameterError(
                "end_altitude",
                f"must be at or above the ground, at ground_elevation = {jump.ground_elevation:g} m, "
                f"got {end_altitude:g} m",
            )
    layers = _per_point("wind_layers", wind_layers, time)
    track = _per_point("wind_track", wind_track, time)
    air = _per_point("air_layers", air_layers, time)
    if not isinstance(phase, str) and not callable(getattr(phase, "declare", None)):
        raise TypeError(f"phase must be one of {', '.join(PHASES)} or a drag law, got {kind_shown(phase)}")
    law = phase_law(jump, phase, start) if isinstance(phase, str) else phase
    return _new_model(jump, time, law, start, settings, None, None, end_altitude, layers, track, speed, air)


def build_report_model(
    jump: Jump,
    time: ArrayLike | None = None,
    drag: ArrayLike | None = None,
    *,
    settings: Settings | None = None,
) -> JumpModel:
    """Declare the whole jump in one model, the drag a parameter at each grid time (the report's form).

    Parameters
    ----------
    jump : Jump
        The jump: lumped drag coefficients and a deploy by time, unless
        `time` and `drag` are given.
    time : array_like, optional
        Grid times [s] from 0, the exit: finite, strictly increasing, at
        least two (default: the grid of the settings,
        :func:`paratrooper.gekko.grid.time_grid`).
    drag : float or array_like, optional
        Lumped drag coefficient at each grid time [kg/m], one value per
        grid time (a number: the same at every time), each in the jump's
        range for a lumped drag (``drag_open``'s) (default: the report's
        step, ``drag_freefall`` up to and including ``deploy_time`` and
        ``drag_open`` after it).
    settings : Settings, optional
        Numerical settings (default: those of the jump's fidelity).

    Returns
    -------
    JumpModel
        The unsolved model, starting at the exit. Close it (or use it in a ``with`` block).

    Raises
    ------
    ParameterError
        Before anything is declared, naming the argument: no `time` for a
        jump that is not the report's model; a grid that is not finite,
        one-dimensional, strictly increasing, of at least two points and
        starting at 0; a `drag` that does not hold one value in range per
        grid time; `settings` that are not a
        :class:`~paratrooper.gekko.settings.Settings`.
    TypeError
        If `jump` is not a :class:`~paratrooper.Jump`.

    Notes
    -----
    The equations are those of the report [1]_, with the drag written so
    that it always opposes the motion. With the ``"component"`` law,

    .. math::

        F_x = -c\\,v_x|v_x|, \\quad F_y = -m g - c\\,v_y|v_y|,

    with the ``"vector"`` law ``F_i = -c\\,|u|\\,u_i`` (minus ``m g`` on y),
    where ``u = v - w(y)`` is the velocity relative to the wind ``w``, and

    .. math::

        m\\dot v_x = F_x, \\quad m\\dot v_y = F_y, \\quad
        \\dot x = v_x, \\quad \\dot y = v_y, \\quad v = \\sqrt{v_x^2 + v_y^2}.

    References
    ----------
    .. [1] Sharma, M. (2021). Prediction of Position and Velocity of a
       Paratrooper in 2D. Summer training report, ADRDE Agra, Appendix A.
    """
    check_jump(jump)
    settings = chosen_settings(settings, jump.numerics.fidelity)
    output = deploy = None
    if time is None:
        if not jump.is_report_model:
            raise ParameterError("time", "a grid is needed for a jump that is not deployed by time with lumped drag")
        from paratrooper.gekko.grid import time_grid

        grid = time_grid(jump, settings, deploy_speed=_deploy_speed_estimate(jump))
        time, output, deploy = grid.time, grid.output, grid.deploy
    time = check_grid(time, 0.0, "0, the exit")
    if drag is None:
        law = ScheduledDrag.report_step(jump, time)
    else:
        values = check_schedule(drag, time)
        law = ScheduledDrag(tuple(time.tolist()), tuple(values.tolist()), jump.flat["deploy_time"])
    if deploy is None and law.deploy is not None and time[0] <= law.deploy <= time[-1]:
        deploy = int(np.searchsorted(time, law.deploy))
    return _new_model(jump, time, law, jump.exit.state(float(time[0])), settings, output, deploy)


def check_grid(time: ArrayLike, start: float | None, start_is: str = "") -> np.ndarray:
    """`time` as a model's grid, or a :class:`ParameterError` naming ``time``.

    Parameters
    ----------
    time : array_like
        The grid times [s].
    start : float or None
        The time the grid must start at [s] (None: any).
    start_is : str
        Where the grid must start, for the message (``"0, the exit"``).

    Returns
    -------
    ndarray
        The grid: finite, one-dimensional, strictly increasing, at least two
        points, from `start`.
    """
    grid = number_array(time)
    if grid is None:
        raise ParameterError("time", f"must be a 1-D array of grid times [s], got {shown(time)}")
    if grid.ndim != 1:
        raise ParameterError("time", f"must be a 1-D array of grid times [s], got an array of shape {grid.shape}")
    check_rows("time", [grid.size], rows="grid times")
    if grid.size > MAX_GRID_POINTS:
        raise ParameterError(
            "time",
            f"has {grid.size} grid times, at most {MAX_GRID_POINTS} in one solve "
            "(a solve's cost grows as its points squared: 1200 points take 42 s)",
        )
    finite = np.isfinite(grid)
    if not finite.all():
        check_number("time", float(grid[~finite][0]), "s")  # raises, by the one rule for a number
    steps = np.diff(grid)
    if np.any(steps <= 0.0):
        i = int(np.argmax(steps <= 0.0)) + 1
        what = "repeats" if steps[i - 1] == 0.0 else "comes before"
        raise ParameterError(
            "time",
            f"must be strictly increasing; time[{i}] = {float(grid[i])!r} s {what} time[{i - 1}] = {float(grid[i - 1])!r} s",
        )
    if start is not None and grid[0] != start:
        raise ParameterError("time", f"must start at {start_is}, got time[0] = {float(grid[0])!r} s")
    return grid


def _fastest_state() -> float:
    """The fastest any jump the parameters' ranges allow can move, each velocity component [m/s].

    In the frame of a uniform wind ``w`` only gravity works on the jumper
    (drag takes energy; lift stands square to the air-relative velocity), so
    ``|v − w|² ≤ |v₀ − w|² + 2 g Δh``: the exit at the fastest aircraft speed
    and descent rate into the strongest wind, the fall from the highest exit
    to the lowest ground under the strongest gravity (inverse-square, there),
    then the wind again. About 2.1 km/s. The runner's own states go faster
    than the aircraft's 400 m/s (measured: 882 m/s down in a fall from 50 km
    at 20 t and 1e-3 kg/m; 445 m/s along and 533 m/s down under a 90-m/s
    gliding canopy opened at 40 km), and a piece of a jump starts at one.
    """
    from paratrooper.physics.gravity import gravity_at

    wind = math.hypot(LIMITS["wind_x"].high, LIMITS["wind_z"].high)
    ground = LIMITS["ground_elevation"].low
    gravity = float(gravity_at(LIMITS["gravity"].high, "inverse-square", ground))
    exit_speed = math.hypot(LIMITS["aircraft_speed"].high + wind, LIMITS["exit_descent_rate"].high)
    return wind + math.sqrt(exit_speed**2 + 2.0 * gravity * (LIMITS["altitude"].high - ground))


#: The largest velocity component of a start state [m/s] (:func:`_fastest_state`).
MAX_START_SPEED = _fastest_state()


def _check_start(start: Any, jump: Jump) -> None:
    """Refuse a start that is not a :class:`State` of finite numbers at or above the jump's ground.

    Its velocity components are at most :data:`MAX_START_SPEED` either way:
    one of 1e6 m/s was solved on a 0.5-s grid to 10186 m flown in 10 s,
    against scipy's 4067 m.
    """
    check_kind(start, State, "start", "a paratrooper State")
    for name in (f.name for f in fields(start)):
        unit = "s" if name == "t" else "m/s" if name.startswith("v") else "m"
        value = check_number(f"start.{name}", getattr(start, name), unit)
        if unit != "m/s":
            continue
        try:
            check_number(f"start.{name}", value, unit, low=-MAX_START_SPEED, low_inclusive=True, high=MAX_START_SPEED)
        except ParameterError as exc:
            raise ParameterError(
                exc.parameter, f"{exc.message}: no jump the parameters' ranges allow moves faster"
            ) from None
    if start.y < jump.ground_elevation:
        raise ParameterError(
            "start.y",
            f"must be at or above the ground, at ground_elevation = {jump.ground_elevation:g} m, got {start.y:g} m",
        )


def check_jump(jump: Any, name: str = "jump") -> None:
    """Refuse a `jump` that is not a :class:`paratrooper.Jump`.

    Parameters
    ----------
    jump
        What was given.
    name : str
        The argument that took it, which the error names (a dispersion's ``base``).

    Raises
    ------
    TypeError
        ``"<name> must be a paratrooper.Jump, got ..."``.
    """
    check_kind(jump, Jump, name, "a paratrooper.Jump")


def _per_point(name: str, values: ArrayLike | None, time: np.ndarray) -> np.ndarray | None:
    """`values` as one finite altitude per grid time [m] (None stays None), or a :class:`ParameterError` naming `name`."""
    if values is None:
        return None
    array = number_array(values)
    if array is None:
        raise ParameterError(name, f"must hold one altitude [m] per grid time, got {shown(values)}")
    if array.shape != time.shape:
        raise ParameterError(
            name, f"must hold one altitude [m] per grid time ({time.size}), got an array of shape {array.shape}"
        )
    finite = np.isfinite(array)
    if not finite.all():
        check_number(name, float(array[~finite][0]), "m")  # raises
    return array


def check_schedule(drag: ArrayLike, time: np.ndarray) -> np.ndarray:
    """`drag` as a lumped coefficient at each grid time [kg/m], each in the jump's range (``drag_open``'s)."""
    values = number_array(drag)
    if values is None:
        raise ParameterError("drag", f"must be a number or one per grid time [kg/m], got {shown(drag)}")
    if values.ndim == 0:
        values = np.full(time.shape, float(values))
    if values.shape != time.shape:
        raise ParameterError(
            "drag", f"must hold one value per grid time ({time.size}), got an array of shape {values.shape}"
        )
    _, first = np.unique(values, return_index=True)  # each value once (a schedule has a few), nan included
    for i in sorted(first.tolist()):
        try:
            check_limited("drag", float(values[i]), key="drag_open")
        except ParameterError as exc:
            raise ParameterError("drag", f"{exc.message} at time[{i}] = {float(time[i])!r} s") from None
    return values


def _new_model(
    jump: Jump,
    time: np.ndarray,
    law: DragLaw,
    start: State,
    settings: Settings,
    output: ArrayLike | None,
    deploy: int | None,
    end_altitude: float | None = None,
    wind_layers: np.ndarray | None = None,
    wind_track: np.ndarray | None = None,
    speed: bool = True,
    air_layers: np.ndarray | None = None,
) -> JumpModel:
    """The variables and equations of a model in a new session."""
    options = settings.gekko_options(jump.numerics.max_time, jump.numerics.max_iter)
    session = GekkoSession(options, label=f"jump {jump.name!r}")
    with session.closed_on_error():
        m = session.gekko
        duration = None
        shared = Shared(air_layers=air_layers)
        if end_altitude is not None:
            span = float(time[-1] - time[0])
            m.time = (time - time[0]) / span
            duration = m.Var(value=span, fixed_initial=False)
            m.Equation(duration.dt() == 0)
            shared.time_scale = duration  # the inflation's clock runs at it too
        else:
            m.time = time
        mass = m.Const(value=jump.jumper.mass)
        x = m.Var(value=start.x)
        y = m.Var(value=start.y)
        vx = m.Var(value=start.vx)
        vy = m.Var(value=start.vy)
        # The cross-range axis is declared only when something can move the
        # jumper off the track, so a 2D jump is exactly the 2D model.
        z = m.Var(value=start.z) if jump.has_cross_range else None
        vz = m.Var(value=start.vz) if jump.has_cross_range else None
        c = law.declare(m, jump, y, start, time, shared)
        if end_altitude is not None:
            # an algebraic copy of the altitude carries the end condition: fixing the
            # end of a differential state would also fix its derivative there
            final = m.Var(value=start.y)
            m.Equation(final == y)
            m.fix_final(final, float(end_altitude))
        g = declare_gravity(m, jump.gravity, jump.gravity_model, y)
        added = law.added_mass(m, jump, y, start, shared)
        inertia = None if isinstance(added, float) and added == 0.0 else m.Intermediate(mass + added)
        wind: tuple[Any, Any] = (0.0, 0.0)
        if jump.has_wind:
            # a long wind table is fitted along the predicted path, computed only if it asks
            track: Any = wind_track
            if track is None:
                track = lambda: predict_altitudes(jump, law.value, start, time, added_mass=law.added_mass_value)  # noqa: E731
            wind = jump.wind.declare(m, y, track=track, layers=wind_layers)
        declare_lift = getattr(law, "declare_lift", None)  # a gliding canopy's lift and steering (gekko/glide.py)
        lift = None if declare_lift is None else declare_lift(m, jump, c, time, shared)
        motion = declare_motion(
            m,
            x=x,
            y=y,
            vx=vx,
            vy=vy,
            z=z,
            vz=vz,
            mass=mass,
            gravity=g,
            drag=c,
            law=jump.drag_law,
            wind=wind,
            inertia=inertia,
            time_scale=duration,
            lift=lift,
            speed=speed,
        )
        out = np.arange(time.size) if output is None else np.asarray(output, dtype=int)
        return JumpModel(
            gekko=m,
            session=session,
            jump=jump,
            settings=settings,
            law=law,
            x=x,
            y=y,
            vx=vx,
            vy=vy,
            v=motion.v,
            Fx=motion.Fx,
            Fy=motion.Fy,
            mass=mass,
            gravity=g,
            drag=c,
            output=out,
            deploy=deploy,
            z=z,
            vz=vz,
            Fz=motion.Fz,
            inertia=inertia,
            end_time=duration,
            start_time=float(time[0]),
        )


def drag_force(law: str, c: float, ux: float, uy: float, uz: float = 0.0) -> tuple[float, float, float]:
    """Drag force components [N] for drag coefficient `c` [kg/m] at air-relative velocity `u` [m/s]."""
    if law == "vector":
        speed = math.sqrt(ux * ux + uy * uy + uz * uz)
        return -c * speed * ux, -c * speed * uy, -c * speed * uz
    return -c * ux * abs(ux), -c * uy * abs(uy), -c * uz * abs(uz)


def _deploy_speed_estimate(jump: Jump) -> float:
    """Speed at the deploy instant from the closed form of the free fall [m/s], to size the grid.

    An estimate: under constant gravity, with no ground (a report's jump may
    land before its deploy time, or fall under inverse-square gravity).
    """
    from paratrooper.physics.closed_form import phase

    deploy = float(jump.flat["deploy_time"] or 0.0)
    fall = phase([deploy], jump.exit.state(), jump.flat["drag_freefall"], jump.jumper.mass, jump.gravity)
    return float(fall["v"][0])
