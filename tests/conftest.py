"""Fixtures for the service tests: an app on a fresh, Alembic-migrated database.

Every database test runs on SQLite and on PostgreSQL. Each backend is migrated once per
session into a template; each test gets its own copy (a file copy for SQLite, CREATE
DATABASE ... TEMPLATE for PostgreSQL), so tests are isolated and still go through the
real migrations.

PostgreSQL is expected at ROLLOVER_TEST_POSTGRES_URL (default
postgresql+psycopg://postgres@127.0.0.1:5432/test). If it is unreachable its tests are
skipped, except when CI=true, where that is a failure. The tests that run on it carry the
``postgresql`` marker (``-m "not postgresql"`` is the SQLite half, as ``make test-fast`` runs).

The suite runs in parallel (pytest-xdist): each worker process has its own RUN_ID, so its
PostgreSQL template and databases have names of their own, and its temporary files are
under its own basetemp.

Passwords are hashed with cheap argon2 parameters in this process (the page tests log in
hundreds of times); servers the tests start as processes keep the production default,
which tests/service/test_auth_service.py checks.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from pwdlib import PasswordHash
from pwdlib.hashers.argon2 import Argon2Hasher
from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

from app.migrate import upgrade_database
from app.settings import Settings

POSTGRES_ADMIN_URL = os.environ.get(
    "ROLLOVER_TEST_POSTGRES_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test"
)
TEST_SECRET_KEY = "test-secret-key-not-for-production-0123456789"
RUN_ID = uuid.uuid4().hex[:10]
"""Drawn once per process, so once per xdist worker too."""
ROLLOVER = str(Path(sys.executable).parent / "rollover")
"""The ``rollover`` command of the environment the tests run in."""


CHEAP_PASSWORD_HASH = PasswordHash((Argon2Hasher(time_cost=1, memory_cost=1024, parallelism=1),))
"""argon2 at about a millisecond a hash, for the tests' own users; never for a server."""


def pytest_configure(config):
    from app.services import auth

    auth._password_hash = CHEAP_PASSWORD_HASH
    auth._DUMMY_PASSWORD_HASH = CHEAP_PASSWORD_HASH.hash("not-a-real-password")


def pytest_collection_modifyitems(config, items):
    for item in items:
        callspec = getattr(item, "callspec", None)
        values = callspec.params.values() if callspec else ()
        if any(isinstance(value, str) and value == "postgresql" for value in values):
            item.add_marker(pytest.mark.postgresql)


def _in_ci() -> bool:
    return os.environ.get("CI", "").lower() == "true"


@dataclass
class PostgresServer:
    admin_url: str
    template: str

    def url_for(self, database: str) -> str:
        return make_url(self.admin_url).set(database=database).render_as_string(hide_password=False)

    def execute_autocommit(self, *statements: str) -> None:
        engine = create_engine(self.admin_url, isolation_level="AUTOCOMMIT")
        try:
            with engine.connect() as connection:
                for statement in statements:
                    connection.execute(text(statement))
        finally:
            engine.dispose()


def _postgres_unavailable(reason: str) -> None:
    message = f"PostgreSQL at {POSTGRES_ADMIN_URL} is not usable: {reason}"
    if _in_ci():
        pytest.fail(message + " (CI=true: PostgreSQL is required)", pytrace=False)
    pytest.skip(message)


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    server = PostgresServer(admin_url=POSTGRES_ADMIN_URL, template=f"rollover_test_{RUN_ID}_template")
    try:
        server.execute_autocommit("SELECT 1")
    except Exception as error:  # any driver or network error means "not reachable"
        _postgres_unavailable(str(error).splitlines()[0])
    server.execute_autocommit(f'CREATE DATABASE "{server.template}"')
    try:
        upgrade_database(server.url_for(server.template))
        yield server
    finally:
        server.execute_autocommit(f'DROP DATABASE IF EXISTS "{server.template}" WITH (FORCE)')


@pytest.fixture(scope="session")
def sqlite_template(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("sqlite-template") / "template.db"
    upgrade_database(f"sqlite:///{path}")
    return str(path)


def _fresh_sqlite(template: str, directory) -> str:
    path = directory / "rollover.db"
    shutil.copyfile(template, path)
    return f"sqlite:///{path}"


@pytest.fixture
def sqlite_database_url(sqlite_template, tmp_path) -> str:
    """A fresh migrated SQLite database, for the tests that are about SQLite itself."""
    return _fresh_sqlite(sqlite_template, tmp_path)


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request, tmp_path) -> Iterator[str]:
    """A fresh migrated database on each backend."""
    if request.param == "sqlite":
        yield _fresh_sqlite(request.getfixturevalue("sqlite_template"), tmp_path)
        return
    server: PostgresServer = request.getfixturevalue("postgres_server")
    database = f"rollover_test_{RUN_ID}_{uuid.uuid4().hex[:8]}"
    server.execute_autocommit(f'CREATE DATABASE "{database}" TEMPLATE "{server.template}"')
    try:
        yield server.url_for(database)
    finally:
        server.execute_autocommit(f'DROP DATABASE IF EXISTS "{database}" WITH (FORCE)')


