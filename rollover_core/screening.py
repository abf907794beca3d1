"""Screening a booking list: many cargoes on many trailer types in one pass of the batch path.

Every combination of a cargo and a trailer type is mapped to the model's arrays at once
(:func:`rollover_core.unit._assembly` on arrays), both sides are one batch of the bump
(:func:`rollover_core.batch.bump_batch`) and of the critical-drop solver
(:func:`rollover_core.batch.critical_bump_heights`), and the statics, load checks and ground
contact are the same equations on arrays. The category is decided by the assessment's own
rule (:func:`rollover_core.assessment.categorise`), so a screened combination has the
category, tilt margin and critical drop of :func:`rollover_core.assessment.assess` at the
same site.

Not part of screening: the envelope, the CG tolerances and the towing over a route. They
stay with the assessment, which may therefore be stricter where a site has them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from .assessment.evaluation import SIDE_TIE_DEG
from .assessment.rules import categorise
from .assessment.types import (Contact, ContactBody, LoadCheck, Side, SideResult, Support, WorseSide,
                               check_safety_margin)
from .assessment.words import conditions_words, prefixed
from .batch import bump_batch, critical_bump_heights
from .bump import DEFAULT_FORMULATION, check_bump_height, check_formulation
from .conditions import LEVEL, Conditions, resolve
from .critical import MAX_BUMP_HEIGHT_M
from .errors import InputError
from .ground_contact import GroundContact, ground_contact_arrays
from .rigid_unit import GRAVITY, RigidUnit
from .statics import normal_forces
from .unit import Cargo, Overhang, TrailerType, _assembly, _cargo_cg, check_cargo_fits

NOT_SCREENED = ("envelope", "cg_tolerances", "towing")
"""What an assessment checks that screening does not."""


@dataclass(frozen=True)
class ScreeningSite:
    """Where the list is screened: the design drop d [m], the required tilt margin [°], the
    impact formulation and the operating conditions (heel, slope, turn, wind)."""

    design_bump_height_m: float = 0.05
    safety_margin_deg: float = 5.0
    formulation: str = DEFAULT_FORMULATION
    conditions: Conditions = LEVEL

    def __post_init__(self):
        check_safety_margin(self.safety_margin_deg)
        check_bump_height(self.design_bump_height_m, "design_bump_height_m", maximum=MAX_BUMP_HEIGHT_M)
        check_formulation(self.formulation)


@dataclass(frozen=True)
class Screened:
    """One cargo on one trailer type.

    ``fits`` False: the cargo does not stand on this deck within its limits; ``field`` and
    ``reason`` say why, and the figures are None. Otherwise the category, the deciding rule
    and its words, the tilt margin 90° − ϕ2 on the worse side [°] (None on rollover), the
    critical drop [m] (None when no drop up to 1 m tips it), ϕ2 [°], the worse side, the
    overhang and the load checks, as :func:`rollover_core.assessment.assess` gives them.
    """

    cargo: int
    trailer: int
    fits: bool
    category: str | None
    rule: str | None
    reason: str
    field: str | None
    tilt_margin_deg: float | None
    critical_bump_height_m: float | None
    phi2_deg: float | None
    worse_side: str | None
    overhang: Overhang | None
    load_checks: tuple[LoadCheck, ...] | None


def _trailer_arrays(trailers, index) -> SimpleNamespace:
    """The trailer figures :func:`rollover_core.unit._assembly` reads, one per combination."""
    names = ("pivot_track_m", "pivot_height_m", "pivot_from_rear_m", "coupling_ahead_of_pivots_m",
             "coupling_height_above_pivots_m", "deck_height_m", "platform_length_m", "platform_width_m",
             "platform_mass_kg", "running_gear_set_mass_kg", "swl_kg", "side_overhang_limit_m",
             "rear_overhang_limit_m", "front_overhang_limit_m")
    return SimpleNamespace(**{name: np.array([getattr(t, name) for t in trailers], dtype=float)[index]
                              for name in names})


def _fits(trailers, cargoes, cargo_index, trailer_index):
    """Which combinations stand on the deck, from every cargo box's figures at once (the
    rules of :func:`rollover_core.unit.check_cargo_fits`), and their overhang (4, N) [m]."""
    boxes = [cargo.footprints() for cargo in cargoes]
    counts = np.array([len(b) for b in boxes])
    flat = np.array([(b.lateral_centre_m, b.centre_from_rear_m, b.length_m, b.width_m)
                     for row in boxes for b in row], dtype=float).T
    first = np.concatenate(([0], np.cumsum(counts)[:-1]))
    per = counts[cargo_index]
    owner = np.repeat(np.arange(cargo_index.size), per)
    box = np.repeat(first[cargo_index], per) + (np.arange(per.sum()) - np.repeat(np.cumsum(per) - per, per))
    lateral, along, length, width = flat[:, box]
    t = _trailer_arrays(trailers, trailer_index[owner])
    half_deck = t.platform_width_m / 2.0
    overhang = np.array([
        np.maximum(0.0, width / 2.0 - lateral - half_deck),
        np.maximum(0.0, width / 2.0 + lateral - half_deck),
        np.maximum(0.0, -(along - length / 2.0)),
        np.maximum(0.0, along + length / 2.0 - t.platform_length_m),
    ])
    tolerance = 1e-12
    bad = ((width > t.platform_width_m + 2.0 * t.side_overhang_limit_m + tolerance)
           | (length > t.platform_length_m + t.rear_overhang_limit_m + t.front_overhang_limit_m + tolerance)
           | (np.abs(lateral) > half_deck) | (along < 0.0) | (along > t.platform_length_m)
           | (overhang[0] > t.side_overhang_limit_m + tolerance) | (overhang[1] > t.side_overhang_limit_m + tolerance)
           | (overhang[2] > t.rear_overhang_limit_m + tolerance) | (overhang[3] > t.front_overhang_limit_m + tolerance))
    starts = np.concatenate(([0], np.cumsum(per)[:-1]))
    fails = np.logical_or.reduceat(bad, starts)
    combined = np.maximum.reduceat(overhang, starts, axis=1)
    # The combined centre of gravity of items over the deck (one box: checked above).
    cg_lateral = np.array([c.cg_lateral_offset_m for c in cargoes])[cargo_index]
    cg_along = np.array([c.cg_from_rear_m for c in cargoes])[cargo_index]
    deck = _trailer_arrays(trailers, trailer_index)
    fails |= (np.abs(cg_lateral) > deck.platform_width_m / 2.0) | (cg_along < 0.0) | (cg_along > deck.platform_length_m)
    return ~fails, combined


def _unit_of_arrays(t: SimpleNamespace, mass, cg, inertia) -> RigidUnit:
    """A :class:`RigidUnit` whose figures are arrays (one unit per element), for the
    statics' equations, which hold element-wise."""
    unit = object.__new__(RigidUnit)
    for name, value in (
        ("pivot_track_m", t.pivot_track_m),
        ("r_C_m", (t.pivot_track_m / 2.0, t.coupling_ahead_of_pivots_m, t.coupling_height_above_pivots_m)),
        ("r_G_m", tuple(cg)),
        ("mass_G_kg", mass),
        ("mass_A_kg", t.running_gear_set_mass_kg),
        ("mass_B_kg", t.running_gear_set_mass_kg),
        ("inertia_G_kgm2", inertia),
    ):
        object.__setattr__(unit, name, value)
    return unit


