"""Browser-facing security: the signed session cookie, CSRF protection and response headers.

The JSON API under /api/v1 authenticates with Bearer keys and never reads cookies, so it is
exempt from CSRF checks; every other unsafe request (POST, PUT, PATCH, DELETE) is checked:

- a browser's own word that it comes from another site refuses it: ``Sec-Fetch-Site`` other
  than ``same-origin`` or ``none``, or an ``Origin`` that is not this host;
- it must carry the CSRF token, in the form field ``csrftoken`` or the ``X-CSRFToken``
  header. The token is an HMAC of the server-side session's token (before login, of a random
  value kept in the signed session cookie), so it is worth nothing in any other session, and
  a login, which starts a new session, changes it.
"""

from __future__ import annotations

import hashlib
import hmac
import html
import json
import secrets
from urllib.parse import urlsplit

from starlette.datastructures import Headers, MutableHeaders
from starlette.middleware.sessions import SessionMiddleware
from starlette.requests import Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send

SESSION_COOKIE_NAME = "rollover_session"
# The key of the server-side session's token in the signed session cookie.
SESSION_TOKEN_KEY = "session"
# Before login: a random value in the session cookie that the token is derived from.
_ANONYMOUS_CSRF_KEY = "csrf_seed"

CSRF_SCOPE_KEY = "csrftoken"
CSRF_FORM_FIELD = "csrftoken"
CSRF_HEADER = "x-csrftoken"
_SAFE_METHODS = {"GET", "HEAD", "OPTIONS", "TRACE"}
_SAME_SITE_FETCHES = {"same-origin", "none"}

API_PREFIX = "/api/"
# FastAPI's interactive docs load their own scripts and styles; they get the plain headers
# but not the pages' strict content security policy.
DOCS_PREFIXES = ("/docs", "/redoc", "/openapi.json")

def csp_nonce(scope: Scope) -> str:
    """The per-response nonce that inline <style> and <script> elements must carry."""
    state = scope.setdefault("state", {})
    if "csp_nonce" not in state:
        state["csp_nonce"] = secrets.token_urlsafe(18)
    return state["csp_nonce"]


def csrf_token(scope: Scope) -> str:
    """The token for a form's hidden field, for the request's session as it is now; empty
    outside the pages (the API renders the report for a key, with no session and no form)."""
    token = scope.get(CSRF_SCOPE_KEY)
    return token() if token is not None else ""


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


def _skip_csrf(scope: Scope) -> bool:
    return scope.get("path", "").startswith(API_PREFIX)


async def _send_csrf_failed(scope: Scope, send: Send) -> None:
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


def _from_another_site(headers: Headers) -> bool:
    """What the browser says about where the request comes from (non-browsers say nothing)."""
    fetch_site = headers.get("sec-fetch-site")
    if fetch_site is not None and fetch_site.lower() not in _SAME_SITE_FETCHES:
        return True
    origin = headers.get("origin")
    if origin is None:
        return False
    # Scheme aside: behind a proxy that ends TLS the service itself is reached over http.
    return origin == "null" or urlsplit(origin).netloc.lower() != headers.get("host", "").lower()


async def _whole_body(receive: Receive) -> bytes:
    # Bounded: HttpRulesMiddleware, outside this one, refuses a body over the limit.
    chunks = []
    while True:
        message = await receive()
        if message["type"] != "http.request":
            break
        chunks.append(message.get("body", b""))
        if not message.get("more_body", False):
            break
    return b"".join(chunks)


def _replaying(body: bytes, receive: Receive) -> Receive:
    sent = False

    async def replay() -> Message:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return replay


class CSRFMiddleware:
    """The CSRF checks of the module docstring. Runs inside SessionMiddleware, whose
    ``scope["session"]`` holds the server-side session's token."""

    def __init__(self, app: ASGIApp, *, secret: str) -> None:
        self.app = app
        self._key = hashlib.sha256(b"rollover-csrf:" + secret.encode()).digest()

    def _token_for(self, session: dict, *, create: bool) -> str | None:
        binding = session.get(SESSION_TOKEN_KEY) or session.get(_ANONYMOUS_CSRF_KEY)
        if not isinstance(binding, str) or not binding:
            if not create:
                return None
            binding = session[_ANONYMOUS_CSRF_KEY] = secrets.token_urlsafe(32)
        return hmac.new(self._key, binding.encode(), hashlib.sha256).hexdigest()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or _skip_csrf(scope):
            await self.app(scope, receive, send)
            return
        session = scope["session"]
        scope[CSRF_SCOPE_KEY] = lambda: self._token_for(session, create=True)
        if scope["method"] in _SAFE_METHODS:
            await self.app(scope, receive, send)
            return
        headers = Headers(scope=scope)
        if _from_another_site(headers):
            await _send_csrf_failed(scope, send)
            return
        body = await _whole_body(receive)
        presented = headers.get(CSRF_HEADER)
        if presented is None:
            form = await Request(scope, _replaying(body, receive)).form()
            try:
                presented = form.get(CSRF_FORM_FIELD)
            finally:
                await form.close()
        expected = self._token_for(session, create=False)
        if not (isinstance(presented, str) and expected and hmac.compare_digest(presented, expected)):
            await _send_csrf_failed(scope, send)
            return
        await self.app(scope, _replaying(body, receive), send)


def add_browser_security(app, *, secret_key: str, cookie_secure: bool, session_lifetime_s: float) -> None:
    """CSRF innermost (it reads the session), then the session cookie, then headers outermost
    (so error pages get them)."""
    app.add_middleware(CSRFMiddleware, secret=secret_key)
    app.add_middleware(
        SessionMiddleware,
        secret_key=secret_key,
        session_cookie=SESSION_COOKIE_NAME,
        max_age=int(session_lifetime_s),
        same_site="lax",
        https_only=cookie_secure,
    )
    app.add_middleware(SecurityHeadersMiddleware)
