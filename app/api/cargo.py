from typing import Annotated

from fastapi import APIRouter, Query, Response, status

from app.api.deps import PathId, BookingActor, SessionDep
from app.api.routing import ApiRoute
from app.limits import BOOKING_REF_LENGTH, MAX_OFFSET
from app.schemas import CargoIn, CargoList, CargoOut, PlainText, cargo_out
from app.services import cargo as cargo_service

router = APIRouter(prefix="/cargo", tags=["cargo"], route_class=ApiRoute)


@router.post("", response_model=CargoOut, status_code=status.HTTP_201_CREATED, summary="Store a cargo record")
def create_cargo(body: CargoIn, session: SessionDep, actor: BookingActor, response: Response) -> CargoOut:
    cargo = cargo_service.create_cargo(session, values=body, actor=actor)
    response.headers["Location"] = f"/api/v1/cargo/{cargo.id}"
    return cargo_out(cargo)


@router.get("", response_model=CargoList, summary="Cargo records, newest first")
def list_cargo(
    session: SessionDep,
    actor: BookingActor,
    booking_ref: Annotated[PlainText | None, Query(max_length=BOOKING_REF_LENGTH)] = None,
    limit: int = Query(50, ge=1, le=200),
    offset: int = Query(0, ge=0, le=MAX_OFFSET),
) -> CargoList:
    items, total = cargo_service.list_cargo(session, booking_ref=booking_ref, limit=limit, offset=offset)
    return CargoList(items=[cargo_out(c) for c in items], total=total, limit=limit, offset=offset)


@router.get("/{cargo_id}", response_model=CargoOut, summary="One cargo record")
def get_cargo(cargo_id: PathId, session: SessionDep, actor: BookingActor) -> CargoOut:
    return cargo_out(cargo_service.get_cargo(session, cargo_id))
