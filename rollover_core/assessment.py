"""Margins and the safe / critical / unsafe category of a trailer with its cargo.

The ground may drop under either running-gear set, so both are evaluated: "right" drops
the ground under B (the thesis' case), "left" under A (the unit mirrored). The worse side
is the one with the larger ϕ2, or the one that rolls over.

Category (DESIGN.md):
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
from dataclasses import dataclass, replace

import numpy as np

from .bump import DEFAULT_FORMULATION, bump_arrays, check_bump_height, check_bump_heights, check_formulation, impact_state, unit_arrays
from .critical import MAX_BUMP_HEIGHT_M, critical_bump_height, first_crossing_scalar
from .errors import InputError, checked_number
from .ground_contact import GroundContact, ground_contact
from .rigid_unit import GRAVITY, RigidUnit
from .statics import (
    compliant_state,
    compliant_static_rollover_threshold_g,
    compliant_static_tilt_angles,
    effective_damping_ratio,
    normal_forces,
    stable_at_rest,
    static_rollover_threshold_g,
    static_tilt_angles,
    tyre_compression,
)
from .unit import Cargo, Overhang, TrailerType, assemble_unit, check_cargo_fits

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


def side_results(unit: RigidUnit, bump_height_m: float, formulation: str = DEFAULT_FORMULATION) -> dict:
    """The bump under each running-gear set, with its critical bump height.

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
        out = bump_arrays(**unit_arrays(oriented), d=d, formulation=formulation)
        critical = critical_bump_height(oriented, formulation)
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


def unit_statics(unit: RigidUnit, stiffness_n_per_m: float, damping_ns_per_m: float) -> Statics:
    """Level-ground statics of the unit with its tyres (eq. 36–42)."""
    n_a, n_b, n_c = normal_forces(unit)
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
        stable_at_rest=stable_at_rest(unit),
        static_tilt_angle_left_deg=math.degrees(compliant_left),
        static_tilt_angle_right_deg=math.degrees(compliant_right),
        static_rollover_threshold_g=compliant_static_rollover_threshold_g(unit, stiffness_n_per_m),
        static_tilt_angle_left_rigid_deg=math.degrees(left),
        static_tilt_angle_right_rigid_deg=math.degrees(right),
        static_rollover_threshold_rigid_g=static_rollover_threshold_g(unit),
        lean_at_rest_deg=math.degrees(at_rest.lean_rad),
    )


