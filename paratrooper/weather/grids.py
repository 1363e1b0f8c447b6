"""Gridded weather files, NetCDF and GRIB, opened without loading and read over one point.

NetCDF (classic and NetCDF 4) is read with ``netCDF4`` alone, GRIB editions
1 and 2 with ``eccodes`` alone: a file's headers are read when it is opened
(:func:`open_grid`), and only the 2×2 box of grid points, the two times,
the one member and the levels the point needs are read from its data
(:meth:`Field.read`). A variable is what its CF ``standard_name`` says,
else what its name says (:data:`ROLES`: ECMWF's ``u v t z q``, NOAA's ``gh``
(geopotential height) and the CF names), and one whose name and standard
name say two fields is refused (:func:`netcdf_roles`). The coordinates of both layouts of
the Copernicus Climate Data Store (``time``/``level`` and
``valid_time``/``pressure_level``, with ``expver`` and ``number``) and of
files written by cfgrib (``isobaricInhPa``, ``time``/``step``/``valid_time``)
are recognised (:data:`LEVELS`, :data:`TIMES`, :data:`MEMBERS`; ERA5 beside
ERA5T on an ``expver`` dimension, the final ERA5 where both hold a value:
:func:`expver_order`), and a
level, latitude or longitude of any name by its CF ``standard_name`` or
``units`` (:data:`AXES`); a GRIB file's messages on the isobaric levels
``isobaricInhPa`` and ``isobaricInPa`` of a regular latitude-longitude or
regular Gaussian grid (:data:`GRIB_GRIDS`) are its fields.

Notes
-----
Neither xarray nor cfgrib is used: importing them (with pandas, and dask
when it is installed) costs a fresh process over a second of CPU, more than
reading the point (``scripts/benchmark_weather.py``). The CF conventions the
reader needs are few and are applied here: ``scale_factor``, ``add_offset``
and ``_FillValue`` (by netCDF4 itself), a time coordinate's ``"<unit> since
<date>"`` in the Gregorian calendar (:func:`cf_times`, the times within
:data:`READABLE_TIMES`), a level's pressure
units (:data:`paratrooper.weather.units.PRESSURE_UNITS`), and each field's ``units``, converted to the
profile's or refused (:mod:`paratrooper.weather.units`).

A GRIB file is checked message by message before eccodes decodes it
(:func:`grib_messages`): each message's length must fit the file, its
sections must follow each other to its end and it must end in ``7777``.
A message that fails is named with its number and byte offset, and eccodes,
which reports some damage only as lines on the standard error (and, through
cfgrib, crashed on some), is never given it. GRIB has no checksum: a changed
byte inside a section's values is a different value, found only if it makes
the message undecodable.

Bytes outside the messages (before the first, between two, after the last:
an error page or padding a download appended) are skipped, as eccodes skips
them, and said in one note (:func:`stray_bytes`); a word ``GRIB`` among them
must start a whole message, or the file is refused. Two messages of one
variable at one level, valid time, run and member (a concatenation that
repeated a download) are read once, with a note, if their values are the
same: the file says one thing twice. If their values differ the file
contradicts itself and is refused, naming both messages (:func:`repeats`).

The readers' libraries are the optional extra ``paratrooper[weather]`` and
are imported only here, when a file is opened.

References
----------
.. [1] Eaton, B. et al. (2023). *NetCDF Climate and Forecast (CF) Metadata
   Conventions*, version 1.11, §4.4 (time coordinate) and §8.1 (packed data).
.. [2] WMO (2019). *Manual on Codes*, WMO-No. 306, Volume I.2: FM 92 GRIB
   edition 2 (sections 0 to 8) and edition 1 (sections 0 to 5).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import tempfile
import threading
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.errors import WeatherError
from paratrooper.weather import units as unit
from paratrooper.weather.interpolate import as_ns, coordinate_fault, file_name, iso, missing_fault

#: The fields a profile uses, by role: the names (lower case) and CF standard names that hold them.
ROLES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "u": (("u", "ugrd", "uwnd", "u_component_of_wind"), ("eastward_wind",)),
    "v": (("v", "vgrd", "vwnd", "v_component_of_wind"), ("northward_wind",)),
    "t": (("t", "tmp", "temp", "air", "temperature"), ("air_temperature",)),
    "z": (("z", "geopotential"), ("geopotential",)),
    "gh": (("gh", "hgt", "geopotential_height"), ("geopotential_height",)),
    "q": (("q", "spfh", "shum", "specific_humidity"), ("specific_humidity",)),
}
#: Names of a pressure-level coordinate.
LEVELS = ("pressure_level", "level", "isobaricinhpa", "isobaricinpa", "plev", "lev", "pressure")
#: Names of the latitude and longitude coordinates.
LATITUDES = ("latitude", "lat")
LONGITUDES = ("longitude", "lon")
#: The coordinates of a field, by kind, as :data:`ROLES` finds the fields: their names (lower case), and the
#: CF standard names and units (lower case) that say what a coordinate of any name is (the CF conventions 1.11, §4.1 to §4.3).
AXES: dict[str, tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]] = {
    "pressure-level": (LEVELS, ("air_pressure",), ()),
    "latitude": (
        LATITUDES,
        ("latitude",),
        ("degrees_north", "degree_north", "degree_n", "degrees_n", "degreen", "degreesn"),
    ),
    "longitude": (
        LONGITUDES,
        ("longitude",),
        ("degrees_east", "degree_east", "degree_e", "degrees_e", "degreee", "degreese"),
    ),
}
#: Names of the time coordinate, the valid time first (a forecast's ``time`` is its start).
TIMES = ("valid_time", "time")
#: Names of an ensemble-member coordinate.
MEMBERS = ("number", "member", "realization", "ensemble")
#: ERA5's experiment versions (``expver``), the final first: ERA5 (1, ``'0001'``), then ERA5T (5, ``'0005'``),
#: the preliminary data of the last months, which ERA5 replaces when it is released (:func:`expver_order`).
EXPVERS = {1: "ERA5", 5: "ERA5T"}
#: GRIB level types that are pressure levels, with the factor of their ``level`` to Pa.
GRIB_LEVELS = {"isobaricInhPa": 100.0, "isobaricInPa": 1.0}
#: GRIB grids read: regular in latitude and longitude (``regular_ll``) or on Gaussian latitudes with every row
#: of the same longitudes (``regular_gg``); a reduced Gaussian grid (``reduced_gg``, rows of fewer points
#: toward the poles) and a rotated one are not, and are named when a file's fields are on one.
GRIB_GRIDS = ("regular_ll", "regular_gg")
#: CF time units, in microseconds.
_TIME_UNITS = {
    **dict.fromkeys(("days", "day", "d"), 86400 * 10**6),
    **dict.fromkeys(("hours", "hour", "hrs", "hr", "h"), 3600 * 10**6),
    **dict.fromkeys(("minutes", "minute", "mins", "min"), 60 * 10**6),
    **dict.fromkeys(("seconds", "second", "secs", "sec", "s"), 10**6),
}
#: The first and last whole second a ``datetime64[ns]`` holds, 1677-09-21T00:12:44 and 2262-04-11T23:47:16 UTC:
#: the times a weather file can be read at, since the reader's times are nanoseconds.
READABLE_TIMES: tuple[np.datetime64, np.datetime64] = (
    np.datetime64(-((2**63 - 1) // 10**9), "s"),
    np.datetime64((2**63 - 1) // 10**9, "s"),
)
#: What a message says of a time outside :data:`READABLE_TIMES`.
OUTSIDE_READABLE = (
    f"outside the times a weather file can be read at, {iso(READABLE_TIMES[0])} to {iso(READABLE_TIMES[1])}"
)
#: A CF time unit: ``<unit> since <date>[ <clock>][ <zone>]``.
_SINCE = re.compile(
    r"^\s*(?P<unit>\w+)\s+since\s+(?P<date>-?\d{1,4}-\d{1,2}-\d{1,2})"
    r"(?:[ T](?P<clock>\d{1,2}:\d{1,2}(?::\d{1,2}(?:\.\d*)?)?))?\s*(?P<zone>Z|UTC|[+-]\d{1,2}(?::?\d{2})?)?\s*$",
    re.IGNORECASE,
)
#: Calendars whose dates are numpy's (proleptic Gregorian; the Julian days before 1582 are not met in weather files).
_CALENDARS = ("", "standard", "gregorian", "proleptic_gregorian")

_EXTRA = "reading NetCDF and GRIB files needs the optional extra: pip install 'paratrooper[weather]'"


def _import(module: str) -> Any:
    try:
        if module == "netCDF4":
            import netCDF4

            return netCDF4
        import eccodes

        return eccodes
    except ImportError:
        raise WeatherError("weather", _EXTRA) from None


def _find(names: Any, wanted: tuple[str, ...]) -> str | None:
    lower = {str(n).lower(): str(n) for n in names}
    for w in wanted:
        if w in lower:
            return lower[w]
    return None


def role_of(name: str, *, standard: bool = False) -> str | None:
    """The role (a key of :data:`ROLES`) of a variable named `name` (or of GRIB short name `name`), or None.

    With `standard`, `name` is a CF ``standard_name`` and its role is that of :data:`ROLES`'s standard names.
    """
    key = str(name).strip().lower()
    column = 1 if standard else 0
    return next((role for role, names in ROLES.items() if key and key in names[column]), None)


def netcdf_roles(variables: Any, names: list[str], path: Path) -> dict[str, str]:
    """The role of each of a NetCDF file's variables `names` that has one: its CF ``standard_name``'s, else its name's.

    A variable's name (or its ``GRIB_shortName``) and its standard name say
    what it holds; a standard name of none of :data:`ROLES` (``x_wind``) leaves
    the name to decide. A name and a standard name that say two roles (a
    ``u`` whose standard name is ``northward_wind``) are a mislabelled file:
    the two winds have the same units and like values, so nothing in the file
    tells which of them is right, and the wrong reading mirrors the wind about
    the north-east line: a wind from θ is read from 90° − θ, off by
    ``|2θ − 90°|`` (152° for a wind from 301°).

    Raises
    ------
    WeatherError
        ``"weather"``, naming the file, the variable and the variable its standard name belongs to.
    """
    named = {n: role_of(n) or role_of(_attr(variables[n], "GRIB_shortName")) for n in names}
    standard = {n: role_of(_attr(variables[n], "standard_name"), standard=True) for n in names}
    for n in names:
        if named[n] is not None and standard[n] is not None and named[n] != standard[n]:
            raise WeatherError("weather", _mislabelled(name=n, named=named, standard=standard, path=path))
    return {n: role for n in names if (role := standard[n] or named[n]) is not None}


def _mislabelled(*, name: str, named: dict[str, str | None], standard: dict[str, str | None], path: Path) -> str:
    """The refusal of the variable `name`, whose name says one role of `named` and its standard name another.

    It names the other variable of the two roles too: the one whose name says
    the role `name`'s standard name says, else the one whose standard name
    says the role `name`'s name says (the swapped pair, both named).
    """

    def said(n: str) -> str:
        label = "name" if role_of(n) else "GRIB_shortName"
        said_by = [(r, what) for r, what in ((named[n], label), (standard[n], "standard_name")) if r]
        if len({r for r, _ in said_by}) == 1:  # one role, by both or by one
            return f"{n!r} is {ROLES[said_by[0][0]][1][0]} by its " + " and its ".join(w for _, w in said_by)
        return f"{n!r} is " + " and ".join(f"{ROLES[r][1][0]} by its {what}" for r, what in said_by)

    others = [n for n in named if n != name]
    other = next((n for n in others if named[n] == standard[name]), None) or next(
        (n for n in others if standard[n] == named[name]), None
    )
    partner = "" if other is None else f", and {said(other)}"
    return (
        f"{file_name(path)}: {said(name)}{partner}: which variable holds which is not known, so the file is not "
        "read; correct the variables' names or their standard_name attributes"
    )


@dataclass(frozen=True)
class Box:
    """The grid points around a point and the times around a time, with their weights."""

    lat_index: tuple[int, ...]
    lat_weights: tuple[float, ...]
    lon_index: tuple[int, ...]
    lon_weights: tuple[float, ...]
    times: tuple[np.datetime64, ...]
    time_weights: tuple[float, ...]
    member: int | None


@dataclass(frozen=True)
class Field:
    """One variable of a file on pressure levels: its grid, levels, times and members, and how to read it.

    Attributes
    ----------
    role : str
        What it holds (a key of :data:`ROLES`).
    name : str
        Its name in the file.
    lats, lons : numpy.ndarray
        The grid's latitudes and longitudes [deg], in the file's order.
    pressure : numpy.ndarray
        The levels' pressures [Pa], in the file's order.
    valid : numpy.ndarray
        Every valid time the field holds, ``datetime64[ns]``, once for each
        forecast run that holds it (so a time held by two runs is there twice).
    members : tuple of int
        Its ensemble members; empty without a member dimension.
    scalar_member : int or None
        The member number of a file of one member that says which (ERA5's ``number`` 0).
    reader : callable
        ``reader(box, levels) -> array (time, level, lat, lon)``: the values at
        the box's times and grid points and the levels (indices into `pressure`),
        in the role's unit (:data:`paratrooper.weather.units.ROLE_UNITS`).
    units : str
        The units the file states for it ("" if none, or a GRIB field's, whose parameter fixes them).
    holes : dict
        The levels' pressures [Pa] it lacks, by ``(valid time, member)``,
        where it lacks some of its levels at a time the file's fields hold
        (a GRIB message missing; :func:`field_holes`). Empty for a NetCDF
        variable, which holds every level at each of its times.
    """

    role: str
    name: str
    lats: np.ndarray = field(repr=False)
    lons: np.ndarray = field(repr=False)
    pressure: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    members: tuple[int, ...]
    scalar_member: int | None
    reader: Callable[[Box, list[int]], np.ndarray] = field(repr=False)
    units: str = ""
    holes: dict[tuple[Any, int], tuple[float, ...]] = field(default_factory=dict, repr=False)

    def times(self) -> np.ndarray:
        """Its valid times, ``datetime64[ns]`` (a time of several runs once for each)."""
        return self.valid

    def read(self, box: Box, levels: list[int]) -> np.ndarray:
        """The field on the box, an array (time, level, lat, lon): only the box, the times, the member and `levels` are read."""
        return np.asarray(self.reader(box, levels), dtype=float)

    def missing(self) -> list[str]:
        """Each of its :attr:`holes` as a message names it (:func:`absent`), in the order of time and member."""
        return [absent(self, when, member, self.holes[(when, member)]) for when, member in sorted(self.holes)]


def field_holes(held: dict[tuple[Any, ...], Any], times: list[Any]) -> dict[tuple[Any, int], tuple[float, ...]]:
    """The levels [Pa] a field lacks at each of `times` and each of its members where it lacks some (:attr:`Field.holes`).

    `held` is keyed by ``(valid time, member, pressure [Pa])``, one key for
    each level a field holds at a time for a member; `times` are the valid
    times any of the file's fields hold. A field's levels and members are
    those it holds at any time: a GRIB file's ``v`` that has no message at
    18 UTC, where its ``u`` and its own other times have them, lacks every
    level then.
    """
    levels = sorted({k[2] for k in held}, reverse=True)
    members = sorted({k[1] for k in held})
    holes: dict[tuple[Any, int], tuple[float, ...]] = {}
    for when in times:
        for member in members:
            lacking = tuple(p for p in levels if (when, member, p) not in held)
            if lacking:
                holes[(when, member)] = lacking
    return holes


def absent(f: Field, when: Any, member: int, lacking: tuple[float, ...]) -> str:
    """What the field `f` lacks at `when` for `member`, the levels `lacking` [Pa]: ``'v' at 1000, 850 hPa at 2017-10-18T18:00:00Z``.

    The member is named for a field of several; all a field's levels, or many, are counted rather than listed.
    """
    of = f" of member {member}" if f.members else ""
    many = len(lacking) > 4
    hpa = [f"{p / 100.0:g}" for p in lacking]
    where = f"{hpa[0]} to {hpa[-1]} hPa" if many else f"{', '.join(hpa)} hPa"
    if len(lacking) == len(f.pressure):
        levels = f"any of its {len(lacking)} levels ({where})"
    elif many:
        levels = f"{len(lacking)} of its {len(f.pressure)} levels ({where})"
    else:
        levels = where
    return f"{f.name!r}{of} at {levels} at {iso(when)}"


def no_field(path: Path, what: str) -> WeatherError:
    """The refusal of a time whose profile needs a field the file lacks, `what` (:func:`absent`).

    ``"time"``: the time asked for is read from the file's times around it, one of which lacks the field;
    another time, read from times that hold every field, is read.
    """
    return WeatherError(
        "time",
        f"{file_name(path)} has no {what}, which the weather at this time is read from: give a time whose file "
        "times around it hold every field (the file's description lists the fields missing)",
    )


@dataclass
class GridFile:
    """An open gridded file: its fields by role, and what the reader noticed.

    `unread` says, for each variable of a role that is not a field, why:
    the coordinate its dimensions lack, or the GRIB grid that is not read
    (for a message of a file whose fields are missing).
    """

    path: Path
    format: str
    fields: dict[str, Field]
    variables: tuple[str, ...]
    notes: list[str]
    closers: list[Callable[[], None]]
    unread: tuple[str, ...] = ()

    def close(self) -> None:
        for close in self.closers:
            with contextlib.suppress(Exception):
                close()
        self.closers.clear()


# --- the standard error of the C libraries ----------------------------------------------------------

_STDERR_LOCK = threading.RLock()


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """Python warnings, and the lines eccodes writes to the C standard error, held back while a file is read.

    The standard error (file descriptor 2) is sent to a temporary file and
    put back after; whatever else was written there meanwhile (not a line
    of eccodes') is written to it then, so nothing of anyone else's is lost
    and the process is left as it was.
    """
    with _STDERR_LOCK, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            saved = os.dup(2)
        except OSError:  # no standard error to hold back
            yield
            return
        with tempfile.TemporaryFile() as held:
            try:
                os.dup2(held.fileno(), 2)
                yield
            finally:
                os.dup2(saved, 2)
                os.close(saved)
                held.seek(0)
                text = held.read()
                others = b"".join(
                    line for line in text.splitlines(keepends=True) if not line.lstrip().startswith(b"ECCODES")
                )
                if others:
                    with contextlib.suppress(OSError):
                        os.write(2, others)


def _member_numbers(values: np.ndarray, name: str, path: Path) -> tuple[int, ...]:
    """A file's ensemble member numbers, each a whole number given once; else a WeatherError naming the variable.

    A number given twice left one of its members never drawn (the file said 3 members, 2 were used), and
    0.5, 1.5, 2.5 were read as 0, 1, 2.
    """
    if not np.all(np.isfinite(values)) or not np.all(values == np.round(values)):
        raise WeatherError(
            "weather", f"{file_name(path)}: {name!r} numbers its members {_list(values)}: whole numbers only"
        )
    numbers = tuple(int(v) for v in values)
    twice = sorted({n for n in numbers if numbers.count(n) > 1})
    if twice:
        raise WeatherError(
            "weather",
            f"{file_name(path)}: {name!r} gives the member number {twice[0]} more than once: number each once",
        )
    return numbers


def expver_order(held: Any, size: int, path: Path) -> tuple[int, ...]:
    """The slices of an ``expver`` dimension of `size`, by index, in the order their values are taken.

    `held` is the file's ``expver`` variable (None if it has none). ERA5
    and ERA5T side by side (the CDS's files across the date where ERA5 ends)
    hold each time in one slice, NaN in the other; where both hold a value
    the final ERA5's is read (:data:`EXPVERS`): ERA5T is the preliminary
    release, replaced by ERA5 when that comes out, and what a user of ERA5
    wants is the final data. The reader takes, at each value, the first
    slice in this order that has one. A dimension of one slice is read
    whatever its code.

    Raises
    ------
    WeatherError
        ``"weather"``, naming the file and its codes, for several slices
        without an ``expver`` variable, or whose codes are not each one of
        :data:`EXPVERS` given once: which is the final data the file does not say.
    """
    if size <= 1:
        return tuple(range(size))
    name = file_name(path)
    known = " and ".join(f"{code:04d} ({what})" for code, what in EXPVERS.items())
    if held is None:
        raise WeatherError(
            "weather",
            f"{name}: its dimension 'expver' has {size} slices and no 'expver' variable to say which is "
            f"ERA5: the reader takes {known}",
        )
    raw = held[...]
    missing = bool(np.ma.getmaskarray(raw).any()) if np.ma.isMaskedArray(raw) else False
    raw = np.asarray(np.ma.getdata(raw))
    if raw.dtype.kind == "S" and raw.ndim == 2:  # characters, one row a code, without an _Encoding
        raw = np.array([b"".join(row).decode("ascii", "replace") for row in raw])
    shown = [v.decode("ascii", "replace") if isinstance(v, bytes) else str(v) for v in raw.ravel()]
    codes: list[int | None] = []
    for v, text in zip(raw.ravel(), shown, strict=True):
        if raw.dtype.kind in "iuf":
            codes.append(int(v) if np.isfinite(v) and v == int(v) else None)
        else:
            codes.append(int(text.strip()) if text.strip().isdigit() else None)
    if missing or len(codes) != size or any(c not in EXPVERS for c in codes) or len(set(codes)) != size:
        quoted = raw.dtype.kind not in "iuf"
        listed = "missing values" if missing else ", ".join(repr(t) if quoted else t for t in shown)
        raise WeatherError(
            "weather",
            f"{name}: its 'expver' holds {listed} side by side, and which is the final data it does not say: "
            f"the reader takes {known}, each once",
        )
    rank = {code: k for k, code in enumerate(EXPVERS)}
    return tuple(sorted(range(size), key=lambda i: rank.get(codes[i] or 0, len(rank))))


def _list(values: np.ndarray) -> str:
    shown = ", ".join(f"{v:g}" for v in values[:6])
    return shown + (", ..." if values.size > 6 else "")


def open_grid(path: Path, format: str) -> GridFile:
    """Open a NetCDF (`format` ``"netcdf"``) or GRIB (``"grib"``) file: its headers, not its data.

    Raises
    ------
    WeatherError
        ``"weather"``: the extra is missing, the file is unreadable,
        truncated or corrupted, or it holds no variables.
    """
    if format == "netcdf":
        return _open_netcdf(path)
    return _open_grib(path)


def _unreadable(path: Path, shown: str, exc: BaseException) -> WeatherError:
    from paratrooper.errors import machine_fault

    fault = machine_fault(exc)
    if fault is not None:  # no usable temporary folder (ulimit -f 0) was "truncated or corrupted"
        raise fault from None
    what = " ".join(str(exc).split())[:160] or type(exc).__name__
    return WeatherError(
        "weather", f"cannot read {file_name(path)} as {shown}, it may be truncated or corrupted: {what}"
    )


# --- NetCDF --------------------------------------------------------------------------------------------


def cf_times(values: Any, units: str, calendar: str = "") -> np.ndarray:
    """CF time values (``hours since 1900-01-01 00:00:00.0``) as ``datetime64[ns]``, NaT where a value is not finite.

    Raises
    ------
    ValueError
        For units that are not ``<unit> since <date>``, a calendar other
        than the Gregorian, or a time outside :data:`READABLE_TIMES`.
    """
    if str(calendar).strip().lower() not in _CALENDARS:
        raise ValueError(f"its times are in the {calendar!r} calendar; only the Gregorian is read")
    match = _SINCE.match(str(units))
    if match is None or match.group("unit").lower() not in _TIME_UNITS:
        raise ValueError(f"its time units {units!r} are not '<days|hours|minutes|seconds> since <date>'")
    year, month, day = (int(v) for v in match.group("date").split("-"))
    hour, minute, second = [*(match.group("clock") or "0:0").split(":"), "0"][:3]
    # in microseconds, which hold any date a unit can name: a reference date of year 1 in nanoseconds wraps round
    reference = np.datetime64(f"{year:04d}-{month:02d}-{day:02d}T{int(hour):02d}:{int(minute):02d}", "us")
    reference = reference + np.timedelta64(round(float(second) * 1e6), "us")
    zone = match.group("zone") or ""
    if zone[:1] in "+-" and zone:
        sign = 1 if zone[0] == "+" else -1
        digits = zone[1:].replace(":", "")
        reference = reference - sign * np.timedelta64(int(digits[:2]) * 60 + int(digits[2:4] or 0), "m")
    step = _TIME_UNITS[match.group("unit").lower()]
    numbers = np.asarray(values, dtype=float)
    finite = np.isfinite(numbers)
    # each time in seconds as a float, to find a time nanoseconds cannot hold before the cast, which would
    # wrap it round to another year or to NaT without a word
    seconds = reference.astype(np.int64) / 1e6 + numbers * (step / 1e6)
    first, last = (t.astype(np.int64) for t in READABLE_TIMES)
    outside = np.flatnonzero(finite & ((seconds < first) | (seconds > last)))
    if outside.size:
        k = int(outside[0])
        index = str(tuple(int(i) for i in np.unravel_index(k, numbers.shape))) if numbers.ndim > 1 else str(k)
        # a date numpy's seconds can write (any year to about 290 billion), else only the value
        when = iso(np.datetime64(round(float(seconds.flat[k])), "s")) if abs(seconds.flat[k]) < 2**62 else None
        raise ValueError(
            f"its times in {units!r} are {OUTSIDE_READABLE}: its {numbers.flat[k]:.10g} at index {index} is "
            + (when or "beyond any date")
        )
    offsets = np.round(np.where(finite, numbers, 0.0) * step).astype(np.int64).astype("timedelta64[us]")
    moments = (reference + offsets).astype("datetime64[ns]")
    moments[~finite] = np.datetime64("NaT")
    return moments


def _check_classic_length(path: Path) -> None:
    """Refuse a classic (NetCDF 3) file shorter than its header says.

    The netCDF library reads the data of a truncated classic file as zeros,
    without an error; its header gives where each variable's data begins and
    how long it is, so the length the file must have is known before any
    value is read. An HDF5 (NetCDF 4) file is checked by its own library.

    References
    ----------
    .. [1] Unidata. *The NetCDF Classic and 64-bit Offset Formats*, and
       *CDF-5 file format specification* (the header grammar).
    """
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        head = bytearray(f.read(_HEADER_CHUNK))
        if head[:3] != b"CDF" or len(head) < 8:
            return
        _parse_classic_header(path, f, head, size)


def _parse_classic_header(path: Path, f: Any, head: bytearray, size: int) -> None:
    """:func:`_check_classic_length`'s reading of the header of the open file `f`, whose first bytes are `head`.

    The header is read a chunk at a time as its grammar asks: a long
    ``history`` attribute (one line per command that made the file) or many
    variables make a header of megabytes, and one read of a fixed length
    called a whole file truncated.
    """
    version = head[3]
    wide = version == 5  # CDF-5: 8-byte counts
    offset_size = 4 if version == 1 else 8
    pos = 4

    def number(width: int) -> int:
        nonlocal pos
        if pos + width > len(head):
            if pos + width > size:
                raise _Truncated
            head.extend(f.read(max(pos + width - len(head), _HEADER_CHUNK)))
            if pos + width > len(head):  # shorter than it said (a file being written)
                raise _Truncated
        value = int.from_bytes(head[pos : pos + width], "big")
        pos += width
        return value

    def count() -> int:
        return number(8 if wide else 4)

    def skip(length: int) -> None:
        nonlocal pos
        pos += (length + 3) // 4 * 4  # padded to 4 bytes

    def name() -> None:
        skip(count())

    def attributes() -> None:
        number(4)  # NC_ATTRIBUTE or ABSENT
        for _ in range(count()):
            name()
            kind = number(4)
            skip(count() * _NC_SIZES.get(kind, 1))

    try:
        records = count()
        number(4)  # NC_DIMENSION or ABSENT
        lengths = []
        for _ in range(count()):
            name()
            lengths.append(count())
        attributes()
        number(4)  # NC_VARIABLE or ABSENT
        ends, record_sizes = [], []
        for _ in range(count()):
            name()
            dims = [count() for _ in range(count())]
            attributes()
            kind = number(4)
            vsize = count() if wide else number(4)
            begin = number(offset_size)
            record_variable = bool(dims) and lengths[dims[0]] == 0
            # its data's own bytes, without the padding to 4 that vsize holds: a file may end right after them,
            # and the bytes of a size that needs none were let go when the padding was allowed for (1 to 3 of
            # real data cut and read as data)
            shape = [lengths[d] for d in (dims[1:] if record_variable else dims)]
            data = math.prod(shape) * _NC_SIZES.get(kind, 1)
            if record_variable:
                record_sizes.append(vsize)
            ends.append((begin, data, record_variable))
    except (_Truncated, IndexError):
        raise WeatherError(
            "weather", f"{file_name(path)} is truncated or corrupted: its NetCDF header is incomplete"
        ) from None
    record = sum(record_sizes)
    if records == (1 << (64 if wide else 32)) - 1 and record_sizes:
        # written as a stream, its record count left unknown: the netCDF library took the count as 4294967295 records
        # and allocated them (2.5 GB and growing, deaf to SIGTERM, until killed)
        raise WeatherError(
            "weather",
            f"{file_name(path)} is a NetCDF file written as a stream, its record count not known: write it again "
            "with its count (nccopy FILE COPY)",
        )
    need = (
        max(
            (begin + (max(records - 1, 0) * record if is_record else 0) + (data if records or not is_record else 0))
            for begin, data, is_record in ends
        )
        if ends
        else 0
    )
    if size < need:
        raise WeatherError(
            # the header is whole: it is the data it places that runs past the end
            "weather",
            f"{file_name(path)} is truncated: its NetCDF header places data up to byte {need}, the file has {size}",
        )


#: Sizes [bytes] of the classic NetCDF types, by their code (NC_BYTE, NC_CHAR, NC_SHORT, NC_INT,
#: NC_FLOAT, NC_DOUBLE, and CDF-5's NC_UBYTE, NC_USHORT, NC_UINT, NC_INT64, NC_UINT64).
_NC_SIZES = {1: 1, 2: 1, 3: 2, 4: 4, 5: 4, 6: 8, 7: 1, 8: 2, 9: 4, 10: 8, 11: 8}
#: Bytes of a classic NetCDF header read at a time to check the file's length.
_HEADER_CHUNK = 1 << 16


class _Truncated(Exception):
    """The header ends before its grammar does."""


def _numbers(values: Any) -> np.ndarray:
    """A netCDF4 read (masked where ``_FillValue``) as floats, NaN where masked."""
    return np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)


def _attr(var: Any, key: str) -> str:
    try:
        return str(var.getncattr(key))
    except (AttributeError, KeyError):
        return ""


def _open_netcdf(path: Path) -> GridFile:
    nc4 = _import("netCDF4")
    _check_classic_length(path)
    opened, close_name = _utf8_name(path)
    try:
        with quiet():
            ds = nc4.Dataset(opened, "r")
    except Exception as exc:
        close_name()
        raise _unreadable(path, "NetCDF", exc) from None

    def close() -> None:
        ds.close()
        close_name()

    try:
        with quiet():
            fields, notes, names, unread = _netcdf_fields(ds, path)
    except WeatherError:
        close()
        raise
    except Exception as exc:
        close()
        raise _unreadable(path, "NetCDF", exc) from None
    if not names:
        close()
        raise WeatherError("weather", f"{file_name(path)} holds no variables")
    return GridFile(path, "netcdf", fields, tuple(names), notes, [close], tuple(unread))


def _utf8_name(path: Path) -> tuple[str, Callable[[], None]]:
    """A name of `path` the NetCDF library can open, and what closes it when the file is closed.

    The library takes its names as UTF-8, and a name the file system could not decode (a Latin-1 ``é``) was
    "truncated or corrupted": such a file is opened by its descriptor's name (``/proc/self/fd/N``).
    """
    text = str(path)
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        descriptor = Path("/proc/self/fd")
        if descriptor.is_dir():
            fd = os.open(os.fsencode(text), os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
            return f"{descriptor}/{fd}", lambda: os.close(fd)
    return text, lambda: None


def _netcdf_fields(ds: Any, path: Path) -> tuple[dict[str, Field], list[str], list[str], list[str]]:
    variables = ds.variables
    coordinates = {name for name in variables if variables[name].dimensions == (name,)}
    names = [str(n) for n in variables if n not in coordinates and n not in ("expver", "number")]
    names = [n for n in names if variables[n].ndim > 0]
    fields: dict[str, Field] = {}
    notes: list[str] = []
    unread: list[str] = []
    roles = netcdf_roles(variables, names, path)
    for name, role in roles.items():
        f = _netcdf_field(ds, variables[name], name, role, path, notes, unread)
        if f is None:
            continue
        if f.role in fields:
            if len(f.pressure) <= len(fields[f.role].pressure):
                notes.append(f"{f.role}: a second variable {f.name!r} ignored, {fields[f.role].name!r} used")
                continue
            notes.append(f"{fields[f.role].role}: a second variable {fields[f.role].name!r} ignored, {f.name!r} used")
        fields[f.role] = f
    return fields, notes, names, unread


def _check_runs(stamps: np.ndarray, name: str, dims: tuple[str, ...], path: Path) -> None:
    """Refuse a valid time held twice in one forecast run.

    A file of several runs is a valid time of two dimensions, the run and
    the step (cfgrib's ``valid_time(time, step)``): a time there is held
    once by each run that reaches it, and the latest run's is read. Within
    one run, and in a time coordinate of one dimension (analyses, or one
    run's steps), each time is one field: a time held twice is two fields
    for one time, and which of them is the weather the file does not say.
    """
    runs = stamps.reshape(stamps.shape[0], -1) if stamps.ndim > 1 else stamps.reshape(1, -1)
    for r, run in enumerate(runs):
        held = run[~np.isnat(run)]
        times, counts = np.unique(held, return_counts=True)
        if not (counts > 1).any():
            continue
        twice = times[int(np.argmax(counts > 1))]
        first, second = (int(i) for i in np.nonzero(run == twice)[0][:2])
        where = (
            f"at indices {first} and {second}"
            if stamps.ndim == 1
            else f"at indices {first} and {second} of its {dims[-1]!r} in one run (index {r} of its {dims[0]!r})"
        )
        raise WeatherError(
            "weather",
            f"{file_name(path)}: its time coordinate {name!r} repeats "
            f"{iso(twice)} {where}: a time is held once "
            + ("in the file (it is not several runs of a forecast)" if stamps.ndim == 1 else "in each run"),
        )


def _axis(variables: Any, dims: list[str], kind: str) -> str | None:
    """The dimension among `dims` that is the field's coordinate of `kind` (a key of :data:`AXES`), or None.

    A dimension is found by its name, else by its coordinate variable's
    ``standard_name`` or ``units``, as CF says a coordinate of any name is
    found; `variables` are the file's.
    """
    names, standard, units = AXES[kind]
    found = _find(dims, names)
    if found is not None:
        return found
    for d in dims:
        if d in variables and (
            _attr(variables[d], "standard_name").strip().lower() in standard
            or _attr(variables[d], "units").strip().lower() in units
        ):
            return d
    return None


def _netcdf_field(
    ds: Any, var: Any, name: str, role: str, path: Path, notes: list[str], unread: list[str]
) -> Field | None:
    """The variable `name` of the role `role` (:func:`netcdf_roles`) as a field; None if it lacks a coordinate (said in `unread`)."""
    dims = [str(d) for d in var.dimensions]
    variables = ds.variables
    axes = {kind: _axis(variables, dims, kind) for kind in AXES}
    lacking = next((kind for kind, d in axes.items() if d is None or d not in variables), None)
    if lacking is not None:
        d = axes[lacking]
        on = f"{name!r} is on ({', '.join(dims)})"
        unread.append(
            f"{on}, none of them a {lacking} coordinate"
            if d is None
            else f"{on}, and its {lacking} dimension {d!r} has no coordinate variable"
        )
        return None
    level, lat, lon = (str(axes[kind]) for kind in AXES)  # each found, just checked
    # checked as read, masked where missing, so that a missing value is named as the file holds it
    read = {kind: variables[d][:] for kind, d in (("level", level), ("latitude", lat), ("longitude", lon))}
    for kind, coordinate, period in (("level", level, None), ("latitude", lat, None), ("longitude", lon, 360.0)):
        fault = coordinate_fault(read[kind], period=period)
        if fault is not None:
            raise WeatherError("weather", f"{file_name(path)}: its {kind} coordinate {coordinate!r} {fault}")
    levels, lats, lons = (_numbers(read[kind]) for kind in ("level", "latitude", "longitude"))
    factor = unit.pressure_factor(level, levels, _attr(variables[level], "units"), file_name(path))
    stated = _attr(var, "units")
    scale, offset, note = unit.field_units(role, stated, name, file_name(path))
    if note is not None:
        notes.append(note)
    # the valid time: a coordinate variable whose dimensions are all the field's own
    time_name = next(
        (t for t in TIMES if t in variables and set(variables[t].dimensions) <= set(dims) and variables[t].ndim),
        None,
    )
    if time_name is None:
        time_dims: tuple[str, ...] = ()
        valid = np.array([np.datetime64("NaT", "ns")])
        stamps = valid.reshape(())
    else:
        tvar = variables[time_name]
        held = tvar[:]
        # a missing time is refused as a missing level is: dropped, it was read as "times of several runs"
        fault = missing_fault(held)
        if fault is not None:
            raise WeatherError("weather", f"{file_name(path)}: its time coordinate {time_name!r} {fault}")
        try:
            stamps = cf_times(_numbers(held), _attr(tvar, "units"), _attr(tvar, "calendar"))
        except ValueError as exc:
            raise WeatherError("weather", f"{file_name(path)}: {time_name!r}: {exc}") from None
        time_dims = tuple(str(d) for d in tvar.dimensions)
        _check_runs(stamps, time_name, time_dims, path)
        valid = stamps.ravel()
    member = _find(dims, MEMBERS)
    members: tuple[int, ...] = ()
    if member is not None:
        members = (
            _member_numbers(np.atleast_1d(_numbers(variables[member][:])), member, path)
            if member in variables
            else tuple(range(ds.dimensions[member].size))
        )
    scalar = None
    for key in ("number", "realization", "member"):
        if key in variables and variables[key].ndim == 0:
            scalar = int(np.asarray(variables[key][...]))
            break
    shape = dict(zip(dims, var.shape, strict=True))
    versions = expver_order(variables.get("expver"), shape["expver"], path) if "expver" in dims else ()
    if len(versions) > 1:
        note = (
            "expver: the file holds ERA5 and ERA5T side by side; each value is read from the one that has it, "
            "from the final ERA5 where both do"
        )
        if note not in notes:
            notes.append(note)

    def reader(box: Box, wanted: list[int]) -> np.ndarray:
        out = []
        for when in box.times:
            index: dict[str, Any] = {}
            if time_dims:
                hits = np.argwhere(stamps == as_ns(when))
                if hits.size == 0:
                    raise no_field(path, f"{name!r} at {iso(when)}")
                # forecasts of several runs hold a valid time more than once: the latest run's (its last index)
                index.update(zip(time_dims, (int(i) for i in hits[-1]), strict=True))
            if member is not None:
                index[member] = members.index(int(box.member)) if box.member is not None else 0
            for d in dims:
                if d in index or d in (level, lat, lon) or d == "expver":
                    continue
                if shape[d] > 1:
                    raise WeatherError("weather", f"{name!r} has dimensions {d} the reader does not know")
                index[d] = 0
            # integer lists in increasing order (what netCDF4 reads), then put back in the box's order
            pick = {level: list(wanted), lat: list(box.lat_index), lon: list(box.lon_index)}
            key: list[Any] = []
            for d in dims:
                if d in pick:
                    key.append(sorted(set(pick[d])))
                elif d == "expver":
                    key.append(slice(None))
                else:
                    key.append(index[d])
            values = _numbers(var[tuple(key)])
            kept = [d for d, k in zip(dims, key, strict=True) if not isinstance(k, int)]
            if "expver" in kept:
                # ERA5 and ERA5T side by side: at each value the first slice of expver_order that has one
                layers = np.moveaxis(values, kept.index("expver"), 0)[list(versions)]
                first = layers[0].copy()
                for layer in layers[1:]:
                    first = np.where(np.isnan(first), layer, first)
                values = first
                kept.remove("expver")
            values = np.transpose(values, [kept.index(level), kept.index(lat), kept.index(lon)])
            order = [
                [sorted(set(pick[d])).index(i) for i in pick[d]] for d in (level, lat, lon)
            ]  # the sorted reads back in the asked order
            out.append(values[np.ix_(*order)])
        return np.stack(out)

    def converted(box: Box, wanted: list[int]) -> np.ndarray:
        values = reader(box, wanted)
        # the file's units to the role's; exact for a factor of 1 and no offset (the file's own numbers)
        return values if scale == 1.0 and offset == 0.0 else values * scale + offset

    return Field(role, name, lats, lons, levels * factor, valid, members, scalar, converted, stated.strip())


# --- GRIB ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Message:
    """Where a GRIB message lies in its file."""

    number: int
    offset: int
    length: int
    edition: int


def grib_messages(path: Path) -> list[Message]:
    """The messages of a GRIB file, each checked for its structure (module Notes).

    The bytes between them are skipped, as eccodes skips them
    (:func:`stray_bytes` says how many); a ``GRIB`` among them starts a
    message, which must be whole.

    Raises
    ------
    WeatherError
        ``"weather"`` for a file with no message, a message that runs past
        the file's end (truncated), or one whose sections do not add up to
        its length or that does not end in ``7777`` (corrupted).
    """
    name = file_name(path)
    out: list[Message] = []
    with open(path, "rb") as f:
        size = f.seek(0, 2)
        pos = 0
        while pos < size:
            f.seek(pos)
            chunk = f.read(1 << 16)
            start = chunk.find(b"GRIB")
            if start < 0:
                if len(chunk) < (1 << 16):
                    break  # what follows the last message (padding) is not read
                pos += len(chunk) - 3
                continue
            pos += start
            f.seek(pos)
            head = f.read(16)
            k = len(out) + 1
            where = f"its GRIB message {k} at byte {pos}"
            edition = head[7] if len(head) >= 8 else None
            if edition not in (1, 2) and len(head) >= 8:
                # "GRIB" in an error page's text ('Your GRIB request failed'), no message: stray bytes, which
                # stray_bytes notes, as ecCodes skips them
                pos += 4
                continue
            if len(head) < 8 or (head[7] == 2 and len(head) < 16):
                raise WeatherError("weather", f"{name} is truncated: {where} ends in its first section")
            if edition == 1:
                length = int.from_bytes(head[4:7], "big")
            elif edition == 2:
                length = int.from_bytes(head[8:16], "big")
            # a message holds at least its indicator (8 or 16 bytes) and its end, 7777: a length of 0 to 3 was
            # read back from before the message's start (an OSError of a negative seek)
            least = (8 if edition == 1 else 16) + 4
            if length < least:
                raise WeatherError(
                    "weather",
                    f"{name} is corrupted: {where} says it is {length} bytes long, less than its indicator "
                    f"and its end ({least} bytes)",
                )
            if edition == 1:
                sections = _grib1_sections(f, pos, length)
            elif edition == 2:
                sections = _grib2_sections(f, pos, length, size)
            else:  # pragma: no cover - a head of 8 bytes or more has an edition 1 or 2 here
                raise WeatherError("weather", f"{name} is corrupted: {where} has edition {edition}, not 1 or 2")
            if pos + length > size:
                raise WeatherError(
                    "weather",
                    f"{name} is truncated: {where} is {length} bytes long, the file ends {size - pos} bytes after it starts",
                )
            f.seek(pos + length - 4)
            if f.read(4) != b"7777":
                raise WeatherError("weather", f"{name} is corrupted: {where} does not end in 7777")
            if sections is not None:
                raise WeatherError("weather", f"{name} is corrupted: {where}: {sections}")
            out.append(Message(k, pos, length, edition))
            pos += length
    if not out:
        raise WeatherError("weather", f"{name} is not a GRIB file: it holds no GRIB message")
    return out


def _grib2_sections(f: Any, start: int, length: int, size: int) -> str | None:
    """What is wrong with the sections of the edition-2 message at `start` (None if nothing)."""
    pos, last = start + 16, 0
    end = start + length - 4
    while pos < end:
        f.seek(pos)
        head = f.read(5)
        if len(head) < 5:
            return None  # truncated: said by the caller
        size_, number = int.from_bytes(head[:4], "big"), head[4]
        if not 1 <= number <= 7 or (number <= last and number != 2 and not (last == 7 and number in (2, 3, 4))):
            return f"section {number} at byte {pos} follows section {last}"
        if size_ < 5 or pos + size_ > end:
            return f"section {number} at byte {pos} is {size_} bytes long, past the message's end"
        pos, last = pos + size_, number
    return None if pos == end and last == 7 else "its sections stop before section 7"


def _grib1_sections(f: Any, start: int, length: int) -> str | None:
    """What is wrong with the sections of the edition-1 message at `start` (None if nothing)."""
    if length & 0x800000:  # ECMWF's coding of messages over 8 MB: the lengths are scaled; eccodes checks them
        return None
    f.seek(start + 8)
    head = f.read(8)
    if len(head) < 8:
        return None
    pos = start + 8
    present = [True, bool(head[7] & 0x80), bool(head[7] & 0x40), True]  # sections 1, 2 (grid), 3 (bitmap), 4
    for number, there in zip((1, 2, 3, 4), present, strict=True):
        if not there:
            continue
        f.seek(pos)
        size_ = int.from_bytes(f.read(3), "big")
        if size_ < 3 or pos + size_ > start + length - 4:
            return f"section {number} at byte {pos} is {size_} bytes long, past the message's end"
        pos += size_
    return None if pos == start + length - 4 else "its sections end before the message does"


#: The GRIB keys read from each message's header.
_KEYS = ("shortName", "typeOfLevel", "level", "validityDate", "validityTime", "dataDate", "dataTime", "number")
#: The keys that say the grid, read from the first message of each field.
_GRID_KEYS = ("gridType", "Ni", "Nj", "jPointsAreConsecutive")


def _key(ec: Any, handle: Any, key: str) -> Any:
    """A message's `key`, or None if the message has none."""
    try:
        return ec.codes_get(handle, key)
    except ec.KeyValueNotFoundError:
        return None


def _grib_time(date: int, time: int, what: str) -> np.datetime64:
    """A GRIB date (``YYYYMMDD``) and time (``HHMM``) as ``datetime64[ns]``.

    Raises
    ------
    WeatherError
        ``"weather"`` for a time outside :data:`READABLE_TIMES`, the message saying `what` has it.
    """
    moment = np.datetime64(
        f"{date // 10000:04d}-{date // 100 % 100:02d}-{date % 100:02d}T{time // 100:02d}:{time % 100:02d}", "s"
    )
    # checked in seconds: nanoseconds would wrap a year past 2262 round to another year without a word
    if not READABLE_TIMES[0] <= moment <= READABLE_TIMES[1]:
        raise WeatherError("weather", f"{what} {iso(moment)}, {OUTSIDE_READABLE}")
    return as_ns(moment)


def _open_grib(path: Path) -> GridFile:
    ec = _import("eccodes")
    messages = grib_messages(path)
    name = file_name(path)
    names: list[str] = []
    entries: dict[str, dict[tuple[Any, ...], tuple[Any, int, int]]] = {}
    runs: dict[str, set[tuple[Any, Any]]] = {}
    grids: dict[str, tuple[Any, ...]] = {}
    on_grid: dict[tuple[Any, ...], list[str]] = {}  # the variables on each grid, in the file's order
    first: dict[str, int] = {}
    # each message of a field by (role, run, key), and the pairs that hold the same one
    seen: dict[tuple[Any, ...], Message] = {}
    twice: list[tuple[str, str, tuple[Any, ...], Message, Message]] = []
    # why a role's messages are no field, by role: their grid
    unread: dict[str, str] = {}
    handle: Any = None
    try:
        with quiet(), open(path, "rb") as f:
            for m in messages:
                f.seek(m.offset)
                handle = ec.codes_new_from_file(f, ec.CODES_PRODUCT_GRIB, headers_only=True)
                short, kind, level, vdate, vtime, ddate, dtime, number = (_key(ec, handle, k) for k in _KEYS)
                short = str(short)
                if kind not in GRIB_LEVELS:
                    if short not in names:
                        names.append(short)
                    ec.codes_release(handle)
                    handle = None
                    continue
                grid = tuple(ec.codes_get(handle, k) for k in (*_GRID_KEYS, *_GRID_EDGES))
                ec.codes_release(handle)
                handle = None
                if short not in names:
                    names.append(short)
                role = role_of(short)
                if role is not None and grid[0] not in GRIB_GRIDS:
                    # said in the refusal, else "holds no field on pressure levels" of a file of such fields
                    unread.setdefault(
                        role,
                        f"{short!r} is on a {grid[0]} grid, which is not read: the reader takes regular "
                        "latitude-longitude (regular_ll) and regular Gaussian (regular_gg) grids",
                    )
                if role is None or grid[0] not in GRIB_GRIDS:
                    continue
                held_on = on_grid.setdefault(grid, [])
                if short not in held_on:
                    held_on.append(short)
                grids.setdefault(role, grid)
                first.setdefault(role, m.number - 1)
                where = f"{name}: its GRIB message {m.number} at byte {m.offset}"
                valid = _grib_time(int(vdate), int(vtime), f"{where} is valid at")
                run = _grib_time(int(ddate), int(dtime), f"{where} is of the run of")
                key = (valid, int(number or 0), float(level) * GRIB_LEVELS[kind])
                runs.setdefault(role, set()).add((run, valid))
                earlier = seen.setdefault((role, run, key), m)
                if earlier is not m:
                    twice.append((role, short, key, earlier, m))
                held = entries.setdefault(role, {}).get(key)
                if held is None or run >= held[0]:  # the latest run's
                    entries[role][key] = (run, m.offset, m.number)
            if len(on_grid) > 1:
                raise WeatherError("weather", _mixed_grids(name, on_grid))
            ensembles = {role for role, held in entries.items() if len({k[1] for k in held}) > 1}
            notes = [stray_bytes(messages, path.stat().st_size), repeats(ec, f, path, twice, ensembles)]
            every = sorted({k[0] for held in entries.values() for k in held})
            fields = {
                role: _grib_field(ec, path, role, entries[role], runs[role], grids[role], messages[first[role]], every)
                for role in entries
            }
    except WeatherError:
        raise
    except Exception as exc:
        raise _unreadable(path, "GRIB", exc) from None
    finally:
        if handle is not None:
            with contextlib.suppress(Exception):
                ec.codes_release(handle)
    reasons = tuple(reason for role, reason in unread.items() if role not in fields)
    return GridFile(path, "grib", fields, tuple(names), [note for note in notes if note], [], reasons)


def _mixed_grids(name: str, on_grid: dict[tuple[Any, ...], list[str]]) -> str:
    """The refusal of a GRIB file whose fields are on different grids (`on_grid`: the variables on each).

    Two downloads joined into one, most likely: read, its description took
    one field's grid and times and called the other's levels missing, and a
    profile found no level all fields have.
    """

    def on(grid: tuple[Any, ...], shorts: list[str]) -> str:
        kind, ni, nj, _, lat1, lon1, lat2, lon2 = grid
        where = f"({lat1:g} to {lat2:g}°N, {lon1:g} to {lon2:g}°E)"
        return f"{', '.join(map(repr, shorts))} on a {kind} grid of {ni}×{nj} points {where}"

    return (
        f"{name} holds {' and '.join(on(grid, shorts) for grid, shorts in on_grid.items())}: a file of one grid "
        "is read (two downloads joined into one? read each file apart)"
    )


#: The corners of a grid, so that two grids of the same size are told apart.
_GRID_EDGES = (
    "latitudeOfFirstGridPointInDegrees",
    "longitudeOfFirstGridPointInDegrees",
    "latitudeOfLastGridPointInDegrees",
    "longitudeOfLastGridPointInDegrees",
)


def _check_sizes(ec: Any, h: Any, path: Path, number: int, offset: int) -> None:
    """Refuse a message whose counts of points and values disagree, before eccodes sizes its arrays by them.

    A damaged count (a flipped byte of section 5's ``numberOfValues``) makes
    eccodes allocate for it, and abort the process when it cannot.
    """
    points, values = (int(ec.codes_get(h, k)) for k in ("numberOfDataPoints", "numberOfValues"))
    ni, nj = (int(ec.codes_get(h, k)) for k in ("Ni", "Nj"))
    if points != ni * nj or not 0 < values <= points:
        raise WeatherError(
            "weather",
            f"{file_name(path)} is corrupted: its GRIB message {number} at byte {offset} says {values} values "
            f"and {points} points on a grid of {ni}×{nj}",
        )


def _values(ec: Any, f: Any, path: Path, number: int, offset: int, points: list[int] | None = None) -> np.ndarray:
    """The values of the message `number` at `offset` of the open file `f`: all, or those at `points`; NaN where missing."""
    f.seek(offset)
    h = ec.codes_new_from_file(f, ec.CODES_PRODUCT_GRIB)
    try:
        _check_sizes(ec, h, path, number, offset)
        got = ec.codes_get_values(h) if points is None else ec.codes_get_double_elements(h, "values", points)
        values = np.asarray(got, dtype=float)
        if ec.codes_get(h, "bitmapPresent"):
            values[values == ec.codes_get(h, "missingValue")] = np.nan
    finally:
        ec.codes_release(h)
    return values


def stray_bytes(messages: list[Message], size: int) -> str | None:
    """The note on the bytes of a file of `size` bytes that are in none of its `messages` (None if there are none).

    eccodes skips such bytes, and so does :func:`grib_messages`: this says
    how many there are, and where the first lie, so that a download that
    saved an error page beside its data is not read without a word.
    """
    ends = [0, *(m.offset + m.length for m in messages)]
    starts = [m.offset for m in messages] + [size]
    gaps = [(k, end, start - end) for k, (end, start) in enumerate(zip(ends, starts, strict=True)) if start > end]
    if not gaps:
        return None
    k, at, count = gaps[0]
    where = (
        "before message 1"
        if k == 0
        else f"after message {k}, the last"
        if k == len(messages)
        else f"between messages {k} and {k + 1}"
    )
    skipped = "skipped, as ecCodes skips them"
    if len(gaps) == 1:
        return f"file: {count} bytes at byte {at}, {where}, are not part of any GRIB message; {skipped}"
    total = sum(g[2] for g in gaps)
    return (
        f"file: {total} bytes in {len(gaps)} places are not part of any GRIB message "
        f"(the first: {count} bytes at byte {at}, {where}); {skipped}"
    )


def repeats(
    ec: Any, f: Any, path: Path, twice: list[tuple[str, str, tuple[Any, ...], Message, Message]], ensembles: set[str]
) -> str | None:
    """The note on messages that repeat an earlier one (None if none do), after refusing any whose values differ.

    `twice` holds ``(role, short name, (valid time, member, pressure [Pa]),
    earlier, later)`` for each later message of the same variable, level,
    valid time, run and member as an earlier one, in the open file `f`; the
    member is named for the roles in `ensembles` (those with several). The
    same bytes are the same values; other bytes (another header, another
    packing) are decoded and compared, a missing value equal only to a
    missing value.

    Raises
    ------
    WeatherError
        ``"weather"``, naming the variable, level, time and both messages, for two whose values differ.
    """
    if not twice:
        return None

    def what(role: str, short: str, key: tuple[Any, ...]) -> str:
        member = f" of member {key[1]}" if role in ensembles else ""
        return f"{short!r}{member} at {key[2] / 100.0:g} hPa at {iso(key[0])}"

    for role, short, key, earlier, later in twice:
        same = _bytes(f, earlier) == _bytes(f, later) or np.array_equal(
            _values(ec, f, path, earlier.number, earlier.offset),
            _values(ec, f, path, later.number, later.offset),
            equal_nan=True,
        )
        if not same:
            raise WeatherError(
                "weather",
                f"{file_name(path)} holds {what(role, short, key)} twice with different values: "
                f"its GRIB messages {earlier.number} and {later.number}",
            )
    role, short, key, earlier, later = twice[0]
    if len(twice) == 1:
        return (
            f"file: GRIB message {later.number} repeats message {earlier.number} ({what(role, short, key)}) "
            "with the same values; read once"
        )
    return (
        f"file: {len(twice)} GRIB messages repeat earlier ones with the same values (the first, message "
        f"{later.number}, repeats message {earlier.number}: {what(role, short, key)}); each read once"
    )


def _bytes(f: Any, message: Message) -> bytes:
    f.seek(message.offset)
    return bytes(f.read(message.length))


def _grib_field(
    ec: Any,
    path: Path,
    role: str,
    entries: dict[tuple[Any, ...], tuple[Any, int, int]],
    runs: set[tuple[Any, Any]],
    grid: tuple[Any, ...],
    message: Message,
    times: list[Any],
) -> Field:
    """The field of `role` from its messages: the grid from the first, the times, members and levels from all.

    `times` are the valid times of all the file's fields, at which the field's holes are found (:func:`field_holes`).
    """
    _, ni, nj, consecutive = grid[:4]
    with open(path, "rb") as f:
        f.seek(message.offset)
        h = ec.codes_new_from_file(f, ec.CODES_PRODUCT_GRIB)
        try:
            _check_sizes(ec, h, path, message.number, message.offset)
            short = str(ec.codes_get(h, "shortName"))
            lat_all = np.asarray(ec.codes_get_array(h, "latitudes"), dtype=float)
            lon_all = np.asarray(ec.codes_get_array(h, "longitudes"), dtype=float)
        finally:
            ec.codes_release(h)
    ni, nj = int(ni), int(nj)
    # the values run along a row of latitude (jPointsAreConsecutive 0), or down a column of longitude
    shape = (nj, ni) if not consecutive else (ni, nj)
    lat2, lon2 = lat_all.reshape(shape), lon_all.reshape(shape)
    if consecutive:
        lat2, lon2 = lat2.T, lon2.T
    lats, lons = lat2[:, 0].copy(), lon2[0, :].copy()
    members = sorted({k[1] for k in entries})
    pressure = np.array(sorted({k[2] for k in entries}, reverse=True))
    valid = np.array(sorted(v for _, v in runs), dtype="datetime64[ns]")

    def index(j: int, i: int) -> int:
        return j * ni + i if not consecutive else i * nj + j

    def reader(box: Box, wanted: list[int]) -> np.ndarray:
        member = (box.member if box.member is not None else members[0]) if len(members) > 1 else members[0]
        points = [index(j, i) for j in box.lat_index for i in box.lon_index]
        out = np.full((len(box.times), len(wanted), len(box.lat_index), len(box.lon_index)), np.nan)
        with quiet(), open(path, "rb") as f:
            for a, when in enumerate(box.times):
                for b, k in enumerate(wanted):
                    found = entries.get((as_ns(when), member, float(pressure[k])))
                    if found is None:
                        # the file holds this time at other levels (or fields, or members): its holes then, named
                        # (a member other fields have and this one not at all lacks every level)
                        lacking = made.holes.get((as_ns(when), member), tuple(float(p) for p in pressure))
                        raise no_field(path, absent(made, as_ns(when), member, lacking))
                    values = _values(ec, f, path, found[2], found[1], points)
                    out[a, b] = values.reshape(len(box.lat_index), len(box.lon_index))
        return out

    made = Field(
        role,
        short,
        lats,
        lons,
        pressure,
        valid,
        tuple(members) if len(members) > 1 else (),
        members[0] if len(members) == 1 else None,
        reader,
        holes=field_holes(entries, times),
    )
    return made
