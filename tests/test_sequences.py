"""One rule of what is a list of items (a point, a list of fits or names): text and bytes of every kind are not."""

from __future__ import annotations

import collections

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.validation import check_point, check_sequence, is_sequence


@pytest.mark.parametrize("value", [[1.0, 2.0], (1.0, 2.0), np.array([1.0, 2.0]), range(2)])
def test_lists_tuples_and_flat_arrays_are_sequences(value):
    assert is_sequence(value)


@pytest.mark.parametrize(
    "value",
    [
        "ab",
        b"\x05\x07",
        bytearray(b"\x05\x07"),  # measured before: the point (5, 7)
        memoryview(b"\x05\x07"),
        collections.UserString("ab"),  # measured before: the names ('a', 'b')
        {"a": 1, "b": 2},
        {1.0, 2.0},
        np.array(1.0),
        np.zeros((2, 2)),
        (v for v in (1.0, 2.0)),
    ],
    ids=["str", "bytes", "bytearray", "memoryview", "UserString", "dict", "set", "0-d", "2-d", "generator"],
)
def test_text_bytes_mappings_sets_and_other_arrays_are_not(value):
    assert not is_sequence(value)
    with pytest.raises(ParameterError, match="^names: must be a list or a tuple of names"):
        check_sequence("names", value, "names")


def test_a_point_of_bytes_is_refused():
    with pytest.raises(ParameterError, match=r"^target: must be two numbers \(x, z\)"):
        check_point("target", bytearray(b"\x05\x07"))
