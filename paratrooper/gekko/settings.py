"""Numerical settings: the options of every GEKKO model, and one frozen table per fidelity of a simulation.

:class:`GekkoOptions` is the one settings type of every GEKKO model the
package solves (the simulation's IMODE 4, the fit's IMODE 5 and 7, the
guidance's IMODE 6): :class:`paratrooper.gekko.session.GekkoSession` sets
them on its model, and nothing else sets GEKKO options.

A :class:`Settings` holds everything the runner and the model builder need
to know about the discretisation: the collocation nodes and tolerances,
the plan of phases, how the grid is laid out and how events are refined.
:data:`ACCURATE`, :data:`FAST` and :data:`REPORT` are the three fidelities of
:class:`paratrooper.Numerics`; :func:`settings_for` picks one by name. A
variant is made with :func:`dataclasses.replace` and passed to
:func:`paratrooper.simulate`, so nothing global is ever changed.
"""

from __future__ import annotations

import functools
import importlib.resources
import json
import math
import re
from dataclasses import dataclass
from typing import Any, Literal

from paratrooper.errors import ParameterError
from paratrooper.validation import check_number, check_switch, is_sequence, is_whole, plain, set_number, shown

#: GEKKO's number of the IPOPT solver (``SOLVER``).
IPOPT = 3
#: The collocation nodes per element GEKKO takes (``NODES``): 2 (the element's ends alone, GEKKO's
#: default) to 6 (GEKKO's documentation of ``MV_TYPE``: nodes "between 3 and 6", none between
#: the ends at 2). APMonitor runs a smaller number as 2 and a larger one as 6 (measured: NODES 1
#: and 2 give the same solution, and so do 6, 7 and 100), so any other would be reported but not run.
NODES_RANGE: tuple[int, int] = (2, 6)
#: GEKKO's mode of a jump's simulation model: dynamic simulation, simultaneous (``IMODE``).
SIMULATION_IMODE = 4
#: The plans of a :class:`Settings`.
PLANS: tuple[str, ...] = ("phases", "report")


def check_nodes(value: Any) -> int:
    """`value` as GEKKO's ``NODES`` (:data:`NODES_RANGE`), or a :class:`ParameterError` naming ``nodes``."""
    low, high = NODES_RANGE
    whole = int(value) if is_whole(value) else None
    if whole is None or not low <= whole <= high:
        raise ParameterError(
            "nodes", f"must be a whole number from {low} to {high} (GEKKO's NODES per element), got {shown(value)}"
        )
    return whole


#: The least solver tolerance (GEKKO ``RTOL`` and ``OTOL``) a :class:`Settings` or :class:`GekkoOptions` takes [-].
#: Below it IPOPT cannot meet the tolerance in double precision, and every solve ended "the solver found no
#: solution". Measured on the report's jump (:data:`paratrooper.REPORT_JUMP`) with the bundled IPOPT: at
#: ``fast`` 1.5e-13 still converged and 1e-13 did not; at ``accurate`` 2e-13 converged and 1e-13 did not.
#: 1e-12 leaves a margin of about 7 over the least that converged.
MIN_TOLERANCE = 1e-12


def check_tolerance(value: Any) -> float:
    """`value` as the solver's tolerance (GEKKO ``RTOL`` and ``OTOL``), naming ``tolerance``.

    Parameters
    ----------
    value
        The tolerance given [-].

    Returns
    -------
    float
        `value`, in ``[MIN_TOLERANCE, 1]`` (:data:`MIN_TOLERANCE`).

    Raises
    ------
    ParameterError
        Naming ``tolerance``, for anything else (1e-300 was taken, and every solve then failed).
    """
    return check_number("tolerance", value, "-", low=MIN_TOLERANCE, low_inclusive=True, high=1.0)


@functools.cache
def ipopt_options() -> tuple[str, dict[str, dict[str, Any]]]:
    """The version of IPOPT that GEKKO bundles and its options: each one's kind, range and possible values.

    The table is written by ``scripts/ipopt_options.py`` from IPOPT's own
    ``print_options_documentation``, so it is the solver's list, not ours.
    """
    text = importlib.resources.files("paratrooper.gekko").joinpath("ipopt_options.json").read_text()
    table = json.loads(text)
    return table["ipopt"], table["options"]


#: How IPOPT reads a whole number (an integer option's value): digits, with a sign or none.
_DIGITS = re.compile(r"[+-]?[0-9]+")


