"""Issue 13 over the API, on SQLite and PostgreSQL: decision rules, the one set of input
limits, control characters and out-of-range ids."""

import json

import pytest

from app import limits
from app.models import Assessment, Cargo

from .helpers import CIMIC_62FT, HOUCON_30FT, HOUCON_40FT, assert_error, assessment_body, cargo, trailer_body

UNSAFE = assessment_body(HOUCON_40FT, mass_kg=130000.0)  # over the SWL
CRITICAL = assessment_body(HOUCON_30FT)


def _created(client, headers, body) -> dict:
    response = client.post("/api/v1/assessments", json=body, headers=headers)
    assert response.status_code == 201, response.text
    return response.json()


# --- Decisions ---------------------------------------------------------------------------


def test_an_unsafe_assessment_cannot_be_approved_only_rejected(client, booking, approver, db_session):
    unsafe = _created(client, booking, UNSAFE)
    assert unsafe["category"] == "unsafe"
    response = client.post(f"/api/v1/assessments/{unsafe['id']}/approve", json={"comment": "ok"}, headers=approver)
    error = assert_error(response, 409, "unsafe_cannot_be_approved")
    assert "Reject it" in error["message"] and "another trailer type" in error["message"]
    assert db_session.get(Assessment, unsafe["id"]).status == "pending"
    rejected = client.post(f"/api/v1/assessments/{unsafe['id']}/reject", json={"comment": "over SWL"}, headers=approver)
    assert rejected.status_code == 200 and rejected.json()["status"] == "rejected"


def test_approving_a_critical_assessment_needs_the_conditions(client, booking, approver):
    critical = _created(client, booking, CRITICAL)
    assert critical["category"] == "critical"
    for body in (None, {"comment": ""}, {"comment": "   "}):
        response = client.post(f"/api/v1/assessments/{critical['id']}/approve", json=body, headers=approver)
        assert "measures taken" in assert_error(response, 422, "validation_error", field="comment")["message"]
    approved = client.post(
        f"/api/v1/assessments/{critical['id']}/approve",
        json={"comment": "Ramp lip ground flat; escort at walking pace."},
        headers=approver,
    )
    assert approved.status_code == 200
    assert approved.json()["decision_comment"] == "Ramp lip ground flat; escort at walking pace."


def test_a_safe_assessment_is_approved_without_a_comment(client, booking, approver):
    safe = _created(client, booking, assessment_body())
    response = client.post(f"/api/v1/assessments/{safe['id']}/approve", headers=approver)
    assert response.status_code == 200 and response.json()["status"] == "approved"


@pytest.mark.parametrize("role", ["approver", "admin"])
def test_an_api_key_never_decides_its_own_assessment(client, api_keys, role, db_session):
    own = _created(client, api_keys[role], assessment_body())
    for decision in ("approve", "reject"):
        response = client.post(f"/api/v1/assessments/{own['id']}/{decision}", json={"comment": "mine"},
                               headers=api_keys[role])
        assert "someone else must approve or reject it" in assert_error(response, 403, "permission_denied")["message"]
    assert db_session.get(Assessment, own["id"]).status == "pending"
    other = "approver2" if role == "approver" else "approver"
    assert client.post(f"/api/v1/assessments/{own['id']}/approve", headers=api_keys[other]).status_code == 200


# --- One set of input limits ------------------------------------------------------------


def test_a_cargo_mass_of_1e20_kg_is_refused_and_nothing_is_stored(client, booking, db_session):
    response = client.post("/api/v1/assessments", json=assessment_body(mass_kg=1e20), headers=booking)
    assert_error(response, 422, "validation_error", field="cargo.mass_kg")
    assert_error(client.post("/api/v1/cargo", json=cargo(mass_kg=1e20), headers=booking), 422, field="mass_kg")
    assert db_session.query(Cargo).count() == 0
    assert db_session.query(Assessment).count() == 0


def test_every_wrong_field_is_reported_at_once(client, booking):
    body = assessment_body(mass_kg=1e20, height_m=0.0, cg_lateral_offset_m=9.0)
    body["design_bump_height_m"] = 5.0
    response = client.post("/api/v1/assessments", json=body, headers=booking)
    error = assert_error(response, 422, "validation_error")
    # The CG 1.5 m above the deck of a 0 m high cargo is above its top: said at once too.
    assert {item["field"] for item in error["fields"]} == {
        "cargo.mass_kg", "cargo.height_m", "cargo.cg_lateral_offset_m", "design_bump_height_m",
        "cargo.cg_height_above_deck_m",
    }


def test_problems_between_figures_are_reported_with_the_figures_own(client, booking, db_session):
    # A negative mass and a CG above the cargo's top, an impossible inertia: all three named.
    body = assessment_body(mass_kg=-5.0, height_m=3.0, cg_height_above_deck_m=3.5,
                           inertia_kgm2=[1.0, 1.0, 5.0])
    error = assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, "validation_error")
    reasons = {item["field"]: item["reason"] for item in error["fields"]}
    assert set(reasons) == {"cargo.mass_kg", "cargo.cg_height_above_deck_m", "cargo.inertia_kgm2"}
    assert "inside the cargo" in reasons["cargo.cg_height_above_deck_m"]
    assert "no rigid body" in reasons["cargo.inertia_kgm2"]
    standalone = assert_error(client.post("/api/v1/cargo", json=cargo(mass_kg=-5.0, height_m=3.0,
                                                                      cg_height_above_deck_m=3.5), headers=booking),
                              422, "validation_error")
    assert {item["field"] for item in standalone["fields"]} == {"mass_kg", "cg_height_above_deck_m"}
    assert db_session.query(Cargo).count() == 0


