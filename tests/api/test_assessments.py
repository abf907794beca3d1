import pytest
from sqlalchemy import func, select

from app.models import Assessment, AuditEvent, Cargo
from app.schemas import SiteIn

from .helpers import (
    CIMIC_72FT,
    HOUCON_30FT,
    HOUCON_40FT,
    LEVEL_QUAY,
    STERN_RAMP,
    assert_error,
    assessment_body,
    cargo,
)

RESULT_FIELDS = {
    "id", "category", "rule", "reason", "phi0_deg", "phi1_deg", "phi2_deg", "rollover", "tilt_margin_deg",
    "critical_bump_height_m", "bump_margin_m", "worse_side", "static_rollover_threshold_g",
    "normal_force_a_n", "normal_force_b_n", "normal_force_c_n", "safety_margin_deg", "design_bump_height_m",
    "model", "formulation", "software_version", "inputs", "status", "created_at", "updated_at",
    "trailer_type_id", "site_id", "cargo_id", "booking_ref",
}


def _count(session, model) -> int:
    return session.scalar(select(func.count()).select_from(model))


def test_create_evaluates_stores_and_answers_with_everything(client, booking, db_session):
    response = client.post("/api/v1/assessments", json=assessment_body(), headers=booking)
    assert response.status_code == 201, response.text
    body = response.json()
    assert RESULT_FIELDS <= set(body)
    assert body["category"] == "safe" and body["rule"] == "within_margins"
    assert "would tip at" in body["reason"] and "from rest" in body["reason"]
    assert body["status"] == "pending"
    assert body["model"] == "3d-analytic" and body["formulation"] == "impulse"
    assert body["safety_margin_deg"] == 5.0 and body["design_bump_height_m"] == 0.05
    assert body["phi0_deg"] < body["phi1_deg"] < body["phi2_deg"] < 90.0
    assert body["tilt_margin_deg"] == pytest.approx(90.0 - body["phi2_deg"])
    assert body["bump_margin_m"] == pytest.approx(body["critical_bump_height_m"] - 0.05)
    assert body["worse_side"] in ("left", "right", "either")
    # Level ground: the normal forces carry the whole unit.
    total_weight = (9000.0 + 60000.0) * 9.81
    forces = body["normal_force_a_n"] + body["normal_force_b_n"] + body["normal_force_c_n"]
    assert forces == pytest.approx(total_weight, rel=1e-3)
    assert body["created_by"] == "api-key:booking-system"
    assert body["booking_ref"] == "BK-1001"
    assert response.headers["Location"] == f"/api/v1/assessments/{body['id']}"

    inputs = body["inputs"]
    assert inputs["trailer_type"]["id"] == HOUCON_40FT
    assert inputs["trailer_type"]["swl_kg"] == 120000.0
    assert inputs["trailer_type"]["data_source"].startswith("representative")
    assert inputs["cargo"]["mass_kg"] == 60000.0 and inputs["cargo"]["id"] == body["cargo_id"]
    assert inputs["design_bump_height_m"] == 0.05 and inputs["safety_margin_deg"] == 5.0

    stored = db_session.get(Assessment, body["id"])
    assert stored.category == "safe" and stored.booking_ref == "BK-1001"
    assert stored.trailer_type_id == HOUCON_40FT
    # No site named: the default site, in the column as in the answer.
    assert stored.site_id == body["site_id"] == body["site"]["id"] == LEVEL_QUAY
    assert db_session.get(Cargo, body["cargo_id"]).description == "Diesel generator set"
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "assessment.created")).one()
    assert event.actor == "api-key:booking-system" and event.entity_id == str(body["id"])

    fetched = client.get(f"/api/v1/assessments/{body['id']}", headers=booking)
    assert fetched.status_code == 200
    assert fetched.json() == body


def test_the_same_stored_cargo_on_several_trailers(client, booking):
    stored = client.post("/api/v1/cargo", json=cargo(), headers=booking).json()
    ids = set()
    for trailer in (HOUCON_40FT, CIMIC_72FT):
        response = client.post(
            "/api/v1/assessments", json={"trailer_type_id": trailer, "cargo_id": stored["id"]}, headers=booking
        )
        assert response.status_code == 201, response.text
        assert response.json()["cargo_id"] == stored["id"]
        assert response.json()["inputs"]["cargo"]["booking_ref"] == "BK-1001"
        ids.add(response.json()["id"])
    assert len(ids) == 2


