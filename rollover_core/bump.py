"""The 3D analytic bump model (sec. 2.8, eq. 13–26).

The ground under B drops by d at once. Rotation 0–1 turns the unit about A–C until B
lands; the impact keeps only the motion that the axis B–C allows; rotation 1–2 turns it
about B–C until the kinetic energy is spent. ϕ2, the tilt at that turning point,
is the result; if the energy suffices to lift the centre of gravity over B–C, it rolls over.

One kernel, :func:`bump_arrays`, serves a single unit and a batch of units. It works on
vector components: plain floats for one unit (fast in pure Python), numpy arrays for a
batch (vectors with x, y, z on axis 0, shape (3, N)); see :mod:`rollover_core.geometry`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from enum import StrEnum

import numpy as np

from .errors import InputError, checked_number
from .geometry import (
    ARRAY,
    SCALAR,
    cos_sin_of_terms,
    delta_theta_cos_sin,
    delta_theta_terms,
    height_reserve_components,
    rotate_by_cos_sin,
)
from .conditions import LEVEL_FIELD
from .rigid_unit import GRAVITY, RigidUnit


class Formulation(StrEnum):
    """How the impact at B keeps energy; :data:`FORMULATIONS` says what each means."""

    IMPULSE = "impulse"
    EXACT = "exact"
    THESIS = "thesis"


FORMULATIONS = tuple(formulation.value for formulation in Formulation)
"""How the impact at B keeps energy (docs/model.md, "The impact: three formulations").

- ``impulse`` (default): the impulses at B and C both lie on the line B–C, so the unit's
  angular momentum about B–C is conserved through the impact; what a rigid body does, and
  what the multibody simulation converges to as the tyres stiffen.
- ``exact``: the thesis' energy heuristic (eq. 17) with perpendicular distances to the
  axes (parallel-axis theorem): the box's spin and G's motion are projected onto B–C
  separately. Usually a little more conservative than ``impulse``.
- ``thesis``: ``exact`` with the full lengths |r_AG|, |r_AB| as printed in the thesis,
  for reproducing its published figures.
