"""``paratrooper plan``: where and when to release a stick so that it lands on a target, on a map.

Thin over :func:`paratrooper.planning.plan.plan_drop`: parse and check every
option (nothing is computed or written before they are all valid), plan,
print the plan, write the JSON, GeoJSON, KML and HTML map. Also the
``--exit``, ``--geojson`` and ``--kml`` options that ``simulate`` and
``dispersion`` take to put a jump on the map.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import re
import sys
from pathlib import Path
from typing import Any

from paratrooper.angles import shown_heading
from paratrooper.cli.geo import check_installed, with_geographic, write_geo, write_text
from paratrooper.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_NO_GO,
    EXIT_OK,
    Spelled,
    add_jump_options,
    announce,
    check_output_paths,
    check_seed,
    check_weather_given,
    exit_advice,
    flag,
    heading_advice,
    input_paths,
    json_with_weather,
    jump_from_args,
    number_option,
    option_name,
    print_weather_notes,
    report_stream,
    seed_or_fresh,
    track_heading,
    typed_blamed,
    typed_name,
    typed_parameters,
    weather_errors,
    weather_members,
    whole_option,
)
from paratrooper.errors import ParameterError
from paratrooper.plotting.files import figure_format, write_figure
from paratrooper.validation import counted, is_real

__all__ = ["add_geo_options", "add_parser", "exit_frame", "run", "with_geographic", "write_geo", "write_text"]


#: Monte Carlo samples of a drop zone's probabilities when --samples is not given.
SAMPLES = 200


def add_parser(sub: Any) -> None:
    """The ``plan`` subcommand: the jump options of ``simulate``, the target, the stick, the drop zone, the outputs."""
    parser = sub.add_parser(
        "plan",
        help="release point (CARP) and green light for a target in latitude/longitude, a stick, "
        "drop-zone probabilities, maps",
        description="Where must the aircraft release the jumpers so that they land on the target? The jump is "
        "simulate's (the report's, a --scenario, the options), run to the ground; --ground-elevation is the "
        "target's ground and --heading the aircraft's true track. Winds along/across the track (--wind-x/z) are "
        "relative to --heading; a speed,direction --wind-table gives them from a forecast.",
    )
    add_jump_options(parser, point="target_at")
    # the target is a latitude and longitude, so the jump is on the map; every jump runs to the ground
    parser.set_defaults(target_on_map=True, to_the_ground=True, flies_loads=True)
    parser.add_argument(
        "--reachable-area",
        type=whole_option,
        metavar="N",
        help="with a gliding canopy: its reachable area in N directions, and the release region (the exits "
        "from which the target is reachable)",
    )
    geo = parser.add_argument_group("target and aircraft")
    geo.add_argument(
        "--target-at",
        "--target",
        action=Spelled,
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        required=True,
        help="the target [degrees] (--target is its former name, still taken)",
    )
    geo.add_argument(
        "--exit-height",
        type=number_option,
        metavar="M",
        help="exit height above the target's ground [m], instead of --altitude (above sea level)",
    )
    load = parser.add_argument_group("a load of groups")
    load.add_argument(
        "--groups",
        type=Path,
        metavar="FILE.toml",
        help="plan a load of mixed groups on one pass (separation and [[groups]] tables, also read from a "
        "--scenario): the jump run (into the "
        "upper wind unless --heading is given), the exit order, each group's exit delay, opening and landing",
    )
    load.add_argument(
        "--separation",
        type=number_option,
        metavar="M",
        help="with --groups: least distance between consecutive groups' openings [m] (default: the file's, or 300)",
    )
    load.add_argument(
        "--second-pass",
        action="store_true",
        help="with --groups: plan the groups that cannot be separated on this pass on a second pass "
        "(default: refuse the load, naming the group and what would help)",
    )
    stick = parser.add_argument_group("stick")
    stick.add_argument("--jumpers", type=whole_option, default=1, metavar="N", help="jumpers in the stick (default 1)")
    stick.add_argument(
        "--exit-interval",
        type=number_option,
        metavar="S",
        help="time between two exits [s] (default 1; with --groups: the least between two groups' exits, "
        "default the file's or 5)",
    )
    dz = parser.add_argument_group("drop zone and probabilities")
    zone = dz.add_mutually_exclusive_group()
    zone.add_argument("--dz-radius", type=number_option, metavar="M", help="a circular drop zone about the target [m]")
    zone.add_argument("--dz-polygon", type=Path, metavar="FILE.geojson", help="a drop-zone polygon (GeoJSON, lon/lat)")
    dz.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="PARAM=DIST:A:B",
        help="an uncertain parameter, as for dispersion (repeatable)",
    )
    dz.add_argument("--samples", type=whole_option, metavar="N", help=f"Monte Carlo samples (default {SAMPLES})")
    dz.add_argument(
        "--seed", type=whole_option, metavar="K", help="seed of the random generator (default: a fresh one, printed)"
    )
    dz.add_argument("--workers", type=whole_option, metavar="W", help="parallel workers (default: one per core)")
    dz.add_argument(
        "--quiet", action="store_true", help="no progress (a bar at a terminal, a line every few seconds elsewhere)"
    )
    from paratrooper.cli.cluster import add_cluster_options

    add_cluster_options(parser, "the Monte Carlo's samples and the reachable area's flights")
    limits = parser.add_argument_group("go/no-go")
    limits.add_argument(
        "--min-probability",
        type=number_option,
        metavar="P",
        help="every jumper's probability of landing in the drop zone must stay at or above P (0-1): "
        "gives the release window, and is a go/no-go check",
    )
    limits.add_argument(
        "--max-ground-wind", type=number_option, metavar="M_S", help="largest wind 10 m above ground [m/s]"
    )
    limits.add_argument("--max-drift", type=number_option, metavar="M", help="largest wind drift [m]")
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="the plan as JSON")
    out.add_argument("--geojson", type=Path, metavar="FILE", help="the plan's points, lines and polygons as GeoJSON")
    out.add_argument("--kml", type=Path, metavar="FILE", help="the same for Google Earth (KML)")
    out.add_argument("--map", type=Path, metavar="FILE.html", help="an interactive map (works without a network)")
    add_sweep_options(parser)


def add_sweep_options(parser: argparse.ArgumentParser) -> None:
    """``--times START END [--every 1h] [--sweep-figure FILE]``: the drop planned at each of a weather file's times."""
    sweep = parser.add_argument_group("a plan for every forecast time (with --weather)")
    sweep.add_argument(
        "--times",
        nargs=2,
        metavar=("START", "END"),
        help="plan at every time from START to END (ISO 8601, both included) instead of --time",
    )
    sweep.add_argument(
        "--every",
        metavar="DURATION",
        help="the step of --times: 1h (default), 30min, 900s, 1d (a number alone: seconds)",
    )
    sweep.add_argument(
        "--sweep-figure",
        type=Path,
        metavar="FILE",
        help="the release point and the stick's worst probability against time (png, svg or pdf)",
    )


