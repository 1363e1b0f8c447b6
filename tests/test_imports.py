"""`import paratrooper` stays light: optional and heavy dependencies load only when used."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .conftest import ROOT

#: Imported inside the functions that need them, never by ``import paratrooper``.
LAZY = (
    "matplotlib",
    "ambiance",
    "tqdm",
    "dask",
    "distributed",
    "pandas",
    "scipy",
    "pyproj",
    "geographiclib",
    "shapely",
    "folium",
    "simplekml",
)


def _loaded_after(statement: str) -> set[str]:
    """Top-level names of the modules loaded by `statement` in a fresh interpreter."""
    code = f"import json, sys\n{statement}\nprint(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}})))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return set(json.loads(out.splitlines()[-1]))


@pytest.fixture(scope="module")
def loaded() -> set[str]:
    return _loaded_after("import paratrooper")


@pytest.mark.parametrize("name", LAZY)
def test_import_paratrooper_does_not_load(loaded, name):
    assert name not in loaded


def test_the_check_sees_a_lazy_module_once_it_is_used():
    # The same check after importing the plotting module must see matplotlib,
    # or the test above could pass for a reason that has nothing to do with laziness.
    assert "matplotlib" in _loaded_after("import paratrooper.plotting")
