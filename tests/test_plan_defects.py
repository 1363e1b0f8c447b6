"""A plan's inputs and its dispersion's landings: hard landings, drop-zone rings, the airspeed, the seed and the members.

The landing speeds expected are the lumped drag law's own closed form, not
the package's: with a drag ``c·v²`` [N] on a mass ``m`` [kg] falling in
gravity ``g``, ``d(v²)/dh = 2g − (2c/m)·v²`` downward, so over a height
``h`` the square of the speed relaxes toward the terminal ``m·g/c`` as
``v² = v_t² + (v₀² − v_t²)·exp(−2c·h/m)``.
"""

import dataclasses
import json
import math
from datetime import datetime

import numpy as np
import pytest

import paratrooper.gekko.simulation as simulation
from paratrooper import REPORT_JUMP, ParameterError
from paratrooper.io.geo import GeoPoint, read_polygon
from paratrooper.planning.dispersion import run_dispersion
from paratrooper.planning.footprint import STATUSES, statistics
from paratrooper.planning.plan import DropZone, Sampling, plan_drop
from paratrooper.planning.uncertainty import Choice, Normal, Uniform
from paratrooper.scenario.results import LANDING_SPEED_RATIO
from paratrooper.validation import MAX_SEED

TARGET = GeoPoint(45.0, 7.0)
#: A free fall from 1500 m to a pull at 1000 m, in calm air of constant density, under the vector drag law.
BASE = dataclasses.replace(
    REPORT_JUMP,
    drag_law="vector",
    duration=math.inf,
    altitude=1500.0,
    deploy_time=None,
    deploy_altitude=1000.0,
    name="plan defects",
)
#: A pull so low (2 m) that an instant opening cannot slow the jumper to the canopy's descent.
LOW_PULL = 2.0


def terminal(c: float, jump=BASE) -> float:
    """The terminal speed [m/s] of a drag ``c·v²`` on the jump's mass, ``sqrt(m·g/c)``."""
    return math.sqrt(jump.flat["mass"] * jump.flat["gravity"] / c)


def after_opening(height: float, jump=BASE) -> float:
    """The speed [m/s] at the ground of a jumper at free-fall terminal speed whose canopy opens at once `height` up."""
    flat = jump.flat
    v0, vt = terminal(flat["drag_freefall"]), terminal(flat["drag_open"])
    decay = math.exp(-2.0 * flat["drag_open"] * height / flat["mass"])
    return math.sqrt(vt**2 + (v0**2 - vt**2) * decay)


def hard(speeds: np.ndarray) -> np.ndarray:
    """The samples whose landing is faster than the package's threshold times the canopy's steady descent."""
    return np.asarray(speeds) > LANDING_SPEED_RATIO * terminal(BASE.flat["drag_open"])


@pytest.fixture(scope="module")
def mixed_plan():
    """A plan whose pull height is drawn from a normal one and one too low to land under."""
    return plan_drop(
        BASE,
        TARGET,
        0.0,
        drop_zone=DropZone(radius=2000.0),
        uncertainty={"deploy_altitude": Choice((1000.0, LOW_PULL))},
        samples=8,
        seed=1,
    )


def test_the_low_pulls_land_at_the_closed_form_speed(mixed_plan):
    d = mixed_plan.dispersion
    speeds = d.outputs["landing_speed"]
    low = d.inputs["deploy_altitude"] == LOW_PULL
    assert low.any()
    assert (~low).any()
    # 49 m/s: 5.5 times the canopy's 8.86 m/s (the added mass and the fall's last metres make the difference)
    assert speeds[low] == pytest.approx(after_opening(LOW_PULL), rel=0.02)
    assert speeds[~low] == pytest.approx(terminal(BASE.flat["drag_open"]), rel=0.02)


def test_a_hard_landing_is_a_sample_status_of_its_own(mixed_plan):
    d = mixed_plan.dispersion
    expected = hard(d.outputs["landing_speed"])
    assert "hard landing" in STATUSES
    assert list(d.status[expected]) == ["hard landing"] * int(expected.sum())
    assert list(d.status[~expected]) == ["ok"] * int((~expected).sum())
    for i in np.flatnonzero(expected):
        assert "opened too low" in d.errors[int(i)]
    stats = statistics(d)
    assert stats["counts"]["hard landing"] == int(expected.sum())
    assert stats["counts"]["ok"] == int((~expected).sum())
    # the footprint is of the landings under the canopy alone
    assert stats["landing_speed"]["max"] <= LANDING_SPEED_RATIO * terminal(BASE.flat["drag_open"])


