#!/usr/bin/env python3
"""Benchmark: a load of mixed groups against a stick of the same number of samples, side by side.

The load is six groups (belly, freefly, tandem, student, hop-and-pop and a
second belly group) under the example sounding (``examples/windy.toml``: ISA,
Knacke's fill, the vector law), each with its own dispersion of ``--samples``
samples over the wind and the opening height, on a drop zone of 1000 m (in
a smaller one the hop-and-pop group lands too far out to be planned), the
nominal jumps at ``--fidelity`` (default ``fast``; the command line's
default is ``accurate``; the samples are ``fast`` either way); the
peer in the same run is
``plan_drop``'s stick with one dispersion of six times as many samples, the
same work a stick planner does for the same number of simulated jumps. The
runs alternate so that drifts in machine load affect both alike; the wall
time, the CPU time (this process and the ``apm`` processes it waits for) and
the machine's load average are printed.

With ``--checkout PATH`` (repeated), only the load is run, each time in a
child process that imports the package of that checkout (the examples are
this one's), the checkouts alternating over ``--repeats`` rounds; each run
prints its wall and CPU time (its own, and its ``apm`` children's) and a
digest of the plan's JSON, so that two checkouts can be seen to plan the
same load.

This is a benchmark, not a test: it asserts nothing about the times.

Usage::

    python scripts/benchmark_load.py [--samples 200] [--repeats 1] [--workers W] [--fidelity fast]
        [--checkout PATH ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# a child run by --checkout imports the package of the checkout given to it by --package
PACKAGE = sys.argv[sys.argv.index("--package") + 1] if "--package" in sys.argv else str(ROOT)
sys.path.insert(0, PACKAGE)
sys.path.insert(0, str(ROOT / "scripts"))

from machine import conditions  # noqa: E402

from paratrooper.io.geo import GeoPoint  # noqa: E402
from paratrooper.planning.load import Group, Load, plan_load  # noqa: E402
from paratrooper.planning.plan import DropZone, plan_drop  # noqa: E402
from paratrooper.planning.uncertainty import Normal, Uniform  # noqa: E402
from paratrooper.scenario.file import load_jump  # noqa: E402

GROUPS = (
    Group("belly 8-way", "belly", 8, opening_altitude=1000.0),
    Group("freefly 2-way", "freefly", 2, opening_altitude=1000.0),
    Group("tandem", "tandem", 1, opening_altitude=1500.0),
    Group("student", "student", 1, opening_altitude=1500.0),
    Group("hop and pop", "hop-and-pop", 2, opening_altitude=1200.0, exit_altitude=1500.0),
    Group("belly 4-way", "belly", 4, opening_altitude=1000.0),
)


def cpu() -> float:
    """CPU seconds of this process and of the children it has waited for."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def children(checkouts: list[Path], args: argparse.Namespace) -> None:
    """The load in a child process for each checkout, alternating over the rounds, and a table of the runs."""
    print(f"before: {conditions()}; {args.samples} samples a group, nominal jumps at {args.fidelity}\n")
    print("| round | checkout | wall [s] | CPU [s] | of which apm [s] | load average after | plan's JSON (sha256) |")
    print("|---:|---|---:|---:|---:|---:|---|")
    for r in range(args.repeats):
        for checkout in checkouts:
            command = [sys.executable, __file__, "--package", str(checkout), "--samples", str(args.samples)]
            command += ["--fidelity", args.fidelity]
            if args.workers is not None:
                command += ["--workers", str(args.workers)]
            done = subprocess.run(command, capture_output=True, text=True, check=True, cwd=checkout)
            run = json.loads(done.stdout.strip().splitlines()[-1])
            print(
                f"| {r + 1} | {checkout} | {run['wall']:.1f} | {run['cpu']:.1f} | {run['apm']:.1f} "
                f"| {os.getloadavg()[0]:.2f} | {run['plan'][:16]} |"
            )
    print(f"\nafter: {conditions()}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200, help="samples per group (default 200)")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--fidelity", default="fast", help="the nominal jumps' fidelity (default fast)")
    parser.add_argument("--checkout", type=Path, action="append", help="a checkout to time the load of (repeat)")
    parser.add_argument("--package", help=argparse.SUPPRESS)  # a child's checkout, read before the imports
    args = parser.parse_args()
    if args.checkout:
        children([p.resolve() for p in args.checkout], args)
        return

    jump = load_jump(ROOT / "examples" / "windy.toml", altitude=4000.0)
    jump = dataclasses.replace(jump, numerics=dataclasses.replace(jump.numerics, fidelity=args.fidelity))
    target, heading = GeoPoint(45.0, 7.0), 30.0
    # 1000 m: under this sounding the hop-and-pop group's nominal landing is 963 m from the target with the
    # groups at least 5 s apart (756 m when they could leave together), which a smaller zone refuses
    zone = DropZone(radius=1000.0)
    vary = {"wind_scale": Normal(1.0, 0.15), "deploy_offset": Uniform(-50.0, 50.0)}
    load = Load(GROUPS)
    if args.package is not None:  # a child of --checkout: the load once, its times and plan as one JSON line
        from paratrooper.io.files import json_text

        kids = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0, c0, a0 = time.perf_counter(), cpu(), kids.ru_utime + kids.ru_stime
        plan = plan_load(
            jump, load, target, heading, jump_run=heading, drop_zone=zone, uncertainty=vary,
            samples=args.samples, seed=1, workers=args.workers,
        )  # fmt: skip
        wall, used = time.perf_counter() - t0, cpu() - c0
        kids = resource.getrusage(resource.RUSAGE_CHILDREN)
        digest = hashlib.sha256(json_text(plan.to_dict()).encode()).hexdigest()
        apm = kids.ru_utime + kids.ru_stime - a0
        print(json.dumps({"wall": wall, "cpu": used, "apm": apm, "plan": digest}))
        return
    print(f"before: {conditions()}; {args.samples} samples a group")
    for r in range(args.repeats):
        for name in ("load", "stick"):
            t0, c0 = time.perf_counter(), cpu()
            if name == "load":
                plan_load(
                    jump, load, target, heading, jump_run=heading, drop_zone=zone, uncertainty=vary,
                    samples=args.samples, seed=1, workers=args.workers,
                )  # fmt: skip
            else:
                plan_drop(
                    jump, target, heading, jumpers=10, drop_zone=zone, uncertainty=vary,
                    samples=6 * args.samples, seed=1, workers=args.workers,
                )  # fmt: skip
            wall, used = time.perf_counter() - t0, cpu() - c0
            print(f"run {r + 1} {name:>5}: {wall:7.1f} s wall, {used:7.1f} s CPU, load {os.getloadavg()[0]:.2f}")
    print(f"after: {conditions()}")


if __name__ == "__main__":
    main()
