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
from fastapi import params
from fastapi.dependencies.utils import get_flat_params
from starlette.requests import Request
from starlette.responses import Response

from app.db import CommittingRoute
from app.services.errors import FieldProblem, InvalidInput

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


class ContractRoute(CommittingRoute):
    """A route of the API's contract, in the default thread pool (the health check, the
    reports): it commits like any :class:`CommittingRoute`. An unknown query parameter is a
    422. A GET's answer has an ``ETag``, and is a 304 when ``If-None-Match`` names it."""

    def get_route_handler(self):
        handler = super().get_route_handler()
        known = {parameter.alias for parameter in get_flat_params(self.dependant)
                 if isinstance(parameter.field_info, params.Query)}
        reading = "GET" in self.methods

        async def checked(request: Request) -> Response:
            # An unknown query parameter is most likely a misspelt one ("categroy"): it would
            # otherwise be ignored silently, and the answer not what was asked for.
            unknown = sorted(set(request.query_params) - known)
            if unknown:
                raise InvalidInput([FieldProblem(f"query.{name}", "is not a known parameter") for name in unknown])
            response = await handler(request)
            return not_modified_or(request, response) if reading else response

        return checked


class ApiRoute(ContractRoute):
    """A JSON API route, run in the API lane."""

    thread_limiter = staticmethod(api_lane)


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