def add_geo_options(parser: argparse.ArgumentParser) -> None:
    """``--exit LAT LON``, ``--geojson`` and ``--kml`` for ``simulate`` and ``dispersion``."""
    geo = parser.add_argument_group("on the map (with --exit and --heading)")
    geo.add_argument(
        "--exit",
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        help="the exit point [degrees]; --heading is then the aircraft's true track there",
    )
    geo.add_argument("--geojson", type=Path, metavar="FILE", help="the jump on the map as GeoJSON (needs --exit)")
    geo.add_argument("--kml", type=Path, metavar="FILE", help="the same for Google Earth (needs --exit)")


def check_map_exit(args: argparse.Namespace) -> None:
    """Refuse ``--geojson`` or ``--kml`` without ``--exit`` (simulate, dispersion), named by the output typed.

    Before the jump is built: a ``--heading`` beside them was refused first, as needing a wind table.
    """
    wants = [option for option in ("--geojson", "--kml") if getattr(args, option[2:]) is not None]
    if wants and args.exit is None:
        raise ParameterError(wants[0], f"needs the exit on the map: {exit_advice(args)}")


def exit_frame(args: argparse.Namespace) -> Any:
    """The track frame of ``--exit`` and ``--heading``, or None; refuses map outputs without them."""
    from paratrooper.io.geo import TrackFrame, check_heading, check_track_point

    check_map_exit(args)
    if args.exit is None:
        return None
    origin = check_track_point("--exit", args.exit[0], args.exit[1])
    heading = track_heading(args)
    if heading is None:
        raise ParameterError("--heading", f"--exit needs the aircraft's true track: {heading_advice(args)}")
    check_installed(args)  # the outputs are checked by the caller, with the run's inputs and other outputs
    return TrackFrame(origin, check_heading("--heading", heading))


