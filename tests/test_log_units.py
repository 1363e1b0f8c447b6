"""Units of a log's altitude and speeds: a units row honoured, the altitude held against velD, a climb no jump."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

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


def test_a_velD_of_the_opposite_sign_is_noted(tmp_path):
    track = read_track(base_with(tmp_path, 6, -1.0, "(m/s)"))
    (message,) = mismatches(track)
    assert message.endswith("; -1 within 5 %: velD looks of the opposite sign")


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


def test_skyderby_speeds_in_m_per_s_are_noted(tmp_path):
    (message,) = mismatches(read_track(skyderby(tmp_path, 1.0)))
    assert message.endswith("; 3.6 within 5 %: the speeds look in m/s, not km/h")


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
