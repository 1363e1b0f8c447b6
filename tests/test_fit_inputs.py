"""Inputs the fit refuses, before any solve: too short a free fall, no horizontal data, bad arguments, bad bands."""

from __future__ import annotations

import math

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.fit import FitError, check_band_height, check_falling, default_bands, fit_freefall, segment
from paratrooper.logs.tracks import format_flysight, read_track
from tests.test_tracks import fixes as track_fixes


def fixes(n: int):
    """:func:`tests.test_tracks.fixes` thrown at 30 m/s north, as from an aircraft: 36 m/s in all, a free fall's speed
    (at 11 m/s in all, a span is refused as flown under a canopy)."""
    return track_fixes(n, north_speed=30.0)


def test_too_short_a_free_fall_is_not_fitted(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    track = read_track(path)
    with pytest.raises(FitError, match="too short to fit: 8.0 s of free fall, at least 10 s"):
        fit_freefall(track, 0.0, 8.0)
    with pytest.raises(FitError, match="too short to fit: 8.0 s of free fall, at least 10 s"):
        fit_freefall(track, 0.0, 8.0, holdout=1.0)  # too short whatever is held out: the log's, not the holdout's


def test_a_deploy_0_2_s_after_the_exit_leaves_a_free_fall_too_short_to_fit():
    # a hop and pop whose deploy was found 0.2 s after its exit (a recording gap after it) gave the window
    # 822.4 to 821.6 s, which the fit refused as a bad argument: "t_end: must be a finite number > 822.4 [s]"
    with pytest.raises(
        FitError,
        match=r"^the free fall is too short to fit: 0\.0 s of free fall to fit \(0\.2 s from the exit to the "
        r"deploy, less the 1 s before it\), at least 10 s are needed$",
    ):
        segment(822.4, 822.6)


def test_a_free_fall_of_10_s_to_fit_is_the_window_from_the_exit_to_1_s_before_the_deploy():
    assert segment(100.0, 111.0) == (100.0, 110.0)


def test_a_holdout_that_leaves_under_10_s_is_refused_naming_it(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    with pytest.raises(
        ParameterError,
        match=r"^holdout: must leave at least 10 s and 20 fixes of the 14.0-s free fall "
        r"\(71 fixes\) to fit, got 5 s, which leaves 9.0 s \(46 fixes\)$",
    ):
        fit_freefall(read_track(path), 0.0, 14.0, holdout=5.0)


def test_a_holdout_counts_seconds_and_must_leave_20_fixes_of_a_sparse_log(tmp_path):
    # a log of one fix a second: 15 s held out of 29 leave 14 s, but 15 fixes, too few for the 9 unknowns
    rows = {k: v[::5] for k, v in fixes(150).items()}
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**rows), encoding="utf-8")
    with pytest.raises(ParameterError, match=r"^holdout: .* got 15 s, which leaves 14.0 s \(15 fixes\)$"):
        fit_freefall(read_track(path), 0.0, 29.0, holdout=15.0)


def test_a_holdout_that_holds_out_no_fix_is_refused_naming_it(tmp_path):
    # the free fall ends 0.05 s after its last fix: a 0.02-s holdout holds nothing to predict
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    with pytest.raises(ParameterError, match=r"^holdout: holds out no fix: the free fall's last fix is 0.05 s before"):
        fit_freefall(read_track(path), 0.0, 19.85, holdout=0.02)


def test_a_log_without_horizontal_data_is_not_fitted(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("time,altitude\n" + "".join(f"{i * 0.2:.1f},{4000 - 10 * i}\n" for i in range(200)))
    with pytest.raises(FitError, match="no horizontal positions and velocities"):
        fit_freefall(read_track(path), 0.0, 30.0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"mass": -80.0}, "mass"),
        ({"holdout": -1.0}, "holdout"),
        ({"band_height": 0.0}, "band_height"),
        ({"max_time": 0.0}, "max_time"),
        ({"max_iter": 0}, "max_iter"),
        ({"max_iter": 2.5}, "max_iter"),
        ({"workers": 0}, "workers"),
        ({"workers": True}, "workers"),
    ],
)
def test_bad_arguments(tmp_path, kwargs, name):
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        fit_freefall(read_track(path), 0.0, 19.0, **kwargs)
    assert info.value.parameter == name


def test_a_stopped_fit_flies_no_more_of_its_numbers():
    # the banded fit and the sensitivities run in threads, which a Ctrl-C cannot interrupt: each
    # integration looks at the fit's stop first (a stop waited minutes for them on a badly fitting log)
    import threading

    import numpy as np

    from paratrooper.gekko.session import Stopped
    from paratrooper.logs.fit import _simulate

    stopped = threading.Event()
    theta = np.array([0.004, 0.0, 0.0, 0.0, 0.0, 4000.0, 40.0, 0.0, 0.0])
    tau = np.linspace(0.0, 2.0, 5)
    assert _simulate(tau, [theta], 9.81, stopped=stopped)[0]["altitude"][0] == 4000.0
    stopped.set()
    with pytest.raises(Stopped):
        _simulate(tau, [theta], 9.81, stopped=stopped)


