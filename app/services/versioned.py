"""Versioned catalogues: the trailer types and the site profiles.

An entry's figures never change in place. Each version is a row of its own; the versions of
one entry share a key made from its first name (``type_key``, ``site_key``), exactly one of
them is current, and current names are unambiguous (partial unique indexes). An edit stores
the next version and leaves the edited row as it was, because assessments refer to the
version they were made with.

:class:`Catalogue` holds these rules once, with the words of each catalogue's messages and
audit events; the services add what is their own (the trailer's physics check, the default
site).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app import limits
from app.db import insert_record
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import Conflict, FieldProblem, NotFound, Superseded

# The slug of a name is cut here; a suffix ("-2") may follow, within the key's 80 characters.
KEY_SLUG_LENGTH = 70


@dataclass(frozen=True)
class Catalogue:
    """One versioned catalogue: its record class, the name of the key its versions share,
    the noun its messages use ("trailer type"), the entity of its audit events
    ("trailer_type", which also begins their actions) and the key of a name without a
    letter or digit."""

    model: type
    key_name: str
    noun: str
    entity: str
    fallback_key: str

    @property
    def key_column(self):
        return getattr(self.model, self.key_name)

    def key_for(self, name: str) -> str:
        slug = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
        return slug[:KEY_SLUG_LENGTH] or self.fallback_key

    def not_found(self, record_id: int) -> NotFound:
        return NotFound(f"{self.noun} {record_id} does not exist")

    def entries(self, session: Session, *, order_by: tuple, include_superseded: bool = False) -> list[Any]:
        """The current versions, or with ``include_superseded`` every version."""
        query = select(self.model).order_by(*order_by)
        if not include_superseded:
            query = query.where(self.model.is_current.is_(True))
        return list(session.scalars(query).all())

    def get(self, session: Session, record_id: int):
        """One version, current or not."""
        record = session.get(self.model, record_id) if limits.is_record_id(record_id) else None
        if record is None:
            raise self.not_found(record_id)
        return record

    def current_version_of(self, session: Session, key: str):
        return session.scalars(
            select(self.model).where(self.key_column == key, self.model.is_current.is_(True))
        ).one()

    @property
    def id_field(self) -> str:
        """The request field that names a version: ``trailer_type_id``, ``site_id``."""
        return f"{self.entity}_id"

    def refuse_superseded(self, session: Session, record) -> None:
        """A superseded version is refused, not substituted: the caller must name the
        current one. ``record`` may be an ORM record or a row with its columns."""
        if not record.is_current:
            current = self.current_version_of(session, getattr(record, self.key_name))
            raise Superseded(
                f"{self.noun} {record.id} ({record.name} version {record.version}) has been "
                f"superseded by id {current.id} (version {current.version})",
                field=self.id_field, current_id=current.id,
            )

    def current_id_for_key(self, session: Session, key: str) -> int:
        """The id of the current version of the entry ``key`` (``type_key``, ``site_key``)."""
        record_id = session.scalar(
            select(self.model.id).where(self.key_column == key, self.model.is_current.is_(True))
        )
        if record_id is None:
            raise NotFound(f"no {self.noun} has the {self.key_name} {key!r}",
                           fields=[FieldProblem(self.key_name, "names no entry of the catalogue")])
        return record_id

    def refuse_duplicate_current_name(self, session: Session, name: str, *, except_key: str | None = None) -> None:
        query = select(self.model.id).where(self.model.is_current.is_(True), self.model.name == name)
        if except_key is not None:
            query = query.where(self.key_column != except_key)
        if session.scalar(query) is not None:
            raise Conflict(f"a {self.noun} named {name!r} already exists")

    def unused_key(self, session: Session, name: str) -> str:
        base = self.key_for(name)
        candidate, suffix = base, 2
        while session.scalar(select(self.model.id).where(self.key_column == candidate).limit(1)) is not None:
            candidate, suffix = f"{base}-{suffix}", suffix + 1
        return candidate

    def add(self, session: Session, values: Mapping[str, Any], *, actor: Actor,
            before_storing: Callable[[], None] | None = None):
        """Store ``values`` (checked, with a ``name``) as the first version of a new entry.
        ``before_storing`` runs once the name is known to be free."""
        self.refuse_duplicate_current_name(session, values["name"])
        if before_storing is not None:
            before_storing()
        record = self.model(**{self.key_name: self.unused_key(session, values["name"])}, version=1,
                            is_current=True, created_by=actor.label, **values)
        insert_record(session, record)
        record_event(session, action=f"{self.entity}.created", entity=self.entity, entity_id=record.id,
                     actor=actor, details={self.key_name: getattr(record, self.key_name), "version": 1,
                                           "name": record.name})
        return record

    def current_version_to_edit(self, session: Session, record_id: int):
        """The version ``record_id``, locked for the edit; only the current version is edited."""
        if not limits.is_record_id(record_id):
            raise self.not_found(record_id)
        previous = session.scalars(
            select(self.model).where(self.model.id == record_id).with_for_update()
        ).one_or_none()
        if previous is None:
            raise self.not_found(record_id)
        if not previous.is_current:
            current = self.current_version_of(session, getattr(previous, self.key_name))
            raise Superseded(
                f"{self.noun} {record_id} is version {previous.version}, not the current version; "
                f"edit id {current.id} (version {current.version}) instead",
                field=f"path.{self.id_field}", current_id=current.id,
            )
        return previous

    def store_next_version(self, session: Session, previous, values: Mapping[str, Any], *, actor: Actor,
                           before_superseding: Callable[[Any], None] | None = None):
        """Store ``values`` (checked) as the version after ``previous`` (from
        :meth:`current_version_to_edit`), which stays as it was but for no longer being
        current. ``before_superseding(previous)`` runs just before that."""
        key = getattr(previous, self.key_name)
        self.refuse_duplicate_current_name(session, values["name"], except_key=key)
        changes = {name: [getattr(previous, name), value] for name, value in values.items()
                   if getattr(previous, name) != value}
        if before_superseding is not None:
            before_superseding(previous)
        previous.is_current = False
        # The old row must stop being current before the new one is written: only one
        # current version per entry is allowed by a unique index.
        session.flush()
        record = self.model(**{self.key_name: key}, version=previous.version + 1, is_current=True,
                            created_by=actor.label, **values)
        insert_record(session, record)
        record_event(session, action=f"{self.entity}.updated", entity=self.entity, entity_id=record.id,
                     actor=actor, details={self.key_name: key, "version": record.version,
                                           "previous_id": previous.id, "changes": changes})
        return record
