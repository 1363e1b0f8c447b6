"""Gridded weather files, NetCDF and GRIB, opened lazily with xarray and read over one point.

NetCDF is opened with ``xarray`` (engine ``netcdf4``), GRIB editions 1 and 2
with ``cfgrib`` (on ``eccodes``); both give lazy arrays, so that only the
2×2 box of grid points and the two times the point needs are read
(:func:`point_fields`). The variables are found by their names or their CF
``standard_name`` (:data:`ROLES`): ECMWF's ``u v t z q``, NOAA's ``gh``
(geopotential height) and the CF names. The coordinates of both layouts of
the Copernicus Climate Data Store (``time``/``level`` and
``valid_time``/``pressure_level``, with ``expver`` and ``number``) and of
cfgrib (``isobaricInhPa``, ``time``/``step``/``valid_time``) are
recognised (:data:`LEVELS`, :data:`TIMES`, :data:`MEMBERS`).

The readers' libraries are the optional extra ``paratrooper[weather]`` and
are imported only here, when a file is opened.
"""

from __future__ import annotations

import contextlib
import logging
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from paratrooper.errors import WeatherError
from paratrooper.weather.interpolate import as_ns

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
#: Names of the time coordinate, the valid time first (a forecast's ``time`` is its start).
TIMES = ("valid_time", "time")
#: Names of an ensemble-member coordinate.
MEMBERS = ("number", "member", "realization", "ensemble")
#: The pressure units a level coordinate may have, as factors to Pa.
PRESSURE_UNITS = {"hpa": 100.0, "millibars": 100.0, "millibar": 100.0, "mbar": 100.0, "mb": 100.0, "pa": 1.0}


def _import_xarray() -> Any:
    try:
        import xarray
    except ImportError:
        raise WeatherError(
            "weather", "reading NetCDF and GRIB files needs the optional extra: pip install 'paratrooper[weather]'"
        ) from None
    return xarray


def _name(path: Path) -> str:
    return repr(str(path))


def _find(names: Any, wanted: tuple[str, ...]) -> str | None:
    lower = {str(n).lower(): str(n) for n in names}
    for w in wanted:
        if w in lower:
            return lower[w]
    return None


@dataclass(frozen=True)
class Field:
    """One variable of a file, lazily: its array and the names of its coordinates.

    Attributes
    ----------
    role : str
        What it holds (a key of :data:`ROLES`).
    name : str
        Its name in the file.
    array : xarray.DataArray
        The lazy array.
    level, lat, lon : str
        Names of its pressure, latitude and longitude dimensions.
    time : str or None
        Name of its time coordinate (``valid_time`` or ``time``); None if it has none.
    member : str or None
        Name of its ensemble-member dimension, if it has one.
    expver : bool
        Whether it has an ``expver`` dimension (ERA5 and ERA5T side by side).
    pressure : numpy.ndarray
        The levels' pressures [Pa].
    """

    role: str
    name: str
    array: Any
    level: str
    lat: str
    lon: str
    time: str | None
    member: str | None
    expver: bool
    pressure: np.ndarray = field(repr=False)

    def times(self) -> np.ndarray:
        """Its valid times, ``datetime64[ns]``, as an array over its time dimensions (0-d for one time)."""
        if self.time is None:
            return np.array(np.datetime64("NaT", "ns"))
        return np.asarray(self.array[self.time].values, dtype="datetime64[ns]")

    def time_dims(self) -> tuple[str, ...]:
        return () if self.time is None else tuple(str(d) for d in self.array[self.time].dims)

    def members(self) -> tuple[int, ...]:
        if self.member is None:
            return ()
        return tuple(int(m) for m in np.atleast_1d(self.array[self.member].values))


@dataclass
class GridFile:
    """An open gridded file: its fields by role, and what the reader noticed."""

    path: Path
    format: str
    fields: dict[str, Field]
    variables: tuple[str, ...]
    notes: list[str]
    datasets: list[Any]

    def close(self) -> None:
        for ds in self.datasets:
            with contextlib.suppress(Exception):
                ds.close()


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """cfgrib's and xarray's warnings and log lines held back while a file is opened (the state restored after)."""
    logger = logging.getLogger("cfgrib")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        logger.setLevel(level)


