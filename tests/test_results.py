import csv
import dataclasses
import json
import math

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, simulate
from paratrooper.records import ReadOnly


@pytest.fixture(scope="module")
def result():
    return simulate(REPORT_JUMP)


def test_csv(result, tmp_path):
    path = tmp_path / "out.csv"
    result.to_csv(path)
    rows = list(csv.reader(path.open()))
    assert rows[0] == ["t", "x", "y", "z", "vx", "vy", "vz", "v", "Fx", "Fy", "Fz"]
    assert len(rows) == 1 + result.t.size
    np.testing.assert_allclose([float(r[2]) for r in rows[1:]], result.y, rtol=1e-9)
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_json(result, tmp_path):
    path = tmp_path / "out.json"
    text = result.to_json(path)
    data = json.loads(path.read_text())
    assert data == json.loads(text)
    assert data["parameters"]["deploy_time"] == 60.0
    assert set(data["deploy"]) >= {"t", "x", "y", "vx", "vy"}
    assert set(data["final"]) >= {"t", "x", "y", "vx", "vy", "v"}
    assert data["final"]["y"] == pytest.approx(result.final.y)
    assert data["solver"]["status"] == "success"


def test_dataframe(result):
    df = result.to_dataframe()
    assert list(df.columns) == ["t", "x", "y", "z", "vx", "vy", "vz", "v", "Fx", "Fy", "Fz"]
    np.testing.assert_array_equal(df["vy"].to_numpy(), result.vy)


def test_result_is_frozen(result):
    with pytest.raises(dataclasses.FrozenInstanceError, match="cannot assign to field 't'"):
        result.t = None


def test_a_results_arrays_cannot_be_written(result):
    # r.t[0] = 123 was taken, and the CSV, the data frame and the statistics then exported the edit
    with pytest.raises(ValueError, match="read-only"):
        result.y[0] = -7.0
    assert result.y[0] == 5000.0
    assert result.drag_trace is not None
    with pytest.raises(ValueError, match="read-only"):
        result.drag_trace[1][0] = 0.0


def test_a_results_arrays_are_views_the_callers_own_stay_writable():
    from paratrooper.records import read_only

    mine = np.arange(3.0)
    view = read_only(mine)
    mine[0] = 5.0  # the caller's array is the caller's
    assert view[0] == 5.0
    assert not view.flags.writeable


def test_a_solutions_and_a_dispersions_mappings_cannot_be_written():
    import pickle

    from paratrooper import build_report_model, solve
    from paratrooper.planning.dispersion import DispersionResult

    with build_report_model(REPORT_JUMP) as model:
        solution = solve(model)
    with pytest.raises(TypeError, match="read-only"):
        solution.states["y"] = None
    with pytest.raises(ValueError, match="read-only"):
        solution.states["y"][0] = 0.0
    d = DispersionResult(REPORT_JUMP, {}, None, {}, np.array(["ok"]), {"landing_x": np.zeros(1)}, {})
    with pytest.raises(ValueError, match="read-only"):
        d.status[0] = "failed"
    with pytest.raises(TypeError, match="read-only"):
        d.errors[0] = "x"
    again = pickle.loads(pickle.dumps(d))
    np.testing.assert_array_equal(again.outputs["landing_x"], np.zeros(1))


@pytest.mark.parametrize("path", [None, 3])
def test_an_export_to_what_is_no_file_name_is_refused(result, path, tmp_path, monkeypatch):
    # to_csv(None) wrote ./None, to_json(3) ./3
    from paratrooper import ParameterError

    monkeypatch.chdir(tmp_path)
    with pytest.raises(ParameterError, match=r"^path: must be a file name \(a str or a path\), got "):
        result.to_csv(path)
    assert list(tmp_path.iterdir()) == []


def test_the_csv_writes_no_negative_zero(result, tmp_path):
    # the report jump's Fz at t = 0 was written "-0"
    path = tmp_path / "out.csv"
    result.to_csv(path)
    cells = [cell for line in path.read_text().splitlines()[1:] for cell in line.split(",")]
    assert [c for c in cells if c in ("-0", "-0.0")] == []


def test_a_result_stays_read_only_when_unpickled_or_copied(result):
    # unpickling and deepcopy skip __post_init__: the result came back writable
    import copy
    import pickle

    for again in (pickle.loads(pickle.dumps(result)), copy.deepcopy(result)):
        with pytest.raises(ValueError, match="read-only"):
            again.t[0] = 99.0
        assert again.final == result.final


@dataclasses.dataclass(frozen=True)
class _Outputs(ReadOnly):
    """A record of a mapping of arrays, as a dispersion's result holds its outputs (picklable at module level)."""

    outputs: dict


@pytest.mark.parametrize("copy_of", ["pickle", "deepcopy"])
def test_a_records_mapping_of_arrays_stays_read_only_when_copied(copy_of):
    # measured before: a dispersion's outputs["landing_x"] came back writable from pickle and deepcopy (the
    # mapping was a FrozenDict already, and its arrays were left as unpickled)
    import copy
    import pickle

    record = _Outputs({"landing_x": np.array([1.0, 2.0])})
    again = pickle.loads(pickle.dumps(record)) if copy_of == "pickle" else copy.deepcopy(record)
    with pytest.raises(ValueError, match="read-only"):
        again.outputs["landing_x"][0] = -1.0


def test_a_logs_arrays_and_its_jumps_evidence_are_read_only():
    # measured before: reversing a track's altitudes in place changed what find_jumps returned for it, and a jump's
    # kind evidence took a new fraction
    from pathlib import Path

    from paratrooper.logs.phases import find_jumps
    from paratrooper.logs.tracks import read_track

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    with pytest.raises(ValueError, match="read-only"):
        track.altitude[0] = 0.0
    evidence = find_jumps(track)[0].kind_evidence
    with pytest.raises(TypeError, match="read-only"):
        evidence.fractions["belly"] = 1.0


def test_a_drop_plans_tables_are_read_only():
    # measured before: DropPlan.kav and .harp took new keys, and to_dict() wrote them
    from paratrooper.planning.plan import GeoPoint, plan_drop

    plan = plan_drop(REPORT_JUMP, GeoPoint(50.0, 5.0), 90.0)
    for table in (plan.kav, plan.harp):
        with pytest.raises(TypeError, match="read-only"):
            table["x"] = 1.0


def test_an_instant_openings_peak_is_the_open_canopys_drag_at_the_deploy_whole_or_opening_only():
    # measured before: opening_only gave "peak_force=0.0 ... t_peak=0.0"; the trace began at the exit and peaked at
    # 35679 N, 9 % under the 39241.5 N reported. The report's component law at the deploy's velocity, c·(vx², vy²):
    whole, opening = simulate(REPORT_JUMP), simulate(REPORT_JUMP, opening_only=True)
    vx, vy = whole.deploy.vx, whole.deploy.vy
    expected = REPORT_JUMP.flat["drag_open"] * math.hypot(vx * vx, vy * vy)
    for result in (whole, opening):
        assert result.opening.peak_force == pytest.approx(expected, rel=1e-9)
        assert result.opening.t_peak == whole.deploy.t
    t, force = whole.drag_trace
    assert t[0] == whole.deploy.t
    assert force.max() == whole.opening.peak_force