@pytest.mark.parametrize(
    "body,category,rule",
    [
        (assessment_body(HOUCON_40FT), "safe", "within_margins"),
        (assessment_body(HOUCON_30FT), "critical", "tilt_margin_below_safety_margin"),
        (assessment_body(HOUCON_40FT, mass_kg=130000.0), "unsafe", "over_swl"),
        (assessment_body(HOUCON_40FT, height_m=6.0, cg_height_above_deck_m=4.5), "unsafe", "rollover_at_design_bump"),
    ],
)
def test_categories_and_their_rules(client, booking, body, category, rule):
    response = client.post("/api/v1/assessments", json=body, headers=booking)
    assert response.status_code == 201, response.text
    assert (response.json()["category"], response.json()["rule"]) == (category, rule)
    assert response.json()["reason"]


def test_site_defaults_and_per_request_margins(client, booking, app):
    explicit = {**assessment_body(), "design_bump_height_m": 0.02, "safety_margin_deg": 12.0, "formulation": "thesis"}
    body = client.post("/api/v1/assessments", json=explicit, headers=booking).json()
    assert (body["design_bump_height_m"], body["safety_margin_deg"], body["formulation"]) == (0.02, 12.0, "thesis")
    assert body["inputs"]["safety_margin_deg"] == 12.0


def test_the_default_sites_figures_are_the_defaults(client, booking, admin):
    default = client.get("/api/v1/sites", headers=booking).json()[0]
    assert default["is_default"]
    edited = {key: default[key] for key in ("name", "heel_deg", "slope_deg", "turn_radius_m", "towing_speed_kmh",
                                             "wind_speed_ms", "route", "note", "data_source", "is_default")}
    new = client.put(f"/api/v1/sites/{default['id']}", headers=admin,
                     json={**edited, "safety_margin_deg": 7.5, "design_bump_height_m": 0.03})
    assert new.status_code == 200, new.text
    body = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    assert (body["safety_margin_deg"], body["design_bump_height_m"]) == (7.5, 0.03)
    assert body["site"] == {"id": new.json()["id"], "version": 2, "name": default["name"]}


@pytest.mark.parametrize(
    "body,field",
    [
        (assessment_body(cg_height_above_deck_m=3.5), "cargo.cg_height_above_deck_m"),  # CG above the box
        (assessment_body(length_m=14.0, cg_from_rear_m=6.6), "cargo.length_m"),  # longer than 12.2 m + 1.5 m overhang
        (assessment_body(width_m=4.7), "cargo.width_m"),  # wider than 2.6 m + 2 × 1 m overhang
        (assessment_body(cg_from_rear_m=1.0), "cargo.cg_from_rear_m"),  # overhangs the rear by 2 m
        (assessment_body(cg_lateral_offset_m=1.2), "cargo.cg_lateral_offset_m"),  # overhangs the side by 1.15 m
        (assessment_body(mass_kg=-5.0), "cargo.mass_kg"),
        (assessment_body(mass_kg="heavy"), "cargo.mass_kg"),
        (assessment_body(mass_kg=None), "cargo.mass_kg"),
        (assessment_body(inertia_kgm2=[1.0, 1.0, 5.0]), "cargo.inertia_kgm2"),
        (assessment_body(colour="red"), "cargo.colour"),
        ({**assessment_body(), "design_bump_height_m": 0.0}, "design_bump_height_m"),
        ({**assessment_body(), "design_bump_height_m": 2.0}, "design_bump_height_m"),
        ({**assessment_body(), "safety_margin_deg": -1.0}, "safety_margin_deg"),
        ({**assessment_body(), "formulation": "magic"}, "formulation"),
        ({"trailer_type_id": HOUCON_40FT}, "cargo"),
        ({**assessment_body(), "cargo_id": 1}, "cargo"),
        ({"cargo": cargo()}, "trailer_type_id"),
    ],
)
def test_impossible_input_is_422_naming_the_field_and_stores_nothing(client, booking, db_session, body, field):
    assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, "validation_error", field)
    assert _count(db_session, Assessment) == 0
    assert _count(db_session, Cargo) == 0
    assert db_session.scalars(select(AuditEvent.action).where(AuditEvent.entity.not_in(("api_key", "user")))).all() == []


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_numbers_are_refused(client, booking, db_session, literal):
    raw = (
        '{"trailer_type_id": 2, "cargo": {"mass_kg": %s, "length_m": 6, "width_m": 2.5, "height_m": 3,'
        ' "cg_lateral_offset_m": 0, "cg_from_rear_m": 5, "cg_height_above_deck_m": 1.5}}' % literal
    )
    response = client.post("/api/v1/assessments", content=raw, headers={**booking, "Content-Type": "application/json"})
    assert_error(response, 422, field="cargo.mass_kg")
    assert _count(db_session, Cargo) == 0


