#!/usr/bin/env python3
"""Where a sample's time goes on the ISA jump, and what each speed-up bought.

Two parts, on the benchmark's ISA jump (``scripts/benchmark_peers.py``) with
its wind draws, one worker, ``fast`` fidelity:

1. **Profile** of the current code: per sample, the CPU time of Python
   (declaring the GEKKO model, GEKKO writing and reading its files, the
   runner) and of the ``apm`` child processes, split by APMonitor's own
   report into IPOPT and the rest (reading and compiling the model, setting
   up the problem, writing results and restart files); the solves per
   sample, their sizes and IPOPT iterations.
2. **Ideas**, cumulatively, in one run with the variants alternated in each
   round: each one is switched off again by patching the package's
   internals here (this script only measures; it changes nothing on disk).

CPU time (of the process and its children, ``resource.getrusage``) is the
measure: the machine's cores are shared, and wall time there measures the
neighbours too.

Usage::

    python scripts/profile_isa_jump.py [--samples N] [--rounds R]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import math
import re
import resource
import statistics
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from benchmark_peers import ISA_JUMP, SEED, UNCERTAINTY  # noqa: E402

import paratrooper.gekko.session as session_module  # noqa: E402
import paratrooper.gekko.settings as settings_module  # noqa: E402
import paratrooper.physics.atmosphere as atmosphere_module  # noqa: E402
import paratrooper.planning.dispersion as dispersion_module  # noqa: E402
from paratrooper import run_dispersion  # noqa: E402
from paratrooper.planning.dispersion import draw  # noqa: E402


def cpu() -> tuple[float, float]:
    """CPU seconds of this process and of its finished children."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, children.ru_utime + children.ru_stime


class ApmLog:
    """Every apm run's wall time and output, through a wrapper on the session's run (this script's process only)."""

    def __init__(self) -> None:
        self.runs: list[tuple[float, str]] = []

    @contextlib.contextmanager
    def recording(self) -> Iterator[None]:
        run = session_module.GekkoSession._run
        log = self

        def timed_run(session) -> None:
            began = time.perf_counter()
            try:
                run(session)
            finally:
                log.runs.append((time.perf_counter() - began, session.output or ""))

        session_module.GekkoSession._run = timed_run  # type: ignore[method-assign]
        try:
            yield
        finally:
            session_module.GekkoSession._run = run  # type: ignore[method-assign]


def number_option(pattern: str, text: str) -> float:
    found = re.search(pattern, text)
    return float(found.group(1)) if found else math.nan


def profile(n: int, level: int) -> None:
    """Print where the CPU time of a sample goes, with the ideas after `level` switched off."""
    log = ApmLog()
    with variant(level):
        run_dispersion(ISA_JUMP, UNCERTAINTY, 2, SEED, workers=1)  # warm the imports
        with log.recording():
            own0, child0 = cpu()
            began = time.perf_counter()
            result = run_dispersion(ISA_JUMP, UNCERTAINTY, n, SEED, workers=1)
            wall = time.perf_counter() - began
            own1, child1 = cpu()
    assert set(result.status) == {"ok"}
    per = len(log.runs) // n  # the warm starts' nominal solves come first: the last n·per are the samples'
    runs = log.runs[len(log.runs) - n * per :]
    ipopt = [number_option(r"Total seconds in IPOPT\s*=\s*([\d.]+)", out) for _, out in runs]
    apm_wall = [w for w, _ in runs]
    iterations = [number_option(r"Number of Iterations\.+:\s+(\d+)", out) for _, out in runs]
    variables = [number_option(r"Total number of variables\.+:\s+(\d+)", out) for _, out in runs]
    apm_cpu = (child1 - child0) / n * 1e3
    share = sum(ipopt) / sum(apm_wall)
    print(f"Profile, {IDEAS[level]}: {n} samples at fast, 1 worker (CPU per sample):\n")
    print("| part | CPU per sample [ms] |")
    print("|---|---:|")
    print(f"| Python (model declaration, GEKKO's files, runner, dispersion) | {(own1 - own0) / n * 1e3:.1f} |")
    print(f"| apm: IPOPT ({100 * share:.0f} % of apm's wall time, applied to its CPU) | {apm_cpu * share:.1f} |")
    print(
        f"| apm: the rest (model parse and compile, set-up, results and restart files) | {apm_cpu * (1 - share):.1f} |"
    )
    print(f"| total | {(own1 - own0 + child1 - child0) / n * 1e3:.1f} |")
    print()
    solves = ", ".join(
        f"{statistics.mean(iterations[k::per]):.1f} iterations on {statistics.mean(variables[k::per]):.0f} variables"
        for k in range(per)
    )
    print(f"- {per} solves per sample, in order: {solves}")
    print(f"- wall time {wall / n * 1e3:.0f} ms per sample on this shared machine")
    print()


