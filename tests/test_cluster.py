"""Monte Carlo on a Dask cluster from the command line: ``--dask-scheduler`` and ``--dask-local``.

The reference of every comparison is the same command run on this machine's
thread pool: a cluster must give the same files, byte for byte. The slow
tests start real clusters of worker processes, kill a worker in the middle
of a 2,000-sample dispersion and take the scheduler away under a run.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from paratrooper.errors import ParameterError
from tests.optional import Lazy, needs

from .conftest import ROOT

pytestmark = needs("distributed")
distributed = Lazy("distributed")

#: A dispersion whose samples all land (a wind needs the vector drag law), at fast fidelity.
DISPERSION = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:2", "--seed", "7", "--quiet"]


def _env(tmp: Path) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), TMPDIR=str(tmp), MPLBACKEND="Agg")
    env.pop("PARATROOPER_DEBUG", None)
    return env


def _paratrooper(args: list[str], tmp: Path, **kwargs) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "paratrooper", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=_env(tmp),
        cwd=tmp,
        start_new_session=True,  # a signal for the run reaches its workers too, as at a terminal
        **kwargs,
    )


def _rows(path: Path) -> int:
    """Whole rows of a CSV being written (its header left out)."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return 0
    return max(0, text.count("\n") - 1)


def _wait_rows(path: Path, rows: int, proc: subprocess.Popen, limit: float = 600.0) -> None:
    started = time.monotonic()
    while _rows(path) < rows:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - started < limit
        time.sleep(0.2)


def test_a_cluster_option_without_dask_names_the_extra(tmp_path, monkeypatch, capsys):
    """Without ``distributed`` installed: one line naming the extra, exit 2, before any work and no file."""
    monkeypatch.setitem(sys.modules, "distributed", None)  # what an import finds when it is not installed
    monkeypatch.chdir(tmp_path)
    for option in (["--dask-local", "2"], ["--dask-scheduler", "tcp://127.0.0.1:8786"]):
        status = main([*DISPERSION, "--samples", "3", "--csv", "s.csv", *option])
        err = capsys.readouterr().err.strip().splitlines()
        assert status == 2
        assert len(err) == 1
        assert f"{option[0]}: needs Dask" in err[0]
        assert "pip install 'paratrooper[dask]'" in err[0]
        assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([*DISPERSION, "--dask-local", "0"], "--dask-local: must be a whole number of worker processes from 1 to 512"),
        ([*DISPERSION, "--dask-local", "2", "--workers", "2"], "--workers: sets this machine's threads"),
        ([*DISPERSION, "--dask-scheduler", ""], "--dask-scheduler: must be a scheduler's address"),
        # no scheduler has these: refused at once, not after Dask's 10-s connect timeout
        ([*DISPERSION, "--dask-scheduler", "tcp://256.1.1.1:1"], "--dask-scheduler: must be a scheduler's address"),
        ([*DISPERSION, "--dask-scheduler", "tcp://10.0.0.1:70000"], "--dask-scheduler: must be a scheduler's address"),
        ([*DISPERSION, "--dask-scheduler", "10.0.0.1:0"], "--dask-scheduler: must be a scheduler's address"),
        # an internal error: urlsplit's ValueError of a bracket left open, and an IPv6 address that is none
        ([*DISPERSION, "--dask-scheduler", "tcp://[::1"], "--dask-scheduler: must be a scheduler's address"),
        ([*DISPERSION, "--dask-scheduler", "tcp://[zz]:8786"], "--dask-scheduler: must be a scheduler's address"),
        # Dask's "ValueError: missing port number", and "not enough values to unpack" for an in-process address
        ([*DISPERSION, "--dask-scheduler", "notaurl"], "--dask-scheduler: needs the scheduler's port too"),
        ([*DISPERSION, "--dask-scheduler", "inproc://x"], "--dask-scheduler: needs the scheduler's port too"),
        (
            ["plan", "--target-at", "45", "7", "--heading", "90", "--dask-local", "2"],
            "no Monte Carlo or reachable area",
        ),
        (["guide", "--open-altitude", "800", "--target", "100", "0", "--dask-local", "1"], "give --reachable-area N"),
    ],
)
def test_cluster_options_are_checked_before_any_work(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert message in err[0]


def test_dispersion_on_a_scheduler_gives_the_files_of_one_machine(tmp_path, capsys):
    """``--dask-scheduler``: the CSV and the JSON byte for byte those of the thread pool (an in-process cluster)."""
    one = [*DISPERSION, "--samples", "3", "--csv", str(tmp_path / "one.csv"), "--json", str(tmp_path / "one.json")]
    assert main(one) == 0
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=None
    ) as cluster:
        files = ["--csv", str(tmp_path / "dask.csv"), "--json", str(tmp_path / "dask.json")]
        status = main([*DISPERSION, "--samples", "3", *files, "--dask-scheduler", cluster.scheduler_address])
        ran = cluster.scheduler.task_prefixes["run_sample"].state_counts["memory"]
    assert status == 0
    assert ran == 3  # the samples ran on the cluster's workers
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "one.csv").read_bytes()
    assert (tmp_path / "dask.json").read_bytes() == (tmp_path / "one.json").read_bytes()
    assert "wrote" in capsys.readouterr().out


