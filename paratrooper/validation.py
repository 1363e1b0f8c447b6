"""Validation of numbers given by users: one clear error naming the parameter.

:data:`LIMITS` holds the range allowed for every number a user gives, each
with the physical reason for it. The ranges are wide (they cover any
parachute, any planet a parachute makes sense on, any drop zone) but
finite: a value outside them is a typing error or a hostile input, and
inside them every run is bounded in time and memory (:func:`check_run_length`
bounds what the ranges alone do not).
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, TypeGuard

from paratrooper.errors import ParameterError


def is_real(value: Any) -> TypeGuard[float]:
    """Whether `value` is a real number: an int or a float, numpy's scalars of them included, not a bool.

    A notebook's numbers are often numpy's (``np.int64(80)``, ``arr.mean()``,
    ``np.float32``): they are the same numbers. A bool is not a number a user
    means (``True`` is 1 to Python).
    """
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def is_whole(value: Any) -> TypeGuard[int]:
    """Whether `value` is an integer (Python's or numpy's), not a bool."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def shown(value: Any, limit: int = 40) -> str:
    """`value` as an error message shows it: its repr, cut to `limit` characters (a 400-digit number stays one short line).

    A TOML date or time is shown as the file writes it (``1979-05-27``), not
    as Python's ``datetime.date(...)``, in an array or a table too.
    """
    text = " ".join(_written(value).split())  # an array's repr spans lines: the message is one
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _written(value: Any) -> str:
    """`value`'s repr, with its dates and times (an array's, a table's) as TOML writes them."""
    import datetime as dt

    if isinstance(value, (dt.date, dt.time)):
        text = value.isoformat()
        if isinstance(value, (dt.datetime, dt.time)) and value.utcoffset() == dt.timedelta(0):
            text = text.replace("+00:00", "Z")  # UTC as TOML writes it (1979-05-27T07:32:00Z)
        # a fraction of a second as written (07:32:00.5), not to the microsecond
        return re.sub(r"\.(\d*?)0*(?=$|[Z+-])", lambda m: f".{m.group(1)}" if m.group(1) else "", text)
    if isinstance(value, list):
        return "[" + ", ".join(_written(v) for v in value) + "]"
    if isinstance(value, tuple):
        return "(" + ", ".join(_written(v) for v in value) + ("," if len(value) == 1 else "") + ")"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k!r}: {_written(v)}" for k, v in value.items()) + "}"
    return repr(value)


def number_shown(value: Any) -> str:
    """A real number as a message echoes it, in ``:g`` (a Fraction, numpy's scalars, 10**400 and NaN alike).

    ``f"{value:g}"`` failed on a Fraction and on an int beyond any float; those are written by :func:`shown`.
    """
    try:
        return f"{float(value):g}"
    except (OverflowError, TypeError, ValueError):
        return shown(value)


def check_kind(value: Any, kind: type | tuple[type, ...], name: str, what: str) -> Any:
    """`value` if it is an instance of `kind`, else a TypeError: ``"<name> must be <what>, got <it>"``.

    The one rule of a public function given another object than it takes (a
    path for a track, None for a jump): it failed deep inside with an
    AttributeError that named neither the argument nor what it takes. A
    plain value is shown (``None``, ``'examples/windy.toml'``: a file's name
    where its contents were meant), another object by its type
    (``JumpPhases``, ``list``), whose repr says less (:func:`kind_shown`).
    """
    if not isinstance(value, kind):
        raise TypeError(f"{name} must be {what}, got {kind_shown(value)}")
    return value


def kind_shown(value: Any) -> str:
    """`value` as a TypeError of :func:`check_kind` shows it: None, a number, a string or a path by :func:`shown`, else its type."""
    import os

    plain = value is None or isinstance(value, (bool, numbers.Number, str, bytes, os.PathLike))
    return shown(value) if plain else type(value).__name__


def check_switch(name: str, value: Any) -> bool:
    """`value` as a bool, if it is one (numpy's too), or a :class:`ParameterError` naming `name`.

    Taken by its truth, ``"no"`` was True and ``0`` or ``""`` False without a word.
    """
    import numpy as np

    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(name, f"must be True or False, got {shown(value)}")
    return bool(value)