"""

DEFAULT_FORMULATION = "impulse"

HALF_PI = math.pi / 2.0


def check_formulation(formulation: str) -> str:
    """The formulation itself, if it is one of :data:`FORMULATIONS`; otherwise an error."""
    if formulation not in FORMULATIONS:
        raise InputError("formulation", f"must be one of {', '.join(FORMULATIONS)}")
    return formulation


def _tilt(ax, ay, az, gx, gy, gz, inner_x, inner_y, xp):
    """Signed tilt of eq. 22–26 in components; see :func:`tilt_angle`."""
    horizontal = xp.sqrt(ax * ax + ay * ay)
    px, py = ax / horizontal, ay / horizontal
    axis_height = (gx * px + gy * py) / horizontal * az
    # Horizontal normal ẑ × p; its sign is fixed by the side the inner point lies on.
    offset = gy * px - gx * py
    return xp.atan2(gz - axis_height, offset * xp.sign(inner_y * px - inner_x * py))


def tilt_angle(r_axis, r_cg, r_inner):
    """Signed tilt ϕ of a centre of gravity about a tipping axis (eq. 22–26) [rad].

    Parameters
    ----------
    r_axis : array_like, shape (3, ...)
        Vector along the tipping axis, from its end on the ground side (B) to C [m].
    r_cg : array_like, shape (3, ...)
        Centre of gravity relative to the same end, a = r_B(AG)/(m_G + m_A) [m].
    r_inner : array_like, shape (3, ...)
        Any point on the stable side, relative to the same end (B→A) [m]; sets the sign.

    Returns
    -------
    numpy.ndarray
        ϕ = atan2(height of G over the axis, horizontal distance from the axis' vertical
        plane): ϕ = arccos(|b − (b·p)p| / |a − c|) of eq. 26 while G is on the stable side,
        90° when G stands over the axis, above 90° once it has passed it.
    """
    r_axis, r_cg, r_inner = (np.asarray(v, dtype=float) for v in (r_axis, r_cg, r_inner))
    return _tilt(*r_axis, *r_cg, r_inner[0], r_inner[1], ARRAY)


def tilt_in_field(r_axis, r_cg, r_inner, field=None) -> float:
    """Signed tilt ϕ (eq. 22–26) of one unit measured against the effective up ê = −f/|f|
    [rad]; :func:`tilt_angle` for plain floats, and for level ground when ``field`` is None.

    ``r_axis``, ``r_cg``, ``r_inner``: 3 floats each, as :func:`tilt_angle` [m]; ``field``
    the effective field in the unit's frame [m/s²].
    """
    if field is not None:
        (r_axis, r_cg, r_inner), _, _ = _in_field_frame((r_axis, r_cg, r_inner), field, SCALAR)
    return _tilt(*r_axis, *r_cg, r_inner[0], r_inner[1], SCALAR)


def _components(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, field=None):
    """The inputs as floats for one unit, or as float arrays for a batch, and their math.

    The field comes back as None for level, still ground given as such.
    """
    scalars = (m_G, m_A, m_B, d)
    if field is not None and isinstance(field, tuple) and field == LEVEL_FIELD:
        field = None
    if all(isinstance(v, (float, int)) for v in scalars) and all(
        isinstance(v, tuple) for v in (r_B, r_C, r_G, inertia_G)
    ) and (field is None or isinstance(field, tuple)):
        # Tuples of floats, as :func:`unit_arrays` gives them: one unit, nothing to convert.
        return (r_B, r_C, r_G), inertia_G, [float(v) for v in scalars], field, SCALAR
    one_unit = (
        all(np.ndim(v) == 0 for v in scalars)
        and all(np.shape(v) == (3,) for v in (r_B, r_C, r_G))
        and np.shape(inertia_G) == (3, 3)
        and (field is None or np.shape(field) == (3,))
    )
    if one_unit:
        vectors = [tuple(float(c) for c in v) for v in (r_B, r_C, r_G)]
        inertia = tuple(tuple(float(c) for c in row) for row in inertia_G)
        field = None if field is None else tuple(float(c) for c in field)
        return vectors, inertia, [float(v) for v in scalars], field, SCALAR
    vectors = [_as_arrays(v) for v in (r_B, r_C, r_G)]
    inertia = _as_arrays(inertia_G)
    field = None if field is None else _as_arrays(field)
    return vectors, inertia, [np.asarray(v, dtype=float) for v in scalars], field, ARRAY


def _as_arrays(value):
    """A vector or tensor as a float array, or, given as a tuple, as a tuple of its
    components each a float array: components of different shapes broadcast in the
    kernel, so what is the same for many units is held once and computed once."""
    if isinstance(value, tuple):
        return tuple(_as_arrays(item) if isinstance(item, tuple) else np.asarray(item, dtype=float)
                     for item in value)
    return np.asarray(value, dtype=float)


def _in_field_frame(vectors, field, xp):
    """Vectors in a frame whose z is the effective up ê = −f/|f|.

    There the model of level ground holds unchanged, except that the ground, and with it
    the drop, is tilted: returns the turned vectors, the ground normal in the new frame,
    and |f| [m/s²]. x stays as close to the model's x as ê allows.
    """
    fx, fy, fz = field
    strength = xp.sqrt(fx * fx + fy * fy + fz * fz)
    ex, ey, ez = -fx / strength, -fy / strength, -fz / strength
    across = xp.sqrt(ey * ey + ez * ez)
    x_axis = (across, -ex * ey / across, -ex * ez / across)
    y_axis = (ey * x_axis[2] - ez * x_axis[1], ez * x_axis[0] - ex * x_axis[2], ex * x_axis[1] - ey * x_axis[0])
    axes = (x_axis, y_axis, (ex, ey, ez))
    # Component by component: stacking a batch's vectors to turn them in fewer, larger
    # operations copies more than it saves.
    turned = [tuple(q[0] * v[0] + q[1] * v[1] + q[2] * v[2] for q in axes) for v in vectors]
    return turned, (x_axis[2], y_axis[2], ez), strength


def impact_state(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation=DEFAULT_FORMULATION, field=None):
    """Rotation 0–1 and the impact (eq. 13–19): the state from which rotation 1–2 starts.

    Arguments as :func:`bump_arrays`; ``formulation`` is one of :data:`FORMULATIONS`,
    already checked. Returns a dict with ``phi0``, ``phi1`` [rad],
    ``lift`` (energy after impact over g) [kg·m], ``reserve`` (the rise of the
    mass-weighted centre of gravity that brings it over B–C) [kg·m], ``excess`` =
    lift − reserve (+inf where the unit tips already in rotation 0–1) [kg·m], the energies
    ``energy_released_j``, ``energy_after_impact_j`` [J], ``field_m_per_s2`` (|f|), and
    under ``start_12`` the components rotation 1–2 needs.
    """
    (vectors, inertia, (m_G, m_A, m_B, d), field, xp) = _components(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d,
                                                                     field)
    if xp is SCALAR:
        return _impact(_before_drop(*vectors, inertia, m_G, m_A, m_B, formulation, xp, field), d)
    with np.errstate(invalid="ignore", divide="ignore"):
        return _impact(_before_drop(*vectors, inertia, m_G, m_A, m_B, formulation, xp, field), d)


def excess_of_drop(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G,
                   formulation=DEFAULT_FORMULATION, field=None) -> Callable[[float], float]:
    """``impact_state(..., d)["excess"]`` as a function of d alone, for one unit [kg·m].

    Arguments as :func:`bump_arrays` without ``d``, for one unit. The inputs are converted,
    and what does not depend on d is computed, once rather than on every call: together
    half the cost of a call, when a root finder evaluates the same unit at many drops.
    """
    return _excess_function(_one_unit_before_drop(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation, field))


def bump_and_excess(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation=DEFAULT_FORMULATION,
                    field=None) -> tuple[dict, Callable[[float], float]]:
    """:func:`bump_arrays` at the drop d and :func:`excess_of_drop` for one unit, from one
    preparation of what does not depend on d. Arguments as :func:`bump_arrays`."""
    d = float(d)
    before_drop = _one_unit_before_drop(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation, field)
    return _rotation_12(_impact(before_drop, d)), _excess_function(before_drop)


def _one_unit_before_drop(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation, field):
    vectors, inertia, (m_G, m_A, m_B, _), field, xp = _components(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, 0.0,
                                                                   field)
    if xp is not SCALAR:
        raise InputError("r_B", "excess_of_drop takes one unit; use impact_state for a batch")
    return _before_drop(*vectors, inertia, m_G, m_A, m_B, formulation, xp, field)


def _excess_function(before_drop) -> Callable[[float], float]:
    def excess(d: float) -> float:
        return _impact(before_drop, float(d))["excess"]

    return excess


def excess_of_drop_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation=DEFAULT_FORMULATION,
                          field=None) -> Callable:
    """:func:`excess_of_drop` for a batch [kg·m]: arrays as :func:`bump_arrays` takes them
    without ``d`` (``field`` an array, a tuple or None, taken as given); the function returned takes
    drops that broadcast with them. What does not depend on d is computed once.
    """
    vectors = [_as_arrays(v) for v in (r_B, r_C, r_G)]
    inertia = _as_arrays(inertia_G)
    m_G, m_A, m_B = (np.asarray(v, dtype=float) for v in (m_G, m_A, m_B))
    field = None if field is None else _as_arrays(field)
    with np.errstate(invalid="ignore", divide="ignore"):
        before_drop = _before_drop(*vectors, inertia, m_G, m_A, m_B, formulation, ARRAY, field)

    def excess(d):
        with np.errstate(invalid="ignore", divide="ignore"):
            return _impact(before_drop, np.asarray(d, dtype=float))["excess"]

    return excess


def _before_drop(r_B, r_C, r_G, inertia, m_G, m_A, m_B, formulation, xp, field=None):
    """What the impact needs that does not depend on d: state 0, the axis A–C, and how
    much of the unit's motion the landing keeps; see :func:`_unit_part` and
    :func:`_under_field`."""
    return _under_field(_unit_part(r_B, r_C, r_G, inertia, m_G, m_A, m_B, formulation, xp), field, xp)


def _unit_part(r_B, r_C, r_G, inertia, m_G, m_A, m_B, formulation, xp):
    """What the bump takes from the unit alone, before any field or drop: the axis A–C,
    the moment of inertia about it, and how much of the unit's motion the landing keeps.

    Rotation 0–1 turns the body about A–C, which holds C, so in the body's own frame the
    new axis B–C, the inertia about C and every projection the impact takes are those of
    state 0. Only the speed of rotation 0–1 (eq. 15–16) depends on the drop. Moments of
    inertia and projections are the same in any frame, so none of this depends on the field.
    """
    bx, by, bz = r_B
    cx, cy, cz = r_C
    gx, gy, gz = r_G

    # The axis of rotation 0–1 (eq. 14) and the moment of inertia about it (eq. 15–16).
    length_AC = xp.sqrt(cx * cx + cy * cy + cz * cz)
    ux, uy, uz = cx / length_AC, cy / length_AC, cz / length_AC
    iux, iuy, iuz = _times(inertia, ux, uy, uz)
    inertia_AC = ux * iux + uy * iuy + uz * iuz
    lever_G_sq = gx * gx + gy * gy + gz * gz
    lever_B_sq = bx * bx + by * by + bz * bz
    if formulation != "thesis":
        lever_G_sq = lever_G_sq - (ux * gx + uy * gy + uz * gz) ** 2
        lever_B_sq = lever_B_sq - (ux * bx + uy * by + uz * bz) ** 2

    # The axis B–C in the body's frame.
    bcx, bcy, bcz = cx - bx, cy - by, cz - bz
    length_BC = xp.sqrt(bcx * bcx + bcy * bcy + bcz * bcz)
    vx, vy, vz = bcx / length_BC, bcy / length_BC, bcz / length_BC
    cos_axes = ux * vx + uy * vy + uz * vz
    if formulation == "impulse":
        # (v̂·J·û)² / (v̂·J·v̂), J the unit's inertia about C: the angular momentum about B–C
        # is kept. B lies on B–C and drops out of both; A lies on A–C, out of the first.
        sx, sy, sz = gx - cx, gy - cy, gz - cz
        s_sq = sx * sx + sy * sy + sz * sz
        v_s = vx * sx + vy * sy + vz * sz
        v_c = vx * cx + vy * cy + vz * cz
        ivx, ivy, ivz = _times(inertia, vx, vy, vz)
        coupling = vx * iux + vy * iuy + vz * iuz + m_G * (s_sq * cos_axes - (ux * sx + uy * sy + uz * sz) * v_s)
        about_BC = (vx * ivx + vy * ivy + vz * ivz + m_G * (s_sq - v_s * v_s)
                    + m_A * (cx * cx + cy * cy + cz * cz - v_c * v_c))
        kept_inertia = coupling * coupling / about_BC
    else:
        # Eq. 17: the box's spin and G's motion projected onto B–C separately.
        n1x, n1y, n1z = uy * gz - uz * gy, uz * gx - ux * gz, ux * gy - uy * gx
        bgx, bgy, bgz = gx - bx, gy - by, gz - bz
        n2x, n2y, n2z = vy * bgz - vz * bgy, vz * bgx - vx * bgz, vx * bgy - vy * bgx
        cos_normals = (n1x * n2x + n1y * n2y + n1z * n2z) / xp.sqrt(
            (n1x * n1x + n1y * n1y + n1z * n1z) * (n2x * n2x + n2y * n2y + n2z * n2z))
        kept_inertia = inertia_AC * cos_axes**2 + m_G * lever_G_sq * cos_normals**2
    return (r_B, r_C, r_G, m_G, m_A, m_B, (ux, uy, uz), inertia_AC + m_G * lever_G_sq + m_B * lever_B_sq,
            kept_inertia)


def _under_field(unit_part, field, xp):
    """:func:`_unit_part` completed by the field: state 0 and the vectors the impact turns.

    Under an effective field f (:mod:`rollover_core.conditions`) the heights, the tilts and
    the drop are computed in a frame whose z is ê = −f/|f|, with the ground normal to drop
    along; None for level, still ground.
    """
    r_B, r_C, r_G, m_G, m_A, m_B, (ux, uy, uz), inertia_about_AC, kept_inertia = unit_part
    m_BAG = m_G + m_A
    ground_normal, strength = None, GRAVITY
    if field is not None:
        (r_B, r_C, r_G, (ux, uy, uz)), ground_normal, strength = _in_field_frame((r_B, r_C, r_G, (ux, uy, uz)),
                                                                                 field, xp)
    bx, by, bz = r_B
    cx, cy, cz = r_C
    gx, gy, gz = r_G

    # State 0: tilt about B–C at rest, of the centre of gravity of G and A.
    phi0 = _tilt(cx - bx, cy - by, cz - bz, ((gx - bx) * m_G - bx * m_A) / m_BAG,
                 ((gy - by) * m_G - by * m_A) / m_BAG, ((gz - bz) * m_G - bz * m_A) / m_BAG, -bx, -by, xp)
    # Rotation 0–1 (eq. 14) lowers B along the ground's normal; all but the drop is known.
    drop_terms = delta_theta_terms(ux, uy, uz, bx, by, bz, xp, along=ground_normal)
    return (r_B, r_C, r_G, m_G, m_A, m_B, m_BAG, phi0, (ux, uy, uz), inertia_about_AC, kept_inertia,
            ground_normal, strength, drop_terms, xp)


def _times(inertia, bx, by, bz):
    """I · b for an inertia tensor I in components [kg·m² · b's unit]."""
    return (inertia[0][0] * bx + inertia[0][1] * by + inertia[0][2] * bz,
            inertia[1][0] * bx + inertia[1][1] * by + inertia[1][2] * bz,
            inertia[2][0] * bx + inertia[2][1] * by + inertia[2][2] * bz)


def _impact(before_drop, d):
    (r_B, r_C, r_G, m_G, m_A, m_B, m_BAG, phi0, (ux, uy, uz), inertia_about_AC, kept_inertia, ground_normal,
     strength, drop_terms, xp) = before_drop
    bx, by, bz = r_B
    cx, cy, cz = r_C
    gx, gy, gz = r_G

    # Rotation 0–1 about A–C (eq. 14): B drops by d, along the ground's normal.
    cos01, sin01 = cos_sin_of_terms(drop_terms, -d, xp)
    b1x, b1y, b1z = rotate_by_cos_sin(bx, by, bz, ux, uy, uz, cos01, sin01)
    g1x, g1y, g1z = rotate_by_cos_sin(gx, gy, gz, ux, uy, uz, cos01, sin01)

    # Energy (eq. 15–16): ω1² = 2 |f| A_0, heights along ê (z of this frame).
    released_over_g = m_G * (gz - g1z) + m_B * (d if ground_normal is None else bz - b1z)
    half_omega1_sq = strength * released_over_g / inertia_about_AC

    # The impact keeps the motion compatible with the new axis B–C.
    bc1x, bc1y, bc1z = cx - b1x, cy - b1y, cz - b1z
    length_BC1 = xp.sqrt(bc1x * bc1x + bc1y * bc1y + bc1z * bc1z)
    vx, vy, vz = bc1x / length_BC1, bc1y / length_BC1, bc1z / length_BC1
    bgx, bgy, bgz = g1x - b1x, g1y - b1y, g1z - b1z
    energy_after = half_omega1_sq * kept_inertia

    # Start of rotation 1–2 (eq. 18–19): the mass-weighted vector of G and A about B–C.
    wx, wy, wz = bgx * m_G - b1x * m_A, bgy * m_G - b1y * m_A, bgz * m_G - b1z * m_A
    phi1 = _tilt(bc1x, bc1y, bc1z, wx / m_BAG, wy / m_BAG, wz / m_BAG, -b1x, -b1y, xp)
    lift = energy_after / strength
    reserve = height_reserve_components(vx, vy, vz, wx, wy, wz, xp)
    if xp is SCALAR:
        tips_in_01 = math.isnan(cos01) or phi1 >= HALF_PI or phi0 >= HALF_PI
    else:
        tips_in_01 = np.isnan(cos01) | (phi1 >= HALF_PI) | (phi0 >= HALF_PI)
    return {
        "phi0": phi0,
        "phi1": phi1,
        "lift": lift,
        "reserve": reserve,
        "excess": xp.where(tips_in_01, xp.inf, lift - reserve),
        "energy_released_j": strength * released_over_g,
        "field_m_per_s2": strength,
        "energy_after_impact_j": energy_after,
        "start_12": (xp, m_BAG, (vx, vy, vz), (wx, wy, wz), (bc1x, bc1y, bc1z), (-b1x, -b1y)),
    }


def bump_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation=DEFAULT_FORMULATION, field=None):
    """ϕ0, ϕ1, ϕ2 and the energy book of the bump under B (eq. 13–26).

    Parameters
    ----------
    r_B, r_C, r_G : array_like, shape (3,) or (3, ...)
        Pivot B, coupling C and centre of gravity G in the model frame, A at the origin [m].
    m_G, m_A, m_B : float or array_like, shape (...)
        Mass of platform + cargo and of the running-gear sets at A and B [kg].
    inertia_G : array_like, shape (3, 3) or (3, 3, ...)
        Inertia tensor of platform + cargo about G [kg·m²].
    d : float or array_like, shape (...)
        Bump height: how far the ground under B drops [m].
    formulation : {"impulse", "exact", "thesis"}
        How the impact keeps energy; see :data:`FORMULATIONS`. Not checked here (the
        kernel is the hot path): callers check it with :func:`check_formulation`.
    field : array_like, shape (3,) or (3, ...), optional
        The effective field f in the unit's frame [m/s²]
        (:func:`rollover_core.conditions.effective_field`); None for level, still ground.
        Heights in the energy book and the tilt are taken along ê = −f/|f|; the drop stays
        along the ground's normal.

    Returns
    -------
    dict
        Floats for one unit, arrays for a batch: ``phi0``, ``phi1``, ``phi2`` [rad] (ϕ2 is
        π/2 where it rolls over), ``rollover`` [bool], ``excess`` [kg·m] (energy after
        impact minus the energy needed to lift the centre of gravity over B–C, divided by
        g: zero or more means rollover; +inf where the unit already tips in rotation
        0–1), and the energy book [J]: ``energy_released_j`` (potential energy released
        in 0–1, equal to the kinetic energy at impact), ``energy_after_impact_j``
        (the formulation's impact), ``energy_absorbed_j``, ``energy_to_tip_j`` (what lifting G over B–C
        after impact takes).
    """
    return _rotation_12(impact_state(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation=formulation,
                                     field=field))


