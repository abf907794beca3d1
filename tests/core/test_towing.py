"""Towing over a sequence of level changes, the critical towing speed and the roll mode."""

import concurrent.futures
import json
import math
import os
import select
import signal

import numpy as np
import pytest

from rollover_core.conditions import LEVEL_FIELD, effective_field
from rollover_core.errors import InputError
from rollover_core.rigid_unit import thesis_unit
from rollover_core.simulation import (
    ContactLaw,
    RoadProfile,
    critical_towing_speed,
    roll_mode,
    roll_period_s,
    simulate,
    simulate_bump,
    towing_run,
    trailer_contact,
)
from rollover_core.simulation import dynamics
from rollover_core.unit import Cargo, assemble_unit

from .test_unit import HOUCON_40

STANDARD = thesis_unit()
# The README's 60 t generator on the Houcon 40 ft, on the trailer's own tyres (docs/model.md).
GENERATOR = assemble_unit(HOUCON_40, Cargo(mass_kg=60000.0, length_m=6.0, width_m=2.5, height_m=3.0,
                                           cg_lateral_offset_m=0.0, cg_from_rear_m=5.0,
                                           cg_height_above_deck_m=1.5))
GENERATOR_TYRES = trailer_contact(HOUCON_40)
KMH = 3.6


def undulations(depth_m, spacing_m, count, start_m=1.0):
    """Down by ``depth_m`` and back up half a spacing later, ``count`` times."""
    distances, heights = [0.0], [0.0]
    for i in range(count):
        down = start_m + i * spacing_m
        distances += [down, down, down + spacing_m / 2, down + spacing_m / 2]
        heights += [0.0, -depth_m, -depth_m, 0.0]
    return RoadProfile(tuple(distances), tuple(heights))


# --- road profiles ---------------------------------------------------------------------

def test_a_road_profile_driven_at_a_speed_is_the_ground_against_time():
    profile = RoadProfile((0.0, 2.0, 2.0, 3.0, 4.0), (0.0, 0.0, -0.05, -0.05, 0.0))
    ground = profile.at_speed(2.0)
    assert ground.times_s == (0.0, 1.0, 1.0, 1.5, 2.0)
    assert ground(0.99) == 0.0 and ground(1.0) == -0.05 and ground(1.75) == pytest.approx(-0.025)
    assert ground(-1.0) == 0.0 and ground(9.0) == 0.0
    assert profile.length_m == 4.0
    steps = RoadProfile.steps([-0.03, -0.02], [1.0, 2.8])
    assert steps.distances_m == (0.0, 1.0, 1.0, 2.8, 2.8)
    assert steps.heights_m == (0.0, 0.0, -0.03, -0.03, -0.05)
    assert RoadProfile.level().length_m == 0.0


@pytest.mark.parametrize("distances, heights, words", [
    ((), (), "at least one"),
    ((0.0, 1.0), (0.0,), "as many"),
    ((0.0, 1.0), (0.02, 0.0), "start level"),
    ((-1.0, 1.0), (0.0, 0.0), "negative"),
    ((0.0, 2.0, 1.0), (0.0, 0.0, 0.0), "must not decrease"),
    ((0.0, 1.0, 1.0, 1.0), (0.0, 0.0, -0.1, -0.2), "exactly two"),
    ((0.0, float("inf")), (0.0, 0.0), "finite"),
])
def test_a_bad_road_profile_is_refused(distances, heights, words):
    with pytest.raises(InputError) as caught:
        RoadProfile(distances, heights)
    assert caught.value.field == "road_profile" and words in caught.value.reason


