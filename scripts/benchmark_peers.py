#!/usr/bin/env python3
"""Benchmark against a peer: the ISA jump's landing dispersion with paratrooper and with RocketPy.

The jump (``examples/isa.toml``): exit at 5000 m at 50 m/s, 80 kg, g = 9.81
m/s², the ICAO standard atmosphere, a free-fall drag area C_D·S = 0.5 m², a
7-m canopy with C_D 0.56 opened at once at 1500 m, to the ground, drag along
the air-relative velocity. The dispersion is over a uniform wind, wind_x ~
N(2, 1) and wind_z ~ N(0, 2) [m/s], drawn once from one seeded generator, so
both tools fly the same winds.

In one run, alternating the tools within each round so that drifts in the
load of the machine affect both alike:

1. paratrooper: :func:`paratrooper.run_dispersion` at ``fast`` fidelity with
   one worker thread (and, once per round, with two);
2. RocketPy: one :class:`rocketpy.Flight` per sample, at its default
   integrator settings (see :data:`ROCKETPY_SETTINGS`).

Throughput is reported per core: samples per CPU-second of the process and
of its children (paratrooper's solver ``apm`` runs in child processes), and
also per wall-clock second with one worker. The landing point of the first
``--check`` samples of each tool is compared with the tests' independent
scipy integrator (``tests/reference.py``, DOP853 at rtol 1e-11, density from
ambiance), and so is RocketPy at tight settings on a few samples.

RocketPy is an optional benchmark dependency, never a dependency of the
package::

    python -m pip install "rocketpy==1.13.*"

This is a benchmark, not a test: it prints Markdown and asserts nothing.

Usage::

    python scripts/benchmark_peers.py [--samples N] [--rounds R] [--check K] [--tight T] [--added-mass] [--sounding]

``--sounding`` flies the same jump under ``examples/sounding.csv`` (a table of
seven rows, the wind turning and growing with height, the aircraft's track
030°), dispersed over the forecast's error: its speed scaled by N(1, 0.15)
and its direction veered by N(0, 10°). RocketPy is given the same table,
scaled and veered here from its definition, as ``wind_u``/``wind_v`` arrays
of its custom atmosphere, which it interpolates linearly in altitude.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "scripts"))

from machine import conditions  # noqa: E402

from paratrooper import Jump, Numerics, run_dispersion  # noqa: E402
from paratrooper.planning.dispersion import draw  # noqa: E402
from paratrooper.planning.uncertainty import from_table  # noqa: E402
from paratrooper.scenario.file import load_jump  # noqa: E402

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

#: The ISA jump and its uncertain wind: ``examples/isa.toml``, at fast fidelity.
SCENARIO = ROOT / "examples" / "isa.toml"
ISA_JUMP = load_jump(SCENARIO, numerics={"fidelity": "fast"})
UNCERTAINTY = from_table(tomllib.loads(SCENARIO.read_text(encoding="utf-8"))["uncertainty"])
SEED = 1
#: ``--sounding``: the same jump under the example sounding, flown on a true track of 030°, and a
#: forecast whose speed may be 15 % off and whose direction 10° off (the planning page's example).
SOUNDING = ROOT / "examples" / "sounding.csv"
SOUNDING_UNCERTAINTY = {"wind_scale": "normal:1:0.15", "wind_turn": "normal:0:10"}


def sounding_scenario(folder: Path) -> Path:
    """``examples/isa.toml`` with the sounding as its wind and the forecast's error as its uncertainty, in `folder`."""
    text = SCENARIO.read_text(encoding="utf-8").split("[uncertainty]")[0]
    text += f'wind_table = "{SOUNDING.as_posix()}"\nheading = 30.0\n\n[uncertainty]\n'
    text += "".join(f'{name} = "{value}"\n' for name, value in SOUNDING_UNCERTAINTY.items())
    path = folder / "isa_sounding.toml"
    path.write_text(text, encoding="utf-8")
    return path


def case(sounding: bool, folder: Path) -> tuple[Path, Jump, dict[str, Any]]:
    """The scenario file, the base jump at fast fidelity and the uncertainty of the benchmark's case."""
    if not sounding:
        return SCENARIO, ISA_JUMP, UNCERTAINTY
    path = sounding_scenario(folder)
    return path, load_jump(path, numerics={"fidelity": "fast"}), from_table(SOUNDING_UNCERTAINTY)


