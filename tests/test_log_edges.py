"""Logs at their edges: too few fixes, bad sensor and GPX rows dropped, a recording gap no jump can span,
a clock jump, fixes at 0, 0, text that is not UTF-8 and gzip."""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.errors import ParameterError
from paratrooper.logs.phases import NoJumpError, find_jumps, find_phases
from paratrooper.logs.tracks import format_flysight, read_track, write_flysight
from tests.test_tracks import fixes, sensor_lines
from tests.test_tracks_cli import one_line, run

DATA = Path(__file__).parent / "data"
#: A FlySight 1 log of a wingsuit BASE jump: a header, a units row and 865 data rows, the first a poor fix.
BASE = DATA / "skyderby-loen-jump.CSV"


def base_parts() -> tuple[list[str], list[str]]:
    """The header and units rows of BASE, and its data rows."""
    lines = BASE.read_text(encoding="utf-8").splitlines()
    return lines[:2], lines[2:]


def written(folder: Path, rows: list[str], name: str = "log.CSV") -> Path:
    """A FlySight 1 log of BASE's header and units rows and these data rows."""
    head, _ = base_parts()
    path = folder / name
    path.write_text("\n".join(head + rows) + "\n", encoding="utf-8")
    return path


# -- too few fixes: refused as a log with too few readable rows is ------------------------------------


def test_a_log_of_three_good_fixes_is_refused_as_too_few_for_a_log(tmp_path):
    _, rows = base_parts()
    with pytest.raises(ParameterError) as info:
        read_track(written(tmp_path, rows[10:13]))
    assert info.value.parameter == "log"
    assert "only 3 of 3 data rows are valid fixes, too few for a log (at least 10)" in str(info.value)


def test_rows_in_reverse_time_order_leave_one_fix_and_are_refused(tmp_path):
    _, rows = base_parts()
    with pytest.raises(ParameterError) as info:
        read_track(written(tmp_path, rows[::-1]))
    # 865 rows: the one poor fix (the first in time, last in the file), and 863 behind the first row's time
    assert "only 1 of 865 data rows are valid fixes" in str(info.value)
    assert "863 rows go back in time" in str(info.value)


def test_rows_all_at_one_time_leave_one_fix_and_are_refused(tmp_path):
    _, rows = base_parts()
    same = ["2017-06-05T08:03:00.00Z" + row[row.index(",") :] for row in rows]
    with pytest.raises(ParameterError, match="863 rows repeat the time of the row before"):
        read_track(written(tmp_path, same))


def test_a_part_of_a_log_too_short_for_a_jump_says_so():
    track = read_track(BASE)
    part = track.between(float(track.t[0]), float(track.t[4]))
    with pytest.raises(NoJumpError, match="5 valid fixes: too few for a jump"):
        find_jumps(part)


@pytest.mark.parametrize("command", ["track", "fit"])
def test_a_log_of_three_fixes_on_the_command_line_is_one_line_and_status_2(tmp_path, capsys, command):
    _, rows = base_parts()
    path = written(tmp_path, rows[10:13], "three.CSV")
    status, out, err = run(capsys, command, path, "--json", tmp_path / "out.json")
    assert status == 2
    assert f"{str(path)!r}: only 3 of 3 data rows are valid fixes" in one_line(err)
    assert out == ""
    assert not (tmp_path / "out.json").exists()


def test_fit_of_a_folder_with_a_log_too_short_refuses_before_fitting_any(tmp_path, capsys):
    folder = tmp_path / "logs"
    folder.mkdir()
    (folder / "a.CSV").write_text(BASE.read_text(encoding="utf-8"), encoding="utf-8")
    _, rows = base_parts()
    short = written(folder, rows[10:13], "b.CSV")
    status, out, err = run(capsys, "fit", folder, "--json", tmp_path / "out.json")
    assert status == 2
    assert f"{str(short)!r}: only 3 of 3" in one_line(err)
    assert "free fall from exit" not in out
    assert not (tmp_path / "out.json").exists()


@pytest.mark.slow
def test_fit_of_a_folder_of_one_log_is_the_fit_of_that_log(tmp_path, capsys):
    # a FlySight 2 jump's own folder: it was fitted as a jumper's logs and refused (status 2) after the fit
    folder = tmp_path / "24-08-03_10-47-41"
    folder.mkdir()
    (folder / "TRACK.CSV").write_text(BASE.read_text(encoding="utf-8"), encoding="utf-8")
    quick = ("--no-bands", "--no-varying", "--workers", "1")
    status, alone, err = run(capsys, "fit", folder / "TRACK.CSV", *quick)
    assert status == 0, err
    status, out, err = run(capsys, "fit", folder, *quick, "--json", tmp_path / "fit.json")
    assert status == 0, err
    assert out == alone + f"wrote {tmp_path / 'fit.json'}\n"