def test_a_hard_landing_is_a_miss_of_the_drop_zone_and_warned_of(mixed_plan):
    d = mixed_plan.dispersion
    expected = int(hard(d.outputs["landing_speed"]).sum())
    assert expected == 5
    (jumper,) = mixed_plan.jumpers
    # every sample lands within 2 km of the target: the hits are the soft landings, of all 8 samples
    assert (jumper.probability.hits, jumper.probability.n) == (8 - expected, 8)
    data = json.loads(json.dumps(mixed_plan.to_dict()))
    assert data["dispersion"]["counts"]["hard landing"] == expected
    assert data["dispersion"]["counts"]["ok"] == 8 - expected
    (line,) = [w for w in mixed_plan.warnings if "hard landing" in w]
    assert f"{expected} of 8 samples" in line
    assert "outside the drop zone" in line
    assert data["warnings"] == list(mixed_plan.warnings)


def test_the_nominal_and_a_sample_follow_one_rule():
    # the same jump as the nominal is refused (simulate_to_ground); as a sample it is a hard landing
    with pytest.raises(ParameterError, match="opens too low to land under") as caught:
        plan_drop(BASE.with_(deploy_altitude=LOW_PULL), TARGET, 0.0)
    assert caught.value.parameter == "deploy_altitude"
    result = run_dispersion(BASE, {"deploy_altitude": Uniform(1.0, 5.0)}, 4, 3, fidelity="fast")
    speeds = result.outputs["landing_speed"]
    assert hard(speeds).all()  # 35 to 52 m/s, each faster than the threshold
    for h, v in zip(result.inputs["deploy_altitude"], speeds, strict=True):
        assert v == pytest.approx(after_opening(float(h)), rel=0.03)
    assert list(result.status) == ["hard landing"] * 4
    assert not result.ok.any()
    assert statistics(result)["landing"] is None


def test_an_ordinary_dispersion_has_no_hard_landing():
    result = run_dispersion(BASE, {"mass": Normal(80.0, 5.0)}, 3, 7, fidelity="fast")
    assert not hard(result.outputs["landing_speed"]).any()
    assert list(result.status) == ["ok"] * 3
    assert statistics(result)["counts"]["hard landing"] == 0


# --- drop-zone polygons ---------------------------------------------------------------------


#: Rings no one lands in: a point given three times, three points on a meridian, and a bow-tie.
DEGENERATE = {
    "one point": (TARGET, TARGET, TARGET),
    "collinear": (GeoPoint(44.99, 7.0), TARGET, GeoPoint(45.01, 7.0)),
    "bow-tie": (GeoPoint(44.99, 6.99), GeoPoint(45.01, 7.01), GeoPoint(45.01, 6.99), GeoPoint(44.99, 7.01)),
}


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_a_degenerate_polygon_is_refused_as_a_file_ring_is(name, tmp_path):
    points = DEGENERATE[name]
    ring = [[p.lon, p.lat] for p in points]
    path = tmp_path / "zone.geojson"
    path.write_text(json.dumps({"type": "Polygon", "coordinates": [[*ring, ring[0]]]}))
    with pytest.raises(ParameterError) as from_file:
        read_polygon(path)
    with pytest.raises(ParameterError) as given:
        DropZone(polygon=points)
    assert given.value.parameter == "dz_polygon"
    # the same rule: the same reason after where the ring came from
    assert given.value.message.split(": ", 1)[1] == from_file.value.message.split(": ", 1)[1]


def test_a_proper_polygon_is_taken_as_given():
    square = (GeoPoint(44.99, 6.99), GeoPoint(45.01, 6.99), GeoPoint(45.01, 7.01), GeoPoint(44.99, 7.01))
    assert DropZone(polygon=square).polygon == square
    assert DropZone(polygon=[*square, square[0]]).polygon == (*square, square[0])


# --- a plan's own inputs, refused before any solve --------------------------------------------


@pytest.fixture
def no_solve(monkeypatch):
    """Fail the test if a jump is simulated: every refusal here comes first."""

    def refuse(*args, **kwargs):
        raise AssertionError("a jump was simulated before the inputs were checked")

    monkeypatch.setattr(simulation, "simulate", refuse)


@pytest.mark.parametrize("airspeed", [-1, 0, True, 1e9, math.nan, "45"])
def test_the_airspeed_is_checked(airspeed, no_solve):
    with pytest.raises(ParameterError, match=r"<= 400 \[m/s\]") as caught:
        plan_drop(BASE, TARGET, 0.0, airspeed=airspeed)
    assert caught.value.parameter == "airspeed"


def test_the_airspeed_is_reported_as_a_number():
    assert plan_drop(BASE, TARGET, 0.0, airspeed=45).to_dict()["aircraft"]["airspeed"] == 45.0


