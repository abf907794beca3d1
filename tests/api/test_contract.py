"""The integrator's contract (issue 23): the document is valid and typed, and the service
does what it says: operation ids, named enums, declared answers and headers, keys, ETags,
gzip, idempotent POSTs and the report for an API key. On SQLite and PostgreSQL."""

import gzip

import pytest
from openapi_spec_validator import validate
from sqlalchemy import func, select

from app.models import Assessment, Cargo
from app.openapi import load_examples

from .helpers import GENERATOR, HOUCON_40FT, assert_error, assessment_body

OPERATIONS = {
    "listTrailerTypes", "createTrailerType", "getTrailerType", "updateTrailerType", "listSites", "createSite",
    "getSite", "updateSite", "createCargo", "listCargo", "getCargo", "createAssessment", "listAssessments",
    "getAssessment", "approveAssessment", "rejectAssessment", "getAssessmentReportPdf", "getAssessmentReportHtml",
    "evaluateAssessment", "listTrailerOptions", "listWebhooks", "createWebhook",
    "changeWebhook", "getWebhook", "rotateWebhookSecret", "sendTestWebhookEvent", "listWebhookDeliveries",
    "redeliverWebhookDelivery", "getHealth", "getServerHealth", "getReadiness", "createScreening",
    "listScreenings", "getScreening", "assessScreeningRows",
}


def _operations(document):
    for path, item in document["paths"].items():
        for method, operation in item.items():
            yield path, method, operation


@pytest.fixture
def document(client):
    return client.get("/openapi.json").json()


def test_the_document_is_valid_openapi(document):
    validate(document)


def test_every_operation_has_a_short_id_a_tag_a_summary_and_its_own_answers(document):
    assert {operation["operationId"] for _, _, operation in _operations(document)} == OPERATIONS
    for path, method, operation in _operations(document):
        assert operation["tags"] and operation["summary"], (path, method)
        answers = operation["responses"]
        assert {"405", "500", "503"} <= set(answers), (path, method)
        for status, answer in answers.items():
            assert "X-Request-ID" in answer["headers"], (path, method, status)
        takes_key = bool(operation.get("security"))
        assert ("401" in answers) == takes_key, (path, method)
        has_body = "requestBody" in operation
        assert ({"400", "413", "415"} <= set(answers)) == has_body, (path, method)
        assert ("404" in answers) == ("{" in path or operation["operationId"] in
                                      {"createAssessment", "evaluateAssessment", "listTrailerOptions"}), (path, method)
        if method == "get" and takes_key:
            assert "ETag" in answers["200"]["headers"] and "304" in answers, (path, method)
        if operation["operationId"].startswith("create"):
            assert "Location" in answers["201"]["headers"], path
            assert "Idempotent-Replayed" in answers["200"]["headers"], path
    health = document["paths"]["/healthz"]["get"]["responses"]
    assert set(health) == {"200", "405", "500", "503"}


def test_each_concept_is_one_named_enum(document):
    schemas = document["components"]["schemas"]
    for name in ("Category", "AssessmentStatus", "Rule", "Side", "WorseSide", "Formulation", "ErrorCode", "WebhookEvent"):
        assert "enum" in schemas[name], name
    text = str(document)
    # No inline copy of an enum is left beside the named one.
    assert text.count("['safe', 'critical', 'unsafe']") == 1
    assert text.count("['impulse', 'exact', 'thesis']") == 1
    assert text.count("['pending', 'approved', 'rejected']") == 1
    assert schemas["TrailerOptionOut"]["properties"]["worse_side"]["anyOf"][0] == {"$ref": "#/components/schemas/WorseSide"}
    assert schemas["ErrorBody"]["properties"]["code"] == {"$ref": "#/components/schemas/ErrorCode"}


def test_the_physics_enums_are_the_cores_own_and_stored_as_their_values(document, client, booking, db_session):
    from rollover_core.assessment import types as core

    from app import schemas

    for name in ("Category", "Rule", "WorseSide", "Formulation"):
        assert getattr(schemas, name) is getattr(core, name), name
    side = document["components"]["schemas"]["SideResult"]["properties"]["side"]
    assert side == {"$ref": "#/components/schemas/Side"}
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    stored = db_session.execute(select(Assessment.category, Assessment.formulation)
                                .where(Assessment.id == created["id"])).one()
    assert tuple(stored) == ("safe", "impulse") == (created["category"], created["formulation"])


