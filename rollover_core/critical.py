"""Critical values: the input at which the unit starts to roll over.

One vectorised root finder serves all of them. It brackets the first sign change of a
signed margin (negative = survives, positive = rolls over) on a grid, then narrows the
bracket by the Illinois variant of false position, falling back to bisection where an end
is infinite (the unit already tips before the impact). Tolerance: the bracket is narrowed
to ``xtol`` (default 1e-9 in the input's own units, i.e. 1 nm for a bump height); the
value returned is the bracket's midpoint, so it is within ``xtol/2`` of the crossing.
"""

from __future__ import annotations

import math
import sys
from typing import Callable

import numpy as np
from scipy.optimize import brentq

from .bump import DEFAULT_FORMULATION, check_formulation, excess_of_drop, excess_of_drop_arrays, unit_arrays
from .conditions import level_as_none
from .errors import InputError
from .rigid_unit import RigidUnit

DEFAULT_XTOL = 1e-9
BUMP_GRID = 4
"""Steps of the scan that brackets a critical bump height (0.25 m each over 0–1 m)."""
MAX_BUMP_HEIGHT_M = 1.0
"""Bump heights searched for rollover: 0 to 1 m. Port bumps and edges are centimetres."""


def _first_positive(points, values):
    """Along axis 0 of sorted samples: the last negative one and the first positive one."""
    upper = np.argmax(values >= 0.0, axis=0)[None]
    lower = np.maximum(upper - 1, 0)

    def pick(array, index):
        return np.take_along_axis(array, index, axis=0)[0]

    return pick(points, lower), pick(values, lower), pick(points, upper), pick(values, upper)


def first_crossing(margin: Callable, lo, hi, *, xtol: float = DEFAULT_XTOL, grid: int = 8, max_iter: int = 200):
    """Smallest x in [lo, hi] where ``margin(x)`` turns zero or positive, element-wise.

    Parameters
    ----------
    margin : callable
        Vectorised: takes an array of x of shape (k,) + the broadcast shape of ``lo`` and
        ``hi`` (k samples of every element) and returns margins of that shape; +inf is
        allowed.
    lo, hi : array_like
        Search interval, lo < hi, in the input's units.
    xtol : float
        Width to which the bracket is narrowed, in the input's units.
    grid : int
        Number of equal steps scanned for the first sign change; a crossing narrower
        than a step can be missed, so choose it for the margin at hand.

    Returns
    -------
    (x, found) : (numpy.ndarray, numpy.ndarray of bool)
        The crossing (NaN where ``found`` is False). Where margin(lo) ≥ 0, x = lo.
    """
    if not (xtol > 0.0 and np.isfinite(xtol)):
        raise InputError("xtol", "must be a finite number greater than zero")
    if grid < 1:
        raise InputError("grid", "must be at least 1")
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if np.any(~(hi > lo)):
        raise InputError("hi", "must be greater than lo")
    trailing = (1,) * max(lo.ndim, hi.ndim)
    steps = np.linspace(0.0, 1.0, grid + 1).reshape((grid + 1,) + trailing)
    points = lo + (hi - lo) * steps
    values = np.asarray(margin(points), dtype=float)
    found = (values >= 0.0).any(axis=0)
    at_lo = values[0] >= 0.0
    a, fa, b, fb = _first_positive(points, values)
    active = found & ~at_lo
    a_kept = np.zeros(a.shape, dtype=bool)
    b_kept = np.zeros(a.shape, dtype=bool)
    for _ in range(max_iter):
        active &= (b - a) > xtol
        if not active.any():
            break
        finite = np.isfinite(fa) & np.isfinite(fb) & (fb != fa)
        with np.errstate(invalid="ignore", divide="ignore"):
            secant = b - fb * (b - a) / (fb - fa)
        x = np.where(finite & (secant > a) & (secant < b), secant, 0.5 * (a + b))
        probe = np.where(active, x, a)
        values = np.asarray(margin(probe[None]), dtype=float)[0]
        # Where the search is active the margin is negative (or NaN) at a and positive at b,
        # so the probe replaces b where its margin is positive, a elsewhere.
        upper = values >= 0.0
        new_a, new_fa = np.where(upper, a, probe), np.where(upper, fa, values)
        new_b, new_fb = np.where(upper, probe, b), np.where(upper, values, fb)
        # Illinois: an end that stays twice running has its margin halved, so that false
        # position cannot stall on one side.
        stays_a = active & (new_a == a)
        stays_b = active & (new_b == b)
        new_fa = np.where(stays_a & a_kept, new_fa * 0.5, new_fa)
        new_fb = np.where(stays_b & b_kept, new_fb * 0.5, new_fb)
        a_kept, b_kept = stays_a, stays_b
        exact = active & (new_fb == 0.0)
        a = np.where(active, np.where(exact, new_b, new_a), a)
        fa = np.where(active, new_fa, fa)
        b = np.where(active, new_b, b)
        fb = np.where(active, new_fb, fb)
        active &= ~exact
    result = np.where(at_lo, lo, np.where(found, 0.5 * (a + b), np.nan))
    return result, found


