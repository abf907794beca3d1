"""Assessments: evaluate a trailer and cargo with the physics core, store, list, decide.

An assessment keeps a snapshot of every input it was made with, and once approved or
rejected it never changes.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import rollover_core
from pydantic import ValidationError
from rollover_core.assessment import Criteria, Detail, Site, Verdict, assess, dump_verdict, load_verdict
from rollover_core.bump import DEFAULT_FORMULATION, FORMULATIONS
from rollover_core.errors import InputError
from sqlalchemy import func, select, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app import limits
from app.db import insert_record
from app.metrics import timed_physics
from app.models import Assessment, Cargo, SiteProfile, TrailerType, utcnow
from app.schemas import TOLERANCE_FIELDS, CargoIn, ConditionsIn, Formulation
from app.services import cargo as cargo_service
from app.services import sites as site_service
from app.services import trailers as trailer_service
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import (
    Conflict,
    FieldProblem,
    IdempotencyKeyReused,
    InvalidInput,
    NotFound,
    PermissionDenied,
    ServiceError,
    UnsafeCannotBeApproved,
)
from app.services.physics_inputs import input_error_to_invalid, is_cargo_field
from app.services.sites import SiteSettings
from app.services.trailers import TrailerTypeRecord
from app.services.webhooks import publish_assessment_event

# Every call of the physics core is timed for the metrics.
assess = timed_physics(assess)

CATEGORY_RANK = {"safe": 0, "critical": 1, "unsafe": 2}


def software_version() -> str:
    return rollover_core.__version__


@dataclass(frozen=True)
class Evaluation:
    """A physics answer that has not (necessarily) been stored."""

    trailer: TrailerTypeRecord
    cargo: Cargo | None
    inputs: dict[str, Any]
    results: dict[str, Any]
    software_version: str
    verdict: Verdict


@dataclass(frozen=True)
class _ResolvedCargo:
    record: Cargo | None
    values: CargoIn | None
    core: Any

    def snapshot(self) -> dict[str, Any]:
        return cargo_service.snapshot(self.record, self.values)

    @property
    def tolerances(self) -> dict[str, float | None]:
        source = self.record if self.record is not None else self.values
        return {name: getattr(source, name) for name in TOLERANCE_FIELDS}


@dataclass(frozen=True)
class IdempotentCreation:
    assessment: Assessment
    replayed: bool


@dataclass(frozen=True)
class TrailerOptions:
    cargo: dict[str, Any]
    site: dict[str, Any]
    conditions: dict[str, Any]
    design_bump_height_m: float
    safety_margin_deg: float
    formulation: str
    software_version: str
    options: list[dict[str, Any]] = field(default_factory=list)


def _resolve_cargo(
    session: Session, cargo: Mapping[str, Any] | CargoIn | None, cargo_id: int | None
) -> _ResolvedCargo:
    if (cargo is None) == (cargo_id is None):
        raise InvalidInput.one("cargo", "give either the cargo values or a cargo_id, not both or neither")
    if cargo_id is not None:
        record = cargo_service.get_cargo(session, cargo_id)
        return _ResolvedCargo(record=record, values=None, core=cargo_service.stored_to_core(record))
    values, core = cargo_service.validate_cargo(cargo, field_prefix="cargo")
    return _ResolvedCargo(record=None, values=values, core=core)


def _run_physics(trailer: TrailerTypeRecord, cargo: _ResolvedCargo, site: SiteSettings, formulation: str,
                 *, with_route: bool = True, detail: Detail = Detail.PICTURES):
    try:
        return assess(
            trailer_service.to_core(trailer),
            cargo.core,
            Criteria(design_bump_height_m=site.design_bump_height_m, safety_margin_deg=site.safety_margin_deg,
                     formulation=formulation),
            Site(conditions=site.conditions, tolerances=site.tolerances, route=site.route if with_route else None),
            detail,
        )
    except InputError as error:
        raise input_error_to_invalid(error) from None


def _results(result, site: SiteSettings) -> dict[str, Any]:
    return dump_verdict(result)


def _inputs_snapshot(trailer: TrailerTypeRecord, cargo: _ResolvedCargo, site: SiteSettings, formulation: str,
                     result) -> dict[str, Any]:
    return {
        "trailer_type": trailer_service.snapshot(trailer),
        "cargo": cargo.snapshot(),
        "design_bump_height_m": site.design_bump_height_m,
        "safety_margin_deg": site.safety_margin_deg,
        "formulation": formulation,
        **site.snapshot(),
        "conditions": dataclasses.asdict(result.conditions),
    }


@dataclass(frozen=True)
class SiteRequest:
    """What a request says about where it is assessed: the site (None: the default site),
    overrides of its conditions, and of its design bump and required margin."""

    site_id: int | None = None
    conditions: Mapping[str, Any] | ConditionsIn | None = None
    design_bump_height_m: float | None = None
    safety_margin_deg: float | None = None

    def settings(self, session: Session) -> SiteSettings:
        return site_service.site_settings(
            session, site_id=self.site_id, conditions=self.conditions,
            design_bump_height_m=self.design_bump_height_m, safety_margin_deg=self.safety_margin_deg,
        )

    def fingerprint(self) -> dict[str, Any]:
        conditions = self.conditions
        if isinstance(conditions, ConditionsIn):
            conditions = conditions.model_dump(exclude_unset=True)
        return {
            "site_id": self.site_id,
            "conditions": dict(conditions) if conditions is not None else None,
            "design_bump_height_m": self.design_bump_height_m,
            "safety_margin_deg": self.safety_margin_deg,
        }


def _assess_request(
    session: Session,
    trailer_type_id: int,
    cargo: Mapping[str, Any] | CargoIn | None,
    cargo_id: int | None,
    site_request: SiteRequest,
    formulation: str,
):
    """Check the request, load its trailer type, cargo and site, and run the physics."""
    if formulation not in FORMULATIONS:
        raise InvalidInput.one("formulation", f"must be one of {', '.join(FORMULATIONS)}")
    site = site_request.settings(session)
    trailer = trailer_service.get_current_trailer_type(session, trailer_type_id)
    resolved = _resolve_cargo(session, cargo, cargo_id)
    site = site.with_cargo_tolerances(resolved.tolerances)
    return trailer, resolved, site, _run_physics(trailer, resolved, site, formulation)


def evaluate(
    session: Session,
    *,
    trailer_type_id: int,
    cargo: Mapping[str, Any] | CargoIn | None = None,
    cargo_id: int | None = None,
    site: SiteRequest = SiteRequest(),
    formulation: Formulation = DEFAULT_FORMULATION,
) -> Evaluation:
    """Assess without storing anything: for what-ifs and live previews."""
    trailer, resolved, settings, result = _assess_request(session, trailer_type_id, cargo, cargo_id, site, formulation)
    return Evaluation(
        trailer=trailer,
        cargo=resolved.record,
        inputs=_inputs_snapshot(trailer, resolved, settings, formulation, result),
        results=_results(result, settings),
        software_version=software_version(),
        verdict=result,
    )


def create_assessment(
    session: Session,
    *,
    trailer_type_id: int,
    cargo: Mapping[str, Any] | CargoIn | None = None,
    cargo_id: int | None = None,
    site: SiteRequest = SiteRequest(),
    formulation: Formulation = DEFAULT_FORMULATION,
    actor: Actor,
    _idempotency: tuple[str, str] | None = None,
) -> Assessment:
    """Evaluate and store a pending assessment; inline cargo is stored as a cargo record.

    Everything is checked before anything is written, and the caller's transaction makes
    the cargo, the assessment and its audit event one unit."""
    actor.require_role("booking", "Creating an assessment")
    trailer, resolved, settings, result = _assess_request(session, trailer_type_id, cargo, cargo_id, site, formulation)

    record = resolved.record
    new_cargo = record is None
    if new_cargo:
        record = cargo_service.new_cargo_record(resolved.values, actor)
        # Neither record changes again in this transaction: they need not be attached.
        insert_record(session, record, attach=False)
        resolved = _ResolvedCargo(record=record, values=None, core=resolved.core)
    now = utcnow()
    assessment = Assessment(
        trailer_type_id=trailer.id,
        site_id=settings.site.id,
        cargo_id=record.id,
        booking_ref=record.booking_ref,
        category=result.category.value,
        rule=result.rule.value,
        tilt_margin_deg=result.tilt_margin_deg,
        status="pending",
        model=result.model,
        formulation=result.formulation.value,
        software_version=software_version(),
        safety_margin_deg=settings.safety_margin_deg,
        design_bump_height_m=settings.design_bump_height_m,
        inputs=_inputs_snapshot(trailer, resolved, settings, formulation, result),
        results=_results(result, settings),
        created_by=actor.label,
        created_by_person=actor.person,
        created_at=now,
        updated_at=now,
        idempotency_owner=actor.label if _idempotency else None,
        idempotency_key=_idempotency[0] if _idempotency else None,
        request_fingerprint=_idempotency[1] if _idempotency else None,
    )
    insert_record(session, assessment, attach=False)
    # One event covers both records: it names the cargo, and says whether it was new.
    record_event(
        session,
        action="assessment.created",
        entity="assessment",
        entity_id=assessment.id,
        actor=actor,
        details={
            "category": assessment.category,
            "trailer_type_id": trailer.id,
            "cargo_id": record.id,
            "cargo_created": new_cargo,
            "booking_ref": record.booking_ref,
            "site_id": settings.site.id,
        },
    )
    publish_assessment_event(session, "assessment.created", assessment)
    return assessment


def request_fingerprint(
    *,
    trailer_type_id: int,
    cargo: Mapping[str, Any] | CargoIn | None,
    cargo_id: int | None,
    site: SiteRequest,
    formulation: str,
) -> str:
    if isinstance(cargo, CargoIn):
        cargo = cargo.model_dump()
    canonical = json.dumps(
        {
            "trailer_type_id": trailer_type_id,
            "cargo": dict(cargo) if cargo is not None else None,
            "cargo_id": cargo_id,
            **site.fingerprint(),
            "formulation": formulation,
        },
        sort_keys=True,
        default=list,
    )
    return hashlib.sha256(canonical.encode()).hexdigest()


def _stored_for_key(session: Session, actor: Actor, idempotency_key: str) -> Assessment | None:
    return session.scalars(
        select(Assessment).where(
            Assessment.idempotency_owner == actor.label, Assessment.idempotency_key == idempotency_key
        )
    ).one_or_none()


def create_assessment_once(
    session: Session,
    *,
    idempotency_key: str,
    trailer_type_id: int,
    cargo: Mapping[str, Any] | CargoIn | None = None,
    cargo_id: int | None = None,
    site: SiteRequest = SiteRequest(),
    formulation: Formulation = DEFAULT_FORMULATION,
    actor: Actor,
) -> IdempotentCreation:
    """Like create_assessment, but a repeat of the same request with the same key by the
    same caller returns the first assessment instead of a second one.

    The same key with a different request is refused (IdempotencyKeyReused): it is a
    client bug, and answering with the old assessment would hide it."""
    if not idempotency_key or len(idempotency_key) > 255:
        raise InvalidInput.one("Idempotency-Key", "must be 1 to 255 characters")
    fingerprint = request_fingerprint(
        trailer_type_id=trailer_type_id,
        cargo=cargo,
        cargo_id=cargo_id,
        site=site,
        formulation=formulation,
    )
    stored = _stored_for_key(session, actor, idempotency_key)
    if stored is not None:
        if stored.request_fingerprint != fingerprint:
            raise IdempotencyKeyReused(
                "this Idempotency-Key was already used for a different request "
                f"(assessment {stored.id}); use a new key for a new request"
            )
        return IdempotentCreation(assessment=stored, replayed=True)
    try:
        assessment = create_assessment(
            session,
            trailer_type_id=trailer_type_id,
            cargo=cargo,
            cargo_id=cargo_id,
            site=site,
            formulation=formulation,
            actor=actor,
            _idempotency=(idempotency_key, fingerprint),
        )
    except IntegrityError as error:
        # Another request with the same key committed between the look-up and the insert.
        raise Conflict(
            "a request with this Idempotency-Key was being processed at the same time; "
            "retry to get its assessment"
        ) from error
    return IdempotentCreation(assessment=assessment, replayed=False)


# --- The stored verdict, for the views ------------------------------------------------------

REDRAWN_VERDICT = "redrawn-verdict"
"""The renderings' kind of the verdict redrawn for an assessment stored without its pictures' data."""


def stored_verdict(record: Assessment) -> Verdict | None:
    """The verdict stored with an assessment, None for one stored before verdicts held the
    pictures' data."""
    try:
        verdict = load_verdict(record.results)
    except (ValidationError, TypeError, ValueError):
        return None
    return verdict if verdict.pictures is not None else None


