#!/usr/bin/env python3
"""``fast``'s landing points against scipy, and its grid points, for its settings and variants of them.

Each case's landing is integrated once by the tests' own scipy reference
(``tests/reference.py``, its wind the rows read by the test's own code;
``tests/test_weather_use.py`` for the atmosphere table), then simulated at
``fast`` under each variant of its settings: today's, and the grid's
settings as they were before the rows' points could take a grid point's
place (``row_stretch`` 0, ``settled_after`` 2, ``settled_growth`` 3, the
vector law's open growth 1.6; the settling time from the start's distance
to the steady descent is today's in both). Prints a Markdown table: for each variant the largest
landing-point error [m] and the grid points summed over the cases, then
each case's error and points. ``fast``'s bar is 1 mm.

The cases: ``examples/windy.toml`` in constant air (its own pull at
1500 m, veered 15° and scaled 1.2; pulled at 1000 m from 4000 m as the
load's belly groups, scaled 1.0 and 0.8, veered 0° and 20°) and in the
ISA; the tests' whole jumps of ``tests/test_fast.py`` that take under 3 s
in scipy; the tests' jump under an atmosphere table and a wind table of
other rows.

This prints measurements; it asserts nothing.

Usage::

    python scripts/fast_grid_checks.py
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from benchmark_fast_grid import BEFORE  # noqa: E402

from paratrooper import Numerics, simulate  # noqa: E402
from paratrooper.gekko.settings import FAST  # noqa: E402
from paratrooper.physics.wind import WindTable  # noqa: E402
from paratrooper.scenario.file import load_jump  # noqa: E402
from tests import test_atmosphere_table  # noqa: E402
from tests.jumps import day_jump  # noqa: E402
from tests.reference import reference_jump  # noqa: E402
from tests.test_fast import CASES, EXAMPLES, SLOW_CASES, sounding_rows  # noqa: E402
from tests.test_weather_use import base_jump, scipy_landing  # noqa: E402
from tests.test_wind_tables import WHOLE, sounding  # noqa: E402

#: The settings compared.
VARIANTS = {"fast": FAST, "before": BEFORE}


def cases() -> dict[str, tuple[object, tuple[float, float]]]:
    """Each case's jump at ``fast`` and scipy's landing point ``(x, z)`` [m]."""
    out: dict[str, tuple[object, tuple[float, float]]] = {}
    for atmosphere, scale, turn, pull in [
        ("constant", 1.2, -15.0, None),
        ("constant", 1.0, 0.0, 1000.0),
        ("constant", 0.8, 20.0, 1000.0),
        ("isa", 1.0, 0.0, 1000.0),
    ]:
        options: dict[str, object] = {"atmosphere": atmosphere, "wind_scale": scale, "wind_turn": turn}
        if pull is not None:
            options.update(altitude=4000.0, deploy_altitude=pull)
        jump = dataclasses.replace(load_jump(EXAMPLES / "windy.toml", **options), numerics=Numerics("fast"))
        own = dataclasses.replace(jump, wind_table=WindTable(*sounding_rows(EXAMPLES / "sounding.csv", 30.0)))
        _, s = reference_jump(own)["landing"]
        name = f"windy.toml, {atmosphere}, ×{scale}, {turn:+g}°" + ("" if pull is None else f", pull {pull:g} m")
        out[name] = (jump, (s[0], s[2]))
    for name, jump in CASES.items():
        if name in SLOW_CASES and name != "whole-table-isa":
            continue
        _, s = reference_jump(jump)["landing"]
        out[name] = (dataclasses.replace(jump, numerics=Numerics("fast")), (s[0], s[2]))
    table = test_atmosphere_table.table.__wrapped__()
    wind = WindTable((150.0, 900.0, 2000.0, 3300.0, 5000.0), (2.0, 6.0, 4.5, 9.0, 12.0), (0.0, -3.0, 1.0, 2.5, 0.5))
    jump = base_jump(ground=200.0).with_(atmosphere_table=table, wind_table=wind)
    air = (np.asarray(table.altitudes), np.log(table.densities))
    rows = (np.asarray(wind.altitude), np.asarray(wind.wind_x), np.asarray(wind.wind_z))
    out["atmosphere table and wind rows"] = (jump, scipy_landing(jump, air, rows))
    for rows in (20, 50):  # a forecast's levels over 6 km, rough: a grid point at each row crossed
        jump = dataclasses.replace(
            WHOLE, wind_table=sounding(rows, 6000.0), atmosphere="constant", numerics=Numerics("fast")
        )
        _, s = reference_jump(jump)["landing"]
        out[f"a rough table of {rows} rows to 6 km"] = (jump, (s[0], s[2]))
    # a canopy opened at once, level at a wingsuit's 45 m/s, in calm air: the descent far from settled at its start
    calm = {"atmosphere": "constant", "air_density": 1.1, "freefall_drag_area": 0.6, "mass": 85.0}
    jump = day_jump(**calm, altitude=1200.0, aircraft_speed=45.0, deploy_altitude=None, deploy_time=0.0)
    _, s = reference_jump(jump)["landing"]
    out["a canopy opened at once at 45 m/s, level"] = (
        dataclasses.replace(jump, numerics=Numerics("fast")),
        (s[0], s[2]),
    )
    return out


def main() -> None:
    jumps = cases()
    results = {}
    for variant, settings in VARIANTS.items():
        for name, (jump, (x, z)) in jumps.items():
            r = simulate(jump, settings)
            results[variant, name] = (math.hypot(r.landing.x - x, r.landing.z - z), r.solver.grid_points)
    print("| case | " + " | ".join(f"{v}: error [m] / points" for v in VARIANTS) + " |")
    print("|---|" + "---:|" * len(VARIANTS))
    for name in jumps:
        cells = [f"{results[v, name][0]:.1e} / {results[v, name][1]}" for v in VARIANTS]
        print(f"| {name} | " + " | ".join(cells) + " |")
    worst = [
        f"**{max(results[v, n][0] for n in jumps):.1e} / {sum(results[v, n][1] for n in jumps)}**" for v in VARIANTS
    ]
    print("| largest error / all points | " + " | ".join(worst) + " |")


if __name__ == "__main__":
    main()
