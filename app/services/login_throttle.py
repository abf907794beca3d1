"""Throttling of failed logins, per user name and per client address.

After a number of failures in a row (``ROLLOVER_LOGIN_FAILURES_PER_USER`` for one user name,
``ROLLOVER_LOGIN_FAILURES_PER_ADDRESS`` for one address), further attempts are refused for a
while: ``ROLLOVER_LOGIN_THROTTLE_SECONDS`` at first, doubling with every further failure up
to ``ROLLOVER_LOGIN_THROTTLE_MAX_SECONDS``. A refused attempt checks no password. A
successful login clears its user name's count; a count is also forgotten once its last
failure is a throttle period old and no block is in force.

An attempt is counted *before* its password is checked (:func:`reserve_attempt`), in a
transaction of its own that commits at once: each count is one upsert that holds the row's
lock until that commit, and the attempt that reaches the limit starts the block in the same
transaction. Parallel attempts therefore queue on the row and see each other's counts, so
no more passwords are checked than the limit allows, on SQLite and PostgreSQL and in every
worker process. A successful login gives its reservation back (:func:`record_success`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime, timedelta

from sqlalchemy import case, delete, update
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


@dataclass(frozen=True)
class Block:
    """A block that an attempt started, should the attempt fail."""

    scope: str
    key: str
    failures: int
    until: datetime
    seconds: float


@dataclass(frozen=True)
class Reservation:
    """One login attempt, counted before its password is checked."""

    username: str
    address: str
    # Seconds until this user name and address may try again: the password is not checked.
    refused_for_s: int | None
    started_blocks: tuple[Block, ...] = ()

    @property
    def refused(self) -> bool:
        return self.refused_for_s is not None


def _keys(username: str, address: str) -> list[tuple[str, str]]:
    return [("username", username.strip().lower()[:200]), ("address", (address or "unknown")[:200])]


def _upsert(session: Session):
    dialect = session.get_bind().dialect.name
    return (postgresql if dialect == "postgresql" else sqlite).insert(LoginFailure.__table__)


def reserve_attempt(
    session: Session, *, username: str, address: str, policy: ThrottlePolicy, now: datetime | None = None
) -> Reservation:
    """Count one attempt for this user name and address, unless a block refuses it.

    ``session`` should be one of the attempt's own, committed right after this, so that
    parallel attempts see the count before any of them checks a password."""
    now = now or utcnow()
    table = LoginFailure.__table__
    forget_before = now - timedelta(seconds=policy.forget_after_s)
    blocked = table.c.blocked_until.is_not(None) & (table.c.blocked_until > now)
    stale = (table.c.last_failure_at < forget_before) & ~blocked
    counted: list[tuple[str, str, int]] = []
    waits: list[int] = []
    for scope, key in _keys(username, address):
        statement = (
            _upsert(session)
            .values(scope=scope, key=key, failures=1, last_failure_at=now, blocked_until=None)
        )
        statement = statement.on_conflict_do_update(
            index_elements=[table.c.scope, table.c.key],
            set_={
                # A blocked attempt is not counted: it checks nothing.
                "failures": case((blocked, table.c.failures), (stale, 1), else_=table.c.failures + 1),
                "last_failure_at": case((blocked, table.c.last_failure_at), else_=now),
            },
        ).returning(table.c.failures, table.c.blocked_until)
        failures, blocked_until = session.connection().execute(statement).one()
        if blocked_until is not None and blocked_until > now:
            waits.append(math.ceil((blocked_until - now).total_seconds()))
        else:
            counted.append((scope, key, failures))
    if waits:
        # Give back the count taken under the scope that was not blocked.
        for scope, key, _ in counted:
            session.execute(
                update(LoginFailure)
                .where(LoginFailure.scope == scope, LoginFailure.key == key, LoginFailure.failures > 0)
                .values(failures=LoginFailure.failures - 1)
            )
        return Reservation(username=username, address=address, refused_for_s=max(waits))
    blocks = []
    for scope, key, failures in counted:
        block_s = policy.block_for(scope, failures)
        if block_s is None:
            continue
        # Started now, while this attempt's password is checked, so that the attempts
        # queued behind it are refused; a success lifts it again.
        until = now + timedelta(seconds=block_s)
        session.execute(
            update(LoginFailure).where(LoginFailure.scope == scope, LoginFailure.key == key).values(blocked_until=until)
        )
        blocks.append(Block(scope=scope, key=key, failures=failures, until=until, seconds=block_s))
    return Reservation(username=username, address=address, refused_for_s=None, started_blocks=tuple(blocks))


def record_failure(session: Session, reservation: Reservation) -> int | None:
    """The reserved attempt failed: its count stays. Returns the seconds to wait if it
    started a block, else None; a block is written to the audit trail (``login.throttled``)."""
    longest_wait = None
    for block in reservation.started_blocks:
        record_event(
            session,
            action="login.throttled",
            entity="login",
            entity_id=f"{block.scope}:{block.key}"[:64],
            actor=Actor.system("login-throttle"),
            details={"scope": block.scope, "key": block.key, "failures": block.failures,
                     "blocked_for_s": block.seconds},
        )
        longest_wait = max(longest_wait or 0, math.ceil(block.seconds))
    return longest_wait


def record_success(session: Session, reservation: Reservation) -> None:
    """The reserved attempt succeeded: the user name's count is cleared, and the address's
    count gets the reservation back (with the block it started, if any)."""
    (user_scope, user_key), (address_scope, address_key) = _keys(reservation.username, reservation.address)
    session.execute(delete(LoginFailure).where(LoginFailure.scope == user_scope, LoginFailure.key == user_key))
    started = {block.scope: block for block in reservation.started_blocks}
    values = {"failures": LoginFailure.failures - 1}
    if address_scope in started:
        values["blocked_until"] = case(
            (LoginFailure.blocked_until == started[address_scope].until, None), else_=LoginFailure.blocked_until
        )
    session.execute(
        update(LoginFailure)
        .where(LoginFailure.scope == address_scope, LoginFailure.key == address_key, LoginFailure.failures > 0)
        .values(**values)
    )
