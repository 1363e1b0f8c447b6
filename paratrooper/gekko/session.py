"""One GEKKO session: a local model, its folder, its options, its ``apm`` run and its errors.

Every GEKKO model of the package (the simulation's IMODE 4, the fit's
IMODE 5 and 7, the guidance's IMODE 6) is made by a :class:`GekkoSession`::

    with GekkoSession(options, label="fit of constant drag and wind") as session:
        m = session.gekko  # GEKKO(remote=False), its options set from `options`
        ...                # variables and equations
        session.solve()    # apm, or SolveError with the reason in words

The session

- makes ``GEKKO(remote=False)`` with a folder named after this process
  (:func:`paratrooper.gekko.folders.model_name`, so that a later run
  removes it if this one is killed outright), and removes the folder when
  it is closed or its ``with`` block ends, whatever happened (success, a
  failed solve, an exception, ``KeyboardInterrupt`` or a stop signal under
  :func:`paratrooper.stop_signals`); a session never closed has its folder
  removed when its GEKKO model is collected, or at the interpreter's exit
  (``weakref.finalize``);
- sets GEKKO's options from one settings type,
  :class:`~paratrooper.gekko.settings.GekkoOptions`;
- runs ``apm`` itself, in a session of its own (a Ctrl-C in the terminal
  reaches only Python, which then kills it, and ``apm`` prints nothing on
  the terminal), with its output captured and never shown, its stop signals
  back to their defaults, and on Linux a parent-death signal, so that it
  dies with the thread that started it even when Python is killed outright
  (set by util-linux's ``setpriv`` where the system has it, so that no
  Python runs in the child and the fork is a cheap ``vfork``; else by a
  ``preexec_fn``, see :func:`_launcher`); a ``max_time`` past its limit kills it;
- turns a failure into :class:`~paratrooper.errors.SolveError`, one line
  with the reason in words (:func:`failure_reason`), never APMonitor's
  model text, and never returns a failed iterate.

How ``apm`` is run
------------------
``GEKKO.solve`` starts ``apm`` with ``subprocess.Popen`` and fixed
arguments: no session of its own, no parent-death signal. The package used
to replace ``gekko.gekko.subprocess`` with a stand-in, which every other
GEKKO user of the process then got too (and a substitution that lasted
only during a solve would still be seen by other threads). Instead the
session does what ``GEKKO.solve`` does for a local solve with GEKKO's own
pieces, and starts ``apm`` itself:

1. write the model, data, options and solver options into the folder
   (``_build_model``, ``_write_csv``, ``_generate_dbs_file``,
   ``_write_solver_options``, ``_write_info``: GEKKO has no public call
   that writes the files without solving);
2. run ``apm <model name>`` in the folder with GEKKO's environment
   (``PATH`` the folder), as ``GEKKO.solve`` does, under the control above,
   and two settings of its run-time libraries (:data:`APM_ENVIRONMENT`);
3. read the results with GEKKO's public ``load_results`` and ``load_JSON``
   (after ``_sanitize_results_json``, as ``GEKKO.solve`` does). A model of
   plain ``Var`` and ``Param`` (every simulation) has nothing in
   ``options.json`` that the session reads but what APMonitor also prints
   (the status, the solve time, the objective): it is solved with
   ``DBS_WRITE = 0``, so that APMonitor writes none of its option files
   back, and those are read from its output (:func:`_status_only`,
   :func:`_read_printed`).

GEKKO's private API is used only here, in :data:`PRIVATE_API`, and
``tests/test_session.py`` checks that every name exists and that a session's
solve gives what ``GEKKO.solve`` gives. Nothing of gekko's module, nor any
other module, is changed.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import weakref
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future
from typing import Any

from gekko import GEKKO

from paratrooper.errors import MachineError, ParameterError, SolveError, debug_enabled, machine_fault, no_room
from paratrooper.gekko import interrupts
from paratrooper.gekko.folders import model_name, remove
from paratrooper.gekko.settings import GekkoOptions

#: Longest message of a failed solve [characters]: APMonitor's own text can be a whole model line.
MESSAGE_LENGTH = 300
#: Name of the file holding APMonitor's output in a kept run folder.
ERROR_FILE = "paratrooper-error.txt"
#: The reason of a solve that did not converge (see :class:`NotConverged`).
NOT_CONVERGED = "the solver found no solution (it did not converge)"
#: GEKKO's private methods and attributes the session uses (GEKKO has no public equivalent).
PRIVATE_API = (
    "_path",
    "_model_name",
    "_model",
    "_csv_status",
    "_variables",
    "_parameters",
    "_build_model",
    "_write_csv",
    "_generate_dbs_file",
    "_write_solver_options",
    "_write_info",
    "_sanitize_results_json",
)
#: What APMonitor prints when a solve succeeded (APPSTATUS 1).
_SUCCESS = "Successful solution"
#: The lines of APMonitor's output with what ``options.json`` has as SOLVETIME [s] and OBJFCNVAL. (Its
#: ITERATIONS is not IPOPT's printed count: 0 where IPOPT printed 1.)
_PRINTED = {
    "SOLVETIME": re.compile(r"Solution time\s*:\s*([-+0-9.Ee]+)"),
    "OBJFCNVAL": re.compile(r"^\s*Objective\s*:\s*([-+0-9.Ee]+)", re.MULTILINE),
}
#: Longest wait for an ``apm`` that was killed [s].
_REAP = 5.0
_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


class NotConverged(SolveError):
    """A solve that did not converge (not a limit the user set): a caller may try again, say looser."""


class Stopped(Exception):
    """A solve not started, or killed, because its :class:`SolveGroup` stopped."""


class SolveGroup:
    """Sessions whose solves stop together: a fit that fails in one thread (an error, Ctrl-C) stops its others."""

    def __init__(self) -> None:
        self.stopped = threading.Event()
        self._running: set[subprocess.Popen] = set()
        self._lock = threading.Lock()

    def stop(self, until: Sequence[Future] = ()) -> None:
        """Start no more solves, and kill the running ones until every job of `until` has ended."""
        self.stopped.set()
        while True:
            with self._lock:
                running = list(self._running)
            for process in running:
                if process.poll() is None:
                    process.kill()
            if all(job.done() for job in until):
                return
            time.sleep(0.02)  # a job may be between two solves, or writing a model before its apm starts

    def _started(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._running.add(process)
        if self.stopped.is_set():  # stopped while it started: the stop's kill may have missed it
            process.kill()

    def _ended(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._running.discard(process)


class GekkoSession:
    """A local GEKKO model whose folder is removed when the session closes, whatever happened.

    Parameters
    ----------
    options : GekkoOptions
        The model's options, set on it now.
    label : str
        What the model is, for the message of a failed solve
        (``"jump 'report'"``, ``"fit of constant drag and wind"``).
    group : SolveGroup, optional
        The group whose :meth:`SolveGroup.stop` kills this session's ``apm``.

    Attributes
    ----------
    gekko : GEKKO
        The model (``remote=False``).
    output : str
        APMonitor's output of the last solve ("" before one).
    closed : bool
        Whether the folder is removed (the model cannot be solved after).
    """

    def __init__(self, options: GekkoOptions, *, label: str, group: SolveGroup | None = None) -> None:
        self.options = options
        self.label = label
        self.group = group
        self.output = ""
        self.closed = False
        self._folder: str | None = None
        self._removal: weakref.finalize | None = None
        self._process: subprocess.Popen | None = None  # the apm of the solve under way
        try:
            # a stop that comes while GEKKO makes the folder is raised once the folder is known, and its removal
            with interrupts.holding():
                m = GEKKO(remote=False, name=model_name())  # the folder's name says whose it is
                self._folder = folder(m)
                # The folder goes with the model if the session is never closed: a model held in a notebook's
                # variable kept it for good, and so would a stop that comes after this constructor but before
                # the caller's `with` block holds the session (build_model's return, JumpModel.__enter__). The
                # finalizer holds the path, not the model; it runs when GEKKO's object is collected, or at the
                # interpreter's exit (atexit: no signal handler, no fork hook), in the process that made it only.
                self._removal = weakref.finalize(m, _remove_unclosed, self._folder, os.getpid())
            options.apply(m)
        except BaseException as exc:
            self.close()
            fault = machine_fault(exc)
            if fault is not None:  # the temporary folder unusable, or full
                raise fault from None
            raise
        self.gekko = m

    @property
    def folder(self) -> str:
        """The model's run folder (removed once closed)."""
        assert self._folder is not None  # set in the constructor, or it raised
        return self._folder

    def close(self) -> None:
        """Remove the run folder. Safe to call more than once.

        A stop signal that comes while the folder is removed is raised once
        it is gone (:func:`paratrooper.gekko.interrupts.holding`).
        """
        # shutil.rmtree is Python between its unlinks: a SIGTERM inside stop_signals() raised in it cut the removal
        # short, and the folder (whole, or the files apm had written last) stayed (the tester's 2 runs of 75)
        with interrupts.holding():
            if self._removal is not None:
                self._removal.detach()  # removed now: nothing is left for the model's collection to do
            if self._folder is not None:
                remove(self._folder)
            self.closed = True

    def __enter__(self) -> GekkoSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @contextlib.contextmanager
    def closed_on_error(self) -> Iterator[GekkoSession]:
        """A block that declares the model: an error in it (or Ctrl-C) closes the session and is raised again.

        GEKKO makes the run folder in the constructor, so a model whose
        declaration fails must not leave it behind; a declaration that
        succeeds leaves the session open, for its owner to close.

        Yields
        ------
        GekkoSession
            This session.
        """
        try:
            yield self
        except BaseException:
            self.close()
            raise

    def solve(self, *, what: str | None = None, where: str = "", keep_failed: bool | None = None) -> float:
        """Run ``apm`` on the model and load its solution; returns APMonitor's solve time [s].

        Parameters
        ----------
        what : str, optional
            What this solve is, for the message of a failure (default: the session's label).
        where : str
            Said after the reason in the message of a failure (``"in the free fall from ..."``).
        keep_failed : bool, optional
            Keep a copy of the folder of a failed solve, with APMonitor's
            output in it, and name it in the error (default: whether
            :data:`~paratrooper.errors.DEBUG_ENV` is set).

        Raises
        ------
        SolveError
            One line of at most :data:`MESSAGE_LENGTH` characters: the
            label, why the solve failed in words, and `where`
            (:class:`NotConverged` if it did not converge).
        Stopped
            If the session's group stopped before or during the solve.
        ParameterError
            If the session is closed.
        """
        if self.closed:
            raise ParameterError("model", "is closed (its run folder is removed); build it again to solve it")
        self._check_group()
        interrupts.check()  # a stop that something swallowed starts no more solves
        m = self.gekko
        self.output = ""
        error: str | None = None
        try:
            self._run()
        except Exception as exc:  # GEKKO's pieces raise bare Exceptions; apm's errors come as _Failed
            fault = machine_fault(exc, self.folder)
            if fault is not None:  # the machine's, not the jump's: said as such, and not solved again in pieces
                raise fault from None
            error = str(exc) or type(exc).__name__
        if error is not None and _disk_full(self.folder):
            raise MachineError(no_room(self.folder, os.strerror(errno.ENOSPC)))
        self._check_group()
        if error is None and m.options.APPSTATUS != 1:
            error = f"APPSTATUS={m.options.APPSTATUS}"
        if error is not None:
            keep = debug_enabled() if keep_failed is None else keep_failed
            kept = self._keep(error) if keep else None
            why = failure_reason(
                error, self.output, float(m.options.MAX_TIME), int(m.options.MAX_ITER), m.solver_options or ()
            )
            kind = NotConverged if why == NOT_CONVERGED else SolveError
            raise kind(failure_message(self.label if what is None else what, why, where, kept))
        return float(m.options.SOLVETIME)

    def _check_group(self) -> None:
        if self.group is not None and self.group.stopped.is_set():
            raise Stopped(f"{self.label}: stopped")

    def _run(self) -> None:
        """What ``GEKKO.solve`` does for a local solve, with ``apm`` started under control (module notes)."""
        m = self.gekko
        if m._model != "provided":
            m._build_model()
        if m._csv_status != "provided":
            m._write_csv()
        status_only = _status_only(m)
        m.options.DBS_WRITE = 0 if status_only else 1
        m._generate_dbs_file()
        m._write_solver_options()
        m._write_info()
        max_time = min(1e6, float(m.options.MAX_TIME))
        try:
            _start([apm_executable(m), m._model_name], self.folder, self._known)
            assert self._process is not None  # _start made it known, or raised
            self.output = _output(self._process, max_time)
        finally:
            process, self._process = self._process, None
            if process is not None:
                if process.poll() is None:  # an error, Ctrl-C, a stop: nothing of this solve is wanted any more
                    process.kill()
                    with contextlib.suppress(Exception):
                        self.output = process.communicate(timeout=_REAP)[0] or self.output
                if self.group is not None:
                    self.group._ended(process)
        if "@error" in self.output:
            raise _Failed(self.output[self.output.find("@error") :])
        if process is not None and process.returncode == -signal.SIGXFSZ:  # its files cut by ulimit -f
            raise OSError(errno.EFBIG, os.strerror(errno.EFBIG))
        if process is not None and process.returncode is not None and process.returncode < 0:
            # apm killed by a signal (from outside: the out-of-memory killer, a stop sent to the group) wrote no
            # results; GEKKO's load_results would print "Error: 'results.json' not found" onto the caller's stdout
            raise _Failed(f"apm was killed by signal {-process.returncode}")
        if not os.path.isfile(os.path.join(self.folder, "results.json")):
            # removed under a running solve (a temporary-folder cleaner): GEKKO's load_results printed "Error:
            # 'results.json' not found" on stdout and kept the last values, which failed later as an internal error
            raise _Failed(f"its run folder's results were removed during the solve ({self.folder})")
        if _infinite(self.folder):
            m._sanitize_results_json()
        m.load_results()
        if status_only:
            _read_printed(m, self.output)
        else:
            m.load_JSON()

    def _known(self, process: subprocess.Popen) -> None:
        """Make `process` this session's ``apm``, which leaving :meth:`_run` kills."""
        self._process = process
        if self.group is not None:
            self.group._started(process)

    def _keep(self, error: str) -> str | None:
        """A copy of the failed run folder (GEKKO's model, data and APMonitor's text), or None.

        The copy is named ``paratrooper-failed-*`` in the temporary folder: not a
        run folder's name, so no later run sweeps it (:mod:`paratrooper.gekko.folders`).
        """
        try:
            kept = tempfile.mkdtemp(prefix="paratrooper-failed-")
            shutil.copytree(self.folder, kept, dirs_exist_ok=True)
            with open(os.path.join(kept, ERROR_FILE), "w", encoding="utf-8") as f:
                f.write(error + "\n\n" + self.output)
        except OSError:
            return None
        return kept