def _checked(args: argparse.Namespace, stick: bool = True) -> tuple[dict[str, Any], dict[str, Any]]:
    """Every option checked: the inputs of :func:`plan_drop` and the output targets; raises ParameterError before any work.

    With `stick` False (a load of groups), ``--exit-interval`` is the load's to check.
    """

    from paratrooper.io.geo import check_heading, check_track_point, read_polygon
    from paratrooper.planning.plan import DropZone

    target = check_track_point(typed_name(args, "target_at"), args.target_at[0], args.target_at[1])
    heading = track_heading(args)
    if heading is None:
        raise ParameterError("--heading", f"the aircraft's true track over the drop is needed: {heading_advice(args)}")
    heading = check_heading("--heading", heading)
    from paratrooper.validation import check_limited, check_whole

    check_whole("jumpers", args.jumpers)
    interval = 1.0 if args.exit_interval is None or not stick else args.exit_interval
    check_limited("exit_interval", interval)
    for name in ("dz_radius", "max_ground_wind", "max_drift"):
        if getattr(args, name) is not None:
            check_limited(f"--{name.replace('_', '-')}", getattr(args, name), key=name)
    if args.exit_height is not None:
        from paratrooper.planning.plan import check_exit_height

        check_exit_height("--exit-height", args.exit_height)
    if args.min_probability is not None:  # the library's range, said of the value as typed ("got 1" of 1.000000000001)
        check_limited("--min-probability", args.min_probability, key="min_probability")
    if args.samples is not None:
        check_whole("samples", args.samples)
    if args.workers is not None:
        check_whole("workers", args.workers)
    check_seed(args.seed)
    if args.exit_height is not None and args.altitude is not None:
        raise ParameterError(
            "--exit-height", "give either --exit-height (above the ground) or --altitude (above sea level), not both"
        )
    if (args.every is not None or args.sweep_figure is not None) and args.times is None:
        raise ParameterError("--every" if args.every is not None else "--sweep-figure", "applies to --times START END")
    if args.sweep_figure is not None:
        figure_format("--sweep-figure", args.sweep_figure)
    zone = None
    if args.dz_radius is not None:
        zone = DropZone(radius=args.dz_radius)
    elif args.dz_polygon is not None:
        zone = DropZone(polygon=read_polygon(args.dz_polygon, "--dz-polygon"))
        zone.check_holds(target, "--dz-polygon")
    from paratrooper.cli.options import uncertainty_of
    from paratrooper.scenario.file import read_scenario

    scenario = {} if args.scenario is None else read_scenario(args.scenario)
    # the scenario's [uncertainty] is sampled for a drop zone's probabilities; without one the plan is its
    # centre's, as it is with one (planned on the scenario's base, the release point moved 487 m when a drop
    # zone was added)
    uncertainty, where = uncertainty_of(args, scenario, needed=False)
    check_weather_given(args)  # the file the members are in is named before the drop zone they are for
    if getattr(args, "members", None) == "all" and zone is None:
        raise ParameterError("--members", "the members give drop-zone probabilities: give --dz-radius or --dz-polygon")
    if zone is None and args.vary:
        raise ParameterError(
            "--vary", "the Monte Carlo gives drop-zone probabilities: give --dz-radius or --dz-polygon"
        )
    if zone is not None and not uncertainty and getattr(args, "members", None) != "all":
        raise ParameterError("--vary", "a drop-zone probability needs uncertain inputs: give --vary PARAM=DIST:A:B")
    if args.min_probability is not None and zone is None:
        raise ParameterError("--min-probability", "needs a drop zone (--dz-radius or --dz-polygon) and --vary")
    # a plan without a Monte Carlo drew nothing: its samples and seed were dropped without a word
    drawn = uncertainty or getattr(args, "members", None) == "all"  # the members are drawn as samples too
    # what the Monte Carlo lacks, of the two: "give a drop zone and --vary" was said beside a scenario's [uncertainty]
    lacking = [*(["a drop zone (--dz-radius or --dz-polygon)"] if zone is None else []), *([] if drawn else ["--vary"])]
    for option, value in (("--samples", args.samples), ("--seed", args.seed)):
        if value is not None and lacking:
            raise ParameterError(
                option,
                f"is for the Monte Carlo of a drop zone's probabilities: give {' and '.join(lacking)}, or leave it out",
            )
    if args.workers is not None and zone is None and args.reachable_area is None:
        raise ParameterError(
            "--workers", "is for a drop zone's Monte Carlo or --reachable-area: give one of them, or leave it out"
        )
    from paratrooper.cli.cluster import check_cluster

    check_cluster(
        args,
        applies=zone is not None or args.reachable_area is not None,
        needs="give a drop zone and --vary, or --reachable-area",
    )
    _check_opening(args)
    try:
        jump = jump_from_args(_exit_height_as_altitude(args))
    except ParameterError as exc:
        if exc.parameter not in ("altitude", "--altitude") or args.exit_height is None:
            raise
        # the exit altitude is the one --exit-height gave, over the ground: named as the user typed it
        _, leaves, rest = exc.message.partition(" leaves ")
        said = f" leaves {rest}" if leaves else f": {exc.message}"
        raise ParameterError("--exit-height", f"{args.exit_height:g} m above the ground{said}") from None
    if args.reachable_area is not None and jump.flat["glide_canopy"] is None:
        raise ParameterError("--reachable-area", "needs a gliding canopy: --canopy mc6|ram-air|sport|glide")
    if args.reachable_area is not None:  # guide's rule, and its words (a huge count was echoed in 400 digits)
        from paratrooper.validation import check_whole

        check_whole("--reachable-area", args.reachable_area, key="reachable_area")
    if args.exit_height is not None:
        from paratrooper.planning.plan import check_exit_height

        check_exit_height("--exit-height", args.exit_height, jump.ground_elevation)
        jump = _replace(jump, "--exit-height", altitude=jump.ground_elevation + args.exit_height)
    jump = dataclasses.replace(jump, duration=math.inf)
    from paratrooper.cli.options import check_weather_uncertainty

    check_weather_uncertainty(args, uncertainty, where)
    from paratrooper.cli.options import check_table_uncertainty

    check_table_uncertainty(args, jump, uncertainty, where)
    if uncertainty:
        from paratrooper.cli.options import check_centres, uncertain_base
        from paratrooper.planning.uncertainty import check_polar

        check_polar(uncertainty, heading, where)
        jump = uncertain_base(args, jump, uncertainty, where)
        # in a load the offset moves each group's own opening, not the base jump's pull (which the groups replace)
        load = args.groups is not None or _scenario_groups(args) is not None
        check_centres(
            jump, {k: v for k, v in uncertainty.items() if not (load and k == "deploy_offset")}, where, heading
        )
        if zone is None:  # nothing to sample for: the nominal jump, at the centres
            from paratrooper.planning.dispersion import nominal_jump

            jump, uncertainty = nominal_jump(jump, uncertainty, heading), {}
    targets = check_output_paths(
        json=args.json,
        geojson=args.geojson,
        kml=args.kml,
        map=args.map,
        sweep_figure=args.sweep_figure,
        inputs=input_paths(args),
        stdout=("--json", "--geojson"),
    )
    check_installed(args)
    seed = seed_or_fresh(args.seed)
    inputs = {
        "jump": jump,
        "target": target,
        "heading": heading,
        "jumpers": args.jumpers,
        "exit_interval": interval,
        "airspeed": getattr(args, "airspeed", None),
        "drop_zone": zone,
        "uncertainty": uncertainty or None,
        "samples": SAMPLES if args.samples is None else args.samples,
        "seed": seed,
        "workers": args.workers,
        "min_probability": args.min_probability,
        "max_ground_wind": args.max_ground_wind,
        "max_drift": args.max_drift,
        "reachable_area": args.reachable_area,
        "members": weather_members(args, jump),
    }
    return inputs, targets


def _exit_height_as_altitude(args: argparse.Namespace) -> argparse.Namespace:
    """`args` with ``--exit-height`` given as the exit altitude over the jump's ground, so that the jump is built
    with its own exit: its pull and AAD altitudes are then checked against it, not against the default exit."""
    if args.exit_height is None:
        return args
    from paratrooper.scenario.jump import REPORT_JUMP

    ground = args.ground_elevation
    if ground is None and args.scenario is not None:
        from paratrooper.scenario.file import read_scenario

        ground = read_scenario(args.scenario).get("ground_elevation")
    if not is_real(ground):  # a bad one is the scenario's error
        ground = REPORT_JUMP.ground_elevation
    from paratrooper.planning.plan import check_exit_height

    check_exit_height("--exit-height", args.exit_height, ground)
    return argparse.Namespace(**{**vars(args), "altitude": ground + args.exit_height})


