"""Fuzzing the command line: extreme, non-finite and hostile numbers and paths.

Whatever it is given, a run ends within its time limit with exit status 0, 1
or 2; a failure is one short line on stderr, never a traceback; it leaves no
partial file and nothing in its temporary folder. The in-process test checks
the options alone (no solve) over many examples; the subprocess test runs
the whole command over a few (``PARATROOPER_FUZZ_EXAMPLES``, default 20).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import importlib
import io
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paratrooper import Jump, ParameterError
from paratrooper.cli.main import build_parser
from paratrooper.cli.options import JUMP_OPTIONS, jump_from_args, whole_option
from paratrooper.validation import LIMITS

from .conftest import ROOT

#: Texts that are not numbers, or are numbers no parser should take at face value.
HOSTILE = [
    "inf",
    "-inf",
    "nan",
    "-nan",
    "Infinity",
    "1e308",
    "-1e308",
    "1e999",
    "1e-300",
    "-1e-300",
    "0",
    "-0",
    "",
    " ",
    "0x10",
    "1_000",
    "--",
    "١٢",
    "5e4",
    "1e-9",
    "$(reboot)",
    "9" * 400,
]
#: Realistic ranges to run the solver over (the table's ends are sampled too).
TYPICAL = {
    "altitude": (1000.0, 9000.0),
    "aircraft-speed": (0.0, 120.0),
    "mass": (40.0, 200.0),
    "gravity": (9.7, 9.9),
    "drag-freefall": (0.1, 0.8),
    "drag-open": (3.0, 40.0),
    "deploy-time": (1.0, 80.0),
    "deploy-altitude": (300.0, 3000.0),
    "aad-altitude": (200.0, 1000.0),
    "ground-elevation": (-400.0, 500.0),
    "wind-x": (-20.0, 20.0),
    "wind-z": (-20.0, 20.0),
}
NUMERIC = [*JUMP_OPTIONS, "duration", "fill-time", "output-step", "max-time", "max-iter"]


def number_text(option: str) -> st.SearchStrategy[str]:
    limit = LIMITS.get(option.replace("-", "_"))
    choices = [st.sampled_from(HOSTILE), st.floats(allow_nan=True, allow_infinity=True).map(repr)]
    if limit is not None:
        choices.append(st.sampled_from([repr(limit.low), repr(limit.high), repr(limit.high * 1.5 + 1)]))
    if option in ("duration", "fill-time"):
        choices.append(st.just("ground" if option == "duration" else "auto"))
    if option in TYPICAL:
        low, high = TYPICAL[option]
        choices += [st.floats(low, high).map(lambda v: f"{v:.6g}")] * 3
    return st.one_of(choices)


@functools.cache
def _parser() -> argparse.ArgumentParser:
    """The command line's parser, built once: parsing changes nothing in it, and each build takes 9 ms."""
    return build_parser()


def options(draw, count: int, names: list[str] = NUMERIC) -> list[str]:
    args: list[str] = []
    for option in draw(st.lists(st.sampled_from(names), max_size=count, unique=True)):
        args += [f"--{option}", draw(number_text(option))]
    return args


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_any_option_value_gives_a_jump_or_one_clear_error(data):
    """The options alone (no solve): a jump, an argparse exit 2, or a one-line ParameterError."""
    argv = ["simulate", *options(data.draw, 4)]
    if data.draw(st.booleans()):
        argv += ["--drag-law", "vector"]
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            args = _parser().parse_args(argv)
        except SystemExit as stop:
            code = stop.code
        else:
            code = None
    if code is not None:
        assert code == 2
        assert len(err.getvalue().strip().splitlines()) == 1, err.getvalue()
        return
    message = None
    try:
        jump = jump_from_args(args)
    except ParameterError as exc:
        message = str(exc)
    if message is not None:
        assert "\n" not in message
        assert len(message) < 400
        return
    assert isinstance(jump, Jump)


class Reached(BaseException):
    """Raised in place of a solve: the options passed every check made before work begins."""


