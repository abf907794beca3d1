"""Towing over a sequence of level changes, and the unit's roll mode on its tyres.

The thesis proposes this as the next step (docs/model.md, "Towing over a sequence of level
changes"): the ground under each running-gear set is a road profile, height against
distance travelled, driven at a constant towing speed v, so that the ground level under
a set at time t is p(v t). A and B share one station along the trailer; a level change
under one side at a time is what tilts the unit, and changes in sequence at a spacing
near the roll period rock it up.
"""

from __future__ import annotations

import concurrent.futures
import math
import os
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..conditions import LEVEL_FIELD
from ..errors import InputError, checked_number
from ..rigid_unit import RigidUnit
from ..statics import normal_forces
from .dynamics import inertia_about
from .ground import GroundProfile
from . import rosenbrock
from .run import ContactLaw, SimulationResult, SolverSettings, _field, crossing_time, prepare, refined_peak, simulate

SETTLING_TIME_S = 3.0
"""How long a run goes on after the last level change [s] unless a duration is given."""

TOWING_SOLVER = SolverSettings(rtol=1e-5, atol=1e-7, max_step_s=2e-2)
"""Integration settings of a towing run: steps up to 20 ms, against 2 ms for the single
bump, and tolerances of 10⁻⁵ relative and 10⁻⁷ absolute (rad, rad/s), against 10⁻⁶ and
10⁻⁸. The roll periods are 0.26–1.6 s. Against runs at rtol 10⁻⁹ the largest tilt stays
within 4·10⁻⁴° (the 50 t and 60 t generators on the Houcon 40 ft under the seeded stern
ramp's conditions, over its route and over a 2.5 cm undulation, 1–20 km/h), far below
the 0.1° the answers are given to and the simulation's own 0.1–0.2° from the rigid
impact, and the critical speeds are the same; a 20-speed sweep takes a third less time
than at 10 ms steps and 10⁻⁶/3·10⁻⁸."""


@dataclass(frozen=True)
class RoadProfile:
    """Ground height under one running-gear set against distance travelled.

    Piecewise linear through the points, held at the first height before the first point
    and at the last height after the last one. Two points at the same distance make a
    step; a rise is better given over the length the tyre needs to climb it (about
    √(2 R h), some 0.2 m for a 5 cm edge), since a true step up is not physical.

    Attributes
    ----------
    distances_m : tuple of float
        Distance travelled [m], from 0, non-decreasing; one distance at most twice.
    heights_m : tuple of float
        Ground height there [m] (up is positive); the first is 0, the start level.
    """

    distances_m: tuple
    heights_m: tuple

    def __post_init__(self):
        distances = tuple(float(x) for x in self.distances_m)
        heights = tuple(float(z) for z in self.heights_m)
        if len(distances) == 0 or len(distances) != len(heights):
            raise InputError("road_profile", "needs as many heights as distances, at least one")
        if not all(math.isfinite(v) for v in distances + heights):
            raise InputError("road_profile", "distances and heights must be finite numbers")
        if distances[0] < 0.0:
            raise InputError("road_profile", "distances are travelled from 0: none may be negative")
        if heights[0] != 0.0:
            raise InputError("road_profile", "the first height is the start level, 0")
        if any(b < a for a, b in zip(distances, distances[1:])):
            raise InputError("road_profile", "distances must not decrease")
        if any(a == b == c for a, b, c in zip(distances, distances[1:], distances[2:])):
            raise InputError("road_profile", "a step takes exactly two points at the same distance")
        object.__setattr__(self, "distances_m", distances)
        object.__setattr__(self, "heights_m", heights)

    @classmethod
    def level(cls) -> "RoadProfile":
        """Level ground all the way."""
        return cls((0.0,), (0.0,))

    @classmethod
    def steps(cls, changes_m, at_m) -> "RoadProfile":
        """Level changes in sequence: each ``changes_m[i]`` [m] (+: a rise) at ``at_m[i]`` [m].

        The positions must not decrease; each change is a step (see the class notes on
        rises).
        """
        if len(changes_m) != len(at_m):
            raise InputError("road_profile", "needs one position for each level change")
        distances, heights, level = [0.0], [0.0], 0.0
        for change, where in zip(changes_m, at_m):
            distances += [where, where]
            heights += [level, level + change]
            level += change
        return cls(tuple(distances), tuple(heights))

    @property
    def length_m(self) -> float:
        """The largest distance of the profile [m]: where the ground stops changing."""
        return self.distances_m[-1]

    def at_speed(self, speed_m_per_s: float) -> GroundProfile:
        """The ground height against time when driven at ``speed_m_per_s`` [m/s]: p(v t)."""
        speed = checked_number("speed_m_per_s", speed_m_per_s, minimum=0.0)
        return GroundProfile(tuple(x / speed for x in self.distances_m), self.heights_m)


