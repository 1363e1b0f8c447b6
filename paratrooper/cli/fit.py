"""``paratrooper fit LOG``: drag area and wind from a logged free fall, and how well they predict it.

Thin over :mod:`paratrooper.run.fit`: read the log, find the free fall,
fit it with GEKKO (IMODE 5), print the estimates, and write the JSON, the
scenario and the figures, all made before any is written. Exit status 1 if
the log holds no jump, a free fall too short to fit, or a fit that fails.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from paratrooper.cli import _logs
from paratrooper.cli.options import EXIT_OK, EXIT_SOLVE, _number, _whole, check_output_paths
from paratrooper.errors import ParameterError


def add_parser(sub: Any) -> None:
    """The ``fit`` subcommand."""
    parser = _logs.add_log_parser(
        sub,
        "fit",
        help="fit drag area and wind to the free fall of a logged jump (GEKKO estimation)",
        description="Find the free fall of a GPS log and fit the jumper's drag area per unit mass C_D*S/m and the "
        "wind with GEKKO (IMODE 5), the state at exit estimated with them; also a wind per altitude band and a "
        "drag that changes with time. Exit status 1 if there is no free fall long enough to fit, or the fit fails.",
    )
    fit = parser.add_argument_group("fit")
    fit.add_argument("--mass", type=_number, metavar="KG", help="mass of jumper and equipment [kg]: also report C_D*S")
    fit.add_argument(
        "--holdout",
        type=_number,
        default=0.0,
        metavar="S",
        help="leave the last S seconds of the free fall out of the fit and predict them [s] (default 0)",
    )
    fit.add_argument(
        "--band-height",
        type=_number,
        default=500.0,
        metavar="M",
        help="height of the altitude bands of the banded wind [m] (default 500)",
    )
    fit.add_argument("--no-bands", action="store_true", help="fit no banded wind")
    fit.add_argument("--no-varying", action="store_true", help="fit no drag that changes with time")
    fit.add_argument(
        "--canopy-flight",
        action="store_true",
        help="also fit airspeed, sink rate and wind to the canopy flight and compare its wind with the free fall's",
    )
    fit.add_argument(
        "--gravity", type=_number, default=9.81, metavar="M_S2", help="gravitational acceleration [m/s²] (default 9.81)"
    )
    fit.add_argument(
        "--max-time",
        type=_number,
        default=300.0,
        metavar="S",
        help="longest time one GEKKO solve may take [s] (default 300)",
    )
    fit.add_argument(
        "--max-iter",
        type=_whole,
        default=500,
        metavar="N",
        help="most solver iterations of one GEKKO solve (default 500)",
    )
    fit.add_argument(
        "--workers",
        type=_whole,
        default=3,
        metavar="N",
        help="threads running the fits' solves side by side, each its own solver process (default 3; 1: in series)",
    )
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="write the fit as JSON")
    out.add_argument(
        "--scenario-out", type=Path, metavar="FILE.toml", help="write a scenario that 'paratrooper simulate' runs"
    )
    _logs.add_figure_options(out, "the fit's figures")


def _estimate(e, unit: str, digits: int) -> str:
    if e.stderr is None:
        return f"{e.value:.{digits}f} {unit}"
    return f"{e.value:.{digits}f} ± {e.stderr:.{digits}f} {unit}"


def fit_table(fit) -> list[str]:
    """The fit as text; its first line says whether the model describes the free fall."""
    k = fit.drag_area_per_mass
    if fit.adequate:
        lines = [f"the model describes this free fall: the drag and wind below are estimates ({fit.points} fixes)"]
        needed = ""
    else:
        lines = [
            "NOT ADEQUATE: the model does not describe this free fall; its drag and wind are what the model "
            "needed, not estimates: " + "; ".join(fit.reasons)
        ]
        needed = " (what the model needed)"
        # a standard error would present them as estimates
        k = type(k)(k.value)
    lines.append(f"fitted free fall {fit.segment[0]:.1f} to {fit.segment[1]:.1f} s ({fit.points} fixes)")
    lines.append(f"drag area per unit mass C_D·S/m = {_estimate(k, 'm²/kg', 6)}{needed}")
    if fit.drag_area is not None:
        area = fit.drag_area if fit.adequate else type(fit.drag_area)(fit.drag_area.value)
        lines.append(f"drag area C_D·S = {_estimate(area, 'm²', 4)} for {fit.mass:g} kg{needed}")
    wn, we = fit.wind_north, fit.wind_east
    if not fit.adequate:
        wn, we = type(wn)(wn.value), type(we)(we.value)
    speed = math.hypot(wn.value, we.value)
    origin = math.degrees(math.atan2(-we.value, -wn.value)) % 360.0
    lines.append(
        f"wind toward north {_estimate(wn, 'm/s', 2)}, toward east {_estimate(we, 'm/s', 2)} "
        f"({speed:.2f} m/s from {origin:.0f}°){needed}"
    )
    r = fit.rms
    lines.append(
        f"residual RMS: altitude {r['altitude']:.2f} m, vertical speed {r['vertical_speed']:.3f} m/s, "
        f"north/east {r['north']:.2f}/{r['east']:.2f} m, velocity north/east {r['vel_north']:.3f}/{r['vel_east']:.3f} m/s"
    )
    lines.append(f"standard errors: {fit.stderr_method} ({fit.correlation_lags} lags)")
    if fit.banded is not None:
        b = fit.banded
        lines.append(
            f"banded wind ({b.band_height:g}-m bands, C_D·S/m = {_estimate(b.drag_area_per_mass, 'm²/kg', 6)}, "
            f"altitude RMS {b.rms['altitude']:.2f} m, vertical speed RMS {b.rms['vertical_speed']:.3f} m/s)"
            + (":" if b.adequate else f", a diagnostic, not a wind profile: {'; '.join(b.reasons)}:")
        )
        for h, n, e in zip(b.altitude, b.north, b.east, strict=True):
            lines.append(f"  {h:7.0f} m: toward north {_estimate(n, 'm/s', 2)}, toward east {_estimate(e, 'm/s', 2)}")
    if fit.varying is not None:
        v = fit.varying
        lines.append(
            f"drag changing with time: C_D·S/m from {v.drag_area_per_mass.min():.6f} to "
            f"{v.drag_area_per_mass.max():.6f} m²/kg; residual RMS altitude {v.rms['altitude']:.2f} m, "
            f"vertical speed {v.rms['vertical_speed']:.3f} m/s"
        )
    if fit.holdout is not None:
        h = fit.holdout
        lines.append(
            f"held out {h.t_start:.1f} to {h.t_end:.1f} s ({h.points} fixes), predicted minus log: "
            f"altitude RMS {h.altitude['rms']:.2f} m (max {h.altitude['max']:.2f} m, {h.altitude['end']:+.2f} m at the end), "
            f"vertical speed RMS {h.vertical_speed['rms']:.3f} m/s (max {h.vertical_speed['max']:.3f} m/s), "
            f"position at the end {h.north['end']:+.1f} m north, {h.east['end']:+.1f} m east "
            f"({h.horizontal['end']:.1f} m away)"
        )
    return lines


#: The figures of ``fit --figures``, by file stem (see :func:`paratrooper.plotting.tracks.fit_figures`).
FIGURES = ("fit_altitude", "fit_speed", "fit_residuals", "fit_drag")


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper fit``: 0 done, 1 no jump, nothing to fit or a failed solve, 2 bad input (ParameterError)."""
    from paratrooper.run.fit import FitError, fit_freefall, segment
    from paratrooper.validation import check_limited, check_number, check_whole

    outputs = {"--json": args.json, "--scenario-out": args.scenario_out}
    targets = check_output_paths(outputs, {"LOG": args.log}, stdout=("--json", "--scenario-out"))
    _logs.check_figures(args, FIGURES, targets)
    if args.mass is not None:
        check_limited("mass", args.mass)
    check_number("--holdout", args.holdout, "s", low=0.0, low_inclusive=True)
    check_limited("band_height", args.band_height)
    check_limited("gravity", args.gravity)
    check_limited("max_time", args.max_time)
    check_whole("max_iter", args.max_iter)
    check_whole("workers", args.workers)
    stream = _logs.report_stream(targets)
    found = _logs.log_phases(args, stream)
    if found is None:
        return EXIT_SOLVE
    track, phases = found
    t_start, t_end = segment(phases.exit.t, phases.deploy.t)
    print(
        f"free fall from exit at t = {phases.exit.t:.1f} s ({phases.exit.altitude:.0f} m) to deploy at "
        f"t = {phases.deploy.t:.1f} s ({phases.deploy.altitude:.0f} m)",
        file=stream,
    )
    try:
        fit = fit_freefall(
            track,
            t_start,
            t_end,
            mass=args.mass,
            holdout=args.holdout,
            band_height=None if args.no_bands else args.band_height,
            varying=not args.no_varying,
            gravity=args.gravity,
            max_time=args.max_time,
            max_iter=args.max_iter,
            workers=args.workers,
        )
    except FitError as exc:
        print(f"paratrooper: nothing fitted: {exc}", file=sys.stderr)
        return EXIT_SOLVE
    for line in fit_table(fit):
        print(line, file=stream)
    canopy = _canopy_flight(track, phases, fit, stream) if args.canopy_flight else None
    # every output is made (and the scenario validated) before any is written
    text = None
    if args.json is not None:
        text = (fit.to_json() if canopy is None else _with_canopy(fit, canopy)) + "\n"
    scenario = _scenario_text(fit, phases, args) if args.scenario_out is not None else None
    figures = None
    if args.figures is not None:
        from paratrooper.plotting.tracks import fit_figures

        figures = fit_figures(fit)
    _logs.write_text(targets.get("--json"), text, stream)
    _logs.write_text(targets.get("--scenario-out"), scenario, stream)
    _logs.save_figures(figures, args, stream)
    return EXIT_OK


