"""``paratrooper weather FILE --at LAT LON --time ISO``: the weather over a point from a file.

Thin over :mod:`paratrooper.weather`: read the profile (or, without ``--at``
and ``--time``, say what the file holds), print it, and write the JSON, the
wind table and the figure, every output checked before the file is read,
made before any is written, and all of them written or none.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from paratrooper.cli.options import (
    EXIT_OK,
    announce,
    check_output_paths,
    number_option,
    report_stream,
    weather_point,
    whole_option,
)
from paratrooper.errors import ParameterError, WeatherError
from paratrooper.plotting.files import DPI, figure_format

#: How many of a file's missing fields (:attr:`~paratrooper.weather.read.FileInfo.missing`) its description lists.
MISSING_SHOWN = 3
#: The options that name what a :class:`~paratrooper.errors.WeatherError` is about, by its parameter.
OPTIONS = {"time": "--time", "member": "--member", "lat": "--at", "lon": "--at"}


def add_parser(sub: Any) -> None:
    """The ``weather`` subcommand."""
    parser = sub.add_parser(
        "weather",
        help="winds, temperature and density aloft over a point, from a NetCDF, GRIB or sounding file",
        description="Read the weather over a point at a time from an ERA5 or GFS file (NetCDF or GRIB, the extra "
        "paratrooper[weather]) or a University of Wyoming TEXT:LIST sounding: pressure, geometric altitude, wind, "
        "temperature and density at each level, lowest first. Without --at and --time, say what the file holds.",
    )
    parser.add_argument("file", type=Path, metavar="FILE", help="the weather file (NetCDF, GRIB or sounding text)")
    point = parser.add_argument_group("the point")
    point.add_argument(
        "--at", nargs=2, type=number_option, metavar=("LAT", "LON"), help="latitude and longitude of the point [deg]"
    )
    point.add_argument("--time", metavar="ISO", help="the time, ISO 8601, UTC unless it says (2020-02-22T06:00Z)")
    point.add_argument("--member", type=whole_option, metavar="N", help="the ensemble member (default: the first)")
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="write the profile as JSON ('-': standard output)")
    out.add_argument(
        "--csv",
        type=Path,
        metavar="FILE",
        help="write a wind table for --wind-table (altitude,speed,direction, with --heading) ('-': standard output)",
    )
    out.add_argument(
        "--figure", type=Path, metavar="FILE", help="wind and temperature against altitude (png, svg, pdf)"
    )


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper weather``: 0 done, 2 bad input (raised as ParameterError)."""
    try:
        return _run(args)
    except WeatherError as exc:  # the library's parameter, as the option the user typed
        raise exc.renamed(OPTIONS.get(exc.parameter, exc.parameter)) from None


def _run(args: argparse.Namespace) -> int:
    from paratrooper.io.files import json_text, write_outputs
    from paratrooper.weather import export, use
    from paratrooper.weather.read import describe, read_profile

    if (args.at is None) != (args.time is None):
        given, missing = ("--at", "--time") if args.time is None else ("--time", "--at")
        raise ParameterError(missing, f"is needed with {given}: give both, or neither to describe the file")
    if args.figure is not None:
        figure_format("--figure", args.figure)
    outputs = {"--json": args.json, "--csv": args.csv, "--figure": args.figure}
    targets = check_output_paths(outputs, {"FILE": args.file}, stdout=("--json", "--csv"))
    stream = report_stream(targets)
    if args.at is None:
        typed = [name for name, value in (*outputs.items(), ("--member", args.member)) if value is not None]
        if typed:  # named by the option typed, as every refusal is: "--at" was typed by nobody
            raise ParameterError(
                typed[0],
                "needs a point and a time, the profile's: give --at LAT LON and --time ISO (without them the "
                "file is described)",
            )
        for line in info_lines(describe(args.file)):
            print(line, file=stream)
        return EXIT_OK
    # the point, the time and the member checked as simulate, plan and guide check theirs, before the profile is read
    lat, lon = weather_point(args)
    info = describe(args.file)
    use.check_times(info, [use.iso_time(use.parse_time(args.time, "--time"))], args.file, "--time")
    use.check_member(info, args.member, args.file, "--member")
    profile = read_profile(args.file, lat=lat, lon=lon, time=args.time, member=args.member)
    for line in export.profile_table(profile):
        print(line, file=stream)
    # every output is made before any is written, and all of them are written or none (write_outputs)
    writes: list[tuple[Any, Any, bool]] = []
    if args.json is not None:
        document = json_text(export.profile_dict(profile)) + "\n"
        writes.append((targets["--json"], lambda f: f.write(document), False))
    if args.csv is not None:
        table = export.wind_table_text(profile)
        writes.append((targets["--csv"], lambda f: f.write(table), False))
    if args.figure is not None:
        from paratrooper.plotting.weather import plot_profile

        figure = plot_profile(profile)["figure"]
        fmt = figure_format("--figure", args.figure)
        writes.append((targets["--figure"], lambda f: figure.savefig(f, format=fmt, dpi=DPI), True))
    write_outputs(writes)
    for target, _, _ in writes:
        announce(target, stream)
    return EXIT_OK


def info_lines(info: Any) -> list[str]:
    """What :func:`paratrooper.weather.describe` found, as text."""
    from paratrooper.weather.interpolate import members_text

    lines = [f"{info.format} file {info.source!r}"]
    if info.times:
        span = info.times[0] if len(info.times) == 1 else f"{info.times[0]} to {info.times[-1]}"
        lines.append(f"times: {len(info.times)}, {span}")
    if info.members:
        lines.append(f"members: {len(info.members)}, {members_text(info.members)}")
    lat, lon = info.latitude, info.longitude
    if info.spacing is None:
        lines.append(f"station: {lat[0]:g}, {lon[0]:g}")
    else:
        lines.append(
            f"grid: latitudes {lat[0]:g} to {lat[1]:g}, longitudes {lon[0]:g} to {lon[1]:g}, "
            f"spacing {info.spacing[0]:g} by {info.spacing[1]:g} deg"
        )
    if info.levels:
        lines.append(f"levels: {len(info.levels)}, {info.levels[0] / 100:g} to {info.levels[-1] / 100:g} hPa")
    lines.append(f"variables: {', '.join(info.variables)}")
    lines += [f"note: {note}" for note in info.notes]
    if info.missing:
        shown = "; ".join(info.missing[:MISSING_SHOWN])
        more = len(info.missing) - MISSING_SHOWN
        lines.append(f"missing: {shown}" + (f"; and {more} more" if more > 0 else ""))
    return lines
