"""Radiosonde soundings in the University of Wyoming's ``TEXT:LIST`` layout.

The layout is the page the Wyoming archive serves (and that people save as
text): an ``<H2>`` title naming the station and the observation time, a
``<PRE>`` block whose header row names the columns (``PRES HGHT TEMP DWPT
RELH MIXR DRCT SKNT THTA THTE THTV``), a row of units (hPa, m, °C, °C, %,
g/kg, degrees, knots, K), dashed rules and one row per level, in fixed
columns of seven characters, a missing value left blank; then a second
``<PRE>`` block of station information (``Station latitude: 46.81``,
``Observation time: 200222/1200``, ``Station elevation: 491.0``).

A file holds one sounding: the page of a time range, its soundings one
after another, is refused naming their times (each is saved on its own).
A sounding is one point at one time: its levels become the profile as they
are (:func:`sounding_profile`), with ``HGHT``, the geopotential height,
converted to geometric altitude and the density from ``MIXR`` (the mixing
ratio) where it is given, by the rules of
:mod:`paratrooper.weather.interpolate`.

References
----------
.. [1] University of Wyoming, Department of Atmospheric Science. *Upper air
   soundings*, https://weather.uwyo.edu/upperair/sounding.html (the
   ``TEXT:LIST`` output and its column descriptions).
"""

from __future__ import annotations

import datetime as dt
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from paratrooper.errors import WeatherError
from paratrooper.physics.atmosphere import geometric_altitude
from paratrooper.physics.glide import KNOT
from paratrooper.physics.wind import components
from paratrooper.records import ReadOnly
from paratrooper.validation import beside, plain
from paratrooper.weather import interpolate as interp
from paratrooper.weather.profile import Profile
from paratrooper.weather.units import ZERO_CELSIUS, check_geopotential, check_temperature

#: The farthest a sounding's station may be from the point asked [km]. The radiosonde stations of the
#: densest networks (Europe, North America) are 300 to 500 km apart, so a point among them is within
#: about 300 km of one; farther, another station's sounding is the one to use, and the air over the
#: point is another air mass's as often as not (the synoptic scale's fronts and troughs are ~1000 km).
MAX_DISTANCE_KM: float = 300.0
#: The most hours between a sounding's launch and the time asked [h]. Radiosondes go up at the main
#: synoptic hours 00 and 12 UTC (WMO-No. 544, *Manual on the Global Observing System*), so every time has
#: a launch within 6 h and the next within 12 h: a sounding farther off is not the latest there was.
MAX_HOURS: float = 12.0
#: The columns a sounding must have: pressure, height, temperature, wind direction and speed.
REQUIRED = ("PRES", "HGHT", "TEMP", "DRCT", "SKNT")
_MONTHS = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")


@dataclass(frozen=True)
class Sounding(ReadOnly):
    """A sounding as read: the station, the time and the columns, in the file's units.

    Attributes
    ----------
    station : str
        The station (its number and name, as the title gives them).
    lat, lon, elevation : float
        The station's latitude and longitude [deg] and elevation [m]; NaN if the file does not say.
    time : numpy.datetime64
        The observation time (UTC).
    columns : tuple of str
        The column names, in the file's order.
    data : dict of str to numpy.ndarray
        Each column's values in the file's units (NaN where blank).
    """

    station: str
    lat: float
    lon: float
    elevation: float
    time: np.datetime64
    columns: tuple[str, ...]
    data: dict[str, np.ndarray]

    @property
    def pressure(self) -> tuple[float, ...]:
        """The levels' pressures [Pa], as listed."""
        return tuple(float(p) * 100.0 for p in self.data["PRES"] if math.isfinite(p))


#: The units of the columns read, as the archive's units row writes them.
UNITS = {"PRES": "hPa", "HGHT": "m", "TEMP": "C", "DWPT": "C", "MIXR": "g/kg", "DRCT": "deg", "SKNT": "knot"}


def _check_units(columns: tuple[str, ...], units: list[str], number: int, name: str) -> None:
    """Refuse a units row that gives a column the reader reads in other units than :data:`UNITS` (``HGHT ft``).

    The row has one unit for each column (RELH's ``%`` and the potential
    temperatures' ``K`` among them); a row that does not is not checked.
    """
    if len(units) != len(columns):
        return
    for column, unit in zip(columns, units, strict=True):
        wanted = UNITS.get(column)
        if wanted is not None and unit != wanted:
            raise WeatherError(
                "weather",
                f"line {number} of {name}: {column} is in {unit!r}; a sounding's {column} is read in {wanted!r}",
            )