def _check_opening(args: argparse.Namespace) -> None:
    """Refuse an exit at or below an opening altitude given on the command line, naming the exit's option."""
    ground = args.ground_elevation if args.ground_elevation is not None else (0.0 if args.scenario is None else None)
    if args.exit_height is not None and ground is not None:
        exit_altitude, option = ground + args.exit_height, "--exit-height"
    elif args.altitude is not None:
        exit_altitude, option = args.altitude, "--altitude"
    else:
        return
    for name in ("deploy_altitude", "aad_altitude"):
        level = getattr(args, name)
        if level is not None and exit_altitude <= level:
            above = "" if ground is None else f", {exit_altitude - ground:g} m above the target's ground,"
            flag = f"--{name.replace('_', '-')}"
            raise ParameterError(
                option, f"the exit{above} must be above the opening height ({flag} {level:g} m above sea level)"
            )


def _signed(seconds: float) -> str:
    """`seconds` to the hundredth with its sign, 0 as +0.00 (a one-jumper stick's green light is not -0.00 s)."""
    return f"{round(seconds, 2) + 0.0:+.2f}"


def _replace(jump: Any, option: str, **changes: Any) -> Any:
    try:
        return dataclasses.replace(jump, **changes)
    except ParameterError as exc:
        raise exc.renamed(option) from None


def _former_target(args: argparse.Namespace) -> None:
    """A note on the standard error that ``--target`` is now ``--target-at``, once the inputs are checked.

    The old spelling still works; said once a run, after the checks (an error
    stays one line), so that scripts move to the name every subcommand shares.
    """
    if typed_name(args, "target_at") == "--target":
        print(
            "note: plan's --target LAT LON is now --target-at (--target is a local X Z in metres in dispersion "
            "and guide); the old name is still taken",
            file=sys.stderr,
        )


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper plan``; returns the exit status."""
    from paratrooper.cli.cluster import cluster_executor

    if args.duration is not None and math.isfinite(args.duration):  # it was dropped without a word
        raise ParameterError("--duration", "a plan runs every jump to the ground: leave --duration out (or 'ground')")
    if args.groups is not None or _scenario_groups(args) is not None:
        inputs, targets = _checked_load(args)
        _former_target(args)
        with cluster_executor(args) as executor:  # a scheduler that cannot be reached is refused before any work
            return _run_load(args, {**inputs, "executor": executor}, targets)
    for name in ("separation", "second_pass"):
        if getattr(args, name) not in (None, False):
            raise ParameterError(f"--{name.replace('_', '-')}", "applies to a load of groups: give --groups")
    inputs, targets = _checked(args)
    _former_target(args)
    with cluster_executor(args) as executor:
        inputs["executor"] = executor
        if args.times is not None:
            return _run_sweep(args, inputs, targets)
        return _run_drop(args, inputs, targets)


def _along_the_track(args: argparse.Namespace) -> str | None:
    """The option or scenario key that gives a wind along and across the track, which only a track places; None if none.

    Without a track, a load's jump run goes into the upper wind, and its
    winds are taken on the map: a component table (``altitude,wind_x,wind_z``),
    typed or the scenario's, was read as north and east, and the whole load
    planned on the wrong jump run without a word.
    """
    from paratrooper.physics.wind import wind_table_layout
    from paratrooper.scenario.file import along_the_track, read_scenario

    typed = [name for name in ("wind_x", "wind_z") if getattr(args, name, None) is not None]
    for name in typed:
        # a calm is on every track, as a scenario's wind_x = 0 is (along_the_track): --wind-x 0 was refused
        if getattr(args, name) != 0.0:
            return f"--{name.replace('_', '-')}"
    if getattr(args, "wind_table", None) is not None:
        return "--wind-table" if wind_table_layout(args.wind_table) == "components" else None
    if args.scenario is None or getattr(args, "weather", None) is not None:
        return None
    scenario = read_scenario(args.scenario)
    if "weather" in scenario:  # its winds come from the file, turned by the track (which it then needs)
        return None
    try:
        key = along_the_track(scenario, Path(args.scenario).parent, typed)  # the typed calm replaces its own
    except ParameterError as exc:  # the scenario's own table file: named as its key, not as the option
        raise exc.renamed(f"{exc.parameter} in {args.scenario}") from None
    return None if key is None else f"{key} in {args.scenario}"


def _dispersion_header(inputs: dict[str, Any], varying: list[str], each: str) -> str:
    """The line that says what a plan's dispersion drew: its samples (`each`: of what), seed and parameters."""
    return f"dispersion: {inputs['samples']} samples{each}, seed {inputs['seed']}, varying {', '.join(varying)}"


