"""Reading input files and writing output files safely.

Outputs are checked before any work (:func:`check_outputs`): each must be
writable, not a folder, and neither the same file as an input nor as another
output (compared by resolved path and by inode, so a hard link or a symlink
to an input is caught too). Then

- a regular file (new or existing) is written atomically
  (:func:`write_output`): into a uniquely named temporary file in the same
  folder, renamed over the path only when complete, so a failure leaves the
  old file (or none) and concurrent runs never share a temporary name;
- a symlink is written through: its target is replaced, the link kept;
- a character device or a FIFO (``/dev/null``, ``/dev/stdout``, a named
  pipe) is written to directly and never renamed over;
- ``-`` is the standard output.

A write the system refuses after the checks (a full disk, a folder removed
during the run) is an :class:`~paratrooper.errors.OutputError` naming the
option and the file, with the path left as it was; a streamed CSV keeps its
whole rows (:class:`StreamedCSV`).

JSON is written strictly (:func:`json_text`): an infinite or missing number
is ``null``, never ``Infinity`` or ``NaN``, so any JSON parser reads it.

Inputs are read with a size cap (:data:`MAX_INPUT_BYTES`), so that
``/dev/zero`` or a huge file is a clear error instead of a memory error.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from paratrooper.errors import OutputError, ParameterError, files_exhausted
from paratrooper.validation import file_text

#: The path that means the standard output.
STDOUT = "-"
#: Largest input file read [bytes]: a scenario is a few hundred bytes, a
#: sounding of 10 000 levels about 300 KB.
MAX_INPUT_BYTES = 16 * 1024 * 1024


#: How long a FIFO waits [s]: an output for its reader (one started beside the run opens it within that), a
#: named input for what is written to it.
FIFO_WAIT = 10.0


def read_text(path: str | Path, parameter: str, encoding: str = "utf-8", limit: int = MAX_INPUT_BYTES) -> str:
    """The text of an input file, or a :class:`ParameterError` naming `parameter`.

    At most `limit` bytes are read: a larger file (or an endless one such as
    ``/dev/zero``) is refused. A folder, a missing file or text that does not
    decode are refused too, and so is a name that means a folder
    (:func:`names_folder`: ``day.toml/`` was read as ``day.toml``).
    """
    check_file_name(path, parameter)
    path = Path(path)
    try:
        status = os.stat(path)
        if stat.S_ISFIFO(status.st_mode):
            # read once a run (forget_streams): a scenario's wind table on a FIFO is looked at for its layout and
            # its frame before it is read, and the second open found its writer gone ("nothing was written")
            if _STREAMS is None:  # outside a run (streams_read_once): each read is the next writer's
                data = _fifo_read(path, limit + 1, parameter)
            else:
                key = (status.st_dev, status.st_ino)
                if key not in _STREAMS:
                    _STREAMS[key] = _fifo_read(path, limit + 1, parameter)
                data = _STREAMS[key]
        else:
            with open(path, "rb") as f:
                data = f.read(limit + 1)
    except FileNotFoundError:
        raise ParameterError(parameter, f"file {shown(path)} does not exist") from None
    except IsADirectoryError:
        raise ParameterError(parameter, f"{shown(path)} is a folder, expected a file") from None
    except OSError as exc:
        raise ParameterError(parameter, f"cannot read {shown(path)}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise ParameterError(parameter, f"{shown(path)} is larger than {limit // 2**20} MiB")
    return decoded(data, path, parameter, encoding)


#: The bytes of the FIFOs and pipes read in this run, by their device and inode (:func:`read_text`); None
#: outside a run (:func:`streams_read_once`).
_STREAMS: dict[tuple[int, int], bytes] | None = None


@contextlib.contextmanager
def streams_read_once() -> Iterator[None]:
    """Within the block, a FIFO or pipe read again gives the bytes of its first read (the block's run reads it once).

    A command line's run, or one library call (:func:`~paratrooper.scenario.file.load_jump`); nested, the
    outermost block's. Outside any, each read is its next writer's: a FIFO polled gives each writer's text.
    """
    global _STREAMS
    outer = _STREAMS
    if outer is None:
        _STREAMS = {}
    try:
        yield
    finally:
        if outer is None:
            _STREAMS = None


def forget_streams() -> None:
    """Forget the FIFOs and pipes read in this run: the next read of one is its next writer's."""
    if _STREAMS is not None:
        _STREAMS.clear()


def is_stream(path: str | Path) -> bool:
    """Whether `path` names a FIFO, a pipe, a device or a socket: read once, never sought in (False if it cannot be found)."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):  # missing or unreadable: its reader names it
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def is_pipe(path: str | Path) -> bool:
    """Whether `path` names an anonymous pipe (a descriptor's ``pipe:[inode]``), not a named FIFO of a folder."""
    return os.path.basename(os.path.realpath(path)).startswith("pipe:[")


def _fifo_read(path: Path, most: int, parameter: str) -> bytes:
    """At most `most` bytes of the FIFO `path`: a pipe's, or a named FIFO's once written to within :data:`FIFO_WAIT`.

    A named FIFO's open blocked until a writer came: one nobody wrote held
    the run until it was killed. A pipe (``<(...)``, ``/dev/stdin`` of
    ``a | b``) has its writer, or has ended: it is read as it comes, however
    slowly.
    """
    import select

    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    try:
        if not is_pipe(path):
            ready, _, _ = select.select([fd], [], [], FIFO_WAIT)
            if not ready:
                raise ParameterError(parameter, f"{shown(path)} is a FIFO nothing was written to in {FIFO_WAIT:g} s")
        os.set_blocking(fd, True)
        chunks, size = [], 0
        while size < most:
            chunk = os.read(fd, min(1 << 20, most - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def decoded(data: bytes, path: str | Path, parameter: str, encoding: str = "utf-8-sig", what: str = "") -> str:
    """`data` decoded, or a ParameterError naming `parameter`, the line and the byte that is not UTF-8.

    `what` says what the bytes are, before "text" (``"gzip-compressed "``: the byte is counted decompressed).
    """
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ParameterError(
            parameter,
            f"{shown(path)} is {what}text that is not UTF-8: line {line} has the byte 0x{data[exc.start]:02x} "
            f"(byte {exc.start} of the file{', decompressed' if what else ''}); save it as UTF-8",
        ) from None


def file_origin(path: str | os.PathLike[str]) -> str:
    """The absolute path of a file read now: where it is whatever folder the process moves to later.

    A table keeps it beside the name it was given (its ``source``), so that no output
    is written over it from another folder (``../sounding.csv`` after ``os.chdir``).
    """
    return os.path.abspath(os.fspath(path))


def table_lines(text: str) -> list[tuple[int, list[str]]]:
    """The cells of each line of a CSV table's `text` that holds a header or a row, with its number.

    Lines are numbered from 1, as an editor does; blank lines and lines
    starting with ``#`` are left out. Each line is read on its own, so a
    quote it leaves open ends with it: read as one stream, a quoted cell
    across lines joined them, and the rows no longer matched the lines
    their messages name.
    """
    return [
        (n, line_cells(line))
        for n, line in enumerate(text.splitlines(), 1)
        if line.strip() and not line.lstrip().startswith("#")
    ]


def line_cells(line: str) -> list[str]:
    """The cells of one line of a CSV file, as written (not stripped), quoted cells read as RFC 4180 says.

    A cell in double quotes (``"time","hMSL"``: a spreadsheet's export,
    pandas' ``QUOTE_NONNUMERIC``) is its text without them, and may hold a
    comma; a line without a quote is split at its commas, which is the same
    and the fast way for the many rows of a log.
    """
    if '"' not in line:
        return line.split(",")
    import csv

    return next(csv.reader([line]), [])


def check_row_width(row: list[str], width: int, number: int, where: str, parameter: str) -> None:
    """Refuse a table's row without one cell for each of its header's `width` columns, naming its line.

    Cells beyond the header's are let pass only empty (a trailing comma, as
    spreadsheets write one): a number there is a row the header does not
    describe, most often written with decimal commas (``0,2,5,1,0`` for
    0, 2.5, 1.0), whose cells would be read shifted.
    """
    if len(row) < width:
        raise ParameterError(parameter, f"line {number} of {where} has {len(row)} cells, expected {width}")
    if any(cell.strip() for cell in row[width:]):
        raise ParameterError(
            parameter,
            f"line {number} of {where} has {len(row)} cells, expected {width} as its header names "
            "(a decimal written with a comma is two cells: write decimals with a point)",
        )


def unique_columns(names: list[str], where: str, what: str, parameter: str) -> None:
    """Refuse a table's header that names a column twice.

    Parameters
    ----------
    names : list of str
        The column names, in order (compared as the readers match them:
        stripped and in any case; an unnamed column is not read, and may be repeated).
    where : str
        The file, quoted.
    what : str
        The header, and where it is (``"its header (line 1)"``).
    parameter : str
        The parameter the refusal names (``"log"``, ``"wind_table"``, ...).

    Raises
    ------
    ParameterError
        Naming the column and its two positions (from 1).
    """
    seen: dict[str, int] = {}
    for position, name in enumerate(names, 1):
        key = name.strip().lower()
        if not key:
            continue
        if key in seen:
            # a reader would take one of the two and leave the other unread: which one the file means is a guess
            raise ParameterError(
                parameter,
                f"{where}: {what} names the column {name.strip()!r} twice, as columns {seen[key]} and {position}: "
                "each column must be named once",
            )
        seen[key] = position


def plain(value: Any) -> Any:
    """`value` as a plain JSON value (a ``json.dumps`` default): numpy scalars and arrays, non-finite as None."""
    if isinstance(value, np.generic):
        return strict(value.item())
    if isinstance(value, np.ndarray):
        return strict(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def strict(value: Any) -> Any:
    """`value` with every non-finite float replaced by None, in nested dicts, lists and tuples.

    A string with lone surrogates (a path the file system could not decode)
    is written as :func:`~paratrooper.validation.file_text` writes it: I-JSON
    (RFC 7493) has no lone surrogate, and strict readers refuse one.
    """
    if isinstance(value, str):
        return file_text(value)
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, np.generic):
        return strict(value.item())
    if isinstance(value, np.ndarray):
        return strict(value.tolist())
    if isinstance(value, Mapping):
        return {strict(k): strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    return value


def csv_number(value: float) -> str:
    """A number as a CSV cell: 10 significant digits, empty for NaN, and never ``-0`` (a zero's sign is no datum)."""
    return "" if math.isnan(value) else f"{value + 0.0:.10g}"


def json_text(data: Any, indent: int | None = 2) -> str:
    """`data` as strict JSON: infinite and missing (NaN) numbers are ``null``.

    Raises
    ------
    TypeError
        If `data` holds something that is not a number, string, bool, None,
        dict, list, tuple or numpy value.
    """
    return json.dumps(strict(data), indent=indent, allow_nan=False, default=plain)


@dataclass(frozen=True)
class Target:
    """Where an output goes, found by :func:`check_outputs`.

    Attributes
    ----------
    option : str
        The option that named it (for messages), e.g. ``--csv``.
    path : Path or None
        The file to write (a symlink resolved to its target); None for the standard output.
    stream : bool
        Whether it is written directly: the standard output, a character device or a FIFO.
    given : str
        The path as the user gave it (``out/jump.json``, a symlink's own name), for the ``wrote`` line.
    """

    option: str
    path: Path | None
    stream: bool
    given: str = ""

    def __str__(self) -> str:
        return "standard output" if self.path is None else str(self.path)


def distinct_names(paths: list[str | Path]) -> list[str]:
    """Each path by its name, with as many of its folders before it as tell it from the others.

    FlySight 2 names every log ``TRACK.CSV``: three jumps' folders, each
    ``24-08-03_10-47-41/TRACK.CSV`` and so on, are told apart by the folder.
    """
    # a log named twice (one line per jump of it) is one log: its name was lengthened to its whole path, and an
    # absolute one shown as '//work/...' (the root's '/' joined by another)
    unique = list(dict.fromkeys(Path(p) for p in paths))
    parts = [p.parts for p in unique]
    depth = [1] * len(parts)
    while True:
        names = [Path(*q[-d:]).as_posix() for q, d in zip(parts, depth, strict=True)]
        repeated = [i for i, n in enumerate(names) if names.count(n) > 1 and depth[i] < len(parts[i])]
        if not repeated:
            named = dict(zip(unique, names, strict=True))
            return [file_text(named[Path(p)]) for p in paths]
        for i in repeated:
            depth[i] += 1


def shown(path: str | Path, longest: int = 80) -> str:
    """`path` quoted for a message, its middle cut out if it is long."""
    text = str(path)
    if len(text) > longest:
        text = text[: longest // 2 - 2] + "..." + text[-(longest // 2 - 1) :]
    return repr(text)


def check_suffix(option: str, path: str | Path, allowed: tuple[str, ...]) -> str:
    """The suffix of `path` (lower case, without its dot) if it is one of `allowed`, which a reader opens it by.

    Raises
    ------
    ParameterError
        Naming `option` and the path as typed (a folder's ``.`` has no such
        suffix either). A device or a FIFO (``/dev/null``) takes any name,
        and is written in the first of `allowed`.
    """
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in allowed and is_stream(path):
        return allowed[0]  # a device or a FIFO takes any name (/dev/null): written in the first format
    words = ", ".join(f".{a}" for a in allowed[:-1]) + f" or .{allowed[-1]}" if len(allowed) > 1 else f".{allowed[0]}"
    if suffix not in allowed:
        stem = Path(path).name.lower().lstrip(".")
        if stem in allowed:  # ".html": the suffix alone, which Python reads as a hidden file's name
            raise ParameterError(option, f"needs a file name before {words}, got {shown(path)}")
        raise ParameterError(option, f"must end in {words}, got {shown(path)}")
    return suffix


def _identity(path: Path) -> tuple[str, tuple[int, int] | None]:
    """The resolved path and the (device, inode) of an existing file."""
    resolved = os.path.realpath(path)
    try:
        st = os.stat(resolved)
    except OSError:
        return resolved, None
    return resolved, (st.st_dev, st.st_ino)


def _standard_output() -> tuple[int, int] | None:
    return _identity_of(sys.stdout)


def _standard_error() -> tuple[int, int] | None:
    return _identity_of(sys.stderr)


def _identity_of(stream: Any) -> tuple[int, int] | None:
    """The device and inode a standard stream writes to, or None (a stream without a descriptor: a test's capture)."""
    try:
        st = os.fstat(stream.fileno())
    except (OSError, ValueError, AttributeError):
        return None
    return st.st_dev, st.st_ino


def _is_device(stream: Any) -> bool:
    """Whether a standard stream writes to a device (a terminal, /dev/null), not a file or a pipe.

    False for one without a descriptor (a test's capture).
    """
    try:
        return stat.S_ISCHR(os.fstat(stream.fileno()).st_mode)
    except (OSError, ValueError, AttributeError):
        return False


def _mixed(name: str) -> str:
    """The refusal of the standard output as an output while the standard error writes to the same file (2>&1)."""
    # '-' was taken there, the JSON among the progress lines, while /dev/stdout was refused as the standard error
    return (
        f"cannot be the file both the standard output and the standard error write to ({name}, 2>&1), where the "
        "progress and messages go: give a file"
    )


def _open_descriptor(text: str, path: Path) -> bool:
    """Whether `text` names an open file descriptor (``/dev/stdout``, ``/dev/fd/3``, ``/proc/self/fd/1``)."""
    return str(path).startswith("/proc/") or text.startswith(("/dev/std", "/dev/fd/", "/proc/"))


def check_name(option: str, given: Any, what: str) -> None:
    """Refuse a path that is neither a str nor a path object: ``str(None)`` is a name too, and ``./None`` was written."""
    if not isinstance(given, (str, os.PathLike)) or (
        isinstance(given, os.PathLike) and not isinstance(given, Path) and isinstance(os.fspath(given), bytes)
    ):
        # a path object of bytes as bytes are: pathlib's TypeError named no parameter
        raise ParameterError(option, f"must be {what} (a str or a path), got {type(given).__name__}")
    if given == "":  # '' wrote the figures into the current folder, where the command line refuses it
        raise ParameterError(option, f"must be {what}, got ''")


def names_folder(text: str) -> bool:
    """Whether the name `text`, as typed, names a folder: it ends with a separator, ``.`` or ``..``.

    ``Path`` and ``realpath`` drop what says so (``out/``, ``out/.`` are ``out``).
    """
    return text.endswith(("/", os.sep)) or os.path.basename(text) in (os.curdir, os.pardir)


def check_file_name(path: str | Path, parameter: str) -> None:
    """Refuse an input file named as a folder (:func:`names_folder`), before a ``Path`` drops what says so.

    An empty name is refused too: a scenario's ``wind_table = ""`` was its own folder; and a name holding a
    NUL character, which no file has (the system's "embedded null byte", a bare ValueError); and a name that
    is no str or path (bytes: pathlib's TypeError named no parameter), as every reader refuses it.
    """
    check_name(parameter, path, "a file name")
    if "\0" in str(path):
        raise ParameterError(parameter, f"{shown(str(path))} is not a file name: it holds a NUL character")
    if isinstance(path, str) and names_folder(path):
        raise ParameterError(parameter, f"{shown(path)} names a folder, expected a file")


def folder_meant(text: str) -> str:
    """The refusal of an output file named as a folder (:func:`names_folder`: ``out/``, ``out/.``)."""
    return f"{shown(text)} names a folder: give a file name"


def _check_one(option: str, given: str | Path, stdout_ok: bool = True) -> Target:
    check_name(option, given, "a file name")
    text = str(given)
    if text == STDOUT:
        out = _standard_output()
        if out is not None and out == _standard_error() and not _is_device(sys.stdout):
            # a terminal, or /dev/null, both write to is the standard output's
            raise ParameterError(option, _mixed(shown(text)))
        return Target(option, None, True)
    if not text or "\0" in text:
        raise ParameterError(option, f"{text!r} is not a file name")
    name = shown(text)
    try:
        st = os.stat(text)  # through any symlink
    except (FileNotFoundError, NotADirectoryError):
        st = None
    except OSError as exc:
        raise ParameterError(option, f"cannot write {name}: {exc.strerror or exc}") from None
    path = Path(os.path.realpath(text))  # a symlink is written through to its target
    if st is None:
        # realpath drops a trailing '/' or '/.' and walks '..' through a folder that does not exist: 'new.csv/',
        # 'keep.csv/.' and 'missing/../x.csv' were written as 'new.csv', over 'keep.csv', and as 'x.csv'
        if names_folder(text):
            raise ParameterError(option, folder_meant(text))
        folder = os.path.dirname(text)
        if folder and not os.path.isdir(folder):
            raise ParameterError(option, _no_folder(Path(folder)))
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise ParameterError(option, f"{name} is a folder, expected a file path")
        identity = (st.st_dev, st.st_ino)
        # /dev/null takes anything, whoever else writes to it
        if identity != _identity(Path(os.devnull))[1]:
            shared_terminal = stat.S_ISCHR(st.st_mode) and identity == _standard_output()
            if identity == _standard_error() and not shared_terminal:
                # the standard error's file by any name (/dev/stderr, //dev/stderr, a link to it, the file 2>&1
                # writes to): under 2>&1 it is the standard output's too, and taken for '-' the JSON went among
                # the progress lines (a terminal both write to is the standard output's, as '-')
                if identity == _standard_output():
                    raise ParameterError(option, _mixed(name))
                raise ParameterError(
                    option, f"cannot be the standard error ({name}), where the progress and messages go: give a file"
                )
            if identity == _standard_output():
                if stdout_ok:  # /dev/stdout, /dev/fd/1: as '-'
                    return Target(option, None, True)
                # written by its name, it was interleaved with the report printed there (guide --json /dev/stdout)
                raise ParameterError(
                    option, f"cannot be the standard output ({name}), where the report goes: give a file"
                )
        stream = stat.S_ISCHR(st.st_mode) or stat.S_ISFIFO(st.st_mode) or stat.S_ISSOCK(st.st_mode)
        if stream or (stat.S_ISREG(st.st_mode) and _open_descriptor(text, path)):
            # written by the name given (a pipe behind /dev/stdout has no other), never renamed over
            if not os.access(text, os.W_OK):
                raise ParameterError(option, f"cannot write {name}: permission denied")
            if stat.S_ISCHR(st.st_mode):
                # a device that cannot be opened (/dev/tty without a terminal) was found after the work; opened
                # and closed, a device loses nothing (a FIFO's reader would see its end: it is tried when written)
                try:
                    os.close(os.open(text, os.O_WRONLY | os.O_NONBLOCK))
                except OSError as exc:
                    raise ParameterError(option, f"cannot write {name}: {exc.strerror or exc}") from None
            return Target(option, Path(text), True, text)
        if not stat.S_ISREG(st.st_mode):
            raise ParameterError(option, f"{name} is not a regular file, a character device or a FIFO")
        # a file gone since the stat (another run moving its output) is a new file, not a read-only one
        if not os.access(path, os.W_OK) and os.path.lexists(path):
            raise ParameterError(option, f"cannot write {name}: the file is read-only")
    if not path.parent.is_dir():
        if os.path.islink(text):  # written through to its target, whose folder is the one missing
            raise ParameterError(
                option, f"{name} is a symlink to {shown(path)}, whose folder {shown(path.parent)} does not exist"
            )
        raise ParameterError(option, _no_folder(Path(text).parent))
    _probe(option, path, name, exists=st is not None)
    return Target(option, path, False, text)


def _unmade(path: Path, exc: OSError) -> str:
    """Why the folder `path` could not be made, from the refusal `exc` of ``mkdir``.

    /proc refuses a new folder as if it did not exist (ENOENT, to root as
    well): the system's "No such file or directory", or a missing parent,
    would name a folder that is there.
    """
    if isinstance(exc, FileNotFoundError):
        if path.parent.is_dir():
            return f"its folder {shown(path.parent)} cannot hold a new folder"
        return f"its folder {shown(path.parent)} does not exist"
    return exc.strerror or str(exc)


def _no_folder(folder: Path) -> str:
    """Why `folder`, an output's, cannot hold it: it does not exist, or it is something else (a file)."""
    if os.path.lexists(folder):
        return f"{shown(folder)} is not a folder"
    return f"folder {shown(folder)} does not exist"


def _probe(option: str, path: Path, name: str, exists: bool) -> None:
    """Create (and remove) a temporary file beside `path`, and one of its name if new, to prove both writable.

    The name is tried in a temporary folder beside `path`, never as `path`
    itself: another run may be renaming its finished file onto `path`, and
    a probe made and removed there would delete that run's output.
    """
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".paratrooper-", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
        if not exists:
            folder = tempfile.mkdtemp(dir=path.parent, prefix=".paratrooper-")
            try:
                fd = os.open(os.path.join(folder, path.name), os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
                os.close(fd)
                os.unlink(os.path.join(folder, path.name))
            finally:
                os.rmdir(folder)
    except OSError as exc:
        raise ParameterError(option, f"cannot write {name}: {exc.strerror or exc}") from None


def check_outputs(
    outputs: Mapping[str, str | Path | None],
    inputs: Mapping[str, str | Path | None] | None = None,
    stdout: tuple[str, ...] = (),
) -> dict[str, Target]:
    """Check every output path before any work, and say where each goes.

    Parameters
    ----------
    outputs : mapping of option to path
        The outputs by the option that names them (``{"--csv": "o.csv"}``);
        None entries are skipped.
    inputs : mapping of option to path, optional
        The input files (scenario, wind table, track log): no output may be one of them.
    stdout : tuple of str
        The options that may be ``-`` (the standard output); at most one output may be.

    Returns
    -------
    dict of option to Target

    Raises
    ------
    ParameterError
        Naming the option, if an output is a folder, not writable, in a
        missing folder, an input, or the same file as another output.
    """
    inputs = inputs or {}
    targets: dict[str, Target] = {}
    seen: dict[Any, str] = {}

    def identify(option: str, path: Path) -> list[Any]:
        resolved, inode = _identity(path)
        return [key for key in (resolved, inode) if key is not None]

    for option, path in inputs.items():
        if path is not None and str(path) != STDOUT:
            seen.update(dict.fromkeys(identify(option, Path(path)), option))
    to_stdout = None
    for option, given in outputs.items():
        if given is None:
            continue
        if str(given) == STDOUT:
            if option not in stdout:
                raise ParameterError(option, "cannot be the standard output '-': give a file name")
            if to_stdout is not None:
                raise ParameterError(option, f"only one output can be the standard output; {to_stdout} is")
            to_stdout = option
        target = _check_one(option, given, option in stdout)
        if target.path is None and to_stdout not in (None, option):
            raise ParameterError(option, f"only one output can be the standard output; {to_stdout} is")
        if target.path is None:
            to_stdout = option
        # a device (/dev/null) may take several outputs; a FIFO may not: its one reader got the first output, and
        # the second waited for a reader that never came, after the run
        fifo = target.stream and target.path is not None and stat.S_ISFIFO(os.stat(target.path).st_mode)
        if target.path is not None and (not target.stream or fifo):
            keys = identify(option, target.path)
            for key in keys:
                if key in seen:
                    other = seen[key]
                    what = "the input" if other in inputs else "also the output"
                    raise ParameterError(option, f"{shown(given)} is {what} {other}: give another file")
            seen.update(dict.fromkeys(keys, option))
        targets[option] = target
    return targets


def check_folder(
    option: str,
    folder: str | Path,
    names: tuple[str, ...],
    inputs: Mapping[str, Any],
    outputs: Mapping[str, Any] | None = None,
) -> Path:
    """Check an output folder (it is made if missing, in an existing folder) and the files `names` in it.

    `outputs` are the run's other outputs, by option (paths or :class:`Target`
    values from :func:`check_outputs`): the folder may be none of them, and
    none of them may be a file `names` would write.

    Raises
    ------
    ParameterError
        If `folder` is a file, cannot be written or made, is another output,
        or a file in `names` would be an input or another output.
    """
    if str(folder) == STDOUT:  # everywhere else "-" is the standard output, which holds no folder of figures
        raise ParameterError(option, "is a folder for the files; '-' (the standard output) cannot hold them")
    check_name(option, folder, "a folder's name")
    path = Path(folder)
    name = shown(folder)
    taken: dict[str, str] = {}
    for other, given in (outputs or {}).items():
        where = given.path if isinstance(given, Target) else given
        if where is not None and str(where) != STDOUT:
            taken[os.path.realpath(where)] = other
    try:
        st = os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        st = None
    except OSError as exc:  # a name too long, a loop of links
        raise ParameterError(option, f"cannot write {name}: {exc.strerror or exc}") from None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        # before the other outputs: /dev/null beside --kml /dev/null was "also the output --kml"
        raise ParameterError(option, f"{name} exists and is not a folder")
    if os.path.realpath(path) in taken:
        raise ParameterError(option, f"{name} is also the output {taken[os.path.realpath(path)]}: give another folder")
    for file in names:
        owner = taken.get(os.path.realpath(path / file))
        if owner is not None:
            raise ParameterError(option, f"{shown(path / file)} would also be the output {owner}: give another file")
    if st is None:
        if not path.parent.is_dir():
            raise ParameterError(option, _no_folder(path.parent))
        if not os.access(path.parent, os.W_OK | os.X_OK):
            raise ParameterError(option, f"cannot make {name}: permission denied")
        try:  # access() grants root everything, and /proc refuses every new folder: try it, leave nothing
            os.mkdir(path)
            os.rmdir(path)
        except OSError as exc:
            raise ParameterError(option, f"cannot make {name}: {_unmade(path, exc)}") from None
        return path
    if not os.access(path, os.W_OK | os.X_OK):
        raise ParameterError(option, f"cannot write in {name}: permission denied")
    check_outputs({f"{option} {name}": path / name for name in names}, inputs)
    return path


def make_folder(folder: str | Path, option: str = "folder") -> Path:
    """Make an output folder if missing, in its existing parent; a refusal is an :class:`OutputError` naming `option`.

    The folder was checked before the work (:func:`check_folder`), its
    parent there then; what can still fail here is the machine (a full disk,
    the parent removed since, which is not made again: the user removed it).
    """
    check_name(option, folder, "a folder's name")
    path = Path(folder)
    try:
        path.mkdir(exist_ok=True)
    except OSError as exc:
        raise OutputError(option, f"cannot make {shown(path)}: {_unmade(path, exc)}") from None
    return path


def _mode() -> int:
    """Permissions of a new file: 0o666 less the umask (read from /proc where it can be, as os.umask sets it)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return 0o666 & ~int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def write_output(
    target: Target | str | Path,
    write: Callable[[IO[Any]], Any],
    binary: bool = False,
    option: str = "output",
    inputs: Mapping[str, str | Path | None] | None = None,
) -> None:
    """Write an output with `write(file)`, atomically for a regular file.

    A path (not a checked :class:`Target`) is checked first
    (:func:`check_outputs`), against the `inputs` it must not be (a jump's
    own wind table: :func:`paratrooper.scenario.jump.jump_inputs`).

    A regular file is written into a unique temporary file in its folder
    (``tempfile.mkstemp``), flushed to disk and renamed over the path; on
    any error (or Ctrl-C) the temporary file is removed and the path is
    untouched. A symlink's target is replaced; a device, a FIFO or the
    standard output is written directly.

    Raises
    ------
    OutputError
        Naming the option and the file, if the system refuses the write (a
        full disk, a folder removed since the outputs were checked); the
        path is then as it was.
    """
    if not isinstance(target, Target):
        check_name(option, target, "a file name")  # None is no output to skip here: it wrote ./None
        target = check_outputs({option: target}, inputs, stdout=(option,))[option]
    try:
        _write(target, write, binary)
    except BrokenPipeError:  # the reader went away: the command line stops quietly
        raise
    except OSError as exc:
        fault = files_exhausted(exc)
        if fault is not None:  # the machine's open-files limit, as a solve meeting it says (not the file's)
            raise fault from None
        raise write_error(target, exc) from None


def write_error(target: Target, exc: OSError) -> OutputError:
    """The one-line error of a refused write to `target`: the option, the file and the system's reason."""
    reason = exc.strerror or str(exc)
    # the path as typed: a file-size limit's refusal named the file by its whole resolved path
    where = "the standard output" if target.path is None else shown(target.given or target.path)
    if isinstance(exc, (FileNotFoundError, NotADirectoryError)) and target.path is not None:
        reason = f"its folder {shown(target.path.parent)} no longer exists"
    return OutputError(target.option, f"cannot write {where}: {reason}")


def _write(target: Target, write: Callable[[IO[Any]], Any], binary: bool) -> None:
    if target.path is None:
        out = sys.stdout.buffer if binary else sys.stdout
        write(out)
        out.flush()
        return
    if target.stream:
        with _open(target.path, binary) as f:
            write(f)
        return
    tmp = _staged(target, write, binary)
    try:
        os.replace(tmp, target.path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _staged(target: Target, write: Callable[[IO[Any]], Any], binary: bool) -> str:
    """`write` into a new temporary file beside the regular file `target`, on disk with its mode: the temporary's name."""
    path = target.path
    assert path is not None
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        mode = _mode()
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name[:40]}.", suffix=".tmp")
    try:
        with _open(fd, binary) as f:
            write(f)
            f.flush()
            os.fchmod(f.fileno(), mode)
            os.fsync(f.fileno())
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return tmp


def write_outputs(outputs: list[tuple[Target, Callable[[IO[Any]], Any], bool]]) -> None:
    """Write several outputs, each ``(target, write, binary)`` as :func:`write_output` takes them, all or none.

    Every regular file is written into its temporary file first, then the
    devices and the standard output, and the temporary files are renamed
    over their paths only when all of them are written: a write refused on
    the way (a full disk, ``/dev/full``) leaves every file as it was. A
    device or the standard output written before the refusal keeps what it got.

    Raises
    ------
    OutputError
        As :func:`write_output`, naming the first output refused.
    """
    staged: list[tuple[str, Path, Target]] = []
    try:
        for target, write, binary in outputs:
            if target.path is not None and not target.stream:
                try:
                    staged.append((_staged(target, write, binary), target.path, target))
                except OSError as exc:
                    raise write_error(target, exc) from None
        for target, write, binary in outputs:
            if target.path is None or target.stream:
                write_output(target, write, binary)
        while staged:
            tmp, path, target = staged[0]
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise write_error(target, exc) from None
            staged.pop(0)
    finally:
        for tmp, _, _ in staged:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _fifo_writer(path: Path) -> int:
    """A descriptor writing into the FIFO `path` once a reader has it open, or ``ENXIO`` after :data:`FIFO_WAIT`."""
    import time

    deadline = time.monotonic() + FIFO_WAIT
    while True:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as exc:
            if exc.errno != errno.ENXIO:
                raise
            if time.monotonic() > deadline:
                raise OSError(errno.ENXIO, f"the FIFO has no reader (waited {FIFO_WAIT:g} s)") from None
            time.sleep(0.05)
            continue
        os.set_blocking(fd, True)
        return fd


def _open(file: Path | int, binary: bool) -> IO[Any]:
    """`file` opened for writing; a regular file behind a descriptor name (``/dev/stderr``) is appended to.

    A FIFO is waited on for a reader :data:`FIFO_WAIT` at most, then
    refused: its open blocked, after the run's work, until the run was killed.
    """
    if not isinstance(file, int) and stat.S_ISFIFO(os.stat(file).st_mode):
        file = _fifo_writer(file)
    append = not isinstance(file, int) and os.path.isfile(file)
    if binary:
        return open(file, "ab" if append else "wb")
    # a path the file system could not decode (a Latin-1 log's name, quoted in a KML or a map) holds lone
    # surrogates, which UTF-8 cannot write: escaped, as file_text writes a name
    return open(file, "a" if append else "w", encoding="utf-8", errors="backslashreplace", newline="")


def atomic_write(path: str | Path | Target, write: Callable[[IO[str]], Any]) -> None:
    """Write text to `path` with `write(file)` (see :func:`write_output`)."""
    write_output(path, write)


class StreamedCSV:
    """A CSV file written row by row, in place, so that a killed run leaves the rows so far.

    The file is locked (``flock``) while it is written, so a second run given
    the same file is refused instead of mixing its rows in, and it is
    truncated only when the first rows come: a run that fails before them
    leaves a file that was there as it was, and removes one it made
    (:meth:`discard_if_empty`). A device, a FIFO or the standard output is
    written as it is. Rows go to the file unbuffered, so that a refused write
    (a full disk) leaves only whole rows in a regular file.
    """

    written = False
    created = False
    #: Bytes of whole rows written to a regular file.
    whole = 0

    def __init__(self, target: Target) -> None:
        self.target = target
        self.fd: int | None = None
        if target.path is None:
            self.own = False
            return
        self.own = True
        flags = os.O_WRONLY | os.O_CREAT | getattr(os, "O_CLOEXEC", 0)
        if target.stream:  # a device, a pipe, or a file behind a descriptor name: appended to, as a shell would
            flags |= os.O_APPEND
        self.created = not os.path.lexists(target.path)
        if target.stream and stat.S_ISFIFO(os.stat(target.path).st_mode):
            # a FIFO no one reads blocked the open for ever, before the first sample; waited on as every output's is
            try:
                fd = _fifo_writer(target.path)
            except OSError as exc:
                raise write_error(target, exc) from None
            self.fd = fd
            return
        try:
            fd = os.open(target.path, flags, _mode())
        except OSError as exc:
            raise ParameterError(target.option, f"cannot write {shown(target.path)}: {exc.strerror}") from None
        if not target.stream:
            try:
                import fcntl

                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                raise ParameterError(
                    target.option, f"{shown(target.path)} is being written by another run: give another file"
                ) from None
            except ImportError:  # pragma: no cover - not POSIX
                pass
        self.fd = fd

    @property
    def closed(self) -> bool:
        return self.own and self.fd is None

    def _start(self) -> None:
        """Empty a regular file before its first rows (the lock is held)."""
        if self.fd is not None and not self.target.stream and not self.written:
            os.ftruncate(self.fd, 0)
        self.written = True

    def write(self, text: str) -> None:
        """Write `text` (whole rows) to the file at once.

        Raises
        ------
        OutputError
            If the system refuses the write (a full disk): a regular file is
            cut back to its last whole row, so that what it holds is complete.
        """
        try:
            if not self.written:
                self._start()
            if self.fd is None:
                sys.stdout.write(text)
                sys.stdout.flush()
                return
            data = memoryview(text.encode("utf-8"))
            while data:
                data = data[os.write(self.fd, data) :]
        except BrokenPipeError:
            raise
        except OSError as exc:
            if self.fd is not None and not self.target.stream:
                with contextlib.suppress(OSError):
                    os.ftruncate(self.fd, self.whole)
            raise write_error(self.target, exc) from None
        if not self.target.stream:
            self.whole += len(text.encode("utf-8"))

    def write_header(self, text: str) -> None:
        """Write `text`, the header row, before the run's work: a refused write is an input's error.

        Raises
        ------
        ParameterError
            With :meth:`write`'s message, if the system refuses the write (a
            full disk, ``/dev/full``): not an :class:`OutputError`, whose
            exit status 1 says the work was done, as none was. Nothing of
            the file is kept, so :meth:`discard_if_empty` leaves it as it
            was (removed if this run made it).
        """
        try:
            self.write(text)
        except OutputError as exc:
            self.written = False
            raise ParameterError(exc.parameter, exc.message) from None

    def close(self) -> None:
        """Close the file.

        Raises
        ------
        OutputError
            If the file (or its folder) was removed while it was written: its
            rows went to a file no name reaches, and announcing it would be false.
        """
        if self.fd is not None:
            if not self.written:  # a run that wrote nothing leaves an empty file, as asked
                self._start()
            path = None if self.target.stream else self.target.path
            gone = path is not None and not _same_file(path, self.fd)
            os.close(self.fd)
            self.fd = None
            if gone and path is not None:
                raise OutputError(
                    self.target.option, f"cannot write {shown(path)}: it, or its folder, was removed during the run"
                )

    def discard_if_empty(self) -> None:
        """For a run that failed before its first row: the file as it was (removed if this run made it)."""
        if self.fd is None or self.written:
            self.close()
            return
        os.close(self.fd)
        self.fd = None
        if self.created and not self.target.stream and self.target.path is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.target.path)


def _same_file(path: Path, fd: int) -> bool:
    """Whether `path` still names the file open as `fd`."""
    try:
        here, there = os.stat(path), os.fstat(fd)
    except OSError:
        return False
    return (here.st_dev, here.st_ino) == (there.st_dev, there.st_ino)


@contextlib.contextmanager
def streamed(target: Target) -> Iterator[StreamedCSV]:
    """:class:`StreamedCSV` as a context manager."""
    stream = StreamedCSV(target)
    try:
        yield stream
    finally:
        stream.close()