def _check_ipopt_value(name: str, value: str, option: dict[str, Any], given: str) -> None:
    """Refuse `value` of IPOPT's option `name` unless IPOPT reads it, naming ``solver_options``."""
    if option["kind"] == "string":
        allowed = option["values"]
        if allowed is not None and value.lower() not in allowed:  # IPOPT reads its words in any case
            raise ParameterError(
                "solver_options", f"IPOPT's {name} must be one of {', '.join(allowed)}, got {shown(given)}"
            )
        return
    low, high = option["low"], option["high"]
    low_word = "from" if option["low_inclusive"] else "above"
    high_word = ("to" if low is not None else "of at most") if option["high_inclusive"] else "below"
    limits = " ".join(
        part
        for part in (
            (f"{low_word} {low:g}" if high is not None or low_word == "above" else f"of {low:g} or more")
            if low is not None
            else "",
            "and" if low is not None and high is not None and low_word == "above" else "",
            f"{high_word} {high:g}" if high is not None else "",
        )
        if part
    )
    kind = "a whole number" if option["kind"] == "integer" else "a number"
    try:
        number = float(plain(value))
    except ValueError:
        number = math.nan
    # IPOPT reads a whole number in digits alone: "1e3" and "5.0" were its error -12 ('Integer value expected, but
    # non-integer option value "1e3" found'), reported as a solve that did not converge; "+500" and "0500" it reads
    digits = _DIGITS.fullmatch(value) is not None
    written = ""
    if option["kind"] == "integer" and math.isfinite(number) and number.is_integer() and not digits:
        written = ", written in digits (IPOPT reads no exponent or decimal point)"
    if (
        not math.isfinite(number)
        or (option["kind"] == "integer" and not digits)
        or (low is not None and not (number >= low if option["low_inclusive"] else number > low))
        or (high is not None and not (number <= high if option["high_inclusive"] else number < high))
    ):
        said = " ".join(("IPOPT's", name, "must be", kind, limits)).rstrip()
        raise ParameterError("solver_options", f"{said}{written}, got {shown(given)}")


def check_solver_options(value: Any) -> tuple[str, ...]:
    """`value` as IPOPT's options, or a :class:`ParameterError` naming ``solver_options``.

    Each option is ``"name value"``, one of the options of the IPOPT that
    GEKKO bundles (:func:`ipopt_options`) with a value in its range: IPOPT
    refuses any other when the solve starts, which GEKKO reports as a solve
    that found no solution.
    """
    if not is_sequence(value) or not all(isinstance(option, str) for option in value):
        raise ParameterError(
            "solver_options",
            f"must be a tuple of IPOPT options such as ('linear_solver ma27',), got {shown(value)}",
        )
    version, options = ipopt_options()
    for given in value:
        words = given.split()
        if len(words) != 2:
            raise ParameterError(
                "solver_options", f"each option must be a name and a value such as 'max_iter 500', got {shown(given)}"
            )
        name, setting = words
        if name not in options:
            raise ParameterError(
                "solver_options",
                f"{shown(name)} is not an option of IPOPT {version}, GEKKO's solver, got {shown(given)}",
            )
        _check_ipopt_value(name, setting, options[name], given)
    return tuple(value)


