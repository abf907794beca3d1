"""Margins and the safe / critical / unsafe category of a trailer with its cargo.

The ground may drop under either running-gear set, so both are evaluated: "right" drops
the ground under B (the thesis' case), "left" under A (the unit mirrored). The worse side
is the one with the larger ϕ2, or the one that rolls over.

Category (docs/design.md):
- unsafe: the cargo exceeds the SWL, the unit is unstable at rest, a running-gear set or
  the coupling carries more than its capacity, or it rolls over at the design bump;
- critical: the cargo or the platform touches the ground on the tipping side before the
  unit comes to rest, or the tilt margin 90° − ϕ2 at the design bump is below the safety
  margin;
- safe otherwise.

When both sides give the same result (a symmetric unit), the worse side is "either".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .conditions import (
    LEVEL,
    LEVEL_FIELD,
    MAX_ANGLE_RAD as MAX_HEEL_RAD,
    MAX_LATERAL_ACCEL_M_PER_S2,
    Conditions,
    ResolvedConditions,
    effective_field_arrays,
    resolve,
)
from .uncertainty import DEFAULT_SAMPLES, DEFAULT_SEED, Evaluation, assess_uncertainty
from .uncertainty import NONE as NO_TOLERANCES
from .uncertainty import Tolerances
from .bump import (DEFAULT_FORMULATION, bump_and_excess, bump_arrays, bump_of_side, bump_of_sides, check_bump_height,
                   check_bump_heights, check_formulation, impact_state, prepare_sides, side_parts,
                   unit_arrays)
from .critical import MAX_BUMP_HEIGHT_M, critical_bump_height_arrays, critical_height_of_excess, first_crossing_scalar
from .errors import InputError, checked_number
from .geometry import ARRAY, SCALAR
from .ground_contact import GroundContact, ground_contact
from .rigid_unit import GRAVITY, RigidUnit
from .statics import (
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
from .unit import Cargo, Overhang, TrailerType, assemble_unit, check_cargo_fits, varied_unit_arrays

MODEL = "3d-analytic"
SIDES = ("left", "right")
SIDE_WORDS = {"left": "left (pivot A)", "right": "right (pivot B)"}
SUPPORT_WORDS = {
    "running_gear_a": "left (A) running-gear set",
    "running_gear_b": "right (B) running-gear set",
    "coupling": "gooseneck coupling",
}
# ϕ2 of the two sides closer than this is one result, not a worse side [°].
SIDE_TIE_DEG = 1e-9


@dataclass(frozen=True)
class SideResult:
    """The bump on one side. Angles [°], heights [m], energies [J].

    ``critical_bump_height_m`` is None where no drop up to 1 m rolls the unit over.
    """

    side: str
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool
    critical_bump_height_m: float | None
    energy_released_j: float
    energy_after_impact_j: float
    energy_absorbed_j: float
    energy_to_tip_j: float


@dataclass(frozen=True)
class Statics:
    """Level-ground statics (eq. 36–42) and static stability.

    Forces [N], compressions [m], angles [°], threshold [g]. The static tilt angles and the
    rollover threshold without a suffix are on the trailer's compliant tyres (eq. 42, the
    figures to use); ``_rigid`` ones are those of the rigid unit. ``lean_at_rest_deg`` is
    the platform's roll towards B standing on level ground on its tyres.
    ``remaining_rollover_threshold_g`` is the further lateral acceleration the rigid unit
    takes under the operating conditions before it tips (the rigid threshold when level).
    """

    normal_force_a_n: float
    normal_force_b_n: float
    normal_force_c_n: float
    tyre_compression_a_m: float
    tyre_compression_b_m: float
    zeta_eff: float
    stable_at_rest: bool
    static_tilt_angle_left_deg: float
    static_tilt_angle_right_deg: float
    static_rollover_threshold_g: float
    static_tilt_angle_left_rigid_deg: float
    static_tilt_angle_right_rigid_deg: float
    static_rollover_threshold_rigid_g: float
    lean_at_rest_deg: float
    remaining_rollover_threshold_g: float


@dataclass(frozen=True)
class LoadCheck:
    """One support's static load against its capacity [kg]: ``excess_kg`` above it (0 within),
    ``utilisation`` load over capacity [-]; both unchecked (0, None) when no capacity is stated."""

    support: str
    load_kg: float
    capacity_kg: float | None
    excess_kg: float
    utilisation: float | None

    @classmethod
    def of(cls, support: str, load_kg: float, capacity_kg: float | None) -> "LoadCheck":
        if capacity_kg is None:
            return cls(support, load_kg, None, 0.0, None)
        return cls(support, load_kg, capacity_kg, max(0.0, load_kg - capacity_kg), load_kg / capacity_kg)


@dataclass(frozen=True)
class Assessment:
    """The answer for one trailer with one cargo; see the module docstring for the rule."""

    category: str
    rule: str
    reason: str
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool
    tilt_margin_deg: float | None
    critical_bump_height_m: float | None
    bump_margin_m: float | None
    worse_side: str
    sides: dict
    statics: Statics
    model: str
    formulation: str
    design_bump_height_m: float
    safety_margin_deg: float
    swl_kg: float
    total_mass_kg: float
    overhang: Overhang
    ground_contact: dict
    load_checks: dict
    findings: tuple
    conditions: dict
    envelope: dict
    uncertainty: dict | None = None
    nominal: dict | None = None
    towing: dict | None = None

    def to_dict(self) -> dict:
        """Plain JSON-able values (no NaN or infinity), as ``dataclasses.asdict`` gives them.

        Every value is a number, string, bool or None, so shallow copies suffice; asdict's
        deep copy costs a seventh of a whole assessment.
        """
        values = dict(vars(self))
        values["sides"] = {side: dict(vars(result)) for side, result in self.sides.items()}
        values["statics"] = dict(vars(self.statics))
        values["overhang"] = dict(vars(self.overhang))
        values["ground_contact"] = {side: dict(vars(result)) for side, result in self.ground_contact.items()}
        values["load_checks"] = {support: dict(vars(check)) for support, check in self.load_checks.items()}
        values["findings"] = list(self.findings)
        values["conditions"] = dict(self.conditions)
        values["envelope"] = {name: dict(entry) for name, entry in self.envelope.items()}
        return values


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


def side_results(unit: RigidUnit, bump_height_m: float, formulation: str = DEFAULT_FORMULATION,
                 field: tuple[float, float, float] | None = None) -> dict:
    """The bump under each running-gear set, with its critical bump height.

    ``field``: the effective field of the operating conditions pushing toward the side
    assessed, in the frame of the unit as evaluated (heel, turn and wind are magnitudes,
    so the unit and its mirror see the same field) [m/s²]; None for level, still ground.

    Returns
    -------
    dict
        ``{"left": SideResult, "right": SideResult}``: left drops the ground under A (the
        mirrored unit's B), right under B.
    """
    check_formulation(formulation)
    d = check_bump_height(bump_height_m, "design_bump_height_m")
    results = {}
    for side, oriented in zip(SIDES, (unit.mirrored(), unit)):
        out, excess = bump_and_excess(**unit_arrays(oriented), d=d, formulation=formulation, field=field)
        critical = critical_height_of_excess(excess)
        results[side] = SideResult(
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
        )
    return results


def unit_statics(unit: RigidUnit, stiffness_n_per_m: float, damping_ns_per_m: float,
                 field: tuple[float, float, float] | None = None) -> Statics:
    """Statics of the unit with its tyres (eq. 36–42).

    Under the operating conditions (``field`` pushing toward B, as :func:`side_results`
    takes it) the normal forces are those with the conditions pushing toward B; the unit
    must stand with them pushing either way, and the remaining threshold is the further
    lateral acceleration it takes toward the weaker side. The static tilt angles and the
    compliant threshold are the trailer's own, on level ground.
    """
    n_a, n_b, n_c = normal_forces(unit, field)
    stable = stable_at_rest(unit, field) and stable_at_rest(unit.mirrored(), field)
    remaining = min(remaining_lateral_thresholds_g(oriented, LEVEL_FIELD if field is None else field)[1]
                    for oriented in (unit, unit.mirrored()))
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


def load_checks(trailer: TrailerType, unit: RigidUnit,
                field: tuple[float, float, float] | None = None) -> dict[str, LoadCheck]:
    """The static loads N_A/g, N_B/g on the running-gear sets and N_C/g on the coupling
    against the trailer's capacities [kg].

    Under the operating conditions each set is checked with them pushing toward it (the
    mirrored unit's B is this unit's A), and the coupling with the larger of the two."""
    n_a, n_b, n_c = normal_forces(unit, field)
    if field is not None:
        mirrored_a, mirrored_b, mirrored_c = normal_forces(unit.mirrored(), field)
        n_a, n_b, n_c = max(n_a, mirrored_b), max(n_b, mirrored_a), max(n_c, mirrored_c)
    checks = (
        LoadCheck.of("running_gear_a", n_a / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of("running_gear_b", n_b / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of("coupling", n_c / GRAVITY, trailer.coupling_capacity_kg),
    )
    return {check.support: check for check in checks}


def _metres(value: float) -> str:
    return f"{value:.2f} m"


def findings_for(cargo: Cargo, overhang: Overhang, contacts: dict, checks: dict) -> tuple[str, ...]:
    """What the approver should see about this cargo beyond the category, in words."""
    found = []
    offset = cargo.cg_lateral_offset_m
    if offset != 0.0:
        found.append(f"CG {abs(offset):.2f} m {'right' if offset > 0 else 'left'} of the centreline.")
    parts = [f"{_metres(value)} {where}" for value, where in (
        (overhang.left_m, "on the left"), (overhang.right_m, "on the right"),
        (overhang.rear_m, "at the rear"), (overhang.front_m, "at the front")) if value > 0.0]
    if parts:
        found.append("The cargo overhangs the deck by " + ", ".join(parts) + ".")
    for side in SIDES:
        contact = contacts[side]
        if contact.touches:
            found.append(_contact_words(contact))
    for check in checks.values():
        if check.excess_kg > 0.0:
            found.append(_overload_words(check))
    return tuple(found)


def _contact_words(contact: GroundContact) -> str:
    where = "the cargo's" if contact.body == "cargo" else "the platform's"
    tilt = "" if contact.touch_tilt_deg is None else f" at a tilt of {contact.touch_tilt_deg:.1f}°"
    rest = ("" if contact.clearance_at_rest_m is None
            else f", {-contact.clearance_at_rest_m:.3f} m into the ground at rest" if contact.clearance_at_rest_m < 0
            else "")
    return (f"With the ground dropping under the {SIDE_WORDS[contact.side]} running gear, {where} lower "
            f"{contact.side} edge touches the ground{tilt} before the unit comes to rest{rest}.")


def _overload_words(check: LoadCheck) -> str:
    return (f"The {SUPPORT_WORDS[check.support]} carries {_tonnes(check.load_kg)}, {_tonnes(check.excess_kg)} "
            f"more than its capacity of {_tonnes(check.capacity_kg)}.")


def _tonnes(kg: float) -> str:
    return f"{kg / 1000.0:.1f} t"


def _critical_words(height: float | None) -> str:
    return "no drop up to 1 m tips it" if height is None else f"it would tip at a {height:.3f} m drop"


def categorise(*, cargo_mass_kg: float, swl_kg: float, stable: bool, worse: SideResult,
               critical_height_m: float | None, design_bump_height_m: float,
               safety_margin_deg: float, checks: dict | None = None, contacts: dict | None = None,
               worse_side: str | None = None) -> tuple[str, str, str]:
    """The category, the rule that decided it, and that rule in a planner's words."""
    d = design_bump_height_m
    side = worse_side or worse.side
    under = "under either running gear" if side == "either" else f"under the {SIDE_WORDS[side]} running gear"
    if cargo_mass_kg > swl_kg:
        return ("unsafe", "over_swl",
                f"The cargo weighs {_tonnes(cargo_mass_kg)}, more than the trailer's safe working load of "
                f"{_tonnes(swl_kg)}.")
    if not stable or worse.phi0_deg >= 90.0:
        return ("unsafe", "unstable_at_rest",
                "The centre of gravity lies outside the triangle of the two running gears and the gooseneck: "
                "the unit tips over standing still on level ground.")
    overloaded = [check for check in (checks or {}).values() if check.excess_kg > 0.0]
    if overloaded:
        rule = "coupling_over_capacity" if overloaded[0].support == "coupling" else "running_gear_over_capacity"
        return ("unsafe", rule, " ".join(_overload_words(check) for check in overloaded))
    if worse.rollover:
        return ("unsafe", "rollover_at_design_bump",
                f"The unit rolls over at a {d:.3f} m drop {under}; {_critical_words(critical_height_m)}.")
    touching = [contact for side, contact in (contacts or {}).items() if contact.touches]
    if touching:
        return ("critical", "ground_contact",
                " ".join(_contact_words(contact) for contact in touching)
                + " The cargo or the trailer would be damaged, and the drop model no longer holds once it "
                  "bears on the ground.")
    margin = 90.0 - worse.phi2_deg
    if margin < safety_margin_deg:
        return ("critical", "tilt_margin_below_safety_margin",
                f"At a {d:.3f} m drop {under} the unit tilts to "
                f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips: less than the required "
                f"{safety_margin_deg:.1f}°; {_critical_words(critical_height_m)}.")
    return ("safe", "within_margins",
            f"At a {d:.3f} m drop {under} the unit tilts to "
            f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips (required: {safety_margin_deg:.1f}°); "
            f"{_critical_words(critical_height_m)}.")


def check_safety_margin(safety_margin_deg: float) -> float:
    value = checked_number("safety_margin_deg", safety_margin_deg, minimum=0.0, strictly=False)
    if value >= 90.0:
        raise InputError("safety_margin_deg", "must be less than 90°")
    return value


@dataclass(frozen=True)
class _Evaluation:
    """The deterministic part of an assessment for one cargo (declared or worst case)."""

    sides: dict
    worse: SideResult
    worse_side: str
    critical_height: float | None
    statics: Statics
    contacts: dict
    checks: dict
    category: str
    rule: str
    reason: str


def _evaluate(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, d: float, safety_margin_deg: float,
              formulation: str, field) -> _Evaluation:
    sides = side_results(unit, d, formulation, field)
    worse = max((sides["right"], sides["left"]), key=lambda s: (s.rollover, s.phi2_deg))
    tie = (sides["right"].rollover == sides["left"].rollover
           and abs(sides["right"].phi2_deg - sides["left"].phi2_deg) <= SIDE_TIE_DEG)
    worse_side = "either" if tie else worse.side
    heights = [s.critical_bump_height_m for s in sides.values() if s.critical_bump_height_m is not None]
    critical_height = min(heights) if heights else None
    statics = unit_statics(unit, trailer.tyre_stiffness_n_per_m, trailer.tyre_damping_ns_per_m, field)
    contacts = {side: ground_contact(unit, trailer, cargo, d, formulation, side, field) for side in SIDES}
    checks = load_checks(trailer, unit, field)
    category, rule, reason = categorise(
        cargo_mass_kg=cargo.mass_kg, swl_kg=trailer.swl_kg, stable=statics.stable_at_rest, worse=worse,
        critical_height_m=critical_height, design_bump_height_m=d, safety_margin_deg=safety_margin_deg,
        checks=checks, contacts=contacts, worse_side=worse_side,
    )
    return _Evaluation(sides, worse, worse_side, critical_height, statics, contacts, checks, category, rule, reason)


def _resolved(conditions: Conditions, trailer: TrailerType, cargo: Cargo, unit: RigidUnit) -> ResolvedConditions:
    return resolve(conditions, mass_kg=unit.mass_G_kg, cg_height_above_pivots_m=unit.r_G_m[2],
                   deck_height_above_pivots_m=trailer.deck_height_m - trailer.pivot_height_m,
                   cargo_length_m=cargo.length_m, cargo_height_m=cargo.height_m)


def _field_of(resolved: ResolvedConditions):
    return None if resolved.is_level else resolved.field_toward_b


def conditions_words(conditions: Conditions) -> str:
    """The operating conditions as a planner says them, "" for level, still ground:
    "with 1.0° heel, a 7.0° slope, a 15 m turn at 5 km/h and 15 m/s wind"."""
    parts = []
    if conditions.heel_rad > 0.0:
        parts.append(f"{math.degrees(conditions.heel_rad):.1f}° heel")
    if conditions.slope_rad != 0.0:
        parts.append(f"a {math.degrees(conditions.slope_rad):.1f}° slope "
                     f"({'front' if conditions.slope_rad > 0 else 'rear'} higher)")
    if conditions.turn_radius_m is not None and conditions.towing_speed_m_per_s > 0.0:
        parts.append(f"a {conditions.turn_radius_m:g} m turn at {conditions.towing_speed_m_per_s * KMH_PER_M_PER_S:g} km/h")
    if conditions.wind_speed_m_per_s > 0.0:
        parts.append(f"{conditions.wind_speed_m_per_s:g} m/s wind")
    if not parts:
        return ""
    return "with " + (parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1])


