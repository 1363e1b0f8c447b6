"""Synthetic GPS logs of a jump simulated by the package, with GPS-like noise, in FlySight formats.

The truth is a whole jump from :func:`paratrooper.simulate` (exit, free fall
with a known drag area and wind, opening, canopy, landing) sampled at 5 Hz,
with a minute of level flight in the aircraft before it and half a minute at
rest on the ground after it. Independent Gaussian noise is added to every
channel, and the receiver's accuracy columns say how much.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from paratrooper import Jump, Numerics, simulate
from paratrooper.logs.tracks import GPS_EPOCH, SECONDS_PER_WEEK, format_flysight, geodetic_from_local
from tests.shared import computed_once

STEP = 0.2
REFERENCE = (50.85, 3.15)
START = np.datetime64("2024-08-03T10:00:00.000")

#: The jump of the synthetic logs: heading north, so that x is north and z is east.
TRUTH = Jump(
    name="synthetic",
    altitude=4000.0,
    aircraft_speed=40.0,
    mass=80.0,
    freefall_drag_area=0.55,
    drag_freefall=None,
    drag_open=None,
    canopy_diameter=7.0,
    canopy_cd=0.8,
    deploy_time=None,
    deploy_altitude=1200.0,
    fill_time=3.0,
    duration=math.inf,
    ground_elevation=100.0,
    atmosphere="isa",
    drag_law="vector",
    wind_x=3.0,
    wind_z=-5.0,
    numerics=Numerics(output_step=STEP),
)


#: :data:`TRUTH` simulated, stored (tests/data/README.md): a whole jump at 5-Hz output takes ten seconds to solve.
#: Made again by ``python -m tests.synthetic_tracks``; a slow test checks it against a fresh solve.
STORED = Path(__file__).parent / "data" / "synthetic-jump.npz"
#: The result's series the logs are made of (:func:`samples`).
SERIES = ("t", "x", "y", "z", "vx", "vy", "vz", "Fx", "Fy", "Fz")


def store_truth(result, path: Path = STORED) -> None:
    """Write the series and events of `result`, :data:`TRUTH` simulated, that :func:`synthetic_log` reads."""
    events = {
        "deploy_t": result.deploy.t,
        "fill_time": result.opening.fill_time,
        "peak_drag_g": result.opening.peak_drag_g,
        "landing_t": result.landing.t,
        "landing_vy": result.landing.vy,
    }
    series = {name: np.asarray(getattr(result, name)) for name in SERIES}
    np.savez_compressed(path, jump=repr(result.jump), **events, **series)


def stored_truth(path: Path = STORED) -> SimpleNamespace:
    """:data:`TRUTH` simulated, as :func:`store_truth` wrote it: the attributes of a result the logs use."""
    with np.load(path) as data:
        if str(data["jump"]) != repr(TRUTH):
            raise AssertionError(f"{path} is another jump's: make it again with python -m tests.synthetic_tracks")
        value = {
            name: data[name] for name in (*SERIES, "deploy_t", "fill_time", "peak_drag_g", "landing_t", "landing_vy")
        }
    return SimpleNamespace(
        jump=TRUTH,
        deploy=SimpleNamespace(t=float(value["deploy_t"])),
        opening=SimpleNamespace(fill_time=float(value["fill_time"]), peak_drag_g=float(value["peak_drag_g"])),
        landing=SimpleNamespace(t=float(value["landing_t"]), vy=float(value["landing_vy"])),
        **{name: value[name] for name in SERIES},
    )


@functools.lru_cache(maxsize=4)
def simulated(jump: Jump = TRUTH):
    """The simulated jump: :data:`TRUTH`'s stored, another computed once a run."""
    if jump == TRUTH:
        return stored_truth()
    return computed_once(f"simulate {jump!r}", lambda: simulate(jump))


@dataclass(frozen=True)
class Noise:
    """Standard deviations of the added noise: horizontal position per axis and altitude [m], velocity [m/s]."""

    position: float = 1.5
    altitude: float = 3.0
    velocity: float = 0.3


