import hashlib

import pytest
from sqlalchemy import select

from app.models import ApiKey, AuditEvent, User
from app.services.actors import Actor
from app.services.auth import (
    authenticate_api_key,
    authenticate_user,
    create_api_key,
    create_user,
)
from app.services.errors import Conflict, InvalidInput, NotAuthenticated

CLI = Actor.system("cli:test")


@pytest.fixture
def session(app):
    with app.state.session_factory.begin() as session:
        yield session


def test_api_keys_are_random_shown_once_and_stored_hashed(session):
    first = create_api_key(session, name="booking-a", role="booking", actor=CLI)
    second = create_api_key(session, name="booking-b", role="booking", actor=CLI)
    assert first.key != second.key and len(first.key) > 40
    stored = session.scalars(select(ApiKey).where(ApiKey.name == "booking-a")).one()
    assert first.key not in (stored.key_hash, stored.prefix)
    assert stored.key_hash == hashlib.sha256(first.key.encode()).hexdigest()
    assert first.key.startswith(stored.prefix)
    actor = authenticate_api_key(session, first.key)
    assert (actor.kind, actor.name, actor.role, actor.label) == ("api_key", "booking-a", "booking", "api-key:booking-a")
    event = session.scalars(select(AuditEvent).where(AuditEvent.action == "api_key.created")).first()
    assert event.actor == "system:cli:test" and first.key not in str(event.details)


def test_api_key_rules(session):
    create_api_key(session, name="dup", role="admin", actor=CLI)
    with pytest.raises(Conflict):
        create_api_key(session, name="dup", role="admin", actor=CLI)
    with pytest.raises(InvalidInput):
        create_api_key(session, name="x", role="superuser", actor=CLI)
    with pytest.raises(InvalidInput):
        create_api_key(session, name="  ", role="booking", actor=CLI)
    for presented in (None, "", "rk_unknown", "something else entirely"):
        with pytest.raises(NotAuthenticated):
            authenticate_api_key(session, presented)


def test_users_have_argon2_passwords(session):
    user = create_user(session, username="anna", role="planner", password="correct horse battery", actor=CLI)
    assert user.password_hash.startswith("$argon2")
    assert "correct horse" not in user.password_hash
    assert authenticate_user(session, "anna", "correct horse battery").id == user.id
    assert authenticate_user(session, "anna", "wrong password!") is None
    assert authenticate_user(session, "nobody", "correct horse battery") is None
    user.active = False
    session.flush()
    assert authenticate_user(session, "anna", "correct horse battery") is None


def test_user_rules(session):
    create_user(session, username="bo", role="approver", password="long enough pw", actor=CLI)
    with pytest.raises(Conflict):
        create_user(session, username="bo", role="approver", password="long enough pw", actor=CLI)
    with pytest.raises(InvalidInput) as short:
        create_user(session, username="cy", role="planner", password="short", actor=CLI)
    assert short.value.fields[0].field == "password"
    with pytest.raises(InvalidInput) as role:
        create_user(session, username="cy", role="booking", password="long enough pw", actor=CLI)
    assert role.value.fields[0].field == "role"
    assert session.scalars(select(User.username)).all() == ["bo"]
