"""Phases of a logged jump: exit, deploy, opening, landing, on logs made for each situation.

The logs here are kinematic: a vertical speed given piecewise (level,
climbing or descending flight; a free fall ``v_t·tanh(g·τ/v_t)``; an opening
that relaxes to the canopy's descent rate; a swoop; a stop), the altitude
integrated from it. The synthetic logs of the package's simulator are in
``test_tracks_synthetic.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from paratrooper.logs.phases import NoJumpError, find_jumps, find_phases, smoothed_derivative
from paratrooper.logs.tracks import format_flysight, geodetic_from_local, read_track

STEP = 0.2
G = 9.81


def profile(pieces, ground=30.0, start_altitude=None, seed=0, noise=0.1):
    """A log from (duration [s], vertical speed function of τ, horizontal speed function of τ) pieces.

    Returns the log's text and the true altitude at its end; the altitude starts at
    `start_altitude` (default the ground).
    """
    t_all, vd_all, vh_all = [], [], []
    t0 = 0.0
    for duration, vd, vh in pieces:
        tau = np.arange(0.0, duration - 1e-9, STEP)
        t_all.append(t0 + tau)
        vd_all.append(np.broadcast_to(vd(tau), tau.shape).astype(float))
        vh_all.append(np.broadcast_to(vh(tau), tau.shape).astype(float))
        t0 += tau.size * STEP
    t = np.concatenate(t_all)
    vd = np.concatenate(vd_all)
    vh = np.concatenate(vh_all)
    altitude = (ground if start_altitude is None else start_altitude) - np.concatenate(
        [[0.0], np.cumsum(vd[:-1]) * STEP]
    )
    north = np.concatenate([[0.0], np.cumsum(vh[:-1]) * STEP])
    rng = np.random.default_rng(seed)
    n = t.size
    lat, lon = geodetic_from_local(np.zeros(n), north, (50.0, 4.0))
    utc = np.datetime64("2024-05-01T09:00:00.000") + np.round(t * 1000).astype("timedelta64[ms]")
    text = format_flysight(
        utc,
        lat,
        lon,
        altitude + rng.normal(0, 3 * noise, n),
        vh + rng.normal(0, noise, n),
        np.zeros(n) + rng.normal(0, noise, n),
        vd + rng.normal(0, noise, n),
        np.full(n, 2.0),
        np.full(n, 3.0),
        np.full(n, 0.3),
        np.full(n, 12),
    )
    return text, float(altitude[-1])


def const(v):
    return lambda tau: np.full_like(tau, v)


def freefall(v0=0.0, vt=55.0):
    """Vertical speed of a fall from `v0` down with quadratic drag, terminal speed `vt`: the closed form."""
    a0 = np.arctanh(v0 / vt)
    return lambda tau: vt * np.tanh(a0 + G * tau / vt)


def opening(v_start, v_canopy=6.0, time_constant=1.2):
    return lambda tau: v_canopy + (v_start - v_canopy) * np.exp(-tau / time_constant)


def decaying(v0, time_constant=5.0, v_end=0.0):
    return lambda tau: v_end + (v0 - v_end) * np.exp(-tau / time_constant)


def log_of(tmp_path, pieces, **kw):
    """The track of the `pieces`, and the true altitude at its end (the ground after a landing)."""
    path = tmp_path / "log.csv"
    text, end = profile(pieces, **kw)
    path.write_text(text, encoding="utf-8")
    return read_track(path), end


def standard_jump(
    before, *, freefall_time=50.0, canopy_time=None, ground=30.0, exit_altitude=4000.0, after=30.0, v0=0.0
):
    """`before` (pieces up to the exit) then a free fall from vertical speed `v0`, an opening, a canopy descent to the ground, a stop."""
    ff = freefall(v0)
    v_deploy = float(ff(np.array(freefall_time)))
    fall = sum(float(ff(np.array(x))) * STEP for x in np.arange(0, freefall_time - 1e-9, STEP))
    open_drop = sum(float(opening(v_deploy)(np.array(x))) * STEP for x in np.arange(0, 8.0 - 1e-9, STEP))
    left = exit_altitude - fall - open_drop - ground
    if canopy_time is None:
        canopy_time = left / 6.0
    return [
        *before,
        (freefall_time, ff, decaying(40.0, 5.0, 3.0)),
        (8.0, opening(v_deploy), const(10.0)),
        (canopy_time, const(6.0), const(10.0)),
        (after, const(0.0), const(0.0)),
    ]


def climb_to(altitude, ground=30.0, rate=5.0, speed=45.0):
    return [(60.0, const(0.0), const(0.0)), ((altitude - ground) / rate, const(-rate), const(speed))]


def test_exit_deploy_and_landing_of_a_standard_jump(tmp_path):
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    track, end = log_of(tmp_path, standard_jump(before))
    p = find_phases(track)
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)
    assert p.deploy.t == pytest.approx(exit_t + 50.0, abs=0.5)
    assert p.freefall_time == pytest.approx(50.0, abs=1.0)
    assert p.exit.height == pytest.approx(3970.0, abs=3.0)
    assert p.ground_elevation == pytest.approx(end, abs=0.5)
    assert p.ground_source == "landing"
    assert p.canopy_descent_rate == pytest.approx(6.0, abs=0.1)
    assert p.peak_vertical_speed.vertical_speed == pytest.approx(float(freefall()(np.array(50.0))), abs=0.4)
    assert p.landing is not None


@pytest.mark.parametrize("rate", [5.0, -8.0])
def test_exit_from_a_climbing_or_descending_aircraft(tmp_path, rate):
    """Jumpers leave while the aircraft still climbs at 5 m/s, or descends at 8 m/s (pushed over at 0.15 g)."""
    change = lambda tau: -5.0 + np.minimum(1.5 * tau, 5.0 - rate)  # noqa: E731
    before = [*climb_to(4000.0), (20.0, change, const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 20.0
    track, end = log_of(tmp_path, standard_jump(before, v0=-rate))
    p = find_phases(track)
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)


def test_a_steep_aircraft_descent_is_not_a_jump(tmp_path):
    """The aircraft dives to 20 m/s at 0.15 g and flies down for a minute before the jump."""
    dive = lambda tau: np.minimum(1.5 * tau, 20.0)  # noqa: E731
    before = [*climb_to(4000.0), (60.0, dive, const(60.0)), (10.0, const(0.0), const(40.0))]
    drop = sum(float(dive(np.array(x))) * STEP for x in np.arange(0, 60.0 - 1e-9, STEP))
    exit_t = 60.0 + 3970.0 / 5.0 + 70.0
    track, end = log_of(tmp_path, standard_jump(before, exit_altitude=4000.0 - drop))
    p = find_phases(track)
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)


def test_a_flight_with_a_steep_descent_and_no_jump(tmp_path):
    dive = lambda tau: np.minimum(1.5 * tau, 20.0)  # noqa: E731
    pieces = [*climb_to(4000.0), (150.0, dive, const(60.0)), (60.0, const(0.0), const(0.0))]
    track, end = log_of(tmp_path, pieces)
    with pytest.raises(NoJumpError, match="no jump found"):
        find_phases(track)


def test_a_receiver_glitch_in_the_aircraft_is_not_an_exit(tmp_path):
    """A 12-m/s spike of the vertical speed for a second, back at once."""
    glitch = lambda tau: np.where((tau > 5.0) & (tau < 6.0), 12.0, 0.0)  # noqa: E731
    before = [*climb_to(4000.0), (30.0, glitch, const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    track, end = log_of(tmp_path, standard_jump(before))
    assert find_phases(track).exit.t == pytest.approx(exit_t, abs=0.5)


def test_hop_and_pop(tmp_path):
    """Four seconds of free fall from 1500 m."""
    before = [*climb_to(1500.0), (20.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 1470.0 / 5.0 + 20.0
    track, end = log_of(tmp_path, standard_jump(before, freefall_time=4.0, exit_altitude=1500.0))
    p = find_phases(track)
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)
    assert p.deploy.t == pytest.approx(exit_t + 4.0, abs=0.5)
    assert p.landing is not None


def test_a_swoop_is_not_a_second_free_fall(tmp_path):
    """A turn to 25 m/s of descent rate 12 s above the ground, planing out before the landing."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = standard_jump(before)
    swoop = lambda tau: 6.0 + 19.0 * np.exp(-0.5 * ((tau - 6.0) / 1.5) ** 2)  # noqa: E731
    drop = sum(float(swoop(np.array(x))) * STEP for x in np.arange(0, 12.0 - 1e-9, STEP))
    canopy = pieces[-2]
    pieces[-2] = (canopy[0] - drop / 6.0, canopy[1], canopy[2])
    pieces.insert(-1, (12.0, swoop, const(20.0)))
    track, end = log_of(tmp_path, pieces)
    p = find_phases(track)
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)
    assert p.deploy.t == pytest.approx(exit_t + 50.0, abs=0.5)
    assert p.landing is not None
    assert p.landing.altitude == pytest.approx(end, abs=1.0)
    assert p.canopy_descent_rate == pytest.approx(6.0, abs=0.3)


