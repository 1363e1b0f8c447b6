#!/usr/bin/env python3
"""Benchmark: a ``fast`` sample's ``apm`` CPU on today's grid settings and on the grid's settings before, paired.

In one process, for three of the load's jumps under the example sounding
(``examples/windy.toml`` from 4000 m: a belly jumper of 85 kg pulled at
1000 m, a tandem pair of 180 kg at 1500 m, a hop-and-pop from 1500 m
pulled at 1200 m; each sample's opening moved by up to 50 m and its wind
scaled by a normal factor of spread 0.15, seed 2), every sample is
simulated with both settings one right after the other, each warm-started
from its own settings' nominal jump, so that the machine's drift from
hour to hour (the neighbours on its cores) falls on both alike. The
settings compared are ``fast`` and ``fast`` with the grid as it was laid
out before (``row_stretch`` 0, ``settled_after`` 2, ``settled_growth`` 3,
the vector law's open growth 1.6). Printed for each jump: the mean ``apm``
CPU a sample [ms] (``resource.getrusage`` of the children), the median of
the pairs' differences, the Python side's CPU and the grid points.

This is a benchmark, not a test: it asserts nothing about the times.

Usage::

    python scripts/benchmark_fast_grid.py [--samples 40]
"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from machine import conditions  # noqa: E402

from paratrooper.gekko.settings import FAST  # noqa: E402
from paratrooper.gekko.simulation import simulate, warm_starts  # noqa: E402
from paratrooper.planning.dispersion import samples  # noqa: E402
from paratrooper.planning.uncertainty import Normal, Uniform  # noqa: E402
from paratrooper.scenario.file import load_jump  # noqa: E402

#: ``fast`` with its grid laid out as before the rows' points could take a grid point's place
#: (also ``scripts/fast_grid_checks.py``'s "before").
BEFORE = dataclasses.replace(
    FAST,
    row_stretch=0.0,
    settled_after=2.0,
    settled_growth=3.0,
    uniform_wind=dataclasses.replace(FAST.uniform_wind, open_growth=1.6),
)
VARIANTS = {"before": BEFORE, "now": FAST}
JUMPS = {
    "belly, 1000 m": {"deploy_altitude": 1000.0, "mass": 85.0},
    "tandem, 1500 m": {"deploy_altitude": 1500.0, "mass": 180.0},
    "hop-and-pop, 1500 to 1200 m": {"altitude": 1500.0, "deploy_altitude": 1200.0, "mass": 85.0},
}


def cpu() -> tuple[float, float]:
    """CPU seconds of the ``apm`` children waited for, and of this process."""
    kids, own = resource.getrusage(resource.RUSAGE_CHILDREN), resource.getrusage(resource.RUSAGE_SELF)
    return kids.ru_utime + kids.ru_stime, own.ru_utime + own.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=40)
    args = parser.parse_args()
    base = load_jump(ROOT / "examples" / "windy.toml", altitude=4000.0, numerics={"fidelity": "fast"})
    vary = {"wind_scale": Normal(1.0, 0.15), "deploy_offset": Uniform(-50.0, 50.0)}
    print(f"before: {conditions()}; {args.samples} samples a jump\n")
    print(
        "| jump | `apm` before [ms] | now [ms] | paired difference (median) [ms] | Python before / now [ms] | points before / now |"
    )
    print("|---|---:|---:|---:|---:|---:|")
    for name, changes in JUMPS.items():
        jump = dataclasses.replace(base, **changes)
        drawn = [s for s in samples(jump, vary, args.samples, np.random.default_rng(2)) if s.jump is not None]
        warm = {v: warm_starts(drawn[0].jump, s) for v, s in VARIANTS.items()}
        apm: dict[str, list[float]] = {v: [] for v in VARIANTS}
        own: dict[str, list[float]] = {v: [] for v in VARIANTS}
        points = dict.fromkeys(VARIANTS, 0)
        for sample in drawn:
            for v, settings in VARIANTS.items():
                a0, p0 = cpu()
                points[v] += simulate(sample.jump, settings, warm=warm[v]).solver.grid_points
                a1, p1 = cpu()
                apm[v].append(a1 - a0)
                own[v].append(p1 - p0)
        n = len(drawn)
        diff = statistics.median(b - a for a, b in zip(apm["before"], apm["now"], strict=True))
        print(
            f"| {name} | {1e3 * statistics.mean(apm['before']):.1f} | {1e3 * statistics.mean(apm['now']):.1f} "
            f"| {1e3 * diff:+.1f} | {1e3 * statistics.mean(own['before']):.1f} / {1e3 * statistics.mean(own['now']):.1f} "
            f"| {points['before'] / n:.1f} / {points['now'] / n:.1f} |",
            flush=True,
        )
    print(f"\nafter: {conditions()}")


if __name__ == "__main__":
    main()
