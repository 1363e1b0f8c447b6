"""What ``paratrooper fit`` refuses from its logs' jumps before any solve: one jump twice, bands, a scenario without ground.

The logs are made from the shipped Loen BASE jump (tests/data/README.md):
thinned, exported as GPX, cut, or moved to another day.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import pytest

from paratrooper.cli.log_options import check_distinct_jumps
from paratrooper.logs.phases import find_jumps
from paratrooper.logs.tracks import read_track
from tests.test_tracks_cli import BASE, one_line, run

#: The options of a quick fit: no fit runs in these tests, which all refuse before it.
QUICK = ("--no-varying", "--workers", "1")


def base_parts() -> tuple[list[str], list[str]]:
    """The Loen log's two header lines and its data rows."""
    lines = BASE.read_text(encoding="utf-8").splitlines(keepends=True)
    return lines[:2], lines[2:]


def written(folder: Path, name: str, lines: list[str]) -> Path:
    path = folder / name
    path.write_text("".join(lines), encoding="utf-8")
    return path


def raised(rows: list[str]) -> list[str]:
    """`rows` 0.37 m higher: another device's fixes of the same jump, none of them the log's own."""
    out = []
    for cells in csv.reader(rows):
        cells[3] = f"{float(cells[3]) + 0.37:.3f}"
        out.append(",".join(cells) + "\n")
    return out


def thinned(folder: Path) -> Path:
    """Every other fix of the log, from another device: other fixes, the same jump."""
    header, rows = base_parts()
    return written(folder, "thinned.CSV", header + raised(rows[::2]))


def as_gpx(folder: Path) -> Path:
    """The log as a GPX track from another device: positions and times, no velocities."""
    _, rows = base_parts()
    points = [
        f'<trkpt lat="{r[1]}" lon="{r[2]}"><ele>{r[3]}</ele><time>{r[0]}</time></trkpt>\n'
        for r in csv.reader(raised(rows))
    ]
    path = folder / "loen.gpx"
    path.write_text(
        '<?xml version="1.0"?>\n<gpx version="1.1" creator="test"><trk><trkseg>\n'
        + "".join(points)
        + "</trkseg></trk></gpx>\n",
        encoding="utf-8",
    )
    return path


def switched_on_in_free_fall(folder: Path) -> Path:
    """The log from 08:03:25, six seconds after the exit: a second device on the same jumper."""
    header, rows = base_parts()
    return written(folder, "late.CSV", header + raised([r for r in rows if r[11:19] >= "08:03:25"]))


def a_day_later(folder: Path, rows: list[str], name: str = "later.CSV") -> Path:
    """`rows` of the log a day later, through other points (its own positions are refused as a copy)."""
    header, _ = base_parts()
    return written(folder, name, header + raised([r.replace("2017-06-05", "2017-06-06") for r in rows]))


def cut() -> list[str]:
    """The log from 08:03:18 (falling already) to 08:04:20 (under canopy, aloft): no ground at rest."""
    return [r for r in base_parts()[1] if "08:03:18" <= r[11:19] < "08:04:20"]


@pytest.mark.parametrize("make", [thinned, as_gpx, switched_on_in_free_fall], ids=lambda f: f.__name__)
def test_a_log_of_the_same_jump_with_other_fixes_is_refused(make, tmp_path, capsys):
    # fit counted it as a second jump: a jump-to-jump spread of 0.0 % from one jump
    other = make(tmp_path)
    argv = ("fit", BASE, other, *QUICK, "--no-bands", "--json", tmp_path / "f.json")
    status, out, err = run(capsys, *argv, "--scenario-out", tmp_path / "s.toml")
    assert status == 2
    # the jumper leaves the cliff within 08:03:19 of the log (its vertical speed 0.5 m/s at 19.20,
    # 2.0 m/s at 19.40, 3.8 m/s at 19.60) and is falling at 08:03:25, where the late log begins
    when = r"2017-06-05T08:03:(19|25)\.\d{3}Z"
    expected = (
        re.escape(
            f"paratrooper: error: LOG 2: {str(other)!r} falls at the same UTC time as LOG 1 ({str(BASE)!r}), from "
        )
        + when
        + re.escape(", the same jump: give each log once")
    )
    assert re.fullmatch(expected, one_line(err)), err


def test_a_refused_same_jump_fits_nothing(tmp_path, capsys):
    other = thinned(tmp_path)
    status, out, err = run(capsys, "fit", BASE, other, *QUICK, "--no-bands", "--json", tmp_path / "f.json")
    assert out == ""  # not one log's fit before the refusal


def test_a_refused_same_jump_writes_nothing(tmp_path, capsys):
    other = thinned(tmp_path)
    run(capsys, "fit", BASE, other, *QUICK, "--no-bands", "--json", tmp_path / "f.json")
    assert not (tmp_path / "f.json").exists()


