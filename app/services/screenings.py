"""Screening a booking list: every row's cargo on its trailer type, or on every current
type, at its site, in one pass of the physics core's batch path
(:func:`rollover_core.screening.screen`). A screening is stored and never changed; its rows
can each be turned into a pending assessment.

The envelope, the CG tolerances and the towing over a route are not part of screening;
each row says so, and says when its assessment may therefore be stricter.
"""

from __future__ import annotations

import gc
from collections.abc import Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError
from rollover_core.bump import DEFAULT_FORMULATION
from rollover_core.screening import NOT_SCREENED, ScreeningSite, screen
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from app import limits
from app.db import insert_record
from app.metrics import timed_physics
from app.models import Assessment, Screening
from app.schemas import TOLERANCE_FIELDS, ScreeningRowIn
from app.services import assessments as assessment_service
from app.services import cargo as cargo_service
from app.services import sites as site_service
from app.services import trailers as trailer_service
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import FieldProblem, InvalidInput, NotFound, ServiceError
from app.services.physics_inputs import validation_error_to_invalid

# The core's screening is timed for the metrics as every call of the physics is.
screen = timed_physics(screen)


@dataclass
class _Row:
    index: int
    values: dict[str, Any] | None
    errors: list[FieldProblem]
    booking_ref: str | None = None
    cargo: Any = None
    trailer_ids: tuple[int, ...] = ()
    site: Any = None


def _row_problems(error: ServiceError) -> list[FieldProblem]:
    return list(error.fields) or [FieldProblem("row", error.message)]


def _check_row(session: Session, index: int, raw: Any, trailers: Mapping[int, Any], sites: dict) -> _Row:
    """One row checked on its own: every problem with it, by field."""
    if not isinstance(raw, Mapping):
        return _Row(index, None, [FieldProblem("row", "must be an object with booking_ref, cargo, trailer_type_id "
                                                        "and site_id")])
    problems: list[FieldProblem] = []
    parsed = None
    try:
        parsed = ScreeningRowIn.model_validate(dict(raw))
    except ValidationError as error:
        invalid = validation_error_to_invalid(error)
        problems = cargo_service.with_consistency_of(list(invalid.fields), raw.get("cargo"))
    named = {problem.field for problem in problems}
    row = _Row(index, dict(raw), problems)
    reference = raw.get("booking_ref")
    if "booking_ref" not in named and isinstance(reference, str):
        row.booking_ref = reference
    trailer_type_id, site_id = raw.get("trailer_type_id"), raw.get("site_id")
    if "trailer_type_id" not in named:
        if trailer_type_id is None:
            row.trailer_ids = tuple(trailers)
        elif trailer_type_id in trailers:
            row.trailer_ids = (trailer_type_id,)
        else:
            problems.append(FieldProblem("trailer_type_id", f"trailer type {trailer_type_id} is not a current "
                                                            "trailer type"))
    settings = None
    if "site_id" not in named:
        if site_id not in sites:
            try:
                sites[site_id] = site_service.site_settings(session, site_id=site_id)
            except ServiceError as error:
                sites[site_id] = error
        settings = sites[site_id]
        if isinstance(settings, ServiceError):
            problems.append(FieldProblem("site_id", settings.message))
            settings = None
    if parsed is None:
        return row
    row.values = parsed.model_dump(mode="json", exclude_unset=True)
    row.booking_ref = parsed.booking_ref or parsed.cargo.booking_ref
    try:
        _, row.cargo = cargo_service.validate_cargo(parsed.cargo, field_prefix="cargo")
    except InvalidInput as error:
        problems.extend(error.fields)
    if settings is not None:
        tolerances = {name: getattr(parsed.cargo, name) for name in TOLERANCE_FIELDS}
        try:
            row.site = settings.with_cargo_tolerances(tolerances)
        except InvalidInput as error:
            problems.extend(error.fields)
    return row


def _stricter(settings) -> bool:
    return settings.tolerances.any or settings.route is not None


def _result(trailer, screened) -> dict[str, Any]:
    return {
        "trailer_type_id": trailer.id,
        "trailer_type_name": trailer.name,
        "fits": screened.fits,
        "category": screened.category,
        "rule": screened.rule if screened.fits else "does_not_fit",
        "reason": screened.reason if screened.fits else f"does not fit: {screened.reason}",
        "field": None if screened.field is None else f"cargo.{screened.field}",
        "tilt_margin_deg": screened.tilt_margin_deg,
        "critical_bump_height_m": screened.critical_bump_height_m,
        "phi2_deg": screened.phi2_deg,
        "worse_side": screened.worse_side,
        "load_checks": None if screened.load_checks is None else {
            support: {"load_kg": check.load_kg, "capacity_kg": check.capacity_kg, "excess_kg": check.excess_kg,
                      "utilisation": check.utilisation}
            for support, check in ((check.support.value, check) for check in screened.load_checks)},
    }


