"""Units of a log's altitude and speeds: a units row honoured, the altitude held against velD, a climb no jump."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.errors import ParameterError
from paratrooper.logs.phases import NoJumpError, find_jumps
from paratrooper.logs.tracks import format_flysight, read_track
from tests.synthetic_tracks import kind_log, skydive
from tests.test_tracks import fixes

DATA = Path(__file__).parent / "data"
#: A FlySight 1 log of a wingsuit BASE jump: a header, a units row and 865 data rows, the first a poor fix.
BASE = DATA / "skyderby-loen-jump.CSV"
#: Metres in an international foot, by its definition (1959): exactly.
FOOT_IN_METRES = 0.3048


def base_rows() -> tuple[str, str, list[list[str]]]:
    """BASE's header row, units row, and data rows split into cells."""
    lines = BASE.read_text(encoding="utf-8").splitlines()
    return lines[0], lines[1], [line.split(",") for line in lines[2:]]


def base_with(folder: Path, column: int, factor: float, unit: str | None, name: str = "log.CSV") -> Path:
    """BASE with one column multiplied by `factor`, its units row giving `unit` for it (None: no units row)."""
    header, units, rows = base_rows()
    cells = units.split(",")
    if unit is not None:
        cells[column] = unit
    out = [header] + ([",".join(cells)] if unit is not None else [])
    for row in rows:
        row = list(row)
        row[column] = f"{float(row[column]) * factor:.6f}"
        out.append(",".join(row))
    path = folder / name
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


def mismatches(track) -> list[str]:
    return [n.message for n in track.notes if n.kind == "mismatch"]


# -- a units row or $UNIT line that says ft --------------------------------------------------------------


def test_a_flysight1_altitude_in_feet_is_converted_by_the_foot(tmp_path):
    path = base_with(tmp_path, 3, 1.0 / FOOT_IN_METRES, "(ft)")
    track = read_track(path)
    written = np.array([float(line.split(",")[3]) for line in path.read_text().splitlines()[3:]])
    # the second data row on (the first is a poor fix): each cell times 0.3048 exactly
    assert np.array_equal(track.altitude, written * FOOT_IN_METRES)


def test_a_flysight1_altitude_in_feet_is_noted(tmp_path):
    track = read_track(base_with(tmp_path, 3, 1.0 / FOOT_IN_METRES, "(ft)"))
    (note,) = [n for n in track.notes if n.kind == "units"]
    assert note.message == "hMSL in ft (its units row, line 2): converted with 1 ft = 0.3048 m"


def test_a_flysight1_altitude_in_feet_converted_agrees_with_velD(tmp_path):
    assert mismatches(read_track(base_with(tmp_path, 3, 1.0 / FOOT_IN_METRES, "(ft)"))) == []


def test_a_flysight2_unit_line_in_feet_is_converted(tmp_path):
    f = fixes()
    text = format_flysight(**{**f, "altitude": f["altitude"] / FOOT_IN_METRES}, version=2)
    text = text.replace("$UNIT,GNSS,,deg,deg,m,", "$UNIT,GNSS,,deg,deg,ft,")
    path = tmp_path / "TRACK.CSV"
    path.write_text(text, encoding="utf-8")
    # 4000 m down to 3804 m at 20 m/s, written in feet with 3 decimals: within half a thousandth of a foot
    assert np.max(np.abs(read_track(path).altitude - f["altitude"])) < 0.0005 * FOOT_IN_METRES


