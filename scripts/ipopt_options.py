"""Write the table of IPOPT's options from the documentation of the IPOPT that GEKKO bundles.

The table (``paratrooper/gekko/ipopt_options.json``) is what
:func:`paratrooper.gekko.settings.check_solver_options` holds a setting's
``solver_options`` to: each option's kind (integer, real or string), its
range and its possible values, as IPOPT itself prints them with
``print_options_documentation``. Run it again when GEKKO's ``apm`` changes::

    python scripts/ipopt_options.py
"""

from __future__ import annotations

import contextlib
import html
import io
import json
import re
from pathlib import Path

from gekko import GEKKO

OUT = Path(__file__).resolve().parents[1] / "paratrooper" / "gekko" / "ipopt_options.json"

ENTRY = re.compile(r"\\anchor OPT_(\w+)\n<strong>\1</strong>:.*?<blockquote>\n(.*?)</blockquote>", re.S)
RANGE = re.compile(r"The valid range for this (integer|real) option is (.*?) and its default value is")
STRING = re.compile(r"The default value for this string option is")
BOUND = r"(-?[0-9.]+(?:e[+-]?\d+)?|-?10<sup>[+-]?\d+</sup>)"


def number(text: str) -> float:
    """A bound as IPOPT's documentation writes it (``10<sup>+20</sup>`` for 1e20)."""
    power = re.fullmatch(r"(-?)10<sup>([+-]?\d+)</sup>", text)
    return float(f"{power.group(1)}1e{power.group(2)}") if power else float(text)


def bounds(name: str, text: str) -> dict[str, float | bool | None]:
    """The range ``low < name <= high`` (either side may be missing) as low, high and their inclusions."""
    text = html.unescape(text).replace("≤", "<=")
    if text == "unrestricted":
        return {"low": None, "high": None, "low_inclusive": False, "high_inclusive": False}
    sides = text.split(name)
    if len(sides) != 2:
        raise SystemExit(f"{name}: cannot read the range {text!r}")
    left, right = (side.strip() for side in sides)
    low = re.fullmatch(BOUND + r" (<=|<)", left) if left else None
    high = re.fullmatch(r"(<=|<) " + BOUND, right) if right else None
    if (left and low is None) or (right and high is None):
        raise SystemExit(f"{name}: cannot read the range {text!r}")
    return {
        "low": number(low.group(1)) if low else None,
        "high": number(high.group(2)) if high else None,
        "low_inclusive": bool(low and low.group(2) == "<="),
        "high_inclusive": bool(high and high.group(1) == "<="),
    }


def values(body: str) -> list[str] | None:
    """A string option's possible values, or None when it takes any (``*``)."""
    listed = body.split("Possible values:", 1)[1]
    if ":" not in listed.split("\n", 1)[0] and listed.split("\n", 1)[0].strip():
        words = [word.strip() for word in listed.split("\n", 1)[0].split(",")]
    else:
        words = re.findall(r"^ - ([^:]+):", listed, re.M)
    return None if words == ["*"] else sorted(word.lower() for word in words)


def documentation() -> str:
    """IPOPT's documentation of its options, in doxygen form, from GEKKO's own ``apm``."""
    m = GEKKO(remote=False)
    try:
        x = m.Var(1.0)
        m.Equation(x**2 == 2)
        m.options.SOLVER = 3
        m.solver_options = ["print_options_documentation yes", "print_options_mode doxygen"]
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):  # GEKKO prints apm's output line by line
            m.solve(disp=True)
        return printed.getvalue()
    finally:
        m.cleanup()


def table() -> dict[str, object]:
    """The version of the bundled IPOPT and its options, as the JSON file holds them."""
    text = documentation()
    version = re.search(r"IPOPT \(v([\d.]+)\)", text)
    if version is None:
        raise SystemExit("apm did not say its IPOPT's version")
    options: dict[str, dict[str, object]] = {}
    for name, body in ENTRY.findall(text):
        body = " ".join(body.split("\n\n", 1)[0].split()) + "\n\n" + body.split("\n\n", 1)[-1]
        kind = RANGE.search(body)
        if kind:
            options[name] = {"kind": kind.group(1), **bounds(name, kind.group(2))}
        elif STRING.search(body):
            options[name] = {"kind": "string", "values": values(body)}
        else:
            raise SystemExit(f"{name}: neither a number nor a string option")
    return {"ipopt": version.group(1), "options": options}


def main() -> int:
    written = table()
    OUT.write_text(json.dumps(written, indent=1, sort_keys=True) + "\n")
    print(f"{len(written['options'])} options of IPOPT {written['ipopt']} written to {OUT}")  # type: ignore[arg-type]
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
