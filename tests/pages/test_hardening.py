"""Issue 13 in the pages, on SQLite and on PostgreSQL: the decision page, the form's limits,
control characters, odd ids and page numbers, login throttling, sessions that end on the
server, and the PDF render cap."""

from __future__ import annotations

from datetime import timedelta

import pytest
from sqlalchemy import select, update

from app.models import Assessment, AuditEvent, LoginFailure, utcnow
from app.services.actors import Actor
from app.services.assessments import create_assessment

from .conftest import make_page_settings
from .helpers import PageClient, by_id, elements, field_error, form, saved_assessment_id

PIA = Actor(kind="user", name="pia", role="planner")
HOUCON_30FT = 1
CARGO = {
    "description": "Diesel generator set", "booking_ref": "BK-1001", "mass_kg": 60000.0, "length_m": 6.0,
    "width_m": 2.5, "height_m": 3.0, "cg_lateral_offset_m": 0.0, "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.5,
}


@pytest.fixture
def page_settings(database_url):
    """The page fixtures of conftest.py, here on both databases."""
    return make_page_settings(database_url)


def _buttons(html: str) -> set[str]:
    return {e.text.strip() for e in elements(html) if e.tag == "button"}


def _stored(page_app, assessment_id: int) -> Assessment:
    with page_app.state.session_factory() as session:
        return session.get(Assessment, assessment_id)


# --- Decisions ---------------------------------------------------------------------------


def test_an_unsafe_assessment_shows_no_approve_button_and_says_why(planner_client, approver_client, page_app):
    assessment_id = saved_assessment_id(planner_client, mass_t="130")  # over the 120 t SWL
    html = approver_client.get(f"/assessments/{assessment_id}").text
    assert 'data-category="unsafe"' in html
    assert _buttons(html) >= {"Reject"} and "Approve" not in _buttons(html)
    assert "This assessment is unsafe, so it cannot be approved. Reject it" in by_id(html, "why-not-approve").text
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "fine"})
    assert response.status_code == 409
    assert "cannot be approved" in response.text
    assert _stored(page_app, assessment_id).status == "pending"


def test_a_critical_assessment_is_approved_with_conditions_printed_on_the_report(users, approver_client, page_app):
    with page_app.state.session_factory.begin() as session:
        assessment_id = create_assessment(session, trailer_type_id=HOUCON_30FT, cargo=CARGO, actor=PIA).id
    html = approver_client.get(f"/assessments/{assessment_id}").text
    assert 'data-category="critical"' in html
    assert "Conditions of approval" in html and "state the measures taken" in by_id(html, "comment-help").text
    refused = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": " "})
    assert refused.status_code == 422 and "measures taken" in refused.text
    assert _stored(page_app, assessment_id).status == "pending"
    conditions = "Ramp lip ground flat; escort at walking pace."
    assert approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": conditions}).status_code == 303
    report = approver_client.get(f"/assessments/{assessment_id}/report").text
    comment = next(e for e in elements(report) if e.attrs.get("class") == "comment")
    assert conditions in comment.text
    assert '<div class="comment"><strong>Conditions of approval:</strong>' in report


# --- The form's limits -----------------------------------------------------------------


def test_the_form_shows_each_fields_limits_from_the_one_set(planner_client):
    html = planner_client.get("/assessments/new").text
    assert "Limits: 0.01–1000 t." in by_id(html, "mass_t-help").text
    # A text field for decimals (a number input sends nothing for "4e"); the range is the
    # server's, stated in the help.
    assert by_id(html, "mass_t").attrs.get("inputmode") == "decimal"
    assert "Limits: 0.001–1 m." in by_id(html, "design_bump_height_m-help").text


def test_the_form_reports_every_wrong_field_at_once_with_and_without_javascript(planner_client):
    wrong = form(mass_t="1e17", width_m="-1", height_m="99", safety_margin_deg="60")
    page = planner_client.post_form("/assessments/new", {**wrong, "action": "check"})
    assert page.status_code == 422
    for name, message in (("mass_t", "Must be within 0.01–1000 t."), ("width_m", "Must be within 0.05–6 m."),
                          ("height_m", "Must be within 0.05–8 m."), ("safety_margin_deg", "Must be within 0–45°.")):
        assert field_error(page.text, name) == message
    preview = planner_client.post_form("/pages-api/preview", wrong,
                                       headers={"X-CSRFToken": planner_client.token()}).json()
    assert set(preview["errors"]) == {"mass_t", "width_m", "height_m", "safety_margin_deg"}


