"""The real server (``rollover serve``) under load and abuse, on SQLite and PostgreSQL:
parallel writers, a kill -9 in the middle of writing, silent clients, and the refusal to
serve the development secret beyond this machine."""

from __future__ import annotations

import logging
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest
from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

from tests.api.helpers import assessment_body
from tests.conftest import TEST_SECRET_KEY, free_port, stop_server

REPO = Path(__file__).resolve().parents[2]
ROLLOVER = [str(Path(sys.executable).with_name("rollover"))]


def _api_key(database_url: str) -> dict[str, str]:
    from app.db import create_db_engine, create_session_factory
    from app.services.actors import Actor
    from app.services.auth import create_api_key

    engine = create_db_engine(database_url)
    try:
        with create_session_factory(engine).begin() as session:
            key = create_api_key(session, name="load", role="booking", actor=Actor.system("tests")).key
    finally:
        engine.dispose()
    return {"Authorization": f"Bearer {key}"}


class Server:
    def __init__(self, database_url: str, directory: Path, **environment: str):
        self.env = {
            **os.environ,
            "ROLLOVER_DATABASE_URL": database_url,
            "ROLLOVER_SECRET_KEY": TEST_SECRET_KEY,
            "ROLLOVER_ENVIRONMENT": "test",
            **environment,
        }
        self.directory = directory
        self.process: subprocess.Popen | None = None
        self.base_url = ""

    def start(self) -> "Server":
        port = free_port()
        self.base_url = f"http://127.0.0.1:{port}"
        log = open(self.directory / f"server-{port}.log", "w")
        self.process = subprocess.Popen(
            ROLLOVER + ["serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"],
            env=self.env, stdout=log, stderr=subprocess.STDOUT, cwd=REPO,
        )
        deadline = time.monotonic() + 90
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(f"the server stopped: {(self.directory / f'server-{port}.log').read_text()}")
            try:
                if httpx.get(f"{self.base_url}/healthz", timeout=2).status_code == 200:
                    return self
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("the server did not answer within 90 s")
            time.sleep(0.2)

    def kill(self) -> None:
        os.kill(self.process.pid, signal.SIGKILL)
        self.process.wait()

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            stop_server(self.process, timeout_s=15)


@pytest.fixture
def server_for(tmp_path):
    started: list[Server] = []

    def _start(database_url: str, **environment: str) -> Server:
        server = Server(database_url, tmp_path, **environment).start()
        started.append(server)
        return server

    yield _start
    for server in started:
        server.stop()


def _writer(base_url: str, headers: dict, count: int | None, stop: threading.Event, acknowledged: list,
            server_errors: list) -> None:
    with httpx.Client(base_url=base_url, headers=headers, timeout=30) as http:
        made = 0
        while (count is None or made < count) and not stop.is_set():
            body = assessment_body(booking_ref=f"BK-{threading.get_ident() % 10000}-{made}")
            try:
                response = http.post("/api/v1/assessments", json=body)
            except httpx.HTTPError:
                return  # the server is gone
            made += 1
            if response.status_code >= 500:
                server_errors.append(response.text)
            elif response.status_code == 201:
                acknowledged.append(response.json())


def test_parallel_writers_every_201_is_stored_and_no_5xx(database_url, server_for):
    headers = _api_key(database_url)
    server = server_for(database_url)
    acknowledged, server_errors, stop = [], [], threading.Event()
    writers = [threading.Thread(target=_writer, args=(server.base_url, headers, 6, stop, acknowledged, server_errors))
               for _ in range(8)]
    for writer in writers:
        writer.start()
    for writer in writers:
        writer.join()
    assert server_errors == []
    assert len(acknowledged) == 48
    assert len({made["id"] for made in acknowledged}) == 48
    with httpx.Client(base_url=server.base_url, headers=headers) as http:
        for made in acknowledged:
            assert http.get(f"/api/v1/assessments/{made['id']}").json() == made


def _integrity_problems(database_url: str) -> list[str]:
    problems = []
    if make_url(database_url).get_backend_name() == "sqlite":
        with sqlite3.connect(make_url(database_url).database) as connection:
            result = connection.execute("PRAGMA integrity_check").fetchall()
            if result != [("ok",)]:
                problems.append(f"integrity_check: {result}")
    engine = create_engine(database_url)
    try:
        with engine.connect() as connection:
            # Each assessment was written with its cargo and its audit event in one
            # transaction: none of them may be there without the others.
            orphans = connection.execute(text(
                "SELECT a.id FROM assessments a LEFT JOIN audit_events e ON e.entity = 'assessment' "
                "AND e.entity_id = CAST(a.id AS VARCHAR(64)) AND e.action = 'assessment.created' WHERE e.id IS NULL"
            )).all()
            if orphans:
                problems.append(f"assessments without their audit event: {orphans}")
            unused = connection.execute(text(
                "SELECT c.id FROM cargo c LEFT JOIN assessments a ON a.cargo_id = c.id WHERE a.id IS NULL"
            )).all()
            if unused:
                problems.append(f"cargo stored without its assessment: {unused}")
    finally:
        engine.dispose()
    return problems


