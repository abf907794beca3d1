"""Cargo records: what is to be carried. A stored cargo is never edited, so every
assessment that names it refers to the same figures."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from rollover_core.errors import InputError
from rollover_core.unit import Cargo as CoreCargo
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from pydantic import ValidationError

from app import limits
from app.db import insert_record
from app.models import Cargo
from app.inertia import INERTIA_FIELDS, core_inertia, inertia_problems
from app.schemas import TOLERANCE_FIELDS, CargoFigures, CargoIn, CargoItemIn
from app.services.actors import Actor
from app.services.audit import record_event
from app.services.errors import FieldProblem, InvalidInput, NotFound
from app.services.physics_inputs import (CARGO_FIGURE_FIELDS, core_cargo_of, input_error_to_invalid, parse_values,
                                         with_consistency)

_SCALAR_FIGURES = tuple(field for field in CARGO_FIGURE_FIELDS if field != "inertia_kgm2")


def _item_values(values: CargoIn) -> list[dict[str, Any]] | None:
    return None if values.items is None else [item.model_dump() for item in values.items]


def validate_cargo(values: Mapping[str, Any] | CargoIn, *, field_prefix: str = "cargo") -> tuple[CargoIn, CoreCargo]:
    """Check cargo values on their own (types, CG inside the box or each item, ...); raise
    InvalidInput.

    Whether the cargo fits a particular deck is checked when it is assessed."""
    parsed = parse_values(CargoIn, values, prefix=field_prefix)
    assert isinstance(parsed, CargoIn)
    halves = inertia_problems(parsed.model_dump())
    if halves:
        raise InvalidInput([FieldProblem(f"{field_prefix}.{name}" if field_prefix else name, reason)
                            for name, reason in halves])
    try:
        core = core_cargo_of(_figures(parsed))
    except InputError as error:
        raise input_error_to_invalid(error, cargo_prefix=field_prefix,
                                     named_inertia=parsed.inertia_kgm2 is None) from None
    return parsed, core


def _figures(values: CargoIn) -> dict[str, Any]:
    items = _item_values(values)
    if items is not None:
        return {"items": items}
    return {**{field: getattr(values, field) for field in _SCALAR_FIGURES}, "inertia_kgm2": values.core_inertia()}


def _record_figures(cargo: Cargo) -> dict[str, Any]:
    if cargo.items:
        return {"items": cargo.items}
    return {**{field: getattr(cargo, field) for field in _SCALAR_FIGURES}, "inertia_kgm2": inertia_of(cargo)}


def to_core(cargo: Cargo) -> CoreCargo:
    return core_cargo_of(_record_figures(cargo))


def stored_to_core(cargo: Cargo) -> CoreCargo:
    """A stored cargo for assessment, checked against today's limits: a record stored
    before they existed is refused with the reason, not assessed."""
    figures = {field: getattr(cargo, field) for field in _SCALAR_FIGURES}
    figures.update(named_inertia(cargo))
    try:
        if cargo.items:
            for item in cargo.items:
                CargoItemIn.model_validate(item)
        else:
            CargoFigures.model_validate(figures)
        return to_core(cargo)
    except ValidationError as error:
        problems = [
            FieldProblem("cargo_id", f"cargo {cargo.id}'s {'.'.join(map(str, item['loc']))}: {item['msg']}")
            for item in error.errors()
        ]
    except InputError as error:
        problems = [FieldProblem("cargo_id", f"cargo {cargo.id}'s {error.field}: {error.reason}")]
    raise InvalidInput(problems)


def named_inertia(cargo: Cargo) -> dict[str, float | None]:
    return {name: getattr(cargo, name) for name in INERTIA_FIELDS}


def inertia_of(cargo: Cargo) -> tuple[float, float, float] | None:
    """The stored inertia in the core's (Ixx, Iyy, Izz); None for a uniform box."""
    return core_inertia(named_inertia(cargo))


def _combined_figures(core: CoreCargo) -> dict[str, Any]:
    """The figures stored beside a cargo's items: their combined mass and centre of gravity
    and the box enclosing them."""
    return {field: getattr(core, field) for field in _SCALAR_FIGURES}


def snapshot(cargo: Cargo | None, values: CargoIn | None = None) -> dict[str, Any]:
    """The cargo values an assessment was made with: a stored record, or unstored values.
    A cargo of items keeps them, beside their combined figures."""
    if cargo is not None:
        return {
            "id": cargo.id,
            "description": cargo.description,
            "booking_ref": cargo.booking_ref,
            **{field: getattr(cargo, field) for field in _SCALAR_FIGURES},
            **named_inertia(cargo),
            "items": cargo.items,
            **{name: getattr(cargo, name) for name in TOLERANCE_FIELDS},
        }
    assert values is not None
    data = values.model_dump()
    items = _item_values(values)
    scalars = (_combined_figures(core_cargo_of({"items": items})) if items is not None
               else {field: data[field] for field in _SCALAR_FIGURES})
    return {
        "id": None,
        "description": data["description"],
        "booking_ref": data["booking_ref"],
        **scalars,
        **values.named_inertia(),
        "items": items,
        **{name: data[name] for name in TOLERANCE_FIELDS},
    }


def new_cargo_record(values: CargoIn, actor: Actor) -> Cargo:
    """A cargo row for already validated values, not yet added to a session."""
    items = _item_values(values)
    scalars = (_combined_figures(core_cargo_of({"items": items})) if items is not None
               else {field: getattr(values, field) for field in _SCALAR_FIGURES})
    return Cargo(
        description=values.description,
        booking_ref=values.booking_ref,
        **scalars,
        **values.named_inertia(),
        items=items,
        **{name: getattr(values, name) for name in TOLERANCE_FIELDS},
        created_by=actor.label,
    )


def with_consistency_of(problems: list[FieldProblem], cargo_values: Any) -> list[FieldProblem]:
    """``problems`` of a row that holds a cargo, and the cargo's cross-field ones beside them."""
    return with_consistency(problems, cargo_values, "cargo")


def create_cargo(
    session: Session,
    *,
    values: Mapping[str, Any] | CargoIn,
    actor: Actor,
    field_prefix: str = "",
) -> Cargo:
    actor.require_role("booking", "Adding cargo")
    parsed, _ = validate_cargo(values, field_prefix=field_prefix)
    cargo = new_cargo_record(parsed, actor)
    insert_record(session, cargo)
    record_event(
        session,
        action="cargo.created",
        entity="cargo",
        entity_id=cargo.id,
        actor=actor,
        details={"booking_ref": cargo.booking_ref},
    )
    return cargo


def get_cargo(session: Session, cargo_id: int) -> Cargo:
    cargo = session.get(Cargo, cargo_id) if limits.is_record_id(cargo_id) else None
    if cargo is None:
        raise NotFound(f"cargo {cargo_id} does not exist")
    return cargo


def list_cargo(
    session: Session, *, booking_ref: str | None = None, limit: int = 50, offset: int = 0
) -> tuple[list[Cargo], int]:
    if booking_ref is not None and limits.has_control_characters(booking_ref):
        raise InvalidInput.one("booking_ref", limits.CONTROL_CHARACTERS_REASON)
    conditions = [] if booking_ref is None else [Cargo.booking_ref == booking_ref]
    total = session.scalar(select(func.count()).select_from(Cargo).where(*conditions))
    items = session.scalars(
        select(Cargo).where(*conditions).order_by(Cargo.id.desc()).limit(limit).offset(offset)
    ).all()
    return list(items), int(total or 0)
