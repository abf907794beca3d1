"""Equations of motion of the multibody bump model (sec. 2.9, eq. 27–31).

The rigid unit (platform + cargo m_G with I_G, running-gear point masses m_A and m_B)
turns about the spherical joint at the coupling C, which is fixed in space. The world
frame is the ground's: x right, y forward, z normal to the ground plane z = 0. Gravity is
the effective field f of the operating conditions (:mod:`rollover_core.conditions`), a
vector in that frame; (0, 0, −g) on level, still ground. Its state is

    y = (q0, q1, q2, q3, ω_x, ω_y, ω_z)

with q the unit quaternion that rotates body vectors into the world frame and ω the
angular velocity in body axes [rad/s]. Body axes are the model frame's axes at rest, so
q = (1, 0, 0, 0) is the unit standing on level ground.

The model functions here (:func:`rhs`, :func:`observe`, and :func:`jacobian`, the exact
derivative of :func:`rhs` for the integrator) are written as plain scalar Python on
purpose: the same source is compiled by numba for the fast integrator (:mod:`.rosenbrock`)
and run as it is for the straightforward reference path (scipy ``solve_ivp``). The
helpers they share (:func:`rotation_matrix` and those after it, which hold the parts of
:func:`rhs` that :func:`jacobian` differentiates) are ``register_jitable``: compiled into
them under numba, plain Python otherwise, so both versions are the same model, evaluated
the same way.

All numbers of the unit and the contact law travel in one flat float array ``params``;
the ``P_*`` constants below are its layout (see :func:`pack_params`).
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

# Layout of the parameter vector (indices into ``params``).
P_S_A = 0  # 0..2: A relative to C, body axes [m]
P_S_B = 3  # 3..5: B relative to C [m]
P_S_G = 6  # 6..8: G relative to C [m]
P_J = 9  # 9..17: inertia about C, body axes, row-major [kg·m²]
P_J_INV = 18  # 18..26: its inverse [1/(kg·m²)]
P_M_A = 27  # running-gear mass at A [kg]
P_M_B = 28  # running-gear mass at B [kg]
P_M_G = 29  # platform + cargo mass [kg]
P_FIELD = 30  # 30..32: effective field f, the gravity of the run, world axes [m/s²]
P_K = 33  # tyre stiffness k [N/m]
P_C = 34  # tyre damping c [N·s/m]
P_FC = 35  # Coulomb level F_C, relative to breakaway [-]
P_FV = 36  # viscous coefficient f, relative to breakaway [s/m]
P_VTH = 37  # velocity threshold v_th [m/s]
P_CV = 38  # transition coefficient c_v [s/m]
P_CBRK = 39  # breakaway coefficient c_brk [-]
P_R_C = 40  # 40..42: C in the world frame [m]
P_UP_FRAME = 43  # 43..51: rows x', y', ê of a frame whose z is the effective up ê = −f/|f|
N_PARAMS = 52

N_STATE = 7

# Layout of the auxiliary outputs written by :func:`rhs`.
AUX_FZ_A = 0  # normal force at A [N]
AUX_FZ_B = 1  # normal force at B [N]
AUX_Z_A = 2  # height of pivot A [m]
AUX_Z_B = 3  # height of pivot B [m]
AUX_PEN_A = 4  # tyre compression at A, ground minus wheel, negative when airborne [m]
AUX_PEN_B = 5
AUX_FRICTION_A = 6  # friction force magnitude at A [N]
AUX_FRICTION_B = 7
N_AUX = 8


@register_jitable
def rotation_matrix(y):
    """Body → world rotation matrix of the state's quaternion, row by row (9 floats).

    The integrator lets |q| drift between renormalisations; the rotation must not, so q
    is normalised here.
    """
    q0 = y[0]
    q1 = y[1]
    q2 = y[2]
    q3 = y[3]
    inv_norm = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    a0 = q0 * inv_norm
    a1 = q1 * inv_norm
    a2 = q2 * inv_norm
    a3 = q3 * inv_norm
    return (
        1.0 - 2.0 * (a2 * a2 + a3 * a3), 2.0 * (a1 * a2 - a0 * a3), 2.0 * (a1 * a3 + a0 * a2),
        2.0 * (a1 * a2 + a0 * a3), 1.0 - 2.0 * (a1 * a1 + a3 * a3), 2.0 * (a2 * a3 - a0 * a1),
        2.0 * (a1 * a3 - a0 * a2), 2.0 * (a2 * a3 + a0 * a1), 1.0 - 2.0 * (a1 * a1 + a2 * a2),
    )


# The helpers below hold what :func:`rhs` and :func:`jacobian` share, so that the
# derivative is taken of the very expressions the model evaluates, rounded the same way.
# Like :func:`rotation_matrix` they are ``register_jitable`` and return tuples. The
# per-wheel ones take scalars and tuples, no arrays: given ``params`` and ``ground`` there,
# the compiled :func:`rhs` took twice as long (the arrays' reference counts at each call).


@register_jitable
def rotate(r, x, y, z):
    """The 3×3 matrix ``r`` (9 floats, row by row) applied to the vector (x, y, z)."""
    return (
        r[0] * x + r[1] * y + r[2] * z,
        r[3] * x + r[4] * y + r[5] * z,
        r[6] * x + r[7] * y + r[8] * z,
    )


@register_jitable
def rotate_back(r, x, y, z):
    """The transpose of ``r`` applied to (x, y, z): world axes → body axes."""
    return (
        r[0] * x + r[3] * y + r[6] * z,
        r[1] * x + r[4] * y + r[7] * z,
        r[2] * x + r[5] * y + r[8] * z,
    )


@register_jitable
def cross(ax, ay, az, bx, by, bz):
    """The cross product a × b."""
    return (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)


@register_jitable
def contact_law(params):
    """The constants of the contact law (eq. 27–31) as one tuple, for the helpers below:
    (k [N/m], c [N·s/m], F_C [-], f [s/m], v_th [m/s], c_v [s/m], c_brk [-])."""
    return (params[P_K], params[P_C], params[P_FC], params[P_FV], params[P_VTH], params[P_CV], params[P_CBRK])


@register_jitable
def field(params):
    """The effective field f, world axes [m/s²]."""
    return params[P_FIELD], params[P_FIELD + 1], params[P_FIELD + 2]


@register_jitable
def params_matrix_times(params, start, x, y, z):
    """The 3×3 matrix stored row-major at ``params[start:start + 9]`` applied to (x, y, z)."""
    return (
        params[start] * x + params[start + 1] * y + params[start + 2] * z,
        params[start + 3] * x + params[start + 4] * y + params[start + 5] * z,
        params[start + 6] * x + params[start + 7] * y + params[start + 8] * z,
    )


@register_jitable
def field_torque_on_G(params, r):
    """The lever g = R s_G [m] and the field's torque m_G g × f about C [N·m], world axes."""
    gx, gy, gz = rotate(r, params[P_S_G], params[P_S_G + 1], params[P_S_G + 2])
    m_G = params[P_M_G]
    f_x, f_y, f_z = field(params)
    ux, uy, uz = cross(gx, gy, gz, f_x, f_y, f_z)
    return gx, gy, gz, m_G * ux, m_G * uy, m_G * uz


