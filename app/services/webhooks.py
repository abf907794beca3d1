"""Decision webhooks: endpoints an admin registers, and the outbox their events go through.

An event (an assessment created, approved or rejected) is written to the outbox in the
same transaction as the change itself, once per endpoint that wants it: if the change
commits, its deliveries exist; if it rolls back, they do not. The sender
(``app.webhook_sender``) sends them afterwards, signed, and retries with exponential
backoff; every attempt is kept for the admin.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import hmac
import uuid
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any

from sqlalchemy import insert, select
from sqlalchemy.orm import Session
from standardwebhooks import Webhook

from app import limits
from app.db import insert_record
from app.metrics import count_assessment_event_on_commit
from app.models import WEBHOOK_EVENTS, Assessment, WebhookAttempt, WebhookDelivery, WebhookEndpoint, utcnow
from app.services import catalogue_cache
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import FieldProblem, InvalidInput, NotFound
from app.services.webhook_urls import URL_MAX_LENGTH as URL_MAX_LENGTH  # the schema's and the form's limit too
from app.services.webhook_urls import AddressPolicy, UnusableUrl, parsed_url, registration_refusal

SECRET_MIN_LENGTH = 16
SECRET_MAX_LENGTH = 200
DESCRIPTION_MAX_LENGTH = 200

# Standard Webhooks (https://www.standardwebhooks.com): what every delivery is signed with.
ID_HEADER = "webhook-id"
STANDARD_TIMESTAMP_HEADER = "webhook-timestamp"
STANDARD_SIGNATURE_HEADER = "webhook-signature"
# The in-house headers of 0.1, sent beside the standard ones until 0.3 (docs/webhooks.md).
SIGNATURE_HEADER = "Rollover-Signature"
TIMESTAMP_HEADER = "Rollover-Timestamp"
EVENT_ID_HEADER = "Rollover-Event-Id"
EVENT_TYPE_HEADER = "Rollover-Event-Type"
SIGNATURE_VERSION = "v1"

# A secret in the standard's form: "whsec_" and the base64 of the key's bytes.
STANDARD_SECRET_PREFIX = "whsec_"
STANDARD_KEY_BYTES = (24, 64)
TEST_EVENT = "webhook.test"
# How long a rotated-out secret keeps signing beside the new one, by default and at most [s].
ROTATION_OVERLAP_S = 24 * 3600
ROTATION_OVERLAP_MAX_S = 7 * 24 * 3600

_INSERT_DELIVERY = insert(WebhookDelivery.__table__)


@dataclass(frozen=True)
class EndpointValues:
    url: str
    events: tuple[str, ...]
    secret: str
    description: str = ""


@dataclass(frozen=True)
class DeliveryView:
    delivery: WebhookDelivery
    attempts: list[WebhookAttempt]


def _checked(values: EndpointValues, addresses: AddressPolicy) -> EndpointValues:
    problems = []
    url = (values.url or "").strip(" ")
    try:
        refusal = registration_refusal(parsed_url(url), addresses)
    except UnusableUrl as error:
        problems.append(FieldProblem("url", str(error)))
    else:
        if refusal:
            problems.append(FieldProblem("url", f"is refused: {refusal}"))
    events = tuple(dict.fromkeys(values.events or ()))
    if not events:
        problems.append(FieldProblem("events", f"choose at least one of {', '.join(WEBHOOK_EVENTS)}"))
    elif unknown := [event for event in events if event not in WEBHOOK_EVENTS]:
        problems.append(FieldProblem("events", f"unknown event {unknown[0]!r}; choose from {', '.join(WEBHOOK_EVENTS)}"))
    secret = values.secret or ""
    description = (values.description or "").strip()
    if reason := secret_problem(secret):
        problems.append(FieldProblem("secret", reason))
    if limits.has_control_characters(description):
        problems.append(FieldProblem("description", limits.CONTROL_CHARACTERS_REASON))
    elif len(description) > DESCRIPTION_MAX_LENGTH:
        problems.append(FieldProblem("description", f"must be at most {DESCRIPTION_MAX_LENGTH} characters"))
    if problems:
        raise InvalidInput(problems)
    return EndpointValues(url=url, events=events, secret=secret, description=description)


def secret_problem(secret: str) -> str | None:
    """Why ``secret`` cannot sign deliveries; None if it can."""
    if limits.has_control_characters(secret):
        return limits.CONTROL_CHARACTERS_REASON
    if not SECRET_MIN_LENGTH <= len(secret) <= SECRET_MAX_LENGTH:
        return f"must be {SECRET_MIN_LENGTH} to {SECRET_MAX_LENGTH} characters"
    if secret.startswith(STANDARD_SECRET_PREFIX):
        low, high = STANDARD_KEY_BYTES
        try:
            key = base64.b64decode(secret.removeprefix(STANDARD_SECRET_PREFIX), validate=True)
        except (binascii.Error, ValueError):
            return f"after {STANDARD_SECRET_PREFIX} must be base64"
        if not low <= len(key) <= high:
            return f"after {STANDARD_SECRET_PREFIX} must be the base64 of {low} to {high} bytes"
    return None


def signing_key(secret: str) -> bytes:
    """The HMAC key of a secret: a ``whsec_`` secret's decoded bytes, as the standard has
    it; any other secret's UTF-8 bytes."""
    if secret.startswith(STANDARD_SECRET_PREFIX):
        return base64.b64decode(secret.removeprefix(STANDARD_SECRET_PREFIX))
    return secret.encode()


