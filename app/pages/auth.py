"""Logging in and out, and who is signed in on a page request.

The signed session cookie holds only the user's id; the user's role is read from the
database on every request, so a changed role or a deactivated account takes effect at once.
"""

from __future__ import annotations

from urllib.parse import quote, urlsplit

from fastapi import APIRouter, Depends, Request
from fastapi.responses import JSONResponse, RedirectResponse
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app.db import CommittingRoute, get_session
from app.models import User
from app.observability import set_actor
from app.pages.forms import submitted_form
from app.pages.rendering import render
from app.services import auth as auth_service
from app.services.actors import Actor

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

SESSION_USER_KEY = "user_id"


class LoginRequired(Exception):
    """Raised by page dependencies when no valid session exists."""


def _session_user(request: Request, db: Session) -> User | None:
    user_id = request.session.get(SESSION_USER_KEY)
    if not isinstance(user_id, int):
        return None
    user = auth_service.get_user(db, user_id)
    if user is None or not user.active:
        request.session.clear()
        return None
    return user


def current_user(request: Request, db: Session = Depends(get_session, scope="function")) -> User:
    user = _session_user(request, db)
    if user is None:
        raise LoginRequired()
    set_actor(request, actor_of(user).label)
    return user


def actor_of(user: User) -> Actor:
    return auth_service.actor_for_user(user)


def safe_next_url(candidate: str | None) -> str:
    """Only a path on this site: an open redirect would let a link log people in elsewhere."""
    if not candidate:
        return "/"
    parts = urlsplit(candidate)
    if parts.scheme or parts.netloc or not candidate.startswith("/") or candidate.startswith("//"):
        return "/"
    if "\\" in candidate:
        return "/"
    return candidate


async def login_required_handler(request: Request, exc: LoginRequired):
    if request.url.path.startswith("/pages-api/"):
        return JSONResponse({"detail": "Your session has ended. Log in again."}, status_code=401)
    target = request.url.path + (f"?{request.url.query}" if request.url.query else "")
    if request.method != "GET":
        target = "/"
    return RedirectResponse(f"/login?next={quote(target, safe='/')}", status_code=303)


@router.get("/login")
def login_page(request: Request, next: str = "/", db: Session = Depends(get_session, scope="function")):
    if _session_user(request, db) is not None:
        return RedirectResponse(safe_next_url(next), status_code=303)
    return render(request, "pages/login.html", next_url=safe_next_url(next), username="", error=None)


@router.post("/login")
def login(request: Request, db: Session = Depends(get_session, scope="function"),
          form: FormData = Depends(submitted_form)):
    username = str(form.get("username", ""))[:200]
    password = str(form.get("password", ""))[:1000]
    next_url = safe_next_url(str(form.get("next", "/")))
    user = auth_service.authenticate_user(db, username, password)
    if user is None:
        return render(
            request, "pages/login.html", status_code=401, next_url=next_url, username=username,
            error="Wrong user name or password.",
        )
    # A fresh session on every login, so nothing from before it carries over.
    request.session.clear()
    request.session[SESSION_USER_KEY] = user.id
    return RedirectResponse(next_url, status_code=303)


@router.post("/logout")
def logout(request: Request):
    request.session.clear()
    return RedirectResponse("/login", status_code=303)


@router.get("/")
def home(request: Request, db: Session = Depends(get_session, scope="function")):
    user = _session_user(request, db)
    if user is None:
        return RedirectResponse("/login", status_code=303)
    # Approvers mostly work through the queue; planners mostly start a new assessment.
    if user.role == "planner":
        return RedirectResponse("/assessments/new", status_code=303)
    return RedirectResponse("/assessments?status=pending", status_code=303)
