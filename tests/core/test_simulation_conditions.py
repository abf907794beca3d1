"""The multibody simulation under operating conditions: the effective field as its gravity."""

import json
import math

import numpy as np
import pytest

from rollover_core.bump import bump_response
from rollover_core.conditions import LEVEL_FIELD, effective_field, mirrored_field
from rollover_core.errors import InputError
from rollover_core.rigid_unit import GRAVITY, thesis_unit
from rollover_core.simulation import ContactLaw, simulate, simulate_bump
from rollover_core.simulation import dynamics
from rollover_core.statics import normal_forces

STANDARD = thesis_unit()
STIFF_K_N_PER_M = 3.0e7

CONDITIONS = {
    "heel 1°": effective_field(heel_rad=math.radians(1.0)),
    "heel 2°": effective_field(heel_rad=math.radians(2.0)),
    "slope 5°": effective_field(slope_rad=math.radians(5.0)),
    "lat_g 0.03": effective_field(lateral_accel_m_per_s2=0.03 * GRAVITY),
}
CASES = [(name, d) for name in CONDITIONS for d in (0.03, 0.05)]


# --- against the analytic model (docs/model.md, reference values, under conditions) --------

@pytest.mark.parametrize("name, d", CASES)
def test_very_stiff_contact_converges_to_impulse_under_conditions(name, d):
    field = CONDITIONS[name]
    stiff = ContactLaw.with_damping_ratio(STANDARD, 0.74, STIFF_K_N_PER_M, field=field)
    simulated = simulate_bump(STANDARD, d, contact=stiff, run_length_s=1.5, field=field)
    analytic = bump_response(STANDARD, d, "impulse", field=field)
    assert not simulated.rollover
    assert simulated.phi2_deg == pytest.approx(analytic.phi2_deg, abs=0.02)


@pytest.mark.parametrize("name, d", CASES)
def test_standard_contact_stays_just_below_impulse_under_conditions(name, d):
    field = CONDITIONS[name]
    simulated = simulate_bump(STANDARD, d, field=field)
    analytic = bump_response(STANDARD, d, "impulse", field=field)
    assert not simulated.rollover
    assert analytic.phi2_deg - 0.6 <= simulated.phi2_deg <= analytic.phi2_deg + 0.05


def test_conditions_raise_the_simulated_tilt_as_they_raise_the_analytic_one():
    level = simulate_bump(STANDARD, 0.05).phi2_deg
    heeled = [simulate_bump(STANDARD, 0.05, field=CONDITIONS[name]).phi2_deg for name in ("heel 1°", "heel 2°")]
    assert level + 1.0 < heeled[0] < heeled[1] - 1.0


# --- the field in the model ------------------------------------------------------------

def test_no_field_and_the_level_field_are_the_same_run():
    default = simulate_bump(STANDARD, 0.06)
    level = simulate_bump(STANDARD, 0.06, field=LEVEL_FIELD)
    assert default.phi2_deg == level.phi2_deg and default.t_peak_s == level.t_peak_s
    assert default.field_m_per_s2 == LEVEL_FIELD


@pytest.mark.parametrize("field", [*CONDITIONS.values(),
                                   effective_field(math.radians(-3.0), math.radians(-6.0), -0.05 * GRAVITY)])
def test_the_tilt_at_rest_is_the_analytic_phi0_measured_against_the_effective_up(field):
    unit = thesis_unit(Gdisp_x=0.05, rC_z=0.3, rG_y=2.0)
    result = simulate_bump(unit, 0.0, run_length_s=0.01, field=field)
    assert math.degrees(result.phi_rad[0]) == pytest.approx(bump_response(unit, 0.0, field=field).phi0_deg,
                                                            abs=1e-9)
    mirror = thesis_unit(Gdisp_x=-0.05, rC_z=0.3, rG_y=2.0)
    expected_A = bump_response(mirror, 0.0, field=mirrored_field(field)).phi0_deg
    assert math.degrees(result.phi_A_rad[0]) == pytest.approx(expected_A, abs=1e-9)


def test_the_up_frame_is_right_handed_and_its_z_is_minus_the_field():
    field = effective_field(math.radians(4.0), math.radians(7.0), 0.1 * GRAVITY)
    frame = dynamics.up_frame(field)
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    np.testing.assert_allclose(frame[2], -np.array(field) / np.linalg.norm(field), atol=1e-15)
    assert dynamics.up_frame(LEVEL_FIELD).tolist() == np.eye(3).tolist()


@pytest.mark.parametrize("field", [CONDITIONS["heel 2°"], CONDITIONS["lat_g 0.03"],
                                   effective_field(math.radians(1.0), math.radians(5.0), 0.02 * GRAVITY)])
def test_the_unit_stands_still_under_a_field_on_the_normal_forces_of_the_statics(field):
    unit = thesis_unit(rC_z=0.3, Gdisp_x=0.05)
    n_a, n_b, _ = normal_forces(unit, field)
    result = simulate(unit, run_length_s=10.0, field=field)
    # Friction holds the lateral load by creeping below v_th: over 10 s the unit turns by
    # a few µrad, its tilt by a few millionths of a degree.
    rotation = 2.0 * np.arcsin(np.linalg.norm(result.state[:, 1:4], axis=1))
    assert rotation.max() < 2e-5
    assert np.degrees(np.ptp(result.phi_rad)) < 1e-4
    assert result.normal_force_A_n[-1] == pytest.approx(n_a, rel=1e-4)
    assert result.normal_force_B_n[-1] == pytest.approx(n_b, rel=1e-4)