@pytest.mark.slow
def test_fit_of_logs_too_few_of_whose_fits_are_adequate_is_status_1_after_the_work(tmp_path, capsys):
    # the logs were read and fitted: no input was bad, the jumper's drag has too few adequate fits for it
    text = BASE.read_text(encoding="utf-8")
    from tests.test_fit_refusals import raised

    lines = text.replace("2017-06-05", "2017-06-06").splitlines(keepends=True)
    later = "".join(lines[:2] + raised(lines[2:]))
    for name, rows in (("a.CSV", text), ("b.CSV", later)):
        # a wingsuit: NOT ADEQUATE; the second a day later through other points, so that it is another jump
        (tmp_path / name).write_text(rows, encoding="utf-8")
    argv = ("fit", tmp_path / "a.CSV", tmp_path / "b.CSV", "--no-bands", "--no-varying", "--workers", "1", "--quiet")
    # --quiet: a loaded machine took over 5 s, and the heartbeat line came before the error
    status, out, err = run(capsys, *argv, "--json", tmp_path / "out.json")
    assert status == 1
    assert one_line(err).startswith(
        "paratrooper: no jumper's drag: a jumper's drag needs at least 2 adequate fits, got 0"
    )
    assert out.count("NOT ADEQUATE") == 2
    # the logs' fits are the run's work, written without a jumper (measured before: the JSON was dropped unsaid)
    written_json = json.loads((tmp_path / "out.json").read_text())
    assert written_json["jumper"] is None
    assert [row["log"] for row in written_json["logs"]] == [str(tmp_path / "a.CSV"), str(tmp_path / "b.CSV")]
    assert written_json["no_jumper"].startswith("a jumper's drag needs at least 2 adequate fits, got 0")


def test_track_of_several_logs_one_too_short_is_refused_before_any_is_reported(tmp_path, capsys):
    _, rows = base_parts()
    short = written(tmp_path, rows[10:13], "three.CSV")
    status, out, err = run(capsys, "track", BASE, short)
    assert status == 2
    assert f"{str(short)!r}: only 3 of 3" in one_line(err)
    assert out == ""


# -- FlySight 2 sensor logs: bad lines dropped and counted; one that cannot be used is a note -----------


def sensor_track(folder: Path, sensor: str | None) -> Path:
    """A FlySight 2 TRACK.CSV of 50 fixes, and beside it a SENSOR.CSV of this text (none: none)."""
    folder.mkdir(exist_ok=True)
    write_flysight(folder / "TRACK.CSV", format_flysight(**fixes(50), version=2))
    if sensor is not None:
        (folder / "SENSOR.CSV").write_text(sensor, encoding="utf-8")
    return folder / "TRACK.CSV"


def test_a_baro_line_that_is_not_numbers_is_dropped_and_counted(tmp_path):
    lines = sensor_lines(fixes(50))
    lines[-10] = "$BARO,xx,yy,20"
    track = read_track(sensor_track(tmp_path, "\n".join(lines) + "\n"))
    assert track.sensor is not None
    assert track.sensor.baro_t.size == 49
    notes = [n for n in track.notes if n.kind == "malformed"]
    assert [n.rows for n in notes] == [1]
    assert f"line {len(lines) - 9}: $BARO,xx,yy,20" in notes[0].message


def test_a_time_line_that_is_not_numbers_is_dropped_and_the_clock_tied_by_the_others(tmp_path):
    lines = sensor_lines(fixes(50))
    lines[3] = "$TIME,1,zz"
    track = read_track(sensor_track(tmp_path, "\n".join(lines) + "\n"))
    assert track.sensor is not None
    # the IMU lines are at the fixes' own times
    assert_allclose(track.sensor.imu_t, track.t, atol=1e-6)
    assert [n.rows for n in track.notes if n.kind == "malformed"] == [1]


@pytest.mark.parametrize(
    ("sensor", "why"),
    [
        ("", "has no $BARO or $IMU lines"),
        ("garbage\nmore garbage\n", "has no $BARO or $IMU lines (2 rows"),
        ("$FLYS,1\n$DATA\n$TIME,1.0,2.0,3\n$IMU,1.0,0,0,0,x,0,1,20\n", "no $BARO or $IMU line can be read"),
        (None, "is a folder, expected a file"),
    ],
)
def test_a_sensor_log_beside_the_track_that_cannot_be_used_is_a_note(tmp_path, sensor, why):
    path = sensor_track(tmp_path, sensor)
    if sensor is None:
        (tmp_path / "SENSOR.CSV").mkdir()
    track = read_track(path)
    assert track.sensor is None
    notes = [n.message for n in track.notes if n.kind == "sensor"]
    assert len(notes) == 1
    assert why in notes[0]
    assert notes[0].endswith(": the sensor log is not used")


# -- GPX: a point whose elevation or position is not a number is dropped, not the file -------------------


def gpx_of(f: dict, bad: dict[int, tuple[str, str]] | None = None) -> str:
    """A GPX 1.1 file of the fixes `f` as its loggers write it; `bad` replaces a point's text (old, new)."""
    stamps = np.datetime_as_string(f["utc"].astype("datetime64[ms]"), unit="ms")
    points = []
    for i, stamp in enumerate(stamps):
        point = (
            f'<trkpt lat="{f["latitude"][i]:.7f}" lon="{f["longitude"][i]:.7f}">'
            f"<ele>{f['altitude'][i]:.3f}</ele><time>{stamp}Z</time></trkpt>"
        )
        if bad and i in bad:
            point = point.replace(*bad[i])
        points.append(point)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1"><trk><trkseg>\n'
        + "\n".join(points)
        + "\n</trkseg></trk></gpx>\n"
    )


