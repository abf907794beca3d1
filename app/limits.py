"""The one set of input limits: every figure the service accepts, with its range.

The API schemas (OpenAPI ``minimum``/``maximum``), the service checks and the pages' forms
all read these, so a value the form refuses is refused over the API too. The ranges are
what a rolltrailer and its high-and-heavy cargo can realistically be; they keep a mistyped
figure (a mass in grams, a length in millimetres) from being assessed as if it were real.
Whether figures fit together (the centre of gravity inside the cargo, the cargo on the
deck) is decided afterwards by the physics core.

Values are in the service's SI units; a form may show them in its own unit (tonnes).
"""

from __future__ import annotations

import re
from dataclasses import dataclass


@dataclass(frozen=True)
class Limit:
    """A range of one input [in the field's own unit], inclusive unless ``above_minimum``
    (a wind area of 0 m² is no area)."""

    minimum: float
    maximum: float
    unit: str = ""
    above_minimum: bool = False

    def contains(self, value: float) -> bool:
        above = value > self.minimum if self.above_minimum else value >= self.minimum
        return above and value <= self.maximum

    def words(self) -> str:
        """The range as an error message says it: 'must be at least 0 and at most 10 °'."""
        low = f"above {self.minimum:g}" if self.above_minimum else f"at least {self.minimum:g}"
        return f"must be {low} and at most {self.maximum:g}" + (f" {self.unit}" if self.unit else "")

    def field_bounds(self) -> dict[str, float]:
        """The range as pydantic Field keyword arguments."""
        low = {"gt": self.minimum} if self.above_minimum else {"ge": self.minimum}
        return {**low, "le": self.maximum}

    def described(self, unit: str = "", factor: float = 1.0) -> str:
        """The range as people read it, in a display unit: '0.01–1000 t', '−3 to 3 m'."""
        low, high = _readable(self.minimum / factor), _readable(self.maximum / factor)
        text = f"{low} to {high}" if self.minimum < 0 else f"{low}–{high}"
        if not unit:
            return text
        return f"{text}{unit}" if unit == "°" else f"{text} {unit}"


_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def _readable(value: float) -> str:
    """1000 → '1000', 1e9 → '10⁹', 1.5e7 → '1.5·10⁷', -3 → '−3'."""
    if abs(value) < 1e5:
        return f"{value:g}".replace("-", "−")
    mantissa, exponent = f"{value:e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    power = "10" + str(int(exponent)).translate(_SUPERSCRIPTS)
    return power if mantissa == "1" else f"{mantissa}·{power}"


CARGO = {
    # From a crate on a trailer to the heaviest single lifts rolled on board; above a
    # trailer's SWL the answer is "unsafe" anyway.
    "mass_kg": Limit(10.0, 1_000_000.0),
    # The longest rolltrailers are about 24 m (80 ft), the widest decks about 6 m, and ro-ro
    # decks seldom give more than 8 m of headroom.
    "length_m": Limit(0.05, 30.0),
    "width_m": Limit(0.05, 6.0),
    "height_m": Limit(0.05, 8.0),
    "cg_from_rear_m": Limit(0.0, 30.0, above_minimum=True),
    "cg_lateral_offset_m": Limit(-3.0, 3.0),
    "cg_height_above_deck_m": Limit(0.0, 8.0, above_minimum=True),
    # Each of Ixx, Iyy, Izz; a uniform 1000 t box of 30 × 6 × 8 m has about 8·10⁷ kg·m².
    "inertia_kgm2": Limit(0.0, 1.0e9),
}

