"""The jump as flown: a scenario from a log's phases, its free-fall fit and its canopy-flight fit.

:func:`replay_jump` writes what the log shows as a :class:`~paratrooper.scenario.jump.Jump`
that :func:`paratrooper.simulate` runs: the exit (the fitted state at the
free fall's start: altitude, and horizontal speed as the aircraft speed
along the jump's track), the fitted drag, the free-fall wind (the constant
wind, or the banded one when it is adequate), the opening as logged (deploy
altitude, opening time), and, when the log holds the canopy flight, a
gliding canopy with the canopy fit's airspeed and glide ratio flying the
log's own headings (a heading programme) under the canopy fit's wind.
:func:`replay_errors` simulates it and measures how far its deploy point and
landing are from the logged ones.

The glide ratio is the fitted airspeed over the whole canopy flight's mean
descent rate (scaled to the reference density), not the fit's trim glide
ratio: the fit sets the turns aside as not trim flight, and they descend at
two to three times the trim sink, so a replay that flies every logged
heading with the trim sink stays aloft longer than the log (J4 of the
shared logs: 133 s against 104 s) and flies on, on its last heading, past
the logged landing.

Where the canopy fit could not tell wind from airspeed (a flight without
turns: its status ``"not_separable"``), the canopy's wind is taken as the
free fall's lowest wind, and the airspeed is the median of the ground
speeds less that wind, scaled to the reference density; the sink rate, which
needs no wind, is the fit's.

The headings are those of the air-relative velocity ``v − w`` at each fix
(the direction the canopy flies through the air), averaged over
:data:`PROGRAMME_STEP` and written as a programme in the jump's axes
(degrees from the track toward its right), its clock starting at the end of
the logged opening, where :class:`~paratrooper.physics.glide.GlideCanopy`
starts to fly its programme.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from paratrooper.errors import ParameterError
from paratrooper.logs.canopy_fit import CanopyFlightFit
from paratrooper.logs.fit import FitResult
from paratrooper.logs.phases import check_phases
from paratrooper.logs.tracks import Track, check_track, geodetic_from_local
from paratrooper.physics.atmosphere import ISA_HIGH, ISA_LOW, isa_density
from paratrooper.physics.glide import GlideCanopy
from paratrooper.physics.wind import WindTable
from paratrooper.scenario.jump import Jump
from paratrooper.validation import check_kind

__all__ = ["PROGRAMME_STEP", "ReplayErrors", "exit_point", "replay_errors", "replay_jump", "track_heading"]

#: Spacing of the rows of the heading programme [s]: the log's headings averaged over this long.
PROGRAMME_STEP = 1.0
#: Mass of a replay without a given mass [kg] (the free fall depends on C_D·S/m alone, the canopy is
#: flown at the fitted speeds whatever the mass: its reference mass is this one).
DEFAULT_MASS = 80.0


def track_heading(fit: FitResult) -> float:
    """The jump's track: the direction of the fitted horizontal velocity at exit [radians from north toward east]."""
    return math.atan2(fit.initial["vel_east"].value, fit.initial["vel_north"].value)


def exit_point(fit: FitResult, track: Track) -> tuple[float, float] | None:
    """Latitude and longitude [deg] of the fitted exit, where the replay starts; None for a log without positions.

    The fit's initial state, not the first fix of its segment: the state is
    free in the fit, and where the fixes just after the exit are poor it lies
    tens of metres from them (J6 of the shared logs: 97 m), so that a replay
    placed at the first fix misses the logged deploy and landing by as much more.
    """
    if track.reference is None:
        return None
    lat, lon = geodetic_from_local(
        np.array([fit.initial["east"].value]), np.array([fit.initial["north"].value]), track.reference
    )
    return float(lat[0]), float(lon[0])


def _along(heading: float, north: Any, east: Any) -> tuple[Any, Any]:
    """North and east components turned into the jump's axes: x along the track, z to its right."""
    c, s = math.cos(heading), math.sin(heading)
    return north * c + east * s, east * c - north * s


def _free_fall_wind(fit: FitResult) -> tuple[list[float], list[float], list[float]]:
    """The free fall's wind as rows (altitudes, north, east) over the fall's altitudes, lowest first.

    The banded wind if it is adequate (held at its end values out to the fall's lowest and
    highest altitude), else the constant wind at both ends.
    """
    low, top = float(np.min(fit.measured.altitude)), float(np.max(fit.measured.altitude))
    b = fit.banded
    if b is not None and b.adequate:
        north, east = [e.value for e in b.north], [e.value for e in b.east]
        heights = [min(low, b.altitude[0] - 1.0), *b.altitude, max(top, b.altitude[-1] + 1.0)]
        return heights, [north[0], *north, north[-1]], [east[0], *east, east[-1]]
    return [low, top], [fit.wind_north.value] * 2, [fit.wind_east.value] * 2


