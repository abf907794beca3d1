"""The multibody bump model (sec. 2.9, eq. 27–31) against the analytic model and physics."""

import math

import numpy as np
import pytest

from rollover_core.assessment import tilt_curve as analytic_curve
from rollover_core.bump import bump_response, tilt_angle
from rollover_core.conditions import LEVEL_FIELD
from rollover_core.critical import critical_bump_height
from rollover_core.errors import InputError
from rollover_core.geometry import delta_theta, height_reserve, rotate
from rollover_core.rigid_unit import GRAVITY, thesis_unit
from rollover_core.simulation import (
    ContactLaw,
    GroundProfile,
    SolverSettings,
    initial_state,
    simulate,
    simulate_bump,
)
from rollover_core.simulation import dynamics, tilt_curve
from rollover_core.simulation.ground import ground_segments

from .test_assessment import CARGO
from .test_unit import HOUCON_40
from rollover_core.statics import normal_forces

STANDARD = thesis_unit()
# Damping and friction off: the contact is a pure spring, the system conservative.
CONSERVATIVE = ContactLaw(damping_ns_per_m=0.0, breakaway_coefficient=0.0)
SOFT_LIGHT = ContactLaw.with_damping_ratio(STANDARD, 0.1, 15_000.0)


def rigid_impact_phi2(unit, d):
    """ϕ2 for perfectly rigid ground and a plastic impact that conserves angular momentum.

    Rotation 0–1 about A–C as in eq. 14–16; at impact the impulses act at B and C, both on
    the new axis B–C, so the angular momentum about B–C is kept: ω₁₂ = (û_BCᵀ J û_AC) ω₁ /
    (û_BCᵀ J û_BC) with J the inertia about C. This is what the simulation must approach as
    the tyres get stiff; it is written out independently of the simulation code.
    """
    r_B, r_C, r_G = (np.array(v) for v in (unit.r_B_m, unit.r_C_m, unit.r_G_m))
    masses = [(unit.mass_A_kg, np.zeros(3)), (unit.mass_B_kg, r_B), (unit.mass_G_kg, r_G)]
    inertia_C = np.array(unit.inertia_G_kgm2, dtype=float)
    for mass, position in masses:
        s = position - r_C
        inertia_C += mass * (s @ s * np.eye(3) - np.outer(s, s))
    u_AC = r_C / np.linalg.norm(r_C)
    theta = delta_theta(u_AC, r_B, -d)
    r_B1, r_G1 = rotate(r_B, u_AC, theta), rotate(r_G, u_AC, theta)
    omega1_sq = 2 * GRAVITY * (unit.mass_G_kg * (r_G[2] - r_G1[2]) + unit.mass_B_kg * d) / (u_AC @ inertia_C @ u_AC)
    turn = np.column_stack([rotate(e, u_AC, theta) for e in np.eye(3)])
    inertia_1 = turn @ inertia_C @ turn.T
    u_BC = (r_C - r_B1) / np.linalg.norm(r_C - r_B1)
    energy = 0.5 * omega1_sq * (u_BC @ inertia_1 @ u_AC) ** 2 / (u_BC @ inertia_1 @ u_BC)
    r_BAG1 = (r_G1 - r_B1) * unit.mass_G_kg - r_B1 * unit.mass_A_kg
    lift = energy / GRAVITY
    assert lift < height_reserve(u_BC, r_BAG1)
    r_BAG2 = rotate(r_BAG1, u_BC, delta_theta(u_BC, r_BAG1, lift))
    return math.degrees(tilt_angle(r_C - r_B1, r_BAG2 / (unit.mass_G_kg + unit.mass_A_kg), -r_B1))


# --- against the analytic model ------------------------------------------------------
# docs/model.md, "Reference values for tests": the simulation against the default analytic
# formulation, impulse (angular momentum about B–C conserved through the impact).

STIFF_K_N_PER_M = 3.0e7


def _stiff(unit):
    return ContactLaw.with_damping_ratio(unit, 0.74, STIFF_K_N_PER_M)


