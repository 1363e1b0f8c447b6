"""A public function given another object than it takes names the argument and what it takes.

Each of these failed deep inside with an AttributeError ('NoneType' object
has no attribute 'wind_north', 'Figure' object has no attribute
'set_aspect', ...) that named neither; a plot that failed so left its
figure open in pyplot, which a notebook then shows.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest
from matplotlib.figure import Figure

from paratrooper.errors import ParameterError
from paratrooper.io.geo import GeoPoint, TrackFrame, jump_features, to_geojson
from paratrooper.logs.replay import replay_jump
from paratrooper.plotting.canopy import plot_wind_circle
from paratrooper.plotting.guide import plot_guided_track, save_guidance_figures
from paratrooper.plotting.sweep import plot_sweep
from paratrooper.scenario.jump import Jump
from paratrooper.weather.use import profile_wind, weather_jump

FRAME = TrackFrame(GeoPoint(45.0, 7.0), 30.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: profile_wind({"a": 1}, 30.0), "profile must be a weather Profile (load_profile), got dict"),
        (lambda: weather_jump(None, None, 30.0), "jump must be a paratrooper.Jump, got None"),
        (lambda: weather_jump(Jump(), "x", 30.0), "profile must be a weather Profile (load_profile), got 'x'"),
        (lambda: replay_jump(None, None, None), "fit must be a FitResult (fit_freefall), got None"),
        (lambda: to_geojson([1, 2]), "features must be a list of MapFeature, got 1"),
        (lambda: to_geojson(None), "features must be a list of MapFeature, got None"),
        (lambda: jump_features(None, FRAME), "result must be a JumpResult (simulate), got None"),
        (lambda: plot_sweep(None), "sweep must be a PlanSweep (plan_sweep), got None"),
        (lambda: plot_wind_circle(None, None), "fit must be a CanopyFlightFit, got None"),
        (lambda: plot_guided_track("x"), "result must be a GuidanceResult or None, got 'x'"),
        (lambda: plot_guided_track(None, area=3), "area must be a ReachableArea or None, got 3"),
        (lambda: plot_guided_track(None, ax=Figure()), "ax must be a matplotlib Axes or None, got Figure"),
        (lambda: save_guidance_figures("x", "unused"), "result must be a GuidanceResult or None, got 'x'"),
    ],
    ids=lambda v: v if isinstance(v, str) else "",
)
def test_another_object_is_a_type_error_naming_the_argument(call, message):
    before = plt.get_fignums()
    with pytest.raises(TypeError) as info:
        call()
    assert str(info.value) == message
    assert plt.get_fignums() == before


def test_a_guided_track_of_nothing_is_refused_before_any_figure(tmp_path):
    before = plt.get_fignums()
    with pytest.raises(ParameterError, match="give a guidance result, a reachable area, or both"):
        save_guidance_figures(None, tmp_path / "figures")
    assert plt.get_fignums() == before
    assert not (tmp_path / "figures").exists()


def test_a_prediction_of_no_fit_is_a_type_error_naming_fit():
    from paratrooper.logs.fit import predict_freefall

    with pytest.raises(TypeError, match=r"^fit must be a FitResult \(fit_freefall\), got None$"):
        predict_freefall(None, 0.005)


def test_a_plan_of_another_object_than_a_jump_is_a_type_error_naming_it():
    # measured before: AttributeError: 'NoneType' object has no attribute 'flat' (and 'str' for a scenario's path)
    from paratrooper.logs.canopy_fit import canopy_segment
    from paratrooper.planning.load import Group, Load, plan_load
    from paratrooper.planning.plan import ground_speed, plan_drop, plan_sweep

    target = GeoPoint(45.0, 7.0)
    load = Load((Group(name="a", kind="belly", jumpers=2, opening_altitude=1000.0),))
    calls = {
        "jump must be a paratrooper.Jump, got None": [
            lambda: plan_drop(None, target, 30.0),
            lambda: ground_speed(None, 45.0),
            lambda: plan_load(None, load, target, 30.0),
        ],
        "jump must be a paratrooper.Jump, got 'examples/windy.toml'": [
            lambda: plan_drop("examples/windy.toml", target, 30.0)
        ],
        "phases must be the JumpPhases of one jump (find_phases, or one of find_jumps'), got None": [
            lambda: canopy_segment(None)
        ],
        "jump_at must be a callable of a time giving (jump, members), got None": [
            lambda: plan_sweep(["2020-02-22T06:00Z"], None, target, 30.0)
        ],
    }
    for message, ways in calls.items():
        for call in ways:
            with pytest.raises(TypeError) as info:
                call()
            assert str(info.value) == message


def test_the_model_functions_name_another_object_by_its_type():
    # measured before: "jump must be a paratrooper.Jump, got JumpResult(jump=Jump(exit=Exit(altitu..."
    import numpy as np

    from paratrooper import REPORT_JUMP, build_model, jump_closed_form, solve
    from paratrooper.physics.state import State

    not_a_jump = State(t=0.0, x=0.0, y=5000.0, z=0.0, vx=50.0, vy=0.0, vz=0.0)
    calls = {
        "jump must be a paratrooper.Jump, got State": lambda: jump_closed_form(not_a_jump, [0.0, 1.0]),
        "model must be a paratrooper.JumpModel (build_model, build_report_model), got State": lambda: solve(not_a_jump),
        "start must be a paratrooper State, got Jump": lambda: build_model(
            REPORT_JUMP, np.arange(3.0), start=REPORT_JUMP
        ),
    }
    for message, call in calls.items():
        with pytest.raises(TypeError) as info:
            call()
        assert str(info.value) == message


def test_the_jumps_of_a_log_where_one_jump_is_taken_are_a_type_error_naming_phases():
    # measured before: AttributeError: 'tuple' object has no attribute 'exit' (find_jumps gives a tuple)
    from pathlib import Path

    from paratrooper.logs.phases import classify, exit_platform, find_jumps
    from paratrooper.logs.tracks import read_track
    from paratrooper.plotting.tracks import plot_ground_track, plot_track_altitude, plot_track_vertical_speed

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    jumps = find_jumps(track)
    wanted = "phases must be the JumpPhases of one jump (find_phases, or one of find_jumps'), got tuple"
    for call in (plot_track_altitude, plot_track_vertical_speed, plot_ground_track, classify):
        with pytest.raises(TypeError) as info:
            call(track, jumps)
        assert str(info.value) == wanted, call.__name__
    with pytest.raises(TypeError, match=r"^exit_ must be a Moment \(a JumpPhases' exit\), got 'x'$"):
        exit_platform(track, "x")


@pytest.mark.parametrize(
    ("jumps", "error", "message"),
    [
        ("x", ParameterError, "jumps: must be a list or a tuple of JumpPhases (find_jumps), got 'x'"),
        (
            [None],
            TypeError,
            "jumps[0] must be the JumpPhases of one jump (find_phases, or one of find_jumps'), got None",
        ),
    ],
    ids=["a string", "a list of None"],
)
def test_a_logs_map_features_of_no_jumps_name_the_jumps(jumps, error, message):
    # measured before: 'x' was taken letter by letter and failed inside on "'str' object has no attribute 'exit'"
    from pathlib import Path

    from paratrooper.logs.phases import track_features
    from paratrooper.logs.tracks import read_track

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    with pytest.raises(error) as info:
        track_features(track, jumps)
    assert str(info.value) == message


def test_a_map_of_another_object_than_a_log_is_a_type_error_naming_track():
    from paratrooper.logs.phases import track_features

    with pytest.raises(TypeError) as info:
        track_features("log.csv")
    assert str(info.value) == "track must be a paratrooper Track (read_track), got 'log.csv'"
