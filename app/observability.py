"""One log event and one set of metrics per HTTP request, with a request id.

The id is the client's ``X-Request-ID`` when it sends a usable one (up to 128 letters,
digits and ``-_.:``), else a new one; it is returned in the response's ``X-Request-ID`` and
is on every log record written while the request is handled. The actor is whoever the
request authenticated as (``api-key:NAME`` or ``user:NAME``), recorded by the
authentication dependencies in ``request.state.actor``.
"""

from __future__ import annotations

import logging
import re
import time
import uuid

from starlette.datastructures import MutableHeaders
from starlette.requests import Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import metrics
from app.logs import REQUEST_LOGGER, current_request_id

REQUEST_ID_HEADER = "X-Request-ID"
_USABLE_REQUEST_ID = re.compile(r"[A-Za-z0-9._:\-]{1,128}")
# Requests no route matched are counted under one label, so that scanners probing random
# paths cannot create a time series per path.
UNMATCHED_ROUTE = "(unmatched)"

request_logger = logging.getLogger(REQUEST_LOGGER)


def request_id_from(headers: list[tuple[bytes, bytes]]) -> str:
    for name, value in headers:
        if name == b"x-request-id":
            candidate = value.decode("latin-1")
            if _USABLE_REQUEST_ID.fullmatch(candidate):
                return candidate
            break
    return uuid.uuid4().hex


def set_actor(request: Request, label: str) -> None:
    """Note who the request is acting as, for its log event."""
    request.state.actor = label


def route_template(path: str, path_params: dict[str, object]) -> str:
    """The matched route's template, e.g. ``/api/v1/assessments/{assessment_id}``.

    Rebuilt from the path and its parameters: the route object the router matched knows
    its path only relative to the router it was included from.
    """
    names = {str(value): name for name, value in path_params.items()}
    return "/".join(f"{{{names[segment]}}}" if segment in names else segment for segment in path.split("/"))


async def note_route(request: Request) -> None:
    """An app-wide dependency that records the matched route's template for the middleware.

    The middlewares between it and the router pass copies of the scope along, so what the
    router puts in the scope never reaches the outermost one; the request's state is one
    dictionary shared by all the copies.
    """
    request.state.route = route_template(request.url.path, request.path_params)


class RequestObservation:
    """Outermost middleware: times the request, logs it once and counts it."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = time.perf_counter()
        request_id = request_id_from(scope.get("headers", []))
        token = current_request_id.set(request_id)
        status = 500
        # Shared with every copy of the scope further in (see note_route).
        state = scope.setdefault("state", {})

        async def send_with_request_id(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
                MutableHeaders(scope=message)[REQUEST_ID_HEADER] = request_id
            await send(message)

        try:
            await self.app(scope, receive, send_with_request_id)
        finally:
            duration_s = time.perf_counter() - started
            route = state.get("route") or UNMATCHED_ROUTE
            metrics.record_request(route, scope["method"], status, duration_s)
            request_logger.info(
                "%s %s %d", scope["method"], scope.get("path", ""), status,
                extra={
                    "request_id": request_id,
                    "actor": state.get("actor"),
                    "method": scope["method"],
                    "route": route,
                    "path": scope.get("path", ""),
                    "status": status,
                    "duration_ms": round(duration_s * 1000, 3),
                },
            )
            current_request_id.reset(token)
