"""The assessment list and its filters."""

from __future__ import annotations

import re

import pytest

from .helpers import HOUCON_40FT, by_id, elements, saved_assessment_id

HOUCON_30FT = 1


def _listed_ids(html: str) -> list[int]:
    return [int(n) for n in re.findall(r'<td data-label="No\."><a href="/assessments/(\d+)">#\d+</a></td>', html)]


@pytest.fixture
def three_assessments(planner_client, approver_client):
    safe = saved_assessment_id(planner_client, booking_ref="BK-SAFE")
    unsafe = saved_assessment_id(planner_client, booking_ref="BK-HEAVY", mass_t="130")
    other_trailer = saved_assessment_id(
        planner_client, booking_ref="BK-SAFE", trailer_type_id=str(HOUCON_30FT)
    )
    approver_client.get(f"/assessments/{safe}")
    approver_client.post_form(f"/assessments/{safe}/approve", {"comment": "ok"})
    return {"safe": safe, "unsafe": unsafe, "other_trailer": other_trailer}


def test_the_list_shows_newest_first_with_category_and_status_in_words(planner_client, three_assessments):
    html = planner_client.get("/assessments").text
    ids = three_assessments
    assert _listed_ids(html) == [ids["other_trailer"], ids["unsafe"], ids["safe"]]
    assert "3 assessments" in html
    assert '<span class="badge unsafe">Unsafe</span>' in html
    assert '<span class="badge approved">Approved</span>' in html
    assert '<span class="badge pending">Pending approval</span>' in html


@pytest.mark.parametrize(
    "query, expected",
    [
        ("category=unsafe", ["unsafe"]),
        ("category=safe", ["other_trailer", "safe"]),
        ("status=approved", ["safe"]),
        ("status=pending", ["other_trailer", "unsafe"]),
        (f"trailer_type_id={HOUCON_30FT}", ["other_trailer"]),
        (f"trailer_type_id={HOUCON_40FT}&status=pending", ["unsafe"]),
        ("booking_ref=BK-SAFE", ["other_trailer", "safe"]),
        ("booking_ref=BK-NONE", []),
    ],
)
def test_filters(planner_client, three_assessments, query, expected):
    html = planner_client.get(f"/assessments?{query}").text
    assert _listed_ids(html) == [three_assessments[name] for name in expected]


def test_unknown_filter_values_are_ignored(planner_client, three_assessments):
    html = planner_client.get("/assessments?category=dangerous&status=lost").text
    assert len(_listed_ids(html)) == 3


def test_the_filter_form_keeps_its_choices_and_is_labelled(planner_client, three_assessments):
    html = planner_client.get("/assessments?category=unsafe&booking_ref=BK-HEAVY").text
    assert by_id(html, "filter-booking").attrs["value"] == "BK-HEAVY"
    selected = [e for e in elements(html) if e.tag == "option" and "selected" in e.attrs]
    assert [e.attrs["value"] for e in selected] == ["unsafe"]
    labelled = {e.attrs.get("for") for e in elements(html) if e.tag == "label"}
    assert {"filter-category", "filter-status", "filter-trailer", "filter-booking"} <= labelled


def test_an_empty_list_says_so(planner_client):
    html = planner_client.get("/assessments").text
    assert "No assessments match." in html


def test_the_list_pages(planner_client):
    from app.pages.assessment_pages import PAGE_SIZE

    for _ in range(PAGE_SIZE + 1):
        saved_assessment_id(planner_client, booking_ref="BK-MANY")
    first = planner_client.get("/assessments?booking_ref=BK-MANY").text
    assert len(_listed_ids(first)) == PAGE_SIZE
    assert "page 1 of 2" in first
    next_link = re.search(r'href="(/assessments\?[^"]*page=2)"', first).group(1)
    second = planner_client.get(next_link.replace("&amp;", "&")).text
    assert len(_listed_ids(second)) == 1
    assert "← Newer" in second


def test_a_malformed_page_number_is_a_422_page(planner_client, three_assessments):
    response = planner_client.get("/assessments?page=last")
    assert response.status_code == 422
    assert "text/html" in response.headers["content-type"]
    assert "The page number must be a whole number from 1." in response.text
