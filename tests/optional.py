"""Optional dependencies of test modules, imported when a test first uses them.

``xr = pytest.importorskip("xarray")`` at a module's top imported xarray (a
second), distributed and nbformat in every pytest-xdist worker as it collected
the suite, where one worker runs the module that needs them.
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType
from typing import Any

import pytest


class Lazy:
    """A module imported at its first attribute read."""

    def __init__(self, name: str) -> None:
        self._name = name

    def __getattr__(self, attribute: str) -> Any:
        module: ModuleType = importlib.import_module(self._name)
        return getattr(module, attribute)


def needs(*names: str) -> pytest.MarkDecorator:
    """A module's ``pytestmark``: its tests skipped, with the reason, where one of `names` is not installed."""
    missing = [name for name in names if importlib.util.find_spec(name) is None]
    return pytest.mark.skipif(bool(missing), reason=f"could not import {', '.join(map(repr, missing))}")
