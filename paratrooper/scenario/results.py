"""Simulation results: arrays at the output times, events and diagnostics."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from paratrooper.io.files import Target, csv_number, json_text, write_output
from paratrooper.physics.glide import KNOT
from paratrooper.records import ReadOnly
from paratrooper.scenario.jump import Jump, jump_inputs
from paratrooper.scenario.schema import worded

if TYPE_CHECKING:
    import pandas as pd

#: Columns of the result table, in order, with their units.
COLUMNS: dict[str, str] = {
    "t": "s",
    "x": "m",
    "y": "m",
    "z": "m",
    "vx": "m/s",
    "vy": "m/s",
    "vz": "m/s",
    "v": "m/s",
    "Fx": "N",
    "Fy": "N",
    "Fz": "N",
}


@dataclass(frozen=True, kw_only=True)
class Event:
    """The state at one instant: time [s], position [m], velocity and speed [m/s].

    ``trigger`` names what deployed the canopy for a deploy event
    (``"time"``, ``"altitude"`` or ``"aad"``), None otherwise.
    """

    t: float
    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float
    v: float
    trigger: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The event as a dict, without empty fields."""
        return {k: v for k, v in asdict(self).items() if v is not None}


@dataclass(frozen=True, kw_only=True)
class Landing:
    """Touchdown: time [s], ground position [m], velocity and speed [m/s], drift [m].

    ``drift`` is the horizontal distance from the exit point, ``hypot(x, z)``.
    """

    t: float
    x: float
    z: float
    vx: float
    vy: float
    vz: float
    speed: float
    drift: float


@dataclass(frozen=True, kw_only=True)
class Opening:
    """The canopy opening: fill time [s], peak drag force [N] and its time [s].

    Attributes
    ----------
    fill_time : float
        Time from deploy to full inflation [s]; 0 for an instant opening.
    peak_force : float
        Largest drag force after deploy [N].
    peak_drag_g : float
        `peak_force` over the weight ``m·g`` [-]: the load the jumper feels
        in multiples of their weight. It is not the deceleration, which is
        the net force (drag less weight) over the mass. Written under this
        name in the JSON summary's ``opening`` table.
    t_peak : float
        Time of the peak [s].
    peak_load_g : float or None
        The largest load on the jumper, ``m·|dv/dt + g·ŷ|``, over the weight
        [-]: `peak_drag_g` without a canopy added mass, less with one (part of
        the drag then decelerates the air the canopy carries along). None
        where it was not computed.
    """

    fill_time: float
    peak_force: float
    peak_drag_g: float
    t_peak: float
    peak_load_g: float | None = None


@dataclass(frozen=True, kw_only=True)
class SolverInfo:
    """Diagnostics of the GEKKO solves behind a result.

    Attributes
    ----------
    status : {"success", "recovered"}
        ``"success"``: every solve converged at the first attempt.
        ``"recovered"``: some pieces failed to converge and were solved again
        in shorter pieces (`retries` of them); the result is as accurate, as
        every solve that is kept converged. A solve that fails even on the
        shortest piece raises :class:`paratrooper.SolveError` instead of
        returning.
    solves : int
        Number of successful GEKKO solves.
    solve_time : float
        Time APMonitor reported for its solves [s].
    wall_time : float
        Wall-clock time of building, solving and extracting [s].
    grid_points : int
        Time points of the solve grids, summed.
    nodes : int
        Collocation nodes per element.
    retries : int
        Solves that failed and were split into shorter pieces.
    settings : str
        Name of the numerical settings (:class:`paratrooper.Settings`).
    plan : {"phases", "report"}
        How the jump was run: its phases one after the other, with the events
        located on the solution, or the report's single model.
    """

    status: str
    solves: int
    # how long a run took is no part of what it found: two runs of one jump compare equal
    solve_time: float = field(compare=False)
    wall_time: float = field(compare=False)
    grid_points: int
    nodes: int
    retries: int = 0
    settings: str = "accurate"
    plan: str = "phases"


#: Fastest opening [m/s equivalent airspeed] before :attr:`JumpResult.warnings` says so: 150 kn, the
#: least pack-opening speed a certified personnel parachute is tested to (PIA TS-135 §4.3.8.1(b)).
MAX_OPENING_EAS: float = 150.0 * KNOT
#: A landing this many times faster downward than the canopy's steady descent is one the canopy had not
#: yet slowed: after a pull high enough the descent is steady to well under 1 % at the ground.
LANDING_SPEED_RATIO: float = 1.1


def _airspeed(jump: Jump, vx: Any, vy: Any, vz: Any, y: Any) -> Any:
    """Speed relative to the jump's air [m/s] of the velocity `vx`, `vy`, `vz` [m/s] at altitude `y` [m]."""
    from paratrooper.physics.wind import wind_at

    wx, wz = wind_at(jump, y)
    return np.sqrt((vx - wx) ** 2 + vy**2 + (vz - wz) ** 2)