@dataclass(frozen=True)
class GekkoOptions:
    """The options of one GEKKO model, set once when its session makes it.

    Attributes
    ----------
    imode : int
        GEKKO ``IMODE``: 4 simulation, 5 estimation, 6 control, 7 sequential simulation.
    nodes : int
        Collocation nodes per element (``NODES``).
    tolerance : float
        Solver tolerances (``RTOL`` and ``OTOL``), from :data:`MIN_TOLERANCE` (1e-12) to 1.
    max_time : float
        Longest solve [s] (``MAX_TIME``); the session kills ``apm`` past it.
    max_iter : int
        Most solver iterations of one solve (``MAX_ITER``).
    solver_options : tuple of str
        IPOPT options (GEKKO ``solver_options``), each ``"name value"`` and
        held to the bundled IPOPT's own list (:func:`check_solver_options`).
    ev_type : int or None
        Objective of an estimation (``EV_TYPE``: 1 l1-norm, 2 squared error); None leaves GEKKO's.
    time_shift : int
        ``TIME_SHIFT``: GEKKO's default 1 shifts the horizon of a re-solve by
        one step; with 0 a re-solve is the same horizon again.
    solver : int
        ``SOLVER`` (:data:`IPOPT`).
    check_measurements : bool
        APMonitor's checks of each measurement against its bounds, its
        validity limits and the last one (``BNDS_CHK``, ``MEAS_CHK``,
        ``FRZE_CHK``), meant for measurements that arrive one cycle at a
        time. False turns them off for an estimation whose fixes all come
        at once in its data (the solution is the same; APMonitor's set-up
        of the problem costs less).
    """

    imode: int
    nodes: int
    tolerance: float
    max_time: float
    max_iter: int
    solver_options: tuple[str, ...] = ()
    ev_type: int | None = None
    time_shift: int = 1
    solver: int = IPOPT
    check_measurements: bool = True

    def __post_init__(self) -> None:
        """Refuse what GEKKO cannot run: the nodes, tolerance and solver options, by the rules of :class:`Settings`."""
        object.__setattr__(self, "nodes", check_nodes(self.nodes))
        check_tolerance(self.tolerance)
        object.__setattr__(self, "solver_options", check_solver_options(self.solver_options))

    def apply(self, m: Any) -> None:
        """Set these options on GEKKO model `m`."""
        o = m.options
        o.IMODE = self.imode
        o.NODES = self.nodes
        o.RTOL = self.tolerance
        o.OTOL = self.tolerance
        o.MAX_TIME = self.max_time
        o.MAX_ITER = self.max_iter
        o.TIME_SHIFT = self.time_shift
        o.SOLVER = self.solver
        if self.ev_type is not None:
            o.EV_TYPE = self.ev_type
        if not self.check_measurements:
            o.BNDS_CHK = o.MEAS_CHK = o.FRZE_CHK = 0
        m.solver_options = list(self.solver_options)


@dataclass(frozen=True)
class Elements:
    """How the grid of a phase is laid out.

    Attributes
    ----------
    longest : float
        Longest element [s].
    growth : float
        Factor by which each element is wider than the last after an event [-].
    open_growth : float
        The same under the open canopy with the vector drag law [-]: there the
        descent settles exponentially, with time constant ``v_t/g`` (about
        1 s), so the elements may grow faster than the component law's ``1/t``
        decay of the along-track speed allows.
    piece : float
        Longest piece of a phase solved in one GEKKO model [s]; a longer
        phase is solved in pieces, each from where the last one ended.
    freefall_piece : float
        The same in free fall [s].
    """

    longest: float = 1.0
    growth: float = 1.3
    open_growth: float = 1.3
    piece: float = 20.0
    freefall_piece: float = 20.0

    def __post_init__(self) -> None:
        # a longest element of 0 or a growth under 1 laid the grid out for ever (refined_times never ended)
        set_number(self, "longest", "s", low=0.0, high=1e4)
        for name in ("piece", "freefall_piece"):
            value = getattr(self, name)
            if value != math.inf:  # one piece
                set_number(self, name, "s", low=0.0, high=1e6)
        for name in ("growth", "open_growth"):
            set_number(self, name, "-", low=1.0, low_inclusive=True, high=100.0)


#: The settings' switches, and their numbers that must be > 0 or >= 0 (each checked when the settings are made).
_SWITCHES = ("refine", "outputs_on_grid", "integrate_fill", "free_end", "air_frame")
_POSITIVE = (
    "phugoid_elements",
    "min_piece",
    "table_fit_rows",
    "table_fit_piece",
    "row_first",
    "free_end_first",
    "settled_first",
    "settled_step",
    "sharp_first",
)
_NON_NEGATIVE = (
    "table_fit_freefall",
    "table_fit_open",
    "table_smooth_error",
    "row_stretch",
    "settled_after",
    "sharp_bend_freefall",
    "sharp_bend_open",
)


