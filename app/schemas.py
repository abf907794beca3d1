"""Request and response bodies of the JSON API. Units are part of every field name."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from app.models import WEBHOOK_EVENTS
from app.services import webhooks as webhook_limits

# JSON allows NaN and Infinity through Python's parser; no physical input is either.
# Strict: a JSON number only, so that true or "60 t" is refused instead of read as 1.0 or
# parsed from text.
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
# Ids are 64-bit integers in every database; a larger number cannot name a record.
MAX_RECORD_ID = 2**63 - 1
RecordId = Annotated[int, Field(strict=True, ge=1, le=MAX_RECORD_ID)]


class _Input(BaseModel):
    # An unknown field is most likely a misspelt one (e.g. "mass" for "mass_kg").
    model_config = ConfigDict(extra="forbid")


class CargoFigures(_Input):
    mass_kg: FiniteFloat = Field(description="Cargo mass [kg]")
    length_m: FiniteFloat = Field(description="Length along the trailer [m]")
    width_m: FiniteFloat = Field(description="Width across the trailer [m]")
    height_m: FiniteFloat = Field(description="Height above the deck [m]")
    cg_lateral_offset_m: FiniteFloat = Field(
        description="Centre of gravity from the trailer's centreline, + to the right [m]"
    )
    cg_from_rear_m: FiniteFloat = Field(
        description="Centre of gravity from the trailer's rear end [m]"
    )
    cg_height_above_deck_m: FiniteFloat = Field(
        description="Centre of gravity above the deck surface [m]"
    )
    inertia_kgm2: tuple[FiniteFloat, FiniteFloat, FiniteFloat] | None = Field(
        default=None,
        description="Measured (Ixx, Iyy, Izz) about the cargo's own centre of gravity "
        "[kg·m²]; a uniform box is assumed when absent",
    )


class CargoIn(CargoFigures):
    description: str = Field(default="", max_length=2000)
    booking_ref: str | None = Field(default=None, min_length=1, max_length=64)


class CargoOut(BaseModel):
    id: int
    description: str
    booking_ref: str | None
    mass_kg: float
    length_m: float
    width_m: float
    height_m: float
    cg_lateral_offset_m: float
    cg_from_rear_m: float
    cg_height_above_deck_m: float
    inertia_kgm2: tuple[float, float, float] | None
    created_by: str
    created_at: datetime


class CargoList(BaseModel):
    items: list[CargoOut]
    total: int
    limit: int
    offset: int


class TrailerTypeIn(_Input):
    name: str = Field(min_length=1, max_length=200)
    pivot_track_m: FiniteFloat = Field(description="Lateral distance between pivots A and B [m]")
    pivot_height_m: FiniteFloat = Field(description="Pivot height above ground [m]")
    pivot_from_rear_m: FiniteFloat = Field(
        description="Pivot line's distance from the trailer's rear end [m]"
    )
    coupling_ahead_of_pivots_m: FiniteFloat = Field(
        description="Gooseneck coupling ahead of the pivot line, rC_y [m]"
    )
    coupling_height_above_pivots_m: FiniteFloat = Field(
        description="Coupling height relative to the pivots, rC_z [m]"
    )
    deck_height_m: FiniteFloat = Field(description="Deck surface above ground [m]")
    platform_length_m: FiniteFloat = Field(description="Deck length [m]")
    platform_width_m: FiniteFloat = Field(description="Deck width [m]")
    tare_mass_kg: FiniteFloat = Field(description="Empty trailer including running gear [kg]")
    running_gear_set_mass_kg: FiniteFloat = Field(
        description="Mass of each of the two running-gear sets [kg]"
    )
    swl_kg: FiniteFloat = Field(description="Safe working load [kg]")
    axle_oscillation_limit_deg: FiniteFloat = Field(
        description="Largest running-gear oscillation about its pivot [deg]"
    )
    tyre_stiffness_n_per_m: FiniteFloat = Field(
        default=1.0e7, description="Vertical tyre stiffness per running-gear set [N/m]"
    )
    tyre_damping_ns_per_m: FiniteFloat = Field(
        default=1.5e5, description="Tyre damping per running-gear set [N·s/m]"
    )
    data_source: str = Field(
        min_length=1,
        max_length=2000,
        description="Where the figures come from, e.g. the manufacturer's drawing number",
    )


class TrailerTypeOut(BaseModel):
    id: int
    type_key: str
    version: int
    is_current: bool
    name: str
    pivot_track_m: float
    pivot_height_m: float
    pivot_from_rear_m: float
    coupling_ahead_of_pivots_m: float
    coupling_height_above_pivots_m: float
    deck_height_m: float
    platform_length_m: float
    platform_width_m: float
    tare_mass_kg: float
    running_gear_set_mass_kg: float
    swl_kg: float
    axle_oscillation_limit_deg: float
    tyre_stiffness_n_per_m: float
    tyre_damping_ns_per_m: float
    data_source: str
    created_by: str
    created_at: datetime


class AssessmentRequest(_Input):
    trailer_type_id: RecordId
    cargo: CargoIn | None = Field(
        default=None, description="The cargo inline; it is stored as a cargo record"
    )
    cargo_id: RecordId | None = Field(default=None, description="A stored cargo record instead")
    design_bump_height_m: FiniteFloat | None = Field(
        default=None, description="Design bump (edge) height [m]; the site setting if absent"
    )
    safety_margin_deg: FiniteFloat | None = Field(
        default=None, description="Required tilt margin [deg]; the site setting if absent"
    )
    formulation: Literal["exact", "thesis"] = "exact"


class TrailerOptionsRequest(_Input):
    cargo: CargoIn | None = None
    cargo_id: RecordId | None = None
    design_bump_height_m: FiniteFloat | None = None
    safety_margin_deg: FiniteFloat | None = None
    formulation: Literal["exact", "thesis"] = "exact"


class EvaluationOut(BaseModel):
    """The physics answer for one trailer and cargo, as stored or as a what-if."""

    category: Literal["safe", "critical", "unsafe"]
    rule: str
    reason: str
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool
    tilt_margin_deg: float
    critical_bump_height_m: float | None
    bump_margin_m: float | None
    worse_side: str
    static_rollover_threshold_g: float
    normal_force_a_n: float
    normal_force_b_n: float
    normal_force_c_n: float
    total_mass_kg: float
    swl_kg: float
    safety_margin_deg: float
    design_bump_height_m: float
    model: str
    formulation: str
    software_version: str
    trailer_type_id: int
    cargo_id: int | None
    booking_ref: str | None
    statics: dict[str, Any]
    sides: dict[str, Any]
    inputs: dict[str, Any] = Field(
        description="The trailer and cargo values exactly as they were assessed"
    )


class AssessmentOut(EvaluationOut):
    id: int
    cargo_id: int
    status: Literal["pending", "approved", "rejected"]
    created_by: str
    created_at: datetime
    updated_at: datetime
    decided_by: str | None
    decided_at: datetime | None
    decision_comment: str | None


class AssessmentList(BaseModel):
    items: list[AssessmentOut]
    total: int
    limit: int
    offset: int


class DecisionIn(_Input):
    comment: str = Field(default="", max_length=4000)


class TrailerOptionOut(BaseModel):
    trailer_type_id: int
    trailer_type_name: str
    fits: bool
    category: Literal["safe", "critical", "unsafe"] | None
    rule: str | None
    reason: str
    field: str | None = Field(
        default=None, description="When the cargo does not fit: the cargo field that decides it"
    )
    tilt_margin_deg: float | None
    bump_margin_m: float | None
    critical_bump_height_m: float | None
    phi2_deg: float | None
    worse_side: str | None
    static_rollover_threshold_g: float | None


class TrailerOptionsOut(BaseModel):
    cargo: dict[str, Any]
    design_bump_height_m: float
    safety_margin_deg: float
    formulation: str
    software_version: str
    options: list[TrailerOptionOut] = Field(
        description="Every current trailer type, best first: safe, critical, unsafe (each "
        "by larger tilt margin), then the types the cargo does not fit"
    )


class HealthOut(BaseModel):
    status: Literal["ok", "degraded"]
    database: Literal["ok", "unreachable"]
    version: str


class WebhookEndpointIn(_Input):
    url: str = Field(min_length=1, max_length=webhook_limits.URL_MAX_LENGTH,
                     description="Where to POST the events: an http:// or https:// address")
    events: list[Literal[WEBHOOK_EVENTS]] = Field(min_length=1, description="The events this endpoint wants")
    secret: str = Field(
        min_length=webhook_limits.SECRET_MIN_LENGTH, max_length=webhook_limits.SECRET_MAX_LENGTH,
        description="Shared with the receiver, which checks each delivery's signature with it; never shown again",
    )
    description: str = Field(default="", max_length=webhook_limits.DESCRIPTION_MAX_LENGTH)


class WebhookEndpointChange(_Input):
    active: bool = Field(description="false pauses the endpoint (its deliveries wait); true resumes it")


class WebhookEndpointOut(BaseModel):
    id: int
    url: str
    events: list[str]
    description: str
    active: bool
    created_by: str
    created_at: datetime


class WebhookAttemptOut(BaseModel):
    number: int
    at: datetime
    duration_ms: float
    status_code: int | None = Field(description="The receiver's HTTP status; null when it did not answer")
    succeeded: bool
    error: str | None


class WebhookDeliveryOut(BaseModel):
    id: int
    event_id: str
    event_type: str
    status: Literal["pending", "delivered", "failed"]
    attempts: int
    next_attempt_at: datetime | None = Field(description="When a pending delivery is tried next")
    delivered_at: datetime | None
    last_error: str | None
    created_at: datetime
    payload: dict[str, Any]
    attempt_log: list[WebhookAttemptOut]


class ErrorField(BaseModel):
    field: str
    reason: str


class ErrorBody(BaseModel):
    status: int
    code: str
    message: str
    fields: list[ErrorField] = []


class ErrorOut(BaseModel):
    error: ErrorBody


# --- Building answers from records ----------------------------------------------------


def _evaluation_fields(results: dict[str, Any], inputs: dict[str, Any], software_version: str) -> dict[str, Any]:
    statics = results["statics"]
    return {
        "category": results["category"],
        "rule": results["rule"],
        "reason": results["reason"],
        "phi0_deg": results["phi0_deg"],
        "phi1_deg": results["phi1_deg"],
        "phi2_deg": results["phi2_deg"],
        "rollover": results["rollover"],
        "tilt_margin_deg": results["tilt_margin_deg"],
        "critical_bump_height_m": results["critical_bump_height_m"],
        "bump_margin_m": results["bump_margin_m"],
        "worse_side": results["worse_side"],
        "static_rollover_threshold_g": statics["static_rollover_threshold_g"],
        "normal_force_a_n": statics["normal_force_a_n"],
        "normal_force_b_n": statics["normal_force_b_n"],
        "normal_force_c_n": statics["normal_force_c_n"],
        "total_mass_kg": results["total_mass_kg"],
        "swl_kg": results["swl_kg"],
        "safety_margin_deg": results["safety_margin_deg"],
        "design_bump_height_m": results["design_bump_height_m"],
        "model": results["model"],
        "formulation": results["formulation"],
        "software_version": software_version,
        "statics": statics,
        "sides": results["sides"],
        "inputs": inputs,
        "trailer_type_id": inputs["trailer_type"]["id"],
        "cargo_id": inputs["cargo"]["id"],
        "booking_ref": inputs["cargo"]["booking_ref"],
    }


def evaluation_out(evaluation) -> EvaluationOut:
    """From an ``app.services.assessments.Evaluation`` (nothing stored)."""
    return EvaluationOut(**_evaluation_fields(evaluation.results, evaluation.inputs, evaluation.software_version))


def assessment_out(assessment) -> AssessmentOut:
    """From a stored ``app.models.Assessment``."""
    return AssessmentOut(
        **_evaluation_fields(assessment.results, assessment.inputs, assessment.software_version),
        id=assessment.id,
        status=assessment.status,
        created_by=assessment.created_by,
        created_at=assessment.created_at,
        updated_at=assessment.updated_at,
        decided_by=assessment.decided_by,
        decided_at=assessment.decided_at,
        decision_comment=assessment.decision_comment,
    )


def cargo_out(cargo) -> CargoOut:
    inertia = None
    if cargo.inertia_xx_kgm2 is not None:
        inertia = (cargo.inertia_xx_kgm2, cargo.inertia_yy_kgm2, cargo.inertia_zz_kgm2)
    return CargoOut(
        id=cargo.id,
        description=cargo.description,
        booking_ref=cargo.booking_ref,
        mass_kg=cargo.mass_kg,
        length_m=cargo.length_m,
        width_m=cargo.width_m,
        height_m=cargo.height_m,
        cg_lateral_offset_m=cargo.cg_lateral_offset_m,
        cg_from_rear_m=cargo.cg_from_rear_m,
        cg_height_above_deck_m=cargo.cg_height_above_deck_m,
        inertia_kgm2=inertia,
        created_by=cargo.created_by,
        created_at=cargo.created_at,
    )


def trailer_type_out(trailer) -> TrailerTypeOut:
    return TrailerTypeOut.model_validate(trailer, from_attributes=True)


def webhook_endpoint_out(endpoint) -> WebhookEndpointOut:
    return WebhookEndpointOut(
        id=endpoint.id, url=endpoint.url, events=list(endpoint.events), description=endpoint.description,
        active=endpoint.active, created_by=endpoint.created_by, created_at=endpoint.created_at,
    )


def webhook_delivery_out(view) -> WebhookDeliveryOut:
    delivery = view.delivery
    return WebhookDeliveryOut(
        id=delivery.id, event_id=delivery.event_id, event_type=delivery.event_type, status=delivery.status,
        attempts=delivery.attempts,
        next_attempt_at=delivery.next_attempt_at if delivery.status == "pending" else None,
        delivered_at=delivery.delivered_at, last_error=delivery.last_error, created_at=delivery.created_at,
        payload=delivery.payload,
        attempt_log=[
            WebhookAttemptOut(number=a.number, at=a.at, duration_ms=a.duration_ms, status_code=a.status_code,
                              succeeded=a.succeeded, error=a.error)
            for a in view.attempts
        ],
    )