@register_jitable
def normal_force(r, Wx, Wy, Wz, sx, sy, sz, z_C, z_ground, z_ground_rate, law):
    """Where a wheel is, how it moves and how hard the ground pushes it (eq. 27).

    The wheel sits at s [m] from C in body axes, C at height z_C [m], the ground under it
    at z_ground [m] moving at z_ground_rate [m/s]; ``law`` is :func:`contact_law`. Returns
    its lever p = R s [m] and velocity v = W × p [m/s] (world axes), its height [m], the
    compression δ = z_ground − z_wheel [m] and the normal force F_z [N].
    """
    px, py, pz = rotate(r, sx, sy, sz)
    vx, vy, vz = cross(Wx, Wy, Wz, px, py, pz)
    z_wheel = z_C + pz
    compression = z_ground - z_wheel
    compression_rate = z_ground_rate - vz
    fz = 0.0
    if compression >= 0.0:
        fz = law[0] * compression + law[1] * compression_rate
        if fz < 0.0:
            fz = 0.0
    return px, py, pz, vx, vy, vz, z_wheel, compression, fz


@register_jitable
def friction_velocity(vx, vy, vz, rdx, rdy, rdz):
    """v_F (eq. 30): the rolling component (along rd, the body y axis) dropped, then the
    vertical. Returns the rolling component, v_F's x and y and |v_F| [m/s]."""
    along = vx * rdx + vy * rdy + vz * rdz
    fvx = vx - along * rdx
    fvy = vy - along * rdy
    return along, fvx, fvy, math.sqrt(fvx * fvx + fvy * fvy)


