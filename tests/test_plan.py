"""Drop planning: the release point, forward throw and drift, the stick and the probabilities, against scipy and closed forms."""

import dataclasses
import math

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper import REPORT_JUMP, Numerics, ParameterError
from paratrooper.io.geo import GeoPoint
from paratrooper.physics.wind import WindTable
from paratrooper.planning.plan import KNOT, DropZone, Sampling, ground_speed, kav, plan_drop, wilson_interval
from paratrooper.planning.uncertainty import Choice, Normal

from .reference import reference_jump

WGS84 = Geodesic.WGS84
TARGET = GeoPoint(45.0, 7.0)
#: The issue's contract for the release point: the nominal landing on the target within 0.1 m.
CARP_TOL = 0.1
#: scipy and the collocation agree to 1 cm on a landing point (tests/test_wind.py).
X_TOL = 0.01
#: A jump that pulls at 1500 m above a 200-m ground, vector drag law (the one wind needs).
BASE = dataclasses.replace(
    REPORT_JUMP,
    drag_law="vector",
    duration=math.inf,
    deploy_time=None,
    deploy_altitude=1700.0,
    ground_elevation=200.0,
    name="plan",
)
#: The same at fast fidelity (landings within 1 mm of accurate), where only the landing matters.
FAST = dataclasses.replace(BASE, numerics=Numerics(fidelity="fast"))
TABLE = WindTable((0.0, 500.0, 1500.0, 3000.0, 5000.0), (2.0, 4.0, 7.0, 5.0, 9.0), (-1.0, 2.0, 3.0, 6.0, 4.0))


def landing_from(point, heading, x, z):
    """Where a landing offset (x, z) from an exit at `point` with track `heading` is, by geographiclib."""
    g = WGS84.Direct(point.lat, point.lon, heading + math.degrees(math.atan2(z, x)), math.hypot(x, z))
    return g["lat2"], g["lon2"]


@pytest.mark.slow
def test_carp_puts_the_nominal_landing_on_the_target():
    jump = dataclasses.replace(BASE, wind_table=TABLE)
    plan = plan_drop(jump, TARGET, 75.0)
    ref = reference_jump(jump)
    _, (x, _, z, *_) = ref["landing"]
    lat, lon = landing_from(plan.carp, 75.0, x, z)
    miss = WGS84.Inverse(lat, lon, TARGET.lat, TARGET.lon)["s12"]
    assert miss < CARP_TOL
    assert plan.carp_residual < 1e-6  # the geodesic iteration itself


def test_without_wind_the_carp_is_the_forward_throw_behind_the_target():
    heading = 130.0
    plan = plan_drop(FAST, TARGET, heading)
    _, (x, _, z, *_) = reference_jump(FAST)["landing"]
    g = WGS84.Inverse(plan.carp.lat, plan.carp.lon, TARGET.lat, TARGET.lon)
    assert g["s12"] == pytest.approx(x, abs=X_TOL)
    assert g["azi1"] % 360 == pytest.approx(heading, abs=1e-6)  # the target is straight ahead on the track
    assert plan.forward_throw[0] == pytest.approx(x, abs=X_TOL)
    assert plan.drift == (0.0, 0.0)


def test_carp_puts_the_nominal_landing_on_the_target_in_a_uniform_wind():
    jump = dataclasses.replace(FAST, wind_x=-4.0, wind_z=6.0)
    plan = plan_drop(jump, TARGET, 200.0)
    _, (x, _, z, *_) = reference_jump(jump)["landing"]
    lat, lon = landing_from(plan.carp, 200.0, x, z)
    assert WGS84.Inverse(lat, lon, TARGET.lat, TARGET.lon)["s12"] < CARP_TOL


