"""An independent integrator of a whole jump (scipy's DOP853 with events), for the tests only.

It shares no code with the package's solver: only the Jump's parameters and
the published laws (the ICAO density, written out here from the standard and
checked against the ``ambiance`` package, Knacke's fill time and Pflanz's
inflation law, the wind profiles and linear interpolation of a wind table,
all written out again here, with exact rather than smoothed corners). The
fill time is its own: Knacke's ``t_f = n·D0/v`` with its own constant, from
its own deploy state and the speed relative to the air there.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.integrate import solve_ivp

OPTS = dict(method="DOP853", rtol=1e-11, atol=1e-9)
#: Knacke's canopy fill constant for a solid flat circular canopy (Knacke 1992,
#: Parachute Recovery Systems Design Manual, Table 5-6, p. 5-44) [-].
KNACKE_N = 8.0
#: Pflanz's exponent of the drag-area growth of a solid cloth canopy (Knacke 1992, Fig. 5-51) [-].
PFLANZ_J = 2.0


# The ICAO standard atmosphere (ICAO Doc 7488/3, 1993, Table D): each layer's base geopotential height [m],
# temperature [K], temperature gradient [K/m] and pressure [Pa] as printed there (6 significant figures).
_ICAO_G0 = 9.80665  # m/s²
_ICAO_R = 287.05287  # J/(kg K), the air's specific gas constant
_ICAO_EARTH = 6356766.0  # m, the Earth's radius of the geopotential height
_ICAO = (
    (-5000.0, 320.65, -0.0065, 1.77687e5),
    (0.0, 288.15, -0.0065, 1.01325e5),
    (11000.0, 216.65, 0.0, 2.26320e4),
    (20000.0, 216.65, 0.001, 5.47487e3),
    (32000.0, 228.65, 0.0028, 8.68014e2),
    (47000.0, 270.65, 0.0, 1.10906e2),
    (51000.0, 270.65, -0.0028, 6.69384e1),
    (71000.0, 214.65, -0.002, 3.95639e0),
)


def icao_density(altitude: float) -> float:
    """The ICAO standard atmosphere's density [kg/m³] at geometric `altitude` [m], from -5 km to 81 km.

    A scalar function of its own: ``ambiance`` takes a third of a millisecond a call, and an integration
    calls it some hundred thousand times. ``tests/test_reference.py`` checks it against ``ambiance``.
    """
    h = _ICAO_EARTH * altitude / (_ICAO_EARTH + altitude)
    # the lowest layer's law holds below its -5 km base too (ambiance's range ends at a geometric -5004 m)
    base, t, gradient, p = next((layer for layer in reversed(_ICAO) if h >= layer[0]), _ICAO[0])
    if gradient == 0.0:  # the barometric law of an isothermal layer, and of one whose temperature is linear
        p *= math.exp(-_ICAO_G0 * (h - base) / (_ICAO_R * t))
    else:
        t0, t = t, t + gradient * (h - base)
        p *= (t / t0) ** (-_ICAO_G0 / (gradient * _ICAO_R))
    return p / (_ICAO_R * t)


def _density(jump, y):
    if jump.air.kind == "isa":
        return icao_density(y)
    return jump.flat["air_density"]


def _veer(jump, wx, wz):
    """Scale by wind_scale and rotate clockwise (x toward z) by wind_turn degrees."""
    a = math.radians(jump.flat["wind_turn"])
    k = jump.flat["wind_scale"]
    return k * (wx * math.cos(a) - wz * math.sin(a)), k * (wx * math.sin(a) + wz * math.cos(a))


def wind(jump, y):
    """Wind toward +x and +z at altitude y, from the published formulas."""
    table = jump.flat["wind_table"]
    if table is not None:
        wx, wz = float(np.interp(y, table.altitude, table.wind_x)), float(np.interp(y, table.altitude, table.wind_z))
        return _veer(jump, wx, wz)
    wx, wz = _veer(jump, jump.flat["wind_x"] or 0.0, jump.flat["wind_z"] or 0.0)
    if jump.flat["wind_profile"] == "uniform":
        return wx, wz
    h = max(y - jump.ground_elevation, jump.flat["wind_roughness"])
    if jump.flat["wind_profile"] == "power":
        f = (h / jump.flat["wind_reference_height"]) ** jump.flat["wind_exponent"]
    else:
        f = math.log(h / jump.flat["wind_roughness"]) / math.log(
            jump.flat["wind_reference_height"] / jump.flat["wind_roughness"]
        )
    return wx * f, wz * f


def _c(jump, phase, y, fraction=None):
    def one(p):
        if p == "freefall":
            return (
                jump.flat["drag_freefall"]
                if jump.flat["drag_freefall"] is not None
                else 0.5 * jump.flat["freefall_drag_area"] * _density(jump, y)
            )
        if jump.flat["drag_open"] is not None:
            return jump.flat["drag_open"]
        return 0.5 * jump.flat["canopy_cd"] * math.pi * jump.flat["canopy_diameter"] ** 2 / 4 * _density(jump, y)

    if fraction is None:
        return one(phase)
    return one("freefall") + (one("open") - one("freefall")) * fraction


def gravity(jump, y):
    """g, or g·(r0/(r0 + y))² with the ICAO Earth radius r0 = 6 356 766 m."""
    if jump.gravity_model == "inverse-square":
        return jump.gravity * (6356766.0 / (6356766.0 + y)) ** 2
    return jump.gravity


def added_mass(jump, phase, y, frac=None):
    """The canopy's added mass [kg]: k_a·ρ·(2/3)·π·R³, R from π·R²·1.4 = C_D·π·D²/4, k_a = 1 (RocketPy's form).

    It grows as the 3/2 power of the drag-area fraction during inflation (the radius as its square root).
    """
    if phase == "freefall":
        return 0.0
    if jump.canopy.added_mass != "auto":
        full = jump.canopy.added_mass
    elif jump.flat["canopy_diameter"] is None:
        return 0.0
    else:
        radius = math.sqrt(jump.flat["canopy_cd"] * jump.flat["canopy_diameter"] ** 2 / 4.0 / 1.4)
        full = _density(jump, y) * 2.0 / 3.0 * math.pi * radius**3
    return full if frac is None else full * frac**1.5


def _rhs(jump, phase, deploy_t=None, fill=None):
    def f(t, s):
        x, y, z, vx, vy, vz = s
        frac = None
        if phase == "inflation":
            frac = ((t - deploy_t) / fill) ** PFLANZ_J
        c = _c(jump, phase, y, frac)
        wx, wz = wind(jump, y)
        ux, uz = vx - wx, vz - wz
        if jump.drag_law == "vector":
            sp = math.sqrt(ux * ux + vy * vy + uz * uz)
            a = (-c * sp * ux, -c * sp * vy, -c * sp * uz)
        else:
            a = (-c * ux * abs(ux), -c * vy * abs(vy), -c * uz * abs(uz))
        # the drag decelerates the jumper and the added air; gravity pulls on the jumper only
        inertia = jump.jumper.mass + added_mass(jump, phase, y, frac)
        weight = jump.jumper.mass * gravity(jump, y)
        return [vx, vy, vz, a[0] / inertia, (a[1] - weight) / inertia, a[2] / inertia]

    return f


def _level(value):
    def event(t, s):
        return s[1] - value

    event.terminal = True
    event.direction = -1
    return event


def _force(f, jump, t, s, phase="open", frac=None):
    """The drag [N] and the load on the jumper m·|a + g·ŷ| [N] (the same without an added mass)."""
    a = f(t, s)
    inertia = jump.jumper.mass + added_mass(jump, phase, s[1], frac)
    g = gravity(jump, s[1])
    drag = math.sqrt((inertia * a[3]) ** 2 + (inertia * a[4] + jump.jumper.mass * g) ** 2 + (inertia * a[5]) ** 2)
    return drag, jump.jumper.mass * math.sqrt(a[3] ** 2 + (a[4] + g) ** 2 + a[5] ** 2)


def _peaks(forces, t0, t1, points=2001):
    """The largest drag and load of ``forces(t)`` (both [N]) from `t0` to `t1` [s]: each found on `points` times and
    refined by Brent's bounded search between the neighbours of the largest, to the solver's precision.

    A scan of 20001 times alone (0.15 ms apart over a 3-s fill) took most of an integration's time.
    """
    from scipy.optimize import minimize_scalar

    tt = np.linspace(t0, t1, points)
    values = np.array([forces(t) for t in tt])
    found = []
    for k in range(2):
        i = int(np.argmax(values[:, k]))
        lo, hi = tt[max(i - 1, 0)], tt[min(i + 1, points - 1)]
        best = minimize_scalar(
            lambda t, k=k: -forces(t)[k], bounds=(lo, hi), method="bounded", options={"xatol": 1e-10}
        )
        found.append(max(values[i, k], -best.fun))
    return tuple(found)


def freefall_solution(jump):
    """scipy's dense solution of the free fall from the exit to the first deploy trigger or the ground."""
    s0 = [0.0, jump.exit.altitude, 0.0, jump.exit.speed, -jump.exit.descent_rate, 0.0]
    t_end = min(jump.duration, jump.flat["deploy_time"] if jump.flat["deploy_time"] is not None else math.inf)
    levels = [lv for lv in (jump.flat["deploy_altitude"], jump.flat["aad_altitude"]) if lv is not None]
    events = [_level(jump.ground_elevation)] + [_level(lv) for lv in levels]
    return solve_ivp(_rhs(jump, "freefall"), (0.0, min(t_end, 1e4)), s0, events=events, dense_output=True, **OPTS)


