"""Operating conditions: heel, slope, turning and wind as one effective field.

The thesis assumes level, still ground. On a ramp or a ship's deck the unit stands sloped
and heeled, it turns, and wind pushes on a high cargo. Each acts quasi-statically, so all
of them enter the models as one effective field f, the force per unit mass the unit feels
in its own frame (x right, y forward, z normal to the ground plane):

    f = g (sin β, −sin α cos β, −cos α cos β) + (a_lat + a_wind) (1, 0, 0)

with β the heel or cross-fall (+: the right side, B, lower), α the longitudinal slope
(+: front, C, higher), a_lat = v²/R the steady lateral acceleration of a turn and a_wind
the wind's equivalent acceleration, both positive toward the right. The bump stays
geometric (the ground drops along its own normal); heights in the energy book and the
tilt are measured along ê = −f/|f| (see :mod:`rollover_core.bump`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from .errors import InputError, checked_number
from .rigid_unit import GRAVITY

AIR_DENSITY_KG_PER_M3 = 1.225
"""Air at 15 °C and sea level [kg/m³]."""
FLAT_SIDED_DRAG_COEFFICIENT = 1.2
"""Drag coefficient of a flat-sided cargo broadside to the wind [-]."""
MAX_ANGLE_RAD = math.radians(30.0)
"""Largest heel or slope the quasi-static field is meant for [rad]; ro-ro ramps stay under 7°."""
MAX_LATERAL_ACCEL_M_PER_S2 = GRAVITY
"""Largest lateral acceleration accepted [m/s²]; a loaded rolltrailer tips long before 1 g."""



class Field(NamedTuple):
    """The effective field f in the unit's frame [m/s²]: x right (toward B), y forward, z
    normal to the ground plane. A tuple of three floats, so every model takes it as such.

    An assessment passes the field pushing toward the side assessed; the unit and its
    mirror see the same one, since heel, turn and wind are magnitudes."""

    x: float
    y: float
    z: float

    @property
    def is_level(self) -> bool:
        """Whether it is gravity alone, :data:`LEVEL_FIELD`."""
        return self == LEVEL_FIELD

    def mirrored(self) -> "Field":
        """The field seen by the unit mirrored about its centreline (the bump under A)."""
        return Field(-self.x, self.y, self.z)


LEVEL_FIELD = Field(0.0, 0.0, -GRAVITY)
"""Level, still ground: gravity alone [m/s²]."""


def level_as_none(field):
    """None for a field that is :data:`LEVEL_FIELD` (or None), else the field as given: the
    models take level, still ground on their own shorter path."""
    if field is None or (isinstance(field, tuple) and field == LEVEL_FIELD):
        return None
    return field


def _angle(name: str, value: float) -> float:
    value = checked_number(name, value)
    if abs(value) > MAX_ANGLE_RAD:
        raise InputError(name, f"must be within ±{math.degrees(MAX_ANGLE_RAD):.0f}°")
    return value


def effective_field(heel_rad: float = 0.0, slope_rad: float = 0.0,
                    lateral_accel_m_per_s2: float = 0.0) -> Field:
    """The effective field f in the unit's frame [m/s²].

    Parameters
    ----------
    heel_rad : float
        Heel or cross-fall β [rad], positive when the right side (B) is lower.
    slope_rad : float
        Longitudinal slope α [rad], positive when the front (C) is higher.
    lateral_accel_m_per_s2 : float
        Steady lateral acceleration toward the right, turn and wind together [m/s²].

    Returns
    -------
    Field : (f_x, f_y, f_z) [m/s²]; exactly :data:`LEVEL_FIELD` when all are 0.
    """
    beta = _angle("heel_rad", heel_rad)
    alpha = _angle("slope_rad", slope_rad)
    lateral = checked_number("lateral_accel_m_per_s2", lateral_accel_m_per_s2)
    if abs(lateral) > MAX_LATERAL_ACCEL_M_PER_S2:
        raise InputError("lateral_accel_m_per_s2", "must be within ±1 g")
    if beta == 0.0 and alpha == 0.0 and lateral == 0.0:
        return LEVEL_FIELD
    return Field(*(float(c) for c in effective_field_arrays(beta, alpha, lateral)))


def effective_field_arrays(heel_rad, slope_rad, lateral_accel_m_per_s2):
    """:func:`effective_field` for arrays that broadcast together, shape (3, ...) [m/s²]."""
    beta, alpha, lateral = (np.asarray(v, dtype=float) for v in (heel_rad, slope_rad, lateral_accel_m_per_s2))
    shape = np.broadcast_shapes(beta.shape, alpha.shape, lateral.shape)
    for name, value in (("heel_rad", beta), ("slope_rad", alpha)):
        if not (np.abs(value) <= MAX_ANGLE_RAD).all():
            raise InputError(name, f"must be finite and within ±{math.degrees(MAX_ANGLE_RAD):.0f}°")
    if not (np.abs(lateral) <= MAX_LATERAL_ACCEL_M_PER_S2).all():
        raise InputError("lateral_accel_m_per_s2", "must be finite and within ±1 g")
    cos_beta = np.cos(beta)
    field = np.empty((3,) + shape)
    field[0] = GRAVITY * np.sin(beta) + lateral
    field[1] = -GRAVITY * np.sin(alpha) * cos_beta
    field[2] = -GRAVITY * np.cos(alpha) * cos_beta
    return field


def mirrored_field(field: tuple[float, float, float]) -> tuple[float, float, float]:
    """The field seen by the unit mirrored about its centreline (the bump under A) [m/s²]."""
    return (-field[0], field[1], field[2])


def turn_lateral_acceleration(towing_speed_m_per_s: float, turn_radius_m: float | None) -> float:
    """a_lat = v²/R of a steady turn [m/s²]; 0 when driving straight (``turn_radius_m`` None).

    Parameters
    ----------
    towing_speed_m_per_s : float
        Towing speed v [m/s], at least 0.
    turn_radius_m : float or None
        Turn radius R of the unit's path [m], greater than 0; None for straight ahead.
    """
    speed = checked_number("towing_speed_m_per_s", towing_speed_m_per_s, minimum=0.0, strictly=False)
    if turn_radius_m is None:
        return 0.0
    radius = checked_number("turn_radius_m", turn_radius_m, minimum=0.0)
    return speed * speed / radius


def wind_force_n(wind_speed_m_per_s: float, area_m2: float,
                 drag_coefficient: float = FLAT_SIDED_DRAG_COEFFICIENT) -> float:
    """Wind force on the cargo's side, F_w = ½ ρ v_w² C_d A [N]."""
    speed = checked_number("wind_speed_m_per_s", wind_speed_m_per_s, minimum=0.0, strictly=False)
    area = checked_number("wind_area_m2", area_m2, minimum=0.0)
    drag = checked_number("wind_drag_coefficient", drag_coefficient, minimum=0.0)
    return 0.5 * AIR_DENSITY_KG_PER_M3 * speed * speed * drag * area


