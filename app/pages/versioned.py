"""What the admin's pages of the two versioned catalogues (trailer types, site profiles)
share: finding the version a URL names, the "saved as version N" message, the not-found
page, and saving a form through the service with its problems shown next to the fields.
Each catalogue's module keeps its own routes, forms and words."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from fastapi.responses import RedirectResponse
from sqlalchemy.orm import Session

from app.models import User
from app.pages import forms
from app.pages.auth import PageRefused
from app.services.errors import InvalidInput, ServiceError


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


@dataclass(frozen=True)
class CataloguePages:
    """One catalogue's pages: the list's URL, the noun of its messages ("Trailer type"),
    what earlier assessments keep ("figures"), the service's look-up of one version, and
    which form field shows a service field's message."""

    list_url: str
    noun: str
    kept: str
    get: Callable[[Session, int], Any]
    form_field_for: Callable[[str], str]

    def stored(self, db: Session, record_id: str):
        """The version a URL or query names, or None when there is none (whatever it says)."""
        return forms.stored_record(db, record_id, self.get)

    def named(self, db: Session, user: User, record_id: str):
        """The version a URL names; the not-found page when there is none."""
        stored = self.stored(db, record_id)
        if stored is None:
            raise PageRefused.not_found(user, f"{self.noun} {record_id[:40]} does not exist.", self.list_url)
        return stored

    def saved_message(self, db: Session, saved: str) -> str | None:
        stored = self.stored(db, saved)
        if stored is None:
            return None
        return (f"Saved {stored.name} as version {stored.version}. Assessments made earlier "
                f"keep the {self.kept} they were made with.")

    def save(self, db: Session, parsed: forms.ParsedForm,
             store: Callable[[Mapping[str, Any]], Any]) -> RedirectResponse | None:
        """Store a valid form with ``store(values)`` and go to the list, which says so; or
        None, with the service's problems next to the fields they name."""
        if not parsed.ok:
            return None
        try:
            record = store(parsed.values)
        except ServiceError as error:
            db.rollback()
            self._show_problems(parsed, error)
            return None
        return RedirectResponse(f"{self.list_url}?saved={record.id}", status_code=303)

    def _show_problems(self, parsed: forms.ParsedForm, error: ServiceError) -> None:
        if isinstance(error, InvalidInput) and error.fields:
            for problem in error.fields:
                reason = _sentence(problem.reason)
                parsed.errors.setdefault(self.form_field_for(problem.field),
                                         reason if reason.endswith(".") else reason + ".")
        else:
            parsed.errors["__all__"] = _sentence(error.message)


def wants_history(history: str) -> bool:
    """The list's ``history`` query: anything but empty or 0 shows the earlier versions too."""
    return history not in ("", "0")
