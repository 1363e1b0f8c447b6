"""A grid with a point at each bend of a wind table: marks move a nearby point or add one (`with_marks`)."""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper.gekko.grid import with_marks

# elements of 1, 2, 4, 8 s
TIMES = np.array([0.0, 1.0, 3.0, 7.0, 15.0])


def test_no_stretch_only_adds_the_marks():
    assert with_marks(TIMES, [6.5], 0.0).tolist() == [0.0, 1.0, 3.0, 6.5, 7.0, 15.0]


def test_a_mark_next_to_a_point_moves_it_when_no_element_grows_too_long():
    # moving 7 to 6.5 makes the elements beside it 3.5 and 8.5 s, 6 % longer than the 8 s there
    assert with_marks(TIMES, [6.5], 0.25).tolist() == [0.0, 1.0, 3.0, 6.5, 15.0]


def test_a_mark_that_would_stretch_an_element_too_far_is_a_point_of_its_own():
    equal = np.array([0.0, 4.0, 8.0, 12.0, 16.0])
    # moving 4 to 5.2 would make an element of 5.2 s where they were 4 s: 30 % longer
    assert with_marks(equal, [5.2], 0.25).tolist() == [0.0, 4.0, 5.2, 8.0, 12.0, 16.0]
    # to 5 it makes one of 5 s: 25 %, just within
    assert with_marks(equal, [5.0], 0.25).tolist() == [0.0, 5.0, 8.0, 12.0, 16.0]


def test_the_ends_never_move_and_a_moved_point_is_not_moved_again():
    # 14.5 is nearest the end, which stays; 6.8 takes 7, and 7.2 cannot take it back from 6.8
    out = with_marks(TIMES, [14.5, 6.8, 7.2], 0.25)
    assert out[0] == 0.0
    assert out[-1] == 15.0
    assert {6.8, 7.2, 14.5} <= set(out.tolist())
    assert 7.0 not in out.tolist()


@pytest.mark.parametrize("stretch", [0.0, 0.25, 1.0])
def test_every_mark_is_a_point_and_the_grid_increases(stretch):
    rng = np.random.default_rng(3)
    for _ in range(50):
        marks = np.sort(rng.uniform(0.01, 14.99, rng.integers(1, 6)))
        out = with_marks(TIMES, marks, stretch)
        assert set(marks.tolist()) <= set(out.tolist())
        assert np.all(np.diff(out) > 0.0)
        # a point is moved only onto a mark, and never by more than the element it bounds
        before = np.max(np.diff(TIMES))
        assert np.max(np.diff(out)) <= (1.0 + stretch) * before + 1e-12


def test_a_fixed_point_is_never_moved_onto_a_mark():
    # 7 is a sharply bending row's point: moved to 6.5, that row's bend fell inside an element (1.6 m off scipy)
    assert with_marks(TIMES, [6.5], 0.25, fixed=[7.0]).tolist() == [0.0, 1.0, 3.0, 6.5, 7.0, 15.0]