def _planning_blamed(exc: ParameterError, args: argparse.Namespace) -> ParameterError:
    """An error of the planning itself named by what the user typed (a drop's, a sweep's or a load's)."""
    typed = typed_parameters(args)
    drawn = re.fullmatch(r"uncertainty '(\w+)'", exc.parameter)
    if drawn is not None:  # the library's name of a distribution, as the user typed it (--vary NAME=DIST)
        for text in getattr(args, "vary", None) or ():
            if text.split("=", 1)[0].strip().replace("-", "_") == drawn.group(1):
                return exc.renamed(f"--vary {text}")
    if exc.parameter in ("deploy_time", "deploy_altitude", "aad_altitude") and typed.get(exc.parameter) is None:
        from paratrooper.scenario.file import read_scenario

        scenario = {} if args.scenario is None else read_scenario(args.scenario)
        if exc.parameter in scenario:  # the scenario's own trigger
            return exc.renamed(f"{exc.parameter} in {args.scenario}")
        # the default trigger (the report's 60-s pull) under a typed exit or ground: the exit's to mend, named where
        # it was given (the scenario's exit was blamed on --altitude, which nobody typed)
        exc = exc.renamed("altitude")
        if typed.get("altitude") is None and "altitude" in scenario:
            return exc.renamed(f"altitude in {args.scenario}")
    if exc.parameter == "altitude" and args.exit_height is not None:
        return exc.renamed("--exit-height")
    if exc.parameter == "target":  # the release point found from the target (past the pole)
        return exc.renamed(typed_name(args, "target_at"))
    return typed_blamed(exc, typed, scenario=args.scenario)


def _run_drop(args: argparse.Namespace, inputs: dict[str, Any], targets: dict[str, Any]) -> int:
    """One drop planned: the plan, its table and its outputs."""
    from paratrooper.cli.options import progress_of, varied
    from paratrooper.planning.dispersion import DispersionInterrupted
    from paratrooper.planning.plan import plan_drop

    out = report_stream(targets)
    varying = varied(inputs["uncertainty"], inputs["members"])
    # the samples, then the reachable area's flights: each a solve, counted on one bar
    total = (inputs["samples"] if varying else 0) + (inputs["reachable_area"] or 0)
    unit = "sample" if not inputs["reachable_area"] else "solve"
    try:
        with progress_of(total, unit, args.quiet or not total, "plan") as progress:
            plan = plan_drop(**inputs, progress=progress)
    except DispersionInterrupted as stop:  # main removes any folder left
        print(f"paratrooper: {stop}", file=sys.stderr)  # the exception's one message
        return EXIT_INTERRUPTED
    except ParameterError as exc:
        raise _planning_blamed(exc, args) from None
    if varying:  # after the plan: a refusal in it is the run's one line
        print(_dispersion_header(inputs, varying, ""), file=out)
    print(plan_text(plan), file=out)
    print_weather_notes(args, out, plan.jump)
    t = plan.target
    title = f"drop plan: target {t.lat:.5f}, {t.lon:.5f}, track {plan.heading:g}°"
    _write_outputs(plan, args, targets, "paratrooper plan", title, weather=args)
    return EXIT_NO_GO if plan.decision == "NO-GO" else EXIT_OK


def _write_outputs(
    plan: Any,
    args: argparse.Namespace,
    targets: dict[str, Any],
    label: str,
    title: str,
    weather: argparse.Namespace | None = None,
) -> None:
    """A plan's JSON, GeoJSON, KML and map to the `targets` checked before the work, each announced.

    `weather` adds the options' weather block to the JSON.
    """
    out = report_stream(targets)
    if args.json is not None:
        write_plan_json(plan, targets["--json"], weather)
        announce(args.json, out)
    features = plan.features() if (args.geojson or args.kml or args.map) else []
    write_geo(features, args, targets, label, out, title=title)


def write_plan_json(plan: Any, path: Any, args: argparse.Namespace | None = None) -> None:
    """The plan's (or a sweep's) :meth:`to_dict` as strict JSON (a missing number is null), atomically.

    With `args`, the weather's block (:func:`~paratrooper.cli.options.json_with_weather`) is in it.
    """
    from paratrooper.io.files import json_text, write_output

    text = json_text(plan.to_dict())
    if args is not None:
        text = json_with_weather(text, args)
    write_output(path, lambda f: f.write(text + "\n"))