#: The speed-ups, in the order they were made; each variant switches off the ones after it.
IDEAS = (
    "before: ISA spline, IPOPT defaults, fixed-time pieces, cold starts",
    "+ the exact ISA law in GEKKO instead of the spline",
    "+ IPOPT: MA27, limited-memory Hessian",
    "+ free end time at the events, grids for it",
    "+ warm starts, layer law for the scalar densities",
    "+ the air's frame: two dimensions in a uniform wind",
)


@contextlib.contextmanager
def variant(level: int) -> Iterator[None]:
    """The package with the ideas after `level` switched off."""
    standard = atmosphere_module.StandardAtmosphere
    saved = (standard.declare, standard.density, settings_module.SETTINGS["fast"], dispersion_module._with_nominal)

    def spline(self, m, y, *, span, guess=None, layers=None):
        heights, densities = atmosphere_module.density_table(span[0], span[1], atmosphere_module.SPLINE_SPACING)
        rho = m.Var(value=float(densities[-1]) if guess is None else guess)
        m.cspline(y, rho, heights, densities, bound_x=False)
        return rho

    fast = settings_module.FAST
    try:
        if level < 1:
            standard.declare = spline
        if level < 2:
            fast = dataclasses.replace(fast, solver_options=())
        if level < 3:
            fast = dataclasses.replace(fast, free_end=False)
        if level < 4:
            dispersion_module._with_nominal = lambda stream: stream
            standard.density = lambda self, altitude: atmosphere_module.isa_density(altitude)
        if level < 5:
            fast = dataclasses.replace(fast, air_frame=False)
        settings_module.SETTINGS["fast"] = fast
        yield
    finally:
        standard.declare, standard.density, settings_module.SETTINGS["fast"], dispersion_module._with_nominal = saved


def ideas(n: int, rounds: int) -> None:
    winds = draw(UNCERTAINTY, n, np.random.default_rng(SEED))
    first = dataclasses.replace(ISA_JUMP, wind_x=float(winds["wind_x"][0]), wind_z=float(winds["wind_z"][0]))
    sys.path.insert(0, str(ROOT / "tests"))
    from reference import reference_jump

    t_ref, s_ref = reference_jump(first)["landing"]
    times: dict[int, list[float]] = {level: [] for level in range(len(IDEAS))}
    landing: dict[int, tuple[float, float]] = {}
    for r in range(rounds):
        for level in range(len(IDEAS)):
            with variant(level):
                own0, child0 = cpu()
                result = run_dispersion(ISA_JUMP, UNCERTAINTY, n, SEED, workers=1)
                own1, child1 = cpu()
            times[level].append((own1 - own0 + child1 - child0) / n)
            out = result.outputs
            landing[level] = (
                abs(out["landing_t"][0] - t_ref),
                math.hypot(out["landing_x"][0] - s_ref[0], out["landing_z"][0] - s_ref[2]),
            )
            print(f"round {r + 1}, {IDEAS[level]}: {1e3 * times[level][-1]:.0f} ms", file=sys.stderr)
    print(f"The ideas, cumulatively: {n} samples, {rounds} rounds alternating the variants, 1 worker:\n")
    print("| variant | CPU per sample [ms] | samples/s per core | first sample against scipy: time [s], point [m] |")
    print("|---|---:|---:|---|")
    for level, name in enumerate(IDEAS):
        median = statistics.median(times[level])
        dt, dx = landing[level]
        print(f"| {name} | {1e3 * median:.0f} | {1 / median:.2f} | {dt:.1e}, {dx:.1e} |")
    print()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=40)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args(argv)
    profile(args.samples, 0)
    profile(args.samples, len(IDEAS) - 1)
    ideas(args.samples, args.rounds)
    return 0


if __name__ == "__main__":
    sys.exit(main())
