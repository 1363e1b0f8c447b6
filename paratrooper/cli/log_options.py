"""What ``paratrooper track`` and ``paratrooper fit`` share: the log's options, reading it, finding its jump, the figures."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from pathlib import Path
from typing import Any, NoReturn, TextIO

from paratrooper.cli.options import announce, number_option, whole_option
from paratrooper.errors import ParameterError
from paratrooper.validation import counted

#: The logs a subcommand reads, as its help names them.
LOG_HELP = "FlySight 1 CSV, FlySight 2 TRACK.CSV, Skyderby CSV, GPX or plain CSV log"


def add_log_parser(sub: Any, name: str, help: str, description: str, many: bool = False) -> argparse.ArgumentParser:
    """A subcommand that reads a log (or, `many`, one or more): the parser, with the log and how its fixes are read."""
    parser = sub.add_parser(name, help=help, description=description)
    add_log_options(parser, many)
    return parser


def add_log_options(parser: argparse.ArgumentParser, many: bool = False) -> None:
    """The log (one or more if `many`) and how its fixes are read."""
    if many:
        parser.add_argument(
            "log",
            type=Path,
            nargs="+",
            metavar="LOG",
            help=LOG_HELP + " (one or more; a folder stands for the .CSV logs in it)",
        )
    else:
        parser.add_argument("log", type=Path, metavar="LOG", help=LOG_HELP)
    read = parser.add_argument_group("reading the log")
    read.add_argument("--no-sensor", action="store_true", help="do not read a FlySight 2 SENSOR.CSV beside the log")
    read.add_argument(
        "--min-satellites",
        type=whole_option,
        default=4,
        metavar="N",
        help="fewest satellites of a usable fix (default 4)",
    )
    read.add_argument(
        "--max-h-acc",
        type=number_option,
        default=50.0,
        metavar="M",
        help="largest hAcc of a usable fix [m] (default 50)",
    )
    read.add_argument(
        "--max-v-acc",
        type=number_option,
        default=50.0,
        metavar="M",
        help="largest vAcc of a usable fix [m] (default 50)",
    )
    read.add_argument(
        "--max-s-acc",
        type=number_option,
        default=5.0,
        metavar="M_S",
        help="largest sAcc of a usable fix [m/s] (default 5)",
    )


def log_files(paths: list[Path] | Path) -> tuple[list[Path], list[Path | None]]:
    """The logs named, a folder standing for the logs in it (regular ``*.CSV`` files at any depth but ``SENSOR.CSV``).

    Returns the files, and for each the folder it was found in (None: named itself).
    """
    found: list[Path] = []
    folders: list[Path | None] = []
    for path in [paths] if isinstance(paths, Path) else paths:
        if os.path.isdir(path):  # False for a name too long (Path's is_dir raised OSError): the reader says so
            # regular files only: a folder named sub.CSV, a FIFO or a dangling link in it stopped the whole run
            inside = sorted(
                p
                for p in Path(path).rglob("*")
                if p.suffix.lower() == ".csv" and p.name.upper() != "SENSOR.CSV" and p.is_file()
            )
            if not inside:
                raise ParameterError("LOG", f"the folder {str(path)!r} holds no .CSV log")
            found += inside
            folders += [Path(path)] * len(inside)
        else:
            found.append(Path(path))
            folders.append(None)
    return found, folders


def check_distinct(logs: list[Path], folders: list[Path | None] | None = None) -> list[Path]:
    """`logs`, each once: a log named twice (or a folder and a log in it) is refused with both places named.

    The same jump counted twice would make a jumper's drag spread look
    smaller than it is, and a table list one jump as two. `folders` gives
    the folder a log was found in (:func:`log_files`), which the message
    names: the user typed the folder, not the file.
    """
    import hashlib
    import os

    def named(i: int) -> str:
        folder = folders[i] if folders else None
        return repr(str(logs[i])) + ("" if folder is None else f", in the folder {str(folder)!r},")

    seen: dict[str, int] = {}
    for i, path in enumerate(logs):
        first = seen.setdefault(os.path.realpath(path), i)
        if first != i:
            raise ParameterError(
                f"LOG {i + 1}", f"{named(i)} is LOG {first + 1} again ({named(first).rstrip(',')}): give each log once"
            )
    # A copy under another name is the same jump too. Only logs of one size can be copies, so only
    # those are read here: the reader reads every log anyway, and a folder of logs is not read twice.
    sizes: dict[int, list[int]] = {}
    for i, path in enumerate(logs):
        with contextlib.suppress(OSError):  # the reader names what is wrong with it
            if os.path.isfile(path):
                sizes.setdefault(os.path.getsize(path), []).append(i)
    contents: dict[bytes, int] = {}
    for i in sorted(i for alike in sizes.values() if len(alike) > 1 for i in alike):
        try:
            with open(logs[i], "rb") as f:
                digest = hashlib.sha256(f.read()).digest()
        except OSError:
            continue
        first = contents.setdefault(digest, i)
        if first != i:
            raise ParameterError(
                f"LOG {i + 1}",
                f"{named(i)} holds the same bytes as LOG {first + 1} ({named(first).rstrip(',')}), a copy of the "
                "same jump: give each log once",
            )
    return logs


#: A fix in motion [m/s]: faster than a logger at rest reads (up to 1 m/s) or a jumper walks, as in the
#: aircraft, the free fall and the canopy flight. Only these fixes tell two logs' velocities apart: at rest,
#: any two logs read receiver noise about zero.
MOVING_SPEED = 10.0
#: Two logs whose velocities in motion differ fix for fix by a median under this [m/s] are one jump. A copy
#: differs by its exporter's rounding, up to half the last digit a component: a median of 0.05 m/s in 3D
#: for velocities rounded to 0.1 m/s, 0.08 m/s for a normal jitter of 0.05 m/s. Two receivers differ by
#: their noise (0.3 m/s a component each: a median of 0.65 m/s), two jumps by metres per second: on the
#: shared logs (docs/validation_tracks.md, "A jumper's drag from many jumps") the horizontal and vertical
#: speeds of two different jumps came no closer than 4.6 m/s (J3 and J6) under the clock that lines them up.
COPY_VELOCITY = 0.25
#: Decimals of the degrees two logs' fixes are compared at in 2D, alone, as a copy rounded to them keeps
#: its positions: 1e-5 degrees (1.1 m). A GPX copy, without velocities, with a shifted clock and its
#: positions to 1e-5 degrees passed as a second jump. Different jumps of the shared and Skyderby logs
#: share at most 1.1 % of their positions at this rounding (two of one day's: 0.12 %), half is a copy.
COPY_DECIMALS = 5
#: ... over at least this many fixes in motion: a minute at 5 Hz. Over 20 s of their climbs in the aircraft,
#: two of the shared jumps of one day agreed to 0.41 m/s, over 10 s to 0.31 m/s.
COPY_FIXES = 300
#: The step [s] of the grid on which two logs' clocks are first lined up, before their fixes are.
ALIGN_STEP = 1.0


class _Motion:
    """A log's velocities, and those of its fixes in motion, lined up against another's by :func:`_same_motion`."""

    def __init__(self, track: Any) -> None:
        import numpy as np

        from paratrooper.logs import signals

        self.t = np.asarray(track.t, dtype=float)
        # the horizontal speed and the vertical, not the components: a copy mirrored or turned (velE negated,
        # the longitudes mirrored) kept every speed and passed as a second jump
        horizontal = np.hypot(np.asarray(track.vel_north, dtype=float), np.asarray(track.vel_east, dtype=float))
        self.velocity = np.column_stack([horizontal, np.asarray(track.vel_down, dtype=float)])
        self.moving = np.flatnonzero(np.asarray(track.speed) >= MOVING_SPEED)
        self.spacing = signals.spacing(self.t) if self.t.size > 1 else float("inf")
        self.utc = track.utc if track.has_utc else None
        self._spectra: dict[int, Any] = {}

    def spectra(self, size: int) -> Any:
        """Fourier transforms, `size` long, of the fixes in motion on the grid of :data:`ALIGN_STEP`.

        The columns: the mask of fixes in motion, the squared speed, the horizontal and vertical speeds there
        (the nearest fix within half a step or half a spacing, zero elsewhere).
        """
        import numpy as np

        if size not in self._spectra:
            grid = np.arange(int(self.t[-1] / ALIGN_STEP) + 1) * ALIGN_STEP
            nearest = _nearest(self.t, grid)
            inside = np.abs(self.t[nearest] - grid) <= 0.5 * max(ALIGN_STEP, self.spacing)
            mask = inside & np.isin(nearest, self.moving)
            v = self.velocity[nearest] * mask[:, None]
            columns = np.column_stack([mask.astype(float), (v**2).sum(axis=1), v])
            self._spectra[size] = np.fft.rfft(columns, size, axis=0)
        return self._spectra[size]


def _nearest(t: Any, at: Any) -> Any:
    """The index of the fix of times `t` (increasing) [s] nearest each time of `at` [s]."""
    import numpy as np

    i = np.clip(np.searchsorted(t, at), 1, t.size - 1)
    return np.where(np.abs(t[i - 1] - at) <= np.abs(t[i] - at), i - 1, i)


def _paired(a: _Motion, b: _Motion, shift: Any, fixes: Any) -> tuple[Any, Any]:
    """The velocity difference [m/s] of each of b's `fixes` from a's fix at its time less `shift` [s], and that fix.

    A fix pairs with a's nearest only if that one is within a quarter spacing (a copy's fix is the
    other's own, under its clock); an unpaired fix differs by infinity. `shift` may be an array: the
    differences are then one row a shift.
    """
    import numpy as np

    at = b.t[fixes] - np.asarray(shift, dtype=float)[..., None]
    nearest = _nearest(a.t, at)
    kept = np.abs(a.t[nearest] - at) <= 0.25 * min(a.spacing, b.spacing)
    difference = np.linalg.norm(b.velocity[fixes] - a.velocity[nearest], axis=-1)
    return np.where(kept, difference, np.inf), nearest


def _same_motion(a: _Motion, b: _Motion) -> tuple[float, Any, Any] | None:
    """How closely b's velocities in motion follow a's, fix for fix, under the clock that lines them up best.

    The clocks are first lined up on a grid of :data:`ALIGN_STEP`, where the mean squared velocity
    difference of every offset is three correlations (by FFT: milliseconds for hours of log); then the
    fixes, at the offsets of a's fixes about the best two. Returns the median difference [m/s] and the
    pairs (indices into a, into b) over which it holds, or None when no offset pairs :data:`COPY_FIXES`
    fixes in motion and half of the fewer of the two logs'.
    """
    import numpy as np

    if min(a.moving.size, b.moving.size) < COPY_FIXES:
        return None
    least = max(COPY_FIXES, 0.5 * min(a.moving.size, b.moving.size))
    size = 1 << int(np.ceil(np.log2(a.t[-1] / ALIGN_STEP + b.t[-1] / ALIGN_STEP + 2)))
    sa, sb = a.spectra(size), b.spectra(size)
    overlap = np.rint(np.fft.irfft(np.conj(sa[:, 0]) * sb[:, 0], size))
    # the sum over the overlap of |v_a|² + |v_b|² − 2·v_a·v_b, at each offset of b's grid against a's
    cross = sum(np.conj(sa[:, c]) * sb[:, c] for c in range(2, 4))
    squares = np.fft.irfft(np.conj(sa[:, 1]) * sb[:, 0] + np.conj(sa[:, 0]) * sb[:, 1] - 2.0 * cross, size)
    lags = np.arange(size)
    offsets = np.where(lags > size // 2, lags - size, lags) * ALIGN_STEP
    # the offsets that could pair `least` fixes: as many of b's fixes in motion within a's log, and half as
    # many of both logs' on the grid (looser: the grid holds one fix a step)
    times = b.t[b.moving]
    within = np.searchsorted(times, offsets + a.t[-1], side="right") - np.searchsorted(times, offsets + a.t[0])
    possible = (within >= least) & (overlap >= max(1.0, 0.5 * least * min(a.spacing, b.spacing) / ALIGN_STEP))
    if not possible.any():
        return None
    mean = np.where(possible, squares / np.maximum(overlap, 1.0), np.inf)
    best: tuple[float, Any, Any] | None = None
    tried: list[float] = []
    for k in np.argsort(mean):
        if not np.isfinite(mean[k]) or len(tried) == 2:
            break
        if any(abs(offsets[k] - o) <= 2 * ALIGN_STEP for o in tried):
            continue
        tried.append(float(offsets[k]))
        inside = b.moving[(times - offsets[k] >= a.t[0]) & (times - offsets[k] <= a.t[-1])]
        # the shifts that put one of b's fixes on each of a's about the offset, tried on a sample of b's fixes
        middle = inside[inside.size // 2]
        shifts = b.t[middle] - a.t[np.abs(a.t + offsets[k] - b.t[middle]) <= ALIGN_STEP + a.spacing]
        if not shifts.size:
            continue
        sample = inside[:: max(1, inside.size // 200)]
        shift = shifts[np.argmin(np.median(_paired(a, b, shifts, sample)[0], axis=-1))]
        difference, nearest = _paired(a, b, shift, b.moving)
        kept = np.isfinite(difference)
        if kept.sum() >= least:
            median = float(np.median(difference[kept]))
            if best is None or median < best[0]:
                best = (median, nearest[kept], b.moving[kept])
    return best


def check_distinct_fixes(logs: list[Path], tracks: list[Any]) -> None:
    """Refuse a log whose fixes are another's: the same jump, re-saved (CRLF line ends, gzip, another format).

    :func:`check_distinct` catches the same file and a byte-for-byte copy;
    this, once the logs are read, the same fixes under other bytes, and a
    copy that keeps some of them (thinned, cut, or re-saved in seconds
    without its UTC, whose times then begin elsewhere): two logs of which
    half the smaller's fixes are the other's are one jump. A fix is told by
    what a copy keeps of it: its position (to 1e-6 degrees) and the
    velocities both logs give (velN, velE, velD to 1 cm/s; not those the
    reader differentiated, which thinning changes), not its clock nor its
    altitude; and by its position alone to :data:`COPY_DECIMALS` decimals
    of a degree, which a copy rounded so keeps (a GPX export has no
    velocities). A copy with local time written as UTC, or its altitudes
    above the ground, passed as a second jump and halved the jumper's drag
    spread. Two jumps never pass through the same points at the same
    velocities. A log without positions is told by its times since its
    first fix and its logged velD, or its altitude if it has no velD.

    A copy re-exported with rounding (velocities to 0.1 m/s, positions to
    1e-5 degrees) keeps no fix to the digit, but keeps its velocities to
    the rounding: two logs that both give velN, velE and velD, whose
    speeds in motion (:data:`MOVING_SPEED`; horizontal and vertical, which
    a copy mirrored or turned keeps too) follow each other fix for
    fix, under whatever clock lines them up, to a median under
    :data:`COPY_VELOCITY` over :data:`COPY_FIXES` fixes and half the fewer
    of the two logs' are one jump (:func:`_same_motion`).
    """
    import numpy as np

    #: How many fixes two logs must share, at the least, to be one jump (a few alike by chance are none).
    least = 10
    velocities = ("vel_north", "vel_east", "vel_down")
    logged = [
        {v for v in velocities if v not in track.derived and bool(np.all(np.isfinite(getattr(track, v))))}
        for track in tracks
    ]
    cache: dict[tuple[int, tuple[str, ...], int], set[tuple[float, ...]]] = {}
    motions: dict[int, _Motion] = {}

    def fixes(i: int, columns: tuple[str, ...], degrees: int = 6) -> set[tuple[float, ...]]:
        if (i, columns, degrees) not in cache:
            track = tracks[i]
            values = {"lat": track.latitude, "lon": track.longitude}
            # degrees to 1e-6 (0.1 m), seconds, metres and metres per second to 0.01
            rounded = [
                np.round(np.asarray(values.get(c, getattr(track, c, None)), dtype=float), degrees if c in values else 2)
                for c in columns
            ]
            cache[i, columns, degrees] = set(zip(*(r.tolist() for r in rounded), strict=True))
        return cache[i, columns, degrees]

    def shares(i: int, j: int, columns: tuple[str, ...], degrees: int = 6) -> None:
        mine, other = fixes(i, columns, degrees), fixes(j, columns, degrees)
        shared = len(mine & other)
        kind = "fixes" if degrees == 6 else f"positions to 1e-{degrees} degrees"
        if shared >= least and shared >= 0.5 * min(len(mine), len(other)):
            refuse(
                i, j, "holds the same fixes as" if mine == other else f"shares {shared} of its {len(mine)} {kind} with"
            )

    def motion(i: int) -> _Motion:
        if i not in motions:
            motions[i] = _Motion(tracks[i])
        return motions[i]

    def refuse(i: int, j: int, said: str, how: str = "") -> NoReturn:
        raise ParameterError(
            f"LOG {i + 1}",
            f"{str(logs[i])!r} {said} LOG {j + 1} ({str(logs[j])!r}){how}, the same jump: give each log once",
        )

    for i, track in enumerate(tracks):
        for j in range(i):
            both = tuple(v for v in velocities if v in logged[i] & logged[j])
            if track.reference is not None and tracks[j].reference is not None:  # every fix has its lat and lon
                columns: tuple[str, ...] = ("lat", "lon", *both)
            else:
                # no positions to tell a fix by: its time since the first fix, and what else a copy keeps
                columns = ("t", *both) if both else ("t", "altitude")
            shares(i, j, columns)
            if len(both) == len(velocities):  # its clock against the log's said, where the velocities tell it
                found = _same_motion(motion(j), motion(i))
                if found is not None and found[0] < COPY_VELOCITY:
                    refuse(i, j, "has the speeds (horizontal and vertical) of", _followed(motion(j), motion(i), found))
            if columns[0] == "lat":
                shares(i, j, ("lat", "lon"), COPY_DECIMALS)


def _followed(a: _Motion, b: _Motion, found: tuple[float, Any, Any]) -> str:
    """How closely log b's velocities follow log a's (`found` by :func:`_same_motion`), and its clock against a's."""
    import numpy as np

    median, ia, ib = found
    clock = ""
    if a.utc is not None and b.utc is not None:
        apart = float(np.median((b.utc[ib] - a.utc[ia]).astype("timedelta64[ms]").astype(np.int64))) / 1000.0
        clock = (
            ", at the same UTC times"
            if apart == 0.0
            else f", its clock {abs(apart):.1f} s {'ahead' if apart > 0 else 'behind'}"
        )
    return f" to a median {median:.2f} m/s over {ib.size} fixes in motion{clock}"