@dataclass(frozen=True)
class Synthetic:
    """A synthetic log's text and the truth behind it (times in the log's seconds)."""

    text: str
    exit_t: float
    deploy_t: float
    opening_end_t: float
    landing_t: float | None
    ground: float
    drag_area_per_mass: float
    wind_north: float
    wind_east: float
    canopy_descent_rate: float
    peak_drag_g: float
    truth: dict[str, np.ndarray] = field(repr=False)
    sensor: str | None = None


def samples(result) -> dict[str, np.ndarray]:
    """The simulated jump at the 5-Hz output times (the extra event samples dropped)."""
    t = np.asarray(result.t)
    on_grid = np.abs(t / STEP - np.round(t / STEP)) < 1e-6
    if result.landing is not None:
        on_grid &= t <= result.landing.t
    jump = result.jump
    weight = jump.jumper.mass * jump.gravity
    drag = np.sqrt(result.Fx**2 + (result.Fy + weight) ** 2 + result.Fz**2)
    return {
        "t": t[on_grid],
        "north": np.asarray(result.x)[on_grid],
        "east": np.asarray(result.z)[on_grid],
        "altitude": np.asarray(result.y)[on_grid],
        "vel_north": np.asarray(result.vx)[on_grid],
        "vel_east": np.asarray(result.vz)[on_grid],
        "vel_down": -np.asarray(result.vy)[on_grid],
        "g_load": (drag / (jump.jumper.mass * 9.80665))[on_grid],
    }


def synthetic_log(
    result=None,
    *,
    seed: int = 0,
    version: int = 1,
    before: float = 60.0,
    after: float = 30.0,
    noise: Noise = Noise(),
    end_height: float | None = None,
    sensor: bool = False,
) -> Synthetic:
    """A FlySight log of `result` (default the :data:`TRUTH` jump) with noise drawn from `seed`.

    Parameters
    ----------
    before, after : float
        Seconds of level flight before the exit and at rest after landing [s].
    end_height : float, optional
        End the recording in the air, at this height above the ground [m].
    sensor : bool
        Also write a FlySight 2 SENSOR.CSV with IMU samples of the specific force.
    """
    result = simulated() if result is None else result
    jump = result.jump
    s = samples(result)
    pre = np.arange(-before, 0.0 - 1e-9, STEP)
    pieces = {
        "t": pre,
        "north": jump.exit.speed * pre,
        "east": np.zeros_like(pre),
        "altitude": np.full_like(pre, jump.exit.altitude),
        "vel_north": np.full_like(pre, jump.exit.speed),
        "vel_east": np.zeros_like(pre),
        "vel_down": np.zeros_like(pre),
        "g_load": np.ones_like(pre),
    }
    landed = result.landing is not None and end_height is None
    post = np.arange(s["t"][-1] + STEP, s["t"][-1] + after, STEP) if landed else np.empty(0)
    rest = {
        "t": post,
        "north": np.full_like(post, s["north"][-1]),
        "east": np.full_like(post, s["east"][-1]),
        "altitude": np.full_like(post, jump.ground_elevation),
        "vel_north": np.zeros_like(post),
        "vel_east": np.zeros_like(post),
        "vel_down": np.zeros_like(post),
        "g_load": np.ones_like(post),
    }
    truth = {k: np.concatenate([pieces[k], s[k], rest[k]]) for k in s}
    if end_height is not None:
        keep = (truth["t"] <= 0) | (truth["altitude"] > jump.ground_elevation + end_height)
        truth = {k: v[keep] for k, v in truth.items()}
    rng = np.random.default_rng(seed)
    n = truth["t"].size
    measured = dict(truth)
    for name, sigma in (
        ("north", noise.position),
        ("east", noise.position),
        ("altitude", noise.altitude),
        ("vel_north", noise.velocity),
        ("vel_east", noise.velocity),
        ("vel_down", noise.velocity),
    ):
        measured[name] = truth[name] + rng.normal(0.0, sigma, n)
    lat, lon = geodetic_from_local(measured["east"], measured["north"], REFERENCE)
    utc = START + np.round((truth["t"] + before) * 1000).astype("timedelta64[ms]")
    text = format_flysight(
        utc,
        lat,
        lon,
        measured["altitude"],
        measured["vel_north"],
        measured["vel_east"],
        measured["vel_down"],
        np.full(n, noise.position * math.sqrt(2.0)),
        np.full(n, noise.altitude),
        np.full(n, noise.velocity * math.sqrt(3.0)),
        np.full(n, 12),
        version=version,
    )
    deploy = result.deploy.t + before
    fill = result.opening.fill_time if result.opening is not None else 0.0
    return Synthetic(
        text=text,
        exit_t=before,
        deploy_t=deploy,
        opening_end_t=deploy + fill,
        landing_t=result.landing.t + before if landed else None,
        ground=jump.ground_elevation,
        drag_area_per_mass=jump.flat["freefall_drag_area"] / jump.jumper.mass,
        wind_north=jump.flat["wind_x"],
        wind_east=jump.flat["wind_z"],
        canopy_descent_rate=-float(result.landing.vy) if result.landing is not None else float("nan"),
        peak_drag_g=result.opening.peak_drag_g if result.opening is not None else float("nan"),
        truth={**truth, "t": truth["t"] + before},
        sensor=_sensor_text(truth, utc) if sensor else None,
    )


