"""The admin's webhook pages: register an endpoint, see its deliveries and attempts, pause it."""

from __future__ import annotations

import pytest

from app.webhook_sender import RetryPolicy, WebhookSender

from .conftest import make_page_settings
from .helpers import saved_assessment_id

SECRET = "booking-system-shared-secret-0123"


@pytest.fixture
def page_settings(database_url):
    # The webhook pages take ids and text straight to the database: both backends.
    return make_page_settings(database_url)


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
    sender = WebhookSender(page_app.state.session_factory, policy=RetryPolicy(10.0, 3600.0, 15), timeout_s=2.0)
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
