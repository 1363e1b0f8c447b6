"""``--dask-scheduler ADDRESS`` and ``--dask-local N``: a Monte Carlo's solves on a Dask cluster.

``dispersion``, ``plan`` (its drop-zone probabilities and reachable area)
and ``guide --reachable-area`` run their solves through a
:class:`concurrent.futures.Executor`; these options make it a Dask client's
(``Client.get_executor()``), as a Python caller would pass it. The samples
are drawn in this process and taken back in order, so the result is the
same, byte for byte, as on one machine. Dask (``distributed``) is the
optional extra :data:`EXTRA`, imported only when an option asks for it.

Only these options open a connection: to the scheduler the user names, or,
for ``--dask-local``, between this process and the worker processes it
starts, on the loopback interface (127.0.0.1) only.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import logging
import os
import signal
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Callable, Iterator
from concurrent.futures import CancelledError, Executor, Future, InvalidStateError
from typing import Any

from paratrooper.cli.options import whole_option
from paratrooper.errors import ExecutorError, MachineError, ParameterError, SolveError, files_exhausted
from paratrooper.validation import shown

#: The optional extra that installs Dask's ``distributed``.
EXTRA = "dask"
#: Most worker processes ``--dask-local`` starts on one machine.
MAX_LOCAL_WORKERS = 512
#: Seconds to wait for the scheduler of ``--dask-scheduler`` to answer.
CONNECT_TIMEOUT = 10.0
#: Seconds to wait for the client and a local cluster to close.
CLOSE_TIMEOUT = 10.0


def add_cluster_options(parser: argparse.ArgumentParser, what: str) -> None:
    """``--dask-scheduler ADDRESS`` or ``--dask-local N`` (one of them), for the solves of `what`."""
    group = parser.add_argument_group(f"on a Dask cluster (the optional extra paratrooper[{EXTRA}])")
    which = group.add_mutually_exclusive_group()
    which.add_argument(
        "--dask-scheduler",
        metavar="ADDRESS",
        help=f"run {what} on the Dask cluster of this scheduler (tcp://HOST:PORT); the same seeded result "
        "as on this machine",
    )
    which.add_argument(
        "--dask-local",
        type=whole_option,
        metavar="N",
        help=f"run {what} on a Dask cluster of N worker processes on this machine",
    )


def wanted(args: argparse.Namespace) -> str | None:
    """The cluster option given (``--dask-scheduler`` or ``--dask-local``), or None."""
    if getattr(args, "dask_scheduler", None) is not None:
        return "--dask-scheduler"
    if getattr(args, "dask_local", None) is not None:
        return "--dask-local"
    return None


def check_cluster(args: argparse.Namespace, applies: bool = True, needs: str = "") -> None:
    """Refuse a cluster option before any work: its value, ``--workers`` beside it, or the missing extra.

    `applies` says whether the run has solves to spread; if not, `needs`
    says what would give it some.
    """
    option = wanted(args)
    if option is None:
        return
    if not applies:
        raise ParameterError(option, f"there is no Monte Carlo or reachable area to run on a cluster: {needs}")
    if option == "--dask-local" and not 1 <= args.dask_local <= MAX_LOCAL_WORKERS:
        raise ParameterError(
            option,
            f"must be a whole number of worker processes from 1 to {MAX_LOCAL_WORKERS}, got {shown(args.dask_local)}",
        )
    if option == "--dask-scheduler":
        address = args.dask_scheduler
        if not address.strip() or len(address) > 300 or not address.isprintable() or " " in address.strip():
            raise ParameterError(option, f"must be a scheduler's address such as tcp://HOST:8786, got {address[:80]!r}")
        _check_address(option, address.strip())
    if getattr(args, "workers", None) is not None:
        raise ParameterError("--workers", f"sets this machine's threads: with {option} the cluster's workers run it")
    if importlib.util.find_spec("distributed") is None:
        raise ParameterError(option, f"needs Dask: install the optional extra, pip install 'paratrooper[{EXTRA}]'")


def _check_address(option: str, address: str) -> None:
    """Refuse an address no scheduler can have (no port, a port outside 1 to 65535, a dotted IPv4 that is none).

    Dask would try some for its whole connect timeout (10 s) before saying so,
    and say others with its own exception's text ("not enough values to
    unpack" for ``inproc://x``, an in-process address).
    """
    import ipaddress

    parts = _parts(address)
    if parts is not None and parts[2] is None:
        raise ParameterError(option, f"needs the scheduler's port too, as in tcp://HOST:8786, got {address[:80]!r}")
    wrong = parts is None or not 1 <= (parts[2] or 0) <= 65535
    host = "" if parts is None else parts[1]
    if not wrong and host.replace(".", "").isdigit():
        try:
            ipaddress.IPv4Address(host)
        except ValueError:
            wrong = True
    if not wrong and "[" in address:  # an IPv6 address in brackets must be one
        try:
            ipaddress.IPv6Address(host)
        except ValueError:
            wrong = True
    if wrong:
        raise ParameterError(option, f"must be a scheduler's address such as tcp://HOST:8786, got {address[:80]!r}")


def _parts(address: str) -> tuple[str, str, int | None] | None:
    """The scheme (``tcp`` when none is given, as Dask reads it), host and port of `address`; None if it is none."""
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(address if "://" in address else f"tcp://{address}")
        return parts.scheme, parts.hostname or "", parts.port
    except ValueError:  # a bracket left open ('tcp://[::1'), a port that is no number
        return None


@contextlib.contextmanager
def cluster_executor(args: argparse.Namespace) -> Iterator[Executor | None]:
    """The Dask executor the options ask for (None for none), closed on leaving.

    Dask's own log lines and warnings are silenced for the block (its
    messages would break the one-line rule); an exception that comes from
    the cluster (a scheduler gone, a worker lost on every retry) becomes an
    :class:`~paratrooper.errors.ExecutorError`. The worker processes of
    ``--dask-local`` ignore the stop signals (SIGINT, SIGTERM, SIGHUP): a
    terminal's Ctrl-C reaches them too, and it is this process that stops
    them (after the samples running finish); and they print nothing on this
    process's standard output (:func:`dask_setup`). Call
    :func:`check_cluster` first.
    """
    option = wanted(args)
    if option is None:
        yield None
        return
    with contextlib.ExitStack() as stack:
        disabled = logging.root.manager.disable
        logging.disable(logging.CRITICAL)  # Dask logs from its own threads, on loggers of its own levels
        stack.callback(logging.disable, disabled)
        stack.enter_context(warnings.catch_warnings())
        warnings.simplefilter("ignore")
        import dask
        import distributed

        if option == "--dask-local":
            _check_open_files(args.dask_local)
            # the scheduler's and the workers' scratch folders in one of ours, removed with it (a killed worker's too)
            scratch = stack.enter_context(
                tempfile.TemporaryDirectory(prefix="paratrooper-dask-", ignore_cleanup_errors=True)
            )
            stack.enter_context(dask.config.set({"temporary-directory": scratch}))
            with _stops_held(), _not_started():
                cluster = distributed.LocalCluster(
                    n_workers=args.dask_local,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    local_directory=scratch,
                    silence_logs=logging.CRITICAL,
                    preload=[__name__],  # dask_setup, in a worker started again after its process died
                )
                stack.callback(_quietly, cluster.close, timeout=CLOSE_TIMEOUT)  # before a stop held is raised
            # not the process's default client: Dask's global scheduler setting stays as it was (a client left
            # connecting in its thread to a silent address set it for every later computation of the process)
            client = distributed.Client(cluster, set_as_default=False)
        else:
            client = _connect(distributed, option, args.dask_scheduler)
            if not client.scheduler_info().get("workers"):
                # the samples wait for a worker to join, as a cluster's may start after its scheduler: said once, --quiet
                # or not (it is no progress), where the run waited without a word for as long as none came
                print(
                    f"paratrooper: the Dask scheduler at {shown(args.dask_scheduler, 80)} has no workers yet: the samples "
                    "wait until one joins",
                    file=sys.stderr,
                )
        stack.callback(_quietly, client.close, timeout=CLOSE_TIMEOUT)
        watched = _Watched(client, client.get_executor(), grace=CONNECT_TIMEOUT)
        stack.callback(watched.stop)
        try:
            yield watched
        except (ExecutorError, ParameterError, SolveError):
            raise
        except Exception as exc:
            if not _from_cluster(exc, client, distributed):
                raise
            raise ExecutorError(f"the Dask cluster failed: {_in_words(exc)}") from exc


class _Watched(Executor):
    """A Dask client's executor whose unfinished futures fail once the client has lost its scheduler for good.

    A sample submitted while the client was losing its scheduler was never
    resolved: measured, 2 runs in 9 under load waited for ever on a sample's
    result after the scheduler was killed (the other 7 had their futures
    cancelled within a second). Each future given out is this executor's
    own, copied from Dask's; once the client has not been running for
    `grace` seconds (Dask's own time to reconnect), the ones still
    unfinished are cancelled, as Dask cancels the others.
    """

    def __init__(self, client: Any, inner: Executor, grace: float) -> None:
        self._client, self._inner, self._grace = client, inner, grace
        self._pending: set[Future[Any]] = set()
        self._lock = threading.Lock()
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="paratrooper-dask-watch", daemon=True)
        self._thread.start()

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        ours: Future[Any] = Future()
        theirs = self._inner.submit(fn, *args, **kwargs)
        with self._lock:
            self._pending.add(ours)
        ours.add_done_callback(lambda done: theirs.cancel() if done.cancelled() else None)
        theirs.add_done_callback(lambda done: self._copy(done, ours))
        return ours

    def _copy(self, theirs: Future[Any], ours: Future[Any]) -> None:
        """Give `ours` the outcome of Dask's future `theirs`."""
        with self._lock:
            self._pending.discard(ours)
        with contextlib.suppress(InvalidStateError):  # cancelled meanwhile, by the caller or the watch
            if theirs.cancelled():
                self._cancel(ours)
            elif theirs.exception() is not None:
                ours.set_exception(theirs.exception())
            else:
                ours.set_result(theirs.result())

    @staticmethod
    def _cancel(future: Future[Any]) -> None:
        if future.cancel():
            # wakes wait() and as_completed(), as Dask's own executor does; once is enough (a second raises)
            with contextlib.suppress(RuntimeError):
                future.set_running_or_notify_cancel()

    def _watch(self) -> None:
        lost: float | None = None
        while not self._stopped.wait(0.5):
            if getattr(self._client, "status", "running") == "running":
                lost = None
                continue
            lost = time.monotonic() if lost is None else lost
            if time.monotonic() - lost >= self._grace:
                with self._lock:
                    pending, self._pending = self._pending, set()
                for future in pending:
                    self._cancel(future)

    def stop(self) -> None:
        """Stop watching (the client is being closed)."""
        self._stopped.set()

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._inner.shutdown(wait=wait)
        self.stop()


#: The fewest open files a local Dask cluster of one worker starts and runs with, and the more each worker needs:
#: measured, one worker failed to start under ``ulimit -n 24`` ("Nanny failed to start") and spun, deaf to
#: SIGTERM, under 12; it ran under 40.
LOCAL_CLUSTER_FILES = (64, 16)


def _check_open_files(workers: int) -> None:
    """Refuse a local cluster of `workers` under an open-files limit it cannot start or run under (``ulimit -n``)."""
    import resource

    soft = resource.getrlimit(resource.RLIMIT_NOFILE)[0]
    least = LOCAL_CLUSTER_FILES[0] + LOCAL_CLUSTER_FILES[1] * (workers - 1)
    if soft != resource.RLIM_INFINITY and soft < least:
        raise MachineError(
            f"a local Dask cluster of {workers} worker{'s' if workers != 1 else ''} needs at least {least} open files, "
            f"and this process may open {soft} (ulimit -n): raise it"
        )


@contextlib.contextmanager
def _not_started() -> Iterator[None]:
    """A local cluster that did not start (its processes refused by the machine) is the machine's, not a bug."""
    try:
        yield
    except OSError as exc:
        fault = files_exhausted(exc)
        if fault is not None:
            raise fault from None
        raise
    except RuntimeError as exc:  # "Nanny failed to start", with the cause in the nanny's own process
        raise ExecutorError(f"the local Dask cluster did not start: {' '.join(str(exc).split())}") from None


@contextlib.contextmanager
def _stops_held() -> Iterator[None]:
    """Start a local cluster in the block: its processes start with the stop signals blocked, and a stop is held.

    A terminal's Ctrl-C or hang-up, and ``timeout`` or a job control's kill,
    reach the whole process group: a worker they killed mid-solve left its
    GEKKO folder behind, and multiprocessing's resource tracker, killed by a
    hang-up, printed a traceback for every semaphore. So the processes
    started here begin with the signals blocked (the threads started here,
    which start them, take this thread's mask), and :func:`dask_setup` makes
    a worker ignore them; this process stops them, once their samples
    running finish. This process keeps its own handlers: a stop that comes
    meanwhile is held (:func:`~paratrooper.gekko.interrupts.holding`) and
    raised at the end of the block, once the cluster is known to be closed.
    Ignoring the signals here instead lost such a stop: the resource tracker
    unblocks SIGINT and SIGTERM in the thread that starts it, and a signal
    ignored there is dropped, so the run went on to the end with status 0.

    The resource tracker is started first, here: it unblocks SIGINT and
    SIGTERM in its caller's thread, and they are blocked again before the
    cluster's threads start. It keeps SIGHUP blocked for good, and ignores
    the other two.
    """
    from multiprocessing import resource_tracker

    from paratrooper.gekko.interrupts import STOP_SIGNALS, holding

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with holding():
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
        try:
            # The tracker, a process of its own, takes its warning filters from this interpreter's -W options
            # when it starts. A stop ends the workers before they release their semaphores, and the tracker,
            # which removes them, said "There appear to be 12 leaked semaphore objects" on the run's standard
            # error after its one line: no word of this run's.
            quiet = "ignore::UserWarning:multiprocessing.resource_tracker"
            sys.warnoptions.append(quiet)
            try:
                resource_tracker.ensure_running()
            finally:
                sys.warnoptions.remove(quiet)
            signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
            yield
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def dask_setup(worker: Any) -> None:
    """Dask's preload hook, run in each worker process of ``--dask-local``: deaf to the stops, and mute.

    The stop signals are ignored (see above) and unblocked. A worker starts
    with the signal mask of the thread that started the cluster, in which
    :func:`_stops_held` blocks them, and a
    blocked signal is held even while ignored: a stop that reached the
    process group between the fork of an ``apm`` and its new session would
    be held in the child and kill it as soon as it gives the signals their
    default action. The sample's solve would fail, and GEKKO print
    "results.json not found" for it. Unblocked and ignored, such a signal is
    dropped. The threads started from here on (the ones that run the
    samples) take this mask.

    The worker's standard output is the null device: its file descriptor is
    the command's own, inherited, and nothing a worker prints (GEKKO prints
    for a solve that failed) is the command's to say. A sample's result
    and its errors come back through Dask.
    """
    from paratrooper.gekko.interrupts import STOP_SIGNALS

    if threading.current_thread() is threading.main_thread():
        for signum in STOP_SIGNALS:
            signal.signal(signum, signal.SIG_IGN)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)
    _mute_stdout()