def _run_sweep(args: argparse.Namespace, inputs: dict[str, Any], targets: dict[str, Any]) -> int:
    """``plan --weather FILE --times START END``: the plan at every time, a table, the JSON, the figure, the map."""
    from paratrooper.planning.dispersion import DispersionInterrupted
    from paratrooper.planning.plan import plan_sweep
    from paratrooper.weather import use

    used = args.weather_used
    weather, heading = used["weather"], inputs["heading"]
    times = use.sweep_times(
        args.times[0], args.times[1], "1h" if args.every is None else args.every, names=use.SWEEP_OPTIONS
    )
    base = inputs.pop("jump")
    inputs.pop("members")

    def jump_at(time: str) -> tuple[Any, Any]:
        with weather_errors(args):
            profiles = weather.at(time).profiles(source)
            jump = use.weather_jump(base, next(iter(profiles.values())), heading)
            members = use.member_changes(jump, profiles, heading) if weather.members else None
        return jump, members

    probabilities = inputs["drop_zone"] is not None
    out = report_stream(targets)
    header = f"sweep: {counted(len(times), 'time')} from {times[0]} to {times[-1]}" + (
        f", {inputs['samples']} samples each, seed {inputs['seed']}" if probabilities else ""
    )
    inputs.pop("progress", None)
    with weather_errors(args):
        source = weather.open()  # once for every time: a GRIB file's headers are read when it is opened
    # every time's jump made before any is planned: a ground below the lowest level at the sixth time was refused
    # after five were solved
    built: dict[str, tuple[Any, Any]] = {}
    for time in times:
        try:
            built[time] = jump_at(time)
        except ParameterError as exc:
            raise ParameterError(exc.parameter, f"at {time}: {exc.message}") from None

    def planned(i: int, plan: Any) -> None:
        if not args.quiet:
            print(f"sweep: {times[i]} planned ({i + 1} of {len(times)})", file=sys.stderr, flush=True)

    from paratrooper.cli.options import heartbeat, progress_of

    # one reporter for the whole sweep: its samples, every time's, or a heartbeat where no sample is drawn (the
    # sweep said nothing until its first time was planned, a minute in)
    total = len(times) * inputs["samples"] if probabilities else 0
    done = [0] * len(times)
    reporter = progress_of(total, "sample", args.quiet, "sweep") if total else heartbeat("sweep", args.quiet)
    try:
        with reporter as bar:

            def tally(i: int, count: int) -> None:
                done[i] = count
                if bar is not None:
                    bar(sum(done))

            sweep = plan_sweep(
                times,
                built.__getitem__,
                inputs.pop("target"),
                inputs.pop("heading"),
                planned=planned,
                progress=tally if total else None,
                **inputs,
            )
    except DispersionInterrupted as stop:  # main removes any folder left
        print(f"paratrooper: {stop}", file=sys.stderr)  # the exception's one message
        return EXIT_INTERRUPTED
    except ParameterError as exc:
        raise _planning_blamed(exc, args) from None
    finally:
        source.close()
    # after the sweep, as a single plan's header: a time's refusal is the run's one line
    print(header, file=out)
    print_weather_notes(args, out)
    print(sweep_text(sweep), file=out)
    if args.json is not None:
        write_plan_json(sweep, targets["--json"], args)
        announce(args.json, out)
    if args.sweep_figure is not None:
        from paratrooper.plotting.sweep import sweep_figure

        figure = sweep_figure(sweep)
        fmt = figure_format("--sweep-figure", args.sweep_figure)
        write_figure(figure, targets["--sweep-figure"], fmt)
        announce(args.sweep_figure, out)
    features = [*sweep.plans[0].features(), *sweep.features()] if (args.geojson or args.kml or args.map) else []
    t = sweep.plans[0].target
    title = f"drop plan from {times[0]} to {times[-1]}: target {t.lat:.5f}, {t.lon:.5f}"
    write_geo(features, args, targets, "paratrooper plan sweep", out, title=title)
    decisions = {plan.decision for plan in sweep.plans}
    return EXIT_NO_GO if decisions == {"NO-GO"} else EXIT_OK  # a window at any time is one to take


def sweep_text(sweep: Any) -> str:
    """The sweep as a table: one line per time, the release point, the green light, the worst probability."""
    header = f"{'time':<20}  {'CARP lat':>10}  {'CARP lon':>11}  {'dist [m]':>8}  {'brg':>5}  {'green light [s]':>15}  {'P worst':>7}  decision"
    lines = [header]
    for row in sweep.rows():
        c, g, p = row["carp"], row["green_light"], row["probability"]
        lines.append(
            f"{row['time']:<20}  {c['lat']:>10.6f}  {c['lon']:>11.6f}  {c['distance']:>8.1f}  {c['bearing']:>5.1f}  "
            f"{_signed(g['start']):>7} {_signed(g['end']):>7}  {'-' if p is None else f'{p:.3f}':>7}  {row['decision']}"
        )
        spread = row["forecast_spread"]
        if spread is not None and spread["share"] is not None:
            lines[-1] += f"  (forecast {100 * spread['share']:.0f} % of the spread)"
    return "\n".join(lines)


