"""How JSON API requests are run: in a thread lane of their own, a few at a time.

An API request is short and spends its time in Python (validation, the physics, the
ORM). CPython runs one thread at a time, so running more of them at once gains nothing
and costs a lot: each database call hands the interpreter lock to another thread and
waits to get it back. With 40 threads an assessment took about a third more CPU than
with one. The lane (``ROLLOVER_API_THREADS``, default 1) bounds how many run at once;
the others wait their turn on the event loop, without competing for the lock.

The pages, whose reports and pictures take much longer, keep the default thread pool,
and so does the health check, which must answer while the lane is busy.
"""

from __future__ import annotations

import hashlib

from anyio import CapacityLimiter
from anyio.lowlevel import RunVar
from starlette.requests import Request
from starlette.responses import Response

from app.db import CommittingRoute

# One lane per event loop, as anyio keeps its default thread pool.
_api_lane: RunVar[CapacityLimiter] = RunVar("rollover_api_lane")


def api_lane() -> CapacityLimiter:
    """The running event loop's lane for API requests."""
    try:
        return _api_lane.get()
    except LookupError:
        # The size of ROLLOVER_API_THREADS' default; the app's lifespan sets the configured one.
        lane = CapacityLimiter(1)
        _api_lane.set(lane)
        return lane


class ApiRoute(CommittingRoute):
    """A JSON API route: it commits like any :class:`CommittingRoute`, and runs in the API lane.
    A GET's answer has an ``ETag``, and is a 304 when ``If-None-Match`` names it."""

    thread_limiter = staticmethod(api_lane)

    def get_route_handler(self):
        handler = super().get_route_handler()
        if "GET" not in self.methods:
            return handler

        async def with_etag(request: Request) -> Response:
            response = await handler(request)
            return not_modified_or(request, response)

        return with_etag


def etag_of(content: bytes) -> str:
    """A weak tag: the answer may be sent gzipped, which keeps its meaning but not its bytes."""
    return f'W/"{hashlib.blake2b(content, digest_size=16).hexdigest()}"'


def matches(request: Request, etag: str) -> bool:
    """Whether the request's If-None-Match names ``etag`` (weak comparison, RFC 9110 §13.1.2)."""
    header = request.headers.get("if-none-match")
    if header is None:
        return False
    if header.strip() == "*":
        return True
    bare = etag.removeprefix("W/")
    return any(tag.strip().removeprefix("W/") == bare for tag in header.split(","))


def not_modified_or(request: Request, response: Response) -> Response:
    """A GET's 200 answer with its ETag, or 304 when the client has it already."""
    if response.status_code != 200:
        return response
    etag = response.headers.get("etag")
    if etag is None:
        etag = etag_of(bytes(response.body))
        response.headers["ETag"] = etag
    if not matches(request, etag):
        return response
    kept = {name: value for name, value in response.headers.items()
            if name.lower() in ("etag", "cache-control", "x-request-id", "vary")}
    return Response(status_code=304, headers=kept)
