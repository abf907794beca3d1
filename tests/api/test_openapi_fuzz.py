"""Requests generated from the OpenAPI document, on SQLite and on PostgreSQL: none may fail
with a 5xx, and every error answer has the one error shape."""

from dataclasses import dataclass

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings

from app.main import create_app


@dataclass
class FuzzTarget:
    app: object
    headers: dict


@pytest.fixture
def fuzz_target(database_url, settings_for, new_api_key) -> FuzzTarget:
    app = create_app(settings_for(database_url))
    return FuzzTarget(app=app, headers=new_api_key(app, "fuzz", "admin"))


def _operations(app) -> list:
    schema = schemathesis.openapi.from_asgi("/openapi.json", app).include(path_regex="^/api/v1/")
    return [result.ok() for result in schema.get_all_operations()]


def test_generated_requests_never_fail_with_a_server_error(fuzz_target):
    operations = _operations(fuzz_target.app)
    assert len(operations) >= 14
    statuses: dict[str, set[int]] = {}

    for operation in operations:

        @settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck), database=None)
        @given(case=operation.as_strategy())
        def check(case):
            response = case.call(headers=dict(fuzz_target.headers))
            statuses.setdefault(operation.label, set()).add(response.status_code)
            assert response.status_code < 500, (operation.label, response.text)
            if response.status_code >= 400:
                error = response.json()["error"]
                assert error["status"] == response.status_code
                assert set(error) == {"status", "code", "message", "fields"}

        check()

    # The generated requests got past validation and authentication somewhere.
    assert any(code < 300 for codes in statuses.values() for code in codes), statuses
    assert 401 not in set().union(*statuses.values()), statuses
