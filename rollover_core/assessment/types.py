"""The assessment's inputs and its verdict: frozen, typed values, and their JSON.

Inputs: :class:`Criteria` (how strictly a unit is judged) and :class:`Site` (where: the
operating conditions, the CG tolerances and the route). Output: one :class:`Verdict`
holding everything any view shows, the data of its pictures included, so that a stored
verdict is drawn again without running the physics.

Every part is a frozen dataclass of numbers, words, enums and tuples: no mappings and no
untyped values. :func:`dump_verdict` and :func:`load_verdict` turn a verdict into plain
JSON values and back (pydantic's ``TypeAdapter`` over these dataclasses, which also gives
their JSON schema); the JSON holds no NaN or infinity.

Units are SI, angles in degrees where a name ends in ``_deg``. The angles ϕ0, ϕ1 and ϕ2 are
the thesis' tilt: the angle between the plane through the tipping axis and G and the
effective vertical, measured so that the unit tips at 90° (docs/model.md, eq. 22–26).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, is_dataclass
from enum import StrEnum
from functools import cache

import orjson

from ..bump import DEFAULT_FORMULATION, Formulation, check_formulation
from ..conditions import LEVEL, Conditions
from ..critical import MAX_BUMP_HEIGHT_M
from ..errors import InputError, checked_number
from ..simulation.towing import LevelChange, Route
from ..uncertainty import DEFAULT_SAMPLES, DEFAULT_SEED, Tolerances
from ..unit import Overhang

__all__ = [
    "AssessedConditions", "Bound", "Box", "Category", "CgOffsets", "Contact", "ContactBody", "Criteria", "Detail",
    "Envelope", "EnvelopeLimit", "EnvelopeScan", "Formulation", "Geometry", "GroundContacts", "Histogram",
    "LoadCheck", "LoadChecks", "Nominal", "Pictures", "Rule", "Side", "SideResult", "Sides", "Site",
    "SimulatedCurve", "Statics", "Support", "TiltCurve", "Towing", "Uncertainty", "Verdict", "WorseSide",
    "WorstCase", "dump_verdict", "load_verdict",
]

MODEL = "3d-analytic"


# --- Enums ----------------------------------------------------------------------------


class Category(StrEnum):
    """What the approver reads first: safe, critical (an approver decides) or unsafe."""

    SAFE = "safe"
    CRITICAL = "critical"
    UNSAFE = "unsafe"

    @property
    def rank(self) -> int:
        """0 safe, 1 critical, 2 unsafe: a higher rank is worse."""
        return _RANKS[self]


_RANKS = {Category.SAFE: 0, Category.CRITICAL: 1, Category.UNSAFE: 2}


class Rule(StrEnum):
    """The rule that decided the category (docs/design.md), in the order they are tried."""

    OVER_SWL = "over_swl"
    UNSTABLE_AT_REST = "unstable_at_rest"
    RUNNING_GEAR_OVER_CAPACITY = "running_gear_over_capacity"
    COUPLING_OVER_CAPACITY = "coupling_over_capacity"
    ROLLOVER_AT_DESIGN_BUMP = "rollover_at_design_bump"
    ROLLOVER_ON_ROUTE = "rollover_on_route"
    GROUND_CONTACT = "ground_contact"
    TILT_MARGIN_BELOW_SAFETY_MARGIN = "tilt_margin_below_safety_margin"
    TILT_MARGIN_BELOW_SAFETY_MARGIN_ON_ROUTE = "tilt_margin_below_safety_margin_on_route"
    WITHIN_MARGINS = "within_margins"


class Side(StrEnum):
    """Where the ground drops: "left" under the running gear A, "right" under B."""

    LEFT = "left"
    RIGHT = "right"


class WorseSide(StrEnum):
    """The side that decides; "either" when both give the same result (a symmetric unit)."""

    LEFT = "left"
    RIGHT = "right"
    EITHER = "either"


class Support(StrEnum):
    """What carries the unit's static load: the running-gear sets A and B, the coupling C."""

    RUNNING_GEAR_A = "running_gear_a"
    RUNNING_GEAR_B = "running_gear_b"
    COUPLING = "coupling"


class ContactBody(StrEnum):
    """Whose outer edge reaches the ground first: the cargo's or the platform's."""

    CARGO = "cargo"
    PLATFORM = "platform"


class Detail(StrEnum):
    """How much of the pictures' data :func:`assess` computes: none (a screening, a list of
    options), the analytic curves and the geometry (some milliseconds), or those and the
    multibody simulation's curve too (16 runs, some 125 ms)."""

    VERDICT = "verdict"
    PICTURES = "pictures"
    SIMULATED = "simulated"