#: RocketPy's settings in this benchmark: its defaults, except where the
#: physics must be the same as paratrooper's (constant gravity, no Earth
#: rotation); its default added mass, unless ``--no-added-mass``.
ROCKETPY_SETTINGS = {
    "Flight.rtol": "1e-6 (default)",
    "Flight.atol": "1e-3 for positions and velocities (default)",
    "Flight.ode_solver": "LSODA (default)",
    "Flight.max_time_step": "inf (default)",
    "Flight.time_overshoot": "True (default)",
    "Parachute.sampling_rate": "100 Hz (the usual value; the trigger is checked every 10 ms)",
    "Parachute.lag": "0 s (opens at once, as the jump here)",
    "Parachute added mass": "default: radius from C_D·S with drag_coefficient 1.4, height = radius, porosity 0.0432 "
    "(k_a = 1.000); the free-fall 'parachute' has none",
    "Environment.gravity": "9.81 m/s², constant (default would be Somigliana's formula)",
    "Environment.earth_rotation_vector": "[0, 0, 0] (default has Coriolis terms)",
    "Environment atmosphere": "RocketPy's standard atmosphere (ISO 2533; pressure a spline on 100 points, 0-80 km)",
    "wind": "custom_atmosphere, wind_u = wind_x, wind_v = -wind_z (x east, z south); a table as (altitude, value) "
    "arrays, interpolated linearly",
    "free fall": "a first 'parachute' with C_D·S = 0.5 m² opened at the first trigger check (t = 0)",
}
#: Tight RocketPy settings, to see what its answer is worth when its integrator is not the limit.
TIGHT = {"rtol": 1e-10, "atol": [1e-8] * 13, "sampling_rate": 10000.0}


