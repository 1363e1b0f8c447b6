"""``paratrooper guide``: fly a steerable canopy from its opening point to a target.

Thin over :mod:`paratrooper.gekko.guide`: parse, build the canopy and the
flight, solve, print, write files. Bad input exits with status 2 and one
line; a failed solve with status 1; nothing is written in either case.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import math
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from paratrooper.angles import compass
from paratrooper.cli.geo import add_target_at, check_one_target, check_target_at, local_target
from paratrooper.cli.options import (
    EXIT_NO_GO,
    EXIT_OK,
    GLIDE_OPTION_NAMES,
    add_canopy_options,
    add_figure_options,
    add_parameter_options,
    announce,
    canopy_from_args,
    check_brake_point,
    check_inert,
    check_output_paths,
    check_weather_options,
    exit_advice,
    flag,
    glide_mass_blamed,
    heading_advice,
    input_paths,
    jump_from_args,
    needs,
    number_option,
    track_heading,
    whole_option,
)
from paratrooper.errors import ParameterError
from paratrooper.scenario import schema

#: The jump's parameters that are the guide's options for the flight's air, wind, mass and gravity
#: (the scenario schema's rows; their defaults are the canopy's reference mass and density and
#: standard gravity, with which it flies the speeds it is given).
JUMP_OPTIONS = (
    "mass",
    "gravity",
    "gravity_model",
    "ground_elevation",
    "atmosphere",
    "air_density",
    "wind_x",
    "wind_z",
    "wind_profile",
    "wind_reference_height",
    "wind_exponent",
    "wind_roughness",
    "wind_table",
    "wind_scale",
    "wind_turn",
)
#: The guide's words for its wind's axes, in place of the schema's (a jump's, along the aircraft's track):
#: an opening's x and z are fixed, whatever the canopy's heading (--open-heading turns the canopy, not them);
#: a whole jump's wind is its scenario's, and these options are refused beside it.
AXES_HELP = {
    "wind_x": "wind toward local +x, whatever the canopy's heading (on the map toward --heading; at the "
    "reference height of a profile)",
    "wind_z": "wind toward local +z, right of +x (at the reference height of a profile)",
}
#: Library parameter names and their options, for the one-line errors.
OPTION_NAMES = {
    **{name: p.flag for name, p in schema.FLIGHT.items()},
    **{name: schema.PARAMETERS[name].flag for name in JUMP_OPTIONS},
    **{name: p.flag for name, p in schema.SETTINGS.items()},
    "target_at": "--target-at",
    "open_at": "--open-at",
    "jump": "--scenario",
    "reachable_area": "--reachable-area",
    **GLIDE_OPTION_NAMES,
    "airspeed": "--airspeed",
    "step": "--step",
    "hit_tolerance": "--hit-tolerance",
}


def add_parser(subparsers: Any) -> None:
    """Add ``guide`` to the command line's subcommands."""
    p = subparsers.add_parser(
        "guide",
        help="fly a steerable canopy from its opening point to a target (GEKKO optimal control)",
        description="The heading programme that lands a steerable canopy closest to a target, whether the "
        "target is reachable, and the reachable area. Locally, the opening point is at the origin (or --start), "
        "and the target is in metres on fixed axes, x and z to its right; the canopy opens heading along x, or "
        "--open-heading degrees from +x toward +z, which turns the canopy and not the axes. On the map, --open-at "
        "LAT LON is the opening point and --heading the true direction of x there; the target is then --target-at "
        "LAT LON (or still --target X Z), and the GeoJSON, KML and HTML map show the flight. The winds --wind-x/z "
        "are along x and z (on the map, along and across --heading); a speed,direction --wind-table gives them "
        "from a forecast. "
        "With --scenario the flight starts where a whole jump's gliding canopy opens: the exit is the origin "
        "(--exit LAT LON on the map) and x the aircraft's track, as in simulate.",
    )
    flight = p.add_argument_group("flight")
    add_parameter_options(flight, schema.FLIGHT.values())
    flight.add_argument(
        "--scenario",
        type=Path,
        metavar="FILE.toml",
        help="instead of --open-altitude, a whole jump: its exit, free fall and opening, with its gliding canopy "
        "(or --canopy), wind, air and ground",
    )
    flight.add_argument(
        "--reachable-area",
        type=whole_option,
        metavar="N",
        help="also find the reachable area's boundary in N directions",
    )
    flight.add_argument(
        "--hit-tolerance",
        type=number_option,
        default=1.0,
        metavar="M",
        help="largest miss counted as a hit [m] (default 1)",
    )
    flight.add_argument(
        "--step", type=number_option, metavar="S", help="longest element of the solve's grid [s] (default 3)"
    )
    needs(
        flight.add_argument(
            "--workers", type=whole_option, metavar="N", help="threads for the reachable area (default: cores)"
        ),
        "--reachable-area",
    )
    flight.add_argument(
        "--quiet",
        action="store_true",
        help="no progress (a bar at a terminal with --reachable-area, a line every few seconds elsewhere)",
    )
    from paratrooper.cli.cluster import add_cluster_options

    add_cluster_options(p, "the reachable area's flights")
    from paratrooper.gekko.guide import MAX_ITER, MAX_TIME

    limits = (schema.SETTINGS[name] for name in ("max_time", "max_iter"))
    add_parameter_options(flight, limits, {"max_time": MAX_TIME, "max_iter": MAX_ITER})
    geo = p.add_argument_group("on the map (WGS84)")
    geo.add_argument(
        "--open-at",
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        help="the opening point [degrees]: the local origin, instead of --start",
    )
    geo.add_argument(
        "--exit",
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        help="with --scenario, the exit point [degrees]: the local origin; --heading is the aircraft's true track",
    )
    geo.add_argument(
        "--heading",
        type=number_option,
        metavar="DEG",
        help="true direction of local +x at the opening point, clockwise from north [degrees, 0 to 360]; "
        "also turns a speed,direction --wind-table into components",
    )
    add_target_at(geo, "--open-at")
    add_canopy_options(p, default="mc6")
    p.set_defaults(canopy=None)  # mc6, unless a scenario gives its own canopy
    air = p.add_argument_group(
        "air, wind and weight (a scenario has its own; default the canopy's reference density and mass)"
    )
    rows = (schema.PARAMETERS[name] for name in JUMP_OPTIONS)
    add_parameter_options(air, (dataclasses.replace(r, help=AXES_HELP.get(r.name, r.help)) for r in rows))
    out = p.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="write the result as JSON")
    add_figure_options(out, "the figures")
    out.add_argument("--geojson", type=Path, metavar="FILE", help="the flight on the map as GeoJSON (needs --open-at)")
    out.add_argument("--kml", type=Path, metavar="FILE", help="the same for Google Earth (needs --open-at)")
    out.add_argument(
        "--map", type=Path, metavar="FILE.html", help="an interactive map, works without a network (needs --open-at)"
    )
    from paratrooper.cli.options import add_weather_options

    add_weather_options(p, members=False, point=("exit", "open_at"))  # one flight under one profile


