"""The canopy-flight fit on every real log of ../shared/data/tracks: the table of docs/canopy_fit.md.

For each log: the phases, the canopy fit (airspeed, sink, glide ratio, wind, constant and per 300-m
band) and, where the free fall can be fitted, its wind (constant and per 500-m band) and the
difference at the heights nearest each other (not compared when the free fall's fit is not
adequate: its wind is then what the model needed, not the air's). Prints Markdown rows.

    python scripts/validate_canopy.py [TRACKS_DIR]
    python scripts/validate_canopy.py --plot figures/canopy/wind_circle.png

The figure is the wind circle of the shipped excerpt ``tests/data/skyderby-fs2-excerpt.CSV``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from paratrooper.logs.canopy_fit import NOT_COMPARED, canopy_segment, canopy_table, compare_winds, fit_canopy_flight
from paratrooper.logs.fit import FitError, fit_freefall, segment
from paratrooper.logs.phases import NoJumpError, find_phases
from paratrooper.logs.tracks import read_track

#: The logs, as paths under TRACKS_DIR, and their labels in the tables.
LOGS = (
    ("flysight1/J3.CSV", "flysight1/J3"),
    ("flysight1/J4.CSV", "flysight1/J4"),
    ("flysight1/J6.CSV", "flysight1/J6"),
    ("flysight2/24-08-03_10-47-41/TRACK.CSV", "flysight2/24-08-03_10-47-41"),
    ("flysight2/24-08-10_07-42-27/TRACK.CSV", "flysight2/24-08-10_07-42-27"),
    ("flysight2/24-08-04_09-06-29/TRACK.CSV", "flysight2/24-08-04_09-06-29 (hop and pop)"),
    ("flysight1/skyderby-loen_jump_one_08-02-19.CSV", "flysight1/skyderby-loen_jump_one (BASE)"),
    ("flysight2/skyderby-fs2-track.CSV", "flysight2/skyderby-fs2-track (wingsuit)"),
    ("flysight1/skyderby-flysight_warmup.CSV", "flysight1/skyderby-flysight_warmup"),
)

CANOPY_HEADER = (
    "| log | canopy flight [s] | altitudes [m] | fixes (set aside) | heading arc [°] | airspeed [m/s] | "
    "sink rate [m/s] | glide ratio | wind N, E [m/s] | RMS horizontal, vertical [m/s] | bands separated |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|"
)
COMPARISON_HEADER = (
    "| log | free fall [m] | gap [m] | free-fall wind N, E | canopy − free fall, constant winds | "
    "free fall's lowest band: altitude, wind N, E | canopy's highest band: altitude, wind N, E | "
    "difference there N, E |\n"
    "|---|---|---|---|---|---|---|---|"
)
#: The row of a log whose free-fall fit is not adequate, in the words of ``paratrooper fit --canopy-flight``.
NOT_ADEQUATE = NOT_COMPARED


def number(x: float, digits: int = 2) -> str:
    """`x` with `digits` decimals and a minus sign (U+2212), as the page prints numbers."""
    return f"{x:.{digits}f}".replace("-", "−")


def est(e, digits: int = 2) -> str:
    if e is None:
        return "–"
    if e.stderr is None:
        return number(e.value, digits)
    return f"{number(e.value, digits)} ± {number(e.stderr, digits)}"


def canopy_row(label: str, canopy) -> str:
    """The row of the canopy table: the canopy fit `canopy` of the log `label`."""
    flight = canopy.segment[1] - canopy.segment[0]
    bands = sum(b.north is not None for b in canopy.bands)
    rms_h = canopy.rms["horizontal_speed"]
    return (
        f"| {label} | {flight:.0f} | {canopy.altitude[1]:.0f}–{canopy.altitude[0]:.0f} | "
        f"{canopy.points} ({canopy.rejected}) | "
        f"{'–' if canopy.heading_arc is None else f'{canopy.heading_arc:.0f}'} | "
        f"{est(canopy.airspeed) if canopy.separable else 'not separated'} | "
        f"{est(canopy.sink_rate)} | {est(canopy.glide_ratio)} | {est(canopy.wind_north)}, {est(canopy.wind_east)} | "
        f"{'–' if rms_h is None else number(rms_h)}, {number(canopy.rms['vertical_speed'])} | "
        f"{f'{bands} of {len(canopy.bands)}' if canopy.bands else '–'} |"
    )


def comparison_row(label: str, canopy, track, phases) -> str:
    """The row of the comparison table: the canopy's wind against the free fall's, or why there is none.

    Fits the free fall (constant drag, constant and banded wind) unless the canopy's wind is not separated.
    """
    if not canopy.separable:
        return f"| {label} | canopy wind not separated: {canopy.reason} |"
    try:
        free = fit_freefall(track, *segment(phases.exit.t, phases.deploy.t), varying=False)
    except FitError as exc:
        return f"| {label} | free fall not fitted: {exc} |"
    c = compare_winds(canopy, free)
    if c is None:  # the canopy's wind is separated: compare_winds declines a free fall whose fit is not adequate
        assert not free.adequate
        print(f"  free fall not adequate: {'; '.join(free.reasons)}", file=sys.stderr)
        return f"| {label} | {NOT_ADEQUATE} |"
    n = c.nearest
    assert n is not None
    return (
        f"| {label} | {c.free_fall_altitude[0]:.0f}–{c.free_fall_altitude[1]:.0f} | {c.gap:.0f} | "
        f"{est(free.wind_north)}, {est(free.wind_east)} | {est(c.constant.north)}, {est(c.constant.east)} | "
        f"{n.free_fall_altitude:.0f}: {est(n.free_fall[0])}, {est(n.free_fall[1])} | "
        f"{n.canopy_altitude:.0f}: {est(n.canopy[0])}, {est(n.canopy[1])} | {est(n.north)}, {est(n.east)} |"
    )


def figure(path: Path) -> None:
    """The wind circle of the shipped wingsuit excerpt's canopy flight, written to `path`."""
    from paratrooper.plotting.canopy import plot_wind_circle

    track = read_track(Path(__file__).resolve().parents[1] / "tests" / "data" / "skyderby-fs2-excerpt.CSV")
    fit = fit_canopy_flight(track, *canopy_segment(find_phases(track)))
    drawn = plot_wind_circle(fit, track)
    path.parent.mkdir(parents=True, exist_ok=True)
    drawn["ax"].figure.savefig(path, dpi=100)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--plot"]:
        figure(Path(argv[1]))
        return 0
    root = Path(argv[0]) if argv else Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "tracks"
    rows, comparisons = [CANOPY_HEADER], [COMPARISON_HEADER]
    for name, label in LOGS:
        track = read_track(root / name, sensor=False)
        try:
            phases = find_phases(track)
        except NoJumpError as exc:
            rows.append(f"| {label} | no jump: {exc} |")
            continue
        began = time.perf_counter()
        canopy = fit_canopy_flight(track, *canopy_segment(phases))
        elapsed = time.perf_counter() - began
        print(f"== {label} ({elapsed * 1000:.0f} ms)", file=sys.stderr)
        for line in canopy_table(canopy):
            print("  " + line, file=sys.stderr)
        rows.append(canopy_row(label, canopy))
        comparisons.append(comparison_row(label, canopy, track, phases))
    print("\n".join(rows))
    print()
    print("\n".join(comparisons))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
