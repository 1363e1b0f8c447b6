"""Landing dispersion: distributions, reproducibility, statistics, failures, Dask, the command line."""

import csv
import dataclasses
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, ParameterError, SolveError, simulate
from paratrooper.cli.main import main
from paratrooper.planning.dispersion import DispersionResult, make_jump, run_dispersion, samples
from paratrooper.planning.footprint import statistics
from paratrooper.planning.uncertainty import Choice, Normal, Uniform, from_table, parse_vary

from .reference import reference_jump

#: The report's jump with the vector law, to the ground: about 0.15 s a sample at fast fidelity.
BASE = dataclasses.replace(REPORT_JUMP, drag_law="vector", duration=math.inf, name="base")
#: The issue's contract: every landing point within 1 cm of the accurate single-jump answer.
ACCURATE_TOL = 0.01


def fast(jump):
    """`jump` at the fast fidelity, which these dispersions ask for."""
    return dataclasses.replace(jump, numerics=dataclasses.replace(jump.numerics, fidelity="fast"))


WINDY = {"wind_x": Normal(1.0, 2.0), "deploy_time": Uniform(58.0, 62.0)}


# --- distributions ----------------------------------------------------------------------


def test_distributions_draw_what_they_say():
    rng = np.random.default_rng(7)
    n = 40_000
    normal = Normal(2.0, 3.0).sample(rng, n)
    # sampling error of the mean is σ/sqrt(n) = 0.015, of the std σ/sqrt(2n) = 0.011: allow 5 of each
    assert normal.mean() == pytest.approx(2.0, abs=5 * 3.0 / math.sqrt(n))
    assert normal.std() == pytest.approx(3.0, abs=5 * 3.0 / math.sqrt(2 * n))
    cut = Normal(0.0, 1.0, low=-0.5, high=2.0).sample(rng, n)
    assert cut.min() >= -0.5
    assert cut.max() <= 2.0
    assert cut.size == n
    uniform = Uniform(58.0, 62.0).sample(rng, n)
    assert uniform.min() >= 58.0
    assert uniform.max() <= 62.0
    # the std's relative sampling error is sqrt((κ - 1)/(4n)) = 0.0022, κ = 9/5 a uniform's kurtosis: 5 of it
    assert uniform.std() == pytest.approx(4.0 / math.sqrt(12.0), rel=5 * math.sqrt(0.8 / (4 * n)))
    choice = Choice((0.5, 0.56)).sample(rng, n)
    assert set(np.unique(choice)) == {0.5, 0.56}
    assert np.mean(choice == 0.5) == pytest.approx(0.5, abs=5 * 0.5 / math.sqrt(n))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("wind-x", "must be PARAM=DIST:A:B"),
        ("colour=normal:0:1", "not a parameter that can vary"),
        ("wind-x=gauss:0:1", "'gauss' is not one of normal, uniform, choice"),
        ("wind-x=N:0:1", "distribution 'N' is not one of normal"),  # as typed: it was 'n'
        ("wind-x=normal:0", "has 1 numbers"),
        ("wind-x=normal:0:fast", "must be numbers"),
        ("wind-x=normal:0:-1", "std"),
        ("wind-x=uniform:3:1", "low <= high"),
        ("wind-x=uniform:-1e308:1e308", "high - low to be a finite number"),  # numpy's draw would overflow
        ("wind-x=normal:0:1:5:6", "low <= mean <= high"),
        ("wind-x=normal:0:1:8:9", "low <= mean <= high"),
        ("wind-x=choice", "has 0 numbers"),
    ],
)
def test_bad_vary(text, message):
    with pytest.raises(ParameterError, match=message) as info:
        parse_vary(text)
    assert info.value.parameter == "vary"


def test_uncertainty_table_of_a_scenario():
    table = {
        "wind-x": "normal:0:2",
        "deploy_time": {"distribution": "uniform", "low": 58, "high": 62},
        "canopy_cd": {"distribution": "choice", "values": [0.52, 0.56]},
    }
    found = from_table(table)
    assert found == {"wind_x": Normal(0.0, 2.0), "deploy_time": Uniform(58.0, 62.0), "canopy_cd": Choice((0.52, 0.56))}
    with pytest.raises(
        ParameterError, match="^uncertainty.mass: unknown key 'sigma' of Normal; known: high, low, mean, std$"
    ):
        from_table({"mass": {"distribution": "normal", "mean": 80, "sigma": 5}})


def test_invalid_samples_are_recorded_not_kept():
    drawn = list(samples(BASE, {"mass": Normal(20.0, 40.0)}, 50, np.random.default_rng(3)))
    bad = [s for s in drawn if s.jump is None]
    good = [s for s in drawn if s.jump is not None]
    assert bad
    assert good  # else the last check below checks nothing
    assert [s.error for s in bad if "mass" not in s.error] == []
    assert [s.inputs["mass"] for s in bad if s.inputs["mass"] > 0] == []
    assert [(s.jump.jumper.mass, s.inputs["mass"]) for s in good if s.jump.jumper.mass != s.inputs["mass"]] == []