def signing_secrets(secret: str, previous: str | None, previous_until: datetime | None,
                    now: datetime) -> tuple[str, ...]:
    """The secrets a delivery is signed with now: the current one, and during a rotation's
    overlap the previous one too."""
    if previous and previous_until is not None and _aware(previous_until) > now:
        return (secret, previous)
    return (secret,)


def _aware(moment: datetime) -> datetime:
    # SQLite gives back naive UTC.
    return moment if moment.tzinfo else moment.replace(tzinfo=UTC)


def delivery_headers(*, secrets: tuple[str, ...], event_id: str, event_type: str, timestamp: int,
                     body: bytes) -> dict[str, str]:
    """Every header of one attempt: the Standard Webhooks signature with each secret
    (space-separated, the current one first), and the in-house headers of 0.1."""
    signed_at = datetime.fromtimestamp(timestamp, tz=UTC)
    signatures = " ".join(Webhook(signing_key(secret)).sign(event_id, signed_at, body) for secret in secrets)
    return {
        "Content-Type": "application/json",
        ID_HEADER: event_id,
        STANDARD_TIMESTAMP_HEADER: str(timestamp),
        STANDARD_SIGNATURE_HEADER: signatures,
        EVENT_ID_HEADER: event_id,
        EVENT_TYPE_HEADER: event_type,
        TIMESTAMP_HEADER: str(timestamp),
        SIGNATURE_HEADER: signature(secrets[0], timestamp, body),
    }


def register_endpoint(session: Session, *, values: EndpointValues, addresses: AddressPolicy,
                      actor: Actor) -> WebhookEndpoint:
    """Admin: add an endpoint. It gets the events that happen from now on. A URL whose port
    or numeric host ``addresses`` refuses is refused now; a name is judged at send time."""
    actor.require_role("admin", "Registering a webhook endpoint")
    values = _checked(values, addresses)
    endpoint = WebhookEndpoint(
        url=values.url, events=list(values.events), secret=values.secret, description=values.description,
        active=True, created_by=actor.label,
    )
    insert_record(session, endpoint)
    record_event(
        session, action="webhook_endpoint.created", entity="webhook_endpoint", entity_id=endpoint.id, actor=actor,
        details={"url": endpoint.url, "events": endpoint.events},
    )
    return endpoint


def set_endpoint_active(session: Session, endpoint_id: int, *, active: bool, actor: Actor) -> WebhookEndpoint:
    """Admin: pause an endpoint (its deliveries wait) or resume it."""
    actor.require_role("admin", "Changing a webhook endpoint")
    endpoint = get_endpoint(session, endpoint_id)
    if endpoint.active != active:
        endpoint.active = active
        record_event(
            session, action="webhook_endpoint.resumed" if active else "webhook_endpoint.paused",
            entity="webhook_endpoint", entity_id=endpoint.id, actor=actor, details={"url": endpoint.url},
        )
    return endpoint


