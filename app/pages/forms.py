"""The pages' forms: each field's label, unit, help text and limits, and parsing of a post.

The limits are the service's own (``app.limits``), shown in the form's unit in each field's
help text; whether the figures are physically possible together is decided by the service
layer and the physics core, whose messages are shown next to the field they name.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from fastapi import Request
from starlette.datastructures import FormData

from app import limits
from app.inertia import CORE_INERTIA_AXES
from app.services.errors import NotFound
from app.services.physics_inputs import cargo_consistency
from app.limits import Limit


@dataclass(frozen=True)
class NumberField:
    name: str
    label: str
    unit: str
    description: str
    # The service's range, in the service's unit.
    limit: Limit
    step: str = "any"
    required: bool = True
    # The service's field name and the factor from the form's unit to the service's unit.
    target: str | None = None
    factor: float = 1.0

    @property
    def service_name(self) -> str:
        return self.target or self.name

    @property
    def minimum(self) -> float:
        """The smallest value in the form's unit."""
        return self.limit.minimum / self.factor

    @property
    def maximum(self) -> float:
        return self.limit.maximum / self.factor

    @property
    def limits_text(self) -> str:
        return self.limit.described(self.unit, self.factor)

    @property
    def help(self) -> str:
        return f"{self.description} Limits: {self.limits_text}."

    def to_form(self, service_value: Any) -> str:
        """A stored value shown in the form's unit, without float noise."""
        if service_value is None:
            return ""
        value = float(service_value) / self.factor
        return f"{value:.6g}" if abs(value) < 1e6 else f"{value:.0f}"


@dataclass(frozen=True)
class TextField:
    name: str
    label: str
    help: str
    max_length: int
    required: bool = False
    multiline: bool = False


@dataclass
class ParsedForm:
    """Values in the service's units, the raw text to show again, and messages per field."""

    values: dict[str, Any] = field(default_factory=dict)
    raw: dict[str, str] = field(default_factory=dict)
    errors: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.errors


def whole_number(text: str) -> int | None:
    """A whole number typed in a URL or a form (ASCII digits only), or None."""
    if not (text.isascii() and text.isdigit()) or len(text) > 30:
        return None
    return int(text)


def record_id(text: str) -> int | None:
    """A record id from a URL or a form; None for anything that cannot name a record."""
    value = whole_number(text)
    return value if value is not None and limits.is_record_id(value) else None


def stored_record(db, text: str, get):
    """The record that a URL or a form names, through the service's look-up
    ``get(db, id)``; None when there is none, whatever the text says."""
    value = record_id(text)
    if value is None:
        return None
    try:
        return get(db, value)
    except NotFound:
        return None


def _parse_number(spec: NumberField, text: str, parsed: ParsedForm) -> None:
    text = text.strip().replace(",", ".")
    if not text:
        if spec.required:
            parsed.errors[spec.name] = "Enter a value."
        else:
            parsed.values[spec.service_name] = None
        return
    try:
        value = float(text)
    except ValueError:
        parsed.errors[spec.name] = "Not a number. Enter digits, e.g. 1.25."
        return
    if not math.isfinite(value):
        parsed.errors[spec.name] = "Enter a finite number."
        return
    if not spec.limit.contains(value * spec.factor):
        parsed.errors[spec.name] = f"Must be within {spec.limits_text}."
        return
    parsed.values[spec.service_name] = value * spec.factor


def _parse_text(spec: TextField, text: str, parsed: ParsedForm) -> None:
    text = text.strip()
    if limits.has_control_characters(text):
        parsed.errors[spec.name] = "Remove the control characters (such as NUL) from this text."
        return
    if spec.required and not text:
        parsed.errors[spec.name] = "Enter a value."
        return
    if len(text) > spec.max_length:
        parsed.errors[spec.name] = f"At most {spec.max_length} characters."
        return
    parsed.values[spec.name] = text


def parse(specs, form: Mapping[str, Any], parsed: ParsedForm | None = None) -> ParsedForm:
    parsed = parsed or ParsedForm()
    for spec in specs:
        text = form.get(spec.name, "")
        text = text if isinstance(text, str) else ""
        parsed.raw[spec.name] = text
        if isinstance(spec, NumberField):
            _parse_number(spec, text, parsed)
        else:
            _parse_text(spec, text, parsed)
    return parsed


