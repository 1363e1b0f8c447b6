"""The real-log validation tables of docs/validation_tracks.md.

For every log in a folder (FlySight 1 ``*.CSV`` and FlySight 2 ``TRACK.CSV``),
find the phases; for each with a free fall long enough, fit it twice: on the
whole free fall (the estimates, their residuals and whether the model
describes the fall), and on all of it but its last ``--holdout`` seconds (the
prediction of those seconds against the log: altitude, vertical speed and
the horizontal miss). Then the jump as flown (the replay that ``fit
--scenario-out`` writes) is simulated and its deploy point and landing
compared with the log's; and the logs of one jumper (``--jumper``, default
the FlySight 1 logs J3, J4 and J6) give the jumper's drag and its
leave-one-out check. Prints Markdown tables and writes the numbers as JSON.

Usage: ``python scripts/validate_tracks.py [FOLDER] [--holdout S] [--json FILE] [--jumper NAME ...]``
(default folder ``../shared/data/tracks`` beside the repository).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from paratrooper.errors import ParameterError
from paratrooper.io.files import json_text
from paratrooper.logs.canopy_fit import canopy_segment, fit_canopy_flight
from paratrooper.logs.fit import FitError, fit_freefall, segment
from paratrooper.logs.jumper import jumper_drag
from paratrooper.logs.phases import NoJumpError, find_phases
from paratrooper.logs.replay import replay_errors, replay_jump
from paratrooper.logs.tracks import read_track

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT.parent / "shared" / "data" / "tracks"
#: Seconds held out at the end of each free fall and predicted (``--holdout``'s default).
HOLDOUT = 10.0
#: The logs of one jumper (their stems), whose drag ``jumper_table`` gives.
JUMPER = ("J3", "J4", "J6")


def logs(folder: Path) -> list[Path]:
    found = sorted(folder.glob("flysight1/*.CSV")) + sorted(folder.glob("flysight2/**/TRACK.CSV"))
    found += sorted(p for p in folder.glob("flysight2/*.CSV"))
    return found


def one(path: Path, holdout: float) -> dict:
    track = read_track(path)
    row: dict = {"log": str(path), "format": track.format}
    try:
        p = find_phases(track)
    except NoJumpError as exc:
        row["phases"] = None
        row["note"] = f"no jump: {exc}"
        return row
    row["phases"] = {
        "exit_t": p.exit.t,
        "exit_altitude": p.exit.altitude,
        "exit_height": p.exit.height,
        "deploy_altitude": p.deploy.altitude,
        "freefall_time": p.freefall_time,
        "peak_vertical_speed": p.peak_vertical_speed.vertical_speed,
        "peak_drag_g": p.opening.peak_drag_g,
        "peak_drag_g_imu": p.opening.peak_drag_g_imu,
        "canopy_descent_rate": p.canopy_descent_rate,
    }
    try:
        # a fall too short to fit is refused by the segment already (the hop and pop's 4.1 s)
        t0, t1 = segment(p.exit.t, p.deploy.t)
        began = time.perf_counter()
        whole = fit_freefall(track, t0, t1)
        held = fit_freefall(track, t0, t1, holdout=holdout, band_height=None, varying=False)
        row["seconds"] = time.perf_counter() - began
    except (FitError, ParameterError) as exc:  # a fall too short to fit, or to hold out --holdout of
        row["fit"] = None
        row["note"] = f"not fitted: {exc}"
        return row
    row["fit"] = whole.to_dict(series=False)
    row["holdout_fit"] = held.to_dict(series=False)
    row["_fit"] = whole
    try:
        canopy = fit_canopy_flight(track, *canopy_segment(p))
        row["canopy_status"] = canopy.status
    except FitError as exc:
        canopy = None
        row["canopy_status"] = f"not fitted: {exc}"
    if p.ground_elevation is not None:
        jump = replay_jump(whole, p, track, canopy, name=path.stem)
        row["replay"] = replay_errors(jump, whole, p, track).to_dict()
    return row


def table(rows: list[dict], holdout: float) -> str:
    head = (
        "| log | exit altitude [m] | free fall [s] | fitted [s] | C_D·S/m [m²/kg] | wind toward N, E [m/s] "
        "| RMS altitude [m] | RMS vertical speed [m/s] | varying C_D·S/m [m²/kg] "
        f"| held-out {holdout:g} s: altitude RMS (end) [m] | vertical speed RMS [m/s] |"
    )
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        name = Path(r["log"]).parent.name + "/" if Path(r["log"]).name == "TRACK.CSV" else ""
        name += Path(r["log"]).name
        p, f = r.get("phases"), r.get("fit")
        if p is None:
            lines.append(f"| {name} | – | – | – | – | – | – | – | – | – | – |")
            continue
        if f is None:
            lines.append(
                f"| {name} | {p['exit_altitude']:.0f} | {p['freefall_time']:.1f} | – | – | – | – | – | – | – | – |"
            )
            continue
        k, wn, we = f["drag_area_per_mass"], f["wind"]["north"], f["wind"]["east"]
        h = r["holdout_fit"]["holdout"]
        v = f["varying_drag"]["drag_area_per_mass"]
        fitted = f["segment"]["t_end"] - f["segment"]["t_start"]
        lines.append(
            f"| {name} | {p['exit_altitude']:.0f} | {p['freefall_time']:.1f} | {fitted:.1f} "
            f"| {k['value']:.5f} ± {k['stderr']:.5f} | {wn['value']:.1f} ± {wn['stderr']:.1f}, "
            f"{we['value']:.1f} ± {we['stderr']:.1f} | {f['rms']['altitude']:.1f} | {f['rms']['vertical_speed']:.2f} "
            f"| {min(v):.4f} to {max(v):.4f} "
            f"| {h['altitude_error']['rms']:.1f} ({h['altitude_error']['end']:+.1f}) | {h['vertical_speed_error']['rms']:.2f} |"
        )
    return "\n".join(lines)


def adequacy_table(rows: list[dict], holdout: float = HOLDOUT) -> str:
    """Whether the model describes each free fall, with the checks it is judged on."""
    lines = [
        "| log | adequate | altitude, vertical speed residual / stated accuracy | correlation time [s] "
        "| wind [m/s] | drag change between halves | glide ratio | banded wind |",
        "|" + "---|" * 8,
    ]
    for r in rows:
        f = r.get("fit")
        if f is None:
            continue
        c = f["checks"]
        change = (
            "–"
            if c["drag_change"] is None
            else f"{100 * c['drag_change']:+.1f} ± {100 * (c['drag_change_stderr'] or 0):.1f} %"
        )
        lines.append(
            f"| {_name(r)} | {'yes' if f['adequate'] else 'no'} | {c['altitude_accuracy_ratio']:.1f}, "
            f"{c['vertical_speed_accuracy_ratio']:.1f} | {c['correlation_time']:.1f} | {c['wind_speed']:.1f} "
            f"| {change} | {c['glide_ratio']:.2f} | {'adequate' if f['banded_wind']['adequate'] else 'a diagnostic'} |"
        )
    return "\n".join(lines)


def other_fits_table(rows: list[dict], holdout: float = HOLDOUT) -> str:
    """The residual RMS of altitude and vertical speed of the three fits of each free fall."""
    lines = [
        "| log | constant drag and wind | drag varying with time | wind per 500-m band |",
        "|" + "---|" * 4,
    ]

    def rms(fit: dict | None) -> str:
        return "–" if fit is None else f"{fit['rms']['altitude']:.1f}, {fit['rms']['vertical_speed']:.2f}"

    for r in rows:
        f = r.get("fit")
        if f is None:
            continue
        lines.append(f"| {_name(r)} | {rms(f)} | {rms(f['varying_drag'])} | {rms(f['banded_wind'])} |")
    return "\n".join(lines)


def replay_table(rows: list[dict], holdout: float) -> str:
    """The held-out horizontal miss, and the replay's deploy point and landing against the log's."""
    lines = [
        f"| log | held-out {holdout:g} s: miss at the end, north, east [m] | distance [m] | canopy fit "
        "| replay: deploy point off by [m] | landing off by [m] |",
        "|" + "---|" * 6,
    ]
    for r in rows:
        f, h = r.get("fit"), (r.get("holdout_fit") or {}).get("holdout")
        if f is None or h is None:
            continue
        rep = r.get("replay") or {}

        def dist(key: str, rep: dict = rep) -> str:
            value = rep.get(key)
            return "–" if value is None else f"{value:.0f}"

        lines.append(
            f"| {_name(r)} | {h['north_error']['end']:+.0f}, {h['east_error']['end']:+.0f} "
            f"| {h['horizontal_error']['end']:.0f} | {r.get('canopy_status', '–')} "
            f"| {dist('deploy_distance')} | {dist('landing_distance')} |"
        )
    return "\n".join(lines)


def jumper_rows(rows: list[dict], names: list[str]) -> tuple[str, dict | None]:
    """The jumper's drag from the logs named `names`, and the leave-one-out check, as a table."""
    chosen = [r for r in rows if Path(r["log"]).stem in names]
    fits = [r["_fit"] if r.get("_fit") is not None else r.get("note", "not fitted") for r in chosen]
    if len(chosen) < 2:
        return "(fewer than two of the jumper's logs found)", None
    j = jumper_drag(fits, [Path(r["log"]).stem for r in chosen])
    lines = [
        f"Jumper's C_D·S/m from {len(j.names)} adequate fits: {j.mean:.5f} m²/kg, jump-to-jump spread "
        f"{j.spread:.5f} m²/kg ({100 * j.relative_spread:.1f} %).",
        "",
        "| jump left out | its own C_D·S/m [m²/kg] | the others' mean [m²/kg] | free fall [s] "
        "| predicted minus logged free-fall time [s] | vertical speed RMS [m/s] | at the end [m/s] |",
        "|" + "---|" * 7,
    ]
    for value, lo in zip(j.values, j.left_out, strict=True):
        err = "–" if lo.freefall_time_error is None else f"{lo.freefall_time_error:+.2f}"
        lines.append(
            f"| {lo.name} | {value:.5f} | {lo.drag_area_per_mass:.5f} | {lo.freefall_time:.1f} | {err} "
            f"| {lo.vertical_speed_rms:.2f} | {lo.vertical_speed_end:+.2f} |"
        )
    return "\n".join(lines), j.to_dict()


