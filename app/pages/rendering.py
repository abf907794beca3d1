"""The pages' template responses, from the one Jinja2 environment of app.templating."""

from __future__ import annotations

from typing import Any

from fastapi.templating import Jinja2Templates
from starlette.requests import Request

from app.templating import (  # noqa: F401 - the pages import these from here
    CATEGORY_WORDS,
    TEMPLATES_DIR,
    environment,
    number,
    page_context,
    svg,
    timestamp,
    tonnes,
)

templates = Jinja2Templates(env=environment)


def render(request: Request, template: str, status_code: int = 200, user=None, **values: Any):
    response = templates.TemplateResponse(
        request, template, page_context(request, user, **values), status_code=status_code
    )
    # Pages show personal, changing data: never from a shared cache.
    response.headers["Cache-Control"] = "no-store"
    return response
