"""Issue 25 row 10: a report takes its render slot, or answers 503 at once, before any of its
work (the context with its simulated curve) is done: for the PDF and for the HTML report."""

from __future__ import annotations

import pytest

from app.pages import assessment_pages
from app.services import reports as report_service

from .conftest import make_page_settings
from .helpers import saved_assessment_id


@pytest.fixture
def page_settings(database_url):
    return make_page_settings(database_url, pdf_renders=1, pdf_render_queue=0)


@pytest.mark.parametrize("report", ["report", "report.pdf"])
def test_a_busy_render_slot_answers_503_before_building_the_report(page_app, planner_client, monkeypatch, report):
    assessment_id = saved_assessment_id(planner_client)
    built = []
    real_context = assessment_pages.report_context
    # The page builds the HTML report, the report service the PDF.
    for module in (assessment_pages, report_service):
        monkeypatch.setattr(module, "report_context",
                            lambda *args, **kwargs: built.append(1) or real_context(*args, **kwargs))
    with page_app.state.pdf_renders.slot():  # a render in progress
        response = planner_client.get(f"/assessments/{assessment_id}/{report}")
    assert response.status_code == 503
    assert response.headers["retry-after"] == "10"
    assert built == []
    # With the slot free the report is built and served.
    assert planner_client.get(f"/assessments/{assessment_id}/{report}").status_code == 200
    assert built == [1]