#: Logger clock minus UTC seconds of the synthetic SENSOR.CSV [s]: any offset will do.
LOGGER_OFFSET = -1_722_650_000.0


def _sensor_text(truth: dict[str, np.ndarray], utc: np.ndarray) -> str:
    """A SENSOR.CSV with one IMU line per fix (the specific force along z) and a $TIME line a second."""
    seconds = utc.astype("datetime64[ms]").astype(np.int64) / 1000.0
    logger = seconds + LOGGER_OFFSET
    lines = [
        "$FLYS,1",
        "$COL,IMU,time,wx,wy,wz,ax,ay,az,temperature",
        "$UNIT,IMU,s,deg/s,deg/s,deg/s,g,g,g,deg C",
        "$COL,TIME,time,tow,week",
        "$UNIT,TIME,s,s,",
        "$DATA",
    ]
    for i, t in enumerate(logger):
        if i % 5 == 0:
            gps = seconds[i] - GPS_EPOCH
            week = math.floor(gps / SECONDS_PER_WEEK)
            lines.append(f"$TIME,{t:.3f},{gps - week * SECONDS_PER_WEEK:.3f},{week}")
        lines.append(f"$IMU,{t:.3f},0.0,0.0,0.0,0.0,0.0,{truth['g_load'][i]:.5f},20.0")
    return "\n".join(lines) + "\n"


# -- every kind of jump: a point mass with drag and lift ------------------------------------------------
#
# The logs above are the package's own simulation. Those below are written for the phases and the kind
# of a jump, with a model of their own: a point mass under gravity, drag along the air-relative velocity
# and lift perpendicular to it (a glide ratio L/D, banked by an angle to turn), in the ISA density,
# integrated by scipy's solve_ivp; the aircraft, the balloon, the cliff and the ground are given as
# motions. The body parameters are those of the physics, not of any log:
#
# * belly: C_D·S/m = 0.0070 m²/kg, a terminal speed of 55 m/s at 3 km (ρ = 0.91 kg/m³);
# * freefly (head-down): 0.0033 m²/kg, 81 m/s there;
# * tracking: 0.0060 m²/kg with L/D = 0.8;
# * wingsuit: 0.0032 m²/kg with L/D = 2.5: 50 m/s along a glide of 2.5, 19 m/s down;
# * tandem under its drogue: 0.0068 m²/kg;
# * a ram-air canopy: 0.040 m²/kg with L/D = 2.5: 13 m/s along its glide, 5 m/s down near the ground.


@dataclass(frozen=True)
class Body:
    """A flying body: drag area per unit mass C_D·S/m [m²/kg] and lift-to-drag ratio."""

    drag_area_per_mass: float
    lift_to_drag: float = 0.0


BODIES = {
    "belly": Body(0.0070),
    "freefly": Body(0.0033),
    "tracking": Body(0.0060, 0.8),
    "wingsuit": Body(0.0032, 2.5),
    "tandem": Body(0.0068),
}
CANOPY = Body(0.040, 2.5)
G = 9.80665


@dataclass(frozen=True)
class Leg:
    """A part of the motion: `duration` [s] of a given motion or of flight.

    ``kind`` is ``"motion"`` (``velocity(τ)`` gives north, east, down [m/s]: an aircraft, a walk, a
    rest), ``"fly"`` (the point mass with `body`, banked by ``bank(τ)`` [rad]), ``"open"`` (the body
    turning into the canopy over `duration`) or ``"land"`` (flying the canopy down to the ground, then
    at rest for `duration`).
    """

    kind: str
    duration: float
    velocity: object = None
    body: Body | None = None
    bank: object = None