def _conditions_record(conditions: Conditions, resolved: ResolvedConditions) -> dict:
    return {
        "heel_deg": math.degrees(conditions.heel_rad),
        "slope_deg": math.degrees(conditions.slope_rad),
        "turn_radius_m": conditions.turn_radius_m,
        "towing_speed_kmh": conditions.towing_speed_m_per_s * KMH_PER_M_PER_S,
        "wind_speed_ms": conditions.wind_speed_m_per_s,
        "wind_drag_coefficient": conditions.wind_drag_coefficient,
        "wind_area_m2": resolved.wind_area_m2,
        "wind_centre_height_above_deck_m": resolved.wind_centre_height_above_deck_m,
        "lateral_accel_g": resolved.lateral_accel_g,
        "wind_accel_g": resolved.wind_accel_g,
    }


def conditions_from_record(record: dict) -> Conditions:
    """The conditions an assessment's ``conditions`` record (``Assessment.to_dict()``) was
    made under, with its wind area and centre of pressure as resolved then."""
    return Conditions(
        heel_rad=math.radians(record["heel_deg"]),
        slope_rad=math.radians(record["slope_deg"]),
        turn_radius_m=record["turn_radius_m"],
        towing_speed_m_per_s=record["towing_speed_kmh"] / KMH_PER_M_PER_S,
        wind_speed_m_per_s=record["wind_speed_ms"],
        wind_drag_coefficient=record["wind_drag_coefficient"],
        wind_area_m2=record["wind_area_m2"],
        wind_centre_height_above_deck_m=record["wind_centre_height_above_deck_m"],
    )


