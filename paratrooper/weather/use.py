"""A profile as the jump's wind and atmosphere: real weather as the normal input of a jump.

A :class:`~paratrooper.weather.profile.Profile` holds the file's levels
over one point at one time, with heights above sea level and winds toward
the north and the east. :func:`weather_jump` makes it the jump's wind and
atmosphere:

- **the wind** goes through the one path that turns a map-frame table into
  the jump's frame, :func:`paratrooper.physics.wind.components` (a
  ``speed,direction`` wind table with ``--heading``): each level's speed and
  the true direction the wind blows from, with the aircraft's true track.
  Below the lowest level the wind is held at its value there (a row at the
  jump's ground), as a wind table holds its end values, down to at most
  :data:`~paratrooper.physics.wind.MAX_HELD_BELOW` below it: a ground lower than that is refused
  (:func:`check_ground`);
- **the atmosphere** is a :class:`~paratrooper.physics.atmosphere.TabulatedAtmosphere`
  of the profile's altitude, temperature, pressure and density, continued
  on the standard lapse rate beyond its levels (above them down to the
  standard tropopause's 216.65 K, isothermal beyond).

Heights in the file are above sea level, as the jump's axis is: the jump's
``ground_elevation`` places its ground in the profile, with no shift.
The readers of the files are :mod:`paratrooper.weather.read` (the optional
extra ``weather``), imported only when a file is read.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta, timezone
from pathlib import Path
from typing import Any

from paratrooper.errors import ParameterError
from paratrooper.io.files import file_origin
from paratrooper.physics.atmosphere import TabulatedAtmosphere
from paratrooper.physics.wind import MAX_HELD_BELOW, WindTable, components, held_below
from paratrooper.validation import check_heading, check_kind, check_limited
from paratrooper.weather.interpolate import file_name, iso, members_text, speed_direction
from paratrooper.weather.profile import Profile

__all__ = [
    "Weather",
    "check_ground",
    "describe_file",
    "ground_note",
    "iso_time",
    "load_profile",
    "member_changes",
    "parse_duration",
    "parse_time",
    "profile_atmosphere",
    "profile_wind",
    "sweep_times",
    "weather_jump",
    "weather_notes",
]

#: Most times a sweep plans (a week of hourly forecasts).
MAX_SWEEP_TIMES = 169


def profile_wind(profile: Profile, heading: float, ground: float | None = None) -> WindTable:
    """The profile's wind as a table in the jump's frame, for an aircraft on true track `heading` [degrees].

    Parameters
    ----------
    profile : Profile
        The levels, winds toward the north and the east [m/s].
    heading : float
        The aircraft's true track [degrees, 0 to 360]: the jump's +x.
    ground : float, optional
        The jump's ground [m above sea level]: below the lowest level the
        wind is held, written as a row there.

    Notes
    -----
    Each level's wind becomes a speed and the direction it blows from
    (:func:`paratrooper.weather.interpolate.speed_direction`) and then the jump's components by
    :func:`paratrooper.physics.wind.components`, the function a
    ``speed,direction`` wind table goes through with ``--heading``:
    ``w_x = −w·cos(θ − ψ)``, ``w_z = −w·sin(θ − ψ)``.
    """
    check_kind(profile, Profile, "profile", "a weather Profile (load_profile)")
    heading = check_heading("heading", heading)  # a NaN heading was blamed on the file's wind_x column
    if ground is not None:
        ground = check_limited("ground_elevation", ground)
        check_ground(profile, ground)  # a ground 5 km below the lowest level held its wind all the way down
    speed, frm = speed_direction(profile.wind_north, profile.wind_east)
    x, z = components(speed, frm, heading)
    altitude, wx, wz = list(profile.altitude), [float(v) for v in x], [float(v) for v in z]
    if ground is not None and ground < altitude[0]:
        altitude, wx, wz = [ground, *altitude], [wx[0], *wx], [wz[0], *wz]
    origin = file_origin(profile.source) if profile.source else None
    return WindTable(tuple(altitude), tuple(wx), tuple(wz), profile.source or None, origin)


def check_ground(profile: Profile, ground: float) -> None:
    """Refuse a ground [m above sea level] more than :data:`~paratrooper.physics.wind.MAX_HELD_BELOW` below the profile's lowest level.

    Raises
    ------
    ParameterError
        ``"weather"``, naming both heights, the margin and ``--ground-elevation``.
    """
    lowest = profile.altitude[0]
    if ground < lowest - MAX_HELD_BELOW:
        raise ParameterError(
            "weather",
            # to the decimetre: 250.2 m below was "250 m below ..., at most 250 m"
            f"the ground at {ground:.1f} m is {lowest - ground:.1f} m below the lowest level of the profile of "
            f"{_named(profile)} ({lowest:.1f} m): the wind is held at the lowest level's at most "
            f"{MAX_HELD_BELOW:g} m below it, farther down it is not known; give the ground's elevation "
            "(--ground-elevation)",
        )


def _named(profile: Profile) -> str:
    """The file of `profile` as the weather's messages name it (:func:`~paratrooper.weather.interpolate.file_name`)."""
    return file_name(profile.source) if profile.source else "the file"