def test_the_tyre_force_follows_the_motion_of_the_ground_and_never_pulls():
    # Eq. 27 on moving ground: F_z = k δ + c (ż_ground − ż_wheel), and 0 where that is < 0.
    contact = ContactLaw()
    params = dynamics.pack_params(STANDARD, contact, LEVEL_FIELD)
    at_rest = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    dydt, aux = np.empty(dynamics.N_STATE), np.empty(dynamics.N_AUX)
    dynamics.rhs(at_rest, params, np.array([0.002, 0.3, 0.001, 0.0]), dydt, aux)
    assert aux[dynamics.AUX_FZ_A] == pytest.approx(3e5 * 0.002 + 5477.0 * 0.3)
    assert aux[dynamics.AUX_FZ_B] == pytest.approx(3e5 * 0.001)
    dynamics.rhs(at_rest, params, np.array([0.002, -0.2, 0.001, 0.0]), dydt, aux)
    assert aux[dynamics.AUX_FZ_A] == 0.0  # the ground falls away faster than the spring follows
    # The same through a whole run: a 5 cm rise under B over 0.2 m at 5 km/h.
    run = towing_run(STANDARD, None, RoadProfile((0.0, 1.0, 1.2), (0.0, 0.0, 0.05)), 5.0 / KMH).simulation
    rising = (run.time_s > 1.0 / (5.0 / KMH) + 0.01) & (run.time_s < 1.2 / (5.0 / KMH) - 0.01)
    compression = run.ground_height_B_m - run.wheel_height_B_m
    rate = np.gradient(compression, run.time_s)
    loaded = rising & (compression > 0.0)
    expected = np.maximum(3e5 * compression + 5477.0 * rate, 0.0)
    assert loaded.sum() > 10
    np.testing.assert_allclose(run.normal_force_B_n[loaded], expected[loaded], rtol=0.05, atol=5.0)


# --- one level change is the bump ----------------------------------------------------

@pytest.mark.parametrize("speed_kmh", [1.0, 7.0, 20.0])
@pytest.mark.parametrize("unit, contact, d", [(STANDARD, None, 0.05), (STANDARD, None, 0.09),
                                              (GENERATOR, GENERATOR_TYRES, 0.05)])
def test_a_single_step_reproduces_the_single_drop_at_any_speed(unit, contact, d, speed_kmh):
    single = simulate_bump(unit, d, contact=contact, run_length_s=3.0)
    towed = towing_run(unit, None, RoadProfile.steps([-d], [1.5]), speed_kmh / KMH, contact)
    assert not towed.rollover
    assert towed.phi_max_deg == pytest.approx(single.phi2_deg, abs=1e-4)  # docs/model.md asks 0.1°
    assert towed.t_peak_s == pytest.approx(1.5 / (speed_kmh / KMH) + single.t_peak_s, abs=0.01)
    assert towed.time_s[-1] == pytest.approx(1.5 / (speed_kmh / KMH) + 3.0)


def test_a_step_that_rolls_the_unit_over_gives_ninety_degrees_at_the_crossing():
    single = simulate_bump(STANDARD, 0.15)
    towed = towing_run(STANDARD, None, RoadProfile.steps([-0.15], [1.0]), 2.0)
    assert towed.rollover and towed.phi_max_deg == 90.0
    assert towed.t_peak_s == pytest.approx(0.5 + single.t_peak_s, abs=2e-3)
    assert towed.phi_rad[-1] > math.pi / 2 >= towed.phi_rad[-2]


def test_the_tilt_is_the_larger_of_both_axes_so_a_rise_under_B_tilts_toward_A():
    rise = RoadProfile((0.0, 1.0, 1.2), (0.0, 0.0, 0.05))
    towed = towing_run(STANDARD, None, rise, 5.0 / KMH)
    run = towed.simulation
    assert run.phi_A_rad.max() > run.phi_B_rad.max()
    assert towed.phi_max_deg == pytest.approx(math.degrees(run.phi_A_rad.max()), abs=1e-3)
    assert towed.phi_max_deg > math.degrees(run.phi_A_rad[0]) + 1.0
    # Mirrored: the same rise under A, of the mirrored unit, is the same run.
    mirrored = towing_run(STANDARD.mirrored(), rise, None, 5.0 / KMH)
    assert mirrored.phi_max_deg == pytest.approx(towed.phi_max_deg, abs=1e-3)


