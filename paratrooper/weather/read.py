"""Read the weather over a point from a NetCDF, GRIB or radiosonde-sounding file.

:func:`read_profile` gives the :class:`~paratrooper.weather.profile.Profile`
over a latitude and longitude at a time; :func:`describe` says what a file
holds. The format is found from the file's first bytes (NetCDF 3 ``CDF``,
NetCDF 4 / HDF5, ``GRIB``, or the text of a University of Wyoming
``TEXT:LIST`` sounding), never from its name.

Notes
-----
The interpolation (bilinear in latitude and longitude on the file's
pressure levels, linear in time between the two nearest times, the
geopotential converted to geometric altitude, the density of moist air)
is defined once, in :mod:`paratrooper.weather.interpolate`, and every
decision the reader makes (the grid points and weights, the times, the
levels dropped, the member) is one line of the profile's ``notes``.
"""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError, WeatherError
from paratrooper.io.files import check_file_name, check_name, is_stream
from paratrooper.physics.atmosphere import ISA_G0, geometric_altitude
from paratrooper.weather import interpolate as interp
from paratrooper.weather import units as unit
from paratrooper.weather.grids import OUTSIDE_READABLE, READABLE_TIMES
from paratrooper.weather.interpolate import utc_datetime
from paratrooper.weather.profile import Profile

#: The formats :func:`read_profile` reads.
FORMATS: tuple[str, ...] = ("netcdf", "grib", "sounding")
#: Bytes looked at to tell the format.
_HEAD = 4096


@dataclass(frozen=True)
class FileInfo:
    """What a weather file holds (:func:`describe`).

    Attributes
    ----------
    source : str
        The file.
    format : str
        ``"netcdf"``, ``"grib"`` or ``"sounding"``.
    times : tuple of str
        Its valid times, ISO 8601 UTC, in order.
    members : tuple of int
        Its ensemble members; empty for a file without.
    latitude, longitude : (float, float)
        The lowest and highest latitude of the grid, and its western and
        eastern longitude, as the file writes them [deg]: ``(179.5,
        -179.5)`` for a grid across 180° (a sounding: its station, twice).
    spacing : (float, float) or None
        The grid's latitude and longitude spacing [deg]; None for a sounding.
    variables : tuple of str
        The file's variable (or column) names.
    levels : tuple of float
        The pressure levels of its wind [Pa], highest pressure first.
    notes : tuple of str
        What the reader noticed in the file as a whole, as a profile's notes
        say it: bytes between its messages, a message repeated, fields on
        different levels (a profile uses those they all have).
    missing : tuple of str
        The fields it lacks at some of its times, each where (``'v' at any of
        its 3 levels (1000, 850, 700 hPa) at 2017-10-18T18:00:00Z``): a GRIB
        file whose messages of a field stop at a time or level the others
        have. A profile read from such a time is refused.
    """

    source: str
    format: str
    times: tuple[str, ...]
    members: tuple[int, ...]
    latitude: tuple[float, float]
    longitude: tuple[float, float]
    spacing: tuple[float, float] | None
    variables: tuple[str, ...]
    levels: tuple[float, ...] = ()
    missing: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()


def _grib_message_in(head: bytes) -> bool:
    """Whether `head` holds the start of a GRIB message: ``GRIB`` and, 7 bytes on, edition 1 or 2 (WMO FM 92).

    A message may follow a bulletin's header; a text that merely says
    "GRIB" (a README, notes) was taken for a GRIB file and said to be truncated.
    """
    start = head.find(b"GRIB")
    while start >= 0:
        if start + 7 < len(head) and head[start + 7] in (1, 2):
            return True
        start = head.find(b"GRIB", start + 1)
    return False


def _path(path: Any) -> Path:
    """`path` as a Path, if it is a file name (:func:`~paratrooper.io.files.check_name`, read_track's rule).

    Raises
    ------
    WeatherError
        ``"path"``: neither a str nor a path object (None, bytes, a number),
        which pathlib refused with a TypeError naming nothing.
    """
    try:
        check_name("path", path, "a file name")
        check_file_name(path, "weather")  # 'file.nc/' was read as file.nc
    except ParameterError as exc:  # a weather error still, as every refusal of the weather file is
        raise WeatherError(exc.parameter, exc.message) from None
    if is_stream(path):
        # a FIFO with no writer hung the run, and a pipe ended in "not seekable": the readers seek in the file
        raise WeatherError(
            "weather",
            f"{interp.file_name(Path(path))} is not a regular file (a FIFO, a pipe or a device): NetCDF and GRIB "
            "files are read by seeking in them; give the file itself",
        )
    return Path(path)