@pytest.mark.parametrize(
    ("old", "new", "what"),
    [("<ele>", "<ele>x", "point 6: <ele>"), ('lat="', 'lat="x', "point 6: lat")],
)
def test_a_gpx_point_with_a_cell_that_is_not_a_number_is_dropped_and_counted(tmp_path, old, new, what):
    path = tmp_path / "log.gpx"
    path.write_text(gpx_of(fixes(50), {5: (old, new)}), encoding="utf-8")
    track = read_track(path)
    assert track.size == 49
    notes = [n for n in track.notes if n.kind == "malformed"]
    assert [n.rows for n in notes] == [1]
    assert what in notes[0].message


def test_a_gpx_file_that_is_not_xml_is_still_refused(tmp_path):
    path = tmp_path / "log.gpx"
    path.write_text(gpx_of(fixes(50)).replace("</trkseg>", ""), encoding="utf-8")
    with pytest.raises(ParameterError, match="is not a readable GPX file") as info:
        read_track(path)
    assert info.value.parameter == "log"


# -- a recording gap longer than any jump: no jump spans it -----------------------------------------------


def year_gap_log(folder: Path) -> Path:
    """BASE's first 200 rows, at rest on the cliff, then its rows from data row 401 a year later: a year-long gap.

    The logger stands still before the gap and flies after it: a recording gap, not a jump of its clock.
    """
    _, rows = base_parts()
    return written(folder, rows[:200] + ["2018" + row[4:] for row in rows[400:]], "year.CSV")


def test_no_jump_spans_a_gap_of_a_year(tmp_path):
    track = read_track(year_gap_log(tmp_path))
    jumps = find_jumps(track)
    # the one jump is the part after the gap, which begins in flight: its exit is that part's first fix
    assert len(jumps) == 1
    assert jumps[0].exit.time == "2018-06-05T08:03:39.600Z"


def test_a_slope_after_a_gap_of_a_year_is_the_rate_of_its_own_fixes():
    # the running sums were taken about the log's first fix: a year later, t² of 1e15 s² swamped a window's
    # spread of 0.1 s², and a fall at 20 m/s had a slope of a few m/s (velD refused as not the altitude's rate)
    from paratrooper.logs.signals import smoothed_derivative

    since = np.arange(0.0, 40.0, 0.2)
    t = np.concatenate([since, 31_536_080.0 + since])
    altitude = np.concatenate([1000.0 - 20.0 * since, 4000.0 - 20.0 * since])
    # the times themselves hold 4e-9 s of round-off a year on: a micrometre per second of slope
    assert_allclose(smoothed_derivative(t, altitude)[200:], -20.0, rtol=0, atol=1e-6)


def test_a_free_fall_is_not_a_year_long(tmp_path):
    jumps = find_jumps(read_track(year_gap_log(tmp_path)))
    # the whole free fall of BASE lasts 32 s: the part after the gap is less
    assert jumps[0].freefall_time < 32.0


def test_track_says_no_jump_is_found_across_a_gap_of_a_year(tmp_path, capsys):
    status, out, err = run(capsys, "track", year_gap_log(tmp_path))
    assert status == 0, err
    assert "longer than any jump" in out


# -- a jump of the logger's clock: the altitude hardly changes across a gap the descent says is long ------


def shifted(folder: Path, seconds: int, row: int = 400, name: str = "clock.CSV") -> Path:
    """BASE with every data row from `row` on stamped `seconds` later: the clock jumps in the wingsuit's flight."""
    _, rows = base_parts()
    later = []
    for line in rows[row:]:
        stamp, rest = line.split(",", 1)
        moved = np.datetime64(stamp.rstrip("Z")) + np.timedelta64(seconds, "s")
        later.append(f"{np.datetime_as_string(moved, unit='ms')}Z,{rest}")
    return written(folder, rows[:row] + later, name)


@pytest.mark.parametrize("seconds", [30, 3600, 365 * 86400])
def test_a_clock_jump_in_flight_is_noted(tmp_path, seconds):
    track = read_track(shifted(tmp_path, seconds))
    (note,) = [n for n in track.notes if n.kind == "clock"]
    # BASE descends at 19 m/s there and loses 3.9 m from one fix to the next, 0.2 s apart (its data row 400 is
    # 79.8 s after its first valid fix, its second row)
    assert note.message.startswith(f"the clock jumps by {seconds:.1f} s after t = 79.8 s")


@pytest.mark.parametrize("seconds", [30, 3600, 365 * 86400])
def test_a_clock_jump_in_flight_is_not_counted_in_the_free_fall(tmp_path, seconds):
    whole = find_jumps(read_track(BASE))[0]
    (jump,) = find_jumps(read_track(shifted(tmp_path, seconds)))
    # the gap is taken as the altitude lost over the descent rate on either side: 3.9 m at 19 m/s, the 0.2 s
    # between the fixes to the altitude's noise (0.05 m over 19 m/s is 3 ms)
    assert jump.freefall_time == pytest.approx(whole.freefall_time, abs=0.01)