def test_the_document_says_what_the_service_refuses(document, client, booking, admin):
    schemas = document["components"]["schemas"]
    heel = schemas["ConditionsIn"]["properties"]["heel_deg"]
    assert heel["type"] == "number" and "anyOf" not in heel and "default" not in heel
    body = assessment_body()
    body["conditions"] = {"heel_deg": None}
    assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), 422, field="conditions.heel_deg")
    turn = schemas["ConditionsIn"]["properties"]["turn_radius_m"]
    assert {"type": "null"} in turn["anyOf"]
    body["conditions"] = {"turn_radius_m": None}
    assert client.post("/api/v1/evaluate", json=body, headers=booking).status_code == 200

    assert schemas["CargoIn"]["properties"]["cg_from_rear_m"]["exclusiveMinimum"] == 0
    assert schemas["TrailerTypeIn"]["properties"]["pivot_from_rear_m"]["exclusiveMinimum"] == 0
    assert "pattern" in schemas["CargoIn"]["properties"]["description"]
    assert schemas["RejectIn"]["required"] == ["comment"]
    approve = document["paths"]["/api/v1/assessments/{assessment_id}/approve"]["post"]["requestBody"]
    assert not approve.get("required") and approve["content"]["application/json"]["schema"] == {
        "$ref": "#/components/schemas/DecisionIn"}


def _count(session, model) -> int:
    return session.scalar(select(func.count()).select_from(model))


def test_a_cargo_post_with_a_key_stores_once(client, booking, db_session):
    headers = {**booking, "Idempotency-Key": "cargo-1"}
    first = client.post("/api/v1/cargo", json=GENERATOR, headers=headers)
    assert first.status_code == 201 and "Idempotent-Replayed" not in first.headers
    again = client.post("/api/v1/cargo", json=GENERATOR, headers=headers)
    assert again.status_code == 200 and again.headers["Idempotent-Replayed"] == "true"
    assert again.json() == first.json() and again.headers["Location"] == first.headers["Location"]
    assert _count(db_session, Cargo) == 1
    assert_error(client.post("/api/v1/cargo", json={**GENERATOR, "mass_kg": 1000.0}, headers=headers),
                 422, "idempotency_key_reused")
    assert _count(db_session, Cargo) == 1


def test_a_decision_with_a_key_is_replayed_instead_of_refused(client, booking, approver, db_session):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    path = f"/api/v1/assessments/{created['id']}/approve"
    headers = {**approver, "Idempotency-Key": "approve-1"}
    first = client.post(path, headers=headers)
    assert first.status_code == 200 and first.json()["status"] == "approved"
    again = client.post(path, headers=headers)
    assert again.status_code == 200 and again.headers["Idempotent-Replayed"] == "true"
    assert again.json() == first.json()
    # Without the key, deciding again is the usual 409; with another comment, a reused key.
    assert_error(client.post(path, headers=approver), 409, "conflict")
    assert_error(client.post(path, json={"comment": "other"}, headers=headers), 422, "idempotency_key_reused")
    other = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    reject = f"/api/v1/assessments/{other['id']}/reject"
    rejected = client.post(reject, json={"comment": "no lashing plan"}, headers={**approver, "Idempotency-Key": "r-1"})
    assert rejected.status_code == 200 and rejected.json()["status"] == "rejected"
    assert client.post(reject, json={"comment": "no lashing plan"},
                       headers={**approver, "Idempotency-Key": "r-1"}).headers["Idempotent-Replayed"] == "true"


def test_a_blank_rejection_is_refused_by_the_schema(client, booking, approver):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    for comment in ("", "   ", "\ufeff"):
        assert_error(client.post(f"/api/v1/assessments/{created['id']}/reject", json={"comment": comment},
                                 headers=approver), 422, field="comment")


def test_catalogue_entries_are_named_by_their_stable_keys(client, booking):
    trailer = client.get(f"/api/v1/trailer-types/{HOUCON_40FT}", headers=booking).json()
    site = client.get("/api/v1/sites", headers=booking).json()[0]
    body = {"trailer_type_key": trailer["type_key"], "site_key": site["site_key"], "cargo": GENERATOR}
    by_key = client.post("/api/v1/evaluate", json=body, headers=booking)
    assert by_key.status_code == 200, by_key.text
    assert (by_key.json()["trailer_type_id"], by_key.json()["site_id"]) == (HOUCON_40FT, site["id"])
    assert_error(client.post("/api/v1/evaluate", json={**body, "trailer_type_key": "no-such-type"}, headers=booking),
                 404, "not_found", field="type_key")
    assert_error(client.post("/api/v1/evaluate", json={**body, "trailer_type_id": HOUCON_40FT}, headers=booking),
                 422, field="trailer_type_id")
    options = client.post("/api/v1/evaluate/trailer-options", json={"site_key": site["site_key"], "cargo": GENERATOR},
                          headers=booking)
    assert options.status_code == 200 and options.json()["site"]["id"] == site["id"]


