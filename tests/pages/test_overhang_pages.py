"""Overhang, ground clearance, load checks and the honest wording on the pages and the report."""

from __future__ import annotations

import re

from .helpers import by_id, field_error, form, saved_assessment_id

HOUCON_30FT = "1"
BOAT_FORM = form(description="Motor yacht on its cradle", booking_ref="BK-BOAT", mass_t="20", length_m="12",
                 width_m="4", height_m="5", cg_from_rear_m="6.1", cg_height_above_deck_m="2")


def _figure(html: str, name: str) -> str:
    match = re.search(rf'data-figure="{name}">(.*?)</(dd|td)>', html, re.S)
    assert match, name
    return re.sub(r"<[^>]+>", "", match.group(1)).replace("\u00a0", " ").replace("\u202f", " ").strip()


def test_the_boat_shows_its_overhang_clearance_and_loads_on_the_form(planner_client):
    html = planner_client.post_form("/assessments/new", {**BOAT_FORM, "action": "check"}).text
    assert _figure(html, "overhang") == "0.70 / 0.70 / 0.00 / 0.00 m"
    assert re.fullmatch(r"0\.\d\d m at ϕ2 \(platform\)", _figure(html, "clearance-right"))
    assert _figure(html, "load-running_gear_a").endswith("/ 45.0 t")
    assert _figure(html, "load-coupling").endswith("/ 60.0 t")
    assert _figure(html, "worse-side") == "Either (both alike)"
    assert "(rigid 0." in _figure(html, "threshold")
    assert "The cargo overhangs the deck by 0.70 m on the left, 0.70 m on the right." in html


def test_the_boats_report_has_the_checks_and_the_limits_source(planner_client):
    assessment_id = saved_assessment_id(planner_client, **BOAT_FORM)
    html = planner_client.get(f"/assessments/{assessment_id}/report").text
    for text in ("Overhang L / R / rear / front", "Ground clearance, drop under B",
                 "Running gear A load / capacity", "Coupling load / capacity",
                 "Static rollover threshold on its tyres / rigid", "Static tilt angle L / R on its tyres",
                 "Static tilt angle L / R, rigid",
                 "Overhang limit side / rear / front", "verify against the manufacturer&#39;s load diagram",
                 "The cargo overhangs the deck by 0.70 m on the left, 0.70 m on the right.",
                 "Critical: cargo or platform touches the ground before the unit comes to rest"):
        assert text in html, text
    # The figure on the tyres first, the rigid one after it.
    threshold = re.search(r"threshold</th><td class=\"num\">0\.(\d\d)\u00a0g · rigid 0\.(\d\d)\u00a0g", html)
    assert threshold and int(threshold.group(1)) < int(threshold.group(2))


def test_an_overloaded_running_gear_is_unsafe_and_says_by_how_much(planner_client):
    html = planner_client.post_form("/assessments/new", {
        **form(trailer_type_id=HOUCON_30FT, mass_t="135", length_m="3", width_m="3", height_m="2",
               cg_from_rear_m="1.5", cg_height_above_deck_m="1"), "action": "check"}).text
    banner = html[html.index('class="banner'):]
    assert 'data-category="unsafe"' in banner
    assert re.search(r"The left \(A\) running-gear set carries 7\d\.\d t, 1\d\.\d t more than its capacity of 55\.0 t\.",
                     banner)
    assert "over</strong>" in html


def test_a_rollover_says_rolls_over_not_a_zero_margin(planner_client):
    html = planner_client.post_form("/assessments/new", {**form(design_bump_height_m="0.1"), "action": "check"}).text
    assert _figure(html, "tilt-margin") == "rolls over"
    assert "0.0°" not in _figure(html, "tilt-margin")
    assessment_id = saved_assessment_id(planner_client, design_bump_height_m="0.1")
    listing = planner_client.get("/assessments").text
    row = next(r for r in listing.split("<tr") if f"/assessments/{assessment_id}\"" in r)
    assert "rolls over" in row
    report = planner_client.get(f"/assessments/{assessment_id}/report").text
    assert '<td class="num">rolls over</td>' in report


def test_an_offset_cg_is_a_finding_instead_of_the_centreline_rule(planner_client):
    assessment_id = saved_assessment_id(planner_client, cg_lateral_offset_m="0.1")
    report = planner_client.get(f"/assessments/{assessment_id}/report").text
    assert "CG 0.10 m right of the centreline." in report
    assert "Keep the cargo&#39;s transverse centre of gravity on the centreline." not in report


def test_overhang_beyond_the_limit_gets_its_message_next_to_the_field(planner_client):
    response = planner_client.post_form("/assessments/new", {**BOAT_FORM, "width_m": "4.8", "action": "check"})
    assert response.status_code == 422
    assert field_error(response.text, "width_m").startswith("The cargo is 4.8 m wide, wider than the deck (2.6 m)")
    assert by_id(response.text, "width_m").attrs.get("aria-invalid") == "true"
