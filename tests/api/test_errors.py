from .helpers import assert_error, assessment_body


def test_malformed_json_is_400_in_the_error_shape_naming_no_field(client, booking):
    # It used to be a 422 naming the character offset ("22") as if it were a field.
    response = client.post(
        "/api/v1/assessments", content="{not json", headers={**booking, "Content-Type": "application/json"}
    )
    error = assert_error(response, 400, "malformed_json")
    assert "JSON" in error["message"]
    assert error["fields"] == []


def test_a_body_that_is_not_an_object_is_422(client, booking):
    assert_error(client.post("/api/v1/assessments", json=[1, 2], headers=booking), 422, "validation_error")


def test_several_problems_are_all_named(client, booking):
    body = assessment_body(mass_kg="x", length_m=None)
    error = assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422)
    named = {item["field"] for item in error["fields"]}
    assert {"cargo.mass_kg", "cargo.length_m"} <= named


def test_an_unknown_field_is_named(client, booking):
    body = {**assessment_body(), "safety_margin": 5}
    error = assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, field="safety_margin")
    assert error["fields"][0]["reason"] == "is not a known field"


def test_every_error_status_uses_the_shape(client, booking, approver):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    client.post(f"/api/v1/assessments/{created['id']}/approve", json={}, headers=approver)
    assert_error(client.get("/api/v1/assessments"), 401, "not_authenticated")
    assert_error(client.post(f"/api/v1/assessments/{created['id']}/approve", headers=booking), 403, "permission_denied")
    assert_error(client.get("/api/v1/assessments/77777", headers=booking), 404, "not_found")
    assert_error(client.post(f"/api/v1/assessments/{created['id']}/approve", headers=approver), 409, "conflict")
    assert_error(client.post("/api/v1/assessments", json={}, headers=booking), 422, "validation_error")


def test_an_unexpected_failure_is_a_500_in_the_same_shape(app, booking, monkeypatch):
    from fastapi.testclient import TestClient

    from app.services import trailers

    def broken(*args, **kwargs):
        raise RuntimeError("unexpected")

    monkeypatch.setattr(trailers, "list_trailer_types", broken)
    with TestClient(app, raise_server_exceptions=False) as client:
        error = assert_error(client.get("/api/v1/trailer-types", headers=booking), 500, "internal_error")
    assert "unexpected" not in error["message"]  # internals stay in the log


def test_a_failing_commit_is_an_error_answer_not_a_success(app, booking, db_session):
    from fastapi.testclient import TestClient
    from sqlalchemy import func, select
    from sqlalchemy.orm import Session

    from app.models import Cargo

    from .helpers import cargo

    class CommitFails(Session):
        def commit(self):
            raise RuntimeError("the disk is full")

    app.state.session_factory.configure(class_=CommitFails)
    with TestClient(app, raise_server_exceptions=False) as client:
        response = client.post("/api/v1/cargo", json=cargo(), headers=booking)
    assert_error(response, 500, "internal_error")
    assert db_session.scalar(select(func.count()).select_from(Cargo)) == 0


def test_numbers_must_be_json_numbers(client, booking):
    for value in (True, "60000", "60 t"):
        body = assessment_body(mass_kg=value)
        assert_error(client.post("/api/v1/assessments", json=body, headers=booking), 422, field="cargo.mass_kg")
    assert client.post("/api/v1/assessments", json=assessment_body(mass_kg=60000), headers=booking).status_code == 201


def test_ids_must_be_whole_json_numbers(client, booking):
    for value in (True, "2", 2.5, 0):
        body = {**assessment_body(), "trailer_type_id": value}
        assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), 422, field="trailer_type_id")


def test_ids_and_offsets_beyond_64_bits_are_422_not_a_database_error(client, booking):
    huge = 2**63
    assert_error(client.get(f"/api/v1/assessments/{huge}", headers=booking), 422, field="path.assessment_id")
    assert_error(client.get(f"/api/v1/cargo/{huge}", headers=booking), 422, field="path.cargo_id")
    assert_error(client.get(f"/api/v1/assessments?offset={huge}", headers=booking), 422, field="query.offset")
    assert_error(client.get(f"/api/v1/assessments?trailer_type_id={huge}", headers=booking), 422, field="query.trailer_type_id")
    body = {**assessment_body(), "trailer_type_id": huge}
    assert_error(client.post("/api/v1/evaluate", json=body, headers=booking), 422, field="trailer_type_id")
