"""The audit trail: one event per change, naming who made it."""

from __future__ import annotations

from typing import Any

from sqlalchemy import func, insert, select
from sqlalchemy.orm import Session

from app.models import AuditEvent
from app.services import catalogue_cache
from app.services.actors import Actor

_INSERT_EVENT = insert(AuditEvent.__table__)


def record_event(
    session: Session,
    *,
    action: str,
    entity: str,
    entity_id: int | str,
    actor: Actor,
    details: dict[str, Any] | None = None,
) -> None:
    catalogue_cache.note_change(session, entity)
    # A plain INSERT on the transaction's connection: nothing reads the event back within
    # the request. The time comes from the column's default.
    session.connection().execute(
        _INSERT_EVENT,
        {
            "action": action,
            "entity": entity,
            "entity_id": str(entity_id),
            "actor": actor.label,
            "details": details or {},
        },
    )


def list_events(
    session: Session,
    *,
    entity: str | None = None,
    entity_id: int | str | None = None,
    action: str | None = None,
    limit: int = 100,
    offset: int = 0,
) -> tuple[list[AuditEvent], int]:
    conditions = []
    if entity is not None:
        conditions.append(AuditEvent.entity == entity)
    if entity_id is not None:
        conditions.append(AuditEvent.entity_id == str(entity_id))
    if action is not None:
        conditions.append(AuditEvent.action == action)
    total = session.scalar(select(func.count()).select_from(AuditEvent).where(*conditions))
    events = session.scalars(
        select(AuditEvent)
        .where(*conditions)
        .order_by(AuditEvent.at, AuditEvent.id)
        .limit(limit)
        .offset(offset)
    ).all()
    return list(events), int(total or 0)
