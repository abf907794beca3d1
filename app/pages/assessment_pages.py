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
from app.limits import BOOKING_REF_LENGTH, MAX_CARGO_ITEMS, MAX_OFFSET, has_control_characters
from app.models import ASSESSMENT_STATUSES, CATEGORIES, User
from app.pages import forms, item_forms, site_forms
from app.pages.auth import actor_of, current_user
from app.pages.rendering import CATEGORY_WORDS, environment, page_context, render
from app.pictures import drop_sketch_svg
from app.reports import (
    RenderGate,
    RenderQueueFull,
    Values,
    assessment_view,
    report_context,
    report_filename,
    verdict_pictures,
)
from app.services import assessments as assessment_service
from app.services import audit as audit_service
from app.services import sites as site_service
from app.services import trailers as trailer_service
from app.services.errors import InvalidInput, ServiceError
from app.services.reports import report_pdf_of
from app.words import SAVED, WHY_NOT_APPROVE, decided as decided_words

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

PAGE_SIZE = 25
DROP_SKETCH = drop_sketch_svg()


def _form_specs() -> dict[str, Any]:
    return {
        "cargo_text_fields": forms.CARGO_TEXT_FIELDS,
        "cargo_number_fields": forms.CARGO_NUMBER_FIELDS,
        "cargo_inertia_fields": forms.CARGO_INERTIA_FIELDS,
        "condition_fields": forms.CONDITION_FIELDS,
        "drop_sketch": DROP_SKETCH,
        "override_fields": site_forms.OVERRIDE_FIELDS,
        "tolerance_fields": site_forms.CARGO_TOLERANCE_FIELDS,
    }


def _parse(form) -> forms.ParsedForm:
    parsed = forms.parse_assessment_form(form, box=item_forms.shape_of(form) == item_forms.BOX)
    item_forms.parse_items(form, parsed)
    site_forms.parse_site_choice(form, parsed)
    return parsed


def _items_context(parsed: forms.ParsedForm) -> dict[str, Any]:
    """What the items' fieldsets are drawn from: as many as the form holds."""
    count = item_forms.count_of(parsed.raw)
    return {
        "cargo_shape": item_forms.shape_of(parsed.raw),
        "item_fieldsets": item_forms.FIELDSETS[:count],
        "max_items": MAX_CARGO_ITEMS,
        "item_inertia_open": lambda number: item_forms.inertia_open(parsed.raw, number),
    }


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
        name = (site_forms.SERVICE_TO_FORM.get(problem.field) or item_forms.form_field_for(problem.field)
                or forms.form_field_for(problem.field))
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
        "pictures": verdict_pictures(evaluation.verdict),
        "options": _trailer_options(db, parsed, evaluation),
        "chosen_trailer_id": evaluation.trailer.id,
    }


MISSING_MESSAGES = {"Enter a value.", "Choose a trailer type."}


def _field_labels(errors: dict[str, str]) -> dict[str, list[str]]:
    """Labels of the fields still empty and of those to correct, for the result panel."""
    labels = {spec.name: spec.label for spec in forms.CARGO_TEXT_FIELDS + forms.CARGO_NUMBER_FIELDS
              + forms.CARGO_INERTIA_FIELDS + forms.CONDITION_FIELDS + site_forms.OVERRIDE_FIELDS
              + site_forms.CARGO_TOLERANCE_FIELDS}
    labels.update(item_forms.FIELD_LABELS)
    labels["trailer_type_id"] = "Trailer type"
    labels["site_id"] = "Site"
    named = [(name, message) for name, message in errors.items() if name in labels]
    return {
        "missing_labels": [labels[name] for name, message in named if message in MISSING_MESSAGES],
        "invalid_labels": [labels[name] for name, message in named if message not in MISSING_MESSAGES],
    }


def _form_page(request: Request, db: Session, user: User, parsed: forms.ParsedForm, evaluation,
               status_code: int = 200, focus_item: int | None = None):
    """The form with what was entered. After an edit of the items (``focus_item``, the item
    to bring into view) an empty field is not yet a mistake: only the result panel lists
    what is still to fill in."""
    site = _selected_site(db, parsed)
    labels = _field_labels(parsed.errors)
    errors = parsed.errors if focus_item is None else {
        name: message for name, message in parsed.errors.items() if message not in MISSING_MESSAGES}
    return render(
        request, "pages/assessment_form.html", status_code=status_code, user=user, section="new",
        trailer_types=trailer_service.list_trailer_types(db),
        sites=site_service.list_sites(db), selected_site=site,
        site_placeholders=site_forms.site_placeholders(site),
        selected_trailer=_selected_trailer(db, parsed) if parsed.raw.get("trailer_type_id") else None,
        raw=parsed.raw, errors=errors, form_error=parsed.errors.get("__all__"), **labels,
        inertia_open=any(parsed.raw.get(spec.name) for spec in forms.CARGO_INERTIA_FIELDS),
        focus_item=focus_item, **_items_context(parsed),
        **_result_context(db, parsed, evaluation), **_form_specs(),
    )


