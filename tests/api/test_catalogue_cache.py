"""The per-process copies of trailer type and site versions, the default site and the
active webhook endpoints (app.services.catalogue_cache): a change made through one worker
process is seen by the next request of every other, on SQLite and PostgreSQL.

Two apps on one database stand for two worker processes: each has its own engine, and so
its own copies."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import func, select

from app.main import create_app
from app.models import WebhookDelivery

from tests.conftest import create_api_key_headers, make_settings
from .helpers import HOUCON_40FT, STERN_RAMP, assessment_body, trailer_body
from .test_sites import site_body


@pytest.fixture
def two_workers(database_url):
    first, second = create_app(make_settings(database_url)), create_app(make_settings(database_url))
    with TestClient(first) as one, TestClient(second) as other:
        yield first, one, other


@pytest.fixture
def keys(two_workers):
    app, _, _ = two_workers
    return {role: create_api_key_headers(app, f"cache-{role}", role) for role in ("booking", "admin")}


def _assess(client, keys, **changes) -> dict:
    response = client.post("/api/v1/assessments", headers=keys["booking"], json={**assessment_body(), **changes})
    assert response.status_code == 201, response.text
    return response.json()


def test_a_trailer_type_edited_in_one_worker_is_superseded_in_the_other_at_once(two_workers, keys):
    _, one, other = two_workers
    _assess(other, keys)  # the other worker keeps the version it read
    edited = one.put(f"/api/v1/trailer-types/{HOUCON_40FT}", headers=keys["admin"],
                     json=trailer_body(name="Houcon RR-GC-40ft/120t", swl_kg=110000.0))
    assert edited.status_code == 200, edited.text
    refused = other.post("/api/v1/assessments", headers=keys["booking"], json=assessment_body())
    assert refused.status_code == 409
    assert refused.json()["error"]["code"] == "superseded"
    assert _assess(other, keys, trailer_type_id=edited.json()["id"])["trailer_type_id"] == edited.json()["id"]


def test_a_new_default_site_set_in_one_worker_is_the_other_workers_default_at_once(two_workers, keys):
    _, one, other = two_workers
    before = _assess(other, keys)["site_id"]
    made = one.post("/api/v1/sites", headers=keys["admin"], json=site_body(name="New default quay", is_default=True))
    assert made.status_code == 201, made.text
    assert made.json()["id"] != before
    assert _assess(other, keys)["site_id"] == made.json()["id"]
    # And a site named by id is the version stored, in either worker.
    assert _assess(other, keys, site_id=STERN_RAMP)["site_id"] == STERN_RAMP


def test_an_endpoint_registered_or_paused_in_one_worker_is_seen_by_the_others_next_assessment(two_workers, keys):
    app, one, other = two_workers

    def deliveries() -> int:
        with app.state.session_factory() as session:
            return session.scalar(select(func.count()).select_from(WebhookDelivery))

    _assess(other, keys)
    assert deliveries() == 0
    registered = one.post("/api/v1/webhooks", headers=keys["admin"], json={
        "url": "https://receiver.example.com/hook", "events": ["assessment.created"],
        "secret": "a-long-enough-secret-0123456789"})
    assert registered.status_code == 201, registered.text
    _assess(other, keys)
    assert deliveries() == 1
    paused = one.patch(f"/api/v1/webhooks/{registered.json()['id']}", headers=keys["admin"], json={"active": False})
    assert paused.status_code == 200, paused.text
    _assess(other, keys)
    assert deliveries() == 1


def test_what_a_transaction_that_edits_the_catalogue_reads_is_not_kept(two_workers, keys):
    """A transaction that changes the catalogue neither uses nor keeps copies: it may roll
    back, and the next committed change brings the count of changes back to what the
    copies would be labelled with."""
    from app.services import trailers
    from app.services.actors import Actor
    from app.services.errors import Superseded

    app, one, _ = two_workers
    _assess(one, keys)
    admin = Actor(kind="user", name="cache-admin", role="admin")
    with app.state.session_factory() as session:
        trailers.update_trailer_type(session, HOUCON_40FT, actor=admin,
                                     values=trailer_body(name="Houcon RR-GC-40ft/120t", swl_kg=90000.0))
        with pytest.raises(Superseded):
            trailers.get_current_trailer_type(session, HOUCON_40FT)
        session.rollback()
    # One committed change, as many as the rolled-back one made.
    made = one.post("/api/v1/sites", headers=keys["admin"], json=site_body(name="Quay 9"))
    assert made.status_code == 201, made.text
    assert _assess(one, keys)["trailer_type_id"] == HOUCON_40FT


def test_ids_that_name_no_record_are_not_kept(two_workers, keys):
    from app.services import catalogue_cache

    app, one, _ = two_workers
    _assess(one, keys)
    kept = len(catalogue_cache._copies[app.state.engine].values)
    for missing in range(900_001, 900_041):
        assert one.post("/api/v1/assessments", headers=keys["booking"],
                        json={**assessment_body(), "trailer_type_id": missing}).status_code == 404
    assert len(catalogue_cache._copies[app.state.engine].values) == kept
