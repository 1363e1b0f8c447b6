"""A jump's warnings: what no real parachute would do, said beside the numbers.

Each case is checked against an independent reference: the tests' scipy
integrator for the landing, the closed-form terminal speed for the opening's
airspeed, ambiance's speed of sound for the Mach number.
"""

from __future__ import annotations

import math

import pytest
from ambiance import Atmosphere

from paratrooper import Jump, Numerics, simulate
from paratrooper.physics.atmosphere import equivalent_airspeed
from paratrooper.scenario.results import MAX_OPENING_EAS

from .reference import reference_jump

FAST = Numerics(fidelity="fast")
KNOT = 1852.0 / 3600.0  # [m/s], by definition (the international nautical mile per hour)
#: The report's jump to the ground, pulled by altitude.
BASE = dict(duration=math.inf, deploy_time=None, deploy_altitude=1000.0, fill_time=0.0, ground_elevation=0.0)


def test_equivalent_airspeed_keeps_the_dynamic_pressure():
    # a quarter of the sea-level density: the same dynamic pressure at twice the speed
    assert equivalent_airspeed(100.0, 1.225 / 4) == pytest.approx(50.0, rel=1e-15)
    assert equivalent_airspeed(30.0, 1.225) == pytest.approx(30.0, rel=1e-15)


def test_a_jump_opened_high_enough_has_no_warning(gekko_tmp):
    result = simulate(Jump(**BASE, numerics=FAST))
    assert result.warnings == ()


def test_a_canopy_opened_at_the_ground_is_said_to_land_too_fast(gekko_tmp):
    jump = Jump(**{**BASE, "deploy_altitude": 5.0}, numerics=FAST)
    result = simulate(jump)
    reference = reference_jump(jump)
    down = -reference["landing"][1][4]
    steady = math.sqrt(jump.jumper.mass * jump.gravity / jump.flat["drag_open"])  # m g = c v^2, the report's eq.
    assert down > 1.1 * steady  # the case is one: scipy lands it at several times its descent
    (line,) = result.warnings
    assert line == (
        f"landed at {down:.1f} m/s downward, {down / steady:.1f} times the canopy's steady descent of "
        f"{steady:.1f} m/s: it opened too low to slow the jumper to it"
    )


@pytest.mark.slow
def test_an_opening_beyond_150_knots_equivalent_airspeed_is_said(gekko_tmp):
    # a slick free fall (c = 0.02 kg/m) reaches sqrt(m g / c) = 198 m/s
    jump = Jump(**{**BASE, "drag_freefall": 0.02, "deploy_altitude": 300.0}, numerics=FAST)
    result = simulate(jump)
    deploy = reference_jump(jump)["deploy"][1]
    tas = math.hypot(deploy[3], deploy[4])  # no wind: the airspeed is the ground speed
    assert tas > 0.95 * math.sqrt(80 * 9.8 / 0.02)  # near its terminal speed by then
    eas = tas * math.sqrt(jump.flat["air_density"] / 1.225)  # the jump's own air, ISA's sea level
    assert eas > MAX_OPENING_EAS
    assert result.warnings[0].startswith(f"the canopy opened at {tas:.0f} m/s through the air ({eas / KNOT:.0f} kn ")
    assert result.warnings[0].endswith(
        "beyond the 150 kn a certified personnel parachute is tested to open at (PIA TS-135): check the canopy's own limit"
    )


def test_a_supersonic_opening_is_said(gekko_tmp):
    # high in the standard atmosphere a slick free fall passes the speed of sound; its pull there is
    # slow in equivalent airspeed (thin air), so the Mach number is the only warning
    jump = Jump(
        altitude=38000.0, deploy_altitude=25000.0, atmosphere="isa", drag_law="vector", freefall_drag_area=0.3,
        drag_freefall=None, drag_open=None, canopy_diameter=7.0, canopy_cd=0.56, fill_time="auto",
        deploy_time=None, duration=60.0, aircraft_speed=0.0, numerics=FAST,
    )  # fmt: skip
    result = simulate(jump)
    d = result.deploy
    mach = math.hypot(d.vx, d.vy, d.vz) / float(Atmosphere(d.y).speed_of_sound[0])
    assert mach > 1.0
    assert result.warnings == (
        f"the canopy opened faster than sound (Mach {mach:.2f}), which no personnel parachute is made for",
    )


