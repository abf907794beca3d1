"""Every route that uses the request's session commits it in the thread it ran in."""

from fastapi.routing import APIRoute

from app.db import CommittingRoute, get_session
from app.main import create_app
from tests.conftest import make_settings


def _api_routes(routes):
    for route in routes:
        if hasattr(route, "original_router"):  # an included router
            yield from _api_routes(route.original_router.routes)
        elif isinstance(route, APIRoute):
            yield route


def _uses_session(dependant) -> bool:
    return dependant.call is get_session or any(_uses_session(d) for d in dependant.dependencies)


def test_every_route_with_a_session_commits_in_its_endpoint_thread(sqlite_database_url):
    app = create_app(make_settings(sqlite_database_url))
    routes = [route for route in _api_routes(app.router.routes) if _uses_session(route.dependant)]
    paths = {route.path for route in routes}
    # Paths inside an included router lack its prefix: "/assessments" is also POST /api/v1/assessments.
    assert {"/assessments", "/healthz", "/login", "/assessments/new", "/evaluate/trailer-options"} <= paths
    assert [route.path for route in routes if not isinstance(route, CommittingRoute)] == []


def _app_with_probe_routes(database_url):
    from fastapi import APIRouter

    from app.api.deps import SessionDep
    from app.db import insert_record
    from app.models import AuditEvent

    app = create_app(make_settings(database_url))
    router = APIRouter(route_class=CommittingRoute)

    # Under /api/v1, which the CSRF check of the pages leaves to its API keys.
    @router.post("/api/v1/probe/{outcome}")
    def probe(outcome: str, session: SessionDep) -> dict:
        insert_record(session, AuditEvent(action=f"probe.{outcome}", entity="probe", entity_id="1", actor="test"))
        if outcome == "fails":
            raise RuntimeError("the endpoint failed after writing")
        return {"stored": outcome}

    app.include_router(router)
    return app


def test_the_endpoint_commits_its_writes_and_a_failing_one_commits_nothing(sqlite_database_url):
    from fastapi.testclient import TestClient
    from sqlalchemy import select

    from app.models import AuditEvent

    app = _app_with_probe_routes(sqlite_database_url)
    with TestClient(app, raise_server_exceptions=False) as client:
        assert client.post("/api/v1/probe/succeeds").status_code == 200
        assert client.post("/api/v1/probe/fails").status_code == 500
        with app.state.session_factory() as session:
            actions = session.scalars(select(AuditEvent.action).where(AuditEvent.entity == "probe")).all()
    assert actions == ["probe.succeeds"]


def test_api_routes_run_in_the_api_lane_and_the_health_check_does_not(sqlite_database_url):
    from app.api.routing import ApiRoute

    app = create_app(make_settings(sqlite_database_url))
    routes = list(_api_routes(app.router.routes))
    api_paths = {route.path for route in routes if isinstance(route, ApiRoute)}
    assert {"/assessments", "/assessments/{assessment_id}/approve", "/cargo", "/trailer-types",
            "/evaluate", "/evaluate/trailer-options"} <= api_paths
    assert "/healthz" not in api_paths and "/login" not in api_paths


def _max_concurrency_in_api_lane(database_url, api_threads, requests=6):
    import threading
    import time
    from concurrent.futures import ThreadPoolExecutor

    import anyio
    import httpx
    from fastapi import APIRouter

    from app.api.deps import SessionDep
    from app.api.routing import ApiRoute

    app = create_app(make_settings(database_url, api_threads=api_threads))
    router = APIRouter(route_class=ApiRoute)
    running, most, loop_threads, endpoint_threads = [0], [0], set(), set()
    lock = threading.Lock()

    @router.get("/lane-probe")
    def lane_probe(session: SessionDep) -> dict:
        endpoint_threads.add(threading.get_ident())
        with lock:
            running[0] += 1
            most[0] = max(most[0], running[0])
        time.sleep(0.05)
        with lock:
            running[0] -= 1
        return {"ok": True}

    app.include_router(router)

    async def main():
        loop_threads.add(threading.get_ident())
        async with app.router.lifespan_context(app):
            transport = httpx.ASGITransport(app=app)
            async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
                statuses = []

                async def call():
                    statuses.append((await client.get("/lane-probe")).status_code)

                async with anyio.create_task_group() as group:
                    for _ in range(requests):
                        group.start_soon(call)
        assert statuses == [200] * requests

    # A thread of its own: the browser tests' client may leave an event loop in this one.
    with ThreadPoolExecutor(1) as runner:
        runner.submit(anyio.run, main).result()
    assert not endpoint_threads & loop_threads  # the endpoint runs in a worker thread
    return most[0]


def test_the_api_lane_runs_as_many_requests_at_once_as_configured(sqlite_database_url):
    assert _max_concurrency_in_api_lane(sqlite_database_url, api_threads=1) == 1
    assert _max_concurrency_in_api_lane(sqlite_database_url, api_threads=3) == 3
