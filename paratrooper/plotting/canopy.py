"""Figures of a canopy-flight fit: the wind circle.

Every function takes what it draws and an optional Axes, and returns a dict
of what it drew (``"ax"`` among them). The library never calls ``plt.show()``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle

from paratrooper.logs.canopy_fit import CanopyFlightFit
from paratrooper.logs.tracks import Track
from paratrooper.physics.atmosphere import ISA_HIGH, ISA_LOW, isa_density
from paratrooper.plotting.axes import draws, new_figure


@draws(CanopyFlightFit)
def plot_wind_circle(fit: CanopyFlightFit, track: Track, ax: Axes | None = None) -> dict[str, Any]:
    """Ground velocities of the canopy flight and the fitted wind circle, east against north.

    Parameters
    ----------
    fit : CanopyFlightFit
        From :func:`paratrooper.logs.canopy_fit.fit_canopy_flight` on `track`.
    track : Track
        The log it was fitted to.
    ax : Axes, optional
        Where to draw; a new figure's if None.

    Returns
    -------
    dict
        ``ax``, ``kept`` and ``set_aside`` (the scatter of the fixes used and
        of those set aside as not trim flight), ``circle`` (None when wind
        and airspeed were not separated), ``wind`` (the arrow to the circle's
        centre, or None).

    Notes
    -----
    The circle is drawn at the mean density of the fixes used: its radius is
    ``V₀·mean(sqrt(ρ₀/ρ))``, the airspeed at altitude; the fixes at other
    altitudes lie on circles a few per cent larger or smaller.
    """
    if ax is None:
        ax = new_figure(figsize=(5.6, 5.6), layout="constrained").add_subplot()
    part = track.between(*fit.segment)
    kept = fit.kept if fit.kept.size == part.size else np.ones(part.size, dtype=bool)
    used = ax.scatter(part.vel_east[kept], part.vel_north[kept], s=6, color="tab:blue", label="fixes used")
    aside = ax.scatter(
        part.vel_east[~kept], part.vel_north[~kept], s=6, color="0.7", label="set aside (not trim flight)"
    )
    circle = arrow = None
    if fit.airspeed is not None and fit.wind_north is not None and fit.wind_east is not None:
        altitude = np.clip(part.altitude[kept], ISA_LOW, ISA_HIGH)
        scale = float(np.mean(np.sqrt(fit.reference_density / np.asarray(isa_density(altitude)))))
        centre = (fit.wind_east.value, fit.wind_north.value)
        circle = Circle(
            centre,
            fit.airspeed.value * scale,
            fill=False,
            color="tab:red",
            linewidth=1.5,
            label=f"airspeed {fit.airspeed.value * scale:.1f} m/s at altitude",
        )
        ax.add_patch(circle)
        arrow = ax.annotate(
            "",
            xy=centre,
            xytext=(0.0, 0.0),
            arrowprops={"arrowstyle": "->", "color": "tab:red"},
        )
        ax.plot([], [], color="tab:red", label=f"wind {np.hypot(*centre):.1f} m/s (centre)")
    ax.axhline(0.0, color="0.5", linewidth=0.5)
    ax.axvline(0.0, color="0.5", linewidth=0.5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("ground velocity toward east [m/s]")
    ax.set_ylabel("ground velocity toward north [m/s]")
    ax.set_title(f"canopy flight: {fit.status.replace('_', ' ')}", fontsize="medium")
    ax.legend(loc="best", fontsize="small")
    return {"ax": ax, "kept": used, "set_aside": aside, "circle": circle, "wind": arrow}