def band_log(tmp_path, n: int):
    """`n` fixes 0.2 s apart falling 20 m/s (:func:`tests.test_tracks.fixes`): 4 m a fix."""
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(n)), encoding="utf-8")
    return read_track(path)


def test_a_band_height_of_too_few_fixes_a_band_is_refused_with_the_least_allowed(tmp_path):
    # 301 fixes over 1200 m: at most 15 bands of 20 fixes, each at least 1200/15 = 80 m
    track = band_log(tmp_path, 301)
    with pytest.raises(ParameterError) as info:
        check_band_height(track, 0.0, 60.0, 79.0)
    assert str(info.value) == (
        "band_height: must be at least 80 m for this free fall (301 fixes over 1200 m): each band's wind needs "
        "20 fixes, got 79 m"
    )


def test_the_least_band_height_allowed_is_allowed(tmp_path):
    assert check_band_height(band_log(tmp_path, 301), 0.0, 60.0, 80.0) is None


def test_the_fit_refuses_a_band_height_of_too_few_fixes_before_solving(tmp_path):
    # 10-m bands of a 5-Hz log: one fix a band, a banded fit that ran for minutes
    with pytest.raises(ParameterError, match=r"^band_height: must be at least 80 m for this free fall"):
        fit_freefall(band_log(tmp_path, 301), 0.0, 60.0, band_height=10.0, varying=False)


def test_the_least_band_height_counts_the_fixes_left_by_the_holdout(tmp_path):
    # 30 s held out of 60 leave 151 fixes over 600 m: at most 7 bands, each at least 600/7 = 85.71 m (85.8 as stated)
    with pytest.raises(ParameterError) as info:
        check_band_height(band_log(tmp_path, 301), 0.0, 60.0, 80.0, holdout=30.0)
    assert str(info.value) == (
        "band_height: must be at least 85.8 m for this free fall (151 fixes over 600 m): each band's wind needs "
        "20 fixes, got 80 m"
    )


def test_a_band_as_tall_as_the_free_fall_is_refused(tmp_path):
    # one band is the constant wind: the banded wind was silently left out
    with pytest.raises(ParameterError) as info:
        check_band_height(band_log(tmp_path, 301), 0.0, 60.0, 1200.0)
    assert str(info.value) == (
        "band_height: must be under the 1200 m the fitted free fall spans (one band is no banded wind), got 1200 m"
    )


def test_a_band_just_under_the_free_falls_height_makes_two(tmp_path):
    assert check_band_height(band_log(tmp_path, 301), 0.0, 60.0, 1199.0) is None


def gapped_log(tmp_path, kept):
    """:func:`band_log`'s 301 fixes 4 m apart over 1200 m, only the fixes `kept` (the rest lost to a gap)."""
    columns = fixes(301)
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**{k: v[kept] for k, v in columns.items()}), encoding="utf-8")
    return read_track(path)


def test_a_band_left_empty_by_a_recording_gap_asks_for_taller_bands(tmp_path):
    # 111 of the fixes (3080-3520 m) lost to a gap: 190 fixes, enough for four 300-m bands on average (nine at
    # most), but the band from 3100 to 3400 m holds none; two 600-m bands hold 70 and 120
    track = gapped_log(tmp_path, np.r_[0:120, 231:301])
    with pytest.raises(ParameterError) as info:
        check_band_height(track, 0.0, 60.0, 300.0)
    assert str(info.value) == (
        "band_height: must be at least 600 m for this free fall (190 fixes over 1200 m): each band's wind needs "
        "20 fixes, got 300 m"
    )
    assert check_band_height(track, 0.0, 60.0, 600.0) is None


def test_a_gap_no_band_height_can_bridge_is_no_banded_wind(tmp_path):
    # 60 fixes from 4000 to 3764 m, a gap, 11 from 2840 to 2800 m: two 600-m bands hold 60 and 11
    track = gapped_log(tmp_path, np.r_[0:60, 290:301])
    with pytest.raises(ParameterError) as info:
        check_band_height(track, 0.0, 60.0, 300.0)
    assert str(info.value) == (
        "band_height: leaves the band from 3100 to 3400 m of this free fall with 0 fixes, and two bands already "
        "leave one with fewer than 20 (a recording gap in the free fall): fit no banded wind, got 300 m"
    )
    height, why = default_bands(track, 0.0, 60.0)  # the default goes without, saying why
    assert height is None
    assert why.startswith("leaves the band from")