#: How fast an aircraft changes its vertical speed [m/s²]: 0.15 g, a firm push-over or pull-up.
PITCH = 1.5


#: How fast an aircraft gains speed on its take-off run [m/s²].
TAKE_OFF = 3.0


def aircraft(duration, speed=40.0, rate=0.0, heading=0.0, turn=0.0, was=None, was_speed=None):
    """An aircraft's leg: ground `speed` [m/s] along `heading` [deg] turning at `turn` [deg/s], climbing at `rate` [m/s].

    `was` is the climb rate it comes from [m/s]: it changes to `rate` at :data:`PITCH`; `was_speed`
    the speed [m/s], changed at :data:`TAKE_OFF`.
    """
    begin = rate if was is None else was
    first = speed if was_speed is None else was_speed

    def velocity(tau):
        psi = np.radians(heading + turn * tau)
        climb = begin + np.clip(PITCH * tau, 0.0, abs(rate - begin)) * np.sign(rate - begin)
        ground = first + np.clip(TAKE_OFF * tau, 0.0, abs(speed - first)) * np.sign(speed - first)
        return ground * np.cos(psi), ground * np.sin(psi), -climb

    return Leg("motion", duration, velocity)


def rest(duration, drift=(0.0, 0.0), rate=0.0):
    """At rest, drifting at `drift` (north, east) [m/s] and climbing at `rate` [m/s] (a balloon, a hovering helicopter)."""
    return Leg("motion", duration, lambda tau: (drift[0] + 0.0 * tau, drift[1] + 0.0 * tau, -rate + 0.0 * tau))


def fly(duration, body, bank=0.0):
    """Flight of `body` for `duration` [s], at a constant or scheduled bank angle [deg] (callable of τ)."""
    return Leg("fly", duration, body=body, bank=bank if callable(bank) else (lambda tau, b=bank: b))


def open_canopy(duration=3.0):
    """The opening: drag area and glide ratio going from the body's to the canopy's over `duration` [s]."""
    return Leg("open", duration)


def land(after=30.0):
    """Fly the canopy to the ground, then `after` seconds at rest."""
    return Leg("land", after)


@dataclass(frozen=True)
class KindLog:
    """A log written for the phases, with the truth: times in the log's seconds, heights above the ground."""

    text: str
    exits: tuple[float, ...]
    deploys: tuple[float, ...]
    landings: tuple[float | None, ...]
    ground: float
    truth: dict[str, np.ndarray] = field(repr=False)


def _density(h):
    """ISA troposphere density [kg/m³] at altitude `h` [m]: ρ₀(1 − Lh/T₀)^(g/(RL) − 1), written here on its own."""
    return 1.225 * (1.0 - 0.0065 * min(max(h, -500.0), 11_000.0) / 288.15) ** 4.2559


def _flight_rhs(body_at, wind, heading):
    """Right-hand side of a point mass with drag and banked lift: state north, east, up [m], velocities [m/s].

    With the air-relative velocity ``a`` (unit ``â``), the side ``ŝ = â × up`` and the lift direction
    ``l̂ = ŝ × â`` (up and forward of ``â``): ``dv/dt = −D·â + (L/D)·D·(cos φ·l̂ + sin φ·ŝ) − g·up`` with
    ``D = ½ρ(h)·(C_D·S/m)·|a|²`` and bank φ. Written with floats: it runs some ten thousand times a log.
    """
    psi = math.radians(heading)

    def rhs(tau, y):
        k, lift_to_drag, bank = body_at(tau)
        an, ae, au = y[3] - wind[0], y[4] - wind[1], y[5]
        speed = math.sqrt(an * an + ae * ae + au * au)
        if speed < 1e-9:
            return [y[3], y[4], y[5], 0.0, 0.0, -G]
        un, ue, uu = an / speed, ae / speed, au / speed
        sn, se = ue, -un  # â × (0, 0, 1)
        norm = math.hypot(sn, se)
        if norm < 1e-6:
            sn, se, norm = math.sin(psi), -math.cos(psi), 1.0
        sn, se = sn / norm, se / norm
        # l̂ = ŝ × â, with ŝ = (sn, se, 0)
        ln, le, lu = se * uu, -sn * uu, sn * ue - se * un
        drag = 0.5 * _density(y[2]) * k * speed * speed
        b = math.radians(bank)
        lift = lift_to_drag * drag
        c, s_ = lift * math.cos(b), lift * math.sin(b)
        return [
            y[3],
            y[4],
            y[5],
            -drag * un + c * ln + s_ * sn,
            -drag * ue + c * le + s_ * se,
            -drag * uu + c * lu - G,
        ]

    return rhs