@pytest.mark.parametrize(
    "unit, d",
    [(STANDARD, d) for d in (0.02, 0.05, 0.08, 0.10)]
    + [(thesis_unit(Gdisp_x=0.1, rC_z=0.3, rG_y=2.0), d) for d in (0.02, 0.04)]
    + [(thesis_unit(load_w=8.0, rG_z=0.6), d) for d in (0.05, 0.20)],
)
def test_the_kernel_impulse_formulation_is_the_rigid_impact_written_out(unit, d):
    assert bump_response(unit, d, "impulse").phi2_deg == pytest.approx(rigid_impact_phi2(unit, d), abs=1e-9)


@pytest.mark.parametrize("d", [0.02, 0.05, 0.08, 0.10])
def test_very_stiff_contact_converges_to_impulse(d):
    simulated = simulate_bump(STANDARD, d, contact=_stiff(STANDARD), run_length_s=1.5)
    assert simulated.phi2_deg == pytest.approx(bump_response(STANDARD, d, "impulse").phi2_deg, abs=0.02)


@pytest.mark.parametrize(
    "variables, d, run_length_s",
    [({"rG_z": 2.5}, 0.055, 1.5), ({"Gdisp_x": 0.1}, 0.068, 1.5), ({"load_w": 8.0, "rG_z": 0.6}, 0.20, 3.0)],
)
def test_very_stiff_contact_converges_to_impulse_for_other_setups(variables, d, run_length_s):
    unit = thesis_unit(**variables)
    simulated = simulate_bump(unit, d, contact=_stiff(unit), run_length_s=run_length_s)
    assert not simulated.rollover
    assert simulated.phi2_deg == pytest.approx(bump_response(unit, d, "impulse").phi2_deg, abs=0.02)


@pytest.mark.parametrize("d", [0.02, 0.04, 0.06, 0.08, 0.09, 0.10])
def test_standard_contact_stays_just_below_impulse(d):
    # The tyres give way and their dampers take energy: never more than 0.05° above.
    simulated = simulate_bump(STANDARD, d)
    analytic = bump_response(STANDARD, d, "impulse")
    assert not simulated.rollover
    assert analytic.phi2_deg - 0.6 <= simulated.phi2_deg <= analytic.phi2_deg + 0.05


def test_soft_lightly_damped_tyres_tilt_more_near_ten_centimetres():
    simulated = simulate_bump(STANDARD, 0.10, contact=SOFT_LIGHT)
    analytic = bump_response(STANDARD, 0.10, "impulse")
    assert not simulated.rollover and not analytic.rollover
    assert 2.0 <= simulated.phi2_deg - analytic.phi2_deg <= 6.0


def test_soft_lightly_damped_tyres_roll_over_about_a_centimetre_earlier():
    assert not bump_response(STANDARD, 0.105, "impulse").rollover
    simulated = simulate_bump(STANDARD, 0.105, contact=SOFT_LIGHT)
    assert simulated.rollover and simulated.rollover_side == "B"
    assert simulated.phi2_deg == 90.0
    assert simulated.phi_rad[-1] > math.pi / 2  # detected by the crossing, not saturation
    survives, rolls = 0.09, 0.105
    assert not simulate_bump(STANDARD, survives, contact=SOFT_LIGHT).rollover
    while rolls - survives > 2e-4:
        middle = 0.5 * (survives + rolls)
        if simulate_bump(STANDARD, middle, contact=SOFT_LIGHT).rollover:
            rolls = middle
        else:
            survives = middle
    earlier_m = critical_bump_height(STANDARD, "impulse") - rolls
    assert 0.005 <= earlier_m <= 0.015


def test_large_bump_rolls_over_and_stops_at_the_crossing():
    result = simulate_bump(STANDARD, 0.15)
    assert result.rollover and result.rollover_side == "B"
    assert result.time_s[-2] <= result.t_peak_s <= result.time_s[-1] < 2.0
    assert result.phi_rad[-2] <= math.pi / 2 < result.phi_rad[-1]


def test_run_past_rollover_keeps_the_signed_tilt_growing_beyond_ninety_degrees():
    result = simulate_bump(STANDARD, 0.15, stop_at_rollover=False, run_length_s=1.5)
    assert result.rollover
    assert result.phi_rad.max() > math.radians(100.0)


