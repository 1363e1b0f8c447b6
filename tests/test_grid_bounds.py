"""Settings that would lay out a piece of more grid points than one solve takes: refused, naming the setting.

Each is refused before its grid is made (an approach_step of 1e-9 s took 23 GB), and where the
jump alone gives the piece (the first phase from the exit, the approach of a jump to the ground),
before any solve.
"""

import dataclasses
import math
import re

import numpy as np
import pytest

import paratrooper.gekko.simulation as sim
from paratrooper import REPORT_JUMP, ParameterError, simulate
from paratrooper.gekko.grid import GridTooFine, refined_times
from paratrooper.gekko.settings import ACCURATE
from paratrooper.validation import MAX_GRID_POINTS

#: The tester's jump: the report's, to the ground, under a log-law wind, the vector law (an approach phase).
WINDY = REPORT_JUMP.with_(duration=math.inf, wind_x=3.0, drag_law="vector", wind_profile="log")


@pytest.fixture
def no_solve(monkeypatch):
    """Fail the test if a model is solved."""

    def refuse(model):
        raise AssertionError("a model was solved before the settings were refused")

    monkeypatch.setattr(sim, "solve", refuse)


def least(message):
    """The least value a refusal's message allows ("must be at least X")."""
    return float(re.search(r"must be at least (\S+)", message).group(1))


def approach_piece(jump):
    """The approach's piece [s]: the runner's time to the ground from the approach height,
    ``1.3·h/v_t + v_t/g + 2``, with the open canopy's steady speed ``v_t = √(m·g/c_open)``."""
    terminal = math.sqrt(jump.jumper.mass * jump.gravity / jump.flat["drag_open"])
    return 1.3 * ACCURATE.approach_height / terminal + terminal / jump.gravity + 2.0


@pytest.mark.parametrize("step", [1e-9, 1e-7, 1e-6, 0.002])
def test_a_fine_approach_step_is_refused_before_any_solve_naming_it(step, no_solve):
    # measured before: 1e-9 ate 23 GB (killed), 1e-7 a MemoryError, 1e-6 "time: has 5837958 grid times,
    # at most 2000 in one solve" after 8 to 10 s of solves, 0.002 "time: has 2926 grid times" after 1.1 s;
    # with the solves refused here, each failed "a model was solved". After: refused at once, "at least
    # 0.00292 s"
    with pytest.raises(ParameterError) as info:
        simulate(WINDY, dataclasses.replace(ACCURATE, approach_step=step))
    assert info.value.parameter == "approach_step"
    assert "\n" not in str(info.value)
    assert f"got {step!r}" in str(info.value)


def test_the_approach_step_allowed_follows_from_the_approach_piece():
    # the piece P has at least P/s - g/(g - 1) + 1 points on elements of s = approach_step after first
    # elements growing by g = 1.3 to it: s >= P/(MAX - 1 + g/(g - 1)), 0.0029141 s for P = 5.838 s.
    # measured before: a MemoryError under a 2.5-GB limit, after the descent's solves
    with pytest.raises(ParameterError) as info:
        simulate(WINDY, dataclasses.replace(ACCURATE, approach_step=1e-9))
    growth = ACCURATE.elements.open_growth
    bound = approach_piece(WINDY) / (MAX_GRID_POINTS - 1 + growth / (growth - 1.0))
    assert least(str(info.value)) >= bound
    assert least(str(info.value)) <= 1.005 * bound  # rounded up to 3 digits


def test_a_tiny_first_fraction_is_refused_before_any_solve_naming_it(no_solve):
    # measured before: "time: has 2666 grid times, at most 2000 in one solve"; after: "first_fraction:
    # must be at least 6.23e-225 for the free fall from t = 0 s to 20 s, got 1e-300: ..."
    with pytest.raises(ParameterError) as info:
        simulate(WINDY, dataclasses.replace(ACCURATE, first_fraction=1e-300))
    assert info.value.parameter == "first_fraction"
    assert "\n" not in str(info.value)
    # the first element ε·τ grows by 1.3 to the 1-s elements in log(1/(ε·τ))/log(1.3) elements, with the
    # exit's time constant τ = m/(2·c·v_t), v_t = √(m·g/c); the 20-s piece has some 40 points more
    # (its 1-s elements and outputs): ε ≈ 1.3^-(MAX - 40)/τ
    c, mass, g = WINDY.flat["drag_freefall"], WINDY.jumper.mass, WINDY.gravity
    tau = mass / (2.0 * c * math.sqrt(mass * g / c))
    expected = -(MAX_GRID_POINTS - 40) * math.log10(1.3) - math.log10(tau)
    assert math.log10(least(str(info.value))) == pytest.approx(expected, abs=0.5)


def test_elements_below_the_spacing_of_the_times_add_no_point():
    # at t = 228 s (an approach's start) a first element of 1e-201 s adds nothing to the time until the
    # elements pass its spacing, 2.8e-14 s. Measured before: 2047 points of which 1643 repeated the one
    # before (404 distinct), so that counting them would refuse a grid the solve takes
    time = refined_times(228.0, 234.0, 1e-201, 0.02, 1.3, most=MAX_GRID_POINTS)
    assert np.all(np.diff(time) > 0.0)
    # from the spacing 2^-45·228 up to 0.02 s by 1.3, then 0.02-s elements to 234 s
    spacing = math.ulp(228.0)
    expected = math.log(0.02 / spacing) / math.log(1.3) + 6.0 / 0.02
    assert time.size == pytest.approx(expected, rel=0.05)


def test_elements_that_never_pass_the_spacing_of_the_times_are_refused():
    # measured before: elements of 1e-20 s at t = 60 s repeated the point 60 for ever, a MemoryError under
    # a 2.5-GB limit after 48 s
    with pytest.raises(GridTooFine):
        refined_times(60.0, 61.0, 1e-20, 1e-20, 1.3)


def test_a_grid_is_counted_before_it_is_made():
    # measured before: 6 s of 1e-9-s elements is 6e9 points, a MemoryError under a 2.5-GB limit after 57 s;
    # the count stops at the bound
    with pytest.raises(GridTooFine, match="more than 2000 grid points"):
        refined_times(0.0, 6.0, 1e-9, 1e-9, 1.3, most=MAX_GRID_POINTS)


def test_a_fine_approach_step_is_refused_when_its_piece_is_laid_out():
    # a jump of a given duration may end before its approach: its grid is refused where it is laid
    # out, after the solves before it, still naming the setting and before the grid is made.
    # measured before: 23 GB at 1e-9 s (killed), a MemoryError under a 2.5-GB limit; after: refused after
    # the solves of the descent
    jump = WINDY.with_(duration=300.0)
    with pytest.raises(ParameterError) as info:
        simulate(jump, dataclasses.replace(ACCURATE, approach_step=1e-9))
    assert info.value.parameter == "approach_step"
    assert least(str(info.value)) >= approach_piece(jump) / (MAX_GRID_POINTS - 1)


def test_elements_too_short_are_refused_naming_the_elements(no_solve):
    # measured before: Elements(longest=1e-9) over the free fall's 20-s pieces laid out 2e10 points: a
    # MemoryError under a 2.5-GB limit after 91 s (2.3 GB resident); after: refused before any solve
    elements = dataclasses.replace(ACCURATE.elements, longest=1e-9)
    with pytest.raises(ParameterError) as info:
        simulate(REPORT_JUMP, dataclasses.replace(ACCURATE, elements=elements))
    assert info.value.parameter == "elements"
