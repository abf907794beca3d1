"""Request and response bodies of the JSON API. Units are part of every field name.

Every figure's range comes from ``app.limits``, so the OpenAPI document states it and the
service refuses what the form refuses.
"""

from __future__ import annotations

import re
from datetime import datetime
from functools import cache
from enum import StrEnum
from typing import Annotated, Any, Literal

from pydantic import (AfterValidator, BaseModel, ConfigDict, Field, PlainValidator, Strict, TypeAdapter, ValidationError,
                      WithJsonSchema, create_model, model_validator)
from pydantic_core import PydanticCustomError
from pydantic_core.core_schema import ErrorType
from rollover_core.assessment import (AssessedConditions, Category, Envelope, Formulation, GroundContacts,
                                      LoadChecks, Nominal, Rule, Sides, Statics, Towing, Uncertainty, WorseSide)
from rollover_core.bump import DEFAULT_FORMULATION
from rollover_core.unit import Overhang

from app import limits
from app.inertia import CORE_INERTIA_AXES, INERTIA_FIELDS, LEGACY_INERTIA_ORDER, core_inertia, inertia_problems
from app.limits import MAX_RECORD_ID, Limit
from app.limits import CONDITION_LIMITS, MAX_ROUTE_CHANGES, ROUTE_LIMITS, SITE_LIMITS, TOLERANCE_LIMITS

# Shared named enums: each is one schema component, so a generated client gets one class
# for each concept. The physics' own (category, rule, side, formulation, and the parts of
# the verdict) are the core's, defined once in rollover_core.assessment.types; the database
# stores their values (text columns), which the drivers take from these str enums as they
# are. The app's own states are defined here.


class AssessmentStatus(StrEnum):
    """Where a stored assessment is in its decision: pending until approved or rejected."""

    pending = "pending"
    approved = "approved"
    rejected = "rejected"


class RouteSide(StrEnum):
    """Under which running gear a route's level change is: left (A), right (B) or both."""

    left = "left"
    right = "right"
    both = "both"


# The error codes are their own module: app.errors needs them and cannot import this one.
from app.error_codes import ErrorCode  # noqa: E402


FORMULATION_HELP = (
    "How the impact at the landing running gear keeps energy: 'impulse' (default) conserves the "
    "angular momentum about the new tipping axis, as a rigid body does; 'exact' is the thesis' "
    "energy heuristic (eq. 17); 'thesis' reproduces the thesis' published figures"
)

from app.models import ASSESSMENT_STATUSES, CATEGORIES, WEBHOOK_EVENTS
from app.services import webhooks as webhook_limits

WebhookEvent = StrEnum("WebhookEvent", {event.replace(".", "_"): event for event in WEBHOOK_EVENTS})
WebhookEvent.__doc__ = "An event a webhook endpoint can subscribe to."

# JSON allows NaN and Infinity through Python's parser; no physical input is either.
# Strict: a JSON number only, so that true or "60 t" is refused instead of read as 1.0 or
# parsed from text.
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
RecordId = Annotated[int, Field(strict=True, ge=1, le=MAX_RECORD_ID)]


def _plain_text(value: str) -> str:
    if limits.has_control_characters(value):
        raise PydanticCustomError("control_characters", limits.CONTROL_CHARACTERS_REASON)
    return value


# The characters _plain_text refuses, as the OpenAPI document states them (an ECMA-262
# pattern; lone surrogates cannot be sent in UTF-8 at all).
_CONTROLS = "\\u0000-\\u0008\\u000b\\u000c\\u000e-\\u001f\\u007f-\\u009f"
CONTROL_FREE_PATTERN = f"^[^{_CONTROLS}]*$"

# Any text a person or a booking system sends: control characters are refused.
PlainText = Annotated[str, AfterValidator(_plain_text), Field(json_schema_extra={"pattern": CONTROL_FREE_PATTERN})]


def _without_default(schema: dict[str, Any]) -> None:
    schema.pop("default", None)


def _present_or_absent(limit_field) -> Any:
    """A field that may be left out but, when given, must be a number: not nullable, and
    the document shows no null default."""
    limit_field.json_schema_extra = _without_default
    return limit_field


def figure(limit: Limit, description: str, **field_options: Any) -> Any:
    """A number field with its range from app.limits (OpenAPI minimum and maximum)."""
    return Field(**limit.field_bounds(), description=description, **field_options)


_BUILT_IN_ERROR_TYPES = frozenset(ErrorType.__args__)

def optional_figure(limit: Limit, description: str) -> Any:
    """:func:`figure` for a number that may be absent (null): its range stated on the field
    itself too, where clients read it, not only inside the number's branch."""
    return figure(limit, description, default=None,
                  json_schema_extra={("exclusiveMinimum" if limit.above_minimum else "minimum"): limit.minimum,
                                     "maximum": limit.maximum})


_INERTIA = limits.CARGO["inertia_kgm2"]
InertiaFigure = Annotated[FiniteFloat, Field(**_INERTIA.field_bounds())]
# Three numbers, each checked by its axis (a missing one is named: inertia_kgm2.Izz); in the
# document an array of three, which generated clients and validators read better than a
# fixed tuple.
InertiaTriple = Annotated[
    tuple[InertiaFigure, InertiaFigure, InertiaFigure],
    WithJsonSchema({"type": "array", "minItems": 3, "maxItems": 3,
                    "items": {"type": "number", **{("exclusiveMinimum" if key == "gt" else
                                                    "minimum" if key == "ge" else "maximum"): value
                                                   for key, value in _INERTIA.field_bounds().items()}}}),
]
_CARGO = limits.CARGO
_TRAILER = limits.TRAILER_TYPE
_CONDITIONS = limits.CONDITIONS


class _Input(BaseModel):
    # An unknown field is most likely a misspelt one (e.g. "mass" for "mass_kg").
    model_config = ConfigDict(extra="forbid")

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        # Booleans are true or false, in every request body: 0, 1 or "true" is refused
        # (pydantic would read them as booleans), so that a number is never taken for a flag.
        super().__pydantic_init_subclass__(**kwargs)
        loose = [f for f in cls.model_fields.values()
                 if f.annotation in (bool, bool | None) and not any(isinstance(m, Strict) for m in f.metadata)]
        for flag in loose:
            flag.metadata.append(Strict())
        if loose:
            cls.model_rebuild(force=True)