def test_the_tilt_at_rest_is_the_analytic_phi0():
    result = simulate_bump(STANDARD, 0.0, run_length_s=0.1)
    assert math.degrees(result.phi_rad[0]) == pytest.approx(bump_response(STANDARD, 0.0).phi0_deg, abs=1e-9)
    assert result.phi2_deg == pytest.approx(71.39, abs=0.005)


def test_observed_tilt_equals_the_analytic_tilt_for_any_orientation():
    rng = np.random.default_rng(3)
    unit = thesis_unit(Gdisp_x=0.1, rG_y=2.0, rC_z=0.3)
    params = dynamics.pack_params(unit, ContactLaw(), LEVEL_FIELD)
    r_C = np.array(unit.r_C_m)
    for _ in range(20):
        y = initial_state(rng.normal(scale=0.3, size=3))
        q = y[:4]
        turn = np.array([rotate(e, q[1:] / np.linalg.norm(q[1:]), 2 * math.atan2(np.linalg.norm(q[1:]), q[0]))
                         for e in np.eye(3)]).T
        A, B, G = (r_C + turn @ (np.array(p) - r_C) for p in ((0.0, 0.0, 0.0), unit.r_B_m, unit.r_G_m))
        observed = np.empty(3)
        aux = np.zeros(dynamics.N_AUX)
        dynamics.observe(y, params, aux, observed)
        m_G, m_A, m_B = unit.mass_G_kg, unit.mass_A_kg, unit.mass_B_kg
        expected_B = tilt_angle(r_C - B, (m_G * (G - B) + m_A * (A - B)) / (m_G + m_A), A - B)
        expected_A = tilt_angle(r_C - A, (m_G * (G - A) + m_B * (B - A)) / (m_G + m_B), B - A)
        assert observed[0] == pytest.approx(float(expected_B), abs=1e-12)
        assert observed[1] == pytest.approx(float(expected_A), abs=1e-12)


def test_bump_under_A_is_the_mirror_of_the_bump_under_B():
    unit = thesis_unit(Gdisp_x=0.08, rG_y=2.0)
    under_A = simulate_bump(unit, 0.06, side="A")
    mirrored = simulate_bump(unit.mirrored(), 0.06, side="B")
    assert under_A.phi2_deg == pytest.approx(mirrored.phi2_deg, abs=1e-3)
    assert under_A.t_peak_s == pytest.approx(mirrored.t_peak_s, abs=2e-3)
    assert under_A.normal_force_A_n[0] == pytest.approx(mirrored.normal_force_B_n[0], rel=1e-12)


# --- conservation and equilibrium ----------------------------------------------------

def test_without_damping_friction_or_bump_the_unit_stays_at_rest():
    result = simulate(STANDARD, contact=CONSERVATIVE, run_length_s=2.0)
    rotation = 2.0 * np.arcsin(np.linalg.norm(result.state[:, 1:4], axis=1))
    assert result.time_s[-1] == pytest.approx(2.0)
    assert rotation.max() < 1e-6
    assert np.abs(result.phi_rad - result.phi_rad[0]).max() < 1e-6


@pytest.mark.parametrize("tilt_rad", [1e-3, 2e-2])  # B stays on the ground / bounces off it
def test_without_damping_and_friction_energy_is_conserved(tilt_rad):
    result = simulate(STANDARD, contact=CONSERVATIVE, run_length_s=2.0, initial_rotation_rad=(0.0, tilt_rad, 0.0))
    at_rest = simulate(STANDARD, contact=CONSERVATIVE, run_length_s=0.01).energy_j[0]
    energy = result.energy_j
    motion = energy[0] - at_rest
    assert motion > 0.0
    # Relative to the total energy as asked, and far tighter: relative to the motion.
    assert np.abs(energy - energy[0]).max() < 1e-4 * abs(energy[0])
    assert np.abs(energy - energy[0]).max() < 1e-4 * motion
    assert np.ptp(result.phi_rad) > 1e-4  # it does move


