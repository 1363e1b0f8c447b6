"""A solve whose answer no jump can fly is a failed solve, not a state for the next piece to refuse.

IPOPT reported success under a 300-row table whose wind changes by 2 m/s
from row to row, with a free fall moving at 10.8 km/s after 5 s; the next
piece refused it as its start, "start.vx: must be ... <= 2140.84 [m/s]",
a bad input nobody gave.
"""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, build_model
from paratrooper.errors import SolveError
from paratrooper.gekko.build import MAX_START_SPEED
from paratrooper.gekko.solve import _check_motion


@pytest.mark.parametrize("bad", [10799.05, -3000.0, np.nan])
def test_a_solution_faster_than_any_jump_is_a_failed_solve_and_closes_its_model(bad):
    model = build_model(REPORT_JUMP, np.linspace(0.0, 5.0, 6))
    states = {name: np.zeros(6) for name in ("vx", "vy", "vz")}
    states["vx"][-1] = bad
    with pytest.raises(SolveError, match=r"the solver's answer is no motion: vx = .* m/s at t = 5 s"):
        _check_motion(model, states)
    assert model.closed


def test_a_solution_within_the_fastest_motion_passes():
    with build_model(REPORT_JUMP, np.linspace(0.0, 5.0, 6)) as model:
        states = {name: np.full(6, MAX_START_SPEED) for name in ("vx", "vy", "vz")}
        assert _check_motion(model, states) is None