class CargoInertia(_Input):
    """A measured inertia about the cargo's own centre of gravity, by axis; a uniform box when absent."""

    inertia_roll_kgm2: InertiaFigure | None = Field(
        default=None,
        description="Measured roll inertia: about the longitudinal axis through the cargo's own centre of "
        "gravity [kg·m²]; give roll, pitch and yaw together, or none for a uniform box",
    )
    inertia_pitch_kgm2: InertiaFigure | None = Field(
        default=None,
        description="Measured pitch inertia: about the lateral axis through the cargo's own centre of "
        "gravity [kg·m²]",
    )
    inertia_yaw_kgm2: InertiaFigure | None = Field(
        default=None,
        description="Measured yaw inertia: about the vertical axis through the cargo's own centre of "
        "gravity [kg·m²]",
    )
    inertia_kgm2: InertiaTriple | None = Field(
        default=None,
        description="Deprecated, accepted for one more release: use inertia_roll_kgm2, inertia_pitch_kgm2 "
        "and inertia_yaw_kgm2. The measured inertia about the cargo's own centre of gravity "
        "[kg·m²] in the physics core's axis order (Ixx, Iyy, Izz): Ixx about the lateral axis "
        "(pitch), Iyy about the longitudinal axis (roll), Izz about the vertical axis (yaw)",
        json_schema_extra={"deprecated": True},
    )

    def named_inertia(self) -> dict[str, float | None]:
        """The inertia by axis name, from the named fields or the deprecated tuple."""
        if self.inertia_kgm2 is not None:
            return dict(zip(LEGACY_INERTIA_ORDER, self.inertia_kgm2))
        return {name: getattr(self, name) for name in INERTIA_FIELDS}

    def core_inertia(self) -> tuple[float, float, float] | None:
        """The inertia as the physics core takes it, (Ixx, Iyy, Izz); None for a uniform box
        (or an incomplete one, which ``inertia_problems`` reports)."""
        return core_inertia(self.named_inertia())


class CargoFigures(CargoInertia):
    mass_kg: FiniteFloat = figure(_CARGO["mass_kg"], "Cargo mass [kg]")
    length_m: FiniteFloat = figure(_CARGO["length_m"], "Length along the trailer [m]")
    width_m: FiniteFloat = figure(_CARGO["width_m"], "Width across the trailer [m]")
    height_m: FiniteFloat = figure(_CARGO["height_m"], "Height above the deck [m]")
    cg_lateral_offset_m: FiniteFloat = figure(_CARGO["cg_lateral_offset_m"], "Centre of gravity from the trailer's centreline, + to the right [m]"
    )
    cg_from_rear_m: FiniteFloat = figure(_CARGO["cg_from_rear_m"], "Centre of gravity from the trailer's rear end [m]"
    )
    cg_height_above_deck_m: FiniteFloat = figure(_CARGO["cg_height_above_deck_m"], "Centre of gravity above the deck surface [m]"
    )


def _limited(limits, name: str, description: str, **extra):
    limit = limits[name]
    return Field(description=f"{description}; {limit.words()}", **limit.field_bounds(), **extra)


class CargoTolerances(_Input):
    """± on the declared CG and mass; a field left out takes the site's default."""

    tol_cg_height_m: FiniteFloat | None = _limited(TOLERANCE_LIMITS, "tol_cg_height_m", "± on the CG height [m]", default=None)
    tol_cg_lateral_m: FiniteFloat | None = _limited(
        TOLERANCE_LIMITS, "tol_cg_lateral_m", "± on the CG's lateral offset [m]", default=None
    )
    tol_cg_along_m: FiniteFloat | None = _limited(
        TOLERANCE_LIMITS, "tol_cg_along_m", "± on the CG's position along the trailer [m]", default=None
    )
    tol_mass_fraction: FiniteFloat | None = _limited(
        TOLERANCE_LIMITS, "tol_mass_fraction", "± on the cargo mass as a fraction of it (0.03: ±3 %) [-]", default=None
    )


TOLERANCE_FIELDS: tuple[str, ...] = tuple(CargoTolerances.model_fields)


_ITEM = limits.CARGO_ITEM


class CargoItemIn(_Input):
    """One piece of a cargo of several: its box, where its footprint's centre stands on the
    deck, and how high its underside is above the deck."""

    description: PlainText = Field(min_length=1, max_length=limits.CARGO_ITEM_DESCRIPTION_LENGTH,
                                   description="What the item is, e.g. 'yacht' or 'cradle'")
    mass_kg: FiniteFloat = figure(_ITEM["mass_kg"], "Item mass [kg]")
    length_m: FiniteFloat = figure(_ITEM["length_m"], "Length along the trailer [m]")
    width_m: FiniteFloat = figure(_ITEM["width_m"], "Width across the trailer [m]")
    height_m: FiniteFloat = figure(_ITEM["height_m"], "Height of the item itself [m]")
    centre_from_rear_m: FiniteFloat = figure(_ITEM["centre_from_rear_m"],
                                             "Centre of the item's footprint from the trailer's rear end [m]")
    centre_lateral_offset_m: FiniteFloat = figure(
        _ITEM["centre_lateral_offset_m"], "Centre of the item's footprint from the centreline, + to the right [m]")
    base_above_deck_m: FiniteFloat = figure(
        _ITEM["base_above_deck_m"], "The item's underside above the deck (cribbing, a cradle) [m]", default=0.0)
    cg_height_above_base_m: FiniteFloat | None = figure(
        _ITEM["cg_height_above_base_m"], "Centre of gravity above the item's underside [m]; half its height if absent",
        default=None)
    inertia_roll_kgm2: FiniteFloat | None = figure(
        _ITEM["inertia_roll_kgm2"], "Measured inertia about the longitudinal axis through the item's CG [kg·m²]; "
        "a uniform box's if absent", default=None)
    inertia_pitch_kgm2: FiniteFloat | None = figure(
        _ITEM["inertia_pitch_kgm2"], "Measured inertia about the lateral axis through the item's CG [kg·m²]; "
        "a uniform box's if absent", default=None)
    inertia_yaw_kgm2: FiniteFloat | None = figure(
        _ITEM["inertia_yaw_kgm2"], "Measured inertia about the vertical axis through the item's CG [kg·m²]; "
        "a uniform box's if absent", default=None)


CARGO_ITEM_FIELDS: tuple[str, ...] = tuple(CargoItemIn.model_fields)
SINGLE_BOX_FIELDS: tuple[str, ...] = tuple(CargoFigures.model_fields)
# A measured inertia is optional for a box (a uniform one when absent), but no field of a box
# goes with items.
_REQUIRED_BOX_FIELDS = tuple(name for name in SINGLE_BOX_FIELDS if name not in CargoInertia.model_fields)


def _shape_errors(values: Any) -> list[dict[str, Any]]:
    """A cargo is one box (its figures) or items, not both and not neither: the errors, as
    pydantic's line errors, so that they come beside those of the fields."""
    if not isinstance(values, dict):
        return []
    box = [name for name in SINGLE_BOX_FIELDS if values.get(name) is not None]
    if values.get("items") is not None:
        return [{"type": PydanticCustomError("cargo_shape", "give either the items or the single box's figures, "
                                                            "not both"), "loc": (name,), "input": values[name]}
                for name in box]
    return [{"type": "missing", "loc": (name,), "input": values} for name in _REQUIRED_BOX_FIELDS
            if values.get(name) is None]


