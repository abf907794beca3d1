"""Uncertainty of the declared centre of gravity: the worst case and the probabilities.

A cargo's centre of gravity is declared, not measured, often only to ±0.1–0.2 m. Given
tolerances on the CG height, the lateral offset, the position along the trailer and on the
mass (as a fraction of the cargo's mass), this module finds

- the worst case: the point with the smallest tilt margin among the 16 corners of the
  tolerance box, the nominal point and the 8 points one tolerance away along each
  variable; and the smallest critical bump height over those points;
- the probability of rollover at the design bump, and of a tilt margin below the required
  one (a rollover counts as below), with its standard error: each variable independently
  normal with its tolerance as 2σ, truncated at ±3σ. The N samples are randomised
  quasi-Monte Carlo points: :data:`SCRAMBLINGS` independent scramblings of a Sobol
  sequence (``scipy.stats.qmc``), mapped through the truncated normal's inverse
  distribution function. They cover the tolerance box more evenly than independent
  draws, so fewer of them give the same error; the spread of the scramblings' own
  estimates states it. A fixed seed makes the figures reproducible.

Everything runs on the batch path (:mod:`rollover_core.batch`): the points and the samples
are evaluated together, in passes of at most :data:`PASS_POINTS`. What a "point" is (a
thesis unit, or a trailer with a cargo) is left to an ``evaluate`` function, so that the
same search serves the command line and the assessment.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr, ndtri
from scipy.stats import qmc

from .batch import bump_batch, critical_bump_heights, thesis_arrays
from .bump import DEFAULT_FORMULATION, check_formulation
from .errors import InputError, checked_number
from .rigid_unit import THESIS_STANDARD

VARIABLES = ("cg_height_m", "cg_lateral_m", "cg_along_m", "mass_fraction")
"""The uncertain variables, in this order everywhere: CG height [m], CG lateral offset
[m], CG position along the trailer [m], cargo mass as a fraction of the declared one [-]."""

DEFAULT_SAMPLES = 4096
"""16 scramblings of 256 Sobol points: at most the standard error that 10 000 independent
samples had (tests/core/test_uncertainty.py), at 0.41 of their cost."""
SCRAMBLINGS = 16
"""Independent scramblings of the Sobol points; the spread of their estimates gives the
standard error (with 15 degrees of freedom)."""
DEFAULT_SEED = 20130601
HISTOGRAM_BINS = 30
"""Bins of the sampled ϕ2's histogram."""
TRUNCATION_SIGMA = 3.0
"""Samples are normal with the tolerance as 2σ, redrawn beyond ±3σ."""
PASS_POINTS = 20_000
"""Most points evaluated at once: the default sample count and the search points go in one
pass, which pays the model's fixed overhead once. Its temporaries are some 160 kB each;
a process that evaluates many (the service) should let its allocator keep them on the
heap, or each is mapped and faulted in afresh, which costs as much again."""


@dataclass(frozen=True)
class Tolerances:
    """± tolerances on the declared centre of gravity and mass.

    Attributes
    ----------
    cg_height_m : float
        On the CG height [m].
    cg_lateral_m : float
        On the CG's lateral offset [m].
    cg_along_m : float
        On the CG's position along the trailer [m].
    mass_fraction : float
        On the cargo mass, as a fraction of it [-] (0.03 for ±3 %); below 1.
    """

    cg_height_m: float = 0.0
    cg_lateral_m: float = 0.0
    cg_along_m: float = 0.0
    mass_fraction: float = 0.0

    def __post_init__(self):
        for name in VARIABLES:
            checked_number(name, getattr(self, name), minimum=0.0, strictly=False)
        if self.mass_fraction * TRUNCATION_SIGMA / 2.0 >= 1.0:
            raise InputError("mass_fraction", f"must be below {2.0 / TRUNCATION_SIGMA:.3g} (a cargo keeps some mass)")

    @property
    def values(self) -> tuple[float, float, float, float]:
        """The tolerances in the order of :data:`VARIABLES`."""
        return (self.cg_height_m, self.cg_lateral_m, self.cg_along_m, self.mass_fraction)

    @property
    def any(self) -> bool:
        return any(value > 0.0 for value in self.values)