def _wind_table(path: Path, heading: float | None, geographic: bool) -> Any:
    from paratrooper.physics.wind import read_wind_table

    try:
        return read_wind_table(path, heading, on_map=geographic)
    except ParameterError as exc:
        if exc.parameter != "heading":
            raise
        raise exc.renamed("--heading") from None


def _segments(result: Any, tolerance: float = 0.5) -> list[tuple[float, float, float, float, float]]:
    """The programme as pieces of about constant turn rate: (t0, t1, rate, heading0, heading1)."""
    rates = result.turn_rate
    pieces: list[tuple[float, float, float, float, float]] = []
    start = 0
    for i in range(1, rates.size + 1):
        if i == rates.size or abs(rates[i] - rates[start]) > tolerance:
            t0, t1 = result.t[start], result.t[i]
            rate = (result.heading[i] - result.heading[start]) / (t1 - t0)
            pieces.append((t0, t1, rate, result.heading[start], result.heading[i]))
            start = i
    return pieces


def _where(frame: Any, x: float, z: float) -> str:
    """`` at LAT, LON`` of a local point on the map, or nothing without a map."""
    if frame is None:
        return ""
    p = frame.point(x, z)
    return f" at {p.lat:.6f}, {p.lon:.6f}"


def _shown(value: float, digits: int) -> float:
    """`value` rounded to `digits` decimals, a negative zero as 0: a straight flight's rate is 0.00, not -0.00."""
    return round(value, digits) + 0.0