def open_grid(path: Path, format: str) -> GridFile:
    """Open a NetCDF (`format` ``"netcdf"``) or GRIB (``"grib"``) file lazily and find its fields.

    Raises
    ------
    WeatherError
        ``"weather"``: the extra is missing, the file is unreadable or
        corrupted, or it holds no field on pressure levels.
    """
    xr = _import_xarray()
    if format == "netcdf":
        _check_classic_length(path)
    datasets: list[Any] = []
    try:
        with quiet():
            if format == "netcdf":
                datasets = [xr.open_dataset(path, engine="netcdf4", cache=False)]
            else:
                datasets = _open_grib(xr, path)
    except ImportError:
        raise WeatherError(
            "weather", f"reading {_name(path)} needs the optional extra: pip install 'paratrooper[weather]'"
        ) from None
    except Exception as exc:
        what = " ".join(str(exc).split())[:160] or type(exc).__name__
        shown = "NetCDF" if format == "netcdf" else "GRIB"
        raise WeatherError(
            "weather", f"cannot read {_name(path)} as {shown}, it may be truncated or corrupted: {what}"
        ) from None
    fields: dict[str, Field] = {}
    notes: list[str] = []
    names: list[str] = []
    for ds in datasets:
        for var in ds.data_vars:
            names.append(str(var))
            f = _field(ds[var], str(var), path)
            if f is None:
                continue
            if f.role in fields:
                if fields[f.role].name != f.name or len(f.pressure) <= len(fields[f.role].pressure):
                    notes.append(f"{f.role}: a second variable {f.name!r} ignored, {fields[f.role].name!r} used")
                    continue
            fields[f.role] = f
    if not names:
        for ds in datasets:
            ds.close()
        raise WeatherError("weather", f"{_name(path)} holds no variables")
    return GridFile(path, format, fields, tuple(dict.fromkeys(names)), notes, datasets)


#: Sizes [bytes] of the classic NetCDF types, by their code (NC_BYTE, NC_CHAR, NC_SHORT, NC_INT,
#: NC_FLOAT, NC_DOUBLE, and CDF-5's NC_UBYTE, NC_USHORT, NC_UINT, NC_INT64, NC_UINT64).
_NC_SIZES = {1: 1, 2: 1, 3: 2, 4: 4, 5: 4, 6: 8, 7: 1, 8: 2, 9: 4, 10: 8, 11: 8}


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
        head = f.read(_HEADER_LIMIT)
        size = f.seek(0, 2)
    if head[:3] != b"CDF" or len(head) < 8:
        return
    version = head[3]
    wide = version == 5  # CDF-5: 8-byte counts
    offset_size = 4 if version == 1 else 8
    pos = 4

    def number(width: int) -> int:
        nonlocal pos
        if pos + width > len(head):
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
            number(4)  # the type
            vsize = count() if wide else number(4)
            begin = number(offset_size)
            if dims and lengths[dims[0]] == 0:  # a record variable
                record_sizes.append(vsize)
                ends.append((begin, vsize, True))
            else:
                ends.append((begin, vsize, False))
    except (_Truncated, IndexError):
        raise WeatherError(
            "weather", f"{_name(path)} is truncated or corrupted: its NetCDF header is incomplete"
        ) from None
    record = sum(record_sizes)
    if records == (1 << (64 if wide else 32)) - 1:  # written as a stream: the record count is not known
        ends = [e for e in ends if not e[2]]
    need = (
        max(
            (begin + (max(records - 1, 0) * record if is_record else 0) + (vsize if records or not is_record else 0))
            for begin, vsize, is_record in ends
        )
        if ends
        else 0
    )
    if size < need - 3:  # the last variable's padding to 4 bytes may be left out
        raise WeatherError(
            "weather", f"{_name(path)} is truncated: its NetCDF header needs {need} bytes, the file has {size}"
        )


#: Most bytes of a classic NetCDF header read to check the file's length.
_HEADER_LIMIT = 1 << 20


class _Truncated(Exception):
    """The header ends before its grammar does."""