def check_distinct_jumps(logs: list[Path], tracks: list[Any], jumps: list[Any]) -> None:
    """Refuse a log whose free fall overlaps another's in UTC time: one jumper is in one free fall at a time.

    :func:`check_distinct_fixes` catches the same fixes; a log thinned, cut,
    exported as GPX or recorded by a second device on the same jumper has
    other fixes of the same jump. `jumps` holds each log's jumps
    (:class:`paratrooper.logs.phases.JumpPhases`, a sequence of them, or
    None: no jump), whose free falls run from their exit to their deploy;
    logs without UTC times (a plain CSV timed in seconds) are not compared.
    """
    import numpy as np

    falls: list[tuple[int, np.datetime64, np.datetime64]] = []
    for i, (track, found) in enumerate(zip(tracks, jumps, strict=True)):
        if found is None or not track.has_utc:
            continue
        mine = []
        for phases in found if isinstance(found, (list, tuple)) else (found,):
            start, end = (
                np.datetime64(str(track.utc_at(t)).removesuffix("Z")) for t in (phases.exit.t, phases.deploy.t)
            )
            for first, other_start, other_end in falls:
                if start <= other_end and other_start <= end:
                    when = str(max(start, other_start)) + "Z"
                    raise ParameterError(
                        f"LOG {i + 1}",
                        f"{str(logs[i])!r} falls at the same UTC time as LOG {first + 1} ({str(logs[first])!r}), "
                        f"from {when}, the same jump: give each log once",
                    )
            mine.append((i, start, end))
        falls += mine  # a log's own jumps are compared with the other logs' only


