"""Compile the integrator before anyone waits for it.

numba compiles :mod:`.rosenbrock` on its first call, some 25 s on a small machine, and
keeps the machine code in its cache (``cache=True``: ``__pycache__`` beside the source, or
``NUMBA_CACHE_DIR``). :func:`warm_up` makes that first call: on an empty cache it compiles
and fills it (``make install``, the image's build), on a full one it loads the code (each
server process, before it reports ready), so that the first towing request costs what
the hundredth does.
"""

from __future__ import annotations

import time

import numpy as np
from numba.core.registry import CPUDispatcher

from ..rigid_unit import thesis_unit
from . import rosenbrock
from .run import simulate_bump
from .towing import RoadProfile, critical_towing_speed, towing_run


def compiled_functions() -> dict[str, CPUDispatcher]:
    """The integrator's compiled functions by name; each has the signatures compiled so far."""
    return {name: value for name, value in vars(rosenbrock).items() if isinstance(value, CPUDispatcher)}


def warm_up() -> float:
    """Run each way the core calls the integrator once, on the thesis' unit: a towing run,
    a critical-speed sweep and the bump; returns the time it took [s]."""
    start = time.perf_counter()
    unit = thesis_unit()
    drop = RoadProfile.steps([-0.05], [0.5])
    towing_run(unit, None, drop, 1.0, duration_s=0.5)
    critical_towing_speed(unit, drop, None, np.array([1.0, 2.0]), duration_s=0.5)
    simulate_bump(unit, 0.02)
    return time.perf_counter() - start
