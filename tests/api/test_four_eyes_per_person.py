"""Issue 25 row 8: four eyes per person. An API key belongs to a person (a booking key may
belong to nobody), and nobody decides, under any of their identities, what they created under
another: on SQLite and PostgreSQL."""

from __future__ import annotations

import pytest
from sqlalchemy import select

from app.db import insert_record
from app.models import ApiKey, Assessment, User
from app.services.actors import Actor
from app.services.assessments import create_assessment, decision_rights
from app.services.auth import actor_for_user, authenticate_api_key, create_api_key
from app.services.errors import InvalidInput, NotAuthenticated

from .helpers import assessment_body, cargo

SYSTEM = Actor.system("tests")


def _person(session, name: str, role: str) -> User:
    # Not through create_user: a password hash costs a second on a busy machine.
    user = User(username=name, role=role, password_hash="!", active=True)
    insert_record(session, user)
    return user


def _key(app, name: str, role: str, for_user: str | None) -> dict[str, str]:
    with app.state.session_factory.begin() as session:
        key = create_api_key(session, name=name, role=role, actor=SYSTEM, for_user=for_user).key
    return {"Authorization": f"Bearer {key}"}


@pytest.fixture
def people(app):
    with app.state.session_factory.begin() as session:
        return {name: actor_for_user(_person(session, name, "approver")) for name in ("approver1", "approver2")}


def test_a_users_own_key_cannot_decide_what_the_user_created(app, client, people):
    with app.state.session_factory.begin() as session:
        created = create_assessment(session, trailer_type_id=2, cargo=cargo(), actor=people["approver1"])
    # The finding: an approver key *named* like the user, now belonging to that user.
    own_key = _key(app, "approver1", "approver", "approver1")
    refused = client.post(f"/api/v1/assessments/{created.id}/approve", headers=own_key, json={"comment": "ok"})
    assert refused.status_code == 403, refused.text
    assert "same person" in refused.json()["error"]["message"]
    other_key = _key(app, "chief-officer", "approver", "approver2")
    assert client.post(f"/api/v1/assessments/{created.id}/approve", headers=other_key,
                       json={"comment": "ok"}).status_code == 200


def test_a_user_cannot_decide_what_their_own_key_created(app, client, people):
    own_key = _key(app, "approver1-integration", "approver", "approver1")
    response = client.post("/api/v1/assessments", headers=own_key, json=assessment_body())
    assert response.status_code == 201
    with app.state.session_factory() as session:
        record = session.get(Assessment, response.json()["id"])
        assert record.created_by == "api-key:approver1-integration" and record.created_by_person == "approver1"
        assert decision_rights(people["approver1"], record).approve_refused_by == "own"
        assert decision_rights(people["approver2"], record).can_approve


def test_a_booking_key_of_no_person_is_nobodys_and_decides_nothing(app, client, booking, people):
    response = client.post("/api/v1/assessments", headers=booking, json=assessment_body())
    assert response.status_code == 201
    with app.state.session_factory() as session:
        record = session.get(Assessment, response.json()["id"])
        assert record.created_by_person is None
        assert decision_rights(people["approver1"], record).can_approve
    assert client.post(f"/api/v1/assessments/{record.id}/approve", headers=booking,
                       json={"comment": "ok"}).status_code == 403


@pytest.mark.parametrize("role", ["approver", "admin"])
def test_an_approver_or_admin_key_needs_a_person(app, role):
    with app.state.session_factory.begin() as session:
        with pytest.raises(InvalidInput) as refused:
            create_api_key(session, name="nobodys", role=role, actor=SYSTEM)
    assert refused.value.fields[0].field == "for_user"


def test_a_key_cannot_have_more_than_its_persons_role_nor_belong_to_nobody_known(app):
    with app.state.session_factory.begin() as session:
        _person(session, "pia", "planner")
        with pytest.raises(InvalidInput) as above:
            create_api_key(session, name="pia-approves", role="approver", actor=SYSTEM, for_user="pia")
        assert above.value.fields[0].field == "role"
        with pytest.raises(InvalidInput) as unknown:
            create_api_key(session, name="ghost", role="approver", actor=SYSTEM, for_user="ghost")
        assert unknown.value.fields[0].field == "for_user"
        assert create_api_key(session, name="pia-books", role="booking", actor=SYSTEM, for_user="pia").key


def test_an_approver_key_of_no_person_from_before_is_refused(app):
    with app.state.session_factory.begin() as session:
        made = create_api_key(session, name="old-approver", role="booking", actor=SYSTEM)
        # As a key made before keys belonged to people was stored.
        session.execute(ApiKey.__table__.update().where(ApiKey.id == made.record.id).values(role="approver"))
    with app.state.session_factory() as session:
        with pytest.raises(NotAuthenticated, match="belongs to no person"):
            authenticate_api_key(session, made.key)


def test_disabling_the_person_stops_their_keys(app, client, people):
    key = _key(app, "approver1-key", "approver", "approver1")
    assert client.get("/api/v1/assessments", headers=key).status_code == 200
    with app.state.session_factory.begin() as session:
        session.scalars(select(User).where(User.username == "approver1")).one().active = False
    app.state.verified_api_keys = type(app.state.verified_api_keys)(ttl_s=0)
    assert client.get("/api/v1/assessments", headers=key).status_code == 401


def test_rollover_api_key_create_for_a_user(app, database_url, monkeypatch, capsys):
    from app.cli import main
    from app.settings import get_settings

    with app.state.session_factory.begin() as session:
        _person(session, "anna", "approver")
    monkeypatch.setenv("ROLLOVER_DATABASE_URL", database_url)
    get_settings.cache_clear()
    try:
        assert main(["api-key", "create", "anna-key", "--role", "approver"]) == 2
        assert "for_user" in capsys.readouterr().err
        assert main(["api-key", "create", "anna-key", "--role", "approver", "--for", "anna"]) == 0
    finally:
        get_settings.cache_clear()
    output = capsys.readouterr().out
    assert "with role approver for anna" in output
    with app.state.session_factory() as session:
        assert authenticate_api_key(session, output.splitlines()[-1]).person == "anna"
