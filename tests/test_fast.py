"""The ``fast`` fidelity: the landing of ``accurate`` on far fewer grid points.

``fast`` promises landings within 1 mm of ``accurate`` (the README;
measured at most 3.1e-4 m over these jumps, the error being that of the
refined grid after the events). Each case also checks the answer against the
independent scipy integrator to the issue's 1 cm, and random report-model jumps
against the closed form to 1 mm.
"""

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from paratrooper import REPORT_JUMP, Jump, Numerics, simulate
from paratrooper.gekko.settings import ACCURATE, FAST
from paratrooper.gekko.simulation import air_frame, warm_starts
from paratrooper.gekko.warm import WarmStarts
from paratrooper.physics.wind import WindTable
from paratrooper.scenario.file import load_jump

from .reference import reference_jump
from .test_simulation import JUMP_FIELDS
from .test_whole_jump import exact_landing
from .test_wind import TABLE, VECTOR, WHOLE

#: The fast fidelity's documented agreement with accurate [m] and [s].
FAST_X_TOL, FAST_T_TOL = 1e-3, 1e-3
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
#: The dispersion issue's contract against the independent integrator [m].
X_TOL = 0.01

CASES = {
    "report-component": dataclasses.replace(REPORT_JUMP, duration=math.inf),
    "report-vector-wind": dataclasses.replace(VECTOR, wind_x=2.0, wind_z=1.0, deploy_time=61.3),
    "whole-isa": WHOLE,
    "whole-uniform": dataclasses.replace(WHOLE, wind_x=3.0, wind_z=-4.0, atmosphere="constant"),
    # a table of a few rows: long elements with a grid point at each row; a profile keeps accurate's elements
    "whole-table-isa": dataclasses.replace(WHOLE, wind_table=TABLE),
    "whole-log": dataclasses.replace(
        WHOLE, wind_x=-3.0, wind_z=5.0, wind_profile="log", ground_elevation=250.0, atmosphere="constant"
    ),
}


def fast(jump):
    return dataclasses.replace(jump, numerics=Numerics("fast"))


#: Cases over 3 s (the ISA's spline in scipy, or winds that keep accurate's 1-s elements).
SLOW_CASES = ("whole-isa", "whole-table-isa", "whole-log")


#: Cases where accurate is not the closer answer: its 1-s elements span the table's bends
#: (2.9e-3 m from scipy before its sharp bends were fitted, 1.2e-4 m now: docs/wind_tables.md), where fast has a
#: grid point at each (2.9e-4 m).
#: There fast's landing point is held to its 1-mm bar against scipy instead.
SCIPY_ONLY = ("whole-table-isa",)


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_CASES else n for n in CASES])
def test_fast_lands_where_accurate_does(name):
    jump = CASES[name]
    a, f = simulate(jump), simulate(fast(jump))
    t, s = reference_jump(jump)["landing"]
    assert f.landing.t == pytest.approx(a.landing.t, abs=FAST_T_TOL)
    if name in SCIPY_ONLY:
        assert math.hypot(f.landing.x - s[0], f.landing.z - s[2]) < FAST_X_TOL
    else:
        assert math.hypot(f.landing.x - a.landing.x, f.landing.z - a.landing.z) < FAST_X_TOL
    assert f.landing.speed == pytest.approx(a.landing.speed, abs=1e-3)
    assert f.deploy.t == pytest.approx(a.deploy.t, abs=FAST_T_TOL)
    assert f.deploy.trigger == a.deploy.trigger
    assert f.opening.peak_drag_g == pytest.approx(a.opening.peak_drag_g, rel=1e-3)
    assert f.landing.t == pytest.approx(t, abs=X_TOL)
    assert math.hypot(f.landing.x - s[0], f.landing.z - s[2]) < X_TOL
    assert f.solver.grid_points <= a.solver.grid_points


