"""HTML routes of the pages; each group of pages lives in its own module."""

from fastapi import APIRouter

router = APIRouter(include_in_schema=False)
