"""A thin layer of a wind table: rows too close refused, a sharp bend fitted along the path, landings against scipy.

The tester's table: 1 m/s at the ground, 2 m/s at 3000 m, 6 m/s a gap above it and 8 m/s at 6000 m,
crossed in the free fall of the report's jump (pulled at 60 s, so solved on fixed-time pieces of 1-s
elements at both fidelities).
"""

import dataclasses
import re

import numpy as np
import pytest

from paratrooper import Numerics, ParameterError, build_model, simulate
from paratrooper.cli.main import main
from paratrooper.physics.state import State
from paratrooper.physics.wind import MAX_EXACT_BEND, MIN_ROW_SPACING, WindTable

from .reference import reference_jump
from .test_wind import T_TOL, VECTOR, X_TOL

WIND_X = (1.0, 2.0, 6.0, 8.0)


def layer(gap, base=3000.0):
    """The tester's table: 4 m/s more wind across a layer `gap` [m] thick at `base` [m]."""
    return WindTable((0.0, base, base + gap, 6000.0), WIND_X, (0.0,) * 4)


# --- rows too close for the model -------------------------------------------------------


@pytest.mark.parametrize(
    ("altitude", "message"),
    [
        # before: accepted; the report's jump then landed 0.34 m off scipy at accurate
        (
            (0.0, 3000.0, 3000.01, 6000.0),
            r"3000\.01 m \(row 3 of the table\) is 0\.01 m above 3000 m \(row 2\), the wind changing by 4 m/s",
        ),
        # before: accepted; GEKKO did not converge at accurate (1 mm: NotConverged after 6.6 s)
        ((0.0, 3000.0, 3000.001, 6000.0), r"3000\.001 m \(row 3 of the table\) is 0\.001 m above 3000 m \(row 2\)"),
        # before: accepted, and the slopes overflowed (numpy's RuntimeWarnings) before GEKKO failed
        ((0.0, 5e-324, 3000.0, 6000.0), r"4\.94\d*e-324 m \(row 2 of the table\) is 4\.94e-324 m above 0 m \(row 1\)"),
    ],
    ids=["1 cm", "1 mm", "5e-324 m"],
)
def test_rows_closer_than_the_least_spacing_are_refused_by_the_table(altitude, message):
    start = "^wind_table: altitudes must be at least 0.1 m apart where the wind changes, and 1 m for each 150 m/s of the change; "
    with pytest.raises(ParameterError, match=start + message):
        WindTable(altitude, WIND_X, (0.0,) * 4)


def test_the_refusal_names_the_wind_table():
    with pytest.raises(ParameterError) as info:
        layer(0.05)
    assert info.value.parameter == "wind_table"


def test_closer_rows_with_the_same_wind_are_taken():
    # a layer of no shear bends nothing: a weather file's ground row at 491 m, held at the wind of its
    # lowest level 3.8 cm above (tests/data/wyoming-sounding.txt), was refused by the spacing alone
    table = WindTable((491.0, 491.037928, 6000.0), (2.0, 2.0, 8.0), (1.0, 1.0, 0.0))
    assert table.kinks == 2


def test_rows_written_the_least_spacing_apart_are_taken():
    # 3000.1 - 3000 is 0.09999999999990905 in floats: rows written 0.1 m apart are that far apart
    assert layer(MIN_ROW_SPACING).altitude[2] == 3000.1


