"""Time grids for the GEKKO models.

A grid is chosen from the jump's own time scales, so that the accurate
fidelity stays accurate for jumps other than the report's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from paratrooper.errors import ParameterError
from paratrooper.gekko.settings import Settings
from paratrooper.scenario.jump import Jump

#: Width of the element that carries a step in drag [s]. GEKKO interpolates a
#: parameter between grid points, so a step placed across a wide element
#: smears the drag change over it; across 1 ns the smear is negligible
#: (measured: it changes no output by more than 1e-6 m/s).
STEP_WIDTH = 1e-9


@dataclass(frozen=True)
class Grid:
    """A solve grid and where its outputs and its deploy instant are.

    Attributes
    ----------
    time : ndarray
        Grid times [s], increasing.
    output : ndarray of int
        Indices of the output samples in `time`.
    deploy : int
        Index of the deploy instant in `time`.
    """

    time: NDArray[np.float64]
    output: NDArray[np.int64]
    deploy: int


def output_times(jump: Jump) -> NDArray[np.float64]:
    """Output sample times [s]: every ``output_step`` from 0, the deploy instant and the end."""
    step = jump.numerics.output_step
    n = math.floor(jump.duration / step + 1e-9)
    regular = np.arange(n + 1) * step
    return np.unique(np.concatenate([regular[regular < jump.duration], [jump.flat["deploy_time"], jump.duration]]))


#: A last element shorter than this fraction of the width before it is a rounding remainder [-].
SNAP = 1e-9


class GridTooFine(ParameterError):
    """A grid that :func:`refined_times` would lay out with more points than it was allowed (``most``).

    Raised before the grid is made; a caller names the setting that made it
    so fine (:func:`paratrooper.gekko.simulation.simulate` does).
    """


def rounded_up(value: float) -> float:
    """`value` to 3 significant digits, not below it."""
    text = f"{value:.2e}"
    rounded = float(text)
    if rounded < value:  # the next number of 3 digits up: 0.0029141 is 0.00292
        mantissa, exponent = text.split("e")
        rounded = float(f"{float(mantissa) + 0.01:.2f}e{exponent}")
    return rounded


def check_step(name: str, step: float, span: float, most: int, where: str) -> None:
    """Refuse a `step` [s] that lays `span` [s] out in more than `most` elements, naming `name` and the least step.

    The rule of the simulation's ``approach_step`` (a step is refused, with
    the least that fits, rather than lengthened): the guidance's ``step``
    was lengthened to ``span/most`` without a word, and a step of 1e-9 s
    solved that grid for 342 s. `where` says what `span` is.

    Raises
    ------
    GridTooFine
        Naming `name`, the least step to three digits (rounded up, so it
        fits) and the bound.
    """
    if span / step <= most:
        return
    least = rounded_up(span / most)
    raise GridTooFine(
        name,
        f"must be at least {least:.3g} s for {where}, got {step:.3g} s: its elements would lay out more than "
        f"{most} elements there, at most {most} in one solve",
    )


def refined_times(
    start: float,
    end: float,
    first: float,
    longest: float,
    growth: float,
    settled: float = math.inf,
    later_growth: float | None = None,
    most: int | None = None,
) -> NDArray[np.float64]:
    """Points from `start` to `end` [s] with widths growing geometrically from `first` by `growth`, up to `longest`.

    After `start` + `settled` [s] the widths grow by `later_growth` instead
    (default `growth`): for motion that has settled after a transient.

    An element narrower than the spacing of floating-point times where it
    starts adds no point (``60 + 1e-301`` is 60): the grid is its distinct
    points.

    Raises
    ------
    GridTooFine
        If `most` is given and the grid would have more points than `most`
        (they are counted as they are laid out, so no more than `most` are
        ever made: elements of 1e-9 s over 6 s took 23 GB), or if its
        elements stay narrower than the spacing of the times where they
        are, and so would never reach `end`.
    """
    points = [start]
    width = first
    # a remainder of rounding (six equal elements summed 7e-15 s short of their end) is no element
    while points[-1] + width < end - SNAP * width:
        point = points[-1] + width
        distinct = point > points[-1]
        if distinct:
            if most is not None and len(points) + 2 > most:  # this point and the end
                raise GridTooFine(
                    "time",
                    f"would have more than {most} grid points from {start:.6g} s to {end:.6g} s "
                    f"(elements from {first:.3g} s, growing by {growth:g} up to {longest:.3g} s)",
                )
            points.append(point)
        factor = growth if later_growth is None or points[-1] < start + settled else later_growth
        wider = min(width * factor, longest)
        if not distinct and wider <= width:  # the same point for ever (repeated until memory ran out)
            raise GridTooFine(
                "time", f"has elements of {width:.3g} s, below the spacing of the times near {points[-1]:.6g} s"
            )
        width = wider
    points.append(end)
    return np.asarray(points)


def with_marks(
    times: NDArray[np.float64], marks: Sequence[float], stretch: float, fixed: Sequence[float] = ()
) -> NDArray[np.float64]:
    """`times` [s] with a point at each of `marks` [s]: the nearest free point moved there where it may be.

    A point of `times` is moved onto a mark when neither element beside it
    then becomes longer than ``1 + stretch`` times the element of `times`
    at its middle; otherwise the mark is a point of its own. The bound is
    on the grid as laid out, so moves do not compound. Marks are
    the instants where a wind table bends: the bend needs a grid point, not
    an extra element, and an extra point splits an element into a short
    piece and a longer one that the solve pays for as a whole element.

    Parameters
    ----------
    times : ndarray
        Increasing grid times [s] (:func:`refined_times`); the first and the last never move.
    marks : sequence of float
        Times strictly inside the grid [s].
    stretch : float
        How much longer than laid out a moved point may make an element [-]; 0 only adds the marks.
    fixed : sequence of float
        Points of `times` that never move [s]: marks placed already (a
        sharply bending row's, where the elements start again), which a
        mark moved onto took off the grid.
    """
    laid = np.asarray(times, dtype=float)
    if stretch <= 0.0:
        return np.union1d(laid, np.asarray(marks, dtype=float))
    widths = np.diff(laid)

    def allowed(a: float, b: float) -> float:
        middle = min(max(int(np.searchsorted(laid, 0.5 * (a + b), side="right")) - 1, 0), widths.size - 1)
        return (1.0 + stretch) * float(widths[middle])

    points = laid.tolist()
    held = {float(t) for t in fixed}
    # a point of `times` not yet moved, and none of the ends or the fixed
    free = [0 < k < len(points) - 1 and points[k] not in held for k in range(len(points))]
    for mark in sorted(float(m) for m in marks):
        k = int(np.searchsorted(points, mark))  # points[k - 1] < mark <= points[k]
        near = [i for i in (k - 1, k) if free[i]]
        i = min(near, key=lambda j: abs(points[j] - mark)) if near else -1
        if i >= 0 and (
            mark - points[i - 1] > allowed(points[i - 1], mark) or points[i + 1] - mark > allowed(mark, points[i + 1])
        ):
            i = -1
        if i >= 0:
            points[i] = mark
            free[i] = False
        else:
            points.insert(k, mark)
            free.insert(k, False)
    return np.unique(np.asarray(points, dtype=float))


def transient_time(mass: float, drag: float, speed: float) -> float:
    """Time constant [s] of quadratic-drag deceleration from `speed` [m/s]: ``m/(2·c·v)``."""
    return mass / (2.0 * drag * max(speed, 1e-3))


def time_grid(jump: Jump, settings: Settings, deploy_speed: float) -> Grid:
    """The grid of the whole jump in one model (:func:`paratrooper.gekko.build.build_report_model`).

    Parameters
    ----------
    jump : Jump
        The jump, deployed by time.
    settings : Settings
        The numerical settings: the report's plan takes the output times alone.
    deploy_speed : float
        An estimate of the speed at the deploy instant [m/s], used to size the
        first elements after the drag step (see Notes).

    Notes
    -----
    The report's plan takes the report's own grid: the uniform output times and a drag
    array that is ``c_freefall`` up to and including the deploy instant, so the
    step is smeared over the element after it. Otherwise an element of
    :data:`STEP_WIDTH` follows the deploy instant, then elements growing by
    the settings' growth from their first fraction of the opening transient's
    time constant ``m/(2·c_open·v)`` up to their longest element (and never
    wider than the output step).
    """
    td, c_free, c_open = jump.flat["deploy_time"], jump.flat["drag_freefall"], jump.flat["drag_open"]
    if td is None or c_free is None or c_open is None:
        raise ParameterError("deploy_time", "a whole-jump grid needs deploy_time, drag_freefall and drag_open")
    outputs = output_times(jump)
    if settings.plan == "report":
        time = outputs
    else:
        elements = settings.elements
        longest = min(elements.longest, jump.numerics.output_step)
        tau_free = transient_time(
            jump.jumper.mass,
            c_free,
            max(math.hypot(jump.exit.speed, jump.exit.descent_rate), jump.terminal_speed_freefall),
        )
        # before deploy, a uniform grid that divides the output step, so its
        # points coincide with the output times instead of doubling them
        per_output = math.ceil(jump.numerics.output_step / min(longest, 0.5 * tau_free))
        before = np.arange(0.0, td, jump.numerics.output_step / per_output)
        tau_open = transient_time(jump.jumper.mass, c_open, max(deploy_speed, jump.terminal_speed_open))
        first = min(longest, settings.first_fraction * tau_open)
        after = refined_times(td + STEP_WIDTH, jump.duration, first, longest, elements.growth)
        time = np.unique(np.concatenate([outputs, before, [td], after]))
    output = np.searchsorted(time, outputs)
    deploy = int(np.searchsorted(time, td))
    return Grid(time=time, output=output, deploy=deploy)
