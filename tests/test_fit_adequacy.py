"""When a fit says it does not fit, the one covariance of both fits, and a jumper's drag from several fits (no GEKKO)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.logs import fit as fitting
from paratrooper.logs.covariance import bartlett_sum, sandwich, stderrs
from paratrooper.logs.fit import Estimate, FitResult, Series, adequacy
from paratrooper.logs.jumper import jumper_drag
from paratrooper.planning.uncertainty import Normal, from_table

#: Checks of a belly free fall the model describes (J3 of the shared logs, rounded).
GOOD = {
    "altitude_accuracy_ratio": 1.6,
    "vertical_speed_accuracy_ratio": 5.4,
    "correlation_time": 3.6,
    "wind_speed": 8.7,
    "drag_change": 0.01,
    "drag_change_stderr": 0.006,
    "glide_ratio": 0.03,
}


def test_a_described_free_fall_has_no_reason():
    assert adequacy(GOOD) == ()


@pytest.mark.parametrize(
    ("key", "bad", "words"),
    [
        ("altitude_accuracy_ratio", fitting.MAX_ACCURACY_RATIO * 1.01, "altitude residuals"),
        ("vertical_speed_accuracy_ratio", fitting.MAX_ACCURACY_RATIO * 1.01, "vertical speed residuals"),
        ("correlation_time", fitting.MAX_CORRELATION_TIME + 1.0, "correlated over"),
        ("wind_speed", fitting.MAX_WIND + 0.1, "fitted wind"),
        ("glide_ratio", fitting.MAX_GLIDE_RATIO + 0.01, "lift"),
    ],
)
def test_each_check_beyond_its_threshold_is_a_reason(key, bad, words):
    reasons = adequacy({**GOOD, key: bad})
    assert len(reasons) == 1
    assert words in reasons[0]


@pytest.mark.parametrize("key", ["altitude_accuracy_ratio", "correlation_time", "wind_speed", "glide_ratio"])
def test_a_check_at_its_threshold_passes(key):
    threshold = {
        "altitude_accuracy_ratio": fitting.MAX_ACCURACY_RATIO,
        "correlation_time": fitting.MAX_CORRELATION_TIME,
        "wind_speed": fitting.MAX_WIND,
        "glide_ratio": fitting.MAX_GLIDE_RATIO,
    }[key]
    assert adequacy({**GOOD, key: threshold}) == ()


def test_a_drag_change_counts_in_its_own_standard_errors():
    # 12 % is within three standard errors of 5 %, 3.1 standard errors of 3.87 % is not
    assert adequacy({**GOOD, "drag_change": 0.12, "drag_change_stderr": 0.05}) == ()
    reasons = adequacy({**GOOD, "drag_change": -0.12, "drag_change_stderr": 0.0387})
    assert len(reasons) == 1
    assert "-12.0 ± 3.9 %" in reasons[0]


def test_checks_not_made_are_not_judged():
    assert adequacy(dict.fromkeys(GOOD)) == ()


def test_banded_wind_beyond_the_shear_of_winds_aloft_is_a_diagnostic():
    knots = [1500.0, 2000.0, 2500.0]
    calm = [Estimate(5.0, 0.2), Estimate(7.0, 0.2), Estimate(8.0, 0.2)]
    assert fitting._banded_reasons(knots, calm, calm) == ()
    # 16 m/s over 500 m, far beyond two standard errors: 0.03 1/s
    jumpy = [Estimate(-2.8, 0.2), Estimate(13.6, 0.2), Estimate(8.0, 0.2)]
    (reason,) = fitting._banded_reasons(knots, jumpy, calm)
    assert "shear" in reason


# -- the covariance both fits use ---------------------------------------------------------------------


def test_bartlett_sum_is_statsmodels_newey_west():
    from statsmodels.stats.sandwich_covariance import S_hac_simple

    rng = np.random.default_rng(4)
    x = rng.normal(size=(300, 3)).cumsum(axis=0) * 0.1 + rng.normal(size=(300, 3))
    for lags in (0, 1, 7, 40):
        assert_allclose(bartlett_sum(x, lags), S_hac_simple(x, nlags=lags), rtol=1e-12)


def test_sandwich_holds_the_truth_of_a_regression_with_correlated_noise():
    """A line fitted through AR(1) noise (correlation 0.8 per sample): the 2σ intervals hold the slope ~95 % of 200 times."""
    rng = np.random.default_rng(11)
    t = np.linspace(0.0, 1.0, 400)
    jac = np.column_stack([np.ones_like(t), t])
    inside = 0
    for _ in range(200):
        e = np.empty(t.size)
        e[0] = rng.normal()
        for i in range(1, t.size):
            e[i] = 0.8 * e[i - 1] + 0.6 * rng.normal()
        y = 1.0 + 2.0 * t + e
        theta = np.linalg.lstsq(jac, y, rcond=None)[0]
        r = jac @ theta - y
        covariance, _ = sandwich(jac.T @ jac, r[:, None] * jac)
        err = stderrs(covariance, 2)[1]
        inside += abs(theta[1] - 2.0) < 2.0 * err
    # 190 expected, 186 measured; 178 is four binomial standard deviations below 190 (the white-noise
    # covariance of least squares holds it 88 times of 200 here)
    assert inside >= 178


def test_sandwich_refuses_parameters_the_data_do_not_tell_apart():
    jac = np.column_stack([np.ones(50), np.ones(50)])
    covariance, lags = sandwich(jac.T @ jac, jac)
    assert covariance is None
    assert stderrs(covariance, 2) == [None, None]


# -- a jumper's drag ----------------------------------------------------------------------------------


def result(k: float, adequate: bool = True) -> FitResult:
    """A fit result with a drag and an adequacy, for the statistics over jumps (no GEKKO)."""
    series = Series(*(np.zeros(3) for _ in range(7)))
    return FitResult(
        segment=(0.0, 50.0),
        points=3,
        drag_area_per_mass=Estimate(k, 1e-5),
        mass=None,
        drag_area=None,
        wind_north=Estimate(0.0, 0.1),
        wind_east=Estimate(0.0, 0.1),
        initial={},
        rms={},
        sigma={},
        correlation_lags=0,
        measured=series,
        fitted=series,
        adequate=adequate,
        reasons=() if adequate else ("the fitted wind is 45.0 m/s, more than 40 m/s",),
    )


def test_jumper_drag_is_the_mean_and_spread_of_the_adequate_fits():
    fits = [result(0.00700), result(0.00689), result(0.020, adequate=False), result(0.00654), "no jump: none"]
    jumper = jumper_drag(fits, ["a", "b", "c", "d", "e"], check=False)
    assert jumper.names == ("a", "b", "d")
    # by hand: mean 0.0068100, deviations 1.9e-4, 0.8e-4, -2.7e-4
    assert jumper.mean == pytest.approx(0.00681, rel=1e-12)
    assert jumper.spread == pytest.approx(math.sqrt((1.9e-4**2 + 0.8e-4**2 + 2.7e-4**2) / 2.0), rel=1e-9)
    assert [n for n, _ in jumper.left_aside] == ["c", "e"]
    assert "45.0 m/s" in jumper.left_aside[0][1]


def test_a_jumper_needs_two_adequate_fits():
    with pytest.raises(ParameterError, match="at least 2 adequate fits, got 1") as info:
        jumper_drag([result(0.007), result(0.02, adequate=False)], ["a", "b"], check=False)
    assert info.value.parameter == "fits"


def test_the_spread_is_a_distribution_dispersion_reads():
    jumper = jumper_drag([result(0.0070), result(0.0066)], ["a", "b"], check=False)
    (name, drawn), *_ = from_table(jumper.uncertainty(80.0)).items()
    assert name == "freefall_drag_area"
    assert isinstance(drawn, Normal)
    assert drawn.mean == pytest.approx(80.0 * 0.0068)
    assert drawn.std == pytest.approx(80.0 * math.sqrt(2.0) * 0.0002)


@pytest.mark.parametrize("mass", [-90.0, math.nan, 0.0, True, "90"])
def test_a_jumpers_mass_is_checked_as_a_single_fits_is(mass):
    # measured before: -90 kg gave a negative drag area and spread, nan gave nan, True was 1 kg
    with pytest.raises(ParameterError) as info:
        jumper_drag([result(0.0070), result(0.0066)], ["a", "b"], mass=mass, check=False)
    assert info.value.parameter == "mass"


def test_the_uncertainty_of_a_jumper_is_refused_for_a_negative_mass():
    jumper = jumper_drag([result(0.0070), result(0.0066)], ["a", "b"], check=False)
    with pytest.raises(ParameterError) as info:
        jumper.uncertainty(-90.0)
    assert info.value.parameter == "mass"


def test_a_jumper_without_the_check_is_strict_json_and_says_no_rms(recwarn):
    # measured before: the vertical speed's RMS of no jump was NaN, with numpy's "Mean of empty slice"
    import json

    jumper = jumper_drag([result(0.0070), result(0.0066)], ["a", "b"], check=False)
    data = json.loads(json.dumps(jumper.to_dict(), allow_nan=False))
    assert data["leave_one_out_rms"] == {"freefall_time": None, "vertical_speed": None}
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_a_log_without_stated_accuracy_is_judged_against_the_accuracy_assumed():
    # "the accuracy the logger states (vAcc)" was said of logs with no vAcc column
    (reason,) = adequacy({**GOOD, "altitude_accuracy_ratio": 12.0}, {"vAcc": False, "sAcc": True})
    assert reason.startswith("the altitude residuals are 12.0 times the accuracy assumed (the log has no vAcc), ")
    (reason,) = adequacy({**GOOD, "altitude_accuracy_ratio": 12.0}, {"vAcc": True, "sAcc": True})
    assert reason.startswith("the altitude residuals are 12.0 times the accuracy the logger states (vAcc), ")


def test_a_fit_plot_given_a_3d_axes_points_to_no_jump_plot():
    # measured before: "... (plot_trajectory_3d draws in 3D)", a jump's plot, of a log's fit
    from matplotlib.figure import Figure

    from paratrooper.plotting.tracks import plot_fit_altitude

    with pytest.raises(ParameterError) as refused:
        plot_fit_altitude(result(0.007), ax=Figure().add_subplot(projection="3d"))
    assert str(refused.value) == "ax: must be a 2D Axes (rectilinear), got a '3d' one"
