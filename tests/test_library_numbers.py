"""Numbers of every real kind (a Fraction, numpy's half and single floats) are taken as the floats they are.

A notebook's numbers come as Fractions, numpy scalars of every width, or
ints: each public call takes them as a :class:`~paratrooper.Jump` does,
computes in double precision, and writes plain floats.
"""

from __future__ import annotations

import json
import math
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, Numerics, ParameterError
from paratrooper.io.files import json_text
from paratrooper.logs.canopy_fit import fit_canopy_flight
from paratrooper.logs.fit import fit_freefall
from paratrooper.planning.plan import GeoPoint, plan_drop
from paratrooper.scenario.file import load_jump
from paratrooper.weather import read_profile
from tests.synthetic_canopy import Flight, noisy
from tests.test_canopy_fit import as_track

ROOT = Path(__file__).resolve().parents[1]
WINDY = ROOT / "examples" / "windy.toml"
ERA5 = ROOT / "tests" / "data" / "era5-euroc-excerpt.nc"


def test_load_jump_takes_a_numerics_as_a_jump_does():
    # measured before: TypeError "'Numerics' object is not iterable", and scripts/make_figures.py ended in it
    jump = load_jump(WINDY, numerics=Numerics(output_step=0.25))
    assert jump.numerics == Numerics(output_step=0.25)
    assert jump == load_jump(WINDY).with_(numerics=Numerics(output_step=0.25))


@pytest.mark.parametrize("value", [None, 3, [("output_step", 0.25)]])
def test_load_jump_refuses_numerics_that_are_no_table_in_one_line(value):
    # measured before: TypeError "'NoneType' object is not iterable"
    with pytest.raises(ParameterError, match=r"^numerics: must be a table or a Numerics, got "):
        load_jump(WINDY, numerics=value)


@pytest.fixture(scope="module")
def canopy_track():
    data = noisy(Flight(), 0)
    return as_track(data), float(data["t"][-1])


@pytest.mark.parametrize("density", [Fraction(6, 5), np.float16(1.25), np.float32(1.2)])
def test_a_canopy_fit_takes_any_real_reference_density(canopy_track, density):
    # measured before: Fraction(6, 5) ended in numpy's "loop of ufunc does not support argument 0 of type float"
    track, end = canopy_track
    fitted = fit_canopy_flight(track, 0.0, end, reference_density=density)
    again = fit_canopy_flight(track, 0.0, end, reference_density=float(density))
    assert type(fitted.reference_density) is float
    assert fitted.reference_density == float(density)
    assert fitted.to_dict() == again.to_dict()
    json.dumps(fitted.to_dict(), allow_nan=False)  # a plain float: the standard library writes it


def test_a_free_fall_fit_computes_in_double_precision_whatever_the_masss_kind(tmp_path):
    # measured before: np.float16(85) gave a drag area of 0.59521484375 (the float's 0.595368), and a
    # Fraction's fit could not be written as JSON
    import tests.synthetic_tracks as synthetic_tracks
    from paratrooper.logs.fit import segment
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track

    log = tmp_path / "synthetic.CSV"
    log.write_text(synthetic_tracks.synthetic_log().text, encoding="utf-8")
    track = read_track(log)
    phases = find_phases(track)
    t_start, t_end = segment(phases.exit.t, phases.deploy.t)
    quick = {"stderr": False, "band_height": None, "varying": False}
    fitted = fit_freefall(track, t_start, t_end, mass=np.float16(85.0), gravity=Fraction(981, 100), **quick)
    assert type(fitted.mass) is float
    assert type(fitted.gravity) is float
    assert fitted.drag_area is not None
    # the drag area is the fitted drag per unit mass times the mass, in double precision
    assert fitted.drag_area.value == pytest.approx(85.0 * fitted.drag_area_per_mass.value, rel=1e-15)
    json.loads(fitted.to_json())


def test_a_drop_plans_limits_are_written_as_plain_floats():
    # measured before: Fraction(3000) was kept in to_dict(), which json_text could not write
    jump = REPORT_JUMP.with_(
        drag_law="vector",
        duration=math.inf,
        wind_x=3.0,
        wind_z=-2.0,
        deploy_altitude=1000.0,
        deploy_time=None,
        canopy_diameter=7.0,
        canopy_cd=0.56,
        drag_open=None,
    )
    plan = plan_drop(jump, GeoPoint(47.0, 8.0), 90.0, max_drift=Fraction(3000), max_ground_wind=np.float16(5.1))
    limits = {check["name"]: check for check in plan.to_dict()["go_no_go"]["checks"]}
    assert type(limits["drift"]["limit"]) is float
    assert limits["drift"]["limit"] == 3000.0
    assert type(limits["ground wind"]["limit"]) is float
    assert type(limits["ground wind"]["ok"]) is bool  # numpy's bool_ before
    json.dumps(plan.to_dict(), allow_nan=False)
    json.loads(json_text(plan.to_dict()))


def test_a_weather_point_of_any_real_kind_is_read_as_its_float():
    # measured before: "lat: must be a number from -90 to 90 [deg], got Fraction(47, 1)"
    exact = read_profile(ERA5, lat=39.5, lon=-8.25, time="2022-10-14T12:00Z")
    other = read_profile(ERA5, lat=Fraction(79, 2), lon=np.float32(-8.25), time="2022-10-14T12:00Z")
    np.testing.assert_array_equal(other.wind_east, exact.wind_east)
    assert (other.lat, other.lon) == (39.5, -8.25)


