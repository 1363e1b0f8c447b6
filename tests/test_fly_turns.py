"""A programme's headings flown the whole turns nearer: the directions are the programme's, the numbers small.

Measured before: ``fly`` of a constant 100000 degrees (within the programme's
range of a thousand turns) failed after 1000 iterations and 40-64 s; 280
degrees, the same direction, flew in a second.
"""

from __future__ import annotations

import math
import warnings

from paratrooper.gekko.guide import Flight, fly
from paratrooper.physics.glide import MC6, RAM_AIR

FLIGHT = Flight.opening(MC6, 300.0, wind_x=2.0)


def test_a_heading_many_turns_round_lands_where_its_direction_does():
    # 100000 = 277 turns + 280 degrees
    wound, plain = fly(FLIGHT, 100000.0).landing, fly(FLIGHT, 280.0).landing
    assert math.hypot(wound.x - plain.x, wound.z - plain.z) < 1e-6


def test_a_ram_air_turn_flies_without_numpy_warnings():
    # DOP853's steps, grown over the steady glide, took trial stages to 1e280 m/s: 7 RuntimeWarnings (overflow,
    # invalid value) in the user's session for a 90-degree turn at a fifth of the canopy's limit
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        landing = fly(Flight.opening(RAM_AIR, 600.0, wind_x=2.0, wind_z=1.0), [[0, 0], [5, 0], [10, 90]]).landing
    assert math.isfinite(landing.x)
