from typing import Annotated

from fastapi import APIRouter, Query, Response, status

from app.api.contract import errors, reading, with_headers, IDEMPOTENCY_CONFLICT
from app.api.deps import BookingActor, IdempotencyKey, PathId, SessionDep
from app.api.idempotent import creating, once
from app.api.routing import ApiRoute
from app.limits import BOOKING_REF_LENGTH, MAX_OFFSET
from app.schemas import CargoIn, CargoList, CargoOut, PlainText, cargo_out
from app.services import cargo as cargo_service

router = APIRouter(prefix="/cargo", tags=["cargo"], route_class=ApiRoute)


@router.post(
    "", response_model=CargoOut, status_code=status.HTTP_201_CREATED, summary="Store a cargo record",
    responses=creating(errors(400, 401, 409, 413, 415, 422, conflict=IDEMPOTENCY_CONFLICT), CargoOut),
)
def create_cargo(
    body: CargoIn, session: SessionDep, actor: BookingActor, response: Response, idempotency_key: IdempotencyKey = None
) -> CargoOut:
    cargo_id = once(response, session, actor=actor, key=idempotency_key, operation="createCargo",
                    request=body.model_dump(mode="json"),
                    run=lambda: cargo_service.create_cargo(session, values=body, actor=actor).id,
                    location="/api/v1/cargo/{id}")
    return cargo_out(cargo_service.get_cargo(session, cargo_id))


@router.get("", response_model=CargoList, summary="Cargo records, newest first",
            responses=with_headers(reading(), 200, "ETag"))
def list_cargo(
    session: SessionDep,
    actor: BookingActor,
    booking_ref: Annotated[PlainText | None, Query(max_length=BOOKING_REF_LENGTH)] = None,
    limit: int = Query(50, ge=1, le=200),
    offset: int = Query(0, ge=0, le=MAX_OFFSET),
) -> CargoList:
    items, total = cargo_service.list_cargo(session, booking_ref=booking_ref, limit=limit, offset=offset)
    return CargoList(items=[cargo_out(c) for c in items], total=total, limit=limit, offset=offset)


@router.get("/{cargo_id}", response_model=CargoOut, summary="One cargo record",
            responses=with_headers(reading(404), 200, "ETag"))
def get_cargo(cargo_id: PathId, session: SessionDep, actor: BookingActor) -> CargoOut:
    return cargo_out(cargo_service.get_cargo(session, cargo_id))