def _rotation_12(state):
    """:func:`bump_arrays`' result from the :func:`impact_state` it starts from."""
    xp, m_BAG, (vx, vy, vz), (wx, wy, wz), axis, (inner_x, inner_y) = state["start_12"]
    rollover = state["excess"] >= 0.0
    # Rotation 1–2 (eq. 20–21) to the turning point, then its tilt (eq. 22–26).
    with np.errstate(invalid="ignore", divide="ignore"):
        cos12, sin12 = delta_theta_cos_sin(vx, vy, vz, wx, wy, wz, xp.where(rollover, 0.0, state["lift"]), xp)
        w2 = rotate_by_cos_sin(wx, wy, wz, vx, vy, vz, cos12, sin12)
        phi2 = _tilt(*axis, w2[0] / m_BAG, w2[1] / m_BAG, w2[2] / m_BAG, inner_x, inner_y, xp)
    released = state["energy_released_j"]
    after = state["energy_after_impact_j"]
    return {
        "phi0": state["phi0"],
        "phi1": state["phi1"],
        "phi2": xp.where(rollover, HALF_PI, phi2),
        "rollover": rollover,
        "excess": state["excess"],
        "energy_released_j": released,
        "energy_after_impact_j": after,
        "energy_absorbed_j": released - after,
        "energy_to_tip_j": state["field_m_per_s2"] * state["reserve"],
    }