def resolved_conditions(trailer: TrailerType, cargo: Cargo, conditions: Conditions) -> ResolvedConditions:
    """The conditions as accelerations for this trailer with this cargo."""
    return _resolved(conditions, trailer, cargo, assemble_unit(trailer, cargo))


KMH_PER_M_PER_S = 3.6
ENVELOPE_RANGES = {"max_heel_deg": 10.0, "max_towing_speed_kmh": 30.0, "max_wind_speed_ms": 40.0}
"""The ranges the envelope searches, from 0: heel [°], towing speed on the turn [km/h],
wind speed [m/s]."""


def _shortfall(sides, standing, d, fields, safety_margin_deg) -> np.ndarray:
    """How far the tilt criterion is from being met under each of K fields (3, K) [°]: the
    required margin less the smaller of the two sides' tilt margins; +inf where either
    side rolls over or the unit does not stand. Zero or more means not safe.

    ``sides``: the unit's two sides from :func:`rollover_core.bump.prepare_sides`, evaluated
    as one batch of (2, K) scenarios; ``standing``: the normal forces of both as a linear
    map of the field, (6, 3) [kg].
    """
    short = _side_shortfall(bump_of_sides(sides, d, fields[:, None, :]), safety_margin_deg, ARRAY)
    return np.where(_stands(standing, fields), short.max(axis=0), np.inf)


