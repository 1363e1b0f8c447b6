"""``paratrooper dispersion``: the Monte Carlo landing footprint on the command line.

Thin over :mod:`paratrooper.planning.dispersion`: parse, draw and run the samples with
a progress bar, print the footprint, write the CSV, JSON and figure.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import sys
from pathlib import Path
from typing import Any

from paratrooper.angles import side_of_track
from paratrooper.cli.geo import add_target_at
from paratrooper.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_SOLVE,
    add_jump_options,
    announce,
    check_centres,
    check_output_paths,
    check_output_step,
    check_seed,
    check_table_uncertainty,
    error_line,
    exit_advice,
    forecast_line,
    input_paths,
    json_with_weather,
    jump_from_args,
    number_option,
    print_weather_notes,
    progress_bar,
    seed_or_fresh,
    ticking,
    track_heading,
    uncertain_base,
    uncertainty_of,
    varied,
    varied_names,
    whole_option,
)
from paratrooper.errors import ParameterError
from paratrooper.plotting.files import figure_format, write_figure


def add_parser(sub: Any) -> None:
    """The ``dispersion`` subcommand: every ``simulate`` jump option, plus the sampling and outputs."""
    parser = sub.add_parser(
        "dispersion",
        help="landing footprint: Monte Carlo over uncertain wind, timing, drag and mass",
        description="Run many jumps with parameters drawn from distributions, and report where they land. "
        "The base jump is the report's (or --scenario's) with the options below; it runs to the ground "
        "unless --duration is given, at fast fidelity unless --fidelity (or the scenario) sets one.",
    )
    add_jump_options(parser)
    parser.set_defaults(to_the_ground=True)  # unless --duration is given (jump_from_args)
    mc = parser.add_argument_group("sampling")
    mc.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="PARAM=DIST:A:B",
        help="a distribution for a parameter (its simulate option name without dashes): normal:MEAN:STD "
        "(optionally :LOW:HIGH, truncated), uniform:LOW:HIGH or choice:V1:V2:...; repeat for more "
        "(also wind-speed and wind-direction, with --heading)",
    )
    mc.add_argument("--samples", type=whole_option, default=100, metavar="N", help="number of samples (default 100)")
    mc.add_argument(
        "--seed",
        type=whole_option,
        metavar="K",
        help="seed of the random generator, >= 0 (default: a fresh one, printed)",
    )
    mc.add_argument("--workers", type=whole_option, metavar="W", help="parallel workers (default: one per core)")
    mc.add_argument(
        "--target", type=number_option, nargs=2, metavar=("X", "Z"), help="a target point on the ground [m]"
    )
    add_target_at(mc, "--exit")
    mc.add_argument(
        "--quiet", action="store_true", help="no progress (a bar at a terminal, a line every few seconds elsewhere)"
    )
    from paratrooper.cli.cluster import add_cluster_options

    add_cluster_options(parser, "the samples")
    out = parser.add_argument_group("outputs")
    out.add_argument(
        "--csv",
        type=Path,
        metavar="FILE",
        help="one row per sample, written in place as the samples finish ('-': standard output)",
    )
    out.add_argument(
        "--json",
        type=Path,
        metavar="FILE",
        help="the footprint statistics, with 'complete': false if the run was stopped ('-': standard output)",
    )
    out.add_argument("--figure", type=Path, metavar="FILE", help="the footprint figure (png, svg or pdf)")
    from paratrooper.cli.plan import add_geo_options

    add_geo_options(parser)


def _fidelity_given(args: argparse.Namespace, scenario: dict[str, Any]) -> str | None:
    """The fidelity the options or the scenario file set, if any."""
    if args.fidelity is not None:
        return args.fidelity
    numerics = scenario.get("numerics")
    return numerics.get("fidelity") if isinstance(numerics, dict) else None


def _checked(args: argparse.Namespace):
    import numpy as np

    from paratrooper.planning.dispersion import samples
    from paratrooper.planning.uncertainty import POLAR_WIND, check_polar
    from paratrooper.scenario.file import read_scenario
    from paratrooper.validation import check_limited, check_whole

    check_whole("samples", args.samples)
    if args.workers is not None:
        check_whole("workers", args.workers)
    from paratrooper.cli.cluster import check_cluster

    check_cluster(args)
    check_seed(args.seed)
    if args.target is not None:
        for value in args.target:
            check_limited("target", value)
    if args.exit is None and args.target_at is not None:  # before the jump: its weather was read at --target-at
        raise ParameterError("--target-at", f"needs the exit on the map: {exit_advice(args)}")
    scenario = read_scenario(args.scenario) if args.scenario is not None else {}
    # a --vary, the scenario's table, or what the scenario's uncertainty rule refuses below, naming the file
    from paratrooper.cli.plan import check_map_exit

    check_map_exit(args)
    polar = bool(varied_names(args) & set(POLAR_WIND))
    weather = getattr(args, "weather", None) is not None or "weather" in scenario
    if polar and args.exit is None and args.wind_table is None and not weather:
        # the heading (typed, or the scenario's: the aircraft's track) turns the polar wind into components;
        # the jump itself is off the map (under a weather file, whose wind needs the track, the polar wind is
        # refused below, by the rule of every varied wind there)
        base = jump_from_args(argparse.Namespace(**{**vars(args), "heading": None, "target_on_map": True}))
    else:
        base = jump_from_args(args)
    if _fidelity_given(args, scenario) is None:
        base = dataclasses.replace(base, numerics=base.numerics.at("fast"))
    check_output_step(args, base)
    from paratrooper.cli.options import weather_members

    members = weather_members(args, base)
    uncertainty, where = uncertainty_of(args, scenario, needed=members is None)
    from paratrooper.cli.options import check_weather_uncertainty

    check_weather_uncertainty(args, uncertainty, where)
    heading = track_heading(args)
    check_polar(uncertainty, heading, where)
    # The nominal jump (every parameter at its centre) must be valid: an error
    # there is the user's, not a sample's, and is reported before any work.
    check_table_uncertainty(args, base, uncertainty, where)
    base = uncertain_base(args, base, uncertainty, where)
    check_centres(base, uncertainty, where, heading)
    # Samples that make an invalid jump are recorded as such; if every one
    # does, the inputs are wrong, and that is said before any work.
    first = None
    seed = seed_or_fresh(args.seed)
    drawn = dict(uncertainty)
    if members:
        from paratrooper.planning.uncertainty import MEMBER, Choice

        drawn[MEMBER] = Choice(tuple(float(k) for k in members))
    for sample in samples(base, drawn, args.samples, np.random.default_rng(seed), heading, members):
        if sample.jump is not None:
            break
        first = first or sample
    else:
        if first is not None:
            # named where the distribution was given (a --vary, the scenario's [uncertainty]), not as an option
            name = (first.parameter or "vary").removeprefix("--").replace("-", "_")
            raise ParameterError(
                where.get(name, first.parameter or "vary"), f"every sample is invalid, e.g. sample 0: {first.error}"
            )
    if args.figure is not None:
        figure_format("--figure", args.figure)
    from paratrooper.cli.plan import exit_frame

    args.frame = exit_frame(args)
    from paratrooper.cli.geo import check_one_target, check_target_at, local_target

    check_one_target(args)
    if args.frame is not None:
        check_target_at(args, args.frame.origin, "the exit")
    args.target_xz = local_target(args, args.frame)
    outputs = {
        "--csv": args.csv,
        "--json": args.json,
        "--figure": args.figure,
        "--geojson": args.geojson,
        "--kml": args.kml,
    }
    targets = check_output_paths(outputs, input_paths(args), stdout=("--csv", "--json"))
    args.members_changes = members
    return base, uncertainty, heading, seed, targets


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper dispersion``; returns the exit status."""
    from paratrooper.cli.cluster import cluster_executor

    base, uncertainty, heading, seed, targets = _checked(args)
    with cluster_executor(args) as executor:  # a scheduler that cannot be reached is refused before any work
        return _run(args, base, uncertainty, heading, seed, targets, executor)


