"""The loading-approval report: what it shows of a stored assessment, as HTML and as PDF.

Everything printed comes from the assessment's own snapshot (inputs as they were, results
as computed then, the software version then), so a later catalogue edit changes nothing.
The pictures are drawn from that snapshot too.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from typing import Any

from rollover_core.unit import Cargo as CoreCargo
from rollover_core.unit import TrailerType as CoreTrailerType

from app.metrics import pdf_render_timer
from app.pictures import assessment_pictures
from app.services.physics_inputs import TRAILER_FIGURE_FIELDS, core_cargo_of

# The operators' own handling rules (docs/design.md), printed on every approval.
HANDLING_RULES = (
    "Drive at walking pace (about 5 km/h).",
    "Meet ramps, edges and rails straight on.",
)
# A note while the cargo's CG is on the centreline; an offset is a finding instead.
CENTRELINE_RULE = "Keep the cargo's transverse centre of gravity on the centreline."


def handling_rules(cargo: dict[str, Any], results: dict[str, Any]) -> tuple[str, ...]:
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


class RenderQueueFull(Exception):
    """Every render slot is busy and the queue for them is full."""


class RenderGate:
    """At most ``concurrent`` PDF renders at once in this process, and ``queued`` waiting.

    A render takes seconds of CPU in Python; unbounded, eight at once slowed every other
    request. The bound is per server process: with several worker processes, the machine
    renders at most workers × concurrent at once.
    """

    RETRY_AFTER_S = 10

    def __init__(self, *, concurrent: int, queued: int) -> None:
        self._slots = threading.Semaphore(concurrent)
        self._admitted = threading.Semaphore(concurrent + queued)

    @contextmanager
    def slot(self) -> Iterator[None]:
        """Wait for a render slot; RenderQueueFull at once if the queue is full."""
        if not self._admitted.acquire(blocking=False):
            raise RenderQueueFull()
        try:
            with self._slots:
                yield
        finally:
            self._admitted.release()


class Values(dict):
    """A dict whose keys read as attributes, nested dicts included (for templates and pictures)."""

    def __getattr__(self, name: str) -> Any:
        try:
            value = self[name]
        except KeyError:
            raise AttributeError(name) from None
        return Values(value) if isinstance(value, dict) and not isinstance(value, Values) else value


def actor_name(label: str | None) -> str:
    """'user:alice' → 'alice'; 'api-key:booking' → 'booking (API key)'."""
    if not label:
        return "—"
    kind, _, name = label.partition(":")
    if kind == "user":
        return name
    if kind == "api-key":
        return f"{name} (API key)"
    return name or label


def core_trailer(snapshot: dict[str, Any]) -> CoreTrailerType:
    # Snapshots from before a figure existed lack it; the core's default is what held then.
    return CoreTrailerType(name=snapshot["name"], **{f: snapshot[f] for f in TRAILER_FIGURE_FIELDS if f in snapshot})


def core_cargo(snapshot: dict[str, Any]) -> CoreCargo:
    return core_cargo_of(snapshot)


def pictures_for(inputs: dict[str, Any], results: dict[str, Any], *, for_print: bool = False,
                 simulate: bool = False) -> dict[str, Any]:
    """The three pictures of an assessment from its inputs snapshot and stored results,
    and ``has_simulation``: whether the tilt curve carries the simulation's."""
    pictures: dict[str, Any] = dict(
        assessment_pictures(
            core_trailer(inputs["trailer_type"]),
            core_cargo(inputs["cargo"]),
            Values(results),
            formulation=inputs.get("formulation", results.get("formulation", "exact")),
            simulate=simulate,
            for_print=for_print,
        )
    )
    pictures["has_simulation"] = simulate
    return pictures


@dataclass(frozen=True)
class AssessmentView:
    """A stored assessment as the detail page and the report show it."""

    record: Any
    trailer: Values
    cargo: Values
    result: Values
    pictures: dict[str, Any]
    created_by_name: str
    decided_by_name: str | None

    @property
    def decided(self) -> bool:
        return self.record.status != "pending"


def assessment_view(record, *, for_print: bool = False) -> AssessmentView:
    inputs = record.inputs
    results = record.results
    return AssessmentView(
        record=record,
        trailer=Values(inputs["trailer_type"]),
        cargo=Values(inputs["cargo"]),
        result=Values(results),
        pictures=pictures_for(inputs, results, for_print=for_print, simulate=True),
        created_by_name=actor_name(record.created_by),
        decided_by_name=actor_name(record.decided_by) if record.decided_by else None,
    )


def condition_words(inputs: dict[str, Any], results: dict[str, Any]) -> tuple[str, str]:
    """The envelope and the worst case within the CG tolerances in words, "" where the
    assessment has none (stored before they existed)."""
    from rollover_core.assessment import conditions_from_record, envelope_words, uncertainty_words

    envelope = ""
    if results.get("envelope") and results.get("conditions"):
        envelope = envelope_words(results["envelope"], conditions_from_record(results["conditions"]))
    worst = ""
    uncertainty = results.get("uncertainty")
    if uncertainty:
        worst = uncertainty_words(uncertainty["worst_offsets"], core_cargo(inputs["cargo"]))
    return envelope, worst


def report_context(record, *, for_pdf: bool) -> dict[str, Any]:
    view = assessment_view(record, for_print=True)
    envelope, worst = condition_words(record.inputs, record.results)
    return {
        "view": view,
        "record": record,
        "trailer": view.trailer,
        "cargo": view.cargo,
        "result": view.result,
        "pictures": view.pictures,
        "handling_rules": handling_rules(record.inputs["cargo"], record.results),
        "category_rules": CATEGORY_RULES,
        "model_note": MODEL_NOTES.get(record.model, record.model),
        "formulation_note": FORMULATION_NOTES.get(record.formulation, record.formulation),
        "envelope_words": envelope,
        "worst_case_words": worst,
        "printed_at": datetime.now(timezone.utc),
        "for_pdf": for_pdf,
    }


def report_pdf(html: str) -> bytes:
    """Render the report's HTML to an A4 PDF with WeasyPrint.

    The HTML is self-contained (inline CSS and SVG), so no base URL is given and nothing
    is fetched while rendering.
    """
    from weasyprint import HTML

    with pdf_render_timer():
        return HTML(string=html, base_url=None, url_fetcher=_refuse_fetch).write_pdf()


def _refuse_fetch(url: str, *args, **kwargs):
    # The report embeds everything it shows; any URL in it would be unexpected input.
    raise ValueError(f"the report fetches no external resources ({url!r})")


def report_filename(record) -> str:
    return f"loading-approval-{record.id}.pdf"
