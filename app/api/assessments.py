from typing import Annotated

from fastapi import APIRouter, Body, Query, Request, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import ApproverActor, BookingActor, IdempotencyKey, PathId, SessionDep
from app.api.evaluate import ASSESSING_CONFLICT, site_request, trailer_type_id
from app.api.idempotent import answered, creating, once
from app.api.routing import ApiRoute, ContractRoute, matches
from app.limits import BOOKING_REF_LENGTH, MAX_OFFSET, MAX_RECORD_ID
from app.reports import RenderGate, RenderQueueFull, report_filename
from app.schemas import (
    AssessmentList,
    AssessmentOut,
    AssessmentRequest,
    AssessmentStatus,
    Category,
    DecisionIn,
    PlainText,
    RejectIn,
    assessment_out,
)
from app.services import assessments
from app.services.errors import ServiceError
from app.services.idempotency import Once

router = APIRouter(prefix="/assessments", tags=["assessments"], route_class=ApiRoute)
# The reports take a second or more to render: in the default thread pool, as the pages'
# reports, rather than in the API lane, where they would hold up every API request.
reports_router = APIRouter(prefix="/assessments", tags=["assessments"], route_class=ContractRoute)

DECIDED = (
    "`conflict`: the assessment is already decided (a decided assessment never changes), or was "
    "decided by someone else at the same time; "
    "`unsafe_cannot_be_approved`: an unsafe assessment cannot be approved, only rejected; "
    + IDEMPOTENCY_CONFLICT
)
DECISION_KEY = (
    " With an `Idempotency-Key`, a repeat of the same decision answers 200 with the assessment and "
    "`Idempotent-Replayed: true` instead of a 409."
)


@router.post(
    "",
    response_model=AssessmentOut,
    status_code=status.HTTP_201_CREATED,
    summary="Assess a trailer and cargo, and store the result as pending",
    description=(
        "Inline `cargo` is stored as a cargo record; or name a stored one with `cargo_id`. "
        "The trailer type is named by `trailer_type_id` or by its stable `trailer_type_key`. "
        "The unit is assessed on the site profile `site_id` or `site_key` (the default site if "
        "absent) with any `conditions` overrides; the cargo's own CG tolerances, where given, replace the site's. "
        "With an `Idempotency-Key` header, repeating the same request returns the first "
        "assessment (200, header `Idempotent-Replayed: true`) instead of storing another; "
        "the same key with a different body is refused with 422 `idempotency_key_reused`. "
        "Keys are per API key."
    ),
    responses=creating(errors(400, 401, 404, 409, 413, 415, 422,
                              conflict=f"{ASSESSING_CONFLICT}; {IDEMPOTENCY_CONFLICT}"), AssessmentOut),
)
def create_assessment(
    body: AssessmentRequest,
    session: SessionDep,
    actor: BookingActor,
    response: Response,
    idempotency_key: IdempotencyKey = None,
) -> AssessmentOut:
    request = {
        "trailer_type_id": trailer_type_id(session, body),
        "cargo": body.cargo,
        "cargo_id": body.cargo_id,
        "site": site_request(session, body),
        "formulation": str(body.formulation),
    }
    # The assessment keeps its own key and fingerprint (app.services.assessments), which
    # replays answer from; the answer is the same as under every other create.
    if idempotency_key is None:
        assessment, replayed = assessments.create_assessment(session, actor=actor, **request), False
    else:
        outcome = assessments.create_assessment_once(session, idempotency_key=idempotency_key, actor=actor, **request)
        assessment, replayed = outcome.assessment, outcome.replayed
    answered(response, Once(record_id=assessment.id, replayed=replayed), f"/api/v1/assessments/{assessment.id}")
    return assessment_out(assessment)


@router.get("", response_model=AssessmentList, summary="Stored assessments, newest first",
            responses=with_headers(reading(), 200, "ETag"))
def list_assessments(
    session: SessionDep,
    actor: BookingActor,
    category: Category | None = None,
    status_: Annotated[AssessmentStatus | None, Query(alias="status")] = None,
    trailer_type_id: int | None = Query(None, ge=1, le=MAX_RECORD_ID, description="Any version of this trailer type"),
    site_id: int | None = Query(None, ge=1, le=MAX_RECORD_ID, description="Any version of this site profile"),
    booking_ref: Annotated[PlainText | None, Query(max_length=BOOKING_REF_LENGTH)] = None,
    limit: int = Query(50, ge=1, le=200),
    offset: int = Query(0, ge=0, le=MAX_OFFSET),
) -> AssessmentList:
    items, total = assessments.list_assessments(
        session,
        category=category.value if category else None,
        status=status_.value if status_ else None,
        trailer_type_id=trailer_type_id,
        site_id=site_id,
        booking_ref=booking_ref,
        limit=limit,
        offset=offset,
    )
    return AssessmentList(items=[assessment_out(a) for a in items], total=total, limit=limit, offset=offset)


