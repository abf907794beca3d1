"""Decision webhooks for admins: register endpoints, pause them, rotate their secrets, send
a test event, see every delivery and send any of them again."""

from __future__ import annotations

import math

from fastapi import APIRouter, Depends, Request
from fastapi.responses import RedirectResponse
from sqlalchemy.orm import Session
from starlette.datastructures import FormData

from app import words
from app.db import CommittingRoute, get_session
from app.models import WEBHOOK_EVENTS, User
from app.pages import forms
from app.pages.auth import PageRefused, actor_of, admin_only
from app.pages.rendering import render
from app.services import webhooks
from app.services.errors import InvalidInput, NotFound
from app.services.webhook_urls import AddressPolicy

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

LIST_URL = "/catalogue/webhooks"

EVENT_WORDS = {
    "assessment.created": "Assessment created",
    "assessment.approved": "Assessment approved",
    "assessment.rejected": "Assessment rejected",
    "webhook.test": "Test event",
}
DONE_WORDS = {
    "test": "A test event is on its way. It appears below once sent.",
    "rotated": "The secret is rotated. Deliveries are signed with the new one from now on.",
    "redelivered": "The delivery is sent again shortly.",
}


admin = admin_only(words.WEBHOOKS_KEPT_BY_ADMINS)


def _list_page(request: Request, db: Session, user: User, *, raw=None, errors=None, flash=None, status_code=200):
    return render(
        request, "pages/webhook_list.html", status_code=status_code, user=user, section="webhooks",
        endpoints=webhooks.list_endpoints(db), raw=raw or {"events": list(WEBHOOK_EVENTS)}, errors=errors or {},
        flash=flash, event_words=EVENT_WORDS, limits=webhooks,
    )


@router.get("/catalogue/webhooks")
def endpoint_list(request: Request, saved: str = "", user: User = Depends(admin),
                  db: Session = Depends(get_session, scope="function")):
    flash = "Endpoint registered. It gets the chosen events from now on." if saved else None
    return _list_page(request, db, user, flash=flash)


@router.post("/catalogue/webhooks")
def register(request: Request, user: User = Depends(admin),
             db: Session = Depends(get_session, scope="function"),
             form: FormData = Depends(forms.submitted_form)):
    raw = {
        "url": str(form.get("url", "")),
        "events": [str(event) for event in form.getlist("events")],
        "description": str(form.get("description", "")),
    }
    try:
        webhooks.register_endpoint(
            db,
            values=webhooks.EndpointValues(url=raw["url"], events=tuple(raw["events"]),
                                           secret=str(form.get("secret", "")), description=raw["description"]),
            addresses=AddressPolicy.from_settings(request.app.state.settings), actor=actor_of(user),
        )
    except InvalidInput as error:
        db.rollback()
        errors = _field_errors(error)
        # The secret is not sent back into the page.
        return _list_page(request, db, user, raw=raw, errors=errors, status_code=422)
    return RedirectResponse("/catalogue/webhooks?saved=1", status_code=303)


def named_endpoint(endpoint_id: str, user: User = Depends(admin),
                   db: Session = Depends(get_session, scope="function")):
    """The endpoint the URL names, for an admin. Whatever the URL says (a huge number,
    letters): an id that names no endpoint is the not-found page."""
    endpoint = forms.stored_record(db, endpoint_id, webhooks.get_endpoint)
    if endpoint is None:
        raise PageRefused.not_found(user, f"Webhook endpoint {endpoint_id[:40]} does not exist.", LIST_URL)
    return endpoint


def _detail_page(request: Request, db: Session, user: User, endpoint, *, flash=None, raw=None, errors=None,
                 status_code=200):
    return render(request, "pages/webhook_detail.html", status_code=status_code, user=user, section="webhooks",
                  endpoint=endpoint, deliveries=webhooks.list_deliveries(db, endpoint.id), event_words=EVENT_WORDS,
                  rotation_ends_at=webhooks.rotation_ends_at(endpoint), limits=webhooks, flash=flash,
                  raw=raw or {}, errors=errors or {})