NONE = Tolerances()


@dataclass(frozen=True)
class Evaluation:
    """What ``evaluate`` returns for K points: arrays of shape (K,).

    ``tilt_margin_deg`` is 90° − ϕ2 on the worse side at the design bump (0 on rollover),
    ``rollover`` whether either side rolls over there.
    """

    phi2_deg: np.ndarray
    tilt_margin_deg: np.ndarray
    rollover: np.ndarray


@dataclass(frozen=True)
class UncertaintyResult:
    """The worst case within the tolerances and the probabilities (module docstring).

    ``worst_offsets`` is the worst point as deviations from the declared values, in the
    order of :data:`VARIABLES` ([m, m, m, -]). ``worst_critical_bump_height_m`` is None when
    no drop up to the search limit rolls any of the points over.
    """

    worst_offsets: tuple[float, float, float, float]
    worst_phi2_deg: float
    worst_tilt_margin_deg: float
    worst_rollover: bool
    worst_critical_bump_height_m: float | None
    p_rollover: float
    p_below_margin: float
    p_rollover_standard_error: float
    p_below_margin_standard_error: float
    """Standard errors of the two probabilities [-], from the spread of the estimates of the
    :data:`SCRAMBLINGS` independent scramblings, at least 1/samples; 0 without tolerances
    (the probabilities are then exact)."""
    samples: int
    seed: int
    safety_margin_deg: float
    phi2_histogram: dict
    """The sampled ϕ2 on the worse side at the design bump, binned: ``edges_deg`` (bins + 1
    edges [°]) and ``counts`` (samples per bin); a rollover counts as 90°."""

    def to_dict(self) -> dict:
        return dict(vars(self))


def search_points(tolerances: Tolerances) -> np.ndarray:
    """The points of the worst-case search as offsets from the declared values, (4, 25):
    the nominal point, the 8 points one tolerance away along each variable, and the 16
    corners of the tolerance box."""
    tol = np.array(tolerances.values)
    points = [np.zeros(4)]
    for i in range(4):
        for sign in (-1.0, 1.0):
            step = np.zeros(4)
            step[i] = sign * tol[i]
            points.append(step)
    points.extend(np.array(signs) * tol for signs in itertools.product((-1.0, 1.0), repeat=4))
    return np.array(points).T


