"""Turning stored records into the physics core's inputs, and core errors into field errors."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ValidationError
from rollover_core.errors import InputError
from rollover_core.unit import Cargo as CoreCargo
from rollover_core.unit import TrailerType as CoreTrailerType
from rollover_core.unit import cargo_consistency_problems

from app import limits
from app.services.errors import FieldProblem, InvalidInput, field_path

TRAILER_FIGURE_FIELDS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(CoreTrailerType) if f.name != "name"
)
CARGO_FIGURE_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(CoreCargo))


def _prefixed(prefix: str, field: str) -> str:
    return f"{prefix}.{field}" if prefix else field


def input_error_to_invalid(error: InputError, *, cargo_prefix: str = "cargo", trailer_prefix: str = "trailer_type") -> InvalidInput:
    """Name the request field a core InputError is about (e.g. ``cargo.length_m``)."""
    root = error.field.split(".", 1)[0]
    if root in CARGO_FIGURE_FIELDS:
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
    return [FieldProblem(_prefixed(prefix, problem.field), problem.reason) for problem in cargo_consistency_problems(
        values.get("height_m"), values.get("cg_height_above_deck_m"), values.get("inertia_kgm2"))]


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
        if "cg_height_above_deck_m" in schema.model_fields:
            invalid = InvalidInput(with_consistency(list(invalid.fields), values, prefix))
        raise invalid from None
