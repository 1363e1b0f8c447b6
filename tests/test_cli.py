"""The command line end to end, in subprocesses, as a user runs it."""

import json
import shutil
import subprocess
import sys

import pytest

from paratrooper.cli.main import main

from .conftest import ROOT


def run(args, env, cwd):
    return subprocess.run(
        [sys.executable, "-m", "paratrooper", *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=120
    )


def test_default_run_prints_summary(subprocess_env, tmp_path):
    proc = run([], subprocess_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "jump 'report' (accurate fidelity)" in proc.stdout
    end = [line for line in proc.stdout.splitlines() if line.startswith("end")][0].split()
    assert float(end[1]) == 90.0
    assert float(end[3]) == pytest.approx(1241.82, abs=0.01)
    assert list(tmp_path.iterdir()) == []


def test_outputs(cli, tmp_path):
    args = ["simulate", "--fidelity", "report", "--csv", "o.csv", "--json", "o.json", "--figures", "figs"]
    proc = cli(args)
    assert proc.returncode == 0, proc.stderr
    header = (tmp_path / "o.csv").read_text().splitlines()[0]
    assert header == "t,x,y,z,vx,vy,vz,v,Fx,Fy,Fz"
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["final"]["y"] == pytest.approx(1225.74, abs=0.01)
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == ["position.png", "trajectory.png", "velocity.png"]


def test_scenario_with_override(cli, tmp_path):
    (tmp_path / "s.toml").write_text("mass = 100.0\ndeploy_time = 30.0\n[numerics]\nfidelity = 'report'\n")
    proc = cli(["simulate", "--scenario", "s.toml", "--deploy-time", "40", "--json", "o.json"])
    assert proc.returncode == 0, proc.stderr
    params = json.loads((tmp_path / "o.json").read_text())["parameters"]
    assert (params["mass"], params["deploy_time"], params["numerics"]["fidelity"]) == (100.0, 40.0, "report")
    assert params["name"] == "s"


BAD = [
    (["--mass", "-80"], "--mass: must be a finite number >= 0.1 and <= 20000 [kg], got -80.0"),
    (["--mass", "0"], "--mass: must be a finite number >= 0.1 and <= 20000 [kg]"),
    (["--altitude", "inf"], "--altitude: must be a finite number > 0 and <= 50000 [m]"),
    (["--drag-open", "nan"], "--drag-open: must be a finite number >= 0.001 and <= 10000 [kg/m]"),
    (["--gravity", "heavy"], "--gravity: must be a number, got 'heavy'"),
    (["--deploy-time", "95"], "--deploy-time: must be before the end of the simulation"),
    (["--deploy-time", "-1"], "--deploy-time: must be a finite number >= 0 and <= 20000 [s]"),
    (["--duration", "0"], "--duration: must be a finite number > 0 and <= 20000 [s]"),
    (["--fidelity", "exact"], "--fidelity: invalid choice: 'exact'"),
    (["--output-step", "0"], "--output-step: must be a finite number >= 0.05 and <= 3600 [s]"),
    (["--wings"], "unrecognized arguments: --wings"),
    # an abbreviation is no option: one that works today is ambiguous tomorrow
    (["--alt", "3000"], "--alt is not an option: options are taken by their whole names, such as --altitude"),
    (["--mass=90", "--deploy-t", "30"], "--deploy-t is not an option: options are taken by their whole names"),
    # measured before: "-- is not an option: options are taken by their whole names", -- taken for an abbreviation
    (["--", "--mass", "3"], "(-- ends the options: the words after it are not read as options"),
    (["--scenario", "missing.toml"], "scenario: file 'missing.toml' does not exist"),
    (["--scenario", "broken.toml"], "scenario: 'broken.toml' is not valid TOML"),
    (["--scenario", "unknown.toml"], "colour in unknown.toml: is not a jump parameter"),
    (["--csv", "nofolder/o.csv"], "--csv: folder 'nofolder' does not exist"),
]


#: The whole-jump options (pull altitude, canopy from physics, ISA, Knacke fill, to the ground).
WHOLE_BAD = [
    (["--deploy-altitude", "6000"], "--deploy-altitude: must be a finite number > 0 and <= 5000 [m]"),
    (["--deploy-altitude", "-10"], "--deploy-altitude: must be a finite number > 0"),
    (
        ["--canopy-diameter", "-7", "--canopy-cd", "0.56"],
        "--canopy-diameter: must be a finite number >= 0.1 and <= 100 [m]",
    ),
    (["--canopy-diameter", "7"], "--canopy-cd: canopy_diameter and canopy_cd go together"),
    (["--canopy-diameter", "7", "--canopy-cd", "0.56", "--drag-open", "10"], "--drag-open: give exactly one of"),
    (["--atmosphere", "mars"], "--atmosphere: invalid choice"),
    (["--atmosphere", "isa"], "--atmosphere: 'isa' applies to drag given as areas"),
    (["--fill-time", "auto"], "--fill-time: 'auto' needs the canopy size"),
    (["--duration", "forever"], "--duration: must be a number or 'ground'"),
    # 1e400, a typo for 1e4, ran to the ground: the command line's word for it is 'ground'
    (["--duration", "1e400"], "--duration: must be a finite number or 'ground', got '1e400'"),
    (["--duration", "inf"], "--duration: must be a finite number or 'ground', got 'inf'"),
]


def _refused(proc, message, folder, before):
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert message in lines[0]
    assert "Traceback" not in proc.stderr
    assert proc.stdout == ""
    assert sorted(p.name for p in folder.iterdir()) == before


def _bad_argv(args):
    return (
        ["simulate", *args, "--csv", "o.csv", "--json", "o.json", "--figures", "figs"]
        if "--csv" not in args
        else ["simulate", *args]
    )


def _bad_files(folder):
    (folder / "broken.toml").write_text("mass = = 3\n")
    (folder / "unknown.toml").write_text("colour = 'red'\n")
    return sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize(("args", "message"), BAD + WHOLE_BAD, ids=[" ".join(a) for a, _ in BAD + WHOLE_BAD])
def test_bad_input(cli, tmp_path, args, message):
    before = _bad_files(tmp_path)
    _refused(cli(_bad_argv(args)), message, tmp_path, before)


#: Bad input as a process sees it: its exit status and nothing else on its streams (one of each kind of refusal).
IN_A_PROCESS = [BAD[0], BAD[8], BAD[10], BAD[14]]


@pytest.mark.parametrize(("args", "message"), IN_A_PROCESS, ids=[" ".join(a) for a, _ in IN_A_PROCESS])
def test_bad_input_in_a_process(subprocess_env, tmp_path, args, message):
    before = _bad_files(tmp_path)
    _refused(run(_bad_argv(args), subprocess_env, tmp_path), message, tmp_path, before)


def test_main_in_process_returns_status(capsys):
    assert main(["simulate", "--mass", "-1"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --mass:")


def test_script_runs_without_installing(subprocess_env, tmp_path):
    env = dict(subprocess_env)
    env.pop("PYTHONPATH")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "simulate.py"), "--fidelity", "report"],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "report fidelity" in proc.stdout


def _netns_available():
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "--net", "true"], capture_output=True)
    return probe.returncode == 0


