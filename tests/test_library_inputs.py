"""A notebook user's inputs to the library's functions: each refused with one line naming it, before any solve."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper import REPORT_JUMP, Jump, build_model, build_report_model, closed_form, jump_closed_form
from paratrooper.errors import ParameterError
from paratrooper.gekko.settings import ACCURATE, FAST, GekkoOptions, Settings
from paratrooper.physics import DragArea, RoundCanopy, Trigger, UniformWind
from paratrooper.physics.closed_form import fall_time, state_at
from paratrooper.physics.state import State
from paratrooper.physics.wind import WindTable
from paratrooper.scenario.jump import Exit, Numerics

from .conftest import ROOT

EXAMPLES = Path(__file__).parent.parent / "examples"

#: The report's jump as closed_form's keywords.
REPORT = dict(
    altitude=5000.0, aircraft_speed=50.0, mass=80.0, gravity=9.81, drag_freefall=0.2, drag_open=10.0, deploy_time=60.0
)
GRID = np.linspace(0.0, 90.0, 91)


# --- the closed form of a jump ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("changes", "parameter"),
    [
        (dict(drag_law="vector"), "drag_law"),
        (dict(drag_law="vector", wind_x=5.0, wind_z=3.0), "wind"),
        (dict(fill_time=3.0), "fill_time"),
        (dict(gravity_model="inverse-square"), "gravity_model"),
        (dict(deploy_altitude=1000.0), "deploy_altitude"),
        (dict(freefall_drag_area=0.5), "freefall_drag_area"),
        (dict(canopy_diameter=7.0, canopy_cd=0.56), "canopy_diameter"),
    ],
)
def test_the_closed_form_names_what_of_a_jump_it_does_not_model(changes, parameter):
    # measured before: the calm, component-law, instant-opening answer (487 m off for the vector law),
    # or a TypeError from inside for an altitude trigger and drag areas
    with pytest.raises(ParameterError, match="the closed form models only the report's jump") as info:
        jump_closed_form(REPORT_JUMP.with_(**changes), [0.0, 90.0])
    assert info.value.parameter == parameter


def test_the_closed_form_of_a_jump_refuses_what_is_not_a_jump():
    with pytest.raises(TypeError, match="^jump must be a paratrooper.Jump"):
        jump_closed_form({"altitude": 5000.0}, [0.0])


def _landing(jump):
    """Time [s] and state of the report's jump on its ground, from the closed form's own fall times."""
    exit_state = State(t=0.0, x=0.0, y=jump.exit.altitude, vx=jump.exit.speed, vy=0.0)
    pull = state_at(60.0, exit_state, 0.2, 80.0, 9.81)
    at = 60.0 + fall_time(pull.y - jump.ground_elevation, pull, 10.0, 80.0, 9.81)
    return at, state_at(at, pull, 10.0, 80.0, 9.81)


def test_past_the_landing_the_closed_form_holds_the_landing_on_the_ground():
    # measured before: -6819.8 m at 1000 s, -8.9e9 m at 1e9 s
    at, landed = _landing(REPORT_JUMP)
    exact = jump_closed_form(REPORT_JUMP, [at - 1.0, 1000.0, 1e9])
    assert exact["y"][0] > 0.0
    assert exact["y"][1] == 0.0
    assert exact["y"][2] == 0.0
    assert exact["x"][1] == pytest.approx(landed.x, abs=1e-9)
    assert exact["x"][2] == exact["x"][1]
    assert exact["vy"][1] == pytest.approx(landed.vy, abs=1e-9)
    assert exact["t"][1] == 1000.0


def test_the_closed_form_lands_on_the_jumps_own_ground():
    jump = REPORT_JUMP.with_(ground_elevation=1300.0)
    at, landed = _landing(jump)
    exact = jump_closed_form(jump, [at + 1.0])
    assert exact["y"][0] == 1300.0
    assert exact["x"][0] == pytest.approx(landed.x, abs=1e-9)


# --- the closed form from numbers ------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("mass", 0),
        ("mass", -1.0),
        ("mass", math.nan),
        ("mass", "80"),
        ("gravity", math.inf),
        ("drag_freefall", math.nan),
        ("drag_open", 0.0),
        ("deploy_time", -5.0),
        ("aircraft_speed", -1.0),
        ("altitude", -10.0),
    ],
)
def test_the_closed_form_refuses_a_number_as_a_jump_does(name, value):
    # measured before: a ZeroDivisionError, a math domain error, NaN results, a deploy at -5 s accepted
    with pytest.raises(ParameterError) as jump_error:
        Jump(**{name: value})
    with pytest.raises(ParameterError) as info:
        closed_form(GRID, **{**REPORT, name: value})
    assert str(info.value) == str(jump_error.value)


def test_the_closed_form_needs_each_number():
    with pytest.raises(ParameterError, match="^drag_open: must be a finite number") as info:
        closed_form(GRID, **{**REPORT, "drag_open": None})
    assert info.value.parameter == "drag_open"


@pytest.mark.parametrize("t", [[-1.0, 0.0], [0.0, math.nan], "abc", "90", [True], [0.0, math.inf]])
def test_the_closed_form_refuses_a_time_that_is_not_one_from_the_exit(t):
    with pytest.raises(ParameterError) as info:
        closed_form(t, **REPORT)
    assert info.value.parameter == "t"


def test_the_closed_form_from_numbers_stops_at_the_ground():
    assert closed_form(1e9, **REPORT)["y"] == 0.0


# --- the model builders ----------------------------------------------------------------------


BAD_GRIDS = {
    "one point": [0.0],
    "nan": [0.0, math.nan, 2.0],
    "decreasing": [0.0, 2.0, 1.0],
    "duplicated": [0.0, 1.0, 1.0, 2.0],
    "infinite": [0.0, 1.0, math.inf],
    "empty": [],
    "two-dimensional": [[0.0, 1.0]],
    "text": ["0", "1", "2"],
    "booleans": [False, True],
    "too many points": np.linspace(0.0, 100.0, 200_001),
}


@pytest.mark.parametrize("time", BAD_GRIDS.values(), ids=BAD_GRIDS.keys())
def test_the_report_model_refuses_a_grid_it_cannot_solve(time):
    # measured before: built, then APMonitor's "@error: Time Sequence" in the solve, an IndexError
    # or numpy's ambiguity error
    with pytest.raises(ParameterError) as info:
        build_report_model(REPORT_JUMP, time=time, drag=0.2)
    assert info.value.parameter == "time"


@pytest.mark.parametrize("time", BAD_GRIDS.values(), ids=BAD_GRIDS.keys())
def test_a_phase_model_refuses_a_grid_it_cannot_solve(time):
    with pytest.raises(ParameterError) as info:
        build_model(REPORT_JUMP, time)
    assert info.value.parameter == "time"


def test_the_report_model_starts_at_the_exit():
    # measured before: the exit put at 5 s and the deploy at 60 s, y(90) = 1512.18 m against 1241.82 m
    with pytest.raises(ParameterError, match=r"^time: must start at 0, the exit, got time\[0\] = 5.0 s$"):
        build_report_model(REPORT_JUMP, time=np.linspace(5.0, 90.0, 86))


def test_a_phase_model_starts_at_its_start_state():
    with pytest.raises(ParameterError, match=r"^time: must start at start.t = 3.0 s, got time\[0\] = 0.0 s$"):
        build_model(REPORT_JUMP, GRID, start=REPORT_JUMP.exit.state(3.0))


@pytest.mark.parametrize(
    "drag",
    [np.zeros(91), np.full(91, -1.0), np.r_[np.full(90, 0.2), math.nan], np.ones(5), "0.2"],
    ids=["zero", "negative", "nan", "wrong length", "text"],
)
def test_the_report_model_refuses_a_drag_it_cannot_solve(drag):
    # measured before: zero drag "solved" 35 km underground; NaN and negative drag failed in the solve
    with pytest.raises(ParameterError) as info:
        build_report_model(REPORT_JUMP, time=GRID, drag=drag)
    assert info.value.parameter == "drag"


def test_a_drag_out_of_range_is_refused_by_the_jumps_rule_with_its_time():
    drag = np.where(GRID <= 60.0, 0.2, 0.0)
    with pytest.raises(ParameterError) as info:
        build_report_model(REPORT_JUMP, time=GRID, drag=drag)
    assert str(info.value) == "drag: must be a finite number >= 0.001 and <= 10000 [kg/m], got 0.0 at time[61] = 61.0 s"


@pytest.mark.parametrize("end", [math.nan, 6000.0, 5000.0, "1500", -100.0])
def test_a_free_end_is_a_finite_altitude_below_the_start(end):
    with pytest.raises(ParameterError) as info:
        build_model(REPORT_JUMP, GRID, end_altitude=end)
    assert info.value.parameter == "end_altitude"


@pytest.mark.parametrize("name", ["air_layers", "wind_layers", "wind_track"])
@pytest.mark.parametrize(
    "values", [[math.nan], np.full(91, math.nan), np.full(90, 3000.0)], ids=["one", "nan", "short"]
)
def test_layers_and_tracks_hold_one_finite_altitude_per_grid_point(name, values):
    # measured before: air_layers=[nan] accepted and ignored
    with pytest.raises(ParameterError) as info:
        build_model(REPORT_JUMP, GRID, **{name: values})
    assert info.value.parameter == name


@pytest.mark.parametrize("build", [build_report_model, lambda jump, **kw: build_model(jump, GRID, **kw)])
def test_the_builders_refuse_settings_that_are_not_settings(build):
    # measured before: an AttributeError from inside ('str' object has no attribute 'gekko_options')
    with pytest.raises(ParameterError, match="^settings: must be a Settings") as info:
        build(REPORT_JUMP, settings="fast")
    assert info.value.parameter == "settings"


@pytest.mark.parametrize("build", [build_report_model, lambda jump: build_model(jump, GRID)])
def test_the_builders_refuse_what_is_not_a_jump(build):
    with pytest.raises(TypeError, match="^jump must be a paratrooper.Jump"):
        build({"altitude": 5000.0})


def test_a_phase_model_refuses_a_start_that_is_not_a_state():
    with pytest.raises(TypeError, match="^start must be a paratrooper State"):
        build_model(REPORT_JUMP, GRID, start=(0.0, 5000.0))


@pytest.mark.parametrize(
    ("start", "parameter"),
    [
        (State(t=0.0, x=0.0, y=math.nan, vx=50.0, vy=0.0), "start.y"),
        (State(t=0.0, x=0.0, y=5000.0, vx=math.inf, vy=0.0), "start.vx"),
        (State(t=0.0, x=0.0, y=5000.0, vx=50.0, vy=0.0, vz="1"), "start.vz"),
        (State(t=0.0, x=0.0, y=-100.0, vx=50.0, vy=0.0), "start.y"),
    ],
    ids=["nan", "inf", "text", "underground"],
)
def test_a_phase_model_starts_from_finite_numbers_above_the_ground(start, parameter):
    # measured before: a NaN start failed in APMonitor ("@error: Model Expression"); one 100 m
    # underground solved
    with pytest.raises(ParameterError) as info:
        build_model(REPORT_JUMP, GRID, start=start)
    assert info.value.parameter == parameter


def test_a_phase_is_named_or_a_drag_law():
    # measured before: AttributeError 'int' object has no attribute 'declare'
    with pytest.raises(TypeError, match="^phase must be one of freefall, inflation, open or a drag law, got 3$"):
        build_model(REPORT_JUMP, GRID, phase=3)


# --- the numerical settings ------------------------------------------------------------------


@pytest.mark.parametrize("nodes", [0, 1, 7, 100, 2.0, True])
def test_settings_refuse_nodes_gekko_would_run_as_others(nodes):
    # measured before: nodes 0 or 1 ran at GEKKO's 2 (7.2 m off) and 100 at its 6, each reported as given
    with pytest.raises(ParameterError, match="^nodes: must be a whole number from 2 to 6") as info:
        dataclasses.replace(ACCURATE, nodes=nodes)
    assert info.value.parameter == "nodes"


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("plan", "bogus"),
        ("first_fraction", 2.0),
        ("first_fraction", 0.0),
        ("tolerance", -1.0),
        ("tolerance", math.nan),
        ("tolerance", 0.0),
        ("solver_options", "linear_solver ma27"),
        ("solver_options", (1, 2)),
        ("name", None),
        # measured before: each of these accepted, and simulate ran with them
        ("name", ""),
        ("min_piece", -1.0),
        ("min_piece", 0.0),
        ("min_piece", math.inf),
        ("peak_steps", -3),
        ("air_frame", "yes"),
        ("row_growth", 0.5),
        ("table_rows", 1.5),
    ],
)
def test_settings_refuse_what_cannot_run_naming_the_field(field, value):
    # measured before: each accepted, and a wrong tolerance or solver options failed only in the solve
    with pytest.raises(ParameterError) as info:
        Settings(**{"name": "mine", field: value})
    assert info.value.parameter == field


@pytest.mark.parametrize("tolerance", [1e-13, 1e-300, 5e-324])
def test_settings_refuse_a_tolerance_ipopt_cannot_meet(tolerance):
    # measured before: 1e-300 was accepted, and every solve then ended "the solver found no solution"
    with pytest.raises(ParameterError, match=r"^tolerance: must be a finite number >= 1e-12 and <= 1 \[-\]"):
        dataclasses.replace(FAST, tolerance=tolerance)


def test_gekko_options_refuse_a_tolerance_ipopt_cannot_meet():
    # the fit's and the guidance's models take the same rule as a simulation's settings
    with pytest.raises(ParameterError, match=r"^tolerance: must be a finite number >= 1e-12"):
        GekkoOptions(imode=4, nodes=3, tolerance=1e-300, max_time=10.0, max_iter=100)


def test_settings_take_the_least_tolerance_allowed():
    assert dataclasses.replace(FAST, tolerance=1e-12).tolerance == 1e-12


@pytest.mark.parametrize(
    ("option", "message"),
    [
        ("bogus_option 3", "'bogus_option' is not an option of IPOPT 3.14.20, GEKKO's solver"),
        ("Tol 1e-8", "'Tol' is not an option of IPOPT 3.14.20"),
        ("max_iter abc", "IPOPT's max_iter must be a whole number of 0 or more"),
        ("max_iter 2.5", "IPOPT's max_iter must be a whole number of 0 or more"),
        ("tol -1", "IPOPT's tol must be a number above 0"),
        ("tol nan", "IPOPT's tol must be a number above 0"),
        ("tol 1_0", "IPOPT's tol must be a number above 0"),
        ("print_level 13", "IPOPT's print_level must be a whole number from 0 to 12"),
        ("bound_frac 0.6", "IPOPT's bound_frac must be a number above 0 and to 0.5"),
        ("linear_solver mumps", "IPOPT's linear_solver must be one of custom, ma27, ma57"),
        ("tol 1e-9 1e-8", "each option must be a name and a value such as 'max_iter 500'"),
        ("tol", "each option must be a name and a value"),
    ],
)
def test_settings_refuse_solver_options_ipopt_refuses(option, message):
    # measured before: each accepted, and simulate ended "the solver found no solution (it did not
    # converge)" after building the model: IPOPT had refused the option (its error -12)
    with pytest.raises(ParameterError, match="^solver_options: " + re.escape(message)) as info:
        dataclasses.replace(FAST, solver_options=(option,))
    assert info.value.parameter == "solver_options"


@pytest.mark.parametrize("option", ["max_iter +500", "tol .5", "mu_strategy Adaptive", "obj_scaling_factor -1"])
def test_settings_take_solver_options_as_ipopt_reads_them(option):
    # IPOPT 3.14.20 ran each of these (measured with its own apm)
    assert dataclasses.replace(FAST, solver_options=(option,)).solver_options == (option,)


def test_the_table_of_ipopt_options_is_the_bundled_solvers(tmp_path, monkeypatch):
    # the table is IPOPT's own documentation of its options, read again from GEKKO's apm: a
    # GEKKO bundling another IPOPT would otherwise be held to an old list
    import importlib.util

    from paratrooper.gekko.settings import ipopt_options

    monkeypatch.setenv("TMPDIR", str(tmp_path))
    spec = importlib.util.spec_from_file_location("ipopt_options", ROOT / "scripts" / "ipopt_options.py")
    assert spec is not None
    assert spec.loader is not None
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    fresh = script.table()
    version, options = ipopt_options()
    assert fresh["ipopt"] == version
    assert fresh["options"] == options
    assert list(tmp_path.iterdir()) == []


def test_gekko_options_refuse_nodes_by_the_same_rule():
    with pytest.raises(ParameterError, match="^nodes: must be a whole number from 2 to 6"):
        GekkoOptions(imode=4, nodes=0, tolerance=1e-8, max_time=10.0, max_iter=100)


@pytest.mark.parametrize("jump", [None, "report", {"mass": 80.0}])
def test_simulate_refuses_what_is_not_a_jump(jump):
    # an AttributeError from inside: 'NoneType' object has no attribute 'numerics'
    from paratrooper import simulate

    with pytest.raises(TypeError, match="^jump must be a paratrooper.Jump, got "):
        simulate(jump)


def test_simulate_refuses_settings_that_are_not_settings():
    from paratrooper import simulate

    with pytest.raises(ParameterError, match="^settings: must be a Settings"):
        simulate(REPORT_JUMP, settings="fast")


WINDY = dataclasses.replace(REPORT_JUMP, drag_law="vector", wind_x=2.0, duration=math.inf)


def _dispersion_refusal(**changes):
    from paratrooper import run_dispersion
    from paratrooper.planning.uncertainty import Normal

    given = {"base": WINDY, "uncertainty": {"wind_z": Normal(0.0, 1.0)}, "n": 2, "rng": 1, **changes}
    with pytest.raises(ParameterError) as refused:
        run_dispersion(**given)
    return str(refused.value)


@pytest.mark.parametrize(
    ("changes", "start"),
    [
        # every sample was "invalid", blamed on wind_x, after the run
        ({"heading": math.nan}, "heading: must be a finite number >= 0 and <= 360 [degrees], got nan"),
        ({"uncertainty": {"bogus": 1.0}}, "uncertainty: 'bogus' is not a parameter that can vary; known: aad_altitude"),
        ({"uncertainty": {"wind_z": 3.0}}, "uncertainty 'wind_z': must be a Normal, Uniform or Choice distribution"),
        ({"uncertainty": None}, "uncertainty: must be a mapping of parameter names to distributions, got None"),
        ({"rng": -1}, "rng: must be a numpy Generator, None or a seed from 0 to "),
        ({"members": "x"}, "members: must be a mapping of member numbers to jump parameters, got 'x'"),
        # a property of the base and the names, known before any sample: 100 % invalid samples
        ({"base": REPORT_JUMP}, "uncertainty 'wind_z': wind needs the 'vector' law"),
    ],
)
def test_a_dispersion_no_sample_can_be_made_of_is_refused_before_any(changes, start):
    assert _dispersion_refusal(**changes).startswith(start)


def test_a_dispersion_of_what_is_not_a_jump_is_refused_naming_its_argument():
    # measured before: "jump must be a paratrooper.Jump", and run_dispersion's argument is `base`
    from paratrooper import run_dispersion
    from paratrooper.planning.uncertainty import Normal

    with pytest.raises(TypeError, match=r"^base must be a paratrooper.Jump, got dict$"):
        run_dispersion({"a": 1}, {"mass": Normal(80.0, 1.0)}, 2, 1)


def test_a_dispersion_of_nothing_varied_is_refused():
    # measured before: its 5 samples were the one jump solved 5 times, with a spread of 0
    from paratrooper import run_dispersion

    with pytest.raises(ParameterError, match=r"^uncertainty: is empty: nothing to vary"):
        run_dispersion(REPORT_JUMP.with_(duration=math.inf), {}, 5, 1)


def test_a_dispersion_of_nothing_varied_may_be_the_jump_once():
    # a plan's group that varies nothing (planning/load.py) runs its jump as one sample
    from paratrooper import run_dispersion

    jump = REPORT_JUMP.with_(duration=math.inf, numerics=Numerics(fidelity="fast"))
    assert run_dispersion(jump, {}, 1, 1, workers=1).status.tolist() == ["ok"]


def test_a_models_mass_set_by_hand_is_checked_before_its_solve_and_the_model_stays_open():
    # a NaN mass was APMonitor's "@error: Model Expression", and the failed solve closed the model
    from paratrooper import solve

    with build_report_model(REPORT_JUMP) as model:
        model.mass.value = math.nan
        with pytest.raises(ParameterError, match=r"^mass: must be a finite number >= 0.1 and <= 20000 \[kg\], got nan"):
            solve(model)
        model.mass.value = 80.0
        assert solve(model).states["y"][-1] == pytest.approx(1241.8206, abs=1e-3)  # the report's y(90)


@pytest.mark.parametrize(
    ("name", "value", "said"),
    [
        ("mass", True, r"^mass: must be one number \[kg\], got True$"),
        ("mass", [80.0, 90.0], r"^mass: must be one number \[kg\], got \[80.0, 90.0\]$"),
        ("gravity", 0.0, r"^gravity: must be a finite number >= 0.1 and <= 30 \[m/s²\], got 0.0$"),
        ("gravity", math.nan, r"^gravity: must be a finite number >= 0.1"),
        ("drag", "zeros", r"^drag: must be a finite number >= 0.001 and <= 10000 \[kg/m\], got 0.0 at time\[0\]"),
    ],
)
def test_a_models_constants_set_by_hand_are_checked_by_the_jumps_rules(name, value, said):
    # measured before: True solved as a 1-kg jumper, [80, 90] as 80 kg, gravity 0 and a zero drag "solved"
    from paratrooper import solve

    with build_report_model(REPORT_JUMP) as model:
        quantity = getattr(model, name)
        quantity.value = np.zeros(model.time.size) if value == "zeros" else value
        with pytest.raises(ParameterError, match=said):
            solve(model)


def test_solve_refuses_what_is_not_a_model():
    from paratrooper import solve

    with pytest.raises(TypeError, match="^model must be a paratrooper.JumpModel"):
        solve(None)


def test_simulate_refuses_a_keyword_of_the_wrong_type():
    from paratrooper import simulate

    with pytest.raises(TypeError, match="^warm must be "):
        simulate(REPORT_JUMP, warm="x")


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda pt: pt.simulate(pt.REPORT_JUMP, opening_only="yes"), "opening_only"),
        (lambda pt: pt.build_model(pt.REPORT_JUMP, [0.0, 1.0, 2.0], speed="no"), "speed"),
        (lambda pt: pt.read_wind_table(EXAMPLES / "sounding.csv", heading=90.0, on_map="no"), "on_map"),
        (lambda pt: pt.read_wind_table(EXAMPLES / "sounding.csv", heading=90.0, on_map="y"), "on_map"),
    ],
    ids=["simulate-opening_only", "build_model-speed", "read_wind_table-on_map-no", "read_wind_table-on_map-y"],
)
def test_every_flag_is_held_to_the_one_flag_rule(call, name):
    # measured before: "no" taken as True (build_model declared the speed; keep_failed="no" kept a run folder)
    import paratrooper as pt

    with pytest.raises(ParameterError, match=rf"^{name}: must be True or False, got '"):
        call(pt)


def test_keep_failed_is_held_to_the_flag_rule_before_any_solve(tmp_path, monkeypatch):
    import paratrooper as pt

    monkeypatch.setenv("TMPDIR", str(tmp_path))
    model = pt.build_report_model(pt.REPORT_JUMP.with_(numerics=pt.Numerics(max_iter=1)))
    try:
        with pytest.raises(ParameterError, match=r"^keep_failed: must be True or False, got 'no'$"):
            pt.solve(model, keep_failed="no")
    finally:
        model.close()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("paratrooper-failed")]


def test_a_solutions_state_is_asked_for_by_a_grid_index():
    import paratrooper as pt

    with pt.build_report_model(pt.REPORT_JUMP) as model:
        solution = pt.solve(model)
    n = solution.t.size
    assert solution.state(-1).t == solution.t[-1]
    for bad in (n, -n - 1, "a", 1.0, True):
        with pytest.raises(ParameterError, match=rf"^i: must be a grid index from {-n} to {n - 1}, got "):
            solution.state(bad)


def test_a_model_grid_longer_than_any_jump_is_refused():
    # measured before: a grid of 1e5 s solved, the jumper 6,259 km underground
    import paratrooper as pt

    with pytest.raises(ParameterError, match=r"^time: spans 100000 s, longer than any jump: at most 20000 s"):
        pt.build_model(pt.REPORT_JUMP, [0.0, 1e5])


@pytest.mark.parametrize("phase", ["foo", None, "inflation"])
def test_a_drag_of_no_phase_is_refused(phase):
    # measured before: "foo" and None gave the open canopy's 10 kg/m
    with pytest.raises(ParameterError, match=r"^phase: must be 'freefall' or 'open', got "):
        REPORT_JUMP.drag_coefficient(phase)


@pytest.mark.parametrize("t", ["a", math.nan, math.inf])
def test_an_exit_state_at_no_time_is_refused(t):
    with pytest.raises(ParameterError, match=r"^t: must be a finite number \[s\], got "):
        REPORT_JUMP.exit.state(t)


@pytest.mark.parametrize("imode", [6, 7])
def test_a_model_set_to_another_imode_by_hand_is_refused(imode):
    # IMODE 7 returned the starting guess as a success: 5000 m for 90 s
    from paratrooper import solve

    with build_report_model(REPORT_JUMP) as model:
        model.gekko.options.IMODE = imode
        with pytest.raises(
            ParameterError, match=f"^model: IMODE {imode}: a jump's model is a simulation, solved at IMODE 4"
        ):
            solve(model)


def test_a_lumped_canopys_added_mass_is_no_report_model():
    # the closed form and the report's fidelity left the added mass out: 7 m and 2.6 m/s off the simulation
    jump = REPORT_JUMP.with_(added_mass=50.0)
    assert not jump.is_report_model
    with pytest.raises(ParameterError, match="^added_mass: the closed form models only the report's jump"):
        jump_closed_form(jump, [1.0])


def test_a_solutions_times_are_its_own():
    from paratrooper import solve

    with build_report_model(REPORT_JUMP) as model:
        solution = solve(model)
        assert not np.shares_memory(solution.t, model.time)


@pytest.mark.parametrize("name", ["wind_scale", "air_density"])
def test_a_dispersion_of_a_parameter_that_changes_nothing_is_refused(name):
    # every landing the same, as the command line's rule refuses it
    from paratrooper import run_dispersion
    from paratrooper.planning.uncertainty import Normal

    with pytest.raises(ParameterError, match=f"^uncertainty '{name}': varies {name}, which .*: it changes nothing"):
        run_dispersion(REPORT_JUMP.with_(duration=math.inf), {name: Normal(1.0, 0.05)}, 2, 1)


@pytest.mark.parametrize(
    ("make", "start"),
    [
        # a longest element of 0 or a growth under 1 laid the grid out for ever
        (lambda: __import__("paratrooper.gekko.settings", fromlist=["x"]).Elements(longest=0.0), "longest: "),
        (lambda: __import__("paratrooper.gekko.settings", fromlist=["x"]).Elements(growth=0.5), "growth: "),
        (lambda: dataclasses.replace(ACCURATE, inflation_elements=0.0), "inflation_elements: "),  # ZeroDivisionError
        (lambda: dataclasses.replace(ACCURATE, peak_elements=0), "peak_elements: "),
        (lambda: dataclasses.replace(ACCURATE, elements=None), "elements: must be an Elements, got None"),
        (lambda: dataclasses.replace(ACCURATE, approach_step=0.0), "approach_step: "),
    ],
)
def test_settings_refuse_a_layout_the_runner_cannot_lay_out(make, start):
    with pytest.raises(ParameterError) as refused:
        make()
    assert str(refused.value).startswith(start)


# --- numpy's scalars are numbers -------------------------------------------------------------


@pytest.mark.parametrize("kind", [np.int64, np.int32, np.float32, np.float64, np.uint16])
def test_numpy_scalars_are_taken_as_the_numbers_they_are(kind):
    # measured before: np.int64(80) and np.float32(80) were refused as "not a finite number"
    jump = Jump(mass=kind(80), altitude=kind(5000))
    assert jump.flat["mass"] == 80.0
    assert type(jump.flat["mass"]) is float


def test_a_numpy_whole_number_is_a_seed_and_a_node_count():
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Uniform

    check_inputs(REPORT_JUMP, {"mass": Uniform(70.0, 90.0)}, None, np.int64(7), None)
    assert dataclasses.replace(ACCURATE, nodes=np.int64(3), peak_elements=np.int64(4)).peak_elements == 4


def test_a_numpy_bool_is_not_a_number():
    with pytest.raises(ParameterError, match="^mass: must be a finite number"):
        Jump(mass=np.bool_(True))


# --- a dispersion's ensemble and its run ------------------------------------------------------


def _table():
    from paratrooper.physics.wind import WindTable

    return WindTable(altitude=(0.0, 5000.0), wind_x=(1.0, 5.0), wind_z=(0.0, 0.0))


@pytest.mark.parametrize(
    ("members", "parameter", "says"),
    [
        (lambda: {0: {"wind_table": _table()}}, "members[0] drag_law", "wind needs the 'vector' law"),
        (lambda: {"a": {}}, "members", "member numbers must be whole numbers, got 'a'"),
        (lambda: {1.5: {}}, "members", "member numbers must be whole numbers, got 1.5"),
        (lambda: {0: 5}, "members[0]", "must be a mapping of jump parameters"),
        (lambda: {0: {"bogus": 1}}, "members[0]", "is an unexpected jump parameter 'bogus'"),
        (lambda: {0: {"mass": "x"}}, "members[0] mass", "must be a finite number"),
    ],
    ids=["component law", "text number", "fractional number", "not a mapping", "unknown", "bad value"],
)
def test_every_member_of_an_ensemble_is_a_jump_before_any_sample(members, parameter, says):
    # measured before: a wind table under the component law made every sample invalid after the run;
    # 'a' and 5 ended in ValueError and TypeError from inside
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Uniform

    with pytest.raises(ParameterError) as info:
        check_inputs(REPORT_JUMP, {"mass": Uniform(70.0, 90.0)}, None, 1, members())
    assert info.value.parameter == parameter
    assert says in info.value.message


@pytest.mark.parametrize(
    ("keywords", "said"),
    [
        (dict(progress=5), "^progress must be a callable or None, got 5$"),
        (dict(executor="pool"), "^executor must be a concurrent.futures.Executor"),
    ],
)
def test_a_dispersion_refuses_hooks_it_cannot_call_before_any_sample(keywords, said):
    # measured before: "'int' object is not callable" after the first sample; "'str' object has no
    # attribute 'submit'"
    from paratrooper.planning.dispersion import run_dispersion
    from paratrooper.planning.uncertainty import Uniform

    with pytest.raises(TypeError, match=said):
        run_dispersion(REPORT_JUMP, {"mass": Uniform(70.0, 90.0)}, 2, 1, **keywords)


def test_a_dispersions_count_is_named_as_its_argument():
    from paratrooper.planning.dispersion import run_dispersion
    from paratrooper.planning.uncertainty import Uniform

    with pytest.raises(ParameterError, match="^n: must be a whole number from 1 to 1000000, got 0$"):
        run_dispersion(REPORT_JUMP, {"mass": Uniform(70.0, 90.0)}, 0, 1)


def test_simulate_refuses_a_progress_it_cannot_call():
    from paratrooper import simulate

    with pytest.raises(TypeError, match="^progress must be a callable or None, got 'x'$"):
        simulate(REPORT_JUMP, progress="x")


# --- a jump's objects and keywords by the flat parameters' rules -------------------------------


@pytest.mark.parametrize(
    ("drag", "parameter"),
    [("area", "freefall_drag_area"), ("lumped", "drag_freefall")],
)
def test_a_jumpers_drag_object_is_checked_by_its_flat_parameters_range(drag, parameter):
    # measured before: a 10 000 m² jumper was simulated; a LumpedDrag(1e6) was refused only by simulate
    from paratrooper.physics import DragArea, Jumper, LumpedDrag, RoundCanopy, StandardAtmosphere

    if drag == "area":
        build = lambda: Jump(  # noqa: E731
            jumper=Jumper(mass=80.0, drag=DragArea(1e4)), air=StandardAtmosphere(), canopy=RoundCanopy(7.0, 0.5)
        )
    else:
        build = lambda: Jump(jumper=Jumper(mass=80.0, drag=LumpedDrag(1e6)))  # noqa: E731
    with pytest.raises(ParameterError) as info:
        build()
    assert info.value.parameter == parameter


@pytest.mark.parametrize(
    ("changes", "parameter"),
    [
        (dict(drag_law="vector", wind_x=3.0, wind_exponent=0.3), "wind_exponent"),
        (dict(drag_law="vector", wind_x=3.0, wind_reference_height=50.0), "wind_reference_height"),
        (dict(drag_law="vector", wind_x=3.0, wind_profile="log", wind_exponent=0.3), "wind_exponent"),
        (dict(wind_scale=1.5), "wind_scale"),
        (dict(air_density=1.1), "air_density"),
    ],
)
def test_a_keyword_that_changes_nothing_in_the_jump_is_refused_by_the_command_lines_rule(changes, parameter):
    # measured before: the uniform wind kept and the exponent dropped without a word
    with pytest.raises(ParameterError, match="it changes nothing in this jump$") as info:
        REPORT_JUMP.with_(**changes)
    assert info.value.parameter == parameter


def test_a_jump_of_objects_with_an_inert_density_reads_back_from_its_layout():
    from paratrooper.physics import ConstantAtmosphere

    jump = dataclasses.replace(REPORT_JUMP, air=ConstantAtmosphere(1.1))
    assert Jump.from_dict(jump.to_dict()) == jump


def test_a_dispersions_heading_without_a_wind_speed_and_direction_is_refused():
    # measured before: the heading was dropped without a word
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Normal

    with pytest.raises(ParameterError, match="^heading: turns a varied wind speed and direction") as info:
        check_inputs(REPORT_JUMP.with_(drag_law="vector"), {"wind_z": Normal(3.0, 1.0)}, 90.0, 1, None)
    assert info.value.parameter == "heading"


def test_a_masked_time_is_refused_not_computed_as_if_given():
    # measured before: the masked time computed as if it were valid, and the mask lost
    times = np.ma.masked_array([1.0, 2.0], [False, True])
    with pytest.raises(
        ParameterError, match=r"^t: must be a time or an array of times \[s\], got masked_array"
    ) as info:
        closed_form(times, **REPORT)
    assert "\n" not in str(info.value)


def test_a_masked_array_with_nothing_masked_is_its_numbers():
    times = np.ma.masked_array([1.0, 2.0], [False, False])
    assert_allclose(closed_form(times, **REPORT)["y"], closed_form(np.array([1.0, 2.0]), **REPORT)["y"], rtol=0)


@pytest.mark.parametrize(
    ("distribution", "value"),
    [("choice", -5.0), ("uniform", -10.0)],
)
def test_a_distributions_bounds_are_jumps_before_any_sample(distribution, value):
    # measured before: choice:80:-5 ran, half its samples invalid and the statistics the other half's
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Choice, Uniform

    made = {"choice": Choice((80.0, -5.0)), "uniform": Uniform(-10.0, 100.0)}[distribution]
    with pytest.raises(ParameterError) as info:
        check_inputs(REPORT_JUMP, {"mass": made}, None, 1, None)
    assert info.value.parameter == "uncertainty 'mass'"
    assert info.value.message.startswith(f"draws {value:g}, which makes no jump: mass: must be a finite number")


@pytest.mark.parametrize("low", [-math.inf, 0.0], ids=["untruncated", "truncated where no draw goes"])
def test_a_normals_bounds_are_no_ends_a_draw_reaches(low):
    # measured before: fit's drag area, truncated at 0 m² 28 standard deviations below its mean, was refused
    # as drawing 0 (fit --scenario-out, then plan and dispersion on its file)
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Normal

    drag = REPORT_JUMP.with_(freefall_drag_area=0.61, atmosphere="isa")
    check_inputs(drag, {"freefall_drag_area": Normal(0.613, 0.0218, low=low, high=0.83)}, None, 1, None)


def test_a_trigger_the_jump_was_given_stays_beside_a_new_one():
    # measured before: Jump(deploy_time=30).with_(deploy_altitude=900) dropped the 30-s pull, and a dispersion
    # drawing the pull altitude over it deployed every sample at the altitude
    from paratrooper.physics import Trigger

    jump = Jump(deploy_time=30.0).with_(deploy_altitude=900.0)
    assert jump.triggers == (Trigger.at_time(30.0), Trigger.at_altitude(900.0))


def test_a_pull_altitude_replaces_the_reports_default_pull():
    from paratrooper.physics import Trigger

    assert REPORT_JUMP.with_(deploy_altitude=900.0).triggers == (Trigger.at_altitude(900.0),)


@pytest.mark.parametrize(
    "jump",
    [
        Jump(aad_altitude=2000.0, duration=200.0),
        Jump(deploy_altitude=1000.0, duration=200.0),
        Jump(duration=math.inf),
        Jump(gravity_model="inverse-square"),
    ],
    ids=["aad", "pull altitude", "to the ground", "inverse-square"],
)
def test_the_reports_settings_refuse_a_jump_that_is_not_the_reports_model(jump):
    # measured before: the AAD and inverse-square gravity dropped (the report's 251.27 m every time), a pull
    # altitude a TypeError and a duration to the ground an OverflowError
    from paratrooper import simulate
    from paratrooper.gekko.settings import REPORT

    with pytest.raises(ParameterError, match="^settings: 'report' solves the report's own model only: "):
        simulate(jump, settings=REPORT)


def test_a_gliding_canopys_fill_time_of_zero_given_by_keyword_opens_it_at_once():
    # measured before: the preset's 3 s kept, the 0 dropped (a flat fill time replaced it only if not 0)
    jump = Jump(glide_canopy="mc6", drag_law="vector")
    assert jump.canopy.fill_time == 3.0
    assert jump.with_(fill_time=0.0).canopy.fill_time == 0.0
    assert Jump(glide_canopy="mc6", drag_law="vector", fill_time=0.0).canopy.fill_time == 0.0


@pytest.mark.parametrize("fill", [1.0, 0.0])
def test_a_new_gliding_canopy_brings_its_own_fill_time(fill):
    # measured before: with_(glide_canopy=...) and dataclasses.replace kept the old canopy's 3 s
    from paratrooper.physics.glide import MC6

    jump = Jump(glide_canopy="mc6", drag_law="vector")
    new = MC6.with_(fill_time=fill, airspeed=6.0)
    assert jump.with_(glide_canopy=new).canopy.fill_time == fill
    assert dataclasses.replace(jump, glide_canopy=new).canopy.fill_time == fill
    # a fill time given beside it still replaces the canopy's
    assert jump.with_(glide_canopy=new, fill_time=2.0).canopy.fill_time == 2.0


def _members():
    from paratrooper.physics.wind import WindTable

    one = WindTable(altitude=(0.0, 6000.0), wind_x=(2.0, 10.0), wind_z=(0.0, 3.0))
    two = WindTable(altitude=(0.0, 6000.0), wind_x=(1.0, 5.0), wind_z=(0.0, 1.0))
    return {1: {"wind_table": one}, 2: {"wind_table": two}}


@pytest.mark.parametrize(
    ("base", "uncertainty", "members", "parameter", "says"),
    [
        (
            {},
            {"wind_x": ("normal", 0.0, 1.0)},
            True,
            "uncertainty 'wind_x'",
            "member 1's wind_table gives the wind: vary wind_scale and wind_turn",
        ),
        ({}, {"member": ("choice", 1.0)}, False, "uncertainty 'member'", "give the members"),
        ({"wind_x": 5.0}, {"mass": ("normal", 80.0, 1.0)}, True, "members[1]", "replaces the base jump's wind_x (5.0)"),
    ],
    ids=["varied wind beside a member's table", "a member without members", "the base's wind replaced"],
)
def test_an_ensembles_members_are_checked_with_the_inputs_before_any_sample(
    base, uncertainty, members, parameter, says
):
    # measured before: every sample invalid after the run (the first two), the base's wind_x dropped (the third)
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Choice, Normal

    made = {k: Normal(*v[1:]) if v[0] == "normal" else Choice(v[1:]) for k, v in uncertainty.items()}
    jump = REPORT_JUMP.with_(drag_law="vector", duration=math.inf, **base)
    with pytest.raises(ParameterError) as info:
        check_inputs(jump, made, None, 1, _members() if members else None)
    assert info.value.parameter == parameter
    assert says in info.value.message


@pytest.mark.parametrize(
    ("uncertainty", "member", "parameter"),
    [
        ({"wind_z": (3.0, 1.0)}, {"wind_z": -10.0}, "uncertainty 'wind_z'"),
        ({"mass": (80.0, 1.0)}, {"mass": 200.0}, "uncertainty 'mass'"),
        ({"wind_speed": (3.0, 1.0), "wind_direction": (90.0, 5.0)}, {"wind_z": -10.0}, "uncertainty 'wind_direction'"),
        ({"deploy_offset": (0.0, 50.0)}, {"deploy_altitude": 900.0}, "uncertainty 'deploy_offset'"),
    ],
    ids=["wind_z", "mass", "a polar wind's component", "a pull offset's altitude"],
)
def test_a_parameter_varied_and_set_by_a_member_is_refused_before_any_sample(uncertainty, member, parameter):
    # measured before: the member's value was flown by every sample, and the draws recorded as the inputs
    from paratrooper.planning.dispersion import run_dispersion
    from paratrooper.planning.uncertainty import Normal

    jump = REPORT_JUMP.with_(drag_law="vector", wind_x=2.0, wind_z=3.0, duration=math.inf, deploy_altitude=1000.0)
    made = {k: Normal(*v) for k, v in uncertainty.items()}
    heading = 0.0 if "wind_speed" in uncertainty else None
    with pytest.raises(ParameterError) as info:
        run_dispersion(jump, made, 3, 1, heading=heading, fidelity="fast", members={1: member})
    assert info.value.parameter == parameter
    assert "varied by uncertainty and set by member 1" in info.value.message


@pytest.mark.slow
def test_a_scale_of_the_members_wind_acts_and_the_draws_do_not_hang_on_the_mappings_order():
    # measured before: wind_scale refused as acting on no wind; {2: .., 1: ..} drew other members than {1: .., 2: ..}
    from paratrooper.planning.dispersion import check_inputs, run_dispersion
    from paratrooper.planning.uncertainty import MEMBER, Uniform

    jump = REPORT_JUMP.with_(drag_law="vector", duration=math.inf)
    members = _members()
    check_inputs(jump, {"wind_scale": Uniform(0.9, 1.1)}, None, 1, members)
    drawn = [
        run_dispersion(jump, {"mass": Uniform(70.0, 90.0)}, 4, 3, fidelity="fast", members=order).inputs[MEMBER]
        for order in (members, dict(reversed(list(members.items()))))
    ]
    assert drawn[0].tolist() == drawn[1].tolist()


@pytest.mark.parametrize("nodes", [1, 7])
def test_a_models_nodes_set_by_hand_are_checked_by_the_settings_rule(nodes):
    # measured before: NODES = 1 solved as 2 (16.9 m off the closed form) and 7 as 6, without a word
    from paratrooper import solve

    with build_report_model(REPORT_JUMP) as model:
        model.gekko.options.NODES = nodes
        with pytest.raises(ParameterError, match="^model.gekko.options.NODES: must be a whole number from 2 to 6"):
            solve(model)


def test_a_dispersions_count_of_a_whole_float_is_taken():
    # measured before: n=2.0 passed the check and failed inside numpy ("expected a sequence of integers")
    from paratrooper.planning.dispersion import run_dispersion
    from paratrooper.planning.uncertainty import Normal

    result = run_dispersion(REPORT_JUMP.with_(duration=math.inf), {"mass": Normal(80.0, 1.0)}, 2.0, 1, fidelity="fast")
    assert result.requested == 2


def test_numpys_infinity_is_the_word_inf_and_no_bound():
    # measured before: np.float64("inf") as a duration, and np.float32's as a normal's bound, were refused
    from paratrooper.planning.uncertainty import Normal

    assert Jump(duration=np.float64("inf")).duration == math.inf
    assert type(Jump(duration=np.float32("inf")).duration) is float
    assert Normal(0.0, 1.0, low=np.float32("-inf"), high=np.float32("inf")).low == -math.inf


@pytest.mark.parametrize(
    ("keywords", "error", "said"),
    [
        (dict(sensor=1), TypeError, "^sensor must be True, False, None or a SENSOR.CSV's path, got 1$"),
        (dict(max_h_acc=math.nan), ParameterError, "^max_h_acc: must be a finite number > 0"),
        (dict(min_satellites=-1), ParameterError, "^min_satellites: must be a whole number from 0 to 200"),
        (dict(min_satellites=True), ParameterError, "^min_satellites: must be a whole number from 0 to 200"),
    ],
)
def test_a_logs_reading_limits_are_checked_before_it_is_read(keywords, error, said):
    # measured before: sensor=1 a TypeError from inside, a NaN accuracy dropped every fix and blamed the log,
    # -1 and True satellites taken
    from paratrooper.logs.tracks import read_track

    with pytest.raises(error, match=said):
        read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV", **keywords)


def test_the_phases_are_found_in_a_track_not_a_path():
    from paratrooper.logs.phases import find_phases

    with pytest.raises(TypeError, match="^track must be a paratrooper Track"):
        find_phases(str(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"))


def test_a_scale_of_the_members_wind_acts():
    # measured before: "varies wind_scale, which acts on the wind, and the jump has none", beside members' winds
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Uniform

    jump = REPORT_JUMP.with_(drag_law="vector", duration=math.inf)
    check_inputs(jump, {"wind_scale": Uniform(0.9, 1.1)}, None, 1, _members())


@pytest.mark.parametrize(
    ("make", "parameter"),
    [
        (lambda: Jump(mass=10**400), "mass"),
        (lambda: Jump.from_dict({"mass": 10**400}), "mass"),
        (lambda: Exit(altitude=10**400), "altitude"),
        (lambda: DragArea(10**400), "drag_area"),
        (lambda: RoundCanopy(10**400, 0.56), "canopy_diameter"),
        (lambda: Trigger.at_altitude(10**400), "deploy_altitude"),
        (lambda: UniformWind(10**400), "wind_x"),
        (lambda: Numerics(output_step=10**400), "output_step"),
        (lambda: WindTable([0.0, 1000.0, 6000.0], [10**400, 2.0, 3.0], [0.0, 0.0, 0.0]), "wind_table"),
    ],
    ids=["Jump", "from_dict", "Exit", "DragArea", "RoundCanopy", "Trigger", "UniformWind", "Numerics", "WindTable"],
)
def test_an_int_beyond_any_float_is_refused_naming_its_parameter(make, parameter):
    # measured before: "OverflowError: int too large to convert to float", no ValueError and no name
    with pytest.raises(ParameterError) as info:
        make()
    assert info.value.parameter == parameter


def test_a_whole_float16_is_checked_without_a_warning():
    # measured before: "RuntimeWarning: overflow encountered in cast" (100000 compared as a float16)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Numerics(max_iter=np.float16(80)).max_iter == 80


@pytest.mark.parametrize(
    "column", [np.array([True, False, True]), np.array([1 + 1j, 2.0, 3.0])], ids=["numpy booleans", "complex"]
)
def test_a_wind_table_refuses_numpy_booleans_and_complex_winds(column):
    # measured before: np.bool_ read as 1 and 0 m/s, and a complex wind's imaginary part dropped with a warning
    with pytest.raises(ParameterError, match="^wind_table: column 'wind_x' must hold numbers only, got np"):
        WindTable([0.0, 1000.0, 6000.0], column, [0.0, 0.0, 0.0])


def test_a_results_json_parameters_read_back_as_its_jump_to_the_ground():
    # measured before: duration inf written as null, and Jump.from_dict refused None
    import json

    from paratrooper import simulate

    result = simulate(REPORT_JUMP.with_(duration=math.inf, numerics=Numerics("fast")))
    parameters = json.loads(result.to_json())["parameters"]
    assert parameters["duration"] == "ground"
    assert Jump.from_dict(parameters) == result.jump


@pytest.mark.parametrize("values", [{70.0: 1, 90.0: 2}, {70.0, 90.0}], ids=["mapping", "set"])
def test_a_choice_refuses_a_mapping_or_a_set_of_values(values):
    # measured before: Choice({70: 1, 90: 2}) took the keys as the values and dropped the weights
    from paratrooper.planning.uncertainty import Choice

    with pytest.raises(ParameterError, match=r"^choice: needs a list of numbers \(equally likely\), got "):
        Choice(values)


def test_a_uniforms_centre_of_the_largest_floats_is_finite():
    # measured before: 0.5 * (1e308 + 1e308) = inf, and the command line said "its centre inf ... got inf"
    from paratrooper.planning.uncertainty import Uniform

    assert Uniform(1e308, 1e308).center == 1e308
    assert Uniform(1e308, 1.5e308).center == 1.25e308


@pytest.mark.parametrize("data", [[1, 2], None], ids=["list", "None"])
def test_a_jumps_layout_must_be_a_mapping(data):
    # measured before: "cannot convert dictionary update sequence element #0" and "'NoneType' object is not iterable"
    with pytest.raises(ParameterError, match=r"^data: must be a mapping of jump parameters \(to_dict's layout\)"):
        Jump.from_dict(data)


def test_a_choice_of_a_zero_dimensional_array_is_refused():
    # measured before: "TypeError: iteration over a 0-d array"
    from paratrooper.planning.uncertainty import Choice

    with pytest.raises(ParameterError, match=r"^choice: needs a list of numbers \(equally likely\), got array\(5\.\)$"):
        Choice(np.array(5.0))


def test_a_huge_whole_name_is_shown_short():
    # measured before: the refusal printed all 401 digits of the name
    import paratrooper as pt

    with pytest.raises(ValueError, match=r"^name: must be a non-empty string, got 1000+\.\.\.$"):
        pt.Jump(name=10**400)
    with pytest.raises(ValueError, match=r"^name: must be a non-empty string, got 1000+\.\.\.$"):
        pt.GlideCanopy(10.0, 2.5, 20.0, name=10**400)


def test_a_drop_zone_plan_without_uncertain_inputs_asks_for_the_library_keywords():
    # measured before: "vary: ... give --vary (and --samples)", a command-line option told to a notebook user
    from paratrooper.planning.plan import DropZone, GeoPoint, plan_drop
    from paratrooper.scenario.jump import REPORT_JUMP

    with pytest.raises(
        ValueError, match=r"^uncertainty: a drop-zone probability needs uncertain inputs: give uncertainty"
    ):
        plan_drop(REPORT_JUMP, GeoPoint(50.0, 5.0), 90.0, drop_zone=DropZone(radius=200.0))
