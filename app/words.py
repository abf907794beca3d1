"""Every sentence the service's pages and reports say of their own, in one place.

What an assessment found is said by the physics core's words (the reason, the findings,
the envelope); this module holds the rest: the names of categories and statuses, the
advice, the notes on the method, the rules an approval assumes, the captions of the
pictures and the page's messages. Templates take their sentences from here.
"""

from __future__ import annotations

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



SAVED = "Saved. The assessment is pending until an approver approves or rejects it."


def decided(decision: str) -> str:
    return f"Assessment {decision}. It can no longer be changed."


REPORT_WORDS = {
    "findings_overleaf": "The findings are listed on page 2.",
    "pending": "PENDING — not yet approved. This document is not a loading approval until an approver has signed it off.",
    "rejected": "REJECTED — this unit must not be loaded as assessed.",
}


def pictures_redrawn(version: str) -> str:
    """The note on an assessment stored before its pictures' data was kept."""
    return (f"Pictures redrawn by version {version}: this assessment was stored before its pictures' data "
            "was kept with it, so they were drawn once from its inputs by that version and kept since.")