class CargoIn(CargoInertia, CargoTolerances):
    """A cargo: one box (``mass_kg`` … ``cg_height_above_deck_m``), or ``items``, 1 to 20
    pieces each with its own box and place on the deck. Giving both is refused."""

    description: PlainText = Field(default="", max_length=limits.CARGO_DESCRIPTION_LENGTH)
    booking_ref: PlainText | None = Field(default=None, min_length=1, max_length=limits.BOOKING_REF_LENGTH)
    mass_kg: FiniteFloat | None = optional_figure(_CARGO["mass_kg"], "Cargo mass [kg]; required for a single box")
    length_m: FiniteFloat | None = optional_figure(_CARGO["length_m"],
                                                   "Length along the trailer [m]; required for a single box")
    width_m: FiniteFloat | None = optional_figure(_CARGO["width_m"],
                                                  "Width across the trailer [m]; required for a single box")
    height_m: FiniteFloat | None = optional_figure(_CARGO["height_m"],
                                                   "Height above the deck [m]; required for a single box")
    cg_lateral_offset_m: FiniteFloat | None = optional_figure(
        _CARGO["cg_lateral_offset_m"], "Centre of gravity from the trailer's centreline, + to the right [m]; "
        "required for a single box")
    cg_from_rear_m: FiniteFloat | None = optional_figure(
        _CARGO["cg_from_rear_m"], "Centre of gravity from the trailer's rear end [m]; required for a single box")
    cg_height_above_deck_m: FiniteFloat | None = optional_figure(
        _CARGO["cg_height_above_deck_m"], "Centre of gravity above the deck surface [m]; required for a single box")
    items: list[CargoItemIn] | None = Field(
        default=None, min_length=limits.MIN_CARGO_ITEMS, max_length=limits.MAX_CARGO_ITEMS,
        description="The cargo's pieces, instead of the single box's figures: combined by mass, centre of "
        "gravity and inertia; overhang and ground contact are checked for each",
    )

    @model_validator(mode="wrap")
    @classmethod
    def _one_box_or_items(cls, values: Any, handler):
        shape = _shape_errors(values)
        try:
            parsed = handler(values)
        except ValidationError as error:
            if not shape:
                raise
            raise ValidationError.from_exception_data(cls.__name__, [*_line_errors(error), *shape]) from None
        if shape:
            raise ValidationError.from_exception_data(cls.__name__, shape)
        return parsed


def _line_errors(error: ValidationError) -> list[dict[str, Any]]:
    """A ValidationError's errors as line errors to raise again beside others."""
    out = []
    for item in error.errors():
        line = {"type": item["type"], "loc": item["loc"], "input": item.get("input")}
        if "ctx" in item:
            line["ctx"] = item["ctx"]
        if item["type"] not in _BUILT_IN_ERROR_TYPES:
            line["type"] = PydanticCustomError(item["type"], item["msg"])
            line.pop("ctx", None)
        out.append(line)
    return out


class ConditionsIn(_Input):
    """Overrides of the site's operating conditions; a field left out keeps the site's value.
    Heel, the turn and the wind are magnitudes: each side is assessed with them pushing
    toward it."""

    # Left out: the site's value; null is no value (only the turn and the wind's details
    # have a meaning for null).
    heel_deg: FiniteFloat = _present_or_absent(
        _limited(CONDITION_LIMITS, "heel_deg", "Heel or cross-fall [deg]", default=None))
    slope_deg: FiniteFloat = _present_or_absent(_limited(
        CONDITION_LIMITS, "slope_deg", "Longitudinal slope, + when the front is higher [deg]", default=None
    ))
    turn_radius_m: FiniteFloat | None = _limited(
        CONDITION_LIMITS, "turn_radius_m", "Radius of the turn; null: straight ahead [m]", default=None
    )
    towing_speed_kmh: FiniteFloat = _present_or_absent(
        _limited(CONDITION_LIMITS, "towing_speed_kmh", "Towing speed [km/h]", default=None))
    wind_speed_ms: FiniteFloat = _present_or_absent(
        _limited(CONDITION_LIMITS, "wind_speed_ms", "Wind speed across the unit [m/s]", default=None))
    wind_drag_coefficient: FiniteFloat | None = _limited(
        CONDITION_LIMITS, "wind_drag_coefficient", "Drag coefficient C_d of the cargo's side [-]; 1.2 if absent", default=None
    )
    wind_area_m2: FiniteFloat | None = _limited(
        CONDITION_LIMITS, "wind_area_m2", "Side area the wind acts on [m²]; the cargo's length × height if absent", default=None
    )
    wind_centre_height_above_deck_m: FiniteFloat | None = _limited(
        CONDITION_LIMITS, "wind_centre_height_above_deck_m",
        "Centre of pressure above the deck [m]; the cargo's mid-height if absent", default=None,
    )


class RouteChangeIn(_Input):
    position_m: FiniteFloat = _limited(ROUTE_LIMITS, "position_m", "Distance along the route [m]")
    height_change_m: FiniteFloat = _limited(ROUTE_LIMITS, "height_change_m", "Change of the ground level, + a rise [m]")
    side: RouteSide = Field(description="Under which running gear: left (A), right (B) or both")


class SiteIn(_Input):
    name: PlainText = Field(min_length=1, max_length=200)
    design_bump_height_m: FiniteFloat = _limited(SITE_LIMITS, "design_bump_height_m", "Design bump (edge) height [m]")
    safety_margin_deg: FiniteFloat = _limited(SITE_LIMITS, "safety_margin_deg", "Required tilt margin [deg]")
    heel_deg: FiniteFloat = _limited(CONDITION_LIMITS, "heel_deg", "Heel or cross-fall [deg]", default=0.0)
    slope_deg: FiniteFloat = _limited(
        CONDITION_LIMITS, "slope_deg", "Longitudinal slope, + when the front is higher [deg]", default=0.0
    )
    turn_radius_m: FiniteFloat | None = _limited(
        CONDITION_LIMITS, "turn_radius_m", "Radius of the turn; null: straight ahead [m]", default=None
    )
    towing_speed_kmh: FiniteFloat = _limited(CONDITION_LIMITS, "towing_speed_kmh", "Towing speed [km/h]", default=0.0)
    wind_speed_ms: FiniteFloat = _limited(CONDITION_LIMITS, "wind_speed_ms", "Wind speed across the unit [m/s]", default=0.0)
    tol_cg_height_m: FiniteFloat = _limited(TOLERANCE_LIMITS, "tol_cg_height_m", "Default ± on the CG height [m]", default=0.0)
    tol_cg_lateral_m: FiniteFloat = _limited(
        TOLERANCE_LIMITS, "tol_cg_lateral_m", "Default ± on the CG's lateral offset [m]", default=0.0
    )
    tol_cg_along_m: FiniteFloat = _limited(
        TOLERANCE_LIMITS, "tol_cg_along_m", "Default ± on the CG's position along the trailer [m]", default=0.0
    )
    tol_mass_fraction: FiniteFloat = _limited(
        TOLERANCE_LIMITS, "tol_mass_fraction", "Default ± on the cargo mass as a fraction [-]", default=0.0
    )
    route: list[RouteChangeIn] = Field(
        default_factory=list, max_length=MAX_ROUTE_CHANGES,
        description="The route's level changes in the order the unit meets them; empty: no route",
    )
    note: PlainText = Field(default="", max_length=4000)
    data_source: PlainText = Field(
        min_length=1, max_length=2000, description="Where the figures come from, e.g. the ramp drawing"
    )
    is_default: bool = Field(default=False, description="The site of a request that names none")