def test_the_run_lasts_to_the_profiles_end_plus_three_seconds_unless_given():
    towed = towing_run(STANDARD, RoadProfile.steps([-0.01], [4.0]), RoadProfile.steps([-0.02], [1.0]), 2.0)
    assert towed.time_s[-1] == pytest.approx(4.0 / 2.0 + 3.0)
    short = towing_run(STANDARD, None, RoadProfile.steps([-0.02], [1.0]), 2.0, duration_s=0.4)
    assert short.time_s[-1] == pytest.approx(0.4)  # before the drop at 0.5 s
    assert short.phi_max_deg == pytest.approx(math.degrees(short.phi_rad[0]), abs=1e-9)


def test_towing_in_a_field_heel_toward_B_raises_the_tilt_of_a_drop_under_B():
    drop = RoadProfile.steps([-0.04], [1.0])
    level = towing_run(STANDARD, None, drop, 3.0)
    heeled = towing_run(STANDARD, None, drop, 3.0, field=effective_field(heel_rad=math.radians(1.5)))
    assert heeled.phi_max_deg > level.phi_max_deg + 1.0
    assert heeled.simulation.field_m_per_s2 == effective_field(heel_rad=math.radians(1.5))


# --- sequences (docs/model.md) ----------------------------------------------------------------

def test_the_generator_is_rocked_most_a_little_slower_than_its_roll_period():
    period = roll_period_s(GENERATOR, GENERATOR_TYRES)
    speed = 5.0 / KMH
    tilt = {ratio: towing_run(GENERATOR, None, undulations(0.025, ratio * period * speed, 3), speed,
                              GENERATOR_TYRES).phi_max_deg
            for ratio in (0.7, 1.0, 1.14, 1.5)}
    assert max(tilt, key=tilt.get) == 1.14
    single = towing_run(GENERATOR, None, undulations(0.025, 1.0, 1), speed, GENERATOR_TYRES).phi_max_deg
    assert tilt[1.14] > single + 4.0


def test_the_generator_figures_of_model_md():
    speed = 5.0 / KMH
    three = towing_run(GENERATOR, None, undulations(0.025, 1.8 * speed, 3), speed, GENERATOR_TYRES)
    single = towing_run(GENERATOR, None, RoadProfile.steps([-0.05], [1.0]), speed, GENERATOR_TYRES)
    assert three.phi_max_deg == pytest.approx(85.4, abs=0.05)
    assert single.phi_max_deg == pytest.approx(84.1, abs=0.05)
    assert not three.rollover and not single.rollover


def test_for_two_drops_half_a_metre_apart_the_critical_speed_falls_as_they_deepen():
    speeds = np.linspace(2.0, 20.0, 10) / KMH
    critical = []
    for depth in (0.03, 0.035, 0.045):
        sweep = critical_towing_speed(GENERATOR, None, RoadProfile.steps([-depth, -depth], [1.0, 1.5]), speeds,
                                      GENERATOR_TYRES)
        assert sweep.phi_max_deg.shape == speeds.shape and sweep.speeds_m_per_s.tolist() == speeds.tolist()
        assert np.all(sweep.phi_max_deg[sweep.rollover] == 90.0) and np.all(sweep.phi_max_deg < 90.0001)
        if sweep.critical_speed_m_per_s is not None:
            assert sweep.critical_speed_m_per_s == speeds[np.argmax(sweep.rollover)]
        critical.append(sweep.critical_speed_m_per_s)
    assert critical[0] is None
    assert critical[1] is not None and critical[2] is not None and critical[2] < critical[1]
    assert [round(v * KMH) for v in critical[1:]] == [10, 4]


