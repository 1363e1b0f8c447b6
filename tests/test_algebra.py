"""Sums, differences and products that leave out an exact 0 or 1: the same numbers, shorter models."""

from __future__ import annotations

import glob
import os

import numpy as np
import pytest
from gekko import GEKKO

from paratrooper import simulate
from paratrooper.gekko.session import GekkoSession
from paratrooper.physics.algebra import minus, plus, times
from paratrooper.scenario.file import load_jump

from .test_fast import EXAMPLES


def assert_equal(got, expected):
    assert got == expected or (np.isnan(got) and np.isnan(expected)), (got, expected)


NUMBERS = [-2.5, -0.0, 0.0, 1.0, 3.0e-300, 7.25e12, float("inf")]


@pytest.mark.parametrize("a", NUMBERS)
@pytest.mark.parametrize("b", [0.0, 0, 1.0, 1, -4.5])
def test_numbers_are_what_the_operators_give(a, b):
    # the sign of a zero aside (−0 + 0 is +0, the function keeps −0), bit for bit; inf·0 is NaN both ways
    assert_equal(plus(a, b), a + b)
    assert_equal(plus(b, a), b + a)
    assert_equal(minus(a, b), a - b)
    assert_equal(times(a, b), a * b)
    assert_equal(times(b, a), b * a)


def test_an_array_is_always_a_new_array():
    x = np.array([1.0, -2.0, 3.5])
    for result in (plus(x, 0.0), plus(0.0, x), minus(x, 0.0), times(x, 1.0), times(1.0, x)):
        assert result is not x
        np.testing.assert_array_equal(result, x)


def test_a_gekko_expression_keeps_no_zero_or_one(gekko_tmp):
    m = GEKKO(remote=False)
    try:
        y = m.Var(value=1.0)
        assert minus(y, 0.0) is y
        assert plus(0.0, y) is y
        assert times(y, 1.0) is y
        assert str(minus(y, 300.0)) == str(y - 300.0)  # any other number is kept
        assert str(times(2.0, y)) == str(2.0 * y)
    finally:
        m.cleanup()


def test_the_isa_jumps_models_hold_no_zero_term_and_no_unit_factor(monkeypatch, gekko_tmp):
    # the peer benchmark's jump in the air's frame: its wind is zero, the troposphere's base is 0 m,
    # its drag areas have no constant part and its canopy is open at once
    texts: list[str] = []
    run = GekkoSession._run

    def spied(self):
        run(self)
        (path,) = glob.glob(os.path.join(self.folder, "*.apm"))
        with open(path, encoding="utf-8") as f:
            texts.append(f.read())

    monkeypatch.setattr(GekkoSession, "_run", spied)
    simulate(load_jump(EXAMPLES / "isa.toml", numerics={"fidelity": "fast"}))
    assert len(texts) == 2  # the free fall and the canopy's descent
    for text in texts:
        for noise in ("-0.0)", "(0.0+", "+0.0)", "*(1.0)"):
            assert noise not in text
