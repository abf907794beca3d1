from fastapi import APIRouter, Response
from sqlalchemy import text
from sqlalchemy.orm import Session
from sqlalchemy.exc import SQLAlchemyError

from app.api.deps import SessionDep
from app.db import CommittingRoute
from app.schemas import HealthOut
from app.services.assessments import software_version

router = APIRouter(tags=["health"], route_class=CommittingRoute)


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


@router.get("/healthz", response_model=HealthOut, summary="Database reachability and version")
def healthz(session: SessionDep, response: Response) -> HealthOut:
    return check_health(session, response)
