import dataclasses

import pytest

from paratrooper import REPORT_JUMP, Numerics, ParameterError
from paratrooper.scenario.file import load_jump, to_toml, write_jump


def test_round_trip(tmp_path):
    jump = dataclasses.replace(REPORT_JUMP, name='odd "name"', mass=95.5, numerics=Numerics("report", 0.5))
    path = tmp_path / "j.toml"
    write_jump(jump, path)
    assert load_jump(path) == jump


@pytest.mark.parametrize(
    "name", ["two\nlines", "tab\there", "bell\x07", "nul\x00end", "delete\x7f", 'back\\slash "quoted"', "ünïcode ✓"]
)
def test_a_name_with_a_newline_or_a_control_character_reads_back(tmp_path, name):
    # TOML's basic strings may hold no raw control character: each must be escaped
    jump = dataclasses.replace(REPORT_JUMP, name=name)
    path = tmp_path / "j.toml"
    write_jump(jump, path)
    assert load_jump(path).name == name
    assert load_jump(path) == jump


def test_text_layout():
    text = to_toml(REPORT_JUMP)
    assert "altitude = 5000.0" in text
    assert "[numerics]" in text


def test_overrides(tmp_path):
    path = tmp_path / "j.toml"
    write_jump(REPORT_JUMP, path)
    assert load_jump(path, mass=70.0).jumper.mass == 70.0


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("altitude = ", "^scenario: .* is not valid TOML"),
        # each named by its key and the file, as the command line names them
        ("altitude = -5", "^altitude in .*bad.toml: must be a finite number > 0"),
        ("altitude = 'high'", "^altitude in .*bad.toml: must be a finite number"),
        ("heigth = 5000", "^heigth in .*bad.toml: is not a jump parameter"),
        ("[numerics]\nfidelity = 'best'", "^numerics.fidelity in .*bad.toml: must be one of"),
    ],
)
def test_bad_files(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=match):
        load_jump(path)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="^scenario: file .* does not exist"):
        load_jump(tmp_path / "nope.toml")


def test_round_trip_of_a_jump_without_the_reports_values(tmp_path):
    # only the AAD deploys, and the canopy replaces the lumped drag: TOML writes `false` for the absent values
    jump = dataclasses.replace(
        REPORT_JUMP, deploy_time=None, aad_altitude=750.0, drag_open=None, canopy_diameter=7.0, canopy_cd=0.56
    )
    write_jump(jump, tmp_path / "aad.toml")
    assert "deploy_time = false" in (tmp_path / "aad.toml").read_text()
    assert load_jump(tmp_path / "aad.toml") == jump


def test_a_files_bad_value_under_an_override_is_refused_by_its_key_and_file(tmp_path):
    # measured before: load_jump(path, mass=80.0) took a file of mass = -1, which the command line refuses
    path = tmp_path / "bad.toml"
    path.write_text("mass = -1.0\nwind_x = 2.0\n")
    with pytest.raises(ParameterError, match=r"^mass in .*bad.toml: must be a finite number"):
        load_jump(path, mass=80.0)


def test_a_files_bad_setting_under_an_override_is_named_once(tmp_path):
    # measured before: "numerics.max_time in bad.toml in bad.toml: must be a finite number > 0"
    path = tmp_path / "bad.toml"
    path.write_text("[numerics]\nmax_time = -4\n")
    with pytest.raises(ParameterError) as info:
        load_jump(path, numerics={"max_time": 10.0})
    assert str(info.value).startswith(f"numerics.max_time in {path}: must be a finite number > 0")