FRICTION_NONE = 0  # airborne, or no friction in the law
FRICTION_SLIDING = 1  # |v_F| ≥ v_th
FRICTION_STICKING = 2  # |v_F| < v_th, the linear law


@register_jitable
def friction_force(fz, fvx, fvy, speed, law):
    """The friction force (eq. 28–31) of a wheel pressed by ``fz`` [N] with velocity v_F;
    ``law`` is :func:`contact_law`.

    Returns (fx, fy, magnitude, regime, level, gain), the force [N] in world x and y:

    - sliding: magnitude = c_brk F_z · level, level = F_C + (1 − F_C) e^(−c_v |v_F|) + f |v_F|;
      gain = d(magnitude)/d|v_F| at this F_z [N·s/m];
    - sticking: magnitude = gain · |v_F|, the slope gain = c_brk F_z · level / v_th with level
      the sliding level at v_th; written without 1/|v_F| so that v_F = 0 is regular.

    :func:`jacobian` differentiates through ``level`` and ``gain``.
    """
    f_coulomb, f_viscous, v_th, c_v, c_brk = law[2:]
    if fz > 0.0 and c_brk != 0.0:
        if speed >= v_th:
            decay = (1.0 - f_coulomb) * math.exp(-c_v * speed)
            level = f_coulomb + decay + f_viscous * speed
            friction = c_brk * fz * level
            gain = c_brk * fz * (f_viscous - c_v * decay)
            return -friction * fvx / speed, -friction * fvy / speed, friction, FRICTION_SLIDING, level, gain
        level = f_coulomb + (1.0 - f_coulomb) * math.exp(-c_v * v_th) + f_viscous * v_th
        slope = c_brk * fz * level / v_th
        return -slope * fvx, -slope * fvy, slope * speed, FRICTION_STICKING, level, slope
    return 0.0, 0.0, 0.0, FRICTION_NONE, 0.0, 0.0


@register_jitable
def wheel_force(mass, f, fx, fy, fz):
    """Contact force plus the field ``f`` on the wheel's ``mass`` [kg], world axes [N]."""
    return fx + mass * f[0], fy + mass * f[1], fz + mass * f[2]


