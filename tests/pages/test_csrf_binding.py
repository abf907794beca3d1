"""Issue 25 row 9: the CSRF token is bound to the server-side session, and unsafe page requests
from another site are refused by their Origin / Sec-Fetch-Site, on SQLite and PostgreSQL."""

from __future__ import annotations

import pytest
from sqlalchemy import select

from app.models import Assessment

from .conftest import make_page_settings
from .helpers import PageClient, saved_assessment_id


@pytest.fixture
def page_settings(database_url):
    return make_page_settings(database_url)


def _status(page_app, assessment_id: int) -> str:
    with page_app.state.session_factory() as session:
        return session.scalar(select(Assessment.status).where(Assessment.id == assessment_id))


def test_another_persons_token_and_cookies_do_not_work_in_my_session(page_app, planner_client, approver_client):
    assessment_id = saved_assessment_id(planner_client)
    # Everything the planner's browser holds except its session: every cookie but that one.
    for name, value in planner_client.http.cookies.items():
        if name != "rollover_session":
            approver_client.http.cookies.set(name, value)
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve",
                                         {"comment": "ok", "csrftoken": planner_client.token()})
    assert response.status_code == 403
    assert _status(page_app, assessment_id) == "pending"


def test_the_token_changes_when_the_session_does(page_app, users):
    browser = PageClient(page_app)
    anonymous_token = browser.token()
    assert browser.login("anna").status_code == 303
    signed_in_token = browser.get("/assessments").text.split('name="csrftoken" value="')[1].split('"')[0]
    assert signed_in_token != anonymous_token
    # The token from before the login is worth nothing afterwards.
    assert browser.post_form("/logout", {"csrftoken": anonymous_token}).status_code == 403
    assert browser.post_form("/logout", {"csrftoken": signed_in_token}).status_code == 303


@pytest.mark.parametrize("headers", [
    {"Sec-Fetch-Site": "cross-site"},
    {"Sec-Fetch-Site": "same-site"},
    {"Origin": "https://evil.example"},
    {"Origin": "null"},
    {"Origin": "http://testserver.evil.example"},
])
def test_a_cross_site_request_is_refused_even_with_the_right_token(page_app, planner_client, approver_client, headers):
    assessment_id = saved_assessment_id(planner_client)
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "ok"}, headers=headers)
    assert response.status_code == 403
    assert _status(page_app, assessment_id) == "pending"


@pytest.mark.parametrize("headers", [
    {"Sec-Fetch-Site": "same-origin", "Origin": "http://testserver"},
    {"Sec-Fetch-Site": "none"},
    {},  # a client that is no browser sends neither
])
def test_a_same_origin_request_with_the_token_is_taken(page_app, planner_client, approver_client, headers):
    assessment_id = saved_assessment_id(planner_client)
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "ok"}, headers=headers)
    assert response.status_code == 303
    assert _status(page_app, assessment_id) == "approved"


def test_a_cross_site_login_is_refused(anonymous, users):
    anonymous.get("/login")
    response = anonymous.post_form("/login", {"username": "pia", "password": "pia-planner-password"},
                                   headers={"Origin": "https://evil.example"})
    assert response.status_code == 403
