"""``--roll-time`` is the guidance's: a jump's subcommands refuse it, ``guide`` of a whole jump takes it.

A jump flies its heading programme's turn rates as given; the roll time
bounds how fast ``guide`` changes them. Measured before: ``simulate
--roll-time 60`` of a programme turning at 45 degrees/s either way landed
where ``--roll-time 0`` does, the option dropped without a word.
"""

from __future__ import annotations

import pytest

from paratrooper.cli.main import main

from .conftest import ROOT


@pytest.mark.parametrize("command", ["simulate", "dispersion", "plan"])
def test_a_jumps_subcommand_refuses_a_roll_time_in_one_line(command, capsys):
    where = ["--target-at", "45", "7", "--heading", "90"] if command == "plan" else []
    assert main([command, "--canopy", "ram-air", "--roll-time", "60", *where]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "paratrooper: error: --roll-time: bounds how fast the guidance changes the turn rate (paratrooper guide, "
        "plan --reachable-area); a jump flies its heading programme's turn rates as given: leave --roll-time out"
    ]


def test_guide_of_a_whole_jump_takes_a_roll_time(capsys):
    # out of its range, so that nothing is solved: the option reaches the canopy (0 to 60 s)
    scenario = str(ROOT / "examples" / "glide.toml")
    assert main(["guide", "--scenario", scenario, "--target", "100", "100", "--roll-time", "100"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --roll-time: must be a finite number")


def test_a_canopy_option_over_a_scenarios_canopy_is_named_as_typed(capsys):
    # measured before: "glide_canopy.max_turn_rate in examples/glide.toml", a key the file gives as 30
    scenario = str(ROOT / "examples" / "glide.toml")
    assert main(["simulate", "--scenario", scenario, "--max-turn-rate", "1000"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --max-turn-rate: must be a finite number")


def test_a_typed_turn_rate_a_scenarios_programme_exceeds_is_named_as_typed(capsys):
    # measured before: "... more than the canopy's max_turn_rate of 5 degrees/s", the file's key for the typed bound
    scenario = str(ROOT / "examples" / "glide.toml")
    assert main(["simulate", "--scenario", scenario, "--max-turn-rate", "5"]) == 2
    assert capsys.readouterr().err == (
        f"paratrooper: error: glide_canopy.heading_programme in {scenario}: turns at 18 degrees/s from t = 0 s, "
        "more than the canopy's --max-turn-rate of 5 degrees/s\n"
    )


def test_a_typed_programme_replaces_the_scenarios_and_only_it_is_held_to_a_typed_turn_rate(capsys):
    # measured before: refused for the file's programme (18 degrees/s), which the typed one replaces, never flown
    scenario = str(ROOT / "examples" / "glide.toml")
    argv = ["simulate", "--scenario", scenario, "--max-turn-rate", "10", "--fidelity", "fast", "--quiet"]
    assert main([*argv, "--heading-programme", "90"]) == 0
    assert capsys.readouterr().err == ""


def test_plans_reachable_area_takes_a_roll_time(capsys):
    # its farthest flights are the guidance's: out of its range, so that nothing is solved
    argv = ["plan", "--canopy", "ram-air", "--target-at", "45", "7", "--heading", "90", "--reachable-area", "8"]
    assert main([*argv, "--roll-time", "100"]) == 2
    assert capsys.readouterr().err.startswith("paratrooper: error: --roll-time: must be a finite number")