def test_a_moment_after_a_clock_jump_has_the_time_the_clock_jump_is_taken_out_of(tmp_path):
    track = read_track(shifted(tmp_path, 3600))
    jump = find_jumps(track)[0]
    # the deploy (at 91.8 s) is after the jump: the hour the clock jumped is taken out of its UTC as of its t, as a
    # clock set back is (its fix in the file reads 09:03:51.400Z, an hour after the fall it belongs to)
    assert jump.deploy.time == "2017-06-05T08:03:51.400Z"


def test_a_gap_cut_out_of_the_flight_is_no_clock_jump(tmp_path):
    _, rows = base_parts()
    # 10 s of the wingsuit's flight left out: it loses 190 m across the gap, what 19 m/s does in 10 s
    track = read_track(written(tmp_path, rows[:400] + rows[450:]))
    assert [n for n in track.notes if n.kind == "clock"] == []


def test_the_rows_after_a_gap_cut_out_of_the_flight_keep_their_times(tmp_path):
    _, rows = base_parts()
    track = read_track(written(tmp_path, rows[:400] + rows[450:]))
    # BASE's own gap at its start, and the cut: from its data row 400, 79.8 s after the first valid fix, 10.2 s
    assert track.gaps[-1] == pytest.approx((79.8, 90.0), abs=1e-9)


# -- fixes at latitude and longitude 0, 0: a receiver without a fix -----------------------------------------


def null_island(folder: Path) -> Path:
    """BASE with data rows 500 to 502 (in the wingsuit's flight) at latitude and longitude 0, 0."""
    _, rows = base_parts()
    for i in (500, 501, 502):
        cells = rows[i].split(",")
        cells[1], cells[2] = "0.0000000", "0.0000000"
        rows[i] = ",".join(cells)
    return written(folder, rows, "null.CSV")


def test_fixes_at_latitude_and_longitude_0_0_are_dropped(tmp_path):
    whole = read_track(BASE)
    assert read_track(null_island(tmp_path)).size == whole.size - 3


def test_fixes_at_latitude_and_longitude_0_0_are_counted_as_poor_fixes(tmp_path):
    (note,) = [n for n in read_track(null_island(tmp_path)).notes if n.kind == "poor_fix"]
    # BASE's first row is a poor fix of its own (vAcc 65.7 m, sAcc 5.02 m/s)
    assert note.message == (
        "4 of 865 rows dropped as poor fixes (1 vAcc over 50 m; 1 sAcc over 5 m/s; "
        "3 at latitude and longitude 0, 0 (no position))"
    )


def test_fixes_at_latitude_and_longitude_0_0_do_not_spoil_the_velocity_check(tmp_path):
    track = read_track(null_island(tmp_path))
    assert [n for n in track.notes if n.kind == "mismatch"] == []


# -- text that is not UTF-8, and gzip ---------------------------------------------------------------------


def test_a_line_that_is_not_utf8_is_named(tmp_path):
    head, rows = base_parts()
    path = tmp_path / "latin1.CSV"
    # a comment line written in Latin-1 (ã is the byte 0xe3 there), the file's fourth line
    text = "\n".join([*head, rows[0], "# salto em Loen, Noruega: não", *rows[1:]]) + "\n"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(ParameterError, match=r"is text that is not UTF-8: line 4 has the byte 0xe3") as info:
        read_track(path)
    assert info.value.parameter == "log"


def test_a_gzip_log_is_read_as_the_log(tmp_path):
    path = tmp_path / "log.CSV.gz"
    path.write_bytes(gzip.compress(BASE.read_bytes()))
    assert_allclose(read_track(path).altitude, read_track(BASE).altitude, rtol=0, atol=0)


def test_a_gzip_log_cut_short_is_refused_as_gzip(tmp_path):
    path = tmp_path / "log.CSV.gz"
    path.write_bytes(gzip.compress(BASE.read_bytes())[:2000])
    with pytest.raises(ParameterError, match="is gzip-compressed but cannot be decompressed"):
        read_track(path)


def test_the_utc_of_a_part_of_a_log_is_that_of_the_whole():
    track = read_track(BASE)
    part = track.between(10.0, 20.0)
    assert part.utc_at(15.0) == track.utc_at(15.0)


# --- the positions held against the logged velocity ---------------------------------------------


def _swapped(source: Path, target: Path, columns: tuple[int, int] = (1, 2)) -> Path:
    """`source` (a FlySight 1 log) with two `columns` exchanged on every data row (default lat and lon)."""
    lines = source.read_text().splitlines()
    out = lines[:2]
    a, b = columns
    for line in lines[2:]:
        cells = line.split(",")
        cells[a], cells[b] = cells[b], cells[a]
        out.append(",".join(cells))
    target.write_text("\n".join(out) + "\n")
    return target


def _columns_swapped(target: Path, pair: str) -> Path:
    """``skyderby-fs2-excerpt.CSV`` with the `pair` of names (``"lat,lon"``) exchanged in its ``$COL,GNSS`` line."""
    text = (DATA / "skyderby-fs2-excerpt.CSV").read_text()
    first, second = pair.split(",")
    header = "$COL,GNSS,time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,numSV"
    assert header in text
    target.write_text(text.replace(header, header.replace(pair, f"{second},{first}")))
    return target


def _mismatch(track) -> str:
    (note,) = [n for n in track.notes if n.kind == "mismatch"]
    return note.message


