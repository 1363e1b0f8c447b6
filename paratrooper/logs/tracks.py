"""GPS logs of real jumps: FlySight 1, FlySight 2 and plain CSV, read into one :class:`Track`.

Formats
-------
FlySight 1
    A header row ``time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,heading,cAcc,gpsFix,numSV``
    (some firmware omits ``heading,cAcc``), a units row ``,(deg),(deg),(m),...``,
    then one row per fix; ``time`` is ISO 8601 UTC and ``velD`` is positive down.
FlySight 2
    ``TRACK.CSV``: header lines ``$FLYS``, ``$VAR``, ``$COL``, ``$UNIT``, then
    ``$DATA`` and one ``$GNSS,time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,numSV``
    line per fix. Its ``SENSOR.CSV`` (beside it) has barometer (``$BARO``),
    accelerometer and gyroscope (``$IMU``) lines timed by the logger's clock,
    and ``$TIME`` lines that tie that clock to GPS time.
Plain CSV
    A header row with at least ``time`` (ISO 8601, or seconds) and ``hMSL``
    or ``altitude`` [m above sea level]; optionally ``lat,lon`` [deg] and
    ``velN,velE,velD`` [m/s, velD positive down], and the accuracy columns
    ``hAcc,vAcc,sAcc,numSV,gpsFix``. A units row may follow the header.

A units row (its cells empty or in parentheses) or a FlySight 2
``$UNIT,GNSS`` line is read: ``ft`` and ``ft/s`` are converted to metres
(:data:`UNITS`); a unit not known there is refused, and so is one the
values contradict (the altitude's rate against velD, :func:`_altitude_mismatch`;
the positions' rates against velN and velE, :func:`_velocity_mismatch`).
A file is UTF-8 or gzip-compressed UTF-8.

What is kept
------------
A row that cannot be read (a malformed time such as FlySight 2's
``10:46:51.-001Z``, a line of the wrong width, an empty or NaN cell) or that
holds a value no logger can record (:data:`PHYSICAL_LIMITS`), or a fix whose
vertical speed no body falls at (:func:`fastest_fall`), whose
altitude or position no body can have reached (:func:`_altitude_spikes`,
:func:`_position_spikes`: a glitch, up to :data:`GLITCH_RUN` fixes in a row) or whose velocity
no body reaches between its neighbours (:func:`_velocity_spikes`), is dropped and
counted in :attr:`Track.notes`; the log is refused when fewer than
:data:`MIN_READABLE` rows are left, or fewer valid fixes, and when its fixes
jump back and forth between two places or levels as no glitches do: two
recordings in one file (:func:`_refuse_interleaved`). A fix is used when it is a 3D fix (``gpsFix`` 3 or 4, where given), has
enough satellites, its reported accuracies are within the limits
(:data:`QUALITY`) and it is not at latitude and longitude 0, 0 (a receiver
without a fix). A header that names a column twice, or a FlySight 2 record
type declared twice with other columns, is refused. Duplicated times and
repeated or out-of-order fixes are dropped, and so are a few rows dated
ahead of the rows on either side; the clock set back for longer
is taken out of the times while the altitude descends across it, and
refused otherwise (:func:`_clock_resets`). Recording gaps are found; a gap
across which the altitude hardly changes while it descends on both sides,
or the positions while they move, is a jump of the logger's clock, taken out
of the times (:func:`_clock_jumps`). The logged velocity is held against the
positions' and the altitude's rates (:func:`_velocity_mismatch`,
:func:`_altitude_mismatch`). All of it is reported in :attr:`Track.notes`,
and nothing is interpolated over. ``t`` is seconds since the log's first
valid fix, beside the UTC time.

Positions become local east and north coordinates about the first valid fix
in the package's one local frame (WGS 84, azimuthal equidistant, on the
ellipsoid: see :func:`local_east_north`); the altitude stays the logged ``hMSL``, on the
same vertical axis as the package's jumps.
"""

from __future__ import annotations

import gzip
import io
import math
import os
import re
import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.angles import compass
from paratrooper.errors import ParameterError
from paratrooper.io.files import (
    MAX_INPUT_BYTES,
    check_file_name,
    check_name,
    decoded,
    file_origin,
    line_cells,
    read_text,
    shown,
    unique_columns,
    write_output,
)
from paratrooper.logs.signals import spacing
from paratrooper.physics.atmosphere import STANDARD_GRAVITY, isa_density
from paratrooper.physics.glide import FOOT, KM_PER_HOUR
from paratrooper.records import ReadOnly, read_only
from paratrooper.validation import check_kind, check_number, check_whole, counted

#: Formats :func:`read_track` recognises, and their names.
FORMAT_NAMES: dict[str, str] = {
    "flysight1": "FlySight 1",
    "flysight2": "FlySight 2",
    "skyderby": "Skyderby CSV",
    "gpx": "GPX",
    "csv": "plain CSV",
}
TRACK_FORMATS: tuple[str, ...] = tuple(FORMAT_NAMES)
#: Kilometres per hour in a metre per second: Skyderby's speeds are in km/h.
KMH = 1.0 / KM_PER_HOUR

#: Default limits on a usable fix: at least 4 satellites, reported horizontal
#: and vertical accuracy at most 50 m, speed accuracy at most 5 m/s. The
#: first fixes of a FlySight log report hundreds of metres and are dropped;
#: in free fall the shipped logs report 1-25 m and 0.1-4.6 m/s.
QUALITY: dict[str, float] = {"min_satellites": 4, "max_h_acc": 50.0, "max_v_acc": 50.0, "max_s_acc": 5.0}

#: A spacing longer than this many times the median spacing is a recording gap.
GAP_FACTOR = 1.5

#: Seconds from the Unix epoch to the GPS epoch, 1980-01-06T00:00:00.
GPS_EPOCH = 315964800.0
SECONDS_PER_WEEK = 604800.0

#: Column names of each quantity, in the order a file may spell them.
_ALIASES: dict[str, tuple[str, ...]] = {
    "time": ("time",),
    "lat": ("lat", "latitude"),
    "lon": ("lon", "longitude"),
    "altitude": ("hmsl", "altitude", "alt"),
    "vel_north": ("veln",),
    "vel_east": ("vele",),
    "vel_down": ("veld",),
    "h_acc": ("hacc",),
    "v_acc": ("vacc",),
    "s_acc": ("sacc",),
    "satellites": ("numsv",),
    "fix": ("gpsfix",),
    "h_speed": ("h_speed",),
    "v_speed": ("v_speed",),
}
_ISO = re.compile(r"^\d{4}-\d{2}-\d{2}[T ]\d{2}:\d{2}(:\d{2}(\.\d+)?)?$")
_OFFSET = re.compile(r"([+-])(\d{2}):?(\d{2})$")


@dataclass(frozen=True)
class TrackNote:
    """Something the reader dropped, or found, in a log.

    Attributes
    ----------
    kind : str
        ``"poor_fix"``, ``"duplicate"``, ``"out_of_order"``, ``"gap"``,
        ``"clock"`` (a jump of the logger's clock, forward or back, taken out of the times),
        ``"truncated"``, ``"derived"``, ``"units"`` (columns converted from
        the units their units row gives), ``"mismatch"`` (the positions or
        the altitude and the logged velocity disagree), ``"step"`` (steps of the
        positions or the altitude off the logged velocity, kept: :func:`_stray_notes`),
        ``"sensor"`` or ``"ignored"``.
    message : str
        One line saying what and where.
    rows : int
        Number of rows concerned (0 for a gap).
    t_start, t_end : float or None
        Where it is, in seconds since the first valid fix [s].
    """

    kind: str
    message: str
    rows: int = 0
    t_start: float | None = None
    t_end: float | None = None


@dataclass(frozen=True)
class SensorLog(ReadOnly):
    """A FlySight 2 ``SENSOR.CSV``, on the track's time axis.

    Attributes
    ----------
    baro_t : ndarray
        Times of the barometer samples, seconds since the track's first valid fix [s], in increasing order.
    pressure : ndarray
        Static pressure [Pa].
    temperature : ndarray
        Barometer temperature [°C].
    imu_t : ndarray
        Times of the IMU samples [s], in increasing order.
    acceleration : ndarray, shape (n, 3)
        Specific force along the logger's axes [g] (about 1 g at rest).
    rotation : ndarray, shape (n, 3)
        Angular rates [deg/s].
    clock_offset : float
        UTC seconds since the Unix epoch minus logger seconds [s].
    source : str
        The file.
    """

    baro_t: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    imu_t: np.ndarray
    acceleration: np.ndarray
    rotation: np.ndarray
    clock_offset: float
    source: str

    @property
    def specific_force(self) -> np.ndarray:
        """Magnitude of the measured specific force at each IMU sample [g]."""
        return np.linalg.norm(self.acceleration, axis=1) if self.acceleration.size else np.empty(0)

    @property
    def pressure_altitude(self) -> np.ndarray:
        """ICAO pressure altitude of each barometer sample [m]: the geometric altitude of its pressure.

        The standard atmosphere's own inversion
        (:func:`paratrooper.physics.atmosphere.pressure_altitude`). Geometric,
        not geopotential, as the GPS altitude it is held against
        (:func:`_barometer_lag`) and printed beside is: the two differ by
        ``h − H = h²/(r₀ + h)``, 0.16 m at 1 km and 2.5 m at 4 km. The
        reader keeps only pressures the sensor can measure
        (:data:`BARO_LIMITS`, 26 to 126 kPa: -1.9 to 10.1 km), all inside the
        standard atmosphere's range. It differs from the GPS altitude by the
        day's departure from the standard atmosphere.

        Raises
        ------
        ParameterError
            ``"pressure"`` for a pressure outside the standard atmosphere's
            (only in a log not made by :func:`read_sensor`).
        """
        from paratrooper.physics.atmosphere import pressure_altitude

        return np.asarray(pressure_altitude(self.pressure), dtype=float)


@dataclass(frozen=True)
class Track(ReadOnly):
    """The valid fixes of one GPS log, on one time axis.

    Attributes
    ----------
    t : ndarray
        Seconds since the first valid fix [s], without the logger's clock jumps
        (a TrackNote ``"clock"`` says where one was taken out).
    utc : ndarray of datetime64[ms]
        UTC time of each fix as logged, the logger's clock jumps and resets taken out as from `t`
        (``NaT`` throughout for a plain CSV timed in seconds).
    latitude, longitude : ndarray
        WGS 84 position [deg] (NaN if the log has none).
    altitude : ndarray
        Altitude above mean sea level, ``hMSL`` [m].
    east, north : ndarray
        Local position about the first valid fix (:attr:`reference`) [m]:
        `positions` if given, else computed from the latitudes and
        longitudes when first read (:func:`local_east_north`), NaN without
        them.
    vel_north, vel_east, vel_down : ndarray
        Velocity [m/s], ``vel_down`` positive downward.
    h_acc, v_acc, s_acc : ndarray
        Reported horizontal and vertical position accuracy [m], speed accuracy [m/s] (NaN if absent).
    satellites : ndarray
        Satellites used (NaN if absent).
    reference : (float, float) or None
        Latitude and longitude of the local origin [deg].
    format : str
        One of :data:`TRACK_FORMATS`.
    source : str
        The file read.
    rows : int
        Data rows in the file.
    notes : tuple of TrackNote
        What was dropped or found.
    sensor : SensorLog or None
        The FlySight 2 sensor log, when one was read.
    ground_speed : ndarray or None
        Horizontal ground speed [m/s] of a log that gives it without its
        direction (Skyderby's ``h_speed``); None otherwise.
    positions : (ndarray, ndarray) or None
        East and north [m] given by the maker of the track (a synthetic log
        without geodetic positions, or positions already computed); None:
        :attr:`east` and :attr:`north` come from the latitudes and
        longitudes, computed when first read, so that a reader that needs no
        positions (``paratrooper track``) needs no geodesics.
    derived : frozenset of str
        The velocities the reader differentiated, not the log's own:
        ``"vel_down"`` (no velD logged: no column, or one blank or 0 in every row) and ``"vel_north"``, ``"vel_east"``
        (none logged), each said by a TrackNote ``"derived"``;
        empty when the log gives them all.
    """

    t: np.ndarray
    utc: np.ndarray
    latitude: np.ndarray
    longitude: np.ndarray
    altitude: np.ndarray
    vel_north: np.ndarray
    vel_east: np.ndarray
    vel_down: np.ndarray
    h_acc: np.ndarray
    v_acc: np.ndarray
    s_acc: np.ndarray
    satellites: np.ndarray
    reference: tuple[float, float] | None
    format: str
    source: str
    rows: int
    notes: tuple[TrackNote, ...] = ()
    sensor: SensorLog | None = field(default=None, repr=False)
    ground_speed: np.ndarray | None = field(default=None, repr=False)
    positions: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)
    derived: frozenset[str] = field(default=frozenset(), repr=False)

    @cached_property
    def _local(self) -> tuple[np.ndarray, np.ndarray]:
        # read-only as every array of the track: the cache itself was handed out, and a change to it changed
        # every later fit of the "frozen" track
        if self.positions is not None:
            return read_only(self.positions)
        if self.reference is None:
            return read_only((np.full(self.t.size, np.nan), np.full(self.t.size, np.nan)))
        return read_only(tuple(local_east_north(self.latitude, self.longitude, self.reference)))

    @property
    def east(self) -> np.ndarray:
        """East of :attr:`reference` [m] (NaN without positions)."""
        return self._local[0]

    @property
    def north(self) -> np.ndarray:
        """North of :attr:`reference` [m] (NaN without positions)."""
        return self._local[1]

    @property
    def has_positions(self) -> bool:
        """Whether every fix has a horizontal position (without computing it)."""
        if self.positions is not None:
            return bool(np.all(np.isfinite(self.positions[0])) and np.all(np.isfinite(self.positions[1])))
        return self.reference is not None

    @property
    def size(self) -> int:
        """Number of valid fixes."""
        return int(self.t.size)

    @property
    def has_horizontal(self) -> bool:
        """Whether the log gives horizontal positions and velocities."""
        return self.has_positions and bool(np.all(np.isfinite(self.vel_north)))

    @property
    def has_utc(self) -> bool:
        """Whether the fixes have absolute (UTC) times."""
        return bool(self.utc.size) and not bool(np.isnat(self.utc[0]))

    @property
    def horizontal_speed(self) -> np.ndarray | None:
        """Horizontal ground speed [m/s]: from the velocities, or the log's own column; None if it has neither."""
        if bool(np.all(np.isfinite(self.vel_north))) and bool(np.all(np.isfinite(self.vel_east))):
            return np.hypot(self.vel_north, self.vel_east)
        return self.ground_speed

    @property
    def speed(self) -> np.ndarray:
        """Speed over the ground in 3D [m/s] (vertical only without a horizontal speed)."""
        horizontal = self.horizontal_speed
        if horizontal is None:
            return np.abs(self.vel_down)
        return np.sqrt(horizontal**2 + self.vel_down**2)

    @property
    def gaps(self) -> tuple[tuple[float, float], ...]:
        """Recording gaps, as (last fix before, first fix after) [s]."""
        return tuple((n.t_start, n.t_end) for n in self.notes if n.kind == "gap")  # type: ignore[misc]

    def utc_at(self, t: float) -> str | None:
        """ISO 8601 UTC time at `t` seconds since the first valid fix, or None without UTC times."""
        if not self.has_utc:
            return None
        # from the last fix at or before `t` (the first one before the track): its logged time, so that a
        # moment after a clock jump taken out of `t` (TrackNote "clock") has the time the log shows there
        i = min(max(int(np.searchsorted(self.t, t, side="right")) - 1, 0), self.t.size - 1)
        start = self.utc[i].astype("datetime64[us]")
        moment = start + np.timedelta64(round((t - float(self.t[i])) * 1e6), "us")
        return str(moment.astype("datetime64[ms]")) + "Z"

    def index(self, t: float) -> int:
        """Index of the fix nearest to time `t` [s]."""
        i = int(np.searchsorted(self.t, t))
        if i <= 0:
            return 0
        if i >= self.t.size:
            return self.t.size - 1
        return i if self.t[i] - t < t - self.t[i - 1] else i - 1

    def between(self, t_start: float, t_end: float) -> Track:
        """The fixes with ``t_start <= t <= t_end`` [s], on the same time axis."""
        keep = (self.t >= t_start) & (self.t <= t_end)
        arrays = {name: getattr(self, name)[keep] for name in _ARRAYS}
        ground = None if self.ground_speed is None else self.ground_speed[keep]
        local = self.__dict__.get("_local")  # positions given or computed already; else computed when needed
        positions = None if local is None else (local[0][keep], local[1][keep])
        return replace(self, **arrays, ground_speed=ground, positions=positions)


_ARRAYS = (
    "t",
    "utc",
    "latitude",
    "longitude",
    "altitude",
    "vel_north",
    "vel_east",
    "vel_down",
    "h_acc",
    "v_acc",
    "s_acc",
    "satellites",
)


def track_files(track: Track) -> tuple[str, ...]:
    """The files `track` was read from (its log, its sensor log), as absolute paths (:func:`~paratrooper.io.files.file_origin`)."""
    sources = [track.source, None if track.sensor is None else track.sensor.source]
    return tuple(file_origin(name) for name in sources if isinstance(name, str) and name and os.path.isfile(name))


def check_track(track: Any, name: str = "track") -> Track:
    """`track` if it is a :class:`Track`, else a TypeError naming `name`.

    The one rule of every function that takes a log: a path, or the
    :class:`~paratrooper.logs.phases.JumpPhases` found in a log, was an
    AttributeError from inside (``'JumpPhases' object has no attribute
    'has_horizontal'``).
    """
    return check_kind(track, Track, name, "a paratrooper Track (read_track)")


def check_quality(
    min_satellites: Any, max_h_acc: Any, max_v_acc: Any, max_s_acc: Any, names: Mapping[str, str] | None = None
) -> tuple[int, float, float, float]:
    """The fix-quality limits of :func:`read_track`, checked: a whole count of satellites and accuracies >= 0.

    A NaN accuracy limit dropped every fix and blamed the log; -1 or True satellites were taken. `names`
    names each limit as its caller spells it (the command line's ``--max-h-acc``).
    """
    named = names or {}
    count = check_whole(named.get("min_satellites", "min_satellites"), min_satellites, key="min_satellites")
    limits = []
    for name, value in (("max_h_acc", max_h_acc), ("max_v_acc", max_v_acc), ("max_s_acc", max_s_acc)):
        limits.append(check_number(named.get(name, name), value, "m/s" if name == "max_s_acc" else "m", low=0.0))
    return count, limits[0], limits[1], limits[2]


def _sensor_argument(sensor: Any) -> str | Path | bool | None:
    """`sensor` as :func:`read_track` takes it: a bool (numpy's too) or a path; 1 was read as a file's name."""
    if isinstance(sensor, (bool, np.bool_)):
        return bool(sensor)
    if sensor is None or isinstance(sensor, (str, os.PathLike)):
        return None if sensor is None else Path(sensor)
    raise TypeError(f"sensor must be True, False, None or a SENSOR.CSV's path, got {sensor!r}")


def read_track(
    path: str | Path,
    *,
    sensor: str | Path | bool | None = True,
    min_satellites: int = int(QUALITY["min_satellites"]),
    max_h_acc: float = QUALITY["max_h_acc"],
    max_v_acc: float = QUALITY["max_v_acc"],
    max_s_acc: float = QUALITY["max_s_acc"],
) -> Track:
    """Read a FlySight 1, FlySight 2 or plain CSV log.

    Parameters
    ----------
    path : str or Path
        The log (a FlySight 2 ``TRACK.CSV`` for FlySight 2).
    sensor : bool, str or Path, optional
        A FlySight 2 sensor log. ``True`` (default) reads the ``SENSOR.CSV``
        beside a FlySight 2 track if there is one (one that cannot be read is
        left aside, with a note); a path reads that file, beside a log of any
        format: its ``$TIME`` lines put it on the log's UTC clock
        (:func:`read_sensor`), and a log without UTC times, or one whose times
        the file's clock misses, does not use it, with a note. ``False`` or
        None reads none.
    min_satellites : int
        Fewest satellites of a usable fix.
    max_h_acc, max_v_acc : float
        Largest reported horizontal and vertical accuracy of a usable fix [m].
    max_s_acc : float
        Largest reported speed accuracy of a usable fix [m/s].

    Returns
    -------
    Track
        The valid fixes, with notes on what was dropped.

    Raises
    ------
    ParameterError
        ``"log"`` if the file is missing, empty or of another format, if fewer
        than :data:`MIN_READABLE` rows can be read or are valid fixes (the
        message says how many were and why the others were not), if it has
        no valid fix, or if a column's unit is one the reader does not know
        (:func:`_unit_factors`) or one its values contradict
        (:func:`_altitude_mismatch`). ``"sensor"`` if a `sensor` file given
        by its path cannot be read (:func:`read_sensor`), whatever the log's
        format. ``"path"`` if `path` is not a str or a path object.
    """
    check_name("path", path, "a file name")  # bytes, None or 1 were pathlib's TypeError, naming nothing
    check_file_name(path, "log")  # 'J3.CSV/' was read as J3.CSV
    sensor = _sensor_argument(sensor)
    min_satellites, max_h_acc, max_v_acc, max_s_acc = check_quality(min_satellites, max_h_acc, max_v_acc, max_s_acc)
    path = Path(path)
    text = _log_text(path, "log")
    where = repr(str(path))
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise ParameterError("log", f"{where} is empty")
    first = next(line for line in lines if line.strip()).strip()
    notes: list[TrackNote] = []
    dropped = _Dropped()
    # XML, a GPX: by its declaration or its root, or a comment before them (an exporter's "<!-- exported by -->")
    if first.startswith(("<?xml", "<gpx", "<!--")):
        data, count = _gpx_columns(text, where, dropped)
        track = _build(
            data, "gpx", str(path), count, notes, dropped, min_satellites, max_h_acc, max_v_acc, max_s_acc, where
        )
        return _with_sensor(track, path, sensor)
    if first.startswith("$"):
        kind = "flysight2"
        columns, rows, numbers, notes, units = _rows_flysight2(lines, where, dropped)
    else:
        kind, columns, rows, numbers, units = _rows_csv(lines, where)
    factors, units_note = _unit_factors(columns, units, where)
    if units_note is not None:
        notes.append(units_note)
    if not rows:
        raise ParameterError("log", f"{where} has a header but no data rows")
    table, numbers, truncated = _table(rows, numbers, len(columns), dropped)
    data = _columns(columns, table, numbers, where, dropped, len(truncated), factors)
    if (blank := data.pop("blank")) is not None:
        notes.append(blank)
    data["written_units"] = _written_units(columns, units)
    notes += truncated
    track = _build(
        data, kind, str(path), len(rows), notes, dropped, min_satellites, max_h_acc, max_v_acc, max_s_acc, where
    )
    return _with_sensor(track, path, sensor)


def _with_sensor(track: Track, path: Path, sensor: str | Path | bool | None) -> Track:
    """`track` (read from `path`) with the sensor log `sensor` asks for (:func:`read_track`'s argument, checked).

    ``True`` looks for the ``SENSOR.CSV`` beside a FlySight 2 track only: no
    other logger writes one. A path is read beside a log of any format, as
    the user asked for it: a FlySight 1 log given one had it ignored without
    a word, a missing file too. :func:`read_sensor` pairs it by UTC time,
    which every format but a plain CSV in seconds has, and says so where it
    cannot.
    """
    if not sensor or (sensor is True and track.format != "flysight2"):
        return track
    beside = sensor is True
    sensor_path = path.with_name("SENSOR.CSV") if sensor is True else Path(sensor)
    if beside and not sensor_path.exists():
        return track
    try:
        log, sensor_notes = read_sensor(sensor_path, track)
    except ParameterError as exc:
        if not beside:
            raise
        # the sensor log beside a track is optional (the track is read without one): one that cannot
        # be read, a folder or an empty file as well as a garbled one, is left aside with a note
        log, sensor_notes = None, (TrackNote("sensor", f"{exc.message}: the sensor log is not used"),)
    return replace(track, sensor=log, notes=(*track.notes, *sensor_notes))


#: The first two bytes of a gzip file (RFC 1952, section 2.3.1).
GZIP_MAGIC = b"\x1f\x8b"


def _log_text(path: Path, parameter: str) -> str:
    """The text of a log or sensor file: UTF-8 (with or without a byte-order mark), or gzip-compressed UTF-8.

    The bytes are read by :func:`paratrooper.io.files.read_text`, as every
    input file is (its refusals of a missing file, a folder or one too large
    stand), decoded as Latin-1, which maps every byte to itself, so that the
    bytes can be looked at here: a gzip file is decompressed (to at most the
    same size), and text that is not UTF-8 is refused naming its line.
    """
    data = read_text(path, parameter, "latin-1").encode("latin-1")
    what = ""
    if data[:2] == GZIP_MAGIC:
        what = "gzip-compressed "
        try:
            with gzip.GzipFile(fileobj=io.BytesIO(data)) as f:
                data = f.read(MAX_INPUT_BYTES + 1)
        except (OSError, EOFError, zlib.error) as exc:
            raise ParameterError(
                parameter, f"{shown(path)} is gzip-compressed but cannot be decompressed: {exc}"
            ) from None
        if len(data) > MAX_INPUT_BYTES:
            raise ParameterError(
                parameter, f"{shown(path)} is larger than {MAX_INPUT_BYTES // 2**20} MiB when decompressed (gzip)"
            )
    return decoded(data, path, parameter, "utf-8-sig", what)


#: Units a log's units row (FlySight 1, plain CSV) or ``$UNIT,GNSS`` line (FlySight 2) may give a column the
#: reader uses, each as its size in the unit the track holds: metres, metres per second, degrees; Skyderby's
#: speeds stay in km/h until read (:data:`KMH`). 1 ft = 0.3048 m exactly (:data:`paratrooper.physics.glide.FOOT`).
#: An empty unit is the column's usual one.
_LENGTH = {"": 1.0, "m": 1.0, "ft": FOOT}
_SPEED = {"": 1.0, "m/s": 1.0, "ft/s": FOOT}
UNITS: dict[str, dict[str, float]] = {
    "time": {"": 1.0, "s": 1.0},
    "lat": {"": 1.0, "deg": 1.0},
    "lon": {"": 1.0, "deg": 1.0},
    "altitude": _LENGTH,
    "h_acc": _LENGTH,
    "v_acc": _LENGTH,
    "vel_north": _SPEED,
    "vel_east": _SPEED,
    "vel_down": _SPEED,
    "s_acc": _SPEED,
    "satellites": {"": 1.0},
    "fix": {"": 1.0},
    "h_speed": {"": 1.0, "km/h": 1.0},
    "v_speed": {"": 1.0, "km/h": 1.0},
}


def _column_index(header: list[str]) -> dict[str, int]:
    """The column of each quantity of :data:`_ALIASES` the header names (the first alias found)."""
    names = [h.strip().lower() for h in header]
    index: dict[str, int] = {}
    for key, aliases in _ALIASES.items():
        for alias in aliases:
            if alias in names:
                index[key] = names.index(alias)
                break
    return index


#: How a unit of :data:`UNITS` is converted, as a note says it; a unit of another table (:func:`sensor_units`)
#: is said as its factor to the unit its quantity is read in (:data:`_READ_IN`).
_CONVERSIONS = {"ft": f"1 ft = {FOOT:g} m", "ft/s": f"1 ft = {FOOT:g} m"}
_READ_IN = {"pressure": "Pa", **dict.fromkeys(("wx", "wy", "wz"), "deg/s"), **dict.fromkeys(("ax", "ay", "az"), "g")}


