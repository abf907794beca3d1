"""`rollover serve --workers 2` as a real server, on SQLite and on PostgreSQL: nothing is
lost between processes, the metrics add up over them, a revoked API key stops working in
every worker within the cache time, and decision webhooks reach a real receiver, also when
the server is killed between the commit and the delivery."""

from __future__ import annotations

import signal
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from prometheus_client.parser import text_string_to_metric_families
from sqlalchemy import create_engine, func, select

from app.models import Assessment, WebhookDelivery
from tests.api.helpers import HOUCON_40FT, cargo
from tests.service.live_server import ROLLOVER, ROOT, create_key, rollover, running_server, server_environment
from tests.support.webhook_receiver import WebhookReceiver

SECRET = "booking-system-shared-secret-0123"


def _count(database_url: str, model, *conditions) -> int:
    engine = create_engine(database_url)
    try:
        with engine.connect() as connection:
            return connection.execute(select(func.count()).select_from(model).where(*conditions)).scalar_one()
    finally:
        engine.dispose()


def _post_assessment(base_url: str, headers: dict, booking_ref: str) -> int:
    # A new connection for every request, so that the kernel hands them to either worker.
    response = httpx.post(f"{base_url}/api/v1/assessments", headers=headers, timeout=60,
                          json={"trailer_type_id": HOUCON_40FT, "cargo": cargo(booking_ref=booking_ref)})
    return response.status_code


def _metric_total(base_url: str, name: str, **labels: str) -> float:
    text = httpx.get(f"{base_url}/metrics", timeout=10).text
    return sum(
        sample.value
        for family in text_string_to_metric_families(text)
        for sample in family.samples
        if sample.name == name and all(sample.labels.get(k) == v for k, v in labels.items())
    )


def test_two_workers_store_every_assessment_and_add_up_their_metrics(database_url, tmp_path):
    booking = create_key(database_url, "booking-system", "booking")
    with running_server(server_environment(database_url), tmp_path / "server.log") as server:
        sent = 0
        # In rounds, until both workers have stored some (the kernel chooses who accepts).
        for _ in range(5):
            with ThreadPoolExecutor(max_workers=8) as pool:
                statuses = list(pool.map(lambda n: _post_assessment(server.base_url, booking, f"BK-{n}"),
                                         range(sent, sent + 40)))
            assert statuses == [201] * 40
            sent += 40
            posts = [e for e in server.request_events() if e["route"] == "/api/v1/assessments"]
            if len({event["pid"] for event in posts}) == 2:
                break
        else:
            pytest.fail("one worker answered every request")
        assert _count(database_url, Assessment) == sent
        posts = server.request_events_once(sent, where=lambda event: event["route"] == "/api/v1/assessments")
        assert len(posts) == sent
        assert {event["actor"] for event in posts} == {"api-key:booking-system"}

        # Whichever worker answers /metrics (from loopback: no token needed) counts both.
        assert _metric_total(server.base_url, "rollover_http_requests_total", route="/api/v1/assessments",
                             status="201") == sent
        assert _metric_total(server.base_url, "rollover_assessments_total", event="created") == sent
        assert _metric_total(server.base_url, "rollover_physics_duration_seconds_count") == sent


def test_a_revoked_key_is_refused_by_every_worker_once_the_cache_time_has_passed(database_url, tmp_path):
    cache_seconds = 1.0
    environment = server_environment(database_url, ROLLOVER_API_KEY_CACHE_SECONDS=str(cache_seconds))
    booking = create_key(database_url, "booking-system", "booking")
    with running_server(environment, tmp_path / "server.log") as server:
        def trailer_types(_=None) -> int:
            return httpx.get(f"{server.base_url}/api/v1/trailer-types", headers=booking, timeout=30).status_code

        # Until both workers have verified (and cached) the key.
        for _ in range(50):
            with ThreadPoolExecutor(max_workers=8) as pool:
                assert set(pool.map(trailer_types, range(16))) == {200}
            if len({e["pid"] for e in server.request_events() if e["status"] == 200}) == 2:
                break
        else:
            pytest.fail("one worker answered every request")

        revoked = rollover(environment, "api-key", "revoke", "booking-system")
        assert f"within {cache_seconds:g} s" in revoked.stdout
        time.sleep(cache_seconds + 0.2)
        for round_number in range(1, 6):
            with ThreadPoolExecutor(max_workers=8) as pool:
                assert set(pool.map(trailer_types, range(40))) == {401}
            refusals = server.request_events_once(40 * round_number, where=lambda event: event["status"] == 401)
            if len({event["pid"] for event in refusals}) == 2:
                break
        else:
            pytest.fail("one worker answered every request after the revocation")


