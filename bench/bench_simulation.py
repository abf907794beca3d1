"""The multibody bump simulation against real time and against the straightforward way.

Simulates 2 s of the thesis' standard bump (d = 0.05 m, k = 3e5 N/m, c = 5477 N·s/m) on one
core with the compiled Rosenbrock integrator, and the same model as plain Python under
scipy's solve_ivp (LSODA) at the same tolerances, in one run. Prints the wall time of
each, how much faster than real time each is, their ratio, and how far each ϕ2 lies from
a tight-tolerance reference.

Then towing: the README's 60 t generator on the Houcon 40 ft on its own tyres, over a
3 cm drop and a 2 cm drop 1.8 m further under the right side (the seeded stern-ramp
route), at 5 km/h, and the critical-speed sweep over 1–20 km/h (20 speeds). Each is
printed as runs per second and against the standard bump as the baseline, measured in
the same process.

    .venv/bin/python bench/bench_simulation.py [--repeats 20] [--baseline-repeats 3]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from rollover_core.rigid_unit import thesis_unit  # noqa: E402
from rollover_core.simulation import (  # noqa: E402
    RoadProfile,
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
ROUTE = RoadProfile.steps([-0.03, -0.02], [1.0, 2.8])
KMH = 3.6


def best_of(repeats: int, work) -> tuple[float, object]:
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        result = work()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--baseline-repeats", type=int, default=3)
    parser.add_argument("--run-length", type=float, default=2.0, help="simulated time [s]")
    parser.add_argument("--bump", type=float, default=0.05, help="d [m]")
    args = parser.parse_args()

    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core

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

    unit = assemble_unit(HOUCON_40, GENERATOR)
    tyres = trailer_contact(HOUCON_40)
    speeds = np.linspace(1.0, 20.0, 20) / KMH

    def tow():
        return towing_run(unit, None, ROUTE, 5.0 / KMH, tyres)

    def sweep():
        return critical_towing_speed(unit, None, ROUTE, speeds, tyres)

    tow_time, towed = best_of(args.repeats, tow)
    sweep_time, swept = best_of(max(1, args.repeats // 4), sweep)
    critical = swept.critical_speed_m_per_s
    print()
    print("towing                       60 t generator on the Houcon 40 ft, 3 cm then 2 cm drop 1.8 m apart under B")
    print(f"roll period                  {roll_mode(unit, tyres).period_s:10.3f} s")
    print(f"towing run at 5 km/h         {tow_time * 1e3:10.2f} ms  {1.0 / tow_time:10.1f} runs/s"
          f"  {tow_time / fast_time:6.1f} x the standard bump  ({towed.time_s[-1]:.2f} s simulated,"
          f" phi_max {towed.phi_max_deg:.2f} deg)")
    print(f"sweep 1-20 km/h, 20 speeds   {sweep_time * 1e3:10.2f} ms  {len(speeds) / sweep_time:10.1f} runs/s"
          f"  {sweep_time / fast_time:6.1f} x the standard bump  (critical speed "
          f"{'none' if critical is None else f'{critical * KMH:g} km/h'})")


if __name__ == "__main__":
    main()