def log_inputs(args: argparse.Namespace) -> dict[str, Path | None]:
    """The logs read, by the name an error gives them (no output may be one of them), and their sensor logs.

    A folder stands for the logs found in it (:func:`log_files`), each an
    input named with the folder: ``track FOLDER --json FOLDER/log.CSV`` wrote
    the JSON over the log, and ``--json FOLDER/SENSOR.CSV`` over the sensor
    log it had just read. One log is ``LOG``, several ``LOG 1``, ``LOG 2``...
    """
    logs, folders = log_files(args.log)
    named: dict[str, Path | None] = {}
    for i, (path, folder) in enumerate(zip(logs, folders, strict=True)):
        name = "LOG" if len(logs) == 1 else f"LOG {i + 1}"
        named[name if folder is None else f"{name} (found in the folder {str(folder)!r})"] = path
    return with_sensors(args, named)


def with_sensors(args: argparse.Namespace, inputs: dict[str, Path | None]) -> dict[str, Path | None]:
    """`inputs` (logs by name) with the FlySight 2 ``SENSOR.CSV`` read beside each: an input too.

    ``track LOG --json SENSOR.CSV`` read the sensor log and then wrote the JSON over it.
    """
    if getattr(args, "no_sensor", False):
        return inputs
    sensors = {}
    for name, path in inputs.items():
        if path is None or Path(path).name.upper() == "SENSOR.CSV":
            continue
        beside = Path(path).with_name("SENSOR.CSV")
        if beside.is_file():
            sensors[f"sensor log beside {name}"] = beside
    return {**inputs, **sensors}


