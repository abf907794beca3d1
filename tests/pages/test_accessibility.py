"""Basic accessibility on every page: language, one heading, unique ids, labelled controls,
described pictures, a skip link, and categories in words as well as colours."""

from __future__ import annotations

from collections import Counter

import pytest

from .helpers import HOUCON_40FT, elements, saved_assessment_id


@pytest.fixture
def pages(anonymous, planner_client, approver_client, admin_client):
    assessment_id = saved_assessment_id(planner_client)
    return [
        (anonymous, "/login"),
        (planner_client, "/assessments/new"),
        (planner_client, f"/assessments/new?trailer_type_id={HOUCON_40FT}"),
        (planner_client, "/assessments"),
        (planner_client, f"/assessments/{assessment_id}"),
        (approver_client, f"/assessments/{assessment_id}"),
        (planner_client, f"/assessments/{assessment_id}/report"),
        (admin_client, "/catalogue/trailer-types"),
        (admin_client, f"/catalogue/trailer-types/{HOUCON_40FT}/edit"),
        (admin_client, "/catalogue/trailer-types/new"),
    ]


def _html(client, path: str) -> str:
    response = client.get(path)
    assert response.status_code == 200, path
    return response.text


def test_every_page_has_a_language_one_main_heading_and_unique_ids(pages):
    for client, path in pages:
        html = _html(client, path)
        page = elements(html)
        assert page[0].tag == "html" and page[0].attrs.get("lang") == "en", path
        assert sum(1 for e in page if e.tag == "h1") == 1, path
        assert [e for e in page if e.tag == "title"][0].text.strip(), path
        ids = Counter(e.attrs["id"] for e in page if "id" in e.attrs)
        assert [name for name, count in ids.items() if count > 1] == [], path


def test_every_control_on_every_page_has_a_label(pages):
    for client, path in pages:
        page = elements(_html(client, path))
        labelled = {e.attrs["for"] for e in page if e.tag == "label" and "for" in e.attrs}
        for control in page:
            if control.tag in ("input", "select", "textarea") and control.attrs.get("type") != "hidden":
                assert control.attrs.get("id") in labelled, (path, control.attrs.get("name"))
        for button in (e for e in page if e.tag == "button"):
            assert button.text.strip() or button.attrs.get("aria-label"), path


def test_pictures_carry_a_title_and_a_description(planner_client):
    assessment_id = saved_assessment_id(planner_client)
    page = elements(planner_client.get(f"/assessments/{assessment_id}").text)
    pictures = [e for e in page if e.tag == "svg"]
    assert len(pictures) == 3
    assert all(e.attrs.get("role") == "img" for e in pictures)
    titles = [e.text for e in page if e.tag == "title"][1:]  # the first is the page's own
    descriptions = [e.text for e in page if e.tag == "desc"]
    assert len(titles) == 3 and all(titles)
    assert len(descriptions) == 3 and all("phi2" in d or "tips about" in d for d in descriptions)


def test_pages_offer_a_skip_link_to_the_content(planner_client):
    page = elements(planner_client.get("/assessments/new").text)
    first_link = next(e for e in page if e.tag == "a")
    assert first_link.attrs["href"] == "#content"
    assert any(e.tag == "main" and e.attrs.get("id") == "content" for e in page)


def test_categories_and_statuses_are_written_out(planner_client):
    saved_assessment_id(planner_client)
    saved_assessment_id(planner_client, mass_t="130")
    page = elements(planner_client.get("/assessments").text)
    badges = [e for e in page if e.tag == "span" and "badge" in (e.attrs.get("class") or "")]
    words = {e.text.strip() for e in badges}
    assert {"Safe", "Unsafe", "Pending approval"} <= words
    assert all(e.text.strip() for e in badges)