class Bound(StrEnum):
    """What ends an envelope value: the safe limit, or the end of the range searched."""

    SAFE_LIMIT = "safe_limit"
    RANGE = "range"


# --- Inputs -----------------------------------------------------------------------------


def check_safety_margin(safety_margin_deg: float) -> float:
    """The required tilt margin itself, if it is at least 0° and below 90° [°]."""
    value = checked_number("safety_margin_deg", safety_margin_deg, minimum=0.0, strictly=False)
    if value >= 90.0:
        raise InputError("safety_margin_deg", "must be less than 90°")
    return value


@dataclass(frozen=True)
class Criteria:
    """How strictly a unit is judged.

    Attributes
    ----------
    design_bump_height_m : float
        The drop of the ground under one running gear the unit must survive [m], 0–1.
    safety_margin_deg : float
        The tilt margin 90° − ϕ2 below which the result is critical [°]. The default 5°
        covers the thesis' finding that soft, lightly damped tyres tilt the unit up to
        about 5° more than the analytic model.
    formulation : Formulation
        How the impact at B keeps energy (:data:`rollover_core.bump.FORMULATIONS`).
    samples, seed : int
        The Monte Carlo sample count and seed of the uncertainty within the CG tolerances.
    """

    design_bump_height_m: float = 0.05
    safety_margin_deg: float = 5.0
    formulation: Formulation = Formulation(DEFAULT_FORMULATION)
    samples: int = DEFAULT_SAMPLES
    seed: int = DEFAULT_SEED

    def __post_init__(self):
        checked_number("design_bump_height_m", self.design_bump_height_m, minimum=0.0, strictly=False,
                       maximum=MAX_BUMP_HEIGHT_M)
        object.__setattr__(self, "design_bump_height_m", float(self.design_bump_height_m))
        object.__setattr__(self, "safety_margin_deg", check_safety_margin(self.safety_margin_deg))
        object.__setattr__(self, "formulation", Formulation(check_formulation(self.formulation)))
        for name in ("samples", "seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < (1 if name == "samples" else 0):
                raise InputError(name, f"must be a whole number of at least {1 if name == 'samples' else 0}")


@dataclass(frozen=True)
class Site:
    """Where the unit is assessed: the operating conditions, the ± tolerances on the
    declared CG and mass, and the route it is towed over (None: none)."""

    conditions: Conditions = LEVEL
    tolerances: Tolerances = Tolerances()
    route: Route | None = None

    def __post_init__(self):
        for name, kind in (("conditions", Conditions), ("tolerances", Tolerances)):
            if not isinstance(getattr(self, name), kind):
                raise InputError(name, f"must be a {kind.__name__}")
        if self.route is not None and not isinstance(self.route, Route):
            raise InputError("route", "must be a Route or None")


# --- The verdict's parts ----------------------------------------------------------------


@dataclass(frozen=True)
class SideResult:
    """The bump on one side. Angles [°], heights [m], energies [J].

    ``phi0_deg``: the tilt at rest before the drop; ``phi1_deg``: just after the ground has
    dropped (the rotation about A–C that brings the wheel down); ``phi2_deg``: the largest
    tilt the unit swings to after the impact (eq. 17), 90 where it rolls over. The unit
    rolls ``phi2_deg − phi0_deg`` from rest and would tip after ``90 − phi0_deg``.
    ``critical_bump_height_m`` is None where no drop up to 1 m rolls the unit over.
    """

    side: Side
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    rollover: bool
    critical_bump_height_m: float | None
    energy_released_j: float
    energy_after_impact_j: float
    energy_absorbed_j: float
    energy_to_tip_j: float


@dataclass(frozen=True)
class Sides:
    """The bump under each running gear: ``left`` drops the ground under A, ``right`` under B."""

    left: SideResult
    right: SideResult

    def __iter__(self):
        return iter((self.left, self.right))

    def of(self, side: Side | str) -> SideResult:
        return self.left if side == Side.LEFT else self.right


@dataclass(frozen=True)
class Statics:
    """Level-ground statics (eq. 36–42) and static stability.

    Forces [N], compressions [m], angles [°], threshold [g]. The static tilt angles and the
    rollover threshold without a suffix are on the trailer's compliant tyres (eq. 42, the
    figures to use); ``_rigid`` ones are those of the rigid unit. ``lean_at_rest_deg`` is
    the platform's roll towards B standing on level ground on its tyres.
    ``remaining_rollover_threshold_g`` is the further lateral acceleration the rigid unit
    takes under the operating conditions before it tips (the rigid threshold when level).
    """

    normal_force_a_n: float
    normal_force_b_n: float
    normal_force_c_n: float
    tyre_compression_a_m: float
    tyre_compression_b_m: float
    zeta_eff: float
    stable_at_rest: bool
    static_tilt_angle_left_deg: float
    static_tilt_angle_right_deg: float
    static_rollover_threshold_g: float
    static_tilt_angle_left_rigid_deg: float
    static_tilt_angle_right_rigid_deg: float
    static_rollover_threshold_rigid_g: float
    lean_at_rest_deg: float
    remaining_rollover_threshold_g: float


@dataclass(frozen=True)
class LoadCheck:
    """One support's static load against its capacity [kg]: ``excess_kg`` above it (0 within),
    ``utilisation`` load over capacity [-]; both unchecked (0, None) when no capacity is stated."""

    support: Support
    load_kg: float
    capacity_kg: float | None
    excess_kg: float
    utilisation: float | None

    @classmethod
    def of(cls, support: Support, load_kg: float, capacity_kg: float | None) -> "LoadCheck":
        if capacity_kg is None:
            return cls(support, load_kg, None, 0.0, None)
        return cls(support, load_kg, capacity_kg, max(0.0, load_kg - capacity_kg), load_kg / capacity_kg)


@dataclass(frozen=True)
class LoadChecks:
    """The static loads on the running-gear sets A and B and on the coupling."""

    running_gear_a: LoadCheck
    running_gear_b: LoadCheck
    coupling: LoadCheck

    def __iter__(self):
        return iter((self.running_gear_a, self.running_gear_b, self.coupling))


@dataclass(frozen=True)
class Contact:
    """Ground contact for the bump under one side (:class:`rollover_core.ground_contact.GroundContact`).
    Heights [m], angles [°]: whether an outer edge reaches the ground before the unit
    comes to rest, the tilt at which it would, the clearance at rest (negative: below the
    ground) and the lowest edge's clearance on level ground; ``item`` the index of the cargo
    item whose edge it is (None for a one-box cargo or the platform)."""

    side: Side
    touches: bool
    body: ContactBody
    touch_tilt_deg: float | None
    clearance_at_rest_m: float | None
    clearance_before_bump_m: float
    item: int | None = None


@dataclass(frozen=True)
class GroundContacts:
    left: Contact
    right: Contact

    def __iter__(self):
        return iter((self.left, self.right))


@dataclass(frozen=True)
class AssessedConditions:
    """The operating conditions the verdict was made under, with what they became for
    this unit: the wind's area and centre of pressure as resolved, and the turn's and the
    wind's lateral accelerations [g]."""

    heel_deg: float
    slope_deg: float
    turn_radius_m: float | None
    towing_speed_kmh: float
    wind_speed_ms: float
    wind_drag_coefficient: float
    wind_area_m2: float
    wind_centre_height_above_deck_m: float
    lateral_accel_g: float
    wind_accel_g: float


@dataclass(frozen=True)
class EnvelopeLimit:
    """One envelope value: the largest value found safe, and what bounded it."""

    value: float
    bounded_by: Bound


@dataclass(frozen=True)
class Envelope:
    """How much heel [°], towing speed on the site's turn [km/h] and wind [m/s] the unit
    takes with the category no worse than the verdict's, each with the others held at the
    site's values (:mod:`rollover_core.assessment.envelope`)."""

    max_heel_deg: EnvelopeLimit
    max_towing_speed_kmh: EnvelopeLimit
    max_wind_speed_ms: EnvelopeLimit


@dataclass(frozen=True)
class CgOffsets:
    """Deviations from the declared cargo, named as the tolerances are: of the CG height, its
    lateral offset and its position along the trailer [m], and of the mass as a fraction [-]."""

    cg_height_m: float = 0.0
    cg_lateral_m: float = 0.0
    cg_along_m: float = 0.0
    mass_fraction: float = 0.0

    @property
    def values(self) -> tuple[float, float, float, float]:
        return (self.cg_height_m, self.cg_lateral_m, self.cg_along_m, self.mass_fraction)

    @property
    def any(self) -> bool:
        return any(self.values)


@dataclass(frozen=True)
class Histogram:
    """Sampled ϕ2 binned: ``edges_deg`` (bins + 1 edges [°]) and ``counts`` per bin."""

    edges_deg: tuple[float, ...]
    counts: tuple[int, ...]


@dataclass(frozen=True)
class Uncertainty:
    """The worst case within the CG tolerances and the probabilities
    (:mod:`rollover_core.uncertainty`); ``worst_offsets`` kept inside the cargo box and
    over the deck."""

    worst_offsets: CgOffsets
    worst_phi2_deg: float
    worst_tilt_margin_deg: float
    worst_rollover: bool
    worst_critical_bump_height_m: float | None
    p_rollover: float
    p_below_margin: float
    p_rollover_standard_error: float
    p_below_margin_standard_error: float
    samples: int
    seed: int
    safety_margin_deg: float
    phi2_histogram: Histogram
    tolerances: Tolerances


@dataclass(frozen=True)
class Nominal:
    """The declared cargo's own result, kept beside the worst case that decided."""

    category: Category
    rule: Rule
    reason: str
    phi2_deg: float
    rollover: bool
    tilt_margin_deg: float | None
    critical_bump_height_m: float | None
    bump_margin_m: float | None
    worse_side: WorseSide


@dataclass(frozen=True)
class Towing:
    """The multibody towing run over the site's route at its towing speed
    (:mod:`rollover_core.simulation.towing`): the largest tilt [°] and when [s], the
    critical speed over ``speeds_kmh``, the roll period [s] and the run's time series
    (thinned to at most 400 points; empty when standing still)."""

    speed_kmh: float
    phi_max_deg: float | None
    rollover: bool | None
    t_peak_s: float | None
    tilt_margin_deg: float | None
    critical_speed_kmh: float | None
    speeds_kmh: tuple[float, ...]
    phi_max_by_speed_deg: tuple[float, ...]
    roll_period_s: float
    route: tuple[LevelChange, ...]
    time_s: tuple[float, ...] = ()
    phi_deg: tuple[float, ...] = ()


# --- The pictures' data -------------------------------------------------------------------


@dataclass(frozen=True)
class TiltCurve:
    """ϕ2 at the design conditions against the drop height on both sides [m, °], 90 where
    the unit rolls over."""

    bump_height_m: tuple[float, ...]
    phi2_left_deg: tuple[float, ...]
    phi2_right_deg: tuple[float, ...]


@dataclass(frozen=True)
class SimulatedCurve:
    """The multibody simulation's largest tilt against the drop height on one side, on the
    trailer's own tyres [m, °] (:func:`rollover_core.simulation.tilt_curve`)."""

    side: Side
    bump_height_m: tuple[float, ...]
    phi2_deg: tuple[float, ...]
    rollover: tuple[bool, ...]


@dataclass(frozen=True)
class EnvelopeScan:
    """ϕ2 at the design drop on the worse side against one condition, the others at the
    site's values: heel [°] or towing speed on the site's turn [km/h]."""

    values: tuple[float, ...]
    phi2_deg: tuple[float, ...]


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the model frame [m]: x to the right from pivot A, y forward
    from the pivot line, z up from the pivot height."""

    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float
    z_min_m: float
    z_max_m: float


@dataclass(frozen=True)
class Geometry:
    """What the rear and plan views draw, in the model frame (origin at pivot A, x right, y
    forward, z up from the pivot height) [m]: the pivots, the ground, the platform, the
    coupling C, the unit's centre of gravity G and the cargo's boxes (one per item)."""

    pivot_track_m: float
    pivot_height_m: float
    deck_height_above_pivots_m: float
    platform: Box
    coupling_m: tuple[float, float, float]
    cg_m: tuple[float, float, float]
    cargo: tuple[Box, ...]
    effective_vertical: tuple[float, float, float]
    """ê = −f/|f| with the conditions pushing toward B; (0, 0, 1) on level, still ground."""
    heel_deg: float


@dataclass(frozen=True)
class WorstCase:
    """The cargo the curves are drawn for when the worst case within the CG tolerances
    decided: its deviation from the declared cargo, and that cargo's CG [m] and mass [kg]."""

    offsets: CgOffsets
    cg_lateral_offset_m: float
    cg_from_rear_m: float
    cg_height_above_deck_m: float
    mass_kg: float


@dataclass(frozen=True)
class Pictures:
    """The data of every picture, computed when the verdict is made.

    ``tilt_curve`` is under the site's conditions for what decided (the worst case within
    the CG tolerances when it did, ``worst_case``); ``level_tilt_curve`` the same on level,
    still ground, None when the site is level; ``simulated_curve`` the multibody check on
    the drawn side (None when not asked for); the envelope scans against heel and towing
    speed on the turn (None on level ground, and the speed without a turn). The towing
    charts and the ϕ2 histogram are in the verdict's ``towing`` and ``uncertainty``."""

    geometry: Geometry
    tilt_curve: TiltCurve
    level_tilt_curve: TiltCurve | None = None
    simulated_curve: SimulatedCurve | None = None
    heel_scan: EnvelopeScan | None = None
    speed_scan: EnvelopeScan | None = None
    worst_case: WorstCase | None = None


@dataclass(frozen=True)
class Verdict:
    """The answer for one trailer with one cargo at one site, by :func:`assess`.

    The figures are those of what decided: the worse side, and the worst case within the
    CG tolerances when there are any (the declared cargo's own result is ``nominal``).

    Attributes
    ----------
    category, rule, reason
        The category, the rule that decided it and that rule in a planner's words.
    phi0_deg, phi1_deg, phi2_deg
        The worse side's tilt at rest, just after the drop and at its largest after the
        impact [°]; the unit tips at 90°. See :class:`SideResult`.
    roll_from_rest_deg
        How far the unit rolls from rest at the design drop, ϕ2 − ϕ0 [°] (90 − ϕ0 when it
        rolls over).
    roll_to_tip_deg
        How far it would roll from rest before it tips, 90° − ϕ0 [°].
    tilt_margin_deg
        What is left, 90° − ϕ2 [°]; None when it rolls over.
    critical_bump_height_m, bump_margin_m
        The smallest drop that rolls it over (None: none up to 1 m) and its excess over the
        design drop [m].
    findings
        What the approver should see beyond the category, in words.
    envelope_words
        The envelope in words, consistent with the category.
    pictures
        The data of every picture; None when :func:`assess` was asked for none
        (:class:`Detail`).
    """

    category: Category
    rule: Rule
    reason: str
    phi0_deg: float
    phi1_deg: float
    phi2_deg: float
    roll_from_rest_deg: float
    roll_to_tip_deg: float
    rollover: bool
    tilt_margin_deg: float | None
    critical_bump_height_m: float | None
    bump_margin_m: float | None
    worse_side: WorseSide
    sides: Sides
    statics: Statics
    model: str
    formulation: Formulation
    design_bump_height_m: float
    safety_margin_deg: float
    swl_kg: float
    total_mass_kg: float
    overhang: Overhang
    ground_contact: GroundContacts
    load_checks: LoadChecks
    findings: tuple[str, ...]
    conditions: AssessedConditions
    envelope: Envelope
    envelope_words: str
    criteria: Criteria
    pictures: Pictures | None = None
    uncertainty: Uncertainty | None = None
    nominal: Nominal | None = None
    towing: Towing | None = None


# --- JSON ------------------------------------------------------------------------------


@cache
def _adapter():
    from pydantic import TypeAdapter

    return TypeAdapter(Verdict)


@cache
def _json_adapter():
    from pydantic import ConfigDict, TypeAdapter

    # A verdict alone cannot take a config (it is a dataclass); in a tuple it can, and the
    # config reaches every number in it. NaN and infinity are written as the constants
    # that JSON lacks, so that reading the text back refuses them.
    return TypeAdapter(tuple[Verdict], config=ConfigDict(ser_json_inf_nan="constants"))


def dump_verdict(verdict: Verdict) -> dict:
    """The verdict as plain JSON values (dicts, lists, str, float, int, bool, None).

    Raises ValueError if a number is NaN or infinite: the types hold None where a value
    does not exist, never a non-finite number."""
    # Written as JSON text and read back: the same values as pydantic's JSON-mode Python
    # dump, at a third of its cost with the check of every number in it (orjson refuses
    # the constants).
    text = _json_adapter().dump_json((verdict,))
    try:
        [data] = orjson.loads(text)
    except orjson.JSONDecodeError:
        _check_finite(verdict)  # names the number
        raise
    return data


def load_verdict(data: Mapping) -> Verdict:
    """The verdict of :func:`dump_verdict`'s values (e.g. read back from a JSON column).

    Raises pydantic's ValidationError for values that are not a verdict."""
    return _adapter().validate_python(data)


def verdict_json_schema() -> dict:
    """The JSON schema of :func:`dump_verdict`'s values (for the API's OpenAPI document)."""
    return _adapter().json_schema(mode="serialization")


def _check_finite(value, path: str = "verdict") -> None:
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{path} is {value}: the verdict holds no NaN or infinity")
    elif isinstance(value, tuple):
        for i, item in enumerate(value):
            _check_finite(item, f"{path}[{i}]")
    elif is_dataclass(value):
        for f in fields(value):
            _check_finite(getattr(value, f.name), f"{path}.{f.name}")
