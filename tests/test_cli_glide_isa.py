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


GLIDE = ["--canopy", "glide", "--canopy-airspeed", "10", "--glide-ratio", "2", "--max-turn-rate", "20"]


def test_a_glide_canopy_of_options_flies_in_the_density_given(cli, tmp_path):
    # measured before: "--air-density: ... the jump's lumped coefficients already include the air density: it
    # changes nothing in this jump", where a scenario's glide_canopy of the same numbers ran at 7.07 m/s
    typed = cli(["simulate", *GLIDE, "--air-density", "0.6125", "--duration", "ground", "--json", "a.json"])
    assert typed.returncode == 0, typed.stderr
    final = json.loads((tmp_path / "a.json").read_text(encoding="utf-8"))["final"]
    # the canopy's sink, airspeed over glide ratio at its reference density 1.225 kg/m³, grows as sqrt(ρ0/ρ)
    assert -final["vy"] == pytest.approx(10.0 / 2.0 * (1.225 / 0.6125) ** 0.5, rel=1e-3)
    isa = cli(["simulate", *GLIDE, "--atmosphere", "isa", "--duration", "70"])
    assert isa.returncode == 0, isa.stderr
