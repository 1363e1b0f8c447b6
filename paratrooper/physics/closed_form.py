"""Exact solution of the report's equations for piecewise-constant drag.

The report's drag law acts on each axis separately,

.. math::

    m\\,\\dot v_x = -c\\,v_x|v_x|, \\qquad m\\,\\dot v_y = -m g - c\\,v_y|v_y|,

so for constant ``c`` each axis has a closed form. With ``k = c/m``, a jumper
moving forward (``v_x ≥ 0``) and falling (``v_y ≤ 0``, downward speed
``u = -v_y``, terminal speed ``u_t = sqrt(g/k)``, ``τ = g t/u_t``):

.. math::

    v_x = \\frac{v_{x0}}{1 + k v_{x0} t}, \\qquad
    x = x_0 + \\frac{1}{k}\\ln(1 + k v_{x0} t),

    u = u_t \\tanh(τ + a),\\; a = \\operatorname{artanh}(u_0/u_t)
    \\quad (u_0 < u_t),

    u = u_t \\coth(τ + a),\\; a = \\operatorname{artanh}(u_t/u_0)
    \\quad (u_0 > u_t),

with the fall distance ``(u_t²/g)·ln(cosh(τ+a)/cosh a)`` or
``(u_t²/g)·ln(sinh(τ+a)/sinh a)``. A jumper who starts climbing (``v_y > 0``,
out of a climbing aircraft) has gravity and drag both against the motion:
with ``b = arctan(v_{y0}/u_t)`` the climb lasts until ``τ = b``,

.. math::

    v_y = u_t \\tan(b - τ), \\qquad
    y = y_0 + \\frac{u_t^2}{g}\\ln\\frac{\\cos(b - τ)}{\\cos b},

and the fall from that apex is the fall from rest. The tests use this module
as the oracle; users can use it as a check of a simulation. Like a
simulation, the jump stops at the ground: past the landing, the values at
the landing.

References
----------
.. [1] Sharma, M. (2021). Prediction of Position and Velocity of a
   Paratrooper in 2D. Summer training report, ADRDE Agra, eqs. (1)-(5).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from paratrooper.errors import ParameterError
from paratrooper.physics.state import State
from paratrooper.validation import check_limited, check_number, kind_shown, number_array, shown

_LOG2 = math.log(2.0)


def _log_cosh(z: NDArray[np.float64]) -> NDArray[np.float64]:
    a = np.abs(z)
    return a + np.log1p(np.exp(-2.0 * a)) - _LOG2


def _log_sinh(z: NDArray[np.float64]) -> NDArray[np.float64]:
    # only called with z > 0; expm1 keeps a z near 0 (a start far above terminal speed) finite
    return z + np.log(-np.expm1(-2.0 * z)) - _LOG2


def _vertical(tau: NDArray[np.float64], u0: float, ut: float) -> tuple[NDArray, NDArray]:
    """Downward speed and fall distance scaled by ``u_t`` and ``u_t²/g``."""
    if u0 < 0:
        b = math.atan(-u0 / ut)
        rising = tau < b
        up = np.minimum(tau, b)
        climb_speed, climb_distance = -np.tan(b - up), math.log(math.cos(b)) - np.log(np.cos(b - up))
        fall_speed, fall_distance = _vertical(np.maximum(tau - b, 0.0), 0.0, ut)
        return (
            np.where(rising, climb_speed, fall_speed),
            np.where(rising, climb_distance, math.log(math.cos(b)) + fall_distance),
        )
    if u0 < ut:
        a = math.atanh(u0 / ut)
        return np.tanh(tau + a), _log_cosh(tau + a) - _log_cosh(np.asarray(a))
    if u0 > ut:
        a = math.atanh(ut / u0)
        return 1.0 / np.tanh(tau + a), _log_sinh(tau + a) - _log_sinh(np.asarray(a))
    return np.ones_like(tau), tau


def vertical_fall(tau: ArrayLike, u0: float, ut: float, gravity: float) -> tuple[NDArray, NDArray]:
    """Downward speed [m/s] and distance fallen [m] `tau` [s] after a downward speed `u0` [m/s].

    The vertical axis of :func:`phase` alone, under quadratic drag of
    terminal speed `ut` [m/s] and `gravity` [m/s²]: a climbing start
    (``u0 < 0``) rises to its apex first, a start faster than `ut` slows
    toward it (the module's notes).
    """
    tau = _times(tau, "tau")
    u0, ut, gravity = _fall_inputs(u0, ut, gravity)
    speed, distance = _vertical(gravity * tau / ut, u0, ut)
    return ut * speed, ut**2 / gravity * distance


def _fall_inputs(u0: Any, ut: Any, gravity: Any) -> tuple[float, float, float]:
    """A vertical fall's start speed, terminal speed and gravity checked, each named by its argument."""
    return (
        check_number("u0", u0, "m/s"),
        check_number("ut", ut, "m/s", low=0.0),
        check_number("gravity", gravity, "m/s²", low=0.0),
    )


def time_to_speed(u0: float, u1: float, ut: float, gravity: float) -> float:
    """Time [s] from a downward speed `u0` to `u1` [m/s] under :func:`vertical_fall`'s drag (both below `ut`).

    Notes
    -----
    From the apex, ``T(u) = (u_t/g)·artanh(u/u_t)`` falling and
    ``(u_t/g)·arctan(u/u_t)`` (negative) climbing; the time is
    ``T(u₁) − T(u₀)``, negative where `u1` comes before `u0`.
    """
    u0, ut, gravity = _fall_inputs(u0, ut, gravity)
    u1 = check_number("u1", u1, "m/s")
    for name, speed in (("u0", u0), ("u1", u1)):
        if not speed < ut:
            raise ParameterError(name, f"must be below the terminal speed ut = {ut:g} m/s, got {speed:g}")

    def since_apex(u: float) -> float:
        return ut / gravity * (math.atanh(u / ut) if u >= 0.0 else math.atan(u / ut))

    return since_apex(u1) - since_apex(u0)


def phase(t: ArrayLike, start: State, drag: float, mass: float, gravity: float) -> dict[str, NDArray]:
    """State at times `t` [s] of one phase of constant lumped drag [kg/m].

    The phase starts at `start` (which must have ``vx ≥ 0``; ``vy`` may be
    either way). Returns arrays ``t, x, y, vx, vy, v``.
    """
    if start.vx < 0:
        raise ValueError("the closed form needs vx >= 0 at the start of a phase")
    t = np.asarray(t, dtype=float)
    s = t - start.t
    k = drag / mass
    vx = start.vx / (1.0 + k * start.vx * s)
    x = start.x + np.log1p(k * start.vx * s) / k
    ut = math.sqrt(gravity / k)
    speed, distance = _vertical(gravity * s / ut, -start.vy, ut)
    vy = -ut * speed
    y = start.y - ut**2 / gravity * distance
    return {"t": t, "x": x, "y": y, "vx": vx, "vy": vy, "v": np.hypot(vx, vy)}


def state_at(t: float, start: State, drag: float, mass: float, gravity: float) -> State:
    """The state at one time `t` [s] of a phase (see :func:`phase`)."""
    r = phase(np.array([t]), start, drag, mass, gravity)
    return State(t=t, x=float(r["x"][0]), y=float(r["y"][0]), vx=float(r["vx"][0]), vy=float(r["vy"][0]))


def fall_time(distance: float, start: State, drag: float, mass: float, gravity: float) -> float:
    """Time [s] after ``start.t`` to fall `distance` [m] with constant drag.

    The inverse of the fall distance above: ``τ + a = arcosh(cosh a ·
    exp(g d/u_t²))`` for ``u0 < u_t`` (``arsinh``/``sinh`` for ``u0 > u_t``),
    evaluated in logarithms so that long falls do not overflow. A climbing
    start first rises to its apex and falls back past the start; a negative
    `distance` is then a level above the start, passed on the way down.

    Raises
    ------
    ValueError
        For a climbing start and a level above its apex, which it never reaches.
    """
    k = drag / mass
    ut = math.sqrt(gravity / k)
    u0 = -start.vy
    if u0 < 0:
        b = math.atan(-u0 / ut)
        apex = dataclasses.replace(start, vy=0.0)
        rise = -(ut**2) / gravity * math.log(math.cos(b))
        if distance + rise < 0.0:
            raise ValueError(f"a level {-distance:g} m above the start is above the climb's apex, {rise:g} m up")
        return b * ut / gravity + fall_time(distance + rise, apex, drag, mass, gravity)
    log_x = gravity * distance / ut**2
    if u0 < ut:
        a = math.atanh(u0 / ut)
        big = float(_log_cosh(np.asarray(a))) + log_x
        total = big + math.log1p(math.sqrt(-math.expm1(-2.0 * big))) if big > 0 else 0.0
    elif u0 > ut:
        a = math.atanh(ut / u0)
        big = float(_log_sinh(np.asarray(a))) + log_x
        total = big + math.log1p(math.sqrt(1.0 + math.exp(-2.0 * big)))
    else:
        return distance / ut
    return (total - a) * ut / gravity


#: What the closed form models, for the message that refuses a jump it does not.
MODELLED = (
    "only the report's jump (lumped drag_freefall and drag_open, a deploy by deploy_time alone, "
    "an instant opening with no added mass, the 'component' drag law, no wind, constant gravity)"
)


def _times(t: ArrayLike, name: str = "t") -> NDArray[np.float64]:
    """`t` as an array of finite times from the start [s], or a :class:`ParameterError` naming `name`."""
    times = number_array(t)  # numpy would read "90" as a time, and True as 1 s
    if times is None:
        raise ParameterError(name, f"must be a time or an array of times [s], got {shown(t)}")
    bad = ~np.isfinite(times) | (times < 0.0)
    if np.any(bad):
        check_number(name, float(times[bad].flat[0]), "s", low=0.0, low_inclusive=True)  # raises, by the one rule
    return times


def _landing(
    exit_state: State, ground: float, mass: float, gravity: float, drag: tuple[float, float], deploy: float
) -> float:
    """Time of the landing on the ground at altitude `ground` [s], from the exit, the `drag` before and after `deploy`."""
    pull = state_at(deploy, exit_state, drag[0], mass, gravity)
    if pull.y <= ground:  # a landing in free fall
        return fall_time(exit_state.y - ground, exit_state, drag[0], mass, gravity)
    return deploy + fall_time(pull.y - ground, pull, drag[1], mass, gravity)


def closed_form(
    t: ArrayLike,
    *,
    altitude: float,
    aircraft_speed: float,
    mass: float,
    gravity: float,
    drag_freefall: float,
    drag_open: float,
    deploy_time: float,
    exit_descent_rate: float = 0.0,
    ground_elevation: float = 0.0,
) -> dict[str, NDArray]:
    """Exact report-law trajectory at times `t` [s] for a drag step at `deploy_time`.

    Parameters
    ----------
    t : float or array_like
        Times after the exit [s], from 0.
    altitude, aircraft_speed, mass, gravity, drag_freefall, drag_open, deploy_time, exit_descent_rate : float
        Those of :class:`paratrooper.Jump` (SI units), each checked by the
        jump's own rule (:data:`paratrooper.validation.LIMITS`): the exit
        altitude [m], the aircraft's speed [m/s], the mass [kg], the
        gravitational acceleration [m/s²], the lumped drag coefficients
        before and after the deploy [kg/m], the deploy time [s] and the
        jumper's speed downward at exit [m/s].
    ground_elevation : float, optional
        Altitude of the ground [m] (default 0, the jump's); the exit is above it.

    Returns
    -------
    dict of str to ndarray
        ``t, x, y, vx, vy, v`` at the times `t`. The jump stops at the
        ground, as a simulation does: at a time after the landing every
        array holds its value at the landing (the point on the ground, the
        velocity of the impact), never an altitude below the ground.

    Raises
    ------
    ParameterError
        Naming the parameter, for a value outside its rule (the jump's:
        :data:`paratrooper.validation.LIMITS`, the exit above the ground)
        or a time that is not a finite number from 0.

    Notes
    -----
    The landing is the root of the altitude on the ground: the fall time
    (:func:`fall_time`) from the exit, or from the deploy if it comes first.
    """
    ground = check_limited("ground_elevation", ground_elevation)
    altitude = check_limited("altitude", altitude, low=ground)
    numbers = {
        name: check_limited(name, value)
        for name, value in (
            ("aircraft_speed", aircraft_speed),
            ("exit_descent_rate", exit_descent_rate),
            ("mass", mass),
            ("gravity", gravity),
            ("drag_freefall", drag_freefall),
            ("drag_open", drag_open),
            ("deploy_time", deploy_time),
        )
    }
    mass, gravity, deploy_time = numbers["mass"], numbers["gravity"], numbers["deploy_time"]
    drag = (numbers["drag_freefall"], numbers["drag_open"])
    t = _times(t)
    exit_state = State(t=0.0, x=0.0, y=altitude, vx=numbers["aircraft_speed"], vy=0.0 - numbers["exit_descent_rate"])
    deploy = state_at(deploy_time, exit_state, drag[0], mass, gravity)
    before = phase(t, exit_state, drag[0], mass, gravity)
    after = phase(np.maximum(t, deploy_time), deploy, drag[1], mass, gravity)
    result = {key: np.where(t <= deploy_time, before[key], after[key]) for key in before}
    landed = result["y"] < ground
    if np.any(landed):  # the jump stops at the ground: past the landing, the landing's values
        at = _landing(exit_state, ground, mass, gravity, drag, deploy_time)
        opened = at > deploy_time
        landing = phase([at], deploy if opened else exit_state, drag[1] if opened else drag[0], mass, gravity)
        landing["y"][0] = ground
        landed |= t > at
        for key in ("x", "y", "vx", "vy", "v"):
            result[key] = np.where(landed, landing[key][0], result[key])
    return result


def jump_closed_form(jump: Any, t: ArrayLike) -> dict[str, NDArray]:
    """:func:`closed_form` for a :class:`paratrooper.Jump` at times `t` [s].

    Parameters
    ----------
    jump : Jump
        A jump of the report's model (:attr:`paratrooper.Jump.is_report_model`)
        under constant gravity.
    t : float or array_like
        Times after the exit [s], from 0; past the landing on the jump's
        ground, the landing's values (:func:`closed_form`).

    Returns
    -------
    dict of str to ndarray
        ``t, x, y, vx, vy, v`` at the times `t`.

    Raises
    ------
    ParameterError
        Naming what the closed form does not model (drag given as areas or
        a gliding canopy, a deploy by altitude, a fill time, wind, the
        ``"vector"`` law, inverse-square gravity), or a time that is not a
        finite number from 0 (:func:`closed_form`).
    TypeError
        If `jump` is not a :class:`paratrooper.Jump`.
    """
    try:
        modelled = jump.is_report_model and jump.gravity_model == "constant"
    except AttributeError:
        raise TypeError(f"jump must be a paratrooper.Jump, got {kind_shown(jump)}") from None
    if not modelled:
        name, has = _unmodelled(jump)
        raise ParameterError(name, f"the closed form models {MODELLED}; this jump has {has}")
    return closed_form(
        t,
        altitude=jump.exit.altitude,
        aircraft_speed=jump.exit.speed,
        mass=jump.jumper.mass,
        gravity=jump.gravity,
        drag_freefall=jump.flat["drag_freefall"],
        drag_open=jump.flat["drag_open"],
        deploy_time=jump.flat["deploy_time"],
        exit_descent_rate=jump.exit.descent_rate,
        ground_elevation=jump.ground_elevation,
    )


def _unmodelled(jump: Any) -> tuple[str, str]:
    """The first parameter of `jump` that the closed form does not model, and all it has that it does not model."""
    flat = jump.flat
    canopy = (
        ("glide_canopy", "a gliding canopy")
        if flat["glide_canopy"] is not None
        else ("canopy_diameter", "a canopy given by its size")
    )
    found = [
        (name, what)
        for name, what, applies in (
            ("freefall_drag_area", "a free-fall drag area", flat["drag_freefall"] is None),
            (*canopy, flat["drag_open"] is None),
            ("deploy_altitude", "a deploy by altitude", flat["deploy_altitude"] is not None),
            ("aad_altitude", "an automatic activation device", flat["aad_altitude"] is not None),
            ("fill_time", f"a fill time of {jump.canopy.fill_time!r}", jump.canopy.fill_time != 0.0),
            ("added_mass", f"an added mass of {jump.canopy.added_mass!r}", jump.canopy.added_mass_terms != (0.0, 0.0)),
            ("wind", "wind", jump.has_wind),
            ("drag_law", f"the {jump.drag_law!r} drag law", jump.drag_law != "component"),
            ("gravity_model", f"{jump.gravity_model!r} gravity", jump.gravity_model != "constant"),
        )
        if applies
    ]
    if not found:  # a rule of Jump.is_report_model that this list does not know yet
        return "jump", "a model other than the report's"
    return found[0][0], " and ".join(what for _, what in found)
