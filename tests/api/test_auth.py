from datetime import datetime, timezone

import pytest
from sqlalchemy import update

from app.models import ApiKey

from .helpers import HOUCON_40FT, assert_error, assessment_body, trailer_body


def test_missing_key_is_401_with_a_bearer_challenge(client):
    error = assert_error(client.get("/api/v1/trailer-types"), 401, "not_authenticated")
    assert "Bearer" in error["message"]
    assert client.get("/api/v1/trailer-types").headers["WWW-Authenticate"] == "Bearer"


@pytest.mark.parametrize(
    "authorization",
    [
        "Bearer rk_not-a-key-that-exists-anywhere",
        "Bearer ",
        "Basic dXNlcjpwYXNz",
        "rk_no-scheme",
    ],
)
def test_bad_key_is_401(client, api_keys, authorization):
    response = client.get("/api/v1/trailer-types", headers={"Authorization": authorization})
    assert_error(response, 401, "not_authenticated")


def test_a_key_with_the_right_prefix_but_wrong_rest_is_401(client, booking):
    real = booking["Authorization"]
    forged = real[:-4] + ("AAAA" if not real.endswith("AAAA") else "BBBB")
    assert_error(client.get("/api/v1/trailer-types", headers={"Authorization": forged}), 401)
    assert client.get("/api/v1/trailer-types", headers=booking).status_code == 200


def test_revoked_key_is_401(client, app, booking):
    with app.state.session_factory.begin() as session:
        session.execute(
            update(ApiKey).where(ApiKey.name == "booking-system").values(revoked_at=datetime.now(timezone.utc))
        )
    assert_error(client.get("/api/v1/trailer-types", headers=booking), 401)


# (method, path, body, lowest role allowed)
ENDPOINTS = [
    ("get", "/api/v1/trailer-types", None, "booking"),
    ("get", f"/api/v1/trailer-types/{HOUCON_40FT}", None, "booking"),
    ("post", "/api/v1/trailer-types", trailer_body(), "admin"),
    ("put", f"/api/v1/trailer-types/{HOUCON_40FT}", trailer_body(name="Houcon RR-GC-40ft/120t"), "admin"),
    ("post", "/api/v1/cargo", assessment_body()["cargo"], "booking"),
    ("get", "/api/v1/cargo", None, "booking"),
    ("post", "/api/v1/assessments", assessment_body(), "booking"),
    ("get", "/api/v1/assessments", None, "booking"),
    ("post", "/api/v1/evaluate", assessment_body(), "booking"),
    ("post", "/api/v1/evaluate/trailer-options", {"cargo": assessment_body()["cargo"]}, "booking"),
]
RANK = {"booking": 1, "approver": 2, "admin": 3}


@pytest.mark.parametrize("method,path,body,minimum", ENDPOINTS)
def test_role_matrix(client, api_keys, method, path, body, minimum):
    assert_error(client.request(method, path, json=body), 401)
    for role in ("booking", "approver", "admin"):
        response = client.request(method, path, json=body, headers=api_keys[role])
        if RANK[role] >= RANK[minimum]:
            assert response.status_code in (200, 201), (role, response.text)
        else:
            assert_error(response, 403, "permission_denied")


def test_decisions_need_the_approver_role(client, api_keys):
    created = client.post("/api/v1/assessments", json=assessment_body(), headers=api_keys["booking"]).json()
    for action in ("approve", "reject"):
        response = client.post(
            f"/api/v1/assessments/{created['id']}/{action}", json={"comment": "ok"}, headers=api_keys["booking"]
        )
        assert_error(response, 403, "permission_denied")
        assert_error(client.post(f"/api/v1/assessments/{created['id']}/{action}", json={"comment": "x"}), 401)
    assert client.get(f"/api/v1/assessments/{created['id']}", headers=api_keys["booking"]).json()["status"] == "pending"
    approved = client.post(
        f"/api/v1/assessments/{created['id']}/approve", json={"comment": "ok"}, headers=api_keys["admin"]
    )
    assert approved.status_code == 200
    assert approved.json()["decided_by"] == "api-key:catalogue-admin"


def _revoke(app, name):
    from app.services.actors import Actor
    from app.services.auth import revoke_api_key

    with app.state.session_factory.begin() as session:
        revoke_api_key(session, name=name, actor=Actor.system("tests"))


def test_a_verified_key_is_trusted_for_the_cache_time_only(client, app, booking):
    assert client.get("/api/v1/trailer-types", headers=booking).status_code == 200
    _revoke(app, "booking-system")
    # Still trusted by this running server (cache of 30 s by default) ...
    assert client.get("/api/v1/trailer-types", headers=booking).status_code == 200
    # ... and refused as soon as the cached verification has expired.
    app.state.verified_api_keys._entries.clear()
    assert_error(client.get("/api/v1/trailer-types", headers=booking), 401)


def test_without_the_cache_a_revoked_key_is_refused_at_once(database_url, settings_for, new_api_key):
    from fastapi.testclient import TestClient

    from app.main import create_app

    uncached = create_app(settings_for(database_url, api_key_cache_seconds=0))
    headers = new_api_key(uncached, "short-lived", "booking")
    with TestClient(uncached) as client:
        assert client.get("/api/v1/trailer-types", headers=headers).status_code == 200
        _revoke(uncached, "short-lived")
        assert_error(client.get("/api/v1/trailer-types", headers=headers), 401)
