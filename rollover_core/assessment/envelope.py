"""The envelope: how much heel, towing speed on the site's turn and wind the unit takes
with its category no worse than at the site's own conditions.

Only the field's direction matters to the tilt (docs/model.md), and with the slope held
each of the three only leans it sideways, toward the side assessed: all three are one
search in that lean, scanned once on the batch path and narrowed on the unit alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..bump import (DEFAULT_FORMULATION, bump_arrays, bump_of_side, bump_of_sides, check_bump_height, check_formulation,
                    impact_state, prepare_sides, side_parts, unit_arrays)
from ..conditions import MAX_LATERAL_ACCEL_M_PER_S2, Conditions, Field, resolved_for
from ..critical import first_crossing_scalar
from ..errors import InputError
from ..geometry import ARRAY, SCALAR
from ..rigid_unit import GRAVITY, RigidUnit
from ..statics import normal_forces, stable_at_rest
from ..unit import Cargo, TrailerType, assemble_unit
from .evaluation import ground_contacts, load_checks
from .rules import decide
from ..uncertainty import Tolerances
from .types import Bound, Category, Criteria, Envelope, EnvelopeLimit, Formulation, Rule, Side, SideResult, Towing
from .worst_case import worst_case_inputs, worst_point

KMH_PER_M_PER_S = 3.6
ENVELOPE_RANGES = {"max_heel_deg": 10.0, "max_towing_speed_kmh": 30.0, "max_wind_speed_ms": 40.0}
"""The ranges the envelope searches, from 0: heel [°], towing speed on the turn [km/h],
wind speed [m/s]."""


def _shortfall(sides, standing, d, fields, safety_margin_deg) -> np.ndarray:
    """How far the tilt criterion is from being met under each of K fields (3, K) [°]: the
    required margin less the smaller of the two sides' tilt margins; +inf where either
    side rolls over or the unit does not stand. Zero or more means not safe.

    ``sides``: the unit's two sides from :func:`rollover_core.bump.prepare_sides`, evaluated
    as one batch of (2, K) scenarios; ``standing``: the normal forces of both as a linear
    map of the field, (6, 3) [kg].
    """
    short = _side_shortfall(bump_of_sides(sides, d, fields[:, None, :]), safety_margin_deg, ARRAY)
    return np.where(_stands(standing, fields), short.max(axis=0), np.inf)


_DEGREES_PER_RAD = 180.0 / math.pi
"""As numpy's degrees() has it, so that one unit's floats and a batch's arrays agree."""


def _side_shortfall(out: dict, safety_margin_deg: float, xp):
    """The required tilt margin less one side's own [°], +inf where it rolls over: of one
    unit's bump on floats (:data:`SCALAR`) or of a batch's (:data:`ARRAY`)."""
    return xp.where(out["rollover"], xp.inf, safety_margin_deg - (90.0 - out["phi2"] * _DEGREES_PER_RAD))


def _stands(standing: np.ndarray, fields):
    """Whether the unit and its mirror stand under each field, from :func:`_standing_map`."""
    return (standing @ fields > 0.0).all(axis=0)


def _standing_map(unit: RigidUnit) -> np.ndarray:
    """The normal forces at A, B and C of the unit and of its mirror as a linear map of the
    field, (6, 3) [kg]: the equilibrium is linear in the field, so one product gives them
    for any number of fields."""
    basis = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    return np.vstack([np.array([normal_forces(oriented, unit_field) for unit_field in basis]).T
                      for oriented in (unit, unit.mirrored())])


ENVELOPE_GRID = 32
"""Steps of the envelope's scan of the field's lean, before the crossing is refined."""
ENVELOPE_RESOLUTION = 1.0 / 4096.0
"""How far below its limit an envelope value may lie, as a fraction of its range."""
_MAX_REFINEMENTS = 60


@dataclass(frozen=True)
class _LeanSearch:
    """One search of the envelope as a lean of the field: ``lean_of`` maps the searched
    value (over its :data:`ENVELOPE_RANGES`) to the lean, never decreasing; ``value_of``
    maps a lean inside that span back to the value, None where the value leaves the lean
    as it is."""

    lean_of: Callable[[float], float]
    value_of: Callable[[float], float] | None


def _lean(heel_rad: float, lateral_m_per_s2: float) -> float:
    """The field's lateral component per unit of its component across the ground's slope
    direction, f_x / (g cos β) [-]: with the slope held it alone sets the field's direction."""
    lateral = min(lateral_m_per_s2, MAX_LATERAL_ACCEL_M_PER_S2)
    return (GRAVITY * math.sin(heel_rad) + lateral) / (GRAVITY * math.cos(heel_rad))


