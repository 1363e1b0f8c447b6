"""``paratrooper fit`` refuses a copy of a log re-exported with rounding under another clock, and no other jump.

The copies are made from the shipped FlySight 2 wingsuit excerpt
(tests/data/README.md): its velocities rounded to 0.1 m/s, or jittered by
0.05 m/s and its positions by 2e-6 degrees, its positions rounded to 1e-6
degrees and its heights taken above the ground, thinned or cut, with its
clock moved by hours or a day. Such a copy keeps no fix to the digit, and
passed as a second jump: a jump-to-jump spread of 0.0 % from one jump.
"""

from __future__ import annotations

import re
from datetime import datetime, timedelta
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.log_options import MOVING_SPEED, check_distinct_fixes
from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import kind_log, skydive
from tests.test_fit_refusals import gpx_file
from tests.test_tracks_cli import BASE, DATA, one_line, run

EXCERPT = DATA / "skyderby-fs2-excerpt.CSV"
#: The options of a quick fit: no fit runs in these tests, which all refuse before it.
QUICK = ("--no-bands", "--no-varying", "--workers", "1")


def excerpt_parts() -> tuple[list[str], list[list[str]]]:
    """The excerpt's header lines and the cells of its ``$GNSS`` lines."""
    lines = EXCERPT.read_text(encoding="utf-8").splitlines()
    header = [line for line in lines if not line.startswith("$GNSS,")]
    return header, [line.split(",") for line in lines if line.startswith("$GNSS,")]


def copy(
    folder: Path,
    hours: float = 2.0,
    velocity_digits: int | None = 1,
    velocity_jitter: float = 0.0,
    position_jitter: float = 0.0,
    position_digits: int | None = None,
    lowered: float = 0.0,
    rows: slice = slice(None),
    mirrored: bool = False,
) -> Path:
    """The excerpt re-exported: its clock `hours` later, its velocities and positions rounded or jittered.

    Velocities to `velocity_digits` decimals [m/s] after a uniform jitter of ± `velocity_jitter` [m/s],
    latitudes and longitudes to `position_digits` decimals [deg] after ± `position_jitter` [deg], every
    hMSL `lowered` metres lower (heights above the ground), only the `rows` of its fixes kept; `mirrored`,
    the track mirrored east to west (longitudes about 10 degrees east, velE negated).
    """
    noise = np.random.default_rng(1)
    header, fixes = excerpt_parts()
    out = list(header)
    for cells in fixes[rows]:
        cells = list(cells)
        when = datetime.fromisoformat(cells[1].replace("Z", "+00:00")) + timedelta(hours=hours)
        cells[1] = when.strftime("%Y-%m-%dT%H:%M:%S.") + f"{when.microsecond // 1000:03d}Z"
        for k in (2, 3):  # lat, lon
            value = float(cells[k]) + noise.uniform(-position_jitter, position_jitter)
            cells[k] = f"{value:.{7 if position_digits is None else position_digits}f}"
        cells[4] = f"{float(cells[4]) - lowered:.3f}"
        if mirrored:
            cells[3] = f"{20.0 - float(cells[3]):.7f}"
            cells[6] = f"{-float(cells[6]):.3f}"
        for k in (5, 6, 7):  # velN, velE, velD
            value = float(cells[k]) + noise.uniform(-velocity_jitter, velocity_jitter)
            cells[k] = f"{value:.{2 if velocity_digits is None else velocity_digits}f}"
        out.append(",".join(cells))
    path = folder / "copy.CSV"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


#: The copies, by what was done to them, with how far their clock was moved [s].
COPIES = {
    "velocities_to_0.1_two_hours_later": ({}, 7200.0),
    "jittered_by_0.05_m_s_and_2e-6_deg_two_hours_later": (
        {"velocity_digits": None, "velocity_jitter": 0.05, "position_jitter": 2e-6},
        7200.0,
    ),
    "rounded_and_above_the_ground_two_hours_later": ({"position_digits": 6, "lowered": 272.0}, 7200.0),
    "positions_to_1e-5_deg_a_day_later": ({"position_digits": 5, "hours": 24.0}, 86400.0),
    "every_other_fix_an_hour_earlier": ({"hours": -1.0, "rows": slice(None, None, 2)}, -3600.0),
    "the_first_two_minutes_of_the_flight_two_hours_later": ({"rows": slice(0, 600)}, 7200.0),
    # every speed kept, the velocity components not: a copy mirrored east to west
    "mirrored_two_days_later": ({"velocity_digits": None, "mirrored": True, "hours": 48.0}, 172800.0),
}


def refusal(other: Path, seconds: float) -> str:
    """The refusal of `other`, a copy of the excerpt whose clock is `seconds` later, as a regular expression."""
    side = "ahead" if seconds > 0 else "behind"
    return (
        re.escape(
            f"LOG 2: {str(other)!r} has the speeds (horizontal and vertical) of LOG 1 ({str(EXCERPT)!r}) to a median "
        )
        + r"0\.\d\d m/s over \d+ fixes in motion"
        + re.escape(f", its clock {abs(seconds):.1f} s {side}, the same jump: give each log once")
    )