NO_NETWORK_RUNS = [
    ["--json", "o.json"],
    ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--samples", "2", "--json", "o.json"],
]


@pytest.mark.skipif(not _netns_available(), reason="needs unshare --net (root or user namespaces)")
@pytest.mark.parametrize("args", NO_NETWORK_RUNS, ids=["simulate", "dispersion"])
def test_cli_runs_with_no_network_at_all(subprocess_env, tmp_path, args):
    """In a network namespace with no interfaces but a down loopback, any connection fails; the run must not care."""
    proc = subprocess.run(
        ["unshare", "--net", sys.executable, "-m", "paratrooper", *args],
        capture_output=True,
        text=True,
        env=subprocess_env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "o.json").exists()


@pytest.mark.slow
def test_whole_jump_command(cli, tmp_path):
    args = ["simulate", "--deploy-altitude", "1500", "--canopy-diameter", "7", "--canopy-cd", "0.56"]
    args += ["--atmosphere", "isa", "--fill-time", "auto", "--duration", "ground", "--json", "o.json", "--figures", "f"]
    proc = cli(args)
    assert proc.returncode == 0, proc.stderr
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["deploy"]["trigger"] == "altitude"
    assert data["deploy"]["y"] == 1500.0
    assert set(data["landing"]) == {"t", "x", "z", "vx", "vy", "vz", "speed", "drift"}
    assert set(data["opening"]) >= {"peak_force", "peak_drag_g", "t_peak"}
    assert "landing" in proc.stdout
    assert "opening: fill time" in proc.stdout
    assert (tmp_path / "f" / "opening.png").exists()


