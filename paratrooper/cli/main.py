"""Command-line interface: the entry point, and ``paratrooper simulate`` and ``size``.

Thin over the library: parse, build the jump, simulate, write files, and map
errors to exit codes (0 success, 1 failed solve, 2 bad input, 128 + the
signal's number for a run stopped by a signal: 130 Ctrl-C, 143 SIGTERM,
129 SIGHUP).

:func:`main` installs the stop signals before anything else is imported
(this module imports only the standard library and
:mod:`paratrooper.errors` at its top, and ``import paratrooper`` loads
nothing), so that a Ctrl-C while Python imports the rest prints one line
too.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import functools
import importlib
import math
import os
import re
import sys
from pathlib import Path
from typing import Any

from paratrooper.errors import ExecutorError, MachineError, OutputError, ParameterError, SolveError, files_exhausted

#: Subcommands in their own modules, each with ``add_parser(subparsers)`` and ``run(args) -> int``.
SUBCOMMANDS = ("plan", "track", "fit", "guide", "weather")


#: Subcommands whose parser is built alone when they are asked for, so that they start without the
#: library's jump and plotting modules, and ``track`` without GEKKO (``track`` of a log should take a
#: fraction of a second, and ``fit`` of one free fall a few seconds).
LIGHT_SUBCOMMANDS = ("track", "fit")


#: The command line's description in its help.
DESCRIPTION = (
    "Position and velocity of a paratrooper from exit to touchdown. Without a subcommand, the options are "
    "simulate's: 'paratrooper --altitude 3000' is 'paratrooper simulate --altitude 3000'."
)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: every subcommand, or only `command` if it is one of :data:`LIGHT_SUBCOMMANDS`."""
    from importlib.metadata import version

    from paratrooper.cli.options import Parser

    parser = Parser(prog="paratrooper", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"paratrooper {version('paratrooper')}")
    sub = parser.add_subparsers(dest="command", parser_class=Parser)
    if command in LIGHT_SUBCOMMANDS:
        importlib.import_module(f"paratrooper.cli.{command}").add_parser(sub)
        return parser
    from paratrooper.cli.options import add_figure_options, add_jump_options, number_option

    sim = sub.add_parser("simulate", help="simulate one jump (default: the 2021 report's jump)")
    add_jump_options(sim, members=False)  # one jump under one profile
    out = sim.add_argument_group("outputs")
    out.add_argument("--csv", type=Path, metavar="FILE", help="write the time series as CSV ('-': standard output)")
    out.add_argument(
        "--json",
        type=Path,
        metavar="FILE",
        help="write parameters, events and diagnostics as JSON ('-': standard output; infinite values are null)",
    )
    add_figure_options(out, "the figures")
    out.add_argument("--show", action="store_true", help="show the figures in a window")
    out.add_argument(
        "--quiet", action="store_true", help="no progress (a bar at a terminal, a line every few seconds elsewhere)"
    )
    from paratrooper.cli import dispersion as cli_dispersion

    cli_dispersion.add_parser(sub)
    from paratrooper.cli import plan as cli_plan

    cli_plan.add_geo_options(sim)
    for name in SUBCOMMANDS:
        importlib.import_module(f"paratrooper.cli.{name}").add_parser(sub)
    size = sub.add_parser(
        "size", help="canopy diameter for a descent rate, or descent rate for a diameter (report eq. 6)"
    )
    size.add_argument("--mass", type=number_option, default=80.0, help="mass [kg] (default 80)")
    size.add_argument(
        "--gravity",
        type=number_option,
        default=9.8,
        help="gravitational acceleration [m/s²] (default 9.8, the report's)",
    )
    size.add_argument(
        "--air-density", type=number_option, default=1.1256, help="air density [kg/m³] (default 1.1256, the report's)"
    )
    size.add_argument(
        "--canopy-cd", type=number_option, default=0.56, help="canopy drag coefficient [-] (default 0.56)"
    )
    which = size.add_mutually_exclusive_group()
    which.add_argument(
        "--descent-rate", type=number_option, help="landing descent rate [m/s] (default 8): gives the diameter"
    )
    which.add_argument("--canopy-diameter", type=number_option, help="canopy diameter [m]: gives the descent rate")
    size.add_argument(
        "--json",
        type=Path,
        metavar="FILE",
        help="write inputs, diameter, descent rate and warnings as JSON ('-': standard output)",
    )
    return parser


