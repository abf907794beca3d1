"""How a POST route answers under an ``Idempotency-Key`` (app.services.idempotency)."""

from __future__ import annotations

from fastapi import Response, status

from app.api.contract import with_headers
from app.services.idempotency import Once


def answered(response: Response, once: Once) -> None:
    """A replay answers 200 with ``Idempotent-Replayed: true``, whatever the first answer's status."""
    if once.replayed:
        response.status_code = status.HTTP_200_OK
        response.headers["Idempotent-Replayed"] = "true"


def creating(responses: dict, model) -> dict:
    """The answers of a POST that stores a record: 201 with its Location, or 200 on a replay."""
    responses = with_headers(responses, 201, "Location")
    return with_headers(responses, 200, "Location", "Idempotent-Replayed", model=model,
                        description="A replay of an earlier request with the same Idempotency-Key")
