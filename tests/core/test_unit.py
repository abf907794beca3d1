import dataclasses

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from rollover_core.bump import bump_response
from rollover_core.errors import InputError
from rollover_core.rigid_unit import RigidUnit, box_inertia, positive_definite, thesis_unit
from rollover_core.unit import Cargo, TrailerType, assemble_unit

# A trailer whose platform weighs nothing and whose pivots sit 0.5 m below the deck: one
# 2 × 6 × 2 m cargo box with its CG 1 m above the deck, 1 m ahead of the pivots, is then
# exactly the thesis' standard setup.
THESIS_TRAILER = TrailerType(
    name="thesis", pivot_track_m=1.1, pivot_height_m=0.3, pivot_from_rear_m=3.0,
    coupling_ahead_of_pivots_m=10.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=14.0, platform_width_m=2.6, tare_mass_kg=2.0, running_gear_set_mass_kg=1.0,
    swl_kg=1000.0, axle_oscillation_limit_deg=11.0,
)
THESIS_CARGO = Cargo(mass_kg=100.0, length_m=6.0, width_m=2.0, height_m=2.0, cg_lateral_offset_m=0.0,
                     cg_from_rear_m=4.0, cg_height_above_deck_m=1.0)

HOUCON_40 = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=120000.0, axle_oscillation_limit_deg=11.0,
)


def test_cargo_on_a_massless_platform_is_the_thesis_setup():
    unit = assemble_unit(THESIS_TRAILER, THESIS_CARGO)
    reference = thesis_unit()
    assert unit.r_G_m == pytest.approx(reference.r_G_m)
    assert unit.r_C_m == pytest.approx(reference.r_C_m)
    np.testing.assert_allclose(unit.inertia_G_kgm2, reference.inertia_G_kgm2, atol=1e-12)
    assert bump_response(unit, 0.05).phi2_deg == pytest.approx(76.385, abs=0.0005)


def test_combined_inertia_matches_a_hand_calculation():
    trailer = dataclasses.replace(HOUCON_40)
    cargo = Cargo(mass_kg=30000.0, length_m=4.0, width_m=2.0, height_m=3.0, cg_lateral_offset_m=0.2,
                  cg_from_rear_m=5.0, cg_height_above_deck_m=1.5)
    unit = assemble_unit(trailer, cargo)
    # Platform: 7000 kg slab 2.6 × 12.2 × 0.45 m at (0.55, 4.6, 0.225); cargo at (0.75, 3.5, 1.95).
    m_p, m_c = 7000.0, 30000.0
    p = np.array([0.55, 12.2 / 2 - 1.5, 0.225])
    c = np.array([0.75, 5.0 - 1.5, 0.45 + 1.5])
    g = (m_p * p + m_c * c) / (m_p + m_c)
    assert unit.mass_G_kg == 37000.0
    assert unit.r_G_m == pytest.approx(tuple(g))
    dp, dc = p - g, c - g
    i_xx = m_p / 12 * (12.2**2 + 0.45**2) + m_p * (dp[1] ** 2 + dp[2] ** 2) \
        + m_c / 12 * (4.0**2 + 3.0**2) + m_c * (dc[1] ** 2 + dc[2] ** 2)
    i_yy = m_p / 12 * (2.6**2 + 0.45**2) + m_p * (dp[0] ** 2 + dp[2] ** 2) \
        + m_c / 12 * (2.0**2 + 3.0**2) + m_c * (dc[0] ** 2 + dc[2] ** 2)
    i_xz = -(m_p * dp[0] * dp[2] + m_c * dc[0] * dc[2])
    inertia = np.array(unit.inertia_G_kgm2)
    assert inertia[0, 0] == pytest.approx(i_xx)
    assert inertia[1, 1] == pytest.approx(i_yy)
    assert inertia[0, 2] == pytest.approx(i_xz)
    assert unit.mass_A_kg == unit.mass_B_kg == 1000.0


def test_measured_inertia_replaces_the_box():
    cargo = dataclasses.replace(THESIS_CARGO, inertia_kgm2=(10.0, 20.0, 25.0))
    unit = assemble_unit(THESIS_TRAILER, cargo)
    np.testing.assert_allclose(np.diag(unit.inertia_G_kgm2), [10.0, 20.0, 25.0])