def test_size_command(tmp_path, capsys):
    assert main(["size", "--json", str(tmp_path / "s.json")]) == 0
    said = capsys.readouterr().out
    assert "air density 1.1256 kg/m³ (the report's)" in said
    assert "gravity 9.8 m/s² (the report's)" in said
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["diameter"] == pytest.approx(7.0, abs=0.05)
    assert data["descent_rate"] == 8.0
    assert main(["size", "--canopy-diameter", str(data["diameter"])]) == 0
    assert "descent rate 8.000 m/s" in capsys.readouterr().out
    assert main(["size", "--mass", "-1"]) == 2


@pytest.mark.parametrize(
    ("args", "warning"),
    [
        # the report's eq. 6: v = sqrt(8 m g / (π ρ C_D D²)), 563 m/s for a 0.1-m canopy at 80 kg
        (["--canopy-diameter", "0.1"], "warning: the computed descent rate is outside what --descent-rate takes"),
        (["--mass", "20000", "--descent-rate", "0.1"], "warning: the computed canopy diameter is outside"),
    ],
)
def test_size_warns_of_a_result_it_would_refuse_as_an_input(args, warning, capsys):
    assert main(["size", *args]) == 0
    assert warning in capsys.readouterr().out


def test_size_writes_its_warning_in_its_json(capsys):
    # measured before: the JSON of a 999109-m/s descent held no word of it, the warning on the report stream only
    assert main(["size", "--canopy-diameter", "0.1", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["warnings"][0].startswith("the computed descent rate is outside what --descent-rate takes")


def test_size_does_not_warn_of_the_reports_canopy(capsys):
    assert main(["size"]) == 0
    assert "warning" not in capsys.readouterr().out


def test_sigterm_during_a_simulation_removes_its_gekko_folder(subprocess_env, tmp_path, gekko_tmp):
    import signal
    import time

    args = ["simulate", "--drag-law", "vector", "--wind-x", "3", "--wind-profile", "log", "--duration", "ground"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *args, "--json", "o.json"],
        cwd=tmp_path,
        env=subprocess_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not any("gk_model" in p.name for p in gekko_tmp.iterdir()):
        time.sleep(0.01)  # wait until a solve is under way
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err  # 128 + SIGTERM
    assert err.strip() == "paratrooper: interrupted"
    assert not (tmp_path / "o.json").exists()
    time.sleep(0.5)  # an apm started just before the signal ends on its own
    # the autouse fixture then checks that no GEKKO run folder is left in gekko_tmp


def _integer_options():
    import argparse

    from paratrooper.cli.main import build_parser

    parser = build_parser()
    (sub,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for command, subparser in sub.choices.items():
        for action in subparser._actions:
            if action.type is int or getattr(action.type, "__name__", "") == "whole_option":
                yield command, action.option_strings[0]


INTEGER_OPTIONS = sorted(set(_integer_options()))


def test_the_integer_options_are_found():
    # the test below walks these: it must see the Monte Carlo options of every subcommand that has them
    assert {("dispersion", "--samples"), ("plan", "--samples"), ("guide", "--reachable-area")} <= set(INTEGER_OPTIONS)


@pytest.mark.parametrize(("command", "option"), INTEGER_OPTIONS)
def test_every_integer_option_refuses_a_non_number_with_one_message(command, option, capsys):
    # one rule for every subcommand: argparse's own "invalid int value" is not the package's wording
    assert main([command, option, "2.5"]) == 2  # argparse's own refusal, its status returned
    err = capsys.readouterr().err.strip()
    assert err.endswith(f"{option}: must be a whole number, got '2.5'"), err
