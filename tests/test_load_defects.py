"""A load's plan: a wind varied over a wind table, read-only tables and a hash, a wingsuit's drag area, the seed."""

from __future__ import annotations

import copy
import dataclasses
import json
import pickle
from pathlib import Path

import pytest

from paratrooper import REPORT_JUMP, ParameterError, run_dispersion
from paratrooper.io.geo import GeoPoint
from paratrooper.planning import plan
from paratrooper.planning.load import Group, GroupPlan, Load, LoadPlan, load_from_table, plan_load
from paratrooper.planning.plan import DropZone, Probability
from paratrooper.planning.uncertainty import Normal
from paratrooper.scenario.file import load_jump

TARGET = GeoPoint(45.0, 7.0)
WINDY = Path(__file__).parents[1] / "examples" / "windy.toml"
BELLY = Group(name="a", kind="belly", jumpers=2, opening_altitude=1000.0)


def no_solve(*args, **kwargs):
    raise AssertionError("solved before the uncertainty was checked")


@pytest.mark.parametrize("name", ["wind_x", "wind_z"])
@pytest.mark.parametrize("zone", [None, DropZone(radius=300.0)], ids=["no-zone", "zone"])
def test_a_wind_varied_over_the_days_wind_table_is_refused_before_any_solve(monkeypatch, name, zone):
    """A drawn uniform wind would replace the sounding and plan the load in calm air: refused as the dispersion does."""
    jump = load_jump(WINDY, ground_elevation=0.0)
    assert jump.flat["wind_table"] is not None  # the day's wind is its sounding's
    uncertainty = {name: Normal(0.0, 1.0)}
    with pytest.raises(ParameterError) as dispersion_error:  # the dispersion's own refusal of the same input
        run_dispersion(jump, uncertainty, 4, 1)
    monkeypatch.setattr(plan, "simulate_to_ground", no_solve)
    with pytest.raises(ParameterError) as info:
        plan_load(jump, Load((BELLY,)), TARGET, 30.0, drop_zone=zone, uncertainty=uncertainty, samples=4, seed=1)
    assert info.value.parameter == f"uncertainty {name!r}"
    assert "wind_table gives the wind" in info.value.message
    assert "wind_scale" in info.value.message
    assert str(info.value) == str(dispersion_error.value)


DESCENT = {
    "rate": 5.2,
    "freefall_rate": 53.6,
    "mass": 85.0,
    "gravity": 9.81,
    "density": 1.225,
    "preset": "T-10",
    "source": {"label": "T-10", "rates": (6.7, 7.3), "masses": (100.0, 160.0)},
    "inside": False,
}


def group_plan(**changes):
    """A group's plan built by hand, its canopy descent a table of plain values."""
    point = GeoPoint(45.0, 7.0)
    fields = dict(
        group=BELLY, order=0, exit_time=0.0, exit=point, throw=(-300.0, 10.0), opening_time=45.0, opening=point,
        opening_height=1000.0, landing=point, landing_offset=(-900.0, 40.0), separation_to_previous=None,
        probability=Probability(3, 4), canopy_descent=copy.deepcopy(DESCENT),
    )  # fmt: skip
    return GroupPlan(**{**fields, **changes})


def test_a_group_plans_canopy_descent_cannot_be_changed_and_its_json_is_the_table():
    given = copy.deepcopy(DESCENT)
    g = group_plan(canopy_descent=given)
    with pytest.raises(TypeError):
        g.canopy_descent["rate"] = -1.0
    with pytest.raises(TypeError):
        g.canopy_descent["source"]["label"] = "x"
    given["rate"] = -1.0  # the caller's own table is not the plan's
    given["source"]["label"] = "x"
    assert g.canopy_descent["rate"] == 5.2
    assert g.canopy_descent["source"]["label"] == "T-10"
    # the JSON layout as before: plain dicts holding the table's values
    out = g.to_dict()["canopy_descent"]
    assert type(out) is dict
    assert type(out["source"]) is dict
    assert out == DESCENT
    assert json.loads(json.dumps(g.to_dict()))["canopy_descent"] == json.loads(json.dumps(DESCENT))
    out["rate"] = 0.0  # a plain copy: changing it leaves the plan as it was
    assert g.canopy_descent["rate"] == 5.2