#: Where each subcommand starts its work; the in-process fuzz stops there.
SOLVERS = (
    ("paratrooper.gekko.simulation", "simulate"),
    ("paratrooper.planning.dispersion", "run_dispersion"),
    ("paratrooper.planning.plan", "plan_drop"),
    ("paratrooper.gekko.guide", "guide"),
    ("paratrooper.gekko.guide", "reachable_area"),
    ("paratrooper.logs.fit", "fit_freefall"),
    ("paratrooper.logs.phases", "find_phases"),  # track's and fit's work, once the log is read
)
#: A real log (tests/data/README.md), copied as log.csv, and the least each subcommand needs.
LOG = ROOT / "tests" / "data" / "skyderby-loen-jump.CSV"
REQUIRED = {
    "simulate": ["simulate"],
    "dispersion": ["dispersion", "--vary", "mass=normal:80:5"],
    "plan": ["plan", "--target-at", "51.0", "7.0", "--heading", "90"],
    "plan-dz": [
        "plan",
        "--target-at",
        "51.0",
        "7.0",
        "--heading",
        "90",
        "--dz-radius",
        "500",
        "--vary",
        "mass=normal:80:5",
    ],
    "guide": ["guide", "--open-altitude", "800", "--target", "100", "0"],
    "guide-geo": [
        "guide",
        "--open-altitude",
        "800",
        "--open-at",
        "45.0",
        "7.0",
        "--heading",
        "90",
        "--target-at",
        "45.001",
        "7.001",
    ],
    "guide-jump": ["guide", "--scenario", str(ROOT / "examples" / "glide.toml"), "--target", "100", "0"],
    "track": ["track", "log.csv"],
    "fit": ["fit", "log.csv"],
}
#: Options that name an input file: it is never written.
INPUTS = ("--scenario", "--wind-table", "--dz-polygon", "--heading-programme")
#: Output and input paths a user or a script might give, hostile ones included.
PATHS = ["o.json", "same.out", "/dev/null", "folder", "missing/o.csv", "a" * 300, "input.toml", "link.toml"]
PATHS += ["/proc/o.csv", "", "empty.csv", "/dev/zero", "log.csv"]


def _subcommand(name: str) -> argparse.ArgumentParser:
    parser = build_parser()
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[name]


def _options(name: str) -> tuple[list[argparse.Action], list[argparse.Action]]:
    """The subcommand's numeric options and its path options, read from its parser."""
    numbers, paths = [], []
    for action in _subcommand(name)._actions:
        if not action.option_strings or action.type is None or action.choices is not None:
            continue
        (paths if action.type is Path else numbers).append(action)
    return numbers, paths


@st.composite
def subcommand_argv(draw, name: str, exclude: tuple[str, ...] = ()) -> list[str]:
    numbers, paths = _options(REQUIRED[name][0])
    numbers = [a for a in numbers if a.required or a.option_strings[-1] not in exclude]
    argv = list(REQUIRED[name])
    chosen = draw(st.lists(st.sampled_from(numbers), max_size=4, unique_by=lambda a: a.dest))
    for action in chosen + [a for a in numbers if a.required and a not in chosen]:
        option = action.option_strings[-1]
        count = action.nargs if isinstance(action.nargs, int) else 1
        argv += [option, *(draw(number_text(option.removeprefix("--"))) for _ in range(count))]
    for action in draw(st.lists(st.sampled_from(paths), max_size=2, unique_by=lambda a: a.dest)) if paths else []:
        argv += [action.option_strings[-1], draw(st.sampled_from(PATHS))]
    return argv


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: (p.read_bytes() if p.is_file() else b"") for p in folder.iterdir()}


@pytest.mark.parametrize("name", sorted(REQUIRED))
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_every_subcommand_checks_its_numbers_and_paths_before_any_work(name, data):
    """Options and paths of every subcommand (no solve): exit 2 in one line, or the work starts; nothing written."""
    _check_subcommand(name, data.draw(subcommand_argv(name)))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(REQUIRED))