def test_a_negative_wind_speed_drawn_is_an_invalid_sample_not_the_wind_reversed():
    # wind_speed -2.9 from 0° was a wind from 180°, the sample "ok"
    uncertainty = {"wind_speed": Normal(1.0, 3.0), "wind_direction": Choice((0.0,))}
    drawn = list(samples(BASE, uncertainty, 40, np.random.default_rng(3), heading=30.0))
    bad = [s for s in drawn if s.jump is None]
    assert [s.inputs["wind_speed"] for s in bad if s.inputs["wind_speed"] >= 0] == []
    assert [s.inputs["wind_speed"] for s in drawn if s.jump is not None and s.inputs["wind_speed"] < 0] == []
    assert bad  # else the checks above check nothing
    assert {s.error.split(":")[0] for s in bad} == {"wind_speed"}


def test_polar_wind_needs_both_and_a_heading():
    rng = np.random.default_rng(0)
    with pytest.raises(ParameterError, match="go together"):
        list(samples(BASE, {"wind_speed": Normal(5.0, 1.0)}, 2, rng, heading=0.0))
    with pytest.raises(ParameterError, match="heading"):
        list(samples(BASE, {"wind_speed": Normal(5.0, 1.0), "wind_direction": Choice((270.0,))}, 2, rng))
    jump = make_jump(BASE, {"wind_speed": 5.0, "wind_direction": 270.0}, heading=0.0)
    assert jump.flat["wind_x"] == pytest.approx(0.0, abs=1e-12)
    assert jump.flat["wind_z"] == pytest.approx(5.0)


def test_a_deploy_offset_moves_the_jumps_own_pull_altitude():
    pulled = dataclasses.replace(BASE, deploy_time=None, deploy_altitude=1200.0)
    assert make_jump(pulled, {"deploy_offset": -40.0}).flat["deploy_altitude"] == 1160.0
    # with a drawn pull altitude too, the offset moves the drawn one
    assert make_jump(pulled, {"deploy_altitude": 1000.0, "deploy_offset": 25.0}).flat["deploy_altitude"] == 1025.0
    # the report's jump pulls by time: an offset of no pull altitude is refused, naming what is missing
    with pytest.raises(ParameterError, match="^deploy_altitude: is needed to vary deploy_offset, which moves the pull"):
        make_jump(BASE, {"deploy_offset": 10.0})


def test_dispersion_refuses_a_deploy_offset_of_a_jump_pulled_by_time_before_any_work(capsys, tmp_path):
    out = tmp_path / "samples.csv"
    argv = ["dispersion", "--vary", "deploy-offset=uniform:-50:50", "--samples", "3", "--seed", "1", "--csv", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err == "paratrooper: error: --deploy-altitude: is needed to vary deploy_offset, which moves the pull altitude"
    )
    assert not out.exists()


# --- statistics against known distributions ----------------------------------------------


def synthetic(points, **given):
    n = len(points)
    outputs = {k: np.full(n, np.nan) for k in ("landing_t", "landing_speed", "drift", "peak_force")}
    outputs.update({"landing_x": points[:, 0], "landing_z": points[:, 1], "peak_drag_g": np.full(n, np.nan), **given})
    return DispersionResult(BASE, {}, None, {}, np.array(["ok"] * n), outputs, {})


def test_ellipses_and_cep_of_a_known_normal():
    rng = np.random.default_rng(11)
    n = 50_000
    cov = np.array([[900.0, 300.0], [300.0, 400.0]])
    points = rng.multivariate_normal([100.0, -50.0], cov, size=n)
    stats = statistics(synthetic(points))
    land = stats["landing"]
    assert land["mean"]["x"] == pytest.approx(100.0, abs=5 * 30 / math.sqrt(n))
    # 5 sampling errors of each entry, sqrt((Σii·Σjj + Σij²)/n) of a normal's sample covariance
    error = np.abs(np.asarray(land["covariance"]) - cov)
    np.testing.assert_array_less(error, 5 * np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov**2) / n))
    values, vectors = np.linalg.eigh(cov)
    one = land["ellipses"][0]
    # an eigenvalue's relative sampling error is sqrt(2/n), its root's half that; the axis
    # angle's is sqrt(λ1·λ2/n)/(λ1 - λ2) = 0.17°: 5 of each
    assert one["semi_major"] == pytest.approx(math.sqrt(values[1]), rel=5 * math.sqrt(0.5 / n))
    assert one["semi_minor"] == pytest.approx(math.sqrt(values[0]), rel=5 * math.sqrt(0.5 / n))
    spread = math.degrees(math.sqrt(values[0] * values[1] / n) / (values[1] - values[0]))
    assert one["angle"] == pytest.approx(math.degrees(math.atan2(vectors[1, 1], vectors[0, 1])) % 180, abs=5 * spread)
    # the share of points inside each k-sigma ellipse is 1 - exp(-k²/2) for a normal; a share's
    # sampling error is at most 0.5/sqrt(n) = 0.0022: 0.01 is 4.5 of it
    d = points - points.mean(axis=0)
    mahalanobis = np.einsum("ij,jk,ik->i", d, np.linalg.inv(np.cov(points.T)), d)
    for e in land["ellipses"]:
        inside = np.mean(mahalanobis <= e["sigma"] ** 2)
        assert inside == pytest.approx(e["normal_share"], abs=0.01)
    # a circular normal: CEP50 = σ·sqrt(2 ln 2), CEP95 = σ·sqrt(2 ln 20); the p-quantile r of the
    # (Rayleigh) radius has the sampling error sqrt(p(1 - p)/n)/f(r), 0.0033·r at both: 5 of it
    ring = statistics(synthetic(rng.normal(0.0, 10.0, size=(n, 2))))["landing"]
    for p, name in ((0.5, "cep50"), (0.95, "cep95")):
        r = 10.0 * math.sqrt(-2.0 * math.log(1.0 - p))
        density = r / 100.0 * math.exp(-(r**2) / 200.0)
        assert ring[name] == pytest.approx(r, abs=5 * math.sqrt(p * (1 - p) / n) / density), name


