"""Solving a model locally: one solve and its arrays.

:func:`solve` never returns the iterate of a failed solve. A model that
solves stays open, so that it can be changed and solved again; GEKKO never
removes its run folders, and the model's :meth:`~paratrooper.JumpModel.close`
(or a ``with`` block) does. A failed solve closes the model (unless asked to
keep it, see :data:`paratrooper.errors.DEBUG_ENV`).

Every solve is bounded: APMonitor stops at the jump's
``numerics.max_time`` seconds and ``numerics.max_iter`` iterations, and
the model's session kills ``apm`` if it runs past the time limit. The
``apm`` process, its output and its errors are the session's
(:class:`paratrooper.gekko.session.GekkoSession`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError, SolveError
from paratrooper.gekko.build import MAX_START_SPEED, JumpModel, check_schedule
from paratrooper.gekko.session import MESSAGE_LENGTH as MESSAGE_LENGTH
from paratrooper.gekko.session import failure_message, failure_reason
from paratrooper.gekko.settings import SIMULATION_IMODE, check_nodes
from paratrooper.physics.state import State
from paratrooper.records import ReadOnly
from paratrooper.validation import LIMITS, MAX_GRID_POINTS, check_kind, check_limited, check_switch, is_real, shown

#: The arrays :func:`solve` extracts from a :class:`~paratrooper.gekko.build.JumpModel`.
STATE_NAMES = ("x", "y", "z", "vx", "vy", "vz", "v", "Fx", "Fy", "Fz")


@dataclass(frozen=True)
class Solution(ReadOnly):
    """Raw arrays of one successful solve at every grid point, with diagnostics.

    Attributes
    ----------
    t : ndarray
        The grid times [s].
    states : dict of str to ndarray
        The arrays of :data:`STATE_NAMES` at the grid times: position [m],
        velocity and speed [m/s], drag plus gravity [N]; zeros for an axis
        the model did not declare.
    solve_time : float
        Time APMonitor reported for the solve [s].
    """

    t: np.ndarray
    states: dict[str, np.ndarray]
    solve_time: float = field(compare=False)  # how long the solve took is no part of what it found

    def state(self, i: int) -> State:
        """The state at grid index `i` (from the end if negative, as a sequence's)."""
        n = self.t.size
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not -n <= i < n:
            # 10**6 or "a" raised numpy's IndexError
            raise ParameterError("i", f"must be a grid index from {-n} to {n - 1}, got {shown(i)}")
        s = self.states
        return State(
            t=float(self.t[i]),
            **{k: float(s[k][i]) for k in ("x", "y", "z", "vx", "vy", "vz")},
        )


def solve(model: JumpModel, keep_failed: bool | None = None) -> Solution:
    """Solve `model` locally and return its arrays.

    A model that solves stays open: change a value (``model.mass.value = 90``,
    the drag parameter, a start value) and solve it again, each solve
    starting from the last one's answer over the same horizon. Its
    discretisation (``NODES``, the grid) is fixed by the first solve. Close
    it when done (:meth:`paratrooper.JumpModel.close`, or a ``with`` block),
    which removes GEKKO's run folder. A failed solve closes it.

    Parameters
    ----------
    model : JumpModel
        The model (:func:`paratrooper.build_model`).
    keep_failed : bool, optional
        Keep the run folder of a failed solve, with APMonitor's output in
        it, and name it in the error (default: whether
        :data:`paratrooper.errors.DEBUG_ENV` is set).

    Returns
    -------
    Solution
        The arrays at every grid point.

    Raises
    ------
    SolveError
        If GEKKO or APMonitor fails, reports a status other than success, or
        runs past the time limit. The message is one line of at most
        :data:`MESSAGE_LENGTH` characters: the jump, the phase and its time
        span, and what failed. No arrays of a failed solve are returned.
    ParameterError
        If the model was closed, its ``NODES`` or grid changed since it was
        solved, the grid has more than
        :data:`paratrooper.validation.MAX_GRID_POINTS` points, or its mass,
        its gravity (constant gravity) or its drag (the report's model) was
        set to a value a jump refuses (the model stays open).
    TypeError
        If `model` is not a :class:`paratrooper.JumpModel`.
    """
    check_kind(model, JumpModel, "model", "a paratrooper.JumpModel (build_model, build_report_model)")
    if keep_failed is not None:
        check_switch("keep_failed", keep_failed)  # "no" kept the run folder of a failed solve
    if model.closed:
        raise ParameterError("model", "is closed (its run folder is removed); build it again to solve it")
    _check_by_hand(model)
    m = model.gekko
    if int(m.options.IMODE) != SIMULATION_IMODE:
        # IMODE 7 returned the starting guess as a success, 5000 m for 90 s; IMODE 6 after a solve, -2462 m
        raise ParameterError(
            "model",
            f"IMODE {m.options.IMODE}: a jump's model is a simulation, solved at IMODE {SIMULATION_IMODE} "
            "(the fit and the guidance build models of their own)",
        )
    try:  # set by hand: 1 was solved as 2, and 20 as 6, without a word
        check_nodes(m.options.NODES)
    except ParameterError as exc:
        raise exc.renamed("model.gekko.options.NODES") from None
    discretisation = (int(m.options.NODES), tuple(float(t) for t in m.time))
    if model.solved_with not in (None, discretisation):
        # measured: a re-solve after NODES changed from 6 to 3 reported success with
        # a trajectory 1.9 km off the closed form (a fresh model with 3 nodes: 0.6 m)
        raise ParameterError("model", "NODES or the grid changed since it was solved; build a new model to change them")
    if model.time.size > MAX_GRID_POINTS:
        model.close()
        raise ParameterError("model", f"has {model.time.size} grid times, at most {MAX_GRID_POINTS} in one solve")
    try:
        solve_time = model.session.solve(where=_where(model), keep_failed=keep_failed)
    except BaseException:  # a failed solve, Ctrl-C, SIGTERM: nothing of this model is wanted any more
        model.close()  # a kept folder is a copy, which no `with` block or later run removes
        raise
    model.solved_with = discretisation
    states = {name: _values(getattr(model, name), model.time.size) for name in STATE_NAMES}
    _check_motion(model, states)
    if model.v is None:  # a model declared without its speed (build_model(..., speed=False))
        states["v"] = np.sqrt(states["vx"] ** 2 + states["vy"] ** 2 + states["vz"] ** 2)
    # the mass the forces accelerate and the gravity at every point, for the slopes and the loads
    states["inertia"] = _field(model.inertia if model.inertia is not None else model.mass, model.time.size)
    states["g"] = _field(model.gravity, model.time.size)
    # a copy: the model's own grid stays the model's, and may be changed by hand
    return Solution(t=np.array(model.time, dtype=float), states=states, solve_time=solve_time)


def _check_motion(model: JumpModel, states: dict[str, np.ndarray]) -> None:
    """Refuse a solution no jump can fly: a velocity component not finite or beyond :data:`MAX_START_SPEED`.

    IPOPT reported success under a 300-row table of 2 m/s from row to row
    with a free fall moving at 10.8 km/s after 5 s, which the next piece
    refused as its start, naming ``start.vx``; as a failed solve, the piece
    is halved and solved again.
    """
    for name in ("vx", "vy", "vz"):
        values = states[name]
        beyond = ~(np.abs(values) <= MAX_START_SPEED)  # NaN too
        if beyond.any():
            i = int(np.argmax(beyond))
            model.close()
            raise SolveError(
                failure_message(
                    model.session.label,
                    f"the solver's answer is no motion: {name} = {values[i]:.6g} m/s at t = {model.time[i]:.6g} s, "
                    f"beyond the {MAX_START_SPEED:.0f} m/s any jump can move at",
                    _where(model),
                    None,
                )
            )


def _where(model: JumpModel) -> str:
    t = model.time
    phase = {"freefall": "the free fall", "inflation": "the inflation", "open": "the open-canopy descent"}
    return f"in {phase.get(model.law.name, 'the whole jump')} from t = {t[0]:.6g} s to {t[-1]:.6g} s"


def _message(model: JumpModel, error: str, output: str, kept: str | None) -> str:
    """One short line: the jump, why the solve failed in words, and where; never APMonitor's model text."""
    numerics = model.jump.numerics
    why = failure_reason(error, output, numerics.max_time, numerics.max_iter, model.gekko.solver_options or ())
    return failure_message(model.session.label, why, _where(model), kept)


def _check_by_hand(model: JumpModel) -> None:
    """The values a user may set by hand (``model.mass.value = 90``), checked by the jump's rules before APMonitor reads them.

    A NaN mass was APMonitor's "@error: Model Expression"; ``True`` was a
    1-kg jumper and ``[80, 90]`` a mass GEKKO wrote as its first item; a
    report model's drag of 0 fell 35 km underground.
    """
    from gekko.gk_parameter import GKParameter

    quantities = {"mass": model.mass}
    if model.jump.gravity_model == "constant":  # under inverse-square gravity the model weighs by altitude
        quantities["gravity"] = model.gravity
    for name, quantity in quantities.items():
        raw = _raw(quantity)
        if not is_real(raw):
            raise ParameterError(name, f"must be one number [{LIMITS[name].unit}], got {shown(raw)}")
        check_limited(name, raw)
    if isinstance(model.drag, GKParameter):  # the report's drag at each grid time; otherwise an expression
        check_schedule(_raw(model.drag), model.time)


def _raw(quantity) -> Any:
    """A GEKKO quantity's value as given: a constant's ``GK_Value`` holds the number in its own ``value``."""
    return quantity.value.value if hasattr(quantity.value, "value") else quantity.value


def _field(quantity, size: int) -> np.ndarray:
    """A GEKKO constant's value at every point, or an intermediate's solved values."""
    values = np.atleast_1d(np.asarray(_raw(quantity), dtype=float))
    return np.full(size, float(values[0])) if values.size == 1 else values


def _values(variable, size: int) -> np.ndarray:
    """A solved variable's values; zeros for an axis the model did not declare."""
    if variable is None:
        return np.zeros(size)
    return np.array(list(variable.value), dtype=float)
