"""The report of a stored assessment as the pages and the API serve it: the HTML page,
and the PDF, drawn once per software version and state and then served as stored.

Here, not in app.pages, so that the API serves the same report without importing the pages.
"""

from __future__ import annotations

from sqlalchemy.orm import Session
from starlette.requests import Request

from app.reports import report_context, report_pdf
from app.services import assessments as assessment_service
from app.services import renderings
from app.templating import environment, page_context

REPORT_TEMPLATE = "report/report.html"


def report_html_of(request: Request, db: Session, user, record) -> str:
    """The report page of a stored assessment; the render slot is taken before any of it
    is built (RenderQueueFull when none is free)."""
    with request.app.state.pdf_renders.slot():
        return environment.get_template(REPORT_TEMPLATE).render(
            page_context(request, user, **report_context(db, record, for_pdf=False))
        )


def report_pdf_of(request: Request, db: Session, user, record) -> bytes:
    """The report PDF of a stored assessment: drawn once per software version and state
    (pending, approved, rejected), then served as stored; the render slot is taken before
    the report is built, RenderQueueFull when none is free."""
    def draw() -> bytes:
        with request.app.state.pdf_renders.slot():
            html = environment.get_template(REPORT_TEMPLATE).render(
                page_context(request, user, **report_context(db, record, for_pdf=True))
            )
            return report_pdf(html)

    return renderings.drawn_once(db, record.id, assessment_service.software_version(),
                                 f"report-pdf-{record.status}", "application/pdf", draw)