def sample_count(samples: int) -> int:
    """The points actually evaluated for ``samples`` asked: a whole number of points per
    scrambling, at least ``samples``."""
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise InputError("samples", "must be a whole number of at least 1")
    return -(-samples // SCRAMBLINGS) * SCRAMBLINGS


def truncated_normal_samples(tolerances: Tolerances, samples: int, seed: int) -> np.ndarray:
    """Offsets from the declared values, (4, :func:`sample_count` (samples)): normal with
    σ = tolerance/2, truncated at ±3σ. The columns are :data:`SCRAMBLINGS` blocks of equal
    size, one independent scrambling of the Sobol points each. A variable without tolerance
    stays at 0."""
    count = sample_count(samples)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("seed", "must be a whole number of at least 0")
    return _kept_draws(count, seed) * (np.array(tolerances.values) / 2.0)[:, None]


@functools.lru_cache(maxsize=4)
def _kept_draws(count: int, seed: int) -> np.ndarray:
    """Standard truncated normal points (4, count), read-only. They are the same for every
    cargo of a sample count and seed, so a few are kept for the next assessment."""
    per_scrambling = count // SCRAMBLINGS
    low = ndtr(-TRUNCATION_SIGMA)
    width = ndtr(TRUNCATION_SIGMA) - low
    blocks = []
    for stream in np.random.SeedSequence(seed).spawn(SCRAMBLINGS):
        sobol = qmc.Sobol(d=4, scramble=True, seed=np.random.default_rng(stream))
        # random_base2 needs a power of two; other counts take the first points of the next.
        points = sobol.random_base2(max(0, math.ceil(math.log2(per_scrambling))))[:per_scrambling]
        blocks.append(ndtri(low + width * points).T)
    draws = np.concatenate(blocks, axis=1)
    draws.setflags(write=False)
    return draws


def _estimate(hits: np.ndarray) -> tuple[float, float]:
    """A probability and its standard error from hits (SCRAMBLINGS blocks of points).

    The error is at least one point's worth, 1/N: when every scrambling gives the same
    count (none or all of the points roll over) their spread says 0, although a rare
    outcome may still have been missed."""
    hits = np.asarray(hits, dtype=float)
    per_scrambling = hits.reshape(SCRAMBLINGS, -1).mean(axis=1)
    spread = float(per_scrambling.std(ddof=1) / math.sqrt(SCRAMBLINGS))
    return float(per_scrambling.mean()), max(spread, 1.0 / hits.size)


def assess_uncertainty(evaluate: Callable[[np.ndarray], Evaluation],
                       critical_heights: Callable[[np.ndarray], np.ndarray],
                       tolerances: Tolerances, safety_margin_deg: float, *,
                       samples: int = DEFAULT_SAMPLES, seed: int = DEFAULT_SEED) -> UncertaintyResult:
    """The worst case and the probabilities for one declared cargo.

    Parameters
    ----------
    evaluate : callable
        Takes offsets (4, K) from the declared values in the order of :data:`VARIABLES`
        and returns the :class:`Evaluation` of those K points at the design bump.
    critical_heights : callable
        Takes offsets (4, K) and returns the critical bump height of each point [m]
        (worse side; +inf where no drop up to the search limit rolls it over).
    tolerances : Tolerances
    safety_margin_deg : float
        The required tilt margin [°].
    samples, seed : int
        Monte Carlo sample count and the seed of its generator. Without tolerances every
        sample is the declared cargo, so the probabilities are its own 0 or 1, exactly.
    """
    margin_required = checked_number("safety_margin_deg", safety_margin_deg, minimum=0.0, strictly=False)
    points = search_points(tolerances)
    offsets = truncated_normal_samples(tolerances, samples, seed)
    if tolerances.any:
        # The search points and the samples together: each is evaluated on its own.
        both = _in_passes(evaluate, np.concatenate((points, offsets), axis=1))
        count = points.shape[1]
        at_points, sampled = (Evaluation(*(np.asarray(values)[part] for values in
                                           (both.phi2_deg, both.tilt_margin_deg, both.rollover)))
                              for part in (slice(None, count), slice(count, None)))
    else:
        at_points = evaluate(points)
    heights = np.asarray(critical_heights(points), dtype=float)
    # Rollover is worse than any margin; of the points that roll over, the one that does so
    # at the smallest drop is the worst.
    rolls = np.asarray(at_points.rollover, dtype=bool)
    if rolls.any():
        worst = int(np.flatnonzero(rolls)[np.argmin(heights[rolls])])
    else:
        worst = int(np.argmin(at_points.tilt_margin_deg))
    lowest = float(np.min(heights))
    if tolerances.any:
        rolls = np.asarray(sampled.rollover, dtype=bool)
        below = rolls | (np.asarray(sampled.tilt_margin_deg) < margin_required)
        (p_rollover, p_rollover_error), (p_below, p_below_error) = _estimate(rolls), _estimate(below)
        sampled_phi2 = np.where(rolls, 90.0, np.asarray(sampled.phi2_deg, dtype=float))
    else:
        # Without tolerances every sample is the declared cargo: the probabilities are 0 or 1.
        rolls = bool(at_points.rollover[0])
        p_rollover = float(rolls)
        p_below = float(rolls or at_points.tilt_margin_deg[0] < margin_required)
        p_rollover_error = p_below_error = 0.0
        sampled_phi2 = np.full(offsets.shape[1], 90.0 if rolls else float(at_points.phi2_deg[0]))
    return UncertaintyResult(
        worst_offsets=tuple(float(v) for v in points[:, worst]),
        worst_phi2_deg=float(at_points.phi2_deg[worst]),
        worst_tilt_margin_deg=float(at_points.tilt_margin_deg[worst]),
        worst_rollover=bool(at_points.rollover[worst]),
        worst_critical_bump_height_m=lowest if math.isfinite(lowest) else None,
        p_rollover=p_rollover,
        p_below_margin=p_below,
        p_rollover_standard_error=p_rollover_error,
        p_below_margin_standard_error=p_below_error,
        samples=offsets.shape[1],
        seed=int(seed),
        safety_margin_deg=margin_required,
        phi2_histogram=phi2_histogram(sampled_phi2),
    )


def _in_passes(evaluate: Callable[[np.ndarray], Evaluation], offsets: np.ndarray) -> Evaluation:
    """``evaluate(offsets)`` in passes of equal size, none over :data:`PASS_POINTS` points."""
    count = offsets.shape[1]
    passes = -(-count // PASS_POINTS)
    if passes == 1:
        return evaluate(offsets)
    size = -(-count // passes)
    parts = [evaluate(offsets[:, start:start + size]) for start in range(0, count, size)]
    return Evaluation(*(np.concatenate([np.asarray(getattr(part, name)) for part in parts])
                        for name in ("phi2_deg", "tilt_margin_deg", "rollover")))


def phi2_histogram(phi2_deg: np.ndarray, bins: int = HISTOGRAM_BINS) -> dict:
    """Sampled ϕ2 [°] as ``{"edges_deg": [...], "counts": [...]}`` over their own range
    (a range of 1° about the value when they are all alike)."""
    low, high = float(np.min(phi2_deg)), float(np.max(phi2_deg))
    if high - low < 1e-9:
        low, high = low - 0.5, high + 0.5
    counts, edges = np.histogram(phi2_deg, bins=bins, range=(low, high))
    return {"edges_deg": [float(e) for e in edges], "counts": [int(c) for c in counts]}


def thesis_uncertainty(variables: dict, tolerances: Tolerances, safety_margin_deg: float = 5.0,
                       formulation: str = DEFAULT_FORMULATION, *, samples: int = DEFAULT_SAMPLES,
                       seed: int = DEFAULT_SEED) -> UncertaintyResult:
    """:func:`assess_uncertainty` for the thesis' setup, the bump ``dz`` under B.

    ``variables`` are the thesis' and the condition variables of
    :func:`rollover_core.batch.thesis_arrays` (the standard setup fills in the rest). The
    tolerances apply to rG_z, Gdisp_x, rG_y and load_m (as a fraction).
    """
    check_formulation(formulation)
    declared = {**THESIS_STANDARD, **variables}

    def arrays(offsets):
        return thesis_arrays(**{**declared, "rG_z": declared["rG_z"] + offsets[0],
                                "Gdisp_x": declared["Gdisp_x"] + offsets[1], "rG_y": declared["rG_y"] + offsets[2],
                                "load_m": declared["load_m"] * (1.0 + offsets[3])})

    def evaluate(offsets):
        out = bump_batch(**arrays(offsets), formulation=formulation)
        return Evaluation(phi2_deg=out["phi2_deg"], tilt_margin_deg=90.0 - out["phi2_deg"], rollover=out["rollover"])

    def critical(offsets):
        return critical_bump_heights(**{k: v for k, v in arrays(offsets).items() if k != "d"}, formulation=formulation)

    return assess_uncertainty(evaluate, critical, tolerances, safety_margin_deg, samples=samples, seed=seed)
