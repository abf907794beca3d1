"""The physics values the pictures draw: ϕ2 against heel and speed, the tilt curve under
conditions, the effective vertical, and the histogram of the sampled ϕ2."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollover_core.assessment import (
    CgOffsets,
    Criteria,
    Site,
    assess,
    conditions_of,
    drop_heights,
    phi2_against,
    resolved_conditions,
    tilt_curve,
    worst_case_inputs,
)
from rollover_core.assessment.words import uncertainty_words
from rollover_core.conditions import LEVEL, Conditions
from rollover_core.errors import InputError
from rollover_core.uncertainty import HISTOGRAM_BINS, Tolerances
from rollover_core.unit import Cargo

from .test_unit import HOUCON_40 as HOUCON_40FT

CARGO = Cargo(mass_kg=40000.0, length_m=6.0, width_m=2.4, height_m=3.2, cg_lateral_offset_m=0.05,
              cg_from_rear_m=4.0, cg_height_above_deck_m=1.2)
RAMP = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                  towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)


def test_phi2_against_heel_and_speed_meets_the_assessment_at_the_sites_values():
    result = assess(HOUCON_40FT, CARGO, Criteria(), Site(conditions=RAMP))
    at_heel = phi2_against(HOUCON_40FT, CARGO, RAMP, 0.05, heel_deg=[0.0, 1.0, 3.0])
    at_speed = phi2_against(HOUCON_40FT, CARGO, RAMP, 0.05, speed_kmh=[0.0, 5.0, 12.0])
    assert at_heel[1] == pytest.approx(result.phi2_deg, abs=1e-9)
    assert at_speed[1] == pytest.approx(result.phi2_deg, abs=1e-9)
    assert np.all(np.diff(at_heel) > 0.0) and np.all(np.diff(at_speed) > 0.0)


def test_phi2_against_on_level_ground_at_zero_is_the_level_assessment():
    level = assess(HOUCON_40FT, CARGO)
    assert phi2_against(HOUCON_40FT, CARGO, LEVEL, 0.05, heel_deg=[0.0])[0] == pytest.approx(level.phi2_deg, abs=1e-9)
    # Straight ahead, the speed adds no lateral acceleration.
    flat = phi2_against(HOUCON_40FT, CARGO, LEVEL, 0.05, speed_kmh=[0.0, 10.0, 30.0])
    assert np.ptp(flat) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("changes, field", [
    ({}, "heel_deg"),
    ({"heel_deg": [1.0], "speed_kmh": [1.0]}, "heel_deg"),
    ({"heel_deg": [45.0]}, "heel_deg"),
    ({"speed_kmh": [-1.0]}, "speed_kmh"),
])
def test_phi2_against_refuses_bad_input(changes, field):
    with pytest.raises(InputError) as error:
        phi2_against(HOUCON_40FT, CARGO, RAMP, 0.05, **changes)
    assert error.value.field == field


def test_the_tilt_curve_under_conditions_passes_through_the_assessment():
    result = assess(HOUCON_40FT, CARGO, Criteria(), Site(conditions=RAMP))
    curve = tilt_curve(HOUCON_40FT, CARGO, [0.0, 0.05], conditions=RAMP)
    level = tilt_curve(HOUCON_40FT, CARGO, [0.0, 0.05])
    assert getattr(curve, f"phi2_{result.worse_side}_deg")[1] == pytest.approx(result.phi2_deg, abs=1e-9)
    assert curve.phi2_right_deg[1] > level.phi2_right_deg[1]
    assert tilt_curve(HOUCON_40FT, CARGO, [0.05], conditions=LEVEL) == tilt_curve(HOUCON_40FT, CARGO, [0.05])


def test_the_effective_vertical_of_a_heel_alone_is_the_true_vertical_tilted_by_it():
    resolved = resolved_conditions(HOUCON_40FT, CARGO, Conditions(heel_rad=math.radians(2.0)))
    x, y, z = resolved.effective_vertical
    assert math.degrees(math.atan2(-x, z)) == pytest.approx(2.0, abs=1e-12)
    assert y == pytest.approx(0.0, abs=1e-15)
    assert resolved_conditions(HOUCON_40FT, CARGO, LEVEL).effective_vertical == (0.0, 0.0, 1.0)


def test_conditions_come_back_from_the_stored_record():
    record = assess(HOUCON_40FT, CARGO, Criteria(), Site(conditions=RAMP)).conditions
    again = conditions_of(record)
    assert assess(HOUCON_40FT, CARGO, Criteria(), Site(conditions=again)).conditions == record


def test_the_histogram_counts_every_sample_and_spans_the_sampled_phi2():
    result = assess(HOUCON_40FT, CARGO, Criteria(samples=2000), Site(conditions=RAMP, tolerances=Tolerances(0.2, 0.05, 0.25, 0.03)))
    histogram = result.uncertainty.phi2_histogram
    assert len(histogram.edges_deg) == HISTOGRAM_BINS + 1
    assert sum(histogram.counts) == 2000
    assert histogram.edges_deg[0] <= result.nominal.phi2_deg <= histogram.edges_deg[-1]
    # The worst corner lies beyond almost every sample (3σ = 1.5 tolerances is its limit).
    assert histogram.edges_deg[-1] <= max(result.uncertainty.worst_phi2_deg, 90.0)


def test_the_worst_case_inputs_draw_what_decided():
    result = assess(HOUCON_40FT, CARGO, Criteria(samples=500), Site(conditions=RAMP, tolerances=Tolerances(0.2, 0.05, 0.25, 0.03)))
    assert result.nominal is not None, "the worst case decides this cargo"
    trailer, cargo = worst_case_inputs(HOUCON_40FT, CARGO, result.uncertainty.worst_offsets)
    assert cargo.cg_height_above_deck_m == pytest.approx(CARGO.cg_height_above_deck_m
                                                         + result.uncertainty.worst_offsets.cg_height_m)
    drawn = result.pictures.worst_case
    assert drawn.offsets == result.uncertainty.worst_offsets
    assert (drawn.cg_height_above_deck_m, drawn.mass_kg) == (cargo.cg_height_above_deck_m, cargo.mass_kg)
    # The verdict's own curve is this cargo's, at its own drop heights.
    heights = drop_heights(result.design_bump_height_m, result.critical_bump_height_m)
    assert result.pictures.tilt_curve == tilt_curve(trailer, cargo, heights, conditions=RAMP)
    assert result.pictures.level_tilt_curve == tilt_curve(trailer, cargo, heights)
    curve = tilt_curve(trailer, cargo, [0.0, result.design_bump_height_m], conditions=RAMP)
    declared = tilt_curve(HOUCON_40FT, CARGO, [0.0, result.design_bump_height_m], conditions=RAMP)
    side = "right" if result.worse_side == "either" else result.worse_side
    assert getattr(curve, f"phi2_{side}_deg")[1] == pytest.approx(result.phi2_deg, abs=1e-9)
    assert getattr(declared, f"phi2_{side}_deg")[1] == pytest.approx(result.nominal.phi2_deg, abs=1e-9)
    assert getattr(curve, f"phi2_{side}_deg")[1] > getattr(declared, f"phi2_{side}_deg")[1]
    heel = phi2_against(trailer, cargo, RAMP, result.design_bump_height_m, heel_deg=[1.0])
    assert heel[0] == pytest.approx(result.phi2_deg, abs=1e-9)


def test_the_words_of_the_worst_case():
    words = uncertainty_words(CgOffsets(cg_height_m=0.2, cg_lateral_m=0.05, mass_fraction=0.03))
    assert words == "with the CG up to 0.20 m higher and 0.05 m further right than declared and the cargo 3 % heavier"