def test_a_group_plan_and_a_load_plan_are_hashable_and_equal_to_their_copies():
    g = group_plan()
    same = group_plan()
    assert g == same
    assert hash(g) == hash(same)
    assert len({g, same, dataclasses.replace(g, exit_time=1.0)}) == 2
    back = pickle.loads(pickle.dumps(g))
    assert back == g
    assert hash(back) == hash(g)
    with pytest.raises(TypeError):
        back.canopy_descent["rate"] = -1.0
    lp = LoadPlan(
        target=TARGET, heading=30.0, heading_rule="given", ground_speed=40.0, start=TARGET, separation=300.0,
        groups=(g,), warnings=(), order_rule="increasing throw",
    )  # fmt: skip
    assert hash(lp) == hash(pickle.loads(pickle.dumps(lp)))


def test_a_wingsuit_group_without_a_drag_area_is_refused_when_made_as_a_tracking_group_is():
    """Both kinds have no default drag area: the group is refused by name when it is made, not when planned."""
    wing = {"glide_ratio": 2.5, "airspeed": 40.0, "lateral_offset": 300.0}
    with pytest.raises(ParameterError) as tracking:
        Group(name="g", kind="tracking", jumpers=1, opening_altitude=1200.0)
    with pytest.raises(ParameterError) as wingsuit:
        Group(name="g", kind="wingsuit", jumpers=1, opening_altitude=1200.0, **wing)
    for info, kind in ((tracking, "tracking"), (wingsuit, "wingsuit")):
        assert info.value.parameter == "groups"
        assert info.value.message.startswith(f"group 'g': a {kind} group needs freefall_drag_area [m²] (")
    table = {"groups": [{"name": "g", "kind": "wingsuit", "jumpers": 1, "opening_altitude": 1200.0, **wing}]}
    with pytest.raises(ParameterError) as from_file:
        load_from_table(table)
    assert str(from_file.value) == str(wingsuit.value)
    # with one, the group is made
    group = Group(name="g", kind="wingsuit", jumpers=1, opening_altitude=1200.0, freefall_drag_area=0.6, **wing)
    assert group.drag_area == 0.6


@pytest.mark.parametrize("seed", ["x", -1, True, 2.5])
@pytest.mark.parametrize("dispersed", [False, True], ids=["no-dispersion", "dispersion"])
def test_a_bad_seed_is_refused_by_its_own_name_before_any_solve(monkeypatch, seed, dispersed):
    """The seed is named as plan_load takes it (not the dispersion's rng), and checked when no dispersion runs."""
    jump = load_jump(WINDY, ground_elevation=0.0)
    run = {"drop_zone": DropZone(radius=300.0), "uncertainty": {"wind_scale": Normal(1.0, 0.1)}} if dispersed else {}
    monkeypatch.setattr(plan, "simulate_to_ground", no_solve)
    with pytest.raises(ParameterError) as info:
        plan_load(jump, Load((BELLY,)), TARGET, 30.0, samples=4, seed=seed, **run)
    assert info.value.parameter == "seed"
    assert "from 0 to" in info.value.message


def low_load(folder: Path, vary: str, samples: int) -> list[str]:
    """The plan of a belly group opening at 1000 m and a hop-and-pop opening at 25 m, varied by `vary`."""
    groups = folder / "two.toml"
    groups.write_text(
        'separation = 300\n[[groups]]\nname = "belly"\nkind = "belly"\njumpers = 4\nopening_altitude = 1000.0\n'
        '[[groups]]\nname = "low"\nkind = "hop-and-pop"\njumpers = 1\nopening_altitude = 25.0\n',
        encoding="utf-8",
    )
    argv = ["plan", "--groups", str(groups), "--heading", "90", "--target-at", "45", "7", "--altitude", "1500"]
    argv += ["--drag-law", "vector", "--canopy-diameter", "7", "--canopy-cd", "0.8", "--atmosphere", "isa"]
    return [*argv, "--dz-radius", "3000", "--vary", vary, "--samples", str(samples), "--seed", "1"]


def test_a_groups_hard_landings_are_said_in_the_loads_warnings(tmp_path, capsys):
    # measured before: the group opening at 25 m had P(in DZ) 0.750 in a 3-km zone, its hard landings counted as
    # misses without a word in the text or the JSON
    import json

    from paratrooper.cli.main import main

    out = tmp_path / "l.json"
    argv = low_load(tmp_path, "deploy-offset=uniform:-24:24", 8)
    assert main([*argv, "--json", str(out)]) == 0
    warnings = json.loads(out.read_text(encoding="utf-8"))["warnings"]
    hard = [w for w in warnings if "status 'hard landing'" in w]
    assert [w.split(":")[0] for w in hard] == ["'low'"]
    assert "warning: 'low': " in capsys.readouterr().out


