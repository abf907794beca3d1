"""The bump model's batch paths give what evaluating each unit on its own gives."""

import math
from dataclasses import replace

import numpy as np
import pytest

from rollover_core.assessment.envelope import _standing_map, tilt_envelope
from rollover_core.assessment.types import Bound, EnvelopeLimit
from rollover_core.assessment.worst_case import varied_evaluation
from rollover_core.batch import thesis_arrays
from rollover_core.bump import (bump_and_excess, bump_arrays, bump_of_side, bump_of_sides, bump_response,
                                excess_of_drop, excess_of_drop_arrays, impact_state, prepare_sides, side_parts,
                                unit_arrays)
from rollover_core.conditions import LEVEL_FIELD, Conditions, effective_field, effective_field_arrays
from rollover_core.critical import critical_bump_height, critical_bump_height_arrays
from rollover_core.statics import normal_forces
from rollover_core.uncertainty import Evaluation, Tolerances, _in_passes, search_points
from rollover_core.unit import Cargo, assemble_unit, varied_unit_arrays

from .test_unit import HOUCON_40

# Safe on level ground up to about 1.3° of heel; worse on the right, where it stands.
OFFSET_CARGO = Cargo(mass_kg=40_000.0, length_m=6.0, width_m=2.0, height_m=3.0, cg_lateral_offset_m=0.05,
                     cg_from_rear_m=5.5, cg_height_above_deck_m=1.0)
UNIT = assemble_unit(HOUCON_40, OFFSET_CARGO)


def fields(count=7):
    return effective_field_arrays(np.radians(np.linspace(0.0, 3.0, count)), math.radians(4.0),
                                  np.linspace(0.0, 1.5, count))


@pytest.mark.parametrize("formulation", ["impulse", "exact", "thesis"])
def test_both_sides_prepared_once_give_what_each_side_gives_under_many_fields(formulation):
    many = fields()
    both = bump_of_sides(prepare_sides(UNIT, formulation), 0.05, many[:, None, :])
    for index, oriented in enumerate((UNIT.mirrored(), UNIT)):
        alone = bump_arrays(**unit_arrays(oriented), d=0.05, formulation=formulation, field=many)
        for key in ("phi0", "phi1", "phi2", "rollover", "energy_after_impact_j", "energy_to_tip_j"):
            np.testing.assert_array_equal(both[key][index], alone[key])
    assert both["phi2"][1, -1] > both["phi2"][1, 0]


def test_both_sides_prepared_once_at_many_drops_on_level_ground():
    drops = np.linspace(0.0, 0.08, 9)
    both = bump_of_sides(prepare_sides(UNIT), drops[None, :])
    assert both["rollover"][1].any() and not both["rollover"][1].all()
    for index, oriented in enumerate((UNIT.mirrored(), UNIT)):
        for d, phi2 in zip(drops, both["phi2"][index]):
            assert phi2 == pytest.approx(math.radians(bump_response(oriented, float(d)).phi2_deg), abs=1e-12)


def test_the_excess_of_a_batch_prepared_once_is_the_impact_states():
    arrays = thesis_arrays(rG_z=np.linspace(1.0, 2.5, 6), Gdisp_x=np.linspace(-0.1, 0.2, 6), heel_deg=1.5, lat_g=0.02)
    arrays.pop("d")
    excess = excess_of_drop_arrays(**arrays)
    for d in (0.0, 0.04, np.linspace(0.0, 0.3, 6)):
        np.testing.assert_array_equal(excess(d), impact_state(**arrays, d=d)["excess"])


def test_one_preparation_serves_the_bump_and_the_critical_search():
    field = effective_field(math.radians(1.0), math.radians(-3.0), 0.5)
    arrays = unit_arrays(UNIT)
    out, excess = bump_and_excess(**arrays, d=0.04, field=field)
    assert out == bump_arrays(**arrays, d=0.04, field=field)
    alone = excess_of_drop(**arrays, field=field)
    for d in (0.0, 0.03, 0.2):
        assert excess(d) == alone(d)


def test_components_that_both_sides_share_may_be_given_once():
    offsets = search_points(Tolerances(0.2, 0.05, 0.25, 0.03))
    shared = varied_unit_arrays(HOUCON_40, OFFSET_CARGO, offsets)
    assert isinstance(shared["r_B"][0], float) and np.shape(shared["r_G"][1]) == (offsets.shape[1],)
    shape = (2, offsets.shape[1])

    def in_full(value):
        if isinstance(value, tuple):
            return np.array([in_full(item) for item in value])
        return np.broadcast_to(value, shape)

    full = {name: in_full(value) for name, value in shared.items()}
    assert full["inertia_G"].shape == (3, 3) + shape
    field = effective_field(math.radians(2.0), 0.0, 0.3)
    for key in ("phi2", "rollover", "excess"):
        np.testing.assert_array_equal(bump_arrays(**shared, d=0.05, field=field)[key],
                                      bump_arrays(**full, d=0.05, field=field)[key])
    np.testing.assert_array_equal(critical_bump_height_arrays(**shared, field=field),
                                  critical_bump_height_arrays(**full, field=field))


