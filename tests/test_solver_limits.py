"""A solve stopped by a limit names the limit that applied: IPOPT's own from the solver options, when given."""

import dataclasses

import pytest

from paratrooper import REPORT_JUMP, Numerics, ParameterError, SolveError, simulate
from paratrooper.gekko.settings import ACCURATE, FAST

#: A short jump: every piece that fails is halved down to the shortest, so a failing run is a few solves.
SHORT = REPORT_JUMP.with_(deploy_time=5.0, duration=10.0)


def failure(jump, *options):
    with pytest.raises(SolveError) as info:
        simulate(jump, dataclasses.replace(ACCURATE, solver_options=options))
    return str(info.value)


def test_an_iteration_limit_from_the_solver_options_is_named():
    # measured before: "no solution within the iteration limit of 250 (max_iter)": the jump's own
    # max_iter, while IPOPT had stopped at its option's 1 ("Number of Iterations....: 1")
    message = failure(SHORT, "max_iter 1")
    assert "no solution within the iteration limit of 1 (IPOPT's max_iter in solver_options)" in message
    assert "250" not in message


def test_the_solver_options_limit_is_named_over_the_jumps_own():
    # IPOPT's option overrides APMonitor's MAX_ITER (measured: max_iter 1000 under MAX_ITER 1 converged;
    # max_iter 3 under MAX_ITER 5 stopped at 3). Measured before: "iteration limit of 5 (max_iter)"
    message = failure(SHORT.with_(numerics=Numerics(max_iter=5)), "max_iter 3")
    assert "iteration limit of 3 (IPOPT's max_iter in solver_options)" in message


def test_ipopt_keeps_an_options_first_value():
    # measured: with max_iter 1 then 100, IPOPT warned "The setting will remain as: max_iter 1" and stopped at 1;
    # measured before: "iteration limit of 250 (max_iter)"
    message = failure(SHORT, "max_iter 1", "max_iter 100")
    assert "iteration limit of 1 (IPOPT's max_iter in solver_options)" in message


def test_a_cpu_time_limit_from_the_solver_options_is_named():
    # measured before: "no solution within the time limit of 300 s (max_time)" after IPOPT's
    # "EXIT: Maximum CPU time exceeded." under max_cpu_time 0.0001
    message = failure(SHORT, "max_cpu_time 0.0001")
    assert "no solution within the CPU time limit of 0.0001 s (IPOPT's max_cpu_time in solver_options)" in message


@pytest.mark.parametrize("option", ["max_iter 1e3", "max_iter 5.0"])
def test_an_integer_option_ipopt_cannot_read_is_refused(option):
    # measured before: accepted, and the solve ended "the solver found no solution (it did not converge)":
    # IPOPT 3.14.20 refused it ('Integer value expected, but non-integer option value "1e3" found')
    with pytest.raises(ParameterError, match="^solver_options: IPOPT's max_iter must be a whole number") as info:
        dataclasses.replace(FAST, solver_options=(option,))
    assert "written in digits" in str(info.value)