def _hours(text: str) -> float | None:
    try:
        value = float(text.strip().replace(",", "."))
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _field_errors(error: InvalidInput, renamed: dict[str, str] | None = None) -> dict[str, str]:
    errors: dict[str, str] = {}
    for problem in error.fields:
        field = (renamed or {}).get(problem.field, problem.field)
        errors.setdefault(field, problem.reason[:1].upper() + problem.reason[1:] + ".")
    return errors


@router.get("/catalogue/webhooks/{endpoint_id}")
def endpoint_detail(request: Request, done: str = "", endpoint=Depends(named_endpoint), user: User = Depends(admin),
                    db: Session = Depends(get_session, scope="function")):
    return _detail_page(request, db, user, endpoint, flash=DONE_WORDS.get(done))


@router.post("/catalogue/webhooks/{endpoint_id}/active")
def change_active(request: Request, endpoint=Depends(named_endpoint), user: User = Depends(admin),
                  db: Session = Depends(get_session, scope="function"),
                  form: FormData = Depends(forms.submitted_form)):
    webhooks.set_endpoint_active(db, endpoint.id, active=form.get("active") == "true", actor=actor_of(user))
    return RedirectResponse(f"/catalogue/webhooks/{endpoint.id}", status_code=303)


@router.post("/catalogue/webhooks/{endpoint_id}/test")
def send_test_event(request: Request, endpoint=Depends(named_endpoint), user: User = Depends(admin),
                    db: Session = Depends(get_session, scope="function"),
                    form: FormData = Depends(forms.submitted_form)):
    webhooks.send_test_event(db, endpoint.id, actor=actor_of(user))
    return RedirectResponse(f"/catalogue/webhooks/{endpoint.id}?done=test", status_code=303)


@router.post("/catalogue/webhooks/{endpoint_id}/secret")
def rotate_secret(request: Request, endpoint=Depends(named_endpoint), user: User = Depends(admin),
                  db: Session = Depends(get_session, scope="function"),
                  form: FormData = Depends(forms.submitted_form)):
    raw = {"overlap_hours": str(form.get("overlap_hours", ""))}
    hours = _hours(raw["overlap_hours"])
    try:
        if hours is None:
            raise InvalidInput.one("overlap_hours", "must be a number of hours, such as 24")
        webhooks.rotate_secret(db, endpoint.id, secret=str(form.get("secret", "")), overlap_s=hours * 3600,
                               actor=actor_of(user))
    except InvalidInput as error:
        db.rollback()
        endpoint = webhooks.get_endpoint(db, endpoint.id)
        errors = _field_errors(error, {"overlap_seconds": "overlap_hours"})
        return _detail_page(request, db, user, endpoint, raw=raw, errors=errors, status_code=422)
    return RedirectResponse(f"/catalogue/webhooks/{endpoint.id}?done=rotated", status_code=303)


@router.post("/catalogue/webhooks/{endpoint_id}/deliveries/{delivery_id}/redeliver")
def redeliver(request: Request, delivery_id: str, endpoint=Depends(named_endpoint), user: User = Depends(admin),
              db: Session = Depends(get_session, scope="function"),
              form: FormData = Depends(forms.submitted_form)):
    delivery = forms.record_id(delivery_id)
    try:
        if delivery is None:
            raise NotFound(f"webhook delivery {delivery_id[:40]} does not exist")
        webhooks.redeliver(db, endpoint.id, delivery, actor=actor_of(user))
    except NotFound as error:
        raise PageRefused.not_found(user, str(error)[:1].upper() + str(error)[1:] + ".", LIST_URL) from error
    return RedirectResponse(f"/catalogue/webhooks/{endpoint.id}?done=redelivered", status_code=303)