def _degrees(heading: float) -> float:
    """A heading [degrees] to a tenth, from 0 to below 360: 359.97 is printed 0.0, not 360.0."""
    from paratrooper.angles import shown_heading

    return shown_heading(heading)


def _report(canopy: Any, flight: Any, result: Any, area: Any, frame: Any = None, jump: str | None = None) -> str:
    # the speeds the flight flies, at the jump's weight: a preset's are at its reference mass (MC-6: 144 kg), and an
    # 80-kg jumper read a sink of 5.03 m/s for the 3.74 flown
    mass = flight.jump.jumper.mass
    v, s = canopy.loaded(mass, flight.jump.gravity).trim
    true = 0.0 if frame is None else frame.heading  # headings are printed true on the map
    unit = "deg" if frame is None else "deg true"
    x0, z0 = flight.start
    # fixed decimals, as every other length of the report: a scenario's opening printed (401.558, -8.85598) m
    where = f"({_shown(x0, 2):.2f}, {_shown(z0, 2):.2f}) m" if frame is None else _where(frame, x0, z0)[4:]
    lines = [] if jump is None else [jump]
    lines += [
        f"canopy {canopy.name}: airspeed {v:.2f} m/s, sink {s:.2f} m/s (glide ratio {v / s:.2f}) "
        f"at {mass:.4g} kg and {canopy.reference_density:g} kg/m³, turn rate up to {canopy.max_turn_rate:g} deg/s",
        f"opening {flight.height:.2f} m above the ground at {where}, "
        f"heading {_degrees(flight.heading if frame is None else true + flight.heading):.1f} {unit}"
        + ("" if frame is None else f"; local x toward {_degrees(frame.heading):g} deg true, z to its right"),
    ]
    if result is not None:
        land = result.landing
        lines.append(f"time under canopy {land.t:.1f} s")
        tx, tz = result.target
        verdict = "reachable" if result.reachable else "NOT reachable; nearest reachable point"
        lines.append(
            f"target{_where(frame, tx, tz)} ({tx:.2f}, {tz:.2f}) m: {verdict}, miss distance {result.miss_distance:.3f} m"
            if frame is not None
            else f"target ({tx:g}, {tz:g}) m: {verdict}, miss distance {result.miss_distance:.3f} m"
        )
        lines.append(
            f"landing t = {land.t:.2f} s{_where(frame, land.x, land.z)}, x = {_shown(land.x, 2):.2f} m, "
            f"z = {_shown(land.z, 2):.2f} m, ground speed {land.ground_speed:.2f} m/s, "
            f"sink {land.sink_rate:.2f} m/s, heading {_degrees(true + land.heading):.1f} {unit}"
        )
        if result.final_heading is not None:
            lines.append(
                f"final approach: the last {flight.final_approach:g} s straight at "
                f"{_degrees(true + result.final_heading):.1f} {unit}, into the wind"
            )
        lines.append("heading programme (turn rate constant within 0.5 deg/s over each row):")
        label = "heading [deg]" if frame is None else "heading [deg true]"
        lines.append(f"  {'from [s]':>9} {'to [s]':>8} {'rate [deg/s]':>13} {label:>22}")
        for t0, t1, rate, h0, h1 in _segments(result):
            lines.append(
                f"  {t0:9.1f} {t1:8.1f} {_shown(rate, 2):13.2f} {_degrees(true + h0):10.1f} -> "
                f"{_degrees(true + h1):7.1f}"
            )
    if area is not None:
        r = [math.hypot(x - area.centre[0], z - area.centre[1]) for x, z in area.points()]
        cx, cz = area.centre
        lines.append(
            f"reachable area: {len(r)} directions, {min(r):.0f} to {max(r):.0f} m from the wind's drift alone "
            f"({cx:.0f}, {cz:.0f}) m{_where(frame, cx, cz)}; air distance {area.air_distance:.0f} m"
        )
    return "\n".join(lines)


def _ground(args: argparse.Namespace) -> float:
    return 0.0 if args.ground_elevation is None else float(args.ground_elevation)


def _limits(args: argparse.Namespace) -> dict[str, Any]:
    return {name: getattr(args, name) for name in ("max_time", "max_iter") if getattr(args, name) is not None}