@dataclass(frozen=True)
class Settings:
    """The numerical settings of one fidelity.

    Attributes
    ----------
    name : str
        The fidelity's name (:class:`paratrooper.Numerics` ``fidelity``).
    plan : {"phases", "report"}
        ``"phases"``: free fall, inflation and open canopy, each its own model
        from the state where the last one ended, events located on the
        solution. ``"report"``: the report's single model, a drag array that
        steps after the deploy instant, on the uniform output grid.
    nodes : int
        Collocation nodes per element (GEKKO ``NODES``), 2 to 6 (:data:`NODES_RANGE`).
    tolerance : float
        Solver tolerances (GEKKO ``RTOL`` and ``OTOL``), from :data:`MIN_TOLERANCE` (1e-12) to 1.
    solver_options : tuple of str
        IPOPT options (GEKKO ``solver_options``). A simulation is a square
        system of equations (no objective, no degrees of freedom), so IPOPT's
        steps are Newton steps on the equations and the Hessian of the
        Lagrangian does not steer them: a limited-memory approximation saves
        APMonitor its second derivatives, and MA27 factors these small banded
        systems faster than MA57.
    elements : Elements
        The grid's elements and pieces.
    uniform_wind : Elements or None
        The elements and pieces where the wind is the same at every height
        (or there is none), if they differ from `elements`.
    refine : bool
        Whether each phase's elements are laid out from its start (refined
        after the event that started it, then growing); False takes the
        output times and the drag law's knots alone (the report's grid).
    outputs_on_grid : bool
        Whether the outputs are the grid points (and the output step is
        ignored), instead of every ``output_step`` added to the grid.
    first_fraction : float
        The first element after an event, as a fraction of the time constant
        ``m/(2·c·v)`` of the new drag law, in ``(0, 1]`` [-].
    inflation_elements : float
        Elements per fill time at least during inflation (the first one 5 times
        shorter) [-].
    peak_steps : int
        The opening's peak drag and load from scipy's integration of a
        round canopy's inflation from its solved start, sampled at this many
        equal steps (:func:`paratrooper.gekko.peak.opening_peak`), instead of the
        largest at the solve's grid points, and that inflation solved on
        `peak_elements` equal elements instead of `inflation_elements`
        refined after the deploy; 0: the grid points.
    peak_elements : int
        See `peak_steps`.
    integrate_fill : bool
        With `peak_steps`: a round canopy's whole fill taken from that
        integration (its rows at the times of `peak_elements` equal
        elements, :func:`paratrooper.gekko.peak.integrate_fill`) in place
        of the inflation's solve. The fill lasts its known fill time and
        its drag is a known function of time, so the solve finds nothing
        the integration of the same equations does not; it saves one
        ``apm`` run a jump.
    crossing_points : int
        Grid points of the re-solve of the element where a crossing lies; 0
        takes the crossing from the interpolant alone.
    steady_tol : float
        The re-solve is skipped where the motion is steady over the element:
        when the interpolant's error bound
        (:func:`paratrooper.gekko.events.steady_error`) is at most this
        [m, m/s]. A negative value re-solves every crossing.
    phugoid_elements : float
        Elements per period of a gliding canopy's phugoid at least
        (:meth:`paratrooper.gekko.glide.GlideDrag.phugoid_period`), which its
        lift leaves lightly damped [-]. Measured at `fast` on a wingsuit's
        glide of 150 s (trim airspeed 40 m/s, a period of 18 s) against
        scipy: 4 cm off on elements growing to 20 s, 1 mm on 6-s ones.
    min_piece : float
        Shortest piece a failed solve is split down to before the failure is
        raised [s].
    approach_height : float
        Under a wind that varies with height, the last `approach_height` [m]
        of the descent are solved on elements of `approach_step` [s]: a
        power or log profile changes fastest near the ground.
    approach_step : float
        See `approach_height` [s].
    free_end : bool
        Where the wind is uniform, solve a phase that nothing but an
        altitude can end (no time limit) with a free end time, straight to
        its event (:func:`paratrooper.build_model` ``end_altitude``): no
        crossing to search and re-solve, no horizon solved past the event.
    air_frame : bool
        Under the vector drag law in a uniform wind, solve the jump in the
        frame that moves with the air, turned so that the air-relative
        velocity stays in the vertical plane x-y: two states fewer and no
        wind terms, the same motion (:func:`paratrooper.gekko.simulation.air_frame`).
    table_rows : int
        Under a wind table that bends at most this many times between the
        exit and the ground, solve a phase with a free end (``free_end``)
        as in a uniform wind, on the uniform wind's elements, with a grid
        point where the predicted path crosses each row where the table
        bends (:func:`paratrooper.physics.predict.predict_crossings`), and
        the table declared as each element's straight line
        (:meth:`paratrooper.physics.wind.WindTable.declare` ``layers``),
        which the collocation follows. 0: under a wind table, the
        fixed-time pieces of `elements`. Measured at `fast` against scipy on
        whole jumps under soundings of 12, 20 and 50 rows to 6 km
        (``scripts/benchmark_wind_tables.py``, constant air): 2.1e-4,
        5.3e-5 and 2.2e-5 m in 0.11 to 0.27 s of CPU (on 1-s elements 1.4
        to 1.5 s); with 200 rows to 5 km, 1.3e-3 m in 1.5 s, no better than
        the 1-s elements. An atmosphere table's rows join the wind's where the
        two stay within this many together, and ``ln ρ`` is then each
        element's own layer's law too
        (:meth:`paratrooper.physics.atmosphere.TabulatedAtmosphere.declare`
        ``layers``): under ERA5's profile of 37 levels (12 crossed from
        3600 m) a `fast` sample took about 240 ms of CPU instead of 270 ms
        with a corner per level (``docs/benchmarks.md``), the mean landing
        of 20 the same to 5e-10 m.
    table_fit_freefall, table_fit_open, table_fit_rows, table_fit_piece : float
        Under a wind table that bends more than `table_rows` times between
        the exit and the ground (a sounding), solve a phase with a free end
        (``free_end``) on elements of at most `table_fit_freefall` [s] in
        free fall and `table_fit_open` [s] under the open canopy, there
        spanning at most `table_fit_rows` of the table's bends [-] (their
        mean spacing over the phase, at the canopy's terminal speed), in
        pieces of at most `table_fit_piece` [s], the table fitted along the path
        predicted once for the whole phase
        (:func:`paratrooper.physics.predict.predict_path`,
        :meth:`paratrooper.physics.wind.WindTable.declare` ``track``); 0:
        the fixed-time pieces of `elements`. The elements must follow the
        air-relative velocity's response to the table's bends: a sounding's
        wind changes its slope at every row, and the square of the
        air-relative velocity that each bend starts adds to the drag
        (measured: a 2000-row sounding's rough wind lengthened the canopy's
        descent by 0.043 s against a smooth wind's, which 100-s elements
        miss, 0.3 m at the landing). Measured at `fast` against scipy on
        2000-row soundings: with a row every 10 m (three soundings) the
        canopy's 2-s elements land within 3.0 to 3.8 mm and 1.4 ms, and a
        dispersion sample costs 19 % less than on 1.5-s ones (2.5-s
        elements: 1.1 cm off); with a row every 2.5 m two rows (0.65 s)
        are the bound, 8.2 mm. Free fall on 3-s elements: 1.3 cm off.
        See ``docs/wind_tables.md``.
    table_smooth_error : float
        Under such a table, a phase takes the uniform wind's long elements
        and pieces (its elements halved until they do) where what the
        table's fit along them smooths away moves the phase's end by at most
        this [m], estimated from the jumper's lag behind the wind and the
        drag of what it does not follow
        (:func:`paratrooper.physics.predict.wind_error_effect`): a smooth
        table of many rows (a forecast's levels interpolated) then costs
        little more than a short one. 0: the elements above always.
    row_first, row_growth : float
        Under the vector law's open canopy, after the grid point at a row,
        the first element as a fraction of the time constant ``v_t/g`` with
        which the air-relative velocity settles to the wind's new slope
        [-], and the growth of the elements after it [-]. In free fall the
        elements already follow a settling time of 5 s or more: the point
        at the row is all. Measured on the ISA jump under the example
        sounding (the canopy opened at once) against scipy: 3.9e-4 m on 39
        points with 1.0 and 8, 3.5e-4 m on 45 points with 0.3 and 3; on
        the sounding's whole jump 1.1e-4 m and 9.9e-5 m; 0.11 m with no
        point at the rows.
    row_stretch : float
        Where a phase's elements grow without restarting at the rows (free
        fall), a row's point takes the place of the nearest grid point when
        no element beside it becomes more than ``1 + row_stretch`` times as
        long as it was (:func:`paratrooper.gekko.grid.with_marks`), instead
        of splitting an element in two [-]. 0 adds a point at every row.
    sharp_bend_freefall, sharp_bend_open, sharp_first, sharp_growth : float
        Under a table solved on its rows (``table_rows``), a row bends
        sharply for a phase when the change of the wind's slope with
        altitude there [1/s] times the phase's time constant ``v_t/g`` [s]
        is more than `sharp_bend_freefall` in free fall, `sharp_bend_open`
        under the vector law's open canopy [-] (0: no row does). That
        product is the transient of the air-relative velocity the bend
        starts, as a fraction of ``v_t``. After such a row the elements
        start again from `sharp_first` of ``v_t/g`` and grow by
        `sharp_growth` (under the open canopy until `settled_after` time
        constants, then by `settled_growth`), as after an event, instead
        of a grid point at the row alone (free fall) or ``row_first``
        and ``row_growth`` (the canopy). ``fast`` takes 0.1 and 0.02 with
        0.3 and 1.5. Measured against scipy on a jump from 4000 m (pull at
        1200 m, constant air) under a five-row table of layers 160 to
        570 m, winds to 28 m/s and 0.27 1/s of shear in free fall (a bend
        of 2.0 there): 236 mm off with a point at each row alone (30 mm
        with half the winds, 3.1 mm with a quarter), 0.63 mm on 31 points
        instead of 24 (0.30 mm, 0.22 mm); over 48 random tables of 3 to 8
        rows (layers at least 50 or 150 m, winds of ±30 m/s) at most
        2.2 mm instead of 99 mm, 7 to 9 points more. A sounding's bends
        (``examples/sounding.csv``: at most 0.01 in free fall and under
        the canopy) take no point more; the tests' rough 50-row table to
        6 km 98 points instead of 76 (2.5e-5 m from scipy instead of
        1.0e-4 m, 21 % more time).
    free_end_first : float
        The first element of such a phase, as a fraction of the start's time
        constant [-]. Measured on the ISA jump's free fall to 1500 m against
        scipy: 1.0e-4 m with 0.3 (12 points), 1.4e-4 m with 0.1 (16 points).
        ``fast`` takes 0.4 with `settled_first` 0.4 (below).
    settled_first, settled_after, settled_growth, settled_step : float
        The vector law's open canopy with a free end: the first element
        `settled_first` of the opening's time constant ``m/(2·c·v)``, growth
        by the open growth through the opening, until `settled_after` times
        the descent's own time constant ``v_t/g`` (more from a start far
        from the steady descent: :func:`paratrooper.gekko.simulation._settling_times`),
        then by `settled_growth` once the descent rate has settled, up to
        `settled_step` [s]. ``fast`` takes 3 and 8 with the open growth 1.7
        and `row_stretch` 0.35: over the eleven jumps of
        ``scripts/fast_grid_checks.py`` 285 points instead of 311 (24
        instead of 28 for the load's belly groups), the largest landing
        error against scipy 3.1e-4 m as before (``docs/benchmarks.md``).
        Measured on the ISA jump's descent from 1500 m against scipy:
        landing within 4.1e-5 m on 16 points, against 3.4e-5 m on 23 points
        with growth 1.6 throughout (1.3e-4 m on 14 points with 1.8 through
        the opening). Whole jumps at ``fast`` against scipy, with
        `free_end_first` and `settled_first` 0.3 and 0.2 → 0.4 and 0.4: the
        ISA jump in two winds 2.2e-4 → 2.0e-4 m and 2.8e-4 → 2.5e-4 m on 31
        → 28 points; ``WHOLE`` of the tests in a uniform wind 3.0e-5 →
        9.0e-5 m on 36 → 33 points; under the tests' five-row table 2.2e-4
        → 2.3e-4 m on 43 → 40; ``examples/windy.toml`` under its sounding
        1.0e-4 → 1.4e-4 m on 43 → 42 (``docs/benchmarks.md``).

    Raises
    ------
    ParameterError
        Naming the field, for any field that GEKKO or the runner cannot run
        (a number of nodes GEKKO would run as another, a piece of 0 s, a
        switch that is not a bool), when the settings are made (also by
        :func:`dataclasses.replace`).
    """

    name: str
    plan: Literal["phases", "report"] = "phases"
    nodes: int = 6
    tolerance: float = 1e-10
    solver_options: tuple[str, ...] = ("linear_solver ma27", "hessian_approximation limited-memory")
    elements: Elements = Elements()
    uniform_wind: Elements | None = None
    refine: bool = True
    outputs_on_grid: bool = False
    first_fraction: float = 0.1
    inflation_elements: float = 40.0
    peak_steps: int = 0
    peak_elements: int = 6
    integrate_fill: bool = False
    crossing_points: int = 9
    steady_tol: float = 1e-7
    phugoid_elements: float = 6.0
    min_piece: float = 1.0
    approach_height: float = 20.0
    approach_step: float = 0.02
    free_end: bool = False
    air_frame: bool = False
    table_rows: int = 0
    table_fit_freefall: float = 0.0
    table_fit_open: float = 0.0
    table_fit_rows: float = 2.0
    table_fit_piece: float = 80.0
    table_smooth_error: float = 0.0
    row_first: float = 1.0
    row_growth: float = 8.0
    row_stretch: float = 0.0
    sharp_bend_freefall: float = 0.0
    sharp_bend_open: float = 0.0
    sharp_first: float = 0.3
    sharp_growth: float = 1.5
    free_end_first: float = 0.3
    settled_first: float = 0.2
    settled_after: float = 2.0
    settled_growth: float = 3.0
    settled_step: float = 100.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", f"must be a non-empty string, got {shown(self.name)}")
        if self.plan not in PLANS:
            raise ParameterError("plan", f"must be one of {', '.join(PLANS)}, got {shown(self.plan)}")
        object.__setattr__(self, "nodes", check_nodes(self.nodes))
        check_tolerance(self.tolerance)
        object.__setattr__(self, "solver_options", check_solver_options(self.solver_options))
        set_number(self, "first_fraction", "-", low=0.0, high=1.0)
        for name in ("elements", "uniform_wind"):
            value = getattr(self, name)
            if not isinstance(value, Elements) and not (name == "uniform_wind" and value is None):
                raise ParameterError(name, f"must be an Elements, got {shown(value)}")
        # 0 divided by in the layout of the inflation and of its peak; -1 laid it out for ever
        set_number(self, "inflation_elements", "-", low=0.0, high=1e4)
        for name in ("peak_elements", "crossing_points"):
            value = getattr(self, name)
            low = 1 if name == "peak_elements" else 0
            if not is_whole(value) or not low <= value <= 1000:
                raise ParameterError(name, f"must be a whole number from {low} to 1000, got {shown(value)}")
            object.__setattr__(self, name, int(value))  # numpy's int64 as Python's, as nodes is kept
        set_number(self, "approach_step", "s", low=0.0, high=100.0)
        set_number(self, "approach_height", "m", low=0.0, low_inclusive=True, high=1e4)
        set_number(self, "steady_tol", "-", high=1.0)  # negative: every crossing re-solved
        for name in _SWITCHES:
            check_switch(name, getattr(self, name))
        for name, high in (("peak_steps", 100_000), ("table_rows", 100_000)):
            value = getattr(self, name)
            if not is_whole(value) or not 0 <= value <= high:
                raise ParameterError(name, f"must be a whole number from 0 to {high} (0: none), got {shown(value)}")
            object.__setattr__(self, name, int(value))
        # a piece, step or share of 0 or below laid a grid out for ever or of nothing; infinity, the same
        for name in _POSITIVE:
            set_number(self, name, "-", low=0.0, high=1e6)
        for name in _NON_NEGATIVE:  # 0 turns the refinement off
            set_number(self, name, "-", low=0.0, low_inclusive=True, high=1e6)
        # under 1 the elements shrink for ever, as Elements' growth
        for name in ("row_growth", "settled_growth", "sharp_growth"):
            set_number(self, name, "-", low=1.0, low_inclusive=True, high=100.0)

    def gekko_options(self, max_time: float, max_iter: int) -> GekkoOptions:
        """The options of a simulation's GEKKO model (IMODE 4) with these settings and the solve limits."""
        return GekkoOptions(
            imode=SIMULATION_IMODE,
            nodes=self.nodes,
            tolerance=self.tolerance,
            max_time=max_time,
            max_iter=max_iter,
            solver_options=self.solver_options,
            time_shift=0,  # a re-solve is the same horizon again, not the next one
        )

    def elements_for(self, uniform_wind: bool) -> Elements:
        """The elements for a jump whose wind is uniform (or absent) or not."""
        if uniform_wind and self.uniform_wind is not None:
            return self.uniform_wind
        return self.elements


