"""Decision webhooks in process: registration, the outbox, and the sender against a real
receiver on a loopback port. Every test runs on SQLite and PostgreSQL."""

from __future__ import annotations

import time

import pytest
from sqlalchemy import func, select, update

from app.models import WebhookDelivery, WebhookEndpoint
from app.services import webhooks
from app.services.actors import Actor
from app.services.assessments import create_assessment
from app.webhook_sender import RetryPolicy, WebhookSender
from tests.api.helpers import HOUCON_40FT, cargo
from tests.support.webhook_receiver import WebhookReceiver

SECRET = "booking-system-shared-secret-0123"
ALL_EVENTS = ["assessment.created", "assessment.approved", "assessment.rejected"]


@pytest.fixture
def receiver():
    server = WebhookReceiver().start()
    yield server
    server.stop()


def _register(client, admin, url, events=ALL_EVENTS, secret=SECRET):
    response = client.post("/api/v1/webhooks", headers=admin, json={"url": url, "events": events, "secret": secret})
    assert response.status_code == 201, response.text
    return response.json()


def _assessment(client, booking) -> int:
    response = client.post("/api/v1/assessments", headers=booking,
                           json={"trailer_type_id": HOUCON_40FT, "cargo": cargo()})
    assert response.status_code == 201, response.text
    return response.json()["id"]


def _sender(app, *, base_s=10.0, max_attempts=15) -> WebhookSender:
    return WebhookSender(app.state.session_factory, policy=RetryPolicy(base_s=base_s, max_s=3600.0,
                                                                        max_attempts=max_attempts), timeout_s=5.0)


def _outbox_count(app) -> int:
    with app.state.session_factory() as session:
        return session.scalar(select(func.count()).select_from(WebhookDelivery))


def test_a_decision_reaches_the_receiver_once_with_a_valid_signature(client, admin, booking, approver, receiver, app):
    endpoint = _register(client, admin, receiver.url)
    assert "secret" not in endpoint
    assessment_id = _assessment(client, booking)
    assert client.post(f"/api/v1/assessments/{assessment_id}/approve", headers=approver,
                       json={"comment": "lashing checked"}).status_code == 200

    sender = _sender(app)
    try:
        assert sender.deliver_due() == 2
        assert sender.deliver_due() == 0
    finally:
        sender.close()

    assert len(receiver.received) == 2
    created, approved = receiver.received
    assert all(request.signed_with(SECRET) for request in receiver.received)
    assert not created.signed_with("another-secret-of-some-length")
    assert [created.event["type"], approved.event["type"]] == ["assessment.created", "assessment.approved"]
    assert created.headers[webhooks.EVENT_ID_HEADER] == created.event["id"]
    assert created.event["assessment"]["status"] == "pending"
    assert approved.event["assessment"] == {
        **approved.event["assessment"], "id": assessment_id, "status": "approved", "decided_by": "api-key:superintendent",
        "decision_comment": "lashing checked", "href": f"/api/v1/assessments/{assessment_id}",
    }
    assert approved.event["assessment"]["category"] in ("safe", "critical", "unsafe")
    stored = client.get(f"/api/v1/assessments/{assessment_id}", headers=admin).json()
    assert approved.event["assessment"]["site_id"] == stored["site_id"] is not None

    deliveries = client.get(f"/api/v1/webhooks/{endpoint['id']}/deliveries", headers=admin).json()
    assert [d["status"] for d in deliveries] == ["delivered", "delivered"]
    assert [[a["status_code"] for a in d["attempt_log"]] for d in deliveries] == [[200], [200]]


def test_a_receiver_that_is_down_gets_the_event_when_it_is_back(client, admin, booking, app):
    receiver = WebhookReceiver()  # not started: the port refuses connections
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    sender = _sender(app, base_s=0.05)
    try:
        assert sender.deliver_due() == 0
        [delivery] = client.get(f"/api/v1/webhooks/{endpoint['id']}/deliveries", headers=admin).json()
        assert delivery["status"] == "pending" and delivery["attempts"] == 1
        assert delivery["attempt_log"][0]["status_code"] is None
        assert delivery["last_error"] == "could not connect"

        receiver.start()
        time.sleep(0.1)  # past the first retry's wait
        assert sender.deliver_due() == 1
    finally:
        sender.close()
        receiver.stop()
    assert len(receiver.received) == 1 and receiver.received[0].signed_with(SECRET)
    [delivery] = client.get(f"/api/v1/webhooks/{endpoint['id']}/deliveries", headers=admin).json()
    assert delivery["status"] == "delivered"
    assert [a["succeeded"] for a in delivery["attempt_log"]] == [False, True]