def test_a_free_fall_of_too_few_fixes_for_two_bands_has_no_band_height(tmp_path):
    with pytest.raises(ParameterError) as info:
        check_band_height(band_log(tmp_path, 39), 0.0, 7.6, 50.0)
    assert str(info.value) == (
        "band_height: the fitted free fall's 39 fixes over 152 m are too few for a banded wind (two bands of "
        "20 fixes): fit no banded wind"
    )


def test_the_default_band_height_a_free_fall_cannot_take_is_dropped_with_a_line(tmp_path):
    # 116 fixes over 460 m (to 1 s before the deploy): the default 500-m bands would be one band
    from argparse import Namespace

    from paratrooper.cli.fit import _bands

    track = band_log(tmp_path, 120)
    window = segment(0.0, 24.0)  # an exit at 0 s and a deploy at 24 s
    default = Namespace(no_bands=False, band_height=None, holdout=0.0)
    assert _bands(default, track, window) == (
        None,
        "no banded wind with the default --band-height 500: must be under the 460 m the fitted free fall spans "
        "(one band is no banded wind), got 500 m",
    )


def test_a_typed_band_height_a_free_fall_cannot_take_is_refused(tmp_path):
    from argparse import Namespace

    from paratrooper.cli.fit import _bands

    track = band_log(tmp_path, 120)
    window = segment(0.0, 24.0)  # an exit at 0 s and a deploy at 24 s
    with pytest.raises(ParameterError, match=r"^band_height: must be under the 460 m"):
        _bands(Namespace(no_bands=False, band_height=500.0, holdout=0.0), track, window)


def test_the_phases_of_a_jump_are_not_a_track_to_fit(tmp_path):
    # measured before: AttributeError: 'JumpPhases' object has no attribute 'has_horizontal'
    from paratrooper.logs.phases import find_phases
    from tests.test_tracks_phases import const, log_of, standard_jump

    pieces = standard_jump([(30.0, const(0.0), const(40.0))], exit_altitude=1500.0, freefall_time=20.0, after=5.0)
    track, _ = log_of(tmp_path, pieces, start_altitude=1500.0)
    phases = find_phases(track)
    with pytest.raises(TypeError, match=r"^track must be a paratrooper Track \(read_track\), got JumpPhases$"):
        fit_freefall(phases, phases.exit.t, phases.deploy.t)


def test_the_band_check_refuses_what_is_not_a_track():
    # measured before: AttributeError: 'str' object has no attribute 'altitude'
    with pytest.raises(TypeError, match=r"^track must be a paratrooper Track \(read_track\), got 'log.csv'$"):
        check_band_height("log.csv", 0.0, 60.0, 100.0)


@pytest.mark.parametrize(
    ("t_start", "t_end", "said"),
    [
        (1e7, 1e7 + 30.0, "t_start: must be before the log's last fix: {span}, got 1e+07 s"),
        (19.8, 40.0, "t_start: must be before the log's last fix: {span}, got 19.8 s"),
        (-100.0, -50.0, "t_end: must be after the log's first fix: {span}, got -50 s"),
    ],
)
def test_a_free_fall_outside_the_log_is_refused_naming_its_time_and_the_logs(tmp_path, t_start, t_end, said):
    # measured before: FitError "the free fall has 0 valid fixes: at least 20 are needed" (1 valid fix at 19.8 s),
    # which is no ValueError and names neither time
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        fit_freefall(read_track(path), t_start, t_end)
    assert str(info.value) == said.format(span="the log's fixes run from t = 0.0 to 19.8 s")


