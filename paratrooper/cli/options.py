"""Command-line options and helpers shared by every subcommand."""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import os
import re
import sys
from collections.abc import Callable, Collection, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from paratrooper.errors import ParameterError
from paratrooper.validation import check_cell, is_real, plain

if TYPE_CHECKING:
    from paratrooper.scenario.jump import Jump

# The jump's modules (and numpy with them) are imported where a jump is built, not here: the
# subcommands that read logs (``track``) start without them.

if TYPE_CHECKING:
    from paratrooper.scenario.schema import Parameter

#: Exit statuses: success, a failed solve, bad input; 130 a run stopped by a signal (a subcommand
#: returns it for any stop, and ``main`` gives 128 + the signal's number: 130 Ctrl-C, 143 SIGTERM,
#: 129 SIGHUP), 141 a closed standard output (128 + SIGPIPE).
EXIT_OK, EXIT_SOLVE, EXIT_USAGE, EXIT_INTERRUPTED, EXIT_PIPE = 0, 1, 2, 130, 141
#: The exit status of a run that did its work and whose answer is not to go: a NO-GO plan, a sweep with no GO
#: time, a target out of the canopy's reach. 1, as a failed solve's: ``paratrooper plan ... && drop`` must not
#: drop (a NO-GO plan exited 0).
EXIT_NO_GO = EXIT_SOLVE


@functools.cache
def option_parameters() -> dict[str, Parameter]:
    """The jump's parameters and numerical settings that are options of every jump, by option name.

    The scenario schema's rows marked ``option``, read when first asked
    for: the schema imports the physics, which a subcommand that reads logs
    does without.
    """
    from paratrooper.scenario import schema

    return {p.flag[2:]: p for p in (*schema.PARAMETERS.values(), *schema.SETTINGS.values()) if p.option}


def __getattr__(name: str) -> Any:
    """``JUMP_OPTIONS``: the numeric options of a jump, by option name, as (help, unit)."""
    if name == "JUMP_OPTIONS":
        from paratrooper.scenario import schema

        return {
            o: (p.help, p.unit)
            for o, p in option_parameters().items()
            if p.kind == "number" and p.word is None and p.name not in schema.SETTINGS
        }
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


OTHER_OPTIONS = (
    "wind-table",
    "heading",
    "airspeed",
    "exit",
    "scenario",
    "vary",
    "samples",
    "workers",
    "seed",
    "target",
    "figure",
    "figures",
    "csv",
    "json",
    "descent-rate",
    "band-height",
    "holdout",
    "jumpers",
    "exit-interval",
    "groups",
    "separation",
    "second-pass",
    "min-satellites",
    "max-h-acc",
    "max-v-acc",
    "max-s-acc",
    "atmosphere-table",
    "members",
    "at",
    "times",
    "every",
    "sweep-figure",
)
#: What argparse takes for an option's value, not an option, though it begins with a minus: any float Python
#: reads (``-5``, ``-1e3``, ``-inf``, ``-nan``), not only ``-5`` and ``-.5``, and any word a minus and a digit
#: begin (``-1h``, ``-30min``), as no option's name does. The option then says what it allows (``--every``: a
#: positive duration), where argparse said "expected one argument".
NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|(inf(inity)?|nan)$)", re.IGNORECASE)


#: ASCII spellings of the characters the command line prints, for a standard
#: output or error whose encoding cannot hold them (``PYTHONIOENCODING=ascii``,
#: a C locale); any other such character is written as ``?``.
ASCII_FALLBACKS = {
    "°": " deg",
    "²": "2",
    "³": "3",
    "·": "*",
    "×": "x",
    "−": "-",
    "–": "-",
    "—": "-",
    "σ": "sigma",
    "ψ": "psi",
    "Δ": "d",
    "≤": "<=",
    "≥": ">=",
    "≈": "~",
    "±": "+/-",
    "µ": "u",
    "→": "->",
    "’": "'",
}
#: The name of the codec error handler that writes :data:`ASCII_FALLBACKS`.
FALLBACK_HANDLER = "paratrooper-ascii"


def _ascii_fallback(error: UnicodeError) -> tuple[str, int]:
    if not isinstance(error, UnicodeEncodeError):
        raise error
    text = error.object[error.start : error.end]
    # any other character by Python's escape, as a "wrote" line names a file (an 'é' typed was '?' in a refusal and
    # '\xe9' in the wrote line)
    return "".join(ASCII_FALLBACKS.get(c) or ascii(c)[1:-1] for c in text), error.end


def ascii_fallbacks() -> None:
    """Let the standard output and error write what their encoding cannot, as :data:`ASCII_FALLBACKS`.

    For the command line's entry point only: it changes the two streams of
    the process, and registers the error handler once.
    """
    import codecs

    try:
        codecs.lookup_error(FALLBACK_HANDLER)
    except LookupError:
        codecs.register_error(FALLBACK_HANDLER, _ascii_fallback)
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        encoding = getattr(stream, "encoding", None) or "ascii"
        try:
            "".join(ASCII_FALLBACKS).encode(encoding)
        except (UnicodeEncodeError, LookupError):
            if reconfigure is not None:
                reconfigure(errors=FALLBACK_HANDLER)


#: How every refusal of the command line begins.
ERROR_PREFIX = "paratrooper: error: "


def error_line(option: str | None, message: str) -> str:
    """The one line of a refusal: ``paratrooper: error: OPTION: MESSAGE`` (without an option, the message alone).

    The parser's own refusals (a word where a number goes, an option given
    twice) and the package's (a number out of its range, a file that does
    not exist) alike.
    """
    return f"{ERROR_PREFIX}{option}: {message}" if option else f"{ERROR_PREFIX}{message}"


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors exit with :data:`EXIT_USAGE`, which reads ``-inf`` as a value and ``''`` as no path.

    Options are taken by their whole names only (no abbreviations).

    Every option of ``type=Path`` is read by :func:`path_option`.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        # an abbreviation that works today (--alt for --altitude) becomes ambiguous, or another
        # option, when an option is added: every option is taken by its whole name only
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        # argparse's own pattern reads '-1e3' or '-inf' as an unknown option, and '-1h' as a missing value
        self._negative_number_matcher = NEGATIVE_VALUE
        self.register("type", Path, path_option)

    def parse_known_args(self, args: Any = None, namespace: Any = None) -> Any:
        words = list(sys.argv[1:] if args is None else args)
        self._words = words  # for the hint of error(): which subcommand the options were typed for
        repeated = _given_twice(self, words)
        if repeated:
            self.error(repeated)
        namespace, extras = super().parse_known_args(words, namespace)
        alone = _without_needed(self, words, namespace)
        if alone:
            self.error(alone)
        return namespace, extras

    def error(self, message: str) -> NoReturn:
        message = " ".join(message.split())
        if message.startswith("unrecognized arguments:"):
            words = message.split(":", 1)[1].split()
            implied = getattr(self, "implied_command", None)
            owner = _owner(self, words, implied) if implied is not None else None
            if owner is None:  # another subcommand's option is one: "--figure is not an option" beside it was wrong
                message += _whole_names(self, words, getattr(self, "_words", []))
            else:  # options alone are simulate's: --target-at was "unrecognized", no more
                message += (
                    f" (no subcommand given, so the options are {implied}'s; {owner[0]} is an option of {owner[1]}: "
                    "name the subcommand first)"
                )
        # argparse's "argument --mass: ..." in the one form of every refusal (error_line), so that a script
        # finds "paratrooper: error: --mass:" whether the word or its range was refused
        if message.startswith("argument ") and ": not allowed with argument " in message:
            # argparse's mutually exclusive options: what is allowed, in the one form
            option, other = message.removeprefix("argument ").split(": not allowed with argument ", 1)
            message = error_line(option, f"give either {other} or {option}, not both")
        elif message.startswith("argument ") and ": " in message:
            message = error_line(*message.removeprefix("argument ").split(": ", 1))
        else:
            message = error_line(None, message)
        self.exit(EXIT_USAGE, message[: 300 + len(ERROR_PREFIX)] + "\n")


def _owner(parser: argparse.ArgumentParser, words: list[str], implied: str) -> tuple[str, str] | None:
    """The first of `words` that is an option of other subcommands than `implied`, and those subcommands; or None.

    A misspelt option of the implied subcommand (``--fidelty``) is no other's: told to name a subcommand, its
    user was sent the wrong way.
    """
    subparsers = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for word in words:
        typed = word.split("=", 1)[0]
        owners = [
            n
            for a in subparsers
            for n, sub in a.choices.items()
            if n != implied and typed in sub._option_string_actions
        ]
        if owners:
            return typed, " and ".join((", ".join(owners[:-1]), owners[-1])) if len(owners) > 1 else owners[0]
    return None


#: The actions an option may be given more than once to: each use adds to the last (``--vary``, ``--file``).
_MANY = (argparse._AppendAction, argparse._AppendConstAction, argparse._CountAction, argparse._ExtendAction)


def _given_twice(parser: argparse.ArgumentParser, words: list[str]) -> str:
    """The error for the first option of `parser` that takes a value and is given twice in `words`, or ''.

    argparse keeps the last of the two silently: ``--mass 80 --mass 90``
    was a 90-kg jump. Only the options of this parser are looked for; a
    subcommand's own parser looks for its own.
    """
    seen: dict[argparse.Action, str] = {}
    for i, word in enumerate(words):
        if word == "--":
            break
        typed, equals, value = word.partition("=")
        action = parser._option_string_actions.get(typed) if word.startswith("--") else None
        if action is None or action.nargs == 0 or isinstance(action, (*_MANY, argparse._SubParsersAction)):
            continue
        count = action.nargs if isinstance(action.nargs, int) else 1
        shown = f"{typed} {value if equals else ' '.join(words[i + 1 : i + 1 + count])}".strip()
        if action in seen:
            return f"argument {typed}: given twice ({seen[action]}, then {shown}): give it once"
        seen[action] = shown
    return ""


def needs(action: argparse.Action, other: str) -> argparse.Action:
    """Mark `action` as meaningful only beside the option `other`; the parser refuses it typed alone.

    ``simulate --figure-format svg`` without ``--figures`` wrote nothing and
    said nothing: the format of files nobody asked for.
    """
    action.needs = other  # type: ignore[attr-defined]
    return action


def _without_needed(parser: argparse.ArgumentParser, words: list[str], namespace: argparse.Namespace) -> str:
    """The error for the first option of `parser` typed in `words` without the option it :func:`needs`, or ''."""
    typed = {word.partition("=")[0] for word in words[: words.index("--") if "--" in words else len(words)]}
    for action in parser._actions:
        other = getattr(action, "needs", None)
        if other is None:
            continue
        name = next((n for n in action.option_strings if n in typed), None)
        if name is not None and getattr(namespace, parser._option_string_actions[other].dest, None) in (None, False):
            return f"argument {name}: is for {other}, which is not given: give {other} too, or leave {name} out"
    return ""


def add_figure_options(group: Any, what: str) -> None:
    """``--figures DIR`` (writing `what`) and ``--figure-format``, which is refused without it."""
    group.add_argument("--figures", type=Path, metavar="DIR", help=f"write {what} to this folder")
    needs(
        group.add_argument(
            "--figure-format",
            choices=("png", "svg", "pdf"),
            default="png",
            help="the figures' file format (default png; with --figures)",
        ),
        "--figures",
    )