def plan_text(plan: Any) -> str:
    """The plan as text: release point, its parts, the stick, the probabilities, go/no-go."""
    from paratrooper.planning.plan import exit_fall

    d = plan.to_dict()
    c = d["carp"]
    lines = [
        f"target {plan.target.lat:.6f}, {plan.target.lon:.6f} (ground {plan.jump.ground_elevation:g} m), "
        f"true track {shown_heading(plan.heading, 6):g}°, exit {d['exit_height']:.0f} m above the ground",
        f"aircraft: ground speed {plan.ground_speed:.2f} m/s"
        + ("" if plan.airspeed is None else f" from true airspeed {plan.airspeed:g} m/s")
        + f"; the jumper leaves at {d['aircraft']['air_exit_speed']:.2f} m/s through the air"
        + exit_fall(d["aircraft"]["exit_descent_rate"], " horizontally"),
        f"CARP {c['lat']:.6f}, {c['lon']:.6f}: {c['distance']:.1f} m from the target, bearing {c['bearing']:.1f}° true",
    ]
    for key, label in (
        ("forward_throw", "forward throw"),
        ("drift", "wind drift"),
        ("landing_offset", "exit to landing"),
    ):
        v = d[key]
        bearing = "" if v["bearing"] is None else f" toward {shown_heading(v['bearing']):.1f}°"
        lines.append(f"  {label}: {v['distance']:.1f} m{bearing} (x {v['x']:.1f} m, z {v['z']:.1f} m)")
    k = d["kav"]
    if k["applies"]:
        ratio = "" if k["ratio_to_drift"] is None else f"; {k['ratio_to_drift']:.2f} times the wind drift above"
        lines.append(
            f"  D = K·A·V (static-line rule, FM 3-21.220, K = {k['K']:g}): {k['distance']:.0f} m "
            f"(A = {k['A_hundreds_of_feet']:.1f} hundred ft, V = {k['V_knots']:.1f} kn mean wind{ratio})"
        )
    else:
        lines.append(
            f"  D = K·A·V not shown: a static-line rule for a round canopy opening at once; this jump is "
            f"{d['harp']['method']}"
        )
    h = d["harp"]
    if h["applies"]:
        ratio = "" if h["ratio_to_drift"] is None else f"; {h['ratio_to_drift']:.2f} times the wind drift above"
        parts = ", ".join(
            f"{name} K {t['K']:.1f} × A {t['A_thousands_of_feet']:.1f} thousand ft × V {t['V_knots']:.1f} kn"
            for name, t in h["layers"].items()
        )
        lines.append(f"  {h['method']} K-factor drift (jumpmasters' HARP rule): {h['distance']:.0f} m ({parts}{ratio})")
    lines.append(f"  time from exit to landing {d['descent_time']:.1f} s; ground wind {d['ground_wind']:.2f} m/s")
    from paratrooper.physics.presets import descent_text

    lines.append(f"  {descent_text(d['canopy_descent'])}")
    g = d["green_light"]
    n = len(plan.jumpers)
    lines.append(
        f"stick: {counted(n, 'jumper')} at {plan.exit_interval:g}-s intervals; green light "
        f"{_signed(g['start'])} s to {_signed(g['end'])} s about the CARP; {plan.stick_length:.1f} m long on the ground"
    )
    for j in d["jumpers"]:
        p = ""
        if j["probability"] is not None:
            low, high = j["probability_interval"]
            p = f"  P(in DZ) {j['probability']:.3f} [{low:.3f}, {high:.3f}]"
        lines.append(
            f"  {j['index'] + 1:>3}: exit t {j['exit']['t']:6.2f} s at {j['exit']['lat']:.6f}, {j['exit']['lon']:.6f}"
            f" -> lands {j['landing']['lat']:.6f}, {j['landing']['lon']:.6f}{p}"
        )
    lines += [f"warning: {w}" for w in plan.warnings]
    if "dispersion" in d:
        s = d["dispersion"]
        lines.append(
            f"probabilities from {s['counts']['ok']} landed samples of {s['samples']} (seed {s['seed']}), "
            f"{s['interval']} intervals"
        )
        if s["counts"]["no canopy"]:
            lines.append(
                f"warning: {counted(s['counts']['no canopy'], 'sample')} reached the ground before the canopy"
                " opened, counted outside the drop zone"
            )
        if s.get("forecast_spread") is not None:
            from paratrooper.cli.options import forecast_line

            lines.append(str(forecast_line(s["forecast_spread"])))
    if plan.min_probability is not None:
        w = d["release_window"]
        if w is None:
            lines.append(f"release window: none keeps every jumper at P >= {plan.min_probability:g}")
        else:
            lines.append(
                f"release window (P >= {plan.min_probability:g} for every jumper): green light may start "
                f"{w['start']:+.2f} s to {w['end']:+.2f} s about the CARP"
            )
    if plan.release_region is not None:
        area = plan.reachable_area
        across = max(math.hypot(a - b, c - e) for a, c in area.points() for b, e in area.points())
        lines.append(
            f"release region (steerable canopy): exits inside a {len(plan.release_region)}-point polygon "
            f"{across:.0f} m across reach the target (its reachable area flown from the nominal deploy)"
        )
    checks = d["go_no_go"]["checks"]
    detail = "; ".join(
        f"{c['name']} {c['value']:.4g}{(' ' + c['unit']) if c['unit'] else ''} "
        f"{'<=' if c['name'] != 'lowest probability' else '>='} {c['limit']:g}" + ("" if c["ok"] else " (fails)")
        for c in checks
    )
    lines.append(f"{d['go_no_go']['decision']}" + (f": {detail}" if detail else ""))
    return "\n".join(lines)


#: The options of the load's own canopy, which a group with a canopy of its own replaces.
LOAD_CANOPY_OPTIONS = ("canopy", "drag_open", "canopy_diameter", "canopy_cd", "fill_time", "added_mass")
#: The keys by which a group gives a canopy of its own.
OWN_CANOPY_KEYS = ("glide_canopy", "drag_open", "canopy_diameter")


#: The base jump's free fall [m²] and pull [s] in a load, whose groups each fall on their own drag area and open
#: at their own height: flown by none.
BASE_STAND_INS = {"freefall_drag_area": 0.5, "deploy_time": 1.0}


def _own_canopies(load: Any) -> bool:
    """Whether every group of `load` flies a canopy of its own (:data:`OWN_CANOPY_KEYS`), none the load's."""
    return all(any(dict(group.canopy).get(k) is not None for k in OWN_CANOPY_KEYS) for group in load.groups)


def _check_canopy_options(args: argparse.Namespace, load: Any) -> None:
    """Refuse the load's canopy options when every group flies a canopy of its own: they change nothing."""
    if not _own_canopies(load):
        return
    for name in LOAD_CANOPY_OPTIONS:
        if getattr(args, name, None) is not None:  # the plan was the same, to the metre, without a word
            raise ParameterError(
                flag(name),
                "is the load's canopy, and every group flies its own: it changes nothing in this jump",
            )


