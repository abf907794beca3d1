"""The trailer catalogue for admins: list, add and edit trailer types.

An edit never changes a stored type: the service stores the edited figures as the type's
next version, and assessments keep the version they were made with.
"""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app import words
from app.db import CommittingRoute, get_session
from app.models import User
from app.pages import forms
from app.pages.auth import actor_of, admin_only
from app.pages.rendering import render
from app.pages.versioned import CataloguePages, wants_history
from app.services import trailers as trailer_service

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

PAGES = CataloguePages(list_url="/catalogue/trailer-types", noun="Trailer type", kept="figures",
                       get=trailer_service.get_trailer_type, form_field_for=forms.trailer_form_field_for)


admin = admin_only(words.TRAILER_CATALOGUE_KEPT_BY_ADMINS)


def _form_page(request: Request, user: User, *, raw, errors, trailer=None, status_code=200):
    return render(
        request, "pages/trailer_form.html", status_code=status_code, user=user, section="catalogue",
        trailer=trailer, raw=raw, errors=errors, form_error=errors.get("__all__"),
        text_fields=forms.TRAILER_TEXT_FIELDS, number_fields=forms.TRAILER_NUMBER_FIELDS,
        source_field=forms.TRAILER_SOURCE_FIELD, limits_source_field=forms.TRAILER_LIMITS_SOURCE_FIELD,
    )


@router.get("/catalogue/trailer-types")
def catalogue(request: Request, saved: str = "", history: str = "", user: User = Depends(admin),
              db: Session = Depends(get_session, scope="function")):
    with_history = wants_history(history)
    return render(request, "pages/trailer_list.html", user=user, section="catalogue",
                  trailer_types=trailer_service.list_trailer_types(db, include_superseded=with_history),
                  flash=PAGES.saved_message(db, saved), history=with_history)


@router.get("/catalogue/trailer-types/new")
def new_trailer_type(request: Request, user: User = Depends(admin)):
    defaults = {spec.name: "" for spec in forms.TRAILER_FIELDS}
    defaults.update(tyre_stiffness_n_per_m="10000000", tyre_damping_ns_per_m="150000", side_overhang_limit_m="0",
                    rear_overhang_limit_m="0", front_overhang_limit_m="0")
    return _form_page(request, user, raw=defaults, errors={})


@router.post("/catalogue/trailer-types/new")
def create_trailer_type(request: Request, user: User = Depends(admin),
                        db: Session = Depends(get_session, scope="function"),
                        form: FormData = Depends(forms.submitted_form)):
    parsed = forms.parse_trailer_form(form)
    saved = PAGES.save(db, parsed, lambda values: trailer_service.create_trailer_type(
        db, values=values, actor=actor_of(user)))
    return saved or _form_page(request, user, raw=parsed.raw, errors=parsed.errors, status_code=422)


@router.get("/catalogue/trailer-types/{trailer_type_id}/edit")
def edit_trailer_type(request: Request, trailer_type_id: str, user: User = Depends(admin),
                      db: Session = Depends(get_session, scope="function")):
    trailer = PAGES.named(db, user, trailer_type_id)
    return _form_page(request, user, raw=forms.trailer_form_values(trailer), errors={}, trailer=trailer)


@router.post("/catalogue/trailer-types/{trailer_type_id}/edit")
def update_trailer_type(request: Request, trailer_type_id: str, user: User = Depends(admin),
                        db: Session = Depends(get_session, scope="function"),
                        form: FormData = Depends(forms.submitted_form)):
    trailer = PAGES.named(db, user, trailer_type_id)
    parsed = forms.parse_trailer_form(form)
    saved = PAGES.save(db, parsed, lambda values: trailer_service.update_trailer_type(
        db, trailer.id, values=values, actor=actor_of(user)))
    return saved or _form_page(request, user, raw=parsed.raw, errors=parsed.errors,
                               trailer=trailer_service.get_trailer_type(db, trailer.id), status_code=422)