def _both_sides(unit: RigidUnit) -> dict:
    """Keyword arguments of the batch for both sides, (3, 2N): the mirrored unit (left, the
    bump under A) first, then the unit (right)."""
    sides = (unit.mirrored(), unit)

    def joined(values):
        return np.concatenate([np.broadcast_to(np.asarray(v, dtype=float), np.shape(sides[1].mass_G_kg))
                               for v in values])

    return {
        "r_B": np.array([joined([s.r_B_m[i] for s in sides]) for i in range(3)]),
        "r_C": np.array([joined([s.r_C_m[i] for s in sides]) for i in range(3)]),
        "r_G": np.array([joined([s.r_G_m[i] for s in sides]) for i in range(3)]),
        "m_G": joined([s.mass_G_kg for s in sides]),
        "m_A": joined([s.mass_A_kg for s in sides]),
        "m_B": joined([s.mass_B_kg for s in sides]),
        "inertia_G": np.array([[joined([s.inertia_G_kgm2[i][j] for s in sides]) for j in range(3)]
                               for i in range(3)]),
    }


def _fields(site: ScreeningSite, trailer: SimpleNamespace, cargoes, cargo_index, mass, cg_z):
    """The effective field toward B of each combination (3, N), or None on level, still
    ground. Only the wind depends on the unit; without it one field holds for all."""
    conditions = site.conditions
    deck = trailer.deck_height_m - trailer.pivot_height_m
    if conditions.wind_speed_m_per_s == 0.0:
        resolved = resolve(conditions, mass_kg=1.0, cg_height_above_pivots_m=1.0, deck_height_above_pivots_m=1.0,
                           cargo_length_m=1.0, cargo_height_m=1.0)
        return None if resolved.is_level else np.asarray(resolved.field_toward_b, dtype=float)[:, None]
    # The wind's accelerations, combination by combination: a few multiplications each.
    return np.array([resolve(conditions, mass_kg=float(m), cg_height_above_pivots_m=float(z),
                             deck_height_above_pivots_m=float(h), cargo_length_m=cargoes[c].length_m,
                             cargo_height_m=cargoes[c].height_m).field_toward_b
                     for m, z, h, c in zip(mass, cg_z, deck, cargo_index)]).T