def test_target_distances():
    points = np.array([[3.0, 4.0], [0.0, 0.0], [6.0, 8.0]])
    target = statistics(synthetic(points), target=(0.0, 0.0))["target"]
    assert target["mean_point_distance"] == pytest.approx(5.0)
    assert target["distance"]["max"] == pytest.approx(10.0)
    assert target["distance"]["median"] == pytest.approx(5.0)


# --- runs -------------------------------------------------------------------------------


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_same_seed_same_results_whatever_the_workers(tmp_path):
    one = run_dispersion(BASE, WINDY, 6, 42, workers=1, csv_path=tmp_path / "one.csv", fidelity="fast")
    two = run_dispersion(BASE, WINDY, 6, 42, workers=2, csv_path=tmp_path / "two.csv", fidelity="fast")
    assert (tmp_path / "one.csv").read_text() == (tmp_path / "two.csv").read_text()
    np.testing.assert_array_equal(one.outputs["landing_x"], two.outputs["landing_x"])
    other = run_dispersion(BASE, WINDY, 2, 43, workers=2, fidelity="fast")
    assert other.inputs["wind_x"][0] != one.inputs["wind_x"][0]
    rows = read_rows(tmp_path / "one.csv")
    assert [int(r["sample"]) for r in rows] == list(range(6))
    assert {r["status"] for r in rows} == {"ok"}
    # each sample is the single-jump answer for its inputs (the CSV keeps 10 digits)
    jump = make_jump(BASE, {k: float(rows[3][k]) for k in WINDY})
    assert float(rows[3]["landing_x"]) == pytest.approx(simulate(fast(jump)).landing.x, abs=1e-6)
    assert float(rows[3]["landing_x"]) == pytest.approx(simulate(jump).landing.x, abs=ACCURATE_TOL)


def test_a_sample_at_the_ground_before_its_canopy_opens_is_an_impact_not_a_landing():
    # the report's jump pulls at 60 s; from 1000 m it reaches the ground first when the pull is at 200 s
    low = dataclasses.replace(BASE, exit=dataclasses.replace(BASE.exit, altitude=1000.0))
    result = run_dispersion(low, {"deploy_time": Choice((10.0, 200.0))}, 6, 0, workers=1, fidelity="fast")
    late = result.inputs["deploy_time"] == 200.0
    assert late.any()
    assert (~late).any()  # else the checks of the landed samples below check nothing
    assert list(result.status[late]) == ["no canopy"] * int(late.sum())
    assert list(result.status[~late]) == ["ok"] * int((~late).sum())
    # the impact is kept as the free fall's own end, and it is no opening's
    impact = simulate(fast(dataclasses.replace(low, triggers=(("time", 200.0),)))).landing
    assert set(result.outputs["landing_speed"][late]) == {impact.speed}
    assert np.isnan(result.outputs["peak_force"][late]).all()
    stats = result.statistics()
    assert stats["counts"]["no canopy"] == int(late.sum())
    assert stats["counts"]["ok"] == int((~late).sum())
    # the footprint is of the canopy landings only
    assert stats["landing_speed"]["max"] < 10.0
    assert impact.speed > 40.0


def test_a_plan_counts_an_impact_as_outside_the_drop_zone(tmp_path, capsys):
    args = [
        "plan",
        "--quiet",
        "--target-at",
        "45",
        "7",
        "--heading",
        "90",
        "--altitude",
        "4000",
        "--drag-law",
        "vector",
    ]
    # the nominal (the choice's first value) opens; the draws of 400 s reach the ground first
    args += ["--vary", "deploy-time=choice:60:400", "--dz-radius", "5000", "--samples", "8", "--seed", "1"]
    assert main([*args, "--json", str(tmp_path / "p.json")]) == 0
    data = json.loads((tmp_path / "p.json").read_text())
    impacts = data["dispersion"]["counts"]["no canopy"]
    assert impacts >= 1
    assert f"{impacts} samples reached the ground before the canopy opened" in capsys.readouterr().out
    # an impact is a landing outside the drop zone, whatever its point
    assert data["jumpers"][0]["probability"] <= (8 - impacts) / 8


@pytest.mark.slow  # over 3 s on one core
def test_zero_variance_gives_the_single_jump_answer():
    fixed = {"wind_z": Normal(3.0, 0.0), "deploy_time": Choice((60.0,))}
    result = run_dispersion(BASE, fixed, 3, 0, workers=2, fidelity="fast")
    single = simulate(fast(dataclasses.replace(BASE, wind_z=3.0)))
    assert set(result.outputs["landing_x"]) == {single.landing.x}
    assert set(result.outputs["landing_z"]) == {single.landing.z}
    accurate = simulate(dataclasses.replace(BASE, wind_z=3.0)).landing
    assert math.hypot(single.landing.x - accurate.x, single.landing.z - accurate.z) < ACCURATE_TOL
    # and at the fidelity the caller asks for, the accurate answer itself
    exact = run_dispersion(BASE, fixed, 1, 0, workers=1, fidelity="accurate")
    assert exact.outputs["landing_x"][0] == accurate.x
    assert exact.base.numerics.fidelity == "accurate"
    land = result.statistics()["landing"]
    assert land["covariance"] == [[0.0, 0.0], [0.0, 0.0]]
    assert land["cep95"] == 0.0


