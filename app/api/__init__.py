"""The JSON API under /api/v1."""

from fastapi import APIRouter

from app.api import assessments, cargo, evaluate, health, sites, trailer_types
from app.schemas import ErrorOut

_ERRORS = {
    status: {"model": ErrorOut, "description": description}
    for status, description in (
        (401, "Missing or invalid API key"),
        (403, "The API key's role does not allow this"),
        (404, "No such record"),
        (409, "Conflicts with the record's state"),
        (422, "Malformed or physically impossible input; the fields are named"),
    )
}

api_router = APIRouter(prefix="/api/v1", responses=_ERRORS)
api_router.include_router(trailer_types.router)
api_router.include_router(sites.router)
api_router.include_router(cargo.router)
api_router.include_router(assessments.router)
api_router.include_router(evaluate.router)
api_router.include_router(health.router)