def verdict_for_pictures(session: Session, record: Assessment) -> tuple[Verdict, str | None]:
    """The verdict an assessment's pictures are drawn from, and None, or, for one stored
    before its pictures' data was, a verdict redrawn from its inputs once (and kept) and
    the software version that redrew it."""
    from app.services import renderings

    verdict = stored_verdict(record)
    if verdict is not None:
        return verdict, None
    redrawn = renderings.any_version(session, record.id, REDRAWN_VERDICT)
    if redrawn is not None:
        version, body = redrawn
        return load_verdict(json.loads(body)), version
    verdict = _redrawn(record)
    version = software_version()
    renderings.drawn_once(session, record.id, version, REDRAWN_VERDICT, "application/json",
                          lambda: json.dumps(dump_verdict(verdict)).encode())
    return verdict, version


def _redrawn(record: Assessment) -> Verdict:
    """Today's verdict for an old assessment's inputs, as its pictures' data."""
    from rollover_core.assessment import AssessedConditions, conditions_of
    from rollover_core.conditions import LEVEL
    from rollover_core.uncertainty import Tolerances

    from app.services.physics_inputs import core_cargo, core_trailer

    inputs, results = record.inputs, record.results
    try:
        conditions = conditions_of(AssessedConditions(**results["conditions"]))
    except (KeyError, TypeError):
        conditions = LEVEL
    uncertainty = results.get("uncertainty") or {}
    try:
        tolerances = Tolerances(**uncertainty["tolerances"])
    except (KeyError, TypeError):
        tolerances = Tolerances()
    towing = results.get("towing") or {}
    route = site_service.route_of(towing.get("route") or [])
    return assess(core_trailer(inputs["trailer_type"]), core_cargo(inputs["cargo"]),
                  Criteria(design_bump_height_m=record.design_bump_height_m,
                           safety_margin_deg=record.safety_margin_deg, formulation=record.formulation),
                  Site(conditions=conditions, tolerances=tolerances, route=route), Detail.PICTURES)


