"""Stop signals that land where Python drops exceptions, that come while a local Dask cluster starts, or that
come after the last output was written."""

from __future__ import annotations

import gc
import signal
import sys
import time

import pytest

from paratrooper.gekko import interrupts


class _StoppedInDel:
    """An object whose ``__del__`` takes a SIGINT: Python drops what a ``__del__`` raises."""

    def __del__(self) -> None:
        signal.raise_signal(signal.SIGINT)
        time.sleep(0.01)  # the handler runs here, inside __del__


def _stop_in_gc_callback(phase: str, info: dict) -> None:
    if phase == "start" and _stop_in_gc_callback in gc.callbacks:
        gc.callbacks.remove(_stop_in_gc_callback)  # once: the collector also runs after the block
        signal.raise_signal(signal.SIGTERM)
        time.sleep(0.01)


def _run_stopped_in_del() -> None:
    with interrupts.stop_signals():
        _StoppedInDel()  # dropped at once
        time.sleep(2.0)  # the stop, sent again, wakes the sleep


def _run_with(body, statuses: list[int]) -> None:
    """`body()` in a stop_signals block, the block's exit status put in `statuses`."""
    with interrupts.stop_signals():
        try:
            body()
        finally:
            statuses.append(interrupts.exit_status())


def test_a_stop_that_lands_in_a_del_method_still_stops_the_run():
    with pytest.raises(KeyboardInterrupt):
        _run_stopped_in_del()


def test_a_stop_that_lands_in_a_del_method_prints_nothing(capfd):
    with pytest.raises(KeyboardInterrupt):
        _run_stopped_in_del()
    assert capfd.readouterr().err == ""


def test_a_stop_that_lands_in_a_garbage_collectors_callback_keeps_its_signal():
    # Dask's distributed has a garbage collector's callback, where a Ctrl-C was printed as a traceback
    statuses: list[int] = []
    gc.callbacks.append(_stop_in_gc_callback)
    try:
        with pytest.raises(KeyboardInterrupt):
            _run_with(lambda: (gc.collect(), time.sleep(2.0)), statuses)
    finally:
        if _stop_in_gc_callback in gc.callbacks:
            gc.callbacks.remove(_stop_in_gc_callback)
    assert statuses == [128 + signal.SIGTERM]


def _other_unraisable() -> None:
    class Failing:
        def __del__(self) -> None:
            raise ValueError("not a stop")

    Failing()


def test_another_dropped_exception_goes_to_the_hook_found(monkeypatch):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", lambda unraisable: seen.append(unraisable.exc_type))
    with interrupts.stop_signals():
        _other_unraisable()
    assert seen == [ValueError]


def test_the_unraisable_hook_is_put_back_on_leaving(monkeypatch):
    def hook(unraisable):
        return None

    monkeypatch.setattr(sys, "unraisablehook", hook)
    with interrupts.stop_signals(), interrupts.stop_signals():
        pass
    assert sys.unraisablehook is hook


@pytest.mark.slow
def test_a_stop_while_a_local_cluster_starts_stops_the_run(tmp_path, monkeypatch):
    # a SIGTERM while the cluster's processes started was dropped: the run went on to the end with status 0
    import argparse
    import os
    import threading

    distributed = pytest.importorskip("distributed")
    from paratrooper.cli.cluster import cluster_executor

    real = distributed.LocalCluster

    def starting(*args, **kwargs):
        threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGTERM)).start()  # while the workers start
        return real(*args, **kwargs)

    monkeypatch.setattr(distributed, "LocalCluster", starting)
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    statuses: list[int] = []

    def run() -> None:
        with cluster_executor(argparse.Namespace(dask_local=1, dask_scheduler=None)):
            time.sleep(30.0)  # a stop lost would sleep it out

    with pytest.raises(KeyboardInterrupt):
        _run_with(run, statuses)
    assert statuses == [128 + signal.SIGTERM]


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--fidelity", "fast", "--json", "-"],
        [
            "dispersion",
            "--samples",
            "2",
            "--fidelity",
            "fast",
            "--vary",
            "mass=normal:80:5",
            "--seed",
            "1",
            "--json",
            "-",
        ],
    ],
    ids=["simulate", "dispersion"],
)
@pytest.mark.parametrize("closed", ["none", "read-only"])
def test_a_closed_standard_error_leaves_the_output_on_the_standard_output_alone(
    capsys, monkeypatch, tmp_path, argv, closed
):
    # measured before (2>&-): the report printed into the JSON on the standard output, and a dispersion's progress
    # ended in "internal error: AttributeError: 'NoneType' object has no attribute 'isatty'"; behind pyenv's shim
    # (descriptor 2 its script, read-only) every output to '-' came back empty, exit status 1
    import json

    from paratrooper.cli.main import main

    (tmp_path / "script").write_text("#!/bin/sh\n")
    found = None if closed == "none" else open(tmp_path / "script", encoding="utf-8")
    monkeypatch.setattr(sys, "stderr", found)
    try:
        assert main(argv) == 0
        assert sys.stderr is found  # as it was found
    finally:
        if found is not None:
            found.close()
    json.loads(capsys.readouterr().out)


class _Full:
    """A standard error that refuses every write, as /dev/full does."""

    def write(self, text):
        raise OSError(28, "No space left on device")

    def flush(self):
        raise OSError(28, "No space left on device")

    def isatty(self):
        return False


@pytest.mark.parametrize(
    ("argv", "status"), [(["simulate", "--fidelity", "fast", "--json", "-"], 0), (["simulate", "--mass", "-1"], 2)]
)
def test_a_standard_error_that_refuses_writes_leaves_the_run_its_output_and_status(capsys, monkeypatch, argv, status):
    # measured before (2>/dev/full): "cannot write the standard output: No space left on device", exit status 1,
    # and no JSON on the standard output; a refusal's status 2 became 1
    import json

    from paratrooper.cli.main import main

    full = _Full()
    monkeypatch.setattr(sys, "stderr", full)
    assert main(argv) == status
    assert sys.stderr is full  # as it was found
    out = capsys.readouterr().out
    if status == 0:
        json.loads(out)
