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


LEVEL_QUAY, STERN_RAMP = 1, 2


def _listed_sites(html: str) -> list[str]:
    return re.findall(r'<td data-label="Site">([^<]*)</td>', html)


def test_the_list_shows_each_assessments_site_and_filters_by_it(planner_client):
    on_the_quay = saved_assessment_id(planner_client, booking_ref="BK-QUAY")
    on_the_ramp = saved_assessment_id(planner_client, booking_ref="BK-RAMP", site_id=str(STERN_RAMP))
    html = planner_client.get("/assessments").text
    assert _listed_ids(html) == [on_the_ramp, on_the_quay]
    assert _listed_sites(html) == ["Stern ramp, loading", "Level quay, still air"]

    ramp_only = planner_client.get(f"/assessments?site_id={STERN_RAMP}").text
    assert _listed_ids(ramp_only) == [on_the_ramp]
    assert _listed_ids(planner_client.get(f"/assessments?site_id={LEVEL_QUAY}").text) == [on_the_quay]
    assert _listed_ids(planner_client.get(f"/assessments?site_id={STERN_RAMP}&booking_ref=BK-QUAY").text) == []

    options = [e for e in elements(ramp_only) if e.tag == "option" and e.attrs.get("value") in ("", "1", "2")]
    site_select = by_id(ramp_only, "filter-site")
    assert site_select is not None and site_select.attrs["name"] == "site_id"
    assert [e.attrs["value"] for e in options if "selected" in e.attrs] == [str(STERN_RAMP)]
    assert "filter-site" in {e.attrs.get("for") for e in elements(ramp_only) if e.tag == "label"}


@pytest.mark.parametrize("site_id", ["9" * 30, "2147483648", "ramp", "-1"])
def test_a_site_filter_that_names_no_site_lists_nothing_or_everything(planner_client, site_id):
    saved_assessment_id(planner_client, site_id=str(STERN_RAMP))
    response = planner_client.get("/assessments", params={"site_id": site_id})
    assert response.status_code == 200
    # A number that is no stored site matches nothing; text that is no number is ignored,
    # as for the trailer type.
    assert len(_listed_ids(response.text)) == (1 if not site_id.isdigit() else 0)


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