def wind_acceleration(wind_speed_m_per_s: float, area_m2: float, centre_of_pressure_height_m: float,
                      cg_height_m: float, mass_kg: float,
                      drag_coefficient: float = FLAT_SIDED_DRAG_COEFFICIENT) -> float:
    """The wind as an equivalent lateral acceleration of G, a_wind = F_w h_P / (m h_G) [m/s²].

    It has the same overturning moment about the pivot line as the wind force.

    Parameters
    ----------
    wind_speed_m_per_s : float
        Wind speed across the unit [m/s].
    area_m2 : float
        Side area the wind acts on [m²].
    centre_of_pressure_height_m : float
        Height of the wind's centre of pressure above the pivots, h_P [m].
    cg_height_m : float
        Height of the unit's centre of gravity (platform + cargo) above the pivots, h_G [m].
    mass_kg : float
        Mass of platform + cargo, m [kg].
    drag_coefficient : float
        C_d [-]; 1.2 for a flat-sided cargo.
    """
    force = wind_force_n(wind_speed_m_per_s, area_m2, drag_coefficient)
    lever = checked_number("wind_centre_height_m", centre_of_pressure_height_m)
    height = checked_number("cg_height_m", cg_height_m, minimum=0.0)
    mass = checked_number("mass_kg", mass_kg, minimum=0.0)
    return force * lever / (mass * height)


@dataclass(frozen=True)
class Conditions:
    """The operating conditions of an assessment.

    Heel, the turn and the wind are magnitudes: a planner cannot know which way a ship
    will heel or a gust will blow, so each side is assessed with them pushing toward that
    side, and the worse side decides. The slope is signed.

    Attributes
    ----------
    heel_rad : float
        Heel or cross-fall, at least 0 [rad].
    slope_rad : float
        Longitudinal slope, positive when the front is higher [rad].
    turn_radius_m : float or None
        Radius of the turn the unit is towed through [m]; None for straight ahead.
    towing_speed_m_per_s : float
        Towing speed [m/s].
    wind_speed_m_per_s : float
        Wind speed across the unit [m/s].
    wind_drag_coefficient : float
        C_d of the cargo's side [-].
    wind_area_m2 : float or None
        Side area the wind acts on [m²]; None for the cargo's length × height.
    wind_centre_height_above_deck_m : float or None
        Height of the centre of pressure above the deck [m]; None for the cargo's
        mid-height.
    """

    heel_rad: float = 0.0
    slope_rad: float = 0.0
    turn_radius_m: float | None = None
    towing_speed_m_per_s: float = 0.0
    wind_speed_m_per_s: float = 0.0
    wind_drag_coefficient: float = FLAT_SIDED_DRAG_COEFFICIENT
    wind_area_m2: float | None = None
    wind_centre_height_above_deck_m: float | None = None

    def __post_init__(self):
        heel = _angle("heel_rad", self.heel_rad)
        if heel < 0.0:
            raise InputError("heel_rad", "is a magnitude: at least 0 (each side is assessed heeled toward it)")
        _angle("slope_rad", self.slope_rad)
        if self.turn_radius_m is not None:
            checked_number("turn_radius_m", self.turn_radius_m, minimum=0.0)
        checked_number("towing_speed_m_per_s", self.towing_speed_m_per_s, minimum=0.0, strictly=False)
        checked_number("wind_speed_m_per_s", self.wind_speed_m_per_s, minimum=0.0, strictly=False)
        checked_number("wind_drag_coefficient", self.wind_drag_coefficient, minimum=0.0)
        if self.wind_area_m2 is not None:
            checked_number("wind_area_m2", self.wind_area_m2, minimum=0.0)
        if self.wind_centre_height_above_deck_m is not None:
            checked_number("wind_centre_height_above_deck_m", self.wind_centre_height_above_deck_m,
                           minimum=0.0, strictly=False)

    def replaced(self, **changes) -> "Conditions":
        """A copy with some figures changed (checked again)."""
        return replace(self, **changes)


