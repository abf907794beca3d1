"""The data of an assessment's pictures: the tilt curve, the simulated curve, the envelope's
scans and the rear and plan views' geometry, computed when the verdict is made.

Nothing here decides anything; the curves are drawn for what decided (the worst case
within the CG tolerances when it did).
"""

from __future__ import annotations

import math

import numpy as np

from ..bump import bump_arrays, check_bump_height, check_bump_heights, check_formulation, unit_arrays
from ..conditions import LEVEL, MAX_ANGLE_RAD as MAX_HEEL_RAD, MAX_LATERAL_ACCEL_M_PER_S2, Conditions, \
    ResolvedConditions, effective_field_arrays, resolved_for
from ..critical import MAX_BUMP_HEIGHT_M
from ..errors import InputError
from ..rigid_unit import RigidUnit
from ..unit import Cargo, TrailerType, assemble_unit
from .types import (
    AssessedConditions,
    Box,
    Criteria,
    EnvelopeScan,
    Formulation,
    Geometry,
    Pictures,
    Side,
    SimulatedCurve,
    TiltCurve,
    Uncertainty,
    WorseSide,
    WorstCase,
)

KMH_PER_M_PER_S = 3.6
CURVE_SAMPLES = 121
"""Drop heights of the analytic tilt curve."""
SIMULATION_SAMPLES = 16
"""Drop heights of the simulated curve: each is a multibody run of a few milliseconds."""
HEEL_SCAN_DEG = tuple(0.25 * i for i in range(41))
"""The envelope picture's heel axis, 0–10° as the envelope searches it [°]."""
SPEED_SCAN_KMH = tuple(0.5 * i for i in range(61))
"""The envelope picture's towing speed axis on the turn, 0–30 km/h [km/h]."""


def drop_heights(design_bump_height_m: float, critical_bump_height_m: float | None,
                 samples: int = CURVE_SAMPLES) -> tuple[float, ...]:
    """Drop heights from 0 to past the critical height (or well past the design drop) [m]."""
    design = design_bump_height_m
    if critical_bump_height_m is not None:
        upper = max(1.3 * critical_bump_height_m, 1.5 * design)
    else:
        upper = max(4.0 * design, 0.2)
    upper = min(upper, 1.0)
    return tuple(upper * i / (samples - 1) for i in range(samples))


def _stacked(unit: RigidUnit) -> dict:
    """Both sides as one batch of two: index 0 the mirrored unit (left), 1 the unit (right)."""
    units = (unit.mirrored(), unit)
    return {
        "r_B": np.array([u.r_B_m for u in units]).T,
        "r_C": np.array([u.r_C_m for u in units]).T,
        "r_G": np.array([u.r_G_m for u in units]).T,
        "m_G": np.array([u.mass_G_kg for u in units]),
        "m_A": np.array([u.mass_A_kg for u in units]),
        "m_B": np.array([u.mass_B_kg for u in units]),
        "inertia_G": np.moveaxis(np.array([u.inertia_G_kgm2 for u in units]), 0, -1),
    }


def tilt_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, formulation: str = Formulation.IMPULSE,
               conditions: Conditions = LEVEL, *, unit: RigidUnit | None = None) -> TiltCurve:
    """ϕ2 against bump height on both sides (90 where the unit rolls over) [m, °].

    ``conditions``: heel, slope, turn and wind, pushing toward each side as it is assessed.
    ``unit``: the trailer with the cargo as :func:`rollover_core.unit.assemble_unit` makes
    it, when the caller has it already.
    """
    check_formulation(formulation)
    heights = check_bump_heights(bump_heights_m)
    unit = assemble_unit(trailer, cargo) if unit is None else unit
    field = resolved_for(conditions, trailer, cargo, unit).field_toward_b
    both = {name: value[..., None] for name, value in _stacked(unit).items()}
    phi2 = np.degrees(bump_arrays(**both, d=heights[None, :], formulation=formulation, field=field)["phi2"])
    return TiltCurve(bump_height_m=tuple(heights.tolist()), phi2_left_deg=tuple(phi2[0].tolist()),
                     phi2_right_deg=tuple(phi2[1].tolist()))


