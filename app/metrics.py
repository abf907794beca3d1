"""Prometheus metrics of the service, and GET /metrics.

With several worker processes every process writes its samples to files in
``PROMETHEUS_MULTIPROC_DIR`` (prometheus-client's multiprocess mode), and /metrics, in
whichever worker answers, adds them up. ``rollover serve`` sets that directory up before
any worker starts; it must be set before prometheus_client is imported, which is why this
module is imported late by the command line. Without it (tests, a single process under
another server) the process' own registry is served.

Protection (``ROLLOVER_METRICS_TOKEN``): without a token only loopback clients are
answered, and only while no proxy is configured (``ROLLOVER_TRUSTED_PROXIES``); with one,
only requests that send it as a Bearer token, from anywhere.
"""

from __future__ import annotations

import functools
import hmac
import ipaddress
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import ParamSpec, TypeVar

from prometheus_client import (
    CONTENT_TYPE_LATEST,
    REGISTRY,
    CollectorRegistry,
    Counter,
    Histogram,
    generate_latest,
)
from prometheus_client.multiprocess import MultiProcessCollector
from sqlalchemy import Engine, event
from sqlalchemy.orm import Session
from starlette.requests import Request
from starlette.responses import Response

from app.errors import error_response

P = ParamSpec("P")
R = TypeVar("R")

MULTIPROCESS_DIRECTORY_VARIABLE = "PROMETHEUS_MULTIPROC_DIR"

HTTP_REQUESTS = Counter(
    "rollover_http_requests",
    "HTTP requests answered, by route template, method and status",
    ["route", "method", "status"],
)
HTTP_LATENCY = Histogram(
    "rollover_http_request_duration_seconds",
    "Time from receiving a request to the end of its answer [s]",
    ["route", "method"],
    buckets=(0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0),
)
ASSESSMENT_EVENTS = Counter(
    "rollover_assessments",
    "Assessments created, approved and rejected (committed), by category",
    ["event", "category"],
)
PHYSICS_TIME = Histogram(
    "rollover_physics_duration_seconds",
    "Time in the physics core for one assessment of one trailer [s]",
    buckets=(0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.05, 0.1),
)
PDF_RENDER_TIME = Histogram(
    "rollover_pdf_render_duration_seconds",
    "Time to render one PDF report [s]",
    buckets=(0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0),
)
DATABASE_ERRORS = Counter(
    "rollover_database_errors",
    "Errors raised by the database driver, by kind",
    ["kind"],
)
THROTTLED_LOGINS = Counter("rollover_throttled_logins", "Login attempts refused by the login throttle")
WEBHOOK_ATTEMPTS = Counter(
    "rollover_webhook_attempts",
    "Webhook delivery attempts, by outcome",
    ["outcome"],
)

_PENDING_ASSESSMENT_EVENTS = "rollover_metrics_assessment_events"


def record_throttled_login() -> None:
    """Count one login attempt that the throttle refused."""
    THROTTLED_LOGINS.inc()


def record_request(route: str, method: str, status: int, duration_s: float) -> None:
    HTTP_REQUESTS.labels(route=route, method=method, status=str(status)).inc()
    HTTP_LATENCY.labels(route=route, method=method).observe(duration_s)


def record_webhook_attempt(outcome: str) -> None:
    WEBHOOK_ATTEMPTS.labels(outcome=outcome).inc()


def timed_physics(function: Callable[P, R]) -> Callable[P, R]:
    """``function``, with the time of each call observed in the physics histogram."""

    @functools.wraps(function)
    def timed(*args: P.args, **kwargs: P.kwargs) -> R:
        started = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            PHYSICS_TIME.observe(time.perf_counter() - started)

    return timed


@contextmanager
def pdf_render_timer() -> Iterator[None]:
    started = time.perf_counter()
    try:
        yield
    finally:
        PDF_RENDER_TIME.observe(time.perf_counter() - started)


def count_assessment_event_on_commit(session: Session, event_name: str, category: str) -> None:
    """Count an assessment event once its transaction commits; a rollback forgets it."""
    session.info.setdefault(_PENDING_ASSESSMENT_EVENTS, []).append((event_name, category))


@event.listens_for(Session, "after_commit")
def _count_committed_assessment_events(session: Session) -> None:
    for event_name, category in session.info.pop(_PENDING_ASSESSMENT_EVENTS, ()):
        ASSESSMENT_EVENTS.labels(event=event_name, category=category).inc()


@event.listens_for(Session, "after_rollback")
def _forget_rolled_back_assessment_events(session: Session) -> None:
    session.info.pop(_PENDING_ASSESSMENT_EVENTS, None)


def count_database_errors(engine: Engine) -> None:
    """Count every error the driver raises on this engine (lost connections, lock timeouts,
    constraint violations), by the driver's exception class."""

    @event.listens_for(engine, "handle_error")
    def _count(context) -> None:
        DATABASE_ERRORS.labels(kind=type(context.original_exception).__name__).inc()


def _registry() -> CollectorRegistry:
    if os.environ.get(MULTIPROCESS_DIRECTORY_VARIABLE):
        registry = CollectorRegistry()
        MultiProcessCollector(registry)
        return registry
    return REGISTRY


def _is_loopback(host: str | None) -> bool:
    try:
        return host is not None and ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def metrics_allowed(request: Request, token: str | None) -> bool:
    if token is None:
        # Through a proxy the peer is the proxy, often on this machine: loopback says nothing.
        if getattr(request.state, "via_proxy", False) or request.app.state.settings.proxies:
            return False
        return _is_loopback(request.client.host if request.client else None)
    scheme, _, presented = request.headers.get("authorization", "").partition(" ")
    return scheme.lower() == "bearer" and hmac.compare_digest(presented.strip().encode(), token.encode())


async def metrics_endpoint(request: Request) -> Response:
    token = request.app.state.settings.metrics_token
    if not metrics_allowed(request, token):
        if token is None:
            return error_response(403, "metrics are served to loopback clients only when no proxy is "
                                       "configured; set ROLLOVER_METRICS_TOKEN")
        return error_response(401, "send the metrics token as 'Authorization: Bearer <token>'",
                              headers={"WWW-Authenticate": "Bearer"})
    return Response(generate_latest(_registry()), media_type=CONTENT_TYPE_LATEST)
