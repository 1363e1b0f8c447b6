"""Guidance of a gliding canopy (IMODE 6) against exact answers and an independent scipy integration.

The exact answers are the test's own:

* in calm air with a constant sink, the longest glide is the height times
  the glide ratio;
* the farthest flight in a direction ``θ`` off the opening heading turns at
  the full rate ``r`` toward it and flies straight: its landing projects
  ``(V/r)·sin θ + V·(T − θ/r)`` on the direction (the support function of
  the reachable area), and the same programme on the solve's own grid
  (constant turn rate over each element) gives a lower bound;
* in a uniform wind ``w`` the reachable area without a turn-rate limit is
  the disc of radius ``V·T`` about the opening point drifted by ``w·T``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError, SolveError
from paratrooper.gekko import guide as guidance
from paratrooper.gekko.guide import AreaOptions, Flight, farthest, fly, guide, reachable_area
from paratrooper.physics.glide import MC6, RAM_AIR
from paratrooper.physics.wind import UniformWind, WindTable
from paratrooper.scenario.jump import Jump

V, S, R = MC6.airspeed, MC6.sink_rate, MC6.turn_rate
H = 1000.0
T = H / S
WIND = UniformWind(3.0, -1.0)


def support(theta: float, v: float = V, r: float = R, t: float = T) -> float:
    """Projection on direction θ (0 to π) of the landing of turn-at-full-rate-then-straight, in calm air."""
    return v / r * math.sin(theta) + v * (t - theta / r)


def support_point(theta: float, v: float = V, r: float = R, t: float = T) -> np.ndarray:
    """Landing point of that flight, relative to the drifted opening point (turning toward +z)."""
    turn = theta / r
    arc = v / r * np.array([math.sin(theta), 1.0 - math.cos(theta)])
    return arc + v * (t - turn) * np.array([math.cos(theta), math.sin(theta)])


def grid_lower_bound(grid: np.ndarray, theta: float, v: float = V, r: float = R) -> float:
    """The same flight with the turn rate constant over each element of `grid`: a feasible programme."""
    total, psi = 0.0, 0.0
    for dt in np.diff(grid):
        new = psi + min(r * dt, theta - psi)
        a, b = psi - theta, new - theta
        total += v * dt * ((math.sin(b) - math.sin(a)) / (b - a) if b != a else math.cos(a))
        psi = new
    return total


def test_longest_glide_in_calm_air_is_height_times_glide_ratio():
    result = farthest(Flight.opening(MC6, H), 0.0)
    assert_allclose(result.landing.x, H * MC6.glide_ratio, atol=1e-3)
    assert_allclose(result.landing.z, 0.0, atol=1e-3)
    # the landing time is the dynamic model's end carried to the ground (gekko/guide.py): measured
    # 1.5e-8 from H/s, the GEKKO solve's own error on the altitude (1.5e-5 m after 199 s)
    assert_allclose(result.landing.t, T, rtol=1e-7)
    assert_allclose(result.landing.y, 0.0, atol=1e-3)


@pytest.mark.parametrize("programme", [400.0, pytest.param([[0.0, -320.0], [5.0, -320.0]], marks=pytest.mark.slow)])
def test_a_straight_flight_in_calm_air_lands_height_times_glide_ratio_along_its_heading(programme):
    # measured before: a programme starting past 360 degrees was refused as the flight's open_heading
    height = 300.0
    result = fly(Flight.opening(MC6, height), programme)
    theta = math.radians(40.0)
    assert_allclose(result.landing.x, height * MC6.glide_ratio * math.cos(theta), atol=1e-3)
    assert_allclose(result.landing.z, height * MC6.glide_ratio * math.sin(theta), atol=1e-3)


@pytest.mark.parametrize("heading", [math.nan, 400.0])
def test_a_bad_opening_heading_is_named_by_its_keyword(heading):
    # measured before: "open_heading: must be ...", the scenario schema's name, which no keyword here has
    with pytest.raises(ParameterError) as info:
        Flight.opening(MC6, 1000.0, heading=heading)
    assert info.value.parameter == "heading"


@pytest.mark.parametrize("programme", [math.nan, [[0.0, 0.0], [0.1, 90.0]], []])
def test_a_bad_programme_to_fly_is_named_by_its_keyword(programme):
    # measured before: "heading_programme: ...", the canopy's field, which fly's keyword is not
    with pytest.raises(ParameterError) as info:
        fly(Flight.opening(MC6, 300.0), programme)
    assert info.value.parameter == "programme"


def test_a_malformed_programme_is_refused_with_what_was_given():
    with pytest.raises(ParameterError, match=r", got \[\]$"):
        fly(Flight.opening(MC6, 300.0), [])


@pytest.mark.slow
@pytest.mark.parametrize("degrees", [30.0, 90.0, 180.0])
def test_farthest_flight_against_turn_then_straight(degrees):
    theta = math.radians(degrees)
    result = farthest(Flight.opening(MC6, H), degrees)
    reach = result.landing.x * math.cos(theta) + result.landing.z * math.sin(theta)
    assert reach <= support(theta) + 1e-3
    assert reach >= grid_lower_bound(result.t, theta) - 1e-3


@pytest.mark.slow
def test_a_ram_air_canopys_farthest_flight_straight_behind_turns_then_flies_straight():
    # its first solve stopped at the heading bound 45 deg ahead, 2527 m short: a stationary point
    v, r, t = RAM_AIR.airspeed, RAM_AIR.turn_rate, 500.0 / RAM_AIR.sink_rate
    result = farthest(Flight.opening(RAM_AIR, 500.0), 180.0)
    reach = -result.landing.x
    assert reach <= support(math.pi, v, r, t) + 1e-3
    assert reach >= grid_lower_bound(result.t, math.pi, v, r) - 1e-3


@pytest.mark.slow
def test_reachable_area_in_uniform_wind_is_the_drifted_circle():
    canopy = MC6.with_(max_turn_rate=720.0)  # a turn of 0.25 s: the circle's answer holds
    area = reachable_area(Flight.opening(canopy, H, wind=WIND), 12, workers=2)
    centre = np.array([3.0 * T, -1.0 * T])
    assert_allclose(area.centre, centre, rtol=1e-9)
    assert_allclose(area.air_distance, V * T, rtol=1e-9)
    offset = np.column_stack([area.x, area.z]) - centre
    radius = np.hypot(offset[:, 0], offset[:, 1])
    assert np.all(np.abs(radius / (V * T) - 1.0) < 0.01), radius / (V * T) - 1.0
    bearing = np.degrees(np.arctan2(offset[:, 1], offset[:, 0]))
    off = (bearing - area.directions + 180.0) % 360.0 - 180.0
    assert np.all(np.abs(off) < 0.5), off


@pytest.mark.slow
@pytest.mark.parametrize("target", [(100.0, -300.0), (-200.0, 300.0), (900.0, 500.0)])
def test_targets_inside_the_area_are_hit(target):
    result = guide(Flight.opening(MC6, H, wind=WIND), target)
    assert result.miss_distance < 1.0
    assert result.reachable
    assert_allclose(result.landing.y, 0.0, atol=1e-3)
    assert np.all(np.abs(result.turn_rate) <= MC6.max_turn_rate + 1e-6), np.abs(result.turn_rate).max()


@pytest.mark.slow
def test_target_straight_ahead_out_of_reach_gives_the_nearest_point():
    centre = np.array([3.0 * T, -T])
    target = centre + np.array([V * T + 500.0, 0.0])
    result = guide(Flight.opening(MC6, H, wind=WIND), tuple(target))
    assert not result.reachable
    assert_allclose(result.landing.x, centre[0] + V * T, atol=1e-3)
    assert_allclose(result.landing.z, centre[1], atol=1e-3)
    assert_allclose(result.miss_distance, 500.0, atol=1e-3)


@pytest.mark.slow
def test_target_out_of_reach_at_an_angle_gives_the_nearest_point():
    theta = math.radians(60.0)
    centre = np.array([3.0 * T, -T])
    nearest = centre + support_point(theta)
    target = nearest + 300.0 * np.array([math.cos(theta), math.sin(theta)])
    result = guide(Flight.opening(MC6, H, wind=WIND), tuple(target))
    assert not result.reachable
    landing = np.array([result.landing.x, result.landing.z])
    # the grid's constant rate over each element shortens the turn: a few centimetres
    assert np.hypot(*(landing - nearest)) < 0.05
    assert_allclose(result.miss_distance, 300.0, atol=0.05)


def _reference_landing(result, table: WindTable, ground: float) -> tuple[float, float, float]:
    """scipy's landing for the result's heading table, with the ICAO density (ambiance's: tests/test_reference.py) and the table read by numpy.

    The point mass under the canopy, written from MC-6's published numbers:
    drag ``c = ½ρ C_D S`` along the air-relative velocity ``u``, lift ``E c``
    across it in the heading's plane, the coordinated turn's side force
    ``m ψ̇ u_h`` and the weathervane ``−E c |u| u_n``, with ``C_D S`` the trim
    balance of the reference mass at standard gravity; started at the trim
    glide along the opening heading, in the air there.
    """
    from scipy.integrate import solve_ivp

    from tests.reference import icao_density

    programme = np.array(result.programme())
    v0, s0, rho0, m, g = MC6.airspeed, MC6.sink_rate, MC6.reference_density, MC6.reference_mass, 9.80665
    e, u0 = v0 / s0, math.hypot(v0, s0)
    cds = 2.0 * m * g * s0 / (rho0 * u0**3)

    def wind(y):
        return np.interp(y, table.altitude, table.wind_x), np.interp(y, table.altitude, table.wind_z)

    def rates(t, state):
        x, y, z, vx, vy, vz = state
        wx, wz = wind(y)
        ux, uz = vx - wx, vz - wz
        u = math.sqrt(ux * ux + vy * vy + uz * uz)
        c = 0.5 * icao_density(y) * cds
        psi = math.radians(np.interp(t, programme[:, 0], programme[:, 1]))
        k = min(max(np.searchsorted(programme[:, 0], t, side="right") - 1, 0), len(programme) - 2)
        r = math.radians((programme[k + 1, 1] - programme[k, 1]) / (programme[k + 1, 0] - programme[k, 0]))
        hx, hz = math.cos(psi), math.sin(psi)
        along, across = ux * hx + uz * hz, uz * hx - ux * hz
        side = m * r * along - e * c * u * across
        fx = -c * u * ux - e * c * u * vy * hx - side * hz
        fy = -c * u * vy + e * c * u * along
        fz = -c * u * uz - e * c * u * vy * hz + side * hx
        return [vx, vy, vz, fx / m, fy / m - g, fz / m]

    def ground_hit(t, state):
        return state[1] - ground

    ground_hit.terminal = True
    y0 = result.flight.open_altitude
    scale = math.sqrt(rho0 / icao_density(y0))
    wx, wz = wind(y0)
    state = [result.flight.start[0], y0, result.flight.start[1], v0 * scale + wx, -s0 * scale, wz]
    # piece by piece between the rows, where the turn rate changes
    rows = [float(t) for t in programme[1:, 0]] + [2.0 * result.t[-1]]
    t0 = 0.0
    for t1 in rows:
        sol = solve_ivp(rates, (t0, t1), state, method="DOP853", rtol=1e-11, atol=1e-9, events=ground_hit)
        if sol.t_events[0].size:
            x, _, z = sol.y_events[0][0][:3]
            return float(sol.t_events[0][0]), float(x), float(z)
        state, t0 = sol.y[:, -1], t1
    raise AssertionError("no landing")


@pytest.mark.slow
def test_optimised_flight_agrees_with_scipy_in_isa_and_a_wind_table():
    table = WindTable(altitude=(0.0, 800.0, 1500.0, 5000.0), wind_x=(1.0, 4.0, 6.0, 8.0), wind_z=(-2.0, 0.0, 3.0, 3.0))
    ground = 300.0
    jump = Jump(ground_elevation=ground, wind_table=table, drag_law="vector")
    flight = Flight.opening(MC6, H, ground_elevation=ground, wind=jump.wind, atmosphere="isa", final_approach=15.0)
    result = guide(flight, (-150.0, 250.0))
    t_land, x, z = _reference_landing(result, table, ground)
    assert_allclose(result.landing.t, t_land, atol=1e-3)
    assert_allclose(result.landing.x, x, atol=1e-2)
    assert_allclose(result.landing.z, z, atol=1e-2)


@pytest.mark.slow
def test_final_approach_flies_straight_into_the_wind():
    final = 30.0
    result = guide(Flight.opening(MC6, H, wind=WIND, final_approach=final), (600.0, -100.0))
    into_wind = math.degrees(math.atan2(1.0, -3.0))
    assert result.final_heading is not None
    assert_allclose((result.final_heading - into_wind + 180) % 360 - 180, 0.0, atol=1e-9)
    on_final = result.t >= result.t[-1] - final - 1e-9
    heading = (result.heading[on_final] - into_wind + 180.0) % 360.0 - 180.0
    # the turn rate may change inside the switch element at the gate: at most
    # the full rate over its width
    assert_allclose(heading, 0.0, atol=MC6.max_turn_rate * guidance.SWITCH_WIDTH)
    assert result.miss_distance < 1.0


@pytest.mark.slow
def test_roll_time_bounds_the_change_of_turn_rate():
    canopy = MC6.with_(roll_time=2.0)
    result = guide(Flight.opening(canopy, H), (-300.0, 200.0))
    steps = np.diff(result.t)
    change = np.abs(np.diff(result.turn_rate))
    allowed = MC6.max_turn_rate * steps.max() / canopy.roll_time
    assert np.all(change <= allowed + 1e-6), change.max()
    assert result.miss_distance < 1.0


@pytest.mark.slow
def test_release_region_is_the_target_minus_the_area():
    area = reachable_area(Flight.opening(RAM_AIR, 600.0, wind=WIND), 8, workers=2)
    target = (2000.0, 500.0)
    region = area.release_region(target)
    # from the opening point region[k], the flight of boundary point k lands on the target
    k = 3
    flight = Flight.opening(RAM_AIR, 600.0, wind=WIND, start=tuple(region[k]))
    result = guide(flight, target)
    assert result.miss_distance < 1.0


@pytest.mark.slow  # over 3 s on one core
def test_result_is_strict_json_with_the_documented_keys():
    result = guide(Flight.opening(RAM_AIR, 300.0), (400.0, 100.0))
    data = result.to_dict()
    text = json.dumps(data, allow_nan=False)
    assert set(json.loads(text)) >= {"reachable", "landing", "miss_distance", "heading"}
    assert set(data["landing"]) >= {"t", "x", "z"}
    assert data["heading"][0] == [0.0, 0.0]
    assert data["reachable"] is True


#: A reachable area drawn by hand: the square of half-side 100 m about the opening point.
SQUARE = guidance.ReachableArea(
    directions=np.radians([45.0, 135.0, 225.0, 315.0]),
    x=np.array([100.0, -100.0, -100.0, 100.0]),
    z=np.array([100.0, 100.0, -100.0, -100.0]),
    centre=(0.0, 0.0),
    air_distance=0.0,
    flights=(),
)


def test_a_hand_drawn_area_holds_its_inside_only():
    assert SQUARE.contains(50.0, -50.0)
    assert not SQUARE.contains(150.0, 0.0)
    assert not SQUARE.contains(2e6, 0.0)  # far off is outside, not out of a target's range
    assert SQUARE.contains(np.float64(1.0), np.float32(2.0))


@pytest.mark.parametrize(
    ("call", "parameter"),
    [
        (lambda: Flight.opening(MC6, 0.0), "open_altitude"),
        (lambda: Flight.opening(MC6, -20.0), "open_altitude"),
        (lambda: Flight.opening(MC6, float("inf")), "open_altitude"),
        (lambda: Flight.opening(MC6, 100.0, final_approach=-1.0), "final_approach"),
        (lambda: Flight.opening(MC6, 100.0, atmosphere="mars"), "atmosphere"),
        (lambda: Flight.opening(MC6, 100.0, start=(1.0,)), "start"),
        (lambda: Flight.opening(MC6, 100.0, wind=3.0), "wind"),
        (lambda: guide(Flight.opening(MC6, 100.0, final_approach=60.0), (0.0, 0.0)), "final_approach"),
        (lambda: guide(Flight.opening(MC6, 100.0), (0.0, "x")), "target"),
        (lambda: guide(Flight.opening(MC6, 100.0), (0.0, float("nan"))), "target"),
        (lambda: guide(Flight.opening(MC6, 100.0), (1.0, 2.0, 3.0)), "target"),
        (lambda: guide(Flight.opening("MC-6", 100.0), (0.0, 0.0)), "canopy"),
        (lambda: guide(100.0, (0.0, 0.0)), "flight"),
        (lambda: guide(Flight.opening(MC6, 100.0), (0.0, 0.0), step=0.0), "step"),
        (lambda: reachable_area(Flight.opening(MC6, 100.0), 2), "n"),
        (lambda: farthest(Flight.opening(MC6, 100.0), float("nan")), "direction"),
        (lambda: SQUARE.contains("a", 0.0), "x"),
        (lambda: SQUARE.contains(0.0, float("nan")), "z"),
    ],
)
def test_bad_input_names_the_parameter(call, parameter):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.parameter == parameter
    assert "\n" not in str(info.value)


def test_failed_solve_raises_a_short_error_and_leaves_no_folder():
    with pytest.raises(SolveError) as info:
        guide(Flight.opening(MC6, 300.0, wind=WIND, max_iter=1), (-200.0, 100.0))
    message = str(info.value)
    assert "\n" not in message
    assert len(message) < 300
    assert "iteration limit of 1 (max_iter)" in message  # the library's setting, not the option


def test_area_options_are_the_keywords_of_reachable_area():
    base = AreaOptions(n=12, workers=2)
    # a keyword (and n by position) replaces the record's field; the others stay
    assert AreaOptions.given(base, None, {"step": 1.5}) == AreaOptions(n=12, step=1.5, workers=2)
    assert AreaOptions.given(base, 8, {}) == AreaOptions(n=8, workers=2)
    assert AreaOptions.given(None, None, {}) == AreaOptions()
    # a name that is not an option is refused before any solve, as a call's unknown keyword is
    with pytest.raises(TypeError, match="directions"):
        reachable_area(Flight.opening(MC6, 300.0), directions=8)


@pytest.mark.parametrize(
    ("key", "value"), [("drag_law", "component"), ("duration", 10.0), ("name", "zzz"), ("numerics", "x")]
)
def test_a_flight_refuses_a_law_and_a_duration_it_does_not_choose(key, value):
    # a TypeError from inside: "Jump() got multiple values for keyword argument 'drag_law'"
    with pytest.raises(ParameterError, match=f"^{key}: is no flight's to choose: "):
        Flight.opening(MC6, 1000.0, **{key: value})


@pytest.mark.parametrize(
    ("key", "given"),
    [
        ("glide_canopy", {"glide_canopy": "ram-air"}),
        ("canopy_cd", {"canopy_diameter": 7.0, "canopy_cd": 0.8}),
        ("drag_open", {"drag_open": 5.0}),
    ],
)
def test_a_flight_refuses_a_second_canopy(key, given):
    # measured before: glide_canopy='mc6' over a 10-m/s GlideCanopy flew the MC-6 without a word; a round canopy
    # failed "jump: must be a Jump with a GlideCanopy, got Jump(...)"
    with pytest.raises(ParameterError, match=f"^{key}: is the canopy argument's to give"):
        Flight.opening(MC6, 1000.0, **given)


@pytest.mark.parametrize("key", ["altitude", "deploy_time"])
def test_a_flight_refuses_a_jumps_exit_and_trigger_by_name(key):
    # a TypeError from inside: "Jump() got multiple values for keyword argument 'altitude'"
    with pytest.raises(ParameterError, match=f"^{key}: is no flight's: a flight begins at its opening"):
        Flight.opening(MC6, 1000.0, **{key: 3000.0})


@pytest.mark.parametrize("velocity", [(1e9, -5.0, 0.0), (5.0, -401.0, 0.0), (0.0, 0.0, math.inf)])
def test_a_flight_refuses_an_opening_velocity_beyond_any_jumps(velocity):
    # measured before: (1e9, -5, 0) was taken, and fly ended "no solution within the iteration limit"
    with pytest.raises(ParameterError, match=r"^velocity: must be a finite number >= -400 and <= 400 \[m/s\]"):
        Flight.opening(MC6, 300.0, velocity=velocity)


def test_a_reachable_area_refuses_no_workers():
    # 0 was taken for one per core, which run_dispersion refuses
    with pytest.raises(ParameterError, match="^workers: must be a whole number from 1 to 1024, got 0"):
        reachable_area(Flight.opening(MC6, 300.0), 4, workers=0)


def test_a_flight_of_a_round_canopy_jump_asks_for_the_library_keyword():
    # measured before: "jump: needs a gliding canopy (glide_canopy, or --canopy mc6|ram-air|sport|glide)", a
    # command-line option told to a notebook user
    from paratrooper.gekko.guide import jump_flight
    from paratrooper.scenario.jump import REPORT_JUMP

    # the canopy is checked before the deploy point is read
    with pytest.raises(ParameterError, match=r"^jump: needs a gliding canopy: give the jump a glide_canopy \(mc6,"):
        jump_flight(REPORT_JUMP, None)


@pytest.mark.parametrize(
    "call",
    [
        lambda flight: guide(flight, (100.0, 0.0), step=1e-9),
        lambda flight: fly(flight, 0.0, step=0.1),
        lambda flight: farthest(flight, 0.0, step=0.1),
    ],
    ids=["guide", "fly", "farthest"],
)
def test_a_step_finer_than_the_grid_allows_is_refused_before_any_solve(call):
    # measured before: step=1e-9 was lengthened to 125 s/600 without a word, after 342 s of solves
    from paratrooper.physics.glide import GlideCanopy

    with pytest.raises(ParameterError) as info:
        call(Flight.opening(GlideCanopy(10.0, 2.5, 20.0), 500.0))
    assert info.value.parameter == "step"


def test_a_too_fine_step_says_the_least_step_for_the_flight():
    from paratrooper.physics.glide import GlideCanopy

    with pytest.raises(ParameterError) as info:
        fly(Flight.opening(GlideCanopy(10.0, 2.5, 20.0), 500.0), 0.0, step=0.1)
    # 500 m at 4 m/s: 125 s in at most 600 elements
    assert info.value.message.startswith("must be at least 0.209 s for the 125 s under canopy")


@pytest.mark.parametrize(
    ("roll", "final", "left", "most", "usable"), [(3.0, 190.0, 8.8, 172, 156), (20.0, 330.0, 5.5, 28, 0)]
)
def test_a_final_approach_a_roll_time_leaves_no_time_to_turn_into_is_refused_before_a_solve(
    roll, final, left, most, usable
):
    # measured before: "the solver found no solution (it did not converge)" after 40 s: the turn of 162 degrees
    # into the wind needs more than the grid's 1-rad elements turn less what rolling in and out at r/τ to the
    # elements' rate c loses, c²τ/r; at 20 s (a ram-air slowed to 5 deg/s) the roll takes all of it (it was "-72")
    from paratrooper import Flight, ParameterError, guide
    from paratrooper.physics.glide import MC6, PRESETS

    canopy = MC6 if roll == 3.0 else PRESETS["ram-air"].with_(max_turn_rate=5.0)
    flight = Flight.opening(canopy.with_(roll_time=roll), 1000.0, wind_x=3.0, wind_z=-1.0, final_approach=final)
    with pytest.raises(ParameterError) as refused:
        guide(flight, (300.0, 400.0))
    assert str(refused.value) == (
        f"final_approach: {final:g} s leaves {left} s before it to turn 162 degrees into the wind, and the canopy turns "
        f"at most {most} degrees in that time on the guidance's grid, {usable} of them after rolling in and out over "
        f"its {roll:g}-s roll time: give a shorter one"
    )


@pytest.mark.parametrize(("final", "left", "most"), [(196.5, 2.3, 152), (198.0, 0.8, 60)])
def test_a_final_approach_that_leaves_no_time_to_turn_into_the_wind_is_refused_before_a_solve(final, left, most):
    # measured before: "guidance of 'MC-6': the solver found no solution (it did not converge)" after 13 s and 75 s,
    # where 190 s answered not reachable. The turn of 162 degrees into the wind (3, -1) m/s from the opening's
    # heading 0 takes 2.25 s at MC-6's 72 degrees/s, and less than that on the guidance's grid of 1-rad elements
    from paratrooper import Flight, ParameterError, guide
    from paratrooper.physics.glide import MC6

    flight = Flight.opening(MC6, 1000.0, wind_x=3.0, wind_z=-1.0, final_approach=final)
    with pytest.raises(ParameterError) as refused:
        guide(flight, (300.0, 400.0))
    assert str(refused.value) == (
        f"final_approach: {final:g} s leaves {left} s before it to turn 162 degrees into the wind, and the canopy turns "
        f"at most {most} degrees in that time on the guidance's grid: give a shorter one"
    )