def _register_and_decide(base_url: str, database_url: str, receiver_url: str) -> int:
    admin = create_key(database_url, "catalogue-admin", "admin")
    booking = create_key(database_url, "booking-system", "booking")
    approver = create_key(database_url, "superintendent", "approver")
    registered = httpx.post(f"{base_url}/api/v1/webhooks", headers=admin, timeout=30, json={
        "url": receiver_url, "events": ["assessment.created", "assessment.approved"], "secret": SECRET})
    assert registered.status_code == 201, registered.text
    assessment = httpx.post(f"{base_url}/api/v1/assessments", headers=booking, timeout=30,
                            json={"trailer_type_id": HOUCON_40FT, "cargo": cargo()}).json()
    approved = httpx.post(f"{base_url}/api/v1/assessments/{assessment['id']}/approve", headers=approver,
                          timeout=30, json={"comment": "ok"})
    assert approved.status_code == 200
    return assessment["id"]


def test_the_servers_sender_delivers_a_decision_once_with_a_valid_signature(database_url, tmp_path):
    receiver = WebhookReceiver().start()
    try:
        with running_server(server_environment(database_url), tmp_path / "server.log") as server:
            assessment_id = _register_and_decide(server.base_url, database_url, receiver.url)
            received = receiver.wait_for(2)
            # Several more rounds of the sender (every 0.2 s) send nothing again.
            time.sleep(1.0)
            assert len(receiver.received) == 2
    finally:
        receiver.stop()
    assert [r.event["type"] for r in received] == ["assessment.created", "assessment.approved"]
    assert {r.event["assessment"]["id"] for r in received} == {assessment_id}
    assert all(r.signed_with(SECRET) for r in received)


def test_killing_the_server_between_commit_and_delivery_loses_nothing(database_url, tmp_path):
    receiver = WebhookReceiver().start()
    log = tmp_path / "server.log"
    try:
        # Without its sender, the server cannot deliver before it is killed.
        stopped_sender = server_environment(database_url, ROLLOVER_WEBHOOK_SENDER="false")
        with running_server(stopped_sender, log) as server:
            assessment_id = _register_and_decide(server.base_url, database_url, receiver.url)
            server.kill()
        assert _count(database_url, WebhookDelivery, WebhookDelivery.status == "pending") == 2
        assert receiver.received == []

        with running_server(server_environment(database_url), log):
            received = receiver.wait_for(2)
    finally:
        receiver.stop()
    assert [(r.event["type"], r.event["assessment"]["id"]) for r in received] == [
        ("assessment.created", assessment_id), ("assessment.approved", assessment_id)]
    assert _count(database_url, WebhookDelivery, WebhookDelivery.status == "delivered") == 2


def test_a_receiver_that_was_down_gets_the_event_from_the_separate_sender(database_url, tmp_path):
    receiver = WebhookReceiver()  # down: nothing listens on its port yet
    environment = server_environment(database_url, ROLLOVER_WEBHOOK_SENDER="false",
                                     ROLLOVER_WEBHOOK_RETRY_BASE_SECONDS="0.2", ROLLOVER_WEBHOOK_RETRY_MAX_SECONDS="0.5")
    with running_server(environment, tmp_path / "server.log", workers=1) as server:
        _register_and_decide(server.base_url, database_url, receiver.url)
    sender = subprocess.Popen(ROLLOVER + ["webhooks", "run"], env=environment, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while _count(database_url, WebhookDelivery, WebhookDelivery.attempts >= 2) < 2:
            assert time.monotonic() < deadline, "the sender made no attempts"
            time.sleep(0.1)
        receiver.start()
        received = receiver.wait_for(2)
    finally:
        sender.send_signal(signal.SIGTERM)
        assert sender.wait(timeout=30) == 0
        receiver.stop()
    assert sorted(r.event["type"] for r in received) == ["assessment.approved", "assessment.created"]
    assert all(r.signed_with(SECRET) for r in received)
    assert _count(database_url, WebhookDelivery, WebhookDelivery.status == "delivered") == 2
