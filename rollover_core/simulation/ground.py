"""Ground height under a running-gear set as a function of time.

A :class:`GroundProfile` is piecewise linear in time through given points; two points at
the same time make a step. Heights are relative to the level the unit stands on at rest
(the static tyre compression is added by the simulation), so a bump under B of height d
is ``GroundProfile.step(-d)``.

Piecewise linear covers the scenarios the model is meant for without touching the
integrator: a drop at t = 0 (the thesis' bump), an edge driven up at a forward speed (a
ramp over the time the tyre needs to climb it), and two level changes as the front and
the rear wheel pair pass an edge. Any other function of time can be sampled onto one with
:meth:`GroundProfile.from_function`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class GroundProfile:
    """Ground height z(t) [m], linear between points, constant outside them.

    Attributes
    ----------
    times_s : tuple of float
        Non-decreasing times [s]; a time given twice is a step from the first height
        to the second.
    heights_m : tuple of float
        Ground height at those times relative to the rest level [m] (up is positive).
    """

    times_s: tuple
    heights_m: tuple

    def __post_init__(self):
        times = tuple(float(t) for t in self.times_s)
        heights = tuple(float(z) for z in self.heights_m)
        if len(times) == 0 or len(times) != len(heights):
            raise InputError("ground", "needs as many heights as times, at least one")
        if not all(math.isfinite(v) for v in times + heights):
            raise InputError("ground", "times and heights must be finite numbers")
        if any(b < a for a, b in zip(times, times[1:])):
            raise InputError("ground", "times must not decrease")
        if any(a == b == c for a, b, c in zip(times, times[1:], times[2:])):
            raise InputError("ground", "a step takes exactly two points at the same time")
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "heights_m", heights)

    @classmethod
    def level(cls, height_m: float = 0.0) -> "GroundProfile":
        """Ground that stays at one height [m]."""
        return cls((0.0,), (height_m,))

    @classmethod
    def step(cls, change_m: float, at_s: float = 0.0) -> "GroundProfile":
        """A level change by ``change_m`` [m] at time ``at_s`` [s]; the bump is −d at 0."""
        return cls((at_s, at_s), (0.0, change_m))

    @classmethod
    def steps(cls, changes_m, at_s) -> "GroundProfile":
        """Several level changes, e.g. the front and the rear wheel pair over one edge.

        Parameters
        ----------
        changes_m : sequence of float
            Each change of the ground height [m].
        at_s : sequence of float
            When each happens [s], increasing.
        """
        if len(changes_m) != len(at_s) or len(at_s) == 0:
            raise InputError("ground", "needs one time for each level change")
        times, heights, level = [], [], 0.0
        for change, when in zip(changes_m, at_s):
            times += [when, when]
            heights += [level, level + change]
            level += change
        return cls(tuple(times), tuple(heights))

    @classmethod
    def ramp(cls, change_m: float, start_s: float, duration_s: float) -> "GroundProfile":
        """A level change spread linearly over ``duration_s`` [s] from ``start_s`` [s]."""
        if not (math.isfinite(duration_s) and duration_s > 0.0):
            raise InputError("duration_s", "must be greater than zero")
        return cls((start_s, start_s + duration_s), (0.0, change_m))

    @classmethod
    def from_function(cls, height, t_end_s: float, interval_s: float = 1e-3) -> "GroundProfile":
        """Sample a callable ``height(t) -> m`` every ``interval_s`` [s] up to ``t_end_s``."""
        if not (math.isfinite(interval_s) and interval_s > 0.0):
            raise InputError("interval_s", "must be greater than zero")
        n = max(2, int(math.ceil(t_end_s / interval_s)) + 1)
        times = np.linspace(0.0, t_end_s, n)
        return cls(tuple(times), tuple(float(height(t)) for t in times))

    def __call__(self, t_s: float) -> float:
        """Height at time ``t_s`` [m], right-continuous at a step."""
        return float(self.segment_at(t_s)[0])

    def segment_at(self, t_s: float) -> tuple[float, float]:
        """(height [m], rate [m/s]) at ``t_s``, taking the value after a step."""
        times, heights = self.times_s, self.heights_m
        if t_s < times[0]:
            return heights[0], 0.0
        # Last point at or before t: after a step the second point of the pair.
        index = int(np.searchsorted(times, t_s, side="right")) - 1
        if index >= len(times) - 1:
            return heights[-1], 0.0
        t0, t1 = times[index], times[index + 1]
        z0, z1 = heights[index], heights[index + 1]
        rate = (z1 - z0) / (t1 - t0)
        return z0 + rate * (t_s - t0), rate


def ground_segments(profile_A: GroundProfile, profile_B: GroundProfile, t_start_s: float,
                    t_end_s: float, offset_A_m: float, offset_B_m: float):
    """Merge two profiles into segments within which both are linear in time.

    Returns
    -------
    seg_times : ndarray, shape (S + 1,)
        Segment boundaries from ``t_start_s`` to ``t_end_s`` [s].
    seg_ground : ndarray, shape (S, 4)
        Height at each segment's start and rate, under A then B, with the static tyre
        compressions ``offset_A_m``, ``offset_B_m`` added [m, m/s].
    """
    inner = sorted(
        {t for t in profile_A.times_s + profile_B.times_s if t_start_s < t < t_end_s}
    )
    seg_times = np.array([t_start_s] + inner + [t_end_s], dtype=float)
    seg_ground = np.empty((len(seg_times) - 1, 4))
    for i, start in enumerate(seg_times[:-1]):
        z_A, rate_A = profile_A.segment_at(start)
        z_B, rate_B = profile_B.segment_at(start)
        seg_ground[i] = (z_A + offset_A_m, rate_A, z_B + offset_B_m, rate_B)
    return seg_times, seg_ground
