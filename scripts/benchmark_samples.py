#!/usr/bin/env python3
"""Benchmark: the CPU time of a ``fast`` dispersion sample, of two checkouts side by side.

In one run, for each checkout given (``--checkout``, default this one), a
child process with that checkout first on ``PYTHONPATH`` runs a ``fast``
dispersion of ``--samples`` samples, one worker, seed 1, of:

- the ISA jump (``examples/isa.toml`` with its ``[uncertainty]``);
- ``examples/windy.toml`` (the example sounding, ISA, Knacke's fill) with a
  forecast whose speed may be 15 % off and whose direction 10° off.

The checkouts alternate within each round, so that a drift in the machine's
load affects them alike. The measure is CPU time per sample, of the child
and of its ``apm`` children (``resource.getrusage``): the machine's cores are
shared, and wall time there measures the neighbours too; the share of the
child itself (Python: the model's declaration, the runner, the numbers'
side) is shown apart from ``apm``'s. Each child also
prints the mean landing of its samples, so the two sides can be seen to
compute the same thing. The load average is printed before and after.

This is a benchmark, not a test: it prints a Markdown table and asserts nothing.

Usage::

    python scripts/benchmark_samples.py [--checkout PATH ...] [--samples N] [--rounds R]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

from machine import conditions  # noqa: E402

CHILD = r"""
import json, resource, sys, tomllib
from pathlib import Path
import numpy as np
from paratrooper.planning.dispersion import run_dispersion
from paratrooper.planning.uncertainty import from_table
from paratrooper.scenario.file import load_jump

examples = Path(sys.argv[1])
samples = int(sys.argv[2])
cases = {
    "isa": (examples / "isa.toml", None),
    "windy": (examples / "windy.toml", {"wind_scale": "normal:1:0.15", "wind_turn": "normal:0:10"}),
}
out = {}
for name, (path, table) in cases.items():
    jump = load_jump(path, numerics={"fidelity": "fast"})
    if table is None:
        table = tomllib.loads(path.read_text(encoding="utf-8"))["uncertainty"]
    vary = from_table(table)
    run_dispersion(jump, vary, 1, 1, workers=1)  # warm the imports and caches
    before = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    result = run_dispersion(jump, vary, samples, 1, workers=1)
    after = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    own, apm = (a.ru_utime + a.ru_stime - b.ru_utime - b.ru_stime for a, b in zip(after, before))
    cpu = own + apm
    o = result.outputs
    out[name] = {"cpu": cpu / samples, "own": own / samples, "x": float(np.nanmean(o["landing_x"])), "z": float(np.nanmean(o["landing_z"])), "peak": float(np.nanmean(o["peak_force"]))}
print(json.dumps(out))
"""


def run(checkout: Path, samples: int) -> dict[str, dict[str, float]]:
    """One child's measurements in `checkout`."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(ROOT / "examples"), str(samples)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        cwd=checkout,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkout", type=Path, action="append", help="a checkout to time (repeat; default this one)")
    parser.add_argument("--samples", type=int, default=20)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    checkouts = [p.resolve() for p in (args.checkout or [ROOT])]
    print(f"before: {conditions()}\n")
    times: dict[tuple[str, str], list[float]] = {}
    python: dict[tuple[str, str], list[float]] = {}
    landings: dict[tuple[str, str], tuple[float, float, float]] = {}
    for _ in range(args.rounds):
        for checkout in checkouts:
            for case, value in run(checkout, args.samples).items():
                times.setdefault((str(checkout), case), []).append(value["cpu"])
                python.setdefault((str(checkout), case), []).append(value["own"])
                landings[(str(checkout), case)] = (value["x"], value["z"], value["peak"])
    print(f"CPU time per `fast` sample, median of {args.rounds} rounds of {args.samples} samples, one worker:\n")
    print(
        "| checkout | case | CPU per sample [ms] | of which Python [ms] | rounds [ms] "
        "| mean landing x, z [m] | mean peak force [N] |"
    )
    print("|---|---|---:|---:|---|---|---:|")
    for (checkout, case), values in times.items():
        x, z, peak = landings[(checkout, case)]
        rounds = ", ".join(f"{1e3 * v:.1f}" for v in values)
        own = 1e3 * statistics.median(python[(checkout, case)])
        print(
            f"| {checkout} | {case} | {1e3 * statistics.median(values):.1f} | {own:.1f} | {rounds} "
            f"| {x:.3f}, {z:.3f} | {peak:.2f} |"
        )
    print(f"\nafter: {conditions()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