def _final_approach(args: argparse.Namespace) -> float:
    return 0.0 if args.final_approach is None else args.final_approach


def _build(args: argparse.Namespace, frame: Any = None) -> Any:
    """The flight of the options: the canopy opening at a height, its jump's air and wind the schema's options."""
    from paratrooper.gekko.guide import Flight
    from paratrooper.physics.glide import PRESETS

    if args.open_altitude is None:
        raise ParameterError("--open-altitude", "give the height of the opening above the ground, or --scenario FILE")
    canopy = canopy_from_args(args, PRESETS["mc6"])
    scenario = {name: getattr(args, name) for name in JUMP_OPTIONS if name != "wind_table"}
    scenario = {name: value for name, value in scenario.items() if value is not None}
    wind, air = _weather(args, frame)
    if air is not None:
        scenario.update(wind=wind, atmosphere=air.kind, atmosphere_table=air)
    elif args.wind_table is not None:
        scenario["wind_table"] = _wind_table(args.wind_table, args.heading, frame is not None)
    try:
        flight = Flight.opening(
            canopy,
            args.open_altitude,
            start=(0.0, 0.0) if args.start is None else tuple(args.start),
            heading=0.0 if args.open_heading is None else args.open_heading,
            final_approach=_final_approach(args),
            **_limits(args),
            **scenario,
        )
    except ParameterError as exc:
        if exc.parameter != "heading":  # the library's keyword: here --heading is the track's on the map
            raise glide_mass_blamed(exc, args, lambda retried: _build(retried, frame)) from None
        raise exc.renamed("--open-heading") from None
    check_inert(flight.jump, {name: getattr(args, name) for name in JUMP_OPTIONS})
    return flight


def _weather(args: argparse.Namespace, frame: Any) -> tuple[Any, Any]:
    """The wind and the atmosphere of ``--weather`` over the opening point (None, None without it)."""
    from paratrooper.cli.options import weather_errors, weather_from_args
    from paratrooper.weather import use

    weather = weather_from_args(args)
    if weather is None:
        args.weather_used = None
        return None, None
    ground = _ground(args)  # _frame refused --weather without the opening point on the map
    with weather_errors(args):  # a reader's error as the option typed (--weather, --open-at)
        profile = next(iter(weather.profiles().values()))
        use.check_ground(profile, ground)  # the canopy lands on it: the wind down to it must be the file's
    if profile.altitude[-1] < ground + args.open_altitude:
        raise ParameterError(
            "--weather",
            f"the profile reaches {profile.altitude[-1]:.0f} m, below the opening at {ground + args.open_altitude:.0f} m",
        )
    table = use.profile_atmosphere(profile)
    args.weather_used = {
        "weather": weather,
        "profiles": {weather.member: profile},
        "notes": [
            *profile.notes,
            *filter(None, [use.ground_note(profile, ground), table.outside(ground, ground + args.open_altitude)]),
        ],
        "parameters": weather.parameters(profile),
    }
    return use.profile_wind(profile, frame.heading, ground), table


#: What a whole jump's scenario gives, refused beside ``--scenario``.
SCENARIO_GIVES = (
    "open_altitude",
    "start",
    "open_heading",
    "open_at",
    *JUMP_OPTIONS,
)


