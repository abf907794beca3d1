"""The admin's webhook pages: register an endpoint, see its deliveries and attempts, pause it."""

from __future__ import annotations

import pytest

from app.webhook_sender import RetryPolicy, WebhookSender
from tests.support.webhook_receiver import LOOPBACK_RECEIVERS, WebhookReceiver

from .conftest import make_page_settings
from .helpers import saved_assessment_id

SECRET = "booking-system-shared-secret-0123"


@pytest.fixture
def page_settings(database_url):
    # The webhook pages take ids and text straight to the database: both backends.
    return make_page_settings(database_url, webhook_allow_private=True, webhook_allowed_ports="1-65535")


def _register(client, **changes):
    data = {"url": "http://127.0.0.1:9/hooks", "secret": SECRET, "description": "Booking system",
            "events": ["assessment.created", "assessment.approved"]}
    data.update(changes)
    return client.post_form("/catalogue/webhooks", data)


def test_an_admin_registers_an_endpoint_and_sees_its_failed_attempts(login_as, page_app):
    admin = login_as("adam")
    assert admin.get("/catalogue/webhooks").status_code == 200
    response = _register(admin)
    assert response.status_code == 303
    listing = admin.get("/catalogue/webhooks?saved=1").text
    assert "http://127.0.0.1:9/hooks" in listing and "Endpoint registered" in listing
    assert SECRET not in listing

    assessment_id = saved_assessment_id(login_as("pia"))
    sender = WebhookSender(page_app.state.session_factory, policy=RetryPolicy(10.0, 3600.0, 15), timeout_s=2.0,
                           addresses=LOOPBACK_RECEIVERS)
    try:
        assert sender.deliver_due() == 0  # nothing listens on port 9
    finally:
        sender.close()
    detail = admin.get("/catalogue/webhooks/1")
    assert detail.status_code == 200
    assert f"/assessments/{assessment_id}" in detail.text
    assert 'data-status="pending"' in detail.text and "could not connect" in detail.text

    assert admin.post_form("/catalogue/webhooks/1/active", {"active": "false"}).status_code == 303
    assert "Deliveries wait until the endpoint is resumed" in admin.get("/catalogue/webhooks/1").text


def test_a_bad_url_gets_its_message_next_to_the_field_and_nothing_is_stored(login_as):
    admin = login_as("adam")
    admin.get("/catalogue/webhooks")
    response = _register(admin, url="ftp://example.org/x", events=[])
    assert response.status_code == 422
    assert 'id="url-error" data-error-for="url">Must be an http:// or https:// address with a host.' in response.text
    assert 'id="events-error" data-error-for="events">Choose at least one' in response.text
    assert SECRET not in response.text
    assert "No endpoint is registered." in response.text


def test_webhooks_are_for_admins_only(login_as):
    approver = login_as("anna")
    assert approver.get("/catalogue/webhooks").status_code == 403
    assert "/catalogue/webhooks" not in approver.get("/assessments").text
    assert _register(approver).status_code == 403


@pytest.mark.parametrize("method, path", [
    ("get", "/catalogue/webhooks/1"), ("post", "/catalogue/webhooks/1/active"),
    ("post", "/catalogue/webhooks/1/test"), ("post", "/catalogue/webhooks/1/secret"),
    ("post", "/catalogue/webhooks/1/deliveries/1/redeliver"), ("get", "/catalogue/webhooks/999999999999999999999"),
])
def test_every_endpoint_page_refuses_a_non_admin_before_looking_the_endpoint_up(login_as, method, path):
    admin = login_as("adam")
    admin.get("/catalogue/webhooks")
    assert _register(admin).status_code == 303
    approver = login_as("anna")
    response = approver.get(path) if method == "get" else approver.post_form(path, {"active": "false"})
    assert response.status_code == 403
    assert "Admins only" in response.text and "Webhook endpoints are kept by admins." in response.text
    # The page's frame still shows who is signed in.
    assert "anna" in response.text


@pytest.mark.parametrize("url", ["http://a..b/", "http://127.0.0.1:abc/", "http://[::1/", "http://x.org/a\r\nX: 1",
                                 "http://x.org/\x00"])
def test_a_url_the_sender_cannot_build_gets_its_message_next_to_the_field(login_as, url):
    admin = login_as("adam")
    admin.get("/catalogue/webhooks")
    response = _register(admin, url=url)
    assert response.status_code == 422, response.text
    assert 'id="url-error" data-error-for="url">' in response.text
    assert "No endpoint is registered." in response.text