@pytest.mark.slow
def test_the_warnings_are_in_the_json_and_in_a_plans(gekko_tmp):
    import json

    from paratrooper.io.geo import GeoPoint
    from paratrooper.planning.plan import plan_drop

    jump = Jump(**{**BASE, "drag_freefall": 0.02, "deploy_altitude": 300.0}, numerics=FAST)
    result = simulate(jump)
    assert json.loads(result.to_json())["warnings"] == list(result.warnings)
    plan = plan_drop(jump, GeoPoint(45.0, 7.0), 30.0)
    assert plan.warnings == tuple(f"the nominal jump: {w}" for w in plan.nominal.warnings)
    assert plan.nominal.warnings[0].startswith("the canopy opened at ")


def test_a_canopy_that_sped_up_near_the_ground_is_not_said_to_have_opened_too_low(gekko_tmp):
    # an MC-6 opened some 160 m up, flying into a 6-m/s wind that falls to calm over the last 15 m: measured
    # before (under a log profile), "it opened too low to slow the jumper to it" after half a minute at its
    # steady descent
    import numpy as np

    from paratrooper.physics.glide import MC6
    from paratrooper.physics.wind import WindTable

    from .reference import glide_jump

    shear = WindTable(altitude=np.array([0.0, 15.0, 1000.0]), wind_x=np.array([0.0, -6.0, -6.0]), wind_z=np.zeros(3))
    jump = Jump(
        canopy=MC6, altitude=200.0, deploy_time=3.0, duration=math.inf, drag_law="vector", wind_table=shear,
        numerics=FAST,
    )  # fmt: skip
    reference = glide_jump(jump, (MC6.airspeed, MC6.glide_ratio, MC6.reference_density, MC6.reference_mass),
                           [[0.0, 0.0]], MC6.fill_time, samples=2)  # fmt: skip
    # the published trim sink, airspeed over glide ratio, at the jump's weight (m_ref weighs m_ref*g0) and air
    weight = jump.jumper.mass * jump.gravity / (MC6.reference_mass * 9.80665)
    steady = MC6.airspeed / MC6.glide_ratio * math.sqrt(weight * MC6.reference_density / jump.flat["air_density"])
    landed = reference["landing"][0]
    down = -reference["landing"][4]
    assert down > 1.1 * steady  # the case is one: scipy lands it faster than its steady descent
    assert -reference["state"](landed - 20.0)[4] < 1.1 * steady  # and had it slowed to it 20 s before
    (line,) = simulate(jump).warnings
    assert line == (
        f"landed at {down:.1f} m/s downward, {down / steady:.1f} times the canopy's steady descent of "
        f"{steady:.1f} m/s: it had slowed to it, and sped up on the way down (a wind changing with height, near "
        "the ground)"
    )


def test_an_opening_out_of_a_level_aircraft_at_the_ground_opened_too_low(gekko_tmp):
    # a T-10 deployed at once from 10 m, no wind: the sink grows from the aircraft's 0 to about 8 m/s while the
    # canopy fills, and falls to 6.4 m/s at the ground, never to its steady descent (5.1 m/s). Measured before:
    # "it had slowed to it", the deploy's own sample (0 m/s down) taken for the canopy's slowing
    from paratrooper.physics.presets import T10, canopy_descent

    jump = Jump(altitude=10.0, deploy_time=0.0, canopy=T10, duration=math.inf, numerics=FAST)
    result = simulate(jump)
    steady = canopy_descent(jump)["rate"]
    assert max(-result.vy) > 1.2 * steady  # the case is one: never slowed to its descent after its fastest
    (line,) = result.warnings
    assert line.endswith("it opened too low to slow the jumper to it")
