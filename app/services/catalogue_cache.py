"""Per-process copies of what every assessment reads and an admin seldom changes: the
trailer type and site versions it names, the default site, and the webhook endpoints that
want its event.

A version's figures never change, but whether it is current, which site is the default
and which endpoints are active do, in any worker process. Every such change records an
audit event in its own transaction (the house rule: one event per change), so the number
of audit events of the trailer types, the sites and the webhook endpoints is a counter of
changes that every process can read: one indexed count per transaction (on
``ix_audit_events_entity_entity_id``) instead of a query per record. A copy is used while
that count is the one it was read at; any committed change, made by any process, changes
the count, and the next transaction reads afresh. A count is read before the records it
labels, so a copy can only be newer than its label, never older.

A transaction that has itself recorded such an event (an admin's edit) neither uses nor
keeps copies: what it reads may still be rolled back. A change written to these tables
outside the service (SQL by hand) is seen once any change is made through it, or after a
restart.
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Callable
from typing import Any

from sqlalchemy import Engine, func, select
from sqlalchemy.orm import Session

from app.models import AuditEvent

WATCHED_ENTITIES = ("trailer_type", "site", "webhook_endpoint")
"""The audit events' entities whose changes the copies depend on."""
_CHANGED_HERE = "rollover_catalogue_changed"
_GENERATION_OF_TRANSACTION = "rollover_catalogue_generation"
_COUNT_CHANGES = (select(func.count()).select_from(AuditEvent)
                  .where(AuditEvent.entity.in_(WATCHED_ENTITIES)))


class _Copies:
    """One database's copies in this process, all read at one count of changes."""

    def __init__(self, generation: int) -> None:
        self.generation = generation
        self.values: dict[Any, Any] = {}


_copies: weakref.WeakKeyDictionary[Engine, _Copies] = weakref.WeakKeyDictionary()
_lock = threading.Lock()


def note_change(session: Session, entity: str) -> None:
    """Called for every audit event: an event of a watched entity keeps this transaction
    from the copies."""
    if entity in WATCHED_ENTITIES:
        session.info[_CHANGED_HERE] = session.get_transaction()


def _generation(session: Session) -> int:
    """The count of changes, read once per transaction."""
    connection = session.connection()  # begins the transaction if none has begun
    transaction = session.get_transaction()
    memo = session.info.get(_GENERATION_OF_TRANSACTION)
    if memo is not None and memo[0] is transaction:
        return memo[1]
    generation = connection.execute(_COUNT_CHANGES).scalar_one()
    session.info[_GENERATION_OF_TRANSACTION] = (transaction, generation)
    return generation


def cached(session: Session, key: Any, load: Callable[[Session], Any]) -> Any:
    """``load(session)``'s value, from this process' copy while no change has been made
    since it was read. ``key`` names what ``load`` reads; its value must not be changed
    by the caller (rows, tuples)."""
    if session.info.get(_CHANGED_HERE) is not None and session.info[_CHANGED_HERE] is session.get_transaction():
        return load(session)
    engine = session.get_bind()
    generation = _generation(session)
    copies = _copies.get(engine)
    if copies is not None and copies.generation == generation and key in copies.values:
        return copies.values[key]
    value = load(session)
    if value is None:
        # What names no record is not kept: ids are the caller's to choose, and copies of
        # every id a client tries would grow without bound.
        return value
    with _lock:
        copies = _copies.get(engine)
        if copies is None or copies.generation < generation:
            copies = _copies[engine] = _Copies(generation)
        if copies.generation == generation:
            # (A transaction that began before the latest change keeps nothing.)
            copies.values[key] = value
    return value
