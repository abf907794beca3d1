"""Assessment pages: the new-assessment form with its live preview, the list, the detail
page with the approver's decision, and the report."""

from __future__ import annotations

from typing import Any
from urllib.parse import urlencode

from fastapi import APIRouter, Depends, Request
from fastapi.responses import JSONResponse, RedirectResponse, Response
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app.db import CommittingRoute, get_session
from app.models import ASSESSMENT_STATUSES, CATEGORIES, User
from app.pages import forms, site_forms
from app.pages.auth import actor_of, current_user
from app.pages.rendering import CATEGORY_WORDS, environment, page_context, render
from app.reports import Values, assessment_view, pictures_for, report_context, report_filename, report_pdf
from app.services import assessments as assessment_service
from app.services import audit as audit_service
from app.services import sites as site_service
from app.services import trailers as trailer_service
from app.services.errors import InvalidInput, NotFound, ServiceError

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

PAGE_SIZE = 25


def _form_specs() -> dict[str, Any]:
    return {
        "cargo_text_fields": forms.CARGO_TEXT_FIELDS,
        "cargo_number_fields": forms.CARGO_NUMBER_FIELDS,
        "cargo_inertia_fields": forms.CARGO_INERTIA_FIELDS,
        "condition_fields": forms.CONDITION_FIELDS,
        "override_fields": site_forms.OVERRIDE_FIELDS,
        "tolerance_fields": site_forms.CARGO_TOLERANCE_FIELDS,
    }


def _parse(form) -> forms.ParsedForm:
    parsed = forms.parse_assessment_form(form)
    site_forms.parse_site_choice(form, parsed)
    return parsed


def _service_request(parsed: forms.ParsedForm) -> dict[str, Any]:
    """The service's request from a valid form: the trailer, the cargo with its tolerances,
    and the site with the overrides entered."""
    body = forms.assessment_request(parsed)
    body["cargo"].update(site_forms.cargo_tolerances(parsed))
    values = parsed.values
    body["site"] = assessment_service.SiteRequest(
        site_id=values.get("site_id"),
        conditions=site_forms.condition_overrides(parsed),
        design_bump_height_m=values.get("design_bump_height_m"),
        safety_margin_deg=values.get("safety_margin_deg"),
    )
    return body


def _selected_site(db: Session, parsed: forms.ParsedForm):
    site_id = parsed.values.get("site_id")
    try:
        return site_service.get_current_site(db, site_id) if site_id else site_service.default_site(db)
    except ServiceError:
        parsed.errors["site_id"] = "This site profile is not current; choose another."
        return None


def _selected_trailer(db: Session, parsed: forms.ParsedForm):
    trailer_type_id = parsed.values.get("trailer_type_id")
    if trailer_type_id is None:
        return None
    try:
        return trailer_service.get_current_trailer_type(db, trailer_type_id)
    except ServiceError:
        parsed.errors["trailer_type_id"] = "This trailer type is not in the current catalogue; choose another."
        return None


def _apply_service_problems(parsed: forms.ParsedForm, error: InvalidInput) -> None:
    for problem in error.fields:
        name = site_forms.SERVICE_TO_FORM.get(problem.field) or forms.form_field_for(problem.field)
        message = problem.reason[:1].upper() + problem.reason[1:]
        if not message.endswith("."):
            message += "."
        parsed.errors.setdefault(name, message)


def _evaluate(db: Session, parsed: forms.ParsedForm):
    """The service's evaluation of a valid form, or None with the problems on the form."""
    if not parsed.ok:
        return None
    try:
        return assessment_service.evaluate(db, **_service_request(parsed))
    except InvalidInput as error:
        _apply_service_problems(parsed, error)
    except ServiceError as error:
        parsed.errors["__all__"] = error.message
    return None