def test_the_cli_refuses_rows_a_millimetre_apart_in_one_line_before_any_solve(tmp_path, monkeypatch, capsys):
    # before: `simulate` solved for seconds and exited 1, "did not converge"
    monkeypatch.chdir(tmp_path)
    (tmp_path / "near.csv").write_text("altitude,wind_x,wind_z\n0,1,0\n3000,2,0\n3000.001,6,0\n6000,8,0\n")
    status = main(["simulate", "--wind-table", "near.csv", "--drag-law", "vector", "--duration", "ground"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1, err
    assert re.match(r"paratrooper: error: --wind-table: .*must be at least 0\.1 m apart", err[0]), err


# --- how sharply a table bends for the elements -----------------------------------------


def test_the_bend_sums_the_change_of_slope_inside_each_element_times_its_drop_and_duration():
    # both rows of the layer inside the second element (60 m in 1 s): slopes 1/3000, 0.4 and 2/2990
    track = np.array([3100.0, 3040.0, 2980.0, 2920.0])
    expected = ((0.4 - 1.0 / 3000.0) + (0.4 - 2.0 / 2990.0)) * 60.0 * 1.0
    assert layer(10.0).bend(track, np.arange(4.0)) == pytest.approx(expected, rel=1e-12)


def test_a_row_at_a_grid_point_bends_between_elements_and_counts_nothing():
    track = np.array([3100.0, 3010.0, 3000.0, 2900.0])
    assert layer(10.0).bend(track, np.arange(4.0)) == 0.0


def _parameters(table):
    """GEKKO parameters of a 5-s free-fall model at 60 m/s from 3100 m (1-s elements) under `table`."""
    start = State(t=0.0, x=0.0, y=3100.0, vx=0.0, vy=-60.0)
    with build_model(dataclasses.replace(VECTOR, wind_table=table), np.linspace(0.0, 5.0, 6), start=start) as model:
        return len(model.gekko._parameters)


#: 1 m/s at the ground, 2 at 3000 m, 8 at 6000 m: a change of slope of 1/600 per m at 3000 m,
#: 0.1 m of bend over a 60-m element, within MAX_EXACT_BEND.
GENTLE = WindTable((0.0, 3000.0, 6000.0), (1.0, 2.0, 8.0), (0.0, 0.0, 0.0))


def test_a_thin_layer_on_a_free_falls_elements_is_fitted_along_the_path():
    # the fit's eight parameters (its element, its length, three coefficients a component); before,
    # one hinge per row, as for the gentle table (a bend of 48 m against MAX_EXACT_BEND's 0.3 m)
    assert _parameters(layer(10.0)) == _parameters(GENTLE) + 8


def test_a_gentle_table_keeps_one_hinge_per_row():
    # its bend is within MAX_EXACT_BEND: no parameter, as under a uniform wind
    assert GENTLE.bend(np.array([3100.0, 3040.0, 2980.0]), np.arange(3.0)) < MAX_EXACT_BEND
    assert _parameters(GENTLE) == _parameters(WindTable((0.0, 6000.0), (2.0, 2.0), (0.0, 0.0)))


# --- landings against scipy -------------------------------------------------------------


@pytest.mark.parametrize("fidelity", ["fast", "accurate"])  # 1 and 2 s
def test_a_thin_layer_crossed_in_free_fall_lands_where_scipy_says(fidelity):
    # 4 m/s between rows 10 m apart, inside one 62-m element of the free fall. Before: 0.305 m off
    # scipy at both fidelities (the hinges are exact in the model, but the collocation cannot follow
    # a bend inside an element); fitted along the path: 1.6e-4 m at fast, 1.1e-4 m at accurate
    jump = dataclasses.replace(VECTOR, wind_table=layer(10.0), numerics=Numerics(fidelity=fidelity))
    r = simulate(jump)
    t, s = reference_jump(jump)["landing"]
    assert r.landing.x == pytest.approx(s[0], abs=X_TOL)
    assert r.landing.t == pytest.approx(t, abs=T_TOL)


@pytest.mark.parametrize(
    ("change", "spacing", "advice"),
    [(45.0, 0.1, "0.3"), (200.0, 0.5, "1.34"), (-40.0, 0.2, "0.267"), (40.01, 0.2, "0.267")],
    ids=["45 m/s in 0.1 m", "200 m/s in 0.5 m", "-40 m/s in 0.2 m", "40.01 m/s in 0.2 m"],
)
def test_a_step_steeper_than_the_model_follows_is_refused_with_the_spacing_it_needs(change, spacing, advice):
    # measured before: taken, and at accurate "the solver found no solution" far above the layer, in free fall
    # (45 m/s across 0.1 m: 450 (m/s)/m; 200 across 0.5 m: 400; -40 across 0.2 m: 200); the advice is rounded up, so
    # that following it is allowed (0.20005 m was advised as 0.2, refused again)
    altitude = (0.0, 1500.0, 1500.0 + spacing, 4600.0)
    wind = (0.0, -change / 2, change / 2, change / 2)
    with pytest.raises(ParameterError, match=rf"write this step as rows {advice} m apart$"):
        WindTable(altitude, wind, (0.0,) * 4)
    apart = (0.0, 1500.0, 1500.0 + float(advice), 4600.0)
    assert WindTable(apart, wind, (0.0,) * 4).altitude == apart


def test_a_scale_that_steepens_a_step_past_the_rule_is_named_as_the_scale_typed(tmp_path, monkeypatch, capsys):
    # measured before: "scale: 3 takes the table's winds out of range", naming neither --wind-scale nor the key
    monkeypatch.chdir(tmp_path)
    (tmp_path / "step.csv").write_text("altitude,wind_x,wind_z\n0,0,0\n1500,0,0\n1500.2,20,0\n5000,20,0\n")
    (tmp_path / "day.toml").write_text('drag_law = "vector"\nwind_table = "step.csv"\nwind_scale = 3.0\n')
    for argv, named in (
        (["--wind-table", "step.csv", "--drag-law", "vector", "--wind-scale", "3"], "--wind-scale"),
        (["--scenario", "day.toml"], "wind_scale in day.toml"),
    ):
        assert main(["simulate", *argv]) == 2
        assert capsys.readouterr().err.startswith(
            f"paratrooper: error: {named}: 3 takes the table's winds out of range"
        )