@dataclass(frozen=True)
class JumpResult(ReadOnly):
    """The simulated jump at its output times.

    Attributes
    ----------
    jump : Jump
        The jump that was simulated.
    t, x, y, z, vx, vy, vz, v, Fx, Fy, Fz : ndarray
        Time [s], position [m], velocity and speed over the ground [m/s],
        drag plus gravity [N]. ``z`` is the cross-range axis (right of the
        track); it and ``vz``, ``Fz`` are zero without a cross-range wind.
    deploy : Event or None
        The state when the canopy is deployed, with the trigger that fired
        (``"time"``, ``"altitude"`` or ``"aad"``); None if it never was.
    final : Event
        The state at the end of the simulation.
    landing : Landing or None
        Touchdown, if the jumper reached the ground.
    opening : Opening or None
        The opening shock, if the canopy was deployed.
    solver : SolverInfo
        Diagnostics.
    drag_trace : (ndarray, ndarray) or None
        Time [s] and drag force [N] at the solves' own grid points from the
        deploy on: much finer than the output samples through the opening.
        Its maximum is ``opening.peak_force`` where the peak is on a grid
        point (a canopy opened at once: at the deploy, the open canopy's
        drag); a peak integrated over a fill may lie between two points, a
        little above them. None without a deploy.
    """

    jump: Jump
    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    z: NDArray[np.float64]
    vx: NDArray[np.float64]
    vy: NDArray[np.float64]
    vz: NDArray[np.float64]
    v: NDArray[np.float64]
    Fx: NDArray[np.float64]
    Fy: NDArray[np.float64]
    Fz: NDArray[np.float64]
    deploy: Event | None
    final: Event
    landing: Landing | None
    opening: Opening | None
    solver: SolverInfo
    drag_trace: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None

    @property
    def impact(self) -> str | None:
        """How the jumper met the ground before the canopy its triggers should have opened, or None.

        Such a touchdown is an impact, not a landing under a canopy: at its
        free-fall speed, or during the canopy's fill (a pull too low for it
        to open). A jump with no trigger falls without a canopy by design,
        and a jump that opened or did not reach the ground has none.
        """
        if self.landing is None or not self.jump.triggers:
            return None
        if self.deploy is None:
            return f"at the ground at {self.landing.speed:.1f} m/s before the canopy opened"
        if self.opening is not None and self.landing.t < self.deploy.t + self.opening.fill_time:
            done = (self.landing.t - self.deploy.t) / self.opening.fill_time
            return (
                f"at the ground at {self.landing.speed:.1f} m/s before the canopy opened "
                f"({done:.0%} of its {self.opening.fill_time:.2f}-s fill)"
            )
        return None

    @property
    def warnings(self) -> tuple[str, ...]:
        """What in this jump no real parachute would do, each as a sentence; empty for a plausible jump.

        - :attr:`impact`: the ground met before the canopy opened;
        - an opening faster than :data:`MAX_OPENING_EAS` (150 kn equivalent
          airspeed), the least pack-opening speed a certified personnel
          parachute is tested to [1]_;
        - an opening faster than sound (the ISA's, as :attr:`mach`);
        - a landing faster downward than :data:`LANDING_SPEED_RATIO` times
          the canopy's steady descent in the ground's air: a canopy opened so
          low that it could not slow the jumper to its descent (an instant
          opening at the ground lands at almost the free fall's speed).

        References
        ----------
        .. [1] Parachute Industry Association (2010). *TS-135 Performance
           Standards for Personnel Parachute Assemblies and Components*,
           Rev. 1.4, §4.3.8.1(b): the Maximum Pack Opening Speed shall not be
           less than 150 knots (KEAS); the standard of FAA TSO-C23f.
        """
        from paratrooper.physics.atmosphere import equivalent_airspeed, speed_of_sound

        found = [] if self.impact is None else [self.impact]
        j, d = self.jump, self.deploy
        if d is not None:
            tas = float(_airspeed(j, d.vx, d.vy, d.vz, d.y))
            eas = float(equivalent_airspeed(tas, j.air.density(d.y)))
            if eas > MAX_OPENING_EAS:
                found.append(
                    f"the canopy opened at {tas:.0f} m/s through the air ({eas / KNOT:.0f} kn equivalent airspeed), "
                    f"beyond the {MAX_OPENING_EAS / KNOT:.0f} kn a certified personnel parachute is tested to "
                    "open at (PIA TS-135): check the canopy's own limit"
                )
            mach = tas / float(speed_of_sound(d.y))
            if mach >= 1.0:  # shock waves on the canopy: a supersonic inflation is another canopy's work
                found.append(
                    f"the canopy opened faster than sound (Mach {mach:.2f}), which no personnel parachute is made for"
                )
        if self.hard_landing is not None:
            found.append(self.hard_landing)
        return tuple(found)

    @property
    def hard_landing(self) -> str | None:
        """A landing under an open canopy faster downward than :data:`LANDING_SPEED_RATIO` times its steady descent, as a sentence; else None.

        Either the canopy opened (and filled) so low that it could not slow
        the jumper to its descent (an instant opening at the ground lands at
        almost the free fall's speed), or it had slowed to it and sped up
        again on the way down: a gliding canopy flying into a wind that
        changes with height near the ground (a log profile's, toward its
        calm at the roughness length) sinks faster while its airspeed
        recovers.
        """
        from paratrooper.physics.presets import canopy_descent

        if self.landing is None or self.impact is not None or self.deploy is None:
            return None
        steady = canopy_descent(self.jump)["rate"]
        down = -float(self.vy[-1])
        if down <= LANDING_SPEED_RATIO * steady:
            return None
        sink = -np.asarray(self.vy)
        opened = np.flatnonzero(np.asarray(self.t) >= self.deploy.t)
        # slowed from its fastest under the canopy: a jumper who leaves a level aircraft at the ground starts at 0
        # (measured: an opening at 10 m was said to have slowed, its deploy's sample at 0 m/s down)
        after = opened[int(np.argmax(sink[opened])) :]
        slowed = bool(np.any(sink[after] <= LANDING_SPEED_RATIO * steady))
        why = (
            "it had slowed to it, and sped up on the way down (a wind changing with height, near the ground)"
            if slowed
            else "it opened too low to slow the jumper to it"
        )
        return (
            f"landed at {down:.1f} m/s downward, {down / steady:.1f} times the canopy's steady descent of "
            f"{steady:.1f} m/s: {why}"
        )

    @property
    def airspeed(self) -> NDArray[np.float64]:
        """Speed relative to the air at each output time [m/s] (the ground speed without wind)."""
        return np.asarray(_airspeed(self.jump, self.vx, self.vy, self.vz, self.y), dtype=float)

    @property
    def speed_of_sound(self) -> NDArray[np.float64]:
        """Speed of sound of the ICAO standard atmosphere at each output altitude [m/s].

        The ISA's, whatever the jump's atmosphere (its ``"constant"``
        density carries no temperature): :func:`paratrooper.physics.atmosphere.speed_of_sound`.
        """
        from paratrooper.physics.atmosphere import speed_of_sound

        return np.asarray(speed_of_sound(self.y), dtype=float)

    @property
    def mach(self) -> NDArray[np.float64]:
        """Mach number, :attr:`airspeed` over :attr:`speed_of_sound`, at each output time [-]."""
        return self.airspeed / self.speed_of_sound

    def columns(self) -> dict[str, NDArray[np.float64]]:
        """The arrays by column name (see :data:`COLUMNS`)."""
        return {name: getattr(self, name) for name in COLUMNS}

    def to_dataframe(self) -> pd.DataFrame:
        """The arrays as a pandas DataFrame (pandas is imported only here)."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def to_csv(self, path: str | Path | Target) -> None:
        """Write the arrays as CSV with a header row, one row per output time.

        The file is written atomically (:func:`paratrooper.io.files.write_output`);
        ``"-"`` is the standard output.
        """
        table = np.column_stack(list(self.columns().values())).tolist()

        def write(f: Any) -> None:
            f.write(",".join(COLUMNS) + "\n")
            f.writelines(",".join(map(csv_number, row)) + "\n" for row in table)

        write_output(path, write, option="path", inputs=jump_inputs(self.jump))

    def summary(self) -> dict[str, Any]:
        """Parameters, events and diagnostics as plain values (the JSON layout)."""
        return {
            "parameters": worded(self.jump.to_dict()),
            "deploy": None if self.deploy is None else self.deploy.to_dict(),
            "final": self.final.to_dict(),
            "landing": None if self.landing is None else asdict(self.landing),
            "opening": None if self.opening is None else asdict(self.opening),
            "solver": asdict(self.solver),
            "warnings": list(self.warnings),
        }

    def to_json(self, path: str | Path | Target | None = None) -> str:
        """The :meth:`summary` as strict JSON; written to `path` if given (``"-"``: the standard output).

        A jump to the ground's ``duration`` is written as its word,
        ``"ground"``, which :meth:`Jump.from_dict` reads back; any other
        infinite value and a missing one are written as ``null``: standard
        JSON has neither ``Infinity`` nor ``NaN``, and strict parsers
        (JavaScript's ``JSON.parse``, databases) reject them.
        """
        text = json_text(self.summary())
        if path is not None:
            write_output(path, lambda f: f.write(text + "\n"), option="path", inputs=jump_inputs(self.jump))
        return text
