"""The webhook sender: delivers what the outbox holds, signed, with retries.

It runs as a thread of ``rollover serve`` (one per server, however many workers it has),
or on its own as ``rollover webhooks run``. Endpoints are served concurrently and
independently: a bounded pool of workers, at most one delivery in flight per endpoint, and
each endpoint's deliveries in the order they are due. An endpoint that hangs, trickles or
cannot be reached holds one worker for at most one attempt's deadline, never the others.

Several senders may run against one database (several machines). A worker takes a
delivery just before it sends it, by a conditional UPDATE that sets a lease
(``locked_until`` and a ``lease_token`` of its own) and counts the attempt; the result is
stored by an UPDATE that matches that token, so it only counts while the lease is held. A
sender that dies mid-way leaves a lease that runs out, after which another sender retries.
A delivery is therefore sent at least once; it is sent twice only when a sender dies (or
stalls past its lease) after the receiver accepted it and before the result was stored,
so receivers deduplicate on the event id.

A 2xx answer is a success. Anything else (another status, a refused connection, no answer
within the deadline, an address the policy refuses) is a failed attempt; the next one waits
base, 2·base, 4·base, ... up to the cap, each ±10 %, and after the last allowed attempt the
delivery is marked failed.

Every attempt has one deadline for everything: resolving, connecting, TLS, sending and the
answer. The network layer (httpcore) is given the time that is left for every single
socket operation, so a receiver that trickles one byte a second is cut off at the deadline
like one that never answers.
"""

from __future__ import annotations

import logging
import random
import socket
import ssl
import threading
import time
import uuid
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta

import httpcore
import httpx
import orjson
from sqlalchemy import bindparam, func, insert, or_, select, update
from sqlalchemy.orm import Session, sessionmaker

from app import metrics
from app.models import WebhookAttempt, WebhookDelivery, WebhookEndpoint, utcnow
from app.services import webhooks
from app.services.assessments import software_version
from app.services.webhook_urls import (
    AddressPolicy,
    RefusedAddress,
    UnusableUrl,
    parsed_url,
    port_of,
    resolve,
)

logger = logging.getLogger(__name__)

# Longer than any one attempt can take (its deadline), so a lease never runs out while its
# sender works, unless the database itself stalls that long.
LEASE_MARGIN_S = 30.0
# An answer's body is read up to this much, so that the connection can be kept; the
# status is all that counts.
_ANSWER_READ_LIMIT = 64 * 1024
# How many of an endpoint's due deliveries one worker takes in turn before the
# sender looks again.
BATCH_PER_ENDPOINT = 50
# Retries are spread by this fraction either way, so that endpoints that failed together
# do not all come back at the same second.
RETRY_JITTER = 0.1


@dataclass(frozen=True)
class RetryPolicy:
    base_s: float
    max_s: float
    max_attempts: int
    jitter: float = RETRY_JITTER

    @classmethod
    def from_settings(cls, settings) -> "RetryPolicy":
        return cls(
            base_s=settings.webhook_retry_base_seconds,
            max_s=settings.webhook_retry_max_seconds,
            max_attempts=settings.webhook_max_attempts,
        )

    def delay_after(self, attempts_made: int) -> float:
        scheduled = webhooks.retry_delay_s(attempts_made, base_s=self.base_s, max_s=self.max_s)
        return scheduled * random.uniform(1.0 - self.jitter, 1.0 + self.jitter)


@dataclass(frozen=True)
class _Outcome:
    status_code: int | None
    succeeded: bool
    error: str | None
    duration_ms: float


class AttemptTimedOut(Exception):
    """The attempt's deadline passed."""


def generic_reason(error: BaseException) -> str:
    """What the delivery log says about a failed attempt: the kind of failure, never the
    library's text, which would tell an admin what listens where."""
    if isinstance(error, UnusableUrl):
        return "invalid URL"
    if isinstance(error, RefusedAddress):
        return f"refused: {error}"
    if isinstance(error, socket.gaierror):
        return "could not resolve the name"
    if isinstance(error, (AttemptTimedOut, httpcore.TimeoutException, httpx.TimeoutException, TimeoutError)):
        return "timed out"
    if isinstance(error, (httpcore.NetworkError, httpcore.ProtocolError, httpx.TransportError, OSError)):
        return "could not connect"
    return "could not send"


def status_reason(status_code: int) -> str:
    return f"HTTP {status_code // 100}xx"


