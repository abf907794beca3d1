"""Domain errors. Each knows the HTTP status it maps to, but not how to send it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FieldProblem:
    field: str
    reason: str


_INERTIA_AXES = ("Ixx", "Iyy", "Izz")
# Lists whose entries are named by their index in brackets: ``cargo.items[2].mass_kg``.
_INDEXED_LISTS = ("items", "rows")


def field_path(location) -> str:
    """A validation error's location as the request's field name: ``cargo.inertia_kgm2.Iyy``,
    ``cargo.items[2].mass_kg``.

    The inertia is a list in the request; its entries are named by axis, as the physics
    core names them, rather than by position."""
    parts = [str(part) for part in location]
    for index, part in enumerate(parts[:-1]):
        if part == "inertia_kgm2" and parts[index + 1] in ("0", "1", "2"):
            parts[index + 1] = _INERTIA_AXES[int(parts[index + 1])]
    joined: list[str] = []
    for part in parts:
        if joined and part.isdigit() and joined[-1].rsplit(".", 1)[-1].split("[", 1)[0] in _INDEXED_LISTS:
            joined[-1] += f"[{part}]"
        else:
            joined.append(part)
    return ".".join(joined)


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


class UnsafeCannotBeApproved(Conflict):
    """An unsafe assessment is never approved: it can only be rejected."""

    code = "unsafe_cannot_be_approved"


class Superseded(Conflict):
    """A catalogue version that a newer one has replaced: name the current one instead.
    ``fields`` names the request's field, with the current version's id."""

    code = "superseded"

    def __init__(self, message: str, *, field: str, current_id: int):
        super().__init__(message, fields=[FieldProblem(field, f"superseded: the current version is id {current_id}")])
        self.current_id = current_id


class IdempotencyKeyReused(ServiceError):
    """The same Idempotency-Key was sent before with a different request body."""

    status = 422
    code = "idempotency_key_reused"