#: Accuracy first: 1-s elements refined after each event, 6 nodes, RTOL 1e-10.
#: Pieces of at most 20 s: with 600 s, IPOPT failed to converge on a 3500-m
#: free fall in thin air from its flat initial guess; 30-s pieces converged
#: and took a third of the time, with landings that agree to 1e-9 s and
#: 1e-6 m. APMonitor's time grows faster than the grid, so shorter pieces are
#: cheaper still: on six jumps to the ground 20-s pieces took 12 % less CPU
#: than 30-s ones (15-s: 10 %), every landing within 4e-8 m. The approach grid: against scipy, a log-profile landing moved by
#: 1-2 cm on the 1-s grid, by under 1 mm on 0.02-s elements. The crossing
#: re-solve: the interpolant can be off by more than 1 mm/s in a fast
#: transient (a pull just above the ground). The IPOPT options: 12 % less CPU
#: on the report's jump, the same answer to the last digit GEKKO returns.
ACCURATE = Settings(name="accurate")

#: For when only the events and the landing matter (a dispersion). Where the
#: wind is uniform: elements up to 20 s (1.2e-4 m at touchdown against
#: accurate with 10-s or 20-s elements: the error is in the refined grid
#: after the events), each phase in one solve but a free fall in 120-s pieces
#: (in one 150-s piece from 9000 m in thin air IPOPT failed), and the vector
#: law's open descent on elements growing by 1.6 (within 8.7e-5 m of 1.3 on
#: the README's 100 dispersion samples, 5.3 s instead of 6.6 s). Under a wind
#: that changes with height the long elements were up to 1 m off (a table's
#: kinks, a log profile's curvature), so under a profile the elements and
#: pieces are accurate's; a table of at most 50 bends over the jump has a grid
#: point at each row its path crosses (``table_rows``), its elements refined after a row
#: that bends sharply for the phase (``sharp_bend_*``), a longer one free-end
#: pieces on elements that follow its bends (``table_fit_*``). Outputs only at the grid points; RTOL 1e-8 moved the landing
#: by under 1e-6 m and took a quarter less time. A phase that only an altitude
#: can end is solved with a free end time (four solves of the ISA jump became
#: two: 190 to 126 ms of CPU a jump, the same landing to 3e-5 m). The inflation
#: on six equal elements, its peak drag and load integrated over the fill on
#: 200 samples of scipy's integration: on examples/windy.toml under the example sounding 45
#: points became 7 and a sample's CPU 250 to 156 ms; the landing moved by 2e-6 m
#: and the peak drag is 3e-7 from scipy's (4e-5 on the 45 points). On four
#: elements the landing moved by 2e-5 m, on three by 4.7e-4 m.
FAST = Settings(
    name="fast",
    tolerance=1e-8,
    uniform_wind=Elements(longest=20.0, open_growth=1.7, piece=math.inf, freefall_piece=120.0),
    outputs_on_grid=True,
    free_end=True,
    air_frame=True,
    table_rows=50,
    table_fit_freefall=1.5,
    table_smooth_error=1e-4,
    table_fit_open=2.0,
    peak_steps=200,
    integrate_fill=True,
    free_end_first=0.4,
    settled_first=0.4,
    settled_after=3.0,
    settled_growth=8.0,
    row_stretch=0.35,
    sharp_bend_freefall=0.1,
    sharp_bend_open=0.02,
)