def _trailer_options(db: Session, parsed: forms.ParsedForm, evaluation) -> list[dict[str, Any]]:
    """The same cargo on every current trailer type, best first: "which trailer should carry this?"."""
    if evaluation is None:
        return []
    body = _service_request(parsed)
    return assessment_service.trailer_options(db, cargo=body["cargo"], site=body["site"]).options


def _result_context(db: Session, parsed: forms.ParsedForm, evaluation) -> dict[str, Any]:
    if evaluation is None:
        return {"result": None, "inputs": {}, "pictures": None, "options": [], "chosen_trailer_id": None,
                "cargo_mass_kg": None}
    return {
        "result": Values(evaluation.results),
        "inputs": evaluation.inputs,
        "cargo_mass_kg": evaluation.inputs["cargo"]["mass_kg"],
        "pictures": pictures_for(evaluation.inputs, evaluation.results),
        "options": _trailer_options(db, parsed, evaluation),
        "chosen_trailer_id": evaluation.trailer.id,
    }


MISSING_MESSAGES = {"Enter a value.", "Choose a trailer type."}


def _field_labels(errors: dict[str, str]) -> dict[str, list[str]]:
    """Labels of the fields still empty and of those to correct, for the result panel."""
    labels = {spec.name: spec.label for spec in forms.CARGO_TEXT_FIELDS + forms.CARGO_NUMBER_FIELDS
              + forms.CARGO_INERTIA_FIELDS + forms.CONDITION_FIELDS + site_forms.OVERRIDE_FIELDS
              + site_forms.CARGO_TOLERANCE_FIELDS}
    labels["trailer_type_id"] = "Trailer type"
    labels["site_id"] = "Site"
    named = [(name, message) for name, message in errors.items() if name in labels]
    return {
        "missing_labels": [labels[name] for name, message in named if message in MISSING_MESSAGES],
        "invalid_labels": [labels[name] for name, message in named if message not in MISSING_MESSAGES],
    }


def _form_page(request: Request, db: Session, user: User, parsed: forms.ParsedForm, evaluation,
               status_code: int = 200):
    site = _selected_site(db, parsed)
    return render(
        request, "pages/assessment_form.html", status_code=status_code, user=user, section="new",
        trailer_types=trailer_service.list_trailer_types(db),
        sites=site_service.list_sites(db), selected_site=site,
        site_placeholders=site_forms.site_placeholders(site),
        selected_trailer=_selected_trailer(db, parsed) if parsed.raw.get("trailer_type_id") else None,
        raw=parsed.raw, errors=parsed.errors, form_error=parsed.errors.get("__all__"),
        **_field_labels(parsed.errors),
        inertia_open=any(parsed.raw.get(spec.name) for spec in forms.CARGO_INERTIA_FIELDS),
        **_result_context(db, parsed, evaluation), **_form_specs(),
    )


@router.get("/assessments/new")
def new_assessment(request: Request, trailer_type_id: str = "", user: User = Depends(current_user),
                   db: Session = Depends(get_session, scope="function")):
    parsed = forms.ParsedForm(raw={"trailer_type_id": trailer_type_id})
    if trailer_type_id.isdigit():
        parsed.values["trailer_type_id"] = int(trailer_type_id)
    return _form_page(request, db, user, parsed, None)


@router.post("/assessments/new")
def submit_assessment(request: Request, user: User = Depends(current_user),
                      db: Session = Depends(get_session, scope="function"),
                      form: FormData = Depends(forms.submitted_form)):
    parsed = _parse(form)
    _selected_trailer(db, parsed)
    if form.get("action") == "save" and parsed.ok:
        try:
            assessment = assessment_service.create_assessment(
                db, **_service_request(parsed), actor=actor_of(user)
            )
        except InvalidInput as error:
            db.rollback()
            _apply_service_problems(parsed, error)
        except ServiceError as error:
            db.rollback()
            parsed.errors["__all__"] = error.message
        else:
            return RedirectResponse(f"/assessments/{assessment.id}?saved=1", status_code=303)
        return _form_page(request, db, user, parsed, None, status_code=422)
    evaluation = _evaluate(db, parsed)
    return _form_page(request, db, user, parsed, evaluation, status_code=200 if parsed.ok else 422)


