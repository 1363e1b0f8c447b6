"""The example notebook runs from top to bottom."""

import pytest

from tests.optional import Lazy, needs

from .conftest import ROOT

pytestmark = needs("nbformat", "nbclient")
nbformat = Lazy("nbformat")
nbclient = Lazy("nbclient")


@pytest.mark.slow
def test_example_notebook_executes(gekko_tmp, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(gekko_tmp))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(ROOT / "examples" / "notebook.ipynb", as_version=4)
    nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}
    ).execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
    assert errors == []