def _whole_names(parser: argparse.ArgumentParser, unknown: list[str], words: list[str]) -> str:
    """A hint for the first of `unknown` that begins an option of the subcommand typed in `words`, or ''.

    Without a subcommand in `words`, the options of `parser` and of all its subcommands are looked in.
    """
    actions: dict[str, argparse.Action] = {}
    parsers = [parser]
    while parsers:
        here = parsers.pop()
        for action in here._actions:
            actions.update(dict.fromkeys(action.option_strings, action))
            if isinstance(action, argparse._SubParsersAction):
                typed = next((w for w in words if w in action.choices), None)
                parsers.extend([action.choices[typed]] if typed is not None else action.choices.values())
    for word in unknown:
        typed = word.split("=", 1)[0]
        if typed == "--":  # the end of the options: every option of a name begins with it, and none was meant
            return " (-- ends the options: the words after it are not read as options, and no subcommand takes them)"
        if typed.startswith("--"):
            whole = sorted(n for n in actions if n.startswith(typed) and n != typed)
            if whole:
                return f" ({typed} is not an option: options are taken by their whole names, such as {', '.join(whole[:3])})"
    if unknown and unknown[0] in words and not unknown[0].startswith("-"):
        # a value typed with a space in it (--every 1 h): the word left over follows the option's own values (a
        # word of a dash is an option this subcommand does not have, not a value left over)
        i = words.index(unknown[0])
        for j in range(i - 1, -1, -1):
            option, equals, value = words[j].partition("=")
            found = actions.get(option) if option.startswith("-") else None
            if found is not None:
                count = found.nargs if isinstance(found.nargs, int) else 1 if found.nargs in (None, "?") else None
                if count and j + (0 if equals else count) == i - 1:
                    values = value if equals else " ".join(words[j + 1 : i])
                    many = "one value" if count == 1 else f"{count} values"
                    return f" ({option} takes {many}, here {values!r}: {unknown[0]!r} is left over)"
                break
    return ""


#: The outputs a program opens by their file name's suffix, and the suffixes it opens them by: a browser the
#: map (``.htm`` is ``.html``'s old spelling); Google Earth a ``.kml`` as XML and a ``.kmz`` as a zip, which a
#: KML written under that name is not (it refused it, after the run).
OUTPUT_SUFFIXES = {"--map": ("html", "htm"), "--kml": ("kml",)}

#: The paths of this command line typed as folders (``out/``, ``out/.``, which ``Path`` drops to ``out``), as typed.
#: Filled by :func:`path_option` as the options are parsed; the command line empties it before it parses.
TYPED_AS_FOLDERS: dict[Path, str] = {}


def path_option(text: str) -> Path:
    """A file or folder named on the command line; an empty name is refused.

    ``Path("")`` is ``Path(".")``: without this, ``--figures ''`` wrote
    the figures into the current folder and ``--csv ''`` was "'.' is a folder".
    A name typed with a trailing separator or ending in ``.`` or ``..`` keeps
    that it names a folder (``Path("out/")`` and ``Path("out/.")`` are
    ``Path("out")``), so that an output file given so is
    refused (:func:`check_output_paths`) instead of written as ``out``.
    """
    if not text:
        raise argparse.ArgumentTypeError("must not be empty, got ''")
    from paratrooper.io.files import names_folder

    path = Path(text)
    # Path drops a trailing '/' and '/.' ('keep.csv/.' is Path('keep.csv')): the name as typed is kept for the refusal
    if names_folder(text):
        TYPED_AS_FOLDERS[path] = text
    return path


class Spelled(argparse.Action):
    """Store an option's value and the spelling it was typed with (``<dest>_typed``), for an option with two names.

    ``plan --target-at`` was ``plan --target``, which is a local point in
    metres in ``dispersion`` and ``guide``: the old spelling is still taken,
    and its messages name what was typed.
    """

    def __call__(
        self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any, option_string: Any = None
    ) -> None:
        setattr(namespace, self.dest, values)
        setattr(namespace, f"{self.dest}_typed", option_string)


def flag(name: str) -> str:
    """A parameter's option spelling: ``deploy_altitude`` is ``--deploy-altitude``."""
    return "--" + name.replace("_", "-")


def typed_name(args: argparse.Namespace, dest: str) -> str:
    """The option of `dest` as the user typed it (:class:`Spelled`), or its own name."""
    return getattr(args, f"{dest}_typed", None) or flag(dest)


def number_option(text: str) -> float:
    try:
        return float(plain(text))
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text[:40]!r}") from None


class TypedWhole(int):
    """A whole number typed as a float (``1e30``), whose repr is the text typed: a limit's refusal echoes that.

    ``int(1e30)`` is 1000000000000000019884624838656, and ``int(1e308)`` has
    309 digits: neither is what the user wrote.
    """

    text: str

    def __new__(cls, value: int, text: str) -> TypedWhole:
        whole = super().__new__(cls, value)
        whole.text = text
        return whole

    def __getnewargs__(self) -> tuple[int, str]:  # type: ignore[override]
        # a pickle (a worker process's arguments) calls __new__ with these
        return int(self), self.text

    def __repr__(self) -> str:
        return repr(self.text[:40])

    def __str__(self) -> str:  # printed in a report, the number itself
        return int.__repr__(self)


def whole_option(text: str) -> int:
    try:
        return int(plain(text))
    except ValueError:
        pass
    from decimal import Decimal, InvalidOperation

    # 1e6 samples, 1000.0 iterations: a whole number written as a float, the number written and not its float
    # (12345678901234567.0 was the seed 12345678901234568, 12345678901234567.5 was taken as whole, and 1e400,
    # beyond a float, was "not a whole number")
    try:
        exact = Decimal(plain(text).strip())
    except (InvalidOperation, ValueError):
        exact = None
        try:  # an exponent beyond even Decimal's (1e99999999999999999999): its float says which way
            approximate = float(plain(text))
        except ValueError:
            approximate = math.nan
        if math.isinf(approximate):
            return TypedWhole(10**401 if approximate > 0 else -(10**401), text)
        if approximate == 0.0 and float(re.split("[eE]", plain(text).strip())[0]) == 0.0:
            return TypedWhole(0, text)  # 0e99999999999999999999
    if exact is not None and exact.is_finite() and exact == exact.to_integral_value():
        if exact.adjusted() > 400 and not exact.is_zero():  # beyond every limit, said of the text (1e999999999)
            return TypedWhole(10**401 if exact > 0 else -(10**401), text)
        return TypedWhole(int(exact), text)
    raise argparse.ArgumentTypeError(f"must be a whole number, got {text[:40]!r}")


def check_seed(seed: int | None) -> None:
    """Refuse a ``--seed`` outside 0 to :data:`~paratrooper.validation.MAX_SEED` (None: none given).

    Raises
    ------
    ParameterError
        Naming ``seed``.
    """
    from paratrooper.validation import MAX_SEED, shown

    if seed is not None and not 0 <= seed <= MAX_SEED:
        raise ParameterError("seed", f"must be a whole number from 0 to {MAX_SEED}, got {shown(seed)}")


def seed_or_fresh(seed: int | None) -> int:
    """The random generator's seed: `seed`, or without one a fresh one from the system's entropy, below 2⁶³.

    A fresh seed is printed by the command, so that its run can be made again.
    """
    if seed is not None:
        return seed
    import numpy as np

    return int(np.random.SeedSequence().entropy) % 2**63  # type: ignore[arg-type]  # an int when not given


def solve_failure(exc: BaseException) -> str:
    """A failed solve's message with the solve limit it names as the option typed (``--max-iter``), not the setting."""
    from paratrooper.gekko.session import SOLVE_LIMITS

    said = str(exc)
    for name in SOLVE_LIMITS:
        said = said.replace(f"({name})", f"({option_name(name)})")
    return said


def option_name(parameter: str) -> str:
    """The command-line spelling of a parameter named in a ParameterError."""
    name = parameter.removeprefix("numerics.").replace("_", "-")
    return f"--{name}" if name in OTHER_OPTIONS or name in option_parameters() else parameter


#: The option that places a jump on the map, over which its weather is read (or ``--at``): its exit.
EXIT_POINT = "exit"


def add_jump_options(
    parser: argparse.ArgumentParser, members: bool = True, point: str | tuple[str, str] = EXIT_POINT
) -> None:
    """The options that describe a jump, shared by every command that simulates one.

    One option for each parameter and setting of the scenario schema
    (:func:`option_parameters`), then the options that place the jump
    (``--heading``, ``--airspeed``), its weather and its gliding canopy.
    """
    group = parser.add_argument_group("jump (defaults: the 2021 report's jump, or the scenario file)")
    group.add_argument(
        "--scenario", type=Path, metavar="FILE.toml", help="read the jump from a TOML file; options override it"
    )
    add_parameter_options(group, option_parameters().values())
    # the options jump_from_args lays over the scenario: guide's whole jump has only its scenario's
    parser.set_defaults(jump_layer=tuple(p.name for p in option_parameters().values() if p.kind != "table"))
    group.add_argument(
        "--heading",
        type=number_option,
        metavar="DEG",
        help="aircraft's true track, for a speed,direction wind table or a point on the map [deg]",
    )
    group.add_argument(
        "--airspeed",
        type=number_option,
        metavar="M_S",
        help="aircraft's true airspeed [m/s], instead of --aircraft-speed (its ground speed along the track)",
    )
    add_weather_options(parser, members, point)
    add_glide_options(parser)


def add_parameter_options(group: Any, parameters: Iterable[Parameter], defaults: dict[str, Any] | None = None) -> None:
    """An option for each of the schema's `parameters` in `group`: its flag, type, metavar and help from its row.

    A numerical setting's help ends with its default: the row's, or the
    subcommand's own in `defaults` (``guide``'s solves have longer limits).
    """
    from paratrooper.scenario import schema

    defaults = defaults or {}
    for p in parameters:
        if p.kind == "choice":
            group.add_argument(p.flag, choices=p.choices, help=p.help)
        elif p.kind == "table":
            group.add_argument(p.flag, type=Path, metavar="FILE.csv", help=p.help)
        elif p.word is not None:
            group.add_argument(p.flag, type=_number_or(*p.word), metavar=p.metavar, help=p.help)
        elif p.name in schema.SETTINGS:
            default = defaults.get(p.name, p.default)
            if p.kind == "whole":
                group.add_argument(p.flag, type=whole_option, metavar="N", help=f"{p.help} (default {default})")
            else:
                text = f"{p.help} [{p.unit}] (default {default:g})"
                group.add_argument(p.flag, type=number_option, metavar=p.metavar, help=text)
        elif p.kind == "whole":
            group.add_argument(p.flag, type=whole_option, metavar="N", help=p.help)
        elif p.count > 1:
            group.add_argument(
                p.flag, type=number_option, nargs=p.count, metavar=("X", "Z"), help=f"{p.help} [{p.unit}]"
            )
        else:
            group.add_argument(p.flag, type=number_option, metavar=p.metavar, help=f"{p.help} [{p.unit}]")


def add_weather_options(
    parser: argparse.ArgumentParser, members: bool = True, point: str | tuple[str, str] = EXIT_POINT
) -> None:
    """``--weather FILE --time ISO [--member N | --members all] [--at LAT LON]``: the wind and air from a file.

    `point` is the option that places the jump on the map: its exit (:data:`EXIT_POINT`), plan's target,
    guide's exit of a whole jump or opening of a canopy flight (a pair).
    """
    parser.set_defaults(weather_point=point)
    places = point if isinstance(point, tuple) else (point,)
    said = ", ".join(f"--{p.replace('_', '-')}" for p in places)
    group = parser.add_argument_group(
        f"weather from a file (the extra paratrooper[weather]; the point is {said} or --at)"
    )
    group.add_argument(
        "--weather",
        type=Path,
        metavar="FILE",
        help="a forecast or reanalysis (NetCDF, GRIB) or a sounding: the jump's wind and atmosphere",
    )
    group.add_argument("--time", metavar="ISO", help="the time in the file, ISO 8601 (e.g. 2020-02-22T06:00Z)")
    which = group.add_mutually_exclusive_group()
    which.add_argument(
        "--member", type=whole_option, metavar="N", help="the ensemble member of a file that has members"
    )
    if members:  # a Monte Carlo draws one for each sample; simulate and guide fly one flight under one profile
        which.add_argument(
            "--members", choices=("all",), help="every member of the ensemble, one drawn for each sample"
        )
    group.add_argument(
        "--at",
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        help="the point the weather is read over, instead of the jump's own [degrees]",
    )


#: The options a weather reader's parameters are given by (the point's: :func:`weather_point`).
WEATHER_OPTIONS = {"weather": "--weather", "time": "--time", "member": "--member"}