def with_simulated_curve(record: Assessment) -> dict[str, Any] | None:
    """The stored verdict with the multibody simulation's tilt curve added to its pictures'
    data, as JSON values; None when it has it already or has no stored verdict.

    The curve is 16 multibody runs (some 70–125 ms), eight to thirteen times what creating
    the assessment costs, so it is added once, when the assessment is decided, rather than
    when it is created (docs/views.md)."""
    from rollover_core.assessment import (SIMULATION_SAMPLES, Side, SimulatedCurve, WorseSide, conditions_of,
                                          drop_heights, worst_case_inputs)
    from rollover_core.simulation import tilt_curve as simulated_tilt_curve

    from app.services.physics_inputs import core_cargo, core_trailer

    verdict = stored_verdict(record)
    if verdict is None or verdict.pictures.simulated_curve is not None:
        return None
    # For what decided, as the other curves: the worst case within the CG tolerances when it did.
    trailer, cargo = core_trailer(record.inputs["trailer_type"]), core_cargo(record.inputs["cargo"])
    if verdict.pictures.worst_case is not None:
        trailer, cargo = worst_case_inputs(trailer, cargo, verdict.uncertainty.worst_offsets)
    side = Side.RIGHT if verdict.worse_side == WorseSide.EITHER else Side(verdict.worse_side)
    heights = drop_heights(verdict.design_bump_height_m, verdict.critical_bump_height_m, SIMULATION_SAMPLES)
    curve = timed_physics(simulated_tilt_curve)(trailer, cargo, heights, side=side.value,
                                                conditions=conditions_of(verdict.conditions))
    simulated = SimulatedCurve(side=side, bump_height_m=tuple(curve["bump_height_m"]),
                               phi2_deg=tuple(curve["phi2_deg"]), rollover=tuple(curve["rollover"]))
    pictures = dataclasses.replace(verdict.pictures, simulated_curve=simulated)
    return dump_verdict(dataclasses.replace(verdict, pictures=pictures))