def _lateral_of_lean(lean: float, heel_rad: float) -> float:
    """The lateral acceleration that leans the field to ``lean`` at the heel β [m/s²]."""
    return GRAVITY * (lean * math.cos(heel_rad) - math.sin(heel_rad))


def _heel_of_lean(lean: float, lateral_m_per_s2: float) -> float:
    """The heel β that leans the field to ``lean`` with the lateral acceleration held [rad]:
    sin β − t cos β = −a/g."""
    lateral = min(lateral_m_per_s2, MAX_LATERAL_ACCEL_M_PER_S2)
    return math.atan(lean) - math.asin(min(1.0, lateral / (GRAVITY * math.hypot(1.0, lean))))


def _lean_searches(conditions: Conditions, lateral: float, wind: float, wind_per_speed_sq: float) -> dict:
    """The envelope's three searches (:data:`ENVELOPE_RANGES`) as leans of the field."""
    heel = conditions.heel_rad
    searches = {
        "max_heel_deg": _LeanSearch(
            lambda degrees: _lean(math.radians(degrees), lateral + wind),
            lambda lean: math.degrees(_heel_of_lean(lean, lateral + wind))),
    }
    if conditions.turn_radius_m is None:
        # Driving straight the speed adds nothing: the lean stays that of the held conditions.
        searches["max_towing_speed_kmh"] = _LeanSearch(lambda kmh: _lean(heel, wind), None)
    else:
        radius = conditions.turn_radius_m
        searches["max_towing_speed_kmh"] = _LeanSearch(
            lambda kmh: _lean(heel, (kmh / KMH_PER_M_PER_S) ** 2 / radius + wind),
            lambda lean: KMH_PER_M_PER_S * math.sqrt(max(0.0, _lateral_of_lean(lean, heel) - wind) * radius))
    searches["max_wind_speed_ms"] = _LeanSearch(
        lambda speed: _lean(heel, lateral + speed ** 2 * wind_per_speed_sq),
        lambda lean: math.sqrt(max(0.0, _lateral_of_lean(lean, heel) - lateral) / wind_per_speed_sq))
    return searches


def _refined(shortfall_at, lo: float, hi: float, short_lo: float, short_hi: float, done) -> float:
    """The largest lean known safe once ``done(lo, hi)``: the bracket [lo, hi] (safe at lo,
    not at hi) narrowed by regula falsi with the Illinois step, or halved where a shortfall
    is infinite (rollover, or a unit that does not stand)."""
    kept_side = 0
    for _ in range(_MAX_REFINEMENTS):
        if done(lo, hi):
            break
        lean = 0.5 * (lo + hi)
        if math.isfinite(short_hi):
            secant = lo - short_lo * (hi - lo) / (short_hi - short_lo)
            if lo < secant < hi:
                lean = secant
        short = shortfall_at(lean)
        if short >= 0.0:
            hi, short_hi = lean, short
            if kept_side == -1:
                short_lo *= 0.5
            kept_side = -1
        else:
            lo, short_lo = lean, short
            if kept_side == 1 and math.isfinite(short_hi):
                short_hi *= 0.5
            kept_side = 1
    return lo