def test_recording_that_ends_in_the_air(tmp_path):
    """The log stops under the canopy: no landing, the ground from the take-off."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = standard_jump(before)[:-2]
    pieces.append((60.0, const(6.0), const(10.0)))
    track, end = log_of(tmp_path, pieces)
    p = find_phases(track)
    assert p.landing is None
    assert p.ground_source == "take-off"
    assert p.ground_elevation == pytest.approx(30.0, abs=0.5)


def test_recording_of_a_base_jump_that_ends_in_the_air(tmp_path):
    """A BASE jump cut under the canopy: the rest before its exit is the cliff's top, not the ground below."""
    cliff = 1000.0
    before = [(60.0, const(0.0), const(0.0))]  # standing at the edge
    pieces = standard_jump(before, freefall_time=15.0, exit_altitude=cliff, ground=0.0)[:-2]
    pieces.append((40.0, const(6.0), const(10.0)))
    track, end = log_of(tmp_path, pieces, ground=cliff)
    p = find_phases(track)
    assert p.landing is None
    assert p.ground_elevation is None
    assert p.deploy.height is None


def test_recording_of_a_hike_up_and_a_jump_cut_in_the_air_has_no_ground(tmp_path):
    """A rest at a trailhead 500 m up, a hike of 500 m more, a jump cut under the canopy 85 m below the trailhead."""
    hike = [(60.0, const(0.0), const(0.0)), (500.0 / 0.3, const(-0.3), const(1.0)), (60.0, const(0.0), const(0.0))]
    pieces = standard_jump(hike, freefall_time=15.0, exit_altitude=1000.0, ground=0.0)[:-2]
    pieces.append((40.0, const(6.0), const(10.0)))
    track, end = log_of(tmp_path, pieces, ground=500.0)
    assert end < 500.0 - 25.0  # the log goes on below its first rest
    p = find_phases(track)
    assert p.landing is None
    assert p.ground_elevation is None


