"""A real HTTP receiver for webhook tests: http.server on a loopback port, in a thread.

It records every request (headers and body) and answers with ``status``. ``stop()`` closes
the port, so that a sender meets a refused connection, and ``start()`` opens the same port
again: a receiver that is down and comes back.
"""

from __future__ import annotations

import socket
import threading
import time
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import orjson
from standardwebhooks import Webhook
from standardwebhooks.webhooks import WebhookVerificationError

from app.services.webhook_urls import AddressPolicy
from app.services.webhooks import SIGNATURE_HEADER, TIMESTAMP_HEADER, signature
from tests.conftest import free_port

# The tests' receivers listen on loopback, on any free port: a sender for them opts in.
LOOPBACK_RECEIVERS = AddressPolicy(allowed_ports=frozenset(range(1, 65536)), allow_private=True)


@dataclass(frozen=True)
class Received:
    path: str
    headers: dict[str, str]
    body: bytes

    @property
    def event(self) -> dict:
        return orjson.loads(self.body)

    def signed_with(self, secret: str) -> bool:
        """Whether the in-house signature of 0.1 (``Rollover-Signature``) checks with ``secret``."""
        timestamp = int(self.headers[TIMESTAMP_HEADER])
        return self.headers[SIGNATURE_HEADER] == signature(secret, timestamp, self.body)

    def verifies_with(self, secret: str | bytes) -> bool:
        """Whether Standard Webhooks' own verifier accepts the delivery with ``secret``."""
        try:
            Webhook(secret).verify(self.body, self.headers)
        except WebhookVerificationError:
            return False
        return True


class WebhookReceiver:
    def __init__(self, status: int = 200) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/hooks/rollover"
        self.status = status
        self.received: list[Received] = []
        self._lock = threading.Lock()
        self._server: ThreadingHTTPServer | None = None

    def start(self) -> "WebhookReceiver":
        receiver = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:  # noqa: N802 (http.server's naming)
                body = self.rfile.read(int(self.headers.get("Content-Length", "0")))
                with receiver._lock:
                    receiver.received.append(Received(self.path, dict(self.headers.items()), body))
                self.send_response(receiver.status)
                self.send_header("Content-Length", "0")
                self.end_headers()

            def log_message(self, *args) -> None:
                pass

        ThreadingHTTPServer.allow_reuse_address = True
        self._server = ThreadingHTTPServer(("127.0.0.1", self.port), Handler)
        threading.Thread(target=self._server.serve_forever, daemon=True).start()
        return self

    def stop(self) -> None:
        if self._server is not None:
            self._server.shutdown()
            self._server.server_close()
            self._server = None

    def events(self) -> list[dict]:
        with self._lock:
            return [request.event for request in self.received]

    def wait_for(self, count: int, timeout_s: float = 60.0) -> list[Received]:
        """The requests received, once there are at least ``count`` (fails after the timeout)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                if len(self.received) >= count:
                    return list(self.received)
            time.sleep(0.05)
        raise AssertionError(f"the receiver got {len(self.received)} requests, expected {count}")


class StallingReceiver:
    """A receiver that never gives a whole answer: ``"hang"`` reads the request and says
    nothing; ``"trickle"`` answers one byte every ``interval_s`` seconds, so that no single
    read ever waits long enough for a per-read timeout."""

    ANSWER = b"HTTP/1.1 200 OK\r\nContent-Length: 0\r\n" + b"X-Padding: " + b"." * 400 + b"\r\n\r\n"

    def __init__(self, mode: str, interval_s: float = 0.2) -> None:
        assert mode in ("hang", "trickle")
        self.mode = mode
        self.interval_s = interval_s
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/hooks/{mode}"
        self.connections = 0
        self._stop = threading.Event()
        self._listener: socket.socket | None = None

    def start(self) -> "StallingReceiver":
        self._listener = socket.create_server(("127.0.0.1", self.port), reuse_port=False)
        self._listener.settimeout(0.2)
        threading.Thread(target=self._accept, daemon=True).start()
        return self

    def _accept(self) -> None:
        while not self._stop.is_set():
            try:
                connection, _ = self._listener.accept()
            except (TimeoutError, OSError):
                continue
            self.connections += 1
            threading.Thread(target=self._stall, args=(connection,), daemon=True).start()

    def _stall(self, connection: socket.socket) -> None:
        with connection:
            connection.settimeout(1.0)
            try:
                connection.recv(65536)
                for byte in self.ANSWER if self.mode == "trickle" else b"":
                    if self._stop.wait(self.interval_s):
                        return
                    connection.sendall(bytes([byte]))
                self._stop.wait()
            except OSError:
                return

    def stop(self) -> None:
        self._stop.set()
        if self._listener is not None:
            self._listener.close()
            self._listener = None
