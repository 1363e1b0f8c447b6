"""How long a run took is no part of what it found: records of one computation compare equal whatever its times."""

from __future__ import annotations

import dataclasses

import paratrooper as pt
from paratrooper.scenario.results import SolverInfo

INFO = SolverInfo(status="ok", solves=3, solve_time=0.46, wall_time=1.05, grid_points=120, nodes=3)


def test_two_simulations_of_one_jump_compare_equal():
    # measured before: False, their solver's solve_time and wall_time differing
    assert pt.simulate(pt.REPORT_JUMP) == pt.simulate(pt.REPORT_JUMP)


def test_solver_records_that_differ_in_their_times_alone_are_equal():
    assert dataclasses.replace(INFO, solve_time=0.36, wall_time=0.70) == INFO


def test_solver_records_that_differ_in_what_was_solved_are_not():
    assert dataclasses.replace(INFO, grid_points=121) != INFO


def test_guidance_results_that_differ_in_their_solve_time_alone_are_equal():
    from paratrooper.gekko.guide import Flight, fly
    from paratrooper.physics.glide import MC6

    result = fly(Flight.opening(MC6, 100.0), 30.0)
    # measured before: unequal, the solve time taking part in ==
    assert dataclasses.replace(result, solve_time=result.solve_time + 1.0) == result
    assert dataclasses.replace(result, solves=result.solves + 1) != result
