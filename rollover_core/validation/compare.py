"""One drop in MuJoCo beside the project's simulation and the analytic formulations, the
critical drop height by bisection in either engine, and the convergence study of the
MuJoCo settings.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from ..bump import bump_response
from ..conditions import effective_field
from ..errors import InputError
from ..simulation.run import ContactLaw, simulate_bump
from ..unit import Cargo, TrailerType, assemble_unit
from .engine import DropCase, EngineSettings, mujoco_drop


@dataclass(frozen=True)
class Tyres:
    """A contact of the matrix: the tyres' k and c (None: the trailer's own) and the
    MuJoCo settings that are converged for them (docs/validation.md)."""

    name: str
    stiffness_n_per_m: float | None
    damping_ns_per_m: float | None
    settings: EngineSettings

    def law(self, trailer: TrailerType) -> ContactLaw:
        """The project simulation's contact law of these tyres (friction of eq. 31)."""
        return ContactLaw(
            stiffness_n_per_m=trailer.tyre_stiffness_n_per_m if self.stiffness_n_per_m is None else self.stiffness_n_per_m,
            damping_ns_per_m=trailer.tyre_damping_ns_per_m if self.damping_ns_per_m is None else self.damping_ns_per_m)


STANDARD = Tyres("standard", None, None, EngineSettings(timestep_s=1.0e-4, pad_mass_kg=20.0))
"""The trailer type's own tyres (the catalogue's 10⁷ N/m and 1.5·10⁵ N·s/m per set)."""
STIFF = Tyres("stiff", 1.0e10, 2.0e7, EngineSettings(timestep_s=2.0e-5, pad_mass_kg=500.0))
"""A thousand times the catalogue's stiffness, damped to ζ_eff 0.5–1.1 on these units: the
impact is short and nearly plastic, so the simulations approach ``impulse``."""
TYRES = (STANDARD, STIFF)

SIMULATION_TOLERANCE_DEG = {STANDARD.name: 0.02, STIFF.name: 0.01}
"""How far MuJoCo's ϕ2 may lie from the project simulation's, by tyres [deg]
(docs/validation.md)."""
IMPULSE_TOLERANCE_DEG = 0.03
"""How far MuJoCo's ϕ2 on stiff tyres may lie from ``impulse`` [deg]."""
EXPLAINED_WITHIN_DEG = 0.005
"""A case outside the tolerances is explained by the two contact choices when, taken apart
(:func:`rollover_core.validation.diagnosis.explain`), MuJoCo's rigid unit under the
simulation's tyre law agrees with the simulation, and the full MuJoCo model with its rigid
unit under those two choices, each within this [deg]."""


@dataclass(frozen=True)
class Comparison:
    """ϕ2 of one case from each method [deg] (90 on rollover), and both engines' run times [s]."""

    mujoco_deg: float
    simulation_deg: float
    impulse_deg: float
    exact_deg: float
    thesis_deg: float
    mujoco_rollover: bool
    simulation_rollover: bool
    mujoco_s: float
    simulation_s: float

    @property
    def mujoco_minus_simulation(self) -> float:
        return self.mujoco_deg - self.simulation_deg

    @property
    def mujoco_minus_impulse(self) -> float:
        return self.mujoco_deg - self.impulse_deg


def drop_case(trailer: TrailerType, cargo: Cargo, drop_m: float, tyres: Tyres, heel_rad: float = 0.0,
              slope_rad: float = 0.0) -> DropCase:
    return DropCase(trailer, cargo, drop_m, heel_rad=heel_rad, slope_rad=slope_rad,
                    stiffness_n_per_m=tyres.stiffness_n_per_m, damping_ns_per_m=tyres.damping_ns_per_m)


def simulated(trailer: TrailerType, cargo: Cargo, drop_m: float, tyres: Tyres, heel_rad: float = 0.0,
              slope_rad: float = 0.0, run_length_s: float = 2.0, law: ContactLaw | None = None, solver=None):
    """The project's simulation of the same drop (:func:`rollover_core.simulation.simulate_bump`),
    on the tyres' contact law or on ``law``, with the default ``solver`` settings or those."""
    return simulate_bump(assemble_unit(trailer, cargo), drop_m, contact=law or tyres.law(trailer),
                         run_length_s=run_length_s, field=effective_field(heel_rad, slope_rad), solver=solver)


