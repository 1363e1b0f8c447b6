"""A free end's solve at ``fast`` gives a motion of the body, or is solved again.

Under a wind table with a thin shear layer (calm below 2000 m, 15 m/s above
2003 m) the free fall's free-end solve converged to a root of its equations
that is no motion: 563 m/s backwards at 1700 m, a landing 2.26 km from
scipy's, reported as a success. The root is refused
(:func:`paratrooper.gekko.simulation._is_motion`) and the piece solved again
shorter. These tests hold the landing to the wind contract (1 cm and
0.01 s, docs/wind_tables.md) against a scipy integration of their own, the
samples to a speed bound computed here from the jump's numbers, and the
report's jump at ``fast`` to its closed form with no solve refused.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from paratrooper import REPORT_JUMP, Jump, Numerics, simulate
from paratrooper.gekko.build import phase_law
from paratrooper.gekko.simulation import speed_bound
from paratrooper.physics import DragArea, Jumper, RoundCanopy, StandardAtmosphere, Trigger, WindTable
from paratrooper.physics.wind import UniformWind
from paratrooper.scenario.jump import Exit

from .test_whole_jump import exact_landing

#: The wind contract against an independent integrator (docs/wind_tables.md) [m], [s].
X_TOL, T_TOL = 0.01, 0.01
#: ``fast``'s bar against accurate and the closed form (tests/test_fast.py) [m], [s].
FAST_X_TOL, FAST_T_TOL = 1e-3, 1e-3

MASS, GRAVITY, EXIT_ALTITUDE, EXIT_SPEED = 80.0, 9.81, 5000.0, 50.0
FREEFALL_AREA, DIAMETER, CANOPY_CD, PULL = 0.33, 7.0, 0.56, 1200.0
#: The table: calm up to 2000 m, 15 m/s toward +x from 2003 m [m], [m/s].
ALTITUDES, WIND_X = (0.0, 2000.0, 2003.0, 5100.0), (0.0, 0.0, 15.0, 15.0)
#: Its total variation over the jump [m/s]: the one step of 15 m/s.
TABLE_VARIATION = 15.0

SHEAR = Jump(
    exit=Exit(altitude=EXIT_ALTITUDE, speed=EXIT_SPEED),
    jumper=Jumper(mass=MASS, drag=DragArea(FREEFALL_AREA)),
    canopy=RoundCanopy(diameter=DIAMETER, cd=CANOPY_CD, fill_time="auto"),
    triggers=[Trigger.at_altitude(PULL)],
    air=StandardAtmosphere(),
    wind=WindTable(ALTITUDES, WIND_X, (0.0,) * 4),
    drag_law="vector",
    duration=math.inf,
    numerics=Numerics("fast"),
)


def isa_density(h):
    """The ICAO troposphere's density [kg/m³] at geometric altitude `h` [m], from its own constants."""
    g0, r, lapse, t0, p0, earth = 9.80665, 287.05287, 0.0065, 288.15, 101325.0, 6356766.0
    t = t0 - lapse * (earth * h / (earth + h))  # geopotential height
    return p0 * (t / t0) ** (g0 / (r * lapse)) / (r * t)


def wind(h):
    return float(np.interp(h, ALTITUDES, WIND_X))


def scipy_jump():
    """Deploy time [s], landing time [s] and x [m], and the air-relative speeds of the whole path [m/s].

    DOP853 at rtol 1e-11 on the point mass: free-fall drag ``½ρ·0.33·|u|·u``;
    from the pull the canopy's drag area grows as ``(s/t_f)²`` to
    ``C_D·π·D²/4`` over Knacke's ``t_f = 8·D/|u|`` at the pull, and its added
    air ``ρ·(2/3)·π·R³`` (``π·R²·1.4 = C_D·π·D²/4``) as the area's 3/2 power.
    """
    canopy_area = CANOPY_CD * math.pi * DIAMETER**2 / 4.0
    radius = math.sqrt(canopy_area / (1.4 * math.pi))
    volume = 2.0 / 3.0 * math.pi * radius**3

    def rates(t, s, deploy, fill):
        x, y, vx, vy = s
        ux, rho = vx - wind(y), isa_density(y)
        f = 0.0 if deploy is None else min(1.0, max(0.0, (t - deploy) / fill)) ** 2
        area = FREEFALL_AREA + (canopy_area - FREEFALL_AREA) * f
        inertia = MASS + rho * volume * f**1.5
        c, u = 0.5 * rho * area, math.hypot(ux, vy)
        return [vx, vy, -c * u * ux / inertia, (-MASS * GRAVITY - c * u * vy) / inertia]

    def level(height):
        event = lambda t, s, *args: s[1] - height  # noqa: E731
        event.terminal, event.direction = True, -1
        return event

    tol = {"rtol": 1e-11, "atol": 1e-9, "method": "DOP853", "dense_output": True}
    fall = solve_ivp(
        rates, (0.0, 1e4), [0.0, EXIT_ALTITUDE, EXIT_SPEED, 0.0], events=level(PULL), args=(None, 1.0), **tol
    )
    deploy, state = float(fall.t[-1]), fall.y[:, -1]
    fill = 8.0 * DIAMETER / math.hypot(state[2] - wind(state[1]), state[3])
    descent = solve_ivp(rates, (deploy, 1e4), state, events=level(0.0), args=(deploy, fill), max_step=0.05, **tol)
    y = np.concatenate([fall.y, descent.y], axis=1)
    air = np.hypot(y[2] - np.interp(y[1], ALTITUDES, WIND_X), y[3])
    return deploy, float(descent.t[-1]), float(descent.y[0, -1]), air