def test_uniform_wind_drift_is_wind_times_time_and_throw_is_still_air():
    wx, wz = 4.0, -3.0
    jump = dataclasses.replace(FAST, wind_x=wx, wind_z=wz)
    plan = plan_drop(jump, TARGET, 10.0)
    t_land, (x, _, z, *_) = reference_jump(jump)["landing"]
    # the still-air jump leaving with the jumper's air-relative exit velocity, by scipy
    u = (jump.exit.speed - wx, -wz)
    still = dataclasses.replace(BASE, aircraft_speed=math.hypot(*u))
    _, (throw, *_) = reference_jump(still)["landing"]
    angle = math.atan2(u[1], u[0])
    np.testing.assert_allclose(plan.drift, (wx * t_land, wz * t_land), atol=X_TOL)
    np.testing.assert_allclose(plan.forward_throw, (throw * math.cos(angle), throw * math.sin(angle)), atol=X_TOL)
    np.testing.assert_allclose(plan.offset, (x, z), atol=X_TOL)


def test_stick_landings_are_spaced_by_ground_speed_times_interval():
    jump = dataclasses.replace(FAST, wind_x=-3.0, wind_z=2.0, aircraft_speed=60.0)
    plan = plan_drop(jump, TARGET, 300.0, jumpers=6, exit_interval=0.8)
    landings = [j.landing for j in plan.jumpers]
    for a, b in zip(landings, landings[1:]):
        g = WGS84.Inverse(a.lat, a.lon, b.lat, b.lon)
        assert g["s12"] == pytest.approx(60.0 * 0.8, abs=X_TOL)
    assert plan.stick_length == pytest.approx(60.0 * 0.8 * 5, abs=X_TOL)
    # the stick is centred: the middle of the green light is over the CARP
    assert plan.green_light == pytest.approx((-2.0, 2.0))
    mid = landings[2:4]
    g = WGS84.Inverse(mid[0].lat, mid[0].lon, mid[1].lat, mid[1].lon)
    half = WGS84.Direct(mid[0].lat, mid[0].lon, g["azi1"], g["s12"] / 2)
    assert WGS84.Inverse(half["lat2"], half["lon2"], TARGET.lat, TARGET.lon)["s12"] < CARP_TOL


def test_ground_speed_from_airspeed_crabs_into_the_wind():
    jump = dataclasses.replace(FAST, wind_x=-5.0, wind_z=3.0)
    assert ground_speed(jump, 50.0) == pytest.approx(-5.0 + math.sqrt(50.0**2 - 3.0**2), rel=1e-12)
    plan = plan_drop(dataclasses.replace(jump, aircraft_speed=ground_speed(jump, 50.0)), TARGET, 0.0, airspeed=50.0)
    assert math.hypot(*plan.air_exit_velocity) == pytest.approx(50.0, rel=1e-12)
    with pytest.raises(ParameterError, match="cannot hold its track"):
        ground_speed(dataclasses.replace(BASE, wind_z=12.0), 10.0)
    with pytest.raises(ParameterError, match="stops the aircraft"):
        ground_speed(dataclasses.replace(BASE, wind_x=-15.0), 10.0)


def test_kav_by_hand():
    # 1250 ft above the ground, a uniform 10-kn wind: D = 3.0 x 12.5 x 10 = 375 m, downwind
    jump = dataclasses.replace(
        BASE, altitude=200.0 + 1250 * 0.3048, deploy_altitude=None, deploy_time=1.0, wind_x=0.0, wind_z=10 * KNOT
    )
    k = kav(jump, 90.0)
    assert k["distance"] == pytest.approx(375.0, rel=1e-12)
    assert k["bearing"] == pytest.approx(180.0)  # toward +z, right of an eastbound track: south


@pytest.mark.parametrize(
    ("hits", "n", "low", "high"),
    [(81, 263, 0.2553, 0.3662), (15, 148, 0.0624, 0.1605), (0, 20, 0.0, 0.1611), (1, 29, 0.0061, 0.1718)],
)
def test_wilson_interval_matches_the_published_values(hits, n, low, high):
    # Newcombe, R. G. (1998). Two-sided confidence intervals for the single proportion: comparison
    # of seven methods. Statistics in Medicine 17, 857-872, Table I, method 3 (Wilson score), 4 decimals
    np.testing.assert_allclose(wilson_interval(hits, n), (low, high), rtol=0, atol=5e-5)


