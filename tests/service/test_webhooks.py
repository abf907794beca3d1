"""Decision webhooks in process: registration, the outbox, and the sender against a real
receiver on a loopback port. Every test runs on SQLite and PostgreSQL."""

from __future__ import annotations

import base64
import ipaddress
import re
import socket
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from datetime import timedelta

import pytest
from sqlalchemy import func, select, update
from standardwebhooks import Webhook, WebhookVerificationError

from app.models import WebhookDelivery, WebhookEndpoint, utcnow
from app.services import webhook_urls, webhooks
from app.services.actors import Actor
from app.services.assessments import create_assessment
from app.webhook_sender import RetryPolicy, WebhookSender
from tests.api.helpers import HOUCON_40FT, cargo
from tests.conftest import make_settings
from tests.support.webhook_receiver import LOOPBACK_RECEIVERS, StallingReceiver, WebhookReceiver

SECRET = "booking-system-shared-secret-0123"
ALL_EVENTS = ["assessment.created", "assessment.approved", "assessment.rejected"]


@pytest.fixture
def settings(database_url):
    # The receivers listen on loopback ports: this terminal opts in to its own network.
    return make_settings(database_url, webhook_allow_private=True, webhook_allowed_ports="1-65535")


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


def _sender(app, *, base_s=10.0, max_attempts=15, timeout_s=5.0, workers=8) -> WebhookSender:
    return WebhookSender(app.state.session_factory, policy=RetryPolicy(base_s=base_s, max_s=3600.0,
                                                                        max_attempts=max_attempts),
                         timeout_s=timeout_s, addresses=LOOPBACK_RECEIVERS, workers=workers)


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
    assert [(a["status_code"], a["error"]) for a in delivery["attempt_log"]] == [(500, "HTTP 5xx"), (500, "HTTP 5xx")]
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


@pytest.mark.parametrize("secret", [SECRET, "whsec_" + base64.b64encode(bytes(range(32))).decode()])
def test_the_documented_verification_example_accepts_a_delivery_and_refuses_a_forgery(
    client, admin, booking, app, receiver, secret
):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "webhooks.md").read_text()
    [example] = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    namespace: dict = {}
    exec(example, namespace)
    verify = namespace["verify"]

    _register(client, admin, receiver.url, events=["assessment.created"], secret=secret)
    _assessment(client, booking)
    sender = _sender(app)
    try:
        sender.deliver_due()
    finally:
        sender.close()
    [request] = receiver.received
    headers = {name.lower(): value for name, value in request.headers.items()}
    assert verify(secret, headers, request.body)
    assert not verify(secret, headers, request.body + b" ")
    assert not verify("wrong-secret-wrong-secret", headers, request.body)
    assert not verify(secret, {**headers, "webhook-id": "another-event"}, request.body)
    stale = int(headers["webhook-timestamp"]) - 3600
    restamped = webhooks.delivery_headers(secrets=(secret,), event_id=headers["webhook-id"], event_type="x",
                                          timestamp=stale, body=request.body)
    assert not verify(secret, {name.lower(): value for name, value in restamped.items()}, request.body)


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


# Delivery that one endpoint cannot stall --------------------------------------------------

def _deliveries(client, admin, endpoint_id) -> list[dict]:
    return client.get(f"/api/v1/webhooks/{endpoint_id}/deliveries", headers=admin, params={"limit": 200}).json()


def test_two_senders_never_send_the_same_delivery_and_count_every_attempt(client, admin, booking, app, receiver):
    endpoints = [_register(client, admin, f"{receiver.url}/{n}", events=["assessment.created"]) for n in range(4)]
    for _ in range(5):
        _assessment(client, booking)
    first, second = _sender(app), _sender(app)
    try:
        with ThreadPoolExecutor(max_workers=2) as pool:
            delivered = sum(pool.map(lambda sender: sender.deliver_due(), (first, second)))
        # Whatever one of them skipped because the other held it is due again now.
        delivered += first.deliver_due() + second.deliver_due()
    finally:
        first.close()
        second.close()
    sent = [(request.path, request.event["id"]) for request in receiver.received]
    assert delivered == 20 and len(sent) == 20 and len(set(sent)) == 20
    for endpoint in endpoints:
        deliveries = _deliveries(client, admin, endpoint["id"])
        assert [(d["status"], d["attempts"], len(d["attempt_log"])) for d in deliveries] == [("delivered", 1, 1)] * 5