def _unit_factors(
    header: list[str],
    units: tuple[list[str], str] | None,
    where: str,
    index: dict[str, int] | None = None,
    table: dict[str, dict[str, float]] | None = None,
    parameter: str = "log",
) -> tuple[dict[int, float], TrackNote | None]:
    """The factor to the track's unit of each column a units row converts, and a note saying so.

    Parameters
    ----------
    header : list of str
        The column names.
    units : (list of str, str) or None
        The units row's cells, in the header's order (parenthesised or not),
        and where it is (``"its units row, line 2"``); None without one.
    where : str
        The file, quoted.
    index : dict of str to int, optional
        The column of each quantity read (default: the track's columns the
        header names, :func:`_column_index`).
    table : dict, optional
        The units each quantity may be in, with their sizes in the unit read
        (default :data:`UNITS`; :data:`SENSOR_UNITS` for a sensor record).
    parameter : str
        The parameter a refusal names: ``"log"``, or ``"sensor"``.

    Raises
    ------
    ParameterError
        `parameter` if a column the reader uses is in a unit it does not know
        (`table`): read as another, every value would be wrong.
    """
    if units is None:
        return {}, None
    table = UNITS if table is None else table
    cells, source = units
    factors: dict[int, float] = {}
    converted: dict[str, list[str]] = {}
    written_as: dict[str, str] = {}
    how: dict[str, None] = {}  # the conversions, each once, in order
    for key, j in (_column_index(header) if index is None else index).items():
        written = _written_unit(cells, j)
        unit = written.lower()
        known = table[key]
        if unit not in known:
            readable = [repr(u) for u in known if u] + ["none"]
            said = " or ".join([", ".join(readable[:-1]), readable[-1]] if len(readable) > 1 else readable)
            raise ParameterError(
                parameter,
                f"{where}: column {header[j].strip()!r} is in {written!r} ({source}), a unit the reader does not "
                f"know (it reads {said})",
            )
        if known[unit] != 1.0:
            factors[j] = known[unit]
            if unit not in converted:
                written_as[unit] = written
                how.setdefault(_CONVERSIONS.get(unit) or f"1 {written} = {known[unit]:g} {_READ_IN[key]}")
            converted.setdefault(unit, []).append(header[j].strip())
    if not converted:
        return factors, None
    said = "; ".join(f"{', '.join(names)} in {written_as[unit]}" for unit, names in converted.items())
    return factors, TrackNote("units", f"{said} ({source}): converted with {'; '.join(how)}")


#: A log's units row as :func:`_written_units` gives it: the column name and the unit as written of each
#: quantity (:data:`_ALIASES`), and where the row is (``"its units row, line 2"``).
_Written = tuple[dict[str, tuple[str, str]], str]


def _written_unit(cells: list[str], j: int) -> str:
    """The unit a units row's `cells` give column `j`, as written without its parentheses ("" for none)."""
    return cells[j].strip().strip("()").strip() if j < len(cells) else ""


def _written_units(header: list[str], units: tuple[list[str], str] | None) -> _Written | None:
    """The name and the written unit of each quantity's column (:func:`_written_unit`), and where the units row is.

    What :func:`_altitude_mismatch` and :func:`_velocity_mismatch` need to
    name a units row that the values contradict; None without a units row.
    """
    if units is None:
        return None
    cells, source = units
    columns = {key: (header[j].strip(), _written_unit(cells, j)) for key, j in _column_index(header).items()}
    return columns, source


def _gpx_columns(text: str, where: str, dropped: _Dropped) -> tuple[dict[str, Any], int]:
    """The track points of a GPX file as the columns :func:`_build` takes, and how many points it has.

    Every track and segment, in the file's order; a point without a time or an
    elevation, with one of them or its position not a number, or outside
    :data:`PHYSICAL_LIMITS`, is dropped and counted. GPX
    has no velocities: they are differentiated from the positions.
    """
    try:
        import gpxpy
        import gpxpy.gpx
    except ImportError:
        raise ParameterError(
            "log", "GPX logs need the gpxpy package: pip install gpxpy (or paratrooper[gpx])"
        ) from None
    try:
        gpx = gpxpy.parse(text)
    except gpxpy.gpx.GPXException as exc:
        # gpxpy refuses the whole file for one point's elevation or position that is not a number (an
        # unreadable time it reads as none): those become NaN, and their points are dropped below
        try:
            gpx = gpxpy.parse(_GPX_POINT.sub(_gpx_point_numbers, text))
        except gpxpy.gpx.GPXException:
            raise ParameterError("log", f"{where} is not a readable GPX file: {str(exc).splitlines()[0]}") from None
    points = [p for track in gpx.tracks for segment in track.segments for p in segment.points]
    if not points:
        raise ParameterError("log", f"{where} has no GPX track points")
    rows: list[tuple[np.datetime64, float, float, float]] = []
    numbers = []
    for k, p in enumerate(points, 1):
        if p.time is None or p.elevation is None:
            dropped.add("without a time or an elevation", k, f"point {k}")
            continue
        values = {"lat": p.latitude, "lon": p.longitude, "altitude": p.elevation}
        unread = [key for key, v in values.items() if not math.isfinite(v)]
        if unread:
            name = {"lat": "lat", "lon": "lon", "altitude": "<ele>"}[unread[0]]
            dropped.add("with a cell that is not a finite number", k, f"point {k}: {name} is not a finite number")
            continue
        bad = [key for key, v in values.items() if not PHYSICAL_LIMITS[key][0] <= v <= PHYSICAL_LIMITS[key][1]]
        if bad:
            dropped.add("with a value no logger can record", k, f"point {k}: {bad[0]} {values[bad[0]]:g}")
            continue
        offset = p.time.utcoffset()
        stamp = (p.time if offset is None else p.time - offset).replace(tzinfo=None)  # UTC, naive
        rows.append((np.datetime64(stamp, "ms"), p.latitude, p.longitude, p.elevation))
        numbers.append(k)
    if len(rows) < MIN_READABLE and dropped.rows:
        raise _too_few(where, len(rows), len(points), "track points can be read", [dropped.summary()])
    utc = np.array([r[0] for r in rows], dtype="datetime64[ms]")
    data: dict[str, Any] = dict.fromkeys(_ALIASES)
    data.update(
        numbers=numbers,
        utc=utc,
        seconds=(utc - utc[0]).astype("timedelta64[ms]").astype(float) / 1000.0,
        lat=np.array([r[1] for r in rows]),
        lon=np.array([r[2] for r in rows]),
        altitude=np.array([r[3] for r in rows]),
    )
    return data, len(points)


#: A GPX track point (its namespace prefix, if any, in ``ns``), and in it its position and its elevation.
_GPX_POINT = re.compile(r"<(?P<ns>(?:[\w.-]+:)?)trkpt\b[^>]*?(?:/>|>.*?</(?P=ns)trkpt\s*>)", re.S)
_GPX_POSITION = re.compile(r"(\b(?:lat|lon)\s*=\s*)([\"'])(.*?)\2", re.S)
_GPX_ELEVATION = re.compile(r"(<(?P<ns>(?:[\w.-]+:)?)ele\s*>)(.*?)(</(?P=ns)ele\s*>)", re.S)


def _gpx_point_numbers(point: re.Match[str]) -> str:
    """A GPX track point's text with a latitude, longitude or elevation that is not a number made ``NaN``."""
    text = point.group(0)
    end = text.index(">") + 1
    tag = _GPX_POSITION.sub(
        lambda m: m.group(0) if _is_number(m.group(3)) else f"{m.group(1)}{m.group(2)}NaN{m.group(2)}", text[:end]
    )
    body = _GPX_ELEVATION.sub(
        lambda m: m.group(0) if _is_number(m.group(3)) else f"{m.group(1)}NaN{m.group(4)}", text[end:]
    )
    return tag + body


#: Words of the reasons (:class:`_Dropped`) for rows dropped as values no body or receiver makes, not misread.
_IMPOSSIBLE = ("no logger", "no body", "logged velocity", "path does not follow")


def _dropped_notes(dropped: _Dropped) -> list[TrackNote]:
    """One note per reason rows were dropped while reading: ``"impossible"`` values, the rest ``"malformed"``."""
    return [
        TrackNote(
            "impossible" if any(word in reason for word in _IMPOSSIBLE) else "malformed",
            f"{counted(n, 'row')} dropped {reason} (first: {detail})",
            int(n),
        )
        for reason, (n, detail) in dropped.reasons.items()
    ]


def _rows_flysight2(
    lines: list[str], where: str, dropped: _Dropped
) -> tuple[list[str], list[str], list[int], list[TrackNote], tuple[list[str], str] | None]:
    """Column names, data lines (without their ``$GNSS,`` tag), line numbers, notes and units of a FlySight 2 TRACK.CSV.

    The columns are those of the ``$COL,GNSS`` line; the ``$COL`` lines of
    other record types are accepted (:func:`_column_line`), and their
    records ignored with a note. The units are the cells of the
    ``$UNIT,GNSS`` line and where it is, None without one; a ``$UNIT`` line
    is declared once per record type, as a ``$COL`` line is.
    """
    declared: dict[str, tuple[int, list[str]]] = {}
    unit_lines: dict[str, tuple[int, list[str]]] = {}
    rows: list[str] = []
    numbers: list[int] = []
    ignored: dict[str, int] = {}
    for number, line in enumerate(lines, 1):
        if line.startswith("$GNSS,"):
            rows.append(line[6:].strip())
            numbers.append(number)
            continue
        line = line.strip()
        if not line:
            continue
        tag = line.split(",", 1)[0]
        if tag == "$COL":
            _column_line(declared, line, number, where)
        elif tag == "$UNIT":
            _column_line(unit_lines, line, number, where, what="units")
        elif tag in ("$FLYS", "$VAR", "$DATA"):
            continue
        elif tag.startswith("$"):
            ignored[tag] = ignored.get(tag, 0) + 1
        else:
            # a line cut or garbled in writing: not a fix, dropped and counted
            dropped.add("that are not FlySight 2 lines", number, f"line {number} is {line[:40]!r}")
    columns = declared["GNSS"][1] if "GNSS" in declared else None
    if columns is None and rows:
        raise ParameterError(
            "log",
            f"{where} has {counted(len(rows), '$GNSS line')} but no $COL,GNSS line declaring their columns",
        )
    if columns is not None and not _names_columns([c.strip().lower() for c in columns]):
        number = declared["GNSS"][0]
        raise ParameterError(
            "log",
            f"{where}: its $COL,GNSS line (line {number}) must name {NEEDED_COLUMNS}; it names "
            f"{', '.join(c.strip() for c in columns)[:80]!r}",
        )
    if columns is None or not rows:
        sensor = any(tag in ("$BARO", "$IMU") for tag in ignored)
        hint = " (this looks like a SENSOR.CSV: give the TRACK.CSV beside it)" if sensor else ""
        raise ParameterError("log", f"{where} has no $GNSS fixes{hint}")
    units = None
    if "GNSS" in unit_lines:
        number, cells = unit_lines["GNSS"]
        units = (cells, f"its $UNIT line, line {number}")
    notes = []
    if ignored:
        kinds = ", ".join(f"{n} {tag}" for tag, n in ignored.items())
        notes.append(TrackNote("ignored", f"lines of other kinds ignored: {kinds}", sum(ignored.values())))
    return columns, rows, numbers, notes, units


def _names_columns(names: list[str]) -> bool:
    """Whether the cells `names` (lower case) are a CSV log's header: a ``time`` and an altitude column."""
    return "time" in names and any(a in names for a in _ALIASES["altitude"])


#: The columns a log's header must name (:func:`_names_columns`), as a message says them.
NEEDED_COLUMNS = "at least 'time' and 'hMSL' (or 'altitude' or 'alt')"


def _without_trailing_blanks(cells: list[str]) -> list[str]:
    """A header's `cells` without the empty ones after its last name (a trailing comma, ``...,numSV,``)."""
    end = len(cells)
    while end > 1 and cells[end - 1] == "":
        end -= 1
    return cells[:end]


def _trimmed(cells: list[str], width: int) -> list[str]:
    """`cells` cut to `width` where those beyond it are all empty, else as they are (a row of another width)."""
    if len(cells) > width and not any(c.strip() for c in cells[width:]):
        return cells[:width]
    return cells


def _is_units_row(cells: list[str]) -> bool:
    """Whether `cells` are a units row: some cell, and each empty or in parentheses (FlySight 1's ``(deg)``)."""
    return any(cells) and all(c == "" or (c.startswith("(") and c.endswith(")")) for c in cells)


def _repeated_headers(
    body: list[tuple[int, str]],
    header: tuple[list[str], int],
    units: tuple[list[str], int] | None,
    where: str,
) -> list[tuple[int, str]]:
    """The numbered lines `body` of a CSV log without the header written again among them, and its units row.

    Two recordings joined (``cat a.CSV b.CSV``) hold the second's header
    and units row between the rows: the same `header` and `units` (their
    cells and line numbers) again are left out, as a FlySight
    2 ``$COL`` line written twice is; other ones are refused
    (:func:`_redeclared`), as the rows after them would be read by the
    first header's columns.
    """
    names = [c.lower() for c in header[0]]
    out = []
    skip_units = False
    for number, line in body:
        if not skip_units and "time" not in line.lower():
            # no header (it names a 'time' column), and so no units row after one: a row, kept without splitting it
            # (two thirds of reading a log was splitting every row to look for headers)
            out.append((number, line))
            continue
        cells = [c.strip() for c in line_cells(line)]
        if skip_units:
            skip_units = False
            if _is_units_row(cells):
                if units is not None and _without_trailing_blanks(
                    [c.lower() for c in cells]
                ) != _without_trailing_blanks([c.lower() for c in units[0]]):
                    raise _redeclared("log", where, (units[1], number), "units", (units[0], cells))
                continue
        lower = [c.lower() for c in cells]
        if _names_columns(lower):
            if _without_trailing_blanks(lower) != _without_trailing_blanks(names):
                raise _redeclared("log", where, (header[1], number), "columns", (header[0], cells))
            skip_units = units is not None
            continue
        out.append((number, line))
    return out


def _rows_csv(
    lines: list[str], where: str
) -> tuple[str, list[str], list[str], list[int], tuple[list[str], str] | None]:
    """Format, column names, data lines, line numbers and units of a FlySight 1 or plain CSV log.

    A units row is the line after the header whose cells are all empty or in
    parentheses (FlySight 1's ``,(deg),(deg),(m),...``); its cells and where it
    is are the units, None without one. Lines starting with ``#`` before the
    header, or between it and the units row or first row, are skipped as comments.
    """
    numbered = [(n, line.strip()) for n, line in enumerate(lines, 1) if line.strip()]
    # comment lines before the header are a plain CSV's preamble; after it no format writes one, and such a line
    # is a row like any other, dropped with the note of a row that cannot be read
    while len(numbered) > 1 and numbered[0][1].startswith("#"):
        numbered.pop(0)
    header = [c.strip() for c in line_cells(numbered[0][1])]
    names = [c.lower() for c in header]
    if not _names_columns(names):
        raise ParameterError(
            "log",
            f"{where} is not a FlySight 1, FlySight 2 or plain CSV log: its first line must name the columns, "
            f"with {NEEDED_COLUMNS}, separated by commas; it is "
            f"{numbered[0][1][:60]!r}",
        )
    unique_columns(header, where, f"its header (line {numbered[0][0]})", "log")
    body = numbered[1:]
    while body and body[0][1].startswith("#"):  # still the preamble: before the units row and the first row
        body.pop(0)
    units = None
    if body:
        cells = [c.strip() for c in line_cells(body[0][1])]
        if _is_units_row(cells):
            units = (cells, f"its units row, line {body[0][0]}")
            body = body[1:]
    units_line = numbered[1][0] if units is not None else 0
    body = _repeated_headers(body, (header, numbered[0][0]), (units[0], units_line) if units else None, where)
    # a header's trailing commas (some exporters write one) name no column: every row was refused for the width of
    # columns no row has; cells a row has beyond the header's, empty, are cut too (_table)
    header = _without_trailing_blanks(header)
    flysight1 = units is not None and all(c in names for c in ("lat", "lon", "hmsl", "veln", "vele", "veld"))
    skyderby = "h_speed" in names and "v_speed" in names and "veld" not in names
    kind = "flysight1" if flysight1 else "skyderby" if skyderby else "csv"
    return kind, header, [line for _, line in body], [n for n, _ in body], units


def _column_line(
    declared: dict[str, tuple[int, list[str]]],
    line: str,
    number: int,
    where: str,
    parameter: str = "log",
    what: str = "columns",
) -> None:
    """Add a FlySight 2 ``$COL,<record type>,<names>`` line to `declared` (record type: its line number and names).

    A file declares one ``$COL`` line per record type (TRACK.CSV ``GNSS``;
    SENSOR.CSV ``BARO``, ``HUM``, ``MAG``, ``IMU``, ``TIME``, ``VBAT``): a
    line of another record type is a declaration of its own. The same
    record type declared again with the same names is accepted, as a header
    written twice (two recordings joined) says nothing new; with other names
    it is refused, as its records would be read by one of two layouts at a
    guess and every value of the other misread. A ``$COL`` line without a
    record type declares nothing and is left aside. With `what` ``"units"``
    the line is a ``$UNIT,<record type>,<units>`` line, declared once in the
    same way (a second, other one would make every value of the record type
    read in one of two units at a guess).

    Raises
    ------
    ParameterError
        `parameter` (``"log"``, or ``"sensor"`` for a sensor log) if a
        ``$COL`` line names a column twice (:func:`~paratrooper.io.files.unique_columns`) or the
        line declares its record type's `what` again otherwise, naming both lines.
    """
    cells = [c.strip() for c in line_cells(line)]
    if len(cells) < 2 or not cells[1]:
        return
    kind, names = cells[1], cells[2:]
    if what == "columns":
        unique_columns(names, where, f"its $COL,{kind} line (line {number})", parameter)
    if kind in declared:
        first, earlier = declared[kind]
        if [n.lower() for n in earlier] != [n.lower() for n in names]:
            raise _redeclared(parameter, where, (first, number), f"{what} of its ${kind} records", (earlier, names))
        return
    declared[kind] = (number, names)


def _redeclared(
    parameter: str, where: str, numbers: tuple[int, int], what: str, both: tuple[list[str], list[str]]
) -> ParameterError:
    """The refusal of a log whose lines `numbers` declare its `what` (columns, units) as the two lists `both`.

    Two recordings joined into one file each with its own layout: the
    rows after the second would be read by the first at a guess, every
    value misread.
    """
    return ParameterError(
        parameter,
        f"{where}: lines {numbers[0]} and {numbers[1]} declare the {what} differently ({','.join(both[0])!r} and "
        f"{','.join(both[1])!r}): a file declares them once (give each recording as its own file)",
    )


class _Dropped:
    """Rows dropped while reading, by reason: how many, and the first one's line and what was wrong."""

    def __init__(self) -> None:
        self.reasons: dict[str, list[Any]] = {}

    def add(self, reason: str, number: int, detail: str) -> None:
        entry = self.reasons.setdefault(reason, [0, detail])
        entry[0] += 1

    @property
    def rows(self) -> int:
        return sum(int(n) for n, _ in self.reasons.values())

    def summary(self) -> str:
        return "; ".join(
            f"{counted(n, 'row')} {reason} (first: {detail})" for reason, (n, detail) in self.reasons.items()
        )


def _table(
    rows: list[str],
    numbers: list[int],
    width: int,
    dropped: _Dropped,
    *,
    header: str = "the header",
    where: str | None = None,
    last: int | None = None,
) -> tuple[list[list[str]], list[int], list[TrackNote]]:
    """The data lines of the header's width, split into cells.

    A short last line is a recording cut off (kind ``"truncated"``); any other
    line of another width is dropped as malformed and counted in `dropped`.

    Parameters
    ----------
    rows, numbers : list
        The data lines (without a record tag such as ``$GNSS,``) and their line numbers.
    width : int
        The number of columns `header` names.
    dropped : _Dropped
        Where the lines of another width are counted.
    header : str
        What names the columns, as a message says it (``"its $COL,IMU line (line 11)"``).
    where : str, optional
        The file, quoted, for a file read beside the log (a sensor log): its
        notes name it.
    last : int, optional
        The number of the file's last line, where `rows` are one record type of
        several: a short last row is cut off only when it is that line, and
        another width anywhere else.
    """
    notes = []
    # empty cells beyond the header's (a trailing comma) are no column: cut, so that the row is of the header's width
    table = [_trimmed(line_cells(row), width) for row in rows]
    # short beside the line before it: a row cut off; as short as the lines before, the header is wrong
    if (
        table
        and len(table[-1]) < width
        and (len(table) == 1 or len(table[-2]) == width)
        and (last is None or numbers[-1] == last)
    ):
        of = f" of {where}" if where else ""
        notes.append(
            TrackNote(
                "truncated",
                f"the last line{of} (line {numbers[-1]}) is truncated: {len(table[-1])} of {width} cells",
                1,
            )
        )
        table, numbers = table[:-1], numbers[:-1]
    if any(len(cells) != width for cells in table):
        kept, kept_numbers = [], []
        for cells, number in zip(table, numbers, strict=True):
            if len(cells) == width:
                kept.append(cells)
                kept_numbers.append(number)
            else:
                dropped.add(
                    f"from {where} with the wrong number of cells" if where else "with the wrong number of cells",
                    number,
                    f"line {number} has {len(cells)} cells, {header} names {width}",
                )
        table, numbers = kept, kept_numbers
    return table, numbers, notes


#: Values no GPS logger can record: a u-blox receiver (FlySight 1 and 2) works up to 50 km and 500 m/s
#: (its stated operational limits); the lowest land is 430 m below sea level (:data:`paratrooper.validation.EARTH_LAND`,
#: whose highest bounds a log's ground instead: an aircraft flies higher). Rows outside are dropped.
PHYSICAL_LIMITS: dict[str, tuple[float, float]] = {
    "lat": (-90.0, 90.0),
    "lon": (-180.0, 180.0),
    "altitude": (-500.0, 50_000.0),
    "vel_north": (-500.0, 500.0),
    "vel_east": (-500.0, 500.0),
    "vel_down": (-500.0, 500.0),
    "h_acc": (0.0, math.inf),
    "v_acc": (0.0, math.inf),
    "s_acc": (0.0, math.inf),
    "satellites": (0.0, 1000.0),
    "fix": (0.0, 100.0),
    "h_speed": (0.0, 500.0 * KMH),
    "v_speed": (-500.0 * KMH, 500.0 * KMH),
}
#: Largest speed a logger can record [m/s] (see :data:`PHYSICAL_LIMITS`).
MAX_SPEED = 500.0
#: A log is refused when fewer readable rows than this are left after dropping the unreadable ones:
#: a jump cannot be found in fewer (:func:`paratrooper.logs.phases.find_phases` needs 10 fixes).
MIN_READABLE = 10
#: The fastest fall recorded [m/s]: 601.26 km/h, Henrik Raimer's FAI speed-skydiving world record (13 September
#: 2016, Chicago), the highest 3-s average vertical speed of a body in its most streamlined posture over a window
#: that ends at the breakoff, 1707 m (5600 ft) above the ground (the FAI and USPA speed-skydiving rules).
FASTEST_FALL = 601.26 * KM_PER_HOUR
#: The altitude [m] :data:`FASTEST_FALL` is taken at: the breakoff, with the ground at sea level, the densest air
#: the record can have been set in, so the largest bound (:func:`fastest_fall`).
FASTEST_FALL_ALTITUDE = 5600.0 * FOOT


def fastest_fall(altitude: Any) -> Any:
    """The fastest a body falls at `altitude` [m]: :data:`FASTEST_FALL` at the density there [m/s].

    At terminal speed the drag ``ρ·v²·C_D·A/2`` of a body holds its weight,
    so its speed grows as ``1/sqrt(ρ)`` (ICAO standard atmosphere,
    :func:`~paratrooper.physics.atmosphere.isa_density`): 154 m/s at sea
    level, 182 m/s at 3350 m, 1253 m/s at 30 km. A stratospheric jump's
    1357.6 km/h (377 m/s, Felix Baumgartner's FAI record, 2012, from
    38969 m) is within it above 14.7 km.
    """
    return FASTEST_FALL * np.sqrt(isa_density(FASTEST_FALL_ALTITUDE) / isa_density(altitude))


def _too_few(where: str, kept: int, total: int, what: str, why: list[str]) -> ParameterError:
    """The refusal of a log with fewer than :data:`MIN_READABLE` usable rows: how many of how many, and why.

    Parameters
    ----------
    where : str
        The file, quoted.
    kept, total : int
        Rows left, and rows of the file.
    what : str
        What the `kept` rows are (``"data rows can be read"``).
    why : list of str
        What became of the others (none: every row was kept, the file is that short).
    """
    dropped = f"; {total - kept} dropped: {'; '.join(why)}" if why else ""
    return ParameterError(
        "log", f"{where}: only {kept} of {total} {what}, too few for a log (at least {MIN_READABLE}){dropped}"
    )


def _floats(cells: list[str]) -> np.ndarray:
    """The cells as floats, NaN where a cell is not a number."""
    try:
        return np.array(cells, dtype=float)
    except ValueError:
        out = np.empty(len(cells))
        for i, cell in enumerate(cells):
            try:
                out[i] = float(cell)
            except ValueError:
                out[i] = np.nan
        return out


def _columns(
    header: list[str],
    table: list[list[str]],
    numbers: list[int],
    where: str,
    dropped: _Dropped,
    truncated: int = 0,
    factors: dict[int, float] | None = None,
) -> dict[str, Any]:
    """The known columns of the readable rows: ``time`` as seconds and UTC, the rest as floats (absent: None).

    A row whose time cannot be read, or whose position, altitude, speed or
    accuracy is not a finite number or is outside :data:`PHYSICAL_LIMITS`,
    or whose logged vertical speed (down) is over the fastest fall at its
    altitude (:func:`fastest_fall`) by more than its stated speed accuracy,
    is dropped and counted in `dropped`; the rest is kept. `truncated` (0 or 1)
    is the cut-off last line :func:`_table` set aside, counted in a refusal's
    message with the rest. `factors` converts a column (by its index) to the
    track's units before it is checked (:func:`_unit_factors`).
    """
    factors = factors or {}
    index = _column_index(header)
    n = len(table)
    ok = np.ones(n, dtype=bool)
    times = [cells[index["time"]].strip() for cells in table]
    seconds, utc, bad_time, leaps = _times(times)
    for i in np.flatnonzero(bad_time):
        what = "a number of seconds" if utc is None else "an ISO 8601 time"
        dropped.add(
            "with a time that cannot be read", numbers[i], f"line {numbers[i]}: time {times[i]!r} is not {what}"
        )
    ok &= ~bad_time
    values: dict[str, np.ndarray | None] = {}
    blank = {
        key: np.array([not cells[j].strip() for cells in table], dtype=bool)
        for key, j in index.items()
        if key != "time"
    }
    unlogged = _unlogged(blank)
    zeroed = _zeroed(table, index, unlogged)
    for key in _ALIASES:
        if key == "time":
            continue
        if key not in index or key in unlogged or key in zeroed:
            values[key] = None
            continue
        j = index[key]
        column = _floats([cells[j] for cells in table]) * factors.get(j, 1.0)
        finite = np.isfinite(column)
        if key in _UNSTATED:
            finite |= blank[key]  # an accuracy left blank is one not stated, as one stated as 0 is (:func:`_build`)
        for i in np.flatnonzero(~finite & ok):
            dropped.add(
                "with a cell that is not a finite number",
                numbers[i],
                f"line {numbers[i]}: {header[j].strip()} {table[i][j].strip()!r} is not a finite number",
            )
        ok &= finite
        low, high = PHYSICAL_LIMITS[key]
        with np.errstate(invalid="ignore"):
            outside = finite & ((column < low) | (column > high))
        for i in np.flatnonzero(outside & ok):
            dropped.add(
                "with a value no logger can record",
                numbers[i],
                f"line {numbers[i]}: {header[j].strip()} {table[i][j].strip()}"
                + (f" ({column[i]:g} converted)" if j in factors else "")
                + f" is outside [{low:g}, {high:g}]",
            )
        ok &= ~outside
        values[key] = column
    velocities = [v for k in ("vel_north", "vel_east", "vel_down") if (v := values.get(k)) is not None]
    if velocities:
        squares = np.zeros(n)
        for v in velocities:
            squares += np.where(ok, v, 0.0) ** 2
        fast = ok & (squares > MAX_SPEED**2)
        for i in np.flatnonzero(fast):
            dropped.add(
                "with a value no logger can record",
                numbers[i],
                f"line {numbers[i]}: a speed of {math.sqrt(squares[i]):.0f} m/s is over {MAX_SPEED:g} m/s",
            )
        ok &= ~fast
    down = values["vel_down"]
    if down is None and values["v_speed"] is not None:
        down = values["v_speed"] / KMH  # Skyderby's, in km/h
    altitude = values["altitude"]
    if down is not None and altitude is not None:
        fastest = fastest_fall(np.where(ok, altitude, 0.0))
        # on top, the fix's stated speed accuracy (where it states none, the largest a usable fix may state)
        error = values["s_acc"] if values["s_acc"] is not None else np.full(n, QUALITY["max_s_acc"])
        falling = ok & (np.where(ok, down, 0.0) > fastest + error)
        for i in np.flatnonzero(falling):
            dropped.add(
                "with a vertical speed no body falls at",
                numbers[i],
                f"line {numbers[i]}: a vertical speed of {down[i]:.1f} m/s at {altitude[i]:.0f} m is over the "
                f"fastest fall there, {fastest[i]:.1f} m/s, with {error[i]:g} m/s of speed accuracy",
            )
        ok &= ~falling
    readable = int(ok.sum())
    if readable == 0 and not dropped.rows:
        raise ParameterError("log", f"{where} has a header but no data rows")
    if dropped.rows and readable < MIN_READABLE:
        total = readable + dropped.rows + truncated
        why = [dropped.summary()] + (["the last line truncated"] if truncated else [])
        raise _too_few(where, readable, total, "data rows can be read", why)
    keep = np.flatnonzero(ok)
    data: dict[str, Any] = {
        "numbers": [numbers[i] for i in keep],
        "seconds": seconds[keep],
        "utc": None if utc is None else utc[keep],
        "leap_rows": leaps,
        "blank": _blank_note(
            [header[index[k]].strip() for k in unlogged],
            blank,
            keep,
            header,
            index,
            [header[index[k]].strip() for k in zeroed],
        ),
    }
    for key, values_of in values.items():
        data[key] = None if values_of is None else values_of[keep]
    return data


