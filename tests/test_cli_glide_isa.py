"""``--canopy PRESET`` on the command line makes the jump a scenario's ``[glide_canopy] preset`` makes.

``simulate --canopy ram-air --atmosphere isa`` was refused, "'isa' applies to
drag given as areas; lumped coefficients already include the air density",
said of the report's lumped round canopy that the preset replaces, while a
scenario with ``atmosphere = "isa"`` and the same preset ran: the gliding
canopy's airspeed follows the density.
"""

from __future__ import annotations

import json

import pytest

SCENARIO = 'atmosphere = "isa"\nduration = 70.0\n[glide_canopy]\npreset = "{preset}"\n'


def _end(path):
    """The deploy and the final state of a simulation's JSON."""
    run = json.loads(path.read_text(encoding="utf-8"))
    return run["deploy"], run["final"]


@pytest.mark.parametrize("preset", ["ram-air", pytest.param("mc6", marks=pytest.mark.slow)])
def test_a_preset_under_the_isa_flies_as_the_scenarios_preset_does(cli, tmp_path, preset):
    (tmp_path / "s.toml").write_text(SCENARIO.format(preset=preset), encoding="utf-8")
    typed = cli(["simulate", "--canopy", preset, "--atmosphere", "isa", "--duration", "70", "--json", "a.json"])
    assert typed.returncode == 0, typed.stderr
    filed = cli(["simulate", "--scenario", "s.toml", "--json", "b.json"])
    assert filed.returncode == 0, filed.stderr
    assert _end(tmp_path / "a.json") == _end(tmp_path / "b.json")


def test_the_report_jumps_lumped_canopy_under_the_isa_is_still_refused(cli):
    result = cli(["simulate", "--atmosphere", "isa"])
    assert result.returncode == 2
    assert "lumped coefficients already include the air density" in result.stderr