@pytest.mark.parametrize("seed", ["x", -1, 1.5, MAX_SEED + 1, True])
@pytest.mark.parametrize("zone", [False, True])
def test_a_bad_seed_is_named_seed(seed, zone, no_solve):
    sampling = {"drop_zone": DropZone(radius=300.0), "uncertainty": {"mass": Normal(80.0, 5.0)}} if zone else {}
    with pytest.raises(ParameterError, match=f"from 0 to {MAX_SEED}") as caught:
        plan_drop(BASE, TARGET, 0.0, seed=seed, samples=4, **sampling)
    assert caught.value.parameter == "seed"
    with pytest.raises(ParameterError) as record:
        Sampling(seed=seed)
    assert record.value.parameter == "seed"


def test_a_good_seed_is_taken():
    assert Sampling(seed=0).seed == 0
    generator = np.random.default_rng(1)
    assert Sampling(seed=generator).seed is generator


@pytest.mark.parametrize(
    ("members", "parameter"),
    [([1], "members"), ({1.5: {}}, "members"), ({1: 3}, "members[1]"), ({1: {"nope": 1.0}}, "members[1]")],
)
def test_bad_members_are_refused_without_a_dispersion(members, parameter, no_solve):
    with pytest.raises(ParameterError) as caught:
        plan_drop(BASE, TARGET, 0.0, members=members)
    assert caught.value.parameter == parameter


def test_the_dispersion_command_says_how_many_samples_hit_the_ground_under_a_canopy_opened_too_low(capsys):
    from paratrooper.cli.main import main

    argv = [
        "dispersion",
        "--vary",
        "deploy-altitude=uniform:5:20",
        "--samples",
        "4",
        "--seed",
        "1",
        "--fidelity",
        "fast",
    ]
    assert main(argv) == 1
    out = capsys.readouterr().out
    assert "warning: 4 hit the ground under a canopy opened too low to slow them" in out


@pytest.mark.parametrize("zone", [None, 500.0], ids=["no drop zone", "a drop zone"])
def test_a_drawn_wind_over_a_wind_table_is_refused_before_the_nominal_solve(monkeypatch, zone):
    # measured before: without a drop zone the drop was planned in calm air (drift 0), with one refused after the
    # nominal's solve
    import paratrooper.planning.plan as plan_module
    from paratrooper.physics.wind import WindTable
    from paratrooper.planning.uncertainty import Normal

    def no_solve(*args, **kwargs):
        raise AssertionError("solved")

    monkeypatch.setattr(plan_module, "simulate_to_ground", no_solve)
    jump = dataclasses.replace(
        REPORT_JUMP, drag_law="vector", wind_table=WindTable((0.0, 5000.0), (5.0, 10.0), (0.0, 0.0))
    )
    drop_zone = None if zone is None else plan_module.DropZone(radius=zone)
    with pytest.raises(ParameterError, match="the jump's wind_table gives the wind"):
        plan_module.plan_drop(
            jump, GeoPoint(45.0, 7.0), 30.0, uncertainty={"wind_x": Normal(0.0, 2.0)}, drop_zone=drop_zone
        )


@pytest.mark.parametrize("offset", [(1e-3, 5e-4), (0.02, 0.0), (3.0, -4.0), (80_000.0, 60_000.0)])
def test_a_release_point_puts_the_offset_on_the_target_from_a_millimetre_to_100_km(offset):
    # measured before: a throw of millimetres (an aircraft at 1 mm/s) was refused as a release point "at or past
    # the pole"; checked here with geographiclib's own geodesic from the point found
    from geographiclib.geodesic import Geodesic

    from paratrooper.planning.plan import MISS_ACROSS, find_carp

    target, heading = GeoPoint(45.0, 7.0), 10.0
    point = find_carp(target, heading, offset)
    wanted = heading + math.degrees(math.atan2(offset[1], offset[0]))
    flown = Geodesic.WGS84.Direct(point.lat, point.lon, wanted, math.hypot(*offset))
    miss = Geodesic.WGS84.Inverse(flown["lat2"], flown["lon2"], target.lat, target.lon)["s12"]
    assert miss < MISS_ACROSS


def test_a_drop_zone_of_pairs_is_told_to_give_geopoints_not_that_it_has_too_few():
    from paratrooper.planning.plan import DropZone

    with pytest.raises(ParameterError, match=r"^dz_polygon: must be a list of GeoPoint\(lat, lon\), got a point tuple"):
        DropZone(polygon=[(45.0, 7.0), (45.0, 7.01), (45.01, 7.01)])