LEVEL = Conditions()
"""Level, still ground, straight ahead: the thesis' case."""


@dataclass(frozen=True)
class ResolvedConditions:
    """Conditions turned into accelerations for one unit. Angles [rad], accelerations [m/s²].

    ``field_toward_b`` is the effective field with heel, turn and wind pushing toward the
    right (B): the field of the bump under B, and of the bump under A in the mirrored unit.
    """

    heel_rad: float
    slope_rad: float
    lateral_accel_m_per_s2: float
    wind_accel_m_per_s2: float
    wind_area_m2: float
    wind_centre_height_above_deck_m: float
    wind_drag_coefficient: float

    @property
    def field_toward_b(self) -> Field:
        return effective_field(self.heel_rad, self.slope_rad,
                               self.lateral_accel_m_per_s2 + self.wind_accel_m_per_s2)

    @property
    def is_level(self) -> bool:
        return self.field_toward_b == LEVEL_FIELD

    @property
    def effective_vertical(self) -> tuple[float, float, float]:
        """ê = −f/|f|, the effective vertical in the unit's frame with the conditions pushing
        toward B: the direction heights and the tilt are measured along [-]."""
        fx, fy, fz = self.field_toward_b
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        return (-fx / norm, -fy / norm, -fz / norm)

    @property
    def lateral_accel_g(self) -> float:
        return self.lateral_accel_m_per_s2 / GRAVITY

    @property
    def wind_accel_g(self) -> float:
        return self.wind_accel_m_per_s2 / GRAVITY


def resolve(conditions: Conditions, *, mass_kg: float, cg_height_above_pivots_m: float,
            deck_height_above_pivots_m: float, cargo_length_m: float, cargo_height_m: float) -> ResolvedConditions:
    """The accelerations of ``conditions`` for one unit.

    Parameters
    ----------
    mass_kg : float
        Mass of platform + cargo [kg].
    cg_height_above_pivots_m : float
        Height of their centre of gravity above the pivots [m].
    deck_height_above_pivots_m : float
        Deck surface above the pivots [m].
    cargo_length_m, cargo_height_m : float
        The cargo box, for the default wind area and centre of pressure [m].
    """
    area = conditions.wind_area_m2 if conditions.wind_area_m2 is not None else cargo_length_m * cargo_height_m
    centre = (conditions.wind_centre_height_above_deck_m if conditions.wind_centre_height_above_deck_m is not None
              else cargo_height_m / 2.0)
    wind = 0.0
    if conditions.wind_speed_m_per_s > 0.0:
        wind = wind_acceleration(conditions.wind_speed_m_per_s, area, deck_height_above_pivots_m + centre,
                                 cg_height_above_pivots_m, mass_kg, conditions.wind_drag_coefficient)
    return ResolvedConditions(
        heel_rad=conditions.heel_rad,
        slope_rad=conditions.slope_rad,
        lateral_accel_m_per_s2=turn_lateral_acceleration(conditions.towing_speed_m_per_s, conditions.turn_radius_m),
        wind_accel_m_per_s2=wind,
        wind_area_m2=area,
        wind_centre_height_above_deck_m=centre,
        wind_drag_coefficient=conditions.wind_drag_coefficient,
    )


def resolved_for(conditions: Conditions, trailer, cargo, unit) -> ResolvedConditions:
    """:func:`resolve` for a trailer type carrying a cargo, assembled as ``unit``
    (:func:`rollover_core.unit.assemble_unit`)."""
    return resolve(conditions, mass_kg=unit.mass_G_kg, cg_height_above_pivots_m=unit.r_G_m[2],
                   deck_height_above_pivots_m=trailer.deck_height_m - trailer.pivot_height_m,
                   cargo_length_m=cargo.length_m, cargo_height_m=cargo.height_m)