def test_varied_units_are_the_variants_assembled_one_by_one():
    offsets = search_points(Tolerances(0.2, 0.05, 0.25, 0.03))
    field = effective_field(math.radians(1.0), 0.0, 0.0)
    out = bump_arrays(**varied_unit_arrays(HOUCON_40, OFFSET_CARGO, offsets), d=0.04, field=field)
    assert out["phi2"].shape == (2, offsets.shape[1])
    for k in (0, 3, 8, 24):
        dh, dl, da, dm = offsets[:, k]
        variant = assemble_unit(HOUCON_40, replace(OFFSET_CARGO, mass_kg=OFFSET_CARGO.mass_kg * (1.0 + dm),
                                                   cg_height_above_deck_m=OFFSET_CARGO.cg_height_above_deck_m + dh,
                                                   cg_lateral_offset_m=OFFSET_CARGO.cg_lateral_offset_m + dl,
                                                   cg_from_rear_m=OFFSET_CARGO.cg_from_rear_m + da))
        for side, oriented in enumerate((variant.mirrored(), variant)):
            assert math.degrees(out["phi2"][side, k]) == pytest.approx(
                bump_response(oriented, 0.04, field=field).phi2_deg, abs=1e-9)
    _, critical = varied_evaluation(HOUCON_40, OFFSET_CARGO, 0.04, "impulse", field)
    assert critical(offsets[:, :1])[0] == pytest.approx(
        min(critical_bump_height(u, field=field) for u in (UNIT, UNIT.mirrored())), abs=2e-9)


def test_an_evaluation_in_passes_is_the_evaluation_at_once(monkeypatch):
    monkeypatch.setattr("rollover_core.uncertainty.PASS_POINTS", 4)
    evaluate, _ = varied_evaluation(HOUCON_40, OFFSET_CARGO, 0.05, "impulse", LEVEL_FIELD)
    offsets = search_points(Tolerances(0.3, 0.1, 0.25, 0.05))[:, :11]
    sizes = []

    def counted(part):
        sizes.append(part.shape[1])
        return evaluate(part)

    passes, once = _in_passes(counted, offsets), evaluate(offsets)
    assert sizes == [4, 4, 3]
    for name in ("phi2_deg", "tilt_margin_deg", "rollover"):
        np.testing.assert_array_equal(getattr(passes, name), getattr(once, name))
    assert isinstance(passes, Evaluation) and passes.rollover.any() and not passes.rollover.all()


@pytest.mark.parametrize("formulation", ["impulse", "exact", "thesis"])
def test_one_side_on_floats_gives_what_the_batch_of_both_sides_gives(formulation):
    many = fields()
    parts = side_parts(UNIT, formulation)
    both = bump_of_sides(prepare_sides(UNIT, formulation, parts), 0.05, many[:, None, :])
    for index, part in enumerate(parts):
        for k in range(many.shape[1]):
            one = bump_of_side(part, 0.05, tuple(float(c) for c in many[:, k]))
            for key in ("phi0", "phi1", "phi2", "energy_after_impact_j", "energy_to_tip_j"):
                assert one[key] == pytest.approx(both[key][index, k], rel=1e-12, abs=1e-12)
            assert one["rollover"] == both["rollover"][index, k]
    assert bump_of_side(parts[1], 0.05)["phi2"] == pytest.approx(math.radians(bump_response(UNIT, 0.05, formulation).phi2_deg))


def test_the_standing_map_gives_the_normal_forces_of_both_sides():
    standing = _standing_map(UNIT)
    for field in (effective_field(), effective_field(math.radians(3.0), math.radians(5.0), 1.0)):
        forces = standing @ np.array(field)
        assert forces[:3] == pytest.approx(normal_forces(UNIT, field), rel=1e-12)
        assert forces[3:] == pytest.approx(normal_forces(UNIT.mirrored(), field), rel=1e-12)


def test_straight_ahead_the_towing_speed_is_safe_over_its_range_or_not_at_all():
    safe = tilt_envelope(HOUCON_40, OFFSET_CARGO, UNIT, Conditions(heel_rad=math.radians(0.5)), 0.05, 5.0)
    unsafe = tilt_envelope(HOUCON_40, OFFSET_CARGO, UNIT, Conditions(heel_rad=math.radians(3.0)), 0.05, 5.0)
    assert safe.max_towing_speed_kmh == EnvelopeLimit(30.0, Bound.RANGE)
    assert safe.max_heel_deg.value > 0.5
    assert unsafe.max_towing_speed_kmh == EnvelopeLimit(0.0, Bound.SAFE_LIMIT)
    assert unsafe.max_heel_deg.value < 3.0
