"""API keys for machines and password accounts for people.

An API key is random (``secrets.token_urlsafe``), shown once, and stored as a SHA-256
hash: with 256 bits of entropy a fast hash is enough, and it keeps every request cheap.
Its first characters are stored in clear to find the row. Passwords are low-entropy, so
they are hashed with argon2 (pwdlib).
"""

from __future__ import annotations

import hashlib
import hmac
import secrets
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass

from pwdlib import PasswordHash
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.db import insert_record
from app.limits import CONTROL_CHARACTERS_REASON, has_control_characters
from app.models import API_KEY_ROLES, USER_ROLES, ApiKey, User, utcnow
from app.services.actors import ROLE_RANK, Actor
from app.services.audit import record_event
from app.services.errors import Conflict, InvalidInput, NotAuthenticated, NotFound
from app.services.sessions import end_sessions_of

API_KEY_MARKER = "rk_"
API_KEY_PREFIX_LENGTH = 12
MINIMUM_PASSWORD_LENGTH = 10

_password_hash = PasswordHash.recommended()
# Verified against when the user does not exist, so that the answer takes as long as for
# a wrong password and does not reveal which usernames exist.
_DUMMY_PASSWORD_HASH = _password_hash.hash("not-a-real-password")


@dataclass(frozen=True)
class NewApiKey:
    record: ApiKey
    key: str


def _hash_api_key(key: str) -> str:
    return hashlib.sha256(key.encode()).hexdigest()


def actor_for_api_key(api_key: ApiKey, person: User | None = None) -> Actor:
    return Actor(kind="api_key", name=api_key.name, role=api_key.role, person=person.username if person else None)


def actor_for_user(user: User) -> Actor:
    return Actor(kind="user", name=user.username, role=user.role, person=user.username)


# Only a booking key may belong to nobody: an approver's or an admin's key acts for a person,
# so that the rule "nobody decides what they created" can compare people.
PERSONLESS_KEY_ROLES = ("booking",)


def _check_name(field: str, name: str) -> str:
    name = (name or "").strip()
    if not name or len(name) > 100:
        raise InvalidInput.one(field, "must be 1 to 100 characters")
    if has_control_characters(name):
        raise InvalidInput.one(field, CONTROL_CHARACTERS_REASON)
    return name


def _key_owner(session: Session, role: str, for_user: str | None) -> User | None:
    if for_user is None:
        if role not in PERSONLESS_KEY_ROLES:
            raise InvalidInput.one("for_user", f"an {role} key belongs to a person: name the user it acts for")
        return None
    user = session.scalars(select(User).where(User.username == for_user.strip())).one_or_none()
    if user is None or not user.active:
        raise InvalidInput.one("for_user", f"there is no active user named {for_user!r}")
    if ROLE_RANK[role] > ROLE_RANK[user.role]:
        raise InvalidInput.one("role", f"{user.username} has the {user.role} role; their key cannot have more")
    return user


def create_api_key(session: Session, *, name: str, role: str, actor: Actor, for_user: str | None = None) -> NewApiKey:
    """A new key, acting for the user ``for_user`` (needed for any role but booking)."""
    name = _check_name("name", name)
    if role not in API_KEY_ROLES:
        raise InvalidInput.one("role", f"must be one of {', '.join(API_KEY_ROLES)}")
    owner = _key_owner(session, role, for_user)
    if session.scalar(select(ApiKey.id).where(ApiKey.name == name)) is not None:
        raise Conflict(f"an API key named {name!r} already exists")
    key = API_KEY_MARKER + secrets.token_urlsafe(32)
    record = ApiKey(name=name, role=role, prefix=key[:API_KEY_PREFIX_LENGTH], key_hash=_hash_api_key(key),
                    user_id=owner.id if owner else None)
    insert_record(session, record)
    record_event(
        session, action="api_key.created", entity="api_key", entity_id=record.id, actor=actor,
        details={"name": name, "role": role, "for_user": owner.username if owner else None},
    )
    return NewApiKey(record=record, key=key)


def create_api_key_and_person(session: Session, *, name: str, role: str, password: str,
                              actor: Actor) -> NewApiKey:
    """A key named ``name`` for a new integration. A key of a role that acts for a person
    comes with a new user of the same name and role, with ``password``; a booking key
    belongs to nobody."""
    for_user = None
    if role not in PERSONLESS_KEY_ROLES:
        create_user(session, username=name, role=role, password=password, actor=actor)
        for_user = name
    return create_api_key(session, name=name, role=role, actor=actor, for_user=for_user)


