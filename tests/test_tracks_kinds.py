"""Phases and kinds of jump on logs written for each case, and recording gaps at the phases' boundaries.

The logs come from ``tests/synthetic_tracks.py``'s point mass with drag and
lift (its own model, scipy's integrator, the bodies' parameters from the
physics of each position), with the aircraft, the balloon, the cliff and
the ground given as motions; the truth is the instant each leg begins.
Tolerances:

* exit and landing 0.5 s, as for the package's own simulated logs;
* deploy 1.5 s: the deploy is where the deceleration shows (2 m/s²), and
  the canopy's drag area grows as the square of the time from the throw, so
  that it shows 0.2-1.2 s after it in these logs (measured: 0.2-0.6 s for a
  skydive, 1.2 s for a hop and pop at 35 m/s);
* an exit in a gap, 0.5 s for a falling body (the estimate's model is that
  fall); for a wingsuit only the gap's bounds, since it glides.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from paratrooper.logs.phases import find_jumps, find_phases
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import (
    BODIES,
    CANOPY,
    Body,
    Leg,
    aircraft,
    fly,
    kind_log,
    land,
    open_canopy,
    rest,
    skydive,
)

#: The boundaries' documented accuracy on the synthetic kinds (docs/validation_tracks.md) [s]:
#: the deploy's is wider, the deceleration showing 0.2-1.2 s after the drag starts to grow.
EXIT, DEPLOY, LANDING = 0.5, 1.5, 0.5
BELLY, WINGSUIT = BODIES["belly"], BODIES["wingsuit"]


def read(tmp_path, log, version=1):
    path = tmp_path / ("TRACK.CSV" if version == 2 else "log.csv")
    path.write_text(log.text, encoding="utf-8")
    return read_track(path)


def climb(altitude=4000.0, ground=100.0, speed=40.0, rate=8.0):
    """From the ground to `altitude`: the take-off run and the climb."""
    return [rest(20.0), aircraft((altitude - ground) / rate, speed=speed, rate=rate, was=0.0, was_speed=0.0)]


def hook(tau):
    """A hook turn under the canopy: 60 degrees of bank for 5 s, then level."""
    return 60.0 if tau < 5.0 else 0.0


CASES = {
    "belly": (skydive("belly"), "belly"),
    "freefly": (skydive("freefly"), "freefly"),
    "tracking": (skydive("tracking"), "tracking"),
    "wingsuit": (skydive("wingsuit", freefall=100.0), "wingsuit"),
    "tandem under its drogue": (skydive("tandem"), "belly"),
    "wingsuit BASE": (
        [
            rest(200.0),
            Leg("motion", 4.0, lambda tau: (3.0 + 0 * tau, 0 * tau, 0 * tau)),
            fly(25.0, WINGSUIT),
            open_canopy(),
            land(),
        ],
        "base",
    ),
    "BASE, 4-s delay": ([rest(200.0), fly(4.0, BELLY), open_canopy(), land()], "base"),
    "hop and pop": (skydive("belly", freefall=4.0, exit_altitude=1500.0), "hop-and-pop"),
    "helicopter hovering": (
        [
            rest(30.0),
            aircraft(300.0, speed=30.0, rate=10.0, was=0.0, was_speed=0.0),
            rest(40.0, drift=(0.5, 0.3)),
            fly(40.0, BELLY),
            open_canopy(),
            land(),
        ],
        "belly",
    ),
    "balloon": (
        [
            rest(30.0),
            rest(1400.0, drift=(3.0, 0.0), rate=2.0),
            rest(60.0, drift=(3.0, 0.0)),
            fly(40.0, BELLY),
            open_canopy(),
            land(),
        ],
        "belly",
    ),
    "fast aircraft, wingsuit": (
        [*climb(speed=65.0), aircraft(20.0, speed=65.0, was=8.0), fly(90.0, WINGSUIT), open_canopy(), land()],
        "wingsuit",
    ),
    "slow aircraft": ([*climb(speed=25.0), aircraft(20.0, speed=25.0, was=8.0), *skydive()[3:]], "belly"),
    "aircraft levels, descends and flies a second pass": (
        [
            *climb(),
            aircraft(30.0, speed=45.0, was=8.0),
            aircraft(30.0, speed=45.0, rate=-5.0, was=0.0),
            aircraft(60.0, speed=40.0, turn=3.0, was=-5.0),
            aircraft(30.0, speed=40.0, heading=180.0),
            fly(45.0, BELLY),
            open_canopy(),
            land(),
        ],
        "belly",
    ),
    "descending aircraft": (
        [*climb(), aircraft(20.0, speed=45.0, rate=-10.0, was=8.0), fly(45.0, BELLY), open_canopy(), land()],
        "belly",
    ),
    "canopy swoop and turns": (
        [
            *climb(),
            aircraft(30.0, was=8.0),
            fly(50.0, BELLY),
            open_canopy(),
            fly(150.0, CANOPY),
            fly(8.0, CANOPY, bank=hook),
            fly(30.0, CANOPY, bank=40.0),
            land(),
        ],
        "belly",
    ),
    "wingsuit flare": (
        [
            *climb(),
            aircraft(30.0, was=8.0),
            fly(60.0, WINGSUIT),
            fly(4.0, Body(0.006, 3.5)),
            fly(20.0, WINGSUIT),
            open_canopy(),
            land(),
        ],
        "wingsuit",
    ),
}


#: The cases run by default (about a second of CPU each); the others are marked slow.
DEFAULT = {"belly", "wingsuit", "wingsuit BASE", "hop and pop", "helicopter hovering", "fast aircraft, wingsuit"}


@pytest.mark.parametrize("case", [c if c in DEFAULT else pytest.param(c, marks=pytest.mark.slow) for c in CASES])
def test_phases_and_kind(tmp_path, case):
    legs, kind = CASES[case]
    log = kind_log(
        legs, start_altitude=None if "BASE" not in case else 1000.0, ground=100.0 if "BASE" not in case else 0.0
    )
    jumps = find_jumps(read(tmp_path, log))
    assert len(jumps) == 1
    p = jumps[0]
    assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)
    assert p.exit.status == "observed"
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)
    assert p.deploy.t > p.exit.t
    assert p.landing is not None
    assert p.landing.t == pytest.approx(log.landings[0], abs=LANDING)
    assert p.kind == kind, p.kind_evidence


def test_the_kind_evidence_of_a_wingsuit_flight(tmp_path):
    """The glide ratio of the model's wingsuit is its L/D of 2.5, in still air."""
    log = kind_log(CASES["wingsuit"][0])
    e = find_phases(read(tmp_path, log)).kind_evidence
    assert e.exit_from == "aircraft"
    assert e.speed_before_exit == pytest.approx(40.0, abs=0.5)
    assert e.glide_ratio == pytest.approx(2.5, abs=0.1)
    assert e.fractions["wingsuit"] == pytest.approx(1.0)


