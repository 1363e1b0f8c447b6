"""The library's writers never write over a file the jump was made from (its wind table, its atmosphere table)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from paratrooper import Numerics, ParameterError, run_dispersion, simulate
from paratrooper.planning.footprint import to_json as dispersion_json
from paratrooper.planning.uncertainty import Normal
from paratrooper.scenario.file import load_jump, write_jump
from paratrooper.scenario.jump import jump_inputs

EXAMPLES = Path(__file__).parents[1] / "examples"


@pytest.fixture(scope="module")
def day(tmp_path_factory):
    """The windy example copied beside its sounding, its jump, and the jump's result."""
    folder = tmp_path_factory.mktemp("day")
    for name in ("windy.toml", "sounding.csv"):
        shutil.copy(EXAMPLES / name, folder / name)
    jump = load_jump(folder / "windy.toml").with_(numerics=Numerics(fidelity="fast"))
    return folder, jump, simulate(jump)


def test_a_jump_names_the_files_it_was_made_from(day):
    folder, jump, _ = day
    assert {k: Path(v).resolve() for k, v in jump_inputs(jump).items()} == {
        "file of the jump's scenario": (folder / "windy.toml").resolve(),
        "file of the jump's wind": (folder / "sounding.csv").resolve(),
    }


WRITERS = {
    "to_csv": (lambda jump, result, path: result.to_csv(path), "path"),
    "to_json": (lambda jump, result, path: result.to_json(path), "path"),
    "write_jump": (lambda jump, result, path: write_jump(jump, path), "path"),
    "dispersion csv_path": (
        lambda jump, result, path: run_dispersion(jump, {"mass": Normal(80.0, 1.0)}, 2, 1, csv_path=path),
        "csv_path",
    ),
}


@pytest.mark.parametrize(
    ("writer", "name", "what"),
    [
        *((w, "sounding.csv", "file of the jump's wind") for w in WRITERS),
        # a jump saved over the scenario it was read from is saved (below); its results are not
        *((w, "windy.toml", "file of the jump's scenario") for w in WRITERS if w != "write_jump"),
    ],
)
def test_an_output_over_a_file_the_jump_was_read_from_is_refused_and_the_file_kept(day, writer, name, what):
    # measured before: each wrote over the sounding, and a result over windy.toml, without a word
    folder, jump, result = day
    write, parameter = WRITERS[writer]
    path = folder / name
    before = path.read_bytes()
    with pytest.raises(ParameterError) as info:
        write(jump, result, path)
    assert str(info.value) == f"{parameter}: {str(path)!r} is the input {what}: give another file"
    assert path.read_bytes() == before


def test_a_dispersions_json_over_its_base_jumps_wind_table_is_refused(day, tmp_path):
    folder, jump, _ = day
    result = run_dispersion(jump, {"mass": Normal(80.0, 1.0)}, 2, 1)
    table = folder / "sounding.csv"
    before = table.read_bytes()
    with pytest.raises(ParameterError, match="is the input file of the jump's wind"):
        dispersion_json(result, path=table)
    assert table.read_bytes() == before
    dispersion_json(result, path=tmp_path / "d.json")  # another file is written
    assert (tmp_path / "d.json").stat().st_size > 0