def rounded_up(value: float, digits: int = 3) -> float:
    """`value` (> 0) rounded up to `digits` significant digits: a least value a message advises, itself allowed.

    Printed to three digits, the least spacing 0.20005 m was advised as 0.2 m, which is refused again.
    """
    scale = 10.0 ** (math.floor(math.log10(value)) - digits + 1)
    return math.ceil(value / scale - 1e-9) * scale


def plain(text: str) -> str:
    """`text` if it is written as numbers are typed, in ASCII without digit separators; else a ValueError.

    Python reads ``1_0`` as 10 and Arabic-Indic or full-width digits as
    numbers: a typo or a pasted value would be taken as a number nobody typed.
    Every number typed (an option, a distribution) or written by hand (a
    table's cell, a sounding's) is read through it.
    """
    if not text.isascii() or "_" in text:
        raise ValueError(text)
    return text


def file_text(text: str) -> str:
    """`text` as every file can hold it: a file name's bytes that are not UTF-8 as ``\\xNN``, a lone surrogate as ``\\uNNNN``.

    A name read from the file system (a log's, a scenario's) keeps the bytes
    UTF-8 cannot decode (a Latin-1 ``Müller``) as lone surrogates, which no
    UTF-8 file (a KML, a map, a TOML scenario) can be written with.
    """
    try:
        raw = text.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:  # a surrogate no file name decoded to ('\ud800', typed)
        return text.encode("utf-8", "backslashreplace").decode("utf-8")
    return raw.decode("utf-8", "backslashreplace")


def number_array(values: Any) -> Any:
    """`values` as a float array if they are numbers (ints or floats, not text, booleans, objects or masked), else None.

    numpy would read ``"0.2"`` as a number and ``[True, False]`` as 1 and 0;
    a ragged nesting is no array. The one reading of a caller's array of
    numbers (a grid, a drag schedule, times).
    """
    import numpy as np

    if np.ma.is_masked(values):  # asarray drops the mask: a masked time was computed as if it were given
        return None
    try:
        raw = np.asarray(values)
    except (TypeError, ValueError):  # a ragged nesting
        return None
    return raw.astype(float) if raw.dtype.kind in "iuf" else None


def beside(value: float, limit: float, decimals: int = 1) -> str:
    """`value` with `decimals` decimals, or as many more as it takes not to read as `limit`.

    A value refused for passing a limit must not print as the limit itself:
    12.02 h beside a 12-h limit reads ``12.02``, not ``12.0``.
    """
    for places in range(decimals, 17):
        text = f"{value:.{places}f}"
        if float(text) != limit:
            return text
    return repr(value)


def known_names(given: str, known: Any) -> str:
    """The names a message lists for an unknown `given`: the closest first (``did you mean wind_z?``), then all.

    A message is cut at a few hundred characters (the command line's one
    short line): the ~60 keys of a scenario, listed alone, hid ``wind_x`` and
    ``wind_z`` from a user who typed ``windz``.
    """
    import difflib

    names = sorted(known)
    # a name typed in other capitals first: Wind_X was "did you mean wind_z or wind_x?", and difflib, which tells
    # capitals apart, had nothing for DEPLOY_ALTITUDE
    same = [name for name in names if name.casefold() == str(given).casefold()]
    close = (same + [c for c in difflib.get_close_matches(str(given), names, n=3, cutoff=0.6) if c not in same])[:3]
    mean = f"did you mean {' or '.join(close)}? " if close else ""
    return f"{mean}known: {', '.join(names)}"


def counted(n: int, one: str, many: str | None = None) -> str:
    """`n` and the word or phrase for that many, for a message: ``1 row``, ``2 rows``, ``0 rows``.

    `many` is the plural where it is not `one` with an ``s`` (``"rows go"`` for ``"row goes"``).
    """
    return f"{n} {one if n == 1 else (one + 's' if many is None else many)}"