@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_OPTIONS", "300")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(data=st.data())
def test_every_subcommand_checks_many_numbers_and_paths_before_any_work(name, data):
    """The same over many more examples (``PARATROOPER_FUZZ_OPTIONS``, default 300 per subcommand)."""
    _check_subcommand(name, data.draw(subcommand_argv(name)))


def _check_subcommand(name: str, argv: list[str], folder: Path | None = None, files: dict | None = None) -> None:
    with tempfile.TemporaryDirectory() as cwd:
        _check_in(name, argv, Path(cwd) if folder is None else folder, files or {})


def _check_in(name: str, argv: list[str], folder: Path, files: dict) -> None:
    from paratrooper.cli.main import main

    with pytest.MonkeyPatch.context() as patch:
        _setup(folder)
        for file, text in files.items():
            (folder / file).write_text(text, encoding="utf-8", errors="surrogateescape")
        before = _files(folder)
        patch.chdir(folder)
        for module, function in SOLVERS:

            def reached(*args, **kwargs):
                raise Reached

            patch.setattr(importlib.import_module(module), function, reached)
        out, err = io.StringIO(), io.StringIO()
        status = None
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv)
            except SystemExit as stop:  # argparse: a malformed number or option
                status = stop.code
            except Reached:
                pass
        lines = err.getvalue().strip().splitlines()
        if status is None:  # the work began: nothing is written yet
            assert _files(folder) == before, argv
            return
        assert status in (0, 1, 2, 130), (argv, err.getvalue())
        if status != 0:
            assert len(lines) == 1, (argv, err.getvalue())
            assert len(lines[0]) <= 500, argv
            assert "internal error" not in lines[0], (argv, lines[0])
            assert _files(folder) == before, argv  # no partial file, no input touched
        inputs = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a in INPUTS]
        inputs += ["log.csv"] if name in ("track", "fit") else []
        for path in inputs:  # an input is never written over
            if before.get(path):
                assert (folder / path).read_bytes() == before[path], argv


#: TOML values a hostile or careless scenario file may hold.
TOML_VALUES = ["inf", "-inf", "nan", "1e308", "-1e308", "1e-300", "0", "-1", "true", '"x"', '""', "[1, 2]", "{a = 1}"]
TOML_VALUES += [
    '"/dev/zero"',
    '"missing.csv"',
    '"input.toml"',
    '"log.csv"',
    '"auto"',
    '"ground"',
    "1979-05-27",
    '"' + "x" * 400 + '"',
]


@st.composite
def scenario_text(draw) -> str:
    from paratrooper import REPORT_JUMP

    keys = [k for k in REPORT_JUMP.to_dict() if k != "numerics"] + ["unknown_key"]
    lines = []
    for key in draw(st.lists(st.sampled_from(keys), max_size=4, unique=True)):
        lines.append(f"{key} = {draw(st.sampled_from(TOML_VALUES))}")
    if draw(st.booleans()):
        field = draw(st.sampled_from(["fidelity", "output_step", "max_time", "max_iter", "other"]))
        lines.append(f"numerics = {{{field} = {draw(st.sampled_from(TOML_VALUES))}}}")
    if draw(st.integers(0, 4)) == 0:
        lines.insert(0, draw(st.sampled_from(["\ufeff", "[[", "= 1", "\x00", "mass = 80\nmass = 81"])))
    for table in draw(st.lists(st.sampled_from(sorted(TABLES)), max_size=2, unique=True)):
        lines += ["", *draw(TABLES[table])]
    return "\n".join(lines) + "\n"


def _table(draw, keys: list[str], values: list[str] = TOML_VALUES, inline: bool = False) -> list[str]:
    chosen = draw(st.lists(st.sampled_from(keys), max_size=4, unique=True))
    pairs = [f"{k} = {draw(st.sampled_from(values))}" for k in chosen]
    return [", ".join(pairs)] if inline else pairs