def test_a_stored_record_has_an_etag_and_is_not_sent_again_unchanged(client, booking, approver):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    path = f"/api/v1/assessments/{created['id']}"
    first = client.get(path, headers=booking)
    etag = first.headers["ETag"]
    assert etag.startswith('W/"')
    unchanged = client.get(path, headers={**booking, "If-None-Match": etag})
    assert unchanged.status_code == 304 and unchanged.content == b"" and unchanged.headers["ETag"] == etag
    client.post(f"{path}/approve", headers=approver)
    changed = client.get(path, headers={**booking, "If-None-Match": etag})
    assert changed.status_code == 200 and changed.headers["ETag"] != etag


def test_large_answers_are_gzipped(client, booking):
    response = client.get("/api/v1/trailer-types", headers={**booking, "Accept-Encoding": "gzip"})
    assert response.headers["Content-Encoding"] == "gzip"
    raw = client.get("/api/v1/trailer-types", headers={**booking, "Accept-Encoding": "identity"})
    assert "Content-Encoding" not in raw.headers and len(raw.content) > 1024
    small = client.get("/api/v1/healthz", headers={"Accept-Encoding": "gzip"})
    assert "Content-Encoding" not in small.headers
    assert gzip.compress(raw.content)  # the plain answer is the decoded one
    assert response.json() == raw.json()


def test_the_report_downloads_with_a_booking_key(client, booking, approver):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    path = f"/api/v1/assessments/{created['id']}/report.pdf"
    pdf = client.get(path, headers=booking)
    assert pdf.status_code == 200, pdf.text
    assert pdf.headers["Content-Type"] == "application/pdf" and pdf.content.startswith(b"%PDF")
    etag = pdf.headers["ETag"]
    assert client.get(path, headers={**booking, "If-None-Match": etag}).status_code == 304
    html = client.get(f"/api/v1/assessments/{created['id']}/report.html", headers=booking)
    assert html.status_code == 200 and "text/html" in html.headers["Content-Type"]
    assert f"{created['id']}" in html.text
    # A decision changes the report, and so its tag.
    client.post(f"/api/v1/assessments/{created['id']}/approve", headers=approver)
    assert client.get(path, headers={**booking, "If-None-Match": etag}).headers["ETag"] != etag
    assert_error(client.get(path), 401, "not_authenticated")
    assert_error(client.get("/api/v1/assessments/999999/report.pdf", headers=booking), 404, "not_found")


def test_a_request_that_is_not_http_gets_the_error_shape_from_the_server(database_url):
    import socket

    from tests.conftest import served

    with served(database_url) as base_url:
        host, port = base_url.removeprefix("http://").split(":")
        with socket.create_connection((host, int(port)), timeout=10) as connection:
            connection.sendall(b"GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\nBad Header Line\r\n\r\n")
            answer = b""
            while chunk := connection.recv(65536):
                answer += chunk
    head, _, body = answer.partition(b"\r\n\r\n")
    assert head.startswith(b"HTTP/1.1 400 ")
    assert b"content-type: application/json" in head.lower() and b"x-request-id: " in head.lower()
    error = __import__("json").loads(body)["error"]
    assert (error["status"], error["code"], error["fields"]) == (400, "bad_request", [])


def test_an_unreachable_database_is_a_503_with_retry_after(tmp_path, settings_for):
    from fastapi.testclient import TestClient

    from app.main import create_app

    blocker = tmp_path / "not-a-directory"
    blocker.write_text("a file where the database directory should be")
    app = create_app(settings_for(f"sqlite:///{blocker}/rollover.db"))
    with TestClient(app) as client:
        response = client.get("/api/v1/trailer-types", headers={"Authorization": "Bearer some-key"})
    assert_error(response, 503, "service_unavailable")
    assert int(response.headers["Retry-After"]) > 0


CREATES = {
    "createCargo": "/api/v1/cargo", "createSite": "/api/v1/sites", "createTrailerType": "/api/v1/trailer-types",
    "createWebhook": "/api/v1/webhooks", "createScreening": "/api/v1/screenings",
    "createAssessment": "/api/v1/assessments",
}


@pytest.mark.parametrize("operation", sorted(CREATES))
def test_every_create_answers_201_with_its_location_and_a_replay_200_with_the_same(operation, client, admin):
    path, body = CREATES[operation], load_examples()[operation]["request"]
    headers = {**admin, "Idempotency-Key": f"{operation}-once"}
    first = client.post(path, json=body, headers=headers)
    assert first.status_code == 201, first.text
    assert first.headers["Location"] == f"{path}/{first.json()['id']}"
    assert "Idempotent-Replayed" not in first.headers
    replay = client.post(path, json=body, headers=headers)
    assert replay.status_code == 200, replay.text
    assert replay.headers["Idempotent-Replayed"] == "true" and replay.headers["Location"] == first.headers["Location"]
    assert replay.json()["id"] == first.json()["id"]
    unkeyed = client.post(path, json={**body, "name": "Another one"} if "name" in body else body, headers=admin)
    assert unkeyed.status_code == 201 and unkeyed.json()["id"] != first.json()["id"]
    assert "Idempotent-Replayed" not in unkeyed.headers