def critical_bump_height_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation=DEFAULT_FORMULATION,
                                max_height_m=MAX_BUMP_HEIGHT_M, xtol=DEFAULT_XTOL, field=None):
    """Critical bump height (ϕ2 reaches 90°) for the bump under B, shape-generic [m].

    Arguments as :func:`rollover_core.bump.bump_arrays`, without ``d``; ``field`` the
    effective field [m/s²] of shape (3,) or (3, ...), None for level, still ground.

    Returns
    -------
    numpy.ndarray
        The smallest drop d ∈ [0, max_height_m] at which the unit rolls over; 0 where it
        is unstable at rest; +inf where it survives every drop up to ``max_height_m``.
    """
    field = level_as_none(field)
    vectors = (r_B, r_C, r_G) if field is None else (r_B, r_C, r_G, field)
    shape = np.broadcast_shapes(np.shape(m_G), np.shape(m_A), np.shape(m_B), _scenario_shape(inertia_G, 2),
                                *(_scenario_shape(v, 1) for v in vectors))
    # A leading sample axis on every input lets one call evaluate many bump heights.
    r_B, r_C, r_G, *field = (_with_sample_axis(v, 1) for v in vectors)
    field = field[0] if field else None
    inertia_G = _with_sample_axis(inertia_G, 2)

    margin = excess_of_drop_arrays(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation, field)
    # The margin rises steadily with the drop, so a coarse scan suffices to bracket it.
    heights, found = first_crossing(margin, np.zeros(shape), np.full(shape, float(max_height_m)), xtol=xtol,
                                    grid=BUMP_GRID)
    return np.where(found, heights, np.inf)


def _with_sample_axis(value, lead: int):
    """A vector (``lead`` 1) or tensor (2), as an array with its components on the first
    ``lead`` axes or as a tuple of components, with a new axis before the scenarios'."""
    if isinstance(value, tuple):
        return tuple(_with_sample_axis(item, lead - 1) for item in value)
    return np.expand_dims(np.asarray(value, dtype=float), lead)


def _scenario_shape(value, lead: int) -> tuple:
    """The scenarios' shape of a vector or tensor as :func:`_with_sample_axis` takes it."""
    if isinstance(value, tuple):
        return np.broadcast_shapes(*(_scenario_shape(item, lead - 1) for item in value))
    return np.shape(value)[lead:]


def first_crossing_scalar(margin: Callable[[float], float], lo: float, hi: float, *,
                          xtol: float = DEFAULT_XTOL, grid: int = 8) -> float | None:
    """:func:`first_crossing` for one element and a margin on plain floats.

    Scans ``grid`` equal steps from ``lo`` and stops at the first margin ≥ 0, then
    narrows that step with Brent's method (scipy's ``brentq``) to ``xtol``. Returns
    ``lo`` if margin(lo) ≥ 0, None if no step crosses.
    """
    if not (xtol > 0.0 and math.isfinite(xtol)):
        raise InputError("xtol", "must be a finite number greater than zero")
    if grid < 1:
        raise InputError("grid", "must be at least 1")
    if not hi > lo:
        raise InputError("hi", "must be greater than lo")

    scanned = {}

    def finite_margin(x):
        # Brent's method starts by evaluating both ends, which the scan already did; and it
        # needs finite values, where the sign is all that an infinite margin says.
        value = scanned[x] if x in scanned else margin(x)
        return min(value, sys.float_info.max)

    previous = None
    for step in range(grid + 1):
        x = lo + (hi - lo) * step / grid
        value = margin(x)
        if value >= 0.0:
            if previous is None:
                return lo
            scanned[x] = value
            return brentq(finite_margin, previous, x, xtol=xtol)
        previous, scanned = x, {x: value}
    return None


def critical_bump_height(unit: RigidUnit, formulation: str = DEFAULT_FORMULATION, *,
                         max_height_m: float = MAX_BUMP_HEIGHT_M, xtol: float = DEFAULT_XTOL,
                         field: tuple[float, float, float] | None = None) -> float:
    """Critical bump height of one unit: the drop under B at which ϕ2 reaches 90° [m].

    Returns 0.0 for a unit that is unstable at rest and ``math.inf`` for one that
    survives every drop up to ``max_height_m`` [m]. Accurate to ``xtol`` [m]. ``field``:
    the effective field in the unit's frame [m/s²]
    (:func:`rollover_core.conditions.effective_field`); None for level, still ground.
    """
    check_formulation(formulation)
    return critical_height_of_excess(excess_of_drop(**unit_arrays(unit), formulation=formulation, field=field),
                                     max_height_m=max_height_m, xtol=xtol)


def critical_height_of_excess(excess: Callable[[float], float], *, max_height_m: float = MAX_BUMP_HEIGHT_M,
                              xtol: float = DEFAULT_XTOL) -> float:
    """:func:`critical_bump_height` of the unit whose
    :func:`rollover_core.bump.excess_of_drop` is ``excess`` [m]."""
    height = first_crossing_scalar(excess, 0.0, float(max_height_m), xtol=xtol, grid=BUMP_GRID)
    return math.inf if height is None else float(height)