def read_log(args: argparse.Namespace, path: Path | None = None):
    """The track the options ask for (of `path`, one of several logs, if given)."""
    from paratrooper.logs.tracks import check_quality, read_track

    limits = ("min_satellites", "max_h_acc", "max_v_acc", "max_s_acc")
    given = [getattr(args, n) for n in limits]
    check_quality(given[0], given[1], given[2], given[3], names={n: f"--{n.replace('_', '-')}" for n in limits})
    return read_track(
        args.log if path is None else path,
        sensor=not args.no_sensor,
        min_satellites=args.min_satellites,
        max_h_acc=args.max_h_acc,
        max_v_acc=args.max_v_acc,
        max_s_acc=args.max_s_acc,
    )


def check_figures(
    args: argparse.Namespace,
    stems: tuple[str, ...],
    outputs: dict[str, Any] | None = None,
    inputs: dict[str, Path | None] | None = None,
) -> None:
    """Refuse a ``--figures`` folder that cannot take the figures (or is one of the `outputs`), before any work.

    No figure may be one of the `inputs` (:func:`log_inputs` of `args` if not given).
    """
    if args.figures is not None:
        from paratrooper.io.files import check_folder

        names = tuple(f"{stem}.{args.figure_format}" for stem in stems)
        check_folder("--figures", args.figures, names, log_inputs(args) if inputs is None else inputs, outputs)