def test_unknown_trailer_or_cargo_is_404(client, booking):
    assert_error(client.post("/api/v1/assessments", json=assessment_body(9999), headers=booking), 404, "not_found")
    response = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo_id": 9999}, headers=booking)
    assert_error(response, 404, "not_found")
    assert_error(client.get("/api/v1/assessments/9999", headers=booking), 404, "not_found")


def test_a_failure_after_the_cargo_was_written_leaves_nothing_behind(client, booking, db_session, monkeypatch):
    from app.services import assessments

    def audit_fails(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(assessments, "record_event", audit_fails)
    with pytest.raises(RuntimeError):
        client.post("/api/v1/assessments", json=assessment_body(), headers=booking)
    assert _count(db_session, Cargo) == 0
    assert _count(db_session, Assessment) == 0


def test_list_filters_and_paginates(client, booking, approver):
    made = []
    for body in (
        assessment_body(HOUCON_40FT, booking_ref="BK-A"),
        assessment_body(HOUCON_30FT, booking_ref="BK-A"),
        assessment_body(HOUCON_40FT, booking_ref="BK-B", mass_kg=130000.0),
        assessment_body(CIMIC_72FT, booking_ref="BK-C", cg_from_rear_m=7.0),  # at 5 m it overloads the running gear
    ):
        made.append(client.post("/api/v1/assessments", json=body, headers=booking).json())
    client.post(f"/api/v1/assessments/{made[3]['id']}/approve", json={"comment": "fine"}, headers=approver)

    def ids(query: str) -> list[int]:
        response = client.get(f"/api/v1/assessments{query}", headers=booking)
        assert response.status_code == 200, response.text
        return [item["id"] for item in response.json()["items"]]

    newest_first = [a["id"] for a in reversed(made)]
    assert ids("") == newest_first
    assert ids("?category=safe") == [made[3]["id"], made[0]["id"]]
    assert ids("?category=critical") == [made[1]["id"]]
    assert ids("?category=unsafe") == [made[2]["id"]]
    assert ids("?status=approved") == [made[3]["id"]]
    assert ids("?status=pending") == newest_first[1:]
    assert ids(f"?trailer_type_id={HOUCON_40FT}") == [made[2]["id"], made[0]["id"]]
    assert ids("?booking_ref=BK-A") == [made[1]["id"], made[0]["id"]]
    assert ids("?booking_ref=BK-A&category=critical") == [made[1]["id"]]
    assert ids("?booking_ref=nothing") == []

    page = client.get("/api/v1/assessments?limit=2&offset=1", headers=booking).json()
    assert page["total"] == 4 and page["limit"] == 2 and page["offset"] == 1
    assert [item["id"] for item in page["items"]] == newest_first[1:3]

    assert_error(client.get("/api/v1/assessments?limit=0", headers=booking), 422, field="query.limit")
    assert_error(client.get("/api/v1/assessments?limit=1000", headers=booking), 422, field="query.limit")
    assert_error(client.get("/api/v1/assessments?category=fine", headers=booking), 422, field="query.category")
    assert_error(client.get("/api/v1/assessments?status=done", headers=booking), 422, field="query.status")


def test_trailer_filter_finds_assessments_of_every_version(client, booking, admin):
    from .helpers import trailer_body

    first = client.post("/api/v1/assessments", json=assessment_body(HOUCON_40FT), headers=booking).json()
    edited = trailer_body(name="Houcon RR-GC-40ft/120t", swl_kg=115000.0)
    new_id = client.put(f"/api/v1/trailer-types/{HOUCON_40FT}", json=edited, headers=admin).json()["id"]
    second = client.post("/api/v1/assessments", json=assessment_body(new_id), headers=booking).json()
    for trailer_id in (HOUCON_40FT, new_id):
        listed = client.get(f"/api/v1/assessments?trailer_type_id={trailer_id}", headers=booking).json()
        assert [item["id"] for item in listed["items"]] == [second["id"], first["id"]]
    assert client.get("/api/v1/assessments?trailer_type_id=9999", headers=booking).json()["total"] == 0


def test_site_filter_finds_assessments_of_every_version_of_that_site(client, booking, admin, db_session):
    level = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    first = client.post("/api/v1/assessments", json={**assessment_body(), "site_id": STERN_RAMP}, headers=booking).json()
    assert first["site_id"] == STERN_RAMP and db_session.get(Assessment, first["id"]).site_id == STERN_RAMP
    ramp = client.get(f"/api/v1/sites/{STERN_RAMP}", headers=booking).json()
    edited = {key: ramp[key] for key in SiteIn.model_fields}
    new_id = client.put(f"/api/v1/sites/{STERN_RAMP}", json={**edited, "heel_deg": 0.5}, headers=admin).json()["id"]
    second = client.post("/api/v1/assessments", json={**assessment_body(), "site_id": new_id}, headers=booking).json()
    assert second["site_id"] == new_id and db_session.get(Assessment, second["id"]).site_id == new_id

    def ids(query: str) -> list[int]:
        response = client.get(f"/api/v1/assessments{query}", headers=booking)
        assert response.status_code == 200, response.text
        return [item["id"] for item in response.json()["items"]]

    for site_id in (STERN_RAMP, new_id):
        assert ids(f"?site_id={site_id}") == [second["id"], first["id"]]
    assert ids(f"?site_id={LEVEL_QUAY}") == [level["id"]]
    assert ids(f"?site_id={new_id}&trailer_type_id={HOUCON_30FT}") == []
    assert ids(f"?site_id={STERN_RAMP}&trailer_type_id={HOUCON_40FT}") == [second["id"], first["id"]]
    assert ids("?site_id=9999") == []


@pytest.mark.parametrize("value", ["ramp", "0", "-1", "1.5", ""])
def test_a_site_filter_that_is_no_id_is_a_422_naming_it(client, booking, value):
    assert_error(client.get("/api/v1/assessments", params={"site_id": value}, headers=booking),
                 422, "validation_error", field="query.site_id")


def test_approve_records_who_when_and_why_and_then_nothing_changes(client, booking, approver, api_keys, db_session):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    response = client.post(
        f"/api/v1/assessments/{created['id']}/approve", json={"comment": "Lashing checked"}, headers=approver
    )
    assert response.status_code == 200, response.text
    approved = response.json()
    assert approved["status"] == "approved"
    assert approved["decided_by"] == "api-key:superintendent"
    assert approved["decision_comment"] == "Lashing checked"
    assert approved["decided_at"] is not None
    assert approved["updated_at"] >= created["updated_at"]
    assert approved["phi2_deg"] == created["phi2_deg"] and approved["inputs"] == created["inputs"]

    for action, key in (("approve", "approver2"), ("reject", "approver2"), ("approve", "admin"), ("reject", "approver")):
        again = client.post(
            f"/api/v1/assessments/{created['id']}/{action}", json={"comment": "second opinion"}, headers=api_keys[key]
        )
        error = assert_error(again, 409, "conflict")
        assert "approved" in error["message"]
    final = client.get(f"/api/v1/assessments/{created['id']}", headers=booking).json()
    assert final == approved

    events = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "assessment.approved")).all()
    assert [(e.actor, e.details["comment"]) for e in events] == [("api-key:superintendent", "Lashing checked")]


