"""Issue 25 row 12: who may read what (docs/design.md, "Who may read what"). One terminal is one
tenant: every booking key reads every record, whoever made it; webhooks are the admins'."""

from __future__ import annotations

from .helpers import assessment_body


def test_a_booking_key_reads_the_records_another_booking_key_made(app, client, booking, new_api_key):
    yard_system = new_api_key(app, "yard-system", "booking")
    created = client.post("/api/v1/assessments", headers=booking, json=assessment_body(booking_ref="BK-TEN-1"))
    assert created.status_code == 201
    assessment_id, cargo_id = created.json()["id"], created.json()["cargo_id"]
    assert client.get(f"/api/v1/assessments/{assessment_id}", headers=yard_system).status_code == 200
    assert client.get(f"/api/v1/cargo/{cargo_id}", headers=yard_system).status_code == 200
    listed = client.get("/api/v1/assessments", headers=yard_system, params={"booking_ref": "BK-TEN-1"}).json()
    assert [item["id"] for item in listed["items"]] == [assessment_id]
    assert [c["id"] for c in client.get("/api/v1/cargo", headers=yard_system).json()["items"]] == [cargo_id]


def test_the_catalogue_is_read_by_every_booking_key_and_written_by_admins(client, booking, admin):
    assert client.get("/api/v1/trailer-types", headers=booking).status_code == 200
    assert client.get("/api/v1/sites", headers=booking).status_code == 200
    body = client.get("/api/v1/sites/1", headers=admin).json()
    for name in ("id", "site_key", "version", "is_current", "created_by", "created_at"):
        body.pop(name)
    assert client.put("/api/v1/sites/1", headers=booking, json=body).status_code == 403
    assert client.put("/api/v1/sites/1", headers=admin, json=body).status_code == 200


def test_webhooks_are_read_by_admins_only(client, booking, approver, admin):
    for key in (booking, approver):
        assert client.get("/api/v1/webhooks", headers=key).status_code == 403
    assert client.get("/api/v1/webhooks", headers=admin).status_code == 200