def load_checks(trailer: TrailerType, statics: Statics) -> dict[str, LoadCheck]:
    """The static loads N_A/g, N_B/g on the running-gear sets and N_C/g on the coupling
    against the trailer's capacities [kg]."""
    checks = (
        LoadCheck.of("running_gear_a", statics.normal_force_a_n / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of("running_gear_b", statics.normal_force_b_n / GRAVITY, trailer.running_gear_set_capacity_kg),
        LoadCheck.of("coupling", statics.normal_force_c_n / GRAVITY, trailer.coupling_capacity_kg),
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
    return "no bump up to 1 m tips it" if height is None else f"it would tip at a {height:.3f} m bump"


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
                f"The unit rolls over when the ground drops {d:.3f} m {under}; {_critical_words(critical_height_m)}.")
    touching = [contact for side, contact in (contacts or {}).items() if contact.touches]
    if touching:
        return ("critical", "ground_contact",
                " ".join(_contact_words(contact) for contact in touching)
                + " The cargo or the trailer would be damaged, and the bump model no longer holds once it "
                  "bears on the ground.")
    margin = 90.0 - worse.phi2_deg
    if margin < safety_margin_deg:
        return ("critical", "tilt_margin_below_safety_margin",
                f"At a {d:.3f} m bump {under} the unit tilts to "
                f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips: less than the required "
                f"{safety_margin_deg:.1f}°; {_critical_words(critical_height_m)}.")
    return ("safe", "within_margins",
            f"At a {d:.3f} m bump {under} the unit tilts to "
            f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips (required: {safety_margin_deg:.1f}°); "
            f"{_critical_words(critical_height_m)}.")


def check_safety_margin(safety_margin_deg: float) -> float:
    value = checked_number("safety_margin_deg", safety_margin_deg, minimum=0.0, strictly=False)
    if value >= 90.0:
        raise InputError("safety_margin_deg", "must be less than 90°")
    return value


def assess(trailer: TrailerType, cargo: Cargo, design_bump_height_m: float = 0.05,
           safety_margin_deg: float = 5.0, formulation: str = DEFAULT_FORMULATION) -> Assessment:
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

    Raises
    ------
    InputError
        For invalid settings or cargo that does not fit the trailer's deck.
    """
    safety_margin_deg = check_safety_margin(safety_margin_deg)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
    overhang = check_cargo_fits(trailer, cargo)
    unit = assemble_unit(trailer, cargo)
    sides = side_results(unit, d, formulation)
    worse = max((sides["right"], sides["left"]), key=lambda s: (s.rollover, s.phi2_deg))
    tie = (sides["right"].rollover == sides["left"].rollover
           and abs(sides["right"].phi2_deg - sides["left"].phi2_deg) <= SIDE_TIE_DEG)
    worse_side = "either" if tie else worse.side
    heights = [s.critical_bump_height_m for s in sides.values() if s.critical_bump_height_m is not None]
    critical_height = min(heights) if heights else None
    statics = unit_statics(unit, trailer.tyre_stiffness_n_per_m, trailer.tyre_damping_ns_per_m)
    contacts = {side: ground_contact(unit, trailer, cargo, d, formulation, side) for side in SIDES}
    checks = load_checks(trailer, statics)
    category, rule, reason = categorise(
        cargo_mass_kg=cargo.mass_kg, swl_kg=trailer.swl_kg, stable=statics.stable_at_rest, worse=worse,
        critical_height_m=critical_height, design_bump_height_m=d, safety_margin_deg=safety_margin_deg,
        checks=checks, contacts=contacts, worse_side=worse_side,
    )
    return Assessment(
        category=category,
        rule=rule,
        reason=reason,
        phi0_deg=worse.phi0_deg,
        phi1_deg=worse.phi1_deg,
        phi2_deg=worse.phi2_deg,
        rollover=worse.rollover,
        tilt_margin_deg=None if worse.rollover else 90.0 - worse.phi2_deg,
        critical_bump_height_m=critical_height,
        bump_margin_m=None if critical_height is None else critical_height - d,
        worse_side=worse_side,
        sides=sides,
        statics=statics,
        model=MODEL,
        formulation=formulation,
        design_bump_height_m=d,
        safety_margin_deg=safety_margin_deg,
        swl_kg=trailer.swl_kg,
        total_mass_kg=trailer.tare_mass_kg + cargo.mass_kg,
        overhang=overhang,
        ground_contact=contacts,
        load_checks=checks,
        findings=findings_for(cargo, overhang, contacts, checks),
    )


def tilt_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, formulation: str = DEFAULT_FORMULATION) -> dict:
    """ϕ2 against bump height on both sides, for drawing the curve.

    Parameters
    ----------
    bump_heights_m : array_like
        Drops of the ground [m], each at least 0.

    Returns
    -------
    dict
        ``bump_height_m``, ``phi2_left_deg``, ``phi2_right_deg`` as lists of float
        (90.0 where the unit rolls over).
    """
    check_formulation(formulation)
    heights = check_bump_heights(bump_heights_m)
    both = _stacked(assemble_unit(trailer, cargo))
    both = {name: value[..., None] for name, value in both.items()}
    phi2 = np.degrees(bump_arrays(**both, d=heights[None, :], formulation=formulation)["phi2"])
    return {
        "bump_height_m": heights.tolist(),
        "phi2_left_deg": phi2[0].tolist(),
        "phi2_right_deg": phi2[1].tolist(),
    }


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
