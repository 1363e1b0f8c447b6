"""One bad row of a log: dated ahead of its neighbours, or falling faster than any body falls; the names and
refusals that speak of a log's columns; a log left off the map for having no positions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.tracks import fastest_fall, format_flysight, read_track
from tests.test_log_edges import BASE, base_parts, written
from tests.test_log_units import mismatches, skyderby
from tests.test_tracks import fixes
from tests.test_tracks_cli import WINGSUIT, run

#: Henrik Raimer's FAI speed-skydiving world record, 13 September 2016 [km/h]: the fastest 3-s average of the
#: vertical speed over a window that ends at the 5600-ft (1707-m) breakoff above the ground.
RECORD_KMH = 601.26
BREAKOFF = 5600 * 0.3048


def ahead(folder: Path, row: int, later: np.timedelta64) -> Path:
    """BASE with a copy of its data row `row`, stamped `later` than it, inserted before it."""
    _, rows = base_parts()
    stamp, rest = rows[row].split(",", 1)
    moved = np.datetime64(stamp.rstrip("Z")) + later
    copy = f"{np.datetime_as_string(moved, unit='ms')}Z,{rest}"
    return written(folder, [*rows[:row], copy, *rows[row:]])


# -- a lone row dated ahead of the rows on either side, which run on without it: dropped with a note ---------

# BASE's data row 400 is in the wingsuit's flight, row 850 on the ground after the landing (where a clock set
# back for good is refused: nothing says how much time passed)
LONE = [(400, np.timedelta64(7, "D")), (400, np.timedelta64(1, "h")), (850, np.timedelta64(7, "D"))]


@pytest.mark.parametrize(("row", "later"), LONE)
def test_a_lone_row_dated_ahead_is_dropped_and_the_log_read(tmp_path, row, later):
    track = read_track(ahead(tmp_path, row, later))
    np.testing.assert_array_equal(track.t, read_track(BASE).t)


@pytest.mark.parametrize(("row", "later"), LONE)
def test_a_lone_row_dated_ahead_is_noted_as_out_of_order(tmp_path, row, later):
    track = read_track(ahead(tmp_path, row, later))
    assert [n.message for n in track.notes if n.kind == "out_of_order"] == [
        f"1 row goes ahead in time of the rows on either side: dropped (first: line {row + 3})"
    ]


# -- the notes on a Skyderby log name its column, v_speed, as its refusals do --------------------------------
# (skyderby(folder, 3.6): BASE as a Skyderby export, its speeds in km/h)


def with_v_speed(path: Path, change) -> Path:
    """The Skyderby export at `path` with each data row's v_speed [km/h] `change(row, v_speed)`, written again."""
    head, *rows = path.read_text(encoding="utf-8").splitlines()
    cells = [row.rsplit(",", 1) for row in rows]
    path.write_text(
        "\n".join([head, *(f"{c[0]},{change(i, float(c[1])):.3f}" for i, c in enumerate(cells))]) + "\n",
        encoding="utf-8",
    )
    return path


def test_a_skyderby_mismatch_note_names_v_speed(tmp_path):
    # v_speed 1.5 times the altitude's rate: the altitude changes 1/1.5 times as fast, a mismatch (over 25 % off
    # 1) that is noted (under 50 %)
    (message,) = mismatches(read_track(skyderby(tmp_path, 1.5 * 3.6)))
    assert "times as fast as v_speed says" in message


def test_a_skyderby_v_speed_of_the_opposite_sign_is_refused_naming_it(tmp_path):
    with pytest.raises(ParameterError, match=r"^log: .*: v_speed looks of the opposite sign: "):
        read_track(with_v_speed(skyderby(tmp_path, 3.6), lambda _, v: -v))


# -- a FlySight 2 track without the $COL,GNSS line that declares its $GNSS lines' columns --------------------


