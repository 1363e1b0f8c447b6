"""Scenario files: jumps in TOML, read into and written from :class:`Jump`.

A scenario holds the jump's parameters as top-level keys and the numerical
settings in a ``[numerics]`` table::

    name = "report"
    altitude = 5000.0        # [m]
    deploy_time = 60.0       # [s]

    [numerics]
    fidelity = "accurate"

TOML has no null: ``deploy_time = false`` says that the jump has no deploy
time (an optional parameter that the report's jump gives). A scenario is laid
over the report's jump (:data:`REPORT_JUMP`), and the
command-line options over the scenario, by :func:`apply_layer`: a key that
gives a quantity another way (``deploy_altitude`` for ``deploy_time``, a
canopy for a lumped ``drag_open``, a gliding canopy for either, a wind table for ``wind_x``) clears the
other way from the layer below.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import re
import sys
from collections.abc import Callable, Collection, Iterable, Mapping
from pathlib import Path
from typing import Any

from paratrooper.errors import ParameterError, printable
from paratrooper.io.files import read_text
from paratrooper.scenario import schema
from paratrooper.scenario.jump import REPORT_JUMP, Jump, Numerics, check_jump_keys
from paratrooper.validation import file_text, is_real, is_sequence, is_whole, known_names, number_shown, shown


def apply_layer(data: dict[str, Any], layer: dict[str, Any]) -> dict[str, Any]:
    """`layer` laid over `data` (both :meth:`Jump.to_dict` layouts), as a new dict.

    The alternatives `layer` replaces are cleared (see
    :data:`paratrooper.scenario.schema.ALTERNATIVES`), and
    its ``numerics`` table is merged key by key.
    """
    data, layer = dict(data), dict(layer)
    numerics = numerics_table(layer.pop("numerics", {}))
    # a key said absent (None; a file's `deploy_altitude = false`) gives no way of the quantity, and clears none: the
    # report's 60-s pull was cleared, and the refusal named deploy_time, which the file did not hold
    data.update(schema.cleared_by(k for k, v in layer.items() if v is not None and v is not False))
    data.update(layer)
    data["numerics"] = {**data.get("numerics", {}), **numerics}
    return data


def numerics_table(value: Any) -> dict[str, Any]:
    """A layer's ``numerics`` as a table: a :class:`Numerics` as all its settings, a table as given.

    Raises
    ------
    ParameterError
        Naming ``numerics``, for anything else.
    """
    if isinstance(value, Numerics):
        return dataclasses.asdict(value)
    if not isinstance(value, dict):
        raise ParameterError("numerics", f"must be a table or a Numerics, got {shown(value)}")
    return value


if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def read_scenario(path: str | Path, option: str = "scenario") -> dict[str, Any]:
    """The raw tables of a scenario file (or another TOML file of the package's), as a dict.

    A run asks for its scenario's keys in many places (its heading, its
    weather, its uncertainty, the messages naming its keys): the file is
    read and parsed once while it is unchanged (its path, size and
    modification time), and each caller gets its own copy.

    Raises
    ------
    ParameterError
        Named `option` (the file's option, ``--scenario`` or ``--groups``)
        if the file is missing, unreadable or not valid TOML.
    """
    import copy
    import os
    import stat

    from paratrooper.io.files import check_file_name

    check_file_name(path, option)
    try:
        st = os.stat(path)
    except (OSError, ValueError):  # the reader names what is wrong
        return _parsed(Path(path), option)
    key: tuple[Any, ...] = (os.path.realpath(path), st.st_ino, st.st_size, st.st_mtime_ns)
    if stat.S_ISFIFO(st.st_mode):
        # a pipe or a FIFO is read once for all the reads of one jump: its writer has gone after the first
        # (load_jump forgets it, so that a FIFO read again gives what is written to it then)
        key = (os.path.realpath(path), st.st_ino)
    if key not in _PARSED:
        if len(_PARSED) >= 8:
            _PARSED.pop(next(iter(_PARSED)))
        _PARSED[key] = _parsed(Path(path), option)
    return copy.deepcopy(_PARSED[key])


#: The scenarios parsed, by file and its state (:func:`read_scenario`): a few files a run.
_PARSED: dict[tuple[Any, ...], dict[str, Any]] = {}


def forget_pipes() -> None:
    """Forget the scenarios read from pipes and FIFOs (keyed without a size or time): the next read is the next writer's.

    A named FIFO polled by :func:`load_jump` gave its first writer's jump again.
    """
    for key in [k for k in _PARSED if len(k) == 2]:
        del _PARSED[key]
    from paratrooper.io.files import forget_streams

    forget_streams()  # the tables they named, read from FIFOs, with them


def _parsed(path: Path, option: str) -> dict[str, Any]:
    """The scenario file at `path` read and parsed (:func:`read_scenario`'s checks)."""
    text = read_text(path, option, "utf-8-sig")  # a BOM (some Windows editors write one) is dropped
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(option, f"{str(path)!r} is not valid TOML: {exc}") from None
    except ValueError:  # Python's own cap on the digits of an integer, met inside tomllib's int()
        raise ParameterError(option, f"{str(path)!r} is not valid TOML: {TOO_BIG}") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables by recursion
        data = None
    if data is None or _depth(data) > MAX_DEPTH:
        raise ParameterError(option, f"{str(path)!r} nests arrays or tables more than {MAX_DEPTH} deep")
    key = _too_big(data)
    if key is not None:
        raise ParameterError(option, f"{str(path)!r} is not valid TOML: {key}: {TOO_BIG}")
    return data


#: TOML's integers are 64-bit (the spec asks a parser to refuse any other,
#: which tomllib does not); a larger one overflowed the float of a number's check.
TOML_INTEGERS = (-(2**63), 2**63 - 1)
TOO_BIG = "an integer outside TOML's 64-bit range (-2^63 to 2^63-1); write a float such as 1e30 if that was meant"


def _too_big(value: Any, where: str = "") -> str | None:
    """The dotted key (or array index) of the first integer in `value` outside :data:`TOML_INTEGERS`, else None."""
    todo = [(value, where)]
    while todo:
        item, at = todo.pop()
        if isinstance(item, dict):
            todo.extend((v, f"{at}.{k}" if at else str(k)) for k, v in item.items())
        elif isinstance(item, list):
            todo.extend((v, f"{at}[{i}]") for i, v in enumerate(item))
        elif is_whole(item):
            if not TOML_INTEGERS[0] <= item <= TOML_INTEGERS[1]:
                return at
    return None


#: Deepest nesting of tables and arrays read from a scenario: a gliding
#: canopy's heading programme is 4 deep (the file, [glide_canopy], the
#: programme, its rows); anything far deeper is not a scenario.
MAX_DEPTH = 32


def _depth(value: Any) -> int:
    """How deep tables and arrays nest in `value` (a plain value is 0), without recursion."""
    deepest = 0
    todo = [(value, 1)]
    while todo:
        item, level = todo.pop()
        children = item.values() if isinstance(item, dict) else item if isinstance(item, list) else None
        if children is None:
            continue
        deepest = max(deepest, level)
        todo.extend((child, level + 1) for child in children if isinstance(child, (dict, list)))
    return deepest


#: The keys of a scenario that name a file it reads, and what the file is, as messages name it.
FILE_KEYS = {"wind_table": "wind table", "atmosphere_table": "atmosphere table"}


def scenario_inputs(path: str | Path) -> dict[str, Path]:
    """The files a scenario reads, by what they are (``"wind table"``, ``"weather file"``), as paths beside it.

    The files its keys name (:data:`FILE_KEYS`, a value that is a file name
    rather than an inline table) and its ``[weather]`` file: none may be an
    output of the run that reads them.
    """
    path = Path(path)
    raw = read_scenario(path)
    found = {what: path.parent / raw[key] for key, what in FILE_KEYS.items() if isinstance(raw.get(key), str)}
    weather = raw.get("weather")
    if isinstance(weather, dict) and isinstance(weather.get("file"), str):
        found["weather file"] = path.parent / weather["file"]
    return found


def along_the_track(data: Mapping[str, Any], folder: Path, typed: Collection[str] = ()) -> str | None:
    """The key of a scenario's wind given along and across a track, which only a track places; None if none.

    ``wind_x`` or ``wind_z`` other than 0, an inline ``[wind_table]`` (its
    arrays are components), or a ``wind_table`` file of components
    (``altitude,wind_x,wind_z``, read from the scenario's `folder`), not all
    zeros (a calm, on every track), unless the parameters `typed` replace it (a typed ``wind_table`` replaces
    ``wind_x`` and ``wind_z``, a typed ``wind_x`` the table). A key that is
    no number is left to the jump to refuse.
    """
    from paratrooper.physics.wind import wind_table_layout
    from paratrooper.validation import is_real, is_sequence

    replaced = {*typed, *schema.cleared_by(typed)}
    for name in ("wind_x", "wind_z"):
        if name not in replaced and is_real(data.get(name)) and data[name] != 0.0:
            return name
    table = data.get("wind_table")
    if "wind_table" in replaced:
        return None
    if isinstance(table, str):
        if wind_table_layout(folder / table) != "components":
            return None
        from paratrooper.physics.wind import read_wind_table

        # a table of zeros is a calm, on every track, as a scenario's wind_x = 0 is
        return None if read_wind_table(folder / table).is_calm else "wind_table"
    if not isinstance(table, dict):
        return None
    winds = [table.get(k) for k in ("wind_x", "wind_z")]
    calm = all(w is not None and is_sequence(w) and all(is_real(v) and v == 0.0 for v in w) for w in winds)
    return None if calm else "wind_table"


def check_jump_track(jump: Jump, heading: float) -> None:
    """Refuse a plan of `jump` on the true track `heading` [deg] that would turn its winds (:func:`check_frame`).

    A jump that keeps its scenario's heading (:attr:`Exit.heading <paratrooper.scenario.jump.Exit>`)
    has its winds along and across that track; a calm jump, or one not
    placed, flies on any.
    """
    from paratrooper.angles import check_frame

    if jump.exit.heading is not None and jump.has_wind:
        check_frame(heading, jump.exit.heading, "the jump's winds")


#: A jump's winds, each of which a typed wind replaces (:data:`~paratrooper.scenario.schema.ALTERNATIVES`).
WINDS = ("wind_table", "wind_x", "wind_z")


def resolve_wind_table(
    data: dict[str, Any],
    folder: Path,
    heading: float | None = None,
    *,
    on_map: bool = False,
    typed: Collection[str] = (),
) -> dict[str, Any]:
    """Turn a scenario's ``wind_table = "FILE.csv"`` (and ``heading``) into a :class:`WindTable`.

    A relative file name is taken from the scenario's `folder`. The
    `heading` argument (a typed ``--heading``) wins over the scenario's
    ``heading`` key, as every option wins over its scenario key. A table
    given inline (``[wind_table]`` with ``altitude``, ``wind_x``, ``wind_z``
    arrays) is kept as it is. `on_map` is :func:`~paratrooper.physics.wind.read_wind_table`'s.
    A scenario's ``heading`` is the aircraft's track, on the map or off it,
    with winds or without: the jump keeps it (``exit.heading``).

    A scenario whose winds are along and across a track (``wind_x``,
    ``wind_z``, an inline table, a component table file) may give that track
    as its ``heading`` (``paratrooper fit --scenario-out`` does): the
    winds' frame, which a typed heading of another track would turn with the
    aircraft; that is refused, unless the parameters `typed` (the winds an
    option gives) replace those winds.
    """
    from paratrooper.physics.wind import read_wind_table
    from paratrooper.validation import check_heading

    data = dict(data)
    own = data.pop("heading", None)  # checked by scenario_data, named by its file
    table = data.get("wind_table")
    replaced = {*typed, *schema.cleared_by(typed)}
    if isinstance(table, str) and "wind_table" in replaced:
        # a table the typed winds replace is not read: its layout, or a fault of it, is no matter
        data.pop("wind_table")
        table = None
    # only a scenario's own heading makes a frame of its winds: without one, its table file is not read twice
    along = own is not None and along_the_track(data, folder, typed) is not None
    if along and heading is not None:
        from paratrooper.angles import check_frame

        # the typed track's own range first: NaN was "would turn the scenario's winds"
        check_frame(check_heading("heading", heading), own, "the scenario's winds")
    if isinstance(table, str):
        from paratrooper.physics.wind import wind_table_layout

        # a component table along the scenario's own heading (a calm one too: along is None for it)
        frame = on_map or (own is not None and wind_table_layout(folder / table) == "components")
        data["wind_table"] = read_wind_table(folder / table, own if heading is None else heading, on_map=frame)
        return data
    # a scenario's own heading without winds along it (none, a calm, winds typed over them) is still the
    # aircraft's track, which the jump keeps and plan and guide fly: a file shared by every subcommand was
    # refused by simulate as giving a key that "applies to" nothing, and a calm was that or not by how it was
    # written (wind_x = 0 refused, a table of zeros taken)
    return data


def resolve_atmosphere_table(data: dict[str, Any], folder: Path) -> dict[str, Any]:
    """Turn a scenario's ``atmosphere_table = "FILE.csv"`` into a :class:`~paratrooper.physics.atmosphere.TabulatedAtmosphere`.

    A relative file name is taken from the scenario's `folder`; a table
    given inline (``[atmosphere_table]`` with the ``altitudes``,
    ``temperatures``, ``pressures`` and ``densities`` arrays) is kept as it is.
    """
    table = data.get("atmosphere_table")
    if not isinstance(table, str):
        return data
    from paratrooper.physics.atmosphere import read_atmosphere_table

    return {**data, "atmosphere_table": read_atmosphere_table(folder / table)}


#: The keys of a scenario's ``[weather]`` table.
WEATHER_KEYS = ("file", "time", "member")
#: The weather readers' parameters, by the ``[weather]`` key that gives each (a reader calls its file ``weather``).
READER_KEYS = {"weather": "file", "time": "time", "member": "member"}


def weather_key(parameter: str, path: str | Path) -> str | None:
    """The key of `path`'s ``[weather]`` that a weather reader's `parameter` came from, as a refusal names it.

    ``time in the [weather] of FILE``; None for a parameter no key gives.
    """
    key = READER_KEYS.get(parameter)
    return None if key is None else f"{key} in the [weather] of {path}"


#: The parameters a weather file gives the jump: a scenario or an option giving one beside it is refused,
#: as the file's wind and atmosphere replace them. The file's wind is a table of its levels, which has no
#: profile to shape (its exponent, roughness and reference height); ``wind_scale`` and ``wind_turn`` are not
#: among them: they act on the file's wind, a forecast's error (:func:`paratrooper.weather.use.weather_jump`).
WEATHER_GIVES = (
    "wind_table",
    "wind_x",
    "wind_z",
    "wind_profile",
    "wind_exponent",
    "wind_roughness",
    "wind_reference_height",
    "atmosphere",
    "atmosphere_table",
    "air_density",
)


def check_weather_gives(path: str | Path, weather: str) -> None:
    """Refuse a scenario that gives what a weather file gives (:data:`WEATHER_GIVES`): the file would replace it.

    `weather` names where the file comes from (``--weather``, or the scenario's ``[weather]``).

    Raises
    ------
    ParameterError
        Naming the key and the scenario file.
    """
    data = read_scenario(path)
    for key in WEATHER_GIVES:
        if key in data:
            raise ParameterError(f"{key} in {path}", f"{weather} gives the wind and the atmosphere: leave it out")


def scenario_weather(path: str | Path) -> dict[str, Any] | None:
    """A scenario's ``[weather]`` table (``file``, ``time``, ``member``), its file taken from the scenario's folder.

    Returns None if the scenario has none.

    Raises
    ------
    ParameterError
        Naming ``[weather] of FILE``, if the table is not a table, has other
        keys or no ``file``; naming the key (``time in the [weather] of
        FILE``) for a ``file`` that names a folder, a ``time`` that is not a
        string or a ``member`` that is not a whole number.
    """
    path = Path(path)
    where = f"[weather] of {path}"
    table = read_scenario(path).get("weather")
    if table is None:
        return None
    if not isinstance(table, dict):
        raise ParameterError(where, f"must be a table with {', '.join(WEATHER_KEYS)}, got {table!r}")
    unknown = sorted(set(table) - set(WEATHER_KEYS))
    if unknown:
        raise ParameterError(where, f"unknown key {unknown[0]!r}; {known_names(unknown[0], WEATHER_KEYS)}")
    if not isinstance(table.get("file"), str):
        raise ParameterError(where, 'needs file = "FILE" (a NetCDF, GRIB or sounding file)')
    from paratrooper.io.files import check_file_name

    # a key's fault named by the key, as every message of the table's keys is (file in the [weather] of FILE)
    check_file_name(table["file"], f"file in the {where}")
    when = table.get("time")
    if isinstance(when, dt.datetime):  # TOML's own date-time: with an offset, or local (then UTC)
        from paratrooper.weather.use import iso_time

        when = iso_time(when if when.tzinfo is not None else when.replace(tzinfo=dt.timezone.utc))
    elif when is not None and not isinstance(when, str):
        raise ParameterError(
            f"time in the {where}", f"must be an ISO 8601 time such as 2020-02-22T06:00Z, got {when!s}"
        )
    member = table.get("member")
    if member is not None and not is_whole(member):
        raise ParameterError(f"member in the {where}", f"must be a whole number, got {member!r}")
    return {"file": path.parent / table["file"], "time": when, "member": member}


def scenario_heading(path: str | Path) -> float | None:
    """The aircraft's true track a scenario file sets [degrees], checked and named by its file; None if it sets none.

    Named ``heading in FILE``: under a typed ``--heading``, a scenario's 400 was blamed on the option.
    """
    heading = read_scenario(path).get("heading")
    if heading is None or heading is False:  # TOML's `heading = false`: absent, as every optional key's
        return None
    from paratrooper.validation import check_heading

    return check_heading(f"heading in {Path(path)}", heading)


def scenario_data(
    path: str | Path, heading: float | None = None, *, on_map: bool = False, typed: Collection[str] = ()
) -> dict[str, Any]:
    """The scenario laid over the report's jump, as :meth:`Jump.to_dict`'s layout.

    The jump is named after the file unless the scenario names it; `heading`,
    `on_map` and `typed` are :func:`resolve_wind_table`'s.
    """
    raw = read_scenario(path)  # before a Path drops what names a folder ('day.toml/')
    if raw.get("heading") is not None:
        raw["heading"] = scenario_heading(path)  # None for `heading = false`
    path = Path(path)
    from paratrooper.io.files import check_file_name

    for key in FILE_KEYS:  # a key's file named as a folder ('sounding.csv/') was read as the file
        if isinstance(raw.get(key), str):
            check_file_name(raw[key], key)
    if "groups" not in raw:
        for key in schema.LOAD_KEYS:  # read only with the load's groups: a stick's plan dropped it without a word
            if key in raw:
                raise ParameterError(
                    f"{key} in {path}", "is a load's, and the file has no [[groups]]: give the groups, or leave it out"
                )
    table = raw.get("glide_canopy")
    if (
        isinstance(table, dict)
        and "fill_time" in table
        and "fill_time" in raw
        and raw["fill_time"] != table["fill_time"]
    ):
        # one file giving both: the table's was dropped (an option over the file's table replaces it, as ever)
        raise ParameterError(
            f"fill_time in {path}",
            f"is given twice, as fill_time = {raw['fill_time']!r} and glide_canopy.fill_time = "
            f"{table['fill_time']!r}: give one",
        )
    if raw.get("glide_canopy") not in (None, False) and "drag_law" not in raw:
        # a gliding canopy flies on the vector law, as with --canopy: the report's component law under it was
        # refused and blamed on --drag-law, which nobody typed
        raw["drag_law"] = "vector"
    # a [weather] file's winds are turned onto the scenario's heading too, as onto a typed --heading
    weather = isinstance(raw.get("weather"), dict)
    for key in schema.SECTIONS:  # read by others, not the jump's
        raw.pop(key, None)
    # a key misspelt is named before the heading's frame is judged: `wind_tabel` beside a heading was refused as
    # a heading that "applies to" nothing
    check_jump_keys(raw, tables=(*schema.SECTIONS, "numerics", "heading"))
    scenario = resolve_wind_table(raw, path.parent, heading, on_map=on_map or weather, typed=typed)
    # the track the jump's x axis is along, kept by the jump (a scenario written from it keeps its winds' frame)
    track = heading if heading is not None else raw.get("heading")
    if track is not None:
        scenario["heading"] = track
    scenario = resolve_atmosphere_table(scenario, path.parent)
    data = apply_layer(REPORT_JUMP.to_dict(), schema.from_toml(scenario))
    if "name" not in scenario:
        data["name"] = file_text(path.stem)  # a Latin-1 file name's bytes were no name a file could hold
    return data


def check_overridden(path: Path, layer: dict[str, Any]) -> None:
    """Refuse a scenario's value that an option overrides if it is invalid on its own, named by its key and file.

    The option's value is the one used, but the file is still wrong, and the
    next run without the option would refuse it: said now. Only each value's
    own rule is checked; a bound set by another key is the jump's to check.
    """
    raw = schema.from_toml(read_scenario(path))  # TOML's false is an absent optional parameter
    numerics: dict[str, Any] = raw["numerics"] if isinstance(raw.get("numerics"), dict) else {}
    checks: tuple[tuple[dict[str, Any], dict[str, Any], dict[str, Any], str], ...] = (
        (raw, schema.PARAMETERS, layer, ""),
        (numerics, schema.SETTINGS, layer.get("numerics", {}), "numerics."),
    )
    for table, parameters, given, prefix in checks:
        for name in sorted(set(given) & set(table) & set(parameters)):
            try:
                parameters[name].check(table[name])
            except ParameterError as exc:
                raise exc.renamed(f"{prefix}{name} in {path}") from None
    # a table's file that a typed wind or air replaces is not read, but is named: it must be there (a missing one
    # was taken under --wind-x, and refused by the next run without it)
    replaced = {*layer, *schema.cleared_by(layer)}
    for key in sorted(set(schema.FILE_TABLES) & replaced):
        file = raw.get(key)
        beside = Path(path).parent / file if isinstance(file, str) and file else None
        if beside is not None and (beside.is_dir() or not beside.exists()):
            from paratrooper.io.files import shown as path_shown

            # as the file is named when it is read: beside the scenario
            said = "is a folder, expected a file" if beside.is_dir() else "does not exist"
            raise ParameterError(f"{key} in {path}", f"file {path_shown(beside)} {said}")


#: A parameter that another sets where it is given (an atmosphere table is the atmosphere ``table``): an
#: error of the first is named by the second, the one the user gave.
SET_BY = {"atmosphere": "atmosphere_table"}


def bound_blamed(
    exc: ParameterError,
    layer: Mapping[str, Any],
    values: Mapping[str, Any] | None = None,
    scenario: str | Path | None = None,
    spell: Callable[[str], str] = str,
) -> ParameterError:
    """`exc` named by the given parameter that set the bound it breaks, where its own value was not given.

    ``--ground-elevation 6000`` under the report's 5000-m exit is the ground's
    error, not ``--altitude``'s, which the user never gave; ``--duration 30``
    under the report's 60-s pull is the duration's; ``load_jump(path,
    ground_elevation=3000)`` under the file's 1500-m pull is the keyword's.
    `layer` holds the parameters given (a None given too: the caller's own). With the jump's
    `values`, only a given parameter whose own bound the value breaks is
    blamed: a pull 5 m below the ground is not the given exit's fault. A
    value the `scenario` gives is named by its key and file. `spell` writes
    a parameter as the caller typed it (the command line's ``--option``;
    the library's keyword as it is).
    """
    name = exc.parameter
    given = dict(layer)
    # the parameters whose values bound this one (the schema's): the ground, the exit, the run's end
    row = schema.PARAMETERS.get(name)
    related = () if row is None else row.bounded_by
    if row is not None and values is not None and is_real(values.get(name)):
        related = tuple(other for other in related if _breaks_bound(row, values, other))
    typed = [other for other in related if other in given]
    if name in given or not typed or not is_real(given[typed[0]]):
        return exc
    shown_as = spell(name)
    if scenario is not None and name in read_scenario(scenario):
        shown_as = f"{name} in {scenario}"  # the file's exit under a typed ground was said to be --altitude
    said = number_shown(given[typed[0]])  # as given: a Fraction's :g failed
    return ParameterError(
        typed[0], f"{said} leaves the {shown_as} out of range ({exc.message}): give {spell(name)} too"
    )


def _breaks_bound(row: Any, values: Mapping[str, Any], other: str) -> bool:
    """Whether parameter `other`'s value alone sets the bound that `row`'s value in `values` breaks.

    A bound of another kind than below or above (a tied one) is taken as broken: the jump's rule says how.
    """
    bound = values.get(other)
    if other not in (row.below, row.above) or not is_real(bound):
        return True
    value = values[row.name]
    return bool(value > bound) if other == row.below else bool(value <= bound)


def inert_in_file(given: Mapping[str, Any], inert: Collection[str], replaced: Collection[str] = ()) -> set[str]:
    """The keys of `inert` (parameters that change nothing in the jump) that a scenario's tables `given` choose.

    A key at its default is no choice: the package's own scenarios (``fit --scenario-out``) write them all. Keys
    `replaced` (by a typed weather file) are no part of the jump to be checked against. The rule of the command
    line (``check_inert``) and of :func:`load_jump`.
    """
    return {k for k in inert if k in given and given[k] != schema.PARAMETERS[k].default and k not in replaced}


#: The keys that give a jump its wind, under which the drag law must be the vector one (``WIND_NEEDS_VECTOR``).
WIND_KEYS = ("wind_x", "wind_z", "wind_table")


def wind_law_blamed(
    exc: ParameterError,
    given: Mapping[str, Any],
    path: str | Path | None = None,
    spell: Callable[[str], str] = str,
) -> ParameterError:
    """A refusal of the report's drag law under a wind, named by the wind given where nobody gave the law.

    ``wind_z = 2`` in a scenario under the default law was "--drag-law: wind needs the 'vector' law", an
    option nobody typed. `given` holds the parameters the caller gave (an override, an option typed; None:
    not given); `path` the scenario, whose keys (its ``[weather]`` too) are named by key and file.
    """
    from paratrooper.scenario.jump import WIND_NEEDS_VECTOR

    if exc.parameter != "drag_law" or exc.message != WIND_NEEDS_VECTOR or given.get("drag_law") is not None:
        return exc
    raw = read_scenario(path) if path is not None else {}
    if "drag_law" in raw:
        return exc
    typed = spell is not str  # the command line's options, or the library's keywords
    law = f"give {spell('drag_law')} vector" if typed else 'give drag_law="vector"'

    def blows(value: Any) -> bool:  # a component of 0 gives no wind: the other one does
        return value is not None and value is not False and not (is_real(value) and value == 0)

    for key in (*WIND_KEYS, "weather"):
        if blows(given.get(key)):
            return ParameterError(spell(key), f"{WIND_NEEDS_VECTOR}: {law}")
    in_file = 'drag_law = "vector" in the scenario'
    for key in (*WIND_KEYS, "weather"):
        if blows(raw.get(key)) and not (given.get(key) is not None and not blows(given[key])):  # a 0 given: none
            where = f"[weather] of {path}" if key == "weather" else f"{key} in {path}"
            return ParameterError(
                where, f"{WIND_NEEDS_VECTOR}: {law + ', or ' + in_file if typed else 'give ' + in_file}"
            )
    return exc


def default_mass_ruled_out(exc: ParameterError) -> bool:
    """Whether `exc` refuses the jump's mass for the masses its gliding canopy flies (:data:`~paratrooper.physics.glide.MASS_RANGE_OF`)."""
    from paratrooper.physics.glide import MASS_RANGE_OF

    return exc.parameter in ("mass", "--mass") and MASS_RANGE_OF in exc.message


def glide_bound(exc: ParameterError) -> str | None:
    """Which bound of a gliding canopy `exc` is: ``"mass"`` (:func:`default_mass_ruled_out`), ``"slow"`` (a descent
    too slow to simulate, :func:`~paratrooper.validation.check_run_length`), or None for any other error."""
    from paratrooper.validation import TOO_SLOW

    if default_mass_ruled_out(exc):
        return "mass"
    if exc.parameter.split(" in ")[0] == "glide_canopy" and exc.message.startswith(TOO_SLOW):
        return "slow"
    return None


def glide_bound_setter(
    exc: ParameterError, attempts: Iterable[tuple[str, Callable[[], object]]], give: str = "mass", said: str = ""
) -> ParameterError | None:
    """`exc`, a gliding canopy's bound (:func:`glide_bound`), named by the first of `attempts` without which the jump
    is built; None if none is, or for another error.

    Each attempt is the name of an input given (an option, an override, a
    file's key) and a call that builds the jump without it. A bound is named
    by whoever set it: a typed turn rate was named for a mass that a typed
    ``--gravity 0.1`` ruled out, and a file's gravity for its canopy's. `give`
    spells the mass as the caller gives it; `said` is the value of a
    file's key (``gravity in FILE``), echoed.
    """
    bound = glide_bound(exc)
    if bound is None:
        return None
    for name, rebuild in attempts:
        try:
            rebuild()
        except ParameterError:
            continue  # the bound still there, or the jump incomplete without it (a brake glide ratio alone)
        if bound == "slow":
            return exc.renamed(name)
        return default_mass_left_out(exc, name, give=give, said=said if " in " in name else "")
    return None


def default_mass_left_out(exc: ParameterError, setter: str, give: str = "mass", said: str = "") -> ParameterError:
    """`exc` (:func:`default_mass_ruled_out`) named by `setter`, whose canopy, gravity or reference mass (`said`,
    as given) set the bound; `give` spells the mass as the caller gives it (``--mass``)."""
    what = f"{said} leaves the mass" if said else "leaves the default mass"
    return ParameterError(setter, f"{what} out of range ({exc.message}): give {give} too")


def blamed_on_file(
    exc: ParameterError, path: Path, typed: set[str], merged: Mapping[str, Any] | None = None
) -> ParameterError:
    """`exc` named by the scenario's key and file (``altitude in FILE``), where the value came from that file.

    An error about a value the file gives, and no option overrides, is the
    file's: naming ``--altitude``, which the user never typed, sends them to
    the command line. `typed` are the parameters the options gave; `merged`
    the jump's parameters that made `exc`, by which a gliding canopy's bound
    the file's own gravity set is named by it (:func:`glide_bound_setter`).
    """
    name = exc.parameter
    if name.removeprefix("numerics.") in typed or name.startswith("-") or f" in {path}" in name:
        return exc  # typed, an option's, or named by the file already (check_overridden's)
    if name.startswith("glide_canopy.") and "glide_canopy" in typed:  # the override's table, not the file's
        return exc
    raw = read_scenario(path)
    if merged is not None and "mass" not in raw and "mass" not in typed:
        by_gravity = glide_bound_setter(exc, _gravity_attempt(path, merged), said=file_gravity(path))
        if by_gravity is not None:
            return by_gravity
    canopy = raw.get("glide_canopy")
    if "mass" not in raw and isinstance(canopy, dict) and default_mass_ruled_out(exc):
        # the default mass out of the masses the file's own canopy flies (its reference mass, or speeds that reach the
        # limit of any canopy's): the file's choice, not --mass's; unless a canopy or a gravity given over it set it
        for setter in ("glide_canopy", "gravity"):
            if setter in typed:
                return default_mass_left_out(exc, setter)
        if is_real(canopy.get("reference_mass")):
            return default_mass_left_out(
                exc, f"glide_canopy.reference_mass in {path}", said=number_shown(canopy["reference_mass"])
            )
        return default_mass_left_out(exc, f"glide_canopy in {path}")
    if name in SET_BY and name not in raw and SET_BY[name] in raw:
        name = SET_BY[name]
        exc = exc.renamed(name)
    numerics = raw.get("numerics")
    if name in schema.SETTINGS and isinstance(numerics, dict) and name in numerics:
        return exc.renamed(f"numerics.{name} in {path}")
    if name.split(".")[0] in {printable(k) for k in raw}:  # a key as the error writes it ('alt\nitude' escaped)
        return exc.renamed(f"{name} in {path}")
    if name in schema.PARAMETERS and any(isinstance(k, str) and k in exc.message for k in raw):
        # a key the file lacks beside one it gives (canopy_cd without canopy_diameter): the file's to mend, unless
        # what was given over it is one the error names (glide_canopy=None took the file's canopy away)
        given = [k for k in sorted(typed) if k in schema.PARAMETERS and re.search(rf"\b{k}\b", exc.message)]
        if given:
            return exc.renamed(given[0])
        return exc.renamed(f"{name} in {path}")
    row = schema.PARAMETERS.get(name)
    related = () if row is None else row.bounded_by
    given = [other for other in related if other in raw and other not in typed]
    if given and isinstance(raw[given[0]], (int, float)) and not isinstance(raw[given[0]], bool):
        # the file's ground under the default exit: the ground's error, as a given ground's is (bound_blamed)
        return ParameterError(
            f"{given[0]} in {path}",
            f"{number_shown(raw[given[0]])} leaves the {name} out of range ({exc.message}): give {name} too",
        )
    return exc


def load_jump(path: str | Path, *, at: tuple[float, float] | None = None, **overrides: Any) -> Jump:
    """Read a scenario file into a :class:`Jump`; `overrides` are laid over it the same way.

    A scenario's ``[weather]`` is read at the point `at` (latitude,
    longitude [degrees]) and flown along the jump's heading, as the command
    line flies it at ``--at`` or ``--exit``; a scenario with one is refused
    without `at` (its weather was dropped, a calm in its place).

    The jump keeps where the file was (:attr:`Jump.origin`): a result of it
    written to the scenario's name replaced the scenario.

    Raises
    ------
    ParameterError
        A value of the file named by its key and the file; a ``[weather]``
        without `at`, a time or a heading; :class:`~paratrooper.errors.WeatherError`
        for a weather file that cannot give the profile.
    """
    from paratrooper.io.files import check_file_name, streams_read_once

    check_file_name(path, "scenario")  # as given: '' was its folder '.', a NUL the system's bare ValueError
    with streams_read_once():  # the tables it names, read from FIFOs once, however many readers look at them
        return _load_jump(path, at, dict(overrides))


def _load_jump(path: str | Path, at: tuple[float, float] | None, overrides: dict[str, Any]) -> Jump:
    """:func:`load_jump` of a checked name, its FIFOs read once."""
    from paratrooper.io.files import file_origin

    if "numerics" in overrides:  # a Numerics, as a Jump takes, failed as "not iterable" before anything was read
        overrides["numerics"] = numerics_table(overrides["numerics"])
    # a heading given is a typed --heading: a speed,direction table is turned onto it, and winds along the file's
    # own heading are not turned with it (check_frame); laid over the jump, it left the file's frame to its winds
    heading = overrides.pop("heading", None)
    given = {*overrides, *overrides.get("numerics", {}), *(["heading"] if heading is not None else [])}
    try:  # a pipe's text is read once per call, whatever the call refuses (forget_pipes)
        raw = read_scenario(path)
        weather = scenario_weather(path)
        point = None if weather is None else _weather_point(path, weather, at, overrides)
        if weather is None and at is not None:
            raise ParameterError("at", f"is the point of a scenario's [weather], and {path} has none: leave it out")
        if heading is not None:  # "abc" met a subtraction inside, a TypeError
            from paratrooper.validation import check_heading

            heading = check_heading("heading", heading)
        try:
            # the winds given replace the file's, whose frame is then no matter, as typed winds do on the command line
            data = scenario_data(path, heading, on_map=weather is not None, typed=tuple(overrides))
            check_overridden(Path(path), overrides)  # the file is wrong all the same, as the command line says
            merged = apply_layer(data, overrides)
            try:
                jump = Jump.from_dict(merged)
            except ParameterError as exc:  # a bound an override set, a law a wind given needs: the giver's
                bound = glide_bound(exc)
                given_mass = "mass" in overrides or "mass" in raw  # a mass given is itself out of range
                if bound is not None and not (bound == "mass" and given_mass):
                    setter = glide_bound_setter(
                        exc, _bound_attempts(data, overrides, path, bound), said=file_gravity(path)
                    )
                    if setter is not None:
                        raise setter from None
                blamed = bound_blamed(exc, overrides, merged, path)
                if blamed is exc:
                    blamed = wind_law_blamed(exc, overrides, path)
                if blamed is not exc:
                    raise blamed from None
                raise
        except ParameterError as exc:  # a value of the file's named by its key and the file, as the command line does
            raise blamed_on_file(exc, Path(path), given) from None
    finally:
        forget_pipes()
    if weather is not None:
        assert point is not None  # _weather_point refused a scenario's [weather] without one
        try:
            jump = _under_weather(path, jump, weather, point)
        except ParameterError as exc:  # the weather's wind under the default law: the [weather]'s, not drag_law's
            raise wind_law_blamed(exc, overrides, path) from None
    _check_inert(path, raw, jump, overrides)
    return dataclasses.replace(jump, origin=file_origin(path))


def file_gravity(path: str | Path) -> str:
    """The scenario's own gravity as it gives it ('' without one), for a message naming it."""
    gravity = read_scenario(path).get("gravity")
    return number_shown(gravity) if is_real(gravity) else ""


def _bound_attempts(
    data: dict[str, Any], overrides: dict[str, Any], path: str | Path, bound: str
) -> list[tuple[str, Callable[[], object]]]:
    """The jumps of a scenario's `data` under `overrides` without each override that may set a gliding canopy's
    `bound` (:func:`glide_bound`), then without the file's gravity."""
    # not the canopy itself: without a gliding canopy no jump has its bound (the command line cannot leave --canopy
    # out either), and the file's gravity that set it was named glide_canopy
    setters = ("gravity", "mass") if bound == "slow" else ("gravity",)

    def without(key: str) -> Callable[[], object]:
        return lambda: Jump.from_dict(apply_layer(data, {k: v for k, v in overrides.items() if k != key}))

    attempts = [(key, without(key)) for key in overrides if key in setters]
    if "gravity" not in overrides:
        attempts += _gravity_attempt(path, apply_layer(data, overrides))
    return attempts


def _gravity_attempt(path: str | Path, merged: Mapping[str, Any]) -> list[tuple[str, Callable[[], object]]]:
    """The jump of `merged` under the default gravity, as an attempt naming the scenario's own (none without one)."""
    if not file_gravity(path):
        return []
    return [(f"gravity in {path}", lambda: Jump.from_dict({k: v for k, v in merged.items() if k != "gravity"}))]


def _check_inert(path: str | Path, raw: Mapping[str, Any], jump: Jump, overrides: Mapping[str, Any]) -> None:
    """Refuse a key of the file, or an override, that changes nothing in `jump`, as the command line does.

    A whole layout read into a jump takes every key (:meth:`Jump.from_dict`): ``wind_scale = 7`` of a jump
    without wind was kept without a word, where ``simulate --scenario`` refused it. A wind that the file's
    ``[uncertainty]`` draws for each sample makes its parameters act (a dispersion's scenario).
    """
    from paratrooper.scenario.jump import changes_nothing, inert_beside

    table = raw.get("uncertainty")
    drawn = {str(k).strip().replace("-", "_") for k in table} if isinstance(table, dict) else set()
    inert = inert_beside(jump.flat, drawn)
    for name in sorted(inert):
        if overrides.get(name) is not None and overrides[name] != schema.PARAMETERS[name].default:
            raise ParameterError(name, changes_nothing(inert[name]))
    for name in sorted(inert_in_file(raw, inert, replaced=overrides)):
        raise ParameterError(f"{name} in {path}", changes_nothing(inert[name]))


def _weather_point(path: str | Path, weather: dict[str, Any], at: Any, overrides: dict[str, Any]) -> Any:
    """The point `at` of a scenario's ``[weather]``, checked with its time and what it gives, before any work.

    Raises
    ------
    ParameterError
        The table, without `at` or its time; `at` that is no point a track can have; a wind or atmosphere of the
        file or of `overrides`, which the weather gives (laid over it, an override was dropped without a word).
    """
    from paratrooper.io.geo import check_track_point

    where = f"[weather] of {path}"
    if at is None:
        raise ParameterError(where, "needs the point to read its profile at: give load_jump(path, at=(LAT, LON))")
    if weather["time"] is None:
        raise ParameterError(where, 'needs the time to read: give time = "ISO" (e.g. "2020-02-22T06:00Z") in it')
    if not is_sequence(at) or len(at) != 2:
        raise ParameterError("at", f"must be a (latitude, longitude) pair [degrees], got {shown(at)}")
    point = check_track_point("at", *at)
    check_weather_gives(path, "[weather]")
    replaced = sorted(set(overrides) & set(WEATHER_GIVES))
    if replaced:
        raise ParameterError(replaced[0], f"the {where} gives the wind and the atmosphere: leave it out")
    return point


def _under_weather(path: str | Path, jump: Jump, weather: dict[str, Any], point: Any) -> Jump:
    """`jump` under its scenario's weather read at `point` (a GeoPoint), along its heading (:func:`~paratrooper.weather.use.weather_jump`)."""
    from paratrooper.weather.read import read_profile
    from paratrooper.weather.use import weather_jump

    if jump.exit.heading is None:
        raise ParameterError(
            f"[weather] of {path}",
            "needs the aircraft's true track, to turn the file's winds into the jump's axes: give heading in the "
            "scenario, or load_jump(path, heading=DEG)",
        )
    try:
        profile = read_profile(
            weather["file"], lat=point.lat, lon=point.lon, time=weather["time"], member=weather["member"]
        )
    except ParameterError as exc:  # named as given, `at` and the table's keys: a bare "lat" or "time" was the reader's
        name = "at" if exc.parameter in ("lat", "lon") else weather_key(exc.parameter, path)
        if name is None:
            raise
        raise exc.renamed(name) from None
    return weather_jump(jump, profile, jump.exit.heading)


def to_toml(jump: Jump) -> str:
    """The jump as a scenario file's text (written by ``tomli-w``); :func:`load_jump` reads it back.

    Every string is escaped as TOML asks (a name may hold a newline, a quote
    or a control character); an infinite number is ``inf``.
    """
    import tomli_w

    return tomli_w.dumps(schema.to_toml(jump.to_dict()))


def write_jump(jump: Jump, path: str | Path) -> None:
    """Write `jump` to a scenario file, atomically (:func:`paratrooper.io.files.write_output`).

    Never over the jump's wind or atmosphere table; over the scenario it was
    read from, it is saved there (its tables written into it).
    """
    from paratrooper.io.files import write_output
    from paratrooper.scenario.jump import jump_inputs

    text = to_toml(jump)
    write_output(path, lambda f: f.write(text), option="path", inputs=jump_inputs(jump, scenario=False))