def run_size(args: argparse.Namespace) -> int:
    from paratrooper.cli.options import EXIT_OK, announce, check_output_paths, input_paths, report_stream
    from paratrooper.io.files import json_text, write_output
    from paratrooper.physics.canopy import descent_rate, size_canopy
    from paratrooper.validation import check_limited

    targets = check_output_paths({"--json": args.json}, input_paths(args), stdout=("--json",))
    inputs = {"mass": args.mass, "gravity": args.gravity, "air_density": args.air_density, "canopy_cd": args.canopy_cd}
    mass, gravity, density, cd = (check_limited(name, value) for name, value in inputs.items())
    if args.canopy_diameter is not None:
        diameter = check_limited("canopy_diameter", args.canopy_diameter)
        rate = descent_rate(mass, gravity, density, cd, diameter)
    else:
        rate = check_limited("descent_rate", 8.0 if args.descent_rate is None else args.descent_rate)
        diameter = size_canopy(mass, gravity, density, cd, rate)
    # the defaults are the report's, not sea level's: say which air and gravity the numbers hold for
    report = " (the report's)"
    print(
        f"canopy diameter {diameter:.3f} m, descent rate {rate:.3f} m/s "
        f"(air density {density:g} kg/m³{report if args.air_density == 1.1256 else ''}, "
        f"gravity {gravity:g} m/s²{report if args.gravity == 9.8 else ''}, mass {mass:g} kg, C_D {cd:g})",
        file=report_stream(targets),
    )
    # a result the command would refuse as an input is beyond what the sizing rule is for: say so
    computed = ("descent_rate", rate) if args.canopy_diameter is not None else ("canopy_diameter", diameter)
    warnings = []
    try:
        check_limited(*computed)
    except ParameterError as exc:
        option = f"--{computed[0].replace('_', '-')}"
        warnings.append(f"the computed {computed[0].replace('_', ' ')} is outside what {option} takes: {exc.message}")
        print(f"warning: {warnings[-1]}", file=report_stream(targets))
    if args.json is not None:
        # the warning goes with the numbers: a script reading the JSON never saw it
        text = json_text({"diameter": diameter, "descent_rate": rate, "inputs": inputs, "warnings": warnings})
        write_output(targets["--json"], lambda f: f.write(text + "\n"))
        announce(targets["--json"], report_stream(targets))
    return EXIT_OK


