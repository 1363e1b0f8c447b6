"""Hostile inputs, paths and signals: bounded runs, safe outputs, strict JSON, short errors, nothing left behind."""

from __future__ import annotations

import csv
import ctypes
import dataclasses
import errno
import json
import math
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, Jump, Numerics, ParameterError, SolveError, build_model, simulate, solve
from paratrooper.cli.main import build_parser, main, summary_table
from paratrooper.cli.options import JUMP_OPTIONS
from paratrooper.errors import OutputError
from paratrooper.gekko import folders
from paratrooper.gekko.solve import MESSAGE_LENGTH, _message
from paratrooper.io.files import StreamedCSV, check_outputs, json_text, read_text, write_output
from paratrooper.validation import LIMITS, MAX_GRID_POINTS

from .conftest import ROOT


def run(args, env, cwd, timeout=120, **kwargs):
    return subprocess.run(
        [sys.executable, "-m", "paratrooper", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=timeout,
        **kwargs,
    )


def strict_load(text: str):
    """json.loads that refuses Infinity, -Infinity and NaN, as JavaScript's JSON.parse does."""

    def refuse(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def node_parses(path: Path) -> None:
    """Parse `path` with node's JSON.parse when node is installed."""
    node = shutil.which("node") or shutil.which("nodejs")
    if node is None:
        return
    script = "JSON.parse(require('fs').readFileSync(process.argv[1], 'utf8'))"
    proc = subprocess.run([node, "-e", script, str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr


def apm_processes(folder: Path) -> set[str]:
    """The apm processes running in a GEKKO folder under `folder`, whoever else runs apm."""
    found = set()
    for pid in os.listdir("/proc"):
        try:
            if pid.isdigit() and open(f"/proc/{pid}/comm").read().strip().startswith("apm"):
                if os.readlink(f"/proc/{pid}/cwd").startswith(str(folder)):
                    found.add(pid)
        except OSError:
            continue
    return found


def wait_for(condition, timeout=30.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return False


#: A long solve's heartbeat (``heartbeat``), every few seconds on a loaded machine: progress, not the error's line.
HEARTBEAT = re.compile(r"^paratrooper: [\w -]+: still solving, \d+ s elapsed$")


def one_line(stderr: str) -> str:
    lines = [line for line in stderr.strip().splitlines() if not HEARTBEAT.match(line)]
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    return lines[0]


# --- bounded inputs ------------------------------------------------------------------------------

#: Jump options with a range in LIMITS, and a value beyond each end of it.
LIMITED = [o for o in JUMP_OPTIONS if o.replace("-", "_") in LIMITS]


@pytest.mark.parametrize("option", LIMITED)
@pytest.mark.parametrize("side", ["high", "low"])
def test_every_limited_option_names_itself_and_its_range(option, side, capsys):
    limit = LIMITS[option.replace("-", "_")]
    value = limit.high * 10 + 1 if side == "high" else limit.low - 10 * max(1.0, abs(limit.low)) - 1
    # the options a jump needs for the option to apply (a canopy for its cd, wind for a profile)
    extra = {
        "canopy-cd": ["--canopy-diameter", "7"],
        "canopy-diameter": ["--canopy-cd", "0.56"],
        "wind-reference-height": ["--wind-x", "3", "--wind-profile", "log"],
    }.get(option, [])
    assert main(["simulate", f"--{option}", repr(value), *extra, "--drag-law", "vector"]) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith(f"paratrooper: error: --{option}: must be a finite number")
    # the table's high end, or the exit altitude for a deploy altitude (narrower)
    assert f"<= {limit.high:g} [" in line or f"<= {REPORT_JUMP.exit.altitude:g} [" in line


ABSURD = [
    ["--mass", "1e308"],
    ["--mass", "1e-300"],
    ["--gravity", "1e308"],
    ["--drag-open", "1e300"],
    ["--air-density", "1e308", "--freefall-drag-area", "0.5"],
    ["--output-step", "1e-4"],
    ["--aircraft-speed", "1e308"],
    ["--canopy-diameter", "1e308", "--canopy-cd", "0.56"],
    ["--canopy-cd", "1e308", "--canopy-diameter", "7"],
    ["--fill-time", "1e-9", "--canopy-cd", "0.56", "--canopy-diameter", "7"],
]


@pytest.mark.parametrize("args", ABSURD, ids=[" ".join(a) for a in ABSURD])
def test_the_issues_absurd_values_are_refused_before_any_work(args, capsys, gekko_tmp):
    """Each of these hung, ate memory, spun apm for minutes or failed after the solve."""
    assert main(["simulate", *args]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"paratrooper: error: {args[0]}: must be")
    assert not any(gekko_tmp.iterdir())  # no model was built


def test_a_descent_that_would_take_hours_is_refused():
    with pytest.raises(ParameterError, match=r"^drag_open: the descent at 0.0099 m/s would take about 5.05e\+05 s"):
        dataclasses.replace(REPORT_JUMP, mass=0.1, drag_open=1e4, duration=math.inf)
    with pytest.raises(ParameterError, match=r"^output_step: the report's single grid would have 18001 points"):
        dataclasses.replace(REPORT_JUMP, duration=900.0, numerics=Numerics("report", output_step=0.05))
    slow = dict(mass=80.0, drag_open=3000.0, duration=math.inf, numerics=Numerics(output_step=0.05))
    with pytest.raises(ParameterError, match=r"^output_step: the run would output about 1.96e\+05 samples"):
        dataclasses.replace(REPORT_JUMP, **slow)  # 0.511 m/s from 5000 m: 9780 s
    with pytest.raises(ParameterError, match=r"^duration: the report's single grid spans the whole duration"):
        dataclasses.replace(REPORT_JUMP, duration=math.inf, numerics=Numerics("report"))


def test_the_size_command_names_its_options(capsys):
    assert main(["size", "--mass", "1e308"]) == 2
    assert one_line(capsys.readouterr().err).startswith("paratrooper: error: --mass: must be a finite number >= 0.1")
    assert main(["size", "--air-density", "0"]) == 2
    assert "--air-density:" in capsys.readouterr().err
    assert main(["size", "--descent-rate", "-1"]) == 2
    assert "--descent-rate:" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--seed", "-1"], "--seed"),
        (["--samples", "1000000000"], "--samples"),
        (["--target", "nan", "nan"], "--target"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_dispersion_counts_and_seeds_are_bounded(args, option, capsys):
    assert main(["dispersion", "--vary", "mass=normal:80:5", *args]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"paratrooper: error: {option}: must be")


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--seed", "-1"], "--seed"),  # was an internal error after the nominal jump
        (["--seed", str(2**64)], "--seed"),
        (["--samples", "1000000000"], "--samples"),
        (["--samples", "0"], "--samples"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_a_plans_monte_carlo_counts_and_seeds_are_bounded_before_any_work(args, option, capsys):
    argv = ["plan", "--target-at", "51.0", "7.0", "--heading", "90", "--dz-radius", "500", "--vary", "mass=normal:80:5"]
    assert main([*argv, *args]) == 2
    out, err = capsys.readouterr()
    assert one_line(err).startswith(f"paratrooper: error: {option}: must be a whole number from ")
    assert out == ""


def test_negative_numbers_are_values():
    parser = build_parser()
    for text, value in (("-5", -5.0), ("-1e3", -1000.0), ("-inf", -math.inf), ("-2.5E-1", -0.25)):
        assert parser.parse_args(["simulate", "--wind-x", text]).wind_x == value
    assert math.isnan(parser.parse_args(["simulate", "--wind-x", "-nan"]).wind_x)
    assert parser.parse_args(["dispersion", "--target", "-inf", "-5"]).target == [-math.inf, -5.0]


def test_minus_inf_is_refused_by_its_range_not_by_the_parser(capsys):
    assert main(["simulate", "--wind-x", "-inf", "--drag-law", "vector"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --wind-x: must be a finite number >= -150 and <= 150 [m/s], got -inf"
    )


def test_input_files_are_read_with_a_size_cap(tmp_path, capsys):
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * 2000 + "\n")
    with pytest.raises(ParameterError, match="is larger than"):
        read_text(big, "scenario", limit=1000)
    for option in ("--scenario", "--wind-table"):
        assert main(["simulate", option, "/dev/zero", "--drag-law", "vector"]) == 2
        assert one_line(capsys.readouterr().err) == f"paratrooper: error: {option}: '/dev/zero' is larger than 16 MiB"


def test_a_scenario_with_a_byte_order_mark_is_read(tmp_path):
    from paratrooper.scenario.file import load_jump

    path = tmp_path / "bom.toml"
    path.write_bytes("\ufeffmass = 90.0\n".encode())
    assert load_jump(path).jumper.mass == 90.0


# --- bounded solves, short messages --------------------------------------------------------------


def test_a_solve_past_its_time_limit_fails_in_one_short_line(gekko_tmp):
    jump = dataclasses.replace(REPORT_JUMP, numerics=Numerics(max_time=1e-6))
    with pytest.raises(SolveError) as info:
        simulate(jump)
    message = str(info.value)
    assert message.startswith("jump 'report': no solution within the time limit of 1e-06 s (max_time), ")
    # A limit of 1 us leaves no machine time for one iteration; a limit of 0.01 s once let a
    # fast machine solve the first pieces.  The message must name the phase and its span.
    assert re.search(r", in the free fall from t = [0-9.]+ s to [0-9.]+ s$", message)
    assert "\n" not in message
    assert len(message) <= MESSAGE_LENGTH


def test_a_solve_past_its_iteration_limit_says_so(gekko_tmp):
    jump = dataclasses.replace(REPORT_JUMP, numerics=Numerics(max_iter=1))
    with pytest.raises(SolveError, match=r"^jump 'report': no solution within the iteration limit of 1 \(max_iter\), "):
        simulate(jump)


def test_the_cli_prints_a_failed_solve_in_one_line_and_exits_1(capsys):
    assert main(["simulate", "--max-time", "1e-6"]) == 1
    line = one_line(capsys.readouterr().err)
    assert line.startswith("paratrooper: solve failed: jump 'report': no solution within the time limit of 1e-06 s")


#: A short real free fall (tests/data/README.md) for the fit's limits.
LOG = ROOT / "tests" / "data" / "skyderby-loen-jump.CSV"
#: Every subcommand that solves, with the least it needs.
SOLVING = {
    "simulate": ["simulate"],
    "plan": ["plan", "--target-at", "51.0", "7.0", "--heading", "90"],
    "guide": ["guide", "--open-altitude", "300", "--target", "100", "0"],
    "fit": ["fit", str(LOG), "--no-varying", "--no-bands"],
}


@pytest.mark.parametrize("command", sorted(SOLVING))
@pytest.mark.parametrize(
    ("option", "value", "words"),
    [
        ("--max-time", "1e-6", "time limit of 1e-06 s (--max-time)"),
        ("--max-iter", "1", "iteration limit of 1 (--max-iter)"),
    ],
)
def test_every_solving_command_honours_the_users_solve_limits(command, option, value, words, capsys, gekko_tmp):
    assert main([*SOLVING[command], option, value]) == 1
    line = one_line(capsys.readouterr().err)
    assert line.startswith("paratrooper: solve failed: ")
    assert words in line


def test_a_dispersions_samples_honour_the_time_limit(capsys, gekko_tmp):
    # every sample failed: the run did its work, and none landed (status 1)
    assert main(["dispersion", "--samples", "2", "--vary", "mass=normal:80:5", "--max-time", "1e-6"]) == 1
    assert "0 landed, 0 invalid inputs, 2 failed solves" in capsys.readouterr().out


@pytest.mark.parametrize("command", sorted(SOLVING))
@pytest.mark.parametrize(
    ("option", "value"), [("--max-time", "1e308"), ("--max-time", "0"), ("--max-iter", "0"), ("--max-iter", "1000001")]
)
def test_every_solving_command_bounds_its_solve_limits(command, option, value, capsys):
    assert main([*SOLVING[command], option, value]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"paratrooper: error: {option}: must be ")


@pytest.mark.parametrize(
    ("option", "value"),
    [("--mass", "1e308"), ("--gravity", "1e308"), ("--gravity", "1e-300"), ("--band-height", "1e-300")],
)
def test_the_fits_numbers_are_bounded_before_the_log_is_read(option, value, capsys):
    assert main(["fit", str(LOG), option, value]) == 2
    out, err = capsys.readouterr()
    assert one_line(err).startswith(f"paratrooper: error: {option}: must be a finite number >= ")
    assert out == ""


def test_a_model_dump_never_reaches_the_message():
    model = build_model(REPORT_JUMP, np.linspace(0.0, 1.0, 3), phase="freefall")
    model.close()
    dump = "@error: Max Equation Length\n Error with line number: 12\n" + "i0 = " + "+".join(["v1*v2"] * 4000)
    message = _message(model, dump, "", None)
    assert message.startswith(
        "jump 'report': an equation is longer than APMonitor's 15000 characters (too many wind table rows?), "
    )
    assert len(message) <= MESSAGE_LENGTH
    assert "v1*v2" not in message
    unknown = _message(model, "@error: " + "x" * 20000, "", None)
    assert len(unknown) <= MESSAGE_LENGTH
    assert unknown.endswith(", in the free fall from t = 0 s to 1 s")


def test_a_failed_folder_is_kept_only_when_debugging(gekko_tmp, monkeypatch):
    jump = dataclasses.replace(REPORT_JUMP, numerics=Numerics(max_iter=1))
    monkeypatch.setenv("PARATROOPER_DEBUG", "1")
    with build_model(jump, np.linspace(0.0, 5.0, 11), phase="freefall") as model:
        with pytest.raises(SolveError, match="; run folder kept: ") as info:
            solve(model)
    kept = Path(str(info.value).rsplit("run folder kept: ", 1)[1])
    assert kept.parent == gekko_tmp
    assert kept.name.startswith("paratrooper-failed-")
    assert "Solution Not Found" in (kept / "paratrooper-error.txt").read_text()
    assert any(kept.glob("*.apm"))  # the model APMonitor was given
    assert folders.FOLDER.search(kept.name) is None  # so that no later run sweeps it
    shutil.rmtree(kept)
    monkeypatch.setenv("PARATROOPER_DEBUG", "0")
    with build_model(jump, np.linspace(0.0, 5.0, 11), phase="freefall") as model:
        with pytest.raises(SolveError) as info:
            solve(model)
    assert "kept" not in str(info.value)
    assert list(gekko_tmp.iterdir()) == []


def test_a_grid_beyond_the_cap_is_refused_before_it_is_built(gekko_tmp):
    # it was refused in the solve and blamed on output_step, which a caller of build_model has not
    with pytest.raises(
        ParameterError, match=f"^time: has {MAX_GRID_POINTS + 1} grid times, at most {MAX_GRID_POINTS} in one solve"
    ):
        build_model(REPORT_JUMP, np.linspace(0.0, 10.0, MAX_GRID_POINTS + 1), phase="freefall")


def test_a_deploy_at_the_exit_runs_and_matches_the_closed_form():
    from paratrooper import jump_closed_form

    jump = dataclasses.replace(REPORT_JUMP, deploy_time=0.0)
    result = simulate(jump)
    exact = jump_closed_form(jump, result.t)
    # the closed form of the report's open-canopy motion, from the exit state; accurate holds 1 mm and 1 mm/s
    np.testing.assert_allclose(result.y, exact["y"], atol=1e-3)
    np.testing.assert_allclose(result.vx, exact["vx"], atol=1e-3)
    assert result.deploy.t == 0.0
    assert result.deploy.trigger == "time"


@pytest.mark.parametrize("duration", [70.0, math.inf], ids=["to its duration", "to the ground"])
def test_progress_is_reported_and_reaches_the_end(duration):
    # measured before: a jump to the ground ended its progress at 0.99968
    seen: list[float] = []
    simulate(dataclasses.replace(REPORT_JUMP, duration=duration), progress=seen.append)
    assert len(seen) >= 3
    assert [(a, b) for a, b in zip(seen, seen[1:]) if b < a] == []  # never backwards
    assert seen[-1] == 1.0


class _Bar:
    """A stand-in for the tqdm bar: what simulate's command line does with it."""

    def __init__(self):
        self.n, self.closed, self.updates = 0.0, False, []

    def update(self, step):
        self.n += step
        self.updates.append(self.n)

    def close(self):
        self.closed = True


def test_simulate_on_a_terminal_drives_a_progress_bar_to_the_end(monkeypatch, capsys, gekko_tmp):
    import paratrooper.cli.options as options

    bars = []

    def progress_bar(total, unit, quiet=False, what=None, **kwargs):
        bars.append(_Bar())
        assert total == 100.0
        return bars[-1]

    monkeypatch.setattr(options, "progress_bar", progress_bar)
    assert main(["simulate", "--duration", "70"]) == 0
    assert len(bars) == 1
    np.testing.assert_allclose(bars[0].n, 100.0)
    updates = bars[0].updates
    assert [(a, b) for a, b in zip(updates, updates[1:]) if b < a] == []  # never backwards
    assert bars[0].closed


def test_simulate_draws_no_progress_bar_off_a_terminal(monkeypatch, capsys, gekko_tmp):
    from paratrooper.cli.options import ProgressLines, progress_bar

    assert progress_bar(100.0, "%") is None  # pytest's stderr is not a terminal
    assert isinstance(progress_bar(100.0, "%", False, "simulate"), ProgressLines)  # lines, no carriage returns
    assert main(["simulate", "--duration", "70"]) == 0
    assert "\r" not in capsys.readouterr().err


# --- safe outputs --------------------------------------------------------------------------------


def test_two_outputs_to_one_file_are_refused(tmp_path, capsys):
    out = tmp_path / "same.out"
    assert main(["simulate", "--csv", str(out), "--json", str(out)]) == 2
    assert "--json: " in one_line(capsys.readouterr().err)
    assert not out.exists()


def test_an_output_over_an_input_is_refused_by_path_link_and_inode(tmp_path, capsys):
    scenario = tmp_path / "windy.toml"
    scenario.write_text("mass = 90.0\n")
    (tmp_path / "link.toml").symlink_to(scenario)
    os.link(scenario, tmp_path / "hard.toml")
    for output in ("windy.toml", "link.toml", "hard.toml", "./sub/../windy.toml"):
        (tmp_path / "sub").mkdir(exist_ok=True)
        assert main(["simulate", "--scenario", str(scenario), "--csv", str(tmp_path / output)]) == 2
        assert one_line(capsys.readouterr().err).startswith("paratrooper: error: --csv: ")
    assert scenario.read_text() == "mass = 90.0\n"


def test_a_scenarios_own_wind_table_is_an_input_too(tmp_path, capsys):
    (tmp_path / "winds.csv").write_text("altitude,wind_x,wind_z\n0,1,0\n6000,5,0\n")
    (tmp_path / "s.toml").write_text('drag_law = "vector"\nwind_table = "winds.csv"\n')
    status = main(["simulate", "--scenario", str(tmp_path / "s.toml"), "--csv", str(tmp_path / "winds.csv")])
    assert status == 2
    assert f"is the input wind table of {tmp_path / 's.toml'}: give another file" in capsys.readouterr().err


def test_a_typed_wind_table_is_named_by_its_option_as_an_input(tmp_path, capsys):
    # measured before: "'wq.csv' is the input the scenario's wind table", with no scenario
    table = tmp_path / "winds.csv"
    table.write_text("altitude,wind_x,wind_z\n0,1,0\n6000,5,0\n")
    status = main(["simulate", "--drag-law", "vector", "--wind-table", str(table), "--json", str(table)])
    assert status == 2
    err = capsys.readouterr().err
    assert err.startswith("paratrooper: error: --json: ")
    assert err.endswith("winds.csv' is the input --wind-table: give another file\n")


def test_a_gliding_canopys_outputs_never_go_over_an_input(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # short names: a message cuts the middle out of a long one
    scenario = tmp_path / "s.toml"
    scenario.write_text("mass = 85.0\n")
    for option in ("--csv", "--json"):
        assert main(["simulate", "--canopy", "mc6", "--scenario", "s.toml", option, "s.toml"]) == 2
        assert one_line(capsys.readouterr().err) == (
            f"paratrooper: error: {option}: 's.toml' is the input --scenario: give another file"
        )
    assert scenario.read_text() == "mass = 85.0\n"


@pytest.mark.slow
def test_a_gliding_canopy_writes_the_figures_a_round_one_does(tmp_path):
    # it flies through the same runner, so it has the same outputs
    argv = ["simulate", "--canopy", "mc6", "--deploy-altitude", "1000", "--duration", "ground"]
    assert main([*argv, "--figures", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "opening.png",
        "position.png",
        "trajectory.png",
        "velocity.png",
    ]


def test_the_guides_json_never_goes_over_its_wind_table(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    table = tmp_path / "w.csv"
    table.write_text("altitude,wind_x,wind_z\n0,1,0\n6000,3,0\n")
    argv = ["guide", "--open-altitude", "800", "--target", "100", "0", "--wind-table", "w.csv"]
    assert main([*argv, "--json", "w.csv"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --json: 'w.csv' is the input --wind-table: give another file"
    )
    assert table.read_text() == "altitude,wind_x,wind_z\n0,1,0\n6000,3,0\n"


ZONE = '{"type": "Polygon", "coordinates": [[[7.0, 51.0], [7.01, 51.0], [7.01, 51.01], [7.0, 51.01], [7.0, 51.0]]]}'
PLAN = ["plan", "--target-at", "51.0", "7.0", "--heading", "90", "--fidelity", "fast"]


@pytest.mark.parametrize("option", ["--geojson", "--kml", "--json"])
def test_a_plans_outputs_never_go_over_its_drop_zone(option, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # short names: a message cuts the middle out of a long one
    zone = tmp_path / "zone.geojson"
    zone.write_text(ZONE)
    argv = [*PLAN, "--dz-polygon", "zone.geojson", "--vary", "mass=normal:80:5", "--samples", "2"]
    assert main([*argv, option, "zone.geojson"]) == 2
    assert one_line(capsys.readouterr().err) == (
        f"paratrooper: error: {option}: 'zone.geojson' is the input --dz-polygon: give another file"
    )
    assert zone.read_text() == ZONE


def test_a_glides_csv_never_goes_over_its_heading_programme(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    programme = tmp_path / "programme.csv"
    programme.write_text("t,heading\n0,0\n10,20\n")
    assert main(["simulate", "--canopy", "mc6", "--heading-programme", "programme.csv", "--csv", "programme.csv"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --csv: 'programme.csv' is the input --heading-programme: give another file"
    )
    assert programme.read_text() == "t,heading\n0,0\n10,20\n"


@pytest.mark.parametrize(
    ("option", "value", "allowed"),
    [
        ("--jumpers", "1000000000", "a whole number from 1 to 200"),
        ("--jumpers", "0", "a whole number from 1 to 200"),
        ("--exit-interval", "1e308", "a finite number > 0 and <= 10 [s]"),
        ("--exit-interval", "0", "a finite number > 0 and <= 10 [s]"),
    ],
)
def test_a_stick_is_bounded_before_any_work(option, value, allowed, capsys):
    # a billion jumpers ran for minutes; an interval of 1e308 s printed numpy warnings and a NaN latitude
    assert main([*PLAN, option, value]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"paratrooper: error: {option}: must be {allowed}, got ")


def test_a_target_at_a_pole_is_one_clear_error(capsys, gekko_tmp):
    assert main(["plan", "--target-at", "90", "180", "--heading", "90", "--fidelity", "fast"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --target-at latitude: must be a latitude from -89 to 89 [degrees]: "
        "a true track has no meaning at a pole, got 90.0"
    )


def test_destinations_across_the_antimeridian_have_longitudes_from_minus_180_to_180():
    from geographiclib.geodesic import Geodesic

    from paratrooper.io.geo import GeoPoint, destination

    lat, lon = destination(GeoPoint(10.0, 179.999), 1000.0, 90.0)
    expected = Geodesic.WGS84.Direct(10.0, 179.999, 90.0, 1000.0)
    np.testing.assert_allclose(float(lon), expected["lon2"], atol=1e-9)
    np.testing.assert_allclose(float(lat), expected["lat2"], atol=1e-9)


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--csv", "out"],
        ["track", str(LOG), "--json", "out"],
        ["fit", str(LOG), "--json", "out"],
        ["guide", "--open-altitude", "300", "--target", "100", "0", "--json", "out"],
    ],
)
def test_a_figures_folder_cannot_be_another_output(argv, tmp_path, capsys, monkeypatch):
    # the file was written first, then the folder could not be made: an internal error and a stray file
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--figures", "out"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --figures: 'out' is also the output --" + argv[-2].lstrip("-") + ": give another folder"
    )
    assert list(tmp_path.iterdir()) == []


def test_a_figure_in_the_folder_cannot_be_another_output(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    assert main(["simulate", "--csv", "out/trajectory.png", "--figures", "out"]) == 2
    assert one_line(capsys.readouterr().err) == (
        "paratrooper: error: --figures: 'out/trajectory.png' would also be the output --csv: give another file"
    )
    assert list((tmp_path / "out").iterdir()) == []


def test_a_figures_folder_with_a_name_too_long_is_one_clear_error(tmp_path, capsys):
    assert main(["simulate", "--figures", str(tmp_path / ("a" * 300))]) == 2
    assert "File name too long" in one_line(capsys.readouterr().err)


def test_unwritable_outputs_are_found_before_the_solve(tmp_path, capsys, gekko_tmp):
    (tmp_path / "folder").mkdir()
    for path, why in (
        ("/proc/x.csv", "cannot write '/proc/x.csv'"),
        (str(tmp_path / ("a" * 300 + ".csv")), "File name too long"),
        (str(tmp_path / "folder"), "is a folder"),
        (str(tmp_path / "missing" / "o.csv"), "does not exist"),
    ):
        assert main(["simulate", "--csv", path]) == 2
        assert why in one_line(capsys.readouterr().err)
    assert not any(gekko_tmp.iterdir())


def _without_root_override() -> None:
    """In the child, before exec: drop the capabilities by which root writes a read-only folder.

    Root stays root (its Python may live in a folder only root can read), but without
    CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH it obeys the file modes as anyone else does.
    """
    libc = ctypes.CDLL(None, use_errno=True)
    for capability in (1, 2):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH (linux/capability.h)
        if libc.prctl(24, capability, 0, 0, 0) != 0:  # PR_CAPBSET_DROP: gone from the exec'd program
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def test_a_read_only_folder_is_refused():
    # in a child process without root's override when the suite runs as root (as CI does):
    # otherwise the folder's mode refuses nothing, and the test could run nowhere CI runs
    base = Path(tempfile.mkdtemp())
    try:
        folder = base / "ro"
        folder.mkdir()
        folder.chmod(0o555)
        done = subprocess.run(
            [sys.executable, "-m", "paratrooper", "simulate", "--csv", str(folder / "o.csv")],
            capture_output=True,
            text=True,
            cwd=base,
            timeout=120,
            preexec_fn=_without_root_override if os.geteuid() == 0 else None,
        )
        assert done.returncode == 2, done.stderr
        assert "Permission denied" in one_line(done.stderr)
        assert os.listdir(folder) == []
    finally:
        folder.chmod(0o755)
        shutil.rmtree(base)


def test_a_symlink_is_written_through_and_kept(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old\n")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    target_of_dangling = tmp_path / "new.json"
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(target_of_dangling)
    for path in (link, dangling):
        write_output(path, lambda f: f.write("{}\n"))
        assert path.is_symlink()
    assert target.read_text() == "{}\n"
    assert target_of_dangling.read_text() == "{}\n"


def test_devices_and_fifos_are_written_directly(tmp_path):
    write_output("/dev/null", lambda f: f.write("x" * 100))
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()))
    reader.start()
    write_output(fifo, lambda f: f.write("through the pipe\n"))
    reader.join(timeout=10)
    assert got == ["through the pipe\n"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    targets = check_outputs({"--csv": "/dev/null", "--json": "/dev/null"})  # a device may take several outputs
    assert [name for name, t in targets.items() if not t.stream] == []


def test_a_fifo_without_a_reader_is_refused_after_a_bounded_wait(tmp_path, monkeypatch):
    # measured before: the open blocked, after the run's work, until the run was killed (timeout: 124)
    import paratrooper.io.files as files

    monkeypatch.setattr(files, "FIFO_WAIT", 0.2)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match=r"cannot write '.*pipe': the FIFO has no reader \(waited 0.2 s\)$"):
        write_output(fifo, lambda f: f.write("nobody reads\n"))


def test_a_dispersions_csv_on_a_fifo_without_a_reader_is_refused_after_a_bounded_wait(tmp_path, monkeypatch):
    # measured before: the streamed CSV's open blocked for ever, before the first sample, from the command line and
    # from run_dispersion
    import paratrooper.io.files as files
    from paratrooper import Jump, Numerics, run_dispersion
    from paratrooper.planning.uncertainty import Normal

    monkeypatch.setattr(files, "FIFO_WAIT", 0.2)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    jump = Jump(numerics=Numerics(fidelity="fast"))
    with pytest.raises(
        OutputError, match=r"^csv_path: cannot write '.*pipe': the FIFO has no reader \(waited 0.2 s\)$"
    ):
        run_dispersion(jump, {"mass": Normal(80.0, 5.0)}, n=2, rng=1, csv_path=fifo)


def test_one_fifo_named_by_two_outputs_is_refused_before_any_work(tmp_path, monkeypatch):
    # measured before: "wrote ff1", then after 10 s "--geojson: cannot write 'ff1': the FIFO has no reader", the
    # first output left behind; a device may still take several outputs
    monkeypatch.chdir(tmp_path)
    os.mkfifo("ff1")
    with pytest.raises(ParameterError, match=r"^--geojson: 'ff1' is also the output --json: give another file$"):
        check_outputs({"--json": "ff1", "--geojson": "ff1"})
    assert set(check_outputs({"--json": "/dev/null", "--geojson": "/dev/null"})) == {"--json", "--geojson"}


def test_a_write_refused_by_the_system_names_the_file_as_typed(tmp_path, monkeypatch):
    # measured before: "--json: cannot write '/work/.../out/ul.json': File too large", the path resolved
    from paratrooper.io.files import check_outputs, write_error

    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    target = check_outputs({"--json": "out/ul.json"})["--json"]
    assert str(write_error(target, OSError(errno.EFBIG, "File too large"))) == (
        "--json: cannot write 'out/ul.json': File too large"
    )


def test_a_device_that_cannot_be_opened_is_refused_before_any_work(monkeypatch):
    # measured before: /dev/tty without a terminal refused only after the work, exit 1 (ENXIO on its open)
    import paratrooper.io.files as files

    real_open = os.open

    def no_device(path, flags, *args):
        if str(path) == "/dev/null" and flags & os.O_WRONLY:
            raise OSError(errno.ENXIO, "No such device or address")
        return real_open(path, flags, *args)

    monkeypatch.setattr(files.os, "open", no_device)
    with pytest.raises(ParameterError, match=r"^--json: cannot write '/dev/null': No such device or address$"):
        check_outputs({"--json": "/dev/null"})


@pytest.mark.slow
def test_the_standard_output_takes_one_output(subprocess_env, tmp_path):
    proc = run(["simulate", "--fidelity", "report", "--csv", "-"], subprocess_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == "t,x,y,z,vx,vy,vz,v,Fx,Fy,Fz"
    assert "jump 'report' (report fidelity)" in proc.stderr  # the summary moves out of the way
    proc = run(["simulate", "--csv", "-", "--json", "-"], subprocess_env, tmp_path)
    assert proc.returncode == 2
    assert "only one output can be the standard output" in proc.stderr


@pytest.mark.slow
def test_dev_stdout_is_the_standard_output_whatever_it_is(subprocess_env, tmp_path):
    # a pipe: realpath would give /proc/<pid>/fd/pipe:[...], which cannot be opened by that name
    proc = run(["simulate", "--fidelity", "report", "--csv", "/dev/stdout"], subprocess_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("t,x,y,z,vx,vy,vz,v,Fx,Fy,Fz\n")
    assert "jump 'report'" in proc.stderr
    # a file the shell opened: appended to, never renamed over (the shell's descriptor would lose it)
    with open(tmp_path / "out.txt", "w") as out:
        out.write("before\n")
        out.flush()
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", "--fidelity", "report", "--json", f"/dev/fd/{out.fileno()}"],
            stdout=subprocess.DEVNULL,
            pass_fds=(out.fileno(),),
            env=subprocess_env,
            cwd=tmp_path,
            timeout=120,
        )
    assert proc.returncode == 0
    text = (tmp_path / "out.txt").read_text()
    assert text.startswith("before\n{")
    assert strict_load(text.removeprefix("before\n"))["final"]["t"] == 90.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        # the report is printed there too: the JSON was written over it, the report's last line over the JSON
        (
            ["guide", "--canopy", "mc6", "--open-altitude", "300", "--target", "10", "10", "--json", "/dev/stdout"],
            "paratrooper: error: --json: cannot be the standard output ('/dev/stdout'), where the report goes: "
            "give a file",
        ),
        # the progress and the messages go there: the JSON began with a progress line
        (
            ["dispersion", "--vary", "wind-x=normal:2:1", "--drag-law", "vector", "--json", "/dev/stderr"],
            "paratrooper: error: --json: cannot be the standard error ('/dev/stderr'), where the progress and "
            "messages go: give a file",
        ),
    ],
    ids=["guide stdout", "dispersion stderr"],
)
def test_an_output_onto_the_reports_own_stream_is_refused_before_any_work(subprocess_env, tmp_path, args, message):
    with open(tmp_path / "out.txt", "w") as out, open(tmp_path / "err.txt", "w") as err:
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", *args], stdout=out, stderr=err, env=subprocess_env, cwd=tmp_path
        )
    assert proc.returncode == 2
    assert (tmp_path / "err.txt").read_text() == message + "\n"
    assert (tmp_path / "out.txt").read_text() == ""


def test_dev_null_takes_an_output_whatever_the_streams_are(subprocess_env, tmp_path):
    # the report's streams sent to /dev/null too are no reason to refuse it
    with open(os.devnull, "w") as null:
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", "size", "--descent-rate", "5", "--json", os.devnull],
            stdout=null, stderr=null, env=subprocess_env, cwd=tmp_path,
        )  # fmt: skip
    assert proc.returncode == 0


@pytest.mark.parametrize("round_", range(20))  # a race: one round in three lost it when the probe touched the file
def test_concurrent_writers_never_share_a_temporary_file(tmp_path, round_):
    path = tmp_path / "shared.csv"
    contents = [f"{i}\n" * 20000 for i in range(6)]
    errors = []

    def write(text):
        try:
            write_output(path, lambda f: f.write(text))
        except Exception as exc:  # pragma: no cover - the failure this test is about
            errors.append(exc)

    threads = [threading.Thread(target=write, args=(c,)) for c in contents]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert path.read_text() in contents  # one writer's whole file, never a mix, never removed by another's check
    assert [p.name for p in tmp_path.iterdir()] == ["shared.csv"]


def test_a_second_run_cannot_stream_into_a_csv_being_written(tmp_path):
    path = tmp_path / "samples.csv"
    path.write_text("someone's old file\n")
    target = check_outputs({"--csv": path})["--csv"]
    first = StreamedCSV(target)
    first.write("a,b\n")
    with pytest.raises(ParameterError, match="is being written by another run"):
        StreamedCSV(target)
    first.close()
    assert path.read_text() == "a,b\n"


@pytest.mark.parametrize("existed", [True, False])
def test_a_dispersion_that_fails_before_its_first_row_leaves_the_csv_as_it_was(existed, tmp_path, capsys, monkeypatch):
    import paratrooper.planning.dispersion as dispersion

    path = tmp_path / "samples.csv"
    if existed:
        path.write_text("someone's old file\n")

    def fails(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(dispersion, "run_dispersion", fails)
    assert main(["dispersion", "--vary", "mass=normal:80:5", "--csv", str(path)]) == 1
    assert one_line(capsys.readouterr().err) == "paratrooper: error: out of memory"
    if existed:
        assert path.read_text() == "someone's old file\n"
    else:
        assert not path.exists()


def test_a_streamed_csv_that_gets_no_row_is_emptied_on_close(tmp_path):
    path = tmp_path / "samples.csv"
    path.write_text("someone's old file\n")
    StreamedCSV(check_outputs({"--csv": path})["--csv"]).close()
    assert path.read_text() == ""


def test_an_atomic_write_that_fails_leaves_the_old_file(tmp_path):
    path = tmp_path / "o.json"
    path.write_text("old\n")
    os.chmod(path, 0o640)

    def fail(f):
        f.write("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="^disk full$"):
        write_output(path, fail)
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["o.json"]
    write_output(path, lambda f: f.write("new\n"))
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o640  # the file keeps its permissions


# --- strict JSON ---------------------------------------------------------------------------------


def test_json_text_writes_no_infinity_or_nan():
    data = {"a": math.inf, "b": [-math.inf, math.nan, 1.5], "c": np.float64("nan"), "d": np.array([1.0, np.inf])}
    assert strict_load(json_text(data)) == {"a": None, "b": [None, None, 1.5], "c": None, "d": [1.0, None]}


def test_every_json_the_cli_writes_is_strict(tmp_path, capsys):
    paths = {name: tmp_path / f"{name}.json" for name in ("simulate", "size", "dispersion")}
    assert main(["simulate", "--duration", "ground", "--fidelity", "fast", "--json", str(paths["simulate"])]) == 0
    assert main(["size", "--json", str(paths["size"])]) == 0
    dispersion = ["dispersion", "--vary", "mass=normal:80:5", "--samples", "2", "--seed", "1", "--quiet"]
    assert main([*dispersion, "--json", str(paths["dispersion"])]) == 0
    for path in paths.values():
        strict_load(path.read_text())
        node_parses(path)
    assert strict_load(paths["simulate"].read_text())["parameters"]["duration"] == "ground"  # math.inf, worded
    assert strict_load(paths["dispersion"].read_text())["complete"] is True


#: The other commands that write JSON, each with the least it needs.
JSON_COMMANDS = {
    "track": ["track", str(LOG)],
    "plan": ["plan", "--target-at", "51.0", "7.0", "--heading", "90", "--fidelity", "fast"],
    "guide": ["guide", "--open-altitude", "300", "--target", "100", "0"],
    "glide": ["simulate", "--canopy", "mc6", "--fidelity", "fast"],
}


@pytest.mark.parametrize(
    "command",
    # the guidance's JSON is read strictly by the map tests of its own too
    [pytest.param(c, marks=pytest.mark.slow) if c == "guide" else c for c in sorted(JSON_COMMANDS)],
)
def test_the_other_commands_json_is_strict(command, tmp_path, capsys, gekko_tmp):
    path = tmp_path / "o.json"
    assert main([*JSON_COMMANDS[command], "--json", str(path)]) == 0
    strict_load(path.read_text())
    node_parses(path)


def test_the_footprint_json_of_nothing_landed_is_strict(tmp_path):
    from paratrooper.planning.dispersion import OUTPUTS, DispersionResult
    from paratrooper.planning.footprint import to_json
    from paratrooper.planning.uncertainty import Normal

    result = DispersionResult(
        base=REPORT_JUMP,
        uncertainty={"mass": Normal(80.0, 5.0)},
        seed=1,
        inputs={"mass": np.array([80.0, 81.0])},
        status=np.array(["failed", "not landed"]),
        outputs={k: np.full(2, np.nan) for k in OUTPUTS},
        errors={0: "x", 1: "y"},
        requested=5,
    )
    path = tmp_path / "f.json"
    to_json(result, path, target=(0.0, 0.0))
    data = strict_load(path.read_text())
    assert data["complete"] is False
    assert data["samples_requested"] == 5
    node_parses(path)


# --- smaller things ------------------------------------------------------------------------------


def test_summary_columns_never_run_together():
    result = simulate(dataclasses.replace(REPORT_JUMP, numerics=Numerics("report")))
    huge = dataclasses.replace(result, x=result.x * 1e9, y=result.y * 1e9, t=result.t * 1e9)
    for text in (summary_table(result), summary_table(huge)):
        header, *rows = text.splitlines()[1:4]
        assert len(rows) == 2, text  # else the loop below checks nothing
        columns = re.split(r"\s{2,}", header.strip())
        for line in rows:
            cells = re.split(r"\s{2,}", line.strip())
            assert len(cells) >= len(columns) - 1, line  # the note may be empty


def test_a_jump_is_named_after_its_scenario_or_custom(tmp_path, capsys):
    assert main(["simulate", "--fidelity", "report"]) == 0
    assert capsys.readouterr().out.startswith("jump 'report' (report fidelity)")
    assert main(["simulate", "--fidelity", "report", "--mass", "90"]) == 0
    assert capsys.readouterr().out.startswith("jump 'custom' (report fidelity)")
    (tmp_path / "windy.toml").write_text("mass = 90.0\n[numerics]\nfidelity = 'report'\n")
    assert main(["simulate", "--scenario", str(tmp_path / "windy.toml")]) == 0
    assert capsys.readouterr().out.startswith("jump 'windy' (report fidelity)")


@pytest.mark.slow
def test_the_opening_figure_peaks_at_the_reported_peak():
    from paratrooper.plotting import plot_opening

    jump = Jump(
        deploy_time=None,
        deploy_altitude=1500.0,
        drag_open=None,
        canopy_diameter=7.0,
        canopy_cd=0.56,
        fill_time="auto",
        duration=math.inf,
        altitude=2500.0,
    )
    result = simulate(jump)
    drawn = plot_opening(result)
    force = drawn["lines"][0].get_ydata()
    assert float(np.max(force)) == result.opening.peak_force
    t = drawn["lines"][0].get_xdata()
    during = (t > result.deploy.t) & (t < result.deploy.t + result.opening.fill_time)
    assert during.sum() >= 40  # the output samples (1 s apart) have at most 3 in the fill


def test_the_limits_page_is_written_from_the_limits_table():
    import importlib.util

    page = (ROOT / "docs" / "limits.md").read_text(encoding="utf-8")
    assert "```{paratrooper-limits}" in page
    assert "```{paratrooper-caps}" in page
    spec = importlib.util.spec_from_file_location("docs_conf", ROOT / "docs" / "conf.py")
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    for module, name, _ in conf.CAPS:  # every constant the caps table shows exists
        value = importlib.import_module(module)
        for part in name.split("."):
            value = getattr(value, part)
        assert isinstance(value, (int, float)), name


def test_the_docs_say_json_writes_null_for_infinite_and_missing_values():
    for page in ("limits.md", "simulate.md"):
        text = " ".join((ROOT / "docs" / page).read_text(encoding="utf-8").split())
        assert "`null`" in text, page


def test_gitignore_covers_the_documented_outputs():
    """The README's and the docs' example commands write files that git should not offer to commit."""
    ignored = (ROOT / ".gitignore").read_text().split()
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    text = "\n".join(p.read_text() for p in pages if p.exists())
    outputs = set(re.findall(r"--(?:csv|json|figures?|geojson|kml|map) ([^\s`]+)", text)) - {"FILE", "DIR", "-"}
    assert outputs  # the pattern still finds the examples
    for name in outputs:
        assert f"/{name}" in ignored or name.split("/")[0] + "/" in ignored, name


# --- signals and kills ---------------------------------------------------------------------------

LONG_SIMULATE = ["simulate", "--drag-law", "vector", "--wind-x", "3", "--wind-profile", "log", "--duration", "ground"]


@pytest.mark.parametrize(("name", "status"), [("SIGHUP", 129), ("SIGTERM", 143)])
def test_sighup_stops_like_sigterm(name, status, subprocess_env, tmp_path, gekko_tmp):
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *LONG_SIMULATE, "--json", "o.json"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert wait_for(lambda: apm_processes(gekko_tmp))  # a solve is under way
    proc.send_signal(getattr(signal, name))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == status  # 128 + the signal's number
    assert err == "paratrooper: interrupted\n"
    assert wait_for(lambda: not apm_processes(gekko_tmp), timeout=1.0)
    assert list(tmp_path.iterdir()) == []
    assert list(gekko_tmp.iterdir()) == []


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv",
    [
        # --quiet: under load the stop can come after a progress line, which is no part of what is checked
        ["fit", str(LOG), "--quiet"],
        ["guide", "--open-altitude", "800", "--reachable-area", "12", "--quiet"],  # solves in threads
    ],
    ids=["fit", "guide"],
)
def test_a_fit_or_a_guidance_stopped_by_sighup_leaves_nothing(
    argv, subprocess_env, tmp_path, gekko_tmp, hangup_delivered
):
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *argv, "--json", "o.json"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=hangup_delivered,  # under nohup the hang-up would be ignored, as it should be
    )
    assert wait_for(lambda: apm_processes(gekko_tmp), timeout=60.0)  # a solve is under way
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 129
    assert err == "paratrooper: interrupted\n"
    assert wait_for(lambda: not apm_processes(gekko_tmp), timeout=1.0)
    assert list(tmp_path.iterdir()) == []
    assert list(gekko_tmp.iterdir()) == []


def test_ctrl_c_in_a_terminal_shows_nothing_from_apm(subprocess_env, tmp_path, gekko_tmp):
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *LONG_SIMULATE],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, which a terminal's Ctrl-C reaches whole
    )
    assert wait_for(lambda: apm_processes(gekko_tmp))
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err == "paratrooper: interrupted\n"
    assert "forrtl" not in out + err
    assert wait_for(lambda: not apm_processes(gekko_tmp), timeout=1.0)


@pytest.mark.slow
def test_sigkill_leaves_no_apm_and_the_next_run_removes_the_folder(subprocess_env, tmp_path, gekko_tmp):
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *LONG_SIMULATE],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    assert wait_for(lambda: apm_processes(gekko_tmp))
    proc.kill()
    proc.wait(timeout=10)
    assert wait_for(lambda: not apm_processes(gekko_tmp), timeout=1.0)
    left = [p for p in gekko_tmp.iterdir() if "gk_model" in p.name]
    assert left
    assert [p.name for p in left if not folders.FOLDER.search(p.name)] == []  # named after the killed process
    proc = run(["simulate", "--fidelity", "report"], subprocess_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert list(gekko_tmp.iterdir()) == []


CHILD = """
import sys, time
from paratrooper.gekko import session
from paratrooper.gekko.settings import GekkoOptions

session.apm_executable = lambda m: sys.argv[1]  # an apm that never writes
with session.GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60, max_iter=9), label="t") as s:
    x = s.gekko.Var(value=0.0)
    s.gekko.Equation(x == 1.0)
    s.solve()
"""


@pytest.mark.parametrize(
    "prelude",
    [
        "",
        "import signal; signal.signal(signal.SIGHUP, signal.SIG_IGN)\n",  # as under nohup: setpriv, then env
        "from paratrooper.gekko import session; session._LAUNCHERS = (None, None)\n",  # no setpriv: a preexec_fn
    ],
    ids=["setpriv-only", "setpriv-env", "preexec"],
)
def test_a_silent_apm_dies_with_a_killed_parent(prelude, subprocess_env, tmp_path, gekko_tmp):
    """What a session starts gets the parent-death signal: even a child that never writes (so no SIGPIPE) dies."""
    if not sys.platform.startswith("linux"):
        pytest.skip("the parent-death signal is Linux's")
    pid_file = tmp_path / "pid"
    fake = tmp_path / "apm"
    fake.write_text(f"#!/bin/sh\necho $$ > {pid_file}\nexec /bin/sleep 60\n")
    fake.chmod(0o755)
    parent = subprocess.Popen([sys.executable, "-c", prelude + CHILD, str(fake)], env=subprocess_env)
    assert wait_for(lambda: pid_file.exists() and pid_file.read_text().strip(), timeout=30)
    pid = int(pid_file.read_text())
    parent.kill()
    parent.wait(timeout=10)

    def gone():
        try:
            return open(f"/proc/{pid}/stat").read().split()[2] == "Z"
        except OSError:
            return True

    assert wait_for(gone, timeout=1.0)
    assert len(folders.remove_stale(gekko_tmp)) == 1  # the killed parent's folder, which the next run sweeps


SLOW_IMPORT = """
import importlib.abc, sys, time

class Slow(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "numpy":  # the library's imports are under way
            print("importing", flush=True)
            time.sleep(30)
        return None

sys.meta_path.insert(0, Slow())
from paratrooper.cli import main  # the command line's own handlers: numpy comes after them

sys.exit(main())
"""


@pytest.mark.slow
def test_a_killed_dispersion_leaves_its_finished_rows(subprocess_env, tmp_path, gekko_tmp):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--samples", "200", "--seed", "1"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *args, "--csv", "s.csv", "--json", "s.json", "--workers", "2"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    streamed = tmp_path / "s.csv"
    assert wait_for(lambda: streamed.exists() and len(streamed.read_text().splitlines()) >= 4, timeout=60)
    proc.kill()
    proc.wait(timeout=10)
    assert wait_for(lambda: not apm_processes(gekko_tmp), timeout=1.0)
    text = streamed.read_text()
    assert text.endswith("\n")
    rows = list(csv.DictReader(text.splitlines()))
    assert 3 <= len(rows) < 200
    assert [int(r["sample"]) for r in rows] == list(range(len(rows)))
    assert {r["status"] for r in rows} == {"ok"}
    assert not (tmp_path / "s.json").exists()  # no footprint claims completion
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]
    proc = run(["simulate", "--fidelity", "report"], subprocess_env, tmp_path)
    assert proc.returncode == 0
    assert list(gekko_tmp.iterdir()) == []


def test_an_interrupted_dispersion_marks_its_json_incomplete(subprocess_env, tmp_path):
    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--samples", "200", "--seed", "1"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *args, "--csv", "s.csv", "--json", "s.json", "--workers", "2"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    streamed = tmp_path / "s.csv"
    assert wait_for(lambda: streamed.exists() and len(streamed.read_text().splitlines()) >= 3, timeout=60)
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 129, err
    data = strict_load((tmp_path / "s.json").read_text())
    rows = list(csv.DictReader(streamed.read_text().splitlines()))
    assert data["complete"] is False
    assert data["samples_requested"] == 200
    assert data["statistics"]["samples"] == len(rows)


def test_stale_folders_are_swept_only_when_their_process_is_gone(tmp_path):
    ended = subprocess.Popen([sys.executable, "-c", "pass"])
    ended.wait()
    host, parent = folders._host(), os.getppid()
    started = folders._start_time(parent)
    cases = {
        f"tmpa_gk_model1_{ended.pid}_0_{host}": True,  # its process has ended
        f"tmpb_gk_model2_{parent}_{started}_{host}": False,  # alive
        f"tmpc_gk_model3_{ended.pid}_0_{'0' * 8}": False,  # another machine's (or container's)
        "tmpd_gk_model4": False,  # GEKKO's own name: not this package's
        f"tmpe_gk_model5_{parent}_{started + 1}_{host}": bool(started),  # the id now names a later process
    }
    for name in cases:
        (tmp_path / name).mkdir()
    removed = sorted(p.name for p in folders.remove_stale(tmp_path))
    assert removed == sorted(name for name, stale in cases.items() if stale)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(name for name, stale in cases.items() if not stale)


def test_every_model_names_its_folder_after_its_process(gekko_tmp):
    with build_model(REPORT_JUMP, np.linspace(0.0, 1.0, 3), phase="freefall") as model:
        match = folders.FOLDER.search(Path(model.gekko._path).name)
        assert match is not None
        assert int(match.group(1)) == os.getpid()


def test_a_closed_standard_output_stops_quietly(subprocess_env, tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", "simulate", "--fidelity", "report", "--csv", "-"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.readline()
    proc.stdout.close()  # as `| head -1` does
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert "Traceback" not in err
    assert proc.returncode in (0, 141)


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_a_figures_folder_that_cannot_be_made_is_refused_before_any_work(capsys):
    # os.access() says yes to root everywhere; /proc still refuses a new folder
    assert main(["track", str(LOG), "--figures", "/proc/paratrooper-figures"]) == 2
    assert one_line(capsys.readouterr().err).startswith(
        "paratrooper: error: --figures: cannot make '/proc/paratrooper-figures': "
    )


def test_a_streamed_csv_whose_folder_is_removed_is_an_error_on_close(tmp_path):
    folder = tmp_path / "van"
    folder.mkdir()
    stream = StreamedCSV(check_outputs({"--csv": folder / "x.csv"})["--csv"])
    stream.write("a,b\n")
    shutil.rmtree(folder)  # the rows went on to a file no name reaches
    with pytest.raises(OutputError, match=r"^--csv: cannot write '.*x\.csv': it, or its folder, was removed during"):
        stream.close()
    assert stream.fd is None


def test_a_dispersion_whose_csv_folder_vanished_does_not_say_it_wrote_it(tmp_path, capsys, monkeypatch, gekko_tmp):
    folder = tmp_path / "van"
    folder.mkdir()
    real = StreamedCSV.write

    def then_removed(self, text):  # the folder removed after the first rows, as by another hand
        real(self, text)
        shutil.rmtree(folder, ignore_errors=True)

    monkeypatch.setattr(StreamedCSV, "write", then_removed)
    argv = ["dispersion", "--vary", "mass=normal:80:5", "--samples", "2", "--seed", "1", "--fidelity", "fast"]
    assert main([*argv, "--workers", "1", "--quiet", "--csv", str(folder / "x.csv")]) == 1
    out, err = capsys.readouterr()
    assert "wrote" not in out
    assert one_line(err).startswith("paratrooper: error: --csv: cannot write "), err


def test_simulate_announces_its_csv_and_json_as_it_does_its_figures(tmp_path, capsys, gekko_tmp):
    csv, data = tmp_path / "b.csv", tmp_path / "b.json"
    assert main(["simulate", "--fidelity", "fast", "--csv", str(csv), "--json", str(data)]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-2:] == [f"wrote {csv}", f"wrote {data}"]


def test_simulate_reports_progress_in_lines_when_stderr_is_not_a_terminal(capsys, monkeypatch, gekko_tmp):
    from paratrooper.cli import options

    monkeypatch.setattr(options, "PROGRESS_INTERVAL", 0.0)  # a line at every update: the run is short
    assert main(["simulate", "--fidelity", "fast", "--duration", "ground"]) == 0
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines, "no progress line"
    for line in lines:
        assert re.fullmatch(r"paratrooper: simulate: \d+ %, \d+ s elapsed(, about \d+ s left)?", line), line
    assert main(["simulate", "--fidelity", "fast", "--duration", "ground", "--quiet"]) == 0
    assert capsys.readouterr().err == ""


SLOW_ENTRY = """
import importlib.abc, sys, time

class Slow(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "paratrooper.cli.main":  # the command line's own imports (argparse, pathlib, ...) under way
            print("importing", flush=True)
            time.sleep(30)
        return None

sys.meta_path.insert(0, Slow())
from paratrooper.__main__ import run  # the console script's entry point, as pyproject.toml names it

sys.exit(run())
"""


def importing(script: str, env: dict[str, str], cwd) -> subprocess.Popen:
    """`script` started with ``simulate``, once it says that it is importing (and sleeps there)."""
    proc = subprocess.Popen(
        [sys.executable, "-c", script, "simulate"],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout.readline() == "importing\n"
    return proc


@pytest.mark.parametrize(("name", "status"), [("SIGINT", 130), ("SIGTERM", 143), ("SIGHUP", 129)])
@pytest.mark.parametrize("script", [SLOW_IMPORT, SLOW_ENTRY], ids=["library-imports", "command-line-imports"])
def test_a_stop_while_python_imports_prints_one_line(script, name, status, subprocess_env, tmp_path, gekko_tmp):
    proc = importing(script, subprocess_env, tmp_path)
    proc.send_signal(getattr(signal, name))
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == status
    assert err == "paratrooper: interrupted\n"
    assert out == ""


def test_the_console_script_is_the_entry_module():
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"paratrooper": "paratrooper.__main__:run"}


def test_importing_the_entry_module_changes_no_signal_handler():
    code = (
        "import signal; before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}; "
        "import paratrooper.__main__; "
        "after = {s: signal.getsignal(s) for s in before}; print(before == after)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout == "True\n"


def test_a_run_from_a_removed_folder_is_one_line(subprocess_env, tmp_path):
    # every relative path and GEKKO's own files need the current folder: an internal error before
    gone = tmp_path / "d"
    gone.mkdir()
    code = f"import os, sys; os.chdir({str(gone)!r}); os.rmdir({str(gone)!r}); from paratrooper.__main__ import run; sys.exit(run())"
    proc = subprocess.run(
        [sys.executable, "-c", code, "track", "log.csv", "--json", "x.json"],
        env=subprocess_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr == (
        "paratrooper: error: current folder: it no longer exists (removed after the shell entered it): cd to another\n"
    )


def test_a_fit_of_many_logs_says_it_still_runs_across_its_logs(capsys, monkeypatch):
    # each log's fit had a heartbeat of its own: three fits of 4 s each ran 11 s without a line
    import argparse
    import time

    from paratrooper.cli import fit, options

    monkeypatch.setattr(options, "PROGRESS_INTERVAL", 0.05)
    seen: list[str] = []

    def fits_of_little_time(args, logs, targets, stream):
        for _ in logs:
            time.sleep(0.04)  # each shorter than the interval
            seen.append(capsys.readouterr().err)
        return 0

    monkeypatch.setattr(fit, "_fit_many", fits_of_little_time)
    assert fit._run_many(argparse.Namespace(quiet=False), ["a", "b", "c", "d"], {}, None) == 0
    lines = "".join([*seen, capsys.readouterr().err]).splitlines()
    assert lines, "no line"
    for line in lines:
        assert re.fullmatch(r"paratrooper: fit of 4 logs: still solving, \d+ s elapsed", line), line


def test_a_long_solve_says_every_few_seconds_that_it_still_runs(capsys, monkeypatch):
    import time

    from paratrooper.cli import options

    monkeypatch.setattr(options, "PROGRESS_INTERVAL", 0.02)
    with options.heartbeat("guide"):
        time.sleep(0.15)
    lines = capsys.readouterr().err.splitlines()
    assert lines, "no line"
    for line in lines:
        assert re.fullmatch(r"paratrooper: guide: still solving, \d+ s elapsed", line), line
    with options.heartbeat("guide", quiet=True):
        time.sleep(0.05)
    assert capsys.readouterr().err == ""


def test_a_stop_as_the_block_ends_keeps_its_signals_status():
    from paratrooper.gekko import interrupts

    with pytest.raises(KeyboardInterrupt):
        with interrupts.stop_signals():
            interrupts.stop_signal(signal.SIGTERM, None)  # as the handler does
    # the block forgot the stop on its way out; the command line still owes 128 + 15
    assert interrupts.exit_status() == 130
    assert interrupts.last_status() == 143
    with interrupts.stop_signals():
        pass
    assert interrupts.last_status() == 130  # a new block starts with no stop


def test_an_ignored_hangup_stays_ignored_from_the_first_instant(subprocess_env, tmp_path, gekko_tmp):
    # nohup ignores SIGHUP: the entry point's early handlers must leave it so
    script = "import signal; signal.signal(signal.SIGHUP, signal.SIG_IGN)\n" + SLOW_ENTRY
    proc = importing(script, subprocess_env, tmp_path)
    proc.send_signal(signal.SIGHUP)
    time.sleep(0.5)
    assert proc.poll() is None  # still running
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err == "paratrooper: interrupted\n"


def test_a_closed_standard_output_is_one_line(subprocess_env, tmp_path):
    # sys.stdout is None then: the first print was an internal error
    proc = subprocess.run(
        ["bash", "-c", f"{sys.executable} -m paratrooper size >&-"],
        cwd=tmp_path,
        env=subprocess_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr == (
        "paratrooper: error: standard output: is closed: give the report a place, such as > /dev/null\n"
    )


def test_a_library_that_cannot_be_mapped_is_out_of_memory(capsys):
    from paratrooper.cli.main import _failed

    error = ImportError("libscipy_openblas.so: failed to map segment from shared object")
    assert _failed(error) == 1
    assert capsys.readouterr().err == "paratrooper: error: out of memory\n"


def test_a_deploy_a_subnormal_time_after_the_exit_is_a_deploy_at_the_exit():
    # measured before: "GEKKO solve failed: @error: Time Sequence" for a free fall of 1e-320 s
    from paratrooper import jump_closed_form

    result = simulate(dataclasses.replace(REPORT_JUMP, deploy_time=1e-320))
    exact = jump_closed_form(dataclasses.replace(REPORT_JUMP, deploy_time=0.0), result.t)
    np.testing.assert_allclose(result.y, exact["y"], atol=1e-3)


def test_the_standard_outputs_path_is_any_name_for_a_scenario_out(subprocess_env, tmp_path):
    # measured before: with the standard output sent to a file, "--scenario-out: must end in .toml, got
    # '/dev/stdout'" (into a pipe it was taken); the log holds no jump, so the run ends there with 1
    log = Path(__file__).parent / "data" / "skyderby-warmup-excerpt.CSV"
    with open(tmp_path / "out.txt", "w") as out:
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", "fit", str(log), "--scenario-out", "/dev/stdout", "--quiet"],
            stdout=out, stderr=subprocess.PIPE, text=True, env=subprocess_env, cwd=tmp_path,
        )  # fmt: skip
    assert proc.returncode == 1, proc.stderr
    assert "no jump" in proc.stderr


def test_an_input_fifo_without_a_writer_is_refused_after_a_bounded_wait(tmp_path, monkeypatch):
    # measured before: its open blocked until the run was killed ("interrupted", 143 on SIGTERM)
    import paratrooper.io.files as files

    monkeypatch.setattr(files, "FIFO_WAIT", 0.2)
    fifo = tmp_path / "day.toml"
    os.mkfifo(fifo)
    with pytest.raises(ParameterError, match=r"^scenario: '.*day.toml' is a FIFO nothing was written to in 0.2 s$"):
        read_text(fifo, "scenario")


def test_a_scenario_through_a_pipe_is_read_once_and_runs(tmp_path, capsys):
    # a process substitution (`--scenario <(...)`) is a pipe its writer closes: a second read waited for another
    fifo = tmp_path / "day.toml"
    os.mkfifo(fifo)
    writer = threading.Thread(target=lambda: fifo.write_text('name = "piped"\n'))
    writer.start()
    try:
        assert main(["simulate", "--scenario", str(fifo), "--fidelity", "fast", "--quiet"]) == 0
    finally:
        writer.join(timeout=10)
    assert "jump 'piped'" in capsys.readouterr().out


@pytest.mark.parametrize("output", ["/dev/stderr", "//dev/stderr", "link", "/dev/stdout", "-"])
def test_the_standard_streams_file_is_refused_as_an_output_under_2_to_1(subprocess_env, tmp_path, output):
    # measured before: under 2>&1 `--json /dev/stderr` (or //dev/stderr, or a symlink to it) was taken for '-', the
    # JSON written among the report's lines; then `--json -` still was, while /dev/stdout was refused
    if output == "link":
        (tmp_path / "err").symlink_to("/dev/stderr")
        output = str(tmp_path / "err")
    log = tmp_path / "both.log"
    with open(log, "w") as both:
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", "size", "--json", output],
            stdout=both,
            stderr=subprocess.STDOUT,
            env=subprocess_env,
            cwd=tmp_path,
            timeout=120,
        )
    assert proc.returncode == 2
    assert log.read_text().splitlines() == [
        f"paratrooper: error: --json: cannot be the file both the standard output and the standard error write to "
        f"('{output}', 2>&1), where the progress and messages go: give a file"
    ]


def test_the_standard_output_is_an_output_when_both_streams_go_to_dev_null(subprocess_env, tmp_path):
    # a device both streams write to takes anything, as a terminal does: only a shared file or pipe mixes them
    proc = subprocess.run(
        [sys.executable, "-m", "paratrooper", "size", "--json", "-"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=subprocess_env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 0


def test_a_weather_file_that_is_no_regular_file_is_refused(tmp_path):
    # measured before: a FIFO with no writer hung `weather` and `simulate --weather`, and a pipe ended in
    # "internal error: UnsupportedOperation: File or stream is not seekable"
    from paratrooper.errors import WeatherError
    from paratrooper.weather import describe

    fifo = tmp_path / "w.nc"
    os.mkfifo(fifo)
    with pytest.raises(WeatherError, match=r"is not a regular file \(a FIFO, a pipe or a device\)"):
        describe(fifo)


def test_an_empty_drag_trace_of_an_opening_at_the_exit_holds_its_peak():
    # measured before: opening_only with a deploy at t = 0 gave the peak and an empty drag_trace
    result = simulate(Jump.from_dict({"deploy_time": 0.0}), opening_only=True)
    t, force = result.drag_trace
    assert t.tolist() == [result.opening.t_peak]
    assert force.tolist() == [result.opening.peak_force]


def test_a_named_fifo_read_again_by_load_jump_gives_its_next_writers_jump(tmp_path):
    # measured before: the second load_jump of a named FIFO returned the first writer's altitude (3000) again
    from paratrooper.scenario.file import load_jump

    fifo = tmp_path / "day.toml"
    os.mkfifo(fifo)
    for altitude in (3000.0, 2000.0):
        writer = threading.Thread(target=lambda a=altitude: fifo.write_text(f"altitude = {a}\n"))
        writer.start()
        try:
            assert load_jump(fifo).exit.altitude == altitude
        finally:
            writer.join(timeout=10)


@pytest.mark.slow
def test_a_slow_writer_of_a_pipe_is_waited_for(subprocess_env, tmp_path):
    # measured before: a pipe whose writer took 12 s was "a FIFO with no writer (waited 10 s)"
    script = "import sys, time; time.sleep(11); sys.stdout.write('name = \"slow\"\\n')"
    writer = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE)
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", "simulate", "--scenario", "/dev/stdin", "--fidelity", "fast"],
            stdin=writer.stdout, capture_output=True, text=True, env=subprocess_env, cwd=tmp_path, timeout=120,
        )  # fmt: skip
    finally:
        writer.wait(timeout=30)
    assert proc.returncode == 0, proc.stderr
    assert "jump 'slow'" in proc.stdout


DATA_DIR = Path(__file__).parent / "data"


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "--target-at", "45", "7", "--heading", "30", "--kml", "/dev/null", "--map", "/dev/null"],
        ["simulate", "--exit", "45", "7", "--heading", "30", "--kml", "/dev/null"],
        ["dispersion", "--samples", "2", "--seed", "1", "--vary", "mass=normal:80:5", "--figure", "/dev/null"],
        ["track", str(DATA_DIR / "skyderby-loen-jump.CSV"), "--map", "/dev/null"],
    ],
    ids=["plan-kml-map", "simulate-kml", "dispersion-figure", "track-map"],
)
def test_dev_null_takes_every_output_whatever_its_suffix(capsys, argv):
    # measured before: "--kml: must end in .kml, got '/dev/null'", while --scenario-out /dev/null was taken
    assert main([*argv, "--fidelity", "fast"] if argv[0] != "track" else argv) in (0, 1)
    out, err = capsys.readouterr()
    assert "must end in" not in err
    assert "wrote /dev/null" in out + err


def test_a_probability_out_of_range_is_shown_as_typed(capsys):
    # measured before: "must be a probability > 0 and <= 1, got 1", of 1.000000000001
    assert main(["plan", "--target-at", "45", "7", "--heading", "30", "--min-probability", "1.000000000001"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --min-probability: must be a finite number > 0 and <= 1 [-], got 1.000000000001"
    ]


@pytest.mark.parametrize(
    ("typed", "whole"),
    # 1e400, beyond a float, was "not a whole number": the limits say it is beyond them
    [("12345678901234567.0", 12345678901234567), ("1e30", 10**30), ("1000.0", 1000), ("1e400", 10**400), ("0e401", 0)],
)
def test_a_whole_number_written_as_a_float_is_the_number_written(typed, whole):
    # measured before: the seed 12345678901234567.0 ran as 12345678901234568, another typed seed's run
    from paratrooper.cli.options import whole_option

    assert int(whole_option(typed)) == whole


def test_a_number_whose_float_is_whole_but_not_its_text_is_refused():
    import argparse

    from paratrooper.cli.options import whole_option

    with pytest.raises(argparse.ArgumentTypeError, match=r"^must be a whole number, got '12345678901234567.5'$"):
        whole_option("12345678901234567.5")


def test_a_dispersions_refused_csv_header_is_the_runs_one_line(capsys, tmp_path):
    # measured before: "dispersion of 'custom' ...: 5 samples" was printed first, then the refusal
    argv = ["dispersion", "--samples", "5", "--seed", "1", "--vary", "mass=normal:80:5", "--quiet", "--csv"]
    assert main([*argv, "/dev/full", "--json", str(tmp_path / "d.json")]) == 2
    out, err = capsys.readouterr()
    assert (out, err.splitlines()) == (
        "",
        ["paratrooper: error: --csv: cannot write '/dev/full': No space left on device"],
    )
    assert not (tmp_path / "d.json").exists()


@pytest.mark.parametrize(
    ("command", "options"),
    [("simulate", "--exit LAT LON"), ("dispersion", "--exit LAT LON")],
)
def test_a_weather_without_its_point_names_the_subcommands_own_options(capsys, command, options):
    # measured before: simulate was told to give --target-at or --open-at, which it then refused, and dispersion
    # --target-at, which needs an --exit
    pytest.importorskip("netCDF4")
    weather = str(DATA_DIR / "era5-bella-lui-excerpt.nc")
    argv = [command, "--weather", weather, "--time", "2020-02-22T13:00Z", "--heading", "90", "--drag-law", "vector"]
    assert main(argv) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"paratrooper: error: --weather: needs the point: give {options} (or --at LAT LON)"
    ]


def test_a_guides_weather_without_its_point_names_the_option_that_places_its_flight(capsys):
    # measured before: guide --scenario was told to give --open-at, which places no whole jump
    pytest.importorskip("netCDF4")
    weather = str(DATA_DIR / "era5-euroc-excerpt.nc")
    scenario = str(Path(__file__).parent.parent / "examples" / "glide.toml")
    argv = [
        "guide",
        "--scenario",
        scenario,
        "--weather",
        weather,
        "--time",
        "2022-10-14T12:00Z",
        "--target",
        "100",
        "0",
    ]
    assert main([*argv, "--heading", "30", "--quiet"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --weather: needs the point: give --exit LAT LON (or --at LAT LON)"
    ]


def test_the_weather_options_help_names_the_subcommands_point():
    from paratrooper.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command").choices
    titles = {
        c: [g.title for g in sub[c]._action_groups if g.title.startswith("weather")][0]
        for c in sub
        if c in ("simulate", "dispersion", "plan", "guide")
    }
    assert titles["simulate"].endswith("the point is --exit or --at)")
    assert titles["dispersion"].endswith("the point is --exit or --at)")
    assert titles["plan"].endswith("the point is --target-at or --at)")
    assert titles["guide"].endswith("the point is --exit, --open-at or --at)")


def test_a_dispersions_seed_written_as_a_whole_float_is_its_int():
    # measured before: "rng: must be a numpy Generator, None or a seed", of 1.0, where n = 2.0 was taken
    from paratrooper.planning.dispersion import check_seed

    assert check_seed("rng", 1.0) == 1
    assert type(check_seed("rng", 1.0)) is int
    with pytest.raises(ParameterError, match=r"^rng: must be a numpy Generator, None or a seed from 0 to "):
        check_seed("rng", 1.5)


@pytest.mark.parametrize("typed", ["1e999999999", "1e99999999999999999999", "-1e99999999999999999999"])
def test_a_whole_number_beyond_every_float_is_refused_by_its_limit_as_typed(capsys, typed):
    # measured before: an exponent beyond even Decimal's, 1e99999999999999999999, was "not a whole number"
    assert main(["dispersion", "--samples", typed, "--vary", "mass=normal:80:5"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"paratrooper: error: --samples: must be a whole number from 1 to 1000000, got '{typed}'"
    ]


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["dispersion", "--vary", "mass=normal:80:5", "--dask-local", "1e999"],
            "--dask-local: must be a whole number of worker processes from 1 to 512, got '1e999'",
        ),
        (
            ["plan", "--target-at", "45", "7", "--heading", "30", "--canopy", "sport", "--reachable-area", "1e999"],
            "--reachable-area: must be a whole number from 3 to 720, got '1e999'",
        ),
    ],
    ids=["dask-local", "plan reachable-area"],
)
def test_every_count_beyond_its_limit_is_echoed_as_typed(capsys, argv, line):
    # measured before: the number echoed in 402 digits, a 435-character line
    assert main(argv) == 2
    assert capsys.readouterr().err.splitlines() == [f"paratrooper: error: {line}"]


@pytest.mark.parametrize(("typed", "whole"), [("0e99999999999999999999", 0), ("-0e99999999999999999999", 0)])
def test_zero_with_an_exponent_beyond_decimals_is_zero(typed, whole):
    from paratrooper.cli.options import whole_option

    assert int(whole_option(typed)) == whole


def test_a_tiny_fraction_with_an_exponent_beyond_decimals_is_not_whole():
    import argparse

    from paratrooper.cli.options import whole_option

    with pytest.raises(argparse.ArgumentTypeError, match=r"^must be a whole number, got '1e-99999999999999999999'$"):
        whole_option("1e-99999999999999999999")


@pytest.mark.slow  # its rule: test_a_direction_is_shown_to_a_tenth_in_0_to_360, through guide's _degrees
def test_a_guides_frame_at_360_degrees_is_said_as_its_heading_is(capsys):
    # measured before: "heading 0.0 deg true; local x toward 360 deg true"
    argv = ["guide", "--canopy", "sport", "--open-altitude", "300", "--open-at", "45", "7", "--heading", "360"]
    assert main([*argv, "--target-at", "45.001", "7", "--quiet"]) in (0, 1)
    out = capsys.readouterr().out
    assert "local x toward 0 deg true" in out


def test_a_scenarios_weather_without_its_point_is_named_by_the_scenario(capsys, tmp_path):
    # measured before: "--weather: needs the point", of a weather the scenario gave
    pytest.importorskip("netCDF4")
    weather = DATA_DIR / "era5-euroc-excerpt.nc"
    day = tmp_path / "day.toml"
    day.write_text(f'drag_law = "vector"\nheading = 40.0\n[weather]\nfile = "{weather}"\ntime = "2022-10-14T12:00Z"\n')
    assert main(["simulate", "--scenario", str(day)]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"paratrooper: error: file in the [weather] of {day}: needs the point: give --exit LAT LON (or --at LAT LON)"
    ]


def test_a_guides_frame_just_under_360_degrees_is_said_as_0():
    from paratrooper.cli.guide import _degrees

    assert f"{_degrees(359.99999999):g}" == "0"
    assert f"{_degrees(1e-300):g}" == "0"


@pytest.mark.parametrize(
    ("degrees", "shown"), [(359.97, 0.0), (359.94, 359.9), (1e-300, 0.0), (-0.0, 0.0), (360.0, 0.0)]
)
def test_a_direction_is_shown_to_a_tenth_in_0_to_360(degrees, shown):
    # measured before: plan printed 359.97 as "toward 360.0°", where guide said 0.0
    from paratrooper.angles import shown_heading

    assert shown_heading(degrees) == shown
    assert math.copysign(1.0, shown_heading(degrees)) == 1.0


def test_a_plans_bearings_near_north_are_said_as_0(capsys):
    assert main(["plan", "--target-at", "45", "7", "--heading", "359.97", "--quiet", "--fidelity", "fast"]) == 0
    out = capsys.readouterr().out
    assert "toward 360.0°" not in out
    assert "forward throw: 894.7 m toward 0.0°" in out