DISTRIBUTION_KEYS = ["distribution", "mean", "std", "low", "high", "values", "other"]
DISTRIBUTION_VALUES = [*TOML_VALUES, '"normal"', '"uniform"', '"choice"', "80.0", "5.0", "[1.0, 2.0]", "[]"]


@st.composite
def _uncertainty_table(draw) -> list[str]:
    from paratrooper.planning.uncertainty import VARIABLE

    lines = ["[uncertainty]"]
    for name in draw(st.lists(st.sampled_from([*VARIABLE, "wind-x", "unknown"]), max_size=3, unique=True)):
        if draw(st.booleans()):
            lines.append(f'{name} = "{draw(st.sampled_from(STRINGS)).split("=", 1)[-1]}"')
        else:
            spec = _table(draw, DISTRIBUTION_KEYS, DISTRIBUTION_VALUES, inline=True)[0]
            lines.append(f"{name} = {{{spec}}}")
    return lines


@st.composite
def _weather_table(draw) -> list[str]:
    values = [*TOML_VALUES, '"sounding.txt"', '"2020-02-22T12:00Z"', "1", "-1"]
    return ["[weather]", *_table(draw, ["file", "time", "member", "other"], values)]


@st.composite
def _groups_table(draw) -> list[str]:
    lines = []
    for _ in range(draw(st.integers(1, 2))):
        values = [*TOML_VALUES, '"belly"', '"wingsuit"', '"tandem"', "4", "1000.0", "85.0"]
        lines += ["[[groups]]", *_table(draw, ["name", "kind", "jumpers", "opening_altitude", "mass", "other"], values)]
    return lines


@st.composite
def _glide_table(draw) -> list[str]:
    values = [*TOML_VALUES, '"mc6"', '"ram-air"', "[[0.0, 0.0], [10.0, 180.0]]", "[[0.0]]", "12.0", "0.5"]
    return [
        "[glide_canopy]",
        *_table(draw, ["preset", "airspeed", "glide_ratio", "heading_programme", "other"], values),
    ]


#: The scenario file's tables, each drawn with hostile and plausible values.
TABLES = {
    "uncertainty": _uncertainty_table(),
    "weather": _weather_table(),
    "groups": _groups_table(),
    "glide_canopy": _glide_table(),
}


@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_SCENARIOS", "40")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(text=scenario_text(), command=st.sampled_from(["simulate", "dispersion", "plan", "plan-dz", "guide"]))
def test_any_scenario_file_gives_a_run_or_one_clear_error(text, command):
    """Hostile scenario contents and tables (no solve): exit 2 in one line, or the work starts.

    ``PARATROOPER_FUZZ_SCENARIOS`` examples (default 40).
    """
    with tempfile.TemporaryDirectory() as cwd:
        Path(cwd, "s.toml").write_text(text, encoding="utf-8", errors="surrogateescape")
        shutil.copy(ROOT / "tests" / "data" / "wyoming-sounding.txt", Path(cwd, "sounding.txt"))
        argv = [*REQUIRED[command], "--scenario", "s.toml"]
        if command == "guide":
            argv = ["guide", "--scenario", "s.toml", "--target", "100", "0"]
        _check_subcommand(command.split("-")[0], argv, folder=Path(cwd))


#: Cells and lines a hostile or careless wind table may hold.
CELLS = ["0", "1", "-1", "5000", "6000", "1e308", "-1e308", "inf", "nan", "", " ", "x", "1,5", "0x10", "1e-300"]
HEADERS = ["altitude,wind_x,wind_z", "altitude,speed,direction", "ALTITUDE, WIND_X ,wind_z", "a,b,c", "", "altitude"]