def rotate_secret(session: Session, endpoint_id: int, *, secret: str, overlap_s: float, actor: Actor) -> WebhookEndpoint:
    """Admin: sign with a new secret from now on, and with the old one beside it for
    ``overlap_s`` seconds, so that the receiver can switch at any time within it."""
    actor.require_role("admin", "Rotating a webhook secret")
    endpoint = get_endpoint(session, endpoint_id)
    problems = []
    if reason := secret_problem(secret or ""):
        problems.append(FieldProblem("secret", reason))
    elif secret == endpoint.secret:
        problems.append(FieldProblem("secret", "must differ from the current secret"))
    if not 0 <= overlap_s <= ROTATION_OVERLAP_MAX_S:
        problems.append(FieldProblem("overlap_seconds", f"must be 0 to {ROTATION_OVERLAP_MAX_S} seconds (7 days)"))
    if problems:
        raise InvalidInput(problems)
    until = utcnow() + timedelta(seconds=overlap_s)
    endpoint.previous_secret, endpoint.previous_secret_until = (endpoint.secret, until) if overlap_s > 0 else (None, None)
    endpoint.secret = secret
    record_event(
        session, action="webhook_endpoint.secret_rotated", entity="webhook_endpoint", entity_id=endpoint.id,
        actor=actor, details={"url": endpoint.url, "previous_secret_until": _timestamp(until) if overlap_s > 0 else None},
    )
    return endpoint


def rotation_ends_at(endpoint: WebhookEndpoint, now: datetime | None = None) -> datetime | None:
    """Until when the previous secret still signs; None when no rotation is under way."""
    if endpoint.previous_secret is None or endpoint.previous_secret_until is None:
        return None
    until = _aware(endpoint.previous_secret_until)
    return until if until > (now or utcnow()) else None


def send_test_event(session: Session, endpoint_id: int, *, actor: Actor) -> WebhookDelivery:
    """Admin: put a ``webhook.test`` event in the endpoint's outbox, to check the receiver
    and its signature check. It is sent like any other, even to a paused endpoint once resumed."""
    actor.require_role("admin", "Sending a test webhook event")
    endpoint = get_endpoint(session, endpoint_id)
    event_id = str(uuid.uuid4())
    payload = {
        "id": event_id, "type": TEST_EVENT, "occurred_at": _timestamp(utcnow()),
        "endpoint": {"id": endpoint.id, "href": f"/api/v1/webhooks/{endpoint.id}"},
    }
    delivery = WebhookDelivery(endpoint_id=endpoint.id, event_id=event_id, event_type=TEST_EVENT, payload=payload)
    insert_record(session, delivery)
    record_event(session, action="webhook_endpoint.test_sent", entity="webhook_endpoint", entity_id=endpoint.id,
                 actor=actor, details={"delivery_id": delivery.id})
    return delivery


def redeliver(session: Session, endpoint_id: int, delivery_id: int, *, actor: Actor) -> WebhookDelivery:
    """Admin: send a delivery again, now, whatever became of it. The receiver gets the same
    event (same ``webhook-id``), signed anew. A delivery that had used all its attempts
    gets one more; one that was delivered or is still pending gets the usual retries."""
    actor.require_role("admin", "Redelivering a webhook event")
    delivery = get_delivery(session, endpoint_id, delivery_id).delivery
    delivery.status = "pending"
    delivery.next_attempt_at = utcnow()
    record_event(session, action="webhook_delivery.redelivered", entity="webhook_delivery", entity_id=delivery.id,
                 actor=actor, details={"endpoint_id": endpoint_id, "event_id": delivery.event_id})
    return delivery


def get_endpoint(session: Session, endpoint_id: int) -> WebhookEndpoint:
    endpoint = session.get(WebhookEndpoint, endpoint_id) if limits.is_record_id(endpoint_id) else None
    if endpoint is None:
        raise NotFound(f"webhook endpoint {endpoint_id} does not exist")
    return endpoint


def list_endpoints(session: Session) -> list[WebhookEndpoint]:
    return list(session.scalars(select(WebhookEndpoint).order_by(WebhookEndpoint.id)).all())


def list_deliveries(session: Session, endpoint_id: int, *, limit: int = 50) -> list[DeliveryView]:
    """An endpoint's deliveries, newest first, each with its attempts in order."""
    get_endpoint(session, endpoint_id)
    deliveries = session.scalars(
        select(WebhookDelivery)
        .where(WebhookDelivery.endpoint_id == endpoint_id)
        .order_by(WebhookDelivery.id.desc())
        .limit(limit)
    ).all()
    return _with_attempts(session, deliveries)