def test_a_sender_whose_lease_ran_out_cannot_overwrite_what_another_sender_did(
    client, admin, booking, app, receiver, monkeypatch
):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    stalled, other = _sender(app), _sender(app)
    real_post = stalled._post

    def stalls_past_its_lease(url, body, headers):
        # While this sender is stuck, its lease runs out and the other sender delivers.
        with app.state.session_factory.begin() as session:
            session.execute(update(WebhookDelivery).values(locked_until=utcnow() - timedelta(hours=1),
                                                           next_attempt_at=utcnow() - timedelta(hours=1)))
        assert other.deliver_due() == 1
        return real_post(url, body, headers)

    monkeypatch.setattr(stalled, "_post", stalls_past_its_lease)
    try:
        assert stalled.deliver_due() == 0
    finally:
        stalled.close()
        other.close()
    [delivery] = _deliveries(client, admin, endpoint["id"])
    assert delivery["status"] == "delivered"
    # Both attempts are counted; only the one whose lease was held is in the log.
    assert delivery["attempts"] == 2
    assert [(a["number"], a["succeeded"]) for a in delivery["attempt_log"]] == [(2, True)]
    assert len(receiver.received) == 2


def test_an_attempt_has_one_deadline_even_when_the_receiver_trickles(client, admin, booking, app):
    # One byte every 0.2 s: no single read waits as long as the 1 s deadline, the whole
    # answer takes about 90 s.
    trickling = StallingReceiver("trickle", interval_s=0.2).start()
    endpoint = _register(client, admin, trickling.url, events=["assessment.created"])
    _assessment(client, booking)
    sender = _sender(app, timeout_s=1.0)
    try:
        assert sender.deliver_due() == 0
    finally:
        sender.close()
        trickling.stop()
    [delivery] = _deliveries(client, admin, endpoint["id"])
    assert (delivery["status"], delivery["attempts"], delivery["last_error"]) == ("pending", 1, "timed out")
    assert delivery["attempt_log"][0]["duration_ms"] < 30_000


def test_a_poisoned_a_hanging_and_a_trickling_endpoint_do_not_hold_up_a_healthy_one(client, admin, booking, app, receiver):
    hanging = StallingReceiver("hang").start()
    trickling = StallingReceiver("trickle").start()
    events = ["assessment.created"]
    poisoned = _register(client, admin, receiver.url + "/poisoned", events=events)
    with app.state.session_factory.begin() as session:
        session.execute(update(WebhookEndpoint).where(WebhookEndpoint.id == poisoned["id"]).values(url="http://a..b/"))
    stalled = [_register(client, admin, hanging.url, events=events), _register(client, admin, trickling.url, events=events)]
    healthy = _register(client, admin, receiver.url, events=events)
    # Attempts may take a minute: long enough that a healthy endpoint waiting behind one would show.
    sender = _sender(app, timeout_s=60.0, workers=4)
    stop = threading.Event()
    thread = threading.Thread(target=sender.run, args=(stop, 0.05), daemon=True)
    thread.start()
    try:
        for _ in range(5):
            _assessment(client, booking)
        # Generous: the healthy endpoint's five come in well under a second on this machine.
        received = receiver.wait_for(5, timeout_s=10.0)
        # ... while the stalled endpoints are still on their first attempt, in order.
        for endpoint in stalled:
            deliveries = _deliveries(client, admin, endpoint["id"])
            assert [(d["attempts"], d["attempt_log"]) for d in deliveries] == [(0, [])] * 4 + [(1, [])]
    finally:
        stop.set()
        hanging.stop()
        trickling.stop()
        thread.join(90)
        sender.close()
    assert [r.path for r in received] == ["/hooks/rollover"] * 5
    assert [d["status"] for d in _deliveries(client, admin, healthy["id"])] == ["delivered"] * 5
    assert all(d["last_error"] == "invalid URL" for d in _deliveries(client, admin, poisoned["id"]))


