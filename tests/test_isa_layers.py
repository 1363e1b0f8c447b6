"""The ICAO standard atmosphere layer by layer: the exact laws against ambiance and published tables."""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest
from ambiance import Atmosphere
from gekko import GEKKO
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.physics.atmosphere import (
    ISA_LAYERS,
    StandardAtmosphere,
    declare_isa_density,
    geopotential_height,
    isa_density,
    isa_layer,
    isa_temperature,
    layer_density,
    speed_of_sound,
)


def _density(altitude: float) -> float:
    return float(isa_layer(altitude).density_at(geopotential_height(altitude)))


def test_layers_base_temperatures_are_the_published_ones():
    # Doc 7488/3, Table D: base temperatures of the seven layers [K]
    assert_allclose(
        [layer.temperature for layer in ISA_LAYERS], [288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65]
    )


def test_exact_laws_equal_ambiance_in_every_layer():
    heights = np.linspace(0.0, 81020.0, 4001)
    ours = np.array([_density(h) for h in heights])
    assert_allclose(ours, Atmosphere(heights).density, rtol=1e-12)


def test_below_sea_level_within_the_table_rounding():
    # ambiance bases its lowest layer on the printed pressure at -5 km (6 figures)
    heights = np.linspace(-5004.0, 0.0, 201)
    ours = np.array([_density(h) for h in heights])
    assert_allclose(ours, Atmosphere(heights).density, rtol=5e-7)


@pytest.mark.parametrize(
    ("altitude", "density"),
    [
        (0.0, 1.2250),
        (10000.0, 4.1351e-1),
        (20000.0, 8.8910e-2),
        (30000.0, 1.8410e-2),
        (40000.0, 3.9957e-3),
        (50000.0, 1.0269e-3),
    ],
)
def test_density_against_the_published_table(altitude, density):
    # U.S. Standard Atmosphere 1976, Table I (geometric altitude), identical to ICAO's below 80 km
    assert _density(altitude) == pytest.approx(density, rel=6e-5)


@pytest.mark.parametrize(
    ("altitude", "sound"), [(0.0, 340.29), (11000.0, 295.15), (20000.0, 295.07), (30000.0, 301.71), (40000.0, 317.19)]
)
def test_speed_of_sound_against_the_published_table(altitude, sound):
    assert speed_of_sound(altitude) == pytest.approx(sound, abs=0.006)


def test_speed_of_sound_arrays():
    assert_allclose(speed_of_sound([0.0, 11000.0]), [340.294, 295.154], atol=1e-3)


@pytest.mark.parametrize("altitude", [-5005.0, 81021.0, float("nan"), "high"])
def test_layer_outside_the_table_is_refused(altitude):
    with pytest.raises(ParameterError, match="altitude"):
        isa_layer(altitude)


def test_a_boundary_belongs_to_the_layer_below():
    top = ISA_LAYERS[0].top  # 11 km geopotential
    altitude = top * 6356766.0 / (6356766.0 - top)
    assert isa_layer(altitude) is ISA_LAYERS[0]
    assert isa_layer(altitude + 1.0) is ISA_LAYERS[1]


@pytest.mark.parametrize("index", range(7))
def test_gekko_expression_equals_ambiance(index):
    layer = ISA_LAYERS[index]
    # geometric altitudes inside the layer, walked down by a prescribed descent
    top = layer.top * 6356766.0 / (6356766.0 - layer.top)
    base = layer.base * 6356766.0 / (6356766.0 - layer.base)
    high, low = top - 1.0, max(base + 1.0, -5000.0)
    m = GEKKO(remote=False)
    try:
        m.time = np.linspace(0.0, 1.0, 11)
        y = m.Var(value=high)
        m.Equation(y.dt() == low - high)
        rho = declare_isa_density(m, y, layer)
        m.options.IMODE = 4
        m.solve(disp=False)
        heights = np.array(list(y.value), dtype=float)
        assert_allclose(np.array(list(rho.value), dtype=float), Atmosphere(heights).density, rtol=1e-9)
    finally:
        shutil.rmtree(m._path, ignore_errors=True)


def test_arrays_across_every_layer_equal_ambiance():
    # one call over all seven layers (and below sea level): each altitude by its own layer's law
    heights = np.concatenate([np.linspace(0.0, 81020.0, 2001), [11019.0, 11020.0, 20063.0, 32162.0]])
    assert_allclose(isa_density(heights), Atmosphere(heights).density, rtol=1e-12)
    assert_allclose(isa_temperature(heights), Atmosphere(heights).temperature, rtol=1e-12)
    assert_allclose(isa_density(heights.reshape(-1, 5)), Atmosphere(heights).density.reshape(-1, 5), rtol=1e-12)


def test_one_formula_in_every_namespace():
    # math for a float, numpy for an array: the same numbers in every layer
    for layer in ISA_LAYERS:
        h = 0.5 * (layer.base + layer.top) * 6356766.0 / (6356766.0 - 0.5 * (layer.base + layer.top))
        assert layer_density(h, layer, math) == pytest.approx(float(layer_density(np.array(h), layer, np)), rel=1e-15)
        assert StandardAtmosphere().density(h) == pytest.approx(float(isa_density(np.array([h]))[0]), rel=1e-15)


def test_top_altitude_is_the_geometric_height_of_the_top():
    # H = r0·h/(r0 + h) at the top's geometric altitude is the top's geopotential height
    for layer in ISA_LAYERS:
        assert geopotential_height(layer.top_altitude) == pytest.approx(layer.top, abs=1e-9)
    assert ISA_LAYERS[0].top_altitude == pytest.approx(11019.068, abs=1e-3)  # 11 000·r0/(r0 − 11 000)


def test_the_troposphere_law_in_closed_form():
    # ICAO Doc 7488/3: ρ = ρ0·(1 − L·H/T0)^(g0/(R·L) − 1), written out here from its constants
    r0, t0, lapse, g0, r = 6356766.0, 288.15, 0.0065, 9.80665, 287.05287
    h = np.linspace(-5000.0, 11000.0, 33)
    height = r0 * h / (r0 + h)
    expected = 101325.0 / (r * t0) * (1.0 - lapse * height / t0) ** (g0 / (r * lapse) - 1.0)
    assert_allclose(layer_density(h, ISA_LAYERS[0]), expected, rtol=1e-14)


def test_a_jump_onto_the_lowest_ground_lands_at_the_canopys_descent_rate_in_its_air():
    # measured before: refused as "altitude ... got -6000 m", the model's margin below a ground at -4000 m
    from paratrooper import Jump, Numerics, simulate

    mass, cd, diameter, g = 80.0, 0.56, 7.0, 9.81
    jump = Jump(
        atmosphere="isa", ground_elevation=-4000.0, altitude=-3000.0, deploy_altitude=-3500.0, deploy_time=None,
        freefall_drag_area=0.5, canopy_diameter=diameter, canopy_cd=cd, mass=mass, gravity=g, duration=math.inf,
        numerics=Numerics(fidelity="fast"),
    )  # fmt: skip
    result = simulate(jump)
    landing = result.landing
    assert float(result.y[-1]) == pytest.approx(-4000.0, abs=1e-6)
    rho = float(Atmosphere(-4000.0).density[0])  # ambiance's ICAO air, 1.77 kg/m³
    steady = math.sqrt(2.0 * mass * g / (rho * cd * math.pi * diameter**2 / 4.0))
    assert -landing.vy == pytest.approx(steady, rel=1e-3)  # settled for 75 s after a 2-s opening