def fill_time(jump, state):
    """Knacke's fill time ``n·D0/v`` [s] at `state` (``[x, y, z, vx, vy, vz]``), ``v`` relative to the air."""
    if jump.canopy.fill_time != "auto":
        return float(jump.canopy.fill_time)
    wx, wz = wind(jump, state[1])
    airspeed = math.sqrt((state[3] - wx) ** 2 + state[4] ** 2 + (state[5] - wz) ** 2)
    return KNACKE_N * jump.flat["canopy_diameter"] / airspeed


def reference_jump(jump):
    """Integrate `jump` with scipy.

    Returns a dict with ``deploy``, ``opened`` (the inflation's end, or the
    ground during it, for a canopy that fills) and ``landing`` as
    ``(t, state)``, the state being ``[x, y, z, vx, vy, vz]``, ``fill_time`` [s] (its own, from
    its deploy state), ``peak_force`` (the drag) and ``peak_load`` (the force
    on the jumper besides gravity) [N].
    """
    out = {}
    s0 = [0.0, jump.exit.altitude, 0.0, jump.exit.speed, -jump.exit.descent_rate, 0.0]
    t_end = min(jump.duration, jump.flat["deploy_time"] if jump.flat["deploy_time"] is not None else math.inf)
    levels = [lv for lv in (jump.flat["deploy_altitude"], jump.flat["aad_altitude"]) if lv is not None]
    events = [_level(jump.ground_elevation)] + [_level(lv) for lv in levels]
    r = solve_ivp(_rhs(jump, "freefall"), (0.0, min(t_end, 1e4)), s0, events=events, **OPTS)
    td, sd = r.t[-1], r.y[:, -1]
    out["deploy"] = (td, sd)
    fill = out["fill_time"] = fill_time(jump, sd)
    peak = []
    t0, s = td, sd
    if fill > 0:
        f = _rhs(jump, "inflation", td, fill)
        r = solve_ivp(f, (td, td + fill), s, events=[_level(jump.ground_elevation)], dense_output=True, **OPTS)
        peak.append(
            _peaks(
                lambda t, f=f, sol=r.sol: _force(f, jump, t, sol(t), "inflation", ((t - td) / fill) ** PFLANZ_J),
                td,
                r.t[-1],
            )
        )
        t0, s = r.t[-1], r.y[:, -1]
        out["opened"] = (t0, s)
        if r.status == 1:  # landed during the inflation
            out["landing"] = (t0, s)
            out["peak_force"] = max(drag for drag, _ in peak)
            out["peak_load"] = max(load for _, load in peak)
            return out
    f = _rhs(jump, "open")
    r = solve_ivp(
        f, (t0, min(jump.duration, 1e4)), s, events=[_level(jump.ground_elevation)], dense_output=True, **OPTS
    )
    peak.append(_peaks(lambda t, f=f, sol=r.sol: _force(f, jump, t, sol(t)), t0, min(r.t[-1], t0 + 5)))
    out["landing"] = (r.t[-1], r.y[:, -1])
    out["peak_force"] = max(drag for drag, _ in peak)
    out["peak_load"] = max(load for _, load in peak)
    return out


