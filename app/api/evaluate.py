from fastapi import APIRouter

from app.api.deps import BookingActor, SessionDep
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

router = APIRouter(prefix="/evaluate", tags=["evaluate"], route_class=ApiRoute)


def site_request(body) -> assessments.SiteRequest:
    return assessments.SiteRequest(
        site_id=body.site_id,
        conditions=body.conditions,
        design_bump_height_m=body.design_bump_height_m,
        safety_margin_deg=body.safety_margin_deg,
    )


@router.post("", response_model=EvaluationOut, summary="Assess without storing anything (what-if)")
def evaluate(body: AssessmentRequest, session: SessionDep, actor: BookingActor) -> EvaluationOut:
    evaluation = assessments.evaluate(
        session,
        trailer_type_id=body.trailer_type_id,
        cargo=body.cargo,
        cargo_id=body.cargo_id,
        site=site_request(body),
        formulation=body.formulation,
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
    "(each option says so in `towing_assessed`).",
)
def trailer_options(
    body: TrailerOptionsRequest, session: SessionDep, actor: BookingActor
) -> TrailerOptionsOut:
    result = assessments.trailer_options(
        session, cargo=body.cargo, cargo_id=body.cargo_id, site=site_request(body),
        formulation=body.formulation, include_towing=body.include_towing,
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
