"""Turning stored records into the physics core's inputs, and core errors into field errors."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ValidationError
from rollover_core.errors import InputError
from rollover_core.items import CargoItem, item_consistency_problems
from rollover_core.unit import Cargo as CoreCargo
from rollover_core.unit import TrailerType as CoreTrailerType
from rollover_core.unit import cargo_consistency_problems

from app import limits
from app.inertia import CORE_INERTIA_AXES, INERTIA_FIELDS, core_inertia
from app.services.errors import FieldProblem, InvalidInput, field_path

TRAILER_FIGURE_FIELDS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(CoreTrailerType) if f.name != "name"
)
CORE_ITEM_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(CargoItem))
CARGO_FIGURE_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(CoreCargo) if f.name != "items")


def is_cargo_field(field: str) -> bool:
    """Whether a core InputError's field is one of the cargo's (``length_m``, ``items[1].width_m``)."""
    root = field.split(".", 1)[0].split("[", 1)[0]
    return root in CARGO_FIGURE_FIELDS or root == "items"


def core_cargo_of(values: Mapping[str, Any]) -> CoreCargo:
    """The core cargo of plain values (a stored snapshot, a checked request): one box, or
    items (each a mapping of :class:`rollover_core.items.CargoItem`'s fields); raises
    InputError naming the field, an item's as ``items[1].mass_kg``."""
    items = values.get("items")
    if items:
        built = []
        for index, item in enumerate(items):
            try:
                built.append(CargoItem(**{name: item.get(name) for name in CORE_ITEM_FIELDS if name in item}))
            except InputError as error:
                raise InputError(f"items[{index}].{error.field}", error.reason) from None
        return CoreCargo.of_items(built)
    return CoreCargo(**{f: values[f] for f in CARGO_FIGURE_FIELDS if f != "inertia_kgm2"},
                     inertia_kgm2=core_inertia_of(values))


def _prefixed(prefix: str, field: str) -> str:
    return f"{prefix}.{field}" if prefix else field


def named_inertia_field(core_field: str) -> str:
    """A core error's inertia field (``inertia_kgm2`` or ``inertia_kgm2.Iyy``) as the
    request's field named by axis; the whole inertia is reported on the roll."""
    _, _, axis = core_field.partition(".")
    return CORE_INERTIA_AXES.get(axis, INERTIA_FIELDS[0])


def input_error_to_invalid(error: InputError, *, cargo_prefix: str = "cargo", trailer_prefix: str = "trailer_type",
                           named_inertia: bool = True) -> InvalidInput:
    """Name the request field a core InputError is about (e.g. ``cargo.length_m``); an
    inertia problem names the inertia as the request gave it (by axis, or the deprecated
    tuple)."""
    root = error.field.split(".", 1)[0]
    if root == "inertia_kgm2" and named_inertia:
        field = _prefixed(cargo_prefix, named_inertia_field(error.field))
    elif is_cargo_field(error.field):
        field = _prefixed(cargo_prefix, error.field)
    elif root in TRAILER_FIGURE_FIELDS or root == "name":
        field = _prefixed(trailer_prefix, error.field)
    elif root in limits.CONDITIONS or root == "formulation":
        field = error.field
    else:
        # A quantity the core derives (the unit's inertia, say): the request has no such
        # field, so the problem is the cargo as a whole.
        field = cargo_prefix or "cargo"
    return InvalidInput.one(field, error.reason)


def validation_error_to_invalid(error: ValidationError, *, prefix: str = "") -> InvalidInput:
    problems = []
    for item in error.errors():
        location = field_path(item["loc"])
        problems.append(FieldProblem(_prefixed(prefix, location) if location else prefix or "body", item["msg"]))
    return InvalidInput(problems)


def cargo_consistency(values: Any, prefix: str = "cargo") -> list[FieldProblem]:
    """The cargo's cross-field problems (its CG above its top, an impossible inertia) in
    request fields, from raw values, so that they are reported beside the fields' own."""
    if not isinstance(values, Mapping):
        return []
    items = values.get("items")
    if isinstance(items, list):
        return [FieldProblem(_prefixed(prefix, f"items[{index}].{problem.field}"), problem.reason)
                for index, item in enumerate(items) if isinstance(item, Mapping)
                for problem in item_consistency_problems(
                    item.get("height_m"), item.get("cg_height_above_base_m"), item.get("inertia_roll_kgm2"),
                    item.get("inertia_pitch_kgm2"), item.get("inertia_yaw_kgm2"))]
    legacy = values.get("inertia_kgm2")
    inertia = legacy if legacy is not None else core_inertia(values)
    problems = cargo_consistency_problems(values.get("height_m"), values.get("cg_height_above_deck_m"), inertia)
    return [FieldProblem(_prefixed(prefix, named_inertia_field(problem.field)
                                   if legacy is None and problem.field.startswith("inertia_kgm2") else problem.field),
                         problem.reason)
            for problem in problems]


def with_consistency(problems: list[FieldProblem], cargo_values: Any, prefix: str = "cargo") -> list[FieldProblem]:
    """``problems`` and the cargo's cross-field ones that name a field not named yet."""
    named = {problem.field for problem in problems}
    return problems + [p for p in cargo_consistency(cargo_values, prefix) if p.field not in named]


def parse_values(schema: type[BaseModel], values: Mapping[str, Any] | BaseModel, *, prefix: str = "") -> BaseModel:
    """Validate plain values (an API body, a submitted form) against a schema; a cargo's
    cross-field problems are reported with the others."""
    if isinstance(values, schema):
        return values
    if isinstance(values, BaseModel):
        values = values.model_dump()
    try:
        return schema.model_validate(dict(values))
    except ValidationError as error:
        invalid = validation_error_to_invalid(error, prefix=prefix)
        if "cg_height_above_deck_m" in schema.model_fields or "items" in schema.model_fields:
            invalid = InvalidInput(with_consistency(list(invalid.fields), values, prefix))
        raise invalid from None


def core_inertia_of(snapshot: Mapping[str, Any]) -> tuple[float, float, float] | None:
    # Snapshots before the inertia was named by axis hold the core's (Ixx, Iyy, Izz).
    legacy = snapshot.get("inertia_kgm2")
    return tuple(legacy) if legacy is not None else core_inertia(snapshot)


def core_cargo(snapshot: dict[str, Any]) -> CoreCargo:
    return core_cargo_of(snapshot)


def core_trailer(snapshot: dict[str, Any]) -> CoreTrailerType:
    # Snapshots from before a figure existed lack it; the core's default is what held then.
    return CoreTrailerType(name=snapshot["name"], **{f: snapshot[f] for f in TRAILER_FIGURE_FIELDS if f in snapshot})