def _edges(trailers, cargoes, cargo_index, trailer_index, mirror: bool):
    """The outer bottom edges on the tipping side of every combination, as
    :func:`rollover_core.ground_contact.ground_contact_arrays` takes them: the cargo's
    boxes (padded with the platform's edge where a cargo has fewer), then the platform's."""
    t = _trailer_arrays(trailers, trailer_index)
    centre_x = t.pivot_track_m / 2.0
    deck_z = t.deck_height_m - t.pivot_height_m
    platform = (centre_x + t.platform_width_m / 2.0, -t.pivot_from_rear_m,
                t.platform_length_m - t.pivot_from_rear_m, np.zeros_like(deck_z), np.ones_like(deck_z, dtype=bool))
    boxes = [cargoes[c].footprints() for c in range(len(cargoes))]
    most = max(len(b) for b in boxes)
    edges = []
    for k in range(most):
        rows = np.array([(b[k].lateral_centre_m, b[k].centre_from_rear_m, b[k].length_m, b[k].width_m,
                          b[k].base_above_deck_m, 1.0) if k < len(b) else (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
                         for b in boxes], dtype=float)[cargo_index].T
        lateral, along, length, width, base, present = rows
        offset = -lateral if mirror else lateral
        present = present > 0.0
        edges.append((np.where(present, centre_x + offset + width / 2.0, platform[0]),
                      np.where(present, along - length / 2.0 - t.pivot_from_rear_m, platform[1]),
                      np.where(present, along + length / 2.0 - t.pivot_from_rear_m, platform[2]),
                      np.where(present, deck_z + base, platform[3]), present))
    edges.append(platform)
    return edges, most


def screen(cargoes, trailers, cargo_index, trailer_index, site: ScreeningSite = ScreeningSite()) -> list[Screened]:
    """Screen N combinations of a cargo and a trailer type (see the module).

    Parameters
    ----------
    cargoes : sequence of Cargo
    trailers : sequence of TrailerType
    cargo_index, trailer_index : array_like of int, shape (N,)
        Which cargo on which trailer type, combination by combination.
    site : ScreeningSite

    Returns
    -------
    list of Screened
        One per combination, in the order given.
    """
    cargoes, trailers = list(cargoes), list(trailers)
    for index, cargo in enumerate(cargoes):
        if not isinstance(cargo, Cargo):
            raise InputError(f"cargoes[{index}]", "must be a Cargo")
    for index, trailer in enumerate(trailers):
        if not isinstance(trailer, TrailerType):
            raise InputError(f"trailers[{index}]", "must be a TrailerType")
    cargo_index = np.asarray(cargo_index, dtype=int).reshape(-1)
    trailer_index = np.asarray(trailer_index, dtype=int).reshape(-1)
    if cargo_index.shape != trailer_index.shape:
        raise InputError("trailer_index", "must have one entry per combination, as cargo_index")
    if cargo_index.size == 0:
        return []
    if cargo_index.min() < 0 or cargo_index.max() >= len(cargoes):
        raise InputError("cargo_index", "names a cargo that is not in the list")
    if trailer_index.min() < 0 or trailer_index.max() >= len(trailers):
        raise InputError("trailer_index", "names a trailer type that is not in the list")

    fits, overhang = _fits(trailers, cargoes, cargo_index, trailer_index)
    results: list[Screened | None] = [None] * cargo_index.size
    for n in np.flatnonzero(~fits):
        # Only combinations that do not fit: the words of the rule that refuses them.
        cargo, trailer = cargoes[cargo_index[n]], trailers[trailer_index[n]]
        try:
            check_cargo_fits(trailer, cargo)
            reason, field = "does not fit the deck", None
        except InputError as error:
            reason, field = error.reason, error.field
        results[n] = Screened(int(cargo_index[n]), int(trailer_index[n]), False, None, None, reason, field,
                              None, None, None, None, None, None)
    chosen = np.flatnonzero(fits)
    if chosen.size:
        _screen_fitting(cargoes, trailers, cargo_index[chosen], trailer_index[chosen], overhang[:, chosen], site,
                        chosen, results)
    return results


def _screen_fitting(cargoes, trailers, cargo_index, trailer_index, overhang, site, positions, results):
    d = site.design_bump_height_m
    t = _trailer_arrays(trailers, trailer_index)
    mass = np.array([c.mass_kg for c in cargoes])[cargo_index]
    cg = _cargo_cg(t, np.array([c.cg_lateral_offset_m for c in cargoes])[cargo_index],
                   np.array([c.cg_from_rear_m for c in cargoes])[cargo_index],
                   np.array([c.cg_height_above_deck_m for c in cargoes])[cargo_index])
    tensors = np.array([c.inertia_tensor() for c in cargoes], dtype=float)[cargo_index]
    tensor = tuple(tuple(tensors[:, i, j] for j in range(3)) for i in range(3))
    unit_mass, unit_cg, inertia = _assembly(t, mass, cg, tensor)
    unit = _unit_of_arrays(t, unit_mass, unit_cg, inertia)
    field = _fields(site, t, cargoes, cargo_index, unit_mass, unit_cg[2])
    both = _both_sides(unit)
    both_field = None if field is None else np.concatenate([np.broadcast_to(field, (3, mass.size))] * 2, axis=1)
    bump = bump_batch(**both, d=d, formulation=site.formulation, field=both_field)
    critical = critical_bump_heights(**both, formulation=site.formulation, field=both_field)
    n = mass.size
    phi0, phi2, rollover = (bump[k].reshape(2, n) for k in ("phi0_deg", "phi2_deg", "rollover"))
    critical = critical.reshape(2, n)

    # Statics: the unit stands with the conditions pushing either way (unit_statics).
    # The (3, N) array as it is: a tuple of arrays would be compared with the level field.
    forces = normal_forces(unit, field)
    mirrored_forces = normal_forces(unit.mirrored(), field)
    stable = np.logical_and.reduce([np.asarray(f) > 0.0 for f in (*forces, *mirrored_forces)])
    # Load checks: each set with the conditions pushing toward it (load_checks).
    n_a, n_b, n_c = (np.broadcast_to(f, (n,)) for f in forces)
    if field is not None:
        n_a, n_b, n_c = (np.maximum(n_a, mirrored_forces[1]), np.maximum(n_b, mirrored_forces[0]),
                         np.maximum(n_c, mirrored_forces[2]))

    # Ground contact on each side, its tipping side's edges.
    contacts = {}
    for index, side in enumerate(("left", "right")):
        edges, most = _edges(trailers, cargoes, cargo_index, trailer_index, mirror=side == "left")
        part = {name: (value[..., index * n:(index + 1) * n]) for name, value in both.items()}
        found = ground_contact_arrays(tuple(part["r_B"]), tuple(part["r_C"]), tuple(part["r_G"]), part["m_G"],
                                      part["m_A"], part["m_B"], tuple(tuple(row) for row in part["inertia_G"]),
                                      edges, -t.pivot_height_m - d, d, site.formulation,
                                      None if field is None else np.broadcast_to(field, (3, n)))
        contacts[side] = (found, most)

    words = conditions_words(site.conditions)
    # As the assessment: the larger ϕ2 or the rollover decides, the right side on a tie
    # (max() keeps the first of equals); the critical drop is the smaller side's.
    left_worse = (rollover[0] > rollover[1]) | ((rollover[0] == rollover[1]) & (phi2[0] > phi2[1]))
    worse_index = np.where(left_worse, 0, 1)
    columns = np.arange(n)
    tie = (rollover[0] == rollover[1]) & (np.abs(phi2[1] - phi2[0]) <= SIDE_TIE_DEG)
    lowest = np.min(critical, axis=0)
    worse_phi0 = phi0[worse_index, columns].tolist()
    worse_phi2 = phi2[worse_index, columns].tolist()
    worse_rollover = rollover[worse_index, columns].tolist()
    worse_critical = critical[worse_index, columns].tolist()
    worse_side = np.where(tie, "either", np.where(left_worse, "left", "right")).tolist()
    lowest = [value if math.isfinite(value) else None for value in lowest.tolist()]
    capacities_a = [trailers[i].running_gear_set_capacity_kg for i in trailer_index]
    capacities_c = [trailers[i].coupling_capacity_kg for i in trailer_index]
    swl = t.swl_kg.tolist()
    masses = mass.tolist()
    stands = stable.tolist()
    loads = [(n_a / GRAVITY).tolist(), (n_b / GRAVITY).tolist(), (n_c / GRAVITY).tolist()]
    touches = {side: found["touches"].tolist() for side, (found, _) in contacts.items()}
    overhangs = overhang.T.tolist()
    margin = site.safety_margin_deg
    for k in range(n):
        side = worse_side[k]
        critical_k = worse_critical[k]
        worse = SideResult(Side.RIGHT if side == "either" else Side(side), worse_phi0[k], 0.0, worse_phi2[k],
                           worse_rollover[k], critical_k if math.isfinite(critical_k) else None, 0.0, 0.0, 0.0, 0.0)
        checks = (
            LoadCheck.of(Support.RUNNING_GEAR_A, loads[0][k], capacities_a[k]),
            LoadCheck.of(Support.RUNNING_GEAR_B, loads[1][k], capacities_a[k]),
            LoadCheck.of(Support.COUPLING, loads[2][k], capacities_c[k]),
        )
        touching = []
        for contact_side, (found, most) in contacts.items():
            if touches[contact_side][k]:
                edge = int(found["edge"][k])
                cargo_edge = edge < most
                tilt = float(found["touch_tilt_deg"][k])
                clearance = float(found["clearance_at_rest_m"][k])
                touching.append(Contact(
                    Side(contact_side), True, ContactBody.CARGO if cargo_edge else ContactBody.PLATFORM,
                    None if math.isnan(tilt) else tilt, None if math.isnan(clearance) else clearance, 0.0,
                    cargoes[cargo_index[k]].footprints()[edge].item if cargo_edge else None))
        category, rule, reason = categorise(
            cargo_mass_kg=masses[k], swl_kg=swl[k], stable=stands[k], worse=worse, critical_height_m=lowest[k],
            design_bump_height_m=d, safety_margin_deg=margin, checks=checks, contacts=tuple(touching),
            worse_side=WorseSide(side))
        results[positions[k]] = Screened(
            cargo=int(cargo_index[k]), trailer=int(trailer_index[k]), fits=True, category=category, rule=rule,
            reason=prefixed(words, reason), field=None,
            tilt_margin_deg=None if worse.rollover else 90.0 - worse.phi2_deg,
            critical_bump_height_m=lowest[k], phi2_deg=worse.phi2_deg, worse_side=side,
            overhang=Overhang(*overhangs[k]), load_checks=checks)
