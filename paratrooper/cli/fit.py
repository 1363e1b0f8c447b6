"""``paratrooper fit LOG [LOG ...]``: drag area and wind from logged free falls, and how well they predict them.

Thin over :mod:`paratrooper.logs.fit`: read the log, find the free fall,
fit it with GEKKO (IMODE 5), print the estimates (or, when the model does
not describe the fall, what it needed), and write the JSON, the jump as
flown (:mod:`paratrooper.logs.replay`) and the figures, all made before any
is written. Several logs give the jumper's drag (:mod:`paratrooper.logs.jumper`).
Exit status 1 if the log holds no jump, a free fall too short to fit, a
fit that fails, or (several logs) fewer adequate fits than a jumper's drag needs.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from paratrooper.angles import compass
from paratrooper.cli import log_options
from paratrooper.cli.options import (
    EXIT_OK,
    EXIT_SOLVE,
    add_figure_options,
    check_output_paths,
    number_option,
    option_name,
    report_stream,
    solve_failure,
    whole_option,
)
from paratrooper.errors import ParameterError
from paratrooper.validation import counted, file_text


def add_parser(sub: Any) -> None:
    """The ``fit`` subcommand."""
    parser = log_options.add_log_parser(
        sub,
        "fit",
        many=True,
        help="fit drag area and wind to the free fall of a logged jump (GEKKO estimation)",
        description="Find the free fall of a GPS log and fit the jumper's drag area per unit mass C_D*S/m and the "
        "wind with GEKKO (IMODE 5), the state at exit estimated with them; also a wind per altitude band and a "
        "drag that changes with time; each fit says whether the model describes the free fall. Several logs (or a "
        "folder of them) give the jumper's drag with its jump-to-jump spread and a leave-one-out check. Exit status "
        "1 if there is no free fall long enough to fit, the fit fails, or fewer than two fits are adequate for a "
        "jumper's drag.",
    )
    fit = parser.add_argument_group("fit")
    fit.add_argument(
        "--mass", type=number_option, metavar="KG", help="mass of jumper and equipment [kg]: also report C_D*S"
    )
    fit.add_argument(
        "--holdout",
        type=number_option,
        default=0.0,
        metavar="S",
        help="hold out the fixes of the free fall's last S seconds: fit the rest (at least 10 s and 20 fixes) "
        "and predict them [s] (default 0: none)",
    )
    fit.add_argument(
        "--band-height",
        type=number_option,
        metavar="M",
        help="height of the altitude bands of the banded wind [m], at most: the free fall is split evenly into "
        "the fewest bands no taller; one band, or too few fixes a band, is refused (default 500)",
    )
    fit.add_argument("--no-bands", action="store_true", help="fit no banded wind")
    fit.add_argument("--no-varying", action="store_true", help="fit no drag that changes with time")
    fit.add_argument(
        "--canopy-flight",
        action="store_true",
        help="also fit airspeed, sink rate and wind to the canopy flight and compare its wind with the free fall's",
    )
    fit.add_argument(
        "--gravity",
        type=number_option,
        default=9.81,
        metavar="M_S2",
        help="gravitational acceleration [m/s²] (default 9.81)",
    )
    fit.add_argument(
        "--max-time",
        type=number_option,
        default=300.0,
        metavar="S",
        help="longest time one GEKKO solve may take [s] (default 300)",
    )
    fit.add_argument(
        "--max-iter",
        type=whole_option,
        default=500,
        metavar="N",
        help="most solver iterations of one GEKKO solve (default 500)",
    )
    fit.add_argument(
        "--workers",
        type=whole_option,
        default=3,
        metavar="N",
        help="threads running the fits' solves side by side, each its own solver process (default 3; 1: in series)",
    )
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="write the fit as JSON")
    out.add_argument(
        "--scenario-out",
        type=Path,
        metavar="FILE.toml",
        help="write the jump as flown, a scenario that 'paratrooper simulate' runs (with several logs: the "
        "jumper's drag and its spread as an [uncertainty] table for dispersion and plan)",
    )
    add_figure_options(out, "the fit's figures")
    out.add_argument("--quiet", action="store_true", help="no progress (a line every few seconds of a long fit)")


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
    origin = compass(math.degrees(math.atan2(-we.value, -wn.value)))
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
            f"banded wind ({b.band_height:.0f}-m bands, C_D·S/m = {_estimate(b.drag_area_per_mass, 'm²/kg', 6)}, "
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
            f"held out {h.t_start:.1f} to {h.t_end:.1f} s ({counted(h.points, 'fix', 'fixes')}), predicted minus log: "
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
    from paratrooper.validation import check_limited, check_number, check_whole

    logs = log_options.check_distinct(*log_options.log_files(args.log))
    inputs = log_options.log_inputs(args)  # the logs found in a folder and their sensor logs too
    outputs = {"--json": args.json, "--scenario-out": args.scenario_out}
    targets = check_output_paths(outputs, inputs, stdout=("--json", "--scenario-out"))
    # a folder of one log (a FlySight 2 jump's own folder) is that log: one jump has no jump-to-jump spread
    several = len(logs) > 1
    if several and args.figures is not None:
        raise ParameterError("--figures", "draws the fit of one log: give one LOG")
    if several and args.canopy_flight:  # each log's canopy was fitted by none, without a word
        raise ParameterError("--canopy-flight", "fits the canopy flight of one log: give one LOG")
    args.log = logs[0]
    log_options.check_figures(args, FIGURES, targets, inputs)
    if args.mass is not None:
        check_limited("mass", args.mass)
    check_number("--holdout", args.holdout, "s", low=0.0, low_inclusive=True)
    if args.band_height is not None and args.no_bands:  # the bands' height of no bands: dropped without a word
        raise ParameterError("--band-height", "sets the banded wind's bands, which --no-bands leaves out: give one")
    if args.band_height is not None:  # None: the default, which a free fall too short for it goes without
        check_limited("band_height", args.band_height)
    target = targets.get("--scenario-out")
    if target is not None and target.path is not None and not target.stream:  # a device, a pipe, '-': any name
        from paratrooper.io.files import check_suffix

        check_suffix("--scenario-out", args.scenario_out, ("toml",))  # a scenario is read by its .toml
    check_limited("gravity", args.gravity)
    check_limited("max_time", args.max_time)
    check_whole("max_iter", args.max_iter)
    check_whole("workers", args.workers)
    stream = report_stream(targets)
    if several:
        return _run_many(args, logs, targets, stream)
    found = log_options.log_phases(args, stream)
    if found is None:
        return EXIT_SOLVE
    track, phases = found
    # what the log's phases already refuse is refused before the fit's seconds, not after them
    if args.scenario_out is not None:
        check_ground(phases)
    from paratrooper.logs.fit import FitError, segment

    try:
        # a free fall too short, however the phases came to it, is refused as one before the bands and the model
        window = segment(phases.exit.t, phases.deploy.t)
        bands = _bands(args, track, window)
        fit = _fit_one(args, track, phases, window, stream, bands)
    except FitError as exc:
        print(f"paratrooper: nothing fitted: {exc}", file=sys.stderr)
        return EXIT_SOLVE
    for line in fit_table(fit):
        print(line, file=stream)
    canopy_fit, canopy = (None, None)
    if args.canopy_flight:
        canopy_fit, canopy = _canopy_flight(track, phases, fit, stream)
    elif args.scenario_out is not None:
        canopy_fit, _ = _canopy_flight(track, phases, fit, None)
    # every output is made (and the scenario validated) before any is written
    text = None
    if args.json is not None:
        from paratrooper.io.files import json_text

        data = {**fit.to_dict(), "log": log_options.log_block(track)}
        if canopy is not None:
            data["canopy_flight"] = canopy
        text = json_text(data) + "\n"
    scenario = None
    if args.scenario_out is not None:
        scenario = _scenario_text(fit, phases, track, canopy_fit, args, Path(args.log))
    figures = None
    if args.figures is not None:
        from paratrooper.plotting.tracks import fit_figures

        figures = fit_figures(fit)
    log_options.write_text(targets.get("--json"), text, stream)
    log_options.write_text(targets.get("--scenario-out"), scenario, stream)
    log_options.save_figures(figures, args, stream)
    return EXIT_OK


def check_ground(phases, which: str = "the log shows") -> None:
    """Refuse ``--scenario-out`` for a jump whose ground elevation is unknown: a scenario needs its ground.

    `which` begins the message (``"the logs show"``: none of several logs).
    """
    if phases.ground_elevation is None:
        raise ParameterError(
            "--scenario-out", f"{which} neither a landing nor a take-off at rest: the ground elevation is unknown"
        )


def _bands(args: argparse.Namespace, track, window: tuple[float, float]) -> tuple[float | None, str | None]:
    """The band height one log's free fall is fitted with (None: no banded wind), and a line if there is none.

    `window` is the free fall to fit (:func:`paratrooper.logs.fit.segment`).

    A ``--band-height`` the free fall cannot take is refused
    (:func:`paratrooper.logs.fit.check_band_height`); the default, not
    typed, is dropped for a fall too short or too sparse for it, with a line
    saying why.
    """
    from paratrooper.logs.fit import BAND_HEIGHT, check_band_height, default_bands

    if args.no_bands:
        return None, None
    if args.band_height is not None:
        check_band_height(track, *window, args.band_height, args.holdout)
        return args.band_height, None
    height, why = default_bands(track, *window, args.holdout)
    return height, None if why is None else f"no banded wind with the default --band-height {BAND_HEIGHT:g}: {why}"


def _fit_one(
    args: argparse.Namespace, track, phases, window: tuple[float, float], stream, bands: tuple[float | None, str | None]
):
    """The fit of one log (:func:`_fitted`), with a line every few seconds that it still runs."""
    from paratrooper.cli.options import heartbeat

    with heartbeat(f"fit of {Path(args.log).name}", args.quiet):
        return _fitted(args, track, phases, window, stream, bands)


def _fitted(
    args: argparse.Namespace, track, phases, window: tuple[float, float], stream, bands: tuple[float | None, str | None]
):
    """The free fall `window` of one log's phases (:func:`paratrooper.logs.fit.segment`), fitted as the options say.

    With the band height `bands` (:func:`_bands`).
    """
    from paratrooper.logs.fit import FitError, fit_freefall

    t_start, t_end = window
    print(
        f"free fall from exit at t = {phases.exit.t:.1f} s ({phases.exit.altitude:.0f} m) to deploy at "
        f"t = {phases.deploy.t:.1f} s ({phases.deploy.altitude:.0f} m)",
        file=stream,
    )
    band_height, note = bands
    if note is not None:
        print(f"  note: {note}", file=stream)
    try:
        return fit_freefall(
            track,
            t_start,
            t_end,
            mass=args.mass,
            holdout=args.holdout,
            band_height=band_height,
            varying=not args.no_varying,
            gravity=args.gravity,
            max_time=args.max_time,
            max_iter=args.max_iter,
            workers=args.workers,
        )
    except ParameterError as exc:
        if exc.parameter not in ("t_start", "t_end"):
            raise
        # the window is the log's phases', not an option typed: no bad input, the log's free fall is not one to fit
        raise FitError(f"the free fall the log's phases give is none to fit: {exc.message}") from None


def _run_many(args: argparse.Namespace, logs: list[Path], targets: dict[str, Any], stream) -> int:
    """``fit LOG1 LOG2 ...``: each log's fit, then the jumper's drag from the adequate ones.

    One heartbeat spans them all: fits of a few seconds each, each with its
    own, said nothing in a run of many.
    """
    from paratrooper.cli.options import heartbeat

    with heartbeat(f"fit of {len(logs)} logs", args.quiet):
        return _fit_many(args, logs, targets, stream)


def _fit_many(args: argparse.Namespace, logs: list[Path], targets: dict[str, Any], stream) -> int:
    """The work of :func:`_run_many`."""
    from paratrooper.errors import SolveError
    from paratrooper.logs.fit import FitError, check_holdout, segment
    from paratrooper.logs.jumper import jumper_drag
    from paratrooper.logs.phases import NoJumpError, find_jumps

    fits: list[Any] = []
    rows: list[dict[str, Any]] = []
    found: dict[str, tuple[Any, Any]] = {}
    # every log is read and its jumps found before any is fitted: a log that cannot be read, the same
    # jump twice, a band height or a scenario the logs cannot take are refused before minutes of fits
    tracks = [log_options.read_log(args, path) for path in logs]
    log_options.check_distinct_fixes(logs, tracks)
    jumps: list[Any] = []
    for track in tracks:
        try:
            jumps.append(find_jumps(track))
        except NoJumpError as exc:  # said in its log's turn, and left aside
            jumps.append(exc)
    firsts = [None if isinstance(j, NoJumpError) else j[0] for j in jumps]
    log_options.check_distinct_jumps(logs, tracks, firsts)
    windows: list[Any] = []
    for phases in firsts:
        try:
            windows.append(None if phases is None else segment(phases.exit.t, phases.deploy.t))
        except FitError as exc:  # a free fall too short: said in its log's turn, and left aside, as no jump is
            windows.append(exc)
    bands: list[tuple[float | None, str | None]] = []
    for i, (path, track, window) in enumerate(zip(logs, tracks, windows, strict=True)):
        try:
            if isinstance(window, tuple) and args.holdout:
                # a holdout too long for one log was that log's "not fitted", and exit 1, after the others' fits
                check_holdout(track, window[0], window[1], args.holdout)
            bands.append(_bands(args, track, window) if isinstance(window, tuple) else (None, None))
        except ParameterError as exc:
            raise ParameterError(exc.parameter, f"LOG {i + 1} ({str(path)!r}): {exc.message}") from None
    known = [p for p in firsts if p is not None]
    if args.scenario_out is not None and known and all(p.ground_elevation is None for p in known):
        check_ground(known[0], "the logs show")
    for path, track, found_jumps, window, band in zip(logs, tracks, jumps, windows, bands, strict=True):
        print(f"== {path}", file=stream)
        args.log = path
        for line in log_options.describe_log(track):
            print(line, file=stream)
        try:
            if isinstance(found_jumps, NoJumpError):
                raise found_jumps
            phases = log_options.first_jump(track, stream, found_jumps)
            if isinstance(window, FitError):
                raise window
            fit = _fitted(args, track, phases, window, stream, band)
        except (NoJumpError, FitError, SolveError, ParameterError) as exc:
            if isinstance(exc, ParameterError) and exc.parameter != "holdout":
                raise
            # a log too short for the holdout is left aside, as one too short to fit
            why = f"no jump: {exc}" if isinstance(exc, NoJumpError) else f"not fitted: {solve_failure(exc)}"
            if isinstance(exc, ParameterError):
                why = f"not fitted: {option_name(exc.parameter)}: {exc.message}"
            print(f"  {why}", file=stream)
            fits.append(why)
            rows.append({"log": str(path), "notes": log_options.log_block(track)["notes"], "fit": None, "note": why})
            continue
        for line in fit_table(fit):
            print(line, file=stream)
        fits.append(fit)
        found[str(path)] = (track, phases)
        rows.append(
            {"log": str(path), "notes": log_options.log_block(track)["notes"], "fit": fit.to_dict(series=False)}
        )
    try:
        jumper = jumper_drag(fits, [str(p) for p in logs], mass=args.mass)
    except ParameterError as exc:  # the logs were good input: too few of their fits are adequate, after the work
        if exc.parameter != "fits":
            raise
        print(f"paratrooper: no jumper's drag: {exc.message}", file=sys.stderr)
        # the logs' fits are the run's work: their JSON is written, without a jumper (it was dropped unsaid)
        if args.json is not None:
            from paratrooper.io.files import json_text

            alone = json_text({"logs": rows, "jumper": None, "no_jumper": exc.message}) + "\n"
            log_options.write_text(targets.get("--json"), alone, stream)
        if args.scenario_out is not None:
            print(
                f"paratrooper: {args.scenario_out} not written: a jumper's scenario needs the jumper's drag",
                file=sys.stderr,
            )
        return EXIT_SOLVE
    for line in jumper_table(jumper):
        print(line, file=stream)
    text = None
    if args.json is not None:
        from paratrooper.io.files import json_text

        text = json_text({"logs": rows, "jumper": jumper.to_dict()}) + "\n"
    scenario = None
    if args.scenario_out is not None:
        # the first adequate jump whose ground is known: a scenario needs one (_scenario_text)
        name = next((n for n in jumper.names if found[n][1].ground_elevation is not None), jumper.names[0])
        fit = fits[[str(p) for p in logs].index(name)]
        track, phases = found[name]
        canopy_fit, _ = _canopy_flight(track, phases, fit, None)
        scenario = _scenario_text(fit, phases, track, canopy_fit, args, Path(name), jumper)
    log_options.write_text(targets.get("--json"), text, stream)
    log_options.write_text(targets.get("--scenario-out"), scenario, stream)
    return EXIT_OK


def jumper_table(jumper) -> list[str]:
    """The jumper's drag over several jumps, and the leave-one-out check, as text."""
    lines = [
        f"the jumper's drag from {len(jumper.names)} adequate fits: C_D·S/m = {jumper.mean:.6f} m²/kg, "
        f"jump-to-jump spread {jumper.spread:.6f} m²/kg ({100.0 * jumper.relative_spread:.1f} %)"
    ]
    if jumper.mass is not None:
        lines.append(
            f"drag area C_D·S = {jumper.mean * jumper.mass:.4f} ± {jumper.spread * jumper.mass:.4f} m² "
            f"for {jumper.mass:g} kg (mean ± jump-to-jump standard deviation)"
        )
    for name, why in jumper.left_aside:
        lines.append(f"  left aside: {name}: {why}")
    for j in jumper.left_out:
        err = "never reached" if j.freefall_time_error is None else f"{j.freefall_time_error:+.2f} s"
        lines.append(
            f"  {j.name} predicted from the others' {j.drag_area_per_mass:.6f} m²/kg: free-fall time {err} "
            f"of {j.freefall_time:.1f} s, vertical speed RMS {j.vertical_speed_rms:.2f} m/s "
            f"({j.vertical_speed_end:+.2f} m/s at the end)"
        )
    return lines