def rhs(y, params, ground, dydt, aux):
    """Time derivative of the state (Euler's equations about C with the contact law).

    Parameters
    ----------
    y : ndarray, shape (7,)
        State: quaternion (body → world) and body angular velocity [rad/s].
    params : ndarray, shape (N_PARAMS,)
        Unit and contact parameters, see :func:`pack_params`.
    ground : ndarray, shape (4,)
        Ground height under A and its rate, then under B: (z_A, ż_A, z_B, ż_B) [m, m/s],
        already including the static tyre compressions.
    dydt : ndarray, shape (7,)
        Output: dy/dt.
    aux : ndarray, shape (N_AUX,)
        Output: normal forces, pivot heights, compressions and friction forces.

    Notes
    -----
    Normal force (eq. 27): F_z = k δ + c δ̇ with the compression δ = z_ground − z_wheel and
    δ̇ its rate (−ż_wheel on still ground), when δ ≥ 0 and k δ + c δ̇ > 0; otherwise 0, so
    the damper never pulls the wheel down.

    Friction (eq. 28–31): v_F is the wheel velocity with its rolling-direction (body y)
    component removed, projected onto the ground plane. Its magnitude
    c_brk F_z (F_C + (1 − F_C) e^(−c_v |v_F|) + f |v_F|) above v_th, linear in |v_F| below;
    it acts opposite to v_F.
    """
    r = rotation_matrix(y)
    wx = y[4]
    wy = y[5]
    wz = y[6]
    # Angular velocity in world axes.
    Wx, Wy, Wz = rotate(r, wx, wy, wz)

    # Torque about C in world axes: the field on G first, then each wheel's force.
    law = contact_law(params)
    f = field(params)
    z_C = params[P_R_C + 2]
    tx, ty, tz = field_torque_on_G(params, r)[3:]
    for wheel in range(2):
        s = P_S_A if wheel == 0 else P_S_B
        px, py, pz, vx, vy, vz, z_wheel, compression, fz = normal_force(
            r, Wx, Wy, Wz, params[s], params[s + 1], params[s + 2], z_C,
            ground[2 * wheel], ground[2 * wheel + 1], law)
        # Rolling direction: the body y axis in world axes, r[1], r[4], r[7].
        fvx, fvy, speed = friction_velocity(vx, vy, vz, r[1], r[4], r[7])[1:]
        fx, fy, friction = friction_force(fz, fvx, fvy, speed, law)[:3]
        force_x, force_y, force_z = wheel_force(params[P_M_A] if wheel == 0 else params[P_M_B], f, fx, fy, fz)
        ux, uy, uz = cross(px, py, pz, force_x, force_y, force_z)
        tx += ux
        ty += uy
        tz += uz
        aux[AUX_FZ_A + wheel] = fz
        aux[AUX_Z_A + wheel] = z_wheel
        aux[AUX_PEN_A + wheel] = compression
        aux[AUX_FRICTION_A + wheel] = friction

    # Torque in body axes, then Euler's equations J ω̇ = τ − ω × J ω.
    bx, by, bz = rotate_back(r, tx, ty, tz)
    hx, hy, hz = params_matrix_times(params, P_J, wx, wy, wz)
    ux, uy, uz = cross(wx, wy, wz, hx, hy, hz)
    dydt[4], dydt[5], dydt[6] = params_matrix_times(params, P_J_INV, bx - ux, by - uy, bz - uz)
    # Quaternion kinematics q̇ = ½ q ⊗ (0, ω).
    q0 = y[0]
    q1 = y[1]
    q2 = y[2]
    q3 = y[3]
    dydt[0] = 0.5 * (-q1 * wx - q2 * wy - q3 * wz)
    dydt[1] = 0.5 * (q0 * wx + q2 * wz - q3 * wy)
    dydt[2] = 0.5 * (q0 * wy + q3 * wx - q1 * wz)
    dydt[3] = 0.5 * (q0 * wz + q1 * wy - q2 * wx)


N_DIRECTIONS = 8
"""Directions of :func:`jacobian`: the 7 state components, then time."""


