"""The canopy-flight fit: airspeed, sink rate and wind from the wind circle, against synthetic and real flights."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.errors import ParameterError
from paratrooper.logs.canopy_fit import canopy_segment, compare_winds, fit_canopy_flight
from paratrooper.logs.fit import Estimate, FitError, FitResult, Series
from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import Track, read_track
from paratrooper.physics.glide import GlideCanopy
from tests.synthetic_canopy import RHO0, Flight, density, flysight1, noisy, truth

DATA = Path(__file__).parent / "data"
WINGSUIT = DATA / "skyderby-fs2-excerpt.CSV"
BASE = DATA / "skyderby-loen-jump.CSV"

#: The truth of :class:`Flight`'s defaults: airspeed and sink at sea level, wind toward north and east.
AIRSPEED, SINK, WIND = 12.0, 5.0, (3.0, -4.0)
SEEDS = range(100)


def as_track(data: dict[str, np.ndarray]) -> Track:
    """A Track of synthetic fixes, timed in seconds, without geodetic positions."""
    n = data["t"].size
    nan = np.full(n, np.nan)
    return Track(
        t=data["t"],
        utc=np.full(n, np.datetime64("NaT"), dtype="datetime64[ms]"),
        latitude=nan,
        longitude=nan,
        altitude=data["altitude"],
        vel_north=data["vel_north"],
        vel_east=data["vel_east"],
        vel_down=data["vel_down"],
        h_acc=nan,
        v_acc=nan,
        s_acc=nan,
        satellites=nan,
        reference=None,
        format="csv",
        source="synthetic",
        rows=n,
        positions=(data["east"], data["north"]),
    )


def fit(flight: Flight, seed: int, **noise):
    data = noisy(flight, seed, **noise)
    return fit_canopy_flight(as_track(data), 0.0, float(data["t"][-1]))


def z_scores(correlation_time: float) -> dict[str, np.ndarray]:
    """(estimate − truth)/stderr of every quantity over :data:`SEEDS`."""
    out: dict[str, list[float]] = {"airspeed": [], "sink_rate": [], "glide_ratio": [], "north": [], "east": []}
    for seed in SEEDS:
        c = fit(Flight(), seed, correlation_time=correlation_time)
        assert c.status == "fitted", c.reason
        for name, e, true in (
            ("airspeed", c.airspeed, AIRSPEED),
            ("sink_rate", c.sink_rate, SINK),
            ("glide_ratio", c.glide_ratio, AIRSPEED / SINK),
            ("north", c.wind_north, WIND[0]),
            ("east", c.wind_east, WIND[1]),
        ):
            out[name].append((e.value - true) / e.stderr)
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture(scope="module")
def white():
    return z_scores(0.0)


@pytest.fixture(scope="module")
def correlated():
    return z_scores(1.0)


QUANTITIES = ("airspeed", "sink_rate", "glide_ratio", "north", "east")


@pytest.mark.parametrize("name", QUANTITIES)
def test_white_noise_two_sigma_intervals_hold_the_truth(white, name):
    # 95 of 100 expected; 89 is three binomial standard deviations below
    assert np.sum(np.abs(white[name]) < 2.0) >= 89


@pytest.mark.parametrize("name", QUANTITIES)
def test_white_noise_standard_errors_match_the_spread(white, name):
    # the spread of 100 z-scores is 1 within 0.07 (one standard deviation of a sample's)
    assert 0.8 < float(np.std(white[name])) < 1.2


@pytest.mark.parametrize("name", QUANTITIES)
def test_correlated_noise_two_sigma_intervals_hold_the_truth(correlated, name):
    # noise correlated over 1 s: the prewhitened errors hold 90 to 93 % over 200 seeds
    # (measured; docs/canopy_fit.md); 84 is three binomial standard deviations below 91
    assert np.sum(np.abs(correlated[name]) < 2.0) >= 84


def test_truth_of_the_generator_is_what_it_says():
    # the generator's own check: the noiseless ground speed is wind plus the density-scaled airspeed
    s = truth(Flight())
    f = np.sqrt(RHO0 / np.array([density(h) for h in s["altitude"]]))
    airspeed = np.hypot(s["vel_north"] - WIND[0], s["vel_east"] - WIND[1]) / f
    np.testing.assert_allclose(airspeed, AIRSPEED, rtol=1e-9)
    np.testing.assert_allclose(s["vel_down"] / f, SINK, rtol=1e-9)


def test_airspeed_and_sink_are_rescaled_to_sea_level():
    # from 4000 m the ground-relative circle is 22 % larger than at sea level
    high = Flight(altitude0=4000.0)
    c = fit(high, 7)
    assert abs(c.airspeed.value - AIRSPEED) < 3.0 * c.airspeed.stderr
    assert abs(c.sink_rate.value - SINK) < 3.0 * c.sink_rate.stderr


def test_noiseless_flight_is_recovered_exactly():
    c = fit_canopy_flight(as_track(truth(Flight())), 0.0, Flight().duration)
    # the only error left is the density: the closed-form troposphere against paratrooper's ISA
    np.testing.assert_allclose(
        [c.airspeed.value, c.sink_rate.value, c.wind_north.value, c.wind_east.value],
        [AIRSPEED, SINK, *WIND],
        atol=1e-6,
    )


def test_banded_wind_follows_a_shear():
    # wind toward east from -6 m/s at the top (1200 m) to -2 m/s at the bottom; turns all the way down
    legs = tuple((8.0, 0.0) if i % 2 else (16.0, 22.5) for i in range(12))
    flight = Flight(legs=legs, wind=lambda h: (3.0, -2.0 - 4.0 * (h - 700.0) / 500.0))
    c = fit(flight, 3)
    assert len(c.bands) >= 2
    data = truth(flight)
    for band in c.bands:
        inside = (data["altitude"] >= band.low) & (data["altitude"] <= band.high)
        mean_east = float(np.mean(-2.0 - 4.0 * (data["altitude"][inside] - 700.0) / 500.0))
        assert band.east is not None, band
        assert abs(band.east.value - mean_east) < 3.0 * band.east.stderr + 0.3, (band, mean_east)


def test_straight_flight_is_not_separable():
    c = fit(Flight(legs=((100.0, 0.0),)), 1)
    assert c.status == "not_separable"
    assert c.airspeed is None
    assert c.wind_north is None
    assert c.glide_ratio is None
    assert "cluster of noise" in c.reason


def test_quarter_turn_is_not_separable():
    c = fit(Flight(legs=((40.0, 0.0), (4.0, 22.5), (56.0, 0.0))), 1)
    assert c.status == "not_separable"
    assert "headings cover" in c.reason


def test_not_separable_still_gives_the_sink_rate():
    # white noise: what is checked is that the sink is given, not the coverage above (seed 2's
    # vertical noise alone averages 2.96 of its standard errors low, which fails any 3-sigma check)
    c = fit(Flight(legs=((100.0, 0.0),)), 0, correlation_time=0.0)
    assert abs(c.sink_rate.value - SINK) < 3.0 * c.sink_rate.stderr


def test_not_separable_gives_no_canopy():
    c = fit(Flight(legs=((100.0, 0.0),)), 1)
    with pytest.raises(ParameterError, match="canopy_flight"):
        c.glide_canopy()


def test_fitted_canopy_is_a_glide_canopy():
    c = fit(Flight(), 5)
    canopy = c.glide_canopy()
    assert isinstance(canopy, GlideCanopy)
    assert canopy.airspeed == c.airspeed.value
    # turns of the flight are 22.5 deg/s: the turn rate held for 3 s is read from noisy headings
    assert canopy.max_turn_rate == pytest.approx(22.5, abs=2.0)


def test_too_short_is_a_fit_error():
    data = noisy(Flight(), 0)
    with pytest.raises(FitError, match="too short"):
        fit_canopy_flight(as_track(data), 0.0, 10.0)


def test_no_horizontal_velocities_is_a_fit_error():
    data = noisy(Flight(), 0)
    data["vel_north"] = np.full_like(data["t"], np.nan)
    with pytest.raises(FitError, match="horizontal"):
        fit_canopy_flight(as_track(data), 0.0, 50.0)


def test_segment_backwards_is_a_parameter_error():
    with pytest.raises(ParameterError, match="t_end"):
        fit_canopy_flight(as_track(noisy(Flight(), 0)), 50.0, 10.0)


def test_flysight_log_reads_back_and_fits(tmp_path):
    path = tmp_path / "canopy.CSV"
    path.write_text(flysight1(noisy(Flight(), 11)))
    track = read_track(path)
    c = fit_canopy_flight(track, float(track.t[0]), float(track.t[-1]))
    assert abs(c.airspeed.value - AIRSPEED) < 3.0 * c.airspeed.stderr
    assert abs(c.wind_east.value - WIND[1]) < 3.0 * c.wind_east.stderr


def free_fall(north: float, east: float, low: float = 1300.0) -> FitResult:
    """A free-fall fit result with known winds and altitudes (no GEKKO)."""
    alt = np.linspace(4000.0, low, 10)
    series = Series(*(np.zeros(10) for _ in range(7)))
    series = Series(series.t, series.north, series.east, alt, series.vel_north, series.vel_east, series.vel_down)
    return FitResult(
        segment=(0.0, 50.0),
        points=10,
        drag_area_per_mass=Estimate(0.007, 1e-5),
        mass=None,
        drag_area=None,
        wind_north=Estimate(north, 0.3),
        wind_east=Estimate(east, 0.4),
        initial={},
        rms={},
        sigma={},
        correlation_lags=0,
        measured=series,
        fitted=series,
    )


def test_comparison_is_canopy_minus_free_fall():
    c = fit(Flight(), 5)
    comparison = compare_winds(c, free_fall(5.0, 1.0))
    assert comparison.constant.north.value == pytest.approx(c.wind_north.value - 5.0)
    assert comparison.constant.east.value == pytest.approx(c.wind_east.value - 1.0)
    assert comparison.constant.north.stderr == pytest.approx(math.hypot(c.wind_north.stderr, 0.3))


def test_comparison_reports_the_gap_between_the_heights():
    c = fit(Flight(), 5)
    comparison = compare_winds(c, free_fall(5.0, 1.0, low=1300.0))
    assert comparison.overlap is None
    assert comparison.gap == pytest.approx(1300.0 - c.altitude[1])


def test_comparison_needs_a_separated_wind():
    assert compare_winds(fit(Flight(legs=((100.0, 0.0),)), 1), free_fall(5.0, 1.0)) is None


def test_no_comparison_with_a_free_fall_whose_fit_is_not_adequate():
    # its wind is what the model needed, not the air's: a difference from it is no measurement
    inadequate = dataclasses.replace(free_fall(5.0, 1.0), adequate=False)
    assert compare_winds(fit(Flight(), 5), free_fall(5.0, 1.0)) is not None
    assert compare_winds(fit(Flight(), 5), inadequate) is None


# -- real logs (the shipped excerpts; see tests/data/README.md) --------------------------------------


@pytest.fixture(scope="module")
def wingsuit():
    track = read_track(WINGSUIT)
    return track, fit_canopy_flight(track, *canopy_segment(find_phases(track)))


def test_real_canopy_flight_is_fitted(wingsuit):
    assert wingsuit[1].status == "fitted"


def test_real_sink_rate_is_the_logged_descent_rate(wingsuit):
    # read from the rows: the mean vertical speed of the canopy flight's fixes, each scaled to sea
    # level with the closed-form ISA density, agrees with the fitted sink within the fit's 2 sigma
    track, c = wingsuit
    part = track.between(*c.segment)
    f = np.sqrt(RHO0 / np.array([density(h) for h in part.altitude]))
    logged = float(np.mean(part.vel_down / f))
    assert abs(c.sink_rate.value - logged) < 2.0 * c.sink_rate.stderr


def test_real_airspeed_lies_inside_the_logged_ground_speeds(wingsuit):
    # the wind circle's radius is between the slowest and fastest ground speed less and plus the wind
    track, c = wingsuit
    part = track.between(*c.segment)
    ground = np.hypot(part.vel_north, part.vel_east)
    wind = math.hypot(c.wind_north.value, c.wind_east.value)
    assert np.percentile(ground, 5) - wind < c.airspeed.value < np.percentile(ground, 95) + wind


def test_real_base_jump_canopy_is_fitted():
    track = read_track(BASE)
    c = fit_canopy_flight(track, *canopy_segment(find_phases(track)))
    assert c.status == "fitted"


@pytest.mark.slow
def test_cli_writes_canopy_flight(tmp_path, capsys):
    out = tmp_path / "fit.json"
    status = main(["fit", str(BASE), "--canopy-flight", "--no-varying", "--no-bands", "--json", str(out)])
    printed = capsys.readouterr()
    assert status == 0, printed.err
    data = json.loads(out.read_text())
    canopy = data["canopy_flight"]
    assert set(canopy) >= {"airspeed", "sink_rate", "glide_ratio", "wind", "rms", "points", "segment"}
    assert set(canopy["wind"]["north"]) == {"value", "stderr"}
    # this log's free fall is a tracking jump, which the model does not describe: no wind to compare with
    assert data["adequate"] is False
    assert canopy["free_fall_comparison"] is None
    assert "not compared, the free fall's fit is not adequate" in printed.out
    assert "--canopy glide --airspeed" in canopy["guide_options"]


@pytest.mark.slow
def test_circle_fit_is_the_gekko_estimate_with_free_headings():
    # the module's claim: a GEKKO IMODE 5 estimate with wind and airspeed as FVs and the heading
    # a free MV at every fix has the circle fit's optimum. Built here on its own.
    import shutil

    from gekko import GEKKO

    flight = Flight(legs=((10.0, 0.0), (16.0, 22.5), (10.0, 0.0)))
    data = noisy(flight, 4, correlation_time=0.0)
    # IMODE 5 takes no measurement at its first time point: the circle fit starts at the second fix
    c = fit_canopy_flight(as_track(data), float(data["t"][1]), float(data["t"][-1]), band_height=None)
    assert c.rejected == 0  # the same fixes on both sides
    f = np.sqrt(RHO0 / np.array([density(h) for h in data["altitude"]]))
    wn0, we0 = float(np.mean(data["vel_north"])), float(np.mean(data["vel_east"]))
    m = GEKKO(remote=False)
    try:
        m.time = data["t"]
        wn, we = m.FV(value=wn0), m.FV(value=we0)
        v0 = m.FV(value=float(np.mean(np.hypot(data["vel_north"] - wn0, data["vel_east"] - we0))), lb=0.1)
        for fv in (wn, we, v0):
            fv.STATUS = 1
        psi = m.MV(value=np.arctan2(data["vel_east"] - we0, data["vel_north"] - wn0))
        psi.STATUS = 1
        psi.DCOST = 0.0
        scale = m.Param(value=f)
        vn, ve = m.CV(value=data["vel_north"]), m.CV(value=data["vel_east"])
        for cv in (vn, ve):
            cv.FSTATUS = 1
            cv.STATUS = 0
            cv.WMODEL = 0.0
        m.Equation(vn == wn + v0 * scale * m.cos(psi))
        m.Equation(ve == we + v0 * scale * m.sin(psi))
        m.options.IMODE = 5
        m.options.EV_TYPE = 2
        m.options.RTOL = 1e-10
        m.options.OTOL = 1e-10
        m.solve(disp=False)
        gekko = [wn.NEWVAL, we.NEWVAL, v0.NEWVAL]
    finally:
        shutil.rmtree(m._path, ignore_errors=True)
    # the same optimum: 5e-10 m/s apart (measured), IPOPT's tolerance; the two sides' densities
    # (the closed-form troposphere here, paratrooper's ISA in the fit) agree to 1e-9 relative
    np.testing.assert_allclose(gekko, [c.wind_north.value, c.wind_east.value, c.airspeed.value], atol=1e-6)


@pytest.mark.slow
def test_cli_reports_a_straight_canopy_flight_as_not_separable(tmp_path, capsys):
    from tests.test_tracks_phases import climb_to, const, profile, standard_jump

    path = tmp_path / "straight.csv"
    path.write_text(profile(standard_jump([*climb_to(4000.0), (20.0, const(0.0), const(40.0))]))[0])
    out = tmp_path / "fit.json"
    status = main(["fit", str(path), "--canopy-flight", "--no-varying", "--no-bands", "--json", str(out)])
    printed = capsys.readouterr()
    assert status == 0, printed.err
    canopy = json.loads(out.read_text())["canopy_flight"]
    assert canopy["status"] == "not_separable"
    assert canopy["airspeed"] is None
    assert canopy["wind"]["north"] is None
    assert canopy["sink_rate"]["value"] > 0


@pytest.mark.slow
def test_cli_reports_a_canopy_flight_too_short_to_fit(tmp_path, capsys):
    from tests.test_tracks_phases import climb_to, const, profile, standard_jump

    path = tmp_path / "short.csv"
    pieces = standard_jump([*climb_to(4000.0), (20.0, const(0.0), const(40.0))], canopy_time=10.0, after=0.0)
    path.write_text(profile(pieces)[0])
    out = tmp_path / "fit.json"
    status = main(["fit", str(path), "--canopy-flight", "--no-varying", "--no-bands", "--json", str(out)])
    printed = capsys.readouterr()
    assert status == 0, printed.err
    assert "canopy flight not fitted: the canopy flight is too short to fit" in printed.out
    canopy = json.loads(out.read_text())["canopy_flight"]
    assert canopy["status"] == "not_fitted"


def test_wind_circle_figure_draws_the_fit(wingsuit):
    from paratrooper.plotting.canopy import plot_wind_circle

    track, c = wingsuit
    drawn = plot_wind_circle(c, track)
    assert drawn["kept"].get_offsets().shape[0] == c.points
    assert drawn["set_aside"].get_offsets().shape[0] == c.rejected
    assert drawn["circle"].center == (c.wind_east.value, c.wind_north.value)


def test_wind_circle_of_a_straight_flight_has_no_circle():
    from paratrooper.plotting.canopy import plot_wind_circle

    data = noisy(Flight(legs=((100.0, 0.0),)), 1)
    track = as_track(data)
    drawn = plot_wind_circle(fit_canopy_flight(track, 0.0, 100.0), track)
    assert drawn["circle"] is None


@pytest.mark.parametrize(
    ("option", "value"), [("band_height", 0.0), ("reference_density", -1.0), ("reference_density", math.nan)]
)
def test_bad_option_is_a_parameter_error(option, value):
    with pytest.raises(ParameterError, match=option):
        fit_canopy_flight(as_track(noisy(Flight(), 0)), 0.0, 100.0, **{option: value})


def test_zero_turn_rate_is_a_parameter_error():
    with pytest.raises(ParameterError, match="max_turn_rate"):
        fit(Flight(), 5).glide_canopy(max_turn_rate=0.0)


def test_the_summary_says_its_altitudes_are_the_trim_fixes():
    # measured before: "canopy flight 1447.0 to 1575.4 s, 1095 to 311 m" (J3), read as the altitudes at those
    # times, 1131 and 44 m: they are the trim fixes' highest and lowest, the JSON's altitude
    from paratrooper.logs.canopy_fit import canopy_table
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    fit = fit_canopy_flight(track, *canopy_segment(find_phases(track)))
    assert canopy_table(fit)[0] == (
        f"canopy flight {fit.segment[0]:.1f} to {fit.segment[1]:.1f} s ({fit.points} trim fixes from "
        f"{fit.altitude[1]:.0f} to {fit.altitude[0]:.0f} m, {fit.rejected} set aside as not trim flight)"
    )
    kept = (track.t >= fit.segment[0]) & (track.t <= fit.segment[1])
    assert fit.altitude[1] <= float(np.max(track.altitude[kept]))
    assert fit.altitude[0] >= float(np.min(track.altitude[kept]))
