"""HTML routes of the pages; each group of pages lives in its own module."""

from fastapi import APIRouter

from app.pages import assessment_pages, auth, catalogue, screening_pages, site_catalogue, webhooks

router = APIRouter(include_in_schema=False)
router.include_router(auth.router)
router.include_router(catalogue.router)
router.include_router(site_catalogue.router)
router.include_router(webhooks.router)
router.include_router(assessment_pages.router)
router.include_router(screening_pages.router)