def test_damping_removes_energy():
    result = simulate(STANDARD, run_length_s=1.0, initial_rotation_rad=(0.0, 2e-2, 0.0))
    assert np.all(np.diff(result.energy_j) <= 1e-9)
    assert result.energy_j[-1] < result.energy_j[0] - 1.0


@pytest.mark.parametrize("variables", [{}, {"Gdisp_x": 0.15, "rG_y": 3.0, "sup_m": 4.0}])
def test_normal_forces_at_rest_equal_the_statics(variables):
    unit = thesis_unit(**variables)
    n_a, n_b, _ = normal_forces(unit)
    # Disturbed, then left to settle: the forces return to eq. 39–41.
    result = simulate(unit, run_length_s=3.0, initial_rotation_rad=(0.0, 5e-3, 0.0))
    assert result.normal_force_A_n[0] != pytest.approx(n_a, rel=1e-2)
    assert result.normal_force_A_n[-1] == pytest.approx(n_a, rel=1e-4)
    assert result.normal_force_B_n[-1] == pytest.approx(n_b, rel=1e-4)
    undisturbed = simulate(unit, run_length_s=0.5)
    assert undisturbed.normal_force_A_n == pytest.approx(n_a, rel=1e-9)
    assert undisturbed.normal_force_B_n == pytest.approx(n_b, rel=1e-9)


# --- numerics ------------------------------------------------------------------------

def test_result_converges_with_the_tolerance():
    loose = simulate_bump(STANDARD, 0.08)
    tight = simulate_bump(STANDARD, 0.08, solver=SolverSettings(rtol=1e-10, atol=1e-12, max_step_s=1e-3))
    assert loose.phi2_deg == pytest.approx(tight.phi2_deg, abs=1e-3)
    assert loose.t_peak_s == pytest.approx(tight.t_peak_s, abs=2e-3)


def _regime(aux, side):
    """"airborne" (no normal force), "sticking" (friction below v_th) or "sliding"."""
    if aux[dynamics.AUX_FZ_A + side] == 0.0:
        return "airborne"
    at_threshold = 0.8 + 0.2 * math.exp(-10.0 * 1e-4) + 4.0 * 1e-4
    friction = aux[dynamics.AUX_FRICTION_A + side] / aux[dynamics.AUX_FZ_A + side]
    return "sticking" if friction < at_threshold * (1.0 - 1e-9) else "sliding"


def test_the_jacobian_is_that_of_the_right_hand_side_in_every_contact_regime():
    # Central differences of rhs against dynamics.jacobian, at states where neither wheel
    # changes regime within the difference stencil; the ground moves, so ∂f/∂t counts.
    field = (0.4, -1.2, -9.7)
    params = dynamics.pack_params(STANDARD, ContactLaw(), field)
    rng = np.random.default_rng(7)
    seen = {"airborne": 0, "sticking": 0, "sliding": 0}

    def f(y, ground):
        dydt, aux = np.empty(dynamics.N_STATE), np.empty(dynamics.N_AUX)
        dynamics.rhs(y, params, ground, dydt, aux)
        return dydt, aux

    checked = 0
    while checked < 300:
        y = np.concatenate([[1.0], rng.normal(0.0, 0.05, 3), rng.normal(0.0, 0.3, 3)])
        y[:4] *= rng.uniform(0.95, 1.05)
        if checked % 2 == 0:
            y[4:] *= 1e-5  # slow enough to stick
        _, aux = f(y, np.zeros(4))
        ground = np.array([aux[dynamics.AUX_Z_A] + rng.normal(0.002, 0.004), rng.normal(0.0, 0.2),
                           aux[dynamics.AUX_Z_B] + rng.normal(0.002, 0.004), rng.normal(0.0, 0.2)])
        dydt, aux = f(y, ground)
        regimes = [_regime(aux, side) for side in (0, 1)]
        jac, dfdt = np.empty((7, 7)), np.empty(7)
        dynamics.jacobian(y, params, ground, jac, dfdt, np.empty((dynamics.N_DIRECTIONS, 6)))
        numeric = np.empty((7, 8))
        for j in range(8):
            step = 1e-7 * max(abs(y[j]), 1e-2) if j < 7 else 1e-7
            shift = np.zeros(7)
            ground_shift = np.zeros(4)
            if j < 7:
                shift[j] = step
            else:
                ground_shift[[0, 2]] = ground[[1, 3]] * step
            up, aux_up = f(y + shift, ground + ground_shift)
            down, aux_down = f(y - shift, ground - ground_shift)
            if any(_regime(a, side) != regimes[side] for a in (aux_up, aux_down) for side in (0, 1)):
                break
            numeric[:, j] = (up - down) / (2.0 * step)
        else:
            scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-12
            np.testing.assert_allclose(np.column_stack([jac, dfdt]) / scale, numeric / scale, atol=1e-5)
            for regime in regimes:
                seen[regime] += 1
            checked += 1
    assert min(seen.values()) >= 30, seen