def test_the_exit_descent_rate_varies_and_each_sample_lands_where_scipy_does():
    # out of a climbing aircraft, or replayed from a log, the exit's fall is as uncertain as its speed
    drawn = dict([parse_vary("exit-descent-rate=choice:-20:40")])
    result = run_dispersion(BASE, drawn, 4, 1, workers=1, fidelity="fast")
    assert set(result.inputs["exit_descent_rate"]) == {-20.0, 40.0}
    for rate, x in zip(result.inputs["exit_descent_rate"], result.outputs["landing_x"], strict=True):
        _, s = reference_jump(dataclasses.replace(BASE, exit_descent_rate=float(rate)))["landing"]
        assert x == pytest.approx(s[0], abs=ACCURATE_TOL)


@pytest.mark.slow
def test_a_linear_wind_uncertainty_gives_the_expected_covariance():
    # The cross-range landing point is odd in a uniform cross wind (mirror symmetry),
    # so for small winds it is linear: z = a·w. The sample variance of z must then be
    # a² times the sample variance of the drawn winds, whatever they were.
    plus = simulate(dataclasses.replace(BASE, wind_z=0.5)).landing.z
    minus = simulate(dataclasses.replace(BASE, wind_z=-0.5)).landing.z
    slope = (plus - minus) / 1.0
    result = run_dispersion(BASE, {"wind_z": Normal(0.0, 0.3)}, 10, 5, workers=2, fidelity="fast")
    drawn = result.inputs["wind_z"]
    cov = np.asarray(result.statistics()["landing"]["covariance"])
    assert cov[1, 1] == pytest.approx(slope**2 * np.var(drawn, ddof=1), rel=1e-3)
    assert abs(cov[0, 1]) < 1e-3 * cov[1, 1]  # no along-track coupling at first order


def test_failed_solves_are_recorded_and_the_run_goes_on(monkeypatch, tmp_path):
    import paratrooper.gekko.simulation as sim

    real = sim.simulate

    def flaky(jump):
        if jump.flat["wind_x"] is not None and jump.flat["wind_x"] > 1.0:
            raise SolveError("pretend APMonitor failed")
        if jump.flat["wind_x"] is not None and jump.flat["wind_x"] < 0.3:
            raise ZeroDivisionError("pretend a bug")
        return real(jump)

    monkeypatch.setattr(sim, "simulate", flaky)
    result = run_dispersion(
        BASE, {"wind_x": Uniform(0.0, 2.0)}, 6, 1, workers=2, csv_path=tmp_path / "s.csv", fidelity="fast"
    )
    failed = result.status == "failed"
    assert failed.any()
    assert (~failed).any()
    wind = result.inputs["wind_x"][failed]
    assert list(wind[(wind <= 1.0) & (wind >= 0.3)]) == []  # only the ones made to fail
    buggy = result.inputs["wind_x"] < 0.3
    assert buggy.any()
    assert {result.errors[i] for i in np.nonzero(buggy)[0]} == {"ZeroDivisionError: pretend a bug"}
    solver = failed & ~buggy
    assert solver.any()  # else the solver's failures are never checked
    assert [result.errors[i] for i in np.nonzero(solver)[0] if "pretend APMonitor failed" not in result.errors[i]] == []
    stats = result.statistics()
    assert stats["counts"]["failed"] == failed.sum()
    assert stats["counts"]["ok"] == (~failed).sum()
    rows = read_rows(tmp_path / "s.csv")
    assert [r["status"] for r in rows] == list(result.status)


def test_any_executor_and_dask():
    distributed = pytest.importorskip("distributed")
    reference = run_dispersion(BASE, WINDY, 4, 1, workers=2, fidelity="fast")
    with ThreadPoolExecutor(2) as pool:
        mine = run_dispersion(BASE, WINDY, 4, 1, executor=pool, fidelity="fast")
    np.testing.assert_array_equal(mine.outputs["landing_x"], reference.outputs["landing_x"])
    # an in-process cluster: no sockets, the same scheduler a user scales out with
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        dask = run_dispersion(BASE, WINDY, 4, 1, executor=client.get_executor(), fidelity="fast")
    np.testing.assert_array_equal(dask.outputs["landing_x"], reference.outputs["landing_x"])


class _BreaksAfter(ThreadPoolExecutor):
    """A pool that runs `works` samples and then fails, as an executor whose cluster has gone does."""

    def __init__(self, works: int) -> None:
        super().__init__(max_workers=1)
        self.left = works

    def submit(self, fn, /, *args, **kwargs):
        from concurrent.futures import BrokenExecutor, Future

        if self.left == 0:
            broken: Future = Future()
            broken.set_exception(BrokenExecutor("the pool's workers are gone"))
            return broken
        self.left -= 1
        return super().submit(fn, *args, **kwargs)


