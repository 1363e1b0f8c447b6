"""A load of mixed groups on one pass: throws against scipy, the separation rule, the exit order, bad input."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from paratrooper import Numerics, ParameterError
from paratrooper.cli import main
from paratrooper.io.geo import GeoPoint
from paratrooper.planning.load import WINGSUIT_BUILD, WINGSUIT_START, Group, Load, load_from_table, plan_load

from .jumps import day_jump
from .reference import freefall_solution, glide_jump, reference_jump

TARGET = GeoPoint(45.0, 7.0)


def day(**changes):
    """The day's jump (:func:`tests.jumps.day_jump`) in the ISA, at a 40 m/s ground speed, in a wind of (-8, 3) m/s."""
    return day_jump(
        **{"aircraft_speed": 40.0, "atmosphere": "isa", "wind_x": -8.0, "wind_z": 3.0, "name": "day", **changes}
    )


BELLY = Group("belly", "belly", 8, opening_altitude=1000.0, freefall_drag_area=0.5, mass=85.0)
FREEFLY = Group("freefly", "freefly", 2, opening_altitude=1000.0, freefall_drag_area=0.25, mass=85.0)
TANDEM = Group("tandem", "tandem", 1, opening_altitude=1500.0, freefall_drag_area=1.0, mass=180.0)


def test_each_throw_is_scipys_exit_to_opening_in_a_uniform_wind():
    load = Load((BELLY, FREEFLY))
    still = {"atmosphere": "constant", "air_density": 1.0}  # scipy's ISA (ambiance at each step) is slow
    plan = plan_load(day(**still, numerics=Numerics(fidelity="fast")), load, TARGET, 30.0, jump_run=30.0)
    for g in plan.groups:
        # the group's jump written again from its own numbers, not from the package's composition
        own = day(
            freefall_drag_area=g.group.freefall_drag_area,
            mass=g.group.mass,
            deploy_altitude=g.group.opening_altitude,
            **still,
        )
        free = freefall_solution(own)  # scipy's free fall, stopped by its own opening-altitude event
        t, state = free.t[-1], free.y[:, -1]
        # the fast fidelity's contract against scipy, 1 cm (docs/validation.md); measured 1.5e-4 m
        assert g.throw[0] == pytest.approx(state[0], abs=0.01)
        assert g.throw[1] == pytest.approx(state[2], abs=0.01)
        assert g.opening_time - g.exit_time == pytest.approx(t, abs=0.01)


def test_openings_are_apart_by_ground_speed_times_delay_plus_throws():
    load = Load((BELLY, FREEFLY, TANDEM), separation=300.0)
    plan = plan_load(day(numerics=Numerics(fidelity="fast")), load, TARGET, 30.0, jump_run=30.0)
    geod = Geodesic.WGS84
    v = plan.ground_speed
    for a, b in zip(plan.groups, plan.groups[1:]):
        along = v * (b.exit_time - a.exit_time) + b.throw[0] - a.throw[0]
        across = b.throw[1] - a.throw[1]
        on_earth = geod.Inverse(a.opening.lat, a.opening.lon, b.opening.lat, b.opening.lon)["s12"]
        # the local frame's contract against geographiclib, 1 cm (docs/validation.md); measured 5e-8 m
        assert on_earth == pytest.approx(math.hypot(along, across), abs=0.01)
        assert b.separation_to_previous == pytest.approx(on_earth, abs=1e-3)
        assert b.separation_to_previous >= 300.0 - 1e-3
    # every pair, not only consecutive ones, is kept apart
    for i, a in enumerate(plan.groups):
        for b in plan.groups[i + 1 :]:
            assert geod.Inverse(a.opening.lat, a.opening.lon, b.opening.lat, b.opening.lon)["s12"] >= 300.0 - 1e-3
    # no separation warning; without a drop zone, the one that says nothing bounds the pass
    assert [w[:40] for w in plan.warnings] == ["no drop zone given: nothing checks that "]


@pytest.mark.parametrize(("wind", "first"), [(-10.0, "belly"), (10.0, "freefly")])
def test_exit_order_follows_the_upper_wind(wind, first):
    # a head wind aloft blows the slow fallers back most: they leave first; a tail wind reverses it
    jump = day(wind_x=wind, wind_z=0.0, numerics=Numerics(fidelity="fast"))
    plan = plan_load(jump, Load((FREEFLY, BELLY)), TARGET, 90.0, jump_run=90.0)
    assert plan.groups[0].group.name == first
    assert plan.groups[0].exit_time == 0.0


def test_jump_run_into_the_upper_wind_turns_the_wind_into_a_head_wind():
    # a 8 m/s wind toward the track at 30°: into it is 210°, where it blows at -8 m/s along the track
    still = {"atmosphere": "constant", "air_density": 1.0}  # scipy's ISA (ambiance at each step) is slow
    fast = Numerics(fidelity="fast")
    plan = plan_load(day(wind_x=8.0, wind_z=0.0, numerics=fast, **still), Load((BELLY,)), TARGET, 30.0)
    assert plan.heading == pytest.approx(210.0, abs=1e-9)
    assert plan.heading_rule == "into the upper wind"
    free = freefall_solution(day(wind_x=-8.0, wind_z=0.0, mass=85.0, **still))
    state = free.y[:, -1]
    # the fast fidelity's contract against scipy, 1 cm (docs/validation.md); measured 1.4e-5 m
    assert plan.groups[0].throw[0] == pytest.approx(state[0], abs=0.01)
    assert plan.groups[0].throw[1] == pytest.approx(state[2], abs=0.01)


def test_belly_default_drag_area_falls_at_its_reference_speed():
    # the default drag area of a belly jumper, flown in still sea-level air, reaches the 53.6 m/s it was set from
    group = Group("b", "belly", 1, opening_altitude=500.0)
    jump = group.jump(day(atmosphere="constant", air_density=1.225, wind_x=None, wind_z=None, altitude=8000.0), 7500.0)
    assert jump.flat["freefall_drag_area"] == pytest.approx(group.drag_area)
    vx, vy = freefall_solution(jump).sol(120.0)[3:5]
    speed = math.hypot(vx, vy)
    assert speed == pytest.approx(53.6, abs=0.05)


def test_the_file_layout_reads_into_groups():
    load = load_from_table(
        {
            "separation": 250.0,
            "groups": [
                {"name": "belly 8-way", "kind": "belly", "jumpers": 8, "opening_altitude": 1000.0, "mass": 85.0},
                {"name": "t", "kind": "tandem", "jumpers": 1, "opening_altitude": 1500.0, "canopy_diameter": 9.0},
            ],
        }
    )
    assert load.separation == 250.0
    assert [g.name for g in load.groups] == ["belly 8-way", "t"]
    assert dict(load.groups[1].canopy) == {"canopy_diameter": 9.0}