def jacobian(y, params, ground, jac, dfdt, work):
    """∂f/∂y and ∂f/∂t of :func:`rhs` at ``y``, exactly, in one pass.

    Parameters
    ----------
    y, params, ground
        As :func:`rhs`; the ground's rates make ∂f/∂t.
    jac : ndarray, shape (7, 7)
        Output: ∂(dy/dt)_i/∂y_j.
    dfdt : ndarray, shape (7,)
        Output: ∂(dy/dt)/∂t through the ground moving at its rates.
    work : ndarray, shape (N_DIRECTIONS, 6)
        Scratch space.

    Notes
    -----
    The rotation is that of the normalised quaternion a = q/|q|, so a change of q_j turns
    the body by a small rotation, θ_j = (2/|q|) vec(ā ⊗ e_j) in body axes (the part along q
    changes nothing), Θ_j = R θ_j in world axes: every world vector fixed in the body
    changes by Θ_j × (·) and the world angular velocity by Θ_j × W. A change of ω_j changes
    W by R e_j and nothing fixed in the body. Time moves only the ground. Each direction
    is carried through the contact law as :func:`rhs` evaluates it (the same helpers),
    branch by branch; the body torque b = Rᵀτ changes by Rᵀ(dτ − Θ × τ). The quaternion
    rows are those of q̇ = ½ q ⊗ (0, ω), linear in q and ω.
    """
    q0 = y[0]
    q1 = y[1]
    q2 = y[2]
    q3 = y[3]
    r = rotation_matrix(y)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    scale = 2.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    a0 = 0.5 * scale * q0
    a1 = 0.5 * scale * q1
    a2 = 0.5 * scale * q2
    a3 = 0.5 * scale * q3

    wx = y[4]
    wy = y[5]
    wz = y[6]
    Wx, Wy, Wz = rotate(r, wx, wy, wz)

    # Per direction: the world rotation Θ of the body and the change of W.
    for d in range(N_DIRECTIONS):
        tx = 0.0
        ty = 0.0
        tz = 0.0
        if d == 0:
            tx, ty, tz = -a1, -a2, -a3
        elif d == 1:
            tx, ty, tz = a0, -a3, a2
        elif d == 2:
            tx, ty, tz = a3, a0, -a1
        elif d == 3:
            tx, ty, tz = -a2, a1, a0
        Tx = scale * (r00 * tx + r01 * ty + r02 * tz)
        Ty = scale * (r10 * tx + r11 * ty + r12 * tz)
        Tz = scale * (r20 * tx + r21 * ty + r22 * tz)
        work[d, 0] = Tx
        work[d, 1] = Ty
        work[d, 2] = Tz
        if d < 4:
            work[d, 3], work[d, 4], work[d, 5] = cross(Tx, Ty, Tz, Wx, Wy, Wz)
        elif d < 7:
            work[d, 3] = r00 if d == 4 else (r01 if d == 5 else r02)
            work[d, 4] = r10 if d == 4 else (r11 if d == 5 else r12)
            work[d, 5] = r20 if d == 4 else (r21 if d == 5 else r22)
        else:
            work[d, 3] = 0.0
            work[d, 4] = 0.0
            work[d, 5] = 0.0

    law = contact_law(params)
    k, c, _, _, v_th, _, c_brk = law
    f = field(params)
    f_x, f_y, f_z = f
    z_C = params[P_R_C + 2]
    # Rolling direction: the body y axis in world axes.
    rdx = r01
    rdy = r11
    rdz = r21

    # The field on G, and its change: the lever g turns with the body. ``jac`` rows 4–6
    # gather the change of the world torque, direction by direction.
    gx, gy, gz, tx, ty, tz = field_torque_on_G(params, r)
    m_G = params[P_M_G]
    for d in range(N_DIRECTIONS):
        dgx, dgy, dgz = cross(work[d, 0], work[d, 1], work[d, 2], gx, gy, gz)
        ux, uy, uz = cross(dgx, dgy, dgz, f_x, f_y, f_z)
        if d < 7:
            jac[4, d] = m_G * ux
            jac[5, d] = m_G * uy
            jac[6, d] = m_G * uz
        else:
            dfdt[4] = m_G * ux
            dfdt[5] = m_G * uy
            dfdt[6] = m_G * uz

    for wheel in range(2):
        s = P_S_A if wheel == 0 else P_S_B
        px, py, pz, vx, vy, vz, _, _, fz = normal_force(
            r, Wx, Wy, Wz, params[s], params[s + 1], params[s + 2], z_C,
            ground[2 * wheel], ground[2 * wheel + 1], law)
        along, fvx, fvy, speed = friction_velocity(vx, vy, vz, rdx, rdy, rdz)
        fx, fy, friction, regime, level, gain = friction_force(fz, fvx, fvy, speed, law)
        # Below v_th the slope gain = c_brk F_z level / v_th changes with F_z alone; its
        # rate per newton, once here rather than a division in every direction.
        slope_per_newton = c_brk * level / v_th
        force_x, force_y, force_z = wheel_force(params[P_M_A] if wheel == 0 else params[P_M_B], f, fx, fy, fz)
        ux, uy, uz = cross(px, py, pz, force_x, force_y, force_z)
        tx += ux
        ty += uy
        tz += uz

        for d in range(N_DIRECTIONS):
            Tx = work[d, 0]
            Ty = work[d, 1]
            Tz = work[d, 2]
            dpx, dpy, dpz = cross(Tx, Ty, Tz, px, py, pz)
            dvx = work[d, 4] * pz - work[d, 5] * py + Wy * dpz - Wz * dpy
            dvy = work[d, 5] * px - work[d, 3] * pz + Wz * dpx - Wx * dpz
            dvz = work[d, 3] * py - work[d, 4] * px + Wx * dpy - Wy * dpx
            d_compression = -dpz
            d_rate = -dvz
            if d == 7:
                d_compression = ground[2 * wheel + 1]
            dfz = 0.0
            if fz > 0.0:
                dfz = k * d_compression + c * d_rate
            dfx = 0.0
            dfy = 0.0
            if regime != FRICTION_NONE:
                drdx, drdy, drdz = cross(Tx, Ty, Tz, rdx, rdy, rdz)
                d_along = dvx * rdx + dvy * rdy + dvz * rdz + vx * drdx + vy * drdy + vz * drdz
                dfvx = dvx - d_along * rdx - along * drdx
                dfvy = dvy - d_along * rdy - along * drdy
                if regime == FRICTION_SLIDING:
                    d_speed = (fvx * dfvx + fvy * dfvy) / speed
                    d_friction = c_brk * dfz * level + gain * d_speed
                    dfx = -(d_friction * fvx + friction * dfvx) / speed + friction * fvx * d_speed / (speed * speed)
                    dfy = -(d_friction * fvy + friction * dfvy) / speed + friction * fvy * d_speed / (speed * speed)
                else:
                    d_slope = slope_per_newton * dfz
                    dfx = -(d_slope * fvx + gain * dfvx)
                    dfy = -(d_slope * fvy + gain * dfvy)
            # d(p × force) = dp × force + p × dforce.
            value_x = dpy * force_z - dpz * force_y + py * dfz - pz * dfy
            value_y = dpz * force_x - dpx * force_z + pz * dfx - px * dfz
            value_z = dpx * force_y - dpy * force_x + px * dfy - py * dfx
            if d < 7:
                jac[4, d] += value_x
                jac[5, d] += value_y
                jac[6, d] += value_z
            else:
                dfdt[4] += value_x
                dfdt[5] += value_y
                dfdt[6] += value_z

    # Body axes: b = Rᵀτ, db = Rᵀ(dτ − Θ × τ); then Euler's equations.
    J = P_J
    hx, hy, hz = params_matrix_times(params, J, wx, wy, wz)
    for d in range(N_DIRECTIONS):
        if d < 7:
            ux, uy, uz = cross(work[d, 0], work[d, 1], work[d, 2], tx, ty, tz)
            ux = jac[4, d] - ux
            uy = jac[5, d] - uy
            uz = jac[6, d] - uz
        else:
            ux = dfdt[4]
            uy = dfdt[5]
            uz = dfdt[6]
        ex, ey, ez = rotate_back(r, ux, uy, uz)
        if 4 <= d < 7:
            # −d(ω × Jω) = −(e_j × Jω + ω × J e_j).
            j = d - 4
            ejx = 1.0 if j == 0 else 0.0
            ejy = 1.0 if j == 1 else 0.0
            ejz = 1.0 if j == 2 else 0.0
            cx = params[J + j]
            cy = params[J + 3 + j]
            cz = params[J + 6 + j]
            ex -= ejy * hz - ejz * hy + wy * cz - wz * cy
            ey -= ejz * hx - ejx * hz + wz * cx - wx * cz
            ez -= ejx * hy - ejy * hx + wx * cy - wy * cx
        value_x, value_y, value_z = params_matrix_times(params, P_J_INV, ex, ey, ez)
        if d < 7:
            jac[4, d] = value_x
            jac[5, d] = value_y
            jac[6, d] = value_z
        else:
            dfdt[4] = value_x
            dfdt[5] = value_y
            dfdt[6] = value_z

    # q̇ = ½ q ⊗ (0, ω): rows of q̇0..q̇3 against q0..q3, then ωx, ωy, ωz.
    jac[0, 0] = 0.0
    jac[0, 1] = -0.5 * wx
    jac[0, 2] = -0.5 * wy
    jac[0, 3] = -0.5 * wz
    jac[0, 4] = -0.5 * q1
    jac[0, 5] = -0.5 * q2
    jac[0, 6] = -0.5 * q3
    jac[1, 0] = 0.5 * wx
    jac[1, 1] = 0.0
    jac[1, 2] = 0.5 * wz
    jac[1, 3] = -0.5 * wy
    jac[1, 4] = 0.5 * q0
    jac[1, 5] = -0.5 * q3
    jac[1, 6] = 0.5 * q2
    jac[2, 0] = 0.5 * wy
    jac[2, 1] = -0.5 * wz
    jac[2, 2] = 0.0
    jac[2, 3] = 0.5 * wx
    jac[2, 4] = 0.5 * q3
    jac[2, 5] = 0.5 * q0
    jac[2, 6] = -0.5 * q1
    jac[3, 0] = 0.5 * wz
    jac[3, 1] = 0.5 * wy
    jac[3, 2] = -0.5 * wx
    jac[3, 3] = 0.0
    jac[3, 4] = -0.5 * q2
    jac[3, 5] = 0.5 * q1
    jac[3, 6] = 0.5 * q0
    for i in range(4):
        dfdt[i] = 0.0


