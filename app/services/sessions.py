"""Page sessions kept on the server, so that they can be ended there.

The browser's signed cookie holds a random token; the database holds its SHA-256 hash,
the user and an expiry. A session ends at logout, when the user's password changes, when
the user is disabled, and when it expires. Every worker process reads the same rows, so a
session ended in one process is ended in all at once.
"""

from __future__ import annotations

import hashlib
import secrets
from datetime import datetime, timedelta

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from app.db import insert_record
from app.models import User, UserSession, utcnow


def _hash(token: str) -> str:
    return hashlib.sha256(token.encode()).hexdigest()


def start_session(session: Session, user: User, *, lifetime_s: float) -> str:
    """A new session for a user who has just logged in; returns the token for the cookie."""
    token = secrets.token_urlsafe(32)
    now = utcnow()
    insert_record(
        session,
        UserSession(token_hash=_hash(token), user_id=user.id, created_at=now, expires_at=now + timedelta(seconds=lifetime_s)),
        attach=False,
    )
    return token


def user_of_session(session: Session, token: str | None, *, now: datetime | None = None) -> User | None:
    """The active user of a live session, or None (unknown, ended or expired token)."""
    if not isinstance(token, str) or not token:
        return None
    now = now or utcnow()
    return session.scalars(
        select(User)
        .join(UserSession, UserSession.user_id == User.id)
        .where(
            UserSession.token_hash == _hash(token),
            UserSession.revoked_at.is_(None),
            UserSession.expires_at > now,
            User.active.is_(True),
        )
    ).one_or_none()


def end_session(session: Session, token: str | None) -> None:
    if isinstance(token, str) and token:
        session.execute(
            update(UserSession)
            .where(UserSession.token_hash == _hash(token), UserSession.revoked_at.is_(None))
            .values(revoked_at=utcnow())
        )


def end_sessions_of(session: Session, user_id: int) -> int:
    """End every live session of a user; returns how many there were."""
    outcome = session.execute(
        update(UserSession)
        .where(UserSession.user_id == user_id, UserSession.revoked_at.is_(None))
        .values(revoked_at=utcnow())
    )
    return outcome.rowcount
