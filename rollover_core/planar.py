"""The 2D approaches of sec. 2.7 (eq. 1–9): the unit seen from behind, C infinitely far.

A = (0, 0), B = (w, 0), G = (x_G, z_G). The ground under B drops by d; the unit first
turns about A by α = arcsin(d/w), then about B. ϕ_B is the elevation of G seen from B;
ϕ_B = 90° means G stands over B: rollover.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError, checked_number

APPROACHES = (1, 2, 3)


@dataclass(frozen=True)
class PlanarResult:
    """Outcome of one 2D approach.

    ``status`` is ``"ok"`` (``phi_b2_deg`` holds the tilt at the turning point),
    ``"rollover"`` (the arcsin argument reached 1) or ``"excluded"`` (approach 2 where
    cos γ < 0, outside the case the thesis derives it for); ``phi_b2_deg`` is None then.
    """

    approach: int
    status: str
    phi_b2_deg: float | None
    phi_b0_deg: float
    phi_b1_deg: float


def _check(w, x_g, z_g, d):
    for name, value in (("wheelbase_w", w), ("x_G", x_g), ("z_G", z_g), ("dz", d)):
        checked_number(name, value)
    if w <= 0.0:
        raise InputError("wheelbase_w", "must be greater than zero")
    if z_g <= 0.0:
        raise InputError("z_G", "must be above the pivots (greater than zero)")
    if not 0.0 < x_g < w:
        raise InputError("x_G", "must lie between the pivots (0 < x_G < wheelbase_w)")
    if not 0.0 <= d < w:
        raise InputError("dz", "must be at least 0 and less than wheelbase_w")


def planar_bump(approach: int, wheelbase_w: float, x_G: float, z_G: float, dz: float,
                radius_of_gyration_sq_m2: float = 0.0) -> PlanarResult:
    """ϕ_B2 by one of the thesis' 2D approaches.

    Parameters
    ----------
    approach : {1, 2, 3}
        1: energy conserved (eq. 1). 2: perfect damping along support B (eq. 2–5).
        3: damping with the mass distributed, inertia I_G about the longitudinal axis
        (eq. 6–9).
    wheelbase_w : float
        Pivot track w [m].
    x_G, z_G : float
        Centre of gravity, lateral from A and height above the pivots [m].
    dz : float
        Drop of the ground under B, d [m].
    radius_of_gyration_sq_m2 : float
        I_G/m about the longitudinal axis through G, approach 3 only [m²].
    """
    if approach not in APPROACHES:
        raise InputError("approach", "must be 1, 2 or 3")
    _check(wheelbase_w, x_G, z_G, dz)
    checked_number("radius_of_gyration_sq_m2", radius_of_gyration_sq_m2, minimum=0.0, strictly=False)
    r_a = math.hypot(x_G, z_G)
    r_b = math.hypot(wheelbase_w - x_G, z_G)
    phi_a0 = math.atan2(z_G, x_G)
    phi_b0 = math.atan2(z_G, wheelbase_w - x_G)
    alpha = math.asin(dz / wheelbase_w)
    phi_a1 = phi_a0 - alpha
    phi_b1 = phi_b0 + alpha
    cos_gamma = -math.cos(phi_a1 + phi_b1)  # γ = ∠AGB = π − ϕ_A − ϕ_B
    drop_share = (r_a / r_b) * (math.sin(phi_a0) - math.sin(phi_a1))
    if approach == 1:
        argument = (r_a * math.sin(phi_a0) + dz) / r_b
    elif approach == 2:
        if cos_gamma < 0.0:
            return PlanarResult(2, "excluded", None, math.degrees(phi_b0), math.degrees(phi_b1))
        argument = math.sin(phi_b1) + drop_share * cos_gamma**2
    else:
        k2 = radius_of_gyration_sq_m2
        argument = math.sin(phi_b1) + drop_share * (r_a**2 * cos_gamma**2 + k2) / (r_a**2 + k2)
    if argument >= 1.0:
        return PlanarResult(approach, "rollover", None, math.degrees(phi_b0), math.degrees(phi_b1))
    return PlanarResult(approach, "ok", math.degrees(math.asin(argument)), math.degrees(phi_b0), math.degrees(phi_b1))