def test_compiled_rosenbrock_agrees_with_plain_python_under_lsoda():
    fast = simulate_bump(STANDARD, 0.06)
    reference = simulate_bump(STANDARD, 0.06, method="lsoda")
    assert fast.method == "rosenbrock" and reference.method == "lsoda"
    assert fast.phi2_deg == pytest.approx(reference.phi2_deg, abs=2e-3)
    assert np.interp(0.3, fast.time_s, fast.normal_force_A_n) == pytest.approx(
        np.interp(0.3, reference.time_s, reference.normal_force_A_n), rel=1e-3)


def test_lsoda_path_stops_at_rollover_too():
    result = simulate_bump(STANDARD, 0.15, method="lsoda")
    assert result.rollover and result.rollover_side == "B" and result.phi2_deg == 90.0


# --- results -------------------------------------------------------------------------

def test_time_series_and_summary():
    result = simulate_bump(STANDARD, 0.05)
    n = result.time_s.size
    for series in (result.phi_rad, result.normal_force_A_n, result.normal_force_B_n,
                   result.wheel_height_A_m, result.wheel_height_B_m, result.ground_height_B_m):
        assert series.shape == (n,)
    assert np.all(np.diff(result.time_s) > 0) and result.time_s[-1] == pytest.approx(2.0)
    n_a, n_b, _ = normal_forces(STANDARD)
    k = result.contact.stiffness_n_per_m
    assert result.ground_height_B_m[-1] == pytest.approx(n_b / k - 0.05)
    # B leaves the ground after the drop, lands, and ends loaded below the old level.
    assert result.normal_force_B_n[1] == 0.0
    # Settled: the wheel sits below the ground by its load over k (eq. 27 without motion).
    assert result.wheel_height_B_m[-1] == pytest.approx(
        result.ground_height_B_m[-1] - result.normal_force_B_n[-1] / k, abs=1e-5)
    assert result.normal_force_A_n[-1] + result.normal_force_B_n[-1] == pytest.approx(n_a + n_b, rel=0.05)
    peak = int(np.argmax(result.phi_rad))
    assert result.t_peak_s == pytest.approx(result.time_s[peak], abs=3e-3)
    assert result.phi2_deg >= math.degrees(result.phi_rad.max()) - 1e-9
    summary = result.summary()
    assert summary["k"] == 3e5 and summary["c"] == 5477.0
    assert summary["zeta_eff"] == pytest.approx(0.74, abs=0.005)
    assert summary["rollover"] is False


# --- ground profiles -----------------------------------------------------------------

def test_ground_profile_steps_ramps_and_functions():
    bump = GroundProfile.step(-0.05)
    assert bump(-1.0) == 0.0 and bump(0.0) == -0.05 and bump(3.0) == -0.05
    twice = GroundProfile.steps([-0.05, -0.05], [0.0, 0.4])
    assert twice(0.2) == -0.05 and twice(0.4) == -0.10
    ramp = GroundProfile.ramp(0.04, start_s=0.1, duration_s=0.2)
    assert ramp.segment_at(0.2) == pytest.approx((0.02, 0.2))
    assert ramp.segment_at(0.5) == pytest.approx((0.04, 0.0))
    sampled = GroundProfile.from_function(lambda t: 0.01 * t, 1.0, 0.25)
    assert sampled(0.6) == pytest.approx(0.006)


