"""The site chooser, condition overrides and tolerances on the new-assessment form (the
no-JavaScript path: Check and Save post the whole form), the result's site section, and the
admin's site profile pages."""

from __future__ import annotations

import re

from app.models import Assessment
from app.pages import site_forms

from .helpers import by_id, field_error, form, saved_assessment_id

LEVEL_QUAY, STERN_RAMP = 1, 2


def test_choosing_the_stern_ramp_shows_its_conditions_and_source(planner_client):
    html = planner_client.post_form("/assessments/new", {**form(site_id=str(STERN_RAMP)), "action": "check"}).text
    panel = html[html.index('id="site-conditions"'):html.index("CG tolerances of this cargo")]
    assert "Stern ramp, loading" in panel and "representative" in panel
    assert by_id(html, "heel_deg").attrs["placeholder"] == "1"
    assert by_id(html, "turn_radius_m").attrs["placeholder"] == "15"
    assert by_id(html, "tol_cg_height_m").attrs["placeholder"] == "0.2"
    assert by_id(html, "tol_mass_pct").attrs["placeholder"] == "3"
    assert "Limits: 0–10°." in by_id(html, "heel_deg-help").text
    # The result shows the conditions, the envelope, the worst case beside the declared CG, and the towing.
    result = html[html.index('id="result"'):]
    assert "Site: Stern ramp, loading" in result
    assert "Envelope:" in result
    assert "Worst case (decides)" in result and "Declared CG" in result
    assert "Probability of rollover" in result
    assert "Towed over the site's route" in result and "Roll period" in result


def test_an_override_and_the_cargos_tolerances_are_saved_with_the_assessment(planner_client, db):
    assessment_id = saved_assessment_id(planner_client, site_id=str(STERN_RAMP), heel_deg="0.5",
                                        tol_cg_height_m="0.1", tol_mass_pct="2")
    stored = db.get(Assessment, assessment_id)
    assert stored.inputs["site"]["id"] == STERN_RAMP
    assert stored.inputs["conditions_requested"]["heel_deg"] == {"value": 0.5, "source": "request"}
    assert stored.inputs["tolerances"]["values"]["tol_cg_height_m"] == 0.1
    assert stored.inputs["tolerances"]["values"]["tol_mass_fraction"] == 0.02
    assert stored.inputs["tolerances"]["sources"]["tol_cg_lateral_m"] == "site"
    detail = planner_client.get(f"/assessments/{assessment_id}").text
    assert "Site: Stern ramp, loading" in detail and "heel deg entered for this assessment" in detail


def test_an_override_out_of_its_limits_is_shown_next_to_the_field(planner_client, db):
    response = planner_client.post_form("/assessments/new", {**form(heel_deg="12", wind_speed_ms="50"), "action": "save"})
    assert response.status_code == 422
    assert field_error(response.text, "heel_deg") == "Must be within 0–10°."
    assert field_error(response.text, "wind_speed_ms") == "Must be within 0–40 m/s."
    assert db.query(Assessment).count() == 0


def test_the_live_preview_follows_the_site(planner_client):
    response = planner_client.post_form("/pages-api/preview", form(site_id=str(STERN_RAMP)),
                                        headers={"X-CSRFToken": planner_client.token()})
    data = response.json()
    assert "Stern ramp, loading" in data["site_html"]
    assert data["site_placeholders"]["heel_deg"] == "1"
    assert "Towed over the site's route" in data["result_html"]


def test_admins_add_and_edit_sites_as_new_versions(admin_client):
    listing = admin_client.get("/catalogue/sites").text
    assert "Level quay, still air" in listing and "Stern ramp, loading" in listing
    values = {"name": "Quay 3", "design_bump_height_m": "0.04", "safety_margin_deg": "5", "heel_deg": "0",
              "slope_deg": "2", "turn_radius_m": "", "towing_speed_kmh": "8", "wind_speed_ms": "10",
              "tol_cg_height_m": "0.1", "tol_cg_lateral_m": "0", "tol_cg_along_m": "0", "tol_mass_pct": "0",
              "route": "0, -0.02, both", "note": "", "data_source": "survey 2026-11"}
    response = admin_client.post_form("/catalogue/sites/new", values)
    assert response.status_code == 303, response.text
    site_id = int(re.search(r"saved=(\d+)", response.headers["location"]).group(1))
    edit = admin_client.get(f"/catalogue/sites/{site_id}/edit").text
    assert by_id(edit, "route").text.strip() == "0, -0.02, both"
    response = admin_client.post_form(f"/catalogue/sites/{site_id}/edit", {**values, "heel_deg": "0.5"})
    assert response.status_code == 303
    assert ("Saved Quay 3 as version 2. Assessments made earlier keep the conditions they were made with."
            in admin_client.get(response.headers["location"]).text)
    listing = admin_client.get("/catalogue/sites?history=1").text
    assert listing.count("Quay 3") >= 2 and "superseded" in listing


def test_the_services_refusals_are_shown_on_the_site_form(admin_client, db):
    from app.models import SiteProfile

    values = site_forms.site_form_values(db.get(SiteProfile, LEVEL_QUAY))
    # A name another current site has: the form says so, and nothing is stored.
    response = admin_client.post_form(f"/catalogue/sites/{STERN_RAMP}/edit", {**values, "is_default": ""})
    assert response.status_code == 422
    assert "A site named &#39;Level quay, still air&#39; already exists" in response.text
    # The default site cannot stop being the default: said next to the check box.
    response = admin_client.post_form(f"/catalogue/sites/{LEVEL_QUAY}/edit", {**values, "is_default": ""})
    assert response.status_code == 422
    assert field_error(response.text, "is_default").startswith("One site is always the default")
    db.expire_all()
    assert db.query(SiteProfile).count() == 2


def test_a_bad_route_line_is_shown_next_to_the_route(admin_client):
    response = admin_client.post_form("/catalogue/sites/new", {"name": "X", "design_bump_height_m": "0.05",
                                                               "safety_margin_deg": "5", "heel_deg": "0", "slope_deg": "0",
                                                               "towing_speed_kmh": "0", "wind_speed_ms": "0",
                                                               "tol_cg_height_m": "0", "tol_cg_lateral_m": "0",
                                                               "tol_cg_along_m": "0", "tol_mass_pct": "0",
                                                               "route": "0, down, right", "data_source": "x"})
    assert response.status_code == 422
    assert "numbers in metres" in field_error(response.text, "route")


def test_planners_cannot_edit_sites(planner_client):
    assert planner_client.get("/catalogue/sites").status_code == 403
    assert planner_client.post_form("/catalogue/sites/new", {"name": "X"}).status_code == 403
