"""Browser-facing security: the signed session cookie, CSRF protection and response headers.

The JSON API under /api/v1 authenticates with Bearer keys and never reads cookies, so it is
exempt from CSRF checks; everything a browser posts with its session cookie is checked.
"""

from __future__ import annotations

import html
import json
import secrets

from asgi_csrf import Errors, asgi_csrf
from itsdangerous import BadSignature, URLSafeSerializer
from starlette.datastructures import MutableHeaders
from starlette.middleware.sessions import SessionMiddleware
from starlette.types import ASGIApp, Message, Receive, Scope, Send

SESSION_COOKIE_NAME = "rollover_session"

CSRF_COOKIE_NAME = "csrftoken"
CSRF_FORM_FIELD = "csrftoken"
"""asgi-csrf reads the form field of this fixed name from urlencoded and multipart bodies."""
CSRF_HEADER = "x-csrftoken"
CSRF_SIGNING_NAMESPACE = "rollover-csrf"

API_PREFIX = "/api/"
# FastAPI's interactive docs load their own scripts and styles; they get the plain headers
# but not the pages' strict content security policy.
DOCS_PREFIXES = ("/docs", "/redoc", "/openapi.json")

# Pages posted to before a session exists: protected even when the browser sends no cookie,
# so that a third-party site cannot log a victim in to an attacker's account.
ALWAYS_PROTECTED_PATHS = {"/login"}


def csp_nonce(scope: Scope) -> str:
    """The per-response nonce that inline <style> and <script> elements must carry."""
    state = scope.setdefault("state", {})
    if "csp_nonce" not in state:
        state["csp_nonce"] = secrets.token_urlsafe(18)
    return state["csp_nonce"]


def csrf_token(scope: Scope) -> str:
    """The token for a form's hidden field; asking for it makes the middleware set the cookie."""
    return scope[CSRF_COOKIE_NAME]()


def content_security_policy(nonce: str) -> str:
    return "; ".join(
        [
            "default-src 'self'",
            f"script-src 'self' 'nonce-{nonce}'",
            f"style-src 'self' 'nonce-{nonce}'",
            "img-src 'self' data:",
            "connect-src 'self'",
            "object-src 'none'",
            "base-uri 'none'",
            "form-action 'self'",
            "frame-ancestors 'none'",
        ]
    )


class SecurityHeadersMiddleware:
    """Adds the security headers to every HTTP response."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        path = scope.get("path", "")
        strict_policy = not path.startswith(DOCS_PREFIXES)
        nonce = csp_nonce(scope)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                headers.setdefault("X-Content-Type-Options", "nosniff")
                headers.setdefault("X-Frame-Options", "DENY")
                headers.setdefault("Referrer-Policy", "same-origin")
                headers.setdefault("Cross-Origin-Opener-Policy", "same-origin")
                headers.setdefault("Permissions-Policy", "camera=(), microphone=(), geolocation=()")
                if strict_policy:
                    headers.setdefault("Content-Security-Policy", content_security_policy(nonce))
            await send(message)

        await self.app(scope, receive, send_with_headers)


# Forms that upload a file. asgi-csrf cannot read a multipart body with the installed
# python-multipart (its parser no longer takes a FileClass), so these routes check the same
# double-submit token themselves, with :func:`upload_token_is_valid`, before reading the file.
UPLOAD_PATHS = {"/screenings"}


def _skip_csrf(scope: Scope) -> bool:
    path = scope.get("path", "")
    if path in UPLOAD_PATHS and _multipart(scope):
        return True
    return path.startswith(API_PREFIX)


def _multipart(scope: Scope) -> bool:
    for key, value in scope.get("headers", []):
        if key == b"content-type":
            return value.split(b";", 1)[0].strip().lower() == b"multipart/form-data"
    return False


def upload_token_is_valid(cookies: dict[str, str], submitted: str, secret: str) -> bool:
    """asgi-csrf's double-submit check for an upload form: the form's token is the CSRF
    cookie's, and the cookie is one this service signed."""
    cookie = cookies.get(CSRF_COOKIE_NAME, "")
    if not cookie or not isinstance(submitted, str):
        return False
    try:
        URLSafeSerializer(secret).loads(cookie, CSRF_SIGNING_NAMESPACE)
    except BadSignature:
        return False
    return secrets.compare_digest(submitted, cookie)


async def _send_csrf_failed(scope: Scope, send: Send, error: Errors) -> None:
    """A 403 that tells a person what to do, or JSON for the pages' own fetch calls."""
    path = scope.get("path", "")
    if path.startswith("/pages-api/"):
        body = json.dumps(
            {"detail": "The form's security token is missing or out of date. Reload the page."}
        ).encode()
        content_type = b"application/json"
    else:
        body = (
            "<!doctype html><html lang=en><meta charset=utf-8>"
            "<title>Form expired</title>"
            "<h1>This form has expired</h1>"
            "<p>The form's security token is missing or out of date. "
            f"Go back, reload the page and submit it again.</p>"
            f"<p><a href=\"{html.escape(path)}\">Reload</a></p>"
        ).encode()
        content_type = b"text/html; charset=utf-8"
    await send(
        {
            "type": "http.response.start",
            "status": 403,
            "headers": [(b"content-type", content_type), (b"cache-control", b"no-store")],
        }
    )
    await send({"type": "http.response.body", "body": body})


class CSRFMiddleware:
    """Double-submit CSRF check from asgi-csrf, accepting the token from a form field.

    Forms work without JavaScript because the token travels in a hidden field; the pages'
    fetch calls send the same token in the X-CSRFToken header.
    """

    def __init__(self, app: ASGIApp, *, secret: str, cookie_secure: bool) -> None:
        self.app = asgi_csrf(
            app,
            cookie_name=CSRF_COOKIE_NAME,
            http_header=CSRF_HEADER,
            signing_secret=secret,
            signing_namespace=CSRF_SIGNING_NAMESPACE,
            always_protect=ALWAYS_PROTECTED_PATHS,
            skip_if_scope=_skip_csrf,
            cookie_secure=cookie_secure,
            cookie_samesite="Lax",
            send_csrf_failed=_send_csrf_failed,
        )

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        await self.app(scope, receive, send)


def add_browser_security(app, *, secret_key: str, cookie_secure: bool, session_lifetime_s: float) -> None:
    """Session cookie innermost, then CSRF, then headers outermost (so error pages get them)."""
    app.add_middleware(
        SessionMiddleware,
        secret_key=secret_key,
        session_cookie=SESSION_COOKIE_NAME,
        max_age=int(session_lifetime_s),
        same_site="lax",
        https_only=cookie_secure,
    )
    app.add_middleware(CSRFMiddleware, secret=secret_key, cookie_secure=cookie_secure)
    app.add_middleware(SecurityHeadersMiddleware)
