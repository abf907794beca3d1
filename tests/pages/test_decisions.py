"""The detail page and the approver's decision: role rules, audit events, read-only once decided."""

from __future__ import annotations

from sqlalchemy import select

from app.models import Assessment, AuditEvent

from .helpers import by_id, elements, saved_assessment_id

SCRIPT = "<script>alert('x')</script>"


def _assessment(db, assessment_id: int) -> Assessment:
    db.expire_all()
    return db.get(Assessment, assessment_id)


def _decision_events(db, assessment_id: int) -> list[AuditEvent]:
    db.expire_all()
    return list(
        db.scalars(
            select(AuditEvent)
            .where(AuditEvent.entity == "assessment", AuditEvent.entity_id == str(assessment_id),
                   AuditEvent.action.in_(["assessment.approved", "assessment.rejected"]))
        )
    )


def _buttons(html: str) -> set[str]:
    return {e.text.strip() for e in elements(html) if e.tag == "button"}


def test_detail_page_shows_inputs_result_pictures_and_history(planner_client):
    assessment_id = saved_assessment_id(planner_client)
    html = planner_client.get(f"/assessments/{assessment_id}").text
    assert f"Assessment #{assessment_id}" in html
    assert "Pending approval" in html
    assert 'data-category="safe"' in html
    assert html.count("<svg") == 3
    # The multibody simulation's curve joins the record when it is decided (docs/views.md).
    assert 'class="curve-simulation"' not in html
    assert "added to the record when the assessment is approved or rejected" in html
    assert "Diesel generator set" in html and "BK-2001" in html
    assert "Houcon RR-GC-40ft/120t" in html and "Data source:" in html
    assert f'href="/assessments/{assessment_id}/report"' in html
    assert f'href="/assessments/{assessment_id}/report.pdf"' in html
    assert "Created" in html and "pia" in html


def test_the_decision_adds_the_simulated_curve_to_the_stored_verdict(planner_client, approver_client, db):
    from rollover_core.assessment import load_verdict

    from app.models import Assessment

    assessment_id = saved_assessment_id(planner_client)
    assert load_verdict(db.get(Assessment, assessment_id).results).pictures.simulated_curve is None
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "Lashing as per plan L-7."})
    db.expire_all()
    simulated = load_verdict(db.get(Assessment, assessment_id).results).pictures.simulated_curve
    assert simulated is not None and len(simulated.bump_height_m) == 16
    html = planner_client.get(f"/assessments/{assessment_id}").text
    assert 'class="curve-simulation"' in html


def test_planners_see_no_decision_buttons_and_cannot_decide(planner_client, login_as, db):
    assessment_id = saved_assessment_id(planner_client)
    other_planner = login_as("paul")
    html = other_planner.get(f"/assessments/{assessment_id}").text
    assert "Planners cannot approve or reject" in html
    assert not {"Approve", "Reject"} & _buttons(html)
    for action in ("approve", "reject"):
        response = other_planner.post_form(f"/assessments/{assessment_id}/{action}", {"comment": "fine by me"})
        assert response.status_code == 403
        assert "needs the approver role" in response.text
    assert _assessment(db, assessment_id).status == "pending"
    assert _decision_events(db, assessment_id) == []


def test_an_approver_cannot_approve_their_own_assessment(approver_client, db):
    assessment_id = saved_assessment_id(approver_client)
    html = approver_client.get(f"/assessments/{assessment_id}").text
    assert "another approver must approve or reject it" in html
    assert "Approve" not in _buttons(html)
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "mine"})
    assert response.status_code == 403
    assert "another approver must approve or reject it" in response.text
    assert _assessment(db, assessment_id).status == "pending"
    assert _decision_events(db, assessment_id) == []


def test_another_approver_approves_with_a_comment(planner_client, approver_client, db):
    assessment_id = saved_assessment_id(planner_client)
    page = approver_client.get(f"/assessments/{assessment_id}").text
    assert {"Approve", "Reject"} <= _buttons(page)
    assert by_id(page, "comment") is not None
    response = approver_client.post_form(
        f"/assessments/{assessment_id}/approve", {"comment": "Lashing as per plan L-7."}
    )
    assert response.status_code == 303
    assert response.headers["location"] == f"/assessments/{assessment_id}?decided=approved"
    stored = _assessment(db, assessment_id)
    assert (stored.status, stored.decided_by, stored.decision_comment) == ("approved", "user:anna", "Lashing as per plan L-7.")
    assert stored.decided_at is not None
    [event] = _decision_events(db, assessment_id)
    assert (event.action, event.actor, event.details["comment"]) == ("assessment.approved", "user:anna", "Lashing as per plan L-7.")
    html = approver_client.get(response.headers["location"]).text
    assert "Assessment approved. It can no longer be changed." in html
    assert "Lashing as per plan L-7." in html