# Webhook URLs that cannot reach inside ------------------------------------------------------

INTERNAL_SPELLINGS = [
    "127.0.0.1", "localhost", "127.1", "2130706433", "0x7f000001", "0177.0.0.1", "0x7f.1", "127.255.255.254",
    "0.0.0.0", "0", "::1", "::", "::ffff:127.0.0.1", "::ffff:7f00:1", "::ffff:169.254.169.254",
    "169.254.169.254", "10.0.0.1", "172.16.5.4", "192.168.1.10", "100.64.0.1", "fc00::1", "fe80::1",
    "224.0.0.1", "ff02::1", "255.255.255.255", "192.0.2.1",
]


@pytest.mark.parametrize("host", INTERNAL_SPELLINGS)
def test_every_spelling_of_an_internal_address_is_refused_by_the_resolver(host):
    # Numeric spellings resolve locally (inet_aton), "localhost" from /etc/hosts: no traffic.
    with pytest.raises(webhook_urls.RefusedAddress, match="not public"):
        webhook_urls.resolve(host, 443, webhook_urls.AddressPolicy())
    assert webhook_urls.resolve(host, 443, webhook_urls.AddressPolicy(allow_private=True)) is not None


@pytest.mark.parametrize("address", ["93.184.216.34", "2606:2800:220:1:248:1893:25c8:1946", "8.8.8.8"])
def test_a_public_address_is_allowed_and_the_services_own_is_not(address):
    policy = webhook_urls.AddressPolicy()
    assert policy.refusal(ipaddress.ip_address(address)) is None
    own = webhook_urls.AddressPolicy(own_addresses=frozenset({ipaddress.ip_address(address)}))
    assert own.refusal(ipaddress.ip_address(address)) == "the address is this service's own"


def test_the_services_own_addresses_are_those_its_name_resolves_to():
    assert webhook_urls.own_addresses() >= {ipaddress.ip_address(socket.gethostbyname(socket.gethostname()))}


def test_a_name_with_one_internal_answer_is_refused_whatever_else_it_answers():
    def two_answers(host, port, **kwargs):
        return [(socket.AF_INET, socket.SOCK_STREAM, 6, "", ("93.184.216.34", port)),
                (socket.AF_INET, socket.SOCK_STREAM, 6, "", ("10.1.2.3", port))]

    with pytest.raises(webhook_urls.RefusedAddress):
        webhook_urls.resolve("booking.example.org", 443, webhook_urls.AddressPolicy(), getaddrinfo=two_answers)


@pytest.mark.parametrize(("port", "allowed"), [(80, True), (443, True), (5432, False), (22, False), (8443, False)])
def test_only_ports_80_and_443_unless_configured(port, allowed):
    refusal = webhook_urls.AddressPolicy().port_refusal(port)
    assert (refusal is None) is allowed
    wider = webhook_urls.AddressPolicy.from_settings(make_settings("sqlite://", webhook_allowed_ports="80,443,8000-8999"))
    assert wider.port_refusal(8443) is None and wider.port_refusal(9000) is not None


@pytest.mark.parametrize("url", [
    "http://127.0.0.1:5432/", "http://localhost:22/", "http://[::1]/", "http://0.0.0.0/", "http://2130706433/",
    "http://0x7f000001/", "http://127.1/", "http://169.254.169.254/latest/meta-data/", "http://[::ffff:127.0.0.1]/",
    "http://10.0.0.8/hooks", "https://192.168.1.20/hooks", "https://example.org:8443/hooks",
])
def test_by_default_a_url_with_an_internal_address_or_another_port_is_refused_at_registration(database_url, url):
    from fastapi.testclient import TestClient

    from app.main import create_app
    from tests.conftest import create_api_key_headers

    app = create_app(make_settings(database_url))
    with TestClient(app) as client:
        admin = create_api_key_headers(app, "catalogue-admin", "admin")
        response = client.post("/api/v1/webhooks", headers=admin,
                               json={"url": url, "events": ["assessment.created"], "secret": SECRET})
        assert response.status_code == 422, response.text
        [problem] = response.json()["error"]["fields"]
        assert problem["field"] == "url" and problem["reason"].startswith("is refused: ")
        assert client.get("/api/v1/webhooks", headers=admin).json() == []
        allowed = client.post("/api/v1/webhooks", headers=admin, json={
            "url": "https://booking.example.org/hooks", "events": ["assessment.created"], "secret": SECRET})
        assert allowed.status_code == 201


