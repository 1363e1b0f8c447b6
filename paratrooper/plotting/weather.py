"""Figures of a weather profile: wind speed and direction, and temperature, against altitude.

Every function takes the :class:`~paratrooper.weather.profile.Profile` and an
optional Axes and returns a dict of what it drew (``"ax"`` among them). The
library never calls ``plt.show()``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from paratrooper.plotting.axes import draws, new_figure
from paratrooper.weather.interpolate import speed_direction
from paratrooper.weather.profile import Profile


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    return new_figure(figsize=(4.0, 5.6), layout="constrained").add_subplot()


def _against_altitude(
    ax: Axes | None, x: Any, profile: Profile, style: str, color: str, label: str
) -> tuple[Axes, Any]:
    """`x` at each level of `profile` against its altitude, a marker at each level; the axes and the line."""
    ax = _axes(ax)
    line = ax.plot(x, profile.altitude, style, color=color, markersize=3, linewidth=1)[0]
    ax.set_xlabel(label)
    ax.set_ylabel("altitude above sea level [m]")
    ax.grid(True, linewidth=0.5, alpha=0.5)
    return ax, line


@draws(Profile)
def plot_wind_speed(profile: Profile, ax: Axes | None = None) -> dict[str, Any]:
    """Wind speed [m/s] against geometric altitude [m], a marker at each level of the file."""
    speed, _ = speed_direction(profile.wind_north, profile.wind_east)
    ax, line = _against_altitude(ax, speed, profile, "o-", "tab:blue", "wind speed [m/s]")
    return {"ax": ax, "line": line}


@draws(Profile)
def plot_wind_direction(profile: Profile, ax: Axes | None = None) -> dict[str, Any]:
    """The direction the wind blows from [degrees true] against altitude [m]: points only, as it wraps at 360."""
    _, direction = speed_direction(profile.wind_north, profile.wind_east)
    ax, points = _against_altitude(ax, direction, profile, "o", "tab:green", "wind from [deg true]")
    ax.set_xlim(0.0, 360.0)
    ax.set_xticks(np.arange(0.0, 361.0, 90.0))
    return {"ax": ax, "points": points}


@draws(Profile)
def plot_temperature(profile: Profile, ax: Axes | None = None) -> dict[str, Any]:
    """Temperature [K] against altitude [m]."""
    ax, line = _against_altitude(ax, profile.temperature, profile, "o-", "tab:red", "temperature [K]")
    return {"ax": ax, "line": line}


@draws(Profile)
def plot_profile(profile: Profile, fig: Figure | None = None) -> dict[str, Any]:
    """The three panels side by side, sharing the altitude axis; a new figure unless `fig` is given.

    Returns
    -------
    dict
        ``"figure"``, and ``"speed"``, ``"direction"``, ``"temperature"``:
        what each panel's function drew.
    """
    fig = fig if fig is not None else new_figure(figsize=(10.0, 5.6), layout="constrained")
    axes = fig.subplots(1, 3, sharey=True)
    drawn = {
        "speed": plot_wind_speed(profile, axes[0]),
        "direction": plot_wind_direction(profile, axes[1]),
        "temperature": plot_temperature(profile, axes[2]),
    }
    for ax in axes[1:]:
        ax.set_ylabel("")
    member = "" if profile.member is None else f", member {profile.member}"
    fig.suptitle(f"{profile.lat:g}, {profile.lon:g} at {profile.time}{member}", fontsize="medium")
    return {"figure": fig, **drawn}
