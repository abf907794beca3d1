"""The rigid unit in the model frame, and the thesis' standard setup (eq. 32–33).

Model frame: origin at pivot A (left running-gear set), x lateral to the right, y forward,
z up from the pivot height. B is the right pivot, C the gooseneck coupling, G the centre
of gravity of platform + cargo as one rigid body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .errors import InputError, checked_number

GRAVITY = 9.81
"""Gravitational acceleration g [m/s²], as in the thesis."""


def positive_definite(matrix) -> bool:
    """Whether a symmetric 3×3 matrix is positive definite: its Cholesky factorisation exists.

    Reads the lower triangle. On plain floats this costs a tenth of ``numpy.linalg`` for one
    matrix, and unlike a closed-form eigenvalue it stays accurate at repeated eigenvalues.
    """
    (a, _, _), (b, d, _), (c, e, f) = matrix
    if not a > 0.0:
        return False
    l_b, l_c = b / math.sqrt(a), c / math.sqrt(a)
    pivot_2 = d - l_b * l_b
    if not pivot_2 > 0.0:
        return False
    l_e = (e - l_c * l_b) / math.sqrt(pivot_2)
    return f - l_c * l_c - l_e * l_e > 0.0


def _finite(name: str, value: float) -> float:
    return checked_number(name, value)


def _positive(name: str, value: float) -> float:
    return checked_number(name, value, minimum=0.0)


def _non_negative(name: str, value: float) -> float:
    return checked_number(name, value, minimum=0.0, strictly=False)


@dataclass(frozen=True)
class RigidUnit:
    """Trailer + cargo as one rigid body on pivots A, B and coupling C.

    Attributes
    ----------
    pivot_track_m : float
        Distance A–B, the thesis' wheelbase_w [m]; r_B = (w, 0, 0).
    r_C_m : tuple of 3 floats
        Coupling C in the model frame [m].
    r_G_m : tuple of 3 floats
        Centre of gravity G of platform + cargo [m].
    mass_G_kg : float
        Mass of platform + cargo, m_G [kg].
    mass_A_kg, mass_B_kg : float
        Running-gear set masses, point masses at A and B [kg].
    inertia_G_kgm2 : 3×3 tuple
        Inertia tensor of platform + cargo about G, model axes [kg·m²].
    """

    pivot_track_m: float
    r_C_m: tuple[float, float, float]
    r_G_m: tuple[float, float, float]
    mass_G_kg: float
    mass_A_kg: float
    mass_B_kg: float
    inertia_G_kgm2: tuple = field(default=((0.0, 0.0, 0.0),) * 3)

    def __post_init__(self):
        _positive("pivot_track_m", self.pivot_track_m)
        _positive("mass_G_kg", self.mass_G_kg)
        _non_negative("mass_A_kg", self.mass_A_kg)
        _non_negative("mass_B_kg", self.mass_B_kg)
        for name in ("r_C_m", "r_G_m"):
            vector = tuple(getattr(self, name))
            if len(vector) != 3:
                raise InputError(name, "must have three components (x, y, z)")
            for axis, value in zip("xyz", vector):
                _finite(f"{name}.{axis}", value)
            object.__setattr__(self, name, tuple(float(v) for v in vector))
        inertia = np.asarray(self.inertia_G_kgm2, dtype=float)
        if inertia.shape != (3, 3):
            raise InputError("inertia_G_kgm2", "must be a 3×3 tensor")
        inertia = tuple(map(tuple, inertia.tolist()))
        entries = [value for row in inertia for value in row]
        if not all(map(math.isfinite, entries)):
            raise InputError("inertia_G_kgm2", "must be finite")
        tolerance = 1e-9 * (1.0 + max(map(abs, entries)))
        if max(abs(inertia[i][j] - inertia[j][i]) for i, j in ((0, 1), (0, 2), (1, 2))) > tolerance:
            raise InputError("inertia_G_kgm2", "must be symmetric")
        # Semi-definite within the tolerance: no eigenvalue below −tolerance.
        if not positive_definite([[v + tolerance if i == j else v for j, v in enumerate(row)]
                                  for i, row in enumerate(inertia)]):
            raise InputError("inertia_G_kgm2", "must be positive semi-definite")
        object.__setattr__(self, "inertia_G_kgm2", inertia)
        if self.r_C_m[1] <= 0.0:
            raise InputError("r_C_m.y", "the coupling must lie ahead of the pivot line")

    @property
    def r_B_m(self) -> tuple[float, float, float]:
        """Pivot B in the model frame [m]."""
        return (self.pivot_track_m, 0.0, 0.0)

    def mirrored(self) -> "RigidUnit":
        """The same unit reflected about its centreline x = w/2, with A and B swapped.

        Evaluating the bump under B of the mirrored unit is the bump under A of this one.
        """
        w = self.pivot_track_m
        # Reflecting x negates the products of inertia that involve x exactly once.
        (i_xx, i_xy, i_xz), (i_yx, i_yy, i_yz), (i_zx, i_zy, i_zz) = self.inertia_G_kgm2
        mirrored = object.__new__(RigidUnit)
        # A reflection of a valid unit is valid: its fields are set without checking again,
        # which would cost as much as evaluating the bump.
        for name, value in (
            ("pivot_track_m", w),
            ("r_C_m", (w - self.r_C_m[0], self.r_C_m[1], self.r_C_m[2])),
            ("r_G_m", (w - self.r_G_m[0], self.r_G_m[1], self.r_G_m[2])),
            ("mass_G_kg", self.mass_G_kg),
            ("mass_A_kg", self.mass_B_kg),
            ("mass_B_kg", self.mass_A_kg),
            ("inertia_G_kgm2", ((i_xx, -i_xy, -i_xz), (-i_yx, i_yy, i_yz), (-i_zx, i_zy, i_zz))),
        ):
            object.__setattr__(mirrored, name, value)
        return mirrored

    def scaled_masses(self, factor: float) -> "RigidUnit":
        """Every mass and the inertia multiplied by ``factor`` [-]."""
        factor = _positive("factor", factor)
        return replace(
            self,
            mass_G_kg=self.mass_G_kg * factor,
            mass_A_kg=self.mass_A_kg * factor,
            mass_B_kg=self.mass_B_kg * factor,
            inertia_G_kgm2=np.asarray(self.inertia_G_kgm2) * factor,
        )


def box_principal_inertia(mass_kg: float, width_m: float, depth_m: float, height_m: float) -> tuple:
    """Principal inertia (Ixx, Iyy, Izz) of a homogeneous box about its centre [kg·m²].

    Parameters
    ----------
    mass_kg : float
        Box mass [kg].
    width_m, depth_m, height_m : float
        Extent along x (lateral), y (longitudinal) and z (vertical) [m].
    """
    w2, d2, h2 = width_m * width_m, depth_m * depth_m, height_m * height_m
    return (mass_kg / 12.0 * (d2 + h2), mass_kg / 12.0 * (w2 + h2), mass_kg / 12.0 * (w2 + d2))


def box_inertia(mass_kg, width_m, depth_m, height_m) -> np.ndarray:
    """Inertia tensor of a homogeneous box about its centre, model axes [kg·m²].

    The diagonal matrix of :func:`box_principal_inertia`; same parameters.
    """
    return np.diag(box_principal_inertia(mass_kg, width_m, depth_m, height_m))


THESIS_STANDARD = {
    "wheelbase_w": 1.1,
    "rC_y": 10.0,
    "rC_z": 0.0,
    "Gdisp_x": 0.0,
    "rG_y": 1.0,
    "rG_z": 1.5,
    "sup_m": 1.0,
    "load_m": 100.0,
    "load_w": 2.0,
    "load_d": 6.0,
    "load_h": 2.0,
    "dz": 0.05,
}
"""The thesis' tuneable variables at their standard values (eq. 32–33) [m, kg].