@pytest.mark.parametrize(
    ("table", "words"),
    [
        ({"groups": [{"name": "a", "kind": "swoop", "jumpers": 1, "opening_altitude": 900.0}]}, "kind must be one of"),
        (
            {
                "groups": [
                    {"name": "a", "kind": "belly", "jumpers": 1, "opening_altitude": 900.0, "exit_altitude": 800.0}
                ]
            },
            "must be below the exit altitude",
        ),
        ({"groups": [{"name": "a", "kind": "belly", "jumpers": 0, "opening_altitude": 900.0}]}, "jumpers must be"),
        ({"groups": [{"name": "a", "kind": "belly", "jumpers": 1}]}, "needs 'opening_altitude'"),
        (
            {"groups": [{"name": "a", "kind": "belly", "jumpers": 1, "opening_altitude": 900.0, "colour": "red"}]},
            "unknown key 'colour'",
        ),
        (
            {
                "groups": [
                    {"name": "a", "kind": "belly", "jumpers": 1, "opening_altitude": 900.0},
                    {"name": "a", "kind": "freefly", "jumpers": 1, "opening_altitude": 900.0},
                ]
            },
            "given twice",
        ),
        (
            {"separation": -1.0, "groups": [{"name": "a", "kind": "belly", "jumpers": 1, "opening_altitude": 9e2}]},
            "> 0",
        ),
        ({"groups": []}, "at least one"),
        ({"groups": [{"name": "w", "kind": "wingsuit", "jumpers": 1, "opening_altitude": 900.0}]}, "needs glide_ratio"),
        (
            {"groups": [{"name": "b", "kind": "belly", "jumpers": 1, "opening_altitude": 900.0, "glide_ratio": 2.0}]},
            "for a wingsuit group only",
        ),
        (
            {"groups": [{"name": "b", "kind": "belly", "jumpers": 1.5, "opening_altitude": 900.0}]},
            "group 'b': jumpers must be a whole number from 1 to 200, got 1.5",
        ),
        # a 4000-m/s sink: the wing fell faster than with no drag at all
        (
            {
                "groups": [
                    {
                        "name": "w",
                        "kind": "wingsuit",
                        "jumpers": 1,
                        "opening_altitude": 900.0,
                        "glide_ratio": 0.01,
                        "airspeed": 40.0,
                        "lateral_offset": 500.0,
                    }
                ]
            },
            "group 'w': airspeed 40 m/s over glide_ratio 0.01 is a sink of 4000 m/s, faster than a belly flyer",
        ),
        # a belly group's flight_heading was dropped without a word
        (
            {"groups": [{"name": "b", "kind": "belly", "jumpers": 1, "opening_altitude": 900.0, "flight_heading": 30}]},
            "group 'b': flight_heading is for a wingsuit group only",
        ),
        ({"groups": [{"name": "t", "kind": "tracking", "jumpers": 1, "opening_altitude": 900.0}]}, "no lift"),
    ],
)
def test_bad_groups_are_refused_in_one_line(table, words):
    with pytest.raises(ParameterError, match=words) as info:
        load_from_table(table)
    assert "\n" not in str(info.value)


def test_an_opening_above_the_plans_exit_is_refused():
    with pytest.raises(ParameterError, match="must be below the exit altitude"):
        plan_load(day(altitude=1200.0), Load((TANDEM,)), TARGET, 30.0)


@pytest.mark.parametrize("target", [GeoPoint(89.5, 7.0), GeoPoint(-89.001, -170.0), (45.0, 7.0)])
def test_a_load_refuses_a_target_the_plan_refuses_before_any_solve(target, monkeypatch):
    """plan_load takes the one pole rule (a latitude within ±89°) and a GeoPoint, as plan_drop does."""
    from paratrooper.planning import plan

    def no_solve(*args, **kwargs):
        raise AssertionError("solved before the target was checked")

    monkeypatch.setattr(plan, "simulate_to_ground", no_solve)
    with pytest.raises(ParameterError, match="^target") as load_error:
        plan_load(day(), Load((BELLY,)), target, 30.0)
    with pytest.raises(ParameterError, match="^target") as drop_error:
        plan.plan_drop(day(), target, 30.0)
    assert str(load_error.value) == str(drop_error.value)


GROUPS_FILE = """\
separation = 300.0
[[groups]]
name = "belly 4-way"
kind = "belly"
jumpers = 4
opening_altitude = 1000.0
[[groups]]
name = "freefly 2"
kind = "freefly"
jumpers = 2
opening_altitude = 1000.0
"""

OPTIONS = [
    "--target-at", "45", "7", "--altitude", "4000", "--drag-law", "vector",
    "--canopy-diameter", "7", "--canopy-cd", "0.8", "--atmosphere", "isa",
    "--fidelity", "fast",
]  # fmt: skip


def test_plan_groups_on_the_command_line(tmp_path, capsys):
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    out = tmp_path / "load.json"
    status = main(["plan", "--groups", str(groups), "--heading", "90", "--wind-x", "-6", *OPTIONS, "--json", str(out)])
    assert status == 0
    text = capsys.readouterr().out
    assert "jump run: true track 90.0° (given)" in text
    data = json.loads(out.read_text())
    assert [g["name"] for g in data["groups"]] == ["belly 4-way", "freefly 2"]
    assert data["groups"][0]["separation_to_previous"] is None
    assert data["groups"][1]["separation_to_previous"] >= 300.0 - 1e-3
    assert set(data["jump_run"]) >= {"start", "heading"}
    assert set(data["groups"][1]) >= {"name", "kind", "exit", "opening", "landing", "probability"}


@pytest.mark.parametrize(
    ("module", "name", "extra"),
    [
        ("paratrooper.planning.load", "plan_load", ["--groups"]),
        ("paratrooper.planning.plan", "plan_drop", []),
    ],
)
def test_a_planners_refusal_is_the_runs_one_line(tmp_path, capsys, monkeypatch, module, name, extra):
    """A refusal from inside the planner leaves no dispersion header on the standard output before it."""
    import importlib

    def refuse(*args, **kwargs):
        raise ParameterError("separation", "refused inside the planner")

    monkeypatch.setattr(importlib.import_module(module), name, refuse)
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    files = [str(groups)] if extra else ["--deploy-altitude", "1000"]
    vary = ["--dz-radius", "300", "--vary", "deploy-offset=normal:0:1", "--samples", "4", "--quiet"]
    status = main(["plan", *extra, *files, "--heading", "90", *OPTIONS, *vary])
    captured = capsys.readouterr()
    assert status == 2
    assert captured.err.strip().endswith("refused inside the planner")
    assert captured.out == ""


@pytest.mark.parametrize(
    ("extra", "option"),
    [
        (["--jumpers", "3"], "--jumpers"),
        (["--separation", "-5"], "--separation"),
        (["--wind-x", "3"], "--wind-x"),  # along/across a heading that is not given
        # a stick's limits and spacing, which a load has no way to honour: refused, not ignored
        (["--heading", "90", "--max-drift", "1"], "--max-drift"),
        (["--heading", "90", "--max-ground-wind", "1"], "--max-ground-wind"),
        # a load's least time between groups' exits, from 0 to 60 s
        (["--heading", "90", "--exit-interval", "61"], "--exit-interval: must be a finite number >= 0 and <= 60 [s]"),
        # what each group sets for itself: refused naming the --vary, before the spread's nominal jump is made
        (
            ["--heading", "90", "--dz-radius", "300", "--vary", "freefall-drag-area=normal:0.5:0.05"],
            "--vary freefall-drag-area=normal:0.5:0.05: freefall_drag_area cannot vary in a load of groups",
        ),
        # a timer or an AAD drawn for all opened every group on it (P in the drop zone 1.0 -> 0.0, no word)
        (
            ["--heading", "90", "--dz-radius", "300", "--vary", "deploy-time=normal:20:1"],
            "--vary deploy-time=normal:20:1: deploy_time cannot vary in a load of groups",
        ),
        (
            ["--heading", "90", "--dz-radius", "300", "--vary", "aad-altitude=uniform:2500:3000"],
            "--vary aad-altitude=uniform:2500:3000: aad_altitude cannot vary in a load of groups",
        ),
        # what each group sets for itself, typed as an option: the groups' own replaced it without a word
        (["--heading", "90", "--mass", "200"], "--mass: each group of a load has its own mass"),
        (["--heading", "90", "--freefall-drag-area", "5"], "--freefall-drag-area: each group of a load has its own"),
        (["--heading", "90", "--deploy-altitude", "3000"], "--deploy-altitude: each group of a load has its own"),
        (["--heading", "90", "--deploy-time", "5"], "--deploy-time: each group of a load has its own opening by"),
        # an AAD above a group's opening fired first: the group opened at the AAD's height
        (
            ["--heading", "90", "--aad-altitude", "1500"],
            "--aad-altitude: 1500 m above the ground is at or above the opening altitude of group 'belly 4-way' (1000 m)",
        ),
    ],
)
def test_plan_groups_refuses_bad_options_before_any_work(tmp_path, capsys, extra, option):
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    out = tmp_path / "load.json"
    status = main(["plan", "--groups", str(groups), *OPTIONS, *extra, "--json", str(out)])
    assert status == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.count("\n") == 0
    assert option in err
    assert captured.out == ""  # the refusal is the run's one line: no dispersion's header before it
    assert not out.exists()


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (None, "load.toml' does not exist"),  # the message shortens a long path in the middle
        ("x = = 1", "--groups: '{path}' is not valid TOML"),
        (GROUPS_FILE.replace("separation = 300.0", "separation = 1e9"), "--groups: {path}: separation: must be"),
        (
            GROUPS_FILE + '[[groups]]\nname = "wings"\nkind = "wingsuit"\njumpers = 2\nopening_altitude = 1200.0\n'
            "glide_ratio = 2.5\nairspeed = 40.0\nlateral_offset = 500.0\n",
            "--groups: {path}: group 'wings': a wingsuit group needs freefall_drag_area [m²] (it depends on the suit)",
        ),
    ],
    ids=["missing", "not-toml", "separation", "wingsuit-drag"],
)
def test_a_groups_file_is_named_with_its_group_and_key(tmp_path, capsys, text, words):
    groups = tmp_path / "load.toml"
    if text is not None:
        groups.write_text(text)
    # the day's own free-fall drag area is the other groups' default, not the wingsuit's
    options = [o for o in OPTIONS if o not in ("--freefall-drag-area", "0.5")]
    status = main(["plan", "--groups", str(groups), "--heading", "90", *options])
    assert status == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert err.startswith("paratrooper: error: --groups: ")
    assert words.format(path=groups) in err
    assert "--scenario" not in err