@contextlib.contextmanager
def weather_errors(args: argparse.Namespace) -> Iterator[None]:
    """Name the option the user typed in a reader's error (``weather`` is ``--weather``, ``lat`` the point's option)."""
    try:
        yield
    except ParameterError as exc:
        from paratrooper.scenario.file import weather_key, wind_law_blamed

        scenario = getattr(args, "scenario", None)
        given = {**typed_parameters(args), "weather": getattr(args, "weather", None)}  # as typed: None, not typed
        law = wind_law_blamed(exc, given, scenario, spell=flag)
        if law is not exc:  # the weather's wind under the default law: the weather's, not --drag-law's
            raise law from None
        point = typed_name(args, next((o for o in _point_options(args) if getattr(args, o, None) is not None), "at"))
        names = dict(WEATHER_OPTIONS)
        for key in WEATHER_OPTIONS:  # what the scenario's [weather] gave, not an option typed
            swept = key == "time" and getattr(args, "times", None)
            if scenario is not None and getattr(args, key, None) is None and not swept:
                names[key] = weather_key(key, scenario) or key
        option = {**names, "lat": point, "lon": point}.get(exc.parameter)
        if option is None:
            raise
        raise exc.renamed(option) from None


def track_heading(args: argparse.Namespace) -> float | None:
    """The aircraft's true track [degrees]: ``--heading``, or the scenario's ``heading``; None without either.

    A scenario's ``heading`` is the aircraft's track (``examples/windy.toml``):
    it places the jump on the map (``--exit``, ``plan``) as ``--heading`` does.
    """
    if args.heading is not None or getattr(args, "scenario", None) is None:
        return args.heading
    from paratrooper.scenario.file import scenario_heading

    return scenario_heading(args.scenario)


def weather_point(args: argparse.Namespace) -> tuple[float, float]:
    """The point the weather is read over: ``--at``, or the jump's ``--exit``, ``--open-at`` or ``--target-at``.

    Held to the pole rule of every point (:func:`~paratrooper.io.geo.check_track_point`): a
    wind's true direction, and the true heading it is flown on, mean nothing at a pole.
    """
    from paratrooper.io.geo import check_track_point

    for option in _point_options(args):
        point = getattr(args, option, None)
        if point is not None:
            checked = check_track_point(typed_name(args, option), point[0], point[1])
            return checked.lat, checked.lon
    # the option that places this subcommand's jump: simulate was told to give --target-at, which it does not
    # take, and dispersion --target-at, which needs an --exit
    places: str | tuple[str, str] = getattr(args, "weather_point", EXIT_POINT)
    if isinstance(places, tuple):  # guide: a whole jump by its exit, a canopy flight by its opening
        places = places[0] if getattr(args, "scenario", None) is not None else places[1]
    # a scenario's [weather] was blamed on --weather, which was not typed
    named = "--weather" if getattr(args, "weather", None) is not None else f"file in the [weather] of {args.scenario}"
    raise ParameterError(named, f"needs the point: give --{places.replace('_', '-')} LAT LON (or --at LAT LON)")


def _point_options(args: argparse.Namespace) -> tuple[str, ...]:
    """The options that may give the weather's point, in the order they are looked for (:func:`weather_point`, :func:`weather_errors`)."""
    # --target is a local point in metres; --target-at is a latitude and longitude in every subcommand
    return ("at", "exit", "open_at", "target_at")


def check_weather_given(args: argparse.Namespace) -> None:
    """Refuse an option of a weather file (``--time``, ``--member``, ``--members``, ``--at``) given without one.

    Called by :func:`weather_from_args`, and before a subcommand's checks
    that would ask for something else first: ``plan --members all`` asked
    for a drop zone, then, given one, for the file the members are in.
    """
    if getattr(args, "weather", None) is not None or _scenario_weather(args) is not None:
        return
    if getattr(args, "times", None) is not None:  # plan --groups --times asked for one --time, then refused it
        raise ParameterError("--times", "sweeps the times of a weather file: give --weather FILE")
    for option in ("time", "member", "members", "at"):
        if getattr(args, option, None) is not None:
            raise ParameterError(f"--{option}", "applies to a weather file: give --weather FILE")


def check_weather_options(args: argparse.Namespace) -> None:
    """Refuse a wind or atmosphere option (:data:`~paratrooper.scenario.file.WEATHER_GIVES`) beside a weather file.

    Raises
    ------
    ParameterError
        ``--weather``, naming the option to leave out.
    """
    from paratrooper.scenario.file import WEATHER_GIVES

    for option in WEATHER_GIVES:
        if getattr(args, option, None) is not None:
            spelled = flag(option)
            if getattr(args, "weather", None) is None:  # the scenario's own [weather] was called --weather
                raise ParameterError(
                    spelled, f"{weather_source(args)} gives the wind and the atmosphere: leave {spelled} out"
                )
            raise ParameterError("--weather", f"gives the wind and the atmosphere: leave {spelled} out")


def weather_from_args(args: argparse.Namespace, times: list[str] | None = None) -> Any:
    """The weather file the options ask for (:class:`~paratrooper.weather.use.Weather`), checked; None without one.

    The file's times, members and the point are checked before any work:
    a time outside the file, a member it does not have, ``--member`` with
    ``--members``. `times` are a sweep's (``plan --times``), checked in the
    same way; then ``--time`` is not needed.
    """
    from paratrooper.weather import use

    path = getattr(args, "weather", None)
    scenario = _scenario_weather(args)
    sweep = getattr(args, "times", None)
    sweeping = times is None and sweep is not None
    if sweeping:
        if path is None and scenario is None:
            raise ParameterError("--times", "sweeps the times of a weather file: give --weather FILE")
        if args.time is not None:
            raise ParameterError("--time", "give either --time (one time) or --times START END (a sweep), not both")
    if path is None and scenario is not None:
        path = scenario["file"]
    if path is None:
        check_weather_given(args)
        return None
    from paratrooper.scenario.file import check_weather_gives

    check_weather_options(args)
    if getattr(args, "scenario", None) is not None and getattr(args, "weather", None) is None:
        # the scenario's own wind or atmosphere beside its own [weather]: the file contradicts itself (a typed
        # --weather wins over the scenario's wind and atmosphere, as every option wins over its key)
        check_weather_gives(args.scenario, "[weather]")
    time = args.time if args.time is not None else (scenario or {}).get("time")
    member = args.member if args.member is not None else (scenario or {}).get("member")
    if times is None and not sweeping and time is None:
        if getattr(args, "weather", None) is None:  # the scenario's own [weather], no option typed
            raise ParameterError(
                f"[weather] of {args.scenario}",
                'needs the time to read: give time = "ISO" (e.g. "2020-02-22T06:00Z") in it, or --time',
            )
        raise ParameterError("--time", "--weather needs the time to read: give --time ISO (e.g. 2020-02-22T06:00Z)")
    if track_heading(args) is None:  # typed, or the scenario's own track
        raise ParameterError(
            "--heading",
            f"{weather_source(args)} needs the aircraft's true track, to turn the file's winds into the jump's axes: "
            f"{heading_advice(args)}",
        )
    lat, lon = weather_point(args)
    with weather_errors(args):
        info = use.describe_file(path)
        if sweeping:
            assert sweep is not None
            # its ends in the file before its count: a longer --every does not bring an end into the file
            ends = [use.iso_time(use.parse_time(end, "--times")) for end in sweep]
            use.check_times(info, ends, path, "--times")
            times = use.sweep_times(sweep[0], sweep[1], getattr(args, "every", None) or "1h", names=use.SWEEP_OPTIONS)
        wanted = list(times) if times is not None else [use.iso_time(use.parse_time(time, "time"))]
        use.check_times(info, wanted, path, "--times" if times is not None else "time")
        use.check_member(info, member, path)
    members: tuple[int, ...] = ()
    if getattr(args, "members", None) == "all":
        members = use.file_members(info)
        if not members:
            from paratrooper.weather.interpolate import file_name

            raise ParameterError(
                "--members",
                f"{file_name(path)} has no ensemble members: leave out --members all, or give an ensemble file",
            )
    return use.Weather(Path(path), wanted[0], lat, lon, member, members)


def weather_source(args: argparse.Namespace) -> str:
    """Where the weather comes from, as a refusal names it: ``--weather``, or a scenario's own ``[weather]``.

    The scenario's own was called ``--weather``, an option nobody typed.
    """
    return "--weather" if getattr(args, "weather", None) is not None else f"the [weather] of {args.scenario}"


def exit_advice(args: argparse.Namespace) -> str:
    """What a refusal for a missing exit on the map advises: ``--exit LAT LON``, and ``--heading`` unless it is known.

    The track is known when typed or set by the scenario: asking for ``--heading`` there sent a user with a
    scenario's heading to type it again.
    """
    from paratrooper.scenario.file import scenario_heading

    scenario = getattr(args, "scenario", None)
    known = getattr(args, "heading", None) is not None or (
        scenario is not None and scenario_heading(scenario) is not None
    )
    return "give --exit LAT LON" if known else "give --exit LAT LON and --heading DEG (the aircraft's true track)"


def heading_advice(args: argparse.Namespace) -> str:
    """What a refusal for a missing aircraft's track advises: ``--heading``, or the scenario's ``heading`` if there is one."""
    give = "give --heading DEG (0 to 360)"
    return f"{give}, or heading in the scenario" if getattr(args, "scenario", None) is not None else give


def _weather_heading(args: argparse.Namespace) -> float:
    """The track the weather's winds are turned onto: typed or the scenario's (:func:`weather_from_args` required one)."""
    heading = track_heading(args)
    assert heading is not None, "weather_from_args refuses a weather file without a track"
    return heading


def _scenario_weather(args: argparse.Namespace) -> dict[str, Any] | None:
    """A scenario's ``[weather]`` table (:func:`paratrooper.scenario.file.scenario_weather`), if it has one."""
    if getattr(args, "scenario", None) is None:
        return None
    from paratrooper.scenario.file import scenario_weather

    return scenario_weather(args.scenario)


def _number_or(word: str, value: Any):
    def parse(text: str) -> Any:
        if text == word:
            return value
        try:
            number = float(plain(text))
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number or '{word}', got {text[:40]!r}") from None
        if not math.isfinite(number):
            # the word is what the command line takes for its value: 1e400, a typo for 1e4, ran to the ground
            raise argparse.ArgumentTypeError(f"must be a finite number or '{word}', got {text[:40]!r}")
        return number

    return parse


def jump_from_args(args: argparse.Namespace) -> Jump:
    """The jump described by the options, the one way every subcommand builds its jump.

    The report's jump, the scenario file over it, the options over the
    scenario (:func:`option_parameters`), the aircraft's airspeed, the
    weather, and the gliding canopy of ``--canopy`` and its options (on the
    vector drag law unless ``--drag-law`` says otherwise). A jump that is not
    the report's is named after its scenario file, or ``custom`` without one,
    so that nothing else is titled ``'report'``.

    What differs between subcommands is said by their parsers' defaults, not
    asked of the subcommand's name: ``jump_layer``, the schema's parameters
    that are options (:func:`add_jump_options`; ``guide`` has none: its whole
    jump is its scenario's), ``target_on_map`` (``plan``: the target, and
    so the jump, is on the map, as it is with ``--exit``) and ``to_the_ground``
    (``plan``, ``dispersion``: the jump runs to the ground unless
    ``--duration`` is typed).
    """
    from paratrooper.physics.presets import ROUND_PRESETS
    from paratrooper.scenario.file import read_scenario

    # before the jump is made: its own checks of a lone size said "give both", both being refused here
    drag = [k for k in ("drag_open", "canopy_diameter", "canopy_cd") if _given(args, k) is not None]
    if args.canopy is not None and drag:
        # the preset replaced the canopy the drag options describe, and they were dropped without a word
        raise ParameterError(
            option_name(drag[0]), f"gives the canopy's drag, which --canopy {args.canopy} sets: give one of them"
        )
    gliding = args.canopy is not None and args.canopy not in ROUND_PRESETS
    if gliding and _given(args, "fill_time") == "auto":
        raise ParameterError(
            "--fill-time",
            "'auto' is Knacke's estimate for a round canopy: give a gliding canopy's fill time in seconds",
        )
    # a gliding canopy flies on the vector law
    drag_law = _given(args, "drag_law")
    drag_law = drag_law if drag_law is not None or not gliding else "vector"
    if getattr(args, "weather", None) is not None or (
        args.scenario is not None and "weather" in read_scenario(args.scenario)
    ):
        # before the jump is made: an option the file replaces is no part of the jump, to be checked against it
        check_weather_options(args)
    return _glide_jump(args, _flat_jump(args, drag_law), drag_law)


