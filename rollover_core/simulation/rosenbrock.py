"""A compiled, adaptive, stiffly accurate Rosenbrock integrator for the bump model.

Why Rosenbrock: the contact law is stiff in two ways. The tyre spring (k = 3·10⁵ N/m on
about 46 kg) rings at some 13 Hz, which is harmless, but the friction law (eq. 28–31) is
linear below v_th = 10⁻⁴ m/s with a slope of c_brk F_z / v_th ≈ 4.5·10⁶ N·s/m: a lateral
damper that settles in about 10 µs. An explicit method is held to steps of a few µs by
that alone. A linearly implicit (Rosenbrock) method solves one small linear system per
stage instead of iterating, is L-stable, and so takes steps that accuracy alone asks for.

The method is RODAS4 (Hairer & Wanner, *Solving ODEs II*, sec. IV.7): 6 stages, order 4
with an embedded order-3 solution for step control, stiffly accurate. The Jacobian and
∂f/∂t are formed exactly once per step (:func:`rollover_core.simulation.dynamics.jacobian`:
one pass, where forward differences took seven right-hand sides); the 7×7 matrix of the
stages is inverted once per attempted step.

Ground heights are linear in time within each ground segment (see
:mod:`rollover_core.simulation.ground`); the integrator never steps over a segment
boundary, so a step change in the ground is met exactly, and within a segment the time
derivative of the right-hand side is constant in its dependence on the ground.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import dynamics
from .dynamics import AUX_FZ_A, AUX_FZ_B, AUX_Z_A, AUX_Z_B, N_AUX, N_DIRECTIONS, N_STATE

# Division as numpy divides, without Python's check for a zero divisor on every division:
# the check costs a sixth of the run time, and no divisor here can be zero (each is a
# positive tolerance, step, norm or speed above v_th, or a pivot tested before). Without
# the interpreter's lock, so that runs in threads of their own proceed at once.
compiled = njit(cache=True, fastmath=False, error_model="numpy", nogil=True)

rhs_compiled = compiled(dynamics.rhs)
jacobian_compiled = compiled(dynamics.jacobian)
observe_compiled = compiled(dynamics.observe)

# Columns of the record the integrator returns, one row per accepted step.
REC_T = 0
REC_Y = 1  # 1..7: the state
REC_FZ_A = 8
REC_FZ_B = 9
REC_Z_A = 10
REC_Z_B = 11
REC_GROUND_A = 12
REC_GROUND_B = 13
REC_PHI_B = 14
REC_PHI_A = 15
REC_ENERGY = 16
N_REC = 17

STATUS_DONE = 0
STATUS_ROLLOVER = 1
STATUS_MAX_STEPS = -1
STATUS_STEP_TOO_SMALL = -2

# RODAS4 coefficients in the (A, C, γ_i, α_i, M, E) form of Hairer & Wanner's code:
# stage i evaluates f at y + Σ A_ij K_j, t + α_i h, and solves
# (I/(γ h) − J) K_i = f + Σ C_ij/h K_j + γ_i h ∂f/∂t.
_S = 6
_GAMMA = 0.25
_ALPHA = np.array([0.0, 0.386, 0.21, 0.63, 1.0, 1.0])
_GAMMA_I = np.array([0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0])
_A = np.array(
    [
        0.1544000000000000e01,
        0.9466785280815826,
        0.2557011698983284,
        0.3314825187068521e01,
        0.2896124015972201e01,
        0.9986419139977817,
        0.1221224509226641e01,
        0.6019134481288629e01,
        0.1253708332932087e02,
        -0.6878860361058950,
        0.1221224509226641e01,
        0.6019134481288629e01,
        0.1253708332932087e02,
        -0.6878860361058950,
        1.0,
    ]
)
_C = np.array(
    [
        -0.5668800000000000e01,
        -0.2430093356833875e01,
        -0.2063599157091915,
        -0.1073529058151375,
        -0.9594562251023355e01,
        -0.2047028614809616e02,
        0.7496443313967647e01,
        -0.1024680431464352e02,
        -0.3399990352819905e02,
        0.1170890893206160e02,
        0.8083246795921522e01,
        -0.7981132988064893e01,
        -0.3152159432874371e02,
        0.1631930543123136e02,
        -0.6058818238834054e01,
    ]
)
_M = np.array([_A[6], _A[7], _A[8], _A[9], 1.0, 1.0])
_E = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
_ERROR_ORDER = 4.0  # min(order, embedded order) + 1

_FAC_MIN = 0.2
_FAC_MAX = 6.0
_FAC_REJECT = 0.1
_FAC_SAFE = 0.9


@compiled
def _ground_at(t, seg_start, seg_ground, ground):
    """The ground under A and B at ``t`` inside one segment, into ``ground``."""
    dt = t - seg_start
    ground[0] = seg_ground[0] + seg_ground[1] * dt
    ground[1] = seg_ground[1]
    ground[2] = seg_ground[2] + seg_ground[3] * dt
    ground[3] = seg_ground[3]


@compiled
def _evaluate(t, y, params, seg_start, seg_ground, ground, dydt, aux):
    """f(t, y) inside one ground segment; ``ground`` is scratch space."""
    _ground_at(t, seg_start, seg_ground, ground)
    rhs_compiled(y, params, ground, dydt, aux)


@compiled
def _invert(a, inverse):
    """``inverse`` = a⁻¹ by Gauss–Jordan elimination with partial pivoting, overwriting
    ``a``; False if singular.

    Each stage then solves by one product with the inverse, whose seven dot products run
    side by side, where a triangular solve is one long chain of dependent operations.
    """
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            inverse[i, j] = 1.0 if i == j else 0.0
    for col in range(n):
        best = col
        best_value = abs(a[col, col])
        for row in range(col + 1, n):
            if abs(a[row, col]) > best_value:
                best = row
                best_value = abs(a[row, col])
        if best_value == 0.0:
            return False
        if best != col:
            for j in range(col, n):
                tmp = a[col, j]
                a[col, j] = a[best, j]
                a[best, j] = tmp
            for j in range(n):
                tmp = inverse[col, j]
                inverse[col, j] = inverse[best, j]
                inverse[best, j] = tmp
        inv = 1.0 / a[col, col]
        for j in range(col, n):
            a[col, j] *= inv
        for j in range(n):
            inverse[col, j] *= inv
        for row in range(n):
            if row != col:
                factor = a[row, col]
                if factor != 0.0:
                    for j in range(col, n):
                        a[row, j] -= factor * a[col, j]
                    for j in range(n):
                        inverse[row, j] -= factor * inverse[col, j]
    return True


@compiled
def _store(record, row, t, y, aux, ground, observed):
    record[row, REC_T] = t
    for i in range(N_STATE):
        record[row, REC_Y + i] = y[i]
    record[row, REC_FZ_A] = aux[AUX_FZ_A]
    record[row, REC_FZ_B] = aux[AUX_FZ_B]
    record[row, REC_Z_A] = aux[AUX_Z_A]
    record[row, REC_Z_B] = aux[AUX_Z_B]
    record[row, REC_GROUND_A] = ground[0]
    record[row, REC_GROUND_B] = ground[2]
    record[row, REC_PHI_B] = observed[0]
    record[row, REC_PHI_A] = observed[1]
    record[row, REC_ENERGY] = observed[2]


@compiled
def integrate(y0, params, seg_times, seg_ground, t_end, rtol, atol, h_max, h_first, h_start,
              max_steps, stop_at_rollover):
    """Integrate the bump model from t = seg_times[0] to ``t_end``.

    Parameters
    ----------
    y0 : ndarray, shape (7,)
        Initial state.
    params : ndarray
        See :func:`rollover_core.simulation.dynamics.pack_params`.
    seg_times : ndarray, shape (S + 1,)
        Ground segment boundaries [s], increasing; the last is ≥ ``t_end``.
    seg_ground : ndarray, shape (S, 4)
        Per segment: ground height under A at its start and its rate, then under B
        [m, m/s], static tyre compressions included.
    t_end : float
        End of the run [s].
    rtol, atol : float
        Relative and absolute tolerance on the state (quaternion [-], ω [rad/s]).
    h_max, h_first : float
        Largest step, and the first step of every segment after the first [s].
    h_start : float
        The first step [s]: ``h_first`` for a run from a ground step or from rest, or the
        ``h_next`` of the run this one continues on the same ground.
    max_steps : int
        Most steps (accepted or rejected) before giving up.
    stop_at_rollover : bool
        End the run when a tilt passes 90° (the combined centre of gravity crosses an
        axis).

    Returns
    -------
    record : ndarray, shape (n, N_REC)
        One row per accepted step (the initial state first), see the ``REC_*`` columns.
    status : int
        ``STATUS_*``.
    n_accepted, n_rejected : int
        Step counts.
    h_next : float
        The step the controller would take next [s].
    """
    n = N_STATE
    capacity = 1024
    record = np.empty((capacity, N_REC))
    y = y0.copy()
    y_new = np.empty(n)
    y_stage = np.empty(n)
    f0 = np.empty(n)
    f_stage = np.empty(n)
    dfdt = np.empty(n)
    jac = np.empty((n, n))
    directions = np.empty((N_DIRECTIONS, 6))
    lhs = np.empty((n, n))
    lhs_inverse = np.empty((n, n))
    stages = np.empty((_S, n))
    stage_rhs = np.empty(n)
    aux = np.empty(N_AUX)
    aux_scratch = np.empty(N_AUX)
    ground = np.empty(4)
    observed = np.empty(3)

    t = seg_times[0]
    segment = 0
    _evaluate(t, y, params, seg_times[0], seg_ground[0], ground, f0, aux)
    observe_compiled(y, params, aux, observed)
    _store(record, 0, t, y, aux, ground, observed)
    rows = 1
    phi_prev_B = observed[0]
    phi_prev_A = observed[1]

    n_accepted = 0
    n_rejected = 0
    status = STATUS_DONE
    h = h_start
    n_segments = seg_ground.shape[0]
    while t < t_end and status == STATUS_DONE:
        # Move to the segment that contains t (a boundary starts the next one).
        moved = False
        while segment + 1 < n_segments and t >= seg_times[segment + 1]:
            segment += 1
            moved = True
        if moved:
            _evaluate(t, y, params, seg_times[segment], seg_ground[segment], ground, f0, aux)
            h = h_first
        seg_start = seg_times[segment]
        seg_stop = t_end
        if segment + 1 < n_segments and seg_times[segment + 1] < t_end:
            seg_stop = seg_times[segment + 1]
        g_row = seg_ground[segment]

        # Jacobian and ∂f/∂t at the step's start, where ``ground`` is.
        _ground_at(t, seg_start, g_row, ground)
        jacobian_compiled(y, params, ground, jac, dfdt, directions)

        reject_last = False
        reject_more = False
        while True:
            if n_accepted + n_rejected >= max_steps:
                status = STATUS_MAX_STEPS
                break
            h = min(h, h_max)
            remaining = seg_stop - t
            # Land exactly on a boundary instead of leaving a sliver of a step.
            if h >= remaining or remaining - h < 1e-3 * h:
                h = remaining
            if h <= 1e-14 * max(1.0, abs(t)):
                status = STATUS_STEP_TOO_SMALL
                break
            for i in range(n):
                for j in range(n):
                    lhs[i, j] = -jac[i, j]
                lhs[i, i] += 1.0 / (h * _GAMMA)
            if not _invert(lhs, lhs_inverse):
                h *= 0.5
                n_rejected += 1
                continue
            for stage in range(_S):
                if stage == 0:
                    for i in range(n):
                        f_stage[i] = f0[i]
                else:
                    base = stage * (stage - 1) // 2
                    for i in range(n):
                        acc = y[i]
                        for j in range(stage):
                            acc += _A[base + j] * stages[j, i]
                        y_stage[i] = acc
                    _evaluate(t + _ALPHA[stage] * h, y_stage, params, seg_start, g_row,
                              ground, f_stage, aux_scratch)
                base = stage * (stage - 1) // 2
                for i in range(n):
                    acc = f_stage[i] + _GAMMA_I[stage] * h * dfdt[i]
                    for j in range(stage):
                        acc += _C[base + j] / h * stages[j, i]
                    stage_rhs[i] = acc
                for i in range(n):
                    acc = 0.0
                    for j in range(n):
                        acc += lhs_inverse[i, j] * stage_rhs[j]
                    stages[stage, i] = acc

            err = 0.0
            for i in range(n):
                value = y[i]
                error = 0.0
                for s in range(_S):
                    value += _M[s] * stages[s, i]
                    error += _E[s] * stages[s, i]
                y_new[i] = value
                scale = atol + rtol * max(abs(y[i]), abs(value))
                err += (error / scale) ** 2
            err = max(math.sqrt(err / n), 1e-10)
            factor = min(_FAC_MAX, max(_FAC_MIN, _FAC_SAFE / err ** (1.0 / _ERROR_ORDER)))
            if err <= 1.0:
                t = t + h if h < remaining else seg_stop
                # Keep the quaternion on the unit sphere.
                norm = math.sqrt(y_new[0] ** 2 + y_new[1] ** 2 + y_new[2] ** 2 + y_new[3] ** 2)
                for i in range(4):
                    y[i] = y_new[i] / norm
                for i in range(4, n):
                    y[i] = y_new[i]
                h_next = h * factor
                if reject_last:
                    h_next = min(h_next, h)
                h = h_next
                n_accepted += 1
                _evaluate(t, y, params, seg_start, g_row, ground, f0, aux)
                observe_compiled(y, params, aux, observed)
                if rows == capacity:
                    capacity *= 2
                    grown = np.empty((capacity, N_REC))
                    grown[:rows] = record[:rows]
                    record = grown
                _store(record, rows, t, y, aux, ground, observed)
                rows += 1
                crossed = (observed[0] > 0.5 * math.pi and phi_prev_B <= 0.5 * math.pi) or (
                    observed[1] > 0.5 * math.pi and phi_prev_A <= 0.5 * math.pi
                )
                phi_prev_B = observed[0]
                phi_prev_A = observed[1]
                if crossed and stop_at_rollover:
                    status = STATUS_ROLLOVER
                break
            if reject_more:
                factor = _FAC_REJECT
            reject_more = reject_last
            reject_last = True
            h *= factor
            n_rejected += 1
    return record[:rows].copy(), status, n_accepted, n_rejected, h
