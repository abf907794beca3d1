"""The new-assessment form: fields, checking, live preview, validation and saving."""

from __future__ import annotations

import re

import pytest

from sqlalchemy import func, select

from app.models import Assessment, AuditEvent, Cargo

from .conftest import make_page_settings
from .helpers import HOUCON_40FT, PageClient, by_id, elements, field_error, form

SCRIPT = "<script>alert('x')</script>"


def _stored(db) -> int:
    db.expire_all()
    return db.scalar(select(func.count()).select_from(Assessment))


def _category(html: str) -> str | None:
    match = re.search(r'class="banner (\w+)" role="status" data-category="(\w+)"', html)
    return match.group(2) if match else None


def test_every_form_control_has_a_label(planner_client):
    html = planner_client.get("/assessments/new").text
    page = elements(html)
    labelled = {e.attrs["for"] for e in page if e.tag == "label" and "for" in e.attrs}
    controls = [
        e for e in page
        if e.tag in ("input", "select", "textarea") and e.attrs.get("type") != "hidden"
    ]
    assert len(controls) >= 15
    missing = [e.attrs.get("name") for e in controls if e.attrs.get("id") not in labelled]
    assert missing == []


def test_cargo_fields_show_units_help_and_limits(planner_client):
    html = planner_client.get("/assessments/new").text
    mass = by_id(html, "mass_t")
    # Text with a number keyboard, so that what was typed reaches the server as typed.
    assert (mass.attrs["type"], mass.attrs["inputmode"]) == ("text", "decimal")
    assert "Mass <span class=\"unit\">[t]</span>" in html
    assert by_id(html, "cg_lateral_offset_m-help").text.startswith("From the centreline")


def test_conditions_show_the_default_sites_values(planner_client):
    html = planner_client.get("/assessments/new").text
    assert re.search(r'<option value="1" selected>Level quay, still air \(default\)', html)
    assert by_id(html, "design_bump_height_m").attrs["placeholder"] == "0.05"
    assert by_id(html, "safety_margin_deg").attrs["placeholder"] == "5"
    assert by_id(html, "design_bump_height_m").attrs.get("value", "") == ""


def test_choosing_a_trailer_shows_its_figures_and_source(planner_client):
    html = planner_client.get(f"/assessments/new?trailer_type_id={HOUCON_40FT}").text
    panel = html[html.index('id="trailer-figures"'):html.index("<legend>Cargo</legend>")]
    assert "Houcon RR-GC-40ft/120t" in panel
    assert "120.0\u00a0t" in panel  # SWL
    assert "11.00\u00a0m" in panel  # coupling ahead of the pivots
    assert "Data source:" in panel and "representative" in panel


def test_check_shows_the_result_on_the_same_page_and_stores_nothing(planner_client, db):
    response = planner_client.post_form("/assessments/new", {**form(), "action": "check"})
    assert response.status_code == 200
    html = response.text
    assert _category(html) == "safe"
    banner = html[html.index('class="banner safe"'):]
    assert ">Safe<" in banner[:200]
    assert "from rest" in banner and "it would tip at" in banner and "are left" in banner
    for words in ("Tilt margin 90° − ϕ2", "Critical drop height", "Worse side", "Drop margin"):
        assert words in html
    assert html[html.index("id=\"result\""):].count("<svg") == 3
    # The form answers at typing speed: the simulation's curve waits for the saved assessment.
    assert 'class="curve-simulation"' not in html
    assert _stored(db) == 0
    # The form keeps what was typed.
    assert by_id(html, "mass_t").attrs["value"] == "40"


def test_an_unsafe_result_names_its_rule(planner_client):
    html = planner_client.post_form("/assessments/new", {**form(mass_t="130"), "action": "check"}).text
    assert _category(html) == "unsafe"
    assert "more than the trailer&#39;s safe working load" in html
    assert "Do not load this unit as planned." in html
    assert "<dt>Cargo mass / SWL</dt><dd>130.0\u00a0t / 120.0\u00a0t</dd>" in html


def test_a_critical_result_is_written_out(planner_client):
    html = planner_client.post_form(
        "/assessments/new", {**form(cg_height_above_deck_m="2.0", height_m="3.2"), "action": "check"}
    ).text
    assert _category(html) == "critical", re.findall(r"data-category=\"\w+\"", html)
    assert ">Critical<" in html
    assert "less than the required" in html


def test_a_malformed_number_is_reported_next_to_its_field(planner_client, db):
    response = planner_client.post_form("/assessments/new", {**form(mass_t="forty"), "action": "save"})
    assert response.status_code == 422
    assert field_error(response.text, "mass_t") == "Not a number. Enter digits, e.g. 1.25."
    assert field_error(response.text, "length_m") == ""
    assert by_id(response.text, "mass_t").attrs.get("aria-invalid") == "true"
    assert _stored(db) == 0


