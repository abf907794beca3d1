from fastapi import APIRouter, Response
from sqlalchemy import text
from sqlalchemy.orm import Session
from sqlalchemy.exc import SQLAlchemyError

from app.api.contract import errors
from app.api.deps import SessionDep
from app.db import CommittingRoute
from app.schemas import HealthOut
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