def _run(
    args: argparse.Namespace,
    base: Any,
    uncertainty: dict[str, Any],
    heading: float | None,
    seed: int,
    targets: dict[str, Any],
    executor: Any,
) -> int:
    from paratrooper.io.files import StreamedCSV
    from paratrooper.planning.dispersion import DispersionIncomplete, DispersionInterrupted, run_dispersion
    from paratrooper.planning.uncertainty import polar_heading

    # the summary goes to the standard error if an output is the standard output
    stream = sys.stderr if any(t.path is None for t in targets.values()) else sys.stdout
    csv = StreamedCSV(targets["--csv"]) if "--csv" in targets else None  # locked now: before any work
    members = args.members_changes
    varying = varied(uncertainty, members)
    begun: dict[str, Any] = {}

    def progress(done: int) -> None:
        if not begun:
            # announced once the run has begun, its CSV's header written: a refused header (/dev/full) is the
            # one line of the run
            print(
                f"dispersion of {base.name!r} ({base.numerics.fidelity} fidelity): {args.samples} samples, seed "
                f"{seed}, varying {', '.join(varying)}",
                file=stream,
            )
            print_weather_notes(args, stream, base)
            begun["bar"] = progress_bar(args.samples, "sample", args.quiet, "dispersion")
            begun["tick"] = None if begun["bar"] is None else ticks.enter_context(ticking(begun["bar"]))
        if begun["tick"] is not None:
            begun["tick"](done)

    try:
        with contextlib.ExitStack() as ticks:
            result = run_dispersion(
                base,
                uncertainty,
                args.samples,
                seed,
                heading=polar_heading(uncertainty, heading),
                executor=executor,
                workers=args.workers,
                csv_path=csv,
                progress=progress,
                fidelity=None,  # the base jump's, set in _checked
                members=members,
            )
    except DispersionInterrupted as stop:
        from paratrooper.gekko.interrupts import ignore_stop_signals

        ignore_stop_signals()  # a second signal must not interrupt the clean-up (main removes any folder left)
        kept = _keep_partial(stop.result, args, targets, begun.get("bar"))
        print(f"paratrooper: interrupted after {stop.finished} of {stop.total} samples{kept}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except DispersionIncomplete as lost:
        kept = _keep_partial(lost.result, args, targets, begun.get("bar"))
        print(error_line(None, f"{lost}{kept}"), file=sys.stderr)
        return EXIT_SOLVE
    except BaseException:  # a failure before any row: no empty file is left
        if csv is not None:
            csv.discard_if_empty()
        raise
    finally:
        if csv is not None:
            csv.close()
    if begun.get("bar") is not None:
        begun["bar"].close()
    target = args.target_xz
    stats = result.statistics(target)
    print(footprint_table(stats, csv=args.csv is not None), file=stream)
    from paratrooper.planning.dispersion import forecast_share

    share = forecast_share(result)
    if share is not None:
        print(forecast_line(share), file=stream)
    announce(args.csv, stream)
    if args.json is not None:
        from paratrooper.cli.plan import with_geographic, write_text
        from paratrooper.planning.footprint import to_json

        if args.frame is None:
            write_text(targets["--json"], json_with_weather(to_json(result, None, target), args, share))
        else:
            land = stats.get("landing")
            mean = None if land is None else (land["mean"]["x"], land["mean"]["z"])
            text = with_geographic(to_json(result, None, target), args.frame, {"mean": mean, "target": target})
            write_text(targets["--json"], json_with_weather(text, args, share))
        announce(args.json, stream)
    if args.figure is not None:
        from paratrooper.plotting import footprint_figure

        figure = footprint_figure(result, target)
        write_figure(figure, targets["--figure"], figure_format("--figure", args.figure))
        announce(args.figure, stream)
    if args.frame is not None:
        from paratrooper.cli.plan import write_geo
        from paratrooper.planning.plan import dispersion_features

        write_geo(dispersion_features(result, args.frame, target), args, targets, f"dispersion of {base.name}", stream)
    if not stats["counts"]["ok"]:  # the run did its work, and no jump of it landed
        print(error_line(None, f"no sample of {stats['samples']} landed: no footprint"), file=sys.stderr)
        return EXIT_SOLVE
    return 0


def _keep_partial(result: Any, args: argparse.Namespace, targets: dict[str, Any], bar: Any) -> str:
    """A stopped run's JSON of the samples taken (``complete``: false); what the message says of its files."""
    if bar is not None:
        bar.close()
    kept = f"; they are in {args.csv}" if args.csv is not None and str(args.csv) != "-" else ""
    if args.json is not None and result is not None:
        from paratrooper.planning.footprint import to_json

        to_json(result, targets["--json"], args.target_xz)
        if str(args.json) != "-":
            kept += f" ({args.json} says 'complete': false)"
    return kept


def footprint_table(stats: dict[str, Any], csv: bool = True) -> str:
    """The statistics as text; `csv`: a CSV of the samples is written (the warnings point to it, else to ``--csv``)."""
    c = stats["counts"]
    # the CSV the warnings point to: "their impacts are in the CSV" when no CSV was written sent the user to none
    where = "in the CSV" if csv else "in the samples' CSV, --csv FILE"
    lines = [
        f"samples {stats['samples']}: {c['ok']} landed, {c['invalid']} invalid inputs, "
        f"{c['failed']} failed solves, {c['not landed']} not landed"
    ]
    if c["no canopy"]:
        lines.append(
            f"warning: {c['no canopy']} reached the ground before the canopy opened (not in the footprint; "
            f"their impacts are {where})"
        )
    if c["hard landing"]:
        lines.append(
            f"warning: {c['hard landing']} hit the ground under a canopy opened too low to slow them (not in the "
            f"footprint; status 'hard landing' {where})"
        )
    land = stats.get("landing")
    if land is None:
        lines.append("no sample landed: no footprint")
        return "\n".join(lines)
    lines.append(f"mean landing point: x = {land['mean']['x']:.2f} m, z = {land['mean']['z']:.2f} m")
    if c["ok"] == 1:  # a sample covariance divides by n - 1: one landing has none, written as 0
        lines.append(
            "warning: one landed sample: a spread needs two or more, so the ellipses, CEPs and standard "
            "deviations below are 0 by default, not estimates"
        )
    for e in land["ellipses"]:
        lines.append(
            f"{e['sigma']:.0f}-sigma ellipse: semi-axes {e['semi_major']:.1f} m x {e['semi_minor']:.1f} m, "
            # the one wording of a direction from the track (-51.3 was "-51.3 deg right of track")
            f"major axis {side_of_track(e['angle'])}"
        )
    lines.append(f"CEP50 {land['cep50']:.1f} m, CEP95 {land['cep95']:.1f} m (about the mean point)")
    for key, label, unit in (
        ("landing_time", "landing time", "s"),
        ("landing_speed", "landing speed", "m/s"),
        ("opening_peak_g", "opening peak", "g"),
    ):
        s = stats.get(key)
        if s is not None:
            lines.append(
                f"{label}: mean {s['mean']:.3f} {unit}, std {s['std']:.3f}, 5-95 % {s['p05']:.3f} to {s['p95']:.3f}"
            )
    if "target" in stats:
        t = stats["target"]
        lines.append(
            f"target ({t['x']:g}, {t['z']:g}): mean point {t['mean_point_distance']:.1f} m away, "
            f"CEP50 {t['cep50']:.1f} m, CEP95 {t['cep95']:.1f} m about it"
        )
    return "\n".join(lines)