def test_an_executor_that_fails_keeps_the_samples_taken(tmp_path):
    """DispersionIncomplete: the rows taken before the failure, in the CSV and the result; the rest never run."""
    from paratrooper.errors import ExecutorError
    from paratrooper.planning.dispersion import DispersionIncomplete

    whole = tmp_path / "whole.csv"
    run_dispersion(BASE, WINDY, 5, 1, workers=1, fidelity="fast", csv_path=whole)
    with _BreaksAfter(3) as pool, pytest.raises(DispersionIncomplete) as stop:
        run_dispersion(BASE, WINDY, 5, 1, executor=pool, fidelity="fast", csv_path=tmp_path / "part.csv")
    assert isinstance(stop.value, ExecutorError)
    assert stop.value.finished == 3
    assert "BrokenExecutor: the pool's workers are gone" in str(stop.value)
    assert stop.value.result.complete is False
    assert stop.value.result.status.size == 3
    assert (tmp_path / "part.csv").read_text().splitlines() == whole.read_text().splitlines()[:4]


# --- the command line -------------------------------------------------------------------


def test_cli_dispersion(tmp_path, capsys):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--vary", "deploy-time=uniform:58:62"]
    files = ["--csv", str(tmp_path / "s.csv"), "--json", str(tmp_path / "s.json"), "--figure", str(tmp_path / "f.png")]
    assert main([*args, "--samples", "4", "--seed", "3", "--target", "400", "0", *files]) == 0
    out = capsys.readouterr().out
    assert "4 landed" in out
    assert "CEP50" in out
    assert "seed 3" in out
    assert "(fast fidelity)" in out
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["seed"] == 3
    assert data["statistics"]["counts"]["ok"] == 4
    assert data["uncertainty"]["wind_x"] == {
        "distribution": "normal",
        "mean": 0.0,
        "std": 2.0,
        "low": None,
        "high": None,
    }
    assert data["statistics"]["target"]["x"] == 400.0
    assert len(read_rows(tmp_path / "s.csv")) == 4
    assert (tmp_path / "f.png").stat().st_size > 10_000


@pytest.mark.slow
def test_cli_dispersion_fidelity_from_the_options_or_the_scenario(tmp_path, capsys):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--samples", "1", "--seed", "3"]
    assert main([*args, "--quiet", "--fidelity", "accurate", "--csv", str(tmp_path / "a.csv")]) == 0
    assert "(accurate fidelity)" in capsys.readouterr().out
    scenario = tmp_path / "s.toml"
    scenario.write_text('drag_law = "vector"\n[numerics]\nfidelity = "accurate"\n')
    assert (
        main(["dispersion", "--scenario", str(scenario), *args[3:], "--quiet", "--csv", str(tmp_path / "b.csv")]) == 0
    )
    assert "(accurate fidelity)" in capsys.readouterr().out
    a, b = read_rows(tmp_path / "a.csv"), read_rows(tmp_path / "b.csv")
    jump = make_jump(BASE, {"wind_x": float(a[0]["wind_x"])})
    assert float(a[0]["landing_x"]) == pytest.approx(simulate(jump).landing.x, abs=1e-6)
    assert a == b


def test_bad_fidelity_of_a_dispersion():
    with pytest.raises(ParameterError, match="^fidelity: must be one of"):
        run_dispersion(BASE, WINDY, 1, 0, fidelity="exact")


CLI_BAD = [
    (
        ["--vary", "wind-x=normal:0:2"],
        "--vary wind-x=normal:0:2: wind needs the 'vector' law",
        "give --drag-law vector",
    ),
    (["--drag-law", "vector"], "--vary", "at least one"),
    (["--drag-law", "vector", "--vary", "wind-x=normal:0"], "--vary", "has 1 numbers"),
    (["--drag-law", "vector", "--vary", "weight=normal:80:5"], "--vary", "not a parameter"),
    (["--drag-law", "vector", "--vary", "wind-speed=normal:5:1"], "--vary", "go together"),
    (
        ["--drag-law", "vector", "--vary", "wind-speed=normal:5:1", "--vary", "wind-direction=choice:270"],
        "--heading",
        "",
    ),
    (["--vary", "mass=normal:80:5", "--samples", "0"], "--samples", "from 1 to 1000000"),
    (["--vary", "mass=normal:80:5", "--workers", "0"], "--workers", "from 1 to 1024"),
    (["--vary", "mass=normal:80:5", "--seed", "-1"], "--seed", "from 0 to"),
    (["--vary", "mass=normal:80:5", "--samples", "1000000000"], "--samples", "from 1 to 1000000"),
    (["--vary", "mass=normal:-80:5"], "--vary mass=normal:-80:5: its centre -80", ">= 0.1"),
    (["--vary", "mass=normal:80:5", "--figure", "f.gif"], "--figure", ".png"),
]