@pytest.mark.parametrize(("name", "value"), [("varying", "no"), ("stderr", 0), ("varying", None)])
def test_the_fits_switches_must_be_true_or_false(tmp_path, name, value):
    # measured before: taken by their truth, "no" fitted a varying drag, 0 left the standard errors out and None
    # fitted no varying drag, each without a word
    path = tmp_path / "log.csv"
    path.write_text(format_flysight(**fixes(100)), encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        fit_freefall(read_track(path), 0.0, 19.0, band_height=None, **{name: value})
    assert str(info.value) == f"{name}: must be True or False, got {value!r}"


@pytest.mark.parametrize(
    ("pieces", "window", "message"),
    [
        # the aircraft's level flight for 30 s before the exit, then the fall: from the flight, it is no free fall
        ("level", (0.0, 40.0), r"^t_start: the fixes up to t = \d+\.\d s do not fall for \d+\.\d s in all"),
        # the fall and the canopy after it
        ("canopy", (30.0, 80.0), r"^t_end: the fixes from t = \d+\.\d s fly under a canopy"),
    ],
)
def test_a_span_of_more_than_a_free_fall_is_refused_before_any_solve(tmp_path, pieces, window, message):
    # measured before: J3 from its climb to its deploy, or from its exit to its end, solved 300 s and failed
    from tests.test_tracks_phases import const, freefall, log_of, opening

    parts = [(30.0, const(0.0), const(50.0)), (20.0, freefall(), const(10.0))]
    if pieces == "canopy":
        parts += [(5.0, opening(float(freefall()(np.array(20.0)))), const(10.0)), (30.0, const(5.0), const(10.0))]
    track, _ = log_of(tmp_path, parts, start_altitude=3000.0)
    with pytest.raises(ParameterError, match=message):
        fit_freefall(track, *window, band_height=None, varying=False)
    assert check_falling(track, 30.0, 50.0) is None  # the free fall alone passes


@pytest.mark.parametrize(
    ("window", "message"),
    [
        (
            (56.0, 84.0),
            r"^t_start: the fixes from t = 56\.0 s move at 11\.\d m/s at most, where a free fall does within",
        ),
        # a swoop's dive at the canopy flight's end is as fast as a fall, 29 s after the span's start
        (
            (56.0, 90.0),
            r"^t_start: the fixes from t = 56\.0 s take 29\.\d s of fixes to move at 25 m/s, where a free fall does",
        ),
    ],
    ids=["canopy flight", "canopy flight and a swoop"],
)
def test_a_span_under_the_canopy_alone_is_refused_before_any_solve(tmp_path, window, message):
    # measured before: J3's canopy flight solved for 10 to 18 s, then was refused at a bound of the motion
    from tests.test_tracks_phases import const, freefall, log_of, opening

    parts = [(30.0, const(0.0), const(50.0)), (20.0, freefall(), const(10.0))]
    parts += [(5.0, opening(float(freefall()(np.array(20.0)))), const(10.0)), (30.0, const(5.0), const(10.0))]
    parts += [(5.0, const(30.0), const(15.0))]
    track, _ = log_of(tmp_path, parts, start_altitude=3000.0)
    with pytest.raises(ParameterError, match=message):
        fit_freefall(track, *window, band_height=None, varying=False)


@pytest.mark.parametrize(("times", "name"), [((math.nan, 10.0), "exit_t"), ((0.0, "x"), "deploy_t")])
def test_a_segment_of_no_times_names_the_time(times, name):
    # measured before: FitError "... nan s of free fall ...", as if the log's free fall were too short
    with pytest.raises(ParameterError) as info:
        segment(*times)
    assert info.value.parameter == name


def test_a_recording_gap_after_an_exit_from_rest_is_no_time_under_a_canopy(tmp_path):
    # measured before: a fall from rest (a balloon's) whose first 6 s were lost to a gap was refused, as "not
    # falling for 6.0 s" and as "taking 6.0 s to move at 25 m/s": the gap's time was counted as the fixes'
    from tests.test_tracks_phases import STEP, const, freefall, profile

    text, _ = profile([(30.0, const(0.0), const(0.0)), (30.0, freefall(), const(0.0))], start_altitude=3000.0)
    lines = text.splitlines(keepends=True)
    rows = [row for i, row in enumerate(lines[2:]) if not 30.0 < i * STEP < 36.0]
    path = tmp_path / "log.csv"
    path.write_text("".join(lines[:2] + rows), encoding="utf-8")
    track = read_track(path)
    assert track.t[np.searchsorted(track.t, 30.0) + 1] == pytest.approx(36.0)  # the gap is there
    assert check_falling(track, 30.0, 59.0) is None


def test_a_window_the_logs_phases_give_that_is_no_free_fall_is_no_bad_input(monkeypatch, capsys):
    # measured before: "paratrooper: error: t_end: ...", exit 2, naming a time nobody typed (the phases' window)
    from pathlib import Path

    from paratrooper.cli.main import main
    from paratrooper.logs import fit as fitting

    def under_a_canopy(track, t_start, t_end):
        raise ParameterError("t_end", "the fixes from t = 40.0 s fly under a canopy")

    monkeypatch.setattr(fitting, "check_falling", under_a_canopy)
    log = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"
    assert main(["fit", str(log), "--no-bands", "--no-varying", "--quiet"]) == 1
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        "paratrooper: nothing fitted: the free fall the log's phases give is none to fit: the fixes from t = 40.0 s "
        "fly under a canopy"
    )


def test_the_least_band_height_stated_is_the_least_taken(tmp_path):
    # measured before: "must be at least 86 m" of a free fall that took 85.8 (600/7 = 85.71 m, rounded to the metre)
    track = band_log(tmp_path, 301)
    assert check_band_height(track, 0.0, 60.0, 85.8, holdout=30.0) is None
    with pytest.raises(ParameterError, match=r"^band_height: must be at least 85.8 m for this free fall"):
        check_band_height(track, 0.0, 60.0, 85.75, holdout=30.0)
