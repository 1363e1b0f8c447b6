"""Piecewise-linear tables of altitude: the straight line of the layer that holds an altitude.

A wind table and an atmosphere table are both interpolated linearly between
their rows (the atmosphere's ``ln ρ``). On a GEKKO model whose grid has a
point wherever the solution crosses a row, each element lies in one layer
and the table is that layer's straight line ``a + b·y``, its coefficients
parameters: :func:`layer_lines` gives them, for
:meth:`paratrooper.physics.wind.WindTable.declare` and
:meth:`paratrooper.physics.atmosphere.TabulatedAtmosphere.declare`. At one
altitude in floats, as an integrator asks at every step, :func:`line_at`
gives the same interpolant's value.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence

import numpy as np


def layer_lines(altitudes: np.ndarray, values: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The line ``a + b·y`` of the table's layer that holds each altitude of `at` [m]: ``(a, b)``.

    Parameters
    ----------
    altitudes : numpy.ndarray
        The table's altitudes [m], increasing; at least two.
    values : numpy.ndarray
        The table's values at them (any unit).
    at : numpy.ndarray
        Altitudes [m], each inside the layer whose line is wanted.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The intercept [the values' unit] and the slope [the values' unit per m]
        at each of `at`. Below the first row and from the last row up the
        line is level, at the end row's value (the table's value there).
    """
    h = altitudes
    k = np.clip(np.searchsorted(h, at, side="right") - 1, 0, h.size - 2)
    outside = (at < h[0]) | (at >= h[-1])
    slope = np.where(outside, 0.0, (values[k + 1] - values[k]) / (h[k + 1] - h[k]))
    return np.interp(at, h, values) - slope * at, slope


def line_at(
    altitudes: Sequence[float], values: Sequence[float], slopes: Sequence[float], y: float, layer: int | None = None
) -> float:
    """The table's value at one altitude `y` [m], linear between the rows and held beyond the end rows.

    Parameters
    ----------
    altitudes : sequence of float
        The table's altitudes [m], increasing; at least two.
    values : sequence of float
        The values at the rows (any unit).
    slopes : sequence of float
        The slope of each layer between two rows [the values' unit per m].
    y : float
        The altitude [m] (not NaN).
    layer : int, optional
        ``bisect.bisect_right(altitudes, y) - 1``, when the caller has it
        already (the row at or below `y`, −1 below the table).

    Returns
    -------
    float
        The value at `y`.

    Notes
    -----
    ``s_j·(y − h_j) + v_j`` in the layer ``h_j ≤ y < h_(j+1)`` found by
    bisection, and ``v_j`` itself at a row: ``numpy.interp``'s arithmetic,
    so the same numbers to the bit, in Python floats at a fifth of its cost
    for one number (as an integrator asks at every step).
    """
    j = bisect.bisect_right(altitudes, y) - 1 if layer is None else layer
    if j < 0:
        return values[0]
    if j >= len(slopes) or y == altitudes[j]:
        return values[j]
    return slopes[j] * (y - altitudes[j]) + values[j]
