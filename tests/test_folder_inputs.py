"""A folder of logs given to ``track`` or ``fit``: the logs found in it, and their sensor logs, are inputs.

``track FOLDER --json FOLDER/log.CSV`` read the log and wrote its JSON over
it (exit 0); so did every output of ``track`` onto a log, or onto the
``SENSOR.CSV`` beside one, found in the folder. At the end: the phases
refuse what is not a Track by :func:`paratrooper.logs.tracks.check_track`.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from tests.test_tracks_phases import climb_to, profile, standard_jump

#: A FlySight 2 TRACK.CSV (an excerpt of a wingsuit jump).
FLYSIGHT2 = Path(__file__).parent / "data" / "skyderby-fs2-excerpt.CSV"
#: A FlySight 2 SENSOR.CSV's first lines: the sensor log beside a track is read if it can be, else noted.
SENSOR = "$FLYS,1\n$COL,IMU,time,wx,wy,wz,ax,ay,az,temperature\n$DATA\n"


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def jump_folder(tmp_path: Path, monkeypatch) -> Path:
    """A folder holding one synthetic FlySight 1 log of a jump, ``f1/loen.CSV``, in `tmp_path`, the working folder.

    Paths are relative, as typed: a message cuts a long path's middle out.
    """
    monkeypatch.chdir(tmp_path)
    folder = Path("f1")
    folder.mkdir()
    text, _ = profile(standard_jump(climb_to(1500.0), exit_altitude=1500.0, freefall_time=20.0, after=5.0))
    (folder / "loen.CSV").write_text(text, encoding="utf-8")
    return folder


def flysight2_folder(tmp_path: Path, monkeypatch) -> Path:
    """A FlySight 2 session ``fs2`` in `tmp_path`, the working folder: a jump's folder with TRACK.CSV and SENSOR.CSV."""
    monkeypatch.chdir(tmp_path)
    folder = Path("fs2") / "24-08-04_09-06-29"
    folder.mkdir(parents=True)
    shutil.copyfile(FLYSIGHT2, folder / "TRACK.CSV")
    (folder / "SENSOR.CSV").write_text(SENSOR)
    return folder


@pytest.mark.parametrize("option", ["--json", "--geojson", "--kml"])
def test_track_of_a_folder_keeps_the_log_found_in_it(tmp_path, monkeypatch, capsys, option):
    # measured before: rc 0, "wrote f1/loen.CSV", the log replaced by the JSON (GeoJSON, KML)
    folder = jump_folder(tmp_path, monkeypatch)
    before = (folder / "loen.CSV").read_bytes()
    run(capsys, "track", folder, option, folder / "loen.CSV")
    assert (folder / "loen.CSV").read_bytes() == before


@pytest.mark.parametrize("option", ["--json", "--geojson", "--kml", "--map"])
def test_track_of_a_folder_refuses_an_output_onto_a_log_in_it_in_one_line(tmp_path, monkeypatch, capsys, option):
    # measured before: nothing on stderr (rc 0) for --json, --geojson, --kml; --map: "must end in .html, got ..."
    folder = jump_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "track", folder, option, folder / "loen.CSV")
    assert err == (
        f"paratrooper: error: {option}: '{folder / 'loen.CSV'}' is the input LOG (found in the folder "
        f"'{folder}'): give another file\n"
    )


@pytest.mark.parametrize("option", ["--json", "--geojson"])
def test_track_of_a_folder_refuses_before_printing_anything(tmp_path, monkeypatch, capsys, option):
    # measured before: the phases printed ("log 'f1/loen.CSV' (FlySight 1): 2333 valid fixes ..."), then written over
    folder = jump_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "track", folder, option, folder / "loen.CSV")
    assert out == ""


def test_track_of_a_folder_exits_2_on_an_output_onto_a_log_in_it(tmp_path, monkeypatch, capsys):
    # measured before: exit status 0
    folder = jump_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "track", folder, "--json", folder / "loen.CSV")
    assert status == 2


def test_track_of_a_folder_refuses_a_symlink_to_a_log_in_it(tmp_path, monkeypatch, capsys):
    # measured before: rc 0, the GeoJSON written through the link over loen.CSV
    folder = jump_folder(tmp_path, monkeypatch)
    before = (folder / "loen.CSV").read_bytes()
    Path("map.geojson").symlink_to(folder / "loen.CSV")
    run(capsys, "track", folder, "--geojson", "map.geojson")
    assert (folder / "loen.CSV").read_bytes() == before


def test_track_of_a_folder_refuses_a_hard_link_to_a_log_in_it(tmp_path, monkeypatch, capsys):
    # measured before: nothing on stderr (rc 0): out.json, the link, was replaced by the JSON
    folder = jump_folder(tmp_path, monkeypatch)
    Path("out.json").hardlink_to(folder / "loen.CSV")
    status, out, err = run(capsys, "track", folder, "--json", "out.json")
    assert err.endswith(f"out.json' is the input LOG (found in the folder '{folder}'): give another file\n")


