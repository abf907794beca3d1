"""One JSON error shape for every error answer:

    {"error": {"status": 422, "code": "validation_error", "message": "...",
               "fields": [{"field": "cargo.mass_kg", "reason": "..."}]}}
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from sqlalchemy.exc import DataError, IntegrityError, OperationalError
from starlette.exceptions import HTTPException as StarletteHTTPException

from app.http_rules import allowed_methods
from app.error_codes import ErrorCode
from app.services.errors import FieldProblem, ServiceError, field_path
from app.services.physics_inputs import with_consistency

logger = logging.getLogger(__name__)

# How long a client waits before retrying a request the database could not take [s].
DATABASE_RETRY_AFTER_S = 5

_CODES = {
    400: "bad_request",
    401: "not_authenticated",
    403: "permission_denied",
    404: "not_found",
    405: "method_not_allowed",
    409: "conflict",
    413: "payload_too_large",
    415: "unsupported_media_type",
    422: "validation_error",
    429: "too_many_requests",
    500: "internal_error",
    503: "service_unavailable",
}


def error_response(
    status: int,
    message: str,
    *,
    code: str | None = None,
    fields: list[FieldProblem] | None = None,
    headers: dict[str, str] | None = None,
) -> JSONResponse:
    body: dict[str, Any] = {
        "status": status,
        # Only the documented codes (ErrorCode) are ever sent.
        "code": ErrorCode(code or _CODES.get(status, "internal_error" if status >= 500 else "bad_request")).value,
        "message": message,
        "fields": [{"field": p.field, "reason": p.reason} for p in fields or []],
    }
    return JSONResponse({"error": body}, status_code=status, headers=headers)


def _field_name(location: tuple[Any, ...] | list[Any]) -> str:
    parts = [str(part) for part in location]
    # "body" is where every JSON field is; saying it adds nothing. Query, path and header
    # parameters keep their place so that "query.limit" is not mistaken for a body field.
    if parts and parts[0] == "body":
        parts = parts[1:]
    return field_path(parts) or "body"


def _reason(error: dict[str, Any]) -> str:
    if error.get("type") == "json_invalid":
        return f"the body is not valid JSON ({error.get('ctx', {}).get('error', 'parse error')})"
    if error.get("type") == "extra_forbidden":
        return "is not a known field"
    return error.get("msg", "is invalid")


async def _request_validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
    malformed = [e for e in exc.errors() if e.get("type") == "json_invalid"]
    if malformed:
        # Not a field's fault: the body as a whole could not be read.
        return error_response(400, _reason(malformed[0]), code="malformed_json")
    fields = [FieldProblem(_field_name(e.get("loc", ())), _reason(e)) for e in exc.errors()]
    body = exc.body if isinstance(exc.body, dict) else {}
    # A cargo's problems between its figures, beside the figures' own: in an assessment's
    # body, or a cargo record's.
    if isinstance(body.get("cargo"), dict):
        fields = with_consistency(fields, body["cargo"], "cargo")
    elif "cg_height_above_deck_m" in body or "items" in body:
        fields = with_consistency(fields, body, "")
    message = "; ".join(f"{p.field}: {p.reason}" for p in fields) or "invalid request"
    return error_response(422, message, fields=fields)


async def _service_error(request: Request, exc: ServiceError) -> JSONResponse:
    headers = {"WWW-Authenticate": "Bearer"} if exc.status == 401 else None
    return error_response(exc.status, exc.message, code=exc.code, fields=exc.fields, headers=headers)


async def _http_exception(request: Request, exc: StarletteHTTPException) -> JSONResponse:
    message = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
    headers = dict(getattr(exc, "headers", None) or {})
    if exc.status_code == 405:
        # Starlette names only the methods of the first route that matched the path; a
        # path is often served by several (GET and POST /assessments).
        allowed = allowed_methods(request.app, request.scope)
        headers["Allow"] = ", ".join(allowed)
        message = f"{request.method} is not allowed here; allowed: {', '.join(allowed)}"
    return error_response(exc.status_code, message, headers=headers or None)


async def _integrity_error(request: Request, exc: IntegrityError) -> JSONResponse:
    # A uniqueness or reference rule caught a concurrent change the checks before it could
    # not see; the transaction has been rolled back, so a retry is safe.
    logger.warning("integrity error on %s %s: %s", request.method, request.url.path, exc.orig)
    return error_response(409, "the change conflicts with another change made at the same time; retry")


async def _data_error(request: Request, exc: DataError) -> JSONResponse:
    # The database refused a value (a number beyond its column, text it cannot hold) that
    # the checks before it let through: the request's input, not the service, is at fault.
    # The transaction has been rolled back.
    logger.warning("data error on %s %s: %s", request.method, request.url.path, exc.orig)
    return error_response(422, "a value in the request cannot be stored (out of range or with characters "
                               "the database cannot hold)")


async def _database_unavailable(request: Request, exc: OperationalError) -> JSONResponse:
    # The database is unreachable, shutting down or has no connection to spare: the
    # request may well succeed in a moment.
    logger.error("database unavailable on %s %s: %s", request.method, request.url.path, exc.orig)
    return error_response(503, "the database cannot take the request now; retry shortly",
                          headers={"Retry-After": str(DATABASE_RETRY_AFTER_S)})


async def _unexpected_error(request: Request, exc: Exception) -> JSONResponse:
    logger.exception("unexpected error on %s %s", request.method, request.url.path)
    return error_response(500, "internal error")


def install_error_handlers(app: FastAPI) -> None:
    app.add_exception_handler(RequestValidationError, _request_validation_error)
    app.add_exception_handler(ServiceError, _service_error)
    app.add_exception_handler(StarletteHTTPException, _http_exception)
    app.add_exception_handler(IntegrityError, _integrity_error)
    app.add_exception_handler(DataError, _data_error)
    app.add_exception_handler(OperationalError, _database_unavailable)
    app.add_exception_handler(Exception, _unexpected_error)
