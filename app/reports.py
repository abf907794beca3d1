"""The loading-approval report: what it shows of a stored assessment, as HTML and as PDF.

Everything printed comes from the assessment's own snapshot (inputs as they were, the
verdict as computed then, the software version then), so a later catalogue edit or a
later release of the physics changes nothing. The pictures are drawn from the stored
verdict's data, once per software version, and kept (app.services.renderings).
"""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from typing import Any

from app.words import CATEGORY_RULES, FORMULATION_NOTES, MODEL_NOTES, handling_rules
from app.inertia import LEGACY_INERTIA_ORDER
from app.metrics import pdf_render_timer
from app.pictures import assessment_pictures
from app.services.physics_inputs import core_cargo, core_inertia_of, core_trailer

class RenderQueueFull(Exception):
    """Every render slot is busy and the queue for them is full."""


class RenderGate:
    """At most ``concurrent`` report renders (PDF or HTML) at once in this process, and
    ``queued`` waiting. The slot is taken before the report's context is built.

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


def named_inertia(snapshot: dict[str, Any]) -> dict[str, float] | None:
    """The snapshot's measured inertia by axis (roll, pitch, yaw) [kg·m²]; None for a uniform box."""
    inertia = core_inertia_of(snapshot)
    if inertia is None:
        return None
    return {name.removeprefix("inertia_").removesuffix("_kgm2"): value
            for name, value in zip(LEGACY_INERTIA_ORDER, inertia)}


@dataclass(frozen=True)
class StoredPictures:
    """An assessment's pictures as drawn once and kept, and, for one stored before its
    pictures' data was, the software version that redrew them."""

    pictures: dict[str, str]
    has_simulation: bool = False
    redrawn_by: str | None = None

    def get(self, name: str, default=None):
        return self.pictures.get(name, default)

    def __getattr__(self, name: str) -> str:
        try:
            return self.pictures[name]
        except KeyError:
            raise AttributeError(name) from None

    def __contains__(self, name: str) -> bool:
        return name in self.pictures


def verdict_pictures(verdict, *, for_print: bool = False) -> StoredPictures:
    """The pictures of a verdict that has its pictures' data (the live preview's)."""
    return StoredPictures(assessment_pictures(verdict, for_print=for_print),
                          has_simulation=verdict.pictures.simulated_curve is not None)


def stored_pictures(session, record, *, for_print: bool = False) -> StoredPictures:
    """The pictures of a stored assessment: drawn from its stored verdict at most once per
    software version and kept. One stored before its pictures' data was is redrawn from
    its inputs once (the redrawn verdict is kept too) and says so."""
    from app.services import assessments as assessment_service
    from app.services import renderings

    version = assessment_service.software_version()

    def draw() -> bytes:
        verdict, redrawn_by = assessment_service.verdict_for_pictures(session, record)
        return json.dumps({"pictures": assessment_pictures(verdict, for_print=for_print),
                           "has_simulation": verdict.pictures.simulated_curve is not None,
                           "redrawn_by": redrawn_by}).encode()

    # A decision adds the simulated curve to the verdict: the pictures are kept per state.
    kind = f"pictures-{'print' if for_print else 'screen'}-{record.status}"
    stored = json.loads(renderings.drawn_once(session, record.id, version, kind, "application/json", draw))
    return StoredPictures(stored["pictures"], stored["has_simulation"], stored["redrawn_by"])


@dataclass(frozen=True)
class AssessmentView:
    """A stored assessment as the detail page and the report show it."""

    record: Any
    trailer: Values
    cargo: Values
    result: Values
    pictures: StoredPictures
    inertia: dict[str, float] | None
    created_by_name: str
    decided_by_name: str | None

    @property
    def decided(self) -> bool:
        return self.record.status != "pending"


def assessment_view(session, record, *, for_print: bool = False) -> AssessmentView:
    inputs = record.inputs
    results = record.results
    return AssessmentView(
        record=record,
        trailer=Values(inputs["trailer_type"]),
        cargo=Values(inputs["cargo"]),
        result=Values(results),
        pictures=stored_pictures(session, record, for_print=for_print),
        inertia=named_inertia(inputs["cargo"]),
        created_by_name=actor_name(record.created_by),
        decided_by_name=actor_name(record.decided_by) if record.decided_by else None,
    )


def condition_words(inputs: dict[str, Any], results: dict[str, Any]) -> tuple[str, str]:
    """The envelope and the worst case within the CG tolerances in words, "" where the
    assessment has none (stored before they existed)."""
    from rollover_core.assessment import CgOffsets
    from rollover_core.assessment.words import uncertainty_words

    # The envelope's words are the verdict's own, stored with it.
    envelope = (results.get("envelope_words") or "") if results.get("envelope") and results.get("conditions") else ""
    worst = ""
    uncertainty = results.get("uncertainty")
    if uncertainty:
        worst = uncertainty_words(CgOffsets(**uncertainty["worst_offsets"]))
    return envelope, worst


COMMENT_ON_PAGE_ONE = (1500, 12)
"""At most this many characters and lines of the decision's comment on page 1 [-]; the
rest follows on page 2. Page 1 is what is signed, and the comment may be 4,000 characters."""
REASON_ON_PAGE_ONE = (700, 4)
"""The same for the verdict's reason: the words module's longest stay under 700 characters."""


@dataclass(frozen=True)
class PageOneText:
    """A text as page 1 prints it: its head, and the rest that follows on page 2 ("" when
    it all fits)."""

    head: str
    rest: str = ""


def page_one_text(text: str | None, bound: tuple[int, int]) -> PageOneText:
    """Cut ``text`` after ``bound`` = (characters, lines) at the last space before, so that
    its head fits page 1 however long it is."""
    text = (text or "").strip()
    characters, lines = bound
    breaks = [index for index, character in enumerate(text) if character == "\n"]
    cut = min(len(text), characters, breaks[lines - 1] if len(breaks) >= lines else len(text))
    if cut == len(text):
        return PageOneText(text)
    space = max(text.rfind(" ", 0, cut + 1), text.rfind("\n", 0, cut + 1))
    if space > cut // 2:
        cut = space
    return PageOneText(text[:cut].rstrip(), text[cut:].strip())


def report_context(session, record, *, for_pdf: bool) -> dict[str, Any]:
    view = assessment_view(session, record, for_print=True)
    envelope, worst = condition_words(record.inputs, record.results)
    return {
        "comment_on_page_one": page_one_text(record.decision_comment, COMMENT_ON_PAGE_ONE),
        "reason_on_page_one": page_one_text(record.results.get("reason"), REASON_ON_PAGE_ONE),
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
