"""A phase's instant that lies inside a recording gap is in the gap, bounded by its ends, never "observed".

A hop and pop's exit, found from the line through its fall's first fixes
back to where it starts, was "observed" at 820.9 s inside a gap from 819.8
to 822.0 s (the shared 24-08-04 FlySight 2 log with 2 s of rows removed),
with no bounds. The rule is checked on its own here; that log is not
shipped.
"""

from __future__ import annotations

import numpy as np

from paratrooper.logs.phases import PHASE_GAP, _Boundary, _gap_after, _inside_gap

#: Fixes at 5 Hz with a 2.2-s recording gap from 819.8 to 822.0 s.
T = np.concatenate([np.arange(810.0, 819.81, 0.2), np.arange(822.0, 830.0, 0.2)])


def test_an_instant_inside_a_gap_is_in_it_with_the_gaps_ends_as_bounds():
    found = _inside_gap(T, _gap_after(T), _Boundary(int(np.searchsorted(T, 820.9)), 820.9))
    assert found.status == "in_gap"
    assert found.t == 820.9
    assert (found.earliest, found.latest) == (T[T < 820.9][-1], 822.0)
    assert found.latest - found.earliest >= PHASE_GAP


def test_an_instant_between_close_fixes_stays_observed():
    found = _inside_gap(T, _gap_after(T), _Boundary(int(np.searchsorted(T, 815.1)), 815.1))
    assert found.status == "observed"
    assert (found.earliest, found.latest) == (None, None)