def _separated(canopy: CanopyFlightFit) -> tuple[float, float] | None:
    """The canopy fit's wind (north, east) [m/s] if it told its wind from its airspeed (a flight with turns), else None."""
    north, east = canopy.wind_north, canopy.wind_east
    return None if north is None or east is None else (north.value, east.value)


def _canopy_wind(canopy: CanopyFlightFit, fit: FitResult) -> tuple[float, float]:
    """The canopy fit's constant wind, or the free fall's lowest wind when the canopy fit did not separate it."""
    wind = _separated(canopy)
    if wind is not None:
        return wind
    _, north, east = _free_fall_wind(fit)
    return north[0], east[0]


def canopy_said(canopy: CanopyFlightFit) -> str:
    """How the replay's gliding canopy comes from `canopy` (:func:`_glide_canopy`), as a scenario's header says it."""
    separated = _separated(canopy) is not None
    wind = "the canopy fit's wind" if separated else "the free fall's lowest wind"
    airspeed = (
        "the canopy fit's airspeed"
        if canopy.airspeed is not None
        else f"the median of the log's ground speeds less {'that' if not separated else 'the'} wind"
    )
    unseparated = "" if separated else " (the canopy fit did not separate wind and airspeed)"
    return (
        f"gliding under {wind}{unseparated}, at {airspeed}, flying the log's headings (a heading programme from "
        "the end of the opening)"
    )


def _density_scale(altitude: np.ndarray, reference: float) -> np.ndarray:
    return np.sqrt(reference / np.asarray(isa_density(np.clip(altitude, ISA_LOW, ISA_HIGH)), dtype=float))


def _glide_canopy(
    canopy: CanopyFlightFit, fit: FitResult, track: Track, opened: float, heading: float, mass: float
) -> GlideCanopy:
    """The canopy of the replay: the fitted speeds, flying the log's headings from `opened` [s] on."""
    wn, we = _canopy_wind(canopy, fit)
    part = track.between(opened, canopy.segment[1])
    dn, de = part.vel_north - wn, part.vel_east - we
    scale = _density_scale(part.altitude, canopy.reference_density)
    if canopy.airspeed is not None:
        airspeed = canopy.airspeed.value
    else:
        airspeed = float(np.median(np.hypot(dn, de) / scale))
    # the whole flight's descent, turns and all, at the reference density: see the module's notes
    sink = float(np.mean(part.vel_down / scale))
    ratio = airspeed / sink
    psi = np.degrees(np.unwrap(np.arctan2(de, dn))) - math.degrees(heading)
    rows = _programme(part.t - opened, psi)
    rates = np.abs(np.diff(rows[:, 1]) / np.diff(rows[:, 0])) if rows.shape[0] > 1 else np.zeros(1)
    turn = float(min(max(math.ceil(float(np.max(rates)) + 1.0), canopy.turn_rate or 1.0), 720.0))
    return GlideCanopy(
        airspeed=airspeed,
        glide_ratio=ratio,
        max_turn_rate=turn,
        reference_density=canopy.reference_density,
        reference_mass=mass,
        name="replay",
        heading_programme=tuple((float(t), float(h)) for t, h in rows),
    )