def observe(y, params, aux, out):
    """Tilt angles and mechanical energy of a state (eq. 22–26).

    Parameters
    ----------
    y : ndarray, shape (7,)
        State.
    params : ndarray, shape (N_PARAMS,)
        See :func:`pack_params`.
    aux : ndarray, shape (N_AUX,)
        The auxiliary outputs of :func:`rhs` for the same state (compressions).
    out : ndarray, shape (3,)
        Output: ϕ_B, the signed tilt about the current axis B–C of the centre of gravity of
        G and A [rad]; ϕ_A, the same about A–C with G and B [rad]; the total energy
        ½ωᵀJω − Σ m f·r + ½ k Σ δ₊² [J] (the field's potential from the pivot A at rest,
        springs compressed).

    Notes
    -----
    The tilt is the one of :func:`rollover_core.bump.tilt_angle`, measured against the
    effective up ê = −f/|f| as the analytic kernel measures it: atan2 of the height of
    the combined centre of gravity over the axis along ê and its distance from the plane
    through the axis and ê, positive towards the inner pivot. It passes 90° when the
    centre of gravity crosses that plane, so ϕ > 90° is rollover, not a saturated angle.
    """
    w00, w01, w02, w10, w11, w12, w20, w21, w22 = rotation_matrix(y)
    # Body → up frame: the up frame's rows applied to body → world.
    u = P_UP_FRAME
    r00 = params[u] * w00 + params[u + 1] * w10 + params[u + 2] * w20
    r01 = params[u] * w01 + params[u + 1] * w11 + params[u + 2] * w21
    r02 = params[u] * w02 + params[u + 1] * w12 + params[u + 2] * w22
    r10 = params[u + 3] * w00 + params[u + 4] * w10 + params[u + 5] * w20
    r11 = params[u + 3] * w01 + params[u + 4] * w11 + params[u + 5] * w21
    r12 = params[u + 3] * w02 + params[u + 4] * w12 + params[u + 5] * w22
    r20 = params[u + 6] * w00 + params[u + 7] * w10 + params[u + 8] * w20
    r21 = params[u + 6] * w01 + params[u + 7] * w11 + params[u + 8] * w21
    r22 = params[u + 6] * w02 + params[u + 7] * w12 + params[u + 8] * w22

    # Positions relative to C of A, B and G, in the up frame.
    r = (r00, r01, r02, r10, r11, r12, r20, r21, r22)
    ax, ay, az = rotate(r, params[P_S_A], params[P_S_A + 1], params[P_S_A + 2])
    bx, by, bz = rotate(r, params[P_S_B], params[P_S_B + 1], params[P_S_B + 2])
    gx, gy, gz = rotate(r, params[P_S_G], params[P_S_G + 1], params[P_S_G + 2])
    m_A = params[P_M_A]
    m_B = params[P_M_B]
    m_G = params[P_M_G]

    for side in range(2):
        # side 0: axis B–C, pivot B, inner A; side 1: axis A–C, pivot A, inner B.
        if side == 0:
            ox, oy, oz = bx, by, bz
            ix, iy, iz = ax, ay, az
            m_inner = m_A
        else:
            ox, oy, oz = ax, ay, az
            ix, iy, iz = bx, by, bz
            m_inner = m_B
        # Axis from the pivot to C (C is the origin of these vectors).
        ux = -ox
        uy = -oy
        uz = -oz
        m_sum = m_G + m_inner
        cx = (m_G * (gx - ox) + m_inner * (ix - ox)) / m_sum
        cy = (m_G * (gy - oy) + m_inner * (iy - oy)) / m_sum
        cz = (m_G * (gz - oz) + m_inner * (iz - oz)) / m_sum
        horizontal = math.sqrt(ux * ux + uy * uy)
        px = ux / horizontal
        py = uy / horizontal
        along = cx * px + cy * py
        axis_height = along / horizontal * uz
        offset = cy * px - cx * py
        inner_side = 1.0 if (iy - oy) * px - (ix - ox) * py >= 0.0 else -1.0
        out[side] = math.atan2(cz - axis_height, offset * inner_side)

    wx = y[4]
    wy = y[5]
    wz = y[6]
    hx, hy, hz = params_matrix_times(params, P_J, wx, wy, wz)
    kinetic = 0.5 * (wx * hx + wy * hy + wz * hz)
    # The field's potential −Σ m f·r needs world positions: ê·(r_C + s) in the up frame.
    c_up = (params[u + 6] * params[P_R_C] + params[u + 7] * params[P_R_C + 1]
            + params[u + 8] * params[P_R_C + 2])
    strength = math.sqrt(params[P_FIELD] ** 2 + params[P_FIELD + 1] ** 2 + params[P_FIELD + 2] ** 2)
    potential = strength * (m_A * (c_up + az) + m_B * (c_up + bz) + m_G * (c_up + gz))
    spring = 0.0
    for wheel in range(2):
        compression = aux[AUX_PEN_A + wheel]
        if compression > 0.0:
            spring += 0.5 * params[P_K] * compression * compression
    out[2] = kinetic + potential + spring