def summary_table(result) -> str:
    """The whole jump as text: exit, deploy, opening, landing and end.

    The cross-range columns (z, vz) appear when the jump can leave its track.
    Every column is as wide as its widest cell, with two spaces between
    columns, so that large values never run together.
    """
    from paratrooper.angles import side_of_track

    j = result.jump
    axes = ("x", "y", "z") if j.has_cross_range else ("x", "y")
    speeds = ("vx", "vy", "vz") if j.has_cross_range else ("vx", "vy")
    header = ["event", "t [s]", *(f"{a} [m]" for a in axes), *(f"{v} [m/s]" for v in speeds), "v [m/s]", "note"]
    rows: list[list[str]] = []
    notes: list[str] = []

    def row(label: str, e, note: str = "") -> None:
        cells = [f"{e.t:.2f}", *(f"{getattr(e, a):.2f}" for a in axes), *(f"{getattr(e, v):.3f}" for v in speeds)]
        rows.append([label, *cells, f"{e.v:.3f}", note])

    row("exit", _state(result, 0))
    if result.deploy is not None:
        row("deploy", result.deploy, f"trigger: {result.deploy.trigger}")
    else:
        notes.append("deploy: the canopy was not deployed")
    notes += [f"warning: {w}" for w in result.warnings]  # the impact first, as dispersion and plan warn of it
    if result.landing is not None:
        land = result.landing
        note = f"drift {land.drift:.2f} m"
        if j.has_cross_range:
            note += f" {side_of_track(math.degrees(math.atan2(land.z, land.x)))}"
        row("landing", _state(result, -1), f"{note}, speed {land.speed:.3f} m/s")
    else:
        row("end", result.final, "(not landed)")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header) - 1)]

    def line(cells: list[str]) -> str:
        left = f"{cells[0]:<{widths[0]}}"
        numbers = "".join(f"  {c:>{w}}" for c, w in zip(cells[1:-1], widths[1:], strict=True))
        return (left + numbers + "  " + cells[-1]).rstrip()

    lines = [f"jump {j.name!r} ({j.numerics.fidelity} fidelity)", line(header), *map(line, rows), *notes]
    if result.opening is not None:
        o = result.opening
        peak = f"peak drag {o.peak_force:.0f} N = {o.peak_drag_g:.2f} g at t = {o.t_peak:.3f} s"
        if o.peak_load_g is not None and abs(o.peak_load_g - o.peak_drag_g) > 1e-6 * o.peak_drag_g:
            peak += f", {o.peak_load_g:.2f} g on the jumper"  # the canopy's added mass takes part of the drag
        lines.append(f"opening: fill time {o.fill_time:.3f} s, {peak}")
        if result.impact is None:  # an impact's speed is no canopy's descent
            lines.append(f"canopy descent rate: {-result.final.vy:.3f} m/s at the end")
    from paratrooper.physics.presets import canopy_descent, descent_text

    lines.append(descent_text(canopy_descent(j)))
    return "\n".join(lines)


def _state(result, i: int):
    from paratrooper.scenario.results import Event

    values: dict[str, Any] = {k: float(getattr(result, k)[i]) for k in ("t", "x", "y", "z", "vx", "vy", "vz", "v")}
    return Event(**values)


def _figure_names(fmt: str) -> tuple[str, ...]:
    from paratrooper.plotting import JUMP_STEMS

    return tuple(f"{stem}.{fmt}" for stem in JUMP_STEMS)


def _check_display() -> None:
    """Refuse ``--show`` before any work where matplotlib has no window to draw in, where the figures were
    silently never shown.

    pyplot is loaded here: it is what resolves the backend. An interactive one without a display (``tkagg``
    with no ``DISPLAY``) falls back to ``agg`` there, and one named ``module://`` that cannot be imported fails
    there, after the solve. A backend draws a window when its canvas needs a GUI framework (matplotlib's own
    test of an interactive canvas); ``webagg`` draws in a browser. The others write files (``agg``, and
    ``module://matplotlib.backends.backend_agg`` by its module's name) or draw in a notebook's page
    (``nbagg``, ``module://matplotlib_inline.backend_inline``), which a command line has not.
    """
    import matplotlib

    try:
        import matplotlib.pyplot as plt

        plt.switch_backend(matplotlib.get_backend())  # loads its module: the show would, after the solve
    except (ImportError, ValueError, AttributeError, TypeError) as exc:  # module://missing, module://os, module://
        raise ParameterError(
            "MPLBACKEND",
            f"{os.environ.get('MPLBACKEND', '')!r} cannot be loaded ({exc}): unset it, or name one of matplotlib's "
            "backends",
        ) from None
    backend = matplotlib.get_backend().lower()
    canvas = getattr(plt._get_backend_mod(), "FigureCanvas", None)
    browser = getattr(canvas, "__module__", None) == "matplotlib.backends.backend_webagg"  # by name or by module
    if browser or getattr(canvas, "required_interactive_framework", None) is not None:
        return
    notebook = "nbagg" in backend or "inline" in backend or "ipympl" in backend or "widget" in backend
    why = "a notebook's, and a command line has no notebook" if notebook else "no display"
    raise ParameterError(
        "--show",
        f"matplotlib has no window to show the figures in (its backend is {backend!r}: {why}); "
        "write them with --figures DIR, or set MPLBACKEND to an interactive backend",
    )