def screen_rows(session: Session, rows: Sequence[Any]) -> tuple[list[dict[str, Any]], list[Any]]:
    """Every row answered (bad rows with their errors), and the rows as checked."""
    if not isinstance(rows, Sequence) or not 1 <= len(rows) <= limits.MAX_SCREENING_ROWS:
        raise InvalidInput.one("rows", f"must hold 1 to {limits.MAX_SCREENING_ROWS} rows")
    trailers = {t.id: t for t in trailer_service.list_trailer_types(session)}
    cores = {trailer_id: trailer_service.to_core(t) for trailer_id, t in trailers.items()}
    sites: dict = {}
    checked = [_check_row(session, index, raw, trailers, sites) for index, raw in enumerate(rows)]
    answers: list[dict[str, Any]] = []
    for row in checked:
        site = row.site
        answers.append({
            "index": row.index, "booking_ref": row.booking_ref,
            "site_id": None if site is None else site.site.id, "category": None, "results": [],
            "best_trailer_type_id": None,
            "errors": [{"field": p.field, "message": p.reason} for p in row.errors],
            "not_screened": list(NOT_SCREENED),
            "assessment_may_be_stricter": False if site is None else _stricter(site),
        })
    good = [row for row in checked if not row.errors]
    # One pass of the core per site the rows name (usually one).
    by_site: dict[int, list[_Row]] = {}
    for row in good:
        by_site.setdefault(row.site.site.id, []).append(row)
    trailer_order = list(trailers)
    for rows_here in by_site.values():
        settings = rows_here[0].site
        site = ScreeningSite(settings.design_bump_height_m, settings.safety_margin_deg, DEFAULT_FORMULATION,
                             settings.conditions)
        cargo_index = np.repeat(np.arange(len(rows_here)), [len(row.trailer_ids) for row in rows_here])
        trailer_index = np.array([trailer_order.index(t) for row in rows_here for t in row.trailer_ids], dtype=int)
        screened = screen([row.cargo for row in rows_here], [cores[t] for t in trailer_order], cargo_index,
                          trailer_index, site)
        position = 0
        for row in rows_here:
            answer = answers[row.index]
            results = [_result(trailers[trailer_id], screened[position + k])
                       for k, trailer_id in enumerate(row.trailer_ids)]
            position += len(row.trailer_ids)
            answer["results"] = results
            if len(row.trailer_ids) > 1 or rows[row.index].get("trailer_type_id") is None:
                ranked = sorted(results, key=assessment_service.option_order)
                best = ranked[0] if ranked and ranked[0]["fits"] else None
                answer["best_trailer_type_id"] = None if best is None else best["trailer_type_id"]
                answer["category"] = None if best is None else best["category"]
            else:
                answer["category"] = results[0]["category"]
    # A bad row's values as sent are not kept: nothing is made of them.
    return answers, [None if row.errors else row.values for row in checked]


@contextmanager
def _without_cycle_collection():
    """The collector paused: screening the largest list makes some hundred thousand small
    objects and no reference cycles, and the collector's passes over the request's live
    objects would take a third of its time. It runs again afterwards."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if collecting:
            gc.enable()


def create_screening(session: Session, *, rows: Sequence[Any], actor: Actor) -> Screening:
    """Screen a booking list and store the answer."""
    actor.require_role("booking", "Screening a booking list")
    with _without_cycle_collection():
        answers, values = screen_rows(session, rows)
    counts = {category: sum(1 for a in answers if a["category"] == category)
              for category in ("safe", "critical", "unsafe")}
    screening = Screening(
        row_count=len(answers), safe_count=counts["safe"], critical_count=counts["critical"],
        unsafe_count=counts["unsafe"], error_count=sum(1 for a in answers if a["errors"]),
        formulation=DEFAULT_FORMULATION, software_version=assessment_service.software_version(),
        rows=values, results=answers, created_by=actor.label,
    )
    insert_record(session, screening)
    record_event(session, action="screening.created", entity="screening", entity_id=screening.id, actor=actor,
                 details={"rows": screening.row_count, **counts})
    return screening


def get_screening(session: Session, screening_id: int) -> Screening:
    screening = session.get(Screening, screening_id) if limits.is_record_id(screening_id) else None
    if screening is None:
        raise NotFound(f"screening {screening_id} does not exist")
    return screening


def list_screenings(session: Session, *, limit: int = 50, offset: int = 0) -> tuple[list[Screening], int]:
    """Newest first; the rows themselves are not loaded."""
    total = session.scalar(select(func.count()).select_from(Screening))
    items = session.scalars(select(Screening).order_by(Screening.id.desc()).limit(limit).offset(offset)).all()
    return list(items), int(total or 0)


def create_assessments(session: Session, screening_id: int, *, picks: Sequence[Mapping[str, Any]],
                       actor: Actor) -> list[Assessment]:
    """A pending assessment for each row picked, on the trailer type named, or the row's own,
    or its best; every pick is checked before anything is stored, and the caller's
    transaction makes them one unit."""
    actor.require_role("booking", "Creating an assessment")
    screening = get_screening(session, screening_id)
    problems, plan = [], []
    for place, pick in enumerate(picks):
        index, trailer_type_id = pick["index"], pick.get("trailer_type_id")
        where = f"rows[{place}]"
        if index >= screening.row_count:
            problems.append(FieldProblem(f"{where}.index", f"the screening has {screening.row_count} rows"))
            continue
        answer, values = screening.results[index], screening.rows[index]
        if answer["errors"]:
            problems.append(FieldProblem(f"{where}.index", f"row {index} has errors and was not screened"))
            continue
        if trailer_type_id is None:
            trailer_type_id = values.get("trailer_type_id") or answer["best_trailer_type_id"]
        if trailer_type_id is None:
            problems.append(FieldProblem(f"{where}.trailer_type_id",
                                         f"row {index}'s cargo fits no trailer type; name one"))
            continue
        plan.append((index, trailer_type_id, values))
    if problems:
        raise InvalidInput(problems)
    created = []
    for index, trailer_type_id, values in plan:
        cargo = dict(values["cargo"])
        if values.get("booking_ref") is not None:
            cargo["booking_ref"] = values["booking_ref"]
        try:
            created.append(assessment_service.create_assessment(
                session, trailer_type_id=trailer_type_id, cargo=cargo,
                site=assessment_service.SiteRequest(site_id=values.get("site_id")), actor=actor))
        except InvalidInput as error:
            raise InvalidInput([FieldProblem(f"rows[{index}].{p.field}", p.reason) for p in error.fields]) from None
    return created