def test_a_bad_groups_file_is_named(tmp_path, capsys):
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE.replace('"freefly"', '"skysurf"'))
    status = main(["plan", "--groups", str(groups), "--heading", "90", *OPTIONS])
    assert status == 2
    err = capsys.readouterr().err
    assert "skysurf" in err


def test_group_jump_keeps_the_days_air_and_wind():
    jump = BELLY.jump(day(), 4000.0)
    assert jump.air.kind == "isa"
    assert (jump.flat["wind_x"], jump.flat["wind_z"]) == (-8.0, 3.0)
    assert jump.exit.altitude == 4000.0
    assert jump.flat["deploy_altitude"] == 1000.0
    assert dataclasses.replace(jump, name="x").jumper.mass == 85.0


def test_a_scenarios_groups_plan_a_load(tmp_path, capsys):
    scenario = tmp_path / "day.toml"
    scenario.write_text('name = "day"\nwind_x = -6.0\ndrag_law = "vector"\n' + GROUPS_FILE)
    status = main(["plan", "--scenario", str(scenario), "--heading", "90", *OPTIONS])
    assert status == 0
    assert "belly 4-way" in capsys.readouterr().out


def test_the_groups_file_is_never_overwritten(tmp_path, capsys):
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    status = main(["plan", "--groups", str(groups), "--heading", "90", *OPTIONS, "--json", str(groups)])
    assert status == 2
    assert "--groups" in capsys.readouterr().err
    assert groups.read_text() == GROUPS_FILE


def test_a_loads_jump_run_says_how_the_jumpers_leave_a_climbing_aircraft():
    from paratrooper.planning.load import load_text

    plan = plan_load(day(exit_descent_rate=-10.0, numerics=Numerics(fidelity="fast")), Load((BELLY,)), TARGET, 30.0)
    assert plan.to_dict()["jump_run"]["exit_descent_rate"] == -10.0
    assert "ground speed 40.0 m/s, climbing at 10.00 m/s (exit_descent_rate);" in load_text(plan).splitlines()[0]


WINGS = Group(
    "wings", "wingsuit", 2, opening_altitude=1200.0, freefall_drag_area=0.6, mass=85.0,
    glide_ratio=2.5, airspeed=40.0, flight_heading=90.0, lateral_offset=800.0,
)  # fmt: skip


@pytest.mark.slow
def test_a_wingsuits_opening_is_scipys_glide_from_its_own_numbers():
    # a pattern that never reaches its offset: one heading, 90° right of the jump run, to the opening
    still = {"atmosphere": "constant", "air_density": 1.1, "numerics": Numerics(fidelity="fast")}
    straight = dataclasses.replace(WINGS, lateral_offset=9999.0)
    plan = plan_load(day(**still), Load((straight,)), TARGET, 30.0, jump_run=30.0)
    (g,) = plan.groups
    # scipy: the jump's own numbers, a free fall to the wing's start, its lift built over its build time
    own = day(
        **{**still, "numerics": Numerics()},
        freefall_drag_area=0.6,
        mass=85.0,
        deploy_altitude=None,
        deploy_time=WINGSUIT_START,
        ground_elevation=1200.0,
    )
    t, x, z, *_ = glide_jump(own, (40.0, 2.5, 1.225, 85.0), [(0.0, 90.0)], WINGSUIT_BUILD)["landing"]
    # the fast fidelity's contract against scipy, 1 cm (docs/validation.md); measured 3.7e-4 m
    assert g.throw[0] == pytest.approx(x, abs=0.01)
    assert g.throw[1] == pytest.approx(z, abs=0.01)
    assert g.opening_time - g.exit_time == pytest.approx(t, abs=0.01)


@pytest.mark.slow
def test_a_wingsuits_canopy_opens_level_at_the_wings_ground_speed_whatever_the_exit():
    # out of a climbing aircraft the wing leaves climbing; its canopy then flew from the opening climbing too
    calm = {"atmosphere": "constant", "air_density": 1.1, "wind_x": 0.0, "wind_z": 0.0, "exit_descent_rate": -30.0}
    straight = dataclasses.replace(WINGS, lateral_offset=9999.0)
    plan = plan_load(day(**calm, numerics=Numerics(fidelity="fast")), Load((straight,)), TARGET, 30.0, jump_run=30.0)
    (g,) = plan.groups
    # scipy: the wing's glide from its own numbers, then the canopy from the opening at its ground speed there
    own = dict(calm, freefall_drag_area=0.6, mass=85.0)
    wing = day(**own, deploy_altitude=None, deploy_time=WINGSUIT_START, ground_elevation=1200.0)
    *_, vx, _, vz = glide_jump(wing, (40.0, 2.5, 1.225, 85.0), [(0.0, 90.0)], WINGSUIT_BUILD)["landing"]
    canopy = day(
        **{**own, "exit_descent_rate": 0.0},
        altitude=1200.0,
        aircraft_speed=math.hypot(vx, vz),
        deploy_altitude=None,
        deploy_time=0.0,
    )
    _, s = reference_jump(canopy)["landing"]
    flown = math.hypot(g.landing_offset[0] - g.throw[0], g.landing_offset[1] - g.throw[1])
    assert flown == pytest.approx(s[0], abs=0.01)  # 1 cm of scipy, as above; measured 1.1e-4 m