def get_assessment(session: Session, assessment_id: int) -> Assessment:
    assessment = session.get(Assessment, assessment_id) if limits.is_record_id(assessment_id) else None
    if assessment is None:
        raise NotFound(f"assessment {assessment_id} does not exist")
    return assessment


def list_assessments(
    session: Session,
    *,
    category: str | None = None,
    status: str | None = None,
    trailer_type_id: int | None = None,
    site_id: int | None = None,
    booking_ref: str | None = None,
    limit: int = 50,
    offset: int = 0,
) -> tuple[list[Assessment], int]:
    """Newest first. ``trailer_type_id`` matches every version of that trailer type, and
    ``site_id`` every version of that site profile, so assessments made before a catalogue
    edit are still found."""
    check_filter_text("booking_ref", booking_ref)
    conditions = []
    if category is not None:
        conditions.append(Assessment.category == category)
    if status is not None:
        conditions.append(Assessment.status == status)
    if booking_ref is not None:
        conditions.append(Assessment.booking_ref == booking_ref)
    for column, key_column, record_id in ((Assessment.trailer_type_id, TrailerType.type_key, trailer_type_id),
                                          (Assessment.site_id, SiteProfile.site_key, site_id)):
        if record_id is None:
            continue
        versions = _every_version_of(session, key_column, record_id)
        if versions is None:
            return [], 0
        conditions.append(column.in_(versions))
    total = session.scalar(select(func.count()).select_from(Assessment).where(*conditions))
    items = session.scalars(
        select(Assessment)
        .where(*conditions)
        .order_by(Assessment.created_at.desc(), Assessment.id.desc())
        .limit(limit)
        .offset(offset)
    ).all()
    return list(items), int(total or 0)


