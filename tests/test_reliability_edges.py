"""The last edges of a hostile run: environment faults, inputs checked up front, messages that name what was typed.

Each case: its one line, its exit status, nothing written. The CLI runs in
this process through :func:`paratrooper.cli.main` where it can.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from paratrooper.cli.options import ASCII_FALLBACKS, ProgressLines, announce, ascii_fallbacks
from paratrooper.errors import OutputError, ParameterError
from paratrooper.io.files import check_outputs, shown, write_output
from paratrooper.validation import LIMITS, MAX_PROGRAMME_ROWS

from .conftest import ROOT

LOG = ROOT / "tests" / "data" / "skyderby-loen-jump.CSV"
WINDY = ROOT / "examples" / "windy.toml"


def one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    return lines[0]


def refused(argv: list[str], capsys, status: int = 2) -> str:
    """Run `argv`, check its status and that it printed one line on stderr; return the line."""
    assert main(argv) == status
    return one_line(capsys.readouterr().err)


def no_solve(monkeypatch) -> None:
    """Make any GEKKO solve fail the test: the case must be refused before one."""

    def solve(*args, **kwargs):
        raise AssertionError("a solve ran before the input was checked")

    import paratrooper.gekko.guide as guidance
    import paratrooper.gekko.simulation as simulation

    monkeypatch.setattr(simulation, "simulate", solve)
    monkeypatch.setattr(guidance, "guide", solve)
    monkeypatch.setattr(guidance, "reachable_area", solve)


# --- environment faults ----------------------------------------------------------------------


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("option", ["--json", "--csv"])
def test_a_full_disk_after_the_solve_is_one_line_and_status_1(option, capsys):
    line = refused(["simulate", "--fidelity", "fast", option, "/dev/full"], capsys, status=1)
    assert line == f"paratrooper: error: {option}: cannot write '/dev/full': No space left on device"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_dispersions_streamed_csv_on_a_full_disk_is_one_line(capsys, tmp_path):
    # its header is refused before any sample: no work done, status 2
    argv = ["dispersion", "--vary", "mass=uniform:70:90", "--samples", "2", "--workers", "1", "--csv", "/dev/full"]
    line = refused(argv, capsys, status=2)
    assert line == "paratrooper: error: --csv: cannot write '/dev/full': No space left on device"


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_the_fits_scenario_on_a_full_disk_is_one_line(capsys):
    # --quiet: on a loaded machine the fit's heartbeat ("still solving, 5 s elapsed") is a line too
    line = refused(["fit", str(LOG), "--mass", "90", "--scenario-out", "/dev/full", "--quiet"], capsys, status=1)
    assert line == "paratrooper: error: --scenario-out: cannot write '/dev/full': No space left on device"


def test_a_folder_that_vanished_since_the_check_is_named_and_nothing_is_left(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    target = check_outputs({"--json": folder / "a.json"})["--json"]
    folder.rmdir()
    with pytest.raises(OutputError) as info:
        write_output(target, lambda f: f.write("{}\n"))
    assert info.value.parameter == "--json"
    assert info.value.message == f"cannot write {shown(folder / 'a.json')}: its folder {shown(folder)} no longer exists"
    assert list(tmp_path.iterdir()) == []


def test_a_refused_write_is_a_parameter_error_for_a_library_caller(tmp_path):
    assert issubclass(OutputError, ParameterError)


def test_a_streamed_csv_cut_by_a_full_disk_keeps_only_whole_rows(tmp_path, subprocess_env):
    """A file-size limit (RLIMIT_FSIZE) stands in for a full disk on a regular file."""
    path = tmp_path / "rows.csv"
    code = textwrap.dedent(
        f"""
        import resource, signal
        from paratrooper.errors import OutputError
        from paratrooper.io.files import StreamedCSV, check_outputs
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a refused write, not a killed process
        resource.setrlimit(resource.RLIMIT_FSIZE, (1000, 1000))
        stream = StreamedCSV(check_outputs({{"--csv": {str(path)!r}}})["--csv"])
        try:
            for i in range(100):
                stream.write("".join(f"{{i}},{{k}},0.123456789\\n" for k in range(10)))
        except OutputError as exc:
            print(exc)
        stream.close()
        """
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=subprocess_env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("--csv: cannot write")
    assert "File too large" in proc.stdout
    text = path.read_text()
    assert 0 < len(text) <= 1000
    assert text.endswith("\n")  # the part of a batch that reached the file was cut back
    rows = text.splitlines()
    assert len(rows) % 10 == 0  # whole batches of rows only
    assert [row for row in rows if len(row.split(",")) != 3] == []


@pytest.mark.parametrize(
    "body",
    ["a = " + "[" * 5000 + "]" * 5000, "a = " + "{b = " * 500 + "1" + "}" * 500],
    ids=["arrays-5000-deep", "inline-tables-500-deep"],
)
@pytest.mark.parametrize("command", ["simulate", "dispersion", "plan"])
def test_a_deeply_nested_scenario_is_one_line(body, command, tmp_path, capsys, monkeypatch):
    no_solve(monkeypatch)
    path = tmp_path / "deep.toml"
    path.write_text(body + "\n")
    argv = [command, "--scenario", str(path)] + (
        ["--target-at", "45", "7", "--heading", "0"] if command == "plan" else []
    )
    line = refused(argv, capsys)
    assert line == f"paratrooper: error: --scenario: {str(path)!r} nests arrays or tables more than 32 deep"


@pytest.mark.parametrize(
    ("text", "written"),
    [
        ("true track 90°, 1.2 kg/m³, 2σ ellipse, 4 m²", "true track 90 deg, 1.2 kg/m3, 2sigma ellipse, 4 m2"),
        # measured before: "file 's?.toml' does not exist" of sé.toml, where the wrote line said 's\xe9.toml'
        ("file 'sé.toml', --cañon, 90°", "file 's\\xe9.toml', --ca\\xf1on, 90 deg"),
    ],
    ids=["units", "escapes"],
)
def test_a_stream_that_cannot_write_a_degree_gets_ascii_fallbacks(monkeypatch, text, written):
    raw = io.BytesIO()
    stream = io.TextIOWrapper(raw, encoding="ascii", write_through=True)
    monkeypatch.setattr(sys, "stdout", stream)
    ascii_fallbacks()
    print(text)
    assert raw.getvalue().decode("ascii") == written + "\n"


def test_a_stream_that_can_write_a_degree_is_left_as_it_is(monkeypatch):
    stream = io.TextIOWrapper(io.BytesIO(), encoding="utf-8")
    monkeypatch.setattr(sys, "stdout", stream)
    ascii_fallbacks()
    assert stream.errors == "strict"


def test_a_file_name_the_stream_cannot_write_is_announced_by_its_escapes(monkeypatch):
    # the stream's ASCII spellings are the units': "wrote ? deg.json" named a file that does not exist
    raw = io.BytesIO()
    monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(raw, encoding="ascii", write_through=True))
    ascii_fallbacks()
    announce("\u00e9\u00b0.json")
    assert raw.getvalue().decode("ascii") == "wrote '\\xe9\\xb0.json'\n"


def test_a_file_name_the_stream_can_write_is_announced_as_it_is(monkeypatch):
    raw = io.BytesIO()
    monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(raw, encoding="utf-8", write_through=True))
    announce("\u00e9\u00b0.json")
    assert raw.getvalue().decode("utf-8") == "wrote \u00e9\u00b0.json\n"


def test_every_fallback_is_ascii():
    assert ASCII_FALLBACKS
    assert {key: text for key, text in ASCII_FALLBACKS.items() if not text.isascii()} == {}


@pytest.mark.slow
def test_plan_on_an_ascii_terminal_prints_its_summary(subprocess_env, tmp_path):
    env = {**subprocess_env, "PYTHONIOENCODING": "ascii"}
    args = ["plan", "--target-at", "45", "7", "--heading", "90", "--fidelity", "fast"]
    proc = subprocess.run([sys.executable, "-m", "paratrooper", *args], capture_output=True, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert b"true track 90 deg" in proc.stdout
    assert proc.stderr == b""


# --- inputs checked before any solve ---------------------------------------------------------


@pytest.mark.parametrize("n", ["0", "1", "2", "100000"])
def test_the_reachable_area_count_is_refused_before_the_target_is_solved(n, capsys, monkeypatch):
    no_solve(monkeypatch)
    line = refused(["guide", "--open-altitude", "500", "--target", "10", "0", "--reachable-area", n], capsys)
    assert line == f"paratrooper: error: --reachable-area: must be a whole number from 3 to 720, got {n}"


#: Cases of the issue whose message named the wrong thing, and the line each now prints.
MESSAGES = [
    (
        ["guide", "--open-altitude", "1e6", "--target", "10", "0", "--wind-x", "3"],
        "--open-altitude: must be a finite number > 0 and <= 50000 [m], got 1000000.0",
    ),
    (
        ["guide", "--open-altitude", "500", "--ground-elevation", "25000", "--target", "10", "0", "--wind-x", "3"],
        "--ground-elevation: must be a finite number >= -5000 and <= 20000 [m], got 25000.0",
    ),
    (
        ["simulate", "--ground-elevation", "6000"],
        "--ground-elevation: 6000 leaves the --altitude out of range "
        "(must be a finite number > 6000 and <= 50000 [m], got 5000.0): give --altitude too",
    ),
    (["simulate", "--airspeed", "1e308"], "--airspeed: must be a finite number > 0 and <= 400 [m/s], got 1e+308"),
    (["simulate", "--added-mass", "1e308"], "--added-mass: must be a finite number >= 0 and <= 50000 [kg], got 1e+308"),
    (
        ["guide", "--open-altitude", "500", "--start", "1e308", "0", "--target", "0", "0"],
        "--start: must be a finite number >= -1e+06 and <= 1e+06 [m], got 1e+308",
    ),
    (
        ["guide", "--open-altitude", "500", "--target", "1e308", "0"],
        "--target: must be a finite number >= -1e+06 and <= 1e+06 [m], got 1e+308",
    ),
    (
        ["dispersion", "--vary", "mass=uniform:1e-300:1e308"],
        # the bound typed, not the centre it makes (measured before: "its centre 5e+307 is not allowed")
        "--vary mass=uniform:1e-300:1e308: draws 1e-300, which makes no jump: "
        "mass: must be a finite number >= 0.1 and <= 20000 [kg], got 1e-300",
    ),
    (
        # measured before: "... replaces the jump's drag_open: canopy_diameter: canopy_diameter and canopy_cd go
        # together: give both", naming no option to give
        ["dispersion", "--vary", "canopy-cd=uniform:0.5:0.6"],
        "--vary canopy-cd=uniform:0.5:0.6: varies canopy_cd, which replaces the jump's drag_open: "
        "give --canopy-diameter too (canopy_diameter and canopy_cd go together)",
    ),
    (
        # measured before: taken, and the T-10's 10.668 m replaced by the draws (a 7-m canopy flown, 7.80 m/s)
        ["dispersion", "--canopy", "t10", "--vary", "canopy-diameter=normal:7:0.01"],
        "--vary canopy-diameter=normal:7:0.01: varies canopy_diameter, which --canopy t10 gives too: give one "
        "(the distribution's centre is the nominal)",
    ),
    (
        # measured before: "--deploy-altitude: must be ... <= 1000 [m], got 1500.0", no --vary named
        ["dispersion", "--vary", "altitude=choice:1000:5000", "--deploy-altitude", "1500"],
        "--vary altitude=choice:1000:5000: its centre 1000 makes no jump: deploy_altitude: "
        "must be a finite number > 0 and <= 1000 [m], got 1500.0",
    ),
    (
        # measured before: "--canopy: t10 is a round canopy: the gliding canopy's options are not for it"
        ["simulate", "--canopy", "t10", "--glide-ratio", "3"],
        "--glide-ratio: is a gliding canopy's option, and --canopy t10 is a round canopy",
    ),
    (
        ["dispersion", "--vary", "deploy-time=uniform:58:1e9"],
        "--vary deploy-time=uniform:58:1e9: draws 1e+09, which makes no jump: "
        "deploy_time: must be a finite number >= 0 and <= 20000 [s], got 1000000000.0",
    ),
    (
        ["dispersion", "--vary", "mass=uniform:80:90", "--vary", "mass=uniform:70:80"],
        "--vary: mass is given twice: --vary mass=uniform:80:90 and --vary mass=uniform:70:80",
    ),
    (
        [
            *["plan", "--target-at", "45", "7", "--heading", "30", "--dz-radius", "300"],
            *["--vary", "mass=uniform:80:90", "--vary", "mass=uniform:70:80"],
        ],
        "--vary: mass is given twice: --vary mass=uniform:80:90 and --vary mass=uniform:70:80",
    ),
    (
        ["dispersion", "--vary", "wind-speed=normal:5:1", "--vary", "wind-direction=uniform:0:360"],
        "--heading: is needed to turn a wind speed and direction into x and z components",
    ),
]


@pytest.mark.parametrize(("argv", "message"), MESSAGES, ids=[" ".join(a[:3]) for a, _ in MESSAGES])
def test_each_message_names_the_option_typed_and_its_own_limit(argv, message, capsys, monkeypatch):
    no_solve(monkeypatch)
    assert refused(argv, capsys) == f"paratrooper: error: {message}"


def test_guides_limits_are_the_jumps():
    # the flight's ground and opening are a jump's, checked by the schema's rules: a ground above
    # 9000 m and an opening 40 km up, which the guide once refused, are a jump's and so a flight's
    from paratrooper.gekko.guide import Flight
    from paratrooper.physics.glide import MC6

    flight = Flight.opening(MC6, 40_000.0, ground_elevation=9500.0)
    assert flight.jump.ground_elevation == 9500.0
    assert flight.open_altitude == 49_500.0
    assert LIMITS["altitude"].high == 50_000.0


def test_a_csv_onto_a_dangling_symlink_names_the_missing_folder(tmp_path, capsys, monkeypatch):
    no_solve(monkeypatch)
    (tmp_path / "out.csv").symlink_to(tmp_path / "gone" / "out.csv")
    monkeypatch.chdir(tmp_path)
    line = refused(["simulate", "--csv", "out.csv"], capsys)
    assert line == (
        f"paratrooper: error: --csv: 'out.csv' is a symlink to {shown(tmp_path / 'gone' / 'out.csv')}, "
        f"whose folder {shown(tmp_path / 'gone')} does not exist"
    )


def test_a_scenarios_long_heading_programme_is_named_by_its_key(tmp_path, capsys, monkeypatch):
    no_solve(monkeypatch)
    rows = ", ".join(f"[{i * 0.1:.1f}, 0.0]" for i in range(MAX_PROGRAMME_ROWS + 1))
    path = tmp_path / "long.toml"
    path.write_text(
        'deploy_altitude = 1000.0\ndeploy_time = false\nduration = inf\ndrag_law = "vector"\n'
        f'[glide_canopy]\npreset = "mc6"\nheading_programme = [{rows}]\n'
    )
    line = refused(["simulate", "--scenario", str(path)], capsys)
    assert line == (
        f"paratrooper: error: glide_canopy.heading_programme in {path}: has {MAX_PROGRAMME_ROWS + 1} rows, "
        f"at most {MAX_PROGRAMME_ROWS} (each row is a point of the glide's solve)"
    )


@pytest.mark.parametrize(
    ("table", "message"),
    [
        (
            'mass = {distribution = "normal", mean = 90}',
            "uncertainty.mass in {path}: Normal needs mean, std (optionally high, low); missing std",
        ),
        (
            'bogus = "normal:0:1"',
            "uncertainty.bogus in {path}: 'bogus' is not a parameter that can vary; known: ",
        ),
        ('wind_x = "normal:0:1"\nwind-x = "normal:0:2"', "uncertainty.wind-x in {path}: is 'wind_x' again"),
    ],
    ids=["optional-bounds", "unknown-key", "twice"],
)
def test_an_uncertainty_table_is_named_by_its_key_and_file(table, message, tmp_path, capsys, monkeypatch):
    no_solve(monkeypatch)
    path = tmp_path / "u.toml"
    path.write_text(f"[uncertainty]\n{table}\n")
    line = refused(["dispersion", "--scenario", str(path)], capsys)
    assert line.startswith("paratrooper: error: " + message.format(path=path))


# --- one pole rule, one heading rule ---------------------------------------------------------

POLE_CASES = [
    (["plan", "--target-at", "89.9999", "0", "--heading", "0"], "--target-at"),
    (["guide", "--open-at", "90", "0", "--heading", "0", "--open-altitude", "500", "--target", "10", "0"], "--open-at"),
    (["simulate", "--exit", "89.5", "0", "--heading", "0"], "--exit"),
    (["dispersion", "--exit", "-90", "0", "--heading", "0", "--vary", "mass=uniform:70:90"], "--exit"),
    (
        [
            "guide",
            "--scenario",
            str(ROOT / "examples" / "glide.toml"),
            "--exit",
            "-89.1",
            "0",
            "--heading",
            "0",
            "--target",
            "0",
            "0",
        ],
        "--exit",
    ),
]


@pytest.mark.parametrize(("argv", "option"), POLE_CASES, ids=[a[0] + " " + o for a, o in POLE_CASES])
def test_near_a_pole_every_subcommand_refuses_by_the_same_rule(argv, option, capsys, monkeypatch):
    no_solve(monkeypatch)
    latitude = argv[argv.index(option) + 1]
    assert refused(argv, capsys) == (
        f"paratrooper: error: {option} latitude: must be a latitude from -89 to 89 [degrees]: "
        f"a true track has no meaning at a pole, got {float(latitude)!r}"
    )


HEADING_CASES = [
    ["plan", "--target-at", "45", "7", "--heading", "-10"],
    ["simulate", "--exit", "45", "7", "--heading", "-10"],
    ["dispersion", "--exit", "45", "7", "--heading", "-10", "--vary", "mass=uniform:70:90"],
    ["guide", "--open-at", "45", "7", "--heading", "-10", "--open-altitude", "500", "--target", "10", "0"],
    ["simulate", "--wind-table", str(ROOT / "examples" / "sounding.csv"), "--heading", "-10"],
]


@pytest.mark.parametrize("argv", HEADING_CASES, ids=[" ".join(a[:2]) for a in HEADING_CASES])
def test_every_subcommand_takes_a_heading_by_the_same_rule(argv, capsys, monkeypatch):
    no_solve(monkeypatch)
    line = refused(argv, capsys)
    assert line == "paratrooper: error: --heading: must be a finite number >= 0 and <= 360 [degrees], got -10.0"


def test_the_plan_library_refuses_a_target_near_a_pole():
    from paratrooper import REPORT_JUMP
    from paratrooper.io.geo import GeoPoint
    from paratrooper.planning.plan import plan_drop

    with pytest.raises(ParameterError, match="target latitude: must be a latitude from -89 to 89"):
        plan_drop(REPORT_JUMP, GeoPoint(89.5, 0.0), 30.0)


# --- docs and options agree ------------------------------------------------------------------


def test_a_polar_wind_with_a_heading_runs_off_the_map(capsys, tmp_path):
    argv = [
        "dispersion",
        "--drag-law",
        "vector",
        "--vary",
        "wind-speed=normal:5:1",
        "--vary",
        "wind-direction=uniform:0:360",
        "--heading",
        "30",
        "--samples",
        "2",
        "--workers",
        "1",
        "--seed",
        "1",
        "--quiet",
        "--json",
        str(tmp_path / "f.json"),
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert f"wrote {tmp_path / 'f.json'}" in out
    assert json.loads((tmp_path / "f.json").read_text())["statistics"]["counts"]["ok"] == 2


def test_a_polar_wind_over_a_scenarios_heading_names_the_vary_not_the_heading(capsys, monkeypatch):
    no_solve(monkeypatch)
    argv = ["dispersion", "--scenario", str(WINDY), "--vary", "wind-speed=normal:5:1"]
    argv += ["--vary", "wind-direction=uniform:0:360"]
    line = refused(argv, capsys)
    assert "--heading is needed" not in line
    assert line == (
        "paratrooper: error: --vary wind-speed=normal:5:1: wind-speed replaces the jump's wind table (the scenario): "
        "vary wind-scale and wind-turn for the table's speed and direction error instead"
    )


# --- progress without a terminal -------------------------------------------------------------


def test_progress_off_a_terminal_is_a_line_every_interval(capsys):
    bar = ProgressLines(100, "sample", "dispersion", interval=0.0)
    bar.update(25)
    bar.update(25)
    bar.close()
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("paratrooper: dispersion: 25 of 100 samples (25.0 %), ")
    assert lines[1].startswith("paratrooper: dispersion: 50 of 100 samples (50.0 %), ")
    assert " s left" in lines[1]


def test_a_short_run_prints_no_progress_line(capsys):
    bar = ProgressLines(100, "sample", "dispersion")  # 5 s between lines
    bar.update(100)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("quiet", [True, False])
def test_a_dispersion_announces_every_file_and_quiet_silences_progress(quiet, tmp_path, capsys, monkeypatch):
    import paratrooper.cli.options as options

    monkeypatch.setattr(options, "PROGRESS_INTERVAL", 0.0)
    csv, data = tmp_path / "s.csv", tmp_path / "f.json"
    argv = ["dispersion", "--vary", "mass=uniform:70:90", "--samples", "3", "--workers", "1", "--seed", "2"]
    argv += ["--csv", str(csv), "--json", str(data)] + (["--quiet"] if quiet else [])
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert f"wrote {csv}\n" in captured.out
    assert f"wrote {data}\n" in captured.out
    progress = [line for line in captured.err.splitlines() if line.startswith("paratrooper: dispersion: ")]
    assert (progress == []) is quiet
    assert captured.err.replace("\n".join(progress), "").strip() == ""


@pytest.mark.slow  # over 3 s on one core
def test_the_reachable_area_reports_each_direction_done(monkeypatch):
    from paratrooper.gekko.guide import Flight, reachable_area
    from paratrooper.physics.glide import PRESETS

    seen: list[int] = []
    reachable_area(Flight.opening(PRESETS["ram-air"], 150.0), 4, workers=1, progress=seen.append)
    assert seen == [1, 2, 3, 4]


def test_files_written_to_the_standard_output_are_not_announced(capsys):
    from paratrooper.cli.options import announce

    announce("-")
    announce(None)
    announce(Path("a.json"))
    assert capsys.readouterr().out == "wrote a.json\n"


def test_an_output_folder_that_cannot_be_made_is_named(tmp_path):
    from paratrooper.io.files import make_folder

    blocker = tmp_path / "file"  # a file where its parent folder should be
    blocker.write_text("")
    with pytest.raises(OutputError) as info:
        make_folder(blocker / "figures", "--figures")
    assert info.value.parameter == "--figures"
    assert info.value.message == f"cannot make {shown(blocker / 'figures')}: Not a directory"


def _proc_refuses_a_folder_as_missing() -> bool:
    """Whether making a folder in /proc fails as if /proc did not exist (Linux, as root: access() says yes)."""
    try:
        os.mkdir("/proc/paratrooper-probe")
    except FileNotFoundError:
        return Path("/proc").is_dir() and os.access("/proc", os.W_OK | os.X_OK)
    except OSError:
        return False
    os.rmdir("/proc/paratrooper-probe")
    return False


PROC_REFUSES = pytest.mark.skipif(not _proc_refuses_a_folder_as_missing(), reason="needs /proc refusing as root")


@PROC_REFUSES
def test_an_output_folder_whose_existing_parent_refuses_it_is_not_said_to_be_missing():
    # measured before: "its folder '/proc' does not exist", though /proc exists: it holds no new folder
    from paratrooper.io.files import make_folder

    with pytest.raises(OutputError) as info:
        make_folder("/proc/paratrooper-figures", "folder")
    assert info.value.message == "cannot make '/proc/paratrooper-figures': its folder '/proc' cannot hold a new folder"


@PROC_REFUSES
def test_a_checked_output_folder_whose_existing_parent_refuses_it_says_so():
    # measured before: "No such file or directory", the system's word for what is there
    from paratrooper.io.files import check_folder

    with pytest.raises(ParameterError) as info:
        check_folder("--figures", "/proc/paratrooper-figures", (), {})
    assert info.value.message == "cannot make '/proc/paratrooper-figures': its folder '/proc' cannot hold a new folder"
