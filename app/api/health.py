from fastapi import APIRouter, Request, Response
from sqlalchemy import text
from sqlalchemy.orm import Session
from sqlalchemy.exc import SQLAlchemyError

from app.api.contract import errors
from app.api.deps import SessionDep
from app.db import CommittingRoute
from app.schemas import HealthOut, ReadyOut
from app.services.assessments import software_version

router = APIRouter(tags=["health"], route_class=CommittingRoute)
# The same check at the server's root, where load balancers look for it.
root_router = APIRouter(tags=["health"], route_class=CommittingRoute)

# No API key, no parameters: only the database's state changes the answer.
_ANSWERS = errors() | {503: {"model": HealthOut, "description": "The database is unreachable (`degraded`)"}}
SUMMARY = "Database reachability and version (no API key)"


def check_health(session: Session, response: Response) -> HealthOut:
    try:
        session.execute(text("SELECT 1"))
        database = "ok"
    except SQLAlchemyError:
        database = "unreachable"
        response.status_code = 503
    return HealthOut(
        status="ok" if database == "ok" else "degraded", database=database, version=software_version()
    )


@router.get("/healthz", response_model=HealthOut, summary=SUMMARY, responses=_ANSWERS)
def get_health(session: SessionDep, response: Response) -> HealthOut:
    return check_health(session, response)


@root_router.get("/healthz", response_model=HealthOut, summary=SUMMARY, responses=_ANSWERS)
def get_server_health(session: SessionDep, response: Response) -> HealthOut:
    return check_health(session, response)


@root_router.get(
    "/readyz", response_model=ReadyOut, summary="Ready for work: warmed up, database reachable (no API key)",
    responses=errors() | {503: {"model": ReadyOut, "description": "Still warming up, or the database is unreachable"}},
)
def get_readiness(session: SessionDep, request: Request, response: Response) -> ReadyOut:
    """503 until this server process has run the integrator once (ROLLOVER_WARM_UP), so
    that a load balancer sends it no towing request that would wait for the compiler;
    /healthz says only whether the process is alive."""
    health = check_health(session, response)
    warmed = request.app.state.warm_up.done
    if not warmed:
        response.status_code = 503
    status = "degraded" if health.database != "ok" else "ready" if warmed else "warming"
    return ReadyOut(status=status, database=health.database, version=health.version)