def test_by_default_the_sender_refuses_loopback_without_connecting(client, admin, booking, app, receiver):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    for policy, reason in [
        (webhook_urls.AddressPolicy(), f"refused: port {receiver.port} is not allowed"),
        (webhook_urls.AddressPolicy(allowed_ports=frozenset({receiver.port})), "refused: the address is not public"),
    ]:
        with app.state.session_factory.begin() as session:
            session.execute(update(WebhookDelivery).values(next_attempt_at=utcnow() - timedelta(seconds=1)))
        sender = WebhookSender(app.state.session_factory, policy=RetryPolicy(10.0, 3600.0, 15), timeout_s=5.0,
                               addresses=policy)
        try:
            assert sender.deliver_due() == 0
        finally:
            sender.close()
        assert _deliveries(client, admin, endpoint["id"])[0]["last_error"].startswith(reason)
    assert receiver.received == []


def test_the_sender_connects_to_the_address_it_checked_not_a_second_lookup(client, admin, booking, app, receiver,
                                                                          monkeypatch):
    endpoint = _register(client, admin, f"http://hooks.rebinding.test:{receiver.port}/hooks/rollover",
                         events=["assessment.created"])
    lookups = []
    real_getaddrinfo = socket.getaddrinfo

    def rebinding(host, port, *args, **kwargs):
        if host != "hooks.rebinding.test":
            return real_getaddrinfo(host, port, *args, **kwargs)
        lookups.append(host)
        # The first answer is checked; any later one points where nothing listens.
        address = "127.0.0.1" if len(lookups) == 1 else "127.0.0.9"
        return [(socket.AF_INET, socket.SOCK_STREAM, 6, "", (address, port))]

    monkeypatch.setattr(socket, "getaddrinfo", rebinding)
    _assessment(client, booking)
    sender = _sender(app)
    try:
        assert sender.deliver_due() == 1
    finally:
        sender.close()
    assert lookups == ["hooks.rebinding.test"]
    [request] = receiver.received
    assert request.headers["Host"] == f"hooks.rebinding.test:{receiver.port}"
    assert _deliveries(client, admin, endpoint["id"])[0]["status"] == "delivered"


def test_an_unknown_name_is_a_generic_failure(client, admin, booking, app, monkeypatch):
    endpoint = _register(client, admin, "https://hooks.nowhere.test/x", events=["assessment.created"])

    def unknown(host, *args, **kwargs):
        raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")

    monkeypatch.setattr(socket, "getaddrinfo", unknown)
    _assessment(client, booking)
    sender = _sender(app)
    try:
        assert sender.deliver_due() == 0
    finally:
        sender.close()
    assert _deliveries(client, admin, endpoint["id"])[0]["last_error"] == "could not resolve the name"


# Standard Webhooks -------------------------------------------------------------------------

STANDARD_SECRET = "whsec_" + base64.b64encode(bytes(range(32))).decode()
NEW_STANDARD_SECRET = "whsec_" + base64.b64encode(bytes(range(100, 132))).decode()


def _deliver(app) -> int:
    sender = _sender(app)
    try:
        return sender.deliver_due()
    finally:
        sender.close()


def test_a_delivery_verifies_with_the_standard_webhooks_verifier(client, admin, booking, app, receiver):
    _register(client, admin, receiver.url, events=["assessment.created"], secret=STANDARD_SECRET)
    assessment_id = _assessment(client, booking)
    assert _deliver(app) == 1
    [request] = receiver.received
    event = Webhook(STANDARD_SECRET).verify(request.body, request.headers)
    assert event["type"] == "assessment.created" and event["assessment"]["id"] == assessment_id
    assert request.headers["webhook-id"] == event["id"]
    assert re.fullmatch(r"v1,[A-Za-z0-9+/]+=*", request.headers["webhook-signature"])
    assert not request.verifies_with(NEW_STANDARD_SECRET)
    with pytest.raises(WebhookVerificationError):
        Webhook(STANDARD_SECRET).verify(request.body + b" ", request.headers)
    # The in-house header of 0.1 is still sent beside it, keyed with the secret's text.
    assert request.signed_with(STANDARD_SECRET)


