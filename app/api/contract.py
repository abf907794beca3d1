"""What each API operation declares in the OpenAPI document beyond its body: its short
operation id, the error answers it can give and the headers of its answers.

Each operation lists only the statuses it can return. Every one can answer 405 (another
method on its path), 500 (a defect) and 503 (the database is unreachable); the others
follow from what the operation takes: an API key (401, and 403 above the booking role),
a record id in the path (404), parameters or a body (422), a body (400, 413, 415).
"""

from __future__ import annotations

import re
from typing import Any

from fastapi.routing import APIRoute

from app.schemas import ErrorOut

_ERROR_DESCRIPTIONS = {
    304: "Not modified: the record's `ETag` matches `If-None-Match`",
    400: "Malformed request: the body is not valid JSON (`malformed_json`), or a header such as "
    "Content-Length is malformed (`bad_request`)",
    401: "Missing or invalid API key (`not_authenticated`)",
    403: "The API key's role does not allow this (`permission_denied`)",
    404: "No such record (`not_found`)",
    405: "The path does not take this method (`method_not_allowed`); `Allow` lists those it takes",
    409: "Conflicts with the stored records",
    413: "The request body is larger than the limit, 1 MiB by default (`payload_too_large`)",
    415: "The body is not application/json (`unsupported_media_type`)",
    422: "Out-of-range, missing or physically impossible input; every wrong field is named "
    "(`validation_error`, `idempotency_key_reused`)",
    500: "A defect in the service (`internal_error`); the `X-Request-ID` finds it in the log",
    503: "The database or the report renderer cannot take the request now (`service_unavailable`); "
    "retry after `Retry-After` seconds",
}

HEADERS: dict[str, dict[str, Any]] = {
    "X-Request-ID": {
        "description": "The request's id in the service's log: the client's own X-Request-ID when "
        "usable (1–128 of A–Z a–z 0–9 . _ : -), else a new one",
        "schema": {"type": "string", "pattern": "^[A-Za-z0-9._:\\-]{1,128}$"},
    },
    "Location": {"description": "The record's address", "schema": {"type": "string", "format": "uri-reference"}},
    "Idempotent-Replayed": {
        "description": "`true` when this is the stored answer to an earlier request with the same "
        "Idempotency-Key; absent otherwise",
        "schema": {"type": "string", "enum": ["true"]},
    },
    "ETag": {
        "description": "The answer's version; send it back in If-None-Match to get 304 while it is unchanged",
        "schema": {"type": "string"},
    },
    "Retry-After": {"description": "Seconds to wait before retrying", "schema": {"type": "integer", "minimum": 0}},
    "Allow": {"description": "The methods the path takes", "schema": {"type": "string"}},
}

_ERROR_HEADERS = {405: ("Allow",), 503: ("Retry-After",)}
ALWAYS = (405, 500, 503)


def errors(*statuses: int, conflict: str | None = None) -> dict[int | str, dict[str, Any]]:
    """The error answers of an operation: ``statuses`` besides 405, 500 and 503.
    ``conflict`` says when the operation answers 409."""
    answers: dict[int | str, dict[str, Any]] = {}
    for status in sorted({*statuses, *ALWAYS}):
        description = _ERROR_DESCRIPTIONS[status]
        if status == 409:
            assert conflict, "a 409 says when it is given"
            description = f"{description}: {conflict}"
        if status == 304:
            answers[status] = {"description": description, "content": None}
            continue
        answers[status] = {"model": ErrorOut, "description": description}
        if status in _ERROR_HEADERS:
            answers[status]["headers"] = {name: HEADERS[name] for name in _ERROR_HEADERS[status]}
    return answers


def reading(*statuses: int, parameters: bool = True) -> dict[int | str, dict[str, Any]]:
    """A GET with an API key, answering 304 to a matching If-None-Match; 422 for its
    ``parameters``."""
    return errors(304, 401, *((422,) if parameters else ()), *statuses)


def writing(*statuses: int, conflict: str) -> dict[int | str, dict[str, Any]]:
    """A request with a JSON body and an API key."""
    return errors(400, 401, 409, 413, 415, 422, *statuses, conflict=conflict)


IDEMPOTENCY_CONFLICT = "a request with the same Idempotency-Key is being processed at this moment; retry"


def with_headers(responses: dict, status: int, *names: str, description: str | None = None,
                 model: Any = None) -> dict:
    """``responses`` with headers declared on the success answer ``status``."""
    answer = dict(responses.get(status, {}))
    answer.setdefault("headers", {}).update({name: HEADERS[name] for name in names})
    if description:
        answer["description"] = description
    if model is not None:
        answer["model"] = model
    return {**responses, status: answer}


def operation_id(route: APIRoute) -> str:
    """The route's function name in camelCase (``create_assessment`` → ``createAssessment``):
    short, and stable for as long as the function keeps its name."""
    first, *rest = re.split(r"_+", route.name)
    return first + "".join(word.capitalize() for word in rest)