@pytest.mark.slow
def test_fast_uses_long_elements_in_a_uniform_wind_and_under_a_short_table():
    uniform = simulate(fast(CASES["report-vector-wind"]))
    accurate = simulate(CASES["report-vector-wind"])
    # a 226-s jump on 1-s elements has over 226 grid points; fast needs a third of them
    assert accurate.solver.grid_points > 226
    assert uniform.solver.grid_points < 226 / 3
    assert np.max(np.diff(uniform.t)) > 10.0
    # under a table of a few rows: long elements too, and a grid point where the path crosses each row
    table = simulate(fast(CASES["whole-table-isa"]))
    assert np.max(np.diff(table.t)) > 10.0
    assert table.solver.solves == 2  # free fall and descent; the fill between them is integrated
    for row in (300.0, 1000.0, 2000.0):
        assert np.min(np.abs(table.y - row)) < 1e-2, row
    # a boundary-layer profile bends everywhere: accurate's 1-s elements
    log = simulate(fast(CASES["whole-log"]))
    assert np.max(np.diff(log.t)) <= 1.0 + 1e-9


def test_fast_still_outputs_every_event():
    r = simulate(fast(CASES["whole-isa"]))
    for event in (r.deploy, r.final):
        i = int(np.argmin(np.abs(r.t - event.t)))
        assert r.t[i] == pytest.approx(event.t, abs=1e-9)
        assert r.y[i] == pytest.approx(event.y, abs=1e-9)
    assert r.t[0] == 0.0
    assert r.y[-1] == pytest.approx(r.jump.ground_elevation, abs=1e-9)
    np.testing.assert_array_less(0.0, np.diff(r.t))


def test_fast_ignores_the_output_step():
    # Numerics("fast", output_step=0.1) is refused as changing nothing (tests/test_parameters.py); fast's
    # settings given to a jump of another fidelity still sample on their grid alone
    jump = CASES["report-component"]
    a = simulate(fast(jump))
    b = simulate(dataclasses.replace(jump, numerics=Numerics(output_step=0.1)), FAST)
    np.testing.assert_array_equal(a.t, b.t)


def test_a_steady_touchdown_is_not_re_solved():
    # Under the canopy in a uniform wind the motion is steady at the ground, so the
    # crossing's re-solve is skipped; forcing it must give the same touchdown. With
    # fixed-time pieces: a free end time ends the descent on the ground, with no crossing.
    pieces = dataclasses.replace(FAST, free_end=False)
    always = dataclasses.replace(pieces, steady_tol=-1.0)  # re-solve every crossing
    jump = fast(CASES["report-vector-wind"])
    skipped = simulate(jump, pieces)
    forced = simulate(jump, always)
    assert forced.solver.solves == skipped.solver.solves + 1
    a, b = skipped.landing, forced.landing
    assert a.t == pytest.approx(b.t, abs=1e-6)
    assert math.hypot(a.x - b.x, a.z - b.z) < 1e-6
    for v in ("vx", "vy", "vz"):
        assert getattr(a, v) == pytest.approx(getattr(b, v), abs=1e-6), v
    # the component law's along-track speed decays as 1/t and is never steady: re-solved
    component = fast(CASES["report-component"])
    assert simulate(component, always).solver.solves == simulate(component, pieces).solver.solves


#: Random jumps to the ground, pulled early enough (by 20 s) to pull above it.
TO_GROUND_FIELDS = {**JUMP_FIELDS, "deploy_time": st.floats(3.0, 20.0), "duration": st.just(math.inf)}
landing_jumps = st.builds(Jump, **TO_GROUND_FIELDS, numerics=st.just(Numerics("fast")))


@pytest.mark.slow
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(jump=landing_jumps)
def test_fast_landings_match_the_closed_form_for_many_jumps(jump):
    r = simulate(jump)
    t, s = exact_landing(jump, jump.flat["deploy_time"])
    assert r.landing.t == pytest.approx(t, abs=FAST_T_TOL)
    assert r.landing.x == pytest.approx(s.x, abs=FAST_X_TOL)
    assert math.hypot(r.landing.vx - s.vx, r.landing.vy - s.vy) < 1e-3


