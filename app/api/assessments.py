from typing import Annotated, Literal

from fastapi import APIRouter, Header, Query, Response, status

from app.api.deps import PathId, ApproverActor, BookingActor, SessionDep
from app.api.evaluate import site_request
from app.api.routing import ApiRoute
from app.limits import BOOKING_REF_LENGTH, MAX_OFFSET, MAX_RECORD_ID
from app.schemas import AssessmentList, AssessmentOut, AssessmentRequest, DecisionIn, PlainText, assessment_out
from app.services import assessments

router = APIRouter(prefix="/assessments", tags=["assessments"], route_class=ApiRoute)


@router.post(
    "",
    response_model=AssessmentOut,
    status_code=status.HTTP_201_CREATED,
    summary="Assess a trailer and cargo, and store the result as pending",
    description=(
        "Inline `cargo` is stored as a cargo record; or name a stored one with `cargo_id`. "
        "The unit is assessed on the site profile `site_id` (the default site if absent) with "
        "any `conditions` overrides; the cargo's own CG tolerances, where given, replace the site's. "
        "With an `Idempotency-Key` header, repeating the same request returns the first "
        "assessment (200, header `Idempotent-Replayed: true`) instead of storing another; "
        "the same key with a different body is refused with 422 `idempotency_key_reused`. "
        "Keys are per API key."
    ),
    responses={200: {"model": AssessmentOut, "description": "A replay of an earlier request with the same Idempotency-Key"}},
)
def create_assessment(
    body: AssessmentRequest,
    session: SessionDep,
    actor: BookingActor,
    response: Response,
    idempotency_key: Annotated[str | None, Header(max_length=255)] = None,
) -> AssessmentOut:
    request = {
        "trailer_type_id": body.trailer_type_id,
        "cargo": body.cargo,
        "cargo_id": body.cargo_id,
        "site": site_request(body),
        "formulation": body.formulation,
    }
    if idempotency_key is None:
        assessment = assessments.create_assessment(session, actor=actor, **request)
    else:
        outcome = assessments.create_assessment_once(
            session, idempotency_key=idempotency_key, actor=actor, **request
        )
        assessment = outcome.assessment
        if outcome.replayed:
            response.status_code = status.HTTP_200_OK
            response.headers["Idempotent-Replayed"] = "true"
    response.headers["Location"] = f"/api/v1/assessments/{assessment.id}"
    return assessment_out(assessment)


@router.get("", response_model=AssessmentList, summary="Stored assessments, newest first")
def list_assessments(
    session: SessionDep,
    actor: BookingActor,
    category: Literal["safe", "critical", "unsafe"] | None = None,
    status_: Annotated[Literal["pending", "approved", "rejected"] | None, Query(alias="status")] = None,
    trailer_type_id: int | None = Query(None, ge=1, le=MAX_RECORD_ID, description="Any version of this trailer type"),
    site_id: int | None = Query(None, ge=1, le=MAX_RECORD_ID, description="Any version of this site profile"),
    booking_ref: Annotated[PlainText | None, Query(max_length=BOOKING_REF_LENGTH)] = None,
    limit: int = Query(50, ge=1, le=200),
    offset: int = Query(0, ge=0, le=MAX_OFFSET),
) -> AssessmentList:
    items, total = assessments.list_assessments(
        session,
        category=category,
        status=status_,
        trailer_type_id=trailer_type_id,
        site_id=site_id,
        booking_ref=booking_ref,
        limit=limit,
        offset=offset,
    )
    return AssessmentList(items=[assessment_out(a) for a in items], total=total, limit=limit, offset=offset)


@router.get("/{assessment_id}", response_model=AssessmentOut, summary="One stored assessment")
def get_assessment(assessment_id: PathId, session: SessionDep, actor: BookingActor) -> AssessmentOut:
    return assessment_out(assessments.get_assessment(session, assessment_id))


@router.post(
    "/{assessment_id}/approve",
    response_model=AssessmentOut,
    summary="Approve a pending assessment (approver)",
    description="A decided assessment never changes: approving or rejecting it again is a 409.",
)
def approve_assessment(
    assessment_id: PathId, session: SessionDep, actor: ApproverActor, body: DecisionIn | None = None
) -> AssessmentOut:
    comment = body.comment if body else ""
    return assessment_out(assessments.approve_assessment(session, assessment_id, actor=actor, comment=comment))


@router.post(
    "/{assessment_id}/reject",
    response_model=AssessmentOut,
    summary="Reject a pending assessment with a comment (approver)",
)
def reject_assessment(
    assessment_id: PathId, body: DecisionIn, session: SessionDep, actor: ApproverActor
) -> AssessmentOut:
    return assessment_out(assessments.reject_assessment(session, assessment_id, actor=actor, comment=body.comment))