@pytest.mark.slow
def test_freefall_speeds_at_sea_level_equivalent(tmp_path):
    """The belly body's terminal speed at sea level is √(2g/(ρ₀·C_D·S/m)) = 47.8 m/s, whatever the altitude."""
    e = find_phases(read(tmp_path, kind_log(CASES["belly"][0]))).kind_evidence
    assert e.vertical_speed_sea_level == pytest.approx(np.sqrt(2 * 9.80665 / (1.225 * 0.0070)), rel=0.02)


@pytest.mark.slow
def test_helicopter_and_balloon_exits_are_not_base(tmp_path):
    for case in ("helicopter hovering", "balloon"):
        folder = tmp_path / case.replace(" ", "_")
        folder.mkdir()
        e = find_phases(read(folder, kind_log(CASES[case][0]))).kind_evidence
        assert e.exit_from == "hovering"


def test_log_begun_after_the_exit(tmp_path):
    legs = skydive("belly")
    whole = kind_log(legs)
    log = kind_log(legs, first=whole.exits[0] + 6.0)
    p = find_phases(read(tmp_path, log))
    assert p.exit.status == "before_log"
    assert p.exit.t == 0.0
    assert p.exit.latest == 0.0
    assert p.exit.earliest is None
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)
    assert p.kind == "belly"
    assert p.kind_evidence.exit_from == "unknown"


def test_wingsuit_log_begun_in_flight(tmp_path):
    """A wingsuit glides like a descending aircraft: the opening after it says it was a flight."""
    legs = skydive("wingsuit", freefall=100.0)
    whole = kind_log(legs)
    log = kind_log(legs, first=whole.exits[0] + 30.0)
    p = find_phases(read(tmp_path, log))
    assert p.exit.status == "before_log"
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)


