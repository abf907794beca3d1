"""The worst case within the CG tolerances: the search, kept inside the cargo box and over
the deck, and the trailer and cargo it makes (:mod:`rollover_core.uncertainty`).

Both sides of every variant are one batch of the bump's array path.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..bump import bump_arrays
from ..conditions import Field
from ..critical import critical_bump_height_arrays
from ..uncertainty import Evaluation, Tolerances, assess_uncertainty, search_points
from ..unit import Cargo, TrailerType, varied_unit_arrays
from .types import CgOffsets, Criteria, Histogram, Uncertainty


def varied_evaluation(trailer: TrailerType, cargo: Cargo, d: float, formulation: str, field: Field):
    """Evaluate and critical-height functions of offsets (4, K) for the uncertainty search;
    both sides of every variant are one batch."""
    def evaluate(offsets):
        out = bump_arrays(**varied_unit_arrays(trailer, cargo, offsets), d=d, formulation=formulation, field=field)
        phi2 = np.degrees(np.maximum(out["phi2"][1], out["phi2"][0]))
        rollover = out["rollover"][1] | out["rollover"][0]
        return Evaluation(phi2_deg=phi2, tilt_margin_deg=np.where(rollover, 0.0, 90.0 - phi2), rollover=rollover)

    def critical(offsets):
        return critical_bump_height_arrays(**varied_unit_arrays(trailer, cargo, offsets), formulation=formulation,
                                           field=field).min(axis=0)

    return evaluate, critical


def bounded_offsets(trailer: TrailerType, cargo: Cargo, offsets: CgOffsets) -> CgOffsets:
    """Offsets that keep the CG inside the cargo box and over the deck (a tolerance cannot
    put it where no cargo has it) [m, m, m, -]."""
    dh, dl, da, dm = offsets.values
    dh = min(max(dh, -cargo.cg_height_above_deck_m), cargo.height_m - cargo.cg_height_above_deck_m)
    half = trailer.platform_width_m / 2.0
    dl = min(max(dl, -half - cargo.cg_lateral_offset_m), half - cargo.cg_lateral_offset_m)
    da = min(max(da, -cargo.cg_from_rear_m), trailer.platform_length_m - cargo.cg_from_rear_m)
    return CgOffsets(dh, dl, da, dm)


def worst_case_inputs(trailer: TrailerType, cargo: Cargo, worst_offsets: CgOffsets) -> tuple[TrailerType, Cargo]:
    """The trailer and cargo of the worst case within the CG tolerances, as the assessment
    evaluates it.

    ``worst_offsets``: the deviations from the declared cargo. The cargo has the shifted CG
    and the scaled mass (and inertia); the box stays where it is declared, so the trailer
    returned does not check the overhang again (the declared cargo's is the assessment's
    own).
    """
    dh, dl, da, dm = bounded_offsets(trailer, cargo, worst_offsets).values
    worst_cargo = replace(cargo, mass_kg=cargo.mass_kg * (1.0 + dm),
                          cg_height_above_deck_m=cargo.cg_height_above_deck_m + dh,
                          cg_lateral_offset_m=cargo.cg_lateral_offset_m + dl,
                          cg_from_rear_m=cargo.cg_from_rear_m + da,
                          inertia_kgm2=None if cargo.inertia_kgm2 is None
                          else tuple(v * (1.0 + dm) for v in cargo.inertia_kgm2))
    unchecked = replace(trailer, side_overhang_limit_m=1e6, rear_overhang_limit_m=1e6, front_overhang_limit_m=1e6)
    return unchecked, worst_cargo


def worst_case(trailer: TrailerType, cargo: Cargo, criteria: Criteria, tolerances: Tolerances,
               field: Field) -> Uncertainty:
    """The search within ``tolerances`` and the probabilities, as the verdict keeps them."""
    evaluate, critical = varied_evaluation(trailer, cargo, criteria.design_bump_height_m, criteria.formulation,
                                           field)
    found = assess_uncertainty(evaluate, critical, tolerances, criteria.safety_margin_deg,
                               samples=criteria.samples, seed=criteria.seed)
    return Uncertainty(
        worst_offsets=bounded_offsets(trailer, cargo, CgOffsets(*found.worst_offsets)),
        worst_phi2_deg=found.worst_phi2_deg,
        worst_tilt_margin_deg=found.worst_tilt_margin_deg,
        worst_rollover=found.worst_rollover,
        worst_critical_bump_height_m=found.worst_critical_bump_height_m,
        p_rollover=found.p_rollover,
        p_below_margin=found.p_below_margin,
        p_rollover_standard_error=found.p_rollover_standard_error,
        p_below_margin_standard_error=found.p_below_margin_standard_error,
        samples=found.samples,
        seed=found.seed,
        safety_margin_deg=found.safety_margin_deg,
        phi2_histogram=Histogram(edges_deg=tuple(found.phi2_histogram["edges_deg"]),
                                 counts=tuple(found.phi2_histogram["counts"])),
        tolerances=tolerances,
    )


def worst_point(trailer: TrailerType, cargo: Cargo, d: float, formulation: str, tolerances: Tolerances,
                field: Field) -> CgOffsets | None:
    """The worst of the search's points under ``field`` as the uncertainty picks it (the
    smallest tilt margin), kept inside the box and over the deck; None where one of them
    rolls over (the category is unsafe whichever does). Without the Monte Carlo, for the
    envelope, which asks this at many conditions."""
    evaluate, _ = varied_evaluation(trailer, cargo, d, formulation, field)
    points = search_points(tolerances)
    found = evaluate(points)
    if np.any(found.rollover):
        return None
    worst = int(np.argmin(found.tilt_margin_deg))
    return bounded_offsets(trailer, cargo, CgOffsets(*(float(v) for v in points[:, worst])))
