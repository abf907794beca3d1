from fastapi import APIRouter, FastAPI, Query, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import AdminActor, IdempotencyKey, PathId, SessionDep, SettingsDep
from app.api.idempotent import creating, once
from app.api.routing import ApiRoute
from app.schemas import (
    AssessmentEvent,
    TestEvent,
    WebhookDeliveryOut,
    WebhookEndpointChange,
    WebhookEndpointIn,
    WebhookEndpointOut,
    WebhookSecretRotation,
    webhook_delivery_out,
    webhook_endpoint_out,
)
from app.services import webhooks
from app.services.webhook_urls import AddressPolicy

router = APIRouter(prefix="/webhooks", tags=["webhooks"], route_class=ApiRoute)


@router.get("", response_model=list[WebhookEndpointOut], summary="Registered webhook endpoints (admin)",
            responses=with_headers(reading(403, parameters=False), 200, "ETag"))
def list_webhooks(session: SessionDep, actor: AdminActor) -> list[WebhookEndpointOut]:
    return [webhook_endpoint_out(endpoint) for endpoint in webhooks.list_endpoints(session)]


@router.post(
    "",
    response_model=WebhookEndpointOut,
    status_code=status.HTTP_201_CREATED,
    summary="Register a webhook endpoint (admin)",
    description="The endpoint gets the chosen events that happen from now on, each signed "
    "with the secret by the Standard Webhooks scheme (see docs/webhooks.md for the payload and "
    "the signature check).",
    responses=creating(errors(400, 401, 403, 409, 413, 415, 422, conflict=IDEMPOTENCY_CONFLICT), WebhookEndpointOut),
)
def create_webhook(
    body: WebhookEndpointIn, session: SessionDep, actor: AdminActor, settings: SettingsDep, response: Response,
    idempotency_key: IdempotencyKey = None,
) -> WebhookEndpointOut:
    def register() -> int:
        values = webhooks.EndpointValues(url=body.url, events=tuple(event.value for event in body.events),
                                         secret=body.secret, description=body.description)
        return webhooks.register_endpoint(session, values=values, addresses=AddressPolicy.from_settings(settings),
                                          actor=actor).id

    endpoint_id = once(response, session, actor=actor, key=idempotency_key, operation="createWebhook",
                       request=body.model_dump(mode="json"), run=register, location="/api/v1/webhooks/{id}")
    return webhook_endpoint_out(webhooks.get_endpoint(session, endpoint_id))


@router.get("/{endpoint_id}", response_model=WebhookEndpointOut, summary="One webhook endpoint (admin)",
            responses=with_headers(reading(403, 404), 200, "ETag"))
def get_webhook(endpoint_id: PathId, session: SessionDep, actor: AdminActor) -> WebhookEndpointOut:
    return webhook_endpoint_out(webhooks.get_endpoint(session, endpoint_id))


@router.patch("/{endpoint_id}", response_model=WebhookEndpointOut, summary="Pause or resume an endpoint (admin)",
              responses=errors(400, 401, 403, 404, 413, 415, 422))
def change_webhook(
    endpoint_id: PathId, body: WebhookEndpointChange, session: SessionDep, actor: AdminActor
) -> WebhookEndpointOut:
    return webhook_endpoint_out(webhooks.set_endpoint_active(session, endpoint_id, active=body.active, actor=actor))


@router.post(
    "/{endpoint_id}/secret",
    response_model=WebhookEndpointOut,
    summary="Rotate an endpoint's secret (admin)",
    description="Deliveries are signed with the new secret from now on, and with the old one beside it "
    "(two signatures in `webhook-signature`) until `previous_secret_until`.",
    responses=errors(400, 401, 403, 404, 413, 415, 422),
)
def rotate_webhook_secret(
    endpoint_id: PathId, body: WebhookSecretRotation, session: SessionDep, actor: AdminActor
) -> WebhookEndpointOut:
    endpoint = webhooks.rotate_secret(session, endpoint_id, secret=body.secret, overlap_s=body.overlap_seconds,
                                      actor=actor)
    return webhook_endpoint_out(endpoint)


