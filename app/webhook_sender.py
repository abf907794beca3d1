"""The webhook sender: delivers what the outbox holds, signed, with retries.

It runs as a thread of ``rollover serve`` (one per server, however many workers it has),
or on its own as ``rollover webhooks run``. Several senders may run against one database
(several machines): each takes a delivery by a conditional UPDATE that sets a lease
(``locked_until``), so only one sends it at a time, and a sender that dies mid-way leaves
a lease that runs out, after which another sender retries. A delivery is therefore sent
at least once; it is sent twice only when a sender dies after the receiver accepted it and
before the result was stored, so receivers deduplicate on the event id.

A 2xx answer is a success. Anything else (another status, a refused connection, no answer
within the timeout) is a failed attempt; the next one waits base, 2·base, 4·base, ... up
to the cap, and after the last allowed attempt the delivery is marked failed.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import timedelta

import httpx
import orjson
from sqlalchemy import insert, or_, select, update
from sqlalchemy.orm import Session, sessionmaker

from app import metrics
from app.models import WebhookAttempt, WebhookDelivery, WebhookEndpoint, utcnow
from app.services import webhooks
from app.services.assessments import software_version
from app.services.webhook_urls import UnusableUrl, parsed_url

logger = logging.getLogger(__name__)

BATCH_SIZE = 20
# Longer than any one attempt can take, so a lease never runs out while its sender works.
LEASE_MARGIN_S = 30.0


@dataclass(frozen=True)
class RetryPolicy:
    base_s: float
    max_s: float
    max_attempts: int

    @classmethod
    def from_settings(cls, settings) -> "RetryPolicy":
        return cls(
            base_s=settings.webhook_retry_base_seconds,
            max_s=settings.webhook_retry_max_seconds,
            max_attempts=settings.webhook_max_attempts,
        )

    def delay_after(self, attempts_made: int) -> float:
        return webhooks.retry_delay_s(attempts_made, base_s=self.base_s, max_s=self.max_s)


@dataclass(frozen=True)
class _Outcome:
    status_code: int | None
    succeeded: bool
    error: str | None
    duration_ms: float


def generic_reason(error: BaseException) -> str:
    """What the delivery log says about a failed attempt: the kind of failure, never the
    library's text, which would tell an admin what listens where."""
    if isinstance(error, UnusableUrl):
        return "invalid URL"
    if isinstance(error, httpx.TimeoutException):
        return "timed out"
    if isinstance(error, (httpx.ConnectError, OSError)):
        return "could not connect"
    return "could not send"


