"""The decision rules: from one cargo's evaluation to its category, the rule and its reason.

Category (docs/design.md), the rules tried in this order:
- unsafe: the cargo exceeds the SWL, the unit is unstable at rest, a running-gear set or
  the coupling carries more than its capacity, or it rolls over at the design bump;
- critical: the cargo or the platform touches the ground on the tipping side before the
  unit comes to rest, or the tilt margin 90° − ϕ2 at the design bump is below the safety
  margin;
- safe otherwise.

The site's route can only make it worse: rollover on the route is unsafe, a tilt margin
below the required one there is critical (:func:`route_rule`).
"""

from __future__ import annotations

from . import words
from .types import Category, Contact, LoadCheck, Rule, SideResult, Support, Towing, WorseSide


def categorise(*, cargo_mass_kg: float, swl_kg: float, stable: bool, worse: SideResult, worse_side: WorseSide,
               critical_height_m: float | None, design_bump_height_m: float, safety_margin_deg: float,
               checks: tuple[LoadCheck, ...] = (), contacts: tuple[Contact, ...] = (),
               item_names: tuple[str, ...] = ()) -> tuple[Category, Rule, str]:
    """The category, the rule that decided it, and that rule in a planner's words (naming a
    cargo's item by ``item_names``, the items' descriptions)."""
    category, rule = decide(cargo_mass_kg=cargo_mass_kg, swl_kg=swl_kg, stable=stable, worse=worse,
                            safety_margin_deg=safety_margin_deg, checks=checks, contacts=contacts)
    reason = words.rule_reason(
        rule, cargo_mass_kg=cargo_mass_kg, swl_kg=swl_kg, d=design_bump_height_m, worse_side=worse_side,
        phi0_deg=worse.phi0_deg, phi2_deg=worse.phi2_deg, critical_height_m=critical_height_m,
        safety_margin_deg=safety_margin_deg, overloaded=tuple(c for c in checks if c.excess_kg > 0.0),
        touching=tuple(c for c in contacts if c.touches), item_names=item_names)
    return category, rule, reason


def decide(*, cargo_mass_kg: float, swl_kg: float, stable: bool, worse: SideResult, safety_margin_deg: float,
           checks: tuple[LoadCheck, ...] = (), contacts: tuple[Contact, ...] = ()) -> tuple[Category, Rule]:
    """The category and the rule alone (the envelope asks this many times)."""
    if cargo_mass_kg > swl_kg:
        return Category.UNSAFE, Rule.OVER_SWL
    if not stable or worse.phi0_deg >= 90.0:
        return Category.UNSAFE, Rule.UNSTABLE_AT_REST
    overloaded = [check for check in checks if check.excess_kg > 0.0]
    if overloaded:
        return Category.UNSAFE, (Rule.COUPLING_OVER_CAPACITY if overloaded[0].support == Support.COUPLING
                                 else Rule.RUNNING_GEAR_OVER_CAPACITY)
    if worse.rollover:
        return Category.UNSAFE, Rule.ROLLOVER_AT_DESIGN_BUMP
    if any(contact.touches for contact in contacts):
        return Category.CRITICAL, Rule.GROUND_CONTACT
    if 90.0 - worse.phi2_deg < safety_margin_deg:
        return Category.CRITICAL, Rule.TILT_MARGIN_BELOW_SAFETY_MARGIN
    return Category.SAFE, Rule.WITHIN_MARGINS


def route_rule(category: Category, towing: Towing, safety_margin_deg: float) -> tuple[Category, Rule] | None:
    """The category and rule the route makes it, None where the route does not make it worse."""
    if towing.rollover and category.rank < Category.UNSAFE.rank:
        return Category.UNSAFE, Rule.ROLLOVER_ON_ROUTE
    if (towing.tilt_margin_deg is not None and towing.tilt_margin_deg < safety_margin_deg
            and category.rank < Category.CRITICAL.rank):
        return Category.CRITICAL, Rule.TILT_MARGIN_BELOW_SAFETY_MARGIN_ON_ROUTE
    return None


def worst(*categories: Category) -> Category:
    return max(categories, key=lambda category: category.rank)