def tilt_envelope(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, conditions: Conditions, d: float,
                  safety_margin_deg: float, formulation: Formulation = Formulation.IMPULSE, *,
                  resolved_by: tuple[Cargo, RigidUnit] | None = None) -> Envelope:
    """How much heel, towing speed on the turn and wind the unit takes and keeps the tilt
    criterion: it stands, neither side rolls over at the design bump, and both keep the
    tilt margin ``safety_margin_deg`` (0: only that it does not roll over).

    Each is searched over :data:`ENVELOPE_RANGES` from 0 with the other conditions held at
    their values: the largest heel toward the worse side, the largest towing speed on the
    conditions' turn radius (any speed while driving straight), the largest wind speed. A
    value of 0 bounded by the safe limit means the criterion fails even without that
    condition. :func:`envelope` adds the assessment's other rules. ``resolved_by``: the
    cargo and unit whose conditions the field is (the declared ones, where ``cargo`` is the
    worst case within the CG tolerances, as the assessment takes them); ``cargo`` and
    ``unit`` by default.

    Only the field's direction matters (docs/model.md), and with the slope held each of
    the three only leans it sideways, toward the side assessed: all three are one search in
    that lean. It is scanned once, all three searches' spans together, in
    :data:`ENVELOPE_GRID` steps, and the step where it first fails above each search's
    start is narrowed on the unit alone. The value is one that was found safe, within
    :data:`ENVELOPE_RESOLUTION` of its range below the limit.
    """
    field_cargo, field_unit = resolved_by or (cargo, unit)
    resolved = resolved_for(conditions, trailer, field_cargo, field_unit)
    lateral, wind = resolved.lateral_accel_m_per_s2, resolved.wind_accel_m_per_s2
    # The wind's acceleration grows with the square of its speed, the turn's with the speed's.
    # Resolved at 1 m/s: dividing by the speed squared fails for a speed whose square is 0.
    wind_per_speed_sq = resolved_for(conditions.replaced(wind_speed_m_per_s=1.0), trailer, field_cargo,
                                     field_unit).wind_accel_m_per_s2
    searches = _lean_searches(conditions, lateral, wind, wind_per_speed_sq)
    spans = {name: (search.lean_of(0.0), search.lean_of(ENVELOPE_RANGES[name])) for name, search in searches.items()}

    parts = side_parts(unit, formulation)
    standing = _standing_map(unit)
    leans = np.unique(np.concatenate([np.linspace(min(lo for lo, _ in spans.values()),
                                                  max(hi for _, hi in spans.values()), ENVELOPE_GRID + 1),
                                      [lean for span in spans.values() for lean in span]]))
    # The field scaled by 1/cos β, which leaves every tilt as it is: g (t, −sin α, −cos α).
    across = (-GRAVITY * math.sin(conditions.slope_rad), -GRAVITY * math.cos(conditions.slope_rad))
    fields = np.empty((3, leans.size))
    fields[0], fields[1], fields[2] = GRAVITY * leans, across[0], across[1]
    shortfalls = _shortfall(prepare_sides(unit, formulation, parts), standing, d, fields, safety_margin_deg)

    def shortfall_at(lean: float) -> float:
        # :func:`_shortfall` of one field, on the unit's sides as floats.
        field = (GRAVITY * lean, across[0], across[1])
        if not _stands(standing, field):
            return math.inf
        return max(_side_shortfall(bump_of_side(part, d, field), safety_margin_deg, SCALAR) for part in parts)

    refined: dict[int, float] = {}
    found = {}
    for name, search in searches.items():
        end = ENVELOPE_RANGES[name]
        lo, hi = spans[name]
        inside = np.flatnonzero((leans >= lo) & (leans <= hi))
        failing = inside[shortfalls[inside] >= 0.0]
        if failing.size == 0:
            found[name] = EnvelopeLimit(float(end), Bound.RANGE)
            continue
        first = int(failing[0])
        if first == inside[0]:
            found[name] = EnvelopeLimit(0.0, Bound.SAFE_LIMIT)
            continue
        if first not in refined:
            # Narrowed until each search whose span holds the step has its value to the resolution.
            using = [(searches[other].value_of, ENVELOPE_RANGES[other]) for other in searches
                     if spans[other][0] <= leans[first - 1] and leans[first] <= spans[other][1]]

            def done(lo_lean, hi_lean, using=using):
                return all(value_of(hi_lean) - value_of(lo_lean) <= ENVELOPE_RESOLUTION * other_end
                           for value_of, other_end in using)

            refined[first] = _refined(shortfall_at, float(leans[first - 1]), float(leans[first]),
                                      float(shortfalls[first - 1]), float(shortfalls[first]), done)
        found[name] = EnvelopeLimit(min(end, max(0.0, search.value_of(refined[first]))), Bound.SAFE_LIMIT)
    return Envelope(**found)




SEARCHED = {
    "max_heel_deg": lambda conditions, value: conditions.replaced(heel_rad=math.radians(value)),
    "max_towing_speed_kmh": lambda conditions, value: conditions.replaced(towing_speed_m_per_s=value / KMH_PER_M_PER_S),
    "max_wind_speed_ms": lambda conditions, value: conditions.replaced(wind_speed_m_per_s=value),
}
"""The conditions with one searched value in place of the site's [°, km/h, m/s]."""
FULL_GRID = 8
"""Steps of the scan with every rule, where another rule than the tilt binds first."""


def category_at(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, field: Field, d: float,
                safety_margin_deg: float, formulation: Formulation) -> Category:
    """The category the bump's rules give under ``field`` (the SWL, standing, the load
    capacities, rollover, the ground contact of the cargo's box, the tilt margin), without
    the critical heights and the words an assessment adds."""
    return decision_at(trailer, cargo, unit, field, d, safety_margin_deg, formulation)[0]