def simulated_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, side: Side,
                    conditions: Conditions = LEVEL) -> SimulatedCurve:
    """The multibody simulation's largest tilt against the drop height on one side
    (:func:`rollover_core.simulation.tilt_curve`); imported lazily (numba compiles)."""
    from ..simulation import tilt_curve as simulated

    curve = simulated(trailer, cargo, bump_heights_m, side=side.value, conditions=conditions)
    return SimulatedCurve(side=side, bump_height_m=tuple(curve["bump_height_m"]),
                          phi2_deg=tuple(curve["phi2_deg"]), rollover=tuple(curve["rollover"]))


def phi2_against(trailer: TrailerType, cargo: Cargo, conditions: Conditions, design_bump_height_m: float,
                 formulation: str = Formulation.IMPULSE, *, heel_deg=None, speed_kmh=None) -> np.ndarray:
    """ϕ2 at the design bump on the worse side against heel or against towing speed on the
    conditions' turn, the other conditions held at their values [°].

    Give exactly one of ``heel_deg`` (heel toward the side assessed [°], 0–30) and
    ``speed_kmh`` (towing speed [km/h], at least 0; on a straight course the speed adds no
    lateral acceleration). Returns one ϕ2 per value, 90 where either side rolls over.
    """
    check_formulation(formulation)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
    unit = assemble_unit(trailer, cargo)
    fields = _scan_fields(conditions, resolved_for(conditions, trailer, cargo, unit), heel_deg=heel_deg,
                          speed_kmh=speed_kmh)
    worst = np.full(fields.shape[1:], -np.inf)
    for oriented in (unit, unit.mirrored()):
        worst = np.maximum(worst, bump_arrays(**unit_arrays(oriented), d=d, formulation=formulation,
                                              field=fields)["phi2"])
    return np.degrees(worst)


def _scan_fields(conditions: Conditions, resolved: ResolvedConditions, *, heel_deg=None,
                 speed_kmh=None) -> np.ndarray:
    """The effective fields of :func:`phi2_against`'s heels or speeds, (3, values) [m/s²]."""
    if (heel_deg is None) == (speed_kmh is None):
        raise InputError("heel_deg", "give exactly one of heel_deg and speed_kmh")
    wind = resolved.wind_accel_m_per_s2
    if heel_deg is not None:
        name, values = "heel_deg", np.asarray(heel_deg, dtype=float)
        heel = np.radians(values)
        lateral = np.full(values.shape, resolved.lateral_accel_m_per_s2 + wind)
    else:
        name, values = "speed_kmh", np.asarray(speed_kmh, dtype=float)
        if not np.all(values >= 0.0):
            raise InputError(name, "must be at least 0")
        heel = np.full(values.shape, conditions.heel_rad)
        per_speed_sq = 0.0 if conditions.turn_radius_m is None else 1.0 / conditions.turn_radius_m
        lateral = (values / KMH_PER_M_PER_S) ** 2 * per_speed_sq + wind
    if values.ndim != 1 or not np.all(np.isfinite(values)):
        raise InputError(name, "must be a list of finite numbers")
    if not np.all(np.abs(heel) <= MAX_HEEL_RAD):
        raise InputError(name, "must be within 0–30°")
    return effective_field_arrays(heel, np.full(values.shape, conditions.slope_rad),
                                  np.minimum(lateral, MAX_LATERAL_ACCEL_M_PER_S2))


