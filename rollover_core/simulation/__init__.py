"""The thesis' multibody bump model (sec. 2.9, eq. 27–31), compiled and fast.

The rigid unit hangs on a spherical joint at the coupling C and stands on its two
running-gear sets A and B through a tyre contact law: a spring and damper that never
pulls (eq. 27) and a regularised friction law (eq. 28–31). The ground under each set is a
function of time (:class:`GroundProfile`); the thesis' scenario is the drop by d under B
at t = 0 (:func:`simulate_bump`).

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

__all__ = [
    "METHODS",
    "SIDES",
    "ContactLaw",
    "GroundProfile",
    "SimulationResult",
    "SolverSettings",
    "initial_state",
    "simulate",
    "simulate_bump",
    "tilt_curve",
    "trailer_contact",
]