def read_sounding(path: str | Path) -> Sounding:
    """Read a University of Wyoming ``TEXT:LIST`` sounding.

    Raises
    ------
    WeatherError
        ``"weather"`` if the file is unreadable, has no header row with the
        columns of :data:`REQUIRED`, no level, a cell that is not a number,
        a level that is no air's (:func:`_check_levels`: a temperature, wind
        direction or speed out of range, a height not above the one before),
        a station latitude outside -90 to 90 or longitude outside -180 to
        360 [deg], or no observation time or one that is no time; each
        naming its line. Also for a file of several soundings (a page
        asked for a time range), naming their times.
    """
    from paratrooper.io.files import read_text

    path = Path(path)
    name = interp.file_name(path)
    text = read_text(path, "weather", "utf-8", limit=4 * 2**20)
    lines = text.splitlines()
    header = next((i for i, line in enumerate(lines) if _is_header(line)), None)
    if header is None:
        raise WeatherError("weather", f"{name} has no sounding header row (PRES HGHT TEMP ...)")
    columns = tuple(lines[header].split())
    missing = [c for c in REQUIRED if c not in columns]
    if missing:
        raise WeatherError(
            "weather", f"{name} has no column {', '.join(missing)}: a sounding needs {' '.join(REQUIRED)}"
        )
    # each name is right-aligned in its field: a field ends where its name ends
    ends = [m.end() for m in re.finditer(r"\S+", lines[header])]
    starts = [0, *ends[:-1]]
    rows: list[list[float]] = []
    numbers: list[int] = []  # each row's line, for the messages
    end = len(lines)  # the index of the line after the table
    for number, line in enumerate(lines[header + 1 :], header + 2):
        stripped = line.strip()
        if not stripped or set(stripped) <= {"-"}:
            if rows and stripped:
                end = number - 1
                break
            continue
        if stripped.startswith("<") or ":" in stripped:  # the end of the block, or the station's lines
            end = number - 1
            break
        if not rows and number == header + 2 and "hPa" in stripped:
            _check_units(columns, stripped.split(), number, name)
            continue  # the units row
        cells = []
        for first, last in zip(starts, ends, strict=True):  # not `end`, the table's end
            cell = line[first:last].strip()
            try:
                cells.append(float(plain(cell)) if cell else math.nan)
            except ValueError:
                raise WeatherError("weather", f"line {number} of {name}: {cell!r} is not a number") from None
        rows.append(cells)
        numbers.append(number)
    if not rows:
        raise WeatherError("weather", f"{name} has no sounding levels under its header row")
    # a page asked for a time range holds its soundings one after another: the levels would be the
    # first's and the station block's time the last's
    others = [i for i in range(end, len(lines)) if _is_header(lines[i])]
    if others:
        times = ", ".join(_times(lines, [header, *others], name))
        raise WeatherError(
            "weather",
            f"{name} holds {len(others) + 1} soundings ({times}): a sounding file holds one, "
            "save each of them in a file of its own",
        )
    table = np.array(rows, dtype=float)
    data = {c: table[:, i] for i, c in enumerate(columns)}
    _check_levels(data, numbers, name)
    info = _station_info(lines)
    title = next(((n, line) for n, line in enumerate(lines, 1) if "Observations at" in line), (0, ""))
    station = re.sub(r"<[^>]+>", "", title[1]).split(" Observations at")[0].strip()
    station = station or info.get("Station number", ("", 0))[0]
    when = _observation_time(info.get("Observation time"), title, name)
    if when is None:
        raise WeatherError("weather", f"{name} gives no observation time (its title or 'Observation time:')")
    return Sounding(
        station,
        _position(info, "Station latitude", interp.LATITUDE_RANGE, name),
        _position(info, "Station longitude", interp.LONGITUDE_RANGE, name),
        _number(info.get("Station elevation", ("", 0))[0]),
        when,
        columns,
        data,
    )


def _is_header(line: str) -> bool:
    """Whether `line` is a sounding's header row (its column names, ``PRES HGHT ...``)."""
    names = line.split()
    return "PRES" in names and "HGHT" in names


