"""``paratrooper plan`` with a gliding canopy: the release region from which a target is reachable."""

from __future__ import annotations

import json
import math

import pytest
from numpy.testing import assert_allclose

from paratrooper.cli.main import main
from paratrooper.gekko.guide import canopy_flying, guide, jump_flight
from paratrooper.io.geo import GeoPoint, TrackFrame, inverse
from paratrooper.physics.glide import MC6
from paratrooper.planning.plan import plan_drop
from paratrooper.scenario.jump import Jump

TARGET = GeoPoint(51.0, 7.0)


@pytest.mark.slow
def test_release_region_exits_reach_the_target():
    jump = Jump(canopy=MC6, drag_law="vector", altitude=1200.0, deploy_altitude=900.0, wind_x=3.0, wind_z=-1.0)
    seen: list[int] = []
    plan = plan_drop(jump, TARGET, 60.0, reachable_area=8, workers=2, progress=seen.append)
    area, region = plan.reachable_area, plan.release_region
    assert len(region) == 8
    # each flight counted (measured before: none, and the command line said nothing for minutes)
    assert seen == list(range(1, 9))
    # geometry: from region vertex k, boundary point k of the area (relative to the exit) is the target
    for (x, z), exit_point in zip(area.points(), region, strict=True):
        landing = TrackFrame(exit_point, 60.0).point(x, z)
        assert inverse(TARGET, landing.lat, landing.lon)[0] < 1e-3
    # physics: from where the nominal jump's canopy flies (the area's start), the canopy
    # steered to boundary point 2 lands there
    flight = jump_flight(jump, canopy_flying(plan.nominal, jump))
    x, z = area.points()[2]
    hit = guide(flight, (x, z))
    assert hit.miss_distance < 1.0
    data = plan.to_dict()
    assert len(data["release_region"]) == 8
    assert set(data["release_region"][0]) == {"lat", "lon"}
    kinds = {f.kind for f in plan.features()}
    assert "release_region" in kinds


def test_loaded_canopy_keeps_its_drag_and_scales_its_speeds():
    heavy = MC6.loaded(100.0, 9.81)
    assert_allclose(heavy.drag.area, MC6.drag.area, rtol=1e-12)
    assert_allclose(heavy.airspeed, MC6.airspeed * math.sqrt(100.0 * 9.81 / (MC6.reference_mass * 9.80665)), rtol=1e-12)
    assert_allclose(heavy.glide_ratio, MC6.glide_ratio, rtol=1e-12)


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--reachable-area", "8"], "--reachable-area"),
        (["--canopy", "mc6", "--reachable-area", "2"], "--reachable-area"),
        (["--canopy", "mc6", "--glide-ratio", "0", "--reachable-area", "8"], "--glide-ratio"),
    ],
)
def test_plan_bad_reachable_area_exits_2_and_writes_nothing(argv, option, capsys, tmp_path):
    out = tmp_path / "plan.json"
    status = main(["plan", "--target-at", "51", "7", "--heading", "60", *argv, "--json", str(out)])
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert option in err[0]
    assert not out.exists()


def test_plan_json_without_a_gliding_canopy_has_no_release_region(tmp_path):
    out = tmp_path / "plan.json"
    assert main(["plan", "--target-at", "51", "7", "--heading", "60", "--json", str(out)]) == 0
    assert "release_region" not in json.loads(out.read_text())
