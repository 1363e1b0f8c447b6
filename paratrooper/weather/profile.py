"""The weather over one point at one time: the value object every reader returns."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.io.geo import check_latitude, check_longitude
from paratrooper.physics.atmosphere import TabulatedAtmosphere
from paratrooper.validation import (
    LIMITS,
    check_column,
    check_number,
    check_rows,
    is_real,
    is_sequence,
    is_whole,
    number_array,
    shown,
    source_where,
)
from paratrooper.weather.interpolate import check_time

#: The columns of a profile, lowest level first, with their units.
COLUMNS: tuple[tuple[str, str], ...] = (
    ("pressure", "Pa"),
    ("altitude", "m"),
    ("wind_north", "m/s"),
    ("wind_east", "m/s"),
    ("temperature", "K"),
    ("density", "kg/m³"),
)


@dataclass(frozen=True)
class Profile:
    """Weather at the levels of a file, over one point at one time.

    Parameters
    ----------
    pressure : tuple of float
        Pressure of each level [Pa].
    altitude : tuple of float
        Geometric altitude above sea level of each level [m], strictly increasing.
    wind_north, wind_east : tuple of float
        Wind toward the north and toward the east [m/s] (the direction the air
        moves toward, as ERA5's ``v`` and ``u``).
    temperature : tuple of float
        Air temperature [K].
    density : tuple of float
        Air density [kg/m³].
    source : str
        The file read (its name, for messages and outputs); ``""`` for none.
    lat, lon : float
        The point [deg], latitude in −90..90, longitude in −180..180; nan
        (the default) for a point not known.
    time : str
        The time interpolated to, ISO 8601 UTC (``"2020-02-22T06:00:00Z"``);
        ``""`` for a time not known.
    member : int or None
        The ensemble member (any whole number, as the file numbers them), or
        None for a file without members.
    file_times : tuple of str
        Every time the file holds, ISO 8601 UTC.
    grid_spacing : tuple of float or None
        The file's latitude and longitude spacing [deg], each at least 0 and
        at most 180 and 360 (nan for an axis of one point); None for a sounding.
    notes : tuple of str
        What the reader had to decide (levels dropped, fields missing), one
        line each, for the user.

    Raises
    ------
    ParameterError
        ``"weather"`` if a column is not a list (or array) of finite numbers
        (a bool is not one), the columns differ in length, hold fewer than two
        levels, or the altitudes do not increase; or
        the levels are what no jump's tables may hold (the limits are
        theirs): a wind faster than ``wind_x``'s limit (150 m/s), or an
        atmosphere that :class:`~paratrooper.physics.atmosphere.TabulatedAtmosphere`
        refuses (a temperature, pressure or density not > 0, a density far
        from ``p/(R·T)``, a pressure that does not fall with height).
        The other fields by their own names: ``"source"`` if not a str;
        ``"lat"`` or ``"lon"`` if not nan nor a latitude or longitude in
        range; ``"time"`` or ``"file_times"`` if not ``""`` (the time only) nor
        an ISO 8601 time; ``"member"`` if neither None nor a whole number;
        ``"grid_spacing"`` if neither None nor two spacings in range;
        ``"notes"`` if not a list of str (a str alone is not one).
    """

    pressure: tuple[float, ...]
    altitude: tuple[float, ...]
    wind_north: tuple[float, ...]
    wind_east: tuple[float, ...]
    temperature: tuple[float, ...]
    density: tuple[float, ...]
    source: str = ""
    lat: float = math.nan
    lon: float = math.nan
    time: str = ""
    member: int | None = None
    file_times: tuple[str, ...] = ()
    grid_spacing: tuple[float, float] | None = None
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if not isinstance(self.source, str):
            raise ParameterError("source", f"must be a str (the file's name), got {shown(self.source)}")
        where = source_where(self.source)
        sizes = []
        for name, _unit in COLUMNS:
            # the rule of every table of numbers by altitude, the wind and atmosphere tables made of it included
            values = check_column("weather", name, getattr(self, name), where)
            object.__setattr__(self, name, values)
            sizes.append(len(values))
        check_rows("weather", sizes, where, rows="levels")
        if np.any(np.diff(self.altitude) <= 0):
            raise ParameterError("weather", f"altitudes{where} must increase from the lowest level up")
        # the limits a jump's own tables hold these numbers to, so that a file is refused as the
        # weather it is, before the wind and atmosphere tables made of it would be (naming options not typed)
        wind = LIMITS["wind_speed"]  # a speed within it gives components within wind_x's on any heading
        speed = np.hypot(self.wind_north, self.wind_east)
        if np.any(speed > wind.high):
            i = int(np.argmax(speed > wind.high))
            raise ParameterError(
                "weather",
                f"the wind{where} must be at most {wind.high:g} {wind.unit} at every level ({wind.reason}); "
                f"at {self.altitude[i]:.0f} m ({self.pressure[i] / 100:g} hPa) it is {speed[i]:.6g} {wind.unit}",
            )
        try:
            TabulatedAtmosphere(self.altitude, self.temperature, self.pressure, self.density, self.source or None)
        except ParameterError as exc:
            raise ParameterError("weather", exc.message) from None
        self._check_meta()

    def _check_meta(self) -> None:
        """Check the fields that say where and when the profile is (see the class's Raises)."""
        for name, check in (("lat", check_latitude), ("lon", check_longitude)):
            value = getattr(self, name)
            object.__setattr__(self, name, math.nan if _is_nan(value) else check(name, value))
        if not isinstance(self.time, str) or self.time:  # "": a time not known
            check_time("time", self.time)
        if self.member is not None:
            if not is_whole(self.member):
                raise ParameterError(
                    "member", f"must be a whole number (the file's ensemble member) or None, got {shown(self.member)}"
                )
            object.__setattr__(self, "member", int(self.member))
        file_times = _texts("file_times", self.file_times, "ISO 8601 times")
        for text in file_times:
            check_time("file_times", text)
        object.__setattr__(self, "file_times", file_times)
        if self.grid_spacing is not None:
            object.__setattr__(self, "grid_spacing", _spacing(self.grid_spacing))
        object.__setattr__(self, "notes", _texts("notes", self.notes, "lines of text"))

    @classmethod
    def from_columns(cls, columns: Any, **meta: Any) -> Profile:
        """A profile from an array whose rows are the :data:`COLUMNS` in their order, one column per level.

        `meta` are the other fields (``source``, ``lat``, ``notes``, ...).
        """
        rows = number_array(columns)
        if rows is None:
            names = ", ".join(name for name, _ in COLUMNS)
            raise ParameterError("weather", f"needs {len(COLUMNS)} rows of numbers ({names}), got {shown(columns)}")
        if rows.ndim != 2 or rows.shape[0] != len(COLUMNS):
            raise ParameterError("weather", f"needs {len(COLUMNS)} rows of columns, got an array of shape {rows.shape}")
        values: dict[str, Any] = {name: tuple(row) for (name, _), row in zip(COLUMNS, rows, strict=True)}
        return cls(**values, **meta)


def _is_nan(value: Any) -> bool:
    """Whether `value` is a NaN number (the value of a field not known); an int beyond any float is not."""
    return is_real(value) and not is_whole(value) and bool(value != value)


def _texts(name: str, value: Any, what: str) -> tuple[str, ...]:
    """`value`, a list (or tuple) of str, as a tuple; a :class:`ParameterError` naming `name` otherwise.

    A str alone is no list of them: iterated, ``"abc"`` was three lines.
    """
    if not is_sequence(value):
        raise ParameterError(name, f"must be a list of str ({what}), got {shown(value)}")
    wrong = next((v for v in value if not isinstance(v, str)), None)
    if wrong is not None:
        raise ParameterError(name, f"must be a list of str ({what}), got an item {shown(wrong)}")
    return tuple(str(v) for v in value)


def _spacing(value: Any) -> tuple[float, float]:
    """A grid's latitude and longitude spacing [deg] as two floats (nan for an axis of one point), or a ParameterError."""
    if not is_sequence(value) or len(value) != 2:
        raise ParameterError(
            "grid_spacing", f"must be two numbers (latitude, longitude spacing) [degrees] or None, got {shown(value)}"
        )
    out = []
    for item, high in zip(value, (180.0, 360.0), strict=True):
        if _is_nan(item):
            out.append(math.nan)
        else:
            out.append(check_number("grid_spacing", item, "degrees", low=0.0, low_inclusive=True, high=high))
    return out[0], out[1]
