"""``paratrooper track LOG [LOG ...]``: the phases and the kind of every jump in one or more logs.

Thin over :mod:`paratrooper.logs.tracks` and :mod:`paratrooper.logs.phases`:
read each log, find its jumps (exit, deploy, opening, landing, kind), print
them (with one summary table for several logs or jumps), and write the JSON,
the figures and one map of all the tracks (GeoJSON, KML, an offline HTML
map), every output made before any is written. Exit status 1 when no log
holds a jump.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from paratrooper.cli import log_options
from paratrooper.cli.options import EXIT_OK, EXIT_SOLVE, add_figure_options, check_output_paths, report_stream
from paratrooper.errors import ParameterError


def add_parser(sub: Any) -> None:
    """The ``track`` subcommand."""
    parser = log_options.add_log_parser(
        sub,
        "track",
        help="exit, opening, landing and kind of the jumps in one or more logs (FlySight 1/2, Skyderby, GPX, CSV)",
        description="Read GPS logs of jumps and find, for every jump in them, the exit, the deploy, the canopy "
        "opening and the landing, with altitudes, heights above the ground, the free-fall time, the peak vertical "
        "speed, the opening's peak load (drag over weight), the canopy descent rate, and the kind of jump (belly, "
        "freefly, tracking, wingsuit, base, hop-and-pop) with its evidence. A boundary inside a recording gap is "
        "reported as lying in it. Several logs give one summary table and one map. Exit status 1 if no log holds "
        "a jump.",
        many=True,
    )
    out = parser.add_argument_group("outputs")
    out.add_argument("--json", type=Path, metavar="FILE", help="write the phases as JSON ('-': standard output)")
    out.add_argument("--geojson", type=Path, metavar="FILE", help="every track and its phases on the map, as GeoJSON")
    out.add_argument("--kml", type=Path, metavar="FILE", help="the same for Google Earth (KML)")
    out.add_argument(
        "--map", type=Path, metavar="FILE.html", help="an interactive map of every track, works without a network"
    )
    add_figure_options(out, "altitude, speed and ground-track figures (one log)")


def _where(m) -> str:
    """An instant as text: its time, altitude, height, and how it is known."""
    height = f", {m.height:7.1f} m above the ground" if m.height is not None else ""
    when = f"  {m.time}" if m.time else ""
    text = f"t = {m.t:8.1f} s{when}  altitude {m.altitude:7.1f} m{height}"
    if m.status == "in_gap" and m.t >= m.latest:
        # the speed after a long gap bounds the exit only: its estimate is that bound, not the gap's end
        text += f"  (in a recording gap from {m.earliest:.1f} s: the latest the fall after it allows)"
    elif m.status == "in_gap":
        text += f"  (in a recording gap: between {m.earliest:.1f} and {m.latest:.1f} s, estimated)"
    elif m.status == "before_log":
        text += "  (before the log: its first fix)"
    return text


def sensor_short(track, phases) -> str | None:
    """Why a jump's opening has no IMU load when the log has a sensor log: it ends before the opening; else None."""
    sensor = track.sensor
    if sensor is None or phases.opening.peak_drag_g_imu is not None or not sensor.imu_t.size:
        return None
    end = float(sensor.imu_t[-1])
    if end >= phases.opening.t_start:
        return None
    return (
        f"the sensor log ends at t = {end:.1f} s, before the opening at {phases.opening.t_start:.1f} s: "
        "no IMU load or barometer there"
    )