def decision_at(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, field: Field, d: float,
                safety_margin_deg: float, formulation: Formulation, *,
                exact_rule: bool = False) -> tuple[Category, Rule, float | None]:
    """:func:`category_at` with the rule that decided and the tilt margin 90° − ϕ2 of the
    worse side (None where it rolls over).

    The ground contact, the dearest check, can only make a safe unit critical, so it is
    followed only where the category is safe without it, or where ``exact_rule`` asks which
    of the two critical rules decided."""
    sides = []
    for side, oriented in zip(Side, (unit.mirrored(), unit)):
        out = bump_arrays(**unit_arrays(oriented), d=d, formulation=formulation, field=field)
        sides.append(out)
    worse = _worse_of_states(sides)
    stable = stable_at_rest(unit, field) and stable_at_rest(unit.mirrored(), field)
    rules = dict(cargo_mass_kg=cargo.mass_kg, swl_kg=trailer.swl_kg, stable=stable, worse=worse,
                 safety_margin_deg=safety_margin_deg, checks=tuple(load_checks(trailer, unit, field)))
    category, rule = decide(**rules)
    if category == Category.SAFE or (exact_rule and category == Category.CRITICAL):
        category, rule = decide(**rules, contacts=tuple(ground_contacts(unit, trailer, cargo, d, formulation, field)))
    return category, rule, None if worse.rollover else 90.0 - worse.phi2_deg


def _worse_of_states(states) -> SideResult:
    """The worse side of two bump states as far as :func:`decide` reads it."""
    results = [SideResult(side=side, phi0_deg=math.degrees(out["phi0"]), phi1_deg=math.degrees(out["phi1"]),
                          phi2_deg=math.degrees(out["phi2"]), rollover=bool(out["rollover"]),
                          critical_bump_height_m=None, energy_released_j=0.0, energy_after_impact_j=0.0,
                          energy_absorbed_j=0.0, energy_to_tip_j=0.0)
               for side, out in zip(Side, states)]
    return max(reversed(results), key=lambda s: (s.rollover, s.phi2_deg))


def _route_speed_limit(towing: Towing, target: Category, safety_margin_deg: float) -> float | None:
    """The largest towing speed of the route's sweep below the first whose run is worse
    than ``target`` [km/h]; None when every speed of the sweep keeps it."""
    for index, (speed, phi_max) in enumerate(zip(towing.speeds_kmh, towing.phi_max_by_speed_deg)):
        rolls = phi_max >= 90.0
        worse = rolls if target == Category.CRITICAL else rolls or 90.0 - phi_max < safety_margin_deg
        if worse:
            return towing.speeds_kmh[index - 1] if index else 0.0
    return None


def envelope(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, conditions: Conditions, criteria: Criteria, *,
             target: Category = Category.SAFE, tolerances: Tolerances = Tolerances(),
             deciding: tuple[Cargo, RigidUnit] | None = None, towing: Towing | None = None) -> Envelope:
    """How much heel, towing speed on the site's turn and wind the unit takes with its
    category no worse than ``target`` (the verdict's own), each with the others held.

    Every rule that decides the category counts: the SWL, standing, the load capacities,
    rollover and, for a safe target, the ground contact and the tilt margin, each for the
    worst case within the CG ``tolerances`` as the assessment finds it at that value
    (``deciding``: the worst case at the site's conditions, cargo and unit). A route
    (``towing``, the verdict's run over it) bounds the towing speed by its sweep (1 km/h
    steps up to 20 km/h at the site's heel and wind); heel and wind are not run on the
    route again, since each would be a multibody run.

    The tilt criterion of ``deciding`` is searched first (:func:`tilt_envelope`, with the
    required margin for a safe target and none for a critical one); just above the value
    it finds, the worst case fails it too. Where the category at that value is worse than
    the target all the same (another rule, or another worst case), the span below it is
    scanned in :data:`FULL_GRID` steps and the first failing step halved to
    :data:`ENVELOPE_RESOLUTION`. Each value is one at which the category was found no worse
    than the target, and just above it (by the resolution, or the route's step) worse,
    unless it is the range's end. For an unsafe target every value is the range's end.
    """
    if target == Category.UNSAFE:
        return Envelope(**{name: EnvelopeLimit(float(end), Bound.RANGE) for name, end in ENVELOPE_RANGES.items()})
    d, margin, formulation = criteria.design_bump_height_m, criteria.safety_margin_deg, criteria.formulation
    decided_cargo, decided_unit = deciding or (cargo, unit)
    tilt = tilt_envelope(trailer, decided_cargo, decided_unit, conditions, d,
                         margin if target == Category.SAFE else 0.0, formulation, resolved_by=(cargo, unit))

    def keeps(name: str, value: float) -> bool:
        field = resolved_for(SEARCHED[name](conditions, value), trailer, cargo, unit).field_toward_b
        return _worst_category(trailer, cargo, unit, field, criteria, tolerances).rank <= target.rank

    found = {}
    for name, end in ENVELOPE_RANGES.items():
        limit = getattr(tilt, name)
        if limit.value > 0.0 and not keeps(name, limit.value):
            limit = _narrowed(lambda value, name=name: keeps(name, value), limit.value, end)
        found[name] = limit
    if towing is not None:
        speed = _route_speed_limit(towing, target, margin)
        if speed is not None and speed < found["max_towing_speed_kmh"].value:
            found["max_towing_speed_kmh"] = EnvelopeLimit(speed, Bound.SAFE_LIMIT)
    return Envelope(**found)