@pytest.mark.parametrize("name", ["skyderby-loen-jump.CSV", "skyderby-warmup-excerpt.CSV", "skyderby-fs2-excerpt.CSV"])
def test_a_real_logs_positions_agree_with_its_velocities(name):
    # the receiver's Doppler velocity against its positions' rates: 0.5 to 1.2 % apart (median, moving)
    # in the shared logs, far inside the 25 % that marks a mismatch
    track = read_track(DATA / name)
    assert [n.kind for n in track.notes if n.kind == "mismatch"] == []


def test_latitude_and_longitude_swapped_are_noted_as_swapped(tmp_path):
    track = read_track(_swapped(DATA / "skyderby-loen-jump.CSV", tmp_path / "swapped.CSV"))
    (note,) = [n for n in track.notes if n.kind == "mismatch"]
    # the exchanged columns move the jumper across where the velocities say along: off by most of the
    # speed; exchanged back, within the receiver's 1 %
    assert re.match(r"the positions move \d\d % off velN/velE \(median, while moving\)", note.message)
    assert re.search(r"with lat and lon exchanged they agree \(\d\.\d %\): lat and lon look swapped$", note.message)
    assert note.rows == 388  # the fixes moving faster than 5 m/s


def test_velocities_swapped_are_noted_as_the_velocities_swapped(tmp_path):
    # the positions are right: velN and velE exchanged back agree with them at the ellipsoid's metres of a
    # degree, which lat and lon exchanged do not (a degree of longitude is 47 % of one of latitude at 62 N)
    message = _mismatch(read_track(_swapped(BASE, tmp_path / "swapped.CSV", columns=(4, 5))))
    assert re.search(r"with velN and velE exchanged they agree \(\d\.\d %\): velN and velE look swapped$", message)


def test_a_flysight2_col_line_swapping_velN_and_velE_is_noted_as_the_velocities_swapped(tmp_path):
    message = _mismatch(read_track(_columns_swapped(tmp_path / "TRACK.CSV", "velN,velE")))
    assert re.search(r"with velN and velE exchanged they agree \(\d\.\d %\): velN and velE look swapped$", message)


def test_a_flysight2_col_line_swapping_lat_and_lon_is_noted_as_the_positions_swapped(tmp_path):
    message = _mismatch(read_track(_columns_swapped(tmp_path / "TRACK.CSV", "lat,lon")))
    assert re.search(r"with lat and lon exchanged they agree \(\d\.\d %\): lat and lon look swapped$", message)


def _col_line(target: Path, columns: str) -> Path:
    """``skyderby-fs2-excerpt.CSV`` with its ``$COL,GNSS`` line naming `columns` (``"velN,velD,velE"``) after hMSL."""
    text = (DATA / "skyderby-fs2-excerpt.CSV").read_text()
    header = "$COL,GNSS,time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,numSV"
    assert header in text
    target.write_text(text.replace(header, header.replace("velN,velE,velD", columns)))
    return target


def _without_column(source: Path, target: Path, name: str) -> Path:
    """The FlySight 2 log `source` without its column `name` (from its ``$COL``, ``$UNIT`` and ``$GNSS`` lines)."""
    lines = source.read_text().splitlines()
    (col,) = [line for line in lines if line.startswith("$COL,GNSS,")]
    j = col.split(",").index(name)
    out = []
    for line in lines:
        cells = line.split(",")
        if cells[0] in ("$COL", "$UNIT"):
            del cells[j]
        elif cells[0] == "$GNSS":
            del cells[j - 1]  # a record has no "GNSS" cell after its "$GNSS"
        out.append(",".join(cells))
    target.write_text("\n".join(out) + "\n")
    return target


def _scaled(source: Path, target: Path, column: int, factor: float) -> Path:
    """`source` (a FlySight 1 log) with the values of its `column` times `factor` on every data row."""
    lines = source.read_text().splitlines()
    out = lines[:2]
    for line in lines[2:]:
        cells = line.split(",")
        cells[column] = f"{float(cells[column]) * factor:.2f}"
        out.append(",".join(cells))
    target.write_text("\n".join(out) + "\n")
    return target


def test_a_col_line_swapping_velE_and_velD_is_refused_naming_velD_and_the_altitudes_rate(tmp_path):
    # measured before: read with the note "the altitude changes 0.018 times as fast as velD says", and tracked
    # with exit 0 into a canopy descending at -7.44 m/s and a belly jump called a wingsuit (24-08-10_07-42-27)
    with pytest.raises(
        ParameterError,
        match=r"^log: '.*TRACK\.CSV': velD is not the vertical speed the altitude shows: hMSL changes 0\.3\d\d times "
        r"as fast as velD says \(0\.98 to 1\.01 in real logs\)",
    ):
        read_track(_columns_swapped(tmp_path / "TRACK.CSV", "velE,velD"))


def test_a_col_line_swapping_velN_and_velD_is_refused_naming_velD(tmp_path):
    # measured before: a hop and pop of 0.1 s with a peak vertical speed of -5.7 m/s, exit 0 (24-08-10_07-42-27)
    with pytest.raises(ParameterError, match=r"^log: '.*': velD is not the vertical speed the altitude shows: "):
        read_track(_col_line(tmp_path / "TRACK.CSV", "velD,velE,velN"))


