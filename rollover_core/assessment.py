"""Margins and the safe / critical / unsafe category of a trailer with its cargo.

The ground may drop under either running-gear set, so both are evaluated: "right" drops
the ground under B (the thesis' case), "left" under A (the unit mirrored). The worse side
is the one with the larger ϕ2, or the one that rolls over.

Category (DESIGN.md):
- unsafe: the cargo exceeds the SWL, the unit is unstable at rest, or it rolls over at the
  design bump;
- critical: the tilt margin 90° − ϕ2 at the design bump is below the safety margin;
- safe otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .bump import bump_arrays, check_bump_height, check_bump_heights, check_formulation, impact_state, unit_arrays
from .critical import MAX_BUMP_HEIGHT_M, critical_bump_height, first_crossing_scalar
from .errors import InputError, checked_number
from .rigid_unit import RigidUnit
from .statics import (
    effective_damping_ratio,
    normal_forces,
    stable_at_rest,
    static_rollover_threshold_g,
    static_tilt_angles,
    tyre_compression,
)
from .unit import Cargo, TrailerType, assemble_unit

MODEL = "3d-analytic"
SIDES = ("left", "right")
SIDE_WORDS = {"left": "left (pivot A)", "right": "right (pivot B)"}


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

    Forces [N], compressions [m], angles [°], threshold [g].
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
    tilt_margin_deg: float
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

    def to_dict(self) -> dict:
        """Plain JSON-able values (no NaN or infinity), as ``dataclasses.asdict`` gives them.

        Every value is a number, string, bool or None, so shallow copies suffice; asdict's
        deep copy costs a seventh of a whole assessment.
        """
        values = dict(vars(self))
        values["sides"] = {side: dict(vars(result)) for side, result in self.sides.items()}
        values["statics"] = dict(vars(self.statics))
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


def side_results(unit: RigidUnit, bump_height_m: float, formulation: str = "exact") -> dict:
    """The bump under each running-gear set, with its critical bump height.

    Returns
    -------
    dict
        ``{"left": SideResult, "right": SideResult}``: left drops the ground under A (the
        mirrored unit's B), right under B.
    """
    thesis = check_formulation(formulation)
    d = check_bump_height(bump_height_m, "design_bump_height_m")
    results = {}
    for side, oriented in zip(SIDES, (unit.mirrored(), unit)):
        out = bump_arrays(**unit_arrays(oriented), d=d, thesis=thesis)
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
    return Statics(
        normal_force_a_n=n_a,
        normal_force_b_n=n_b,
        normal_force_c_n=n_c,
        tyre_compression_a_m=tyre_compression(n_a, stiffness_n_per_m),
        tyre_compression_b_m=tyre_compression(n_b, stiffness_n_per_m),
        zeta_eff=effective_damping_ratio(damping_ns_per_m, stiffness_n_per_m, n_b) if n_b > 0.0 else 0.0,
        stable_at_rest=stable_at_rest(unit),
        static_tilt_angle_left_deg=math.degrees(left),
        static_tilt_angle_right_deg=math.degrees(right),
        static_rollover_threshold_g=static_rollover_threshold_g(unit),
    )


def _tonnes(kg: float) -> str:
    return f"{kg / 1000.0:.1f} t"


def _critical_words(height: float | None) -> str:
    return "no drop up to 1 m tips it" if height is None else f"it would tip at a {height:.3f} m drop"


def categorise(*, cargo_mass_kg: float, swl_kg: float, stable: bool, worse: SideResult,
               critical_height_m: float | None, design_bump_height_m: float,
               safety_margin_deg: float) -> tuple[str, str, str]:
    """The category, the rule that decided it, and that rule in a planner's words."""
    d = design_bump_height_m
    if cargo_mass_kg > swl_kg:
        return ("unsafe", "over_swl",
                f"The cargo weighs {_tonnes(cargo_mass_kg)}, more than the trailer's safe working load of "
                f"{_tonnes(swl_kg)}.")
    if not stable or worse.phi0_deg >= 90.0:
        return ("unsafe", "unstable_at_rest",
                "The centre of gravity lies outside the triangle of the two running gears and the gooseneck: "
                "the unit tips over standing still on level ground.")
    if worse.rollover:
        return ("unsafe", "rollover_at_design_bump",
                f"The unit rolls over at a {d:.3f} m drop under the {SIDE_WORDS[worse.side]} "
                f"running gear; {_critical_words(critical_height_m)}.")
    margin = 90.0 - worse.phi2_deg
    if margin < safety_margin_deg:
        return ("critical", "tilt_margin_below_safety_margin",
                f"At a {d:.3f} m drop under the {SIDE_WORDS[worse.side]} running gear the unit tilts to "
                f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips: less than the required "
                f"{safety_margin_deg:.1f}°; {_critical_words(critical_height_m)}.")
    return ("safe", "within_margins",
            f"At a {d:.3f} m drop under the {SIDE_WORDS[worse.side]} running gear the unit tilts to "
            f"{worse.phi2_deg:.1f}°, leaving {margin:.1f}° before it tips (required: {safety_margin_deg:.1f}°); "
            f"{_critical_words(critical_height_m)}.")


def check_safety_margin(safety_margin_deg: float) -> float:
    value = checked_number("safety_margin_deg", safety_margin_deg, minimum=0.0, strictly=False)
    if value >= 90.0:
        raise InputError("safety_margin_deg", "must be less than 90°")
    return value


def assess(trailer: TrailerType, cargo: Cargo, design_bump_height_m: float = 0.05,
           safety_margin_deg: float = 5.0, formulation: str = "exact") -> Assessment:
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
    formulation : {"exact", "thesis"}

    Raises
    ------
    InputError
        For invalid settings or cargo that does not fit the trailer's deck.
    """
    safety_margin_deg = check_safety_margin(safety_margin_deg)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
    unit = assemble_unit(trailer, cargo)
    sides = side_results(unit, d, formulation)
    # On a tie the thesis' own case, the drop under B, is reported.
    worse = max((sides["right"], sides["left"]), key=lambda s: (s.rollover, s.phi2_deg))
    heights = [s.critical_bump_height_m for s in sides.values() if s.critical_bump_height_m is not None]
    critical_height = min(heights) if heights else None
    statics = unit_statics(unit, trailer.tyre_stiffness_n_per_m, trailer.tyre_damping_ns_per_m)
    category, rule, reason = categorise(
        cargo_mass_kg=cargo.mass_kg, swl_kg=trailer.swl_kg, stable=statics.stable_at_rest, worse=worse,
        critical_height_m=critical_height, design_bump_height_m=d, safety_margin_deg=safety_margin_deg,
    )
    return Assessment(
        category=category,
        rule=rule,
        reason=reason,
        phi0_deg=worse.phi0_deg,
        phi1_deg=worse.phi1_deg,
        phi2_deg=worse.phi2_deg,
        rollover=worse.rollover,
        tilt_margin_deg=90.0 - worse.phi2_deg,
        critical_bump_height_m=critical_height,
        bump_margin_m=None if critical_height is None else critical_height - d,
        worse_side=worse.side,
        sides=sides,
        statics=statics,
        model=MODEL,
        formulation=formulation,
        design_bump_height_m=d,
        safety_margin_deg=safety_margin_deg,
        swl_kg=trailer.swl_kg,
        total_mass_kg=trailer.tare_mass_kg + cargo.mass_kg,
    )


def tilt_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, formulation: str = "exact") -> dict:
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
    thesis = check_formulation(formulation)
    heights = check_bump_heights(bump_heights_m)
    both = _stacked(assemble_unit(trailer, cargo))
    both = {name: value[..., None] for name, value in both.items()}
    phi2 = np.degrees(bump_arrays(**both, d=heights[None, :], thesis=thesis)["phi2"])
    return {
        "bump_height_m": heights.tolist(),
        "phi2_left_deg": phi2[0].tolist(),
        "phi2_right_deg": phi2[1].tolist(),
    }


CARGO_LIMIT_FIELDS = ("cg_height_above_deck_m", "cg_lateral_offset_m", "cg_from_rear_m", "mass_kg")


def cargo_limit(trailer: TrailerType, cargo: Cargo, field: str, lo: float, hi: float,
                design_bump_height_m: float = 0.05, formulation: str = "exact", *, grid: int = 16) -> float | None:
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
    thesis = check_formulation(formulation)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m")
    for end in (lo, hi):
        replace(cargo, **{field: float(end)})  # raises InputError naming the field

    def margin(value):
        shifted = assemble_unit(trailer, replace(cargo, **{field: value}))
        return max(impact_state(**unit_arrays(u), d=d, thesis=thesis)["excess"] for u in (shifted, shifted.mirrored()))

    return first_crossing_scalar(margin, float(lo), float(hi), xtol=1e-6, grid=grid)