CARGO_TEXT_FIELDS = (
    TextField("description", "Cargo description",
              "What the cargo is, as on the booking (e.g. 'Generator set, 2 MW').", limits.CARGO_DESCRIPTION_LENGTH,
              required=True, multiline=True),
    TextField("booking_ref", "Booking reference", "Optional; lets you find the assessment later.",
              limits.BOOKING_REF_LENGTH),
)

CARGO_NUMBER_FIELDS = (
    NumberField("mass_t", "Mass", "t", "Cargo mass without the trailer.", limits.CARGO["mass_kg"], step="0.1",
                target="mass_kg", factor=1000.0),
    NumberField("length_m", "Length", "m", "Along the trailer.", limits.CARGO["length_m"], step="0.01"),
    NumberField("width_m", "Width", "m", "Across the trailer.", limits.CARGO["width_m"], step="0.01"),
    NumberField("height_m", "Height", "m", "From the deck surface to the cargo's top.", limits.CARGO["height_m"],
                step="0.01"),
    NumberField("cg_from_rear_m", "CG from rear end", "m",
                "Centre of gravity measured forward from the trailer's rear end.", limits.CARGO["cg_from_rear_m"],
                step="0.01"),
    NumberField("cg_lateral_offset_m", "CG lateral offset", "m",
                "From the centreline, + to the right looking forward. Keep it at 0 where possible.",
                limits.CARGO["cg_lateral_offset_m"], step="0.01"),
    NumberField("cg_height_above_deck_m", "CG height above deck", "m",
                "Centre of gravity above the deck surface, from the cargo's documents.", limits.CARGO["cg_height_above_deck_m"],
                step="0.01"),
)

CARGO_INERTIA_FIELDS = (
    NumberField("inertia_roll_kgm2", "Roll (about the longitudinal axis)", "kg·m²",
                "About the axis along the trailer through the cargo's CG. Leave all three empty for a uniform box.",
                limits.CARGO["inertia_kgm2"], required=False),
    NumberField("inertia_pitch_kgm2", "Pitch (about the lateral axis)", "kg·m²",
                "About the axis across the trailer through the cargo's CG.", limits.CARGO["inertia_kgm2"],
                required=False),
    NumberField("inertia_yaw_kgm2", "Yaw (about the vertical axis)", "kg·m²",
                "About the vertical axis through the cargo's CG.", limits.CARGO["inertia_kgm2"], required=False),
)

CONDITION_FIELDS = (
    NumberField("design_bump_height_m", "Design drop height d", "m",
                "The drop the unit must survive, e.g. off a ramp's edge. Empty: the site's value.",
                limits.CONDITIONS["design_bump_height_m"], step="0.005", required=False),
    NumberField("safety_margin_deg", "Safety margin", "°",
                "Tilt margin below which the result is 'critical'. Empty: the site's value.",
                limits.CONDITIONS["safety_margin_deg"], step="0.5", required=False),
)

ASSESSMENT_FIELD_NAMES = (
    {spec.name for spec in CARGO_TEXT_FIELDS + CARGO_NUMBER_FIELDS + CARGO_INERTIA_FIELDS + CONDITION_FIELDS}
    | {"trailer_type_id"}
)

# Service field names (as in InvalidInput problems) → the form field that shows the message.
_SERVICE_TO_FORM = {
    spec.service_name: spec.name
    for spec in CARGO_NUMBER_FIELDS + CARGO_INERTIA_FIELDS + CONDITION_FIELDS
}
_SERVICE_TO_FORM.update({spec.name: spec.name for spec in CARGO_TEXT_FIELDS})
_SERVICE_TO_FORM.update({
    "inertia_kgm2": "inertia_roll_kgm2",
    **{f"inertia_kgm2.{axis}": name for axis, name in CORE_INERTIA_AXES.items()},
    "trailer_type_id": "trailer_type_id",
})


def form_field_for(service_field: str, prefixes: tuple[str, ...] = ("cargo.",)) -> str:
    """The form field a service error is about; the trailer choice for trailer problems."""
    name = service_field
    for prefix in prefixes:
        if name.startswith(prefix):
            name = name[len(prefix):]
            break
    if name in _SERVICE_TO_FORM:
        return _SERVICE_TO_FORM[name]
    root = name.split(".", 1)[0]
    if root in _SERVICE_TO_FORM:
        return _SERVICE_TO_FORM[root]
    if service_field.startswith("trailer_type"):
        return "trailer_type_id"
    return "__all__"