def _times(lines: list[str], headers: list[int], name: str) -> list[str]:
    """The observation time of each sounding of a file whose header rows are at `headers` (ISO 8601, or "no time").

    A sounding's title is above its header row, after the sounding before it;
    its station block (with ``Observation time:``) below, before the next header row.
    """
    times = []
    for k, header in enumerate(headers):
        first = headers[k - 1] + 1 if k else 0
        last = headers[k + 1] if k + 1 < len(headers) else len(lines)
        above = [(n, line) for n, line in enumerate(lines[first:header], first + 1) if "Observations at" in line]
        info = _station_info(lines[header:last], header + 1)
        when = _observation_time(info.get("Observation time"), above[-1] if above else (0, ""), name)
        times.append("no time" if when is None else interp.iso(when))
    return times


def _check_levels(data: dict[str, np.ndarray], lines: list[int], name: str) -> None:
    """Refuse a row whose temperature is not air's, whose wind is no wind, or that is not above the row before.

    The temperature's range is the one every weather file's is held to
    (:func:`paratrooper.weather.units.check_temperature`); the wind blows
    from 0 to 360 degrees at a speed not below 0; and the layout lists the
    levels from the lowest up, so each height (``HGHT``) given is above the
    one given before it: a row below it is out of order, or a digit wrong.
    A blank cell is not checked (the level is dropped where it is needed).

    Raises
    ------
    WeatherError
        ``"weather"``, naming the line, the column and what it may hold.
    """
    check_temperature(data["TEMP"] + ZERO_CELSIUS, data["PRES"] * 100.0, "TEMP", "°C", name, lines)
    for column, low, high, unit in (("DRCT", 0.0, 360.0, "degrees"), ("SKNT", 0.0, math.inf, "knots")):
        values = data[column]
        bad = np.isfinite(values) & ((values < low) | (values > high))
        if bad.any():
            i = int(np.argmax(bad))
            allowed = f"from {low:g} to {high:g}" if math.isfinite(high) else f"at least {low:g}"
            raise WeatherError(
                "weather", f"line {lines[i]} of {name}: {column} is {values[i]:g}, it must be {allowed} [{unit}]"
            )
    given = np.flatnonzero(np.isfinite(data["HGHT"]))
    heights = data["HGHT"][given]
    falls = np.flatnonzero(np.diff(heights) <= 0)
    if falls.size:
        below, above = given[falls[0]], given[falls[0] + 1]
        raise WeatherError(
            "weather",
            f"line {lines[above]} of {name}: HGHT {data['HGHT'][above]:g} m is not above line {lines[below]}'s "
            f"{data['HGHT'][below]:g} m: a sounding lists its levels from the lowest up",
        )
    _check_thickness(data, lines, name)


#: How far a layer's thickness may be from the hypsometric one of its pressures and temperatures: a share and
#: metres. The archive computes HGHT from them (with the moisture, at most 1 % more), and rounds it to the metre.
THICKNESS_SLACK = (0.1, 2.0)


