"""Idempotency keys on the POSTs that make or change a record, with the rules of an
assessment's creation (``assessments.create_assessment_once``): the same key with the same
request by the same caller gives the record of the first request, without doing it again;
the same key with another request is refused (``IdempotencyKeyReused``); a key still being
used by a request running at this moment is a 409, and a retry then gets the first record.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sqlalchemy import select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.db import insert_record
from app.models import IdempotentRequest
from app.services.actors import Actor
from app.services.errors import Conflict, IdempotencyKeyReused, InvalidInput

KEY_MAX_LENGTH = 255


@dataclass(frozen=True)
class Once:
    record_id: int
    replayed: bool


def fingerprint(operation: str, request: Any) -> str:
    """The request as one hash: ``request`` is anything JSON can write (a body's
    ``model_dump(mode="json")`` with the path's ids)."""
    canonical = json.dumps({"operation": operation, "request": request}, sort_keys=True, default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()


def check_key(key: str) -> None:
    if not key or len(key) > KEY_MAX_LENGTH:
        raise InvalidInput.one("Idempotency-Key", f"must be 1 to {KEY_MAX_LENGTH} characters")


def run_once(session: Session, *, actor: Actor, key: str | None, operation: str, request: Any,
             run: Callable[[], int]) -> Once:
    """``run()`` (which returns the id of the record it made or changed), unless this caller
    already made this request with this key; without a key, simply ``run()``."""
    if key is None:
        return Once(record_id=run(), replayed=False)
    check_key(key)
    digest = fingerprint(operation, request)
    stored = session.scalars(
        select(IdempotentRequest).where(IdempotentRequest.owner == actor.label, IdempotentRequest.key == key)
    ).one_or_none()
    if stored is not None:
        if stored.operation != operation or stored.fingerprint != digest:
            raise IdempotencyKeyReused(
                f"this Idempotency-Key was already used for a different request ({stored.operation}); "
                "use a new key for a new request"
            )
        return Once(record_id=stored.record_id, replayed=True)
    record_id = run()
    try:
        insert_record(
            session,
            IdempotentRequest(owner=actor.label, key=key, operation=operation, fingerprint=digest, record_id=record_id),
            attach=False,
        )
    except IntegrityError as error:
        raise Conflict(
            "a request with this Idempotency-Key was being processed at the same time; retry to get its answer"
        ) from error
    return Once(record_id=record_id, replayed=False)
