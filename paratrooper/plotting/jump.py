"""The figures of a simulated jump and of a dispersion.

The report's trajectory, position and velocity against time, the opening,
the wind drift (ground track, 3D trajectory, drift against altitude), and a
dispersion's footprint and histograms. Every function takes what it draws
and an optional Axes and returns what it drew.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from paratrooper.errors import ParameterError
from paratrooper.planning.dispersion import DispersionResult
from paratrooper.plotting.axes import MARGINS_SECONDARY, check_axes_pair, draws, get_axes, new_figure
from paratrooper.plotting.files import DPI, OPENING_STEM, REPORT_STEMS, WIND_STEMS, write_figures
from paratrooper.scenario.results import JumpResult


def _mark(ax: Axes, x: float, y: float, label: str, marker: str = "o") -> Any:
    return ax.plot([x], [y], marker, color="black", label=label, zorder=3)[0]


def _event_lines(ax: Axes, result: JumpResult) -> list[Any]:
    lines = []
    if result.deploy is not None:
        lines.append(ax.axvline(result.deploy.t, color="grey", linestyle="--", label="deploy"))
    if result.landing is not None:
        lines.append(ax.axvline(result.landing.t, color="black", linestyle=":", label="landing"))
    return lines


@draws(JumpResult)
def plot_opening(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Drag force and drag over weight (in g) over the opening, from 1 s before deploy to 3 fill times or 3 s after.

    Drawn from the solves' own grid points after the deploy (``result.drag_trace``,
    much finer than the output samples there), so the curve's peak is the
    reported ``opening.peak_force``; before the deploy, from the output samples.
    """
    if result.deploy is None:
        raise ParameterError("result", "the canopy was never deployed: there is no opening to plot")
    ax = get_axes(ax, MARGINS_SECONDARY)
    from paratrooper.physics.gravity import gravity_at

    weight = result.jump.jumper.mass * result.jump.gravity
    local = result.jump.jumper.mass * gravity_at(result.jump.gravity, result.jump.gravity_model, result.y)
    t, drag = result.t, np.sqrt(result.Fx**2 + (result.Fy + local) ** 2 + result.Fz**2)
    if result.drag_trace is not None:
        before = t < result.deploy.t
        t = np.concatenate([t[before], result.drag_trace[0]])
        drag = np.concatenate([drag[before], result.drag_trace[1]])
    span = max(3.0, 3.0 * (result.opening.fill_time if result.opening else 0.0))
    window = (t >= result.deploy.t - 1.0) & (t <= result.deploy.t + span)
    line = ax.plot(t[window], drag[window], label="drag force")[0]
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("drag force [N]")
    g_axis = ax.secondary_yaxis("right", functions=(lambda f: np.asarray(f) / weight, lambda n: np.asarray(n) * weight))
    g_axis.set_ylabel("drag over weight [g]")
    markers = []
    if result.opening is not None:
        o = result.opening
        label = f"peak {o.peak_drag_g:.1f} g"
        if o.peak_load_g is not None and abs(o.peak_load_g - o.peak_drag_g) > 1e-6 * o.peak_drag_g:
            label += f", {o.peak_load_g:.1f} g on the jumper"  # the canopy's added mass takes part of the drag
        markers.append(_mark(ax, o.t_peak, o.peak_force, label))
    ax.set_title(f"Opening: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": [line], "markers": markers, "secondary": g_axis}