def _remove_unclosed(folder: str, owner: int) -> None:
    """The finalizer of a session never closed: remove its `folder` if this process is its `owner`.

    A stop signal that comes meanwhile is raised once the folder is gone, as
    in :meth:`GekkoSession.close` (from a finalizer Python reports it and
    goes on; the stop stays latched, and :func:`paratrooper.gekko.interrupts.check`
    starts no more solves).
    """
    with interrupts.holding():
        remove(folder, owner)


def _status_only(m: GEKKO) -> bool:
    """Whether nothing of a solve's ``options.json`` is wanted but what APMonitor also prints.

    GEKKO's ``load_JSON`` reads the global output options and each FV's,
    MV's, SV's and CV's own (an estimate's ``NEWVAL``, say); a model of
    plain ``Var`` and ``Param`` has none of the latter, and the former that
    matter APMonitor also prints (:func:`_read_printed`). Then APMonitor
    need not write its options back (``DBS_WRITE = 0``: no ``options.json``,
    no rewritten ``.dbs`` and ``measurements.dbs``), measured 2 to 4 % of its
    CPU on a jump's solves (:doc:`/benchmarks`).
    """
    return all(p.type is None for p in m._parameters) and all(v.type is None for v in m._variables)


def _read_printed(m: GEKKO, output: str) -> None:
    """Set `m`'s APPSTATUS, SOLVESTATUS, SOLVETIME and OBJFCNVAL from APMonitor's `output`.

    What ``load_JSON`` would have read from ``options.json``; a line the
    output lacks (another solver's) leaves GEKKO's value as it was.
    """
    status = 1 if _SUCCESS in output else 0
    # output options, which GEKKO's options refuse to set; load_JSON writes them the same way
    m.options.__dict__["APPSTATUS"] = m.options.__dict__["SOLVESTATUS"] = status
    for name, line in _PRINTED.items():
        found = line.search(output)
        if found is not None:
            m.options.__dict__[name] = float(found.group(1))