def kind_log(
    legs,
    *,
    ground=100.0,
    start_altitude=None,
    wind=(0.0, 0.0),
    heading=0.0,
    seed=0,
    noise=Noise(0.5, 1.0, 0.1),
    version=1,
    cut=(),
    first=0.0,
    canopy=CANOPY,
) -> KindLog:
    """A FlySight log of `legs` from rest on the ground (or at `start_altitude` [m]), with noise from `seed`.

    `cut` lists (t0, t1) spans of the motion whose fixes are left out (recording gaps); `first` drops
    the fixes before that time (a log begun late); `canopy` is the body the opening turns into. The truth's
    times are the log's seconds.
    """
    from scipy.integrate import solve_ivp

    y = np.array([0.0, 0.0, ground if start_altitude is None else start_altitude, 0.0, 0.0, 0.0])
    t0 = 0.0
    times, states = [np.array([0.0])], [y[None, :]]
    exits, deploys, landings = [], [], []
    previous = "motion"
    body = BODIES["belly"]
    for leg in legs:
        if leg.kind == "motion":
            tau = np.arange(STEP, leg.duration + 1e-9, STEP)
            vn, ve, vd = leg.velocity(np.concatenate([[0.0], tau]))
            v = np.stack(
                [
                    np.broadcast_to(vn, tau.size + 1),
                    np.broadcast_to(ve, tau.size + 1),
                    -np.broadcast_to(vd, tau.size + 1),
                ],
                1,
            )
            pos = y[:3] + np.concatenate([[np.zeros(3)], np.cumsum(0.5 * (v[1:] + v[:-1]) * STEP, axis=0)])
            block = np.concatenate([pos[1:], v[1:]], axis=1)
            times.append(t0 + tau)
            states.append(block)
            y = block[-1].copy()
            t0 += tau[-1]
            previous = "motion"
            continue
        if leg.kind == "fly":
            if previous == "motion":
                exits.append(t0)
            body = leg.body
            schedule = lambda tau, b=body, leg=leg: (b.drag_area_per_mass, b.lift_to_drag, leg.bank(tau))  # noqa: E731
            span, stop_at_ground = leg.duration, False
        elif leg.kind == "open":
            deploys.append(t0)
            start_body = body

            def schedule(tau, b=start_body, d=leg.duration, c=canopy):
                # the drag area grows as the square of the time; the canopy flies (lifts) only once open
                x = min(tau / d, 1.0) ** 2
                return (
                    b.drag_area_per_mass + x * (c.drag_area_per_mass - b.drag_area_per_mass),
                    b.lift_to_drag * (1.0 - x) + c.lift_to_drag * x**4,
                    0.0,
                )

            span, stop_at_ground = leg.duration, False
        else:
            schedule = lambda tau, c=canopy: (c.drag_area_per_mass, c.lift_to_drag, 0.0)  # noqa: E731
            span, stop_at_ground = 3600.0, True

        def ground_hit(tau, z):
            return z[2] - ground

        ground_hit.terminal = True
        ground_hit.direction = -1
        sol = solve_ivp(
            _flight_rhs(schedule, wind, heading),
            (0.0, span),
            y,
            max_step=1.0 if stop_at_ground else STEP,
            rtol=1e-6,
            atol=1e-4,
            events=ground_hit if stop_at_ground else None,
            dense_output=True,
        )
        end = sol.t[-1]
        tau = np.arange(STEP, end + 1e-9, STEP)
        block = sol.sol(tau).T if tau.size else np.empty((0, 6))
        times.append(t0 + tau)
        states.append(block)
        y = sol.sol(end)
        t0 += end
        previous = leg.kind
        if leg.kind == "land":
            landings.append(t0)
            y = np.array([y[0], y[1], ground, 0.0, 0.0, 0.0])
            tau = np.arange(STEP, leg.duration + 1e-9, STEP)
            times.append(t0 + tau)
            states.append(np.tile(y, (tau.size, 1)))
            t0 += tau[-1] if tau.size else 0.0
            previous = "motion"
    t = np.concatenate(times)
    x = np.concatenate(states)
    # on the 5-Hz grid of the log (the flight's samples fall between the legs' ends)
    grid = np.arange(0.0, t[-1] + 1e-9, STEP)
    truth = {
        name: np.interp(grid, t, x[:, j])
        for j, name in enumerate(("north", "east", "altitude", "vel_north", "vel_east", "vel_up"))
    }
    truth["vel_down"] = -truth.pop("vel_up")
    truth["t"] = grid
    keep = grid >= first
    for a, b in cut:
        keep &= ~((grid > a) & (grid < b))
    rng = np.random.default_rng(seed)
    n = int(keep.sum())
    measured = {k: v[keep] for k, v in truth.items()}
    for name, sigma in (
        ("north", noise.position),
        ("east", noise.position),
        ("altitude", noise.altitude),
        ("vel_north", noise.velocity),
        ("vel_east", noise.velocity),
        ("vel_down", noise.velocity),
    ):
        measured[name] = measured[name] + rng.normal(0.0, sigma, n)
    lat, lon = geodetic_from_local(measured["east"], measured["north"], REFERENCE)
    utc = START + np.round(measured["t"] * 1000).astype("timedelta64[ms]")
    text = format_flysight(
        utc,
        lat,
        lon,
        measured["altitude"],
        measured["vel_north"],
        measured["vel_east"],
        measured["vel_down"],
        np.full(n, max(noise.position, 0.5) * math.sqrt(2.0)),
        np.full(n, max(noise.altitude, 0.5)),
        np.full(n, max(noise.velocity, 0.1) * math.sqrt(3.0)),
        np.full(n, 12),
        version=version,
    )
    shift = float(measured["t"][0])
    return KindLog(
        text=text,
        exits=tuple(e - shift for e in exits),
        deploys=tuple(d - shift for d in deploys),
        landings=tuple(x - shift for x in landings),
        ground=ground,
        truth={**truth, "t": truth["t"] - shift},
    )


