"""Figures of a logged jump and of a fit to it.

Every function takes what it draws and an optional Axes, and returns a dict
of what it drew (``"ax"`` among them). The library never calls ``plt.show()``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from paratrooper.errors import ParameterError
from paratrooper.logs.fit import FitResult
from paratrooper.logs.phases import JumpPhases, check_phases
from paratrooper.logs.tracks import Track
from paratrooper.plotting.axes import draws, get_axes
from paratrooper.plotting.files import DPI, write_figures


def _phase_lines(ax: Axes, phases: JumpPhases | None) -> list[Any]:
    """Vertical lines at the exit, deploy, canopy flight and landing, and the gaps those in a gap lie in."""
    if phases is None:
        return []
    check_phases(phases)
    marks = [
        (phases.exit.t, "exit", "tab:green", "-"),
        (phases.deploy.t, "deploy", "tab:red", "--"),
        (phases.opening.t_end, "canopy flight", "tab:purple", ":"),
    ]
    if phases.landing is not None:
        marks.append((phases.landing.t, "landing", "black", "-."))
    drawn: list[Any] = [ax.axvline(t, color=c, linestyle=s, linewidth=1, label=label) for t, label, c, s in marks]
    # a boundary in a recording gap: the gap it lies in, shaded
    for moment in (phases.exit, phases.deploy, phases.landing):
        if moment is not None and moment.earliest is not None and moment.latest is not None:
            drawn.append(ax.axvspan(moment.earliest, moment.latest, color="grey", alpha=0.25, linewidth=0))
    return drawn


@draws(Track)
def plot_track_altitude(track: Track, phases: JumpPhases | None = None, ax: Axes | None = None) -> dict[str, Any]:
    """Altitude above sea level against time, with the phases marked."""
    ax = get_axes(ax, None)
    line = ax.plot(track.t, track.altitude, color="tab:blue", linewidth=1, label="altitude (hMSL)")[0]
    lines = _phase_lines(ax, phases)
    ground = None
    if phases is not None and phases.ground_elevation is not None:
        ground = ax.axhline(phases.ground_elevation, color="saddlebrown", linewidth=1, label="ground")
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("altitude [m]")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "line": line, "phases": lines, "ground": ground}


@draws(Track)
def plot_track_vertical_speed(track: Track, phases: JumpPhases | None = None, ax: Axes | None = None) -> dict[str, Any]:
    """Vertical speed (down positive) and horizontal speed against time, with the phases marked."""
    ax = get_axes(ax, None)
    down = ax.plot(track.t, track.vel_down, color="tab:blue", linewidth=1, label="vertical speed (down)")[0]
    horizontal = None
    if track.has_horizontal:
        speed = np.hypot(track.vel_north, track.vel_east)
        horizontal = ax.plot(track.t, speed, color="tab:orange", linewidth=1, label="horizontal speed")[0]
    lines = _phase_lines(ax, phases)
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("speed [m/s]")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "vertical": down, "horizontal": horizontal, "phases": lines}


@draws(Track)
def plot_ground_track(track: Track, phases: JumpPhases | None = None, ax: Axes | None = None) -> dict[str, Any]:
    """The ground track (north against east about the first fix), with exit, deploy and landing marked."""
    ax = get_axes(ax, None)
    if not track.has_horizontal:
        raise ParameterError("track", "the log has no positions (lat, lon): there is no ground track to draw")
    line = ax.plot(track.east, track.north, color="tab:blue", linewidth=1, label="ground track")[0]
    points = []
    if phases is not None:
        check_phases(phases)
        moments = [(phases.exit, "exit", "^"), (phases.deploy, "deploy", "o")]
        if phases.landing is not None:
            moments.append((phases.landing, "landing", "s"))
        for moment, label, marker in moments:
            i = track.index(moment.t)
            points.append(ax.plot([track.east[i]], [track.north[i]], marker, color="black", label=label)[0])
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "line": line, "points": points}


@draws(FitResult)
def plot_fit_altitude(fit: FitResult, ax: Axes | None = None) -> dict[str, Any]:
    """Measured and fitted altitude over the free fall (and the held-out prediction)."""
    ax = get_axes(ax, None)
    measured = ax.plot(fit.measured.t, fit.measured.altitude, ".", markersize=2, color="grey", label="log")[0]
    fitted = ax.plot(fit.fitted.t, fit.fitted.altitude, color="tab:blue", label="fitted model")[0]
    predicted = None
    if fit.holdout is not None:
        h = fit.holdout
        ax.plot(h.measured.t, h.measured.altitude, ".", markersize=2, color="grey")
        predicted = ax.plot(h.predicted.t, h.predicted.altitude, color="tab:red", label="prediction (held out)")[0]
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("altitude [m]")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "measured": measured, "fitted": fitted, "predicted": predicted}


@draws(FitResult)
def plot_fit_speeds(fit: FitResult, ax: Axes | None = None) -> dict[str, Any]:
    """Measured and fitted vertical and horizontal speed over the free fall."""
    ax = get_axes(ax, None)
    m, f = fit.measured, fit.fitted
    drawn: dict[str, Any] = {"ax": ax}
    drawn["vertical_log"] = ax.plot(m.t, m.vel_down, ".", markersize=2, color="tab:blue", label="vertical, log")[0]
    drawn["vertical_fit"] = ax.plot(f.t, f.vel_down, color="tab:blue", label="vertical, fitted")[0]
    horizontal = np.hypot(m.vel_north, m.vel_east)
    drawn["horizontal_log"] = ax.plot(m.t, horizontal, ".", markersize=2, color="tab:orange", label="horizontal, log")[
        0
    ]
    drawn["horizontal_fit"] = ax.plot(
        f.t, np.hypot(f.vel_north, f.vel_east), color="tab:orange", label="horizontal, fitted"
    )[0]
    if fit.holdout is not None:
        h = fit.holdout
        ax.plot(h.measured.t, h.measured.vel_down, ".", markersize=2, color="tab:blue")
        drawn["vertical_predicted"] = ax.plot(
            h.predicted.t, h.predicted.vel_down, color="tab:red", label="vertical, predicted (held out)"
        )[0]
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("speed [m/s]")
    ax.legend(loc="best", fontsize="small")
    return drawn


@draws(FitResult)
def plot_fit_residuals(fit: FitResult, ax: Axes | None = None) -> dict[str, Any]:
    """Fitted minus measured altitude [m] and vertical speed [m/s] against time."""
    ax = get_axes(ax, None)
    r = fit.residuals
    altitude = ax.plot(fit.measured.t, r["altitude"], linewidth=1, color="tab:blue", label="altitude [m]")[0]
    vertical = ax.plot(fit.measured.t, r["vel_down"], linewidth=1, color="tab:orange", label="vertical speed [m/s]")[0]
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("fitted minus log")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "altitude": altitude, "vertical_speed": vertical}


@draws(FitResult)
def plot_fit_drag(fit: FitResult, ax: Axes | None = None) -> dict[str, Any]:
    """The drag area per unit mass against time (the varying fit), with the constant fit and its 2σ band."""
    ax = get_axes(ax, None)
    k = fit.drag_area_per_mass
    t0, t1 = fit.segment
    constant = ax.hlines(k.value, t0, t1, color="tab:blue", label="constant fit")
    band = None
    if k.stderr is not None:
        band = ax.fill_between([t0, t1], k.value - 2 * k.stderr, k.value + 2 * k.stderr, color="tab:blue", alpha=0.2)
    varying = None
    if fit.varying is not None:
        varying = ax.step(
            fit.varying.t, fit.varying.drag_area_per_mass, where="pre", color="tab:red", label="varying with time"
        )[0]
    ax.set_xlabel("time since the first valid fix t [s]")
    ax.set_ylabel("drag area per unit mass C_D·S/m [m²/kg]")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "constant": constant, "band": band, "varying": varying}


def track_figures(track: Track, phases: JumpPhases | None) -> dict[str, Callable[[], dict[str, Any]]]:
    """The figures of ``paratrooper track``, by file stem."""
    figures: dict[str, Callable[[], dict[str, Any]]] = {
        "track_altitude": lambda: plot_track_altitude(track, phases),
        "track_speed": lambda: plot_track_vertical_speed(track, phases),
    }
    if track.has_horizontal:
        figures["ground_track"] = lambda: plot_ground_track(track, phases)
    return figures


def fit_figures(fit: FitResult) -> dict[str, Callable[[], dict[str, Any]]]:
    """The figures of ``paratrooper fit``, by file stem."""
    return {
        "fit_altitude": lambda: plot_fit_altitude(fit),
        "fit_speed": lambda: plot_fit_speeds(fit),
        "fit_residuals": lambda: plot_fit_residuals(fit),
        "fit_drag": lambda: plot_fit_drag(fit),
    }


def save(
    figures: dict[str, Callable[[], dict[str, Any]]],
    folder: str | Path,
    fmt: str = "png",
    dpi: int = DPI,
    option: str = "folder",
) -> list[Path]:
    """Draw `figures` and write them to `folder` (made if missing); each file appears whole or not at all.

    A refused folder or write names `option` (:func:`~paratrooper.plotting.files.write_figures`).
    """
    return write_figures(figures, folder, fmt, dpi, option)
