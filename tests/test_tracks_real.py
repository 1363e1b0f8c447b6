"""Phases of real logs (the excerpts in tests/data, see its README) against values read by hand from their rows."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.phases import NoJumpError, find_phases
from paratrooper.logs.tracks import read_track

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def wingsuit():
    """FlySight 2: a wingsuit jump from an aircraft; t = 0 at 13:51:26.4 UTC, its first row."""
    return read_track(DATA / "skyderby-fs2-excerpt.CSV")


@pytest.fixture(scope="module")
def base():
    """FlySight 1 without heading/cAcc: a wingsuit BASE jump; t = 0 at 08:02:19.6, the first row is a poor fix."""
    return read_track(DATA / "skyderby-loen-jump.CSV")


def test_wingsuit_exit(wingsuit):
    # rows 96-97 (13:51:44.0-44.2): the vertical speed leaves the aircraft's 0.8-1.6 m/s and then
    # rises at every fix, reaching 23 m/s at 13:51:47.0; the exit is 13:51:44.0, t = 17.6 s
    p = find_phases(wingsuit)
    assert p.exit.t == pytest.approx(17.6, abs=0.5)
    assert p.exit.altitude == pytest.approx(3456.9, abs=2.0)


def test_wingsuit_opening(wingsuit):
    # the speed holds 35-37 m/s to row 713 (13:53:47.4, 34.6 m/s), then falls at every fix
    # to 16.6 m/s at row 723 (13:53:49.4) and stays near 17 m/s: deploy t = 141.0 s, canopy t = 143.0 s
    p = find_phases(wingsuit)
    assert p.deploy.t == pytest.approx(141.0, abs=0.5)
    assert p.opening.t_end == pytest.approx(143.0, abs=0.5)


def test_wingsuit_landing(wingsuit):
    # the vertical speed drops from 2.0 m/s (row 1538, 13:56:32.4) to 0.2 m/s (row 1540, 13:56:32.8),
    # the horizontal speed under 1 m/s from row 1541: touchdown 13:56:32.6-32.8, t = 306.3 s; the
    # altitudes of the next 10 s (rows 1541-1591) have a median of 271.8 m, still settling by 12 m
    p = find_phases(wingsuit)
    assert p.landing is not None
    assert p.landing.t == pytest.approx(306.3, abs=0.5)
    assert p.ground_elevation == pytest.approx(271.8, abs=3.0)
    assert p.ground_source == "landing"


def test_base_jump(base):
    # exit: the vertical speed is 0.5-1.2 m/s while the jumper runs (rows 297-301, 08:03:18.4-19.2),
    # then grows by 1.8 m/s every fix from row 302: exit 08:03:19.2, t = 59.6 s
    # deploy: the speed holds 53.3 m/s to row 459 (08:03:50.8) and falls faster at every fix from row
    # 462 (08:03:51.4): t = 91.8 s
    # landing: the vertical speed falls from 1.3 to 0.6 m/s at row 703 (08:04:39.6), t = 140.0 s,
    # the altitude settling at 6.9 m (median of rows 708-758)
    p = find_phases(base)
    assert p.exit.t == pytest.approx(59.6, abs=0.5)
    assert p.deploy.t == pytest.approx(91.8, abs=0.5)
    assert p.landing.t == pytest.approx(140.0, abs=0.5)
    assert p.ground_elevation == pytest.approx(6.9, abs=1.0)


def test_base_jump_log_drops_its_poor_first_fix(base):
    assert base.rows == 865
    assert base.size == 864
    assert base.utc_at(0.0) == "2017-06-05T08:02:19.600Z"


def test_logger_switched_on_at_the_ground_holds_no_jump():
    # the largest vertical speed of the excerpt is 1.98 m/s, in its first (poor) fix
    track = read_track(DATA / "skyderby-warmup-excerpt.CSV")
    with pytest.raises(NoJumpError, match="no jump found"):
        find_phases(track)


def test_shipped_excerpts_are_small():
    # the real data; the synthetic logs' simulated jump (a fixture the package made, not an excerpt) on its own
    generated = DATA / "synthetic-jump.npz"
    total = sum(p.stat().st_size for p in DATA.iterdir() if p != generated)
    assert total < 300_000
    assert generated.stat().st_size < 64_000


def polar_copy(source: Path, target: Path, distance: float) -> Path:
    """`source`'s log moved onto the North Pole: its exit `distance` [m] from it, every velocity in its own fix's axes.

    The path is laid on the pole's azimuthal equidistant plane as it was flown over its own flat ground (east and
    north of its fixes' mean position, the pole `distance` west of that), so that the copy is as consistent as the
    original, where a degree of longitude is metres at one fix and kilometres at another.
    """
    radius = 6_371_008.8
    lines = source.read_text().splitlines()
    names = lines[0].split(",")
    at = {n: names.index(n) for n in ("lat", "lon", "velN", "velE")}
    rows = [line.split(",") for line in lines[2:]]
    lat0 = sum(float(c[at["lat"]]) for c in rows) / len(rows)
    lon0 = sum(float(c[at["lon"]]) for c in rows) / len(rows)
    out = lines[:2]
    for cells in rows:
        north = math.radians(float(cells[at["lat"]]) - lat0) * radius
        east = math.radians(float(cells[at["lon"]]) - lon0) * radius * math.cos(math.radians(lat0))
        # the plane's axes: the flown north along +y, east along +x, the pole `distance` west of the mean position
        x, y = east + distance, north
        lon = math.atan2(x, -y)  # the meridian 0 along -y
        lat = 90.0 - math.degrees(math.hypot(x, y) / radius)
        v_north, v_east = float(cells[at["velN"]]), float(cells[at["velE"]])
        # the fix's own north points to the pole, its east 90° to the left of that seen from above
        cells[at["lat"]], cells[at["lon"]] = f"{lat:.9f}", f"{math.degrees(lon):.7f}"
        cells[at["velN"]] = f"{v_north * math.cos(lon) - v_east * math.sin(lon):.3f}"
        cells[at["velE"]] = f"{v_east * math.cos(lon) + v_north * math.sin(lon):.3f}"
        out.append(",".join(cells))
    target.write_text("\n".join(out) + "\n")
    return target


@pytest.mark.parametrize("distance", [400.0, 700.0])
def test_a_log_near_the_pole_reads_as_the_same_log_does_elsewhere(tmp_path, distance):
    # measured before: "the positions step 66 times off the logged horizontal velocity" at 400 m (42 at 700 m), as
    # J3 so moved was "up to 29694 m" of a 12-m move
    from paratrooper.logs.phases import find_jumps

    source = DATA / "skyderby-loen-jump.CSV"
    polar = read_track(polar_copy(source, tmp_path / "polar.CSV", distance))
    original = read_track(source)
    assert [n.kind for n in polar.notes if n.kind in ("mismatch", "step")] == [
        n.kind for n in original.notes if n.kind in ("mismatch", "step")
    ]
    assert find_jumps(polar)[0].exit.t == pytest.approx(find_jumps(original)[0].exit.t, abs=0.2)


def test_a_canopy_circling_near_the_pole_moves_as_its_logged_velocity_says():
    # measured before: "the positions move 36 % off velN/velE" (48 % 100 m nearer; J3 moved 300 m from the pole was
    # refused, 65 % off): the metres of a degree of longitude were taken as one factor for the whole path
    from paratrooper.logs.tracks import _velocity_mismatch

    radius, speed, ring, centre = 6_371_008.8, 10.0, 300.0, 500.0
    t = np.arange(0.0, 600.0, 0.2)
    turn = speed / ring
    # circles on the pole's plane about a point 500 m from it, the pole at the origin
    x, y = centre + ring * np.cos(turn * t), ring * np.sin(turn * t)
    vx, vy = -speed * np.sin(turn * t), speed * np.cos(turn * t)
    lon = np.arctan2(x, -y)
    lat = 90.0 - np.degrees(np.hypot(x, y) / radius)
    # in each fix's own north, toward the pole, (-sin lon, cos lon), and east, the way the longitude grows
    vel_north, vel_east = -vx * np.sin(lon) + vy * np.cos(lon), vx * np.cos(lon) + vy * np.sin(lon)
    assert _velocity_mismatch(t, lat, np.degrees(lon), vel_north, vel_east) is None


def test_a_header_with_a_trailing_comma_reads_as_without_it(tmp_path):
    # measured before: "only 0 of ... data rows can be read ... line 3 has 14 cells, the header names 15", and a
    # header repeated with the comma "declares the columns differently"
    lines = (DATA / "skyderby-loen-jump.CSV").read_text(encoding="utf-8").splitlines(keepends=True)
    trailing = [lines[0].rstrip("\r\n") + ",\n", *lines[1:]]
    (tmp_path / "a.CSV").write_text("".join(trailing), encoding="utf-8")
    (tmp_path / "b.CSV").write_text("".join([*lines[:400], lines[0].rstrip("\r\n") + ",\n", *lines[400:]]))
    whole = read_track(DATA / "skyderby-loen-jump.CSV")
    for name in ("a.CSV", "b.CSV"):
        track = read_track(tmp_path / name)
        np.testing.assert_array_equal(track.t, whole.t, err_msg=name)
        np.testing.assert_array_equal(track.altitude, whole.altitude, err_msg=name)


def test_trailing_commas_anywhere_in_two_joined_logs_read_as_without_them(tmp_path):
    # measured before: the second log's rows ending in a comma were dropped as of another width ("no jump"), its
    # units row with one "declared the units differently", and a header of two commas over rows of one was refused
    lines = (DATA / "skyderby-loen-jump.CSV").read_text(encoding="utf-8").splitlines()
    header, units, rows = lines[0], lines[1], lines[2:]
    second = [header + ",", units + ",", *(row + "," for row in rows[430:])]
    (tmp_path / "joined.CSV").write_text("\n".join([header, units, *rows[:430], *second]) + "\n", encoding="utf-8")
    (tmp_path / "two.CSV").write_text("\n".join([header + ",,", units, *(r + "," for r in rows)]) + "\n")
    whole = read_track(DATA / "skyderby-loen-jump.CSV")
    for name in ("joined.CSV", "two.CSV"):
        track = read_track(tmp_path / name)
        np.testing.assert_array_equal(track.t, whole.t, err_msg=name)
        np.testing.assert_array_equal(track.altitude, whole.altitude, err_msg=name)
