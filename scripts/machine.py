"""The state of the machine beside a benchmark's figures: its load average and how fast GEKKO's ``apm`` runs.

This is a shared, noisy machine: the same ``apm`` run on the same files
takes anything from 28 to 48 ms of CPU at different hours, with the load
average low all the while (what slows it does not show there). A
benchmark's figures can be set beside another run's only when both say how
fast the machine was, so the benchmark scripts print :func:`conditions`
before and after their runs.

The gauge is GEKKO's ``apm`` solving the files of ``scripts/gauge/``,
which neither this package nor GEKKO's Python writes at the time, so that
a change to either cannot move it: the run folder of one solve of the
peer benchmark's ISA jump (``examples/isa.toml``, a sample's canopy
descent from 1500 m to the ground with a free end time, warm-started from
the nominal's restart files ``sim.t0`` and ``sim.dxdt``), as the package
gave it to ``apm`` on 22 December 2026. The figure is the median CPU time
of ``apm`` (``os.wait4`` of each process) over the runs, each on a fresh
copy of the folder: 25 to 28 ms in this machine's fast hours.

Usage::

    python scripts/machine.py [--runs 20]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import tempfile
from pathlib import Path

#: The gauge's run folder, and the name of its model (``descent.apm``, ``descent.csv``, ``descent.info``).
GAUGE = Path(__file__).resolve().parent / "gauge"
MODEL = "descent"


def load_average() -> str:
    """The 1-, 5- and 15-minute load averages, as ``a/b/c``."""
    return "/".join(f"{v:.2f}" for v in os.getloadavg())


def _apm() -> str:
    """The ``apm`` binary that GEKKO ships for Linux on x86-64."""
    import gekko

    return os.path.join(os.path.dirname(os.path.realpath(gekko.__file__)), "bin", "apm")


def apm_gauge(runs: int = 20) -> float:
    """The median CPU time [ms] of ``apm`` solving the gauge's folder, over `runs` runs."""
    binary, times = _apm(), []
    with tempfile.TemporaryDirectory(prefix="paratrooper-gauge-") as tmp:
        run = Path(tmp) / "run"
        for _ in range(runs):
            shutil.rmtree(run, ignore_errors=True)
            shutil.copytree(GAUGE, run, ignore=shutil.ignore_patterns("README.md"))
            process = subprocess.Popen(
                [binary, MODEL], cwd=run, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
            )
            assert process.stdout is not None
            output = process.stdout.read()
            process.stdout.close()
            _, status, usage = os.wait4(process.pid, 0)  # this child's own CPU, which communicate() does not give
            process.returncode = os.waitstatus_to_exitcode(status)
            if b"Successful solution" not in output:
                raise RuntimeError(f"the gauge's apm run failed:\n{output.decode(errors='replace')[-500:]}")
            times.append((usage.ru_utime + usage.ru_stime) * 1e3)
    return statistics.median(times)


def conditions(runs: int = 20) -> str:
    """One line: the load average, the ``apm`` gauge and the number of cores."""
    return (
        f"load average {load_average()}, apm gauge {apm_gauge(runs):.1f} ms (median of {runs}), {os.cpu_count()} cores"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args(argv)
    print(conditions(args.runs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