@pytest.mark.parametrize("unit, contact, profile_b, speeds_kmh", [
    # The seeded stern ramp: a drop at the start, then another 1.8 m on.
    (GENERATOR, GENERATOR_TYRES, RoadProfile((0.0, 0.0, 1.8, 1.8), (0.0, -0.03, -0.03, -0.05)), (1, 4, 5, 13, 20)),
    # Level ground first: the rest before the first drop is what the speeds share.
    (GENERATOR, GENERATOR_TYRES, RoadProfile.steps([-0.03, -0.02], [1.0, 2.8]), (1, 4, 5, 13, 20)),
    # A rise from the start: the ground differs with speed at once, nothing is shared.
    (GENERATOR, GENERATOR_TYRES, RoadProfile((0.0, 0.2, 1.0, 1.0), (0.0, 0.02, 0.02, -0.03)), (1, 5, 20)),
    # At 5 km/h it rolls over on the shared ground; faster, it meets the second drop first.
    (STANDARD, None, RoadProfile((0.0, 0.0, 1.0, 1.0), (0.0, -0.2, -0.2, -0.25)), (5, 20, 400)),
])
def test_each_speed_of_a_sweep_is_its_own_towing_run(unit, contact, profile_b, speeds_kmh):
    field = effective_field(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0))
    speeds = np.array(speeds_kmh, dtype=float) / KMH
    sweep = critical_towing_speed(unit, None, profile_b, speeds, contact, field=field)
    for speed, shared in zip(speeds, sweep.runs):
        alone = towing_run(unit, None, profile_b, speed, contact, field=field)
        assert shared.speed_m_per_s == speed and shared.rollover == alone.rollover
        assert shared.phi_max_deg == pytest.approx(alone.phi_max_deg, abs=1e-4)
        assert shared.t_peak_s == pytest.approx(alone.t_peak_s, abs=2e-3)
        assert shared.time_s[0] == 0.0 and np.all(np.diff(shared.time_s) > 0.0)
        assert shared.simulation.steps_accepted == len(shared.time_s) - 1
        if not alone.rollover:
            assert shared.time_s[-1] == alone.time_s[-1]
    assert sweep.rollover.all() if unit is STANDARD else not sweep.rollover.any()


def test_a_sweep_of_one_speed_takes_the_steps_of_its_towing_run():
    route = RoadProfile((0.0, 0.0, 1.8, 1.8), (0.0, -0.03, -0.03, -0.05))
    shared = critical_towing_speed(GENERATOR, None, route, [5.0 / KMH], GENERATOR_TYRES).runs[0].simulation
    alone = towing_run(GENERATOR, None, route, 5.0 / KMH, GENERATOR_TYRES).simulation
    np.testing.assert_array_equal(shared.time_s, alone.time_s)
    np.testing.assert_array_equal(shared.state, alone.state)
    assert (shared.steps_accepted, shared.steps_rejected) == (alone.steps_accepted, alone.steps_rejected)


def _phi_max_of_sweep(route_b, speeds):
    return [run.phi_max_deg for run in critical_towing_speed(GENERATOR, None, route_b, speeds, GENERATOR_TYRES).runs]


def test_sweeps_at_once_in_several_threads_give_each_its_own_answer():
    """The branches of a sweep run in threads of their own; two requests sweeping at once
    share those threads and must not see each other's runs."""
    routes = [RoadProfile((0.0, 0.0, 1.8, 1.8), (0.0, -0.03, -0.03, -0.05)), RoadProfile.steps([-0.03, -0.02], [1.0, 2.8])]
    speeds = np.array([1.0, 4.0, 5.0, 13.0, 20.0]) / KMH
    alone = [_phi_max_of_sweep(route, speeds) for route in routes]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as requests:
        at_once = list(requests.map(_phi_max_of_sweep, routes * 3, [speeds] * 6))
    assert at_once == alone * 3
    assert alone[0] != alone[1]


