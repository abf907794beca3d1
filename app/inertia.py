"""The cargo's measured inertia by axis name, and the physics core's order of its axes.

A planner's papers say roll, pitch and yaw; the core takes (Ixx, Iyy, Izz) in its model
frame, x lateral, y longitudinal, z vertical: Ixx is the pitch inertia and Iyy the roll
inertia. This is the one place that maps the one onto the other.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

INERTIA_FIELDS = ("inertia_roll_kgm2", "inertia_pitch_kgm2", "inertia_yaw_kgm2")
# The deprecated tuple and the physics core order the axes x (lateral), y (longitudinal), z.
LEGACY_INERTIA_ORDER = ("inertia_pitch_kgm2", "inertia_roll_kgm2", "inertia_yaw_kgm2")
CORE_INERTIA_AXES = dict(zip(("Ixx", "Iyy", "Izz"), LEGACY_INERTIA_ORDER))
"""The core's inertia axis names (as in its errors, ``inertia_kgm2.Iyy``) → the named field."""


def core_inertia(named: Mapping[str, float | None]) -> tuple[float, float, float] | None:
    """Roll, pitch and yaw by name → the core's (Ixx, Iyy, Izz); None unless all three are given."""
    values = tuple(named.get(name) for name in LEGACY_INERTIA_ORDER)
    if any(value is None for value in values):
        return None
    return values  # type: ignore[return-value]


def inertia_problems(values: Any) -> list[tuple[str, str]]:
    """(field, reason) for an inertia given by halves: both forms at once, or some of the
    three named values without the others."""
    if not isinstance(values, Mapping):
        return []
    given = [name for name in INERTIA_FIELDS if values.get(name) is not None]
    if values.get("inertia_kgm2") is not None and given:
        return [("inertia_kgm2", "give the inertia either by axis (inertia_roll_kgm2, inertia_pitch_kgm2, "
                                 "inertia_yaw_kgm2) or as the deprecated inertia_kgm2, not both")]
    if given and len(given) < len(INERTIA_FIELDS):
        return [(name, "give roll, pitch and yaw inertias together, or none for a uniform box")
                for name in INERTIA_FIELDS if name not in given]
    return []