def test_trailer_type_figures_have_limits(client, admin):
    response = client.post("/api/v1/trailer-types", json=trailer_body(swl_kg=1e12, pivot_height_m=50.0), headers=admin)
    error = assert_error(response, 422, "validation_error")
    assert {item["field"] for item in error["fields"]} == {"swl_kg", "pivot_height_m"}


def test_the_openapi_document_states_the_limits(client):
    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    mass = schemas["CargoIn"]["properties"]["mass_kg"]
    assert (mass["minimum"], mass["maximum"]) == (limits.CARGO["mass_kg"].minimum, limits.CARGO["mass_kg"].maximum)
    swl = schemas["TrailerTypeIn"]["properties"]["swl_kg"]
    assert (swl["minimum"], swl["maximum"]) == (limits.TRAILER_TYPE["swl_kg"].minimum, limits.TRAILER_TYPE["swl_kg"].maximum)


def test_a_stored_cargo_outside_the_limits_is_refused_naming_cargo_id(client, booking, db_session):
    # A record from before the limits existed.
    stored = Cargo(description="old", booking_ref=None, mass_kg=1e20, length_m=6.0, width_m=2.5, height_m=3.0,
                   cg_lateral_offset_m=0.0, cg_from_rear_m=5.0, cg_height_above_deck_m=1.5, created_by="tests")
    db_session.add(stored)
    db_session.commit()
    response = client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo_id": stored.id},
                           headers=booking)
    assert "mass_kg" in assert_error(response, 422, field="cargo_id")["message"]


# --- Control characters (item 1) -------------------------------------------------------


@pytest.mark.parametrize("text", ["BK\x00-1", "BK\x07", "BK\ud800"])
def test_control_characters_in_bodies_are_422_naming_the_field(client, booking, admin, text, db_session):
    for path, body, field, headers in (
        ("/api/v1/assessments", assessment_body(booking_ref=text), "cargo.booking_ref", booking),
        ("/api/v1/assessments", assessment_body(description=f"gen {text}"), "cargo.description", booking),
        ("/api/v1/cargo", cargo(booking_ref=text), "booking_ref", booking),
        ("/api/v1/evaluate", assessment_body(description=text), "cargo.description", booking),
        ("/api/v1/trailer-types", trailer_body(name=f"Trailer {text}"), "name", admin),
    ):
        # As JSON escapes, the way a client sends a lone surrogate.
        response = client.post(path, content=json.dumps(body), headers={**headers, "Content-Type": "application/json"})
        assert_error(response, 422, "validation_error", field=field)
    assert db_session.query(Cargo).count() == 0


def test_control_characters_in_filters_and_comments_are_422(client, booking, approver):
    for path in ("/api/v1/assessments", "/api/v1/cargo"):
        response = client.get(path, params={"booking_ref": "BK\x00"}, headers=booking)
        assert_error(response, 422, "validation_error", field="query.booking_ref")
    made = _created(client, booking, assessment_body())
    response = client.post(f"/api/v1/assessments/{made['id']}/approve", json={"comment": "ok\x00"}, headers=approver)
    assert_error(response, 422, "validation_error", field="comment")
    # Tabs and line breaks are ordinary text.
    ok = client.post(f"/api/v1/assessments/{made['id']}/approve", json={"comment": "ok\n\tlashed"}, headers=approver)
    assert ok.status_code == 200


# --- Ids (item 2) ------------------------------------------------------------------------


@pytest.mark.parametrize("too_large", [2**31, 2**63, 10**30])
def test_ids_beyond_the_integer_keys_are_422_not_500(client, booking, too_large):
    for path in (f"/api/v1/assessments/{too_large}", f"/api/v1/cargo/{too_large}", f"/api/v1/trailer-types/{too_large}"):
        error = assert_error(client.get(path, headers=booking), 422, "validation_error")
        assert error["fields"][0]["field"].startswith("path.")
    assert_error(client.get("/api/v1/assessments", params={"trailer_type_id": too_large}, headers=booking),
                 422, field="query.trailer_type_id")
    assert_error(client.get("/api/v1/assessments", params={"site_id": too_large}, headers=booking),
                 422, field="query.site_id")
    assert_error(client.post("/api/v1/assessments", json={**assessment_body(), "trailer_type_id": too_large},
                             headers=booking), 422, field="trailer_type_id")
    assert_error(client.post("/api/v1/assessments", json={"trailer_type_id": HOUCON_40FT, "cargo_id": too_large},
                             headers=booking), 422, field="cargo_id")


def test_the_largest_id_is_simply_unknown(client, booking):
    largest = limits.MAX_RECORD_ID
    for path in (f"/api/v1/assessments/{largest}", f"/api/v1/cargo/{largest}", f"/api/v1/trailer-types/{largest}"):
        assert_error(client.get(path, headers=booking), 404, "not_found")
    body = client.get("/api/v1/assessments", params={"trailer_type_id": largest, "offset": largest}, headers=booking)
    assert body.status_code == 200 and body.json()["items"] == []
    body = client.get("/api/v1/assessments", params={"site_id": largest}, headers=booking)
    assert body.status_code == 200 and body.json()["total"] == 0
    response = client.post("/api/v1/assessments", json={"trailer_type_id": largest, "cargo": cargo()}, headers=booking)
    assert_error(response, 404, "not_found")
    assert client.post("/api/v1/assessments", json=assessment_body(CIMIC_62FT), headers=booking).status_code == 201
