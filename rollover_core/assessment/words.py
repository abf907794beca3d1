"""Every sentence of an assessment a person reads: the reason, the findings, the conditions,
the worst case within the CG tolerances, the route and the envelope.

The page, the report, the API's ``reason`` and the webhook all take their words from here,
so they say the same thing. Results read as a planner sees them: in roll from rest ("after a
5 cm drop under the right (pivot B) running gear the unit rolls 6.6° from rest; it would tip
at 12.3°; 5.7° are left (required 5.0°)"), not in the thesis' tilt ϕ2.
"""

from __future__ import annotations

import math

from ..conditions import Conditions
from .types import (
    Bound,
    Category,
    CgOffsets,
    Contact,
    ContactBody,
    Envelope,
    LoadCheck,
    Rule,
    Side,
    Support,
    Towing,
    WorseSide,
)

KMH_PER_M_PER_S = 3.6

SIDE_WORDS = {Side.LEFT: "left (pivot A)", Side.RIGHT: "right (pivot B)"}
SUPPORT_WORDS = {
    Support.RUNNING_GEAR_A: "left (A) running-gear set",
    Support.RUNNING_GEAR_B: "right (B) running-gear set",
    Support.COUPLING: "gooseneck coupling",
}


def tonnes(kg: float) -> str:
    return f"{kg / 1000.0:.1f} t"


def metres(value: float) -> str:
    return f"{value:.2f} m"


def centimetres(value_m: float) -> str:
    """A drop as a planner says it: "5 cm", "3.5 cm", "12.3 cm"."""
    text = f"{value_m * 100.0:.1f}".rstrip("0").rstrip(".")
    return f"{text} cm"


def _listed(parts: list[str]) -> str:
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def under_words(worse_side: WorseSide) -> str:
    """ "under the right (pivot B) running gear", "under either running gear"."""
    if worse_side == WorseSide.EITHER:
        return "under either running gear"
    return f"under the {SIDE_WORDS[Side(worse_side)]} running gear"


def critical_words(height_m: float | None) -> str:
    return "no drop up to 1 m tips it" if height_m is None else f"a drop of {centimetres(height_m)} would tip it"


def roll_words(d: float, worse_side: WorseSide, phi0_deg: float, phi2_deg: float) -> str:
    """ "after a 5 cm drop under the right (pivot B) running gear the unit rolls 6.6° from
    rest; it would tip at 12.3°" """
    return (f"after a {centimetres(d)} drop {under_words(worse_side)} the unit rolls {phi2_deg - phi0_deg:.1f}° "
            f"from rest; it would tip at {90.0 - phi0_deg:.1f}°")


def overload_words(check: LoadCheck) -> str:
    return (f"The {SUPPORT_WORDS[check.support]} carries {tonnes(check.load_kg)}, {tonnes(check.excess_kg)} "
            f"more than its capacity of {tonnes(check.capacity_kg)}.")


def item_words(index: int, item_names: tuple[str, ...]) -> str:
    """An item as a planner finds it on the form: "item 2 (yacht)" (``index`` from 0)."""
    name = item_names[index].strip() if index < len(item_names) else ""
    return f"item {index + 1} ({name})" if name else f"item {index + 1}"


def contact_words(contact: Contact, item_names: tuple[str, ...] = ()) -> str:
    """The edge that touches the ground, in a sentence; of a cargo of items (``item_names``
    their descriptions in order) the item whose edge it is: "… the lower right edge of item 2
    (yacht) touches the ground …"."""
    if contact.body == ContactBody.CARGO and contact.item is not None and item_names:
        edge = f"the lower {contact.side} edge of {item_words(contact.item, item_names)}"
    else:
        where = "the cargo's" if contact.body == ContactBody.CARGO else "the platform's"
        edge = f"{where} lower {contact.side} edge"
    tilt = "" if contact.touch_tilt_deg is None else f" at a tilt of {contact.touch_tilt_deg:.1f}°"
    rest = ("" if contact.clearance_at_rest_m is None
            else f", {-contact.clearance_at_rest_m:.3f} m into the ground at rest" if contact.clearance_at_rest_m < 0
            else "")
    return (f"With the ground dropping under the {SIDE_WORDS[contact.side]} running gear, {edge} touches the "
            f"ground{tilt} before the unit comes to rest{rest}.")