# A cargo of several pieces (a yacht on its cradle, a machine with its loose parts): each
# item's figures. Positions are those of the item's footprint centre on the deck.
CARGO_ITEM = {
    "mass_kg": CARGO["mass_kg"],
    "length_m": CARGO["length_m"],
    "width_m": CARGO["width_m"],
    "height_m": CARGO["height_m"],
    "centre_from_rear_m": Limit(0.0, 30.0),
    "centre_lateral_offset_m": Limit(-3.0, 3.0),
    # Cribbing, a cradle, a transport frame: an item's underside above the deck.
    "base_above_deck_m": Limit(0.0, 8.0),
    "cg_height_above_base_m": Limit(0.0, 8.0),
    "inertia_roll_kgm2": CARGO["inertia_kgm2"],
    "inertia_pitch_kgm2": CARGO["inertia_kgm2"],
    "inertia_yaw_kgm2": CARGO["inertia_kgm2"],
}
MIN_CARGO_ITEMS = 1
MAX_CARGO_ITEMS = 20
CARGO_ITEM_DESCRIPTION_LENGTH = 200

# A booking list screened at once: a ship's high-and-heavy list has tens to hundreds of units.
MAX_SCREENING_ROWS = 2000

TRAILER_TYPE = {
    "platform_length_m": Limit(2.0, 30.0),
    "platform_width_m": Limit(1.0, 6.0),
    "deck_height_m": Limit(0.2, 2.0),
    "pivot_track_m": Limit(0.2, 6.0),
    "pivot_height_m": Limit(0.05, 1.5),
    "pivot_from_rear_m": Limit(0.0, 25.0, above_minimum=True),
    "coupling_ahead_of_pivots_m": Limit(0.5, 30.0),
    "coupling_height_above_pivots_m": Limit(-2.0, 3.0),
    "tare_mass_kg": Limit(500.0, 100_000.0),
    "running_gear_set_mass_kg": Limit(0.0, 20_000.0),
    "swl_kg": Limit(1_000.0, 1_000_000.0),
    "axle_oscillation_limit_deg": Limit(0.1, 45.0),
    "tyre_stiffness_n_per_m": Limit(1.0e3, 1.0e10),
    "tyre_damping_ns_per_m": Limit(0.0, 1.0e9),
    # Boats and transformers stand out beyond the deck; a few metres is what a trailer's
    # load diagram allows at most.
    "side_overhang_limit_m": Limit(0.0, 3.0),
    "rear_overhang_limit_m": Limit(0.0, 10.0),
    "front_overhang_limit_m": Limit(0.0, 10.0),
    # Static load per running-gear set or on the coupling, as ground load [kg].
    "running_gear_set_capacity_kg": Limit(100.0, 1_000_000.0),
    "coupling_capacity_kg": Limit(100.0, 1_000_000.0),
}

CONDITIONS = {
    # The physics searches the critical bump height up to 1 m.
    "design_bump_height_m": Limit(0.001, 1.0),
    "safety_margin_deg": Limit(0.0, 45.0),
}

# Operating conditions, CG tolerances and a site's route, in the API's units (degrees and
# km/h at the edge): heel, turn and wind are magnitudes; slope is signed.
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


# Texts: lengths in characters.
CARGO_DESCRIPTION_LENGTH = 2000
BOOKING_REF_LENGTH = 64
TRAILER_NAME_LENGTH = 200
DATA_SOURCE_LENGTH = 2000
DECISION_COMMENT_LENGTH = 4000

# Record ids are the databases' 32-bit INTEGER keys: a larger number names no record.
MAX_RECORD_ID = 2**31 - 1


def is_record_id(value: int) -> bool:
    """Whether a number can name a stored record at all (larger ones are simply unknown)."""
    return 1 <= value <= MAX_RECORD_ID


# The page and offset of a list: far beyond any list, and still a small integer to SQL.
MAX_OFFSET = 2**31 - 1

# Largest request body on any route [bytes]: an assessment is about 1 kB.
DEFAULT_MAX_BODY_BYTES = 1024 * 1024

# Control characters other than tab and line breaks, and lone surrogates: no person types
# them, PostgreSQL cannot store NUL in text, and a surrogate is not encodable.
_FORBIDDEN_CHARACTERS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\ud800-\udfff]")
CONTROL_CHARACTERS_REASON = "must not contain control characters (such as NUL)"


def has_control_characters(text: str) -> bool:
    return _FORBIDDEN_CHARACTERS.search(text) is not None
