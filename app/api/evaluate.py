from sqlalchemy.orm import Session

from fastapi import APIRouter

from app.api.contract import errors
from app.api.deps import BookingActor, IdempotencyKey, SessionDep
from app.api.routing import ApiRoute
from app.schemas import (
    AssessmentRequest,
    EvaluationOut,
    TrailerOptionOut,
    TrailerOptionsOut,
    TrailerOptionsRequest,
    evaluation_out,
)
from app.services import assessments
from app.services import sites as site_service
from app.services import trailers as trailer_service
from app.services.errors import InvalidInput

router = APIRouter(prefix="/evaluate", tags=["evaluate"], route_class=ApiRoute)

# A what-if stores nothing, so repeating it is always safe: the key is accepted and needs no record.
WHAT_IF_KEY = "A what-if stores nothing: repeating it is always safe, with or without an Idempotency-Key"
ASSESSING_CONFLICT = ("`superseded`: the trailer type or site named by id has a newer version (the "
                      "field and the current id are named); `conflict`: no site is the default")
ASSESSING = errors(400, 401, 404, 409, 413, 415, 422, conflict=ASSESSING_CONFLICT)


def site_request(session: Session, body) -> assessments.SiteRequest:
    site_id = body.site_id
    if body.site_key is not None:
        if site_id is not None:
            raise InvalidInput.one("site_key", "give site_id or site_key, not both")
        site_id = site_service.CATALOGUE.current_id_for_key(session, body.site_key)
    return assessments.SiteRequest(
        site_id=site_id,
        conditions=body.conditions,
        design_bump_height_m=body.design_bump_height_m,
        safety_margin_deg=body.safety_margin_deg,
    )


def trailer_type_id(session: Session, body: AssessmentRequest) -> int:
    if (body.trailer_type_id is None) == (body.trailer_type_key is None):
        raise InvalidInput.one("trailer_type_id", "give either trailer_type_id or trailer_type_key")
    if body.trailer_type_key is not None:
        return trailer_service.CATALOGUE.current_id_for_key(session, body.trailer_type_key)
    return body.trailer_type_id


@router.post("", response_model=EvaluationOut, summary="Assess without storing anything (what-if)",
             description=WHAT_IF_KEY + ".", responses=ASSESSING)
def evaluate_assessment(body: AssessmentRequest, session: SessionDep, actor: BookingActor,
             idempotency_key: IdempotencyKey = None) -> EvaluationOut:
    evaluation = assessments.evaluate(
        session,
        trailer_type_id=trailer_type_id(session, body),
        cargo=body.cargo,
        cargo_id=body.cargo_id,
        site=site_request(session, body),
        formulation=str(body.formulation),
    )
    return evaluation_out(evaluation)


@router.post(
    "/trailer-options",
    response_model=TrailerOptionsOut,
    summary="Which trailer should carry this cargo? Every current type, best first",
    description="Safe before critical before unsafe, each by larger tilt margin; a type whose "
    "deck the cargo does not fit is listed last with `fits: false` and the reason. Each option is "
    "assessed on the site's conditions and tolerances; the towing over the site's route costs "
    "50–150 ms per trailer type and is run only with `include_towing: true` "
    "(each option says so in `towing_assessed`). " + WHAT_IF_KEY + ".",
    responses=ASSESSING,
)
def list_trailer_options(
    body: TrailerOptionsRequest, session: SessionDep, actor: BookingActor, idempotency_key: IdempotencyKey = None
) -> TrailerOptionsOut:
    result = assessments.trailer_options(
        session, cargo=body.cargo, cargo_id=body.cargo_id, site=site_request(session, body),
        formulation=str(body.formulation), include_towing=body.include_towing,
    )
    return TrailerOptionsOut(
        cargo=result.cargo,
        site=result.site,
        conditions=result.conditions,
        design_bump_height_m=result.design_bump_height_m,
        safety_margin_deg=result.safety_margin_deg,
        formulation=result.formulation,
        software_version=result.software_version,
        options=[TrailerOptionOut(**option) for option in result.options],
    )