def side_parts(unit: RigidUnit, formulation: str = DEFAULT_FORMULATION) -> tuple:
    """What the bump takes from one unit alone, for the bump under A (index 0: the mirrored
    unit's B) and under B (index 1), as floats.

    For :func:`bump_of_side`, which evaluates one side under one field or drop, and for
    :func:`prepare_sides`, which stacks both for many at once. ``formulation`` is one of
    :data:`FORMULATIONS`, already checked.
    """
    return tuple(_unit_part(*(arrays[name] for name in ("r_B", "r_C", "r_G", "inertia_G", "m_G", "m_A", "m_B")),
                            formulation, SCALAR)
                 for arrays in (unit_arrays(unit.mirrored()), unit_arrays(unit)))


def bump_of_side(part: tuple, d: float, field: tuple[float, float, float] | None = None) -> dict:
    """:func:`bump_arrays` for one side of :func:`side_parts`, on floats [rad, J].

    ``d`` [m] and ``field`` [m/s²] as for :func:`bump_arrays`.
    """
    return _rotation_12(_impact(_under_field(part, field, SCALAR), float(d)))


def prepare_sides(unit: RigidUnit, formulation: str = DEFAULT_FORMULATION, parts: tuple | None = None) -> tuple:
    """What the bump takes from one unit alone, for the bump under A (index 0: the mirrored
    unit's B) and under B (index 1), as one batch of two: arrays of shape (2, 1).

    For :func:`bump_of_sides`, which evaluates both sides under many fields or drops at
    once without computing this again. ``formulation`` is one of :data:`FORMULATIONS`,
    already checked; ``parts``, the unit's :func:`side_parts` if they are at hand.
    """
    left, right = side_parts(unit, formulation) if parts is None else parts
    # Each float of the two becomes a column (2, 1) of one table, in the same nesting.
    table = np.array([_leaves(left), _leaves(right)])
    columns = iter(table[:, index:index + 1] for index in range(table.shape[1]))
    return _nested(left, columns)


