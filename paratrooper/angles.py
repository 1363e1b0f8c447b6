"""Angles on the compass: the one rule that brings a direction into its range.

A true track, a bearing, a wind's direction and a heading of the canopy are
given in ``[0, 360)`` degrees; a difference of two of them, a turn, and a
longitude in ``[-180, 180)``. Python's ``x % 360.0`` alone gives 360.0 for
a tiny negative ``x`` (``-1e-17 % 360.0 == 360.0``), a direction printed
as 360° and refused as a heading: these functions never do.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from paratrooper.errors import ParameterError

__all__ = ["TRACK_TOLERANCE", "check_frame", "compass", "same_track", "side_of_track", "signed"]

#: How far apart two true tracks may be and still be one [deg]: the hundredth a file's header gives
#: (a 0.005° turn moves a 10-m/s wind 0.9 mm/s).
TRACK_TOLERANCE = 0.005


def compass(degrees: Any) -> Any:
    """`degrees` in ``[0, 360)`` [deg]: a float for a number, an array for an array."""
    if np.ndim(degrees) == 0:
        out = float(degrees) % 360.0
        return 0.0 if out == 360.0 else out
    out = np.asarray(degrees, dtype=float) % 360.0
    return np.where(out == 360.0, 0.0, out)


def shown_heading(degrees: float, digits: int = 1) -> float:
    """A direction [deg] as a report shows it, to `digits` decimals in ``[0, 360)``: 359.97 is 0.0, not 360.0."""
    return float(compass(round(float(compass(degrees)), digits) + 0.0))


def signed(degrees: Any) -> Any:
    """`degrees` in ``[-180, 180)`` [deg]: a turn, a difference of directions, a longitude."""
    return compass(np.asarray(degrees, dtype=float) + 180.0) - 180.0


def same_track(a: float, b: float) -> bool:
    """Whether the true tracks `a` and `b` [deg] are one, within :data:`TRACK_TOLERANCE` (across north too)."""
    return abs(float(signed(a - b))) <= TRACK_TOLERANCE


def side_of_track(degrees: float) -> str:
    """A direction from the track [deg, +z (right) positive] in words: ``"at 59.9 deg left of track"``.

    A direction left of the track was printed as ``-59.9 deg right of track``.
    """
    turn = float(signed(degrees))
    if abs(turn) < 0.05:
        return "along the track"
    if abs(turn) > 179.95:
        return "back along the track"
    return f"at {abs(turn):.1f} deg {'right' if turn > 0 else 'left'} of track"


def check_frame(heading: float, own: float, winds: str) -> None:
    """Refuse a true track `heading` [deg] other than `own`, the one the `winds` are along and across.

    The one rule of a scenario's winds under a typed ``--heading`` and of a
    jump's under :func:`~paratrooper.planning.plan.plan_drop`'s: flown on
    another track, they would turn with the aircraft.

    Raises
    ------
    ParameterError
        ``"heading"``.
    """
    if not same_track(heading, own):
        raise ParameterError(
            "heading",
            f"would turn {winds}, which are along and across its own heading {own:g}°, with the "
            "aircraft: leave the heading out, or give the winds on the map (a speed,direction wind table)",
        )