def test_a_refused_scheduler_is_one_line_at_once_and_no_file(tmp_path, monkeypatch, capsys):
    # Dask retries a refused connection: "OSError: Timed out trying to connect ... after 10 s"
    from paratrooper.cli import cluster

    # a timeout far beyond any machine's slowness: "at once" is well before it, as Dask's retries would reach it
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 30.0)
    monkeypatch.chdir(tmp_path)
    start = time.monotonic()
    status = main([*DISPERSION, "--samples", "3", "--csv", "s.csv", "--dask-scheduler", "tcp://127.0.0.1:1"])
    took = time.monotonic() - start
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert err == [
        "paratrooper: error: --dask-scheduler: no Dask scheduler answered at 'tcp://127.0.0.1:1': connection refused"
    ]
    assert took < 15.0  # measured 0.3 s on an idle machine, 2.1 s on a busy one
    assert list(tmp_path.iterdir()) == []


def test_a_host_that_is_not_known_is_said_in_words(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    address = "tcp://scheduler.invalid:8786"  # a name no resolver knows (RFC 6761)
    assert main([*DISPERSION, "--samples", "3", "--dask-scheduler", address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"paratrooper: error: --dask-scheduler: cannot reach a Dask scheduler at {address!r}: "
        "no host is known as 'scheduler.invalid'"
    ]


def test_dasks_errors_are_said_without_their_class_names(capsys):
    assert main([*DISPERSION, "--samples", "3", "--dask-scheduler", "foo://host:1"]) == 2
    err = capsys.readouterr().err
    assert "unknown address scheme 'foo'" in err
    assert "Error" not in err  # "ValueError: unknown address scheme"


def test_a_scheme_whose_backend_is_not_installed_is_said_so(capsys):
    # measured before: "Can't instantiate abstract class UCXConnector with abstract method connect"
    pytest.importorskip("distributed")
    from distributed.comm.registry import get_backend

    try:
        get_backend("ucx").get_connector()
    except TypeError:
        pass
    else:
        pytest.skip("this machine's Dask connects by ucx://")
    assert main([*DISPERSION, "--samples", "3", "--dask-scheduler", "ucx://127.0.0.1:1"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: error: --dask-scheduler: cannot reach a Dask scheduler at 'ucx://127.0.0.1:1': Dask cannot "
        "connect by ucx:// on this machine (its support is not installed); give a tcp://HOST:PORT address"
    ]


def test_a_failure_in_words_is_the_systems_reason_of_its_cause():
    from paratrooper.cli.cluster import _in_words

    try:
        try:
            raise ConnectionRefusedError(111, "Connection refused")
        except ConnectionRefusedError as refused:
            raise OSError("Timed out trying to connect to tcp://127.0.0.1:1 after 10 s") from refused
    except OSError as dasks:
        said = _in_words(dasks)
    assert said == "connection refused"


def test_a_failure_with_no_text_is_said_by_its_kind():
    from concurrent.futures import CancelledError

    from paratrooper.cli.cluster import _in_words

    assert _in_words(CancelledError()) == "its work was cancelled"


class _Server:
    """A local TCP server that takes connections and either never answers or answers as an HTTP proxy does."""

    def __init__(self, answer: bytes | None) -> None:
        import socket
        import threading

        self.socket = socket.socket()
        self.socket.bind(("127.0.0.1", 0))
        self.socket.listen(5)
        self.port = self.socket.getsockname()[1]
        self.answer = answer
        self.held: list = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self) -> None:
        while True:
            try:
                connection, _ = self.socket.accept()
            except OSError:  # closed
                return
            if self.answer is None:
                self.held.append(connection)  # open, silent
                continue
            try:
                connection.recv(4096)
                connection.sendall(self.answer)
            except OSError:
                pass
            connection.close()

    def close(self) -> None:
        for connection in self.held:
            connection.close()
        self.socket.close()


@pytest.mark.parametrize(
    ("answer", "said"),
    [
        # it held the run for minutes without a word
        (None, "no Dask scheduler answered at 'tcp://127.0.0.1:{port}' within 0.5 s"),
        # its reply was decoded as a 3-EiB message: "MemoryError: Unable to allocate 3.07 EiB"
        (
            b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n",
            "the server at 'tcp://127.0.0.1:{port}' answered, but not as a Dask scheduler",
        ),
    ],
)
def test_a_server_that_is_no_dask_scheduler_is_one_line_in_time(answer, said, tmp_path, monkeypatch, capsys):
    from paratrooper.cli import cluster

    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    monkeypatch.chdir(tmp_path)
    server = _Server(answer)
    try:
        start = time.monotonic()
        argv = [*DISPERSION, "--samples", "3", "--csv", "s.csv", "--dask-scheduler", f"tcp://127.0.0.1:{server.port}"]
        status = main(argv)
        took = time.monotonic() - start
    finally:
        server.close()
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1
    assert err[0].startswith("paratrooper: error: --dask-scheduler: " + said.format(port=server.port))
    assert took < 10.0  # the timeout and its 2-s grace, with room for a loaded machine
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("scheme", ["tcp", "foo"])
def test_a_client_that_failed_to_start_is_not_left_for_a_later_collection(scheme, tmp_path, monkeypatch):
    # measured before: the failed client, left in a reference cycle, was collected during a later main's connect,
    # in the thread starting that client's event loop; its __del__ waited for the lock that start held, and the
    # second connect said "no Dask scheduler answered" after its timeout
    import gc

    import distributed

    from paratrooper.cli import cluster

    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    monkeypatch.chdir(tmp_path)
    server = _Server(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
    address = f"{scheme}://127.0.0.1:{server.port}"
    try:
        assert main([*DISPERSION, "--samples", "3", "--dask-scheduler", address]) == 2
    finally:
        server.close()
    # no gc.collect() here: what is asked is that none is left for one
    left = [o for o in gc.get_objects() if isinstance(o, distributed.Client) and o._start_arg == address]
    assert left == []


def test_a_client_the_command_line_makes_is_not_the_processs_default(monkeypatch):
    # measured before: a client left connecting to a silent address set Dask's scheduler to "dask.distributed"
    # for the whole process, and every later xarray computation failed ("no Client active")
    import distributed

    from paratrooper.cli import cluster

    made = []

    class Recorded:
        def __init__(self, *args, **kwargs):
            made.append(kwargs)
            raise OSError(111, "Connection refused")

    monkeypatch.setattr(distributed, "Client", Recorded)
    monkeypatch.setattr(cluster, "_reachable", lambda address: None)
    with pytest.raises(ParameterError):
        cluster._connect(distributed, "--dask-scheduler", "tcp://127.0.0.1:1")
    assert made == [{"timeout": cluster.CONNECT_TIMEOUT, "set_as_default": False}]


def _blocked_stop_signals() -> list[str]:
    """In a worker: the stop signals blocked in the thread that runs a sample."""
    from paratrooper.gekko.interrupts import STOP_SIGNALS

    return sorted(signal.Signals(n).name for n in signal.pthread_sigmask(signal.SIG_BLOCK, ()) & STOP_SIGNALS)


def _print_stray() -> None:
    print("stray line of a worker", flush=True)


def _local(workers: int):
    import argparse

    from paratrooper.cli.cluster import cluster_executor

    return cluster_executor(argparse.Namespace(dask_local=workers, dask_scheduler=None))


def test_a_local_worker_runs_its_samples_with_no_stop_signal_blocked(tmp_path, monkeypatch):
    # a blocked stop is held while ignored: one that came between the fork of an apm and its new session killed it
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    with _local(1) as executor:
        blocked = executor.submit(_blocked_stop_signals).result()
    assert blocked == []


def test_what_a_local_worker_prints_is_not_the_commands_output(tmp_path, monkeypatch, capfd):
    # GEKKO prints "Error: 'results.json' not found" for a failed solve: a worker's print reached the command's stdout
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    with _local(1) as executor:
        executor.submit(_print_stray).result()
    assert "stray" not in capfd.readouterr().out


# --- real clusters of processes (slow) -------------------------------------------------------------


@pytest.mark.slow
def test_dask_local_gives_the_files_of_one_machine(tmp_path):
    """``--dask-local 2`` (worker processes) on dispersion, plan and guide: the same files as the thread pool."""
    runs = {
        "dispersion": [*DISPERSION, "--samples", "8", "--csv", "{}.csv", "--json", "{}.json"],
        "plan": [
            *("plan", "--target-at", "45", "7", "--heading", "90", "--drag-law", "vector", "--dz-radius", "300"),
            *("--vary", "wind-x=normal:0:1", "--samples", "8", "--seed", "1", "--quiet", "--json", "{}.json"),
        ],
        "guide": [
            *("guide", "--canopy", "mc6", "--open-altitude", "400", "--wind-x", "3", "--reachable-area", "3"),
            *("--quiet", "--json", "{}.json"),
        ],
    }
    for name, argv in runs.items():
        outputs = {}
        for side, extra in (("one", []), ("dask", ["--dask-local", "2"])):
            proc = _paratrooper([a.format(f"{name}-{side}") for a in argv] + extra, tmp_path)
            out, err = proc.communicate(timeout=600)
            assert proc.returncode == 0, err
            outputs[side] = {p.suffix: p.read_bytes() for p in tmp_path.glob(f"{name}-{side}.*")}
        assert outputs["dask"] == outputs["one"], name
        assert outputs["one"]
    leftovers = [p.name for p in tmp_path.iterdir() if not p.name.startswith(tuple(runs))]
    assert leftovers == []  # no scratch folder of the workers, no GEKKO folder


def _workers(pid: int) -> list:
    """The Dask worker processes under a run (its children's children that are Python, not apm)."""
    import psutil

    found = []
    for child in psutil.Process(pid).children(recursive=True):
        try:
            line = " ".join(child.cmdline())
        except psutil.Error:
            continue
        if "spawn_main" in line:  # not the resource tracker, not apm
            found.append(child)
    return found


@pytest.mark.slow
def test_a_worker_killed_mid_run_loses_no_sample(tmp_path):
    """2,000 samples on ``--dask-local 2``; a worker killed at sample 500: every sample ran, the same CSV."""
    n = 2000
    argv = [*DISPERSION, "--samples", str(n)]
    one = _paratrooper([*argv, "--csv", "one.csv", "--json", "one.json"], tmp_path)
    proc = _paratrooper([*argv, "--csv", "dask.csv", "--json", "dask.json", "--dask-local", "2"], tmp_path)
    _wait_rows(tmp_path / "dask.csv", 500, proc)
    workers = _workers(proc.pid)
    assert len(workers) == 2
    workers[0].send_signal(signal.SIGKILL)
    out, err = proc.communicate(timeout=1800)
    one.communicate(timeout=1800)
    assert one.returncode == 0
    assert proc.returncode == 0, err
    assert _rows(tmp_path / "dask.csv") == n
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "one.csv").read_bytes()
    assert (tmp_path / "dask.json").read_bytes() == (tmp_path / "one.json").read_bytes()
    assert json.loads((tmp_path / "dask.json").read_text())["complete"] is True


@pytest.mark.slow
def test_a_scheduler_that_goes_away_leaves_the_samples_done_marked_incomplete(tmp_path):
    """The scheduler killed under a run: exit 1 in one line; the CSV holds the samples taken, the JSON says incomplete."""
    n = 60
    argv = [*DISPERSION, "--samples", str(n)]
    one = _paratrooper([*argv, "--csv", "one.csv"], tmp_path)
    file = tmp_path / "scheduler.json"
    env = _env(tmp_path)
    common = {"env": env, "cwd": tmp_path, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler_argv = ["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
    scheduler = subprocess.Popen([sys.executable, "-m", *scheduler_argv, "--scheduler-file", str(file)], **common)
    worker = None
    try:
        while not file.exists() or not file.read_text().strip():
            assert scheduler.poll() is None
            time.sleep(0.1)
        address = json.loads(file.read_text())["address"]
        worker_argv = ["distributed.cli.dask_worker", address, "--nthreads", "1", "--nworkers", "2", "--no-dashboard"]
        worker = subprocess.Popen(
            [sys.executable, "-m", *worker_argv, "--local-directory", str(tmp_path / "scratch")], **common
        )
        proc = _paratrooper([*argv, "--csv", "dask.csv", "--json", "dask.json", "--dask-scheduler", address], tmp_path)
        _wait_rows(tmp_path / "dask.csv", 10, proc)
        scheduler.kill()
        out, err = proc.communicate(timeout=300)
    finally:
        scheduler.kill()
        scheduler.wait()
        if worker is not None:
            worker.terminate()
            worker.wait(timeout=60)
    one.communicate(timeout=600)
    lines = err.strip().splitlines()
    assert proc.returncode == 1, err
    assert len(lines) == 1, err
    assert "the samples' executor failed after" in lines[0]
    assert "they are in dask.csv (dask.json says 'complete': false)" in lines[0]
    kept = (tmp_path / "dask.csv").read_text().splitlines(keepends=True)
    assert 10 <= len(kept) - 1 < n
    assert kept == (tmp_path / "one.csv").read_text().splitlines(keepends=True)[: len(kept)]  # the same rows
    data = json.loads((tmp_path / "dask.json").read_text())
    assert data["complete"] is False
    assert data["statistics"]["samples"] == len(kept) - 1


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["ctrl-c", "sigterm", "sighup"])
def test_a_stop_of_a_local_cluster_stops_in_one_line_and_leaves_no_process(tmp_path, sig, hangup_delivered):
    # SIGTERM and SIGHUP to the group (timeout, a hang-up) killed the workers mid-solve: their GEKKO folders were
    # left, and the resource tracker killed by SIGHUP printed a traceback for every semaphore
    import psutil

    # under nohup a hang-up would be ignored, as it should be
    proc = _paratrooper(
        [*DISPERSION, "--samples", "400", "--csv", "s.csv", "--dask-local", "2"], tmp_path, preexec_fn=hangup_delivered
    )
    _wait_rows(tmp_path / "s.csv", 5, proc)
    family = [proc.pid, *(c.pid for c in psutil.Process(proc.pid).children(recursive=True))]
    os.killpg(proc.pid, sig)  # as a terminal's Ctrl-C or hang-up, or timeout's kill: to the run and its workers
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + sig, err
    assert err.strip().splitlines()[-1].startswith("paratrooper: interrupted after")
    assert len(err.strip().splitlines()) == 1, err
    assert _rows(tmp_path / "s.csv") >= 5
    time.sleep(2.0)
    alive = [p for p in family if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE]
    assert alive == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]


def _ignore_hangups() -> None:
    signal.signal(signal.SIGHUP, signal.SIG_IGN)  # as nohup runs a command


@pytest.mark.slow
def test_stops_sent_to_the_group_all_along_kill_no_solve_of_a_worker(tmp_path):
    # a SIGHUP to the group that came between the fork of a worker's apm and its new session killed the apm:
    # every sample failed and GEKKO printed "Error: 'results.json' not found" on stdout for each
    argv = [*DISPERSION, "--samples", "20", "--csv", "s.csv", "--dask-local", "2"]
    proc = _paratrooper(argv, tmp_path, preexec_fn=_ignore_hangups)  # the run itself goes on
    while proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGHUP)
        time.sleep(0.002)
    out, err = proc.communicate(timeout=120)
    with open(tmp_path / "s.csv", newline="") as file:
        statuses = [row["status"] for row in csv.DictReader(file)]
    assert proc.returncode == 0, err
    assert "results.json" not in out
    assert statuses == ["ok"] * 20


class _Client:
    """A stand-in for a Dask client: only its status, which the watch reads."""

    status = "running"


def test_a_watched_executor_gives_dask_futures_outcomes_as_they_come():
    from concurrent.futures import ThreadPoolExecutor

    from paratrooper.cli.cluster import _Watched

    with ThreadPoolExecutor(2) as pool:
        watched = _Watched(_Client(), pool, grace=0.2)
        try:
            assert watched.submit(pow, 2, 10).result(timeout=10) == 1024
            with pytest.raises(ZeroDivisionError):
                watched.submit(divmod, 1, 0).result(timeout=10)
        finally:
            watched.stop()


def test_a_sample_never_resolved_after_the_scheduler_went_away_is_cancelled():
    # measured before: 2 runs in 9 under load waited for ever on a sample's result once the scheduler was
    # killed, the client reconnecting and that one future never resolved
    import threading
    from concurrent.futures import CancelledError, ThreadPoolExecutor

    from paratrooper.cli.cluster import _Watched

    never = threading.Event()
    client = _Client()
    with ThreadPoolExecutor(1) as pool:
        watched = _Watched(client, pool, grace=0.5)
        try:
            stuck = watched.submit(never.wait)
            client.status = "connecting"
            started = time.monotonic()
            with pytest.raises(CancelledError):
                stuck.result(timeout=30)
            assert time.monotonic() - started < 10.0
        finally:
            never.set()
            watched.stop()


def test_a_client_that_reconnects_in_time_loses_no_sample():
    import threading
    from concurrent.futures import ThreadPoolExecutor

    from paratrooper.cli.cluster import _Watched

    release = threading.Event()
    client = _Client()
    with ThreadPoolExecutor(1) as pool:
        watched = _Watched(client, pool, grace=5.0)
        try:
            slow = watched.submit(lambda: release.wait(30) and 42)
            client.status = "connecting"
            time.sleep(1.0)  # two looks of the watch, within its grace
            client.status = "running"
            release.set()
            assert slow.result(timeout=30) == 42
        finally:
            release.set()
            watched.stop()


def test_a_future_cancelled_twice_is_no_error_of_the_watch():
    # measured before: the watch's thread died with "RuntimeError: Future in unexpected state" (a traceback
    # on stderr) cancelling a future that Dask's outcome had cancelled already
    from concurrent.futures import CancelledError, Future

    from paratrooper.cli.cluster import _Watched

    future: Future = Future()
    _Watched._cancel(future)
    _Watched._cancel(future)
    with pytest.raises(CancelledError):
        future.result(timeout=1)


def test_a_tls_address_without_dasks_tls_settings_is_said_so(capsys):
    # measured before: blamed on Dask's support for tls:// not being installed; TLS is built in, unconfigured
    import socket

    pytest.importorskip("distributed")
    with socket.socket() as listening:
        listening.bind(("127.0.0.1", 0))
        listening.listen()
        address = f"tls://127.0.0.1:{listening.getsockname()[1]}"
        assert main([*DISPERSION, "--samples", "3", "--dask-scheduler", address]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"paratrooper: error: --dask-scheduler: cannot reach a Dask scheduler at {address!r}: TLS is not configured "
        "(Dask's distributed.comm.tls settings: the certificates and keys); give them, or a tcp://HOST:PORT address"
    ]


def test_a_scheduler_without_workers_is_said_once_and_its_samples_run_when_one_joins(tmp_path, capsys):
    # measured before: the run waited without a word, its progress lines alone showing no sample done
    one = [*DISPERSION, "--samples", "2", "--csv", str(tmp_path / "one.csv")]
    assert main(one) == 0
    capsys.readouterr()
    with distributed.LocalCluster(
        n_workers=0, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=None
    ) as cluster:
        joins = threading.Timer(1.0, cluster.scale, args=(1,))
        joins.start()
        try:
            argv = [*DISPERSION, "--samples", "2", "--csv", str(tmp_path / "dask.csv")]
            status = main([*argv, "--dask-scheduler", cluster.scheduler_address])
        finally:
            joins.join()
    err = capsys.readouterr().err.splitlines()
    assert status == 0
    said = [line for line in err if "no workers" in line]
    assert said == [
        f"paratrooper: the Dask scheduler at {cluster.scheduler_address!r} has no workers yet: the samples wait "
        "until one joins"
    ]
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "one.csv").read_bytes()
