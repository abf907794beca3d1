"""The towing run over the site's route at its towing speed, the critical speed and the
roll period (:mod:`rollover_core.simulation.towing`), as the verdict keeps them."""

from __future__ import annotations

import math

import numpy as np

from ..conditions import Conditions, Field
from ..rigid_unit import RigidUnit
from ..simulation import ContactLaw, Route, critical_towing_speed, roll_period_s, towing_run
from ..unit import TrailerType
from .types import Towing

KMH_PER_M_PER_S = 3.6
TOWING_SPEEDS_KMH = tuple(float(v) for v in range(1, 21))
"""The towing speeds an assessment's route is run at to find the critical speed [km/h]."""
TIME_SERIES_POINTS = 400
"""Most points of the run's time series kept for its chart."""


def towing(unit: RigidUnit, trailer: TrailerType, route: Route, conditions: Conditions, field: Field) -> Towing:
    """The run at the conditions' towing speed (none standing still), the sweep over
    :data:`TOWING_SPEEDS_KMH` for the critical speed, and the roll period on the tyres."""
    contact = ContactLaw(stiffness_n_per_m=trailer.tyre_stiffness_n_per_m,
                         damping_ns_per_m=trailer.tyre_damping_ns_per_m)
    profile_a, profile_b = route.profiles()
    speed = conditions.towing_speed_m_per_s
    speeds = np.array(TOWING_SPEEDS_KMH) / KMH_PER_M_PER_S
    kernel_field = None if field.is_level else tuple(field)
    sweep = critical_towing_speed(unit, profile_a, profile_b, speeds, contact, kernel_field)
    run = None
    if speed > 0.0:
        # A site speed on the grid has its run in the sweep already.
        on_grid = np.nonzero(speeds == speed)[0]
        run = (sweep.runs[on_grid[0]] if on_grid.size
               else towing_run(unit, profile_a, profile_b, speed, contact, kernel_field))
    time_s = phi_deg = ()
    if run is not None:
        step = -(-len(run.time_s) // TIME_SERIES_POINTS)
        time_s = tuple(float(t) for t in run.time_s[::step])
        phi_deg = tuple(float(math.degrees(p)) for p in run.phi_rad[::step])
    return Towing(
        speed_kmh=speed * KMH_PER_M_PER_S,
        phi_max_deg=None if run is None else float(run.phi_max_deg),
        rollover=None if run is None else bool(run.rollover),
        t_peak_s=None if run is None else float(run.t_peak_s),
        tilt_margin_deg=None if run is None or run.rollover else 90.0 - float(run.phi_max_deg),
        critical_speed_kmh=None if sweep.critical_speed_m_per_s is None
        else sweep.critical_speed_m_per_s * KMH_PER_M_PER_S,
        speeds_kmh=TOWING_SPEEDS_KMH,
        phi_max_by_speed_deg=tuple(float(v) for v in sweep.phi_max_deg),
        roll_period_s=float(roll_period_s(unit, contact, kernel_field)),
        route=tuple(route.changes),
        time_s=time_s,
        phi_deg=phi_deg,
    )
