"""Exit to touchdown: triggers, landing, canopy physics, density, inflation, drag laws."""

import dataclasses
import math

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, jump_closed_form, simulate
from paratrooper.physics.closed_form import State, fall_time, state_at

from .reference import reference_jump

# The whole-jump contract: touchdown within 0.01 s and 1 cm, deploy crossing within 0.01 s.
T_TOL, X_TOL = 0.01, 0.01
TO_GROUND = dataclasses.replace(REPORT_JUMP, duration=math.inf, name="to ground")
CANOPY = dict(drag_open=None, canopy_diameter=7.0, canopy_cd=0.56)


def exact_landing(jump, deploy_t):
    # the pull at the crossing time alone: a pull altitude the jump has stays beside a pull time given
    d = jump_closed_form(
        dataclasses.replace(jump, deploy_time=deploy_t, deploy_altitude=None, aad_altitude=None), [deploy_t]
    )
    start = State(t=deploy_t, x=d["x"][0], y=d["y"][0], vx=d["vx"][0], vy=d["vy"][0])
    c = jump.drag_coefficient("open")
    t = deploy_t + fall_time(start.y - jump.ground_elevation, start, c, jump.jumper.mass, jump.gravity)
    return t, state_at(t, start, c, jump.jumper.mass, jump.gravity)


def test_touchdown_matches_closed_form():
    r = simulate(TO_GROUND)
    t, s = exact_landing(TO_GROUND, 60.0)
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(s.x, abs=X_TOL)
    assert r.landing.vy == pytest.approx(s.vy, abs=1e-3)
    assert r.t[-1] == r.landing.t
    assert r.y[-1] == 0.0
    assert r.final.t == r.landing.t


def test_report_preset_keeps_its_90_s():
    r = simulate(REPORT_JUMP)
    assert r.landing is None
    assert r.final.t == 90.0


def test_altitude_trigger_crossing_time_and_landing():
    jump = dataclasses.replace(TO_GROUND, deploy_time=None, deploy_altitude=1500.0, ground_elevation=200.0)
    r = simulate(jump)
    exit_state = State(t=0.0, x=0.0, y=5000.0, vx=50.0, vy=0.0)
    td = fall_time(3500.0, exit_state, 0.2, 80.0, 9.81)
    assert r.deploy.trigger == "altitude"
    assert r.deploy.t == pytest.approx(td, abs=T_TOL)
    assert r.deploy.y == 1500.0
    t, s = exact_landing(jump, td)
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(s.x, abs=X_TOL)


def test_aad_fires_when_the_jumper_does_not_pull():
    jump = dataclasses.replace(TO_GROUND, deploy_time=80.0, aad_altitude=750.0)
    r = simulate(jump)
    assert r.deploy.trigger == "aad"
    assert r.deploy.y == 750.0
    t_aad = fall_time(4250.0, State(t=0.0, x=0.0, y=5000.0, vx=50.0, vy=0.0), 0.2, 80.0, 9.81)
    assert r.deploy.t == pytest.approx(t_aad, abs=T_TOL)
    assert r.landing is not None


def test_pull_before_aad():
    r = simulate(dataclasses.replace(TO_GROUND, deploy_time=None, deploy_altitude=1500.0, aad_altitude=750.0))
    assert r.deploy.trigger == "altitude"


def test_no_deploy_lands_in_free_fall():
    r = simulate(dataclasses.replace(TO_GROUND, deploy_time=200.0, duration=math.inf))
    assert r.deploy is None
    assert r.opening is None
    t = fall_time(5000.0, State(t=0.0, x=0.0, y=5000.0, vx=50.0, vy=0.0), 0.2, 80.0, 9.81)
    assert r.landing.t == pytest.approx(t, abs=T_TOL)


