"""Logging in and out, and who is signed in on a page request.

The signed session cookie holds only a random session token; the session, its user and
the user's role are read from the database on every request, so logging out, a password
change, a disabled account or a changed role take effect at once, in every worker process.
Failed logins are throttled per user name and per client address
(app/services/login_throttle.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from urllib.parse import quote, urlsplit

from fastapi import APIRouter, Depends, Request
from fastapi.responses import JSONResponse, RedirectResponse
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app.db import CommittingRoute, get_session
from app.models import User
from app.observability import set_actor
from app.pages.forms import submitted_form
from app import words
from app.pages.rendering import render
from app.limits import has_control_characters
from app.services import auth as auth_service
from app.metrics import record_throttled_login
from app.services import login_throttle
from app.services import sessions as session_service
from app.services.actors import Actor
from app.web_security import SESSION_TOKEN_KEY

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)


class LoginRequired(Exception):
    """Raised by page dependencies when no valid session exists."""


@dataclass(frozen=True)
class SignedIn:
    """What the page's frame shows of the user, kept apart from the database session,
    which has ended by the time an error page is drawn."""

    username: str
    role: str


class PageRefused(Exception):
    """Raised by page dependencies when the signed-in user cannot see what the URL asks
    for: rendered as the error page with its status, heading and message."""

    def __init__(self, status_code: int, heading: str, message: str, user: User, back_url: str | None = None):
        super().__init__(message)
        self.status_code = status_code
        self.heading = heading
        self.message = message
        self.user = SignedIn(username=user.username, role=user.role)
        self.back_url = back_url

    @classmethod
    def not_found(cls, user: User, message: str, back_url: str) -> "PageRefused":
        return cls(404, words.NOT_FOUND, message, user, back_url)


def _session_user(request: Request, db: Session) -> User | None:
    token = request.session.get(SESSION_TOKEN_KEY)
    if token is None:
        return None
    user = session_service.user_of_session(db, token)
    if user is None:
        request.session.clear()
    return user


def _throttle_policy(request: Request) -> login_throttle.ThrottlePolicy:
    settings = request.app.state.settings
    return login_throttle.ThrottlePolicy(
        failures_per_user=settings.login_failures_per_user,
        failures_per_address=settings.login_failures_per_address,
        first_block_s=settings.login_throttle_seconds,
        longest_block_s=settings.login_throttle_max_seconds,
        forget_after_s=settings.login_throttle_max_seconds,
    )


def _login_refused(request: Request, *, status_code: int, next_url: str, username: str, error: str,
                   retry_after_s: int | None = None):
    response = render(request, "pages/login.html", status_code=status_code, next_url=next_url,
                      username=username, error=error, notice=None)
    if retry_after_s is not None:
        response.headers["Retry-After"] = str(retry_after_s)
    return response


def _wait_words(seconds: int) -> str:
    return f"{seconds} seconds" if seconds < 120 else f"{math.ceil(seconds / 60)} minutes"


def current_user(request: Request, db: Session = Depends(get_session, scope="function")) -> User:
    user = _session_user(request, db)
    if user is None:
        raise LoginRequired()
    set_actor(request, actor_of(user).label)
    return user


def actor_of(user: User) -> Actor:
    return auth_service.actor_for_user(user)


def admin_only(refusal: str):
    """A page dependency: the signed-in user when they keep the catalogues (the services'
    role rule), or the error page with ``refusal`` saying who to ask."""

    def signed_in_admin(user: User = Depends(current_user)) -> User:
        if not actor_of(user).has_role("admin"):
            raise PageRefused(403, words.ADMINS_ONLY, refusal, user)
        return user

    return signed_in_admin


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


async def page_refused_handler(request: Request, exc: PageRefused):
    values = {"back_url": exc.back_url} if exc.back_url else {}
    return render(request, "pages/error.html", status_code=exc.status_code, user=exc.user, heading=exc.heading,
                  message=exc.message, **values)


LOGGED_OUT = "You are logged out."


@router.get("/login")
def login_page(request: Request, next: str = "/", logged_out: str = "",
               db: Session = Depends(get_session, scope="function")):
    if _session_user(request, db) is not None:
        return RedirectResponse(safe_next_url(next), status_code=303)
    return render(request, "pages/login.html", next_url=safe_next_url(next), username="", error=None,
                  notice=LOGGED_OUT if logged_out else None)


@router.post("/login")
def login(request: Request, db: Session = Depends(get_session, scope="function"),
          form: FormData = Depends(submitted_form)):
    username = form.get("username", "")
    password = form.get("password", "")
    username = username[:200] if isinstance(username, str) else ""
    password = password[:1000] if isinstance(password, str) else ""
    next_url = safe_next_url(str(form.get("next", "/")))
    for field, label, value in (("username", "User name", username), ("password", "Password", password)):
        if has_control_characters(value):
            return _login_refused(request, status_code=422, next_url=next_url,
                                  username="" if field == "username" else username,
                                  error=f"{label}: remove the control characters (such as NUL).")
    address = request.client.host if request.client else "unknown"
    # Counted, and committed, before the password is checked (app/services/login_throttle.py).
    with request.app.state.session_factory.begin() as throttle_session:
        reservation = login_throttle.reserve_attempt(throttle_session, username=username, address=address,
                                                     policy=_throttle_policy(request))
    if reservation.refused:
        record_throttled_login()
        wait_s = reservation.refused_for_s
        return _login_refused(request, status_code=429, next_url=next_url, username=username,
                              error=f"Too many failed logins. Try again in {_wait_words(wait_s)}.",
                              retry_after_s=wait_s)
    user = auth_service.authenticate_user(db, username, password)
    if user is None:
        login_throttle.record_failure(db, reservation)
        return _login_refused(request, status_code=401, next_url=next_url, username=username,
                              error="Wrong user name or password.")
    login_throttle.record_success(db, reservation)
    # A fresh session on every login, so nothing from before it carries over.
    session_service.end_session(db, request.session.get(SESSION_TOKEN_KEY))
    request.session.clear()
    request.session[SESSION_TOKEN_KEY] = session_service.start_session(
        db, user, lifetime_s=request.app.state.settings.session_lifetime_seconds
    )
    return RedirectResponse(next_url, status_code=303)


@router.post("/logout")
def logout(request: Request, db: Session = Depends(get_session, scope="function")):
    session_service.end_session(db, request.session.get(SESSION_TOKEN_KEY))
    request.session.clear()
    return RedirectResponse("/login?logged_out=1", status_code=303)


@router.get("/")
def home(request: Request, db: Session = Depends(get_session, scope="function")):
    user = _session_user(request, db)
    if user is None:
        return RedirectResponse("/login", status_code=303)
    # Approvers mostly work through the queue; planners mostly start a new assessment.
    if user.role == "planner":
        return RedirectResponse("/assessments/new", status_code=303)
    return RedirectResponse("/assessments?status=pending", status_code=303)
