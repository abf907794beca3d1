import orjson
from fastapi import APIRouter, Query, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import BookingActor, IdempotencyKey, PathId, SessionDep
from app.api.evaluate import ASSESSING_CONFLICT
from app.api.idempotent import creating, once
from app.api.routing import ApiRoute
from app.limits import MAX_OFFSET
from app.schemas import (
    ScreeningAssessmentsOut,
    ScreeningAssessmentsRequest,
    ScreeningList,
    ScreeningOut,
    ScreeningRequest,
    ScreeningSummaryOut,
    assessment_out,
    screening_summary_out,
)
from app.services import screenings

router = APIRouter(prefix="/screenings", tags=["screenings"], route_class=ApiRoute)


def _screening_response(screening, status_code: int = 200, headers: dict | None = None) -> Response:
    """A screening as ScreeningOut, from its stored answer as it is: the rows were built to
    that shape when it was made, and validating 10,000 results again on every read would
    cost seconds for the largest list."""
    body = {**ScreeningSummaryOut(**screening_summary_out(screening)).model_dump(mode="json"),
            "rows": screening.results}
    return Response(orjson.dumps(body), status_code=status_code, media_type="application/json", headers=headers)


@router.post(
    "",
    response_model=ScreeningOut,
    status_code=status.HTTP_201_CREATED,
    operation_id="createScreening",
    summary="Screen a booking list: every row on its trailer type or on every type, and store the answer",
    description=(
        "Up to 2,000 rows of `{booking_ref, cargo, trailer_type_id, site_id}`; the cargo is a single box or "
        "`items`, `trailer_type_id` null screens the row on every current type (and names the best), "
        "`site_id` null is the default site. Each row gets, per trailer type, the category, the deciding "
        "rule in words, the tilt margin, the critical drop and the load checks; a bad row gets its `errors` "
        "by field and the others are still screened. The envelope, CG tolerances and towing are not part "
        "of screening (`not_screened`); `assessment_may_be_stricter` says where they could change the "
        "category. The screening is stored and never changes. With an `Idempotency-Key`, a repeat of the "
        "same request answers 200 with the first screening and `Idempotent-Replayed: true`."
    ),
    responses=creating(errors(400, 401, 409, 413, 415, 422, conflict=IDEMPOTENCY_CONFLICT), ScreeningOut),
)
def create_screening(body: ScreeningRequest, session: SessionDep, actor: BookingActor, response: Response,
                     idempotency_key: IdempotencyKey = None) -> Response:
    screening_id = once(response, session, actor=actor, key=idempotency_key, operation="createScreening",
                        request=body.model_dump(mode="json"),
                        run=lambda: screenings.create_screening(session, rows=body.rows, actor=actor).id,
                        location="/api/v1/screenings/{id}")
    # The stored answer goes out as it is (_screening_response): the status and headers
    # set on `response` go with it.
    return _screening_response(screenings.get_screening(session, screening_id),
                               response.status_code or status.HTTP_201_CREATED, dict(response.headers))


@router.get("", response_model=ScreeningList, operation_id="listScreenings",
            summary="Stored screenings, newest first, with their counts by category",
            responses=with_headers(reading(), 200, "ETag"))
def list_screenings(session: SessionDep, actor: BookingActor, limit: int = Query(50, ge=1, le=200),
                    offset: int = Query(0, ge=0, le=MAX_OFFSET)) -> ScreeningList:
    items, total = screenings.list_screenings(session, limit=limit, offset=offset)
    return ScreeningList(items=[ScreeningSummaryOut(**screening_summary_out(s)) for s in items], total=total,
                         limit=limit, offset=offset)


@router.get("/{screening_id}", response_model=ScreeningOut, operation_id="getScreening",
            summary="One stored screening with every row", responses=with_headers(reading(404), 200, "ETag"))
def get_screening(screening_id: PathId, session: SessionDep, actor: BookingActor) -> Response:
    return _screening_response(screenings.get_screening(session, screening_id))


@router.post(
    "/{screening_id}/assessments",
    response_model=ScreeningAssessmentsOut,
    status_code=status.HTTP_201_CREATED,
    operation_id="assessScreeningRows",
    summary="Turn rows of a screening into pending assessments",
    description=(
        "Each picked row is assessed in full (envelope, CG tolerances and towing included) on the trailer "
        "type named, or the row's own, or its best, and stored as a pending assessment. Every pick is "
        "checked first; if one cannot be assessed, none is stored."
    ),
    responses=errors(400, 401, 404, 409, 413, 415, 422, conflict=ASSESSING_CONFLICT),
)
def create_assessments_from_screening(screening_id: PathId, body: ScreeningAssessmentsRequest,
                                      session: SessionDep, actor: BookingActor) -> ScreeningAssessmentsOut:
    created = screenings.create_assessments(session, screening_id, picks=[p.model_dump() for p in body.rows],
                                            actor=actor)
    return ScreeningAssessmentsOut(assessments=[assessment_out(a) for a in created])
