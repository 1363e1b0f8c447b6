"""The weather over one point at one time: the value object every reader returns."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.physics.atmosphere import TabulatedAtmosphere
from paratrooper.validation import LIMITS, check_rows, source_where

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
        The file read (its name, for messages and outputs).
    lat, lon : float
        The point [deg], longitude in −180..180.
    time : str
        The time interpolated to, ISO 8601 UTC (``"2020-02-22T06:00:00Z"``).
    member : int or None
        The ensemble member, or None for a file without members.
    file_times : tuple of str
        Every time the file holds, ISO 8601 UTC.
    grid_spacing : tuple of float or None
        The file's latitude and longitude spacing [deg]; None for a sounding.
    notes : tuple of str
        What the reader had to decide (levels dropped, fields missing), one
        line each, for the user.

    Raises
    ------
    ParameterError
        ``"weather"`` if the columns differ in length, hold fewer than two
        levels or non-finite numbers, or the altitudes do not increase; or
        the levels are what no jump's tables may hold (the limits are
        theirs): a wind faster than ``wind_x``'s limit (150 m/s), or an
        atmosphere that :class:`~paratrooper.physics.atmosphere.TabulatedAtmosphere`
        refuses (a temperature, pressure or density not > 0, a density far
        from ``p/(R·T)``, a pressure that does not fall with height).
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
        where = source_where(self.source)
        sizes = []
        for name, _unit in COLUMNS:
            values = tuple(float(v) for v in getattr(self, name))
            if not all(math.isfinite(v) for v in values):
                raise ParameterError("weather", f"{name}{where} must hold finite numbers only")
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
        object.__setattr__(self, "notes", tuple(self.notes))
        object.__setattr__(self, "file_times", tuple(self.file_times))

    @classmethod
    def from_columns(cls, columns: Any, **meta: Any) -> Profile:
        """A profile from an array whose rows are the :data:`COLUMNS` in their order, one column per level.

        `meta` are the other fields (``source``, ``lat``, ``notes``, ...).
        """
        rows = np.asarray(columns, dtype=float)
        if rows.ndim != 2 or rows.shape[0] != len(COLUMNS):
            raise ParameterError("weather", f"needs {len(COLUMNS)} rows of columns, got an array of shape {rows.shape}")
        values: dict[str, Any] = {name: tuple(row) for (name, _), row in zip(COLUMNS, rows, strict=True)}
        return cls(**values, **meta)
