"""A jump under a gliding canopy, through the runner, against exact answers and an independent scipy integration.

The scipy reference (:func:`tests.reference.glide_jump`) shares no code with
the package: it is given the canopy's published numbers (airspeed, glide
ratio, reference mass at standard gravity and reference density), its fill
time and the heading programme, and writes the point mass's free fall, the
canopy's inflation and its glide (drag along the air-relative velocity,
lift across it in the heading's plane, a coordinated-turn side force and a
weathervane term) out again. Exact
answers: in steady flight the canopy flies at its trim point,
``sqrt(m·g·ρ_0/(m_ref·g_0·ρ))`` times the given airspeed and sink rate,
along the heading, and the wind adds to it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.gekko.simulation import simulate
from paratrooper.physics.glide import MC6, RAM_AIR, GlideCanopy
from paratrooper.physics.wind import UniformWind, WindTable
from paratrooper.scenario.jump import Jump, Numerics

from .reference import G0, glide_jump


def reference_glide(jump, canopy_numbers, programme, fill=0.0):
    """Landing ``(t, x, z, vx, vy, vz)`` of the jump by scipy (:func:`tests.reference.glide_jump`)."""
    return glide_jump(jump, canopy_numbers, programme, fill)["landing"]


PROGRAMME = ((0.0, 0.0), (4.0, 120.0), (40.0, 120.0), (42.5, -60.0), (80.0, -60.0), (84.0, 0.0))


def _numbers(canopy):
    return canopy.airspeed, canopy.glide_ratio, canopy.reference_density, canopy.reference_mass


def test_jump_under_a_turning_canopy_agrees_with_scipy():
    canopy = MC6.with_(heading_programme=PROGRAMME, fill_time=0.0)  # an instant opening
    jump = Jump(
        canopy=canopy, altitude=900.0, deploy_time=8.0, duration=math.inf, drag_law="vector", wind_x=3.0, wind_z=-1.0
    )
    result = simulate(jump)
    t, x, z, *_ = reference_glide(jump, _numbers(MC6), PROGRAMME, 0.0)
    assert result.landing is not None
    # the runner's landings agree with scipy to about 1 mm on round canopies (the Validation page)
    assert_allclose(result.landing.t, t, atol=1e-3)
    assert_allclose(result.landing.x, x, atol=2e-3)
    assert_allclose(result.landing.z, z, atol=2e-3)


#: A wingsuit's wing (trim airspeed 40 m/s, glide ratio 2.5, for 85 kg at 1.225 kg/m³) flying 90° off the exit
#: track for 20 s after its 5-s build, then a quarter turn back onto it in 6 s: the case `fast` once flew
#: straight on, 1.5 km off `accurate` 70 s on.
WING_NUMBERS = (40.0, 2.5, 1.225, 85.0)
QUARTER_TURN = ((0.0, 90.0), (20.0, 90.0), (26.0, 0.0))


def _wing_jump(fidelity):
    airspeed, ratio, density, mass = WING_NUMBERS
    wing = GlideCanopy(
        airspeed=airspeed,
        glide_ratio=ratio,
        max_turn_rate=15.0,
        reference_density=density,
        reference_mass=mass,
        heading_programme=QUARTER_TURN,
        fill_time=5.0,
    )
    return Jump(
        canopy=wing,
        altitude=4000.0,
        ground_elevation=1200.0,
        aircraft_speed=40.0,
        mass=85.0,
        freefall_drag_area=0.6,
        drag_freefall=None,
        deploy_time=0.5,
        duration=math.inf,
        drag_law="vector",
        atmosphere="constant",
        air_density=1.1,
        wind_x=-8.0,
        wind_z=3.0,
        numerics=Numerics(fidelity=fidelity),
    )


@pytest.mark.slow
def test_fast_follows_a_turning_glide_as_scipy_does():
    fast = simulate(_wing_jump("fast"))
    # scipy from the wing's own numbers, the same programme and build time
    t, x, z, *_ = reference_glide(_wing_jump("fast"), WING_NUMBERS, QUARTER_TURN, 5.0)
    assert fast.landing is not None
    # `fast` on elements of a sixth of the glide's phugoid period: measured 2 mm and 0.1 ms off scipy
    assert_allclose(fast.landing.t, t, atol=1e-3)
    assert_allclose(fast.landing.x, x, atol=5e-3)
    assert_allclose(fast.landing.z, z, atol=5e-3)


@pytest.mark.slow
def test_fast_and_accurate_fly_a_turning_glide_alike():
    fast, accurate = simulate(_wing_jump("fast")), simulate(_wing_jump("accurate"))
    assert fast.landing is not None
    assert accurate.landing is not None
    # each within 2 mm of scipy (measured), so within 5 mm of each other
    assert_allclose(fast.landing.t, accurate.landing.t, atol=1e-3)
    assert_allclose(fast.landing.x, accurate.landing.x, atol=5e-3)
    assert_allclose(fast.landing.z, accurate.landing.z, atol=5e-3)


@pytest.mark.slow
@pytest.mark.parametrize("fill", [0.5, 3.0])
def test_fast_lands_a_glide_after_its_fill_where_accurate_and_scipy_do(fill):
    # a ram-air canopy deployed 20 s after a 2000-m exit, no wind: measured before, fast landed 10.0 mm
    # (0.5-s fill) and 1.3 mm (3 s) short of accurate, on elements growing by a round canopy's 1.7 after the fill
    canopy = RAM_AIR.with_(fill_time=fill)
    jumps = {
        fidelity: Jump(
            canopy=canopy,
            altitude=2000.0,
            deploy_time=20.0,
            duration=math.inf,
            drag_law="vector",
            numerics=Numerics(fidelity=fidelity),
        )
        for fidelity in ("fast", "accurate")
    }
    fast, accurate = simulate(jumps["fast"]), simulate(jumps["accurate"])
    assert fast.landing is not None
    assert accurate.landing is not None
    t, x, *_ = reference_glide(jumps["fast"], _numbers(RAM_AIR), ((0.0, 0.0),), fill)
    # fast's contract: 1 mm of accurate and 1 cm of scipy (the Validation page)
    assert abs(fast.landing.x - accurate.landing.x) < 1e-3
    assert abs(fast.landing.t - accurate.landing.t) < 1e-3
    assert abs(fast.landing.x - x) < 1e-2
    assert abs(fast.landing.t - t) < 1e-2


@pytest.mark.slow
def test_jump_in_isa_and_a_wind_table_agrees_with_scipy():
    table = WindTable(altitude=(0.0, 800.0, 1500.0, 3000.0), wind_x=(1.0, 4.0, 6.0, 8.0), wind_z=(-2.0, 0.0, 3.0, 3.0))
    canopy = RAM_AIR.with_(heading_programme=((0.0, 30.0), (20.0, 30.0), (24.0, 210.0)))
    jump = Jump(
        canopy=canopy,
        altitude=2500.0,
        ground_elevation=300.0,
        deploy_time=12.0,
        duration=math.inf,
        drag_law="vector",
        wind_table=table,
        atmosphere="isa",
    )
    result = simulate(jump)
    t, x, z, *_ = reference_glide(jump, _numbers(canopy), canopy.heading_programme, canopy.fill_time)
    assert result.landing is not None
    assert_allclose(result.landing.t, t, atol=1e-3)
    assert_allclose(result.landing.x, x, atol=5e-3)
    assert_allclose(result.landing.z, z, atol=5e-3)


def test_steady_glide_is_the_trim_point_scaled_by_mass_gravity_and_density():
    heavy = 100.0
    canopy = RAM_AIR.with_(heading_programme=40.0)
    jump = Jump(
        canopy=canopy,
        mass=heavy,
        altitude=700.0,
        deploy_time=5.0,
        duration=math.inf,
        drag_law="vector",
        air_density=1.0,
    )
    result = simulate(jump)
    scale = math.sqrt(heavy * jump.gravity * canopy.reference_density / (canopy.reference_mass * G0 * 1.0))
    # the glide's slow oscillation after the opening has decayed below 1e-6 m/s after 90 s (measured)
    steady = result.t > result.deploy.t + 90.0
    psi = math.radians(40.0)
    assert_allclose(result.vx[steady], scale * canopy.airspeed * math.cos(psi), atol=1e-6)
    assert_allclose(result.vz[steady], scale * canopy.airspeed * math.sin(psi), atol=1e-6)
    assert_allclose(result.vy[steady], -scale * canopy.sink_rate, atol=1e-6)


def test_a_jump_with_a_gliding_canopy_round_trips_through_its_flat_parameters():
    jump = Jump(glide_canopy={"preset": "mc6", "heading_programme": [[0, 0], [10, 90]]}, drag_law="vector")
    assert isinstance(jump.canopy, GlideCanopy)
    assert jump.flat["drag_open"] is None
    data = jump.to_dict()
    assert data["glide_canopy"]["heading_programme"] == [[0.0, 0.0], [10.0, 90.0]]
    assert Jump.from_dict(data) == jump
    round_again = jump.with_(drag_open=10.0)
    assert round_again.flat["glide_canopy"] is None


def test_scenario_glide_canopy_replaces_the_round_canopy(tmp_path):
    from paratrooper.scenario.file import load_jump, to_toml

    path = tmp_path / "glide.toml"
    path.write_text('drag_law = "vector"\nglide_canopy = "ram-air"\n')
    jump = load_jump(path)
    assert jump.canopy == RAM_AIR
    again = tmp_path / "again.toml"
    again.write_text(to_toml(jump))
    assert load_jump(again) == jump


@pytest.mark.parametrize(
    ("flat", "parameter"),
    [
        ({"glide_canopy": "mc6"}, "drag_law"),
        ({"glide_canopy": "mc6", "drag_law": "vector", "drag_open": 10.0}, "glide_canopy"),
        ({"glide_canopy": "mc6", "drag_law": "vector", "fill_time": -2.0}, "fill_time"),
        ({"glide_canopy": "parafoil", "drag_law": "vector"}, "glide_canopy"),
        ({"glide_canopy": {"preset": "mc6", "span": 3.0}, "drag_law": "vector"}, "glide_canopy.span"),
        ({"glide_canopy": {"airspeed": 10.0}, "drag_law": "vector"}, "glide_canopy.glide_ratio"),
        ({"glide_canopy": {"preset": "mc6", "glide_ratio": 0.0}, "drag_law": "vector"}, "glide_canopy.glide_ratio"),
        ({"glide_canopy": {"preset": "mc6", "airspeed": -1.0}, "drag_law": "vector"}, "glide_canopy.airspeed"),
        ({"glide_canopy": {"preset": "mc6", "max_turn_rate": 0.0}, "drag_law": "vector"}, "glide_canopy.max_turn_rate"),
        (
            {"glide_canopy": {"preset": "mc6", "heading_programme": [[0, 0], [1, 90]]}, "drag_law": "vector"},
            "glide_canopy.heading_programme",
        ),
    ],
)
def test_bad_gliding_jumps_name_the_parameter(flat, parameter):
    with pytest.raises(ParameterError) as info:
        Jump(**flat)
    assert info.value.parameter == parameter
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("programme", "message"),
    [
        ([[0, 0], [10, 90], [5, 0]], "increasing"),
        ([[1.0, 2.0, 3.0]], "rows"),
        ("north", "rows"),
        ([[0, 0], [1, 200]], "more than the canopy's max_turn_rate"),
        (float("nan"), "finite"),
    ],
)
def test_bad_heading_programmes_are_refused(programme, message):
    with pytest.raises(ParameterError) as info:
        MC6.with_(heading_programme=programme)
    assert info.value.parameter == "heading_programme"
    assert message in info.value.message


def test_a_programme_at_the_turn_rate_to_an_optimisers_tolerance_is_flown():
    # measured before: the guidance's own programme, 2.5e-8 over the MC-6's 72 degrees/s, was refused
    rate = MC6.max_turn_rate
    at_tolerance = MC6.with_(heading_programme=[[0.0, 0.0], [1.0, rate * (1.0 + 2.5e-8)]])
    assert at_tolerance.heading_programme[-1][1] == pytest.approx(rate)
    with pytest.raises(ParameterError, match="more than the canopy's max_turn_rate"):
        MC6.with_(heading_programme=[[0.0, 0.0], [1.0, rate * (1.0 + 1e-5)]])


def test_uniform_wind_adds_to_the_trim_velocity():
    jump = Jump(
        canopy=MC6, altitude=800.0, deploy_time=3.0, duration=math.inf, drag_law="vector", wind=UniformWind(2.0, 1.5)
    )
    result = simulate(jump)
    steady = result.t > result.deploy.t + 30.0
    scale = math.sqrt(jump.jumper.mass * jump.gravity / (MC6.reference_mass * G0))
    assert_allclose(result.vx[steady], scale * MC6.airspeed + 2.0, atol=1e-6)
    assert_allclose(result.vz[steady], 1.5, atol=1e-6)


@pytest.mark.slow
def test_optimised_programme_flown_by_the_runner_agrees_with_scipy():
    from paratrooper.gekko.guide import Flight, guide

    jump = Jump(
        canopy=MC6, altitude=1000.0, deploy_time=5.0, duration=math.inf, drag_law="vector", wind_x=3.0, wind_z=-1.0
    )
    nominal = simulate(jump)
    # the guidance starts under the flying canopy: at full inflation, a row the runner keeps
    i = int(np.argmin(np.abs(nominal.t - (nominal.deploy.t + MC6.fill_time))))
    loaded = MC6.loaded(jump.jumper.mass, jump.gravity)
    flight = Flight.opening(loaded, nominal.y[i], wind=jump.wind, start=(nominal.x[i], nominal.z[i]))
    optimised = guide(flight, (300.0, 400.0))
    programme = optimised.programme()
    flown = simulate(jump.with_(canopy=MC6.with_(heading_programme=programme)))
    t, x, z, *_ = reference_glide(jump, _numbers(MC6), programme, MC6.fill_time)
    assert flown.landing is not None
    assert_allclose(flown.landing.t, t, atol=1e-3)
    assert_allclose(flown.landing.x, x, atol=2e-3)
    assert_allclose(flown.landing.z, z, atol=2e-3)


def test_the_example_scenario_is_a_gliding_jump():
    from pathlib import Path

    from paratrooper.scenario.file import load_jump

    jump = load_jump(Path(__file__).resolve().parent.parent / "examples" / "glide.toml")
    assert isinstance(jump.canopy, GlideCanopy)
    assert jump.canopy.heading_programme[1] == (10.0, 180.0)
    assert jump.flat["deploy_altitude"] == 1000.0


@pytest.mark.parametrize(
    ("canopy", "mass"),
    [("ram-air", 999.9), ("ram-air", 1000.0), (GlideCanopy(10.0, 2.5, 20.0, reference_mass=0.01), 120.0)],
    ids=["ram-air at 999.9 kg", "ram-air at 1000 kg", "a 0.01 kg reference mass at 120 kg"],
)
def test_a_canopy_loaded_past_its_limits_is_refused_when_the_jump_is_made(canopy, mass):
    # measured before: the jump was simulated, then summary() and to_json() raised reference_mass or airspeed
    with pytest.raises(ParameterError) as info:
        Jump(glide_canopy=canopy, drag_law="vector", deploy_altitude=1000.0, deploy_time=None, mass=mass)
    assert info.value.parameter == "mass"


def test_a_loaded_canopys_refusal_says_the_masses_the_canopy_flies():
    # measured before: "reference_mass: ... <= 1000 [kg], got 1000.24", a key the user never typed, g-scaled
    with pytest.raises(ParameterError) as info:
        Jump(glide_canopy="ram-air", drag_law="vector", deploy_altitude=1000.0, deploy_time=None, mass=999.9)
    assert "to 999.6 kg for the glide canopy 'ram-air'" in info.value.message


def test_the_results_steady_descent_refuses_the_mass_as_the_jump_does():
    # the export's check (steady_descent) and the Jump's are the one loaded(): they cannot disagree
    with pytest.raises(ParameterError) as info:
        RAM_AIR.steady_descent(999.9, 9.81, 1.225)
    assert info.value.parameter == "mass"


def test_a_canopy_loaded_to_its_limit_is_a_jump():
    # the bound said is one the jump takes
    jump = Jump(glide_canopy="ram-air", drag_law="vector", deploy_altitude=1000.0, deploy_time=None, mass=999.6)
    assert jump.jumper.mass == 999.6


def test_a_gliding_canopy_keeps_its_heading_table_read_only_and_out_of_its_pickle():
    # the table is kept on first use (scipy's flights read it at every evaluation of their rates)
    import pickle

    from paratrooper.physics.glide import RAM_AIR

    canopy = RAM_AIR.with_(heading_programme=[[0.0, 10.0], [5.0, 40.0]])
    before = pickle.dumps(canopy)
    table = canopy.heading
    assert pickle.dumps(canopy) == before
    with pytest.raises(ValueError, match="read-only"):
        table[0, 1] = 0.0
    assert_allclose(canopy.heading, [[0.0, 10.0], [5.0, 40.0]])