_DEGREES_PER_RAD = 180.0 / math.pi
"""As numpy's degrees() has it, so that one unit's floats and a batch's arrays agree."""


def _side_shortfall(out: dict, safety_margin_deg: float, xp):
    """The required tilt margin less one side's own [°], +inf where it rolls over: of one
    unit's bump on floats (:data:`SCALAR`) or of a batch's (:data:`ARRAY`)."""
    return xp.where(out["rollover"], xp.inf, safety_margin_deg - (90.0 - out["phi2"] * _DEGREES_PER_RAD))


def _stands(standing: np.ndarray, fields):
    """Whether the unit and its mirror stand under each field, from :func:`_standing_map`."""
    return (standing @ fields > 0.0).all(axis=0)


def _standing_map(unit: RigidUnit) -> np.ndarray:
    """The normal forces at A, B and C of the unit and of its mirror as a linear map of the
    field, (6, 3) [kg]: the equilibrium is linear in the field, so one product gives them
    for any number of fields."""
    basis = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    return np.vstack([np.array([normal_forces(oriented, unit_field) for unit_field in basis]).T
                      for oriented in (unit, unit.mirrored())])


ENVELOPE_GRID = 32
"""Steps of the envelope's scan of the field's lean, before the crossing is refined."""
ENVELOPE_RESOLUTION = 1.0 / 4096.0
"""How far below its limit an envelope value may lie, as a fraction of its range."""
_MAX_REFINEMENTS = 60


@dataclass(frozen=True)
class _LeanSearch:
    """One search of the envelope as a lean of the field: ``lean_of`` maps the searched
    value (over its :data:`ENVELOPE_RANGES`) to the lean, never decreasing; ``value_of``
    maps a lean inside that span back to the value, None where the value leaves the lean
    as it is."""

    lean_of: Callable[[float], float]
    value_of: Callable[[float], float] | None


def _lean(heel_rad: float, lateral_m_per_s2: float) -> float:
    """The field's lateral component per unit of its component across the ground's slope
    direction, f_x / (g cos β) [-]: with the slope held it alone sets the field's direction."""
    lateral = min(lateral_m_per_s2, MAX_LATERAL_ACCEL_M_PER_S2)
    return (GRAVITY * math.sin(heel_rad) + lateral) / (GRAVITY * math.cos(heel_rad))


def _lateral_of_lean(lean: float, heel_rad: float) -> float:
    """The lateral acceleration that leans the field to ``lean`` at the heel β [m/s²]."""
    return GRAVITY * (lean * math.cos(heel_rad) - math.sin(heel_rad))


def _heel_of_lean(lean: float, lateral_m_per_s2: float) -> float:
    """The heel β that leans the field to ``lean`` with the lateral acceleration held [rad]:
    sin β − t cos β = −a/g."""
    lateral = min(lateral_m_per_s2, MAX_LATERAL_ACCEL_M_PER_S2)
    return math.atan(lean) - math.asin(min(1.0, lateral / (GRAVITY * math.hypot(1.0, lean))))


def _lean_searches(conditions: Conditions, lateral: float, wind: float, wind_per_speed_sq: float) -> dict:
    """The envelope's three searches (:data:`ENVELOPE_RANGES`) as leans of the field."""
    heel = conditions.heel_rad
    searches = {
        "max_heel_deg": _LeanSearch(
            lambda degrees: _lean(math.radians(degrees), lateral + wind),
            lambda lean: math.degrees(_heel_of_lean(lean, lateral + wind))),
    }
    if conditions.turn_radius_m is None:
        # Driving straight the speed adds nothing: the lean stays that of the held conditions.
        searches["max_towing_speed_kmh"] = _LeanSearch(lambda kmh: _lean(heel, wind), None)
    else:
        radius = conditions.turn_radius_m
        searches["max_towing_speed_kmh"] = _LeanSearch(
            lambda kmh: _lean(heel, (kmh / KMH_PER_M_PER_S) ** 2 / radius + wind),
            lambda lean: KMH_PER_M_PER_S * math.sqrt(max(0.0, _lateral_of_lean(lean, heel) - wind) * radius))
    searches["max_wind_speed_ms"] = _LeanSearch(
        lambda speed: _lean(heel, lateral + speed ** 2 * wind_per_speed_sq),
        lambda lean: math.sqrt(max(0.0, _lateral_of_lean(lean, heel) - lateral) / wind_per_speed_sq))
    return searches