def log_phases(args: argparse.Namespace, stream: TextIO) -> tuple[Any, Any] | None:
    """Read the log, say what was read, and find its jump; None (and a line on standard error) if it holds none."""
    from paratrooper.logs.phases import NoJumpError

    track = read_log(args)
    for line in describe_log(track):
        print(line, file=stream)
    try:
        return track, first_jump(track, stream)
    except NoJumpError as exc:
        print(f"paratrooper: no jump in {str(args.log)!r}: {exc}", file=sys.stderr)
        return None


def first_jump(track, stream: TextIO, jumps: tuple[Any, ...] | None = None):
    """The first jump of the log (of `jumps`, its jumps if found already), saying so when the log holds more than one.

    Raises NoJumpError if the log holds none.
    """
    from paratrooper.logs.phases import find_jumps

    if jumps is None:
        jumps = find_jumps(track)
    if len(jumps) > 1:
        exits = ", ".join(f"{p.exit.t:.1f} s" for p in jumps)
        print(f"  note: the log holds {len(jumps)} jumps (exits at t = {exits}); the first is fitted", file=stream)
    note = ground_note(jumps[0])
    if note is not None:
        print(f"  note: {note}", file=stream)
    return jumps[0]


def ground_note(phases) -> str | None:
    """A note on a jump whose ground is higher than any land (:data:`~paratrooper.validation.EARTH_LAND`), else None.

    The fixes below the lowest land are dropped as values no logger records
    (:data:`paratrooper.logs.tracks.PHYSICAL_LIMITS`); a ground above the
    highest is said, not refused: each fix is one an aircraft can record,
    and the heights above the ground are right, but every altitude, and the
    air a fit takes from it, is off (a log's hMSL raised by 10 km was taken
    with its ground at 10025 m without a word).
    """
    from paratrooper.validation import EARTH_LAND

    ground = phases.ground_elevation
    if ground is None or ground <= EARTH_LAND.high:
        return None
    return (
        f"the ground elevation, {ground:.1f} m ({phases.ground_source}), is higher than any land on Earth "
        f"({EARTH_LAND.high:g} m, Everest): is the altitude above mean sea level?"
    )