@draws(JumpResult)
def plot_trajectory(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Altitude against horizontal position (the report's Figure 3)."""
    ax = get_axes(ax)
    line = ax.plot(result.x, result.y, label="trajectory")[0]
    markers = []
    if result.deploy is not None:
        d = result.deploy
        markers.append(_mark(ax, d.x, d.y, f"deploy (t = {d.t:.1f} s, {d.trigger})"))
    if result.landing is not None:
        markers.append(_mark(ax, result.landing.x, result.y[-1], f"landing (t = {result.landing.t:.1f} s)", "v"))
    ax.set_xlabel("horizontal position x [m]")
    ax.set_ylabel("altitude y [m]")
    ax.set_title(f"Trajectory: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": [line], "markers": markers}


def _against_time(
    result: JumpResult, ax: Axes | None, series: dict[str, Any], ylabel: str, title: str
) -> dict[str, Any]:
    """The report's figure of `series` against time, with the deploy and landing marked.

    Parameters
    ----------
    result : JumpResult
        The jump, whose time ``t`` [s] is the horizontal axis.
    ax : Axes or None
        Where to draw (default: a new figure's).
    series : dict
        The curves, each by its legend label.
    ylabel : str
        The vertical axis's label, with its unit.
    title : str
        What the figure shows; the jump's name follows it.

    Returns
    -------
    dict
        ``ax``, the ``lines`` of `series` in its order and the event ``markers``.
    """
    ax = get_axes(ax)
    lines = [ax.plot(result.t, values, label=label)[0] for label, values in series.items()]
    vline = _event_lines(ax, result)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": lines, "markers": vline}


@draws(JumpResult)
def plot_position(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Horizontal position and altitude against time (the report's Figure 4)."""
    series = {"x (horizontal)": result.x, "y (altitude)": result.y}
    return _against_time(result, ax, series, "position [m]", "Position")


@draws(JumpResult)
def plot_velocity(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Horizontal and vertical velocity against time (the report's Figure 5)."""
    series = {"vx (horizontal)": result.vx, "vy (vertical)": result.vy}
    return _against_time(result, ax, series, "velocity [m/s]", "Velocity")


def _wind_quiver(ax: Axes, z: Any, x: Any, wz: Any, wx: Any, length: float, **style: Any) -> tuple[Any, float]:
    """Wind arrows on the ground plane (z across, x up), the strongest `length` [m] long, all on one scale.

    Returns the arrows and the scale [(m/s)/m].
    """
    scale = max(float(np.max(np.hypot(wx, wz))), 1e-9) / length
    arrows = ax.quiver(z, x, wz, wx, angles="xy", scale_units="xy", scale=scale, **style)
    return arrows, scale


def _wind_arrows(ax: Axes, result: JumpResult) -> Any:
    """Wind arrows at the jumper's ground position at the exit, the deploy and the landing altitudes."""
    from paratrooper.physics.wind import wind_at

    picks = [0, int(np.argmin(np.abs(result.t - result.deploy.t))) if result.deploy else None, result.t.size - 1]
    index = np.array(sorted({i for i in picks if i is not None}))
    wx, wz = wind_at(result.jump, result.y[index])
    z, x = result.z[index], result.x[index]
    extent = max(np.ptp(result.x), np.ptp(result.z), 1.0)
    # the strongest wind drawn a tenth of the track's extent long
    arrows, _ = _wind_quiver(ax, z, x, wz, wx, 0.1 * extent, color="tab:blue", width=0.004)
    for i, h, v, w in zip(index, z, x, np.hypot(wx, wz), strict=True):
        ax.annotate(
            f"{w:.1f} m/s at {result.y[i]:.0f} m",
            (h, v),
            textcoords="offset points",
            xytext=(6, -10),
            fontsize=8,
            color="tab:blue",
        )
    return arrows


@draws(JumpResult)
def plot_ground_track(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Top view: along-track x against cross-range z, with exit, deploy, landing and the wind.

    The track points up the page and ``+z`` (right of the track) to the
    right, so with a northbound aircraft it is a map with north up. The wind
    arrows are drawn at the jumper's ground position at the exit, deploy and
    landing altitudes, in the direction the air moves.
    """
    ax = get_axes(ax, None)  # the arrows' labels may reach past the axes
    line = ax.plot(result.z, result.x, label="ground track")[0]
    markers = [_mark(ax, 0.0, 0.0, "exit", "s")]
    if result.deploy is not None:
        d = result.deploy
        markers.append(_mark(ax, d.z, d.x, f"deploy (y = {d.y:.0f} m)"))
    if result.landing is not None:
        land = result.landing
        markers.append(_mark(ax, land.z, land.x, f"landing ({land.drift:.0f} m from exit)", "v"))
    arrows = _wind_arrows(ax, result) if result.jump.has_wind else None
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("cross-range z (right of track) [m]")
    ax.set_ylabel("along track x [m]")
    ax.set_title(f"Ground track: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": [line], "markers": markers, "wind": arrows}


@draws(JumpResult, three_d=True)
def plot_trajectory_3d(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """The trajectory in 3D: cross-range z, along-track x and altitude y. `ax` must be a 3D Axes."""
    if ax is None:
        ax = new_figure(figsize=(6.4, 4.8), layout="constrained").add_subplot(projection="3d")
    line = ax.plot(result.z, result.x, result.y, label="trajectory")[0]
    markers = [ax.plot([0.0], [0.0], [result.y[0]], "s", color="black", label="exit")[0]]
    if result.deploy is not None:
        d = result.deploy
        markers.append(ax.plot([d.z], [d.x], [d.y], "o", color="black", label="deploy")[0])
    if result.landing is not None:
        land = result.landing
        markers.append(ax.plot([land.z], [land.x], [result.y[-1]], "v", color="black", label="landing")[0])
    ax.set_xlabel("cross-range z [m]")
    ax.set_ylabel("along track x [m]")
    ax.set_zlabel("altitude y [m]")  # type: ignore[union-attr]  # a 3D Axes, checked above
    ax.set_title(f"Trajectory in 3D: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": [line], "markers": markers}


@draws(JumpResult)
def plot_drift(result: JumpResult, ax: Axes | None = None) -> dict[str, Any]:
    """Altitude against horizontal distance from the exit point, and against x and z."""
    ax = get_axes(ax)
    lines = [
        ax.plot(np.hypot(result.x, result.z), result.y, label="distance from exit")[0],
        ax.plot(result.x, result.y, "--", label="along track x")[0],
        ax.plot(result.z, result.y, ":", label="cross-range z")[0],
    ]
    markers = []
    if result.deploy is not None:
        markers.append(ax.axhline(result.deploy.y, color="grey", linestyle="--", linewidth=0.8, label="deploy"))
    ax.set_xlabel("horizontal position [m]")
    ax.set_ylabel("altitude y [m]")
    ax.set_title(f"Drift: {result.jump.name}")
    ax.legend()
    return {"ax": ax, "lines": lines, "markers": markers}


#: The report's figures, written by :func:`save_figures` for every result, by file stem.
FIGURES = dict(zip(REPORT_STEMS, (plot_trajectory, plot_position, plot_velocity), strict=True))
#: The drift figures, written when the jump has wind or cross-range motion.
WIND_FIGURES = dict(zip(WIND_STEMS, (plot_ground_track, plot_trajectory_3d, plot_drift), strict=True))


@draws(JumpResult)
def figures_for(result: JumpResult) -> dict[str, Any]:
    """The figures that apply to `result`, by file stem."""
    plots = dict(FIGURES)
    # the report's single model smears the opening over an element: nothing to draw
    if result.deploy is not None and result.solver.plan == "phases":
        plots[OPENING_STEM] = plot_opening
    if result.jump.has_wind or bool(np.any(result.z != 0.0)):
        plots.update(WIND_FIGURES)
    return plots


@draws(JumpResult)
def save_figures(
    result: JumpResult, folder: str | Path, fmt: str = "png", dpi: int = DPI, option: str = "folder"
) -> list[Path]:
    """Write the figures of :func:`figures_for` to `folder` (made if missing) and return their paths.

    A refused folder or write names `option` (:func:`~paratrooper.plotting.files.write_figures`).
    """
    from paratrooper.scenario.jump import jump_inputs

    draws = {stem: functools.partial(plot, result) for stem, plot in figures_for(result).items()}
    return write_figures(draws, folder, fmt, dpi, option, inputs=jump_inputs(result.jump))


def _nominal_wind(result: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Wind of the nominal jump (every varied parameter at its centre) at the ground and the exit altitude."""
    from paratrooper.planning.dispersion import make_jump

    centres = {k: d.center for k, d in result.uncertainty.items()}
    if "wind_speed" in centres:  # the heading is not kept, so a polar wind is not drawn: the base wind is
        centres = {k: v for k, v in centres.items() if k not in ("wind_speed", "wind_direction")}
    try:
        jump = make_jump(result.base, centres)
    except ParameterError:
        return None
    if not jump.has_wind:
        return None
    from paratrooper.physics.wind import wind_at

    heights = np.array([jump.ground_elevation, jump.exit.altitude])
    wx, wz = wind_at(jump, heights)
    return heights, wx, wz


@draws(DispersionResult)
def plot_footprint(result: Any, ax: Axes | None = None, target: tuple[float, float] | None = None) -> dict[str, Any]:
    """The landing points on the ground (top view, as :func:`plot_ground_track`) with their statistics.

    Draws the landings, the 1σ, 2σ and 3σ ellipses, the CEP50 and CEP95
    circles about the mean point, the mean point, the exit point, the
    `target` and the nominal wind at the ground and at the exit altitude.
    """
    from matplotlib.patches import Circle, Ellipse

    ax = get_axes(ax, None)  # labels of the target and the ellipses may reach past the axes
    stats = result.statistics(target)
    ok = result.ok
    x, z = result.outputs["landing_x"][ok], result.outputs["landing_z"][ok]
    scatter = ax.scatter(z, x, s=8, alpha=0.5, label=f"landings ({ok.sum()} of {result.status.size})")
    markers = [_mark(ax, 0.0, 0.0, "exit", "s")]
    patches = []
    land = stats.get("landing")
    if land is not None:
        mz, mx = land["mean"]["z"], land["mean"]["x"]
        markers.append(_mark(ax, mz, mx, "mean point", "P"))
        for e, style in zip(land["ellipses"], ("-", "--", ":"), strict=True):
            # matplotlib measures the angle from the horizontal (z) axis; ours is from x toward z
            patch = Ellipse(
                (mz, mx),
                2 * e["semi_minor"],
                2 * e["semi_major"],
                angle=-e["angle"],
                fill=False,
                linestyle=style,
                color="tab:red",
                label=f"{e['sigma']:.0f}σ ellipse",
            )
            patches.append(ax.add_patch(patch))
        for key, color in (("cep50", "tab:green"), ("cep95", "tab:olive")):
            circle = Circle((mz, mx), land[key], fill=False, color=color, label=f"{key.upper()} {land[key]:.0f} m")
            patches.append(ax.add_patch(circle))
    if target is not None:
        markers.append(_mark(ax, target[1], target[0], "target", "X"))
    arrows = None
    wind = _nominal_wind(result)
    if wind is not None and land is not None:
        heights, wx, wz = wind
        if np.allclose(wx, wx[0]) and np.allclose(wz, wz[0]):  # one arrow for a uniform wind
            heights, wx, wz = heights[:1], wx[:1], wz[:1]
        extent = max(float(np.ptp(z)) if z.size else 0.0, float(np.ptp(x)) if x.size else 0.0, 50.0)
        colors = ["tab:blue", "tab:cyan"][: wz.size]
        arrows, scale = _wind_quiver(ax, np.full(wz.size, mz), np.full(wz.size, mx), wz, wx, 0.2 * extent, color=colors)
        for h, u, w in zip(heights, wz, wx, strict=True):
            where = "at every height" if wz.size == 1 else f"at {h:.0f} m"
            ax.annotate(
                f"wind {np.hypot(u, w):.1f} m/s {where}",
                (mz + u / scale, mx + w / scale),
                fontsize=8,
                color="tab:blue",
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("cross-range z (right of track) [m]")
    ax.set_ylabel("along track x [m]")
    ax.set_title(f"Landing footprint: {result.base.name}")
    ax.legend(fontsize=8, loc="best")
    return {"ax": ax, "scatter": scatter, "markers": markers, "patches": patches, "wind": arrows, "statistics": stats}


#: A relative spread below this is the solvers' noise, not a spread of the samples.
NO_SPREAD = 1e-6


@draws(DispersionResult)
def plot_histograms(result: Any, axes: Sequence[Axes] | None = None) -> dict[str, Any]:
    """Histograms of the landing speed and the opening peak (in g) of the samples that landed."""
    if axes is None:
        figure = new_figure(figsize=(6.4, 3.2), layout="constrained")
        axes = figure.subplots(1, 2)
    else:
        # one Axes gave "zip() argument 2 is longer than argument 1", and an int "object of type 'int' has no len()"
        axes = check_axes_pair(axes, "landing speed, opening peak")
    ok = result.ok
    drawn: dict[str, Any] = {"axes": list(axes)}
    for ax, key, label in zip(
        axes,
        ("landing_speed", "peak_drag_g"),
        ("landing speed [m/s]", "opening peak [g]"),
        strict=True,
    ):
        values = result.outputs[key][ok]
        values = values[np.isfinite(values)]
        middle = float(np.median(values)) if values.size else 0.0
        if values.size and np.ptp(values) <= NO_SPREAD * max(1.0, abs(middle)):
            # one bar, not bins of solver noise (an instant opening's 50 g, say)
            half = 1e-3 * max(1.0, abs(middle))
            drawn[key] = ax.hist(values, bins=1, range=(middle - half, middle + half))
            ax.set_title(f"no spread: all {middle:.4g}", fontsize="small")
        else:
            drawn[key] = ax.hist(values, bins=max(5, min(40, int(np.sqrt(values.size)) + 1)))
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
    return drawn


@draws(DispersionResult)
def footprint_figure(result: Any, target: tuple[float, float] | None = None) -> Figure:
    """The footprint with the two histograms under it, as one figure."""
    figure = new_figure(figsize=(7.5, 9.0), layout="constrained")
    grid = figure.add_gridspec(3, 2)
    plot_footprint(result, figure.add_subplot(grid[:2, :]), target)
    plot_histograms(result, [figure.add_subplot(grid[2, 0]), figure.add_subplot(grid[2, 1])])
    return figure