@router.post(
    "/{endpoint_id}/test",
    response_model=WebhookDeliveryOut,
    status_code=status.HTTP_202_ACCEPTED,
    summary="Send a test event to an endpoint (admin)",
    description="A `webhook.test` event goes through the outbox like any other; follow it in the deliveries.",
    responses=errors(401, 403, 404, 422),
)
def send_test_webhook_event(endpoint_id: PathId, session: SessionDep, actor: AdminActor) -> WebhookDeliveryOut:
    delivery = webhooks.send_test_event(session, endpoint_id, actor=actor)
    return webhook_delivery_out(webhooks.DeliveryView(delivery=delivery, attempts=[]))


@router.get(
    "/{endpoint_id}/deliveries",
    response_model=list[WebhookDeliveryOut],
    summary="An endpoint's deliveries with every attempt, newest first (admin)",
    responses=with_headers(reading(403, 404), 200, "ETag"),
)
def list_webhook_deliveries(
    endpoint_id: PathId, session: SessionDep, actor: AdminActor, limit: int = Query(50, ge=1, le=200)
) -> list[WebhookDeliveryOut]:
    return [webhook_delivery_out(view) for view in webhooks.list_deliveries(session, endpoint_id, limit=limit)]


@router.post(
    "/{endpoint_id}/deliveries/{delivery_id}/redeliver",
    response_model=WebhookDeliveryOut,
    status_code=status.HTTP_202_ACCEPTED,
    summary="Send a delivery again, now (admin)",
    description="The same event (same `webhook-id`), signed anew. A failed delivery gets one more attempt; "
    "a delivered or pending one the usual retries.",
    responses=errors(401, 403, 404, 422),
)
def redeliver_webhook_delivery(endpoint_id: PathId, delivery_id: PathId, session: SessionDep, actor: AdminActor) -> WebhookDeliveryOut:
    webhooks.redeliver(session, endpoint_id, delivery_id, actor=actor)
    session.flush()
    return webhook_delivery_out(webhooks.get_delivery(session, endpoint_id, delivery_id))


def describe_events(app: FastAPI) -> None:
    """The OpenAPI document's ``webhooks:`` section: what each event's POST carries."""
    headers = (
        "Headers: `webhook-id` (the event's id), `webhook-timestamp` (Unix seconds), `webhook-signature` "
        "(`v1,<base64 HMAC-SHA256>`, space-separated when a rotation's two secrets sign), by the Standard "
        "Webhooks scheme. Answer 2xx to accept."
    )
    words = {
        "assessment.created": "An assessment was created (its category is known, the decision not yet).",
        "assessment.approved": "An assessment was approved.",
        "assessment.rejected": "An assessment was rejected.",
    }
    for event, summary in words.items():
        app.webhooks.add_api_route(
            event, _event_doc(AssessmentEvent), methods=["POST"], summary=summary, description=headers,
            operation_id=_camel(event) + "Event", tags=["webhooks"], **_ANSWER,
        )
    app.webhooks.add_api_route(
        webhooks.TEST_EVENT, _event_doc(TestEvent), methods=["POST"],
        summary="A test event an admin asked for (POST /api/v1/webhooks/{id}/test).", description=headers,
        operation_id="webhookTestEvent", tags=["webhooks"], **_ANSWER,
    )


# What the receiver answers: any 2xx, no body needed.
_ANSWER = {
    "status_code": 204, "response_class": Response,
    "responses": {204: {"description": "Accepted: any 2xx status; anything else is a failed attempt, retried"}},
}


def _camel(event: str) -> str:
    first, *rest = event.split(".")
    return first + "".join(word.capitalize() for word in rest)


def _event_doc(model):
    def event(body: model) -> None:  # type: ignore[valid-type]
        """Documentation only: the service sends this, it does not receive it."""

    return event