def _build_jump(args: argparse.Namespace) -> tuple[Any, str]:
    """The flight from where a whole jump's canopy opens, and a line about the jump."""
    from paratrooper.gekko.guide import canopy_flying, jump_flight
    from paratrooper.gekko.simulation import simulate
    from paratrooper.physics.glide import GlideCanopy
    from paratrooper.scenario.file import scenario_weather

    if args.weather is not None or scenario_weather(args.scenario) is not None:
        # the weather gives them, not the file: "change it in the scenario file" sent the user round in a circle,
        # to a key the file's [weather] refuses
        check_weather_options(args)
    for name in SCENARIO_GIVES:
        if getattr(args, name) is not None:
            option = flag(name)
            if name == "open_at":  # a whole jump opens where its flight takes it: it is placed by its exit
                raise ParameterError(option, "places an opening; a whole jump (--scenario) is placed by --exit LAT LON")
            raise ParameterError(option, "comes from the jump with --scenario: change it in the scenario file")
    jump = jump_from_args(args)  # the scenario, its weather and the canopy options, as every jump is built
    if not isinstance(jump.canopy, GlideCanopy):
        raise ParameterError(
            "--canopy",
            f"the jump {jump.name!r} has a round canopy: give it a glide_canopy, or --canopy mc6|ram-air|sport|glide",
        )
    check_brake_point(args, jump.canopy)  # a scenario's canopy too, before the jump is simulated
    jump = jump.with_(drag_law="vector")  # a gliding canopy flies on the vector law
    result = simulate(jump, opening_only=True)  # the guidance flies from the opening: no descent to simulate
    if result.deploy is None:
        raise ParameterError("--scenario", f"the canopy of the jump {jump.name!r} does not open before the ground")
    flying = canopy_flying(result, jump)
    if flying is result.final:
        raise ParameterError("--scenario", f"the jump {jump.name!r} lands while its canopy fills: open it higher")
    flight = jump_flight(jump, flying, "--scenario", final_approach=_final_approach(args), **_limits(args))
    fills = "" if flying is result.deploy else f", flying at t = {flying.t:.2f} s"
    line = (
        f"jump {jump.name!r}: exit {jump.exit.altitude - jump.ground_elevation:g} m above the ground, canopy open at "
        f"t = {result.deploy.t:.2f} s after exit{fills}; times below are from then"
    )
    return flight, line