@pytest.mark.slow
def test_log_ended_before_the_landing(tmp_path):
    legs = skydive("belly")
    whole = kind_log(legs)
    log = kind_log(legs, cut=((whole.deploys[0] + 60.0, 1e9),))
    p = find_phases(read(tmp_path, log))
    assert p.landing is None
    assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)


def test_two_jumps_in_one_log(tmp_path):
    first = skydive("belly")
    legs = [*first[:-1], land(120.0), aircraft(3900.0 / 8.0, rate=8.0, was=0.0, was_speed=0.0)]
    legs += [aircraft(30.0, was=8.0), fly(40.0, BODIES["freefly"]), open_canopy(), land()]
    log = kind_log(legs)
    jumps = find_jumps(read(tmp_path, log))
    assert len(jumps) == 2
    for p, exit_t, deploy_t, landing_t in zip(jumps, log.exits, log.deploys, log.landings):
        assert p.exit.t == pytest.approx(exit_t, abs=EXIT)
        assert p.deploy.t == pytest.approx(deploy_t, abs=DEPLOY)
        assert p.landing.t == pytest.approx(landing_t, abs=LANDING)
    assert [p.kind for p in jumps] == ["belly", "freefly"]
    # the first jump alone, as before
    assert find_phases(read(tmp_path, log)).exit.t == jumps[0].exit.t


@pytest.mark.parametrize(
    ("body", "before", "after"),
    [
        pytest.param("belly", 1.0, 1.1, marks=pytest.mark.slow),
        ("belly", 2.0, 8.0),
        pytest.param("belly", 3.0, 20.0, marks=pytest.mark.slow),
        # longer than GAP_ALTITUDE_LIMIT, the fall at terminal speed after it: the altitude lost places the exit
        ("belly", 1.0, 30.0),
        pytest.param("freefly", 1.0, 5.0, marks=pytest.mark.slow),
        pytest.param("wingsuit", 2.0, 8.0, marks=pytest.mark.slow),
    ],
)
def test_exit_in_a_recording_gap(tmp_path, body, before, after):
    """The exit is reported in the gap, between its fixes, never at its end; the jump is not lost."""
    legs = skydive(body, freefall=50.0)
    e = kind_log(legs).exits[0]
    log = kind_log(legs, cut=((e - before, e + after),))
    track = read(tmp_path, log)
    p = find_phases(track)
    assert p.exit.status == "in_gap"
    i = int(np.searchsorted(track.t, e))
    assert p.exit.earliest == track.t[i - 1]
    assert p.exit.latest == track.t[i]
    assert p.exit.earliest <= p.exit.t <= p.exit.latest
    if body != "wingsuit":
        assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)
        # the altitude of the aircraft, not of the first fix after the gap
        assert p.exit.altitude == pytest.approx(4000.0, abs=5.0)
    assert p.deploy.status == "observed"
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)


@pytest.mark.parametrize("body", ["belly", pytest.param("freefly", marks=pytest.mark.slow)])
def test_an_exit_the_fixes_show_before_a_gap_is_not_put_in_it(tmp_path, body):
    """A gap from 1 s after the exit: the fall's first second is logged, and the exit is observed there."""
    legs = skydive(body, freefall=50.0)
    e = kind_log(legs).exits[0]
    log = kind_log(legs, cut=((e + 1.0, e + 20.0),))
    p = find_phases(read(tmp_path, log))
    assert p.exit.status == "observed"
    assert p.exit.t == pytest.approx(e, abs=EXIT)
    assert p.exit.altitude == pytest.approx(4000.0, abs=5.0)


@pytest.mark.slow
def test_exit_in_a_long_gap_of_the_aircraft(tmp_path):
    """A gap of 110 s in the climb and the exit: the fall after it places the exit, within the gap."""
    legs = skydive("belly")
    e = kind_log(legs).exits[0]
    log = kind_log(legs, cut=((e - 100.0, e + 10.0),))
    p = find_phases(read(tmp_path, log))
    assert p.exit.status == "in_gap"
    assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)
    assert p.kind_evidence.exit_from == "unknown"


