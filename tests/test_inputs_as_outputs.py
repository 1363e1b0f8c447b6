"""No output of a run may be a file the run reads: a typed --weather, and the files a scenario names.

Measured before: ``guide --weather e.nc --json e.nc`` solved, wrote its JSON
over the NetCDF file and exited 0, as it did over a scenario's ``[weather]``
file or wind table; ``simulate``, ``dispersion`` and ``plan`` wrote over a
scenario's ``atmosphere_table``; a typed ``--weather`` given as an output
was refused as "the input wind table of None".
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.test_cli_f import refused

DATA = Path(__file__).parent / "data"
ERA5 = DATA / "era5-bella-lui-excerpt.nc"
WEATHER = ["--weather", "e.nc", "--time", "2020-02-22T12Z", "--ground-elevation", "300"]
AIR = "altitude,temperature,pressure,density\n0,288.15,101325,1.225\n5000,255.65,54019.9,0.7361\n"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copy(ERA5, tmp_path / "e.nc")
    (tmp_path / "air.csv").write_text(AIR, encoding="utf-8")
    return tmp_path


@pytest.mark.parametrize(
    "argv",
    [
        ["guide", *WEATHER, "--open-at", "46.5", "8.75", "--heading", "10", "--open-altitude", "1000"],
        ["guide", *WEATHER, "--open-at", "46.5", "8.75", "--heading", "10", "--open-altitude", "1000", "--geojson"],
        [
            "simulate",
            *WEATHER,
            "--exit",
            "46.5",
            "8.75",
            "--heading",
            "40",
            "--drag-law",
            "vector",
            "--altitude",
            "4000",
        ],
    ],
    ids=["guide --json", "guide --geojson", "simulate --json"],
)
def test_the_weather_file_as_an_output_is_refused_naming_weather(folder, capsys, argv):
    before = (folder / "e.nc").read_bytes()
    option = "--geojson" if argv[-1] == "--geojson" else "--json"
    argv = [*argv, "e.nc"] if option == "--geojson" else [*argv, "--json", "e.nc"]
    if argv[0] == "guide":
        argv += ["--target", "10", "10"]
    line = refused(argv, capsys)
    assert line == f"paratrooper: error: {option}: 'e.nc' is the input --weather: give another file"
    assert (folder / "e.nc").read_bytes() == before


def test_a_scenarios_weather_file_as_a_guides_output_is_refused(folder, capsys):
    (folder / "w.toml").write_text(
        'name = "w"\ndrag_law = "vector"\nheading = 40\naltitude = 2000\ndeploy_altitude = 1300\n'
        'deploy_time = false\nground_elevation = 300\n[glide_canopy]\npreset = "mc6"\n'
        '[weather]\nfile = "e.nc"\ntime = "2020-02-22T12:00Z"\n',
        encoding="utf-8",
    )
    before = (folder / "e.nc").read_bytes()
    argv = ["guide", "--scenario", "w.toml", "--exit", "46.5", "8.75", "--heading", "40", "--target", "10", "10"]
    line = refused([*argv, "--json", "e.nc"], capsys)
    assert line == "paratrooper: error: --json: 'e.nc' is the input weather file of w.toml: give another file"
    assert (folder / "e.nc").read_bytes() == before


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["simulate"], "--csv"),
        (["dispersion", "--vary", "mass=normal:80:2", "--samples", "3"], "--csv"),
        (["plan", "--target-at", "45", "7", "--heading", "3", "--ground-elevation", "0"], "--json"),
    ],
    ids=["simulate", "dispersion", "plan"],
)
def test_a_scenarios_atmosphere_table_as_an_output_is_refused(folder, capsys, argv, option):
    (folder / "a.toml").write_text(
        'name = "a"\nfreefall_drag_area = 0.5\ncanopy_diameter = 7\ncanopy_cd = 0.56\natmosphere_table = "air.csv"\n',
        encoding="utf-8",
    )
    line = refused([*argv, "--scenario", "a.toml", option, "air.csv"], capsys)
    assert line == f"paratrooper: error: {option}: 'air.csv' is the input atmosphere table of a.toml: give another file"
    assert (folder / "air.csv").read_text(encoding="utf-8") == AIR
