"""The form fields of a site's conditions and of a cargo's CG tolerances: the overrides on
the new-assessment form and the admin's site profile form. Their limits are the API's
(app/limits.py); a field left empty on the assessment form keeps the site's
value."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from app.limits import CONDITION_LIMITS, SITE_LIMITS, TOLERANCE_LIMITS, Limit
from app.pages.forms import NumberField, ParsedForm, TextField, parse

MASS_PERCENT = 0.01


def _field(name: str, label: str, help: str, limit: Limit, *, required: bool = False, step: str = "any",
           target: str | None = None, factor: float = 1.0, unit: str | None = None) -> NumberField:
    unit = limit.unit if unit is None else unit
    return NumberField(name, label, unit, help, limit, step=step, required=required, target=target, factor=factor)


def _condition_fields(required: bool, empty_words: str) -> tuple[NumberField, ...]:
    c = CONDITION_LIMITS
    return (
        _field("heel_deg", "Heel", f"Heel of the ship or cross-fall of the quay, either way.{empty_words}",
               c["heel_deg"], required=required, step="0.1"),
        _field("slope_deg", "Slope", f"Along the unit, + when the front is higher (a ramp driven up).{empty_words}",
               c["slope_deg"], required=required, step="0.5"),
        _field("turn_radius_m", "Turn radius", "Of the turn the unit is towed through; empty: straight ahead.",
               c["turn_radius_m"], step="1"),
        _field("towing_speed_kmh", "Towing speed", f"Through the turn and over the route.{empty_words}",
               c["towing_speed_kmh"], required=required, step="0.5"),
        _field("wind_speed_ms", "Wind speed", f"Across the unit, from either side.{empty_words}",
               c["wind_speed_ms"], required=required, step="1"),
    )


def _wind_detail_fields() -> tuple[NumberField, ...]:
    c = CONDITION_LIMITS
    return (
        _field("wind_drag_coefficient", "Wind drag coefficient C_d", "Of the cargo's side; empty: 1.2, a flat-sided box.",
               c["wind_drag_coefficient"], step="0.1"),
        _field("wind_area_m2", "Wind area", "The cargo's side the wind acts on; empty: its length × height.",
               c["wind_area_m2"], step="0.5"),
        _field("wind_centre_height_above_deck_m", "Wind centre height", "Centre of pressure above the deck; "
               "empty: the cargo's mid-height.", c["wind_centre_height_above_deck_m"], step="0.1"),
    )


def _tolerance_fields(required: bool, empty_words: str) -> tuple[NumberField, ...]:
    t = TOLERANCE_LIMITS
    return (
        _field("tol_cg_height_m", "± CG height", f"How far the CG may be above or below the declared height.{empty_words}",
               t["tol_cg_height_m"], required=required, step="0.05"),
        _field("tol_cg_lateral_m", "± CG lateral", f"How far the CG may be left or right of the declared offset.{empty_words}",
               t["tol_cg_lateral_m"], required=required, step="0.01"),
        _field("tol_cg_along_m", "± CG along", f"How far the CG may be forward or back of the declared position.{empty_words}",
               t["tol_cg_along_m"], required=required, step="0.05"),
        _field("tol_mass_pct", "± Mass", f"On the declared cargo mass.{empty_words}", t["tol_mass_fraction"],
               required=required, step="0.5", target="tol_mass_fraction", factor=MASS_PERCENT, unit="%"),
    )


SITE_EMPTY = " Empty: the site's value."
OVERRIDE_FIELDS = _condition_fields(False, SITE_EMPTY) + _wind_detail_fields()
CARGO_TOLERANCE_FIELDS = _tolerance_fields(False, " Empty: the site's default.")

# The admin's site profile form.
SITE_TEXT_FIELDS = (
    TextField("name", "Site name", "E.g. 'Stern ramp, MV Tor Ficaria'.", 200, required=True),
)
SITE_NUMBER_FIELDS = (
    _field("design_bump_height_m", "Design bump height", "The edge or dip the unit must survive here, "
           "e.g. a ramp lip.", SITE_LIMITS["design_bump_height_m"], required=True, step="0.005"),
    _field("safety_margin_deg", "Safety margin", "Tilt margin below which the result is 'critical'.",
           SITE_LIMITS["safety_margin_deg"], required=True, step="0.5"),
    *_condition_fields(True, ""),
    *_tolerance_fields(True, " The default for cargo that declares none."),
)
SITE_NOTE_FIELD = TextField("note", "Note", "What the profile stands for, for planners.", 4000, multiline=True)
SITE_SOURCE_FIELD = TextField("data_source", "Data source",
                              "Where the figures come from: the ramp drawing, the ship's deadband, or "
                              "'representative'.", 2000, required=True, multiline=True)
SITE_ROUTE_FIELD = TextField(
    "route", "Route",
    "The level changes in the order the unit meets them, one a line: position [m], height change [m] "
    "(+ a rise), side (left, right or both), e.g. '0, -0.03, right'. Empty: no route.", 2000, multiline=True)
SITE_FIELDS = SITE_TEXT_FIELDS + SITE_NUMBER_FIELDS + (SITE_ROUTE_FIELD, SITE_NOTE_FIELD, SITE_SOURCE_FIELD)

# Service field names → the assessment form field that shows their message.
SERVICE_TO_FORM = {f"conditions.{spec.service_name}": spec.name for spec in OVERRIDE_FIELDS}
SERVICE_TO_FORM.update({f"cargo.{spec.service_name}": spec.name for spec in CARGO_TOLERANCE_FIELDS})
SERVICE_TO_FORM.update({"site_id": "site_id", "site": "site_id"})


def parse_site_choice(form: Mapping[str, Any], parsed: ParsedForm) -> None:
    """The chosen site (empty: the default site), the overrides and the cargo's tolerances."""
    text = form.get("site_id", "")
    text = text.strip() if isinstance(text, str) else ""
    parsed.raw["site_id"] = text
    if text and not text.isdigit():
        parsed.errors["site_id"] = "Choose a site."
    parsed.values["site_id"] = int(text) if text.isdigit() else None
    parse(OVERRIDE_FIELDS + CARGO_TOLERANCE_FIELDS, form, parsed)