def _infinite(path: str) -> bool:
    """Whether the results of the solve in folder `path` may hold an infinity that ``json`` cannot read.

    GEKKO's ``_sanitize_results_json`` rewrites APMonitor's ``Inf`` tokens
    as ``NaN`` with two look-behind regular expressions over the whole file,
    about 1 ms a solve whether or not there is one; a substring search
    first leaves it to the files that hold the letters. A missing file is
    left to GEKKO's loading, as before.
    """
    try:
        with open(os.path.join(path, "results.json"), encoding="utf-8") as file:
            return "Inf" in file.read()
    except FileNotFoundError:
        return False


def _output(process: subprocess.Popen, max_time: float) -> str:
    """The captured output of `process` once it has exited; killed and `_Failed` past `max_time` [s].

    ``communicate(timeout=...)`` waits for the exit in a loop of sleeps from
    0.5 ms up, after ``apm`` has closed its output: about a millisecond of
    wall time a solve. A timer kills the process at its limit instead, and
    the wait is the operating system's.
    """
    late = threading.Event()

    def stop() -> None:
        late.set()
        process.kill()

    timer = threading.Timer(max_time, stop)
    timer.daemon = True
    timer.start()
    try:
        output, _ = process.communicate()
    finally:
        timer.cancel()
    if late.is_set():
        raise _Failed(f"Time Limit Exceeded: {max_time}")
    return output or ""