def icao_table(jump: Jump, spacing: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """ICAO pressure and temperature from ambiance every `spacing` m over the jump, as RocketPy arrays."""
    from ambiance import Atmosphere

    heights = np.arange(jump.ground_elevation - 100.0, jump.exit.altitude + 100.0 + spacing, spacing)
    air = Atmosphere(heights)
    return np.column_stack([heights, air.pressure]), np.column_stack([heights, air.temperature])


def rocketpy_landing(
    jump: Jump,
    *,
    added_mass: bool,
    rtol: float = 1e-6,
    atol: Any = None,
    sampling_rate: float = 100.0,
    table: tuple[np.ndarray, np.ndarray] | None = None,
) -> dict[str, float]:
    """Fly `jump` with RocketPy; its landing in paratrooper's axes and the pull altitude [s, m].

    `table` replaces RocketPy's standard atmosphere by pressure and
    temperature tables (linear in altitude, see :func:`icao_table`).
    """
    from rocketpy import Environment, Flight, Parachute, PointMassRocket

    env = Environment(gravity=jump.gravity, latitude=0.0, longitude=0.0, elevation=jump.ground_elevation)
    # paratrooper: x along the track (east here), y up, z right of the track (south);
    # RocketPy: x east, y north, z up.
    pressure, temperature = table if table is not None else (None, None)
    wind_u: Any = jump.flat["wind_x"] or 0.0
    wind_v: Any = -(jump.flat["wind_z"] or 0.0)
    if jump.flat["wind_table"] is not None:  # the rows, scaled and veered, interpolated linearly by RocketPy
        h, wx, wz = (np.asarray(c, dtype=float) for c in (jump.flat["wind_table"].altitude, *wind_rows(jump)))
        wind_u, wind_v = np.column_stack([h, wx]), np.column_stack([h, -wz])
    env.set_atmospheric_model(
        type="custom_atmosphere", pressure=pressure, temperature=temperature, wind_u=wind_u, wind_v=wind_v
    )
    env.earth_rotation_vector = [0.0, 0.0, 0.0]
    area = jump.flat["freefall_drag_area"]
    rocket = PointMassRocket(
        radius=math.sqrt(area / math.pi),
        mass=jump.jumper.mass,
        center_of_mass_without_motor=0.0,
        power_off_drag=1.0,
        power_on_drag=1.0,
    )
    body = Parachute("free fall", cd_s=area, trigger=lambda p, h, y: True, sampling_rate=sampling_rate, lag=0)
    body.added_mass_coefficient = 0.0  # the jumper's body drags no air along
    cds = jump.flat["canopy_cd"] * math.pi * jump.flat["canopy_diameter"] ** 2 / 4.0
    canopy = Parachute(
        "canopy",
        cd_s=cds,
        trigger=jump.flat["deploy_altitude"] - jump.ground_elevation,
        sampling_rate=sampling_rate,
        lag=0,
    )
    if not added_mass:
        canopy.added_mass_coefficient = 0.0
    rocket.parachutes.extend([body, canopy])
    init = [0.0, 0.0, 0.0, jump.exit.altitude, jump.exit.speed, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    quiet = contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO())
    with warnings.catch_warnings(), quiet[0], quiet[1]:
        warnings.simplefilter("ignore")
        flight = Flight(
            rocket=rocket,
            environment=env,
            rail_length=1.0,
            initial_solution=init,
            max_time=2000.0,
            rtol=rtol,
            atol=atol,
            simulation_mode="3 DOF",
        )
    pull_t = float(flight.parachute_events[-1][0])
    solution = np.asarray(flight.solution)
    at_pull = solution[np.searchsorted(solution[:, 0], pull_t)]
    return {
        "t": float(flight.t_final),
        "x": float(flight.x_impact),
        "z": -float(flight.y_impact),
        "pull_y": float(at_pull[3]),
    }


def wind_rows(jump: Jump) -> tuple[np.ndarray, np.ndarray]:
    """The wind table's components at its rows [m/s], scaled by ``wind_scale`` and veered by ``wind_turn``.

    Written out here from the definition (clockwise seen from above, x toward z), not taken from the package.
    """
    table = jump.flat["wind_table"]
    a = math.radians(jump.flat["wind_turn"])
    wx, wz = np.asarray(table.wind_x, dtype=float), np.asarray(table.wind_z, dtype=float)
    k = jump.flat["wind_scale"]
    return k * (wx * math.cos(a) - wz * math.sin(a)), k * (wx * math.sin(a) + wz * math.cos(a))


def cpu_seconds() -> float:
    """CPU time of this process and its finished children [s]."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def own_process(samples: int, workers: int, added_mass: bool, sounding: bool) -> tuple[float, float, dict[str, Any]]:
    """Wall and CPU seconds of paratrooper's dispersion in a process of its own, and its landings.

    A process that has loaded RocketPy (and its dependencies) is larger, and
    every ``apm`` it starts costs more to fork: paratrooper runs as a user's
    would, without RocketPy. The child measures its own CPU time and its
    solvers', after its imports and a warm-up.
    """
    command = [sys.executable, str(Path(__file__).resolve()), "--child", str(samples), str(workers)]
    if not added_mass:
        command.append("--no-added-mass")
    if sounding:
        command.append("--sounding")
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    out = json.loads(done.stdout.strip().splitlines()[-1])
    return out.pop("wall"), out.pop("cpu"), out


def command_line(samples: int, workers: int, added_mass: bool, sounding: bool) -> tuple[float, float]:
    """Wall and CPU seconds of ``paratrooper dispersion`` on the ISA scenario, the whole process as a user runs it.

    Its imports, its warm starts and writing its CSV included; the process's
    CPU time and its ``apm`` children's (``RUSAGE_CHILDREN`` counts the
    grandchildren the command waited for).
    """
    import tempfile

    with tempfile.TemporaryDirectory(prefix="paratrooper-peers-") as tmp:
        scenario = case(sounding, Path(tmp))[0]
        command = [sys.executable, "-m", "paratrooper", "dispersion", "--scenario", str(scenario)]
        command += ["--samples", str(samples), "--seed", str(SEED), "--workers", str(workers), "--quiet"]
        command += ["--csv", str(Path(tmp) / "samples.csv")]
        if not added_mass:
            command += ["--added-mass", "0"]
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        wall, cpu, _ = measure(subprocess.run, command, cwd=ROOT, env=env, capture_output=True, check=True)
    return wall, cpu


def child(samples: int, workers: int, added_mass: bool, sounding: bool) -> int:
    """The dispersion of :func:`own_process`, its measurements and landings as one JSON line."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix="paratrooper-peers-") as tmp:
        _, jump, uncertainty = case(sounding, Path(tmp))
    base = dataclasses.replace(jump, added_mass="auto" if added_mass else 0.0)
    run_dispersion(base, uncertainty, 2, SEED, workers=workers)  # warm-up: imports, caches
    wall, cpu, result = measure(run_dispersion, base, uncertainty, samples, SEED, workers=workers)
    landings = {k: result.outputs[k].tolist() for k in ("landing_t", "landing_x", "landing_z")}
    print(json.dumps({"wall": wall, "cpu": cpu, "status": result.status.tolist(), **landings}))
    return 0