#: The 2021 report's discretisation: one model on the uniform output grid, the
#: drag array stepping inside the element after the deploy instant, GEKKO's
#: default 2 nodes, tolerances and solver options, the ground crossing from the interpolant.
REPORT = Settings(
    name="report",
    plan="report",
    nodes=2,
    tolerance=1e-6,
    solver_options=(),
    elements=Elements(piece=math.inf, freefall_piece=math.inf),
    refine=False,
    crossing_points=0,
)

#: The settings of each fidelity by name.
SETTINGS: dict[str, Settings] = {s.name: s for s in (ACCURATE, FAST, REPORT)}


def chosen_settings(settings: Any, fidelity: str) -> Settings:
    """`settings`, or those of `fidelity` (:func:`settings_for`) where it is None.

    The one rule of every function that takes a ``settings`` argument.

    Raises
    ------
    ParameterError
        Naming ``settings``, for anything but a :class:`Settings` or None
        (a fidelity's name included: it is the jump's ``numerics.fidelity``).
    """
    if settings is None:
        return settings_for(fidelity)
    if not isinstance(settings, Settings):
        raise ParameterError(
            "settings",
            "must be a Settings (ACCURATE, FAST or REPORT of paratrooper.gekko.settings, or a dataclasses.replace "
            f"of one) or None; a fidelity by name is the jump's numerics.fidelity, got {shown(settings)}",
        )
    return settings


def settings_for(fidelity: str) -> Settings:
    """The settings of a fidelity by name (``"accurate"``, ``"fast"`` or ``"report"``)."""
    try:
        return SETTINGS[fidelity]
    except KeyError:
        raise ParameterError("fidelity", f"must be one of {', '.join(SETTINGS)}, got {fidelity!r}") from None