#: Free space [bytes] below which a folder's disk is taken as full when a solve in it fails: apm, finding no room,
#: left its results empty ("Expecting value: line 1 column 1"), and its own error said nothing of the disk.
FULL_DISK = 1 << 20


def _disk_full(folder: str) -> bool:
    """Whether the disk of `folder` has less than :data:`FULL_DISK` free (False if it cannot be asked)."""
    try:
        info = os.statvfs(folder)
    except (OSError, AttributeError):
        return False
    return info.f_bavail * info.f_frsize < FULL_DISK


class _Failed(Exception):
    """``apm`` reported an error, or ran past the time limit: its text."""


#: The solve limits a failure names, as ``(name)`` in its message (:func:`failure_reason`).
SOLVE_LIMITS: tuple[str, ...] = ("max_time", "max_iter")


#: IPOPT's limits on a solve, by the words of its exit when one stops it: what the limit is, and its unit.
IPOPT_LIMITS: dict[str, tuple[str, str, str]] = {
    "max_iter": ("maximum number of iterations exceeded", "iteration limit", ""),
    "max_cpu_time": ("maximum cpu time exceeded", "CPU time limit", " s"),
    "max_wall_time": ("maximum wallclock time exceeded", "wall-clock time limit", " s"),
}


def given_limits(solver_options: Sequence[str]) -> dict[str, str]:
    """IPOPT's limits (:data:`IPOPT_LIMITS`) that `solver_options` set, each to its first value, as written.

    IPOPT keeps an option's first value in its options file and warns of
    the others ("The setting will remain as: max_iter 1"), and an option
    there overrides APMonitor's own (``MAX_ITER``; measured: with
    ``max_iter 1000`` a solve under ``MAX_ITER`` 1 converged, and with
    ``max_iter 3`` one under ``MAX_ITER`` 5 stopped at 3).
    """
    given: dict[str, str] = {}
    for option in solver_options:
        words = str(option).split()
        if len(words) == 2 and words[0] in IPOPT_LIMITS:
            given.setdefault(words[0], words[1])
    return given