def _programme(t: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """Rows ``[t, degrees]`` from 0: the mean heading of each :data:`PROGRAMME_STEP`, at the step's middle."""
    bins = np.floor(np.maximum(t, 0.0) / PROGRAMME_STEP).astype(int)
    rows = []
    for b in np.unique(bins):
        inside = bins == b
        rows.append(((b + 0.5) * PROGRAMME_STEP, float(np.mean(psi[inside]))))
    table = np.array(rows)
    return np.vstack([[0.0, table[0, 1]], table])


def replay_jump(
    fit: FitResult,
    phases: Any,
    track: Track,
    canopy: CanopyFlightFit | None = None,
    *,
    name: str = "replay",
    mass: float | None = None,
    drag_area_per_mass: float | None = None,
) -> Jump:
    """The jump as the log shows it, for :func:`paratrooper.simulate` (see the module's notes).

    Parameters
    ----------
    fit : FitResult
        The free fall's fit.
    phases : Phases
        The log's phases (:func:`paratrooper.logs.phases.find_phases`): its
        deploy, opening and ground elevation.
    track : Track
        The log.
    canopy : CanopyFlightFit, optional
        The canopy flight's fit; without it the canopy is a lumped drag from
        the log's canopy descent rate, opened at the logged deploy.
    name : str
        The jump's name.
    mass : float, optional
        Jumper and equipment [kg]; default the fit's, or 80 kg.
    drag_area_per_mass : float, optional
        ``C_D·S/m`` to fly with [m²/kg] (a jumper's mean over several jumps); default the fit's.

    Returns
    -------
    Jump
        Validated: a :class:`~paratrooper.errors.ParameterError` says what of the log does not make a jump.
    """
    check_kind(fit, FitResult, "fit", "a FitResult (fit_freefall)")
    check_phases(phases)
    check_track(track)
    check_kind(canopy, (CanopyFlightFit, type(None)), "canopy", "a CanopyFlightFit (fit_canopy_flight) or None")
    mass = fit.mass if mass is None else mass
    mass = DEFAULT_MASS if mass is None else mass
    heading = track_heading(fit)
    ground = float(phases.ground_elevation)
    altitude = fit.initial["altitude"].value
    heights, north, east = _free_fall_wind(fit)
    rows = [(h, *_along(heading, n, e)) for h, n, e in zip(heights, north, east, strict=True)]
    extra: dict[str, Any]
    if canopy is not None:
        cn, ce = _canopy_wind(canopy, fit)
        top = float(canopy.altitude[1])
        low = min(h for h, _, _ in rows)
        if top >= low:  # the canopy flight reaches into the free fall's altitudes: the canopy's wind below its top
            top = low - 1.0
        rows = [(top, *_along(heading, cn, ce)), *rows]
        extra = {
            "glide_canopy": _glide_canopy(canopy, fit, track, float(phases.opening.t_end), heading, mass),
            "fill_time": min(max(float(phases.opening.duration), 0.1), 60.0),
            "drag_open": None,
        }
    else:
        if phases.canopy_descent_rate is None:
            raise ParameterError("--scenario-out", "the log shows no canopy descent to replay: its canopy is not known")
        extra = {
            "drag_open": mass * fit.gravity / phases.canopy_descent_rate**2,
            "fill_time": min(max(float(phases.opening.duration), 0.0), 60.0),
        }
    # held at the end values down to the ground and up past the exit
    bottom, top_row = rows[0], rows[-1]
    table = [(min(ground, bottom[0] - 1.0), bottom[1], bottom[2]), *rows]
    table.append((max(altitude, top_row[0]) + 1.0, top_row[1], top_row[2]))
    wind = WindTable(tuple(r[0] for r in table), tuple(r[1] for r in table), tuple(r[2] for r in table))
    # an exit seen in the log leaves level flight; one before the log or in a gap is replayed from the
    # first fix after it, where the jumper already falls (at an observed exit the fitted fall, a metre or
    # two a second and poorly determined, is the first fixes' noise, not the aircraft's)
    observed = phases.exit.status == "observed"
    return Jump(
        name=name,
        altitude=altitude,
        aircraft_speed=math.hypot(fit.initial["vel_north"].value, fit.initial["vel_east"].value),
        exit_descent_rate=0.0 if observed else fit.initial["vel_down"].value,
        mass=mass,
        gravity=fit.gravity,
        drag_freefall=None,
        freefall_drag_area=(fit.drag_area_per_mass.value if drag_area_per_mass is None else drag_area_per_mass) * mass,
        deploy_time=None,
        deploy_altitude=float(phases.deploy.altitude),
        duration=math.inf,
        ground_elevation=ground,
        atmosphere="isa",
        drag_law="vector",
        wind_table=wind,
        **extra,
    )


@dataclass(frozen=True)
class ReplayErrors:
    """How far the simulated replay's deploy point and landing are from the logged ones [m] (None where the log has none).

    Attributes
    ----------
    deploy, landing : float or None
        Horizontal distances [m].
    deploy_offset, landing_offset : (float, float) or None
        Simulated minus logged, along the track and to its right [m].
    """

    deploy: float | None
    landing: float | None
    deploy_offset: tuple[float, float] | None
    landing_offset: tuple[float, float] | None

    def to_dict(self) -> dict[str, Any]:
        """Plain values."""
        return {
            "deploy_distance": self.deploy,
            "landing_distance": self.landing,
            "deploy_offset": None if self.deploy_offset is None else list(self.deploy_offset),
            "landing_offset": None if self.landing_offset is None else list(self.landing_offset),
            "units": "m; offsets along the jump's track (x) and to its right (z)",
        }


def replay_errors(jump: Jump, fit: FitResult, phases: Any, track: Track, result: Any = None) -> ReplayErrors:
    """Simulate `jump` (unless its `result` is given) and compare its deploy and landing with the log's.

    The log's points are taken in the jump's axes from the fitted exit point:
    ``x`` along the track (:func:`track_heading`), ``z`` to its right.
    """
    if result is None:
        from paratrooper.gekko.simulation import simulate

        result = simulate(jump)
    heading = track_heading(fit)
    north0, east0 = fit.initial["north"].value, fit.initial["east"].value

    def logged(t: float) -> tuple[float, float]:
        n = float(np.interp(t, track.t, track.north)) - north0
        e = float(np.interp(t, track.t, track.east)) - east0
        return _along(heading, n, e)

    def offset(sim: Any, t: float | None) -> tuple[float, float] | None:
        if sim is None or t is None:
            return None
        x, z = logged(t)
        return float(sim.x - x), float(sim.z - z)

    d = offset(result.deploy, float(phases.deploy.t))
    land = offset(result.landing, None if phases.landing is None else float(phases.landing.t))
    return ReplayErrors(
        deploy=None if d is None else math.hypot(*d),
        landing=None if land is None else math.hypot(*land),
        deploy_offset=d,
        landing_offset=land,
    )