def test_the_sweep_runs_on_as_many_threads_as_set():
    from rollover_core.simulation import towing

    route = RoadProfile.steps([-0.03, -0.02], [1.0, 2.8])
    speeds = np.array([1.0, 4.0, 13.0]) / KMH
    on_all_cores = _phi_max_of_sweep(route, speeds)
    try:
        towing.set_branch_threads(1)
        assert towing.branch_threads() == 1 and towing._branch_pool()._max_workers == 1
        assert _phi_max_of_sweep(route, speeds) == on_all_cores
        with pytest.raises(InputError) as error:
            towing.set_branch_threads(0)
        assert error.value.field == "towing_threads"
    finally:
        towing.set_branch_threads(None)
    assert towing.branch_threads() == (os.cpu_count() or 1)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_forked_process_sweeps_with_threads_of_its_own():
    route = RoadProfile.steps([-0.03, -0.02], [1.0, 2.8])
    speeds = np.array([4.0, 13.0]) / KMH
    expected = _phi_max_of_sweep(route, speeds)  # the parent's pool exists from here on
    read, write = os.pipe()
    child = os.fork()
    if child == 0:  # pragma: no cover - the child reports through the pipe
        try:
            os.write(write, json.dumps(_phi_max_of_sweep(route, speeds)).encode())
        finally:
            os._exit(0)
    os.close(write)
    # A child that waits for threads it does not have never answers: give it a minute.
    answered, _, _ = select.select([read], [], [], 60.0)
    if not answered:
        os.kill(child, signal.SIGKILL)
    with os.fdopen(read) as answer:
        reported = answer.read() if answered else ""
    os.waitpid(child, 0)
    assert answered and json.loads(reported) == expected


# --- roll mode ---------------------------------------------------------------------------

def test_roll_periods_and_damping_of_model_md():
    generator = roll_mode(GENERATOR, GENERATOR_TYRES)
    assert generator.period_s == pytest.approx(1.58, abs=0.005)
    assert generator.damping_ratio == pytest.approx(0.04, abs=0.005)
    assert roll_period_s(STANDARD) == pytest.approx(0.26, abs=0.005)
    assert roll_mode(STANDARD).period_s > roll_mode(STANDARD).natural_period_s
    assert roll_mode(STANDARD).axis == pytest.approx((0.0, -1.0, 0.0))


@pytest.mark.parametrize("unit", [STANDARD, thesis_unit(rC_z=0.4, Gdisp_x=0.1, rG_y=3.0)])
def test_the_roll_period_is_that_of_a_free_decay_run(unit):
    mode = roll_mode(unit)
    run = simulate(unit, run_length_s=6 * mode.period_s,
                   initial_rotation_rad=tuple(1e-3 * np.array(mode.axis)))
    swing = run.phi_B_rad - run.phi_B_rad[-1]
    # Four crossings: after that the well-damped swing (ζ = 0.23) is too small to time.
    crossings = np.nonzero(np.diff(np.sign(swing)) != 0)[0][:4]
    times = [run.time_s[i] - swing[i] * (run.time_s[i + 1] - run.time_s[i]) / (swing[i + 1] - swing[i])
             for i in crossings]
    assert 2.0 * np.diff(times) == pytest.approx(np.full(len(times) - 1, mode.period_s), rel=2e-3)


def test_the_roll_mode_in_a_field_and_on_soft_tyres():
    heeled = roll_mode(STANDARD, field=effective_field(heel_rad=math.radians(2.0)))
    assert heeled.period_s == pytest.approx(roll_period_s(STANDARD), rel=0.02)
    assert roll_period_s(STANDARD, ContactLaw(stiffness_n_per_m=3e4, damping_ns_per_m=500.0)) > 0.7
    with pytest.raises(InputError) as caught:
        roll_mode(STANDARD, ContactLaw(stiffness_n_per_m=1e3, damping_ns_per_m=0.0))
    assert caught.value.field == "unit"


# --- validation --------------------------------------------------------------------------