def rule_reason(rule: Rule, *, cargo_mass_kg: float, swl_kg: float, d: float, worse_side: WorseSide,
                phi0_deg: float, phi2_deg: float, critical_height_m: float | None, safety_margin_deg: float,
                overloaded: tuple[LoadCheck, ...] = (), touching: tuple[Contact, ...] = (),
                item_names: tuple[str, ...] = ()) -> str:
    """The reason of one of the bump's rules (:func:`rollover_core.assessment.rules.categorise`);
    ``item_names``: the descriptions of a cargo's items, in order (none for one box)."""
    if rule == Rule.OVER_SWL:
        return (f"The cargo weighs {tonnes(cargo_mass_kg)}, more than the trailer's safe working load of "
                f"{tonnes(swl_kg)}.")
    if rule == Rule.UNSTABLE_AT_REST:
        return ("The centre of gravity lies outside the triangle of the two running gears and the gooseneck: "
                "the unit tips over standing still on level ground.")
    if rule in (Rule.RUNNING_GEAR_OVER_CAPACITY, Rule.COUPLING_OVER_CAPACITY):
        return " ".join(overload_words(check) for check in overloaded)
    if rule == Rule.ROLLOVER_AT_DESIGN_BUMP:
        return (f"The unit rolls over after a {centimetres(d)} drop {under_words(worse_side)}; "
                f"{critical_words(critical_height_m)}.")
    if rule == Rule.GROUND_CONTACT:
        return (" ".join(contact_words(contact, item_names) for contact in touching)
                + " The cargo or the trailer would be damaged, and the drop model no longer holds once it "
                  "bears on the ground.")
    margin = 90.0 - phi2_deg
    rolled = roll_words(d, worse_side, phi0_deg, phi2_deg)
    rolled = rolled[0].upper() + rolled[1:]
    if rule == Rule.TILT_MARGIN_BELOW_SAFETY_MARGIN:
        return (f"{rolled}; only {margin:.1f}° are left, less than the required {safety_margin_deg:.1f}°; "
                f"{critical_words(critical_height_m)}.")
    return f"{rolled}; {margin:.1f}° are left (required {safety_margin_deg:.1f}°); {critical_words(critical_height_m)}."


def overhang_words(overhang, what: str = "the cargo") -> str:
    """ "The cargo overhangs the deck by 0.70 m on the left, 0.70 m on the right." ("" when it
    does not); ``what`` names the box, e.g. "item 2 (yacht)"."""
    parts = [f"{metres(value)} {where}" for value, where in (
        (overhang.left_m, "on the left"), (overhang.right_m, "on the right"),
        (overhang.rear_m, "at the rear"), (overhang.front_m, "at the front")) if value > 0.0]
    if not parts:
        return ""
    return what[0].upper() + what[1:] + " overhangs the deck by " + ", ".join(parts) + "."


def findings(cg_lateral_offset_m: float, overhang, contacts, checks, item_overhangs=(),
             item_names: tuple[str, ...] = ()) -> tuple[str, ...]:
    """What the approver should see about this cargo beyond the category, in words. Of a
    cargo of items, ``item_overhangs`` (each item's overhang, in order) and ``item_names``
    (their descriptions) name the item that overhangs or touches the ground."""
    found = []
    offset = cg_lateral_offset_m
    if offset != 0.0:
        found.append(f"CG {abs(offset):.2f} m {'right' if offset > 0 else 'left'} of the centreline.")
    if item_overhangs:
        found.extend(words for index, each in enumerate(item_overhangs)
                     if (words := overhang_words(each, item_words(index, item_names))))
    elif words := overhang_words(overhang):
        found.append(words)
    for contact in contacts:
        if contact.touches:
            found.append(contact_words(contact, item_names))
    for check in checks:
        if check.excess_kg > 0.0:
            found.append(overload_words(check))
    return tuple(found)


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
    return "with " + _listed(parts)


def uncertainty_words(offsets: CgOffsets) -> str:
    """The worst case's deviation as a planner reads it: "with the CG up to 0.20 m higher and
    0.05 m further right than declared" ("" when it is the declared cargo)."""
    dh, dl, da, dm = offsets.values
    parts = []
    if dh:
        parts.append(f"{abs(dh):.2f} m {'higher' if dh > 0 else 'lower'}")
    if dl:
        parts.append(f"{abs(dl):.2f} m further {'right' if dl > 0 else 'left'}")
    if da:
        parts.append(f"{abs(da):.2f} m further {'forward' if da > 0 else 'back'}")
    words = ""
    if parts:
        words = "with the CG up to " + _listed(parts) + " than declared"
    if dm:
        words += (" and " if words else "with ") + f"the cargo {abs(dm) * 100:.0f} % {'heavier' if dm > 0 else 'lighter'}"
    return words