def phase_table(phases) -> list[str]:
    """The phases of one jump as text."""
    o = phases.opening
    lines = [
        f"exit      {_where(phases.exit)}",
        f"deploy    {_where(phases.deploy)}",
        f"opening   {o.t_start:.1f} to {o.t_end:.1f} s ({o.duration:.1f} s"
        + (f", {o.unseen:.1f} s of it in recording gaps" if o.unseen > 0 else "")
        + "), peak load (drag over weight) "
        + f"{o.peak_drag_g:.2f} g from the track"
        # no bound: the fixes seen are smoothed one-sided at a gap's edges (2.91 g where the whole log says 2.57)
        + (" (the fixes seen; the peak may be in a gap)" if o.unseen > 0 else "")
        + (f", {o.peak_drag_g_imu:.2f} g from the IMU" if o.peak_drag_g_imu is not None else ""),
    ]
    if o.pressure_altitude is not None:
        lines.append(f"          the barometer's pressure altitude at the deploy: {o.pressure_altitude:.1f} m (ICAO)")
    if phases.landing is not None:
        lines.append(f"landing   {_where(phases.landing)}")
    else:
        lines.append(f"landing   not recorded (the log ends at t = {phases.log_end:.1f} s)")
    ground = (
        "unknown" if phases.ground_elevation is None else f"{phases.ground_elevation:.1f} m ({phases.ground_source})"
    )
    peak = phases.peak_vertical_speed
    lines.append(f"ground elevation {ground}")
    note = log_options.ground_note(phases)
    if note is not None:
        lines.append(f"          note: {note}")  # under the ground it is about
    lines += [
        f"free fall {phases.freefall_time:.1f} s, peak vertical speed {peak.vertical_speed:.1f} m/s "
        f"at t = {peak.t:.1f} s, altitude {peak.altitude:.0f} m"
        + (
            f" (the fastest fix seen; the recording gap from {peak.earliest:.1f} to {peak.latest:.1f} s "
            "may hide a faster one)"
            if peak.status == "at_gap"
            else ""
        ),
    ]
    if phases.canopy_descent_rate is not None:
        lines.append(f"canopy descent rate {phases.canopy_descent_rate:.2f} m/s (median under the open canopy)")
    lines.append(f"kind      {phases.kind}: {_evidence(phases.kind_evidence)}")
    return lines


def _evidence(e) -> str:
    """The kind's evidence in one line."""
    if e is None:
        return "no evidence"
    parts = [e.reason, f"exit from {e.exit_from}"]
    if e.speed_before_exit is not None:
        parts[-1] += f" at {e.speed_before_exit:.0f} m/s"
    if e.vertical_speed is not None:
        parts.append(f"vertical {e.vertical_speed:.1f} m/s ({e.vertical_speed_sea_level:.1f} at sea level)")
    if e.horizontal_speed is not None and e.glide_ratio is not None:
        parts.append(f"horizontal {e.horizontal_speed:.1f} m/s, glide ratio {e.glide_ratio:.2f}")
    return "; ".join(parts)


def phases_dict(track, phases, jumps=None) -> dict[str, Any]:
    """The JSON of ``track --json`` for one log: its first jump's phases, every jump, and the log."""
    data = phases.to_dict()
    data["jumps"] = [p.to_dict() for p in (jumps if jumps is not None else (phases,))]
    data["log"] = log_options.log_block(track)
    data["units"] = {"t": "s since the log's first valid fix", "altitude": "m above mean sea level", "speeds": "m/s"}
    return data


def summary_rows(found: list[tuple[Any, Any, str | None]]) -> list[dict[str, Any]]:
    """One row per jump (or per log without one): what the summary table prints and the JSON holds."""
    rows: list[dict[str, Any]] = []
    for track, jumps, reason in found:
        if not jumps:
            rows.append({"log": str(track.source), "jump": None, "no_jump": reason})
            continue
        for number, p in enumerate(jumps, 1):
            rows.append(
                {
                    "log": str(track.source),
                    "jump": number,
                    "kind": p.kind,
                    "exit_t": p.exit.t,
                    "exit_status": p.exit.status,
                    "exit_altitude": p.exit.altitude,
                    "exit_height": p.exit.height,
                    "freefall_time": p.freefall_time,
                    "deploy_altitude": p.deploy.altitude,
                    "deploy_height": p.deploy.height,
                    "landing_t": None if p.landing is None else p.landing.t,
                }
            )
    return rows