#: The columns whose blank cells are values not stated (NaN), not rows that cannot be read: the accuracies.
_UNSTATED = ("h_acc", "v_acc", "s_acc")
#: The columns a log may leave blank in every row, as one without them (a GPX has neither velocities nor accuracies),
#: each group whole: a position is both coordinates, a velocity its three components.
_OPTIONAL = (
    ("lat", "lon"),
    ("vel_north", "vel_east", "vel_down"),
    *((k,) for k in _UNSTATED),
    ("satellites",),
    ("fix",),
)


def _unlogged(blank: dict[str, np.ndarray]) -> list[str]:
    """The keys of :data:`_OPTIONAL`'s groups whose columns are blank in every row (`blank`: each column's blank cells)."""
    out: list[str] = []
    for group in _OPTIONAL:
        present = [key for key in group if key in blank]
        if present and all(blank[key].size and bool(blank[key].all()) for key in present):
            out += present
    return out


def _zeroed(table: list[list[str]], index: dict[str, int], unlogged: list[str]) -> list[str]:
    """The velocity columns that hold 0 in every row (or 0 and blanks): a logger's stand-in for a speed it did not measure.

    Read as logged, a velD of zeros under an altitude falling 2850 m in 57 s
    was "no jump" (its peak 0.0 m/s); read as not logged, the velocity is
    differentiated from the altitude and the positions, as without the
    column, and a log truly at rest keeps its zero speeds.
    """
    out: list[str] = []
    for key in ("vel_north", "vel_east", "vel_down"):
        if key in index and key not in unlogged and table:
            text = [cells[index[key]].strip() for cells in table]
            values = _floats(text)
            blank = np.array([not cell for cell in text])
            # blank in some rows and 0 in the others is no more a measurement (the blanks dropped those rows)
            if np.all((values == 0.0) | blank):
                out.append(key)
    return out


def _blank_note(
    unlogged: list[str],
    blank: dict[str, np.ndarray],
    keep: np.ndarray,
    header: list[str],
    index: dict[str, int],
    zeroed: Sequence[str] = (),
) -> TrackNote | None:
    """The note of columns blank (`unlogged`) or 0 (`zeroed`) in every row, as written, and of accuracies blank at kept rows."""
    said = []
    if unlogged:
        said.append(f"{', '.join(unlogged)} blank in every row: read as not logged")
    if zeroed:
        said.append(f"{', '.join(zeroed)} 0 or blank in every row: read as not logged")
    for key in _UNSTATED:
        if key in blank and header[index[key]].strip() not in unlogged:
            at = int(blank[key][keep].sum())
            if at:
                said.append(f"{header[index[key]].strip()} blank at {counted(at, 'fix', 'fixes')}: taken as not stated")
    if not said:
        return None
    return TrackNote("ignored", "; ".join(said), 0)


def _times(cells: list[str]) -> tuple[np.ndarray, np.ndarray | None, np.ndarray, int]:
    """Seconds (from the first readable cell), UTC times (None for times in seconds), which cells are unreadable, and leap-second rows.

    The column is in seconds when its first cell is a number, else ISO 8601.
    A leap second, ``23:59:60.x`` (UTC inserts one at the end of a June or a
    December; GNSS receivers report it so), is the 61st second of its
    minute: its rows are kept, their UTC written ``23:59:59.x`` (numpy has
    no 60th second), and the elapsed time counts it, for them and for every
    row after it (read as a time that cannot be read, the second it lasted
    was lost: 63 m of fall over an apparent 0.2 s).
    """
    if not cells:
        return np.empty(0), None, np.zeros(0, dtype=bool), 0
    if _is_number(cells[0]):
        seconds = _floats(cells)
        bad = ~np.isfinite(seconds)
        first = seconds[np.flatnonzero(~bad)[0]] if (~bad).any() else 0.0
        return seconds - first, None, bad, 0
    leap = np.array(["T23:59:60" in c for c in cells], dtype=bool)
    if leap.any():
        cells = [
            c.replace("T23:59:60", "T23:59:59", 1) if is_leap else c for c, is_leap in zip(cells, leap, strict=True)
        ]
    seconds, utc, bad = _iso_seconds(cells)
    if leap.any() and utc is not None and not bad.all():
        shift = np.zeros(len(cells))
        shift[leap] += 1.0
        for midnight in np.unique(utc[leap & ~bad].astype("datetime64[D]") + np.timedelta64(1, "D")):
            shift[~bad & (utc >= midnight)] += 1.0
        seconds = seconds + shift - shift[np.flatnonzero(~bad)[0]]
    return seconds, utc, bad, int((leap & ~bad).sum())