def test_an_approver_cannot_reject_their_own_assessment_either(approver_client, db):
    assessment_id = saved_assessment_id(approver_client)
    assert "Reject" not in _buttons(approver_client.get(f"/assessments/{assessment_id}").text)
    response = approver_client.post_form(f"/assessments/{assessment_id}/reject", {"comment": "Wrong CG height"})
    assert response.status_code == 403
    assert "someone else must approve or reject it" in response.text
    assert _assessment(db, assessment_id).status == "pending"
    assert _decision_events(db, assessment_id) == []


def test_admins_approve_too(planner_client, admin_client, db):
    assessment_id = saved_assessment_id(planner_client)
    admin_client.get(f"/assessments/{assessment_id}")
    response = admin_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": ""})
    assert response.status_code == 303
    assert _assessment(db, assessment_id).decided_by == "user:adam"


def test_rejecting_needs_a_reason(planner_client, approver_client, db):
    assessment_id = saved_assessment_id(planner_client)
    approver_client.get(f"/assessments/{assessment_id}")
    response = approver_client.post_form(f"/assessments/{assessment_id}/reject", {"comment": "  "})
    assert response.status_code == 422
    assert "Say why the assessment is rejected" in response.text
    assert _assessment(db, assessment_id).status == "pending"


def test_a_decided_assessment_is_read_only(planner_client, approver_client, second_approver_client, db):
    assessment_id = saved_assessment_id(planner_client)
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/reject", {"comment": "CG height not documented"})
    html = second_approver_client.get(f"/assessments/{assessment_id}").text
    assert "A decided assessment is read-only" in html
    assert not {"Approve", "Reject"} & _buttons(html)
    assert 'action="/assessments/' + str(assessment_id) not in html
    for action in ("approve", "reject"):
        response = second_approver_client.post_form(f"/assessments/{assessment_id}/{action}", {"comment": "override"})
        assert response.status_code == 409
        assert "cannot change" in response.text
    stored = _assessment(db, assessment_id)
    assert (stored.status, stored.decided_by) == ("rejected", "user:anna")
    assert len(_decision_events(db, assessment_id)) == 1


def test_history_lists_each_event(planner_client, approver_client):
    assessment_id = saved_assessment_id(planner_client)
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "ok"})
    html = planner_client.get(f"/assessments/{assessment_id}").text
    history = html[html.index('id="history-heading"'):]
    assert "Created" in history and "Approved: ok" in history
    assert "anna" in history and "pia" in history


def test_unknown_assessment_is_a_404_page(planner_client):
    for path in ("/assessments/999", "/assessments/999/report", "/assessments/999/report.pdf"):
        response = planner_client.get(path)
        assert response.status_code == 404
        assert "Assessment 999 does not exist." in response.text
    planner_client.get("/assessments")
    assert planner_client.post_form("/assessments/999/approve", {"comment": ""}).status_code == 404


def test_markup_in_description_and_comment_is_shown_as_text(planner_client, approver_client):
    assessment_id = saved_assessment_id(planner_client, description=SCRIPT, booking_ref="<b>BK</b>")
    approver_client.get(f"/assessments/{assessment_id}")
    approver_client.post_form(f"/assessments/{assessment_id}/reject", {"comment": SCRIPT})
    for path in (f"/assessments/{assessment_id}", "/assessments", f"/assessments/{assessment_id}/report"):
        html = planner_client.get(path).text
        assert SCRIPT not in html and "<b>BK</b>" not in html, path
        assert "&lt;script&gt;" in html, path


def test_an_assessment_from_the_booking_system_is_shown_and_approved_on_the_pages(page_app, approver_client, db):
    from app.services.actors import Actor
    from app.services.assessments import SiteRequest, create_assessment
    from app.services.auth import create_api_key

    with page_app.state.session_factory.begin() as session:
        key = create_api_key(session, name="booking-system", role="booking", actor=Actor.system("tests"))
        actor = Actor(kind="api_key", name=key.record.name, role="booking")
        stored = create_assessment(
            session, trailer_type_id=2, site=SiteRequest(design_bump_height_m=0.05, safety_margin_deg=5.0), actor=actor,
            cargo={"description": "Boat on cradle", "booking_ref": "BK-API-1", "mass_kg": 30000.0,
                   "length_m": 8.0, "width_m": 2.4, "height_m": 3.5, "cg_lateral_offset_m": 0.0,
                   "cg_from_rear_m": 5.0, "cg_height_above_deck_m": 1.4},
        )
        assessment_id = stored.id
    html = approver_client.get(f"/assessments/{assessment_id}").text
    assert "booking-system (API key)" in html
    response = approver_client.post_form(f"/assessments/{assessment_id}/approve", {"comment": "ok"})
    assert response.status_code == 303
    report = approver_client.get(f"/assessments/{assessment_id}/report").text
    assert "booking-system (API key)" in report and "Approved by anna" in report