def prefixed(words: str, reason: str) -> str:
    """ "With 2.0° heel: the unit rolls over …" """
    if not words:
        return reason
    return words[0].upper() + words[1:] + ": " + reason[0].lower() + reason[1:]


def route_reason(rule: Rule, route_words: str, towing: Towing, safety_margin_deg: float) -> str:
    """The reason of a rule decided on the site's route."""
    towed = f"Towed over the site's route ({route_words}) at {towing.speed_kmh:g} km/h the unit"
    if rule == Rule.ROLLOVER_ON_ROUTE:
        return (f"{towed} rolls over" + (f"; it rolls over from {towing.critical_speed_kmh:g} km/h"
                                         if towing.critical_speed_kmh is not None else "") + ".")
    return (f"{towed} comes within {towing.tilt_margin_deg:.1f}° of tipping: less than the required "
            f"{safety_margin_deg:.1f}°.")


ENVELOPE_QUANTITIES = ("max_heel_deg", "max_towing_speed_kmh", "max_wind_speed_ms")


def short_reason(rule: Rule, tilt_margin_deg: float | None, safety_margin_deg: float) -> str:
    """A critical rule in a few words, for the envelope: "3.4° are left after the drop,
    5.0° required", "an outer edge touches the ground after the drop"."""
    if rule == Rule.GROUND_CONTACT:
        return "an outer edge touches the ground after the drop"
    if rule == Rule.TILT_MARGIN_BELOW_SAFETY_MARGIN_ON_ROUTE:
        return f"less than the required {safety_margin_deg:.1f}° are left on the site's route"
    if rule == Rule.TILT_MARGIN_BELOW_SAFETY_MARGIN and tilt_margin_deg is not None:
        return f"{tilt_margin_deg:.1f}° are left after the drop, {safety_margin_deg:.1f}° required"
    return rule.value.replace("_", " ")


def envelope_words(envelope: Envelope, conditions: Conditions, category: Category, why: str,
                   already_on_level_ground: bool) -> str:
    """The envelope as a planner reads it, never contradicting the category.

    - safe: "stays safe up to 2.3° heel, 9 km/h on a 15 m turn, 18 m/s wind" ("+" where the
      search range ended first);
    - critical: "critical already on level ground (why); stays critical, not unsafe, up to
      …", or "critical at the site's conditions (why); …" where level ground is better;
    - unsafe: "unsafe already on level ground: why" (the rule's own words), or "unsafe at
      the site's conditions: why";
    - a value of 0: "not at any heel" (towing speed, wind).

    ``why``: the deciding rule's reason (unsafe) or :func:`short_reason` (critical);
    ``already_on_level_ground``: whether level, still ground gives the same category."""
    where = "already on level ground" if already_on_level_ground else "at the site's conditions"
    if category == Category.UNSAFE:
        return f"unsafe {where}: {_lowered(why)}"
    turn = (f"km/h on a {conditions.turn_radius_m:g} m turn" if conditions.turn_radius_m is not None
            else "km/h straight ahead")
    names = {"max_heel_deg": ("° heel", 1, "heel"), "max_towing_speed_kmh": (" " + turn, 0, "towing speed"),
             "max_wind_speed_ms": (" m/s wind", 0, "wind")}
    up_to, never = [], []
    for name in ENVELOPE_QUANTITIES:
        limit = getattr(envelope, name)
        unit_words, digits, quantity = names[name]
        if limit.value == 0.0 and limit.bounded_by == Bound.SAFE_LIMIT:
            never.append(quantity)
        else:
            more = "+" if limit.bounded_by == Bound.RANGE else ""
            up_to.append(f"{limit.value:.{digits}f}{more}{unit_words}")
    safe = category == Category.SAFE
    parts = []
    if up_to:
        parts.append(("stays safe" if safe else "stays critical, not unsafe,") + " up to " + ", ".join(up_to))
    if never:
        parts.append("not at any " + " / ".join(never))
    words = "; ".join(parts)
    if not safe:
        words = f"critical {where} ({_lowered(why).rstrip('.')}); {words}"
    return words


def _lowered(reason: str) -> str:
    return reason[:1].lower() + reason[1:] if reason else reason