def authenticate_api_key(session: Session, presented_key: str | None) -> Actor:
    """The actor for a presented key; NotAuthenticated for a missing, unknown or revoked key."""
    if not presented_key:
        raise NotAuthenticated("send an API key as 'Authorization: Bearer <key>'")
    found = session.execute(
        select(ApiKey, User)
        .outerjoin(User, User.id == ApiKey.user_id)
        .where(ApiKey.prefix == presented_key[:API_KEY_PREFIX_LENGTH])
    ).one_or_none()
    record, person = found if found is not None else (None, None)
    if (
        record is None
        or record.revoked_at is not None
        or not hmac.compare_digest(record.key_hash, _hash_api_key(presented_key))
    ):
        raise NotAuthenticated("the API key is not valid")
    if person is None and record.role not in PERSONLESS_KEY_ROLES:
        # Made before keys belonged to people: it cannot be told apart from its creator.
        raise NotAuthenticated(
            f"this {record.role} key belongs to no person; create a new one with "
            "'rollover api-key create NAME --role ROLE --for USER'"
        )
    if person is not None and not person.active:
        raise NotAuthenticated("the API key's user is disabled")
    return actor_for_api_key(record, person)


def revoke_api_key(session: Session, *, name: str, actor: Actor) -> ApiKey:
    record = session.scalars(select(ApiKey).where(ApiKey.name == name)).one_or_none()
    if record is None:
        raise NotFound(f"there is no API key named {name!r}")
    if record.revoked_at is None:
        record.revoked_at = utcnow()
        record_event(
            session, action="api_key.revoked", entity="api_key", entity_id=record.id, actor=actor,
            details={"name": name},
        )
    return record


class VerifiedKeyCache:
    """API keys verified in the last ``ttl_s`` seconds, so that a busy client is not looked
    up in the database on every request.

    Entries are keyed by the key's SHA-256, never by the key. A key revoked in the database
    therefore keeps working for at most ``ttl_s`` seconds in a running server; ``ttl_s=0``
    turns the cache off.
    """

    def __init__(self, ttl_s: float, *, max_entries: int = 1024, clock: Callable[[], float] = time.monotonic):
        self._ttl_s = ttl_s
        self._max_entries = max_entries
        self._clock = clock
        self._entries: OrderedDict[str, tuple[Actor, float]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, presented_key: str) -> Actor | None:
        if self._ttl_s <= 0:
            return None
        digest = _hash_api_key(presented_key)
        with self._lock:
            entry = self._entries.get(digest)
            if entry is None:
                return None
            actor, expires_at = entry
            if self._clock() >= expires_at:
                del self._entries[digest]
                return None
            return actor

    def put(self, presented_key: str, actor: Actor) -> None:
        if self._ttl_s <= 0:
            return
        with self._lock:
            self._entries[_hash_api_key(presented_key)] = (actor, self._clock() + self._ttl_s)
            while len(self._entries) > self._max_entries:
                self._entries.popitem(last=False)


def create_user(session: Session, *, username: str, role: str, password: str, actor: Actor) -> User:
    username = _check_name("username", username)
    if role not in USER_ROLES:
        raise InvalidInput.one("role", f"must be one of {', '.join(USER_ROLES)}")
    _check_password(password)
    if session.scalar(select(User.id).where(User.username == username)) is not None:
        raise Conflict(f"a user named {username!r} already exists")
    user = User(username=username, role=role, password_hash=_password_hash.hash(password), active=True)
    insert_record(session, user)
    record_event(
        session, action="user.created", entity="user", entity_id=user.id, actor=actor,
        details={"username": username, "role": role},
    )
    return user


def authenticate_user(session: Session, username: str, password: str) -> User | None:
    """The active user with this username and password, or None."""
    user = session.scalars(select(User).where(User.username == (username or "").strip())).one_or_none()
    if user is None or not user.active:
        _password_hash.verify(password or "", _DUMMY_PASSWORD_HASH)
        return None
    valid, updated_hash = _password_hash.verify_and_update(password or "", user.password_hash)
    if not valid:
        return None
    if updated_hash is not None:
        # The hashing parameters have been strengthened since this password was set.
        user.password_hash = updated_hash
    return user


def _user_named(session: Session, username: str) -> User:
    user = session.scalars(select(User).where(User.username == (username or "").strip())).one_or_none()
    if user is None:
        raise NotFound(f"there is no user named {username!r}")
    return user


def _check_password(password: str) -> None:
    if len(password or "") < MINIMUM_PASSWORD_LENGTH:
        raise InvalidInput.one("password", f"must be at least {MINIMUM_PASSWORD_LENGTH} characters")
    if has_control_characters(password):
        raise InvalidInput.one("password", CONTROL_CHARACTERS_REASON)


def change_password(session: Session, *, username: str, password: str, actor: Actor) -> User:
    """Set a new password; every session the user has ends with the old one."""
    user = _user_named(session, username)
    _check_password(password)
    user.password_hash = _password_hash.hash(password)
    ended = end_sessions_of(session, user.id)
    record_event(
        session, action="user.password_changed", entity="user", entity_id=user.id, actor=actor,
        details={"username": user.username, "sessions_ended": ended},
    )
    return user


def disable_user(session: Session, *, username: str, actor: Actor) -> User:
    """Disable an account: it can no longer log in, and its sessions end at once."""
    user = _user_named(session, username)
    user.active = False
    ended = end_sessions_of(session, user.id)
    record_event(
        session, action="user.disabled", entity="user", entity_id=user.id, actor=actor,
        details={"username": user.username, "sessions_ended": ended},
    )
    return user