@st.composite
def wind_table_text(draw) -> str:
    if draw(st.booleans()):  # a valid table with one cell changed, so that many examples reach the work
        header = draw(st.sampled_from(HEADERS[:2]))
        rows = [["0", "1", "0"], ["1000", "3", "90"], ["6000", "5", "180"]]
        rows[draw(st.integers(0, 2))][draw(st.integers(0, 2))] = draw(st.sampled_from(CELLS))
        lines = [header, *(",".join(r) for r in rows)]
    else:
        lines = [draw(st.sampled_from(HEADERS))]
        for _ in range(draw(st.integers(0, 6))):
            cells = draw(st.lists(st.sampled_from(CELLS), min_size=1, max_size=4))
            lines.append(",".join(cells))
    if draw(st.integers(0, 4)) == 0:
        lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(["# note", "\ufeff", "\x00", "a" * 5000])))
    return "\n".join(lines) + "\n"


@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_SCENARIOS", "40")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    text=wind_table_text(),
    command=st.sampled_from(["simulate", "plan", "guide"]),
    heading=st.sampled_from([[], ["--heading", "90"]]),
)
def test_any_wind_table_file_gives_a_run_or_one_clear_error(text, command, heading):
    """Hostile wind tables (no solve): exit 2 in one line, or the work starts."""
    with tempfile.TemporaryDirectory() as cwd:
        Path(cwd, "w.csv").write_text(text, encoding="utf-8", errors="surrogateescape")
        argv = [*REQUIRED[command], "--wind-table", "w.csv", "--drag-law", "vector"]
        if command == "guide":
            argv = [*argv[:-2], "--open-altitude", "800", *heading]  # a canopy's wind has no drag law
        elif command == "simulate":
            argv += heading
        _check_subcommand(command, argv, folder=Path(cwd))


LOG_CELLS = ["0", "-1", "1e308", "-1e308", "inf", "nan", "", "x", "91", "-181", "2017-06-05T08:02:19.40Z", "99:99"]


@st.composite
def log_text(draw) -> str:
    """A real log's header and first rows, some cells and lines changed."""
    lines = LOG.read_text(encoding="utf-8").splitlines()[:60]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        cells = lines[i].split(",")
        cells[draw(st.integers(0, len(cells) - 1))] = draw(st.sampled_from(LOG_CELLS))
        lines[i] = ",".join(cells)
    if draw(st.integers(0, 3)) == 0:
        lines.insert(
            draw(st.integers(0, len(lines))), draw(st.sampled_from(["", "\ufeff", "\x00", "a" * 5000, "$FLYS,1"]))
        )
    if draw(st.integers(0, 5)) == 0:
        lines = lines[: draw(st.integers(0, 3))]
    return "\n".join(lines) + "\n"


@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_SCENARIOS", "40")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(text=log_text(), command=st.sampled_from(["track", "fit"]))
def test_any_log_file_gives_a_reading_or_one_clear_error(text, command):
    """Hostile logs (read, not analysed): exit 2 in one line, or the work starts."""
    with tempfile.TemporaryDirectory() as cwd:
        _check_subcommand(command, [command, "hostile.csv"], folder=Path(cwd), files={"hostile.csv": text})


SCENARIO = "mass = 85.0\n"


#: Options the whole-run fuzz leaves alone: its own time limit, and counts that are valid but
#: make a run long by design (a million samples, 720 guided flights).
LONG = ("--max-time", "--samples", "--workers", "--reachable-area", "--jumpers")


@st.composite
def command(draw):
    names = ["simulate", "simulate", "dispersion", "plan", "plan-dz", "guide", "guide-geo", "track", "fit"]
    name = draw(st.sampled_from(names))
    if name != "simulate":
        argv = draw(subcommand_argv(name, exclude=LONG))
        return [*argv, "--samples", "3"] if name in ("dispersion", "plan-dz") else argv
    # the time limit is the test's own (below), not fuzzed
    argv = ["simulate", *options(draw, 3, [o for o in NUMERIC if o != "max-time"])]
    if draw(st.booleans()):
        argv += ["--drag-law", "vector"]
    if draw(st.integers(0, 3)) == 0:
        argv += ["--fidelity", draw(st.sampled_from(["fast", "report", "accurate"]))]
    if draw(st.booleans()):
        argv += ["--scenario", "input.toml"]
    paths = ["o.csv", "o.json", "same.out", "-", "/dev/null", "folder", "missing/o.csv", "a" * 300, "input.toml"]
    paths += ["link.toml", "/proc/o.csv", ""]
    for option in ("--csv", "--json"):
        if draw(st.booleans()):
            argv += [option, draw(st.sampled_from(paths))]
    return argv