@pytest.mark.slow
def test_a_wingsuit_leaves_last_and_its_whole_flight_keeps_the_separation():
    jump = day(wind_x=-6.0, wind_z=2.0, numerics=Numerics(fidelity="fast"))
    plan = plan_load(jump, Load((WINGS, BELLY, FREEFLY), separation=300.0), TARGET, 90.0, jump_run=90.0)
    assert [g.group.name for g in plan.groups][-1] == "wings"
    wing = plan.groups[-1]
    geod = Geodesic.WGS84
    lats, lons = wing.flight
    for other in plan.groups[:-1]:
        nearest = min(geod.Inverse(la, lo, other.opening.lat, other.opening.lon)["s12"] for la, lo in zip(lats, lons))
        assert nearest >= 300.0 - 0.01
    # it flew its pattern: out to the side by its offset, then along the jump run
    frame_side = [geod.Inverse(wing.exit.lat, wing.exit.lon, la, lo) for la, lo in zip(lats, lons)]
    across = max(d["s12"] * math.sin(math.radians(d["azi1"] - 90.0)) for d in frame_side)
    assert across >= 800.0


def test_the_static_line_rule_is_shown_only_for_a_static_line_opening():
    from paratrooper.planning.plan import plan_drop

    fast = Numerics(fidelity="fast")
    free = plan_drop(day(numerics=fast), TARGET, 30.0)
    assert free.kav["applies"] is False
    assert free.kav["deploy_time"] == pytest.approx(free.nominal.deploy.t)
    static = plan_drop(day(numerics=fast, altitude=400.0, deploy_altitude=None, deploy_time=1.0), TARGET, 30.0)
    assert static.kav["applies"] is True
    drift = math.hypot(*static.drift)
    assert static.kav["ratio_to_drift"] == pytest.approx(static.kav["distance"] / drift)


def test_a_group_that_cannot_be_separated_is_refused_naming_it_and_what_would_help():
    from paratrooper.planning.load import SeparationError

    jump = day(numerics=Numerics(fidelity="fast"))
    with pytest.raises(SeparationError) as info:
        plan_load(jump, Load((BELLY, TANDEM)), TARGET, 30.0, jump_run=30.0, max_landing_distance=50.0)
    message = str(info.value)
    assert "\n" not in message
    assert "cannot be separated on this pass" in message
    assert "--second-pass" in message
    assert "--heading" in message
    assert info.value.group in ("belly", "tandem")


def test_a_second_pass_takes_the_groups_that_do_not_fit_on_the_first():
    jump = day(numerics=Numerics(fidelity="fast"))
    plan = plan_load(
        jump, Load((BELLY, TANDEM)), TARGET, 30.0, jump_run=30.0, max_landing_distance=50.0, second_pass=True
    )
    assert plan.second_pass is not None
    passes = (plan, plan.second_pass)
    assert sorted(g.group.name for p in passes for g in p.groups) == ["belly", "tandem"]
    geod = Geodesic.WGS84
    for p in passes:
        for g in p.groups:
            assert geod.Inverse(TARGET.lat, TARGET.lon, g.landing.lat, g.landing.lon)["s12"] <= 50.0
    assert plan.to_dict()["second_pass"]["groups"][0]["name"] == plan.second_pass.groups[0].group.name


VARY = ["--vary", "wind-scale=normal:1:0.05", "--samples", "3", "--seed", "1"]
TWO_OPENINGS = GROUPS_FILE.replace('name = "freefly 2"\nkind = "freefly"\njumpers = 2\nopening_altitude = 1000.0',
                                   'name = "tandem"\nkind = "tandem"\njumpers = 1\nopening_altitude = 1500.0')  # fmt: skip


@pytest.mark.parametrize(
    ("text", "extra", "words"),
    [
        (GROUPS_FILE.replace('"freefly"', '"skysurf"'), [], "skysurf"),
        (GROUPS_FILE.replace("opening_altitude = 1000.0\n", "opening_altitude = 4500.0\n", 1), [], "below the exit"),
        (TWO_OPENINGS, ["--wind-x", "-10", "--dz-radius", "60", *VARY], "cannot be separated on this pass"),
    ],
)
def test_a_load_that_cannot_be_planned_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, text, extra, words):
    groups = tmp_path / "load.toml"
    groups.write_text(text)
    out = tmp_path / "load.json"
    status = main(["plan", "--groups", str(groups), "--heading", "90", *OPTIONS, *extra, "--json", str(out)])
    assert status == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "--groups" in err
    assert words in err
    assert not out.exists()


def test_the_second_pass_on_the_command_line(tmp_path, capsys):
    groups = tmp_path / "load.toml"
    groups.write_text(TWO_OPENINGS)
    out = tmp_path / "load.json"
    extra = ["--wind-x", "-10", "--dz-radius", "60", *VARY, "--second-pass"]
    assert main(["plan", "--groups", str(groups), "--heading", "90", *OPTIONS, *extra, "--json", str(out)]) == 0
    assert "second pass" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert len(data["groups"]) + len(data["second_pass"]["groups"]) == 2


def test_second_pass_needs_groups(capsys):
    assert main(["plan", *OPTIONS, "--second-pass"]) == 2
    assert "--second-pass" in capsys.readouterr().err


@pytest.mark.slow
def test_a_wingsuit_gets_a_probability_from_its_canopy_flights_dispersion():
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Choice

    jump = day(wind_x=-6.0, wind_z=2.0, numerics=Numerics(fidelity="fast"))
    plan = plan_load(
        jump, Load((BELLY, WINGS)), TARGET, 90.0, jump_run=90.0, drop_zone=DropZone(radius=20000.0),
        uncertainty={"wind_scale": Choice((1.0,))}, samples=4, seed=1,
    )  # fmt: skip
    wing = plan.groups[-1]
    assert wing.group.kind == "wingsuit"
    assert wing.probability is not None
    # no spread: every sample is the nominal canopy flight from the planned opening
    assert wing.dispersion_mean == pytest.approx(wing.landing_offset, abs=0.5)


# The USPA SIM (section 5-7): the delay between groups is the separation over the ground speed, more time in
# upper head winds, less on a jump run across them. For like groups, whose throws are equal, the package's
# delay is exactly the SIM's (docs/validation.md sets the worked examples side by side).
SIM_SEPARATION = 1500.0 * 0.3048  # the SIM's least between small groups
AIRSPEED = 80.0 * 1852.0 / 3600.0
LIKE = (BELLY, dataclasses.replace(BELLY, name="belly B"))


@pytest.mark.parametrize(
    ("wind", "ground_speed"),
    [
        ((0.0, 0.0), AIRSPEED),
        ((-12.0, 0.0), AIRSPEED - 12.0),  # into the wind
        ((0.0, 12.0), math.sqrt(AIRSPEED**2 - 12.0**2)),  # across it, crabbing
    ],
)
def test_like_groups_leave_the_sims_separation_over_the_ground_speed_apart(wind, ground_speed):
    jump = day(
        wind_x=wind[0], wind_z=wind[1], atmosphere="constant", air_density=1.1, numerics=Numerics(fidelity="fast")
    )
    plan = plan_load(jump, Load(LIKE, SIM_SEPARATION), TARGET, 0.0, jump_run=0.0, airspeed=AIRSPEED)
    first, second = plan.groups
    assert second.exit_time - first.exit_time == pytest.approx(SIM_SEPARATION / ground_speed, rel=1e-9)
    # the local frame's contract against geographiclib, 1 cm (docs/validation.md); measured 2.2e-6 m
    assert second.separation_to_previous == pytest.approx(SIM_SEPARATION, abs=0.01)


