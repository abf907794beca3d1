"""Domain errors. Each knows the HTTP status it maps to, but not how to send it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FieldProblem:
    field: str
    reason: str


class ServiceError(Exception):
    status = 400
    code = "bad_request"

    def __init__(self, message: str, *, fields: list[FieldProblem] | None = None):
        super().__init__(message)
        self.message = message
        self.fields = fields or []


class InvalidInput(ServiceError):
    """Input that is malformed or physically impossible; ``fields`` name each problem."""

    status = 422
    code = "validation_error"

    def __init__(self, fields: list[FieldProblem], message: str | None = None):
        if message is None:
            message = "; ".join(f"{p.field}: {p.reason}" for p in fields) or "invalid input"
        super().__init__(message, fields=fields)

    @classmethod
    def one(cls, field: str, reason: str) -> "InvalidInput":
        return cls([FieldProblem(field, reason)])


class NotAuthenticated(ServiceError):
    status = 401
    code = "not_authenticated"


class PermissionDenied(ServiceError):
    status = 403
    code = "permission_denied"


class NotFound(ServiceError):
    status = 404
    code = "not_found"


class Conflict(ServiceError):
    status = 409
    code = "conflict"


class IdempotencyKeyReused(ServiceError):
    """The same Idempotency-Key was sent before with a different request body."""

    status = 422
    code = "idempotency_key_reused"
