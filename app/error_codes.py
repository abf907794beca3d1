"""The code of every error answer, as a shared named enum of the OpenAPI document."""

from enum import StrEnum


class ErrorCode(StrEnum):
    """What went wrong, for a program to act on (docs/integrators.md lists when each is sent)."""

    bad_request = "bad_request"
    malformed_json = "malformed_json"
    not_authenticated = "not_authenticated"
    permission_denied = "permission_denied"
    not_found = "not_found"
    method_not_allowed = "method_not_allowed"
    conflict = "conflict"
    superseded = "superseded"
    unsafe_cannot_be_approved = "unsafe_cannot_be_approved"
    payload_too_large = "payload_too_large"
    unsupported_media_type = "unsupported_media_type"
    validation_error = "validation_error"
    idempotency_key_reused = "idempotency_key_reused"
    too_many_requests = "too_many_requests"
    internal_error = "internal_error"
    service_unavailable = "service_unavailable"