def run_simulate(args: argparse.Namespace) -> int:
    from paratrooper.cli.options import (
        EXIT_NO_GO,
        EXIT_OK,
        announce,
        check_output_paths,
        import_meanwhile,
        input_paths,
        json_with_weather,
        jump_from_args,
        print_weather_notes,
        progress_bar,
        report_stream,
    )
    from paratrooper.cli.plan import check_map_exit, exit_frame
    from paratrooper.gekko.simulation import simulate
    from paratrooper.io.files import check_folder

    check_map_exit(args)
    jump = jump_from_args(args)
    from paratrooper.cli.options import check_output_step

    check_output_step(args, jump)
    inputs = input_paths(args)
    frame = exit_frame(args)
    outputs = {"--csv": args.csv, "--json": args.json, "--geojson": args.geojson, "--kml": args.kml}
    targets = check_output_paths(outputs, inputs, stdout=("--csv", "--json"))
    if args.figures is not None:
        check_folder("--figures", args.figures, _figure_names(args.figure_format), inputs, targets)
    if args.show:
        _check_display()
    plotting_loaded = import_meanwhile("paratrooper.plotting.jump") if args.figures is not None or args.show else None
    bar = progress_bar(100.0, "%", args.quiet, "simulate", bar_format="{l_bar}{bar}| {elapsed} elapsed")

    def progress(done: float) -> None:
        bar.update(max(0.0, 100.0 * done - bar.n))

    try:
        result = simulate(jump, progress=None if bar is None else progress)
    finally:
        if bar is not None:
            bar.close()
    stream = report_stream(targets)
    print(summary_table(result), file=stream)
    print_weather_notes(args, stream, jump)
    if args.csv is not None:
        result.to_csv(targets["--csv"])
        announce(targets["--csv"], stream)
    if args.json is not None and frame is not None:
        from paratrooper.cli.plan import with_geographic, write_text

        points = {
            "deploy": None if result.deploy is None else (result.deploy.x, result.deploy.z),
            "landing": None if result.landing is None else (result.landing.x, result.landing.z),
            "final": (result.final.x, result.final.z),
        }
        write_text(targets["--json"], json_with_weather(with_geographic(result.to_json(), frame, points), args))
    elif args.json is not None:
        from paratrooper.cli.plan import write_text

        write_text(targets["--json"], json_with_weather(result.to_json(), args))
    if args.json is not None:
        announce(targets["--json"], stream)
    if frame is not None:
        from paratrooper.cli.plan import write_geo
        from paratrooper.io.geo import jump_features

        write_geo(jump_features(result, frame), args, targets, jump.name, stream)
    if plotting_loaded is not None:
        plotting_loaded()
        _figures(result, args, report_stream(targets))
    # a jump that meets the ground before its canopy opened, or too fast under it, is the run's answer, and not a
    # safe one: its outputs written, 1 (it exited 0 on a 50.9-m/s impact, a dispersion's "no canopy" sample)
    unsafe = result.impact is not None or result.hard_landing is not None
    return EXIT_NO_GO if unsafe else EXIT_OK


def _figures(result, args: argparse.Namespace, stream: Any) -> None:
    from paratrooper import plotting
    from paratrooper.cli.options import announce

    if args.figures is not None:
        for path in plotting.save_figures(result, args.figures, args.figure_format, option="--figures"):
            announce(path, stream)
    if args.show:
        import matplotlib.pyplot as plt

        for stem, plot in plotting.figures_for(result).items():
            projection = "3d" if stem == "trajectory_3d" else None
            plot(result, ax=plt.figure().add_subplot(projection=projection))
        plt.show()


#: Threads of the BLAS under numpy in the command line's process, unless the environment already says
#: (``OPENBLAS_NUM_THREADS``). The package's matrices are small (a fit's least squares: 1,600 rows of
#: 20 columns), and OpenBLAS's threads wait for work by spinning: on the shared 2-core machine at a
#: load of 8, one ``lstsq`` of that size took 39 ms of CPU with its default threads against 0.5 ms
#: with one (docs/benchmarks.md, "Fitting a free fall").
BLAS_THREADS = "1"


