"""Ground contact at the design bump: does the cargo or the platform touch the ground on
the tipping side before the unit comes to rest at ϕ2? (The thesis proposes the check,
sec. 5; MODEL.md, "The bump problem".)

The outer bottom edges on the tipping side are followed through the bump's two rotations
(eq. 14 and 20–21): rotation 0–1 about A–C by θ01, then rotation 1–2 about B–C by θ12, the
axis through B where it lands. The cargo's edge is its bottom on the deck at its outer
side; the platform's is the underside of the deck slab (at pivot height, where the model's
slab ends) at the deck's outer side. Each edge runs along the trailer, and a rotation moves
its points' heights linearly along it, so its lowest point is one of its two ends.

The ground on the tipping side is taken at the dropped level: pivot height plus d below the
pivots, i.e. the edge the running gear went over extends under the overhang. That is the
conservative reading; a dip only under the wheels leaves more room.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .bump import check_formulation, impact_state, tilt_angle, unit_arrays
from .geometry import delta_theta, rotate
from .rigid_unit import RigidUnit
from .unit import Cargo, TrailerType

BODIES = ("cargo", "platform")


@dataclass(frozen=True)
class GroundContact:
    """Ground contact for the bump under one side. Heights [m], angles [°].

    ``touches`` says whether an edge reaches the ground before the unit comes to rest at ϕ2
    (or before it tips over, when it rolls over). ``touch_tilt_deg`` is the tilt ϕ at
    which the first edge would reach the ground, continuing the rotation past ϕ2 if need
    be; None if no edge reaches it before the centre of gravity is over the tipping axis.
    ``clearance_at_rest_m`` is the smallest gap between an edge and the ground at ϕ2
    (negative: that far below the ground surface, i.e. it touched); None on rollover.
    ``body`` names the edge that decides: the one that touches first, or else the one
    with the least clearance at rest. ``clearance_before_bump_m`` is the lowest edge's
    height above the ground standing on level ground.
    """

    side: str
    touches: bool
    body: str
    touch_tilt_deg: float | None
    clearance_at_rest_m: float | None
    clearance_before_bump_m: float


def _edge_points(trailer: TrailerType, cargo: Cargo) -> dict[str, np.ndarray]:
    """The ends of the right-hand outer bottom edges, model frame, shape (3, 2) each [m]."""
    centre_x = trailer.pivot_track_m / 2.0
    deck_z = trailer.deck_height_m - trailer.pivot_height_m
    cargo_x = centre_x + cargo.cg_lateral_offset_m + cargo.width_m / 2.0
    cargo_rear = cargo.cg_from_rear_m - cargo.length_m / 2.0 - trailer.pivot_from_rear_m
    platform_x = centre_x + trailer.platform_width_m / 2.0
    platform_rear = -trailer.pivot_from_rear_m
    return {
        "cargo": np.array([[cargo_x, cargo_x], [cargo_rear, cargo_rear + cargo.length_m], [deck_z, deck_z]]),
        "platform": np.array([[platform_x, platform_x],
                              [platform_rear, platform_rear + trailer.platform_length_m], [0.0, 0.0]]),
    }


def _first_touch(axis, through, points, ground_z, angle_limit):
    """Smallest rotation (same sense as ``angle_limit``) about the axis through ``through``
    that brings one of the points to ``ground_z``; NaN where none reaches it [rad]."""
    arms = points - through[:, None]
    angles = delta_theta(np.repeat(axis[:, None], arms.shape[1], axis=1), arms, ground_z - points[2])
    same_sense = np.where(np.sign(angles) == np.sign(angle_limit), np.abs(angles), np.nan)
    return float(np.nanmin(same_sense)) if np.any(np.isfinite(same_sense)) else math.nan


def ground_contact(unit: RigidUnit, trailer: TrailerType, cargo: Cargo, bump_height_m: float,
                   formulation: str = "exact", side: str = "right") -> GroundContact:
    """Ground contact of the outer bottom edges on the tipping side at a bump (see module).

    Parameters
    ----------
    unit : RigidUnit
        ``assemble_unit(trailer, cargo)``, not mirrored.
    trailer, cargo : TrailerType, Cargo
        Where the edges are.
    bump_height_m : float
        Drop of the ground under the tipping side's running gear, d [m].
    formulation : str
        The impact formulation of :mod:`rollover_core.bump`.
    side : {"left", "right"}
        "right" drops the ground under B, "left" under A (evaluated on the mirrored unit).
    """
    thesis = check_formulation(formulation)
    d = float(bump_height_m)
    w = unit.pivot_track_m
    edges = _edge_points(trailer, cargo)
    if side == "left":
        unit = unit.mirrored()
        mirrored_cargo = Cargo(**{**vars(cargo), "cg_lateral_offset_m": -cargo.cg_lateral_offset_m})
        edges = _edge_points(trailer, mirrored_cargo)
    ground_z = -trailer.pivot_height_m - d
    r_B, r_C, r_G = (np.array(v) for v in (unit.r_B_m, unit.r_C_m, unit.r_G_m))
    m_G, m_A = unit.mass_G_kg, unit.mass_A_kg

    # Rotation 0–1 about A–C (eq. 14): B drops by d.
    axis_01 = r_C / np.linalg.norm(r_C)
    theta01 = float(delta_theta(axis_01, r_B, -d))
    state = impact_state(**unit_arrays(unit), d=d, thesis=thesis)
    rolls_over = bool(state["excess"] >= 0.0)
    lowest_before = min(float(points[2].min()) for points in edges.values()) - (ground_z + d)
    if not math.isfinite(theta01):
        # No rotation about A–C brings B down by d: the unit tips over A–C instead.
        return GroundContact(side, False, "cargo", None, None, lowest_before)
    b1 = rotate(r_B, axis_01, theta01)
    g1 = rotate(r_G, axis_01, theta01)
    # Rotation 1–2 about B–C (eq. 20–21) of the mass-weighted vector of G and A about B.
    axis_12 = (r_C - b1) / np.linalg.norm(r_C - b1)
    weighted = m_G * (g1 - b1) - m_A * b1
    # The turn that lifts G over B–C (a hair short of it, where arccos is still defined).
    tipping = float(delta_theta(axis_12, weighted, float(state["reserve"]) * (1.0 - 1e-12)))
    theta12 = tipping if rolls_over else float(delta_theta(axis_12, weighted, float(state["lift"])))

    def tilt_01(angle):
        b, g = rotate(r_B, axis_01, angle), rotate(r_G, axis_01, angle)
        return math.degrees(float(tilt_angle(r_C - b, (m_G * (g - b) - m_A * b) / (m_G + m_A), -b)))

    def tilt_12(angle):
        turned = rotate(weighted, axis_12, angle) / (m_G + m_A)
        return math.degrees(float(tilt_angle(r_C - b1, turned, -b1)))

    found = []
    for body in BODIES:
        points = edges[body]
        touch_01 = _first_touch(axis_01, np.zeros(3), points, ground_z, theta01)
        points_1 = rotate(points, axis_01, theta01)
        touch_12 = _first_touch(axis_12, b1, points_1, ground_z, tipping)
        clearance = None
        if not rolls_over:
            at_rest = b1[:, None] + rotate(points_1 - b1[:, None], axis_12, theta12)
            clearance = float(at_rest[2].min() - ground_z)
        if math.isfinite(touch_01) and touch_01 <= abs(theta01):
            found.append((True, (0, touch_01), body, tilt_01(math.copysign(touch_01, theta01)), clearance))
            continue
        reached = math.isfinite(touch_12) and touch_12 <= abs(tipping)
        touches = reached and touch_12 <= abs(theta12)
        found.append((touches, (1, touch_12 if reached else math.inf), body,
                      tilt_12(math.copysign(touch_12, tipping)) if reached else None, clearance))
    touching = [entry for entry in found if entry[0]]
    if touching:
        decisive = min(touching, key=lambda entry: entry[1])
    elif rolls_over:
        decisive = min(found, key=lambda entry: entry[1])
    else:
        decisive = min(found, key=lambda entry: entry[4])
    clearances = [entry[4] for entry in found if entry[4] is not None]
    return GroundContact(
        side=side,
        touches=decisive[0],
        body=decisive[2],
        touch_tilt_deg=decisive[3],
        clearance_at_rest_m=min(clearances) if clearances else None,
        clearance_before_bump_m=lowest_before,
    )