def parse_assessment_form(form: Mapping[str, Any], *, box: bool = True) -> ParsedForm:
    """Trailer choice, cargo and conditions from a posted assessment form; without ``box``
    (a cargo of items, :mod:`app.pages.item_forms`) the one box's figures are only kept as
    typed."""
    parsed = ParsedForm()
    trailer_text = form.get("trailer_type_id", "")
    trailer_text = trailer_text.strip() if isinstance(trailer_text, str) else ""
    parsed.raw["trailer_type_id"] = trailer_text
    trailer_type_id = whole_number(trailer_text)
    if trailer_type_id is None:
        parsed.errors["trailer_type_id"] = "Choose a trailer type."
    else:
        parsed.values["trailer_type_id"] = trailer_type_id
    parse(CARGO_TEXT_FIELDS, form, parsed)
    if not box:
        for spec in CARGO_NUMBER_FIELDS + CARGO_INERTIA_FIELDS:
            text = form.get(spec.name, "")
            parsed.raw[spec.name] = text if isinstance(text, str) else ""
        return parse(CONDITION_FIELDS, form, parsed)
    parse(CARGO_NUMBER_FIELDS + CARGO_INERTIA_FIELDS + CONDITION_FIELDS, form, parsed)
    inertia = [parsed.values.get(spec.service_name) for spec in CARGO_INERTIA_FIELDS]
    given = [value is not None for value in inertia]
    if any(given) and not all(given) and not any(spec.name in parsed.errors for spec in CARGO_INERTIA_FIELDS):
        for spec, present in zip(CARGO_INERTIA_FIELDS, given):
            if not present:
                parsed.errors[spec.name] = "Give all three inertias, or none for a uniform box."
    # The figures' own problems and those between them, all at once.
    values = dict(parsed.values)
    for problem in cargo_consistency(values, prefix=""):
        name = form_field_for(problem.field)
        parsed.errors.setdefault(name, problem.reason[0].upper() + problem.reason[1:] + ".")
    return parsed


def assessment_request(parsed: ParsedForm) -> dict[str, Any]:
    """The service's assessment body (as the JSON API takes it) from a parsed form: the one
    box's figures, or the items."""
    values = parsed.values
    cargo = {
        "description": values.get("description", ""),
        "booking_ref": values.get("booking_ref") or None,
    }
    if values.get("items") is not None:
        cargo["items"] = [dict(item) for item in values["items"]]
    else:
        cargo.update({spec.service_name: values[spec.service_name] for spec in CARGO_NUMBER_FIELDS})
        cargo.update({spec.service_name: values.get(spec.service_name) for spec in CARGO_INERTIA_FIELDS})
    return {"trailer_type_id": values["trailer_type_id"], "cargo": cargo}


TRAILER_TEXT_FIELDS = (
    TextField("name", "Type name", "As the manufacturer designates it.", limits.TRAILER_NAME_LENGTH,
              required=True),
)

