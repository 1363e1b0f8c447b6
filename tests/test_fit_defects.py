"""What the free-fall fit, the canopy fit and a jumper's drag refuse before any solve or simulation.

The free fall flown again (:func:`predict_freefall`) with a drag or an
extension it cannot fly; a jumper's fits, names and switch that are not
what :func:`jumper_drag` pairs; times before or beyond the log, refused by
name by both fits alike; a canopy's band height outside its range. The log
is the shipped Loen BASE jump (tests/data/README.md): 865 rows at 5 Hz,
08:02:19.40 to 08:05:12.40Z, whose first (hAcc 33 m) is no valid fix: its
times run from t = 0.0 to 172.8 s after the first valid fix.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.canopy_fit import fit_canopy_flight
from paratrooper.logs.fit import CHANNELS, Estimate, Series, check_within, fit_freefall, predict_freefall
from paratrooper.logs.jumper import jumper_drag
from paratrooper.logs.tracks import read_track
from tests.test_fit_adequacy import result

BASE = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"
#: The Loen log's times: from its second row (08:02:19.60Z) to its last (08:05:12.40Z).
SPAN = "the log's fixes run from t = 0.0 to 172.8 s"


@pytest.fixture(scope="module")
def track():
    return read_track(BASE)


# -- the free fall flown again ------------------------------------------------------------------------


def still_fall(altitude: float = 6000.0, seconds: float = 30.0):
    """A fit of a fall from rest at `altitude` [m] in calm air, fixes every 0.2 s for `seconds` (no GEKKO)."""
    t = np.round(np.arange(0.0, seconds + 1e-9, 0.2), 10)
    zeros = np.zeros(t.size)
    series = Series(t, zeros, zeros, np.full(t.size, altitude), zeros, zeros, zeros)
    state = {"north": 0.0, "east": 0.0, "altitude": altitude, "vel_north": 0.0, "vel_east": 0.0, "vel_down": 0.0}
    base = result(0.007)
    from dataclasses import replace

    return replace(base, measured=series, fitted=series, initial={c: Estimate(state[c]) for c in CHANNELS})


@pytest.mark.parametrize("extend", [math.nan, math.inf, "x", None, True, -0.5, 100.0, 3.01])
def test_an_extension_that_is_no_fraction_from_0_to_3_is_refused(extend, recwarn):
    # the fall is flown on for `extend` times its duration: 100 flies a 30-s fall for 50 minutes more
    with pytest.raises(ParameterError) as info:
        predict_freefall(still_fall(), 0.007, extend=extend)
    assert info.value.parameter == "extend"
    assert str(info.value).startswith("extend: must be a finite number >= 0 and <= 3 [-], got ")
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


@pytest.mark.parametrize("drag", [0.0, -0.01, -0.0, math.nan, "0.007", True, 1000.5, 1e4])
def test_a_drag_that_is_no_positive_drag_area_per_mass_is_refused(drag, recwarn):
    # a drag of 0 is a fall in a vacuum; a negative one speeds the fall up until the integration fails
    with pytest.raises(ParameterError) as info:
        predict_freefall(still_fall(), drag)
    assert info.value.parameter == "drag_area_per_mass"
    assert str(info.value).startswith("drag_area_per_mass: must be a finite number > 0 and <= 1000 [m²/kg], got ")
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_the_ends_of_the_extension_are_flown():
    fit = still_fall(seconds=10.0)
    assert np.array_equal(predict_freefall(fit, 0.007, extend=0.0).t, fit.measured.t)
    longest = predict_freefall(fit, 0.007, extend=3)
    # 10 s of fixes every 0.2 s, then 30 s more at the same spacing
    assert longest.t.size == 51 + 150
    assert longest.t[-1] == pytest.approx(40.0)


def test_a_small_drag_falls_as_in_a_vacuum():
    # by hand: from rest, 10 s fall g t²/2 = 490.5 m; the drag of 1e-6 m²/kg slows it by under 0.2 m
    # (at most 0.5·0.66 kg/m³·1e-6 m²/kg·(98 m/s)² = 0.003 m/s²)
    fell = predict_freefall(still_fall(seconds=10.0), 1e-6, extend=0.0)
    assert fell.altitude[-1] == pytest.approx(6000.0 - 0.5 * 9.81 * 100.0, abs=0.5)
    assert fell.vel_down[-1] == pytest.approx(98.1, abs=0.05)


# -- a jumper's drag from several fits ----------------------------------------------------------------


def two():
    return [result(0.0070), result(0.0066)]


def test_too_few_adequate_fits_name_the_fits():
    with pytest.raises(ParameterError) as info:
        jumper_drag([], [])
    assert info.value.parameter == "fits"
    assert info.value.message == "a jumper's drag needs at least 2 adequate fits, got 0 (no jumps given)"
    with pytest.raises(ParameterError) as info:
        jumper_drag([result(0.007), "no jump: none"], ["a", "b"], check=False)
    assert info.value.parameter == "fits"
    assert info.value.message == "a jumper's drag needs at least 2 adequate fits, got 1 (b: no jump: none)"


@pytest.mark.parametrize(
    ("fits", "said"),
    [
        (None, "must be a list or a tuple of fits (FitResult) or messages (str), one per jump, got None"),
        ("ab", "must be a list or a tuple of fits (FitResult) or messages (str), one per jump, got 'ab'"),
        ({"a": 1, "b": 2}, "must be a list or a tuple of fits (FitResult) or messages (str), one per jump, got "),
        ([1, 2], "item 1 must be a FitResult (fit_freefall) or a message (str) saying why the jump has none, got 1"),
        ([result(0.007), None], "item 2 must be a FitResult (fit_freefall) or a message (str) saying why "),
    ],
)
def test_fits_that_are_no_list_of_fits_or_messages_are_refused(fits, said):
    with pytest.raises(ParameterError) as info:
        jumper_drag(fits, ["a", "b"], check=False)
    assert info.value.parameter == "fits"
    assert info.value.message.startswith(said)


def test_a_generator_of_fits_is_refused_by_name():
    with pytest.raises(ParameterError) as info:
        jumper_drag((f for f in two()), ["a", "b"], check=False)
    assert info.value.parameter == "fits"
    assert "must be a list or a tuple" in info.value.message


@pytest.mark.parametrize(
    ("names", "said"),
    [
        ("ab", "must be a list or a tuple of names (str), one per fit, got 'ab'"),
        (None, "must be a list or a tuple of names (str), one per fit, got None"),
        ([1, 2], "item 1 must be a non-empty str, got 1"),
        (["a", ""], "item 2 must be a non-empty str, got ''"),
        (["a", " "], "item 2 must be a non-empty str, got ' '"),
        (["a", "a"], "must be distinct: 'a' is given twice"),
        (["a"], "must be one per fit: 1 names for 2 fits"),
    ],
)
def test_names_that_are_no_distinct_strings_one_per_fit_are_refused(names, said):
    with pytest.raises(ParameterError) as info:
        jumper_drag(two(), names, check=False)
    assert info.value.parameter == "names"
    assert info.value.message == said


@pytest.mark.parametrize("check", ["no", 0, 1, None, "False"])
def test_the_check_must_be_true_or_false(check):
    with pytest.raises(ParameterError) as info:
        jumper_drag(two(), ["a", "b"], check=check)
    assert str(info.value) == f"check: must be True or False, got {check!r}"


def test_names_as_a_tuple_or_an_array_and_numpys_false_are_taken():
    jumper = jumper_drag(tuple(two()), np.array(["a", "b"]), check=np.bool_(False))
    assert jumper.names == ("a", "b")
    assert all(type(n) is str for n in jumper.names)
    assert jumper.left_out == ()
    assert jumper.mean == pytest.approx(0.0068, rel=1e-12)


# -- the fits' times: within the log ------------------------------------------------------------------


def test_a_free_fall_starting_before_the_log_is_refused_before_any_solve(track):
    # refused from the times alone, before any solve: a start before the log takes in fixes no free fall holds
    began = time.perf_counter()
    with pytest.raises(ParameterError) as info:
        fit_freefall(track, -1e6, 90.8, band_height=None, varying=False, stderr=False, max_time=5.0, workers=1)
    assert time.perf_counter() - began < 2.0
    assert str(info.value) == f"t_start: must be at or after the log's first fix: {SPAN}, got -1e+06 s"
    with pytest.raises(ParameterError, match=r"^t_start: must be at or after the log's first fix: .* got -0.2 s$"):
        fit_freefall(track, -0.2, 90.8, band_height=None, varying=False, stderr=False, max_time=5.0, workers=1)


def test_a_flight_from_the_first_fix_or_to_beyond_the_last_is_within_the_log(track):
    check_within(track, 0.0, 90.8)
    check_within(track, 100.0, 1e6)


@pytest.mark.parametrize(
    ("t_start", "t_end", "said"),
    [
        (5000.0, 6000.0, f"t_start: must be before the log's last fix: {SPAN}, got 5000 s"),
        (172.8, 200.0, f"t_start: must be before the log's last fix: {SPAN}, got 172.8 s"),
        (-1e6, -1e5, f"t_end: must be after the log's first fix: {SPAN}, got -100000 s"),
        (-10.0, 140.0, f"t_start: must be at or after the log's first fix: {SPAN}, got -10 s"),
    ],
)
def test_a_canopy_flight_outside_the_log_is_refused_as_a_free_fall_is(track, t_start, t_end, said):
    with pytest.raises(ParameterError) as canopy:
        fit_canopy_flight(track, t_start, t_end)
    assert str(canopy.value) == said
    with pytest.raises(ParameterError) as free_fall:
        fit_freefall(track, t_start, t_end, band_height=None, varying=False, stderr=False, max_time=5.0, workers=1)
    assert str(free_fall.value) == said


@pytest.mark.parametrize("band_height", [1e9, 50_000.1, 9.9, 1.0, 0.5])
def test_a_canopy_band_height_outside_10_to_50000_m_is_refused(track, band_height):
    with pytest.raises(ParameterError) as info:
        fit_canopy_flight(track, 100.2, 140.0, band_height=band_height)
    assert str(info.value) == f"band_height: must be a finite number >= 10 and <= 50000 [m], got {band_height!r}"


@pytest.mark.parametrize("band_height", [10.0, 50_000.0])
def test_a_canopy_band_height_at_the_ends_of_its_range_is_fitted(track, band_height):
    # the Loen canopy flight, 100.2 to 140.0 s, spans 8 to 207 m: 20 bands of 10 m, one band of 50 km
    fit = fit_canopy_flight(track, 100.2, 140.0, band_height=band_height)
    assert fit.status == "fitted"
    assert len(fit.bands) == (20 if band_height == 10.0 else 1)


def test_the_default_bands_are_left_out_of_a_free_fall_too_short_for_them_and_a_given_height_is_refused():
    # measured before: "band_height: must be under the 294 m the fitted free fall spans", a height nobody gave
    from paratrooper.logs.fit import BAND_HEIGHT, fit_freefall
    from paratrooper.logs.tracks import read_track

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    fit = fit_freefall(track, 62.0, 72.5, stderr=False, varying=False)
    assert fit.banded is None
    with pytest.raises(ParameterError, match="^band_height: must be under the"):
        fit_freefall(track, 62.0, 72.5, stderr=False, varying=False, band_height=BAND_HEIGHT)
    with pytest.raises(ParameterError, match="^band_height: must be a height"):
        fit_freefall(track, 62.0, 72.5, band_height="yes")


@pytest.mark.parametrize(
    ("checks", "message"),
    [({"x": "y"}, "'x' is no check of a fit"), (None, "must be a mapping"), ({"wind_speed": "a"}, "wind_speed must")],
)
def test_adequacy_of_no_fits_checks_is_refused(checks, message):
    # measured before: adequacy({"x": "y"}) was () -- adequate
    from paratrooper.logs.fit import adequacy

    with pytest.raises(ParameterError, match=f"^checks: {message}"):
        adequacy(checks)


def test_the_same_fit_twice_or_fits_under_two_gravities_make_no_jumpers_drag():
    # measured before: jumper_drag([f, f], ...) had a spread of 0.0, and 9.81 and 9.0 were averaged
    from dataclasses import replace

    one, other = result(0.007), result(0.0072)
    with pytest.raises(ParameterError) as info:
        jumper_drag([one, other, one], ["a", "b", "c"], check=False)
    assert str(info.value) == "fits: item 3 ('c') is item 1 ('a') again: give each jump once"
    with pytest.raises(ParameterError) as info:
        jumper_drag([one, replace(other, gravity=9.0)], ["a", "b"], check=False)
    assert str(info.value) == "fits: must be fitted under one gravity, got 9, 9.81 [m/s²]"
    assert jumper_drag([one, other], ["a", "b"], check=False).spread > 0.0


def test_a_scenario_of_a_log_beyond_the_pole_rules_latitude_sets_no_heading(tmp_path, capsys, monkeypatch):
    # measured before: J3 moved to 89.6 deg N was written with "heading = 286.62", a true track no plan may fly
    import tests.synthetic_tracks as synthetic_tracks
    from paratrooper.cli.main import main
    from paratrooper.scenario.file import load_jump

    monkeypatch.setattr(synthetic_tracks, "REFERENCE", (89.6, 3.15))
    log = tmp_path / "polar.CSV"
    log.write_text(synthetic_tracks.synthetic_log().text, encoding="utf-8")
    out = tmp_path / "polar.toml"
    assert main(["fit", str(log), "--no-bands", "--no-varying", "--quiet", "--scenario-out", str(out)]) == 0
    text = out.read_text()
    assert "\nheading =" not in text
    assert "# No heading: the exit is beyond 89 degrees of latitude" in text
    assert "degrees true" not in text  # the header said the track it then said has no meaning
    assert load_jump(out).exit.heading is None


def test_a_track_cut_to_no_fixes_is_refused_by_both_fits():
    # measured before: "IndexError: index 0 is out of bounds for axis 0 with size 0" of Track.between(20, 10)
    from paratrooper.logs.canopy_fit import fit_canopy_flight
    from paratrooper.logs.fit import fit_freefall
    from paratrooper.logs.tracks import read_track

    empty = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV").between(20.0, 10.0)
    assert empty.size == 0
    for fit in (fit_freefall, fit_canopy_flight):
        with pytest.raises(ParameterError, match=r"^track: has no fixes: give a track holding the flight to fit$"):
            fit(empty, 0.0, 10.0)
