"""What ``paratrooper fit`` refuses from its logs' jumps before any solve: one jump twice, bands, a scenario without ground.

The logs are made from the shipped Loen BASE jump (tests/data/README.md):
thinned, exported as GPX, cut, or moved to another day.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.log_options import check_distinct_fixes, check_distinct_jumps
from paratrooper.errors import ParameterError
from paratrooper.logs.phases import find_jumps
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import Noise
from tests.test_tracks_cli import BASE, WARMUP, one_line, run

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
    """`rows` 0.37 m higher and 2 m north and east, their velocities read with a receiver's noise: another device's fixes.

    The same jump, none of its fixes the log's own. Its positions are other than the log's, by a second
    receiver's bias (within the hAcc either states): a copy's, the same positions and velocities under
    another altitude, is refused as the same fixes
    (:func:`test_a_copy_under_another_clock_and_altitude_is_refused`), and a copy's positions to 1e-5
    degrees too (tests/test_fit_copies_b.py); so are its velocities: a copy's, the same to their
    rounding under another clock, is refused as the same velocities (tests/test_fit_copies_b.py).
    """
    noise = np.random.default_rng(0)
    metre = 1.0 / 111_320.0  # of latitude [degrees]
    out = []
    for cells in csv.reader(rows):
        lat = float(cells[1])
        cells[1] = f"{lat + 2.0 * metre:.7f}"
        cells[2] = f"{float(cells[2]) + 2.0 * metre / np.cos(np.radians(lat)):.7f}"
        cells[3] = f"{float(cells[3]) + 0.37:.3f}"
        for k in (4, 5, 6):  # velN, velE, velD
            cells[k] = f"{float(cells[k]) + noise.normal(0.0, Noise().velocity):.2f}"
        out.append(",".join(cells) + "\n")
    return out


def moved(rows: list[str], day: str, hour: str, metres: float) -> list[str]:
    """`rows` on another `day` and `hour` (still written as UTC) with their hMSL `metres` higher: the log's own fixes.

    What a copy of the jump keeps: its positions and velocities, fix for fix, under another clock (local time
    written as UTC) and another altitude (heights above the landing ground).
    """
    out = []
    for cells in csv.reader(rows):
        assert cells[0].startswith("2017-06-05T08:")
        cells[0] = cells[0].replace("2017-06-05T08:", f"{day}T{hour}:")
        cells[3] = f"{float(cells[3]) + metres:.3f}"
        out.append(",".join(cells) + "\n")
    return out


def deployed_after_the_exit(monkeypatch, name: str) -> None:
    """The log `name`'s jump found with its deploy 0.2 s after its exit, as a recording gap after a hop's exit gave it.

    Made by hand, whatever the phases find in it: the fit must refuse the window such a deploy leaves,
    however the phases come to it.
    """
    import dataclasses

    from paratrooper.logs import phases as module

    real = module.find_jumps

    def found(track):
        jumps = real(track)
        if Path(track.source).name != name:
            return jumps
        first = jumps[0]
        early = dataclasses.replace(first, deploy=dataclasses.replace(first.deploy, t=first.exit.t + 0.2))
        return (early, *jumps[1:])

    monkeypatch.setattr(module, "find_jumps", found)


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
    return gpx_file(folder / "loen.gpx", points)


def gpx_file(path: Path, points: list[str]) -> Path:
    """`path`, written as a GPX track of one segment of `points` (``<trkpt>`` elements)."""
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
        r"each band's wind needs 20 fixes, got 10 m",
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


#: The refusal of a free fall whose deploy is 0.2 s after its exit (:func:`deployed_after_the_exit`).
TOO_SHORT = (
    "the free fall is too short to fit: 0.0 s of free fall to fit (0.2 s from the exit to the deploy, less the 1 s "
    "before it), at least 10 s are needed"
)


def test_a_deploy_0_2_s_after_the_exit_fits_nothing(tmp_path, capsys, monkeypatch):
    # measured before: exit 2, "paratrooper: error: t_end: must be a finite number > 822.4 [s], got 821.6"
    deployed_after_the_exit(monkeypatch, BASE.name)
    status, out, err = run(capsys, "fit", BASE, *QUICK, "--no-bands")
    assert status == 1


def test_a_deploy_0_2_s_after_the_exit_is_refused_as_a_free_fall_too_short(tmp_path, capsys, monkeypatch):
    deployed_after_the_exit(monkeypatch, BASE.name)
    status, out, err = run(capsys, "fit", BASE, *QUICK, "--no-bands")
    assert one_line(err) == f"paratrooper: nothing fitted: {TOO_SHORT}"


def test_a_deploy_0_2_s_after_the_exit_among_several_logs_is_left_aside(tmp_path, capsys, monkeypatch):
    # measured before: the whole run ended on "t_end: must be a finite number > ...", the other logs' fits lost
    deployed_after_the_exit(monkeypatch, BASE.name)
    status, out, err = run(capsys, "fit", BASE, WARMUP, *QUICK, "--no-bands")
    assert f"  not fitted: {TOO_SHORT}" in out.splitlines()


def test_several_logs_of_which_none_can_be_fitted_give_no_jumpers_drag(tmp_path, capsys, monkeypatch):
    deployed_after_the_exit(monkeypatch, BASE.name)
    status, out, err = run(capsys, "fit", BASE, WARMUP, *QUICK, "--no-bands")
    assert status == 1


@pytest.mark.slow
def test_the_other_logs_are_fitted_beside_a_deploy_0_2_s_after_the_exit(tmp_path, capsys, monkeypatch):
    later = a_day_later(tmp_path, base_parts()[1])
    deployed_after_the_exit(monkeypatch, BASE.name)
    status, out, err = run(capsys, "fit", BASE, later, *QUICK, "--no-bands")
    assert [line for line in out.splitlines() if line.startswith("fitted free fall ")] != []


@pytest.mark.parametrize(
    ("day", "hour", "metres"),
    [("2017-06-05", "10", -44.661), ("2017-06-06", "08", 0.01)],
    ids=["two_hours_later_above_the_ground", "a_day_later_1_cm_higher"],
)
def test_a_copy_under_another_clock_and_altitude_is_refused(tmp_path, day, hour, metres):
    # measured before: J3 with every time 2 h later and its hMSL 44.661 m lower (above its landing ground) passed
    # as a second jump, the jumper's drag from 2 fits with a spread of 0.3 %; a day later and 1 cm higher too
    header, rows = base_parts()
    copy = written(tmp_path, "copy.CSV", header + moved(rows, day, hour, metres))
    tracks = [read_track(BASE), read_track(copy)]
    with pytest.raises(
        ParameterError,
        match=re.escape(f"LOG 2: {str(copy)!r} holds the same fixes as LOG 1 ({str(BASE)!r}), the same jump"),
    ):
        check_distinct_fixes([BASE, copy], tracks)


def test_fit_refuses_a_copy_under_another_clock_and_altitude_before_any_fit(tmp_path, capsys):
    header, rows = base_parts()
    copy = written(tmp_path, "copy.CSV", header + moved(rows, "2017-06-05", "10", -44.661))
    status, out, err = run(capsys, "fit", BASE, copy, *QUICK, "--no-bands")
    assert one_line(err) == (
        f"paratrooper: error: LOG 2: {str(copy)!r} holds the same fixes as LOG 1 ({str(BASE)!r}), the same jump: "
        "give each log once"
    )


def test_a_holdout_too_long_for_one_of_several_logs_is_refused_before_any_fit(tmp_path, capsys, monkeypatch):
    # measured before: the other logs were fitted, then "not fitted: --holdout: must leave ..." and exit 1
    from paratrooper.cli import main
    from paratrooper.logs import fit as fitting

    def unfitted(*args, **kwargs):
        raise AssertionError("fitted before the holdout was checked")

    monkeypatch.setattr(fitting, "fit_freefall", unfitted)
    data = Path(__file__).parent / "data"
    long, short = data / "skyderby-fs2-excerpt.CSV", data / "skyderby-loen-jump.CSV"  # 123-s and 32-s free falls
    status = main(["fit", str(long), str(short), "--holdout", "25", "--quiet"])
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith(f"paratrooper: error: --holdout: LOG 2 ({str(short)!r}): must leave at least 10 s")
    assert err.count("\n") == 1