def test_a_plain_csv_units_row_in_feet_is_converted(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("time,alt\n(s),(ft)\n" + "".join(f"{0.2 * i:.1f},{10000 - 10 * i}\n" for i in range(30)))
    track = read_track(path)
    assert track.altitude[1] == 9990 * FOOT_IN_METRES


@pytest.mark.parametrize("unit", ["(yd)", "(km)", "(feet)"])
def test_a_unit_the_reader_does_not_know_is_refused_naming_the_column(tmp_path, unit):
    path = base_with(tmp_path, 3, 1.0, unit)
    with pytest.raises(ParameterError) as info:
        read_track(path)
    assert f"column 'hMSL' is in {unit.strip('()')!r} (its units row, line 2), a unit the reader does not know" in (
        str(info.value)
    )


def test_a_speed_unit_the_reader_does_not_know_is_refused_naming_the_column(tmp_path):
    with pytest.raises(ParameterError, match=r"column 'velD' is in 'kn' .*\(it reads 'm/s', 'ft/s' or none\)$"):
        read_track(base_with(tmp_path, 6, 1.0, "(kn)"))


# -- the altitude held against the logged vertical speed ------------------------------------------------


def test_an_altitude_in_feet_without_a_units_row_looks_in_feet(tmp_path):
    track = read_track(base_with(tmp_path, 3, 1.0 / FOOT_IN_METRES, None))
    (message,) = mismatches(track)
    # the altitude's rate is 1/0.3048 = 3.281 times velD
    assert message.endswith("; 3.281 within 5 %: the altitude looks in feet")


def test_a_velD_of_the_opposite_sign_is_refused_naming_it(tmp_path):
    # read on, the jumper climbs through the jump: a whole skydive was "no jump found"
    with pytest.raises(ParameterError, match=r"^log: .*: velD looks of the opposite sign: the altitude changes "):
        read_track(base_with(tmp_path, 6, -1.0, "(m/s)"))


def labelled(
    folder: Path,
    altitude_unit: str | None = "(m)",
    speed_unit: str = "(m/s)",
    in_feet: tuple[str, ...] = (),
    version: int = 1,
) -> Path:
    """A synthetic FlySight log falling at 20 m/s, its hMSL and velocities written in feet where `in_feet` says.

    `in_feet` holds ``"altitude"`` (hMSL written in ft) and ``"speed"`` (velN, velE, velD in ft/s); the units
    row gives hMSL `altitude_unit` and the velocities `speed_unit` (None: no units row, FlySight 1 only).
    """
    f = fixes()
    if "altitude" in in_feet:
        f["altitude"] = f["altitude"] / FOOT_IN_METRES
    if "speed" in in_feet:
        for key in ("vel_north", "vel_east", "vel_down"):
            f[key] = f[key] / FOOT_IN_METRES
    lines = format_flysight(**f, version=version).splitlines()
    if version == 2:
        (row,) = [i for i, line in enumerate(lines) if line.startswith("$UNIT,GNSS,")]
        cells = lines[row].split(",")
        cells[5], cells[6:9] = (altitude_unit or "").strip("()"), [speed_unit.strip("()")] * 3
        lines[row] = ",".join(cells)
    elif altitude_unit is None:
        del lines[1]
    else:
        cells = lines[1].split(",")
        cells[3], cells[4:7] = altitude_unit, [speed_unit] * 3
        lines[1] = ",".join(cells)
    path = folder / ("TRACK.CSV" if version == 2 else "log.CSV")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def refusal(path: Path) -> ParameterError:
    with pytest.raises(ParameterError) as info:
        read_track(path, sensor=False)
    return info.value


def test_speeds_in_m_per_s_labelled_ft_per_s_are_refused_naming_velD(tmp_path):
    # read in ft/s, velD is 0.3048 times the altitude's rate: velD's units row, not the altitude, is wrong
    error = refusal(labelled(tmp_path, speed_unit="(ft/s)"))
    assert "column 'velD' is in 'ft/s' (its units row, line 2), but its values look in m/s" in error.message


def test_speeds_in_m_per_s_labelled_ft_per_s_give_the_scale_and_both_units(tmp_path):
    error = refusal(labelled(tmp_path, speed_unit="(ft/s)"))
    assert error.message.endswith(
        "as read, hMSL (in m) changes 3.281 times as fast as velD (in ft/s) says, within 5 % of 3.281 (1 ft = 0.3048 m)"
    )


def test_an_altitude_in_metres_labelled_ft_is_refused_naming_hmsl(tmp_path):
    error = refusal(labelled(tmp_path, altitude_unit="(ft)"))
    assert "column 'hMSL' is in 'ft' (its units row, line 2), but its values look in metres" in error.message


def test_an_altitude_in_metres_labelled_ft_gives_the_foot_as_the_scale(tmp_path):
    error = refusal(labelled(tmp_path, altitude_unit="(ft)"))
    assert "hMSL (in ft) changes 0.305 times as fast as velD (in m/s) says, within 5 % of 0.3048" in error.message


def test_a_flysight2_altitude_in_metres_whose_unit_line_says_ft_is_refused_naming_the_line(tmp_path):
    error = refusal(labelled(tmp_path, altitude_unit="ft", speed_unit="m/s", version=2))
    assert "column 'hMSL' is in 'ft' (its $UNIT line, line 4), but its values look in metres" in error.message


def test_an_altitude_in_feet_labelled_m_is_refused_naming_hmsl(tmp_path):
    error = refusal(labelled(tmp_path, in_feet=("altitude",)))
    assert "column 'hMSL' is in 'm' (its units row, line 2), but its values look in feet" in error.message


def test_speeds_in_ft_per_s_labelled_m_per_s_are_refused_naming_velD(tmp_path):
    error = refusal(labelled(tmp_path, in_feet=("speed",)))
    assert "column 'velD' is in 'm/s' (its units row, line 2), but its values look in ft/s" in error.message


def test_a_units_row_the_values_contradict_is_one_line_about_the_log(tmp_path):
    error = refusal(labelled(tmp_path, speed_unit="(ft/s)"))
    assert (error.parameter, "\n" in str(error)) == ("log", False)


def test_speeds_in_ft_per_s_labelled_so_agree_with_the_altitude(tmp_path):
    track = read_track(labelled(tmp_path, speed_unit="(ft/s)", in_feet=("speed",)))
    assert mismatches(track) == []


def test_speeds_in_ft_per_s_labelled_so_are_read_in_m_per_s(tmp_path):
    track = read_track(labelled(tmp_path, speed_unit="(ft/s)", in_feet=("speed",)))
    # 20 m/s written as 65.62 ft/s (two decimals): within half a hundredth of a foot per second
    assert np.max(np.abs(track.vel_down - 20.0)) < 0.005 * FOOT_IN_METRES


def test_speeds_in_ft_per_s_without_a_units_row_look_in_ft_per_s(tmp_path):
    notes = mismatches(read_track(labelled(tmp_path, altitude_unit=None, in_feet=("speed",))))
    # velN and velE, in ft/s too, are noted against the positions (the check below)
    (message,) = [m for m in notes if m.startswith("the altitude ")]
    assert message.endswith("; 0.3048 within 5 %: velD looks in ft/s")


def test_speeds_all_in_ft_per_s_without_a_units_row_note_velN_and_velE_too(tmp_path):
    notes = mismatches(read_track(labelled(tmp_path, altitude_unit=None, in_feet=("speed",))))
    (message,) = [m for m in notes if m.startswith("the positions ")]
    assert message.endswith("; 0.3048 within 5 %: velN/velE look in ft/s")


def test_track_refuses_a_units_row_the_values_contradict_with_status_2(capsys, tmp_path):
    status = main(["track", str(labelled(tmp_path, altitude_unit="(ft)"))])
    assert status == 2


def test_track_refuses_a_units_row_the_values_contradict_in_one_line(capsys, tmp_path):
    main(["track", str(labelled(tmp_path, altitude_unit="(ft)"))])
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1
    assert "column 'hMSL' is in 'ft'" in lines[0]


# -- the positions held against the logged horizontal velocity (velN, velE) -----------------------------


def base_horizontal(folder: Path, factor: float, unit: str | None, version: int = 1) -> Path:
    """A real log with velN and velE multiplied by `factor`, its units row giving them `unit` (None: no units row).

    FlySight 1: BASE (its velD left in m/s). FlySight 2: ``skyderby-fs2-excerpt.CSV``, its ``$UNIT,GNSS``
    line giving velN, velE `unit`.
    """
    if version == 1:
        header, units, rows = base_rows()
        cells = units.split(",")
        if unit is not None:
            cells[4] = cells[5] = f"({unit})"
        out = [header] + ([",".join(cells)] if unit is not None else [])
        first = 0
    else:
        lines = (DATA / "skyderby-fs2-excerpt.CSV").read_text(encoding="utf-8").splitlines()
        body = lines.index("$DATA") + 1
        out, rows = lines[:body], [line.split(",") for line in lines[body:]]
        (row,) = [i for i, line in enumerate(out) if line.startswith("$UNIT,GNSS,")]
        cells = out[row].split(",")
        cells[6] = cells[7] = unit or ""
        out[row] = ",".join(cells)
        first = 1  # the $GNSS tag shifts every column by one
    for row in rows:
        row = list(row)
        for j in (4 + first, 5 + first):
            row[j] = f"{float(row[j]) * factor:.6f}"
        out.append(",".join(row))
    path = folder / ("TRACK.CSV" if version == 2 else "log.CSV")
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


def test_horizontal_speeds_in_m_per_s_labelled_ft_per_s_are_refused_naming_velN_and_velE(tmp_path):
    # converted by the foot, the velocities are 0.3048 times the positions' rate: the units row is wrong
    error = refusal(base_horizontal(tmp_path, 1.0, "ft/s"))
    assert "columns 'velN', 'velE' are in 'ft/s' (its units row, line 2), but their values look in m/s" in (
        error.message
    )


def test_horizontal_speeds_in_m_per_s_labelled_ft_per_s_give_the_scale(tmp_path):
    error = refusal(base_horizontal(tmp_path, 1.0, "ft/s"))
    assert re.search(
        r"the positions \(lat, lon\) move 3\.2\d\d times as fast as velN, velE \(in ft/s\) say, within 5 % of "
        r"3\.281 \(1 ft = 0\.3048 m\)$",
        error.message,
    )


def test_a_flysight2_unit_line_giving_velN_velE_in_ft_per_s_over_m_per_s_is_refused(tmp_path):
    error = refusal(base_horizontal(tmp_path, 1.0, "ft/s", version=2))
    assert "columns 'velN', 'velE' are in 'ft/s' (its $UNIT line, line 6), but their values look in m/s" in (
        error.message
    )


def test_horizontal_speeds_in_ft_per_s_labelled_so_are_read(tmp_path):
    track = read_track(base_horizontal(tmp_path, 1.0 / FOOT_IN_METRES, "ft/s"))
    assert mismatches(track) == []


def test_horizontal_speeds_in_ft_per_s_labelled_so_are_converted_to_m_per_s(tmp_path):
    track = read_track(base_horizontal(tmp_path, 1.0 / FOOT_IN_METRES, "ft/s"))
    logged = read_track(BASE)
    # written with 6 decimals in ft/s: within a millionth of a foot per second of the log's own m/s
    assert np.max(np.abs(track.vel_east - logged.vel_east)) < 1e-6


def test_a_flysight2_log_in_ft_per_s_labelled_so_is_read(tmp_path):
    track = read_track(base_horizontal(tmp_path, 1.0 / FOOT_IN_METRES, "ft/s", version=2))
    assert mismatches(track) == []


def test_horizontal_speeds_in_ft_per_s_labelled_m_per_s_are_refused_naming_velN_and_velE(tmp_path):
    error = refusal(base_horizontal(tmp_path, 1.0 / FOOT_IN_METRES, "m/s"))
    assert "columns 'velN', 'velE' are in 'm/s' (its units row, line 2), but their values look in ft/s" in (
        error.message
    )


def test_horizontal_speeds_in_ft_per_s_without_a_units_row_look_in_ft_per_s(tmp_path):
    (message,) = mismatches(read_track(base_horizontal(tmp_path, 1.0 / FOOT_IN_METRES, None)))
    assert message.endswith("; 0.3048 within 5 %: velN/velE look in ft/s")


def test_horizontal_speeds_of_the_opposite_sign_are_noted(tmp_path):
    (message,) = mismatches(read_track(base_horizontal(tmp_path, -1.0, "m/s")))
    assert message.endswith("; -1 within 5 %: velN/velE look of the opposite sign")


def skyderby(folder: Path, per_metre_per_second: float) -> Path:
    """BASE as a Skyderby export (time, hMSL, h_speed, v_speed), its speeds `per_metre_per_second` times the m/s."""
    _, _, rows = base_rows()
    lines = ["time,hMSL,h_speed,v_speed"]
    for r in rows:
        horizontal = np.hypot(float(r[4]), float(r[5]))
        lines.append(f"{r[0]},{r[3]},{horizontal * per_metre_per_second:.3f},{float(r[6]) * per_metre_per_second:.3f}")
    path = folder / "skyderby.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_skyderby_speeds_in_km_per_h_agree_with_the_altitude(tmp_path):
    assert mismatches(read_track(skyderby(tmp_path, 3.6))) == []


def test_skyderby_speeds_in_m_per_s_are_refused_naming_the_column(tmp_path):
    # measured before: only a note, then read as km/h, 3.6 times too slow: "no jump found", exit 1
    with pytest.raises(ParameterError) as info:
        read_track(skyderby(tmp_path, 1.0))
    assert "v_speed looks in m/s, not the km/h of a Skyderby log: the altitude changes 3.626 times" in str(info.value)


def test_a_real_logs_altitude_agrees_with_its_velD():
    # the altitude's rate on velD: a scale 0.6 % from 1 in BASE (0.01 to 1.8 % in the shared logs), far inside
    # the 25 % that marks a mismatch
    assert mismatches(read_track(BASE)) == []


# -- no velocity columns: nothing to check the altitude against, but no fall climbs ------------------------


def test_a_plain_altitude_in_feet_whose_deploy_is_above_its_exit_is_no_jump(tmp_path):
    log = kind_log(skydive(), seed=0)
    rows = [line.split(",") for line in log.text.splitlines()[2:]]
    path = tmp_path / "feet.csv"
    path.write_text("time,alt\n" + "".join(f"{r[0]},{float(r[3]) / FOOT_IN_METRES:.3f}\n" for r in rows))
    # speeds differentiated from feet are 3.28 times too fast: the canopy descends at 18 m/s, which no canopy does
    with pytest.raises(NoJumpError, match=r"descends at 1\d\.\d m/s \(median\), faster than any canopy"):
        find_jumps(read_track(path))
