"""``assess(trailer, cargo, criteria, site)``: the one entry point, in the order it decides.

1. The declared cargo is evaluated at the site's conditions (:mod:`.evaluation`).
2. Within the CG tolerances the worst case is found and decides (:mod:`.worst_case`).
3. The route can only make it worse (:mod:`.route`, :func:`.rules.route_rule`).
4. The envelope, the words and the pictures' data complete the verdict.
"""

from __future__ import annotations

from ..conditions import LEVEL, resolved_for
from ..unit import Cargo, TrailerType, assemble_unit, cargo_overhang, check_cargo_fits
from . import rules, words
from .curves import assessed_conditions, pictures
from .envelope import decision_at, envelope
from .evaluation import Evaluation, evaluate, item_names
from .route import towing as towing_run
from .types import MODEL, Category, Criteria, Detail, Nominal, Rule, Site, Verdict
from .worst_case import worst_case, worst_case_inputs


def assess(trailer: TrailerType, cargo: Cargo, criteria: Criteria = Criteria(), site: Site = Site(),
           detail: Detail = Detail.PICTURES) -> Verdict:
    """Assess a trailer type carrying a cargo at a site.

    Parameters
    ----------
    trailer : TrailerType
    cargo : Cargo
    criteria : Criteria
        The design drop, the required tilt margin, the formulation and the Monte Carlo's
        sample count and seed.
    site : Site
        The operating conditions (heel, turn and wind push toward each side as it is
        assessed), the ± tolerances on the declared CG and mass (the worst case within
        them decides; the declared cargo's result is kept as ``nominal``) and the route
        the unit is towed over at the conditions' towing speed (rollover there is unsafe,
        a tilt margin below the required one critical).
    detail : Detail
        The pictures' data to compute: none, the curves and geometry (the default), or
        those and the multibody simulation's tilt curve (:data:`.curves.SIMULATION_SAMPLES`
        runs, some 125 ms).

    Raises
    ------
    InputError
        For invalid input or cargo that does not fit the trailer's deck.
    """
    if not isinstance(criteria, Criteria):
        raise TypeError("criteria must be a Criteria")
    if not isinstance(site, Site):
        raise TypeError("site must be a Site")
    detail = Detail(detail)
    d, margin, formulation = criteria.design_bump_height_m, criteria.safety_margin_deg, criteria.formulation
    conditions = site.conditions
    overhang = check_cargo_fits(trailer, cargo)
    unit = assemble_unit(trailer, cargo)
    resolved = resolved_for(conditions, trailer, cargo, unit)
    field = resolved.field_toward_b
    nominal = evaluate(trailer, cargo, unit, d, margin, formulation, field)
    deciding, deciding_trailer, deciding_cargo, deciding_unit = nominal, trailer, cargo, unit
    uncertainty = None
    if site.tolerances.any:
        uncertainty = worst_case(trailer, cargo, criteria, site.tolerances, field)
        if uncertainty.worst_offsets.any:
            deciding_trailer, deciding_cargo = worst_case_inputs(trailer, cargo, uncertainty.worst_offsets)
            deciding_unit = assemble_unit(deciding_trailer, deciding_cargo)
            deciding = evaluate(trailer, deciding_cargo, deciding_unit, d, margin, formulation, field)
    category, rule, reason = deciding.category, deciding.rule, deciding.reason
    towing = None
    if site.route is not None:
        towing = towing_run(unit, trailer, site.route, conditions, field)
        worse = rules.route_rule(category, towing, margin)
        if worse is not None:
            category, rule = worse
            reason = words.route_reason(rule, site.route.words(), towing, margin)
    bare_reason = reason
    if rule == deciding.rule:
        # The bump's own rule decided: say under which conditions and which CG.
        worst_words = words.uncertainty_words(uncertainty.worst_offsets) if deciding is not nominal else ""
        reason = words.prefixed(" and ".join(w for w in (words.conditions_words(conditions), worst_words) if w),
                                reason)
    found = envelope(trailer, cargo, unit, conditions, criteria, target=category, tolerances=site.tolerances,
                     deciding=(deciding_cargo, deciding_unit), towing=towing)
    why, already = _why(category, rule, bare_reason, deciding.tilt_margin_deg, margin)
    if not resolved.is_level and category != Category.SAFE:
        # Whether level, still ground is already as bad, and why there.
        level_field = resolved_for(LEVEL, trailer, deciding_cargo, deciding_unit).field_toward_b
        level, level_rule, level_margin = decision_at(trailer, deciding_cargo, deciding_unit, level_field, d, margin,
                                                      formulation, exact_rule=True)
        already = level == category
        if already and category == Category.UNSAFE:
            why = evaluate(trailer, deciding_cargo, deciding_unit, d, margin, formulation, level_field).reason
        elif already:
            why = words.short_reason(level_rule, level_margin, margin)
    worse = deciding.worse
    return Verdict(
        category=category,
        rule=rule,
        reason=reason,
        phi0_deg=worse.phi0_deg,
        phi1_deg=worse.phi1_deg,
        phi2_deg=worse.phi2_deg,
        roll_from_rest_deg=worse.phi2_deg - worse.phi0_deg,
        roll_to_tip_deg=90.0 - worse.phi0_deg,
        rollover=worse.rollover,
        tilt_margin_deg=deciding.tilt_margin_deg,
        critical_bump_height_m=deciding.critical_height,
        bump_margin_m=None if deciding.critical_height is None else deciding.critical_height - d,
        worse_side=deciding.worse_side,
        sides=deciding.sides,
        statics=deciding.statics,
        model=MODEL,
        formulation=formulation,
        design_bump_height_m=d,
        safety_margin_deg=margin,
        swl_kg=trailer.swl_kg,
        total_mass_kg=trailer.tare_mass_kg + deciding_cargo.mass_kg,
        overhang=overhang,
        ground_contact=deciding.contacts,
        load_checks=deciding.checks,
        findings=words.findings(cargo.cg_lateral_offset_m, overhang, deciding.contacts, deciding.checks,
                                item_overhangs=_item_overhangs(trailer, cargo),
                                item_names=item_names(cargo)),
        conditions=assessed_conditions(conditions, resolved),
        envelope=found,
        envelope_words=words.envelope_words(found, conditions, category, why, already),
        criteria=criteria,
        pictures=None if detail == Detail.VERDICT else pictures(
            trailer, cargo, unit, conditions, resolved, criteria, drawn_trailer=deciding_trailer,
            drawn_cargo=deciding_cargo, uncertainty=uncertainty, worse_side=deciding.worse_side,
            critical_bump_height_m=deciding.critical_height, simulate=detail == Detail.SIMULATED),
        uncertainty=uncertainty,
        nominal=None if deciding is nominal else _nominal(nominal, d),
        towing=towing,
    )


