from fastapi import APIRouter

from app.api.deps import BookingActor, SessionDep, SettingsDep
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


def _site_defaults(body, settings) -> dict:
    return {
        "design_bump_height_m": settings.design_bump_height_m
        if body.design_bump_height_m is None
        else body.design_bump_height_m,
        "safety_margin_deg": settings.safety_margin_deg if body.safety_margin_deg is None else body.safety_margin_deg,
        "formulation": body.formulation,
    }


@router.post("", response_model=EvaluationOut, summary="Assess without storing anything (what-if)")
def evaluate(body: AssessmentRequest, session: SessionDep, settings: SettingsDep, actor: BookingActor) -> EvaluationOut:
    evaluation = assessments.evaluate(
        session,
        trailer_type_id=body.trailer_type_id,
        cargo=body.cargo,
        cargo_id=body.cargo_id,
        **_site_defaults(body, settings),
    )
    return evaluation_out(evaluation)


@router.post(
    "/trailer-options",
    response_model=TrailerOptionsOut,
    summary="Which trailer should carry this cargo? Every current type, best first",
    description="Safe before critical before unsafe, each by larger tilt margin; a type whose "
    "deck the cargo does not fit is listed last with `fits: false` and the reason.",
)
def trailer_options(
    body: TrailerOptionsRequest, session: SessionDep, settings: SettingsDep, actor: BookingActor
) -> TrailerOptionsOut:
    result = assessments.trailer_options(
        session, cargo=body.cargo, cargo_id=body.cargo_id, **_site_defaults(body, settings)
    )
    return TrailerOptionsOut(
        cargo=result.cargo,
        design_bump_height_m=result.design_bump_height_m,
        safety_margin_deg=result.safety_margin_deg,
        formulation=result.formulation,
        software_version=result.software_version,
        options=[TrailerOptionOut(**option) for option in result.options],
    )