ROUTE_SIDES = ("left", "right", "both")
TYRE_RADIUS_M = 0.4
"""Tyre radius for the length a rise is climbed over, √(2 R h) [m]."""


@dataclass(frozen=True)
class LevelChange:
    """One level change of a route: at ``position_m`` along it [m], the ground under
    ``side`` ("left": A, "right": B, or "both") changes by ``height_change_m`` [m]
    (+: a rise)."""

    position_m: float
    height_change_m: float
    side: str

    def __post_init__(self):
        checked_number("position_m", self.position_m, minimum=0.0, strictly=False)
        change = checked_number("height_change_m", self.height_change_m)
        if change == 0.0:
            raise InputError("height_change_m", "must not be 0 (a level change changes the level)")
        if abs(change) > 0.5:
            raise InputError("height_change_m", "must be within ±0.5 m: port edges are centimetres")
        if self.side not in ROUTE_SIDES:
            raise InputError("side", f"must be one of {', '.join(ROUTE_SIDES)}")


@dataclass(frozen=True)
class Route:
    """A site's level changes in the order the unit meets them (docs/model.md, towing)."""

    changes: tuple

    def __post_init__(self):
        changes = tuple(self.changes)
        if not changes:
            raise InputError("route", "needs at least one level change")
        if not all(isinstance(c, LevelChange) for c in changes):
            raise InputError("route", "must be level changes")
        if any(b.position_m < a.position_m for a, b in zip(changes, changes[1:])):
            raise InputError("route", "positions must not decrease")
        object.__setattr__(self, "changes", changes)

    def profiles(self) -> tuple[RoadProfile, RoadProfile]:
        """The road profiles under A and under B. A drop is a step; a rise is climbed over
        √(2 R h) (:data:`TYRE_RADIUS_M`), since a true step up is not physical."""
        profiles = []
        for name in ("left", "right"):
            distances, heights, level = [0.0], [0.0], 0.0
            for change in self.changes:
                if change.side not in (name, "both"):
                    continue
                start = max(change.position_m, distances[-1])
                length = math.sqrt(2.0 * TYRE_RADIUS_M * change.height_change_m) if change.height_change_m > 0 else 0.0
                level += change.height_change_m
                if start == distances[-1] and length == 0.0 and len(distances) > 1 and distances[-2] == start:
                    heights[-1] = level  # a second drop at the same place deepens the step
                elif start == distances[-1]:
                    distances.append(start + length)
                    heights.append(level)
                else:
                    distances += [start, start + length]
                    heights += [heights[-1], level]
            profiles.append(RoadProfile(tuple(distances), tuple(heights)) if len(distances) > 1
                            else RoadProfile.level())
        return profiles[0], profiles[1]

    def words(self) -> str:
        """"a 3.0 cm drop at 0.0 m under the right side, then a 2.0 cm drop at 1.8 m ..." """
        parts = [f"a {abs(c.height_change_m) * 100:.1f} cm {'rise' if c.height_change_m > 0 else 'drop'} at "
                 f"{c.position_m:g} m under {'both sides' if c.side == 'both' else 'the ' + c.side + ' side'}"
                 for c in self.changes]
        return ", then ".join(parts)

    @classmethod
    def from_list(cls, changes: list[dict]) -> "Route":
        """The route of :meth:`to_list`, as an assessment stores it."""
        return cls(tuple(LevelChange(position_m=c["position_m"], height_change_m=c["height_change_m"], side=c["side"])
                         for c in changes))

    def to_list(self) -> list[dict]:
        return [{"position_m": c.position_m, "height_change_m": c.height_change_m, "side": c.side}
                for c in self.changes]