def condition_overrides(parsed: ParsedForm) -> dict[str, Any]:
    """The conditions the planner entered; the ones left empty are the site's."""
    return {spec.service_name: parsed.values[spec.service_name] for spec in OVERRIDE_FIELDS
            if parsed.values.get(spec.service_name) is not None}


def cargo_tolerances(parsed: ParsedForm) -> dict[str, Any]:
    return {spec.service_name: parsed.values.get(spec.service_name) for spec in CARGO_TOLERANCE_FIELDS}


def site_placeholders(site) -> dict[str, str]:
    """The site's values, shown in the empty override and tolerance fields."""
    if site is None:
        return {}
    values = {"design_bump_height_m": f"{site.design_bump_height_m:g}", "safety_margin_deg": f"{site.safety_margin_deg:g}"}
    for spec in OVERRIDE_FIELDS + CARGO_TOLERANCE_FIELDS:
        value = getattr(site, spec.service_name, None)
        values[spec.name] = "" if value is None else spec.to_form(value)
    return values


def parse_route(text: str) -> tuple[list[dict[str, Any]] | None, str | None]:
    """Route lines "position, height change, side" → the API's level changes, or a message."""
    changes = []
    for number, line in enumerate((line.strip() for line in text.splitlines()), start=1):
        if not line:
            continue
        parts = [part.strip() for part in line.replace(";", ",").split(",")]
        if len(parts) != 3:
            return None, f"Line {number}: give position, height change and side, separated by commas."
        try:
            position, change = float(parts[0]), float(parts[1])
        except ValueError:
            return None, f"Line {number}: the position and the height change are numbers in metres."
        changes.append({"position_m": position, "height_change_m": change, "side": parts[2].lower()})
    return changes, None


def route_text(route: list[Mapping[str, Any]]) -> str:
    return "\n".join(f"{c['position_m']:g}, {c['height_change_m']:g}, {c['side']}" for c in route)


def parse_site_form(form: Mapping[str, Any]) -> ParsedForm:
    parsed = parse(SITE_TEXT_FIELDS + SITE_NUMBER_FIELDS + (SITE_NOTE_FIELD, SITE_SOURCE_FIELD), form)
    raw_route = form.get("route", "")
    raw_route = raw_route if isinstance(raw_route, str) else ""
    parsed.raw["route"] = raw_route
    route, problem = parse_route(raw_route)
    if problem:
        parsed.errors["route"] = problem
    else:
        parsed.values["route"] = route
    parsed.raw["is_default"] = "on" if form.get("is_default") else ""
    parsed.values["is_default"] = bool(form.get("is_default"))
    return parsed


def site_form_values(site) -> dict[str, str]:
    values = {"name": site.name, "note": site.note, "data_source": site.data_source,
              "route": route_text(site.route), "is_default": "on" if site.is_default else ""}
    for spec in SITE_NUMBER_FIELDS:
        values[spec.name] = spec.to_form(getattr(site, spec.service_name))
    return values


def site_form_field_for(service_field: str) -> str:
    if service_field.startswith("route"):
        return "route"
    names = {spec.service_name: spec.name for spec in SITE_NUMBER_FIELDS}
    names.update({"name": "name", "note": "note", "data_source": "data_source", "is_default": "is_default"})
    return names.get(service_field.split(".", 1)[0], "__all__")