def ground_note(profile: Profile, ground: float) -> str | None:
    """The note that the wind is held below the profile's lowest level down to the `ground` [m], or None if it is not."""
    return held_below(profile.altitude[0], ground, "the lowest level")


def profile_atmosphere(profile: Profile) -> TabulatedAtmosphere:
    """The profile's altitude, temperature, pressure and density as an atmosphere table."""
    origin = file_origin(profile.source) if profile.source else None
    return TabulatedAtmosphere(
        profile.altitude, profile.temperature, profile.pressure, profile.density, profile.source or None, origin
    )


def weather_jump(jump: Any, profile: Profile, heading: float) -> Any:
    """`jump` under the profile's wind and (when its drag has areas) atmosphere.

    Parameters
    ----------
    jump : Jump
        The jump; its ``wind_scale`` and ``wind_turn`` stay, laid over the
        file's wind (a forecast's error).
    profile : Profile
        The weather over the jump's point at its time.
    heading : float
        The aircraft's true track [degrees].

    Raises
    ------
    ParameterError
        ``"weather"`` if the profile's highest level is below the exit
        altitude (both heights named), or the jump's ground is more than
        :data:`~paratrooper.physics.wind.MAX_HELD_BELOW` below its lowest level (:func:`check_ground`).
    """
    from paratrooper.scenario.jump import Jump

    check_kind(jump, Jump, "jump", "a paratrooper.Jump")
    check_kind(profile, Profile, "profile", "a weather Profile (load_profile)")
    check_ground(profile, jump.ground_elevation)
    top = profile.altitude[-1]
    if top < jump.exit.altitude:
        raise ParameterError(
            "weather",
            f"the profile of {_named(profile)} reaches {top:.0f} m, below the exit altitude "
            f"{jump.exit.altitude:.0f} m: it must reach the exit",
        )
    changes: dict[str, Any] = {
        "wind_table": profile_wind(profile, heading, jump.ground_elevation),
        "wind_x": None,
        "wind_z": None,
        "wind_profile": "uniform",
    }
    if jump.uses_density:
        changes.update(atmosphere=TabulatedAtmosphere.kind, atmosphere_table=profile_atmosphere(profile))
    return dataclasses.replace(jump, **changes)


def member_changes(jump: Any, profiles: dict[Any, Profile], heading: float) -> dict[int, dict[str, Any]]:
    """Each member's jump parameters (its wind table and atmosphere table) for `jump`: the ensemble of a dispersion.

    Raises
    ------
    ParameterError
        As :func:`weather_jump`, for a member whose profile stops below the exit.
    """
    out: dict[int, dict[str, Any]] = {}
    for member, profile in profiles.items():
        made = weather_jump(jump, profile, heading)
        changes: dict[str, Any] = {"wind_table": made.flat["wind_table"]}
        if made.flat["atmosphere_table"] is not None:
            changes.update(atmosphere=TabulatedAtmosphere.kind, atmosphere_table=made.flat["atmosphere_table"])
        out[int(member if member is not None else 0)] = changes
    return out


def weather_notes(jump: Any, profile: Profile) -> list[str]:
    """What the user should know about the weather of `jump` (the reader's notes, and the ends of the levels used)."""
    notes = [*profile.notes, *filter(None, [ground_note(profile, jump.ground_elevation)])]
    table = jump.flat["atmosphere_table"]
    if table is not None:
        note = table.outside(jump.ground_elevation, jump.exit.altitude)
        if note is not None:
            notes.append(note)
    elif not jump.uses_density:
        notes.append("the drag is given as lumped coefficients, which hold their own density: the file's is not used")
    return notes


# --- times ------------------------------------------------------------------------------------------

