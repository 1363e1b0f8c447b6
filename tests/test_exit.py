"""A jump that leaves the aircraft already falling (``exit_descent_rate``), against independent references."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, ParameterError, simulate
from paratrooper.cli.main import main
from paratrooper.physics.closed_form import closed_form
from paratrooper.scenario.jump import Exit

from .reference import reference_jump

#: The accurate fidelity's contract: every output sample within 1 mm and 1 mm/s of the exact answer.
TOL = 1e-3
#: The report's jump, as the closed form's own inputs.
REPORT = {
    "altitude": 5000.0,
    "aircraft_speed": 50.0,
    "mass": 80.0,
    "gravity": 9.81,
    "drag_freefall": 0.2,
    "drag_open": 10.0,
    "deploy_time": 60.0,
}


def test_the_report_jump_falling_at_exit_is_the_closed_form_from_that_speed():
    jump = dataclasses.replace(REPORT_JUMP, exit=Exit(5000.0, 50.0, 30.0))
    r = simulate(jump)
    exact = closed_form(r.t, **REPORT, exit_descent_rate=30.0)
    assert r.vy[0] == -30.0
    assert np.max(np.abs(r.y - exact["y"])) < TOL
    assert np.max(np.abs(r.vy - exact["vy"])) < TOL
    # and it is not the level exit's: the 30 m/s start puts the deploy well below it
    level = closed_form(np.array([60.0]), **REPORT)
    assert level["y"][0] - r.deploy.y > 100.0


def test_a_climbing_exit_rises_then_falls_as_the_closed_form_does():
    # out of a climbing aircraft: the closed form's climb branch is checked against scipy in test_closed_form
    jump = dataclasses.replace(REPORT_JUMP, exit=Exit(5000.0, 50.0, -15.0))
    r = simulate(jump)
    exact = closed_form(r.t, **REPORT, exit_descent_rate=-15.0)
    assert r.vy[0] == 15.0
    assert np.max(np.abs(r.y - exact["y"])) < TOL
    assert np.max(np.abs(r.vy - exact["vy"])) < TOL
    assert np.max(r.y) > 5000.0


@pytest.mark.parametrize("fidelity", [pytest.param("accurate", marks=pytest.mark.slow), "fast"])
def test_a_whole_jump_falling_at_exit_lands_where_scipy_does(fidelity):
    jump = dataclasses.replace(
        REPORT_JUMP,
        name="falling",
        duration=math.inf,
        drag_law="vector",
        deploy_time=None,
        deploy_altitude=1500.0,
        wind_x=3.0,
        wind_z=-2.0,
        exit_descent_rate=45.0,
    )
    _deploys_and_lands_where_scipy_does(jump, fidelity)


def _deploys_and_lands_where_scipy_does(jump, fidelity):
    jump = dataclasses.replace(jump, numerics=dataclasses.replace(jump.numerics, fidelity=fidelity))
    r = simulate(jump)
    ref = reference_jump(jump)
    t, s = ref["landing"]
    # the whole jump's contract against scipy: 0.01 s and 1 cm (docs/validation.md)
    assert r.deploy.t == pytest.approx(ref["deploy"][0], abs=0.01)
    assert r.landing.t == pytest.approx(t, abs=0.01)
    assert r.landing.x == pytest.approx(s[0], abs=0.01)
    assert r.landing.z == pytest.approx(s[2], abs=0.01)


def test_a_descent_rate_beyond_its_range_is_one_line_naming_the_option(capsys):
    assert main(["simulate", "--exit-descent-rate", "300"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("paratrooper: error: --exit-descent-rate: ")
    assert "200" in err
    assert "\n" not in err


def test_the_descent_rate_is_checked_in_the_library_too():
    with pytest.raises(ParameterError, match="exit_descent_rate"):
        Exit(5000.0, 50.0, math.nan)


@pytest.mark.parametrize("below", [1.0, 100.0])
def test_a_climbing_exit_pulls_on_the_way_down_at_fast_fidelity(below):
    # fast fidelity solves a fall to a level with a free end: from a climbing start it went back in time
    # to meet the level below the exit (a pull at -0.02 s, landing 300 m short)
    _deploys_and_lands_where_scipy_does(_climbing(50.0, deploy_altitude=5000.0 - below), "fast")


def _climbing(rate, **trigger):
    """The report's jump out of an aircraft climbing at `rate` [m/s], pulling at `trigger`'s altitude."""
    return dataclasses.replace(
        REPORT_JUMP, name="climbing", duration=math.inf, deploy_time=None, exit_descent_rate=-rate, **trigger
    )


@pytest.mark.parametrize(
    ("fidelity", "trigger"),
    [
        # the trigger's rule is the runner's whatever the grid: the quicker fast grid checks it in the default suite
        pytest.param("accurate", "deploy_altitude", marks=pytest.mark.slow),
        pytest.param("accurate", "aad_altitude", marks=pytest.mark.slow),
        ("fast", "deploy_altitude"),
        ("fast", "aad_altitude"),
    ],
)
def test_a_climbing_exit_at_the_pull_altitude_pulls_when_it_comes_back_down_through_it(trigger, fidelity):
    # the altimeter and the AAD see the pull altitude on the way down, after the apex: not at the exit
    climb = 15.0
    jump = _climbing(climb, **{trigger: 5000.0})
    jump = dataclasses.replace(jump, numerics=dataclasses.replace(jump.numerics, fidelity=fidelity))
    r = simulate(jump)
    # vertical motion alone under the report's per-axis drag: u_t = sqrt(m g / c); up to the apex in
    # (u_t/g)·atan(v0/u_t), rising u_t²/(2g)·ln(1 + v0²/u_t²), and back down that far in (u_t/g)·acosh(exp(g·H/u_t²)): 3.02 s
    u = math.sqrt(REPORT["mass"] * REPORT["gravity"] / REPORT["drag_freefall"])
    g = REPORT["gravity"]
    rise = u * u / (2.0 * g) * math.log(1.0 + (climb / u) ** 2)
    expected = u / g * math.atan(climb / u) + u / g * math.acosh(math.exp(g * rise / (u * u)))
    # the whole jump's contract against an exact answer: 0.01 s (docs/validation.md)
    assert r.deploy.t == pytest.approx(expected, abs=0.01)
    assert r.deploy.y == pytest.approx(5000.0, abs=0.01)
    assert r.deploy.vy < 0.0
