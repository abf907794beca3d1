"""Overhanging cargo, ground contact, load limits, compliant statics and the wording of
the assessment (issue 10, items 3–6)."""

import dataclasses
import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rollover_core.assessment import Criteria, assess, dump_verdict
from rollover_core.bump import bump_response
from rollover_core.errors import InputError
from rollover_core.ground_contact import ground_contact
from rollover_core.statics import (
    compliant_state,
    compliant_static_rollover_threshold_g,
    compliant_static_tilt_angles,
    normal_forces,
    static_rollover_threshold_g,
    static_tilt_angles,
)
from rollover_core.unit import Cargo, TrailerType, assemble_unit, cargo_overhang, check_cargo_fits

# The seeded catalogue's figures (migrations 0002 and 0003).
HOUCON_30 = TrailerType(
    name="Houcon RR-GC-30ft/140t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=9.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=9.1, platform_width_m=3.0, tare_mass_kg=10000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=140000.0, axle_oscillation_limit_deg=11.0, side_overhang_limit_m=1.0, rear_overhang_limit_m=1.0,
    front_overhang_limit_m=0.5, running_gear_set_capacity_kg=55000.0, coupling_capacity_kg=60000.0,
)
HOUCON_40 = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=120000.0, axle_oscillation_limit_deg=11.0, side_overhang_limit_m=1.0, rear_overhang_limit_m=1.0,
    front_overhang_limit_m=0.5, running_gear_set_capacity_kg=45000.0, coupling_capacity_kg=60000.0,
)
GENERATOR = Cargo(mass_kg=60000.0, length_m=6.0, width_m=2.5, height_m=3.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=5.0, cg_height_above_deck_m=1.5)
BOAT = Cargo(mass_kg=20000.0, length_m=12.0, width_m=4.0, height_m=5.0, cg_lateral_offset_m=0.0,
             cg_from_rear_m=6.1, cg_height_above_deck_m=2.0)
# A wide, flat cargo on a low deck: its outer edges are close to the ground.
LOW_DECK = dataclasses.replace(HOUCON_40, deck_height_m=0.5, side_overhang_limit_m=2.0)
FLAT = Cargo(mass_kg=20000.0, length_m=10.0, width_m=6.0, height_m=1.0, cg_lateral_offset_m=0.0,
             cg_from_rear_m=6.1, cg_height_above_deck_m=0.5)


# --- Overhang -------------------------------------------------------------------------


def test_the_boat_overhangs_the_deck_on_both_sides_and_is_assessed():
    result = assess(HOUCON_40, BOAT)
    assert result.overhang.left_m == pytest.approx(0.7)
    assert result.overhang.right_m == pytest.approx(0.7)
    assert result.overhang.rear_m == 0.0 and result.overhang.front_m == 0.0
    assert "The cargo overhangs the deck by 0.70 m on the left, 0.70 m on the right." in result.findings
    assert result.ground_contact.right.clearance_at_rest_m > 0.0


@pytest.mark.parametrize("change, field, words", [
    ({"width_m": 4.7}, "width_m", "side overhang limit of 1 m"),
    ({"length_m": 14.0, "cg_from_rear_m": 6.6}, "length_m", "end overhang limits of 1 m rear and 0.5 m front"),
    ({"cg_from_rear_m": 4.9}, "cg_from_rear_m", "rear end of the deck by 1.10 m"),
    ({"cg_from_rear_m": 6.8}, "cg_from_rear_m", "front end of the deck by 0.60 m"),
    ({"cg_lateral_offset_m": 0.4}, "cg_lateral_offset_m", "right side of the deck by 1.10 m"),
    ({"cg_lateral_offset_m": -0.4}, "cg_lateral_offset_m", "left side of the deck by 1.10 m"),
    ({"cg_lateral_offset_m": 1.4, "width_m": 0.5}, "cg_lateral_offset_m", "must lie over the deck"),
])
def test_overhang_beyond_the_trailers_limits_names_the_field(change, field, words):
    with pytest.raises(InputError) as error:
        assemble_unit(HOUCON_40, dataclasses.replace(BOAT, **change))
    assert error.value.field == field
    assert words in error.value.reason


def test_centre_of_gravity_follows_the_overhanging_cargo_as_placed():
    cargo = dataclasses.replace(BOAT, width_m=3.0, cg_lateral_offset_m=0.5, length_m=8.0, cg_from_rear_m=3.5)
    assert cargo_overhang(HOUCON_40, cargo).right_m == pytest.approx(0.7)
    assert cargo_overhang(HOUCON_40, cargo).rear_m == pytest.approx(0.5)
    unit = assemble_unit(HOUCON_40, cargo)
    platform, cargo_cg = (0.55, 4.6, 0.225), (0.55 + 0.5, 2.0, 0.45 + 2.0)
    expected = [(7000.0 * p + 20000.0 * c) / 27000.0 for p, c in zip(platform, cargo_cg)]
    assert unit.r_G_m == pytest.approx(expected)
    # N_B takes more than N_A: the forces follow G.
    n_a, n_b, _ = normal_forces(unit)
    assert n_b > n_a