windy_jumps = st.builds(
    Jump,
    **TO_GROUND_FIELDS,
    drag_law=st.just("vector"),
    wind_x=st.floats(-8.0, 8.0),
    wind_z=st.floats(-8.0, 8.0),
)


@pytest.mark.slow
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(jump=windy_jumps)
def test_fast_lands_where_accurate_does_for_many_windy_jumps(jump):
    # the vector law's open phase grows its elements faster (OPEN_GROWTH): still within 1 mm
    a, f = simulate(jump).landing, simulate(fast(jump)).landing
    assert f.t == pytest.approx(a.t, abs=FAST_T_TOL)
    assert math.hypot(f.x - a.x, f.z - a.z) < FAST_X_TOL
    assert f.speed == pytest.approx(a.speed, abs=1e-3)


@pytest.mark.slow
def test_a_long_free_fall_in_thin_air_needs_no_failed_solve():
    # from 9000 m to a pull at 800 m, 150 s of free fall: in one piece IPOPT failed
    # and the piece had to be halved; FAST's free-fall pieces of 120 s keep them short
    jump = dataclasses.replace(WHOLE, altitude=9000.0, deploy_altitude=800.0, wind_x=5.0, wind_z=-3.0)
    f = simulate(fast(jump))
    assert f.solver.retries == 0
    assert f.solver.status == "success"
    a = simulate(jump)
    assert math.hypot(f.landing.x - a.landing.x, f.landing.z - a.landing.z) < FAST_X_TOL


# --- the air frame and the warm starts ---------------------------------------------------


def test_the_air_frame_is_used_only_where_it_is_exact():
    windy = fast(dataclasses.replace(WHOLE, wind_x=3.0, wind_z=-4.0))
    relative, (cos, sin, wx, wz) = air_frame(windy, FAST)
    # the calm jump starts at the air-relative speed, turned into its own plane
    assert relative.has_wind is False
    assert relative.exit.speed == pytest.approx(math.hypot(50.0 - 3.0, 4.0))
    assert (cos, sin, wx, wz) == pytest.approx(
        ((50.0 - 3.0) / relative.exit.speed, 4.0 / relative.exit.speed, 3.0, -4.0)
    )
    # accurate solves the ground frame, its check (the component law takes no wind at all)
    assert air_frame(windy, ACCURATE) is None
    # a wind that changes with height, or none
    assert air_frame(dataclasses.replace(windy, wind_x=None, wind_z=None, wind_table=TABLE), FAST) is None
    assert air_frame(dataclasses.replace(windy, wind_x=0.0, wind_z=0.0), FAST) is None


def test_the_air_frame_gives_the_ground_frame_answer():
    jump = fast(dataclasses.replace(WHOLE, wind_x=3.0, wind_z=-4.0, fill_time=0.0))
    air = simulate(jump)
    ground = simulate(jump, dataclasses.replace(FAST, air_frame=False))
    assert air.solver.grid_points == ground.solver.grid_points
    for name in ("deploy", "final"):
        a, g = getattr(air, name), getattr(ground, name)
        assert_allclose([a.t, a.x, a.y, a.z], [g.t, g.x, g.y, g.z], rtol=0, atol=1e-4, err_msg=name)
        assert_allclose([a.vx, a.vy, a.vz, a.v], [g.vx, g.vy, g.vz, g.v], rtol=0, atol=1e-5, err_msg=name)
    assert air.landing.drift == pytest.approx(ground.landing.drift, abs=1e-4)
    assert air.opening.peak_force == pytest.approx(ground.opening.peak_force, rel=1e-6)
    assert air.opening.peak_load_g == pytest.approx(ground.opening.peak_load_g, rel=1e-6)
    # the arrays at the exit: the jumper leaves at the aircraft's speed along the track
    assert_allclose([air.x[0], air.z[0], air.vx[0], air.vz[0]], [0.0, 0.0, 50.0, 0.0], atol=1e-12)
    # and the airspeed is the air frame's speed
    assert air.airspeed[-1] == pytest.approx(ground.airspeed[-1], abs=1e-5)
    assert air.jump == jump


