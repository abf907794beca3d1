"""The thesis' multibody bump model (sec. 2.9, eq. 27–31), compiled and fast.

The rigid unit hangs on a spherical joint at the coupling C and stands on its two
running-gear sets A and B through a tyre contact law: a spring and damper that never
pulls (eq. 27) and a regularised friction law (eq. 28–31). Gravity is the effective field
of the operating conditions (``field=``). The ground under each set is a function of time
(:class:`GroundProfile`); the thesis' scenario is the drop by d under B at t = 0
(:func:`simulate_bump`). Towing at a speed over a road profile under each set, the
critical towing speed and the roll mode on the tyres are in :mod:`.towing`.

>>> from rollover_core.rigid_unit import thesis_unit
>>> result = simulate_bump(thesis_unit(), 0.05)            # doctest: +SKIP
>>> result.phi2_deg, result.t_peak_s, result.rollover      # doctest: +SKIP
"""

from .curve import tilt_curve, trailer_contact
from .ground import GroundProfile
from .run import (
    METHODS,
    SIDES,
    ContactLaw,
    SimulationResult,
    SolverSettings,
    initial_state,
    simulate,
    simulate_bump,
)
from .towing import (
    CriticalSpeedResult,
    LevelChange,
    Route,
    RoadProfile,
    RollMode,
    TowingResult,
    critical_towing_speed,
    roll_mode,
    roll_period_s,
    towing_run,
)

__all__ = [
    "METHODS",
    "SIDES",
    "ContactLaw",
    "CriticalSpeedResult",
    "GroundProfile",
    "LevelChange",
    "Route",
    "RoadProfile",
    "RollMode",
    "SimulationResult",
    "SolverSettings",
    "TowingResult",
    "critical_towing_speed",
    "initial_state",
    "roll_mode",
    "roll_period_s",
    "simulate",
    "simulate_bump",
    "tilt_curve",
    "towing_run",
    "trailer_contact",
]