def skydive(body="belly", freefall=50.0, exit_altitude=4000.0, speed=40.0, climb=8.0, run=30.0, **kw):
    """Legs of a skydive: a minute on the ground, a climb at `climb` m/s, a jump run at `speed`, the jump."""
    ground = kw.get("ground", 100.0)
    return [
        rest(60.0),
        aircraft((exit_altitude - ground) / climb, speed=speed, rate=climb, was=0.0, was_speed=0.0),
        aircraft(run, speed=speed, was=climb),
        fly(freefall, BODIES[body] if isinstance(body, str) else body),
        open_canopy(),
        land(),
    ]


def skyderby_text(log: KindLog, seed: int = 0, noise: Noise = Noise(0.5, 1.0, 0.1)) -> str:
    """The truth of `log` as Skyderby's CSV export: time, hMSL and the speeds in km/h (horizontal without direction)."""
    rng = np.random.default_rng(seed)
    t = log.truth["t"]
    n = t.size
    utc = START + np.round((t - t[0]) * 1000).astype("timedelta64[ms]")
    stamps = np.datetime_as_string(utc, unit="ms")
    altitude = log.truth["altitude"] + rng.normal(0.0, noise.altitude, n)
    horizontal = np.hypot(log.truth["vel_north"], log.truth["vel_east"]) + rng.normal(0.0, noise.velocity, n)
    down = log.truth["vel_down"] + rng.normal(0.0, noise.velocity, n)
    lines = ["time,hMSL,h_speed,v_speed"]
    lines += [f"{stamps[i]}Z,{altitude[i]:.2f},{abs(horizontal[i]) * 3.6:.2f},{down[i] * 3.6:.2f}" for i in range(n)]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    store_truth(simulate(TRUTH))
    print(f"wrote {STORED}")