def _mute_stdout() -> None:
    """Point this process's standard output (file descriptor 1, and so ``print``) at the null device."""
    if sys.stdout is not None:
        sys.stdout.flush()
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
    finally:
        os.close(null)


def _from_cluster(exc: Exception, client: Any, distributed: Any) -> bool:
    """Whether `exc` is the cluster's doing rather than the work's."""
    if getattr(client, "status", "running") != "running":
        return True
    from distributed.comm.core import CommClosedError

    return isinstance(exc, (CancelledError, CommClosedError, distributed.KilledWorker, TimeoutError))


def _connect(distributed: Any, option: str, address: str) -> Any:
    """A client of the scheduler at `address`, or a ParameterError naming `option` within :data:`CONNECT_TIMEOUT`.

    The address is first connected to as a plain TCP connection
    (:func:`_reachable`): Dask retries a refused connection until its
    timeout, and a host that refuses (no scheduler at that port) or is not
    known should be said at once; only a silent address waits for the
    timeout. Dask's own timeout bounds the TCP connection only: a server
    that takes it and never answers (a port kept open by something else)
    held the run for minutes without a word, and one that answers in
    another protocol (an HTTP proxy's 400) was decoded as a message of
    3 EiB, a MemoryError. So both are made in a daemon thread waited for a
    little longer than Dask's timeout; one still waiting is left to the
    process's exit.

    A client that failed to start is left in a reference cycle (its
    error's frames hold it). Its ``__del__`` closes it under the lock that
    Dask's every client takes to start its event loop, so collected later,
    in a thread starting another client, it deadlocked that start (one
    ``main`` after another in one process: the second never connected).
    The error is kept without its frames and the cycle collected at once,
    in the connecting thread.
    """
    import gc
    import socket

    shown = repr(address[:80])
    made: dict[str, Any] = {}

    def connect() -> None:
        try:
            _reachable(address)
            made["client"] = distributed.Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except BaseException as exc:  # reported by the caller's thread
            made["error"] = _without_frames(exc)
        if "error" in made:
            gc.collect()

    thread = threading.Thread(target=connect, name="paratrooper-dask-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_TIMEOUT + 2.0)
    error = made.get("error")
    if thread.is_alive() or isinstance(error, TimeoutError):  # TimeoutError: the probe's connection, silent
        raise ParameterError(option, f"no Dask scheduler answered at {shown} within {CONNECT_TIMEOUT:g} s")
    if error is None:
        return made["client"]
    if isinstance(error, socket.gaierror):
        host = (_parts(address) or ("", "", None))[1]
        raise ParameterError(option, f"cannot reach a Dask scheduler at {shown}: no host is known as {host!r}")
    if isinstance(error, OSError) and error.errno is not None:  # refused, unreachable
        raise ParameterError(option, f"no Dask scheduler answered at {shown}: {_in_words(error)}")
    if isinstance(error, TypeError):
        scheme = (_parts(address) or ("?", "", None))[0]
        if scheme in ("tls", "wss"):  # Dask asks for an SSL context its configuration did not give
            raise ParameterError(
                option,
                f"cannot reach a Dask scheduler at {shown}: TLS is not configured (Dask's distributed.comm.tls "
                "settings: the certificates and keys); give them, or a tcp://HOST:PORT address",
            )
        # a scheme Dask knows whose backend is not installed (ucx://: "Can't instantiate abstract class")
        raise ParameterError(
            option,
            f"cannot reach a Dask scheduler at {shown}: Dask cannot connect by {scheme}:// on this machine (its "
            "support is not installed); give a tcp://HOST:PORT address",
        )
    if isinstance(error, (OSError, ValueError)):  # Dask's: a scheme it does not know, TLS not set up
        raise ParameterError(option, f"cannot reach a Dask scheduler at {shown}: {_in_words(error)}")
    raise ParameterError(option, f"the server at {shown} answered, but not as a Dask scheduler")


def _without_frames(exc: BaseException) -> BaseException:
    """`exc` with the tracebacks of it and of the exceptions it came from cleared, so it holds no frame's objects."""
    seen: set[int] = set()
    link: BaseException | None = exc
    while link is not None and id(link) not in seen:
        seen.add(id(link))
        link.__traceback__ = None
        link = link.__cause__ or link.__context__
    return exc


#: Dask's address schemes whose connection is a TCP connection to the address's host and port.
_OVER_TCP = frozenset({"tcp", "tls", "ws", "wss"})


def _reachable(address: str) -> None:
    """Open and close a TCP connection to `address`'s host and port (a scheme over TCP only); the OSError if none.

    ``TimeoutError`` after :data:`CONNECT_TIMEOUT` for a silent address,
    ``ConnectionRefusedError`` at once for a refused one, ``socket.gaierror``
    for a host name that is not known. A scheduler takes the connection
    and sees it close before Dask's handshake, which it logs at most as
    information.
    """
    import socket

    parts = _parts(address)
    if parts is None or parts[0] not in _OVER_TCP or parts[2] is None:
        return
    socket.create_connection((parts[1], parts[2]), timeout=CONNECT_TIMEOUT).close()


def _in_words(exc: BaseException) -> str:
    """What `exc` says went wrong, in words and never its class's name.

    The operating system's reason for a failed connection (``connection
    refused``, ``network is unreachable``) where the exception or one it
    came from has one, else the exception's text, else what its kind means.
    """
    cause: BaseException | None = exc
    seen: set[int] = set()
    while cause is not None and id(cause) not in seen:  # a chain can loop back on itself
        if isinstance(cause, OSError) and cause.errno is not None and cause.strerror:
            return cause.strerror[:1].lower() + cause.strerror[1:]
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    text = " ".join(str(exc).split())
    if text:
        return text
    if isinstance(exc, CancelledError):
        return "its work was cancelled"
    if isinstance(exc, TimeoutError):
        return "it did not answer in time"
    return "it gave no reason"


def _quietly(close: Any, **kwargs: Any) -> None:
    """Close a client or cluster; one whose scheduler has gone may fail to: that is no error of the run."""
    with contextlib.suppress(Exception):
        close(**kwargs)