def _iso_seconds(cells: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seconds from the first readable cell, UTC times and which cells are unreadable, of ISO 8601 cells."""
    utc = None
    column = np.array(cells)
    if bool(np.all(np.char.endswith(column, "Z"))):
        # the loggers' own form, read at once; anything unusual goes through the checks one by one
        stripped = np.char.rstrip(column, "Z")
        # numpy reads a sign after the time as a time zone (FlySight 2's '.-001' among them): not here
        plain = bool(np.all(np.char.find(stripped, "-", 11) < 0)) and bool(np.all(np.char.find(stripped, "+") < 0))
        if plain and _ISO.match(str(stripped[0])) and bool(np.all(np.char.find(stripped, "T") == 10)):
            try:
                utc = stripped.astype("datetime64[ms]")
            except ValueError:
                utc = None
    if utc is None:
        utc = _times_one_by_one(cells)
    bad = np.isnat(utc)
    if bad.all():
        return np.full(len(cells), np.nan), utc, bad
    first = utc[np.flatnonzero(~bad)[0]]
    seconds = (utc - first).astype("timedelta64[ms]").astype(float) / 1000.0
    seconds[bad] = np.nan
    return seconds, utc, bad


def _times_one_by_one(cells: list[str]) -> np.ndarray:
    """UTC times of ISO 8601 cells with 'Z', an offset or no zone (taken as UTC); NaT where a cell is not one."""
    stamps = []
    offsets = []
    for cell in cells:
        text = str(cell).strip()
        offset = 0
        if text.endswith(("Z", "z")):
            text = text[:-1]
        else:
            match = _OFFSET.search(text)
            if match and len(text) > 19:
                sign = 1 if match.group(1) == "+" else -1
                offset = sign * (int(match.group(2)) * 60 + int(match.group(3)))
                text = text[: match.start()]
        stamps.append(text.replace(" ", "T") if _ISO.match(text) else "NaT")
        offsets.append(offset)
    try:
        utc = np.array(stamps, dtype="datetime64[ms]")
    except ValueError:
        # a cell of the right shape but not a date (a 13th month): find it and leave it out
        utc = np.array([_one_time(s) for s in stamps], dtype="datetime64[ms]")
    return utc - np.array(offsets, dtype="timedelta64[m]").astype("timedelta64[ms]")


def _one_time(stamp: str) -> np.datetime64:
    try:
        return np.datetime64(stamp, "ms")
    except ValueError:
        return np.datetime64("NaT", "ms")


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


#: A recording gap across which the altitude changes, beyond the one spacing's descent the gap holds, by less than
#: this fraction [-] of what the descent on either side of it would lose over the rest of the gap is a jump of the
#: logger's clock, not time that passed (:func:`_clock_jumps`); so are the positions against the logged velocity
#: (:func:`_moved_time`), and a step longer than the spacing by less than a gap (:func:`_clock_steps`). Measured
#: on the shared real logs and Skyderby's 21 scanner logs, at their rates and thinned to 1 Hz: no step comes nearer
#: than 13 times this bound in the positions (a real 1.2-s gap of #RWL; J6's 2.4-s gap 16 times), nor than 30
#: times in the altitude across a step shorter than a gap (#703 thinned, 1.2 s); most scanner logs state no
#: accuracies (50 m), and their positions tell nothing.
CLOCK_FRACTION = 0.1
#: Seconds of fixes on either side of a gap over which its descent rates are taken [s] (at least one spacing).
CLOCK_SPAN = 1.0


def gap_steps(t: np.ndarray) -> np.ndarray:
    """Which steps between fixes at times `t` [s] are recording gaps: longer than :data:`GAP_FACTOR` times the median."""
    steps = np.diff(t)
    return steps > GAP_FACTOR * spacing(t)


def _clock_jumps(
    t: np.ndarray,
    altitude: np.ndarray,
    error: np.ndarray,
    place: tuple[np.ndarray, ...] | None = None,
) -> tuple[np.ndarray, list[TrackNote]]:
    """The times with the logger's clock jumps taken out, and a note on each (kind ``"clock"``).

    A gap (a spacing over :data:`GAP_FACTOR` times the median) is a clock
    jump when the altitude descends faster than :data:`MOVING` on both sides
    of it (over :data:`CLOCK_SPAN`), and its change across the gap beyond
    one median spacing's descent at the mean of the two rates, made larger
    by the vertical accuracy both fixes state (`error` [m], a usable fix's
    largest where they state none), is still less than :data:`CLOCK_FRACTION` of the slower rate
    times the gap's duration less that spacing: a gap always holds one
    spacing of time that passed (the fix after it is the next fix), so a
    clock step of 1 or 2 s (a leap second is a real 1-s step) loses that
    spacing's descent and no more, which held against the whole gap hid
    such steps. A body that descends on both sides of a gap cannot have
    stayed at one altitude for most of the rest of it (one that lands in it
    is at rest after it), and the altitude's errors cannot hide that. One
    that slows in the gap (a wingsuit's flare) is still no clock jump: its
    descent over the gap's time beyond the spacing stays above that
    fraction of its slower rate, or, its speed gone into height, it climbs
    and loses less than the spacing's descent, by more than the bound as
    well (the distance from one spacing's descent counts both ways). The
    gap is then given the time the mean of the two rates takes to lose the
    altitude lost (at least the median spacing), and the fixes after it are
    moved back by the rest: phase durations, fits and speeds do not count
    time the clock added. The UTC times after it are moved back with them
    (:func:`_build`), as those after a clock set back are moved on
    (:func:`_clock_resets`): the times of day after it keep their distance
    from those before it.

    With `place`, the fixes' east and north [m] (:func:`_east_north`), their
    horizontal accuracies [m] and their logged velE and velN [m/s], the
    positions tell as the altitude does where the altitude does not, and its
    change across the step is within :data:`ACCURACY_SIGMAS` times the two
    vertical accuracies of one spacing's descent (:func:`_moved_time`): under the Loen log's canopy, 9.5 m/s over the
    ground and 5.7 m/s down, hAcc 0.45 m and vAcc 0.75 m, a 1-s step is
    9.5 m the positions did not move, within 0.9 m of their two accuracies
    (a tenth of it is 0.95 m), where the altitude's 5.7 m is within 1.5 m.
    A 0.4-s step there stays hidden (0.38 m allowed), as do steps of 2 s
    or less where hAcc is 3 m (the FlySight 2 excerpt). So is a step longer
    than the median by less than a gap held (:func:`_clock_steps`): 0.4 s
    more on a 1-Hz log's 1-s steps, 22 m of 55 m/s free fall that the
    altitude, its vAcc 1 m, did not lose.
    """
    if t.size < 3:
        return t, []
    steps = np.diff(t)
    median = spacing(t)
    out = t.copy()
    notes = []
    gaps = gap_steps(t)
    # the smaller of the two accuracies at each fix: the coordinate that tells more (both are metres)
    least = error if place is None else np.fmin(error, place[2])
    for i in _clock_steps(t, gaps, least, median):
        rates = _descent_rates(t, altitude, int(i), max(CLOCK_SPAN, median))
        if rates is None:
            continue  # a gap at an end of the log: no rate on one side
        lost = float(altitude[i] - altitude[i + 1])
        # the fix after a gap is the next fix: one spacing of the gap is time that passed, its descent not the clock's
        off = abs(lost - 0.5 * (rates[0] + rates[1]) * median)
        beyond = off + error[i] + error[i + 1]
        # the positions say so only where the altitude does not say otherwise: one spacing's descent within its errors
        agrees = off <= ACCURACY_SIGMAS * (error[i] + error[i + 1])
        if min(rates) > MOVING and beyond < CLOCK_FRACTION * min(rates) * (steps[i] - median):
            taken = _descent_time(lost, rates, median)
            said = (
                f"the altitude changes by {-lost:+.1f} m, descending at {rates[0]:.1f} and {rates[1]:.1f} m/s on "
                f"either side, {taken:.1f} s of descent"
            )
        elif agrees and place is not None and (moved := _moved_time(place, int(i), median, float(steps[i]))):
            taken, said = moved
        else:
            continue
        out[i + 1 :] -= steps[i] - taken
        notes.append(
            TrackNote(
                "clock",
                f"the clock jumps by {steps[i] - taken:.1f} s after t = {out[i]:.1f} s: across its "
                f"{steps[i]:.1f}-s {'gap' if gaps[i] else 'step'} {said}; the times after it, and their "
                "UTC, are moved back",
                0,
                float(out[i]),
                float(out[i + 1]),
            )
        )
    return out, notes


def _clock_steps(t: np.ndarray, gaps: np.ndarray, error: np.ndarray, median: float) -> np.ndarray:
    """The steps between fixes at times `t` [s] that :func:`_clock_jumps` holds against a clock jump: the fix before each.

    The recording gaps (`gaps`, :func:`gap_steps`), and the steps longer than the
    `median` [s] by less than a gap's :data:`GAP_FACTOR` (a 1-Hz log's 1.4-s
    step) where the two fixes' smaller `error` [m] (vertical or horizontal,
    whichever tells more) is within :data:`CLOCK_FRACTION` of what
    :data:`MAX_SPEED` covers in the time beyond the spacing: the same bound
    tells both, and a step that no speed can take past it (a receiver's
    jitter of milliseconds) is none to hold.
    """
    steps = np.diff(t)
    told = (error[1:] + error[:-1]) < CLOCK_FRACTION * MAX_SPEED * (steps - median)
    return np.flatnonzero(gaps | ((steps > median) & told))


def _moved_time(place: tuple[np.ndarray, ...], i: int, median: float, step: float) -> tuple[float, str] | None:
    """The time [s] the positions say passed from fix `i` to the next, and what they say, where the clock jumped.

    `place` as :func:`_clock_jumps` has it. The rule of the altitude, on the
    positions: the fixes move faster than :data:`MOVING` over the ground on
    both sides of the `step` [s] (their logged velocities), and the positions
    across it, beyond one `median` spacing [s] of the mean of the two
    velocities and with both fixes' stated accuracies, are within less than
    :data:`CLOCK_FRACTION` of the slower speed times the step less that
    spacing: a body that moves on both sides did not stay in one place for
    most of the rest of the step (to come round to where it was, 360 degrees
    in 1 s at 10 m/s, is 6 g of turn). The time is that the mean velocity takes
    to cover the move along it, at least the spacing. None otherwise, or
    where a position or velocity is NaN.
    """
    east, north, error, vel_east, vel_north = place
    speeds = np.hypot(vel_east[i : i + 2], vel_north[i : i + 2])
    mean = (0.5 * (vel_east[i] + vel_east[i + 1]), 0.5 * (vel_north[i] + vel_north[i + 1]))
    moved = (east[i + 1] - east[i], north[i + 1] - north[i])
    beyond = math.hypot(moved[0] - mean[0] * median, moved[1] - mean[1] * median) + error[i] + error[i + 1]
    slower = float(np.min(speeds))
    if not (slower > MOVING and beyond < CLOCK_FRACTION * slower * (step - median)):
        return None
    along = (moved[0] * mean[0] + moved[1] * mean[1]) / (mean[0] ** 2 + mean[1] ** 2)
    taken = max(median, float(along))
    said = (
        f"the positions move {math.hypot(*moved):.1f} m, at {speeds[0]:.1f} and {speeds[1]:.1f} m/s over the ground "
        f"on either side, {taken:.1f} s of it"
    )
    return taken, said


def _descent_time(lost: float, rates: tuple[float, float], spacing: float) -> float:
    """The time [s] the mean of two descent `rates` [m/s] takes to lose `lost` [m], at least `spacing` [s].

    An altitude gained (`lost` negative), against the descent on both
    sides, is no time of descent: one `spacing`.
    """
    return max(spacing, lost / (0.5 * (rates[0] + rates[1])))


def _descent_rates(t: np.ndarray, altitude: np.ndarray, i: int, span: float) -> tuple[float, float] | None:
    """The descent rates [m/s] over `span` [s] of fixes up to fix `i`, and from fix ``i + 1`` on.

    None when one side has no fix but its end one (a step at an end of the
    log), or its times do not increase (no rate can be taken over them).
    """
    j = int(np.flatnonzero(t[: i + 1] >= t[i] - span)[0])
    k = int(np.flatnonzero(t[i + 1 :] <= t[i + 1] + span)[-1]) + i + 1
    if j == i or k == i + 1 or not (t[i] > t[j] and t[k] > t[i + 1]):
        return None
    return (
        float((altitude[j] - altitude[i]) / (t[i] - t[j])),
        float((altitude[i + 1] - altitude[k]) / (t[k] - t[i + 1])),
    )


def _clock_set_back(t: np.ndarray, altitude: np.ndarray, i: int, spacing: float, span: float, most: int) -> bool:
    """Whether fix `i`, at or behind fix ``i − 1``'s time, is the next fix of a clock set back by up to `most` rows.

    The clock runs on at the usual `spacing` [s] (within a tenth) through
    the rows the step goes behind, at most `most` of them, from the last row
    before fix `i`'s time on (so none of them is a row dated ahead: the step
    into such a row is no spacing), and from fix `i` on over `span` [s]; the
    log descends faster than :data:`MOVING` on both sides, and the altitude
    lost from fix ``i − 1`` to fix `i` is one spacing's descent (within half
    of it): fix `i` continues the descent, one spacing after fix ``i − 1``.
    A repeated fix, or a second receiver's at the same time, loses none;
    rows out of order, the altitude of an earlier moment, rise across the
    step. A clock set back by one spacing stamps fix `i` with fix
    ``i − 1``'s time.
    """
    earlier = np.flatnonzero(t[:i] < t[i])
    if not earlier.size or i + 1 >= t.size or i - 1 - int(earlier[-1]) > most:
        return False
    after = t[i : i + max(2, math.ceil(span / spacing) + 1)]
    runs = np.concatenate([np.diff(t[int(earlier[-1]) : i]), np.diff(after)])
    if not bool(np.all(np.abs(runs - spacing) <= 0.1 * spacing)):
        return False
    # the rates on either side, as a clock set back further is taken out (the fixes from `i` on run on)
    rates = _descent_rates(t, altitude, i - 1, span)
    if rates is None:
        return False
    rate = 0.5 * (rates[0] + rates[1])
    lost = float(altitude[i - 1] - altitude[i])
    return min(rates) > MOVING and abs(lost - rate * spacing) < 0.5 * rate * spacing


def _run_ahead(t: np.ndarray, i: int, spacing: float, dropped: np.ndarray) -> int | None:
    """The first of the rows before row `i` dated ahead of it, where the rows on either side of them run on without them.

    Row `i` steps back from row ``i − 1``. The rows from the one returned to
    ``i − 1`` are at or after row `i`'s time, every row before them but the
    `dropped` ones (rows dated ahead found earlier) is before it, and row
    `i` comes within :data:`GAP_FACTOR` times `spacing` [s] for each of
    those rows and itself after the row before them: what is left of the
    log without them has no recording gap there. None when no such rows are
    there (the rows after the step behind the whole log before it, as a
    clock set back leaves them).
    """
    below = np.flatnonzero(t[:i] < t[i])
    if not below.size:
        return None
    before = int(below[-1])
    # an earlier row dated ahead, already to be dropped, is no row the step is behind (two such rows, the
    # first dated past the second's place, refused the log as a clock set back)
    kept = t[: before + 1][~dropped[: before + 1]]
    if float(np.max(kept)) >= t[i] or t[i] > t[before] + (i - before) * GAP_FACTOR * spacing:
        return None
    return before + 1


#: The columns of what a fix measures (:func:`_written_again`): a row written again as it was repeats them all.
_MEASURED = ("lat", "lon", "altitude", "vel_north", "vel_east", "vel_down", "h_speed", "v_speed")


def _written_again(t: np.ndarray, fixes: np.ndarray) -> np.ndarray:
    """Which rows repeat an earlier row as it was: its time `t` [s] and every value of its row of `fixes`.

    `fixes` holds the rows' :data:`_MEASURED` columns, NaN in a column the
    log does not have.
    """
    # no value within PHYSICAL_LIMITS is infinite: a column the log does not have compares equal to itself so
    table = np.column_stack([t, np.where(np.isnan(fixes), np.inf, fixes)])
    _, first = np.unique(table, axis=0, return_index=True)
    again = np.ones(t.size, dtype=bool)
    again[first] = False
    return again


def _clock_resets(
    t: np.ndarray,
    altitude: np.ndarray,
    error: np.ndarray,
    again: np.ndarray,
    numbers: list[int],
    where: str,
) -> tuple[np.ndarray, list[TrackNote], np.ndarray]:
    """The times with the logger's clock going back taken out, a note on each (kind ``"clock"``), and the rows ahead.

    Rows each behind the row before them, itself ahead of its own (times
    that jump back and forth), more than :func:`_too_many`
    allows (a log's worth, and :data:`INTERLEAVED` of its rows), are two
    recordings' rows interleaved, refused (:func:`_interleaved`): dropped as
    out of order, or the first step taken for a clock set back, they would
    lose one recording whole. A clock set back by up to :data:`CLOCK_SPAN`
    of fixes, the rows on either side of the step running on at the spacing
    and the altitude after it one spacing's descent on from the one before
    it (:func:`_clock_set_back`), is taken out: the fixes after it are moved
    on, one spacing after the fix before the step. Otherwise, a
    step back in time after which the log comes back past the time before
    it within one row or :data:`CLOCK_SPAN` of fixes is a repeated or
    out-of-order fix: it is left alone here, and :func:`_build` drops its
    rows with a note. So are the rows before the step, one or up to
    :data:`CLOCK_SPAN` of fixes, when they are ahead of the row after it
    and the rows on either side of them run on without them
    (:func:`_run_ahead`): rows dated wrong, not a clock that goes back (the
    rows of a clock set back are behind many rows before the step). Left in
    the times they would put every later row behind them; they are
    returned, and :func:`_build` drops them. Rows behind the step that each
    repeat a row before it as it was (`again`: its time and what it
    measured), however many, are the log written again, not a clock set
    back: left alone too, and dropped as repeated fixes; no time is moved.
    More rows dated ahead, where the
    altitude does not say when they were recorded (below), are refused,
    naming them. A longer step back after which the clock runs on (its next
    fixes, over :data:`CLOCK_SPAN`, increase) is the clock set back, a
    reset of the logger's clock or two recordings in one file: dropping the
    rows behind would drop the rest of the log. When the altitude descends
    faster than :data:`MOVING` on both sides of it, the time across it is
    the one the mean of the two rates takes to lose the altitude lost there
    (at least the median spacing), as :func:`_clock_jumps` takes a forward
    jump out, and the fixes after it are moved on; else nothing says how
    much time passed (the logger on the ground, or two recordings), and the
    log is refused. So it is when the altitude rises across the step by
    more than the two fixes' vertical accuracies while it descends on both
    sides: no time of descent takes it there (rows of an earlier moment
    again, or a later jump). The UTC times after it are moved on with the
    fixes' times: behind those before it, they are not the time of day.

    Parameters
    ----------
    t : ndarray
        Times of the fixes in the file's order [s].
    altitude : ndarray
        Their altitudes [m].
    error : ndarray
        Their vertical accuracies [m], the largest of a usable fix where they state none.
    again : ndarray of bool
        The rows that repeat an earlier row as it was (:func:`_written_again`).
    numbers : list of int
        Their line (or point) numbers in the file.
    where : str
        The file, quoted.

    Returns
    -------
    t : ndarray
        The times, the clock set back taken out [s].
    notes : list of TrackNote
        One per clock set back.
    lone : ndarray of bool
        The rows dated ahead of the rows on either side, to drop.

    Raises
    ------
    ParameterError
        ``"log"`` if the clock goes back for longer than a repeated fix,
        its rows are not rows written again, and the altitude does not say
        how much time passed, naming the line (or the rows dated ahead, more
        than are dropped); or if too many rows are behind the row before
        them (two recordings interleaved), naming how often and how far.
    """
    out = t.copy()
    lone = np.zeros(t.size, dtype=bool)
    steps = np.diff(t)
    # rows behind the row before them, itself ahead of its own: the times jump back and forth (rows written in
    # reverse order only go back, and are left to the drop below)
    back_rows = np.flatnonzero(steps[1:] < 0) + 2
    back_rows = back_rows[steps[back_rows - 2] > 0]
    if _too_many(back_rows.size, t.size):
        # too many for a row or a stretch out of order: two recordings' rows alternating, whose every step back
        # dropped (or the first taken for a clock set back) loses one of them
        every = round(float(np.median(np.diff(back_rows)))) if back_rows.size > 1 else t.size
        which = "every other row" if every == 2 else f"one row in {every}"
        raise _interleaved(
            where,
            _TIMES,
            f"{which} ({back_rows.size} of {t.size} rows, from line {numbers[back_rows[0]]}) is "
            f"{float(np.median(-steps[back_rows - 1])):.1f} s (median) behind the row before it",
        )
    forward = steps[steps > 0]
    if out.size < 3 or not forward.size:
        return out, [], lone
    median = float(np.median(forward))
    span = max(CLOCK_SPAN, median)
    # the most rows a repeated or misdated stretch holds: one, or CLOCK_SPAN of fixes (to the times' rounding)
    most = max(1, math.floor(CLOCK_SPAN / median * (1.0 + 1e-9)))
    notes = []
    latest = out[0]

    def move_on(i: int, shift: float, said: str) -> None:
        """The times from fix `i` on moved on by `shift` [s], with a note ending in `said`."""
        out[i:] += shift
        notes.append(TrackNote("clock", f"the clock goes back by {said}", 0, float(out[i - 1]), float(out[i])))

    i = 1
    while i < out.size:
        if out[i] <= latest == out[i - 1] and _clock_set_back(out, altitude, i, median, span, most):
            # the clock set back by up to `most` rows: the fix after the step is the next one, one spacing on
            back = float(out[i - 1] - out[i])
            said = f"one spacing ({median:.1f} s)" if back == 0.0 else f"{back + median:.1f} s"
            move_on(
                i,
                back + median,
                f"{said} at line {numbers[i]}, after t = {out[i - 1]:.1f} s: the altitude there is the next fix's; "
                "the times after it, and their UTC, are moved on",
            )
            latest = out[i]
            i += 1
            continue
        if out[i] >= latest:
            latest = out[i]
            i += 1
            continue
        ahead = np.flatnonzero(out[i:] > latest)
        end = i + int(ahead[0]) if ahead.size else out.size
        behind = end - i
        first = _run_ahead(out, i, median, lone)
        # rows before the step far ahead of the log on either side, not a fix out of order behind them: with a
        # second such row dated later still (two rows apart), the row between was taken for the one out of order
        far = first is not None and i - first <= most and out[i - 1] - out[i] > GAP_FACTOR * median * (i - first + 1)
        if (behind <= most and not far) or bool(np.all(again[i:end])):
            # a repeated or out-of-order fix, or rows written again as they were: dropped by the caller, with a note
            i = end
            continue
        if first is not None and i - first <= most:
            # the rows just before the step are ahead, the rows on either side of them continuous: dropped by the
            # caller, with a note, and the rows after them run on from the one before them
            lone[first:i] = True
            latest = out[i]
            i += 1
            continue
        next_rows = out[i : min(end, i + max(2, math.ceil(span / median) + 1))]
        if not bool(np.all(np.diff(next_rows) > 0)):
            i = end  # rows in disorder, not a clock that runs on: dropped by the caller, with a note
            continue
        # out[i - 1] is the latest time: the rows before a step back further on are passed over above
        back = float(out[i - 1] - out[i])
        rates = _descent_rates(out, altitude, i - 1, span)
        lost = float(altitude[i - 1] - altitude[i])
        # an altitude gained across the step beyond the fixes' errors, against the descent on both sides
        rising = rates is not None and min(rates) > MOVING and -lost > error[i - 1] + error[i]
        if rates is None or not min(rates) > MOVING or rising:
            why = "not descending on both sides"
            if rising:
                why = f"rising {-lost:.1f} m across the step while descending on both sides"
            if first is not None and i - first < behind:
                # the rows after the step run on from the row before a shorter stretch dated ahead: the larger
                # body of rows is taken for the clock's, that stretch for the one dated wrong
                raise ParameterError(
                    "log",
                    f"{where}: lines {numbers[first]} to {numbers[i - 1]} ({i - first} rows) jump "
                    f"{out[first] - out[first - 1]:.1f} s ahead of line {numbers[first - 1]}, and line {numbers[i]} "
                    f"after them runs on from it: more rows dated ahead than the {counted(most, 'row')} "
                    f"({CLOCK_SPAN:g} s of fixes) dropped as dated wrong, and the altitude, {why}, does not say "
                    "when they were recorded; correct their times or delete them",
                )
            said = "to the end of the log" if end == out.size else f"until line {numbers[end]}"
            raise ParameterError(
                "log",
                f"{where}: the clock goes back by {back:.1f} s at line {numbers[i]} (after line {numbers[i - 1]}) "
                f"and stays behind {said}, {behind} rows: a reset of the logger's clock or two recordings in one "
                f"file, and the altitude, {why}, does not say how much time passed; split the file at line "
                f"{numbers[i]}",
            )
        taken = _descent_time(lost, rates, median)
        move_on(
            i,
            back + taken,
            f"{back:.1f} s at line {numbers[i]}, after t = {out[i - 1]:.1f} s: across it the altitude changes by "
            f"{-lost:+.1f} m, descending at {rates[0]:.1f} and {rates[1]:.1f} m/s on either side, {taken:.1f} s of "
            "descent; the times after it, and their UTC, are moved on",
        )
        latest = out[i]
        i += 1
    return out, notes, lone


#: The most fixes of a glitch of the receiver's positions or altitude [-]: a run of them that the log leaves and
#: comes back to faster than a body (:func:`_runs_away`, :func:`_position_spikes`), or that such a step cuts off at
#: an end of the log (:func:`_ends_away`), is dropped. 4 s of a 5-Hz FlySight's fixes: a receiver's glitch is a fix
#: or a few, and none of the shared real logs or of Skyderby's 21 scanner logs has a step no body makes at all. A
#: longer run is no glitch: two logs interleaved in 5-s blocks are runs of 25 fixes, refused as two recordings
#: (:func:`_refuse_interleaved`), not half their fixes dropped.
GLITCH_RUN = 20


def _altitude_spikes(
    t: np.ndarray,
    altitude: np.ndarray,
    error: np.ndarray,
    rates: tuple[np.ndarray, ...] | None = None,
    rate_error: np.ndarray | None = None,
) -> np.ndarray:
    """Which fixes have an altitude no body can have reached: a run away from the fixes on both sides, faster than :data:`MAX_SPEED`.

    Parameters
    ----------
    t : ndarray
        Times of the fixes, increasing [s].
    altitude : ndarray
        Their altitudes [m].
    error : ndarray
        Their stated vertical accuracies [m], a usable fix's largest where
        they state none.
    rates, rate_error : optional
        The logged velocity along the altitude, as a one-tuple (minus
        velD) [m/s], and the fixes' stated speed accuracies [m/s]: a step
        off it (:meth:`_Reach.strays`) bounds a run too (30 m up for 2 s
        and back, within a body's reach, where velD says the body fell on).

    Returns
    -------
    ndarray of bool
        True at the fixes of a run (one fix or more) that the step into it
        and the step out of it leave in opposite directions, each by more
        than :data:`MAX_SPEED` times the time between them plus the two
        fixes' stated accuracies (the fastest a logger records, and its
        errors, cannot take the altitude there and back: a 2000-m spike in a
        5-Hz log is 10 km/s), while the fixes on its two sides agree within
        the same bound, and which holds no more fixes than the stretches of
        the log on either side of it: the larger body of fixes is taken for
        the true altitude (:func:`_runs_away`). Across a recording gap a
        glitch can be within that bound of the fix across it (3000 m above
        it after 12.2 s is 246 m/s): the step there is one no body makes
        when the glitch is further from that fix than the fix on the run's
        other side is, by more than the bound between those two
        (:meth:`_Reach.steps`). A run of more than :data:`GLITCH_RUN` fixes
        is no glitch, and is left to :func:`_refuse_interleaved`. A fix away
        from one side only is a step, which may be real, and is kept, but for
        a glitch's run at an end of the log after such a step, beside a far
        longer stretch (:func:`_ends_away`): no fix after them says the step
        was real.
    """
    if t.size < 3:
        return np.zeros(t.size, dtype=bool)
    reach = _Reach(t, (altitude,), error, rates=rates, rate_error=rate_error)
    return _runs_away(reach) | _ends_away(reach.far(), t.size)


def _runs_away(reach: _Reach, longest: int = GLITCH_RUN) -> np.ndarray:
    """Which fixes are in a glitch's run that `reach`'s one coordinate leaves and comes back to faster than a body.

    A run of :func:`_out_and_back`'s of at most `longest` fixes, and no more
    than the stretches of the log on either side of it
    (:func:`_excursions`): the larger body of fixes is taken for the true
    coordinate.
    """
    if reach.t.size < 3:
        return np.zeros(reach.t.size, dtype=bool)
    return _between_steps(reach.steps(), reach.t.size, _out_and_back(reach), longest=longest)


def _out_and_back(reach: _Reach) -> Callable[[int, int], bool]:
    """Whether the run between two of `reach`'s steps is one its one coordinate leaves and comes back to.

    ``back(k, m)`` for the run of fixes ``k+1..m`` (:func:`_excursions`):
    the step into it and the step out of it leave it in opposite
    directions, each a step no body makes (:meth:`_Reach.steps`: further
    than `reach`'s rate times the time between its two fixes plus their
    errors, or, across a recording gap, further from the fix across it
    than the fix on the run's other side is, by more than that between
    those two, or off the logged velocity: :meth:`_Reach.strays`), while
    the fixes on its two sides agree (:meth:`_Reach.agree`). The directions
    are the steps' beyond the logged velocity (:meth:`_Reach.drift`, the
    steps themselves without it): a velocity glitch the coordinate does not
    follow is off it the same way on every step, a glitch of the coordinate
    out and back.
    """
    steps = np.arange(reach.t.size - 1)
    (drift,) = reach.drift(steps, steps + 1)
    way = np.sign(drift)
    return lambda k, m: bool(way[k] == -way[m]) and reach.agree(k, m + 1)


def _excursions(
    steps: np.ndarray, size: int, back: Callable[[int, int], bool], shortest: int = 1
) -> list[tuple[int, int]]:
    """The runs between two of `steps` that the log comes back from, each as its first fix and the one after its last.

    `steps` are the fixes (increasing) after which the next is further than
    a body reaches. The fixes ``k+1..m`` between two consecutive ones ``k``
    and ``m`` are a run when ``back(k, m)`` says the fixes on its two sides
    agree (and, where it matters, that the steps go out and back), and it
    holds at least `shortest` fixes and no more than the stretches of the
    log on either side of it: the larger body of fixes is taken for the log.
    """
    out = []
    cuts = [-1, *steps.tolist(), size - 1]  # each stretch: one step's far fix to the next's near one
    for n in range(1, len(cuts) - 2):
        k, m = cuts[n], cuts[n + 1]
        run, before, after = m - k, k - cuts[n - 1], cuts[n + 2] - m
        if shortest <= run <= min(before, after) and back(k, m):
            out.append((k + 1, m + 1))
    return out


def _between_steps(
    steps: np.ndarray, size: int, back: Callable[[int, int], bool], shortest: int = 1, longest: int = GLITCH_RUN
) -> np.ndarray:
    """Which of `size` fixes are in a glitch: a run of :func:`_excursions`'s of at most `longest` fixes.

    A longer run is no glitch of the receiver (:data:`GLITCH_RUN`), and is
    kept here: :func:`_refuse_interleaved` refuses the log it is in.
    """
    out = np.zeros(size, dtype=bool)
    for first, end in _excursions(steps, size, back, shortest):
        if end - first <= longest:
            out[first:end] = True
    return out


#: The hardest opening load a personnel canopy is built for, drag over weight [g]: the D-6 series 4 round
#: canopy's limit of 10 g (as quoted by secondary sources: docs/limits.md, "The opening shock"); the sport ram-air
#: openings in the shared FlySight 2 logs peak at 2.3 to 3.9 g on their accelerometers.
OPENING_LOAD = 10.0
#: The fastest a body's velocity changes in a jump [m/s²]: :data:`OPENING_LOAD` of drag, and the weight on top
#: of it (``|dv/dt| <= |drag|/m + g``), 11 g.
MAX_ACCELERATION = (OPENING_LOAD + 1.0) * STANDARD_GRAVITY


@dataclass(frozen=True)
class _Spike:
    """A run of fixes whose velocity component no body reaches between its neighbours (:func:`_velocity_spikes`).

    ``first`` to ``last`` are the run's fixes, ``before`` and ``after`` its
    neighbours, `rate` the component's coordinate's rate from ``start`` to
    ``end`` [m/s]: ``before`` and ``after``, or, for a neighbour across a
    recording gap, the run's own fix on that side.
    """

    first: int
    last: int
    before: int
    after: int
    rate: float
    start: int
    end: int
    off: float = math.nan


def _velocity_spikes(
    t: np.ndarray,
    velocity: np.ndarray,
    s_acc: np.ndarray,
    rate: Any,
    follows: _Reach | None = None,
    stepped: bool = False,
) -> list[_Spike]:
    """The runs of fixes whose velocity component no body reaches between its neighbours, and the path does not follow.

    Parameters
    ----------
    t : ndarray
        Times of the fixes, increasing [s].
    velocity : ndarray
        One logged component of their velocity [m/s].
    s_acc : ndarray
        Their stated speed accuracies [m/s] (a usable fix's largest where they state none).
    rate : callable
        ``rate(a, b)``: the mean rate of the component's coordinate (the
        altitude's descent for velD, the positions' north or east) from fix
        `a` to fix `b` [m/s]; NaN where the log has no such coordinate.
    follows : _Reach, optional
        The coordinate's reach with this velocity as its rate (below).
    stepped : bool
        Also the runs stepped off their neighbours within 11 g that the path
        does not follow (:func:`_stepped_runs`), for the altitude's velD.

    Returns
    -------
    list of _Spike
        The runs of at most :data:`GLITCH_RUN` fixes that the velocity
        leaves and comes back to faster than :data:`MAX_ACCELERATION` plus
        the fixes' stated accuracies (:func:`_runs_away`: 150 m/s between two
        fixes at 58 m/s 0.2 s either side is 460 m/s² both ways, over 4 times
        the bound; a real opening slows the body and does not come back), and
        whose coordinate does not follow them: each reading is further from
        the coordinate's rate across the run, from the fix before it to the
        one after, than a body at that speed at its fix could have made it
        (:data:`MAX_ACCELERATION` over half that time) with the reading's
        accuracy and the rate's own error, as far as the mean of the two
        neighbours is from it. A neighbour across a recording gap, within
        11 g of the run (a step into or out of it that only the fix on its
        other side tells, :meth:`_Reach.steps`), says nothing of the rate at
        the run: the run's own fix on that side stands in for it, and the
        other neighbour alone measures the rate's error (the rate over a
        12-s gap may be 650 m/s off a reading at its end, over the 0.2 s
        from it to the fix after it 11 m/s). A run the path follows, or
        without a coordinate to tell, is kept.

        With `follows`, the coordinate's reach with this velocity as its
        rate (:class:`_Reach`), also each run of fixes that every step to,
        through and from is off the logged velocity the same way
        (:meth:`_Reach.strays`) while each reading is off the mean of the
        two neighbours' the way that explains it, by more than
        :data:`ACCURACY_SIGMAS` times their stated accuracies: the
        coordinate follows the neighbours and none of the run's readings (a
        glitch of 100 m/s on 3 fixes of a 1-Hz log is within the 431 m/s
        that 11 g changes a velocity in the 4 s across it, but 50 to 100 m
        off the altitude on each of its 4 steps, where 11 g makes 27 m of
        a step of 1 s). The spike's `off` is the largest such step's [m].
    """
    reach = _Reach(t, (velocity,), s_acc, MAX_ACCELERATION)
    # a run of any glitch's length: the path's check below tells a glitch from a velocity the body had
    away = _runs_away(reach)
    out = []
    for first in np.flatnonzero(away & ~np.roll(away, 1)):
        last = int(first)
        while last + 1 < t.size and away[last + 1]:
            last += 1
        before, after = int(first) - 1, last + 1
        # a neighbour within a body's reach of the run is across a recording gap (Reach.steps), and says nothing
        # of the rate at the run: the run's own fix on that side, its position no glitch, stands in for it
        start = before if reach.apart(before, first) > 0.0 else int(first)
        end = after if reach.apart(last, after) > 0.0 else last
        outer = [k for k in (start, end) if k in (before, after)]
        if not outer:
            continue  # both neighbours across gaps: no rate at the run to hold the readings against
        moved = float(rate(start, end))
        error = abs(float(np.mean(velocity[outer])) - moved)
        bound = 0.5 * MAX_ACCELERATION * (t[end] - t[start]) + s_acc[first : last + 1] + error
        if math.isfinite(moved) and bool(np.all(np.abs(velocity[first : last + 1] - moved) > bound)):
            out.append(_Spike(int(first), last, before, after, moved, start, end))
        elif follows is not None and (start, end) == (before, after):
            off = _unfollowed(follows, before, after)
            if math.isfinite(off):
                out.append(_Spike(int(first), last, before, after, moved, start, end, off))
    if follows is not None and stepped:
        # the altitude's only: lat and lon swapped leave the positions off velN/velE everywhere, and runs of
        # their readings were dropped as unfollowed (the log's mismatch note says what is wrong)
        taken = np.zeros(t.size, dtype=bool)
        for spike in out:
            taken[spike.first : spike.last + 1] = True
        out += _stepped_runs(t, velocity, s_acc, rate, follows, taken | away)
    return out + (_strayed_runs(t, s_acc, rate, follows) if follows is not None else [])


def _stepped_runs(
    t: np.ndarray, velocity: np.ndarray, s_acc: np.ndarray, rate: Any, follows: _Reach, taken: np.ndarray
) -> list[_Spike]:
    """Runs of readings stepped off their neighbours within 11 g, that the path does not follow (:func:`_unfollowed`).

    A run of at most :data:`GLITCH_RUN` readings entered and left by steps
    of opposite signs, each beyond :data:`ACCURACY_SIGMAS` times the two
    readings' stated accuracies, every reading off the line between the two
    neighbours the same way by as much, none of them `taken` (found by the
    reach already), no recording gap inside: 20 m/s in 0.2 s is within what
    11 g changes a velocity, and only the path tells such a glitch (kept, 20
    readings 20 m/s fast at 5 Hz put J3's peak at 74.6 m/s for 56.8). So is
    a run at an end of the log (:func:`_end_stepped`), with its one
    neighbour's reading in the line's place. On a 1-Hz log the path's
    bound, 11 g within each second, still covers a run 30 m/s off
    (:func:`_unfollowed`): such runs are kept. No sum over the run is
    tighter while 11 g is all that is known: a velocity that changes by at
    most ``A`` can leave each reading and come back to the next, up by
    ``A·Δt/2`` at mid-step, and carry the altitude ``A·Δt²/4`` (27 m in 1 s)
    beyond the trapezoid on every step, each step's excursion its own (J3
    thinned to 1 Hz, 10 readings 30 m/s slow in free fall: 301.5 m off the
    altitude over the run, within its 307.6-m bound, 297 m of it 11 g's).
    """
    if t.size < 3:
        return []
    steps = np.diff(velocity)
    noise = ACCURACY_SIGMAS * (s_acc[1:] + s_acc[:-1])
    gap = gap_steps(t)
    big = np.flatnonzero(np.isfinite(steps) & (np.abs(steps) > noise) & ~gap)
    out = _end_stepped(velocity, s_acc, rate, follows, taken, big, gap)
    taken = taken.copy()
    for spike in out:
        taken[spike.first : spike.last + 1] = True
    last_end = -1
    for k in big:
        if k < last_end or taken[k + 1]:
            continue
        for m in big[(big > k) & (big <= k + GLITCH_RUN)]:
            if np.sign(steps[m]) != -np.sign(steps[k]):
                continue
            run = np.arange(k + 1, m + 1)
            if taken[run].any() or gap[k : m + 1].any():
                break
            share = (t[run] - t[k]) / (t[m + 1] - t[k])
            line = velocity[k] + share * (velocity[m + 1] - velocity[k])
            spread = ACCURACY_SIGMAS * (s_acc[run] + 0.5 * (s_acc[k] + s_acc[m + 1]))
            if not bool(np.all(np.sign(steps[k]) * (velocity[run] - line) > spread)):
                continue
            off = _unfollowed(follows, int(k), int(m + 1))
            if math.isfinite(off):
                out.append(
                    _Spike(int(k + 1), int(m), int(k), int(m + 1), float(rate(k, m + 1)), int(k), int(m + 1), off)
                )
                last_end = int(m + 1)
            break
    return out


def _end_stepped(
    velocity: np.ndarray,
    s_acc: np.ndarray,
    rate: Any,
    follows: _Reach,
    taken: np.ndarray,
    big: np.ndarray,
    gap: np.ndarray,
) -> list[_Spike]:
    """The runs of :func:`_stepped_runs` at the log's two ends: the last readings after a step, the first before one.

    A run of at most :data:`GLITCH_RUN` readings from a step (one of `big`,
    the steps beyond the two readings' accuracies) to the log's last fix, or
    from its first fix to such a step, none of them `taken`, no recording
    gap (`gap`, the steps that are) from the step on, each off the reading
    of the one neighbour across that step the way the step goes, by
    :data:`ACCURACY_SIGMAS` times the two readings' stated accuracies
    (`s_acc` [m/s]), that the path does not follow (:func:`_unfollowed` with
    that neighbour alone): no fix after the run (or before it) tells what
    the velocity came back to, but the altitude the readings carry tells
    they are no body's, as inside the log, and the neighbour's reading
    carries it there (the Loen log cut 4 to 10 s after its landing, its
    last 2 to 20 readings 30 m/s off at 5 Hz, had its landing found
    nowhere). Measured on the shared real logs and Skyderby's 21 scanner
    logs, at their rates and thinned to 1 Hz: over every run of up to
    :data:`GLITCH_RUN` fixes at either end, the altitude is off the
    readings' integral by at most 0.25 of the bound (J6's first 20 fixes).
    From each end the shortest run whose readings are off is taken. Each
    spike's missing neighbour is the run's own fix on that side
    (``before == first`` or ``after == last``).
    """
    size = velocity.size
    out = []
    steps = np.diff(velocity)
    tail = big[big >= size - 1 - GLITCH_RUN][::-1]
    for k in tail:
        run = np.arange(k + 1, size)
        if taken[k:].any() or gap[k:].any():
            break
        spread = ACCURACY_SIGMAS * (s_acc[run] + s_acc[k])
        if bool(np.all(np.sign(steps[k]) * (velocity[run] - velocity[k]) > spread)):
            off = _unfollowed(follows, int(k), size - 1, int(k))
            if math.isfinite(off):
                out.append(
                    _Spike(int(k + 1), size - 1, int(k), size - 1, float(rate(k, size - 1)), int(k), size - 1, off)
                )
            break
    for m in big[big < GLITCH_RUN]:
        run = np.arange(0, m + 1)
        if taken[: m + 2].any() or gap[: m + 1].any():
            break
        spread = ACCURACY_SIGMAS * (s_acc[run] + s_acc[m + 1])
        if bool(np.all(-np.sign(steps[m]) * (velocity[run] - velocity[m + 1]) > spread)):
            off = _unfollowed(follows, 0, int(m + 1), int(m + 1))
            if math.isfinite(off) and not (out and out[0].first <= m):
                out.append(_Spike(0, int(m), 0, int(m + 1), float(rate(0, m + 1)), 0, int(m + 1), off))
            break
    return out


def _unfollowed(follows: _Reach, before: int, after: int, side: int | None = None) -> float:
    """How far [m] the readings of a run between fixes `before` and `after` carry its coordinate off it, or NaN.

    The run's readings, integrated along it with its neighbours', carry the
    coordinate off where it went (:meth:`_Reach.strayed`), while the two
    neighbours' readings alone, as a velocity that changes at most
    :data:`MAX_ACCELERATION` across the run, carry it there within the same
    errors: the path follows the neighbours and none of the run's readings.
    Over the whole run, not step by step: a reading 30 m/s off on a 5-Hz
    log moves the altitude 3 to 6 m on each step, within the 6.7 m that
    three of a FlySight's stated vertical accuracies allow, but 12 m over
    a run of two (a run of 2 to 20 readings 30 to 60 m/s off in free fall
    was a peak vertical speed of 86 to 116 m/s for 57, and two 30 m/s slow
    4.6 s before the opening put the deploy there). NaN where the run's
    readings carry the coordinate where it went, or the neighbours' do
    not either (the body did something between them).

    With `side` (`before` or `after`), a run at an end of the log that
    holds the other of the two (:func:`_end_stepped`): `side`'s reading
    alone stands for the velocity, which from it changes at most
    :data:`MAX_ACCELERATION` over the run, so within ``A·T²/2`` of it over
    the run's ``T`` (both neighbours' bound is the trapezoid's, ``A·T²/4``).
    A 1-Hz log's 11 g within each second (27 m) covers a short run 30 m/s
    off there too, as inside it (30 m a step, less half of the first, against
    27 m and the errors): such runs are kept.
    """
    if not follows.strayed(before, after) > 0.0:
        return math.nan
    (logged,) = follows.rates if follows.rates is not None else (None,)
    (coordinate,) = follows.axes
    if logged is None or follows.rate_error is None:
        return math.nan
    span = follows.t[after] - follows.t[before]
    if side is None:
        beside = 0.5 * (logged[before] + logged[after]) * span
        speed = 0.5 * (follows.rate_error[before] + follows.rate_error[after])
        reach = 0.25 * MAX_ACCELERATION * span**2
    else:
        beside, speed, reach = logged[side] * span, follows.rate_error[side], 0.5 * MAX_ACCELERATION * span**2
    errors = follows.error[before] + follows.error[after] + speed * span
    bound = reach + ACCURACY_SIGMAS * errors
    if not abs(coordinate[after] - coordinate[before] - beside) <= bound:
        return math.nan
    return float(abs(follows.drift(before, after)[0]))


def _strayed_runs(t: np.ndarray, s_acc: np.ndarray, rate: Any, follows: _Reach) -> list[_Spike]:
    """The runs of readings of `follows`' rate that its coordinate does not follow: :func:`_velocity_spikes`' second kind.

    Each run's every step, from the fix before it to the one after, is off
    the logged velocity (:meth:`_Reach.strays`), all the same way, and each
    reading is off the mean of the two neighbours' the way that explains
    the steps, by more than :data:`ACCURACY_SIGMAS` times the reading's
    stated accuracy (`s_acc` [m/s]) and the neighbours' mean one: a step of
    the coordinate itself is off it on its two sides the opposite ways, a
    jump of the receiver's solution on one step. At most :data:`GLITCH_RUN`
    fixes; `rate` as :func:`_velocity_spikes` has it.
    """
    if follows.rates is None:
        return []
    (logged,) = follows.rates
    strays = follows.strays()
    if strays.size < 2:
        return []
    (drift,) = follows.drift(strays, strays + 1)
    out = []
    # chains of consecutive strays: a break in the numbering, or in the sign, ends one
    breaks = np.flatnonzero((np.diff(strays) != 1) | (np.diff(np.sign(drift)) != 0)) + 1
    for chain, way in zip(np.split(strays, breaks), np.split(np.sign(drift), breaks), strict=True):
        before, after = int(chain[0]), int(chain[-1]) + 1
        if chain.size < 2 or after - before - 1 > GLITCH_RUN:
            continue
        run = np.arange(before + 1, after)
        # a reading above its neighbours carries the coordinate further than it moved: a step off it downwards
        beside = 0.5 * (logged[before] + logged[after])
        spread = ACCURACY_SIGMAS * (s_acc[run] + 0.5 * (s_acc[before] + s_acc[after]))
        if not bool(np.all(-way[0] * (logged[run] - beside) > spread)):
            continue
        off = float(np.max(np.abs(follows.drift(chain, chain + 1)[0])))
        out.append(_Spike(int(run[0]), int(run[-1]), before, after, float(rate(before, after)), before, after, off))
    return out


def _logged_velocity(
    data: dict[str, Any], get: dict[str, np.ndarray], rows: np.ndarray
) -> tuple[tuple[np.ndarray, ...] | None, tuple[np.ndarray, ...] | None]:
    """The logged velocity of fixes `rows` along the positions and along the altitude [m/s], None where not logged.

    Along the positions velE and velN (east and north, as :func:`_east_north`
    orders them); along the altitude minus velD, or minus a Skyderby log's
    v_speed (km/h, positive down). `get` holds the log's columns.
    """
    horizontal = None
    if data.get("vel_north") is not None and data.get("vel_east") is not None:
        horizontal = (get["vel_east"][rows], get["vel_north"][rows])
    vertical = None
    if data.get("vel_down") is not None:
        vertical = (-get["vel_down"][rows],)
    elif data.get("v_speed") is not None:
        vertical = (-get["v_speed"][rows] / KMH,)
    return horizontal, vertical


def _stray_notes(
    t: np.ndarray,
    place: tuple[np.ndarray, np.ndarray],
    altitude: np.ndarray,
    accuracy: tuple[np.ndarray, np.ndarray],
    velocity: tuple[tuple[np.ndarray, ...] | None, tuple[np.ndarray, ...] | None, np.ndarray],
    t0: float,
) -> list[TrackNote]:
    """Notes of the kept fixes' steps off the logged velocity (:meth:`_Reach.strays`), kept: one per coordinate.

    Such a step that comes back is a glitch's, dropped, or two recordings',
    refused (:func:`_altitude_spikes`, :func:`_refuse_interleaved`); one that
    does not may be the receiver's solution jumping as it reacquires
    satellites, and the log after it as true as before: which side is right
    no fix tells, so both are kept, and said. `t` are the fixes' times [s]
    (`t0` the first valid fix's), `place` their east and north [m]
    (:func:`_east_north`), `accuracy` their horizontal and vertical errors
    [m], `velocity` as :func:`_refuse_interleaved` takes it.
    """
    horizontal, vertical, s_acc = velocity
    out = []
    for axes, error, rates, what, rate in (
        (place, accuracy[0], horizontal, "positions step", "horizontal velocity"),
        ((altitude,), accuracy[1], vertical, "altitude steps", "vertical speed"),
    ):
        if rates is None or t.size < 2:
            continue
        reach = _Reach(t, axes, error, rates=rates, rate_error=s_acc)
        strays = reach.strays()
        if not strays.size:
            continue
        drift = reach.drift(strays, strays + 1)
        off = np.sqrt(sum(axis**2 for axis in drift))
        worst = int(strays[np.argmax(off)])
        out.append(
            TrackNote(
                "step",
                f"the {what} {counted(strays.size, 'time')} off the logged {rate}, by more than "
                f"{ACCURACY_SIGMAS:g} times their stated accuracies, up to {float(off.max()):.0f} m at "
                f"t = {t[worst] - t0:.1f} s: kept (a receiver's solution may jump as it reacquires)",
                int(strays.size),
                float(t[strays[0]] - t0),
                float(t[strays[-1] + 1] - t0),
            )
        )
    return out


#: The resolution of a log's times [s]: FlySight writes milliseconds, so a 1.25-s spacing may read 1.251.
TIME_RESOLUTION = 0.001
#: The densest usual spacing of a GPS log's fixes [s] (their median): 100 Hz, four times the fastest rate of
#: the u-blox receivers of FlySight 2 (25 Hz) and of any GNSS logger a jumper carries. Denser, the times are
#: in another unit than they are read in (milliseconds read as seconds: every fix moving thousands of m/s).
MIN_SPACING = 0.01


def _check_spacing(t: np.ndarray, where: str, timed_in_seconds: bool) -> None:
    """Refuse fixes (their times in order [s]) more than 100 a second (:data:`MIN_SPACING`), naming the log."""
    spacing = float(np.median(np.diff(t)))
    if spacing < MIN_SPACING - 0.5 * TIME_RESOLUTION:  # 100 a second is read: its 0.01 s may be 0.00999...
        hint = ": are its times in seconds?" if timed_in_seconds else ""
        raise ParameterError(
            "log",
            f"{where}: its fixes are {spacing:.3g} s apart (their median), denser than any GPS logger records (at "
            f"most {1.0 / MIN_SPACING:g} a second){hint}",
        )


def _build(
    data: dict[str, Any],
    kind: str,
    source: str,
    rows: int,
    notes: list[TrackNote],
    dropped: _Dropped,
    min_satellites: int,
    max_h_acc: float,
    max_v_acc: float,
    max_s_acc: float,
    where: str,
) -> Track:
    """Filter the fixes, order them in time, find gaps and make local coordinates.

    `dropped` holds the rows the reading dropped; a fix whose altitude no body
    can have reached (:func:`_altitude_spikes`), or whose velocity no body
    reaches between its neighbours (:func:`_drop_velocity_spikes`), is added
    to it, and its notes follow `notes`. An accuracy (hAcc, vAcc, sAcc)
    stated as 0, which no receiver computes, is read as none stated (NaN,
    filled as one), with one note on how many fixes state it.
    """
    seconds, utc = data["seconds"], data["utc"]
    if data.get("leap_rows"):
        notes.append(
            TrackNote(
                "clock",
                f"{counted(data['leap_rows'], 'row')} in a leap second (23:59:60): counted in the elapsed time, "
                "its UTC written 23:59:59",
                int(data["leap_rows"]),
            )
        )
    n = seconds.size
    nan = np.full(n, np.nan)
    get = {k: (data[k] if data.get(k) is not None else nan) for k in _ALIASES if k != "time"}
    good = np.ones(n, dtype=bool)
    reasons = []
    checks = (
        ("fix", lambda v: np.isin(v, (3.0, 4.0)), "not a 3D fix"),
        ("satellites", lambda v: v >= min_satellites, f"fewer than {min_satellites} satellites"),
        ("h_acc", lambda v: v <= max_h_acc, f"hAcc over {max_h_acc:g} m"),
        ("v_acc", lambda v: v <= max_v_acc, f"vAcc over {max_v_acc:g} m"),
        ("s_acc", lambda v: v <= max_s_acc, f"sAcc over {max_s_acc:g} m/s"),
    )
    limits = {"satellites": min_satellites, "h_acc": max_h_acc, "v_acc": max_v_acc, "s_acc": max_s_acc}
    defaults = {key: QUALITY[("min_" if key == "satellites" else "max_") + key] for key in limits}
    unchecked = [reason for key, _, reason in checks[1:] if data.get(key) is None and limits[key] != defaults[key]]
    if unchecked:
        # a limit asked for that the log gives nothing to apply to: said, not dropped without a word
        notes.append(
            TrackNote("ignored", f"no fix is dropped for {' or '.join(unchecked)}: the log does not record it")
        )
    # the limits asked for (not the defaults) that alone drop every fix: the limit's fault, not the log's
    refusing = []
    for key, test, reason in checks:
        if data.get(key) is None:
            continue
        # an accuracy not stated (a blank cell) is no poor fix: it is filled with the largest a usable fix states
        stated = ~np.isnan(get[key])
        bad = ~test(get[key]) & stated
        if bad.any():
            reasons.append(f"{int(bad.sum())} {reason}")
        if key in limits and limits[key] != defaults[key] and stated.any() and bool(bad[stated].all()):
            refusing.append(("min_" if key == "satellites" else "max_") + key)
        good &= ~bad
    if data.get("lat") is not None and data.get("lon") is not None:
        # a receiver without a fix writes 0, 0 (Null Island, in the Gulf of Guinea): no position, a poor fix
        null = (get["lat"] == 0.0) & (get["lon"] == 0.0)
        if null.any():
            reasons.append(f"{int(null.sum())} at latitude and longitude 0, 0 (no position)")
        good &= ~null
    why = "; ".join(reasons) if reasons else "no rows"
    if refusing and good.any():
        # the fixes left state none of it: the jump would be read from the fixes the limit cannot judge
        raise ParameterError(
            refusing[0],
            f"drops every fix of {where} that states it ({why}); the {counted(int(good.sum()), 'fix', 'fixes')} "
            "left state none",
        )
    if not good.any():
        if refusing:
            raise ParameterError(refusing[0], f"drops every fix of {where} ({n} rows: {why})")
        raise ParameterError("log", f"{where} has no valid fix ({n} rows: {why})")
    idx = np.flatnonzero(good)
    # the clock set back is taken out first (or the log refused), so that the drop below, of a row at or
    # before the latest kept time, drops repeated and out-of-order fixes and never the rest of the log
    seconds = seconds.astype(float, copy=True)
    # no receiver states a zero error (an accuracy of 0 is one it did not compute): read as none stated, after the
    # limits above (which it passes), so that the fill below and the track's NaN say so, and the fit takes none
    zero = {name: get[key] == 0.0 for key, name in (("h_acc", "hAcc"), ("v_acc", "vAcc"), ("s_acc", "sAcc"))}
    stated_zero = [f"{name} 0 at {counted(int(at.sum()), 'fix', 'fixes')}" for name, at in zero.items() if at.any()]
    if stated_zero:
        for key, rows_at in zip(("h_acc", "v_acc", "s_acc"), zero.values(), strict=True):
            get[key] = np.where(rows_at, np.nan, get[key])
        notes.append(
            TrackNote(
                "ignored",
                f"{' and '.join(stated_zero)}: no receiver states a zero error (an accuracy of 0 is one it did "
                "not compute); taken as not stated",
                int(np.logical_or.reduce(list(zero.values())).sum()),
            )
        )
    # each fix's stated accuracies [m], a usable fix's largest where it states none
    h_error = np.where(np.isfinite(get["h_acc"]), get["h_acc"], max_h_acc)
    v_error = np.where(np.isfinite(get["v_acc"]), get["v_acc"], max_v_acc)
    s_error = np.where(np.isfinite(get["s_acc"]), get["s_acc"], max_s_acc)
    again = _written_again(seconds[idx], np.column_stack([get[k][idx] for k in _MEASURED]))
    reset, resets, ahead = _clock_resets(
        seconds[idx] - seconds[idx[0]],
        get["altitude"][idx],
        v_error[idx],
        again,
        [data["numbers"][i] for i in idx],
        where,
    )
    seconds[idx] = reset + seconds[idx[0]]
    # Times must increase: rows dated ahead of their neighbours are dropped, then a row at or before the latest time
    order_bad = np.zeros(n, dtype=bool)
    order_bad[idx[ahead]] = True
    rest = idx[~ahead]
    latest = np.maximum.accumulate(seconds[rest])
    late = np.zeros(rest.size, dtype=bool)
    late[1:] = seconds[rest[1:]] <= latest[:-1]
    order_bad[rest[late]] = True
    same = np.zeros(rest.size, dtype=bool)
    same[1:] = seconds[rest[1:]] == latest[:-1]
    duplicates = int((late & same).sum())
    places = {k: get[k][rest] for k in _PLACE}
    _refuse_same_clock(seconds[rest], late & same, places, (h_error[rest], v_error[rest]), where)
    backwards = int((late & ~same).sum())
    forwards = int(ahead.sum())
    # each note names its first line, as every other note of dropped rows does
    first_repeat = data["numbers"][rest[np.flatnonzero(late & same)[0]]] if duplicates else None
    unordered = np.sort(np.concatenate((rest[late & ~same], idx[ahead])))
    first_unordered = data["numbers"][unordered[0]] if unordered.size else None
    keep = good & ~order_bad
    kept = np.flatnonzero(keep)
    # before any fix is dropped as away from its neighbours: each of two recordings' fixes is away from the other's
    # one local frame for the reading's checks of positions: its scale is the first such fix's
    east_of, north_of = _east_north(get["lat"][kept], get["lon"][kept])
    lines = [data["numbers"][i] for i in kept]
    accuracy = (h_error[kept], v_error[kept])
    velocity = _logged_velocity(data, get, kept)
    _refuse_interleaved(
        seconds[kept], east_of, north_of, get["altitude"][kept], accuracy, where, lines, (*velocity, s_error[kept])
    )
    spikes = kept[_altitude_spikes(seconds[kept], get["altitude"][kept], v_error[kept], velocity[1], s_error[kept])]
    outside = np.setdiff1d(kept, spikes)
    h = get["altitude"]
    height = _Reach(seconds, (h,), v_error)
    for i in spikes:
        near = _neighbours(outside, i)  # the fixes on either side of the run the fix is in
        side = "above" if h[i] > h[near[0][0]] else "below"
        said = [
            f"{abs(h[i] - h[k]):.0f} m {side} the fix {abs(seconds[i] - seconds[k]):.1f} s {way}" for k, way in near
        ]
        way = _one_side(height, i, near)
        across = None if way is None else (way, f"{height.distance(near[0][0], near[1][0]):.0f} m")
        strayed = _strayed_away(height, i, near, across, "vertical speed")
        _note_away(dropped, data, kind, i, f"altitude {h[i]:g} m is", said, across, strayed)
    keep[spikes] = False
    still = keep[kept]
    kept = np.flatnonzero(keep)
    east, north = east_of[still], north_of[still]
    horizontal = _logged_velocity(data, get, kept)[0]
    far = _position_spikes(seconds[kept], east, north, h_error[kept], horizontal, s_error[kept])
    reach = _Reach(seconds[kept], (east, north), h_error[kept])
    around = np.flatnonzero(~far)  # a spike is away from the fixes on both sides of its run, or on one at an end
    for j in np.flatnonzero(far).tolist():
        row = int(kept[j])
        near = _neighbours(around, j)
        said = [
            f"{reach.distance(j, k) / 1000.0:.3g} km from the fix {abs(seconds[row] - seconds[kept[k]]):.1f} s {way}"
            for k, way in near
        ]
        way = _one_side(reach, j, near)
        across = None if way is None else (way, f"{reach.distance(near[0][0], near[1][0]) / 1000.0:.3g} km")
        strayed = _strayed_away(reach, j, near, across, "horizontal velocity")
        _note_away(dropped, data, kind, row, "position", said, across, strayed)
        keep[row] = False
    keep[_drop_velocity_spikes(data, get, seconds, keep, kind, dropped, (h_error, v_error, s_error))] = False
    notes += _dropped_notes(dropped) + resets
    t0 = seconds[np.flatnonzero(keep)[0]]
    t_all = seconds - t0
    poor = int((~good).sum())
    if poor:
        bad_t = t_all[~good]
        notes.append(
            TrackNote(
                "poor_fix",
                f"{poor} of {n} rows dropped as poor fixes ({'; '.join(reasons)})",
                poor,
                float(bad_t.min()),
                float(bad_t.max()),
            )
        )
    if duplicates:
        notes.append(
            TrackNote(
                "duplicate",
                f"{counted(duplicates, 'row repeats', 'rows repeat')} the time of the row before: dropped "
                f"(first: line {first_repeat})",
                duplicates,
            )
        )
    if backwards or forwards:
        went = [f"{counted(backwards, 'row goes', 'rows go')} back in time"] if backwards else []
        if forwards:
            went.append(f"{counted(forwards, 'row goes', 'rows go')} ahead in time of the rows on either side")
        notes.append(
            TrackNote(
                "out_of_order", f"{' and '.join(went)}: dropped (first: line {first_unordered})", backwards + forwards
            )
        )
    if int(keep.sum()) < MIN_READABLE:
        # a jump cannot be found in fewer fixes: refused here, with what became of the other rows, as a log
        # with too few readable rows is
        lost = [note.message for note in notes if note.rows and note.kind != "ignored"]
        raise _too_few(where, int(keep.sum()), rows, "data rows are valid fixes", lost)
    _check_spacing(t_all[keep], where, timed_in_seconds=utc is None)
    rows_kept = np.flatnonzero(keep)
    place = _east_north(get["lat"][rows_kept], get["lon"][rows_kept])
    velocity = _logged_velocity(data, get, rows_kept)
    moving = None if velocity[0] is None else (*place, h_error[rows_kept], *velocity[0])
    t, clock = _clock_jumps(t_all[keep], get["altitude"][keep], v_error[keep], moving)
    notes += _stray_notes(
        t + t0,  # a clock jump taken out first: the altitude's descent across it is no step off the logged speed
        place,
        get["altitude"][rows_kept],
        (h_error[rows_kept], v_error[rows_kept]),
        (*velocity, s_error[rows_kept]),
        t0,
    )
    notes += clock
    if utc is not None:
        # the clock's steps, back (_clock_resets) and forward (_clock_jumps), are taken out of the UTC times as
        # out of `t`: the fixes after a step keep their time of day relative to those before it
        utc = utc[keep] + np.round((t + t0 - data["seconds"][keep]) * 1000.0).astype("timedelta64[ms]")
    if t.size > 2:
        steps = np.diff(t)
        for i in np.flatnonzero(gap_steps(t)):
            notes.append(
                TrackNote(
                    "gap",
                    f"no valid fix for {steps[i]:.1f} s, from t = {t[i]:.1f} s to {t[i + 1]:.1f} s",
                    0,
                    float(t[i]),
                    float(t[i + 1]),
                )
            )
    arrays = {k: get[k][keep] for k in get}
    derived: set[str] = set()
    ground_speed = None
    if data.get("vel_down") is None and data.get("v_speed") is not None:
        # Skyderby: speeds in km/h, the vertical one positive down, the horizontal one without its direction
        arrays["vel_down"] = arrays["v_speed"] / KMH
        if data.get("h_speed") is not None:
            ground_speed = arrays["h_speed"] / KMH
    elif data.get("vel_down") is None:
        arrays["vel_down"] = -_derivative(t, arrays["altitude"])
        derived.add("vel_down")
        notes.append(TrackNote("derived", "no velD logged: vertical speed differentiated from the altitude"))
    if data.get("vel_down") is not None or data.get("v_speed") is not None:
        # a logged vertical speed: held against the altitude's own rate (a derived one is that rate)
        logged = data.get("vel_north") is not None and data.get("vel_east") is not None
        note = _altitude_mismatch(
            t,
            arrays["altitude"],
            arrays["vel_down"],
            kmh=data.get("vel_down") is None,
            units=data.get("written_units"),
            where=where,
            horizontal=(arrays["vel_north"], arrays["vel_east"]) if logged else None,
        )
        if note is not None:
            notes.append(note)
    lat, lon = arrays["lat"], arrays["lon"]
    positions = None  # east and north computed when first asked for (Track.east)
    reference = None
    if np.all(np.isfinite(lat)) and np.all(np.isfinite(lon)):
        reference = (float(lat[0]), float(lon[0]))
        if data.get("vel_north") is None or data.get("vel_east") is None:
            east, north = positions = local_east_north(lat, lon, reference)
            arrays["vel_north"], arrays["vel_east"] = _derivative(t, north), _derivative(t, east)
            derived.update(("vel_north", "vel_east"))
            notes.append(TrackNote("derived", "no velN/velE logged: horizontal velocity differentiated from positions"))
        else:
            note = _velocity_mismatch(
                t, lat, lon, arrays["vel_north"], arrays["vel_east"], units=data.get("written_units"), where=where
            )
            if note is not None:
                notes.append(note)
    return Track(
        t=t,
        utc=utc if utc is not None else np.full(t.size, np.datetime64("NaT"), dtype="datetime64[ms]"),
        latitude=lat,
        longitude=lon,
        altitude=arrays["altitude"],
        vel_north=arrays["vel_north"],
        vel_east=arrays["vel_east"],
        vel_down=arrays["vel_down"],
        h_acc=arrays["h_acc"],
        v_acc=arrays["v_acc"],
        s_acc=arrays["s_acc"],
        satellites=arrays["satellites"],
        reference=reference,
        format=kind,
        source=source,
        rows=rows,
        notes=tuple(notes),
        ground_speed=ground_speed,
        positions=positions,
        derived=frozenset(derived),
    )


#: How many of a fix's stated accuracies (each one standard deviation) bound its noise [-], where fixes off the
#: line between their neighbours say two recordings interleaved (:meth:`_Reach.bends`): white noise as stated
#: (the synthetic logs, tests/synthetic_tracks.py, 41 seeds: 123,410 fixes of both checks) is off it at none.
ACCURACY_SIGMAS = 3.0
#: The share of a log's fixes that, each away from the line between its neighbours where they agree, make it
#: two recordings interleaved (:func:`_refuse_interleaved`) [-]: none in the shared real logs is away; a receiver's
#: glitch is a fix or two. So is the share of its rows each behind the row before it, itself ahead of its own
#: (:func:`_clock_resets`): none in the shared real logs steps back; a fix out of order, a stretch written again or a
#: clock set back is one step.
INTERLEAVED = 0.01


def _neighbours(outside: np.ndarray, i: int) -> list[tuple[int, str]]:
    """The fixes of `outside` (increasing) either side of fix `i`, each with ``"before"`` or ``"after"`` (one at an end)."""
    j = int(np.searchsorted(outside, i))
    return [(int(outside[m]), way) for m, way in ((j - 1, "before"), (j, "after")) if 0 <= m < outside.size]


def _one_side(reach: _Reach, j: int, near: list[tuple[int, str]]) -> str | None:
    """The side, ``"before"`` or ``"after"``, of the one of fix `j`'s neighbours `near` that no body reaches it from.

    None unless just one of two is beyond a body's reach of `j`
    (:meth:`_Reach.apart`): `j` is within reach of the other, across a
    recording gap, and only the one on its other side tells it
    (:meth:`_Reach.steps`).
    """
    beyond = [way for k, way in near if reach.apart(j, k) > 0.0]
    return beyond[0] if len(near) == 2 and len(beyond) == 1 else None


def _strayed_away(
    reach: _Reach, j: int, near: list[tuple[int, str]], across: tuple[str, str] | None, rate: str
) -> str | None:
    """How a glitch's fix `j` is away from its neighbours `near` when no faster than a body: off the logged `rate`.

    None when it is further from each than a body gets (:meth:`_Reach.apart`),
    or from the one of `across` (:func:`_one_side`): the run it is in was
    found by steps off the logged velocity (:meth:`_Reach.strays`).
    """
    if across is not None or all(reach.apart(j, k) > 0.0 for k, _ in near):
        return None
    return (
        f"off the logged {rate} into and out of its run by more than {ACCURACY_SIGMAS:g} times the stated "
        "accuracies, and back"
    )


def _note_away(
    dropped: _Dropped,
    data: dict[str, Any],
    kind: str,
    row: int,
    what: str,
    said: list[str],
    across: tuple[str, str] | None = None,
    strayed: str | None = None,
) -> None:
    """Add the row `row` to `dropped` as a fix no body reaches: `what` it holds, `said`, how far from each neighbour.

    Faster than :data:`MAX_SPEED` from each neighbour; with `across`, from
    the one on its side (:func:`_one_side`) only, which is as far from the
    other as its second item says; with `strayed`, as it says
    (:func:`_strayed_away`).
    """
    line = data["numbers"][row]
    if strayed is not None:
        away = strayed
    elif across is None:
        away = f"faster than {MAX_SPEED:g} m/s {'both ways' if len(said) == 2 else 'from it'}"
    else:
        way, apart = across
        other = "before" if way == "after" else "after"
        away = f"faster than {MAX_SPEED:g} m/s from the one {way}, which is {apart} from the one {other}"
    where = "point" if kind == "gpx" else "line"
    reason = (
        "as a glitch off the logged velocity and back" if strayed is not None else "with a value no logger can record"
    )
    dropped.add(reason, line, f"{where} {line}: {what} {' and '.join(said)}: {away}")


def _east_north(lat: np.ndarray, lon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """East and north [m] of fixes from the first with a position, NaN without one: a glitch's scale, not a map's.

    Each step from one fix to the next in the metres of a degree at its
    middle (:func:`paratrooper.io.geo.metres_per_degree`, without pyproj,
    which reading a log does not load), the longitude's difference across
    the 180° meridian the short way, summed from the first fix: a step is
    then in the fixes' own east and north, as their logged velocity is,
    anywhere on Earth. With the metres of a degree at the first fix, a step
    near a pole (where a degree of longitude is metres at one fix and
    kilometres at another) was 29694 m of a 12-m move.
    """
    from paratrooper.io.geo import metres_per_degree

    usable = np.flatnonzero(np.isfinite(lat) & np.isfinite(lon))
    east, north = np.full(lat.size, math.nan), np.full(lat.size, math.nan)
    if usable.size:
        la, lo = lat[usable], lon[usable]
        per_north, per_east = metres_per_degree(0.5 * (la[1:] + la[:-1]))
        north[usable] = np.concatenate(([0.0], np.cumsum(np.diff(la) * per_north)))
        east[usable] = np.concatenate(([0.0], np.cumsum(((np.diff(lo) + 180.0) % 360.0 - 180.0) * per_east)))
    return east, north


@dataclass(frozen=True)
class _Reach:
    """Fixes' times `t` [s], coordinates `axes` and `error`, to hold against how far a body gets at `rate` [per s].

    `axes` are the fixes' east and north [m] (:func:`_east_north`), or their
    altitude [m], with `rate` :data:`MAX_SPEED` [m/s], or with `rate`
    :data:`MAX_ACCELERATION` [m/s²] for how far a path bends
    (:meth:`bends`); or one component of their velocity [m/s], with `rate`
    :data:`MAX_ACCELERATION`.
    `error` is each fix's, in the unit of `axes`. With `rates`, the logged
    velocity along each axis (velE and velN for east and north, minus velD
    for the altitude) [m/s], and `rate_error` each fix's stated speed
    accuracy (sAcc) [m/s], a step is also held against the logged velocity
    (:meth:`strayed`): one GNSS solution gives both.
    """

    t: np.ndarray
    axes: tuple[np.ndarray, ...]
    error: np.ndarray
    rate: float = MAX_SPEED
    rates: tuple[np.ndarray, ...] | None = None
    rate_error: np.ndarray | None = None

    def distance(self, a: Any, b: Any) -> Any:
        """How far apart fixes `a` and `b` (indices or arrays) are, over all the axes [their unit]."""
        out = np.abs(self.axes[0][b] - self.axes[0][a])
        for axis in self.axes[1:]:
            out = np.hypot(out, axis[b] - axis[a])
        return out

    def apart(self, a: Any, b: Any) -> Any:
        """How much further fixes `a` and `b` (indices or arrays) are apart than a body gets between them.

        `rate` times the time between them plus their two errors; NaN
        where one has no coordinate (neither track).
        """
        return self.distance(a, b) - (self.rate * np.abs(self.t[b] - self.t[a]) + self.error[a] + self.error[b])

    def off(self, a: Any, j: Any, b: Any) -> Any:
        """How much further fix `j` is from fix `a` than fix `b` is, beyond what a body gets between `j` and `b`.

        Positive: `j` and `b` cannot both be right, and it is `j` that is
        away from `a` (across a recording gap `j` may be within a body's
        reach of `a`, a glitch 5 km off after a 12-s gap at 460 m/s, while
        `b`, a step after it, is not within reach of `j`).
        """
        return (
            self.distance(a, j)
            - self.distance(a, b)
            - (self.rate * np.abs(self.t[b] - self.t[j]) + self.error[j] + self.error[b])
        )

    def beside(self, a: Any, j: Any, b: Any) -> Any:
        """How far fix `j` is from the straight segment between fixes `a` and `b`, over all the axes [their unit].

        The segment as a set of places, whatever their times: on one axis,
        0 between the two, else the distance to the nearer; NaN where one
        has no coordinate.
        """
        ends = [axis[b] - axis[a] for axis in self.axes]
        offsets = [axis[j] - axis[a] for axis in self.axes]
        length = sum(end * end for end in ends)
        along = sum(end * offset for end, offset in zip(ends, offsets, strict=True))
        # a segment of no length is its one end
        share = np.clip(np.divide(along, length, out=np.zeros_like(along), where=length > 0.0), 0.0, 1.0)
        return np.sqrt(sum((offset - share * end) ** 2 for end, offset in zip(ends, offsets, strict=True)))

    def bends(self, a: Any, j: Any, b: Any) -> Any:
        """How far a body's path between fixes `a` and `b` can be off the straight line between them at fix `j`.

        With `rate` the most a body accelerates [m/s²]
        (:data:`MAX_ACCELERATION`): a path whose second derivative is at most
        `rate` is within ``rate·(t_j − t_a)·(t_b − t_j)/2`` of the line
        through its ends at `j`'s time (the error bound of linear
        interpolation), 0.54 m between fixes 0.1 s either side at 11 g; on
        top, :data:`ACCURACY_SIGMAS` times `j`'s error and the line's, the
        errors of `a` and `b` weighted as the line weighs them. `a` < `j` < `b`.
        """
        share = (self.t[j] - self.t[a]) / (self.t[b] - self.t[a])
        bends = 0.5 * self.rate * (self.t[j] - self.t[a]) * (self.t[b] - self.t[j])
        # a stated accuracy is one standard deviation: at one, white noise of it was off the line at 1-2 % of the
        # fixes of the synthetic logs (their noise as stated), and they were refused as two recordings
        errors = self.error[j] + (1.0 - share) * self.error[a] + share * self.error[b]
        return bends + ACCURACY_SIGMAS * errors

    def far(self) -> np.ndarray:
        """The neighbours further apart than a body gets (:meth:`apart`): the fix before each (increasing)."""
        fixes = np.arange(self.t.size - 1)
        return np.flatnonzero(self.apart(fixes, fixes + 1) > 0.0)

    @cached_property
    def _far(self) -> np.ndarray:
        """:meth:`far`, once."""
        return self.far()

    @cached_property
    def _carried(self) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        """From the first fix to each: how far the logged velocity carries each axis, and that distance's bound.

        The trapezoid of the two fixes' velocities over each step, summed
        [m]; zero without `rates` (the step is then the coordinate's own).
        The bound [m], summed over the steps: a velocity that changes at
        most :data:`MAX_ACCELERATION` is within ``A·Δt²/4`` of the trapezoid
        over ``Δt`` (the trapezoid rule's error for a Lipschitz integrand,
        0.11 m over 0.2 s, 27 m over 1 s), plus :data:`ACCURACY_SIGMAS`
        times the two fixes' mean stated speed accuracy over ``Δt``. Third,
        how many steps from the first fix to each have no velocity: such a
        step carries nothing, and no bound spans it.
        """
        steps = np.diff(self.t)
        if self.rates is None or self.rate_error is None:
            return [np.zeros(self.t.size) for _ in self.axes], np.zeros(self.t.size), np.arange(self.t.size)
        carried = [0.5 * (v[1:] + v[:-1]) * steps for v in self.rates]
        speed = 0.5 * (self.rate_error[1:] + self.rate_error[:-1])
        bound = 0.25 * MAX_ACCELERATION * steps**2 + ACCURACY_SIGMAS * speed * steps
        unknown = ~np.isfinite(bound)
        for step in carried:
            unknown |= ~np.isfinite(step)
        # kept out of the sums, which would carry a NaN to every later fix
        moved = [np.concatenate([[0.0], np.cumsum(np.where(unknown, 0.0, step))]) for step in carried]
        total = np.concatenate([[0.0], np.cumsum(np.where(unknown, 0.0, bound))])
        return moved, total, np.concatenate([[0], np.cumsum(unknown)])

    def drift(self, a: Any, b: Any) -> list[Any]:
        """How far each axis moved from fix `a` to fix `b` beyond what the logged velocity carries it [its unit].

        The step itself without `rates`; NaN where a coordinate or a
        velocity is NaN.
        """
        moved, _, _ = self._carried
        return [axis[b] - axis[a] - (carried[b] - carried[a]) for axis, carried in zip(self.axes, moved, strict=True)]

    def strayed(self, a: Any, b: Any) -> Any:
        """How much further fix `b` is from fix `a` than the logged velocity carries a body between them.

        The distance over all the axes between where fix `b` is and where
        the logged velocity from fix `a` puts it (:meth:`drift`), less its
        bound (:attr:`_carried`) and :data:`ACCURACY_SIGMAS` times the two
        fixes' errors; NaN without `rates`, or where one is NaN. `a` < `b`:
        over one step, a step the body did not make (two recordings
        interleaved in blocks 30 m apart are 150 m/s apart over 0.2 s,
        within :data:`MAX_SPEED`, where the logged velocity says the body
        moved a few metres); over a run, whether the fixes either side of it
        agree with the velocity logged along it.
        """
        drift = self.drift(a, b)
        off = np.abs(drift[0])
        for axis in drift[1:]:
            off = np.hypot(off, axis)
        _, bound, unknown = self._carried
        out = off - (bound[b] - bound[a] + ACCURACY_SIGMAS * (self.error[a] + self.error[b]))
        return np.where(unknown[b] > unknown[a], np.nan, out)

    def strays(self) -> np.ndarray:
        """The steps between neighbours off the logged velocity (:meth:`strayed`): the fix before each (increasing).

        None without `rates`. A step the body did not make, however near
        :data:`MAX_SPEED`. Measured on the fixes read from the real logs:
        no step of the nine shared FlySight logs and their excerpts is off
        by more than 0.12 of the bound in altitude (0.10 horizontally) at
        their 5 Hz, 0.29 (0.24) thinned to 1 Hz; of Skyderby's 21 scanner
        logs, which mostly state no accuracies (so 50 m and 5 m/s), 0.45 at
        their rates (0.93 over a 2-s step of one, its canopy swoop) and 0.64
        thinned. Blocks 30 m higher are off by 30 m, about 5 times the
        bound on the Loen log (its vAcc about 0.9 m).
        """
        fixes = np.arange(self.t.size - 1)
        return np.flatnonzero(self.strayed(fixes, fixes + 1) > 0.0)

    def agree(self, k: int, m: int) -> bool:
        """Whether the fixes `k` and `m` (`k` < `m`) either side of a run agree, as the run's two steps need.

        Within a body's reach of each other (:meth:`apart`); and, when the
        step after `k` or before `m` is only off the logged velocity
        (:meth:`strays`, not beyond a body's reach: :meth:`far`), within the
        logged velocity's reach along the run too (:meth:`strayed`): two
        steps that do not come back (a receiver's jumps as it reacquires)
        bound no run.
        """
        if self.apart(k, m) > 0.0:
            return False
        if np.isin([k, m - 1], self._far).all() or self.rates is None:
            return True
        return not self.strayed(k, m) > 0.0

    def leaves(self, a: Any, j: Any, b: Any) -> Any:
        """Whether the step from fix `a` to fix `j` is one no body makes, fix `b` on `j`'s other side.

        `j` is further from `a` than a body gets (:meth:`apart`), or from
        `a` further than `b` is by more than a body gets from `j` to `b`
        (:meth:`off`): across a gap before `j`, the step out of a glitch
        after it tells.
        """
        return (self.apart(a, j) > 0.0) | (self.off(a, j, b) > 0.0)

    def steps(self) -> np.ndarray:
        """The steps between neighbours that no body makes: the fix before each (increasing).

        Each is further than a body gets (:meth:`apart`), or, within that
        across a recording gap, a step into a run of fixes before the next
        such step or out of one after the last, that the run's fix on the
        step's far side is further from the fix across the step than the
        fix on the run's other side is, by more than a body gets between
        those two (:meth:`off`: a glitch 5 km off after a 12-s gap, or
        raised 3000 m, is within 500 m/s of the fix before the gap). NaN
        coordinates make no step.
        """
        fixes = np.arange(self.t.size - 1)
        far = self.far()
        if not far.size:
            return self.strays()
        into = fixes[fixes < far[-1]]
        out_of = fixes[fixes > far[0]]
        next_far = far[np.searchsorted(far, into + 1)]
        last_far = far[np.searchsorted(far, out_of) - 1]
        # the run's fix beside the fix on its other side tells too, where the step's far fix is nearer that run fix
        # than the fix across the step: a velocity glitch 40 m/s off on 2 fixes is within 11 g of the fix on the
        # run's other side over the run's 0.4 s, not over the 0.2 s from its last fix
        into_off = (self.off(into, into + 1, next_far + 1) > 0.0) | (
            (self.off(into, next_far, next_far + 1) > 0.0)
            & (self.distance(into + 1, next_far) < self.distance(into, into + 1))
        )
        out_off = (self.off(out_of + 1, out_of, last_far) > 0.0) | (
            (self.off(out_of + 1, last_far + 1, last_far) > 0.0)
            & (self.distance(out_of, last_far + 1) < self.distance(out_of, out_of + 1))
        )
        gaps = np.concatenate([into[into_off], out_of[out_off]])
        return np.union1d(np.union1d(far, gaps), self.strays())


def _away(t: np.ndarray, east: np.ndarray, north: np.ndarray, error: np.ndarray) -> np.ndarray:
    """Which fixes are further from both their neighbours, which agree, than a body flies.

    Each step to the fix, from its neighbour before and from its neighbour
    after, is one no body makes (:meth:`_Reach.leaves`: further than
    :data:`MAX_SPEED` times the time between them plus the two fixes'
    `error` [m], or, across a recording gap, further from the fix across it
    than the other neighbour is by more than that), and the fixes on either
    side agree within a body's reach. The first and last fixes have one
    side, and NaN positions are never away (runs of several:
    :func:`_position_spikes`).
    """
    reach = _Reach(t, (east, north), error)
    away = np.zeros(t.size, dtype=bool)
    fix = np.arange(1, t.size - 1)
    if fix.size:
        before, after = fix - 1, fix + 1
        away[fix] = (
            reach.leaves(before, fix, after) & reach.leaves(after, fix, before) & (reach.apart(before, after) <= 0.0)
        )
    return away


def _refuse_interleaved(
    t: np.ndarray,
    east: np.ndarray,
    north: np.ndarray,
    altitude: np.ndarray,
    accuracy: tuple[np.ndarray, np.ndarray],
    where: str,
    lines: list[Any],
    velocity: tuple[tuple[np.ndarray, ...] | None, tuple[np.ndarray, ...] | None, np.ndarray] | None = None,
) -> None:
    """Refuse a log whose fixes jump back and forth between two places or levels: two recordings in one file.

    Parameters
    ----------
    t : ndarray
        Times of the fixes, increasing [s].
    east, north : ndarray
        Their positions [m] (:func:`_east_north`).
    altitude : ndarray
        Their altitudes [m].
    accuracy : (ndarray, ndarray)
        Their horizontal and vertical accuracies [m], a usable fix's largest
        where they state none.
    where : str
        The file, quoted.
    lines : list
        The fixes' line (or GPX point) numbers in the file.
    velocity : tuple, optional
        The logged velocity along the positions (velE, velN) and along the
        altitude (minus velD) [m/s], each None where the log has none, and
        the fixes' stated speed accuracies [m/s], to hold the steps against
        (:meth:`_Reach.strays`).

    Raises
    ------
    ParameterError
        ``"log"``, when the fixes jump back and forth as no glitches of a
        receiver do, which is two logs' rows merged by time and no column of
        either explains (left to the later checks, each recording's fixes
        would be dropped as glitches off the other's, or velN/velE found to
        disagree with the positions):

        - more of the positions, or of the altitudes, than :func:`_too_many`
          allows (a log's worth, and :data:`INTERLEAVED` of it) are away:
          further from the segment between their two neighbours, which agree,
          than :data:`MAX_ACCELERATION` bends a path off the line between
          them in that time, plus their horizontal (vertical) accuracies
          (:func:`_bent_away`: a copy of a log 30 m east or higher and 0.1 s
          later is 300 m/s from it, within :data:`MAX_SPEED`, but 30 m off
          the line where 11 g bends a path 0.54 m; no fix of the shared or
          Skyderby logs is off it by more than 0.14 of that bound, nor by
          more than 0.2 of it in those logs thinned to 1 Hz);
        - the positions or the altitude leave and come back to a run of
          fixes longer than a glitch (:data:`GLITCH_RUN`), or to more runs
          than :func:`_too_many` allows, each no longer than the stretches of
          the log either side of it (:func:`_refuse_runs`: two logs
          interleaved in blocks of time), in steps beyond a body's reach or
          off the logged velocity (:meth:`_Reach.strays`: blocks 30 m higher
          or 50 m north, 150 to 250 m/s over 0.2 s, where velD, velN and
          velE say the body moved a few metres).

        A receiver's glitch is a fix or a few (:func:`_position_spikes` and
        :func:`_altitude_spikes` drop it).
    """
    kinds = (
        ((east, north), accuracy[0], _PLACES, (1000.0, "km"), "from the fixes on both sides of them", _sides_agree),
        ((altitude,), accuracy[1], _LEVELS, (1.0, "m"), "above or below both fixes beside them", _out_and_back),
    )
    for axes, error, what, (scale, name), off, _ in kinds:
        bent = _Reach(t, axes, error, MAX_ACCELERATION)
        away = np.flatnonzero(_bent_away(bent))
        if _too_many(away.size, t.size):
            apart = float(np.median(bent.beside(away - 1, away, away + 1)))
            raise _interleaved(
                where,
                what,
                f"{away.size} of {t.size} fixes are {_length(apart, (scale, name))} (median) {off}, further than "
                f"{MAX_ACCELERATION / STANDARD_GRAVITY:g} g bends a path off the line between those in that time",
            )
    horizontal, vertical, s_acc = velocity if velocity is not None else (None, None, None)
    reaches = [
        (_Reach(t, axes, error, rates=rates, rate_error=s_acc), what, unit, back)
        for (axes, error, what, unit, _, back), rates in zip(kinds, (horizontal, vertical), strict=True)
    ]
    for reach, what, unit, back in reaches:
        _refuse_runs(reach, back(reach), what, unit, where)
    for reach, what, unit, _ in reaches:
        _refuse_ends(reach, what, unit, where, lines)


def _refuse_ends(reach: _Reach, what: str, unit: tuple[float, str], where: str, lines: list[Any]) -> None:
    """Refuse a log whose end, beyond a step no body makes, is longer than a glitch: two recordings.

    A run at an end of the log beyond such a step (:meth:`_Reach.far`),
    beside a far longer stretch (:func:`_end_runs`), that holds more than
    :data:`GLITCH_RUN` fixes, is no receiver's glitch (:func:`_ends_away`
    drops the shorter), nor any body's path; the refusal names the line of
    the fix after the step, `lines` the fixes' line numbers, and how far it
    is from the fix before it in `unit` (:func:`_refuse_runs`).
    """
    for first, end, before in _end_runs(reach.far(), reach.t.size):
        if end - first <= GLITCH_RUN:
            continue
        side = "first" if first == 0 else "last"
        raise _interleaved(
            where,
            what,
            f"the {side} {end - first} fixes of {reach.t.size} (a receiver's glitch is at most {GLITCH_RUN}) are cut "
            f"off by a step of {_length(float(reach.distance(before, before + 1)), unit)} from line "
            f"{lines[before]} to line {lines[before + 1]}, faster than {MAX_SPEED:g} m/s",
        )


#: What two recordings' positions, altitudes and times interleaved do (:func:`_refuse_interleaved`, :func:`_clock_resets`).
_PLACES = "positions jump back and forth between two places"
_LEVELS = "altitude jumps back and forth between two levels"
_TIMES = "times jump back and forth between two clocks"


def _length(metres: float, unit: tuple[float, str]) -> str:
    """`metres` in `unit` (metres in one, its name) as a refusal prints it: ``2500 m``, ``3.34 km``.

    Metres whole, kilometres to three figures; never in exponent notation
    (``2.5e+03 m``).
    """
    scale, name = unit
    value = metres / scale
    return f"{value:.0f} {name}" if scale == 1.0 or abs(value) >= 100.0 else f"{value:.3g} {name}"


def _too_many(count: int, size: int) -> bool:
    """Whether `count` of a log's `size` fixes or rows are too many for glitches: two recordings.

    At least :data:`MIN_READABLE` (a log's worth) and more than
    :data:`INTERLEAVED` of them.
    """
    return count >= MIN_READABLE and count > INTERLEAVED * size


def _interleaved(where: str, what: str, said: str) -> ParameterError:
    """The refusal of a log that is two recordings interleaved: `what` its fixes do, `said` how many and how far."""
    return ParameterError(
        "log", f"{where}: the {what}: {said}: two recordings interleaved into one file; give each its own file"
    )


def _bent_away(reach: _Reach) -> np.ndarray:
    """Which fixes of `reach` are off the line between their two neighbours further than a body's path bends.

    Further from the segment between the neighbours (:meth:`_Reach.beside`)
    than the path, `reach`'s rate an acceleration, can be off the line
    between them at the fix's time (:meth:`_Reach.bends`): the line's point
    then is on the segment, so the fix is at least that far off it. On one
    axis, above both neighbours or below both, further than that from each.
    Only where the neighbours agree, within what a body gets between them
    at :data:`MAX_SPEED` (:meth:`_Reach.apart`): between two that disagree,
    at the edge of a block of another recording's fixes, no path runs, and
    a fix beside the one it follows is off the line to the other. The first
    and last fixes have one side, and are never away; nor are fixes without
    a coordinate.
    """
    away = np.zeros(reach.t.size, dtype=bool)
    fix = np.arange(1, reach.t.size - 1)
    if fix.size:
        agree = replace(reach, rate=MAX_SPEED).apart(fix - 1, fix + 1) <= 0.0
        away[fix] = agree & (reach.beside(fix - 1, fix, fix + 1) > reach.bends(fix - 1, fix, fix + 1))
    return away


def _refuse_runs(
    reach: _Reach, back: Callable[[int, int], bool], what: str, unit: tuple[float, str], where: str
) -> None:
    """Refuse a log whose coordinate (`reach`'s) leaves and comes back to runs that are no glitches: two recordings.

    The runs are :func:`_excursions`'s, out and back as `back` says; one
    longer than :data:`GLITCH_RUN`, or more of them than :func:`_too_many`
    allows, and the log is refused as :func:`_interleaved` says, `what` its
    fixes do, how far in `unit` (metres in one, its name).
    """
    if reach.t.size < 3:
        return
    runs = _excursions(reach.steps(), reach.t.size, back)
    lengths = [end - first for first, end in runs]
    if not (lengths and max(lengths) > GLITCH_RUN) and not _too_many(len(runs), reach.t.size):
        return
    edges = np.array([k - 1 for first, end in runs for k in (first, end)])
    sizes = f"{min(lengths)} to {max(lengths)}" if min(lengths) < max(lengths) else f"{lengths[0]}"
    glitch = f" (a receiver's glitch is at most {GLITCH_RUN})" if max(lengths) > GLITCH_RUN else ""
    if np.isin(edges, reach.far()).all():
        jumps, how = reach.distance(edges, edges + 1), f"faster than {MAX_SPEED:g} m/s both ways"
    else:
        # steps within a body's reach: how far they are off the logged velocity is what tells them
        drift = reach.drift(edges, edges + 1)
        jumps = np.sqrt(sum(axis**2 for axis in drift))
        how = (
            f"in steps off the logged velocity by more than {ACCURACY_SIGMAS:g} times their stated accuracies "
            f"and what {MAX_ACCELERATION / STANDARD_GRAVITY:g} g changes it in a step"
        )
    raise _interleaved(
        where,
        what,
        f"{sum(lengths)} of {reach.t.size} fixes, in {counted(len(runs), 'run')} of {sizes} fixes{glitch}, are "
        f"{_length(float(np.median(jumps)), unit)} (median) from the fixes on both sides of their runs, which "
        f"agree, {how}",
    )


#: The columns of a fix's place, for :func:`_refuse_same_clock`.
_PLACE = ("lat", "lon", "altitude")


def _refuse_same_clock(
    t: np.ndarray,
    repeats: np.ndarray,
    place: dict[str, np.ndarray],
    errors: tuple[np.ndarray, np.ndarray],
    where: str,
) -> None:
    """Refuse a log whose rows repeat a time at another place: two recordings on one clock merged into one file.

    `t` are the rows' times [s] in the file's order, `repeats` marks the
    rows that repeat the time of the latest row before them, `place` their
    positions and altitudes, `errors` their horizontal and vertical
    accuracies [m] (a usable fix's largest where they state none). A repeated time at another place, further from the row it
    repeats, horizontally or in altitude, than their accuracies and what
    :data:`MAX_SPEED` covers in the log's median time step (two fixes
    rounded to one time are a step apart), is no repeat: a logger writes a
    fix again as it was. Such repeats of :data:`MIN_READABLE` times, and of
    more than :data:`INTERLEAVED` of the rows, are a second recording, whose rows
    would be dropped as repeats and the jump made of both recordings'
    fixes, whichever came first at each time.
    """
    if int(repeats.sum()) < MIN_READABLE:
        return
    reach = MAX_SPEED * spacing(np.unique(t))
    # the row each repeat repeats: the latest row before it that is no repeat (times only grow over those)
    kept = np.flatnonzero(~repeats)
    rows = np.flatnonzero(repeats)
    of = kept[np.searchsorted(kept, rows) - 1]
    east, north = _east_north(place["lat"], place["lon"])
    h_acc, v_acc = errors
    apart = np.hypot(east[rows] - east[of], north[rows] - north[of])
    climb = np.abs(place["altitude"][rows] - place["altitude"][of])
    elsewhere = (apart > reach + h_acc[rows] + h_acc[of]) | (climb > reach + v_acc[rows] + v_acc[of])
    # times repeated elsewhere: rows all at one time (a clock that does not run) repeat one row, refused as such
    count = int(elsewhere.sum())
    times = np.unique(of[elsewhere]).size
    if _too_many(times, t.size):
        distance = np.hypot(apart[elsewhere], climb[elsewhere])
        raise ParameterError(
            "log",
            f"{where}: {count} of {t.size} rows repeat the time of the row before at another place, "
            f"{float(np.median(distance)) / 1000.0:.3g} km from it (median), which no logger writes: two "
            "recordings on one clock merged into one file; give each its own file",
        )


def _position_spikes(
    t: np.ndarray,
    east: np.ndarray,
    north: np.ndarray,
    error: np.ndarray,
    rates: tuple[np.ndarray, ...] | None = None,
    rate_error: np.ndarray | None = None,
) -> np.ndarray:
    """Which fixes have a position no body can have reached: glitches of the receiver.

    The horizontal counterpart of :func:`_altitude_spikes`. A fix away from
    both its neighbours (:func:`_away`) is one. Between two glitches the one
    good fix is away from both too (its neighbours, the glitches, agree): of
    a run of fixes away of odd length, the first, the third and so on are
    the glitches, and the ones between them lie on the track of the fixes
    around the run; a run of even length begins on one track and ends on the
    other, which says nothing of which is the glitch, and is kept. A run of
    several fixes that the step into it and the step out of it leave by more
    than a body flies, while the fixes on its two sides agree, is one too,
    when it holds no more fixes than the stretches of the log on either side
    of it (the larger body of fixes is the track) and no more than
    :data:`GLITCH_RUN`. So is a glitch's run at an end of the log that a
    step no body flies cuts off from a far longer stretch of fixes
    (:func:`_ends_away`). Many glitches, and longer runs, are two
    recordings interleaved, refused before this (:func:`_refuse_interleaved`).
    Bounds: :data:`MAX_SPEED` times the time between two fixes plus their
    stated horizontal accuracies (`error` [m], a usable fix's largest where
    they state none). Across a recording gap a glitch can be within that
    of the fix before the gap (5 km off after a 12-s gap is 460 m/s): a
    step into a run across a gap is one no body makes when the run's first
    fix is further from the fix before the gap than the fix after the run
    is, by more than a body flies between those two, and so is a step out
    of a run across a gap after it (:meth:`_Reach.steps`). With `rates`
    (velE and velN [m/s]) and `rate_error` (sAcc [m/s]), a run of several
    fixes between two steps off the logged velocity (:meth:`_Reach.strays`),
    whose sides agree with it along the run, is one too.
    """
    away = _away(t, east, north, error)
    out = np.zeros(t.size, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], away.astype(np.int8), [0]])))
    for first, end in zip(edges[::2], edges[1::2], strict=True):
        if (end - first) % 2:
            out[first:end:2] = True
    if t.size < 3:
        return out
    reach = _Reach(t, (east, north), error, rates=rates, rate_error=rate_error)
    # single fixes away are the odd-run rule's above; NaN positions make no step: a fix without one is neither track
    runs = _between_steps(reach.steps(), t.size, _sides_agree(reach), shortest=2)
    return out | runs | _ends_away(reach.far(), t.size)


def _sides_agree(reach: _Reach) -> Callable[[int, int], bool]:
    """Whether the fixes either side of a run between two of `reach`'s steps agree: :func:`_excursions`' ``back``.

    The positions' out and back (:func:`_position_spikes`): fixes ``k`` and
    ``m + 1`` within a body's reach of each other, and of the logged
    velocity's where it matters (:meth:`_Reach.agree`).
    """
    return lambda k, m: reach.agree(k, m + 1)


#: How many times as many fixes as a run at an end of the log the stretch beside it must hold for the run to be a
#: glitch (:func:`_ends_away`) [-]. A run inside the log is held by its two sides, which agree, each at least as long
#: as it (:func:`_excursions`); a run at an end has one side, which must outweigh it far more: one fix needs 20
#: beside it (4 s of a 5-Hz log, twice :data:`MIN_READABLE`), a glitch's longest run (:data:`GLITCH_RUN`) 400. Three
#: fixes at each end of a 50-fix log whose fixes 3 to 46 are 2000 m up do not say which side is wrong.
END_BODY = 20


def _ends_away(steps: np.ndarray, size: int) -> np.ndarray:
    """Which of `size` fixes are a glitch's run at an end of the log, beyond a step no body makes.

    `steps` are the fixes (increasing) after which the next is further than
    a body reaches (:meth:`_Reach.far`: :func:`_position_spikes`,
    :func:`_altitude_spikes`). A run at an end has one side: it is taken for
    a glitch when it holds at most :data:`GLITCH_RUN` fixes, and the
    stretch beside it, to the next such step or the other end, at least
    :data:`END_BODY` times as many (the larger body of fixes is the log).
    """
    out = np.zeros(size, dtype=bool)
    for first, end, _ in _end_runs(steps, size):
        if end - first <= GLITCH_RUN:
            out[first:end] = True
    return out


def _end_runs(steps: np.ndarray, size: int) -> list[tuple[int, int, int]]:
    """The runs at the ends of `size` fixes beyond one of `steps`, beside :data:`END_BODY` times as many fixes.

    `steps` as :func:`_ends_away` has them. Each run as its first fix, the
    one after its last, and the fix before the step that cuts it off; the
    stretch beside it runs to the next step or the other end.
    """
    if not steps.size:
        return []
    head, tail = int(steps[0]) + 1, size - 1 - int(steps[-1])  # fixes before the first step, after the last
    inner = np.diff(steps).tolist()
    out = []
    if (inner[0] if inner else size - head) >= END_BODY * head:
        out.append((0, head, head - 1))
    if (inner[-1] if inner else size - tail) >= END_BODY * tail:
        out.append((size - tail, size, size - tail - 1))
    return out


def _drop_velocity_spikes(
    data: dict[str, Any],
    get: dict[str, np.ndarray],
    seconds: np.ndarray,
    keep: np.ndarray,
    kind: str,
    dropped: _Dropped,
    errors: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> np.ndarray:
    """The rows among `keep` whose logged velocity no body reaches between its neighbours, each added to `dropped`.

    Each component (velN, velE, and velD or a Skyderby log's v_speed) is
    held against its own coordinate's rate (:func:`_velocity_spikes`): the
    positions' north and east, the altitude's descent; and against its
    coordinate's every step (:func:`_strayed_runs`). `get` holds the
    log's columns (NaN where it has none), `seconds` the rows' times [s],
    `errors` the rows' horizontal and vertical accuracies [m] and speed
    accuracies [m/s], a usable fix's largest where they state none.
    """
    kept = np.flatnonzero(keep)
    t, h, lat, lon = seconds[kept], get["altitude"][kept], get["lat"][kept], get["lon"][kept]
    s_acc = errors[2][kept]
    east, north = _east_north(lat, lon)
    # each component's coordinate, its errors, and the sign that makes the component that coordinate's rate
    coordinates = {"north": (north, errors[0][kept], 1.0), "east": (east, errors[0][kept], 1.0)}
    coordinates["down"] = (h, errors[1][kept], -1.0)

    def descent(a: int, b: int) -> float:
        """The altitude's rate of descent from fix `a` to fix `b` [m/s]."""
        return float((h[a] - h[b]) / (t[b] - t[a]))

    def along(axis: int) -> Any:
        """The positions' rate east (`axis` 0) or north (1) from fix `a` to fix `b` [m/s] (NaN without positions)."""

        def rate(a: int, b: int) -> float:
            if not np.all(np.isfinite([lat[a], lon[a], lat[b], lon[b]])):
                return math.nan
            moved = local_east_north(lat[[a, b]], lon[[a, b]], (float(lat[a]), float(lon[a])))[axis]
            return float(moved[1] / (t[b] - t[a]))

        return rate

    down = "vel_down" if data.get("vel_down") is not None or data.get("v_speed") is None else "v_speed"
    components = {"vel_north": (along(1), "north"), "vel_east": (along(0), "east"), down: (descent, "down")}
    written = data["written_units"][0] if data.get("written_units") is not None else {}
    where = "point" if kind == "gpx" else "line"
    found: dict[int, tuple[str, str]] = {}
    for key, (rate, way) in components.items():
        velocity = get[key][kept] / (KMH if key == "v_speed" else 1.0)
        coordinate, error, sign = coordinates[way]
        follows = _Reach(t, (coordinate,), error, rates=(sign * velocity,), rate_error=s_acc)
        for spike in _velocity_spikes(t, velocity, s_acc, rate, follows, stepped=way == "down"):
            a, b = spike.before, spike.after
            path = "altitude's" if way == "down" else f"positions' {way}"
            if math.isfinite(spike.off):
                for i in range(spike.first, spike.last + 1):
                    if b == spike.last:  # a run at the log's end (_end_stepped): no fix after it
                        said = (
                            f"is {abs(velocity[i] - velocity[a]):.1f} m/s off the fix {t[i] - t[a]:.1f} s before, "
                            f"the log's last fixes after it, and the {path} steps from that fix to the log's end"
                        )
                    elif a == spike.first:  # at its start
                        said = (
                            f"is {abs(velocity[b] - velocity[i]):.1f} m/s off the fix {t[b] - t[i]:.1f} s after, "
                            f"the log's first fixes before it, and the {path} steps from the log's start to that fix"
                        )
                    else:
                        said = (
                            f"is {abs(velocity[i] - velocity[a]):.1f} m/s off the fix {t[i] - t[a]:.1f} s before and "
                            f"{abs(velocity[b] - velocity[i]):.1f} m/s off the one {t[b] - t[i]:.1f} s after, and the "
                            f"{path} steps from the one to the other"
                        )
                    found.setdefault(
                        i,
                        (
                            "with a velocity its path does not follow",
                            f"{where} {data['numbers'][kept[i]]}: {_column_name(written, key)} {velocity[i]:.1f} m/s "
                            f"{said} are up to {spike.off:.0f} m off the logged "
                            f"velocity, more than {ACCURACY_SIGMAS:g} times their stated accuracies and what "
                            f"{MAX_ACCELERATION / STANDARD_GRAVITY:g} g changes it in a step allow",
                        ),
                    )
                continue
            times, span = "those times", "across them"
            if (spike.start, spike.end) != (a, b):
                # the neighbour across a recording gap is within 11 g of the run: the other one tells
                near, other = ("after", "before") if spike.start != a else ("before", "after")
                times = (
                    f"the time from the one {near}, which is {abs(velocity[b] - velocity[a]):.1f} m/s off the one "
                    f"{other}"
                )
                span = f"from {where} {data['numbers'][kept[spike.start]]} to {data['numbers'][kept[spike.end]]}"
            for i in range(spike.first, spike.last + 1):
                path = "altitude's descent" if way == "down" else f"positions' rate {way}"
                found.setdefault(
                    i,
                    (
                        "with a velocity no body reaches between its neighbours",
                        f"{where} {data['numbers'][kept[i]]}: "
                        f"{_column_name(written, key)} {velocity[i]:.1f} m/s is "
                        f"{abs(velocity[i] - velocity[a]):.1f} m/s off the fix {t[i] - t[a]:.1f} s before and "
                        f"{abs(velocity[b] - velocity[i]):.1f} m/s off the one {t[b] - t[i]:.1f} s after, more than "
                        f"{MAX_ACCELERATION / STANDARD_GRAVITY:g} g changes a velocity in {times}, and the {path} "
                        f"{span} is {spike.rate:.1f} m/s",
                    ),
                )
    for i, (reason, detail) in sorted(found.items()):
        dropped.add(reason, data["numbers"][kept[i]], detail)
    return kept[sorted(found)]


#: Speed [m/s] above which a fix's logged velocity is held against its positions' or its altitude's rate
#: (:func:`_velocity_mismatch`, :func:`_altitude_mismatch`): the horizontal ground speed, the vertical speed.
MOVING = 5.0
#: Fewest such fixes for the check [-].
MOVING_FIXES = 20
#: Relative misfit [-] above which the positions (or the altitude) and the logged velocity disagree: the median
#: over the moving fixes horizontally, 0.5 to 1.2 % in the nine shared FlySight logs (the receiver's Doppler
#: velocity against its positions' rates); the scale of the altitude's rate on velD less 1 vertically, 0.01 to
#: 1.8 % in the eight of them that descend (:func:`_altitude_mismatch`).
MISMATCH = 0.25
#: An explanation of a mismatch (exchanged columns, another unit, another sign) holds when it fits within this
#: fraction [-]: a fifth of :data:`MISMATCH`.
EXPLAINED = MISMATCH / 5.0
#: A mismatch that no explanation holds for and that is off by more than this [-] refuses the log: the logged
#: velocity is not the one its positions or its altitude show, and every speed read from it would be wrong (a
#: canopy "descending" at -7.44 m/s, a belly jump called a wingsuit, exit 0). Measured on the nine shared logs:
#: the scale of the altitude's rate on velD is 0.982 to 1.006 (J6 the farthest, 1.8 %), the horizontal misfit
#: 0.5 to 1.2 % (2.5 % on the Skyderby excerpt in tests/data) and the horizontal scale within 0.4 % of 1. The
#: same logs with velD exchanged for velE or velN: a scale of -0.02 to 0.08 on the seven others that descend
#: (92 % off and more), on the Loen BASE jump -0.48 for velN (148 % off) and 0.71 for velE (29 % off: its
#: wingsuit's eastward speed follows its descent, a note only), on the Skyderby excerpt 0.33 and -0.11. Twice
#: :data:`MISMATCH`, 27 times the farthest real log's: between the two, a note. A scale must be so off at its
#: median fix too (:func:`_gross`): a step of the altitude moves the least-squares scale alone.
GROSS = 2.0 * MISMATCH


def _scale(x: np.ndarray, y: np.ndarray) -> float:
    """The least-squares scale of `y` on `x` [-]: the ``k`` of ``y ≈ k·x`` (0 if `x` is all 0)."""
    norm = float(x @ x)
    return float(x @ y) / norm if norm > 0.0 else 0.0


def _gross(scale: float, logged: tuple[np.ndarray, ...], rates: tuple[np.ndarray, ...]) -> bool:
    """Whether a mismatch's least-squares `scale` [-] and its median fix's are both more than :data:`GROSS` from 1.

    The least-squares scale takes its size from the fixes with the largest
    rates: the few beside a step of the altitude (a datum's 2000 m, velD
    right) gave a scale of -9. The median over the moving fixes of each
    one's own scale (``Σ v·r / Σ v²`` over the components of its logged
    velocity `logged` and the positions' or altitude's `rates`) is not moved
    by them. On the nine shared logs (and the Skyderby excerpt of
    tests/data) it is 0.989 to 1.025 for the altitude against velD and
    0.999 to 1.001 for the positions against velN/velE; -0.51 to 0.69
    with velD exchanged for velE or velN.
    """
    if not abs(scale - 1.0) > GROSS:
        return False
    each = sum(v * r for v, r in zip(logged, rates, strict=True)) / sum(v * v for v in logged)
    return abs(float(np.median(each)) - 1.0) > GROSS


def _misfit(rates: tuple[np.ndarray, ...], logged: tuple[np.ndarray, ...]) -> float:
    """Median over the fixes of ``|v_logged − v_fitted|/|v_logged|`` [-], the velocity's components taken together.

    Each logged component is fitted as a multiple of its rate (:func:`_scale`), then held to it
    (:func:`_known_misfit`).
    """
    fitted = tuple(_scale(rate, velocity) * rate for rate, velocity in zip(rates, logged, strict=True))
    return _known_misfit(fitted, logged)


def _known_misfit(rates: tuple[np.ndarray, ...], logged: tuple[np.ndarray, ...]) -> float:
    """Median over the fixes of ``|v_logged − rate|/|v_logged|`` [-]: :func:`_misfit` with the rates' scale known."""
    miss = [velocity - rate for rate, velocity in zip(rates, logged, strict=True)]
    size = np.sqrt(sum(v**2 for v in logged))
    return float(np.median(np.sqrt(sum(m**2 for m in miss)) / size))


#: An explanation of a mismatch's scale (:func:`_explained`): the scale it gives, the columns it blames (keys of
#: :data:`_ALIASES`), the unit their values then look in (None: of the opposite sign), and a note's words for it.
_Explanation = tuple[float, tuple[str, ...], str | None, str]


def _explained(
    scale: float, converted: list[_Explanation], as_written: list[_Explanation], written: dict[str, tuple[str, str]]
) -> tuple[list[_Explanation], _Explanation | None]:
    """The explanations of a mismatch's `scale` that hold, and the first one a units row contradicts (None: none).

    The one rule of a units row the values contradict, for the altitude
    against velD (:func:`_altitude_mismatch`) and the positions against
    velN and velE (:func:`_velocity_mismatch`). An explanation holds within
    :data:`EXPLAINED` of its scale. `converted` are the conversions the
    reader made by a units row: undone, one puts the scale back at 1, so it
    is named before a column read as written (a velD row saying ft/s and a
    scale of 3.281: velD's values in m/s, not an altitude in feet).
    `as_written` are the columns read as written whose values would be in
    another unit or of the other sign; the first that holds contradicts a
    units row if the row gives its columns a unit (a sign is no unit).

    Parameters
    ----------
    scale : float
        The least-squares scale of the positions' or the altitude's rate on
        the logged velocity [-].
    converted, as_written : list of tuple
        The explanations (:data:`_Explanation`) of each kind.
    written : dict
        The units row's column name and unit of each quantity
        (:func:`_written_units`).

    Returns
    -------
    found : list of tuple
        The explanations of `as_written` that hold, for a note.
    contradicted : tuple or None
        The explanation that makes the units row wrong.
    """

    def holds(e: _Explanation) -> bool:
        return abs(scale / e[0] - 1.0) < EXPLAINED

    found = [e for e in as_written if holds(e)]
    contradicted = [e for e in converted if holds(e)]
    contradicted += [e for e in found[:1] if e[2] is not None and any(written.get(k, ("", ""))[1] for k in e[1])]
    return found, (contradicted[0] if contradicted else None)


def _contradiction(where: str, keys: tuple[str, ...], units: _Written, looks: str | None, said: str) -> ParameterError:
    """The refusal of a units row the values contradict (:func:`_explained`): the columns, their unit, the evidence.

    A units row the values contradict is refused, as a unit the reader does
    not know and a second ``$UNIT`` line that says otherwise are: the reader
    would put the wrong factor on every value of the column (an exit at
    1249 m for 4097 m, a belly fall at 16 m/s, a horizontal speed 3.28 times
    too slow). A mismatch no units row speaks for (a column without a unit,
    a sign) stays a note: the reader changed nothing, and the note says
    which column to mistrust. `said` is what the values show (the rates
    compared, the scale, the explanation's).
    """
    written, source = units
    names = ", ".join(repr(written[k][0]) for k in keys)
    unit = written[keys[0]][1]
    column = f"column {names} is" if len(keys) == 1 else f"columns {names} are"
    its = "its" if len(keys) == 1 else "their"
    return ParameterError(
        "log", f"{where}: {column} in {unit!r} ({source}), but {its} values look in {looks}: as read, {said}"
    )


def _velocity_mismatch(
    t: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    vel_north: np.ndarray,
    vel_east: np.ndarray,
    units: _Written | None = None,
    where: str = "the log",
) -> TrackNote | None:
    """A note if the positions do not move as the logged velocity (velN, velE) says, else None.

    Both measure the same thing. Over the fixes moving faster than
    :data:`MOVING`, the path's shape first: each logged component is fitted
    as a multiple of its coordinate's rate in metres at its own fix
    (``velN ≈ k_N·m_N·dlat/dt``, ``velE ≈ k_E·m_E·dlon/dt``, ``m_N`` and
    ``m_E`` the metres of a degree there, which near a pole change from
    fix to fix; by least squares), and the median of the misfit
    over the speed, ``|v_logged − v_fitted|/|v_logged|`` (:func:`_misfit`),
    above :data:`MISMATCH` means the positions or the velocities are not
    what their columns say. If the coordinates exchanged fit within
    :data:`EXPLAINED`, the note says which pair looks swapped
    (:func:`_swapped_pair`). Then, the shape being right, the speed's
    scale: the positions' rates in metres per second (the ellipsoid's
    metres of a degree at each fix, :func:`paratrooper.io.geo.metres_per_degree`)
    against the logged velocity, as :func:`_altitude_mismatch` holds the
    altitude against velD: its least-squares scale more than
    :data:`MISMATCH` from 1 is a mismatch, named within :data:`EXPLAINED`
    of an explanation (1/``FOOT``, 3.281: velocities in m/s converted from a
    units row's ft/s; ``FOOT``: in ft/s read as m/s; −1: of the opposite
    sign). A units row the values contradict is refused (:func:`_explained`),
    and so is a misfit or a scale (:func:`_gross`) more than :data:`GROSS`
    off that nothing explains (:func:`_not_horizontal`).

    Parameters
    ----------
    t : ndarray
        Times of the fixes [s].
    lat, lon : ndarray
        Latitudes and longitudes as read [degrees].
    vel_north, vel_east : ndarray
        The logged velocity as read [m/s].
    units : tuple, optional
        The log's units row (:func:`_written_units`); None without one.
    where : str
        The file, quoted, for a refusal.

    Raises
    ------
    ParameterError
        ``"log"`` if velN and velE's units row is one their values
        contradict, naming the columns, what the row says and what the
        values look like; or if they are more than :data:`GROSS` off the
        positions and nothing explains it.
    """
    from paratrooper.io.geo import metres_per_degree

    speed = np.hypot(vel_north, vel_east)
    moving = np.isfinite(speed) & (speed > MOVING)
    if int(moving.sum()) < MOVING_FIXES:
        return None
    rates = (_derivative(t, lat)[moving], _derivative(t, np.unwrap(lon, period=360.0))[moving])
    logged = (vel_north[moving], vel_east[moving])
    # each fix's own metres of a degree: near a pole a degree of longitude is metres at one fix and kilometres at
    # the next, and a constant factor made a consistent log 65 % off (refused); away from one they are as constant
    north, east = metres_per_degree(lat[moving])
    metres = (north * rates[0], east * rates[1])
    off = _misfit(metres, logged)
    if off > MISMATCH:
        message = (
            f"{HORIZONTAL_MISMATCH} {100 * off:.0f} % off velN/velE (median, while moving): "
            "the positions or the velocities are not what their columns say"
        )
        swapped = _misfit(rates[::-1], logged)
        if swapped < EXPLAINED:
            message += "; " + _swapped_pair(lat[moving], lon[moving], rates, logged, swapped)
        elif off > GROSS:
            raise _not_horizontal(
                where,
                f"{100 * off:.0f} % off velN/velE (median, while moving; under 3 % in real logs), which no "
                "exchange of columns explains",
            )
        return TrackNote("mismatch", message, int(moving.sum()))
    # The fitted metres of a degree take any common factor of the two components: a units row's ft/s over
    # values in m/s moved the exit 5 s late and slowed the horizontal speed 3.28 times, the path's shape intact.
    scale = _scale(np.concatenate(logged), np.concatenate(metres))
    if not abs(scale - 1.0) > MISMATCH:
        return None
    written, source = units if units is not None else ({}, "")
    pair = ("vel_north", "vel_east")
    given = {written.get(k, ("", ""))[1].lower() for k in pair}
    # one unit for the two, or none of the explanations by a unit: a factor on one component is no scale of both
    unit = given.pop() if len(given) == 1 else None
    converted: list[_Explanation] = [(1.0 / FOOT, pair, "m/s", "")] if unit == "ft/s" else []
    as_written: list[_Explanation] = []
    if unit is not None and unit != "ft/s":
        as_written.append((FOOT, pair, "ft/s", "velN/velE look in ft/s"))
    as_written.append((-1.0, pair, None, "velN/velE look of the opposite sign"))
    found, contradicted = _explained(scale, converted, as_written, written)
    if contradicted is not None:
        expected, keys, looks, _ = contradicted
        positions = ", ".join(written.get(k, (k, ""))[0] for k in ("lat", "lon"))
        velocities = ", ".join(written[k][0] for k in keys)
        raise _contradiction(
            where,
            keys,
            (written, source),
            looks,
            f"the positions ({positions}) move {scale:.3f} times as fast as {velocities} (in {written[keys[0]][1]}) "
            f"say, within {100 * EXPLAINED:.0f} % of {expected:.4g} (1 ft = {FOOT:g} m)",
        )
    if not found and _gross(scale, logged, metres):
        raise _not_horizontal(
            where,
            f"{scale:.3f} times as fast as velN/velE say (0.995 to 1.005 in real logs), which no unit or sign explains",
        )
    message = (
        f"{HORIZONTAL_MISMATCH} {scale:.3f} times as fast as velN/velE say (least squares, while moving), not 1: "
        "the positions or the velocities are not what their columns say"
    )
    for expected, _, _, why in found:
        message += f"; {expected:.4g} within {100 * EXPLAINED:.0f} %: {why}"
    return TrackNote("mismatch", message, int(moving.sum()))


#: How a note of logged horizontal velocities that the positions contradict begins (:func:`_velocity_mismatch`).
HORIZONTAL_MISMATCH = "the positions move"


def horizontal_mismatch(track: Track) -> TrackNote | None:
    """The note of `track`'s positions and velN/velE found exchanged (:func:`_swapped_pair`), or None.

    Such a log's phases stand (they are read from the vertical), but not a
    fit of its wind, which takes the horizontal velocity as measured. A
    misfit no exchange explains (a noisy log's: 34 % on a synthetic one
    whose fit holds the truth) is only noted.
    """
    return next(
        (
            n
            for n in track.notes
            if n.kind == "mismatch" and n.message.startswith(HORIZONTAL_MISMATCH) and "swapped" in n.message
        ),
        None,
    )


def _not_horizontal(where: str, said: str) -> ParameterError:
    """The refusal of a velN/velE the positions grossly contradict (:func:`_velocity_mismatch`): how they move.

    The horizontal counterpart of :func:`_not_vertical`: a mismatch more
    than :data:`GROSS` that no exchanged pair, unit or sign explains. `said`
    is how the positions move against the velocities. Without velN and
    velE columns the reader takes the horizontal velocity from the
    positions, which the refusal says.
    """
    return ParameterError(
        "log",
        f"{where}: velN/velE are not the velocity the positions show: the positions move {said}: remove the velN "
        "and velE columns to have the horizontal velocity taken from the positions",
    )


def _swapped_pair(
    lat: np.ndarray,
    lon: np.ndarray,
    rates: tuple[np.ndarray, np.ndarray],
    logged: tuple[np.ndarray, np.ndarray],
    swapped: float,
) -> str:
    """Which pair of columns looks swapped, lat and lon or velN and velE, for the note of :func:`_velocity_mismatch`.

    The fitted metres of a degree (:func:`_misfit`) cannot tell the two
    apart: exchanged, either pair pairs velN with the longitude's rate. The
    ellipsoid's metres of a degree can (:func:`paratrooper.io.geo.metres_per_degree`):
    with lat and lon exchanged the latitude is the ``lon`` column's and the
    ``lat`` column's rate is eastward; with velN and velE exchanged the
    latitude is the ``lat`` column's. The pair whose exchange fits within
    :data:`EXPLAINED` (:func:`_known_misfit`) is named; where both fit (near
    the equator a degree of longitude is one of latitude) or neither does
    (the speeds in another unit too), the note names both pairs with the
    fitted misfit `swapped`.
    """
    from paratrooper.io.geo import metres_per_degree

    north, east = metres_per_degree(lon)  # the lon column holds the latitudes: lat and lon exchanged
    positions = _known_misfit((north * rates[1], east * rates[0]), logged)
    north, east = metres_per_degree(lat)  # the lat column holds them: velN and velE exchanged
    velocities = _known_misfit((north * rates[0], east * rates[1]), logged[::-1])
    if positions < EXPLAINED <= velocities:
        return f"with lat and lon exchanged they agree ({100 * positions:.1f} %): lat and lon look swapped"
    if velocities < EXPLAINED <= positions:
        return f"with velN and velE exchanged they agree ({100 * velocities:.1f} %): velN and velE look swapped"
    return (
        f"with lat and lon, or velN and velE, exchanged they agree ({100 * swapped:.1f} %): "
        "one of the pairs looks swapped"
    )


def _altitude_mismatch(
    t: np.ndarray,
    altitude: np.ndarray,
    vel_down: np.ndarray,
    kmh: bool,
    units: _Written | None = None,
    where: str = "the log",
    horizontal: tuple[np.ndarray, np.ndarray] | None = None,
) -> TrackNote | None:
    """A note if the altitude does not change as the logged vertical speed (velD, positive down) says, else None.

    The scale check of :func:`_velocity_mismatch`, on the vertical: over the
    fixes whose ``|velD|`` is above :data:`MOVING`, the altitude's rate
    ``−dh/dt`` against velD. The scale is known, 1 (metres and metres per
    second): the least-squares scale ``c`` of the rate on velD
    (:func:`_scale`) more than :data:`MISMATCH` from 1 is a mismatch, and
    within :data:`EXPLAINED` of an explanation's scale the note names it. The scale tells which
    column is off and by what factor: the altitude read at ``a`` times its
    true value gives ``c = a``, velD read at ``b`` times its own gives
    ``c = 1/b``. So ``1/FOOT`` (3.281, :data:`~paratrooper.physics.glide.FOOT`)
    is an altitude in feet read as metres, or a velD in m/s read as ft/s
    (its units row says ft/s); ``FOOT`` (0.3048) an altitude in metres read
    as feet (its units row says ft), or a velD in ft/s read as m/s; −1 a
    velD of the opposite sign; and for `kmh` (Skyderby's speeds, read as
    km/h) :data:`KMH`, the speeds in m/s. Where both columns could be the
    one, the column a units row converted is named (:func:`_explained`).

    The scale, not the median misfit of each fix, is judged: the rate of an
    altitude with white noise of 1 m at 5 Hz scatters by 3.5 m/s, half a
    climbing aircraft's 8 m/s, which that median would count and the scale
    averages out (velD, the regressor, scatters by 0.1-0.3 m/s).

    A scale more than :data:`GROSS` from 1 that no explanation holds for,
    the median fix's too (:func:`_gross`), refuses the log: velD is not the
    vertical speed (a ``$COL`` line naming velE velD gave a scale of 0.018,
    and a canopy descending at -7.44 m/s).
    The refusal says what the altitude shows, names velN or velE when the
    altitude changes as that column says (within :data:`EXPLAINED`), and
    says that without a velD column the vertical speed is the altitude's rate.

    Parameters
    ----------
    t : ndarray
        Times of the fixes [s].
    altitude : ndarray
        Altitude as read [m].
    vel_down : ndarray
        Vertical speed as read, positive down [m/s].
    kmh : bool
        Whether `vel_down` is Skyderby's ``v_speed``, read as km/h.
    units : tuple, optional
        The log's units row (:func:`_written_units`); None without one.
    where : str
        The file, quoted, for a refusal.
    horizontal : (ndarray, ndarray), optional
        The logged velN and velE [m/s], to name one of them exchanged with
        velD; None without them.

    Raises
    ------
    ParameterError
        ``"log"`` if the explanation is a unit a column's units row
        contradicts (it gives the column a unit, and the values look in
        another), naming the column, what its units row says and what the
        values look like; or if the scale is more than :data:`GROSS` from 1
        and nothing explains it, naming velD and what the altitude shows.
    """
    moving = np.isfinite(vel_down) & (np.abs(vel_down) > MOVING)
    if int(moving.sum()) < MOVING_FIXES:
        return None
    rate = -_derivative(t, altitude)[moving]
    scale = _scale(vel_down[moving], rate)
    if not abs(scale - 1.0) > MISMATCH:
        return None
    written, source = units if units is not None else ({}, "")
    speed = "v_speed" if kmh else "vel_down"
    column = _column_name(written, speed)
    altitude_unit, speed_unit = (written.get(key, ("", ""))[1].lower() for key in ("altitude", speed))
    converted: list[_Explanation] = [(FOOT, ("altitude",), "metres", "")] if altitude_unit == "ft" else []
    if speed_unit == "ft/s":
        converted.append((1.0 / FOOT, (speed,), "m/s", ""))
    as_written: list[_Explanation] = []
    if altitude_unit != "ft":
        as_written.append((1.0 / FOOT, ("altitude",), "feet", "the altitude looks in feet"))
    if kmh:
        as_written.append((KMH, (speed,), "m/s", "the speeds look in m/s, not km/h"))
    elif speed_unit != "ft/s":
        as_written.append((FOOT, (speed,), "ft/s", f"{column} looks in ft/s"))
    as_written.append((-1.0, (speed,), None, f"{column} looks of the opposite sign"))
    found, contradicted = _explained(scale, converted, as_written, written)
    if contradicted is not None:
        expected, keys, looks, _ = contradicted
        how = "1 m/s = 3.6 km/h" if keys == ("v_speed",) else f"1 ft = {FOOT:g} m"
        said = {k: f"{written[k][0]} (in {written[k][1] or 'no unit'})" for k in ("altitude", speed) if k in written}
        raise _contradiction(
            where,
            keys,
            (written, source),
            looks,
            f"{said.get('altitude', 'the altitude')} changes {scale:.3f} times as fast as "
            f"{said.get(speed, column)} says, within {100 * EXPLAINED:.0f} % of {expected:.4g} ({how})",
        )
    if not found and _gross(scale, (vel_down[moving],), (rate,)):
        raise _not_vertical(where, t, altitude, scale, written, speed, horizontal)
    if any(expected == -1.0 for expected, *_ in found):
        # read on, a vertical speed of the wrong sign has the jumper climb through the jump: no exit, no deploy
        # ("no jump found" of a whole skydive), as far off as a scale the refusal above names
        raise ParameterError(
            "log",
            f"{where}: {column} looks of the opposite sign: the altitude changes {scale:.3f} times as fast as "
            f"{column} says (0.98 to 1.01 in real logs); give it positive down, or remove the column to have the "
            "vertical speed taken from the altitude",
        )
    if kmh and any(keys == (speed,) and expected == KMH for expected, keys, *_ in found):
        # read on as km/h, speeds in m/s are 3.6 times too slow: no exit, no deploy ("no jump found", exit 1),
        # where a FlySight velD in km/h is refused
        raise ParameterError(
            "log",
            f"{where}: {column} looks in m/s, not the km/h of a Skyderby log: the altitude changes {scale:.3f} "
            f"times as fast as {column} says (0.98 to 1.01 in real logs; 1 m/s = 3.6 km/h); give the speeds in "
            "km/h, or remove the column to have the vertical speed taken from the altitude",
        )
    message = (
        f"the altitude changes {scale:.3f} times as fast as {column} says (least squares, while moving), not 1: "
        "the altitude or the vertical speed is not what its column says"
    )
    for expected, _, _, why in found:
        message += f"; {expected:.4g} within {100 * EXPLAINED:.0f} %: {why}"
    return TrackNote("mismatch", message, int(moving.sum()))


def _not_vertical(
    where: str,
    t: np.ndarray,
    altitude: np.ndarray,
    scale: float,
    written: dict[str, tuple[str, str]],
    speed: str,
    horizontal: tuple[np.ndarray, np.ndarray] | None,
) -> ParameterError:
    """The refusal of a velD the altitude grossly contradicts (:func:`_altitude_mismatch`): what the altitude shows.

    Nothing is read on from such a log: its vertical speed gives the exit,
    the deploy, the canopy's descent rate and the kind of jump. The reader
    takes the vertical speed from the altitude when the log has no velD
    column, which the refusal says; a velN or velE that the altitude
    changes as (within :data:`EXPLAINED`) is named as exchanged with velD,
    which removing velD alone would leave in the horizontal velocity.
    """
    column = _column_name(written, speed)
    height = written.get("altitude", ("the altitude", ""))[0]
    rate = -_derivative(t, altitude)
    said = (
        f"{where}: {column} is not the vertical speed the altitude shows: {height} changes {scale:.3f} times as fast "
        f"as {column} says (0.98 to 1.01 in real logs)"
    )
    for key, values in zip(("vel_north", "vel_east"), horizontal or (), strict=False):
        other = _column_name(written, key)
        along = np.isfinite(values) & (np.abs(values) > MOVING)
        if int(along.sum()) < MOVING_FIXES:
            continue
        exchanged = _scale(values[along], rate[along])
        if abs(exchanged - 1.0) < EXPLAINED:
            return ParameterError(
                "log",
                f"{said}, and {exchanged:.3f} times as fast as {other}: {column} and {other} look exchanged; name "
                "them as they are, or remove both to have the velocity taken from the positions and the altitude",
            )
    return ParameterError(
        "log", f"{said}: remove the {column} column to have the vertical speed taken from the altitude"
    )


#: The usual name of each velocity column, for a log without a units row to give its own (:func:`_column_name`).
_USUAL_NAMES = {"vel_north": "velN", "vel_east": "velE", "vel_down": "velD", "v_speed": "v_speed"}


def _column_name(written: dict[str, tuple[str, str]], key: str) -> str:
    """The name of quantity `key`'s column as the log's units row gives it (:func:`_written_units`), else its usual one.

    What the notes and refusals of :func:`_altitude_mismatch` call the
    vertical speed: a Skyderby log's is ``v_speed`` [km/h], not ``velD``.
    """
    return written.get(key, (_USUAL_NAMES[key], ""))[0]


def _derivative(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The rate of `values` at each fix: the slope of a straight line over ``±`` :func:`~paratrooper.logs.signals.smoothing_of` [s].

    Centred differences over one 0.2-s spacing turned the GNSS altitude's
    metre of noise into 5 m/s of vertical speed: a glitch of 30 m in a
    climb read as a fall at 12 m/s, an exit 1100 s early. Over ±0.5 s the
    slope averages five fixes; on a 1-Hz log its window holds three, the
    centred difference.
    """
    from paratrooper.logs.signals import smoothed_derivative, smoothing_of

    if t.size < 2:
        return np.zeros_like(values)
    return smoothed_derivative(t, values, smoothing_of(t))


def local_east_north(
    latitude: np.ndarray, longitude: np.ndarray, reference: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """East and north of `reference` (latitude, longitude [deg]) on the WGS 84 ellipsoid [m].

    The package's one local frame (:func:`paratrooper.io.geo.east_north`,
    azimuthal equidistant about the reference), with the points on the
    ellipsoid: the altitude is kept apart, so that a vertical fall keeps its
    east and north. Taking each point at its own height instead tilts it by
    its distance over the Earth's radius: 2.4 km from the origin, a fall of
    2.8 km moves 1 m north, and the velocities (in each fix's own
    north-east-down frame) would no longer be the derivative of the positions.
    """
    from paratrooper.io.geo import GeoPoint, east_north

    return east_north(GeoPoint(*reference), latitude, longitude)


def geodetic_from_local(
    east: np.ndarray, north: np.ndarray, reference: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Latitude and longitude [deg] of local east, north [m] about `reference`: the inverse of :func:`local_east_north`."""
    from paratrooper.io.geo import GeoPoint, from_east_north

    return from_east_north(GeoPoint(*reference), east, north)


def read_sensor(path: str | Path, track: Track) -> tuple[SensorLog | None, tuple[TrackNote, ...]]:
    """Read a FlySight 2 ``SENSOR.CSV`` onto `track`'s time axis.

    The ``$BARO``, ``$IMU`` and ``$TIME`` records are read by the columns
    their ``$COL`` lines name (the firmware's own, :data:`SENSOR_COLUMNS`,
    without one). A line that cannot be read (not a FlySight 2 line, a
    ``$BARO``, ``$IMU`` or ``$TIME`` line with more or fewer cells than its
    ``$COL`` line names, or with a cell that is not a number) or an ``$IMU``
    or ``$BARO`` line beyond its sensor's range (:data:`IMU_LIMITS`,
    :data:`BARO_LIMITS`) is dropped and counted, as a track's rows are; a
    last line cut short is dropped with a note, as a track's is
    (:func:`_table`). The samples are put in the order of their times. The
    barometer's values are read in the units its ``$UNIT,BARO`` line gives
    (:func:`sensor_units`: hPa or mbar are converted to Pa); a ``$UNIT`` line
    is declared once per record type, as a ``$COL`` line is.

    The log is not used, with a note, when its samples are all outside the
    track's times, or when its barometer follows the GPS altitude more than
    :data:`BARO_LAG_LIMIT` from where its ``$TIME`` lines put it and fits it
    at least twice as well there (:func:`_barometer_lag`): its clock is then
    not the track's, and the IMU's opening and the barometer's altitude
    would be read at another moment of the jump. The factor two keeps a lag
    that nothing fixes from counting: over a steady descent alone a shift of
    the barometer is an offset, and every lag fits alike. A log without a
    barometer is not checked.

    Returns
    -------
    (SensorLog or None, tuple of TrackNote)
        The log (None if it cannot be put on the track's clock), and notes on
        the lines dropped and on why it is not used.

    Raises
    ------
    ParameterError
        ``"sensor"`` if the file is missing or is not a FlySight 2 sensor
        log: no ``$BARO`` or ``$IMU`` line can be read; or if a ``$COL`` line
        names a column twice, a ``$COL`` or ``$UNIT`` line declares a record
        type again otherwise (:func:`_column_line`), a ``$COL`` line lacks a
        column the reader uses, or the barometer's ``$UNIT`` line gives a
        column a unit the reader does not know (:func:`sensor_units`).

    Notes
    -----
    The ``$TIME`` lines give GPS week and time of week at logger times; the
    logger clock is tied to the track by the median of
    ``604800·week + tow + 315964800 − logger`` over them (the Unix time of the
    GPS epoch is 315964800 s). No leap-second shift is applied: on the three
    FlySight 2 logs of the package's validation, the IMU's drop from 1 g to
    free fall at exit falls within 0.2 s of the exit in TRACK.CSV this way,
    while an 18-s leap-second shift would put it 18 s away.
    """
    path = Path(path)
    where = repr(str(path))
    text = _log_text(path, "sensor")
    baro: list[tuple[int, str]] = []
    imu: list[tuple[int, str]] = []
    clock: list[tuple[int, str]] = []
    kinds = {"$BARO,": baro, "$IMU,": imu, "$TIME,": clock}
    declared: dict[str, tuple[int, list[str]]] = {}
    unit_lines: dict[str, tuple[int, list[str]]] = {}
    dropped = _Dropped()
    last = 0  # the file's last line that is not blank: a line cut off in writing is there
    for number, line in enumerate(text.splitlines(), 1):
        if line.strip():
            last = number
        if not line.startswith("$"):
            if line.strip():
                # a line cut or garbled in writing, as in a TRACK.CSV: dropped and counted
                dropped.add(f"from {where}: not a FlySight 2 line", number, f"line {number} is {line[:40]!r}")
            continue
        tag, comma, rest = line.partition(",")
        found = kinds.get(tag + comma)
        if found is not None:
            found.append((number, rest.strip()))
        elif tag == "$COL":
            _column_line(declared, line.strip(), number, where, "sensor")
        elif tag == "$UNIT":
            _column_line(unit_lines, line.strip(), number, where, "sensor", what="units")
    layout = _sensor_layout("BARO", declared, where)
    factors, units_note = _sensor_factors("BARO", layout, declared, unit_lines, where)
    b, cut = _sensor_table(baro, layout, where, dropped, last, _BARO_BOUNDS, factors)
    imu_layout = _sensor_layout("IMU", declared, where)
    imu_factors, imu_note = _sensor_factors("IMU", imu_layout, declared, unit_lines, where)
    u, imu_cut = _sensor_table(imu, imu_layout, where, dropped, last, _IMU_BOUNDS, imu_factors)
    c, clock_cut = _sensor_table(clock, _sensor_layout("TIME", declared, where), where, dropped, last, _TIME_BOUNDS)
    if u.size:
        _check_specific_force(u[:, 4:7], where)
    if not (b.size or u.size):
        what = "no $BARO or $IMU line can be read" if baro or imu else "has no $BARO or $IMU lines"
        why = f" ({dropped.summary()})" if dropped.rows else ""
        raise ParameterError("sensor", f"{where} {what}{why}")
    notes = (
        *(note for note in (units_note, imu_note) if note is not None),
        *_dropped_notes(dropped),
        *cut,
        *imu_cut,
        *clock_cut,
    )
    if not c.size:
        readable = "readable " if clock else ""
        why = f"{where} has no {readable}$TIME lines (no GPS time): the sensor log is not used"
        return None, (*notes, TrackNote("sensor", why))
    if not track.has_utc:
        return None, (*notes, TrackNote("sensor", "the track has no UTC times: the sensor log is not used"))
    gps = c[:, 2] * SECONDS_PER_WEEK + c[:, 1] + GPS_EPOCH
    offsets = gps - c[:, 0]
    # The first $TIME line can come before the receiver's time is settled (1 s off in
    # two of the three logs checked): the median ignores it.
    offset = float(np.median(offsets))
    start = track.utc[0].astype("datetime64[ms]").astype(np.int64) / 1000.0
    shift = offset - start
    log = SensorLog(
        baro_t=b[:, 0] + shift if b.size else np.empty(0),
        pressure=b[:, 1] if b.size else np.empty(0),
        temperature=b[:, 2] if b.size else np.empty(0),
        imu_t=u[:, 0] + shift if u.size else np.empty(0),
        acceleration=u[:, 4:7] if u.size else np.empty((0, 3)),
        rotation=u[:, 1:4] if u.size else np.empty((0, 3)),
        clock_offset=offset,
        source=str(path),
    )
    times = np.concatenate([log.baro_t, log.imu_t])
    if times.size and (times.max() < track.t[0] or times.min() > track.t[-1]):
        # its clock says it was recorded at another time than the track: its samples would vanish without a word
        why = (
            f"{where} was recorded from {times.min():.0f} to {times.max():.0f} s on the track's clock, which runs "
            f"from {track.t[0]:.0f} to {track.t[-1]:.0f} s: its $TIME lines do not match the track, and it is not used"
        )
        return None, (*notes, TrackNote("sensor", why))
    lag = _barometer_lag(track, log)
    if lag is not None and abs(lag.lag) > BARO_LAG_LIMIT and lag.misfit_as_put > 2.0 * lag.misfit:
        # a shifted clock would put the IMU's opening and the barometer's altitude at another moment of the
        # jump, without a word; which shift is right, nothing but this fit says, so none is applied
        why = (
            f"the barometer of {where} fits the GPS altitude best moved {lag.lag:+.1f} s from where its $TIME lines "
            f"put it: {lag.misfit_as_put:.0f} m rms from it as put, {lag.misfit:.0f} m moved (the day's offset and "
            f"scale fitted), and up to {lag.offset:.0f} m from it as put; its clock is not the track's, and it is "
            "not used"
        )
        return None, (*notes, TrackNote("sensor", why))
    return log, notes


#: The largest lag [s] of a FlySight 2's barometer behind the GPS altitude that a sensor log on the track's clock
#: shows (:func:`_barometer_lag`). The day's atmosphere does not move the barometer in time: its sea-level pressure
#: (a few hundred metres of pressure altitude at most) and its temperature against the standard's (the pressure
#: altitude's scale, within about ±15 %) are fitted. What does is the air reaching the sensor through the logger's
#: case, and the airflow's pressure in free fall: at most the dynamic pressure, v²/2g of altitude (154 m at 55 m/s),
#: which builds up with the speed over the free fall's first seconds and so looks like a lag of up to v/2g, 2.8 s
#: at a belly's 55 m/s and 4.1 s at a head-down 80 m/s. The three FlySight 2 logs of the package's validation lag
#: 1.1 to 1.7 s. A clock off by the GPS−UTC leap seconds (18 s) or more is far beyond.
BARO_LAG_LIMIT = 5.0
#: The least change of a barometer's own rate of climb [m/s] over its samples at which its lag is judged
#: (:func:`_barometer_lag`). A lag is seen where the altitude's rate changes: over a steady climb, level flight or
#: rest alone it is one with an offset (measured: a sensor log cut during the climb, whose vertical speeds span
#: 0 to 9 m/s, fitted best 12.6 s off on its own track's clock). An exit (to 50 m/s and more) and an opening (from
#: a free fall's 30 to 60 m/s to a canopy's 5) each change it by more.
LAG_RATE_CHANGE = 20.0


@dataclass(frozen=True)
class _Lag:
    """How the barometer's altitude follows the GPS altitude (:func:`_barometer_lag`).

    Attributes
    ----------
    lag : float
        The time by which the barometer follows the GPS altitude [s] (positive: later).
    misfit, misfit_as_put : float
        The rms of the GPS altitude about its fit by the pressure altitude (an
        offset and a scale) at `lag`, and at no lag [m].
    offset : float
        The largest difference of the pressure altitude from the GPS altitude at no lag [m].
    """

    lag: float
    misfit: float
    misfit_as_put: float
    offset: float


def _barometer_lag(track: Track, log: SensorLog) -> _Lag | None:
    """The lag of the barometer's pressure altitude behind `track`'s GPS altitude, and how well each fits.

    The lag is the one at which the two altitudes correlate best, among
    lags of up to half the time the two logs overlap; its misfit is that of
    the best straight line, ``h = a + b·H_p(t + lag)``, whose offset `a` and
    scale `b` take the day's departure from the standard atmosphere. The
    lags are searched on a grid of 200 steps, on fixes about a second apart
    (the altitude's profile over a jump changes over seconds), and the grid
    is refined about the best until a step is at most 0.1 s.

    Returns
    -------
    _Lag or None
        None when the two overlap by fewer than :data:`MIN_READABLE` fixes,
        either altitude is constant over them, or the barometer's own rate of
        climb changes by less than :data:`LAG_RATE_CHANGE` (no lag can be
        seen). Its own: a log on another clock is placed where the track may
        be steady while it holds an opening.
    """
    t_baro, h_baro = log.baro_t, log.pressure_altitude
    if t_baro.size < 2 or track.size < 2:
        return None
    steps = np.arange(t_baro[0], t_baro[-1], 1.0)  # rates over a second: a pressure reading's noise is centimetres
    if steps.size < 4:
        return None
    rate = np.diff(np.interp(steps, t_baro, h_baro)) / np.diff(steps)
    # each rate the median of it and its neighbours: a lone reading's spike moves two rates, the other way each
    rate = np.median(np.stack([rate[:-2], rate[1:-1], rate[2:]]), axis=0)
    if float(np.max(rate) - np.min(rate)) < LAG_RATE_CHANGE:
        return None

    def fits(lags: np.ndarray, every: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """The correlation of the two altitudes at each lag (NaN where none), and the rms of the line's residuals [m]."""
        t, h = track.t[::every], track.altitude[::every]
        moved = t + lags[:, None]
        inside = ((moved >= t_baro[0]) & (moved <= t_baro[-1])).astype(float)
        n = inside.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            x = np.interp(moved, t_baro, h_baro)
            dx = x - (x * inside).sum(axis=1, keepdims=True) / n[:, None]
            dy = h - (h * inside).sum(axis=1, keepdims=True) / n[:, None]
            vx, vy = (dx * dx * inside).sum(axis=1) / n, (dy * dy * inside).sum(axis=1) / n
            r = (dx * dy * inside).sum(axis=1) / n / np.sqrt(vx * vy)
        r = np.where((n >= MIN_READABLE) & (vx > 0.0) & (vy > 0.0), r, np.nan)
        return r, np.sqrt(vy * np.clip(1.0 - r * r, 0.0, None))

    r0, misfit0 = fits(np.zeros(1))
    if np.isnan(r0[0]):
        return None
    t = track.t
    every = max(1, round(1.0 / spacing(t)))
    half = 0.5 * (min(t[-1], t_baro[-1]) - max(t[0], t_baro[0]))
    low, high, best = -half, half, 0.0
    while True:
        lags = np.linspace(low, high, 201)
        r, _ = fits(lags, every)
        if not np.all(np.isnan(r)):
            best = float(lags[np.nanargmax(r)])
        step = (high - low) / 200.0
        if step <= 0.1:
            break
        low, high = best - step, best + step
    r, misfit = fits(np.array([best]))
    if np.isnan(r[0]):
        return None
    inside = (t >= t_baro[0]) & (t <= t_baro[-1])
    offset = float(np.max(np.abs(np.interp(t[inside], t_baro, h_baro) - track.altitude[inside])))
    return _Lag(best, float(misfit[0]), float(misfit0[0]), offset)


#: The columns of the sensor records read, as the FlySight 2 firmware declares them in a SENSOR.CSV
#: (flysight/flysight-2-firmware, FlySight/log.c, its ``$COL`` lines): the layout of a file without a ``$COL``
#: line for them.
SENSOR_COLUMNS: dict[str, tuple[str, ...]] = {
    "BARO": ("time", "pressure", "temperature"),
    "IMU": ("time", "wx", "wy", "wz", "ax", "ay", "az", "temperature"),
    "TIME": ("time", "tow", "week"),
}
#: The columns of each record the reader uses, in the order :func:`read_sensor` takes them.
_SENSOR_READ: dict[str, tuple[str, ...]] = {
    "BARO": ("time", "pressure", "temperature"),
    "IMU": ("time", "wx", "wy", "wz", "ax", "ay", "az"),
    "TIME": ("time", "tow", "week"),
}

#: The largest angular rate [deg/s] and specific force [g] a FlySight 2's IMU (an ST LSM6DSO) logs, on any axis:
#: the widest full scales its firmware sets, ``Gyro_FS`` 3 (±2000 deg/s) and ``Accel_FS`` 1 (±16 g), which are
#: its defaults (``Gyro_FS`` and ``Accel_FS`` in CONFIG.TXT choose ±250, 500, 1000 or 2000 deg/s and ±2, 4, 8 or
#: 16 g); it writes a sample as its 16-bit reading times the full scale over 32768 (flysight/flysight-2-firmware,
#: commit 44ab825b, FlySight/imu.c ``FS_IMU_Start`` and FlySight/config.c ``FS_Config_Init``). An ``$IMU`` value
#: beyond them was not measured: its line is dropped (:func:`read_sensor`). The three shared FlySight 2 logs
#: reach 422 deg/s and 3.2 g.
IMU_LIMITS: dict[str, float] = {"rotation": 2000.0, "acceleration": 16.0}
#: :data:`IMU_LIMITS` by the columns of the ``$IMU`` table read (time, wx, wy, wz, ax, ay, az): name, lowest,
#: highest, unit.
_IMU_BOUNDS: dict[int, tuple[str, float, float, str]] = {
    **{
        j: (name, -IMU_LIMITS["rotation"], IMU_LIMITS["rotation"], "deg/s")
        for j, name in ((1, "wx"), (2, "wy"), (3, "wz"))
    },
    **{
        j: (name, -IMU_LIMITS["acceleration"], IMU_LIMITS["acceleration"], "g")
        for j, name in ((4, "ax"), (5, "ay"), (6, "az"))
    },
}
#: The pressure [Pa] and temperature [°C] a FlySight 2's barometer measures: an ST LPS22HH (the sensor its firmware
#: talks to at I²C address 0xBA and checks by its WHO_AM_I value 0xB3: flysight/flysight-2-firmware, commit
#: 4be37d7b, FlySight/baro.c ``FS_Baro_Init``), whose range is 260 to 1260 hPa absolute, over -40 to 85 °C
#: (STMicroelectronics, LPS22HH datasheet, DocID030890). A ``$BARO`` value outside was not measured: its line is
#: dropped (:func:`read_sensor`), as a pressure of 0 (an infinite pressure altitude), a negative one (none) or one
#: in hPa labelled Pa would give a pressure altitude of nothing. The three shared FlySight 2 logs read 598 to
#: 1018 hPa and 22 to 30 °C.
BARO_LIMITS: dict[str, tuple[float, float]] = {"pressure": (26_000.0, 126_000.0), "temperature": (-40.0, 85.0)}
#: :data:`BARO_LIMITS` by the columns of the ``$BARO`` table read (time, pressure, temperature).
_BARO_BOUNDS: dict[int, tuple[str, float, float, str]] = {
    1: ("pressure", *BARO_LIMITS["pressure"], "Pa"),
    2: ("temperature", *BARO_LIMITS["temperature"], "°C"),
}


#: A ``$TIME`` line's GPS time of week [s] and week number: a time of week is less than a week, and week 10000 is in
#: 2171. A line outside was not the receiver's (1e308 s printed a note of 309 digits): it is dropped.
_TIME_BOUNDS: dict[int, tuple[str, float, float, str]] = {
    1: ("tow", 0.0, SECONDS_PER_WEEK, "s"),
    2: ("week", 0.0, 10_000.0, "-"),
}


#: The median specific force [g] a whole sensor log may read: an accelerometer reads 1 g at rest, in the aircraft,
#: at terminal speed and under a steady canopy (the three shared FlySight 2 logs: 1.019 to 1.024 g). Outside, its
#: unit is not the one read: an IMU in m/s² labelled g gave an opening of 22 g, one in g labelled m/s² 0.40 g.
SPECIFIC_FORCE_MEDIAN = (0.7, 1.4)


def _check_specific_force(force: np.ndarray, where: str) -> None:
    """Refuse an IMU whose median specific force (`force`, [g] as read) no accelerometer reads (:data:`SPECIFIC_FORCE_MEDIAN`).

    Raises
    ------
    ParameterError
        ``"sensor"``, with the median and the unit its values look in.
    """
    magnitude = np.linalg.norm(force, axis=1)
    median = float(np.median(magnitude[np.isfinite(magnitude)])) if np.isfinite(magnitude).any() else math.nan
    low, high = SPECIFIC_FORCE_MEDIAN
    if not math.isfinite(median) or low <= median <= high:
        return
    if low <= median / STANDARD_GRAVITY <= high:
        looks = "they look in m/s², not g"
    elif low <= median * STANDARD_GRAVITY <= high:
        looks = "they look in g, not m/s²"
    else:
        looks = "no unit explains it"
    raise ParameterError(
        "sensor",
        f"{where}: its $IMU specific forces (ax, ay, az) read a median of {median:.3g} g as read, where an "
        f"accelerometer reads about 1 g at rest and in steady flight: {looks} (its $UNIT,IMU line, or the values)",
    )


def sensor_units() -> dict[str, dict[str, dict[str, float]]]:
    """The units a SENSOR.CSV's ``$UNIT`` line may give each column the reader uses, by record type.

    Each as its size in the unit the reader takes: the barometer's pressure
    in Pa (the firmware's unit; hPa and mbar, in any of the spellings of
    :data:`paratrooper.weather.units.PRESSURE_UNITS`, are converted), its
    temperature in °C; the IMU's rates in deg/s (rad/s converted) and its
    specific forces in g (m/s² converted by the standard gravity, the
    firmware's g); times in seconds. An empty unit is the column's usual one.
    The clock's ``$UNIT`` line is not read.
    """
    # the package's one table of pressure units, the weather files'; imported here, so that reading a track
    # loads no weather code until a sensor log is read
    from paratrooper.weather.units import PRESSURE_UNITS

    rate = {"": 1.0, "deg/s": 1.0, "°/s": 1.0, "dps": 1.0, "rad/s": math.degrees(1.0)}
    force = {"": 1.0, "g": 1.0, "m/s^2": 1.0 / STANDARD_GRAVITY, "m/s2": 1.0 / STANDARD_GRAVITY}
    return {
        "BARO": {
            "time": UNITS["time"],
            "pressure": {"": 1.0, **PRESSURE_UNITS},
            "temperature": {"": 1.0, "deg c": 1.0, "°c": 1.0},
        },
        "IMU": {
            "time": UNITS["time"],
            **dict.fromkeys(("wx", "wy", "wz"), rate),
            **dict.fromkeys(("ax", "ay", "az"), force),
        },
    }


def _sensor_factors(
    kind: str,
    layout: _Layout,
    declared: dict[str, tuple[int, list[str]]],
    unit_lines: dict[str, tuple[int, list[str]]],
    where: str,
) -> tuple[dict[int, float], TrackNote | None]:
    """The factor to the reader's unit of each column of `kind`'s table (by its place in the table), and a note.

    By the record type's ``$UNIT`` line in `unit_lines` (:func:`_unit_factors`
    on :func:`sensor_units`); none without one.

    Raises
    ------
    ParameterError
        ``"sensor"`` if a column read is in a unit the reader does not know.
    """
    if kind not in unit_lines:
        return {}, None
    number, cells = unit_lines[kind]
    names = list(declared[kind][1]) if kind in declared else list(SENSOR_COLUMNS[kind])
    read = dict(zip(_SENSOR_READ[kind], layout.cells, strict=True))
    factors, note = _unit_factors(
        names, (cells, f"its $UNIT,{kind} line, line {number}"), where, read, sensor_units()[kind], "sensor"
    )
    return {k: factors[j] for k, j in enumerate(layout.cells) if j in factors}, note


@dataclass(frozen=True)
class _Layout:
    """Where the columns of one sensor record type are: its tag, its width, the cells read, in order, and what declares them."""

    tag: str
    width: int
    cells: tuple[int, ...]
    header: str


def _sensor_layout(kind: str, declared: dict[str, tuple[int, list[str]]], where: str) -> _Layout:
    """The layout of `kind`'s records: by its ``$COL`` line in `declared`, else :data:`SENSOR_COLUMNS`.

    Raises
    ------
    ParameterError
        ``"sensor"`` if its ``$COL`` line lacks a column of :data:`_SENSOR_READ`.
    """
    if kind not in declared:
        names, where_declared = list(SENSOR_COLUMNS[kind]), ""
        header = f"the firmware's $COL,{kind} line"
    else:
        number, names = declared[kind]
        where_declared = f" (line {number})"
        header = f"its $COL,{kind} line{where_declared}"
    lowered = [n.lower() for n in names]
    missing = [n for n in _SENSOR_READ[kind] if n not in lowered]
    if missing:
        raise ParameterError(
            "sensor",
            f"{where}: its $COL,{kind} line{where_declared} names no {missing[0]!r} column: "
            f"the reader reads {', '.join(_SENSOR_READ[kind])}",
        )
    return _Layout(f"${kind}", len(names), tuple(lowered.index(n) for n in _SENSOR_READ[kind]), header)


def _sensor_table(
    rows: list[tuple[int, str]],
    layout: _Layout,
    where: str,
    dropped: _Dropped,
    last: int,
    bounds: dict[int, tuple[str, float, float, str]] | None = None,
    factors: dict[int, float] | None = None,
) -> tuple[np.ndarray, list[TrackNote]]:
    """Sensor lines of one kind (line number, cells) as a float table of the cells `layout` reads, in time order.

    The lines are held to the width of their ``$COL`` line as a track's rows
    are to its header's (:func:`_table`): a short last line of the file
    (line `last`) is cut off, and noted; a line of another width anywhere
    else is dropped and counted in `dropped`. So is a line with a cell read
    that is not a finite number, and a line with a value outside `bounds`
    (the table's column: its name, the lowest and highest values its sensor
    records, and its unit), once a column of `factors` (the table's column:
    its factor to that unit) is converted.

    Returns
    -------
    (ndarray, list of TrackNote)
        The table, its rows in the order of their times (the first column),
        and the note on a cut-off last line.
    """
    tag, read = layout.tag, len(layout.cells)
    cells, numbers, notes = _table(
        [row for _, row in rows],
        [number for number, _ in rows],
        layout.width,
        dropped,
        header=layout.header,
        where=where,
        last=last,
    )
    if not cells:
        return np.empty((0, read)), notes
    table = _floats([row[j] for row in cells for j in layout.cells]).reshape(-1, read)
    finite = np.isfinite(table).all(axis=1)
    for i in np.flatnonzero(~finite):
        line = ",".join(cells[i])
        dropped.add(f"from {where}: a cell that is not a number", numbers[i], f"line {numbers[i]}: {tag},{line[:40]}")
    table, numbers = table[finite], [n for n, ok in zip(numbers, finite, strict=True) if ok]
    for j, factor in (factors or {}).items():
        table[:, j] *= factor
    table, numbers = _one_record_a_time(table, numbers, tag, where, dropped)
    if bounds:
        columns = list(bounds)
        low = table[:, columns] < np.array([bounds[j][1] for j in columns])
        high = table[:, columns] > np.array([bounds[j][2] for j in columns])
        beyond = (low | high).any(axis=1)
        for i in np.flatnonzero(beyond):
            j = columns[int(np.argmax((low | high)[i]))]
            name, lowest, highest, unit = bounds[j]
            allowed = f"beyond ±{highest:g}" if lowest == -highest else f"outside [{lowest:g}, {highest:g}]"
            dropped.add(
                f"from {where}: a value no logger can record",
                numbers[i],
                f"line {numbers[i]}: {tag} {name} {table[i, j]:g} {unit} is {allowed} {unit}",
            )
        table = table[~beyond]
    # a line's time is its sample's, wherever the line is: lines appended out of order are put in their place,
    # so that the log ends at its latest sample and its barometer can be interpolated
    return table[np.argsort(table[:, 0], kind="stable")], notes


def _one_record_a_time(
    table: np.ndarray, numbers: list[int], tag: str, where: str, dropped: _Dropped
) -> tuple[np.ndarray, list[int]]:
    """`table` (time first) with one record at each time: a repeat dropped, records that disagree all dropped.

    A sensor writes one record a sample: two at one time with other values
    (a file joined from two) cannot both be the sample, and which one is,
    nothing tells; both were kept, an opening's peak load read off either.
    """
    if table.shape[0] < 2:
        return table, numbers
    times, counts = np.unique(table[:, 0], return_counts=True)
    if not bool(np.any(counts > 1)):
        return table, numbers
    keep = np.ones(table.shape[0], dtype=bool)
    for t in times[counts > 1]:
        rows = np.flatnonzero(table[:, 0] == t)
        if bool(np.all(table[rows] == table[rows[0]])):
            keep[rows[1:]] = False
            for i in rows[1:]:
                dropped.add(f"from {where}: a record that repeats one before", numbers[i], f"line {numbers[i]}")
        else:
            keep[rows] = False
            for i in rows:
                dropped.add(
                    f"from {where}: records at one time that disagree",
                    numbers[i],
                    f"lines {', '.join(str(numbers[k]) for k in rows)}: {tag} at {t:.3f} s",
                )
    return table[keep], [n for n, k in zip(numbers, keep, strict=True) if k]


# -- writing ---------------------------------------------------------------------------------------------

_FS1_COLUMNS = "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,heading,cAcc,gpsFix,numSV"
_FS1_UNITS = ",(deg),(deg),(m),(m/s),(m/s),(m/s),(m),(m),(m/s),(deg),(deg),,"


def format_flysight(
    utc: np.ndarray,
    latitude: np.ndarray,
    longitude: np.ndarray,
    altitude: np.ndarray,
    vel_north: np.ndarray,
    vel_east: np.ndarray,
    vel_down: np.ndarray,
    h_acc: np.ndarray,
    v_acc: np.ndarray,
    s_acc: np.ndarray,
    satellites: np.ndarray,
    version: int = 1,
) -> str:
    """The text of a FlySight 1 CSV or FlySight 2 TRACK.CSV with these fixes.

    Parameters
    ----------
    utc : ndarray of datetime64
        Time of each fix (UTC).
    latitude, longitude : ndarray
        Position [deg].
    altitude : ndarray
        Altitude above mean sea level [m].
    vel_north, vel_east, vel_down : ndarray
        Velocity [m/s], `vel_down` positive down.
    h_acc, v_acc, s_acc : ndarray
        Accuracies [m], [m], [m/s].
    satellites : ndarray
        Satellites used.
    version : {1, 2}
        FlySight generation.

    Returns
    -------
    str
        The file's text, with the same number formats as the loggers write.
    """
    if version not in (1, 2):
        raise ParameterError("version", f"must be 1 or 2, got {version!r}")
    stamps = np.datetime_as_string(np.asarray(utc).astype("datetime64[ms]"), unit="ms").tolist()
    heading = compass(np.degrees(np.arctan2(vel_east, vel_north)))
    # Python numbers: formatting numpy's scalars one at a time was five times slower
    columns = [np.asarray(c, dtype=float).tolist() for c in (latitude, longitude, altitude, vel_north, vel_east)]
    columns += [np.asarray(c, dtype=float).tolist() for c in (vel_down, h_acc, v_acc, s_acc, heading)]
    fixes = zip(stamps, *columns, [int(n) for n in np.asarray(satellites).tolist()], strict=True)
    out = []
    if version == 1:
        out += [_FS1_COLUMNS, _FS1_UNITS]
        for stamp, lat, lon, alt, vn, ve, vd, ha, va, sa, track, sats in fixes:
            out.append(
                f"{stamp[:-1]}Z,{lat:.7f},{lon:.7f},{alt:.3f},{vn:.2f},{ve:.2f},{vd:.2f},{ha:.3f},{va:.3f},"
                f"{sa:.2f},{track:.5f},{1.0:.5f},3,{sats}"
            )
    else:
        out += [
            "$FLYS,1",
            "$VAR,FIRMWARE_VER,paratrooper",
            "$COL,GNSS,time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,numSV",
            "$UNIT,GNSS,,deg,deg,m,m/s,m/s,m/s,m,m,m/s,",
            "$DATA",
        ]
        for stamp, lat, lon, alt, vn, ve, vd, ha, va, sa, _, sats in fixes:
            out.append(
                f"$GNSS,{stamp}Z,{lat:.7f},{lon:.7f},{alt:.3f},{vn:.2f},{ve:.2f},{vd:.2f},{ha:.3f},{va:.3f},"
                f"{sa:.2f},{sats}"
            )
    return "\n".join(out) + "\n"


def write_flysight(path: str | Path, text: str) -> None:
    """Write a log's text (from :func:`format_flysight`) atomically: no partial file on failure."""
    write_output(path, lambda f: f.write(text), option="log")
