"""HTTP rules for every route, pages and API alike, applied before any route code runs:

- a body larger than ``ROLLOVER_MAX_BODY_BYTES`` gets 413, whether its size is declared
  (``Content-Length``) or not (chunked): an undeclared body is read up to the limit and no
  further. The rest of a refused body is read and thrown away, up to
  :data:`DISCARDED_BODY_BYTES`, before the answer: a client that writes its whole body
  before it reads would otherwise have its connection reset and never see the 413;
- a body of the wrong type gets 415: JSON for the API, a form for the pages;
- HEAD is answered on every GET route, as GET without the body;
- a 405 lists every method the path allows (``allowed_methods``).
"""

from __future__ import annotations

import json

from starlette.routing import Match
from starlette.types import ASGIApp, Message, Receive, Scope, Send

API_PREFIX = "/api/"
JSON_TYPES = ("application/json",)
FORM_TYPES = ("application/x-www-form-urlencoded", "multipart/form-data")
_METHODS_WITH_BODY = {"POST", "PUT", "PATCH"}
DISCARDED_BODY_BYTES = 64 * 1024 * 1024
"""How much of a refused body is read (and dropped) so that the client can read the refusal;
a larger one has its connection closed unread [bytes]."""


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", []):
        if key == name:
            return value.decode("latin-1")
    return None


def _media_type(content_type: str | None) -> str:
    return (content_type or "").split(";", 1)[0].strip().lower()


async def _refuse(scope: Scope, send: Send, status: int, message: str, code: str) -> None:
    """The API's one error shape for /api/ paths, a short page for the others."""
    if scope.get("path", "").startswith(API_PREFIX):
        body = json.dumps(
            {"error": {"status": status, "code": code, "message": message, "fields": []}}
        ).encode()
        content_type = b"application/json"
    else:
        body = (
            "<!doctype html><html lang=en><meta charset=utf-8>"
            f"<title>{status}</title><h1>The request was refused</h1><p>{message}</p>"
        ).encode()
        content_type = b"text/html; charset=utf-8"
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", content_type),
                (b"content-length", str(len(body)).encode()),
                (b"connection", b"close"),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})


class _BodyTooLarge(Exception):
    def __init__(self, more_body: bool) -> None:
        super().__init__()
        self.more_body = more_body


async def _discard_body(scope: Scope, receive: Receive, declared_bytes: int | None = None) -> None:
    """Read the rest of a refused body and drop it, up to :data:`DISCARDED_BODY_BYTES`.

    Not when the client waits for ``100 Continue`` before it sends the body (it reads the
    refusal first), nor when the declared size is beyond the bound."""
    if "100-continue" in (_header(scope, b"expect") or "").lower():
        return
    if declared_bytes is not None and declared_bytes > DISCARDED_BODY_BYTES:
        return
    discarded = 0
    while discarded <= DISCARDED_BODY_BYTES:
        message = await receive()
        if message["type"] != "http.request":
            return
        discarded += len(message.get("body", b""))
        if not message.get("more_body", False):
            return


async def _read_at_most(receive: Receive, max_bytes: int) -> tuple[bytes, list[Message]]:
    """The whole body of a request that did not declare its size, refusing more than max_bytes."""
    chunks, size = [], 0
    while True:
        message = await receive()
        if message["type"] != "http.request":
            return b"".join(chunks), [message]
        chunk = message.get("body", b"")
        size += len(chunk)
        if size > max_bytes:
            raise _BodyTooLarge(more_body=message.get("more_body", False))
        chunks.append(chunk)
        if not message.get("more_body", False):
            return b"".join(chunks), []


class HttpRulesMiddleware:
    def __init__(self, app: ASGIApp, *, max_body_bytes: int) -> None:
        self.app = app
        self.max_body_bytes = max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        method = scope["method"]
        declared = _header(scope, b"content-length")
        chunked = declared is None and "chunked" in (_header(scope, b"transfer-encoding") or "").lower()
        if declared is not None:
            if not declared.isdigit():
                await _refuse(scope, send, 400, "the Content-Length header is not a number", "bad_request")
                return
            if int(declared) > self.max_body_bytes:
                await _discard_body(scope, receive, int(declared))
                await _refuse(scope, send, 413, self._too_large_message(), "payload_too_large")
                return
        has_body = chunked or (declared is not None and int(declared) > 0)
        if has_body and method in _METHODS_WITH_BODY:
            refusal = self._wrong_media_type(scope)
            if refusal:
                await _refuse(scope, send, 415, refusal, "unsupported_media_type")
                return
        if chunked:
            try:
                body, pending = await _read_at_most(receive, self.max_body_bytes)
            except _BodyTooLarge as too_large:
                if too_large.more_body:
                    await _discard_body(scope, receive)
                await _refuse(scope, send, 413, self._too_large_message(), "payload_too_large")
                return
            receive = _replay(body, pending, receive)
        if method == "HEAD":
            await self.app({**scope, "method": "GET"}, receive, _without_body(send))
            return
        await self.app(scope, receive, send)

    def _too_large_message(self) -> str:
        return f"the request body is larger than the limit of {self.max_body_bytes} bytes"

    @staticmethod
    def _wrong_media_type(scope: Scope) -> str | None:
        media_type = _media_type(_header(scope, b"content-type"))
        if scope.get("path", "").startswith(API_PREFIX):
            if media_type in JSON_TYPES or media_type.endswith("+json"):
                return None
            return f"send the body as application/json, not {media_type or 'without a Content-Type'}"
        if media_type in FORM_TYPES:
            return None
        return f"send the form as application/x-www-form-urlencoded or multipart/form-data, not {media_type or 'without a Content-Type'}"


def _replay(body: bytes, pending: list[Message], receive: Receive) -> Receive:
    messages = [{"type": "http.request", "body": body, "more_body": False}, *pending]

    async def replayed() -> Message:
        if messages:
            return messages.pop(0)
        return await receive()

    return replayed


def _without_body(send: Send) -> Send:
    """A GET answer sent as a HEAD answer: the same status and headers, no body."""

    async def send_head(message: Message) -> None:
        if message["type"] == "http.response.body":
            if message.get("more_body", False):
                return
            message = {"type": "http.response.body", "body": b"", "more_body": False}
        await send(message)

    return send_head


_CANDIDATE_METHODS = ("GET", "POST", "PUT", "PATCH", "DELETE")


def allowed_methods(app, scope: Scope) -> list[str]:
    """Every method some route accepts for this scope's path (HEAD wherever GET is)."""
    methods = [
        method
        for method in _CANDIDATE_METHODS
        if any(route.matches({**scope, "method": method})[0] == Match.FULL for route in app.router.routes)
    ]
    if "GET" in methods:
        methods.insert(1, "HEAD")
    return methods