@router.post("/pages-api/preview")
def preview(request: Request, user: User = Depends(current_user),
            db: Session = Depends(get_session, scope="function"),
            form: FormData = Depends(forms.submitted_form)):
    """The live preview: the result panel and the trailer panel as HTML, and field messages."""
    parsed = _parse(form)
    selected = _selected_trailer(db, parsed)
    site = _selected_site(db, parsed)
    evaluation = _evaluate(db, parsed)
    context = page_context(
        request, user, raw=parsed.raw, errors=parsed.errors, selected_trailer=selected, selected_site=site,
        **_field_labels(parsed.errors), **_result_context(db, parsed, evaluation),
    )
    result_html = environment.get_template("pages/_result.html").render(context)
    trailer_html = environment.get_template("pages/_trailer_panel.html").render(context)
    site_html = environment.get_template("pages/_site_panel.html").render(context)
    category = evaluation.results["category"] if evaluation is not None else None
    return JSONResponse(
        {
            "category": category,
            "category_word": CATEGORY_WORDS.get(category) if category else None,
            "errors": {name: message for name, message in parsed.errors.items()},
            "result_html": result_html,
            "trailer_html": trailer_html,
            "site_html": site_html,
            "site_placeholders": site_forms.site_placeholders(site),
        },
        headers={"Cache-Control": "no-store"},
    )


def _filter_value(value: str, allowed: tuple[str, ...]) -> str | None:
    return value if value in allowed else None


