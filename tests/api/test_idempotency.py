from sqlalchemy import func, select

from app.models import Assessment, Cargo

from .helpers import HOUCON_30FT, assert_error, assessment_body


def _count(session, model) -> int:
    return session.scalar(select(func.count()).select_from(model))


def test_a_retry_with_the_same_key_returns_the_same_assessment(client, booking, db_session):
    headers = {**booking, "Idempotency-Key": "booking-4711-attempt"}
    first = client.post("/api/v1/assessments", json=assessment_body(), headers=headers)
    assert first.status_code == 201
    assert "Idempotent-Replayed" not in first.headers
    retry = client.post("/api/v1/assessments", json=assessment_body(), headers=headers)
    assert retry.status_code == 200
    assert retry.headers["Idempotent-Replayed"] == "true"
    assert retry.json() == first.json()
    assert _count(db_session, Assessment) == 1
    assert _count(db_session, Cargo) == 1


def test_the_same_key_with_a_different_body_is_refused(client, booking, db_session):
    headers = {**booking, "Idempotency-Key": "booking-4712"}
    first = client.post("/api/v1/assessments", json=assessment_body(), headers=headers).json()
    error = assert_error(
        client.post("/api/v1/assessments", json=assessment_body(mass_kg=61000.0), headers=headers),
        422,
        "idempotency_key_reused",
    )
    assert str(first["id"]) in error["message"]
    assert _count(db_session, Assessment) == 1


def test_keys_belong_to_their_caller(client, api_keys, db_session):
    key = {"Idempotency-Key": "shared-key-value"}
    one = client.post("/api/v1/assessments", json=assessment_body(), headers={**api_keys["booking"], **key}).json()
    other = client.post("/api/v1/assessments", json=assessment_body(), headers={**api_keys["approver"], **key})
    assert other.status_code == 201
    assert other.json()["id"] != one["id"]
    assert _count(db_session, Assessment) == 2


def test_without_a_key_every_post_is_a_new_assessment(client, booking, db_session):
    for _ in range(2):
        assert client.post("/api/v1/assessments", json=assessment_body(), headers=booking).status_code == 201
    assert _count(db_session, Assessment) == 2


def test_a_refused_request_does_not_use_up_its_key(client, booking):
    headers = {**booking, "Idempotency-Key": "first-try-was-wrong"}
    assert_error(client.post("/api/v1/assessments", json=assessment_body(mass_kg=-1.0), headers=headers), 422)
    assert client.post("/api/v1/assessments", json=assessment_body(), headers=headers).status_code == 201


def test_a_replay_still_answers_after_the_assessment_was_approved(client, booking, approver):
    headers = {**booking, "Idempotency-Key": "late-retry"}
    first = client.post("/api/v1/assessments", json=assessment_body(HOUCON_30FT), headers=headers).json()
    client.post(f"/api/v1/assessments/{first['id']}/approve", json={"comment": "ok"}, headers=approver)
    retry = client.post("/api/v1/assessments", json=assessment_body(HOUCON_30FT), headers=headers)
    assert retry.status_code == 200
    assert retry.json()["id"] == first["id"] and retry.json()["status"] == "approved"


def test_an_overlong_key_is_422(client, booking):
    headers = {**booking, "Idempotency-Key": "k" * 256}
    assert_error(client.post("/api/v1/assessments", json=assessment_body(), headers=headers), 422, field="header.idempotency-key")


def test_a_simultaneous_request_with_the_same_key_is_a_conflict_not_a_duplicate(client, booking, db_session, monkeypatch):
    from app.services import assessments

    headers = {**booking, "Idempotency-Key": "raced"}
    first = client.post("/api/v1/assessments", json=assessment_body(), headers=headers).json()
    # As if the other request had not committed yet when this one looked the key up.
    monkeypatch.setattr(assessments, "_stored_for_key", lambda *args: None)
    error = assert_error(client.post("/api/v1/assessments", json=assessment_body(), headers=headers), 409, "conflict")
    assert "retry" in error["message"]
    assert _count(db_session, Assessment) == 1
    assert _count(db_session, Cargo) == 1
    monkeypatch.undo()
    retry = client.post("/api/v1/assessments", json=assessment_body(), headers=headers)
    assert retry.status_code == 200 and retry.json()["id"] == first["id"]
