"""The report fidelity's opening: the report's drag step opens the canopy at once, its peak drag at the deploy."""

import json
import math
import subprocess
import sys

import pytest

from paratrooper import REPORT_JUMP, Numerics, jump_closed_form, simulate


def closed_form_peak(jump, t):
    """The report's drag ``c_open`` at the closed form's velocity at `t` [N]: ``c·√(vx⁴ + vy⁴)``, the component law's."""
    exact = jump_closed_form(jump, [t])
    vx, vy = float(exact["vx"][0]), float(exact["vy"][0])
    return jump.flat["drag_open"] * math.sqrt(vx**4 + vy**4)


def report_jump(deploy_time, **numerics):
    return REPORT_JUMP.with_(
        deploy_time=deploy_time, duration=deploy_time + 10.0, numerics=Numerics(fidelity="report", **numerics)
    )


def test_report_fidelity_peak_is_the_open_drag_at_the_deploy_of_the_report_jump():
    # measured before: Opening(fill_time=0.0, peak_force=0.0, peak_drag_g=0.0, t_peak=0.0, peak_load_g=0.0)
    # for every deploy time; after: 39241.71 N against the closed form's 39241.52 N (5e-6)
    result = simulate(REPORT_JUMP.with_(numerics=Numerics(fidelity="report")))
    peak = closed_form_peak(REPORT_JUMP, 60.0)
    assert result.opening.t_peak == 60.0
    assert result.opening.peak_force == pytest.approx(peak, rel=1e-4)
    weight = REPORT_JUMP.jumper.mass * REPORT_JUMP.gravity
    assert result.opening.peak_drag_g == pytest.approx(peak / weight, rel=1e-4)
    assert result.opening.peak_load_g == pytest.approx(peak / weight, rel=1e-4)  # no added mass: the drag
    assert result.opening.fill_time == 0.0


@pytest.mark.parametrize("deploy_time", [0.5, 10.0, 30.0])
def test_report_fidelity_peak_is_at_each_deploy_time(deploy_time):
    # measured before: peak_force 0 N at t = 0 s for each; after, on 0.05-s elements (the report's
    # first-order discretisation; on its 1-s grid 0.66 %, 4.5 % and 0.05 % off): 0.07 %, 0.23 % and 0.002 %
    jump = report_jump(deploy_time, output_step=0.05)
    result = simulate(jump)
    assert result.opening.t_peak == deploy_time
    assert result.opening.peak_force == pytest.approx(closed_form_peak(jump, deploy_time), rel=5e-3)


def test_report_fidelity_deploy_at_the_exit_is_a_deploy_and_an_opening():
    # measured before: result.deploy None and result.opening None (accurate: a deploy at t = 0 and 25000 N)
    jump = report_jump(0.0)
    result = simulate(jump)
    assert result.deploy is not None
    assert result.deploy.t == 0.0
    assert result.deploy.trigger == "time"
    assert result.deploy.v == pytest.approx(REPORT_JUMP.exit.speed, abs=1e-9)
    assert result.opening is not None
    assert result.opening.t_peak == 0.0
    assert result.opening.peak_force == pytest.approx(closed_form_peak(jump, 0.0), rel=1e-12)


def test_report_fidelity_json_and_summary_give_the_opening(subprocess_env, tmp_path):
    # measured before: "opening: fill time 0.000 s, peak drag 0 N = 0.00 g at t = 0.000 s", the JSON's all zeros
    proc = subprocess.run(
        [sys.executable, "-m", "paratrooper", "simulate", "--fidelity", "report", "--json", "out.json"],
        capture_output=True,
        text=True,
        env=subprocess_env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    line = next(line for line in proc.stdout.splitlines() if line.startswith("opening:"))
    assert line.endswith("at t = 60.000 s")
    opening = json.loads((tmp_path / "out.json").read_text())["opening"]
    assert opening["t_peak"] == 60.0
    assert opening["peak_force"] == pytest.approx(closed_form_peak(REPORT_JUMP, 60.0), rel=1e-4)
