"""Every sentence the service's pages and reports say of their own, in one place.

What an assessment found is said by the physics core's words (the reason, the findings,
the envelope); this module holds the rest: the names of categories and statuses, the
advice, the notes on the method, the rules an approval assumes, the captions of the
pictures and the page's messages. Templates take their sentences from here.
"""

from __future__ import annotations

from markupsafe import Markup, escape

CATEGORY_WORDS = {
    "safe": "Safe",
    "critical": "Critical",
    "unsafe": "Unsafe",
}
CATEGORY_ADVICE = {
    "safe": "May be loaded as planned.",
    "critical": "Close to the limit: only with the approver's explicit consent and extra care.",
    "unsafe": "Do not load this unit as planned.",
}
STATUS_WORDS = {"pending": "Pending approval", "approved": "Approved", "rejected": "Rejected"}
ROLE_WORDS = {"planner": "Planner", "approver": "Approver", "admin": "Admin"}
SIDE_WORDS = {"left": "left (drop under A)", "right": "right (drop under B)"}


# The operators' own handling rules (docs/design.md), printed on every approval.
HANDLING_RULES = (
    "Drive at walking pace (about 5 km/h).",
    "Meet ramps, edges and rails straight on.",
)
# A note while the cargo's CG is on the centreline; an offset is a finding instead.
CENTRELINE_RULE = "Keep the cargo's transverse centre of gravity on the centreline."




def handling_rules(cargo: dict, results: dict) -> tuple[str, ...]:
    """The handling rules this approval assumes, for the cargo as assessed. (Assessments
    made before findings existed keep the rule.)"""
    if cargo.get("cg_lateral_offset_m", 0.0) == 0.0 or "findings" not in results:
        return HANDLING_RULES + (CENTRELINE_RULE,)
    return HANDLING_RULES


FORMULATION_NOTES = {
    "impulse": (
        "The landing keeps the unit's angular momentum about the new tipping axis, as a rigid "
        "body does (the default)."
    ),
    "exact": (
        "The thesis' energy heuristic (eq. 17), with perpendicular distances: it keeps more "
        "energy through the landing than a rigid body can."
    ),
    "thesis": (
        "Energy terms use the full lengths |r_AG| and |r_AB| as printed in the thesis, "
        "to reproduce its published curves."
    ),
}

MODEL_NOTES = {
    "3d-analytic": (
        "Three-dimensional analytic bump model (Huss, KTH 2013, sec. 2.8): the ground drops "
        "by the design drop height under one running-gear set; the unit turns about the axis "
        "through the other pivot and the coupling, hits the ground, and turns on about the "
        "new axis until its kinetic energy is spent. ϕ2 is the tilt at that turning point; "
        "90° means the centre of gravity is over the tipping axis and the unit rolls over. "
        "Both sides are evaluated and the worse one decides."
    ),
}

CATEGORY_RULES = (
    "Unsafe: rollover at the design drop, unstable at rest, over the SWL, or a running-gear set or "
    "the coupling over its capacity.",
    "Critical: cargo or platform touches the ground before the unit comes to rest, or the tilt "
    "margin 90° − ϕ2 is below the safety margin.",
    "Safe: otherwise.",
)


# The decision rules are the service's; these say to a person why the Approve button is missing.
WHY_NOT_APPROVE = {
    "role": "Waiting for an approver. Planners cannot approve or reject assessments.",
    "own": "You created this assessment, so another approver must approve or reject it.",
    "unsafe": "This assessment is unsafe, so it cannot be approved. Reject it, and assess the cargo "
              "on another trailer type or under other conditions (a lower or centred centre of "
              "gravity, or a site with a lower design drop).",
}



# The envelope picture's limit line, by the verdict's category (an unsafe one has none).
ENVELOPE_LIMIT_LABELS = {"safe": "safe up to", "critical": "not unsafe up to"}

ADMINS_ONLY = "Admins only"
NOT_FOUND = "Not found"
TRAILER_CATALOGUE_KEPT_BY_ADMINS = ("The trailer catalogue is kept by admins. Ask an admin to add or correct a "
                                    "trailer type.")
SITES_KEPT_BY_ADMINS = "Site profiles are kept by admins. Ask an admin to add or correct a site."
WEBHOOKS_KEPT_BY_ADMINS = "Webhook endpoints are kept by admins."

