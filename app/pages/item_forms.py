"""The cargo's items on the new-assessment form: one fieldset per item, with its own limits
(``app.limits.CARGO_ITEM``, as the API), and the edits a planner makes to the list.

The form works without JavaScript: adding, removing and moving an item are submit buttons
(``action`` = ``add_item``, ``remove_item_2``, ``move_up_2``, ``move_down_2``, numbered from
1 as the page shows them) whose post comes back as the same form with the list edited and
every value kept; nothing is stored. The page's script sends the same actions to the live
preview and puts the returned list in place. Item ``n``'s fields are named ``item{n}_…``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from app import limits
from app.pages.forms import NumberField, ParsedForm, TextField, parse
from app.services.physics_inputs import cargo_consistency

BOX, ITEMS = "box", "items"
_ITEM = limits.CARGO_ITEM

ITEM_TEXT_FIELDS = (
    TextField("description", "Description", "What this piece is, e.g. 'yacht' or 'cradle'.",
              limits.CARGO_ITEM_DESCRIPTION_LENGTH, required=True),
)
ITEM_NUMBER_FIELDS = (
    NumberField("mass_t", "Mass", "t", "This item's mass.", _ITEM["mass_kg"], step="0.1", target="mass_kg",
                factor=1000.0),
    NumberField("length_m", "Length", "m", "Along the trailer.", _ITEM["length_m"], step="0.01"),
    NumberField("width_m", "Width", "m", "Across the trailer.", _ITEM["width_m"], step="0.01"),
    NumberField("height_m", "Height", "m", "Of the item itself, from its underside to its top.", _ITEM["height_m"],
                step="0.01"),
    NumberField("centre_from_rear_m", "Centre from rear end", "m",
                "Centre of the item's footprint, forward from the trailer's rear end.", _ITEM["centre_from_rear_m"],
                step="0.01"),
    NumberField("centre_lateral_offset_m", "Centre lateral offset", "m",
                "Centre of the item's footprint from the centreline, + to the right looking forward.",
                _ITEM["centre_lateral_offset_m"], step="0.01"),
    NumberField("base_above_deck_m", "Base above deck", "m",
                "Its underside above the deck, e.g. on cribbing or a cradle. Empty: 0, standing on the deck.",
                _ITEM["base_above_deck_m"], step="0.01", required=False),
    NumberField("cg_height_above_base_m", "CG height above its base", "m",
                "Centre of gravity above the item's underside. Empty: half its height.",
                _ITEM["cg_height_above_base_m"], step="0.01", required=False),
)
ITEM_INERTIA_FIELDS = (
    NumberField("inertia_roll_kgm2", "Roll (about the longitudinal axis)", "kg·m²",
                "About the axis along the trailer through the item's CG. Empty: a uniform box's.",
                _ITEM["inertia_roll_kgm2"], required=False),
    NumberField("inertia_pitch_kgm2", "Pitch (about the lateral axis)", "kg·m²",
                "About the axis across the trailer through the item's CG. Empty: a uniform box's.",
                _ITEM["inertia_pitch_kgm2"], required=False),
    NumberField("inertia_yaw_kgm2", "Yaw (about the vertical axis)", "kg·m²",
                "About the vertical axis through the item's CG. Empty: a uniform box's.",
                _ITEM["inertia_yaw_kgm2"], required=False),
)
ITEM_FIELDS = ITEM_TEXT_FIELDS + ITEM_NUMBER_FIELDS + ITEM_INERTIA_FIELDS
# The API's item field → the form's.
_SERVICE_TO_ITEM = {getattr(spec, "service_name", spec.name): spec.name for spec in ITEM_FIELDS}

_ACTION = re.compile(r"(remove_item|move_up|move_down)_(\d{1,2})")
_SERVICE_ITEM_FIELD = re.compile(r"(?:cargo\.)?items\[(\d+)\](?:\.(\w+))?")


def field_name(number: int, name: str) -> str:
    """Item ``number``'s (from 1) form field ``name``: ``item2_mass_t``."""
    return f"item{number}_{name}"


@dataclass(frozen=True)
class ItemFieldset:
    """One item's fields as the page draws them, each named for its item."""

    number: int
    text_fields: tuple[TextField, ...]
    number_fields: tuple[NumberField, ...]
    inertia_fields: tuple[NumberField, ...]

    @property
    def all_fields(self):
        return self.text_fields + self.number_fields + self.inertia_fields


def fieldset(number: int) -> ItemFieldset:
    def named(specs):
        return tuple(replace(spec, name=field_name(number, spec.name),
                             **({"target": spec.service_name} if isinstance(spec, NumberField) else {}))
                     for spec in specs)

    return ItemFieldset(number, named(ITEM_TEXT_FIELDS), named(ITEM_NUMBER_FIELDS), named(ITEM_INERTIA_FIELDS))


FIELDSETS = tuple(fieldset(number) for number in range(1, limits.MAX_CARGO_ITEMS + 1))


def _text(form: Mapping[str, Any], name: str) -> str:
    value = form.get(name, "")
    return value if isinstance(value, str) else ""


def shape_of(form: Mapping[str, Any]) -> str:
    """One box (the default) or several items."""
    return ITEMS if _text(form, "cargo_shape") == ITEMS else BOX


