"""The Jinja2 environment of the pages and reports, and the helpers templates use.

Outside app.pages, so that the report service (app.services.reports) renders the same
templates without importing the pages."""

from __future__ import annotations

import math
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from jinja2 import Environment, FileSystemLoader, StrictUndefined, select_autoescape
from markupsafe import Markup
from starlette.requests import Request

from app import words
from app.limits import DECISION_COMMENT_LENGTH
from app.reports import actor_name
from app.web_security import CSRF_FORM_FIELD, csp_nonce, csrf_token
from app.words import CATEGORY_ADVICE, CATEGORY_WORDS, ROLE_WORDS, SIDE_WORDS, STATUS_WORDS

TEMPLATES_DIR = Path(__file__).resolve().parents[1] / "templates"


def number(value: Any, digits: int = 2, unit: str = "") -> str:
    """A number for people: fixed decimals, a thin space before the unit, '—' for none."""
    if value is None:
        return "—"
    value = float(value)
    if not math.isfinite(value):
        return "—"
    text = f"{value:,.{digits}f}".replace(",", "\u202f")
    if not unit:
        return text
    # Degrees sit on the number (12.5°); other units take a no-break space (12.5 m).
    return f"{text}{unit}" if unit == "°" else f"{text}\u00a0{unit}"


def tonnes(kilograms: Any, digits: int = 1) -> str:
    if kilograms is None:
        return "—"
    return number(float(kilograms) / 1000.0, digits, "t")


def timestamp(value: datetime | None) -> str:
    if value is None:
        return "—"
    if value.tzinfo is None:
        value = value.replace(tzinfo=timezone.utc)
    return value.astimezone(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def svg(markup: str) -> Markup:
    """Mark a picture from app.pictures as safe: it escapes every text it contains."""
    return Markup(markup)


def _environment() -> Environment:
    environment = Environment(
        loader=FileSystemLoader(str(TEMPLATES_DIR)),
        autoescape=select_autoescape(enabled_extensions=("html", "svg"), default=True),
        undefined=StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    environment.filters.update(number=number, tonnes=tonnes, timestamp=timestamp, svg=svg)
    environment.globals.update(
        CATEGORY_WORDS=CATEGORY_WORDS,
        CATEGORY_ADVICE=CATEGORY_ADVICE,
        STATUS_WORDS=STATUS_WORDS,
        ROLE_WORDS=ROLE_WORDS,
        SIDE_WORDS=SIDE_WORDS,
        REPORT_WORDS=words.REPORT_WORDS,
        CAPTIONS=words.CAPTIONS,
        WORDS=words,
        CSRF_FORM_FIELD=CSRF_FORM_FIELD,
        DECISION_COMMENT_LENGTH=DECISION_COMMENT_LENGTH,
        actor_name=actor_name,
    )
    return environment


environment = _environment()


def page_context(request: Request, user=None, **values: Any) -> dict[str, Any]:
    """What every page template needs: the user, the CSRF token and the CSP nonce."""
    return {
        "request": request,
        "user": user,
        "csrf_token": csrf_token(request.scope),
        "csp_nonce": csp_nonce(request.scope),
        **values,
    }