@pytest.mark.parametrize("field", ["description", "secret"])
def test_a_nul_in_a_field_gets_its_message_next_to_the_field(login_as, field):
    admin = login_as("adam")
    admin.get("/catalogue/webhooks")
    response = _register(admin, **{field: "Booking\x00system-0123456789"})
    assert response.status_code == 422, response.text
    assert f'id="{field}-error" data-error-for="{field}">Must not contain control characters' in response.text
    assert "No endpoint is registered." in response.text


@pytest.mark.parametrize("endpoint_id", [2**31, 10**20])
def test_an_endpoint_id_no_record_can_have_is_not_found(login_as, endpoint_id):
    admin = login_as("adam")
    assert admin.get(f"/catalogue/webhooks/{endpoint_id}").status_code == 404
    admin.get("/catalogue/webhooks")
    assert admin.post_form(f"/catalogue/webhooks/{endpoint_id}/active", {"active": "false"}).status_code == 404


def _sender(page_app) -> WebhookSender:
    return WebhookSender(page_app.state.session_factory, policy=RetryPolicy(10.0, 3600.0, 15), timeout_s=5.0,
                         addresses=LOOPBACK_RECEIVERS)


def test_an_admin_sends_a_test_event_and_sends_a_delivery_again_from_the_page(login_as, page_app):
    receiver = WebhookReceiver().start()
    try:
        admin = login_as("adam")
        admin.get("/catalogue/webhooks")
        assert _register(admin, url=receiver.url).status_code == 303
        admin.get("/catalogue/webhooks/1")
        sent = admin.post_form("/catalogue/webhooks/1/test", {})
        assert (sent.status_code, sent.headers["location"]) == (303, "/catalogue/webhooks/1?done=test")
        assert "A test event is on its way" in admin.get("/catalogue/webhooks/1?done=test").text
        sender = _sender(page_app)
        try:
            assert sender.deliver_due() == 1
            detail = admin.get("/catalogue/webhooks/1").text
            assert "Test event" in detail and 'data-status="delivered"' in detail
            again = admin.post_form("/catalogue/webhooks/1/deliveries/1/redeliver", {})
            assert again.status_code == 303
            assert 'data-status="pending"' in admin.get("/catalogue/webhooks/1?done=redelivered").text
            assert sender.deliver_due() == 1
        finally:
            sender.close()
        assert admin.post_form("/catalogue/webhooks/1/deliveries/99/redeliver", {}).status_code == 404
    finally:
        receiver.stop()
    first, second = receiver.received
    assert first.event["type"] == "webhook.test" and first.headers["webhook-id"] == second.headers["webhook-id"]
    assert first.verifies_with(SECRET.encode())


def test_an_admin_rotates_the_secret_from_the_page(login_as, page_app):
    receiver = WebhookReceiver().start()
    new_secret = "the-next-shared-secret-4567"
    try:
        admin = login_as("adam")
        admin.get("/catalogue/webhooks")
        assert _register(admin, url=receiver.url).status_code == 303
        admin.get("/catalogue/webhooks/1")
        refused = admin.post_form("/catalogue/webhooks/1/secret", {"secret": "short", "overlap_hours": "2"})
        assert refused.status_code == 422
        assert 'id="secret-error" data-error-for="secret">Must be 16 to 200 characters.' in refused.text
        refused = admin.post_form("/catalogue/webhooks/1/secret", {"secret": new_secret, "overlap_hours": "a day"})
        assert 'id="overlap_hours-error" data-error-for="overlap_hours">Must be a number of hours' in refused.text
        rotated = admin.post_form("/catalogue/webhooks/1/secret", {"secret": new_secret, "overlap_hours": "2"})
        assert rotated.status_code == 303
        detail = admin.get("/catalogue/webhooks/1?done=rotated").text
        assert "The secret is rotated" in detail and 'data-rotation="under-way"' in detail
        assert new_secret not in detail and SECRET not in detail
        admin.post_form("/catalogue/webhooks/1/test", {})
        sender = _sender(page_app)
        try:
            assert sender.deliver_due() == 1
        finally:
            sender.close()
    finally:
        receiver.stop()
    [request] = receiver.received
    assert request.verifies_with(new_secret.encode()) and request.verifies_with(SECRET.encode())


def test_by_default_an_internal_address_gets_its_message_next_to_the_field(login_as, page_app):
    page_app.state.settings = page_app.state.settings.model_copy(
        update={"webhook_allow_private": False, "webhook_allowed_ports": "80,443"})
    admin = login_as("adam")
    admin.get("/catalogue/webhooks")
    response = _register(admin, url="http://169.254.169.254/latest/meta-data/")
    assert response.status_code == 422
    assert 'id="url-error" data-error-for="url">Is refused: the address is not public' in response.text
    assert "No endpoint is registered." in response.text