def _one_blas_thread() -> None:
    """Set the BLAS's threads for this process before numpy loads it (it reads them once, when loaded)."""
    if "numpy" not in sys.modules:
        os.environ.setdefault("OPENBLAS_NUM_THREADS", BLAS_THREADS)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Every end returns its status, the parser's too: a refused option or
    value 2, ``--help`` and ``--version`` 0 (argparse's ``SystemExit`` is
    not raised out of it, so that a notebook's ``status = main([...])``
    meets no exception for bad input). The stop signals (SIGINT, SIGTERM, SIGHUP) are installed first
    (:func:`paratrooper.stop_signals`), for the run only: a stop removes
    every GEKKO folder, kills every ``apm``, prints one line and gives
    128 + the signal's number. As the process's entry point (`argv` None:
    the console script and ``python -m paratrooper``), a stopped run ends the
    process here with that status: CPython would otherwise end it by SIGINT
    whatever the status, if a ``KeyboardInterrupt`` ever left an ``exec``
    of a string (some imports do that). As the entry point it also keeps
    the BLAS to one thread (:data:`BLAS_THREADS`) unless the environment
    sets ``OPENBLAS_NUM_THREADS``.
    """
    if argv is not None and (isinstance(argv, (str, bytes)) or not all(isinstance(word, str) for word in argv)):
        # a word of another kind failed inside argparse, an "internal error"; a string was parsed letter by letter
        raise TypeError(f"argv must be a list of str (the command line's words) or None, got {argv!r}"[:300])
    if argv is None:
        _one_blas_thread()
    from paratrooper.gekko import interrupts  # the standard library only

    found = sys.stderr
    closed = _unwritable(found)
    if closed:
        # 2>&-: the messages go nowhere, as asked. print(file=None) wrote them into the standard output, among an
        # output sent to '-', and the progress bar asked None whether it was a terminal
        sys.stderr = open(os.devnull, "w", encoding="utf-8")
    else:
        sys.stderr = _Forgiving(found)  # a stream in all it is asked
    try:
        with interrupts.stop_signals(once=True):  # what a stop sets going (a partial result's writing) goes on
            status = _run(argv)
    except KeyboardInterrupt:  # a stop while the handlers were being put in place or back
        print("paratrooper: interrupted", file=sys.stderr)
        status = interrupts.last_status()
    finally:
        if closed:
            sys.stderr.close()
        sys.stderr = found  # as it was found
    if argv is None and status - 128 in interrupts.STOP_SIGNALS:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
        os._exit(status)
    return status


class _Forgiving:
    """The standard error, whose refused write (``2>/dev/full``, a pipe whose reader has gone) silences it.

    A message that cannot be written is lost, as with ``2>&-``, and the run's outputs and exit status stay
    its own: the refusal ended the run, blamed on the standard output, and an output sent to '-' was lost.
    The descriptor is then the null device's, so that the stream's buffered text and the interpreter's last
    flush go there too.
    """

    def __init__(self, stream: Any) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        try:
            return int(self._stream.write(text))
        except OSError:
            self._silence()
            return len(text)

    def flush(self) -> None:
        try:
            self._stream.flush()
        except OSError:
            self._silence()

    def _silence(self) -> None:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, self._stream.fileno())
            os.close(null)
        with contextlib.suppress(OSError, ValueError):
            self._stream.flush()  # what it held, into the null device

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def _unwritable(stream: Any) -> bool:
    """Whether the standard error `stream` cannot be written: closed (None), or its descriptor open for reading only.

    A shell's ``2>&-`` behind a launcher script (pyenv's shim) hands Python the script's own file, read-only, as
    descriptor 2: every message then failed ("Bad file descriptor"), and with it a run whose output went to '-'.
    """
    if stream is None:
        return True
    try:
        import fcntl

        return fcntl.fcntl(stream.fileno(), fcntl.F_GETFL) & os.O_ACCMODE == os.O_RDONLY
    except (OSError, ValueError, AttributeError, ImportError):  # no descriptor (a test's capture): as it is
        return False


@functools.cache
def _parser(command: str | None) -> argparse.ArgumentParser:
    """:func:`build_parser`'s parser, built once a process.

    It imports the subcommands, and with them the library. A parse changes no
    parser (its values go to a new namespace), and building one took 5 ms:
    a notebook or a script that calls :func:`main` many times built it each time.
    """
    return build_parser(command)


def _run(argv: list[str] | None) -> int:
    """Parse and dispatch in a :func:`paratrooper.stop_signals` block; a stop ends as :func:`_stopped` says."""
    from paratrooper.gekko import interrupts

    entry = argv is None
    try:
        try:
            from paratrooper.cli.options import EXIT_USAGE, TYPED_AS_FOLDERS, ascii_fallbacks

            ascii_fallbacks()  # before any text, the help included
            _check_streams()
            _check_current_folder()
            TYPED_AS_FOLDERS.clear()  # this command line's own, not an earlier main()'s
            from paratrooper.scenario.file import forget_pipes

            forget_pipes()  # a FIFO's scenario is this command line's read of it
            argv = list(sys.argv[1:] if argv is None else argv)
            implied = not argv or (argv[0].startswith("-") and argv[0] not in ("-h", "--help", "--version"))
            if implied:  # options alone are simulate's (DESCRIPTION says so)
                argv.insert(0, "simulate")
            parser = _parser(argv[0] if argv[0] in LIGHT_SUBCOMMANDS else None)
            # for the parser's refusals (the parser is this process's, kept from an earlier main())
            parser.implied_command = "simulate" if implied else None  # type: ignore[attr-defined]
            try:
                args = parser.parse_args(argv)
            except SystemExit as exc:  # argparse's refusals, --help and --version: a status, as every other end
                return exc.code if isinstance(exc.code, int) else 0 if exc.code is None else EXIT_USAGE
            from paratrooper.cli.options import check_figure_backend, check_typed_inputs
            from paratrooper.io.files import streams_read_once

            with streams_read_once():  # a FIFO named by the run is read once, however many readers look at it
                check_typed_inputs(args)
                check_figure_backend(args)
                interrupts.check()  # a stop that an import swallowed
                status = _dispatch(parser, args)
            if entry and status == 0:
                # the run has ended, its outputs written: a stop from here on is held, and the entry point
                # (paratrooper.__main__.run) lets it go unheeded (sent the moment the last "wrote" line came
                # through the pipe, at the flush below, one ended a finished run as interrupted, 128 + n)
                import signal

                signal.pthread_sigmask(signal.SIG_BLOCK, interrupts.STOP_SIGNALS)
            sys.stdout.flush()  # a full disk under the standard output fails here, in the handler, not at exit
        except Exception as exc:
            if interrupts.requested():  # an error that followed a stop is the stop's doing
                raise KeyboardInterrupt from None
            return _failed(exc)
    except KeyboardInterrupt:
        return _stopped(say=True)
    from paratrooper.cli.options import EXIT_INTERRUPTED

    if status == EXIT_INTERRUPTED:  # a subcommand that said so itself (a dispersion's partial result)
        return _stopped(say=False)
    return status


#: What the dynamic loader says when a library does not fit in the memory left (``ulimit -v``).
_NO_MEMORY = re.compile(r"failed to map segment|cannot allocate memory|cannot map zero-fill pages", re.IGNORECASE)


def _check_streams() -> None:
    """Refuse a run whose standard output is closed (``>&-``): its report would fail on the first line.

    Raises
    ------
    ParameterError
        Of ``standard output``.
    """
    if sys.stdout is None:
        raise ParameterError("standard output", "is closed: give the report a place, such as > /dev/null")


def _check_current_folder() -> None:
    """Refuse a run from a folder that no longer exists: relative paths and GEKKO's own files need it.

    Raises
    ------
    ParameterError
        Of ``current folder``.
    """
    try:
        os.getcwd()
    except FileNotFoundError:
        raise ParameterError(
            "current folder", "it no longer exists (removed after the shell entered it): cd to another"
        ) from None


def _stopped(say: bool) -> int:
    """Clean up after a stop (and `say` so): no second stop, no folder left; the status, 128 + the signal's number."""
    from paratrooper.gekko import interrupts
    from paratrooper.gekko.folders import remove_own

    interrupts.ignore_stop_signals()  # a second Ctrl-C must not interrupt the clean-up
    if say:
        print("paratrooper: interrupted", file=sys.stderr)
    remove_own()  # a last guard: a signal can come between GEKKO making a folder and its session knowing it
    return interrupts.exit_status()


