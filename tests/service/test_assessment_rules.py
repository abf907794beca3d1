"""The assessment rules as the pages use them: through the services, with user actors."""

import pytest

from app.models import Assessment
from app.services.actors import Actor
from app.services.assessments import SiteRequest, approve_assessment, create_assessment, get_assessment, reject_assessment
from app.services.errors import Conflict, PermissionDenied

GENERATOR = {
    "description": "Generator",
    "booking_ref": "BK-9",
    "mass_kg": 60000.0,
    "length_m": 6.0,
    "width_m": 2.5,
    "height_m": 3.0,
    "cg_lateral_offset_m": 0.0,
    "cg_from_rear_m": 5.0,
    "cg_height_above_deck_m": 1.5,
}
PLANNER = Actor(kind="user", name="pat", role="planner")
APPROVER = Actor(kind="user", name="alex", role="approver")
ADMIN = Actor(kind="user", name="ada", role="admin")


@pytest.fixture
def session(app):
    session = app.state.session_factory()
    yield session
    session.rollback()
    session.close()


def _create(session, actor) -> Assessment:
    return create_assessment(
        session, trailer_type_id=2, cargo=GENERATOR, site=SiteRequest(design_bump_height_m=0.05, safety_margin_deg=5.0), actor=actor
    )


def test_a_planner_creates_but_cannot_decide(session):
    assessment = _create(session, PLANNER)
    assert assessment.created_by == "user:pat" and assessment.status == "pending"
    with pytest.raises(PermissionDenied):
        approve_assessment(session, assessment.id, actor=PLANNER, comment="looks fine")
    with pytest.raises(PermissionDenied):
        reject_assessment(session, assessment.id, actor=PLANNER, comment="no")


def test_nobody_decides_an_assessment_they_created(session):
    own = _create(session, APPROVER)
    with pytest.raises(PermissionDenied, match="someone else must approve or reject it"):
        approve_assessment(session, own.id, actor=APPROVER, comment="")
    with pytest.raises(PermissionDenied, match="someone else"):
        reject_assessment(session, own.id, actor=APPROVER, comment="wrong cargo")
    # Not even as an admin.
    with pytest.raises(PermissionDenied):
        approve_assessment(session, own.id, actor=Actor(kind="user", name="alex", role="admin"), comment="")
    by_admin = _create(session, ADMIN)
    with pytest.raises(PermissionDenied):
        approve_assessment(session, by_admin.id, actor=ADMIN, comment="")
    # Another approver (or an admin) can.
    approved = approve_assessment(session, own.id, actor=ADMIN, comment="checked")
    assert (approved.status, approved.decided_by) == ("approved", "user:ada")


def test_an_api_key_and_a_user_of_the_same_name_are_different_actors(session):
    created_by_key = _create(session, Actor(kind="api_key", name="alex", role="booking"))
    assert approve_assessment(session, created_by_key.id, actor=APPROVER, comment="").status == "approved"


def test_a_decided_assessment_cannot_be_changed_through_the_orm(session):
    assessment = _create(session, PLANNER)
    approve_assessment(session, assessment.id, actor=APPROVER, comment="ok")
    session.commit()
    stored = get_assessment(session, assessment.id)
    stored.category = "unsafe"
    with pytest.raises(Conflict):
        session.flush()
    session.rollback()
    assert get_assessment(session, assessment.id).category == "safe"


def test_a_pending_assessment_can_still_be_written(session):
    assessment = _create(session, PLANNER)
    session.commit()
    assessment.decision_comment = "draft note"
    session.flush()


def test_the_audit_trail_of_an_assessment(session):
    from app.services.audit import list_events

    assessment = _create(session, PLANNER)
    approve_assessment(session, assessment.id, actor=APPROVER, comment="ok")
    session.flush()
    events, total = list_events(session, entity="assessment", entity_id=assessment.id)
    assert total == 2
    assert [(e.action, e.actor) for e in events] == [
        ("assessment.created", "user:pat"),
        ("assessment.approved", "user:alex"),
    ]
    assert events[0].details["cargo_id"] == assessment.cargo_id
    assert events[0].details["cargo_created"] is True