TRAILER_NUMBER_FIELDS = (
    NumberField("platform_length_m", "Platform length", "m", "Deck length, rear end to gooseneck.", limits.TRAILER_TYPE["platform_length_m"]),
    NumberField("platform_width_m", "Platform width", "m", "Deck width.", limits.TRAILER_TYPE["platform_width_m"]),
    NumberField("deck_height_m", "Deck height", "m", "Deck surface above ground.", limits.TRAILER_TYPE["deck_height_m"]),
    NumberField("pivot_track_m", "Pivot track w", "m",
                "Lateral distance between the running-gear pivots A and B.", limits.TRAILER_TYPE["pivot_track_m"]),
    NumberField("pivot_height_m", "Pivot height", "m",
                "Running-gear pivot (oscillation axis) above ground.", limits.TRAILER_TYPE["pivot_height_m"]),
    NumberField("pivot_from_rear_m", "Pivot line from rear end", "m",
                "Distance of the pivot line from the trailer's rear end.", limits.TRAILER_TYPE["pivot_from_rear_m"]),
    NumberField("coupling_ahead_of_pivots_m", "Coupling ahead of pivots rC_y", "m",
                "Gooseneck coupling C ahead of the pivot line.", limits.TRAILER_TYPE["coupling_ahead_of_pivots_m"]),
    NumberField("coupling_height_above_pivots_m", "Coupling height rC_z", "m",
                "Coupling height relative to the pivots (0 is conservative).", limits.TRAILER_TYPE["coupling_height_above_pivots_m"]),
    NumberField("tare_t", "Tare mass", "t", "Empty trailer including the running gear.", limits.TRAILER_TYPE["tare_mass_kg"],
                target="tare_mass_kg", factor=1000.0),
    NumberField("running_gear_set_t", "Running-gear set mass (each)", "t",
                "Mass of one of the two running-gear sets.", limits.TRAILER_TYPE["running_gear_set_mass_kg"],
                target="running_gear_set_mass_kg", factor=1000.0),
    NumberField("swl_t", "Safe working load", "t", "SWL from the trailer's plate.", limits.TRAILER_TYPE["swl_kg"],
                target="swl_kg", factor=1000.0),
    NumberField("axle_oscillation_limit_deg", "Axle oscillation limit", "°",
                "Largest running-gear oscillation about its pivot.", limits.TRAILER_TYPE["axle_oscillation_limit_deg"]),
    NumberField("tyre_stiffness_n_per_m", "Tyre stiffness per set", "N/m",
                "Vertical stiffness of one running-gear set (for simulation).", limits.TRAILER_TYPE["tyre_stiffness_n_per_m"]),
    NumberField("tyre_damping_ns_per_m", "Tyre damping per set", "N·s/m",
                "Damping of one running-gear set (for simulation).", limits.TRAILER_TYPE["tyre_damping_ns_per_m"]),
    NumberField("side_overhang_limit_m", "Side overhang limit", "m",
                "How far cargo may stand out beyond each side of the deck (0: not at all).",
                limits.TRAILER_TYPE["side_overhang_limit_m"]),
    NumberField("rear_overhang_limit_m", "Rear overhang limit", "m",
                "How far cargo may stand out beyond the rear end of the deck.",
                limits.TRAILER_TYPE["rear_overhang_limit_m"]),
    NumberField("front_overhang_limit_m", "Front overhang limit", "m",
                "How far cargo may stand out beyond the front end of the deck.",
                limits.TRAILER_TYPE["front_overhang_limit_m"]),
    NumberField("running_gear_set_capacity_t", "Running-gear set capacity (each)", "t",
                "Static ground load one set may carry, its own mass included. Empty: not checked.",
                limits.TRAILER_TYPE["running_gear_set_capacity_kg"], required=False,
                target="running_gear_set_capacity_kg", factor=1000.0),
    NumberField("coupling_capacity_t", "Coupling capacity", "t",
                "Static vertical load the gooseneck coupling may carry. Empty: not checked.",
                limits.TRAILER_TYPE["coupling_capacity_kg"], required=False, target="coupling_capacity_kg",
                factor=1000.0),
)

TRAILER_SOURCE_FIELD = TextField(
    "data_source", "Data source",
    "Where these figures come from: drawing number and revision, or 'representative estimate'.",
    limits.DATA_SOURCE_LENGTH, required=True, multiline=True,
)

TRAILER_LIMITS_SOURCE_FIELD = TextField(
    "limits_data_source", "Data source of the overhang limits and capacities",
    "The load diagram or plate they come from, or 'representative estimate'.",
    2000, required=True, multiline=True,
)

TRAILER_FIELDS = TRAILER_TEXT_FIELDS + TRAILER_NUMBER_FIELDS + (TRAILER_SOURCE_FIELD, TRAILER_LIMITS_SOURCE_FIELD)

_TRAILER_SERVICE_TO_FORM = {spec.service_name: spec.name for spec in TRAILER_NUMBER_FIELDS}
_TRAILER_SERVICE_TO_FORM.update({"name": "name", "data_source": "data_source",
                                 "limits_data_source": "limits_data_source"})


def trailer_form_field_for(service_field: str) -> str:
    name = service_field.split(".", 1)[-1] if service_field.startswith("trailer_type.") else service_field
    return _TRAILER_SERVICE_TO_FORM.get(name.split(".", 1)[0], "__all__")


def parse_trailer_form(form: Mapping[str, Any]) -> ParsedForm:
    return parse(TRAILER_FIELDS, form)


def trailer_form_values(trailer) -> dict[str, str]:
    """A stored trailer type's figures as the edit form shows them."""
    values = {"name": trailer.name, "data_source": trailer.data_source,
              "limits_data_source": trailer.limits_data_source}
    for spec in TRAILER_NUMBER_FIELDS:
        values[spec.name] = spec.to_form(getattr(trailer, spec.service_name))
    return values


async def submitted_form(request: Request) -> FormData:
    """The submitted form, read on the event loop, so that the route using it can be a
    plain function: FastAPI runs those in its thread pool, where the database calls, the
    password check and the physics then block no other request."""
    return await request.form()