def _checked_load(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any]]:
    """The inputs of :func:`~paratrooper.planning.load.plan_load` and the output targets; refuses before any work."""
    from paratrooper.planning.load import check_load_aad, check_load_uncertainty, in_group, read_load

    for name in ("reachable_area", "min_probability", "max_drift", "max_ground_wind"):
        if getattr(args, name) is not None:
            raise ParameterError(f"--{name.replace('_', '-')}", "does not apply to a load of groups (--groups)")
    if args.jumpers != 1:
        groups_given = "--groups" if args.groups is not None else f"the [[groups]] of {args.scenario}"
        raise ParameterError("--jumpers", f"a load's groups give their own jumpers: drop --jumpers with {groups_given}")
    from paratrooper.planning.load import GROUP_SET

    for name, what in GROUP_SET.items():
        if getattr(args, name, None) is not None:  # the groups' own replaced it without a word
            raise ParameterError(
                option_name(name), f"each group of a load has its own {what}: give it in the groups' file"
            )
    if args.groups is not None:
        beside = _scenario_groups(args)
        # the file's groups replaced the scenario's, and its separation with them, without a word
        if beside is not None:
            keys = ", ".join("[[groups]]" if k == "groups" else k for k in beside)
            raise ParameterError(
                "--groups",
                f"the scenario {args.scenario} has a load of its own ({keys}): give the groups in one of the two",
            )
        load = read_load(args.groups)
    else:
        from paratrooper.planning.load import load_from_table

        table = _scenario_groups(args)
        assert table is not None
        try:
            load = load_from_table(table, str(args.scenario))
        except ParameterError as exc:  # the scenario's own [[groups]]: --groups was not typed
            message = exc.message.removeprefix(f"{args.scenario}: ")
            raise ParameterError(f"groups in {args.scenario}", message) from None
    _check_canopy_options(args, load)
    from paratrooper.planning.load import LOAD_KEYS

    typed = {key: getattr(args, key) for key in LOAD_KEYS if getattr(args, key) is not None}
    try:  # the load checks its own fields
        load = dataclasses.replace(load, **typed)
    except ParameterError as exc:
        raise ParameterError(option_name(exc.parameter), exc.message) from None
    given = track_heading(args) is not None  # a scenario's heading is the aircraft's track, as --heading is
    if not given:
        # the jump run goes into the upper wind: the winds must then be on the map (the frame of track 0°)
        along = _along_the_track(args)
        if along is not None:
            raise ParameterError(
                along,
                "is along/across --heading: give --heading (the jump run's true track), or winds on the map "
                "(a speed,direction --wind-table)",
            )
        args = argparse.Namespace(**{**vars(args), "heading": 0.0})
    from paratrooper.cli.options import check_weather_given

    check_weather_given(args)  # --members without a weather file: "give one --member", then refused for it
    # each with its own advice: --members all was told to "give one --time"
    for name, instead in (("times", "give one --time"), ("members", "give one --member, or leave it out")):
        if getattr(args, name, None) is not None:
            raise ParameterError(f"--{name}", f"does not apply to a load of groups (--groups) yet: {instead}")
    from paratrooper.cli.options import uncertainty_of
    from paratrooper.scenario.file import read_scenario

    # what the groups set for themselves cannot vary: said before the nominal jump of the spread is made
    scenario = {} if args.scenario is None else read_scenario(args.scenario)
    spread, where = uncertainty_of(args, scenario, needed=False)
    for key, distribution in sorted(spread.items()):  # one at a time, so that the refusal names where it was given
        try:
            check_load_uncertainty(load, {key: distribution})
        except ParameterError as exc:
            raise exc.renamed(where[key]) from None
    # every group falls on a drag area of its own and opens at its own height, so the base's free fall and pull
    # are flown by none: stand-ins replace them, and each group's jump is checked by the jump's rules. The
    # report's lumped drag refused an atmosphere every group's jump takes (a simulate of it does), and a scenario's
    # pull left out of range by a typed ground refused the load, with advice (--deploy-altitude) refused in turn
    if args.scenario is not None:
        from paratrooper.scenario.file import check_overridden
        from paratrooper.scenario.schema import cleared_by

        # what the stand-ins replace is still the file's to get right ("abc" was flown by none, and taken)
        check_overridden(args.scenario, dict.fromkeys([*BASE_STAND_INS, *cleared_by(BASE_STAND_INS)]))
    inputs, targets = _checked(argparse.Namespace(**{**vars(args), **BASE_STAND_INS}), stick=False)
    for key in ("jumpers", "exit_interval", "min_probability", "max_ground_wind", "max_drift", "reachable_area"):
        inputs.pop(key, None)
    inputs.pop("members", None)
    top = inputs["jump"].exit.altitude - inputs["jump"].ground_elevation
    source = str(args.groups if args.groups is not None else args.scenario)
    check_load_aad(load, inputs["jump"])
    for i, g in enumerate(load.groups):  # every group's exit and opening, before any solve
        with in_group(source, i, g.name):
            g.jump(inputs["jump"], top)
    check_load_uncertainty(load, inputs["uncertainty"])
    return {
        **inputs,
        "load": load,
        "jump_run": inputs["heading"] if given else None,
        "second_pass": bool(getattr(args, "second_pass", False)),
    }, targets


def _scenario_groups(args: argparse.Namespace) -> dict[str, Any] | None:
    """A scenario's ``separation`` and ``[[groups]]``, if it has groups."""
    if args.scenario is None:
        return None
    from paratrooper.scenario.file import read_scenario

    raw = read_scenario(args.scenario)
    if "groups" not in raw:
        return None
    from paratrooper.planning.load import LOAD_KEYS

    return {k: raw[k] for k in ("groups", *LOAD_KEYS) if k in raw}


def _run_load(args: argparse.Namespace, inputs: dict[str, Any], targets: dict[str, Any]) -> int:
    from paratrooper.cli.options import progress_of, varied
    from paratrooper.planning.dispersion import DispersionInterrupted
    from paratrooper.planning.load import load_text, plan_load

    total = inputs["samples"] * len(inputs["load"].groups)
    out = report_stream(targets)
    varying = varied(inputs["uncertainty"], inputs.get("members"))
    try:
        with progress_of(total, "sample", args.quiet or not varying, "plan") as progress:
            plan = plan_load(**inputs, progress=progress)
    except DispersionInterrupted as stop:
        print(f"paratrooper: {stop}", file=sys.stderr)  # the exception's one message
        return EXIT_INTERRUPTED
    except ParameterError as exc:
        raise _planning_blamed(exc, args) from None
    if varying:  # after the plan: a refusal in it is the run's one line
        print(_dispersion_header(inputs, varying, " a group"), file=out)
    print(load_text(plan), file=out)
    t = plan.target
    title = f"load plan: target {t.lat:.5f}, {t.lon:.5f}, jump run {plan.heading:.0f}°"
    _write_outputs(plan, args, targets, "paratrooper plan --groups", title)
    return EXIT_OK
