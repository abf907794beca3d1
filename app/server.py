"""How ``rollover serve`` runs uvicorn: timeouts for slow or silent clients, and the check
that a development secret is never served beyond this machine.

uvicorn closes an idle keep-alive connection after ``timeout_keep_alive`` seconds, but it
waits for a request's headers forever: a client that opens connections and sends nothing,
or half a request line, holds them until the server's file descriptors run out. The
protocol below closes a connection whose request headers are not complete within
``ROLLOVER_HEADER_TIMEOUT_SECONDS`` of the connection opening or of the request's first
byte.

Each server process also sets its C library's allocator thresholds
(``ROLLOVER_ALLOCATOR_*``; :func:`tune_allocator`).
"""

from __future__ import annotations

import asyncio
import ctypes
import ctypes.util
import ipaddress
import json
import logging
import uuid
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from app.settings import Settings, get_settings

logger = logging.getLogger(__name__)

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
"""mallopt(3) parameters, as glibc's malloc.h numbers them."""


def tune_allocator(settings: Settings) -> bool:
    """Set glibc's mmap and trim thresholds from the settings, for this process.

    Returns whether they were set: False where either threshold is 0 (both are left as the
    C library has them) or the C library is not glibc (mallopt is glibc's).
    """
    wanted = ((_M_MMAP_THRESHOLD, settings.allocator_mmap_threshold_bytes),
              (_M_TRIM_THRESHOLD, settings.allocator_trim_threshold_bytes))
    if not all(value for _, value in wanted):
        return False
    try:
        mallopt = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").mallopt
    except (OSError, AttributeError):
        logger.info("the C library has no mallopt; its allocator keeps its own thresholds")
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    return all(mallopt(parameter, value) == 1 for parameter, value in wanted)


class HeaderTimeoutProtocol(HttpToolsProtocol):
    """uvicorn's HTTP/1.1 protocol, with a deadline for each request's headers.

    The timeout comes from the settings of the process, so that worker processes, which
    import this class by name, use the same one."""

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._header_timeout_s = get_settings().header_timeout_seconds
        self._header_deadline: asyncio.TimerHandle | None = None
        self._arm_header_deadline()

    def _arm_header_deadline(self) -> None:
        self._cancel_header_deadline()
        self._header_deadline = self.loop.call_later(self._header_timeout_s, self._headers_too_slow)

    def _cancel_header_deadline(self) -> None:
        deadline = getattr(self, "_header_deadline", None)
        if deadline is not None:
            deadline.cancel()
            self._header_deadline = None

    def _headers_too_slow(self) -> None:
        self._header_deadline = None
        if not self.transport.is_closing():
            self.transport.close()

    def on_message_begin(self) -> None:
        super().on_message_begin()
        self._arm_header_deadline()

    def on_headers_complete(self) -> None:
        self._cancel_header_deadline()
        super().on_headers_complete()

    def connection_lost(self, exc: Exception | None) -> None:
        self._cancel_header_deadline()
        super().connection_lost(exc)

    def send_400_response(self, msg: str) -> None:
        """A request that is not HTTP/1.1 at all (a broken request line or header) gets the
        API's one error shape, not uvicorn's plain text: no route ever sees it."""
        body = json.dumps({"error": {"status": 400, "code": "bad_request",
                                     "message": f"the request is not valid HTTP/1.1 ({msg})", "fields": []}}).encode()
        head = [b"HTTP/1.1 400 Bad Request\r\n"]
        for name, value in self.server_state.default_headers:
            head.append(name + b": " + value + b"\r\n")
        head.append(b"x-request-id: " + uuid.uuid4().hex.encode() + b"\r\n")
        head.append(b"content-type: application/json\r\ncontent-length: " + str(len(body)).encode()
                    + b"\r\nconnection: close\r\n\r\n")
        self.transport.write(b"".join(head) + body)
        self.transport.close()


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


class UnsafeToServe(Exception):
    """The settings must not be served on the requested address."""


def check_safe_to_serve(settings: Settings, host: str) -> None:
    """Refuse a non-loopback address with the development secret: anyone who has read the
    source could forge an admin session. (On loopback the app warns when it starts.)"""
    if settings.uses_development_secret and not is_loopback(host):
        raise UnsafeToServe(
            f"refusing to serve on {host}: ROLLOVER_SECRET_KEY is the development value, with which "
            "anyone can forge a session. Set it to a private random value "
            "(python -c 'import secrets; print(secrets.token_urlsafe(32))')."
        )


def uvicorn_options(settings: Settings) -> dict[str, Any]:
    return {
        "http": HeaderTimeoutProtocol,
        "timeout_keep_alive": settings.keep_alive_timeout_seconds,
        # uvicorn would believe X-Forwarded-For from 127.0.0.1; the app decides instead,
        # from ROLLOVER_TRUSTED_PROXIES (app/proxies.py).
        "proxy_headers": False,
    }