@dataclass(frozen=True)
class TowingResult:
    """The largest tilt of one towing run.

    Attributes
    ----------
    phi_max_deg : float
        Largest tilt over the run, the larger of the tilts about A–C and B–C at each
        instant [deg]; 90 if the unit rolls over.
    rollover : bool
        Whether the combined centre of gravity crossed A–C or B–C.
    t_peak_s : float
        When the largest tilt happens, or the crossing of 90° [s].
    speed_m_per_s : float
        Towing speed v [m/s].
    simulation : SimulationResult
        The run itself: time series of both tilts, tyre forces, ground and wheel heights.
    """

    phi_max_deg: float
    rollover: bool
    t_peak_s: float
    speed_m_per_s: float
    simulation: SimulationResult

    @property
    def time_s(self) -> np.ndarray:
        """Times of the run [s]."""
        return self.simulation.time_s

    @property
    def phi_rad(self) -> np.ndarray:
        """The larger of the tilts about A–C and B–C at each time [rad]."""
        return np.maximum(self.simulation.phi_A_rad, self.simulation.phi_B_rad)


def _profile(profile, name):
    if profile is None:
        return RoadProfile.level()
    if not isinstance(profile, RoadProfile):
        raise InputError(name, "must be a RoadProfile")
    return profile


def towing_run(unit: RigidUnit, profile_a: RoadProfile | None, profile_b: RoadProfile | None,
               speed_m_per_s: float, contact: ContactLaw | None = None, field=None,
               duration_s: float | None = None, **options) -> TowingResult:
    """Tow the unit at a constant speed over a road profile under each set (docs/model.md).

    The ground under A at time t is p_A(v t), under B p_B(v t); the tyre force follows the
    relative motion, F_z = k δ + c δ̇ with δ = z_ground − z_wheel, never pulling (eq. 27).

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    profile_a, profile_b : RoadProfile or None
        Ground under the left (A) and right (B) set; None for level ground.
    speed_m_per_s : float
        Towing speed v [m/s], greater than 0.
    contact : ContactLaw, optional
        Tyre contact (eq. 27–31); the thesis' standard (eq. 34) if omitted.
    field : 3 floats, optional
        The effective field f of the operating conditions [m/s²]; None for level, still
        ground.
    duration_s : float, optional
        Simulated time [s]; by default until the last point of either profile is reached
        plus :data:`SETTLING_TIME_S`.
    **options
        Passed to :func:`rollover_core.simulation.simulate` (``solver``, by default
        :data:`TOWING_SOLVER`; ``method``).

    Returns
    -------
    TowingResult
        The largest of the tilts about A–C and B–C over the run, rollover, its time.
    """
    profile_a = _profile(profile_a, "profile_a")
    profile_b = _profile(profile_b, "profile_b")
    speed = checked_number("speed_m_per_s", speed_m_per_s, minimum=0.0)
    options.setdefault("solver", TOWING_SOLVER)
    run = simulate(unit, ground_A=profile_a.at_speed(speed), ground_B=profile_b.at_speed(speed),
                   contact=contact, run_length_s=_duration(profile_a, profile_b, speed, duration_s),
                   field=field, **options)
    return _towing_result(run, speed)


def _duration(profile_a: RoadProfile, profile_b: RoadProfile, speed: float, duration_s: float | None) -> float:
    """The simulated time of a towing run [s]: as given, or to the profiles' end plus
    :data:`SETTLING_TIME_S`."""
    if duration_s is None:
        duration_s = max(profile_a.length_m, profile_b.length_m) / speed + SETTLING_TIME_S
    return checked_number("duration_s", duration_s, minimum=0.0)


def _towing_result(run: SimulationResult, speed: float) -> TowingResult:
    """The largest of the tilts about A–C and B–C over a run, or its rollover."""
    if run.rollover:
        crossed = run.phi_B_rad if run.rollover_side == "B" else run.phi_A_rad
        past = np.nonzero(crossed > 0.5 * math.pi)[0]
        # LSODA ends on the located crossing, at π/2 to solver precision.
        row = int(past[0]) if past.size else len(crossed) - 1
        return TowingResult(90.0, True, crossing_time(run.time_s, crossed, row), speed, run)
    # The larger tilt at its largest is that side's own largest.
    larger = run.phi_B_rad if run.phi_B_rad.max() >= run.phi_A_rad.max() else run.phi_A_rad
    phi_max, t_peak = refined_peak(run.time_s, larger)
    return TowingResult(float(np.degrees(phi_max)), False, t_peak, speed, run)


