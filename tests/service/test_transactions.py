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

    @router.post("/probe/{outcome}")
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
        assert client.post("/probe/succeeds").status_code == 200
        assert client.post("/probe/fails").status_code == 500
        with app.state.session_factory() as session:
            actions = session.scalars(select(AuditEvent.action).where(AuditEvent.entity == "probe")).all()
    assert actions == ["probe.succeeds"]