@pytest.mark.parametrize(
    ("times", "message"),
    [
        ([], "must hold at least one time"),
        ("2020-02-22T06:00Z", "must be a list"),
        # each planned before: 'yesterday' was in the sweep's JSON and its figure failed on it, 5 an AttributeError
        (["2020-02-22T06:00Z", "yesterday"], "must be an ISO 8601 time such as 2020-02-22T06:00Z, got 'yesterday'"),
        (["2020-02-22T06:00Z", 5], r"must be an ISO 8601 time \(a str\) such as 2020-02-22T06:00Z, got 5"),
        (
            ["2020-02-22T06:00Z", datetime(2020, 2, 22, 6)],
            r"must be an ISO 8601 time \(a str\) such as .*, got datetime",
        ),
    ],
)
def test_a_sweep_of_no_times_is_refused(times, message):
    # measured before: plan_sweep([]) returned an empty sweep without a word; a string was swept letter by letter
    from paratrooper.planning.plan import plan_sweep

    def unplanned(time):
        raise AssertionError("a time was planned before the times were checked")

    with pytest.raises(ParameterError, match=f"^times: {message}"):
        plan_sweep(times, unplanned, GeoPoint(45.0, 7.0), 30.0)


@pytest.mark.parametrize("given", [5, None, (REPORT_JUMP,)], ids=["a number", "None", "a 1-tuple"])
def test_a_sweeps_jump_at_that_gives_no_pair_is_named(given):
    # measured before: "cannot unpack non-iterable int object", naming neither jump_at nor the time
    from paratrooper.planning.plan import plan_sweep

    with pytest.raises(TypeError, match=r"^jump_at\('2020-02-22T06:00Z'\) must give a pair \(jump, members\), got "):
        plan_sweep(["2020-02-22T06:00Z"], lambda time: given, GeoPoint(45.0, 7.0), 30.0)


@pytest.mark.parametrize(
    ("given", "error", "message"),
    [
        ((None, None), TypeError, "jump_at('2020-02-22T06:00Z')[0] must be a paratrooper.Jump, got None"),
        ((REPORT_JUMP, 5), ParameterError, "jump_at('2020-02-22T06:00Z')[1]: must be a mapping of member numbers"),
        (
            (REPORT_JUMP, None, 1),
            TypeError,
            "jump_at('2020-02-22T06:00Z') must give a pair (jump, members), got a tuple of 3",
        ),
    ],
    ids=["no jump", "members a number", "a 3-tuple"],
)
def test_what_a_sweeps_jump_at_gives_is_named_as_its_own(given, error, message):
    # measured before: "jump must be a paratrooper.Jump", "members: must be a mapping": no parameters of the sweep
    from paratrooper.planning.plan import plan_sweep

    with pytest.raises(error) as info:
        plan_sweep(["2020-02-22T06:00Z"], lambda time: given, GeoPoint(45.0, 7.0), 30.0)
    assert str(info.value).startswith(message)


def test_a_least_probability_without_a_drop_zone_is_refused_before_any_solve(monkeypatch):
    # measured before: the plan's checks were (): the go/no-go limit was dropped without a word
    from paratrooper.planning import plan as planning

    def unsolved(*args, **kwargs):
        raise AssertionError("solved before the limit was checked")

    monkeypatch.setattr(planning, "simulate_to_ground", unsolved)
    with pytest.raises(ParameterError) as info:
        planning.plan_drop(REPORT_JUMP, GeoPoint(45.0, 7.0), 30.0, min_probability=0.5)
    assert str(info.value) == "min_probability: limits the drop-zone probability: give drop_zone and uncertainty"


@pytest.mark.parametrize(
    ("jump", "count", "message"),
    [
        (REPORT_JUMP, 12, "reachable_area: needs a gliding canopy"),
        (None, 2, "reachable_area: must be"),
    ],
    ids=["round canopy", "too few directions"],
)
def test_a_reachable_area_the_jump_cannot_have_is_refused_before_any_solve(monkeypatch, jump, count, message):
    # measured before: refused after the nominal's solve and its still-air twin's (1 to 4 s)
    from paratrooper.physics.glide import MC6
    from paratrooper.planning import plan as planning

    def unsolved(*args, **kwargs):
        raise AssertionError("solved before the reachable area was checked")

    monkeypatch.setattr(planning, "simulate_to_ground", unsolved)
    jump = jump if jump is not None else REPORT_JUMP.with_(canopy=MC6, drag_law="vector", deploy_time=10.0)
    with pytest.raises(ParameterError, match=f"^{message}"):
        planning.plan_drop(jump, GeoPoint(45.0, 7.0), 30.0, reachable_area=count)