def _applied(warm, jump, settings=FAST):
    """Which solves of `jump` started from `warm`'s guesses."""
    applied = []
    apply = WarmStarts.apply

    def recording(self, m):
        applied.append(apply(self, m))
        return applied[-1]

    WarmStarts.apply = recording
    try:
        simulate(jump, settings, warm=warm)
    finally:
        WarmStarts.apply = apply
    return applied


def test_warm_starts_reach_like_models_only():
    nominal = fast(dataclasses.replace(WHOLE, wind_x=2.0, wind_z=1.0, fill_time=0.0))
    warm = warm_starts(nominal)
    assert len(warm) == 2  # the free fall and the descent
    # another wind, of the other sign across: the same equations on the same grid
    assert _applied(warm, dataclasses.replace(nominal, wind_x=2.5, wind_z=-1.0)) == [True, True]
    # the same jump in the ground frame has two states more: no guess fits it
    assert _applied(warm, nominal, dataclasses.replace(FAST, air_frame=False)) == [False, False]


@pytest.mark.parametrize("pull", [950.0, 1100.0], ids=["a-point-more", "points-fewer-and-more"])
def test_a_warm_start_reaches_a_grid_of_another_size(pull):
    # under the example sounding a pull 50 m lower crosses a row more in the free fall (16 points against the
    # nominal's 15), and one 100 m higher a row fewer there and more under the canopy: the nominal's solution
    # laid onto the sample's grid is its guess, and the sample lands where it does from GEKKO's flat guess
    nominal = fast(load_jump(EXAMPLES / "windy.toml", deploy_altitude=1000.0))
    sample = dataclasses.replace(nominal, deploy_altitude=pull)
    warm = warm_starts(nominal)
    assert simulate(sample).solver.grid_points != simulate(nominal).solver.grid_points
    assert _applied(warm, sample) == [True, True]  # the free fall and the descent
    warmed, cold = simulate(sample, warm=warm), simulate(sample)
    # each phase solved once: a guess whose free values APMonitor misread would fail and fall back to pieces
    assert warmed.solver.solves == 2
    # GEKKO reads the solution back at ten digits: 1e-7 m here
    assert warmed.landing.t == pytest.approx(cold.landing.t, abs=1e-6)
    assert math.hypot(warmed.landing.x - cold.landing.x, warmed.landing.z - cold.landing.z) < 1e-6
    assert warmed.opening.peak_force == pytest.approx(cold.opening.peak_force, rel=1e-9)


# --- a forecast sounding -----------------------------------------------------------------


def sounding_rows(path, heading):
    """The sounding's rows read here with the csv module: altitude [m], and the wind toward +x and +z [m/s].

    A wind of speed w from the true direction θ blows toward θ + 180°; on a track ψ, x along it and z to
    its right (ψ + 90°), its components are w·cos(θ + 180° − ψ) and w·sin(θ + 180° − ψ).
    """
    with open(path, encoding="utf-8") as f:
        rows = list(csv.DictReader(line for line in f if line.strip() and not line.startswith("#")))
    h = [float(r["altitude"]) for r in rows]
    toward = [math.radians(float(r["direction"]) + 180.0 - heading) for r in rows]
    wx = [float(r["speed"]) * math.cos(a) for r, a in zip(rows, toward, strict=True)]
    wz = [float(r["speed"]) * math.sin(a) for r, a in zip(rows, toward, strict=True)]
    return h, wx, wz