_DURATION = re.compile(r"^\s*((?:\d+(?:\.\d*)?|\.\d+)(?:e[+-]?\d+)?)\s*(s|min|m|h|d)?\s*$", re.IGNORECASE)
_UNITS = {"s": 1.0, "m": 60.0, "min": 60.0, "h": 3600.0, "d": 86400.0}


def parse_time(text: Any, name: str = "time") -> datetime:
    """An ISO 8601 time (``2020-02-22T06:00``, ``...Z`` or ``...+01:00``) as an aware UTC datetime; naive is UTC.

    The weather reader's own rule (:func:`paratrooper.weather.interpolate.utc_datetime`), its error naming `name`.
    """
    from paratrooper.errors import WeatherError
    from paratrooper.weather.interpolate import utc_datetime

    try:
        moment = utc_datetime(text)
    except WeatherError as exc:
        raise ParameterError(name, exc.message) from None
    return moment.replace(tzinfo=timezone.utc)


def iso_time(moment: datetime) -> str:
    """`moment` as ISO 8601 UTC, as a profile writes it (``2020-02-22T06:00:00Z``; :func:`~paratrooper.weather.interpolate.iso`)."""
    return iso(moment.astimezone(timezone.utc).replace(tzinfo=None))


def parse_duration(text: Any, name: str = "every") -> timedelta:
    """A positive duration: a number of seconds, or with a unit ``s``, ``min`` (or ``m``), ``h``, ``d`` (``1h``, ``30min``)."""
    match = _DURATION.match(text) if isinstance(text, str) else None
    if match is None:
        raise ParameterError(name, f"must be a positive duration such as 1h, 30min or 900s, got {text!r}")
    seconds = float(match.group(1)) * _UNITS[(match.group(2) or "s").lower()]
    # a file's times are hours apart, so a step under a second plans one weather over and over; a timedelta
    # holds at most its own largest, and a finer step than its microsecond was 0 and divided by
    # whole days: timedelta.max's seconds, as a float, round up past it (1e9 d was taken, then overflowed)
    longest = timedelta.max.days * 86400.0
    if not 1.0 <= seconds <= longest:  # 1e308h too: positive, and beyond what a duration holds
        raise ParameterError(
            name, f"must be a duration from 1 s to {timedelta.max.days} d, such as 1h, 30min or 900s, got {text!r}"
        )
    return timedelta(seconds=seconds)


def sweep_times(
    start: Any, end: Any, every: Any = "1h", *, names: dict[str, tuple[str, str]] | None = None
) -> list[str]:
    """The times from `start` to `end`, both included, every `every` (ISO 8601 UTC strings).

    Parameters
    ----------
    start, end : str or datetime-like
        The first and the last time planned (UTC).
    every : str
        The step, a positive duration such as ``"1h"`` or ``"30min"``.
    names : dict, optional
        How the caller names ``start``, ``end`` and ``every`` in its
        refusals: each a (parameter, word) pair. By default the keywords
        themselves; the command line's are ``--times`` (START, END) and
        ``--every``.

    Raises
    ------
    ParameterError
        Named `end` if it is before `start`, or not a whole number of steps
        after it; `every` if it is not a positive duration, or the sweep would
        plan more than :data:`MAX_SWEEP_TIMES` times; `start` or `end` if it
        is no time.
    """
    n = {"start": ("start", "start"), "end": ("end", "end"), "every": ("every", "every"), **(names or {})}
    (start_name, start_word), (end_name, end_word), (every_name, every_word) = n["start"], n["end"], n["every"]
    first, last = parse_time(start, start_name), parse_time(end, end_name)
    step = parse_duration(every, every_name)
    if last < first:
        raise ParameterError(
            end_name, f"{end_word} ({iso_time(last)}) must not be before {start_word} ({iso_time(first)})"
        )
    count = int((last - first) / step) + 1
    if count > MAX_SWEEP_TIMES:
        raise ParameterError(every_name, f"plans {count} times, at most {MAX_SWEEP_TIMES}: give a longer {every_word}")
    if first + (count - 1) * step != last:  # both ends are planned: an END between two steps was dropped
        raise ParameterError(
            end_name,
            f"{end_word} ({iso_time(last)}) is not a whole number of {every_word} steps after {start_word} "
            f"({iso_time(first)}): the steps end at {iso_time(first + (count - 1) * step)}; give an {end_word} on "
            f"them or another {every_word}",
        )
    return [iso_time(first + i * step) for i in range(count)]


#: How the command line names a sweep's times in its refusals (:func:`sweep_times`).
SWEEP_OPTIONS = {"start": ("--times", "START"), "end": ("--times", "END"), "every": ("--every", "--every")}