def test_recording_that_ends_in_free_fall(tmp_path):
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = [*before, (30.0, freefall(), const(10.0))]
    track, end = log_of(tmp_path, pieces)
    with pytest.raises(NoJumpError, match="never shows canopy flight"):
        find_phases(track)


def test_no_jump_at_all(tmp_path):
    track, end = log_of(tmp_path, [(120.0, const(0.0), const(0.0))])
    with pytest.raises(NoJumpError, match="no jump found"):
        find_phases(track)


def test_smoothed_derivative_of_a_parabola():
    """A straight-line fit over a symmetric window gives a parabola's slope at its centre exactly."""
    t = np.arange(0.0, 10.0, 0.2)
    slope = smoothed_derivative(t, 3.0 * t**2 - t, 0.5)
    inside = (t > 0.6) & (t < 9.2)
    np.testing.assert_allclose(slope[inside], 6.0 * t[inside] - 1.0, atol=1e-9)


def without(text: str, *spans: tuple[float, float]) -> str:
    """A log's text (from :func:`profile`) without its rows timed within any of `spans` [s from its start]."""
    lines = text.splitlines()
    start = np.datetime64("2024-05-01T09:00:00.000")
    stamps = np.array([line.split(",", 1)[0].rstrip("Z") for line in lines[2:]], dtype="datetime64[ms]")
    t = (stamps - start) / np.timedelta64(1, "s")
    inside = np.zeros(t.size, dtype=bool)
    for a, b in spans:
        inside |= (t >= a) & (t <= b)
    return "\n".join([*lines[:2], *(line for line, cut in zip(lines[2:], inside, strict=True) if not cut)]) + "\n"


def test_a_deploy_in_a_gap_followed_by_a_few_canopy_fixes_and_another_gap_is_in_the_first_gap(tmp_path):
    """A 10-s gap over the deploy, four canopy fixes (0.6 s), then a 17-s gap: the deploy is in the first gap."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    text, _ = profile(standard_jump(before))
    # the deploy at exit_t + 50; the opening, relaxing over 1.2 s, is over when the first gap ends
    first, second = (exit_t + 46.1, exit_t + 55.9), (exit_t + 56.7, exit_t + 73.9)
    path = tmp_path / "log.csv"
    path.write_text(without(text, first, second), encoding="utf-8")
    deploy = find_phases(read_track(path)).deploy
    assert deploy.status == "in_gap"
    assert deploy.earliest == pytest.approx(exit_t + 46.0, abs=1e-6)
    assert deploy.latest == pytest.approx(exit_t + 56.0, abs=1e-6)


def test_a_peak_speed_beside_a_gap_in_the_free_fall_is_the_most_the_fixes_saw(tmp_path):
    """The fall peaks 20 s after the exit, then slows (thicker air); a gap from 15 to 25 s hides the peak."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    ff = freefall()
    top = float(ff(np.array(20.0)))
    pieces = standard_jump(before, freefall_time=20.0, exit_altitude=4000.0)
    slowing = decaying(top, 10.0, top - 6.0)
    pieces.insert(4, (25.0, slowing, const(10.0)))  # after the 20-s fall, before the opening
    pieces[5] = (8.0, opening(float(slowing(np.array(25.0)))), const(10.0))
    text, _ = profile(pieces, noise=0.0)
    path = tmp_path / "log.csv"
    gap = (exit_t + 15.1, exit_t + 24.9)
    path.write_text(without(text, gap), encoding="utf-8")
    peak = find_phases(read_track(path)).peak_vertical_speed
    assert peak.status == "at_gap"
    assert peak.vertical_speed == pytest.approx(float(ff(np.array(15.0))), abs=0.05)  # the gap's first edge
    assert peak.vertical_speed < top  # the true peak is in the gap
    assert peak.earliest == pytest.approx(exit_t + 15.0, abs=1e-6)
    assert peak.latest == pytest.approx(exit_t + 25.0, abs=1e-6)
    path.write_text(text, encoding="utf-8")  # the whole log sees it
    whole = find_phases(read_track(path)).peak_vertical_speed
    assert whole.status == "observed"
    assert whole.vertical_speed == pytest.approx(top, abs=0.05)