def file_format(path: str | Path) -> str:
    """The format of a weather file, from its first bytes: one of :data:`FORMATS`.

    Raises
    ------
    WeatherError
        ``"weather"``: the file is missing, a folder, unreadable, empty, or
        none of the formats; ``"path"``: not a file name (:func:`_path`).
    """
    path = _path(path)
    name = interp.file_name(path)
    try:
        with open(path, "rb") as f:
            head = f.read(_HEAD)
    except FileNotFoundError:
        raise WeatherError("weather", f"file {name} does not exist") from None
    except IsADirectoryError:
        raise WeatherError("weather", f"{name} is a folder, expected a weather file") from None
    except OSError as exc:
        raise WeatherError("weather", f"cannot read {name}: {exc.strerror or exc}") from None
    if not head:
        raise WeatherError("weather", f"{name} is empty")
    if head.startswith((b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")):
        return "netcdf"
    if _grib_message_in(head):
        return "grib"
    text = head.decode("utf-8", errors="replace")
    if "PRES" in text and "HGHT" in text:
        return "sounding"
    raise WeatherError("weather", f"{name} is not a NetCDF, GRIB or University of Wyoming TEXT:LIST sounding file")


def parse_time(time: str | dt.datetime | np.datetime64) -> np.datetime64:
    """A time as ``datetime64[ns]`` UTC: an ISO 8601 string (``2020-02-22T06:00Z``), a datetime or a datetime64.

    A time without a zone is UTC; one with a zone is converted to UTC
    (:func:`utc_datetime`).

    Raises
    ------
    WeatherError
        ``"time"`` if it is not a time, or one ``datetime64[ns]`` cannot hold.
    """
    if isinstance(time, np.datetime64):
        if np.isnat(time):
            raise WeatherError("time", "must be a time, got NaT")
        return _nanoseconds(time)
    return _nanoseconds(np.datetime64(utc_datetime(time)))


def _nanoseconds(moment: np.datetime64) -> np.datetime64:
    """`moment` in nanoseconds, or a WeatherError ``"time"`` for one they cannot hold.

    numpy's nanoseconds wrap around outside about 1677 to 2262, silently: a
    time of 2604 would become one of 2020 and be read as if asked for.
    """
    first, last = READABLE_TIMES
    # compared in microseconds, which hold any year a weather file could name without wrapping
    exact = moment.astype("datetime64[us]")
    if not first <= exact <= last:
        raise WeatherError("time", f"{interp.iso(exact)} is {OUTSIDE_READABLE}")
    return interp.as_ns(moment)


def _point(lat: Any, lon: Any) -> tuple[float, float]:
    from paratrooper.validation import is_real, shown

    # a real number by the package's one rule: a Fraction, which a Jump takes, was refused as "no number"
    for name, value, (low, high) in (("lat", lat, interp.LATITUDE_RANGE), ("lon", lon, interp.LONGITUDE_RANGE)):
        if not is_real(value) or not low <= value <= high:  # compared as given: 10**400 is no float
            raise WeatherError(name, f"must be a number from {low:g} to {high:g} [deg], got {shown(value)}")
    return float(lat), float(lon)


def _typed(value: float) -> str:
    """`value` with every digit it needs and no more (``48.0000001``, ``48``), for a message.

    ``:g`` rounds 48.0000001 to 48, which would read as inside the range it is refused from.
    """
    return np.format_float_positional(float(value), trim="-")


def _member(member: Any) -> int | None:
    if member is None:
        return None
    # any whole number: a file numbers its members as it will (-3, 1, 2 among them), and the file's own
    # members are checked against it (check_member), naming them
    if isinstance(member, bool) or not isinstance(member, (int, np.integer)):
        raise WeatherError("member", f"must be a whole number, got {member!r}")
    return int(member)


def describe(path: str | Path) -> FileInfo:
    """What a weather file holds: format, times, members, grid and variables.

    Raises
    ------
    WeatherError
        As :func:`read_profile` for an unreadable file, or one given by no file name.
    """
    path = _path(path)
    fmt = file_format(path)
    if fmt == "sounding":
        from paratrooper.weather.sounding import read_sounding

        s = read_sounding(path)
        return FileInfo(
            str(path), fmt, (interp.iso(s.time),), (), (s.lat, s.lat), (s.lon, s.lon), None, s.columns, s.pressure
        )
    from paratrooper.weather.grids import open_grid

    grid = open_grid(path, fmt)
    try:
        main = grid.fields.get("u") or grid.fields.get("v") or next(iter(grid.fields.values()), None)
        if main is None:
            raise WeatherError(
                "weather",
                f"{interp.file_name(path)} holds no field on pressure levels: {_listed(grid.variables)}{_unread(grid)}",
            )
        lats, lons = main.lats, main.lons
        times = main.times()
        return FileInfo(
            str(path),
            fmt,
            tuple(interp.iso(t) for t in _sorted_times(times)),
            _members(grid.fields),
            (float(lats.min()), float(lats.max())),
            interp.longitude_span(lons),
            (_spacing(lats), _spacing(lons)),
            grid.variables,
            tuple(float(p) for p in sorted(main.pressure, reverse=True)),
            tuple(hole for f in grid.fields.values() for hole in f.missing()),
            tuple(note for note in (*grid.notes, _level_note(grid.fields, _roles(grid.fields))[1]) if note),
        )
    finally:
        grid.close()


def _roles(fields: Mapping[str, Any]) -> list[str]:
    """The fields a profile reads, by role: the wind, and the temperature, height and humidity the file has."""
    return [r for r in ("u", "v", "t", _height_role(fields), "q") if r is not None and r in fields]


def _height_role(fields: Mapping[str, Any]) -> str | None:
    """The role of the file's heights: geopotential ``z``, geopotential height ``gh``, or None."""
    return "z" if "z" in fields else "gh" if "gh" in fields else None


def _level_note(fields: Mapping[str, Any], roles: list[str]) -> tuple[list[float], str | None]:
    """The levels all the fields of `roles` but the humidity have [Pa], highest pressure first, and the note if some lack others'."""
    sets = {r: {float(p) for p in fields[r].pressure} for r in roles if r != "q"}
    if not sets:
        return [], None
    common = sorted(set.intersection(*sets.values()), reverse=True)
    if all(len(s) == len(common) for s in sets.values()):
        return common, None
    each = ", ".join(f"{fields[r].name} {len(s)}" for r, s in sets.items())
    return common, (
        f"levels: the fields have different levels ({each}); used the {len(common)} they all have: "
        + ", ".join(f"{p / 100:g}" for p in common)
        + " hPa"
    )


def _listed(names: Any) -> str:
    return ", ".join(str(n) for n in names) or "none"


def _unread(grid: Any) -> str:
    """Why the file's first variable of a role is not a field (``"; 'u' is on ..."``), for a message of the fields missing.

    The first only: the others are nearly always on the same dimensions, and the message is one line.
    """
    return f"; {grid.unread[0]}" if grid.unread else ""


def _longitudes(lons: np.ndarray) -> str:
    """A grid's longitudes from its western to its eastern edge, and the meridian it crosses if it does."""
    west, east = interp.longitude_span(lons)
    crossed = "" if west <= east else f" across {180 if float(np.min(lons)) < 0.0 else 0}°"
    return f"{west:g} to {east:g}{crossed}"


def _spacing(values: np.ndarray) -> float:
    return float(np.median(np.abs(np.diff(values)))) if values.size > 1 else math.nan


def _sorted_times(times: np.ndarray) -> np.ndarray:
    flat = np.asarray(times, dtype="datetime64[ns]").ravel()
    return np.unique(flat[~np.isnat(flat)])


def _members(fields: dict[str, Any]) -> tuple[int, ...]:
    for f in fields.values():
        if f.members:
            return tuple(f.members)
    return ()


def read_profile(
    path: str | Path, *, lat: float, lon: float, time: str | dt.datetime | np.datetime64, member: int | None = None
) -> Profile:
    """The weather over a point at a time, from a NetCDF, GRIB or sounding file.

    Parameters
    ----------
    path : str or Path
        The file: NetCDF (both layouts of the Copernicus Climate Data Store),
        GRIB 1 or 2 (ECMWF or NOAA GFS), or a University of Wyoming
        ``TEXT:LIST`` sounding.
    lat, lon : float
        The point [deg]: latitude -90 to 90, longitude -180 to 180 (or 0 to
        360), whatever the file's own convention.
    time : str, datetime or datetime64
        The time, ISO 8601 (``"2020-02-22T06:00Z"``); UTC unless it says otherwise.
    member : int, optional
        The ensemble member of a file that has several (default: the first, with a note).

    Returns
    -------
    Profile
        Lowest level first, geometric altitudes above sea level, and in
        ``notes`` every decision made.

    Raises
    ------
    WeatherError
        ``"weather"`` for a file that is missing, unreadable, corrupted, of
        no known format or without wind, temperature or geopotential, whose
        times are outside :data:`~paratrooper.weather.grids.READABLE_TIMES`, a
        GRIB file holding one field twice with different values, or if
        the extra ``paratrooper[weather]`` is missing (NetCDF and GRIB);
        ``"weather"`` also for a variable in units the reader does not know,
        or whose values contradict its units
        (:mod:`paratrooper.weather.units`); ``"lat"``/``"lon"`` for a point
        outside the grid, or farther from a sounding's station than
        :data:`~paratrooper.weather.sounding.MAX_DISTANCE_KM`;
        ``"time"`` for a time outside the file's times (the message names
        them), in a hole of its times (between two more than twice its
        usual step apart), or farther from a sounding's launch than
        :data:`~paratrooper.weather.sounding.MAX_HOURS`;
        ``"member"`` for a member the file does not have; ``"path"`` for a
        path that is neither a str nor a path object.

    Notes
    -----
    The interpolation is that of :mod:`paratrooper.weather.interpolate`.
    Only the 2×2 box of grid points around the point, the two times around
    the time and the one member are read from the file.
    """
    lat, lon = _point(lat, lon)
    parse_time(time)
    _member(member)
    with WeatherFile(path) as source:
        return source.profile(lat=lat, lon=lon, time=time, member=member)


class WeatherFile:
    """A weather file opened once, to read the profiles of several times, points or members from it.

    Opening reads the file's headers (a GRIB file's are all its messages'
    headers), which is most of what a profile costs a GRIB file: a sweep
    over the times of a forecast opens it once. A context manager; not to
    be shared between threads (the netCDF library is not thread-safe).

    Raises
    ------
    WeatherError
        As :func:`read_profile`, for a file that cannot be opened or is given by no file name.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = _path(path)
        self.format = file_format(self.path)
        self._grid: Any = None
        if self.format != "sounding":
            from paratrooper.weather.grids import open_grid

            self._grid = open_grid(self.path, self.format)

    def profile(
        self, *, lat: float, lon: float, time: str | dt.datetime | np.datetime64, member: int | None = None
    ) -> Profile:
        """The profile over (`lat`, `lon`) [deg] at `time` of `member`, as :func:`read_profile` gives it."""
        lat, lon = _point(lat, lon)
        when = parse_time(time)
        member = _member(member)
        if self._grid is None:
            from paratrooper.weather.sounding import sounding_profile

            return sounding_profile(self.path, lat=lat, lon=lon, time=when, member=member)
        return _grid_profile(self._grid, lat, lon, when, member)

    def close(self) -> None:
        """Close the file (a second close does nothing)."""
        if self._grid is not None:
            self._grid.close()

    def __enter__(self) -> WeatherFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def held_time(times: np.ndarray, when: np.datetime64, name: str) -> tuple[Any, Any]:
    """The indices and weights of `when` among a file's sorted `times` (``datetime64[ns]``), the file named `name`.

    Raises
    ------
    WeatherError
        ``"time"`` for a time outside the file's, or in a hole of its times
        (:func:`paratrooper.weather.interpolate.time_gap`).
    """
    found = interp.time_weights(times, when)
    if found is None:
        held_times = (
            f"holds only {interp.iso(times[0])}"
            if times.size == 1
            else f"holds {interp.iso(times[0])} to {interp.iso(times[-1])}"
        )
        raise WeatherError("time", f"{interp.iso(when)} is outside the times of {name}: it {held_times}")
    index, weights = found
    gap = interp.time_gap(times, index)
    if gap is not None:
        raise WeatherError(
            "time",
            f"{interp.iso(when)} falls in a hole in the times of {name}: between {interp.iso(times[index[0]])} and "
            f"{interp.iso(times[index[1]])}, {gap[0]:g} h apart, more than {interp.MAX_GAP_STEPS:g} times its usual "
            f"step of {gap[1]:g} h",
        )
    return index, weights


def _grid_profile(grid: Any, lat: float, lon: float, when: np.datetime64, member: int | None) -> Profile:
    from paratrooper.weather.grids import Box

    path, fields = grid.path, grid.fields
    name = interp.file_name(path)
    notes = list(grid.notes)
    held = _listed(grid.variables) + _unread(grid)
    missing = [r for r in ("u", "v") if r not in fields]
    if missing:
        raise WeatherError(
            "weather", f"{name} has no wind ({' and '.join(missing)} on pressure levels); it holds {held}"
        )
    height = _height_role(fields)
    roles = _roles(fields)
    u = fields["u"]
    # the time
    times = _sorted_times(u.times())
    if times.size == 0:
        raise WeatherError("weather", f"{name} has no time coordinate")
    time_index, time_w = held_time(times, when, name)
    chosen = tuple(times[i] for i in time_index)
    every = np.asarray(u.times(), dtype="datetime64[ns]").ravel()
    if every.size > times.size:
        notes.append("time: the file holds some valid times from several runs; the latest run's used")
    if len(chosen) == 1:
        notes.append(f"time: the file's own {interp.iso(chosen[0])}")
    else:
        notes.append(
            f"time: linear between {interp.iso(chosen[0])} and {interp.iso(chosen[1])} "
            f"(weights {interp.weight_text(time_w)})"
        )
    # the member
    members = u.members
    if member is not None and members and member not in members:
        raise WeatherError("member", f"{name} has members {interp.members_text(members)}, not {member}")
    if member is not None and not members:
        scalar = u.scalar_member
        if scalar != member:
            raise WeatherError("member", f"{name} has no ensemble members; leave out the member")
        member = None
    if member is None and len(members) > 1:
        member = members[0]
        notes.append(f"member: the file has {len(members)} members ({interp.members_text(members)}); {member} used")
    elif member is None and len(members) == 1:
        member = None
    # the point
    lats, lons = u.lats, u.lons
    lat_index, lat_w, _ = interp.bracket(lats, lat)
    if not lat_index:
        raise WeatherError("lat", f"{_typed(lat)} is outside the latitudes of {name}, {lats.min():g} to {lats.max():g}")
    lon_index, lon_w, lon_file = interp.bracket(lons, lon, period=360.0)
    if not lon_index:
        raise WeatherError("lon", f"{_typed(lon)} is outside the longitudes of {name}, {_longitudes(lons)}")
    if lon_file is not None and not math.isclose(lon_file, lon, abs_tol=1e-9):
        notes.append(f"longitude: {lon:g} is {lon_file:g} in the file's longitudes")
    notes.append(
        "horizontal: bilinear between latitudes "
        + ", ".join(f"{lats[i]:g}" for i in lat_index)
        + " and longitudes "
        + ", ".join(f"{lons[i]:g}" for i in lon_index)
        + f" (weights {interp.weight_text(lat_w)} and {interp.weight_text(lon_w)})"
    )
    # the levels every field has
    common, level_note = _level_note(fields, roles)
    if level_note is not None:
        notes.append(level_note)
    if len(common) < 2:
        raise WeatherError(
            "weather",
            f"{name} has fewer than two pressure levels that {', '.join(r for r in roles if r != 'q')} all have",
        )
    box = Box(lat_index, lat_w, lon_index, lon_w, chosen, time_w, member)
    values: dict[str, np.ndarray] = {}
    for r in roles:
        f = fields[r]
        same_grid = np.array_equal(f.lats, lats) and np.array_equal(f.lons, lons)
        if not same_grid:
            raise WeatherError("weather", f"{name}: {f.name!r} is on another grid than {u.name!r}, which is not read")
        position = {float(p): i for i, p in enumerate(f.pressure)}
        wanted = [p for p in common if p in position]
        raw = _read(f.read, box, [position[p] for p in wanted], name=name)
        _check_grid_values(r, f.name, raw, box, wanted, lats, lons, name)
        horizontal = np.stack([interp.bilinear(raw[k], lat_w, lon_w) for k in range(raw.shape[0])])
        column = interp.weighted(time_w, horizontal)
        full = np.full(len(common), np.nan)
        full[[common.index(p) for p in wanted]] = column
        values[r] = full
    pressure = np.asarray(common)
    if "t" in values:
        unit.check_temperature(values["t"], pressure, fields["t"].name, fields["t"].units, name)
    altitude, temperature = _heights(values, height, pressure, notes, name)
    if height is not None:
        unit.check_geopotential(altitude, pressure, fields[height].name, fields[height].units, name)
    humidity = values.get("q")
    if humidity is not None:
        dry = np.isnan(humidity)
        if dry.any():
            notes.append(f"density: no humidity at {int(dry.sum())} levels, dry air there")
        humidity = np.where(dry, 0.0, humidity)
        notes.append("density: p/(R·Tv) with the virtual temperature from the specific humidity q")
    else:
        notes.append("density: p/(R·T) of dry air (the file has no humidity)")
    rho = interp.density(pressure, temperature, humidity)
    columns = np.vstack([pressure, altitude, values["v"], values["u"], temperature, rho])
    good = np.all(np.isfinite(columns), axis=0)
    if not good.all():
        notes.append(_dropped_note(pressure, good, {fields[r].name: values[r] for r in roles if r != "q"}))
    columns = columns[:, good]
    order = np.argsort(columns[1])
    columns = columns[:, order]
    if columns.shape[1] < 2:
        raise WeatherError("weather", f"{name} has fewer than two levels with every field at the point")
    if np.any(np.diff(columns[1]) <= 0):
        raise WeatherError("weather", f"{name}: two levels at the point have the same altitude")
    return Profile.from_columns(
        columns,
        source=str(path),
        lat=lat,
        lon=interp.signed_longitude(lon),
        time=interp.iso(when),
        member=member,
        file_times=tuple(interp.iso(t) for t in times),
        grid_spacing=(_spacing(lats), _spacing(lons)),
        notes=tuple(notes),
    )


def _dropped_note(pressure: np.ndarray, good: np.ndarray, columns: dict[str, np.ndarray]) -> str:
    """The note on the levels dropped (where `good` is False), naming the fields that have no value there.

    Parameters
    ----------
    pressure : numpy.ndarray
        The levels' pressures [Pa].
    good : numpy.ndarray
        Whether each level has every value.
    columns : dict of str to numpy.ndarray
        Each field's values at the levels, by its name in the file (NaN where it has none).

    Returns
    -------
    str
        ``"levels: dropped 800 hPa, where u has no value (missing or NaN) at a grid point around the point"``.
    """
    # a value missing at one grid point of the four is missing at the point: said so, so that a level the
    # file's writer left empty is not taken for one the reader lost
    empty = [name for name, column in columns.items() if np.isnan(column[~good]).any()]
    which = " and ".join(empty) if empty else "a field"
    has = "have" if len(empty) > 1 else "has"
    return (
        "levels: dropped "
        + ", ".join(f"{p / 100:g}" for p in pressure[~good])
        + f" hPa, where {which} {has} no value (missing or NaN) at a grid point around the point"
    )


def _heights(
    values: dict[str, np.ndarray], height: str | None, pressure: np.ndarray, notes: list[str], name: str
) -> tuple[np.ndarray, np.ndarray]:
    """The levels' geometric altitudes [m] and temperatures [K]: the file's, or the standard atmosphere's where it has none.

    Without a geopotential (``z`` or ``gh``) a level is put at its pressure
    altitude, and without a temperature (``t``) a level takes the standard
    atmosphere's temperature at its pressure altitude, each with a note
    (:mod:`paratrooper.weather.interpolate`, step 6).
    """
    from paratrooper.errors import ParameterError
    from paratrooper.physics.atmosphere import isa_temperature, pressure_altitude

    standard = None
    if height is None or "t" not in values:
        try:
            standard = np.asarray(pressure_altitude(pressure), dtype=float)
        except ParameterError as exc:
            raise WeatherError("weather", f"{name}: a level's {exc.message}") from None
    if height is None:
        assert standard is not None
        altitude = standard
        notes.append(
            "altitude: the file has no geopotential (z or gh): each level at its pressure altitude, "
            "where the standard atmosphere has its pressure"
        )
    else:
        geopotential = values[height] if height == "gh" else values[height] / ISA_G0
        with np.errstate(invalid="ignore", divide="ignore"):  # a level of no finite height is dropped, said below
            altitude = np.asarray(geometric_altitude(geopotential), dtype=float)
        notes.append(
            (
                "altitude: geometric, from the geopotential height gh"
                if height == "gh"
                else "altitude: geometric, from z/g0"
            )
            + " with the ICAO Earth radius 6356766 m"
        )
    if "t" in values:
        return altitude, values["t"]
    assert standard is not None
    notes.append(
        "temperature: the file has none (t): each level's is the standard atmosphere's at its pressure altitude, "
        "so the density is the standard atmosphere's at the level's pressure"
    )
    return altitude, np.asarray(isa_temperature(standard), dtype=float)


def _check_grid_values(
    role: str,
    variable: str,
    raw: np.ndarray,
    box: Any,
    pressures: list[float],
    lats: np.ndarray,
    lons: np.ndarray,
    name: str,
) -> None:
    """Refuse a grid point's value that no air has, before it is blended with its neighbours.

    Interpolated, one corner at 0 K read 201 K and one at 300 m/s read 85 m/s: values that pass the
    profile's own limits, a wrong jump without a word. An infinite value, of any field, is a damaged
    one: blended, it made the level's value NaN, and the level was dropped as one with no value. NaN
    is no value (the file's ``_FillValue``, or the NaN that many writers fill floats with without
    saying so), and its level is dropped with a note. `raw` is ``(time, level, lat, lon)`` in SI units.

    Raises
    ------
    WeatherError
        ``"weather"``, naming the variable, its value, the level, the time and the grid point.
    """
    from paratrooper.validation import LIMITS

    given = ~np.isnan(raw)
    infinite = np.isinf(raw)
    units = unit.ROLE_UNITS[role]
    if role == "t":
        low, high = unit.TEMPERATURES
        bad = given & ((raw < low) | (raw > high))
        allowed = f"the air's {low:g} to {high:g} K"
    elif role in ("u", "v"):
        fastest = LIMITS["wind_x"].high
        bad = given & (np.abs(raw) > fastest)
        allowed = f"the {fastest:g} m/s a jump's wind may have ({LIMITS['wind_x'].reason})"
    else:
        bad = infinite
        allowed = "the finite numbers a field may hold"
    if not bad.any():
        return
    if bad[given].all() and not infinite.any():
        return  # all: the file's units, which the profile's checks name with their remedy; no unit makes inf
    k, level, j, i = (int(n) for n in np.argwhere(infinite if infinite.any() else bad)[0])
    raise WeatherError(
        "weather",
        f"{name}: {variable!r} is {raw[k, level, j, i]:.6g} {units} at {pressures[level] / 100:g} hPa at "
        f"{interp.iso(box.times[k])} at the grid point {lats[box.lat_index[j]]:g}, {lons[box.lon_index[i]]:g}, "
        f"outside {allowed}",
    )


def _read(read: Any, *args: Any, name: str) -> np.ndarray:
    """`read(*args)`, its failure on a corrupted message (found only when its values are decoded) one line naming the file."""
    from paratrooper.weather.grids import quiet

    try:
        with quiet():
            return np.asarray(read(*args))
    except WeatherError:
        raise
    except Exception as exc:
        what = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise WeatherError("weather", f"cannot read the fields of {name}: {what}") from None