def test_a_flysight2_track_without_its_col_gnss_line_says_so(tmp_path):
    lines = WINGSUIT.read_text(encoding="utf-8").splitlines()
    gnss = sum(line.startswith("$GNSS,") for line in lines)
    path = tmp_path / "TRACK.CSV"
    path.write_text("\n".join(line for line in lines if not line.startswith("$COL,GNSS")) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        read_track(path)
    assert str(info.value) == (
        f"log: {str(path)!r} has {gnss} $GNSS lines but no $COL,GNSS line declaring their columns"
    )


@pytest.mark.parametrize(("old", "new"), [(",hMSL,", ",height,"), (",time,", ",Xtime,")])
def test_a_flysight2_track_whose_col_gnss_line_lacks_time_or_altitude_is_refused_naming_it(tmp_path, old, new):
    # measured before: without hMSL, altitudes of NaN printed and "internal error" from fit; without time, a KeyError
    lines = WINGSUIT.read_text(encoding="utf-8").splitlines()
    number = next(n for n, line in enumerate(lines, 1) if line.startswith("$COL,GNSS"))
    lines[number - 1] = lines[number - 1].replace(old, new)
    path = tmp_path / "TRACK.CSV"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        read_track(path)
    assert str(info.value).startswith(
        f"log: {str(path)!r}: its $COL,GNSS line (line {number}) must name at least 'time' and 'hMSL' "
        "(or 'altitude' or 'alt'); it names "
    )


# -- several logs on one map: a log without positions is named, not left off without a word ------------------


def altitude_log(folder: Path) -> Path:
    """A jump logged with time and altitude only: no positions."""
    from tests.test_tracks_phases import altitude_only, climb_to, profile, standard_jump

    text, _ = profile(standard_jump(climb_to(1500.0), freefall_time=20.0, exit_altitude=1500.0, after=5.0))
    log = folder / "alt.csv"
    log.write_text(altitude_only(text), encoding="utf-8")
    return log


@pytest.mark.parametrize(
    ("options", "said"),
    [(["--geojson", "m.geojson"], "--geojson"), (["--kml", "m.kml", "--map", "m.html"], "--kml, --map")],
)
def test_a_log_without_positions_beside_others_is_named_as_left_off_the_map(tmp_path, capsys, options, said):
    log = altitude_log(tmp_path)
    outputs = [tmp_path / o if o.startswith("m.") else o for o in options]
    status, out, err = run(capsys, "track", WINGSUIT, log, *outputs)
    assert f"note: {str(log)!r} has no positions (lat, lon): it is left off {said}" in err.splitlines()


def test_the_map_of_the_logs_with_positions_is_still_written(tmp_path, capsys):
    log = altitude_log(tmp_path)
    run(capsys, "track", WINGSUIT, log, "--geojson", tmp_path / "m.geojson")
    assert (tmp_path / "m.geojson").exists()


# -- a vertical speed no body falls at: over the fastest fall at its altitude, dropped -----------------------


def test_the_fastest_fall_scales_as_one_over_the_root_of_the_density():
    from ambiance import Atmosphere

    heights = np.array([0.0, 1000.0, BREAKOFF, 3350.0, 30000.0])
    rho = Atmosphere(heights).density
    rho_breakoff = Atmosphere(BREAKOFF).density[0]
    np.testing.assert_allclose(fastest_fall(heights), RECORD_KMH / 3.6 * np.sqrt(rho_breakoff / rho), rtol=1e-9)


def test_a_stratospheric_jumps_speed_is_under_the_fastest_fall_up_there():
    # Felix Baumgartner's FAI record, 14 October 2012: 1357.6 km/h from 38969 m, at 30 km or above
    assert fastest_fall(30000.0) > 1357.6 / 3.6


def falling_fix(folder: Path, speed: float) -> Path:
    """A FlySight 1 log of fixes(50) whose fix 25 is at the breakoff altitude falling at `speed` [m/s]."""
    f = fixes(50)
    f["altitude"] = BREAKOFF + 20.0 * (5.0 - np.arange(50) * 0.2)
    f["vel_down"] = f["vel_down"].copy()
    f["vel_down"][25] = speed
    # the altitude follows the reading (a fall that fast, not a glitch of the velocity alone)
    f["altitude"][26:] -= (speed - 20.0) * 0.4
    path = folder / "log.CSV"
    path.write_text(format_flysight(**f), encoding="utf-8")
    return path


@pytest.mark.parametrize(("factor", "dropped"), [(1.0, []), (1.1, [1])])
def test_a_fix_faster_than_the_record_where_it_was_set_is_dropped(tmp_path, factor, dropped):
    # at the record's speed it is kept (with its 0.5-m/s speed accuracy); 10 % over it, dropped
    track = read_track(falling_fix(tmp_path, factor * RECORD_KMH / 3.6))
    assert [n.rows for n in track.notes if n.kind == "impossible"] == dropped


def skyderby_fast(folder: Path, row: int, kmh: float) -> Path:
    """BASE as a Skyderby export with data row `row`'s v_speed set to `kmh`."""
    return with_v_speed(skyderby(folder, 3.6), lambda i, v: kmh if i == row else v)


def test_a_skyderby_fix_falling_at_993_km_per_h_is_dropped(tmp_path):
    # the first of Skyderby's scanner log 3229's: 993.04 km/h; BASE's row 400 is at 500 m
    whole = read_track(skyderby(tmp_path, 3.6))
    assert read_track(skyderby_fast(tmp_path, 400, 993.04)).size == whole.size - 1


def test_a_skyderby_fix_falling_at_993_km_per_h_is_noted(tmp_path):
    track = read_track(skyderby_fast(tmp_path, 400, 993.04))
    (note,) = [n.message for n in track.notes if n.kind == "impossible"]
    # line 402: the header and 400 data rows before it; 993.04 km/h is 275.8 m/s
    assert note.startswith(
        "1 row dropped with a vertical speed no body falls at (first: line 402: a vertical speed of 275.8 m/s at 500 m"
    )
