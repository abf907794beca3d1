"""``rollover serve`` as a real process on a free loopback port, for the tests of several
workers, the metrics across processes and the webhook sender."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import httpx
import orjson
from sqlalchemy import create_engine

from tests.conftest import TEST_SECRET_KEY, free_port, stop_server

ROOT = Path(__file__).resolve().parents[2]
ROLLOVER = [sys.executable, "-m", "app.cli"]


def server_environment(database_url: str, **overrides: str) -> dict[str, str]:
    environment = {
        key: value for key, value in os.environ.items()
        if not key.startswith("ROLLOVER_") and key != "PROMETHEUS_MULTIPROC_DIR"
    }
    environment.update(
        ROLLOVER_DATABASE_URL=database_url,
        ROLLOVER_ENVIRONMENT="test",
        ROLLOVER_SECRET_KEY=TEST_SECRET_KEY,
        ROLLOVER_LOG_FORMAT="json",
        ROLLOVER_WEBHOOK_POLL_SECONDS="0.2",
        # The tests' webhook receivers listen on loopback ports.
        ROLLOVER_WEBHOOK_ALLOW_PRIVATE="true",
        ROLLOVER_WEBHOOK_ALLOWED_PORTS="1-65535",
    )
    environment.update(overrides)
    return environment


def rollover(environment: dict[str, str], *args: str) -> subprocess.CompletedProcess:
    done = subprocess.run(ROLLOVER + list(args), env=environment, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    return done


def create_key(database_url: str, name: str, role: str) -> dict[str, str]:
    from app.db import create_session_factory
    from app.services.actors import Actor
    from app.services.auth import create_api_key_and_person

    engine = create_engine(database_url)
    try:
        with create_session_factory(engine).begin() as session:
            key = create_api_key_and_person(session, name=name, role=role, password=f"{name}-tests-password",
                                            actor=Actor.system("tests")).key
    finally:
        engine.dispose()
    return {"Authorization": f"Bearer {key}"}


@dataclass
class LiveServer:
    base_url: str
    process: subprocess.Popen
    log_path: Path

    def request_events(self) -> list[dict]:
        events = []
        for line in self.log_path.read_text().splitlines():
            if line.startswith("{"):
                event = orjson.loads(line)
                if event.get("logger") == "rollover.request":
                    events.append(event)
        return events

    def request_events_once(self, count: int, *, where=lambda event: True, timeout_s: float = 30.0) -> list[dict]:
        """The request events that match ``where``, once there are ``count`` of them: a worker
        writes its event just after the answer, so the last ones may still be on their way."""
        deadline = time.monotonic() + timeout_s
        while True:
            events = [event for event in self.request_events() if where(event)]
            if len(events) >= count or time.monotonic() > deadline:
                return events
            time.sleep(0.05)

    def kill(self) -> None:
        """Kill the server and its workers at once, as a crash or `kill -9` would."""
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.process.wait()


def _wait_until_healthy(base_url: str, process: subprocess.Popen, log_path: Path) -> None:
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"the server stopped: {log_path.read_text()}")
        try:
            if httpx.get(f"{base_url}/healthz", timeout=2).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    raise RuntimeError(f"the server did not answer within 90 s: {log_path.read_text()}")


@contextmanager
def running_server(environment: dict[str, str], log_path: Path, *, workers: int = 2) -> Iterator[LiveServer]:
    port = free_port()
    with open(log_path, "a") as log:
        # A session of its own, so that the workers can be killed with the server.
        process = subprocess.Popen(
            ROLLOVER + ["serve", "--host", "127.0.0.1", "--port", str(port), "--workers", str(workers)],
            env=environment, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT, start_new_session=True,
        )
    server = LiveServer(f"http://127.0.0.1:{port}", process, log_path)
    try:
        _wait_until_healthy(server.base_url, process, log_path)
        yield server
    finally:
        if process.poll() is None:
            stop_server(process)
        server.kill()