def test_a_deploy_in_a_long_gap_with_the_opening_under_way_after_it_is_in_the_gap(tmp_path):
    """A slow opening (3-s time constant) begun 1.5 s before the end of a 10.5-s gap.

    Averaged over the gap the speed falls by less than the deceleration threshold per second (19 m/s over
    10.5 s), but the fixes after it are still slowing at 10 m/s²: the opening began in the gap, and no fix
    saw its first 1.5 s, where its peak is.
    """
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    ff = freefall()
    v_deploy = float(ff(np.array(50.0)))
    pieces = [
        *before,
        (50.0, ff, decaying(40.0, 5.0, 3.0)),
        (15.0, opening(v_deploy, time_constant=3.0), const(10.0)),
        (400.0, const(6.0), const(10.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t + 41.1, exit_t + 51.3)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.deploy.status == "in_gap"
    assert p.deploy.earliest == pytest.approx(exit_t + 41.0, abs=1e-6)
    assert p.deploy.latest == pytest.approx(exit_t + 51.4, abs=1e-6)
    assert p.opening.unseen == pytest.approx(p.deploy.latest - p.deploy.t, abs=1e-6)
    from paratrooper.cli.track import phase_table

    line = next(x for x in phase_table(p) if x.startswith("opening"))
    # not "at least": measured, J3 with a 15-s gap over its deploy said "at least 2.91 g", the whole log 2.57 g
    assert (
        f", {p.opening.unseen:.1f} s of it in recording gaps), peak load (drag over weight) {p.opening.peak_drag_g:.2f} g from"
        in line
    )
    assert line.endswith(" g from the track (the fixes seen; the peak may be in a gap)")


def test_an_opening_all_seen_has_no_unseen_time(tmp_path):
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    track, _ = log_of(tmp_path, standard_jump(before))
    assert find_phases(track).opening.unseen == 0.0


def swoop(tau):
    """A turn to land: the sink from a canopy's 6 m/s to 22 m/s over 3 s, held 4 s, back to 6 m/s over 2 s."""
    return np.interp(tau, [0.0, 3.0, 7.0, 9.0], [6.0, 22.0, 22.0, 6.0])


def canopy_start(then=()):
    """A log switched on under an open canopy 400 m up: canopy flight, a swoop, the landing, then `then`."""
    pieces = [
        (50.0, const(6.0), const(10.0)),
        (9.0, swoop, lambda tau: np.interp(tau, [0.0, 3.0, 7.0, 9.0], [10.0, 21.0, 21.0, 10.0])),
        (4.0, const(6.0), const(8.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    drop = 50.0 * 6.0 + sum(float(swoop(np.array(x))) * STEP for x in np.arange(0, 9.0 - 1e-9, STEP)) + 4.0 * 6.0
    return [*pieces, *then], 30.0 + drop


def test_a_log_begun_under_an_open_canopy_holds_no_jump(tmp_path):
    pieces, top = canopy_start()
    track, _ = log_of(tmp_path, pieces, start_altitude=top)
    with pytest.raises(NoJumpError, match=r"^the log begins under an open canopy .*: its exit and opening are before"):
        find_phases(track)


def test_a_jump_after_a_log_begun_under_an_open_canopy_is_found(tmp_path):
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces, top = canopy_start(standard_jump(before))
    track, _ = log_of(tmp_path, pieces, start_altitude=top)
    exit_t = 50.0 + 9.0 + 4.0 + 30.0 + 60.0 + 3970.0 / 5.0 + 30.0
    assert find_phases(track).exit.t == pytest.approx(exit_t, abs=0.5)


def altitude_only(text: str) -> str:
    """A log's text (from :func:`profile`) as a plain ``time,alt`` CSV: no velocities, as a GPX export has none."""
    rows = [line.split(",") for line in text.splitlines()[2:]]
    return "time,alt\n" + "".join(f"{r[0]},{r[3]}\n" for r in rows)


def test_a_fall_in_a_climb_that_climbs_on_is_no_jump_and_the_jump_after_it_is_found(tmp_path):
    """A 4-s dip at 10 m/s in the climb (a glitch of the altitude, as J6's at 1650 m), then 2 km more of climb.

    Read from the altitude alone, the dip passes the exit tests, and its "free fall" ran to the real deploy
    1000 s later, below it: an exit found 1100 s early. A fall never climbs above its exit by more than its
    speed there can carry it.
    """
    climb = [
        (60.0, const(0.0), const(0.0)),
        (1970.0 / 5.0, const(-5.0), const(45.0)),
        (4.0, const(10.0), const(45.0)),
        (2040.0 / 5.0, const(-5.0), const(45.0)),
        (30.0, const(0.0), const(40.0)),
    ]
    exit_t = 60.0 + 1970.0 / 5.0 + 4.0 + 2040.0 / 5.0 + 30.0
    text, _ = profile(standard_jump(climb))
    path = tmp_path / "alt.csv"
    path.write_text(altitude_only(text), encoding="utf-8")
    assert find_phases(read_track(path)).exit.t == pytest.approx(exit_t, abs=1.0)


def test_a_1_hz_logs_spacing_is_no_recording_gap(tmp_path):
    # every 1-s step counted as a gap: each boundary "in a recording gap", the landing 7.4 s late on J3
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    text, _ = profile(standard_jump(before))
    lines = text.splitlines()
    path = tmp_path / "1hz.csv"
    path.write_text("\n".join(lines[:2] + lines[2::5]) + "\n", encoding="utf-8")
    p = find_phases(read_track(path))
    assert (p.exit.status, p.deploy.status, p.opening.unseen) == ("observed", "observed", 0.0)
    # one fix's spacing from the truth
    assert p.deploy.t == pytest.approx(exit_t + 50.0, abs=1.0)


def test_a_recording_gap_soon_after_touchdown_leaves_the_landing_before_it(tmp_path):
    """Touchdown, 5 s of walking off (1.5 m/s), a 400-s pause of the log, then rest: the landing is the touchdown.

    The walk is no lasting stop, and the first one was after the gap: the landing 400 s late, 17 m high on J3.
    """
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = standard_jump(before)
    *flight, _rest = pieces
    touchdown = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in flight)  # as profile lays them
    pieces = [*flight, (5.0, const(0.0), const(1.5)), (500.0, const(0.0), const(0.0))]
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (touchdown + 5.1, touchdown + 405.0)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.landing.t == pytest.approx(touchdown, abs=0.5)
    assert p.landing.status == "observed"


def hop_and_pop():
    """A hop and pop from 1800 m: 4 s of fall, an opening, a 12-s spiral under the canopy 50 s later, the landing."""
    ff = freefall()
    v_deploy = float(ff(np.array(4.0)))
    spiral = lambda tau: np.interp(tau, [0.0, 3.0, 9.0, 12.0], [6.0, 25.0, 25.0, 6.0])  # noqa: E731
    pieces = [
        *climb_to(1800.0),
        (30.0, const(0.0), const(40.0)),
        (4.0, ff, decaying(40.0, 5.0, 3.0)),
        (8.0, opening(v_deploy), const(10.0)),
        (50.0, const(6.0), const(10.0)),
        (12.0, spiral, const(20.0)),
        (150.0, const(6.0), const(10.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    return pieces, 60.0 + 1770.0 / 5.0 + 30.0


def test_a_hop_and_pop_with_a_gap_over_its_opening_is_found_from_its_fall_before_the_gap(tmp_path):
    # the fall could not hold its rise for EXIT_HOLD before the gap, and the spiral 50 s later was the "exit"
    pieces, exit_t = hop_and_pop()
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t + 2.1, exit_t + 6.3)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)
    assert p.deploy.status == "in_gap"


def test_a_spiral_under_the_canopy_is_no_exit(tmp_path):
    # the hop and pop's exit and opening both in one 10-s gap: no jump is seen, and none is made of the spiral
    pieces, exit_t = hop_and_pop()
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t - 1.9, exit_t + 8.1)), encoding="utf-8")
    with pytest.raises(NoJumpError, match="^the recording gap from t = .* holds a whole free fall") as found:
        find_phases(read_track(path))
    assert "spiral" not in str(found.value)


def test_a_gap_over_a_whole_free_fall_is_named_and_a_later_jump_still_found(tmp_path):
    # the whole free fall of a real log in a 72-s gap was "a free fall at t = 1562.8 s" (the landing's swoop)
    # that "never shows canopy flight"; the gap is now named, and the log's next jump is found after its landing
    pieces, exit_t = hop_and_pop()
    landed = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in pieces)  # as profile lays them
    second = standard_jump([*climb_to(4000.0), (30.0, const(0.0), const(40.0))])
    second_exit = landed + 60.0 + 3970.0 / 5.0 + 30.0
    text, _ = profile([*pieces, *second])
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t - 1.9, exit_t + 8.1)), encoding="utf-8")
    track = read_track(path)
    jumps = find_jumps(track)
    assert len(jumps) == 1
    assert jumps[0].exit.t == pytest.approx(second_exit, abs=0.5)
    alone = tmp_path / "alone.csv"
    alone.write_text(without(profile(pieces)[0], (exit_t - 1.9, exit_t + 8.1)), encoding="utf-8")
    with pytest.raises(NoJumpError) as found:
        find_phases(read_track(alone))
    assert str(found.value).startswith(f"the recording gap from t = {exit_t - 2.0:.1f} s to ")


