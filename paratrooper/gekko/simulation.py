"""The IMODE 4 simulation runner: a plan of phases, each solved by one phase solver.

A jump is run as a plan (:func:`plan`): a sequence of :class:`Phase`, each a
drag law and the events that end it. Free fall ends at the deploy (by time,
at the pull altitude or the automatic activation device) or at the ground;
the canopy inflates for its fill time; the open canopy descends to the
ground, on a fine grid near it under a boundary-layer wind. The report's
fidelity is a plan of one phase, the report's own model. Every phase is
solved by the same phase solver: one GEKKO model
(:func:`paratrooper.build_model`) per piece, from the state where the last
one ended; an event at an altitude is found by a root search on the cubic
Hermite interpolant of the solution (:mod:`paratrooper.gekko.events`), whose
slopes are the solved velocities and accelerations. The one exception is a
round canopy's fill under settings that integrate it (``fast``'s
``integrate_fill``): its length and drag are known when it starts, and
scipy's integration of the same equations carries the state across it
(:func:`paratrooper.gekko.peak.integrate_fill`).

How the grid is laid out is the :class:`~paratrooper.gekko.settings.Settings`
of the fidelity, passed to :func:`simulate`.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
import time as _time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from paratrooper.errors import ParameterError, SolveError
from paratrooper.gekko.build import (
    DragLaw,
    InflationDrag,
    ScheduledDrag,
    build_model,
    check_jump,
    drag_force,
    fill_time_at,
    phase_law,
)
from paratrooper.gekko.events import first_crossing, interpolate_state, reached, steady_error
from paratrooper.gekko.glide import GlideDrag, glide_law
from paratrooper.gekko.grid import GridTooFine, output_times, refined_times, rounded_up, transient_time, with_marks
from paratrooper.gekko.peak import Peak, integrate_fill, opening_peak
from paratrooper.gekko.settings import Settings, chosen_settings
from paratrooper.gekko.solve import STATE_NAMES, Solution, solve
from paratrooper.gekko.warm import WarmStarts
from paratrooper.physics.atmosphere import TabulatedAtmosphere
from paratrooper.physics.drag import steady_speed
from paratrooper.physics.gravity import gravity_at
from paratrooper.physics.predict import PredictedPath, predict_crossings, predict_path, wind_error_effect
from paratrooper.physics.state import State
from paratrooper.physics.wind import table_bends, table_kinks, wind_at
from paratrooper.scenario.jump import Jump
from paratrooper.scenario.results import COLUMNS, Event, JumpResult, Landing, Opening, SolverInfo
from paratrooper.validation import MAX_GRID_POINTS, check_kind, check_runner, check_switch, shown

#: Events that end the whole run; any other event ends its phase only.
STOPS = ("ground",)
#: A table's row predicted within this of a piece's start or end [s] gets no grid point of its own.
ROW_GAP = 1e-3


@dataclass(frozen=True)
class Phase:
    """One phase of a plan: a drag law solved from a start state until an event.

    Attributes
    ----------
    name : str
        The phase's name.
    drag : str or DragLaw
        The drag law: ``"freefall"``, ``"open"``, ``"inflation"`` (started at
        the phase's start, skipped for an instant opening) or a law object.
    levels : mapping of str to float
        Altitudes that end the phase [m], by event name.
    until : float
        Latest end of the phase [s]; the jump's duration and the law's own
        length (an inflation's fill time) end it too.
    step : float or None
        Longest element [s], when shorter than the settings'.
    deploys : bool
        Whether the phase ends in the canopy's deploy (unless it ends at the
        ground or at the end of the jump).
    deploy_at : float or None
        The deploy instant [s] inside the phase (the report's drag step).
    """

    name: str
    drag: str | DragLaw
    levels: Mapping[str, float]
    until: float = math.inf
    step: float | None = None
    deploys: bool = False
    deploy_at: float | None = None

    def law(self, jump: Jump, start: State) -> DragLaw | None:
        """The drag law from `start`; None for an inflation that takes no time."""
        if self.drag == "inflation" and fill_time_at(jump, start) == 0.0:
            return None
        return phase_law(jump, self.drag, start) if isinstance(self.drag, str) else self.drag


def sheared_near_ground(jump: Jump) -> bool:
    """Whether the jump's wind is a power or log profile, whose slope grows as ``1/h`` toward the ground.

    The last metres of such a descent need short elements: the simulation's
    approach (:attr:`Settings.approach_height`), the guidance's elements
    shrinking toward the landing (:mod:`paratrooper.gekko.guide`).
    """
    return jump.has_wind and jump.flat["wind_profile"] != "uniform"


def plan(jump: Jump, settings: Settings) -> tuple[Phase, ...]:
    """The phases `jump` is run as, with `settings`.

    ``"phases"``: free fall to the first deploy trigger (time, ``"altitude"``
    or ``"aad"``) or the ground, the inflation, and the open canopy to the
    ground, its last :attr:`Settings.approach_height` on fine elements where
    the wind varies with height as a profile. ``"report"``: one phase, the
    report's drag schedule on its uniform grid.
    """
    ground = {"ground": jump.ground_elevation}
    if settings.plan == "report":
        law = ScheduledDrag.report_step(jump, output_times(jump))
        return (Phase("report", law, ground, deploy_at=jump.flat["deploy_time"]),)
    triggers = dict(ground)
    if jump.flat["deploy_altitude"] is not None:
        triggers["altitude"] = jump.flat["deploy_altitude"]
    if jump.flat["aad_altitude"] is not None:
        triggers["aad"] = jump.flat["aad_altitude"]
    until = jump.flat["deploy_time"] if jump.flat["deploy_time"] is not None else math.inf
    phases = [
        Phase("freefall", "freefall", triggers, until=until, deploys=True),
        Phase("inflation", "inflation", ground),
    ]
    if sheared_near_ground(jump):
        approach = jump.ground_elevation + settings.approach_height
        phases.append(Phase("open", "open", {**ground, "approach": approach}))
        phases.append(Phase("approach", "open", ground, step=settings.approach_step))
    else:
        phases.append(Phase("open", "open", ground))
    return tuple(phases)


@dataclass
class _Run:
    """What a simulation collects as it goes (private, never returned)."""

    jump: Jump
    settings: Settings
    rows: list[tuple[float, ...]] = field(default_factory=list)
    solves: int = 0
    retries: int = 0
    solve_time: float = 0.0
    grid_points: int = 0
    peak: tuple[float, float] = (0.0, 0.0)  # (drag force [N], time [s]) after deploy
    load: float = 0.0  # the largest force on the jumper other than gravity after deploy, m·|dv/dt + g·ŷ| [N]
    warm: WarmStarts | None = None
    deploy: tuple[State, str] | None = None  # the deploy state and its trigger
    trace: list[tuple[float, float]] = field(default_factory=list)  # (time [s], drag force [N]) after deploy
    progress: Callable[[float], None] | None = None

    def count(self, solution: Solution) -> None:
        """Add a solve to the diagnostics."""
        self.solves += 1
        self.solve_time += solution.solve_time
        self.grid_points += solution.t.size

    def take(self, solution: Solution, keep: np.ndarray) -> None:
        """Keep the solve's rows at `keep`."""
        table = np.column_stack([solution.t] + [solution.states[n] for n in STATE_NAMES])
        self.rows.extend(map(tuple, table[keep]))
        if self.progress is not None and self.rows:
            j, (t, y) = self.jump, (self.rows[-1][0], self.rows[-1][2])
            self.progress(min(1.0, max((j.exit.altitude - y) / (j.exit.altitude - j.ground_elevation), t / j.duration)))

    def row(self, law: DragLaw, state: State) -> tuple[float, float, float]:
        """Keep a row at `state`, where the solves have no grid point, with the phase's drag law; its drag [N]."""
        jump = self.jump
        fx, fy, fz = _drag_at(jump, law, state)
        s = state
        weight = jump.jumper.mass * gravity_at(jump.gravity, jump.gravity_model, s.y)
        self.rows.append((s.t, s.x, s.y, s.z, s.vx, s.vy, s.vz, s.speed, fx, fy - weight, fz))
        return float(fx), float(fy), float(fz)

    def record_peak(self, law: DragLaw, solution: Solution, upto: int) -> None:
        """The largest drag force, and load on the jumper, of the solution's first `upto` points after deploy.

        The forces ``F`` are drag plus gravity; the jumper's acceleration is
        ``F/M`` with ``M`` the mass plus the canopy's added mass, so the load
        on the jumper (the risers' pull) is ``m·|F/M + g·ŷ|``: the drag less
        what decelerates the added air, the drag itself without it.
        """
        s, t = solution.states, solution.t[:upto]
        mass, g, inertia = self.jump.jumper.mass, s["g"][:upto], s["inertia"][:upto]
        fx, fy, fz = s["Fx"][:upto], s["Fy"][:upto], s["Fz"][:upto]
        drag = np.sqrt(fx**2 + (fy + mass * g) ** 2 + fz**2)
        self.trace.extend(zip(solution.t[:upto].tolist(), drag.tolist(), strict=True))
        if _integrated(self.settings, law):
            return  # the inflation's peak is integrated over the fill (:meth:`integrate_peak`)
        out = law.canopy_out(t)
        if self.deploy is not None:
            # the opening's peak is the fill's, from the deploy to full inflation: a turn of the canopy 60 s
            # later (3.45 g against the opening's 2.60) was reported as the opening's
            full = self.deploy[0].t + fill_time_at(self.jump, self.deploy[0])
            out = out & (t <= full + 1e-9)
        if not out.any():
            return
        drag = np.where(out, drag, -np.inf)
        i = int(np.argmax(drag))
        if drag[i] > self.peak[0]:
            self.peak = (float(drag[i]), float(t[i]))
        load = mass * np.sqrt((fx / inertia) ** 2 + (fy / inertia + g) ** 2 + (fz / inertia) ** 2)
        self.load = max(self.load, float(np.max(np.where(out, load, -np.inf))))

    def integrate_peak(self, law: DragLaw, start: State, end: float) -> None:
        """The largest drag and load of an inflation from `start` to `end` [s], integrated (``peak_steps``)."""
        if not _integrated(self.settings, law) or _fill_integrated(self.settings, law) or end <= start.t:
            return  # an integrated fill took its peak from its own integration (:func:`_integrate_fill`)
        assert isinstance(law, InflationDrag)  # what _integrated says
        self.keep_peak(opening_peak(self.jump, law, start, end, self.settings.peak_steps))

    def opened_at_once(self, law: DragLaw, deployed: State) -> None:
        """Keep the peak of a canopy opened at once at `deployed`, under the open canopy's `law`: its drag there.

        A run stopped after the opening (``opening_only``) solves no point of
        the open canopy: its peak was 0 N at t = 0 s.
        """
        fx, fy, fz = _drag_at(self.jump, law, deployed)
        force = math.sqrt(fx * fx + fy * fy + fz * fz)
        self.keep_peak(Peak(force=force, t=deployed.t, load=force))

    def open_at_once(self, deployed: State) -> None:
        """Keep the opening's peak of the report's drag step, which opens the canopy at once at `deployed`.

        The report's drag is ``c_freefall`` up to the deploy and ``c_open``
        after it: the drag jumps there to ``c_open``'s at the deploy's
        velocity, its largest (the grid's next point is an output step
        later, the jumper slowed). With no added mass the load on the
        jumper is that drag. A run that kept only its grid points after the
        deploy had no peak at all: 0 N at t = 0 s.
        """
        jump = self.jump
        wx, wz = (float(w) for w in wind_at(jump, deployed.y))
        c = jump.flat["drag_open"]
        fx, fy, fz = drag_force(jump.drag_law, c, deployed.vx - wx, deployed.vy, deployed.vz - wz)
        force = math.sqrt(fx * fx + fy * fy + fz * fz)
        self.keep_peak(Peak(force=force, t=deployed.t, load=force))

    def keep_peak(self, peak: Peak) -> None:
        """Keep `peak` if it is the largest drag, and its load if the largest load, so far."""
        if peak.force > self.peak[0]:
            self.peak = (peak.force, peak.t)
        self.load = max(self.load, peak.load)

    def table(self) -> np.ndarray:
        """The rows in time order, the first one kept where two have the same time.

        Rows are taken in time order, so at a phase boundary the ending
        phase's row (with its drag law) is kept.
        """
        table = np.array(self.rows, dtype=float)
        t = table[:, 0]
        later = np.concatenate([[True], t[1:] > np.maximum.accumulate(t)[:-1]])
        return table[later]


def _integrated(settings: Settings, law: DragLaw) -> bool:
    """Whether the opening's peak under `law` is integrated over the fill (a round canopy's, ``peak_steps``)."""
    return settings.peak_steps > 0 and isinstance(law, InflationDrag)


def _fill_integrated(settings: Settings, law: DragLaw) -> bool:
    """Whether the fill under `law` is integrated in place of its solve (a round canopy's, ``integrate_fill``)."""
    return settings.integrate_fill and _integrated(settings, law)


def _integrate_fill(run: _Run, phase: Phase, law: InflationDrag, start: State, end: float) -> tuple[State, str | None]:
    """The fill under `law` from `start` to `end` [s] or the ground, integrated (:func:`_solve_phase`'s answer).

    Its rows are at the times a solve's grid would have had (the same
    elements, :func:`_segment_grid`), each with the phase's drag law, and
    its peak drag and load are kept from the same integration.
    """
    jump, settings = run.jump, run.settings
    ground = phase.levels.get("ground")
    fill = integrate_fill(jump, law, start, end, settings.peak_steps, ground=ground)
    run.keep_peak(fill.peak)
    longest, _, growth = _elements(run, phase, law, _uniform_wind(jump))
    time, is_output = _segment_grid(run, law, start, end, longest, longest, growth)
    keep = time[is_output & (time > start.t) & (time < fill.end)]
    for t in [*keep.tolist(), fill.end]:
        fx, fy, fz = run.row(law, fill.state(t))
        run.trace.append((float(t), math.sqrt(fx * fx + fy * fy + fz * fz)))
    return fill.state(fill.end), "ground" if fill.landed else None


def _drag_at(jump: Jump, law: DragLaw, state: State) -> tuple[float, float, float]:
    """The aerodynamic force on the jumper under `law` at `state` [N]: the drag, and a gliding canopy's lift."""
    if hasattr(law, "forces"):  # a gliding canopy: drag, lift and side force (gekko/glide.py)
        fx, fy, fz = law.forces(jump, state)
        return float(fx), float(fy), float(fz)
    wx, wz = (float(w) for w in wind_at(jump, state.y))
    c = law.value(jump, state.t, state.y)
    fx, fy, fz = drag_force(jump.drag_law, c, state.vx - wx, state.vy, state.vz - wz)
    return float(fx), float(fy), float(fz)


def _uniform_wind(jump: Jump) -> bool:
    return not (jump.has_wind and (jump.flat["wind_table"] is not None or jump.flat["wind_profile"] != "uniform"))


def _terminal(jump: Jump, law: DragLaw) -> float:
    """The steady speed [m/s] under `law` in the densest air of the jump (the ground's)."""
    return steady_speed(jump.jumper.mass, jump.gravity, law.ground_drag(jump))


def _time_to(jump: Jump, law: DragLaw, start: State, lowest: float) -> float:
    """A time [s] that should take the jumper below `lowest` under `law` (a longer phase is continued)."""
    terminal = _terminal(jump, law)
    return 1.3 * (start.y - lowest) / terminal + terminal / jump.gravity + 2.0


def _transient(jump: Jump, law: DragLaw, start: State) -> float:
    """Time constant [s] of the phase's start, in the densest air of the jump."""
    c = law.ground_drag(jump)
    terminal = steady_speed(jump.jumper.mass, jump.gravity, c)
    return transient_time(jump.jumper.mass, c, max(math.hypot(start.vx, start.vy), terminal))


def _segment_grid(
    run: _Run,
    law: DragLaw,
    start: State,
    end: float,
    first: float,
    longest: float,
    growth: float,
    most: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Grid from `start.t` to `end`, and which of its points are outputs.

    `most`: its elements are laid out to at most this many points
    (:func:`~paratrooper.gekko.grid.refined_times`, which raises ``GridTooFine`` beyond).
    """
    settings = run.settings
    fine = (
        refined_times(start.t, end, first, longest, growth, most=most) if settings.refine else np.array([start.t, end])
    )
    knots = np.array([k for k in law.knots if start.t < k <= end])
    if settings.outputs_on_grid:
        time = np.unique(np.concatenate([fine, knots]))
        return time, np.ones(time.size, dtype=bool)
    step = run.jump.numerics.output_step
    k0 = math.floor(start.t / step) + 1
    regular = np.arange(k0, math.floor(end / step + 1e-9) + 1) * step
    regular = regular[(regular > start.t) & (regular <= end)]
    time = np.unique(np.concatenate([fine, regular, knots, [end]]))
    return time, np.isin(time, regular) | np.isin(time, knots)


def _crossing_state(solution: Solution, index: int, t: float, level: float, mass: float) -> State:
    """The state at a crossing of `level` at time `t` in the element ending at `index`.

    The velocities' slopes are the forces over the mass they accelerate (the
    jumper's, with the canopy's added mass when there is one); `mass` is the
    jumper's, for a solution that does not carry it.
    """
    s = solution.states
    inertia = s.get("inertia", mass)
    values = {name: s[name] for name in ("x", "z", "vx", "vy", "vz")}
    slopes = {"x": s["vx"], "z": s["vz"], "vx": s["Fx"] / inertia, "vy": s["Fy"] / inertia, "vz": s["Fz"] / inertia}
    at = interpolate_state(solution.t, values, slopes, index, t)
    return State(t=t, y=float(level), **at)


def _first_event(solution: Solution, levels: Mapping[str, float], mass: float) -> tuple[str, int, State] | None:
    """The first level crossed in the solution: its name, the index after it and the state there."""
    hits = {}
    for name, level in levels.items():
        crossing = first_crossing(solution.t, solution.states["y"], solution.states["vy"], level)
        if crossing is not None:
            hits[name] = (crossing.index, _crossing_state(solution, crossing.index, crossing.t, level, mass))
    if not hits:
        return None
    name = min(hits, key=lambda n: hits[n][1].t)
    return name, *hits[name]


def _refine_crossing(run: _Run, law: DragLaw, solution: Solution, index: int, level: float) -> State | None:
    """The crossing of `level` re-found on a fine grid over the element where it lies.

    The cubic Hermite interpolant between two grid points can be off by more
    than 1 mm/s in a fast transient (a pull just above the ground, say), so
    the element is solved again on the settings' ``crossing_points`` and the
    crossing taken from that solution. None if the settings take crossings
    from the interpolant alone, if the fine solve stops a hair above the
    level, or if the motion is steady over the element (the interpolant's
    error bound within ``steady_tol``); the coarse crossing then stands.
    """
    jump, settings = run.jump, run.settings
    if settings.crossing_points < 2:
        return None
    s = solution.states
    net = (np.sqrt(s["Fx"] ** 2 + s["Fy"] ** 2 + s["Fz"] ** 2) / s.get("inertia", jump.jumper.mass))[
        index - 1 : index + 1
    ]
    h = float(solution.t[index] - solution.t[index - 1])
    if steady_error(h, float(np.max(net))) <= settings.steady_tol:
        return None
    start = solution.state(index - 1)
    time = np.linspace(start.t, float(solution.t[index]), settings.crossing_points)
    with build_model(jump, time, phase=law, start=start, settings=settings, speed=False) as model:
        fine = solve(model)
    run.count(fine)
    hit = _first_event(fine, {"level": level}, jump.jumper.mass)
    return None if hit is None else hit[2]


#: A phase this short [s] is none: a pull 1e-320 s after the exit made a grid APMonitor refused ("Time Sequence").
SHORTEST_PHASE = 1e-9
#: The tolerance a fill's pieces are solved to when they do not converge to the settings' own (RTOL, OTOL),
#: the ``fast`` fidelity's: see :func:`_solve_phase`.
FILL_TOLERANCE = 1e-8


def _solve_phase(run: _Run, phase: Phase, law: DragLaw, start: State, end: float) -> tuple[State, str | None]:
    """Solve `phase` under `law` from `start` until `end` [s] or the first of its levels.

    The phase is solved in pieces of at most the settings' piece length (a
    failed piece is halved and solved again, down to ``min_piece``). Its
    elements are at most the settings' longest (the phase's `step`, the
    output step, an inflation's fill time over ``inflation_elements``), the
    first one after the start a fraction of the start's transient time, and
    grow by the settings' growth. Keeps the phase's rows: its start, the
    outputs, and its end, with its own drag law. Returns the state where
    the phase stopped and the name of the event (None when it ran to `end`).
    A fill whose piece does not converge is solved on to
    :data:`FILL_TOLERANCE` (a retry: the run is then ``recovered``).
    """
    jump, settings = run.jump, run.settings
    run.row(law, start)
    already = [name for name, level in phase.levels.items() if reached(start.y, start.vy, level)]
    if already:
        return start, next((n for n in already if n in STOPS), already[0])
    if end - start.t <= SHORTEST_PHASE:  # a phase of no length (a deploy at the exit: a static line): nothing to solve
        return start, None
    if _fill_integrated(settings, law):
        assert isinstance(law, InflationDrag)  # what _fill_integrated says
        return _integrate_fill(run, phase, law, start, end)
    free, rows, fitted = _free_end(run, phase, law, start, end)
    if free:
        # nothing but an altitude can end the phase: solve straight to it. Not under a heading programme
        # still to come: with a free end the grid's times are the solve's unknowns, and the programme's
        # rows must be grid points (measured: 20-s elements missed a quarter turn, 1.5 km off 70 s on)
        longest, most, growth = _elements(run, phase, law, True)
        if fitted:
            longest, most = _fit_elements(jump, settings, law, start, phase), settings.table_fit_piece
        ended = _solve_to_level(run, phase, law, start, longest, most, growth, rows, fitted)
        if ended is not None:
            return ended
    longest, most, growth = _elements(run, phase, law, _uniform_wind(jump))
    lowest = min(phase.levels.values())
    horizon = most
    fresh = True  # the first piece starts at an event, where the dynamics change
    solving = settings  # a fill's pieces may be solved to a looser tolerance (below)
    while True:
        stop = min(end, start.t + min(horizon, _time_to(jump, law, start, lowest)))
        first = _first_element(settings, jump, law, start, longest) if fresh else longest
        time, is_output = _piece_grid(run, phase, law, start, stop, fresh, (first, longest, growth))
        try:
            with build_model(jump, time, phase=law, start=start, settings=solving, speed=False) as model:
                if run.warm is not None:
                    run.warm.apply(model.gekko)
                solution = solve(model)
                if run.warm is not None:
                    run.warm.capture(model.gekko)
        except SolveError:
            if math.isfinite(law.length) and solving.tolerance < FILL_TOLERANCE:
                # a gliding canopy's fill of 0.5 to 1 s pulls 20 g: its residuals at 1e-10 are the rounding of
                # forces of 1e4 N, and no piece of it converged; at 1e-8 it lands within 0.3 mm of scipy's
                solving = dataclasses.replace(settings, tolerance=FILL_TOLERANCE)
                run.retries += 1
                continue
            # A shorter piece starts nearer its flat initial guess; give up only when short.
            halved = _halved(settings, stop - start.t)
            if halved is None:
                raise
            run.retries += 1
            horizon = halved
            continue
        run.count(solution)
        horizon = most
        after = solution.t > start.t
        hit = _first_event(solution, phase.levels, jump.jumper.mass)
        last = stop if hit is None else hit[2].t
        # a deploy at the piece's start is the piece's (a pull at the exit, as accurate has it: t = 0 was none)
        if phase.deploy_at is not None and start.t <= phase.deploy_at < last and run.deploy is None:
            run.deploy = (solution.state(int(np.searchsorted(solution.t, phase.deploy_at))), "time")
            run.open_at_once(run.deploy[0])
        if hit is not None:
            name, index, state = hit
            if index > 0:
                state = _refine_crossing(run, law, solution, index, phase.levels[name]) or state
            run.take(solution, is_output & after & (np.arange(time.size) < index) & (solution.t < state.t))
            run.record_peak(law, solution, max(index, 1))
            run.row(law, state)
            return state, name
        run.take(solution, is_output & after)
        run.record_peak(law, solution, time.size)
        start = solution.state(time.size - 1)
        fresh = False  # a continuation starts where the solution is smooth: no refinement
        if stop >= end:
            run.row(law, start)
            return start, None


def _free_end(run: _Run, phase: Phase, law: DragLaw, start: State, end: float) -> tuple[bool, np.ndarray | None, bool]:
    """Whether :func:`_solve_phase` solves `phase` from `start` to `end` [s] with a free end first.

    With the wind table's rows it is then solved on (:func:`_table_rows`)
    and whether a long table is fitted (:func:`_fits_table`). The
    fixed-time pieces solve what a free end does not.
    """
    jump, settings = run.jump, run.settings
    rows = _table_rows(jump, settings)
    fitted = rows is None and _fits_table(jump, settings)
    steered = any(k > start.t for k in law.knots)  # a heading programme's rows ahead (a gliding canopy)
    free = settings.free_end and math.isinf(end) and phase.deploy_at is None and not steered
    # a climbing start (out of a climbing aircraft) is below a level near it twice in a free end's
    # time, once backwards: the solve found that root (a pull 1 m below the exit at -0.02 s, 300 m
    # off on the ground). Fixed-time pieces march forward over the apex.
    free = free and start.vy <= 0.0
    return free and (_uniform_wind(jump) or rows is not None or fitted), rows, fitted


def _first_element(settings: Settings, jump: Jump, law: DragLaw, start: State, longest: float) -> float:
    """The first element [s] of a phase's first fixed-time piece under `law` from `start` (at most `longest`).

    A fraction ``first_fraction`` of the start's time constant, and of an
    inflation's length; `longest` where the inflation's peak is integrated.
    """
    if _integrated(settings, law):
        return longest
    first = min(longest, settings.first_fraction * _transient(jump, law, start))
    if math.isfinite(law.length):
        first = min(first, law.length / (5.0 * settings.inflation_elements))
    return first


#: The phases by name, as the message of a grid too fine names them.
_PHASE_WORDS = {
    "freefall": "the free fall",
    "inflation": "the inflation",
    "open": "the open-canopy descent",
    "approach": "the approach",
    "report": "the report's model",
}


def _piece_grid(
    run: _Run,
    phase: Phase,
    law: DragLaw,
    start: State,
    stop: float,
    fresh: bool,
    layout: tuple[float, float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The grid of a fixed-time piece of `phase` from `start` to `stop` [s] and its outputs (:func:`_segment_grid`).

    `fresh`: the phase's first piece, refined after its start. `layout` is
    the first and longest elements [s] and their growth [-] if known
    (default: the settings', :func:`_elements`).

    Raises
    ------
    ParameterError
        If the grid would have more than :data:`MAX_GRID_POINTS` points:
        naming the setting that made it so fine and the value it needs
        (:func:`_too_fine`), before the grid is made.
    """
    if layout is None:
        longest, _, growth = _elements(run, phase, law, _uniform_wind(run.jump))
        first = _first_element(run.settings, run.jump, law, start, longest) if fresh else longest
        layout = (first, longest, growth)
    try:
        time, is_output = _segment_grid(run, law, start, stop, *layout, most=MAX_GRID_POINTS)
    except GridTooFine:
        time = None
    if time is None or time.size > MAX_GRID_POINTS:
        raise _too_fine(run, phase, law, start, stop, fresh, layout)
    return time, is_output


def _fits(run: _Run, phase: Phase, law: DragLaw, start: State, stop: float, fresh: bool) -> bool:
    """Whether the piece's grid (:func:`_piece_grid`) under the run's settings has at most :data:`MAX_GRID_POINTS` points."""
    longest, _, growth = _elements(run, phase, law, _uniform_wind(run.jump))
    first = _first_element(run.settings, run.jump, law, start, longest) if fresh else longest
    try:
        time, _ = _segment_grid(run, law, start, stop, first, longest, growth, most=MAX_GRID_POINTS)
    except GridTooFine:
        return False
    return time.size <= MAX_GRID_POINTS


def _least(fits: Callable[[float], bool], low: float, high: float) -> float:
    """The least value above `low` for which `fits` (false at `low`, true at `high`, monotone), rounded up to 3 digits."""
    while high > low * (1.0 + 1e-4):
        # a geometric search, in logarithms: a first_fraction of 1e-300 is 300 decades from 1, and 1e-300² is 0
        middle = math.exp(0.5 * (math.log(low) + math.log(high)))
        if not low < middle < high:
            break
        low, high = (low, middle) if fits(middle) else (middle, high)
    return rounded_up(high)


#: The settings a grid too fine is blamed on (:func:`_too_fine`), in this order: the largest value each may take
#: (:class:`~paratrooper.gekko.settings.Settings`), and its unit.
_GRID_SETTINGS = {"approach_step": (100.0, " s"), "first_fraction": (1.0, "")}


def _too_fine(
    run: _Run, phase: Phase, law: DragLaw, start: State, stop: float, fresh: bool, layout: tuple[float, float, float]
) -> ParameterError:
    """The error for a piece whose grid has more than :data:`MAX_GRID_POINTS` points, naming the setting that made it.

    The approach's step (``approach_step``), then the first element's
    fraction of the start's time constant (``first_fraction``): the first
    whose largest value alone brings the piece within the bound, with the
    least value that does; otherwise the phase's
    :class:`~paratrooper.gekko.settings.Elements` (``elements`` or
    ``uniform_wind``), with the layout.
    """
    settings, where = run.settings, _PHASE_WORDS.get(phase.name, f"the phase {phase.name!r}")
    span = f"{where} from t = {start.t:.6g} s to {stop:.6g} s"
    first, longest, growth = layout
    what = {}
    if phase.step is not None:  # the approach's step is the settings' (:func:`plan`)
        what["approach_step"] = f"its elements of at most {settings.approach_step:.3g} s"
    if fresh and not _integrated(settings, law):
        tau = _transient(run.jump, law, start)
        what["first_fraction"] = (
            f"its first element of {first:.3g} s (first_fraction of the start's time constant, {tau:.3g} s)"
        )

    def fits(name: str, value: float) -> bool:
        changed = dataclasses.replace(settings, **{name: value})  # type: ignore[arg-type]  # a float field
        step = dataclasses.replace(phase, step=changed.approach_step) if phase.step is not None else phase
        return _fits(dataclasses.replace(run, settings=changed), step, law, start, stop, fresh)

    for name, (largest, unit) in _GRID_SETTINGS.items():
        given = getattr(settings, name)
        if name not in what or given >= largest or not fits(name, largest):
            continue  # this setting alone does not bring the piece within the bound
        least = _least(functools.partial(fits, name), given, largest)
        return ParameterError(
            name,
            f"must be at least {least:.3g}{unit} for {span}, got {shown(given)}: {what[name]} would "
            f"lay out more than {MAX_GRID_POINTS} grid points there, at most {MAX_GRID_POINTS} in one solve",
        )
    uniform = _uniform_wind(run.jump) and settings.uniform_wind is not None  # whose elements (:meth:`elements_for`)
    return ParameterError(
        "uniform_wind" if uniform else "elements",
        f"{settings.name!r} lays out more than {MAX_GRID_POINTS} grid points in {span} (elements from {first:.3g} s, "
        f"growing by {growth:g} up to {longest:.3g} s), at most {MAX_GRID_POINTS} in one solve: give longer elements",
    )


def _check_grids(run: _Run) -> None:
    """Refuse, before any solve, settings that lay out a piece of more than :data:`MAX_GRID_POINTS` points.

    The pieces whose grid the jump alone gives: the first phase's first
    piece from the exit, exactly as it will be laid out (:func:`_piece_grid`),
    and for a jump to the ground the approach's pieces
    (:func:`_check_approach`). A phase solved with a free end first is
    left to its own grids. The other phases start where the solves take
    them: their pieces are refused as they are laid out, as these are,
    naming the setting.

    Measured before: an ``approach_step`` of 1e-9 s took 23 GB (killed by
    the system), 1e-6 s was refused after 9.8 s of solves as the model's
    "time" (5837958 grid times); a ``first_fraction`` of 1e-300, "time" too.
    """
    jump, settings = run.jump, run.settings
    phases = plan(jump, settings)
    phase, start = phases[0], jump.exit.state()
    law = phase.law(jump, start)
    if law is not None:
        law = glide_law(jump, law, None)
        end = min(jump.duration, phase.until, start.t + law.length)
        if _fixed_pieces(run, phase, law, start, end):
            _, most, _ = _elements(run, phase, law, _uniform_wind(jump))
            stop = min(end, start.t + min(most, _time_to(jump, law, start, min(phase.levels.values()))))
            _piece_grid(run, phase, law, start, stop, True)
    if phases[-1].name == "approach" and math.isinf(jump.duration):
        _check_approach(run, phases[-1], phases[-2].levels["approach"])


def _fixed_pieces(run: _Run, phase: Phase, law: DragLaw, start: State, end: float) -> bool:
    """Whether :func:`_solve_phase` lays `phase` out in fixed-time pieces from `start` at once (:func:`_free_end`)."""
    if any(reached(start.y, start.vy, level) for level in phase.levels.values()):
        return False  # ended where it starts
    if end - start.t <= SHORTEST_PHASE or _fill_integrated(run.settings, law):
        return False
    return not _free_end(run, phase, law, start, end)[0]


def _check_approach(run: _Run, phase: Phase, level: float) -> None:
    """Refuse an ``approach_step`` that lays the approach of a jump to the ground out on too many points.

    The approach starts at its height `level` [m], at a time and speed the
    solves give, and its first piece lasts ``min(piece, 1.3·h/v_t + v_t/g +
    2 s)`` (:func:`_time_to`, at the canopy's steady speed ``v_t``), ``P``
    whatever they are. Its elements are at most ``s = approach_step``
    wide, after first elements growing by ``g`` up to it, which span at
    most ``s·g/(g - 1)``: the piece has at least ``(P - s·g/(g - 1))/s + 1``
    points, at most :data:`MAX_GRID_POINTS` in one solve, so
    ``s ≥ P/(MAX_GRID_POINTS - 1 + g/(g - 1))``. A step that passes may
    still lay out more with its outputs and its first elements: the piece
    is refused when it is laid out (:func:`_piece_grid`).
    """
    jump, settings = run.jump, run.settings
    start = State(t=0.0, x=0.0, y=level, vx=0.0, vy=0.0)
    law = glide_law(jump, phase.law(jump, start), 0.0)
    if law is None or not _fixed_pieces(run, phase, law, start, math.inf):
        return
    longest, most, growth = _elements(run, phase, law, _uniform_wind(jump))
    if longest != settings.approach_step:
        return  # the output step or a glide's phugoid is shorter: the approach's step does not lay it out
    piece = min(most, _time_to(jump, law, start, min(phase.levels.values())))
    ramp = growth / (growth - 1.0) if growth > 1.0 else 0.0  # the first elements' span, in steps
    if (piece / longest - ramp) + 1.0 <= MAX_GRID_POINTS:
        return
    least = rounded_up(piece / (MAX_GRID_POINTS - 1 + ramp))
    raise ParameterError(
        "approach_step",
        f"must be at least {least:.3g} s for the approach's pieces of {piece:.3g} s, got {shown(longest)}: its "
        f"elements would lay out more than {MAX_GRID_POINTS} grid points there, at most {MAX_GRID_POINTS} in one solve",
    )


def _elements(run: _Run, phase: Phase, law: DragLaw, uniform: bool) -> tuple[float, float, float]:
    """The longest element [s], the longest piece [s] and the growth of elements [-] of `phase` under `law`.

    `uniform`: laid out as for a wind that is the same at every height.
    """
    jump, settings = run.jump, run.settings
    elements = settings.elements_for(uniform)
    longest = phase.step if phase.step is not None else elements.longest
    if not settings.outputs_on_grid:
        longest = min(longest, jump.numerics.output_step)
    if _integrated(settings, law):  # equal elements: the peak between them is integrated
        longest = min(longest, law.length / settings.peak_elements)
    elif math.isfinite(law.length):  # an inflation: its drag changes over its whole length
        longest = min(longest, law.length / settings.inflation_elements)
    most = elements.freefall_piece if law.name == "freefall" else elements.piece
    if isinstance(law, GlideDrag) and law.name == "open":
        # a glide's phugoid does not settle: elements of a part of its period, no finer than those under a
        # varying wind (measured: enough for the well-damped phugoid of a slow canopy), and pieces of as
        # many elements as there (a solve's cost grows faster than its points)
        step = max(law.phugoid_period(jump) / settings.phugoid_elements, settings.elements.longest)
        if step < longest:
            longest = step
            most = min(most, step * settings.elements.piece / settings.elements.longest)
    # a round canopy's descent settles exponentially, and its elements grow faster; a glide's phugoid does not
    # (measured: a ram-air glide after a 0.5-s fill landed 10 mm off accurate on elements growing by 1.7)
    growth = elements.open_growth if _settles(jump, law) else elements.growth
    return longest, most, growth


def _settles(jump: Jump, law: DragLaw) -> bool:
    """Whether the phase's descent settles exponentially after its start: a round canopy's under the vector law.

    A gliding canopy's does not: its phugoid (:meth:`GlideDrag.phugoid_period`) is lightly damped.
    """
    return law.name == "open" and jump.drag_law == "vector" and not isinstance(law, GlideDrag)


def _predicted_table(jump: Jump, settings: Settings) -> bool:
    """Whether a wind table may be solved along a predicted path: free end, phases, no lift (the prediction has none)."""
    return settings.free_end and settings.plan == "phases" and jump.has_wind and jump.flat["glide_canopy"] is None


def _fits_table(jump: Jump, settings: Settings) -> bool:
    """Whether the jump's long wind table is fitted along a path predicted once a phase, with a free end (``table_fit_*``).

    Asked where :func:`_table_rows` is None: a table that bends more than
    ``table_rows`` times between the exit and the ground.
    """
    steps = settings.table_fit_freefall > 0.0 and settings.table_fit_open > 0.0
    return steps and _predicted_table(jump, settings) and jump.wind.needs_track


def _fit_elements(jump: Jump, settings: Settings, law: DragLaw, start: State, phase: Phase) -> float:
    """The longest element [s] of a phase under a long wind table fitted along its path (``table_fit_*``).

    In free fall ``table_fit_freefall``: its time constant ``v_t/g`` of 5 s
    and more spans tens of rows, whose bends it averages. Under the open
    canopy ``table_fit_open``, and no more than ``table_fit_rows`` of the
    table's bends between the phase's start and its lowest level, at their
    mean spacing and the canopy's terminal speed: the descent's time
    constant (under a second) is shorter than the time between rows, so
    each bend starts a transient of the air-relative velocity, whose square
    adds to the drag, that the elements must follow.
    """
    if law.name != "open":
        return settings.table_fit_freefall
    lowest = min(phase.levels.values())
    rows = table_kinks(jump.wind)
    crossed = 0 if rows is None else int(np.count_nonzero((rows < start.y) & (rows > lowest)))
    if crossed == 0:
        return settings.table_fit_open
    spacing = (start.y - lowest) / crossed / _terminal(jump, law)  # [s]
    return min(settings.table_fit_open, settings.table_fit_rows * spacing)


def _table_rows(jump: Jump, settings: Settings) -> np.ndarray | None:
    """The altitudes [m] where the jump's wind table bends, if its phases are solved on them (``table_rows``).

    None unless the settings solve with a free end and the wind is a table
    that bends at most ``table_rows`` times between the exit and the ground,
    under a canopy without lift (the prediction that places the rows has none).
    With an atmosphere table, its rows between the exit and the ground too,
    where wind and atmosphere together stay within ``table_rows``
    (:func:`_air_on_rows`).
    """
    if settings.table_rows <= 0 or not _predicted_table(jump, settings):
        return None
    rows = table_kinks(jump.wind)
    if rows is None:
        return None
    rows = _between(jump, rows)
    if rows.size > settings.table_rows:
        return None
    if isinstance(jump.air, TabulatedAtmosphere):
        both = np.union1d(rows, _between(jump, np.asarray(jump.air.altitudes, dtype=float)))
        rows = both if both.size <= settings.table_rows else rows
    return rows


def _between(jump: Jump, rows: np.ndarray) -> np.ndarray:
    """The altitudes of `rows` [m] strictly between the jump's ground and its exit."""
    return rows[(rows > jump.ground_elevation) & (rows < jump.exit.altitude)]


def _air_on_rows(jump: Jump, rows: np.ndarray) -> bool:
    """Whether every row of the jump's atmosphere table between its exit and the ground is one of `rows` [m].

    Then a grid with a point at each of `rows` the solution crosses has
    each element in one layer of the table, and ``ln ρ`` is declared as
    that layer's own law (:func:`paratrooper.build_model` ``air_layers``):
    one straight line where the table's corners cost a square root for
    each row the jump may cross.
    """
    if not isinstance(jump.air, TabulatedAtmosphere):
        return False
    return bool(np.all(np.isin(_between(jump, np.asarray(jump.air.altitudes, dtype=float)), rows)))


def _settling_times(
    run: _Run, law: DragLaw, start: State, end: float, first: float, longest: float, growth: float
) -> np.ndarray:
    """Grid times [s] from `start` to `end` of a descent that settles exponentially (:func:`_settles`).

    Parameters
    ----------
    run : _Run
        The run: its jump and settings.
    law : DragLaw
        The phase's drag law, whose terminal speed ``v_t`` gives the time constant ``τ = v_t/g``.
    start : State
        The state the grid starts from: its time [s] and how far its
        air-relative velocity is from the steady descent.
    end : float
        The grid's last time [s].
    first : float
        The first element [s].
    longest : float
        The longest element [s].
    growth : float
        The growth of the elements [-] until the descent has settled (Notes);
        the settings' ``settled_growth`` after.

    Returns
    -------
    ndarray
        The grid times [s] (:func:`paratrooper.gekko.grid.refined_times`).

    Notes
    -----
    The air-relative velocity's distance ``Δ`` from the steady descent
    ``(0, −v_t, 0)`` decays about as ``Δ·exp(−t/τ)``, so it is below a
    fraction ``ε`` of ``v_t`` after ``τ·ln(Δ/(ε·v_t))``. The descent counts as
    settled ``τ·(settled_after + ln(1 + Δ/v_t))`` after `start`: the
    settings' ``settled_after`` time constants from a start near the steady
    descent (a round canopy at the end of its fill), more from one far
    from it (a canopy opened at once at a wingsuit's 45 m/s, level).
    """
    settings, jump = run.settings, run.jump
    terminal = _terminal(jump, law)
    wx, wz = jump.wind.at(start.y)
    off = math.hypot(start.vx - float(wx), start.vy + terminal, start.vz - float(wz)) / terminal
    settled = (settings.settled_after + math.log1p(off)) * terminal / jump.gravity
    return refined_times(start.t, end, first, longest, growth, settled, settings.settled_growth)


def _next_piece(start: State, target: float, duration: float, most: float) -> tuple[int, float]:
    """How many free-end pieces are left from `start` down to `target`, and the altitude the next one ends at.

    Parameters
    ----------
    start : State
        Where the next piece starts.
    target : float
        The level the last piece ends on [m].
    duration : float
        The estimated time from `start` to `target` [s].
    most : float
        The longest piece [s].

    Returns
    -------
    pieces : int
        ``⌈duration/most⌉``, at least 1.
    level : float
        The next piece's end [m]: `target` for the last piece, otherwise
        one equal drop in altitude, ``y − (y − target)/pieces``.
    """
    pieces = max(1, math.ceil(duration / most))
    return pieces, target if pieces == 1 else start.y - (start.y - target) / pieces


def _row_grid(
    run: _Run,
    law: DragLaw,
    start: State,
    target: float,
    first: float,
    longest: float,
    growth: float,
    most: float,
    rows: np.ndarray,
) -> tuple[np.ndarray, float, int, np.ndarray] | None:
    """The grid of the next free-end piece from `start` toward `target` [m] under a wind table bending at `rows`.

    Returns the grid [s] (its end the predicted time at the piece's end), the
    altitude the piece ends at [m], the number of pieces left to `target`
    and an altitude inside the table's layer of each element [m]
    (:func:`paratrooper.build_model` ``wind_layers``), or None if the
    predicted path does not reach `target`. The grid has a point where the
    predicted path crosses each of `rows` above the piece's end. Under the
    vector law's open canopy the elements after each start again from the
    settings' ``row_first`` of the descent's time constant ``v_t/g`` and
    grow by ``row_growth``, for the transient of the air-relative velocity
    that the wind's change of slope starts. After a row that bends sharply
    for the phase (:func:`_sharp_rows`) they start again, in free fall too,
    from ``sharp_first`` of ``v_t/g`` and grow by ``sharp_growth`` (under
    the open canopy until ``settled_after`` time constants, then by
    ``settled_growth``), as after an event.
    """
    jump, settings = run.jump, run.settings
    settles = _settles(jump, law)
    terminal = _terminal(jump, law)
    settle = terminal / jump.gravity

    horizon = start.t + 4.0 * _time_to(jump, law, start, target)
    inside = rows[(rows < start.y) & (rows > target)]
    times = predict_crossings(
        jump, law.value, start, [target, *inside.tolist()], horizon, added_mass=law.added_mass_value
    )
    if not np.isfinite(times[0]):
        return None
    pieces, level = _next_piece(start, target, times[0] - start.t, most)
    end = float(times[0])
    if pieces > 1:
        end = float(predict_crossings(jump, law.value, start, [level], horizon, added_mass=law.added_mass_value)[0])
    crossed = sorted((float(t), float(h)) for t, h in zip(times[1:], inside, strict=True) if h > level)
    crossed = [(t, h) for t, h in crossed if start.t + ROW_GAP < t < end - ROW_GAP]
    marks = [t for t, _ in crossed]
    sharp = _sharp_rows(jump, settings, settles, settle, [h for _, h in crossed])
    if not settles:
        # elements of at most `longest`, growing by `growth`, already follow the free fall's
        # settling (v_t/g of 5 s and more): a point at each row is all the table needs, but
        # after a sharp bend the air-relative velocity's transient is refined as after an event
        restarts = [t for (t, _), s in zip(crossed, sharp, strict=True) if s]
        bounds = [start.t, *restarts, end]
        parts = [refined_times(start.t, bounds[1], first, longest, growth)]
        for a, b in itertools.pairwise(bounds[1:]):
            parts.append(refined_times(a, b, settings.sharp_first * settle, longest, settings.sharp_growth))
        others = [t for (t, _), s in zip(crossed, sharp, strict=True) if not s]
        # the sharp rows' points stay: moved onto another row, a sharp row's bend fell inside an element
        time = with_marks(np.unique(np.concatenate(parts)), others, settings.row_stretch, fixed=restarts)
    else:
        bounds = [start.t, *marks, end]
        parts = [_settling_times(run, law, start, bounds[1], first, settings.settled_step, growth)]
        for a, b, s in zip(bounds[1:-1], bounds[2:], sharp, strict=True):
            # the air-relative velocity settles to the wind's new slope with the descent's time constant
            if s:
                parts.append(
                    refined_times(
                        a,
                        b,
                        settings.sharp_first * settle,
                        settings.settled_step,
                        settings.sharp_growth,
                        settings.settled_after * settle,
                        settings.settled_growth,
                    )
                )
            else:
                parts.append(
                    refined_times(a, b, settings.row_first * settle, settings.settled_step, settings.row_growth)
                )
        time = np.unique(np.concatenate(parts))
    # each element lies in one layer of the table, between the rows crossed before and after it
    edges = np.array([start.y, *(h for _, h in crossed), level])
    middles = 0.5 * (edges[:-1] + edges[1:])
    layers = middles[np.searchsorted(np.asarray(marks, dtype=float), time, side="right")]
    return time, level, pieces, layers


def _sharp_rows(jump: Jump, settings: Settings, settles: bool, settle: float, crossed: list[float]) -> list[bool]:
    """Whether each of the table's rows at the altitudes `crossed` [m] bends sharply for the phase's elements.

    A row bends sharply when the change of the wind's slope there
    (:func:`paratrooper.physics.wind.table_bends`) times the phase's time
    constant `settle` (``v_t/g``) [s] is more than the settings'
    ``sharp_bend_open`` (a descent that settles, `settles`) or
    ``sharp_bend_freefall`` (0: none is). That product is the transient
    of the air-relative velocity that the bend starts, as a fraction of
    ``v_t``: the wind as the jumper meets it changes its rate by the change
    of slope times the descent rate, which the drag answers within
    ``v_t/g``. A row of an atmosphere table's alone bends nothing.
    """
    bound = settings.sharp_bend_open if settles else settings.sharp_bend_freefall
    bends = table_bends(jump.wind)
    if bound <= 0.0 or bends is None:
        return [False] * len(crossed)
    change = dict(zip(bends[0].tolist(), bends[1].tolist(), strict=True))
    return [change.get(h, 0.0) * settle > bound for h in crossed]


def _fit_grid(
    run: _Run,
    law: DragLaw,
    start: State,
    target: float,
    first: float,
    longest: float,
    growth: float,
    most: float,
    path: PredictedPath,
) -> tuple[np.ndarray, float, int, np.ndarray]:
    """The grid of the next free-end piece from `start` toward `target` [m] along the phase's predicted `path`.

    Returns the grid [s] (its end the predicted time at the piece's end),
    the altitude the piece ends at [m], the number of pieces left to
    `target` and the predicted altitude at each grid time [m], where a long
    wind table is fitted (:func:`paratrooper.build_model` ``wind_track``).
    The pieces are equal drops in altitude of at most `most` [s] each, as
    without a table; the elements at most `longest` [s], growing by
    `growth` (under the vector law's open canopy by the settings' settled
    growth once the descent has settled). The piece starts where the last
    one's solution ended, on the path within the solve's tolerance: the
    path's clock is read from the altitude there.
    """
    origin = path.time_at(start.y)
    pieces, level = _next_piece(start, target, path.end - origin, most)
    end = start.t + path.time_at(level) - origin
    time = _fit_times(run, law, start, end, first, longest, growth)
    return time, level, pieces, path.altitude(time - start.t + origin)


def _fit_times(
    run: _Run, law: DragLaw, start: State, end: float, first: float, longest: float, growth: float
) -> np.ndarray:
    """Grid times [s] from `start` to `end` of a phase under a fitted table (:func:`_fit_grid`)."""
    if _settles(run.jump, law):
        return _settling_times(run, law, start, end, first, longest, growth)
    return refined_times(start.t, end, first, longest, growth)


def _smooth_longest(
    run: _Run, law: DragLaw, start: State, first: float, longest: float, most: float, growth: float, path: PredictedPath
) -> tuple[float, float]:
    """The longest element and piece [s] of a phase under a fitted table: longer where the table is smooth.

    The uniform wind's longest element, halved until what the table's fit
    along the path on those elements smooths away moves the phase's end by
    at most the settings' ``table_smooth_error``
    (:func:`~paratrooper.physics.predict.wind_error_effect`, with the
    descent's time constant ``v_t/g`` and its mean rate), with the uniform
    wind's pieces; `longest` and `most` (the elements that follow a rough
    table's every bend, and their pieces) if none does.

    Notes
    -----
    A smooth table of many rows (a forecast's levels interpolated) is
    followed by the quadratic pieces of long elements to far below a
    millimetre; a rough one (a radiosonde's) leaves tenths of a metre per
    second unfollowed, whose drag alone lengthens a canopy's descent by
    hundredths of a second, and keeps `longest`. The error is sampled at a
    quarter of the time between the table's rows crossed and of the time
    constant, whichever is less.
    """
    jump, settings = run.jump, run.settings
    origin = path.time_at(start.y)
    span = path.end - origin
    top, bottom = float(path.altitude(origin)), float(path.altitude(path.end))
    if span <= 0.0 or top <= bottom:
        return longest, most
    settle = _terminal(jump, law) / jump.gravity
    descent = (top - bottom) / span
    rows = table_kinks(jump.wind)
    crossed = 0 if rows is None else int(np.count_nonzero((rows < top) & (rows > bottom)))
    step = min(settle, span / max(crossed, 1)) / 4.0
    samples = np.linspace(origin, path.end, max(3, math.ceil(span / step) + 1))
    at = path.altitude(samples)
    wind = float(np.max(np.hypot(*(np.asarray(w, dtype=float) for w in jump.wind.at(at)))))
    dt = float(samples[1] - samples[0])
    uniform = settings.elements_for(True)
    candidate = uniform.longest
    while candidate > longest:
        time = _fit_times(run, law, start, start.t + span, min(first, candidate), candidate, growth)
        error = jump.wind.track_residual(path.altitude(time - start.t + origin), at)
        if wind_error_effect(dt, error, settle, descent, wind) <= settings.table_smooth_error:
            return candidate, uniform.freefall_piece if law.name == "freefall" else uniform.piece
        candidate /= 2.0
    return longest, most


def _halved(settings: Settings, length: float) -> float | None:
    """The length [s] a failed piece of `length` [s] is solved again on: half of it; None if already ``min_piece``.

    A shorter piece starts nearer its flat initial guess (the fixed-time
    pieces of :func:`_solve_phase`), and a free end's shorter piece crosses
    fewer of a table's layers with its time scale free (:func:`_solve_to_level`).
    """
    return None if length <= settings.min_piece else 0.5 * length


#: Relative margin [-] of :func:`_is_motion`'s speed bound, for the solve's own error: the bound holds for
#: the motion itself, and a solution is within its tolerance of one (``fast``'s landing speeds within
#: 1e-3 m/s of ``accurate``'s, tests/test_fast.py; 1 % of a free fall's bound of 80 m/s is 800 times that).
#: The non-physical root it refuses was 5.5 times the bound (docs/wind_tables.md).
SPEED_MARGIN = 0.01


def speed_bound(jump: Jump, law: DragLaw, start: State, top: float, bottom: float) -> float:
    """The fastest [m/s] a body under `law` moves through the air from `start` between altitudes `bottom` and `top` [m].

    Parameters
    ----------
    jump : Jump
        The jump: its mass, gravity, atmosphere and wind.
    law : DragLaw
        The phase's drag law, without lift (a lift's side force can do work
        on the air-relative velocity: :mod:`paratrooper.gekko.glide`).
    start : State
        Where the motion starts.
    top, bottom : float
        The highest and lowest altitude of the motion [m].

    Returns
    -------
    float
        ``sqrt(|u₀|² + v_t²) + V`` [m/s]: ``u₀`` the air-relative velocity at
        `start`, ``v_t`` the steady speed in the thinnest air (``c`` read at
        `top`) under the strongest gravity (at `bottom`), ``V`` the total
        variation of the wind from `bottom` to `top`.

    Notes
    -----
    The air-relative velocity ``u = v − w(y)`` obeys
    ``M·u̇ = −m·g·ŷ + D(u) − M·ẇ``, the drag ``D`` against ``u``. Under the
    vector law ``d|u|/dt ≤ (m·g − c·|u|²)/M + |ẇ|``, so above ``v_t = sqrt(m·g/c)``
    only the wind's change along the path makes ``|u|`` grow, by at most
    ``∫|dw/dy|·|dy| = V`` on a path that only descends (no lift: ``v_y`` stays
    negative from a start that does not climb, :func:`_free_end`); hence
    ``|u| ≤ max(|u₀|, v_t) + V``. Under the component law each horizontal
    component of ``u`` only shrinks but for the wind's change and the
    vertical one stays within ``max(|u_y0|, v_t)``, whose sum of squares is
    within ``(sqrt(|u₀|² + v_t²) + V)²``: the one bound holds for both laws.
    ``V`` is exact for a table (its interpolant read at its bends) and a
    uniform wind (0), the winds a free end is solved under.
    """
    wx, wz = (np.asarray(w, dtype=float) for w in wind_at(jump, start.y))
    u0 = math.sqrt((start.vx - float(wx)) ** 2 + start.vy**2 + (start.vz - float(wz)) ** 2)
    c = law.value(jump, start.t, top)
    g = float(gravity_at(jump.gravity, jump.gravity_model, bottom))
    terminal = steady_speed(jump.jumper.mass, g, c) if c > 0.0 else math.inf
    bends = table_kinks(jump.wind)
    inside = np.array([]) if bends is None else bends[(bends > bottom) & (bends < top)]
    heights = np.concatenate([[bottom], inside, [top]])
    wx, wz = (np.asarray(w, dtype=float) for w in wind_at(jump, heights))
    variation = float(np.sum(np.hypot(np.diff(wx), np.diff(wz))))
    return math.sqrt(u0 * u0 + terminal * terminal) + variation


def _is_motion(jump: Jump, law: DragLaw, start: State, solution: Solution) -> bool:
    """Whether a free end's `solution` from `start` under `law` can be a motion of the body.

    Its times increase, and it is nowhere faster through the air (the
    table's own wind at its altitudes) than :func:`speed_bound` over the
    altitudes it spans, with :data:`SPEED_MARGIN`; a canopy with lift is held
    to the times alone. A free end's time scale is an unknown, and a table's
    wind is declared layer by layer (:func:`_row_grid`): a path stretched so
    that a thin layer's element lies far outside its layer meets that
    layer's straight line far beyond it, whose winds (15 m/s across 3 m: a
    change of 5 m/s a metre, 1000 m/s at 200 m) make a second root of the
    same equations, which IPOPT converged to.
    """
    t, s = solution.t, solution.states
    if not (np.all(np.isfinite(t)) and np.all(np.diff(t) > 0.0)):
        return False
    if isinstance(law, GlideDrag):
        return True
    y = np.asarray(s["y"], dtype=float)
    if not np.all(np.isfinite(y)):  # APMonitor's Inf read back as NaN: no motion, and no altitude to ask a wind of
        return False
    wx, wz = (np.asarray(w, dtype=float) for w in wind_at(jump, y))
    speed = np.sqrt((s["vx"] - wx) ** 2 + s["vy"] ** 2 + (s["vz"] - wz) ** 2)
    if not np.all(np.isfinite(speed)):
        return False
    # a motion descends from its start to its end, above the ground (build_model refuses an end below it):
    # the bound over those altitudes, whatever heights a root that is no motion claims
    bottom = max(float(np.min(y)), jump.ground_elevation)
    bound = speed_bound(jump, law, start, start.y, min(bottom, start.y)) * (1.0 + SPEED_MARGIN)
    return bool(np.all(speed <= bound))


def _solve_to_level(
    run: _Run,
    phase: Phase,
    law: DragLaw,
    start: State,
    longest: float,
    most: float,
    growth: float,
    rows: np.ndarray | None = None,
    fitted: bool = False,
) -> tuple[State, str] | None:
    """Solve `phase` from `start` to the first of its levels it reaches, with free end times.

    The jumper does not climb from `start` (:func:`_solve_phase` sends a climbing
    start to the fixed-time pieces), so the first level reached is the highest one
    below the start (on a tie, the first named). The phase is solved in
    pieces that each end at an altitude (:func:`paratrooper.build_model`
    with ``end_altitude``), of at most `most` [s] estimated, the last one on
    the level itself. Under a wind table that bends at `rows`, each piece
    has a grid point at each row (:func:`_row_grid`), and where they hold
    the atmosphere table's rows too its density is declared layer by layer
    (:func:`_air_on_rows`); under a long one
    (`fitted`), the table is fitted along the path predicted once for the
    whole phase (:func:`_fit_grid`). Each solve starts from the recorded
    solution of a like model when the run has warm starts. Returns None,
    and leaves the phase to the fixed-time pieces, if a solve fails or the
    predicted path does not reach the level. A solution that is no motion
    of the body (:func:`_is_motion`) is refused as a failed solve is, and its
    piece solved again on half its length (:func:`_halved`: the run is then
    ``recovered``), the phase left to the fixed-time pieces when it is
    already ``min_piece``.
    """
    jump, settings = run.jump, run.settings
    name = max(phase.levels, key=lambda n: phase.levels[n])  # mappings keep their order: a tie goes to the first
    target = phase.levels[name]
    settles = _settles(jump, law)
    first = (settings.settled_first if settles else settings.free_end_first) * _transient(jump, law, start)
    first = min(longest, first)
    terminal = _terminal(jump, law)
    layers = track = path = None
    layered_air = rows is not None and _air_on_rows(jump, rows)  # the atmosphere table's rows are grid points too
    if fitted:
        horizon = start.t + 4.0 * _time_to(jump, law, start, target)
        path = predict_path(jump, law.value, start, target, horizon, added_mass=law.added_mass_value)
        if path is None:
            return None
        if settings.table_smooth_error > 0.0:
            longest, most = _smooth_longest(run, law, start, first, longest, most, growth, path)
    piece = most  # the next piece's longest [s]: halved after a refused solve (below)
    while True:
        if rows is not None:
            laid = _row_grid(run, law, start, target, first, longest, growth, piece, rows)
            if laid is None:
                return None
            time, level, pieces, layers = laid
        elif path is not None:
            time, level, pieces, track = _fit_grid(run, law, start, target, first, longest, growth, piece, path)
        else:
            estimate = (start.y - target) / terminal + terminal / jump.gravity  # shapes the grid only
            pieces, level = _next_piece(start, target, estimate, piece)
            duration = (start.y - level) / terminal + terminal / jump.gravity
            if settles:
                time = _settling_times(run, law, start, start.t + duration, first, settings.settled_step, growth)
            else:
                time = refined_times(start.t, start.t + duration, first, longest, growth)
        try:
            with build_model(
                jump,
                time,
                phase=law,
                start=start,
                settings=settings,
                end_altitude=level,
                wind_layers=layers,
                air_layers=layers if layered_air else None,
                wind_track=track,
                speed=False,
            ) as model:
                if run.warm is not None:
                    run.warm.apply(model.gekko)
                solution = solve(model)
                moves = _is_motion(jump, law, start, solution)
                if run.warm is not None and moves:  # a refused root is no guess for a like jump
                    run.warm.capture(model.gekko)
        except SolveError:
            return None
        run.count(solution)
        if not moves:
            halved = _halved(settings, float(time[-1] - time[0]))
            if halved is None:
                return None
            run.retries += 1
            piece = halved
            continue
        piece = most
        run.take(solution, solution.t > start.t)
        run.record_peak(law, solution, solution.t.size)
        end = solution.state(solution.t.size - 1)
        start = State(t=end.t, x=end.x, y=level, vx=end.vx, vy=end.vy, z=end.z, vz=end.vz)
        first = longest  # a continuation starts where the solution is smooth: no refinement
        if pieces == 1:
            run.row(law, start)
            return start, name


def _event(state: State, trigger: str | None = None) -> Event:
    s = state
    return Event(t=s.t, x=s.x, y=s.y, z=s.z, vx=s.vx, vy=s.vy, vz=s.vz, v=s.speed, trigger=trigger)


def simulate(
    jump: Jump,
    settings: Settings | None = None,
    progress: Callable[[float], None] | None = None,
    *,
    warm: WarmStarts | None = None,
    opening_only: bool = False,
) -> JumpResult:
    """Simulate `jump` with GEKKO's IMODE 4, locally, from exit to touchdown or its duration.

    Parameters
    ----------
    jump : Jump
        The jump.
    settings : Settings, optional
        The numerical settings (default: those of the jump's fidelity,
        :func:`paratrooper.gekko.settings.settings_for`). A variant is made
        with :func:`dataclasses.replace`, e.g.
        ``replace(ACCURATE, crossing_points=17)``.
    progress : callable, optional
        Called after each solve with the fraction of the jump done so far
        [0 to 1]: of the height to the ground or of the duration, whichever
        is more; and with 1 when the run is done.
    warm : WarmStarts, optional
        The phases solved with a free end time start from these recorded
        solutions of a like jump, or record theirs into it (:func:`warm_starts`).
    opening_only : bool
        End the run where the canopy is open, at the end of its inflation
        (or its deploy, for one that opens at once), without the descent
        after it: what the guidance needs of a whole jump. The run's rows
        are the same as the whole run's up to there.

    Returns
    -------
    JumpResult
        Arrays at the output times (and at every event), the deploy, opening,
        landing and final events, and the solver diagnostics.

    Raises
    ------
    SolveError
        If a solve fails even on the shortest piece. GEKKO's run folders are
        removed in every case.

    Notes
    -----
    The jump is run as the phases of :func:`plan`, each by the one phase solver.
    At an instant where two phases meet, the table keeps the ending phase's
    row, with its drag law.
    """
    check_jump(jump)
    check_switch("opening_only", opening_only)  # "yes" was taken as True
    check_kind(warm, (WarmStarts, type(None)), "warm", "a WarmStarts (warm_starts) or None")
    check_runner(progress=progress)
    began = _time.perf_counter()
    settings = chosen_settings(settings, jump.numerics.fidelity)
    if settings.plan == "report" and jump.numerics.fidelity != "report":
        # the report's plan solves its one model: an AAD, a fill, an added mass or inverse-square gravity were
        # dropped without a word, and a duration to the ground overflowed; the jump's own rule for it says why
        try:
            dataclasses.replace(jump, numerics=dataclasses.replace(jump.numerics, fidelity="report"))
        except ParameterError as exc:
            raise ParameterError("settings", f"{settings.name!r} solves the report's own model only: {exc}") from None
    frame = air_frame(jump, settings)
    if frame is not None:
        relative, turn = frame
        return _from_air_frame(_simulate(relative, settings, progress, warm, began, opening_only), jump, *turn, began)
    return _simulate(jump, settings, progress, warm, began, opening_only)


def _simulate(
    jump: Jump,
    settings: Settings,
    progress: Callable[[float], None] | None,
    warm: WarmStarts | None,
    began: float,
    opening_only: bool = False,
) -> JumpResult:
    """:func:`simulate` in the frame it is given."""
    run = _Run(jump, settings, progress=progress, warm=warm)
    _check_grids(run)
    state = jump.exit.state()
    event: str | None = None
    for phase in plan(jump, settings):
        if opening_only and run.deploy is not None and phase.drag != "inflation":
            opened = phase.law(jump, state)
            if opened is not None and run.peak[0] == 0.0:  # no fill: the open canopy's drag at the deploy
                run.opened_at_once(opened, run.deploy[0])
            break  # only the opening was asked for
        law = phase.law(jump, state)
        if law is None:
            continue
        law = glide_law(jump, law, None if run.deploy is None else run.deploy[0].t)
        end = min(jump.duration, phase.until, state.t + law.length)
        begun = state
        state, event = _solve_phase(run, phase, law, state, end)
        run.integrate_peak(law, begun, state.t)
        if phase.deploys and event not in STOPS and state.t < jump.duration:
            run.deploy = (state, event or "time")
        if event in STOPS or state.t >= jump.duration:
            break
    deploy = opening = None
    if run.deploy is not None:
        deploy = _event(*run.deploy)
        opening = Opening(
            fill_time=fill_time_at(jump, run.deploy[0]),
            peak_force=run.peak[0],
            peak_drag_g=run.peak[0] / (jump.jumper.mass * jump.gravity),
            t_peak=run.peak[1],
            peak_load_g=run.load / (jump.jumper.mass * jump.gravity),
        )
    landing = None
    if event == "ground":
        s = state
        landing = Landing(t=s.t, x=s.x, z=s.z, vx=s.vx, vy=s.vy, vz=s.vz, speed=s.speed, drift=math.hypot(s.x, s.z))
    info = SolverInfo(
        status="success" if run.retries == 0 else "recovered",
        solves=run.solves,
        solve_time=run.solve_time,
        wall_time=_time.perf_counter() - began,
        grid_points=run.grid_points,
        nodes=settings.nodes,
        retries=run.retries,
        settings=settings.name,
        plan=settings.plan,
    )
    columns = dict(zip(COLUMNS, run.table().T, strict=True))
    if progress is not None:  # a landing's last row is carried to the ground between solves: 0.9997 was the end
        progress(1.0)
    return JumpResult(
        jump=jump,
        **columns,
        deploy=deploy,
        final=_event(state),
        landing=landing,
        opening=opening,
        solver=info,
        drag_trace=_trace(run, run.deploy[0].t) if run.deploy is not None else None,
    )


def air_frame(jump: Jump, settings: Settings) -> tuple[Jump, tuple[float, float, float, float]] | None:
    """`jump` in the frame of a uniform wind, turned into the plane of the air-relative motion, if the settings ask.

    Returns
    -------
    (Jump, (cos θ, sin θ, w_x, w_z)) or None
        The calm jump whose exit speed is the air-relative horizontal speed
        ``|u₀|`` at exit, and the turn and wind that bring its motion back
        (:func:`_from_air_frame`); None unless the settings' ``air_frame``,
        the vector drag law, a uniform wind that blows, the phases' plan and
        a canopy without lift (not a gliding one).

    Notes
    -----
    Under the vector law the forces are the drag ``−c(y)·|u|·u`` along the
    air-relative velocity ``u = v − w`` and gravity along ``−ŷ``; in a
    uniform wind ``u̇ = v̇``, so ``u`` obeys the equations of a calm jump
    started at ``u₀ = (V − w_x, 0, −w_z)``, and never leaves the vertical
    plane of ``u₀``: the motion is two-dimensional in a frame turned by
    ``θ = atan2(−w_z, V − w_x)`` and carried by the wind,
    ``x = x'·cos θ + w_x·t``, ``z = x'·sin θ + w_z·t``. Every event (time,
    altitude, ground) and every force on the jumper are the same in both
    frames; the canopy's fill time depends on the airspeed, the same too.
    The model then has four states instead of six and no wind terms.
    """
    if not (settings.air_frame and settings.plan == "phases" and jump.drag_law == "vector" and jump.has_wind):
        return None
    if not _uniform_wind(jump) or jump.flat["glide_canopy"] is not None:
        # a gliding canopy's lift follows its heading over the ground: not turned with the frame
        return None
    from paratrooper.physics.wind import UniformWind

    wx, wz = (float(w) for w in wind_at(jump, jump.exit.altitude))
    ux, uz = jump.exit.speed - wx, -wz
    speed = math.hypot(ux, uz)
    turn = (ux / speed, uz / speed) if speed > 0.0 else (1.0, 0.0)
    try:
        relative = dataclasses.replace(jump, exit=dataclasses.replace(jump.exit, speed=speed), wind=UniformWind())
    except ParameterError:  # an air-relative exit speed beyond the allowed aircraft speeds: solve as it is
        return None
    return relative, (*turn, wx, wz)


def _from_air_frame(
    result: JumpResult, jump: Jump, cos: float, sin: float, wx: float, wz: float, began: float
) -> JumpResult:
    """`result` of :func:`air_frame`'s calm jump, brought back to the ground frame of `jump`."""

    def event(e: Event) -> Event:
        x, z, vx, vz = e.x * cos + wx * e.t, e.x * sin + wz * e.t, e.vx * cos + wx, e.vx * sin + wz
        return Event(
            t=e.t, x=x, y=e.y, z=z, vx=vx, vy=e.vy, vz=vz, v=math.sqrt(vx**2 + e.vy**2 + vz**2), trigger=e.trigger
        )

    r, t = result, result.t
    x, z, vx, vz = r.x * cos + wx * t, r.x * sin + wz * t, r.vx * cos + wx, r.vx * sin + wz
    final = event(r.final)
    landing = None
    if r.landing is not None:  # the final state
        e = final
        landing = Landing(t=e.t, x=e.x, z=e.z, vx=e.vx, vy=e.vy, vz=e.vz, speed=e.v, drift=math.hypot(e.x, e.z))
    solver = dataclasses.replace(r.solver, wall_time=_time.perf_counter() - began)
    return dataclasses.replace(
        r,
        jump=jump,
        x=x,
        z=z,
        vx=vx,
        vz=vz,
        v=np.sqrt(vx**2 + r.vy**2 + vz**2),
        Fx=r.Fx * cos,
        Fz=r.Fx * sin,
        deploy=None if r.deploy is None else event(r.deploy),
        final=final,
        landing=landing,
        solver=solver,
    )


def _trace(run: _Run, deployed: float) -> tuple[np.ndarray, np.ndarray]:
    """The drag force at the solves' own points from the deploy at `deployed` [s] on, in time order, each time once.

    A canopy opened at once has its peak at the deploy, where the drag steps
    up: the grid's point there holds the free fall's side of the step, and
    takes the open canopy's (the report's jump began its trace at the exit
    and peaked 9 % under its opening's peak). A peak integrated over a fill
    may lie between the grid's points, a little above them.
    """
    t, force = np.array(run.trace, dtype=float).reshape(-1, 2).T
    t, first = np.unique(t, return_index=True)
    force = force[first]
    keep = t >= deployed
    t, force = t[keep], force[keep]
    peak, at = run.peak
    i = int(np.searchsorted(t, at))
    if i < t.size and t[i] == at:
        force[i] = max(force[i], peak)
    elif t.size == 0 and peak > 0.0:  # an opening_only run from a deploy at the exit solved no point after it
        t, force = np.array([at]), np.array([peak])
    return t, force


def warm_starts(nominal: Jump, settings: Settings | None = None) -> WarmStarts:
    """The solutions of `nominal`'s phases, as initial guesses for the solves of like jumps.

    `nominal` is simulated once, recording its solves with a free end time;
    a jump simulated with ``simulate(jump, warm=...)`` then starts each of
    its own from the recorded one of the same structure (the same equations
    on the same number of grid points), if any. A failed solve of `nominal`
    leaves fewer or no guesses: the solves without one start cold.
    """
    warm = WarmStarts()
    try:
        simulate(nominal, settings, warm=warm)
    except SolveError:
        pass
    return warm.freeze()
