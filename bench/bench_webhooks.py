"""Throughput of the webhook sender: deliveries/s to a fast loopback receiver, with a
hanging receiver present.

On a fresh migrated database (a temporary SQLite file, or a temporary database on the
PostgreSQL server given), registers ``--endpoints`` endpoints on a fast receiver (HTTP/1.1,
keep-alive, answers 204 at once) and one on a receiver that accepts and never answers,
puts ``--events`` events in the outbox for every endpoint, and runs the sender
(``WebhookSender.run``, as ``rollover serve`` does) until the fast receiver has all of
them. The hanging endpoint holds one worker for the whole run.

The baseline, in the same run: the same number of signed POSTs to the same receiver from
one plain keep-alive ``httpx.Client`` per endpoint, on as many threads as the sender has
workers, with no database at all. The ratio says what the outbox, the leases and the
address checks cost. The target is at least 200 deliveries/s.

    .venv/bin/python bench/bench_webhooks.py [--database-url sqlite]
        [--database-url postgresql+psycopg://postgres@127.0.0.1:5432/test] [--endpoints 8] [--events 125]
"""

from __future__ import annotations

import argparse
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path

import httpx
import orjson
from sqlalchemy import create_engine, insert, text
from sqlalchemy.engine import make_url

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app.db import create_db_engine, create_session_factory  # noqa: E402
from app.migrate import upgrade_database  # noqa: E402
from app.models import WebhookDelivery, WebhookEndpoint, utcnow  # noqa: E402
from app.services import webhooks  # noqa: E402
from app.services.webhook_urls import AddressPolicy  # noqa: E402
from app.webhook_sender import RetryPolicy, WebhookSender  # noqa: E402

SECRET = "whsec_" + "QUJDREVGR0hJSktMTU5PUFFSU1RVVldYWVo0NTY3ODk="
LOOPBACK = AddressPolicy(allowed_ports=frozenset(range(1, 65536)), allow_private=True)
WORKERS = 16


_RECEIVER = r"""
import sys, threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

count = 0
lock = threading.Lock()


class Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def do_POST(self):
        global count
        self.rfile.read(int(self.headers.get("Content-Length", "0")))
        with lock:
            count += 1
        self.send_response(204)
        self.send_header("Content-Length", "0")
        self.end_headers()

    def do_GET(self):
        body = str(count).encode()
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args):
        pass


server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
server.daemon_threads = True
print(server.server_address[1], flush=True)
server.serve_forever()
"""


class FastReceiver:
    """A receiver in a process of its own (as a booking system is), answering 204 at once,
    with keep-alive; GET tells how many POSTs it has had."""

    def __init__(self) -> None:
        self._process = subprocess.Popen([sys.executable, "-c", _RECEIVER], stdout=subprocess.PIPE, text=True)
        port = int(self._process.stdout.readline())
        self.url = f"http://127.0.0.1:{port}/hooks"
        self._http = httpx.Client()

    @property
    def count(self) -> int:
        return int(self._http.get(self.url).text)

    def stop(self) -> None:
        self._http.close()
        self._process.terminate()
        self._process.wait(10)


class HangingReceiver:
    def __init__(self) -> None:
        self._listener = socket.create_server(("127.0.0.1", 0))
        self.url = f"http://127.0.0.1:{self._listener.getsockname()[1]}/hooks"
        self._held: list[socket.socket] = []
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self) -> None:
        while True:
            try:
                connection, _ = self._listener.accept()
            except OSError:
                return
            self._held.append(connection)

    def stop(self) -> None:
        self._listener.close()
        for connection in self._held:
            connection.close()