def _frame(args: argparse.Namespace) -> Any:
    """The map frame, or None; refuses map options without it.

    Its origin is the opening point (``--open-at``), or a whole jump's exit
    (``--exit`` with ``--scenario``); ``--heading`` is the true direction of
    local +x there (for a whole jump, the aircraft's track). ``--weather``
    is read over the opening point and turned onto these axes, so it needs
    the frame too (a whole jump's is read as ``simulate`` reads it).
    """
    from paratrooper.io.geo import TrackFrame, check_heading, check_track_point

    jump = args.scenario is not None
    if args.exit is not None and not jump:
        raise ParameterError(
            "--exit", "places a whole jump (--scenario) on the map; for an opening point give --open-at"
        )
    option, origin, what, x = (
        ("--exit", args.exit, "the exit", "the aircraft's true track")
        if jump
        else ("--open-at", args.open_at, "the opening point", "the true direction of local +x at the opening")
    )
    wants = [f"--{o}" for o in ("geojson", "kml", "map") if getattr(args, o) is not None]
    weather = not jump and getattr(args, "weather", None) is not None
    check_one_target(args)
    if origin is None:
        asked = [*(["--target-at"] if args.target_at is not None else []), *wants, *(["--weather"] if weather else [])]
        if asked:
            advice = exit_advice(args) if jump else f"give {option} LAT LON and --heading DEG ({x})"
            raise ParameterError(asked[0], f"needs {what} on the map: {advice}")
        if not jump and args.heading is not None and args.wind_table is None:
            raise ParameterError("--heading", "applies to --open-at or a speed,direction --wind-table only")
        return None
    if not jump and args.start is not None:
        raise ParameterError("--start", "give either --start X Z (local metres) or --open-at LAT LON, not both")
    point = check_track_point(option, origin[0], origin[1])
    # a whole jump's track is the scenario's heading where --heading is not typed, as in simulate and plan
    heading = track_heading(args) if jump else args.heading
    if heading is None:
        users = f"{option} and --weather need" if weather else f"{option} needs"
        raise ParameterError("--heading", f"{users} {x}: {heading_advice(args)}")
    frame = TrackFrame(point, check_heading("--heading", heading))
    check_target_at(args, point, what)
    return frame


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper guide``; returns the exit status."""
    try:
        return _run(args)
    except ParameterError as exc:
        exc = _untyped_final(exc, args)
        raise exc.renamed(OPTION_NAMES.get(exc.parameter, exc.parameter)) from None


def _untyped_final(exc: ParameterError, args: argparse.Namespace) -> ParameterError:
    """`exc` named by the opening's height when it blames a final approach the user did not type.

    Without ``--final-approach`` the final is 0 s, so it outlasts the flight
    only when the opening leaves no time under canopy at all: the height's fault.
    """
    if exc.parameter != "final_approach" or args.final_approach is not None:
        return exc
    option = "--scenario" if args.open_altitude is None else "--open-altitude"
    height = "the scenario's opening" if args.open_altitude is None else f"{args.open_altitude:g} m"
    return ParameterError(option, f"{height} above the ground is too low for any flight under canopy: open higher")


def _run(args: argparse.Namespace) -> int:
    from paratrooper.cli.geo import check_installed
    from paratrooper.validation import check_limited, check_whole

    inputs = input_paths(args)
    outputs = {"--json": args.json, "--geojson": args.geojson, "--kml": args.kml, "--map": args.map}
    targets = check_output_paths(outputs, inputs)
    if args.figures is not None:
        from paratrooper.io.files import check_folder

        names = tuple(f"{n}.{args.figure_format}" for n in ("guided_track", "heading"))
        check_folder("--figures", args.figures, names, inputs, targets)
    frame = _frame(args)
    check_installed(args)
    if args.target is None and args.target_at is None and args.reachable_area is None:
        raise ParameterError("--target", "give a target X Z (or --target-at LAT LON), or --reachable-area N, or both")
    if args.workers is not None:  # the rule of every subcommand's --workers
        check_whole("workers", args.workers)
    if args.reachable_area is not None:  # before any solve: the library checks it after the target's
        check_whole("reachable_area", args.reachable_area)
    from paratrooper.gekko.guide import check_hit_tolerance

    check_hit_tolerance(args.hit_tolerance)  # before the jump of --scenario is simulated
    for value in args.target or ():  # the library's own rule, before the jump of --scenario is simulated
        check_limited("target", value)
    from paratrooper.cli.cluster import check_cluster, cluster_executor

    check_cluster(args, applies=args.reachable_area is not None, needs="give --reachable-area N")
    with cluster_executor(args) as executor:  # a scheduler that cannot be reached is refused before any solve
        return _fly(args, targets, frame, executor)


def _fly(args: argparse.Namespace, targets: dict[str, Any], frame: Any, executor: Any) -> int:
    """The checked run: the guidance, the reachable area (on `executor` if given), the report and the outputs."""
    from paratrooper.cli.geo import write_geo
    from paratrooper.gekko.guide import STEP, guide, reachable_area
    from paratrooper.io.files import json_text, write_output

    jump = None
    if args.scenario is not None:
        flight, jump = _build_jump(args)
    else:
        flight = _build(args, frame)
    canopy = flight.canopy
    target = local_target(args, frame)
    step = STEP if args.step is None else _step(args.step, flight)
    result = area = None
    with _progress(args, guided=bool(target)) as flown:
        if target:
            result = guide(flight, target, step=step, hit_tolerance=args.hit_tolerance)
            flown(1)
        if args.reachable_area is not None:
            before = 1 if target else 0
            area = reachable_area(
                flight,
                args.reachable_area,
                step=step,
                executor=executor,
                workers=args.workers,
                progress=lambda done: flown(before + done),
            )
    print(_report(canopy, flight, result, area, frame, jump))
    data: dict[str, Any] = result.to_dict() if result is not None else {"canopy": canopy.to_dict()}
    data["flight"] = {
        "open_altitude": flight.height,
        "ground_elevation": flight.ground_elevation,
        "start": list(flight.start),
        "heading": flight.heading,
        "atmosphere": flight.jump.air.kind,
        "mass": flight.jump.jumper.mass,  # the canopy block's speeds are at its reference_mass
    }
    if args.scenario is not None:
        data["flight"]["scenario"] = str(args.scenario)
    from paratrooper.cli.options import print_weather_notes, weather_parameters

    if weather_parameters(args) is not None:
        data["weather"] = weather_parameters(args)
        data["flight"]["atmosphere"] = "table"
    print_weather_notes(args, sys.stdout, flight.jump)
    if area is not None:
        data["reachable_area"] = area.points()
        data["reachable_area_centre"] = list(area.centre)
    if frame is not None:
        data["geographic"] = _geographic(frame, result, area, flight.start, args.scenario is not None)
    if args.json is not None:
        text = json_text(data)  # a missing or infinite number is null
        write_output(targets["--json"], lambda f: f.write(text + "\n"))
        announce(args.json)
    if frame is not None and (args.geojson or args.kml or args.map):
        features = (result.features(frame) if result is not None else []) + (
            area.features(frame) if area is not None else []
        )
        if result is None:  # the opening is the result's first feature; without one it is drawn here
            from paratrooper.io.geo import feature

            o = frame.point(*flight.start)
            features.insert(0, feature("opening", "Point", [o.lat], [o.lon], "opening", height=flight.height))
        o = frame.point(*flight.start)
        title = f"guided {canopy.name}: opening {flight.height:g} m over {o.lat:.5f}, {o.lon:.5f}"
        write_geo(features, args, targets, f"paratrooper guide: {canopy.name}", title=title)
    if args.figures is not None:
        from paratrooper.plotting.guide import save_guidance_figures

        for path in save_guidance_figures(result, args.figures, area, fmt=args.figure_format, option="--figures"):
            announce(path)
    return EXIT_NO_GO if result is not None and not result.reachable else EXIT_OK


@contextlib.contextmanager
def _progress(args: argparse.Namespace, guided: bool) -> Iterator[Callable[[int], None]]:
    """One progress for the whole run, from its start: yields ``flown(done)``, the flights done so far.

    Without ``--reachable-area``, the one guidance solve's heartbeat (its
    share done cannot be known). With it, one :func:`progress_bar` counts
    the flights: the target's guidance (if `guided`) and the farthest
    flight in each direction. A progress of each phase would start its
    interval again with the phase: a guidance just shorter than the
    interval, then the area, would run almost two intervals without a line.
    A long solve gives no update, so a thread shows the progress again five
    times an interval meanwhile: off a terminal a line comes every
    :data:`~paratrooper.cli.options.PROGRESS_INTERVAL` seconds from the
    start, and a terminal's bar shows its elapsed time running. Nothing
    with ``--quiet``.
    """
    from paratrooper.cli import options

    if args.reachable_area is None:
        with options.heartbeat("guide", args.quiet):
            yield lambda done: None
        return
    bar = options.progress_bar(args.reachable_area + int(guided), "flight", args.quiet, "guide")
    if bar is None:
        yield lambda done: None
        return
    try:
        with options.ticking(bar) as flown:
            yield flown
    finally:
        bar.close()


def _step(step: float, flight: Any) -> float:
    """A ``--step`` the grid can keep: at most :data:`~paratrooper.gekko.guide.MAX_ELEMENTS` elements.

    The library stretches a longer grid's elements to the cap (the default
    step on a long flight); a step asked for on the command line is refused
    instead, before any solve, so that it is never silently changed.
    """
    from paratrooper.gekko.guide import MAX_ELEMENTS, descent
    from paratrooper.validation import check_number, rounded_up

    step = check_number("--step", step, "s", low=0.0, high=60.0)
    duration = descent(flight).duration
    if duration / step > MAX_ELEMENTS:
        least = rounded_up(duration / MAX_ELEMENTS)  # so that it is allowed
        raise ParameterError(
            "--step",
            # a step of 1e-320 s made "inf elements"
            f"{step:g} s would cut the {duration:.1f} s under canopy into more than the {MAX_ELEMENTS} elements "
            f"allowed: give at least {least:.3g} s",
        )
    return step


def _geographic(frame: Any, result: Any, area: Any, start: Any = (0.0, 0.0), jump: bool = False) -> dict[str, Any]:
    """The JSON's ``geographic`` block: the frame and the latitude/longitude of the opening, target, landing, area.

    A whole jump's (`jump`) also has its exit, the frame's origin.
    """
    block: dict[str, Any] = {"opening": frame.point(*start).to_dict(), "heading": frame.heading}
    if jump:
        block["exit"] = frame.origin.to_dict()
    if result is not None:
        land = result.landing
        block["target"] = frame.point(*result.target).to_dict()
        block["landing"] = frame.point(land.x, land.z).to_dict()
        block["true_heading"] = [[t, compass(frame.heading + h)] for t, h in result.programme()]
    if area is not None:
        lat, lon = frame.to_geodetic(area.x, area.z)
        block["reachable_area"] = [{"lat": float(a), "lon": float(b)} for a, b in zip(lat, lon, strict=True)]
        block["reachable_area_centre"] = frame.point(*area.centre).to_dict()
    return block
