"""Guidance of a gliding canopy to a target: GEKKO optimal control (IMODE 6).

From the opening point, the jumper flies a gliding canopy
(:class:`~paratrooper.physics.glide.GlideCanopy`) to the ground. The
heading is the only control: :func:`guide` finds the heading programme that
lands closest to a target, with the canopy's turn-rate limit and, if asked,
a straight final approach into the wind for the last seconds;
:func:`reachable_area` finds the boundary of the landing points the canopy
can reach at all.

The model is the simulation's
-----------------------------
The guidance optimises on the equations :func:`paratrooper.simulate`
integrates, declared by the same code: the runner's model of the open
gliding canopy (:func:`paratrooper.gekko.build.build_model` with the
canopy's drag law, :class:`~paratrooper.gekko.glide.GlideDrag`), the point
mass of :func:`~paratrooper.physics.equations.declare_motion` with the
canopy's drag, lift and side force, the jump's air density, gravity and
wind, started from the state where the jump's canopy flies (a whole jump,
:func:`jump_flight`) or from the canopy's trim glide (an opening at a
height, :meth:`Flight.start_state`). Only the heading's rate differs: here
it is the control. So the landing :func:`guide` returns is the one
``simulate`` gives with the programme it returns (checked within 0.05 m,
``tests/test_guide_simulate.py``; under power and log wind profiles within
1e-3 m for an MC-6 and 1e-2 m for a ram-air opened level at 9 m/s,
``tests/test_guide_profile.py``).

The optimal-control problem
---------------------------
States: the position ``x, y, z`` [m], the velocity ``v`` [m/s] and the
heading ``ψ`` [rad]. Control (a GEKKO ``MV``): the turn rate as a fraction
``u`` of its limit, ``ψ̇ = r_lim·u`` with ``|u| ≤ 1`` and ``r_lim =
min(r_max, TURN_PER_ELEMENT/Δt)``, changed at most by ``DMAX`` from one step
to the next when the canopy has a roll time, and with a small ``DCOST`` on
its moves so that, among the many programmes that hit a target, the solver
keeps one that turns little and seldom:

.. math::

    M\\,\\dot{\\mathbf v} = \\mathbf D + \\mathbf L(ψ, \\dot ψ) - m g\\,\\hat{\\mathbf y},
    \\quad \\dot{\\mathbf x} = \\mathbf v, \\quad \\dot ψ = r_{lim}\\,u,

    \\min\\ \\frac{(x_L - X)^2 + (z_L - Z)^2}{L^2}

with ``(x_L, z_L)`` the landing point and ``L`` the air distance of the
descent without steering (to scale the objective near 1).

The end at the ground
---------------------
The time under canopy hardly depends on the heading (not at all from a
trim start in constant air and a uniform wind, where the dynamic glide is
the trim glide exactly), so the horizon is fixed at the landing of scipy's
flight of the first guess (``solve_ivp`` on the runner's right-hand side,
:meth:`~paratrooper.gekko.glide.GlideDrag.forces`), and the objective's
landing is the end state carried on to the ground along its velocity,
``x + v_x·h`` with ``h = (y − y_g)/(−v_y)``, a few hundredths of a second
at most: its error is ``a·h²/2``, a few millimetres to centimetres under a
wind profile, whose wind falls to nothing at the ground. A free end time
(the runner's, ``end_altitude``) made every equation bilinear in the
duration, and IPOPT took 83 iterations at several times the cost of each
(measured). The landing a solve returns, and its miss, are scipy's flight
of the programme on from the last grid time 20 m above the ground
(:func:`_touchdown`): where the programme lands.

The grid has elements of at most ``step`` seconds (shorter just after the
opening, where the first turn is, while a start far from the canopy's trim
settles, :data:`SETTLING_STEP`, and under a power or log wind profile
toward the ground, :data:`GROUND_STEP`; :func:`fly` turns at most
:data:`TURN_PER_ELEMENT` over an element), each preceded by one of
:data:`SWITCH_WIDTH` where the turn rate may change (the ``MV`` moves
every second point, ``MV_STEP_HOR = 2``): over the long element the rate
is then exactly constant, so the heading is exactly linear between the
grid times and the heading table *is* the programme, as the runner flies it
(a row and a point :data:`~paratrooper.gekko.glide.SWITCH_WIDTH` after it).

The final approach is the last ``S`` seconds: the turn rate is forced to
zero there, and the heading at its start is fixed to the direction into
the mean wind over it (free if calm), on the whole turn of the first guess:
the heading is bounded to the guess's range and a margin, so the solver
stays on that side anyway.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from paratrooper.angles import compass, signed
from paratrooper.errors import ParameterError, SolveError
from paratrooper.gekko.glide import GlideDrag
from paratrooper.gekko.grid import check_step
from paratrooper.gekko.session import NotConverged
from paratrooper.gekko.settings import GekkoOptions
from paratrooper.lazy import CachedState
from paratrooper.physics.atmosphere import STANDARD_GRAVITY
from paratrooper.physics.drag import steady_speed
from paratrooper.physics.glide import GlideCanopy, heading_table
from paratrooper.physics.state import State
from paratrooper.physics.triggers import Trigger
from paratrooper.records import ReadOnly
from paratrooper.scenario.jump import Jump, Numerics
from paratrooper.scenario.schema import CANOPY_CHOICES, FLIGHT, PARAMETERS
from paratrooper.validation import LIMITS, check_limited, check_number, check_runner, check_whole, is_sequence, shown

#: Width of the element in which the turn rate may change [s] (see the module notes).
SWITCH_WIDTH = 1e-6
#: Longest element [s] by default. Measured on 1000-m MC-6 flights with 5
#: nodes: 1.5-1.9 s of solver time per target with 2-s elements, 3.7-5.2 s
#: with 1-s elements, the same hit (misses of 1e-4 to 3e-3 m either way).
#: 3-s elements took 40 % less solver CPU than 2-s ones on three targets in a
#: wind with a final approach (3.8 s against 6.3 s), with the same hits; the
#: landing is off scipy's flight of the same programme by at most 2.1e-4 m
#: (4.7e-5 m on 2-s elements) and, with ISA and a wind table, 1.2e-3 m
#: (4.4e-4 m): far below any miss that matters, for the time targets.
STEP = 3.0

#: The largest miss counted as a hit [m]: a canopy's whole flight seldom covers more.
MAX_HIT_TOLERANCE = 10_000.0
#: First element after the opening [s], and the growth of the next ones up to
#: the step: the turn rate is constant over an element, so short elements
#: let the first turn end when it should (measured: the farthest flight
#: behind an MC-6 came 0.17 m short of the exact answer on 1-s elements).
FIRST_STEP = 0.05
GROWTH = 1.5
#: A start far from the canopy's trim (a whole jump's canopy at the end of its
#: fill, climbing at up to 18 m/s) settles to it in a damped swing of a few
#: seconds' period, which 3-s elements do not follow; the elements after the
#: opening are at most :data:`SETTLING_STEP` [s] until the jerk of the
#: unsteered flight first falls below :data:`SETTLED` [m/s³]
#: (:meth:`Descent.settling`), and grow by :data:`GROWTH` from there. The
#: jerk, not the acceleration: the air's own changes (the density, a wind's
#: shear) change the acceleration over tens of seconds, which the elements
#: follow (an MC-6 opened at its trim glide 40 km up settles at once, its
#: acceleration growing to 0.7 m/s² in 10 s). Measured on a ram-air jump from
#: 1500 m opened at 1000 m under the ISA in a wind of (3, -1) m/s, flown
#: straight by :func:`fly` from its fill: 0.185 m off ``simulate``'s landing
#: on the 3-s elements; settled at 7.8 s, 2.7e-4 m on elements of 0.5 s to
#: then (10 more elements), 9.7e-4 m on 0.75 s, 2.0e-2 m on 1 s; 1.8e-4 m
#: settled below 0.3 m/s³ (at 10.2 s), 1.0e-3 m below 3 m/s³ (at 5.2 s). Over
#: six guidances of whole jumps (ram-air, sport, MC-6; one problem's count
#: changes erratically with its grid), IPOPT took 713 iterations on the 3-s
#: elements, 563 settled below 1 m/s³ and 561 below 0.3 m/s³. A canopy opened
#: at its trim glide has nothing to settle; an MC-6 at the end of its fill
#: settles in 1.4 s, where its elements are refined for its first turn anyway.
SETTLING_STEP = 0.5
SETTLED = 1.0
#: Under a power or log wind profile, whose slope grows as ``1/h`` toward the
#: ground, the elements shrink by :data:`GROWTH` toward the landing down to
#: this [s]: polynomials over a 3-s element do not follow the wind there, and
#: the solve aims by them. Measured on MC-6 flights opened at 300 m under a
#: log profile (3.2 m/s at 10 m; also ISA, inverse-square gravity and ground
#: at 800 m), the landing (scipy's, :func:`_touchdown`) was 0.12 and 0.27 m
#: from the target on the 3-s elements, 7 and 6 mm down to 0.3 s, 5 mm down
#: to 0.05 s; the solver's CPU 6.5 and 10.4 s, 4.4 and 6.0 s, 4.3 and 7.1 s.
#: A ram-air's under a power law: 11.0, 8.6 and 26.7 s. A whole MC-6 jump
#: from 2000 m over ground at 800 m (the same wind, 293 s under canopy):
#: 0.12 m, 7 and 6.5 mm from the target, on 6.3, 12.3 and 27.7 s of CPU.
GROUND_STEP = 0.3
#: Most elements of one solve: a longer flight gets longer elements.
MAX_ELEMENTS = 600
#: Collocation nodes per element. Measured on the farthest flight behind an
#: MC-6 (a half turn at 72 degrees/s): the landing is off the exact flight of
#: its own heading table by 1.7e-2 m with 4 nodes, 3.6e-4 m with 5, 4e-5 m with 6.
NODES = 5
#: Largest change of heading over one element [rad]. Over longer turns the
#: collocation polynomials no longer follow ``cos ψ`` and ``sin ψ``, and the
#: optimiser can gain distance from the error: measured, a canopy allowed
#: 720 degrees/s on 2-s elements spun in circles and landed 34 % short of its
#: farthest point. With 1 rad and 5 nodes the error is below 1e-3 m per
#: element. On elements longer than ``1 rad / r_max`` the usable turn rate
#: is therefore ``1 rad / Δt``: the full rate is available where the grid is
#: refined (after the opening and before the final approach), and the slow
#: turns that hit a target are far below it.
TURN_PER_ELEMENT = 1.0
#: How far the heading may leave the range of the first guess [rad]. A loop
#: needs a range of 2π; the farthest flight's guess spans at most π.
HEADING_MARGIN = 0.25 * math.pi
#: Penalty on the moves of the turn rate (GEKKO ``DCOST``), against the scaled
#: miss: it costs about ``DCOST·L/2`` metres of miss (0.5 mm over 1 km).
DCOST = 1e-6
#: Solver tolerance (GEKKO ``RTOL`` and ``OTOL``), and the looser one of a
#: second try when IPOPT stops just short of it ("solved to acceptable
#: level", which GEKKO reports as "Solution Not Found"; measured: an NLP
#: error of 2e-8 on a 300-m ram-air flight).
TOLERANCE = 1e-8
RETRY_TOLERANCE = 1e-6
#: How far short of its own first guess a farthest flight may land, as a
#: fraction of the air distance. The guess (turn toward the direction at the
#: full rate, then straight) is a feasible flight, so a maximum reaches at
#: least as far; measured over 36 directions of three canopies, with and
#: without wind: the solve lands 0 to 0.11 m farther than its guess, except
#: a ram-air canopy's flight straight behind its opening heading, whose solve
#: ended at the heading bound 45° ahead, 2527 m short: a stationary point,
#: not the farthest flight.
REACH_TOLERANCE = 1e-3
#: Longest wall time of one solve [s] (GEKKO ``MAX_TIME``); a solve that takes longer fails.
#: Measured: the simulation's canopy (seven states) costs some 10 s of CPU for a
#: 200-s flight, and a 380-s ram-air flight ran out of 120 s of wall time at a
#: load average of 16 on 2 cores.
MAX_TIME = 600.0
#: Largest number of solver iterations of one solve (GEKKO ``MAX_ITER``).
MAX_ITER = 1000
#: IPOPT options: MA27 factors these small banded systems faster than the
#: default MA57 (as in the simulation's settings). Measured on 1000-m MC-6
#: flights in a wind of (3, -1) m/s with a 20-s final approach: two targets
#: hit with the same misses to the last digit, on 12 % and 44 % less solver
#: CPU; farthest flights at 0° and 180° the same to 1e-5 m, and at 90° one
#: 0.39 m farther along its direction (a better optimum), on 11 % less CPU
#: over the three.
SOLVER_OPTIONS = ("linear_solver ma27",)


@dataclass(frozen=True)
class Flight(CachedState):
    """A canopy flight: a jump whose gliding canopy flies from its exit, and where and how it starts.

    The flight is a view of one scenario: its `jump` holds the canopy, the
    opening's altitude (the jump's exit), the ground, the air, the wind,
    the mass, gravity and the solver's limits (``jump.numerics.max_time``,
    ``max_iter``), each checked by the scenario schema's rule
    (:mod:`paratrooper.scenario.schema`). What only a flight has, beside
    the jump, is checked by the rows of
    :data:`~paratrooper.scenario.schema.FLIGHT`. :meth:`opening` makes the
    flight of a canopy opening at a height; :func:`jump_flight` the flight
    from a simulated jump's opening.

    Parameters
    ----------
    jump : Jump
        The jump of the flight, with its
        :class:`~paratrooper.physics.glide.GlideCanopy` (as given: the
        guidance flies it open from the exit, without its fill, at `heading`).
    start : (float, float)
        Opening point ``(x, z)`` in local metres [m].
    heading : float
        Heading at opening [degrees from +x toward +z]; the turn rate is zero.
    final_approach : float
        Length of the straight final approach into the wind [s]; 0 for none.
    velocity : (float, float, float) or None
        The jumper's velocity over the ground at the opening ``(v_x, v_y,
        v_z)`` [m/s] (a simulated jump's state where its canopy flies); None
        is the canopy's steady trim glide along `heading` through the air
        there (:meth:`start_state`).

    Raises
    ------
    ParameterError
        ``"jump"`` for a jump without a gliding canopy; ``"start"``,
        ``"heading"``, ``"final_approach"`` or ``"velocity"``.
    """

    jump: Jump
    start: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0
    final_approach: float = 0.0
    velocity: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.jump, Jump) or not isinstance(self.jump.canopy, GlideCanopy):
            raise ParameterError("jump", f"must be a Jump with a GlideCanopy, got {self.jump!r}")
        object.__setattr__(self, "start", FLIGHT["start"].check(self.start))
        try:
            object.__setattr__(self, "heading", FLIGHT["open_heading"].check(self.heading))
        except ParameterError as exc:  # the schema's name is the scenario's; here the keyword is `heading`
            raise exc.renamed("heading") from None
        object.__setattr__(self, "final_approach", FLIGHT["final_approach"].check(self.final_approach))
        if self.velocity is not None:
            v = self.velocity
            if not is_sequence(v) or len(v) != 3:
                raise ParameterError("velocity", f"must be three numbers (vx, vy, vz) [m/s], got {shown(v)}")
            object.__setattr__(self, "velocity", tuple(check_limited("velocity", u) for u in v))

    @classmethod
    def opening(
        cls,
        canopy: GlideCanopy,
        height: float,
        *,
        start: tuple[float, float] = (0.0, 0.0),
        heading: float = 0.0,
        final_approach: float = 0.0,
        velocity: tuple[float, float, float] | None = None,
        max_time: float = MAX_TIME,
        max_iter: int = MAX_ITER,
        **scenario: Any,
    ) -> Flight:
        """The flight of `canopy` opening `height` above the ground [m].

        Parameters
        ----------
        canopy : GlideCanopy
            The canopy.
        height : float
            Height of the opening above the ground [m]
            (:data:`~paratrooper.scenario.schema.FLIGHT` ``["open_altitude"]``);
            the opening's altitude, the ground's plus the height, is the jump's
            exit altitude, with its range.
        start, heading, final_approach, velocity
            As for :class:`Flight`.
        max_time : float
            Longest wall time of one GEKKO solve [s] (default :data:`MAX_TIME`).
        max_iter : int
            Most solver iterations of one GEKKO solve (default :data:`MAX_ITER`).
        **scenario
            The jump's parameters, flat or composed, as :class:`~paratrooper.Jump`
            takes them: ``ground_elevation``, ``wind`` (a
            :class:`~paratrooper.physics.wind.Wind`) or ``wind_x``, ``wind_z``,
            ``wind_profile``, ..., ``wind_table``, ``atmosphere``,
            ``air_density``, ``atmosphere_table``, ``mass``, ``gravity``,
            ``gravity_model``. By default the canopy's reference mass and
            density and standard gravity, with which it flies the speeds it is given.

        Raises
        ------
        ParameterError
            Naming the parameter, ``"open_altitude"`` for the height.
        """
        canopy = _check_canopy(canopy)
        height = FLIGHT["open_altitude"].check(height)
        ground = PARAMETERS["ground_elevation"].check(scenario.pop("ground_elevation", 0.0))
        unknown = sorted(set(scenario) - set(PARAMETERS) - {"wind", "air"})
        if unknown:
            raise TypeError(f"Flight.opening() got an unexpected keyword argument {unknown[0]!r}")
        # a flight begins at its opening: its altitude is the height, and no trigger deploys it (a TypeError
        # "got multiple values for keyword argument 'altitude'" came from inside)
        taken = sorted(set(scenario) & {"altitude", "deploy_time", "deploy_altitude", "aad_altitude", "aircraft_speed"})
        if taken:
            raise ParameterError(
                taken[0],
                "is no flight's: a flight begins at its opening, its height the open_altitude (the height argument)",
            )
        fixed = {
            "drag_law": "a gliding canopy flies the vector law",
            "duration": "a flight flies to the ground",
            "name": "a flight is named after its canopy",
            "numerics": "the solver's limits are max_time and max_iter",
        }
        for name in sorted(set(scenario) & set(fixed)):  # "Jump() got multiple values for keyword argument"
            raise ParameterError(name, f"is no flight's to choose: {fixed[name]}")
        # the canopy is the first argument: another given beside it was flown in its place (glide_canopy='mc6'
        # over a GlideCanopy of 10 m/s flew the MC-6 without a word), and a round one failed naming the jump
        canopies = sorted(set(scenario) & {"canopy", *(k for group in CANOPY_CHOICES for k in group)})
        if canopies:
            raise ParameterError(
                canopies[0], "is the canopy argument's to give: a flight flies the canopy it is given, and no other"
            )
        own = {"mass": canopy.reference_mass, "gravity": STANDARD_GRAVITY}
        if "air" not in scenario:  # a constant atmosphere at the canopy's own reference density
            own["air_density"] = canopy.reference_density
        try:
            PARAMETERS["altitude"].check(ground + height, {"ground_elevation": ground})
            jump = Jump(
                **{**own, **scenario},
                canopy=canopy,
                altitude=ground + height,
                aircraft_speed=0.0,
                deploy_time=0.0,
                duration=math.inf,
                ground_elevation=ground,
                drag_law="vector",
                numerics=Numerics(max_time=max_time, max_iter=max_iter),
                name=canopy.name,
            )
        except ParameterError as exc:
            if exc.parameter == "wind_table":  # the flight's jump leaves at the opening: said as the opening
                raise ParameterError("wind_table", exc.message.replace("the exit altitude", "the opening")) from None
            if exc.parameter != "altitude":
                raise
            # the opening's altitude is a jump's exit: above the ground and inside the altitude's range
            limit = LIMITS["altitude"]
            low = max(limit.low, ground)
            raise ParameterError(
                "open_altitude",
                f"must put the opening above {low:g} m and at most {limit.high:g} m above sea level "
                f"(the altitude's range): over a ground at {ground:g} m, a height > {low - ground:g} "
                f"and <= {limit.high - ground:g} [m], got {height:g}",
            ) from None
        return cls(jump, start=start, heading=heading, final_approach=final_approach, velocity=velocity)

    @property
    def canopy(self) -> GlideCanopy:
        """The gliding canopy, as the jump gives it."""
        assert isinstance(self.jump.canopy, GlideCanopy)  # checked when the flight was made
        return self.jump.canopy

    @property
    def ground_elevation(self) -> float:
        """Altitude of the ground above sea level [m]."""
        return self.jump.ground_elevation

    @property
    def open_altitude(self) -> float:
        """Altitude of the opening point above sea level [m]: the jump's exit."""
        return self.jump.exit.altitude

    @property
    def height(self) -> float:
        """Height of the opening point above the ground [m]."""
        return self.open_altitude - self.ground_elevation

    @functools.cached_property
    def flown(self) -> Jump:
        """The jump the runner flies: the canopy open from the exit (no fill), held at `heading`.

        The guidance declares its motion with the runner's own model of that
        phase (:func:`paratrooper.gekko.build.build_model` with the canopy's
        drag law), so that what the runner flies is what the guidance optimised.
        """
        return self.jump.with_(canopy=self.flown_canopy)

    @property
    def flown_canopy(self) -> GlideCanopy:
        """The canopy the runner flies: open from the exit (no fill), held at `heading`."""
        return self.canopy.with_(fill_time=0.0, heading_programme=self.heading)

    def wind_at(self, altitude: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The wind toward +x and +z [m/s] at `altitude` [m]."""
        h = np.asarray(altitude, dtype=float)
        wx, wz = self.jump.wind.at(h)
        return np.broadcast_to(np.asarray(wx, dtype=float), h.shape), np.broadcast_to(
            np.asarray(wz, dtype=float), h.shape
        )

    def density(self, altitude: Any) -> Any:
        """Air density [kg/m³] at `altitude` [m]."""
        return self.jump.air.density(altitude)

    def start_state(self) -> State:
        """The state at the opening, time 0: `start`, the opening altitude and `velocity`.

        Without a `velocity`, the canopy's steady trim glide along `heading`
        in the air there: the horizontal airspeed ``V`` and sink ``s`` of
        :meth:`GlideCanopy.speeds` at the opening's density, times
        ``sqrt(m g/(m_ref g_0))`` for the jump's weight, plus the wind.
        """
        x, z = self.start
        if self.velocity is not None:
            vx, vy, vz = self.velocity
            return State(t=0.0, x=x, y=self.open_altitude, z=z, vx=vx, vy=vy, vz=vz)
        from paratrooper.physics.gravity import gravity_at

        canopy, jump = self.canopy, self.jump
        g = float(gravity_at(jump.gravity, jump.gravity_model, self.open_altitude))
        k = math.sqrt(jump.jumper.mass * g / (canopy.reference_mass * STANDARD_GRAVITY))
        v, s = canopy.speeds(self.density(self.open_altitude))
        wx, wz = (float(w) for w in self.wind_at(self.open_altitude))
        psi = math.radians(self.heading)
        return State(
            t=0.0,
            x=x,
            y=self.open_altitude,
            z=z,
            vx=k * v * math.cos(psi) + wx,
            vy=-k * s,
            vz=k * v * math.sin(psi) + wz,
        )


@dataclass(frozen=True)
class Descent:
    """The canopy's flight from the opening to the ground without steering (scipy's, on the runner's equations).

    The guidance's first guess and its summary numbers come from it: the
    time under canopy hardly depends on the heading (not at all from a trim
    start in constant air and a uniform wind), so this flight gives the
    grid, the air distance and the wind's drift.

    Attributes
    ----------
    duration : float
        Time from the opening to the ground ``T`` [s].
    solution : callable
        Dense output of ``(x, y, z, v_x, v_y, v_z, L, D_x, D_z)`` at a time
        [s] from 0 to `duration`: the state, the distance flown through the
        air ``L = ∫|u_h| dt`` and the wind's drift ``D = ∫w dt`` [m].
    """

    duration: float
    solution: Any = field(repr=False)

    def air_distance(self, start: float = 0.0) -> float:
        """``∫|u_h| dt`` from `start` [s] to the ground [m] (``u_h`` the horizontal velocity through the air)."""
        return float(self.solution(self.duration)[6] - self.solution(start)[6])

    def drift(self, start: float = 0.0) -> tuple[float, float]:
        """``∫w dt`` from `start` [s] to the ground [m]."""
        end, begin = self.solution(self.duration), self.solution(start)
        return float(end[7] - begin[7]), float(end[8] - begin[8])

    def settling(self) -> float:
        """The time [s] the flight takes to settle toward the canopy's trim: its jerk first below :data:`SETTLED`.

        The jerk is the change of the acceleration over :data:`FIRST_STEP`,
        the shortest element, each the change of the velocity over it; 0 for
        a flight that starts settled.
        """
        t = np.arange(0.0, self.duration, FIRST_STEP)
        acceleration = np.diff(self.solution(t)[3:6], axis=1) / FIRST_STEP
        jerk = np.linalg.norm(np.diff(acceleration, axis=1), axis=0) / FIRST_STEP
        below = np.flatnonzero(jerk < SETTLED)
        return float(t[below[0]]) if below.size else self.duration

    def altitude(self, t: Any) -> NDArray[np.float64]:
        """Altitude [m] at the times `t` [s], from the opening (0) to the ground (`duration`).

        Raises
        ------
        ParameterError
            If a time is not a number within the flight: past the ground the
            dense output extrapolates its last step's polynomial (-1e34 m).
        """
        try:
            times = np.asarray(t, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError("t", f"must be times [s] from 0 to {self.duration:.6g}, got {shown(t)}") from None
        outside = ~((times >= 0.0) & (times <= self.duration))  # NaN is outside
        if np.any(outside):
            bad = times[outside] if times.ndim else times
            raise ParameterError(
                "t",
                f"must be within the flight, from 0 to {self.duration:.6g} s (the ground), got {float(np.ravel(bad)[0]):g}",
            )
        return np.asarray(self.solution(times)[1], dtype=float)


#: Altitudes at which scipy's flights evaluate the air [m] (inside the ISA's range).
ALTITUDE_RANGE = (-5000.0, 80000.0)
#: Tolerances of scipy's flights (``solve_ivp``, DOP853): of the descent,
#: whose duration, air distance and drift are reported, and of the guess.
DESCENT_RTOL, DESCENT_ATOL = 1e-10, 1e-8
GUESS_RTOL, GUESS_ATOL = 1e-7, 1e-6


def _flight_rates(jump: Any, law: GlideDrag, extra: bool) -> Any:
    """The right-hand side of the runner's open-canopy equations in numpy (``law.forces``), for ``solve_ivp``.

    The state is ``(x, y, z, v_x, v_y, v_z)``, and with `extra` also ``L,
    D_x, D_z`` (:class:`Descent`).
    """
    from paratrooper.physics.gravity import gravity_at
    from paratrooper.physics.wind import wind_at

    mass = jump.jumper.mass

    def rates(t: float, s: NDArray[np.float64]) -> list[float]:
        # a trial stage of a rejected step may land far from the flight: keep its
        # altitude inside the atmosphere's range (measured: DOP853 probed -8e7 m
        # at a turn of the guess in ISA, which the ISA refuses)
        y = min(max(float(s[1]), ALTITUDE_RANGE[0]), ALTITUDE_RANGE[1])
        state = State(t=t, x=s[0], y=y, z=s[2], vx=s[3], vy=s[4], vz=s[5])
        fx, fy, fz = law.forces(jump, state)
        g = float(gravity_at(jump.gravity, jump.gravity_model, y))
        out = [s[3], s[4], s[5], fx / mass, fy / mass - g, fz / mass]
        if extra:
            wx, wz = (float(w) for w in wind_at(jump, y))
            out += [math.hypot(s[3] - wx, s[5] - wz), wx, wz]
        return out

    return rates


#: The longest step of scipy's flight of a canopy, in the drag's time constants (its steady sink over g) [-]: a
#: ram-air's 90-degree turn took trial steps of 10 or more to overflow; at 2 to 6 its landing moves by under 1e-8 m.
MAX_STEP_TIMES = 4.0


def _fly_scipy(
    jump: Any, law: GlideDrag, start: State, knots: Sequence[float], rtol: float, atol: float, extra: bool = False
) -> tuple[float, Any]:
    """scipy's flight under `law` from `start` to the ground: the landing time [s] and a dense output.

    Integrated piece by piece between the `knots` (where the turn rate
    changes), each piece ending at the ground if it reaches it
    (``solve_ivp``'s terminal event).
    """
    from scipy.integrate import solve_ivp

    rates = _flight_rates(jump, law, extra)
    ground = jump.ground_elevation

    def hit(t: float, s: NDArray[np.float64]) -> float:
        return float(s[1] - ground)

    hit.terminal = True  # type: ignore[attr-defined]
    hit.direction = -1  # type: ignore[attr-defined]
    state = [start.x, start.y, start.z, start.vx, start.vy, start.vz] + ([0.0, 0.0, 0.0] if extra else [])
    # the longest flight: the height at the slowest sink the canopy can fly, and more; the slowest is in the
    # densest air, at the ground (from 50 km up the opening's thin air sank 5 times faster than the ground's)
    weight = jump.jumper.mass * jump.gravity
    drag = max(law.value(jump, 0.0, start.y), law.value(jump, 0.0, ground), 1e-12 * weight)
    vertical = steady_speed(jump.jumper.mass, jump.gravity, drag)
    horizon = 4.0 * (start.y - ground) / vertical + 60.0
    edges = sorted({float(k) for k in knots if start.t < k < start.t + horizon} | {start.t + horizon})
    # steps within a few of the drag's time constants: DOP853's own, grown to seconds over a ram-air's steady
    # glide, took a trial stage to 1e280 m/s (rejected, but with numpy's overflow warnings in the user's session)
    first = vertical / jump.gravity
    pieces, t0 = [], start.t
    for t1 in edges:
        sol = solve_ivp(
            rates,
            (t0, t1),
            state,
            method="DOP853",
            rtol=rtol,
            atol=atol,
            events=hit,
            dense_output=True,
            first_step=min(first, t1 - t0),
            max_step=MAX_STEP_TIMES * first,
        )
        if sol.status < 0:
            raise SolveError(f"guidance of {jump.name!r}: scipy's flight failed: {sol.message}")
        pieces.append((t0, sol.t_events[0][0] if sol.t_events[0].size else t1, sol.sol))
        if sol.t_events[0].size:
            return float(sol.t_events[0][0]), _Pieces(tuple(pieces))
        state, t0 = sol.y[:, -1], t1
    raise SolveError(f"guidance of {jump.name!r}: the canopy does not reach the ground in {horizon:.0f} s")


@dataclass(frozen=True)
class _Pieces:
    """Dense outputs of consecutive pieces as one function of time."""

    pieces: tuple[tuple[float, float, Any], ...]

    def __call__(self, t: Any) -> NDArray[np.float64]:
        tt = np.asarray(t, dtype=float)
        ends = np.array([p[1] for p in self.pieces])
        k = np.minimum(np.searchsorted(ends, tt, side="left"), len(self.pieces) - 1)
        if tt.ndim == 0:
            return np.asarray(self.pieces[int(k)][2](float(tt)), dtype=float)
        out = np.empty((self.pieces[0][2](self.pieces[0][0]).size, tt.size))
        for i in np.unique(k):
            mask = k == i
            out[:, mask] = self.pieces[int(i)][2](tt[mask])
        return out


def descent(flight: Flight) -> Descent:
    """The flight from the opening to the ground without steering, by ``scipy.integrate.solve_ivp``.

    Notes
    -----
    The runner's equations of the open gliding canopy (its drag law's
    :meth:`~paratrooper.gekko.glide.GlideDrag.forces` and gravity) from the
    flight's start state, heading held at the opening heading, integrated
    by DOP853 at ``rtol`` :data:`DESCENT_RTOL` to the ground (a terminal
    event), with ``L = ∫|u_h| dt`` and ``D = ∫w dt`` as extra states.
    """
    law = GlideDrag(flight.flown_canopy, 0.0)
    duration, solution = _fly_scipy(flight.flown, law, flight.start_state(), (), DESCENT_RTOL, DESCENT_ATOL, extra=True)
    return Descent(duration=duration, solution=solution)


@dataclass(frozen=True)
class CanopyLanding:
    """Where and how the canopy lands: time [s], position [m], speeds [m/s], heading [degrees]."""

    t: float
    x: float
    y: float
    z: float
    ground_speed: float
    sink_rate: float
    heading: float

    def to_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in ("t", "x", "y", "z", "ground_speed", "sink_rate", "heading")}


@dataclass(frozen=True)
class GuidanceResult(ReadOnly):
    """An optimised canopy flight.

    Attributes
    ----------
    canopy : GlideCanopy
    flight : Flight
    target : (float, float) or None
        The target ``(x, z)`` [m] (None for a farthest-flight solve).
    t, x, y, z : ndarray
        Time since opening [s], position [m] and altitude [m] at the grid times.
    heading : ndarray
        Heading at the grid times [degrees from +x toward +z], continuous
        (not wrapped to 0-360), linear between the grid times.
    landing : CanopyLanding
    miss_distance : float
        Distance from the landing point to the target [m] (nan without a target).
    reachable : bool
        Whether the miss is within `hit_tolerance`.
    hit_tolerance : float
        [m].
    final_heading : float or None
        Heading of the final approach [degrees], None without one (or in calm air).
    solve_time : float
        Solver time of the solves [s].
    solves : int
        Number of GEKKO solves.
    """

    canopy: GlideCanopy
    flight: Flight
    target: tuple[float, float] | None
    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    z: NDArray[np.float64]
    heading: NDArray[np.float64]
    landing: CanopyLanding
    miss_distance: float
    reachable: bool
    hit_tolerance: float
    final_heading: float | None
    solve_time: float = field(compare=False)  # how long the solves took is no part of what they found
    solves: int

    @property
    def turn_rate(self) -> NDArray[np.float64]:
        """Turn rate over each element [degrees/s] (one value fewer than the grid times)."""
        return np.diff(self.heading) / np.diff(self.t)

    def programme(self) -> list[list[float]]:
        """The heading programme ``[[t, degrees], ...]``, linear between rows."""
        return [[float(t), float(h)] for t, h in zip(self.t, self.heading, strict=True)]

    def to_dict(self) -> dict[str, Any]:
        """The result as plain values (the JSON layout)."""
        landing = self.landing.to_dict()
        if landing.get("heading") is not None:  # a compass heading; the programme keeps its turns unwrapped
            landing["heading"] = compass(landing["heading"])
        final = self.final_heading
        return {
            "reachable": bool(self.reachable),
            "target": None if self.target is None else list(self.target),
            "landing": landing,
            "miss_distance": _finite(self.miss_distance),
            "hit_tolerance": self.hit_tolerance,
            "final_approach": self.flight.final_approach,
            "final_heading": None if final is None else compass(final),
            "heading": self.programme(),
            "trajectory": {"t": self.t.tolist(), "x": self.x.tolist(), "y": self.y.tolist(), "z": self.z.tolist()},
            "canopy": self.canopy.to_dict(),
            "solver": {"solve_time": self.solve_time, "solves": self.solves},
        }

    def features(self, frame: Any) -> list[Any]:
        """The flight on the map: opening, ground track, target, landing, and the miss when out of reach.

        Parameters
        ----------
        frame : paratrooper.io.geo.TrackFrame
            Where the local origin is and the true direction of ``+x``.

        Returns
        -------
        list of paratrooper.io.geo.MapFeature
            The opening point, the ground track (a LineString through the
            grid times), the target, the landing (the nearest reachable point
            when the target is out of reach) and, then, the miss from the
            landing to the target.
        """
        from paratrooper.io.geo import feature

        land = self.landing
        lat, lon = frame.to_geodetic(*self.flight.start)
        out = [feature("opening", "Point", lat, lon, "opening", height=self.flight.height)]
        lat, lon = frame.to_geodetic(self.x, self.z)
        out.append(feature("guided_track", "LineString", lat, lon, "guided track"))
        if self.target is not None:
            lat, lon = frame.to_geodetic(*self.target)
            out.append(feature("target", "Point", lat, lon, "target", reachable=self.reachable))
        name = "landing" if self.reachable or self.target is None else "landing: nearest reachable point"
        lat, lon = frame.to_geodetic(land.x, land.z)
        true_heading = compass(frame.heading + land.heading)
        miss = _finite(self.miss_distance)
        props = {"t": land.t, "ground_speed": land.ground_speed, "heading": true_heading, "miss_distance": miss}
        out.append(feature("landing", "Point", lat, lon, name, **props))
        if self.target is not None and not self.reachable:
            lat, lon = frame.to_geodetic([land.x, self.target[0]], [land.z, self.target[1]])
            out.append(feature("miss", "LineString", lat, lon, "miss", distance=self.miss_distance))
        return out


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True)
class ReachableArea(ReadOnly):
    """The boundary of the landing points a canopy can reach from its opening point.

    Attributes
    ----------
    directions : ndarray
        Direction of each boundary point's outward normal [degrees from +x toward +z].
    x, z : ndarray
        The boundary points [m]: each the landing of the flight that goes
        farthest in its direction.
    centre : (float, float)
        The opening point moved by the wind's drift alone [m] (without a final
        approach): where a canopy with no airspeed would land. A canopy left
        unsteered flies on at its airspeed and lands farther.
    air_distance : float
        Length of the flight through the air ``∫V dt`` [m]: the radius of the
        area without a turn-rate limit or final approach.
    flights : tuple of GuidanceResult
        The flight to each boundary point.
    """

    directions: NDArray[np.float64]
    x: NDArray[np.float64]
    z: NDArray[np.float64]
    centre: tuple[float, float]
    air_distance: float
    flights: tuple[GuidanceResult, ...] = field(repr=False)

    def points(self) -> list[list[float]]:
        """The boundary ``[[x, z], ...]`` [m], in the order of the directions."""
        return [[float(a), float(b)] for a, b in zip(self.x, self.z, strict=True)]

    def contains(self, x: float, z: float) -> bool:
        """Whether the point ``(x, z)`` [m] lies inside the boundary polygon."""
        from paratrooper.io.geo import inside

        # any finite point is inside or not (one 2000 km off is not); a string compared as a coordinate raised
        # numpy's error from inside the polygon test
        x, z = check_number("x", x, "m"), check_number("z", z, "m")
        return bool(inside(np.column_stack([self.x, self.z]), x, z))

    def release_region(self, target: tuple[float, float]) -> NDArray[np.float64]:
        """Opening points from which `target` is reachable, as a polygon ``(n, 2)`` [m].

        The wind depends on the altitude only, so the area moves with the
        opening point: a target ``G`` is reachable from ``P`` when
        ``G − P`` lies in the area seen from its own opening point ``P_0``,
        i.e. when ``P`` lies in ``G − (A − P_0)``. Valid for openings at the
        same height and heading.
        """
        gx, gz = FLIGHT["target"].check(target)
        x0, z0 = self.flights[0].flight.start
        return np.column_stack([gx - (self.x - x0), gz - (self.z - z0)])

    def to_dict(self) -> dict[str, Any]:
        return {
            "directions": self.directions.tolist(),
            "points": self.points(),
            "centre": list(self.centre),
            "air_distance": self.air_distance,
        }

    def features(self, frame: Any) -> list[Any]:
        """The area on the map: its boundary as a closed polygon, and the wind's drift alone (its centre).

        Parameters
        ----------
        frame : paratrooper.io.geo.TrackFrame
            Where the local origin is and the true direction of ``+x``.
        """
        from paratrooper.io.geo import feature

        name = f"reachable area ({self.x.size} directions)"
        lat, lon = frame.to_geodetic(self.x, self.z)
        out = [feature("reachable_area", "Polygon", lat, lon, name, air_distance=self.air_distance)]
        lat, lon = frame.to_geodetic(*self.centre)
        out.append(feature("no_steering", "Point", lat, lon, "the wind's drift alone (the area's centre)"))
        return out


# --------------------------------------------------------------------------- the problem


@dataclass(frozen=True)
class _Plan:
    """The grid and everything known before a solve."""

    time: NDArray[np.float64]  # all grid times, with the switch elements [s], on the descent's duration
    main: NDArray[np.int64]  # indices of the main grid times in `time`
    gate: int | None  # index in `time` of the start of the final approach
    final_heading: float | None  # [rad]
    descent: Descent
    air_distance: float
    drift: tuple[float, float]  # ∫w dt [m]
    jump: Any  # the runner's jump of the open canopy (Flight.jump)
    start: State
    refined: bool = True  # whether the elements after the opening are short (not with a roll time's turn rate)


def _refined(span: float, step: float, turn: float, settle: float = 0.0) -> list[float]:
    """Widths [s] of the refined elements from an end of the flight (the opening, or the gate back from it).

    They grow from :data:`FIRST_STEP` by :data:`GROWTH` up to `step`, over
    at most `span` [s]. For the time of a half turn at the full rate `turn`
    [rad/s] they are also short enough for the full rate (at most
    ``TURN_PER_ELEMENT/turn``), and those that end before the `settle` [s]
    a start far from the canopy's trim takes to settle
    (:meth:`Descent.settling`) at most :data:`SETTLING_STEP`, the next ones
    growing again from there.
    """
    widths: list[float] = []
    width, covered = min(FIRST_STEP, step), 0.0
    half_turn, short = math.pi / turn, TURN_PER_ELEMENT / turn
    while covered < span:
        # an element that would end after the settling keeps its width: a whole jump's MC-6, its elements
        # refined for its first turn, settles in 1.4 s, and its grid is that of a start at its trim
        settling = covered + SETTLING_STEP < settle
        w = min(width, step, short) if covered < half_turn else min(width, step)
        if settling:
            w = min(w, SETTLING_STEP)
        if w >= step and covered >= half_turn and not settling:
            break
        widths.append(w)
        covered += w
        width = GROWTH * (min(width, SETTLING_STEP) if settling else width)
    return widths


def _grid(
    duration: float,
    final: float,
    step: float,
    refine: bool = True,
    turn: float = math.inf,
    ground: float | None = None,
    settle: float = 0.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Main grid times and all times with the switch elements.

    Elements grow from :data:`FIRST_STEP` by :data:`GROWTH` up to `step`
    after the opening, where the first turn is, and shrink the same way
    toward the gate of the final approach, where the turn onto it is; they
    are at most `step` long in between and over the final approach. For the
    time of a half turn at the full rate `turn` [rad/s] these refined
    elements are also short enough for the full rate (at most
    ``TURN_PER_ELEMENT/turn``), and after the opening, for the `settle` [s]
    of a start far from the canopy's trim, at most :data:`SETTLING_STEP`
    (:func:`_refined`). With a `ground` step [s] (under a wind
    profile) they shrink toward the landing too, down to `ground`
    (:func:`_toward_ground`). Without `refine` (a canopy with a roll
    time, whose ``DMAX`` is per element) all elements are about `step` long.
    """
    if duration / step > MAX_ELEMENTS:
        # the default step is lengthened for a long flight (its elements are its grid's, not a choice);
        # a step given shorter is refused before this (_plan)
        step = duration / MAX_ELEMENTS
    gate = duration - final
    span = 0.25 * gate if refine else 0.0
    widths = _refined(span, step, turn, settle)
    head = np.concatenate([[0.0], np.cumsum(widths)])
    # the turn onto the final approach flies from the trim: no settling before the gate
    turning = _refined(span, step, turn)
    tail = gate - np.cumsum(turning)[::-1] if final > 0 else np.array([])
    tail = tail[tail > head[-1]]
    start, end = head[-1], tail[0] if tail.size else gate
    middle = np.linspace(start, end, max(1, math.ceil((end - start) / step - 1e-9)) + 1)
    pieces = [head[:-1], middle, tail[1:] if tail.size else np.array([])]
    if tail.size:
        pieces.append([gate])
    if final > 0:
        pieces.append(np.linspace(gate, duration, max(1, math.ceil(final / step - 1e-9)) + 1)[1:])
    main = np.unique(np.concatenate(pieces))
    if ground is not None and ground < step:
        main = _toward_ground(main, duration, ground, step)
    width = min(SWITCH_WIDTH, 0.01 * float(np.min(np.diff(main))))
    return main, np.sort(np.concatenate([main, main[:-1] + width]))


def _toward_ground(main: NDArray[np.float64], duration: float, first: float, step: float) -> NDArray[np.float64]:
    """`main` with elements shrinking by :data:`GROWTH` from `step` to `first` [s] toward the landing at `duration` [s].

    A refined time within half its element of a time of `main` is left out:
    `main`'s times (the opening, the gate) stay, and no sliver is left beside them.
    """
    widths = first * GROWTH ** np.arange(max(1, math.ceil(math.log(step / first) / math.log(GROWTH))))
    near = duration - np.cumsum(widths)
    inside = near > 0.0
    near, widths = near[inside], widths[inside]
    gaps = np.min(np.abs(near[:, None] - main[None, :]), axis=1)
    return np.unique(np.concatenate([main, near[gaps > 0.5 * widths]]))


def _plan(
    canopy: GlideCanopy,
    flight: Flight,
    step: float,
    extra: NDArray[np.float64] | None = None,
    duration: float | None = None,
    steered: bool = True,
) -> _Plan:
    """The grid (with the `extra` main times inside the flight, if any) and what is known before a solve.

    The grid spans `duration` [s] (default the descent's without steering);
    `steered` says whether the turn rate is the solve's control (a
    programme flown by :func:`fly` is not), whose roll time keeps the grid uniform.
    """
    d = descent(flight)
    duration = d.duration if duration is None else duration
    final = flight.final_approach
    if final >= duration:
        raise ParameterError(
            "final_approach", f"must be shorter than the time under canopy, {duration:.1f} s from this height"
        )
    if step < STEP:
        # a step finer than the default that the element cap would lengthen: refused, as approach_step is
        check_step("step", step, duration, MAX_ELEMENTS, f"the {duration:.3g} s under canopy from this height")
    # a roll time's DMAX holds per move of the turn rate, whatever the element: no short ones where it may move
    refine = canopy.roll_time == 0.0 or not steered
    ground = _ground_step(flight.jump) if refine else None
    main, time = _grid(duration, final, step, refine=refine, turn=canopy.turn_rate, ground=ground, settle=d.settling())
    if extra is not None:
        inside = np.asarray(extra, dtype=float)
        main = np.unique(np.concatenate([main, inside[(inside > 0.0) & (inside < duration)]]))
        width = min(SWITCH_WIDTH, 0.01 * float(np.min(np.diff(main))))
        time = np.sort(np.concatenate([main, main[:-1] + width]))
    index = np.searchsorted(time, main)
    gate = int(index[np.searchsorted(main, duration - final)]) if final > 0 else None
    heading = None
    if final > 0:
        wx, wz = d.drift(duration - final)
        if wx == 0.0 and wz == 0.0:  # no wind to land into: the final was dropped without a word
            # the wind higher up (a table calm near the ground) is not the final's: say where it has none
            below = float(d.altitude(duration - final)[()]) - flight.ground_elevation
            raise ParameterError(
                "final_approach",
                f"is flown into the wind, and there is none over its {final:g} s, below {below:.0f} m above the "
                "ground: leave it at 0",
            )
        heading = math.atan2(-wz, -wx)
        if steered and gate is not None:
            _check_turn_to_final(canopy, flight, time, gate, heading, final)
    return _Plan(time, index, gate, heading, d, d.air_distance(), d.drift(), flight.flown, flight.start_state(), refine)


def _check_turn_to_final(
    canopy: GlideCanopy, flight: Flight, time: NDArray[np.float64], gate: int, heading: float, final: float
) -> None:
    """Refuse a final approach that leaves too little time before it to turn into the wind.

    The heading is fixed at the gate, and the turn rate is bounded at each
    grid point (``min(r_max, TURN_PER_ELEMENT/Δt)``): a turn larger than
    those bounds add up to before the gate has no solution, and IPOPT said
    only that it did not converge (MC-6 from 1000 m with 1.3 s of its 198.8 s
    left before a final approach, after 75 s of solving). A roll time ``τ``
    takes from them what rolling into the turn and out of it loses: at
    ``r/τ`` up to the rate ``c`` the elements allow, ``c²τ/r``.
    """
    needed = abs(_wrap(heading - math.radians(flight.heading)))
    limit = np.minimum(canopy.turn_rate, TURN_PER_ELEMENT / _spans(time))
    most = float(np.sum(limit[1 : gate + 1] * np.diff(time[: gate + 1])))
    usable, said = most, ""
    if canopy.roll_time > 0.0:
        c = float(np.min(limit[1 : gate + 1]))
        usable = max(0.0, most - canopy.roll_time * c * c / canopy.turn_rate)
        said = (
            f", {math.degrees(usable):.0f} of them after rolling in and out over its {canopy.roll_time:g}-s roll time"
        )
    if needed > usable:
        left = float(time[gate])
        raise ParameterError(
            "final_approach",
            f"{final:g} s leaves {left:.1f} s before it to turn {math.degrees(needed):.0f} degrees into the wind, and "
            f"the canopy turns at most {math.degrees(most):.0f} degrees in that time on the guidance's grid{said}: "
            "give a shorter one",
        )


def _ground_step(jump: Jump) -> float | None:
    """The shortest element at the landing [s]: :data:`GROUND_STEP` under a wind profile, else None."""
    from paratrooper.gekko.simulation import sheared_near_ground

    return GROUND_STEP if sheared_near_ground(jump) else None


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _guess(
    plan: _Plan, canopy: GlideCanopy, flight: Flight, aim: tuple[float, float] | None, theta: float | None, mirror: bool
) -> NDArray[np.float64]:
    """A first heading programme on the grid.

    For a target: two legs at ``β ± α`` through the air, half the time each
    (the one nearer the opening heading first),
    with ``cos α = |Q|/L`` (``Q`` the air displacement to the target, ``L``
    the air distance), so that it would land on a reachable target if turns
    took no time. For a direction ``θ``: the farthest flight, turn toward ``θ``
    at the full rate and fly straight. Then, if there is a final approach
    into the wind, a turn to its heading. `mirror` turns the other way round.
    """
    time = plan.time
    psi0 = math.radians(flight.heading)
    rate = canopy.turn_rate
    d = plan.descent
    gate_t = time[plan.gate] if plan.gate is not None else time[-1]
    length = d.air_distance() - (d.air_distance(gate_t) if plan.gate is not None else 0.0)
    final_leg = (0.0, 0.0)
    if plan.final_heading is not None:
        lf = d.air_distance(gate_t)
        final_leg = (lf * math.cos(plan.final_heading), lf * math.sin(plan.final_heading))
    if aim is not None:
        qx = aim[0] - flight.start[0] - plan.drift[0] - final_leg[0]
        qz = aim[1] - flight.start[1] - plan.drift[1] - final_leg[1]
        beta = math.atan2(qz, qx)
        alpha = math.acos(min(1.0, math.hypot(qx, qz) / max(length, 1e-9)))
        # the leg nearer the opening heading first: the smaller first turn
        near, far = sorted((beta + alpha, beta - alpha), key=lambda a: abs(_wrap(a - psi0)))
        first = psi0 + _wrap(near - psi0)
        second = first + _wrap(far - first)
    else:
        assert theta is not None  # a farthest flight has a direction
        first = psi0 + _wrap(theta - psi0)
        second = first
    if mirror:
        first += -2.0 * math.pi if first > psi0 else 2.0 * math.pi
        second = first + _wrap(second - first)
    half = 0.5 * gate_t if aim is not None else gate_t
    goal = np.where(time < half, first, second)
    limit = np.minimum(rate, TURN_PER_ELEMENT / _spans(time))
    if plan.final_heading is not None and plan.gate is not None:
        end = second + _wrap(plan.final_heading - second)
        # turn onto the final approach late enough to end at the gate, at the usable rates
        i, turned = plan.gate, 0.0
        while i > 0 and turned < abs(end - second):
            turned += limit[i] * (time[i] - time[i - 1])
            i -= 1
        goal = np.where(time >= time[i], end, goal)
    return _track(time, psi0, goal, limit)


def _track(
    time: NDArray[np.float64], psi0: float, goal: NDArray[np.float64], limit: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Heading that turns toward `goal` as fast as the per-point rate `limit` allows [rad]."""
    psi = np.empty(time.size)
    psi[0] = psi0
    for i in range(1, time.size):
        step = limit[i] * (time[i] - time[i - 1])
        psi[i] = psi[i - 1] + float(np.clip(goal[i] - psi[i - 1], -step, step))
    return psi


def _rates(time: NDArray[np.float64], heading: NDArray[np.float64]) -> NDArray[np.float64]:
    """The turn rate at each grid point for a heading linear over each main element (see :func:`_spans`)."""
    element = np.diff(heading) / np.diff(time)
    rates = np.zeros(time.size)
    rates[1::2] = element[1::2]
    rates[2::2] = element[1::2]
    return rates


def _spans(time: NDArray[np.float64]) -> NDArray[np.float64]:
    """Length of the main element over which the turn rate at each grid point holds [s].

    The rate moves at the switch points (odd indices) and holds to the next
    main point: the pair (switch point, next main point) shares one element.
    """
    width = np.diff(time)
    span = np.empty(time.size)
    span[0] = width[0]
    span[1::2] = width[1::2]
    span[2::2] = width[1::2]
    return span


@dataclass(frozen=True)
class _SteeredDrag(GlideDrag):
    """The runner's open gliding canopy (:class:`~paratrooper.gekko.glide.GlideDrag`) with the turn rate a control.

    The heading state and its rate are declared here instead of from a
    programme: the rate is a GEKKO ``MV`` (free, or fixed at `rates` for
    :func:`fly`), zero over the final approach, and within
    ``±min(r_max, TURN_PER_ELEMENT/Δt)``; the drag, lift, side force,
    density, gravity and wind are the runner's. `handles` receives the MV
    and the heading.
    """

    rates: tuple[float, ...] = ()
    limit: tuple[float, ...] = ()
    heading_guess: tuple[float, ...] = ()
    turning: tuple[float, ...] = ()
    free: bool = True
    dcost: float = 0.0
    dmax: float | None = None
    bounds: tuple[float, float] = (-math.inf, math.inf)
    handles: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    def declare_heading(self, m: Any, time: np.ndarray, shared: Any) -> tuple[Any, Any]:
        # the control is the rate over its limit, u = r/r_lim in [-1, 1]: the
        # limit is then a bound of the MV, not an inequality with slack
        # variables, and the guess can be flown as a square simulation first
        limit = np.array(self.limit)
        u = m.MV(value=np.array(self.rates) / limit, lb=-1.0, ub=1.0)
        u.STATUS = 1 if self.free else 0
        u.DCOST = self.dcost
        u.MV_STEP_HOR = 2
        if self.dmax is not None:
            u.DMAX = self.dmax / float(np.max(limit))
        rate = m.Intermediate(m.Param(value=limit * np.array(self.turning)) * u)
        psi = m.Var(value=np.array(self.heading_guess))  # bounded for the optimisation only (_solve)
        scale = shared.time_scale  # None: the guidance's model runs on the time itself
        m.Equation(psi.dt() == (rate if scale is None else scale * rate))
        self.handles.update(u=u, psi=psi)
        return rate, psi


def _steered(
    plan: _Plan,
    canopy: GlideCanopy,
    heading: NDArray[np.float64],
    *,
    free: bool,
    target: tuple[float, float] | None = None,
) -> _SteeredDrag:
    """The steered law of a solve, its MV and heading starting from `heading` [rad] on the grid."""
    time = plan.time
    turning = np.ones(time.size)
    if plan.gate is not None:
        turning[plan.gate + 1 :] = 0.0
    dmax = None
    if free and canopy.roll_time > 0:
        dmax = canopy.turn_rate * float(np.max(np.diff(time[plan.main]))) / canopy.roll_time
    # the heading stays within the guess's range and a margin: no room
    # for the loops at the full rate that are local optima (measured: the
    # farthest flight behind an MC-6 flew an extra loop and lost 64 m)
    bounds = (float(np.min(heading)) - HEADING_MARGIN, float(np.max(heading)) + HEADING_MARGIN)
    return _SteeredDrag(
        plan.jump.flat["glide_canopy"],
        0.0,
        # the turn rate of the guess, so that the solver starts on a consistent
        # programme (measured: from zero rates, the farthest flight behind the
        # canopy was solved to flying straight ahead, its worst flight)
        rates=tuple(_rates(time, heading).tolist()),
        # at most TURN_PER_ELEMENT of heading per element, so that the
        # collocation polynomials follow the turn (see TURN_PER_ELEMENT)
        limit=tuple(np.minimum(canopy.turn_rate, TURN_PER_ELEMENT / _spans(time)).tolist())
        if free
        else (canopy.turn_rate,) * time.size,
        heading_guess=tuple(heading.tolist()),
        turning=tuple(turning.tolist()),
        free=free,
        # the farthest flight is unique (turn at the full rate, then straight): no tie to break
        dcost=DCOST if target is not None else 0.0,
        dmax=dmax,
        bounds=bounds if free else (-math.inf, math.inf),
    )


def _programme_law(plan: _Plan, heading: NDArray[np.float64], time: NDArray[np.float64] | None = None) -> GlideDrag:
    """The runner's law flying the piecewise-linear `heading` [rad] at the `time` [s] (default the grid's), for scipy."""
    rows = tuple(
        (float(t), float(h)) for t, h in zip(plan.time if time is None else time, np.degrees(heading), strict=True)
    )
    return GlideDrag(plan.jump.flat["glide_canopy"].with_(heading_programme=rows, max_turn_rate=720.0), 0.0)


def _build(plan: _Plan, law: _SteeredDrag, heading: NDArray[np.float64], horizon: float | None = None) -> Any:
    """The runner's model of the open canopy under `law`, started on scipy's flight of `heading`.

    The grid is the plan's, stretched to end at the `horizon` [s] (default:
    where scipy's flight of `heading` lands). The states start on that
    flight (measured: from a flat start the farthest flight behind the
    canopy ended 257 m short, in a circling local optimum).
    """
    from paratrooper.gekko.build import build_model
    from paratrooper.gekko.settings import settings_for

    jump = plan.jump
    landed, flown = _fly_scipy(jump, _programme_law(plan, heading), plan.start, (), GUESS_RTOL, GUESS_ATOL)
    time = plan.time * ((landed if horizon is None else horizon) / plan.time[-1])
    settings = replace(settings_for("accurate"), nodes=NODES, tolerance=TOLERANCE, solver_options=SOLVER_OPTIONS)
    model = build_model(jump, time, phase=law, start=plan.start, settings=settings)
    try:
        states = flown(np.minimum(time, landed))
        for k, name in enumerate(("x", "y", "z", "vx", "vy", "vz")):
            getattr(model, name).value = states[k]
    except BaseException:
        model.close()
        raise
    return model


def _landing_point(m: Any, model: Any, ground: float) -> tuple[Any, Any]:
    """GEKKO expressions of the landing point: the end state carried on to the ground along its velocity [m].

    ``x + v_x·h``, ``z + v_z·h`` with ``h = (y − y_g)/(−v_y)`` the time to
    the ground from the end of the horizon (negative past it).
    """
    h = (model.y - ground) / (-model.vy)
    return model.x + model.vx * h, model.z + model.vz * h


def _options(flight: Flight, imode: int, tolerance: float = TOLERANCE) -> GekkoOptions:
    """The GEKKO options of a guidance (IMODE 6) or of a flight of a given programme (IMODE 4)."""
    return GekkoOptions(
        imode=imode,
        nodes=NODES,
        tolerance=tolerance,
        max_time=flight.jump.numerics.max_time,
        max_iter=flight.jump.numerics.max_iter,
        solver_options=SOLVER_OPTIONS,
        time_shift=0,
    )


def _run_model(
    model: Any, canopy: GlideCanopy, flight: Flight, plan: _Plan, law: _SteeredDrag, imode: int, tolerance: float
) -> tuple[dict[str, Any], float]:
    """Solve `model` and return its states and heading at the main grid times, with the solver time."""
    # the runner's model, with the guidance's options in place of the simulation's
    _options(flight, imode, tolerance).apply(model.gekko)
    solve_time = model.session.solve(what=f"guidance of {canopy.name!r}")  # apm silent, dying with this process
    states = {name: getattr(model, name) for name in ("x", "y", "z", "vx", "vy", "vz")}
    states["psi"] = law.handles["psi"]
    values = {name: np.array(list(v.value), dtype=float)[plan.main] for name, v in states.items()}
    values["t"] = model.time[plan.main]
    values["landing"] = _touchdown(plan, values)
    return values, solve_time


def _solve(
    canopy: GlideCanopy,
    flight: Flight,
    plan: _Plan,
    *,
    target: tuple[float, float] | None,
    theta: float | None,
    mirror: bool,
    tolerance: float = TOLERANCE,
) -> tuple[dict[str, NDArray[np.float64]], float]:
    """One optimisation on the runner's equations; the run folder is removed whatever happens.

    Notes
    -----
    The model is the runner's open-canopy phase (:func:`_build`), ending
    where the altitude meets the ground with its duration free, as the
    runner ends its last piece; the turn rate is the control. The
    objective is the miss at the end, scaled by the air distance ``L``
    (or the reach along ``θ`` for a farthest flight).
    """
    guess = _guess(plan, canopy, flight, target, theta, mirror)
    law = _steered(plan, canopy, guess, free=True, target=target)
    with _build(plan, law, guess) as model:
        m = model.gekko
        psi = law.handles["psi"]
        psi.LOWER, psi.UPPER = law.bounds
        if plan.gate is not None and plan.final_heading is not None:
            # into the wind at the gate, on the whole turn of the guess, which the
            # heading bounds keep the solver near. Measured: sin(ψ − ψ_f) = 0 with
            # cos(ψ − ψ_f) ≥ 0 written at every point (0 ≥ 0 away from the gate)
            # left IPOPT degenerate constraints, and a quarter of the farthest
            # flights with a final approach ran out of time
            turns = round((guess[plan.gate] - plan.final_heading) / (2.0 * math.pi))
            m.fix(psi, val=plan.final_heading + 2.0 * math.pi * turns, pos=plan.gate)
        final = np.zeros(plan.time.size)
        final[-1] = 1.0
        last = m.Param(value=final)
        scale = plan.air_distance
        lx, lz = _landing_point(m, model, plan.jump.ground_elevation)
        if target is not None:
            m.Minimize(last * ((lx - target[0]) ** 2 + (lz - target[1]) ** 2) / scale**2)
        else:
            assert theta is not None  # a farthest flight has a direction
            m.Maximize(last * (lx * math.cos(theta) + lz * math.sin(theta)) / scale)
        return _run_model(model, canopy, flight, plan, law, 6, tolerance)


def _optimise(
    canopy: GlideCanopy,
    flight: Flight,
    plan: _Plan,
    *,
    target: tuple[float, float] | None,
    theta: float | None,
    mirror: bool,
) -> tuple[dict[str, NDArray[np.float64]], float, int]:
    """:func:`_solve`, once more at :data:`RETRY_TOLERANCE` on a new model if IPOPT stopped just short.

    Returns the values, the solver time and the number of solves.
    """
    try:
        return (*_solve(canopy, flight, plan, target=target, theta=theta, mirror=mirror), 1)
    except NotConverged:  # not a limit the user set: those fail at once
        pass
    return (*_solve(canopy, flight, plan, target=target, theta=theta, mirror=mirror, tolerance=RETRY_TOLERANCE), 2)


def _touchdown(plan: _Plan, values: dict[str, NDArray[np.float64]], start: int | None = None) -> NDArray[np.float64]:
    """The landing ``(t, x, z, v_x, v_y, v_z, ψ)`` [s, m, m/s, rad] of a solve's flight, by scipy.

    The flight is carried on to the ground on the runner's equations
    (:func:`_fly_scipy`), along the heading table (held after its last row,
    as the runner flies it), from its last main grid time at least the
    simulation's approach height
    (:attr:`~paratrooper.gekko.settings.Settings.approach_height`) above the
    ground, where a wind profile changes fastest. The horizon ends where
    scipy's flight of the first guess lands, the solution's own landing a
    few hundredths of a second either side, and the objective carries its
    end on along its velocity (:func:`_landing_point`). Measured under a log
    profile against scipy's flight of the programme: so carried on, the
    landing was 5 mm off from an end 0.26 m above the ground; carried on by
    scipy from the last grid time above the ground, 0.10 m off on a
    roll-time canopy's 3-s elements (none shorter toward the ground); from
    20 m up, 2e-4 m. From the grid point `start` where given (0: the
    opening, the programme's whole flight by scipy).
    """
    from paratrooper.gekko.settings import settings_for

    level = plan.jump.ground_elevation + settings_for("accurate").approach_height
    above = np.flatnonzero(values["y"] >= level)
    k = (int(above[-1]) if above.size else 0) if start is None else start
    return _carried(plan, values, k)[0]


def _carried(plan: _Plan, values: dict[str, NDArray[np.float64]], k: int) -> tuple[NDArray[np.float64], Any, GlideDrag]:
    """The landing of :func:`_touchdown` from grid point `k`, scipy's flight from there, and its heading law."""
    law = _programme_law(plan, values["psi"], values["t"])
    state = State(
        t=float(values["t"][k]), **{name: float(values[name][k]) for name in ("x", "y", "z", "vx", "vy", "vz")}
    )
    landed, flown = _fly_scipy(plan.jump, law, state, law.knots, DESCENT_RTOL, DESCENT_ATOL)
    x, _, z, vx, vy, vz = (float(v) for v in flown(landed)[:6])
    return np.array([landed, x, z, vx, vy, vz, float(law.heading(landed))]), flown, law


def _programme_flight(plan: _Plan, values: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    """`values` with their flight replaced by scipy's flight of their programme from the opening, to its landing.

    The grid times before the landing, then the landing; the heading is the
    programme's (:func:`_carried` from the first grid point).
    """
    landing, flown, law = _carried(plan, values, 0)
    landed = float(landing[0])
    t = np.append(values["t"][values["t"] < landed], landed)
    states = np.asarray(flown(t))
    flight = {name: states[i] for i, name in enumerate(("x", "y", "z", "vx", "vy", "vz"))}
    flight["y"][-1] = plan.jump.ground_elevation  # the event's root, to the integrator's tolerance
    psi = np.asarray(law.heading(t), dtype=float)
    return {**values, **flight, "t": t, "psi": psi, "landing": landing}


def _landed(values: dict[str, NDArray[np.float64]]) -> tuple[float, float, float]:
    """The landing ``(t, x, z)`` [s, m, m] of :func:`_touchdown`, kept with the solve's values."""
    t, x, z = (float(v) for v in values["landing"][:3])
    return t, x, z


def _miss(values: dict[str, NDArray[np.float64]], aim: tuple[float, float]) -> float:
    """The landing's distance from `aim` [m].

    From the landing (:func:`_landed`), not the horizon's end, which can be a
    few metres above the ground (a solution on another path ended 2 m up,
    "NOT reachable, miss 3.318 m" beside a landing on the target).
    """
    _, x, z = _landed(values)
    return math.hypot(x - aim[0], z - aim[1])


def _result(
    canopy: GlideCanopy,
    flight: Flight,
    plan: _Plan,
    values: dict[str, NDArray[np.float64]],
    target: tuple[float, float] | None,
    hit_tolerance: float,
    solve_time: float,
    solves: int,
) -> GuidanceResult:
    t, x, y, z, psi = values["t"], values["x"], values["y"], values["z"], values["psi"]
    when, lx, lz, vx, vy, vz, heading = (float(v) for v in values["landing"])
    landing = CanopyLanding(when, lx, flight.ground_elevation, lz, math.hypot(vx, vz), -vy, math.degrees(heading))
    miss = _miss(values, target) if target is not None else math.nan
    final = math.degrees(plan.final_heading) if plan.final_heading is not None else None
    return GuidanceResult(
        canopy=canopy,
        flight=flight,
        target=target,
        t=t,
        x=x,
        y=y,
        z=z,
        heading=np.degrees(psi),
        landing=landing,
        miss_distance=miss,
        reachable=bool(target is not None and miss <= hit_tolerance),
        hit_tolerance=hit_tolerance,
        final_heading=final,
        solve_time=solve_time,
        solves=solves,
    )


def _check_canopy(canopy: Any) -> GlideCanopy:
    if not isinstance(canopy, GlideCanopy):
        raise ParameterError("canopy", f"must be a GlideCanopy, got {canopy!r}")
    return canopy


def _check_flight(flight: Any) -> Flight:
    if not isinstance(flight, Flight):
        raise ParameterError("flight", f"must be a Flight, got {flight!r}")
    return flight


def check_hit_tolerance(value: Any) -> float:
    """`value` as the largest miss counted as a hit [m], over 0 and up to :data:`MAX_HIT_TOLERANCE`; else ParameterError.

    0 is refused: a solve's landing is exact only to its tolerance, and no miss is 0.
    """
    return check_number("hit_tolerance", value, "m", low=0.0, high=MAX_HIT_TOLERANCE)


def guide(
    flight: Flight,
    target: tuple[float, float],
    *,
    step: float = STEP,
    hit_tolerance: float = 1.0,
) -> GuidanceResult:
    """The heading programme that lands closest to `target`.

    Parameters
    ----------
    flight : Flight
        The canopy, the opening point, the air and the final approach.
    target : (float, float)
        The target ``(x, z)`` on the ground [m].
    step : float
        Longest element of the grid [s] (see :data:`STEP`). A flight of
        more than :data:`MAX_ELEMENTS` steps gets longer elements at the
        default; a shorter step is refused there (``GridTooFine``, naming
        ``step`` and the least it may be).
    hit_tolerance : float
        Largest miss counted as a hit [m].

    Returns
    -------
    GuidanceResult
        With ``reachable`` True when the miss is within `hit_tolerance`; an
        unreachable target's landing is the nearest point the canopy reaches.

    Raises
    ------
    ParameterError
        For an invalid input.
    SolveError
        If a GEKKO solve fails; no result is returned.

    Notes
    -----
    The first solve starts from the two-leg guess of :func:`_guess`. If it
    misses by more than `hit_tolerance` (the target is out of reach, or the
    solver stopped in a local minimum), a second solve starts from the
    guess turning the other way round when the target lies behind the
    canopy, and the better of the two is kept: there the two turn
    directions are two local minima.
    """
    canopy = _check_flight(flight).canopy
    aim = FLIGHT["target"].check(target)
    step = check_number("step", step, "s", low=0.0, high=60.0)
    hit_tolerance = check_hit_tolerance(hit_tolerance)
    plan = _plan(canopy, flight, step)
    values, solve_time, solves = _optimise(canopy, flight, plan, target=aim, theta=None, mirror=False)
    miss, mirror = _miss(values, aim), False
    if miss > hit_tolerance and _behind(plan, flight, aim):
        other, more, again = _optimise(canopy, flight, plan, target=aim, theta=None, mirror=True)
        solves, solve_time = solves + again, solve_time + more
        if _miss(other, aim) < miss:
            values, mirror = other, True
    if not plan.refined:
        values, more, again = _aimed(canopy, flight, plan, values, aim, mirror)
        solves, solve_time = solves + again, solve_time + more
    return _result(canopy, flight, plan, values, aim, hit_tolerance, solve_time, solves)


#: How far [m] the landing of a programme found on a grid without refined elements (a canopy with a roll
#: time) may be from where its flight by scipy lands before the target is moved by the difference and the
#: programme solved again (:func:`_aimed`), and how many times at most.
AIM_TOLERANCE = 0.01
AIMS = 3


def _aimed(
    canopy: GlideCanopy,
    flight: Flight,
    plan: _Plan,
    values: dict[str, NDArray[np.float64]],
    aim: tuple[float, float],
    mirror: bool,
) -> tuple[dict[str, NDArray[np.float64]], float, int]:
    """`values` whose landing is where scipy flies their programme from the opening, the target moved to get it there.

    A canopy with a roll time keeps elements of about the step (:func:`_plan`):
    from a start far from its trim (a whole jump's canopy at the end of its
    fill) their polynomials do not follow its settling, and the solve's
    flight ends metres from where its programme lands (measured: 5.6 m for
    a ram-air with a roll time of 1 s opened at 700 m climbing at 17 m/s,
    5.9 m for a whole jump's). The programme's own landing, by scipy on the
    runner's equations from the opening (:func:`_touchdown`), is then the
    landing; while it is more than :data:`AIM_TOLERANCE` from the solve's,
    the solve aims at the target moved by what remains between the two, at
    most :data:`AIMS` more times. The flight returned is that of the
    programme too (:func:`_programme_flight`): the solve's was metres from
    it along the way, and ended underground. Returns the values, the solver
    time and the number of solves added.
    """
    spent, count, goal = 0.0, 0, aim
    best: dict[str, NDArray[np.float64]] | None = None
    while True:
        solved = values["landing"]
        values = _programme_flight(plan, values)
        flown = values["landing"]
        if best is None or _miss(values, aim) < _miss(best, aim):
            best = values
        off = (flown[1] - solved[1], flown[2] - solved[2])
        # the solve's flight where its programme's is (its optimum is the programme's), or on the target
        if math.hypot(*off) <= AIM_TOLERANCE or _miss(best, aim) <= AIM_TOLERANCE or count >= AIMS:
            # the programme that lands nearest (measured: a ram-air rolling in 2 s, opened at 50 m/s, whose
            # solves' flights were 15-24 m from their programmes', landed 0.4 m from the target on the third
            # aim and 30 m on the fourth, which was the one returned: "NOT reachable")
            return best, spent, count
        # the solve lands where it aims, its programme `off` from there: aim the programme at the target
        goal = (goal[0] + aim[0] - float(flown[1]), goal[1] + aim[1] - float(flown[2]))
        values, more, again = _optimise(canopy, flight, plan, target=goal, theta=None, mirror=mirror)
        spent, count = spent + more, count + again


def _behind(plan: _Plan, flight: Flight, aim: tuple[float, float]) -> bool:
    """Whether the target lies more than 90° off the opening heading, seen from the drifted opening point."""
    bearing = math.atan2(aim[1] - flight.start[1] - plan.drift[1], aim[0] - flight.start[0] - plan.drift[0])
    return abs(_wrap(bearing - math.radians(flight.heading))) > 0.5 * math.pi


def farthest(flight: Flight, direction: float, *, step: float = STEP) -> GuidanceResult:
    """The flight that lands farthest in `direction` [degrees from +x toward +z].

    It maximises the projection of the landing point on the direction's
    unit vector: its landing is the point of the reachable area where the
    outward normal points along `direction`. A solve that lands short of its
    first guess (:data:`REACH_TOLERANCE`) is solved once more, turning the
    other way round.

    Raises
    ------
    SolveError
        If a solve fails, or if both land short of the first guess.
    """
    canopy = _check_flight(flight).canopy
    theta = math.radians(check_number("direction", direction, "degrees", low=-360.0, high=360.0))
    step = check_number("step", step, "s", low=0.0, high=60.0)
    plan = _plan(canopy, flight, step)
    guess = _guess(plan, canopy, flight, None, theta, False)
    landed, flown = _fly_scipy(plan.jump, _programme_law(plan, guess), plan.start, (), GUESS_RTOL, GUESS_ATOL)
    x, _, z, *_ = flown(landed)
    first = x * math.cos(theta) + z * math.sin(theta)
    spent, count, reach = 0.0, 0, -math.inf
    # a solve that lands short of its own guess stopped at a stationary point: the other way round once more
    for mirror in (False, True):
        values, solve_time, solves = _optimise(canopy, flight, plan, target=None, theta=theta, mirror=mirror)
        spent, count = spent + solve_time, count + solves
        result = _result(canopy, flight, plan, values, None, 0.0, spent, count)
        reach = result.landing.x * math.cos(theta) + result.landing.z * math.sin(theta)
        if reach >= first - REACH_TOLERANCE * plan.air_distance:
            return result
    raise SolveError(
        f"guidance of {canopy.name!r}: the farthest flight toward {math.degrees(theta):g} deg lands "
        f"{first - reach:.0f} m short of its first guess, turned either way: not a farthest flight"
    )


def fly(flight: Flight, programme: Any = None, *, step: float = STEP) -> GuidanceResult:
    """Fly a given heading programme to the ground (a GEKKO simulation, IMODE 4).

    Parameters
    ----------
    flight
        As for :func:`guide`; the flight's heading and final approach are
        not used: the programme gives the heading from the opening on.
    programme : float or sequence of [t, degrees], optional
        A constant heading [degrees], or a table of time since opening [s]
        and heading [degrees], linear between rows and held outside them
        (:func:`~paratrooper.physics.glide.heading_table`); default the
        canopy's own ``heading_programme``.
    step : float
        Longest element of the grid [s]; as :func:`guide`'s.

    Raises
    ------
    ParameterError
        If the programme is malformed or turns faster than the canopy can.
    """
    canopy = _check_flight(flight).canopy
    try:
        table = heading_table(canopy.heading_programme if programme is None else programme, canopy.max_turn_rate)
    except ParameterError as exc:
        if programme is None:  # the canopy's own
            raise
        raise exc.renamed("programme") from None
    step = check_number("step", step, "s", low=0.0, high=60.0)
    # a programme's headings may wind past a turn (0 to 720 is two turns); the flight starts along the first,
    # and the whole programme is flown the whole turns nearer (a heading of 100000 degrees, the flight at
    # 280 degrees and its states at 1745 rad, failed after 1000 iterations)
    first = math.remainder(float(table[0, 1]), 360.0)
    table = np.column_stack([table[:, 0], table[:, 1] - (float(table[0, 1]) - first)])
    flight = replace(flight, final_approach=0.0, heading=first)
    # the grid spans the programme's own flight: stretched onto it, the rows would be flown late and the
    # turns too long (measured: 0.17 m off at the landing of a 293-s flight whose grid was stretched by 2e-4)
    flown = GlideDrag(flight.flown_canopy.with_(heading_programme=table.tolist()), 0.0)
    landed, _ = _fly_scipy(flight.flown, flown, flight.start_state(), flown.knots, GUESS_RTOL, GUESS_ATOL)
    plan = _plan(canopy, flight, step, extra=_turning_times(table), duration=landed, steered=False)
    heading = np.radians(np.interp(plan.time, table[:, 0], table[:, 1]))
    law = _steered(plan, canopy, heading, free=False)
    with _build(plan, law, heading, horizon=landed) as model:
        values, solve_time = _run_model(model, canopy, flight, plan, law, 4, TOLERANCE)
    return _result(canopy, flight, plan, values, None, 0.0, solve_time, 1)


def _turning_times(table: NDArray[np.float64]) -> NDArray[np.float64]:
    """A heading table's times [s], and times between its rows for at most :data:`TURN_PER_ELEMENT` per element.

    `table` holds rows of time [s] and heading [degrees]; the guidance's own
    turns keep to the same limit (:func:`_steered`). Measured on a whole
    jump's ram-air turning 90 degrees in 5 s from the end of its fill and 135
    degrees in 5 s 40 s later: 1.5e-2 m off ``simulate``'s landing with
    elements of up to 3 s (1.4 rad) over the second turn, 0.9 mm on elements
    of at most 1 rad (3 more).
    """
    pieces = np.maximum(1, np.ceil(np.abs(np.radians(np.diff(table[:, 1]))) / TURN_PER_ELEMENT)).astype(int)
    rows = zip(table[:-1, 0], table[1:, 0], pieces, strict=True)
    return np.concatenate([table[:1, 0], *(np.linspace(t0, t1, n + 1)[1:] for t0, t1, n in rows)])


@dataclass(frozen=True)
class AreaOptions:
    """How a reachable area is found: its directions, its grid and the pool that runs its solves.

    :func:`reachable_area` and :func:`jump_reachable_area` take it as
    ``options=``, or its fields as keywords of their own (`n` also by
    position); a keyword replaces the record's field.

    Parameters
    ----------
    n : int
        Number of directions, evenly spaced from the opening heading (at least 3).
    step : float
        Longest element of the grid [s].
    executor : concurrent.futures.Executor, optional
        Runs the solves (e.g. a Dask ``Client.get_executor()``); by default a
        thread pool of `workers` (each solve runs in its own ``apm`` process).
    workers : int, optional
        Threads of the default pool (default: the number of cores).
    progress : callable, optional
        Called with the number of directions done, as each finishes.
    """

    n: int = 24
    step: float = STEP
    executor: Executor | None = None
    workers: int | None = None
    progress: Callable[[int], None] | None = None

    @classmethod
    def given(cls, options: AreaOptions | None, n: int | None, keywords: dict[str, Any]) -> AreaOptions:
        """`options` (default: the defaults) with `n` and `keywords` replacing its fields (another name: TypeError)."""
        changes = keywords if n is None else {**keywords, "n": n}
        return replace(options if options is not None else cls(), **changes)


def reachable_area(
    flight: Flight,
    n: int | None = None,
    *,
    options: AreaOptions | None = None,
    **keywords: Any,
) -> ReachableArea:
    """The boundary of the reachable landing points, from `n` farthest flights.

    Parameters
    ----------
    flight
        As for :func:`guide`.
    n : int, optional
        Number of directions (default: `options`', 24).
    options : AreaOptions, optional
        The directions, the grid and the pool.
    **keywords
        :class:`AreaOptions`' fields (``step``, ``executor``, ``workers``,
        ``progress``), each replacing `options`'.

    Notes
    -----
    Each boundary point is the landing of :func:`farthest` in its direction,
    so the polygon is the convex hull of the reachable area: exact where
    the area is convex (without a turn-rate limit it is the disc of radius
    ``∫V dt`` about the drifted opening point).
    """
    options = AreaOptions.given(options, n, keywords)
    step, executor, workers, progress = options.step, options.executor, options.workers, options.progress
    canopy = _check_flight(flight).canopy
    try:
        n = check_whole("reachable_area", options.n)
    except ParameterError as exc:  # the command line's --reachable-area checks it itself, before any solve
        raise exc.renamed("n") from None
    check_runner(executor, progress=progress)
    if workers is not None:
        check_whole("workers", workers)  # 0 was taken for "one per core", which run_dispersion refuses
    directions = flight.heading + 360.0 * np.arange(n) / n
    directions = signed(directions)
    own = executor is None
    pool = ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) if own else executor
    assert pool is not None
    try:
        futures = [pool.submit(farthest, flight, float(d), step=step) for d in directions]
        for done, finished in enumerate(as_completed(futures), 1):
            finished.result()  # the first failure stops the area
            if progress is not None:
                progress(done)
        flights = tuple(f.result() for f in futures)
    finally:
        if own:
            pool.shutdown(wait=True, cancel_futures=True)
    plan = _plan(canopy, flight, step)
    centre = (flight.start[0] + plan.drift[0], flight.start[1] + plan.drift[1])
    return ReachableArea(
        directions=np.asarray(directions, dtype=float),
        x=np.array([f.landing.x for f in flights]),
        z=np.array([f.landing.z for f in flights]),
        centre=centre,
        air_distance=plan.air_distance,
        flights=flights,
    )


def jump_reachable_area(
    jump: Any,
    deploy: Any,
    n: int | None = None,
    *,
    options: AreaOptions | None = None,
    **keywords: Any,
) -> ReachableArea:
    """The reachable area of a jump's gliding canopy from its deploy point, the exit at the origin.

    Parameters
    ----------
    jump : Jump
        A jump with a :class:`~paratrooper.physics.glide.GlideCanopy`: its
        wind, atmosphere, ground, mass and gravity.
    deploy : Event or State
        Where the canopy first flies (``t``, ``x``, ``y``, ``z``): ``simulate(jump).deploy``
        for an instant opening, the state at the end of the canopy's fill time otherwise.
    n, options, **keywords
        As for :func:`reachable_area` (:class:`AreaOptions`).

    Notes
    -----
    The guidance's canopy flies at its trim point from the opening, at the
    speeds of the jumper's weight (:meth:`GlideCanopy.loaded`), heading
    along its programme's first heading; the runner's canopy reaches that
    trim within a few seconds of the opening, so the area is that of a
    canopy opening a few metres further on.
    """
    flight = jump_flight(jump, deploy, "reachable_area")
    return reachable_area(flight, n, options=options, **keywords)


def canopy_flying(result: Any, jump: Any) -> Any:
    """Where the gliding canopy of a simulated jump first flies: its deploy, or the end of its fill.

    Parameters
    ----------
    result : JumpResult
        ``simulate(jump)``, or ``simulate(jump, opening_only=True)``.
    jump : Jump
        The jump, with its :class:`~paratrooper.physics.glide.GlideCanopy`.

    Returns
    -------
    Event or None
        The deploy for a canopy that opens at once; the state at the end of
        the fill time (a grid point the runner keeps) for one that inflates;
        the jump's last state if it landed while the canopy filled; None
        without a deploy.
    """
    deploy = result.deploy
    fill = float(getattr(jump.flat["glide_canopy"], "fill_time", 0.0))
    if deploy is None or fill == 0.0:
        return deploy
    end = float(result.t[-1])
    if deploy.t + fill > end or (result.landing is not None and deploy.t + fill >= end):  # landed while it filled
        return result.final
    i = int(np.argmin(np.abs(result.t - (deploy.t + fill))))
    state = {k: float(getattr(result, k)[i]) for k in ("x", "y", "z", "vx", "vy", "vz")}
    speed = math.sqrt(state["vx"] ** 2 + state["vy"] ** 2 + state["vz"] ** 2)
    return replace(deploy, t=float(result.t[i]), v=speed, trigger=None, **state)


def gliding_canopy(jump: Any, parameter: str = "jump") -> GlideCanopy:
    """The jump's :class:`~paratrooper.physics.glide.GlideCanopy`, or a :class:`ParameterError` naming `parameter`."""
    glide = getattr(jump, "canopy", None)
    if not isinstance(glide, GlideCanopy):
        raise ParameterError(
            parameter,
            "needs a gliding canopy: give the jump a glide_canopy (mc6, ram-air, sport, glide or a GlideCanopy)",
        )
    return glide


def jump_flight(jump: Any, deploy: Any, parameter: str = "jump", **changes: Any) -> Flight:
    """The flight of the guidance from a jump's deploy point, the exit at the origin.

    Parameters
    ----------
    jump : Jump
        A jump with a :class:`~paratrooper.physics.glide.GlideCanopy`: its
        wind, atmosphere, ground, mass, gravity and numerical settings.
    deploy : Event or State
        Where the canopy opens (``t``, ``x``, ``y``, ``z``), e.g. ``simulate(jump).deploy``.
    parameter : str
        The parameter named when the jump has no gliding canopy.
    **changes
        ``final_approach`` (of the :class:`Flight`), ``max_time`` and
        ``max_iter`` (of one solve; default :data:`MAX_TIME`, :data:`MAX_ITER`).

    Returns
    -------
    Flight
        From the deploy point, heading along the programme's first heading,
        in the jump's air; its jump exits at the deploy point's altitude, its
        canopy the jump's at the speeds of the jumper's weight (:meth:`GlideCanopy.loaded`).

    Notes
    -----
    The guidance's canopy flies at its trim point from the opening; the
    runner's canopy reaches that trim within a few seconds of the opening,
    so the flight is that of a canopy opening a few metres further on.
    """
    glide = gliding_canopy(jump, parameter)
    mass = jump.jumper.mass
    canopy = glide.loaded(mass, jump.gravity)
    limits = {"max_time": changes.pop("max_time", MAX_TIME), "max_iter": changes.pop("max_iter", MAX_ITER)}
    opened = jump.with_(
        canopy=canopy,
        exit=replace(jump.exit, altitude=float(deploy.y), speed=0.0),
        triggers=(Trigger.at_time(0.0),),
        duration=math.inf,
        numerics=Numerics(**limits),
        name=canopy.name,
    )
    return Flight(
        opened,
        start=(float(deploy.x), float(deploy.z)),
        heading=float(canopy.heading[0, 1]),
        velocity=(float(deploy.vx), float(deploy.vy), float(deploy.vz)),
        **changes,
    )


__all__ = [
    "AreaOptions",
    "CanopyLanding",
    "Descent",
    "Flight",
    "GuidanceResult",
    "ReachableArea",
    "canopy_flying",
    "descent",
    "farthest",
    "fly",
    "guide",
    "jump_flight",
    "jump_reachable_area",
    "reachable_area",
]
