"""Figures of a guided canopy flight: the ground track with the reachable area, and the heading programme.

Every function takes a result and an optional Axes and returns what it drew.
The library never calls ``plt.show()``.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from paratrooper.errors import ParameterError
from paratrooper.gekko.guide import GuidanceResult, ReachableArea
from paratrooper.plotting.axes import draws, get_axes
from paratrooper.plotting.files import DPI, write_figures
from paratrooper.validation import check_kind


def _check_guided(result: Any, area: Any) -> None:
    """Refuse an `area` that is no :class:`ReachableArea`, or neither it nor a `result` given, before any figure."""
    check_kind(area, (ReachableArea, type(None)), "area", "a ReachableArea or None")
    if result is None and area is None:
        raise ParameterError("result", "give a guidance result, a reachable area, or both: there is nothing to draw")


@draws(GuidanceResult, type(None))
def plot_guided_track(
    result: GuidanceResult | None, area: ReachableArea | None = None, ax: Axes | None = None
) -> dict[str, Any]:
    """Top view: along-track x up the page, cross-range z to the right, as in the jump's ground track.

    Draws the flown track (if `result`), the opening point, the landing, the
    target, and the reachable area's boundary with its no-steering centre
    (if `area`).
    """
    _check_guided(result, area)
    ax = get_axes(ax)
    drawn: dict[str, Any] = {"ax": ax, "track": None, "area": None, "markers": []}
    if area is not None:
        z = np.append(area.z, area.z[0])
        x = np.append(area.x, area.x[0])
        drawn["area"] = ax.plot(z, x, color="tab:green", label=f"reachable area ({area.x.size} directions)")[0]
        cz, cx = area.centre[1], area.centre[0]
        drawn["markers"].append(ax.plot([cz], [cx], "+", color="tab:green", label="wind's drift alone")[0])
    if result is not None:
        drawn["track"] = ax.plot(result.z, result.x, color="tab:blue", label="guided track")[0]
        x0, z0 = result.flight.start
        drawn["markers"].append(ax.plot([z0], [x0], "s", color="black", label="opening")[0])
        land = result.landing
        drawn["markers"].append(ax.plot([land.z], [land.x], "v", color="black", label="landing")[0])
        if result.target is not None:
            tx, tz = result.target
            status = "reachable" if result.reachable else f"out of reach, miss {result.miss_distance:.0f} m"
            drawn["markers"].append(
                ax.plot([tz], [tx], "x", color="tab:red", markersize=9, label=f"target ({status})")[0]
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("cross-range z (right of track) [m]")
    ax.set_ylabel("along track x [m]")
    ax.set_title("Guided canopy flight")
    ax.legend(fontsize="small")
    return drawn


@draws(GuidanceResult)
def plot_heading(result: GuidanceResult, ax: Axes | None = None) -> dict[str, Any]:
    """The heading programme against time, with the turn rate on a second axis."""
    ax = get_axes(ax)
    heading = ax.plot(result.t, result.heading, color="tab:blue", label="heading")[0]
    ax.set_xlabel("time since opening t [s]")
    ax.set_ylabel("heading from the track [degrees]")
    rate_axis = ax.twinx()
    mid = 0.5 * (result.t[1:] + result.t[:-1])
    rate = rate_axis.step(mid, result.turn_rate, where="mid", color="tab:orange", label="turn rate")[0]
    rate_axis.set_ylabel("turn rate [degrees/s]")
    limit = result.canopy.max_turn_rate
    rate_axis.set_ylim(-1.1 * limit, 1.1 * limit)
    ax.set_title(f"Heading programme: {result.canopy.name}")
    ax.legend(handles=[heading, rate], fontsize="small")
    return {"ax": ax, "heading": heading, "rate": rate, "rate_ax": rate_axis}


def save_guidance_figures(
    result: GuidanceResult | None,
    folder: str | Path,
    area: ReachableArea | None = None,
    fmt: str = "png",
    dpi: int = DPI,
    option: str = "folder",
) -> list[Path]:
    """Write the track (with the area) and the heading programme to `folder` (made if missing).

    A refused folder or write names `option` (:func:`~paratrooper.plotting.files.write_figures`).
    """
    draws = {"guided_track": functools.partial(plot_guided_track, result, area)}
    if result is not None:
        draws["heading"] = functools.partial(plot_heading, result)
    return write_figures(draws, folder, fmt, dpi, option)