#: The parameters that go together: a canopy's size is its diameter and its drag coefficient.
PAIRED = (("canopy_diameter", "canopy_cd"), ("canopy_cd", "canopy_diameter"))


def _varied_partner(
    args: argparse.Namespace, layer: dict[str, Any], data: dict[str, Any]
) -> tuple[dict[str, Any], dict[str, str]]:
    """The centre of a varied parameter whose partner is given (``--canopy-diameter 7 --vary canopy-cd=...``, or in the scenario), and where it was given.

    The base jump needs the pair whole: ``--canopy-diameter 7`` alone was
    refused as needing ``--canopy-cd``, and the ``--canopy-cd`` asked for was
    then refused beside the varied one. The draws replace the centre in each sample.
    """
    if not hasattr(args, "vary"):  # a subcommand that draws nothing
        return {}, {}
    from paratrooper.scenario.file import read_scenario

    scenario = read_scenario(args.scenario) if args.scenario is not None else {}
    uncertainty, where = uncertainty_of(args, scenario, needed=False)
    _check_typed_replaced(args, uncertainty, where)
    partner = {
        b: float(uncertainty[b].center)
        for a, b in PAIRED
        if (layer.get(a) is not None or data.get(a) is not None)
        and layer.get(b) is None
        and data.get(b) is None
        and b in uncertainty
    }
    return partner, {k: where[k] for k in partner}


def _check_typed_replaced(args: argparse.Namespace, uncertainty: dict[str, Any], where: dict[str, str]) -> None:
    """Refuse a varied parameter that replaces an option typed beside it, whatever its value, before the jump is made.

    Typed at the report's own value (``--drag-freefall 0.2``), the jump cannot
    tell it from the default a draw replaces, and it was dropped without a
    word; typed beside a varied partner (``--vary canopy-diameter --canopy-cd
    0.56 --drag-open 10``), the jump was refused as lacking the pair it was given.
    """
    from paratrooper.scenario.schema import COMBINED, cleared_by

    typed = [k for k, v in typed_parameters(args).items() if v is not None]  # in the options' order
    for name in uncertainty:
        cleared = set(cleared_by({name})) - set(COMBINED) - set(uncertainty)
        replaced = [option_name(key) for key in typed if key in cleared]
        if getattr(args, "canopy", None) is not None and "glide_canopy" in cleared:
            replaced.append("--canopy")  # the gliding canopy's own option, no parameter of the schema
        if replaced:
            raise ParameterError(
                where.get(name, f"uncertainty {name!r}"),
                f"varies {name}, which replaces the typed {' and '.join(replaced)}: give one of them",
            )


def _given(args: argparse.Namespace, name: str) -> Any:
    """An option's value, None if not given or if the subcommand has no such option."""
    return getattr(args, name, None)


def _scenario_takes_heading(path: Path | None) -> bool:
    """Whether a scenario takes a typed heading off the map: its speed,direction table file, ``[weather]`` or own heading.

    Its own heading is its winds' frame, which the typed one must match (:func:`~paratrooper.angles.check_frame`).
    """
    if path is None:
        return False
    from paratrooper.physics.wind import wind_table_layout
    from paratrooper.scenario.file import read_scenario, scenario_heading

    # asked once the jump is made of the scenario: its keys and its table file have been read without fault
    raw = read_scenario(path)
    table = raw.get("wind_table")
    if raw.get("weather") is not None or scenario_heading(path) is not None:  # `heading = false` sets none
        return True
    return isinstance(table, str) and wind_table_layout(Path(path).parent / table) == "speed,direction"


def _flat_jump(args: argparse.Namespace, drag_law: str | None) -> Jump:
    """The jump of the scenario and the options, under the weather, before its gliding canopy."""
    from paratrooper.scenario import schema
    from paratrooper.scenario.file import (
        SET_BY,
        apply_layer,
        blamed_on_file,
        check_overridden,
        read_scenario,
        scenario_data,
    )
    from paratrooper.scenario.jump import REPORT_JUMP, UNUSED_INSTEAD, Jump, output_step_unused
    from paratrooper.validation import check_heading

    # a heading also places the jump on the map (plan, --exit), where a component table needs none
    geographic = getattr(args, "target_on_map", False) or getattr(args, "exit", None) is not None
    # a typed --wind-table takes the scenario's heading as it takes a typed one, and a typed --weather, whose
    # winds are on the map, the track it is flown on
    takes_heading = geographic or any(_given(args, o) is not None for o in ("wind_table", "weather"))
    if args.scenario is not None:
        if not getattr(args, "flies_loads", False) and "groups" in read_scenario(args.scenario):
            # the base jump was flown, which is none of the load's groups, without a word
            raise ParameterError(
                f"[[groups]] in {args.scenario}",
                "is a load of groups, which `paratrooper plan` flies; this subcommand takes one jump",
            )
        try:
            from paratrooper.scenario.file import WINDS

            # the winds typed (a weather file gives them all) replace the scenario's, whose frame is then no matter
            typed = (
                WINDS
                if getattr(args, "weather", None) is not None
                else [w for w in WINDS if _given(args, w) is not None]
            )
            data = scenario_data(args.scenario, args.heading, on_map=takes_heading, typed=typed)
        except ParameterError as exc:
            raise blamed_on_file(exc, args.scenario, {"heading"} if args.heading is not None else set()) from None
        if getattr(args, "weather", None) is not None:
            data = _without_weather_gives(data)
    else:
        data = REPORT_JUMP.to_dict()
    given = typed_parameters(args)
    given["drag_law"] = drag_law
    layer = {k: v for k, v in given.items() if v is not None and k not in schema.SETTINGS}
    if getattr(args, "heading", None) is not None:  # the true direction of x, kept by the jump
        layer["heading"] = args.heading
    from paratrooper.physics.presets import ROUND_PRESETS

    if getattr(args, "canopy", None) in ROUND_PRESETS:
        # the preset's size under the options typed (jump_from_args refused a drag option beside it): its
        # 'auto' fill time and added mass apply to it (over the report's lumped canopy, --fill-time auto
        # "needed the canopy size"); _glide_jump puts the preset in place
        preset = ROUND_PRESETS[args.canopy]
        layer = {"canopy_diameter": preset.diameter, "canopy_cd": preset.cd, **layer}
    if _given(args, "wind_table") is not None:
        from paratrooper.physics.wind import read_wind_table

        heading = track_heading(args)
        try:
            # a scenario's heading beside a typed component table is the track its components are along
            frame = geographic or (args.heading is None and heading is not None)
            layer["wind_table"] = read_wind_table(args.wind_table, heading, on_map=frame)
        except ParameterError as exc:
            if exc.parameter != "heading" or args.heading is not None or heading is None:
                raise
            raise exc.renamed(f"heading in {args.scenario}") from None
    if getattr(args, "atmosphere_table", None) is not None:
        from paratrooper.physics.atmosphere import read_atmosphere_table

        if _given(args, "atmosphere") is not None:
            raise ParameterError(
                "--atmosphere-table", f"give either --atmosphere {args.atmosphere} or --atmosphere-table, not both"
            )
        layer.update(atmosphere="table", atmosphere_table=read_atmosphere_table(args.atmosphere_table))
    if args.heading is not None:
        check_heading("--heading", args.heading)
    layer["numerics"] = {k: v for k, v in given.items() if v is not None and k in schema.SETTINGS}
    scenario_duration = args.scenario is not None and "duration" in read_scenario(args.scenario)
    if getattr(args, "to_the_ground", False) and "duration" not in layer and not scenario_duration:
        # plan and dispersion run every jump to the ground: the report's 60-s simulate is not theirs to bound by
        # (a scenario's own duration is its, as a typed one: it was dropped without a word)
        data = {**data, "duration": math.inf}
    if args.scenario is not None:
        check_overridden(args.scenario, layer)
    partner, partner_where = _varied_partner(args, layer, data)
    table = data.get("glide_canopy")
    typed_changes = canopy_changes(args)
    turn_rate_typed = "max_turn_rate" in typed_changes
    replaced = getattr(args, "steers", False) or _given(args, "heading_programme") is not None
    if turn_rate_typed and replaced and isinstance(table, dict) and "heading_programme" in table:
        # the scenario's programme is never flown: guide works out its own, a typed --heading-programme replaces
        # it (_glide_jump), and a typed --max-turn-rate refused the run for it, where --canopy of the same preset
        # solved (otherwise guide's jump is simulate's, the programme checked against the rate it flies at)
        table = {k: v for k, v in table.items() if k != "heading_programme"}
        data = {**data, "glide_canopy": table}
    changes = typed_changes if getattr(args, "canopy", None) is None else {}
    if isinstance(table, str) and changes:  # a preset by its name (glide_canopy = "sport"): the options go over it
        table = {"preset": table}
    if isinstance(table, dict) and changes:
        # the options change the scenario's gliding canopy (_glide_jump): checked as the file gave it, a brake
        # point faster than the file's trim was refused although --canopy-airspeed made it the slower
        data = {**data, "glide_canopy": {**table, **changes}}
    from paratrooper.physics.glide import PRESETS

    if getattr(args, "canopy", None) in (*PRESETS, "glide"):
        # the gliding canopy in place (_glide_jump sets it) while the jump is checked: its airspeed follows the
        # density, so --atmosphere isa and --air-density apply to it ("lumped coefficients already include the air
        # density" was said of the lumped round canopy it replaces, where a scenario's glide_canopy of the same
        # canopy ran); --canopy glide's own, made of its options, names them as typed when they are wrong
        data = {k: v for k, v in data.items() if k not in ("drag_open", "canopy_diameter", "canopy_cd")}
        glide = _options_canopy(args).to_dict()  # a preset with the canopy options typed: checked as it flies
        data["glide_canopy"] = glide
    merged = apply_layer(apply_layer(data, partner) if partner else data, layer)
    try:
        jump = Jump.from_dict(merged)
    except ParameterError as exc:
        if exc.parameter in partner:
            raise ParameterError(
                partner_where[exc.parameter], f"its centre {partner[exc.parameter]:g} is not allowed: {exc.message}"
            ) from None
        if exc.parameter == "numerics.output_step" and exc.message == output_step_unused("fast", UNUSED_INSTEAD):
            # the library's rule, in the command line's words
            check_output_step(args, jump_fidelity="fast")
        # a parameter the jump lacks (no deploy trigger at all) is not out of a typed one's range
        # nor is a scenario's value wrong by itself (deploy_time = true was "--duration: 5 leaves the --deploy-time
        # out of range")
        from paratrooper.scenario.file import wind_law_blamed

        law = wind_law_blamed(exc, layer, args.scenario, spell=flag)
        if law is not exc:  # the wind given names the law nobody gave
            raise law from None
        own = args.scenario is not None and _wrong_alone(args.scenario, exc.parameter)
        blamed = exc if merged.get(exc.parameter, 0) is None or own else typed_blamed(exc, layer, merged, args.scenario)
        setter = SET_BY.get(blamed.parameter)
        if setter is not None and layer.get(setter) is not None:
            blamed = blamed.renamed(flag(setter))
        blamed = glide_mass_blamed(blamed, args, jump_from_args)
        key = blamed.parameter.removeprefix("glide_canopy.")
        if key != blamed.parameter and key in changes:
            # a canopy option typed over the scenario's canopy is the option's ("glide_canopy.max_turn_rate in
            # FILE" was said of --max-turn-rate 1000)
            blamed = blamed.renamed(_glide_option(key))
        if key != blamed.parameter and changes:
            # a bound the file's canopy exceeds may be a typed one ("the canopy's max_turn_rate of 5" was said of
            # a scenario's heading programme under --max-turn-rate 5)
            blamed = ParameterError(blamed.parameter, _canopy_words(blamed.message, changes))
        if args.scenario is not None:
            blamed = blamed_on_file(blamed, args.scenario, {*layer, *layer["numerics"]}, merged)
        raise blamed from None
    if args.heading is not None and not takes_heading and not _scenario_takes_heading(args.scenario):
        # a scenario's components (inline, wind_x) took it without a word: the same rule whatever writes the winds,
        # once the scenario's own faults are named by it (they were hidden behind this refusal)
        raise ParameterError("heading", "applies to a speed,direction wind table or --exit only: give --wind-table")
    if args.scenario is None and jump.name == REPORT_JUMP.name:
        same = jump.with_(numerics=REPORT_JUMP.numerics) == REPORT_JUMP
        if not same:
            jump = jump.with_(name="custom")
    jump = with_weather_args(args, jump)
    airspeed = getattr(args, "airspeed", None)
    if airspeed is not None:
        from paratrooper.planning.plan import ground_speed

        if _given(args, "aircraft_speed") is not None:
            raise ParameterError(
                "airspeed", "give either --airspeed (true airspeed) or --aircraft-speed (ground speed), not both"
            )
        # in the wind the jump flies: the weather's, which replaced the scenario's (its table gave 32.67 m/s)
        jump = jump.with_(aircraft_speed=ground_speed(jump, airspeed))
    # a parameter varied is checked with the distributions (check_centres); one that a drawn wind
    # makes active is no more inert here
    check_inert(jump, layer, args.scenario, drawn=varied_names(args), replaced=replaced_by_weather(args))
    return jump