def get_delivery(session: Session, endpoint_id: int, delivery_id: int) -> DeliveryView:
    get_endpoint(session, endpoint_id)
    delivery = session.get(WebhookDelivery, delivery_id) if limits.is_record_id(delivery_id) else None
    if delivery is None or delivery.endpoint_id != endpoint_id:
        raise NotFound(f"delivery {delivery_id} of webhook endpoint {endpoint_id} does not exist")
    [view] = _with_attempts(session, [delivery])
    return view


def _with_attempts(session: Session, deliveries) -> list[DeliveryView]:
    attempts: dict[int, list[WebhookAttempt]] = {delivery.id: [] for delivery in deliveries}
    if attempts:
        for attempt in session.scalars(
            select(WebhookAttempt)
            .where(WebhookAttempt.delivery_id.in_(attempts))
            .order_by(WebhookAttempt.delivery_id, WebhookAttempt.number)
        ):
            attempts[attempt.delivery_id].append(attempt)
    return [DeliveryView(delivery=delivery, attempts=attempts[delivery.id]) for delivery in deliveries]


def _timestamp(value: datetime | None) -> str | None:
    return None if value is None else value.isoformat().replace("+00:00", "Z")


def assessment_payload(event_id: str, event_type: str, assessment: Assessment) -> dict[str, Any]:
    """What a receiver gets: the event, and the assessment as it was at that moment."""
    results = assessment.results or {}
    return {
        "id": event_id,
        "type": event_type,
        "occurred_at": _timestamp(assessment.decided_at if event_type != "assessment.created" else assessment.created_at),
        "assessment": {
            "id": assessment.id,
            "href": f"/api/v1/assessments/{assessment.id}",
            "status": assessment.status,
            "category": assessment.category,
            "rule": assessment.rule,
            "reason": results.get("reason"),
            "tilt_margin_deg": assessment.tilt_margin_deg,
            "critical_bump_height_m": results.get("critical_bump_height_m"),
            "booking_ref": assessment.booking_ref,
            "trailer_type_id": assessment.trailer_type_id,
            "site_id": assessment.site_id,
            "cargo_id": assessment.cargo_id,
            "created_by": assessment.created_by,
            "created_at": _timestamp(assessment.created_at),
            "decided_by": assessment.decided_by,
            "decided_at": _timestamp(assessment.decided_at),
            "decision_comment": assessment.decision_comment,
        },
    }


def publish_assessment_event(session: Session, event_type: str, assessment: Assessment) -> None:
    """Write the event to the outbox for every active endpoint that wants it, in the
    caller's transaction, and count it in the metrics once that commits."""
    count_assessment_event_on_commit(session, event_type.removeprefix("assessment."), assessment.category)
    endpoint_ids = [endpoint_id for endpoint_id, events in _active_endpoints(session) if event_type in events]
    if not endpoint_ids:
        return
    event_id = str(uuid.uuid4())
    payload = assessment_payload(event_id, event_type, assessment)
    session.connection().execute(
        _INSERT_DELIVERY,
        [
            {"endpoint_id": endpoint_id, "event_id": event_id, "event_type": event_type, "payload": payload}
            for endpoint_id in endpoint_ids
        ],
    )


_SELECT_ACTIVE_ENDPOINTS = select(WebhookEndpoint.id, WebhookEndpoint.events).where(WebhookEndpoint.active)


def _active_endpoints(session: Session) -> tuple[tuple[int, tuple[str, ...]], ...]:
    """The active endpoints' ids with their events, kept in this process while no endpoint
    changes (app.services.catalogue_cache): every assessment asks."""
    return catalogue_cache.cached(session, "active webhook endpoints", lambda current: tuple(
        (endpoint_id, tuple(events)) for endpoint_id, events in current.connection().execute(_SELECT_ACTIVE_ENDPOINTS)))


def signature(secret: str, timestamp: int, body: bytes) -> str:
    """The ``Rollover-Signature`` header's value: HMAC-SHA256 of ``"{timestamp}." + body``."""
    digest = hmac.new(secret.encode(), f"{timestamp}.".encode() + body, hashlib.sha256).hexdigest()
    return f"{SIGNATURE_VERSION}={digest}"


def retry_delay_s(attempts_made: int, *, base_s: float, max_s: float) -> float:
    """How long to wait after the ``attempts_made``-th failed attempt [s]: base, 2·base,
    4·base, ..., never more than ``max_s``."""
    return min(max_s, base_s * 2.0 ** (attempts_made - 1))