def _curves_under_conditions(unit: RigidUnit, conditions: Conditions, resolved: ResolvedConditions,
                             heights: np.ndarray, d: float, formulation: str):
    """The tilt curve under the conditions, and the heel and speed scans, from one batch
    of the bump's array path: every point of them is computed as :func:`tilt_curve` and
    :func:`phi2_against` compute it, element by element, so the figures are theirs; one
    batch pays the kernel's fixed cost once instead of five times. Returns the curve's ϕ2
    (2, heights) [rad] and the scans' ϕ2 on the worse side [°] (the speed scan's None
    without a turn)."""
    scans = [_scan_fields(conditions, resolved, heel_deg=HEEL_SCAN_DEG)]
    if conditions.turn_radius_m is not None:
        scans.append(_scan_fields(conditions, resolved, speed_kmh=SPEED_SCAN_KMH))
    curve_field = np.broadcast_to(np.array(resolved.field_toward_b, dtype=float)[:, None], (3, heights.size))
    field = np.concatenate([curve_field, *scans], axis=1)
    drops = np.concatenate([heights, np.full(field.shape[1] - heights.size, float(d))])
    both = {name: value[..., None] for name, value in _stacked(unit).items()}
    phi2 = bump_arrays(**both, d=drops[None, :], formulation=formulation, field=field)["phi2"]
    found, start = [], heights.size
    for scan in scans:
        part = slice(start, start + scan.shape[1])
        start = part.stop
        # As phi2_against takes the worse side: the unit (index 1), then its mirror (index 0).
        worst = np.maximum(np.maximum(np.full(scan.shape[1], -np.inf), phi2[1, part]), phi2[0, part])
        found.append(np.degrees(worst))
    return phi2[:, :heights.size], found[0], found[1] if len(found) > 1 else None


def assessed_conditions(conditions: Conditions, resolved: ResolvedConditions) -> AssessedConditions:
    """The conditions as the verdict keeps them."""
    return AssessedConditions(
        heel_deg=math.degrees(conditions.heel_rad),
        slope_deg=math.degrees(conditions.slope_rad),
        turn_radius_m=conditions.turn_radius_m,
        towing_speed_kmh=conditions.towing_speed_m_per_s * KMH_PER_M_PER_S,
        wind_speed_ms=conditions.wind_speed_m_per_s,
        wind_drag_coefficient=conditions.wind_drag_coefficient,
        wind_area_m2=resolved.wind_area_m2,
        wind_centre_height_above_deck_m=resolved.wind_centre_height_above_deck_m,
        lateral_accel_g=resolved.lateral_accel_g,
        wind_accel_g=resolved.wind_accel_g,
    )


def conditions_of(assessed: AssessedConditions) -> Conditions:
    """The conditions a verdict was made under, with its wind area and centre of pressure
    as resolved then."""
    return Conditions(
        heel_rad=math.radians(assessed.heel_deg),
        slope_rad=math.radians(assessed.slope_deg),
        turn_radius_m=assessed.turn_radius_m,
        towing_speed_m_per_s=assessed.towing_speed_kmh / KMH_PER_M_PER_S,
        wind_speed_m_per_s=assessed.wind_speed_ms,
        wind_drag_coefficient=assessed.wind_drag_coefficient,
        wind_area_m2=assessed.wind_area_m2,
        wind_centre_height_above_deck_m=assessed.wind_centre_height_above_deck_m,
    )


def cargo_boxes(trailer: TrailerType, cargo: Cargo) -> tuple[Box, ...]:
    """The cargo as boxes in the model frame [m]: one box centred horizontally on its CG and
    standing on the deck, as the core assumes for a box, or each item's at its place."""
    centre = trailer.pivot_track_m / 2.0
    deck = trailer.deck_height_m - trailer.pivot_height_m
    boxes = []
    for box in cargo.footprints():
        x = centre + box.lateral_centre_m
        y = box.centre_from_rear_m - trailer.pivot_from_rear_m
        bottom = deck + box.base_above_deck_m
        boxes.append(Box(x - box.width_m / 2.0, x + box.width_m / 2.0, y - box.length_m / 2.0,
                         y + box.length_m / 2.0, bottom, bottom + box.height_m))
    return tuple(boxes)