def _with_canopy(fit, canopy: dict[str, Any]) -> str:
    """The fit's JSON with the key ``canopy_flight``."""
    from paratrooper.io.files import json_text

    return json_text({**fit.to_dict(), "canopy_flight": canopy})


def _canopy_flight(track, phases, fit, stream) -> dict[str, Any]:
    """``--canopy-flight``: the canopy fit printed, and its JSON (status ``not_fitted`` when there is too little)."""
    from paratrooper.run.canopy_fit import canopy_segment, canopy_table, compare_winds, fit_canopy_flight
    from paratrooper.run.fit import FitError

    try:
        canopy = fit_canopy_flight(track, *canopy_segment(phases))
    except FitError as exc:
        print(f"canopy flight not fitted: {exc}", file=stream)
        return {"status": "not_fitted", "reason": str(exc)}
    comparison = compare_winds(canopy, fit)
    for line in canopy_table(canopy, comparison):
        print(line, file=stream)
    return {**canopy.to_dict(), "free_fall_comparison": None if comparison is None else comparison.to_dict()}


def _scenario_text(fit, phases, args: argparse.Namespace) -> str:
    """The scenario file of the fit, validated as a jump."""
    from paratrooper.io.scenario import to_toml
    from paratrooper.run.fit import fitted_jump

    if phases.ground_elevation is None:
        raise ParameterError(
            "--scenario-out", "the log shows neither a landing nor a take-off at rest: the ground elevation is unknown"
        )
    jump = fitted_jump(
        fit,
        name=Path(args.log).stem,
        deploy_altitude=phases.deploy.altitude,
        ground_elevation=phases.ground_elevation,
        canopy_descent_rate=phases.canopy_descent_rate,
        fill_time=phases.opening.duration,
        banded=not args.no_bands,
    )
    heading = math.degrees(math.atan2(fit.initial["vel_east"].value, fit.initial["vel_north"].value)) % 360.0
    header = [
        f"# Fitted by paratrooper fit from {str(args.log)!r}, free fall {fit.segment[0]:.1f} to {fit.segment[1]:.1f} s.",
        f"# The jump's track (x) heads {heading:.1f} degrees true; z is to its right. Wind components are along them.",
        "# The canopy is a lumped drag from the log's descent rate; the fill time is the log's opening time.",
        "",
    ]
    return "\n".join(header) + to_toml(jump)
