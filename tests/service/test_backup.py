"""``rollover db backup`` while eight clients write, and ``rollover db restore`` once the
server is stopped: every assessment acknowledged before the backup began comes back as it
was, and the restored database passes its integrity check. A restore is refused while a
server has the database open."""

from __future__ import annotations

import subprocess
import threading
import time

import httpx
from sqlalchemy import create_engine, text

from tests.conftest import ROLLOVER, cli_environment, served
from tests.service.test_serving import _api_key, _writer


def _rollover(database_url: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([ROLLOVER, *args], env=cli_environment(database_url), capture_output=True, text=True,
                          timeout=300)


def _wait_for(condition, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "the writers stopped making progress"
        time.sleep(0.05)


def _integrity(database_url: str) -> str:
    engine = create_engine(database_url)
    try:
        with engine.connect() as connection:
            if engine.dialect.name == "sqlite":
                return connection.scalar(text("PRAGMA integrity_check"))
            # PostgreSQL checks its pages itself; what a dump can lose is rows that break a key.
            orphans = connection.scalar(text(
                "SELECT count(*) FROM assessments a LEFT JOIN trailer_types t ON t.id = a.trailer_type_id "
                "WHERE t.id IS NULL"))
            return "ok" if orphans == 0 else f"{orphans} assessments without their trailer type"
    finally:
        engine.dispose()


def test_a_backup_under_eight_writers_restores_every_acknowledged_assessment(database_url, tmp_path):
    headers = _api_key(database_url)
    backup_path = tmp_path / "backups" / "rollover.backup"
    acknowledged: list[dict] = []
    server_errors: list[str] = []
    stop = threading.Event()
    with served(database_url) as base:
        writers = [threading.Thread(target=_writer, args=(base, headers, None, stop, acknowledged, server_errors))
                   for _ in range(8)]
        for writer in writers:
            writer.start()
        try:
            _wait_for(lambda: len(acknowledged) >= 24)
            before = list(acknowledged)
            made = _rollover(database_url, "db", "backup", str(backup_path))
            assert made.returncode == 0, made.stderr
            _wait_for(lambda: len(acknowledged) >= len(before) + 16)  # the writers went on meanwhile
            refused = _rollover(database_url, "db", "restore", str(backup_path))
            assert refused.returncode == 2 and "in use" in refused.stderr, refused.stdout + refused.stderr
        finally:
            stop.set()
            for writer in writers:
                writer.join()
    assert server_errors == []
    assert _rollover(database_url, "db", "backup", str(backup_path)).returncode == 2  # never overwrites a backup

    restored = _rollover(database_url, "db", "restore", str(backup_path))
    assert restored.returncode == 0, restored.stderr
    assert _integrity(database_url) == "ok"
    with served(database_url) as base, httpx.Client(base_url=base, headers=headers, timeout=30) as http:
        for answer in before:
            stored = http.get(f"/api/v1/assessments/{answer['id']}")
            assert stored.status_code == 200, answer["id"]
            assert stored.json() == answer
        listed = http.get("/api/v1/assessments", params={"limit": 1}).json()["total"]
    assert len(before) <= listed < len(acknowledged)