def geometry(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, resolved: ResolvedConditions) -> Geometry:
    """What the rear and plan views draw (:class:`Geometry`)."""
    centre = trailer.pivot_track_m / 2.0
    half = trailer.platform_width_m / 2.0
    deck = trailer.deck_height_m - trailer.pivot_height_m
    return Geometry(
        pivot_track_m=unit.pivot_track_m,
        pivot_height_m=trailer.pivot_height_m,
        deck_height_above_pivots_m=deck,
        platform=Box(centre - half, centre + half, -trailer.pivot_from_rear_m,
                     trailer.platform_length_m - trailer.pivot_from_rear_m, 0.0, deck),
        coupling_m=tuple(float(c) for c in unit.r_C_m),
        cg_m=tuple(float(c) for c in unit.r_G_m),
        cargo=cargo_boxes(trailer, cargo),
        effective_vertical=(0.0, 0.0, 1.0) if resolved.is_level else resolved.effective_vertical,
        heel_deg=math.degrees(resolved.heel_rad),
    )


def drawn_side(worse_side: WorseSide) -> Side:
    """The side whose bump a picture shows: the worse one, the right (the thesis' case) when
    both sides are alike."""
    return Side.RIGHT if worse_side == WorseSide.EITHER else Side(worse_side)


def pictures(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, conditions: Conditions,
             resolved: ResolvedConditions, criteria: Criteria, *, drawn_trailer: TrailerType, drawn_cargo: Cargo,
             uncertainty: Uncertainty | None, worse_side: WorseSide, critical_bump_height_m: float | None,
             simulate: bool) -> Pictures:
    """The data of every picture of one verdict; ``drawn_trailer`` and ``drawn_cargo`` are
    what decided (the worst case within the CG tolerances when it did)."""
    d, formulation = criteria.design_bump_height_m, criteria.formulation
    heights = drop_heights(d, critical_bump_height_m)
    level = resolved.is_level
    if drawn_trailer is trailer and drawn_cargo is cargo:
        drawn_unit, drawn_resolved = unit, resolved
    else:
        drawn_unit = assemble_unit(drawn_trailer, drawn_cargo)
        drawn_resolved = resolved_for(conditions, drawn_trailer, drawn_cargo, drawn_unit)
    heel_scan = speed_scan = level_curve = None
    if level:
        curve = tilt_curve(drawn_trailer, drawn_cargo, heights, formulation, conditions, unit=drawn_unit)
    else:
        drops = check_bump_heights(heights)
        phi2, heel_phi2, speed_phi2 = _curves_under_conditions(drawn_unit, conditions, drawn_resolved, drops, d,
                                                               formulation)
        phi2 = np.degrees(phi2)
        curve = TiltCurve(bump_height_m=tuple(drops.tolist()), phi2_left_deg=tuple(phi2[0].tolist()),
                          phi2_right_deg=tuple(phi2[1].tolist()))
        level_curve = tilt_curve(drawn_trailer, drawn_cargo, heights, formulation, unit=drawn_unit)
        heel_scan = EnvelopeScan(HEEL_SCAN_DEG, tuple(float(v) for v in heel_phi2))
        if speed_phi2 is not None:
            speed_scan = EnvelopeScan(SPEED_SCAN_KMH, tuple(float(v) for v in speed_phi2))
    simulated = None
    if simulate:
        simulated = simulated_curve(drawn_trailer, drawn_cargo, drop_heights(d, critical_bump_height_m,
                                                                             SIMULATION_SAMPLES),
                                    drawn_side(worse_side), conditions)
    worst = None
    if drawn_cargo is not cargo and uncertainty is not None:
        worst = WorstCase(offsets=uncertainty.worst_offsets, cg_lateral_offset_m=drawn_cargo.cg_lateral_offset_m,
                          cg_from_rear_m=drawn_cargo.cg_from_rear_m,
                          cg_height_above_deck_m=drawn_cargo.cg_height_above_deck_m, mass_kg=drawn_cargo.mass_kg)
    return Pictures(geometry=geometry(trailer, cargo, unit, resolved), tilt_curve=curve, level_tilt_curve=level_curve,
                    simulated_curve=simulated, heel_scan=heel_scan, speed_scan=speed_scan, worst_case=worst)


def resolved_conditions(trailer: TrailerType, cargo: Cargo, conditions: Conditions) -> ResolvedConditions:
    """The conditions as accelerations for this trailer with this cargo."""
    return resolved_for(conditions, trailer, cargo, assemble_unit(trailer, cargo))
