import hashlib
import subprocess
import sys
from pathlib import Path

import pytest
from sqlalchemy import select

from app.models import ApiKey, AuditEvent, User
from app.services.actors import Actor
from app.services.auth import (
    authenticate_api_key,
    authenticate_user,
    create_api_key,
    create_api_key_and_person,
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
    create_api_key(session, name="dup", role="booking", actor=CLI)
    with pytest.raises(Conflict):
        create_api_key(session, name="dup", role="booking", actor=CLI)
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


def test_the_verified_key_cache_forgets_after_its_time():
    from app.services.auth import VerifiedKeyCache

    now = [100.0]
    cache = VerifiedKeyCache(ttl_s=30.0, max_entries=2, clock=lambda: now[0])
    actor = Actor(kind="api_key", name="booking", role="booking")
    assert cache.get("rk_one") is None
    cache.put("rk_one", actor)
    assert cache.get("rk_one") == actor
    assert all("rk_one" not in digest for digest in cache._entries)
    now[0] += 29.9
    assert cache.get("rk_one") == actor
    now[0] += 0.2
    assert cache.get("rk_one") is None

    cache.put("rk_a", actor)
    cache.put("rk_b", actor)
    cache.put("rk_c", actor)  # the oldest entry makes room
    assert cache.get("rk_a") is None and cache.get("rk_c") == actor

    off = VerifiedKeyCache(ttl_s=0)
    off.put("rk_one", actor)
    assert off.get("rk_one") is None


def test_revoking_a_key(session):
    from app.services.auth import revoke_api_key
    from app.services.errors import NotFound

    created = create_api_key(session, name="old-system", role="booking", actor=CLI)
    revoked = revoke_api_key(session, name="old-system", actor=CLI)
    assert revoked.revoked_at is not None
    with pytest.raises(NotAuthenticated):
        authenticate_api_key(session, created.key)
    with pytest.raises(NotFound):
        revoke_api_key(session, name="never-existed", actor=CLI)
    actions = session.scalars(select(AuditEvent.action).where(AuditEvent.entity == "api_key")).all()
    assert actions == ["api_key.created", "api_key.revoked"]


def test_a_server_hashes_passwords_with_the_production_argon2_parameters():
    """The suite hashes with cheap parameters in its own process; a process of the service
    itself keeps pwdlib's recommended ones (argon2id, 64 MiB, 3 passes, 4 lanes)."""
    program = (
        "from app.services.auth import _DUMMY_PASSWORD_HASH, _password_hash\n"
        "print(_password_hash.hash('a-password-of-ten'))\n"
        "print(_DUMMY_PASSWORD_HASH)\n"
    )
    done = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=60,
                          cwd=Path(__file__).resolve().parents[2], check=True)
    hashed, dummy = done.stdout.split()
    assert hashed.startswith("$argon2id$v=19$m=65536,t=3,p=4$")
    assert dummy.startswith("$argon2id$v=19$m=65536,t=3,p=4$")


def test_an_approver_key_comes_with_its_person_and_a_booking_key_with_nobody(session):
    approver = create_api_key_and_person(session, name="chief", role="approver", password="chief-password-1",
                                         actor=CLI)
    assert authenticate_api_key(session, approver.key).person == "chief"
    assert authenticate_user(session, "chief", "chief-password-1").role == "approver"
    booking = create_api_key_and_person(session, name="terminal-booking", role="booking", password="unused-pass",
                                        actor=CLI)
    assert authenticate_api_key(session, booking.key).person is None
    assert session.scalars(select(User).where(User.username == "terminal-booking")).one_or_none() is None
