"""The scenario schema: one table from which the checks, the file's keys and the options are made."""

from __future__ import annotations

import ast
import dataclasses
import math
from pathlib import Path

import pytest

from paratrooper import REPORT_JUMP, ParameterError
from paratrooper.cli.main import build_parser
from paratrooper.cli.options import jump_from_args
from paratrooper.scenario import schema
from paratrooper.scenario.file import load_jump, to_toml
from paratrooper.validation import LIMITS

from .conftest import ROOT


def _jump_options(command: str) -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    group = next(g for g in sub._action_groups if g.title.startswith("jump"))
    return {flag for action in group._group_actions for flag in action.option_strings}


@pytest.mark.parametrize("command", ["simulate", "dispersion", "plan"])
def test_every_row_marked_option_is_an_option_of_every_jump(command):
    rows = {p.flag for p in (*schema.PARAMETERS.values(), *schema.SETTINGS.values()) if p.option}
    # besides the rows: the file, and the aircraft's track and airspeed, which place the jump
    assert _jump_options(command) == rows | {"--scenario", "--heading", "--airspeed"}


def test_every_number_of_the_schema_has_a_range_in_the_limits_table():
    # a number without a range would be checked as any finite number: each row must say its bounds
    rows = (*schema.PARAMETERS.values(), *schema.SETTINGS.values(), *schema.FLIGHT.values())
    numbers = [p.name for p in rows if p.kind in ("number", "whole")]
    assert [name for name in numbers if name not in LIMITS] == []


def test_the_report_jump_is_the_schemas_defaults():
    data = REPORT_JUMP.to_dict()
    expected = {**schema.defaults(), "name": "report"}
    assert {k: v for k, v in data.items() if k != "numerics"} == {k: v for k, v in expected.items() if k != "numerics"}
    assert data["numerics"] == {name: p.default for name, p in schema.SETTINGS.items()}


def test_an_absent_parameter_the_report_gives_is_written_false_and_read_back_absent():
    jump = dataclasses.replace(REPORT_JUMP, deploy_time=None, deploy_altitude=1000.0, duration=float("inf"))
    text = to_toml(jump)
    assert "deploy_time = false" in text
    assert "canopy_diameter" not in text  # absent in the report's jump too: nothing to clear
    assert schema.from_toml({"deploy_time": False, "name": "x"}) == {"deploy_time": None, "name": "x"}


def test_a_bound_is_checked_before_what_it_bounds():
    # the ground is checked first, so that the exit's message states the ground as its bound
    values = {**schema.defaults(), "ground_elevation": 6000.0}
    with pytest.raises(ParameterError, match=r"^altitude: must be a finite number > 6000 and <= 50000 \[m\]"):
        schema.check(values)


def test_guide_builds_a_scenarios_jump_as_simulate_does():
    scenario = str(ROOT / "examples" / "glide.toml")
    parser = build_parser()
    guide = jump_from_args(parser.parse_args(["guide", "--scenario", scenario, "--target", "0", "0"]))
    simulate = jump_from_args(parser.parse_args(["simulate", "--scenario", scenario]))
    assert guide == simulate


def test_no_command_line_module_asks_which_subcommand_it_serves():
    # what differs between subcommands is said by their parsers; only the entry point dispatches on the name
    paths = sorted((Path(__file__).resolve().parents[1] / "paratrooper" / "cli").glob("*.py"))
    assert len(paths) > 1  # else the loop below checks nothing
    for path in paths:
        if path.name == "main.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        asked = [
            node.lineno
            for node in ast.walk(tree)
            if (isinstance(node, ast.Attribute) and node.attr == "command")
            or (isinstance(node, ast.Constant) and node.value == "command")
        ]
        assert asked == [], f"{path.name} asks for the subcommand's name at lines {asked}"


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ("[wind_table]\na = 1", "^wind_table in .*s.toml: has no key 'a'; known: altitude, source, wind_x, wind_z$"),
        ("[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [1.0, 2.0]", "^wind_table in .*s.toml: needs wind_z$"),
        ("atmosphere_table = {a = 1}", "^atmosphere_table in .*s.toml: has no key 'a'; known: altitudes, densities, "),
        # measured before: no "did you mean", where every other table of a scenario says it
        (
            "[wind_table]\nwind_xx = [1.0]",
            "^wind_table in .*s.toml: has no key 'wind_xx'; did you mean wind_x or wind_z\\? ",
        ),
        (
            "atmosphere_table = {altitude = [0.0]}",
            "^atmosphere_table in .*s.toml: has no key 'altitude'; did you mean altitudes\\? ",
        ),
        # measured before: "has no key 'direction'; it takes altitude, wind_x, wind_z", for a sounding's layout
        (
            "[wind_table]\naltitude = [0.0]\nspeed = [1.0]\ndirection = [0.0]",
            "^wind_table in .*s.toml: has no key 'direction': an inline table gives components .*; a speed,direction table is a "
            'file \\(wind_table = "FILE.csv"\\)$',
        ),
    ],
)
def test_an_inline_tables_keys_are_its_objects_fields(tmp_path, table, message):
    path = tmp_path / "s.toml"
    path.write_text(table + "\n", encoding="utf-8")
    with pytest.raises(ParameterError, match=message):
        load_jump(path)


