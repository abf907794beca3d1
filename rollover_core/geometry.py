"""Vector geometry of the 3D model: Rodrigues' rotation (eq. 10) and Δθ (eq. 11–12).

The model's kernel works on vector *components*, so the same code runs on plain floats
(one unit, fast in pure Python) and on numpy arrays (a batch of N units, vectorised);
:data:`SCALAR` and :data:`ARRAY` supply the functions for each. The vector-form
functions below wrap the component ones for vectors with x, y, z on the first axis:
shape (3,) for one vector, (3, N) for N of them.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np


def _acos_or_nan_scalar(x):
    return math.acos(x) if -1.0 <= x <= 1.0 else math.nan


def _acos_or_nan_array(x):
    # arccos is NaN outside [−1, 1] already; only its warning is unwanted.
    with np.errstate(invalid="ignore"):
        return np.arccos(x)


def _sqrt_or_nan_scalar(x):
    return math.sqrt(x) if x >= 0.0 else math.nan


def _sign_scalar(x):
    return 1.0 if x >= 0.0 else -1.0


def _sign_array(x):
    # +1 from 0 on, −0 included (−0 + 0 is +0): a copysign is several times faster than np.where.
    return np.copysign(1.0, x + 0.0)


SCALAR = SimpleNamespace(
    sqrt=math.sqrt, sin=math.sin, cos=math.cos, atan2=math.atan2, isnan=math.isnan, inf=math.inf,
    acos_or_nan=_acos_or_nan_scalar, sqrt_or_nan=_sqrt_or_nan_scalar, sign=_sign_scalar,
    where=lambda condition, a, b: a if condition else b,
)
"""Functions for the kernel on Python floats."""

ARRAY = SimpleNamespace(
    sqrt=np.sqrt, sin=np.sin, cos=np.cos, atan2=np.arctan2, isnan=np.isnan, inf=np.inf,
    acos_or_nan=_acos_or_nan_array, sqrt_or_nan=np.sqrt, sign=_sign_array, where=np.where,
)
"""Functions for the kernel on numpy arrays (element-wise)."""


def math_for(*values):
    """:data:`SCALAR` when every value is a plain number, else :data:`ARRAY`."""
    return SCALAR if all(isinstance(v, (float, int)) for v in values) else ARRAY


def rotate_components(rx, ry, rz, ux, uy, uz, angle, xp):
    """R_u(θ) r (eq. 10) in components: r cos θ + (û × r) sin θ + û (û·r)(1 − cos θ)."""
    return rotate_by_cos_sin(rx, ry, rz, ux, uy, uz, xp.cos(angle), xp.sin(angle))


def rotate_by_cos_sin(rx, ry, rz, ux, uy, uz, c, s):
    """:func:`rotate_components` for cos θ and sin θ given, to turn several vectors by one θ."""
    along = (ux * rx + uy * ry + uz * rz) * (1.0 - c)
    return (
        rx * c + (uy * rz - uz * ry) * s + ux * along,
        ry * c + (uz * rx - ux * rz) * s + uy * along,
        rz * c + (ux * ry - uy * rx) * s + uz * along,
    )


def _height_terms(ux, uy, uz, rx, ry, rz, along=None):
    """a, b of [R_u(θ) r]_z = a cos θ + b sin θ + c (eq. 11).

    ``along``: a unit vector n̂ to measure the height along instead of z, for
    [R_u(θ) r]·n̂ = a cos θ + b sin θ + c.
    """
    if along is None:
        return rz - uz * (ux * rx + uy * ry + uz * rz), ux * ry - uy * rx
    nx, ny, nz = along
    a = rx * nx + ry * ny + rz * nz - (ux * nx + uy * ny + uz * nz) * (ux * rx + uy * ry + uz * rz)
    b = (uy * rz - uz * ry) * nx + (uz * rx - ux * rz) * ny + (ux * ry - uy * rx) * nz
    return a, b


def delta_theta_components(ux, uy, uz, rx, ry, rz, dz, xp, along=None):
    """Δθ(u, r, Δz) of eq. 12 in components; NaN where the height cannot be reached.

    The height is z, or the component along the unit vector ``along``.
    """
    a, b = _height_terms(ux, uy, uz, rx, ry, rz, along)
    phi = xp.atan2(b, a)
    reach = xp.acos_or_nan((a + dz) / xp.sqrt(a * a + b * b))
    return phi - xp.sign(phi) * reach


def delta_theta_terms(ux, uy, uz, rx, ry, rz, xp, along=None):
    """What :func:`delta_theta_cos_sin` takes from û and r alone, for
    :func:`cos_sin_of_terms` to give cos Δθ, sin Δθ for many Δz: a, b and √(a² + b²)."""
    a, b = _height_terms(ux, uy, uz, rx, ry, rz, along)
    return a, b, xp.sqrt(a * a + b * b)


def cos_sin_of_terms(terms, dz, xp):
    """cos Δθ and sin Δθ of eq. 12 for the change Δz, from :func:`delta_theta_terms`; NaN
    where the height cannot be reached.

    Δθ = φ − sign(φ) α with φ = atan2(b, a) and α = acos((a + Δz)/√(a² + b²)); its cosine
    and sine follow from those of φ and α without any angle: one square root instead of
    four transcendental functions.
    """
    a, b, length = terms
    cos_reach = (a + dz) / length
    sin_reach = xp.sqrt_or_nan(1.0 - cos_reach * cos_reach)
    # sign(φ) is the sign of b, +1 from 0 on.
    sign = xp.sign(b)
    return ((a * cos_reach + sign * b * sin_reach) / length,
            (b * cos_reach - sign * a * sin_reach) / length)


def delta_theta_cos_sin(ux, uy, uz, rx, ry, rz, dz, xp, along=None):
    """cos and sin of :func:`delta_theta_components`, to turn by Δθ with
    :func:`rotate_by_cos_sin`; NaN where the height cannot be reached."""
    return cos_sin_of_terms(delta_theta_terms(ux, uy, uz, rx, ry, rz, xp, along), dz, xp)


def height_reserve_components(ux, uy, uz, rx, ry, rz, xp):
    """√(a² + b²) − a: the rise of r's z component left before its highest point about û."""
    a, b = _height_terms(ux, uy, uz, rx, ry, rz)
    return xp.sqrt(a * a + b * b) - a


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
    return np.stack(rotate_components(*r, *axis, np.asarray(angle_rad, dtype=float), ARRAY))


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
    axis = np.asarray(axis, dtype=float)
    r = np.asarray(r, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return delta_theta_components(*axis, *r, np.asarray(dz, dtype=float), ARRAY)


def height_reserve(axis, r):
    """How much more the z component of ``r`` can rise by turning about û (eq. 11).

    √(a² + b²) − a with a, b as in :func:`delta_theta`: the rise that brings ``r`` to its
    highest point about û, where it stands vertically over the axis.
    """
    return height_reserve_components(*np.asarray(axis, dtype=float), *np.asarray(r, dtype=float), ARRAY)
