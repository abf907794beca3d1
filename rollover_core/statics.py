"""Level-ground statics of the unit (appendix 6.2, sec. 2.10.1) and static stability."""

from __future__ import annotations

import math


from .errors import InputError, checked_number
from .rigid_unit import GRAVITY, RigidUnit


def normal_forces(unit: RigidUnit, field: tuple[float, float, float] | None = None) -> tuple[float, float, float]:
    """Normal forces at A, B and the coupling C (eq. 37–41) [N].

    On level ground N'_A, N'_B and N_C carry the weight of platform + cargo by force and
    moment balance (about C, eq. 37–38); the running-gear sets add their own weight at A
    and B (N_A = N'_A + m_A g, N_B = N'_B + m_B g, eq. 39–40). With A at the origin and B
    on the x axis, the moments about the x axis through A give N_C at once.

    Under an effective field f (:func:`rollover_core.conditions.effective_field`) [m/s²]
    the six equilibrium equations hold normal reactions at A and B, lateral friction at A
    and B, and a spherical joint at C. A and B share y and z, so their friction forces
    enter only as a sum and the system is statically determinate; with rC_z ≠ 0 the
    in-plane components of f shift load between A, B and C.

    Returns
    -------
    (N_A, N_B, N_C) : tuple of float [N]
    """
    if field is None:
        (x_C, y_C, _), (x_G, y_G, _) = unit.r_C_m, unit.r_G_m
        weight = unit.mass_G_kg * GRAVITY
        n_c = weight * y_G / y_C
        n_b = (weight * x_G - n_c * x_C) / unit.pivot_track_m
        n_a = weight - n_b - n_c
        return n_a + unit.mass_A_kg * GRAVITY, n_b + unit.mass_B_kg * GRAVITY, n_c
    f_x, f_y, f_z = field
    masses = (unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg)
    points = (unit.r_G_m, (0.0, 0.0, 0.0), unit.r_B_m)
    total = sum(masses)
    # The applied force and its moment about A.
    force = (total * f_x, total * f_y, total * f_z)
    moment = [0.0, 0.0, 0.0]
    for m, (x, y, z) in zip(masses, points):
        moment[0] += m * (y * f_z - z * f_y)
        moment[1] += m * (z * f_x - x * f_z)
        moment[2] += m * (x * f_y - y * f_x)
    x_C, y_C, z_C = unit.r_C_m
    c_y = -force[1]
    c_z = (z_C * c_y - moment[0]) / y_C
    c_x = (x_C * c_y + moment[2]) / y_C
    n_b = (z_C * c_x - x_C * c_z + moment[1]) / unit.pivot_track_m
    n_a = -force[2] - n_b - c_z
    return n_a, n_b, c_z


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


def stable_at_rest(unit: RigidUnit, field: tuple[float, float, float] | None = None) -> bool:
    """Whether the unit stands on A, B and C (sec. 2.4): N_A, N_B and N_C all positive.

    That is, the combined centre of gravity of the whole unit (platform, cargo and the
    running-gear sets), projected along the effective up ê = −f/|f|, lies inside
    triangle ABC. ``field`` [m/s²]: None for level, still ground.
    """
    return all(force > 0.0 for force in normal_forces(unit, field))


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


def static_rollover_threshold_g(unit: RigidUnit, field: tuple[float, float, float] | None = None) -> float:
    """Lateral acceleration at which the rigid unit tips, in units of g [-].

    For a rigid body on level ground a steady lateral acceleration a tilts the apparent
    gravity by atan(a/g), so the threshold is tan of the smaller static tilt angle: the
    quantity a tilt-table test or the static stability factor measures. Under an
    effective field f [m/s²] it is what remains: the smaller of the further lateral
    accelerations, toward either side, at which the unit tips (negative: it tips already).
    """
    if field is None:
        return math.tan(min(static_tilt_angles(unit)))
    return min(remaining_lateral_thresholds_g(unit, field))


def remaining_lateral_thresholds_g(unit: RigidUnit, field: tuple[float, float, float]) -> tuple[float, float]:
    """Further lateral acceleration beyond the field f at which the rigid unit tips [g].

    (left, right): toward the left about A–C, toward the right about B–C. The unit tips
    where the moment of the total field about the tipping axis, through the combined
    centre of gravity, changes sign; the moment is linear in the added acceleration.
    """
    masses = (unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg)
    points = (unit.r_G_m, (0.0, 0.0, 0.0), unit.r_B_m)
    total = sum(masses)
    cg = [sum(m * p[i] for m, p in zip(masses, points)) / total for i in range(3)]
    thresholds = []
    for pivot, toward in (((0.0, 0.0, 0.0), -1.0), (unit.r_B_m, 1.0)):
        axis = [c - p for c, p in zip(unit.r_C_m, pivot)]
        arm = [c - p for c, p in zip(cg, pivot)]

        def moment(force):
            # ((cg − pivot) × force) · axis
            return ((arm[1] * force[2] - arm[2] * force[1]) * axis[0]
                    + (arm[2] * force[0] - arm[0] * force[2]) * axis[1]
                    + (arm[0] * force[1] - arm[1] * force[0]) * axis[2])

        thresholds.append(-moment(field) / moment((toward, 0.0, 0.0)) / GRAVITY)
    return thresholds[0], thresholds[1]
