from fastapi import APIRouter, Query, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import AdminActor, BookingActor, IdempotencyKey, PathId, SessionDep
from app.api.idempotent import creating, once
from app.api.routing import ApiRoute
from app.schemas import TrailerTypeIn, TrailerTypeOut, trailer_type_out
from app.services import trailers

router = APIRouter(prefix="/trailer-types", tags=["trailer types"], route_class=ApiRoute)

NAME_TAKEN = "`conflict`: a current trailer type already has this name"


@router.get("", response_model=list[TrailerTypeOut], summary="The trailer catalogue",
            responses=with_headers(reading(), 200, "ETag"))
def list_trailer_types(
    session: SessionDep,
    actor: BookingActor,
    include_superseded: bool = Query(False, description="Also list the earlier versions of each type"),
) -> list[TrailerTypeOut]:
    return [trailer_type_out(t) for t in trailers.list_trailer_types(session, include_superseded=include_superseded)]


@router.get("/{trailer_type_id}", response_model=TrailerTypeOut, summary="One trailer type version",
            responses=with_headers(reading(404), 200, "ETag"))
def get_trailer_type(trailer_type_id: PathId, session: SessionDep, actor: BookingActor) -> TrailerTypeOut:
    return trailer_type_out(trailers.get_trailer_type(session, trailer_type_id))


@router.post(
    "", response_model=TrailerTypeOut, status_code=status.HTTP_201_CREATED, summary="Add a trailer type (admin)",
    responses=creating(errors(400, 401, 403, 409, 413, 415, 422, conflict=f"{NAME_TAKEN}; {IDEMPOTENCY_CONFLICT}"),
                       TrailerTypeOut),
)
def create_trailer_type(
    body: TrailerTypeIn, session: SessionDep, actor: AdminActor, response: Response,
    idempotency_key: IdempotencyKey = None,
) -> TrailerTypeOut:
    trailer_type_id = once(response, session, actor=actor, key=idempotency_key, operation="createTrailerType",
                           request=body.model_dump(mode="json"),
                           run=lambda: trailers.create_trailer_type(session, values=body, actor=actor).id,
                           location="/api/v1/trailer-types/{id}")
    return trailer_type_out(trailers.get_trailer_type(session, trailer_type_id))


@router.put(
    "/{trailer_type_id}",
    response_model=TrailerTypeOut,
    summary="Edit a trailer type (admin): stores a new version with a new id",
    description="The edited version stays as it was, so assessments made with it keep "
    "their figures. Only the current version can be edited.",
    responses=with_headers(
        errors(400, 401, 403, 404, 409, 413, 415, 422,
               conflict=f"`superseded`: this is not the current version (the current id is named); {NAME_TAKEN}"),
        200, "Location"),
)
def update_trailer_type(
    trailer_type_id: PathId, body: TrailerTypeIn, session: SessionDep, actor: AdminActor, response: Response
) -> TrailerTypeOut:
    trailer = trailers.update_trailer_type(session, trailer_type_id, values=body, actor=actor)
    response.headers["Location"] = f"/api/v1/trailer-types/{trailer.id}"
    return trailer_type_out(trailer)
