"""Exceptions and warnings raised by paratrooper, and whether to keep what a failure leaves (``PARATROOPER_DEBUG``)."""

from __future__ import annotations

import errno
import os
import tempfile
from typing import Any

#: The environment variable (any value but "" or "0") that keeps a failed solve's run folder, with
#: APMonitor's whole output in it, and gives the command line's tracebacks.
DEBUG_ENV = "PARATROOPER_DEBUG"


def debug_enabled() -> bool:
    """Whether :data:`DEBUG_ENV` asks to keep the run folders of failed solves (and the command line's tracebacks).

    Here, with the standard library alone, so that the command line can ask
    it while reporting any error, a missing GEKKO's included.
    """
    return os.environ.get(DEBUG_ENV, "") not in ("", "0")


class ParameterError(ValueError):
    """A jump parameter, option or input file is invalid.

    Parameters
    ----------
    parameter : str
        The name of the offending parameter (a field name, a file, a column).
    message : str
        What is allowed, and what was given.

    Notes
    -----
    ``str(error)`` is one line, ``"<parameter>: <message>"``, so the
    command-line interface can print it as it is.
    """

    def __init__(self, parameter: str, message: str) -> None:
        # one line whatever was typed: a scenario key "alt\nitude" split the refusal in two, and a NUL reached the
        # terminal; a character that prints nothing is written by its escape, as a repr writes it
        self.parameter: str = printable(parameter)
        self.message: str = printable(message)
        super().__init__(f"{self.parameter}: {self.message}")

    def __reduce__(self) -> tuple[Any, ...]:
        # an exception pickles as its class called on its args, here the one line: a process pool's worker
        # could not send it back (its pool broke) and copy.deepcopy failed, for every subclass's signature
        return (_restored, (type(self), self.parameter, self.message, self._extra()))

    def renamed(self, parameter: str) -> ParameterError:
        """The same error of the same class, naming `parameter` (the option the user typed) instead.

        A renamed :class:`OutputError` stays one (the command line exits
        with status 1 for it, after the work), and a :class:`WeatherError`
        stays a weather error; what a subclass carries besides is kept.
        """
        return _restored(type(self), parameter, self.message, self._extra())

    def _extra(self) -> dict[str, Any]:
        """What a subclass carries besides the parameter and the message."""
        return {k: v for k, v in vars(self).items() if k not in ("parameter", "message")}


def printable(text: Any) -> Any:
    """`text` with each character that prints nothing (a newline, a NUL, a lone surrogate) as its escape; not text, as it is."""
    if not isinstance(text, str) or text.isprintable():
        return text
    return "".join(c if c.isprintable() else ascii(c)[1:-1] for c in text)


def _restored(cls: type[ParameterError], parameter: str, message: str, extra: dict[str, Any]) -> ParameterError:
    """An error of `cls` naming `parameter` with `message`, carrying `extra`, whatever `cls`'s own signature."""
    error = cls.__new__(cls)
    ParameterError.__init__(error, parameter, message)
    vars(error).update(extra)
    return error


class WeatherError(ParameterError):
    """A weather file cannot give the profile asked for.

    The file is unreadable or corrupted, has no wind, or does not hold the
    point, the time or the member asked for; or the optional extra
    ``paratrooper[weather]`` that reads it is not installed. `parameter` is
    ``"weather"`` (the file), ``"lat"``, ``"lon"``, ``"time"`` or
    ``"member"``; the message names the file.
    """


class SolveError(RuntimeError):
    """The GEKKO solve failed; no result is returned.

    The message names the jump and carries GEKKO's own message.
    """


class OutputError(ParameterError):
    """An output file could not be written (a full disk, a vanished folder).

    Raised by :mod:`paratrooper.io.files` with the option (or parameter)
    that names the output and the file. It is a :class:`ParameterError`, so
    that a library caller catches it as bad input; the command line exits
    with status 1 for it, as the run had already done its work.
    """


class MachineError(RuntimeError):
    """The machine refused what a run needs: its file-size or open-files limit, or no room for the solver's files.

    Not the jump's doing, and not retried: a solve whose files are cut by
    ``ulimit -f`` was re-solved piece by piece, ten times as slowly, or
    reported as a failed solve killed "by signal 25". The message names the
    limit or the folder; the command line exits with status 1.
    """


class ExecutorError(RuntimeError):
    """The executor running a Monte Carlo's solves failed: not a sample's doing.

    A Dask scheduler that went away, a worker lost more often than the
    scheduler retries its task, a process pool broken by a crash. The
    samples taken before are kept where they were written (a dispersion's
    CSV; :class:`paratrooper.planning.dispersion.DispersionIncomplete`
    carries them); the command line exits with status 1.
    """


class FlatParameterWarning(DeprecationWarning):
    """A jump's flat parameter read as an attribute (``jump.mass``), which its composed objects hold.

    The message names the attribute to use instead (``jump.jumper.mass``, or
    ``jump.flat['wind_x']`` for a parameter no single object holds).
    """


#: The errors of a write that found no room for the solver's files: a file-size limit, a full disk, a quota.
NO_ROOM = frozenset({errno.EFBIG, errno.ENOSPC, errno.EDQUOT})


#: The errors of a process that may open no more files, and what to do about each.
NO_FILES = {
    errno.EMFILE: "this process may open no more files (its open-files limit, ulimit -n): raise it",
    errno.ENFILE: "the system may open no more files (its table of open files is full): close some programs",
}


def no_room(folder: str, reason: str) -> str:
    """The one line of a :class:`~paratrooper.errors.MachineError`: what stopped the solver's files, and where."""
    if reason == os.strerror(errno.EFBIG):
        return "the solver's files exceed this process's file-size limit (ulimit -f): raise it, or run without it"
    return f"no room for the solver's files in {os.path.dirname(folder) or folder}: {reason}"


def machine_fault(exc: BaseException, folder: str | None = None) -> MachineError | None:
    """The :class:`~paratrooper.errors.MachineError` that `exc` is (no room for the solver's files), or None.

    `folder` is the run folder, or None before it is made (the temporary folder's).
    """
    # before the run folder is made: a name in the temporary folder, which no_room names (asking tempfile for it
    # may fail as this did)
    where = folder or os.path.join(tempfile.tempdir or os.environ.get("TMPDIR") or "/tmp", "run")
    if isinstance(exc, FileNotFoundError) and "No usable temporary directory" in str(exc):
        # Python's tempfile writes a file to find its folder: under ulimit -f 0, or with every candidate full or
        # not writable, none was usable, an internal error
        return MachineError(
            "no temporary folder can be written (a file-size limit, ulimit -f; a full disk; or TMPDIR "
            f"not writable): {' '.join(str(exc).split())}"
        )
    if isinstance(exc, OSError) and exc.errno in NO_ROOM:
        return MachineError(no_room(where, exc.strerror or str(exc)))
    return files_exhausted(exc)


def files_exhausted(exc: BaseException) -> MachineError | None:
    """The :class:`~paratrooper.errors.MachineError` of a process or system that may open no more files, or None.

    Met by a solve, a write, an import or a local cluster's start: the machine's limit, said as such.
    """
    if isinstance(exc, OSError) and exc.errno in NO_FILES:
        return MachineError(NO_FILES[exc.errno])
    return None