@pytest.mark.parametrize(
    ("atmosphere", "scale", "turn"),
    [
        pytest.param("isa", 1.0, 0.0, id="isa"),
        pytest.param("constant", 1.2, -15.0, id="constant-veered"),
    ],
)
def test_a_fast_jump_under_the_example_sounding_lands_where_scipy_says(atmosphere, scale, turn):
    # examples/windy.toml: the whole jump (Knacke fill, pull at 1500 m) under examples/sounding.csv, track 030
    jump = fast(load_jump(EXAMPLES / "windy.toml", atmosphere=atmosphere, wind_scale=scale, wind_turn=turn))
    r = simulate(jump)
    # the reference's wind: the rows read by the test, interpolated (and scaled and veered) by tests/reference.py
    own = dataclasses.replace(jump, wind_table=WindTable(*sounding_rows(EXAMPLES / "sounding.csv", 30.0)))
    ref = reference_jump(own)
    t, s = ref["landing"]
    # fast's own bar (its agreement with accurate), tighter than the 1-cm contract; measured 1.6e-4 m (veered; scripts/fast_grid_checks.py)
    assert r.landing.t == pytest.approx(t, abs=FAST_T_TOL)
    assert math.hypot(r.landing.x - s[0], r.landing.z - s[2]) < FAST_X_TOL
    assert math.hypot(r.landing.vx - s[3], r.landing.vz - s[5]) < 1e-3
    assert r.deploy.t == pytest.approx(ref["deploy"][0], abs=FAST_T_TOL)
    assert r.opening.peak_force == pytest.approx(ref["peak_force"], rel=1e-3)
    # two solves (free fall, descent; the fill integrated), not the 17 of 1-s elements and 30-s pieces
    assert r.solver.solves == 2


# --- the opening's peak, integrated over the fill -------------------------------------------

#: The fast fidelity's documented agreement with accurate in the opening's peak drag (relative) [-].
FAST_PEAK_TOL = 1e-3


def test_the_fast_inflation_is_on_equal_elements_and_its_peak_is_scipys():
    # examples/windy.toml under its sounding, constant air (scipy is quick), the canopy's added mass included
    jump = fast(load_jump(EXAMPLES / "windy.toml", atmosphere="constant"))
    r = simulate(jump)
    own = dataclasses.replace(jump, wind_table=WindTable(*sounding_rows(EXAMPLES / "sounding.csv", 30.0)))
    ref = reference_jump(own)
    # the fill's rows at FAST.peak_elements equal elements: its inner points, one fill time apart
    t, _ = r.drag_trace
    inside = t[(t > r.deploy.t + 1e-9) & (t < r.deploy.t + r.opening.fill_time - 1e-9)]
    expected = r.deploy.t + r.opening.fill_time * np.arange(1, FAST.peak_elements) / FAST.peak_elements
    assert_allclose(inside, expected, rtol=0, atol=1e-9)
    # and no other element: a remainder of rounding once added a 7e-15-s one at the fill's end
    fill = t[(t >= r.deploy.t - 1e-9) & (t <= r.deploy.t + r.opening.fill_time + 1e-9)]
    assert np.diff(fill).min() == pytest.approx(r.opening.fill_time / FAST.peak_elements, rel=1e-9)
    # the peak falls between them, where the grid alone would miss it; the integration finds it
    assert r.opening.peak_force == pytest.approx(ref["peak_force"], rel=FAST_PEAK_TOL)
    assert r.opening.peak_load_g * jump.jumper.mass * jump.gravity == pytest.approx(ref["peak_load"], rel=FAST_PEAK_TOL)
    assert r.opening.t_peak > r.deploy.t
    assert r.opening.t_peak < r.deploy.t + r.opening.fill_time
    t_land, s = ref["landing"]
    assert r.landing.t == pytest.approx(t_land, abs=FAST_T_TOL)
    assert math.hypot(r.landing.x - s[0], r.landing.z - s[2]) < FAST_X_TOL


