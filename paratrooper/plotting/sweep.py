"""A plan for every forecast time: the release point and the stick's worst probability against time."""

from __future__ import annotations

from typing import Any


def plot_sweep(sweep: Any, axes: Any = None) -> dict[str, Any]:
    """The release point (its distance and bearing from the target) and the worst jumper's probability against time.

    Parameters
    ----------
    sweep : PlanSweep
        The sweep (:func:`paratrooper.planning.plan.plan_sweep`).
    axes : sequence of two matplotlib Axes, optional
        Where to draw the release point and the probability; a new figure
        of two panels sharing the time axis if None.

    Returns
    -------
    dict
        ``axes`` (the two), ``distance``, ``bearing`` and ``probability``
        (the lines drawn; ``probability`` None without probabilities).
    """
    import matplotlib.dates as mdates

    from paratrooper.planning.plan import PlanSweep
    from paratrooper.plotting.axes import check_axes_pair, new_figure
    from paratrooper.validation import check_kind
    from paratrooper.weather.interpolate import utc_datetime

    check_kind(sweep, PlanSweep, "sweep", "a PlanSweep (plan_sweep)")
    if axes is not None:
        axes = check_axes_pair(axes, "release point, probability")
    if axes is None:
        axes = new_figure(figsize=(8.0, 6.0), layout="constrained").subplots(2, 1, sharex=True)
    top, bottom = axes
    rows = sweep.rows()
    times = [utc_datetime(r["time"]) for r in rows]
    distance = top.plot(times, [r["carp"]["distance"] for r in rows], "o-", color="tab:red", label="distance")[0]
    top.set_ylabel("CARP from the target [m]")
    twin = top.twinx()
    bearing = twin.plot(times, [r["carp"]["bearing"] for r in rows], "s--", color="tab:purple", label="bearing")[0]
    twin.set_ylabel("bearing from the target [deg true]")
    top.legend(handles=[distance, bearing], loc="best")
    top.set_title("release point (CARP) at each forecast time")
    probability = None
    values = [r["probability"] for r in rows]
    if any(v is not None for v in values):
        probability = bottom.plot(times, [float("nan") if v is None else v for v in values], "o-", color="tab:green")[0]
        bottom.set_ylim(-0.02, 1.02)
    bottom.set_ylabel("P(in drop zone), worst jumper")
    bottom.set_xlabel("time [UTC]")
    bottom.xaxis.set_major_formatter(mdates.DateFormatter("%d %H:%M"))
    bottom.grid(True, alpha=0.3)
    top.grid(True, alpha=0.3)
    return {"axes": (top, bottom), "distance": distance, "bearing": bearing, "probability": probability}


def sweep_figure(sweep: Any) -> Any:
    """A new figure of :func:`plot_sweep`."""
    return plot_sweep(sweep)["axes"][0].figure