def _leaves(nested) -> list:
    return [leaf for item in nested for leaf in (_leaves(item) if isinstance(item, tuple) else (item,))]


def _nested(template, columns):
    return tuple(_nested(item, columns) if isinstance(item, tuple) else next(columns) for item in template)


def bump_of_sides(sides: tuple, d, field=None) -> dict:
    """:func:`bump_arrays` for the two sides of :func:`prepare_sides` [rad, J].

    ``d`` [m] and ``field`` [m/s²] as for :func:`bump_arrays`, shaped to broadcast with
    (2, 1): a drop of shape (1, K) or a field of shape (3, 1, K) gives results of shape
    (2, K), index 0 the bump under A.
    """
    if field is not None:
        field = np.asarray(field, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return _rotation_12(_impact(_under_field(sides, field, ARRAY), d))


def unit_arrays(unit: RigidUnit) -> dict:
    """The keyword arguments of :func:`bump_arrays` for one :class:`RigidUnit` (floats)."""
    return {
        "r_B": unit.r_B_m,
        "r_C": unit.r_C_m,
        "r_G": unit.r_G_m,
        "m_G": unit.mass_G_kg,
        "m_A": unit.mass_A_kg,
        "m_B": unit.mass_B_kg,
        "inertia_G": unit.inertia_G_kgm2,
    }


@dataclass(frozen=True)
class BumpResult:
    """Outcome of one bump (sec. 2.8). Angles in degrees, energies in joules."""

    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool
    bump_height_m: float
    formulation: str
    energy_released_j: float
    energy_after_impact_j: float
    energy_absorbed_j: float
    energy_to_tip_j: float

    def to_dict(self) -> dict:
        return asdict(self)


def check_bump_height(d: float, name: str = "dz", maximum: float | None = None) -> float:
    """A drop of the ground d [m]: finite, at least 0, and at most ``maximum`` if given."""
    return checked_number(name, d, minimum=0.0, strictly=False, maximum=maximum)


def check_bump_heights(bump_heights_m) -> np.ndarray:
    """Drops of the ground [m] as a flat array, each finite and at least 0."""
    heights = np.asarray(bump_heights_m, dtype=float).ravel()
    if heights.size == 0 or not np.all(np.isfinite(heights)) or np.any(heights < 0.0):
        raise InputError("bump_heights_m", "must be finite drops of at least 0 m")
    return heights


def bump_response(unit: RigidUnit, bump_height_m: float, formulation: str = DEFAULT_FORMULATION,
                  field: tuple[float, float, float] | None = None) -> BumpResult:
    """The bump under B for one unit (eq. 13–26).

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    bump_height_m : float
        Drop of the ground under B, d [m].
    formulation : {"impulse", "exact", "thesis"}
        See :data:`FORMULATIONS`.
    field : (f_x, f_y, f_z), optional
        The effective field in the unit's frame [m/s²]
        (:func:`rollover_core.conditions.effective_field`); None for level, still ground.
    """
    check_formulation(formulation)
    d = check_bump_height(bump_height_m)
    out = bump_arrays(**unit_arrays(unit), d=d, formulation=formulation, field=field)
    return BumpResult(
        phi0_deg=math.degrees(out["phi0"]),
        phi1_deg=math.degrees(out["phi1"]),
        phi2_deg=math.degrees(out["phi2"]),
        rollover=bool(out["rollover"]),
        bump_height_m=d,
        formulation=formulation,
        energy_released_j=float(out["energy_released_j"]),
        energy_after_impact_j=float(out["energy_after_impact_j"]),
        energy_absorbed_j=float(out["energy_absorbed_j"]),
        energy_to_tip_j=float(out["energy_to_tip_j"]),
    )
