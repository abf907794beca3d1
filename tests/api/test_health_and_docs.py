import pytest

from app.main import create_app

from .helpers import assert_error


@pytest.mark.parametrize("path", ["/healthz", "/api/v1/healthz"])
def test_health_reports_database_and_version_without_a_key(client, path):
    response = client.get(path)
    assert response.status_code == 200
    body = response.json()
    assert body["status"] == "ok"
    assert body["database"] == "ok"
    import rollover_core

    assert body["version"] == rollover_core.__version__


def test_health_says_when_the_database_is_unreachable(tmp_path, settings_for):
    from fastapi.testclient import TestClient

    blocker = tmp_path / "not-a-directory"
    blocker.write_text("a file where the database directory should be")
    app = create_app(settings_for(f"sqlite:///{blocker}/rollover.db"))
    with TestClient(app) as client:
        response = client.get("/healthz")
    assert response.status_code == 503
    assert response.json()["database"] == "unreachable"
    assert response.json()["status"] == "degraded"


def test_openapi_documents_every_endpoint(client):
    assert client.get("/docs").status_code == 200
    paths = client.get("/openapi.json").json()["paths"]
    for path, method in [
        ("/api/v1/trailer-types", "get"),
        ("/api/v1/trailer-types", "post"),
        ("/api/v1/trailer-types/{trailer_type_id}", "get"),
        ("/api/v1/trailer-types/{trailer_type_id}", "put"),
        ("/api/v1/cargo", "post"),
        ("/api/v1/cargo", "get"),
        ("/api/v1/cargo/{cargo_id}", "get"),
        ("/api/v1/assessments", "post"),
        ("/api/v1/assessments", "get"),
        ("/api/v1/assessments/{assessment_id}", "get"),
        ("/api/v1/assessments/{assessment_id}/approve", "post"),
        ("/api/v1/assessments/{assessment_id}/reject", "post"),
        ("/api/v1/evaluate", "post"),
        ("/api/v1/evaluate/trailer-options", "post"),
        ("/healthz", "get"),
    ]:
        assert method in paths[path], (path, method)
    schema = client.get("/openapi.json").json()
    assert "HTTPBearer" in schema["components"]["securitySchemes"]
    cargo_fields = schema["components"]["schemas"]["CargoIn"]["properties"]
    assert "cg_height_above_deck_m" in cargo_fields


def test_unknown_route_and_wrong_method_use_the_error_shape(client, booking):
    assert_error(client.get("/api/v1/no-such-thing", headers=booking), 404, "not_found")
    assert_error(client.delete("/api/v1/trailer-types", headers=booking), 405, "method_not_allowed")


def test_readyz_is_503_while_the_integrator_warms_up_and_healthz_is_200(settings_for, database_url, monkeypatch):
    import threading
    import time

    from fastapi.testclient import TestClient

    import rollover_core.simulation.warm as warm

    release = threading.Event()
    monkeypatch.setattr(warm, "warm_up", lambda: release.wait(30) and 0.5)
    with TestClient(create_app(settings_for(database_url, warm_up=True))) as client:
        warming = client.get("/readyz")
        assert warming.status_code == 503 and warming.json()["status"] == "warming"
        assert client.get("/healthz").status_code == 200
        release.set()
        for _ in range(300):
            ready = client.get("/readyz")
            if ready.status_code == 200:
                break
            time.sleep(0.05)
    assert ready.status_code == 200
    assert ready.json()["status"] == "ready" and ready.json()["database"] == "ok"


def test_readyz_without_a_warm_up_is_ready_at_once(client):
    response = client.get("/readyz")
    assert response.status_code == 200 and response.json()["status"] == "ready"
