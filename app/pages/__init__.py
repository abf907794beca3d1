"""The planner and approver pages: server-rendered HTML behind a login.

``install(app)`` is called by the service's ``create_app``; it adds the HTML routes and the
browser security (signed session cookie, CSRF protection, security headers).
"""

from __future__ import annotations

from fastapi import FastAPI

from app.pages.auth import LoginRequired, PageRefused, login_required_handler, page_refused_handler
from app.pages.routes import router
from app.web_security import add_browser_security


def install(app: FastAPI) -> None:
    """Mount the pages and the middleware they rely on onto the service's app."""
    settings = app.state.settings  # set by create_app before it installs the pages
    app.include_router(router)
    app.add_exception_handler(LoginRequired, login_required_handler)
    app.add_exception_handler(PageRefused, page_refused_handler)
    add_browser_security(
        app,
        secret_key=settings.secret_key,
        cookie_secure=settings.cookie_secure,
        session_lifetime_s=settings.session_lifetime_seconds,
    )


__all__ = ["install"]