def inertia_about(point, point_masses, inertia_G):
    """Inertia tensor of the unit about ``point`` by the parallel-axis theorem [kg·m²].

    Parameters
    ----------
    point : array_like, shape (3,)
        The reference point (C) [m].
    point_masses : iterable of (mass [kg], position (3,) [m])
        Every mass of the unit, G's included.
    inertia_G : array_like, shape (3, 3)
        Inertia of platform + cargo about its own centre G [kg·m²].
    """
    point = np.asarray(point, dtype=float)
    total = np.array(inertia_G, dtype=float)
    for mass, position in point_masses:
        s = np.asarray(position, dtype=float) - point
        total += mass * (np.dot(s, s) * np.eye(3) - np.outer(s, s))
    return total


def up_frame(field):
    """Rows x', y', ê of a right-handed frame whose z is the effective up ê = −f/|f|.

    x' stays as close to the ground's x as ê allows, the choice of the analytic kernel
    (:mod:`rollover_core.bump`); the tilt does not depend on it, only on ê. Exactly the
    identity on level, still ground.
    """
    f = np.asarray(field, dtype=float)
    e = -f / np.linalg.norm(f)
    across = math.hypot(e[1], e[2])
    x_axis = np.array([across, -e[0] * e[1] / across, -e[0] * e[2] / across])
    return np.array([x_axis, np.cross(e, x_axis), e])


