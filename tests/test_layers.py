"""The house: each sub-package imports only from its own layer or the ones below it.

Every import counts, at module level, inside functions and under
``TYPE_CHECKING``, so that the walk of a parameter from the command line to
GEKKO goes one way. Private names are never imported from another module.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "paratrooper"

#: Lowest first; the README's map of the layout says the same.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "validation", "lazy", "angles", "records"),
    ("io",),
    ("physics",),
    ("scenario", "weather"),
    ("gekko",),
    ("logs", "planning"),
    ("plotting",),
    ("cli",),
    ("__init__", "__main__"),
)
RANK = {part: rank for rank, parts in enumerate(LAYERS) for part in parts}


def _modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def _part(dotted: str) -> str:
    """The first component under ``paratrooper`` of a dotted module name."""
    rest = dotted.split(".")[1:]
    return rest[0] if rest else "__init__"


def _own_part(path: Path) -> str:
    relative = path.relative_to(PACKAGE)
    return (
        relative.parts[0].removesuffix(".py") if len(relative.parts) > 1 or relative.stem != "__init__" else "__init__"
    )


@functools.cache  # each module's imports serve two tests: parsed once
def _imports(path: Path) -> list[tuple[int, str, list[str]]]:
    """``(line, module, names)`` of every import of ``paratrooper`` in a file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module == "paratrooper":
            # ``from paratrooper import plotting`` imports the sub-package
            found.extend(
                (node.lineno, f"paratrooper.{alias.name}" if alias.name in RANK else "paratrooper", [])
                for alias in node.names
            )
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "paratrooper":
            found.append((node.lineno, node.module, [alias.name for alias in node.names]))
        elif isinstance(node, ast.Import):
            found.extend(
                (node.lineno, alias.name, []) for alias in node.names if alias.name.split(".")[0] == "paratrooper"
            )
    return found


def test_every_sub_package_has_a_layer() -> None:
    parts = {_own_part(path) for path in _modules()}
    assert sorted(parts - set(RANK)) == []


@pytest.mark.parametrize("path", _modules(), ids=lambda path: str(path.relative_to(PACKAGE)))
def test_imports_go_down(path: Path) -> None:
    own = _own_part(path)
    upward = [
        f"line {line}: {module}"
        for line, module, _ in _imports(path)
        if RANK.get(_part(module), -1) > RANK[own] and _part(module) != own
    ]
    assert upward == []


@pytest.mark.parametrize("path", _modules(), ids=lambda path: str(path.relative_to(PACKAGE)))
def test_no_private_name_from_another_module(path: Path) -> None:
    private = [
        f"line {line}: {module}.{name}"
        for line, module, names in _imports(path)
        for name in names
        if name.startswith("_") and not name.startswith("__")
    ]
    private += [
        f"line {line}: {module}"
        for line, module, _ in _imports(path)
        if any(p.startswith("_") and not p.startswith("__") for p in module.split("."))
    ]
    assert private == []
