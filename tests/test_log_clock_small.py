"""Small steps of a logger's clock in free fall, accuracies stated as 0, and two recordings interleaved row by row.

The damaged logs are built from the shipped excerpts (tests/data): the
FlySight 2 wingsuit jump, whose fall passes 54.7 m/s at 13:51:54.4 (t = 28 s),
and the Loen BASE jump and the warm-up excerpt, both FlySight 1. The expected
values are the undamaged excerpts' own.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.errors import ParameterError
from paratrooper.logs.phases import JumpPhases, find_phases
from paratrooper.logs.tracks import CLOCK_FRACTION, Track, read_track

DATA = Path(__file__).parent / "data"
WINGSUIT = DATA / "skyderby-fs2-excerpt.CSV"
BASE = DATA / "skyderby-loen-jump.CSV"
WARMUP = DATA / "skyderby-warmup-excerpt.CSV"

#: The FlySight 2 excerpt's spacing of fixes [s].
SPACING = 0.2
#: The first fix after each step: mid free fall, 54.7 m/s down, 11.6 m below the fix before it.
STEP_AT = np.datetime64("2023-07-29T13:51:54.400")
#: Cells of a $GNSS row: $GNSS, time, lat, lon, hMSL, velN, velE, velD, hAcc, vAcc, sAcc, numSV.
TIME, H_ACC, V_ACC, S_ACC = 1, 8, 9, 10
#: J3's vertical accuracy in free fall (its median vAcc there, 1.02 m): the excerpt states 6 to 10 m, which hide
#: a 1- or 2-s step's missing descent (11 m a second at 55 m/s), as the rule means them to.
J3_V_ACC = "1.000"


def gnss_rows(lines: list[str]) -> list[int]:
    """The indices of the $GNSS data rows among `lines`."""
    return [k for k, line in enumerate(lines) if line.startswith("$GNSS,")]


def wingsuit_lines(v_acc: str | None = None) -> list[str]:
    """The FlySight 2 excerpt's lines, every fix stating `v_acc` (its text) when given."""
    lines = WINGSUIT.read_text(encoding="utf-8").splitlines()
    if v_acc is not None:
        for k in gnss_rows(lines):
            cells = lines[k].split(",")
            cells[V_ACC] = v_acc
            lines[k] = ",".join(cells)
    return lines


def stamp_of(line: str) -> np.datetime64:
    """The time of a $GNSS row [ms]."""
    return np.datetime64(line.split(",")[TIME].rstrip("Z"), "ms")


def restamped(lines: list[str], seconds: float) -> list[str]:
    """`lines` with every $GNSS row from :data:`STEP_AT` on stamped `seconds` later (earlier if negative)."""
    out = list(lines)
    shift = np.timedelta64(round(seconds * 1000.0), "ms")
    for k in gnss_rows(lines):
        if stamp_of(lines[k]) >= STEP_AT:
            cells = lines[k].split(",")
            cells[TIME] = np.datetime_as_string(stamp_of(lines[k]) + shift, unit="ms") + "Z"
            out[k] = ",".join(cells)
    return out


def read_lines(folder: Path, lines: list[str], name: str = "TRACK.CSV") -> Track:
    """The track of a log of `lines`."""
    path = folder / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return read_track(path)


def phases(track: Track) -> JumpPhases:
    """The one jump's phases of `track`."""
    found = find_phases(track)
    assert isinstance(found, JumpPhases)
    return found


# -- a clock step forward of 1 or 2 s: one spacing of the gap passed, the rest is the clock's ---------------------


@pytest.fixture(scope="module")
def stated_like_j3(tmp_path_factory) -> JumpPhases:
    """The undamaged excerpt's phases, its fixes stating J3's vertical accuracy."""
    return phases(read_lines(tmp_path_factory.mktemp("whole"), wingsuit_lines(J3_V_ACC)))


@pytest.fixture(scope="module", params=[1.0, 2.0], ids=["+1 s", "+2 s"])
def stepped_forward(request, tmp_path_factory) -> tuple[float, Track]:
    """The step [s] and the track of the excerpt (stating J3's vertical accuracy) with its clock stepped on by it."""
    lines = restamped(wingsuit_lines(J3_V_ACC), request.param)
    return request.param, read_lines(tmp_path_factory.mktemp("forward"), lines)


def test_a_small_clock_step_forward_in_free_fall_is_said(stepped_forward):
    step, track = stepped_forward
    clock = [note.message for note in track.notes if note.kind == "clock"]
    assert clock[0].startswith(f"the clock jumps by {step:.1f} s after t = {28.0 - SPACING:.1f} s")