def _every_version_of(session: Session, key_column, record_id: int):
    """The ids of every version of the catalogue entry that ``record_id`` is a version of,
    as a subquery; None when there is no such record. ``key_column`` is the catalogue's
    key that its versions share (a trailer type's type_key, a site's site_key)."""
    if not limits.is_record_id(record_id):
        return None
    catalogue = key_column.class_
    key = session.scalar(select(key_column).where(catalogue.id == record_id))
    if key is None:
        return None
    return select(catalogue.id).where(key_column == key)


def check_filter_text(field: str, value: str | None) -> None:
    """A list filter's text: refused with the field named when it holds control characters."""
    if value is not None and limits.has_control_characters(value):
        raise InvalidInput.one(field, limits.CONTROL_CHARACTERS_REASON)


# --- Decisions -------------------------------------------------------------------------
# The rules, once, for the API and the pages: only approvers decide; nobody decides an
# assessment they created (admins neither, API keys neither); an unsafe assessment can only
# be rejected; approving a critical one needs a comment that states the measures taken.


@dataclass(frozen=True)
class Refusal:
    """Why a decision is not allowed: ``rule`` is one of "role", "decided", "own", "unsafe"."""

    rule: str
    error: ServiceError


def _refusal_to_decide(actor: Actor, assessment: Assessment, decision: Literal["approved", "rejected"]) -> Refusal | None:
    """Why this actor may not make this decision on this assessment, or None if they may."""
    verb = "Approving" if decision == "approved" else "Rejecting"
    if not actor.has_role("approver"):
        return Refusal("role", PermissionDenied(
            f"{verb} an assessment needs the approver role; {actor.label} has the {actor.role} role"
        ))
    if assessment.status != "pending":
        return Refusal("decided", Conflict(
            f"assessment {assessment.id} was already {assessment.status} by {assessment.decided_by}; "
            "a decided assessment cannot change"
        ))
    if actor.is_same_person(assessment.created_by, assessment.created_by_person):
        # People, not identities: a user's own keys do not decide what the user created.
        return Refusal("own", PermissionDenied(
            f"assessment {assessment.id} was created by {assessment.created_by}"
            + (f" for {assessment.created_by_person}" if assessment.created_by_person else "")
            + f"; {actor.label} acts for the same person, so someone else must approve or reject it"
        ))
    if decision == "approved" and assessment.category == "unsafe":
        return Refusal("unsafe", UnsafeCannotBeApproved(
            f"assessment {assessment.id} is unsafe, and an unsafe assessment cannot be approved. "
            "Reject it, and assess the cargo on another trailer type or under other conditions "
            "(for example a lower or centred centre of gravity, or a site with a lower design drop)"
        ))
    return None


