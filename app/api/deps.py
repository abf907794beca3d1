"""What every route needs: the request's session, its settings, and who is calling."""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated

from fastapi import Depends, Header, Path, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

from app.db import get_session
from app.observability import set_actor
from app.services.actors import Actor
from app.services.auth import VerifiedKeyCache, authenticate_api_key
from app.limits import MAX_RECORD_ID
from app.settings import Settings

# scope="function": the session commits before the answer is sent, so a client never sees
# success for a change that failed to commit.
SessionDep = Annotated[Session, Depends(get_session, scope="function")]

_bearer = HTTPBearer(
    auto_error=False,
    bearerFormat="API key",
    description="An API key created with `rollover api-key create NAME --role ROLE [--for USER]`.",
)


# Dependencies that do no I/O are async so that FastAPI runs them on the event loop
# instead of handing each one to the thread pool.
async def get_app_settings(request: Request) -> Settings:
    return request.app.state.settings


SettingsDep = Annotated[Settings, Depends(get_app_settings)]


async def _current_actor(
    request: Request, session: Session, credentials: HTTPAuthorizationCredentials | None
) -> Actor:
    presented_key = credentials.credentials if credentials else None
    cache: VerifiedKeyCache = request.app.state.verified_api_keys
    actor = cache.get(presented_key) if presented_key else None
    if actor is None:
        actor = await run_in_threadpool(authenticate_api_key, session, presented_key)
        cache.put(presented_key, actor)
    set_actor(request, actor.label)
    return actor


def require_role(minimum_role: str) -> Callable[..., Actor]:
    """A dependency that returns the calling actor if their role is at least ``minimum_role``."""

    # One dependency, not one on top of another: FastAPI's cost per dependency is a
    # noticeable part of a short request.
    async def _actor_with_role(
        request: Request,
        session: SessionDep,
        credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
    ) -> Actor:
        actor = await _current_actor(request, session, credentials)
        actor.require_role(minimum_role, "This request")
        return actor

    return _actor_with_role


BookingActor = Annotated[Actor, Depends(require_role("booking"))]
ApproverActor = Annotated[Actor, Depends(require_role("approver"))]
AdminActor = Annotated[Actor, Depends(require_role("admin"))]


# A record id in a URL: a positive integer within the databases' INTEGER keys (anything
# else is a 422, not a database error).
PathId = Annotated[int, Path(ge=1, le=MAX_RECORD_ID)]


# The client's key for a POST, so that a retry after a lost answer is not done twice.
IdempotencyKey = Annotated[str | None, Header(
    max_length=255,
    description="Any unique value per request (a UUID): a repeat of the same request with the same key "
    "answers 200 with the first request's record and `Idempotent-Replayed: true` instead of doing it "
    "again; the same key with a different request is a 422 `idempotency_key_reused`. Keys are per API key.",
)]
