"""The JSON API under /api/v1."""

from fastapi import APIRouter

from app.api import assessments, cargo, evaluate, health, screenings, sites, trailer_types, webhooks
from app.schemas import ErrorOut

_ERRORS = {
    status: {"model": ErrorOut, "description": description}
    for status, description in (
        (400, "Malformed request (e.g. a Content-Length that is not a number)"),
        (401, "Missing or invalid API key"),
        (403, "The API key's role does not allow this"),
        (404, "No such record"),
        (409, "Conflicts with the record's state (`unsafe_cannot_be_approved`: an unsafe assessment cannot be approved)"),
        (413, "The request body is larger than the limit (1 MiB by default)"),
        (415, "The body is not application/json"),
        (422, "Malformed, out-of-range or physically impossible input; every wrong field is named"),
    )
}

api_router = APIRouter(prefix="/api/v1", responses=_ERRORS)
api_router.include_router(trailer_types.router)
api_router.include_router(sites.router)
api_router.include_router(cargo.router)
api_router.include_router(assessments.router)
api_router.include_router(evaluate.router)
api_router.include_router(screenings.router)
api_router.include_router(webhooks.router)
api_router.include_router(health.router)