def _setup(folder: Path) -> set[str]:
    (folder / "input.toml").write_text(SCENARIO)
    (folder / "folder").mkdir()
    (folder / "link.toml").symlink_to(folder / "input.toml")
    (folder / "empty.csv").write_text("")
    shutil.copy(LOG, folder / "log.csv")
    shutil.copy(ROOT / "examples" / "load.toml", folder / "load.toml")
    shutil.copy(ROOT / "tests" / "data" / "wyoming-sounding.txt", folder / "sounding.txt")
    shutil.copy(ROOT / "tests" / "data" / "era5-euroc-excerpt.nc", folder / "era5.nc")
    return {p.name for p in folder.iterdir()}


@pytest.mark.slow
@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_EXAMPLES", "20")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(argv=command())
def test_the_command_line_ends_cleanly_whatever_it_is_given(argv):
    limit = 30.0  # seconds per solve
    with tempfile.TemporaryDirectory() as cwd, tempfile.TemporaryDirectory() as tmp:
        folder = Path(cwd)
        before = _setup(folder)
        contents = _files(folder)
        env = dict(os.environ, TMPDIR=tmp, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
        env.pop("PARATROOPER_DEBUG", None)
        started = time.monotonic()
        limits = [] if argv[0] == "track" else ["--max-time", str(limit)]  # track solves nothing
        proc = subprocess.run(
            [sys.executable, "-m", "paratrooper", *argv, *limits],
            capture_output=True,
            text=True,
            env=env,
            cwd=cwd,
            timeout=600,
        )
        elapsed = time.monotonic() - started
        assert proc.returncode in (0, 1, 2), (argv, proc.stderr[-2000:])
        assert "Traceback" not in proc.stderr, (argv, proc.stderr[-2000:])
        assert "internal error" not in proc.stderr, (argv, proc.stderr[-2000:])
        after = {p.name for p in folder.iterdir()}
        if proc.returncode != 0:
            lines = proc.stderr.strip().splitlines()
            assert len(lines) == 1, (argv, proc.stderr)
            assert len(lines[0]) <= 500, (argv, proc.stderr)
            assert after == before, (argv, after - before)  # no partial file, nothing touched
        else:
            assert not [n for n in after - before if n.startswith(".")], (argv, after)  # no temporary file
        inputs = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a in INPUTS]
        for path in [*inputs, *(["log.csv"] if argv[0] in ("track", "fit") else [])]:
            if contents.get(path):  # an input is never written over
                assert (folder / path).read_bytes() == contents[path], argv
        assert os.listdir(tmp) == [], (argv, os.listdir(tmp))
        assert elapsed < 600


# --- every option of every subcommand, in process ----------------------------------------------------

