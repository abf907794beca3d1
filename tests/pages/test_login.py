"""Logging in and out, the session cookie, and pages behind the login."""

from __future__ import annotations

import pytest
from sqlalchemy import update

from app.models import User
from app.web_security import SESSION_COOKIE_NAME

from .conftest import make_page_settings
from .helpers import PageClient, by_id, elements


def _session_cookie_header(response) -> str:
    cookies = [v for k, v in response.headers.multi_items() if k == "set-cookie"]
    matching = [c for c in cookies if c.startswith(f"{SESSION_COOKIE_NAME}=")]
    assert matching, cookies
    return matching[0]


def test_login_page_has_labelled_fields_and_a_csrf_field(anonymous):
    response = anonymous.get("/login")
    assert response.status_code == 200
    page = elements(response.text)
    labels = {e.attrs.get("for") for e in page if e.tag == "label"}
    assert {"username", "password"} <= labels
    hidden = [e for e in page if e.tag == "input" and e.attrs.get("name") == "csrftoken"]
    assert hidden and hidden[0].attrs["value"]


def test_login_sets_an_httponly_samesite_session_cookie(anonymous, users):
    response = anonymous.login("pia")
    assert response.status_code == 303
    assert response.headers["location"] == "/"
    cookie = _session_cookie_header(response).lower()
    assert "httponly" in cookie
    assert "samesite=lax" in cookie
    assert "secure" not in cookie.replace("samesite", "")


def test_session_cookie_is_secure_when_the_site_says_so(sqlite_database_url, users):
    from app.main import create_app

    secure_app = create_app(make_page_settings(sqlite_database_url, session_cookie_secure=True))
    client = PageClient(secure_app)
    client.http.base_url = "https://testserver"
    response = client.login("pia")
    assert response.status_code == 303
    assert "; secure" in _session_cookie_header(response).lower()


def test_wrong_password_is_refused_without_a_session(anonymous, users):
    response = anonymous.login("pia", "not-her-password")
    assert response.status_code == 401
    assert "Wrong user name or password." in response.text
    assert anonymous.get("/assessments").status_code == 303


def test_unknown_user_gets_the_same_answer(anonymous, users):
    response = anonymous.login("nobody", "whatever-password")
    assert response.status_code == 401
    assert "Wrong user name or password." in response.text


@pytest.mark.parametrize(
    "path",
    ["/assessments", "/assessments/new", "/assessments/1", "/assessments/1/report",
     "/assessments/1/report.pdf", "/catalogue/trailer-types", "/catalogue/trailer-types/1/edit"],
)
def test_pages_send_a_logged_out_visitor_to_the_login(anonymous, path):
    response = anonymous.get(path)
    assert response.status_code == 303
    assert response.headers["location"].startswith("/login?next=")


def test_login_returns_to_the_page_asked_for(anonymous, users):
    first = anonymous.get("/assessments?status=pending")
    assert first.headers["location"] == "/login?next=/assessments%3Fstatus%3Dpending"
    login_page = anonymous.get(first.headers["location"])
    assert by_id(login_page.text, "username") is not None
    response = anonymous.post_form(
        "/login", {"username": "pia", "password": "pia-planner-password", "next": "/assessments?status=pending"}
    )
    assert response.headers["location"] == "/assessments?status=pending"


@pytest.mark.parametrize("target", ["//evil.example/", "https://evil.example/", "/\\evil.example", "javascript:alert(1)"])
def test_login_never_redirects_off_site(anonymous, users, target):
    anonymous.get("/login")
    response = anonymous.post_form("/login", {"username": "pia", "password": "pia-planner-password", "next": target})
    assert response.status_code == 303
    assert response.headers["location"] == "/"


def test_logout_ends_the_session(planner_client):
    assert planner_client.get("/assessments").status_code == 200
    response = planner_client.post_form("/logout")
    assert response.status_code == 303
    assert response.headers["location"] == "/login?logged_out=1"
    assert planner_client.get("/assessments").status_code == 303
    page = elements(planner_client.get("/login?logged_out=1").text)
    [notice] = [e for e in page if e.attrs.get("class") == "flash" and e.attrs.get("role") == "status"]
    assert notice.text == "You are logged out."


def test_the_plain_login_page_says_nothing_about_logging_out(anonymous):
    assert "logged out" not in anonymous.get("/login").text


def test_a_deactivated_user_is_logged_out(planner_client, db):
    db.execute(update(User).where(User.username == "pia").values(active=False))
    db.commit()
    response = planner_client.get("/assessments")
    assert response.status_code == 303
    assert response.headers["location"].startswith("/login")


def test_home_sends_planners_to_the_form_and_approvers_to_the_queue(planner_client, approver_client, anonymous):
    assert planner_client.get("/").headers["location"] == "/assessments/new"
    assert approver_client.get("/").headers["location"] == "/assessments?status=pending"
    assert anonymous.get("/").headers["location"] == "/login"


def test_navigation_shows_the_user_and_the_catalogue_only_to_admins(planner_client, admin_client):
    planner_page = planner_client.get("/assessments").text
    admin_page = admin_client.get("/assessments").text
    assert "pia · Planner" in planner_page
    assert "/catalogue/trailer-types" not in planner_page
    assert "/catalogue/trailer-types" in admin_page