class _Deadline:
    def __init__(self, seconds: float) -> None:
        self._at = time.monotonic() + seconds

    def left(self, timeout: float | None = None) -> float:
        """The time a socket operation may take: what is left, at most ``timeout`` [s]."""
        remaining = self._at - time.monotonic()
        if remaining <= 0:
            raise AttemptTimedOut()
        return remaining if timeout is None else min(timeout, remaining)


class _DeadlineStream(httpcore.NetworkStream):
    def __init__(self, stream: httpcore.NetworkStream, backend: "_GuardedBackend") -> None:
        self._stream = stream
        self._backend = backend

    def read(self, max_bytes: int, timeout: float | None = None) -> bytes:
        return self._stream.read(max_bytes, self._backend.deadline.left(timeout))

    def write(self, buffer: bytes, timeout: float | None = None) -> None:
        self._stream.write(buffer, self._backend.deadline.left(timeout))

    def close(self) -> None:
        self._stream.close()

    def start_tls(self, ssl_context: ssl.SSLContext, server_hostname: str | None = None,
                  timeout: float | None = None) -> httpcore.NetworkStream:
        tls = self._stream.start_tls(ssl_context, server_hostname, self._backend.deadline.left(timeout))
        return _DeadlineStream(tls, self._backend)

    def get_extra_info(self, info: str):
        return self._stream.get_extra_info(info)


class _GuardedBackend(httpcore.NetworkBackend):
    """httpcore's sockets, connected to the address that was checked (the name is not looked
    up again, so DNS rebinding cannot switch it) and bounded by the attempt's deadline. TLS
    still checks the certificate against the URL's host name."""

    def __init__(self) -> None:
        self._sockets = httpcore.SyncBackend()
        self.deadline = _Deadline(0.0)
        self.address: str | None = None

    def connect_tcp(self, host: str, port: int, timeout: float | None = None, local_address: str | None = None,
                    socket_options=None) -> httpcore.NetworkStream:
        if self.address is None:
            raise RefusedAddress("no checked address")
        stream = self._sockets.connect_tcp(self.address, port, self.deadline.left(timeout), local_address,
                                           socket_options)
        return _DeadlineStream(stream, self)

    def connect_unix_socket(self, path: str, timeout: float | None = None, socket_options=None):
        raise RefusedAddress("unix sockets are not webhook addresses")

    def sleep(self, seconds: float) -> None:
        time.sleep(seconds)


class _Connections:
    """One worker's keep-alive connections. Each worker thread has its own, so the checked
    address and the deadline never leak from one attempt to another."""

    def __init__(self, addresses: AddressPolicy) -> None:
        self._addresses = addresses
        self._backend = _GuardedBackend()
        self._pool = httpcore.ConnectionPool(network_backend=self._backend, max_connections=64,
                                             keepalive_expiry=30.0, retries=0)
        self._user_agent = f"rollover-webhooks/{software_version()}".encode()

    def post(self, url: httpx.URL, body: bytes, headers: dict[str, str], timeout_s: float) -> int:
        deadline = _Deadline(timeout_s)
        self._backend.deadline = deadline
        port = port_of(url)
        self._backend.address = None  # until this attempt's answer is checked
        self._backend.address = str(resolve(url.host, port, self._addresses))
        deadline.left()
        request_headers = [
            (b"Host", url.netloc), (b"User-Agent", self._user_agent), (b"Content-Length", str(len(body)).encode()),
            *((name.encode(), value.encode()) for name, value in headers.items()),
        ]
        target = httpcore.URL(scheme=url.raw_scheme, host=url.raw_host, port=port, target=url.raw_path)
        per_operation = deadline.left()
        extensions = {"timeout": {"connect": per_operation, "read": per_operation, "write": per_operation,
                                  "pool": per_operation}}
        with self._pool.stream("POST", target, headers=request_headers, content=body, extensions=extensions) as answer:
            read = 0
            for chunk in answer.iter_stream():
                read += len(chunk)
                if read > _ANSWER_READ_LIMIT:
                    break
            return answer.status

    def close(self) -> None:
        self._pool.close()


