"""Library refusals name the library's own argument, and plots refuse an Axes of the other kind.

The command line checks its options itself, before any solve, and names
them (``--reachable-area``, ``--wind-turn``); a library call is named by
the argument it was given.
"""

from __future__ import annotations

import pytest
from matplotlib.figure import Figure

from paratrooper import simulate
from paratrooper.errors import ParameterError
from paratrooper.gekko.guide import Flight, descent, guide, reachable_area
from paratrooper.io.geo import GeoPoint
from paratrooper.physics.glide import MC6
from paratrooper.physics.wind import UniformWind, VeeredWind
from paratrooper.planning.plan import Sampling, plan_drop
from paratrooper.planning.uncertainty import Normal
from paratrooper.plotting.jump import plot_ground_track, plot_trajectory_3d
from paratrooper.scenario.jump import Jump, Numerics


def test_a_reachable_area_of_too_few_directions_names_n():
    # it named the command line's reachable_area
    with pytest.raises(ParameterError, match=r"^n: must be a whole number from 3 to 720, got 0$"):
        reachable_area(Flight.opening(MC6, 300.0), 0)


def test_a_veer_out_of_range_names_turn():
    with pytest.raises(ParameterError, match=r"^turn: "):
        VeeredWind(UniformWind(3.0, 0.0), turn=360.0)


def test_a_scale_out_of_range_names_scale():
    with pytest.raises(ParameterError, match=r"^scale: "):
        VeeredWind(UniformWind(3.0, 0.0), scale=-1.0)


def test_a_jumps_veer_out_of_range_still_names_wind_turn():
    with pytest.raises(ParameterError, match=r"^wind_turn: "):
        Jump(wind_x=3.0, wind_turn=360.0)


@pytest.mark.parametrize("target", [{"x": 1.0, "z": 2.0}, {1.0, 2.0}, "12", (1.0,), (1.0, 2.0, 3.0)])
def test_a_target_that_is_not_two_numbers_names_target(target):
    # a mapping failed inside the guidance with a bare KeyError: 0
    with pytest.raises(ParameterError, match=r"^target: must be two numbers \(x, z\) \[m\], got "):
        guide(Flight.opening(MC6, 300.0), target)


@pytest.mark.parametrize("zone", [300.0, "dz"])
def test_a_drop_zone_that_is_no_drop_zone_names_drop_zone(zone):
    # a radius alone, as --dz-radius takes it, failed on the float's missing check_holds
    with pytest.raises(ParameterError, match=r"^drop_zone: must be a DropZone"):
        plan_drop(Jump(), GeoPoint(45.0, 7.0), 30.0, drop_zone=zone, uncertainty={"wind_z": Normal(0.0, 1.0)})


@pytest.mark.parametrize("uncertainty", [5, [("wind_z", Normal(0.0, 1.0))]])
def test_an_uncertainty_that_is_no_mapping_names_uncertainty(uncertainty):
    with pytest.raises(ParameterError, match=r"^uncertainty: must be a mapping of parameter names to distributions"):
        Sampling(uncertainty=uncertainty)


def test_a_sampling_that_is_no_sampling_names_sampling():
    with pytest.raises(ParameterError, match=r"^sampling: must be a Sampling or None, got 5$"):
        plan_drop(Jump(), GeoPoint(45.0, 7.0), 30.0, sampling=5)


@pytest.fixture(scope="module")
def result():
    return simulate(Jump(numerics=Numerics("fast")))


def test_a_2d_plot_given_a_3d_axes_names_ax(result):
    # it failed inside matplotlib: Axes3D.quiver() missing 2 required positional arguments
    ax = Figure().add_subplot(projection="3d")
    with pytest.raises(ParameterError, match=r"^ax: must be a 2D Axes"):
        plot_ground_track(result, ax=ax)


@pytest.mark.parametrize("projection", ["polar", "aitoff"])
def test_a_2d_plot_given_a_curved_axes_names_ax_and_draws_nothing(result, projection):
    # a polar Axes took x's metres for radians, and plot_ground_track drew 3 lines before matplotlib's own error
    ax = Figure().add_subplot(projection=projection)
    with pytest.raises(ParameterError, match=rf"^ax: must be a 2D Axes \(rectilinear\), got a '{projection}' one"):
        plot_ground_track(result, ax=ax)
    assert len(ax.lines) == 0


def test_a_2d_plot_takes_a_plain_axes(result):
    ax = Figure().add_subplot()
    plot_ground_track(result, ax=ax)
    assert len(ax.lines) > 0


def test_a_3d_plot_given_a_2d_axes_names_ax(result):
    with pytest.raises(ParameterError, match=r"^ax: must be a 3D Axes"):
        plot_trajectory_3d(result, ax=Figure().add_subplot())


def test_a_descents_altitude_past_the_ground_is_refused():
    # it extrapolated the dense output's last step: -1.01e34 m
    d = descent(Flight.opening(MC6, 300.0))
    with pytest.raises(ParameterError, match=r"^t: must be within the flight, from 0 to "):
        d.altitude(d.duration + 100.0)


def test_a_descents_altitude_at_the_ground_is_the_ground():
    d = descent(Flight.opening(MC6, 300.0))
    assert float(d.altitude(d.duration)) == pytest.approx(0.0, abs=1e-6)


def test_a_figure_of_panels_given_an_axes_names_fig():
    # measured before: AttributeError: 'Axes' object has no attribute 'subplots'
    from paratrooper.plotting.weather import plot_profile
    from paratrooper.weather.profile import Profile

    columns = {"pressure": (1e5, 9e4), "altitude": (0.0, 900.0), "wind_north": (1.0, 2.0), "wind_east": (0.0, 0.0)}
    profile = Profile(**columns, temperature=(288.0, 282.0), density=(1.2, 1.1), source="era5.nc")
    with pytest.raises(TypeError) as refused:
        plot_profile(profile, fig=Figure().add_subplot())
    assert str(refused.value) == "fig must be a matplotlib Figure or None, got Axes"