class RouteChangeOut(BaseModel):
    position_m: float = Field(description="Distance along the route [m]")
    height_change_m: float = Field(description="Change of the ground level, + a rise [m]")
    side: RouteSide


class SiteOut(BaseModel):
    id: int
    site_key: str
    version: int
    is_current: bool
    is_default: bool
    name: str
    design_bump_height_m: float
    safety_margin_deg: float
    heel_deg: float
    slope_deg: float
    turn_radius_m: float | None
    towing_speed_kmh: float
    wind_speed_ms: float
    tol_cg_height_m: float
    tol_cg_lateral_m: float
    tol_cg_along_m: float
    tol_mass_fraction: float
    route: list[RouteChangeOut]
    note: str
    data_source: str
    created_by: str
    created_at: datetime


class SiteRef(BaseModel):
    id: int
    version: int
    name: str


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
    inertia_roll_kgm2: float | None = Field(description="About the longitudinal axis [kg·m²]; null: a uniform box")
    inertia_pitch_kgm2: float | None = Field(description="About the lateral axis [kg·m²]")
    inertia_yaw_kgm2: float | None = Field(description="About the vertical axis [kg·m²]")
    inertia_kgm2: Annotated[tuple[float, ...], Field(min_length=3, max_length=3)] | None = Field(
        description="Deprecated, given for one more release: (Ixx, Iyy, Izz) = (pitch, roll, yaw) [kg·m²]",
        json_schema_extra={"deprecated": True},
    )
    items: list[CargoItemIn] | None = Field(
        default=None, description="The cargo's pieces as given; the figures above are then their combined ones "
        "(length, width and height those of the box enclosing them)")
    tol_cg_height_m: float | None = None
    tol_cg_lateral_m: float | None = None
    tol_cg_along_m: float | None = None
    tol_mass_fraction: float | None = None
    created_by: str
    created_at: datetime


class CargoList(BaseModel):
    items: list[CargoOut]
    total: int
    limit: int
    offset: int