_OUTBOX = WebhookDelivery.__table__
_LEASE_FREE = or_(_OUTBOX.c.locked_until.is_(None), _OUTBOX.c.locked_until < bindparam("now"))
# Built once: building a statement costs more than running it.
_CLAIM = (
    update(_OUTBOX)
    .where(_OUTBOX.c.id == bindparam("delivery_id"), _OUTBOX.c.status == "pending",
           _OUTBOX.c.next_attempt_at <= bindparam("due_by"), _LEASE_FREE)
    .values(locked_until=bindparam("lease_until"), lease_token=bindparam("token"), attempts=_OUTBOX.c.attempts + 1)
    .returning(_OUTBOX.c.attempts, _OUTBOX.c.event_id, _OUTBOX.c.event_type, _OUTBOX.c.payload)
)
_HELD = (_OUTBOX.c.id == bindparam("delivery_id")) & (_OUTBOX.c.lease_token == bindparam("token")) & (
    _OUTBOX.c.locked_until >= bindparam("now"))
_COMPLETE = {
    "delivered": update(_OUTBOX).where(_HELD).values(
        status="delivered", delivered_at=bindparam("now"), last_error=None, locked_until=None, lease_token=None),
    "failed": update(_OUTBOX).where(_HELD).values(
        status="failed", last_error=bindparam("error"), locked_until=None, lease_token=None),
    "pending": update(_OUTBOX).where(_HELD).values(
        status="pending", next_attempt_at=bindparam("retry_at"), last_error=bindparam("error"), locked_until=None,
        lease_token=None),
}
_RECORD_ATTEMPT = insert(WebhookAttempt.__table__)


@dataclass(frozen=True)
class _EndpointBatch:
    """The next due deliveries of one endpoint, in order, and what signing them needs."""

    endpoint_id: int
    url: str
    secrets: tuple[str, ...]
    delivery_ids: tuple[int, ...]


@dataclass(frozen=True)
class _Claimed:
    delivery_id: int
    token: str
    number: int
    event_id: str
    event_type: str
    payload: dict