@dataclass(frozen=True)
class CriticalSpeedResult:
    """The largest tilt against towing speed over a grid, and the critical speed.

    Attributes
    ----------
    speeds_m_per_s : ndarray
        The speeds of the grid [m/s], in the order given.
    phi_max_deg : ndarray
        Largest tilt of the run at each speed [deg]; 90 where it rolls over.
    rollover : ndarray of bool
        Whether the unit rolls over at each speed.
    critical_speed_m_per_s : float or None
        The lowest speed of the grid at which it rolls over [m/s]; None if at none.
    runs : tuple of TowingResult
        The runs themselves.
    """

    speeds_m_per_s: np.ndarray
    phi_max_deg: np.ndarray
    rollover: np.ndarray
    critical_speed_m_per_s: float | None
    runs: tuple


def critical_towing_speed(unit: RigidUnit, profile_a: RoadProfile | None, profile_b: RoadProfile | None,
                          speeds_m_per_s, contact: ContactLaw | None = None, field=None,
                          duration_s: float | None = None, **options) -> CriticalSpeedResult:
    """The lowest towing speed of a grid that rolls the unit over (docs/model.md).

    One :func:`towing_run` at every speed; the tilt need not grow with speed (the
    excitation's period s/v meets the roll period at one speed), so no speed is skipped.
    Up to the first level change after the start all speeds meet the same ground, so one
    run serves them all up to there and each goes on from its own time; each result is its
    :func:`towing_run` to the integrator's tolerance.

    Parameters
    ----------
    speeds_m_per_s : array_like
        Towing speeds [m/s], each greater than 0; e.g. ``numpy.linspace(start, stop, n)``.
    Other parameters
        As :func:`towing_run`.
    """
    try:
        speeds = np.asarray(speeds_m_per_s, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError("speeds_m_per_s", "must be numbers") from None
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or not np.all(speeds > 0.0):
        raise InputError("speeds_m_per_s", "must be at least one finite speed, each greater than 0")
    runs = _runs_at_speeds(unit, profile_a, profile_b, [float(v) for v in speeds], contact, field, duration_s,
                           options)
    rollover = np.array([run.rollover for run in runs])
    critical = float(speeds[rollover].min()) if rollover.any() else None
    return CriticalSpeedResult(speeds, np.array([run.phi_max_deg for run in runs]), rollover, critical, runs)


def _start_level(profile: RoadProfile) -> tuple[float, float]:
    """The ground height just after distance 0 [m] (a step at 0 taken) and how far it holds
    [m]: the distance where the profile next changes, ``inf`` if it never does."""
    distances, heights = profile.distances_m, profile.heights_m
    i = 0
    while i + 1 < len(distances) and distances[i + 1] == 0.0:
        i += 1
    level = heights[i]
    while i + 1 < len(heights) and heights[i + 1] == level:
        i += 1
    return level, math.inf if i == len(distances) - 1 else distances[i]


def _runs_at_speeds(unit, profile_a, profile_b, speeds: list, contact, field, duration_s, options) -> tuple:
    """:func:`towing_run` at each speed [m/s], sharing what the speeds have in common.

    At speed v the ground at time t is p(v t). Until the first level change after the start,
    at distance s, every speed meets the same ground, the level just after 0, held still: the
    run up to s/v is one and the same motion for all of them. So one run goes to the latest
    s/v, stopping exactly at each speed's s/v on the way, and each speed goes on from there
    over its own ground. The stops change nothing but the step sizes, so each result is its
    own :func:`towing_run` to the integrator's tolerance (the same steps for a single speed).
    """
    profile_a = _profile(profile_a, "profile_a")
    profile_b = _profile(profile_b, "profile_b")
    (level_a, flat_a), (level_b, flat_b) = _start_level(profile_a), _start_level(profile_b)
    flat_m = min(flat_a, flat_b)
    if flat_m == 0.0 or options.get("method", "rosenbrock") != "rosenbrock":
        return tuple(towing_run(unit, profile_a, profile_b, v, contact, field, duration_s, **options)
                     for v in speeds)
    options = dict(options)
    stop_at_rollover = options.pop("stop_at_rollover", True)
    options.setdefault("solver", TOWING_SOLVER)
    model = prepare(unit, contact, field=field, **options)
    budget = model.settings.max_steps
    durations = [checked_number("run_length_s", _duration(profile_a, profile_b, v, duration_s),
                                minimum=0.0, strictly=True) for v in speeds]
    branch_times = [min(flat_m / v, duration) for v, duration in zip(speeds, durations)]

    level = np.array([[level_a + model.offset_A_m, 0.0, level_b + model.offset_B_m, 0.0]])
    pieces, shared = [], {}
    t, y, h, rows, accepted, rejected, over = 0.0, model.y0, None, 0, 0, 0, False
    for t_branch in sorted(set(branch_times)):
        if not over:
            record, status, more_accepted, more_rejected, h = model.integrate(
                y, np.array([t, t_branch]), level, t_branch, stop_at_rollover, h, budget - accepted - rejected)
            pieces.append(record if not pieces else record[1:])
            rows, accepted, rejected = rows + len(pieces[-1]), accepted + more_accepted, rejected + more_rejected
            t, y = record[-1, rosenbrock.REC_T], record[-1, rosenbrock.REC_Y: rosenbrock.REC_Y + len(y)]
            over = status == rosenbrock.STATUS_ROLLOVER
        shared[t_branch] = rows, accepted, rejected, over
    trunk = np.concatenate(pieces)

    def run_at(v, duration, t_branch):
        rows, accepted, rejected, over = shared[t_branch]
        record = trunk[:rows]
        if not over and t_branch < duration:
            seg_times, seg_ground = model.segments(profile_a.at_speed(v), profile_b.at_speed(v), t_branch, duration)
            # Row 0 is the shared state again, now over the changed ground: the trunk has it.
            branch, _, more_accepted, more_rejected, _ = model.integrate(
                trunk[rows - 1, rosenbrock.REC_Y: rosenbrock.REC_Y + len(model.y0)], seg_times, seg_ground,
                duration, stop_at_rollover, None, budget - accepted - rejected)
            record = np.concatenate((record, branch[1:]))
            accepted, rejected = accepted + more_accepted, rejected + more_rejected
        return _towing_result(model.result(record, accepted, rejected), v)

    # The branches are independent, and the integrator lets go of the interpreter while it
    # runs: they share the processor's cores.
    return tuple(_branch_pool().map(run_at, speeds, durations, branch_times))


_BRANCH_POOLS: dict[int, concurrent.futures.ThreadPoolExecutor] = {}
_branch_threads: int | None = None


def set_branch_threads(count: int | None) -> None:
    """How many threads each process gives the branches of a speed sweep; None: one per
    core. A server with several worker processes shares the cores among them."""
    global _branch_threads
    if count is not None:
        count = int(checked_number("towing_threads", count, minimum=1.0, strictly=False))
    if count != _branch_threads:
        _branch_threads = count
        for pool in _BRANCH_POOLS.values():
            pool.shutdown(wait=False)
        _BRANCH_POOLS.clear()


def branch_threads() -> int:
    """The threads of this process's branch pool."""
    return _branch_threads if _branch_threads is not None else (os.cpu_count() or 1)


def _branch_pool() -> concurrent.futures.ThreadPoolExecutor:
    """This process's threads for the branches (:func:`branch_threads`). By process, since
    a child forked from a process with a pool has the pool but not its threads."""
    pid = os.getpid()
    if pid not in _BRANCH_POOLS:
        _BRANCH_POOLS[pid] = concurrent.futures.ThreadPoolExecutor(max_workers=branch_threads(),
                                                                   thread_name_prefix="towing-branch")
    return _BRANCH_POOLS[pid]


@dataclass(frozen=True)
class RollMode:
    """The unit's small-amplitude roll on its tyres about its rest position.

    Attributes
    ----------
    period_s : float
        Period of the free roll, 2π/(ω √(1 − ζ²)) [s]: what a free-decay run shows.
    natural_period_s : float
        Undamped period 2π/ω [s].
    damping_ratio : float
        Its modal damping ratio ζ from the tyre dampers [-].
    axis : tuple of 3 floats
        Direction of its rotation axis through C, model axes [-], pointing rearward.
    """

    period_s: float
    natural_period_s: float
    damping_ratio: float
    axis: tuple


def roll_mode(unit: RigidUnit, contact: ContactLaw | None = None, field=None) -> RollMode:
    """Small-amplitude roll of the unit on its tyres, from the equations of motion linearised
    about the rest position (sec. 2.9 model).

    The unit turns about C by a small rotation θ. The tyre springs at A and B (k, eq. 27)
    and every force at rest taken as a dead load (the field on each mass, the tyre preloads
    N_A, N_B, and under a lateral field the friction that holds it) give the stiffness;
    J_C, the unit's inertia about C, the mass. Lateral friction holds A and B on the
    ground (eq. 28–31: below v_th it is a damper of some c_brk N / v_th), so the motion
    keeps the velocity of the pivot line across the trailer zero: the rotation axis passes
    through C and the pivot line. Of the two modes left, the roll is the one in which A and
    B move against each other; the other is the rear bouncing on both sets. The tyre
    dampers (c) give its damping ratio, and with it the period of the free roll, which a
    free-decay run of :func:`rollover_core.simulation.simulate` reproduces.

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    contact : ContactLaw, optional
        Tyre stiffness k and damping c of each set; the thesis' standard if omitted.
    field : 3 floats, optional
        The effective field f [m/s²]; None for level, still ground.

    Raises
    ------
    InputError
        ``unit`` when it is not stable on its tyres (no positive roll stiffness).
    """
    contact = ContactLaw() if contact is None else contact
    f = np.array(_field(field))
    n_a, n_b, _ = normal_forces(unit) if tuple(f) == LEVEL_FIELD else normal_forces(unit, tuple(f))
    r_C = np.array(unit.r_C_m)
    s_A, s_B, s_G = (np.array(p) - r_C for p in ((0.0, 0.0, 0.0), unit.r_B_m, unit.r_G_m))
    inertia = inertia_about(r_C, [(unit.mass_A_kg, np.zeros(3)), (unit.mass_B_kg, np.array(unit.r_B_m)),
                                  (unit.mass_G_kg, np.array(unit.r_G_m))], unit.inertia_G_kgm2)
    # The lateral friction at rest balances the field's moment about C's normal; it is
    # shared as the normal forces are, since A and B creep at one speed.
    masses = ((unit.mass_G_kg, s_G), (unit.mass_A_kg, s_A), (unit.mass_B_kg, s_B))
    yaw_moment = sum(m * (s[0] * f[1] - s[1] * f[0]) for m, s in masses)
    friction = yaw_moment / s_A[1]
    loads = [(m * f, s) for m, s in masses]
    loads += [(np.array([friction * n / (n_a + n_b), 0.0, n]), s) for n, s in ((n_a, s_A), (n_b, s_B))]
    # Second-order work of dead loads F at s under a rotation θ: −½ [(F·θ)(s·θ) − (F·s)|θ|²].
    geometric = -sum(0.5 * (np.outer(F, s) + np.outer(s, F)) - F @ s * np.eye(3) for F, s in loads)
    # Vertical motion of a wheel: (θ × s)_z = θ · (s_y, −s_x, 0).
    lift_A, lift_B = (np.array([s[1], -s[0], 0.0]) for s in (s_A, s_B))
    springs = np.outer(lift_A, lift_A) + np.outer(lift_B, lift_B)
    stiffness = geometric + contact.stiffness_n_per_m * springs
    damping = contact.damping_ns_per_m * springs
    # Lateral velocity of the pivot line, (θ × s_A)_x = θ_y s_z − θ_z s_y, held at zero.
    basis = scipy.linalg.null_space(np.array([[0.0, s_A[2], -s_A[1]]]))
    reduced_K, reduced_J, reduced_C = (basis.T @ m @ basis for m in (stiffness, inertia, damping))
    omega_sq, shapes = scipy.linalg.eigh(reduced_K, reduced_J)
    modes = basis @ shapes
    # The roll: A and B moving against each other most, relative to moving together.
    against = np.abs((lift_B - lift_A) @ modes) / (np.abs((lift_B + lift_A) @ modes) + np.abs((lift_B - lift_A) @ modes))
    roll = int(np.argmax(against))
    if not omega_sq[roll] > 0.0:
        raise InputError("unit", "is not stable on its tyres: it has no positive roll stiffness")
    omega = math.sqrt(omega_sq[roll])
    shape = shapes[:, roll]
    ratio = float(shape @ reduced_C @ shape / (2.0 * omega * (shape @ reduced_J @ shape)))
    if not ratio < 1.0:
        raise InputError("damping_ns_per_m", "the roll is overdamped: it does not oscillate")
    axis = modes[:, roll] / np.linalg.norm(modes[:, roll])
    if axis[1] > 0.0:
        axis = -axis
    natural = 2.0 * math.pi / omega
    return RollMode(natural / math.sqrt(1.0 - ratio * ratio), natural, ratio, tuple(float(c) + 0.0 for c in axis))


def roll_period_s(unit: RigidUnit, contact: ContactLaw | None = None, field=None) -> float:
    """Small-amplitude roll period of the unit on its tyres [s]; see :func:`roll_mode`."""
    return roll_mode(unit, contact, field).period_s