def pack_params(unit, contact, field):
    """The flat parameter vector of :func:`rhs` for a unit and a contact law.

    Parameters
    ----------
    unit : rollover_core.rigid_unit.RigidUnit
        The unit in the model frame (A at the origin).
    contact : rollover_core.simulation.ContactLaw
        Stiffness, damping and friction constants (eq. 27–31).
    field : 3 floats
        The effective field f in the unit's frame, the run's gravity [m/s²]
        (:func:`rollover_core.conditions.effective_field`; (0, 0, −g) on level ground).
    """
    r_A = np.zeros(3)
    r_B = np.array(unit.r_B_m)
    r_C = np.array(unit.r_C_m)
    r_G = np.array(unit.r_G_m)
    inertia_C = inertia_about(
        r_C,
        [(unit.mass_A_kg, r_A), (unit.mass_B_kg, r_B), (unit.mass_G_kg, r_G)],
        unit.inertia_G_kgm2,
    )
    params = np.zeros(N_PARAMS)
    params[P_S_A : P_S_A + 3] = r_A - r_C
    params[P_S_B : P_S_B + 3] = r_B - r_C
    params[P_S_G : P_S_G + 3] = r_G - r_C
    params[P_J : P_J + 9] = inertia_C.ravel()
    params[P_J_INV : P_J_INV + 9] = np.linalg.inv(inertia_C).ravel()
    params[P_M_A] = unit.mass_A_kg
    params[P_M_B] = unit.mass_B_kg
    params[P_M_G] = unit.mass_G_kg
    params[P_FIELD : P_FIELD + 3] = field
    params[P_K] = contact.stiffness_n_per_m
    params[P_C] = contact.damping_ns_per_m
    params[P_FC] = contact.coulomb_level
    params[P_FV] = contact.viscous_s_per_m
    params[P_VTH] = contact.velocity_threshold_m_per_s
    params[P_CV] = contact.transition_s_per_m
    params[P_CBRK] = contact.breakaway_coefficient
    params[P_R_C : P_R_C + 3] = r_C
    params[P_UP_FRAME : P_UP_FRAME + 9] = up_frame(field).ravel()
    return params