def test_instant_opening_is_the_fifty_g_step():
    r = simulate(REPORT_JUMP)
    # the peak is the report-law drag at the deploy instant, c_open·(vx², vy²), over m·g
    expected = 10.0 * math.hypot(r.deploy.vx**2, r.deploy.vy**2)
    assert r.opening.peak_force == pytest.approx(expected, rel=1e-6)
    assert r.opening.peak_drag_g == pytest.approx(expected / (80 * 9.81), rel=1e-6)
    assert r.opening.peak_drag_g == pytest.approx(50.0, abs=0.5)  # the report's 50 g, to half its last digit
    assert r.opening.t_peak == 60.0


def test_canopy_from_physics_equals_lumped_drag():
    rho = 1.1256
    # without its added mass: the lumped canopy has no size, hence none
    physical = dataclasses.replace(TO_GROUND, **CANOPY, air_density=rho, added_mass=0.0)
    c = 0.5 * rho * 0.56 * math.pi * 7.0**2 / 4
    lumped = dataclasses.replace(TO_GROUND, drag_open=c)
    a, b = simulate(physical), simulate(lumped)
    assert a.landing.t == pytest.approx(b.landing.t, abs=1e-6)
    t, s = exact_landing(lumped, 60.0)
    assert a.landing.t == pytest.approx(t, abs=T_TOL)
    assert a.landing.x == pytest.approx(s.x, abs=X_TOL)


@pytest.mark.parametrize(
    "changes",
    [
        dict(drag_law="vector"),
        pytest.param(
            dict(drag_law="vector", **CANOPY, atmosphere="isa", freefall_drag_area=0.5, drag_freefall=None),
            marks=pytest.mark.slow,
        ),
        dict(**CANOPY, fill_time="auto", deploy_time=None, deploy_altitude=1500.0),
        pytest.param(
            dict(
                drag_law="vector",
                **CANOPY,
                atmosphere="isa",
                fill_time="auto",
                deploy_time=None,
                deploy_altitude=1500.0,
            ),
            marks=pytest.mark.slow,
        ),
    ],
    ids=["vector", "vector-isa-areas", "inflation", "whole-jump"],
)
def test_against_scipy(changes):
    jump = dataclasses.replace(TO_GROUND, **changes)
    r = simulate(jump)
    ref = reference_jump(jump)
    assert r.deploy.t == pytest.approx(ref["deploy"][0], abs=T_TOL)
    # fill times agree as the deploy speeds do: 1 mm/s in about 50 m/s
    assert r.opening.fill_time == pytest.approx(ref["fill_time"], rel=1e-4)
    t, s = ref["landing"]
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(s[0], abs=X_TOL)
    assert r.landing.vy == pytest.approx(s[4], abs=1e-3)
    # peak drag force to 0.5 %: the package takes it on its solve grid
    assert r.opening.peak_force == pytest.approx(ref["peak_force"], rel=5e-3)


def test_realistic_fill_brings_the_peak_down():
    jump = dataclasses.replace(
        TO_GROUND, **CANOPY, atmosphere="isa", fill_time="auto", deploy_time=None, deploy_altitude=1500.0
    )
    r = simulate(jump)
    assert r.opening.fill_time == pytest.approx(8 * 7.0 / r.deploy.v)
    assert r.opening.t_peak > r.deploy.t
    assert r.opening.t_peak < r.deploy.t + r.opening.fill_time + 0.5
    assert r.opening.peak_drag_g > 3.0
    assert r.opening.peak_drag_g < 15.0


# --- rows at the ends of the phases -------------------------------------------------------


def inflating_drag(t, deploy, fill):
    """The report jump's lumped drag during a fill, Pflanz's (t/t_f)² written out [kg/m]."""
    return 0.2 + (10.0 - 0.2) * min((t - deploy) / fill, 1.0) ** 2


def assert_component_drag(r, i, c):
    """Row `i` of `r` carries the component-law drag of coefficient `c`, axis by axis.

    GEKKO returns its solution to 11 significant figures, so a row from a solve
    agrees with the law to about 1e-8; a row at an event is computed here exactly.
    """
    weight = r.jump.jumper.mass * r.jump.gravity
    assert r.Fx[i] == pytest.approx(-c * r.vx[i] * abs(r.vx[i]), rel=1e-7)
    assert r.Fy[i] + weight == pytest.approx(-c * r.vy[i] * abs(r.vy[i]), rel=1e-7)