@pytest.fixture(scope="module")
def reference():
    return scipy_jump()


@pytest.fixture(scope="module")
def shear():
    return simulate(SHEAR)


def thin_air_bound():
    """The fastest a body of the jump moves through the air [m/s], from its numbers alone.

    The air-relative speed at exit, the free fall's terminal speed at the exit
    altitude (the thinnest air and the least drag of the jump: the canopy only
    adds drag), the table's total variation: ``sqrt(|u₀|² + v_t²) + V``.
    """
    terminal = math.sqrt(MASS * GRAVITY / (0.5 * isa_density(EXIT_ALTITUDE) * FREEFALL_AREA))
    return math.hypot(EXIT_SPEED - wind(EXIT_ALTITUDE), terminal) + TABLE_VARIATION


@pytest.mark.slow
def test_fast_lands_where_scipy_does_under_a_thin_shear_layer(shear, reference):
    _, _, landing_x, _ = reference
    assert abs(shear.landing.x - landing_x) < X_TOL


@pytest.mark.slow
def test_fast_lands_when_scipy_does_under_a_thin_shear_layer(shear, reference):
    _, landing_t, _, _ = reference
    assert shear.landing.t == pytest.approx(landing_t, abs=T_TOL)


@pytest.mark.slow
def test_fast_pulls_when_scipy_does_under_a_thin_shear_layer(shear, reference):
    deploy_t, _, _, _ = reference
    assert shear.deploy.t == pytest.approx(deploy_t, abs=T_TOL)


@pytest.mark.slow
def test_no_sample_is_faster_through_the_air_than_a_body_can_be(shear):
    air = np.hypot(shear.vx - np.interp(shear.y, ALTITUDES, WIND_X), shear.vy)
    assert float(np.max(air)) <= thin_air_bound()


@pytest.mark.slow
def test_the_refused_root_is_solved_again(shear):
    # the free fall's first solve is refused and its piece halved: a retry, so the run is "recovered"
    assert shear.solver.retries >= 1


@pytest.mark.slow
def test_the_package_bound_holds_on_scipys_path(reference):
    # the bound must never refuse a real motion: scipy's path is one (its canopy only slower than its free fall)
    law = phase_law(SHEAR, "freefall", SHEAR.exit.state())
    bound = speed_bound(SHEAR, law, SHEAR.exit.state(), EXIT_ALTITUDE, PULL)
    _, _, _, air = reference
    assert float(np.max(air)) <= bound


def test_the_package_bound_is_the_closed_form_at_exit():
    law = phase_law(SHEAR, "freefall", SHEAR.exit.state())
    bound = speed_bound(SHEAR, law, SHEAR.exit.state(), EXIT_ALTITUDE, 0.0)
    assert bound == pytest.approx(thin_air_bound(), rel=1e-6)  # the ISA of the package against this file's


def test_a_calm_bound_has_no_wind_variation():
    calm = SHEAR.with_(wind=UniformWind())
    law = phase_law(calm, "freefall", calm.exit.state())
    terminal = math.sqrt(MASS * GRAVITY / (0.5 * isa_density(EXIT_ALTITUDE) * FREEFALL_AREA))
    expected = math.hypot(EXIT_SPEED, terminal)
    assert speed_bound(calm, law, calm.exit.state(), EXIT_ALTITUDE, 0.0) == pytest.approx(expected, rel=1e-6)


REPORT_FAST = dataclasses.replace(REPORT_JUMP, duration=math.inf, numerics=Numerics("fast"))


@pytest.fixture(scope="module")
def report():
    return simulate(REPORT_FAST)


def test_the_reports_jump_at_fast_has_no_solve_refused(report):
    assert report.solver.retries == 0


def test_the_reports_jump_at_fast_lands_on_its_closed_form(report):
    t, s = exact_landing(REPORT_FAST, REPORT_FAST.flat["deploy_time"])
    assert report.landing.x == pytest.approx(s.x, abs=FAST_X_TOL)


def test_the_reports_jump_at_fast_lands_at_its_closed_forms_time(report):
    t, _ = exact_landing(REPORT_FAST, REPORT_FAST.flat["deploy_time"])
    assert report.landing.t == pytest.approx(t, abs=FAST_T_TOL)