@pytest.mark.parametrize(("args", "option", "message"), CLI_BAD, ids=[" ".join(a) for a, _, _ in CLI_BAD])
def test_cli_bad_dispersion_input(tmp_path, monkeypatch, capsys, args, option, message):
    monkeypatch.chdir(tmp_path)
    status = main(["dispersion", *args, "--csv", "s.csv", "--json", "s.json"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1, err
    assert err[0].startswith(f"paratrooper: error: {option}"), err
    assert message in err[0], err
    assert list(tmp_path.iterdir()) == []


def test_progress_bar_only_on_a_terminal(monkeypatch):
    from paratrooper.cli.options import progress_bar

    assert progress_bar(10, "sample", quiet=False) is None  # pytest's stderr is not a terminal
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    assert progress_bar(10, "sample", quiet=True) is None
    bar = progress_bar(10, "sample", quiet=False)
    assert bar is not None
    assert bar.total == 10
    bar.close()


def apm_processes(folder):
    """The apm processes running in a GEKKO folder under `folder` (the child's TMPDIR), whoever else runs apm."""
    found = set()
    for pid in os.listdir("/proc"):
        try:
            if pid.isdigit() and open(f"/proc/{pid}/comm").read().strip().startswith("apm"):
                if os.readlink(f"/proc/{pid}/cwd").startswith(str(folder)):
                    found.add(pid)
        except OSError:  # the process ended while we looked
            continue
    return found


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_interrupt_stops_cleanly_and_keeps_the_finished_samples(subprocess_env, tmp_path, gekko_tmp, sig):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--samples", "200", "--seed", "1"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *args, "--csv", "s.csv", "--workers", "2"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's Ctrl-C reaches
    )
    streamed = tmp_path / "s.csv"  # written in place as the samples finish
    deadline = time.monotonic() + 60
    seen = False  # that the check below can see the child's apm at all
    while time.monotonic() < deadline and (not streamed.exists() or len(streamed.read_text().splitlines()) < 3):
        seen = seen or bool(apm_processes(gekko_tmp))
        time.sleep(0.02)
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)  # the whole group, apm included, as Ctrl-C does
    else:
        proc.send_signal(sig)  # only the Python process, as `kill` does
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, err  # 130 for SIGINT, 143 for SIGTERM
    assert "interrupted after" in err
    assert "Traceback" not in err
    rows = read_rows(tmp_path / "s.csv")
    assert 2 <= len(rows) < 200
    assert [int(r["sample"]) for r in rows] == list(range(len(rows)))
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]
    assert seen
    assert not apm_processes(gekko_tmp)
    # and the GEKKO folders: the autouse fixture checks gekko_tmp, which is the child's TMPDIR


def test_histogram_of_a_quantity_without_spread_is_one_bar():
    from paratrooper.plotting import plot_histograms

    rng = np.random.default_rng(3)
    points = rng.normal(0.0, 10.0, size=(50, 2))
    speeds = rng.normal(9.0, 0.3, 50)
    result = synthetic(points, landing_speed=speeds, peak_drag_g=50.0 + rng.normal(0.0, 1e-6, 50))  # solver noise
    drawn = plot_histograms(result)
    counts, edges, _ = drawn["peak_drag_g"]
    assert list(counts) == [50.0]
    assert edges[0] < 50.0 < edges[-1]
    assert "no spread" in drawn["axes"][1].get_title()
    assert len(drawn["landing_speed"][0]) > 1
    assert drawn["axes"][0].get_title() == ""


def test_footprint_figure_draws_the_statistics():
    from matplotlib.patches import Circle, Ellipse

    from paratrooper.plotting import footprint_figure, plot_footprint

    rng = np.random.default_rng(2)
    result = synthetic(rng.multivariate_normal([500.0, 20.0], [[400.0, 0.0], [0.0, 100.0]], size=300))
    drawn = plot_footprint(result, target=(450.0, 0.0))
    ellipses = [p for p in drawn["patches"] if isinstance(p, Ellipse) and not isinstance(p, Circle)]
    circles = [p for p in drawn["patches"] if isinstance(p, Circle)]
    land = drawn["statistics"]["landing"]
    assert len(ellipses) == 3
    assert len(circles) == 2
    # drawn on the (z, x) plane: height along x is the major axis here (var x > var z)
    assert ellipses[0].height == pytest.approx(2 * land["ellipses"][0]["semi_major"])
    assert circles[1].radius == pytest.approx(land["cep95"])
    assert tuple(drawn["scatter"].get_offsets()[0]) == (result.outputs["landing_z"][0], result.outputs["landing_x"][0])
    labels = [m.get_label() for m in drawn["markers"]]
    assert labels == ["exit", "mean point", "target"]
    assert len(footprint_figure(result).axes) == 3


def test_cli_scenario_uncertainty_table(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        'drag_law = "vector"\nwind_x = 1.0\n\n[uncertainty]\nwind_x = "normal:1:0.5"\n'
        'deploy_time = { distribution = "uniform", low = 59, high = 61 }\n'
    )
    json_path = tmp_path / "s.json"
    # --vary overrides the table's wind_x; deploy_time still comes from the table
    args = ["dispersion", "--scenario", str(scenario), "--vary", "wind-x=choice:2", "--samples", "3", "--seed", "4"]
    assert main([*args, "--json", str(json_path), "--quiet"]) == 0
    data = json.loads(json_path.read_text())
    assert data["uncertainty"]["wind_x"] == {"distribution": "choice", "values": [2.0]}
    assert data["uncertainty"]["deploy_time"] == {"distribution": "uniform", "low": 59.0, "high": 61.0}
    assert data["base"]["name"] == "s"
    assert data["statistics"]["counts"]["ok"] == 3
    assert "varying deploy_time, wind_x" in capsys.readouterr().out