def test_a_run_that_ends_during_inflation_ends_with_the_inflating_drag(tmp_path):
    # fill 2 s from the deploy at 60 s, and the run ends at 60.5 s: the canopy has
    # (0.5/2)² of its drag area, c = 0.81 kg/m (2.7 kN of drag), not the open 10 kg/m (34 kN)
    jump = dataclasses.replace(REPORT_JUMP, fill_time=2.0, duration=60.5)
    r = simulate(jump)
    assert r.t[-1] == 60.5
    assert_component_drag(r, -1, inflating_drag(60.5, 60.0, 2.0))
    r.to_csv(tmp_path / "r.csv")
    last = (tmp_path / "r.csv").read_text().splitlines()[-1].split(",")
    assert float(last[0]) == 60.5
    assert float(last[9]) == pytest.approx(r.Fy[-1], rel=1e-9)


def test_a_landing_during_inflation_ends_with_the_inflating_drag():
    # a pull at 40 m falling at 62 m/s: the ground comes 0.65 s into a 2-s fill
    jump = dataclasses.replace(TO_GROUND, deploy_time=None, deploy_altitude=40.0, fill_time=2.0)
    r = simulate(jump)
    assert r.landing.t < r.deploy.t + 2.0
    assert r.t[-1] == r.landing.t
    assert_component_drag(r, -1, inflating_drag(r.landing.t, r.deploy.t, 2.0))
    t, s = reference_jump(jump)["landing"]
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.vy == pytest.approx(s[4], abs=1e-3)


def test_each_phase_ends_with_its_own_drag():
    jump = dataclasses.replace(REPORT_JUMP, fill_time=2.0, duration=63.0)
    r = simulate(jump)
    rows = {t: i for i, t in enumerate(r.t)}
    assert_component_drag(r, rows[60.0], 0.2)  # the free fall's end: the deploy instant
    assert_component_drag(r, rows[61.0], inflating_drag(61.0, 60.0, 2.0))
    assert_component_drag(r, rows[62.0], 10.0)  # the inflation's end: fully open
    assert_component_drag(r, rows[63.0], 10.0)
    np.testing.assert_array_less(0.0, np.diff(r.t))


def test_a_deploy_at_the_exit_is_a_phase_of_no_length():
    # a static line: the canopy deploys as the jumper leaves; free fall has no length to solve
    jump = dataclasses.replace(REPORT_JUMP, deploy_time=0.0, duration=10.0)
    r = simulate(jump)
    assert r.deploy.t == 0.0
    assert r.deploy.trigger == "time"
    assert r.solver.solves == 1  # the open canopy only
    assert_component_drag(r, 0, 0.2)  # the exit row is the free fall's end
    exact = jump_closed_form(jump, r.t)
    for key in ("x", "y"):
        np.testing.assert_allclose(getattr(r, key), exact[key], rtol=0, atol=1e-3, err_msg=key)
    for key in ("vx", "vy"):
        np.testing.assert_allclose(getattr(r, key), exact[key], rtol=0, atol=1e-3, err_msg=key)


def test_a_landing_during_the_fill_is_an_impact_as_one_before_the_deploy():
    # the pull at 40 m above: the ground comes 0.65 s into the 2-s fill, at about the free fall's speed
    jump = dataclasses.replace(TO_GROUND, deploy_time=None, deploy_altitude=40.0, fill_time=2.0)
    r = simulate(jump)
    assert r.impact is not None
    assert f"at the ground at {r.landing.speed:.1f} m/s before the canopy opened" in r.impact
    done = (r.landing.t - r.deploy.t) / 2.0
    assert f"({done:.0%} of its 2.00-s fill)" in r.impact
    # a pull high enough to fill: a landing under the canopy
    assert simulate(dataclasses.replace(jump, deploy_altitude=300.0)).impact is None
