"""Level-ground statics of the unit (appendix 6.2, sec. 2.10.1) and static stability."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .conditions import LEVEL_FIELD, level_as_none
from .errors import InputError, checked_number
from .rigid_unit import GRAVITY, RigidUnit


def normal_forces(unit: RigidUnit, field: tuple[float, float, float] | None = None,
                  r_G_m: tuple[float, float, float] | None = None) -> tuple[float, float, float]:
    """Normal forces at A, B and the coupling C (eq. 37–41) [N].

    On level ground N'_A, N'_B and N_C carry the weight of platform + cargo by force and
    moment balance (about C, eq. 37–38); the running-gear sets add their own weight at A
    and B (N_A = N'_A + m_A g, N_B = N'_B + m_B g, eq. 39–40). With A at the origin and B
    on the x axis, the moments about the x axis through A give N_C at once.

    Under an effective field f (:func:`rollover_core.conditions.effective_field`) [m/s²]
    the six equilibrium equations hold normal reactions at A and B, lateral friction at A
    and B, and a spherical joint at C. A and B share y and z, so their friction forces
    enter only as a sum and the system is statically determinate; with rC_z ≠ 0 the
    in-plane components of f shift load between A, B and C. The running-gear sets stay at
    A and B; G may be given where it stands after the platform has leaned on its tyres
    (``r_G_m`` [m]), otherwise the unit's own.

    Returns
    -------
    (N_A, N_B, N_C) : tuple of float [N]
    """
    field = level_as_none(field)
    if field is None and r_G_m is None:
        (x_C, y_C, _), (x_G, y_G, _) = unit.r_C_m, unit.r_G_m
        weight = unit.mass_G_kg * GRAVITY
        n_c = weight * y_G / y_C
        n_b = (weight * x_G - n_c * x_C) / unit.pivot_track_m
        n_a = weight - n_b - n_c
        return n_a + unit.mass_A_kg * GRAVITY, n_b + unit.mass_B_kg * GRAVITY, n_c
    f_x, f_y, f_z = LEVEL_FIELD if field is None else field
    masses = (unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg)
    points = (unit.r_G_m if r_G_m is None else r_G_m, (0.0, 0.0, 0.0), unit.r_B_m)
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


def whole_unit_cg(unit: RigidUnit) -> tuple[float, float, float]:
    """The combined centre of gravity of platform, cargo and the running-gear sets [m]."""
    masses = (unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg)
    points = (unit.r_G_m, (0.0, 0.0, 0.0), unit.r_B_m)
    total = sum(masses)
    return tuple(sum(m * p[i] for m, p in zip(masses, points)) / total for i in range(3))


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
    cg = whole_unit_cg(unit)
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
    cg = whole_unit_cg(unit)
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


@dataclass(frozen=True)
class CompliantState:
    """The unit at rest on its tyres under a field: forces [N], compressions [m], lean [rad].

    ``lean_rad`` is the roll of the platform towards B (positive) that the difference of the
    tyre compressions gives; ``converged`` is False where the iteration found no
    equilibrium with both sets loaded (the unit tips on its tyres).
    """

    normal_force_a_n: float
    normal_force_b_n: float
    normal_force_c_n: float
    compression_a_m: float
    compression_b_m: float
    lean_rad: float
    converged: bool


def compliant_state(unit: RigidUnit, stiffness_n_per_m: float, field: tuple[float, float, float] = LEVEL_FIELD,
                    *, tolerance_rad: float = 1e-12, max_iterations: int = 200) -> CompliantState:
    """Static equilibrium on compliant tyres, found by iteration on the compressions (eq. 42).

    Each set's tyres compress by dz = N/k. The difference rolls the platform with its cargo
    by ψ = asin((dz_B − dz_A)/w) about the line from the pivots' midpoint to the coupling C
    (which stays where the tractor holds it); G moves with it, the loads shift, and so on
    until ψ changes by less than ``tolerance_rad``. The common part of the compression, a
    pitch of millimetres over the coupling distance, is left out: it moves the loads by
    far less than they are known.

    Parameters
    ----------
    stiffness_n_per_m : float
        Vertical tyre stiffness of one running-gear set, k [N/m].
    field : (f_x, 0, f_z)
        Force per unit mass in the unit's frame [m/s²]; gravity on level ground by default.
    """
    k = checked_number("stiffness_n_per_m", stiffness_n_per_m, minimum=0.0)
    w = unit.pivot_track_m
    middle = (w / 2.0, 0.0, 0.0)
    axis = [c - m for c, m in zip(unit.r_C_m, middle)]
    length = math.sqrt(sum(a * a for a in axis))
    ux, uy, uz = (a / length for a in axis)
    gx, gy, gz = (g - m for g, m in zip(unit.r_G_m, middle))
    lean, previous = 0.0, None
    for _ in range(max_iterations):
        n_a, n_b, n_c = normal_forces(unit, field, _leaned(middle, (ux, uy, uz), (gx, gy, gz), lean))
        if n_a <= 0.0 or n_b <= 0.0:
            return CompliantState(n_a, n_b, n_c, max(n_a, 0.0) / k, max(n_b, 0.0) / k, lean, False)
        ratio = (n_b - n_a) / (k * w)
        if abs(ratio) >= 1.0:
            return CompliantState(n_a, n_b, n_c, n_a / k, n_b / k, lean, False)
        new_lean = math.asin(ratio)
        if abs(new_lean - lean) < tolerance_rad:
            break
        lean, previous = _next_lean(lean, new_lean, previous), (lean, new_lean)
    converged = n_a > 0.0 and n_b > 0.0
    return CompliantState(n_a, n_b, n_c, n_a / k, n_b / k, lean, converged)


def compliant_static_tilt_angles(unit: RigidUnit, stiffness_n_per_m: float) -> tuple[float, float]:
    """Static tilt angles on compliant tyres: the side slopes at which the unit tips
    (left, right) [rad], as :func:`static_tilt_angles` but with the lean of eq. 42.

    On a side slope β the field is g (± sin β, 0, −cos β); the angle is where the upper
    set's load reaches zero (see :func:`_compliant_tipping_ratio`). Where the rigid unit
    already tips on level ground the rigid angle is returned.
    """
    return tuple(math.atan(_compliant_tipping_ratio(oriented, stiffness_n_per_m, on_slope=True))
                 for oriented in (unit.mirrored(), unit))


def compliant_static_rollover_threshold_g(unit: RigidUnit, stiffness_n_per_m: float) -> float:
    """Lateral acceleration at which the unit tips on compliant tyres, in units of g [-].

    The field is (a, 0, −g); the threshold is the smaller of the two sides' a/g at which
    the upper set's load reaches zero, the tyres' lean included (eq. 42). Never above
    the rigid unit's :func:`static_rollover_threshold_g`.
    """
    return min(_compliant_tipping_ratio(oriented, stiffness_n_per_m, on_slope=False)
               for oriented in (unit.mirrored(), unit))


def _compliant_tipping_ratio(unit: RigidUnit, stiffness_n_per_m: float, *, on_slope: bool,
                             tolerance_rad: float = 1e-12, max_iterations: int = 200) -> float:
    """f_x / |f_z| at which N_A reaches zero, tipping about B–C, on compliant tyres [-].

    At that point A's tyres carry nothing and are uncompressed, so the lean is
    ψ = asin(dz_B / w) with dz_B = N_B/k (eq. 42). For a given lean the loads are linear in
    the field, so the ratio that unloads A follows at once; N_B there gives the next lean,
    and so on until the lean changes by less than ``tolerance_rad``. On a slope the normal
    field is g cos β instead of g, which compresses the tyres a little less. Where no lean
    keeps B's tyres within a track's width of compression the unit tips at once (0).
    """
    k = checked_number("stiffness_n_per_m", stiffness_n_per_m, minimum=0.0)
    w = unit.pivot_track_m
    middle = (w / 2.0, 0.0, 0.0)
    axis = [c - m for c, m in zip(unit.r_C_m, middle)]
    length = math.sqrt(sum(a * a for a in axis))
    u = tuple(a / length for a in axis)
    arm = tuple(g - m for g, m in zip(unit.r_G_m, middle))
    lateral, vertical = (GRAVITY, 0.0, 0.0), (0.0, 0.0, -GRAVITY)
    lean, previous, ratio = 0.0, None, math.nan
    for _ in range(max_iterations):
        g_position = _leaned(middle, u, arm, lean)
        a_x, b_x, _ = normal_forces(unit, lateral, g_position)
        a_z, b_z, _ = normal_forces(unit, vertical, g_position)
        ratio = -a_z / a_x
        if lean == 0.0 and ratio <= 0.0:
            return ratio  # tips on level ground, rigid or not
        n_b = ratio * b_x + b_z
        if on_slope:
            n_b /= math.sqrt(1.0 + ratio * ratio)
        compression_ratio = n_b / (k * w)
        if not 0.0 <= compression_ratio < 1.0:
            return 0.0
        new_lean = math.asin(compression_ratio)
        if abs(new_lean - lean) < tolerance_rad:
            break
        lean, previous = _next_lean(lean, new_lean, previous), (lean, new_lean)
    return max(ratio, 0.0)


def _next_lean(lean: float, new_lean: float, previous: tuple[float, float] | None) -> float:
    """The next lean of a fixed-point iteration ψ ← F(ψ), accelerated by the secant through
    the last two steps (F is nearly linear over a few degrees): a handful of steps to
    1e-12 rad instead of a dozen or more."""
    if previous is None:
        return new_lean
    old_lean, old_new = previous
    slope = (new_lean - lean) - (old_new - old_lean)
    if slope == 0.0:
        return new_lean
    return lean - (new_lean - lean) * (lean - old_lean) / slope


def _leaned(middle, u, arm, lean: float) -> tuple[float, float, float]:
    """G after the platform's roll by ψ about the axis û through the pivots' midpoint
    (Rodrigues, eq. 10); positive ψ lowers the B side [m]."""
    c, s = math.cos(lean), math.sin(lean)
    ux, uy, uz = u
    gx, gy, gz = arm
    along = ux * gx + uy * gy + uz * gz
    cross = (uy * gz - uz * gy, uz * gx - ux * gz, ux * gy - uy * gx)
    return tuple(middle[i] + arm[i] * c + cross[i] * s + u[i] * along * (1.0 - c) for i in range(3))