def test_a_small_clock_step_forward_in_free_fall_leaves_the_free_fall_time(stepped_forward, stated_like_j3):
    # the gap is given the descent time of the altitude lost across it, which the rule holds within
    # CLOCK_FRACTION of the step beyond one spacing: the free fall read 1 or 2 s long
    step, track = stepped_forward
    assert phases(track).freefall_time == pytest.approx(stated_like_j3.freefall_time, abs=CLOCK_FRACTION * step)


def test_a_small_clock_step_forward_in_free_fall_leaves_the_deploy(stepped_forward, stated_like_j3):
    step, track = stepped_forward
    assert phases(track).deploy.t == pytest.approx(stated_like_j3.deploy.t, abs=CLOCK_FRACTION * step)


@pytest.fixture(scope="module", params=[1.0, 2.0], ids=["1-s gap", "2-s gap"])
def cut_out(request, tmp_path_factory) -> tuple[Track, Track]:
    """The track of the excerpt (stating J3's vertical accuracy) with `request.param` seconds of fixes cut out from
    :data:`STEP_AT` on, a real gap of the free fall, and the undamaged track."""
    lines = wingsuit_lines(J3_V_ACC)
    end = STEP_AT + np.timedelta64(round(request.param * 1000.0), "ms")
    kept = [line for line in lines if not (line.startswith("$GNSS,") and STEP_AT <= stamp_of(line) < end)]
    folder = tmp_path_factory.mktemp("cut")
    return read_lines(folder, kept), read_lines(folder, lines, "WHOLE.CSV")


def test_a_real_gap_in_free_fall_is_no_clock_jump(cut_out):
    # 55 m/s of descent over the gap's time is lost across it: no clock step, whose fixes lose one spacing's
    track, _ = cut_out
    assert [note.message for note in track.notes if note.kind == "clock"] == []


def test_a_real_gap_in_free_fall_keeps_the_times_after_it(cut_out):
    track, whole = cut_out
    np.testing.assert_allclose(track.t[-50:], whole.t[-50:], rtol=0, atol=1e-9)


# -- a clock set back by up to CLOCK_SPAN of fixes: the fix after the step continues the descent ------------------


@pytest.fixture(scope="module")
def whole_wingsuit(tmp_path_factory) -> Track:
    """The undamaged excerpt's track."""
    return read_lines(tmp_path_factory.mktemp("wingsuit"), wingsuit_lines())


@pytest.fixture(scope="module", params=[0.4, 1.0], ids=["-0.4 s", "-1 s"])
def set_back(request, tmp_path_factory) -> tuple[float, Track]:
    """The set-back [s] and the track of the excerpt with its clock set back by it at :data:`STEP_AT`."""
    lines = restamped(wingsuit_lines(), -request.param)
    return request.param, read_lines(tmp_path_factory.mktemp("back"), lines)


def test_a_clock_set_back_by_a_second_or_less_in_free_fall_keeps_every_fix(set_back, whole_wingsuit):
    # the rows behind the step were dropped as going back in time, a second of the fall with them
    _, track = set_back
    assert track.size == whole_wingsuit.size


def test_a_clock_set_back_by_a_second_or_less_in_free_fall_keeps_the_times(set_back, whole_wingsuit):
    # the fix after the step is one spacing after the one before it: the times after it were a second early
    _, track = set_back
    np.testing.assert_allclose(track.t, whole_wingsuit.t, rtol=0, atol=1e-9)


def test_a_clock_set_back_by_a_second_or_less_in_free_fall_is_said(set_back):
    back, track = set_back
    (note,) = [n.message for n in track.notes if n.kind == "clock"]
    assert note.startswith(f"the clock goes back by {back:.1f} s at line ")


def test_a_clock_set_back_leaves_the_free_fall_time(set_back, whole_wingsuit):
    _, track = set_back
    assert phases(track).freefall_time == pytest.approx(phases(whole_wingsuit).freefall_time, abs=1e-9)


@pytest.fixture(scope="module")
def moved_rows(tmp_path_factory) -> Track:
    """The excerpt with the three fixes from :data:`STEP_AT` on written after the three that follow them."""
    lines = wingsuit_lines()
    first = next(k for k in gnss_rows(lines) if stamp_of(lines[k]) == STEP_AT)
    moved = lines[:first] + lines[first + 3 : first + 6] + lines[first : first + 3] + lines[first + 6 :]
    return read_lines(tmp_path_factory.mktemp("moved"), moved)


def test_rows_out_of_order_are_still_dropped(moved_rows, whole_wingsuit):
    # the moved rows hold the altitude of an earlier moment: they rise across the step back, as no clock set back
    assert moved_rows.size == whole_wingsuit.size - 3


def test_rows_out_of_order_move_no_time(moved_rows):
    assert [note.message for note in moved_rows.notes if note.kind == "clock"] == []


# -- accuracies stated as 0: not stated ---------------------------------------------------------------------------