def test_a_failing_receiver_is_retried_with_backoff_and_given_up_after_the_last_attempt(client, admin, booking, app):
    receiver = WebhookReceiver(status=500).start()
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    sender = _sender(app, base_s=3600.0, max_attempts=2)
    try:
        assert sender.deliver_due() == 0
        # The retry waits an hour: nothing is due now.
        assert sender.deliver_due() == 0
        with app.state.session_factory.begin() as session:
            session.execute(WebhookDelivery.__table__.update().values(next_attempt_at=func.now()))
        assert sender.deliver_due() == 0
    finally:
        sender.close()
        receiver.stop()
    [delivery] = client.get(f"/api/v1/webhooks/{endpoint['id']}/deliveries", headers=admin).json()
    assert delivery["status"] == "failed" and delivery["next_attempt_at"] is None
    assert [(a["status_code"], a["error"]) for a in delivery["attempt_log"]] == [(500, "HTTP 500"), (500, "HTTP 500")]
    assert len(receiver.received) == 2


def test_a_paused_endpoint_keeps_its_deliveries_until_resumed(client, admin, booking, app, receiver):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    assert client.patch(f"/api/v1/webhooks/{endpoint['id']}", headers=admin, json={"active": False}).json()["active"] is False
    _assessment(client, booking)
    # Paused endpoints get no new events at all.
    assert _outbox_count(app) == 0
    assert client.patch(f"/api/v1/webhooks/{endpoint['id']}", headers=admin, json={"active": True}).status_code == 200
    _assessment(client, booking)
    assert client.patch(f"/api/v1/webhooks/{endpoint['id']}", headers=admin, json={"active": False}).status_code == 200
    sender = _sender(app)
    try:
        assert sender.deliver_due() == 0
        client.patch(f"/api/v1/webhooks/{endpoint['id']}", headers=admin, json={"active": True})
        assert sender.deliver_due() == 1
    finally:
        sender.close()


def test_the_outbox_row_is_part_of_the_assessments_transaction(client, admin, app, receiver):
    _register(client, admin, receiver.url)
    with app.state.session_factory() as session:
        create_assessment(session, trailer_type_id=HOUCON_40FT, cargo=cargo(), actor=Actor(kind="api_key", name="booking", role="booking"))
        assert session.scalar(select(func.count()).select_from(WebhookDelivery)) == 1
        session.rollback()
    assert _outbox_count(app) == 0


def test_an_endpoint_wants_only_its_events(client, admin, booking, approver, app, receiver):
    _register(client, admin, receiver.url, events=["assessment.rejected"])
    first, second = _assessment(client, booking), _assessment(client, booking)
    client.post(f"/api/v1/assessments/{first}/approve", headers=approver, json={"comment": ""})
    client.post(f"/api/v1/assessments/{second}/reject", headers=approver, json={"comment": "CG too high"})
    sender = _sender(app)
    try:
        assert sender.deliver_due() == 1
    finally:
        sender.close()
    assert [(e["type"], e["assessment"]["id"]) for e in receiver.events()] == [("assessment.rejected", second)]


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"url": "ftp://example.org/x", "events": ["assessment.created"], "secret": SECRET}, "url"),
        ({"url": "https://user:pw@example.org/x", "events": ["assessment.created"], "secret": SECRET}, "url"),
        ({"url": "https://example.org/x", "events": ["assessment.deleted"], "secret": SECRET}, "events.0"),
        ({"url": "https://example.org/x", "events": [], "secret": SECRET}, "events"),
        ({"url": "https://example.org/x", "events": ["assessment.created"], "secret": "short"}, "secret"),
    ],
)
def test_a_bad_endpoint_is_refused_naming_the_field_and_nothing_is_stored(client, admin, body, field):
    response = client.post("/api/v1/webhooks", headers=admin, json=body)
    assert response.status_code == 422
    assert [f["field"] for f in response.json()["error"]["fields"]] == [field]
    assert client.get("/api/v1/webhooks", headers=admin).json() == []


def test_only_admins_see_and_register_endpoints(client, booking, approver):
    body = {"url": "https://example.org/x", "events": ["assessment.created"], "secret": SECRET}
    for headers in (booking, approver):
        assert client.post("/api/v1/webhooks", headers=headers, json=body).status_code == 403
        assert client.get("/api/v1/webhooks", headers=headers).status_code == 403


def test_retry_schedule_doubles_up_to_the_cap():
    # The waits after attempts 1 to 14 of the default 15, as docs/webhooks.md lists them.
    assert [webhooks.retry_delay_s(n, base_s=10, max_s=3600) for n in range(1, 15)] == [
        10, 20, 40, 80, 160, 320, 640, 1280, 2560, 3600, 3600, 3600, 3600, 3600,
    ]