# --- a jump under a gliding canopy ------------------------------------------------------------------

#: Standard gravity, with which a gliding canopy's reference mass weighs (CGPM 1901) [m/s²].
G0 = 9.80665


def _glide_air(jump):
    """The wind ``(w_x, w_z)`` and the density as functions of the altitude, from the published formulas.

    :func:`wind` (a table, a uniform wind, a power or log profile, veered)
    and :func:`_density` (the ICAO atmosphere, or the jump's
    constant density).
    """
    return functools.partial(wind, jump), functools.partial(_density, jump)


def glide_jump(jump, canopy_numbers, programme, fill=0.0, samples=20001, start=None):
    """A jump under a gliding canopy by scipy, from the canopy's published numbers.

    Free fall (the jump's lumped coefficient) to the deploy time; then, for
    `fill` seconds, the canopy inflates: its drag coefficient grows from the
    free fall's to the canopy's ``½ρ·C_D S`` and its lift from 0 to
    ``E·½ρ·C_D S`` as Pflanz's ``(s/t_f)^j`` (:data:`PFLANZ_J`), the heading
    held at the programme's first; then the glide, the programme's clock
    starting at full inflation.

    Parameters
    ----------
    canopy_numbers : (V0, E, rho0, m_ref)
        Trim airspeed [m/s], glide ratio [-], the density they hold at
        [kg/m³], the mass they hold for [kg] (weighing ``m_ref·g0``).
    programme : sequence of (t, degrees)
        The heading programme, times since full inflation.
    fill : float
        Fill time [s].
    start : sequence of 6 floats, optional
        The state ``(x, y, z, vx, vy, vz)`` [m, m/s] the glide starts from at
        the deploy time, in place of the free fall from the exit (a canopy
        opened at a height, as the guidance's flight is).

    Returns
    -------
    dict
        ``landing`` ``(t, x, z, vx, vy, vz)``; ``solutions``: the dense
        solutions of the pieces, in time order; ``peak_force`` [N] and
        ``t_peak`` [s]: the largest aerodynamic force on the jumper,
        ``m·|a + g·ŷ|``, sampled at `samples` points over the fill and the
        5 s after it.
    """
    v0, e, rho0, m_ref = canopy_numbers
    s0 = v0 / e
    u0 = math.hypot(v0, s0)
    cds = 2.0 * m_ref * G0 * s0 / (rho0 * u0**3)  # drag area of the canopy's trim balance
    m, g, t_deploy = jump.jumper.mass, jump.gravity, jump.flat["deploy_time"]
    t_open = t_deploy + fill
    rows = np.asarray(programme, dtype=float)
    wind, density = _glide_air(jump)
    lumped, area = jump.flat["drag_freefall"], jump.flat["freefall_drag_area"]

    def heading(t):
        return math.radians(np.interp(t - t_open, rows[:, 0], rows[:, 1]))

    def rate(t):
        k = np.searchsorted(rows[:, 0], t - t_open, side="right") - 1
        if k < 0 or k >= len(rows) - 1:
            return 0.0
        return math.radians((rows[k + 1, 1] - rows[k, 1]) / (rows[k + 1, 0] - rows[k, 0]))

    def free_c(y):
        return lumped if lumped is not None else 0.5 * area * density(y)

    def free(t, s):
        x, y, z, vx, vy, vz = s
        wx, wz = wind(y)
        ux, uz = vx - wx, vz - wz
        u = math.sqrt(ux * ux + vy * vy + uz * uz)
        c = free_c(y)
        return [vx, vy, vz, -c * u * ux / m, -g - c * u * vy / m, -c * u * uz / m]

    def glide(t, s):
        x, y, z, vx, vy, vz = s
        wx, wz = wind(y)
        ux, uz = vx - wx, vz - wz
        u = math.sqrt(ux * ux + vy * vy + uz * uz)
        full = 0.5 * density(y) * cds
        if t < t_open:  # inflating
            f = ((t - t_deploy) / fill) ** PFLANZ_J
            cd, cl = free_c(y) + f * (full - free_c(y)), f * e * full
        else:
            cd, cl = full, e * full
        psi, r = heading(t), rate(t)
        hx, hz = math.cos(psi), math.sin(psi)
        along, across = ux * hx + uz * hz, uz * hx - ux * hz
        side = m * r * along - cl * u * across
        fx = -cd * u * ux - cl * u * vy * hx - side * hz
        fy = -cd * u * vy + cl * u * along
        fz = -cd * u * uz - cl * u * vy * hz + side * hx
        return [vx, vy, vz, fx / m, fy / m - g, fz / m]

    def ground(t, s):
        return s[1] - jump.ground_elevation

    ground.terminal = True
    if start is None:
        state = [0.0, jump.exit.altitude, 0.0, jump.exit.speed, -jump.exit.descent_rate, 0.0]
        first = solve_ivp(free, (0.0, t_deploy), state, dense_output=True, **OPTS)
        state = first.y[:, -1]
        solutions = [first]
    else:
        state, solutions = np.asarray(start, dtype=float), []
    # piecewise: the law changes at full inflation, the turn rate at each row of the programme
    edges = ([t_open] if fill > 0.0 else []) + [t_open + t for t in rows[:, 0] if t > 0.0] + [t_open + 5000.0]
    t0 = t_deploy
    out = {}
    for t1 in edges:
        sol = solve_ivp(glide, (t0, t1), state, events=ground, dense_output=True, **OPTS)
        solutions.append(sol)
        if sol.t_events[0].size:
            out["landing"] = (float(sol.t_events[0][0]), *(float(v) for v in sol.y_events[0][0][[0, 2, 3, 4, 5]]))
            break
        state, t0 = sol.y[:, -1], t1
    else:
        raise AssertionError("no landing")
    out["solutions"] = solutions

    def at(t):
        for sol in solutions:
            if sol.t[0] <= t <= sol.t[-1]:
                return sol.sol(t)
        if t > solutions[-1].t[-1]:  # a hair past the landing: the last piece's interpolant
            return solutions[-1].sol(t)
        raise ValueError(f"t = {t} is outside the solution")

    # the peak: sampled densely from the deploy over the fill and 5 s of the glide
    end = min(out["landing"][0], t_open + 5.0)
    times = np.linspace(t_deploy, end, samples)
    states = np.empty((6, samples))
    for sol in solutions[1:]:
        inside = (times >= sol.t[0]) & (times <= sol.t[-1])
        if inside.any():
            states[:, inside] = sol.sol(times[inside])
    peak, t_peak = 0.0, t_deploy
    for t, s in zip(times, states.T, strict=True):
        a = glide(t, s)
        force = m * math.sqrt(a[3] ** 2 + (a[4] + g) ** 2 + a[5] ** 2)
        if force > peak:
            peak, t_peak = force, float(t)
    out["peak_force"], out["t_peak"] = peak, t_peak
    out["state"] = at
    return out