def _open_grib(xr: Any, path: Path) -> list[Any]:
    """The pressure-level fields of a GRIB file as xarray datasets, lazily.

    One dataset when the fields fit one (the file is indexed once); when they
    do not (u and v on different levels, which cfgrib's single dataset would
    drop with a log line, or fields on different grids), cfgrib's datasets of
    the fields that fit together, one each.
    """
    import cfgrib

    options = {
        "indexpath": "",  # no index file beside the user's GRIB
        "errors": "raise",  # a corrupted message is an error, not a log line
        "values_dtype": np.dtype("float64"),
        "filter_by_keys": {"typeOfLevel": "isobaricInhPa"},
    }
    try:
        one = xr.open_dataset(path, engine="cfgrib", backend_kwargs=options, cache=False)
    except cfgrib.dataset.DatasetBuildError:
        one = None
    if one is not None:
        roles = {_role(one[v], str(v)) for v in one.data_vars}
        if {"u", "v", "t"} <= roles and roles & {"z", "gh"}:
            return [one]
        one.close()
    return list(cfgrib.open_datasets(str(path), backend_kwargs=options, cache=False))


def _role(array: Any, name: str) -> str | None:
    standard = str(array.attrs.get("standard_name", "")).lower()
    short = str(array.attrs.get("GRIB_shortName", "")).lower()
    for key, column in ((name.lower(), 0), (short, 0), (standard, 1)):  # the name first, then what it says it is
        for role, names in ROLES.items():
            if key and key in names[column]:
                return role
    return None


def _field(array: Any, name: str, path: Path) -> Field | None:
    """The variable as a :class:`Field`, or None if it is not one the profile uses or is not on pressure levels."""
    role = _role(array, name)
    if role is None:
        return None
    dims = [str(d) for d in array.dims]
    level = _find(dims, LEVELS)
    lat = _find(dims, LATITUDES)
    lon = _find(dims, LONGITUDES)
    if level is None or lat is None or lon is None:
        return None
    coords = [str(c) for c in array.coords]
    time = _find(coords, TIMES)
    member = _find(dims, MEMBERS)
    values = np.asarray(array[level].values, dtype=float)
    units = str(array[level].attrs.get("units", "")).strip().lower()
    if level.lower() == "isobaricinpa":
        factor = 1.0
    elif units in PRESSURE_UNITS:
        factor = PRESSURE_UNITS[units]
    else:  # no units: hPa if the values look like hPa
        factor = 100.0 if np.nanmax(values) <= 1100.0 else 1.0
    return Field(role, name, array, level, lat, lon, time, member, "expver" in dims, values * factor)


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


def point_values(f: Field, box: Box, levels: list[int]) -> np.ndarray:
    """The field on the box: an array (time, level, lat, lon), reading only the box, the times, the member and `levels`."""
    index: dict[str, Any] = {f.lat: list(box.lat_index), f.lon: list(box.lon_index), f.level: levels}
    if f.member is not None:
        members = f.members()
        index[f.member] = members.index(int(box.member)) if box.member is not None else 0
    sub = f.array.isel(index)
    times = f.times()
    dims = f.time_dims()
    out = []
    for when in box.times:
        if dims:
            hits = np.argwhere(times == as_ns(when))
            if hits.size == 0:
                raise WeatherError("weather", f"{f.name!r} has no field at {np.datetime_as_string(when, unit='s')}")
            # forecasts of several runs hold a valid time more than once: the latest run's (its last index)
            one = sub.isel(dict(zip(dims, (int(i) for i in hits[-1]), strict=True)))
        else:
            one = sub
        if f.expver:
            one = one.load()
            # ERA5 (expver 1) and ERA5T (5) side by side, each NaN where the other holds the values:
            # the first that has a value, so that the final ERA5 wins where both have one
            first = one.isel(expver=0)
            for k in range(1, one.sizes["expver"]):
                first = first.fillna(one.isel(expver=k))
            one = first
        extra = [str(d) for d in one.dims if d not in (f.level, f.lat, f.lon)]
        if any(one.sizes[d] > 1 for d in extra):
            raise WeatherError("weather", f"{f.name!r} has dimensions {', '.join(extra)} the reader does not know")
        one = one.isel({d: 0 for d in extra})
        out.append(np.asarray(one.transpose(f.level, f.lat, f.lon).values, dtype=float))
    return np.stack(out)
