"""Batch against scalar evaluation of the 3D bump model, in one run.

Prints scenarios per second for the scalar path (one bump_response per scenario, the
baseline) and the batch path with the default formulation (impulse), their ratio, the
batch path with each other formulation against impulse, the batch path under operating
conditions (heel, slope and lateral acceleration drawn per scenario) against level ground, the time for critical bump
heights of 100,000 setups in batch against the scalar critical solver, and one assessment (level; under operating
conditions; with CG tolerances and their 10,000 samples) and its envelope alone, each per call and as so many scalar
bump_response calls of the same run; then the assessment with tolerances again in two fresh processes, one with the C
library's allocator as it starts and one with it set as the server sets it (app/server.py). Last, the screening
of a booking list (rollover_core.screening): 2,000 rows on 5 trailer types (10,000 combinations) in one call, against
the scalar assess of each combination (the baseline, extrapolated from a sample of the same combinations), with the
screening's peak of traced memory.

    .venv/bin/python bench/bench_core.py [--scenarios 1000000] [--screening-only]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import subprocess
import sys
import time
import tracemalloc

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from rollover_core.assessment import Criteria, Detail, Site, assess, dump_verdict, envelope  # noqa: E402
from rollover_core.batch import bump_batch, critical_bump_heights, thesis_arrays  # noqa: E402
from rollover_core.bump import DEFAULT_FORMULATION, FORMULATIONS, bump_response  # noqa: E402
from rollover_core.conditions import Conditions  # noqa: E402
from rollover_core.critical import critical_bump_height  # noqa: E402
from rollover_core.errors import InputError  # noqa: E402
from rollover_core.items import CargoItem  # noqa: E402
from rollover_core.rigid_unit import thesis_unit  # noqa: E402
from rollover_core.screening import ScreeningSite, screen  # noqa: E402
from rollover_core.uncertainty import Tolerances  # noqa: E402
from rollover_core.unit import Cargo, TrailerType, assemble_unit  # noqa: E402

# A 50 t cargo on a Houcon 40 ft rolltrailer, at 1° heel and 7° slope in a 15 m turn at 5 km/h in 15 m/s wind.
TRAILER = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8, platform_length_m=12.2,
    platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0, swl_kg=120000.0,
    axle_oscillation_limit_deg=11.0, running_gear_set_capacity_kg=45000.0, coupling_capacity_kg=60000.0)
CARGO = Cargo(mass_kg=50000.0, length_m=6.0, width_m=2.4, height_m=3.0, cg_lateral_offset_m=0.0, cg_from_rear_m=5.0,
              cg_height_above_deck_m=1.4)
CONDITIONS = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                        towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)
TOLERANCES = Tolerances(cg_height_m=0.2, cg_lateral_m=0.05, cg_along_m=0.25, mass_fraction=0.03)


def random_setups(n: int, seed: int = 7) -> dict:
    rng = np.random.default_rng(seed)
    return {
        "rG_z": rng.uniform(0.5, 3.0, n),
        "rG_y": rng.uniform(0.0, 4.0, n),
        "Gdisp_x": rng.uniform(-0.2, 0.2, n),
        "load_w": rng.uniform(0.5, 6.0, n),
        "dz": rng.uniform(0.0, 0.15, n),
    }


def best_of(repeats: int, work) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def per_call(work, calls: int) -> float:
    """Seconds per call, the best of 5 runs of ``calls`` calls."""
    work()
    return best_of(5, lambda: [work() for _ in range(calls)]) / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, default=1_000_000)
    parser.add_argument("--scalar-scenarios", type=int, default=2_000)
    parser.add_argument("--critical-setups", type=int, default=100_000)
    parser.add_argument("--screening-rows", type=int, default=2_000)
    parser.add_argument("--screening-only", action="store_true", help="only the booking-list screening")
    args = parser.parse_args()
    if args.screening_only:
        bench_screening(args.screening_rows)
        return

    setups = random_setups(args.scenarios)
    scalar_units = [
        (thesis_unit(**{k: float(v[i]) for k, v in setups.items() if k != "dz"}), float(setups["dz"][i]))
        for i in range(args.scalar_scenarios)
    ]
    scalar_time = best_of(3, lambda: [bump_response(u, d) for u, d in scalar_units])
    scalar_rate = args.scalar_scenarios / scalar_time

    arrays = thesis_arrays(**setups)
    batch_rates = {
        formulation: args.scenarios / best_of(3, lambda: bump_batch(**arrays, formulation=formulation))
        for formulation in FORMULATIONS
    }
    batch_rate = batch_rates[DEFAULT_FORMULATION]
    rng = np.random.default_rng(11)
    conditions = {"heel_deg": rng.uniform(-3.0, 3.0, args.scenarios), "slope_deg": rng.uniform(-7.0, 7.0, args.scenarios),
                  "lat_g": rng.uniform(-0.05, 0.05, args.scenarios)}
    arrays_under_conditions = thesis_arrays(**setups, **conditions)
    conditions_rate = args.scenarios / best_of(3, lambda: bump_batch(**arrays_under_conditions))

    critical_arrays = {k: v[..., : args.critical_setups] for k, v in arrays.items() if k != "d"}
    critical_batch_time = best_of(3, lambda: critical_bump_heights(**critical_arrays))
    few = scalar_units[:200]
    critical_scalar_time = best_of(3, lambda: [critical_bump_height(u) for u, _ in few]) / len(few)

    print(f"scalar bump_response        {scalar_rate:14,.0f} scenarios/s  (baseline, {args.scalar_scenarios} scenarios)")
    print(f"batch bump_batch            {batch_rate:14,.0f} scenarios/s  ({args.scenarios:,} scenarios,"
          f" {DEFAULT_FORMULATION})")
    print(f"batch / scalar              {batch_rate / scalar_rate:14,.1f} x")
    for formulation, rate in batch_rates.items():
        if formulation != DEFAULT_FORMULATION:
            print(f"batch {formulation:<8} / {DEFAULT_FORMULATION:<8}  {rate / batch_rate:14,.2f} x  ({rate:,.0f} scenarios/s)")
    print(f"batch with conditions / level {conditions_rate / batch_rate:12,.2f} x  ({conditions_rate:,.0f} scenarios/s;"
          f" heel, slope, lat_g per scenario)")
    print(f"critical heights, batch     {critical_batch_time:14.3f} s for {args.critical_setups:,} setups")
    print(f"critical heights, scalar    {critical_scalar_time * args.critical_setups:14.3f} s for {args.critical_setups:,}"
          f" setups (extrapolated from {len(few)})")
    print(f"critical batch / scalar     {critical_scalar_time * args.critical_setups / critical_batch_time:14,.1f} x")

    unit = assemble_unit(TRAILER, CARGO)
    one_bump = scalar_time / args.scalar_scenarios
    for label, work, calls in (
        ("assess, level, no pictures", lambda: dump_verdict(assess(TRAILER, CARGO, detail=Detail.VERDICT)), 100),
        ("assess, level", lambda: dump_verdict(assess(TRAILER, CARGO)), 100),
        ("assess, conditions", lambda: dump_verdict(assess(TRAILER, CARGO, Criteria(), Site(conditions=CONDITIONS))),
         100),
        ("assess, tolerances",
         lambda: dump_verdict(assess(TRAILER, CARGO, Criteria(), Site(conditions=CONDITIONS, tolerances=TOLERANCES))),
         10),
        ("envelope alone", lambda: envelope(TRAILER, CARGO, unit, CONDITIONS, Criteria()), 100),
    ):
        seconds = per_call(work, calls)
        print(f"{label:<27} {seconds * 1e3:11.2f} ms  = {seconds / one_bump:8,.0f} scalar bump_response calls")
    # In fresh processes: the C library's allocator adapts its thresholds to what a process
    # has freed before, so after the batch runs above this one no longer shows its defaults.
    for label, tuned in (("assess, tolerances, fresh", False), ("assess, tolerances, served", True)):
        seconds = _tolerances_in_a_fresh_process(tuned)
        print(f"{label:<27} {seconds * 1e3:11.2f} ms  = {seconds / one_bump:8,.0f} scalar bump_response calls"
              + (" (the server's allocator thresholds)" if tuned else " (the C library's own thresholds)"))
    bench_screening(args.screening_rows)


SCREENING_TRAILERS = (
    TrailerType(name="40 ft", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
                coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
                platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
                swl_kg=120000.0, axle_oscillation_limit_deg=11.0, side_overhang_limit_m=1.0,
                rear_overhang_limit_m=1.0, front_overhang_limit_m=0.5, running_gear_set_capacity_kg=45000.0,
                coupling_capacity_kg=60000.0),
)


def _screening_trailers() -> list:
    base = SCREENING_TRAILERS[0]
    return [base,
            dataclasses.replace(base, name="30 ft", platform_length_m=9.1, platform_width_m=3.0,
                                coupling_ahead_of_pivots_m=9.0, swl_kg=140000.0),
            dataclasses.replace(base, name="62 ft", platform_length_m=18.9, platform_width_m=3.0, pivot_track_m=1.3,
                                coupling_ahead_of_pivots_m=17.0, tare_mass_kg=14000.0),
            dataclasses.replace(base, name="72 ft", platform_length_m=21.9, platform_width_m=3.0, pivot_track_m=1.3,
                                coupling_ahead_of_pivots_m=20.0, tare_mass_kg=16000.0, swl_kg=160000.0),
            dataclasses.replace(base, name="low 40 ft", deck_height_m=0.5, side_overhang_limit_m=2.0)]


def _screening_cargoes(rows: int) -> list:
    rng = np.random.default_rng(5)
    cargoes = []
    for index in range(rows):
        if index % 10 == 9:
            yacht = float(rng.uniform(8_000.0, 30_000.0))
            cargoes.append(Cargo.of_items([
                CargoItem("cradle", 2_000.0, 8.0, 2.4, 0.6, 6.1, 0.0),
                CargoItem("yacht", yacht, 11.0, float(rng.uniform(3.0, 4.4)), 4.0, 6.1, 0.0, base_above_deck_m=0.4,
                          cg_height_above_base_m=1.6)]))
            continue
        height = float(rng.uniform(0.5, 4.0))
        cargoes.append(Cargo(mass_kg=float(rng.uniform(5_000.0, 100_000.0)), length_m=float(rng.uniform(2.0, 8.0)),
                             width_m=float(rng.uniform(1.0, 3.0)), height_m=height,
                             cg_lateral_offset_m=float(rng.uniform(-0.2, 0.2)), cg_from_rear_m=float(rng.uniform(4.5, 6.0)),
                             cg_height_above_deck_m=float(rng.uniform(0.2, 0.9)) * height))
    return cargoes


def bench_screening(rows: int) -> None:
    """A booking list of ``rows`` cargoes on every one of five trailer types."""
    trailers = _screening_trailers()
    cargoes = _screening_cargoes(rows)
    cargo_index = np.repeat(np.arange(rows), len(trailers))
    trailer_index = np.tile(np.arange(len(trailers)), rows)
    site = ScreeningSite()
    seconds = best_of(2, lambda: screen(cargoes, trailers, cargo_index, trailer_index, site))
    sample = range(0, cargo_index.size, max(1, cargo_index.size // 100))

    def scalar():
        for n in sample:
            try:
                assess(trailers[trailer_index[n]], cargoes[cargo_index[n]])
            except InputError:
                pass

    scalar_each = best_of(2, scalar) / len(sample)
    tracemalloc.start()
    fitting = sum(result.fits for result in screen(cargoes, trailers, cargo_index, trailer_index, site))
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    combinations = cargo_index.size
    print(f"screening, batch            {seconds:14.3f} s for {rows:,} rows x {len(trailers)} trailer types"
          f" ({combinations:,} combinations, {fitting:,} fit the deck; target 2 s)")
    print(f"screening, scalar assess    {scalar_each * combinations:14.3f} s for the same (baseline, extrapolated"
          f" from {len(sample)})")
    print(f"screening batch / scalar    {scalar_each * combinations / seconds:14,.1f} x")
    print(f"screening peak memory       {peak / 2**20:14.1f} MB traced (target < 300 MB)")


def _tolerances_in_a_fresh_process(tuned: bool) -> float:
    """Seconds per assessment with CG tolerances in a new Python process, with the C
    library's allocator as it starts, or as the server sets it (app/server.py)."""
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]); import bench_core as b\n"
        "from app.server import tune_allocator; from app.settings import Settings\n"
        "if sys.argv[2] == 'tuned': assert tune_allocator(Settings(environment='development'))\n"
        "print(b.per_call(lambda: b.dump_verdict(b.assess(b.TRAILER, b.CARGO, b.Criteria(),"
        " b.Site(conditions=b.CONDITIONS, tolerances=b.TOLERANCES))), 10))\n"
    )
    done = subprocess.run([sys.executable, "-c", code, os.path.dirname(os.path.abspath(__file__)),
                           "tuned" if tuned else "default"], capture_output=True, text=True, check=True)
    return float(done.stdout.split()[-1])


if __name__ == "__main__":
    main()