class WebhookSender:
    def __init__(
        self, session_factory: sessionmaker[Session], *, policy: RetryPolicy, timeout_s: float,
        addresses: AddressPolicy | None = None, workers: int = 16,
    ) -> None:
        self._session_factory = session_factory
        self._engine = session_factory.kw["bind"]
        self._policy = policy
        self._timeout_s = timeout_s
        self._addresses = addresses or AddressPolicy()
        self._workers = workers
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="webhook-worker")
        self._local = threading.local()
        self._all_connections: list[_Connections] = []
        self._connections_lock = threading.Lock()

    def close(self) -> None:
        self._pool.shutdown(wait=True)
        with self._connections_lock:
            for connections in self._all_connections:
                connections.close()
            self._all_connections.clear()

    # Choosing what to send -------------------------------------------------------------

    def _due_batches(self, *, due_by: datetime, busy: set[int], limit: int) -> list[_EndpointBatch]:
        """Up to ``limit`` endpoints' next due deliveries (each at most ``BATCH_PER_ENDPOINT``,
        earliest first), the endpoints whose first is due earliest first. An endpoint whose
        first due delivery is held by a lease (in flight here or at another sender) waits,
        so that its order is kept."""
        ranked = (
            select(
                WebhookDelivery.id, WebhookDelivery.endpoint_id, WebhookDelivery.next_attempt_at,
                WebhookDelivery.locked_until,
                func.row_number().over(
                    partition_by=WebhookDelivery.endpoint_id,
                    order_by=(WebhookDelivery.next_attempt_at, WebhookDelivery.id),
                ).label("place"),
            )
            .join(WebhookEndpoint, WebhookEndpoint.id == WebhookDelivery.endpoint_id)
            .where(WebhookDelivery.status == "pending", WebhookDelivery.next_attempt_at <= due_by,
                   WebhookEndpoint.active)
            .subquery()
        )
        now = utcnow()
        query = (
            select(ranked.c.endpoint_id, ranked.c.id, ranked.c.place, ranked.c.locked_until, ranked.c.next_attempt_at)
            .where(ranked.c.place <= BATCH_PER_ENDPOINT)
            .order_by(ranked.c.endpoint_id, ranked.c.place)
        )
        with self._session_factory() as session:
            chosen: dict[int, list[int]] = {}
            first_due: dict[int, tuple[datetime, int]] = {}
            skipped = set(busy)
            for endpoint_id, delivery_id, place, locked_until, next_attempt_at in session.execute(query):
                if endpoint_id in skipped:
                    continue
                if place == 1:
                    if locked_until is not None and _aware(locked_until) >= now:
                        skipped.add(endpoint_id)
                        continue
                    first_due[endpoint_id] = (_aware(next_attempt_at), delivery_id)
                chosen.setdefault(endpoint_id, []).append(delivery_id)
            order = sorted(first_due, key=first_due.__getitem__)[:limit]
            endpoints = {
                endpoint.id: endpoint
                for endpoint in session.execute(
                    select(WebhookEndpoint.id, WebhookEndpoint.url, WebhookEndpoint.secret,
                           WebhookEndpoint.previous_secret, WebhookEndpoint.previous_secret_until)
                    .where(WebhookEndpoint.id.in_(order))
                )
            } if order else {}
        return [
            _EndpointBatch(
                endpoint_id=endpoint_id, url=endpoints[endpoint_id].url,
                secrets=webhooks.signing_secrets(endpoints[endpoint_id].secret, endpoints[endpoint_id].previous_secret,
                                                 endpoints[endpoint_id].previous_secret_until, now),
                delivery_ids=tuple(chosen[endpoint_id]),
            )
            for endpoint_id in order
        ]

    # One attempt -----------------------------------------------------------------------

    def _claim(self, connection, delivery_id: int, due_by: datetime) -> _Claimed | None:
        """Lease the delivery and count the attempt, just before sending it; None if it is
        no longer pending, not due, or held by another sender."""
        now = utcnow()
        token = uuid.uuid4().hex
        row = connection.execute(_CLAIM, {
            "delivery_id": delivery_id, "due_by": due_by, "now": now, "token": token,
            "lease_until": now + timedelta(seconds=self._timeout_s + LEASE_MARGIN_S),
        }).one_or_none()
        if row is None:
            return None
        return _Claimed(delivery_id=delivery_id, token=token, number=row.attempts, event_id=row.event_id,
                        event_type=row.event_type, payload=row.payload)

    def _connections(self) -> _Connections:
        connections = getattr(self._local, "connections", None)
        if connections is None:
            connections = self._local.connections = _Connections(self._addresses)
            with self._connections_lock:
                self._all_connections.append(connections)
        return connections

    def _post(self, url: str, body: bytes, headers: dict[str, str]) -> int:
        return self._connections().post(parsed_url(url), body, headers, self._timeout_s)

    def _send(self, batch: _EndpointBatch, claimed: _Claimed) -> _Outcome:
        started = time.perf_counter()
        try:
            body = orjson.dumps(claimed.payload)
            headers = webhooks.delivery_headers(
                secrets=batch.secrets, event_id=claimed.event_id, event_type=claimed.event_type,
                timestamp=int(time.time()), body=body,
            )
            status_code = self._post(batch.url, body, headers)
        except Exception as error:
            # Whatever one endpoint raises is its own failed attempt, never the round's.
            return _Outcome(None, False, generic_reason(error), (time.perf_counter() - started) * 1000)
        duration_ms = (time.perf_counter() - started) * 1000
        if 200 <= status_code < 300:
            return _Outcome(status_code, True, None, duration_ms)
        return _Outcome(status_code, False, status_reason(status_code), duration_ms)

    def _complete(self, connection, claimed: _Claimed, outcome: _Outcome) -> str | None:
        """Store the attempt and what follows from it, if the lease is still held; the
        result for the metrics, or None when the lease was lost."""
        now = utcnow()
        if outcome.succeeded:
            status = "delivered"
        elif claimed.number >= self._policy.max_attempts:
            status = "failed"
        else:
            status = "pending"
        held = connection.execute(_COMPLETE[status], {
            "delivery_id": claimed.delivery_id, "token": claimed.token, "now": now, "error": outcome.error,
            "retry_at": now + timedelta(seconds=self._policy.delay_after(claimed.number)),
        }).rowcount
        if held != 1:
            return None
        connection.execute(_RECORD_ATTEMPT, {
            "delivery_id": claimed.delivery_id, "number": claimed.number, "at": now,
            "duration_ms": outcome.duration_ms, "status_code": outcome.status_code,
            "succeeded": outcome.succeeded, "error": outcome.error,
        })
        return {"delivered": "delivered", "failed": "given_up", "pending": "retry"}[status]

    def _log(self, claimed: _Claimed, outcome: _Outcome, result: str | None) -> None:
        context = {"delivery_id": claimed.delivery_id, "event_id": claimed.event_id}
        if result is None:
            logger.warning("webhook %s %s: attempt %d: the lease ran out before its result was stored; "
                           "another sender has the delivery", claimed.event_type, claimed.event_id, claimed.number,
                           extra=context)
            return
        metrics.record_webhook_attempt(result)
        log = logger.info if outcome.succeeded else logger.warning
        log("webhook %s %s: attempt %d: %s", claimed.event_type, claimed.event_id, claimed.number,
            result if outcome.succeeded else f"{outcome.error}; {result}", extra=context)

    def _serve_endpoint(self, batch: _EndpointBatch, due_by: datetime, stop: threading.Event | None) -> int:
        """One worker's turn at one endpoint: its batch in order, until the end, a failed
        attempt (the rest wait their retry behind it, not a worker each), a delivery another
        sender holds, or ``stop``. Each result is stored in the transaction that leases the
        next delivery, just before that one is sent."""
        delivered = 0
        upcoming = iter(batch.delivery_ids)
        with self._engine.begin() as connection:
            claimed = self._claim(connection, next(upcoming), due_by)
        while claimed is not None:
            outcome = self._send(batch, claimed)
            following = next(upcoming, None) if outcome.succeeded and not (stop and stop.is_set()) else None
            with self._engine.begin() as connection:
                result = self._complete(connection, claimed, outcome)
                lease_held = result is not None
                next_claimed = self._claim(connection, following, due_by) if lease_held and following else None
            self._log(claimed, outcome, result)
            if not (outcome.succeeded and lease_held):
                break
            delivered += 1
            claimed = next_claimed
        return delivered

    # Rounds ----------------------------------------------------------------------------

    def _serve(self, stop: threading.Event | None, poll_s: float) -> int:
        """Keep the workers busy, one endpoint each. With ``stop`` None: until nothing that
        was due when it started is left; else until ``stop`` is set."""
        started = utcnow()
        in_flight: dict[Future, int] = {}
        delivered = 0

        def collect(futures) -> None:
            nonlocal delivered
            for future in futures:
                in_flight.pop(future, None)
                try:
                    delivered += future.result()
                except Exception:
                    # The database may be briefly unreachable; the outbox keeps everything.
                    logger.exception("webhook sender: an attempt could not be stored; it is retried")

        try:
            while stop is None or not stop.is_set():
                free = self._workers - len(in_flight)
                if free > 0:
                    due_by = started if stop is None else utcnow()
                    for batch in self._due_batches(due_by=due_by, busy=set(in_flight.values()), limit=free):
                        future = self._pool.submit(self._serve_endpoint, batch, due_by, stop)
                        in_flight[future] = batch.endpoint_id
                if not in_flight:
                    if stop is None:
                        break
                    stop.wait(poll_s)
                    continue
                done, _ = wait(in_flight, timeout=None if stop is None else poll_s, return_when=FIRST_COMPLETED)
                collect(done)
        finally:
            collect(wait(list(in_flight)).done)
        return delivered

    def deliver_due(self) -> int:
        """Send every delivery that is due now, each endpoint's in order; how many were delivered."""
        return self._serve(None, 0.0)

    def run(self, stop: threading.Event, poll_s: float) -> None:
        """Deliver until ``stop`` is set, looking for due deliveries at least every ``poll_s`` seconds."""
        while not stop.is_set():
            try:
                self._serve(stop, poll_s)
            except Exception:
                # The database may be briefly unreachable; the outbox keeps everything.
                logger.exception("webhook sender: a round failed; retrying in %g s", poll_s)
                stop.wait(poll_s)


