"""Issue 25 row 7: a database DataError that slips past the checks is a 422, not a 500."""

from __future__ import annotations

from fastapi.testclient import TestClient
from sqlalchemy import text
from sqlalchemy.exc import DataError

from app.api.deps import SessionDep
from app.db import CommittingRoute


def test_a_value_the_database_refuses_is_a_422(settings):
    from app.main import create_app

    app = create_app(settings)

    def out_of_range(session: SessionDep):
        if session.get_bind().dialect.name == "postgresql":
            # PostgreSQL refuses a 40-bit number as INTEGER: a DataError from the driver.
            session.execute(text("SELECT CAST(:n AS INTEGER)"), {"n": 2**40})
        else:
            # SQLite stores what it is given; the driver's error is raised as it would be.
            raise DataError("SELECT ...", {}, ValueError("integer out of range"))
        return {"stored": True}

    app.router.add_api_route("/api/v1/test-data-error", out_of_range, methods=["POST"], route_class_override=CommittingRoute)
    with TestClient(app, raise_server_exceptions=False) as client:
        response = client.post("/api/v1/test-data-error")
    assert response.status_code == 422, response.text
    assert response.json()["error"]["code"] == "validation_error"