def failure_reason(error: str, output: str, max_time: float, max_iter: int, solver_options: Sequence[str] = ()) -> str:
    """Why a solve failed, in words, from the error and APMonitor's output; never APMonitor's model text.

    A limit is named by the setting a library user gives (``max_time``,
    ``max_iter`` of :class:`~paratrooper.Numerics`, a scenario's
    ``[numerics]``); the command line names its option instead
    (:data:`SOLVE_LIMITS`). Where the model's `solver_options` set IPOPT's
    own limit that stopped it (:func:`given_limits`), that limit is named:
    ``max_iter 1`` was reported as "the iteration limit of 250 (max_iter)".
    """
    text = (error + "\n" + output).lower()
    for name, value in given_limits(solver_options).items():
        words, limit, unit = IPOPT_LIMITS[name]
        if words in text:
            try:  # as IPOPT read it: "1e3" iterations are 1000
                value = f"{float(value):g}" if unit else str(int(float(value)))
            except (ValueError, OverflowError):
                pass
            return f"no solution within the {limit} of {value}{unit} (IPOPT's {name} in solver_options)"
    if any(f in text for f in ("time limit exceeded", "maximum cpu time exceeded", "maximum wallclock time exceeded")):
        return f"no solution within the time limit of {max_time:g} s (max_time)"
    if "maximum number of iterations exceeded" in text:
        return f"no solution within the iteration limit of {max_iter} (max_iter)"
    if "max equation length" in text:
        return "an equation is longer than APMonitor's 15000 characters (too many wind table rows?)"
    if "solution not found" in text or "infeasible" in text:
        return NOT_CONVERGED
    if "APPSTATUS" in error:
        return f"the solver reported failure ({error.strip()})"
    first = next((line.strip() for line in error.splitlines() if line.strip()), "unknown error")
    return f"GEKKO solve failed: {first[:120]}"