def test_velD_and_velE_exchanged_are_named_as_exchanged(tmp_path):
    with pytest.raises(
        ParameterError,
        match=r", and \d\.\d{3} times as fast as velE: velD and velE look exchanged; name them as they are, "
        r"or remove both to have the velocity taken from the positions and the altitude$",
    ):
        read_track(_columns_swapped(tmp_path / "TRACK.CSV", "velE,velD"))


def test_a_velD_that_no_column_explains_is_refused_saying_the_altitude_can_give_it(tmp_path):
    # velD 4 times too fast: no unit, sign or exchanged column the reader knows
    path = _scaled(BASE, tmp_path / "fast.CSV", 6, 4.0)
    with pytest.raises(
        ParameterError, match=r": remove the velD column to have the vertical speed taken from the altitude$"
    ):
        read_track(path)


def test_a_log_whose_velD_column_is_removed_takes_its_vertical_speed_from_the_altitude(tmp_path):
    # what the refusal says to do: the reader then differentiates the altitude
    path = _without_column(DATA / "skyderby-fs2-excerpt.CSV", tmp_path / "TRACK.CSV", "velD")
    notes = [n.message for n in read_track(path).notes if n.kind == "derived"]
    assert notes == ["no velD logged: vertical speed differentiated from the altitude"]


def test_a_velD_a_third_too_slow_is_a_note_not_a_refusal(tmp_path):
    # a mild mismatch (the altitude changes 1.4 times as fast as velD says) is said, and the log read
    message = _mismatch(read_track(_scaled(BASE, tmp_path / "slow.CSV", 6, 1.0 / 1.4)))
    assert message.startswith("the altitude changes 1.4")


def test_a_velN_of_the_opposite_sign_is_refused_naming_velN_and_velE(tmp_path):
    # velN negated alone: the path's shape holds (each component takes its own factor), its scale does not
    with pytest.raises(
        ParameterError,
        match=r"^log: '.*': velN/velE are not the velocity the positions show: the positions move -?\d\.\d{3} "
        r"times as fast as velN/velE say \(0\.995 to 1\.005 in real logs\), which no unit or sign explains: remove "
        r"the velN and velE columns to have the horizontal velocity taken from the positions$",
    ):
        read_track(_scaled(BASE, tmp_path / "south.CSV", 4, -1.0))


def test_velocities_of_other_fixes_are_refused_as_not_the_positions_velocity(tmp_path):
    # velN and velE 20 s (100 rows) behind their positions: the path's shape is not theirs, and no exchanged
    # pair makes it so
    lines = BASE.read_text().splitlines()
    rows = [line.split(",") for line in lines[2:]]
    for row, other in zip(rows, rows[100:] + rows[:100], strict=True):
        row[4], row[5] = other[4], other[5]
    path = tmp_path / "late.CSV"
    path.write_text("\n".join(lines[:2] + [",".join(r) for r in rows]) + "\n")
    with pytest.raises(
        ParameterError,
        match=r"^log: '.*': velN/velE are not the velocity the positions show: the positions move \d+ % off velN/velE "
        r"\(median, while moving; under 3 % in real logs\), which no exchange of columns explains: remove the velN "
        r"and velE columns to have the horizontal velocity taken from the positions$",
    ):
        read_track(path)


def test_track_prints_the_mismatch_as_a_note(capsys, tmp_path):
    path = _swapped(DATA / "skyderby-loen-jump.CSV", tmp_path / "swapped.CSV")
    status, out, _ = run(capsys, "track", path)
    assert status == 0
    assert any(line.startswith("  note: the positions move ") for line in out.splitlines())


def test_comment_lines_inside_the_rows_are_dropped_with_a_note(tmp_path):
    # measured before: 20 lines starting with '#' among the rows went without a word, as if never there
    head, rows = base_parts()
    garbage = [f"#@!garbage line {k} ~~~" for k in range(20)]
    text = "\n".join([*head, *rows[:100], *garbage, *rows[100:]]) + "\n"
    path = tmp_path / "commented.CSV"
    path.write_text(text, encoding="utf-8")
    track = read_track(path)
    assert_allclose(track.altitude, read_track(BASE).altitude, rtol=0, atol=0)
    dropped = [note for note in track.notes if note.rows == 20]
    assert [note.message.split(" (first:")[0] for note in dropped] == ["20 rows dropped with the wrong number of cells"]


def test_comment_lines_before_the_header_are_a_preamble(tmp_path):
    path = tmp_path / "preamble.CSV"
    path.write_text("# exported by hand\n# second line\n" + BASE.read_text(encoding="utf-8"), encoding="utf-8")
    track = read_track(path)
    assert_allclose(track.altitude, read_track(BASE).altitude, rtol=0, atol=0)
    assert [note.message for note in track.notes] == [note.message for note in read_track(BASE).notes]


def _blanked(folder: Path, columns: tuple[int, ...], every: int = 1, cell: str = "") -> Path:
    """BASE with the cells of `columns` blank (or `cell`) in every `every`-th row."""
    head, rows = base_parts()
    out = []
    for i, row in enumerate(rows):
        cells = row.split(",")
        if i % every == 0:
            for k in columns:
                cells[k] = cell
        out.append(",".join(cells))
    path = folder / "blank.CSV"
    path.write_text("\n".join([*head, *out]) + "\n", encoding="utf-8")
    return path