def _refined(shortfall_at, lo: float, hi: float, short_lo: float, short_hi: float, done) -> float:
    """The largest lean known safe once ``done(lo, hi)``: the bracket [lo, hi] (safe at lo,
    not at hi) narrowed by regula falsi with the Illinois step, or halved where a shortfall
    is infinite (rollover, or a unit that does not stand)."""
    kept_side = 0
    for _ in range(_MAX_REFINEMENTS):
        if done(lo, hi):
            break
        lean = 0.5 * (lo + hi)
        if math.isfinite(short_hi):
            secant = lo - short_lo * (hi - lo) / (short_hi - short_lo)
            if lo < secant < hi:
                lean = secant
        short = shortfall_at(lean)
        if short >= 0.0:
            hi, short_hi = lean, short
            if kept_side == -1:
                short_lo *= 0.5
            kept_side = -1
        else:
            lo, short_lo = lean, short
            if kept_side == 1 and math.isfinite(short_hi):
                short_hi *= 0.5
            kept_side = 1
    return lo


def envelope(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, conditions: Conditions, d: float,
             safety_margin_deg: float, formulation: str = DEFAULT_FORMULATION) -> dict:
    """How much heel, towing speed on the turn and wind the unit takes and stays safe.

    Each is searched over :data:`ENVELOPE_RANGES` from 0 with the other conditions held at
    their values: the largest heel toward the worse side, the largest towing speed on the
    conditions' turn radius (any speed while driving straight), the largest wind speed.
    Safe here is the tilt criterion: the unit stands, neither side rolls over at the design
    bump, and both keep the required tilt margin (the load checks and the ground contact
    are the assessment's own). Returns ``{name: {"value": ..., "bounded_by":
    "safe_limit" | "range"}}``; a value of 0 bounded by the safe limit means it is not safe
    even without that condition.

    Only the field's direction matters (docs/model.md), and with the slope held each of
    the three only leans it sideways, toward the side assessed: all three are one search in
    that lean. It is scanned once, all three searches' spans together, in
    :data:`ENVELOPE_GRID` steps, and the step where it first fails above each search's
    start is narrowed on the unit alone. The value is one that was found safe, within
    :data:`ENVELOPE_RESOLUTION` of its range below the limit.
    """
    resolved = _resolved(conditions, trailer, cargo, unit)
    lateral, wind = resolved.lateral_accel_m_per_s2, resolved.wind_accel_m_per_s2
    # The wind's acceleration grows with the square of its speed, the turn's with the speed's.
    # Resolved at 1 m/s: dividing by the speed squared fails for a speed whose square is 0.
    wind_per_speed_sq = _resolved(conditions.replaced(wind_speed_m_per_s=1.0), trailer, cargo,
                                  unit).wind_accel_m_per_s2
    searches = _lean_searches(conditions, lateral, wind, wind_per_speed_sq)
    spans = {name: (search.lean_of(0.0), search.lean_of(ENVELOPE_RANGES[name])) for name, search in searches.items()}

    parts = side_parts(unit, formulation)
    standing = _standing_map(unit)
    leans = np.unique(np.concatenate([np.linspace(min(lo for lo, _ in spans.values()),
                                                  max(hi for _, hi in spans.values()), ENVELOPE_GRID + 1),
                                      [lean for span in spans.values() for lean in span]]))
    # The field scaled by 1/cos β, which leaves every tilt as it is: g (t, −sin α, −cos α).
    across = (-GRAVITY * math.sin(conditions.slope_rad), -GRAVITY * math.cos(conditions.slope_rad))
    fields = np.empty((3, leans.size))
    fields[0], fields[1], fields[2] = GRAVITY * leans, across[0], across[1]
    shortfalls = _shortfall(prepare_sides(unit, formulation, parts), standing, d, fields, safety_margin_deg)

    def shortfall_at(lean: float) -> float:
        # :func:`_shortfall` of one field, on the unit's sides as floats.
        field = (GRAVITY * lean, across[0], across[1])
        if not _stands(standing, field):
            return math.inf
        return max(_side_shortfall(bump_of_side(part, d, field), safety_margin_deg, SCALAR) for part in parts)

    refined: dict[int, float] = {}
    found = {}
    for name, search in searches.items():
        end = ENVELOPE_RANGES[name]
        lo, hi = spans[name]
        inside = np.flatnonzero((leans >= lo) & (leans <= hi))
        failing = inside[shortfalls[inside] >= 0.0]
        if failing.size == 0:
            found[name] = {"value": float(end), "bounded_by": "range"}
            continue
        first = int(failing[0])
        if first == inside[0]:
            found[name] = {"value": 0.0, "bounded_by": "safe_limit"}
            continue
        if first not in refined:
            # Narrowed until each search whose span holds the step has its value to the resolution.
            using = [(searches[other].value_of, ENVELOPE_RANGES[other]) for other in searches
                     if spans[other][0] <= leans[first - 1] and leans[first] <= spans[other][1]]

            def done(lo_lean, hi_lean, using=using):
                return all(value_of(hi_lean) - value_of(lo_lean) <= ENVELOPE_RESOLUTION * other_end
                           for value_of, other_end in using)

            refined[first] = _refined(shortfall_at, float(leans[first - 1]), float(leans[first]),
                                      float(shortfalls[first - 1]), float(shortfalls[first]), done)
        found[name] = {"value": min(end, max(0.0, search.value_of(refined[first]))),
                       "bounded_by": "safe_limit"}
    return {name: found[name] for name in ENVELOPE_RANGES}


def envelope_words(values: dict, conditions: Conditions) -> str:
    """The envelope as a planner reads it: "stays safe up to 2.3° heel, 9 km/h on a 15 m
    turn, 18 m/s wind" ("+" where the search range ended first)."""
    def amount(name, unit_words, digits):
        entry = values[name]
        more = "+" if entry["bounded_by"] == "range" else ""
        return f"{entry['value']:.{digits}f}{more} {unit_words}"

    turn = (f"km/h on a {conditions.turn_radius_m:g} m turn" if conditions.turn_radius_m is not None
            else "km/h straight ahead")
    parts = [amount("max_heel_deg", "° heel", 1), amount("max_towing_speed_kmh", turn, 0),
             amount("max_wind_speed_ms", "m/s wind", 0)]
    if all(values[name]["value"] == 0.0 for name in values):
        return "not safe even on level ground in still air, standing still"
    return "stays safe up to " + ", ".join(p.replace(" °", "°") for p in parts)