def approval_needs_comment(assessment: Assessment) -> bool:
    """A critical assessment is approved only with its conditions: the measures taken."""
    return assessment.category == "critical"


@dataclass(frozen=True)
class DecisionRights:
    """What an actor may decide on an assessment and, if not, which rule says no."""

    can_approve: bool
    can_reject: bool
    approve_refused_by: str | None
    reject_refused_by: str | None
    approval_needs_comment: bool


def decision_rights(actor: Actor, assessment: Assessment) -> DecisionRights:
    approve = _refusal_to_decide(actor, assessment, "approved")
    reject = _refusal_to_decide(actor, assessment, "rejected")
    return DecisionRights(
        can_approve=approve is None,
        can_reject=reject is None,
        approve_refused_by=approve.rule if approve else None,
        reject_refused_by=reject.rule if reject else None,
        approval_needs_comment=approval_needs_comment(assessment),
    )


def _decide(
    session: Session, assessment_id: int, *, actor: Actor, comment: str, decision: Literal["approved", "rejected"]
) -> Assessment:
    verb = "Approving" if decision == "approved" else "Rejecting"
    actor.require_role("approver", f"{verb} an assessment")
    comment = (comment or "").strip()
    if limits.has_control_characters(comment):
        raise InvalidInput.one("comment", limits.CONTROL_CHARACTERS_REASON)
    if len(comment) > limits.DECISION_COMMENT_LENGTH:
        raise InvalidInput.one("comment", f"must be at most {limits.DECISION_COMMENT_LENGTH} characters")
    assessment = get_assessment(session, assessment_id)
    refusal = _refusal_to_decide(actor, assessment, decision)
    if refusal is not None:
        raise refusal.error
    if decision == "rejected" and not comment:
        raise InvalidInput.one("comment", "say why the assessment is rejected")
    if decision == "approved" and not comment and approval_needs_comment(assessment):
        raise InvalidInput.one(
            "comment",
            "a critical assessment is approved only with its conditions: state the measures taken "
            "(they are printed on the report under 'Conditions of approval')",
        )
    now = utcnow()
    completed = with_simulated_curve(assessment)
    # Conditional on still being pending, so two simultaneous decisions cannot both win.
    outcome = session.execute(
        update(Assessment)
        .where(Assessment.id == assessment_id, Assessment.status == "pending")
        .values(
            status=decision,
            decided_by=actor.label,
            decided_at=now,
            decision_comment=comment,
            updated_at=now,
            **({"results": completed} if completed is not None else {}),
        )
        .execution_options(synchronize_session=False)
    )
    if outcome.rowcount != 1:
        raise Conflict(f"assessment {assessment_id} was decided by someone else at the same time")
    session.refresh(assessment)
    record_event(
        session,
        action=f"assessment.{decision}",
        entity="assessment",
        entity_id=assessment_id,
        actor=actor,
        details={"comment": comment, "category": assessment.category},
    )
    publish_assessment_event(session, f"assessment.{decision}", assessment)
    return assessment


def approve_assessment(session: Session, assessment_id: int, *, actor: Actor, comment: str = "") -> Assessment:
    """Approve a pending assessment that is not unsafe, by an approver who did not create it;
    a critical one needs a comment with the conditions of approval."""
    return _decide(session, assessment_id, actor=actor, comment=comment, decision="approved")