def test_samples_in_flight_follow_the_executor():
    from paratrooper.planning.dispersion import _capacity

    with ThreadPoolExecutor(7) as pool:
        assert _capacity(pool, None) == 7
        assert _capacity(pool, 3) == 3

    class FakeClient:
        def nthreads(self):
            return {"tcp://a": 16, "tcp://b": 16}

    class FakeDaskExecutor:
        _client = FakeClient()

    assert _capacity(FakeDaskExecutor(), None) == 32


@pytest.mark.slow
def test_cli_dispersion_over_a_forecast_table(tmp_path, capsys):
    (tmp_path / "winds.csv").write_text("altitude,speed,direction\n0,4,250\n2000,12,276\n6000,20,290\n")
    scenario = tmp_path / "s.toml"
    scenario.write_text('drag_law = "vector"\nwind_table = "winds.csv"\nheading = 30.0\n')
    args = ["dispersion", "--scenario", str(scenario), "--samples", "3", "--seed", "2", "--quiet"]
    args += [
        "--vary",
        "wind-turn=normal:0:15",
        "--vary",
        "wind-scale=uniform:0.8:1.2",
        "--csv",
        str(tmp_path / "s.csv"),
    ]
    assert main(args) == 0
    rows = read_rows(tmp_path / "s.csv")
    assert [r["status"] for r in rows] == ["ok"] * 3
    # each row is the single jump with that scale and veer
    from paratrooper.scenario.file import load_jump

    jump = load_jump(
        scenario, duration=math.inf, wind_scale=float(rows[1]["wind_scale"]), wind_turn=float(rows[1]["wind_turn"])
    )
    assert float(rows[1]["landing_z"]) == pytest.approx(simulate(fast(jump)).landing.z, abs=1e-6)
    assert float(rows[1]["landing_z"]) == pytest.approx(simulate(jump).landing.z, abs=ACCURATE_TOL)


def _table_jump():
    from paratrooper.physics.wind import WindTable

    table = WindTable(altitude=(0.0, 2000.0, 6000.0), wind_x=(3.0, 8.0, 14.0), wind_z=(1.0, 4.0, 6.0))
    return fast(dataclasses.replace(BASE, wind=table))


def test_a_jump_pickles_the_same_before_and_after_its_cached_values_are_made():
    import pickle

    jump = dataclasses.replace(_table_jump(), wind_scale=1.1, wind_turn=5.0)
    before = pickle.dumps(jump)
    jump.flat  # noqa: B018 - made on first use
    jump.wind.at(np.array([10.0]))  # the veered table, and its arrays
    assert pickle.dumps(jump) == before
    assert pickle.loads(before) == jump


def test_a_dispersion_solves_its_nominal_jump_once_for_the_warm_starts(monkeypatch):
    # the warm starts are kept by the nominal jump's pickle: one that changed as the nominal's cached
    # values were made solved the nominal jump cold again for the next sample
    from paratrooper.gekko import simulation
    from paratrooper.planning import dispersion

    calls = []
    real = simulation.warm_starts
    monkeypatch.setattr(dispersion, "_WARM", {})
    monkeypatch.setattr(simulation, "warm_starts", lambda nominal, *a: calls.append(nominal) or real(nominal, *a))
    result = run_dispersion(_table_jump(), {"wind_scale": Normal(1.0, 0.1)}, 3, 1, workers=1)
    assert list(result.status) == ["ok"] * 3
    assert len(calls) == 1


def test_a_dispersion_of_which_no_sample_landed_exits_1_after_its_outputs(tmp_path, capsys):
    # every solve bounded to one iteration fails: the run did its work, and nothing of it landed
    out = tmp_path / "d.json"
    argv = ["dispersion", "--max-iter", "1", "--drag-law", "vector", "--vary", "wind-x=normal:2:1"]
    assert main([*argv, "--samples", "2", "--seed", "1", "--quiet", "--json", str(out)]) == 1
    assert capsys.readouterr().err.strip() == "paratrooper: error: no sample of 2 landed: no footprint"
    assert json.loads(out.read_text())["statistics"]["counts"]["failed"] == 2


def test_a_wind_direction_drawn_beyond_a_turn_either_side_is_an_invalid_sample():
    # -5.7e307° was counted "ok", and inf leaked numpy's warnings of cos and sin
    uncertainty = {"wind_speed": Choice((5.0,)), "wind_direction": Normal(90.0, 1e308)}
    drawn = list(samples(BASE, uncertainty, 12, np.random.default_rng(3), heading=0.0))
    assert [
        s.inputs["wind_direction"] for s in drawn if s.jump is not None and abs(s.inputs["wind_direction"]) > 720
    ] == []
    assert {s.error.split(":")[0] for s in drawn if s.jump is None} == {"wind_direction"}


@pytest.mark.parametrize("target", [(math.nan, 0.0), (1.0, 2.0, 3.0), "x"])
def test_a_footprints_target_is_checked(target):
    # a NaN target was taken (NaN distances), three numbers gave numpy's broadcast error
    result = synthetic(np.zeros((3, 2)))
    with pytest.raises(ParameterError, match="^target: "):
        result.statistics(target)


