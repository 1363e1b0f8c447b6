"""The equations of motion, declared once on a GEKKO model for any IMODE.

:func:`declare_motion` writes the point-mass equations of a jumper on a
GEKKO model from its state variables and from whatever the physical
quantities are on that model: plain numbers or ``Const`` in a simulation
(IMODE 4), ``FV`` with ``STATUS = 1`` in an estimation (IMODE 5), or any
GEKKO expression (a density spline, an inflation law, a gliding canopy's
lift and side force through `lift`). The simulation runner
(:func:`paratrooper.gekko.build.build_model`) and the fit to a real log
declare their motion through it, and so does the guidance of a gliding
canopy (IMODE 6, :mod:`paratrooper.gekko.guide`): it builds the runner's own
model of the open canopy, whose `lift` depends on the heading, and makes
the heading's rate its ``MV``; the guided landing is then the simulated one.

:func:`point_mass_rates` is the same right-hand side in numbers, for the
numpy side (the grid prediction and the opening's peak, integrated by
scipy's ``solve_ivp``), with the drag of :func:`air_drag`, written once over
an operations namespace: ``math`` or numpy for numbers, the GEKKO model for
GEKKO expressions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from paratrooper.physics.algebra import minus

#: Regularisation of ``|v|`` as ``sqrt(v² + ε²)`` [m/s]. It keeps the drag
#: term ``c·v·|v|`` differentiable at ``v = 0``; it changes the drag force by
#: at most ``c·ε²``, below 1e-11 N for any jump here.
ABS_EPSILON = 1e-6

DRAG_LAWS: tuple[str, ...] = ("component", "vector")


@dataclass(frozen=True)
class Motion:
    """Handles on the quantities :func:`declare_motion` declared.

    Attributes
    ----------
    Fx, Fy : GEKKO Intermediate
        Drag plus gravity along x (along track) and y (up) [N].
    Fz : GEKKO Intermediate or None
        Drag across the track [N], when the model has the z axis.
    v : GEKKO Intermediate or None
        Speed over the ground [m/s] (None if not declared).
    airspeed : GEKKO Intermediate or None
        Speed relative to the air [m/s] (vector law only).
    """

    Fx: Any
    Fy: Any
    Fz: Any
    v: Any
    airspeed: Any


def air_drag(
    ops: Any,
    drag: Any,
    ux: Any,
    uy: Any,
    uz: Any = None,
    law: str = "vector",
    keep: Callable[[Any], Any] | None = None,
) -> tuple[Any, Any, Any, Any]:
    """The drag force on the air-relative velocity ``u``, and the airspeed, in any operations namespace.

    Parameters
    ----------
    ops : module or GEKKO
        Where ``sqrt`` comes from: ``math`` for floats, ``numpy`` for arrays,
        the GEKKO model for GEKKO expressions.
    drag : float, array or GEKKO quantity
        Lumped drag coefficient ``c`` [kg/m].
    ux, uy, uz : float, array or GEKKO quantity
        Air-relative velocity along x, y (up) and z [m/s]; `uz` None for a model without the z axis.
    law : {"vector", "component"}
        As for :func:`declare_motion`.
    keep : callable, optional
        Applied to the airspeed before it is used (``m.Intermediate`` on a
        GEKKO model, so that the solver evaluates it once a node); default none.

    Returns
    -------
    Dx, Dy, Dz : same kind as the inputs
        Drag along each axis [N] (`Dz` None without the z axis).
    airspeed : same kind, or None
        ``|u|`` regularised by :data:`ABS_EPSILON` [m/s] (vector law; None for the component law).

    Notes
    -----
    ``D_i = −c·|u|·u_i`` with ``|u| = √(u_x² + u_y² + u_z² + ε²)`` (vector
    law), ``D_i = −c·u_i·√(u_i² + ε²)`` (component law), ``ε`` = :data:`ABS_EPSILON`.
    """
    if law == "vector":
        squares = ux**2 + uy**2
        if uz is not None:
            squares = squares + uz**2
        airspeed = ops.sqrt(squares + ABS_EPSILON**2)
        if keep is not None:
            airspeed = keep(airspeed)
        return (
            -drag * airspeed * ux,
            -drag * airspeed * uy,
            (-drag * airspeed * uz if uz is not None else None),
            airspeed,
        )
    if law == "component":

        def signed(u: Any) -> Any:
            return u * ops.sqrt(u**2 + ABS_EPSILON**2)

        return -drag * signed(ux), -drag * signed(uy), (-drag * signed(uz) if uz is not None else None), None
    from paratrooper.errors import ParameterError

    raise ParameterError("drag_law", f"must be one of {', '.join(DRAG_LAWS)}, got {law!r}")


def point_mass_rates(
    ops: Any,
    state: Any,
    *,
    mass: Any,
    gravity: Any,
    drag: Any,
    law: str = "vector",
    wind: tuple[Any, Any] = (0.0, 0.0),
    inertia: Any = None,
) -> tuple[Any, Any, Any, Any, Any, Any]:
    """The time derivative of the point-mass state ``(x, y, z, vx, vy, vz)``, in numbers: the equations of :func:`declare_motion`.

    Parameters
    ----------
    ops : module
        ``math`` for a state of floats, ``numpy`` for a state of arrays (many states at once).
    state : sequence
        ``(x, y, z, vx, vy, vz)`` [m], [m/s].
    mass, gravity, drag, law, wind, inertia
        As for :func:`declare_motion` [kg], [m/s²], [kg/m], -, [m/s], [kg].

    Returns
    -------
    tuple
        ``(dx/dt, dy/dt, dz/dt, dvx/dt, dvy/dt, dvz/dt)`` [m/s], [m/s²].

    Notes
    -----
    ``M·dv/dt = −m·g·ŷ + D(v − w)`` and ``dx/dt = v`` with the drag of
    :func:`air_drag` and ``M`` the inertia (the mass unless an added mass is given).
    """
    _, _, _, vx, vy, vz = state
    wx, wz = wind
    dx, dy, dz, _ = air_drag(ops, drag, vx - wx, vy, vz - wz, law)
    inertia = mass if inertia is None else inertia
    return vx, vy, vz, dx / inertia, (dy - mass * gravity) / inertia, dz / inertia


def declare_motion(
    m: Any,
    *,
    x: Any,
    y: Any,
    vx: Any,
    vy: Any,
    mass: Any,
    gravity: Any,
    drag: Any,
    law: str = "vector",
    wind: tuple[Any, Any] = (0.0, 0.0),
    z: Any = None,
    vz: Any = None,
    inertia: Any = None,
    time_scale: Any = None,
    lift: Callable[[Any, Any, Any, Any], tuple[Any, Any, Any]] | None = None,
    speed: bool = True,
) -> Motion:
    """Declare the equations of motion of a point-mass jumper on `m`.

    Parameters
    ----------
    m : GEKKO
        The model; its IMODE is whatever the caller chose.
    x, y, vx, vy : GEKKO Var (or SV, CV)
        Position along the track and altitude [m], their velocities [m/s].
    mass : float or GEKKO quantity
        Mass on which gravity acts [kg].
    gravity : float or GEKKO quantity
        Gravitational acceleration [m/s²] (an expression of `y` if it varies).
    drag : float or GEKKO quantity
        Lumped drag coefficient ``c = ½·ρ·C_D·S`` [kg/m]: a number, an FV to
        estimate, an MV to control, or an expression of `y` and time.
    law : {"component", "vector"}
        ``"component"``: the report's drag on each axis, ``-c·u_i·|u_i|``;
        ``"vector"``: drag along the air-relative velocity, ``-c·|u|·u_i``.
    wind : (float or GEKKO quantity, float or GEKKO quantity)
        Horizontal wind along x and z [m/s]; needs the vector law unless zero.
    z, vz : GEKKO Var, optional
        The cross-range axis (right of the track) [m], [m/s].
    inertia : float or GEKKO quantity, optional
        Mass that the forces accelerate [kg], when it differs from `mass`
        (a canopy's added air mass); default `mass`.
    time_scale : GEKKO quantity, optional
        ``dt/dτ`` when the model's time ``τ`` is scaled (a free end time:
        ``τ`` from 0 to 1 and ``t = t₀ + τ·T``); every derivative is then
        multiplied by it. Default: the model's time is the time.
    lift : callable, optional
        Aerodynamic forces besides the drag [N] (a gliding canopy's lift and
        side force), as ``lift(u_x, u_y, u_z, |u|) -> (L_x, L_y, L_z)`` of
        the air-relative velocity; needs the vector law and the z axis.
    speed : bool
        Declare the speed over the ground as an intermediate (``Motion.v``);
        False for a model that never reads it, which APMonitor then does
        not evaluate at every node.

    Returns
    -------
    Motion
        The forces and speeds declared, as GEKKO intermediates.

    Notes
    -----
    With ``u = v - w`` the velocity relative to the air (no vertical wind),

    .. math::

        M\\,\\dot v_x = F_x, \\quad M\\,\\dot v_y = F_y, \\quad
        \\dot x = v_x, \\quad \\dot y = v_y,

    with ``F_y = -m g + D_y`` and the drag ``D_i = -c\\,|u|\\,u_i`` (vector
    law) or ``D_i = -c\\,u_i|u_i|`` (component law, the report's [1]_),
    ``M`` the inertia (``m`` unless an added mass is given).

    References
    ----------
    .. [1] Sharma, M. (2021). Prediction of Position and Velocity of a
       Paratrooper in 2D. Summer training report, ADRDE Agra, Appendix A.
    """
    wx, wz = wind
    ux = minus(vx, wx)
    uz = minus(vz, wz) if vz is not None else None
    # the drag law written once, for numbers and for GEKKO (|u| kept as one intermediate)
    drag_x, drag_y, drag_z, airspeed = air_drag(m, drag, ux, vy, uz, law, keep=m.Intermediate)
    if lift is not None:
        if airspeed is None or uz is None:
            from paratrooper.errors import ParameterError

            raise ParameterError("drag_law", "a lift needs the 'vector' law and the cross-range axis")
        lift_x, lift_y, lift_z = lift(ux, vy, uz, airspeed)
        drag_x, drag_y, drag_z = drag_x + lift_x, drag_y + lift_y, drag_z + lift_z
    inertia = mass if inertia is None else inertia
    # Forces and speed are explicit intermediates, not solver variables: the
    # solver then carries only the states. Measured on a landing solve, this
    # took the time from 0.19 s to 0.16 s with the same answer.
    Fx = m.Intermediate(drag_x)
    Fy = m.Intermediate(-mass * gravity + drag_y)

    def rate(value: Any) -> Any:
        return value if time_scale is None else time_scale * value

    equations = [inertia * vx.dt() == rate(Fx), inertia * vy.dt() == rate(Fy), x.dt() == rate(vx), y.dt() == rate(vy)]
    Fz = None
    if z is not None:
        Fz = m.Intermediate(drag_z)
        equations += [inertia * vz.dt() == rate(Fz), z.dt() == rate(vz)]
    v = None
    if speed:
        v = m.Intermediate(m.sqrt(vx**2 + vy**2 + vz**2) if vz is not None else m.sqrt(vx**2 + vy**2))
    m.Equations(equations)
    return Motion(Fx=Fx, Fy=Fy, Fz=Fz, v=v, airspeed=airspeed)
