"""The loading-approval report: its A4 HTML and the WeasyPrint PDF."""

from __future__ import annotations

from pathlib import Path

import pypdfium2
import pytest
from PIL import Image

from .helpers import saved_assessment_id

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
SCRIPT = "<script>alert('x')</script>"


@pytest.fixture
def approved_id(planner_client, approver_client) -> int:
    assessment_id = saved_assessment_id(planner_client)
    approver_client.get(f"/assessments/{assessment_id}")
    response = approver_client.post_form(
        f"/assessments/{assessment_id}/approve", {"comment": "Lashing as per plan L-7."}
    )
    assert response.status_code == 303
    return assessment_id


def test_report_has_every_part_of_the_approval(planner_client, approved_id):
    response = planner_client.get(f"/assessments/{approved_id}/report")
    assert response.status_code == 200
    html = response.text
    for text in (
        f"Assessment #{approved_id}", "Status: <strong>Approved</strong>", "Category: <strong>Safe</strong>",
        "Houcon RR-GC-40ft/120t", "catalogue version 1", "representative",  # trailer and its source
        "Diesel generator set", "BK-2001", "entered by pia",  # cargo and its source
        "Design drop height d", "Required safety margin",
        "Tilt margin 90° − ϕ2", "Critical drop", "Static rollover threshold",
        "Method notes", "3d-analytic", "Formulation “impulse”", "Software version 0.1.0",
        "Drive at walking pace (about 5 km/h).", "Meet ramps, edges and rails straight on.",
        "Keep the cargo&#39;s transverse centre of gravity on the centreline.",
        "Prepared by", "Approved by anna", "Lashing as per plan L-7.", "date and signature",
    ):
        assert text in html, text
    # Level, still ground: the rear and plan views and the tilt curve.
    assert html.count("<svg") == 3


def test_report_names_the_conditions_and_the_envelope(planner_client, approved_id):
    html = planner_client.get(f"/assessments/{approved_id}/report").text
    for text in ("Heel (toward either side)", "Slope (+ front higher)", "Turn radius / speed",
                 "<strong>Envelope:</strong> stays safe up to", "Operating conditions</strong> are quasi-static",
                 "C<sub>d</sub> = 1.20"):
        assert text in html, text


def test_report_names_the_site_version_and_the_conditions_entered_for_the_assessment(planner_client):
    assessment_id = saved_assessment_id(planner_client, site_id="2", wind_speed_ms="8")
    html = planner_client.get(f"/assessments/{assessment_id}/report").text
    signing = html[html.index("<h2>Site and conditions</h2>"):html.index("<strong>Handling rules</strong>")]
    assert "<strong>Stern ramp, loading</strong>" in signing
    assert "site profile version 1; wind speed ms entered for this assessment)" in signing
    assert "8.0\xa0m/s" in signing
    conditions = html[html.index("<h2>Operating conditions</h2>"):html.index("<h2>Pictures</h2>")]
    assert "Site figures: representative" in conditions
    assert "8.0\xa0m/s / 1.20" in conditions


def test_an_assessment_stored_before_conditions_has_no_condition_words():
    from app.reports import condition_words

    assert condition_words({"cargo": {}}, {"phi2_deg": 80.0}) == ("", "")


def test_report_prints_on_a4(planner_client, approved_id):
    html = planner_client.get(f"/assessments/{approved_id}/report").text
    assert "size: A4" in html
    assert "@media print" in html
    assert 'href="/assessments/%d/report.pdf"' % approved_id in html


def test_a_pending_report_says_it_is_no_approval_yet(planner_client):
    assessment_id = saved_assessment_id(planner_client)
    html = planner_client.get(f"/assessments/{assessment_id}/report").text
    assert "PENDING — not yet approved" in html
    assert "Status: <strong>Pending approval</strong>" in html


def test_report_keeps_the_decision_names_and_times(planner_client, approved_id, db):
    from app.models import Assessment
    from app.pages.rendering import timestamp

    stored = db.get(Assessment, approved_id)
    html = planner_client.get(f"/assessments/{approved_id}/report").text
    assert timestamp(stored.created_at) in html
    assert timestamp(stored.decided_at) in html


def test_report_escapes_markup(planner_client):
    assessment_id = saved_assessment_id(planner_client, description=SCRIPT)
    html = planner_client.get(f"/assessments/{assessment_id}/report").text
    assert SCRIPT not in html
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;" in html