def varied_names(args: argparse.Namespace) -> set[str]:
    """The parameters a Monte Carlo draws: ``--vary``'s names and the scenario's ``[uncertainty]`` keys."""
    names = {text.split("=", 1)[0].strip().replace("-", "_") for text in getattr(args, "vary", None) or ()}
    if getattr(args, "scenario", None) is not None:
        from paratrooper.scenario.file import read_scenario

        table = read_scenario(args.scenario).get("uncertainty")
        if isinstance(table, dict):
            names |= set(table)
    if getattr(args, "members", None) is not None:
        names.add("member")
    return names


def check_inert(
    jump: Jump,
    typed: dict[str, Any],
    scenario: Path | None = None,
    varied: dict[str, str] | None = None,
    drawn: set[str] | None = None,
    replaced: Collection[str] = (),
) -> None:
    """Refuse a wind parameter, typed, in the `scenario` file or varied, that changes nothing in `jump`.

    `typed` holds the options' parameters (None: not typed); `varied` the
    uncertain parameters, by where each was given (:func:`uncertainty_of`);
    `replaced` the scenario's keys a typed ``--weather`` replaced
    (:func:`replaced_by_weather`), no part of `jump` to be checked against it.
    A power law's exponent under a uniform wind, a scale of no wind: given,
    they leave every number as it was (:func:`paratrooper.scenario.jump.inert_parameters`).

    Raises
    ------
    ParameterError
        Named by the option, by the key and the file, or by where the distribution was given.
    """
    from paratrooper.scenario.jump import changes_nothing, inert_beside, varies_nothing

    varied = varied or {}
    inert = inert_beside(jump.flat, {*varied, *(drawn or ())})
    file_keys: set[str] = set()
    if scenario is not None:
        from paratrooper.scenario.file import inert_in_file, read_scenario

        file_keys = inert_in_file(read_scenario(scenario), inert, replaced)
    for name, reason in inert.items():
        if typed.get(name) is not None:
            raise ParameterError(option_name(name), changes_nothing(reason))
        if name in file_keys:
            raise ParameterError(f"{name} in {scenario}", changes_nothing(reason))
        if name in varied:
            raise ParameterError(varied[name], varies_nothing(name, reason))


#: The gliding canopy's numbers as options: (help, unit), by option name.
CANOPY_OPTIONS = {
    "airspeed": ("horizontal airspeed at the reference density", "m/s"),
    "glide-ratio": ("horizontal over vertical air-relative speed", "-"),
    "max-turn-rate": ("largest rate of turn", "degrees/s"),
    "reference-density": ("air density at which the airspeed is given (default 1.225)", "kg/m³"),
    "roll-time": ("time from straight flight to the full turn rate (default 0)", "s"),
    "brakes": ("brake setting from 0 (off) to 1 (full)", "-"),
    "brake-airspeed": ("horizontal airspeed at full brakes", "m/s"),
    "brake-glide-ratio": ("glide ratio at full brakes", "-"),
}


def unit_metavar(unit: str) -> str:
    """An option's placeholder for a unit: ``m/s`` is ``M_S``, ``-`` is ``X``."""
    return unit.upper().replace("/", "_").replace("²", "2").replace("³", "3").replace("-", "X")


def add_canopy_options(parser: argparse.ArgumentParser, default: str | None) -> None:
    """``--canopy`` and the gliding canopy's numbers, shared by ``guide`` and every jump (`default` None)."""
    from paratrooper.physics.glide import PRESETS
    from paratrooper.physics.presets import ROUND_PRESETS

    guide = default is not None
    # a jump flies a round preset too; guide steers, so only gliding canopies
    choices = ["glide", *sorted(PRESETS), *([] if guide else sorted(ROUND_PRESETS))]
    group = parser.add_argument_group(
        "gliding canopy ('glide' takes --airspeed, --glide-ratio and --max-turn-rate; a preset is changed by them)"
        if guide
        else "gliding canopy instead of the round one ('glide' takes --canopy-airspeed, --glide-ratio and "
        "--max-turn-rate; a preset, or the scenario's glide_canopy, is changed by them)"
    )
    text = (
        f"canopy (default {default})"
        if guide
        else "fly a preset canopy after the free fall: a gliding one, or the round t10 or t11"
    )
    group.add_argument("--canopy", choices=choices, default=default, help=text)
    # a jump's --airspeed is the aircraft's: there the canopy's is --canopy-airspeed only; guide steers it
    parser.set_defaults(canopy_airspeed_option="--airspeed" if guide else "--canopy-airspeed", steers=guide)
    for option, (text, unit) in CANOPY_OPTIONS.items():
        names = [f"--{option}"]
        if option == "airspeed":
            names = ["--airspeed", "--canopy-airspeed"] if guide else ["--canopy-airspeed"]
        group.add_argument(
            *names,
            dest=f"glide_{option.replace('-', '_')}",
            type=number_option,
            metavar=unit_metavar(unit),
            help=f"{text} [{unit}]",
        )


def add_glide_options(parser: argparse.ArgumentParser) -> None:
    """A jump's options for a gliding canopy after the free fall: the canopy's and ``--heading-programme``."""
    add_canopy_options(parser, default=None)
    parser.add_argument(
        "--heading-programme",
        metavar="DEG|FILE.csv",
        help="gliding canopy's heading from the opening: a constant [degrees from +x toward +z], "
        "or a CSV file of t,heading rows (time since full inflation, the end of the fill [s], degrees; linear between rows)",
    )


def canopy_changes(args: argparse.Namespace) -> dict[str, Any]:
    """The gliding canopy's numbers given as options."""
    changes = {o.replace("-", "_"): getattr(args, "glide_" + o.replace("-", "_")) for o in CANOPY_OPTIONS}
    return {k: v for k, v in changes.items() if v is not None}


def canopy_from_args(args: argparse.Namespace, base: Any = None, **more: Any) -> Any:
    """The canopy of ``--canopy`` (or `base` without it) changed by the options and `more`."""
    from paratrooper.physics.glide import PRESETS, GlideCanopy

    changes = {**canopy_changes(args), **more}
    if args.canopy == "glide":
        for name in ("airspeed", "glide_ratio", "max_turn_rate"):
            if name not in changes:
                raise ParameterError(name, f"is needed with --canopy glide (or use a preset: {', '.join(PRESETS)})")
    try:
        if args.canopy == "glide":
            canopy = GlideCanopy(name="glide", **changes)
        else:
            canopy = (PRESETS[args.canopy] if args.canopy is not None else base).with_(**changes)
    except ParameterError as exc:
        if not set(changes) & {exc.parameter, *re.findall(r"\b[a-z_]+\b", exc.message)}:
            raise  # the canopy's own (a scenario's), not an option's
        # the canopy names its keys; the user typed options: "give brake_airspeed" was "give --brake-airspeed"
        # (the parameter is named by the caller, as its parser spells it: the canopy's airspeed is
        # --canopy-airspeed beside an aircraft's --airspeed)
        raise ParameterError(exc.parameter, _canopy_words(exc.message, GLIDE_OPTION_NAMES)) from None
    check_brake_point(args, canopy)
    return canopy


def _canopy_words(message: str, keys: Iterable[str]) -> str:
    """`message` with the gliding canopy's `keys` it names spelt as their options (``--max-turn-rate``).

    The canopy's airspeed stays a word: its option (``--canopy-airspeed``) is not how the messages' prose says it.
    """
    names = {key: GLIDE_OPTION_NAMES[key] for key in keys if key in GLIDE_OPTION_NAMES and key != "airspeed"}
    return re.sub(r"\b[a-z_]+\b", lambda m: names.get(m.group(0), m.group(0)), message)


def check_brake_point(args: argparse.Namespace, canopy: Any) -> None:
    """Refuse a full-brake point typed for a canopy flown with its brakes off: it changes nothing.

    The brakes (``--brakes``, or a scenario's canopy's) interpolate the
    polar toward the full-brake point; at 0 the canopy flies its trim, and
    the point given is dropped without a word.
    """
    if canopy.brakes != 0.0:
        return
    for name in ("brake_airspeed", "brake_glide_ratio"):
        if getattr(args, f"glide_{name}") is not None:
            option = GLIDE_OPTION_NAMES[name]
            raise ParameterError(
                option,
                "is the full-brake point, and the canopy flies with its brakes off: "
                f"give --brakes B (above 0, up to 1) too, or leave {option} out",
            )


def _read_programme(text: str) -> Any:
    """A constant heading or a table from a CSV file with a header ``t,heading``.

    The file is read as a wind table is (:func:`~paratrooper.io.files.table_lines`):
    blank lines and lines starting with ``#`` are left out.
    """
    from paratrooper.io.files import read_text, table_lines

    try:
        return float(plain(text))
    except ValueError:
        pass
    if not text:  # Path('') is the current folder
        raise ParameterError("--heading-programme", "must be a heading [degrees] or a CSV file's name, got ''")
    # a BOM (some Windows editors write one) is dropped, as a wind table's is
    text_read = read_text(text, "--heading-programme", "utf-8-sig")
    lines = table_lines(text_read)
    header = [h.strip().lower() for h in lines[0][1]] if lines else []
    if header != ["t", "heading"]:  # a third column was dropped without a word
        raise ParameterError("--heading-programme", f"{text!r} must start with a header row t,heading (two columns)")
    where = repr(text)
    rows = []
    for number, row in lines[1:]:
        if len(row) != 2:
            raise ParameterError("--heading-programme", f"line {number} of {where} has {len(row)} cells, not t,heading")
        rows.append([check_cell("--heading-programme", row[k], name, number, where) for k, name in enumerate(header)])
    return rows


#: The options of a jump's gliding canopy, by the parameter its errors name (the airspeed's: its parser's).
GLIDE_OPTION_NAMES = {
    **{o.replace("-", "_"): f"--{o}" for o in CANOPY_OPTIONS},
    "heading_programme": "--heading-programme",
}


def _glide_option(name: str) -> str:
    """The option a jump's gliding-canopy parameter `name` is typed as (its airspeed is ``--canopy-airspeed``:
    a jump's ``--airspeed`` is the aircraft's)."""
    return "--canopy-airspeed" if name == "airspeed" else GLIDE_OPTION_NAMES[name]