def measure(run, *args: Any, **kwargs: Any) -> tuple[float, float, Any]:
    """Wall and CPU seconds of `run(*args, **kwargs)`, and what it returned."""
    wall, cpu = time.perf_counter(), cpu_seconds()
    out = run(*args, **kwargs)
    return time.perf_counter() - wall, cpu_seconds() - cpu, out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--check", type=int, default=10, help="samples of each tool checked against scipy")
    parser.add_argument("--tight", type=int, default=3, help="samples flown by RocketPy at tight settings")
    parser.add_argument(
        "--accurate",
        type=int,
        default=None,
        help="samples run again at accurate, against the fast dispersion (default: every sample)",
    )
    parser.add_argument(
        "--no-added-mass",
        dest="added_mass",
        action="store_false",
        help="leave the canopy's added mass out in both tools (default: each tool's default added mass)",
    )
    parser.add_argument(
        "--sounding",
        action="store_true",
        help="the jump under examples/sounding.csv (track 030°), its speed ~ N(1, 0.15) and veer ~ N(0, 10°)",
    )
    parser.add_argument("--child", nargs=2, type=int, metavar=("SAMPLES", "WORKERS"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        return child(*args.child, args.added_mass, args.sounding)
    if args.rounds < 1 or args.samples < 1:
        parser.error("--rounds and --samples must be at least 1")
    try:
        import rocketpy  # noqa: F401
    except ImportError:
        print('RocketPy is needed for this benchmark: python -m pip install "rocketpy==1.13.*"', file=sys.stderr)
        return 2
    from importlib.metadata import version

    if args.accurate is None:
        args.accurate = args.samples
    import tempfile

    with tempfile.TemporaryDirectory(prefix="paratrooper-peers-") as tmp:
        _, jump, uncertainty = case(args.sounding, Path(tmp))
    base = dataclasses.replace(jump, added_mass="auto" if args.added_mass else 0.0)
    winds = draw(uncertainty, args.samples, np.random.default_rng(SEED))
    jumps = [
        dataclasses.replace(base, **{name: float(values[i]) for name, values in winds.items()})
        for i in range(args.samples)
    ]

    rows: dict[str, dict[str, list[float]]] = {}

    def record(name: str, wall: float, cpu: float) -> None:
        rows.setdefault(name, {"wall": [], "cpu": []})
        rows[name]["wall"].append(wall)
        rows[name]["cpu"].append(cpu)

    machine_before = conditions()
    ours = rocket = None
    for r in range(args.rounds):
        wall, cpu, ours = own_process(args.samples, 1, args.added_mass, args.sounding)
        record("paratrooper, 1 worker", wall, cpu)
        print(f"round {r + 1}: paratrooper 1 worker {wall:.1f} s wall, {cpu:.1f} s CPU", file=sys.stderr)
        wall, cpu, rocket = measure(lambda: [rocketpy_landing(j, added_mass=args.added_mass) for j in jumps])
        record("RocketPy", wall, cpu)
        print(f"round {r + 1}: RocketPy {wall:.1f} s wall, {cpu:.1f} s CPU", file=sys.stderr)
        wall, cpu, _ = own_process(args.samples, 2, args.added_mass, args.sounding)
        record("paratrooper, 2 workers", wall, cpu)
        print(f"round {r + 1}: paratrooper 2 workers {wall:.1f} s wall, {cpu:.1f} s CPU", file=sys.stderr)
        wall, cpu = command_line(args.samples, 2, args.added_mass, args.sounding)
        record("`paratrooper dispersion --workers 2` (whole process)", wall, cpu)
        print(f"round {r + 1}: paratrooper dispersion command {wall:.1f} s wall, {cpu:.1f} s CPU", file=sys.stderr)
    machine_after = conditions()
    assert ours is not None
    assert rocket is not None
    status = np.asarray(ours["status"])
    counts = {str(s): int(np.sum(status == s)) for s in np.unique(status)}
    landing = {k: np.asarray(ours[k]) for k in ("landing_t", "landing_x", "landing_z")}

    sys.path.insert(0, str(ROOT / "tests"))
    from reference import reference_jump

    def reference(jump: Jump) -> dict[str, float]:
        out = reference_jump(jump)
        t, s = out["landing"]
        return {"t": float(t), "x": float(s[0]), "z": float(s[2]), "pull_t": float(out["deploy"][0])}

    refs = [reference(j) for j in jumps[: max(args.check, args.tight)]]
    ours_err = [
        math.hypot(landing["landing_x"][i] - ref["x"], landing["landing_z"][i] - ref["z"])
        for i, ref in enumerate(refs[: args.check])
    ]
    ours_dt = [abs(landing["landing_t"][i] - ref["t"]) for i, ref in enumerate(refs[: args.check])]
    rocket_err = [
        math.hypot(rocket[i]["x"] - ref["x"], rocket[i]["z"] - ref["z"]) for i, ref in enumerate(refs[: args.check])
    ]
    rocket_dt = [abs(rocket[i]["t"] - ref["t"]) for i, ref in enumerate(refs[: args.check])]
    pull_low = [base.flat["deploy_altitude"] - rocket[i]["pull_y"] for i in range(args.check)]
    # the same samples one by one at accurate (which starts every solve cold), two at a time
    from concurrent.futures import ThreadPoolExecutor

    from paratrooper import simulate

    def accurate(jump: Jump) -> Any:
        return simulate(dataclasses.replace(jump, numerics=Numerics("accurate"))).landing

    with ThreadPoolExecutor(max_workers=2) as pool:
        exact = list(pool.map(accurate, jumps[: args.accurate]))
    to_accurate = [
        (
            math.hypot(landing["landing_x"][i] - land.x, landing["landing_z"][i] - land.z),
            abs(landing["landing_t"][i] - land.t),
        )
        for i, land in enumerate(exact)
    ]
    tight, tight_table = [], []
    table = icao_table(base)
    for j, ref in zip(jumps[: args.tight], refs[: args.tight], strict=True):
        for out, extra in ((tight, {}), (tight_table, {"table": table})):
            wall, cpu, land = measure(rocketpy_landing, j, added_mass=args.added_mass, **TIGHT, **extra)
            out.append((cpu, math.hypot(land["x"] - ref["x"], land["z"] - ref["z"]), abs(land["t"] - ref["t"])))

    import gekko

    wind = "the example sounding, speed ~ N(1, 0.15), veer ~ N(0, 10°)" if args.sounding else "a uniform wind"
    print(
        f"{args.samples} samples under {wind}, {args.rounds} rounds alternating the tools; added mass "
        f"{'on' if args.added_mass else 'off'} in both; Python {platform.python_version()}, GEKKO {gekko.__version__}, "
        f"RocketPy {version('rocketpy')}, {platform.machine()}, {os.cpu_count()} CPUs; "
        f"before the timed rounds: {machine_before}; after: {machine_after}\n"
    )
    print("| tool | median wall time [s] | samples/s (wall) | CPU per sample [ms] | samples/s per core |")
    print("|---|---:|---:|---:|---:|")
    for name, values in rows.items():
        wall, cpu = statistics.median(values["wall"]), statistics.median(values["cpu"])
        print(
            f"| {name} | {wall:.1f} | {args.samples / wall:.2f} | {1e3 * cpu / args.samples:.0f} "
            f"| {args.samples / cpu:.2f} |"
        )
    print()
    print(f"Landing against the scipy reference, first {args.check} samples (largest error):\n")
    print("| tool | landing point [m] | landing time [s] | CPU per sample [ms] |")
    print("|---|---:|---:|---:|")
    cpu_ours = 1e3 * statistics.median(rows["paratrooper, 1 worker"]["cpu"]) / args.samples
    cpu_rocket = 1e3 * statistics.median(rows["RocketPy"]["cpu"]) / args.samples
    print(f"| paratrooper, fast | {max(ours_err):.2g} | {max(ours_dt):.2g} | {cpu_ours:.0f} |")
    print(f"| RocketPy, defaults | {max(rocket_err):.2g} | {max(rocket_dt):.2g} | {cpu_rocket:.0f} |")
    for label, out in (("", tight), (", ICAO table from ambiance", tight_table)):
        if out:
            print(
                f"| RocketPy, rtol 1e-10, atol 1e-8, trigger at 10 kHz{label} (first {len(out)}) "
                f"| {max(e for _, e, _ in out):.2g} | {max(d for _, _, d in out):.2g} "
                f"| {1e3 * statistics.median(c for c, _, _ in out):.0f} |"
            )
    print()
    print(
        f"- RocketPy's 100-Hz trigger opened the canopy {min(pull_low):.2f} to {max(pull_low):.2f} m "
        f"below 1500 m (first {args.check})"
    )
    print(f"- paratrooper's counts: {counts}")
    if to_accurate:
        print(
            f"- paratrooper fast against the same samples at accurate (first {len(to_accurate)}): landing point "
            f"within {max(d for d, _ in to_accurate):.2g} m, time within {max(d for _, d in to_accurate):.2g} s; "
            f"{sum(d > 1e-3 for d, _ in to_accurate)} samples more than 1 mm off"
        )
    print("- RocketPy's settings:")
    for key, value in ROCKETPY_SETTINGS.items():
        print(f"  - `{key}`: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