def test_groups_whose_samples_are_alike_share_one_dispersion_and_each_gets_what_it_gets_alone(monkeypatch):
    from paratrooper.planning import dispersion, load
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Normal, Uniform

    jump = day(atmosphere="constant", air_density=1.1, numerics=Numerics(fidelity="fast"))
    # a second belly group of the same jump, and a student opening higher: its own jump
    student = dataclasses.replace(BELLY, name="student", kind="student", opening_altitude=1500.0)
    groups = (BELLY, dataclasses.replace(BELLY, name="belly B"), student)
    vary = {"wind_scale": Normal(1.0, 0.1), "deploy_offset": Uniform(-50.0, 50.0)}
    options = dict(drop_zone=DropZone(radius=2000.0), uncertainty=vary, samples=3, seed=1)
    flown, dispersed, done = [], [], []
    flight, run = load._flight, dispersion.run_dispersion
    monkeypatch.setattr(load, "_flight", lambda g, j: flown.append(g.name) or flight(g, j))
    monkeypatch.setattr(dispersion, "run_dispersion", lambda *a, **k: dispersed.append(a[0]) or run(*a, **k))
    plan = plan_load(jump, Load(groups), TARGET, 30.0, jump_run=30.0, progress=done.append, **options)
    assert sorted(flown) == ["belly", "student"]  # belly B flies belly's flight
    assert sorted(d.name for d in dispersed) == ["belly", "student"]  # and shares belly's samples
    # each dispersion's samples open around its own group's height
    for base, group in zip(sorted(dispersed, key=lambda d: d.name), (BELLY, student), strict=True):
        pulls = [s.jump.flat["deploy_altitude"] for s in dispersion.samples(base, vary, 20, np.random.default_rng(1))]
        ground = jump.ground_elevation
        assert min(pulls) >= ground + group.opening_altitude - 50.0
        assert max(pulls) <= ground + group.opening_altitude + 50.0
    assert done[-1] == 3 * 3
    alone = plan_load(jump, Load((student,)), TARGET, 30.0, jump_run=30.0, **options).groups[0]
    shared = next(g for g in plan.groups if g.group.name == "student")
    assert shared.dispersion_mean == alone.dispersion_mean
    assert shared.landing_offset == alone.landing_offset
    # each group's probability is of its own exit point: belly B leaves later than belly, on the same samples
    by_name = {g.group.name: g for g in plan.groups}
    assert by_name["belly B"].dispersion_mean == by_name["belly"].dispersion_mean
    assert by_name["belly B"].exit != by_name["belly"].exit


HIGH_TANDEM = dataclasses.replace(TANDEM, exit_altitude=4500.0)


@pytest.mark.parametrize(
    ("key", "words"), [("deploy_altitude", "deploy_offset"), ("mass", "mass"), ("altitude", "exit height")]
)
def test_a_load_refuses_a_spread_that_would_replace_every_groups_own_value(key, words):
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Uniform

    # one distribution of a tandem's and a belly flyer's mass, or of their opening or exit heights, is neither's
    vary = {"wind_scale": Uniform(0.9, 1.1), key: Uniform(950.0, 1050.0)}
    groups = Load((BELLY, HIGH_TANDEM))
    with pytest.raises(ParameterError, match=rf"^uncertainty: {key} cannot vary in a load of groups: .*{words}"):
        plan_load(day(), groups, TARGET, 0.0, drop_zone=DropZone(radius=500.0), uncertainty=vary)


def test_a_loads_exit_height_may_vary_when_every_group_leaves_at_the_plans():
    from paratrooper.planning.load import check_load_uncertainty
    from paratrooper.planning.uncertainty import Uniform

    # the aircraft's altitude is the one exit height of such a load: spreading it replaces no group's own
    check_load_uncertainty(Load((BELLY, TANDEM)), {"altitude": Uniform(3950.0, 4050.0)})
    with pytest.raises(ParameterError, match="^uncertainty: altitude cannot vary"):
        check_load_uncertainty(Load((BELLY, HIGH_TANDEM)), {"altitude": Uniform(3950.0, 4050.0)})


def test_plan_groups_refuses_an_absolute_opening_height_spread_before_any_work(tmp_path, capsys, monkeypatch):
    from paratrooper.planning import load

    monkeypatch.setattr(load, "_flight", lambda g, j: pytest.fail("flew before the inputs were checked"))
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    out = tmp_path / "load.json"
    extra = ["--dz-radius", "300", "--vary", "deploy-altitude=uniform:950:1050", "--samples", "3"]
    status = main(["plan", "--groups", str(groups), "--heading", "90", *OPTIONS, *extra, "--json", str(out)])
    assert status == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "deploy_altitude" in err
    assert "deploy_offset" in err
    assert not out.exists()


def test_a_deploy_offset_spreads_the_groups_that_pull_and_leaves_a_wingsuits_opening_to_its_flight(monkeypatch):
    from paratrooper.planning import dispersion
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Uniform

    vary = {"deploy_offset": Uniform(-50.0, 50.0)}
    given = []
    run = dispersion.run_dispersion
    monkeypatch.setattr(dispersion, "run_dispersion", lambda *a, **k: given.append(a[:2]) or run(*a, **k))
    jump = day(numerics=Numerics(fidelity="fast"))
    plan = plan_load(
        jump, Load((BELLY, WINGS)), TARGET, 0.0, jump_run=0.0, drop_zone=DropZone(radius=6000.0),
        uncertainty=vary, samples=3, seed=1,
    )  # fmt: skip
    by_name = {g.group.name: g for g in plan.groups}
    # every sample of both groups landed: the wingsuit's canopy, which deploys where the flight ends, was
    # not given an offset of a pull altitude it does not have
    assert by_name["belly"].probability.n == 3
    assert by_name["wings"].probability.n == 3
    offsets = sorted("deploy_offset" in uncertainty for _, uncertainty in given)
    assert offsets == [False, True]


def test_a_groups_canopy_with_less_drag_than_its_jumpers_is_warned_of():
    # a 0.2-m canopy of C_D 0.5 under 85 kg: c = ½·ρ·C_D·S is far below the belly's ½·ρ·0.5 m²
    brick = Group(
        "brick", "belly", 1, opening_altitude=1000.0, freefall_drag_area=0.5, mass=85.0,
        canopy=(("canopy_diameter", 0.2), ("canopy_cd", 0.5)),
    )  # fmt: skip
    plan = plan_load(day(numerics=Numerics(fidelity="fast")), Load((BELLY, brick)), TARGET, 30.0, jump_run=30.0)
    warned = [w for w in plan.warnings if "no slower than the jumper falls without it" in w]
    assert len(warned) == 1
    assert warned[0].startswith("'brick': ")
    # the belly group's own canopy slows it: no warning names it
    assert not any(w.startswith("'belly'") for w in plan.warnings)


WING = {"freefall_drag_area": 1.0, "glide_ratio": 2.5, "airspeed": 40.0, "lateral_offset": 500.0}


def test_a_wingsuits_wing_keeps_its_own_build_time_under_a_days_auto_fill_time():
    # the docs' day (examples/windy.toml) gives fill_time = "auto", Knacke's for its round canopy: it refused the wing
    from pathlib import Path

    from paratrooper.scenario.file import load_jump

    day = load_jump(Path(__file__).parents[1] / "examples" / "windy.toml")
    group = Group(name="w", kind="wingsuit", jumpers=1, opening_altitude=1000.0, **WING)
    wing = group.wing(group.jump(day, 4000.0), 90.0)
    assert wing.canopy.fill_time == WINGSUIT_BUILD


@pytest.mark.parametrize(("key", "value", "least"), [("glide_ratio", 0.005, "0.01"), ("airspeed", 0.05, "10")])
def test_a_wing_too_slow_or_steep_to_fly_is_refused_by_the_gliding_canopys_own_least(key, value, least):
    # the group's check said "> 0" while the wing's canopy needs its own least (a glide ratio of 0.01, an
    # airspeed of 0.1 m/s), and the wing was refused only after the other groups had been solved, without the
    # group's name
    match = rf"^groups: group 'w': {key} must be a finite number >= {least} and <= "
    with pytest.raises(ParameterError, match=match):
        Group(name="w", kind="wingsuit", jumpers=1, opening_altitude=1000.0, **{**WING, key: value})