def test_a_value_outside_the_forms_limits_is_reported(planner_client):
    response = planner_client.post_form("/assessments/new", {**form(width_m="-1"), "action": "check"})
    assert response.status_code == 422
    assert field_error(response.text, "width_m") == "Must be within 0.05–6 m."
    assert _category(response.text) is None


def test_a_centre_of_gravity_above_the_cargo_is_reported_by_the_physics(planner_client, db):
    response = planner_client.post_form(
        "/assessments/new", {**form(height_m="2", cg_height_above_deck_m="2.5"), "action": "save"}
    )
    assert response.status_code == 422
    assert "inside the cargo" in field_error(response.text, "cg_height_above_deck_m")
    assert _stored(db) == 0


def test_cargo_longer_than_the_deck_is_reported_next_to_the_length(planner_client, db):
    response = planner_client.post_form(
        "/assessments/new", {**form(length_m="14", cg_from_rear_m="7"), "action": "save"}
    )
    assert response.status_code == 422
    assert "longer than the deck" in field_error(response.text, "length_m")
    assert _stored(db) == 0
    db.expire_all()
    assert db.scalar(select(func.count()).select_from(Cargo)) == 0


def test_missing_trailer_and_values_are_listed(planner_client):
    response = planner_client.post_form("/assessments/new", {"action": "check"})
    assert response.status_code == 422
    assert field_error(response.text, "trailer_type_id") == "Choose a trailer type."
    assert field_error(response.text, "mass_t") == "Enter a value."
    assert "Still to fill in: Trailer type, Cargo description, Mass, Length" in response.text
    assert "Nothing has been stored." in response.text


def test_only_all_three_inertias_or_none(planner_client):
    response = planner_client.post_form("/assessments/new", {**form(inertia_roll_kgm2="1000"), "action": "check"})
    assert response.status_code == 422
    assert "all three" in field_error(response.text, "inertia_pitch_kgm2")
    complete = planner_client.post_form(
        "/assessments/new",
        {**form(inertia_roll_kgm2="80000", inertia_pitch_kgm2="150000", inertia_yaw_kgm2="150000"), "action": "check"},
    )
    assert complete.status_code == 200
    assert _category(complete.text) is not None


def test_an_impossible_inertia_is_reported_by_the_physics(planner_client):
    response = planner_client.post_form(
        "/assessments/new",
        {**form(inertia_roll_kgm2="1", inertia_pitch_kgm2="1", inertia_yaw_kgm2="100"), "action": "check"},
    )
    assert response.status_code == 422
    assert "No rigid body has these inertias" in field_error(response.text, "inertia_roll_kgm2")


def test_save_stores_a_pending_assessment_and_shows_it(planner_client, db):
    response = planner_client.post_form("/assessments/new", {**form(), "action": "save"})
    assert response.status_code == 303
    location = response.headers["location"]
    assessment_id = int(re.fullmatch(r"/assessments/(\d+)\?saved=1", location).group(1))
    db.expire_all()
    stored = db.get(Assessment, assessment_id)
    assert stored.status == "pending"
    assert stored.created_by == "user:pia"
    assert stored.inputs["cargo"]["mass_kg"] == 40000.0
    assert stored.booking_ref == "BK-2001"
    assert stored.category == "safe"
    events = db.scalars(
        select(AuditEvent).where(AuditEvent.entity == "assessment", AuditEvent.entity_id == str(assessment_id))
    ).all()
    assert [event.action for event in events] == ["assessment.created"]
    detail = planner_client.get(location)
    assert "Saved. The assessment is pending" in detail.text


def test_saving_twice_stores_two_assessments(planner_client, db):
    planner_client.post_form("/assessments/new", {**form(), "action": "save"})
    planner_client.post_form("/assessments/new", {**form(), "action": "save"})
    assert _stored(db) == 2


def test_preview_answers_with_the_result_and_the_trailer_panel(planner_client, db):
    response = planner_client.http.post(
        "/pages-api/preview", data=form(), headers={"X-CSRFToken": planner_client.token()}
    )
    assert response.status_code == 200
    assert response.headers["cache-control"] == "no-store"
    body = response.json()
    assert body["category"] == "safe" and body["category_word"] == "Safe"
    assert body["errors"] == {}
    assert body["result_html"].count("<svg") == 3
    assert 'data-category="safe"' in body["result_html"]
    assert "Houcon RR-GC-40ft/120t" in body["trailer_html"]
    assert _stored(db) == 0


