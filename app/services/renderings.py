"""Drawn once, then served as stored: an assessment's pictures and its report PDF.

A stored verdict never changes, so what is drawn from it depends only on the drawing
code: it is kept per assessment, software version and kind, and later views read it back
instead of drawing again.
"""

from __future__ import annotations

from collections.abc import Callable

from sqlalchemy import insert, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.models import Rendering, utcnow


def stored(session: Session, assessment_id: int, software_version: str, kind: str) -> bytes | None:
    return session.scalar(select(Rendering.body).where(
        Rendering.assessment_id == assessment_id, Rendering.software_version == software_version,
        Rendering.kind == kind,
    ))


def any_version(session: Session, assessment_id: int, kind: str) -> tuple[str, bytes] | None:
    """The first stored rendering of a kind, whatever version drew it: (version, body)."""
    row = session.execute(select(Rendering.software_version, Rendering.body).where(
        Rendering.assessment_id == assessment_id, Rendering.kind == kind,
    ).order_by(Rendering.id).limit(1)).first()
    return None if row is None else (row[0], row[1])


def drawn_once(session: Session, assessment_id: int, software_version: str, kind: str, media_type: str,
               draw: Callable[[], bytes]) -> bytes:
    """The stored rendering, or ``draw()``'s, stored. When two requests draw the same one at
    once, the first stored wins and both answer with it."""
    body = stored(session, assessment_id, software_version, kind)
    if body is not None:
        return body
    body = draw()
    try:
        with session.begin_nested():
            session.execute(insert(Rendering).values(
                assessment_id=assessment_id, software_version=software_version, kind=kind,
                media_type=media_type, body=body, created_at=utcnow(),
            ))
    except IntegrityError:
        return stored(session, assessment_id, software_version, kind) or body
    return body