@settings(max_examples=60, deadline=None)
@given(width=st.floats(0.2, 6.0), length=st.floats(0.2, 16.0), offset=st.floats(-1.5, 1.5),
       from_rear=st.floats(0.01, 12.2))
def test_whatever_is_accepted_overhangs_no_more_than_the_limits(width, length, offset, from_rear):
    cargo = Cargo(mass_kg=1000.0, length_m=length, width_m=width, height_m=1.0, cg_lateral_offset_m=offset,
                  cg_from_rear_m=from_rear, cg_height_above_deck_m=0.5)
    try:
        overhang = check_cargo_fits(HOUCON_40, cargo)
    except InputError as error:
        assert error.field in ("width_m", "length_m", "cg_lateral_offset_m", "cg_from_rear_m")
        return
    assert max(overhang.left_m, overhang.right_m) <= HOUCON_40.side_overhang_limit_m + 1e-9
    assert overhang.rear_m <= HOUCON_40.rear_overhang_limit_m + 1e-9
    assert overhang.front_m <= HOUCON_40.front_overhang_limit_m + 1e-9


# --- Ground contact -------------------------------------------------------------------


def test_clearance_before_the_bump_is_the_platform_underside():
    contact = ground_contact(assemble_unit(HOUCON_40, BOAT), HOUCON_40, BOAT, 0.05)
    assert contact.clearance_before_bump_m == pytest.approx(0.35)


def test_wide_flat_cargo_on_a_low_deck_touches_the_ground_and_is_critical():
    result = assess(LOW_DECK, FLAT, Criteria(design_bump_height_m=0.11))
    assert not result.rollover
    assert result.ground_contact.right.touches and result.ground_contact.left.touches
    assert result.ground_contact.right.body == "cargo"
    assert result.ground_contact.right.clearance_at_rest_m < 0.0
    assert result.category == "critical" and result.rule == "ground_contact"
    assert "lower right edge touches the ground at a tilt of" in result.reason
    assert "drop model no longer holds" in result.reason


def test_touching_tilt_lies_between_rest_and_phi2_when_it_touches_and_beyond_when_not():
    unit = assemble_unit(LOW_DECK, FLAT)
    for d, touches in ((0.05, False), (0.11, True)):
        contact = ground_contact(unit, LOW_DECK, FLAT, d)
        phi2 = bump_response(unit, d).phi2_deg
        assert contact.touches is touches
        if touches:
            assert bump_response(unit, 0.0).phi0_deg < contact.touch_tilt_deg <= phi2
        else:
            assert contact.touch_tilt_deg > phi2 and contact.clearance_at_rest_m > 0.0


@settings(max_examples=25, deadline=None)
@given(d=st.floats(0.0, 0.1), offset=st.floats(-0.3, 0.3))
def test_clearance_at_rest_shrinks_as_the_bump_grows(d, offset):
    cargo = dataclasses.replace(FLAT, cg_lateral_offset_m=offset, width_m=5.0)
    unit = assemble_unit(LOW_DECK, cargo)
    small, large = (ground_contact(unit, LOW_DECK, cargo, h) for h in (d, d + 0.01))
    assume(small.clearance_at_rest_m is not None and large.clearance_at_rest_m is not None)
    assert large.clearance_at_rest_m < small.clearance_at_rest_m


def test_ground_contact_is_mirror_symmetric():
    cargo = dataclasses.replace(FLAT, cg_lateral_offset_m=0.2)
    mirrored = dataclasses.replace(cargo, cg_lateral_offset_m=-0.2)
    right = ground_contact(assemble_unit(LOW_DECK, cargo), LOW_DECK, cargo, 0.05, side="right")
    left = ground_contact(assemble_unit(LOW_DECK, mirrored), LOW_DECK, mirrored, 0.05, side="left")
    assert left.clearance_at_rest_m == pytest.approx(right.clearance_at_rest_m, abs=1e-12)
    assert left.touch_tilt_deg == pytest.approx(right.touch_tilt_deg, abs=1e-9)


# --- Load limits ----------------------------------------------------------------------


def test_135_t_over_the_pivot_line_overloads_the_houcon_30ft_running_gear():
    cargo = Cargo(mass_kg=135000.0, length_m=3.0, width_m=3.0, height_m=2.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=1.5, cg_height_above_deck_m=1.0)
    result = assess(HOUCON_30, cargo)
    assert result.category == "unsafe" and result.rule == "running_gear_over_capacity"
    load = result.load_checks.running_gear_b.load_kg
    # Half the cargo, the platform's share and the set's own tonne, over the pivots.
    assert load == pytest.approx(67500.0 + 8000.0 * (1 - 3.05 / 9.0) / 2 + 1000.0)
    excess = (load - 55000.0) / 1000.0
    assert (f"The left (A) running-gear set carries {load / 1000:.1f} t, {excess:.1f} t more than its capacity "
            "of 55.0 t.") in result.reason
    assert "The right (B) running-gear set carries" in result.reason


