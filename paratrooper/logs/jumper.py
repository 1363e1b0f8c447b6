"""A jumper's drag from many jumps: its mean, its jump-to-jump spread, and how well it predicts a jump not used.

One free fall's fit gives ``C_D·S/m`` to a fraction of a per cent, for
that jump; the next jump of the same jumper differs by more (body position,
equipment, the day's air against the standard atmosphere: 3.8 % over five
jumps of one jumper). What a planner needs is the jumper's drag with that
spread: :func:`jumper_drag` takes the fits of several logs, keeps the
adequate ones (:func:`paratrooper.logs.fit.adequacy`), and gives their mean
and sample standard deviation

.. math:: \\bar k = \\frac1n\\sum k_j, \\qquad s = \\sqrt{\\frac{1}{n-1}\\sum (k_j - \\bar k)^2},

the distribution a dispersion draws ``freefall_drag_area = k·m`` from
(:meth:`JumperDrag.uncertainty`).

The predictive check
--------------------
Each adequate jump in turn is left out: the mean drag of the others flies
its free fall again (:func:`paratrooper.logs.fit.predict_freefall`, from its
own fitted exit state in its own fitted wind), and the prediction is
compared with its log: the free-fall time to the altitude of the fit's last
fix, and the RMS of the vertical speed over its fixes. This is the error a
planner makes using the jumper's drag for a jump to come.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.logs.fit import FitResult, predict_freefall, time_to_altitude
from paratrooper.validation import check_limited, check_sequence, check_switch, shown

__all__ = ["MIN_JUMPS", "JumperDrag", "LeftOut", "jumper_drag"]

#: Fewest adequate jumps of which a spread is given.
MIN_JUMPS = 2


@dataclass(frozen=True)
class LeftOut:
    """One jump predicted from the others' mean drag.

    Attributes
    ----------
    name : str
        The jump (its log).
    drag_area_per_mass : float
        The others' mean ``C_D·S/m`` [m²/kg].
    freefall_time : float
        The logged time from the fit's first to its last fix [s].
    end_altitude : float
        The logged altitude of the fit's last fix, which the prediction must come down to [m].
    freefall_time_error : float or None
        Predicted minus logged time to the altitude of the last fix [s] (None if never reached).
    vertical_speed_rms : float
        RMS of predicted minus logged vertical speed over the fixes [m/s].
    vertical_speed_end : float
        Predicted minus logged vertical speed at the last fix [m/s].
    """

    name: str
    drag_area_per_mass: float
    freefall_time: float
    end_altitude: float
    freefall_time_error: float | None
    vertical_speed_rms: float
    vertical_speed_end: float

    def to_dict(self) -> dict[str, Any]:
        """Plain values."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class JumperDrag:
    """A jumper's drag area per unit mass over several jumps.

    Attributes
    ----------
    names : tuple of str
        The jumps used (adequate fits), in order.
    values : tuple of float
        Their ``C_D·S/m`` [m²/kg].
    left_aside : tuple of (str, str)
        Jumps not used, with why (their fit's reasons, or what kept it from being fitted).
    mean, spread : float
        Mean and sample standard deviation (``n − 1``) of `values` [m²/kg].
    mass : float or None
        The mass given [kg], for the drag area ``C_D·S``.
    left_out : tuple of LeftOut
        The predictive check, one per jump used.
    """

    names: tuple[str, ...]
    values: tuple[float, ...]
    left_aside: tuple[tuple[str, str], ...]
    mean: float
    spread: float
    mass: float | None
    left_out: tuple[LeftOut, ...]

    @property
    def relative_spread(self) -> float:
        """`spread` over `mean` [-]."""
        return self.spread / self.mean

    def uncertainty(self, mass: float) -> dict[str, Any]:
        """The ``[uncertainty]`` entry of a scenario: ``freefall_drag_area`` as a normal of mean ``k̄·m``, deviation ``s·m`` [m²].

        Truncated at zero (a drag area is positive): at a spread of a few per cent the truncation keeps
        all of the distribution.

        Raises
        ------
        ParameterError
            Naming ``mass`` if it is no jumper's mass [kg].
        """
        mass = check_limited("mass", mass)
        return {
            "freefall_drag_area": {
                "distribution": "normal",
                "mean": self.mean * mass,
                "std": self.spread * mass,
                "low": 0.0,
                "high": self.mean * mass + 10.0 * self.spread * mass + 1e-9,
            }
        }

    def to_dict(self) -> dict[str, Any]:
        """Plain values: the ``jumper`` of ``paratrooper fit LOG1 LOG2 ... --json``."""
        errors = [j.freefall_time_error for j in self.left_out if j.freefall_time_error is not None]
        return {
            "jumps": list(self.names),
            "drag_area_per_mass": list(self.values),
            "left_aside": [{"log": n, "why": w} for n, w in self.left_aside],
            "mean": self.mean,
            "spread": self.spread,
            "relative_spread": self.relative_spread,
            "mass": self.mass,
            "drag_area": None
            if self.mass is None
            else {"mean": self.mean * self.mass, "spread": self.spread * self.mass},
            "leave_one_out": [j.to_dict() for j in self.left_out],
            "leave_one_out_rms": {
                "freefall_time": float(np.sqrt(np.mean(np.square(errors)))) if errors else None,
                # None without the check (no jump was left out), as the free-fall time's is
                "vertical_speed": float(np.sqrt(np.mean([j.vertical_speed_rms**2 for j in self.left_out])))
                if self.left_out
                else None,
            },
            "units": {
                "drag_area_per_mass": "m^2/kg",
                "drag_area": "m^2",
                "freefall_time": "s",
                "vertical_speed": "m/s",
            },
        }


