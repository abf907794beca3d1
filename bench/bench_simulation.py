"""The multibody bump simulation against real time and against the straightforward way.

Simulates 2 s of the thesis' standard bump (d = 0.05 m, k = 3e5 N/m, c = 5477 N·s/m) on one
core with the compiled Rosenbrock integrator, and the same model as plain Python under
scipy's solve_ivp (LSODA) at the same tolerances, in one run. Prints the wall time of
each, how much faster than real time each is, their ratio, and how far each ϕ2 lies from
a tight-tolerance reference.

    .venv/bin/python bench/bench_simulation.py [--repeats 20] [--baseline-repeats 3]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from rollover_core.rigid_unit import thesis_unit  # noqa: E402
from rollover_core.simulation import SolverSettings, simulate_bump  # noqa: E402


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


if __name__ == "__main__":
    main()
