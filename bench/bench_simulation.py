"""The multibody bump simulation against real time and against the straightforward way.

Simulates 2 s of the thesis' standard bump (d = 0.05 m, k = 3e5 N/m, c = 5477 N·s/m) on one
core with the compiled Rosenbrock integrator, and the same model as plain Python under
scipy's solve_ivp (LSODA) at the same tolerances, in one run. Prints the time of each
(the least CPU time of the repeats, so that other load on a shared machine counts less),
how much faster than real time each is, their ratio, and how far each ϕ2 lies from
a tight-tolerance reference.

Then towing, as an assessment tows: the README's 60 t generator on the Houcon 40 ft on its
own tyres, at the seeded "Stern ramp, loading" site (a 3 cm drop at the ramp lip and a
2 cm drop 1.8 m further, both under the right side; 1° heel, a 7° slope, a 15 m turn at
5 km/h, 15 m/s wind). One run at 5 km/h, the speed sweep of the assessment (1–20 km/h, 20
speeds: the critical towing speed and the largest tilt at each), and the same 20 speeds
run one by one (towing_run each, the straightforward way). Each is printed as its cost,
towing runs per second, and against the standard bump as the baseline, measured in the
same process; the sweep also against the speeds one by one, and by the clock, since its
speeds run on all the machine's cores.

    .venv/bin/python bench/bench_simulation.py [--repeats 20] [--baseline-repeats 3]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from rollover_core.assessment import TOWING_SPEEDS_KMH  # noqa: E402
from rollover_core.conditions import Conditions, resolve  # noqa: E402
from rollover_core.rigid_unit import thesis_unit  # noqa: E402
from rollover_core.simulation import (  # noqa: E402
    LevelChange,
    Route,
    SolverSettings,
    critical_towing_speed,
    roll_mode,
    simulate_bump,
    towing_run,
    trailer_contact,
)
from rollover_core.unit import Cargo, TrailerType, assemble_unit  # noqa: E402

# The README's example: Houcon RR-GC-40ft/120t (the seeded catalogue's figures) with a
# 60 t generator, CG 5 m from the rear and 1.5 m above the deck.
HOUCON_40 = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=120000.0, axle_oscillation_limit_deg=11.0,
)
GENERATOR = Cargo(mass_kg=60000.0, length_m=6.0, width_m=2.5, height_m=3.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=5.0, cg_height_above_deck_m=1.5)
# The seeded "Stern ramp, loading" site (migrations/versions/0006_site_profiles.py).
STERN_RAMP_ROUTE = Route((LevelChange(0.0, -0.03, "right"), LevelChange(1.8, -0.02, "right")))
KMH = 3.6
STERN_RAMP_CONDITIONS = Conditions(heel_rad=np.radians(1.0), slope_rad=np.radians(7.0), turn_radius_m=15.0,
                                   towing_speed_m_per_s=5.0 / KMH, wind_speed_m_per_s=15.0)


def best_of(repeats: int, work) -> tuple[float, object]:
    """The least CPU time of ``repeats`` calls [s] (CPU time, so that other load on a shared
    machine counts less), and the last result."""
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.process_time()
        result = work()
        best = min(best, time.process_time() - start)
    return best, result


def stern_ramp():
    """The generator on the Houcon 40 ft at the seeded stern ramp: unit, tyres, the field of
    its conditions pushing toward the right (as the assessment has it), the route's
    profiles and the assessment's speeds [m/s]."""
    unit = assemble_unit(HOUCON_40, GENERATOR)
    field = resolve(STERN_RAMP_CONDITIONS, mass_kg=unit.mass_G_kg, cg_height_above_pivots_m=unit.r_G_m[2],
                    deck_height_above_pivots_m=HOUCON_40.deck_height_m - HOUCON_40.pivot_height_m,
                    cargo_length_m=GENERATOR.length_m, cargo_height_m=GENERATOR.height_m).field_toward_b
    return (unit, trailer_contact(HOUCON_40), field, STERN_RAMP_ROUTE.profiles(),
            np.array(TOWING_SPEEDS_KMH) / KMH)


