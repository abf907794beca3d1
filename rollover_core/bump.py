"""The 3D analytic bump model (sec. 2.8, eq. 13–26).

The ground under B drops by d at once. Rotation 0–1 turns the unit about A–C until B
lands; the impact keeps only the motion that the axis B–C allows (eq. 17); rotation 1–2
turns it about B–C until the kinetic energy is spent. ϕ2, the tilt at that turning point,
is the result; if the energy suffices to lift the centre of gravity over B–C, it rolls over.

One kernel, :func:`bump_arrays`, serves a single unit and a batch of units: vectors have
their components on axis 0, so shape (3,) is one unit and (3, N) is N of them.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .errors import InputError
from .geometry import cross, delta_theta, dot, height_reserve, norm, rotate
from .rigid_unit import GRAVITY, RigidUnit

FORMULATIONS = ("exact", "thesis")
"""``exact`` uses perpendicular distances to the axis in eq. 15–17 (parallel-axis
theorem); ``thesis`` uses the full lengths |r_AG|, |r_AB| as printed in the thesis."""



def check_formulation(formulation: str) -> bool:
    """True for ``thesis``, False for ``exact``; anything else is an error."""
    if formulation not in FORMULATIONS:
        raise InputError("formulation", f"must be one of {', '.join(FORMULATIONS)}")
    return formulation == "thesis"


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
    horizontal = np.sqrt(r_axis[0] ** 2 + r_axis[1] ** 2)
    px, py = r_axis[0] / horizontal, r_axis[1] / horizontal
    along = r_cg[0] * px + r_cg[1] * py
    axis_height = along / horizontal * r_axis[2]
    # Horizontal normal ẑ × p; its sign is fixed by the side the inner point lies on.
    offset = r_cg[1] * px - r_cg[0] * py
    inner_side = np.where(r_inner[1] * px - r_inner[0] * py >= 0.0, 1.0, -1.0)
    return np.arctan2(r_cg[2] - axis_height, offset * inner_side)


def impact_state(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, thesis=False):
    """Rotation 0–1 and the impact (eq. 13–19): the state from which rotation 1–2 starts.

    Arguments as :func:`bump_arrays`. Returns a dict with ``phi0``, ``phi1`` [rad], the
    axis ``u_BC1`` and vector ``r_B_C1`` [m], ``r_B_AG1`` [kg·m], ``r_B_A1`` [m],
    ``lift`` (energy after impact over g) [kg·m], ``reserve`` (the rise of the
    mass-weighted centre of gravity that brings it over B–C) [kg·m], ``excess`` =
    lift − reserve (+inf where the unit tips already in rotation 0–1) [kg·m],
    ``m_BAG`` [kg], and the energies ``energy_released_j``, ``energy_after_impact_j`` [J].
    """
    r_A_B = np.asarray(r_B, dtype=float)
    r_C = np.asarray(r_C, dtype=float)
    r_A_G = np.asarray(r_G, dtype=float)
    inertia = np.asarray(inertia_G, dtype=float)
    d = np.asarray(d, dtype=float)
    m_G = np.asarray(m_G, dtype=float)
    m_A = np.asarray(m_A, dtype=float)
    m_B = np.asarray(m_B, dtype=float)

    # State 0: tilt about B–C at rest.
    m_BAG = m_G + m_A
    r_B_C0 = r_C - r_A_B
    r_B_AG0 = (r_A_G - r_A_B) * m_G + (-r_A_B) * m_A
    phi0 = tilt_angle(r_B_C0, r_B_AG0 / m_BAG, -r_A_B)

    # Rotation 0–1 about A–C (eq. 14): B drops by d.
    u_AC = r_C / norm(r_C)
    theta01 = delta_theta(u_AC, r_A_B, -d)
    r_A_B1 = rotate(r_A_B, u_AC, theta01)
    r_A_G1 = rotate(r_A_G, u_AC, theta01)

    # Energy (eq. 15–16): ω1² = 2 g A_0.
    inertia_AC = (
        u_AC[0] * (inertia[0, 0] * u_AC[0] + inertia[0, 1] * u_AC[1] + inertia[0, 2] * u_AC[2])
        + u_AC[1] * (inertia[1, 0] * u_AC[0] + inertia[1, 1] * u_AC[1] + inertia[1, 2] * u_AC[2])
        + u_AC[2] * (inertia[2, 0] * u_AC[0] + inertia[2, 1] * u_AC[1] + inertia[2, 2] * u_AC[2])
    )
    if thesis:
        lever_G_sq = dot(r_A_G, r_A_G)
        lever_B_sq = dot(r_A_B, r_A_B)
    else:
        lever_G_sq = dot(r_A_G, r_A_G) - dot(u_AC, r_A_G) ** 2
        lever_B_sq = dot(r_A_B, r_A_B) - dot(u_AC, r_A_B) ** 2
    released_over_g = m_G * (r_A_G[2] - r_A_G1[2]) + m_B * d
    half_omega1_sq = GRAVITY * released_over_g / (inertia_AC + m_G * lever_G_sq + m_B * lever_B_sq)

    # Impact (eq. 17): keep the motion compatible with the new axis B–C.
    r_B_C1 = r_C - r_A_B1
    u_BC1 = r_B_C1 / norm(r_B_C1)
    r_B_G1 = r_A_G1 - r_A_B1
    n_ACG1 = cross(u_AC, r_A_G1)
    n_BCG1 = cross(u_BC1, r_B_G1)
    cos_normals = dot(n_ACG1, n_BCG1) / (norm(n_ACG1) * norm(n_BCG1))
    energy_after = half_omega1_sq * (inertia_AC * dot(u_AC, u_BC1) ** 2 + m_G * lever_G_sq * cos_normals**2)

    # Start of rotation 1–2 (eq. 18–19): the mass-weighted vector of G and A about B–C.
    r_B_AG1 = r_B_G1 * m_G + (-r_A_B1) * m_A
    phi1 = tilt_angle(r_B_C1, r_B_AG1 / m_BAG, -r_A_B1)
    lift = energy_after / GRAVITY
    reserve = height_reserve(u_BC1, r_B_AG1)
    tips_in_01 = np.isnan(theta01) | (phi1 >= np.pi / 2) | (phi0 >= np.pi / 2)
    return {
        "phi0": phi0,
        "phi1": phi1,
        "u_BC1": u_BC1,
        "r_B_C1": r_B_C1,
        "r_B_AG1": r_B_AG1,
        "r_B_A1": -r_A_B1,
        "lift": lift,
        "reserve": reserve,
        "excess": np.where(tips_in_01, np.inf, lift - reserve),
        "m_BAG": m_BAG,
        "energy_released_j": GRAVITY * released_over_g,
        "energy_after_impact_j": energy_after,
    }


def bump_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, thesis=False):
    """ϕ0, ϕ1, ϕ2 and the energy book of the bump under B (eq. 13–26), shape-generic.

    Parameters
    ----------
    r_B, r_C, r_G : array_like, shape (3, ...)
        Pivot B, coupling C and centre of gravity G in the model frame, A at the origin [m].
    m_G, m_A, m_B : array_like, shape (...)
        Mass of platform + cargo and of the running-gear sets at A and B [kg].
    inertia_G : array_like, shape (3, 3, ...)
        Inertia tensor of platform + cargo about G [kg·m²].
    d : array_like, shape (...)
        Bump height: how far the ground under B drops [m].
    thesis : bool
        Use the thesis' printed full lengths in eq. 15–17 instead of perpendicular distances.

    Returns
    -------
    dict of numpy.ndarray
        ``phi0``, ``phi1``, ``phi2`` [rad] (ϕ2 is π/2 where it rolls over), ``rollover``
        [bool], ``excess`` [kg·m] (energy after impact minus the energy needed to lift the
        centre of gravity over B–C, divided by g: zero or more means rollover; +inf where
        the unit already tips in rotation 0–1), and the energy book [J]:
        ``energy_released_j`` (potential energy released in 0–1, equal to the kinetic
        energy at impact), ``energy_after_impact_j`` (eq. 17), ``energy_absorbed_j``,
        ``energy_to_tip_j`` (what lifting G over B–C after impact takes).
    """
    state = impact_state(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, thesis=thesis)
    rollover = state["excess"] >= 0.0
    # Rotation 1–2 (eq. 20–21) to the turning point, then its tilt (eq. 22–26).
    theta12 = delta_theta(state["u_BC1"], state["r_B_AG1"], np.where(rollover, 0.0, state["lift"]))
    r_B_AG2 = rotate(state["r_B_AG1"], state["u_BC1"], theta12)
    phi2 = tilt_angle(state["r_B_C1"], r_B_AG2 / state["m_BAG"], state["r_B_A1"])
    released = state["energy_released_j"]
    after = state["energy_after_impact_j"]
    return {
        "phi0": state["phi0"],
        "phi1": state["phi1"],
        "phi2": np.where(rollover, np.pi / 2, phi2),
        "rollover": rollover,
        "excess": state["excess"],
        "energy_released_j": released,
        "energy_after_impact_j": after,
        "energy_absorbed_j": released - after,
        "energy_to_tip_j": GRAVITY * state["reserve"],
    }


def unit_arrays(unit: RigidUnit) -> dict:
    """The keyword arguments of :func:`bump_arrays` for one :class:`RigidUnit`."""
    return {
        "r_B": np.array(unit.r_B_m),
        "r_C": np.array(unit.r_C_m),
        "r_G": np.array(unit.r_G_m),
        "m_G": unit.mass_G_kg,
        "m_A": unit.mass_A_kg,
        "m_B": unit.mass_B_kg,
        "inertia_G": np.array(unit.inertia_G_kgm2),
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


def check_bump_height(d: float, name: str = "dz") -> float:
    d = float(d)
    if not np.isfinite(d):
        raise InputError(name, "must be a finite number")
    if d < 0.0:
        raise InputError(name, "must not be negative (the ground drops by d)")
    return d


def bump_response(unit: RigidUnit, bump_height_m: float, formulation: str = "exact") -> BumpResult:
    """The bump under B for one unit (eq. 13–26).

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    bump_height_m : float
        Drop of the ground under B, d [m].
    formulation : {"exact", "thesis"}
        See :data:`FORMULATIONS`.
    """
    thesis = check_formulation(formulation)
    d = check_bump_height(bump_height_m)
    out = bump_arrays(**unit_arrays(unit), d=d, thesis=thesis)
    return BumpResult(
        phi0_deg=float(np.degrees(out["phi0"])),
        phi1_deg=float(np.degrees(out["phi1"])),
        phi2_deg=float(np.degrees(out["phi2"])),
        rollover=bool(out["rollover"]),
        bump_height_m=d,
        formulation=formulation,
        energy_released_j=float(out["energy_released_j"]),
        energy_after_impact_j=float(out["energy_after_impact_j"]),
        energy_absorbed_j=float(out["energy_absorbed_j"]),
        energy_to_tip_j=float(out["energy_to_tip_j"]),
    )
