"""Phases of jumps made in a steady wind: the same boundaries as in still air.

A uniform wind adds itself to every ground velocity of the flight and
changes no acceleration, nor the vertical speed. A canopy flown downwind
then moves over the ground at its airspeed and the wind's, faster than any
still-air canopy, and its opening's surge forward can hold the ground speed
level for a moment: the phases must come out where they do without the
wind. Two sources: the shared Skyderby wingsuit log (its flight from 60 s
before the exit to the landing given the wind, and its positions moved by
it), and the point-mass logs of ``tests/synthetic_tracks.py`` with a
16 m/s canopy (drag area per mass 0.025 m²/kg, glide 2.5).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import Track, read_track
from tests.synthetic_tracks import Body, kind_log, skydive

DATA = Path(__file__).parent / "data"
#: The boundaries' documented accuracy on the synthetic kinds (docs/validation_tracks.md) [s].
EXIT, DEPLOY = 0.5, 1.5
#: A canopy at 16 m/s in still air, 26-31 m/s over the ground with the wind behind it.
FAST_CANOPY = Body(0.025, 2.5)
EARTH_RADIUS = 6_371_000.0
#: The wingsuit log's spacing [s].
SPACING = 0.2


def with_wind(track: Track, north: float, east: float, start: float, end: float) -> Track:
    """`track` flown in a wind of `north`, `east` [m/s] from `start` to `end` [s], its positions carried by it."""
    on = (track.t >= start) & (track.t <= end)
    dt = np.diff(track.t, prepend=track.t[0])
    carried_north = np.cumsum(np.where(on, north * dt, 0.0))
    carried_east = np.cumsum(np.where(on, east * dt, 0.0))
    return dataclasses.replace(
        track,
        vel_north=track.vel_north + np.where(on, north, 0.0),
        vel_east=track.vel_east + np.where(on, east, 0.0),
        latitude=track.latitude + np.degrees(carried_north / EARTH_RADIUS),
        longitude=track.longitude + np.degrees(carried_east / (EARTH_RADIUS * np.cos(np.radians(track.latitude)))),
    )


@pytest.mark.parametrize("wind", [(10.0, 0.0), (15.0, 0.0), (0.0, 15.0), (-15.0, 0.0)], ids=str)
def test_a_skydive_in_a_wind_has_its_still_air_boundaries(tmp_path, wind):
    # the canopy flies north: (10, 0) and (15, 0) are behind it (its deploy was put 3.2 s late, then no
    # canopy flight found), (0, 15) across it and (-15, 0) against it
    log = kind_log(skydive(), wind=wind, seed=1, canopy=FAST_CANOPY)
    path = tmp_path / "log.csv"
    path.write_text(log.text, encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.kind == "belly"
    assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)


@pytest.mark.parametrize("east", [10.0, 15.0])
def test_a_wingsuit_flight_in_a_wind_has_its_still_air_boundaries(east):
    track = read_track(DATA / "skyderby-fs2-excerpt.CSV")
    still = find_phases(track)
    assert still.landing is not None
    windy = find_phases(with_wind(track, 0.0, east, still.exit.t - 60.0, still.landing.t))
    assert windy.kind == still.kind
    assert windy.exit.t == pytest.approx(still.exit.t, abs=EXIT)
    # one fix of the log's 5 Hz: the wind changes the ground speed's fall, and its threshold is met a fix
    # sooner or later (15 m/s toward the east had the deploy put 34 s late, at a turn under the canopy)
    assert windy.deploy.t == pytest.approx(still.deploy.t, abs=SPACING + 1e-9)


@pytest.mark.parametrize("wind", [(15.0, 0.0), (10.6, 10.6), (0.0, 15.0)], ids=str)
def test_a_hop_and_pops_deploy_in_a_wind_is_its_still_air_deploy(tmp_path, wind):
    # a 4-s fall under a 16 m/s canopy: 15 m/s behind its surge dipped the ground speed's fall under the
    # threshold for a second at 1.3-1.4 g, and the deploy was put 0.8 s after the still-air one
    deploys = []
    for blowing in ((0.0, 0.0), wind):
        log = kind_log(skydive(freefall=4.0), wind=blowing, seed=1, canopy=FAST_CANOPY)
        path = tmp_path / "log.csv"
        path.write_text(log.text, encoding="utf-8")
        p = find_phases(read_track(path))
        assert p.kind == "hop-and-pop"
        deploys.append(p.deploy.t)
    assert deploys[1] == pytest.approx(deploys[0], abs=SPACING + 1e-9)