@pytest.mark.parametrize(
    ("before", "after"),
    [
        (1.0, 3.0),
        pytest.param(3.0, 8.0, marks=pytest.mark.slow),
        # the whole opening in the gap: the speed falls by less than 2 m/s per second across it
        (1.0, 19.0),
    ],
)
def test_deploy_in_a_recording_gap(tmp_path, before, after):
    legs = skydive("belly")
    d = kind_log(legs).deploys[0]
    log = kind_log(legs, cut=((d - before, d + after),))
    track = read(tmp_path, log)
    p = find_phases(track)
    assert p.deploy.status == "in_gap"
    assert p.deploy.earliest < p.deploy.t < p.deploy.latest
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)
    assert p.opening.t_start == p.deploy.t
    assert p.opening.t_end >= p.deploy.latest


def test_landing_in_a_recording_gap(tmp_path):
    legs = skydive("belly")
    land_t = kind_log(legs).landings[0]
    log = kind_log(legs, cut=((land_t - 3.0, land_t + 1.5),))
    p = find_phases(read(tmp_path, log))
    assert p.landing.status == "in_gap"
    assert p.landing.earliest <= p.landing.t <= p.landing.latest
    assert p.landing.t == pytest.approx(land_t, abs=LANDING)
    assert p.landing.height == pytest.approx(0.0, abs=1e-9)


def test_phases_of_a_skyderby_export(tmp_path):
    """Skyderby's CSV has no positions and no direction of the horizontal speed: the phases come from the speeds."""
    from tests.synthetic_tracks import skyderby_text

    log = kind_log(CASES["wingsuit"][0])
    path = tmp_path / "skyderby.csv"
    path.write_text(skyderby_text(log), encoding="utf-8")
    track = read_track(path)
    assert track.format == "skyderby"
    p = find_phases(track)
    assert p.exit.t == pytest.approx(log.exits[0], abs=EXIT)
    assert p.deploy.t == pytest.approx(log.deploys[0], abs=DEPLOY)
    assert p.landing.t == pytest.approx(log.landings[0], abs=LANDING)
    assert p.kind == "wingsuit"


def test_standard_density_of_the_kinds_is_the_isa():
    """The layers' laws the kinds use give the ICAO density that ``ambiance`` tabulates (1e-6 relative)."""
    from paratrooper.logs.phases import standard_density
    from paratrooper.physics.atmosphere import isa_density

    h = np.array([-400.0, 0.0, 1000.0, 3000.0, 10_999.0, 11_001.0, 15_000.0, 30_000.0, 60_000.0])
    np.testing.assert_allclose(standard_density(h), isa_density(h), rtol=1e-6)


def test_a_log_begun_in_a_hover_far_above_its_landing_is_no_base_jump(tmp_path):
    # measured before: "kind base: at rest on the ground before the exit", an exit 4 km above the landing, the
    # climb to the hover before the log
    legs = [rest(200.0), fly(50.0, BELLY), open_canopy(), land()]
    phases = find_phases(read(tmp_path, kind_log(legs, start_altitude=4100.0, ground=100.0)))
    assert phases.kind_evidence.exit_from == "hovering"
    assert phases.kind == "belly"


def test_exit_platform_alone_tells_a_high_hover_from_a_cliff(tmp_path):
    # measured before: "ground" from exit_platform called without the phases' landing, the rule in classify only
    from paratrooper.logs.phases import exit_platform

    legs = [rest(200.0), fly(50.0, BELLY), open_canopy(), land()]
    hover = read(tmp_path, kind_log(legs, start_altitude=4100.0, ground=100.0))
    assert exit_platform(hover, find_phases(hover).exit)[0] == "hovering"
    cliff = read(tmp_path, kind_log([rest(200.0), fly(10.0, BELLY), open_canopy(), land()], start_altitude=1100.0))
    assert exit_platform(cliff, find_phases(cliff).exit)[0] == "ground"


@pytest.mark.parametrize("name", ["east", "north"])
def test_a_tracks_local_positions_cannot_be_changed_in_place(name):
    # measured before: a cached writable array, so `track.east[:] += 1000` moved every later fit's start 1000 m
    from paratrooper.logs.tracks import read_track

    track = read_track(Path(__file__).parent / "data" / "skyderby-loen-jump.CSV")
    before = getattr(track, name).copy()
    with pytest.raises(ValueError, match="read-only"):
        getattr(track, name)[:] += 1000.0
    np.testing.assert_array_equal(getattr(track, name), before)
