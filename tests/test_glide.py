"""The gliding canopy: validation, density scaling, brakes and the cited presets."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.physics.glide import MC6, PRESETS, RAM_AIR, GlideCanopy


def test_presets_hold_their_cited_numbers():
    # US Army TM 10-1670-327-23&P: 10 knots forward, 14.5-18.5 ft/s down (middle 16.5), 360 degrees in 5 s
    assert_allclose(MC6.airspeed, 10 * 1852 / 3600, rtol=1e-12)
    assert_allclose(MC6.sink_rate, 16.5 * 0.3048, rtol=1e-12)
    assert_allclose(360.0 / MC6.max_turn_rate, 5.0, rtol=1e-12)
    # The Skydiving Handbook: 20 mph forward, 3 to 1 glide
    assert_allclose(RAM_AIR.airspeed, 20 * 0.44704, rtol=1e-12)
    assert RAM_AIR.glide_ratio == 3.0
    assert set(PRESETS) == {"mc6", "ram-air", "sport"}


def test_speeds_scale_as_the_root_of_the_density_ratio():
    canopy = GlideCanopy(airspeed=10.0, glide_ratio=2.5, max_turn_rate=60.0, reference_density=1.2)
    v, s = canopy.speeds(0.3)  # a quarter of the reference density: twice the speeds
    assert_allclose(v, 20.0, rtol=1e-12)
    assert_allclose(s, 8.0, rtol=1e-12)
    assert_allclose(v / s, 2.5, rtol=1e-12)


def test_speeds_of_arrays():
    v, s = MC6.speeds([1.225, 1.225 / 4])
    assert_allclose(v, [MC6.airspeed, 2 * MC6.airspeed], rtol=1e-12)
    assert_allclose(s, [MC6.sink_rate, 2 * MC6.sink_rate], rtol=1e-12)


def test_brakes_interpolate_the_polar_linearly():
    canopy = GlideCanopy(
        airspeed=10.0, glide_ratio=2.5, max_turn_rate=60.0, brakes=0.5, brake_airspeed=4.0, brake_glide_ratio=1.0
    )
    v, s = canopy.trim
    assert_allclose(v, 7.0, rtol=1e-12)  # halfway from 10 to 4
    assert_allclose(s, 4.0, rtol=1e-12)  # halfway from 10/2.5 = 4 to 4/1 = 4


def test_turn_rate_in_radians():
    assert_allclose(MC6.turn_rate, math.radians(72.0), rtol=1e-12)


@pytest.mark.parametrize(
    ("changes", "parameter"),
    [
        ({"airspeed": 0.0}, "airspeed"),
        ({"airspeed": -5.0}, "airspeed"),
        ({"glide_ratio": 0.0}, "glide_ratio"),
        ({"glide_ratio": -1.0}, "glide_ratio"),
        ({"max_turn_rate": 0.0}, "max_turn_rate"),
        ({"max_turn_rate": float("nan")}, "max_turn_rate"),
        ({"reference_density": 0.0}, "reference_density"),
        ({"roll_time": -1.0}, "roll_time"),
        ({"brakes": 0.5}, "brakes"),
        ({"brake_airspeed": 4.0}, "brake_glide_ratio"),
        ({"brakes": 1.5, "brake_airspeed": 4.0, "brake_glide_ratio": 1.0}, "brakes"),
        # brakes slow a canopy: a full-brake point faster than the trim flew an MC-6 4.8 km for 1.3
        ({"brakes": 1.0, "brake_airspeed": 20.0, "brake_glide_ratio": 5.0}, "brake_airspeed"),
        ({"airspeed": "fast"}, "airspeed"),
        ({"name": ""}, "name"),
    ],
)
def test_bad_canopies_name_the_parameter(changes, parameter):
    with pytest.raises(ParameterError) as info:
        MC6.with_(**changes)
    assert info.value.parameter == parameter
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("rows", "said"),
    [
        ([[-1.0, 0.0], [2.0, 3.0]], "its first time is -1 s"),
        ([[0.0, 0.0], [2.0, 3.0], [2.0, 5.0]], "row 3's time 2 s does not follow row 2's, 2 s"),
    ],
)
def test_a_heading_programmes_times_are_named_where_they_go_wrong(rows, said):
    # the message said "from 0" while a programme may start later (its first heading held until then)
    from paratrooper.physics.glide import heading_table

    with pytest.raises(ParameterError, match="none before 0 \\[s\\]: " + said + "$"):
        heading_table(rows)


@pytest.mark.parametrize(
    "rows",
    [[[0.0, 1e9], [10.0, 1e9]], [["0", "9_0"]], np.ma.masked_array([[0.0, 0.0], [10.0, 90.0]], [[0, 0], [0, 1]])],
    ids=["beyond a thousand turns", "text", "masked"],
)
def test_a_heading_programmes_rows_are_numbers_in_the_headings_range(rows):
    # measured before: 1e9 degrees failed after the solve; "9_0" was flown as 90°; the masked 90° was flown
    from paratrooper.physics.glide import heading_table

    with pytest.raises(ParameterError) as info:
        heading_table(rows)
    assert info.value.parameter == "heading_programme"


def test_a_programme_winds_on_through_a_spiral():
    # measured before: a fitted canopy flight's programme (-3693 degrees in row 111) was refused beyond 3600
    from paratrooper.physics.glide import heading_table

    assert heading_table([[0.0, 0.0], [100.0, -3692.67]])[1, 1] == -3692.67


@pytest.mark.parametrize("heading", [3601.0, -3600.0, 360_000.0, -360_000.0])
def test_a_constant_heading_takes_the_rows_range(heading):
    # measured before: a constant was refused beyond (-3600, 3600] (-3600 refused, +3600 taken), a row to
    # ±360000 taken
    from paratrooper.physics.glide import heading_table

    assert heading_table(heading)[0, 1] == heading


@pytest.mark.parametrize("heading", [360_000.0, -360_000.0])
def test_a_rows_heading_may_be_the_limit_itself(heading):
    from paratrooper.physics.glide import heading_table

    assert heading_table([[0.0, heading]])[0, 1] == heading


@pytest.mark.parametrize("programme", [360_001.0, -360_001.0])
def test_a_constant_heading_beyond_a_thousand_turns_is_refused_with_the_limit(programme):
    from paratrooper.physics.glide import heading_table

    with pytest.raises(ParameterError, match=r"^heading_programme: .*-360000 .*360000 \[degrees\]"):
        heading_table(programme)


@pytest.mark.parametrize("heading", [360_001.0, -360_001.0])
def test_a_rows_heading_beyond_a_thousand_turns_is_refused_with_the_limit(heading):
    from paratrooper.physics.glide import heading_table

    with pytest.raises(ParameterError, match=r"^heading_programme: .*-360000 .*360000 \[degrees\]"):
        heading_table([[0.0, 0.0], [1e4, heading]])