def test_a_plain_text_secret_signs_with_its_utf8_bytes(client, admin, booking, app, receiver):
    _register(client, admin, receiver.url, events=["assessment.created"])
    _assessment(client, booking)
    assert _deliver(app) == 1
    [request] = receiver.received
    assert request.verifies_with(SECRET.encode())
    assert request.verifies_with("whsec_" + base64.b64encode(SECRET.encode()).decode())


def test_during_a_rotation_both_secrets_sign_and_afterwards_only_the_new_one(client, admin, booking, app, receiver):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"], secret=STANDARD_SECRET)
    rotated = client.post(f"/api/v1/webhooks/{endpoint['id']}/secret", headers=admin,
                          json={"secret": NEW_STANDARD_SECRET, "overlap_seconds": 3600})
    assert rotated.status_code == 200, rotated.text
    assert rotated.json()["previous_secret_until"] is not None
    _assessment(client, booking)
    assert _deliver(app) == 1
    during = receiver.received[-1]
    assert len(during.headers["webhook-signature"].split(" ")) == 2
    assert during.verifies_with(NEW_STANDARD_SECRET) and during.verifies_with(STANDARD_SECRET)
    assert during.signed_with(NEW_STANDARD_SECRET)

    ended = client.post(f"/api/v1/webhooks/{endpoint['id']}/secret", headers=admin,
                        json={"secret": STANDARD_SECRET + "AAAA", "overlap_seconds": 0})
    assert ended.status_code == 422 and ended.json()["error"]["fields"][0]["field"] == "secret"
    assert client.post(f"/api/v1/webhooks/{endpoint['id']}/secret", headers=admin,
                       json={"secret": STANDARD_SECRET, "overlap_seconds": 0}).json()["previous_secret_until"] is None
    _assessment(client, booking)
    assert _deliver(app) == 1
    after = receiver.received[-1]
    assert after.verifies_with(STANDARD_SECRET) and not after.verifies_with(NEW_STANDARD_SECRET)


@pytest.mark.parametrize(("body", "field"), [
    ({"secret": "whsec_not*base64*at*all*", "overlap_seconds": 60}, "secret"),
    ({"secret": "whsec_" + base64.b64encode(b"short").decode(), "overlap_seconds": 60}, "secret"),
    ({"secret": NEW_STANDARD_SECRET, "overlap_seconds": 8 * 24 * 3600}, "overlap_seconds"),
    ({"secret": NEW_STANDARD_SECRET, "overlap_seconds": -1}, "overlap_seconds"),
    ({"secret": "nul\x00" + NEW_STANDARD_SECRET, "overlap_seconds": 60}, "secret"),
])
def test_a_bad_rotation_is_refused_naming_the_field_and_the_old_secret_stays(client, admin, booking, app, receiver,
                                                                             body, field):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"], secret=STANDARD_SECRET)
    response = client.post(f"/api/v1/webhooks/{endpoint['id']}/secret", headers=admin, json=body)
    assert response.status_code == 422
    assert [f["field"] for f in response.json()["error"]["fields"]] == [field]
    _assessment(client, booking)
    assert _deliver(app) == 1
    assert receiver.received[0].verifies_with(STANDARD_SECRET)


def test_an_admin_sends_a_test_event_over_the_api(client, admin, app, receiver, booking):
    endpoint = _register(client, admin, receiver.url, events=["assessment.rejected"], secret=STANDARD_SECRET)
    queued = client.post(f"/api/v1/webhooks/{endpoint['id']}/test", headers=admin)
    assert queued.status_code == 202, queued.text
    assert (queued.json()["event_type"], queued.json()["status"]) == ("webhook.test", "pending")
    assert client.post(f"/api/v1/webhooks/{endpoint['id']}/test", headers=booking).status_code == 403
    assert client.post("/api/v1/webhooks/999/test", headers=admin).status_code == 404
    assert _deliver(app) == 1
    [request] = receiver.received
    event = Webhook(STANDARD_SECRET).verify(request.body, request.headers)
    assert event["type"] == "webhook.test" and event["endpoint"]["id"] == endpoint["id"]
    [delivery] = _deliveries(client, admin, endpoint["id"])
    assert delivery["status"] == "delivered" and delivery["payload"]["type"] == "webhook.test"