def test_the_same_jump_a_day_later_is_another_jump(tmp_path):
    later = a_day_later(tmp_path, base_parts()[1])
    tracks = [read_track(BASE), read_track(later)]
    assert check_distinct_jumps([BASE, later], tracks, [find_jumps(t)[0] for t in tracks]) is None


def test_logs_without_a_jump_are_not_compared(tmp_path):
    tracks = [read_track(BASE), read_track(BASE)]
    assert check_distinct_jumps([BASE, BASE], tracks, [None, find_jumps(tracks[1])[0]]) is None


def test_a_scenario_of_a_log_without_ground_is_refused_before_the_fit(tmp_path, capsys):
    # the fit was printed in full, and the refusal came seconds later
    log = written(tmp_path, "cut.CSV", base_parts()[0] + cut())
    argv = ("fit", log, *QUICK, "--json", tmp_path / "f.json", "--scenario-out", tmp_path / "s.toml")
    status, out, err = run(capsys, *argv)
    assert status == 2
    assert one_line(err) == (
        "paratrooper: error: --scenario-out: the log shows neither a landing nor a take-off at rest: the ground "
        "elevation is unknown"
    )
    assert "free fall from exit" not in out


def test_a_refused_scenario_writes_nothing(tmp_path, capsys):
    log = written(tmp_path, "cut.CSV", base_parts()[0] + cut())
    run(capsys, "fit", log, *QUICK, "--json", tmp_path / "f.json", "--scenario-out", tmp_path / "s.toml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cut.CSV"]


def test_a_scenario_of_logs_none_with_ground_is_refused_before_any_fit(tmp_path, capsys):
    logs = (written(tmp_path, "a.CSV", base_parts()[0] + cut()), a_day_later(tmp_path, cut()))
    status, out, err = run(capsys, "fit", *logs, *QUICK, "--no-bands", "--scenario-out", tmp_path / "s.toml")
    assert status == 2
    assert one_line(err) == (
        "paratrooper: error: --scenario-out: the logs show neither a landing nor a take-off at rest: the ground "
        "elevation is unknown"
    )
    assert out == ""


def test_a_band_height_of_too_few_fixes_is_refused_before_the_fit(tmp_path, capsys):
    # 10-m bands of a 5-Hz log: about one fix a band, a banded fit that ran for minutes past --max-time
    status, out, err = run(capsys, "fit", BASE, *QUICK, "--band-height", "10", "--max-time", "20")
    assert status == 2
    line = one_line(err)
    assert re.fullmatch(
        r"paratrooper: error: --band-height: must be at least \d+ m for this free fall \(\d+ fixes over \d+ m\): "
        r"a band's wind needs 20 fixes, got 10 m",
        line,
    ), line
    assert "free fall from exit" not in out


def test_a_band_taller_than_the_free_fall_is_refused(tmp_path, capsys):
    # the banded wind was left out without a word ("banded_wind": null)
    status, out, err = run(capsys, "fit", BASE, *QUICK, "--band-height", "3000")
    assert status == 2
    assert re.fullmatch(
        r"paratrooper: error: --band-height: must be under the \d+ m the fitted free fall spans "
        r"\(one band is no banded wind\), got 3000 m",
        one_line(err),
    ), err


def test_a_band_height_one_of_several_logs_cannot_take_names_that_log(tmp_path, capsys):
    later = a_day_later(tmp_path, base_parts()[1])
    status, out, err = run(capsys, "fit", BASE, later, *QUICK, "--band-height", "10")
    assert status == 2
    assert one_line(err).startswith(f"paratrooper: error: --band-height: LOG 1 ({str(BASE)!r}): must be at least ")
    assert out == ""


def test_a_copy_of_a_log_in_seconds_without_its_utc_is_refused_by_its_fixes(tmp_path, capsys):
    # re-saved as time,lat,lon,hMSL in seconds from its first row (no UTC to compare) and thinned: its times
    # begin elsewhere, its positions are the log's own, and fit counted one jump twice
    _, rows = base_parts()
    cells = list(csv.reader(rows))
    lines = ["time,lat,lon,hMSL\n", *[f"{0.2 * k:.1f},{c[1]},{c[2]},{c[3]}\n" for k, c in enumerate(cells)][::2]]
    other = written(tmp_path, "seconds.csv", lines)
    status, out, err = run(capsys, "fit", BASE, other, *QUICK, "--no-bands")
    assert status == 2
    assert re.fullmatch(
        re.escape(f"paratrooper: error: LOG 2: {str(other)!r} shares ")
        + r"\d+ of its \d+ fixes"
        + re.escape(f" with LOG 1 ({str(BASE)!r}), the same jump: give each log once"),
        one_line(err),
    ), err
