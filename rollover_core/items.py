"""Several cargo items on one trailer combined into one cargo (docs/model.md, "Several cargo
items").

Each item is a box standing on the deck, or raised above it (on cribbing, a cradle), with
its centre of gravity inside it (by default its centre) and an inertia about that centre of
gravity: measured by axis where given, else a homogeneous box's. The combined mass, centre
of gravity and inertia about the combined centre of gravity follow from the parallel-axis
theorem. Positions are in the deck's frame: lateral offset from the trailer's centreline
(+ to the right, towards B), distance from the trailer's rear end, height above the deck.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError, checked_number
from .rigid_unit import box_principal_inertia


@dataclass(frozen=True)
class CargoItem:
    """One piece of the cargo.

    Attributes
    ----------
    description : str
        What it is ("yacht", "cradle").
    mass_kg : float
        Mass [kg].
    length_m, width_m, height_m : float
        Box along the trailer, across it and up [m].
    centre_from_rear_m : float
        Centre of the item's footprint from the trailer's rear end [m].
    centre_lateral_offset_m : float
        Centre of the footprint from the trailer's centreline, + to the right [m].
    base_above_deck_m : float
        Height of the item's underside above the deck surface [m]; 0 standing on it.
    cg_height_above_base_m : float or None
        Centre of gravity above the item's underside [m]; None: half its height.
    inertia_roll_kgm2, inertia_pitch_kgm2, inertia_yaw_kgm2 : float or None
        Measured inertia about the item's own centre of gravity, about the longitudinal,
        lateral and vertical axis [kg·m²]; None: the homogeneous box's about that axis.
    """

    description: str
    mass_kg: float
    length_m: float
    width_m: float
    height_m: float
    centre_from_rear_m: float
    centre_lateral_offset_m: float
    base_above_deck_m: float = 0.0
    cg_height_above_base_m: float | None = None
    inertia_roll_kgm2: float | None = None
    inertia_pitch_kgm2: float | None = None
    inertia_yaw_kgm2: float | None = None

    def __post_init__(self):
        if not isinstance(self.description, str):
            raise InputError("description", "must be a text")
        for name in ("mass_kg", "length_m", "width_m", "height_m"):
            object.__setattr__(self, name, checked_number(name, getattr(self, name), minimum=0.0))
        object.__setattr__(self, "centre_from_rear_m", checked_number("centre_from_rear_m", self.centre_from_rear_m))
        object.__setattr__(self, "centre_lateral_offset_m",
                           checked_number("centre_lateral_offset_m", self.centre_lateral_offset_m))
        object.__setattr__(self, "base_above_deck_m",
                           checked_number("base_above_deck_m", self.base_above_deck_m, minimum=0.0, strictly=False))
        if self.cg_height_above_base_m is not None:
            value = checked_number("cg_height_above_base_m", self.cg_height_above_base_m, minimum=0.0, strictly=False)
            object.__setattr__(self, "cg_height_above_base_m", value)
        for name in INERTIA_FIELDS:
            if getattr(self, name) is not None:
                object.__setattr__(self, name, checked_number(name, getattr(self, name), minimum=0.0))
        pitch, roll, yaw = self.principal_inertia()
        problems = item_consistency_problems(self.height_m, self.cg_height_above_base_m, roll, pitch, yaw)
        if problems:
            raise problems[0]

    @property
    def cg_height_above_deck_m(self) -> float:
        """The item's centre of gravity above the deck surface [m]."""
        own = self.height_m / 2.0 if self.cg_height_above_base_m is None else self.cg_height_above_base_m
        return self.base_above_deck_m + own

    @property
    def top_above_deck_m(self) -> float:
        return self.base_above_deck_m + self.height_m

    def principal_inertia(self) -> tuple[float, float, float]:
        """Inertia about the item's centre of gravity about the model axes (Ixx lateral = pitch,
        Iyy longitudinal = roll, Izz vertical = yaw) [kg·m²]: measured where given, else the
        homogeneous box's."""
        box = box_principal_inertia(self.mass_kg, self.width_m, self.length_m, self.height_m)
        measured = (self.inertia_pitch_kgm2, self.inertia_roll_kgm2, self.inertia_yaw_kgm2)
        return tuple(b if m is None else m for b, m in zip(box, measured))


