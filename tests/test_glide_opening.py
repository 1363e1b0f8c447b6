"""A gliding canopy that inflates: the whole jump and its opening load against scipy, and the fill time's checks.

The reference (:func:`tests.reference.glide_jump`) writes the inflation out
again from its own inputs: the canopy's published numbers, its fill time
and Pflanz's exponent 2, the drag coefficient growing from the free fall's
to the canopy's and the lift from 0 to the canopy's, the heading held
until full inflation, where the programme's clock starts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.gekko.simulation import simulate
from paratrooper.physics.glide import MC6, RAM_AIR
from paratrooper.scenario.jump import Jump

from .reference import glide_jump

PROGRAMME = ((0.0, 0.0), (4.0, 120.0), (40.0, 120.0), (42.5, -60.0), (80.0, -60.0), (84.0, 0.0))
STATES = ("x", "y", "z", "vx", "vy", "vz")


def _numbers(canopy):
    return canopy.airspeed, canopy.glide_ratio, canopy.reference_density, canopy.reference_mass


def _compare(jump, canopy):
    result = simulate(jump)
    ref = glide_jump(jump, _numbers(canopy), canopy.heading, canopy.fill_time)
    states = np.array([ref["state"](t) for t in result.t]).T
    return result, ref, dict(zip(STATES, states, strict=True))


def test_presets_fill_in_their_documented_time():
    # an assumption, not a cited number (physics/glide.py, docs/guidance.md)
    assert MC6.fill_time == 3.0
    assert RAM_AIR.fill_time == 3.0


def test_inflating_mc6_jump_agrees_with_scipy():
    canopy = MC6.with_(heading_programme=PROGRAMME)
    jump = Jump(
        canopy=canopy, altitude=900.0, deploy_time=8.0, duration=math.inf, drag_law="vector", wind_x=3.0, wind_z=-1.0
    )
    result, ref, states = _compare(jump, canopy)
    # measured: 2.5e-4 m and 6.0e-5 m/s along the whole jump, the landing 3.1e-5 s and 3.8e-4 m from scipy's
    for name in ("x", "y", "z"):
        assert_allclose(getattr(result, name), states[name], atol=5e-4, err_msg=name)
    for name in ("vx", "vy", "vz"):
        assert_allclose(getattr(result, name), states[name], atol=2e-4, err_msg=name)
    assert result.landing is not None
    assert_allclose(result.landing.t, ref["landing"][0], atol=1e-4)
    assert_allclose(result.landing.x, ref["landing"][1], atol=1e-3)
    assert_allclose(result.landing.z, ref["landing"][2], atol=1e-3)
    # the runner takes the peak at its grid points, 0.075 s apart while the canopy fills (measured 6.0e-4 below)
    assert_allclose(result.opening.peak_force, ref["peak_force"], rtol=2e-3)
    assert_allclose(result.opening.t_peak, ref["t_peak"], atol=0.075)
    assert result.opening.fill_time == 3.0


@pytest.mark.slow
def test_inflating_ram_air_jump_agrees_with_scipy():
    canopy = RAM_AIR.with_(heading_programme=((0.0, 30.0), (20.0, 30.0), (24.0, 210.0)))
    jump = Jump(
        canopy=canopy, altitude=1200.0, deploy_time=10.0, duration=math.inf, drag_law="vector", wind_x=-2.0, wind_z=1.5
    )
    result, ref, states = _compare(jump, canopy)
    # measured: 3.9e-4 m and 4.3e-4 m/s along the whole jump, the landing 5.5e-5 s and 6.2e-4 m from scipy's
    for name in ("x", "y", "z"):
        assert_allclose(getattr(result, name), states[name], atol=1e-3, err_msg=name)
    for name in ("vx", "vy", "vz"):
        assert_allclose(getattr(result, name), states[name], atol=1e-3, err_msg=name)
    assert result.landing is not None
    assert_allclose(result.landing.t, ref["landing"][0], atol=2e-4)
    assert_allclose(result.landing.x, ref["landing"][1], atol=2e-3)
    assert_allclose(result.landing.z, ref["landing"][2], atol=2e-3)
    assert_allclose(result.opening.peak_force, ref["peak_force"], rtol=2e-3)  # measured 5.1e-5
    assert_allclose(result.opening.t_peak, ref["t_peak"], atol=0.075)


def test_the_default_jump_opens_in_a_few_g_not_seventy():
    # the whole jump of `paratrooper simulate --canopy mc6`: a 60-s free fall, a deploy at 62.6 m/s
    jump = Jump(canopy=MC6, drag_law="vector")
    result, ref, states = _compare(jump, MC6)
    assert_allclose(result.opening.peak_force, ref["peak_force"], rtol=3e-3)  # measured 1.3e-3 below
    for name in ("x", "y", "vx", "vy"):
        assert_allclose(getattr(result, name), states[name], atol=1e-4, err_msg=name)  # measured 4.0e-5
    # scipy's peak, in g: 6.97 g for the 80-kg jumper, against 136.7 g for the instant opening
    assert ref["peak_force"] / (jump.jumper.mass * jump.gravity) < 8.0


def test_heading_programme_starts_at_full_inflation():
    # a constant heading of 90 degrees: no turn, while the canopy fills or after
    canopy = RAM_AIR.with_(heading_programme=((0.0, 90.0), (4.0, 90.0)), fill_time=2.0)
    jump = Jump(canopy=canopy, altitude=800.0, deploy_time=5.0, duration=math.inf, drag_law="vector")
    result = simulate(jump)
    # the lift pulls toward +z only, along the heading held from the deploy: x keeps the free fall's drift
    late = result.t > result.deploy.t + 2.0 + 30.0
    assert_allclose(result.vx[late], 0.0, atol=1e-5)
    assert late.sum() > 10  # else the flight after the fill is not checked
    np.testing.assert_array_less(0.9 * RAM_AIR.airspeed, result.vz[late])


@pytest.mark.parametrize("fill", [-1.0, math.nan, math.inf, 1e9, 0.05, "auto", True])
def test_bad_fill_times_are_refused(fill):
    with pytest.raises(ParameterError) as info:
        MC6.with_(fill_time=fill)
    assert info.value.parameter == "fill_time"
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("fill", ["-1", "nan", "inf", "1e9"])
def test_bad_fill_times_on_the_command_line_exit_2_in_one_line(fill, capsys):
    from paratrooper.cli import main

    # a word that is no finite number is the parser's refusal, a number out of range the run's: both status 2
    assert main(["simulate", "--canopy", "ram-air", f"--fill-time={fill}"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1
    assert "--fill-time" in captured.err


def test_a_jump_keeps_the_gliding_canopy_s_fill_time():
    assert Jump(glide_canopy="mc6", drag_law="vector").canopy.fill_time == 3.0
    assert Jump(glide_canopy="mc6", drag_law="vector", fill_time=2.0).canopy.fill_time == 2.0
    table = Jump(glide_canopy={"preset": "ram-air", "fill_time": 0.0}, drag_law="vector")
    assert table.canopy.fill_time == 0.0
    changed = Jump(glide_canopy="mc6", drag_law="vector", fill_time=1.5)
    assert Jump.from_dict(changed.to_dict()) == changed


def test_command_line_fill_time_replaces_the_preset_s(capsys):
    from paratrooper.cli import main

    assert main(["simulate", "--canopy", "mc6", "--fill-time", "0", "--duration", "61"]) == 0
    assert "opening: fill time 0.000 s" in capsys.readouterr().out


def test_a_turn_long_after_the_opening_is_not_its_peak(tmp_path):
    # hard turns 60 s after full inflation (3.45 g) were reported as the opening's peak (2.60 g)
    import dataclasses

    from paratrooper import Jump, Numerics, simulate
    from paratrooper.physics.glide import SPORT

    calm = Jump(
        canopy=dataclasses.replace(SPORT, fill_time=12.0, max_turn_rate=126.0),
        deploy_time=None,
        deploy_altitude=1000.0,
        altitude=5000.0,
        drag_law="vector",
        duration=float("inf"),
        numerics=Numerics("fast"),
    )
    turning = calm.with_(
        canopy=calm.canopy.with_(heading_programme=((0, 0), (60, 0), (61, 125), (62, 0), (63, 125), (64, 0)))
    )
    plain, turned = simulate(calm).opening, simulate(turning).opening
    assert turned.t_peak == pytest.approx(plain.t_peak, abs=1e-6)
    assert turned.peak_force == pytest.approx(plain.peak_force, rel=1e-6)


@pytest.mark.parametrize(
    ("preset", "fill"),
    [
        ("sport", 0.5),
        pytest.param("ram-air", 0.5, marks=pytest.mark.slow),
        pytest.param("mc6", 1.0, marks=pytest.mark.slow),
    ],
)
def test_a_fast_fill_at_accurate_is_recovered_and_agrees_with_scipy(preset, fill):
    # measured before: "the solver found no solution (it did not converge), in the inflation" for every
    # piece of a 0.5 to 1 s fill at accurate's 1e-10; at 1e-8, 2.1e-4 m from scipy at the landing at most
    from paratrooper.physics.glide import PRESETS

    canopy = PRESETS[preset].with_(fill_time=fill)
    jump = Jump(canopy=canopy, altitude=5000.0, deploy_time=60.0, duration=math.inf, drag_law="vector")
    result, ref, states = _compare(jump, canopy)
    assert result.solver.status == "recovered"
    for name in ("x", "y", "z"):
        assert_allclose(getattr(result, name), states[name], atol=1e-3, err_msg=name)
    assert_allclose(result.landing.t, ref["landing"][0], atol=1e-4)
    assert_allclose(result.landing.x, ref["landing"][1], atol=1e-3)
    assert_allclose(result.opening.peak_force, ref["peak_force"], rtol=2e-3)