def log_block(track) -> dict[str, Any]:
    """The log as the JSON of ``track`` and ``fit`` give it: what was read, and every note of what was dropped."""
    return {
        "source": str(track.source),
        "format": track.format,
        "rows": track.rows,
        "fixes": track.size,
        "start": track.utc_at(0.0),
        "duration": float(track.t[-1]),
        "reference": None
        if track.reference is None
        else {"latitude": track.reference[0], "longitude": track.reference[1]},
        "notes": [
            {"kind": n.kind, "message": n.message, "rows": n.rows, "t_start": n.t_start, "t_end": n.t_end}
            for n in track.notes
        ],
    }


def describe_log(track) -> list[str]:
    """What was read, and what was dropped."""
    from paratrooper.logs.phases import JUMP_GAP
    from paratrooper.logs.tracks import FORMAT_NAMES

    name = FORMAT_NAMES.get(track.format, track.format)
    lines = [
        f"log {str(track.source)!r} ({name}): {track.size} valid fixes of {track.rows} rows over {track.t[-1]:.1f} s"
        + (f", starting {track.utc_at(0.0)}" if track.has_utc else "")
    ]
    gaps = [n for n in track.notes if n.kind == "gap"]
    for note in track.notes:
        if note.kind != "gap":
            lines.append(f"  note: {note.message}")
    if gaps:
        longest = max(gaps, key=lambda n: (n.t_end or 0.0) - (n.t_start or 0.0))
        lines.append(f"  note: {counted(len(gaps), 'recording gap')} (longest: {longest.message})")
    for gap in gaps:
        if (gap.t_end or 0.0) - (gap.t_start or 0.0) > JUMP_GAP:
            # no jump lasts so long: the fixes after it are not the fall before it (find_jumps does not span it)
            lines.append(f"  note: {gap.message}: longer than any jump ({JUMP_GAP:.0f} s), no jump is found across it")
    if track.sensor is not None:
        lines.append(f"  sensor log {str(track.sensor.source)!r}: {track.sensor.imu_t.size} IMU samples")
    return lines


def write_text(target: Any, text: str | None, stream: TextIO) -> None:
    """Write `text` (if any) and a line to `stream`."""
    if text is not None:
        from paratrooper.io.files import write_output

        write_output(target, lambda f: f.write(text))
        announce(target, stream)


def save_figures(figures: Any, args: argparse.Namespace, stream: TextIO) -> None:
    """Write the figures made (if any) into ``--figures`` and name them on `stream`."""
    if figures is not None:
        from paratrooper.plotting.tracks import save

        for path in save(figures, args.figures, args.figure_format, option="--figures"):
            announce(path, stream)