def test_the_readme_generator_is_within_every_capacity():
    result = assess(HOUCON_40, GENERATOR)
    assert result.category == "safe"
    assert all(check.excess_kg == 0.0 and check.utilisation < 1.0 for check in result.load_checks)


def test_an_overloaded_coupling_is_unsafe():
    trailer = dataclasses.replace(HOUCON_40, coupling_capacity_kg=20000.0)
    result = assess(trailer, GENERATOR)
    assert result.rule == "coupling_over_capacity"
    assert "The gooseneck coupling carries 22.0 t, 2.0 t more than its capacity of 20.0 t." in result.reason


def test_no_capacity_stated_is_not_checked():
    trailer = dataclasses.replace(HOUCON_30, running_gear_set_capacity_kg=None, coupling_capacity_kg=None)
    cargo = dataclasses.replace(GENERATOR, mass_kg=135000.0, cg_from_rear_m=3.0, length_m=3.0)
    assert assess(trailer, cargo).load_checks.running_gear_a.utilisation is None


# --- Statics on compliant tyres -------------------------------------------------------


def test_support_forces_on_level_ground_are_eq_37_to_41():
    unit = assemble_unit(HOUCON_40, dataclasses.replace(GENERATOR, cg_lateral_offset_m=0.05))
    assert normal_forces(unit, (0.0, 0.0, -9.81)) == pytest.approx(normal_forces(unit), rel=1e-12)


def test_the_rigid_threshold_is_where_the_upper_set_unloads():
    unit = assemble_unit(HOUCON_40, dataclasses.replace(GENERATOR, cg_lateral_offset_m=0.05))
    threshold = static_rollover_threshold_g(unit)
    n_a, n_b, _ = normal_forces(unit, (9.81 * threshold, 0.0, -9.81))
    assert abs(n_a) < 1e-6 * n_b


def test_compliant_generator_figures():
    unit = assemble_unit(HOUCON_40, dataclasses.replace(GENERATOR, cg_lateral_offset_m=0.05))
    at_rest = compliant_state(unit, 1.0e7)
    assert at_rest.converged
    assert math.degrees(at_rest.lean_rad) == pytest.approx(0.345, abs=0.001)
    assert compliant_static_rollover_threshold_g(unit, 1.0e7) == pytest.approx(0.1510, abs=1e-4)
    assert [math.degrees(a) for a in compliant_static_tilt_angles(unit, 1.0e7)] == pytest.approx(
        [11.425, 8.615], abs=1e-3)


@settings(max_examples=40, deadline=None)
@given(offset=st.floats(-0.1, 0.1), height=st.floats(0.2, 2.8), stiffness=st.floats(1e6, 1e9))
def test_compliance_never_raises_the_threshold_and_vanishes_for_stiff_tyres(offset, height, stiffness):
    cargo = dataclasses.replace(GENERATOR, cg_lateral_offset_m=offset, cg_height_above_deck_m=height)
    unit = assemble_unit(HOUCON_40, cargo)
    rigid = static_rollover_threshold_g(unit)
    assert compliant_static_rollover_threshold_g(unit, stiffness) <= rigid + 1e-12
    assert compliant_static_rollover_threshold_g(unit, 1e13) == pytest.approx(rigid, abs=1e-5)
    rigid_angles = static_tilt_angles(unit)
    for compliant, rigid_angle in zip(compliant_static_tilt_angles(unit, stiffness), rigid_angles):
        assert compliant <= rigid_angle + 1e-12


def test_the_assessment_shows_compliant_statics_with_the_rigid_beside():
    statics = assess(HOUCON_40, GENERATOR).statics
    assert statics.static_rollover_threshold_g < statics.static_rollover_threshold_rigid_g
    assert statics.static_tilt_angle_right_deg < statics.static_tilt_angle_right_rigid_deg
    assert statics.lean_at_rest_deg == pytest.approx(0.0, abs=1e-12)


# --- Wording --------------------------------------------------------------------------


def test_a_symmetric_unit_is_worse_on_either_side():
    result = assess(HOUCON_40, GENERATOR)
    assert result.worse_side == "either"
    assert "under the either running gear" not in result.reason
    assert "drop under either running gear" in result.reason


def test_an_offset_cargo_names_its_worse_side_and_the_offset_as_a_finding():
    result = assess(HOUCON_40, dataclasses.replace(GENERATOR, cg_lateral_offset_m=0.1))
    assert result.worse_side == "right"
    assert "CG 0.10 m right of the centreline." in result.findings
    left = assess(HOUCON_40, dataclasses.replace(GENERATOR, cg_lateral_offset_m=-0.04))
    assert "CG 0.04 m left of the centreline." in left.findings
    assert not any("centreline" in finding for finding in assess(HOUCON_40, GENERATOR).findings)


def test_a_rollover_has_no_tilt_margin():
    result = assess(HOUCON_40, GENERATOR, Criteria(design_bump_height_m=0.08))
    assert result.rollover and result.tilt_margin_deg is None
    assert "rolls over" in result.reason
    assert dump_verdict(result)["tilt_margin_deg"] is None
