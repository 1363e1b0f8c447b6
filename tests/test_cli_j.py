"""Input refusals: a wind table's columns that are not read, an opening too low to fly named by the option typed,
whole numbers echoed as typed, a scenario's table keys, and the names in a scenario's messages."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from paratrooper.cli.options import whole_option
from paratrooper.errors import ParameterError
from paratrooper.physics.wind import read_wind_table
from paratrooper.scenario.jump import Jump

ALLOWED = (
    "its header must name altitude,wind_x,wind_z or altitude,speed,direction, "
    "and may add wind_north,wind_east,temperature,pressure,density"
)


def refused(argv: list[str], capsys) -> str:
    """Run `argv`, check that it exits 2 with one line on stderr; return the line."""
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("header", "column", "layout"),
    [
        ("altitude,speed,direction,wind_x", "wind_x", "altitude,speed,direction"),
        ("altitude,wind_z,speed,direction", "wind_z", "altitude,speed,direction"),
        ("altitude,wind_x,wind_z,speed", "speed", "altitude,wind_x,wind_z"),
        ("altitude,wind_x,wind_z,wind_y", "wind_y", "altitude,wind_x,wind_z"),
        ("altitude,wind_x,wind_z,temp", "temp", "altitude,wind_x,wind_z"),
    ],
)
def test_a_wind_table_column_that_is_not_read_is_refused(tmp_path, header, column, layout):
    path = write(tmp_path / "w.csv", f"{header}\n0,10,0,1\n5000,10,0,1\n")
    with pytest.raises(ParameterError) as info:
        read_wind_table(path, heading=0.0)
    assert str(info.value) == (
        f"wind_table: {str(path)!r} has column {column!r} beside {layout}, which is not read; {ALLOWED}"
    )


def test_a_mixed_wind_table_is_refused_on_the_command_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "both2.csv", "altitude,speed,direction,wind_x\n0,10,0,1\n5000,10,0,1\n")
    line = refused(
        ["simulate", "--quiet", "--drag-law", "vector", "--wind-table", "both2.csv", "--heading", "0"], capsys
    )
    assert line == (
        "paratrooper: error: --wind-table: 'both2.csv' has column 'wind_x' beside altitude,speed,direction, "
        f"which is not read; {ALLOWED}"
    )


def test_a_weather_profiles_table_is_still_read(tmp_path):
    # the columns `paratrooper weather --csv` writes beside speed,direction (the atmosphere table's among them)
    path = write(
        tmp_path / "p.csv",
        "altitude,speed,direction,wind_north,wind_east,temperature,pressure,density\n"
        "0,10,90,0,-10,288.15,101325,1.225\n5000,10,90,0,-10,255.65,54019.9,0.736116\n",
    )
    # a wind from 90° true on a 90° track is a head wind: -10 m/s along x
    assert read_wind_table(path, heading=90.0).wind_x == pytest.approx((-10.0, -10.0), abs=1e-12)


def test_an_opening_too_low_to_fly_names_the_open_altitude(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = refused(["guide", "--canopy", "mc6", "--quiet", "--open-altitude", "1e-308", "--target", "0", "0"], capsys)
    assert line == (
        "paratrooper: error: --open-altitude: 1e-308 m above the ground is too low for any flight under canopy: "
        "open higher"
    )


def test_a_typed_final_approach_is_still_named(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["guide", "--canopy", "mc6", "--quiet", "--open-altitude", "1e-308", "--target", "0", "0"]
    line = refused([*argv, "--final-approach", "5"], capsys)
    assert line.startswith("paratrooper: error: --final-approach: must be shorter than the time under canopy")


def test_a_whole_number_beyond_its_limit_is_echoed_as_typed(capsys):
    line = refused(["simulate", "--max-iter", "1e30"], capsys)
    assert line == "paratrooper: error: --max-iter: must be a whole number from 1 to 100000, got '1e30'"


def test_a_seed_beyond_its_limit_is_echoed_as_typed(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["plan", "--target-at", "45", "7", "--heading", "30", "--quiet", "--altitude", "3000"]
    argv += ["--deploy-altitude", "1000", "--seed", "1e308", "--vary", "mass=normal:80:1", "--samples", "2"]
    line = refused(argv, capsys)
    assert line == "paratrooper: error: --seed: must be a whole number from 0 to 9223372036854775807, got '1e308'"


@pytest.mark.parametrize(
    ("seen", "expected"),
    [(lambda v: v, 1000), (str, "1000"), (lambda v: pickle.loads(pickle.dumps(v)), 1000)],
    ids=["value", "printed", "sent-to-a-worker"],
)
def test_a_whole_number_written_as_a_float_is_still_its_number(seen, expected):
    assert seen(whole_option("1e3")) == expected


WIND_TABLE = "must be a CSV file name (beside the scenario) or a [wind_table] table of altitude, wind_x, wind_z arrays"
ATMOSPHERE_TABLE = (
    "must be a CSV file name (beside the scenario) or a [atmosphere_table] table of altitudes, temperatures, "
    "pressures, densities arrays"
)


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("wind_table = 5", f"wind_table in s.toml: {WIND_TABLE}, got 5"),
        ("wind_table = true", f"wind_table in s.toml: {WIND_TABLE}, got True"),
        ("wind_table = [1, 2]", f"wind_table in s.toml: {WIND_TABLE}, got [1, 2]"),
        ("atmosphere_table = 5.5", f"atmosphere_table in s.toml: {ATMOSPHERE_TABLE}, got 5.5"),
        (
            "max_iter = 5",
            "max_iter in s.toml: is a numerical setting: give it under numerics ([numerics] in a scenario)",
        ),
    ],
)
def test_a_scenarios_misplaced_key_says_what_is_allowed(tmp_path, capsys, monkeypatch, line, message):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "s.toml", line + "\n")
    assert refused(["simulate", "--scenario", "s.toml"], capsys) == f"paratrooper: error: {message}"


def test_a_scenarios_uncertainty_is_told_in_its_keys(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "u10.toml", '[uncertainty]\nwind_speed = "normal:5:1"\n')
    assert refused(["dispersion", "--scenario", "u10.toml", "--samples", "3", "--seed", "1"], capsys) == (
        "paratrooper: error: uncertainty.wind_speed in u10.toml: wind_speed and wind_direction go together "
        "(a fixed one as choice:VALUE)"
    )


def test_a_vary_option_is_told_in_option_spellings(capsys):
    line = refused(["dispersion", "--vary", "wind-speed=normal:5:1", "--samples", "3", "--seed", "1"], capsys)
    assert line == (
        "paratrooper: error: --vary wind-speed=normal:5:1: wind-speed and wind-direction go together "
        "(a fixed one as choice:VALUE)"
    )


def test_a_numerical_setting_beside_a_jumps_parameters_says_where_it_goes():
    with pytest.raises(ParameterError, match=r"^fidelity: is a numerical setting: give it under numerics"):
        Jump.from_dict({"fidelity": "fast"})
