from fastapi import APIRouter, Query, Response, status

from app.api.deps import AdminActor, PathId, SessionDep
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

router = APIRouter(prefix="/webhooks", tags=["webhooks"], route_class=ApiRoute)


@router.get("", response_model=list[WebhookEndpointOut], summary="Registered webhook endpoints (admin)")
def list_endpoints(session: SessionDep, actor: AdminActor) -> list[WebhookEndpointOut]:
    return [webhook_endpoint_out(endpoint) for endpoint in webhooks.list_endpoints(session)]


@router.post(
    "",
    response_model=WebhookEndpointOut,
    status_code=status.HTTP_201_CREATED,
    summary="Register a webhook endpoint (admin)",
    description="The endpoint gets the chosen events that happen from now on, each signed "
    "with the secret (see the README for the payload and the signature check).",
)
def register_endpoint(
    body: WebhookEndpointIn, session: SessionDep, actor: AdminActor, response: Response
) -> WebhookEndpointOut:
    endpoint = webhooks.register_endpoint(
        session,
        values=webhooks.EndpointValues(url=body.url, events=tuple(body.events), secret=body.secret,
                                       description=body.description),
        actor=actor,
    )
    response.headers["Location"] = f"/api/v1/webhooks/{endpoint.id}"
    return webhook_endpoint_out(endpoint)


@router.patch("/{endpoint_id}", response_model=WebhookEndpointOut, summary="Pause or resume an endpoint (admin)")
def change_endpoint(
    endpoint_id: PathId, body: WebhookEndpointChange, session: SessionDep, actor: AdminActor
) -> WebhookEndpointOut:
    return webhook_endpoint_out(webhooks.set_endpoint_active(session, endpoint_id, active=body.active, actor=actor))


@router.get(
    "/{endpoint_id}/deliveries",
    response_model=list[WebhookDeliveryOut],
    summary="An endpoint's deliveries with every attempt, newest first (admin)",
)
def list_deliveries(
    endpoint_id: PathId, session: SessionDep, actor: AdminActor, limit: int = Query(50, ge=1, le=200)
) -> list[WebhookDeliveryOut]:
    return [webhook_delivery_out(view) for view in webhooks.list_deliveries(session, endpoint_id, limit=limit)]
