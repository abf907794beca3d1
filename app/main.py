"""The FastAPI application: JSON API, error handling, and the HTML pages."""

from __future__ import annotations

import logging
from contextlib import asynccontextmanager

from anyio import to_thread
from fastapi import Depends, FastAPI
from fastapi_offline import FastAPIOffline
from starlette.middleware.gzip import GZipMiddleware

from app.api import api_router
from app.api import health
from app.api import webhooks as webhook_routes
from app.api.contract import operation_id
from app.api.routing import api_lane
from app.openapi import install_openapi
from app.db import create_db_engine, create_session_factory
from app.errors import install_error_handlers
from app.http_rules import HttpRulesMiddleware
from app.reports import RenderGate
from app.metrics import count_database_errors, metrics_endpoint
from app.proxies import ForwardedClientMiddleware
from app.observability import RequestObservation, note_route
from app.server import tune_allocator
from app.services.assessments import software_version
from app.services.auth import VerifiedKeyCache
from app.settings import Settings, get_settings
from app.warm_up import WarmUp
from rollover_core.simulation.towing import set_branch_threads

logger = logging.getLogger(__name__)

DESCRIPTION = """
Rollover assessment for ro-ro rolltrailers carrying high-and-heavy cargo: a trailer type
and a cargo give a category (safe / critical / unsafe) with its margins, from the 3D
analytic bump model.

Authenticate with `Authorization: Bearer <API key>`. Errors have one shape:
`{"error": {"status", "code", "message", "fields": [{"field", "reason"}]}}`.

In the repository: `docs/design.md` (users, records, categories, decision rules and a
glossary of every term), `docs/model.md` (the physics, with the thesis' equation numbers),
`docs/integrators.md` (errors, idempotency, pagination, waiting for a decision), and the
README's walkthrough of every endpoint.
"""


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or get_settings()
    # Here, because every worker process builds its own app.
    tune_allocator(settings)
    set_branch_threads(settings.towing_thread_count)
    engine = create_db_engine(settings.database_url, sqlite_busy_timeout_ms=settings.sqlite_busy_timeout_ms)
    count_database_errors(engine)

    @asynccontextmanager
    async def lifespan(_app: FastAPI):
        to_thread.current_default_thread_limiter().total_tokens = settings.worker_threads
        api_lane().total_tokens = settings.api_threads
        if settings.warm_up:
            _app.state.warm_up.start()
        else:
            _app.state.warm_up.skip()
        yield
        engine.dispose()

    # Swagger UI (/docs) and ReDoc (/redoc) from the scripts packaged with fastapi-offline,
    # not from a CDN: a site's network often has no way out.
    app = FastAPIOffline(
        title="Rollover assessment",
        version=software_version(),
        description=DESCRIPTION,
        lifespan=lifespan,
        dependencies=[Depends(note_route)],
        generate_unique_id_function=operation_id,
    )
    app.state.settings = settings
    app.state.engine = engine
    app.state.session_factory = create_session_factory(engine)
    app.state.verified_api_keys = VerifiedKeyCache(ttl_s=settings.api_key_cache_seconds)
    app.state.warm_up = WarmUp()
    app.state.pdf_renders = RenderGate(concurrent=settings.pdf_renders, queued=settings.pdf_render_queue)

    install_error_handlers(app)
    app.include_router(api_router)
    webhook_routes.describe_events(app)
    app.include_router(health.root_router)
    install_openapi(app)

    from app.pages import install as install_pages

    install_pages(app)
    app.add_api_route("/metrics", metrics_endpoint, include_in_schema=False)
    # Answers over 1 KB are sent gzipped to clients that accept it (an assessment with its
    # towing is about 23 KB of JSON). At zlib's fastest level: an assessment's answer comes
    # out 6 % larger than at the default level 9, in a third of the time.
    app.add_middleware(GZipMiddleware, minimum_size=1024, compresslevel=1)
    # A body is refused before any other middleware (CSRF reads forms) reads it.
    app.add_middleware(HttpRulesMiddleware, max_body_bytes=settings.max_body_bytes)
    # Outermost, so that its duration and status cover everything, refusals and error pages included.
    app.add_middleware(RequestObservation)
    # Before everything else, so that every part of the app sees the same client.
    app.add_middleware(ForwardedClientMiddleware, proxies=settings.proxies)
    if settings.uses_development_secret:
        logger.warning(
            "ROLLOVER_SECRET_KEY is the development value: anyone can forge a session with it. "
            "Serve only on this machine; set a private random value before serving anyone else."
        )
    return app


def __getattr__(name: str):
    # ``app`` is built on first use (``uvicorn app.main:app``), not on import, so that
    # importing create_app reads no settings and opens no database.
    if name == "app":
        application = create_app()
        globals()["app"] = application
        return application
    raise AttributeError(name)