def _worst_category(trailer: TrailerType, cargo: Cargo, unit: RigidUnit, field: Field, criteria: Criteria,
                    tolerances: Tolerances) -> Category:
    """The category under ``field`` of what decides there: the worst point of the CG
    tolerances' search (:func:`.worst_case.worst_point`) or the declared cargo."""
    d, margin, formulation = criteria.design_bump_height_m, criteria.safety_margin_deg, criteria.formulation
    if tolerances.any:
        offsets = worst_point(trailer, cargo, d, formulation, tolerances, field)
        if offsets is None:
            return Category.UNSAFE
        if offsets.any:
            worst_trailer, worst_cargo = worst_case_inputs(trailer, cargo, offsets)
            return category_at(trailer, worst_cargo, assemble_unit(worst_trailer, worst_cargo), field, d, margin,
                               formulation)
    return category_at(trailer, cargo, unit, field, d, margin, formulation)


def _narrowed(keeps: Callable[[float], bool], failing: float, end: float) -> EnvelopeLimit:
    """The largest value found to keep the category below ``failing`` (which does not): the
    first failing step of a scan from 0, halved to the resolution; 0 where 0 fails too."""
    steps = np.linspace(0.0, failing, FULL_GRID + 1)
    lo = None
    for value in steps[:-1]:
        if not keeps(float(value)):
            break
        lo = float(value)
    if lo is None:
        return EnvelopeLimit(0.0, Bound.SAFE_LIMIT)
    hi = float(steps[np.searchsorted(steps, lo) + 1])
    while hi - lo > ENVELOPE_RESOLUTION * end:
        middle = 0.5 * (lo + hi)
        if keeps(middle):
            lo = middle
        else:
            hi = middle
    return EnvelopeLimit(lo, Bound.SAFE_LIMIT)



CARGO_LIMIT_FIELDS = ("cg_height_above_deck_m", "cg_lateral_offset_m", "cg_from_rear_m", "mass_kg")


def cargo_limit(trailer: TrailerType, cargo: Cargo, field: str, lo: float, hi: float,
                design_bump_height_m: float = 0.05, formulation: str = DEFAULT_FORMULATION, *, grid: int = 16) -> float | None:
    """The value of one cargo figure at which the design bump starts to roll the unit over.

    For example the highest centre of gravity the trailer carries this cargo with
    (``cg_height_above_deck_m``), or the largest lateral offset (``cg_lateral_offset_m``).
    Both sides are evaluated; the worse one decides. The scan from ``lo`` to ``hi`` has
    ``grid`` steps, and the crossing is narrowed to 1e-6 in the field's units [m or kg].
    The cargo box keeps its size: a CG scanned above the cargo's height is refused.

    Returns
    -------
    float or None
        The first value that rolls over; None if none in [lo, hi] does.
    """
    if field not in CARGO_LIMIT_FIELDS:
        raise InputError("field", f"must be one of {', '.join(CARGO_LIMIT_FIELDS)}")
    check_formulation(formulation)
    d = check_bump_height(design_bump_height_m, "design_bump_height_m")
    for end in (lo, hi):
        replace(cargo, **{field: float(end)})  # raises InputError naming the field

    def margin(value):
        shifted = assemble_unit(trailer, replace(cargo, **{field: value}))
        return max(impact_state(**unit_arrays(u), d=d, formulation=formulation)["excess"] for u in (shifted, shifted.mirrored()))

    return first_crossing_scalar(margin, float(lo), float(hi), xtol=1e-6, grid=grid)
