"""The JSON API under /api/v1. Each operation declares its own answers (app.api.contract)."""

from fastapi import APIRouter

from app.api import assessments, cargo, evaluate, health, screenings, sites, trailer_types, webhooks

api_router = APIRouter(prefix="/api/v1")
api_router.include_router(trailer_types.router)
api_router.include_router(sites.router)
api_router.include_router(cargo.router)
api_router.include_router(assessments.router)
api_router.include_router(assessments.reports_router)
api_router.include_router(evaluate.router)
api_router.include_router(screenings.router)
api_router.include_router(webhooks.router)
api_router.include_router(health.router)