def test_a_wing_that_cannot_be_flown_is_refused_before_any_solve(monkeypatch):
    import paratrooper.gekko.simulation as simulation

    def solve(*args, **kwargs):
        raise AssertionError("a solve ran before the wing was checked")

    monkeypatch.setattr(simulation, "simulate", solve)
    belly = Group(name="b", kind="belly", jumpers=1, opening_altitude=1000.0)
    # a wing flown from 3 m above its opening: the gliding canopy's programme is refused, so is the group
    wing = Group(name="w", kind="wingsuit", jumpers=1, opening_altitude=1000.0, **WING)
    import paratrooper.planning.load as load_module

    def unflyable(self, jump, programme):
        raise ParameterError("groups", f"group {self.name!r}: cannot fly")

    monkeypatch.setattr(load_module.Group, "wing", unflyable)
    with pytest.raises(ParameterError, match="^groups: group 'w': cannot fly$"):
        plan_load(day(altitude=4000.0, deploy_altitude=1000.0), Load((belly, wing)), TARGET, 30.0)


def test_a_groups_exit_and_opening_heights_take_the_plans_range_not_a_lower_one():
    # a group's exit_altitude stopped at 15000 m while the plan's --altitude 20000 took the same group there
    group = Group(name="h", kind="belly", jumpers=1, opening_altitude=16000.0, exit_altitude=20000.0)
    assert (group.exit_altitude, group.opening_altitude) == (20000.0, 16000.0)


def test_a_groups_exit_above_the_highest_exit_is_said_in_heights_above_the_ground():
    group = Group(name="h", kind="belly", jumpers=1, opening_altitude=1000.0, exit_altitude=49000.0)
    with pytest.raises(ParameterError) as info:
        group.jump(day(ground_elevation=2000.0, altitude=6000.0, deploy_altitude=3000.0), 4000.0)
    assert str(info.value) == (
        "groups: group 'h': exit_altitude must be a finite number > 0 and <= 48000 [m] above the ground "
        "(at 2000 m; an exit is at most 50000 m above sea level), got 49000"
    )


@pytest.mark.parametrize(("key", "unit"), [("mass", "kg"), ("opening_altitude", "m above the ground")])
def test_a_groups_number_out_of_range_says_its_unit(key, unit):
    fields = {"name": "a", "kind": "belly", "jumpers": 1, "opening_altitude": 1000.0, key: math.nan}
    with pytest.raises(
        ParameterError, match=rf"^groups: group 'a': {key} must be a finite number > 0 and <= \S+ \[{unit}\], got nan$"
    ):
        Group(**fields)


def test_a_groups_probability_of_fewer_samples_than_drawn_is_warned_of():
    # a spread of the opening that puts samples under the ground left them out: P 1.000 of 1 sample said nothing
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Normal

    jump = day(atmosphere="constant", air_density=1.1, numerics=Numerics(fidelity="fast"))
    # a normal's tails are unbounded: a spread of 3000 m about the opening puts some under the ground or over
    # the 4000-m exit (invalid samples); a choice of such values is refused before any sample
    vary = {"deploy_offset": Normal(0.0, 3000.0)}
    options = dict(drop_zone=DropZone(radius=5000.0), uncertainty=vary, samples=12, seed=1)
    plan = plan_load(jump, Load((BELLY,)), TARGET, 30.0, jump_run=30.0, **options)
    (group,) = plan.groups
    n = group.probability.n
    assert 0 < n < 12
    assert plan.warnings[-1] == (
        f"'belly': P(in DZ) is of {n} of its 12 samples; the other {12 - n} were invalid inputs or failed solves, "
        "left out"
    )
    assert plan.to_dict()["groups"][0]["probability_samples"] == n


@pytest.mark.slow
def test_a_group_leaving_below_the_pass_is_warned_of(gekko_tmp):
    # an aircraft flies a pass level: a group that leaves 1000 m lower cannot be on it
    low = dataclasses.replace(FREEFLY, name="low freefly", exit_altitude=3000.0)
    plan = plan_load(day(), Load((BELLY, low)), GeoPoint(45.0, 7.0), 30.0, max_landing_distance=5000.0)
    (exit_time,) = [g.exit_time for g in plan.groups if g.group.name == "low freefly"]
    assert plan.warnings == (
        "a pass is flown level, here at 4000 m above the ground: 'low freefly' leaves at 3000 m "
        f"({exit_time:.1f} s into the pass); fly it on a pass of its own at its height",
    )
    level = plan_load(day(), Load((BELLY, FREEFLY)), GeoPoint(45.0, 7.0), 30.0, max_landing_distance=5000.0)
    assert level.warnings == ()


@pytest.mark.slow
def test_a_stick_without_a_drop_zone_says_nothing_checks_where_it_lands(gekko_tmp):
    from paratrooper.planning.plan import DropZone, plan_drop

    stick = plan_drop(day(), GeoPoint(45.0, 7.0), 30.0, jumpers=3, exit_interval=1.0)
    # three jumpers 1 s apart at 40 m/s over the ground land 80 m apart in a uniform wind
    assert stick.stick_length == pytest.approx(80.0, abs=0.01)
    assert stick.warnings == (
        "no drop zone given: nothing checks that the stick fits one (its landings spread over 80 m); give a drop "
        "zone, with uncertain inputs to draw the landings from",
    )
    assert stick.to_dict()["warnings"] == list(stick.warnings)
    zoned = dataclasses.replace(stick, drop_zone=DropZone(500.0))  # a zone checks them (with its probabilities)
    assert zoned.warnings == ()


class _Reached(BaseException):  # past the command line's handling of errors
    """The plan's inputs passed every check: the load's planning was called."""


def test_a_loads_deploy_offset_is_checked_against_the_groups_not_the_base_pull(tmp_path, monkeypatch):
    # the report's base jump pulls by time: the offset's check asked for --deploy-altitude, which a load refuses
    import paratrooper.planning.load as load_module

    def reached(*args, **kwargs):
        raise _Reached

    monkeypatch.setattr(load_module, "plan_load", reached)
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    argv = ["plan", "--groups", str(groups), *OPTIONS, "--heading", "90", "--dz-radius", "800"]
    with pytest.raises(_Reached):
        main([*argv, "--vary", "deploy-offset=normal:0:50", "--samples", "4", "--seed", "1"])


STATIC = Group("static", "static-line", 2, exit_altitude=1000.0, canopy=(("canopy_diameter", 7.3), ("canopy_cd", 0.8)))


def test_a_static_line_group_deploys_at_its_exit():
    # its static line opens the pack as it leaves: a 54-s free fall "opening at 1000 m" was flown before
    jump = day(numerics=Numerics(fidelity="fast"))
    plan = plan_load(jump, Load((BELLY, STATIC)), TARGET, 0.0, jump_run=0.0)
    static = next(g for g in plan.groups if g.group.kind == "static-line")
    assert static.opening_time == static.exit_time
    assert static.opening_height == pytest.approx(1000.0, abs=1e-6)
    assert static.throw == pytest.approx((0.0, 0.0), abs=1e-6)


def test_a_static_line_group_with_an_opening_height_is_refused():
    with pytest.raises(ParameterError, match="a static-line group gives no opening_altitude: its static line"):
        Group("static", "static-line", 2, opening_altitude=900.0)


def test_a_group_that_pulls_needs_its_opening_height():
    with pytest.raises(ParameterError, match="group 'belly': needs opening_altitude"):
        Group("belly", "belly", 2)