def test_the_jumps_files_are_where_they_were_read_whatever_folder_the_process_moves_to(tmp_path, monkeypatch):
    # measured before: after os.chdir, write_jump(jump, '../sounding.csv') replaced the sounding, and a
    # sounding.csv of the new folder was refused as the jump's
    for name in ("windy.toml", "sounding.csv"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    jump = load_jump("windy.toml")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    before = (tmp_path / "sounding.csv").read_bytes()
    with pytest.raises(ParameterError, match="is the input file of the jump's wind"):
        write_jump(jump, "../sounding.csv")
    assert (tmp_path / "sounding.csv").read_bytes() == before
    write_jump(jump, "sounding.csv")  # another file of the same name, in the folder moved to
    assert (tmp_path / "elsewhere" / "sounding.csv").read_text().startswith("altitude")


def test_a_scaled_tables_file_is_the_jumps_too(day):
    import dataclasses

    from paratrooper.physics.wind import VeeredWind

    folder, jump, _ = day
    scaled = dataclasses.replace(jump, wind=VeeredWind(jump.wind, 1.2, 10.0))
    assert list(jump_inputs(scaled).values()) == list(jump_inputs(jump).values())


def test_where_a_tables_file_was_read_is_no_part_of_the_jump(day, tmp_path):
    # its absolute path written out made every scenario and JSON name a path of the machine that wrote them
    import json

    from paratrooper.scenario.file import read_scenario, to_toml

    folder, jump, result = day
    assert "origin" not in jump.to_dict()["wind_table"]
    assert "origin" not in to_toml(jump)
    assert "origin" not in json.loads(result.to_json())["parameters"]["wind_table"]
    write_jump(jump, tmp_path / "again.toml")
    assert load_jump(tmp_path / "again.toml").wind == jump.wind  # read back, the same table
    assert "wind_table" in read_scenario(tmp_path / "again.toml")


def test_a_fits_json_over_the_log_it_was_fitted_to_is_refused(tmp_path):
    # measured before: FitResult.to_json('J3.CSV') replaced the FlySight log with the fit's JSON
    from paratrooper.logs.fit import fit_freefall, segment
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track

    log = tmp_path / "loen.CSV"
    shutil.copy(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV", log)
    track = read_track(log)
    phases = find_phases(track)
    t0, t1 = segment(phases.exit.t, phases.deploy.t)
    # the first 12 s of the free fall: any fit has the files it was fitted to (the whole wingsuit flight took 9 s)
    fit = fit_freefall(track, t0, min(t1, t0 + 12.0), band_height=None, varying=False, stderr=False)
    before = log.read_bytes()
    with pytest.raises(ParameterError) as info:
        fit.to_json(log)
    assert info.value.parameter == "path"
    assert info.value.message.endswith(" is the input fitted log: give another file")
    assert log.read_bytes() == before
    assert "files" not in fit.to_json(tmp_path / "fit.json")  # where the log was is no part of the fit


def test_a_figure_over_the_jumps_wind_table_is_refused_before_any_is_drawn(day, tmp_path):
    # measured before: save_figures(result, folder) replaced a sounding named trajectory.png with the figure
    import math

    from paratrooper import REPORT_JUMP, read_wind_table
    from paratrooper.plotting import save_figures

    table = tmp_path / "trajectory.png"
    shutil.copy(EXAMPLES / "sounding.csv", table)
    jump = REPORT_JUMP.with_(
        drag_law="vector", wind=read_wind_table(table, heading=30.0), duration=math.inf,
        numerics=Numerics(fidelity="fast"),
    )  # fmt: skip
    before = table.read_bytes()
    with pytest.raises(ParameterError, match="is the input file of the jump's wind"):
        save_figures(simulate(jump), tmp_path)
    assert table.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trajectory.png"]  # no other figure either


@pytest.mark.parametrize(
    "write",
    [lambda result, path: result.to_csv(path), lambda result, path: result.to_json(path)],
    ids=["to_csv", "to_json"],
)
@pytest.mark.parametrize(
    ("name", "said"),
    [
        ("new.csv/", "new.csv/' names a folder: give a file name"),
        ("new.csv/.", "new.csv/.' names a folder: give a file name"),
        ("missing/../new.csv", "missing/..' does not exist"),
    ],
)
def test_a_library_output_named_as_a_folder_is_refused_not_written_as_a_file(day, tmp_path, write, name, said):
    # the real path drops the slash and the dot, and walks '..' out of a folder that does not exist: each was
    # written as the file 'new.csv'
    _, _, result = day
    with pytest.raises(ParameterError) as info:
        write(result, f"{tmp_path}/{name}")
    assert str(info.value).endswith(said)
    assert list(tmp_path.iterdir()) == []


def test_an_output_named_as_a_folder_over_a_file_leaves_the_file(day, tmp_path):
    # measured before: 'keep.csv/.' was written over keep.csv
    _, _, result = day
    keep = tmp_path / "keep.csv"
    keep.write_text("kept\n")
    with pytest.raises(ParameterError):
        result.to_csv(f"{keep}/.")
    assert keep.read_text() == "kept\n"


def test_a_jump_saved_over_the_scenario_it_was_read_from_is_saved(tmp_path):
    for name in ("windy.toml", "sounding.csv"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    jump = load_jump(tmp_path / "windy.toml").with_(mass=95.0)
    write_jump(jump, tmp_path / "windy.toml")
    assert load_jump(tmp_path / "windy.toml") == jump


def test_where_a_scenario_was_read_is_no_part_of_the_jump(day):
    _, jump, _ = day
    assert jump.origin is not None
    unread = jump.with_(origin=None)
    assert unread == jump
    assert hash(unread) == hash(jump)
    assert unread.to_dict() == jump.to_dict()
    assert "origin" not in repr(jump)
