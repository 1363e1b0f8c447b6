"""Shared test setup: the Agg backend, and a check that no GEKKO run folder is left behind."""

from __future__ import annotations

import os
import signal
import tempfile
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")


def pytest_configure(config):
    # A shell starts a background job (`pytest &`) with Ctrl-C ignored, and every process the tests
    # start would inherit that: the tests of Ctrl-C need it delivered, as a terminal delivers it.
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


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


@pytest.fixture(autouse=True)
def gekko_tmp(tmp_path_factory, monkeypatch):
    """Give every test its own temp folder and fail it if a GEKKO run folder is left there.

    GEKKO makes its run folder with :func:`tempfile.mkdtemp` in
    :func:`tempfile.gettempdir`, so pointing ``tempfile.tempdir`` at a fresh
    folder catches every folder the package (or the test) leaves behind.
    """
    folder = tmp_path_factory.mktemp("gekko")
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
