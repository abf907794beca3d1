"""One cargo's deterministic evaluation: the bump on both sides, the statics, the load checks
and the ground contact under one effective field, and the category they decide.

The ground may drop under either running-gear set, so both are evaluated: "right" drops
the ground under B (the thesis' case), "left" under A (the unit mirrored). The worse side
is the one with the larger ϕ2, or the one that rolls over; when both give the same result
(a symmetric unit) it is "either".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..bump import bump_and_excess, check_bump_height, check_formulation, unit_arrays
from ..conditions import Field
from ..critical import critical_height_of_excess
from ..ground_contact import ground_contact
from ..rigid_unit import GRAVITY, RigidUnit
from ..statics import (
    compliant_state,
    compliant_static_rollover_threshold_g,
    compliant_static_tilt_angles,
    effective_damping_ratio,
    normal_forces,
    remaining_lateral_thresholds_g,
    stable_at_rest,
    static_rollover_threshold_g,
    static_tilt_angles,
    tyre_compression,
)
from ..unit import Cargo, TrailerType
from .rules import categorise
from .types import (
    Category,
    Contact,
    ContactBody,
    Formulation,
    GroundContacts,
    LoadCheck,
    LoadChecks,
    Rule,
    Side,
    SideResult,
    Sides,
    Statics,
    Support,
    WorseSide,
)

# ϕ2 of the two sides closer than this is one result, not a worse side [°].
SIDE_TIE_DEG = 1e-9


def side_results(unit: RigidUnit, bump_height_m: float, formulation: Formulation, field: Field) -> Sides:
    """The bump under each running-gear set, with its critical bump height.

    ``field``: the effective field of the operating conditions pushing toward the side
    assessed, in the frame of the unit as evaluated (heel, turn and wind are magnitudes,
    so the unit and its mirror see the same field) [m/s²]. ``left`` drops the ground under
    A (the mirrored unit's B), ``right`` under B.
    """
    check_formulation(formulation)
    d = check_bump_height(bump_height_m, "design_bump_height_m")
    results = []
    for side, oriented in zip(Side, (unit.mirrored(), unit)):
        out, excess = bump_and_excess(**unit_arrays(oriented), d=d, formulation=formulation, field=field)
        critical = critical_height_of_excess(excess)
        results.append(SideResult(
            side=side,
            phi0_deg=math.degrees(out["phi0"]),
            phi1_deg=math.degrees(out["phi1"]),
            phi2_deg=math.degrees(out["phi2"]),
            rollover=bool(out["rollover"]),
            critical_bump_height_m=critical if math.isfinite(critical) else None,
            energy_released_j=out["energy_released_j"],
            energy_after_impact_j=out["energy_after_impact_j"],
            energy_absorbed_j=out["energy_absorbed_j"],
            energy_to_tip_j=out["energy_to_tip_j"],
        ))
    return Sides(*results)


def unit_statics(unit: RigidUnit, stiffness_n_per_m: float, damping_ns_per_m: float, field: Field) -> Statics:
    """Statics of the unit with its tyres (eq. 36–42).

    Under the operating conditions (``field`` pushing toward B, as :func:`side_results`
    takes it) the normal forces are those with the conditions pushing toward B; the unit
    must stand with them pushing either way, and the remaining threshold is the further
    lateral acceleration it takes toward the weaker side. The static tilt angles and the
    compliant threshold are the trailer's own, on level ground.
    """
    n_a, n_b, n_c = normal_forces(unit, field)
    stable = stable_at_rest(unit, field) and stable_at_rest(unit.mirrored(), field)
    remaining = min(remaining_lateral_thresholds_g(oriented, field)[1] for oriented in (unit, unit.mirrored()))
    left, right = static_tilt_angles(unit)
    compliant_left, compliant_right = compliant_static_tilt_angles(unit, stiffness_n_per_m)
    at_rest = compliant_state(unit, stiffness_n_per_m)
    return Statics(
        normal_force_a_n=n_a,
        normal_force_b_n=n_b,
        normal_force_c_n=n_c,
        tyre_compression_a_m=tyre_compression(n_a, stiffness_n_per_m),
        tyre_compression_b_m=tyre_compression(n_b, stiffness_n_per_m),
        zeta_eff=effective_damping_ratio(damping_ns_per_m, stiffness_n_per_m, n_b) if n_b > 0.0 else 0.0,
        stable_at_rest=stable,
        static_tilt_angle_left_deg=math.degrees(compliant_left),
        static_tilt_angle_right_deg=math.degrees(compliant_right),
        static_rollover_threshold_g=compliant_static_rollover_threshold_g(unit, stiffness_n_per_m),
        static_tilt_angle_left_rigid_deg=math.degrees(left),
        static_tilt_angle_right_rigid_deg=math.degrees(right),
        static_rollover_threshold_rigid_g=static_rollover_threshold_g(unit),
        lean_at_rest_deg=math.degrees(at_rest.lean_rad),
        remaining_rollover_threshold_g=remaining,
    )


def load_checks(trailer: TrailerType, unit: RigidUnit, field: Field) -> LoadChecks:
    """The static loads N_A/g, N_B/g on the running-gear sets and N_C/g on the coupling
    against the trailer's capacities [kg].

    Under the operating conditions each set is checked with them pushing toward it (the
    mirrored unit's B is this unit's A), and the coupling with the larger of the two."""
    n_a, n_b, n_c = normal_forces(unit, field)
    if not field.is_level:
        mirrored_a, mirrored_b, mirrored_c = normal_forces(unit.mirrored(), field)
        n_a, n_b, n_c = max(n_a, mirrored_b), max(n_b, mirrored_a), max(n_c, mirrored_c)
    return LoadChecks(
        LoadCheck.of(Support.RUNNING_GEAR_A, n_a / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of(Support.RUNNING_GEAR_B, n_b / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of(Support.COUPLING, n_c / GRAVITY, trailer.coupling_capacity_kg),
    )


def ground_contacts(unit: RigidUnit, trailer: TrailerType, cargo: Cargo, d: float, formulation: Formulation,
                    field: Field) -> GroundContacts:
    """Ground contact on the tipping side for the drop under each side
    (:func:`rollover_core.ground_contact.ground_contact`)."""
    found = []
    for side in Side:
        contact = ground_contact(unit, trailer, cargo, d, formulation, side.value, field)
        found.append(Contact(side=side, touches=bool(contact.touches), body=ContactBody(contact.body),
                             touch_tilt_deg=contact.touch_tilt_deg, clearance_at_rest_m=contact.clearance_at_rest_m,
                             clearance_before_bump_m=contact.clearance_before_bump_m, item=contact.item))
    return GroundContacts(*found)


def item_names(cargo: Cargo) -> tuple[str, ...]:
    """The descriptions of a cargo's items, in order, for its words; none for one box."""
    return () if cargo.items is None else tuple(item.description for item in cargo.items)


@dataclass(frozen=True)
class Evaluation:
    """The deterministic part of an assessment for one cargo (declared or worst case)."""

    sides: Sides
    worse: SideResult
    worse_side: WorseSide
    critical_height: float | None
    statics: Statics
    contacts: GroundContacts
    checks: LoadChecks
    category: Category
    rule: Rule
    reason: str

    @property
    def tilt_margin_deg(self) -> float | None:
        return None if self.worse.rollover else 90.0 - self.worse.phi2_deg


def worse_of(sides: Sides) -> tuple[SideResult, WorseSide]:
    """The worse side's result, and which it is ("either" when both are alike)."""
    worse = max((sides.right, sides.left), key=lambda s: (s.rollover, s.phi2_deg))
    tie = (sides.right.rollover == sides.left.rollover
           and abs(sides.right.phi2_deg - sides.left.phi2_deg) <= SIDE_TIE_DEG)
    return worse, WorseSide.EITHER if tie else WorseSide(worse.side)


def evaluate(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, d: float, safety_margin_deg: float,
             formulation: Formulation, field: Field) -> Evaluation:
    """Both sides, the statics, the contacts and the load checks, and their category."""
    sides = side_results(unit, d, formulation, field)
    worse, worse_side = worse_of(sides)
    heights = [s.critical_bump_height_m for s in sides if s.critical_bump_height_m is not None]
    critical_height = min(heights) if heights else None
    statics = unit_statics(unit, trailer.tyre_stiffness_n_per_m, trailer.tyre_damping_ns_per_m, field)
    contacts = ground_contacts(unit, trailer, cargo, d, formulation, field)
    checks = load_checks(trailer, unit, field)
    category, rule, reason = categorise(
        cargo_mass_kg=cargo.mass_kg, swl_kg=trailer.swl_kg, stable=statics.stable_at_rest, worse=worse,
        worse_side=worse_side, critical_height_m=critical_height, design_bump_height_m=d,
        safety_margin_deg=safety_margin_deg, checks=tuple(checks), contacts=tuple(contacts),
        item_names=item_names(cargo),
    )
    return Evaluation(sides, worse, worse_side, critical_height, statics, contacts, checks, category, rule, reason)