def _varied_evaluation(trailer, cargo, d, formulation, field):
    """Evaluate and critical-height functions of offsets (4, K) for the uncertainty search;
    both sides of every variant are one batch."""
    def evaluate(offsets):
        out = bump_arrays(**varied_unit_arrays(trailer, cargo, offsets), d=d, formulation=formulation, field=field)
        phi2 = np.degrees(np.maximum(out["phi2"][1], out["phi2"][0]))
        rollover = out["rollover"][1] | out["rollover"][0]
        return Evaluation(phi2_deg=phi2, tilt_margin_deg=np.where(rollover, 0.0, 90.0 - phi2), rollover=rollover)

    def critical(offsets):
        return critical_bump_height_arrays(**varied_unit_arrays(trailer, cargo, offsets), formulation=formulation,
                                           field=field).min(axis=0)

    return evaluate, critical


def _bounded_offsets(trailer: TrailerType, cargo: Cargo, offsets) -> tuple[float, float, float, float]:
    """Offsets that keep the CG inside the cargo box and over the deck (a tolerance cannot
    put it where no cargo has it) [m, m, m, -]."""
    dh, dl, da, dm = offsets
    dh = min(max(dh, -cargo.cg_height_above_deck_m), cargo.height_m - cargo.cg_height_above_deck_m)
    half = trailer.platform_width_m / 2.0
    dl = min(max(dl, -half - cargo.cg_lateral_offset_m), half - cargo.cg_lateral_offset_m)
    da = min(max(da, -cargo.cg_from_rear_m), trailer.platform_length_m - cargo.cg_from_rear_m)
    return dh, dl, da, dm


OFFSET_NAMES = ("cg_height_m", "cg_lateral_m", "cg_along_m", "mass_fraction")
"""The worst case's deviations as the ``uncertainty`` record names them, in the order of
:data:`rollover_core.uncertainty.VARIABLES`."""


def _offset_values(offsets) -> tuple[float, float, float, float]:
    """Offsets as a tuple in :data:`OFFSET_NAMES` order, from a tuple or a record's mapping
    (a stored record's keys need not keep their order)."""
    if isinstance(offsets, dict):
        return tuple(float(offsets[name]) for name in OFFSET_NAMES)
    return tuple(offsets)


def worst_case_inputs(trailer: TrailerType, cargo: Cargo, worst_offsets) -> tuple[TrailerType, Cargo]:
    """The trailer and cargo of the worst case within the CG tolerances, as the assessment
    evaluates it, for drawing what decided.

    ``worst_offsets``: the deviations from the declared cargo, (CG height [m], lateral
    offset [m], position along [m], mass fraction [-]) or the ``uncertainty`` record's
    ``worst_offsets`` mapping. The cargo has the shifted CG and the scaled mass (and
    inertia); the box stays where it is declared, so the trailer returned does not check
    the overhang again (the declared cargo's is the assessment's own).
    """
    dh, dl, da, dm = _bounded_offsets(trailer, cargo, _offset_values(worst_offsets))
    worst_cargo = replace(cargo, mass_kg=cargo.mass_kg * (1.0 + dm),
                          cg_height_above_deck_m=cargo.cg_height_above_deck_m + dh,
                          cg_lateral_offset_m=cargo.cg_lateral_offset_m + dl,
                          cg_from_rear_m=cargo.cg_from_rear_m + da,
                          inertia_kgm2=None if cargo.inertia_kgm2 is None
                          else tuple(v * (1.0 + dm) for v in cargo.inertia_kgm2))
    unchecked = replace(trailer, side_overhang_limit_m=1e6, rear_overhang_limit_m=1e6, front_overhang_limit_m=1e6)
    return unchecked, worst_cargo


def uncertainty_words(offsets, cargo: Cargo) -> str:
    """The worst case's deviation as a planner reads it: "with the CG up to 0.20 m higher and
    0.05 m further right than declared" ("" when it is the declared cargo). ``offsets`` as
    :func:`worst_case_inputs` takes them."""
    dh, dl, da, dm = _offset_values(offsets)
    parts = []
    if dh:
        parts.append(f"{abs(dh):.2f} m {'higher' if dh > 0 else 'lower'}")
    if dl:
        parts.append(f"{abs(dl):.2f} m further {'right' if dl > 0 else 'left'}")
    if da:
        parts.append(f"{abs(da):.2f} m further {'forward' if da > 0 else 'back'}")
    words = ""
    if parts:
        words = "with the CG up to " + (parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1])
        words += " than declared"
    if dm:
        words += (" and " if words else "with ") + f"the cargo {abs(dm) * 100:.0f} % {'heavier' if dm > 0 else 'lighter'}"
    return words


def _prefixed(words: str, reason: str) -> str:
    if not words:
        return reason
    return words[0].upper() + words[1:] + ": " + reason[0].lower() + reason[1:]