def test_an_exit_in_a_long_gap_that_ends_just_before_the_deploy_is_placed_by_the_altitude_lost(tmp_path):
    # measured before (J3 cut from 1 s before its exit to 0.4 s before its deploy, a 57.8-s gap): the exit at
    # 1430.1 s and 1795 m, from the speed after the gap, instead of about 1387 s at 4100 m; a fall from the
    # gap's start lost 8 m less than the log, its terminal speed read from the last 0.4 s before the deploy
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0

    def thinning(tau):  # the terminal speed falls as the air thickens, 62 m/s high up to 53 m/s at the deploy
        return 62.0 * np.tanh(9.81 * tau / 62.0) * (1.0 - 0.003 * tau)

    pieces = [
        *before,
        (50.0, thinning, const(40.0)),
        (8.0, opening(float(thinning(np.array(50.0)))), const(10.0)),
        (200.0, const(6.0), const(10.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t - 1.0, exit_t + 49.6)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.exit.status == "in_gap"
    # the fall from the gap's start at the speed after the gap loses less than the log: the exit is placed
    # there, 1 s before the true one (the gap starts 1 s before it), not 36 s after it
    assert p.exit.t == pytest.approx(exit_t, abs=1.5)


def test_an_aircraft_levelling_off_before_a_gap_is_no_exit_seen_before_it(tmp_path):
    # J6 with 31 s cut from 26 s before its exit: the aircraft pushed over from a 7.5-m/s climb to level at
    # 0.5 g in the 1.5 s before the gap, which read as a fall begun there; the exit was put at the last fix
    # before the gap, "observed", 26 s early (free fall 91 s against 65 s)
    def pushover(tau):
        return np.minimum(-7.5 + 5.0 * tau, 0.0)

    before = [*climb_to(3800.0), (20.0, const(-7.5), const(40.0)), (1.5, pushover, const(40.0))]
    before.append((26.0, const(0.0), const(40.0)))
    pushed = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in before[:-1])
    exit_t = pushed + 26.0
    exit_altitude = 3800.0 + 7.5 * 20.0 + 7.5 * 1.5 / 2.0
    text, _ = profile(standard_jump(before, exit_altitude=exit_altitude))
    path = tmp_path / "log.csv"
    path.write_text(without(text, (pushed + 0.1, exit_t + 5.0)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.exit.status == "in_gap"
    assert p.exit.t == pytest.approx(exit_t, abs=1.0)


def test_an_exit_in_a_long_gap_over_which_the_aircraft_climbed_is_at_the_altitude_after_it(tmp_path):
    # Skyderby's labelled log 2154: the aircraft's 7.8 m/s descent before a 685-s gap, held across it, put the
    # exit at -2763 m, after the aircraft had climbed to 6199 m; the "fall" then climbed, and no jump was found
    before = [*climb_to(2600.0), (5.0, const(7.8), const(40.0)), (680.0, const(-5.3), const(40.0))]
    exit_t = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in before)
    exit_altitude = 2600.0 - 7.8 * 5.0 + 5.3 * 680.0
    text, _ = profile(standard_jump(before, exit_altitude=exit_altitude))
    path = tmp_path / "log.csv"
    # the gap ends 20 s into the fall, near its terminal speed, which then bounds the exit but does not time it
    path.write_text(without(text, (exit_t - 680.0, exit_t + 20.0)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.exit.status == "in_gap"
    # no higher than the exit, no lower than 20 s of fall at 1 g below it
    assert exit_altitude - 0.5 * 9.81 * 20.0**2 <= p.exit.altitude <= exit_altitude + 10.0


@pytest.mark.parametrize(
    ("first", "second"),
    [((1.7, 6.7), (6.9, 11.9)), ((1.7, 4.7), (4.9, 7.9)), ((0.1, 3.1), (3.3, 6.3)), ((0.1, 5.1), (5.3, 10.3))],
    ids=["5-s gaps from 1.7 s", "3-s gaps from 1.7 s", "3-s gaps from the exit", "5-s gaps from the exit"],
)
def test_one_fix_between_two_gaps_after_the_exit_keeps_the_exit_seen(tmp_path, first, second):
    # two receiver dropouts just after the exit and one fix between them (J3 so cut): measured before, no jump
    # found, or the exit put in the second gap 5 s late and 109 m low; the fix alone held nothing for 2.5 s
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    exit_t = 60.0 + 3970.0 / 5.0 + 30.0
    text, _ = profile(standard_jump(before))
    path = tmp_path / "log.csv"
    spans = [(exit_t + a, exit_t + b) for a, b in (first, second)]
    path.write_text(without(text, *spans), encoding="utf-8")
    p = find_phases(read_track(path))
    # the exit is seen (or begins the first gap): within the first gap's start of the truth
    assert p.exit.t == pytest.approx(exit_t, abs=0.5)
    assert p.deploy.t == pytest.approx(exit_t + 50.0, abs=0.5)


def test_a_window_of_one_fix_has_no_slope(tmp_path):
    # measured before: a fix alone between two 5-s gaps had a latitude rate of 0.0765 deg/s (8490 m/s) from the
    # running sums' round-off, and a false "positions ... not what their columns say" note followed
    from paratrooper.logs.signals import window_slope

    t = np.array([1380.0, 1380.2, 1380.4, 1392.8, 1398.0, 1398.2, 1398.4])
    lat = 47.123456 + 1e-5 * (t - t[0])
    slope = window_slope(t, lat, 0.5, 0.5)
    assert slope[3] == 0.0
    np.testing.assert_allclose(slope[[0, 1, 2, 4, 5, 6]], 1e-5, rtol=1e-6)


def jump_log(tmp_path, *spans, pieces=None):
    """The standard jump's log (its exit at `EXIT_T`, deploy 50 s later) with the rows in `spans` cut out."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    text, _ = profile(standard_jump(before) if pieces is None else pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, *spans), encoding="utf-8")
    return find_phases(read_track(path))


EXIT_T = 60.0 + 3970.0 / 5.0 + 30.0
DEPLOY_T = EXIT_T + 50.0


@pytest.mark.parametrize("length", [5.0, 13.0, 34.0])
def test_an_opening_seen_up_to_a_long_gap_has_its_deploy_seen(tmp_path, length):
    # the fixes slow down for 1 s before a gap, canopy flight after it: measured before, the "deploy" was a
    # fix under the canopy after the gap, 21-39 s late as observed (J3, 24-08-10, J6 and a hop and pop so cut)
    p = jump_log(tmp_path, (DEPLOY_T + 1.1, DEPLOY_T + 1.1 + length))
    assert p.deploy.status == "observed"
    assert p.deploy.t == pytest.approx(DEPLOY_T, abs=0.5)


def slow_opening():
    """The standard jump with an opening that relaxes over 3 s, its horizontal speed from 10 to 6 m/s."""
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    ff = freefall()
    return [
        *before,
        (50.0, ff, decaying(40.0, 5.0, 3.0)),
        (15.0, opening(float(ff(np.array(50.0))), time_constant=3.0), decaying(10.0, 3.0, 6.0)),
        (400.0, const(6.0), const(6.0)),
        (30.0, const(0.0), const(0.0)),
    ]


def test_an_opening_seen_then_one_fix_between_two_gaps_has_its_deploy_seen(tmp_path):
    # 24-08-10 with its first 1.7 s of opening seen, a 2-s gap, one fix, a 3-s gap: measured before, the fix alone had
    # no slope of its own, was taken as not yet slowing, and the deploy was put in the second gap, 4-8 s late
    p = jump_log(tmp_path, (DEPLOY_T + 1.1, DEPLOY_T + 2.9), (DEPLOY_T + 3.1, DEPLOY_T + 6.1), pieces=slow_opening())
    assert p.deploy.status == "observed"
    assert p.deploy.t == pytest.approx(DEPLOY_T, abs=0.5)


def test_a_fix_under_the_canopy_between_two_gaps_puts_the_deploy_in_the_first(tmp_path):
    # 24-08-10 cut so: the fix between the gaps at 15 m/s down (45 in the free fall); measured before, the deploy
    # was put in the second gap, 8 s late and 215 m low, its bounds not holding the truth
    # the fix between the gaps at 22 m/s down, 24 m/s in all, and the speed falling by 9 m/s more across the
    # second gap, at 2.8 m/s²: the canopy pitching to its trim, as 24-08-10's fell from 25 to 14 m/s
    first, second = (DEPLOY_T + 0.1, DEPLOY_T + 3.3), (DEPLOY_T + 3.5, DEPLOY_T + 6.5)
    p = jump_log(tmp_path, first, second, pieces=slow_opening())
    assert p.deploy.status == "in_gap"
    assert p.deploy.earliest == pytest.approx(DEPLOY_T, abs=1e-6)
    assert p.deploy.latest == pytest.approx(DEPLOY_T + 3.4, abs=1e-6)


@pytest.mark.parametrize(("before", "after"), [(2.0, 0.4), (0.6, 0.8), (1.8, 1.2)])
def test_a_deploy_in_a_short_gap_is_in_it_not_observed_at_its_start(tmp_path, before, after):
    # J3 with 2.4 s cut from 2 s before its deploy: measured before, the deploy was put at the gap's start,
    # 2 s early and 105 m high, as observed
    p = jump_log(tmp_path, (DEPLOY_T - before + 0.1, DEPLOY_T + after - 0.1))
    assert p.deploy.status == "in_gap"
    assert p.deploy.latest == pytest.approx(DEPLOY_T + after, abs=1e-6)
    # the altitude lost across the gap places it. The rule's opening is a linear fall of the speed over 3 s, which
    # loses (v_f - v_c)·T/2 less than the free fall would; the log's relaxes over τ = 1.2 s and loses (v_f - v_c)·τ
    # less: the deploy found is T/2 - τ = 0.3 s early for an opening that ends in the gap, up to 0.36 s measured for
    # one that goes on after it, never late
    assert p.deploy.t >= DEPLOY_T - 0.4
    assert p.deploy.t <= DEPLOY_T


@pytest.mark.parametrize(("before", "after"), [(2.0, 0.4), (0.6, 0.8), (1.8, 1.2)])
def test_a_deploy_in_a_short_gap_is_bounded_from_the_gaps_start_or_the_slowing_before_it(tmp_path, before, after):
    # the speed's noise (0.1 m/s a fix) falls across a fix or two before the gap: the deploy may be in a slowing
    # that ends at the gap, from the fix before it (tests/test_deploy_before_gap.py), never more than 2 s back
    p = jump_log(tmp_path, (DEPLOY_T - before + 0.1, DEPLOY_T + after - 0.1))
    assert DEPLOY_T - before - 2.0 - STEP - 1e-6 <= p.deploy.earliest <= DEPLOY_T - before + 1e-6


@pytest.mark.parametrize("length", [2.2, 13.0, 34.0])
def test_a_gap_from_touchdown_leaves_the_landing_before_it(tmp_path, length):
    # J3 with its rows from touchdown cut out: measured before, the landing was the first fix after the gap,
    # 2.6-35 s late, as observed
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = standard_jump(before, after=60.0)
    touchdown = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in pieces[:-1])
    p = jump_log(tmp_path, (touchdown + 0.1, touchdown + length), pieces=pieces)
    assert p.landing.status == "observed"
    assert p.landing.t == pytest.approx(touchdown, abs=0.5)


@pytest.mark.parametrize("length", [4.0, 13.0, 21.0])
def test_a_hop_and_pops_deploy_in_a_gap_from_2_s_after_its_exit_is_inside_it(tmp_path, length):
    # the 18 m/s of 2 s into the fall held across the gap lost too little before any deploy: measured before,
    # the deploy was put at the gap's end (832.0 s on the hop and pop so cut), 8 s late over a 13-s gap
    pieces, exit_t = hop_and_pop()
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t + 2.1, exit_t + 2.1 + length)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.deploy.status == "in_gap"
    assert p.deploy.latest - p.deploy.t > 0.5
    # the fall toward a belly flyer's 55 m/s, as the log's; the opening's shape puts it T/2 - τ = 0.3 s early
    # (test_a_deploy_in_a_short_gap_is_in_it_not_observed_at_its_start)
    assert p.deploy.t >= exit_t + 4.0 - 0.4
    assert p.deploy.t <= exit_t + 4.0


def test_a_log_ended_while_sliding_out_of_a_swoop_has_its_landing(tmp_path):
    # touchdown at 14 m/s over the ground, the log switched off 6 s later, 3 s still: measured before, "landing not
    # recorded" (J4 thinned to 1 Hz, at rest vertically for its last 7 s)
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    *flight, _rest = standard_jump(before)
    touchdown = sum(np.arange(0.0, p[0] - 1e-9, STEP).size * STEP for p in flight)
    p = jump_log(tmp_path, pieces=[*flight, (6.0, const(0.0), decaying(14.0, 1.5, 0.5))])
    assert p.landing is not None
    assert p.landing.t == pytest.approx(touchdown, abs=0.5)


def test_two_free_fall_fixes_between_two_gaps_leave_the_deploy_in_the_second(tmp_path):
    # 24-08-10 cut so: the two fixes between the gaps 0.5 m/s apart, their slope 2.4 m/s² of noise; measured before,
    # taken as an opening under way, and the deploy put at a canopy fix after the second gap, 6 s late, as observed.
    # Here the two differ by 0.8 m/s (a receiver's speed noise is 0.3-0.5 m/s a fix): a slope of 4 m/s²
    ff = freefall()
    wobble = lambda tau: 55.0 - 4.0 * tau  # noqa: E731
    before = [*climb_to(4000.0), (30.0, const(0.0), const(40.0))]
    pieces = [
        *before,
        (49.2, ff, decaying(40.0, 5.0, 3.0)),
        (0.8, wobble, const(3.0)),
        (8.0, opening(51.8), const(10.0)),
        (600.0, const(6.0), const(10.0)),
        (30.0, const(0.0), const(0.0)),
    ]
    p = jump_log(tmp_path, (DEPLOY_T - 8.9, DEPLOY_T - 0.9), (DEPLOY_T - 0.5, DEPLOY_T + 7.5), pieces=pieces)
    assert p.deploy.status == "in_gap"
    # from the first of the two fixes: the speed falls from it to the second (tests/test_deploy_before_gap.py)
    assert p.deploy.earliest == pytest.approx(DEPLOY_T - 0.8, abs=1e-6)
    assert p.deploy.latest == pytest.approx(DEPLOY_T + 7.6, abs=1e-6)


def test_a_hop_and_pops_deploy_in_a_gap_from_just_after_its_exit_is_in_it(tmp_path):
    # the hop and pop with a gap from 0.6 s after its exit: measured before, the speed falling as the drag took the
    # aircraft's away was taken for an opening under way, and the deploy put 0.2 s after the exit, as observed
    pieces, exit_t = hop_and_pop()
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t + 0.7, exit_t + 4.9)), encoding="utf-8")
    p = find_phases(read_track(path))
    assert p.deploy.status == "in_gap"
    assert p.deploy.earliest == pytest.approx(exit_t + 0.6, abs=1e-6)
    assert p.deploy.latest == pytest.approx(exit_t + 5.0, abs=1e-6)


def test_an_exit_across_a_gap_before_two_falling_fixes_and_another_gap_is_in_the_first(tmp_path):
    # 24-08-10 cut so: the two fixes between the gaps fall at 14-15 m/s; measured before, the exit was the aircraft's
    # last fix before the first gap, 3 s early, as observed
    # (here at 9.7 and 11.6 m/s: the first gap alone rises by less than the exit's 10 m/s)
    p = jump_log(tmp_path, (EXIT_T - 2.9, EXIT_T + 0.9), (EXIT_T + 1.3, EXIT_T + 5.5))
    assert p.exit.status == "in_gap"
    assert p.exit.earliest == pytest.approx(EXIT_T - 3.0, abs=1e-6)
    assert p.exit.latest == pytest.approx(EXIT_T + 1.0, abs=1e-6)


def test_a_gap_over_a_hop_and_pops_exit_and_opening_under_way_holds_no_jump(tmp_path):
    # the opening still slowing after the gap (27 to 17 m/s on the hop and pop so cut): measured before, the exit was
    # put at the end of the aircraft's level flight 4 s before the gap, as observed, and the deploy in the gap
    pieces, exit_t = hop_and_pop()
    # the canopy flying at 20 m/s: 26 m/s in all 1 s into the opening, when the gap ends, and slowing at 6 m/s²
    v_deploy = float(freefall()(np.array(4.0)))
    pieces[4] = (8.0, opening(v_deploy), const(20.0))
    text, _ = profile(pieces)
    path = tmp_path / "log.csv"
    path.write_text(without(text, (exit_t - 1.9, exit_t + 5.0)), encoding="utf-8")
    with pytest.raises(NoJumpError, match="holds a whole free fall, its exit and its opening"):
        find_phases(read_track(path))


def test_no_jump_and_a_fit_refused_are_value_errors():
    # measured before: plain Exceptions, which a caller catching ValueError (every other refusal of an input) missed
    from paratrooper.logs.fit import FitError

    assert issubclass(NoJumpError, ValueError)
    assert issubclass(FitError, ValueError)


@pytest.mark.parametrize("after", [0.2, 0.4])
def test_an_exit_just_before_a_gap_has_bounds_that_hold_it(tmp_path, after):
    # J3, 24-08-10, 4976 and #RWL with a gap from 0.1-1.0 s after their exit: measured before, the exit was put in
    # the gap with bounds from its start, though the fixes before it fell faster and faster
    p = jump_log(tmp_path, (EXIT_T + after + 0.1, EXIT_T + after + 2.1))
    assert p.exit.status == "in_gap"
    assert p.exit.earliest <= EXIT_T + 1e-6


def test_a_hop_and_pops_peak_vertical_speed_is_its_speed_at_the_deploy(tmp_path):
    # a 4-s free fall still speeds up when the canopy comes out: measured before, the peak stopped short of the
    # deploy and reported 29.8 m/s, the closed form's 33.7 at the canopy's start two fixes later (and the real
    # hop-and-pop log's 29.8 for the 31.2 its deploy's own fix reads)
    before = [*climb_to(1500.0), (30.0, const(0.0), const(40.0))]
    track, _ = log_of(tmp_path, standard_jump(before, freefall_time=4.0, exit_altitude=1500.0), noise=0.0)
    p = find_phases(track)
    assert p.peak_vertical_speed.vertical_speed == pytest.approx(float(freefall()(np.array(4.0))), abs=0.05)


def test_the_aircrafts_energy_sink_before_a_fix_is_never_below_what_an_aircraft_can_gain(tmp_path):
    """The sink's level before a fix is at least -AIRCRAFT_SINK_CHANGE: a lower one is its speed's noise.

    J6 thinned to 1 Hz, a poor fix dropped: its speed read 56, 65 and 75 m/s
    over the 3 s before a 2-s gap, a sink of -40 m/s, and the aircraft's
    15 m/s after the gap, slowing for the jump run, was taken for a body out
    of it (more than 10 m/s over the level before): the exit 7.7 s early.
    """
    import dataclasses

    from paratrooper.logs.phases import AIRCRAFT_SINK_CHANGE, _Signals, _sink_before

    track, _ = log_of(tmp_path, standard_jump(climb_to(4000.0)))
    signals = _Signals.of(track)
    i = int(np.searchsorted(signals.t, 500.0))
    for level, expected in ((-40.0, -AIRCRAFT_SINK_CHANGE), (-3.0, -3.0), (12.0, 12.0)):
        sink = np.full(signals.t.size, level)
        assert _sink_before(dataclasses.replace(signals, energy_sink=sink), i) == expected
