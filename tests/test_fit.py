"""Fitting drag and wind to a logged free fall, checked against the truth of synthetic logs and an independent integrator.

The synthetic logs (``synthetic_tracks.py``) are jumps simulated by the
package with a known drag area and wind, sampled at 5 Hz with GPS-like
white noise; the integrator is scipy's DOP853 with its own equations of
motion and the ICAO density (ambiance's, tests/test_reference.py), given only the numbers the
fit reports.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import SolveError
from paratrooper.logs import fit as fitting
from paratrooper.logs.fit import fit_freefall, segment
from paratrooper.logs.phases import find_phases
from paratrooper.logs.replay import replay_jump
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import synthetic_log

pytestmark = pytest.mark.slow


def integrate(t, start, k, wind_north, wind_east, gravity=9.81):
    """The free fall by DOP853: positions and velocities at `t` from the state `start` at t[0].

    ``start`` is (north, east, altitude, vel_north, vel_east, vel_down); the equations are
    ``dv/dt = −½ρ(h)·k·|u|·u − g`` with ``u`` the velocity relative to the wind.
    """
    from scipy.integrate import solve_ivp

    from tests.reference import icao_density

    def rhs(_, s):
        n, e, h, vn, ve, vu = s
        un, ue = vn - wind_north, ve - wind_east
        speed = math.sqrt(un * un + ue * ue + vu * vu)
        a = 0.5 * icao_density(h) * k * speed
        return [vn, ve, vu, -a * un, -a * ue, -a * vu - gravity]

    n, e, h, vn, ve, vd = start
    sol = solve_ivp(rhs, (t[0], t[-1]), [n, e, h, vn, ve, -vd], t_eval=t, method="DOP853", rtol=1e-11, atol=1e-9)
    north, east, altitude, vel_north, vel_east, vel_up = sol.y
    return {
        "north": north,
        "east": east,
        "altitude": altitude,
        "vel_north": vel_north,
        "vel_east": vel_east,
        "vel_down": -vel_up,
    }


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    s = synthetic_log(seed=3, version=2)
    path = tmp_path_factory.mktemp("fit") / "TRACK.CSV"
    path.write_text(s.text, encoding="utf-8")
    track = read_track(path)
    phases = find_phases(track)
    return s, track, phases


@pytest.fixture(scope="module")
def fitted(synthetic):
    s, track, phases = synthetic
    t0, t1 = segment(phases.exit.t, phases.deploy.t)
    return fit_freefall(track, t0, t1, mass=80.0, holdout=10.0)


def test_estimates_hold_the_truth(synthetic, fitted):
    s = synthetic[0]
    for estimate, truth in (
        (fitted.drag_area_per_mass, s.drag_area_per_mass),
        (fitted.wind_north, s.wind_north),
        (fitted.wind_east, s.wind_east),
    ):
        assert abs(estimate.value - truth) < 3.0 * estimate.stderr


def test_a_fit_in_series_is_the_fit_side_by_side(synthetic, fitted):
    """``workers=1`` solves the same models one after another: the same numbers."""
    s, track, phases = synthetic
    t0, t1 = segment(phases.exit.t, phases.deploy.t)
    serial = fit_freefall(track, t0, t1, mass=80.0, holdout=10.0, workers=1)
    named = {
        "drag": (serial.drag_area_per_mass.value, fitted.drag_area_per_mass.value),
        "drag stderr": (serial.drag_area_per_mass.stderr, fitted.drag_area_per_mass.stderr),
        "wind north": (serial.wind_north.value, fitted.wind_north.value),
        "wind east stderr": (serial.wind_east.stderr, fitted.wind_east.stderr),
        "banded drag": (serial.banded.drag_area_per_mass.value, fitted.banded.drag_area_per_mass.value),
        "banded drag stderr": (serial.banded.drag_area_per_mass.stderr, fitted.banded.drag_area_per_mass.stderr),
        "holdout altitude rms": (serial.holdout.altitude["rms"], fitted.holdout.altitude["rms"]),
    }
    for name, (a, b) in named.items():
        assert a == pytest.approx(b, rel=1e-9), name
    assert_allclose(serial.varying.drag_area_per_mass, fitted.varying.drag_area_per_mass, rtol=1e-9)


def test_drag_area_with_the_mass(fitted):
    assert fitted.drag_area.value == pytest.approx(80.0 * fitted.drag_area_per_mass.value, rel=1e-12)
    assert fitted.drag_area.stderr == pytest.approx(80.0 * fitted.drag_area_per_mass.stderr, rel=1e-12)


def test_residuals_are_the_noise(fitted):
    # the synthetic noise: 3 m of altitude, 0.3 m/s of velocity; RMS over ~270 fixes within 10 %
    assert fitted.rms["altitude"] == pytest.approx(3.0, rel=0.1)
    assert fitted.rms["vertical_speed"] == pytest.approx(0.3, rel=0.1)


def test_independent_integrator_gives_the_reported_residuals(fitted):
    """DOP853 from the reported initial state and estimates reproduces the fitted model and its RMS."""
    m = fitted.measured
    start = [fitted.initial[c].value for c in fitting.CHANNELS]
    run = integrate(m.t, start, fitted.drag_area_per_mass.value, fitted.wind_north.value, fitted.wind_east.value)
    # the fit's collocation (3 nodes per 0.2-s interval) is 1.1 cm and 6e-4 m/s off DOP853 after 54 s (measured;
    # 2e-5 m with 6 nodes), against GPS noise of metres
    assert_allclose(run["altitude"], fitted.fitted.altitude, atol=0.02)
    assert_allclose(run["vel_down"], fitted.fitted.vel_down, atol=1e-3)
    rms_altitude = float(np.sqrt(np.mean((run["altitude"] - m.altitude) ** 2)))
    rms_vertical = float(np.sqrt(np.mean((run["vel_down"] - m.vel_down) ** 2)))
    # two RMS of residuals differ by at most the largest difference of the trajectories (triangle inequality)
    assert rms_altitude == pytest.approx(fitted.rms["altitude"], abs=0.02)
    assert rms_vertical == pytest.approx(fitted.rms["vertical_speed"], abs=1e-3)


def test_the_fit_is_a_least_squares_optimum(fitted):
    """Moving drag or wind half a standard error either way raises the weighted sum of squares (by DOP853)."""
    m = fitted.measured
    start = [fitted.initial[c].value for c in fitting.CHANNELS]
    theta = [fitted.drag_area_per_mass, fitted.wind_north, fitted.wind_east]

    def sse(values) -> float:
        run = integrate(m.t, start, *values)
        return sum(float(np.sum(((run[c] - m.channel(c)) / fitted.sigma[c]) ** 2)) for c in fitting.CHANNELS)

    best = sse([e.value for e in theta])
    for i, e in enumerate(theta):
        for sign in (-1.0, 1.0):
            values = [x.value for x in theta]
            values[i] += sign * 0.5 * e.stderr
            assert sse(values) > best


def test_holdout_prediction_matches_the_integrator(fitted):
    h = fitted.holdout
    assert h is not None
    last = fitted.fitted
    start = [last.channel(c)[-1] for c in fitting.CHANNELS]
    t = np.concatenate([[last.t[-1]], h.predicted.t])
    run = integrate(t, start, fitted.drag_area_per_mass.value, fitted.wind_north.value, fitted.wind_east.value)
    assert_allclose(run["altitude"][1:], h.predicted.altitude, atol=0.01)
    errors = run["altitude"][1:] - h.measured.altitude
    assert h.altitude["rms"] == pytest.approx(float(np.sqrt(np.mean(errors**2))), abs=0.01)
    # the model is right: the prediction misses by the noise (3 m and 0.3 m/s RMS, within 30 % over 50 fixes)
    assert h.altitude["rms"] == pytest.approx(3.0, rel=0.3)
    assert h.vertical_speed["rms"] == pytest.approx(0.3, rel=0.3)


def test_banded_wind_holds_the_uniform_truth(synthetic, fitted):
    s = synthetic[0]
    b = fitted.banded
    assert b is not None
    assert len(b.altitude) >= 4
    for n, e in zip(b.north, b.east, strict=True):
        assert abs(n.value - s.wind_north) < 3.0 * n.stderr
        assert abs(e.value - s.wind_east) < 3.0 * e.stderr


def test_the_banded_winds_band_height_is_the_height_fitted(fitted):
    # the bands are the fitted altitudes split evenly: their centres one band apart, at most the 500 m asked
    b = fitted.banded
    spacing = b.altitude[1] - b.altitude[0]
    assert b.band_height == pytest.approx(spacing, rel=1e-12)
    assert b.band_height < 500.0


def test_the_printed_band_height_is_the_height_fitted(fitted):
    # "--band-height 2800" printed "(2800-m bands" for bands 1410 m apart
    from paratrooper.cli.fit import fit_table

    spacing = fitted.banded.altitude[1] - fitted.banded.altitude[0]
    (line,) = [line for line in fit_table(fitted) if line.startswith("banded wind")]
    assert line.startswith(f"banded wind ({spacing:.0f}-m bands, ")


def test_varying_drag_stays_near_a_constant_truth(synthetic, fitted):
    """With a constant drag, the move penalty keeps the varying drag within a few per cent of it."""
    v = fitted.varying
    assert v is not None
    truth = synthetic[0].drag_area_per_mass
    # measured: within 1.7 % at every fix on this log, 2.6 % on seed 5 (a body-position change moves it by tens of %)
    assert np.max(np.abs(v.drag_area_per_mass / truth - 1.0)) < 0.05


def test_json_is_strict_and_complete(fitted):
    data = json.loads(fitted.to_json(), parse_constant=lambda c: pytest.fail(f"JSON holds {c}"))
    assert set(data["segment"]) == {"t_start", "t_end"}
    assert set(data["drag_area_per_mass"]) == {"value", "stderr"}
    assert set(data["wind"]) == {"north", "east"}
    assert set(data["wind"]["north"]) == {"value", "stderr"}
    assert set(data["rms"]) >= {"altitude", "vertical_speed"}
    assert data["points"] == fitted.points
    assert data["banded_wind"]["altitude"] == list(fitted.banded.altitude)
    assert len(data["varying_drag"]["t"]) == len(data["varying_drag"]["drag_area_per_mass"])
    assert data["holdout"]["altitude_error"]["rms"] == fitted.holdout.altitude["rms"]


def test_fitted_jump_is_a_valid_scenario(synthetic, fitted):
    """The jump as flown (without a canopy fit: the lumped canopy of the log's descent rate)."""
    s, track, phases = synthetic
    jump = replay_jump(fitted, phases, track, None, mass=80.0)
    assert jump.flat["freefall_drag_area"] == pytest.approx(80.0 * fitted.drag_area_per_mass.value)
    assert jump.exit.altitude == pytest.approx(fitted.initial["altitude"].value)
    assert jump.exit.speed == pytest.approx(40.0 - 0.0, abs=0.2)  # the synthetic aircraft flew north at 40 m/s
    # the uniform wind's bands are a wind profile, so the replay flies them; the jump's track is
    # north: the banded wind's x is its north and z its east
    assert fitted.banded.adequate, fitted.banded.reasons
    assert jump.flat["wind_table"].wind_x[1] == pytest.approx(fitted.banded.north[0].value, abs=0.05)
    assert jump.flat["wind_table"].wind_z[1] == pytest.approx(fitted.banded.east[0].value, abs=0.05)


def test_a_fit_that_does_not_converge_raises_and_leaves_nothing(synthetic):
    """Two IPOPT iterations are not enough: a one-line SolveError (the run folders are checked by conftest)."""
    s, track, phases = synthetic
    t0, t1 = segment(phases.exit.t, phases.deploy.t)
    with pytest.raises(SolveError, match="^fit of constant drag and wind: no solution within the iteration limit of 2"):
        fit_freefall(track, t0, t1, max_iter=2)


def test_a_fall_the_model_describes_is_adequate(fitted):
    """The synthetic fall is the model's own: every check passes, and the JSON says so."""
    assert fitted.adequate
    assert fitted.reasons == ()
    assert fitted.meaning == "estimates"
    data = fitted.to_dict(series=False)
    assert data["adequate"] is True
    assert data["reasons"] == []
    # noise as stated: the residuals over the stated accuracies near 1 (the log states 3 m and 0.3 m/s
    # per axis; sAcc is the 3-D accuracy, read as sAcc/√3 per axis)
    assert fitted.checks["altitude_accuracy_ratio"] == pytest.approx(1.0, rel=0.2)
    # no drag change between the halves: within three of its standard errors
    assert abs(fitted.checks["drag_change"]) < 3.0 * fitted.checks["drag_change_stderr"]


def test_holdout_horizontal_miss_matches_the_integrator(fitted):
    """North, east and the distance at the held-out end, against DOP853 from the last fitted state."""
    h = fitted.holdout
    last = fitted.fitted
    start = [last.channel(c)[-1] for c in fitting.CHANNELS]
    t = np.concatenate([[last.t[-1]], h.predicted.t])
    run = integrate(t, start, fitted.drag_area_per_mass.value, fitted.wind_north.value, fitted.wind_east.value)
    north = run["north"][-1] - h.measured.north[-1]
    east = run["east"][-1] - h.measured.east[-1]
    assert h.north["end"] == pytest.approx(north, abs=0.01)
    assert h.east["end"] == pytest.approx(east, abs=0.01)
    assert h.horizontal["end"] == pytest.approx(math.hypot(north, east), abs=0.01)
    # the model is right: the miss after 10 s is the position noise (1.5 m per axis), not tens of metres
    assert h.horizontal["end"] < 3.0 * math.sqrt(2.0) * 1.5


def test_a_free_fall_flown_again_with_another_drag_is_the_integrators(fitted):
    """``predict_freefall`` with 5 % more drag, against DOP853 from the same state in the same wind."""
    k = 1.05 * fitted.drag_area_per_mass.value
    predicted = fitting.predict_freefall(fitted, k)
    start = [fitted.initial[c].value for c in fitting.CHANNELS]
    run = integrate(predicted.t, start, k, fitted.wind_north.value, fitted.wind_east.value)
    # the collocation's error over a minute (as the fit's, above)
    assert_allclose(predicted.altitude, run["altitude"], atol=0.02)
    assert_allclose(predicted.vel_down, run["vel_down"], atol=1e-3)
    reached = fitting.time_to_altitude(predicted, 2000.0)
    i = int(np.nonzero(run["altitude"] <= 2000.0)[0][0])
    assert predicted.t[i - 1] <= reached <= predicted.t[i]