@router.get("/{assessment_id}", response_model=AssessmentOut, summary="One stored assessment",
            responses=with_headers(reading(404), 200, "ETag"))
def get_assessment(assessment_id: PathId, session: SessionDep, actor: BookingActor) -> AssessmentOut:
    return assessment_out(assessments.get_assessment(session, assessment_id))


@router.post(
    "/{assessment_id}/approve",
    response_model=AssessmentOut,
    summary="Approve a pending assessment (approver)",
    description="The body may be left out, except for a critical assessment, whose approval states "
    "its conditions in `comment`. A decided assessment never changes: approving or rejecting it "
    "again is a 409." + DECISION_KEY,
    responses=with_headers(errors(400, 401, 403, 404, 409, 413, 415, 422, conflict=DECIDED), 200,
                           "Idempotent-Replayed"),
)
def approve_assessment(
    assessment_id: PathId,
    session: SessionDep,
    actor: ApproverActor,
    response: Response,
    body: Annotated[DecisionIn, Body()] = None,
    idempotency_key: IdempotencyKey = None,
) -> AssessmentOut:
    comment = body.comment if body else ""
    decided = once(response, session, actor=actor, key=idempotency_key, operation="approveAssessment",
                   request={"assessment_id": assessment_id, "comment": comment},
                   run=lambda: assessments.approve_assessment(session, assessment_id, actor=actor,
                                                              comment=comment).id)
    return assessment_out(assessments.get_assessment(session, decided))


@router.post(
    "/{assessment_id}/reject",
    response_model=AssessmentOut,
    summary="Reject a pending assessment with a comment (approver)",
    description="A decided assessment never changes: rejecting or approving it again is a 409." + DECISION_KEY,
    responses=with_headers(errors(400, 401, 403, 404, 409, 413, 415, 422, conflict=DECIDED), 200,
                           "Idempotent-Replayed"),
)
def reject_assessment(
    assessment_id: PathId, body: RejectIn, session: SessionDep, actor: ApproverActor, response: Response,
    idempotency_key: IdempotencyKey = None,
) -> AssessmentOut:
    decided = once(response, session, actor=actor, key=idempotency_key, operation="rejectAssessment",
                   request={"assessment_id": assessment_id, "comment": body.comment},
                   run=lambda: assessments.reject_assessment(session, assessment_id, actor=actor,
                                                             comment=body.comment).id)
    return assessment_out(assessments.get_assessment(session, decided))


def _report_etag(record) -> str:
    # The report shows the stored record only (its print time aside): it changes when the
    # record does, or with the software that renders it.
    return f'W/"report-{record.id}-{record.updated_at.isoformat()}-{record.software_version}-{assessments.software_version()}"'


REPORT = "The report as the pages serve it, for an API key: the same rendering, printed to A4."


def _report(request: Request, session, record, render, media_type: str, headers: dict) -> Response:
    etag = _report_etag(record)
    if matches(request, etag):
        return Response(status_code=304, headers={"ETag": etag})
    try:
        content = render(request, session, None, record)
    except RenderQueueFull:
        raise ReportsBusy() from None
    return Response(content, media_type=media_type, headers={**headers, "ETag": etag, "Cache-Control": "no-cache"})


class ReportsBusy(ServiceError):
    status = 503
    code = "service_unavailable"

    def __init__(self) -> None:
        super().__init__(f"too many PDF reports are being rendered right now; retry in {RenderGate.RETRY_AFTER_S} s")


def _document(media_type: str, description: str) -> dict:
    return with_headers({200: {"content": {media_type: {"schema": {"type": "string", "format": "binary"}
                                                          if media_type == "application/pdf" else {"type": "string"}}},
                               "description": description}} | reading(404), 200, "ETag")


@reports_router.get("/{assessment_id}/report.pdf", response_class=Response, summary="The assessment's report as a PDF",
            description=REPORT, responses=_document("application/pdf", "The report, A4"))
def get_assessment_report_pdf(assessment_id: PathId, request: Request, session: SessionDep,
                              actor: BookingActor) -> Response:
    from app.services.reports import report_pdf_of

    record = assessments.get_assessment(session, assessment_id)
    return _report(request, session, record, report_pdf_of, "application/pdf",
                   {"Content-Disposition": f'attachment; filename="{report_filename(record)}"'})


@reports_router.get("/{assessment_id}/report.html", response_class=Response, summary="The assessment's report page",
            description="The report page, as the pages serve it, for an API key.",
            responses=_document("text/html", "The report page"))
def get_assessment_report_html(assessment_id: PathId, request: Request, session: SessionDep,
                               actor: BookingActor) -> Response:
    from app.services.reports import report_html_of

    return _report(request, session, assessments.get_assessment(session, assessment_id), report_html_of,
                   "text/html; charset=utf-8", {})
