"""Metrics, request ids and request log events, through HTTP on both databases."""

from __future__ import annotations

import logging

import orjson
import pytest
from fastapi.testclient import TestClient
from prometheus_client.parser import text_string_to_metric_families
from sqlalchemy import text

from app import metrics
from app.logs import JsonFormatter, RequestIdFilter, TextFormatter
from tests.api.helpers import HOUCON_40FT, cargo

METRICS_TOKEN = "metrics-token-0123456789abcdef"


@pytest.fixture
def metrics_app(database_url, settings_for):
    from app.main import create_app

    return create_app(settings_for(database_url, metrics_token=METRICS_TOKEN))


@pytest.fixture
def metrics_client(metrics_app):
    with TestClient(metrics_app) as client:
        yield client


def _samples(client) -> dict[tuple[str, tuple], float]:
    response = client.get("/metrics", headers={"Authorization": f"Bearer {METRICS_TOKEN}"})
    assert response.status_code == 200
    return {
        (sample.name, tuple(sorted(sample.labels.items()))): sample.value
        for family in text_string_to_metric_families(response.text)
        for sample in family.samples
    }


def _value(samples, name, **labels) -> float:
    return samples.get((name, tuple(sorted(labels.items()))), 0.0)


def test_metrics_count_requests_assessments_physics_and_database_errors(metrics_client, metrics_app, new_api_key):
    booking = new_api_key(metrics_app, "booking-system", "booking")
    approver = new_api_key(metrics_app, "superintendent", "approver")
    before = _samples(metrics_client)
    created = metrics_client.post("/api/v1/assessments", headers=booking,
                                  json={"trailer_type_id": HOUCON_40FT, "cargo": cargo()})
    assert created.status_code == 201
    category = created.json()["category"]
    metrics_client.post(f"/api/v1/assessments/{created.json()['id']}/approve", headers=approver, json={"comment": ""})
    assert metrics_client.get("/api/v1/assessments/999999", headers=booking).status_code == 404
    with metrics_app.state.engine.connect() as connection:
        with pytest.raises(Exception):
            connection.execute(text("SELECT * FROM no_such_table"))
    metrics.record_throttled_login()
    after = _samples(metrics_client)

    def grew(name, **labels) -> float:
        return _value(after, name, **labels) - _value(before, name, **labels)

    assert grew("rollover_http_requests_total", route="/api/v1/assessments", method="POST", status="201") == 1
    assert grew("rollover_http_requests_total", route="/api/v1/assessments/{assessment_id}", method="GET",
                status="404") == 1
    assert grew("rollover_http_request_duration_seconds_count", route="/api/v1/assessments", method="POST") == 1
    assert grew("rollover_assessments_total", event="created", category=category) == 1
    assert grew("rollover_assessments_total", event="approved", category=category) == 1
    # Once at creation, once at the decision, which adds the simulated tilt curve to the record.
    assert grew("rollover_physics_duration_seconds_count") == 2
    assert grew("rollover_physics_duration_seconds_sum") > 0
    assert sum(value for (name, _), value in after.items() if name == "rollover_database_errors_total") > sum(
        value for (name, _), value in before.items() if name == "rollover_database_errors_total")
    assert grew("rollover_throttled_logins_total") == 1


def test_an_assessment_that_is_rolled_back_is_not_counted(metrics_client, metrics_app):
    from app.services.actors import Actor
    from app.services.assessments import create_assessment

    before = _samples(metrics_client)
    with metrics_app.state.session_factory() as session:
        created = create_assessment(session, trailer_type_id=HOUCON_40FT, cargo=cargo(), actor=Actor(kind="api_key", name="b", role="booking"))
        session.rollback()
    after = _samples(metrics_client)
    key = ("rollover_assessments_total", tuple(sorted({"event": "created", "category": created.category}.items())))
    assert after.get(key, 0.0) == before.get(key, 0.0)


def test_metrics_need_the_token_when_one_is_set(metrics_client):
    assert metrics_client.get("/metrics").status_code == 401
    wrong = metrics_client.get("/metrics", headers={"Authorization": "Bearer not-the-token-at-all"})
    assert wrong.status_code == 401 and wrong.json()["error"]["code"] == "not_authenticated"


def test_without_a_token_metrics_are_for_loopback_clients_only(client):
    # The test client's address is "testclient", not a loopback address.
    response = client.get("/metrics")
    assert response.status_code == 403 and response.json()["error"]["code"] == "permission_denied"


def test_a_usable_request_id_is_kept_and_returned_else_a_new_one(client):
    assert client.get("/healthz", headers={"X-Request-ID": "booking-42.a:b"}).headers["X-Request-ID"] == "booking-42.a:b"
    created = client.get("/healthz").headers["X-Request-ID"]
    with_spaces = client.get("/healthz", headers={"X-Request-ID": "no spaces; please"}).headers["X-Request-ID"]
    too_long = client.get("/healthz", headers={"X-Request-ID": "x" * 129}).headers["X-Request-ID"]
    assert {len(created), len(with_spaces), len(too_long)} == {32}
    assert len({created, with_spaces, too_long}) == 3


def test_one_log_event_per_request_with_id_actor_route_status_and_duration(client, booking, caplog):
    with caplog.at_level(logging.INFO, logger="rollover.request"):
        client.get("/api/v1/trailer-types/2", headers={**booking, "X-Request-ID": "req-1"})
        client.get("/api/v1/trailer-types/2")
    first, second = [r for r in caplog.records if r.name == "rollover.request"]
    event = orjson.loads(JsonFormatter().format(first))
    assert event["request_id"] == "req-1"
    assert event["actor"] == "api-key:booking-system"
    assert (event["method"], event["route"], event["status"]) == ("GET", "/api/v1/trailer-types/{trailer_type_id}", 200)
    assert event["duration_ms"] > 0 and event["pid"] > 0 and event["level"] == "info"
    anonymous = orjson.loads(JsonFormatter().format(second))
    assert anonymous["status"] == 401 and "actor" not in anonymous
    line = TextFormatter().format(first)
    assert "request_id=req-1" in line and "status=200" in line and "actor=api-key:booking-system" in line


def test_records_written_while_a_request_is_handled_carry_its_id(client, caplog):
    with caplog.at_level(logging.INFO):
        client.get("/healthz", headers={"X-Request-ID": "req-77"})
    record = logging.makeLogRecord({"msg": "outside any request"})
    RequestIdFilter().filter(record)
    assert record.request_id is None
    [event] = [r for r in caplog.records if r.name == "rollover.request"]
    assert event.request_id == "req-77"
