"""compose.yaml cannot be run here (no container engine, no registry): it is checked with a
YAML parser against the Dockerfile and the settings it feeds."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from sqlalchemy.engine import make_url

from app.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
SECRETS = {"ROLLOVER_SECRET_KEY", "POSTGRES_PASSWORD", "ROLLOVER_METRICS_TOKEN"}
# Values a site would export; the password uses only URL-safe characters, as compose.yaml asks.
SITE_ENVIRONMENT = {
    "ROLLOVER_SECRET_KEY": "site-secret-key-0123456789abcdef0123456789",
    "POSTGRES_PASSWORD": "pg-Password_0123",
    "ROLLOVER_METRICS_TOKEN": "metrics-token-0123456789abcdef",
}
_VARIABLE = re.compile(r"\$\{(\w+)(?::([?-])([^}]*))?\}")


@pytest.fixture(scope="module")
def compose() -> dict:
    return yaml.safe_load((ROOT / "compose.yaml").read_text())


def _interpolate(value: str, environment: dict[str, str]) -> str:
    """Compose's ${VAR}, ${VAR:-default} and ${VAR:?error}."""

    def substitute(match: re.Match) -> str:
        name, kind, argument = match.groups()
        if environment.get(name):
            return environment[name]
        if kind == "?":
            raise LookupError(f"{name}: {argument}")
        return argument or ""

    return _VARIABLE.sub(substitute, str(value))


def _dockerfile_port() -> int:
    text = (ROOT / "Dockerfile").read_text()
    [exposed] = re.findall(r"^EXPOSE (\d+)$", text, flags=re.M)
    [command] = re.findall(r"^CMD (\[.*\])$", text, flags=re.M)
    served = yaml.safe_load(command)
    assert served[:2] == ["rollover", "serve"] and "--workers" not in served, "workers come from ROLLOVER_WORKERS"
    assert served[served.index("--port") + 1] == exposed
    return int(exposed)


def test_the_site_is_the_service_and_postgresql_with_health_checks_and_a_volume(compose):
    services = compose["services"]
    assert set(services) == {"rollover", "db"}
    assert services["rollover"]["depends_on"] == {"db": {"condition": "service_healthy"}}
    assert services["db"]["image"].startswith("postgres:")
    for service in services.values():
        assert service["healthcheck"]["test"], service
    [volume] = services["db"]["volumes"]
    name, path = volume.split(":")
    assert name in compose["volumes"] and path == "/var/lib/postgresql/data"
    assert "ports" not in services["db"], "PostgreSQL is reached only by the service"


def test_the_service_port_is_the_one_the_image_serves_and_checks(compose):
    port = _dockerfile_port()
    service = compose["services"]["rollover"]
    assert service["ports"] == [f"{port}:{port}"]
    # Healthy once ready: warmed up, so that the first towing request does not wait for numba.
    assert f"127.0.0.1:{port}/readyz" in " ".join(service["healthcheck"]["test"])
    assert f"127.0.0.1:{port}/readyz" in Path(ROOT, "Dockerfile").read_text().split("HEALTHCHECK", 1)[1]


def test_every_setting_is_a_known_one_and_the_secrets_come_from_the_environment(compose):
    environment = compose["services"]["rollover"]["environment"]
    known = {f"ROLLOVER_{name.upper()}" for name in Settings.model_fields}
    assert set(environment) <= known, set(environment) - known
    for service in compose["services"].values():
        for name, value in service.get("environment", {}).items():
            for variable, kind, _ in _VARIABLE.findall(str(value)):
                if variable in SECRETS:
                    assert kind == "?", f"{name}: a missing {variable} must stop the start"
    for secret in SECRETS - {"POSTGRES_PASSWORD"}:
        with pytest.raises(LookupError):
            _interpolate(environment[secret], {})


def test_the_settings_the_container_gets_are_valid_and_reach_the_database_service(compose, monkeypatch):
    service, database = compose["services"]["rollover"], compose["services"]["db"]
    for name, value in service["environment"].items():
        monkeypatch.setenv(name, _interpolate(value, SITE_ENVIRONMENT))
    settings = Settings()
    assert settings.environment == "production"
    assert settings.workers == 2 and settings.log_format == "json"
    assert settings.secret_key == SITE_ENVIRONMENT["ROLLOVER_SECRET_KEY"]
    assert settings.metrics_token == SITE_ENVIRONMENT["ROLLOVER_METRICS_TOKEN"]

    url = make_url(settings.database_url)
    db_environment = {name: _interpolate(value, SITE_ENVIRONMENT) for name, value in database["environment"].items()}
    assert url.get_backend_name() == "postgresql" and url.get_driver_name() == "psycopg"
    assert url.host in compose["services"] and url.host == "db"
    assert url.port == 5432
    assert (url.username, url.password, url.database) == (
        db_environment["POSTGRES_USER"], db_environment["POSTGRES_PASSWORD"], db_environment["POSTGRES_DB"])
    assert f"-U {url.username} -d {url.database}" in " ".join(database["healthcheck"]["test"])