def _aware(moment: datetime) -> datetime:
    # SQLite gives back naive UTC.
    return moment if moment.tzinfo else moment.replace(tzinfo=UTC)


def sender_for(settings) -> tuple[WebhookSender, Callable[[], None]]:
    """A sender on its own engine for ``settings``, and the function that disposes of both."""
    from app.db import create_db_engine, create_session_factory

    engine = create_db_engine(settings.database_url, sqlite_busy_timeout_ms=settings.sqlite_busy_timeout_ms)
    metrics.count_database_errors(engine)
    sender = WebhookSender(
        create_session_factory(engine), policy=RetryPolicy.from_settings(settings),
        timeout_s=settings.webhook_timeout_seconds, addresses=AddressPolicy.from_settings(settings),
        workers=settings.webhook_workers,
    )

    def dispose() -> None:
        sender.close()
        engine.dispose()

    return sender, dispose


class SenderThread:
    """The sender as a background thread of ``rollover serve``."""

    def __init__(self, settings) -> None:
        self._sender, self._dispose = sender_for(settings)
        self._stop = threading.Event()
        self._thread = threading.Thread(
            target=self._sender.run, args=(self._stop, settings.webhook_poll_seconds),
            name="webhook-sender", daemon=True,
        )

    def start(self) -> "SenderThread":
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 15.0) -> None:
        self._stop.set()
        self._thread.join(timeout_s)
        self._dispose()
