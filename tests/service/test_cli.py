import subprocess
import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from sqlalchemy import create_engine, text

from app.cli import main
from app.settings import get_settings
from tests.conftest import ROLLOVER, cli_environment, served


@pytest.fixture
def cli_database(sqlite_database_url, monkeypatch):
    monkeypatch.setenv("ROLLOVER_DATABASE_URL", sqlite_database_url)
    get_settings.cache_clear()
    yield sqlite_database_url
    get_settings.cache_clear()


def test_api_key_create_prints_the_key_alone_on_the_last_line(cli_database, capsys):
    assert main(["api-key", "create", "booking-system", "--role", "booking"]) == 0
    key = capsys.readouterr().out.rstrip("\n").splitlines()[-1]
    assert key.startswith("rk_") and " " not in key

    from app.db import create_db_engine, create_session_factory
    from app.services.auth import authenticate_api_key

    engine = create_db_engine(cli_database)
    try:
        with create_session_factory(engine)() as session:
            actor = authenticate_api_key(session, key)
        assert (actor.name, actor.role) == ("booking-system", "booking")
    finally:
        engine.dispose()


def test_cli_refuses_a_duplicate_key_name_and_an_unknown_role(cli_database, capsys):
    assert main(["api-key", "create", "twice", "--role", "booking"]) == 0
    assert main(["api-key", "create", "twice", "--role", "booking"]) == 2
    assert "already exists" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["api-key", "create", "x", "--role", "root"])


def test_api_key_revoke(cli_database, capsys):
    assert main(["api-key", "create", "retired", "--role", "booking"]) == 0
    assert main(["api-key", "revoke", "retired"]) == 0
    assert "Revoked API key 'retired'" in capsys.readouterr().out
    engine = create_engine(cli_database)
    try:
        with engine.connect() as connection:
            revoked_at = connection.execute(text("SELECT revoked_at FROM api_keys WHERE name='retired'")).scalar()
    finally:
        engine.dispose()
    assert revoked_at is not None
    assert main(["api-key", "revoke", "no-such-key"]) == 2
    assert "no API key named" in capsys.readouterr().err


def test_user_create_reads_the_password_from_stdin(sqlite_database_url):
    result = subprocess.run(
        [ROLLOVER, "user", "create", "anna", "--role", "approver", "--password-stdin"],
        input="a long enough password\n",
        capture_output=True,
        text=True,
        env=cli_environment(sqlite_database_url),
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    assert "anna" in result.stdout
    engine = create_engine(sqlite_database_url)
    try:
        with engine.connect() as connection:
            row = connection.execute(text("SELECT role, password_hash FROM users WHERE username='anna'")).one()
    finally:
        engine.dispose()
    assert row.role == "approver" and row.password_hash.startswith("$argon2")


def test_user_create_with_a_password_option_and_a_short_password(cli_database, capsys):
    assert main(["user", "create", "bo", "--role", "planner", "--password", "short"]) == 2
    assert "password" in capsys.readouterr().err
    assert main(["user", "create", "bo", "--role", "planner", "--password", "long enough password"]) == 0


def test_db_upgrade_migrates_and_seeds_an_empty_database(tmp_path):
    url = f"sqlite:///{tmp_path / 'fresh.db'}"
    result = subprocess.run(
        [ROLLOVER, "db", "upgrade"], capture_output=True, text=True, env=cli_environment(url), timeout=60
    )
    assert result.returncode == 0, result.stderr
    engine = create_engine(url)
    try:
        with engine.connect() as connection:
            assert connection.execute(text("SELECT count(*) FROM trailer_types")).scalar() == 5
    finally:
        engine.dispose()


def _new_api_key(database_url: str, name: str) -> dict[str, str]:
    created = subprocess.run(
        [ROLLOVER, "api-key", "create", name, "--role", "booking"],
        capture_output=True, text=True, env=cli_environment(database_url), timeout=60,
    )
    assert created.returncode == 0, created.stderr
    return {"Authorization": f"Bearer {created.stdout.splitlines()[-1]}"}


def _assessment_body(trailer_type_id: int, booking_ref: str) -> dict:
    return {
        "trailer_type_id": trailer_type_id,
        "cargo": {
            "booking_ref": booking_ref, "mass_kg": 30000, "length_m": 5, "width_m": 2.4, "height_m": 2.5,
            "cg_lateral_offset_m": 0, "cg_from_rear_m": 4, "cg_height_above_deck_m": 1.2,
        },
    }


def test_rollover_serve_migrates_seeds_and_answers_over_http(tmp_path):
    url = f"sqlite:///{tmp_path / 'served' / 'rollover.db'}"
    with served(url) as base:
        headers = _new_api_key(url, "booking-system")
        with httpx.Client(base_url=base, headers=headers, timeout=10) as client:
            trailers = client.get("/api/v1/trailer-types").json()
            assert len(trailers) == 5
            response = client.post("/api/v1/assessments", json=_assessment_body(trailers[0]["id"], "BK-SERVE"))
            assert response.status_code == 201, response.text
            assert response.json()["category"] in ("safe", "critical", "unsafe")
            assert client.get(f"/api/v1/assessments/{response.json()['id']}").status_code == 200
            assert client.get("/api/v1/assessments", headers={"Authorization": "Bearer nope"}).status_code == 401


def test_more_concurrent_writers_than_threads_all_succeed(tmp_path):
    # Each writer commits in the thread it wrote in. A commit that needed a second thread
    # would wait behind writers that hold every thread while they wait for its write lock,
    # and they would fail with "database is locked" after the busy timeout.
    url = f"sqlite:///{tmp_path / 'busy.db'}"
    writers = 12
    with served(url, worker_threads="2", sqlite_busy_timeout_ms="3000") as base:
        headers = _new_api_key(url, "burst")
        trailer_type_id = httpx.get(f"{base}/api/v1/trailer-types", headers=headers).json()[0]["id"]
        start = threading.Barrier(writers)

        def post(index: int) -> int:
            with httpx.Client(base_url=base, headers=headers, timeout=60) as client:
                start.wait()
                statuses = [
                    client.post("/api/v1/assessments", json=_assessment_body(trailer_type_id, f"BURST-{index}")).status_code
                    for _ in range(3)
                ]
            return statuses

        with ThreadPoolExecutor(writers) as pool:
            statuses = [status for result in pool.map(post, range(writers)) for status in result]
        assert statuses == [201] * (3 * writers)
        listed = httpx.get(f"{base}/api/v1/assessments", headers=headers, params={"limit": 1}).json()
        assert listed["total"] == 3 * writers