def _pdf(client, assessment_id: int) -> bytes:
    response = client.get(f"/assessments/{assessment_id}/report.pdf")
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/pdf"
    assert response.headers["content-disposition"] == f'attachment; filename="loading-approval-{assessment_id}.pdf"'
    assert response.content.startswith(b"%PDF-")
    return response.content


def test_pdf_first_page_is_a_printed_a4_page_not_a_blank_one(planner_client, approved_id):
    document = pypdfium2.PdfDocument(_pdf(planner_client, approved_id))
    # The operating conditions and the envelope take a page of their own.
    assert 1 <= len(document) <= 4
    page = document[0]
    width_pt, height_pt = page.get_size()
    assert (round(width_pt), round(height_pt)) == (595, 842)  # A4 in points
    rendered = page.render(scale=1.5).to_pil()
    ARTIFACTS.mkdir(exist_ok=True)
    rendered.save(ARTIFACTS / "report-page-1.png")
    image = rendered.convert("L")
    pixels = image.getdata()
    ink = sum(1 for value in pixels if value < 200) / len(pixels)
    assert ink > 0.04, f"only {ink:.1%} of the first page is printed"
    text = page.get_textpage().get_text_range()
    assert f"Assessment #{approved_id}" in text
    assert "SAFE" in text.upper() and "Approved by anna" in text


def test_pdf_carries_the_pictures_and_the_method_notes(planner_client, approved_id):
    document = pypdfium2.PdfDocument(_pdf(planner_client, approved_id))
    text = "".join(document[i].get_textpage().get_text_range() for i in range(len(document)))
    assert "Method notes" in text
    assert "Drive at walking pace" in text
    assert "critical 0." in text  # the curve's critical-point label, drawn as SVG text
    last = document[len(document) - 1].render(scale=1).to_pil().convert("L")
    assert Image.Image.getextrema(last)[0] < 100


def test_pdf_escapes_markup(planner_client):
    assessment_id = saved_assessment_id(planner_client, description=SCRIPT)
    text = pypdfium2.PdfDocument(_pdf(planner_client, assessment_id))[0].get_textpage().get_text_range()
    assert "<script>alert('x')</script>" in text  # printed as the words that were typed


def test_a_rejected_report_says_the_unit_must_not_be_loaded(planner_client, approver_client):
    assessment_id = saved_assessment_id(planner_client)
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/reject", {"comment": "CG height not documented"})
    html = planner_client.get(f"/assessments/{assessment_id}/report").text
    assert "REJECTED — this unit must not be loaded as assessed." in html
    assert "Rejected by anna" in html and "CG height not documented" in html
    assert _pdf(planner_client, assessment_id).startswith(b"%PDF-")


def _page_texts(pdf: bytes) -> list[str]:
    document = pypdfium2.PdfDocument(pdf)
    return [document[i].get_textpage().get_text_range() for i in range(len(document))]


def test_page_one_holds_the_decision_its_conditions_the_site_and_the_signatures(planner_client, approver_client, db):
    """However long the reason, what is signed is on page 1, with conditions of approval of
    a good length (a fifteen-line paragraph)."""
    from app.models import Assessment

    assessment_id = saved_assessment_id(planner_client, cg_height_above_deck_m="2.0")
    stored = db.get(Assessment, assessment_id)
    assert stored.category == "critical"
    long_reason = " ".join([stored.results["reason"]] * 4)
    stored.results = {**stored.results, "reason": long_reason, "findings": [long_reason[:200]] * 8}
    db.commit()
    conditions = ("Chock the cradle on both sides and lash it with eight chains of 10 t; tow at walking pace. "
                  * 16).rstrip() + " END"
    approver_client.get(f"/assessments/{assessment_id}")
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": conditions})
    assert response.status_code == 303, response.text
    pages = _page_texts(_pdf(planner_client, assessment_id))
    first = " ".join(pages[0].split())
    for text in ("CRITICAL", "Approved by anna", "Conditions of approval", "tow at walking pace. END",
                 "Level quay, still air", "Heel (toward either side)", "Handling rules",
                 "Drive at walking pace", "Planner", "Approver", "date and signature"):
        assert text in first, text
    # The findings, with the rest of the explanation, follow on the next pages.
    assert "Findings" in pages[1]