def jumper_drag(
    fits: Sequence[FitResult | str],
    names: Sequence[str],
    *,
    mass: float | None = None,
    check: bool = True,
) -> JumperDrag:
    """The jumper's drag from the adequate fits among `fits`, and the leave-one-out predictive check.

    Parameters
    ----------
    fits : sequence of FitResult or str
        One per jump (a list or a tuple): its fit (:func:`~paratrooper.logs.fit.fit_freefall`),
        or why it has none (a message).
    names : sequence of str
        The jumps' names (their logs): a list or a tuple of distinct, non-empty
        strings, as many as `fits`.
    mass : float, optional
        Jumper and equipment [kg].
    check : bool
        Run the predictive check (one simulation a jump; True or False).

    Raises
    ------
    ParameterError
        Naming ``fits``, ``names``, ``mass`` or ``check`` if one is not as
        above, before any simulation; ``fits`` too if fewer than
        :data:`MIN_JUMPS` fits are adequate (the message says why each other
        was left aside).
    SolveError
        If a simulation of the check fails.
    """
    fits = check_sequence("fits", fits, "fits (FitResult) or messages (str), one per jump")
    names = check_sequence("names", names, "names (str), one per fit")
    wrong = next((i for i, f in enumerate(fits) if not isinstance(f, (FitResult, str))), None)
    if wrong is not None:
        raise ParameterError(
            "fits",
            f"item {wrong + 1} must be a FitResult (fit_freefall) or a message (str) saying why the jump has "
            f"none, got {shown(fits[wrong])}",
        )
    wrong = next((i for i, n in enumerate(names) if not isinstance(n, str) or not n.strip()), None)
    if wrong is not None:
        raise ParameterError("names", f"item {wrong + 1} must be a non-empty str, got {shown(names[wrong])}")
    names = tuple(str(n) for n in names)  # numpy's strings as Python's, for the result and its JSON
    seen: set[str] = set()
    for name in names:
        if name in seen:
            # the names tell the jumps apart (the result's names, left_aside and left_out): two alike cannot be
            # (the same log twice, counted twice, would narrow the spread)
            raise ParameterError("names", f"must be distinct: {name!r} is given twice")
        seen.add(name)
    if len(fits) != len(names):
        raise ParameterError("names", f"must be one per fit: {len(names)} names for {len(fits)} fits")
    results = [(i, f) for i, f in enumerate(fits) if isinstance(f, FitResult)]
    for k, (i, fit) in enumerate(results):
        # the same jump's fit twice, counted twice, narrows the spread (to 0 for two alike), as the command line's
        # same log twice would
        same = next((j for j, other in results[:k] if other is fit or other == fit), None)
        if same is not None:
            raise ParameterError(
                "fits", f"item {i + 1} ({names[i]!r}) is item {same + 1} ({names[same]!r}) again: give each jump once"
            )
    gravities = {fit.gravity for _, fit in results}
    if len(gravities) > 1:
        # one jumper's drag, from falls fitted under other gravities, is no one drag
        raise ParameterError(
            "fits", f"must be fitted under one gravity, got {', '.join(f'{g:g}' for g in sorted(gravities))} [m/s²]"
        )
    if mass is not None:
        # the jumper's mass, as a single fit checks it (a negative one gave a negative drag area and spread)
        mass = check_limited("mass", mass)
    check = check_switch("check", check)
    used: list[tuple[str, FitResult]] = []
    aside: list[tuple[str, str]] = []
    for name, fit in zip(names, fits, strict=True):
        if isinstance(fit, str):
            aside.append((name, fit))
        elif not fit.adequate:
            aside.append((name, "the model does not describe its free fall: " + "; ".join(fit.reasons)))
        else:
            used.append((name, fit))
    if len(used) < MIN_JUMPS:
        why = "; ".join(f"{n}: {w}" for n, w in aside) or "no jumps given"
        raise ParameterError(
            "fits", f"a jumper's drag needs at least {MIN_JUMPS} adequate fits, got {len(used)} ({why})"
        )
    values = np.array([f.drag_area_per_mass.value for _, f in used])
    left_out = tuple(_left_out(name, fit, np.delete(values, i)) for i, (name, fit) in enumerate(used)) if check else ()
    return JumperDrag(
        names=tuple(n for n, _ in used),
        values=tuple(float(v) for v in values),
        left_aside=tuple(aside),
        mean=float(np.mean(values)),
        spread=float(np.std(values, ddof=1)),
        mass=mass,
        left_out=left_out,
    )


def _left_out(name: str, fit: FitResult, others: np.ndarray) -> LeftOut:
    k = float(np.mean(others))
    predicted = predict_freefall(fit, k)
    m = fit.measured
    logged = float(m.t[-1] - m.t[0])
    reached = time_to_altitude(predicted, float(m.altitude[-1]))
    error = None if reached is None else reached - float(m.t[0]) - logged
    dv = predicted.vel_down[: m.t.size] - m.vel_down
    return LeftOut(
        name=name,
        drag_area_per_mass=k,
        freefall_time=logged,
        end_altitude=float(m.altitude[-1]),
        freefall_time_error=error,
        vertical_speed_rms=float(math.sqrt(float(np.mean(dv**2)))),
        vertical_speed_end=float(dv[-1]),
    )