def jumper_table(rows: list[dict], holdout: float = HOLDOUT) -> str:
    """:func:`jumper_rows` of the :data:`JUMPER` logs: the jumper's drag and the leave-one-out table."""
    return jumper_rows(rows, list(JUMPER))[0]


def _name(r: dict) -> str:
    path = Path(r["log"])
    return (path.parent.name + "/" if path.name == "TRACK.CSV" else "") + path.name


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    parser.add_argument("--holdout", type=float, default=HOLDOUT, help="seconds held out and predicted (default 10)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    parser.add_argument("--jumper", nargs="+", default=list(JUMPER), help="the logs of one jumper (stems)")
    args = parser.parse_args()
    rows = []
    for path in logs(args.folder):
        row = one(path, args.holdout)
        rows.append(row)
        print(f"{path}: {row.get('note', 'fitted')}", flush=True)
    print()
    print(table(rows, args.holdout))
    print()
    print(other_fits_table(rows))
    print()
    print(adequacy_table(rows))
    print()
    print(replay_table(rows, args.holdout))
    print()
    text, jumper = jumper_rows(rows, args.jumper)
    print(text)
    if args.json is not None:
        for r in rows:
            r.pop("_fit", None)
        args.json.write_text(json_text({"logs": rows, "jumper": jumper}) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