def test_no_page_carries_only_the_handling_rules(planner_client, approved_id):
    pages = _page_texts(_pdf(planner_client, approved_id))
    holding = [text for text in pages if "Handling rules" in text]
    assert len(holding) == 1 and "date and signature" in holding[0]
    # Every page has more on it than a few lines.
    assert all(len(text.split()) > 60 for text in pages), [len(text.split()) for text in pages]


def _page_lines(pdf: bytes) -> list[list[str]]:
    """The PDF's pages, each as its lines of text (PDFium's reading, as a copy from a viewer)."""
    return [[line for line in text.splitlines() if line.strip()] for text in _page_texts(pdf)]


def _longest_reports(planner_client, approver_client, db, comment: str) -> tuple[int, bytes]:
    """A critical assessment approved with the given conditions, its reason and findings
    made as long as the report must bear: the longest reason the words can say, four times."""
    from app.models import Assessment

    assessment_id = saved_assessment_id(planner_client, cg_height_above_deck_m="1.0", site_id="2",
                                        wind_speed_ms="8")
    stored = db.get(Assessment, assessment_id)
    assert stored.category == "critical"
    long_reason = (" ".join([stored.results["reason"]] * 8))[:MAXIMAL_REASON_LENGTH]
    stored.results = {**stored.results, "reason": long_reason, "findings": [long_reason[:300]] * 10}
    db.commit()
    approver_client.get(f"/assessments/{assessment_id}")
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": comment})
    assert response.status_code == 303, response.text
    return assessment_id, _pdf(planner_client, assessment_id)


MAXIMAL_REASON_LENGTH = 1500
"""Longer than any reason the words module says (a route's, a worst case's and the
conditions' words together stay under 700 characters)."""

SIGNED_ON_PAGE_ONE = ("CRITICAL", "Approved by anna", "Conditions of approval", "Stern ramp, loading",
                      "Heel (toward either side)", "Wind speed", "Handling rules", "Planner",
                      "Approver (cargo superintendent", "date and signature")


@pytest.mark.parametrize("shape", ["words", "lines"])
def test_page_one_holds_what_is_signed_with_the_longest_comment_and_reason(planner_client, approver_client, db,
                                                                            shape):
    from app.limits import DECISION_COMMENT_LENGTH

    if shape == "words":
        comment = ("Chock the cradle on both sides and lash it with eight chains of 10 t; tow at walking pace. "
                   * 60)[:DECISION_COMMENT_LENGTH - 4].rstrip() + " END"
    else:
        # Short lines, each a line of its own on paper.
        comment = ("\n".join(f"{i}. check lashing" for i in range(400)))[:DECISION_COMMENT_LENGTH - 4] + " END"
    assert len(comment) <= DECISION_COMMENT_LENGTH
    assessment_id, pdf = _longest_reports(planner_client, approver_client, db, comment)
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / f"report-longest-{shape}.pdf").write_bytes(pdf)
    pages = _page_texts(pdf)
    first = " ".join(pages[0].split())
    for text in SIGNED_ON_PAGE_ONE:
        assert text in first, text
    # The comment runs on after page 1, said there, and all of it is printed.
    assert "continued on page 2" in first
    everything = " ".join(" ".join(page.split()) for page in pages)
    assert everything.count(" END") >= 1 and "END" not in first
    assert "Conditions of approval, continued" in " ".join(pages[1].split())


def test_a_comment_that_fits_is_printed_whole_on_page_one(planner_client, approved_id):
    pages = _page_texts(_pdf(planner_client, approved_id))
    first = " ".join(pages[0].split())
    assert "Lashing as per plan L-7." in first and "continued on page" not in first


def test_no_page_carries_only_a_few_lines(planner_client, approver_client, db):
    """Whatever the length of the comment, no page is a few stray lines: every page but the
    last has at least 25 lines of text, the last at least 8."""
    from app.limits import DECISION_COMMENT_LENGTH

    for comment in ("Lashing as per plan L-7.", "lash and chock; " * (DECISION_COMMENT_LENGTH // 16)):
        _, pdf = _longest_reports(planner_client, approver_client, db, comment.strip())
        pages = _page_texts(pdf)
        lines = [len(page) for page in _page_lines(pdf)]
        assert all(count >= 25 for count in lines[:-1]) and lines[-1] >= 8, lines
        holding = [page for page in pages if "Handling rules" in page]
        assert len(holding) == 1 and "date and signature" in holding[0]
