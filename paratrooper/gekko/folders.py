"""GEKKO run folders: named after the process that owns them, and swept when that process is gone.

GEKKO makes a run folder in the temporary folder for every model and never
removes it; the models of this package remove theirs when closed. A process
killed outright (``SIGKILL``, the out-of-memory killer, a scheduler's time
limit) cannot, so every model is given a name (:func:`model_name`) that
GEKKO puts in its folder's name: the process id, its start time and the
host. The first model a later process makes removes every such folder whose
process has gone (:func:`remove_stale`). The name is in place from the
moment GEKKO makes the folder, so no kill can leave an unmarked one.

The command line, once a stop signal has ended its run, removes every
folder of its own process (:func:`remove_own`): a signal can come between
GEKKO making a folder and the session that removes it knowing it. The file
system is the record; there is no registry of open models. A model that is
never closed has its folder removed (:func:`remove`) when it is collected, or
at the latest when the interpreter exits (its session's ``weakref.finalize``,
:class:`paratrooper.gekko.session.GekkoSession`).
"""

from __future__ import annotations

import hashlib
import itertools
import os
import re
import shutil
import tempfile
from pathlib import Path

#: How a run folder of this package ends: ``gk_model<n>_<pid>_<start>_<host>``
#: (GEKKO's own names are ``gk_model<n>``, which the tests look for too).
FOLDER = re.compile(r"gk_model\d+_(\d+)_(\d+)_([0-9a-f]{8})$")

_ids = itertools.count()
_swept = False  # whether this process has removed the stale folders already


def _start_time(pid: int) -> int:
    """The start time of process `pid` in clock ticks since boot (Linux), or 0 where it cannot be read.

    A process id is reused after its process ends; the pair (id, start time) is not.
    """
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as f:
            text = f.read()
    except OSError:
        return 0
    # the command name (field 2) is in parentheses and may hold spaces: count the fields after it
    fields = text[text.rfind(")") + 2 :].split()
    return int(fields[19]) if len(fields) > 19 and fields[19].isdigit() else 0


def _host() -> str:
    """Eight hex digits of this machine's name: a folder shared with another machine or container is not judged."""
    name = os.uname().nodename if hasattr(os, "uname") else ""
    return hashlib.sha1(name.encode()).hexdigest()[:8]


def model_name() -> str:
    """A new GEKKO model name that marks its run folder as this process's; sweeps stale folders the first time."""
    global _swept
    if not _swept:
        _swept = True
        remove_stale()
    pid = os.getpid()
    return f"gk_model{next(_ids)}_{pid}_{_start_time(pid)}_{_host()}"


def remove(folder: str | Path, owner: int | None = None) -> None:
    """Remove the run folder `folder` and all it holds; nothing if it is gone already.

    Parameters
    ----------
    folder : str or Path
        The run folder.
    owner : int, optional
        The id of the process that made it: another process (one forked
        from it, a pool's worker, which holds copies of its models) leaves
        it alone. None removes it whatever the process.
    """
    if owner is None or owner == os.getpid():
        shutil.rmtree(folder, ignore_errors=True)


def _alive(pid: int, started: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # someone else's process (PermissionError): alive, and not ours to judge
        return True
    now = _start_time(pid)
    return not (started and now) or now == started


def remove_own(folder: str | Path | None = None) -> list[Path]:
    """Remove every run folder of this process in `folder` (default: the temporary folder).

    For the end of a process's run only (the command line stopped by a
    signal): a model still open in another thread loses its folder.
    Returns the folders removed.
    """
    root = Path(folder if folder is not None else tempfile.gettempdir())
    host, me, started = _host(), os.getpid(), _start_time(os.getpid())
    removed: list[Path] = []
    try:
        entries = list(os.scandir(root))
    except OSError:
        return removed
    for entry in entries:
        match = FOLDER.search(entry.name)
        if match is None or match.group(3) != host or int(match.group(1)) != me:
            continue
        if started and int(match.group(2)) and int(match.group(2)) != started:
            continue  # an earlier process with this id: remove_stale's to judge
        if entry.is_dir(follow_symlinks=False):
            remove(entry.path)
            removed.append(Path(entry.path))
    return removed


def remove_stale(folder: str | Path | None = None) -> list[Path]:
    """Remove the run folders in `folder` (default: the temporary folder) whose owning process is gone.

    Only folders named by :func:`model_name` on this machine, owned by this
    user, whose process no longer runs (or whose process id now belongs to a
    process started later) are removed. Returns the folders removed.
    """
    root = Path(folder if folder is not None else tempfile.gettempdir())
    removed: list[Path] = []
    try:
        entries = list(os.scandir(root))
    except OSError:
        return removed
    uid = os.getuid() if hasattr(os, "getuid") else None
    host, me = _host(), os.getpid()
    for entry in entries:
        match = FOLDER.search(entry.name)
        if match is None or match.group(3) != host:
            continue
        pid, started = int(match.group(1)), int(match.group(2))
        try:
            if not entry.is_dir(follow_symlinks=False):
                continue
            if uid is not None and entry.stat(follow_symlinks=False).st_uid != uid:
                continue
        except OSError:
            continue
        if pid == me:
            mine = _start_time(me)
            if not (started and mine) or started == mine:
                continue  # this process's own folder (an earlier process with the same id is swept)
        elif _alive(pid, started):
            continue
        remove(entry.path)
        removed.append(Path(entry.path))
    return removed