def test_kill_9_in_the_middle_of_writing_loses_nothing_acknowledged(database_url, server_for):
    headers = _api_key(database_url)
    server = server_for(database_url)
    acknowledged, server_errors, stop = [], [], threading.Event()
    writers = [threading.Thread(target=_writer, args=(server.base_url, headers, None, stop, acknowledged, server_errors))
               for _ in range(6)]
    for writer in writers:
        writer.start()
    deadline = time.monotonic() + 60
    while len(acknowledged) < 30 and time.monotonic() < deadline:
        time.sleep(0.01)
    server.kill()
    stop.set()
    for writer in writers:
        writer.join()
    assert len(acknowledged) >= 30 and server_errors == []

    assert _integrity_problems(database_url) == []
    restarted = server_for(database_url)
    with httpx.Client(base_url=restarted.base_url, headers=headers) as http:
        for made in acknowledged:
            assert http.get(f"/api/v1/assessments/{made['id']}").json() == made
        assert http.post("/api/v1/assessments", json=assessment_body()).status_code == 201


def _closed_by_server(connection: socket.socket) -> bool:
    connection.settimeout(60)  # a bound for a broken server, not the timeout under test
    try:
        return connection.recv(1024) == b""
    except ConnectionResetError:
        return True


def test_silent_and_half_sent_requests_are_closed(sqlite_database_url, server_for):
    server = server_for(sqlite_database_url, ROLLOVER_HEADER_TIMEOUT_SECONDS="1")
    port = int(server.base_url.rsplit(":", 1)[1])
    with socket.create_connection(("127.0.0.1", port)) as silent, \
            socket.create_connection(("127.0.0.1", port)) as half:
        half.sendall(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        assert _closed_by_server(silent)
        assert _closed_by_server(half)
    # A complete request on a fresh connection is answered as usual.
    assert httpx.get(f"{server.base_url}/healthz").status_code == 200


def _post_whole_body_then_read(port: int, headers: dict[str, str], body: bytes, declared: bool) -> bytes:
    """What a plain HTTP client does: write the request, all of its body, then read the answer."""
    lines = [f"POST /api/v1/assessments HTTP/1.1", "Host: 127.0.0.1", "Content-Type: application/json",
             *(f"{name}: {value}" for name, value in headers.items())]
    if declared:
        lines.append(f"Content-Length: {len(body)}")
        payload = body
    else:
        lines.append("Transfer-Encoding: chunked")
        payload = b"".join(b"%x\r\n%s\r\n" % (len(part), part) for part in (body[:65536], body[65536:])) + b"0\r\n\r\n"
    with socket.create_connection(("127.0.0.1", port), timeout=120) as connection:
        connection.sendall(("\r\n".join(lines) + "\r\n\r\n").encode() + payload)
        answer = b""
        while chunk := connection.recv(65536):
            answer += chunk
    return answer


def test_eight_oversized_bodies_at_once_each_get_a_413_the_client_can_read(database_url, server_for):
    """A client that writes its whole body before it reads gets the 413, also eight at once:
    a server that answers and closes without reading the body resets the connection, and
    the client's write fails before it could read anything."""
    server = server_for(database_url)
    port = int(server.base_url.rsplit(":", 1)[1])
    headers = _api_key(database_url)
    body = b'{"booking_ref": "' + b"x" * (10 * 1024 * 1024) + b'"}'
    answers, failures = [], []

    def send(declared: bool) -> None:
        try:
            answers.append(_post_whole_body_then_read(port, headers, body, declared))
        except OSError as error:
            failures.append(repr(error))

    threads = [threading.Thread(target=send, args=(index % 2 == 0,)) for index in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert failures == []
    assert [answer.split(b"\r\n", 1)[0] for answer in answers] == [b"HTTP/1.1 413 Request Entity Too Large"] * 8
    assert all(b'"code": "payload_too_large"' in answer for answer in answers)
    assert httpx.get(f"{server.base_url}/healthz").status_code == 200


def test_the_development_secret_is_not_served_beyond_this_machine(tmp_path, monkeypatch, capsys):
    from app.cli import main
    from app.settings import get_settings

    database = tmp_path / "never-created.db"
    for name in ("ROLLOVER_SECRET_KEY", "ROLLOVER_ENVIRONMENT"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("ROLLOVER_DATABASE_URL", f"sqlite:///{database}")
    get_settings.cache_clear()
    try:
        assert main(["serve", "--host", "0.0.0.0", "--port", "1"]) == 2
    finally:
        get_settings.cache_clear()
    assert "refusing to serve on 0.0.0.0: ROLLOVER_SECRET_KEY is the development value" in capsys.readouterr().err
    assert not database.exists()


def test_the_app_warns_when_it_starts_with_the_development_secret(sqlite_database_url, caplog):
    from app.main import create_app
    from app.server import is_loopback
    from app.settings import Settings

    with caplog.at_level(logging.WARNING, logger="app.main"):
        create_app(Settings(database_url=sqlite_database_url))
    assert any("development value" in record.getMessage() for record in caplog.records)
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.10")
