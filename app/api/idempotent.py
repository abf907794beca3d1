"""How a POST route answers under an ``Idempotency-Key`` (app.services.idempotency)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi import Response, status
from sqlalchemy.orm import Session

from app.api.contract import with_headers
from app.services.actors import Actor
from app.services.idempotency import Once, run_once


def answered(response: Response, once: Once, location: str | None = None) -> int:
    """The record's ``Location``; a replay answers 200, whatever the first answer's status,
    with ``Idempotent-Replayed: true``. Returns the id of the record the request made or
    changed."""
    if location is not None:
        response.headers["Location"] = location
    if once.replayed:
        response.status_code = status.HTTP_200_OK
        response.headers["Idempotent-Replayed"] = "true"
    return once.record_id


def once(response: Response, session: Session, *, actor: Actor, key: str | None, operation: str, request: Any,
         run: Callable[[], int], location: str | None = None) -> int:
    """``run()`` once per ``Idempotency-Key`` (a replay answers with the first record), the
    answer's headers set, ``location`` formatted with the record's id (``{id}``). Returns the
    record's id."""
    done = run_once(session, actor=actor, key=key, operation=operation, request=request, run=run)
    return answered(response, done, None if location is None else location.format(id=done.record_id))


def creating(responses: dict, model) -> dict:
    """The answers of a POST that stores a record: 201 with its Location, or 200 on a replay."""
    responses = with_headers(responses, 201, "Location")
    return with_headers(responses, 200, "Location", "Idempotent-Replayed", model=model,
                        description="A replay of an earlier request with the same Idempotency-Key")