@pytest.mark.parametrize(
    ("text", "unit"), [("mass=normal:80:-5", "kg"), ("wind-x=normal:1:-2", "m/s"), ("deploy-offset=normal:0:-1", "m")]
)
def test_a_distributions_number_is_said_in_its_parameters_unit(text, unit):
    # measured before: "std must be a finite number >= 0 [-]" for a mass's spread
    from paratrooper.planning.uncertainty import parse_vary

    with pytest.raises(ParameterError, match=rf"std must be a finite number >= 0 \[{unit}\]"):
        parse_vary(text)


def test_a_scenarios_duration_bounds_a_dispersion_as_a_typed_one_does(tmp_path, monkeypatch, capsys):
    # measured before: the scenario's duration = 100 was dropped, and both samples ran to the ground (~222 s)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "d.toml").write_text("duration = 100.0\n")
    runs = {}
    for name, extra in (("scenario", ["--scenario", "d.toml"]), ("typed", ["--duration", "100"])):
        argv = ["dispersion", "--samples", "2", "--seed", "1", "--vary", "mass=normal:80:1", "--quiet", *extra]
        runs[name] = (main([*argv, "--fidelity", "fast"]), capsys.readouterr().out)
    for name in ("scenario", "typed"):
        assert runs[name][0] == 1
        assert "samples 2: 0 landed, 0 invalid inputs, 0 failed solves, 2 not landed" in runs[name][1]


def test_one_sample_of_nothing_varied_repeated_is_that_sample_n_times():
    # what a load's group that varies nothing is given (planning/load.py) in place of n solves of one jump
    from paratrooper.planning.dispersion import repeated

    jump = REPORT_JUMP.with_(duration=math.inf, numerics=dataclasses.replace(REPORT_JUMP.numerics, fidelity="fast"))
    once = run_dispersion(jump, {}, 1, 1, workers=1)
    many = repeated(once, 3)
    assert many.outputs["landing_x"].tolist() == [once.outputs["landing_x"][0]] * 3


def test_a_repeated_dispersion_counts_its_samples_as_requested():
    from paratrooper.planning.dispersion import repeated

    jump = REPORT_JUMP.with_(duration=math.inf, numerics=dataclasses.replace(REPORT_JUMP.numerics, fidelity="fast"))
    many = repeated(run_dispersion(jump, {}, 1, 1, workers=1), 3)
    assert many.status.tolist() == ["ok"] * 3
    assert many.requested == 3


@pytest.mark.parametrize(("csv", "where"), [(False, "in the samples' CSV, --csv FILE"), (True, "in the CSV")])
def test_the_footprints_warnings_point_to_a_csv_only_where_one_is_written(csv, where):
    # measured before: "their impacts are in the CSV" of a run that wrote none
    from paratrooper.cli.dispersion import footprint_table

    counts = {"ok": 1, "invalid": 0, "failed": 0, "not landed": 0, "no canopy": 2, "hard landing": 1}
    text = footprint_table({"samples": 4, "counts": counts}, csv=csv)
    assert f"(not in the footprint; their impacts are {where})" in text
    assert f"(not in the footprint; status 'hard landing' {where})" in text


def test_the_ellipses_axis_is_said_as_every_direction_from_the_track_is(capsys):
    # measured before: "major axis -51.3 deg right of track", where simulate says "at 51.3 deg left of track"
    from paratrooper.cli.main import main

    argv = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:2:1", "--vary", "wind-z=normal:0:2"]
    assert main([*argv, "--samples", "12", "--seed", "1", "--fidelity", "fast", "--quiet"]) == 0
    axes = [line for line in capsys.readouterr().out.splitlines() if "sigma ellipse" in line]
    assert len(axes) == 3
    for line in axes:
        assert re.search(r"major axis (along the track|at \d+\.\d deg (left|right) of track)$", line), line


def test_a_dispersions_base_jump_to_the_ground_reads_back_from_its_json(tmp_path):
    # measured before: "duration": null, which Jump.from_dict refused ("got None"); simulate writes "ground"
    import json

    from paratrooper import Jump, Numerics, run_dispersion
    from paratrooper.planning.footprint import to_json
    from paratrooper.planning.uncertainty import Normal

    jump = Jump(numerics=Numerics(fidelity="fast"), duration=math.inf, deploy_altitude=1000.0)
    result = run_dispersion(jump, {"mass": Normal(80.0, 5.0)}, n=2, rng=1, workers=1)
    to_json(result, tmp_path / "f.json")
    base = json.loads((tmp_path / "f.json").read_text())["base"]
    assert base["duration"] == "ground"
    assert Jump.from_dict(base).duration == math.inf


@pytest.mark.parametrize("kind", ["NORMAL", "Normal", " normal "])
def test_an_uncertainty_tables_distribution_is_read_as_the_string_forms_is(kind):
    # measured before: "NORMAL:80:5" was taken and distribution = "NORMAL" refused
    from paratrooper.planning.uncertainty import Normal, from_table

    assert from_table({"mass": {"distribution": kind, "mean": 80, "std": 5}}) == {"mass": Normal(80.0, 5.0)}


def test_an_uncertainty_tables_unknown_distribution_is_echoed():
    from paratrooper.planning.uncertainty import from_table

    with pytest.raises(ParameterError, match=r"^uncertainty\.mass: .*, got distribution = 'Gauss'$"):
        from_table({"mass": {"distribution": "Gauss", "mean": 80, "std": 5}})