CARGO_ERRORS = [
    ({"mass_kg": -1.0}, "mass_kg", "greater than 0"),
    ({"mass_kg": 0.0}, "mass_kg", "greater than 0"),
    ({"mass_kg": float("nan")}, "mass_kg", "finite"),
    ({"length_m": float("inf")}, "length_m", "finite"),
    ({"width_m": 0.0}, "width_m", "greater than 0"),
    ({"height_m": -2.0}, "height_m", "greater than 0"),
    ({"cg_lateral_offset_m": float("nan")}, "cg_lateral_offset_m", "finite"),
    ({"cg_from_rear_m": 0.0}, "cg_from_rear_m", "greater than 0"),
    ({"cg_height_above_deck_m": 0.0}, "cg_height_above_deck_m", "greater than 0"),
    ({"cg_height_above_deck_m": 2.5}, "cg_height_above_deck_m", "inside the cargo"),
    ({"mass_kg": "heavy"}, "mass_kg", "number"),
    ({"inertia_kgm2": (1.0, 2.0)}, "inertia_kgm2", "three"),
    ({"inertia_kgm2": (1.0, -2.0, 2.0)}, "inertia_kgm2.Iyy", "greater than 0"),
    ({"inertia_kgm2": (1.0, 1.0, 5.0)}, "inertia_kgm2", "no rigid body"),
]


@pytest.mark.parametrize("change, field, words", CARGO_ERRORS)
def test_cargo_validation_names_the_field(change, field, words):
    with pytest.raises(InputError) as error:
        dataclasses.replace(THESIS_CARGO, **change)
    assert error.value.field == field
    assert words in error.value.reason


FIT_ERRORS = [
    ({"length_m": 15.0, "cg_from_rear_m": 7.0}, "length_m", "longer than the deck"),
    ({"width_m": 3.0}, "width_m", "wider than the deck"),
    ({"cg_from_rear_m": 2.0}, "cg_from_rear_m", "rear end"),
    ({"cg_from_rear_m": 12.0}, "cg_from_rear_m", "front end"),
    ({"cg_lateral_offset_m": 0.5}, "cg_lateral_offset_m", "side"),
]


@pytest.mark.parametrize("change, field, words", FIT_ERRORS)
def test_cargo_must_stand_on_the_deck(change, field, words):
    cargo = dataclasses.replace(THESIS_CARGO, **change)
    with pytest.raises(InputError) as error:
        assemble_unit(THESIS_TRAILER, cargo)
    assert error.value.field == field
    assert words in error.value.reason


TRAILER_ERRORS = [
    ({"name": " "}, "name"),
    ({"pivot_track_m": 0.0}, "pivot_track_m"),
    ({"pivot_track_m": 3.0}, "pivot_track_m"),
    ({"pivot_height_m": -0.1}, "pivot_height_m"),
    ({"pivot_from_rear_m": 20.0}, "pivot_from_rear_m"),
    ({"coupling_ahead_of_pivots_m": -1.0}, "coupling_ahead_of_pivots_m"),
    ({"coupling_height_above_pivots_m": float("nan")}, "coupling_height_above_pivots_m"),
    ({"deck_height_m": 0.2}, "deck_height_m"),
    ({"platform_length_m": 0.0}, "platform_length_m"),
    ({"platform_width_m": float("inf")}, "platform_width_m"),
    ({"tare_mass_kg": -5.0}, "tare_mass_kg"),
    ({"running_gear_set_mass_kg": 2.0}, "running_gear_set_mass_kg"),
    ({"running_gear_set_mass_kg": -1.0}, "running_gear_set_mass_kg"),
    ({"swl_kg": 0.0}, "swl_kg"),
    ({"axle_oscillation_limit_deg": 95.0}, "axle_oscillation_limit_deg"),
    ({"tyre_stiffness_n_per_m": 0.0}, "tyre_stiffness_n_per_m"),
    ({"tyre_damping_ns_per_m": -1.0}, "tyre_damping_ns_per_m"),
]


@pytest.mark.parametrize("change, field", TRAILER_ERRORS)
def test_trailer_validation_names_the_field(change, field):
    with pytest.raises(InputError) as error:
        dataclasses.replace(THESIS_TRAILER, **change)
    assert error.value.field == field


RIGID_UNIT_ERRORS = [
    ({"pivot_track_m": -1.0}, "pivot_track_m"),
    ({"mass_G_kg": 0.0}, "mass_G_kg"),
    ({"mass_A_kg": -1.0}, "mass_A_kg"),
    ({"r_G_m": (0.0, 1.0)}, "r_G_m"),
    ({"r_G_m": (0.0, float("nan"), 1.0)}, "r_G_m.y"),
    ({"r_C_m": (0.5, -1.0, 0.0)}, "r_C_m.y"),
    ({"inertia_G_kgm2": np.eye(2)}, "inertia_G_kgm2"),
    ({"inertia_G_kgm2": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]}, "inertia_G_kgm2"),
    ({"inertia_G_kgm2": -np.eye(3)}, "inertia_G_kgm2"),
]


@pytest.mark.parametrize("change, field", RIGID_UNIT_ERRORS)
def test_rigid_unit_validation_names_the_field(change, field):
    with pytest.raises(InputError) as error:
        dataclasses.replace(thesis_unit(), **change)
    assert error.value.field == field