def _options_of(command: str) -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    return {flag for action in sub._actions for flag in action.option_strings}


def test_guides_flight_air_and_limits_are_options_made_from_the_schemas_rows():
    from paratrooper.cli.guide import JUMP_OPTIONS

    rows = [*schema.FLIGHT.values(), *(schema.PARAMETERS[n] for n in JUMP_OPTIONS)]
    rows += [schema.SETTINGS["max_time"], schema.SETTINGS["max_iter"]]
    assert {p.flag for p in rows} - _options_of("guide") == set()


def test_guides_solver_limits_keep_their_own_defaults_in_the_help():
    from paratrooper.gekko.guide import MAX_ITER, MAX_TIME

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices["guide"]
    helps = {a.option_strings[0]: a.help for a in sub._actions if a.option_strings}
    assert helps["--max-time"].endswith(f"(default {MAX_TIME:g})")
    assert helps["--max-iter"].endswith(f"(default {MAX_ITER})")


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ((1.0,), "must be two numbers (x, z) [m], got (1.0,)"),
        ("ab", "must be two numbers (x, z) [m], got 'ab'"),
        ((0.0, 2e6), "must be a finite number >= -1e+06 and <= 1e+06 [m], got 2000000.0"),
    ],
)
def test_a_points_row_takes_two_numbers_each_in_its_range(value, message):
    with pytest.raises(ParameterError) as info:
        schema.FLIGHT["start"].check(value)
    assert info.value.parameter == "start"
    assert info.value.message == message


# --- the flat attributes of a jump: one rule, for compatibility ---------------------------


def _flat_jump():
    from paratrooper.scenario.jump import Jump

    return Jump(mass=90.0, deploy_altitude=1000.0, deploy_time=None, wind_x=3.0, wind_z=-1.0, drag_law="vector")


def test_the_flat_attributes_are_the_schemas_parameters_that_are_not_a_jumps_fields():
    from paratrooper.scenario.jump import FLAT_ATTRIBUTES, Jump

    fields = {f.name for f in dataclasses.fields(Jump)}
    assert set(FLAT_ATTRIBUTES) == set(schema.PARAMETERS) - fields
    assert len(FLAT_ATTRIBUTES) == 28


@pytest.mark.parametrize("name", sorted(set(schema.PARAMETERS) - {"numerics"}))
def test_every_schema_name_reads_from_a_jump_and_a_flat_one_warns_naming_the_composed_attribute(name):
    import operator

    from paratrooper.errors import FlatParameterWarning
    from paratrooper.scenario.jump import FLAT_ATTRIBUTES

    jump = _flat_jump()
    if name not in FLAT_ATTRIBUTES:  # a field of the jump itself: no warning
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("error", FlatParameterWarning)
            assert getattr(jump, name) == jump.flat[name]
        return
    composed = schema.PARAMETERS[name].composed
    instead = f"jump.{composed}" if composed is not None else f"jump.flat[{name!r}]"
    with pytest.warns(FlatParameterWarning, match=rf"^Jump\.{name} is deprecated: use ") as seen:
        value = getattr(jump, name)
    assert str(seen[0].message) == f"Jump.{name} is deprecated: use {instead}"
    assert seen[0].filename == __file__  # the warning points at the line that read it
    assert value == jump.flat[name]
    if composed is not None:
        assert operator.attrgetter(composed)(jump) == value


def test_a_name_that_is_no_parameter_is_an_attribute_error_without_a_warning():
    import warnings

    from paratrooper.errors import FlatParameterWarning

    jump = _flat_jump()
    with warnings.catch_warnings():
        warnings.simplefilter("error", FlatParameterWarning)
        with pytest.raises(AttributeError, match="no attribute 'wind_speed'"):
            _ = jump.wind_speed  # type: ignore[attr-defined]


def test_the_test_suite_turns_the_packages_own_flat_reads_into_errors():
    # the package reads its jumps' composed objects only: the suite's filter makes any flat read fail
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "error::paratrooper.errors.FlatParameterWarning" in config["filterwarnings"]


def test_building_simulating_and_writing_a_jump_reads_no_flat_attribute(tmp_path):
    import warnings

    from paratrooper.errors import FlatParameterWarning
    from paratrooper.gekko.simulation import simulate

    with warnings.catch_warnings():
        warnings.simplefilter("error", FlatParameterWarning)
        jump = _flat_jump().with_(altitude=1500.0, duration=math.inf)
        path = tmp_path / "jump.toml"
        path.write_text(to_toml(jump))
        again = load_jump(path)
        result = simulate(again.with_(numerics=dataclasses.replace(again.numerics, fidelity="fast")))
    assert again == jump
    assert result.landing is not None


def test_a_key_typed_in_other_capitals_is_the_first_meant():
    # measured before: Wind_X was "did you mean wind_z or wind_x?"
    from paratrooper.validation import known_names

    assert known_names("Wind_X", ["wind_x", "wind_z", "mass"]).startswith("did you mean wind_x or wind_z? ")
    # measured before: no "did you mean" at all for a name in capitals
    assert known_names("DEPLOY_ALTITUDE", ["deploy_altitude", "mass"]).startswith("did you mean deploy_altitude? ")