def _without(folder: Path, columns: tuple[int, ...]) -> Path:
    """BASE with `columns` left out, header and units row included."""
    head, rows = base_parts()
    lines = [",".join(c for k, c in enumerate(line.split(",")) if k not in columns) for line in [*head, *rows]]
    path = folder / "without.CSV"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# hAcc, vAcc, sAcc and velN, velE, velD of a FlySight 1 row
ACCURACIES = (7, 8, 9)
VELOCITIES = (4, 5, 6)


@pytest.mark.parametrize("columns", [ACCURACIES, VELOCITIES], ids=["accuracies", "velocities"])
def test_columns_blank_in_every_row_are_read_as_a_log_without_them(tmp_path, columns):
    # measured before: "only 0 of 864 data rows can be read", the log refused
    blank = read_track(_blanked(tmp_path, columns))
    without = read_track(_without(tmp_path, columns))
    assert_allclose(blank.t, without.t, rtol=0, atol=0)
    assert_allclose(blank.altitude, without.altitude, rtol=0, atol=0)


def test_columns_blank_in_every_row_are_noted_by_name(tmp_path):
    notes = [note.message for note in read_track(_blanked(tmp_path, ACCURACIES)).notes]
    assert "hAcc, vAcc, sAcc blank in every row: read as not logged" in notes


def test_an_accuracy_blank_in_some_rows_is_one_not_stated_and_the_rows_are_kept(tmp_path):
    # a blank vAcc is no fix to drop, as a vAcc stated as 0 is none (the largest a usable fix states fills it)
    _, rows = base_parts()
    track = read_track(_blanked(tmp_path, (8,), every=5))
    blanked = {np.datetime64(row.split(",")[0].rstrip("Z"), "ms") for row in rows[::5]}
    kept = set(track.utc[np.isnan(track.v_acc)].astype("datetime64[ms]"))
    assert kept == blanked & set(track.utc.astype("datetime64[ms]"))
    assert len(kept) >= len(blanked) - 2
    assert not any("vAcc over" in note.message for note in track.notes)


@pytest.mark.parametrize(
    ("limit", "option"), [({"min_satellites": 200}, "--min-satellites"), ({"max_v_acc": 1e-300}, "--max-v-acc")]
)
def test_a_limit_asked_for_that_drops_every_fix_is_named_not_the_log(capsys, limit, option):
    # measured before: "log: ... has no valid fix", a good log blamed for the limit typed
    (name, value) = next(iter(limit.items()))
    with pytest.raises(ParameterError) as info:
        read_track(BASE, **limit)
    assert info.value.parameter == name
    assert info.value.message.startswith(f"drops every fix of '{BASE}' (")
    status, out, err = run(capsys, "track", BASE, option, str(value))
    assert status == 2
    assert one_line(err).startswith(f"paratrooper: error: {option}: drops every fix of")


def test_a_log_with_no_valid_fix_at_the_default_limits_is_the_logs_fault(tmp_path):
    head, rows = base_parts()
    bad = [",".join([*row.split(",")[:-1], "2"]) for row in rows]  # two satellites in every fix
    with pytest.raises(ParameterError, match="has no valid fix") as info:
        read_track(written(tmp_path, bad))
    assert info.value.parameter == "log"


@pytest.mark.parametrize(("time_constant", "after"), [(3.0, 2.0), (4.0, 2.0), (4.0, 5.0), (6.0, 3.0)])
def test_a_log_cut_seconds_after_a_slow_opening_is_a_jump_with_no_canopy_descent(tmp_path, time_constant, after):
    # measured before (and on J3 cut 2-8 s after its opening's end): "no jump ... descends at 12.6-16.9 m/s,
    # faster than any canopy: is the altitude in metres?", with the whole free fall in the log; the slowing's end
    # is no canopy's descent
    from tests.test_tracks_phases import climb_to, const, decaying, freefall, log_of, opening

    fall = freefall()
    pieces = [
        *climb_to(4000.0),
        (30.0, const(0.0), const(40.0)),
        (50.0, fall, decaying(40.0, 5.0, 3.0)),
        (8.0 + after, opening(float(fall(np.array(50.0))), time_constant=time_constant), const(10.0)),
    ]
    track, _ = log_of(tmp_path, pieces)
    phases = find_phases(track)
    assert phases.freefall_time == pytest.approx(50.0, abs=1.0)
    assert phases.landing is None
    assert phases.canopy_descent_rate is None


def test_a_limit_that_drops_every_fix_stating_an_accuracy_is_named_though_unstated_ones_are_left(tmp_path):
    # measured before: 289 of 865 fixes kept, every one of unknown accuracy, exit 0 without a word
    track_path = _blanked(tmp_path, ACCURACIES, every=3)
    with pytest.raises(
        ParameterError, match=r"drops every fix of .* that states it \(.*\); the \d+ fixes left state none"
    ):
        read_track(track_path, max_v_acc=0.01)


