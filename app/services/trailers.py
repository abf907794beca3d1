"""The trailer catalogue. A type's figures never change in place: an edit adds a version
(the rules of app.services.versioned)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rollover_core.errors import InputError
from rollover_core.unit import TrailerType as CoreTrailerType
from sqlalchemy import Row, bindparam, select
from sqlalchemy.orm import Session

from app import limits
from app.models import TrailerType
from app.schemas import TrailerTypeIn
from app.services import catalogue_cache
from app.services.actors import Actor
from app.services.physics_inputs import TRAILER_FIGURE_FIELDS, input_error_to_invalid, parse_values
from app.services.versioned import Catalogue

CATALOGUE = Catalogue(model=TrailerType, key_name="type_key", noun="trailer type", entity="trailer_type",
                      fallback_key="trailer-type")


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


def list_trailer_types(session: Session, *, include_superseded: bool = False) -> list[TrailerType]:
    return CATALOGUE.entries(session, order_by=(TrailerType.name, TrailerType.version),
                             include_superseded=include_superseded)


def get_trailer_type(session: Session, trailer_type_id: int) -> TrailerType:
    return CATALOGUE.get(session, trailer_type_id)


_SELECT_TRAILER_TYPE_ROW = select(*TrailerType.__table__.columns).where(
    TrailerType.__table__.c.id == bindparam("trailer_type_id")
)


def get_current_trailer_type(session: Session, trailer_type_id: int) -> Row:
    """The trailer type to assess with; a superseded version is refused, not substituted.

    Returned as a read-only row with the record's attributes, not as an ORM record: every
    assessment reads one, and loading it through the ORM costs four times as much. For the
    same reason the query goes straight to the transaction's connection, and the row is
    kept in this process while no catalogue change is made (app.services.catalogue_cache).
    """
    trailer = None
    if limits.is_record_id(trailer_type_id):
        trailer = catalogue_cache.cached(session, ("trailer_type", trailer_type_id), lambda current: current.connection(
        ).execute(_SELECT_TRAILER_TYPE_ROW, {"trailer_type_id": trailer_type_id}).one_or_none())
    if trailer is None:
        raise CATALOGUE.not_found(trailer_type_id)
    CATALOGUE.refuse_superseded(session, trailer)
    return trailer


def create_trailer_type(
    session: Session, *, values: Mapping[str, Any] | TrailerTypeIn, actor: Actor
) -> TrailerType:
    actor.require_role("admin", "Adding a trailer type")
    parsed = _validated(values)
    return CATALOGUE.add(session, parsed.model_dump(), actor=actor)


def update_trailer_type(
    session: Session, trailer_type_id: int, *, values: Mapping[str, Any] | TrailerTypeIn, actor: Actor
) -> TrailerType:
    """Store the edited figures as the type's next version; the edited row stays as it was."""
    actor.require_role("admin", "Editing a trailer type")
    parsed = _validated(values)
    previous = CATALOGUE.current_version_to_edit(session, trailer_type_id)
    return CATALOGUE.store_next_version(session, previous, parsed.model_dump(), actor=actor)