#: What a string option (a time, a distribution, an address, a word) may be given: hostile and plausible.
STRINGS = [
    "", " ", "x", "-", "--", "all", "none", "auto", "ground", "1h", "30min", "0s", "-1h", "1e308h", "0", "-1",
    "nan", "inf", "2020-02-22T06:00Z", "2020-02-22T18:00", "2020-13-45T99:00Z", "1979-05-27", "mass=normal:80:5",
    "mass=uniform:1e-300:1e308", "wind-x=normal:0:inf", "mass=choice:", "mass=", "=", "mass=normal:80:5:90:70",
    "wind-speed=uniform:0:10", "wind-direction=uniform:0:360", "member=choice:1:2", "tcp://127.0.0.1:1",
    "a" * 300, "\x00", "é°²", "$(reboot)", "../x", "/dev/full", "mc6", "ram-air",
]  # fmt: skip
#: The least each subcommand needs, for the every-option fuzz (the files are made by _setup).
EVERY = {
    **REQUIRED,
    "plan-groups": ["plan", "--groups", "load.toml", "--target-at", "45.0", "7.0"],
    "guide-area": ["guide", "--open-altitude", "600", "--reachable-area", "3"],
    "dispersion-geo": ["dispersion", "--vary", "mass=normal:80:5", "--exit", "45.0", "7.0", "--heading", "90"],
    "weather": ["weather", "sounding.txt"],
    "weather-nc": ["weather", "era5.nc", "--at", "39.5", "-8.5", "--time", "2022-10-14T12:00Z"],
    "weather-point": ["weather", "sounding.txt", "--at", "46.8", "6.9", "--time", "2020-02-22T12:00Z"],
    "size": ["size"],
}
#: A progress line of a long run off a terminal (every few seconds, before any error).
PROGRESS_LINE = re.compile(r"^paratrooper: [\w ]+: \d+( of \d+ \w+ \(| %)")
#: The Dask entry points: reaching a cluster is where a run's work begins.
CLUSTERS = (("distributed", "Client"), ("distributed", "LocalCluster"))


def _value(action: argparse.Action) -> st.SearchStrategy[str]:
    """Texts for one value of `action`: its choices and hostile words, numbers, paths or strings."""
    option = action.option_strings[-1].removeprefix("--")
    if action.choices is not None:  # mostly a valid choice, so that the run goes on to its other options
        valid = st.sampled_from([str(c) for c in action.choices])
        return st.one_of(valid, valid, valid, st.sampled_from(STRINGS))
    if action.type is Path:
        return st.sampled_from(
            [*PATHS, "input.toml", "load.toml", "sounding.txt", "era5.nc", "-", "o.geojson", "o.png"]
        )
    if action.type is None or action.type is str:
        return st.one_of(st.sampled_from(STRINGS), st.text(max_size=12))
    if action.type in (int, whole_option):  # counts, seeds, members: mostly small whole numbers
        return st.one_of(st.integers(-3, 40).map(str), st.integers(-3, 40).map(str), number_text(option))
    plausible = st.floats(-1e4, 1e4, allow_nan=False).map(lambda v: f"{v:.6g}")
    return st.one_of(plausible, st.floats(0.0, 100.0).map(lambda v: f"{v:.4g}"), number_text(option))


def _count(draw, action: argparse.Action) -> int:
    if isinstance(action.nargs, int):
        return action.nargs
    if action.nargs in ("+", "*"):
        return draw(st.integers(1 if action.nargs == "+" else 0, 3))
    if action.nargs == "?":
        return draw(st.integers(0, 1))
    return 1


@st.composite
def every_option_argv(draw, name: str, exclude: tuple[str, ...] = ()) -> list[str]:
    """The subcommand's least argv and up to five of its options, any kind, with values of their kind."""
    actions = [
        a
        for a in _subcommand(EVERY[name][0])._actions
        if a.option_strings
        and not isinstance(a, (argparse._HelpAction, argparse._VersionAction))
        and a.option_strings[-1] not in exclude
    ]
    argv = list(EVERY[name])
    for action in draw(st.lists(st.sampled_from(actions), max_size=5, unique_by=lambda a: a.dest)):
        argv.append(action.option_strings[-1])
        if action.nargs != 0:  # not a flag
            argv += [draw(_value(action)) for _ in range(_count(draw, action))]
    return argv