def test_any_delivery_can_be_sent_again_with_the_same_event_id(client, admin, booking, app, receiver):
    endpoint = _register(client, admin, receiver.url, events=["assessment.created"], secret=STANDARD_SECRET)
    _assessment(client, booking)
    assert _deliver(app) == 1
    [delivery] = _deliveries(client, admin, endpoint["id"])
    path = f"/api/v1/webhooks/{endpoint['id']}/deliveries/{delivery['id']}/redeliver"
    again = client.post(path, headers=admin)
    assert again.status_code == 202, again.text
    assert again.json()["status"] == "pending"
    assert _deliver(app) == 1
    first, second = receiver.received
    assert first.headers["webhook-id"] == second.headers["webhook-id"] == delivery["event_id"]
    assert second.verifies_with(STANDARD_SECRET)
    [delivery] = _deliveries(client, admin, endpoint["id"])
    assert (delivery["status"], delivery["attempts"]) == ("delivered", 2)
    assert client.post(f"/api/v1/webhooks/{endpoint['id']}/deliveries/{delivery['id'] + 1}/redeliver",
                       headers=admin).status_code == 404
    assert client.post(path, headers=booking).status_code == 403


def test_a_failed_delivery_sent_again_gets_one_more_attempt(client, admin, booking, app):
    failing = WebhookReceiver(status=503).start()
    try:
        endpoint = _register(client, admin, failing.url, events=["assessment.created"])
        _assessment(client, booking)
        sender = _sender(app, max_attempts=1)
        try:
            assert sender.deliver_due() == 0
            [delivery] = _deliveries(client, admin, endpoint["id"])
            assert (delivery["status"], delivery["last_error"]) == ("failed", "HTTP 5xx")
            client.post(f"/api/v1/webhooks/{endpoint['id']}/deliveries/{delivery['id']}/redeliver", headers=admin)
            assert sender.deliver_due() == 0
        finally:
            sender.close()
    finally:
        failing.stop()
    [delivery] = _deliveries(client, admin, endpoint["id"])
    assert (delivery["status"], delivery["attempts"], len(failing.received)) == ("failed", 2, 2)


def test_retry_delays_are_spread_around_the_schedule():
    policy = RetryPolicy(base_s=10.0, max_s=3600.0, max_attempts=15)
    for attempts_made, scheduled in [(1, 10.0), (3, 40.0), (12, 3600.0)]:
        delays = [policy.delay_after(attempts_made) for _ in range(200)]
        assert all(0.9 * scheduled <= delay <= 1.1 * scheduled for delay in delays)
        assert len(set(delays)) > 100


def test_the_openapi_document_describes_each_events_payload(client):
    document = client.get("/openapi.json").json()
    assert set(document["webhooks"]) == {*ALL_EVENTS, "webhook.test"}
    for event in ALL_EVENTS:
        operation = document["webhooks"][event]["post"]
        assert operation["requestBody"]["content"]["application/json"]["schema"] == {
            "$ref": "#/components/schemas/AssessmentEvent"}
        assert "webhook-signature" in operation["description"]
    event_schema = document["components"]["schemas"]["AssessmentEvent"]
    assert set(event_schema["required"]) == {"id", "type", "occurred_at", "assessment"}
    assert document["components"]["schemas"]["WebhookAssessment"]["properties"]["category"] == {
        "$ref": "#/components/schemas/Category"}
    assert document["components"]["schemas"]["Category"]["enum"] == ["safe", "critical", "unsafe"]
    operation_ids = {operation["operationId"] for path in document["paths"].values() for operation in path.values()
                     if "webhooks" in operation.get("tags", [])}
    assert operation_ids >= {"createWebhook", "listWebhooks", "rotateWebhookSecret", "sendTestWebhookEvent",
                             "listWebhookDeliveries", "redeliverWebhookDelivery"}
