"""Sums, differences and products that leave out an operand of exactly 0 or 1.

The package writes each formula once, for numbers, arrays and GEKKO
expressions alike (:mod:`paratrooper.physics.equations`). Where one operand
is a plain number that is exactly 0 or 1 (the wind in the air's frame, the
base of the troposphere, a drag with no constant part, a canopy that has
finished its fill), GEKKO would still write it into the model, as
``(v4-0.0)``, ``(0.0+...)`` or ``*(1.0)``, and APMonitor would read it and
evaluate it at every collocation node. These functions leave such an
operand out; for numbers the result is the same to the bit
(``x − 0 = x + 0 = x·1 = x``), and an array is always a new array, as the
operator would give.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from paratrooper.validation import is_real

__all__ = ["minus", "plus", "times"]


def _exactly(value: Any, number: float) -> bool:
    """Whether `value` is a plain number (not an array, not a GEKKO expression) equal to `number`."""
    # a GEKKO expression's == builds an equation, which is truthy: test the type first
    return is_real(value) and value == number


def _keeps(value: Any) -> bool:
    """Whether `value` may be returned as it is (an array is copied by the operator, so it is left to it)."""
    return not isinstance(value, np.ndarray)


def minus(a: Any, b: Any) -> Any:
    """``a − b``, or `a` itself when `b` is exactly 0."""
    return a if _exactly(b, 0.0) and _keeps(a) else a - b


def plus(a: Any, b: Any) -> Any:
    """``a + b``, or the other operand when one is exactly 0."""
    if _exactly(b, 0.0) and _keeps(a):
        return a
    if _exactly(a, 0.0) and _keeps(b):
        return b
    return a + b


def times(a: Any, b: Any) -> Any:
    """``a·b``, or the other operand when one is exactly 1."""
    if _exactly(b, 1.0) and _keeps(a):
        return a
    if _exactly(a, 1.0) and _keeps(b):
        return b
    return a * b