def _glide_jump(args: argparse.Namespace, jump: Jump, drag_law: str | None) -> Jump:
    """`jump` with the gliding canopy of the options, if any.

    ``--canopy`` puts a preset (or ``glide``) in place of the jump's canopy;
    without it the canopy options and ``--heading-programme`` change the
    scenario's gliding canopy.
    """
    from paratrooper.physics.glide import GlideCanopy
    from paratrooper.physics.presets import ROUND_PRESETS, round_preset

    programme, fill = _given(args, "heading_programme"), _given(args, "fill_time")
    if args.canopy in ROUND_PRESETS:
        gliding_options = [*canopy_changes(args), *(["heading_programme"] if programme is not None else [])]
        if gliding_options:
            # named by the option typed, as without --canopy: "--canopy: t10 is a round canopy" named none
            first = gliding_options[0]
            option = _glide_option(first)
            raise ParameterError(option, f"is a gliding canopy's option, and --canopy {args.canopy} is a round canopy")
        if jump.flat["glide_canopy"] is not None:
            raise ParameterError("--canopy", f"{args.canopy} is a round canopy, and the scenario gives a glide_canopy")
        return jump.with_(canopy=round_preset(args.canopy, fill, _given(args, "added_mass")))
    given = args.canopy is not None or canopy_changes(args) or programme is not None
    # a scenario's gliding canopy takes --fill-time as its own (0 too: it opens at once)
    given = given or (fill is not None and isinstance(jump.canopy, GlideCanopy))
    if not given:
        return jump
    if args.canopy is None and not isinstance(jump.canopy, GlideCanopy):
        # named by the option typed: that is the one the user looks for in the message
        typed = next(iter(canopy_changes(args)), None)
        option = _glide_option("heading_programme" if typed is None else typed)
        raise ParameterError(option, "is a gliding canopy's option: it needs --canopy glide, mc6, ram-air or sport")
    from paratrooper.scenario.jump import check_no_added_mass

    # guide steers the canopy, and so does plan's reachable area (its farthest flights)
    steered = args.steers or getattr(args, "reachable_area", None) is not None
    if args.glide_roll_time is not None and not steered:
        # a jump flies its programme's turn rates as given: the roll time bounds how fast guide changes them
        raise ParameterError(
            "--roll-time",
            "bounds how fast the guidance changes the turn rate (paratrooper guide, plan --reachable-area); a jump "
            "flies its heading programme's turn rates as given: leave --roll-time out",
        )
    added = _given(args, "added_mass")
    if added is not None:
        check_no_added_mass("--added-mass", added)
    more: dict[str, Any] = {}
    if programme is not None:
        more["heading_programme"] = _read_programme(programme)
    if fill is not None:
        more["fill_time"] = fill
    canopy = _options_canopy(args, jump.canopy, **more)
    try:
        return jump.with_(canopy=canopy, drag_law=drag_law or "vector")
    except ParameterError as exc:
        raise glide_mass_blamed(exc, args, jump_from_args) from None


def glide_mass_blamed(
    exc: ParameterError, args: argparse.Namespace, rebuild: Callable[[argparse.Namespace], object]
) -> ParameterError:
    """`exc`, a bound of a gliding canopy (:func:`~paratrooper.scenario.file.glide_bound`), named by the typed option
    or the scenario's gravity that set it (:func:`~paratrooper.scenario.file.glide_bound_setter`).

    The attempts are the run's route, `rebuild`, given the options without
    each typed canopy option or ``--gravity`` (``--mass`` too for a slow
    descent), then with the scenario's own gravity at the default:
    ``--canopy sport --canopy-airspeed 100`` was "--mass: must be from
    7.998e-05 to 79.97 kg", an option nobody typed. Where none flies, a
    scenario's canopy set the bound (named by its file), or else the first
    option typed or ``--canopy``; any other error is `exc`.
    """
    from paratrooper.scenario.file import (
        default_mass_left_out,
        file_gravity,
        glide_bound,
        glide_bound_setter,
        read_scenario,
    )
    from paratrooper.scenario.jump import REPORT_JUMP

    bound = glide_bound(exc)
    raw = read_scenario(args.scenario) if args.scenario is not None else {}
    mass_given = _given(args, "mass") is not None or "mass" in raw  # then the mass itself is out of range
    if bound is None or (bound == "mass" and mass_given) or getattr(args, "mass_retried", False):
        return exc
    names = {**GLIDE_OPTION_NAMES, "airspeed": getattr(args, "canopy_airspeed_option", "--canopy-airspeed")}
    typed = {"glide_" + key: names[key] for key in canopy_changes(args)}
    for dest in ("gravity", "mass") if bound == "slow" else ("gravity",):
        if _given(args, dest) is not None:
            typed[dest] = flag(dest)

    def without(changes: dict[str, Any]) -> Callable[[], object]:
        return lambda: rebuild(argparse.Namespace(**{**vars(args), **changes, "mass_retried": True}))

    attempts = [(option, without({dest: None})) for dest, option in typed.items()]
    said = file_gravity(args.scenario) if args.scenario is not None else ""
    if said and "gravity" not in typed:
        attempts.append((f"gravity in {args.scenario}", without({"gravity": REPORT_JUMP.gravity})))
    setter = glide_bound_setter(exc, attempts, give="--mass", said=said)
    if setter is not None:
        return setter
    if args.scenario is not None and _given(args, "canopy") is None:
        return exc  # the file's canopy, whatever was typed beside it: named by its file (blamed_on_file)
    first = next(iter(typed.values()), None) or ("--canopy" if _given(args, "canopy") else None)
    if first is None:
        return exc
    return default_mass_left_out(exc, first, give="--mass") if bound == "mass" else exc.renamed(first)


def _options_canopy(args: argparse.Namespace, base: Any = None, **more: Any) -> Any:
    """:func:`canopy_from_args`, a refusal named by the option typed (``--max-turn-rate``, not ``max_turn_rate``)."""
    try:
        return canopy_from_args(args, base, **more)
    except ParameterError as exc:
        names = {**GLIDE_OPTION_NAMES, "airspeed": args.canopy_airspeed_option}
        raise exc.renamed(names.get(exc.parameter, exc.parameter)) from None


def with_weather_args(args: argparse.Namespace, jump: Jump, weather: Any = None) -> Jump:
    """`jump` under the weather the options ask for (:func:`weather_from_args`), or as it is without one.

    The profile read (the first member's, for ``--members all``) and the
    notes about it are kept on `args` (``args.weather_used``), for the
    outputs' parameters and the summary.
    """
    from paratrooper.weather import use

    weather = weather_from_args(args) if weather is None else weather
    if weather is None:
        args.weather_used = None
        return jump
    with weather_errors(args):
        profiles = weather.profiles()
        profile = next(iter(profiles.values()))
        out = use.weather_jump(jump, profile, _weather_heading(args))
    args.weather_used = {
        "weather": weather,
        "profiles": profiles,
        "notes": [*_replaced_by_weather(args), *use.weather_notes(out, profile)],
        "parameters": weather.parameters(profile),
    }
    return out


def _without_weather_gives(data: dict[str, Any]) -> dict[str, Any]:
    """A scenario's jump (:func:`~paratrooper.scenario.file.scenario_data`) without the wind and atmosphere a typed ``--weather`` replaces.

    Those keys (:data:`~paratrooper.scenario.file.WEATHER_GIVES`) are the
    report's again: each was read by its own rules, but the jump's checks
    (a wind table spanning the ground to the exit) are the weather profile's
    to pass (:func:`paratrooper.weather.use.weather_jump`), not theirs.
    """
    from paratrooper.scenario.file import WEATHER_GIVES
    from paratrooper.scenario.jump import REPORT_JUMP

    report = REPORT_JUMP.to_dict()
    return {**data, **{key: report[key] for key in WEATHER_GIVES}}


def replaced_by_weather(args: argparse.Namespace) -> list[str]:
    """The scenario's wind and atmosphere keys (:data:`~paratrooper.scenario.file.WEATHER_GIVES`) that a typed ``--weather`` replaces.

    Empty without a scenario or a typed ``--weather`` (a scenario's own
    ``[weather]`` beside such a key is refused, :func:`weather_from_args`).
    """
    from paratrooper.scenario.file import WEATHER_GIVES, read_scenario

    if getattr(args, "scenario", None) is None or getattr(args, "weather", None) is None:
        return []
    given = read_scenario(args.scenario)
    return [key for key in WEATHER_GIVES if key in given]


def _replaced_by_weather(args: argparse.Namespace) -> list[str]:
    """A note naming the scenario's wind and atmosphere keys that a typed ``--weather`` replaces, if any.

    A typed ``--weather`` wins over the scenario's keys as every option wins
    over its key, but a scenario's ``wind_x = 3`` was dropped without a word.
    """
    keys = replaced_by_weather(args)
    if not keys:
        return []
    return [f"--weather gives the wind and the atmosphere in place of {', '.join(keys)} of {args.scenario}"]


def weather_parameters(args: argparse.Namespace) -> dict[str, Any] | None:
    """The ``weather`` block of the outputs' parameters (file, time, point, member, notes), or None."""
    used = getattr(args, "weather_used", None)
    if not used:
        return None
    return {**used["parameters"], "notes": used["notes"]}


def print_weather_notes(args: argparse.Namespace, stream: Any = None, jump: Jump | None = None) -> None:
    """The weather's notes, one line each (``weather: ...``), on `stream` (default: the standard error).

    With `jump`, its own notes first (``note: ...``: a wind table held below its lowest row).
    """
    block = weather_parameters(args)
    said = set() if block is None else set(block["notes"])
    for note in () if jump is None else jump.notes:
        if note not in said:  # a jump beyond the weather's levels is the weather's note too
            print(f"note: {note}", file=stream or sys.stderr)
    if block is None:
        return
    where = f"{block['lat']:.4f}, {block['lon']:.4f}"
    member = "" if block["member"] is None else f", member {block['member']}"
    if block.get("members"):
        member = f", {len(block['members'])} members"
    print(f"weather: {block['file']} at {block['time']} over {where}{member}", file=stream or sys.stderr)
    for note in block["notes"]:
        print(f"weather: {note}", file=stream or sys.stderr)


def json_with_weather(text: str, args: argparse.Namespace, forecast: dict[str, Any] | None = None) -> str:
    """A JSON document (`text`) with the weather block (as it is without weather).

    The block goes into the document's ``parameters`` if it has them, else
    at its top as ``weather``; `forecast` (an ensemble's share of the spread,
    :func:`paratrooper.planning.dispersion.forecast_share`) goes into it.
    """
    block = weather_parameters(args)
    if block is None:
        return text
    import json

    from paratrooper.io.files import json_text

    data = json.loads(text)
    if forecast is not None:
        block["forecast_spread"] = forecast
    (data["parameters"] if isinstance(data.get("parameters"), dict) else data)["weather"] = block
    return json_text(data)


def weather_members(args: argparse.Namespace, jump: Jump) -> dict[int, dict[str, Any]] | None:
    """Each member's wind and atmosphere tables for `jump` (``--members all``), for the dispersion; None without."""
    used = getattr(args, "weather_used", None)
    if not used or not used["weather"].members:
        return None
    from paratrooper.weather.use import member_changes

    with weather_errors(args):
        return member_changes(jump, used["profiles"], _weather_heading(args))


