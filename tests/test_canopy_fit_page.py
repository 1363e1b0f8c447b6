"""The real-log tables of docs/canopy_fit.md are what ``scripts/validate_canopy.py`` prints.

The collection the script runs on is not shipped; its one log that is, the
whole Loen BASE jump (``tests/data/skyderby-loen-jump.CSV``, the collection's
``flysight1/skyderby-loen_jump_one_08-02-19.CSV``), is run again here and must
give the page's rows character for character, so that a change of the code
that moves one of its numbers fails until the tables are made again.
"""

from __future__ import annotations

import importlib.util

import pytest

from paratrooper.logs.canopy_fit import canopy_segment, fit_canopy_flight
from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import read_track

from .conftest import ROOT

PAGE = ROOT / "docs" / "canopy_fit.md"
LOEN = ROOT / "tests" / "data" / "skyderby-loen-jump.CSV"


def _script():
    spec = importlib.util.spec_from_file_location("validate_canopy", ROOT / "scripts" / "validate_canopy.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SCRIPT = _script()
LABEL = dict(SCRIPT.LOGS)["flysight1/skyderby-loen_jump_one_08-02-19.CSV"]


def table(header: str) -> list[str]:
    """The rows of the page's table under `header` (the script's header lines)."""
    text = PAGE.read_text("utf-8")
    assert text.count(header + "\n") == 1
    rows = text[text.index(header + "\n") + len(header) + 1 :].split("\n")
    return rows[: next(i for i, row in enumerate(rows) if not row.startswith("|"))]


@pytest.fixture(scope="module")
def loen():
    track = read_track(LOEN, sensor=False)
    phases = find_phases(track)
    return track, phases, fit_canopy_flight(track, *canopy_segment(phases))


def label(row: str) -> str:
    return row.split(" | ")[0].removeprefix("| ")


def test_the_page_has_a_row_of_every_log_in_each_table():
    canopy, comparison = table(SCRIPT.CANOPY_HEADER), table(SCRIPT.COMPARISON_HEADER)
    assert [label(row) for row in canopy] == [name for _, name in SCRIPT.LOGS]
    # a log without a jump has no canopy flight to compare
    assert [label(row) for row in comparison] == [label(row) for row in canopy if "| no jump: " not in row]


def test_the_page_shows_the_canopy_fit_of_the_shipped_log(loen):
    assert SCRIPT.canopy_row(LABEL, loen[2]) in table(SCRIPT.CANOPY_HEADER)


@pytest.mark.slow
def test_the_page_shows_the_comparison_of_the_shipped_log(loen):
    # the free-fall fit of a tracking flight, which the model does not describe: no comparison
    track, phases, canopy = loen
    row = SCRIPT.comparison_row(LABEL, canopy, track, phases)
    assert row == f"| {LABEL} | {SCRIPT.NOT_ADEQUATE} |"
    assert row in table(SCRIPT.COMPARISON_HEADER)