@pytest.mark.parametrize("name", ["TRACK.CSV", "SENSOR.CSV"])
def test_track_of_a_flysight2_folder_keeps_its_track_and_sensor_log(tmp_path, monkeypatch, capsys, name):
    # measured before: rc 0, SENSOR.CSV (and TRACK.CSV) replaced by the JSON (b'{\n  "exit"...')
    folder = flysight2_folder(tmp_path, monkeypatch)
    before = (folder / name).read_bytes()
    run(capsys, "track", Path("fs2"), "--json", folder / name)
    assert (folder / name).read_bytes() == before


def test_track_of_a_flysight2_folder_names_the_sensor_log_refused(tmp_path, monkeypatch, capsys):
    # measured before: nothing on standard error (rc 0): the KML written over SENSOR.CSV
    folder = flysight2_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "track", Path("fs2"), "--kml", folder / "SENSOR.CSV")
    assert err == (
        f"paratrooper: error: --kml: '{folder / 'SENSOR.CSV'}' is the input sensor log beside LOG (found in the "
        f"folder 'fs2'): give another file\n"
    )


def test_track_of_several_folders_names_the_log_refused_by_its_number(tmp_path, monkeypatch, capsys):
    # measured before: nothing on standard error (rc 0): the JSON written over f1/loen.CSV
    flysight2_folder(tmp_path, monkeypatch)
    folder = jump_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "track", Path("fs2"), folder, "--json", folder / "loen.CSV")
    assert err == (
        f"paratrooper: error: --json: '{folder / 'loen.CSV'}' is the input LOG 2 (found in the folder "
        f"'{folder}'): give another file\n"
    )


def test_track_figures_of_a_folder_are_not_written_through_a_link_onto_its_log(tmp_path, monkeypatch, capsys):
    # measured before: TRACK.CSV replaced by the PNG (b"\x89PNG..."), written through the link track_speed.png
    folder = flysight2_folder(tmp_path, monkeypatch)
    before = (folder / "TRACK.CSV").read_bytes()
    (folder / "track_speed.png").symlink_to("TRACK.CSV")
    run(capsys, "track", Path("fs2"), "--figures", folder)
    assert (folder / "TRACK.CSV").read_bytes() == before


@pytest.mark.parametrize("option", ["--json", "--scenario-out"])
def test_fit_of_a_folder_names_the_folder_of_the_sensor_log_refused(tmp_path, monkeypatch, capsys, option):
    # measured before: refused, but as "... is the input sensor log beside LOG: give another file", no folder said
    folder = flysight2_folder(tmp_path, monkeypatch)
    status, out, err = run(capsys, "fit", Path("fs2"), option, folder / "SENSOR.CSV")
    assert err == (
        f"paratrooper: error: {option}: '{folder / 'SENSOR.CSV'}' is the input sensor log beside LOG (found in "
        f"the folder 'fs2'): give another file\n"
    )


def test_the_phases_refuse_what_is_not_a_track_as_every_reader_of_a_log_does():
    # measured before: the whole repr in the message ("got 'log-xxxx...xxxx.csv'", 90 characters after "got ")
    from paratrooper.logs.phases import find_jumps

    with pytest.raises(TypeError) as refused:
        find_jumps("log-" + "x" * 80 + ".csv")
    assert (
        str(refused.value)
        == "track must be a paratrooper Track (read_track), got 'log-xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx..."
    )


@pytest.mark.parametrize("command", ["track", "fit"])
def test_a_log_name_too_long_for_the_file_system_is_one_line(capsys, command):
    # measured before: "internal error: OSError: [Errno 36] File name too long", exit 1
    name = "a" * 300 + ".CSV"
    status, out, err = run(capsys, command, name)
    assert status == 2
    (line,) = err.strip().splitlines()
    assert line.startswith("paratrooper: error: log: cannot read '")
    assert line.endswith("': File name too long")


@pytest.mark.parametrize("entry", ["folder", "fifo", "dangling link"])
def test_a_folder_of_logs_passes_over_what_is_no_file(tmp_path, monkeypatch, capsys, entry):
    # measured before: "log: 'f1/sub.CSV' is a folder, expected a file" (a FIFO: a 10-s wait; a dangling link:
    # refused), exit status 2, for one entry that is no log beside the logs
    import os

    folder = jump_folder(tmp_path, monkeypatch)
    odd = folder / "odd.CSV"
    if entry == "folder":
        odd.mkdir()
    elif entry == "fifo":
        os.mkfifo(odd)
    else:
        odd.symlink_to(folder / "gone.CSV")
    status, out, err = run(capsys, "track", folder)
    assert status == 0, err
    assert "loen.CSV" in out
