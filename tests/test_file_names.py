"""Names the file system cannot decode as UTF-8 (a Latin-1 ``Müller`` copied from an older system).

Linux file names are bytes: Python keeps the undecodable ones as lone
surrogates, which no UTF-8 file can hold. Every output must still be written,
and be valid for a strict reader.
"""

from __future__ import annotations

import json
import os
import shutil
import xml.dom.minidom
from pathlib import Path

import pytest

from paratrooper import REPORT_JUMP, ParameterError
from paratrooper.cli.main import main
from paratrooper.io.files import json_text
from paratrooper.io.geo import feature
from paratrooper.validation import file_text

DATA = Path(__file__).parent / "data"
LATIN1 = os.fsdecode(b"Sprung_M\xfcller")


def latin1_log(tmp_path: Path) -> Path:
    folder = tmp_path / "logs"
    folder.mkdir()
    log = folder / f"{LATIN1}.CSV"
    shutil.copy(DATA / "skyderby-loen-jump.CSV", log)
    return log


def test_a_file_names_undecodable_bytes_are_written_as_escapes():
    assert file_text(LATIN1) == "Sprung_M\\xfcller"
    assert file_text("Müller") == "Müller"  # text that is UTF-8 is kept
    assert file_text("\ud800") == "\\ud800"  # a surrogate no file name decodes to


def test_a_track_of_a_latin1_named_log_writes_every_map_output(tmp_path, capsys):
    # measured before: "internal error: UnicodeEncodeError: 'utf-8' codec can't encode character '\udcfc'" for
    # --kml and --map, after the work
    log = latin1_log(tmp_path)
    out = {s: tmp_path / f"out.{s}" for s in ("kml", "html", "geojson", "json")}
    argv = ["track", str(log), "--kml", str(out["kml"]), "--map", str(out["html"])]
    assert main([*argv, "--geojson", str(out["geojson"]), "--json", str(out["json"])]) == 0
    capsys.readouterr()
    for path in out.values():
        path.read_bytes().decode("utf-8")  # strict UTF-8: no byte of the name written raw
    xml.dom.minidom.parse(str(out["kml"]))
    assert "Sprung_M\\xfcller.CSV" in out["kml"].read_text(encoding="utf-8")
    for name in ("geojson", "json"):
        text = out[name].read_text(encoding="utf-8")
        assert "\\udcfc" not in text  # a lone surrogate's escape: I-JSON has none
        json.loads(text)


@pytest.mark.slow
def test_a_fit_of_a_latin1_named_log_writes_a_scenario_that_reads_back(tmp_path, capsys):
    # measured before: fit.json written, then the same internal error for the scenario
    log = latin1_log(tmp_path)
    scenario = tmp_path / "fit.toml"
    argv = ["fit", str(log), "--no-varying", "--json", str(tmp_path / "fit.json"), "--scenario-out", str(scenario)]
    assert main([*argv, "--quiet"]) == 0
    capsys.readouterr()
    from paratrooper.scenario.file import load_jump

    assert load_jump(scenario).name == "Sprung_M\\xfcller"


def test_a_scenario_named_by_latin1_bytes_gives_its_jump_a_writable_name(tmp_path):
    from paratrooper.scenario.file import load_jump, write_jump

    path = tmp_path / f"{LATIN1}.toml"
    path.write_text("mass = 90.0\n")
    jump = load_jump(path)
    assert jump.name == "Sprung_M\\xfcller"
    write_jump(jump, tmp_path / "again.toml")
    assert load_jump(tmp_path / "again.toml").name == jump.name


def test_a_jump_named_with_a_lone_surrogate_is_refused_by_name():
    # measured before: accepted, and its scenario written as TOML that no reader takes
    with pytest.raises(ParameterError, match=r"^name: must be text without lone surrogates, got '\\ud800'$"):
        REPORT_JUMP.with_(name="\ud800")


def test_strict_json_holds_no_lone_surrogate():
    text = json_text({LATIN1: [LATIN1, 1.0]})
    assert "\\udcfc" not in text
    assert json.loads(text) == {"Sprung_M\\xfcller": ["Sprung_M\\xfcller", 1.0]}


def test_a_map_features_paths_and_name_are_text_a_file_holds():
    f = feature("track", "Point", [45.0], [7.0], LATIN1, log=Path(f"/x/{LATIN1}.CSV"), speed=3.0)
    assert f.name == "Sprung_M\\xfcller"
    assert f.properties == {"log": "/x/Sprung_M\\xfcller.CSV", "speed": 3.0}


def test_a_netcdf_file_whose_name_is_not_utf8_is_read_as_its_copy_is(tmp_path):
    # measured before: "cannot read ... as NetCDF, it may be truncated or corrupted: 'utf-8' codec can't encode"
    from paratrooper.weather import read_profile

    source = DATA / "era5-bella-lui-excerpt.nc"
    latin1 = tmp_path / f"{LATIN1}.nc"
    shutil.copy(source, latin1)
    open_before = len(os.listdir("/proc/self/fd"))
    asked = {"lat": 46.5, "lon": 8.75, "time": "2020-02-22T13:00Z"}
    got, expected = read_profile(latin1, **asked), read_profile(source, **asked)
    assert got.altitude == expected.altitude
    assert got.wind_east == expected.wind_east
    assert len(os.listdir("/proc/self/fd")) == open_before  # its descriptor closed with the file