@pytest.mark.parametrize("make, field", [
    (lambda: towing_run(STANDARD, None, RoadProfile.level(), 0.0), "speed_m_per_s"),
    (lambda: towing_run(STANDARD, None, ((0, 0), (1, -0.1)), 1.0), "profile_b"),
    (lambda: towing_run(STANDARD, "flat", None, 1.0), "profile_a"),
    (lambda: towing_run(STANDARD, None, None, 1.0, duration_s=-1.0), "duration_s"),
    (lambda: critical_towing_speed(STANDARD, None, None, []), "speeds_m_per_s"),
    (lambda: critical_towing_speed(STANDARD, None, None, [1.0, -2.0]), "speeds_m_per_s"),
    (lambda: critical_towing_speed(STANDARD, None, None, ["fast"]), "speeds_m_per_s"),
])
def test_invalid_towing_input_names_the_parameter(make, field):
    with pytest.raises(InputError) as caught:
        make()
    assert caught.value.field == field


# --- command line ------------------------------------------------------------------------

def run_cli(capsys, *argv):
    from rollover_core.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_drive_json(capsys):
    code, out, err = run_cli(capsys, "drive", "--profile-b", "1:0, 1:-0.05", "--speed-kmh", "7", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"phi_max_deg", "rollover", "t_peak_s", "speed_kmh"}
    expected = towing_run(STANDARD, None, RoadProfile.steps([-0.05], [1.0]), 7.0 / KMH)
    assert data["phi_max_deg"] == pytest.approx(expected.phi_max_deg, abs=1e-9)
    assert data["t_peak_s"] == pytest.approx(expected.t_peak_s, abs=1e-9)
    assert data["rollover"] is False and data["speed_kmh"] == 7.0


def test_drive_takes_both_profiles_conditions_contact_and_duration(capsys):
    code, out, err = run_cli(capsys, "drive", "heel_deg=1", "k=15000", "zeta_eff=0.1", "--profile-a", "0:0,2:0.02",
                             "--profile-b", "0:0,1:0,1:-0.08", "--speed-kmh", "5", "--duration-s", "2.5", "--json")
    assert code == 0, err
    field = effective_field(heel_rad=math.radians(1.0))
    contact = ContactLaw.with_damping_ratio(STANDARD, 0.1, 15_000.0, field=field)
    expected = towing_run(STANDARD, RoadProfile((0.0, 2.0), (0.0, 0.02)), RoadProfile.steps([-0.08], [1.0]),
                          5.0 / KMH, contact, field=field, duration_s=2.5)
    data = json.loads(out)
    assert data["phi_max_deg"] == pytest.approx(expected.phi_max_deg, abs=1e-9)
    assert data["rollover"] is expected.rollover and expected.time_s[-1] == pytest.approx(2.5)


@pytest.mark.parametrize("command", ["drive", "critical-speed"])
def test_profile_a_alone_has_level_ground_under_b(capsys, command):
    argv = [command, "--profile-a", "1:0,1:-0.05", "--json"]
    argv += ["--speed-kmh", "7"] if command == "drive" else ["--speeds-kmh", "7:7:1"]
    code, out, err = run_cli(capsys, *argv)
    assert code == 0, err
    expected = towing_run(STANDARD, RoadProfile.steps([-0.05], [1.0]), None, 7.0 / KMH)
    phi_max_deg = json.loads(out)["phi_max_deg"]
    assert (phi_max_deg if command == "drive" else phi_max_deg[0]) == pytest.approx(expected.phi_max_deg, abs=1e-9)
    assert expected.phi_max_deg > 0.5  # the drop under A tilts the unit


def test_drive_text_reports_the_roll_period(capsys):
    code, out, _ = run_cli(capsys, "drive", "--profile-b", "1:0,1:-0.05", "--speed-kmh", "5")
    assert code == 0 and "phi_max" in out and "roll period    0.260 s" in out


