"""HTTP details for every route (issue 13, items 6 and 9), on SQLite and PostgreSQL: body size
limit, content types, HEAD, 405 with Allow, and the error answers in the OpenAPI document."""

import json
import re

import pytest

from .helpers import assert_error, assessment_body

ONE_MIB = 1024 * 1024


def _chunks(total: int, size: int = 64 * 1024):
    sent = 0
    while sent < total:
        yield b" " * min(size, total - sent)
        sent += size


@pytest.mark.parametrize("path", ["/api/v1/assessments", "/login", "/assessments/new", "/pages-api/preview"])
def test_a_body_over_1_mib_is_413_whether_declared_or_chunked(client, booking, path):
    headers = {**booking, "Content-Type": "application/json" if path.startswith("/api/") else
               "application/x-www-form-urlencoded"}
    declared = client.post(path, content=b" " * (ONE_MIB + 1), headers=headers)
    chunked = client.post(path, content=_chunks(ONE_MIB + 1), headers=headers)
    for response in (declared, chunked):
        assert response.status_code == 413, response.text
        if path.startswith("/api/"):
            assert_error(response, 413, "payload_too_large")


def test_a_chunked_body_within_the_limit_is_read_as_usual(client, booking):
    body = json.dumps(assessment_body()).encode()
    response = client.post("/api/v1/assessments", content=iter([body[:100], body[100:]]),
                           headers={**booking, "Content-Type": "application/json"})
    assert response.status_code == 201, response.text


def test_the_body_limit_is_configurable(settings_for, database_url, new_api_key):
    from fastapi.testclient import TestClient

    from app.main import create_app

    app = create_app(settings_for(database_url, max_body_bytes=2048))
    headers = {**new_api_key(app, "small", "booking"), "Content-Type": "application/json"}
    with TestClient(app) as small:
        assert small.post("/api/v1/assessments", content=b" " * 2049, headers=headers).status_code == 413
        assert small.post("/api/v1/assessments", json=assessment_body(), headers=headers).status_code == 201


def test_a_wrong_content_type_is_415(client, booking):
    for content_type in ("text/plain", "application/x-www-form-urlencoded", None):
        headers = dict(booking)
        if content_type:
            headers["Content-Type"] = content_type
        response = client.post("/api/v1/assessments", content=b'{"trailer_type_id": 2}', headers=headers)
        assert_error(response, 415, "unsupported_media_type")
    response = client.post("/login", content=b'{"username": "x"}', headers={"Content-Type": "application/json"})
    assert response.status_code == 415
    # A JSON body with a charset, and a decision without a body, are fine.
    made = client.post("/api/v1/assessments", content=json.dumps(assessment_body()),
                       headers={**booking, "Content-Type": "application/json; charset=utf-8"})
    assert made.status_code == 201


def test_head_works_on_every_get_route(client, app, booking):
    made = client.post("/api/v1/assessments", json=assessment_body(), headers=booking).json()
    checked = 0
    paths = sorted({path for path in _get_paths(app)})
    assert "/healthz" in paths and "/api/v1/assessments/{assessment_id}" in paths
    for template in paths:
        path = re.sub(r"\{[^}]+\}", str(made["id"]), template)
        get = client.get(path, headers=booking, follow_redirects=False)
        head = client.head(path, headers=booking, follow_redirects=False)
        assert head.status_code == get.status_code, (path, head.status_code, get.status_code)
        assert head.content == b""
        if get.status_code == 200:
            assert head.headers.get("content-type") == get.headers.get("content-type")
        checked += 1
    assert checked >= 15


def _get_paths(app) -> list[str]:
    schema_paths = [path for path, operations in app.openapi()["paths"].items() if "get" in operations]
    pages = ["/", "/login", "/assessments", "/assessments/new", "/assessments/{id}", "/assessments/{id}/report",
             "/catalogue/trailer-types"]
    return schema_paths + pages


def test_a_405_lists_every_allowed_method(client, booking):
    response = client.delete("/api/v1/assessments", headers=booking)
    assert_error(response, 405, "method_not_allowed")
    assert response.headers["allow"] == "GET, HEAD, POST"
    response = client.put("/api/v1/assessments/1/approve", headers=booking)
    assert response.headers["allow"] == "POST"
    # Outside the API an unsafe request without the session's CSRF token is refused before
    # routing, whatever its method.
    assert client.delete("/assessments/new").status_code == 403
    assert client.post("/healthz").status_code == 403
    assert client.put("/api/v1/healthz").headers["allow"] == "GET, HEAD"


def test_openapi_documents_the_error_answers(client):
    paths = client.get("/openapi.json").json()["paths"]
    for path in ("/api/v1/assessments", "/api/v1/cargo", "/api/v1/trailer-types", "/api/v1/evaluate"):
        documented = set(paths[path]["post"]["responses"])
        assert {"400", "409", "413", "415", "422"} <= documented, (path, documented)
    approve = paths["/api/v1/assessments/{assessment_id}/approve"]["post"]["responses"]
    assert "unsafe_cannot_be_approved" in approve["409"]["description"]
