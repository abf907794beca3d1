"""The trailer catalogue. A type's figures never change in place: an edit adds a version."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from rollover_core.errors import InputError
from rollover_core.unit import TrailerType as CoreTrailerType
from sqlalchemy import Row, bindparam, select
from sqlalchemy.orm import Session

from app import limits
from app.db import insert_record
from app.models import TrailerType
from app.schemas import TrailerTypeIn
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import Conflict, NotFound
from app.services.physics_inputs import TRAILER_FIGURE_FIELDS, input_error_to_invalid, parse_values


# A stored trailer type version: the ORM record, or the read-only row of
# get_current_trailer_type; both have the columns as attributes.
TrailerTypeRecord = TrailerType | Row


def to_core(trailer: TrailerTypeRecord) -> CoreTrailerType:
    return CoreTrailerType(
        name=trailer.name, **{field: getattr(trailer, field) for field in TRAILER_FIGURE_FIELDS}
    )


def snapshot(trailer: TrailerTypeRecord) -> dict[str, Any]:
    """The values an assessment was made with, kept with the assessment."""
    return {
        "id": trailer.id,
        "type_key": trailer.type_key,
        "version": trailer.version,
        "name": trailer.name,
        **{field: getattr(trailer, field) for field in TRAILER_FIGURE_FIELDS},
        "data_source": trailer.data_source,
        "limits_data_source": trailer.limits_data_source,
    }


def _validated(values: Mapping[str, Any] | TrailerTypeIn) -> TrailerTypeIn:
    parsed = parse_values(TrailerTypeIn, values)
    assert isinstance(parsed, TrailerTypeIn)
    try:
        CoreTrailerType(name=parsed.name, **{f: getattr(parsed, f) for f in TRAILER_FIGURE_FIELDS})
    except InputError as error:
        raise input_error_to_invalid(error, trailer_prefix="") from None
    return parsed


def _type_key_for(name: str) -> str:
    slug = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
    return slug[:70] or "trailer-type"


def list_trailer_types(session: Session, *, include_superseded: bool = False) -> list[TrailerType]:
    query = select(TrailerType).order_by(TrailerType.name, TrailerType.version)
    if not include_superseded:
        query = query.where(TrailerType.is_current.is_(True))
    return list(session.scalars(query).all())


def get_trailer_type(session: Session, trailer_type_id: int) -> TrailerType:
    trailer = session.get(TrailerType, trailer_type_id) if limits.is_record_id(trailer_type_id) else None
    if trailer is None:
        raise NotFound(f"trailer type {trailer_type_id} does not exist")
    return trailer


_SELECT_TRAILER_TYPE_ROW = select(*TrailerType.__table__.columns).where(
    TrailerType.__table__.c.id == bindparam("trailer_type_id")
)


def get_current_trailer_type(session: Session, trailer_type_id: int) -> Row:
    """The trailer type to assess with; a superseded version is refused, not substituted.

    Returned as a read-only row with the record's attributes, not as an ORM record: every
    assessment reads one, and loading it through the ORM costs four times as much. For the
    same reason the query goes straight to the transaction's connection.
    """
    trailer = None
    if limits.is_record_id(trailer_type_id):
        trailer = session.connection().execute(_SELECT_TRAILER_TYPE_ROW, {"trailer_type_id": trailer_type_id}).one_or_none()
    if trailer is None:
        raise NotFound(f"trailer type {trailer_type_id} does not exist")
    if not trailer.is_current:
        current = current_version_of(session, trailer.type_key)
        raise Conflict(
            f"trailer type {trailer_type_id} ({trailer.name} version {trailer.version}) has been "
            f"superseded by id {current.id} (version {current.version})"
        )
    return trailer


def current_version_of(session: Session, type_key: str) -> TrailerType:
    trailer = session.scalars(
        select(TrailerType).where(TrailerType.type_key == type_key, TrailerType.is_current.is_(True))
    ).one()
    return trailer


def _refuse_duplicate_current_name(session: Session, name: str, *, except_type_key: str | None = None) -> None:
    query = select(TrailerType.id).where(TrailerType.is_current.is_(True), TrailerType.name == name)
    if except_type_key is not None:
        query = query.where(TrailerType.type_key != except_type_key)
    if session.scalar(query) is not None:
        raise Conflict(f"a trailer type named {name!r} already exists")


def _unused_type_key(session: Session, name: str) -> str:
    base = _type_key_for(name)
    candidate, suffix = base, 2
    while session.scalar(select(TrailerType.id).where(TrailerType.type_key == candidate).limit(1)) is not None:
        candidate, suffix = f"{base}-{suffix}", suffix + 1
    return candidate


def create_trailer_type(
    session: Session, *, values: Mapping[str, Any] | TrailerTypeIn, actor: Actor
) -> TrailerType:
    actor.require_role("admin", "Adding a trailer type")
    parsed = _validated(values)
    _refuse_duplicate_current_name(session, parsed.name)
    trailer = TrailerType(
        type_key=_unused_type_key(session, parsed.name),
        version=1,
        is_current=True,
        created_by=actor.label,
        **parsed.model_dump(),
    )
    insert_record(session, trailer)
    record_event(
        session,
        action="trailer_type.created",
        entity="trailer_type",
        entity_id=trailer.id,
        actor=actor,
        details={"type_key": trailer.type_key, "version": 1, "name": trailer.name},
    )
    return trailer


def update_trailer_type(
    session: Session, trailer_type_id: int, *, values: Mapping[str, Any] | TrailerTypeIn, actor: Actor
) -> TrailerType:
    """Store the edited figures as the type's next version; the edited row stays as it was."""
    actor.require_role("admin", "Editing a trailer type")
    parsed = _validated(values)
    if not limits.is_record_id(trailer_type_id):
        raise NotFound(f"trailer type {trailer_type_id} does not exist")
    previous = session.scalars(
        select(TrailerType).where(TrailerType.id == trailer_type_id).with_for_update()
    ).one_or_none()
    if previous is None:
        raise NotFound(f"trailer type {trailer_type_id} does not exist")
    if not previous.is_current:
        current = current_version_of(session, previous.type_key)
        raise Conflict(
            f"trailer type {trailer_type_id} is version {previous.version}, not the current "
            f"version; edit id {current.id} (version {current.version}) instead"
        )
    _refuse_duplicate_current_name(session, parsed.name, except_type_key=previous.type_key)
    new_values = parsed.model_dump()
    changes = {
        field: [getattr(previous, field), value]
        for field, value in new_values.items()
        if getattr(previous, field) != value
    }
    previous.is_current = False
    # The old row must stop being current before the new one is written: only one current
    # version per type is allowed by a unique index.
    session.flush()
    trailer = TrailerType(
        type_key=previous.type_key,
        version=previous.version + 1,
        is_current=True,
        created_by=actor.label,
        **new_values,
    )
    insert_record(session, trailer)
    record_event(
        session,
        action="trailer_type.updated",
        entity="trailer_type",
        entity_id=trailer.id,
        actor=actor,
        details={
            "type_key": trailer.type_key,
            "version": trailer.version,
            "previous_id": previous.id,
            "changes": changes,
        },
    )
    return trailer