def test_a_comment_between_the_header_and_the_units_row_leaves_the_log_a_flysight_1_log(tmp_path):
    # measured before: read as a plain CSV, its units row taken for a row ("line 2 has 1 cells")
    head, rows = base_parts()
    path = tmp_path / "noted.CSV"
    path.write_text("\n".join([head[0], "# exported by hand", head[1], *rows]) + "\n", encoding="utf-8")
    track, whole = read_track(path), read_track(BASE)
    assert track.format == whole.format == "flysight1"
    assert [n.message for n in track.notes] == [n.message for n in whole.notes]


@pytest.mark.parametrize(
    ("option", "said"),
    [
        (["--canopy-flight"], "--canopy-flight: fits the canopy flight of one log: give one LOG"),
        (["--figures", "figs"], "--figures: draws the fit of one log: give one LOG"),
    ],
)
def test_an_option_of_one_logs_fit_is_refused_for_several(tmp_path, capsys, option, said):
    # measured before: --canopy-flight with several logs fitted no canopy and said nothing
    from tests.test_fit_refusals import raised

    text = BASE.read_text(encoding="utf-8")
    lines = text.replace("2017-06-05", "2017-06-06").splitlines(keepends=True)
    (tmp_path / "a.CSV").write_text(text, encoding="utf-8")
    (tmp_path / "b.CSV").write_text("".join(lines[:2] + raised(lines[2:])), encoding="utf-8")  # another jump
    status, out, err = run(capsys, "fit", tmp_path / "a.CSV", tmp_path / "b.CSV", *option)
    assert status == 2
    assert err == f"paratrooper: error: {said}\n"
    assert out == ""


@pytest.mark.parametrize("columns", [(6,), VELOCITIES], ids=["velD", "velocities"])
def test_velocities_of_0_in_every_row_are_read_as_not_logged(tmp_path, columns):
    # measured before: "no jump found ... its peak is 0.0 m/s" under an altitude falling 2850 m in 57 s (J3)
    # a logger's stand-in for a speed it did not measure
    zeroed = read_track(_blanked(tmp_path, columns, cell="0.00"))
    without = read_track(_without(tmp_path, columns))
    assert_allclose(zeroed.vel_down, without.vel_down, rtol=0, atol=0)
    assert_allclose(zeroed.vel_north, without.vel_north, rtol=0, atol=0)
    assert zeroed.derived == without.derived
    named = ", ".join(("velN", "velE", "velD")[k - 4] for k in columns)
    assert f"{named} 0 or blank in every row: read as not logged" in [note.message for note in zeroed.notes]
    assert find_phases(zeroed) == find_phases(without)  # a jump, as without the columns (not "no jump")


def test_velocities_of_0_and_blanks_are_read_as_not_logged(tmp_path):
    # measured before: velD blank in every other row and 0 in the rest dropped half the rows and gave "no jump"
    head, rows = base_parts()
    out = []
    for i, row in enumerate(rows):
        cells = row.split(",")
        cells[6] = "" if i % 2 else "0.00"
        out.append(",".join(cells))
    path = tmp_path / "mixed.CSV"
    path.write_text("\n".join([*head, *out]) + "\n", encoding="utf-8")
    mixed = read_track(path)
    without = read_track(_without(tmp_path, (6,)))
    assert_allclose(mixed.vel_down, without.vel_down, rtol=0, atol=0)
    assert find_phases(mixed) == find_phases(without)


@pytest.mark.parametrize(("spacing", "refused"), [("0.0002", True), ("0.2", False), ("0.01", False)])
def test_times_in_another_unit_than_seconds_are_refused_by_their_spacing(tmp_path, spacing, refused, capsys):
    # measured before: J3 timed in kiloseconds read as a 2.6-s log whose peak was 5487 m/s, and "no jump" (exit 1);
    # and 100 fixes a second, written to the hundredth of a second, were refused as denser (0.00999... s apart)
    step, decimals = float(spacing), len(spacing) - 2
    n = 3000
    altitude = 4000.0 - np.arange(n)
    rows = [f"{i * step:.{decimals}f},45.0,7.0,{a:.2f}" for i, a in enumerate(altitude)]
    log = tmp_path / "plain.csv"
    log.write_text("time,lat,lon,hMSL\n" + "\n".join(rows) + "\n", encoding="utf-8")
    if refused:
        with pytest.raises(ParameterError) as info:
            read_track(log)
        assert str(info.value) == (
            f"log: {str(log)!r}: its fixes are 0.0002 s apart (their median), denser than any GPS logger records "
            "(at most 100 a second): are its times in seconds?"
        )
        status, out, err = run(capsys, "track", log, "--json", tmp_path / "t.json")
        assert status == 2
        assert one_line(err).startswith("paratrooper: error: log: ")
        assert not (tmp_path / "t.json").exists()
    else:
        assert read_track(log).t.size == n  # five and a hundred fixes a second are read as they are


def test_the_peak_vertical_speeds_height_is_labelled_as_an_altitude(capsys):
    # measured before: "peak vertical speed 30.4 m/s at t = 66.2 s, 841 m", a number without its name
    status, out, err = run(capsys, "track", BASE)
    (line,) = [line for line in out.splitlines() if "peak vertical speed" in line]
    assert " s, altitude 841 m" in line
