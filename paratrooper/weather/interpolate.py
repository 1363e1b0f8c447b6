"""How a weather file's fields become the profile over a point: every interpolation rule, in one place.

Notes
-----
A gridded file (NetCDF, GRIB) holds fields on pressure levels, on a grid
of latitudes and longitudes, at a few times. The profile over the point
``(φ, λ)`` at time ``t`` is made on the file's own pressure levels:

1. **Horizontal**, bilinear in latitude and longitude between the four grid
   points around the point (:func:`bracket`): with ``a = (φ − φ₀)/(φ₁ − φ₀)``
   and ``b = (λ − λ₀)/(λ₁ − λ₀)``,
   ``f = (1−a)(1−b)·f₀₀ + (1−a)·b·f₀₁ + a·(1−b)·f₁₀ + a·b·f₁₁``, on each
   pressure level (a constant-pressure surface), for every field.
2. **Time**, linear between the file's two nearest times ``t₀ ≤ t ≤ t₁``:
   ``f = (1−w)·f(t₀) + w·f(t₁)`` with ``w = (t − t₀)/(t₁ − t₀)``; a time
   outside the file's range is refused, never extrapolated, and so is a
   time between two file times more than :data:`MAX_GAP_STEPS` of the
   file's usual (median) steps apart (:func:`time_gap`): a file of the
   hours 10 to 17 UTC of each day holds nothing of the night, and a line
   across its 17 hours is no weather that was.
3. **Altitude**: the geopotential ``Φ`` [m²/s²] (ECMWF's ``z``) divided by
   ``g₀ = 9.80665 m/s²`` is the geopotential height ``H`` (NOAA's ``gh`` is
   ``H`` already), and the geometric altitude above sea level is
   ``h = r₀·H/(r₀ − H)`` with the ICAO Earth radius ``r₀ = 6 356 766 m``
   (:func:`paratrooper.physics.atmosphere.geometric_altitude`). ``Φ`` is
   interpolated (steps 1 and 2) before it is converted.
4. **Density** of each level, ``ρ = p/(R·T_v)`` with the gas constant of dry
   air ``R = 287.052 87 J/(kg·K)``, where ``T_v = T·(1 + (1/ε − 1)·q)`` is the
   virtual temperature of air of specific humidity ``q`` [kg/kg] and
   ``ε = R/R_v = 0.621 97`` (:func:`density`); ``T_v = T`` when the file holds
   no humidity.
5. **Between levels** (:func:`between_levels`): wind and temperature are
   linear in geometric altitude, the pressure is linear in its logarithm,
   ``ln p = ln p₀ + (ln p₁ − ln p₀)·(h − h₀)/(h₁ − h₀)``, which is exact for
   an isothermal layer and within 0.01 % of the hydrostatic pressure for a
   1-km layer with a lapse of 6.5 K/km.

6. **Without temperature or geopotential** (a file of winds alone): the
   standard atmosphere stands in for what the file lacks, entered by the
   one thing every level gives exactly, its pressure ``p``: the level's
   pressure altitude ``h_p(p)``, where the ICAO standard atmosphere has
   that pressure (:func:`paratrooper.physics.atmosphere.pressure_altitude`),
   is its altitude when the file has no ``z`` or ``gh``, and
   ``T = T_ISA(h_p)`` its temperature when it has no ``t``, so that its
   density ``p/(R·T)`` is the standard atmosphere's at that pressure. The
   standard temperature at the level's geometric altitude would pair the
   file's pressure with the temperature of another pressure, and give a
   density that is neither the real air's nor the standard air's. What it
   costs: the density is off by ``ΔT/T``, 0.35 % for each kelvin the real
   air differs from the standard; without a geopotential the altitude is
   off by the layers' thickness error, ``Δh/h ≈ ΔT/T``, 3.5 % of the height
   for 10 K, plus 8.3 m for each hPa the surface pressure differs from
   1013.25 hPa. The profile's notes say when either is used.

The same rules hold for every format; a radiosonde sounding is one point
at one time, so only steps 3 to 5 apply (its ``HGHT`` column is the
geopotential height).

References
----------
.. [1] ICAO (1993). *Manual of the ICAO Standard Atmosphere*, Doc 7488/3,
   eqs. (8) and (10): geopotential height and the gas constant of air.
.. [2] Wallace, J. M. & Hobbs, P. V. (2006). *Atmospheric Science: An
   Introductory Survey*, 2nd ed., Academic Press, §3.1.1 (virtual
   temperature, ε = 0.622).
.. [3] ECMWF (2023). *ERA5: data documentation*, "Geopotential" and
   "Pressure levels": ``z`` is the geopotential, divide by g₀ for height.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from collections.abc import Sequence
from typing import Any

import numpy as np

from paratrooper.angles import compass, signed
from paratrooper.errors import ParameterError, WeatherError
from paratrooper.physics.atmosphere import ISA_R
from paratrooper.validation import kind_shown

#: The latitudes [deg] a point or a station may have.
LATITUDE_RANGE: tuple[float, float] = (-90.0, 90.0)
#: The longitudes [deg] a point or a station may have: east of Greenwich to 180 and west to -180, or 0 to 360.
LONGITUDE_RANGE: tuple[float, float] = (-180.0, 360.0)
#: Gas constant of water vapour R_v [J/(kg·K)] (Wallace & Hobbs 2006, Table 3.1: 461.51).
R_VAPOUR: float = 461.51
#: Ratio ε = R/R_v of the gas constants of dry air and water vapour [-].
EPSILON: float = ISA_R / R_VAPOUR


def bracket(coordinate: Sequence[float] | np.ndarray, value: float, *, period: float | None = None) -> Any:
    """The grid points around `value` on a one-dimensional `coordinate`, and their linear weights.

    Parameters
    ----------
    coordinate : sequence of float
        The grid's coordinates, increasing or decreasing (latitudes from
        north to south, longitudes 0..360 or -180..180) [deg].
    value : float
        The point's coordinate [deg].
    period : float, optional
        360 for a longitude: `value` is compared modulo `period`, and a
        grid that goes all round the Earth also brackets a point between
        its last and first longitudes.

    Returns
    -------
    indices : tuple of int
        One or two indices into `coordinate` (empty if `value` is outside).
    weights : tuple of float
        Their weights, summing to 1.
    position : float or None
        `value` as the grid writes it (``351.0`` for ``-9.0`` on a 0..360
        grid); None if `value` lies outside the grid.
    """
    grid = np.asarray(coordinate, dtype=float)
    tolerance = 1e-9
    origin = float(grid[0])
    if period is None:
        unwrapped, target = grid, float(value)
    else:
        # measured eastward from the grid's western edge: from its first longitude, a grid written from
        # east to west would put every other longitude almost a turn east of it, past the point
        origin = longitude_span(grid)[0]
        unwrapped = np.mod(grid - origin, period)
        target = float(np.mod(value - origin, period))
        if period - target < tolerance:
            target = 0.0
    if grid.size == 1:
        inside = abs(target - float(unwrapped[0])) <= tolerance
        return ((0,), (1.0,), float(grid[0])) if inside else ((), (), None)
    order = [int(i) for i in np.argsort(unwrapped, kind="stable")]
    knots = unwrapped[order]
    if np.any(np.diff(knots) <= 0):
        raise ValueError("coordinate must not repeat a value")
    if period is not None:
        spacing = float(np.median(np.diff(knots)))
        if abs(knots[-1] + spacing - period) < 1e-6 * period:  # all round the Earth: close the ring
            knots = np.append(knots, period)
            order.append(order[0])
    if target < knots[0] - tolerance or target > knots[-1] + tolerance:
        return ((), (), None)
    target = min(max(target, float(knots[0])), float(knots[-1]))
    j = int(np.clip(np.searchsorted(knots, target, side="right") - 1, 0, knots.size - 2))
    w = (target - knots[j]) / (knots[j + 1] - knots[j])
    position = target
    if period is not None:
        low = -period / 2.0 if float(np.min(grid)) < 0.0 else 0.0
        position = (origin + target - low) % period + low
    return ((order[j], order[j + 1]), (float(1.0 - w), float(w)), float(position))


def missing_fault(coordinate: Any) -> str | None:
    """What value of a coordinate is missing or not a finite number, or None if none is.

    A coordinate names where (or when) each of its fields' values is: a
    value it lacks leaves the field there at no place or time, and the CF
    conventions allow no missing value in a coordinate variable ([1]_
    §2.5.1). The level, latitude and longitude (:func:`coordinate_fault`)
    and the time coordinates are refused by this one rule.

    Parameters
    ----------
    coordinate : array_like or numpy.ma.MaskedArray
        The values as netCDF4 reads them, masked where they are the
        variable's ``_FillValue`` or ``missing_value`` (or, without either,
        its type's default fill); of any number of dimensions.

    Returns
    -------
    str or None
        The fault, to follow the coordinate's name in a message
        (``"holds nan at index 1: ..."``, ``"holds its missing value
        -2147483647 at index (0, 2): ..."``).

    References
    ----------
    .. [1] Eaton, B. et al. (2023). *NetCDF Climate and Forecast (CF) Metadata
       Conventions*, version 1.11, §2.5.1 (missing data).
    """
    masked = np.ma.getmaskarray(coordinate)
    # the file's own numbers under the mask: a fill value is named as the file holds it, not as the NaN read
    raw = np.asarray(np.ma.getdata(coordinate))
    numbers = raw.astype(float)
    bad = masked | ~np.isfinite(numbers)
    if not bad.any():
        return None
    k = int(np.argmax(bad.ravel()))
    at = tuple(int(i) for i in np.unravel_index(k, bad.shape))
    index = str(at[0]) if len(at) == 1 else str(at)
    value = numbers.ravel()[k]
    if masked.ravel()[k] and np.isfinite(value):
        return f"holds its missing value {value:.10g} at index {index}: its values must all be given"
    return f"holds {value} at index {index}: its values must be finite numbers"


def coordinate_fault(coordinate: Sequence[float] | np.ndarray, *, period: float | None = None) -> str | None:
    """What makes a grid's coordinate one that :func:`bracket` cannot take, or None if nothing.

    A coordinate's values must be finite, each different, and go one way
    along it, increasing or decreasing: the CF conventions' coordinate
    variable, "strictly monotonic" ([1]_ §1.3). A file that breaks this
    holds a value twice (a level read as two, one of them lost) or holds
    its fields in another order than its coordinate says (interpolated
    between the wrong grid points), and nothing in its values tells.

    Parameters
    ----------
    coordinate : sequence of float
        The values, in the file's order (a level [any pressure unit], a latitude or a longitude [deg]),
        masked where the file holds its missing value (:func:`missing_fault`).
    period : float, optional
        360 for a longitude: its steps are taken modulo `period`, so that a
        grid across 0° or 180° (350 ... 359, 0 ... 10; 179.5, -179.5) goes one
        way; going round more than once repeats a value.

    Returns
    -------
    str or None
        The fault, to follow the coordinate's name in a message
        (``"repeats 700 at indices 2 and 3: ..."``).

    References
    ----------
    .. [1] Eaton, B. et al. (2023). *NetCDF Climate and Forecast (CF) Metadata
       Conventions*, version 1.11, §1.3 (coordinate variable) and §5.
    """
    missing = missing_fault(coordinate)
    if missing is not None:
        return missing
    grid = np.asarray(coordinate, dtype=float).ravel()
    if grid.size < 2:
        return None
    steps = np.diff(grid)
    if period is not None:
        steps = np.mod(steps + period / 2.0, period) - period / 2.0  # the shorter way round
    same = np.isclose(steps, 0.0, rtol=0.0, atol=1e-9)
    if same.any():
        i = int(np.argmax(same))
        return f"repeats {grid[i]:g} at indices {i} and {i + 1}: its values must all differ"
    turned = np.sign(steps) != np.sign(steps[0])
    if turned.any():
        j = int(np.argmax(turned))
        shown = ", ".join(f"{v:g}" for v in grid[j - 1 : j + 2])
        return (
            f"goes {shown} at indices {j - 1} to {j + 1}, "
            f"{'down' if steps[0] > 0 else 'up'} after going {'up' if steps[0] > 0 else 'down'}: "
            "its values must increase or decrease along it"
        )
    if period is not None:
        travelled = np.abs(np.cumsum(steps))
        round_ = travelled >= period - 1e-9
        if round_.any():
            j = int(np.argmax(round_)) + 1
            return (
                f"goes round the Earth more than once: {grid[j]:g} at index {j} is {grid[0]:g} at index 0 "
                "again, a value repeated"
            )
    return None


def bilinear(values: np.ndarray, lat_weights: Sequence[float], lon_weights: Sequence[float]) -> np.ndarray:
    """``Σ_ij a_i·b_j·f[..., i, j]``: `values` with latitude and longitude as its last two axes, weighted.

    A grid point of weight 0 takes no part: its missing value (NaN) left the
    point on a complete row of the grid without the level (0·NaN is NaN).
    """
    a = np.asarray(lat_weights, dtype=float)
    b = np.asarray(lon_weights, dtype=float)
    i, j = a != 0.0, b != 0.0
    part = np.asarray(values, dtype=float)[..., i, :][..., j]
    return np.asarray(np.einsum("...ij,i,j->...", part, a[i], b[j]))


def weighted(weights: Sequence[float], values: np.ndarray) -> np.ndarray:
    """``Σ_k w_k·f[k, ...]``: `values` along their first axis (times, members), a value of weight 0 taking no part."""
    w = np.asarray(weights, dtype=float)
    used = w != 0.0
    return np.asarray(np.tensordot(w[used], np.asarray(values, dtype=float)[used], axes=1))


def time_weights(times: np.ndarray, when: np.datetime64) -> tuple[tuple[int, ...], tuple[float, ...]] | None:
    """The one or two file times around `when` and their weights; None if `when` is outside them.

    `times` are sorted ``datetime64`` values. A time equal to one of them
    takes that time alone (weight 1); otherwise the two around it, linearly.
    """
    stamps = np.asarray(times, dtype="datetime64[ns]").astype(np.int64)
    t = as_ns(when).astype(np.int64)
    if stamps.size == 0 or t < stamps[0] or t > stamps[-1]:
        return None
    exact = np.nonzero(stamps == t)[0]
    if exact.size:
        return ((int(exact[0]),), (1.0,))
    j = int(np.searchsorted(stamps, t, side="right") - 1)
    w = float(t - stamps[j]) / float(stamps[j + 1] - stamps[j])
    return ((j, j + 1), (1.0 - w, w))


#: How many of a file's usual (median) time steps apart two of its times may be for a time between them to be
#: interpolated. Farther, they straddle a hole in the file (the nights of a file of daytime hours); two steps
#: let a file with one time missing be read across it.
MAX_GAP_STEPS: float = 2.0


def time_gap(times: np.ndarray, index: Sequence[int]) -> tuple[float, float] | None:
    """The hours between the two file times at `index` and the file's usual step [h], if too far apart; else None.

    Too far apart is more than :data:`MAX_GAP_STEPS` times the median step
    between the sorted `times` (``datetime64``). One time (`index` of one)
    is never a gap.
    """
    if len(index) < 2:
        return None
    nanoseconds = np.diff(np.asarray(times, dtype="datetime64[ns]").astype(np.int64)).astype(float)
    hours = nanoseconds / 3.6e12
    step = float(np.median(hours))
    span = float(hours[index[0] : index[1]].sum())
    return (span, step) if span > MAX_GAP_STEPS * step else None


def longitude_span(lons: Sequence[float] | np.ndarray) -> tuple[float, float]:
    """The western and eastern edges of a grid's longitudes [deg], as the file writes them.

    Going east from the first to the second covers the grid: ``(179.5,
    -179.5)`` for a grid across 180° written from -180 to 180, ``(350, 10)``
    for one across 0° written from 0 to 360; the lowest and highest for a
    grid that crosses neither, or goes all round the Earth.
    """
    grid = np.asarray(lons, dtype=float)
    low, high = float(np.min(grid)), float(np.max(grid))
    ring = np.sort(compass(grid))
    gaps = np.diff(np.append(ring, ring[0] + 360.0))
    widest = int(np.argmax(gaps))
    if gaps[widest] <= 1.5 * float(np.median(gaps)):  # all round the Earth: no edge
        return low, high
    west, east = ring[(widest + 1) % ring.size], ring[widest]
    # back to the file's own values: the grid point at each edge
    at = compass(grid)
    return float(grid[int(np.argmin(np.abs(at - west)))]), float(grid[int(np.argmin(np.abs(at - east)))])


def density(pressure: Any, temperature: Any, specific_humidity: Any = None) -> Any:
    """Air density ``ρ = p/(R·T_v)`` [kg/m³] from the pressure [Pa], temperature [K] and humidity [kg/kg].

    ``T_v = T·(1 + (1/ε − 1)·q)`` is the virtual temperature (module Notes,
    step 4); without `specific_humidity` the air is dry, ``T_v = T``.
    """
    virtual = np.asarray(temperature, dtype=float)
    if specific_humidity is not None:
        virtual = virtual * (1.0 + (1.0 / EPSILON - 1.0) * np.asarray(specific_humidity, dtype=float))
    return np.asarray(pressure, dtype=float) / (ISA_R * virtual)


def between_levels(altitudes: Sequence[float], values: Sequence[float], altitude: Any, *, log: bool = False) -> Any:
    """A profile's column at `altitude` [m], inside its levels: linear in altitude, or in ``ln`` of the values.

    Parameters
    ----------
    altitudes : sequence of float
        The levels' geometric altitudes, increasing [m].
    values : sequence of float
        The column at the levels (a wind [m/s], a temperature [K], a pressure [Pa]).
    altitude : float or array_like
        Where to evaluate [m], from the lowest level to the highest.
    log : bool
        Interpolate ``ln(value)`` (the pressure) instead of the value.

    Raises
    ------
    ValueError
        If an `altitude` lies below the lowest level or above the highest
        (what holds outside the levels is the caller's to say).
    """
    h = np.asarray(altitudes, dtype=float)
    y = np.asarray(values, dtype=float)
    x = np.asarray(altitude, dtype=float)
    if np.any(x < h[0]) or np.any(x > h[-1]):
        raise ValueError(f"altitude outside the profile's levels, {h[0]:.1f} to {h[-1]:.1f} m")
    out = np.exp(np.interp(x, h, np.log(y))) if log else np.interp(x, h, y)
    return float(out) if out.ndim == 0 else out


def speed_direction(north: Any, east: Any) -> tuple[Any, Any]:
    """Wind speed [m/s] and the direction it blows from [degrees true, 0 to 360) from its components toward north and east.

    The inverse of :func:`paratrooper.physics.wind.components` with a heading of 0
    (north along ``x``, east along ``z``): ``θ = atan2(−e, −n)``.
    """
    n = np.asarray(north, dtype=float)
    e = np.asarray(east, dtype=float)
    speed = np.hypot(n, e)
    direction = compass(np.degrees(np.arctan2(-e, -n)))
    # a wind from a hair west of north is from 0°, not printed "from 360"
    direction = np.where(direction >= 360.0 - 1e-12, 0.0, direction)
    return speed, direction


def signed_longitude(lon: float) -> float:
    """A longitude [deg] in -180..180 (a longitude already there is returned as it is)."""
    return lon if -180.0 <= lon <= 180.0 else signed(lon)


def iso(time: Any) -> str:
    """A ``datetime64`` as ISO 8601 UTC, to the second (``2020-02-22T06:00:00Z``), or finer when it has a fraction.

    A time of 06:00:00.5 is written ``2020-02-22T06:00:00.5Z``, its digits
    to its own unit's and no trailing zeros: written to the second, it would
    read as a time a file holds.
    """
    moment = np.asarray(time)
    if moment.dtype.kind != "M":  # text, or a datetime.datetime (an object to numpy)
        moment = np.asarray(time, dtype="datetime64")
    whole = moment.astype("datetime64[s]")
    if whole == moment:
        return str(np.datetime_as_string(whole, unit="s")) + "Z"
    return str(np.datetime_as_string(moment)).rstrip("0") + "Z"


def file_name(path: Any) -> str:
    """A weather file as every message names it: its path as given, quoted (``'data/era5.nc'``)."""
    return repr(str(path))


def as_ns(time: Any) -> Any:
    """A ``datetime64`` (or what numpy reads as one) in nanoseconds, a numpy scalar."""
    return np.asarray(time, dtype="datetime64[ns]")[()]


def weight_text(weights: Sequence[float]) -> str:
    """Weights for a note: ``0.25/0.75``."""
    return "/".join(f"{w:.3g}" if not math.isclose(w, round(w)) else f"{round(w)}" for w in weights)


def members_text(members: Sequence[int]) -> str:
    """A file's ensemble members as a message names them: ``0 to 9`` when they run on, else each (``5, 7, 9``)."""
    numbers = sorted(int(m) for m in members)
    if len(numbers) > 2 and numbers == list(range(numbers[0], numbers[-1] + 1)):
        return f"{numbers[0]} to {numbers[-1]}"
    if len(numbers) > 12:  # a long list with holes: its ends, and how many
        return f"{len(numbers)} between {numbers[0]} and {numbers[-1]}, not all of them"
    return ", ".join(str(n) for n in numbers)


#: A time at 24:00, ISO 8601's end of a day: its date and its zone, if it has one.
_END_OF_DAY = re.compile(r"(?P<date>\d{4}-\d{2}-\d{2})[T ]24:00(?::00(?:\.0+)?)?(?P<zone>[zZ]|[+-]\d{2}:?\d{2})?")


def check_time(name: str, text: Any) -> str:
    """`text` if it is an ISO 8601 time as :func:`utc_datetime` reads one, else a :class:`ParameterError` naming `name`."""
    if not isinstance(text, str):
        # a datetime shown as its ISO text read as a valid time refused
        raise ParameterError(
            name, f"must be an ISO 8601 time (a str) such as 2020-02-22T06:00Z, got {kind_shown(text)}"
        )
    try:
        utc_datetime(text)
    except ParameterError as exc:
        raise ParameterError(name, exc.message) from None
    return text


def utc_datetime(time: str | dt.datetime) -> dt.datetime:
    """An ISO 8601 time (``2020-02-22T06:00Z``, ``...+01:00``, ``...T24:00``) or a datetime, as a naive UTC datetime.

    A time without a zone is UTC. ``24:00`` is ISO 8601's end of a day, the next day's ``00:00``.

    Raises
    ------
    WeatherError
        ``"time"`` if it is not a time.
    """
    if isinstance(time, str):
        text = time.strip()
        # ISO 8601 writes the end of a day as 24:00, the next day's 00:00; Python's reader refuses it
        end_of_day = _END_OF_DAY.fullmatch(text)
        if end_of_day:
            text = f"{end_of_day['date']}T00:00{end_of_day['zone'] or ''}"
        try:
            value = dt.datetime.fromisoformat(text[:-1] + "+00:00" if text[-1:] in "zZ" and text else text)
            if end_of_day:
                value += dt.timedelta(days=1)
        except (ValueError, OverflowError):
            raise WeatherError(
                "time", f"must be an ISO 8601 time such as 2020-02-22T06:00Z, got {time[:40]!r}"
            ) from None
    elif isinstance(time, dt.datetime):
        value = time
    else:
        raise WeatherError("time", f"must be an ISO 8601 time such as 2020-02-22T06:00Z, got {time!r}")
    if value.tzinfo is not None:
        value = value.astimezone(dt.timezone.utc).replace(tzinfo=None)
    return value
