"""Canopy physics against the report's sizing and hand-computed values."""

import math

import numpy as np
import pytest

from paratrooper import ParameterError
from paratrooper.physics.canopy import (
    FILL_CONSTANT,
    INFLATION_EXPONENT,
    descent_rate,
    drag_area,
    fill_time,
    inflation_fraction,
    lumped_drag,
    size_canopy,
)

# The report's sizing inputs: mass [kg], g [m/s²], ρ [kg/m³], C_d [-], descent rate [m/s].
REPORT = (80.0, 9.8, 1.1256, 0.56, 8.0)


def test_size_canopy_gives_the_reports_seven_metres():
    diameter = size_canopy(*REPORT)
    assert diameter == pytest.approx(7.0, abs=0.05)  # the report rounds to 7 m
    assert diameter == pytest.approx(math.sqrt(8 * 80 * 9.8 / (math.pi * 1.1256 * 0.56 * 64)), rel=1e-15)


def test_descent_rate_is_the_inverse_of_size_canopy():
    mass, gravity, density, cd, rate = REPORT
    diameter = size_canopy(mass, gravity, density, cd, rate)
    assert descent_rate(mass, gravity, density, cd, diameter) == pytest.approx(rate, rel=1e-12)
    for rate in (3.0, 5.5, 12.0):
        d = size_canopy(mass, gravity, density, cd, rate)
        assert descent_rate(mass, gravity, density, cd, d) == pytest.approx(rate, rel=1e-12)


def test_descent_rate_under_the_reports_seven_metre_canopy():
    rate = descent_rate(80.0, 9.8, 1.1256, 0.56, 7.0)
    assert rate == pytest.approx(8.0, abs=0.1)
    # Weight balances drag at that rate.
    assert 0.5 * 1.1256 * rate**2 * 0.56 * math.pi / 4 * 49 == pytest.approx(80 * 9.8, rel=1e-12)


def test_drag_area_and_lumped_drag_by_hand():
    assert drag_area(7.0, 0.56) == pytest.approx(0.56 * math.pi * 49 / 4, rel=1e-15)
    assert lumped_drag(1.225, 0.56 * math.pi * 49 / 4) == pytest.approx(
        0.5 * 1.225 * 0.56 * math.pi * 49 / 4, rel=1e-15
    )
    assert lumped_drag(1.225, drag_area(7.0, 0.56)) == pytest.approx(13.2002, abs=5e-5)  # 0.343 × 38.4845


def test_fill_time():
    assert FILL_CONSTANT == 8.0
    assert fill_time(7.0, 60.0) == pytest.approx(8 * 7 / 60, rel=1e-15)
    assert fill_time(7.0, 60.0, n=4.0) == pytest.approx(4 * 7 / 60, rel=1e-15)


def test_inflation_fraction_endpoints_and_square_law():
    assert INFLATION_EXPONENT == 2.0
    fill = 0.9
    assert inflation_fraction(0.0, fill) == 0.0
    assert inflation_fraction(fill, fill) == 1.0
    assert inflation_fraction(fill / 2, fill) == pytest.approx(0.25, rel=1e-15)
    assert inflation_fraction(-1.0, fill) == 0.0  # before deployment
    assert inflation_fraction(10.0, fill) == 1.0  # after full inflation
    assert isinstance(inflation_fraction(0.3, fill), float)


def test_inflation_fraction_on_arrays_is_monotone():
    fill = 0.9
    s = np.linspace(-0.5, 2.0, 251)
    f = inflation_fraction(s, fill)
    assert isinstance(f, np.ndarray)
    assert f.shape == s.shape
    assert np.diff(f).min() >= 0.0, np.diff(f).min()  # never falls
    assert f.min() == 0.0
    assert f.max() == 1.0
    inside = (s > 0) & (s < fill)
    np.testing.assert_allclose(f[inside], (s[inside] / fill) ** 2, rtol=1e-14)
    np.testing.assert_allclose(inflation_fraction([0.0, 0.45, 0.9], fill), [0.0, 0.25, 1.0], rtol=1e-15)


BAD_POSITIVE = [0.0, -1.0, math.nan, math.inf, "1", None, True]