def test_a_loads_draw_that_makes_no_jump_is_named_as_typed(tmp_path, capsys):
    # measured before: "uncertainty 'deploy_offset': draws -990 ...", the library's name for the --vary typed
    from paratrooper.cli.main import main

    assert main(low_load(tmp_path, "deploy-offset=choice:0:-990", 6)) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("paratrooper: error: --vary deploy-offset=choice:0:-990: draws -990, which makes no jump")


def test_a_second_pass_that_is_no_bool_is_refused():
    # measured before: second_pass="no" was a second pass
    with pytest.raises(ParameterError, match="^second_pass: must be True or False, got 'no'$"):
        plan_load(REPORT_JUMP, Load((BELLY,)), TARGET, 30.0, second_pass="no")


def test_members_with_a_load_are_given_their_own_advice(capsys):
    # measured before: "--members: does not apply to a load of groups (--groups) yet: give one --time"
    from paratrooper.cli.main import main

    load = str(Path(__file__).parent.parent / "examples" / "load.toml")
    weather = [
        "--weather",
        str(Path(__file__).parent / "data" / "era5-euroc-excerpt.nc"),
        "--time",
        "2022-10-14T12:00Z",
    ]
    argv = ["plan", "--groups", load, "--target-at", "39.45", "-8.3", "--heading", "90", *weather]
    assert main([*argv, "--members", "all"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --members: does not apply to a load of groups (--groups) yet: give one --member, or "
        "leave it out"
    ]


# "a " and " a" beside "a": two groups the plan's table showed alike
@pytest.mark.parametrize("name", [5, "", "  ", "a\nb", "a\0b", "a ", " a"])
def test_a_groups_name_that_is_no_string_is_shown_as_given(name):
    # measured before: "every group needs a name (a non-empty string)", the value not said
    from paratrooper.planning.load import Group

    with pytest.raises(
        ParameterError,
        match=r"^groups: every group needs a name \(a non-empty string of printable characters, without spaces at "
        r"its ends\), got ",
    ):
        Group(name=name, kind="belly", jumpers=2, opening_altitude=1000.0)


def test_the_loads_table_shows_each_groups_name_whole():
    # measured before: "belly team alpha one" and "... two" both shown as "belly team alpha" (16 characters)
    from paratrooper.planning.load import load_text

    plan = group_plan()
    names = ["belly team alpha one", "belly team alpha two"]
    groups = [dataclasses.replace(plan, group=dataclasses.replace(plan.group, name=n)) for n in names]
    load = LoadPlan(
        target=TARGET, heading=30.0, heading_rule="given", ground_speed=40.0, start=TARGET, separation=300.0,
        groups=tuple(groups), warnings=(), order_rule="increasing throw",
    )  # fmt: skip
    text = load_text(load)
    rows = [line for line in text.splitlines() if line.startswith("belly team")]
    assert [row[: len(names[0])] for row in rows] == names
    assert len({row.index(" belly ") for row in rows}) == 1  # the kind column after the whole names


def test_a_loads_atmosphere_over_a_lumped_base_canopy_is_the_groups_to_take(tmp_path, capsys):
    # measured before: "'isa' applies to drag given as areas (freefall_drag_area, canopy_diameter); lumped
    # coefficients already include the air density", of a wingsuit group that gave its free fall's area; then
    # "a load's groups fly the base jump's canopy, here a lumped coefficient": a jump of an area free fall under
    # a lumped canopy takes the atmosphere in simulate, and each group's jump is one
    from paratrooper.cli.main import main

    groups = tmp_path / "ws.toml"
    groups.write_text(
        '[[groups]]\nname = "ws"\nkind = "wingsuit"\njumpers = 2\nopening_altitude = 1000.0\nglide_ratio = 2.5\n'
        "airspeed = 40.0\nfreefall_drag_area = 0.5\nlateral_offset = 300.0\n"
    )
    argv = ["plan", "--groups", str(groups), "--target-at", "45", "7", "--heading", "90", "--altitude", "4000"]
    assert main([*argv, "--drag-law", "vector", "--atmosphere", "isa", "--fidelity", "fast", "--quiet"]) == 0


def test_members_with_a_load_and_no_weather_are_refused_for_the_weather(capsys):
    # measured before: "give one --member, or leave it out", and --member then "applies to a weather file"
    from paratrooper.cli.main import main

    load = str(Path(__file__).parent.parent / "examples" / "load.toml")
    assert main(["plan", "--groups", load, "--target-at", "45", "7", "--heading", "90", "--members", "all"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --members: applies to a weather file: give --weather FILE"
    ]


def test_a_loads_other_atmosphere_refusals_are_left_as_they_are(capsys, tmp_path):
    # measured before: "give either --atmosphere constant or --atmosphere-table, not both applies to drag given as
    # areas, and a load's groups fly ...": the lumped canopy's words glued to another refusal
    from paratrooper.cli.main import main

    load = str(Path(__file__).parent.parent / "examples" / "load.toml")
    table = tmp_path / "atm.csv"
    table.write_text("altitude,temperature,pressure,density\n0,288.15,101325,1.225\n10000,223.15,26500,0.41\n")
    argv = ["plan", "--groups", load, "--target-at", "45", "7", "--heading", "9", "--atmosphere", "constant"]
    assert main([*argv, "--atmosphere-table", str(table)]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --atmosphere-table: give either --atmosphere constant or --atmosphere-table, not both"
    ]


def test_a_load_with_times_and_no_weather_is_refused_for_the_weather(capsys):
    # measured before: "give one --time", and --time then "applies to a weather file"
    from paratrooper.cli.main import main

    load = str(Path(__file__).parent.parent / "examples" / "load.toml")
    argv = ["plan", "--groups", load, "--target-at", "45", "7", "--heading", "9"]
    assert main([*argv, "--times", "2022-10-14T12:00Z", "2022-10-14T13:00Z"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --times: sweeps the times of a weather file: give --weather FILE"
    ]


OWN_CANOPIES = (
    '[[groups]]\nname = "a"\nkind = "belly"\njumpers = 2\nopening_altitude = 1000.0\ncanopy_diameter = 7.0\n'
    'canopy_cd = 0.56\n\n[[groups]]\nname = "b"\nkind = "freefly"\njumpers = 2\nopening_altitude = 1200.0\n'
    "canopy_diameter = 6.0\ncanopy_cd = 0.7\n"
)


def test_a_load_whose_groups_all_fly_their_own_canopies_takes_the_standard_atmosphere(tmp_path, capsys):
    # measured before: "--atmosphere: 'isa' applies to drag given as areas (...)", of the base jump's lumped canopy,
    # which no group flies; the canopy options it asked for were then refused as changing nothing
    from paratrooper.cli.main import main
    from paratrooper.scenario.file import apply_layer
    from paratrooper.scenario.jump import Jump

    groups = tmp_path / "own.toml"
    groups.write_text(OWN_CANOPIES)
    out = tmp_path / "own.json"
    argv = ["plan", "--groups", str(groups), "--target-at", "45", "7", "--heading", "30", "--drag-law", "vector"]
    assert main([*argv, "--atmosphere", "isa", "--fidelity", "fast", "--quiet", "--json", str(out)]) == 0
    opened = [g["opening"]["t"] for g in json.loads(out.read_text())["groups"]]
    # the same load over a base of another canopy of areas: the groups' own canopies fly, not the base's
    layer = {"canopy_diameter": 9.5, "canopy_cd": 0.8, "atmosphere": "isa", "drag_law": "vector", "duration": "ground"}
    base = Jump.from_dict(apply_layer(REPORT_JUMP.to_dict(), {**layer, "numerics": {"fidelity": "fast"}}))
    library = plan_load(base, load_from_table(tomllib_loads(OWN_CANOPIES)), GeoPoint(45.0, 7.0), 30.0)
    assert opened == pytest.approx([g.opening_time for g in library.groups], rel=1e-9)
    # and the atmosphere is flown: in the thin air aloft the free fall is faster and the opening earlier
    still = tmp_path / "still.json"
    assert main([*argv, "--fidelity", "fast", "--quiet", "--json", str(still)]) == 0
    constant = [g["opening"]["t"] for g in json.loads(still.read_text())["groups"]]
    assert all(t < c - 1.0 for t, c in zip(opened, constant, strict=True)), (opened, constant)


def tomllib_loads(text):
    import tomllib

    return tomllib.loads(text)


@pytest.mark.parametrize(
    ("scenario", "typed"),
    [
        # measured before: "atmosphere in s.toml: 'isa' applies to drag given as areas", where --atmosphere isa ran
        ('name = "s"\natmosphere = "isa"\n', []),
        # measured before: "--ground-elevation: 2000 leaves the deploy_altitude in s.toml out of range ...: give
        # --deploy-altitude too", and --deploy-altitude then refused as the groups' own opening height
        (
            'name = "s"\nground_elevation = 1000.0\naltitude = 4000.0\ndeploy_altitude = 1500.0\n'
            "canopy_diameter = 7.0\ncanopy_cd = 0.56\nduration = inf\n",
            ["--ground-elevation", "2000", "--altitude", "6000"],
        ),
    ],
    ids=["scenario's atmosphere", "scenario's pull"],
)
def test_a_scenarios_free_fall_and_pull_flown_by_no_group_do_not_refuse_the_load(tmp_path, capsys, scenario, typed):
    from paratrooper.cli.main import main

    groups = tmp_path / "own.toml"
    groups.write_text(OWN_CANOPIES)
    day = tmp_path / "s.toml"
    day.write_text(scenario)
    argv = ["plan", "--groups", str(groups), "--scenario", str(day), "--target-at", "45", "7", "--heading", "30"]
    argv += ["--altitude", "4000", *typed] if not typed else typed
    assert main([*argv, "--drag-law", "vector", "--fidelity", "fast", "--quiet"]) == 0, capsys.readouterr().err


def test_two_group_names_that_look_alike_in_other_unicode_forms_are_one_name():
    # measured before: "é" and "e" with a combining accent were two groups, shown alike in the table
    from paratrooper.planning.load import Group

    groups = [Group(name=n, kind="belly", jumpers=2, opening_altitude=1000.0) for n in ("\u00e9", "e\u0301")]
    with pytest.raises(ParameterError, match=r"^groups: group names must differ; 'é' is given twice$"):
        Load(groups=tuple(groups), separation=300.0)


@pytest.mark.parametrize(
    ("line", "key"), [('deploy_altitude = "abc"', "deploy_altitude"), ("drag_freefall = -3.0", "drag_freefall")]
)
def test_a_scenarios_broken_pull_or_free_fall_is_refused_though_no_group_flies_it(tmp_path, capsys, line, key):
    # measured before: taken without a word, once the base flew stand-ins in their place
    from paratrooper.cli.main import main

    groups = tmp_path / "own.toml"
    groups.write_text(OWN_CANOPIES)
    day = tmp_path / "s.toml"
    day.write_text(f"heading = 90.0\n{line}\n")
    argv = ["plan", "--groups", str(groups), "--scenario", str(day), "--target-at", "45", "7", "--altitude", "4000"]
    assert main([*argv, "--fidelity", "fast", "--quiet"]) == 2
    assert capsys.readouterr().err.startswith(f"paratrooper: error: {key} in {day}: must be a finite number")


def test_a_groups_gliding_canopy_bound_the_loads_gravity_set_says_so(tmp_path, capsys):
    from paratrooper.cli.main import main

    # measured before: "group 'braked': mass: must be from 313.9 to 98060 kg ..., got 85 kg", of a mass the group
    # does not give (its kind's), where the typed --gravity 0.1 set the bound: under 9.81 m/s² the load runs
    groups = tmp_path / "g.toml"
    groups.write_text(
        'separation = 300.0\n[[groups]]\nname = "braked"\nkind = "belly"\njumpers = 1\nopening_altitude = 1000.0\n'
        '[groups.glide_canopy]\npreset = "sport"\nbrakes = 1.0\nbrake_airspeed = 0.5\nbrake_glide_ratio = 1.0\n',
        encoding="utf-8",
    )
    argv = ["plan", "--heading", "90", "--target-at", "45", "7", "--groups", str(groups), "--gravity", "0.1", "--quiet"]
    assert main(argv) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(
        f"paratrooper: error: --groups: {groups}: group 'braked': the load's gravity of 0.1 m/s² leaves its mass out of "
        "range (must be from 313.9 to 98060 kg for the glide canopy "
    )