def test_ground_segments_merge_both_sides():
    times, ground = ground_segments(GroundProfile.step(-0.05, 0.3), GroundProfile.ramp(0.02, 0.1, 0.4),
                                    0.0, 1.0, 0.001, 0.002)
    assert times.tolist() == [0.0, 0.1, 0.3, 0.5, 1.0]
    assert ground[2].tolist() == pytest.approx([0.001 - 0.05, 0.0, 0.002 + 0.01, 0.05])


def test_two_level_changes_and_an_edge_driven_up_need_no_core_change():
    # Front and rear wheel pair over the same edge: the second drop starts from a tilt.
    one = simulate_bump(STANDARD, 0.05)
    two = simulate(STANDARD, ground_B=GroundProfile.steps([-0.05, -0.05], [0.0, 0.35]))
    # The record starts just after the first drop.
    assert two.ground_height_B_m[-1] == pytest.approx(two.ground_height_B_m[0] - 0.05)
    assert two.phi2_deg > one.phi2_deg + 1.0
    # An edge driven up under B over 50 ms: B is lifted and ends on the raised ground.
    up = simulate(STANDARD, ground_B=GroundProfile.ramp(0.05, 0.0, 0.05), tilt_side="A")
    assert up.wheel_height_B_m[-1] == pytest.approx(0.05, abs=2e-3)
    assert up.phi2_deg > bump_response(STANDARD, 0.0).phi0_deg + 1.0
    # A plain function of time works too.
    func = simulate(STANDARD, ground_B=lambda t: -0.05 if t >= 0.0 else 0.0, run_length_s=1.0)
    assert func.phi2_deg == pytest.approx(one.phi2_deg, abs=0.05)


# --- validation ----------------------------------------------------------------------

@pytest.mark.parametrize("make, field", [
    (lambda: ContactLaw(stiffness_n_per_m=0.0), "stiffness_n_per_m"),
    (lambda: ContactLaw(damping_ns_per_m=-1.0), "damping_ns_per_m"),
    (lambda: ContactLaw(coulomb_level=1.5), "coulomb_level"),
    (lambda: ContactLaw(velocity_threshold_m_per_s=0.0), "velocity_threshold_m_per_s"),
    (lambda: ContactLaw(breakaway_coefficient=float("nan")), "breakaway_coefficient"),
    (lambda: ContactLaw.with_damping_ratio(STANDARD, -0.1), "zeta_eff"),
    (lambda: ContactLaw.with_damping_ratio(STANDARD, 0.5, stiffness_n_per_m=-3.0), "k"),
    (lambda: SolverSettings(rtol=0.0), "rtol"),
    (lambda: simulate_bump(STANDARD, -0.01), "dz"),
    (lambda: simulate_bump(STANDARD, 0.05, side="C"), "side"),
    (lambda: simulate_bump(STANDARD, 0.05, run_length_s=0.0), "run_length_s"),
    (lambda: simulate_bump(STANDARD, 0.05, method="euler"), "method"),
    (lambda: simulate(STANDARD, ground_B="bumpy"), "ground_B"),
    (lambda: simulate(STANDARD, initial_rotation_rad=(0.0, 1.0)), "initial_rotation_rad"),
    (lambda: simulate(thesis_unit(rG_y=11.0)), "unit"),
    (lambda: GroundProfile((0.0, 1.0, 0.5), (0.0, 0.1, 0.2)), "ground"),
    (lambda: simulate_bump(STANDARD, 0.05, solver=SolverSettings(max_steps=10)), "max_steps"),
])
def test_invalid_input_names_the_parameter(make, field):
    with pytest.raises(InputError) as caught:
        make()
    assert caught.value.field == field


# --- command line --------------------------------------------------------------------

def run_cli(capsys, *argv):
    from rollover_core.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_json_has_the_documented_keys(capsys):
    import json

    code, out, _ = run_cli(capsys, "simulate", "--json")
    data = json.loads(out)
    assert code == 0
    assert set(data) == {"phi2_deg", "t_peak_s", "rollover", "k", "c", "zeta_eff"}
    assert data["phi2_deg"] == pytest.approx(simulate_bump(STANDARD, 0.05).phi2_deg, abs=1e-9)
    assert data["k"] == 3e5 and data["c"] == 5477.0 and data["zeta_eff"] == pytest.approx(0.737, abs=1e-3)
    assert data["rollover"] is False and 0.3 < data["t_peak_s"] < 0.7