def test_critical_speed_json_and_text(capsys):
    argv = ["critical-speed", "--profile-b", "1:0,1:-0.06,1.5:-0.06,1.5:-0.12", "--speeds-kmh", "1:20:3"]
    code, out, err = run_cli(capsys, *argv, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"critical_speed_kmh", "speeds_kmh", "phi_max_deg"}
    assert data["speeds_kmh"] == [1.0, 10.5, 20.0]
    sweep = critical_towing_speed(STANDARD, None, RoadProfile.steps([-0.06, -0.06], [1.0, 1.5]),
                                  np.array([1.0, 10.5, 20.0]) / KMH)
    assert data["phi_max_deg"] == pytest.approx(sweep.phi_max_deg.tolist(), abs=1e-9)
    assert data["critical_speed_kmh"] == 10.5 and data["phi_max_deg"][1:] == [90.0, 90.0]
    code, out, _ = run_cli(capsys, *argv)
    assert code == 0 and out.startswith("speed_kmh,phi_max_deg,rollover\n") and "critical speed 10.5 km/h" in out
    code, out, _ = run_cli(capsys, "critical-speed", "--profile-b", "1:0,1:-0.01", "--speeds-kmh", "5:5:1", "--json")
    assert json.loads(out)["critical_speed_kmh"] is None


@pytest.mark.parametrize("argv, words", [
    (["drive", "--profile-b", "1:0,1:-0.05"], "--speed-kmh"),
    (["drive", "--speed-kmh", "5"], "--profile-a or --profile-b"),
    (["drive", "--profile-b", "1:0.1", "--speed-kmh", "5"], "--profile-b: the first height"),
    (["drive", "--profile-b", "1;0", "--speed-kmh", "5"], "x:z pairs"),
    (["drive", "--profile-b", "0:0,1:abc", "--speed-kmh", "5"], "not a number"),
    (["drive", "--profile-a", "2:0,1:0", "--profile-b", "0:0", "--speed-kmh", "5"], "--profile-a: distances"),
    (["drive", "--profile-b", "0:0", "--speed-kmh", "0"], "--speed-kmh: must be greater than 0"),
    (["drive", "--profile-b", "0:0", "--speed-kmh", "5", "--duration-s", "-1"], "duration-s"),
    (["drive", "--profile-b", "0:0", "--speed-kmh", "5", "c=1", "zeta_eff=0.2"], "not both"),
    (["drive", "--profile-b", "0:0", "--speed-kmh", "5", "k=-1"], "k:"),
    (["drive", "--profile-b", "0:0", "--speed-kmh", "5", "heel_deg=40"], "heel_deg"),
    (["critical-speed", "--profile-b", "0:0", "--speeds-kmh", "1:5"], "START:STOP:N"),
    (["critical-speed", "--profile-b", "0:0", "--speeds-kmh", "1:5:0"], "at least 1"),
    (["critical-speed", "--profile-b", "0:0", "--speeds-kmh", "0:5:3"], "greater than 0"),
    (["critical-speed", "--profile-b", "0:0", "--speeds-kmh", "1:5:x"], "whole number"),
])
def test_towing_bad_input_gets_one_line_and_status_2(capsys, argv, words):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_the_towing_settings_keep_the_largest_tilt_of_a_tight_run():
    from rollover_core.simulation import LevelChange, Route
    from rollover_core.simulation.run import SolverSettings

    field = effective_field(math.radians(1.0), math.radians(7.0), 0.02 * 9.81)
    profile_a, profile_b = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, -0.02, "right"))).profiles()
    speeds = np.array([1.0, 5.0, 12.0, 20.0]) / KMH
    default = critical_towing_speed(GENERATOR, profile_a, profile_b, speeds, GENERATOR_TYRES, field)
    tight = critical_towing_speed(GENERATOR, profile_a, profile_b, speeds, GENERATOR_TYRES, field,
                                  solver=SolverSettings(rtol=1e-9, atol=1e-11, max_step_s=1e-2))
    assert np.max(np.abs(np.array(default.phi_max_deg) - np.array(tight.phi_max_deg))) < 1e-3
    assert default.critical_speed_m_per_s == tight.critical_speed_m_per_s
