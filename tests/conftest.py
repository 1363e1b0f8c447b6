"""Shared test setup: the Agg backend, and a check that no GEKKO run folder is left behind."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

# One BLAS thread for the suite and every process it starts, as the command line keeps: OpenBLAS's
# threads wait for work by spinning, and on two cores a worker's spinning thread takes the other's time.
# Set before numpy is loaded (it reads it once), in the process that starts the workers too.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib
import pytest

from tests.shared import FOLDER_VARIABLE

matplotlib.use("Agg")

# pytest keeps each test module with its asserts rewritten as bytecode in __pycache__, but not where
# PYTHONDONTWRITEBYTECODE is set (as on these machines): each worker then rewrote the asserts of every
# module again, 10 s of its 17-s collection. The suite's processes write bytecode; those it starts
# keep the environment's choice.
sys.dont_write_bytecode = False


def pytest_configure(config):
    # The run's first process makes the folder of results its workers share (tests/shared.py); they
    # inherit its path, and it removes the folder when the run ends.
    if FOLDER_VARIABLE not in os.environ:
        _remove_dead_runs_folders()
        config._shared_folder = tempfile.mkdtemp(prefix=f"paratrooper-tests-{os.getpid()}-")
        os.environ[FOLDER_VARIABLE] = config._shared_folder
    # A shell starts a background job (`pytest &`) with Ctrl-C ignored, and every process the tests
    # start would inherit that: the tests of Ctrl-C need it delivered, as a terminal delivers it.
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def _remove_dead_runs_folders() -> None:
    """Remove the shared folders of runs whose first process is gone (killed: its unconfigure never ran)."""
    for folder in Path(tempfile.gettempdir()).glob("paratrooper-tests-*-*"):
        pid = folder.name.split("-")[2]
        if not pid.isdigit():
            continue
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            shutil.rmtree(folder, ignore_errors=True)
        except PermissionError:  # another user's live process
            pass


def pytest_unconfigure(config):
    folder = getattr(config, "_shared_folder", None)
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)
        del os.environ[FOLDER_VARIABLE]


ROOT = Path(__file__).resolve().parent.parent


def _hangup_default() -> None:
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


@pytest.fixture
def hangup_delivered():
    """A ``preexec_fn`` giving a process the tests start SIGHUP's default disposition.

    A suite run under ``nohup`` starts every process with SIGHUP ignored,
    and the command line keeps an ignored hang-up ignored, as it should: the
    tests of a hang-up need it delivered, as a terminal's is.
    """
    return _hangup_default


#: The session's folder of the tests' own temp folders (:func:`gekko_tmp`).
_GEKKO_BASE: Path | None = None


@pytest.fixture(autouse=True)
def gekko_tmp(tmp_path_factory, monkeypatch):
    """Give every test its own temp folder and fail it if a GEKKO run folder is left there.

    GEKKO makes its run folder with :func:`tempfile.mkdtemp` in
    :func:`tempfile.gettempdir`, so pointing ``tempfile.tempdir`` at a fresh
    folder catches every folder the package (or the test) leaves behind.
    """
    # a folder of its own under one made once a session: tmp_path_factory.mktemp scans its numbered folders and
    # takes a lock for each, two thirds of the fixture's cost, over the suite's five thousand tests
    global _GEKKO_BASE
    if _GEKKO_BASE is None:
        _GEKKO_BASE = tmp_path_factory.mktemp("gekko")
    folder = Path(tempfile.mkdtemp(dir=_GEKKO_BASE))
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    yield folder
    left = [p.name for p in folder.iterdir() if "gk_model" in p.name]
    assert not left, f"GEKKO run folders left behind: {left}"


@pytest.fixture
def subprocess_env(gekko_tmp):
    """Environment for running the CLI in a subprocess, with its temp folder checked too."""
    env = dict(os.environ)
    env["TMPDIR"] = str(gekko_tmp)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.fixture
def cli(tmp_path, monkeypatch, capfd):
    """Run the command line in this process, in `tmp_path`, as a subprocess would: its status and what it printed.

    A subprocess costs a new interpreter's start and the package's import
    (0.6-0.8 s) for what ``main`` decides in milliseconds; the tests of
    the process itself (its exit, signals, a script) start one.
    """
    from paratrooper.cli.main import main

    monkeypatch.chdir(tmp_path)

    def run(args):
        capfd.readouterr()
        try:
            status = main([str(a) for a in args])
        except SystemExit as stop:  # argparse's own exit, which ends a process with its code
            status = stop.code if isinstance(stop.code, int) else 1
        out, err = capfd.readouterr()
        return subprocess.CompletedProcess(args, status, out, err)

    return run