def test_groups_leave_at_least_the_exit_interval_apart():
    # the static line opens at the exit, behind the belly group's throw: the separation alone asks for a
    # short delay (none at all in a calmer wind, when two groups left the door at the same instant)
    jump = day(numerics=Numerics(fidelity="fast"))
    delays = {}
    for interval in (0.0, 12.0):
        plan = plan_load(jump, Load((BELLY, STATIC), exit_interval=interval), TARGET, 0.0, jump_run=0.0)
        first, second = plan.groups
        delays[interval] = second.exit_time - first.exit_time
        assert second.separation_to_previous >= 300.0 - 1e-3
    assert delays[0.0] < 12.0
    assert delays[12.0] == pytest.approx(12.0, abs=1e-9)


def test_a_wingsuit_leaves_at_least_the_exit_interval_after_the_group_before_it():
    jump = day(wind_x=-6.0, wind_z=2.0, numerics=Numerics(fidelity="fast"))
    plan = plan_load(jump, Load((WINGS, BELLY), exit_interval=20.0), TARGET, 90.0, jump_run=90.0)
    belly, wings = plan.groups
    assert wings.exit_time - belly.exit_time >= 20.0


@pytest.mark.parametrize("value", [-1.0, 61.0, math.nan, "5"])
def test_an_exit_interval_outside_0_to_60_s_is_refused(value):
    with pytest.raises(ParameterError, match=r"exit_interval: must be a finite number >= 0 and <= 60 \[s\]"):
        Load((BELLY,), exit_interval=value)


def test_groups_beside_a_scenarios_own_load_are_refused(tmp_path, capsys):
    # the file's groups replaced the scenario's, and the scenario's separation of 500 m with them
    scenario = tmp_path / "day.toml"
    scenario.write_text(
        'separation = 500.0\n[[groups]]\nname = "b"\nkind = "belly"\njumpers = 2\nopening_altitude = 1000.0\n'
    )
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    status = main(["plan", "--groups", str(groups), "--scenario", str(scenario), *OPTIONS])
    assert status == 2
    assert capsys.readouterr().err.strip() == (
        f"paratrooper: error: --groups: the scenario {scenario} has a load of its own ([[groups]], separation): "
        "give the groups in one of the two"
    )


def test_a_jump_run_in_calm_air_does_not_claim_to_fly_into_a_wind():
    jump = day(wind_x=0.0, wind_z=0.0, numerics=Numerics(fidelity="fast"))
    plan = plan_load(jump, Load((BELLY,)), TARGET, 30.0)
    assert plan.heading_rule == "no upper wind to fly into"


def test_a_wingsuits_airspeed_under_any_suits_is_refused_before_any_solve():
    # at 0.5 m/s the plan took minutes and flew a 2-hour "free fall"; at 0.1 m/s it never ended
    with pytest.raises(ParameterError, match=r"^groups: group 'w': airspeed must be a finite number >= 10 and <= "):
        Group(name="w", kind="wingsuit", jumpers=1, opening_altitude=1000.0, **{**WING, "airspeed": 0.5})


def test_a_group_whose_canopy_opens_too_low_to_land_under_is_named():
    # a group opening 1 m up was planned, with a warning of its 50-m/s impact
    low = Group("low", "belly", 1, opening_altitude=1.0, freefall_drag_area=0.5, mass=85.0)
    with pytest.raises(ParameterError, match=r"^groups: group 'low': the canopy opens too low to land under"):
        plan_load(day(), Load((low,)), TARGET, 30.0)


def test_a_groups_whole_number_of_jumpers_written_as_a_float_is_taken():
    # "jumpers must be a whole number ..., got 1.0", where --jumpers 2.0 is taken
    load = load_from_table({"groups": [{"name": "b", "kind": "belly", "jumpers": 4.0, "opening_altitude": 900.0}]})
    assert (load.groups[0].jumpers, type(load.groups[0].jumpers)) == (4, int)


def test_a_gliding_group_opens_its_own_canopy_over_a_round_canopys_settings():
    # the load's fill_time 'auto' (Knacke's, of its round canopy) and its component law were blamed on the
    # group: "group 'b': fill_time: ... got 'auto'", "group 'b': drag_law: ..."
    base = day_jump(fill_time="auto", drag_law="component", wind_x=None, wind_z=None)
    group = Group("b", "belly", 1, opening_altitude=1000.0, canopy=(("glide_canopy", "ram-air"),))
    jump = group.jump(base, 4000.0)
    assert jump.drag_law == "vector"
    assert jump.canopy.fill_time == jump.canopy.from_value("ram-air").fill_time


@pytest.mark.parametrize(("option", "value"), [("--canopy", "t10"), ("--added-mass", "5"), ("--fill-time", "2")])
def test_the_loads_canopy_options_are_refused_when_every_group_flies_its_own(option, value, tmp_path, capsys):
    # the plan was the same, to the metre, with or without them
    groups = tmp_path / "g.toml"
    groups.write_text(
        '[[groups]]\nname = "sport"\nkind = "freefly"\njumpers = 2\nopening_altitude = 900.0\n'
        'glide_canopy = { preset = "sport" }\n'
    )
    argv = ["plan", "--groups", str(groups), "--target-at", "45", "7", "--heading", "30", "--quiet"]
    assert main([*argv, option, value]) == 2
    assert capsys.readouterr().err == (
        f"paratrooper: error: {option}: is the load's canopy, and every group flies its own: it changes nothing "
        "in this jump\n"
    )


def test_a_group_with_nothing_to_vary_runs_its_jump_once(monkeypatch):
    # a static line takes no deploy_offset, the only input drawn: its 3 samples were its one jump solved 3 times
    from paratrooper.planning import dispersion
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Uniform

    given = []
    run = dispersion.run_dispersion
    monkeypatch.setattr(dispersion, "run_dispersion", lambda *a, **k: given.append(a[1:3]) or run(*a, **k))
    plan_load(
        day(numerics=Numerics(fidelity="fast")), Load((BELLY, STATIC)), TARGET, 0.0, jump_run=0.0,
        drop_zone=DropZone(radius=6000.0), uncertainty={"deploy_offset": Uniform(-50.0, 50.0)}, samples=3, seed=1,
    )  # fmt: skip
    assert sorted((len(uncertainty), n) for uncertainty, n in given) == [(0, 1), (1, 3)]


@pytest.mark.parametrize(
    ("scenario", "table", "option"),
    [
        (None, "altitude,wind_x,wind_z\n0,0,5\n6000,0,10\n", "--wind-table"),
        ('wind_table = "comp.csv"\n', "altitude,wind_x,wind_z\n0,0,5\n6000,0,10\n", "wind_table in {scenario}"),
        (
            "[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [0.0, 0.0]\nwind_z = [5.0, 10.0]\n",
            None,
            "wind_table in {scenario}",
        ),
        ("wind_z = 5.0\n", None, "wind_z in {scenario}"),
    ],
    ids=["typed table", "scenario's table file", "scenario's inline table", "scenario's wind_z"],
)
def test_a_load_without_a_track_refuses_winds_along_a_track(tmp_path, capsys, scenario, table, option):
    # measured before: the component table's wind_x was read as north and wind_z as east: a jump run of 270° planned
    # into a wind from the north-west, and a fit's scenario 74° off, each exit status 0
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    extra = []
    if table is not None:
        (tmp_path / "comp.csv").write_text(table)
    if scenario is None:
        extra = ["--wind-table", str(tmp_path / "comp.csv")]
    else:
        (tmp_path / "day.toml").write_text(scenario)
        extra = ["--scenario", str(tmp_path / "day.toml")]
    status = main(["plan", "--groups", str(groups), *OPTIONS, *extra])
    assert status == 2
    err = capsys.readouterr().err.strip()
    named = option.format(scenario=tmp_path / "day.toml")
    assert err == (
        f"paratrooper: error: {named}: is along/across --heading: give --heading (the jump run's true track), "
        "or winds on the map (a speed,direction --wind-table)"
    )


