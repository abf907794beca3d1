"""CSRF protection of every form, the API's exemption, and the security headers."""

from __future__ import annotations

import re

import pytest
from sqlalchemy import func, select

from app.models import Assessment, TrailerType, User

from .helpers import HOUCON_40FT, elements, form, saved_assessment_id

WRONG_TOKEN = "InRoaXMtaXMtbm90LXRoZS10b2tlbiI.not-a-valid-signature"


def _count(db, model) -> int:
    db.expire_all()
    return db.scalar(select(func.count()).select_from(model))


@pytest.mark.parametrize("token", [None, WRONG_TOKEN])
def test_login_without_a_valid_token_is_refused(anonymous, users, token):
    anonymous.get("/login")
    data = {"username": "pia", "password": "pia-planner-password"}
    if token:
        data["csrftoken"] = token
    response = anonymous.post_form("/login", data, with_token=False)
    assert response.status_code == 403
    assert "security token" in response.text
    assert anonymous.get("/assessments").status_code == 303


def test_login_from_another_site_without_cookies_is_refused(page_app, users):
    # A cross-site form post carries no CSRF cookie; a forged login must still fail.
    from fastapi.testclient import TestClient

    client = TestClient(page_app, follow_redirects=False)
    response = client.post("/login", data={"username": "pia", "password": "pia-planner-password"})
    assert response.status_code == 403


@pytest.mark.parametrize("token", [None, WRONG_TOKEN])
def test_saving_without_a_valid_token_stores_nothing(planner_client, db, token):
    data = {**form(), "action": "save"}
    if token:
        data["csrftoken"] = token
    response = planner_client.post_form("/assessments/new", data, with_token=False)
    assert response.status_code == 403
    assert _count(db, Assessment) == 0


def test_a_token_from_another_session_does_not_work(planner_client, login_as, db):
    other = login_as("paul")
    data = {**form(), "action": "save", "csrftoken": other.token()}
    response = planner_client.post_form("/assessments/new", data, with_token=False)
    assert response.status_code == 403
    assert _count(db, Assessment) == 0


@pytest.mark.parametrize("path", ["/approve", "/reject"])
def test_decisions_without_a_token_are_refused(planner_client, approver_client, db, path):
    assessment_id = saved_assessment_id(planner_client)
    response = approver_client.post_form(
        f"/assessments/{assessment_id}{path}", {"comment": "looks fine"}, with_token=False
    )
    assert response.status_code == 403
    db.expire_all()
    assert db.get(Assessment, assessment_id).status == "pending"


def test_logout_without_a_token_is_refused(planner_client):
    response = planner_client.post_form("/logout", with_token=False)
    assert response.status_code == 403
    assert planner_client.get("/assessments").status_code == 200


def test_catalogue_edit_without_a_token_is_refused(admin_client, db):
    before = _count(db, TrailerType)
    response = admin_client.post_form(
        f"/catalogue/trailer-types/{HOUCON_40FT}/edit", {"name": "Changed"}, with_token=False
    )
    assert response.status_code == 403
    assert _count(db, TrailerType) == before


def test_preview_needs_the_token_in_its_header(planner_client):
    token = planner_client.token()
    refused = planner_client.http.post("/pages-api/preview", data=form())
    assert refused.status_code == 403
    assert refused.json()["detail"]
    wrong = planner_client.http.post("/pages-api/preview", data=form(), headers={"X-CSRFToken": WRONG_TOKEN})
    assert wrong.status_code == 403
    accepted = planner_client.http.post("/pages-api/preview", data=form(), headers={"X-CSRFToken": token})
    assert accepted.status_code == 200


def test_the_bearer_api_needs_no_csrf_token_even_with_browser_cookies(page_app, planner_client, db):
    from app.services.actors import Actor
    from app.services.auth import create_api_key

    with page_app.state.session_factory.begin() as session:
        key = create_api_key(session, name="booking-system", role="booking", actor=Actor.system("tests")).key
    body = {
        "trailer_type_id": HOUCON_40FT,
        "cargo": {
            "description": "Generator", "booking_ref": "BK-API", "mass_kg": 40000.0, "length_m": 6.0,
            "width_m": 2.4, "height_m": 3.2, "cg_lateral_offset_m": 0.0, "cg_from_rear_m": 4.0,
            "cg_height_above_deck_m": 1.2,
        },
    }
    # The planner's client carries the session and CSRF cookies, as a browser would.
    response = planner_client.http.post("/api/v1/assessments", json=body, headers={"Authorization": f"Bearer {key}"})
    assert response.status_code == 201, response.text
    assert _count(db, Assessment) == 1


def test_the_api_does_not_accept_the_page_session_instead_of_a_key(planner_client):
    response = planner_client.http.get("/api/v1/assessments")
    assert response.status_code == 401


def test_pages_send_the_security_headers(planner_client):
    response = planner_client.get("/assessments/new")
    headers = response.headers
    assert headers["x-content-type-options"] == "nosniff"
    assert headers["x-frame-options"] == "DENY"
    assert headers["referrer-policy"] == "same-origin"
    policy = headers["content-security-policy"]
    assert "default-src 'self'" in policy
    assert "frame-ancestors 'none'" in policy
    assert "form-action 'self'" in policy
    assert "unsafe-inline" not in policy
    assert "unsafe-eval" not in policy
    assert headers["cache-control"] == "no-store"


def test_every_inline_style_and_script_carries_the_responses_nonce(planner_client):
    response = planner_client.get("/assessments/new")
    nonce = re.search(r"'nonce-([^']+)'", response.headers["content-security-policy"]).group(1)
    page = elements(response.text)
    inline = [e for e in page if e.tag in ("style", "script")]
    assert {e.tag for e in inline} == {"style", "script"}
    assert all(e.attrs.get("nonce") == nonce for e in inline)
    # Nonces only cover elements; style attributes would be blocked, so none are used.
    assert not [e for e in page if "style" in e.attrs]
    assert not [e for e in page if any(name.startswith("on") for name in e.attrs)]


def test_each_response_gets_a_fresh_nonce(planner_client):
    first = planner_client.get("/assessments/new").headers["content-security-policy"]
    second = planner_client.get("/assessments/new").headers["content-security-policy"]
    assert first != second


def test_login_and_error_pages_get_the_headers_too(anonymous):
    assert "content-security-policy" in anonymous.get("/login").headers
    refused = anonymous.http.post("/login", data={"username": "x", "password": "y"})
    assert refused.status_code == 403
    assert refused.headers["x-frame-options"] == "DENY"


def test_interactive_api_docs_keep_working(anonymous):
    response = anonymous.get("/docs")
    assert response.status_code == 200
    assert "content-security-policy" not in response.headers
    assert response.headers["x-content-type-options"] == "nosniff"


def test_passwords_are_stored_as_argon2_hashes(users, db):
    stored = db.scalars(select(User.password_hash)).all()
    assert stored and all(value.startswith("$argon2") for value in stored)
