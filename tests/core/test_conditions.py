"""Operating conditions as one effective field (docs/model.md, "Operating conditions")."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rollover_core.batch import bump_batch, condition_field, critical_bump_heights, critical_thesis_variable, thesis_arrays
from rollover_core.bump import FORMULATIONS, bump_arrays, unit_arrays
from rollover_core.conditions import (
    LEVEL,
    LEVEL_FIELD,
    Conditions,
    effective_field,
    mirrored_field,
    resolve,
    turn_lateral_acceleration,
    wind_acceleration,
)
from rollover_core.critical import critical_bump_height
from rollover_core.errors import InputError
from rollover_core.rigid_unit import GRAVITY, thesis_unit
from rollover_core.statics import normal_forces, remaining_lateral_thresholds_g, stable_at_rest, static_tilt_angles

from .test_properties import RANGES, setups

STANDARD = thesis_unit()


def heel(degrees):
    return effective_field(heel_rad=math.radians(degrees))


def phi2_deg(unit, d, field=None, formulation="impulse"):
    return math.degrees(bump_arrays(**unit_arrays(unit), d=d, formulation=formulation, field=field)["phi2"])


def test_the_field_of_each_condition():
    assert effective_field() == LEVEL_FIELD
    f = effective_field(heel_rad=math.radians(2.0))
    assert f[0] == pytest.approx(GRAVITY * math.sin(math.radians(2.0)))
    assert f[1] == 0.0 and f[2] == pytest.approx(-GRAVITY * math.cos(math.radians(2.0)))
    up_the_ramp = effective_field(slope_rad=math.radians(7.0))
    assert up_the_ramp[1] < 0.0  # front higher: the field pulls backward
    assert effective_field(lateral_accel_m_per_s2=1.0) == (1.0, -0.0, -GRAVITY)
    assert math.hypot(*effective_field(math.radians(3.0), math.radians(5.0))) == pytest.approx(GRAVITY)
    assert mirrored_field(f) == (-f[0], f[1], f[2])


@pytest.mark.parametrize("kwargs, field", [
    ({"heel_rad": math.radians(31.0)}, "heel_rad"),
    ({"slope_rad": math.nan}, "slope_rad"),
    ({"lateral_accel_m_per_s2": 12.0}, "lateral_accel_m_per_s2"),
])
def test_fields_out_of_range_are_refused(kwargs, field):
    with pytest.raises(InputError) as error:
        effective_field(**kwargs)
    assert error.value.field == field


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_zero_conditions_give_todays_results(formulation):
    rng = np.random.default_rng(11)
    variables = {name: rng.uniform(lo, hi, 200) for name, (lo, hi) in RANGES.items()}
    arrays = thesis_arrays(**variables)
    level = bump_batch(**arrays, formulation=formulation)
    # The level field given as an array goes through the turned frame: the same to rounding.
    turned = bump_batch(**arrays, formulation=formulation, field=np.array(LEVEL_FIELD))
    np.testing.assert_allclose(turned["phi2_deg"], level["phi2_deg"], atol=1e-9)
    np.testing.assert_array_equal(turned["rollover"], level["rollover"])
    np.testing.assert_allclose(turned["energy_after_impact_j"], level["energy_after_impact_j"], rtol=1e-9, atol=1e-12)
    # Given as the tuple effective_field returns, it is today's path exactly.
    assert phi2_deg(STANDARD, 0.05, effective_field(), formulation) == phi2_deg(STANDARD, 0.05, None, formulation)
    assert critical_bump_height(STANDARD, formulation, field=np.array(LEVEL_FIELD)) == pytest.approx(
        critical_bump_height(STANDARD, formulation), abs=1e-9)


@pytest.mark.parametrize("degrees, height", [(0.0, 0.1096), (1.0, 0.0990), (2.0, 0.0889)])
def test_reference_critical_heights_under_heel_toward_the_bump(degrees, height):
    # docs/model.md: standard setup, impulse; 10.96 cm level, 9.90 cm at 1°, 8.89 cm at 2°.
    assert critical_bump_height(STANDARD, field=heel(degrees)) == pytest.approx(height, abs=0.00005)


def test_only_the_direction_of_the_field_enters_the_analytic_model():
    beta = math.radians(2.0)
    lateral = (GRAVITY * math.tan(beta), 0.0, -GRAVITY)
    for d in (0.02, 0.05, 0.08):
        assert phi2_deg(STANDARD, d, lateral) == pytest.approx(phi2_deg(STANDARD, d, heel(2.0)), abs=1e-9)
    assert critical_bump_height(STANDARD, field=lateral) == pytest.approx(
        critical_bump_height(STANDARD, field=heel(2.0)), abs=1e-9)


def test_batch_and_scalar_agree_under_conditions():
    rng = np.random.default_rng(5)
    n = 40
    variables = {"rG_z": rng.uniform(0.5, 2.5, n), "Gdisp_x": rng.uniform(-0.2, 0.2, n),
                 "dz": rng.uniform(0.0, 0.1, n), "heel_deg": rng.uniform(-3, 3, n),
                 "slope_deg": rng.uniform(-7, 7, n), "lat_g": rng.uniform(-0.05, 0.05, n)}
    arrays = thesis_arrays(**variables)
    batch = bump_batch(**arrays)
    heights = critical_bump_heights(**{k: v for k, v in arrays.items() if k != "d"})
    for i in range(n):
        unit = thesis_unit(rG_z=float(variables["rG_z"][i]), Gdisp_x=float(variables["Gdisp_x"][i]))
        field = tuple(float(c) for c in arrays["field"][:, i])
        assert batch["phi2_deg"][i] == pytest.approx(phi2_deg(unit, float(variables["dz"][i]), field), abs=1e-9)
        assert heights[i] == pytest.approx(critical_bump_height(unit, field=field), abs=1e-8)


def test_the_critical_heel_of_the_command_line_solver():
    # The heel toward B at which the standard setup rolls over at the 5 cm bump.
    heel_deg = critical_thesis_variable("heel_deg", 0.0, 10.0)
    assert 6.0 < heel_deg < 7.0
    assert critical_bump_height(STANDARD, field=heel(heel_deg)) == pytest.approx(0.05, abs=1e-6)


# --- properties ---------------------------------------------------------------------

def _conditions():
    return st.fixed_dictionaries({"heel": st.floats(-3.0, 3.0), "slope": st.floats(-7.0, 7.0),
                                  "lateral_g": st.floats(-0.05, 0.05)})


def _field(c):
    return effective_field(math.radians(c["heel"]), math.radians(c["slope"]), c["lateral_g"] * GRAVITY)


@settings(max_examples=80, deadline=None)
@given(setup=setups(), extra=st.floats(0.01, 2.0))
def test_heel_toward_b_raises_phi2_under_b_and_lowers_it_under_a(setup, extra):
    dz = setup.pop("dz")
    unit = thesis_unit(**setup)
    level_b = phi2_deg(unit, dz)
    level_a = phi2_deg(unit.mirrored(), dz)
    heeled = heel(extra)
    assume(max(level_a, level_b) < 89.0)
    assert phi2_deg(unit, dz, heeled) >= level_b - 1e-9
    # The bump under A is the mirrored unit's bump under B, in the mirrored field.
    assert phi2_deg(unit.mirrored(), dz, mirrored_field(heeled)) <= level_a + 1e-9


@settings(max_examples=80, deadline=None)
@given(setup=setups(), low=st.floats(-0.1, 0.1), step=st.floats(1e-4, 0.1))
def test_phi2_is_monotonic_in_the_lateral_acceleration(setup, low, step):
    dz = setup.pop("dz")
    unit = thesis_unit(**setup)
    before = phi2_deg(unit, dz, effective_field(lateral_accel_m_per_s2=low * GRAVITY))
    after = phi2_deg(unit, dz, effective_field(lateral_accel_m_per_s2=(low + step) * GRAVITY))
    assert after >= before - 1e-9


@settings(max_examples=80, deadline=None)
@given(setup=setups(), conditions=_conditions())
def test_mirroring_the_setup_and_the_conditions_swaps_the_sides(setup, conditions):
    dz = setup.pop("dz")
    offset = setup.pop("Gdisp_x")
    field = _field(conditions)
    right = phi2_deg(thesis_unit(**setup, Gdisp_x=offset), dz, field)
    # The mirror image with the mirrored field, seen from its bump under A.
    mirrored = thesis_unit(**setup, Gdisp_x=-offset).mirrored()
    assert phi2_deg(mirrored, dz, field) == pytest.approx(right, abs=1e-8)


# --- statics under a field --------------------------------------------------------------

def test_normal_forces_under_a_field_balance_it():
    unit = thesis_unit(Gdisp_x=0.1, rC_z=0.4, sup_m=3.0)
    field = effective_field(math.radians(2.0), math.radians(5.0), 0.3)
    n_a, n_b, n_c = normal_forces(unit, field)
    total = unit.mass_G_kg + unit.mass_A_kg + unit.mass_B_kg
    assert n_a + n_b + n_c == pytest.approx(-total * field[2])
    assert normal_forces(unit, LEVEL_FIELD) == pytest.approx(normal_forces(unit), rel=1e-12)
    # Heel toward B moves load onto B.
    assert n_b > normal_forces(unit)[1] and n_a < normal_forces(unit)[0]
    # Slope with C higher than... a lower C (rC_z < 0) takes less on the coupling uphill.
    assert normal_forces(unit, effective_field(slope_rad=math.radians(5.0)))[2] != pytest.approx(
        normal_forces(unit)[2])


def test_remaining_threshold_falls_with_the_lateral_field_it_already_has():
    left, right = remaining_lateral_thresholds_g(STANDARD, LEVEL_FIELD)
    assert (left, right) == pytest.approx([math.tan(a) for a in static_tilt_angles(STANDARD)])
    pushed = remaining_lateral_thresholds_g(STANDARD, effective_field(lateral_accel_m_per_s2=0.1 * GRAVITY))
    assert pushed[1] == pytest.approx(right - 0.1)
    assert pushed[0] == pytest.approx(left + 0.1)
    assert stable_at_rest(STANDARD, effective_field(lateral_accel_m_per_s2=0.3 * GRAVITY))
    assert not stable_at_rest(STANDARD, effective_field(lateral_accel_m_per_s2=0.35 * GRAVITY))


# --- conversions and the assessment's conditions -----------------------------------------

def test_turn_and_wind_conversions():
    # 10 km/h on a 15 m radius: v²/R = 0.514 m/s².
    assert turn_lateral_acceleration(10 / 3.6, 15.0) == pytest.approx(0.5144, abs=1e-4)
    assert turn_lateral_acceleration(10 / 3.6, None) == 0.0
    # ½ ρ v² C_d A: 15 m/s on 18 m² at C_d 1.2 is 2976.75 N; as acceleration of 69 t with
    # its centre of pressure at 2.95 m and its CG at 1.95 m above the pivots.
    a = wind_acceleration(15.0, 18.0, 2.95, 1.95, 69_000.0)
    assert a == pytest.approx(0.5 * 1.225 * 225 * 1.2 * 18 * 2.95 / (69_000 * 1.95))
    with pytest.raises(InputError) as error:
        turn_lateral_acceleration(1.0, 0.0)
    assert error.value.field == "turn_radius_m"


def test_conditions_are_magnitudes_and_resolve_with_the_cargo_defaults():
    with pytest.raises(InputError) as error:
        Conditions(heel_rad=-0.01)
    assert error.value.field == "heel_rad"
    with pytest.raises(InputError) as error:
        Conditions(wind_speed_m_per_s=-1.0)
    assert error.value.field == "wind_speed_m_per_s"
    conditions = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                            towing_speed_m_per_s=5 / 3.6, wind_speed_m_per_s=15.0)
    resolved = resolve(conditions, mass_kg=69_000.0, cg_height_above_pivots_m=1.95,
                       deck_height_above_pivots_m=0.45, cargo_length_m=6.0, cargo_height_m=3.0)
    assert resolved.wind_area_m2 == 18.0 and resolved.wind_centre_height_above_deck_m == 1.5
    assert resolved.lateral_accel_m_per_s2 == pytest.approx((5 / 3.6) ** 2 / 15.0)
    assert resolved.wind_accel_m_per_s2 == pytest.approx(wind_acceleration(15.0, 18.0, 1.95, 1.95, 69_000.0))
    assert resolved.field_toward_b[0] > 0.0 and not resolved.is_level
    assert resolve(LEVEL, mass_kg=1.0, cg_height_above_pivots_m=1.0, deck_height_above_pivots_m=0.4,
                   cargo_length_m=1.0, cargo_height_m=1.0).is_level


def test_condition_variables_broadcast_with_the_thesis_ones():
    arrays = thesis_arrays(dz=np.array([0.03, 0.05]), heel_deg=1.0)
    assert arrays["field"].shape == (3, 2)
    np.testing.assert_allclose(arrays["field"][:, 0], heel(1.0))
    np.testing.assert_allclose(condition_field(lat_g=0.1), [0.1 * GRAVITY, -0.0, -GRAVITY])
    with pytest.raises(InputError) as error:
        thesis_arrays(heel=1.0)
    assert error.value.field == "heel"