def test_thesis_unit_rejects_unknown_and_bad_variables():
    with pytest.raises(InputError) as error:
        thesis_unit(height=3.0)
    assert error.value.field == "height"
    with pytest.raises(InputError) as error:
        thesis_unit(load_h=0.0)
    assert error.value.field == "load_h"


def test_mirror_twice_is_identity_and_swaps_masses():
    unit = RigidUnit(1.2, (0.6, 9.0, 0.1), (0.8, 1.0, 1.4), 100.0, 2.0, 3.0,
                     [[5.0, 0.1, 0.3], [0.1, 6.0, 0.2], [0.3, 0.2, 7.0]])
    mirrored = unit.mirrored()
    assert (mirrored.mass_A_kg, mirrored.mass_B_kg) == (3.0, 2.0)
    assert mirrored.r_G_m[0] == pytest.approx(0.4)
    assert mirrored.inertia_G_kgm2[0][1] == pytest.approx(-0.1)
    assert mirrored.mirrored() == unit


def test_mirrored_unit_equals_the_checked_construction_of_its_reflection():
    unit = RigidUnit(1.2, (0.6, 9.0, 0.1), (0.8, 1.0, 1.4), 100.0, 2.0, 3.0,
                     [[5.0, 0.1, 0.3], [0.1, 6.0, 0.2], [0.3, 0.2, 7.0]])
    flip = np.diag([-1.0, 1.0, 1.0])
    checked = RigidUnit(1.2, (1.2 - 0.6, 9.0, 0.1), (1.2 - 0.8, 1.0, 1.4), 100.0, 3.0, 2.0,
                        flip @ np.array(unit.inertia_G_kgm2) @ flip)
    assert unit.mirrored() == checked
    assert dataclasses.replace(unit.mirrored()) == checked


def test_assembled_inertia_equals_the_parallel_axis_theorem_in_numpy():
    cargo = dataclasses.replace(THESIS_CARGO, cg_lateral_offset_m=0.2, cg_from_rear_m=5.0)
    unit = assemble_unit(HOUCON_40, cargo)
    deck_z = HOUCON_40.deck_height_m - HOUCON_40.pivot_height_m
    parts = [
        (HOUCON_40.platform_mass_kg,
         np.array([0.55, HOUCON_40.platform_length_m / 2 - HOUCON_40.pivot_from_rear_m, deck_z / 2]),
         box_inertia(HOUCON_40.platform_mass_kg, 2.6, 12.2, deck_z)),
        (100.0, np.array([0.75, 5.0 - 1.5, deck_z + 1.0]), box_inertia(100.0, 2.0, 6.0, 2.0)),
    ]
    mass = sum(m for m, _, _ in parts)
    cg = sum(m * r for m, r, _ in parts) / mass
    inertia = sum(i + m * ((r - cg) @ (r - cg) * np.eye(3) - np.outer(r - cg, r - cg)) for m, r, i in parts)
    np.testing.assert_allclose(unit.r_G_m, cg, rtol=1e-14)
    np.testing.assert_allclose(unit.inertia_G_kgm2, inertia, rtol=1e-13, atol=1e-9)


symmetric_matrices = st.lists(st.floats(-1e6, 1e6), min_size=6, max_size=6).map(
    lambda v: [[v[0], v[1], v[2]], [v[1], v[3], v[4]], [v[2], v[4], v[5]]]
)


@given(symmetric_matrices)
def test_positive_definite_agrees_with_the_eigenvalues(matrix):
    eigenvalues = np.linalg.eigvalsh(np.array(matrix))
    # Away from the boundary, where rounding may decide either way.
    assume(abs(eigenvalues[0]) > 1e-9 * (1.0 + np.abs(eigenvalues).max()))
    assert positive_definite(matrix) == (eigenvalues[0] > 0.0)


def test_positive_definite_at_repeated_eigenvalues():
    assert positive_definite([[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
    assert not positive_definite([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    assert not positive_definite([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def test_an_inertia_with_a_slightly_negative_eigenvalue_is_refused():
    # Eigenvalues 2, 1 and −1e-6 in rotated axes: no diagonal entry or 2×2 minor shows it.
    angle = np.radians(30.0)
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(angle), -np.sin(angle)], [0.0, np.sin(angle), np.cos(angle)]])
    inertia = rotation @ np.diag([2.0, 1.0, -1e-6]) @ rotation.T
    assert np.all(np.diag(inertia) > 0.0)
    with pytest.raises(InputError, match="semi-definite"):
        dataclasses.replace(thesis_unit(), inertia_G_kgm2=inertia)
    dataclasses.replace(thesis_unit(), inertia_G_kgm2=rotation @ np.diag([2.0, 1.0, 0.0]) @ rotation.T)