def _item_overhangs(trailer: TrailerType, cargo: Cargo) -> tuple:
    """Each item's own overhang beyond the deck, for the words that name it; none for one box."""
    if cargo.items is None:
        return ()
    return tuple(cargo_overhang(trailer, Cargo.of_items([item])) for item in cargo.items)


def _nominal(nominal: Evaluation, d: float) -> Nominal:
    worse = nominal.worse
    return Nominal(
        category=nominal.category,
        rule=nominal.rule,
        reason=nominal.reason,
        phi2_deg=worse.phi2_deg,
        rollover=worse.rollover,
        tilt_margin_deg=nominal.tilt_margin_deg,
        critical_bump_height_m=nominal.critical_height,
        bump_margin_m=None if nominal.critical_height is None else nominal.critical_height - d,
        worse_side=nominal.worse_side,
    )


def _why(category: Category, rule: Rule, reason: str, tilt_margin_deg: float | None,
         safety_margin_deg: float) -> tuple[str, bool]:
    """The cause the envelope's words give for the site's category (the rule's reason when
    unsafe, a short one otherwise), as on level ground: the caller asks level ground where
    the site is not level."""
    if category == Category.UNSAFE:
        return reason, True
    return words.short_reason(rule, tilt_margin_deg, safety_margin_deg), True