def uncertainty_of(
    args: argparse.Namespace, scenario: dict[str, Any], *, needed: bool = True, table: bool = True
) -> tuple[dict[str, Any], dict[str, str]]:
    """The distributions of ``--vary`` and the scenario's ``[uncertainty]`` by parameter, and where each was given.

    A ``--vary`` overrides the scenario's table (read when `table`); a
    parameter given twice to ``--vary`` is refused with both places named.
    The places (``--vary TEXT`` or ``uncertainty.NAME in FILE``) name the
    parameter in the messages of :func:`check_centres`.

    Raises
    ------
    ParameterError
        If `needed` and nothing is uncertain; a bad distribution, named by where it was given.
    """
    from paratrooper.planning.uncertainty import from_table, parse_varies

    found: dict[str, Any] = {}
    where: dict[str, str] = {}
    rows = scenario.get("uncertainty") if table else None
    if rows is not None:
        try:
            found.update(from_table(rows))
        except ParameterError as exc:
            raise exc.renamed(f"{exc.parameter} in {args.scenario}") from None
        where.update({name: f"uncertainty.{name} in {args.scenario}" for name in found})  # as a table key is named
    for name, distribution in found.items():
        given = scenario.get(name)
        if not is_real(given):
            continue
        # the file's own value was dropped for the draws' centre; a file that writes both (fit's jumper:
        # its mean drag and the spread about it) agrees to the last digits its arithmetic leaves
        if not math.isclose(given, distribution.center, rel_tol=1e-9, abs_tol=1e-12):
            raise ParameterError(
                f"{name} in {args.scenario}",
                f"is {given:g}, and its [uncertainty] {name} is centred on {distribution.center:g}: give one "
                "(the distribution's centre is the nominal)",
            )
    for name, (distribution, text) in parse_varies(args.vary).items():
        found[name] = distribution
        where[name] = f"--vary {text}"
    typed = {k: v for k, v in typed_parameters(args).items() if v is not None}
    # a round preset gives its canopy's size: a varied diameter or C_D replaced the T-10's (a 7-m canopy flown)
    preset = getattr(args, "canopy", None)
    from paratrooper.physics.presets import ROUND_PRESETS

    sized = [n for n in ("canopy_diameter", "canopy_cd") if n in found] if preset in ROUND_PRESETS else []
    if sized:
        raise ParameterError(
            where[sized[0]],
            f"varies {sized[0]}, which --canopy {preset} gives too: give one (the distribution's centre is the nominal)",
        )
    for name in sorted(found):
        component = next((k for k in ("wind_x", "wind_z") if k in typed), None)
        if name in ("wind_speed", "wind_direction") and component is not None:
            # a drawn speed and direction replace the wind's components: the typed one was dropped
            raise ParameterError(where[name], f"varies the wind, which {option_name(component)} gives too: give one")
        if name in typed:
            # argparse would keep both: the option's value was dropped for the distribution's draws
            raise ParameterError(
                where[name],
                f"varies {name}, which {option_name(name)} gives too: give one (the distribution's centre is the nominal)",
            )
    if not found and needed:
        raise ParameterError(
            "vary", "give at least one uncertain parameter (--vary, the scenario's [uncertainty] or --members all)"
        )
    return found, where


def uncertain_base(
    args: argparse.Namespace, base: Jump, uncertainty: dict[str, Any], where: dict[str, str] | None = None
) -> Jump:
    """`base` without the alternatives of its uncertain parameters that the user did not type.

    An error is named by where the distribution that cleared them was given (`where`, :func:`uncertainty_of`).

    A distribution is a layer over the report's jump or the scenario, as an
    option is (:func:`paratrooper.scenario.schema.cleared_by`): a drawn pull
    altitude replaces the report's 60-s pull timer (which fired first for
    every draw below 1518 m), while a typed ``--deploy-time`` beside it
    stays, the first trigger to fire deploying.
    """
    from paratrooper.planning.dispersion import check_replaced
    from paratrooper.scenario.schema import cleared_by

    check_replaced(base, uncertainty, where)  # a typed or the scenario's alternative is not replaced unsaid
    typed = {k for k, v in typed_parameters(args).items() if v is not None}
    cleared: dict[str, Any] = {
        k: None
        for k in cleared_by(uncertainty)
        if k not in typed and k not in uncertainty and base.flat.get(k) is not None
    }
    if not cleared:
        return base
    # what replaces them, at its centre (the nominal jump's), where the base has none: it keeps a trigger
    movers = [k for k in uncertainty if set(cleared_by({k})) & set(cleared)]
    centres = {k: float(uncertainty[k].center) for k in movers if base.flat.get(k) is None}
    try:
        return base.with_(**cleared, **centres)
    except ParameterError as exc:
        # a drawn canopy_cd cleared the report's lumped canopy drag and left no diameter: the draw's error
        if not where or not movers:
            raise
        partner = dict(PAIRED).get(movers[0])
        if exc.parameter.lstrip("-").replace("-", "_") == partner:
            # the fix is the partner's option, which the pair's own message did not name
            fix = f"give --{partner.replace('_', '-')} too ({partner} and {movers[0]} go together)"
        else:
            fix = f"{exc.parameter.lstrip('-')}: {exc.message}"
        raise ParameterError(
            where.get(movers[0], movers[0]),
            f"varies {movers[0]}, which replaces the jump's {', '.join(sorted(cleared))}: {fix}",
        ) from None


def _check_aad_fires(base: Any, uncertainty: dict[str, Any], where: dict[str, str]) -> None:
    """Refuse a spread of the AAD's altitude that no draw lets fire: every draw below a fixed pull altitude.

    The AAD is one more trigger, the first to fire deploying: under a pull at
    a fixed altitude, an AAD drawn below it never fires, and its spread leaves
    every sample as the nominal. Under a pull timer (or a pull altitude that
    varies) where the jump is at the pull is known only once it is flown.
    """
    aad = uncertainty.get("aad_altitude")
    pull = base.flat["deploy_altitude"]
    if aad is None or pull is None or base.flat["deploy_time"] is not None:
        return
    if {"deploy_altitude", "deploy_offset"} & set(uncertainty):
        return
    if aad.highest < pull:
        raise ParameterError(
            where.get("aad_altitude", "aad_altitude"),
            f"varies aad_altitude to at most {aad.highest:g} m, below the pull at {pull:g} m (deploy_altitude): "
            "the AAD never fires, and the spread changes nothing in this jump",
        )


def check_centres(base: Any, uncertainty: dict[str, Any], where: dict[str, str], heading: float | None) -> None:
    """Refuse uncertain inputs whose centres (the nominal jump) make no valid jump, named where they were given.

    An error there is the user's, not a sample's, and is said before any work.
    """
    from paratrooper.planning.dispersion import check_ends, check_varied_wind, nominal_jump

    typed = all(where.get(k, "-").startswith("-") for k in uncertainty)  # --vary's, or a scenario's [uncertainty]
    law = "give --drag-law vector" + ("" if typed else ', or drag_law = "vector" in the scenario')
    check_varied_wind(base, uncertainty, where, law)
    check_inert(base, {}, varied={k: where.get(k, k) for k in uncertainty})
    _check_aad_fires(base, uncertainty, where)
    try:
        nominal_jump(base, uncertainty, heading)
    except ParameterError as exc:
        name = exc.parameter.removeprefix("--").replace("-", "_")
        if name not in where or name not in uncertainty:
            # the base jump is one: a centre made the error of another parameter (a varied ground below a wind
            # table's rows blamed --wind-table, with no --vary named), and the first that does alone is named
            for varied_name, distribution in uncertainty.items():
                if varied_name not in where:
                    continue
                try:
                    nominal_jump(base, {varied_name: distribution}, heading)
                except ParameterError as alone:
                    if varied_name in alone.message:  # it names the draw already ("is needed to vary deploy_offset")
                        raise exc from None
                    raise ParameterError(
                        where[varied_name],
                        f"its centre {distribution.center:g} makes no jump: {alone.parameter.lstrip('-')}: "
                        f"{alone.message}",
                    ) from None
            raise
        # a bound the centre lies beside is the one typed too far (uniform:58:1e9 for a deploy time): named so
        check_ends(base, {k: d for k, d in uncertainty.items() if k == name}, heading, where)
        centre = uncertainty[name].center
        raise ParameterError(where[name], f"its centre {centre:g} is not allowed: {exc.message}") from None
    check_ends(base, uncertainty, heading, where)


def check_output_step(args: argparse.Namespace, jump: Jump | None = None, *, jump_fidelity: str | None = None) -> None:
    """Refuse a typed ``--output-step`` under the ``fast`` fidelity (`jump`'s, or `jump_fidelity`), which keeps
    samples of its own: it changes nothing (the library's rule, :func:`~paratrooper.scenario.jump.output_step_unused`)."""
    from paratrooper.scenario.jump import output_step_unused

    fidelity = jump.numerics.fidelity if jump is not None else jump_fidelity
    if _given(args, "output_step") is not None and fidelity == "fast":
        raise ParameterError("--output-step", output_step_unused("fast", "--fidelity accurate"))


def check_table_uncertainty(
    args: argparse.Namespace, base: Jump, uncertainty: dict[str, Any], where: dict[str, str]
) -> None:
    """Refuse a varied wind (wind-x, wind-z, a speed and direction) over the jump's wind table, which it would replace.

    Named where the first was given. The table's own speed and direction error is wind-scale's and wind-turn's.
    """
    from paratrooper.planning.uncertainty import VARIED_WINDS

    winds = [name for name in VARIED_WINDS if name in uncertainty]
    if winds and base.flat["wind_table"] is not None:
        raise ParameterError(
            where[winds[0]],
            f"{winds[0].replace('_', '-')} replaces the jump's wind table "
            f"({'the scenario' if getattr(args, 'wind_table', None) is None else '--wind-table'}): vary "
            "wind-scale and wind-turn for the table's speed and direction error instead",
        )


def check_weather_uncertainty(
    args: argparse.Namespace, uncertainty: dict[str, Any], where: dict[str, str] | None = None
) -> None:
    """Refuse a varied wind that would replace the weather file's (:func:`~paratrooper.planning.dispersion.check_wind_given`).

    Named where the first such distribution was given (`where`, :func:`uncertainty_of`).
    """
    if not getattr(args, "weather_used", None):
        return
    from paratrooper.planning.dispersion import check_wind_given

    named = {k: (where or {}).get(k, "--vary") for k in uncertainty}
    check_wind_given(uncertainty, "the weather file", named, lambda k: k.replace("_", "-"))


def forecast_line(share: dict[str, Any] | None) -> str | None:
    """The ensemble's share of the landing spread as one line of the summary; None without members."""
    if share is None:
        return None
    if share["share"] is None:
        return f"forecast spread: {share['members']} members drawn; no landing spread to divide"
    return (
        f"forecast spread: {100 * share['share']:.0f} % of the landing variance comes from the "
        f"{share['members']} members (between-member variance {share['between']:.1f} of {share['total']:.1f} m²)"
    )


def typed_parameters(args: argparse.Namespace) -> dict[str, Any]:
    """The jump's parameters and settings the options give (``jump_layer``), by name; None where not typed."""
    return {name: getattr(args, name) for name in getattr(args, "jump_layer", ())}


def _wrong_alone(path: Path, name: str) -> bool:
    """Whether a scenario gives parameter `name` a value its own rule refuses, whatever the other parameters."""
    from paratrooper.scenario.file import check_overridden

    try:
        check_overridden(path, {name: None})  # the one check of a file's value by its own rule
    except ParameterError:
        return True
    return False


def typed_blamed(
    exc: ParameterError,
    layer: dict[str, Any],
    values: dict[str, Any] | None = None,
    scenario: str | Path | None = None,
) -> ParameterError:
    """`exc` named by the option typed that set the bound it breaks (:func:`~paratrooper.scenario.file.bound_blamed`)."""
    from paratrooper.scenario.file import bound_blamed

    typed = {k: v for k, v in layer.items() if v is not None}  # an option's None: not typed
    return bound_blamed(exc, typed, values, scenario, spell=flag)


#: The options that name an input file (and the weather subcommand's FILE), by their attribute.
INPUT_OPTIONS = {
    "scenario": "--scenario",
    "wind_table": "--wind-table",
    "atmosphere_table": "--atmosphere-table",
    "weather": "--weather",
    "dz_polygon": "--dz-polygon",
    "groups": "--groups",
    "file": "weather",  # the weather subcommand's FILE, named as its reader's every refusal names it
}


def check_typed_inputs(args: argparse.Namespace) -> None:
    """Refuse an input file typed as a folder (``day.toml/``), before any is read (:func:`path_option`).

    ``Path`` drops what says so, and some inputs are read before the
    outputs' checks (a drop zone's polygon, an atmosphere table): they were
    read as the file, or refused for their contents under the wrong name.
    """
    from paratrooper.io.files import check_file_name

    for name, option in INPUT_OPTIONS.items():
        path = getattr(args, name, None)
        if isinstance(path, Path) and path in TYPED_AS_FOLDERS:
            check_file_name(TYPED_AS_FOLDERS[path], option)
    logs = getattr(args, "log", None)
    for path in logs if isinstance(logs, list) else [logs]:
        # a LOG may be a folder of logs; a file typed as one ('J3.CSV/') was read as the file
        if isinstance(path, Path) and path in TYPED_AS_FOLDERS and path.is_file():
            check_file_name(TYPED_AS_FOLDERS[path], "log")  # as the reader's every refusal of a log names it


#: The options whose outputs matplotlib draws (the HTML maps and KML are written without it).
FIGURE_OPTIONS = ("figures", "figure", "sweep_figure", "show")