def test_the_opening_peak_integration_from_scipys_deploy_matches_scipy():
    from paratrooper.gekko.build import InflationDrag
    from paratrooper.gekko.peak import opening_peak
    from paratrooper.physics.state import State

    # the integration alone, from scipy's own deploy state and fill time (Knacke's, its own constant)
    jump = dataclasses.replace(WHOLE, atmosphere="constant", wind_x=3.0, wind_z=-2.0)
    ref = reference_jump(jump)
    td, (x, y, z, vx, vy, vz) = ref["deploy"]
    law = InflationDrag(deploy=float(td), fill=ref["fill_time"])
    start = State(t=float(td), x=x, y=y, z=z, vx=vx, vy=vy, vz=vz)
    peak = opening_peak(jump, law, start, float(td) + ref["fill_time"], FAST.peak_steps)
    # 200 steps: the largest of the steps' ends is within (h/2)²·|F''|/2 of the peak, about 4e-5 of it
    assert peak.force == pytest.approx(ref["peak_force"], rel=1e-4)
    assert peak.load == pytest.approx(ref["peak_load"], rel=1e-4)


# --- the fill integrated in place of its solve ----------------------------------------------


def test_the_fast_fill_is_integrated_and_opens_where_scipy_says():
    # examples/windy.toml under its sounding, constant air: the free fall and the descent solved, the fill between
    # them integrated; the state at its end against the reference's own integration of the fill
    jump = fast(load_jump(EXAMPLES / "windy.toml", atmosphere="constant"))
    r = simulate(jump)
    assert r.solver.solves == 2
    own = dataclasses.replace(jump, wind_table=WindTable(*sounding_rows(EXAMPLES / "sounding.csv", 30.0)))
    t, s = reference_jump(own)["opened"]
    i = int(np.argmin(np.abs(r.t - (r.deploy.t + r.opening.fill_time))))
    assert r.t[i] == pytest.approx(t, abs=FAST_T_TOL)
    # fast's own bar; the fill carries the free fall's error at the deploy (measured 1.3e-4 m, 4e-6 m/s)
    assert math.dist((r.x[i], r.y[i], r.z[i]), s[:3]) < FAST_X_TOL
    assert math.dist((r.vx[i], r.vy[i], r.vz[i]), s[3:]) < 1e-3
    # the solved fill it replaces: the same landing, measured 7.7e-6 m apart (each 1.7e-4 m from scipy's)
    solved = simulate(jump, dataclasses.replace(FAST, integrate_fill=False))
    assert solved.solver.solves == 3
    assert math.hypot(r.landing.x - solved.landing.x, r.landing.z - solved.landing.z) < 1e-4


def test_a_fast_landing_during_the_fill_ends_on_the_ground_with_the_inflating_drag():
    # a pull at 40 m falling at 62 m/s: the ground comes 0.65 s into a 2-s fill, inside the integration
    jump = fast(
        dataclasses.replace(REPORT_JUMP, duration=math.inf, deploy_time=None, deploy_altitude=40.0, fill_time=2.0)
    )
    r = simulate(jump)
    t, s = reference_jump(jump)["landing"]
    assert r.landing.t < r.deploy.t + 2.0
    assert r.t[-1] == r.landing.t
    assert r.y[-1] == pytest.approx(jump.ground_elevation, abs=1e-6)
    assert r.landing.t == pytest.approx(t, abs=FAST_T_TOL)
    assert r.landing.vy == pytest.approx(s[4], abs=1e-3)
    assert r.landing.x == pytest.approx(s[0], abs=FAST_X_TOL)
    # only the free fall is solved
    assert r.solver.solves == 1


def test_a_fast_fill_under_inverse_square_gravity_is_the_solved_fills():
    # the integration weighs the jumper as the model does: at 1500 m the inverse-square law's weight is 5e-4
    # less, which over the fill alone would move the path by millimetres (measured 7.8e-6 m apart)
    jump = fast(
        dataclasses.replace(load_jump(EXAMPLES / "windy.toml", atmosphere="constant"), gravity_model="inverse-square")
    )
    r = simulate(jump)
    solved = simulate(jump, dataclasses.replace(FAST, integrate_fill=False))
    assert math.hypot(r.landing.x - solved.landing.x, r.landing.z - solved.landing.z) < 1e-4
    assert r.landing.t == pytest.approx(solved.landing.t, abs=1e-5)