def test_preview_follows_the_input(planner_client):
    headers = {"X-CSRFToken": planner_client.token()}
    safe = planner_client.http.post("/pages-api/preview", data=form(), headers=headers).json()
    unsafe = planner_client.http.post("/pages-api/preview", data=form(mass_t="130"), headers=headers).json()
    assert (safe["category"], unsafe["category"]) == ("safe", "unsafe")


def test_preview_reports_field_problems(planner_client):
    headers = {"X-CSRFToken": planner_client.token()}
    empty = planner_client.http.post("/pages-api/preview", data=form(mass_t=""), headers=headers).json()
    assert empty["category"] is None
    assert empty["errors"] == {"mass_t": "Enter a value."}
    assert "Still to fill in: Mass." in empty["result_html"]
    impossible = planner_client.http.post(
        "/pages-api/preview", data=form(height_m="2", cg_height_above_deck_m="3"), headers=headers
    ).json()
    assert impossible["category"] is None
    assert "inside the cargo" in impossible["errors"]["cg_height_above_deck_m"]
    assert "Correct the fields marked in red: CG height above deck." in impossible["result_html"]


def test_preview_for_a_logged_out_browser_says_so(anonymous):
    anonymous.get("/login")
    response = anonymous.http.post("/pages-api/preview", data=form(), headers={"X-CSRFToken": anonymous.token()})
    assert response.status_code == 401
    assert "Log in again" in response.json()["detail"]


def test_the_form_page_carries_the_preview_script_but_works_without_it(planner_client):
    html = planner_client.get("/assessments/new").text
    assert "/pages-api/preview" in html
    page = elements(html)
    form_element = next(e for e in page if e.tag == "form" and e.attrs.get("id") == "assessment-form")
    assert form_element.attrs["method"] == "post" and form_element.attrs["action"] == "/assessments/new"
    buttons = [e for e in page if e.tag == "button" and e.attrs.get("name") == "action"]
    # Check (also the default one that Enter presses), save, and the items' edits: each a plain
    # submit button.
    assert {b.attrs["value"] for b in buttons} == {"check_on_enter", "check", "save", "add_item", "move_up_1",
                                                   "move_down_1", "remove_item_1"}


def test_markup_in_the_description_is_shown_as_text(planner_client):
    response = planner_client.post_form("/assessments/new", {**form(description=SCRIPT), "action": "check"})
    assert SCRIPT not in response.text
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;" in response.text


def test_a_superseded_trailer_version_cannot_be_chosen(planner_client, admin_client):
    from .test_catalogue import trailer_form

    admin_client.get(f"/catalogue/trailer-types/{HOUCON_40FT}/edit")
    admin_client.post_form(f"/catalogue/trailer-types/{HOUCON_40FT}/edit", trailer_form(swl_t="110"))
    response = planner_client.post_form("/assessments/new", {**form(), "action": "save"})
    assert response.status_code == 422
    assert "not in the current catalogue" in field_error(response.text, "trailer_type_id")


def test_the_result_compares_the_cargo_on_every_trailer_type(planner_client):
    html = planner_client.post_form("/assessments/new", {**form(), "action": "check"}).text
    table = html[html.index('id="options-heading"'):]
    table = table[:table.index("</table>")]
    rows = re.findall(r"<tr>\s*<td>(.*?)</td>", table, flags=re.S)
    assert len(rows) == 5
    assert sum("(chosen)" in row for row in rows) == 1
    assert any("Houcon RR-GC-40ft/120t" in row and "(chosen)" in row for row in rows)
    assert "Best first" in html


def test_a_deck_the_cargo_does_not_fit_is_named_in_the_comparison(planner_client):
    # 11 m long fits the 40 ft deck (12.2 m) but not the 30 ft one (9.1 m and 1.5 m of end overhang).
    html = planner_client.post_form(
        "/assessments/new", {**form(length_m="11", cg_from_rear_m="6"), "action": "check"}
    ).text
    table = html[html.index('id="options-heading"'):]
    assert "Does not fit: the cargo is 11 m long, longer than the deck (9.1 m) with its end overhang limits" in table



@pytest.mark.parametrize("typed", ["4e", "forty", "1.2.3"])
def test_a_number_typed_wrong_is_not_a_number_not_missing(planner_client, typed):
    response = planner_client.post_form("/assessments/new", {**form(mass_t=typed), "action": "check"})
    assert field_error(response.text, "mass_t") == "Not a number. Enter digits, e.g. 1.25."
    assert by_id(response.text, "mass_t").attrs["value"] == typed