def test_without_damping_and_friction_energy_is_conserved_in_the_field():
    # No friction: the lateral part of the field swings the unit about C as well.
    field = effective_field(math.radians(2.0), math.radians(5.0), 0.02 * GRAVITY)
    conservative = ContactLaw(damping_ns_per_m=0.0, breakaway_coefficient=0.0)
    result = simulate(STANDARD, contact=conservative, run_length_s=2.0, field=field,
                      initial_rotation_rad=(0.0, 2e-2, 0.0))
    at_rest = simulate(STANDARD, contact=conservative, run_length_s=1e-3, field=field).energy_j[0]
    motion = result.energy_j[0] - at_rest
    assert motion > 0.0 and np.ptp(result.phi_rad) > 1e-3
    assert np.abs(result.energy_j - result.energy_j[0]).max() < 1e-4 * motion


def test_bump_under_A_in_a_field_is_the_mirror_of_the_bump_under_B():
    unit = thesis_unit(Gdisp_x=0.08, rG_y=2.0)
    field = effective_field(math.radians(1.5), math.radians(3.0), 0.0)
    under_A = simulate_bump(unit, 0.05, side="A", field=field)
    mirrored = simulate_bump(unit.mirrored(), 0.05, side="B", field=mirrored_field(field))
    assert under_A.phi2_deg == pytest.approx(mirrored.phi2_deg, abs=1e-3)
    assert under_A.zeta_eff == pytest.approx(mirrored.zeta_eff, rel=1e-12)


def test_damping_ratio_under_a_field_uses_the_normal_force_under_it():
    field = CONDITIONS["heel 2°"]
    _, n_b, _ = normal_forces(STANDARD, field)
    law = ContactLaw.with_damping_ratio(STANDARD, 0.74, field=field)
    # Eq. 36 with the mass the set carries under f: c = 2 ζ √(k N_B/|f|).
    assert law.damping_ns_per_m == pytest.approx(2 * 0.74 * math.sqrt(3e5 * n_b / math.hypot(*field)), rel=1e-12)
    assert law.damping_ratio(STANDARD, field=field) == pytest.approx(0.74, rel=1e-12)
    assert law.damping_ns_per_m > ContactLaw.with_damping_ratio(STANDARD, 0.74).damping_ns_per_m
    assert simulate_bump(STANDARD, 0.05, contact=law, field=field).zeta_eff == pytest.approx(0.74, rel=1e-12)


@pytest.mark.parametrize("field", [(0.0, 0.0, 0.0), (1.0, float("nan"), -9.81), (0.0, -9.81)])
def test_a_bad_field_is_refused(field):
    with pytest.raises(InputError) as caught:
        simulate_bump(STANDARD, 0.05, field=field)
    assert caught.value.field == "field"


# --- command line ----------------------------------------------------------------------

def run_cli(capsys, *argv):
    from rollover_core.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_takes_heel_slope_and_lateral_acceleration(capsys):
    code, out, err = run_cli(capsys, "simulate", "--json", "heel_deg=1", "slope_deg=5", "lat_g=0.01", "dz=0.03")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"phi2_deg", "t_peak_s", "rollover", "k", "c", "zeta_eff"}
    field = effective_field(math.radians(1.0), math.radians(5.0), 0.01 * GRAVITY)
    assert data["phi2_deg"] == pytest.approx(simulate_bump(STANDARD, 0.03, field=field).phi2_deg, abs=1e-9)
    analytic = bump_response(STANDARD, 0.03, field=field).phi2_deg
    assert analytic - 0.6 <= data["phi2_deg"] <= analytic + 0.05


def test_simulate_side_A_is_the_mirrored_unit_in_the_mirrored_field(capsys):
    code, out, _ = run_cli(capsys, "simulate", "--json", "--side", "A", "heel_deg=2", "Gdisp_x=0.05",
                           "zeta_eff=0.5")
    data = json.loads(out)
    unit, field = thesis_unit(Gdisp_x=0.05), effective_field(heel_rad=math.radians(2.0))
    mirror, mirrored = unit.mirrored(), mirrored_field(field)
    law = ContactLaw.with_damping_ratio(mirror, 0.5, field=mirrored)
    expected = simulate_bump(mirror, 0.05, contact=law, field=mirrored)
    assert code == 0 and data["phi2_deg"] == pytest.approx(expected.phi2_deg, abs=1e-9)
    assert data["zeta_eff"] == pytest.approx(0.5)
    # Heel toward B makes the bump under A milder than the one under B.
    _, out_b, _ = run_cli(capsys, "simulate", "--json", "heel_deg=2", "Gdisp_x=0.05", "zeta_eff=0.5")
    assert json.loads(out_b)["phi2_deg"] > data["phi2_deg"] + 2.0


def test_sweep_with_simulation_under_conditions(capsys):
    import csv
    import io

    code, out, err = run_cli(capsys, "sweep", "heel_deg", "0", "2", "2", "dz=0.03", "--simulate")
    assert code == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [float(row["heel_deg"]) for row in rows] == [0.0, 2.0]
    for row in rows:
        field = effective_field(heel_rad=math.radians(float(row["heel_deg"])))
        assert float(row["phi2_sim_deg"]) == pytest.approx(simulate_bump(STANDARD, 0.03, field=field).phi2_deg,
                                                           abs=1e-4)
        assert float(row["phi2_deg"]) - 0.6 <= float(row["phi2_sim_deg"]) <= float(row["phi2_deg"]) + 0.05