def _dispatch(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    from paratrooper.cli.options import EXIT_USAGE

    if args.command == "simulate":
        return run_simulate(args)
    if args.command == "dispersion":
        from paratrooper.cli import dispersion as cli_dispersion

        return cli_dispersion.run(args)
    if args.command == "size":
        return run_size(args)
    if args.command in SUBCOMMANDS:
        return int(importlib.import_module(f"paratrooper.cli.{args.command}").run(args))
    parser.print_help()
    return EXIT_USAGE


def _failed(exc: Exception) -> int:
    """One line for the user about `exc`; returns the exit status."""
    from paratrooper.cli.options import EXIT_SOLVE, EXIT_USAGE, error_line, option_name

    if isinstance(exc, ParameterError):
        print(error_line(option_name(exc.parameter), _short(exc.message)), file=sys.stderr)
        return EXIT_SOLVE if isinstance(exc, OutputError) else EXIT_USAGE  # a refused write follows the work
    if isinstance(exc, SolveError):
        from paratrooper.cli.options import solve_failure

        print(f"paratrooper: solve failed: {_short(solve_failure(exc))}", file=sys.stderr)
        return EXIT_SOLVE
    if isinstance(
        exc, (ExecutorError, MachineError)
    ):  # the environment's (a cluster, a file-size limit), not the input's
        print(error_line(None, _short(str(exc))), file=sys.stderr)
        return EXIT_SOLVE
    if isinstance(exc, BrokenPipeError):
        return _broken_pipe()
    fault = files_exhausted(exc)
    if fault is not None:  # a limit met outside a solve (an import, a read)
        print(error_line(None, str(fault)), file=sys.stderr)
        return EXIT_SOLVE
    if isinstance(exc, OSError) and exc.filename is None and exc.errno in _FULL:
        # the package names every file it writes; an unnamed write that fails is the standard output's
        print(error_line(None, f"cannot write the standard output: {exc.strerror}"), file=sys.stderr)
        _broken_pipe()  # so that the interpreter's final flush does not fail again
        return EXIT_SOLVE
    if isinstance(exc, MemoryError) or (isinstance(exc, ImportError) and _NO_MEMORY.search(str(exc))):
        # a shared library that cannot be mapped (ulimit -v) is the machine's memory, not a bug
        print(error_line(None, "out of memory"), file=sys.stderr)
        return EXIT_SOLVE
    from paratrooper.errors import debug_enabled

    if debug_enabled():  # a bug: one line for the user, the traceback with PARATROOPER_DEBUG
        raise exc
    print(
        f"paratrooper: internal error: {_short(f'{type(exc).__name__}: {exc}', 200)} "
        "(set PARATROOPER_DEBUG=1 for the traceback, and please report it)",
        file=sys.stderr,
    )
    return EXIT_SOLVE


#: The errors of a write that found no room: a full disk, a quota, a file too large, a device's error.
_FULL = frozenset(getattr(errno, name) for name in ("ENOSPC", "EDQUOT", "EFBIG", "EIO") if hasattr(errno, name))


def _short(text: str, limit: int = 400) -> str:
    """`text` on one line, at most `limit` characters (a list of what is allowed names the closest first:
    :func:`~paratrooper.validation.known_names`)."""
    line = " ".join(text.split())
    return line if len(line) <= limit else line[: limit - 3] + "..."


def _broken_pipe() -> int:
    """The reader of the standard output went away (``paratrooper | head``): stop quietly, as a shell tool does."""
    from paratrooper.cli.options import EXIT_PIPE

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the interpreter's final flush does not fail again
    except (OSError, ValueError):
        pass
    return EXIT_PIPE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