def stern_ramp_sweep():
    """The assessment's speed sweep over the stern ramp's route, as a function of nothing."""
    unit, tyres, field, (profile_a, profile_b), speeds = stern_ramp()
    return lambda: critical_towing_speed(unit, profile_a, profile_b, speeds, tyres, field)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--baseline-repeats", type=int, default=3)
    parser.add_argument("--run-length", type=float, default=2.0, help="simulated time [s]")
    parser.add_argument("--bump", type=float, default=0.05, help="d [m]")
    args = parser.parse_args()

    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if cores:
        os.sched_setaffinity(0, {cores[0]})  # one core

    unit = thesis_unit()
    settings = SolverSettings()

    def ours():
        return simulate_bump(unit, args.bump, run_length_s=args.run_length, solver=settings)

    def straightforward():
        return simulate_bump(unit, args.bump, run_length_s=args.run_length, solver=settings, method="lsoda")

    start = time.perf_counter()
    ours()  # compiles, or loads the compiled code from the cache
    first_call = time.perf_counter() - start
    fast_time, fast = best_of(args.repeats, ours)
    slow_time, slow = best_of(args.baseline_repeats, straightforward)
    tight = simulate_bump(unit, args.bump, run_length_s=args.run_length,
                          solver=SolverSettings(rtol=1e-10, atol=1e-12, max_step_s=1e-3))

    print(f"scenario                     standard bump d = {args.bump:g} m, {args.run_length:g} s simulated, one core")
    print(f"compiled Rosenbrock          {fast_time * 1e3:10.2f} ms  {args.run_length / fast_time:10.1f} x real time"
          f"  ({fast.steps_accepted} steps, first call {first_call:.2f} s)")
    print(f"LSODA + plain-Python RHS     {slow_time * 1e3:10.2f} ms  {args.run_length / slow_time:10.1f} x real time"
          f"  ({slow.steps_accepted} steps, baseline)")
    print(f"Rosenbrock / LSODA speed-up  {slow_time / fast_time:10.1f} x")
    print(f"phi2 Rosenbrock              {fast.phi2_deg:10.5f} deg  (error {fast.phi2_deg - tight.phi2_deg:+.1e})")
    print(f"phi2 LSODA                   {slow.phi2_deg:10.5f} deg  (error {slow.phi2_deg - tight.phi2_deg:+.1e})")
    print(f"phi2 reference (rtol 1e-10)  {tight.phi2_deg:10.5f} deg")

    unit, tyres, field, (profile_a, profile_b), speeds = stern_ramp()

    def tow():
        return towing_run(unit, profile_a, profile_b, 5.0 / KMH, tyres, field)

    sweep = stern_ramp_sweep()

    def one_by_one():
        return [towing_run(unit, profile_a, profile_b, float(v), tyres, field) for v in speeds]

    tow_time, towed = best_of(args.repeats, tow)
    sweep_time, swept = best_of(max(1, args.repeats // 4), sweep)
    single_time, singles = best_of(max(1, args.repeats // 4), one_by_one)
    critical = swept.critical_speed_m_per_s
    apart = max(abs(run.phi_max_deg - alone.phi_max_deg) for run, alone in zip(swept.runs, singles))
    print()
    print("towing                       60 t generator on the Houcon 40 ft at the seeded stern ramp: 3 cm drop at 0 m,")
    print("                             2 cm at 1.8 m under B; 1 deg heel, 7 deg slope, 15 m turn, 15 m/s wind")
    print(f"roll period                  {roll_mode(unit, tyres, field).period_s:10.3f} s")
    print(f"towing run at 5 km/h         {tow_time * 1e3:10.2f} ms  {1.0 / tow_time:10.1f} runs/s"
          f"  {tow_time / fast_time:6.1f} x the standard bump  ({towed.time_s[-1]:.2f} s simulated,"
          f" phi_max {towed.phi_max_deg:.2f} deg)")
    print(f"sweep 1-20 km/h, {len(speeds)} speeds   {sweep_time * 1e3:10.2f} ms  {len(speeds) / sweep_time:10.1f} runs/s"
          f"  {sweep_time / fast_time:6.1f} x the standard bump  (critical speed "
          f"{'none' if critical is None else f'{critical * KMH:g} km/h'})")
    print(f"the same speeds one by one   {single_time * 1e3:10.2f} ms  {len(speeds) / single_time:10.1f} runs/s"
          f"  {single_time / fast_time:6.1f} x the standard bump")
    print(f"sweep / one by one           {sweep_time / single_time:10.2f}      "
          f"(largest tilts within {apart:.1e} deg of each other)")
    # The sweep's branches share the cores: on all of them its answer comes sooner than its
    # CPU time. In a process of its own, since threads keep the one core this one is bound to.
    wall, used = _sweep_by_the_clock(max(1, args.repeats // 4), cores)
    print(f"sweep, wall clock            {wall * 1e3:10.2f} ms  {sweep_time / wall:10.2f} x faster than its CPU time"
          f" on one core  ({used} cores)")


def _sweep_by_the_clock(repeats: int, cores: list[int]) -> tuple[float, int]:
    """The least wall-clock time of the assessment's sweep [s] in a new process free to use
    the given cores (every core where the system cannot bind processes), and how many."""
    code = (
        "import os, sys, time; sys.path.insert(0, sys.argv[1]); import bench_simulation as b\n"
        "if sys.argv[3]: os.sched_setaffinity(0, [int(c) for c in sys.argv[3].split(',')])\n"
        "sweep = b.stern_ramp_sweep(); sweep(); best = float('inf')\n"
        "for _ in range(int(sys.argv[2])):\n"
        "    start = time.perf_counter(); sweep(); best = min(best, time.perf_counter() - start)\n"
        "print(best, len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else os.cpu_count())\n"
    )
    done = subprocess.run([sys.executable, "-c", code, os.path.dirname(os.path.abspath(__file__)), str(repeats),
                           ",".join(str(c) for c in cores)], capture_output=True, text=True, check=True)
    wall, used = done.stdout.split()[-2:]
    return float(wall), int(used)


if __name__ == "__main__":
    main()
