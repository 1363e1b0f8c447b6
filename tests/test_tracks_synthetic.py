"""Synthetic logs of a jump simulated by the package, read back, phased and fitted.

The truth (``synthetic_tracks.TRUTH``): exit at 4000 m and 40 m/s heading
north, C_D·S/m = 0.55/80 m²/kg, wind 3 m/s toward north and 5 m/s toward
west, deploy at 1200 m with a 3-s fill, a round canopy to the ground at
100 m. Noise: 1.5 m per horizontal axis, 3 m of altitude, 0.3 m/s per
velocity component, white.
"""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper.logs.fit import fit_freefall, segment
from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import simulated, synthetic_log

pytestmark = pytest.mark.slow


def read(tmp_path, s, version):
    folder = tmp_path / f"v{version}"
    folder.mkdir(exist_ok=True)
    path = folder / ("TRACK.CSV" if version == 2 else "LOG.CSV")
    path.write_text(s.text, encoding="utf-8")
    if s.sensor is not None:
        (folder / "SENSOR.CSV").write_text(s.sensor, encoding="utf-8")
    return read_track(path)


@pytest.mark.parametrize("version", [1, 2])
def test_phases_of_a_simulated_jump(tmp_path, version):
    s = synthetic_log(seed=11, version=version)
    track = read(tmp_path, s, version)
    assert track.format == f"flysight{version}"
    p = find_phases(track)
    assert p.exit.t == pytest.approx(s.exit_t, abs=0.5)
    assert p.deploy.t == pytest.approx(s.deploy_t, abs=0.5)
    assert p.opening.t_end == pytest.approx(s.opening_end_t, abs=0.5)
    assert p.landing.t == pytest.approx(s.landing_t, abs=0.5)
    assert p.ground_elevation == pytest.approx(s.ground, abs=1.0)
    assert p.exit.height == pytest.approx(3900.0, abs=3.0)
    # the canopy's descent rate, as a median of the true vertical speeds over the same fixes
    under = (s.truth["t"] >= p.opening.t_end) & (s.truth["t"] <= p.landing.t)
    assert p.canopy_descent_rate == pytest.approx(float(np.median(s.truth["vel_down"][under])), abs=0.1)
    # 5-Hz fixes smooth the opening's peak: measured 6 % under the simulator's
    assert p.opening.peak_drag_g == pytest.approx(s.peak_drag_g, rel=0.1)


def test_imu_of_a_sensor_log_is_on_the_track_clock(tmp_path):
    s = synthetic_log(seed=12, version=2, sensor=True)
    track = read(tmp_path, s, 2)
    assert track.sensor is not None
    np.testing.assert_allclose(track.sensor.imu_t, s.truth["t"], atol=1e-3)
    p = find_phases(track)
    # the IMU samples the truth's specific force at the fixes: its peak is the largest of those samples
    window = (s.truth["t"] >= p.deploy.t - 1.0) & (s.truth["t"] <= p.opening.t_end + 1.0)
    assert p.opening.peak_drag_g_imu == pytest.approx(float(np.max(s.truth["g_load"][window])), rel=1e-4)


def test_recording_that_ends_under_the_canopy(tmp_path):
    s = synthetic_log(seed=13, version=1, end_height=300.0)
    p = find_phases(read(tmp_path, s, 1))
    assert p.deploy.t == pytest.approx(s.deploy_t, abs=0.5)
    assert p.landing is None
    # the log starts in the aircraft: no ground at rest to be seen either
    assert p.ground_elevation is None
    assert p.exit.height is None


SEEDS = range(100, 140)


@pytest.fixture(scope="module")
def fits(tmp_path_factory):
    simulated()
    out = []
    for seed in SEEDS:
        version = 1 + seed % 2
        s = synthetic_log(seed=seed, version=version)
        track = read(tmp_path_factory.mktemp(f"s{seed}"), s, version)
        p = find_phases(track)
        t0, t1 = segment(p.exit.t, p.deploy.t)
        out.append((s, p, fit_freefall(track, t0, t1, band_height=None, varying=False)))
    return out


def test_exits_and_openings_within_half_a_second_over_noise_seeds(fits):
    """The largest errors over these 40 seeds are measured by ``python scripts/validation_tables.py synthetic_phases``."""
    exits = np.array([p.exit.t - s.exit_t for s, p, _ in fits])
    deploys = np.array([p.deploy.t - s.deploy_t for s, p, _ in fits])
    ends = np.array([p.opening.t_end - s.opening_end_t for s, p, _ in fits])
    landings = np.array([p.landing.t - s.landing_t for s, p, _ in fits])
    assert np.max(np.abs(exits)) < 0.5
    assert np.max(np.abs(deploys)) < 0.5
    assert np.max(np.abs(ends)) < 0.5
    assert np.max(np.abs(landings)) < 0.5


@pytest.mark.parametrize(
    ("name", "truth"),
    [("drag_area_per_mass", "drag_area_per_mass"), ("wind_north", "wind_north"), ("wind_east", "wind_east")],
)
def test_two_sigma_intervals_hold_the_truth_about_95_percent_of_the_time(fits, name, truth):
    """Over 40 noise seeds: 38 expected inside; fewer than 34 has a probability of 0.3 % if the errors are right."""
    z = np.array([(getattr(f, name).value - getattr(s, truth)) / getattr(f, name).stderr for s, _, f in fits])
    inside = int(np.sum(np.abs(z) < 2.0))
    assert inside >= 34
    # and the errors are not inflated either: the spread of z is about 1 (measured: the synthetic_fits table)
    assert 0.6 < float(np.std(z)) < 1.4


@pytest.mark.slow
def test_the_stored_truth_is_its_jump_simulated_again():
    # the logs' truth is read from tests/data (ten seconds of solving saved a run): it must be what the package
    # solves today, within the 1 mm (and its 1 mm/s, the forces' 1e-6 of their peak) of simulate's accurate output
    from paratrooper import simulate
    from tests.synthetic_tracks import SERIES, TRUTH, stored_truth

    fresh, stored = simulate(TRUTH), stored_truth()
    assert stored.deploy.t == pytest.approx(fresh.deploy.t, abs=1e-3)
    assert stored.landing.t == pytest.approx(fresh.landing.t, abs=1e-3)
    assert stored.landing.vy == pytest.approx(fresh.landing.vy, abs=1e-3)
    assert stored.opening.fill_time == pytest.approx(fresh.opening.fill_time, abs=1e-3)
    assert stored.opening.peak_drag_g == pytest.approx(fresh.opening.peak_drag_g, rel=1e-6)
    for name in SERIES:
        new = np.asarray(getattr(fresh, name))
        assert getattr(stored, name).shape == new.shape, name
        if name.startswith("F"):
            np.testing.assert_allclose(
                getattr(stored, name), new, rtol=0, atol=1e-6 * np.max(np.abs(new)), err_msg=name
            )
        else:
            np.testing.assert_allclose(getattr(stored, name), new, rtol=0, atol=1e-3, err_msg=name)
