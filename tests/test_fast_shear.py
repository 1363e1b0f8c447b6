"""``fast`` under short wind tables of strong shear, against an independent scipy integration.

A table of a few rows is solved at ``fast`` on long elements with a grid
point where the path crosses each row. Where a row bends the wind sharply
for the phase (layers a few hundred metres thick, winds of tens of metres a
second) the elements after it are refined as after an event. The
reference here is its own: the vector drag law in constant air, the table
interpolated linearly with numpy, integrated layer by layer with scipy's
``solve_ivp`` (a stop at every row, so that no step straddles a bend).
The bar is the documented 1 cm against scipy (``docs/validation.md``).
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from paratrooper import Jump, Numerics, simulate
from paratrooper.errors import ParameterError
from paratrooper.gekko.settings import FAST
from paratrooper.physics.wind import WindTable

#: The documented agreement of ``fast`` with scipy [m].
X_TOL = 0.01
G, MASS, C_FREEFALL, C_OPEN = 9.81, 95.0, 0.22, 11.0
EXIT, PULL = 4000.0, 1200.0

#: Layers 160 to 570 m thick in free fall, winds up to 28 m/s, 0.27 1/s of shear between 2200 and 2040 m.
STRONG = (
    (0.0, 2037.5, 2200.5, 2767.2, 4600.0),
    (0.24, 26.24, 15.02, 4.47, 7.04),
    (0.39, 27.89, -16.4, 11.34, 3.31),
)
#: Strong shear under the canopy: 0.13 to 0.23 1/s in layers of 160 to 350 m below the pull.
LOW = (
    (0.0, 160.0, 450.0, 800.0, 4600.0),
    (2.0, 28.0, -25.0, 10.0, 5.0),
    (5.0, -15.0, 25.0, -5.0, 0.0),
)


def jump_under(rows, scale=1.0):
    altitude, wx, wz = rows
    table = WindTable(altitude, tuple(scale * w for w in wx), tuple(scale * w for w in wz))
    return Jump(
        altitude=EXIT,
        aircraft_speed=60.0,
        mass=MASS,
        drag_freefall=C_FREEFALL,
        drag_open=C_OPEN,
        deploy_altitude=PULL,
        deploy_time=None,
        wind=table,
        drag_law="vector",
        duration=math.inf,
        numerics=Numerics(fidelity="fast"),
    )


def scipy_landing(rows, scale=1.0):
    """The landing ``(x, z)`` [m]: free fall to the pull, the open canopy to the ground, stopping at every row."""
    altitude = np.asarray(rows[0], dtype=float)
    wx, wz = scale * np.asarray(rows[1], dtype=float), scale * np.asarray(rows[2], dtype=float)

    def rates(t, s, c):
        ux = s[3] - np.interp(s[1], altitude, wx)
        uz = s[5] - np.interp(s[1], altitude, wz)
        u = math.sqrt(ux * ux + s[4] * s[4] + uz * uz)
        return [s[3], s[4], s[5], -c * u * ux / MASS, -G - c * u * s[4] / MASS, -c * u * uz / MASS]

    t, s = 0.0, np.array([0.0, EXIT, 0.0, 60.0, 0.0, 0.0])
    for c, lowest in ((C_FREEFALL, PULL), (C_OPEN, 0.0)):
        for level in [*sorted((h for h in altitude if lowest < h < s[1]), reverse=True), lowest]:

            def reached(t, s, c, level=level):
                return s[1] - level

            reached.terminal = True
            r = solve_ivp(rates, (t, t + 1000.0), s, args=(c,), method="DOP853", rtol=1e-10, atol=1e-9, events=reached)
            assert r.status == 1
            t, s = r.t[-1], r.y[:, -1]
    return s[0], s[2]


@pytest.mark.parametrize(("rows", "scale"), [(STRONG, 1.0), (STRONG, 0.5), (LOW, 1.0)], ids=["strong", "half", "low"])
def test_fast_lands_within_a_centimetre_of_scipy_under_strong_shear(rows, scale):
    landing = simulate(jump_under(rows, scale)).landing
    x, z = scipy_landing(rows, scale)
    assert math.hypot(landing.x - x, landing.z - z) < X_TOL


def radiosonde(rows, top, seed):
    """A sounding of `rows` rows evenly from 0 to `top` [m]: a smooth wind, red noise of 0.7 m/s over 100 m."""
    rng = np.random.default_rng(seed)
    altitude = np.linspace(0.0, top, rows)
    keep = math.exp(-(altitude[1] - altitude[0]) / 100.0)
    noise = np.empty((2, rows))
    noise[:, 0] = rng.normal(0.0, 0.7, 2)
    for i in range(1, rows):  # each row keeps `keep` of the one below and draws the rest
        noise[:, i] = keep * noise[:, i - 1] + rng.normal(0.0, 0.7 * math.sqrt(1.0 - keep**2), 2)
    wx = 4.0 + 6.0 * np.sin(altitude / 3000.0) + noise[0]
    wz = -2.0 + 5.0 * np.cos(altitude / 2000.0) + noise[1]
    return tuple(altitude), tuple(wx), tuple(wz)


@pytest.mark.parametrize(("rows", "top", "seed"), [(40, 4600.0, 1), (50, 4600.0, 2), (50, 6000.0, 2)])
def test_fast_lands_within_a_centimetre_of_scipy_under_a_rough_sounding(rows, top, seed):
    # measured before: 1.17, 1.59 and 1.48 m off: a row's grid point moved onto the next row's took a sharply
    # bending row off the grid. Now 0.33, 0.22 and 0.08 mm
    table = radiosonde(rows, top, seed)
    landing = simulate(jump_under(table)).landing
    x, z = scipy_landing(table)
    assert math.hypot(landing.x - x, landing.z - z) < X_TOL


def test_the_elements_after_a_sharp_bend_under_the_canopy_are_refined():
    jump = jump_under(LOW)
    plain = dataclasses.replace(FAST, sharp_bend_freefall=0.0, sharp_bend_open=0.0)
    assert simulate(jump).solver.grid_points > simulate(jump, plain).solver.grid_points


def test_a_sounding_like_table_keeps_its_grid():
    # the refinement after a sharp bend takes no point where no row bends sharply: examples/sounding.csv's
    # bends of at most 0.01 1/s, here over the same jump
    rows = (
        (0.0, 300.0, 1000.0, 2000.0, 3000.0, 4000.0, 4600.0),
        (3.0, 5.0, 7.0, 9.0, 10.0, 12.0, 13.0),
        (1.0, 2.0, 2.5, 2.0, 1.0, -1.0, -2.0),
    )
    jump = jump_under(rows)
    plain = dataclasses.replace(FAST, sharp_bend_freefall=0.0, sharp_bend_open=0.0)
    assert simulate(jump).solver.grid_points == simulate(jump, plain).solver.grid_points


@pytest.mark.parametrize(
    ("name", "value"),
    [("sharp_bend_freefall", -0.1), ("sharp_bend_open", math.nan), ("sharp_first", 0.0), ("sharp_growth", 0.5)],
)
def test_the_sharp_bend_settings_are_checked(name, value):
    with pytest.raises(ParameterError):
        dataclasses.replace(FAST, **{name: value})
