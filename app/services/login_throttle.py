"""Throttling of failed logins, per user name and per client address.

After a number of failures in a row (``ROLLOVER_LOGIN_FAILURES_PER_USER`` for one user name,
``ROLLOVER_LOGIN_FAILURES_PER_ADDRESS`` for one address), further attempts are refused for a
while: ``ROLLOVER_LOGIN_THROTTLE_SECONDS`` at first, doubling with every further failure up
to ``ROLLOVER_LOGIN_THROTTLE_MAX_SECONDS``. A refused attempt checks no password. A
successful login clears its user name's count; a count is also forgotten once its last
failure is a throttle period old and no block is in force.

The counts are rows in the database, updated with one atomic upsert, so several worker
processes count together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime, timedelta

from sqlalchemy import case, delete, select
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.orm import Session

from app.models import LoginFailure, utcnow
from app.services.actors import Actor
from app.services.audit import record_event


@dataclass(frozen=True)
class ThrottlePolicy:
    failures_per_user: int = 5
    failures_per_address: int = 20
    first_block_s: float = 30.0
    longest_block_s: float = 900.0
    # A count is forgotten when its last failure is this old and no block is in force.
    forget_after_s: float = 900.0

    def threshold(self, scope: str) -> int:
        return self.failures_per_user if scope == "username" else self.failures_per_address

    def block_for(self, scope: str, failures: int) -> float | None:
        """How long to refuse attempts after this many failures in a row [s], or None."""
        beyond = failures - self.threshold(scope)
        if beyond < 0:
            return None
        return min(self.first_block_s * 2.0 ** min(beyond, 30), self.longest_block_s)


def _keys(username: str, address: str) -> list[tuple[str, str]]:
    return [("username", username.strip().lower()[:200]), ("address", (address or "unknown")[:200])]


def retry_after_s(session: Session, *, username: str, address: str, now: datetime | None = None) -> int | None:
    """Seconds until this user name and address may try again, or None if they may now."""
    now = now or utcnow()
    waits = []
    for scope, key in _keys(username, address):
        blocked_until = session.scalar(
            select(LoginFailure.blocked_until).where(LoginFailure.scope == scope, LoginFailure.key == key)
        )
        if blocked_until is not None and blocked_until > now:
            waits.append(math.ceil((blocked_until - now).total_seconds()))
    return max(waits) if waits else None


def _upsert(session: Session):
    dialect = session.get_bind().dialect.name
    return (postgresql if dialect == "postgresql" else sqlite).insert(LoginFailure.__table__)


def record_failure(
    session: Session, *, username: str, address: str, policy: ThrottlePolicy, now: datetime | None = None
) -> int | None:
    """Count a failed login; returns the seconds to wait if it starts a block, else None.

    A block is written to the audit trail (``login.throttled``)."""
    now = now or utcnow()
    forget_before = now - timedelta(seconds=policy.forget_after_s)
    longest_wait = None
    for scope, key in _keys(username, address):
        table = LoginFailure.__table__
        statement = _upsert(session).values(scope=scope, key=key, failures=1, last_failure_at=now, blocked_until=None)
        stale = (table.c.last_failure_at < forget_before) & (
            table.c.blocked_until.is_(None) | (table.c.blocked_until < now)
        )
        statement = statement.on_conflict_do_update(
            index_elements=[table.c.scope, table.c.key],
            set_={
                "failures": case((stale, 1), else_=table.c.failures + 1),
                "last_failure_at": now,
            },
        ).returning(table.c.failures)
        failures = session.connection().execute(statement).scalar_one()
        block_s = policy.block_for(scope, failures)
        if block_s is None:
            continue
        session.connection().execute(
            LoginFailure.__table__.update()
            .where(table.c.scope == scope, table.c.key == key)
            .values(blocked_until=now + timedelta(seconds=block_s))
        )
        record_event(
            session,
            action="login.throttled",
            entity="login",
            entity_id=f"{scope}:{key}"[:64],
            actor=Actor.system("login-throttle"),
            details={"scope": scope, "key": key, "failures": failures, "blocked_for_s": block_s},
        )
        longest_wait = max(longest_wait or 0, math.ceil(block_s))
    return longest_wait


def record_success(session: Session, *, username: str) -> None:
    scope, key = _keys(username, "")[0]
    session.execute(delete(LoginFailure).where(LoginFailure.scope == scope, LoginFailure.key == key))
