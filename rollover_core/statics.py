"""Level-ground statics of the unit (appendix 6.2, sec. 2.10.1) and static stability."""

from __future__ import annotations

import math


from .errors import InputError, checked_number
from .rigid_unit import GRAVITY, RigidUnit


def normal_forces(unit: RigidUnit) -> tuple[float, float, float]:
    """Normal forces on level ground at A, B and the coupling C (eq. 37–41) [N].

    N'_A, N'_B and N_C carry the weight of platform + cargo by force and moment balance
    (about C, eq. 37–38); the running-gear sets add their own weight at A and B
    (N_A = N'_A + m_A g, N_B = N'_B + m_B g, eq. 39–40). With A at the origin and B on
    the x axis, the moments about the x axis through A give N_C at once.

    Returns
    -------
    (N_A, N_B, N_C) : tuple of float [N]
    """
    (x_C, y_C, _), (x_G, y_G, _) = unit.r_C_m, unit.r_G_m
    weight = unit.mass_G_kg * GRAVITY
    n_c = weight * y_G / y_C
    n_b = (weight * x_G - n_c * x_C) / unit.pivot_track_m
    n_a = weight - n_b - n_c
    return n_a + unit.mass_A_kg * GRAVITY, n_b + unit.mass_B_kg * GRAVITY, n_c


def tyre_compression(normal_force_n: float, stiffness_n_per_m: float) -> float:
    """Static tyre compression dz = N/k of one running-gear set (eq. 42) [m].

    Parameters
    ----------
    normal_force_n : float
        Normal force on the set [N].
    stiffness_n_per_m : float
        Vertical tyre stiffness of the set, k [N/m].
    """
    return normal_force_n / checked_number("stiffness_n_per_m", stiffness_n_per_m, minimum=0.0)


def effective_damping_ratio(damping_ns_per_m: float, stiffness_n_per_m: float, normal_force_b_n: float) -> float:
    """Effective damping ratio ζ_eff = c / (2√(k N_B / g)) (eq. 36) [-].

    Parameters
    ----------
    damping_ns_per_m : float
        Tyre damping c [N·s/m].
    stiffness_n_per_m : float
        Tyre stiffness k [N/m].
    normal_force_b_n : float
        Static normal force N_B on the set that drops [N]; N_B/g is the mass it carries.
    """
    checked_number("damping_ns_per_m", damping_ns_per_m, minimum=0.0, strictly=False)
    checked_number("stiffness_n_per_m", stiffness_n_per_m, minimum=0.0)
    if not checked_number("normal_force_b_n", normal_force_b_n) > 0.0:
        raise InputError("normal_force_b_n", "must be greater than zero (the set must carry load)")
    return damping_ns_per_m / (2.0 * math.sqrt(stiffness_n_per_m * normal_force_b_n / GRAVITY))


def damping_for_ratio(zeta_eff: float, stiffness_n_per_m: float, normal_force_b_n: float) -> float:
    """Tyre damping c that gives the effective damping ratio ζ_eff (eq. 36 solved for c) [N·s/m]."""
    checked_number("zeta_eff", zeta_eff, minimum=0.0, strictly=False)
    return zeta_eff * 2.0 * math.sqrt(stiffness_n_per_m * normal_force_b_n / GRAVITY)


def stable_at_rest(unit: RigidUnit) -> bool:
    """Whether G projects inside triangle ABC on level ground (sec. 2.4)."""
    corners = ((0.0, 0.0), unit.r_B_m[:2], unit.r_C_m[:2])
    g_x, g_y = unit.r_G_m[:2]
    sides = [
        (q_x - p_x) * (g_y - p_y) - (q_y - p_y) * (g_x - p_x)
        for (p_x, p_y), (q_x, q_y) in zip(corners, corners[1:] + corners[:1])
    ]
    return all(side > 0.0 for side in sides) or all(side < 0.0 for side in sides)


def static_tilt_angles(unit: RigidUnit) -> tuple[float, float]:
    """Static tilt angles: the side slopes at which the unit tips (left, right) [rad].

    Left tips about A–C, right about B–C. The combined centre of gravity of platform,
    cargo and running gear is used. A negative angle means it tips on level ground.

    On a slope β about the longitudinal axis, gravity in the body frame is
    (± sin β, 0, −cos β); the unit tips where the centre of gravity lies in the plane of
    the tipping axis and gravity, i.e. where gravity has no moment about the axis.
    """
    masses = (unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg)
    points = (unit.r_G_m, (0.0, 0.0, 0.0), unit.r_B_m)
    total = sum(masses)
    cg = [sum(m * p[i] for m, p in zip(masses, points)) / total for i in range(3)]
    angles = []
    for pivot, downhill in (((0.0, 0.0, 0.0), -1.0), (unit.r_B_m, 1.0)):
        axis = [c - p for c, p in zip(unit.r_C_m, pivot)]
        arm = [c - p for c, p in zip(cg, pivot)]
        # x and z of (cg − pivot) × axis; the axis' length does not change the angle.
        moment_x = arm[1] * axis[2] - arm[2] * axis[1]
        moment_z = arm[0] * axis[1] - arm[1] * axis[0]
        # Mirroring x turns the left case into the right one: flip the x component.
        angles.append(math.atan2(-moment_z * downhill, -moment_x))
    return angles[0], angles[1]


def static_rollover_threshold_g(unit: RigidUnit) -> float:
    """Lateral acceleration at which the rigid unit tips, in units of g [-].

    For a rigid body a steady lateral acceleration a tilts the apparent gravity by
    atan(a/g), so the threshold is tan of the smaller static tilt angle: the quantity a
    tilt-table test or the static stability factor measures.
    """
    return math.tan(min(static_tilt_angles(unit)))