def summary_table(rows: list[dict[str, Any]]) -> list[str]:
    """The summary table of several logs or jumps."""

    def number(value: float | None, fmt: str) -> str:
        return "–" if value is None else format(value, fmt)

    from paratrooper.io.files import distinct_names

    names = distinct_names([r["log"] for r in rows])
    width = max(12, *(len(n) for n in names))
    lines = [
        f"{'log':<{width}}  jump  {'kind':<11}  exit t [s]  exit alt [m]  exit height [m]  free fall [s]  "
        "deploy alt [m]  deploy height [m]  landing t [s]"
    ]
    for name, r in zip(names, rows, strict=True):
        if r["jump"] is None:
            lines.append(f"{name:<{width}}     –  no jump: {r['no_jump']}")
            continue
        mark = {"observed": " ", "in_gap": "g", "before_log": "<"}[r["exit_status"]]
        lines.append(
            f"{name:<{width}}  {r['jump']:>4}  {r['kind']:<11}  {r['exit_t']:9.1f}{mark}  {r['exit_altitude']:12.0f}  "
            f"{number(r['exit_height'], '15.0f'):>15}  {r['freefall_time']:13.1f}  {r['deploy_altitude']:14.0f}  "
            f"{number(r['deploy_height'], '17.0f'):>17}  {number(r['landing_t'], '13.1f'):>13}"
        )
    if any(r.get("exit_status") in ("in_gap", "before_log") for r in rows):
        lines.append("(g: exit in a recording gap, estimated; <: exit before the log, its first fix)")
    return lines


#: The figures of ``track --figures``, by file stem (see :func:`paratrooper.plotting.tracks.track_figures`).
FIGURES = ("track_altitude", "track_speed", "ground_track")


#: The options of ``track`` that put the logs on a map.
MAP_OPTIONS = ("--geojson", "--kml", "--map")


def _check_map(args: argparse.Namespace, tracks: list[Any]) -> None:
    """Refuse a map of logs that have no positions, once they are read and before anything is printed.

    Asked for once the logs had been reported, it printed the whole analysis
    and then exited with status 2. A log's jumps are drawn on its ground
    track, so the logs' ground tracks alone (:func:`paratrooper.logs.phases.track_features` without
    jumps) say whether there is a map.
    """
    from paratrooper.logs.phases import track_features

    option = next((o for o in MAP_OPTIONS if getattr(args, o[2:]) is not None), None)
    if option is not None and not any(track_features(track) for track in tracks):
        raise ParameterError(option, "the logs have no positions (lat, lon): there is nothing to put on a map")


def _map_features(
    args: argparse.Namespace, logs: list[Path], found: list[tuple[Any, Any, str | None]], labels: list[str]
) -> list[Any]:
    """The features of every log on the map, with a note on the standard error naming each log left off it.

    A log without positions gives none (:func:`paratrooper.logs.phases.track_features`):
    beside logs that have them, it would be missing from the map without a
    word, while the summary table lists it. `logs` are the paths as given,
    in the order of `found` (each log, its jumps, why it has none), and
    `labels` the names that tell them apart, as the summary says them.
    """
    from paratrooper.logs.phases import track_features

    asked = ", ".join(o for o in MAP_OPTIONS if getattr(args, o[2:]) is not None)
    features = []
    for path, (track, jumps, _), label in zip(logs, found, labels, strict=True):
        drawn = track_features(track, jumps, name=label)
        if not drawn:
            print(f"note: {str(path)!r} has no positions (lat, lon): it is left off {asked}", file=sys.stderr)
        features += drawn
    return features


