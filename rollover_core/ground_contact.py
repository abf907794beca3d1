"""Ground contact at the design bump: does the cargo or the platform touch the ground on
the tipping side before the unit comes to rest at ϕ2? (The thesis proposes the check,
sec. 5; docs/model.md, "The bump problem".)

The outer bottom edges on the tipping side are followed through the bump's two rotations
(eq. 14 and 20–21): rotation 0–1 about A–C by θ01, then rotation 1–2 about B–C by θ12, the
axis through B where it lands. The cargo's edge is its bottom at its outer side, on the deck
or, for a cargo of several items, each item's at the height of its underside (on a cradle,
say), so that the lowest outer edge of any item counts; the platform's is the underside of the deck slab (at pivot height, where the model's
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

from .bump import (DEFAULT_FORMULATION, _in_field_frame, _tilt, check_formulation, impact_state, tilt_in_field,
                   unit_arrays)
from .conditions import level_as_none
from .errors import InputError
from .geometry import ARRAY, SCALAR, delta_theta_components, rotate_components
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
    with the least clearance at rest; ``item`` the cargo item it belongs to (its index among
    the cargo's items; None for a one-box cargo or the platform). ``clearance_before_bump_m``
    is the lowest edge's height above the ground standing on level ground.
    """

    side: str
    touches: bool
    body: str
    touch_tilt_deg: float | None
    clearance_at_rest_m: float | None
    clearance_before_bump_m: float
    item: int | None = None


def _edge_points(trailer: TrailerType, cargo: Cargo, mirror: bool) -> list[tuple[str, int | None, tuple]]:
    """The two ends of each outer bottom edge on the tipping side, model frame [m], as
    (body, item, ends): the right side's, or with ``mirror`` the left side's as seen in the
    mirrored unit. The cargo's edges come first, one per item."""
    centre_x = trailer.pivot_track_m / 2.0
    deck_z = trailer.deck_height_m - trailer.pivot_height_m
    edges = []
    for box in cargo.footprints():
        offset = -box.lateral_centre_m if mirror else box.lateral_centre_m
        cargo_x = centre_x + offset + box.width_m / 2.0
        cargo_rear = box.centre_from_rear_m - box.length_m / 2.0 - trailer.pivot_from_rear_m
        base_z = deck_z + box.base_above_deck_m
        edges.append(("cargo", box.item, ((cargo_x, cargo_rear, base_z), (cargo_x, cargo_rear + box.length_m, base_z))))
    platform_x = centre_x + trailer.platform_width_m / 2.0
    platform_rear = -trailer.pivot_from_rear_m
    edges.append(("platform", None, ((platform_x, platform_rear, 0.0),
                                     (platform_x, platform_rear + trailer.platform_length_m, 0.0))))
    return edges


def _rotated(point, through, axis, angle):
    """``point`` turned by ``angle`` about the axis û through ``through`` (eq. 10) [m]."""
    arm = [p - t for p, t in zip(point, through)]
    turned = rotate_components(*arm, *axis, angle, SCALAR)
    return tuple(t + r for t, r in zip(through, turned))


def _first_touch(axis, through, points, ground_z, sense):
    """Smallest rotation, in the sense of ``sense``, about the axis through ``through`` that
    brings one of the points down to ``ground_z`` (eq. 11–12); inf where none reaches it [rad]."""
    first = math.inf
    for point in points:
        arm = [p - t for p, t in zip(point, through)]
        angle = delta_theta_components(*axis, *arm, ground_z - point[2], SCALAR)
        if math.isfinite(angle) and angle != 0.0 and (angle > 0.0) == (sense > 0.0):
            first = min(first, abs(angle))
    return first


def _unit_vector(vector):
    length = math.sqrt(sum(v * v for v in vector))
    return tuple(v / length for v in vector)


