"""A whole jump's ram-air, far from its trim at the end of its fill, lands where ``simulate`` flies it.

A ram-air jump from 1500 m opened at 1000 m under the ISA in a wind of
(3, -1) m/s: at the end of its 3-s fill the canopy climbs at 17 m/s, and
settles to its trim glide in a damped swing of about 4 s' period over some
10 s. The guidance's flight starts there, with that velocity, and its
elements stay short until the swing's jerk has fallen below a threshold.
Each case flies a heading programme through ``fly`` (the guidance's own model at
IMODE 4), or guides the canopy to a target with a final approach (as
``paratrooper guide --scenario``), and flies the programme through the
package's public ``simulate`` and through scipy (tests/reference.py's
gliding jump, DOP853 at rtol 1e-11, the canopy's forces written out from its
published trim point and ambiance's ISA, from the state where the canopy
flies). On 3-s elements from the end of the fill on, ``fly`` landed 0.18 m
(ground at 0) and 0.34 m (log profile, ground at 1200 m) from ``simulate``,
and ``guide``'s promised landing was 0.069 and 0.097 m from where its
programme lands.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from paratrooper import simulate
from paratrooper.gekko import guide as guidance
from paratrooper.gekko.guide import Flight, canopy_flying, fly, guide, jump_flight
from paratrooper.physics.glide import RAM_AIR
from paratrooper.scenario.jump import Jump

from .reference import glide_jump

#: The largest distance between two landings of one programme [m]. Measured: 0.9 mm (fly) and 0.8 mm
#: (guide) from simulate (1.0 and 0.9 mm under the log profile), 1.2 and 0.8 mm from scipy; simulate
#: is 0.6 mm from scipy.
AGREE = 5e-3
#: A programme of two turns: 90 degrees in the first 5 s, while the canopy settles, and 135 in 5 s later on.
PROGRAMME = [[0.0, 0.0], [5.0, 90.0], [40.0, 90.0], [45.0, -45.0], [60.0, -45.0]]
TARGET = (-300.0, 800.0)
FINAL_APPROACH = 15.0


def _jump(ground: float, profile: str) -> Jump:
    return Jump(
        canopy=RAM_AIR,
        altitude=ground + 1500.0,
        ground_elevation=ground,
        deploy_altitude=ground + 1000.0,
        deploy_time=None,
        duration=math.inf,
        drag_law="vector",
        atmosphere="isa",
        wind_x=3.0,
        wind_z=-1.0,
        wind_profile=profile,
    )


CASES = {
    "uniform wind": _jump(0.0, "uniform"),
    "log profile, ground at 1200 m": _jump(1200.0, "log"),
}
#: Each landing takes 10-60 s on one core (the guidance under the log profile some 45 s of solver time, the
#: uniform wind's 9 s): the rule that keeps the elements short is checked quickly below, the landings slowly.
SLOW = [pytest.param(case, marks=pytest.mark.slow) for case in CASES]


@functools.cache
def _flight(case: str, final_approach: float = 0.0) -> Flight:
    jump = CASES[case]
    return jump_flight(jump, canopy_flying(simulate(jump, opening_only=True), jump), final_approach=final_approach)


def _simulated(case: str, programme: tuple[tuple[float, float], ...]) -> tuple[float, float]:
    jump = CASES[case]
    landing = simulate(jump.with_(canopy=jump.flat["glide_canopy"].with_(heading_programme=programme))).landing
    assert landing is not None
    return landing.x, landing.z


def _scipy(case: str, programme: tuple[tuple[float, float], ...]) -> tuple[float, float]:
    """scipy's landing of the canopy flying `programme` from where the jump's canopy flies (tests/reference.py)."""
    flight = _flight(case)
    s = flight.start_state()
    numbers = (RAM_AIR.airspeed, RAM_AIR.glide_ratio, RAM_AIR.reference_density, RAM_AIR.reference_mass)
    _, x, z, *_ = glide_jump(flight.jump, numbers, programme, samples=2, start=[s.x, s.y, s.z, s.vx, s.vy, s.vz])[
        "landing"
    ]
    return x, z


@functools.cache
def _flown(case: str) -> tuple[float, float]:
    landing = fly(_flight(case), PROGRAMME).landing
    return landing.x, landing.z


@functools.cache
def _guided(case: str) -> tuple[tuple[float, float], tuple[tuple[float, float], ...]]:
    result = guide(_flight(case, FINAL_APPROACH), TARGET)
    return (result.landing.x, result.landing.z), tuple((t, h) for t, h in result.programme())


def _apart(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@pytest.mark.parametrize("case", SLOW)
def test_fly_lands_where_simulate_does(case):
    assert _apart(_flown(case), _simulated(case, tuple(map(tuple, PROGRAMME)))) < AGREE


@pytest.mark.slow
def test_fly_lands_where_scipy_does():
    assert _apart(_flown("uniform wind"), _scipy("uniform wind", PROGRAMME)) < AGREE


@pytest.mark.parametrize("case", SLOW)
def test_the_guided_landing_is_where_simulate_flies_the_programme(case):
    landing, programme = _guided(case)
    assert _apart(landing, _simulated(case, programme)) < AGREE


@pytest.mark.slow
def test_the_guided_landing_is_where_scipy_flies_the_programme():
    landing, programme = _guided("uniform wind")
    assert _apart(landing, _scipy("uniform wind", programme)) < AGREE


@pytest.mark.slow  # 3-4 s; the rule's grid is checked quickly below
def test_the_flight_settles_when_the_jerk_of_scipys_flight_falls_below_the_threshold():
    # the reference's flight of the opening heading, its velocity sampled as often as the first element
    flight = _flight("uniform wind")
    state = glide_jump(
        flight.jump,
        (RAM_AIR.airspeed, RAM_AIR.glide_ratio, RAM_AIR.reference_density, RAM_AIR.reference_mass),
        [[0.0, flight.heading]],
        samples=2,
        start=[getattr(flight.start_state(), k) for k in ("x", "y", "z", "vx", "vy", "vz")],
    )["state"]
    dt = guidance.FIRST_STEP

    def acceleration(t: float) -> list[float]:
        return [(b - a) / dt for a, b in zip(state(t)[3:6], state(t + dt)[3:6], strict=True)]

    t = 0.0
    while math.dist(acceleration(t + dt), acceleration(t)) / dt >= guidance.SETTLED:
        t += dt
    assert guidance.descent(flight).settling() == pytest.approx(t, abs=dt)


def test_a_flight_opened_at_its_trim_glide_has_nothing_to_settle():
    assert guidance.descent(Flight.opening(RAM_AIR, 1000.0, wind_x=3.0, wind_z=-1.0)).settling() == 0.0


def test_the_elements_stay_short_until_the_flight_has_settled():
    settle = 7.8  # [s] the uniform wind's settling, measured
    main, _ = guidance._grid(200.0, 0.0, 3.0, turn=1.0, settle=settle)
    widths = [b - a for a, b in zip(main[:-1], main[1:], strict=True) if b <= settle]
    # on 3-s elements from the opening the first element ended at 3 s
    assert max(widths) <= guidance.SETTLING_STEP + 1e-12
    assert sum(widths) >= settle - guidance.SETTLING_STEP


@pytest.fixture(scope="module")
def roll_guided():
    """A ram-air with a roll time of 1 s opened climbing at 17 m/s, guided to a target, and scipy's flight of its programme."""
    canopy = RAM_AIR.with_(roll_time=1.0)
    flight = Flight.opening(canopy, 700.0, wind_x=3.0, velocity=(6.67, 16.86, -1.0))
    result = guide(flight, (500.0, 200.0))
    s = flight.start_state()
    numbers = (canopy.airspeed, canopy.glide_ratio, canopy.reference_density, canopy.reference_mass)
    flown = glide_jump(flight.jump, numbers, result.programme(), samples=2, start=[s.x, s.y, s.z, s.vx, s.vy, s.vz])
    return result, flown


