"""Vector geometry of the 3D model: Rodrigues' rotation (eq. 10) and Δθ (eq. 11–12).

Vectors carry their x, y, z components on the *first* axis, so one function serves a
single vector (shape ``(3,)``) and a batch of N vectors (shape ``(3, N)``) alike; the
component arrays of a batch are then contiguous, which keeps the vectorised model fast.
"""

from __future__ import annotations

import numpy as np


def dot(a, b):
    """Scalar product of vectors ``a`` and ``b`` (components on axis 0)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    """Vector product ``a × b`` (components on axis 0)."""
    return np.stack(
        (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    )


def norm(a):
    """Euclidean length of ``a``."""
    return np.sqrt(dot(a, a))


def unit(a):
    """``a`` scaled to length 1."""
    return a / norm(a)


def rodrigues_matrix(axis, angle_rad: float) -> np.ndarray:
    """Rotation matrix R_u(θ) about a unit axis (eq. 10).

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis û; it is normalised here [-].
    angle_rad : float
        Rotation angle θ, right-handed about û [rad].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        R = I cos θ + sin θ [û]× + (1 − cos θ) û ûᵀ.
    """
    u = np.asarray(axis, dtype=float)
    length = np.linalg.norm(u)
    if not np.isfinite(length) or length == 0.0:
        raise ValueError("axis: must be a finite, non-zero vector")
    u = u / length
    skew = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return c * np.eye(3) + s * skew + (1.0 - c) * np.outer(u, u)


def rotate(r, axis, angle_rad):
    """Rotate ``r`` by θ about the unit axis û: R_u(θ) r (eq. 10) without forming R.

    Parameters
    ----------
    r : array_like, shape (3, ...)
        Vector(s) to rotate [m] (or mass-weighted [kg·m]).
    axis : array_like, shape (3, ...)
        Unit axis û [-]; must already have length 1.
    angle_rad : array_like, shape (...)
        Rotation angle θ [rad].
    """
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return r * c + cross(axis, r) * s + axis * (dot(axis, r) * (1.0 - c))


def delta_theta(axis, r, dz):
    """Angle about û that changes the z component of ``r`` by Δz (eq. 11–12).

    The branch through θ = 0 is taken: a rise (Δz > 0) turns ``r`` towards its highest
    point about û, a drop turns it away from there.

    With c = û_z (û·r), a = r_z − c and b = (û × r)_z, [R_u(θ) r]_z = a cos θ + b sin θ + c
    and θ = φ − sgn(φ) arccos((a + Δz)/√(a² + b²)), φ = atan2(b, a).

    Parameters
    ----------
    axis : array_like, shape (3, ...)
        Unit rotation axis û [-].
    r : array_like, shape (3, ...)
        Vector whose height changes [m] (or mass-weighted [kg·m]).
    dz : array_like, shape (...)
        Wanted change of r's z component, in r's units.

    Returns
    -------
    numpy.ndarray
        θ [rad]; NaN where no rotation about û reaches the height,
        i.e. |a + Δz| > √(a² + b²).
    """
    c = axis[2] * dot(axis, r)
    a = r[2] - c
    b = axis[0] * r[1] - axis[1] * r[0]
    radius = np.sqrt(a * a + b * b)
    phi = np.arctan2(b, a)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_target = (a + dz) / radius
        reach = np.arccos(np.where(np.abs(cos_target) <= 1.0, cos_target, np.nan))
    return phi - np.where(phi >= 0.0, 1.0, -1.0) * reach


def height_reserve(axis, r):
    """How much more the z component of ``r`` can rise by turning about û (eq. 11).

    √(a² + b²) − a with a, b as in :func:`delta_theta`: the rise that brings ``r`` to its
    highest point about û, where it stands vertically over the axis.
    """
    c = axis[2] * dot(axis, r)
    a = r[2] - c
    b = axis[0] * r[1] - axis[1] * r[0]
    return np.sqrt(a * a + b * b) - a