def reject_assessment(session: Session, assessment_id: int, *, actor: Actor, comment: str) -> Assessment:
    """Reject a pending assessment with a reason, by an approver who did not create it."""
    return _decide(session, assessment_id, actor=actor, comment=comment, decision="rejected")


def _option_for(trailer: TrailerTypeRecord, cargo: _ResolvedCargo, site: SiteSettings, formulation: str,
                include_towing: bool) -> dict[str, Any]:
    base = {"trailer_type_id": trailer.id, "trailer_type_name": trailer.name}
    towing_assessed = include_towing and site.route is not None
    try:
        result = assess(
            trailer_service.to_core(trailer),
            cargo.core,
            Criteria(design_bump_height_m=site.design_bump_height_m, safety_margin_deg=site.safety_margin_deg,
                     formulation=formulation),
            Site(conditions=site.conditions, tolerances=site.tolerances,
                 route=site.route if towing_assessed else None),
            Detail.VERDICT,
        )
    except InputError as error:
        if not is_cargo_field(error.field):
            raise input_error_to_invalid(error) from None
        # Not fitting this deck says something about this trailer, not about the request.
        return {
            **base,
            "fits": False,
            "category": None,
            "rule": None,
            "reason": f"does not fit: {error.reason}",
            "field": f"cargo.{error.field}",
            "tilt_margin_deg": None,
            "bump_margin_m": None,
            "critical_bump_height_m": None,
            "phi2_deg": None,
            "worse_side": None,
            "static_rollover_threshold_g": None,
            "towing_assessed": False,
        }
    return {
        **base,
        "fits": True,
        "category": result.category.value,
        "rule": result.rule.value,
        "reason": result.reason,
        "field": None,
        "tilt_margin_deg": result.tilt_margin_deg,
        "bump_margin_m": None if result.bump_margin_m is None else float(result.bump_margin_m),
        "critical_bump_height_m": None
        if result.critical_bump_height_m is None
        else float(result.critical_bump_height_m),
        "phi2_deg": float(result.phi2_deg),
        "worse_side": result.worse_side.value,
        "static_rollover_threshold_g": float(result.statics.static_rollover_threshold_g),
        "towing_assessed": towing_assessed,
    }


def option_order(option: dict[str, Any]) -> tuple:
    """Best first: fitting before not, then safe, critical, unsafe, each by larger tilt margin."""
    if not option["fits"]:
        return (1, 0, 0.0, option["trailer_type_name"])
    # A rollover has no margin: it sorts after every unit that stays up.
    margin = option["tilt_margin_deg"]
    return (0, CATEGORY_RANK[option["category"]], math.inf if margin is None else -margin, option["trailer_type_name"])


def trailer_options(
    session: Session,
    *,
    cargo: Mapping[str, Any] | CargoIn | None = None,
    cargo_id: int | None = None,
    site: SiteRequest = SiteRequest(),
    formulation: Formulation = DEFAULT_FORMULATION,
    include_towing: bool = False,
) -> TrailerOptions:
    """Assess one cargo on every current trailer type, best first: safe before critical
    before unsafe, each by larger tilt margin; types the cargo does not fit come last.

    The towing over the site's route costs 50–150 ms per trailer type, so it is run only
    with ``include_towing``; without it each option is decided by the bump under the
    site's conditions and tolerances alone, and says so (``towing_assessed``)."""
    if formulation not in FORMULATIONS:
        raise InvalidInput.one("formulation", f"must be one of {', '.join(FORMULATIONS)}")
    settings = site.settings(session)
    resolved = _resolve_cargo(session, cargo, cargo_id)
    settings = settings.with_cargo_tolerances(resolved.tolerances)
    options = [
        _option_for(trailer, resolved, settings, formulation, include_towing)
        for trailer in trailer_service.list_trailer_types(session)
    ]
    options.sort(key=option_order)
    return TrailerOptions(
        cargo=resolved.snapshot(),
        site={"id": settings.site.id, "version": settings.site.version, "name": settings.site.name},
        conditions=settings.requested,
        design_bump_height_m=settings.design_bump_height_m,
        safety_margin_deg=settings.safety_margin_deg,
        formulation=formulation,
        software_version=software_version(),
        options=options,
    )