def count_of(form: Mapping[str, Any]) -> int:
    """How many items the form holds: 1 to the API's most."""
    text = _text(form, "item_count").strip()
    count = int(text) if text.isascii() and text.isdigit() and len(text) <= 3 else limits.MIN_CARGO_ITEMS
    return min(max(count, limits.MIN_CARGO_ITEMS), limits.MAX_CARGO_ITEMS)


def _item_texts(form: Mapping[str, Any], number: int) -> dict[str, str]:
    return {spec.name: _text(form, field_name(number, spec.name)) for spec in ITEM_FIELDS}


def is_item_action(action: str) -> bool:
    return action == "add_item" or _ACTION.fullmatch(action) is not None


def edited(form: Mapping[str, Any]) -> tuple[dict[str, Any], int | None]:
    """The form with the item edit its ``action`` asks for applied, and the number of the item
    to bring into view (None when the action is no item edit). An edit that cannot be made
    (removing the last item, moving the first up, a 21st item) leaves the list as it is."""
    values = {key: form.get(key) for key in form}
    action = _text(form, "action")
    if not is_item_action(action):
        return values, None
    count = count_of(form)
    items = [_item_texts(form, number) for number in range(1, count + 1)]
    focus = None
    if action == "add_item":
        if count < limits.MAX_CARGO_ITEMS:
            items.append({spec.name: "" for spec in ITEM_FIELDS})
        focus = len(items)
    else:
        verb, number_text = _ACTION.fullmatch(action).groups()
        index = int(number_text) - 1
        if 0 <= index < len(items):
            if verb == "remove_item" and len(items) > limits.MIN_CARGO_ITEMS:
                items.pop(index)
                focus = min(index + 1, len(items))
            elif verb == "move_up" and index > 0:
                items[index - 1], items[index] = items[index], items[index - 1]
                focus = index
            elif verb == "move_down" and index < len(items) - 1:
                items[index + 1], items[index] = items[index], items[index + 1]
                focus = index + 2
            else:
                focus = index + 1
    values = {key: value for key, value in values.items() if not re.fullmatch(r"item\d+_\w+", key)}
    for number, item in enumerate(items, start=1):
        values.update({field_name(number, name): text for name, text in item.items()})
    values["item_count"] = str(len(items))
    values["cargo_shape"] = ITEMS
    return values, focus or 1


def parse_items(form: Mapping[str, Any], parsed: ParsedForm) -> None:
    """The items' values into ``parsed.values["items"]`` (as the API takes them), their raw
    text kept and their messages beside the item's field; the raw text only, for a one-box
    cargo, so that switching back and forth loses nothing."""
    count = count_of(form)
    parsed.raw["item_count"] = str(count)
    parsed.raw["cargo_shape"] = shape_of(form)
    if shape_of(form) != ITEMS:
        for number in range(1, count + 1):
            parsed.raw.update({spec.name: _text(form, spec.name) for spec in FIELDSETS[number - 1].all_fields})
        return
    items = []
    for number in range(1, count + 1):
        own = ParsedForm()
        parse(FIELDSETS[number - 1].all_fields, form, own)
        parsed.raw.update(own.raw)
        parsed.errors.update(own.errors)
        # An empty optional figure is left out: the API's default (0, half the height, a box's).
        items.append({_service_name(spec): own.values[_parsed_key(spec)]
                      for spec in FIELDSETS[number - 1].all_fields if own.values.get(_parsed_key(spec)) is not None})
    parsed.values["items"] = items
    # The figures' own problems and those between them, all at once.
    for problem in cargo_consistency({"items": items}, prefix=""):
        parsed.errors.setdefault(form_field_for(problem.field) or "__all__", _sentence(problem.reason))


def _parsed_key(spec) -> str:
    """Where :func:`app.pages.forms.parse` puts a field's value."""
    return spec.service_name if isinstance(spec, NumberField) else spec.name


def _service_name(spec) -> str:
    """The API's name of an item field (``mass_kg``; ``description``)."""
    if isinstance(spec, NumberField):
        return spec.service_name
    return spec.name.split("_", 1)[1]


def _sentence(reason: str) -> str:
    message = reason[:1].upper() + reason[1:]
    return message if message.endswith(".") else message + "."


def form_field_for(service_field: str) -> str | None:
    """The form field an item's service error is about (``cargo.items[1].mass_kg`` →
    ``item2_mass_t``), the item's description for the item as a whole; None for any other."""
    match = _SERVICE_ITEM_FIELD.fullmatch(service_field)
    if match is None:
        return None
    number = int(match.group(1)) + 1
    if not 1 <= number <= limits.MAX_CARGO_ITEMS:
        return "__all__"
    name = _SERVICE_TO_ITEM.get((match.group(2) or "description").split(".", 1)[0], "description")
    return field_name(number, name)


def field_labels(count: int) -> dict[str, str]:
    """Each item field's label as the result panel names it: "Item 2 mass"."""
    def lowered(label: str) -> str:
        return label if label[1:2].isupper() else label[:1].lower() + label[1:]

    return {field_name(number, spec.name): f"Item {number} {lowered(spec.label)}"
            for number in range(1, count + 1) for spec in ITEM_FIELDS}


FIELD_LABELS = field_labels(limits.MAX_CARGO_ITEMS)


def inertia_open(raw: Mapping[str, str], number: int) -> bool:
    return any(raw.get(field_name(number, spec.name)) for spec in ITEM_INERTIA_FIELDS)