def compare(trailer: TrailerType, cargo: Cargo, drop_m: float, tyres: Tyres, heel_rad: float = 0.0,
            slope_rad: float = 0.0, run_length_s: float = 2.0, settings: EngineSettings | None = None) -> Comparison:
    """ϕ2 of the drop under B in MuJoCo, in the project's simulation, and analytically."""
    engine = mujoco_drop(drop_case(trailer, cargo, drop_m, tyres, heel_rad, slope_rad),
                         settings or tyres.settings, run_length_s)
    started = time.perf_counter()
    ours = simulated(trailer, cargo, drop_m, tyres, heel_rad, slope_rad, run_length_s)
    simulation_s = time.perf_counter() - started
    unit, field = assemble_unit(trailer, cargo), effective_field(heel_rad, slope_rad)
    analytic = {f: bump_response(unit, drop_m, f, field=field).phi2_deg for f in ("impulse", "exact", "thesis")}
    return Comparison(mujoco_deg=engine.phi2_deg, simulation_deg=ours.phi2_deg, impulse_deg=analytic["impulse"],
                      exact_deg=analytic["exact"], thesis_deg=analytic["thesis"], mujoco_rollover=engine.rollover,
                      simulation_rollover=ours.rollover, mujoco_s=engine.wall_s, simulation_s=simulation_s)


def critical_drop_m(trailer: TrailerType, cargo: Cargo, tyres: Tyres, engine: str, *, run_length_s: float = 3.0,
                    highest_m: float = 0.3, resolution_m: float = 1.0e-4) -> tuple[float | None, float]:
    """The smallest drop under B that rolls the unit over, by bisection to ``resolution_m``
    [m], in ``engine`` ("mujoco" or "simulation"), level ground; None when ``highest_m``
    does not. Also the engine's time spent [s]."""
    if engine not in ("mujoco", "simulation"):
        raise InputError("engine", "must be mujoco or simulation")
    spent = 0.0

    def rolls(drop_m: float) -> bool:
        nonlocal spent
        if engine == "mujoco":
            result = mujoco_drop(drop_case(trailer, cargo, drop_m, tyres), tyres.settings, run_length_s)
            spent += result.wall_s
            return result.rollover
        started = time.perf_counter()
        result = simulated(trailer, cargo, drop_m, tyres, run_length_s=run_length_s)
        spent += time.perf_counter() - started
        return result.rollover

    low, high = 0.0, highest_m
    if not rolls(high):
        return None, spent
    while high - low > resolution_m:
        middle = 0.5 * (low + high)
        if rolls(middle):
            high = middle
        else:
            low = middle
    return 0.5 * (low + high), spent


@dataclass(frozen=True)
class ConvergencePoint:
    timestep_s: float
    pad_mass_kg: float
    phi2_deg: float


def convergence_study(trailer: TrailerType, cargo: Cargo, drop_m: float, tyres: Tyres, timesteps_s, pad_masses_kg,
                      run_length_s: float = 2.0) -> tuple[list[ConvergencePoint], list[ConvergencePoint]]:
    """ϕ2 in MuJoCo over the time steps at the tyres' pad mass, and over the pad masses at
    the tyres' time step (a pad mass must be at least timestep · c)."""
    base = tyres.settings
    case = drop_case(trailer, cargo, drop_m, tyres)

    def point(settings):
        return ConvergencePoint(settings.timestep_s, settings.pad_mass_kg,
                                mujoco_drop(case, settings, run_length_s).phi2_deg)

    by_step = [point(replace(base, timestep_s=dt)) for dt in timesteps_s]
    by_mass = [point(replace(base, pad_mass_kg=m)) for m in pad_masses_kg]
    return by_step, by_mass