@pytest.mark.parametrize("name", COPIES)
def test_a_copy_re_exported_with_rounding_under_another_clock_is_refused(tmp_path, name):
    # measured before: each passed as a second jump, a jump-to-jump spread of 0.0 to 0.4 %
    changes, seconds = COPIES[name]
    other = copy(tmp_path, **changes)
    tracks = [read_track(EXCERPT), read_track(other)]
    with pytest.raises(ParameterError, match=refusal(other, seconds)):
        check_distinct_fixes([EXCERPT, other], tracks)


def rounding_of_the_flight() -> tuple[str, int]:
    """The median difference [m/s] that rounding the excerpt's velocities to 0.1 m/s makes, and over how many fixes.

    Of the horizontal and vertical speeds, the check's measure, computed from the file's own columns, at the
    rounded copy's fixes faster than :data:`MOVING_SPEED`.
    """
    _, fixes = excerpt_parts()
    velocities = np.array([[float(c) for c in cells[5:8]] for cells in fixes])
    rounded = np.array([[float(f"{v:.1f}") for v in row] for row in velocities])
    moving = np.linalg.norm(rounded, axis=1) >= MOVING_SPEED

    def speeds(v):
        return np.column_stack([np.hypot(v[:, 0], v[:, 1]), v[:, 2]])

    median = float(np.median(np.linalg.norm(speeds(rounded[moving]) - speeds(velocities[moving]), axis=1)))
    return f"{median:.2f}", int(moving.sum())


def test_the_refusal_says_how_closely_the_copy_follows_the_log(tmp_path):
    other = copy(tmp_path)
    median, count = rounding_of_the_flight()
    with pytest.raises(ParameterError, match=re.escape(f"to a median {median} m/s over {count} fixes in motion")):
        check_distinct_fixes([EXCERPT, other], [read_track(EXCERPT), read_track(other)])


def test_fit_refuses_a_rounded_copy_under_another_clock(tmp_path, capsys):
    other = copy(tmp_path)
    status, out, err = run(capsys, "fit", EXCERPT, other, *QUICK)
    assert status == 2


def test_fit_names_both_logs_in_one_line(tmp_path, capsys):
    other = copy(tmp_path)
    status, out, err = run(capsys, "fit", EXCERPT, other, *QUICK)
    assert re.fullmatch("paratrooper: error: " + refusal(other, 7200.0), one_line(err)), err


def test_fit_refuses_a_rounded_copy_before_any_fit(tmp_path, capsys):
    other = copy(tmp_path)
    status, out, err = run(capsys, "fit", EXCERPT, other, *QUICK, "--json", tmp_path / "f.json")
    assert out == ""


@pytest.fixture(scope="module")
def one_day(tmp_path_factory) -> tuple[Path, Path]:
    """Two belly skydives from 4 km of one jumper on one day: another climb rate, jump run speed and wind."""
    folder = tmp_path_factory.mktemp("one_day")
    first = kind_log(skydive(climb=8.0, speed=40.0), wind=(3.0, -5.0), seed=1)
    second = kind_log(skydive(climb=7.5, speed=38.0), wind=(2.0, -6.0), seed=2)
    paths = (folder / "first.CSV", folder / "second.CSV")
    for path, log in zip(paths, (first, second), strict=True):
        path.write_text(log.text, encoding="utf-8")
    return paths


def test_two_skydives_of_one_day_are_two_jumps(one_day):
    assert check_distinct_fixes(list(one_day), [read_track(p) for p in one_day]) is None


def test_a_base_jump_and_a_wingsuit_skydive_are_two_jumps():
    logs = [BASE, EXCERPT]
    assert check_distinct_fixes(logs, [read_track(p) for p in logs]) is None


def gpx_copy(folder: Path, hours: float = 2.0, digits: int = 5) -> Path:
    """The excerpt as a GPX track: its clock `hours` later, its positions to `digits` decimals, no velocities."""
    _, fixes = excerpt_parts()
    points = []
    for cells in fixes:
        when = datetime.fromisoformat(cells[1].replace("Z", "+00:00")) + timedelta(hours=hours)
        stamp = when.strftime("%Y-%m-%dT%H:%M:%S.") + f"{when.microsecond // 1000:03d}Z"
        lat, lon = (f"{float(c):.{digits}f}" for c in cells[2:4])
        points.append(f'<trkpt lat="{lat}" lon="{lon}"><ele>{cells[4]}</ele><time>{stamp}</time></trkpt>\n')
    return gpx_file(folder / "copy.gpx", points)


def test_a_gpx_copy_with_rounded_positions_under_another_clock_is_refused(tmp_path):
    # measured before: no velocities to follow and no position to the 1e-6 digit: a second jump, spread 0.1 %
    other = gpx_copy(tmp_path)
    with pytest.raises(ParameterError, match=r"^LOG 2: .* shares \d+ of its \d+ positions to 1e-5 degrees with LOG 1"):
        check_distinct_fixes([EXCERPT, other], [read_track(EXCERPT), read_track(other)])


def test_track_refuses_a_copy_of_a_log_as_fit_does(tmp_path, capsys):
    # measured before: track listed the copy as a second jump in its summary, JSON and map
    other = gpx_copy(tmp_path)
    status, out, err = run(capsys, "track", EXCERPT, other, "--json", tmp_path / "t.json")
    assert status == 2
    assert "positions to 1e-5 degrees with LOG 1" in one_line(err)
    assert not (tmp_path / "t.json").exists()


def test_track_lists_two_different_jumps(tmp_path, capsys):
    status, out, err = run(capsys, "track", EXCERPT, BASE)
    assert status == 0
    assert "the same jump" not in err