@pytest.mark.parametrize("bad", BAD_POSITIVE)
@pytest.mark.parametrize(
    ("function", "good", "index", "name"),
    [
        (drag_area, (7.0, 0.56), 0, "diameter"),
        (drag_area, (7.0, 0.56), 1, "cd"),
        (lumped_drag, (1.225, 21.5), 0, "density"),
        (lumped_drag, (1.225, 21.5), 1, "drag_area"),
        (size_canopy, REPORT, 0, "mass"),
        (size_canopy, REPORT, 1, "gravity"),
        (size_canopy, REPORT, 2, "density"),
        (size_canopy, REPORT, 3, "cd"),
        (size_canopy, REPORT, 4, "descent_rate"),
        (descent_rate, (80.0, 9.8, 1.1256, 0.56, 7.0), 0, "mass"),
        (descent_rate, (80.0, 9.8, 1.1256, 0.56, 7.0), 1, "gravity"),
        (descent_rate, (80.0, 9.8, 1.1256, 0.56, 7.0), 2, "density"),
        (descent_rate, (80.0, 9.8, 1.1256, 0.56, 7.0), 3, "cd"),
        (descent_rate, (80.0, 9.8, 1.1256, 0.56, 7.0), 4, "diameter"),
        (fill_time, (7.0, 60.0, 8.0), 0, "diameter"),
        (fill_time, (7.0, 60.0, 8.0), 1, "speed"),
        (fill_time, (7.0, 60.0, 8.0), 2, "n"),
        (inflation_fraction, (0.3, 0.9), 1, "fill"),
    ],
)
def test_positive_inputs_are_validated(function, good, index, name, bad):
    args = list(good)
    args[index] = bad
    with pytest.raises(ParameterError, match=rf"^{name}: must be a finite number > 0 \["):
        function(*args)


@pytest.mark.parametrize("bad", [math.nan, math.inf, [0.1, math.nan], "0.3", None, True, [[0.1], [0.2, 0.3]]])
def test_inflation_fraction_rejects_bad_times(bad):
    with pytest.raises(ParameterError, match=r"^s: must be a finite number or array of numbers \[s\]"):
        inflation_fraction(bad, 0.9)


# --- the canopy objects -----------------------------------------------------------------


def test_round_canopy_drag_is_its_nominal_disc():
    from paratrooper.physics.canopy import RoundCanopy
    from paratrooper.physics.drag import DragArea

    canopy = RoundCanopy(7.0, 0.56)
    assert isinstance(canopy.drag, DragArea)
    assert canopy.drag.area == pytest.approx(0.56 * math.pi * 49 / 4, rel=1e-15)
    # c = ½·ρ·C_D·S at the ICAO sea-level density, by hand: 0.5 × 1.225 × 21.5513 = 13.2002
    assert canopy.drag.coefficient(1.225) == pytest.approx(13.2002, abs=5e-5)
    assert canopy.drag.terms == (0.0, pytest.approx(0.5 * 0.56 * math.pi * 49 / 4, rel=1e-15))


def test_round_canopy_fill_time_given_or_knackes():
    from paratrooper.physics.canopy import RoundCanopy

    assert RoundCanopy(7.0, 0.56, fill_time=2.5).fill(60.0) == 2.5
    # Knacke: t_f = n·D0/v with n = 8 for a solid flat circular canopy, by hand 8 × 7 / 50
    assert RoundCanopy(7.0, 0.56, fill_time="auto").fill(50.0) == pytest.approx(1.12, rel=1e-15)


def test_lumped_canopy_is_the_reports():
    from paratrooper.physics.canopy import LumpedCanopy
    from paratrooper.physics.drag import LumpedDrag

    canopy = LumpedCanopy()
    assert canopy.drag == LumpedDrag(10.0)
    assert canopy.drag.coefficient(0.5) == 10.0  # the density is already in c
    assert canopy.fill(40.0) == 0.0


def test_inflation_is_pflanzs_law():
    from paratrooper.physics.canopy import LumpedCanopy

    assert LumpedCanopy(fill_time=2.0).inflation(0.5, 2.0) == pytest.approx(0.0625, rel=1e-15)  # (0.5/2)²


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda c: c.RoundCanopy(-7.0, 0.56), r"^canopy_diameter: must be a finite number >= 0.1 and <= 100 \[m\]"),
        (lambda c: c.RoundCanopy(7.0, math.nan), r"^canopy_cd: must be a finite number >= 0.05 and <= 3 \[-\]"),
        # a round canopy takes 'auto' too, which the message left out
        (
            lambda c: c.RoundCanopy(7.0, 0.56, fill_time=-1.0),
            r"^fill_time: must be 'auto' or a finite number >= 0.1 and <= 60 \[s\] or exactly 0",
        ),
        (
            lambda c: c.RoundCanopy(7.0, 0.56, fill_time=61.0),
            r"^fill_time: must be 'auto' or a finite number >= 0.1 and <= 60 \[s\] or exactly 0",
        ),
        (lambda c: c.RoundCanopy(7.0, 0.56, fill_time="fast"), r"^fill_time: must be 'auto' or a finite number >= 0"),
        (lambda c: c.LumpedCanopy(10.0, -1.0), r"^fill_time: must be a finite number >= 0.1 and <= 60 \[s\] or"),
        (lambda c: c.LumpedCanopy(0.0), r"^drag_open: must be a finite number >= 0.001 and <= 10000 \[kg/m\]"),
        (lambda c: c.LumpedCanopy(10.0, "auto"), r"^fill_time: 'auto' needs the canopy size"),
    ],
)
def test_canopy_objects_name_the_parameter(make, match):
    from paratrooper.physics import canopy

    with pytest.raises(ParameterError, match=match):
        make(canopy)


def test_a_canopy_is_abstract():
    from paratrooper.physics.canopy import Canopy

    with pytest.raises(TypeError, match="abstract"):  # not some other TypeError of the call
        Canopy()
