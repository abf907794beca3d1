"""Requests generated from the OpenAPI document, valid and invalid, on SQLite and on
PostgreSQL, checked by every Schemathesis check: no 5xx, only the statuses, content types
and headers the document declares, answers that match their schemas, invalid requests
refused, and the error shape on every error.

One check is left out: ``positive_data_acceptance`` (a request the schema allows must not
be a 422). The document states each figure's range, but not how figures must fit together
(the centre of gravity inside the cargo, the deck above the pivots): the physics refuses
those with a 422 naming the fields, as the document says. The bound-walking test
(test_openapi_bounds.py) checks acceptance at every declared bound instead.
"""

from dataclasses import dataclass

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable
from schemathesis import GenerationMode
from schemathesis.checks import CHECKS, load_all_checks

from app.main import create_app

EXAMPLES_PER_MODE = 12
LEFT_OUT = {"positive_data_acceptance"}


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


def _checks() -> list:
    load_all_checks()
    return [check for check in CHECKS.get_all() if check.__name__ not in LEFT_OUT]


@pytest.mark.thorough
def test_generated_requests_get_what_the_document_says(fuzz_target):
    operations = _operations(fuzz_target.app)
    assert len(operations) >= 24
    checks = _checks()
    assert {"status_code_conformance", "response_schema_conformance", "response_headers_conformance",
            "negative_data_rejection", "content_type_conformance"} <= {check.__name__ for check in checks}
    statuses: dict[tuple[str, GenerationMode], set[int]] = {}

    for operation in operations:
        for mode in (GenerationMode.POSITIVE, GenerationMode.NEGATIVE):

            @settings(max_examples=EXAMPLES_PER_MODE, deadline=None, suppress_health_check=list(HealthCheck),
                      database=None)
            @given(case=operation.as_strategy(generation_mode=mode))
            def check(case):
                # A report is rendered for real: the first takes a while.
                response = case.call(headers=dict(fuzz_target.headers), timeout=120)
                statuses.setdefault((operation.label, mode), set()).add(response.status_code)
                case.validate_response(response, checks=checks, headers=dict(fuzz_target.headers))
                if response.status_code >= 400:
                    error = response.json()["error"]
                    assert error["status"] == response.status_code
                    assert set(error) == {"status", "code", "message", "fields"}

            try:
                check()
            except Unsatisfiable:
                # An operation without parameters or body has no invalid request to make.
                assert mode == GenerationMode.NEGATIVE, operation.label

    # The valid requests got past validation and authentication somewhere; only invalid
    # ones (a mangled Authorization among them) were refused as unauthenticated.
    valid = [codes for (_, mode), codes in statuses.items() if mode == GenerationMode.POSITIVE]
    assert any(code < 300 for codes in valid for code in codes), statuses
    assert 401 not in set().union(*valid), statuses
