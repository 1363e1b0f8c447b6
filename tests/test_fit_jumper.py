"""A jumper's drag from several logs: ``paratrooper fit LOG1 LOG2 ...`` on three synthetic jumps of one jumper.

The three jumps are the synthetic log's jump (``synthetic_tracks.py``) with
drag areas of 0.53, 0.55 and 0.57 m² for 80 kg, a jump-to-jump spread of
3.6 %, as the shared logs J3, J4 and J6 of one jumper show (those logs state
no licence, so none of their rows is shipped: docs/validation_tracks.md gives
the same check on them). The leave-one-out prediction is checked against
scipy's DOP853 flying the same state with the others' mean drag.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.planning.uncertainty import Normal, from_table
from paratrooper.scenario.file import read_scenario
from tests.synthetic_tracks import TRUTH, simulated, synthetic_log
from tests.test_fit import integrate

pytestmark = pytest.mark.slow

AREAS = (0.53, 0.55, 0.57)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("jumper")
    logs = folder / "logs"
    logs.mkdir()
    for i, area in enumerate(AREAS):
        s = synthetic_log(simulated(TRUTH.with_(freefall_drag_area=area)), seed=40 + i, version=1)
        # a day apart: jumps at the same UTC time are one jump (check_distinct_jumps)
        text = s.text.replace("2024-08-03T", f"2024-08-{3 + i:02d}T")
        assert text.count(f"2024-08-{3 + i:02d}T") == s.text.count("2024-08-03T") > 0
        (logs / f"jump{i}.CSV").write_text(text, encoding="utf-8")
    out, scenario = folder / "fit.json", folder / "jumper.toml"
    status = main(["fit", str(logs), "--no-bands", "--no-varying", "--json", str(out), "--scenario-out", str(scenario)])
    assert status == 0
    return json.loads(out.read_text()), read_scenario(scenario)


def test_each_jump_is_fitted_and_adequate(run):
    data, _ = run
    assert [r["fit"]["adequate"] for r in data["logs"]] == [True, True, True]
    for row, area in zip(data["logs"], AREAS):
        k = row["fit"]["drag_area_per_mass"]
        assert abs(k["value"] - area / 80.0) < 3.0 * k["stderr"]


def test_the_jumpers_drag_is_the_mean_and_spread_of_the_fits(run):
    data, _ = run
    values = [r["fit"]["drag_area_per_mass"]["value"] for r in data["logs"]]
    jumper = data["jumper"]
    assert jumper["mean"] == pytest.approx(float(np.mean(values)), rel=1e-12)
    assert jumper["spread"] == pytest.approx(float(np.std(values, ddof=1)), rel=1e-12)
    # the truth's spread, 0.02/0.55 = 3.6 %, within what three noisy fits give (their errors are 0.1 %)
    assert jumper["relative_spread"] == pytest.approx(0.02 / 0.55, rel=0.1)


def test_the_scenario_carries_the_spread_for_dispersion(run):
    data, scenario = run
    drawn = from_table(scenario["uncertainty"])["freefall_drag_area"]
    assert isinstance(drawn, Normal)
    assert drawn.mean == pytest.approx(80.0 * data["jumper"]["mean"], rel=1e-12)
    assert drawn.std == pytest.approx(80.0 * data["jumper"]["spread"], rel=1e-12)
    assert scenario["freefall_drag_area"] == pytest.approx(drawn.mean, rel=1e-12)


def test_leaving_each_jump_out_is_predicted_as_an_independent_integrator_does(run):
    """Each jump flown with the others' mean drag from its fitted exit state: the free-fall time by DOP853."""
    data, _ = run
    for row, left in zip(data["logs"], data["jumper"]["leave_one_out"]):
        fit = row["fit"]
        start = [fit["initial"][c]["value"] for c in ("north", "east", "altitude", "vel_north", "vel_east", "vel_down")]
        t = np.linspace(0.0, 1.5 * left["freefall_time"], 6001)
        wind = (fit["wind"]["north"]["value"], fit["wind"]["east"]["value"])
        path = integrate(t, start, left["drag_area_per_mass"], *wind)
        reached = float(np.interp(-left["end_altitude"], -path["altitude"], t))
        # the collocation's 2 cm over a minute is 0.4 ms at 50 m/s; the interpolation between 0.2-s fixes less
        assert reached - left["freefall_time"] == pytest.approx(left["freefall_time_error"], abs=0.01)
        # a jump with more drag than the others' mean falls slower than they predict: they arrive early.
        # Judged where the drags differ by more than 1 % (0.5 % of speed, some 0.25 s over the fall,
        # beyond the 0.06 s that the last fix's 3 m of altitude noise makes at 50 m/s)
        own = fit["drag_area_per_mass"]["value"]
        if abs(left["drag_area_per_mass"] / own - 1.0) > 0.01:
            assert np.sign(left["freefall_time_error"]) == np.sign(left["drag_area_per_mass"] - own)
