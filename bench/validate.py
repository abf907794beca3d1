"""The validation matrix: the drop in MuJoCo against the project's simulation and the
analytic formulations; writes docs/validation.md and its two ϕ(t) charts.

The five seeded trailer types (migrations 0002 and 0003, read from there) × four cargos
(the README's 60 t generator, the issue's 4 m boat, a high-CG machine, and a yacht on its
cradle, a cargo of two items) × drops of 2, 5 and 8 cm, on level ground and at 2° heel
toward the drop, on the standard and on stiff tyres; every case outside the tolerances
taken apart (rollover_core.validation.diagnosis), and for the furthest one the settings
and model variations that do not remove the difference; the critical drop height by
bisection for the generator on each trailer (level, stiff, runs of 3 s) in both engines;
the convergence study of MuJoCo's time step and pad mass.

    .venv/bin/python bench/validate.py [--output docs/validation.md]     (make validate)
"""

from __future__ import annotations

import argparse
import datetime
import importlib.util
import math
import os
import platform
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from charts import EngineRuns, engine_runs_chart, write  # noqa: E402
from rollover_core.errors import InputError  # noqa: E402
from rollover_core.items import CargoItem  # noqa: E402
from rollover_core.simulation.run import SolverSettings  # noqa: E402
from rollover_core.unit import Cargo, TrailerType, check_cargo_fits  # noqa: E402
from rollover_core.validation import (  # noqa: E402
    STANDARD,
    STIFF,
    TYRES,
    EngineSettings,
    compare,
    convergence_study,
    critical_drop_m,
    engine_version,
    mujoco_drop,
    physics_hash,
    physics_sources,
)
from rollover_core.validation.compare import (  # noqa: E402
    EXPLAINED_WITHIN_DEG,
    IMPULSE_TOLERANCE_DEG,
    SIMULATION_TOLERANCE_DEG,
    ConvergencePoint,
    drop_case,
    simulated,
)
from rollover_core.validation.diagnosis import (  # noqa: E402
    DIAGNOSIS_TIMESTEP_S,
    Explanation,
    coulomb,
    explain,
    rigid_unit_with_tyre_law,
)

HEEL_RAD = math.radians(2.0)
DROPS_M = (0.02, 0.05, 0.08)
CARGOS = {
    "generator": Cargo(mass_kg=60000.0, length_m=6.0, width_m=2.5, height_m=3.0, cg_lateral_offset_m=0.0,
                       cg_from_rear_m=5.0, cg_height_above_deck_m=1.5),
    "boat": Cargo(mass_kg=20000.0, length_m=12.0, width_m=4.0, height_m=5.0, cg_lateral_offset_m=0.0,
                  cg_from_rear_m=6.1, cg_height_above_deck_m=2.0),
    "high-CG machine": Cargo(mass_kg=25000.0, length_m=5.0, width_m=2.5, height_m=4.0, cg_lateral_offset_m=0.0,
                             cg_from_rear_m=4.0, cg_height_above_deck_m=2.2),
    # tests/core/test_items.py's: the cradle stands on the deck, the keel 0.4 m above it.
    "yacht on cradle": Cargo.of_items([
        CargoItem("cradle", mass_kg=2000.0, length_m=8.0, width_m=2.4, height_m=0.6, centre_from_rear_m=6.1,
                  centre_lateral_offset_m=0.0),
        CargoItem("yacht", mass_kg=18000.0, length_m=11.0, width_m=4.2, height_m=4.0, centre_from_rear_m=6.1,
                  centre_lateral_offset_m=0.0, base_above_deck_m=0.4, cg_height_above_base_m=1.6)]),
}
CARGO_WORDS = {
    "generator": "60 t, 6 × 2.5 × 3 m, CG 5 m from the rear and 1.5 m above the deck (the README's)",
    "boat": "20 t, 12 × 4 × 5 m, CG 6.1 m from the rear and 2 m above the deck (issue 10's, 0.7 m overhang each side)",
    "high-CG machine": "25 t, 5 × 2.5 × 4 m, CG 4 m from the rear and 2.2 m above the deck",
    "yacht on cradle": ("two items: an 18 t yacht, 11 × 4.2 × 4 m, its keel 0.4 m above the deck and its CG 1.6 m "
                        "above the keel, on a 2 t cradle, 8 × 2.4 × 0.6 m, standing on the deck, both 6.1 m from "
                        "the rear; our side combines them (`Cargo.of_items`), MuJoCo gets each as a geom of its "
                        "own and composes them"),
}


