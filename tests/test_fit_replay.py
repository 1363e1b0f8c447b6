"""The jump as flown, from a shipped real log: the scenario ``fit --scenario-out`` writes, read back and simulated."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import main
from paratrooper.logs.phases import find_phases
from paratrooper.logs.replay import PROGRAMME_STEP
from paratrooper.logs.tracks import read_track
from paratrooper.physics.glide import GlideCanopy
from paratrooper.scenario.file import load_jump

pytestmark = pytest.mark.slow

#: The Loen wingsuit BASE jump (tests/data/README.md): a canopy flight with turns, fitted and separated.
BASE = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("replay")
    scenario, out = folder / "replay.toml", folder / "fit.json"
    status = main(
        [
            "fit",
            str(BASE),
            "--no-varying",
            "--no-bands",
            "--canopy-flight",
            "--json",
            str(out),
            "--scenario-out",
            str(scenario),
        ]
    )
    assert status == 0
    return load_jump(scenario), json.loads(out.read_text()), scenario.read_text()


def test_the_scenario_says_the_fit_is_not_adequate(written):
    jump, data, text = written
    assert data["adequate"] is False
    assert "# The model does not describe this free fall" in text


def test_the_canopy_is_the_fitted_gliding_canopy(written):
    jump, data, _ = written
    canopy = data["canopy_flight"]
    assert canopy["status"] == "fitted"
    assert isinstance(jump.canopy, GlideCanopy)
    assert jump.canopy.airspeed == pytest.approx(canopy["airspeed"]["value"], rel=1e-12)
    assert jump.canopy.reference_density == canopy["reference_density"]


def test_the_canopy_flies_the_logs_headings(written):
    """Each row of the programme is the mean direction of the air-relative velocity over its second of the log."""
    jump, data, _ = written
    track = read_track(BASE)
    phases = find_phases(track)
    wn, we = data["canopy_flight"]["wind"]["north"]["value"], data["canopy_flight"]["wind"]["east"]["value"]
    heading = math.degrees(math.atan2(data["initial"]["vel_east"]["value"], data["initial"]["vel_north"]["value"]))
    rows = np.asarray(jump.canopy.heading_programme)
    opened = phases.opening.t_end
    assert len(rows[1::10]) >= 3  # else the loop below checks little or nothing
    for t, psi in rows[1::10]:
        inside = (track.t >= opened + t - 0.5 * PROGRAMME_STEP) & (track.t < opened + t + 0.5 * PROGRAMME_STEP)
        direction = np.degrees(np.arctan2(track.vel_east[inside] - we, track.vel_north[inside] - wn)) - heading
        # the programme unwraps the turns: the same direction modulo a whole turn
        mean = np.degrees(np.angle(np.mean(np.exp(1j * np.radians(direction)))))
        assert (psi - mean + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=5.0)


def test_the_canopy_flies_in_the_canopy_fits_wind(written):
    jump, data, _ = written
    wn, we = data["canopy_flight"]["wind"]["north"]["value"], data["canopy_flight"]["wind"]["east"]["value"]
    h = math.atan2(data["initial"]["vel_east"]["value"], data["initial"]["vel_north"]["value"])
    table = jump.wind
    low = data["canopy_flight"]["altitude"]["low"]
    assert table.at(low)[0] == pytest.approx(wn * math.cos(h) + we * math.sin(h), abs=1e-9)
    assert table.at(low)[1] == pytest.approx(we * math.cos(h) - wn * math.sin(h), abs=1e-9)


def test_simulating_the_replay_gives_the_documented_distances(written):
    """The deploy point and the landing of the simulated replay, from the logged ones (docs/validation_tracks.md)."""
    from paratrooper import simulate

    jump, data, _ = written
    track = read_track(BASE)
    phases = find_phases(track)
    result = simulate(jump)
    north0, east0 = data["initial"]["north"]["value"], data["initial"]["east"]["value"]
    h = math.atan2(data["initial"]["vel_east"]["value"], data["initial"]["vel_north"]["value"])

    def miss(event, t):
        n = float(np.interp(t, track.t, track.north)) - north0
        e = float(np.interp(t, track.t, track.east)) - east0
        return math.hypot(event.x - (n * math.cos(h) + e * math.sin(h)), event.z - (e * math.cos(h) - n * math.sin(h)))

    deploy, landing = miss(result.deploy, phases.deploy.t), miss(result.landing, phases.landing.t)
    # measured: 223 m and 202 m (a wingsuit's free fall, which the model has no lift for, is most of both)
    assert deploy == pytest.approx(223.0, abs=5.0)
    assert landing == pytest.approx(202.0, abs=5.0)


def test_the_header_places_the_exit_where_the_replay_starts(written):
    """The header's exit point is the fitted exit (the replay's origin), not the first fix after it.

    The track's local frame is azimuthal equidistant about its reference, so a point's east and
    north there are its geodesic distance times the sine and cosine of its azimuth from the
    reference (geographiclib, not the package's frame).
    """
    import re

    from geographiclib.geodesic import Geodesic

    _, data, text = written
    found = re.search(r"^# at (-?[\d.]+), (-?[\d.]+) \(degrees\)", text, re.MULTILINE)
    assert found is not None
    lat0, lon0 = read_track(BASE).reference
    g = Geodesic.WGS84.Inverse(lat0, lon0, float(found.group(1)), float(found.group(2)))
    east, north = g["s12"] * math.sin(math.radians(g["azi1"])), g["s12"] * math.cos(math.radians(g["azi1"]))
    # six decimals of a degree: 0.11 m of latitude, 0.05 m of longitude at 62 degrees north
    assert north == pytest.approx(data["initial"]["north"]["value"], abs=0.15)
    assert east == pytest.approx(data["initial"]["east"]["value"], abs=0.15)


def test_the_scenarios_heading_is_the_track_its_winds_are_along(written, tmp_path, capsys):
    # measured before: no heading in the scenario, so `plan --heading` of another track turned the measured wind with
    # the aircraft (J3: the drift toward 1.5° became 181.5° at the reversed track, without a word)
    import re

    from paratrooper.scenario.file import read_scenario

    _, _, text = written
    track = re.search(r"^# The jump's track \(x\) heads ([\d.]+) degrees true", text, re.MULTILINE)
    assert track is not None
    scenario = tmp_path / "replay.toml"
    scenario.write_text(text)
    assert read_scenario(scenario)["heading"] == float(track.group(1))
    other = (float(track.group(1)) + 180.0) % 360.0
    status = main(["plan", "--scenario", str(scenario), "--target-at", "62", "7", "--heading", f"{other:g}"])
    assert status == 2
    assert "--heading: would turn the scenario's winds" in capsys.readouterr().err