def _towing(unit: RigidUnit, trailer: TrailerType, route, conditions: Conditions, field,
            safety_margin_deg: float) -> dict:
    """The towing run over the site's route at its towing speed, the critical speed over
    :data:`TOWING_SPEEDS_KMH` and the roll period; imported lazily (numba)."""
    from .simulation import ContactLaw, critical_towing_speed, roll_period_s, towing_run

    contact = ContactLaw(stiffness_n_per_m=trailer.tyre_stiffness_n_per_m,
                         damping_ns_per_m=trailer.tyre_damping_ns_per_m)
    profile_a, profile_b = route.profiles()
    speed = conditions.towing_speed_m_per_s
    speeds = np.array(TOWING_SPEEDS_KMH) / KMH_PER_M_PER_S
    sweep = critical_towing_speed(unit, profile_a, profile_b, speeds, contact, field)
    run = None
    if speed > 0.0:
        # A site speed on the grid has its run in the sweep already.
        on_grid = np.nonzero(speeds == speed)[0]
        run = sweep.runs[on_grid[0]] if on_grid.size else towing_run(unit, profile_a, profile_b, speed, contact, field)
    record = {
        "speed_kmh": speed * KMH_PER_M_PER_S,
        "phi_max_deg": None if run is None else run.phi_max_deg,
        "rollover": None if run is None else run.rollover,
        "t_peak_s": None if run is None else run.t_peak_s,
        "tilt_margin_deg": None if run is None or run.rollover else 90.0 - run.phi_max_deg,
        "critical_speed_kmh": None if sweep.critical_speed_m_per_s is None
        else sweep.critical_speed_m_per_s * KMH_PER_M_PER_S,
        "speeds_kmh": list(TOWING_SPEEDS_KMH),
        "phi_max_by_speed_deg": [float(v) for v in sweep.phi_max_deg],
        "roll_period_s": roll_period_s(unit, contact, field),
        "route": route.to_list(),
    }
    if run is not None:
        # The time series for a chart, thinned to at most 400 points.
        step = -(-len(run.time_s) // 400)
        record["time_s"] = [float(t) for t in run.time_s[::step]]
        record["phi_deg"] = [float(math.degrees(p)) for p in run.phi_rad[::step]]
    return record


TOWING_SPEEDS_KMH = tuple(float(v) for v in range(1, 21))
"""The towing speeds an assessment's route is run at to find the critical speed [km/h]."""


def assess(trailer: TrailerType, cargo: Cargo, design_bump_height_m: float = 0.05,
           safety_margin_deg: float = 5.0, formulation: str = DEFAULT_FORMULATION, *,
           conditions: Conditions = LEVEL, tolerances: Tolerances = NO_TOLERANCES, route=None,
           samples: int = DEFAULT_SAMPLES, seed: int = DEFAULT_SEED) -> Assessment:
    """Assess a trailer type carrying a cargo.

    Parameters
    ----------
    trailer : TrailerType
    cargo : Cargo
    design_bump_height_m : float
        The bump (drop of the ground under one running gear) the unit must survive [m].
    safety_margin_deg : float
        Tilt margin 90° − ϕ2 below which the result is critical [°]. The default 5°
        covers the thesis' finding that soft, lightly damped tyres tilt the unit up to
        about 5° more than the analytic model.
    formulation : {"impulse", "exact", "thesis"}
    conditions : Conditions
        Heel, slope, turn and wind (:mod:`rollover_core.conditions`); heel, turn and wind
        push toward each side as it is assessed.
    tolerances : Tolerances
        ± on the declared CG and mass (:mod:`rollover_core.uncertainty`); the worst case
        within them decides the category, and the declared result is kept as ``nominal``.
    route : Route, optional
        The site's level changes in order (:class:`rollover_core.simulation.Route`): the unit
        is towed over them at the conditions' towing speed in the multibody simulation;
        rollover there is unsafe, a tilt margin below the required one critical.
    samples, seed : int
        The Monte Carlo sample count and seed of the uncertainty.

    Raises
    ------
    InputError
        For invalid settings or cargo that does not fit the trailer's deck.
    """
    safety_margin_deg = check_safety_margin(safety_margin_deg)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
    check_formulation(formulation)
    overhang = check_cargo_fits(trailer, cargo)
    unit = assemble_unit(trailer, cargo)
    resolved = _resolved(conditions, trailer, cargo, unit)
    field = _field_of(resolved)
    nominal = _evaluate(trailer, cargo, unit, d, safety_margin_deg, formulation, field)
    deciding, deciding_cargo, deciding_unit = nominal, cargo, unit
    uncertainty = None
    if tolerances.any:
        evaluate, critical = _varied_evaluation(trailer, cargo, d, formulation, field)
        found = assess_uncertainty(evaluate, critical, tolerances, safety_margin_deg, samples=samples, seed=seed)
        offsets = _bounded_offsets(trailer, cargo, found.worst_offsets)
        uncertainty = {**found.to_dict(), "worst_offsets": dict(zip(OFFSET_NAMES, offsets)),
                       "tolerances": dict(zip(OFFSET_NAMES, tolerances.values))}
        if any(offsets):
            worst_trailer, deciding_cargo = worst_case_inputs(trailer, cargo, offsets)
            deciding_unit = assemble_unit(worst_trailer, deciding_cargo)
            deciding = _evaluate(trailer, deciding_cargo, deciding_unit, d, safety_margin_deg, formulation, field)
    category, rule, reason = deciding.category, deciding.rule, deciding.reason
    towing = None
    if route is not None:
        towing = _towing(unit, trailer, route, conditions, field, safety_margin_deg)
        if towing["rollover"] and CATEGORY_RANK[category] < CATEGORY_RANK["unsafe"]:
            category, rule = "unsafe", "rollover_on_route"
            reason = (f"Towed over the site's route ({route.words()}) at {towing['speed_kmh']:g} km/h the unit "
                      f"rolls over" + (f"; it rolls over from {towing['critical_speed_kmh']:g} km/h"
                                       if towing["critical_speed_kmh"] is not None else "") + ".")
        elif (towing["tilt_margin_deg"] is not None and towing["tilt_margin_deg"] < safety_margin_deg
              and CATEGORY_RANK[category] < CATEGORY_RANK["critical"]):
            category, rule = "critical", "tilt_margin_below_safety_margin_on_route"
            reason = (f"Towed over the site's route ({route.words()}) at {towing['speed_kmh']:g} km/h the unit "
                      f"tilts to {towing['phi_max_deg']:.1f}°, leaving {towing['tilt_margin_deg']:.1f}° before it "
                      f"tips: less than the required {safety_margin_deg:.1f}°.")
    if rule == deciding.rule:
        # The bump's own rule decided: say under which conditions and which CG.
        worst_words = uncertainty_words(offsets, cargo) if deciding is not nominal else ""
        reason = _prefixed(" and ".join(w for w in (conditions_words(conditions), worst_words) if w), reason)
    worse = deciding.worse
    return Assessment(
        category=category,
        rule=rule,
        reason=reason,
        phi0_deg=worse.phi0_deg,
        phi1_deg=worse.phi1_deg,
        phi2_deg=worse.phi2_deg,
        rollover=worse.rollover,
        tilt_margin_deg=None if worse.rollover else 90.0 - worse.phi2_deg,
        critical_bump_height_m=deciding.critical_height,
        bump_margin_m=None if deciding.critical_height is None else deciding.critical_height - d,
        worse_side=deciding.worse_side,
        sides=deciding.sides,
        statics=deciding.statics,
        model=MODEL,
        formulation=formulation,
        design_bump_height_m=d,
        safety_margin_deg=safety_margin_deg,
        swl_kg=trailer.swl_kg,
        total_mass_kg=trailer.tare_mass_kg + deciding_cargo.mass_kg,
        overhang=overhang,
        ground_contact=deciding.contacts,
        load_checks=deciding.checks,
        findings=findings_for(cargo, overhang, deciding.contacts, deciding.checks),
        conditions=_conditions_record(conditions, resolved),
        envelope=envelope(trailer, deciding_cargo, deciding_unit, conditions, d, safety_margin_deg, formulation),
        uncertainty=uncertainty,
        nominal=None if deciding is nominal else _nominal_record(nominal, d),
        towing=towing,
    )


CATEGORY_RANK = {"safe": 0, "critical": 1, "unsafe": 2}


def _nominal_record(nominal: _Evaluation, d: float) -> dict:
    """The declared cargo's own result, kept beside the worst case that decides."""
    worse = nominal.worse
    return {
        "category": nominal.category,
        "rule": nominal.rule,
        "reason": nominal.reason,
        "phi2_deg": worse.phi2_deg,
        "rollover": worse.rollover,
        "tilt_margin_deg": None if worse.rollover else 90.0 - worse.phi2_deg,
        "critical_bump_height_m": nominal.critical_height,
        "bump_margin_m": None if nominal.critical_height is None else nominal.critical_height - d,
        "worse_side": nominal.worse_side,
    }


def tilt_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, formulation: str = DEFAULT_FORMULATION,
               conditions: Conditions = LEVEL) -> dict:
    """ϕ2 against bump height on both sides, for drawing the curve.

    Parameters
    ----------
    bump_heights_m : array_like
        Drops of the ground [m], each at least 0.
    conditions : Conditions
        Heel, slope, turn and wind, pushing toward each side as it is assessed
        (as :func:`side_results` takes them).

    Returns
    -------
    dict
        ``bump_height_m``, ``phi2_left_deg``, ``phi2_right_deg`` as lists of float
        (90.0 where the unit rolls over).
    """
    check_formulation(formulation)
    heights = check_bump_heights(bump_heights_m)
    unit = assemble_unit(trailer, cargo)
    field = _field_of(_resolved(conditions, trailer, cargo, unit))
    both = {name: value[..., None] for name, value in _stacked(unit).items()}
    phi2 = np.degrees(bump_arrays(**both, d=heights[None, :], formulation=formulation, field=field)["phi2"])
    return {
        "bump_height_m": heights.tolist(),
        "phi2_left_deg": phi2[0].tolist(),
        "phi2_right_deg": phi2[1].tolist(),
    }


