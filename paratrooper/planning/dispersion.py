"""Landing dispersion: a Monte Carlo of whole jumps over uncertain parameters.

The samples are drawn first, all of them, from one
:class:`numpy.random.Generator` in a fixed order, so the same seed gives the
same samples whatever runs them. Each sample is one :func:`paratrooper.simulate`
to the ground (at the base jump's fidelity unless told otherwise), run on any
:class:`concurrent.futures.Executor` (one thread per core by default: each
GEKKO solve runs in its own ``apm`` process, so threads run in parallel). The
results are taken back in sample order and written to the CSV as they come
(in place, flushed row by row: a killed run leaves the samples finished so
far, and the footprint JSON says whether the run was complete), so the file
is the same for any number of workers and memory holds only a few numbers
per sample (in arrays of the requested size) and the few samples in flight.

A sample records every error of its own in its row, so an exception from
the executor is the executor's: a Dask worker that dies has its samples run
again by the scheduler (the same inputs give the same row); a scheduler that
goes away stops the run with the samples taken so far
(:class:`DispersionIncomplete`).
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import io
import math
import os
import pickle
import threading
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.errors import ExecutorError, MachineError, ParameterError, SolveError, machine_fault
from paratrooper.gekko.settings import settings_for
from paratrooper.io.files import StreamedCSV, Target, check_outputs, csv_number
from paratrooper.planning.footprint import STATUSES
from paratrooper.planning.uncertainty import (
    DEPLOY_OFFSET,
    MEMBER,
    POLAR_WIND,
    VARIED_WINDS,
    Choice,
    Distribution,
    check_polar,
)
from paratrooper.records import ReadOnly
from paratrooper.scenario import schema
from paratrooper.scenario.jump import WIND_NEEDS_VECTOR, Fidelity, Jump, inert_beside, jump_inputs, varies_nothing
from paratrooper.scenario.schema import PARAMETERS
from paratrooper.validation import check_limited, check_runner, check_whole, is_whole

#: Output columns of a sample, after its inputs.
OUTPUTS = ("landing_t", "landing_x", "landing_z", "landing_speed", "drift", "peak_force", "peak_drag_g")


class DispersionInterrupted(KeyboardInterrupt):
    """A dispersion stopped by Ctrl-C (or SIGTERM, SIGHUP); `finished` samples were kept.

    `result` holds those samples (its ``complete`` is False).
    """

    def __init__(self, finished: int, total: int, result: DispersionResult | None = None) -> None:
        # a plan's sweep of forecast times with nothing varied draws no sample: "after 0 of 0 samples" said nothing
        super().__init__(f"interrupted after {finished} of {total} samples" if total else "interrupted")
        self.finished = finished
        self.total = total
        self.result = result

    def __reduce__(self) -> tuple[Any, ...]:
        # an exception pickles as its class called on its args, here the one message: a worker or a pool could not
        # send it back, nor copy.copy make one
        return (type(self), (self.finished, self.total, self.result), self.__dict__)


class DispersionIncomplete(ExecutorError):
    """A dispersion stopped because its executor failed; `finished` samples were kept.

    `result` holds those samples (its ``complete`` is False) and `cause`
    the executor's exception (a Dask scheduler gone: ``CancelledError``; a
    worker lost on every retry: ``KilledWorker``); the CSV keeps their rows.
    """

    def __init__(self, finished: int, total: int, result: DispersionResult, cause: BaseException) -> None:
        why = f"{type(cause).__name__}: {cause}".rstrip(": ")
        super().__init__(f"the samples' executor failed after {finished} of {total} samples ({why})")
        self.finished = finished
        self.total = total
        self.result = result
        self.cause = cause

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.finished, self.total, self.result, self.cause), self.__dict__)


@dataclass(frozen=True)
class Sample:
    """One sample: its index, its inputs by parameter name, and the jump they make (None if invalid).

    `nominal`, when given, is the jump whose solutions start the sample's
    solves (:func:`paratrooper.gekko.simulation.warm_starts`): the first valid
    sample of the dispersion, the same for every worker.
    """

    index: int
    inputs: dict[str, float]
    jump: Jump | None
    error: str | None = None
    parameter: str | None = None
    nominal: Jump | None = None


def draw(uncertainty: dict[str, Distribution], n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """`n` draws of every parameter, in the sorted order of the names (so a seed fixes them all)."""
    check_whole("samples", n)
    return {name: uncertainty[name].sample(rng, n) for name in sorted(uncertainty)}


#: An ensemble: each member's number and the jump parameters it gives (its wind and atmosphere tables).
Members = Mapping[int, Mapping[str, Any]]


def make_jump(
    base: Jump, inputs: dict[str, float], heading: float | None = None, members: Members | None = None
) -> Jump:
    """`base` with `inputs` replaced (a wind speed and direction become wind_x, wind_z; a member its tables; a deploy offset is added to the pull altitude).

    The base's other triggers stay: a drawn ``deploy_altitude`` under a
    ``deploy_time`` deploys at whichever comes first. The command line
    clears the alternatives the user did not type (:func:`paratrooper.cli.options.uncertain_base`).
    """
    changes: dict[str, Any] = {k: float(v) for k, v in inputs.items() if k not in (*POLAR_WIND, MEMBER, DEPLOY_OFFSET)}
    if DEPLOY_OFFSET in inputs:
        pull = changes.get("deploy_altitude", base.flat["deploy_altitude"])
        if pull is None:
            raise ParameterError("deploy_altitude", "is needed to vary deploy_offset, which moves the pull altitude")
        changes["deploy_altitude"] = float(pull) + float(inputs[DEPLOY_OFFSET])
    if MEMBER in inputs:
        if members is None:
            raise ParameterError("member", "a member is drawn from an ensemble: give the members")
        changes.update(members[int(inputs[MEMBER])])
    if "wind_speed" in inputs:
        from paratrooper.physics.wind import components

        assert heading is not None, "check_polar requires a heading with a wind speed and direction"
        # a negative speed drawn is no wind's (it reversed the wind): an invalid sample, as a negative mass is
        speed = check_limited("wind_speed", inputs["wind_speed"])
        direction = check_limited("wind_direction", inputs["wind_direction"])  # -5.7e307° was a sample "ok"
        wx, wz = components(speed, direction, heading)
        changes.update(wind_x=float(wx), wind_z=float(wz))
    return dataclasses.replace(base, **changes)


def _sets(name: str) -> tuple[str, ...]:
    """The jump parameters a varied input `name` sets in :func:`make_jump` (a polar wind its components, an offset the pull)."""
    if name in POLAR_WIND:
        return ("wind_x", "wind_z")
    if name == DEPLOY_OFFSET:
        return ("deploy_altitude",)
    return (name,)


def check_wind_given(
    uncertainty: Mapping[str, Any],
    by: str,
    named: Mapping[str, str] | None = None,
    spell: Callable[[str], str] = str,
) -> None:
    """Refuse a varied wind that a wind table `by` gives would replace (``wind_x``, ``wind_speed``, ...).

    A drawn wind replaces a wind table (:func:`paratrooper.scenario.schema.cleared_by`):
    the forecast's profile was dropped for a uniform wind. The table's error
    is varied by ``wind_scale`` and ``wind_turn`` instead. `by` names the
    table's source (``"the weather file"``, ``"member 2's wind table"``),
    `named` each distribution where it was given, `spell` a parameter as
    the user writes it (the command line's ``wind-scale``).

    Raises
    ------
    ParameterError
        Naming the first such distribution.
    """
    clash = sorted(k for k in uncertainty if k != MEMBER and "wind_table" in schema.cleared_by(_sets(k)))
    if clash:
        names = ", ".join(map(spell, clash))
        raise ParameterError(
            (named or {}).get(clash[0], f"uncertainty {clash[0]!r}"),
            f"{by} gives the wind: vary {spell('wind_scale')} and {spell('wind_turn')} (its speed and direction "
            f"error), not {names}",
        )


def check_member_clash(
    uncertainty: Mapping[str, Any], members: Members, named: Mapping[str, str] | None = None
) -> None:
    """Refuse an input that both `uncertainty` varies and a member of `members` sets or replaces.

    A member's parameters replace the jump's (:func:`make_jump`): a varied
    ``wind_z`` beside a member's own ``wind_z`` was recorded as drawn while
    every sample flew the member's value. A varied wind beside a member's
    wind table (a weather file's ensemble) is the command line's rule for a
    weather file (:func:`paratrooper.cli.options.check_weather_uncertainty`)
    and is refused here for the library too. `named` names each distribution
    where it was given (default ``uncertainty 'NAME'``).

    Raises
    ------
    ParameterError
        Naming the distribution, the member and the parameter it sets.
    """
    for number in sorted(members):
        if members[number].get("wind_table") is not None:
            check_wind_given(uncertainty, f"member {number}'s wind_table", named)
    for name in sorted(uncertainty):
        if name == MEMBER:
            continue
        sets = _sets(name)
        for number in sorted(members):
            given = members[number]
            where = (named or {}).get(name, f"uncertainty {name!r}")
            both = [key for key in sets if key in given]
            if both:
                raise ParameterError(
                    where, f"{both[0]} is varied by uncertainty and set by member {number}: give it in one of them"
                )
            # a pull timer and a pull altitude work together (schema.COMBINED), as in check_replaced
            replaced = [key for key in schema.cleared_by(sets) if key in given and key not in schema.COMBINED]
            if replaced:
                raise ParameterError(
                    where, f"{name} is varied by uncertainty and replaced by member {number}'s {replaced[0]}"
                )


def nominal_jump(base: Jump, uncertainty: dict[str, Distribution], heading: float | None = None) -> Jump:
    """The nominal jump of a Monte Carlo over `base`: every uncertain input at its distribution's centre.

    A plan's release point, drift and warnings are this jump's, so that its
    probabilities are of the jumps it plans: planned on the base's own
    ``wind_x = 0`` beside samples drawn about 2 m/s, a stick's release point
    was some 500 m off its samples' mean. A drawn ensemble member stays the
    base's own (the nominal's weather); a pull offset moves the base's pull
    by its centre (:func:`make_jump`). The samples are still drawn over
    `base` itself.
    """
    centres = {k: float(d.center) for k, d in uncertainty.items() if k != MEMBER}
    return make_jump(base, centres, heading) if centres else base


def samples(
    base: Jump,
    uncertainty: dict[str, Distribution],
    n: int,
    rng: np.random.Generator,
    heading: float | None = None,
    members: Members | None = None,
) -> Iterator[Sample]:
    """The samples of a dispersion, in order. Inputs that make an invalid jump give ``jump=None`` and the error."""
    check_polar(uncertainty, heading)
    draws = draw(uncertainty, n, rng)
    for i in range(n):
        inputs = {name: float(values[i]) for name, values in draws.items()}
        try:
            yield Sample(i, inputs, make_jump(base, inputs, heading, members))
        except ParameterError as exc:
            yield Sample(i, inputs, None, str(exc), exc.parameter)


def check_inputs(base: Any, uncertainty: Any, heading: Any = None, rng: Any = None, members: Any = None) -> None:
    """Refuse, before any sample, a dispersion no sample can be made of.

    `base` must be a :class:`~paratrooper.Jump`; `uncertainty` a mapping of
    :data:`~paratrooper.planning.uncertainty.VARIABLE` names to
    distributions; `heading` a true track (0 to 360°) or None; `rng` a
    generator, None or a seed from 0 to
    :data:`~paratrooper.validation.MAX_SEED`; `members` a mapping or None.
    And the nominal jump, every input at its distribution's centre
    (:func:`nominal_jump`), must be a jump: a wind varied under the report's
    component law, or a NaN heading, made every sample invalid, blamed on
    ``wind_x``, after the run.

    Raises
    ------
    TypeError
        For a `base` that is no Jump, naming ``base``.
    ParameterError
        Naming the argument or the parameter.
    """
    from paratrooper.gekko.build import check_jump
    from paratrooper.planning.uncertainty import check_uncertainty, polar_heading
    from paratrooper.validation import check_heading

    check_jump(base, "base")  # the argument's name: "jump must be a paratrooper.Jump" named none of run_dispersion's
    check_uncertainty(uncertainty)
    if heading is not None:
        heading = check_heading("heading", heading)
        if polar_heading(uncertainty, heading) is None:  # it was dropped without a word
            raise ParameterError(
                "heading",
                "turns a varied wind speed and direction into components, and neither is varied: leave it out",
            )
    check_seed("rng", rng)
    if members is not None:
        check_members(base, members)
        check_member_clash(uncertainty, members)
    check_polar(dict(uncertainty), heading)
    check_varied_wind(base, uncertainty)
    # the command line refused them; the library ran them. An ensemble's members each give a wind of their own
    inert = inert_beside(base.flat, {*uncertainty, *([MEMBER] if members else [])})
    changes_nothing = sorted(set(uncertainty) & set(inert))
    if changes_nothing:
        name = changes_nothing[0]
        raise ParameterError(f"uncertainty {name!r}", varies_nothing(name, inert[name]))
    check_replaced(base, uncertainty)
    nominal_jump(base, {k: d for k, d in uncertainty.items() if k != MEMBER}, heading)
    check_ends(base, uncertainty, heading, members=members)
    if MEMBER in uncertainty and not members:
        raise ParameterError(f"uncertainty {MEMBER!r}", "is drawn from an ensemble's members: give the members")
    if members:
        centres = {k: float(d.center) for k, d in uncertainty.items() if k != MEMBER}
        for number in sorted(members):
            # a member beside the inputs at their centres: a varied wind_x beside a member's wind table made
            # every sample invalid, after the run
            try:
                make_jump(base, {**centres, MEMBER: float(number)}, heading, members)
            except ParameterError as exc:
                raise ParameterError(f"members[{number}]", f"with the inputs at their centres: {exc}") from None


def check_varied_wind(
    base: Jump,
    uncertainty: Mapping[str, Any],
    named: Mapping[str, str] | None = None,
    advice: str = 'give the base jump drag_law="vector"',
) -> None:
    """Refuse a drawn wind under a drag law that has no form relative to the air, named where it was given.

    The centre may be calm and every sample not: each sample was invalid,
    and the refusal named the drag law, which nobody gave. `named` names each
    distribution where it was given (``--vary TEXT``; default ``uncertainty
    'NAME'``); `advice` says how to give the law.

    Raises
    ------
    ParameterError
        Naming the first varied wind.
    """
    drawn = sorted(set(uncertainty) & set(VARIED_WINDS))
    if drawn and base.drag_law != "vector":
        where = (named or {}).get(drawn[0], f"uncertainty {drawn[0]!r}")
        raise ParameterError(where, f"{WIND_NEEDS_VECTOR}: {advice}")


def check_replaced(base: Jump, uncertainty: Mapping[str, Any], named: Mapping[str, str] | None = None) -> None:
    """Refuse a varied input that replaces another way of giving the same thing, which the jump was given.

    A drawn ``drag_open`` replaced an MC-6 by a round canopy, a drawn lumped
    free-fall drag a typed drag area, without a word (:data:`~paratrooper.scenario.schema.ALTERNATIVES`).
    The report's own defaults are replaced, as a layer replaces them, and a
    pull timer and a pull altitude work together (``COMBINED``). `named`
    names each distribution where it was given (default ``uncertainty 'NAME'``).

    Raises
    ------
    ParameterError
        Naming the distribution and what it would replace.
    """
    if base.flat.get("wind_table") is not None:
        check_wind_given(uncertainty, "the jump's wind_table", named)
    for name in uncertainty:
        if name == MEMBER:
            continue
        for key in schema.cleared_by({name}):
            value = base.flat.get(key)
            if key in schema.COMBINED or key in uncertainty or value is None or value == PARAMETERS[key].default:
                continue
            given = f"{key} = {value:g}" if isinstance(value, (int, float)) else key
            where = (named or {}).get(name, f"uncertainty {name!r}")
            raise ParameterError(where, f"varies {name}, which replaces the jump's {given}: give one of them")


def check_ends(
    base: Jump,
    uncertainty: Mapping[str, Distribution],
    heading: float | None,
    named: Mapping[str, str] | None = None,
    members: Members | None = None,
) -> None:
    """Refuse a distribution whose bounds (a choice's every value) make no jump, the other inputs at their centres.

    ``choice:80:-5`` for the mass made half the samples invalid, and the
    statistics were those of the other half; ``uniform:-10:100`` the same
    for a share. A normal's draws reach its bounds only in its tails
    (:attr:`Normal.ends`): a draw beyond the range is an invalid sample,
    counted as such. `named` names each distribution where
    it was given (``--vary TEXT``; default ``uncertainty 'NAME'``). With
    `members`, each end is checked under the first member (whose wind a
    scale acts on).

    Raises
    ------
    ParameterError
        Naming the distribution, the value and why it makes no jump.
    """
    centres = {k: float(d.center) for k, d in uncertainty.items() if k != MEMBER}
    if members:
        centres[MEMBER] = float(min(members))
    for name, distribution in uncertainty.items():
        if name == MEMBER:
            continue
        for value in dict.fromkeys(distribution.ends):  # each once
            if value == distribution.center:
                continue  # the nominal jump's, checked already
            try:
                make_jump(base, {**centres, name: value}, heading, members)
            except ParameterError as exc:
                where = (named or {}).get(name, f"uncertainty {name!r}")
                raise ParameterError(where, f"draws {value:g}, which makes no jump: {exc}") from None


def check_seed(name: str, seed: Any) -> Any:
    """`seed` if it is a numpy Generator, None or a whole number from 0 to :data:`~paratrooper.validation.MAX_SEED`.

    A whole number written as a float (``1.0``, TOML's ``1e3``) is its int, as
    every whole parameter takes one (:func:`~paratrooper.validation.check_whole`).

    `name` is the argument as the caller named it (``rng`` of
    :func:`run_dispersion`, ``seed`` of a plan's :class:`~paratrooper.planning.plan.Sampling`).

    Raises
    ------
    ParameterError
        Naming `name` and what it may be.
    """
    from paratrooper.validation import MAX_SEED, is_real, shown

    if seed is None or isinstance(seed, np.random.Generator):
        return seed
    if is_real(seed) and not is_whole(seed) and float(seed).is_integer() and 0 <= float(seed) <= MAX_SEED:
        seed = int(seed)  # 1.0 was refused, where n = 2.0 and max_iter = 50.0 are taken
    if not is_whole(seed) or not 0 <= seed <= MAX_SEED:
        raise ParameterError(name, f"must be a numpy Generator, None or a seed from 0 to {MAX_SEED}, got {shown(seed)}")
    return int(seed)


def check_members(base: Jump, members: Any) -> None:
    """Refuse an ensemble whose members are not whole numbers each giving a jump of `base`'s parameters.

    Every member is drawn by some sample: a member that makes no jump (a
    wind table under the report's component law, a parameter the jump does
    not have) made every sample that drew it invalid, after the run.
    """
    from paratrooper.validation import shown

    if not isinstance(members, Mapping):
        raise ParameterError("members", f"must be a mapping of member numbers to jump parameters, got {shown(members)}")
    for number, given in members.items():
        if not is_whole(number):  # a file may number its members from -3 (tests/test_weather.py)
            raise ParameterError("members", f"member numbers must be whole numbers, got {shown(number)}")
        where = f"members[{number}]"
        if not isinstance(given, Mapping) or not all(isinstance(k, str) for k in given):
            raise ParameterError(where, f"must be a mapping of jump parameters (wind_table, ...), got {shown(given)}")
        replaced = [k for k in schema.cleared_by(given) if base.flat.get(k) not in (None, PARAMETERS[k].default)]
        if replaced:
            # the base's own wind_x was dropped for the member's table without a word
            raise ParameterError(
                where,
                f"gives {', '.join(sorted(given))}, which replaces the base jump's {replaced[0]} "
                f"({base.flat[replaced[0]]!r}): give the base without it",
            )
        try:
            dataclasses.replace(base, **given)
        except ParameterError as exc:
            raise ParameterError(f"{where} {exc.parameter}", exc.message) from None
        except TypeError as exc:  # a keyword the jump does not have
            raise ParameterError(
                where, str(exc).replace("Jump() got an", "is an").replace("keyword argument", "jump parameter")
            ) from None


def run_sample(sample: Sample) -> dict[str, Any]:
    """Simulate one sample and return its row (a module-level function, so process pools and Dask can send it)."""
    from paratrooper.gekko.simulation import simulate

    row: dict[str, Any] = {"sample": sample.index, **sample.inputs, "status": "invalid", "error": sample.error}
    row.update(dict.fromkeys(OUTPUTS, math.nan))
    if sample.jump is None:
        return row
    try:
        warm = _warm_starts(sample.nominal) if sample.nominal is not None else None
        result = simulate(sample.jump) if warm is None else simulate(sample.jump, warm=warm)
    except SolveError as exc:
        row.update(status="failed", error=str(exc))
        return row
    except ParameterError as exc:  # an input valid as a jump but not for the models (say, beyond the ISA table)
        row.update(status="invalid", error=str(exc))
        return row
    except MachineError:  # every sample would meet it: "no sample of 4 landed" said of a file-size limit
        raise
    except Exception as exc:  # anything else is recorded too, so that one sample cannot stop the run
        fault = machine_fault(exc)  # a full disk met outside a solve is the machine's all the same
        if fault is not None:
            raise fault from None
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}")
        return row
    if result.opening is not None:
        row.update(peak_force=result.opening.peak_force, peak_drag_g=result.opening.peak_drag_g)
    land = result.landing
    if land is None:
        row.update(status="not landed", error=f"still {result.final.y:.1f} m up at t = {result.final.t:g} s")
        return row
    row.update(
        status="ok",
        error=None,
        landing_t=land.t,
        landing_x=land.x,
        landing_z=land.z,
        landing_speed=land.speed,
        drift=land.drift,
    )
    if result.impact is not None:  # kept (where and how fast) but not a landing
        row.update(status="no canopy", error=result.impact)
    elif result.hard_landing is not None:  # the nominal's rule (plan's simulate_to_ground): kept, not a landing
        row.update(status="hard landing", error=result.hard_landing)
    return row


#: Warm starts of this process by nominal jump and settings (their pickle), the few most recent ones.
_WARM: dict[bytes, _WarmSlot] = {}
_WARM_LOCK = threading.Lock()
_WARM_KEPT = 4


class _WarmSlot:
    """One nominal jump's warm starts, made by the first thread that asks; the others wait for that one."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.done = False
        self.value: Any = None


def _warm_starts(nominal: Jump) -> Any:
    """The warm starts of `nominal`, solved once per process (other threads asking for them wait).

    Only the threads that ask for the same nominal jump wait: the samples of
    another dispersion running beside it (a sweep's next time) go on. They
    only save time: if making them fails in any way, the samples start cold (None).
    """
    from paratrooper.gekko.simulation import warm_starts

    # the settings too: the same jump solved with other settings makes other models
    key = pickle.dumps((nominal, settings_for(nominal.numerics.fidelity)))
    with _WARM_LOCK:
        slot = _WARM.get(key)
        if slot is None:
            while len(_WARM) >= _WARM_KEPT:
                _WARM.pop(next(iter(_WARM)))
            slot = _WARM[key] = _WarmSlot()
    with slot.lock:
        if not slot.done:
            try:
                slot.value = warm_starts(nominal)
            except Exception:  # a sample then reports its own error, cold
                slot.value = None
            slot.done = True
        return slot.value


def _with_nominal(stream: Iterator[Sample]) -> Iterator[Sample]:
    """`stream` with the first valid sample's jump as every sample's nominal jump."""
    nominal = None
    for sample in stream:
        if nominal is None:
            nominal = sample.jump
        yield sample if nominal is None else dataclasses.replace(sample, nominal=nominal)


@dataclass(frozen=True)
class DispersionResult(ReadOnly):
    """The rows of a dispersion as arrays, and the base jump and distributions behind them.

    Attributes
    ----------
    base : Jump
        The base jump (every sample is it with the varied parameters replaced).
    uncertainty : dict
        The distributions by parameter name.
    seed : int or None
        The seed of the generator, when one was given as a number.
    inputs : dict of ndarray
        Each varied parameter's value in every sample.
    status : ndarray of str
        ``ok``, ``invalid``, ``failed``, ``not landed``, ``no canopy`` or
        ``hard landing`` (:data:`~paratrooper.planning.footprint.STATUSES`).
    outputs : dict of ndarray
        :data:`OUTPUTS` of every sample [s, m, m, m/s, m, N, g]; NaN where a sample has none.
    errors : dict of int to str
        The message of every sample that is not ``ok``.
    requested : int or None
        The number of samples asked for (more than ran if the run was stopped).
    """

    base: Jump
    uncertainty: dict[str, Distribution]
    seed: int | None
    inputs: dict[str, np.ndarray]
    status: np.ndarray
    outputs: dict[str, np.ndarray]
    errors: dict[int, str]
    requested: int | None = None

    @property
    def complete(self) -> bool:
        """Whether every requested sample ran."""
        return self.requested is None or self.status.size == self.requested

    @property
    def ok(self) -> np.ndarray:
        """Mask of the samples that landed."""
        return self.status == "ok"

    def statistics(self, target: tuple[float, float] | None = None) -> dict[str, Any]:
        """The footprint statistics (:func:`paratrooper.planning.footprint.statistics`)."""
        from paratrooper.planning.footprint import statistics

        return statistics(self, target)


def run_dispersion(
    base: Jump,
    uncertainty: dict[str, Distribution],
    n: int,
    rng: np.random.Generator | int | None = None,
    *,
    heading: float | None = None,
    executor: Executor | None = None,
    workers: int | None = None,
    csv_path: str | Path | Target | StreamedCSV | None = None,
    progress: Callable[[int], None] | None = None,
    fidelity: Fidelity | None = None,
    members: Members | None = None,
) -> DispersionResult:
    """Run `n` samples of `base` with `uncertainty` and collect their landings.

    Parameters
    ----------
    base : Jump
        The base jump. A sample that does not reach the ground within its
        ``duration`` is recorded as ``not landed``; give ``duration=math.inf``.
    uncertainty : dict of str to distribution
        Distributions by parameter name (:data:`paratrooper.planning.uncertainty.VARIABLE`).
        Empty only with `members` (which vary the weather) or with ``n = 1``
        (the base jump once, as one sample: :func:`repeated` makes that the
        `n` samples of a group that varies nothing).
    n : int
        Number of samples.
    rng : numpy.random.Generator or int, optional
        The generator, or a seed for :func:`numpy.random.default_rng`.
    heading : float, optional
        The aircraft's true track [degrees], for a varied wind speed and direction.
    executor : concurrent.futures.Executor, optional
        Where the samples run: a thread or process pool, or a Dask
        ``Client.get_executor()``. By default a thread pool of `workers`.
    workers : int, optional
        Threads of the default pool (default: one per core); beside an
        `executor`, how many samples it runs at once, which bounds the
        samples sent to it ahead of their rows (default: the executor's own
        size, or the cores).
    csv_path : str, Path or StreamedCSV, optional
        Write one row per sample as it is taken, in sample order, in place
        (see :class:`paratrooper.io.files.StreamedCSV`); ``"-"`` is the
        standard output.
    progress : callable, optional
        Called with the number of samples finished so far, after each one,
        and with 0 as the run begins (the CSV's header written).
    fidelity : {"fast", "accurate", "report"} or None, optional
        The samples' numerical fidelity (:class:`paratrooper.Numerics`); None
        (default) keeps the base jump's. ``fast`` only resolves the events
        and the landing, which is all a sample keeps: its landings agree with
        ``accurate`` to 0.35 mm in uniform winds, profiles and soundings
        (under short tables of strong shear ``fast`` was within 2.2 mm of
        scipy and ``accurate`` up to 1.2 cm, ``docs/wind_tables.md``) and it runs about eleven times faster
        (``scripts/benchmark_dispersion.py``). At ``fast`` every sample's
        solves start from the first valid sample's solutions (warm starts,
        :func:`paratrooper.gekko.simulation.warm_starts`), the same whatever
        the workers. The base's output step is kept where the fidelity
        samples by it (:meth:`paratrooper.Numerics.at`).
    members : mapping of int to mapping, optional
        An ensemble (:data:`Members`): each member's number and the jump
        parameters it gives (``wind_table``, ``atmosphere_table``). Each
        sample draws one member with equal probability, as the input
        ``member`` (:data:`~paratrooper.planning.uncertainty.MEMBER`), from
        the same generator as the other inputs and in its sorted place among
        them, so the draws are the same for any number of workers. An input
        both varied and set (or replaced) by a member is refused
        (:func:`check_member_clash`). :func:`forecast_share` then says
        how much of the spread the members make.

    Raises
    ------
    TypeError
        If `base` is not a :class:`~paratrooper.Jump`.
    ParameterError
        Naming the argument or the parameter that makes no dispersion
        (:func:`check_inputs`), before any sample: an empty `uncertainty`
        without `members` for more than one sample among them.
    DispersionInterrupted
        On Ctrl-C: running samples are let finish (their GEKKO folders are
        removed), the rest are cancelled, and the CSV keeps every sample
        taken so far; the exception's ``result`` holds them.
    DispersionIncomplete
        When the executor fails (a Dask scheduler gone; a worker that died
        is not a failure: the scheduler runs its samples again): the rest
        are cancelled, and the CSV and the exception's ``result`` keep every
        sample taken so far.
    """
    check_inputs(base, uncertainty, heading, rng, members)
    rng = check_seed("rng", rng)  # a whole float (1.0) as its int
    seed = int(rng) if is_whole(rng) else None
    generator = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    if workers is not None:
        check_whole("workers", workers)
    n = check_whole("n", n, key="samples")
    if not uncertainty and not members and n > 1:
        # every sample would be the base jump itself: n solves of one jump, and a spread of 0 reported as a result
        raise ParameterError(
            "uncertainty",
            f"is empty: nothing to vary, and the {n} samples would be the one jump {n} times; give a distribution "
            "(or n = 1 for the jump once)",
        )
    check_runner(executor, progress=progress)
    if fidelity is not None:
        # the base's own output step is no choice about samples run at fast, which would refuse it
        base = dataclasses.replace(base, numerics=base.numerics.at(fidelity))
    if members:
        if MEMBER in uncertainty:
            raise ParameterError("vary", f"{MEMBER!r} is drawn from the ensemble's members, not varied")
        # in the members' order of numbers: the draws were those of the mapping's order
        uncertainty = {**uncertainty, MEMBER: Choice(tuple(float(k) for k in sorted(members)))}
    names = sorted(uncertainty)
    stream = samples(base, uncertainty, n, generator, heading, members)
    if settings_for(base.numerics.fidelity).free_end:
        # each sample starts from the first one's solutions, whatever worker runs it
        stream = _with_nominal(stream)
    own = executor is None
    pool: Executor = ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) if executor is None else executor
    # enough samples in flight to keep every worker busy while results are taken in order
    ahead = 2 * _capacity(pool, workers) + 2
    rows = _Rows(names, n)
    pending: deque[Future] = deque()
    writer = _Writer(csv_path, names, jump_inputs(base))
    if progress is not None:
        progress(0)  # the run has begun, its CSV's header written: a command line announces it now
    try:
        for sample in stream:
            pending.append(_submit(pool, sample))
            if len(pending) >= ahead:
                _take(pending.popleft(), rows, writer, progress)
        while pending:
            _take(pending.popleft(), rows, writer, progress)
    except KeyboardInterrupt:
        from paratrooper.gekko.interrupts import holding

        partial: DispersionResult | None = None
        try:
            # a second stop (a second Ctrl-C; `timeout` signals the process and then its group) must not cut
            # the clean-up short: it left the running solves' folders and lost the partial result
            with holding():
                _cancel(pending, wait=not own)
                if own:
                    pool.shutdown(wait=True, cancel_futures=True)
                writer.close()
                partial = rows.result(base, uncertainty, seed, n)
        except KeyboardInterrupt:  # the second stop, raised at the held block's end: the first one's result stands
            if partial is None:
                raise
        raise DispersionInterrupted(rows.taken, n, partial) from None
    except _Lost as lost:
        _cancel(pending, wait=False)  # the executor is broken: waiting on it may never end
        writer.close()
        partial = rows.result(base, uncertainty, seed, n)
        raise DispersionIncomplete(rows.taken, n, partial, lost.cause) from lost.cause
    except BaseException:
        writer.close(keep=False)
        raise
    finally:
        if own:
            pool.shutdown(wait=True, cancel_futures=True)
    writer.close()
    return rows.result(base, uncertainty, seed, n)


def repeated(result: DispersionResult, n: int) -> DispersionResult:
    """A dispersion of one sample of nothing varied, as the `n` samples it stands for.

    With nothing drawn, every sample of a dispersion is its base jump, and
    the solve of one is the solve of each (the same inputs give the same
    row, whatever runs it): a plan's group that varies nothing
    (:mod:`paratrooper.planning.load`) runs its jump once,
    ``run_dispersion(base, {}, 1, ...)``, and counts it as its `n` samples,
    so that its probabilities are of as many samples as the other groups'.

    Parameters
    ----------
    result : DispersionResult
        A complete dispersion of one sample.
    n : int
        The samples it stands for.

    Returns
    -------
    DispersionResult
        Its sample's row `n` times, each with its error (if any); ``requested`` is `n`.
    """
    if result.status.size != 1 or not result.complete:
        raise ParameterError("result", f"must be a complete dispersion of one sample, got {result.status.size}")
    error = result.errors.get(0)
    return DispersionResult(
        base=result.base,
        uncertainty=dict(result.uncertainty),
        seed=result.seed,
        inputs={k: np.repeat(v, n) for k, v in result.inputs.items()},
        status=np.repeat(result.status, n),
        outputs={k: np.repeat(v, n) for k, v in result.outputs.items()},
        errors={} if error is None else dict.fromkeys(range(n), error),
        requested=n,
    )


class _Lost(Exception):
    """The executor failed to run a sample or give back its row (`cause`, its exception)."""

    def __init__(self, cause: Exception) -> None:
        super().__init__(str(cause))
        self.cause = cause


def _submit(pool: Executor, sample: Sample) -> Future:
    try:
        return pool.submit(run_sample, sample)
    except Exception as exc:  # a pool shut down, a client whose scheduler has gone
        raise _Lost(exc) from exc


def _cancel(pending: deque[Future], wait: bool) -> None:
    """Cancel the samples not yet taken; with `wait`, let the running ones finish (so their GEKKO folders go)."""
    for future in pending:
        future.cancel()
    if wait:
        for future in pending:
            if not future.cancelled():
                with contextlib.suppress(BaseException):
                    future.result()


def forecast_share(result: DispersionResult) -> dict[str, Any] | None:
    """How much of the landing spread the ensemble's members make; None without members.

    Returns
    -------
    dict or None
        ``share`` [-, 0 to 1]: the between-member part of the landing
        points' variance over the whole; ``total`` and ``between`` [m²];
        ``members`` (the members drawn by the landed samples) and ``samples``.

    Notes
    -----
    By the law of total variance the landing point's variance
    ``V = E|p − p̄|²`` (both horizontal axes) is the mean spread within a
    member plus the spread of the members' means. With ``n_g`` landed
    samples of member ``g`` (``N`` in all, ``k`` members), the sums of
    squares ``S_B = Σ n_g·|p̄_g − p̄|²`` and ``S_W = Σ_g Σ_i |p_i − p̄_g|²``,
    the between-member part is the one-way analysis of variance's
    estimate, ``B = max(0, S_B − (k − 1)·S_W/(N − k))/N``: ``S_B`` alone
    would count the within-member scatter of the ``k`` means as forecast
    spread (its expectation is ``(k − 1)`` within-member variances higher).
    The share is ``B/V`` with ``V = (S_B + S_W)/N``; 1 when the members are
    all the spread (no other input varied), near 0 when they hardly move
    the landing. It is an estimate: with 200 samples over 10 members it is
    uncertain by a few hundredths.

    References
    ----------
    .. [1] Searle, S. R., Casella, G., & McCulloch, C. E. (1992). *Variance
       Components*. Wiley, §3.5 (the ANOVA estimator of the one-way
       random model's variance components).
    """
    if MEMBER not in result.inputs:
        return None
    ok = result.ok
    member = result.inputs[MEMBER][ok]
    points = np.column_stack([result.outputs["landing_x"][ok], result.outputs["landing_z"][ok]])
    groups = np.unique(member)
    n, k = points.shape[0], groups.size
    if n == 0:
        return {"share": None, "total": None, "between": None, "members": 0, "samples": 0}
    mean = points.mean(axis=0)
    between = within = 0.0
    for g in groups:
        part = points[member == g]
        centre = part.mean(axis=0)
        between += part.shape[0] * float(np.sum((centre - mean) ** 2))
        within += float(np.sum((part - centre) ** 2))
    total = (between + within) / n
    estimate = max(0.0, between - (k - 1) * within / (n - k)) / n if n > k else between / n
    share = None if total == 0.0 else min(1.0, estimate / total)
    return {"share": share, "total": total, "between": estimate, "members": int(k), "samples": int(n)}


class _Rows:
    """Every sample's inputs, status and outputs in arrays of the requested size: a few numbers per sample."""

    def __init__(self, names: list[str], n: int) -> None:
        self.names = names
        self.numbers = {k: np.full(n, math.nan) for k in [*names, *OUTPUTS]}
        self.status = np.empty(n, dtype=f"<U{max(map(len, STATUSES))}")
        self.errors: dict[int, str] = {}
        self.taken = 0

    def add(self, row: dict[str, Any]) -> None:
        i = self.taken
        for key, values in self.numbers.items():
            values[i] = row[key]
        self.status[i] = row["status"]
        if row["error"] is not None:
            self.errors[row["sample"]] = row["error"]
        self.taken = i + 1

    def result(self, base: Jump, uncertainty: dict[str, Distribution], seed: int | None, n: int) -> DispersionResult:
        """The samples taken so far (copies: a partial result does not hold the whole arrays)."""
        done = self.taken
        numbers = {k: v[:done].copy() if done < v.size else v for k, v in self.numbers.items()}
        return DispersionResult(
            base=base,
            uncertainty=dict(uncertainty),
            seed=seed,
            inputs={k: numbers[k] for k in self.names},
            status=self.status[:done].copy() if done < self.status.size else self.status,
            outputs={k: numbers[k] for k in OUTPUTS},
            errors=dict(self.errors),
            requested=n,
        )


def _capacity(executor: Executor, workers: int | None) -> int:
    """How many samples `executor` runs at once: its pool size, a Dask cluster's threads, or the cores."""
    if workers is not None:
        return workers
    size = getattr(executor, "_max_workers", None)  # concurrent.futures pools
    if isinstance(size, int) and size > 0:
        return size
    client = getattr(executor, "_client", None)  # distributed.client.ClientExecutor
    if client is not None:
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:  # a client that cannot say: fall back to the cores
            pass
    return os.cpu_count() or 1


def _take(future: Future, rows: _Rows, writer: _Writer, progress: Callable[[int], None] | None) -> None:
    try:
        row = future.result()
    except MachineError:  # the machine's, raised by the sample: the run ends as any error's does
        raise
    except Exception as exc:  # run_sample records every error of its own: this one is the executor's
        raise _Lost(exc) from exc
    rows.add(row)
    writer.write(row)
    if progress is not None:
        progress(rows.taken)


class _Writer:
    """The samples CSV, written in place row by row (flushed), so a killed run leaves a valid prefix.

    An interrupted run keeps its rows; a run that fails on an error it
    cannot record removes the file it was writing.
    """

    def __init__(
        self, path: str | Path | Target | StreamedCSV | None, names: list[str], inputs: dict[str, str] | None = None
    ) -> None:
        self.stream: StreamedCSV | None = None
        if path is None:
            return
        own = not isinstance(path, StreamedCSV)
        if isinstance(path, StreamedCSV):
            self.stream = path
        else:
            # never over the base jump's own files (`inputs`): its wind table was replaced by the sample rows
            target = (
                path if isinstance(path, Target) else check_outputs({"csv_path": path}, inputs, stdout=("csv_path",))
            )
            self.stream = StreamedCSV(target if isinstance(target, Target) else target["csv_path"])
        self.columns = ["sample", *names, "status", *OUTPUTS, "error"]
        self.buffer = io.StringIO()
        self.csv = csv.DictWriter(self.buffer, fieldnames=self.columns, extrasaction="ignore")
        self.csv.writeheader()
        try:
            self.stream.write_header(self.buffer.getvalue())  # before any sample: a refusal loses no work
        except ParameterError:
            if own:  # a stream given is its caller's to discard
                self.stream.discard_if_empty()
            raise
        self.buffer.seek(0)
        self.buffer.truncate()

    def _flush(self) -> None:
        if self.stream is not None:
            self.stream.write(self.buffer.getvalue())  # whole rows in one write
        self.buffer.seek(0)
        self.buffer.truncate()

    def write(self, row: dict[str, Any]) -> None:
        if self.stream is not None:
            self.csv.writerow({k: _cell(row[k]) for k in self.columns})
            self._flush()

    def close(self, keep: bool = True) -> None:
        if self.stream is None:
            return
        self.stream.close()
        target = self.stream.target
        if not keep and target.path is not None and not target.stream:
            with contextlib.suppress(OSError):
                os.unlink(target.path)
        self.stream = None


def _cell(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, float):
        return csv_number(value)
    return value
