"""Footprint statistics of a dispersion: mean point, covariance, ellipses, CEP, spreads.

Notes
-----
The landing points ``p = (x, z)`` of the samples that landed have mean
``μ`` and sample covariance ``Σ`` (``ddof = 1``). The ``kσ`` ellipse is
``(p − μ)ᵀ Σ⁻¹ (p − μ) = k²``: its semi-axes are ``k·sqrt(λ)`` for the
eigenvalues ``λ`` of ``Σ``, and for normally distributed landings it holds a
share ``1 − exp(−k²/2)`` of them (39.3 %, 86.5 %, 98.9 % for k = 1, 2, 3) [1]_.
CEP50 and CEP95 are the radii about the mean point (or the target) that hold
50 % and 95 % of the landings: empirical quantiles of the distances, with no
assumption about the distribution.

References
----------
.. [1] Johnson, R. A., & Wichern, D. W. (2007). Applied Multivariate
   Statistical Analysis, 6th ed., Pearson, section 4.2: the contours of a
   bivariate normal are ellipses, and ``(p − μ)ᵀ Σ⁻¹ (p − μ)`` is χ² with
   2 degrees of freedom, whose distribution function is ``1 − exp(−q/2)``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from paratrooper.planning.uncertainty import DISTRIBUTION_NAMES

#: Statuses of a dispersion's sample: landed under the canopy, invalid inputs, solve failed, not landed
#: within the duration, at the ground before the canopy opened (an impact, not a landing), or at the
#: ground under an open canopy faster than it descends (:attr:`~paratrooper.scenario.results.JumpResult.hard_landing`:
#: opened too low to slow the jumper; not a landing either).
STATUSES = ("ok", "invalid", "failed", "not landed", "no canopy", "hard landing")
#: The ellipses reported, in standard deviations.
SIGMAS = (1, 2, 3)
#: The circular error probable levels reported.
CEP_LEVELS = (0.5, 0.95)


class Landings(Protocol):
    """What the statistics read of a dispersion's result (a :class:`~paratrooper.planning.dispersion.DispersionResult`).

    Written here, below the dispersion, so that the statistics need not import it.
    """

    @property
    def status(self) -> np.ndarray:
        """Each sample's status (``ok`` for one that landed)."""

    @property
    def outputs(self) -> dict[str, np.ndarray]:
        """Each sample's outputs by name (``landing_x``, ``landing_z``, ...)."""

    @property
    def ok(self) -> np.ndarray:
        """Mask of the samples that landed."""


def _spread(values: np.ndarray) -> dict[str, float] | None:
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    p05, p50, p95 = np.quantile(values, [0.05, 0.5, 0.95])
    return {
        "mean": float(values.mean()),
        "std": float(values.std(ddof=1)) if values.size > 1 else 0.0,
        "min": float(values.min()),
        "p05": float(p05),
        "median": float(p50),
        "p95": float(p95),
        "max": float(values.max()),
    }


def ellipse(cov: np.ndarray, k: float) -> dict[str, float]:
    """The kσ ellipse of covariance `cov` over (x, z): semi-axes [m] and the major axis' angle [degrees].

    The angle is from +x (along the track) toward +z (right of it).
    """
    values, vectors = np.linalg.eigh(cov)
    values = np.clip(values, 0.0, None)
    major = vectors[:, 1]
    angle = math.degrees(math.atan2(major[1], major[0]))
    # an axis has no sign: report the angle in (-90, 90]
    angle = angle - 180.0 if angle > 90.0 else angle + 180.0 if angle <= -90.0 else angle
    return {
        "sigma": float(k),
        "semi_major": float(k * math.sqrt(values[1])),
        "semi_minor": float(k * math.sqrt(values[0])),
        "angle": angle,
        "normal_share": 1.0 - math.exp(-(k**2) / 2.0),
    }


def cep(points: np.ndarray, center: np.ndarray) -> dict[str, float]:
    """Radii about `center` holding each of :data:`CEP_LEVELS` of `points` [m]."""
    distance = np.hypot(*(points - center).T)
    return {f"cep{round(100 * p)}": float(np.quantile(distance, p)) for p in CEP_LEVELS}


def check_target(target: Any) -> np.ndarray:
    """A footprint's target ``(x, z)`` [m] as an array, or a ParameterError naming ``target`` (LIMITS' range)."""
    from paratrooper.validation import check_point

    return np.array(check_point("target", target))


def statistics(result: Landings, target: tuple[float, float] | None = None) -> dict[str, Any]:
    """The footprint of `result` as plain values (the JSON layout)."""
    ok = result.ok
    counts = {s: int(np.sum(result.status == s)) for s in STATUSES}
    out: dict[str, Any] = {"samples": int(result.status.size), "counts": counts}
    x, z = result.outputs["landing_x"][ok], result.outputs["landing_z"][ok]
    if x.size == 0:
        out["landing"] = None
        return out
    points = np.column_stack([x, z])
    # Shifted by the first point before averaging: the same mean and covariance,
    # but identical landings give exactly zero spread instead of rounding noise.
    shifted = points - points[0]
    mean = points[0] + shifted.mean(axis=0)
    cov = np.cov(shifted.T, ddof=1) if x.size > 1 else np.zeros((2, 2))
    out["landing"] = {
        "mean": {"x": float(mean[0]), "z": float(mean[1])},
        "covariance": cov.tolist(),
        "ellipses": [ellipse(cov, k) for k in SIGMAS],
        **cep(points, mean),
    }
    for key, name in (
        ("landing_t", "landing_time"),
        ("landing_speed", "landing_speed"),
        ("drift", "drift"),
        ("peak_drag_g", "opening_peak_g"),
        ("peak_force", "opening_peak_force"),
    ):
        out[name] = _spread(result.outputs[key][ok])
    if target is not None:
        center = check_target(target)
        out["target"] = {
            "x": float(center[0]),
            "z": float(center[1]),
            "mean_point_distance": float(np.hypot(*(mean - center))),
            "distance": _spread(np.hypot(*(points - center).T)),
            **cep(points, center),
        }
    return out


def describe(distribution: Any) -> dict[str, Any]:
    """A distribution as plain values."""
    kind = DISTRIBUTION_NAMES[type(distribution)]
    values = {k: (None if isinstance(v, float) and math.isinf(v) else v) for k, v in vars(distribution).items()}
    return {"distribution": kind, **values}


def to_json(result: Any, path: str | Path | None = None, target: tuple[float, float] | None = None) -> str:
    """The statistics, the base jump, the distributions and the seed as strict JSON; written to `path` if given.

    `result` is a :class:`~paratrooper.planning.dispersion.DispersionResult`.

    ``complete`` says whether every requested sample ran (false for a run
    stopped by a signal, whose CSV then holds the samples finished).
    Infinite and missing numbers are ``null`` (:func:`paratrooper.io.files.json_text`).
    """
    from paratrooper.io.files import json_text, write_output
    from paratrooper.scenario.schema import worded

    data = {
        "complete": result.complete,
        "samples_requested": result.requested,
        "statistics": statistics(result, target),
        "seed": result.seed,
        "uncertainty": {k: describe(v) for k, v in result.uncertainty.items()},
        # the duration to the ground as simulate writes it ("ground"): null did not read back as a jump
        "base": worded(result.base.to_dict()),
        "errors": {str(k): v for k, v in sorted(result.errors.items())},
    }
    text = json_text(data)
    if path is not None:
        from paratrooper.scenario.jump import jump_inputs

        write_output(path, lambda f: f.write(text + "\n"), option="path", inputs=jump_inputs(result.base))
    return text
