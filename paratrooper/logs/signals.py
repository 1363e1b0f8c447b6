"""Slopes and means of a log's samples over windows of time, on the samples' own times.

The derivatives of a log (the phases' decelerations, a velocity
differentiated from positions or an altitude where the log records none)
are slopes of straight lines fitted over a window of time around each
sample: unbiased on a straight ramp, with the noise of a differenced GNSS
altitude averaged over the window's fixes instead of amplified by one
spacing (a 1-m altitude noise is 5 m/s of vertical speed differenced over
0.2 s).
"""

from __future__ import annotations

import numpy as np

__all__ = ["SMOOTHING", "running_mean", "smoothed_derivative", "smoothing_of", "window_slope"]

#: Half-width of the window of the derivatives' straight-line fits [s].
SMOOTHING = 0.5


def smoothed_derivative(t: np.ndarray, values: np.ndarray, half_width: float = SMOOTHING) -> np.ndarray:
    """Slope of the straight line fitted to `values` over ``[t_i − w, t_i + w]`` at each `t_i`.

    Parameters
    ----------
    t : ndarray
        Increasing times [s].
    values : ndarray
        Samples at those times.
    half_width : float
        Half-width ``w`` of the window [s].

    Returns
    -------
    ndarray
        The slopes [unit of `values` per second]; 0 where a window holds one sample.

    Notes
    -----
    Least squares on each window: ``s = (nΣtv − ΣtΣv)/(nΣt² − (Σt)²)``, from
    running sums (times taken from the first one, and again from the first
    after a step longer than any window, which keeps the sums well
    conditioned for logs of hours and across gaps of a year).
    """
    return window_slope(t, values, half_width, half_width)


def window_slope(t: np.ndarray, values: np.ndarray, before: float, after: float) -> np.ndarray:
    """Slope of the straight line fitted to `values` over ``[t_i − before, t_i + after]`` at each `t_i`.

    A one-sided window (``before = 0``) sees what follows a fix only, so that
    it tells where a change ends without the half-width's delay of a centred one.
    """
    t = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    if t.size == 0:
        return np.zeros(0)
    # the running sums are differenced: taken about the first fix, a latitude's 47° and a log's 1400 s do not
    # swamp the window's own spread (a window of one fix had a slope of 8490 m/s from their round-off). After
    # a step no window spans, the times start again from the fix after it: a year-long recording gap's t² of
    # 1e15 s² swamped a window's 0.1 s², and a fall at 20 m/s had a slope of 0 to 5 m/s.
    starts = np.concatenate([[0], np.flatnonzero(np.diff(t) > before + after) + 1])
    origin = np.repeat(t[starts], np.diff(np.concatenate([starts, [t.size]])))
    tc = t - origin
    vc = v - v[0] if np.isfinite(v[0]) else v
    lo = np.searchsorted(t, t - before, side="left")
    hi = np.searchsorted(t, t + after, side="right")

    def window_sum(x: np.ndarray) -> np.ndarray:
        c = np.concatenate([[0.0], np.cumsum(x)])
        return c[hi] - c[lo]

    n = (hi - lo).astype(float)
    st, sv, stt, stv = window_sum(tc), window_sum(vc), window_sum(tc * tc), window_sum(tc * vc)
    den = n * stt - st * st
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = (n * stv - st * sv) / den
    return np.where((n >= 2) & (den > 1e-12), slope, 0.0)


def spacing(t: np.ndarray) -> float:
    """The usual spacing [s] of fixes at times `t` [s]: their median step, which recording gaps do not move; 0 for
    fewer than two fixes."""
    return float(np.median(np.diff(t))) if t.size > 1 else 0.0


def smoothing_of(t: np.ndarray) -> float:
    """Half-width of the derivatives' windows for fixes at times `t` [s]: :data:`SMOOTHING`, or one median
    spacing if that is longer (a 1-Hz log's window must hold three fixes for a slope)."""
    if t.size < 2:
        return SMOOTHING
    return max(SMOOTHING, 1.01 * spacing(t))


def running_mean(t: np.ndarray, values: np.ndarray, half_width: float) -> np.ndarray:
    """Mean of `values` over ``[t_i − w, t_i + w]`` at each `t_i`, on the fixes' own times."""
    lo = np.searchsorted(t, t - half_width, side="left")
    hi = np.searchsorted(t, t + half_width, side="right")
    c = np.concatenate([[0.0], np.cumsum(values)])
    return (c[hi] - c[lo]) / (hi - lo)