def _migration(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "migrations" / "versions" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def catalogue() -> list[TrailerType]:
    """The seeded trailer types with their overhang limits and capacities, as migrated."""
    seed, limits = _migration("0002_seed_trailer_types"), _migration("0003_overhang_and_load_limits")
    types = []
    for (key, name, length, width, deck, track, pivot_height, pivot_from_rear, coupling_y, coupling_z, tare_t, set_t,
         swl_t, axle_limit) in seed.CATALOGUE:
        set_capacity_t, coupling_capacity_t = limits.CAPACITIES[key]
        types.append(TrailerType(
            name=name, pivot_track_m=track, pivot_height_m=pivot_height, pivot_from_rear_m=pivot_from_rear,
            coupling_ahead_of_pivots_m=coupling_y, coupling_height_above_pivots_m=coupling_z, deck_height_m=deck,
            platform_length_m=length, platform_width_m=width, tare_mass_kg=tare_t * 1000.0,
            running_gear_set_mass_kg=set_t * 1000.0, swl_kg=swl_t * 1000.0, axle_oscillation_limit_deg=axle_limit,
            tyre_stiffness_n_per_m=seed.TYRE_STIFFNESS_N_PER_M, tyre_damping_ns_per_m=seed.TYRE_DAMPING_NS_PER_M,
            side_overhang_limit_m=limits.SIDE_OVERHANG_M, rear_overhang_limit_m=limits.REAR_OVERHANG_M,
            front_overhang_limit_m=limits.FRONT_OVERHANG_M, running_gear_set_capacity_kg=set_capacity_t * 1000.0,
            coupling_capacity_kg=coupling_capacity_t * 1000.0))
    return types


@dataclass
class Row:
    tyres: str
    heeled: bool
    trailer: str
    cargo: str
    drop_m: float
    result: object = None
    refused: str = ""
    explanation: Explanation | None = None

    @property
    def explained_by(self) -> str:
        """"" when the case is not explained: MuJoCo's rigid unit under eq. 27–31 departs from
        the simulation, or something is left for the pads and MuJoCo's contact. Else what
        makes most of the difference: "settings" (MuJoCo's matrix settings against a quarter
        step and the lightest pad) or "contact" (the two contact choices)."""
        e = self.explanation
        if e is None or abs(e.rigid_unit_minus_simulation) > EXPLAINED_WITHIN_DEG or \
                abs(e.remainder) > EXPLAINED_WITHIN_DEG:
            return ""
        return "settings" if abs(e.settings_part) > abs(e.friction_part + e.rolling_part) else "contact"


def _fmt(value: float, rollover: bool = False) -> str:
    return "rolls over" if rollover else f"{value:.3f}"


def _diff(value: float) -> str:
    return f"{value:+.3f}"


def _diff4(value: float) -> str:
    """A difference to 0.0001°, a rounded zero without its sign."""
    return f"{round(value, 4) + 0.0:+.4f}"


def _verdict(row: Row) -> str:
    """Empty when the case is within the tolerances, else why not."""
    r = row.result
    if r.mujoco_rollover != r.simulation_rollover:
        return "one engine rolls over, the other does not"
    if r.mujoco_rollover:
        return ""
    notes = []
    if abs(r.mujoco_minus_simulation) > SIMULATION_TOLERANCE_DEG[row.tyres]:
        notes.append(f"MuJoCo − simulation {r.mujoco_minus_simulation:+.3f}°")
    if row.tyres == STIFF.name and abs(r.mujoco_minus_impulse) > IMPULSE_TOLERANCE_DEG and r.impulse_deg < 90.0:
        notes.append(f"MuJoCo − impulse {r.mujoco_minus_impulse:+.3f}°")
    if row.tyres == STIFF.name and (r.impulse_deg >= 90.0) != r.mujoco_rollover:
        notes.append("impulse and MuJoCo disagree on rollover")
    return "; ".join(notes)


def run_matrix(trailers) -> tuple[list[Row], float, float]:
    rows, mujoco_s, simulation_s = [], 0.0, 0.0
    for tyres in TYRES:
        for heeled in (False, True):
            for trailer in trailers:
                for cargo_name, cargo in CARGOS.items():
                    for drop in DROPS_M:
                        row = Row(tyres.name, heeled, trailer.name, cargo_name, drop)
                        try:
                            check_cargo_fits(trailer, cargo)
                        except InputError as refused:
                            row.refused = refused.reason
                            rows.append(row)
                            continue
                        row.result = compare(trailer, cargo, drop, tyres, heel_rad=HEEL_RAD if heeled else 0.0)
                        mujoco_s += row.result.mujoco_s
                        simulation_s += row.result.simulation_s
                        rows.append(row)
    return rows, mujoco_s, simulation_s


def matrix_table(rows: list[Row]) -> list[str]:
    lines = ["| trailer | cargo | d [m] | MuJoCo | simulation | impulse | exact | thesis | MuJoCo − sim. | "
             "MuJoCo − impulse | MuJoCo − exact | sim. − impulse |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        head = f"| {row.trailer} | {row.cargo} | {row.drop_m:.2f} |"
        if row.refused:
            lines.append(head + " not assessed: the cargo does not fit the trailer | | | | | | | | |")
            continue
        r = row.result
        roll_i, roll_e, roll_t = r.impulse_deg >= 90.0, r.exact_deg >= 90.0, r.thesis_deg >= 90.0
        both = r.mujoco_rollover or r.simulation_rollover
        lines.append(
            head + f" {_fmt(r.mujoco_deg, r.mujoco_rollover)} | {_fmt(r.simulation_deg, r.simulation_rollover)} | "
            f"{_fmt(r.impulse_deg, roll_i)} | {_fmt(r.exact_deg, roll_e)} | {_fmt(r.thesis_deg, roll_t)} | "
            f"{'' if both else _diff(r.mujoco_minus_simulation)} | "
            f"{'' if both or roll_i else _diff(r.mujoco_minus_impulse)} | "
            f"{'' if both or roll_e else _diff(r.mujoco_deg - r.exact_deg)} | "
            f"{'' if r.simulation_rollover or roll_i else _diff(r.simulation_deg - r.impulse_deg)} |")
    return lines


def summary_lines(rows: list[Row]) -> list[str]:
    lines = ["| tyres | ground | cases | both roll over | largest \\|MuJoCo − sim.\\| | "
             "largest \\|MuJoCo − impulse\\| | largest \\|MuJoCo − exact\\| | outside the tolerances (explained) |",
             "|---|---|---|---|---|---|---|---|"]
    for tyres in TYRES:
        for heeled in (False, True):
            group = [r for r in rows if r.tyres == tyres.name and r.heeled == heeled and not r.refused]
            standing = [r.result for r in group if not (r.result.mujoco_rollover or r.result.simulation_rollover)]
            rolled = sum(1 for r in group if r.result.mujoco_rollover and r.result.simulation_rollover)
            to_impulse = [abs(c.mujoco_minus_impulse) for c in standing if c.impulse_deg < 90.0]
            to_exact = [abs(c.mujoco_deg - c.exact_deg) for c in standing if c.exact_deg < 90.0]
            outside = [r for r in group if _verdict(r)]
            explained = sum(1 for r in outside if r.explained_by)
            lines.append(f"| {tyres.name} | {'2° heel' if heeled else 'level'} | {len(group)} | {rolled} | "
                         f"{max((abs(c.mujoco_minus_simulation) for c in standing), default=0.0):.4f}° | "
                         f"{max(to_impulse, default=0.0):.4f}° | {max(to_exact, default=0.0):.3f}° | "
                         f"{len(outside)} ({explained} explained) |")
    return lines


def _row_case(row: Row, trailers):
    trailer = next(t for t in trailers if t.name == row.trailer)
    tyres = next(t for t in TYRES if t.name == row.tyres)
    return trailer, CARGOS[row.cargo], row.drop_m, tyres, HEEL_RAD if row.heeled else 0.0


def explain_outside(rows: list[Row], trailers) -> float:
    """Take apart every case outside the tolerances (stores the explanation in the row);
    the time it took [s]."""
    started = time.perf_counter()
    for row in rows:
        if row.refused or not _verdict(row) or row.result.mujoco_rollover or row.result.simulation_rollover:
            continue
        trailer, cargo, drop, tyres, heel = _row_case(row, trailers)
        law = tyres.law(trailer)
        with_coulomb = simulated(trailer, cargo, drop, tyres, heel_rad=heel, law=coulomb(law)).phi2_deg
        row.explanation = explain(drop_case(trailer, cargo, drop, tyres, heel_rad=heel), law, tyres.settings,
                                  row.result.simulation_deg, with_coulomb, row.result.mujoco_deg)
    return time.perf_counter() - started


def _case_words(row: Row) -> str:
    return (f"{row.tyres} tyres, {'2° heel' if row.heeled else 'level'}, {row.cargo} on the {row.trailer}, "
            f"d = {row.drop_m:.2f} m")


def explanation_table(outside: list[Row]) -> list[str]:
    lines = ["| case | MuJoCo − sim. | MuJoCo's rigid unit under eq. 27–31 − sim. | MuJoCo's settings: matrix − "
             "¼ step, lightest pad | friction made Coulomb's | rolling along the heading | remainder: pads and "
             "MuJoCo's contact | explained by, mostly |",
             "|---|---|---|---|---|---|---|---|"]
    words = {"settings": "MuJoCo's settings", "contact": "the two contact choices", "": "not explained"}
    for row in outside:
        e = row.explanation
        if e is None:
            lines.append(f"| {_case_words(row)} | | | | | | | not explained: one engine rolls over |")
            continue
        lines.append(f"| {_case_words(row)} | {_diff4(e.mujoco_deg - e.simulation_deg)} | "
                     f"{_diff4(e.rigid_unit_minus_simulation)} | {_diff4(e.settings_part)} | {_diff4(e.friction_part)} | "
                     f"{_diff4(e.rolling_part)} | {_diff4(e.remainder)} | {words[row.explained_by]} |")
    return lines


def _lift_off_words(result) -> str:
    """When the simulation's sets leave and meet their tyres up to the peak."""
    time_s, peak = result.time_s, result.t_peak_s
    words = []
    for side in "AB":
        force = getattr(result, f"normal_force_{side}_n")
        loaded = force > 0.0
        changes = time_s[1:][np.diff(loaded.astype(int)) != 0]
        changes = changes[changes <= peak]
        if not changes.size:
            words.append(f"the set at {side} {'keeps' if loaded[0] else 'never meets'} its tyre")
            continue
        events = []
        state = bool(loaded[0])
        for t in changes:
            state = not state
            events.append(f"{'meets' if state else 'leaves'} {'its tyre' if not events else 'it'} at {t:.3f} s")
        words.append(f"the set at {side} " + ", ".join(events))
    return "; ".join(words) + f", up to the peak at {peak:.3f} s"


def variations(row: Row, trailers) -> list[str]:
    """The furthest case outside, rerun with finer settings and with each model difference
    in turn: which change removes the difference."""
    trailer, cargo, drop, tyres, heel = _row_case(row, trailers)
    case = drop_case(trailer, cargo, drop, tyres, heel_rad=heel)
    law = tyres.law(trailer)
    base = tyres.settings
    matrix_mujoco, matrix_simulation = row.result.mujoco_deg, row.result.simulation_deg
    fine_solver = SolverSettings(rtol=1e-10, atol=1e-12, max_step_s=2e-5, first_step_s=1e-7, max_steps=5_000_000)
    lightest = replace(base, timestep_s=1e-5, pad_mass_kg=1e-5 * law.damping_ns_per_m)
    e = row.explanation
    lines = ["| change from the matrix's run | MuJoCo ϕ2 [°] | simulation ϕ2 [°] | MuJoCo − simulation [°] |",
             "|---|---|---|---|"]

    def line(words, mujoco_deg, simulation_deg):
        lines.append(f"| {words} | {mujoco_deg:.4f} | {simulation_deg:.4f} | {mujoco_deg - simulation_deg:+.4f} |")

    line("none (the matrix)", matrix_mujoco, matrix_simulation)
    line(f"MuJoCo: step 10⁻⁵ s, pad {lightest.pad_mass_kg:g} kg (the lightest the explicit damper allows)",
         mujoco_drop(case, lightest, 2.0).phi2_deg, matrix_simulation)
    line("MuJoCo: a softer contact, impedance 0.999 instead of 0.9999",
         mujoco_drop(case, replace(base, contact_impedance=0.999), 2.0).phi2_deg, matrix_simulation)
    line("MuJoCo: a slower contact, time constant 4 steps instead of 2",
         mujoco_drop(case, replace(base, contact_time_constant_steps=4.0), 2.0).phi2_deg, matrix_simulation)
    line("simulation: rtol 10⁻¹⁰, atol 10⁻¹², largest step 2·10⁻⁵ s", matrix_mujoco,
         simulated(trailer, cargo, drop, tyres, heel_rad=heel, solver=fine_solver).phi2_deg)
    line("both: runs of 3 s instead of 2", mujoco_drop(case, base, 3.0).phi2_deg,
         simulated(trailer, cargo, drop, tyres, heel_rad=heel, run_length_s=3.0).phi2_deg)
    line("MuJoCo: its rigid unit under eq. 27–31 at the pivots, no pads (the angle read as in the matrix)",
         e.rigid_unit_deg, matrix_simulation)
    line("simulation: friction made Coulomb's at μ = 1", matrix_mujoco, e.simulation_coulomb_deg)
    line("MuJoCo's rigid unit under eq. 27–31, rolling along the heading; simulation as in the matrix",
         rigid_unit_with_tyre_law(case, law, "heading"), matrix_simulation)
    line("MuJoCo's rigid unit under eq. 27–31 with Coulomb friction, rolling along the heading; simulation with "
         "Coulomb friction", e.rigid_unit_heading_coulomb_deg, e.simulation_coulomb_deg)
    line("MuJoCo on ¼ step and the lightest pad; its rigid unit under eq. 27–31 with Coulomb friction, rolling along "
         "the heading (in the simulation's column)", e.mujoco_fine_deg, e.rigid_unit_heading_coulomb_deg)
    lift_off = _lift_off_words(simulated(trailer, cargo, drop, tyres, heel_rad=heel))
    return [f"The furthest case, {_case_words(row)}, rerun (MuJoCo's rigid unit under eq. 27–31 at steps of "
            f"{DIAGNOSIS_TIMESTEP_S:g} s):", "", *lines, "",
            f"In the simulation {lift_off}.", ""]


def critical_heights(trailers) -> tuple[list[str], float, float]:
    lines = ["| trailer | MuJoCo [m] | simulation [m] | difference [mm] | MuJoCo time [s] | simulation time [s] |",
             "|---|---|---|---|---|---|"]
    total_mujoco = total_simulation = 0.0
    generator = CARGOS["generator"]
    for trailer in trailers:
        mujoco_m, mujoco_s = critical_drop_m(trailer, generator, STIFF, "mujoco")
        simulation_m, simulation_s = critical_drop_m(trailer, generator, STIFF, "simulation")
        total_mujoco += mujoco_s
        total_simulation += simulation_s
        difference = "" if mujoco_m is None or simulation_m is None else f"{(mujoco_m - simulation_m) * 1000:+.2f}"
        lines.append(f"| {trailer.name} | {mujoco_m if mujoco_m is None else f'{mujoco_m:.4f}'} | "
                     f"{simulation_m if simulation_m is None else f'{simulation_m:.4f}'} | {difference} | "
                     f"{mujoco_s:.1f} | {simulation_s:.1f} |")
    return lines, total_mujoco, total_simulation


def convergence(trailer) -> list[str]:
    generator = CARGOS["generator"]
    lines = []
    plan = {
        STANDARD.name: ((2.0e-4 / 1.5, 1.0e-4, 5.0e-5, 2.5e-5, 1.0e-5), (20.0, 50.0, 100.0, 200.0)),
        STIFF.name: ((2.5e-5, 2.0e-5, 1.0e-5, 5.0e-6), (400.0, 500.0, 1000.0, 2000.0)),
    }
    for tyres in TYRES:
        steps, masses = plan[tyres.name]
        by_step, by_mass = convergence_study(trailer, generator, 0.05, tyres, steps, masses)
        finest = by_step[-1].phi2_deg
        lines += [f"**{tyres.name.capitalize()} tyres** (chosen: time step {tyres.settings.timestep_s:g} s, pad "
                  f"{tyres.settings.pad_mass_kg:g} kg):", "",
                  "| time step [s] | pad [kg] | ϕ2 [°] | change from the finest step [°] |", "|---|---|---|---|"]
        lines += [f"| {p.timestep_s:.3g} | {p.pad_mass_kg:g} | {p.phi2_deg:.4f} | {p.phi2_deg - finest:+.4f} |"
                  for p in by_step]
        # Toward a massless pad: the lightest the explicit damper allows at the finest step.
        finest_step = steps[-1]
        lightest_pad = finest_step * tyres.law(trailer).damping_ns_per_m
        case = drop_case(trailer, generator, 0.05, tyres)
        by_mass = [ConvergencePoint(finest_step, lightest_pad, mujoco_drop(
            case, EngineSettings(finest_step, lightest_pad), 2.0).phi2_deg)] + by_mass
        lightest = by_mass[0].phi2_deg
        lines += ["", "| time step [s] | pad [kg] | ϕ2 [°] | change from the lightest pad [°] |", "|---|---|---|---|"]
        lines += [f"| {p.timestep_s:.3g} | {p.pad_mass_kg:g} | {p.phi2_deg:.4f} | {p.phi2_deg - lightest:+.4f} |"
                  for p in by_mass]
        lines.append("")
    return lines


def charts(trailers, output_dir: Path) -> list[str]:
    """ϕ(t) of two cases from both engines, as SVG files beside the document."""
    by_name = {t.name: t for t in trailers}
    cases = [
        ("validation_generator_houcon40_level.svg", by_name["Houcon RR-GC-40ft/120t"], "generator", 0.05, STANDARD,
         0.0),
        ("validation_boat_cimic62_heel.svg", by_name["CIMIC Rolltrailer 62'/90T"], "boat", 0.05, STIFF, HEEL_RAD),
    ]
    lines = []
    for file_name, trailer, cargo_name, drop, tyres, heel in cases:
        cargo = CARGOS[cargo_name]
        engine = mujoco_drop(drop_case(trailer, cargo, drop, tyres, heel_rad=heel), tyres.settings, 2.0)
        ours = simulated(trailer, cargo, drop, tyres, heel_rad=heel, run_length_s=2.0)
        words = (f"{cargo_name} on the {trailer.name}, d = {drop * 100:g} cm, "
                 f"{'2° heel' if heel else 'level'}, {tyres.name} tyres")
        every = max(1, len(engine.time_s) // 2000)
        svg = engine_runs_chart(EngineRuns(
            mujoco_time_s=engine.time_s[::every], mujoco_phi_deg=np.degrees(engine.phi_rad[::every]),
            simulation_time_s=ours.time_s, simulation_phi_deg=np.degrees(ours.phi_rad), case_words=words,
            engine_words=f"MuJoCo {engine_version()}"))
        write(svg, output_dir / file_name)
        lines.append(f"![ϕ(t), {words}]({file_name})")
        lines.append("")
    return lines


def machine_words() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=ROOT / "docs" / "validation.md")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    trailers = catalogue()
    rows, matrix_mujoco_s, matrix_simulation_s = run_matrix(trailers)
    print(f"matrix: {len(rows)} cases, {time.perf_counter() - started:.0f} s", flush=True)
    explaining_s = explain_outside(rows, trailers)
    outside = [row for row in rows if not row.refused and _verdict(row)]
    furthest = max((row for row in outside if row.explanation is not None), default=None,
                   key=lambda row: abs(row.result.mujoco_minus_simulation))
    rerun = variations(furthest, trailers) if furthest else []
    print(f"cases outside taken apart: {len(outside)}, {time.perf_counter() - started:.0f} s", flush=True)
    critical, critical_mujoco_s, critical_simulation_s = critical_heights(trailers)
    print(f"critical heights: {time.perf_counter() - started:.0f} s", flush=True)
    study = convergence(trailers[1])
    figures = charts(trailers, args.output.parent)
    elapsed = time.perf_counter() - started
    refused = sorted({(row.trailer, row.cargo, row.refused) for row in rows if row.refused})
    text = [
        "# Validation against MuJoCo",
        "",
        "Written by `make validate` (bench/validate.py); do not edit by hand. The modelling choices",
        "of the MuJoCo model and the tolerances this establishes are in",
        "[model.md](model.md#validation-against-an-independent-engine-mujoco).",
        "",
        f"- Engine: MuJoCo {engine_version()} (`mujoco` Python package), Euler integrator.",
        f"- Date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC.",
        f"- Machine: {machine_words()}; shared with other work while this ran.",
        f"- Run time: {elapsed:.0f} s in all. MuJoCo stepping {matrix_mujoco_s + critical_mujoco_s:.1f} s "
        f"(matrix {matrix_mujoco_s:.1f} s, bisections {critical_mujoco_s:.1f} s); the project's simulation "
        f"{matrix_simulation_s + critical_simulation_s:.1f} s (matrix {matrix_simulation_s:.1f} s, bisections "
        f"{critical_simulation_s:.1f} s). Taking the cases outside the tolerances apart: {explaining_s:.0f} s.",
        f"- Physics sources hash: `{physics_hash()}`",
        f"- Sources covered: {', '.join(f'`{name}`' for name in physics_sources())}.",
        "",
        "Tyres: **standard** = each trailer type's own (k = 10⁷ N/m, c = 1.5·10⁵ N·s/m per set, "
        f"MuJoCo step {STANDARD.settings.timestep_s:g} s, pad {STANDARD.settings.pad_mass_kg:g} kg); **stiff** = "
        f"k = {STIFF.stiffness_n_per_m:.0e} N/m, c = {STIFF.damping_ns_per_m:.0e} N·s/m (step "
        f"{STIFF.settings.timestep_s:g} s, pad {STIFF.settings.pad_mass_kg:g} kg). Ground: level, or 2° of heel "
        "toward B, the side that drops. ϕ2 in degrees; runs of 2 s; an empty difference means that one of "
        "the two rolls over.",
        "",
        "Cargos: " + "; ".join(f"**{name}** {words}" for name, words in CARGO_WORDS.items()) + ".",
        "",
        "## Summary",
        "",
        f"Tolerances: |MuJoCo − simulation| ≤ {SIMULATION_TOLERANCE_DEG[STANDARD.name]}° on standard tyres and "
        f"≤ {SIMULATION_TOLERANCE_DEG[STIFF.name]}° on stiff ones; |MuJoCo − impulse| ≤ {IMPULSE_TOLERANCE_DEG}° "
        "on stiff tyres; both engines agree on rollover.",
        "",
        *summary_lines(rows),
        "",
    ]
    if refused:
        text += ["Not assessed (the service refuses these cargos on these trailers, so neither engine runs them):", ""]
        text += [f"- the {cargo} on the {trailer}: {reason}." for trailer, cargo, reason in refused]
        text.append("")
    text += ["### Cases outside the tolerances", ""]
    if outside:
        text += [f"- {_case_words(row)}: {_verdict(row)}." for row in outside]
        text += ["", OUTSIDE_METHOD.format(within=EXPLAINED_WITHIN_DEG), "", *explanation_table(outside), "",
                 *rerun, outside_words(outside), ""]
    else:
        text += ["None.", ""]
    for tyres in TYRES:
        for heeled in (False, True):
            text += [f"## {tyres.name.capitalize()} tyres, {'2° heel' if heeled else 'level ground'}", ""]
            text += matrix_table([r for r in rows if r.tyres == tyres.name and r.heeled == heeled])
            text.append("")
    text += ["## Critical drop height, generator, level ground, stiff tyres", "",
             "Bisection to 0.1 mm between 0 and 0.3 m; every run lasts 3 s (a shorter run can end before a slow "
             "rollover near the threshold and bias the height upward).", "", *critical, "",
             "## Convergence of the MuJoCo settings", "",
             "The generator on the Houcon RR-GC-40ft/120t, d = 0.05 m, level ground. The explicit tyre damper needs "
             "pad mass ≥ time step · c, so a lighter pad is only possible with a shorter step.", "", *study,
             "## ϕ(t) in both engines", "", *figures]
    args.output.write_text("\n".join(text).rstrip() + "\n", encoding="utf-8")
    print(f"wrote {args.output} in {elapsed:.0f} s", flush=True)
    return 0


OUTSIDE_METHOD = (
    "Each case outside is taken apart (rollover_core.validation.diagnosis) from the simulation to MuJoCo in "
    "steps, ϕ2 differences in degrees: **MuJoCo's rigid unit under eq. 27–31** is the MuJoCo model of the matrix "
    "(ball joint, box geoms, point masses, field, reading of ϕ) without its pads and contact, the tyre forces of "
    "eq. 27–31 applied at the pivots from MuJoCo's state at every step; **friction made Coulomb's** is the "
    "simulation with eq. 28–31 at μ = c_brk = 1 without the Stribeck drop and the viscous part, MuJoCo's "
    "friction; **rolling along the heading** is MuJoCo's rigid unit under that Coulomb law with the wheel's "
    "velocity projected onto the ground before its rolling component is removed (eq. 30 removes the component "
    "along the unit's own y axis first, then projects), which is what MuJoCo's pad does by sliding freely along "
    "y; the **remainder** is the full MuJoCo model (on ¼ step and the lightest pad) against the last, what its pads, their lift-off and memory and "
    "its soft contact add. A case is explained when MuJoCo's rigid unit under eq. 27–31 agrees with the "
    "simulation and the remainder is nil, both within {within}°; MuJoCo − sim. is then the sum of MuJoCo's "
    "settings, the friction and the rolling. **MuJoCo's settings** is the full MuJoCo model on the matrix's settings "
    "against the same on a quarter of the step with the lightest pad its explicit damper then allows (the remainder "
    "is taken on those). An explained case is named after what makes most of its difference.")


def outside_words(outside: list[Row]) -> str:
    """The confirmed explanation of the cases outside, in figures."""
    explained = [row for row in outside if row.explained_by == "contact"]
    by_settings = [row for row in outside if row.explained_by == "settings"]
    rest = [row for row in outside if not row.explained_by]

    def span(values):
        low, high = (f"{round(v, 3) + 0.0:+.3f}°" for v in (min(values), max(values)))
        return low if low == high else f"{low} to {high}"

    def count(rows):
        return f"{len(rows)} of the {len(outside)} cases outside {'is' if len(rows) == 1 else 'are'}"

    paragraphs = []
    if by_settings:
        paragraphs.append(
            f"{count(by_settings)} MuJoCo's settings: "
            + "; ".join(f"{_case_words(row)} (ϕ2 {row.result.mujoco_deg:.2f}°)" for row in by_settings)
            + ". On a quarter of the step with the lightest pad MuJoCo moves by "
            f"{span([row.explanation.settings_part for row in by_settings])} and lies "
            f"{span([row.explanation.fine_minus_simulation for row in by_settings])} from the simulation: the matrix's "
            "settings, converged at 5 cm in the study below, are not yet converged this close to rollover, where ϕ2 "
            "is steepest in the energy left after the impact.")
    if explained:
        paragraphs.append(_contact_words(explained, count(explained), span))
    if rest:
        paragraphs.append("Not explained: " + "; ".join(_case_words(row) for row in rest) + ".")
    return "\n\n".join(paragraphs)


def _contact_words(explained: list[Row], counted: str, span) -> str:
    parts = [row.explanation for row in explained]
    cargos = sorted({row.cargo for row in explained})
    words = (
        f"{counted} the two contact choices ({', '.join(cargos)} on "
        f"the {', '.join(sorted({row.tyres for row in explained}))} tyres). MuJoCo's rigid unit under the simulation's own "
        f"tyre law agrees with the simulation ({span([p.rigid_unit_minus_simulation for p in parts])}): the inertia "
        "MuJoCo composes from the geoms, the ball joint, the field, the reading of ϕ and both integrations are the "
        f"same, and MuJoCo's settings add little ({span([p.settings_part for p in parts])}). The difference is the "
        "contact, and two modelling choices in it make all of it: the friction "
        f"law ({span([p.friction_part for p in parts])}: with eq. 31's constants F_C = 0.8, c_v = 10 s/m, "
        "f = 4 s/m the sliding friction of eq. 28–31 is never below c_brk F_z and grows with the sliding speed, "
        "about (1 + 2 s/m · |v_F|) c_brk F_z, where MuJoCo's stays at μ F_z) and the direction the wheel rolls "
        f"along ({span([p.rolling_part for p in parts])}); what is left for the pads, their lift-off and memory and "
        f"MuJoCo's soft contact is {span([p.remainder for p in parts])}. Both choices act through friction: in "
        "these cases the set at B slides sideways at full friction during the impact on the soft tyre; "
        "eq. 30, removing the rolling component along the unit's tilted y axis before projecting onto the ground, "
        "leaves part of the wheel's vertical velocity as sliding along the heading, so the simulation's friction "
        "also brakes the wheel along its heading, where MuJoCo's pad rolls freely. Neither engine is wrong in its "
        "own terms; the two choices are the simulation's (eq. 28–31 as the model states them). Near the critical "
        "drop height ϕ2 is steep in the energy left after the impact, so the choices show most there; on stiff "
        "tyres the impact is short, the sliding small and the difference within the tolerance.")
    return words


if __name__ == "__main__":
    sys.exit(main())