# --- the file -------------------------------------------------------------------------------------------


def describe_file(path: str | Path) -> Any:
    """What the file holds: its times, members and grid (:func:`paratrooper.weather.read.describe`)."""
    from paratrooper.weather.read import describe

    return describe(path)


def load_profile(path: str | Path, lat: float, lon: float, time: str, member: int | None = None) -> Profile:
    """The profile over (`lat`, `lon`) [degrees] at `time` (ISO 8601) of `member` (:func:`~paratrooper.weather.read.read_profile`)."""
    from paratrooper.weather.read import read_profile

    return read_profile(path, lat=lat, lon=lon, time=time, member=member)


def file_times(info: Any) -> list[datetime]:
    """The times a file holds (its ``FileInfo.times``), as UTC datetimes."""
    return [parse_time(t, "weather") for t in getattr(info, "times", ())]


def file_members(info: Any) -> tuple[int, ...]:
    """The members a file holds (its ``FileInfo.members``); empty for a file without members."""
    members = getattr(info, "members", None)
    return tuple(int(m) for m in members) if members else ()


def check_times(info: Any, times: Sequence[str], path: Any, option: str = "time") -> None:
    """Every one of `times` within the file's range, or a ParameterError naming the range."""
    held = file_times(info)
    if (
        not held or getattr(info, "format", None) == "sounding"
    ):  # a sounding's one time: its reader refuses a time farther from it than a launch's interval
        return
    import numpy as np

    from paratrooper.errors import WeatherError
    from paratrooper.weather.read import held_time
    from paratrooper.weather.read import parse_time as file_time

    first, last = min(held), max(held)
    stamps = np.sort(np.asarray([file_time(t) for t in held], dtype="datetime64[ns]"))
    for text in times:
        moment = parse_time(text, option)
        if not first <= moment <= last:
            raise ParameterError(
                option,
                f"{iso_time(moment)} is outside the times of {file_name(path)}: {iso_time(first)} to {iso_time(last)}",
            )
        try:  # a time in a hole of the file's times, found before any solve (a sweep's later hours too)
            held_time(stamps, file_time(moment), file_name(path))
        except WeatherError as exc:
            raise ParameterError(option, exc.message) from None


def check_member(info: Any, member: int | None, path: Any, option: str = "member") -> None:
    """`member` one of the file's members (None for a file without any), or a ParameterError naming them (and `option`)."""
    members = file_members(info)
    if member is None:
        return
    if not members:
        raise ParameterError(option, f"{file_name(path)} has no ensemble members: give no member")
    if member not in members:
        raise ParameterError(option, f"{file_name(path)} has members {members_text(members)}, not {member}")


@dataclass(frozen=True)
class Weather:
    """A weather file asked for over one point: the file, the time, the point, the member(s).

    Parameters
    ----------
    file : Path
        The file.
    time : str
        The time, ISO 8601 UTC.
    lat, lon : float
        The point [degrees].
    member : int or None
        One member of an ensemble, or None (a file without members, or all of them).
    members : tuple of int
        Every member (``--members all``), or empty for one profile.
    """

    file: Path
    time: str
    lat: float
    lon: float
    member: int | None = None
    members: tuple[int, ...] = ()

    def profiles(self, source: Any = None) -> dict[int | None, Profile]:
        """The profile of each member asked for (one, keyed by its member or None).

        `source` is the file already open (:meth:`open`), as a sweep reads
        it at every time; otherwise the file is opened once for all the members.
        """
        if source is None:
            with self.open() as opened:
                return self.profiles(opened)
        wanted = self.members or (self.member,)
        return {m: source.profile(lat=self.lat, lon=self.lon, time=self.time, member=m) for m in wanted}

    def open(self) -> Any:
        """The file opened once (:class:`~paratrooper.weather.read.WeatherFile`, a context manager)."""
        from paratrooper.weather.read import WeatherFile

        return WeatherFile(self.file)

    def at(self, time: str) -> Weather:
        """The same file, point and member(s) at another time."""
        return dataclasses.replace(self, time=time)

    def parameters(self, profile: Profile | None = None) -> dict[str, Any]:
        """The output's ``weather`` parameters: the file, the time, the point and the member(s)."""
        out: dict[str, Any] = {
            "file": str(self.file),
            "time": self.time if profile is None or not profile.time else profile.time,
            "lat": self.lat,
            "lon": self.lon,
            "member": self.member,
        }
        if self.members:
            out["members"] = list(self.members)
        return out