def test_reject_needs_a_comment_and_is_final(client, booking, approver, db_session):
    created = client.post("/api/v1/assessments", json=assessment_body(HOUCON_30FT), headers=booking).json()
    assert_error(client.post(f"/api/v1/assessments/{created['id']}/reject", json={}, headers=approver), 422, field="comment")
    assert_error(
        client.post(f"/api/v1/assessments/{created['id']}/reject", json={"comment": "   "}, headers=approver),
        422,
        field="comment",
    )
    response = client.post(
        f"/api/v1/assessments/{created['id']}/reject", json={"comment": "Margin too small; use the 62 ft"}, headers=approver
    )
    assert response.status_code == 200
    assert response.json()["status"] == "rejected"
    assert response.json()["decision_comment"] == "Margin too small; use the 62 ft"
    assert_error(client.post(f"/api/v1/assessments/{created['id']}/approve", json={}, headers=approver), 409)
    event = db_session.scalars(select(AuditEvent).where(AuditEvent.action == "assessment.rejected")).one()
    assert event.actor == "api-key:superintendent"


def test_decisions_on_unknown_assessments_are_404(client, approver):
    assert_error(client.post("/api/v1/assessments/9999/approve", json={}, headers=approver), 404)
    assert_error(client.post("/api/v1/assessments/9999/reject", json={"comment": "no"}, headers=approver), 404)


def test_approve_without_a_body_is_allowed(client, booking, approver):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    response = client.post(f"/api/v1/assessments/{created['id']}/approve", headers=approver)
    assert response.status_code == 200
    assert response.json()["decision_comment"] == ""