def _canopy_flight(track, phases, fit, stream) -> tuple[Any, dict[str, Any]]:
    """The canopy flight's fit (None when there is too little) and its JSON (status ``not_fitted`` then).

    Printed on `stream` unless it is None.
    """
    from paratrooper.logs.canopy_fit import (
        NOT_COMPARED,
        canopy_segment,
        canopy_table,
        compare_winds,
        fit_canopy_flight,
    )
    from paratrooper.logs.fit import FitError

    try:
        canopy = fit_canopy_flight(track, *canopy_segment(phases))
    except FitError as exc:
        if stream is not None:
            print(f"canopy flight not fitted: {exc}", file=stream)
        return None, {"status": "not_fitted", "reason": str(exc)}
    comparison = compare_winds(canopy, fit)
    if stream is not None:
        for line in canopy_table(canopy, comparison):
            print(line, file=stream)
        if not fit.adequate:
            print(f"canopy minus free-fall wind: {NOT_COMPARED}", file=stream)
    return canopy, {**canopy.to_dict(), "free_fall_comparison": None if comparison is None else comparison.to_dict()}


def _scenario_text(fit, phases, track, canopy, args: argparse.Namespace, log: Path, jumper=None) -> str:
    """The scenario of the jump as flown (:func:`paratrooper.logs.replay.replay_jump`), validated as a jump.

    With a `jumper` (several logs), the jump is flown with the jumper's mean drag, and an
    ``[uncertainty]`` table gives its jump-to-jump spread for ``dispersion`` and ``plan``.
    """
    from paratrooper.logs.replay import DEFAULT_MASS, canopy_said, exit_point, replay_jump, track_heading
    from paratrooper.scenario.file import to_toml

    check_ground(phases, "the log shows" if jumper is None else "the adequate logs show")
    mass = args.mass if args.mass is not None else DEFAULT_MASS
    try:
        jump = replay_jump(
            fit,
            phases,
            track,
            canopy,
            name=file_text(log.stem),
            mass=mass,
            drag_area_per_mass=None if jumper is None else jumper.mean,
        )
    except ParameterError as exc:
        if exc.parameter == "--scenario-out":
            raise
        # a scenario key the fit or the log filled in, not an option typed: the refusal is --scenario-out's
        raise ParameterError(
            "--scenario-out",
            f"the jump as flown in {str(log)!r} is no scenario: its {exc.parameter} (from the fit and the log's "
            f"phases) {exc.message}",
        ) from None
    heading = compass(math.degrees(track_heading(fit)))
    exit_t = fit.segment[0]
    where = ""
    if track.has_utc:
        where = f" at {track.utc_at(exit_t)}"
    point = exit_point(fit, track)
    at = "an unknown position (the log has none)" if point is None else f"{point[0]:.6f}, {point[1]:.6f} (degrees)"
    from paratrooper.io.geo import MAX_TRACK_LATITUDE

    # a true track has no meaning at a pole, and every subcommand refuses one beyond the pole rule's latitude:
    # written, it was a heading no plan could fly (89.6° N: "heading = 286.62", without a word)
    polar = point is not None and abs(point[0]) > MAX_TRACK_LATITUDE
    toward = "along the log's track" if polar else f"toward {heading:.2f} degrees true"
    header = [
        f"# The jump of {str(log)!r} as flown, by paratrooper fit: exit{where}, t = {exit_t:.1f} s of the log,",
        f"# at {at}, {fit.initial['altitude'].value:.0f} m (the fitted exit, where the replay starts), "
        f"moving {jump.exit.speed:.1f} m/s {toward}.",
        "# The jump's track is x; z is to its right. Wind components are along them."
        if polar
        else f"# The jump's track (x) heads {heading:.2f} degrees true; z is to its right. Wind components are along them.",
        "# Free fall: the fitted drag"
        + (" (the jumper's mean over several jumps)" if jumper is not None else "")
        + " and the free fall's wind"
        + (" (banded)" if fit.banded is not None and fit.banded.adequate else " (constant)")
        + "; the opening as logged.",
    ]
    if not fit.adequate:
        header.append("# The model does not describe this free fall: " + "; ".join(fit.reasons) + ".")
    if phases.exit.status != "observed":
        where_exit = "before the log began" if phases.exit.status == "before_log" else "in a recording gap"
        header.append(
            f"# The exit was {where_exit}: the replay starts at the first fix after it, already falling at "
            f"{jump.exit.descent_rate:.1f} m/s (exit_descent_rate)."
        )
    if jump.flat["glide_canopy"] is not None:  # flown from the canopy fit (replay_jump)
        header.append(f"# Canopy: {canopy_said(canopy)}.")
    else:
        header.append("# Canopy: a lumped drag from the log's descent rate (the log has no canopy flight to fit).")
    # the winds are along and across the log's track: the scenario's heading says so, and a plan of it at another
    # track is refused where it turned the measured wind with the aircraft
    frame = round(heading, 2)  # as the header says it, so that the track typed from it is the scenario's
    if polar:
        header.append(
            f"# No heading: the exit is beyond {MAX_TRACK_LATITUDE:g} degrees of latitude, where a true track has no "
            "meaning; the winds are along and across the log's own track."
        )
        text = "\n".join([*header, ""])
    else:
        text = "\n".join([*header, ""]) + f"heading = {frame!r}  # [degrees true] the log's track, the winds' frame\n"
    text += to_toml(jump)
    if jumper is not None:
        entry = jumper.uncertainty(mass)["freefall_drag_area"]
        text += (
            "\n# the jumper's drag area over "
            f"{len(jumper.names)} jumps: mean and jump-to-jump standard deviation [m^2]\n[uncertainty]\n"
            "freefall_drag_area = { "
            + ", ".join(
                f"{k} = {v!r}" if isinstance(v, str) else f"{k} = {float(v)!r}" for k, v in entry.items()
            ).replace("'", '"')
            + " }\n"
        )
    return text