def failure_message(label: str, why: str, where: str = "", kept: str | None = None) -> str:
    """One line of at most :data:`MESSAGE_LENGTH` characters: `label`, `why`, `where` and the kept folder."""
    message = " ".join(f"{label}: {why}{', ' + where if where else ''}".split())
    suffix = f"; run folder kept: {kept}" if kept else ""
    limit = MESSAGE_LENGTH - len(suffix)
    if len(message) > limit:
        message = message[: limit - 3].rstrip() + "..."
    return message + suffix


# --- GEKKO's private pieces, in one place (see PRIVATE_API) ----------------------------------------


def folder(m: GEKKO) -> str:
    """The run folder of GEKKO model `m`."""
    return str(m._path)


def model_text(m: GEKKO) -> str:
    """The APMonitor model text of `m`, written into its folder (GEKKO keeps no copy of it)."""
    m._build_model()
    with open(os.path.join(m._path, f"{m._model_name}.apm"), encoding="utf-8") as file:
        return file.read()


def variables(m: GEKKO) -> list[Any]:
    """The variables of `m`, in the order GEKKO writes them."""
    return list(m._variables)


def apm_executable(m: GEKKO) -> str:
    """The ``apm`` binary that ships with gekko for this platform and `m`'s options, as ``GEKKO.solve`` chooses it."""
    import gekko as package

    binaries = os.path.join(os.path.dirname(os.path.realpath(package.__file__)), "bin")
    if sys.platform in ("win32", "win64"):
        return os.path.join(binaries, "apm.exe")
    if sys.platform == "darwin":
        return os.path.join(binaries, "apm_mac")
    machine, release = os.uname().machine, os.uname().release
    if machine.startswith(("aarch64", "arm64")):
        return os.path.join(binaries, "apm_aarch64")
    if machine.startswith(("arm", "aarch")):
        return os.path.join(binaries, "apm_arm")
    if ("Microsoft" in release or "WSL" in release) and m.options.WSL_EXE == 1:
        return os.path.join(binaries, "apm.exe")  # WSL runs the Windows binary by GEKKO's default
    return os.path.join(binaries, "apm")


