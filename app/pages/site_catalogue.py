"""The site profiles for admins, next to the trailer catalogue: list, add, and edit as a
new version (assessments keep the version they were made on)."""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app import words
from app.db import CommittingRoute, get_session
from app.models import User
from app.pages import forms, site_forms
from app.pages.auth import actor_of, admin_only
from app.pages.rendering import render
from app.pages.versioned import CataloguePages, wants_history
from app.services import sites as site_service

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

PAGES = CataloguePages(list_url="/catalogue/sites", noun="Site", kept="conditions", get=site_service.get_site,
                       form_field_for=site_forms.site_form_field_for)


admin = admin_only(words.SITES_KEPT_BY_ADMINS)


def _form_page(request: Request, user: User, *, raw, errors, site=None, status_code=200):
    return render(
        request, "pages/site_form.html", status_code=status_code, user=user, section="sites",
        site=site, raw=raw, errors=errors, form_error=errors.get("__all__"),
        text_fields=site_forms.SITE_TEXT_FIELDS, number_fields=site_forms.SITE_NUMBER_FIELDS,
        route_field=site_forms.SITE_ROUTE_FIELD, note_field=site_forms.SITE_NOTE_FIELD,
        source_field=site_forms.SITE_SOURCE_FIELD,
    )


@router.get("/catalogue/sites")
def site_list(request: Request, saved: str = "", history: str = "", user: User = Depends(admin),
              db: Session = Depends(get_session, scope="function")):
    with_history = wants_history(history)
    return render(request, "pages/site_list.html", user=user, section="sites", flash=PAGES.saved_message(db, saved),
                  history=with_history, sites=site_service.list_sites(db, include_superseded=with_history))


@router.get("/catalogue/sites/new")
def new_site(request: Request, user: User = Depends(admin)):
    raw = {spec.name: "" for spec in site_forms.SITE_FIELDS}
    raw.update({spec.name: "0" for spec in site_forms.SITE_NUMBER_FIELDS if spec.required})
    raw.update(design_bump_height_m="0.05", safety_margin_deg="5")
    return _form_page(request, user, raw=raw, errors={})


@router.post("/catalogue/sites/new")
def create_site(request: Request, user: User = Depends(admin),
                db: Session = Depends(get_session, scope="function"),
                form: FormData = Depends(forms.submitted_form)):
    parsed = site_forms.parse_site_form(form)
    saved = PAGES.save(db, parsed, lambda values: site_service.create_site(db, values=values, actor=actor_of(user)))
    return saved or _form_page(request, user, raw=parsed.raw, errors=parsed.errors, status_code=422)


@router.get("/catalogue/sites/{site_id}/edit")
def edit_site(request: Request, site_id: str, user: User = Depends(admin),
              db: Session = Depends(get_session, scope="function")):
    site = PAGES.named(db, user, site_id)
    return _form_page(request, user, raw=site_forms.site_form_values(site), errors={}, site=site)


@router.post("/catalogue/sites/{site_id}/edit")
def update_site(request: Request, site_id: str, user: User = Depends(admin),
                db: Session = Depends(get_session, scope="function"),
                form: FormData = Depends(forms.submitted_form)):
    site = PAGES.named(db, user, site_id)
    parsed = site_forms.parse_site_form(form)
    saved = PAGES.save(db, parsed, lambda values: site_service.update_site(
        db, site.id, values=values, actor=actor_of(user)))
    return saved or _form_page(request, user, raw=parsed.raw, errors=parsed.errors,
                               site=site_service.get_site(db, site.id), status_code=422)