@pytest.mark.slow
def test_a_canopy_with_a_roll_time_started_far_from_its_trim_lands_where_its_programme_does(roll_guided):
    # a roll time keeps the elements of about the step: measured before, the promised landing 5.6 m from
    # where the programme lands (the solve's 3-s elements do not follow the climb's settling)
    result, flown = roll_guided
    _, x, z, *_ = flown["landing"]
    assert _apart((result.landing.x, result.landing.z), (x, z)) < AGREE


@pytest.mark.slow
def test_a_canopy_with_a_roll_time_started_far_from_its_trim_hits_its_target(roll_guided):
    result, _ = roll_guided
    assert result.miss_distance < 1.0


def _at(solutions, t):
    """The state (x, y, z) [m] of the reference's dense `solutions` at time `t` [s]."""
    for sol in solutions:
        if sol.t[0] <= t <= sol.t[-1]:
            return sol.sol(t)[:3]
    raise AssertionError(f"no piece holds t = {t}")


@pytest.mark.slow
def test_a_canopy_with_a_roll_time_started_far_from_its_trim_reports_its_programmes_flight(roll_guided):
    # measured before: the trajectory was the last solve's, up to 5.9 m from the programme's flight and ending
    # 4 m underground; now scipy's flight of the programme (the reference's within its tolerances)
    result, flown = roll_guided
    worst = max(
        math.dist(_at(flown["solutions"], float(t)), (x, y, z))
        for t, x, y, z in zip(result.t, result.x, result.y, result.z, strict=True)
    )
    assert worst < AGREE


def test_a_reaim_that_does_not_settle_returns_the_programme_that_lands_nearest(monkeypatch):
    # measured before: a ram-air rolling in 2 s, opened at 50 m/s, whose solves' flights were 15-24 m from their
    # programmes', landed 0.4 m from the target on its third aim and 30 m on its fourth, which was returned:
    # "NOT reachable". The solves and flights here are stand-ins with those landings (no solve is run)
    aim = (500.0, 300.0)
    flown = iter([(484.5, 284.8), (491.5, 328.9), (500.38, 300.19), (507.99, 270.93)])
    solved = iter([(515.3, 315.1), (523.8, 286.2), (523.4, 286.1)])

    def landing(x, z):
        return np.array([200.0, x, z, 0.0, -3.0, 0.0, 0.0])

    def programme_flight(plan, values):
        return {**values, "landing": landing(*next(flown)), "which": np.array([values["which"][0] + 1.0])}

    def optimise(canopy, flight, plan, *, target, theta, mirror):
        return {"landing": landing(*next(solved)), "which": np.array([0.0])}, 1.0, 1

    monkeypatch.setattr(guidance, "_programme_flight", programme_flight)
    monkeypatch.setattr(guidance, "_optimise", optimise)
    first = {"landing": landing(499.8, 299.97), "which": np.array([0.0])}
    values, _, count = guidance._aimed(RAM_AIR, None, None, first, aim, False)
    assert math.hypot(values["landing"][1] - aim[0], values["landing"][2] - aim[1]) == pytest.approx(
        math.hypot(0.38, 0.19)
    )
