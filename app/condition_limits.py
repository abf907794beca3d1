"""The input limits of operating conditions, CG tolerances and site routes, in one place.

The API schema, the service and the pages' form all read them from here. Units are those
of the field names (the API's units, degrees and km/h at the edge)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Limit:
    minimum: float
    maximum: float
    unit: str
    # True when the minimum itself is not allowed (a wind area of 0 m² is no area).
    above_minimum: bool = False

    def words(self) -> str:
        low = f"above {self.minimum:g}" if self.above_minimum else f"at least {self.minimum:g}"
        return f"must be {low} and at most {self.maximum:g}" + (f" {self.unit}" if self.unit else "")

    def allows(self, value: float) -> bool:
        above = value > self.minimum if self.above_minimum else value >= self.minimum
        return above and value <= self.maximum


CONDITION_LIMITS: dict[str, Limit] = {
    "heel_deg": Limit(0.0, 10.0, "°"),
    "slope_deg": Limit(-15.0, 15.0, "°"),
    "turn_radius_m": Limit(5.0, 1000.0, "m"),
    "towing_speed_kmh": Limit(0.0, 30.0, "km/h"),
    "wind_speed_ms": Limit(0.0, 40.0, "m/s"),
    "wind_drag_coefficient": Limit(0.5, 2.5, ""),
    "wind_area_m2": Limit(0.0, 500.0, "m²", above_minimum=True),
    "wind_centre_height_above_deck_m": Limit(0.0, 20.0, "m"),
}

TOLERANCE_LIMITS: dict[str, Limit] = {
    "tol_cg_height_m": Limit(0.0, 1.0, "m"),
    "tol_cg_lateral_m": Limit(0.0, 0.5, "m"),
    "tol_cg_along_m": Limit(0.0, 2.0, "m"),
    "tol_mass_fraction": Limit(0.0, 0.2, ""),
}

ROUTE_LIMITS: dict[str, Limit] = {
    "position_m": Limit(0.0, 500.0, "m"),
    "height_change_m": Limit(-0.5, 0.5, "m"),
}
MAX_ROUTE_CHANGES = 20

# The design bump and required margin of a site (and of a request's overrides).
SITE_LIMITS: dict[str, Limit] = {
    "design_bump_height_m": Limit(0.0, 1.0, "m", above_minimum=True),
    "safety_margin_deg": Limit(0.0, 45.0, "°"),
}


def field_bounds(limit: Limit) -> dict[str, float]:
    """The limit as pydantic Field keyword arguments."""
    low = {"gt": limit.minimum} if limit.above_minimum else {"ge": limit.minimum}
    return {**low, "le": limit.maximum}