def phi2_against(trailer: TrailerType, cargo: Cargo, conditions: Conditions, design_bump_height_m: float,
                 formulation: str = DEFAULT_FORMULATION, *, heel_deg=None, speed_kmh=None) -> np.ndarray:
    """ϕ2 at the design bump on the worse side against heel or against towing speed on the
    conditions' turn, the other conditions held at their values (as :func:`envelope` scans) [°].

    Give exactly one of ``heel_deg`` (heel toward the side assessed [°], 0–30) and
    ``speed_kmh`` (towing speed [km/h], at least 0; on a straight course the speed adds no
    lateral acceleration). Returns one ϕ2 per value, 90 where either side rolls over.
    """
    if (heel_deg is None) == (speed_kmh is None):
        raise InputError("heel_deg", "give exactly one of heel_deg and speed_kmh")
    check_formulation(formulation)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
    unit = assemble_unit(trailer, cargo)
    resolved = _resolved(conditions, trailer, cargo, unit)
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
    fields = effective_field_arrays(heel, np.full(values.shape, conditions.slope_rad),
                                    np.minimum(lateral, MAX_LATERAL_ACCEL_M_PER_S2))
    worst = np.full(values.shape, -np.inf)
    for oriented in (unit, unit.mirrored()):
        worst = np.maximum(worst, bump_arrays(**unit_arrays(oriented), d=d, formulation=formulation,
                                              field=fields)["phi2"])
    return np.degrees(worst)


CARGO_LIMIT_FIELDS = ("cg_height_above_deck_m", "cg_lateral_offset_m", "cg_from_rear_m", "mass_kg")


def cargo_limit(trailer: TrailerType, cargo: Cargo, field: str, lo: float, hi: float,
                design_bump_height_m: float = 0.05, formulation: str = DEFAULT_FORMULATION, *, grid: int = 16) -> float | None:
    """The value of one cargo figure at which the design bump starts to roll the unit over.

    For example the highest centre of gravity the trailer carries this cargo with
    (``cg_height_above_deck_m``), or the largest lateral offset (``cg_lateral_offset_m``).
    Both sides are evaluated; the worse one decides. The scan from ``lo`` to ``hi`` has
    ``grid`` steps, and the crossing is narrowed to 1e-6 in the field's units [m or kg].
    The cargo box keeps its size: a CG scanned above the cargo's height is refused.

    Returns
    -------
    float or None
        The first value that rolls over; None if none in [lo, hi] does.
    """
    if field not in CARGO_LIMIT_FIELDS:
        raise InputError("field", f"must be one of {', '.join(CARGO_LIMIT_FIELDS)}")
    check_formulation(formulation)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m")
    for end in (lo, hi):
        replace(cargo, **{field: float(end)})  # raises InputError naming the field

    def margin(value):
        shifted = assemble_unit(trailer, replace(cargo, **{field: value}))
        return max(impact_state(**unit_arrays(u), d=d, formulation=formulation)["excess"] for u in (shifted, shifted.mirrored()))

    return first_crossing_scalar(margin, float(lo), float(hi), xtol=1e-6, grid=grid)