def check_figure_backend(args: argparse.Namespace) -> None:
    """Refuse a run that draws figures where ``MPLBACKEND`` names no backend of matplotlib, before any work.

    matplotlib reads the variable when it is first imported, and refuses a
    name it does not know there: the run ended in an internal error after
    its solve, an output or two already written.

    Raises
    ------
    ParameterError
        Of ``MPLBACKEND``.
    """
    if not os.environ.get("MPLBACKEND") or not any(getattr(args, name, None) for name in FIGURE_OPTIONS):
        return  # matplotlib's own choice of a backend is one it has; the import is left to the run, meanwhile
    try:
        import matplotlib  # noqa: F401  (the import is the check)
    except ValueError as exc:
        if "backend" not in str(exc):
            raise
        shown = os.environ.get("MPLBACKEND", "")
        raise ParameterError(
            "MPLBACKEND",
            f"{shown!r} is no backend of matplotlib: unset it, or name one of its backends, such as agg",
        ) from None


def input_paths(args: argparse.Namespace) -> dict[str, Path | None]:
    """The input files named by the options, and those the scenario reads (:func:`~paratrooper.scenario.file.scenario_inputs`), by option."""
    inputs: dict[str, Path | None] = {
        "--scenario": getattr(args, "scenario", None),
        "--wind-table": getattr(args, "wind_table", None),
        "--atmosphere-table": getattr(args, "atmosphere_table", None),
        "--weather": getattr(args, "weather", None),
        "--dz-polygon": getattr(args, "dz_polygon", None),
        "--groups": getattr(args, "groups", None),
    }
    programme = getattr(args, "heading_programme", None)  # a number, or a CSV file
    if programme is not None and os.path.exists(programme):
        inputs["--heading-programme"] = Path(programme)
    scenario = inputs["--scenario"]
    if scenario is not None and os.path.isfile(scenario):  # False for a name too long (Path's raised OSError)
        from paratrooper.scenario.file import scenario_inputs

        # read from the file, not the jump made of it: a table's source is the typed --weather too (it was named
        # "wind table of None"), and guide checks its outputs before it makes its jump
        for what, path in scenario_inputs(scenario).items():
            inputs[f"{what} of {scenario}"] = path
    return inputs


def check_output_paths(
    outputs: dict[str, Path | None] | None = None,
    inputs: dict[str, Path | None] | None = None,
    stdout: tuple[str, ...] = (),
    **paths: Path | None,
) -> dict[str, Any]:
    """Check every output path before any work (:func:`paratrooper.io.files.check_outputs`).

    Parameters
    ----------
    outputs : dict of option to path, optional
        The outputs by option (``{"--csv": path}``); None paths are skipped.
    inputs : dict of option to path, optional
        The input files by option (:func:`input_paths`): no output may be one of them.
    stdout : tuple of str
        The options whose output may be ``-`` (the standard output).
    **paths
        More outputs by option name without dashes (``csv=path`` is ``--csv``).

    Returns
    -------
    dict of option to :class:`paratrooper.io.files.Target`

    Raises
    ------
    ParameterError
        Naming the option, for the first output that cannot be written.
    """
    from paratrooper.io.files import check_outputs, check_suffix, folder_meant

    named = dict(outputs or {})
    named.update({f"--{name.replace('_', '-')}": path for name, path in paths.items()})
    for option, path in named.items():
        if path in TYPED_AS_FOLDERS:
            raise ParameterError(option, folder_meant(TYPED_AS_FOLDERS[path]))
    targets = check_outputs(named, inputs, stdout)
    # after the rules of every output: '-' or an input file is refused as what it is, not by its suffix
    for option, path in named.items():
        if path is not None and option in OUTPUT_SUFFIXES:
            check_suffix(option, path, OUTPUT_SUFFIXES[option])
    return targets


#: Seconds between two progress lines on a standard error that is not a terminal.
PROGRESS_INTERVAL = 5.0


def progress_bar(total: float, unit: str, quiet: bool = False, what: str | None = None, **kwargs: Any) -> Any:
    """Progress on stderr: a tqdm bar at a terminal (shown after 2 s), a line every few seconds elsewhere.

    Parameters
    ----------
    total : float
        The amount of work (samples, directions, percent).
    unit : str
        Its unit, as a word.
    quiet : bool
        No progress at all (``--quiet``).
    what : str, optional
        What runs, for the lines (``"dispersion"``); without it there are
        no lines off a terminal.
    **kwargs
        More tqdm options (for the terminal's bar only).

    Returns
    -------
    tqdm, ProgressLines or None
        Something with ``update(k)``, ``n`` and ``close()``; None with `quiet`
        (or off a terminal without `what`).
    """
    if quiet:
        return None
    if not sys.stderr.isatty():  # a log, a pipe, a batch job: modest plain lines
        return None if what is None else ProgressLines(total, unit, what)
    import os

    from tqdm import tqdm

    try:
        size = os.get_terminal_size(sys.stderr.fileno())
    except (OSError, ValueError):
        size = os.terminal_size((0, 0))
    known = size.columns > 0 and size.lines > 0
    # tqdm draws nothing on a terminal that reports a zero size (a bare pty): give it one
    return tqdm(
        total=total,
        unit=unit,
        file=sys.stderr,
        delay=2.0,
        dynamic_ncols=known,
        ncols=None if known else 80,
        nrows=None if known else 24,
        leave=False,
        **kwargs,
    )


class ProgressLines:
    """Progress as one plain line on stderr every :data:`PROGRESS_INTERVAL` seconds (none for a short run).

    For a standard error that is not a terminal, where a bar's carriage
    returns would fill a log: ``paratrooper: dispersion: 1200 of 100000
    samples (1.2 %), 30 s elapsed, about 2470 s left``.
    """

    def __init__(self, total: float, unit: str, what: str | None = None, interval: float | None = None) -> None:
        import time

        self.total, self.unit, self.what = total, unit, what
        self.interval = PROGRESS_INTERVAL if interval is None else interval
        self.n = 0.0
        self.start = self.last = time.monotonic()

    def update(self, k: float) -> None:
        import time

        self.n += k
        now = time.monotonic()
        if now - self.last >= self.interval:
            self.last = now
            print(self.line(now - self.start), file=sys.stderr, flush=True)

    def line(self, elapsed: float) -> str:
        """The progress line after `elapsed` seconds."""
        share = self.n / self.total if self.total > 0 else 1.0
        head = "paratrooper: " + (f"{self.what}: " if self.what else "")
        if self.unit == "%":
            text = f"{head}{self.n:.0f} %"
        else:
            text = f"{head}{self.n:.0f} of {self.total:g} {self.unit}s ({100.0 * share:.1f} %)"
        text += f", {elapsed:.0f} s elapsed"
        if 0.0 < share < 1.0:
            text += f", about {elapsed * (1.0 - share) / share:.0f} s left"
        return text

    def close(self) -> None:
        """Nothing to clear: the lines stay in the log."""


def varied(uncertainty: dict[str, Any] | None, members: Any = None) -> list[str]:
    """What a Monte Carlo varies, for its first line: the uncertain parameters, and ``member`` for an ensemble."""
    return sorted([*(uncertainty or {}), *(["member"] if members else [])])


@contextlib.contextmanager
def progress_of(total: float, unit: str, quiet: bool, what: str) -> Iterator[Callable[[float], None] | None]:
    """A library's ``progress(done)`` callback drawing :func:`progress_bar`, closed on leaving; None if quiet."""
    bar = progress_bar(total, unit, quiet, what)
    if bar is None:
        yield None
        return
    try:
        yield lambda done: bar.update(done - bar.n)
    finally:
        bar.close()


@contextlib.contextmanager
def ticking(bar: Any) -> Iterator[Callable[[float], None]]:
    """`bar`'s ``progress(done)`` callback (`done` counted from the start), and a thread showing `bar` meanwhile.

    A long step gives no update, so the thread shows the progress again
    five times an interval: off a terminal a line comes every
    :data:`PROGRESS_INTERVAL` seconds from the start whatever is done (a
    dispersion on a scheduler with no workers printed nothing for minutes),
    and a terminal's bar shows its elapsed time running. The updates are
    made one at a time; the thread ends with the block.
    """
    import threading

    lock = threading.Lock()

    def progress(done: float) -> None:
        with lock:
            bar.update(done - bar.n)

    stop = threading.Event()

    def show() -> None:
        while not stop.wait(PROGRESS_INTERVAL / 5.0):
            with lock:
                bar.update(0)

    thread = threading.Thread(target=show, name="paratrooper-progress", daemon=True)
    thread.start()
    try:
        yield progress
    finally:
        stop.set()
        thread.join()


@contextlib.contextmanager
def heartbeat(what: str, quiet: bool = False) -> Iterator[None]:
    """While the block runs, a line on stderr every :data:`PROGRESS_INTERVAL` seconds that it still runs.

    For one long solve whose share done cannot be known (a guidance, a
    fit): ``paratrooper: guide: still solving, 35 s elapsed``. Nothing with
    `quiet`, or for a block shorter than the interval.
    """
    if quiet:
        yield
        return
    import threading
    import time

    stop = threading.Event()
    start = time.monotonic()

    def beat() -> None:
        while not stop.wait(PROGRESS_INTERVAL):
            print(
                f"paratrooper: {what}: still solving, {time.monotonic() - start:.0f} s elapsed",
                file=sys.stderr,
                flush=True,
            )

    thread = threading.Thread(target=beat, name="paratrooper-heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def report_stream(targets: dict[str, Any]) -> Any:
    """Where a subcommand's report goes: the standard output, or the standard error when an output is ``-``.

    `targets` are the checked outputs (:func:`check_output_paths`): a
    target with no path is the standard output, which then carries that
    output alone.
    """
    return sys.stderr if any(t.path is None for t in targets.values()) else sys.stdout


def announce(path: Any, stream: Any = None) -> None:
    """Say that an output file was written (``wrote PATH``), unless it went to the standard output.

    `path` is the path the user gave, or a checked :class:`~paratrooper.io.files.Target`
    (the path as the user gave it; nothing for the standard output). The one ``wrote``
    line of every subcommand. A name holding a character that prints
    nothing (a newline, which broke the line in two) is quoted with
    Python's escapes, a backslash of its own escaped too, and so is a name
    the stream's encoding cannot write: each names the file written.
    """
    if path is not None and hasattr(path, "stream"):  # a Target
        path = None if path.path is None else (path.given or path.path)
    if path is None or str(path) == "-":
        return
    stream = stream if stream is not None else sys.stdout
    text = str(path)
    if not text.isprintable() or any(c in text for c in "'\"\\"):
        # 'n1\nn2.json'; a name of a backslash and an n is 'n1\\nn2.json', and one already quoted is quoted again
        text = repr(text)
    try:
        text.encode(getattr(stream, "encoding", None) or "ascii")
    except (UnicodeEncodeError, LookupError):
        # the stream's ASCII spellings are for the package's units: '°' in a file's name written " deg" named a
        # file that does not exist; Python's escapes name the one written ('\xe9\xb0.json'), as bash's $'...' reads it
        text = ascii(str(path))
    print(f"wrote {text}", file=stream)


def import_meanwhile(module: str) -> Callable[[], None]:
    """Start importing `module` in a thread of its own; the function returned waits for it to end.

    A solve waits on ``apm``, a process of its own, with this one idle: a
    module needed only after the solves (matplotlib, to draw the figures)
    loads on the other core meanwhile. The modules loaded before a solve are
    not the ones this loads, so the two threads do not wait on each other's
    imports. The function returned raises the import's error: an import
    again after a failed one finds the modules it half loaded (under
    ``ulimit -n``, an AttributeError of matplotlib's in place of the
    "Too many open files" that stopped it).
    """
    import importlib
    import threading

    failed: list[Exception] = []

    def load() -> None:
        try:
            importlib.import_module(module)
        except Exception as exc:  # raised in the caller's thread, where it is said
            failed.append(exc)

    thread = threading.Thread(target=load, name=f"import {module}")
    thread.start()

    def wait() -> None:
        thread.join()
        if failed:
            raise failed[0]

    return wait