@pytest.mark.parametrize(
    ("scenario", "typed", "status"),
    [
        (None, ["--wind-x", "0", "--wind-z", "0"], 0),
        ("wind_x = 5.0\n", ["--wind-x", "0"], 0),  # the typed calm replaces the scenario's wind_x
        ("wind_x = 5.0\nwind_z = 3.0\n", ["--wind-x", "0"], 2),  # and leaves its wind_z, along the track
    ],
    ids=["typed calm", "typed calm over the scenario's", "the scenario's other component"],
)
def test_a_load_without_a_track_takes_a_typed_calm_as_a_scenarios(tmp_path, capsys, scenario, typed, status):
    # measured before: "--wind-x: is along/across --heading" for --wind-x 0, where a scenario's wind_x = 0 was taken
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    extra = []
    if scenario is not None:
        (tmp_path / "day.toml").write_text(scenario + 'drag_law = "vector"\n')
        extra = ["--scenario", str(tmp_path / "day.toml")]
    assert main(["plan", "--groups", str(groups), *OPTIONS, *extra, *typed]) == status
    err = capsys.readouterr().err
    if status == 2:
        assert f"wind_z in {tmp_path / 'day.toml'}: is along/across --heading" in err


def test_a_load_without_a_track_takes_a_speed_and_direction_table(tmp_path, capsys):
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    table = tmp_path / "polar.csv"
    table.write_text("altitude,speed,direction\n0,5,200\n6000,10,200\n")
    status = main(["plan", "--groups", str(groups), *OPTIONS, "--wind-table", str(table), "--quiet"])
    assert status == 0
    # the jump run into a wind from 200° at every altitude
    assert "jump run: true track 200.0° (into the upper wind)" in capsys.readouterr().out


def test_a_loads_scenario_with_a_missing_wind_table_names_its_key(tmp_path, capsys):
    # measured before: "--wind-table: file 'missing.csv' does not exist", an option nobody typed
    groups = tmp_path / "load.toml"
    groups.write_text(GROUPS_FILE)
    day = tmp_path / "day.toml"
    day.write_text('wind_table = "missing.csv"\n')
    assert main(["plan", "--groups", str(groups), *OPTIONS, "--scenario", str(day)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"paratrooper: error: wind_table in {day}: ")
    assert err.endswith("missing.csv' does not exist")


def test_a_loads_interruption_counts_its_samples_as_its_progress_does(monkeypatch):
    # measured before: "interrupted after 123 of 200 samples" under a progress of "297 of 400": the second group's
    # own count, of one group's samples
    from paratrooper.planning import dispersion
    from paratrooper.planning.plan import DropZone
    from paratrooper.planning.uncertainty import Normal

    run = dispersion.run_dispersion
    calls = []

    def stopped_in_the_second(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise dispersion.DispersionInterrupted(3, 4)
        return run(*args, **kwargs)

    monkeypatch.setattr(dispersion, "run_dispersion", stopped_in_the_second)
    jump = day(numerics=Numerics(fidelity="fast"))
    with pytest.raises(dispersion.DispersionInterrupted) as info:
        plan_load(
            jump, Load((BELLY, FREEFLY)), TARGET, 90.0, jump_run=90.0, drop_zone=DropZone(radius=20000.0),
            uncertainty={"wind_scale": Normal(1.0, 0.1)}, samples=4, seed=1,
        )  # fmt: skip
    assert (info.value.finished, info.value.total) == (4 + 3, 2 * 4)


def test_a_pass_flown_above_the_jumps_exit_takes_its_ground_speed_in_the_wind_there():
    # measured before: the heading into the wind at the highest group's 5000 m, the ground speed in the wind at the
    # jump's 4000 m below it (28.0 m/s for 26.0 under a sounding: 7.7 % too fast, a throw 13 m off)
    from paratrooper.physics.wind import WindTable

    still = {"atmosphere": "constant", "air_density": 1.0}
    table = WindTable((0.0, 4000.0, 6000.0), (-3.0, -10.0, -20.0), (0.0, 0.0, 0.0))
    jump = day_jump(aircraft_speed=40.0, wind_table=table, numerics=Numerics(fidelity="fast"), **still)
    high = dataclasses.replace(BELLY, name="high", jumpers=1, exit_altitude=5000.0)
    plan = plan_load(jump, Load((high, dataclasses.replace(BELLY, jumpers=1))), TARGET, 0.0, airspeed=45.0)
    assert plan.heading_rule == "into the upper wind"
    # into a wind along the track: a head wind of its whole speed, at 5000 m halfway between the rows, 15 m/s
    assert plan.ground_speed == pytest.approx(45.0 - 15.0, abs=1e-9)


def test_every_groups_exit_and_opening_is_held_to_the_pole_rule():
    # measured before: only the green light was, and a load's later exits reached 89.0024° and its openings 89.0049°
    still = {"atmosphere": "constant", "air_density": 1.0}
    jump = day(wind_x=-8.0, wind_z=0.0, numerics=Numerics(fidelity="fast"), **still)
    load = Load((BELLY, dataclasses.replace(BELLY, name="second")))  # one flight for both: names alone differ
    plan = plan_load(jump, load, GeoPoint(88.988, 7.0), 0.0)  # its farthest point is short of 89°
    assert max(abs(p.lat) for g in plan.groups for p in (g.exit, g.opening)) <= 89.0
    with pytest.raises(ParameterError, match=r"^target: the exit of group 'second', at latitude 89\.0"):
        plan_load(jump, load, GeoPoint(88.989, 7.0), 0.0)  # its green light short of 89°, the later exit beyond


def test_a_wingsuit_beside_other_groups_is_not_held_to_the_drop_zone_it_flies_back_to():
    # measured before: "group 'ws' cannot be separated on this pass: its nominal landing is 6301 m from the target",
    # whatever the heading or the ground speed: no wingsuit could be planned with other groups and a drop zone
    still = {"atmosphere": "constant", "air_density": 1.1, "numerics": Numerics(fidelity="fast")}
    belly = dataclasses.replace(BELLY, jumpers=4)
    wings = dataclasses.replace(WINGS, jumpers=1)
    plan = plan_load(day(**still), Load((belly, wings)), TARGET, 30.0, jump_run=30.0, max_landing_distance=1500.0)
    (said,) = [w for w in plan.warnings if w.startswith("'wings': its modelled flight lands ")]
    off = float(said.split(" lands ")[1].split(" m ")[0])
    landing = {g.group.name: g.landing for g in plan.groups}["wings"]
    assert off == pytest.approx(Geodesic.WGS84.Inverse(45.0, 7.0, landing.lat, landing.lon)["s12"], abs=0.5)
    assert off > 1500.0


def test_a_loads_separation_circles_are_a_kind_of_their_own_on_the_map():
    # measured before: kind "ellipse", the kind of a footprint's 1-3 sigma ellipses
    from paratrooper.io.geo import style

    still = {"atmosphere": "constant", "air_density": 1.0}
    plan = plan_load(day(numerics=Numerics(fidelity="fast"), **still), Load((BELLY,)), TARGET, 30.0)
    kinds = [f.kind for f in plan.features()]
    assert "ellipse" not in kinds
    assert kinds.count("separation") == 1
    assert style("separation").title == "half the separation about each opening"


def test_a_reach_under_a_metre_is_said_with_its_digits():
    # measured before: "its nominal landing is 339 m from the target (more than 0 m)"
    still = {"atmosphere": "constant", "air_density": 1.0}
    load = Load((BELLY, dataclasses.replace(TANDEM, jumpers=1)))
    with pytest.raises(ParameterError, match=r"\(more than 0\.001 m\)"):
        plan_load(day(numerics=Numerics(fidelity="fast"), **still), load, TARGET, 30.0, max_landing_distance=0.001)