# --- the apm process ------------------------------------------------------------------------------


def _parent_death_signal() -> Any:
    """A ``preexec_fn`` that makes the child get SIGKILL when the thread that started it ends (Linux), or None."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        prctl = libc.prctl
        prctl.argtypes = [ctypes.c_int, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong]
        prctl.restype = ctypes.c_int
    except (OSError, AttributeError):
        return None
    parent = os.getpid()
    kill = int(signal.SIGKILL)

    def die_with_parent() -> None:
        # Runs in the child between fork and exec (in its own session by now): a few system calls.
        prctl(_PR_SET_PDEATHSIG, kill, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the call above: do not outlive it
            os._exit(1)
        _default_stop_signals()

    return die_with_parent


def _default_stop_signals() -> None:
    """In the child: the stop signals back to their default action, and unblocked (see :func:`_start`)."""
    for number in interrupts.STOP_SIGNALS:
        signal.signal(number, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, interrupts.STOP_SIGNALS)


_PREEXEC: Any = None
_PREEXEC_LOCK = threading.Lock()


def _preexec() -> Any:
    """The child's set-up before exec: made once, with the process id of the parent that runs it."""
    global _PREEXEC
    with _PREEXEC_LOCK:
        if _PREEXEC is None or _PREEXEC[0] != os.getpid():
            _PREEXEC = (os.getpid(), _parent_death_signal() or _default_stop_signals)
        return _PREEXEC[1]


def _probe(name: str, option: str) -> str | None:
    """The path of program `name` if its ``--help`` names `option` (Linux only), else None."""
    path = shutil.which(name) if sys.platform.startswith("linux") else None
    if path is None:
        return None
    with contextlib.suppress(OSError, subprocess.SubprocessError):
        usage = subprocess.run(
            [path, "--help"], capture_output=True, text=True, timeout=10, stdin=subprocess.DEVNULL
        ).stdout
        if option in usage:
            return path
    return None


def _launcher() -> list[str] | None:
    """What starts ``apm`` with the parent-death signal and its stop signals at their defaults; None: a ``preexec_fn``.

    util-linux's ``setpriv --pdeathsig KILL --`` sets the parent-death
    signal in the child and then runs ``apm`` in its place, so no Python
    runs between fork and exec and ``subprocess`` forks with ``vfork``.
    Measured with the package imported: 2.5 ms of CPU per start, against
    11 ms for a fork whose child runs a ``preexec_fn`` (the fork copies the
    whole Python process). Exec gives the handled signals their default
    action, but keeps an ignored one ignored (``nohup``'s SIGHUP, the
    SIGINT of a shell script's background job): then coreutils' ``env
    --default-signal`` runs between the two. A stop signal blocked in this
    thread would stay blocked in ``apm``: then None. The programs are found
    once per process; without them, None. Unlike the ``preexec_fn``,
    ``setpriv`` does not check that the parent still lives once the signal
    is set: a Python killed outright in the millisecond between the fork and
    that call leaves its ``apm`` to run to the solve's time limit (and the
    next run sweeps its folder, :mod:`paratrooper.gekko.folders`).
    """
    global _LAUNCHERS
    with _PREEXEC_LOCK:
        if _LAUNCHERS is None:
            _LAUNCHERS = (_probe("setpriv", "--pdeathsig"), _probe("env", "--default-signal"))
    setpriv, env = _LAUNCHERS
    if setpriv is None or signal.pthread_sigmask(signal.SIG_BLOCK, ()) & interrupts.STOP_SIGNALS:
        return None
    launcher = [setpriv, "--pdeathsig", "KILL", "--"]
    ignored = sorted(n for n in interrupts.STOP_SIGNALS if signal.getsignal(n) is signal.SIG_IGN)
    if ignored:
        if env is None:
            return None
        names = ",".join(signal.Signals(n).name.removeprefix("SIG") for n in ignored)
        launcher += [env, f"--default-signal={names}"]
    return launcher