def run(args: argparse.Namespace) -> int:
    """Run ``paratrooper track``: 0 done, 1 no jump in any log, 2 bad input (raised as ParameterError)."""
    from paratrooper.cli.geo import check_installed, write_geo
    from paratrooper.io.files import json_text
    from paratrooper.logs.phases import NoJumpError, find_jumps

    logs: list[Path] = log_options.check_distinct(*log_options.log_files(args.log))
    outputs = {"--json": args.json, "--geojson": args.geojson, "--kml": args.kml, "--map": args.map}
    # the logs found in a folder, and the sensor logs beside them, are inputs too: no output may be one
    inputs = log_options.log_inputs(args)
    targets = check_output_paths(outputs, inputs, stdout=("--json",))
    check_installed(args)
    if args.figures is not None and len(logs) > 1:
        raise ParameterError("--figures", f"draws one log, got {len(logs)}: give one LOG, or --map for several")
    log_options.check_figures(args, FIGURES, targets, inputs)
    stream = report_stream(targets)
    found: list[tuple[Any, Any, str | None]] = []
    # every log is read before any is reported: one that cannot be read is refused in one line
    tracks = [log_options.read_log(args, path) for path in logs]
    _check_map(args, tracks)
    # a copy of a log (re-exported, its clock shifted) is the same jump, as fit refuses it: no phantom jump
    log_options.check_distinct_fixes(logs, tracks)
    for track in tracks:
        try:
            found.append((track, find_jumps(track), None))
        except NoJumpError as exc:
            found.append((track, (), str(exc)))
    log_options.check_distinct_jumps(logs, tracks, [jumps or None for _, jumps, _ in found])
    for path, (track, _, reason) in zip(logs, found, strict=True):
        for line in log_options.describe_log(track):
            print(line, file=stream)
        if reason is not None:
            print(f"paratrooper: no jump in {str(path)!r}: {reason}", file=sys.stderr)
    from paratrooper.io.files import distinct_names

    labels = distinct_names([str(track.source) for track, _, _ in found])
    for label, (track, jumps, _) in zip(labels, found, strict=True):
        for number, phases in enumerate(jumps, 1):
            if len(logs) > 1 or len(jumps) > 1:
                print(f"-- {label}, jump {number} of {len(jumps)}", file=stream)
            for line in phase_table(phases):
                print(line, file=stream)
            note = sensor_short(track, phases)
            if note is not None:
                print(f"          note: {note}", file=stream)
    rows = summary_rows(found)
    if len(rows) > 1:
        print("", file=stream)
        for line in summary_table(rows):
            print(line, file=stream)
    # every output is made before any is written
    text = None
    if args.json is not None:
        if len(logs) == 1:
            track, jumps, reason = found[0]
            data = phases_dict(track, jumps[0], jumps) if jumps else _no_jump(track, reason)
        else:
            data = {
                "logs": [phases_dict(t, j[0], j) if j else _no_jump(t, reason) for t, j, reason in found],
                "summary": rows,
            }
        text = json_text(data) + "\n"
    features = None
    if any(getattr(args, o[2:]) is not None for o in MAP_OPTIONS):
        features = _map_features(args, logs, found, labels)
    figures = None
    track, jumps, _ = found[0]
    if args.figures is not None and jumps:
        from paratrooper.plotting.tracks import track_figures

        figures = track_figures(track, jumps[0])
    elif args.figures is not None:
        print("note: no jump in the log: no --figures drawn", file=sys.stderr)
    log_options.write_text(targets.get("--json"), text, stream)
    if features is not None:
        write_geo(features, args, targets, f"paratrooper track: {', '.join(labels)}", stream)
    log_options.save_figures(figures, args, stream)
    # no jump in any log is an answer of "no": its outputs are written, and the status says it
    return EXIT_OK if any(jumps for _, jumps, _ in found) else EXIT_SOLVE


def _no_jump(track: Any, reason: str | None) -> dict[str, Any]:
    """A log without a jump as JSON: the log, and why it holds none."""
    return {"log": log_options.log_block(track), "no_jump": reason}