@router.get("/assessments/new")
def new_assessment(request: Request, trailer_type_id: str = "", user: User = Depends(current_user),
                   db: Session = Depends(get_session, scope="function")):
    parsed = forms.ParsedForm(raw={"trailer_type_id": trailer_type_id})
    if forms.whole_number(trailer_type_id) is not None:
        parsed.values["trailer_type_id"] = forms.whole_number(trailer_type_id)
    return _form_page(request, db, user, parsed, None)


@router.post("/assessments/new")
def submit_assessment(request: Request, user: User = Depends(current_user),
                      db: Session = Depends(get_session, scope="function"),
                      form: FormData = Depends(forms.submitted_form)):
    values, focus_item = item_forms.edited(form)
    parsed = _parse(values)
    _selected_trailer(db, parsed)
    if focus_item is not None:
        # An edit of the items: the same form again, nothing stored.
        return _form_page(request, db, user, parsed, _evaluate(db, parsed), focus_item=focus_item)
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
    """The live preview: the result panel and the trailer panel as HTML, and field messages;
    with an edit of the items, the items' fieldsets as edited."""
    values, focus_item = item_forms.edited(form)
    parsed = _parse(values)
    selected = _selected_trailer(db, parsed)
    site = _selected_site(db, parsed)
    evaluation = _evaluate(db, parsed)
    labels = _field_labels(parsed.errors)
    context = page_context(
        request, user, raw=parsed.raw, errors=parsed.errors, selected_trailer=selected, selected_site=site,
        **labels, **_result_context(db, parsed, evaluation),
    )
    result_html = environment.get_template("pages/_result.html").render(context)
    result_bar_html = environment.get_template("pages/_result_bar.html").render(context)
    trailer_html = environment.get_template("pages/_trailer_panel.html").render(context)
    site_html = environment.get_template("pages/_site_panel.html").render(context)
    items_html = None
    if focus_item is not None:
        errors = {name: message for name, message in parsed.errors.items() if message not in MISSING_MESSAGES}
        items_html = environment.get_template("pages/_cargo_items.html").render(
            page_context(request, user, raw=parsed.raw, errors=errors, **_items_context(parsed)))
    category = evaluation.results["category"] if evaluation is not None else None
    return JSONResponse(
        {
            "category": category,
            "category_word": CATEGORY_WORDS.get(category) if category else None,
            "errors": {name: message for name, message in parsed.errors.items()},
            "invalid_labels": labels["invalid_labels"],
            "result_html": result_html,
            "result_bar_html": result_bar_html,
            "trailer_html": trailer_html,
            "site_html": site_html,
            "site_placeholders": site_forms.site_placeholders(site),
            "items_html": items_html,
            "focus_item": focus_item,
        },
        headers={"Cache-Control": "no-store"},
    )


def _filter_value(value: str, allowed: tuple[str, ...]) -> str | None:
    return value if value in allowed else None