SAVED = "Saved. The assessment is pending until an approver approves or rejects it."


def decided(decision: str) -> str:
    return f"Assessment {decision}. It can no longer be changed."


REPORT_WORDS = {
    "findings_overleaf": "The findings are listed on page 2.",
    "continued_on_page": "continued on page",
    "continued_below": "continued below",
    "continued": "{heading}, continued",
    "pending": "PENDING — not yet approved. This document is not a loading approval until an approver has signed it off.",
    "rejected": "REJECTED — this unit must not be loaded as assessed.",
}


def pictures_redrawn(version: str) -> str:
    """The note on an assessment stored before its pictures' data was kept."""
    return (f"Pictures redrawn by version {version}: this assessment was stored before its pictures' data "
            "was kept with it, so they were drawn once from its inputs by that version and kept since.")


CAPTIONS = {
    "rear_view": 'Rear view, looking forward: at rest (dashed) and tilted to ϕ2 at the design drop on the worse side. The red dashed line is the 90° line through the tipping axis.',
    "plan_view": 'Plan view: the support triangle of pivots A, B and the coupling C, with the centre of gravity G of trailer platform and cargo. The unit tips about A–C or B–C.',
    "tilt_curve": "Tilt after the drop ϕ2 against the drop height for a drop under either side, with the design drop, up to and past the critical drop height.",
    "simulated": "Dotted: the multibody simulation (sec. 2.9 of the thesis) on the trailer's own tyre stiffness and damping, drop on the worse side.",
    "simulated_when_decided": "The multibody simulation's curve is added to the record when the assessment is approved or rejected.",
    "simulated_when_saved": "The multibody simulation's curve is added to the record when the saved assessment is approved or rejected.",
    "envelope": "Envelope: ϕ2 at the design drop against heel, the other conditions at the site's values; dashed: the site's value, red: the safe limit.",
    "envelope_with_speed": "Envelope: ϕ2 at the design drop against heel and against towing speed on the turn, the other conditions at the site's values; dashed: the site's value, red: the safe limit.",
    "phi2_histogram": 'ϕ2 at the design drop over the Monte Carlo samples of the CG and mass within their tolerances, with the required margin, the declared cargo and the worst corner marked.',
    "towing_speeds": "Largest tilt of the multibody simulation towed over the site's route, against towing speed, with the site's speed and the critical speed.",
    "towing_run": "Simulated tilt against time over the site's route at the site's towing speed.",
}
"""The pictures' captions, the same on the pages and in the report."""


# The report's notes on the method.
SAFETY_MARGIN_NOTE = ("The safety margin covers that on soft, lightly damped tyres a dynamic simulation can tilt "
                      "the unit up to about 5° more than this analytic model.")
VALIDATION_NOTE = ("The model is validated against MuJoCo 4.2, an independent multibody engine, "
                   "see docs/validation.md of the software.")


def conditions_note(drag_coefficient: float) -> Markup:
    return Markup(
        "are quasi-static: heel, slope, the turn's v²/R and the wind act as one effective field in the unit's "
        "frame; heights and the tilt are measured along it, the drop stays geometric, and heel, turn and wind "
        "push toward each side as it is assessed. The wind is an equivalent lateral acceleration "
        "F<sub>w</sub> h<sub>P</sub> / (m h<sub>G</sub>), F<sub>w</sub> = ½ ρ v² C<sub>d</sub> A, with "
        "C<sub>d</sub> = {}."
    ).format(escape(f"{drag_coefficient:.2f}"))


def uncertainty_note(samples: int, seed: int) -> str:
    return (f"the worst of the tolerance box's corners and axis points decides; the probabilities come from "
            f"{samples} samples (seed {seed}), each variable normal with its tolerance as 2σ, truncated at 3σ.")


def towing_note(slowest_kmh: float, fastest_kmh: float, roll_period_s: float) -> str:
    return (f"the multibody simulation towed over the site's route on the trailer's own tyres, at the site's "
            f"speed and over {slowest_kmh:.0f}–{fastest_kmh:.0f}\u00a0km/h for the critical speed; roll period "
            f"{roll_period_s:.2f}\u00a0s.")
