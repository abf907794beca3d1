"""Running the multibody bump model: parameters, results and the two solvers.

``simulate`` integrates with the compiled Rosenbrock integrator
(:mod:`.rosenbrock`); ``method="lsoda"`` runs the same equations as plain Python under
scipy's ``solve_ivp`` (LSODA), the straightforward way, for cross-checks and as the
benchmark baseline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..conditions import LEVEL_FIELD
from ..errors import InputError, checked_number
from ..rigid_unit import GRAVITY, RigidUnit
from ..statics import damping_for_ratio, effective_damping_ratio, normal_forces
from . import dynamics, rosenbrock
from .ground import GroundProfile, ground_segments

SIDES = ("A", "B")
METHODS = ("rosenbrock", "lsoda")


def _number(name, value, minimum=None, strictly=False, maximum=None):
    return checked_number(name, value, minimum=minimum, strictly=strictly, maximum=maximum)


@dataclass(frozen=True)
class ContactLaw:
    """Ground contact of one running-gear set (eq. 27–31, 34); the thesis' defaults.

    Attributes
    ----------
    stiffness_n_per_m : float
        Tyre stiffness k [N/m] (eq. 34: 3·10⁵).
    damping_ns_per_m : float
        Tyre damping c [N·s/m] (eq. 34: 5477, ζ_eff = 0.74 on the standard unit).
    coulomb_level : float
        Coulomb friction F_C relative to the breakaway friction [-] (eq. 31: 0.8).
    viscous_s_per_m : float
        Viscous friction coefficient f relative to the breakaway friction [s/m] (4).
    velocity_threshold_m_per_s : float
        v_th, below which friction is linear in the sliding speed [m/s] (10⁻⁴).
    transition_s_per_m : float
        c_v, how fast breakaway decays to Coulomb friction with speed [s/m] (10).
    breakaway_coefficient : float
        c_brk, breakaway friction over normal force [-] (1); 0 switches friction off.
    """

    stiffness_n_per_m: float = 3.0e5
    damping_ns_per_m: float = 5477.0
    coulomb_level: float = 0.8
    viscous_s_per_m: float = 4.0
    velocity_threshold_m_per_s: float = 1.0e-4
    transition_s_per_m: float = 10.0
    breakaway_coefficient: float = 1.0

    def __post_init__(self):
        checks = {
            "stiffness_n_per_m": dict(minimum=0.0, strictly=True),
            "damping_ns_per_m": dict(minimum=0.0),
            "coulomb_level": dict(minimum=0.0, maximum=1.0),
            "viscous_s_per_m": dict(minimum=0.0),
            "velocity_threshold_m_per_s": dict(minimum=0.0, strictly=True),
            "transition_s_per_m": dict(minimum=0.0),
            "breakaway_coefficient": dict(minimum=0.0),
        }
        for name, limits in checks.items():
            object.__setattr__(self, name, _number(name, getattr(self, name), **limits))

    @classmethod
    def with_damping_ratio(cls, unit: RigidUnit, zeta_eff: float, stiffness_n_per_m: float = 3.0e5,
                           side: str = "B", field=None, **friction) -> "ContactLaw":
        """The contact law whose damping gives ζ_eff on ``unit`` (eq. 36 solved for c).

        ζ_eff = c / (2√(k N/|f|)) with N the static normal force on the set that drops
        (``side``) under the effective field f [m/s²] (None: level ground, |f| = g), the
        thesis' definition (N_B for the bump under B) as docs/model.md extends it.
        """
        _check_side(side)
        stiffness = _number("k", stiffness_n_per_m, minimum=0.0, strictly=True)
        zeta = _number("zeta_eff", zeta_eff, minimum=0.0)
        damping = damping_for_ratio(zeta, stiffness, _static_weight(unit, side, field))
        return cls(stiffness_n_per_m=stiffness, damping_ns_per_m=damping, **friction)

    def damping_ratio(self, unit: RigidUnit, side: str = "B", field=None) -> float:
        """ζ_eff of this law on ``unit`` for the set on ``side`` under the field f (eq. 36) [-]."""
        return effective_damping_ratio(self.damping_ns_per_m, self.stiffness_n_per_m,
                                       _static_weight(unit, side, field))


@dataclass(frozen=True)
class SolverSettings:
    """Accuracy and limits of the integration.

    Attributes
    ----------
    rtol, atol : float
        Relative and absolute local error tolerance on the state: quaternion [-] and
        body angular velocity [rad/s].
    max_step_s : float
        Largest step [s]; it also bounds the spacing of the time series.
    first_step_s : float
        First step after the start and after every ground step [s].
    max_steps : int
        Most integration steps before the run is abandoned.
    """

    rtol: float = 1e-6
    atol: float = 1e-8
    max_step_s: float = 2e-3
    first_step_s: float = 1e-5
    max_steps: int = 500_000

    def __post_init__(self):
        for name in ("rtol", "atol", "max_step_s", "first_step_s"):
            object.__setattr__(self, name, _number(name, getattr(self, name), minimum=0.0, strictly=True))
        steps = _number("max_steps", self.max_steps, minimum=1.0)
        object.__setattr__(self, "max_steps", int(steps))


@dataclass(frozen=True)
class SimulationResult:
    """Time series and summary of one run. Arrays are SI; ``*_deg`` summaries in degrees.

    Attributes
    ----------
    time_s : ndarray
        Times of the accepted steps [s].
    phi_rad : ndarray
        Tilt about the axis of ``tilt_side`` (B–C for the bump under B) [rad] (eq. 22–26),
        measured against the effective up ê = −f/|f|; above π/2 once the centre of
        gravity has crossed the plane through the axis and ê.
    phi_A_rad, phi_B_rad : ndarray
        Tilt about A–C (centre of gravity of G and B) and about B–C (G and A) [rad].
    normal_force_A_n, normal_force_B_n : ndarray
        Tyre normal forces F_z (eq. 27) [N].
    wheel_height_A_m, wheel_height_B_m : ndarray
        Height of the pivots A and B above the rest level [m].
    ground_height_A_m, ground_height_B_m : ndarray
        Ground under A and B, static tyre compression included [m].
    energy_j : ndarray
        Kinetic + field potential + spring energy [J] (potential −Σ m f·r, from pivot A
        at rest).
    state : ndarray, shape (n, 7)
        Quaternion (body → world) and body angular velocity [rad/s].
    phi2_deg : float
        Largest tilt about the ``tilt_side`` axis over the run [deg]; 90 if it rolls over.
    t_peak_s : float
        When that largest tilt (or the crossing of 90°) happens [s].
    rollover : bool
        Whether the combined centre of gravity crossed A–C or B–C.
    rollover_side : str or None
        ``"A"`` or ``"B"``: the axis it crossed.
    zeta_eff : float
        ζ_eff of the contact on the ``tilt_side`` set under the field (eq. 36) [-].
    field_m_per_s2 : tuple of 3 floats
        The effective field f the run had as its gravity [m/s²].
    """

    time_s: np.ndarray
    phi_rad: np.ndarray
    phi_A_rad: np.ndarray
    phi_B_rad: np.ndarray
    normal_force_A_n: np.ndarray
    normal_force_B_n: np.ndarray
    wheel_height_A_m: np.ndarray
    wheel_height_B_m: np.ndarray
    ground_height_A_m: np.ndarray
    ground_height_B_m: np.ndarray
    energy_j: np.ndarray
    state: np.ndarray
    phi2_deg: float
    t_peak_s: float
    rollover: bool
    rollover_side: str | None
    tilt_side: str
    contact: ContactLaw
    zeta_eff: float
    method: str
    steps_accepted: int
    steps_rejected: int
    field_m_per_s2: tuple

    def summary(self) -> dict:
        """The headline numbers: ϕ2 [deg], its time [s], rollover, k, c, ζ_eff."""
        return {
            "phi2_deg": self.phi2_deg,
            "t_peak_s": self.t_peak_s,
            "rollover": self.rollover,
            "rollover_side": self.rollover_side,
            "k": self.contact.stiffness_n_per_m,
            "c": self.contact.damping_ns_per_m,
            "zeta_eff": self.zeta_eff,
        }


def _check_side(side):
    if side not in SIDES:
        raise InputError("side", "must be A or B")


def _static_weight(unit, side, field):
    """The static normal force on ``side`` as the level-ground weight of the mass it
    carries, N g/|f| [N]: eq. 36 takes the carried mass N/|f| and is written with g."""
    field = _field(field)
    if field == LEVEL_FIELD:
        n_a, n_b, _ = normal_forces(unit)
        return n_b if side == "B" else n_a
    n_a, n_b, _ = normal_forces(unit, field)
    return (n_b if side == "B" else n_a) * GRAVITY / math.hypot(*field)


def _field(field):
    """The effective field as a tuple of three finite floats [m/s²], or an InputError."""
    if field is None:
        return LEVEL_FIELD
    vector = _vector("field", field)
    if not np.linalg.norm(vector) > 0.0:
        raise InputError("field", "must not be zero")
    return tuple(float(c) for c in vector)


def _as_profile(profile, name, run_length_s, settings):
    if profile is None:
        return GroundProfile.level()
    if isinstance(profile, GroundProfile):
        return profile
    if callable(profile):
        # A plain function is followed at the step limit of the integrator.
        return GroundProfile.from_function(profile, run_length_s, settings.max_step_s)
    raise InputError(name, "must be a GroundProfile or a function of time")


def _vector(name, value):
    try:
        vector = np.asarray(value, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise InputError(name, "must have three components (x, y, z)") from None
    if not np.all(np.isfinite(vector)):
        raise InputError(name, "must be finite")
    return vector


def initial_state(rotation_rad=(0.0, 0.0, 0.0), angular_velocity_rad_s=(0.0, 0.0, 0.0)):
    """State vector from a rotation vector about C [rad] and a body angular velocity [rad/s]."""
    rotation = _vector("initial_rotation_rad", rotation_rad)
    omega = _vector("initial_angular_velocity_rad_s", angular_velocity_rad_s)
    angle = float(np.linalg.norm(rotation))
    y = np.zeros(dynamics.N_STATE)
    y[0] = math.cos(0.5 * angle)
    if angle > 0.0:
        y[1:4] = math.sin(0.5 * angle) * rotation / angle
    y[4:7] = omega
    return y


def simulate(
    unit: RigidUnit,
    ground_A=None,
    ground_B=None,
    contact: ContactLaw | None = None,
    run_length_s: float = 2.0,
    tilt_side: str = "B",
    initial_rotation_rad=(0.0, 0.0, 0.0),
    initial_angular_velocity_rad_s=(0.0, 0.0, 0.0),
    stop_at_rollover: bool = True,
    solver: SolverSettings | None = None,
    method: str = "rosenbrock",
    field=None,
) -> SimulationResult:
    """Simulate the rigid unit on the spherical joint at C over given ground (sec. 2.9).

    The unit starts at rest, wheels at zero level; the ground under each set is the
    profile plus that set's static tyre compression dz = N/k under the field (eq. 39–42),
    so the start is an equilibrium (under a lateral field the friction takes up the
    lateral load within microseconds of creep).

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    ground_A, ground_B : GroundProfile or callable t [s] -> height [m], optional
        Ground under A and B relative to the rest level; level if omitted.
    contact : ContactLaw, optional
        Contact law (eq. 27–31); the thesis' standard (eq. 31, 34) if omitted.
    run_length_s : float
        Simulated time [s].
    tilt_side : {"A", "B"}
        The axis whose tilt is reported as ϕ (B–C when the ground drops under B).
    initial_rotation_rad : 3 floats
        Rotation vector about C applied to the rest pose at t = 0 [rad].
    initial_angular_velocity_rad_s : 3 floats
        Body angular velocity at t = 0 [rad/s].
    stop_at_rollover : bool
        End the run when the combined centre of gravity crosses A–C or B–C.
    solver : SolverSettings, optional
        Tolerances and step limits.
    method : {"rosenbrock", "lsoda"}
        The compiled Rosenbrock integrator, or plain Python under scipy's LSODA.
    field : 3 floats, optional
        The effective field f in the unit's frame [m/s²], the run's gravity
        (:func:`rollover_core.conditions.effective_field`); None for level, still ground.
        The ground plane stays z = 0; tilts are measured against ê = −f/|f|.

    Raises
    ------
    InputError
        For invalid input, naming the parameter; also when the run needs more than
        ``solver.max_steps`` steps or the tolerance cannot be met.
    """
    model = prepare(unit, contact, tilt_side, initial_rotation_rad, initial_angular_velocity_rad_s, solver,
                    method, field)
    run_length_s = _number("run_length_s", run_length_s, minimum=0.0, strictly=True)
    profile_A = _as_profile(ground_A, "ground_A", run_length_s, model.settings)
    profile_B = _as_profile(ground_B, "ground_B", run_length_s, model.settings)
    seg_times, seg_ground = model.segments(profile_A, profile_B, 0.0, run_length_s)
    if model.method == "rosenbrock":
        record, _, accepted, rejected, _ = model.integrate(model.y0, seg_times, seg_ground, run_length_s,
                                                          stop_at_rollover)
    else:
        record, accepted, rejected, event_side = _integrate_lsoda(
            model.y0, model.params, seg_times, seg_ground, model.settings, stop_at_rollover
        )
        if event_side is not None:
            # The run ended on the located crossing, where ϕ = 90° to solver precision.
            return model.result(record, accepted, rejected, crossing=(len(record) - 1, event_side))
    return model.result(record, accepted, rejected)


@dataclass(frozen=True)
class PreparedModel:
    """A unit, its contact law, the field and the solver settings, checked and packed for
    the integrators once: what every run of a sweep over the same unit shares."""

    unit: RigidUnit
    contact: ContactLaw
    settings: SolverSettings
    tilt_side: str
    method: str
    field: tuple
    params: np.ndarray
    y0: np.ndarray
    offset_A_m: float
    offset_B_m: float
    zeta_eff: float

    def segments(self, profile_A: GroundProfile, profile_B: GroundProfile, t_start_s: float, t_end_s: float):
        """The ground segments from ``t_start_s`` to ``t_end_s`` [s], static tyre compressions
        included (:func:`.ground.ground_segments`)."""
        return ground_segments(profile_A, profile_B, t_start_s, t_end_s, self.offset_A_m, self.offset_B_m)

    def integrate(self, y0, seg_times, seg_ground, t_end_s, stop_at_rollover, h_start_s=None, max_steps=None):
        """The compiled Rosenbrock integrator from ``y0`` at ``seg_times[0]`` to ``t_end_s``
        [s] (:func:`.rosenbrock.integrate`): record, status, accepted, rejected, next step.

        ``h_start_s`` is the first step [s], the settings' first step by default (a start
        from rest or from a ground step); ``max_steps`` what is left of the settings'
        budget when this run continues another.
        """
        settings = self.settings
        budget = settings.max_steps if max_steps is None else max_steps
        record, status, accepted, rejected, h_next = rosenbrock.integrate(
            y0, self.params, seg_times, seg_ground, t_end_s, settings.rtol, settings.atol,
            settings.max_step_s, settings.first_step_s,
            settings.first_step_s if h_start_s is None else h_start_s, budget, stop_at_rollover,
        )
        if status == rosenbrock.STATUS_MAX_STEPS:
            raise InputError("max_steps", f"the run needs more than {settings.max_steps} steps")
        if status == rosenbrock.STATUS_STEP_TOO_SMALL:
            raise InputError("rtol", "the integrator cannot meet the tolerance (step too small)")
        return record, status, accepted, rejected, h_next

    def result(self, record, accepted, rejected, crossing=None) -> SimulationResult:
        """The :class:`SimulationResult` of a record; ``crossing`` = (row, side) where a solver
        located the crossing."""
        R = rosenbrock
        tilt_side = self.tilt_side
        time = record[:, R.REC_T]
        phi_B = record[:, R.REC_PHI_B]
        phi_A = record[:, R.REC_PHI_A]
        phi = phi_B if tilt_side == "B" else phi_A
        crossed_B = np.nonzero(phi_B > 0.5 * math.pi)[0]
        crossed_A = np.nonzero(phi_A > 0.5 * math.pi)[0]
        first = {s: idx[0] for s, idx in (("B", crossed_B), ("A", crossed_A)) if idx.size}
        if crossing is not None:
            first[crossing[1]] = min(first.get(crossing[1], crossing[0]), crossing[0])
        rollover_side = min(first, key=first.get) if first else None
        if rollover_side is not None:
            row = first[rollover_side]
            tilt = phi_B if rollover_side == "B" else phi_A
            if crossing is not None and row == crossing[0] and rollover_side == crossing[1]:
                t_peak = float(time[row])
            else:
                t_peak = crossing_time(time, tilt, row)
            phi2_deg = 90.0 if rollover_side == tilt_side else float(np.degrees(phi[: row + 1].max()))
            if rollover_side != tilt_side:
                t_peak = float(time[int(np.argmax(phi[: row + 1]))])
        else:
            phi2_rad, t_peak = refined_peak(time, phi)
            phi2_deg = float(np.degrees(phi2_rad))
        return SimulationResult(
            time_s=time,
            phi_rad=phi,
            phi_A_rad=phi_A,
            phi_B_rad=phi_B,
            normal_force_A_n=record[:, R.REC_FZ_A],
            normal_force_B_n=record[:, R.REC_FZ_B],
            wheel_height_A_m=record[:, R.REC_Z_A],
            wheel_height_B_m=record[:, R.REC_Z_B],
            ground_height_A_m=record[:, R.REC_GROUND_A],
            ground_height_B_m=record[:, R.REC_GROUND_B],
            energy_j=record[:, R.REC_ENERGY],
            state=record[:, R.REC_Y : R.REC_Y + dynamics.N_STATE],
            phi2_deg=phi2_deg,
            t_peak_s=float(t_peak),
            rollover=rollover_side is not None,
            rollover_side=rollover_side,
            tilt_side=tilt_side,
            contact=self.contact,
            zeta_eff=self.zeta_eff,
            field_m_per_s2=self.field,
            method=self.method,
            steps_accepted=int(accepted),
            steps_rejected=int(rejected),
        )


def prepare(unit: RigidUnit, contact: ContactLaw | None = None, tilt_side: str = "B",
            initial_rotation_rad=(0.0, 0.0, 0.0), initial_angular_velocity_rad_s=(0.0, 0.0, 0.0),
            solver: SolverSettings | None = None, method: str = "rosenbrock", field=None) -> PreparedModel:
    """Check and pack what :func:`simulate` takes besides the ground and the run length;
    the parameters are those of :func:`simulate`.

    Raises
    ------
    InputError
        For invalid input, naming the parameter.
    """
    if not isinstance(unit, RigidUnit):
        raise InputError("unit", "must be a RigidUnit")
    contact = ContactLaw() if contact is None else contact
    settings = SolverSettings() if solver is None else solver
    _check_side(tilt_side)
    if method not in METHODS:
        raise InputError("method", f"must be one of {', '.join(METHODS)}")
    y0 = initial_state(initial_rotation_rad, initial_angular_velocity_rad_s)
    inertia_C = dynamics.inertia_about(
        unit.r_C_m,
        [(unit.mass_A_kg, (0.0, 0.0, 0.0)), (unit.mass_B_kg, unit.r_B_m), (unit.mass_G_kg, unit.r_G_m)],
        unit.inertia_G_kgm2,
    )
    if np.linalg.cond(inertia_C) > 1e12:
        raise InputError("inertia_G_kgm2", "the unit has no inertia about some axis through C")
    field = _field(field)
    params = dynamics.pack_params(unit, contact, field)
    n_a, n_b, _ = normal_forces(unit) if field == LEVEL_FIELD else normal_forces(unit, field)
    if n_a <= 0.0 or n_b <= 0.0:
        raise InputError("unit", "both running-gear sets must carry load at rest")
    k = contact.stiffness_n_per_m
    return PreparedModel(unit, contact, settings, tilt_side, method, field, params, y0, n_a / k, n_b / k,
                         contact.damping_ratio(unit, tilt_side, field))


def simulate_bump(unit: RigidUnit, bump_height_m: float, contact: ContactLaw | None = None,
                  side: str = "B", **options) -> SimulationResult:
    """The thesis' bump: at t = 0 the ground under B (or A) drops by d (sec. 2.9).

    Parameters
    ----------
    unit : RigidUnit
        The unit in the model frame.
    bump_height_m : float
        Drop of the ground, d [m].
    contact : ContactLaw, optional
        The thesis' standard contact (eq. 31, 34) if omitted.
    side : {"A", "B"}
        The set whose ground drops; ϕ is the tilt about that side's axis.
    **options
        Passed to :func:`simulate` (``run_length_s``, ``solver``, ``method``, ``field``, ...).
    """
    _check_side(side)
    d = _number("dz", bump_height_m, minimum=0.0)
    drop = GroundProfile.step(-d, at_s=0.0)
    grounds = {"ground_A": drop} if side == "A" else {"ground_B": drop}
    return simulate(unit, contact=contact, tilt_side=side, **grounds, **options)


def crossing_time(time, tilt, row) -> float:
    """When ``tilt`` [rad] passes π/2 between ``row`` − 1 and ``row``, linearly interpolated [s]."""
    if row == 0:
        return float(time[0])
    t0, t1 = time[row - 1], time[row]
    p0, p1 = tilt[row - 1], tilt[row]
    return float(t0 + (0.5 * math.pi - p0) / (p1 - p0) * (t1 - t0))


def refined_peak(time, phi):
    """Largest ϕ, refined by the parabola through the best sample and its neighbours."""
    i = int(np.argmax(phi))
    if 0 < i < len(phi) - 1:
        t = time[i - 1 : i + 2] - time[i]
        p = phi[i - 1 : i + 2]
        # Vertex of the interpolating parabola p = a t² + b t + c.
        denominator = (t[0] - t[1]) * (t[0] - t[2]) * (t[1] - t[2])
        if denominator != 0.0:
            a = (t[2] * (p[1] - p[0]) + t[1] * (p[0] - p[2]) + t[0] * (p[2] - p[1])) / denominator
            b = (t[2] ** 2 * (p[0] - p[1]) + t[1] ** 2 * (p[2] - p[0]) + t[0] ** 2 * (p[1] - p[2])) / denominator
            if a < 0.0:
                vertex = -b / (2.0 * a)
                if t[0] <= vertex <= t[2]:
                    peak = p[1] + b * vertex + a * vertex**2
                    return float(max(peak, p[1])), float(time[i] + vertex)
    return float(phi[i]), float(time[i])


def _integrate_lsoda(y0, params, seg_times, seg_ground, settings, stop_at_rollover):
    """The same model as plain Python under scipy's LSODA, one ground segment at a time."""
    rhs, observe = dynamics.rhs, dynamics.observe
    n_state, n_aux = dynamics.N_STATE, dynamics.N_AUX

    def make_rhs(start, row):
        ground = np.empty(4)
        aux = np.empty(n_aux)

        def f(t, y):
            dydt = np.empty(n_state)
            ground[0] = row[0] + row[1] * (t - start)
            ground[1] = row[1]
            ground[2] = row[2] + row[3] * (t - start)
            ground[3] = row[3]
            rhs(y, params, ground, dydt, aux)
            return dydt

        return f

    def over_axis(t, y, side):
        aux = np.empty(n_aux)
        dydt = np.empty(n_state)
        rhs(y, params, np.zeros(4), dydt, aux)
        out = np.empty(3)
        observe(y, params, aux, out)
        return out[side] - 0.5 * math.pi

    events = []
    for side in (0, 1):
        event = lambda t, y, side=side: over_axis(t, y, side)  # noqa: E731
        event.terminal = stop_at_rollover
        event.direction = 1.0
        events.append(event)

    rows = []
    y = np.array(y0, dtype=float)
    accepted = 0
    event_side = None
    for s in range(len(seg_times) - 1):
        start, stop, row = seg_times[s], seg_times[s + 1], seg_ground[s]
        f = make_rhs(start, row)
        solution = solve_ivp(
            f, (start, stop), y, method="LSODA", rtol=settings.rtol, atol=settings.atol,
            max_step=settings.max_step_s, first_step=settings.first_step_s, events=events,
        )
        if solution.status == -1:
            raise InputError("rtol", f"LSODA failed: {solution.message}")
        accepted += solution.t.size - 1
        first = 0 if s == 0 else 1
        for i in range(first, solution.t.size):
            rows.append(_observe_row(solution.t[i], solution.y[:, i], params, row, start))
        y = solution.y[:, -1]
        if solution.status == 1:
            event_side = "B" if solution.t_events[0].size else "A"
            break
    return np.array(rows), accepted, 0, event_side


def _observe_row(t, y, params, row, start):
    R = rosenbrock
    ground = np.array([row[0] + row[1] * (t - start), row[1], row[2] + row[3] * (t - start), row[3]])
    aux = np.empty(dynamics.N_AUX)
    dydt = np.empty(dynamics.N_STATE)
    dynamics.rhs(y, params, ground, dydt, aux)
    out = np.empty(3)
    dynamics.observe(y, params, aux, out)
    record = np.empty(R.N_REC)
    record[R.REC_T] = t
    record[R.REC_Y : R.REC_Y + dynamics.N_STATE] = y
    record[R.REC_FZ_A] = aux[dynamics.AUX_FZ_A]
    record[R.REC_FZ_B] = aux[dynamics.AUX_FZ_B]
    record[R.REC_Z_A] = aux[dynamics.AUX_Z_A]
    record[R.REC_Z_B] = aux[dynamics.AUX_Z_B]
    record[R.REC_GROUND_A] = ground[0]
    record[R.REC_GROUND_B] = ground[2]
    record[R.REC_PHI_B] = out[0]
    record[R.REC_PHI_A] = out[1]
    record[R.REC_ENERGY] = out[2]
    return record