@pytest.fixture
def empty_database_url(request, tmp_path) -> Iterator[str]:
    """An empty database (no tables) on the backend named by the test's ``backend`` parameter."""
    backend = getattr(request, "param", "sqlite")
    if backend == "sqlite":
        yield f"sqlite:///{tmp_path / 'empty.db'}"
        return
    server: PostgresServer = request.getfixturevalue("postgres_server")
    database = f"rollover_test_{RUN_ID}_{uuid.uuid4().hex[:8]}"
    server.execute_autocommit(f'CREATE DATABASE "{database}"')
    try:
        yield server.url_for(database)
    finally:
        server.execute_autocommit(f'DROP DATABASE IF EXISTS "{database}" WITH (FORCE)')


def make_settings(database_url: str, **overrides) -> Settings:
    # The apps of the tests are not warmed up (tests/core/test_warm.py and the readiness
    # tests check the warm-up); servers started as processes are.
    values = {"database_url": database_url, "environment": "test", "secret_key": TEST_SECRET_KEY,
              "warm_up": False}
    values.update(overrides)
    return Settings(**values)


@pytest.fixture
def settings(database_url) -> Settings:
    return make_settings(database_url)


@pytest.fixture
def app(settings):
    from app.main import create_app

    return create_app(settings)


@pytest.fixture
def client(app):
    from fastapi.testclient import TestClient

    # The context runs the app's lifespan, which disposes of its engine at the end.
    with TestClient(app) as test_client:
        yield test_client


@pytest.fixture
def db_session(app):
    """A session on the app's database, for arranging and checking what the API stored."""
    session = app.state.session_factory()
    try:
        yield session
    finally:
        session.rollback()
        session.close()


def create_api_key_headers(app, name: str, role: str) -> dict[str, str]:
    """A key named ``name``; an approver or admin key acts for a user of the same name and
    role, made with it."""
    from app.services.actors import Actor
    from app.services.auth import create_api_key_and_person

    with app.state.session_factory.begin() as session:
        created = create_api_key_and_person(session, name=name, role=role, password=f"{name}-tests-password",
                                            actor=Actor.system("tests"))
    return {"Authorization": f"Bearer {created.key}"}


@pytest.fixture
def api_keys(app) -> dict[str, dict[str, str]]:
    """Authorization headers for one API key per role (and a second approver)."""
    return {
        "booking": create_api_key_headers(app, "booking-system", "booking"),
        "approver": create_api_key_headers(app, "superintendent", "approver"),
        "approver2": create_api_key_headers(app, "chief-officer", "approver"),
        "admin": create_api_key_headers(app, "catalogue-admin", "admin"),
    }


@pytest.fixture
def booking(api_keys):
    return api_keys["booking"]


@pytest.fixture
def approver(api_keys):
    return api_keys["approver"]


@pytest.fixture
def admin(api_keys):
    return api_keys["admin"]


@pytest.fixture
def settings_for():
    """Settings for a given database URL, with test defaults and any overrides."""
    return make_settings


@pytest.fixture
def new_api_key():
    """Create an API key on an app's database: ``new_api_key(app, name, role)`` -> headers."""
    return create_api_key_headers


def free_port() -> int:
    """A loopback port that nothing listens on now, for a server started by a test."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def stop_server(server: subprocess.Popen, timeout_s: float = 20) -> None:
    """Stop a server a test started: ask it to finish, and kill it if it does not in time."""
    server.terminate()
    try:
        server.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        server.kill()
        server.wait()


def cli_environment(database_url: str) -> dict[str, str]:
    """The environment for a ``rollover`` command or server on this database."""
    return {**os.environ, "ROLLOVER_DATABASE_URL": database_url, "ROLLOVER_ENVIRONMENT": "development"}


@contextmanager
def served(database_url: str, **settings: str) -> Iterator[str]:
    """``rollover serve`` in a subprocess on a free port; yields its base URL once ready
    (/readyz: warmed up, so that no test's first towing request waits for the compiler).

    ``settings`` become ROLLOVER_* environment variables (``worker_threads="2"``).
    """
    environment = {**cli_environment(database_url), **{f"ROLLOVER_{k.upper()}": v for k, v in settings.items()}}
    port = free_port()
    server = subprocess.Popen(
        [ROLLOVER, "serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"],
        env=environment,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            assert server.poll() is None, server.stdout.read()
            try:
                health = httpx.get(f"{base}/readyz", timeout=2)
                if health.status_code == 200:
                    break
                time.sleep(0.2)
            except httpx.TransportError:
                time.sleep(0.2)
            assert time.monotonic() < deadline, "the server was not ready within 120 s"
        assert health.status_code == 200 and health.json()["database"] == "ok"
        yield base
    finally:
        stop_server(server)