_LAUNCHERS: tuple[str | None, str | None] | None = None


#: What ``apm``'s environment holds besides GEKKO's ``PATH``: two settings of the run-time
#: libraries it is built with, neither of which changes a byte of what it writes (tested).
#:
#: - ``FORT_BUFFERED``: Intel's Fortran run-time library writes every record of a formatted file
#:   with a ``write`` call of its own unless it is set: about 950 calls for one solve of a
#:   jump's phase (its results, restart files and reports), 15 with it.
#: - ``GLIBC_TUNABLES``: the static C library's ``malloc`` grows its heap 16 MB at a time, keeps
#:   up to 256 MB of it when it is freed and asks for transparent huge pages where the kernel
#:   gives them on request, so that a solve takes fewer page faults (about 550 instead of 1,200
#:   on a jump's phase). Unknown settings are ignored by other C libraries and systems.
#:
#: Together about 10 % of ``apm``'s CPU a solve, measured paired on saved run folders
#: (:doc:`/benchmarks`). A killed ``apm`` loses what it had not yet written, which nothing reads.
APM_ENVIRONMENT = {
    "FORT_BUFFERED": "TRUE",
    "GLIBC_TUNABLES": "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=16777216:glibc.malloc.trim_threshold=268435456",
}


def _start(args: list[str], cwd: str, known: Callable[[subprocess.Popen], None]) -> None:
    """Start ``apm`` in `cwd` and give it to `known` (own session, output captured, stdin closed, parent-death signal).

    `known` is called before a stop signal that came during the fork is
    raised, so that the process it is given is killed on the way out.
    """
    kwargs: dict[str, Any] = {
        "stdout": subprocess.PIPE,
        "stderr": subprocess.STDOUT,  # apm's messages (on a signal, say) go to the captured output
        "stdin": subprocess.DEVNULL,
        "cwd": cwd,
        "env": {"PATH": cwd, **APM_ENVIRONMENT},  # PATH as GEKKO.solve runs it
        "text": True,
        "bufsize": 4096,
    }
    if os.name != "posix":
        known(subprocess.Popen(args, **kwargs))
        return
    kwargs["start_new_session"] = True
    launcher = _launcher()
    if launcher is not None:
        # No Python in the child: subprocess forks with vfork and the child takes this thread's
        # signal mask (no stop signal blocked: _launcher checked). A stop signal during the start is
        # raised once the process is known (see paratrooper.gekko.interrupts).
        with interrupts.holding():
            process = subprocess.Popen([*launcher, *args], **kwargs)
            known(process)
        return
    kwargs["preexec_fn"] = _preexec()
    # A stop signal during the fork is raised once the process is known, so that it is killed
    # (see paratrooper.gekko.interrupts).
    with interrupts.holding():
        # The child runs Python (fork handlers, preexec_fn) before it leaves our process group: a
        # Ctrl-C then would raise KeyboardInterrupt in it. The stop signals are blocked across the
        # fork (in this thread only, and restored at once), and the child restores them once in its
        # own session.
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, interrupts.STOP_SIGNALS)
        try:
            process = subprocess.Popen(args, **kwargs)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        known(process)