``dz`` is the bump height d; ``load_w``, ``load_d``, ``load_h`` size the inertia box.
"""


def thesis_unit(**variables: float) -> RigidUnit:
    """The rigid unit of the thesis' tuneable variables (eq. 32–33).

    Any variable of :data:`THESIS_STANDARD` may be given; the rest keep their standard
    values. ``dz`` is accepted and ignored here: it is the bump, not the unit.

    r_A = (0,0,0), r_B = (w,0,0), r_C = (w/2, rC_y, rC_z), r_G = (w/2 + Gdisp_x, rG_y, rG_z),
    m_A = m_B = sup_m, m_G = load_m, I_G the box load_w × load_d × load_h.
    """
    unknown = set(variables) - set(THESIS_STANDARD)
    if unknown:
        name = sorted(unknown)[0]
        raise InputError(name, f"unknown variable; expected one of {', '.join(THESIS_STANDARD)}")
    v = {**THESIS_STANDARD, **{k: _finite(k, val) for k, val in variables.items()}}
    for name in ("wheelbase_w", "load_m", "load_w", "load_d", "load_h"):
        _positive(name, v[name])
    _non_negative("sup_m", v["sup_m"])
    w = v["wheelbase_w"]
    return RigidUnit(
        pivot_track_m=w,
        r_C_m=(w / 2.0, v["rC_y"], v["rC_z"]),
        r_G_m=(w / 2.0 + v["Gdisp_x"], v["rG_y"], v["rG_z"]),
        mass_G_kg=v["load_m"],
        mass_A_kg=v["sup_m"],
        mass_B_kg=v["sup_m"],
        inertia_G_kgm2=box_inertia(v["load_m"], v["load_w"], v["load_d"], v["load_h"]),
    )