# --- Control characters (item 1) ------------------------------------------------------


def test_control_characters_in_forms_are_refused_next_to_the_field(planner_client, page_app):
    response = planner_client.post_form("/assessments/new", {**form(description="Gen\x00set"), "action": "save"})
    assert response.status_code == 422
    assert "control characters" in field_error(response.text, "description")
    with page_app.state.session_factory() as session:
        assert session.scalar(select(Assessment.id)) is None


def test_control_characters_in_the_login_form_are_a_login_failure_naming_the_field(anonymous, users):
    response = anonymous.login("pia\x00", "pia-planner-password")
    assert response.status_code == 422 and "User name: remove the control characters" in response.text
    response = anonymous.login("pia", "pia-planner-password\x00")
    assert response.status_code == 422 and "Password: remove the control characters" in response.text


def test_control_characters_in_list_filters_and_comments(planner_client, approver_client, page_app):
    response = planner_client.get("/assessments", params={"booking_ref": "BK\x00"})
    assert response.status_code == 422 and "booking ref must not contain control characters" in response.text
    assessment_id = saved_assessment_id(planner_client)
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "ok\x00"})
    assert response.status_code == 422 and "control characters" in response.text
    assert _stored(page_app, assessment_id).status == "pending"


# --- Ids and page numbers (item 2) ---------------------------------------------------------


def test_huge_or_malformed_ids_and_page_numbers_are_404_pages(planner_client, approver_client, admin_client):
    huge = "9" * 30
    for path in (f"/assessments/{huge}", f"/assessments/{huge}/report", f"/assessments/{huge}/report.pdf",
                 "/assessments/2147483648", "/assessments/abc", "/assessments/%C2%B2", "/assessments/-1"):
        response = planner_client.get(path)
        assert response.status_code == 404, path
        assert "text/html" in response.headers["content-type"]
    assert approver_client.post_form(f"/assessments/{huge}/approve", {"comment": "x"}).status_code == 404
    for catalogue in ("trailer-types", "sites"):
        for record_id in (huge, "2147483648", "abc", "-1"):
            response = admin_client.get(f"/catalogue/{catalogue}/{record_id}/edit")
            assert response.status_code == 404, (catalogue, record_id)
            assert "text/html" in response.headers["content-type"]
            assert f"{record_id[:40]} does not exist." in response.text
        assert admin_client.post_form(f"/catalogue/{catalogue}/{huge}/edit", {}).status_code == 404
        assert admin_client.get(f"/catalogue/{catalogue}?saved={huge}").status_code == 200
    assert planner_client.get("/assessments?page=9223372036854775807").status_code == 404
    listed = planner_client.get(f"/assessments?trailer_type_id={huge}")
    assert listed.status_code == 200


# --- Login throttling (item 3) ----------------------------------------------------------


def _fail(client: PageClient, username: str = "pia"):
    return client.login(username, "not-the-password")


def test_five_failures_then_429_with_a_growing_retry_after_and_an_audit_event(anonymous, users, page_app):
    for _ in range(5):
        assert _fail(anonymous).status_code == 401
    refused = anonymous.login("pia")  # even the right password is not tried now
    assert refused.status_code == 429
    assert refused.headers["retry-after"] == "30"
    assert "Too many failed logins" in refused.text
    with page_app.state.session_factory.begin() as session:
        [event] = session.scalars(select(AuditEvent).where(AuditEvent.action == "login.throttled")).all()
        assert event.details["scope"] == "username" and event.details["failures"] == 5
        # The block has run out: the next failure blocks for twice as long.
        session.execute(update(LoginFailure).values(blocked_until=utcnow() - timedelta(seconds=1)))
    assert _fail(anonymous).status_code == 401
    assert anonymous.login("pia").headers["retry-after"] == "60"
    # Other user names from the same address are not held up by this one.
    assert anonymous.login("anna").status_code == 303