INERTIA_FIELDS = ("inertia_roll_kgm2", "inertia_pitch_kgm2", "inertia_yaw_kgm2")


def item_consistency_problems(height_m, cg_height_above_base_m, roll_kgm2=None, pitch_kgm2=None,
                              yaw_kgm2=None) -> list[InputError]:
    """The rules that tie an item's figures together, each checked where its figures are
    numbers (so that a caller can report them beside other problems): the centre of gravity
    inside the item, and inertias some rigid body has (each at most the sum of the others).
    Heights [m], inertias [kg·m²]; an inertia of None is not checked."""
    def number(value):
        return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)

    problems = []
    if number(height_m) and number(cg_height_above_base_m) and cg_height_above_base_m > height_m:
        problems.append(InputError("cg_height_above_base_m",
                                   "the centre of gravity must lie inside the item, not above its top"))
    values = (roll_kgm2, pitch_kgm2, yaw_kgm2)
    if all(number(v) for v in values):
        for name, value, others in zip(INERTIA_FIELDS, values, ((1, 2), (0, 2), (0, 1))):
            if value > values[others[0]] + values[others[1]]:
                problems.append(InputError(name, "no rigid body has these inertias (each must not exceed the "
                                                 "sum of the others)"))
                break
    return problems


@dataclass(frozen=True)
class CombinedItems:
    """Items combined: mass [kg], centre of gravity in the deck's frame [m], the inertia
    tensor about that centre of gravity in the model axes (x lateral, y longitudinal,
    z vertical) [kg·m²], and the box enclosing them all [m]."""

    mass_kg: float
    cg_lateral_offset_m: float
    cg_from_rear_m: float
    cg_height_above_deck_m: float
    inertia_kgm2: tuple[tuple[float, float, float], ...]
    length_m: float
    width_m: float
    height_m: float


def combine_items(items) -> CombinedItems:
    """Mass, centre of gravity and inertia of several items as one body (docs/model.md).

    m = Σ mᵢ, r = Σ mᵢ rᵢ / m, and about r the inertia
    I = Σ [Iᵢ + mᵢ (|dᵢ|² 1 − dᵢ dᵢᵀ)] with dᵢ = rᵢ − r (the parallel-axis theorem), Iᵢ each
    item's diagonal inertia about its own centre of gravity. Products of inertia appear
    where items lie apart in two directions at once.

    Parameters
    ----------
    items : sequence of CargoItem
        At least one.

    Raises
    ------
    InputError
        ``items`` when there are none or one is not a :class:`CargoItem`.
    """
    items = tuple(items)
    if not items:
        raise InputError("items", "must hold at least one item")
    for index, item in enumerate(items):
        if not isinstance(item, CargoItem):
            raise InputError(f"items[{index}]", "must be a cargo item")
    mass = sum(item.mass_kg for item in items)
    positions = [(item.centre_lateral_offset_m, item.centre_from_rear_m, item.cg_height_above_deck_m)
                 for item in items]
    cg = tuple(sum(item.mass_kg * p[axis] for item, p in zip(items, positions)) / mass for axis in range(3))
    tensor = [[0.0] * 3 for _ in range(3)]
    for item, position in zip(items, positions):
        arm = [p - c for p, c in zip(position, cg)]
        squared = arm[0] * arm[0] + arm[1] * arm[1] + arm[2] * arm[2]
        own = item.principal_inertia()
        for i in range(3):
            for j in range(3):
                tensor[i][j] += ((own[i] + item.mass_kg * squared) if i == j else 0.0) - item.mass_kg * arm[i] * arm[j]
    lateral = [(i.centre_lateral_offset_m - i.width_m / 2.0, i.centre_lateral_offset_m + i.width_m / 2.0) for i in items]
    along = [(i.centre_from_rear_m - i.length_m / 2.0, i.centre_from_rear_m + i.length_m / 2.0) for i in items]
    return CombinedItems(
        mass_kg=mass,
        cg_lateral_offset_m=cg[0],
        cg_from_rear_m=cg[1],
        cg_height_above_deck_m=cg[2],
        inertia_kgm2=tuple(tuple(row) for row in tensor),
        length_m=max(e for _, e in along) - min(s for s, _ in along),
        width_m=max(e for _, e in lateral) - min(s for s, _ in lateral),
        height_m=max(item.top_above_deck_m for item in items),
    )