def _check_thickness(data: dict[str, np.ndarray], lines: list[int], name: str) -> None:
    """Refuse a layer whose thickness is not the one its pressures and temperatures give.

    Between two levels with pressure, height and temperature,
    ``Δz = (R·T̄/g₀)·ln(p₁/p₂)`` (the hypsometric equation, ``T̄`` the mean of
    the two temperatures) within :data:`THICKNESS_SLACK`: a height typed
    wrong (a 23-hPa layer 2 m thick) or in other units is caught where it is.
    """
    from paratrooper.physics.atmosphere import ISA_G0, ISA_R

    ok = np.flatnonzero(np.isfinite(data["PRES"]) & np.isfinite(data["HGHT"]) & np.isfinite(data["TEMP"]))
    if ok.size < 2:
        return
    p, z, temperature = data["PRES"][ok], data["HGHT"][ok], data["TEMP"][ok] + ZERO_CELSIUS
    mean = 0.5 * (temperature[1:] + temperature[:-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        expected = ISA_R * mean / ISA_G0 * np.log(p[:-1] / p[1:])
    share, metres = THICKNESS_SLACK
    thickness = np.diff(z)
    bad = np.flatnonzero(np.abs(thickness - expected) > share * np.abs(expected) + metres)
    if bad.size:
        k = int(bad[0])
        raise WeatherError(
            "weather",
            f"line {lines[ok[k + 1]]} of {name}: HGHT {z[k + 1]:g} m is {thickness[k]:.0f} m above line "
            f"{lines[ok[k]]}'s, where {p[k]:g} to {p[k + 1]:g} hPa at {mean[k]:.1f} K are {expected[k]:.0f} m thick "
            f"(the hypsometric equation, within {share:.0%} + {metres:g} m): a height typed wrong, or not in metres",
        )


def _station_info(lines: list[str], first: int = 1) -> dict[str, tuple[str, int]]:
    """The station block's ``Key: value`` lines: each value and its line (`lines` start at line `first`)."""
    info = {}
    for number, line in enumerate(lines, first):
        m = re.match(r"^\s*([A-Za-z][A-Za-z ]*[A-Za-z]):\s*(\S+)\s*$", line)
        if m:
            info[m.group(1)] = (m.group(2), number)
    return info


def _position(info: dict[str, tuple[str, int]], key: str, allowed: tuple[float, float], name: str) -> float:
    """The station's latitude or longitude (`key`) [deg], NaN if the file does not give it.

    One given outside `allowed` is refused: its distance from the point
    would be NaN, and a sounding farther than :data:`MAX_DISTANCE_KM` used.
    """
    if key not in info:
        return math.nan
    text, number = info[key]
    value = _number(text)
    low, high = allowed
    if not low <= value <= high:  # NaN too: a position given that is not a number
        raise WeatherError(
            "weather", f"line {number} of {name}: {key} {text!r} must be a number from {low:g} to {high:g} [deg]"
        )
    return value


def _number(text: str | None) -> float:
    try:
        return float(plain(text)) if text is not None else math.nan
    except ValueError:
        return math.nan


def _observation_time(stamp: tuple[str, int] | None, title: tuple[int, str], name: str) -> np.datetime64 | None:
    """``200222/1200`` (YYMMDD/HHMM) of the `stamp` line, or the `title` line's ``12Z 22 Feb 2020``; None if neither.

    Raises
    ------
    WeatherError
        ``"weather"``, naming the line, for an observation time that is no time.
    """
    titled, title_text = None, ""
    number, line = title
    m = re.search(r"(\d\d)Z (\d\d) (\w{3}) (\d{4})", line)
    if m and m.group(3) in _MONTHS:
        month, title_text = _MONTHS.index(m.group(3)) + 1, m.group(0)
        said = f"line {number} of {name}: the time {title_text!r}"
        titled = _moment(int(m.group(4)), month, int(m.group(2)), int(m.group(1)), 0, said)
    if stamp is None:
        return titled
    text, row = stamp
    m = re.match(r"^(\d\d)(\d\d)(\d\d)/(\d\d)(\d\d)$", text)
    if m is None:
        raise WeatherError("weather", f"line {row} of {name}: Observation time {text!r} is not YYMMDD/HHMM")
    yy, mo, dd, hh, mi = (int(g) for g in m.groups())
    year = 2000 + yy if yy < 70 else 1900 + yy
    stamped = _moment(year, mo, dd, hh, mi, f"line {row} of {name}: Observation time {text!r}")
    if titled is not None and titled != stamped:
        # one of the two was edited: the sounding of one time was read as the other's without a word
        raise WeatherError(
            "weather",
            f"line {row} of {name}: Observation time {text!r} is not the time of its title on line {number}, "
            f"{title_text!r}: mend one of the two",
        )
    return stamped


def _moment(year: int, month: int, day: int, hour: int, minute: int, shown: str) -> np.datetime64:
    """The time as ``datetime64[ns]``, or a WeatherError ``"weather"`` saying which of its parts is out of range."""
    try:
        moment = dt.datetime(year, month, day, hour, minute)
    except ValueError as exc:  # "month must be in 1..12", "day is out of range for month"
        raise WeatherError("weather", f"{shown} is not a time: {exc}") from None
    return interp.as_ns(np.datetime64(moment))


def sounding_profile(path: str | Path, *, lat: float, lon: float, time: np.datetime64, member: int | None) -> Profile:
    """The sounding of `path` as a profile, its levels as they are, lowest first.

    Levels without a pressure, height, temperature or wind are dropped; the notes say how many,
    and how far the station and its time are from the point and time asked.

    Raises
    ------
    WeatherError
        ``"member"`` if a member is asked for; ``"weather"`` as
        :func:`read_sounding`, or with fewer than two complete levels;
        ``"lat"`` for a station more than :data:`MAX_DISTANCE_KM` from the
        point, ``"time"`` for a launch more than :data:`MAX_HOURS` from the
        time (a file that gives no station position is used with a note).
    """
    path = Path(path)
    name = interp.file_name(path)
    if member is not None:
        raise WeatherError("member", f"{name} is a sounding, it has no ensemble members")
    s = read_sounding(path)
    d = s.data
    complete = np.all([np.isfinite(d[c]) for c in REQUIRED], axis=0)
    notes = []
    if not complete.all():
        notes.append(
            f"levels: {int((~complete).sum())} of {complete.size} dropped, without a pressure, height, temperature or wind"
        )
    pressure = d["PRES"][complete] * 100.0
    # the heights against the pressures, as a grid's geopotential is held (heights in feet put 300 hPa at 30 km)
    check_geopotential(d["HGHT"][complete], pressure, "HGHT", "m", name)
    altitude = np.asarray(geometric_altitude(d["HGHT"][complete]), dtype=float)
    temperature = d["TEMP"][complete] + ZERO_CELSIUS
    north, east = components(d["SKNT"][complete] * KNOT, d["DRCT"][complete], 0.0)
    humidity = None
    if "MIXR" in d:
        mixing = d["MIXR"][complete] / 1000.0
        mixing = np.where(mixing >= 0.0, mixing, np.nan)  # a negative mixing ratio is none: dry air there
        dry = ~np.isfinite(mixing)
        humidity = np.where(dry, 0.0, mixing / (1.0 + mixing))  # q = w/(1 + w)
        notes.append(
            "density: p/(R·Tv) with the virtual temperature from MIXR"
            + (f" (dry air at {int(dry.sum())} levels without it)" if dry.any() else "")
        )
    else:
        notes.append("density: p/(R·T) of dry air (no MIXR column)")
    rho = interp.density(pressure, temperature, humidity)
    # lowest first already: read_sounding refuses a height not above the one before it
    columns = np.vstack([pressure, altitude, north, east, temperature, rho])
    if columns.shape[1] < 2:
        raise WeatherError("weather", f"{name} has fewer than two levels with pressure, height, temperature and wind")
    notes.append("altitude: geometric, from HGHT (geopotential metres) with the ICAO Earth radius 6356766 m")
    notes.append("wind: SKNT [knots] from DRCT [degrees true]")
    hours = float((interp.as_ns(time) - s.time) / np.timedelta64(1, "s")) / 3600.0
    station = f"station {s.station}" if s.station else "the station"
    where = station
    # the observation's time against the time asked: "+1.5 h" read as the observation 1.5 h after it
    when = (
        "at the time asked"
        if round(hours, 1) == 0
        else f"{abs(hours):.1f} h {'before' if hours > 0 else 'after'} the time asked"
    )
    if math.isfinite(s.lat) and math.isfinite(s.lon):
        from paratrooper.io.geo import GeoPoint, inverse

        # a point given in 0..360 is the same point in -180..180, which the geodesic takes
        km = float(inverse(GeoPoint(lat, interp.signed_longitude(lon)), s.lat, s.lon)[0]) / 1000.0
        where += f" at {s.lat:g}, {s.lon:g}, {km:.1f} km from the point"
        if km > MAX_DISTANCE_KM:
            raise WeatherError(
                "lat",
                f"the point {lat:g}, {lon:g} is {beside(km, MAX_DISTANCE_KM)} km from {station} of {name}, "
                f"at {s.lat:g}, {s.lon:g}: a sounding is used within {MAX_DISTANCE_KM:g} km of its station",
            )
    else:
        where += " (the file gives no position: its distance from the point is not known)"
    if abs(hours) > MAX_HOURS:
        raise WeatherError(
            "time",
            f"the sounding of {name} was observed {interp.iso(s.time)}, {beside(abs(hours), MAX_HOURS)} h "
            f"{'before' if hours > 0 else 'after'} {interp.iso(time)}: a sounding is used within {MAX_HOURS:g} h "
            "of its launch",
        )
    notes.append(f"sounding: {where}, observed {interp.iso(s.time)}, {when}; used as it is")
    return Profile.from_columns(
        columns,
        source=str(path),
        lat=lat,
        lon=interp.signed_longitude(lon),
        time=interp.iso(time),
        member=None,
        file_times=(interp.iso(s.time),),
        grid_spacing=None,
        notes=tuple(notes),
    )