@router.get("/assessments")
def list_assessments(request: Request, category: str = "", status: str = "", trailer_type_id: str = "",
                     booking_ref: str = "", page: str = "1", user: User = Depends(current_user),
                     db: Session = Depends(get_session, scope="function")):
    page = max(int(page), 1) if page.isdigit() else 1
    booking_ref = booking_ref.strip()[:64]
    filters = {
        "category": _filter_value(category, CATEGORIES),
        "status": _filter_value(status, ASSESSMENT_STATUSES),
        "trailer_type_id": int(trailer_type_id) if trailer_type_id.isdigit() else None,
        "booking_ref": booking_ref or None,
    }
    items, total = assessment_service.list_assessments(
        db, **filters, limit=PAGE_SIZE, offset=(page - 1) * PAGE_SIZE
    )
    query = {key: value for key, value in filters.items() if value is not None}
    pages = max(1, -(-total // PAGE_SIZE))
    return render(
        request, "pages/assessment_list.html", user=user, section="list",
        items=items, total=total, page=page, pages=pages, filters=filters,
        categories=CATEGORIES, statuses=ASSESSMENT_STATUSES,
        trailer_types=trailer_service.list_trailer_types(db),
        previous_url=f"/assessments?{urlencode({**query, 'page': page - 1})}" if page > 1 else None,
        next_url=f"/assessments?{urlencode({**query, 'page': page + 1})}" if page < pages else None,
    )


def _not_found(request: Request, user: User, what: str):
    return render(request, "pages/error.html", status_code=404, user=user,
                  heading="Not found", message=f"{what} does not exist.")


def decision_rights(user: User, record) -> dict[str, Any]:
    """Whether this user may decide this assessment, and if not, why, in words."""
    actor = actor_of(user)
    if record.status != "pending":
        return {"can_decide": False, "why_not": None}
    if not actor.has_role("approver"):
        return {"can_decide": False,
                "why_not": "Waiting for an approver. Planners cannot approve or reject assessments."}
    if record.created_by == actor.label:
        return {"can_decide": False, "can_reject": True,
                "why_not": "You created this assessment, so another approver must approve it. You may still reject it."}
    return {"can_decide": True, "why_not": None}


def _detail_page(request: Request, db: Session, user: User, record, status_code: int = 200,
                 decision_error: str | None = None, comment: str = "", flash: str | None = None):
    events, _ = audit_service.list_events(db, entity="assessment", entity_id=record.id)
    rights = decision_rights(user, record)
    return render(
        request, "pages/assessment_detail.html", status_code=status_code, user=user, section="list",
        view=assessment_view(record), record=record, events=events,
        decision_error=decision_error, comment=comment, flash=flash,
        can_decide=rights["can_decide"], can_reject=rights.get("can_reject", rights["can_decide"]),
        why_not=rights["why_not"],
    )


@router.get("/assessments/{assessment_id}")
def assessment_detail(request: Request, assessment_id: int, saved: int = 0, decided: str = "",
                      user: User = Depends(current_user), db: Session = Depends(get_session, scope="function")):
    try:
        record = assessment_service.get_assessment(db, assessment_id)
    except NotFound:
        return _not_found(request, user, f"Assessment {assessment_id}")
    flash = None
    if saved:
        flash = "Saved. The assessment is pending until an approver approves or rejects it."
    elif decided in ("approved", "rejected"):
        flash = f"Assessment {decided}. It can no longer be changed."
    return _detail_page(request, db, user, record, flash=flash)


def _decide(request: Request, assessment_id: int, user: User, db: Session, form: FormData, decision: str):
    comment = str(form.get("comment", ""))
    try:
        record = assessment_service.get_assessment(db, assessment_id)
    except NotFound:
        return _not_found(request, user, f"Assessment {assessment_id}")
    decide = (assessment_service.approve_assessment if decision == "approved"
              else assessment_service.reject_assessment)
    try:
        decide(db, assessment_id, actor=actor_of(user), comment=comment)
    except ServiceError as error:
        message = error.fields[0].reason if isinstance(error, InvalidInput) and error.fields else error.message
        db.rollback()
        record = assessment_service.get_assessment(db, assessment_id)
        return _detail_page(request, db, user, record, status_code=error.status,
                            decision_error=message[:1].upper() + message[1:], comment=comment)
    return RedirectResponse(f"/assessments/{assessment_id}?decided={decision}", status_code=303)


@router.post("/assessments/{assessment_id}/approve")
def approve(request: Request, assessment_id: int, user: User = Depends(current_user),
            db: Session = Depends(get_session, scope="function"),
            form: FormData = Depends(forms.submitted_form)):
    return _decide(request, assessment_id, user, db, form, "approved")


@router.post("/assessments/{assessment_id}/reject")
def reject(request: Request, assessment_id: int, user: User = Depends(current_user),
           db: Session = Depends(get_session, scope="function"),
           form: FormData = Depends(forms.submitted_form)):
    return _decide(request, assessment_id, user, db, form, "rejected")


@router.get("/assessments/{assessment_id}/report")
def report(request: Request, assessment_id: int, user: User = Depends(current_user),
           db: Session = Depends(get_session, scope="function")):
    try:
        record = assessment_service.get_assessment(db, assessment_id)
    except NotFound:
        return _not_found(request, user, f"Assessment {assessment_id}")
    return render(request, "report/report.html", user=user, **report_context(record, for_pdf=False))


@router.get("/assessments/{assessment_id}/report.pdf")
def report_download(request: Request, assessment_id: int, user: User = Depends(current_user),
                    db: Session = Depends(get_session, scope="function")):
    try:
        record = assessment_service.get_assessment(db, assessment_id)
    except NotFound:
        return _not_found(request, user, f"Assessment {assessment_id}")
    html = environment.get_template("report/report.html").render(
        page_context(request, user, **report_context(record, for_pdf=True))
    )
    return Response(
        report_pdf(html),
        media_type="application/pdf",
        headers={
            "Content-Disposition": f'attachment; filename="{report_filename(record)}"',
            "Cache-Control": "no-store",
        },
    )