def zeroed(columns: tuple[int, ...]) -> list[str]:
    """The excerpt's lines with every fix stating 0 in the $GNSS `columns`."""
    lines = wingsuit_lines()
    for k in gnss_rows(lines):
        cells = lines[k].split(",")
        for j in columns:
            cells[j] = "0.000"
        lines[k] = ",".join(cells)
    return lines


@pytest.fixture(scope="module")
def zero_accuracies(tmp_path_factory) -> Track:
    """The excerpt with every vAcc and sAcc 0 (J3 so damaged was read without a word, and fit called it inadequate)."""
    return read_lines(tmp_path_factory.mktemp("zero"), zeroed((V_ACC, S_ACC)))


def test_zero_accuracies_are_said_in_one_note(zero_accuracies):
    fixes = len(gnss_rows(wingsuit_lines()))
    said = [note.message for note in zero_accuracies.notes if "no receiver states a zero error" in note.message]
    assert said == [
        f"vAcc 0 at {fixes} fixes and sAcc 0 at {fixes} fixes: no receiver states a zero error (an accuracy of 0 "
        "is one it did not compute); taken as not stated"
    ]


def test_zero_vertical_accuracies_are_read_as_not_stated(zero_accuracies):
    assert bool(np.all(np.isnan(zero_accuracies.v_acc)))


def test_zero_speed_accuracies_are_read_as_not_stated(zero_accuracies):
    assert bool(np.all(np.isnan(zero_accuracies.s_acc)))


def test_zero_accuracies_keep_every_fix(zero_accuracies, whole_wingsuit):
    assert zero_accuracies.size == whole_wingsuit.size


def test_zero_accuracies_leave_the_deploy(zero_accuracies, whole_wingsuit):
    assert phases(zero_accuracies).deploy.t == pytest.approx(phases(whole_wingsuit).deploy.t, abs=1e-9)


def test_a_zero_horizontal_accuracy_is_read_as_not_stated(tmp_path):
    lines = wingsuit_lines()
    first = gnss_rows(lines)[100]
    cells = lines[first].split(",")
    cells[H_ACC] = "0.000"
    lines[first] = ",".join(cells)
    track = read_lines(tmp_path, lines)
    assert int(np.isnan(track.h_acc).sum()) == 1


# -- two recordings hours apart, interleaved row by row -----------------------------------------------------------

#: How much later the second recording starts than the first [s]: J4's 2 h 13 min after J3.
LATER = 7980.0


def fs1_rows(path: Path) -> tuple[list[str], list[str]]:
    """The header and units rows of a FlySight 1 excerpt, and its data rows."""
    lines = path.read_text(encoding="utf-8").splitlines()
    return lines[:2], lines[2:]


def first_recording() -> list[str]:
    """The Loen jump's rows from its third on: 0.2 s apart (its first two are 0.2 and 0.4 s before the third)."""
    return fs1_rows(BASE)[1][2:]


def second_recording() -> list[str]:
    """The warm-up excerpt's rows, restamped 0.2 s apart from :data:`LATER` after the first recording's first row."""
    start = np.datetime64(first_recording()[0].split(",")[0].rstrip("Z"), "ms")
    out = []
    for k, row in enumerate(fs1_rows(WARMUP)[1]):
        moved = start + np.timedelta64(round(LATER * 1000) + 200 * k, "ms")
        out.append(f"{np.datetime_as_string(moved, unit='ms')[:-1]}Z,{row.split(',', 1)[1]}")
    return out


def alternating(tail: bool) -> list[str]:
    """The two recordings' rows alternating row by row, the first's left after them if `tail`."""
    head, _ = fs1_rows(BASE)
    first, later = first_recording(), second_recording()
    rows = [row for pair in zip(first, later, strict=False) for row in pair]
    return head + rows + (first[len(later) :] if tail else [])


@pytest.mark.parametrize("tail", [False, True], ids=["equal", "with the first's tail"])
def test_two_recordings_interleaved_row_by_row_are_refused(tmp_path, tail):
    # every other row was dropped as going back in time, and the Loen jump with them; with the tail, the
    # refusal advised a split that gave the equal file
    with pytest.raises(ParameterError) as info:
        read_lines(tmp_path, alternating(tail), "log.CSV")
    assert info.value.parameter == "log"


@pytest.mark.parametrize("tail", [False, True], ids=["equal", "with the first's tail"])
def test_two_recordings_interleaved_row_by_row_are_named(tmp_path, tail):
    # the Loen rows run on at 0.2 s: each is the later recording's start, less a spacing, behind the row before it
    with pytest.raises(ParameterError, match=rf"every other row \(.*\) is {LATER - 0.2:.1f} s \(median\) behind"):
        read_lines(tmp_path, alternating(tail), "log.CSV")