def test_the_documented_verification_example_accepts_a_delivery_and_refuses_a_forgery(client, admin, booking, app, receiver):
    from pathlib import Path
    import re

    text = (Path(__file__).resolve().parents[2] / "docs" / "webhooks.md").read_text()
    [example] = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    namespace: dict = {}
    exec(example, namespace)
    verify = namespace["verify"]

    _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    sender = _sender(app)
    try:
        sender.deliver_due()
    finally:
        sender.close()
    [request] = receiver.received
    headers = {name.lower(): value for name, value in request.headers.items()}
    assert verify(SECRET, headers["rollover-timestamp"], headers["rollover-signature"], request.body)
    assert not verify(SECRET, headers["rollover-timestamp"], headers["rollover-signature"], request.body + b" ")
    assert not verify("wrong-secret-wrong-secret", headers["rollover-timestamp"], headers["rollover-signature"], request.body)
    stale = str(int(headers["rollover-timestamp"]) - 3600)
    assert not verify(SECRET, stale, webhooks.signature(SECRET, int(stale), request.body), request.body)


# URLs httpx cannot build a request for, or that break the request line.
MALFORMED_URLS = [
    "http://a..b/",
    "http://127.0.0.1:abc/",
    "http://example.org/hook\r\nX-Injected: 1",
    "http://example.org/hook\nX-Injected: 1",
    "http://[::1/",
    "http://xn--/",
    "http://exa mple.org/",
    "http://example.org:99999/",
]


@pytest.mark.parametrize("url", MALFORMED_URLS)
def test_a_url_the_sender_cannot_build_is_refused_naming_url(client, admin, url):
    response = client.post("/api/v1/webhooks", headers=admin,
                           json={"url": url, "events": ["assessment.created"], "secret": SECRET})
    assert response.status_code == 422, response.text
    assert [f["field"] for f in response.json()["error"]["fields"]] == ["url"]
    assert client.get("/api/v1/webhooks", headers=admin).json() == []


@pytest.mark.parametrize("field", ["url", "description", "secret"])
def test_a_nul_in_a_webhook_field_is_refused_naming_it(client, admin, field):
    body = {"url": "https://example.org/hooks", "events": ["assessment.created"], "secret": SECRET,
            "description": "Booking system"}
    body[field] = body[field][:5] + "\x00" + body[field][5:]
    response = client.post("/api/v1/webhooks", headers=admin, json=body)
    assert response.status_code == 422, response.text
    assert [f["field"] for f in response.json()["error"]["fields"]] == [field]
    assert client.get("/api/v1/webhooks", headers=admin).json() == []


@pytest.mark.parametrize("endpoint_id", [2**31, 10**20])
def test_an_endpoint_id_no_record_can_have_is_not_found(client, admin, app, endpoint_id):
    assert client.get(f"/api/v1/webhooks/{endpoint_id}/deliveries", headers=admin).status_code in (404, 422)
    with app.state.session_factory() as session, pytest.raises(webhooks.NotFound):
        webhooks.get_endpoint(session, endpoint_id)


@pytest.mark.parametrize("stored_url", ["http://a..b/", "http://127.0.0.1:abc/", "http://[::1/", "http://x.org/\r\n"])
def test_an_endpoint_that_cannot_be_sent_to_fails_its_attempts_and_the_others_are_delivered(
    client, admin, booking, app, receiver, stored_url
):
    poisoned = _register(client, admin, receiver.url + "/poisoned", events=["assessment.created"])
    healthy = _register(client, admin, receiver.url, events=["assessment.created"])
    # As an endpoint stored before its URL was checked at registration.
    with app.state.session_factory.begin() as session:
        session.execute(update(WebhookEndpoint).where(WebhookEndpoint.id == poisoned["id"]).values(url=stored_url))
    for _ in range(3):
        _assessment(client, booking)
    sender = _sender(app)
    try:
        assert sender.deliver_due() == 3
    finally:
        sender.close()
    assert len(receiver.received) == 3 and all(r.path == "/hooks/rollover" for r in receiver.received)
    statuses = client.get(f"/api/v1/webhooks/{healthy['id']}/deliveries", headers=admin).json()
    assert [d["status"] for d in statuses] == ["delivered"] * 3
    failed = client.get(f"/api/v1/webhooks/{poisoned['id']}/deliveries", headers=admin).json()
    assert [(d["status"], d["attempts"], d["last_error"]) for d in failed] == [("pending", 1, "invalid URL")] * 3
    assert [[(a["succeeded"], a["error"]) for a in d["attempt_log"]] for d in failed] == [[(False, "invalid URL")]] * 3


def test_any_exception_of_an_attempt_is_a_failed_attempt_with_a_generic_reason(
    client, admin, booking, app, receiver, monkeypatch
):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    sender = _sender(app)

    def broken(*args, **kwargs):
        raise UnicodeError("label empty or too long: secret internal detail")

    monkeypatch.setattr(sender, "_post", broken)
    try:
        assert sender.deliver_due() == 0
    finally:
        sender.close()
    [delivery] = client.get(f"/api/v1/webhooks/{endpoint['id']}/deliveries", headers=admin).json()
    assert (delivery["status"], delivery["attempts"], delivery["last_error"]) == ("pending", 1, "could not send")
    assert "internal detail" not in str(delivery)
