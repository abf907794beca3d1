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

from anyio import CapacityLimiter
from anyio.lowlevel import RunVar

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
    """A JSON API route: it commits like any :class:`CommittingRoute`, and runs in the API lane."""

    thread_limiter = staticmethod(api_lane)