def test_simulate_takes_variables_and_the_contact(capsys):
    import json

    code, out, _ = run_cli(capsys, "simulate", "--json", "dz=0.1", "k=15000", "zeta_eff=0.1")
    data = json.loads(out)
    assert code == 0 and data["k"] == 15000 and data["c"] == pytest.approx(166.1, abs=0.05)
    assert data["zeta_eff"] == pytest.approx(0.1)
    assert data["phi2_deg"] == pytest.approx(simulate_bump(STANDARD, 0.1, contact=SOFT_LIGHT).phi2_deg, abs=1e-9)
    code, out, _ = run_cli(capsys, "simulate", "--json", "--side", "A", "Gdisp_x=0.05", "c=3000", "dz=0.2")
    data = json.loads(out)
    assert data["rollover"] is True and data["c"] == 3000.0 and data["phi2_deg"] == 90.0


def test_simulate_text_output(capsys):
    code, out, _ = run_cli(capsys, "simulate", "rG_z=1.0", "--run-length", "1.0")
    assert code == 0 and "phi2" in out and "t_peak" in out and "zeta_eff" in out


@pytest.mark.parametrize("argv, words", [
    (["simulate", "c=10", "zeta_eff=0.5"], "not both"),
    (["simulate", "k=-5"], "k:"),
    (["simulate", "c=-5"], "c:"),
    (["simulate", "zeta_eff=soft"], "not a number"),
    (["simulate", "height=3"], "unknown variable"),
    (["simulate", "--run-length", "0"], "run-length"),
    (["simulate", "--side", "C"], "invalid choice"),
    (["sweep", "dz", "0", "0.1", "3", "k=1e5"], "need --simulate"),
])
def test_simulate_bad_input_gets_one_line_and_status_2(capsys, argv, words):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_sweep_with_simulation_adds_the_column_and_the_curve(capsys, tmp_path):
    import csv
    import io

    svg = tmp_path / "sweep.svg"
    code, out, _ = run_cli(capsys, "sweep", "dz", "0.02", "0.12", "3", "--simulate", "--svg", str(svg))
    rows = list(csv.DictReader(io.StringIO(out)))
    assert code == 0 and len(rows) == 3
    assert list(rows[0]) == ["dz", "phi1_deg", "phi2_deg", "rollover", "phi2_sim_deg", "rollover_sim"]
    assert float(rows[0]["phi2_sim_deg"]) == pytest.approx(simulate_bump(STANDARD, 0.02).phi2_deg, abs=1e-4)
    assert rows[-1]["rollover_sim"] == "true" and rows[0]["rollover_sim"] == "false"
    text = svg.read_text()
    assert "simulation" in text and text.count("<path") > 4


def test_trailer_tilt_curve_follows_the_analytic_curve_on_stiff_tyres():
    heights = [0.0, 0.04, 0.08, 0.2]
    simulated = tilt_curve(HOUCON_40, CARGO, heights, side="left")
    analytic = analytic_curve(HOUCON_40, CARGO, heights)
    assert simulated["bump_height_m"] == heights
    assert simulated["rollover"] == [False, False, False, True]
    assert simulated["phi2_deg"][3] == 90.0
    for sim, ana in zip(simulated["phi2_deg"][:3], analytic.phi2_left_deg[:3]):
        assert abs(sim - ana) < 1.0
    assert simulated["phi2_deg"][0] < simulated["phi2_deg"][1] < simulated["phi2_deg"][2]


def test_trailer_tilt_curve_validates_its_inputs():
    with pytest.raises(InputError) as error:
        tilt_curve(HOUCON_40, CARGO, [0.05], side="up")
    assert error.value.field == "side"
    with pytest.raises(InputError) as error:
        tilt_curve(HOUCON_40, CARGO, [-0.05])
    assert error.value.field == "bump_heights_m"