def ground_contact(unit: RigidUnit, trailer: TrailerType, cargo: Cargo, bump_height_m: float,
                   formulation: str = DEFAULT_FORMULATION, side: str = "right",
                   field: tuple[float, float, float] | None = None) -> GroundContact:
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
    field : (f_x, f_y, f_z), optional
        The effective field of the operating conditions in the frame of the unit as
        evaluated (the mirrored one for "left") [m/s²]; None for level, still ground. The
        rotation 1–2 then ends where the rise along ê = −f/|f| has used the energy, and the
        tilts are measured against ê; the ground and the drop stay geometric.
    """
    check_formulation(formulation)
    if side not in ("left", "right"):
        raise InputError("side", "must be 'left' or 'right'")
    d = float(bump_height_m)
    mirror = side == "left"
    if mirror:
        unit = unit.mirrored()
    edges = _edge_points(trailer, cargo, mirror)
    ground_z = -trailer.pivot_height_m - d
    r_B, r_C, r_G = unit.r_B_m, unit.r_C_m, unit.r_G_m
    m_G, m_A = unit.mass_G_kg, unit.mass_A_kg
    origin = (0.0, 0.0, 0.0)
    lowest_before = min(p[2] for _, _, points in edges for p in points) + trailer.pivot_height_m

    # Rotation 0–1 about A–C (eq. 14): B drops by d.
    axis_01 = _unit_vector(r_C)
    theta01 = delta_theta_components(*axis_01, *r_B, -d, SCALAR)
    if not math.isfinite(theta01):
        # No rotation about A–C brings B down by d: the unit tips over A–C instead.
        return GroundContact(side, False, "cargo", None, None, lowest_before)
    field = level_as_none(field)
    state = impact_state(**unit_arrays(unit), d=d, formulation=formulation, field=field)
    up = None
    if field is not None:
        strength = math.sqrt(sum(f * f for f in field))
        up = tuple(-f / strength for f in field)
    rolls_over = bool(state["excess"] >= 0.0)
    b1 = _rotated(r_B, origin, axis_01, theta01)
    g1 = _rotated(r_G, origin, axis_01, theta01)
    # Rotation 1–2 about B–C (eq. 20–21) of the mass-weighted vector of G and A about B.
    bc1 = tuple(c - b for c, b in zip(r_C, b1))
    axis_12 = _unit_vector(bc1)
    weighted = tuple(m_G * (g - b) - m_A * b for g, b in zip(g1, b1))
    # The turn that lifts G over B–C (a hair short of it, where arccos is still defined).
    tipping = delta_theta_components(*axis_12, *weighted, float(state["reserve"]) * (1.0 - 1e-12), SCALAR, along=up)
    theta12 = tipping if rolls_over else delta_theta_components(*axis_12, *weighted, float(state["lift"]), SCALAR,
                                                                along=up)
    inner_1 = tuple(-b for b in b1)

    def tilt_01(angle):
        b = _rotated(r_B, origin, axis_01, angle)
        g = _rotated(r_G, origin, axis_01, angle)
        cg = [(m_G * (gi - bi) - m_A * bi) / (m_G + m_A) for gi, bi in zip(g, b)]
        return math.degrees(tilt_in_field(tuple(c - bi for c, bi in zip(r_C, b)), cg, tuple(-bi for bi in b), field))

    def tilt_12(angle):
        turned = rotate_components(*weighted, *axis_12, angle, SCALAR)
        return math.degrees(tilt_in_field(bc1, tuple(t / (m_G + m_A) for t in turned), inner_1, field))

    found = []
    for body, item, points in edges:
        touch_01 = _first_touch(axis_01, origin, points, ground_z, theta01)
        points_1 = [_rotated(p, origin, axis_01, theta01) for p in points]
        touch_12 = _first_touch(axis_12, b1, points_1, ground_z, tipping)
        clearance = None
        if not rolls_over:
            clearance = min(_rotated(p, b1, axis_12, theta12)[2] for p in points_1) - ground_z
        if touch_01 <= abs(theta01):
            found.append((True, (0, touch_01), body, tilt_01(math.copysign(touch_01, theta01)), clearance, item))
            continue
        reached = touch_12 <= abs(tipping)
        touches = reached and touch_12 <= abs(theta12)
        found.append((touches, (1, touch_12), body, tilt_12(math.copysign(touch_12, tipping)) if reached else None,
                      clearance, item))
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
        item=decisive[5],
    )


def _rotated_arrays(point, through, axis, angle):
    arm = [p - t for p, t in zip(point, through)]
    turned = rotate_components(*arm, *axis, angle, ARRAY)
    return tuple(t + r for t, r in zip(through, turned))


def _tilt_arrays(r_axis, r_cg, r_inner, field):
    """:func:`rollover_core.bump.tilt_in_field` on arrays [rad]."""
    if field is not None:
        (r_axis, r_cg, r_inner), _, _ = _in_field_frame((r_axis, r_cg, r_inner), field, ARRAY)
    return _tilt(*r_axis, *r_cg, r_inner[0], r_inner[1], ARRAY)


def _first_touch_arrays(axis, through, points, ground_z, sense):
    """:func:`_first_touch` for a batch: the smallest rotation per scenario [rad]."""
    first = np.full(np.shape(sense), np.inf)
    for point in points:
        arm = [p - t for p, t in zip(point, through)]
        angle = delta_theta_components(*axis, *arm, ground_z - point[2], ARRAY)
        usable = np.isfinite(angle) & (angle != 0.0) & ((angle > 0.0) == (sense > 0.0))
        first = np.where(usable, np.minimum(first, np.abs(angle)), first)
    return first


def ground_contact_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, edges, ground_z, d,
                          formulation: str = DEFAULT_FORMULATION, field=None) -> dict:
    """:func:`ground_contact` for N units at once, each on the side it is given as (the
    mirrored unit for the bump under A): the same steps on arrays, no loop per unit.

    Parameters
    ----------
    r_B, r_C, r_G : tuple of 3 arrays (N,)
        As :func:`rollover_core.bump.bump_arrays`; with ``m_G``, ``m_A``, ``m_B`` (N,) and
        ``inertia_G`` (3 × 3 arrays).
    edges : sequence of (x, y_rear, y_front, z, usable)
        Each outer bottom edge on the tipping side in the unit's frame, arrays (N,) [m]:
        the cargo's (one per item) before the platform's, as :func:`_edge_points` orders
        them; ``usable`` False where a unit has fewer edges than the list.
    ground_z : array (N,)
        The dropped ground's height, −(pivot height + d) [m].
    d : array (N,) or float
        The drop [m].

    Returns
    -------
    dict of arrays (N,)
        ``touches`` [bool], ``edge`` (index into ``edges`` of the deciding edge),
        ``touch_tilt_deg`` (NaN: None), ``clearance_at_rest_m`` (NaN: None).
    """
    origin = (0.0, 0.0, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        length = np.sqrt(r_C[0] ** 2 + r_C[1] ** 2 + r_C[2] ** 2)
        axis_01 = tuple(c / length for c in r_C)
        theta01 = delta_theta_components(*axis_01, *r_B, -np.asarray(d, dtype=float), ARRAY)
        tips_in_01 = ~np.isfinite(theta01)
        theta01 = np.where(tips_in_01, 0.0, theta01)
        state = impact_state(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation=formulation, field=field)
        up = None
        if field is not None:
            strength = np.sqrt(field[0] ** 2 + field[1] ** 2 + field[2] ** 2)
            up = tuple(-f / strength for f in field)
        rolls_over = state["excess"] >= 0.0
        b1 = _rotated_arrays(r_B, origin, axis_01, theta01)
        g1 = _rotated_arrays(r_G, origin, axis_01, theta01)
        bc1 = tuple(c - b for c, b in zip(r_C, b1))
        bc_length = np.sqrt(bc1[0] ** 2 + bc1[1] ** 2 + bc1[2] ** 2)
        axis_12 = tuple(v / bc_length for v in bc1)
        weighted = tuple(m_G * (g - b) - m_A * b for g, b in zip(g1, b1))
        tipping = delta_theta_components(*axis_12, *weighted, state["reserve"] * (1.0 - 1e-12), ARRAY, along=up)
        theta12 = np.where(rolls_over, tipping,
                           delta_theta_components(*axis_12, *weighted, state["lift"], ARRAY, along=up))
        inner_1 = tuple(-b for b in b1)
        total = m_G + m_A

        def tilt_01(angle):
            b = _rotated_arrays(r_B, origin, axis_01, angle)
            g = _rotated_arrays(r_G, origin, axis_01, angle)
            cg = tuple((m_G * (gi - bi) - m_A * bi) / total for gi, bi in zip(g, b))
            return np.degrees(_tilt_arrays(tuple(c - bi for c, bi in zip(r_C, b)), cg, tuple(-bi for bi in b), field))

        def tilt_12(angle):
            turned = rotate_components(*weighted, *axis_12, angle, ARRAY)
            return np.degrees(_tilt_arrays(bc1, tuple(t / total for t in turned), inner_1, field))

        touching, keys, tilts, clearances = [], [], [], []
        for x, rear, front, z, usable in edges:
            points = ((x, rear, z), (x, front, z))
            touch_01 = _first_touch_arrays(axis_01, origin, points, ground_z, theta01)
            points_1 = [_rotated_arrays(p, origin, axis_01, theta01) for p in points]
            touch_12 = _first_touch_arrays(axis_12, b1, points_1, ground_z, tipping)
            clearance = np.minimum(*(_rotated_arrays(p, b1, axis_12, theta12)[2] for p in points_1)) - ground_z
            in_01 = touch_01 <= np.abs(theta01)
            reached = touch_12 <= np.abs(tipping)
            touches = np.where(in_01, True, reached & (touch_12 <= np.abs(theta12)))
            # Stage 0 before stage 1, then the smaller angle (angles are below 2π).
            key = np.where(in_01, touch_01, 10.0 + touch_12)
            tilt = np.where(in_01, tilt_01(np.copysign(touch_01, theta01)),
                            np.where(reached, tilt_12(np.copysign(touch_12, tipping)), np.nan))
            usable = np.asarray(usable, dtype=bool)
            touching.append(touches & usable)
            keys.append(np.where(usable, key, np.inf))
            tilts.append(tilt)
            clearances.append(np.where(usable, clearance, np.inf))
    touching, keys, tilts, clearances = (np.array(v) for v in (touching, keys, tilts, clearances))
    any_touch = touching.any(axis=0)
    by_key_touching = np.argmin(np.where(touching, keys, np.inf), axis=0)
    by_key = np.argmin(keys, axis=0)
    by_clearance = np.argmin(clearances, axis=0)
    edge = np.where(any_touch, by_key_touching, np.where(rolls_over, by_key, by_clearance))
    edge = np.where(tips_in_01, 0, edge)
    columns = np.arange(edge.shape[0])
    return {
        "touches": np.where(tips_in_01, False, touching[edge, columns]),
        "edge": edge,
        "touch_tilt_deg": np.where(tips_in_01, np.nan, tilts[edge, columns]),
        "clearance_at_rest_m": np.where(tips_in_01 | rolls_over, np.nan, clearances.min(axis=0)),
    }