def _check_every(argv: list[str], solve: bool = False) -> None:
    """`argv` in process, clusters (and unless `solve`, solvers) stubbed: a clean end or the work begun, nothing left."""
    with tempfile.TemporaryDirectory() as cwd, tempfile.TemporaryDirectory() as tmp:
        folder = Path(cwd)
        with pytest.MonkeyPatch.context() as patch:
            _setup(folder)
            before = _files(folder)
            patch.chdir(folder)
            patch.setattr(tempfile, "tempdir", tmp)  # GEKKO's and any other temporary folder, watched
            for module, function in CLUSTERS if solve else SOLVERS + CLUSTERS:

                def reached(*args, **kwargs):
                    raise Reached

                with contextlib.suppress(ImportError):
                    patch.setattr(importlib.import_module(module), function, reached)
            out, err = io.StringIO(), io.StringIO()
            status = None
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    status = main_in_process(argv)
                except SystemExit as stop:  # argparse: a malformed value or option
                    status = stop.code
                except Reached:
                    pass
            text = err.getvalue()
            assert "Traceback" not in text, (argv, text)
            if status is None:  # the work began: nothing written yet
                assert _files(folder) == before, argv
            else:
                assert status in (0, 1, 2, 130), (argv, text)
                if status != 0:
                    lines = [line for line in text.strip().splitlines() if not PROGRESS_LINE.match(line)]
                    assert len(lines) == 1, (argv, text)
                    assert len(lines[0]) <= 500, argv
                    assert "internal error" not in lines[0], (argv, lines[0])
                    assert _files(folder) == before, argv  # nothing written, no input touched
            named = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a in (*INPUTS, "--groups")]
            positional = [argv[1]] if argv[0] in ("track", "fit", "weather") else []
            for name in [*named, *positional]:  # an input is never written over
                if before.get(name):
                    assert (folder / name).read_bytes() == before[name], (argv, name)
        assert os.listdir(tmp) == [], (argv, os.listdir(tmp))


def main_in_process(argv: list[str]) -> int:
    from paratrooper.cli.main import main

    return main(argv)


@pytest.mark.parametrize("name", sorted(EVERY))
@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_every_option_of_every_subcommand_ends_cleanly(name, data):
    """Any option of any kind (numbers, words, choices, paths, flags), in process: a clean end or the work begun."""
    _check_every(data.draw(every_option_argv(name)))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EVERY))
@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_OPTIONS", "300")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(data=st.data())
def test_every_option_of_every_subcommand_ends_cleanly_many_times(name, data):
    """The same over many more examples (``PARATROOPER_FUZZ_OPTIONS``, default 300 per subcommand)."""
    _check_every(data.draw(every_option_argv(name)))


#: Options the in-process whole runs leave alone: counts that make a run long by design, the solve's
#: time limit (the test's own), and a local cluster (a second of start for each example).
WHOLE_RUN_EXCLUDED = (*LONG, "--dask-local", "--times", "--fidelity")


#: Subcommands whose whole runs take a second or two: the default suite's whole runs.
QUICK = ("simulate", "dispersion", "plan", "size", "track", "weather", "weather-point")


@st.composite
def whole_run_argv(draw, names: tuple[str, ...] = tuple(sorted(EVERY))) -> list[str]:
    """A subcommand of `names` with any of its options, made short: a few samples, fast fidelity."""
    name = draw(st.sampled_from(names))
    argv = draw(every_option_argv(name, exclude=WHOLE_RUN_EXCLUDED))
    options = {a.option_strings[-1] for a in _subcommand(EVERY[name][0])._actions if a.option_strings}
    for option, value in (("--samples", "3"), ("--fidelity", "fast"), ("--max-time", "20")):
        if option in options and option not in argv:
            argv += [option, value]
    return argv


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(argv=whole_run_argv(QUICK))
def test_whole_runs_in_process_end_cleanly(argv):
    """Any subcommand and options run to their end in process (solves included): 0, 1, 2 or 130, nothing left."""
    _check_every(argv, solve=True)


@pytest.mark.slow
@settings(
    max_examples=int(os.environ.get("PARATROOPER_FUZZ_EXAMPLES", "20")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(argv=whole_run_argv())
def test_many_whole_runs_in_process_end_cleanly(argv):
    """The same over more examples (``PARATROOPER_FUZZ_EXAMPLES``, default 20)."""
    _check_every(argv, solve=True)