@router.get("/assessments")
def list_assessments(request: Request, category: str = "", status: str = "", trailer_type_id: str = "",
                     site_id: str = "", booking_ref: str = "", page: str = "1", user: User = Depends(current_user),
                     db: Session = Depends(get_session, scope="function")):
    page_number = forms.whole_number(page) if page else 1
    if page_number is None or page_number < 1:
        return _error_page(request, user, 422, "No such page", "The page number must be a whole number from 1.")
    booking_ref = booking_ref.strip()[:BOOKING_REF_LENGTH]
    filters = {
        "category": _filter_value(category, CATEGORIES),
        "status": _filter_value(status, ASSESSMENT_STATUSES),
        "trailer_type_id": forms.whole_number(trailer_type_id),
        "site_id": forms.whole_number(site_id),
        "booking_ref": booking_ref or None,
    }
    offset = (page_number - 1) * PAGE_SIZE
    try:
        items, total = ([], 0) if offset > MAX_OFFSET else assessment_service.list_assessments(
            db, **filters, limit=PAGE_SIZE, offset=offset
        )
    except InvalidInput as error:
        problem = error.fields[0]
        return _error_page(request, user, 422, "Cannot filter the list",
                           _sentence(f"the {problem.field.replace('_', ' ')} {problem.reason}"))
    pages = max(1, -(-total // PAGE_SIZE))
    if page_number > pages:
        return _error_page(request, user, 404, "No such page",
                           f"Page {page_number} does not exist; this list has {pages} page{'s' if pages > 1 else ''}.")
    page = page_number
    query = {key: value for key, value in filters.items() if value is not None}
    return render(
        request, "pages/assessment_list.html", user=user, section="list",
        items=items, total=total, page=page, pages=pages, filters=filters,
        categories=CATEGORIES, statuses=ASSESSMENT_STATUSES,
        trailer_types=trailer_service.list_trailer_types(db), sites=site_service.list_sites(db),
        previous_url=f"/assessments?{urlencode({**query, 'page': page - 1})}" if page > 1 else None,
        next_url=f"/assessments?{urlencode({**query, 'page': page + 1})}" if page < pages else None,
    )


def _error_page(request: Request, user: User, status_code: int, heading: str, message: str):
    return render(request, "pages/error.html", status_code=status_code, user=user, heading=heading, message=message)


def _not_found(request: Request, user: User, what: str):
    return _error_page(request, user, 404, "Not found", f"{what} does not exist.")


def _sentence(reason: str) -> str:
    message = reason[:1].upper() + reason[1:]
    return message if message.endswith(".") else message + "."


def _stored_assessment(db: Session, assessment_id: str):
    """The assessment a URL names, or None when there is none (whatever the URL says)."""
    return forms.stored_record(db, assessment_id, assessment_service.get_assessment)


def _detail_page(request: Request, db: Session, user: User, record, status_code: int = 200,
                 decision_error: str | None = None, comment: str = "", flash: str | None = None):
    events, _ = audit_service.list_events(db, entity="assessment", entity_id=record.id)
    rights = assessment_service.decision_rights(actor_of(user), record)
    return render(
        request, "pages/assessment_detail.html", status_code=status_code, user=user, section="list",
        view=assessment_view(db, record), record=record, events=events,
        decision_error=decision_error, comment=comment, flash=flash, rights=rights,
        why_not=WHY_NOT_APPROVE.get(rights.approve_refused_by),
    )


@router.get("/assessments/{assessment_id}")
def assessment_detail(request: Request, assessment_id: str, saved: str = "", decided: str = "",
                      user: User = Depends(current_user), db: Session = Depends(get_session, scope="function")):
    record = _stored_assessment(db, assessment_id)
    if record is None:
        return _not_found(request, user, f"Assessment {assessment_id[:40]}")
    flash = None
    if saved == "1":
        flash = SAVED
    elif decided in ("approved", "rejected"):
        flash = decided_words(decided)
    return _detail_page(request, db, user, record, flash=flash)


def _decide(request: Request, assessment_id: str, user: User, db: Session, form: FormData, decision: str):
    comment = form.get("comment", "")
    comment = comment if isinstance(comment, str) else ""
    record = _stored_assessment(db, assessment_id)
    if record is None:
        return _not_found(request, user, f"Assessment {assessment_id[:40]}")
    decide = (assessment_service.approve_assessment if decision == "approved"
              else assessment_service.reject_assessment)
    try:
        decide(db, record.id, actor=actor_of(user), comment=comment)
    except ServiceError as error:
        message = error.fields[0].reason if isinstance(error, InvalidInput) and error.fields else error.message
        db.rollback()
        record = assessment_service.get_assessment(db, record.id)
        # The comment is shown again for correcting, but not with characters it cannot hold.
        shown_comment = "" if has_control_characters(comment) else comment
        return _detail_page(request, db, user, record, status_code=error.status,
                            decision_error=_sentence(message), comment=shown_comment)
    return RedirectResponse(f"/assessments/{record.id}?decided={decision}", status_code=303)


@router.post("/assessments/{assessment_id}/approve")
def approve(request: Request, assessment_id: str, user: User = Depends(current_user),
            db: Session = Depends(get_session, scope="function"),
            form: FormData = Depends(forms.submitted_form)):
    return _decide(request, assessment_id, user, db, form, "approved")


@router.post("/assessments/{assessment_id}/reject")
def reject(request: Request, assessment_id: str, user: User = Depends(current_user),
           db: Session = Depends(get_session, scope="function"),
           form: FormData = Depends(forms.submitted_form)):
    return _decide(request, assessment_id, user, db, form, "rejected")


def _renders_busy(request: Request, user: User):
    response = _error_page(request, user, 503, "Busy rendering reports",
                           f"Too many reports are being made right now. Try again in "
                           f"{RenderGate.RETRY_AFTER_S} seconds.")
    response.headers["Retry-After"] = str(RenderGate.RETRY_AFTER_S)
    return response


# A report's slot is taken before its context is built: the pictures, with the simulated
# curve, are most of its cost, and a refusal must come at once.
@router.get("/assessments/{assessment_id}/report")
def report(request: Request, assessment_id: str, user: User = Depends(current_user),
           db: Session = Depends(get_session, scope="function")):
    record = _stored_assessment(db, assessment_id)
    if record is None:
        return _not_found(request, user, f"Assessment {assessment_id[:40]}")
    try:
        with request.app.state.pdf_renders.slot():
            return render(request, "report/report.html", user=user, **report_context(db, record, for_pdf=False))
    except RenderQueueFull:
        return _renders_busy(request, user)


@router.get("/assessments/{assessment_id}/report.pdf")
def report_download(request: Request, assessment_id: str, user: User = Depends(current_user),
                    db: Session = Depends(get_session, scope="function")):
    record = _stored_assessment(db, assessment_id)
    if record is None:
        return _not_found(request, user, f"Assessment {assessment_id[:40]}")
    try:
        pdf = report_pdf_of(request, db, user, record)
    except RenderQueueFull:
        return _renders_busy(request, user)
    return Response(
        pdf,
        media_type="application/pdf",
        headers={
            "Content-Disposition": f'attachment; filename="{report_filename(record)}"',
            "Cache-Control": "no-store",
        },
    )
