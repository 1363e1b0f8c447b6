"""Under a wind profile, the landing ``guide`` promises is where its programme lands.

A power or log profile's wind changes fastest near the ground, as ``1/h``.
Each case opens a canopy at 150 or 300 m under a profile, guides it to a
target, and flies the programme it returns three ways: through the
package's public ``simulate``, through ``fly`` (the guidance's own model at
IMODE 4), and through scipy (tests/reference.py's gliding jump, DOP853 at
rtol 1e-11, the canopy's drag, lift and side force written out from its
trim point, in the profiles and the ICAO density of the reference's own
formulas). Each tolerance is a few times the measured error, far below
what it was: the promised landing was 0.07 to 0.27 m from each."""

from __future__ import annotations

import functools
import math

import pytest

from paratrooper import simulate
from paratrooper.gekko.guide import canopy_flying, fly, guide, jump_flight
from paratrooper.physics.glide import MC6, RAM_AIR

from . import reference
from .test_guide_simulate import _opened

#: Each case costs a guidance and three flights of its programme: 10 to 40 s on one core.
pytestmark = pytest.mark.slow

#: Each case: the jump, the target [m], and the largest distance [m] between two landings of one programme.
#: Measured: 2.2e-4 to 2.6e-4 m for the MC-6 (0.27, 0.12 and 0.27 m before); 6.1e-3 m for the ram-air,
#: whose start at 9 m/s of level flight is hard for the first elements in any wind (0.068 m before).
CASES = {
    "MC-6 at 150 m, log profile": (
        _opened(MC6, 150.0, 5.0, wind_x=-3.0, wind_z=1.0, wind_profile="log"),
        (-80.0, 60.0),
        1e-3,
    ),
    "MC-6, log profile": (
        _opened(MC6, 300.0, 5.0, wind_x=-3.0, wind_z=1.0, wind_profile="log"),
        (-100.0, 150.0),
        1e-3,
    ),
    "MC-6, log profile, ISA, ground at 800 m": (
        _opened(
            MC6,
            300.0,
            5.0,
            wind_x=-3.0,
            wind_z=1.0,
            wind_profile="log",
            atmosphere="isa",
            ground_elevation=800.0,
        ),
        (-100.0, 150.0),
        1e-3,
    ),
    "ram-air, power profile": (
        _opened(RAM_AIR, 300.0, 9.0, wind_x=4.0, wind_z=2.0, wind_profile="power"),
        (300.0, -150.0),
        1e-2,
    ),
}
#: Where the MC-6 opened at 300 m lands from its target [m]: the solve aims by its own grid, and carries
#: the end of its horizon on to the ground along its velocity. Measured 5 and 39 mm (0.12 and 0.27 m on
#: 3-s elements to the ground).
AIM = 0.05


def scipy_landing(jump, programme):
    """scipy's landing ``(t, x, z)`` of the jump's canopy flying `programme` from the exit (its opening).

    tests/reference.py's gliding jump (:func:`~tests.reference.glide_jump`,
    the canopy's forces written out from its trim point), started at the
    exit, in the profile's wind and the jump's density of its own formulas
    (:func:`~tests.reference.wind`).
    """
    canopy = jump.flat["glide_canopy"]
    numbers = (canopy.airspeed, canopy.glide_ratio, canopy.reference_density, canopy.reference_mass)
    start = [0.0, jump.exit.altitude, 0.0, jump.exit.speed, -jump.exit.descent_rate, 0.0]
    t, x, z, *_ = reference.glide_jump(jump, numbers, programme, start=start, samples=2)["landing"]
    return t, x, z


@functools.cache
def flown(case):
    """The guidance of `case` and its programme's landings ``(x, z)``: simulate's, fly's and scipy's."""
    jump, target, _ = CASES[case]
    flight = jump_flight(jump, canopy_flying(simulate(jump, opening_only=True), jump))
    result = guide(flight, target)
    programme = result.programme()
    simulated = simulate(jump.with_(canopy=jump.flat["glide_canopy"].with_(heading_programme=programme))).landing
    by_fly = fly(flight, programme).landing
    _, x, z = scipy_landing(jump, programme)
    return result, {"simulate": (simulated.x, simulated.z), "fly": (by_fly.x, by_fly.z), "scipy": (x, z)}


def _apart(case, other):
    result, landings = flown(case)
    x, z = landings[other]
    return math.hypot(result.landing.x - x, result.landing.z - z)


@pytest.mark.parametrize("other", ["simulate", "scipy"])
@pytest.mark.parametrize("case", list(CASES))
def test_the_promised_landing_is_where_the_programme_lands(case, other):
    assert _apart(case, other) < CASES[case][2]


@pytest.mark.parametrize("case", list(CASES))
def test_fly_lands_the_programme_where_scipy_does(case):
    _, landings = flown(case)
    (x, z), (sx, sz) = landings["fly"], landings["scipy"]
    assert math.hypot(x - sx, z - sz) < CASES[case][2]


@pytest.mark.parametrize("case", [name for name in CASES if name.startswith("MC-6,")])
def test_the_programme_lands_on_the_target(case):
    _, landings = flown(case)
    x, z = landings["scipy"]
    target = CASES[case][1]
    assert math.hypot(x - target[0], z - target[1]) < AIM