def check_number(
    name: str,
    value: Any,
    unit: str,
    *,
    low: float = -math.inf,
    low_inclusive: bool = False,
    high: float = math.inf,
) -> float:
    """Return `value` as a float, or raise :class:`ParameterError` naming `name`.

    The value must be a real number (not a bool, not a string), finite, and
    inside ``(low, high]`` (``[low, high]`` with `low_inclusive`).
    """
    if low == -math.inf:
        allowed = "a finite number"
    elif low_inclusive:
        allowed = f"a finite number >= {low:g}"
    else:
        allowed = f"a finite number > {low:g}"
    if high != math.inf:
        allowed += f" and <= {high:g}"
    allowed += f" [{unit}]"
    if not is_real(value):
        raise ParameterError(name, f"must be {allowed}, got {shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an int beyond any float (10**400): beyond every range
        number = math.inf
    too_low = number < low if low_inclusive else number <= low
    if not math.isfinite(number) or too_low or number > high:
        raise ParameterError(name, f"must be {allowed}, got {shown(value)}")
    return number + 0.0  # a zero typed as -0 is shown and written as 0


def set_number(value_object: Any, name: str, unit: str, **limits: Any) -> None:
    """Set the field `name` of a frozen `value_object` to its value checked by :func:`check_number`, a float.

    For a frozen dataclass's ``__post_init__``: checked and dropped, a Fraction or a numpy half float was kept
    as given.
    """
    object.__setattr__(value_object, name, check_number(name, getattr(value_object, name), unit, **limits))


@dataclass(frozen=True)
class Limit:
    """The range allowed for one number, ``[low, high]`` (``(low, high]`` unless `low_inclusive`).

    Attributes
    ----------
    low, high : float
        The bounds, in `unit`.
    unit : str
        The unit of the number.
    reason : str
        Why these bounds: what real thing lies near each end.
    low_inclusive : bool
        Whether `low` itself is allowed.
    also : tuple of float
        Values allowed outside the range (an instant opening's fill time 0).
    """

    low: float
    high: float
    unit: str
    reason: str
    low_inclusive: bool = True
    also: tuple[float, ...] = ()


#: The lowest and highest land on Earth [m above mean sea level]. A ground elevation a user gives may lie beyond
#: them (``LIMITS["ground_elevation"]``, a wide margin); the ground a GPS log lands on may not
#: (:func:`paratrooper.cli.log_options.ground_note`).
EARTH_LAND = Limit(-430.0, 8_849.0, "m", "the Dead Sea shore is at -430 m, Everest at 8849 m")

#: The allowed range of every number a user gives, by parameter name.
#: Each range spans the real cases with a wide margin; see each ``reason``.
LIMITS: dict[str, Limit] = {
    "altitude": Limit(
        -5_000.0,
        50_000.0,
        "m",
        "above the jump's ground (as low as the ground's range: a Dead Sea exit is below sea level); "
        "the highest jumps were from 39 km and 41 km",
        low_inclusive=False,
    ),
    "ground_elevation": Limit(-5_000.0, 20_000.0, "m", EARTH_LAND.reason),
    "open_altitude": Limit(
        0.0,
        50_000.0,
        "m",
        "a canopy's opening height above the ground (HALO canopies open up to about 10 km); "
        "the opening's altitude is a jump's exit altitude, at most 50 km",
        low_inclusive=False,
    ),
    "open_heading": Limit(-360.0, 360.0, "degrees", "a heading from +x toward +z, either way round"),
    "final_approach": Limit(0.0, 3_600.0, "s", "a straight final approach is 10 to 30 s; a canopy flies for minutes"),
    "aircraft_speed": Limit(0.0, 400.0, "m/s", "0: a balloon or a hovering helicopter; 400: above Mach 1"),
    "exit_descent_rate": Limit(
        -50.0,
        200.0,
        "m/s",
        "0: from a level aircraft; a log begun in free fall starts at its first fix's fall (a speed skydive's "
        "is under 150 m/s); below 0: an aircraft climbing",
    ),
    "velocity": Limit(
        -400.0,
        400.0,
        "m/s",
        "a canopy's flight begins at its glide, some 5 to 20 m/s; a simulated jump's state where its canopy flies "
        "is slower than the free fall before it (the fastest reached 377 m/s); 400: above Mach 1",
    ),
    "aircraft_airspeed": Limit(
        0.0, 400.0, "m/s", "a helicopter drops at 20 m/s, a C-130 at 65 m/s; 400: above Mach 1", low_inclusive=False
    ),
    "mass": Limit(0.1, 20_000.0, "kg", "a dropsonde weighs 0.4 kg, the heaviest airdrop platforms about 19 t"),
    "gravity": Limit(0.1, 30.0, "m/s²", "Ceres has 0.28, Mars 3.7, Earth 9.8, Jupiter 24.8"),
    "drag_freefall": Limit(1e-3, 1e4, "kg/m", "a skydiver head down is about 0.1, a wingsuit about 1"),
    "drag_open": Limit(1e-3, 1e4, "kg/m", "a reserve canopy is about 10, a cluster of cargo canopies about 2000"),
    "freefall_drag_area": Limit(1e-3, 100.0, "m²", "a skydiver is about 0.2 to 0.8 m², a wingsuit about 2"),
    "canopy_diameter": Limit(0.1, 100.0, "m", "round canopies range from 0.3 m (drogues) to about 45 m"),
    "added_mass": Limit(0.0, 50_000.0, "kg", "the air in a 45-m canopy's hemisphere weighs about 29 t"),
    "canopy_cd": Limit(0.05, 3.0, "-", "round and ribbon canopies have 0.3 to 1.3 on their nominal area"),
    "air_density": Limit(1e-3, 2.0, "kg/m³", "0.004 at 39 km, 1.225 at sea level, 1.9 at -5 km"),
    "deploy_altitude": Limit(-5_000.0, 50_000.0, "m", "between the ground and the exit altitude"),
    "aad_altitude": Limit(-5_000.0, 50_000.0, "m", "between the ground and the exit altitude"),
    "deploy_time": Limit(0.0, 20_000.0, "s", "a static line deploys at once; see duration for the end"),
    "duration": Limit(0.0, 20_000.0, "s", "a descent from 50 km under a canopy takes about 4 h", low_inclusive=False),
    "fill_time": Limit(
        0.1,
        60.0,
        "s",
        "0 opens at once; a personnel canopy fills in 0.5 to 3 s, the largest in about 10 s "
        "(measured: the inflation solve fails below about 0.1 s)",
        also=(0.0,),
    ),
    "wind_x": Limit(-150.0, 150.0, "m/s", "the strongest jet streams blow at about 110 m/s"),
    "wind_z": Limit(-150.0, 150.0, "m/s", "the strongest jet streams blow at about 110 m/s"),
    # a speed, and the direction it blows from: a negative one would be the wind from the other side
    "wind_speed": Limit(0.0, 150.0, "m/s", "the strongest jet streams blow at about 110 m/s", low_inclusive=True),
    "wind_direction": Limit(
        -360.0,
        720.0,
        "degrees",
        "the direction it blows from; a spread about north crosses 0 and 360",
        low_inclusive=True,
    ),
    "table_altitude": Limit(-5_000.0, 100_000.0, "m", "radiosondes reach 35 km, rocketsondes about 90 km"),
    "wind_reference_height": Limit(0.0, 1_000.0, "m", "anemometers are at 10 m", low_inclusive=False),
    "wind_exponent": Limit(0.0, 1.0, "-", "1/7 over open land, up to 0.6 over cities at night", low_inclusive=False),
    # a micrometre, below any real surface's (smooth ice 1e-5 m): at 1e-308 the profile's log overflowed
    "wind_roughness": Limit(
        1e-6, 10.0, "m", "1e-5 smooth ice, 0.0002 over water, 0.03 open land, 2 city centres", low_inclusive=True
    ),
    "wind_scale": Limit(0.0, 10.0, "-", "a forecast's speed error is a few tens of percent"),
    "wind_turn": Limit(-180.0, 180.0, "degrees", "a direction"),
    "output_step": Limit(
        0.05, 3_600.0, "s", "20 Hz is four times a FlySight's logging rate; a solve's cost grows as its points squared"
    ),
    "max_time": Limit(0.0, 86_400.0, "s", "a solve takes under a second to a minute", low_inclusive=False),
    "max_iter": Limit(1.0, 100_000.0, "-", "a solve takes tens of iterations"),
    "heading": Limit(0.0, 360.0, "degrees", "the aircraft's true track, clockwise from true north"),
    "descent_rate": Limit(0.1, 100.0, "m/s", "round canopies land at 3 to 8 m/s"),
    "band_height": Limit(10.0, 50_000.0, "m", "a free fall crosses 50 m a second; one band spans any jump"),
    "jumpers": Limit(1.0, 200.0, "-", "a C-17 carries 102 paratroopers; a stick is at most a few tens"),
    "exit_interval": Limit(0.0, 10.0, "s", "jumpers leave 0.5 to 1 s apart", low_inclusive=False),
    "group_exit_interval": Limit(0.0, 60.0, "s", "groups leave some 5 s apart; a pass lasts a minute or two"),
    "samples": Limit(1.0, 1_000_000.0, "-", "a footprint settles with a few thousand samples"),
    "workers": Limit(1.0, 1_024.0, "-", "one per core"),
    "dpi": Limit(10.0, 2_400.0, "dots per inch", "screens show 72 to 220, printers print up to 2400"),
    "min_satellites": Limit(0.0, 200.0, "-", "GPS, GLONASS, Galileo and BeiDou fly about 120 satellites"),
    "target": Limit(-1e6, 1e6, "m", "a target within 1000 km of the exit point"),
    "start": Limit(-1e6, 1e6, "m", "an opening point within 1000 km of the local origin"),
    "reachable_area": Limit(3.0, 720.0, "-", "3 directions make the smallest polygon; 720 are every half degree"),
    "dz_radius": Limit(
        0.0,
        1e6,
        "m",
        "a drop zone is a few hundred metres to a few kilometres across; 1000 km bounds the local map frame",
        low_inclusive=False,
    ),
    "max_ground_wind": Limit(
        0.0, 150.0, "m/s", "static-line jumps stop at about 7 m/s, sport jumps at about 12", low_inclusive=False
    ),
    "max_drift": Limit(
        0.0, 1e6, "m", "a drift within 1000 km of the target, as the target's range", low_inclusive=False
    ),
    "min_probability": Limit(
        0.0, 1.0, "-", "the chance of landing in the drop zone that a release window must keep", low_inclusive=False
    ),
}
#: Longest jump simulated [s], and most points in one solve: beyond them a run
#: takes hours (measured: a solve of 250 points takes 2.6 s, of 1200 points 42 s).
MAX_DURATION = LIMITS["duration"].high
MAX_GRID_POINTS = 2_000
#: Most output samples of one run (its simulated time over the output step):
#: 100 000 rows are 9 MB of arrays, and at 0.05 s a run of them takes about an hour.
MAX_OUTPUT_POINTS = 100_000
#: Most rows of a wind table: a radiosonde's 1-s winds to 35 km have about
#: 7000; measured, a table of 100 000 rows costs 1.43 times the CPU of a
#: 5-row one (docs/wind_tables.md), so the cap bounds the reading and the
#: fit, not what real soundings need.
MAX_WIND_ROWS = 100_000
#: Most rows of a gliding canopy's heading programme: each row is a point of
#: the glide's solve grid, which has at most :data:`MAX_GRID_POINTS` (measured:
#: 1000 rows solve in 14 s, 1900 in 31 s).
MAX_PROGRAMME_ROWS = MAX_GRID_POINTS
#: Largest seed of a dispersion's random generator (numpy takes any non-negative integer; 63 bits print cleanly).
MAX_SEED = 2**63 - 1


def check_column(parameter: str, name: str, values: Any, where: str = "", *, too_many: str = "") -> tuple[float, ...]:
    """A table's column `name` as a tuple of finite floats, or :class:`ParameterError` naming `parameter`.

    The rule of every table of numbers by altitude (a wind table, an
    atmosphere table): a list (or array) of at most :data:`MAX_WIND_ROWS`
    numbers, the count checked before a number is read, so the cap bounds the
    work. `where` says where the table comes from (such as ``" in 'FILE'"``);
    `too_many` is added to the message of a table that is too long (what to do).
    """
    # a 0-d array has __len__ but no length: len() was a TypeError naming nothing
    if isinstance(values, (str, bytes, dict, set)) or not hasattr(values, "__len__") or getattr(values, "ndim", 1) == 0:
        raise ParameterError(parameter, f"column {name!r}{where} must be a list of numbers")
    if len(values) > MAX_WIND_ROWS:
        raise ParameterError(parameter, f"has {len(values)} rows{where}, at most {MAX_WIND_ROWS}{too_many}")
    # a scenario's inline table holds TOML values: a string or a boolean is not a number, as for any other key;
    # nor numpy's booleans (read as 1 and 0 m/s) or complex numbers (their imaginary part dropped)
    wrong = next((v for v in values if not is_real(v)), None)
    if wrong is not None:
        raise ParameterError(parameter, f"column {name!r}{where} must hold numbers only, got {shown(wrong)}")
    try:
        numbers = tuple(float(v) for v in values)
    except OverflowError:  # an int beyond any float
        raise ParameterError(parameter, f"column {name!r}{where} must hold finite numbers only") from None
    if not all(math.isfinite(v) for v in numbers):
        raise ParameterError(parameter, f"column {name!r}{where} must hold finite numbers only")
    return numbers


def check_cell(parameter: str, text: str, column: str, line: int, where: str) -> float:
    """A table file's cell as a finite float, or :class:`ParameterError` naming `parameter` and the cell's line.

    `column` names the cell's column, `line` its line in the file (from 1)
    and `where` the file (such as ``"'w.csv'"``).
    """
    try:
        value = float(plain(text))
    except ValueError:
        raise ParameterError(parameter, f"line {line} of {where}: {column} {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise ParameterError(parameter, f"line {line} of {where}: {column} must be finite, got {text.strip()!r}")
    return value


def source_where(source: str | None, parameter: str | None = None) -> str:
    """Where a table comes from, for its messages: ``" in 'FILE'"``, or ``""`` without a `source`.

    With the table's `parameter`, a `source` that is not a text is refused naming it: a scenario's inline
    ``source = 2020-01-01T00:00:00Z`` was written into the JSON after the solve, and failed there.
    """
    if parameter is not None and source is not None and not isinstance(source, str):
        raise ParameterError(parameter, f"its source must be a text (where the table came from), got {shown(source)}")
    return f" in {source!r}" if source else ""


def check_rows(parameter: str, lengths: Iterable[int], where: str = "", *, rows: str = "rows") -> None:
    """Refuse a table whose columns differ in length or hold fewer than two `rows`.

    Parameters
    ----------
    parameter : str
        The parameter the :class:`ParameterError` names.
    lengths : iterable of int
        The length of each column.
    where : str, optional
        Where the table comes from (:func:`source_where`).
    rows : str, optional
        What a row is, for the message (``"levels"`` of a weather profile).

    Raises
    ------
    ParameterError
        ``the columns … must have the same length``, then ``needs at least two …``.
    """
    sizes = set(lengths)
    if len(sizes) != 1:
        raise ParameterError(parameter, f"the columns{where} must have the same length")
    if sizes.pop() < 2:
        raise ParameterError(parameter, f"needs at least two {rows}{where}")


def check_limited(name: str, value: Any, unit: str | None = None, *, key: str | None = None, **narrower: Any) -> float:
    """`value` checked against :data:`LIMITS` ``[key or name]`` and any narrower bounds given.

    Parameters
    ----------
    name : str
        The parameter's name, which names the error; a key of :data:`LIMITS`
        unless `key` is given.
    value
        The number given.
    unit : str, optional
        The unit [default: the table's].
    key : str, optional
        The key of :data:`LIMITS` whose range applies, where the parameter
        has another name (the aircraft's ``airspeed`` is ``aircraft_airspeed``).
    **narrower
        ``low``, ``low_inclusive``, ``high`` as :func:`check_number` takes
        them; each applies where it is stricter than the table's bound.

    Raises
    ------
    ParameterError
        If `value` is not a finite number inside the bounds.
    """
    limit = LIMITS.get(key or name)
    if limit is None:  # a number with no range of its own in the table
        return check_number(name, value, unit or "-", **narrower)
    low, low_inclusive = limit.low, limit.low_inclusive
    given_low = narrower.get("low", -math.inf)
    given_inclusive = narrower.get("low_inclusive", False)
    if given_low > low or (given_low == low and not given_inclusive):
        low, low_inclusive = given_low, given_inclusive
    high = min(limit.high, narrower.get("high", math.inf))
    if limit.also and is_real(value) and value in limit.also:
        return float(value)
    try:
        return check_number(name, value, unit or limit.unit, low=low, low_inclusive=low_inclusive, high=high)
    except ParameterError as exc:
        if not limit.also:
            raise
        allowed, got = exc.message.rsplit(", got ", 1)
        exactly = " or ".join(f"{v:g}" for v in limit.also)
        raise ParameterError(name, f"{allowed} or exactly {exactly}, got {got}") from None


def is_sequence(value: Any) -> bool:
    """Whether `value` is an ordered sequence of items: a list, a tuple or a one-dimensional array.

    A string is none (iterated, ``"abc"`` would be three items ``a``, ``b``,
    ``c``), nor a mapping or a set (no order to pair by), nor a generator
    (no length), nor a 0-d or 2-d array.
    """
    import collections

    import numpy as np

    if isinstance(value, np.ndarray):
        return value.ndim == 1
    # text and bytes of every kind are one value, not items (a bytearray b'\x05\x07' was the point 5, 7)
    text = (str, bytes, bytearray, memoryview, collections.UserString)
    return isinstance(value, Sequence) and not isinstance(value, text)


def check_sequence(name: str, value: Any, what: str) -> tuple[Any, ...]:
    """`value` as a tuple if :func:`is_sequence`, else a :class:`ParameterError` naming `name` ("a list of `what`")."""
    if not is_sequence(value):
        raise ParameterError(name, f"must be a list or a tuple of {what}, got {shown(value)}")
    return tuple(value)


def check_point(name: str, value: Any, unit: str | None = None, *, key: str | None = None) -> tuple[float, float]:
    """`value` as a point ``(x, z)`` on the ground: two numbers, each checked by :func:`check_limited`.

    The one rule for every such point (a target, a start); a sequence or an
    array of two, not a mapping, a set or a string.

    Raises
    ------
    ParameterError
        Naming `name`, if `value` is not two numbers each within the range
        of :data:`LIMITS` ``[key or name]``.
    """
    if not is_sequence(value) or len(value) != 2:
        text = shown(value)
        raise ParameterError(name, f"must be two numbers (x, z) [{unit or _unit(name, key)}], got {text}")
    x, z = (check_limited(name, value[i], unit, key=key) for i in range(2))
    return x, z


def _unit(name: str, key: str | None) -> str:
    limit = LIMITS.get(key or name)
    return "m" if limit is None else limit.unit


def check_heading(name: str, value: Any) -> float:
    """`value` as a true track [degrees, 0 to 360] (:data:`LIMITS` ``["heading"]``), naming `name`.

    The one rule for every heading that places a jump on the map or turns a
    speed and direction into components, in every subcommand.
    """
    # -0.0 is 0.0: a track printed "-0°" and written -0.0 is the same track
    return check_limited(name, value, key="heading") + 0.0


def check_whole(name: str, value: Any, *, key: str | None = None) -> int:
    """`value` as an int inside :data:`LIMITS` ``[key or name]``, or a :class:`ParameterError` naming `name`."""
    limit = LIMITS[key or name]
    allowed = f"a whole number from {int(limit.low)} to {int(limit.high)}"
    # compared as floats: a float16 compared with 100000 overflowed its own type (a RuntimeWarning)
    if is_real(value) and not is_whole(value) and float(value).is_integer() and limit.low <= float(value) <= limit.high:
        value = int(value)  # TOML's 1e3 and 1000.0 are floats; the number is whole
    if not is_whole(value) or not limit.low <= value <= limit.high:
        raise ParameterError(name, f"must be {allowed}, got {shown(value)}")
    return int(value)


def check_runner(executor: Any = None, **callbacks: Any) -> None:
    """Refuse, before a run starts, an `executor` with no ``submit`` or `callbacks` (``progress=...``) that cannot be called.

    Both are only used once samples or solves are under way: ``progress=5``
    ended a dispersion with "'int' object is not callable" after its first
    sample, and ``executor="pool"`` with "'str' object has no attribute 'submit'".

    Raises
    ------
    TypeError
        Naming the argument and what it must be.
    """
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise TypeError(
            "executor must be a concurrent.futures.Executor (a thread or process pool, a Dask "
            f"Client.get_executor()) or None, got {shown(executor)}"
        )
    for name, callback in callbacks.items():
        if callback is not None and not callable(callback):
            raise TypeError(f"{name} must be a callable or None, got {kind_shown(callback)}")


#: The words a descent too slow to simulate to the ground begins with (:func:`check_run_length`), by which a caller
#: names the option that made it so (``paratrooper.cli.options``).
TOO_SLOW = "the descent at"


def check_run_length(
    drop: float,
    slowest_rate: float,
    duration: float,
    output_step: float,
    one_grid: bool,
    drag: str,
    outputs: bool = True,
) -> None:
    """Refuse a jump whose simulation would not end in reasonable time.

    Parameters
    ----------
    drop : float
        Height from the exit to the ground [m].
    slowest_rate : float
        The slowest steady descent rate of the jump, in its densest air [m/s].
    duration : float
        The jump's duration [s] (``math.inf``: to the ground).
    output_step : float
        Spacing of the output samples [s].
    one_grid : bool
        Whether the whole jump is one solve on the output grid (``report`` fidelity).
    drag : str
        The parameter to name if the descent is too slow (the open canopy's drag).
    outputs : bool
        Whether the run samples every `output_step` (all fidelities but ``fast``).

    Notes
    -----
    At the slowest steady rate ``v`` the jumper reaches the ground after at
    most about ``drop/v`` seconds, which must be at most :data:`MAX_DURATION`
    for a jump run to the ground. The report's single grid spans the whole
    (finite) duration: ``duration/output_step`` points, at most
    :data:`MAX_GRID_POINTS`. A run outputs ``min(duration, drop/v)/output_step``
    samples, at most :data:`MAX_OUTPUT_POINTS`.
    """
    reach = drop / slowest_rate if slowest_rate > 0.0 else math.inf
    if duration == math.inf and reach > MAX_DURATION:
        raise ParameterError(
            drag,
            f"{TOO_SLOW} {slowest_rate:.3g} m/s would take about {reach:.3g} s; at most {MAX_DURATION:g} s "
            "is simulated: check the mass, drag and gravity, or give a duration",
        )
    samples = min(duration, reach) / output_step
    if outputs and samples > MAX_OUTPUT_POINTS:
        raise ParameterError(
            "output_step",
            f"the run would output about {samples:.3g} samples, at most {MAX_OUTPUT_POINTS}: "
            f"give an output step of at least {min(duration, reach) / MAX_OUTPUT_POINTS:.3g} s",
        )
    if one_grid and duration == math.inf:
        raise ParameterError(
            "duration",
            "the report's single grid spans the whole duration, so it needs a finite one; "
            "use the 'accurate' or 'fast' fidelity to run to the ground",
        )
    points = duration / output_step + 1.0
    if one_grid and points > MAX_GRID_POINTS:
        raise ParameterError(
            "output_step",
            f"the report's single grid would have {points:.0f} points, at most {MAX_GRID_POINTS}: "
            f"give an output step of at least {duration / (MAX_GRID_POINTS - 1):.3g} s or a shorter duration",
        )