def test_a_successful_login_clears_the_count(anonymous, users):
    for _ in range(4):
        _fail(anonymous)
    assert anonymous.login("pia").status_code == 303
    for _ in range(4):
        assert _fail(PageClient(anonymous.http.app)).status_code == 401


def test_failures_from_one_address_are_throttled_across_user_names(database_url, users, page_app):
    from app.main import create_app

    strict = create_app(make_page_settings(database_url, login_failures_per_address=3))
    client = PageClient(strict)
    for name in ("nobody-1", "nobody-2", "nobody-3"):
        assert _fail(client, name).status_code == 401
    assert client.login("otto").status_code == 429


def test_throttling_is_shared_by_every_worker_process(database_url, users, page_app):
    from app.main import create_app

    other_worker = create_app(make_page_settings(database_url))
    for _ in range(5):
        _fail(PageClient(page_app))
    assert PageClient(other_worker).login("pia").status_code == 429


# --- Sessions end on the server (item 4) --------------------------------------------------


def _copy_of_cookies(client: PageClient, app) -> PageClient:
    copy = PageClient(app)
    copy.http.cookies.update(client.http.cookies)
    return copy


def test_a_cookie_copied_before_logout_no_longer_works(planner_client, page_app):
    stolen = _copy_of_cookies(planner_client, page_app)
    assert stolen.get("/assessments").status_code == 200
    assert planner_client.post_form("/logout").status_code == 303
    assert stolen.get("/assessments").status_code == 303
    assert stolen.get("/assessments").headers["location"].startswith("/login")


def test_logout_in_one_worker_ends_the_session_in_another(database_url, planner_client, page_app):
    from app.main import create_app

    other_worker = create_app(make_page_settings(database_url))
    elsewhere = _copy_of_cookies(planner_client, other_worker)
    assert elsewhere.get("/assessments").status_code == 200
    planner_client.post_form("/logout")
    assert elsewhere.get("/assessments").status_code == 303


def test_a_password_change_ends_every_session(planner_client, page_app, login_as):
    from app.services.auth import change_password

    second_browser = login_as("pia")
    with page_app.state.session_factory.begin() as session:
        change_password(session, username="pia", password="a-brand-new-password", actor=Actor.system("tests"))
    assert planner_client.get("/assessments").status_code == 303
    assert second_browser.get("/assessments").status_code == 303
    assert PageClient(page_app).login("pia", "a-brand-new-password").status_code == 303


def test_rollover_user_disable_ends_the_users_sessions(planner_client, page_app, database_url, monkeypatch, capsys):
    from app.cli import main
    from app.settings import get_settings

    monkeypatch.setenv("ROLLOVER_DATABASE_URL", database_url)
    get_settings.cache_clear()
    try:
        assert main(["user", "disable", "pia"]) == 0
    finally:
        get_settings.cache_clear()
    assert "Disabled user 'pia'; their sessions have ended." in capsys.readouterr().out
    assert planner_client.get("/assessments").status_code == 303
    assert PageClient(page_app).login("pia").status_code == 401
    with page_app.state.session_factory() as session:
        assert session.scalar(select(AuditEvent.id).where(AuditEvent.action == "user.disabled")) is not None


def test_the_session_cookie_is_secure_by_default_outside_development(database_url, users):
    from app.main import create_app

    app = create_app(make_page_settings(database_url, session_cookie_secure=None))
    client = PageClient(app)
    client.http.base_url = "https://testserver"
    response = client.login("pia")
    assert response.status_code == 303
    cookies = [value for name, value in response.headers.multi_items() if name == "set-cookie"]
    assert any(cookie.startswith("rollover_session=") and "; secure" in cookie.lower() for cookie in cookies)


# --- PDF render cap (item 7) ------------------------------------------------------------


def test_a_full_pdf_queue_answers_503_with_retry_after(database_url, users):
    from app.main import create_app

    app = create_app(make_page_settings(database_url, pdf_renders=1, pdf_render_queue=0))
    planner = PageClient(app)
    assert planner.login("pia").status_code == 303
    assessment_id = saved_assessment_id(planner)
    with app.state.pdf_renders.slot():  # a render in progress
        response = planner.get(f"/assessments/{assessment_id}/report.pdf")
    assert response.status_code == 503
    assert response.headers["retry-after"] == "10"
    assert "Try again in 10 seconds" in response.text
