"""The site profiles for admins, next to the trailer catalogue: list, add, and edit as a
new version (assessments keep the version they were made on)."""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request
from fastapi.responses import RedirectResponse
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app.db import CommittingRoute, get_session
from app.models import User
from app.pages import forms, site_forms
from app.pages.auth import actor_of, current_user
from app.pages.rendering import render
from app.services import sites as site_service
from app.services.errors import InvalidInput, NotFound, ServiceError

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)


def _forbidden(request: Request, user: User):
    return render(request, "pages/error.html", status_code=403, user=user, heading="Admins only",
                  message="Site profiles are kept by admins. Ask an admin to add or correct a site.")


def _not_found(request: Request, user: User, site_id: int):
    return render(request, "pages/error.html", status_code=404, user=user, heading="Not found",
                  message=f"Site {site_id} does not exist.", back_url="/catalogue/sites")


def _form_page(request: Request, user: User, *, raw, errors, site=None, status_code=200):
    return render(
        request, "pages/site_form.html", status_code=status_code, user=user, section="sites",
        site=site, raw=raw, errors=errors, form_error=errors.get("__all__"),
        text_fields=site_forms.SITE_TEXT_FIELDS, number_fields=site_forms.SITE_NUMBER_FIELDS,
        route_field=site_forms.SITE_ROUTE_FIELD, note_field=site_forms.SITE_NOTE_FIELD,
        source_field=site_forms.SITE_SOURCE_FIELD,
    )


def _apply_problems(parsed: forms.ParsedForm, error: ServiceError) -> None:
    if isinstance(error, InvalidInput) and error.fields:
        for problem in error.fields:
            reason = problem.reason[:1].upper() + problem.reason[1:]
            parsed.errors.setdefault(site_forms.site_form_field_for(problem.field),
                                     reason if reason.endswith(".") else reason + ".")
    else:
        parsed.errors["__all__"] = error.message[:1].upper() + error.message[1:]


@router.get("/catalogue/sites")
def site_list(request: Request, saved: str = "", history: int = 0, user: User = Depends(current_user),
              db: Session = Depends(get_session, scope="function")):
    if user.role != "admin":
        return _forbidden(request, user)
    flash = None
    if saved.isdigit():
        try:
            stored = site_service.get_site(db, int(saved))
        except NotFound:
            stored = None
        if stored is not None:
            flash = (f"Saved {stored.name} as version {stored.version}. Assessments made earlier "
                     "keep the conditions they were made with.")
    return render(request, "pages/site_list.html", user=user, section="sites", flash=flash, history=bool(history),
                  sites=site_service.list_sites(db, include_superseded=bool(history)))


@router.get("/catalogue/sites/new")
def new_site(request: Request, user: User = Depends(current_user)):
    if user.role != "admin":
        return _forbidden(request, user)
    raw = {spec.name: "" for spec in site_forms.SITE_FIELDS}
    raw.update({spec.name: "0" for spec in site_forms.SITE_NUMBER_FIELDS if spec.required})
    raw.update(design_bump_height_m="0.05", safety_margin_deg="5")
    return _form_page(request, user, raw=raw, errors={})


@router.post("/catalogue/sites/new")
def create_site(request: Request, user: User = Depends(current_user),
                db: Session = Depends(get_session, scope="function"),
                form: FormData = Depends(forms.submitted_form)):
    if user.role != "admin":
        return _forbidden(request, user)
    parsed = site_forms.parse_site_form(form)
    if parsed.ok:
        try:
            site = site_service.create_site(db, values=parsed.values, actor=actor_of(user))
        except ServiceError as error:
            db.rollback()
            _apply_problems(parsed, error)
        else:
            return RedirectResponse(f"/catalogue/sites?saved={site.id}", status_code=303)
    return _form_page(request, user, raw=parsed.raw, errors=parsed.errors, status_code=422)


@router.get("/catalogue/sites/{site_id}/edit")
def edit_site(request: Request, site_id: int, user: User = Depends(current_user),
              db: Session = Depends(get_session, scope="function")):
    if user.role != "admin":
        return _forbidden(request, user)
    try:
        site = site_service.get_site(db, site_id)
    except NotFound:
        return _not_found(request, user, site_id)
    return _form_page(request, user, raw=site_forms.site_form_values(site), errors={}, site=site)


@router.post("/catalogue/sites/{site_id}/edit")
def update_site(request: Request, site_id: int, user: User = Depends(current_user),
                db: Session = Depends(get_session, scope="function"),
                form: FormData = Depends(forms.submitted_form)):
    if user.role != "admin":
        return _forbidden(request, user)
    try:
        site = site_service.get_site(db, site_id)
    except NotFound:
        return _not_found(request, user, site_id)
    parsed = site_forms.parse_site_form(form)
    if parsed.ok:
        try:
            updated = site_service.update_site(db, site_id, values=parsed.values, actor=actor_of(user))
        except ServiceError as error:
            db.rollback()
            _apply_problems(parsed, error)
            site = site_service.get_site(db, site_id)
        else:
            return RedirectResponse(f"/catalogue/sites?saved={updated.id}", status_code=303)
    return _form_page(request, user, raw=parsed.raw, errors=parsed.errors, site=site, status_code=422)