class TrailerTypeIn(_Input):
    name: PlainText = Field(min_length=1, max_length=limits.TRAILER_NAME_LENGTH)
    pivot_track_m: FiniteFloat = figure(_TRAILER["pivot_track_m"], "Lateral distance between pivots A and B [m]")
    pivot_height_m: FiniteFloat = figure(_TRAILER["pivot_height_m"], "Pivot height above ground [m]")
    pivot_from_rear_m: FiniteFloat = figure(_TRAILER["pivot_from_rear_m"], "Pivot line's distance from the trailer's rear end [m]"
    )
    coupling_ahead_of_pivots_m: FiniteFloat = figure(_TRAILER["coupling_ahead_of_pivots_m"], "Gooseneck coupling ahead of the pivot line, rC_y [m]"
    )
    coupling_height_above_pivots_m: FiniteFloat = figure(_TRAILER["coupling_height_above_pivots_m"], "Coupling height relative to the pivots, rC_z [m]"
    )
    deck_height_m: FiniteFloat = figure(_TRAILER["deck_height_m"], "Deck surface above ground [m]")
    platform_length_m: FiniteFloat = figure(_TRAILER["platform_length_m"], "Deck length [m]")
    platform_width_m: FiniteFloat = figure(_TRAILER["platform_width_m"], "Deck width [m]")
    tare_mass_kg: FiniteFloat = figure(_TRAILER["tare_mass_kg"], "Empty trailer including running gear [kg]")
    running_gear_set_mass_kg: FiniteFloat = figure(_TRAILER["running_gear_set_mass_kg"], "Mass of each of the two running-gear sets [kg]"
    )
    swl_kg: FiniteFloat = figure(_TRAILER["swl_kg"], "Safe working load [kg]")
    axle_oscillation_limit_deg: FiniteFloat = figure(_TRAILER["axle_oscillation_limit_deg"], "Largest running-gear oscillation about its pivot [deg]"
    )
    tyre_stiffness_n_per_m: FiniteFloat = figure(_TRAILER["tyre_stiffness_n_per_m"], default=1.0e7, description="Vertical tyre stiffness per running-gear set [N/m]"
    )
    tyre_damping_ns_per_m: FiniteFloat = figure(_TRAILER["tyre_damping_ns_per_m"], default=1.5e5, description="Tyre damping per running-gear set [N·s/m]"
    )
    side_overhang_limit_m: FiniteFloat = figure(_TRAILER["side_overhang_limit_m"], default=0.0,
                                                description="How far cargo may overhang each side of the deck [m]")
    rear_overhang_limit_m: FiniteFloat = figure(_TRAILER["rear_overhang_limit_m"], default=0.0,
                                                description="How far cargo may overhang the rear end of the deck [m]")
    front_overhang_limit_m: FiniteFloat = figure(_TRAILER["front_overhang_limit_m"], default=0.0,
                                                 description="How far cargo may overhang the front end of the deck [m]")
    running_gear_set_capacity_kg: FiniteFloat | None = figure(
        _TRAILER["running_gear_set_capacity_kg"], default=None,
        description="Static ground load one running-gear set may carry, its own mass included [kg]; "
        "not checked when absent",
    )
    coupling_capacity_kg: FiniteFloat | None = figure(
        _TRAILER["coupling_capacity_kg"], default=None,
        description="Static vertical load the gooseneck coupling may carry [kg]; not checked when absent",
    )
    data_source: PlainText = Field(
        min_length=1,
        max_length=limits.DATA_SOURCE_LENGTH,
        description="Where the figures come from, e.g. the manufacturer's drawing number",
    )
    limits_data_source: PlainText = Field(
        default="not stated: no overhang allowed, capacities not checked",
        min_length=1,
        max_length=limits.DATA_SOURCE_LENGTH,
        description="Where the overhang limits and capacities come from, e.g. the load diagram",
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
    side_overhang_limit_m: float
    rear_overhang_limit_m: float
    front_overhang_limit_m: float
    running_gear_set_capacity_kg: float | None
    coupling_capacity_kg: float | None
    data_source: str
    limits_data_source: str
    created_by: str
    created_at: datetime


# One term for the case the model assesses, as on the pages and the report. The JSON field
# names keep the thesis' word "bump"; their descriptions say what it is.
DESIGN_DROP = (
    "Design drop height d [m]: how far the ground drops under one running-gear set (a step "
    "down, such as a ramp's edge; the thesis' 'bump'), which the unit must survive"
)
CRITICAL_DROP = (
    "Critical drop height [m]: the smallest drop under either side that rolls the unit over; "
    "null when no drop up to 1 m does"
)
DROP_MARGIN = "Drop margin [m]: critical drop height minus design drop height; null without a critical drop height"


# A catalogue entry's stable key (type_key, site_key), which every version shares.
CatalogueKey = Annotated[str, Field(min_length=1, max_length=80, pattern=r"^[a-z0-9][a-z0-9-]*$")]
TRAILER_TYPE_ID_HELP = "The trailer type version; or name the current version by `trailer_type_key`"
TRAILER_TYPE_KEY_HELP = "The trailer type's stable key (`type_key`): its current version, instead of `trailer_type_id`"
SITE_KEY_HELP = "The site profile's stable key (`site_key`): its current version, instead of `site_id`"


class AssessmentRequest(_Input):
    trailer_type_id: RecordId | None = Field(default=None, description=TRAILER_TYPE_ID_HELP)
    trailer_type_key: CatalogueKey | None = Field(default=None, description=TRAILER_TYPE_KEY_HELP)
    site_key: CatalogueKey | None = Field(default=None, description=SITE_KEY_HELP)
    cargo: CargoIn | None = Field(
        default=None, description="The cargo inline; it is stored as a cargo record"
    )
    cargo_id: RecordId | None = Field(default=None, description="A stored cargo record instead")
    site_id: RecordId | None = Field(default=None, description="The site profile; the default site if absent")
    conditions: ConditionsIn | None = Field(default=None, description="Overrides of the site's conditions")
    design_bump_height_m: FiniteFloat | None = figure(_CONDITIONS["design_bump_height_m"], DESIGN_DROP + "; the site's if absent", default=None
    )
    safety_margin_deg: FiniteFloat | None = figure(_CONDITIONS["safety_margin_deg"], "Required tilt margin [deg]; the site's if absent", default=None
    )
    formulation: Formulation = Field(default=DEFAULT_FORMULATION, description=FORMULATION_HELP)


class TrailerOptionsRequest(_Input):
    cargo: CargoIn | None = None
    cargo_id: RecordId | None = None
    site_key: CatalogueKey | None = Field(default=None, description=SITE_KEY_HELP)
    site_id: RecordId | None = Field(default=None, description="The site profile; the default site if absent")
    conditions: ConditionsIn | None = Field(default=None, description="Overrides of the site's conditions")
    include_towing: bool = Field(
        default=False,
        description="Also tow each trailer over the site's route (50–150 ms per trailer); without it "
        "the options are ranked on the drop, the conditions and the tolerances alone",
    )
    design_bump_height_m: FiniteFloat | None = figure(_CONDITIONS["design_bump_height_m"], DESIGN_DROP + "; the site's if absent", default=None
    )
    safety_margin_deg: FiniteFloat | None = figure(_CONDITIONS["safety_margin_deg"], "Required tilt margin [deg]; the site's if absent", default=None
    )
    formulation: Formulation = Field(default=DEFAULT_FORMULATION, description=FORMULATION_HELP)


class LoadCheckOut(BaseModel):
    load_kg: float = Field(description="Static load N/g [kg]")
    capacity_kg: float | None = Field(description="The trailer type's capacity [kg]; null: not stated")
    excess_kg: float = Field(description="Load above the capacity [kg]; 0 within it")
    utilisation: float | None = Field(description="Load over capacity [-]")


class ScreeningLoadChecks(BaseModel):
    """A screened row's static loads against the trailer type's capacities."""

    running_gear_a: LoadCheckOut
    running_gear_b: LoadCheckOut
    coupling: LoadCheckOut


# The parts of a stored answer are today's types; an assessment stored before a part had
# its present form answers null for that part (its category, rule, reason and figures
# above are still the stored ones).
_OLD_PART = "; null for an assessment stored before this part had its present form"


class EvaluationOut(BaseModel):
    """The physics answer for one trailer and cargo, as stored or as a what-if."""

    category: Category
    rule: Rule
    reason: str
    findings: list[str] = Field(
        default_factory=list,
        description="What the approver should see beside the category, in words (CG offset, overhang, "
        "ground contact, overloads)",
    )
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool = Field(description="The unit rolls over at the design drop; then tilt_margin_deg is null")
    tilt_margin_deg: float | None = Field(description="90° − ϕ2 on the worse side [deg]; null on rollover")
    critical_bump_height_m: float | None = Field(description=CRITICAL_DROP)
    bump_margin_m: float | None = Field(description=DROP_MARGIN)
    worse_side: WorseSide = Field(
        description="The side whose drop tilts the unit more: 'left' (under A) or 'right' (under B); "
                    "'either' when both give the same result"
    )
    static_rollover_threshold_g: float = Field(
        description="Lateral acceleration at which the unit tips on its compliant tyres (eq. 42) [g]"
    )
    static_rollover_threshold_rigid_g: float | None = Field(
        description="The same for the rigid unit [g]; null for assessments made before it was reported"
    )
    overhang: Overhang | None = Field(description="The cargo's overhang beyond the deck as placed" + _OLD_PART)
    ground_contact: GroundContacts | None = Field(
        description="For the drop under each side ('left', 'right'): ground contact on the tipping side" + _OLD_PART
    )
    load_checks: LoadChecks | None = Field(
        description="Static loads against capacities: 'running_gear_a', 'running_gear_b', 'coupling'" + _OLD_PART
    )
    normal_force_a_n: float
    normal_force_b_n: float
    normal_force_c_n: float
    total_mass_kg: float
    swl_kg: float
    safety_margin_deg: float
    design_bump_height_m: float = Field(description=DESIGN_DROP)
    model: str
    formulation: Formulation
    software_version: str
    trailer_type_id: int
    site_id: int | None = Field(
        default=None, description="The site profile version assessed on; null for assessments made before site profiles"
    )
    cargo_id: int | None
    booking_ref: str | None
    statics: Statics | None = Field(description="Level-ground statics and static stability" + _OLD_PART)
    sides: Sides | None = Field(description="The drop under each running gear" + _OLD_PART)
    inputs: AssessmentInputs = Field(description="The trailer and cargo values exactly as they were assessed")
    site: SiteRef | None = Field(default=None, description="The site profile version assessed on")
    conditions: AssessedConditions | None = Field(
        default=None,
        description="The operating conditions as resolved for this unit, with lateral_accel_g and wind_accel_g"
        + _OLD_PART,
    )
    envelope: Envelope | None = Field(
        default=None,
        description="max_heel_deg, max_towing_speed_kmh, max_wind_speed_ms at which the unit stays safe, "
        "each {value, bounded_by: 'safe_limit' | 'range'}" + _OLD_PART,
    )
    envelope_words: str | None = Field(default=None, description="The envelope in words")
    uncertainty: Uncertainty | None = Field(
        default=None,
        description="The worst case within the CG tolerances (which decides the category), p_rollover, "
        "p_below_margin and their standard errors (p_rollover_standard_error, p_below_margin_standard_error), "
        "samples and seed; null without tolerances" + _OLD_PART,
    )
    nominal: Nominal | None = Field(
        default=None, description="The declared cargo's own result when the worst case within the tolerances decided"
    )
    towing: Towing | None = Field(
        default=None,
        description="Towing over the site's route: phi_max_deg, rollover, t_peak_s at the site's speed, "
        "critical_speed_kmh over 1–20 km/h, roll_period_s; null without a route" + _OLD_PART,
    )


class AssessmentOut(EvaluationOut):
    id: int
    cargo_id: int
    status: AssessmentStatus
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
    """An approval: the body may be left out, except for a critical assessment."""

    comment: PlainText = Field(
        default="",
        max_length=limits.DECISION_COMMENT_LENGTH,
        description="Printed on the report. Required to approve a critical assessment (the "
        "conditions of approval: the measures taken); leading and trailing spaces are dropped",
    )


# No control character, and at least one character that is not a space (ECMA-262's \\s,
# which also counts U+FEFF).
REASON_PATTERN = f"^[^{_CONTROLS}]*[^{_CONTROLS}\\s][^{_CONTROLS}]*$"


def _not_blank(value: str) -> str:
    if re.fullmatch(r"[\s\ufeff]*", value):
        raise PydanticCustomError("blank", "say why the assessment is rejected")
    return value


class RejectIn(_Input):
    """A rejection, always with its reason."""

    comment: Annotated[PlainText, AfterValidator(_not_blank)] = Field(
        min_length=1,
        max_length=limits.DECISION_COMMENT_LENGTH,
        json_schema_extra={"pattern": REASON_PATTERN},
        description="Why the assessment is rejected; printed on the report",
    )


class TrailerOptionOut(BaseModel):
    trailer_type_id: int
    trailer_type_name: str
    fits: bool
    category: Category | None
    rule: Rule | None
    reason: str
    field: str | None = Field(
        default=None, description="When the cargo does not fit: the cargo field that decides it"
    )
    tilt_margin_deg: float | None
    bump_margin_m: float | None = Field(description=DROP_MARGIN)
    critical_bump_height_m: float | None = Field(description=CRITICAL_DROP)
    phi2_deg: float | None
    worse_side: WorseSide | None
    static_rollover_threshold_g: float | None
    towing_assessed: bool = Field(
        default=False, description="The towing over the site's route is part of this option's category"
    )


class CargoSnapshot(BaseModel):
    """The cargo values as assessed: a stored record's (with its id) or the request's (id null)."""

    id: int | None
    description: str
    booking_ref: str | None
    mass_kg: float
    length_m: float
    width_m: float
    height_m: float
    cg_lateral_offset_m: float
    cg_from_rear_m: float
    cg_height_above_deck_m: float
    inertia_roll_kgm2: float | None = Field(description="About the longitudinal axis [kg·m²]; null: a uniform box")
    inertia_pitch_kgm2: float | None = Field(description="About the lateral axis [kg·m²]")
    inertia_yaw_kgm2: float | None = Field(description="About the vertical axis [kg·m²]")
    items: list[CargoItemIn] | None = Field(
        default=None, description="A cargo of items: its pieces as given; the figures above are their combined ones")
    tol_cg_height_m: float | None
    tol_cg_lateral_m: float | None
    tol_cg_along_m: float | None
    tol_mass_fraction: float | None


class ValueSource(StrEnum):
    """Where a condition's value came from: the site profile or the request's override."""

    site = "site"
    request = "request"


class RequestedValue(BaseModel):
    value: float | None = Field(description="In the field's unit; null: none (straight ahead, or the default)")
    source: ValueSource


class RequestedConditions(BaseModel):
    """Each operating condition with where its value came from."""

    heel_deg: RequestedValue
    slope_deg: RequestedValue
    turn_radius_m: RequestedValue
    towing_speed_kmh: RequestedValue
    wind_speed_ms: RequestedValue
    wind_drag_coefficient: RequestedValue
    wind_area_m2: RequestedValue
    wind_centre_height_above_deck_m: RequestedValue


class ToleranceSource(StrEnum):
    """Where a CG tolerance came from: the cargo's own, or the site profile's default."""

    cargo = "cargo"
    site = "site"


class ToleranceFigures(BaseModel):
    tol_cg_height_m: float | None = Field(description="± on the CG height [m]")
    tol_cg_lateral_m: float | None = Field(description="± on the CG's lateral offset [m]")
    tol_cg_along_m: float | None = Field(description="± on the CG's position along the trailer [m]")
    tol_mass_fraction: float | None = Field(description="± on the cargo mass as a fraction of it [-]")


class ToleranceSources(BaseModel):
    tol_cg_height_m: ToleranceSource
    tol_cg_lateral_m: ToleranceSource
    tol_cg_along_m: ToleranceSource
    tol_mass_fraction: ToleranceSource


class ToleranceSnapshot(BaseModel):
    """The CG tolerances the assessment used, each with where it came from."""

    values: ToleranceFigures
    sources: ToleranceSources


def _snapshot_of(model: type[BaseModel], name: str, doc: str, left_out: tuple[str, ...]) -> type[BaseModel]:
    """A stored version's values as an assessment keeps them: the record's answer without
    the fields that belong to the catalogue rather than to the version assessed."""
    return create_model(name, __doc__=doc, **{field: (info.annotation, info)
                                               for field, info in model.model_fields.items() if field not in left_out})


TrailerTypeSnapshot = _snapshot_of(TrailerTypeOut, "TrailerTypeSnapshot", "The trailer type version as assessed.",
                                   ("is_current", "created_by", "created_at"))
SiteSnapshot = _snapshot_of(SiteOut, "SiteSnapshot", "The site profile version as assessed.",
                            ("is_current", "is_default", "created_by", "created_at"))


class AssessmentInputs(BaseModel):
    """Everything the assessment was made with, as it was then. A part stored before it had
    its present form is null."""

    trailer_type: TrailerTypeSnapshot | None  # type: ignore[valid-type]
    cargo: CargoSnapshot | None
    design_bump_height_m: float = Field(description=DESIGN_DROP)
    safety_margin_deg: float = Field(description="Required tilt margin [deg]")
    formulation: Formulation
    site: SiteSnapshot | None = Field(  # type: ignore[valid-type]
        description="null for assessments made before site profiles")
    conditions_requested: RequestedConditions | None = Field(
        description="The conditions as requested (site values and overrides)")
    tolerances: ToleranceSnapshot | None
    conditions: AssessedConditions | None = Field(description="The operating conditions as resolved for this unit")


class TrailerOptionsOut(BaseModel):
    cargo: CargoSnapshot
    site: SiteRef
    conditions: RequestedConditions = Field(description="The conditions as requested (site values and overrides)")
    design_bump_height_m: float = Field(description=DESIGN_DROP)
    safety_margin_deg: float
    formulation: Formulation
    software_version: str
    options: list[TrailerOptionOut] = Field(
        description="Every current trailer type, best first: safe, critical, unsafe (each "
        "by larger tilt margin), then the types the cargo does not fit"
    )


EvaluationOut.model_rebuild()
AssessmentOut.model_rebuild()
AssessmentList.model_rebuild()


class ScreeningRowIn(_Input):
    """One unit of a booking list: its cargo (a single box or items), the trailer type to
    screen it on (null: every current type) and the site (null: the default site)."""

    booking_ref: PlainText | None = Field(default=None, min_length=1, max_length=limits.BOOKING_REF_LENGTH)
    cargo: CargoIn
    trailer_type_id: RecordId | None = Field(default=None, description="null: every current trailer type")
    site_id: RecordId | None = Field(default=None, description="null: the default site")


class ScreeningRequest(_Input):
    # Each row is checked on its own by the screening: a row that is not a ScreeningRowIn is
    # answered with its errors by field and the others are still screened (issue 26), so
    # the request takes any value as a row. The document says exactly that, any value or a
    # ScreeningRowIn, which gives a generated client the row's class without promising a
    # 422 the service does not send.
    rows: list[Annotated[Any, PlainValidator(lambda row: row, json_schema_input_type=Any | ScreeningRowIn)]] = Field(
        min_length=1, max_length=limits.MAX_SCREENING_ROWS,
        description=f"1 to {limits.MAX_SCREENING_ROWS} rows, each a ScreeningRowIn: "
        '{"booking_ref", "cargo", "trailer_type_id", "site_id"}. A bad row is answered with its errors by '
        "field (the row's `errors`); the others are still screened",
    )


class ScreeningResultOut(BaseModel):
    trailer_type_id: int
    trailer_type_name: str
    fits: bool = Field(description="The cargo stands on this deck within its limits; if not, `reason` says why")
    category: Category | None
    rule: Rule | Literal["does_not_fit"] = Field(
        description="The rule that decided the category, or does_not_fit when the cargo does not stand on this deck")
    reason: str
    field: str | None = Field(description="When the cargo does not fit: the cargo field that decides it")
    tilt_margin_deg: float | None = Field(description="90° − ϕ2 on the worse side [deg]; null on rollover")
    critical_bump_height_m: float | None = Field(description=CRITICAL_DROP)
    phi2_deg: float | None
    worse_side: WorseSide | None
    load_checks: ScreeningLoadChecks | None


class ScreeningErrorOut(BaseModel):
    field: str = Field(description="The row's field, e.g. cargo.items[2].mass_kg")
    message: str


class ScreeningRowOut(BaseModel):
    index: int = Field(description="The row's place in the list, from 0")
    booking_ref: str | None
    site_id: int | None = Field(description="The site profile version screened on")
    category: Category | None = Field(
        description="The category on the trailer type asked for, or on the best one; null for a bad row or "
        "when the cargo fits no type")
    results: list[ScreeningResultOut]
    best_trailer_type_id: int | None = Field(
        description="Rows asking for every type: the best one (safe before critical before unsafe, each by "
        "larger tilt margin); null otherwise or when the cargo fits none")
    errors: list[ScreeningErrorOut]
    not_screened: list[str] = Field(description="What the assessment checks and the screening does not")
    assessment_may_be_stricter: bool = Field(
        description="The site or cargo has CG tolerances, or the site a route: the assessment may give a "
        "stricter category")


class ScreeningCounts(BaseModel):
    rows: int
    safe: int
    critical: int
    unsafe: int
    errors: int


class ScreeningSummaryOut(BaseModel):
    id: int
    counts: ScreeningCounts
    formulation: str
    software_version: str
    created_by: str
    created_at: datetime


class ScreeningOut(ScreeningSummaryOut):
    rows: list[ScreeningRowOut]


class ScreeningList(BaseModel):
    items: list[ScreeningSummaryOut]
    total: int
    limit: int
    offset: int


class ScreeningPick(_Input):
    index: int = Field(ge=0, le=limits.MAX_SCREENING_ROWS - 1, strict=True, description="The row's index")
    trailer_type_id: RecordId | None = Field(
        default=None, description="The trailer type to assess on; null: the row's own, or its best")


class ScreeningAssessmentsRequest(_Input):
    rows: list[ScreeningPick] = Field(min_length=1, max_length=limits.MAX_SCREENING_ROWS)


class ScreeningAssessmentsOut(BaseModel):
    assessments: list[AssessmentOut] = Field(description="One pending assessment per row picked, in order")


class HealthOut(BaseModel):
    status: Literal["ok", "degraded"]
    database: Literal["ok", "unreachable"]
    version: str


class ReadyOut(BaseModel):
    status: Literal["ready", "warming", "degraded"]
    database: Literal["ok", "unreachable"]
    version: str


WEBHOOK_SECRET_HELP = (
    "Shared with the receiver, which checks each delivery's signature with it; never shown again. "
    "Either Standard Webhooks' form, 'whsec_' and the base64 of 24 to 64 random bytes, or any "
    f"{webhook_limits.SECRET_MIN_LENGTH} to {webhook_limits.SECRET_MAX_LENGTH} characters (whose UTF-8 bytes are the key)"
)


class WebhookEndpointIn(_Input):
    url: PlainText = Field(min_length=1, max_length=webhook_limits.URL_MAX_LENGTH,
                           json_schema_extra={"format": "uri"},
                           description="Where to POST the events: an http:// or https:// address")
    events: list[WebhookEvent] = Field(min_length=1, description="The events this endpoint wants")
    secret: PlainText = Field(
        min_length=webhook_limits.SECRET_MIN_LENGTH, max_length=webhook_limits.SECRET_MAX_LENGTH,
        description=WEBHOOK_SECRET_HELP,
    )
    description: PlainText = Field(default="", max_length=webhook_limits.DESCRIPTION_MAX_LENGTH)


class WebhookEndpointChange(_Input):
    active: bool = Field(description="false pauses the endpoint (its deliveries wait); true resumes it")


class WebhookSecretRotation(_Input):
    secret: PlainText = Field(
        min_length=webhook_limits.SECRET_MIN_LENGTH, max_length=webhook_limits.SECRET_MAX_LENGTH,
        description="The new secret. " + WEBHOOK_SECRET_HELP,
    )
    overlap_seconds: int = Field(
        default=webhook_limits.ROTATION_OVERLAP_S, ge=0, le=webhook_limits.ROTATION_OVERLAP_MAX_S, strict=True,
        description="How long the old secret keeps signing beside the new one [s]; 0 ends it at once",
    )


class WebhookEndpointOut(BaseModel):
    id: int
    url: str = Field(json_schema_extra={"format": "uri"})
    events: list[WebhookEvent]
    description: str
    active: bool
    created_by: str
    created_at: datetime
    previous_secret_until: datetime | None = Field(
        description="During a secret rotation, until when the old secret signs beside the new one"
    )


class WebhookAttemptOut(BaseModel):
    number: int
    at: datetime
    duration_ms: float
    status_code: int | None = Field(description="The receiver's HTTP status; null when it did not answer")
    succeeded: bool
    error: str | None = Field(
        description="Why it failed, in general terms: 'HTTP 5xx', 'timed out', 'could not connect', "
        "'could not resolve the name', 'invalid URL', 'refused: ...' (the address policy)"
    )


class WebhookAssessment(BaseModel):
    """The assessment as it was when the event happened."""

    id: int
    href: str = Field(description="The whole record over the API")
    status: AssessmentStatus
    category: Category
    rule: Rule
    reason: str | None
    tilt_margin_deg: float | None
    critical_bump_height_m: float | None
    booking_ref: str | None
    trailer_type_id: int
    site_id: int | None
    cargo_id: int | None
    created_by: str
    created_at: datetime
    decided_by: str | None
    decided_at: datetime | None
    decision_comment: str | None


class AssessmentEvent(BaseModel):
    """The body of an assessment event; its ``id`` is also the ``webhook-id`` header."""

    id: str = Field(description="The event's id: the same for every endpoint and every retry; deduplicate on it")
    type: WebhookEvent
    occurred_at: datetime
    assessment: WebhookAssessment


class WebhookEndpointRef(BaseModel):
    id: int
    href: str


class TestEvent(BaseModel):
    """The body of a test event, sent when an admin asks for one."""

    __test__ = False  # not a test class, for pytest
    id: str
    type: Literal["webhook.test"]
    occurred_at: datetime
    endpoint: WebhookEndpointRef


class WebhookDeliveryOut(BaseModel):
    id: int
    event_id: str
    event_type: WebhookEvent | Literal["webhook.test"]
    status: Literal["pending", "delivered", "failed"]
    attempts: int
    next_attempt_at: datetime | None = Field(description="When a pending delivery is tried next")
    delivered_at: datetime | None
    last_error: str | None
    created_at: datetime
    payload: AssessmentEvent | TestEvent
    attempt_log: list[WebhookAttemptOut]


class ErrorField(BaseModel):
    field: str
    reason: str


class ErrorBody(BaseModel):
    status: int
    code: ErrorCode
    message: str
    fields: list[ErrorField] = Field(
        default_factory=list, description="Every wrong field with the reason; empty when no field is to blame"
    )


class ErrorOut(BaseModel):
    error: ErrorBody


# --- Building answers from records ----------------------------------------------------


@cache
def _adapter(kind) -> TypeAdapter:
    return TypeAdapter(kind)


def _stored(kind, value: Any) -> Any:
    """A part of a stored assessment as today's type; None when it is absent or was stored
    before it had its present form."""
    if value is None:
        return None
    try:
        return _adapter(kind).validate_python(value)
    except (ValidationError, ValueError, TypeError):
        return None


def _stored_cargo(snapshot: dict[str, Any] | None) -> CargoSnapshot | None:
    if snapshot is not None and snapshot.get("inertia_kgm2") is not None and "inertia_roll_kgm2" not in snapshot:
        # Kept as the deprecated tuple before the inertia was named by axis.
        snapshot = {**snapshot, **dict(zip(LEGACY_INERTIA_ORDER, snapshot["inertia_kgm2"]))}
    return _stored(CargoSnapshot, snapshot)


def _inputs(inputs: dict[str, Any], results: dict[str, Any]) -> AssessmentInputs:
    return AssessmentInputs(
        trailer_type=_stored(TrailerTypeSnapshot, inputs.get("trailer_type")),
        cargo=_stored_cargo(inputs.get("cargo")),
        design_bump_height_m=inputs.get("design_bump_height_m", results["design_bump_height_m"]),
        safety_margin_deg=inputs.get("safety_margin_deg", results["safety_margin_deg"]),
        formulation=inputs.get("formulation", results["formulation"]),
        site=_stored(SiteSnapshot, inputs.get("site")),
        conditions_requested=_stored(RequestedConditions, inputs.get("conditions_requested")),
        tolerances=_stored(ToleranceSnapshot, inputs.get("tolerances")),
        conditions=_stored(AssessedConditions, inputs.get("conditions")),
    )


def _evaluation_fields(results: dict[str, Any], inputs: dict[str, Any], software_version: str) -> dict[str, Any]:
    statics = results["statics"]
    return {
        "category": results["category"],
        "rule": results["rule"],
        "reason": results["reason"],
        "phi0_deg": results["phi0_deg"],
        "phi1_deg": results["phi1_deg"],
        "phi2_deg": results["phi2_deg"],
        "findings": list(results.get("findings", ())),
        "rollover": results["rollover"],
        "tilt_margin_deg": None if results["rollover"] else results["tilt_margin_deg"],
        "critical_bump_height_m": results["critical_bump_height_m"],
        "bump_margin_m": results["bump_margin_m"],
        "worse_side": results["worse_side"],
        "static_rollover_threshold_g": statics["static_rollover_threshold_g"],
        "static_rollover_threshold_rigid_g": statics.get("static_rollover_threshold_rigid_g"),
        "overhang": _stored(Overhang, results.get("overhang")),
        "ground_contact": _stored(GroundContacts, results.get("ground_contact")),
        "load_checks": _stored(LoadChecks, results.get("load_checks")),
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
        "statics": _stored(Statics, statics),
        "sides": _stored(Sides, results["sides"]),
        "inputs": _inputs(inputs, results),
        "trailer_type_id": inputs["trailer_type"]["id"],
        "site_id": inputs["site"]["id"] if inputs.get("site") else None,
        "cargo_id": inputs["cargo"]["id"],
        "booking_ref": inputs["cargo"]["booking_ref"],
        "site": _site_ref(inputs.get("site")),
        "conditions": _stored(AssessedConditions, results.get("conditions")),
        "envelope": _stored(Envelope, results.get("envelope")),
        "envelope_words": results.get("envelope_words"),
        "uncertainty": _stored(Uncertainty, results.get("uncertainty")),
        "nominal": _stored(Nominal, results.get("nominal")),
        "towing": _stored(Towing, results.get("towing")),
    }


def _site_ref(site: dict[str, Any] | None) -> dict[str, Any] | None:
    # Assessments made before site profiles have none.
    if site is None:
        return None
    return {"id": site["id"], "version": site["version"], "name": site["name"]}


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
    named = {name: getattr(cargo, name) for name in INERTIA_FIELDS}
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
        **named,
        inertia_kgm2=core_inertia(named),
        items=cargo.items,
        **{name: getattr(cargo, name) for name in TOLERANCE_FIELDS},
        created_by=cargo.created_by,
        created_at=cargo.created_at,
    )


def trailer_type_out(trailer) -> TrailerTypeOut:
    return TrailerTypeOut.model_validate(trailer, from_attributes=True)


def webhook_endpoint_out(endpoint) -> WebhookEndpointOut:
    return WebhookEndpointOut(
        id=endpoint.id, url=endpoint.url, events=list(endpoint.events), description=endpoint.description,
        active=endpoint.active, created_by=endpoint.created_by, created_at=endpoint.created_at,
        previous_secret_until=webhook_limits.rotation_ends_at(endpoint),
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


def site_out(site) -> SiteOut:
    return SiteOut.model_validate(site, from_attributes=True)


def screening_summary_out(screening) -> dict[str, Any]:
    return {
        "id": screening.id,
        "counts": {"rows": screening.row_count, "safe": screening.safe_count, "critical": screening.critical_count,
                   "unsafe": screening.unsafe_count, "errors": screening.error_count},
        "formulation": screening.formulation,
        "software_version": screening.software_version,
        "created_by": screening.created_by,
        "created_at": screening.created_at,
    }