def test_the_preview_names_the_wrong_field_for_the_status_line(planner_client):
    headers = {"X-CSRFToken": planner_client.token()}
    wrong = planner_client.http.post("/pages-api/preview", data=form(mass_t="4e"), headers=headers).json()
    assert wrong["invalid_labels"] == ["Mass"]
    assert "correct Mass" in wrong["result_bar_html"]
    missing = planner_client.http.post("/pages-api/preview", data=form(mass_t=""), headers=headers).json()
    assert missing["invalid_labels"] == []
    safe = planner_client.http.post("/pages-api/preview", data=form(), headers=headers).json()
    assert 'class="badge safe"' in safe["result_bar_html"] and "tilt margin" in safe["result_bar_html"]


def test_the_form_defines_the_drop_once_with_a_sketch(planner_client):
    html = planner_client.get("/assessments/new").text
    definition = html[html.index('id="drop-definition"'):]
    definition = definition[:definition.index("</div>")]
    assert "<svg" in definition and "<title>A drop under one running-gear set</title>" in definition
    assert "drop height d" in definition
    assert html.count('id="drop-definition"') == 1
    # One term: the older words for the same case are gone from the page.
    for older in ("bump", "edge or dip", "ground drops"):
        assert older not in html.replace("design_bump_height_m", "").replace("_bump_", "").lower().replace(
            "call it a <em>bump</em>", "")


def test_trailer_choices_do_not_repeat_their_safe_working_load(planner_client):
    options = [e for e in elements(planner_client.get("/assessments/new").text) if e.tag == "option"]
    names = [o.text for o in options if o.attrs.get("value")]
    assert "ROKO ROLLTRAILER 40 f SWL 100 t" in names
    assert not any("(SWL" in name for name in names)


def test_a_wrong_mass_and_a_cg_above_the_top_are_both_shown(planner_client):
    response = planner_client.post_form("/assessments/new", {**form(mass_t="-5", height_m="3.0",
                                                                    cg_height_above_deck_m="3.5"), "action": "check"})
    assert field_error(response.text, "mass_t").startswith("Must be")
    assert "inside the cargo" in field_error(response.text, "cg_height_above_deck_m")


def test_the_inertia_fields_say_which_axis_they_are_about(planner_client):
    html = planner_client.get("/assessments/new").text
    labels = {e.attrs["for"]: e for e in elements(html) if e.tag == "label" and "for" in e.attrs}
    assert {"inertia_roll_kgm2", "inertia_pitch_kgm2", "inertia_yaw_kgm2"} <= set(labels)
    assert "Roll (about the longitudinal axis)" in html
    assert "Pitch (about the lateral axis)" in html
    assert "Ixx" not in html and "Iyy" not in html


def test_a_roll_inertia_entered_in_the_roll_field_is_the_cores_roll_inertia(planner_client, db):
    from rollover_core.assessment import Criteria, Detail, Site, assess
    from rollover_core.unit import Cargo as CoreCargo

    from app.models import TrailerType
    from app.services import trailers as trailer_service

    roll, pitch, yaw = 6.0e4, 1.5e5, 1.4e5
    saved = []
    for entered in ({"inertia_roll_kgm2": roll, "inertia_pitch_kgm2": pitch},
                    {"inertia_roll_kgm2": pitch, "inertia_pitch_kgm2": roll}):
        values = {name: f"{value:g}" for name, value in entered.items()}
        response = planner_client.post_form(
            "/assessments/new", {**form(**values, inertia_yaw_kgm2=f"{yaw:g}"), "action": "save"})
        assert response.status_code == 303, response.text
        saved.append(int(re.fullmatch(r"/assessments/(\d+)\?saved=1", response.headers["location"]).group(1)))
    db.expire_all()
    as_roll, as_pitch = (db.get(Assessment, assessment_id) for assessment_id in saved)
    trailer = trailer_service.to_core(db.get(TrailerType, HOUCON_40FT))
    # The generator as the form gives it (40 t, 6 × 2.4 × 3.2 m); Ixx is pitch, Iyy roll.
    cargo = CoreCargo(mass_kg=40000.0, length_m=6.0, width_m=2.4, height_m=3.2, cg_lateral_offset_m=0.0,
                      cg_from_rear_m=4.0, cg_height_above_deck_m=1.2, inertia_kgm2=(pitch, roll, yaw))
    expected = assess(trailer, cargo, Criteria(), Site(), Detail.VERDICT)
    assert as_roll.results["phi2_deg"] == pytest.approx(expected.phi2_deg, abs=1e-9)
    assert as_roll.inputs["cargo"]["inertia_roll_kgm2"] == roll
    assert abs(as_pitch.results["phi2_deg"] - expected.phi2_deg) > 0.01
    detail = planner_client.get(f"/assessments/{saved[0]}").text
    assert "roll 60\u202f000, pitch 150\u202f000, yaw 140\u202f000" in detail
