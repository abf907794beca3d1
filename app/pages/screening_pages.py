"""Booking lists: upload a CSV or Excel list, see every unit screened on its trailer type or
on every type, download the answer, and turn chosen rows into assessments. Everything works
without JavaScript; with it, a progress bar shows while a long list is screened."""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request
from fastapi.responses import RedirectResponse, Response
from sqlalchemy.orm import Session
from starlette.datastructures import FormData, UploadFile

from app import limits
from app.db import CommittingRoute, get_session
from app.models import User
from app.pages import forms
from app.pages.auth import actor_of, current_user
from app.pages.rendering import render
from app.services import booking_files, screenings
from app.services.errors import InvalidInput, NotFound, ServiceError

router = APIRouter(include_in_schema=False, route_class=CommittingRoute)

CATEGORIES = ("safe", "critical", "unsafe")
SORTS = {
    "row": lambda row: row["index"],
    "booking_ref": lambda row: (row["booking_ref"] or "", row["index"]),
    "category": lambda row: ({"safe": 0, "critical": 1, "unsafe": 2}.get(row["category"], 3), row["index"]),
    "margin": lambda row: (-(_margin(row) if _margin(row) is not None else -1e9), row["index"]),
}


def _deciding(row):
    """The result that gives the row its category: its only type's, or its best one's."""
    if row["best_trailer_type_id"] is not None:
        return next(r for r in row["results"] if r["trailer_type_id"] == row["best_trailer_type_id"])
    return row["results"][0] if len(row["results"]) == 1 else None


def _margin(row):
    deciding = _deciding(row)
    return None if deciding is None else deciding["tilt_margin_deg"]


def _upload_page(request: Request, db: Session, user: User, *, problems=None, status_code=200):
    items, _ = screenings.list_screenings(db, limit=20)
    return render(request, "pages/screening_upload.html", status_code=status_code, user=user, section="screenings",
                  problems=problems or [], screenings=items, max_rows=limits.MAX_SCREENING_ROWS,
                  columns=booking_files.COLUMNS, required=booking_files.REQUIRED,
                  size_columns=booking_files.SIZE_COLUMNS, item_columns=booking_files.ITEM_NUMBER_COLUMNS,
                  item_optional=booking_files.ITEM_OPTIONAL_COLUMNS)


@router.get("/screenings")
def upload_form(request: Request, user: User = Depends(current_user),
                db: Session = Depends(get_session, scope="function")):
    return _upload_page(request, db, user)


@router.get("/screenings/template.csv")
def csv_template(user: User = Depends(current_user)):
    return Response(booking_files.csv_template(), media_type="text/csv",
                    headers={"Content-Disposition": 'attachment; filename="booking-list.csv"'})


@router.get("/screenings/template.xlsx")
def excel_template(user: User = Depends(current_user)):
    return Response(booking_files.excel_template(), media_type=booking_files.EXCEL_TYPE,
                    headers={"Content-Disposition": 'attachment; filename="booking-list.xlsx"'})


@router.post("/screenings")
def upload(request: Request, user: User = Depends(current_user),
           db: Session = Depends(get_session, scope="function"),
           form: FormData = Depends(forms.submitted_form)):
    upload_file = form.get("booking_list")
    if not isinstance(upload_file, UploadFile) or not upload_file.filename:
        return _upload_page(request, db, user, problems=["Choose a CSV or Excel file to upload."], status_code=422)
    parsed = booking_files.read_booking_list(upload_file.filename, upload_file.file.read())
    if parsed.problems:
        return _upload_page(request, db, user, problems=parsed.problems, status_code=422)
    try:
        screening = screenings.create_screening(db, rows=parsed.rows, actor=actor_of(user))
    except ServiceError as error:
        db.rollback()
        return _upload_page(request, db, user, problems=[error.message], status_code=error.status)
    return RedirectResponse(f"/screenings/{screening.id}", status_code=303)


def _screening_or_404(request, db, user, screening_id: str):
    number = forms.whole_number(screening_id)
    try:
        return screenings.get_screening(db, number if number is not None else 0), None
    except NotFound as error:
        return None, render(request, "pages/error.html", status_code=404, user=user, heading="No such screening",
                            message=error.message)


@router.get("/screenings/{screening_id}")
def screening_page(request: Request, screening_id: str, category: str = "", sort: str = "row",
                   user: User = Depends(current_user), db: Session = Depends(get_session, scope="function"),
                   created: str = ""):
    screening, missing = _screening_or_404(request, db, user, screening_id)
    if missing:
        return missing
    rows = screening.results
    chosen = category if category in (*CATEGORIES, "errors") else ""
    if chosen == "errors":
        rows = [row for row in rows if row["errors"]]
    elif chosen:
        rows = [row for row in rows if row["category"] == chosen]
    sort = sort if sort in SORTS else "row"
    rows = sorted(rows, key=SORTS[sort])
    return render(request, "pages/screening_detail.html", user=user, section="screenings", screening=screening,
                  rows=rows, category=chosen, sort=sort, categories=CATEGORIES, deciding=_deciding,
                  created=forms.whole_number(created) or 0)


@router.get("/screenings/{screening_id}/results.csv")
def results_csv(request: Request, screening_id: str, user: User = Depends(current_user),
                db: Session = Depends(get_session, scope="function")):
    screening, missing = _screening_or_404(request, db, user, screening_id)
    if missing:
        return missing
    return Response(booking_files.results_csv(screening), media_type="text/csv",
                    headers={"Content-Disposition": f'attachment; filename="screening-{screening.id}.csv"'})


@router.get("/screenings/{screening_id}/results.xlsx")
def results_excel(request: Request, screening_id: str, user: User = Depends(current_user),
                  db: Session = Depends(get_session, scope="function")):
    screening, missing = _screening_or_404(request, db, user, screening_id)
    if missing:
        return missing
    return Response(booking_files.results_excel(screening), media_type=booking_files.EXCEL_TYPE,
                    headers={"Content-Disposition": f'attachment; filename="screening-{screening.id}.xlsx"'})


@router.post("/screenings/{screening_id}/assessments")
def create_assessments(request: Request, screening_id: str, user: User = Depends(current_user),
                       db: Session = Depends(get_session, scope="function"),
                       form: FormData = Depends(forms.submitted_form)):
    screening, missing = _screening_or_404(request, db, user, screening_id)
    if missing:
        return missing
    indices = [forms.whole_number(str(value)) for value in form.getlist("row")]
    picks = [{"index": index} for index in indices if index is not None]
    if not picks:
        return render(request, "pages/error.html", status_code=422, user=user, heading="No row chosen",
                      message="Tick the rows to assess, then choose “Create assessments”.")
    try:
        created = screenings.create_assessments(db, screening.id, picks=picks, actor=actor_of(user))
    except InvalidInput as error:
        db.rollback()
        return render(request, "pages/error.html", status_code=422, user=user, heading="No assessment was created",
                      message="; ".join(f"{p.field}: {p.reason}" for p in error.fields))
    return RedirectResponse(f"/screenings/{screening.id}?created={len(created)}", status_code=303)
