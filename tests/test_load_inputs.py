"""A load plan's inputs from Python: each refused by name before any solve, and a group's canopy as documented."""

from __future__ import annotations

import math

import pytest

from paratrooper import ParameterError
from paratrooper.io.geo import GeoPoint
from paratrooper.planning import load as loads
from paratrooper.planning.load import Group, Load, plan_load
from paratrooper.scenario.jump import Jump

TARGET = GeoPoint(45.0, 7.0)
LOAD = Load((Group("belly", "belly", 4, 1000.0), Group("ff", "freefly", 2, 1000.0)))


@pytest.fixture
def no_solve(monkeypatch):
    """Fail a test whose input reaches the groups' flights."""

    def never(*args, **kwargs):
        raise AssertionError("the groups were flown before the input was refused")

    monkeypatch.setattr(loads, "_flights", never)


@pytest.mark.parametrize("value", [math.nan, -5.0, 0.0, math.inf, "x"])
def test_a_bad_largest_landing_distance_is_refused_by_name_before_any_solve(value, no_solve):
    # measured before: NaN planned with no check and no warning; -5 and "x" failed after 8-10 s of solving
    with pytest.raises(ParameterError) as refused:
        plan_load(Jump(), LOAD, TARGET, 30.0, max_landing_distance=value)
    assert refused.value.parameter == "max_landing_distance"


@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0, "4000"])
def test_a_bad_exit_height_is_refused_by_name_before_any_solve(value, no_solve):
    # measured before: NaN was blamed on the wind table's file, inf on group 'belly''s altitude, "4000" a TypeError
    with pytest.raises(ParameterError) as refused:
        plan_load(Jump(), LOAD, TARGET, 30.0, exit_height=value)
    assert refused.value.parameter == "exit_height"


def test_groups_in_a_list_in_place_of_a_load_are_a_type_error_naming_load(no_solve):
    # measured before: AttributeError: 'list' object has no attribute 'groups'
    with pytest.raises(TypeError) as refused:
        plan_load(Jump(), list(LOAD.groups), TARGET, 30.0)
    assert str(refused.value).startswith("load must be a Load (read_load(path), or Load(groups=")
    assert str(refused.value).endswith("got list")


def test_a_groups_canopy_as_a_dict_is_the_same_group_as_its_pairs():
    # the docstring's dict failed with "too many values to unpack (expected 2)"
    table = Group("a", "belly", 1, 1000.0, canopy={"canopy_cd": 0.8, "canopy_diameter": 7.0})
    pairs = Group("a", "belly", 1, 1000.0, canopy=[["canopy_cd", 0.8], ["canopy_diameter", 7.0]])
    assert table.canopy == (("canopy_cd", 0.8), ("canopy_diameter", 7.0))
    assert pairs == table
    assert hash(pairs) == hash(table)


def test_a_groups_canopy_that_is_no_table_is_refused_naming_the_group():
    with pytest.raises(ParameterError) as refused:
        Group("a", "belly", 1, 1000.0, canopy="mc6")
    assert str(refused.value) == (
        "groups: group 'a': canopy must be a table of canopy keys (a dict, or (key, value) pairs), got 'mc6'"
    )


def test_a_load_of_a_list_of_groups_is_a_hashable_load():
    # a list was kept, and the frozen load was unhashable
    listed = Load(list(LOAD.groups))
    assert listed == LOAD
    assert hash(listed) == hash(LOAD)


def test_a_load_of_what_are_no_groups_is_refused_naming_groups():
    with pytest.raises(ParameterError) as refused:
        Load(("belly",))
    assert refused.value.parameter == "groups"


@pytest.mark.parametrize(
    ("kind", "speed", "mass"), [("belly", 53.6, 85.0), ("freefly", 71.5, 85.0), ("tandem", 53.6, 180.0)]
)
def test_the_default_drag_areas_the_docs_state_are_the_closed_forms(kind, speed, mass):
    # the page said 0.475 and 1.005 m², where 2·m·g₀/(ρ₀·v²) is 0.4737 and 1.0031
    from pathlib import Path

    closed = 2.0 * mass * 9.80665 / (1.225 * speed**2)
    page = (Path(__file__).resolve().parent.parent / "docs" / "load.md").read_text(encoding="utf-8")
    assert f"{closed:.3f} m²" in page
    assert loads.default_drag_area(kind) == pytest.approx(closed, rel=1e-12)