def test_numerical_settings_keep_their_numbers_as_floats():
    from paratrooper.gekko.settings import Elements, Settings

    elements = Elements(longest=Fraction(1, 2), growth=np.float16(1.5))
    assert (type(elements.longest), type(elements.growth)) == (float, float)
    assert elements == Elements(longest=0.5, growth=1.5)
    settings = Settings(name="x", first_fraction=Fraction(1, 10), approach_step=np.float32(0.25))
    assert type(settings.first_fraction) is float
    assert type(settings.approach_step) is float
    assert settings.first_fraction == 0.1


@pytest.mark.parametrize("ground", [Fraction(3000), np.float16(3000.0), 3000])
def test_an_override_setting_a_bound_is_echoed_whatever_its_kind(ground):
    # measured before: Fraction(3000) ended in "unsupported format string passed to Fraction.__format__"
    isa = ROOT / "examples" / "isa.toml"
    with pytest.raises(ParameterError, match=r"^ground_elevation: 3000 leaves the deploy_altitude in "):
        load_jump(isa, ground_elevation=ground)


def test_a_none_given_for_a_files_value_is_the_callers_not_the_bounds():
    # measured before: "ground_elevation: 3000 leaves the altitude in FILE out of range (... got None)"
    isa = ROOT / "examples" / "isa.toml"
    with pytest.raises(
        ParameterError, match=r"^altitude: must be a finite number > 3000 and <= 50000 \[m\], got None$"
    ):
        load_jump(isa, altitude=None, ground_elevation=3000.0)


@pytest.mark.parametrize(("height", "said"), [(Fraction(-1), "-1"), (Fraction(10**6), "1e+06"), (10**400, "1000000")])
def test_an_exit_height_of_any_real_kind_is_refused_in_one_line(height, said):
    # measured before: a Fraction's TypeError, and 10**400's OverflowError
    from paratrooper.planning.plan import check_exit_height

    with pytest.raises(ParameterError, match=rf"^exit_height: must be a finite number > 0 .* got {re.escape(said)}"):
        check_exit_height("exit_height", height, 100.0)
    assert type(check_exit_height("exit_height", Fraction(3000), 100.0)) is float


@pytest.mark.parametrize("bounds", [(-(10**400),), (70.0, 10**400), (Fraction(-(10**400)), 90.0)])
def test_a_truncation_beyond_any_float_is_refused_naming_its_bound(bounds):
    # measured before: OverflowError "int too large to convert to float"
    from paratrooper.planning.uncertainty import Normal

    with pytest.raises(ParameterError, match=r"^(low|high): must be a finite number"):
        Normal(80.0, 5.0, *bounds)


def test_a_ground_speed_at_an_altitude_of_any_real_kind_and_a_kav_of_a_huge_heading():
    # measured before: TypeError "altitude must be a number or an array of numbers", and an OverflowError
    from paratrooper.planning.plan import ground_speed, kav

    jump = REPORT_JUMP.with_(drag_law="vector", wind_x=-5.0)
    assert ground_speed(jump, 45.0, Fraction(3000)) == ground_speed(jump, 45.0, 3000.0)
    with pytest.raises(ParameterError, match=r"^heading: must be"):
        kav(jump, 10**400)


@pytest.mark.parametrize("altitude", [-1e6, -100.0, 0.0, 1e5, 1e300])
def test_a_pass_altitude_is_held_to_an_exits_range_above_the_ground(altitude):
    # measured before: a uniform wind took any altitude (47.99 m/s at -1e6 m and at 1e300 m), and a log profile's
    # wind overflowed at 1e300 m with numpy's warning and blamed the airspeed
    import warnings

    from paratrooper import Jump
    from paratrooper.planning.plan import ground_speed

    jump = Jump(drag_law="vector", wind_z=5.0, wind_profile="log", altitude=4000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ParameterError, match=r"^altitude: must be a finite number > 0 and <= 50000 \[m\]"):
            ground_speed(jump, 45.0, altitude)


def test_a_cross_wind_at_a_pass_altitude_is_said_to_be_there():
    # measured before: "the cross wind at the exit altitude (50.00 m/s)" of a pass flown at 2000 m
    from paratrooper import Jump
    from paratrooper.planning.plan import ground_speed

    with pytest.raises(ParameterError, match=r"^airspeed: the cross wind at the pass altitude 2000 m \(50.00 m/s\)"):
        ground_speed(Jump(drag_law="vector", wind_z=50.0, altitude=4000.0), 45.0, altitude=2000.0)


@pytest.mark.parametrize("ground", [10**400, "5", True, math.nan, Fraction(1, 3) * 1e9])
def test_an_exit_heights_ground_is_checked_as_a_ground(ground):
    # measured before: 10**400 an OverflowError, "5" a TypeError, True a ground of 1 m, nan a range "<= nan"
    from paratrooper.planning.plan import check_exit_height

    with pytest.raises(ParameterError, match=r"^ground_elevation: must be a finite number >= -5000 and <= 20000"):
        check_exit_height("height", 1000.0, ground)


def test_a_settings_whole_numbers_are_kept_as_pythons_ints():
    # measured before: np.int64 kept for peak_steps, peak_elements, crossing_points and table_rows (nodes an int)
    import dataclasses

    from paratrooper.gekko.settings import settings_for

    given = {name: np.int64(3) for name in ("peak_steps", "peak_elements", "crossing_points", "table_rows")}
    settings = dataclasses.replace(settings_for("accurate"), **given)
    assert {name: type(getattr(settings, name)) for name in given} == dict.fromkeys(given, int)