@pytest.mark.parametrize("n", [1, 20, 500])
def test_wilson_interval_at_no_hits_and_all_hits_is_the_closed_form(n):
    # p̂ = 0: (0, z²/(n + z²)); p̂ = 1: (n/(n + z²), 1), z the 97.5 % normal quantile
    z2 = 1.959963984540054**2
    np.testing.assert_allclose(wilson_interval(0, n), (0.0, z2 / (n + z2)), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(wilson_interval(n, n), (n / (n + z2), 1.0), rtol=1e-12)
    assert np.isnan(wilson_interval(0, 0)).all()


def test_probability_is_one_for_a_huge_zone_and_near_zero_for_a_tiny_one():
    jump = dataclasses.replace(FAST, wind_x=2.0, wind_z=0.0)
    vary = {"wind_x": Normal(2.0, 1.0), "wind_z": Normal(0.0, 1.0)}
    n = 8
    big = plan_drop(
        jump, TARGET, 0.0, jumpers=3, drop_zone=DropZone(radius=50_000.0), uncertainty=vary, samples=n, seed=3
    )
    for j in big.jumpers:
        assert j.probability.hits == n
        assert j.probability.interval == pytest.approx((n / (n + 1.959963984540054**2), 1.0))
    tiny = plan_drop(jump, TARGET, 0.0, drop_zone=DropZone(radius=0.5), uncertainty=vary, samples=n, seed=3)
    assert tiny.jumpers[0].probability.hits == 0
    assert tiny.jumpers[0].probability.interval[1] < 0.4


def test_release_window_by_hand():
    # every sample lands on the nominal point, so a jumper is in a circle of radius R about the target while
    # his landing, moving at the ground speed V with the green light, is within R: the end jumpers bound it
    jump = dataclasses.replace(FAST, wind_x=2.0)
    r, v, n, dt = 300.0, jump.exit.speed, 4, 1.0
    plan = plan_drop(
        jump,
        TARGET,
        45.0,
        jumpers=n,
        exit_interval=dt,
        drop_zone=DropZone(radius=r),
        uncertainty={"wind_x": Choice((2.0,))},
        samples=4,
        seed=1,
        min_probability=0.9,
    )
    half = (n - 1) * dt / 2
    assert plan.release_window[0] == pytest.approx(-r / v, abs=2e-3)
    assert plan.release_window[1] == pytest.approx(r / v - 2 * half, abs=2e-3)
    assert plan.decision == "GO"


def test_bad_inputs():
    with pytest.raises(ParameterError, match="must be above the opening height"):
        plan_drop(dataclasses.replace(BASE, altitude=1700.0), TARGET, 0.0)
    # the report's 60-s pull from 300 m: the trigger named, with when the landing came
    with pytest.raises(ParameterError, match=r"did not open before landing: the pull at 60 s comes after the landing"):
        plan_drop(dataclasses.replace(REPORT_JUMP, altitude=300.0), TARGET, 0.0)
    # an instant opening at the ground lands at the free fall's speed: no plan for it
    low = dataclasses.replace(BASE, deploy_altitude=200.001)
    with pytest.raises(ParameterError, match=r"^deploy_altitude: the canopy opens too low to land under: landed at"):
        plan_drop(low, TARGET, 0.0)
    with pytest.raises(ParameterError, match="heading"):
        plan_drop(BASE, TARGET, 361.0)
    with pytest.raises(ParameterError, match="jumpers"):
        plan_drop(BASE, TARGET, 0.0, jumpers=0)
    for value in (0.0, 1.5, math.nan):
        with pytest.raises(ParameterError, match=r"min_probability: must be a finite number > 0 and <= 1 \[-\]"):
            plan_drop(BASE, TARGET, 0.0, min_probability=value)
    with pytest.raises(ParameterError, match="needs at least 3 points"):
        DropZone(polygon=(TARGET, TARGET))
    with pytest.raises(ParameterError, match="exactly one"):
        DropZone()


def test_sampling_is_the_keywords_of_plan_drop():
    zone, vary = DropZone(radius=100.0), {"wind_x": Normal(2.0, 1.0)}
    record = Sampling(drop_zone=zone, uncertainty=vary, samples=50)
    # a keyword replaces the record's field; the others stay
    assert Sampling.given(record, {"samples": 20}) == Sampling(drop_zone=zone, uncertainty=vary, samples=20)
    assert Sampling.given(None, {}) == Sampling()
    # the record's drop zone reaches plan_drop: without uncertain inputs it is refused before any solve
    with pytest.raises(ParameterError, match="^uncertainty: a drop-zone probability needs uncertain inputs"):
        plan_drop(REPORT_JUMP, TARGET, 0.0, sampling=Sampling(drop_zone=zone))
    # and a keyword given beside the record wins over its field
    with pytest.raises(ParameterError, match="^uncertainty: a drop-zone probability needs uncertain inputs"):
        plan_drop(REPORT_JUMP, TARGET, 0.0, sampling=record, uncertainty=None)
    with pytest.raises(TypeError, match="drop_zones"):
        plan_drop(REPORT_JUMP, TARGET, 0.0, drop_zones=zone)


def test_a_plans_nominal_jump_is_the_monte_carlos_centre():
    # planned on the base's still air beside samples drawn about 2 m/s, the release point was 500 m off
    # the samples' mean and the probabilities were of jumps it did not plan
    zone = DropZone(radius=2000.0)
    drawn = plan_drop(FAST, TARGET, 30.0, drop_zone=zone, uncertainty={"wind_x": Normal(2.0, 0.5)}, samples=3, seed=1)
    typed = plan_drop(dataclasses.replace(FAST, wind_x=2.0), TARGET, 30.0)
    np.testing.assert_allclose(drawn.offset, typed.offset, atol=1e-9)
    assert drawn.jump.flat["wind_x"] == 2.0


@pytest.mark.slow
def test_a_gliding_canopys_cross_track_glide_is_its_throw_not_the_winds_drift():
    from paratrooper.scenario.jump import Jump

    # a canopy flown back and to the side of the track: in a wind along the track (the air-relative exit
    # velocity along it too), the ground track is the still-air one plus the wind times the flight's time
    glide = {"preset": "mc6", "heading_programme": [[0.0, 0.0], [10.0, 180.0], [100.0, 180.0], [105.0, 270.0]]}
    base = dict(
        altitude=1500.0, deploy_altitude=1000.0, deploy_time=None, duration=math.inf, drag_law="vector",
        glide_canopy=glide, numerics=Numerics(fidelity="fast"),
    )  # fmt: skip
    wx = 3.0
    plan = plan_drop(Jump(**base, wind_x=wx, wind_z=0.0), TARGET, 90.0)
    t = plan.nominal.landing.t
    # each landing within fast's 1 cm of scipy (docs/validation.md), the drift the difference of two
    np.testing.assert_allclose(plan.drift, (wx * t, 0.0), atol=2 * X_TOL)
    assert abs(plan.forward_throw[1]) > 400.0  # the glide to the side is in the throw


def test_a_gliding_canopys_drift_in_a_cross_wind_is_the_wind_times_the_time():
    from paratrooper.scenario.jump import Jump

    # measured before: a wind across the track made the aircraft crab 9.2°, and the still-air twin's canopy
    # flew that much turned: 2281 m of drift where the wind times the time was 2123 m
    glide = {"preset": "mc6", "heading_programme": [[0.0, 0.0], [10.0, 60.0], [100.0, 60.0]]}
    base = dict(
        altitude=1500.0, deploy_altitude=1000.0, deploy_time=None, duration=math.inf, drag_law="vector",
        glide_canopy=glide, numerics=Numerics(fidelity="fast"),
    )  # fmt: skip
    wx, wz = 3.0, -8.0
    plan = plan_drop(Jump(**base, wind_x=wx, wind_z=wz), TARGET, 90.0)
    t = plan.nominal.landing.t
    np.testing.assert_allclose(plan.drift, (wx * t, wz * t), atol=2 * X_TOL)