@contextmanager
def fresh_database(database_url: str):
    if database_url == "sqlite":
        with tempfile.TemporaryDirectory() as directory:
            url = f"sqlite:///{directory}/bench.db"
            upgrade_database(url)
            yield url
        return
    name = f"rollover_bench_webhooks_{uuid.uuid4().hex[:8]}"
    admin = create_engine(database_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.execute(text(f'CREATE DATABASE "{name}"'))
    try:
        url = make_url(database_url).set(database=name).render_as_string(hide_password=False)
        upgrade_database(url)
        yield url
    finally:
        with admin.connect() as connection:
            connection.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


def _payload(event_id: str, n: int) -> dict:
    return {"id": event_id, "type": "assessment.created", "occurred_at": "2026-12-22T11:00:00Z",
            "assessment": {"id": n, "href": f"/api/v1/assessments/{n}", "status": "pending", "category": "safe",
                           "rule": "within_margins", "reason": "bench", "tilt_margin_deg": 5.0,
                           "critical_bump_height_m": 0.06, "booking_ref": f"BK-{n}", "trailer_type_id": 2,
                           "site_id": 1, "cargo_id": n, "created_by": "api-key:bench", "created_at": "2026-12-22T11:00:00Z",
                           "decided_by": None, "decided_at": None, "decision_comment": None}}


def sender_run(database_url: str, endpoints: int, events: int) -> tuple[float, int]:
    """Deliveries/s of the sender, and how many the fast receiver got."""
    fast, hanging = FastReceiver(), HangingReceiver()
    engine = create_db_engine(database_url)
    try:
        with engine.begin() as connection:
            fast_ids = [connection.execute(insert(WebhookEndpoint.__table__).returning(WebhookEndpoint.id), {
                "url": f"{fast.url}/{n}", "events": ["assessment.created"], "secret": SECRET, "description": "",
                "active": True, "created_by": "bench", "created_at": utcnow()}).scalar_one() for n in range(endpoints)]
            hanging_id = connection.execute(insert(WebhookEndpoint.__table__).returning(WebhookEndpoint.id), {
                "url": hanging.url, "events": ["assessment.created"], "secret": SECRET, "description": "",
                "active": True, "created_by": "bench", "created_at": utcnow()}).scalar_one()
            rows = []
            for n in range(events):
                event_id = str(uuid.uuid4())
                for endpoint_id in [hanging_id, *fast_ids]:
                    rows.append({"endpoint_id": endpoint_id, "event_id": event_id, "event_type": "assessment.created",
                                 "payload": _payload(event_id, n), "status": "pending", "attempts": 0,
                                 "next_attempt_at": utcnow(), "created_at": utcnow()})
            connection.execute(insert(WebhookDelivery.__table__), rows)
        sender = WebhookSender(create_session_factory(engine), policy=RetryPolicy(10.0, 3600.0, 15),
                               timeout_s=10.0, addresses=LOOPBACK, workers=WORKERS)
        stop = threading.Event()
        expected = endpoints * events
        started = time.perf_counter()
        thread = threading.Thread(target=sender.run, args=(stop, 0.05), daemon=True)
        thread.start()
        deadline = time.monotonic() + 120
        while fast.count < expected and time.monotonic() < deadline:
            time.sleep(0.02)
        elapsed = time.perf_counter() - started
        got = fast.count
        stop.set()
        hanging.stop()
        thread.join(30)
        sender.close()
        return got / elapsed, got
    finally:
        fast.stop()
        engine.dispose()


def baseline_run(endpoints: int, events: int) -> float:
    """POSTs/s of plain keep-alive clients, one per endpoint, with no database."""
    fast = FastReceiver()
    body = orjson.dumps(_payload(str(uuid.uuid4()), 1))

    def one_endpoint(n: int) -> None:
        with httpx.Client() as http:
            for _ in range(events):
                headers = webhooks.delivery_headers(secrets=(SECRET,), event_id=str(uuid.uuid4()),
                                                    event_type="assessment.created", timestamp=int(time.time()),
                                                    body=body)
                http.post(f"{fast.url}/{n}", content=body, headers=headers).raise_for_status()

    try:
        started = time.perf_counter()
        with ThreadPoolExecutor(max_workers=min(WORKERS, endpoints)) as pool:
            list(pool.map(one_endpoint, range(endpoints)))
        return endpoints * events / (time.perf_counter() - started)
    finally:
        fast.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--database-url", action="append", help="sqlite, or a PostgreSQL URL to create a database on")
    parser.add_argument("--endpoints", type=int, default=8, help="fast endpoints (one hanging one besides)")
    parser.add_argument("--events", type=int, default=125, help="events per endpoint")
    args = parser.parse_args()
    baseline = baseline_run(args.endpoints, args.events)
    print(f"baseline: plain keep-alive POSTs, no database: {baseline:7.0f} /s")
    for database_url in args.database_url or ["sqlite"]:
        with fresh_database(database_url) as url:
            rate, got = sender_run(url, args.endpoints, args.events)
        backend = make_url(url).get_backend_name()
        verdict = "meets" if rate >= 200 else "MISSES"
        print(f"{backend:>10}: {got} deliveries to {args.endpoints} endpoints beside a hanging one: "
              f"{rate:7.0f} /s, {rate / baseline:4.2f} of the baseline ({verdict} the 200/s target)")


if __name__ == "__main__":
    main()
