from fastapi import APIRouter, Query, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import AdminActor, IdempotencyKey, PathId, SessionDep
from app.api.idempotent import answered, creating
from app.api.routing import ApiRoute
from app.schemas import (
    WebhookDeliveryOut,
    WebhookEndpointChange,
    WebhookEndpointIn,
    WebhookEndpointOut,
    webhook_delivery_out,
    webhook_endpoint_out,
)
from app.services import webhooks
from app.services.idempotency import run_once

router = APIRouter(prefix="/webhooks", tags=["webhooks"], route_class=ApiRoute)


@router.get("", response_model=list[WebhookEndpointOut], summary="Registered webhook endpoints (admin)",
            responses=with_headers(reading(403, parameters=False), 200, "ETag"))
def list_webhook_endpoints(session: SessionDep, actor: AdminActor) -> list[WebhookEndpointOut]:
    return [webhook_endpoint_out(endpoint) for endpoint in webhooks.list_endpoints(session)]


@router.post(
    "",
    response_model=WebhookEndpointOut,
    status_code=status.HTTP_201_CREATED,
    summary="Register a webhook endpoint (admin)",
    description="The endpoint gets the chosen events that happen from now on, each signed "
    "with the secret (see docs/webhooks.md for the payload and the signature check).",
    responses=creating(errors(400, 401, 403, 409, 413, 415, 422, conflict=IDEMPOTENCY_CONFLICT), WebhookEndpointOut),
)
def create_webhook_endpoint(
    body: WebhookEndpointIn, session: SessionDep, actor: AdminActor, response: Response,
    idempotency_key: IdempotencyKey = None,
) -> WebhookEndpointOut:
    def register() -> int:
        values = webhooks.EndpointValues(url=body.url, events=tuple(event.value for event in body.events),
                                         secret=body.secret, description=body.description)
        return webhooks.register_endpoint(session, values=values, actor=actor).id

    once = run_once(session, actor=actor, key=idempotency_key, operation="createWebhookEndpoint",
                    request=body.model_dump(mode="json"), run=register)
    answered(response, once)
    response.headers["Location"] = f"/api/v1/webhooks/{once.record_id}"
    return webhook_endpoint_out(webhooks.get_endpoint(session, once.record_id))


@router.patch("/{endpoint_id}", response_model=WebhookEndpointOut, summary="Pause or resume an endpoint (admin)",
              responses=errors(400, 401, 403, 404, 413, 415, 422))
def update_webhook_endpoint(
    endpoint_id: PathId, body: WebhookEndpointChange, session: SessionDep, actor: AdminActor
) -> WebhookEndpointOut:
    return webhook_endpoint_out(webhooks.set_endpoint_active(session, endpoint_id, active=body.active, actor=actor))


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