class WebhookSender:
    def __init__(
        self, session_factory: sessionmaker[Session], *, policy: RetryPolicy, timeout_s: float,
        http: httpx.Client | None = None,
    ) -> None:
        self._session_factory = session_factory
        self._policy = policy
        self._timeout_s = timeout_s
        self._http = http or httpx.Client(
            timeout=timeout_s, follow_redirects=False,
            headers={"User-Agent": f"rollover-webhooks/{software_version()}"},
        )

    def close(self) -> None:
        self._http.close()

    def _claim_due(self) -> list[int]:
        """Take up to a batch of due deliveries of active endpoints, each with a fresh lease."""
        now = utcnow()
        free = or_(WebhookDelivery.locked_until.is_(None), WebhookDelivery.locked_until < now)
        with self._session_factory.begin() as session:
            due = session.scalars(
                select(WebhookDelivery.id)
                .join(WebhookEndpoint, WebhookEndpoint.id == WebhookDelivery.endpoint_id)
                .where(WebhookDelivery.status == "pending", WebhookDelivery.next_attempt_at <= now, free,
                       WebhookEndpoint.active)
                .order_by(WebhookDelivery.next_attempt_at, WebhookDelivery.id)
                .limit(BATCH_SIZE)
            ).all()
        claimed = []
        lease_until = now + timedelta(seconds=self._timeout_s + LEASE_MARGIN_S)
        for delivery_id in due:
            # One short transaction per claim: SQLite's write lock is held only briefly.
            with self._session_factory.begin() as session:
                taken = session.execute(
                    update(WebhookDelivery)
                    .where(WebhookDelivery.id == delivery_id, WebhookDelivery.status == "pending", free)
                    .values(locked_until=lease_until)
                    .execution_options(synchronize_session=False)
                ).rowcount
            if taken == 1:
                claimed.append(delivery_id)
        return claimed

    def _post(self, url: str, body: bytes, headers: dict[str, str]) -> httpx.Response:
        return self._http.post(parsed_url(url), content=body, headers=headers)

    def _send(self, url: str, secret: str, delivery: WebhookDelivery) -> _Outcome:
        body = orjson.dumps(delivery.payload)
        timestamp = int(time.time())
        headers = {
            "Content-Type": "application/json",
            webhooks.EVENT_ID_HEADER: delivery.event_id,
            webhooks.EVENT_TYPE_HEADER: delivery.event_type,
            webhooks.TIMESTAMP_HEADER: str(timestamp),
            webhooks.SIGNATURE_HEADER: webhooks.signature(secret, timestamp, body),
        }
        started = time.perf_counter()
        try:
            response = self._post(url, body, headers)
        except Exception as error:
            # Whatever one endpoint raises is its own failed attempt, never the round's.
            return _Outcome(None, False, generic_reason(error), (time.perf_counter() - started) * 1000)
        duration_ms = (time.perf_counter() - started) * 1000
        if 200 <= response.status_code < 300:
            return _Outcome(response.status_code, True, None, duration_ms)
        return _Outcome(response.status_code, False, f"HTTP {response.status_code}", duration_ms)

    def _deliver(self, delivery_id: int) -> bool:
        with self._session_factory() as session:
            delivery = session.get(WebhookDelivery, delivery_id)
            endpoint = session.get(WebhookEndpoint, delivery.endpoint_id)
            url, secret = endpoint.url, endpoint.secret
            session.expunge_all()
        outcome = self._send(url, secret, delivery)
        number = delivery.attempts + 1
        now = utcnow()
        if outcome.succeeded:
            values = {"status": "delivered", "delivered_at": now, "last_error": None}
        elif number >= self._policy.max_attempts:
            values = {"status": "failed", "last_error": outcome.error}
        else:
            retry_at = now + timedelta(seconds=self._policy.delay_after(number))
            values = {"status": "pending", "next_attempt_at": retry_at, "last_error": outcome.error}
        with self._session_factory.begin() as session:
            session.execute(
                insert(WebhookAttempt.__table__),
                {"delivery_id": delivery_id, "number": number, "at": now, "duration_ms": outcome.duration_ms,
                 "status_code": outcome.status_code, "succeeded": outcome.succeeded, "error": outcome.error},
            )
            session.execute(
                update(WebhookDelivery)
                .where(WebhookDelivery.id == delivery_id)
                .values(attempts=number, locked_until=None, **values)
                .execution_options(synchronize_session=False)
            )
        result = {"delivered": "delivered", "failed": "given_up", "pending": "retry"}[values["status"]]
        metrics.record_webhook_attempt(result)
        log = logger.info if outcome.succeeded else logger.warning
        log("webhook %s %s to %s: attempt %d: %s", delivery.event_type, delivery.event_id, url, number,
            result if outcome.succeeded else f"{outcome.error}; {result}",
            extra={"delivery_id": delivery_id, "event_id": delivery.event_id})
        return outcome.succeeded

    def deliver_due(self) -> int:
        """Send every delivery that is due now; how many were delivered."""
        return sum(self._deliver(delivery_id) for delivery_id in self._claim_due())

    def run(self, stop: threading.Event, poll_s: float) -> None:
        """Deliver until ``stop`` is set, looking for due deliveries every ``poll_s`` seconds."""
        while not stop.is_set():
            try:
                self.deliver_due()
            except Exception:
                # The database may be briefly unreachable; the outbox keeps everything.
                logger.exception("webhook sender: a round failed; retrying in %g s", poll_s)
            stop.wait(poll_s)


def sender_for(settings) -> tuple[WebhookSender, Callable[[], None]]:
    """A sender on its own engine for ``settings``, and the function that disposes of both."""
    from app.db import create_db_engine, create_session_factory

    engine = create_db_engine(settings.database_url, sqlite_busy_timeout_ms=settings.sqlite_busy_timeout_ms)
    metrics.count_database_errors(engine)
    sender = WebhookSender(
        create_session_factory(engine), policy=RetryPolicy.from_settings(settings),
        timeout_s=settings.webhook_timeout_seconds,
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
