"""The 3D bump model over many setups at once: no Python loop per scenario.

Inputs are arrays that broadcast together; vectors carry their components on axis 0.
Work is done in chunks that fit the processor cache, which is several times faster than
whole-array passes over millions of scenarios.
"""

from __future__ import annotations

import numpy as np

from .bump import DEFAULT_FORMULATION, bump_arrays, check_formulation
from .bump import impact_state
from .critical import DEFAULT_XTOL, MAX_BUMP_HEIGHT_M, critical_bump_height_arrays, first_crossing
from .errors import InputError
from .conditions import effective_field_arrays
from .rigid_unit import GRAVITY, THESIS_STANDARD

CHUNK = 16384
"""Scenarios per pass; 16k float64 arrays fit the L2 cache of current processors."""


CONDITION_VARIABLES = {"heel_deg": 0.0, "slope_deg": 0.0, "lat_g": 0.0}
"""Operating conditions as variables beside the thesis' ones: heel β [°] (+: B lower),
slope α [°] (+: front higher), total lateral acceleration toward B [g]."""


def condition_field(heel_deg=0.0, slope_deg=0.0, lat_g=0.0):
    """The effective field of :data:`CONDITION_VARIABLES` (scalars or arrays), shape (3, ...)
    [m/s²]; see :func:`rollover_core.conditions.effective_field`."""
    try:
        return effective_field_arrays(np.radians(heel_deg), np.radians(slope_deg), np.asarray(lat_g) * GRAVITY)
    except InputError as error:
        # Name the variable as it was given, in its own units.
        name = {"heel_rad": "heel_deg", "slope_rad": "slope_deg", "lateral_accel_m_per_s2": "lat_g"}[error.field]
        raise InputError(name, error.reason) from None


def thesis_arrays(**variables) -> dict:
    """Broadcast the thesis' tuneable variables (eq. 32–33) to model-frame arrays.

    Any of :data:`rollover_core.rigid_unit.THESIS_STANDARD` may be a scalar or an array;
    the rest take their standard values. All arrays are broadcast to one shape (N,). The
    operating conditions of :data:`CONDITION_VARIABLES` may be given too.

    Returns
    -------
    dict
        Keyword arguments of :func:`rollover_core.bump.bump_arrays`, with ``d`` from dz, and
        ``field`` (3, N) when a condition is given.
    """
    known = set(THESIS_STANDARD) | set(CONDITION_VARIABLES)
    unknown = set(variables) - known
    if unknown:
        name = sorted(unknown)[0]
        raise InputError(name, f"unknown variable; expected one of {', '.join([*THESIS_STANDARD, *CONDITION_VARIABLES])}")
    conditions = {name: variables.pop(name) for name in CONDITION_VARIABLES if name in variables}
    values = {name: np.asarray(variables.get(name, default), dtype=float) for name, default in THESIS_STANDARD.items()}
    for name, value in values.items():
        if not np.all(np.isfinite(value)):
            raise InputError(name, "must be finite")
    for name in ("wheelbase_w", "load_m", "load_w", "load_d", "load_h"):
        if np.any(values[name] <= 0.0):
            raise InputError(name, "must be greater than zero")
    for name in ("sup_m", "dz"):
        if np.any(values[name] < 0.0):
            raise InputError(name, "must not be negative")
    if np.any(values["rC_y"] <= 0.0):
        raise InputError("rC_y", "the coupling must lie ahead of the pivot line")
    v = dict(zip(values, np.broadcast_arrays(*values.values())))
    shape = v["wheelbase_w"].shape
    zero = np.zeros(shape)
    w = v["wheelbase_w"]
    m = v["load_m"]
    w2, d2, h2 = v["load_w"] ** 2, v["load_d"] ** 2, v["load_h"] ** 2
    inertia = np.zeros((3, 3) + shape)
    inertia[0, 0] = m / 12.0 * (d2 + h2)
    inertia[1, 1] = m / 12.0 * (w2 + h2)
    inertia[2, 2] = m / 12.0 * (w2 + d2)
    arrays = {
        "r_B": np.stack((w, zero, zero)),
        "r_C": np.stack((w / 2.0, v["rC_y"], v["rC_z"])),
        "r_G": np.stack((w / 2.0 + v["Gdisp_x"], v["rG_y"], v["rG_z"])),
        "m_G": m,
        "m_A": v["sup_m"],
        "m_B": v["sup_m"],
        "inertia_G": inertia,
        "d": v["dz"],
    }
    if conditions:
        field = condition_field(**conditions)
        if field.ndim == 1:
            field = field.reshape((3,) + (1,) * len(shape))
        arrays["field"] = np.broadcast_to(field, (3,) + np.broadcast_shapes(shape, field.shape[1:]))
    return arrays


# Axes that hold vector or tensor components, before the scenario axes.
_COMPONENT_AXES = {"r_B": 1, "r_C": 1, "r_G": 1, "inertia_G": 2, "field": 1}


def _flat(arrays: dict, n: int) -> dict:
    """Every input broadcast to n scenarios on its last axis."""
    out = {}
    for name, value in arrays.items():
        value = np.asarray(value, dtype=float)
        lead = _COMPONENT_AXES.get(name, 0)
        out[name] = np.broadcast_to(value.reshape(value.shape[:lead] + (-1,)) if value.ndim > lead else value[..., None],
                                    value.shape[:lead] + (n,))
    return out


def _count(arrays: dict) -> int:
    sizes = set()
    for name, value in arrays.items():
        shape = np.shape(value)[_COMPONENT_AXES.get(name, 0):]
        sizes.add(int(np.prod(shape)) if shape else 1)
    sizes.discard(1)
    if len(sizes) > 1:
        raise InputError("arrays", f"scenario counts differ: {sorted(sizes)}")
    return sizes.pop() if sizes else 1


def _with_field(inputs: dict, field) -> dict:
    return inputs if field is None else {**inputs, "field": field}


def bump_batch(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, d, formulation: str = DEFAULT_FORMULATION,
               field=None) -> dict:
    """The bump under B (eq. 13–26) for N setups at once.

    Arguments as :func:`rollover_core.bump.bump_arrays`, each given once per scenario
    (vectors and the field (3, N), inertia (3, 3, N), the rest (N,)) or once for all.

    Returns
    -------
    dict of numpy.ndarray, shape (N,)
        ``phi0_deg``, ``phi1_deg``, ``phi2_deg`` [°], ``rollover`` [bool] and the energy
        book of :func:`rollover_core.bump.bump_arrays` [J].
    """
    check_formulation(formulation)
    inputs = _with_field({"r_B": r_B, "r_C": r_C, "r_G": r_G, "m_G": m_G, "m_A": m_A, "m_B": m_B,
                          "inertia_G": inertia_G, "d": d}, field)
    n = _count(inputs)
    flat = _flat(inputs, n)
    keys = ("phi0", "phi1", "phi2", "rollover", "energy_released_j", "energy_after_impact_j",
            "energy_absorbed_j", "energy_to_tip_j")
    out = {k: np.empty(n, dtype=bool if k == "rollover" else float) for k in keys}
    for start in range(0, n, CHUNK):
        part = slice(start, min(start + CHUNK, n))
        chunk = {name: value[..., part] for name, value in flat.items()}
        result = bump_arrays(**chunk, formulation=formulation)
        for k in keys:
            out[k][part] = result[k]
    for k in ("phi0", "phi1", "phi2"):
        out[f"{k}_deg"] = np.degrees(out.pop(k))
    return out


def critical_bump_heights(r_B, r_C, r_G, m_G, m_A, m_B, inertia_G, formulation: str = DEFAULT_FORMULATION,
                          max_height_m: float = MAX_BUMP_HEIGHT_M, xtol: float = DEFAULT_XTOL,
                          field=None) -> np.ndarray:
    """Critical bump heights of N setups at once [m]; see
    :func:`rollover_core.critical.critical_bump_height_arrays` (0: unstable at rest,
    +inf: no rollover up to ``max_height_m``)."""
    check_formulation(formulation)
    inputs = _with_field({"r_B": r_B, "r_C": r_C, "r_G": r_G, "m_G": m_G, "m_A": m_A, "m_B": m_B,
                          "inertia_G": inertia_G}, field)
    n = _count(inputs)
    flat = _flat(inputs, n)
    out = np.empty(n)
    for start in range(0, n, CHUNK):
        part = slice(start, min(start + CHUNK, n))
        chunk = {name: value[..., part] for name, value in flat.items()}
        out[part] = critical_bump_height_arrays(**chunk, formulation=formulation, max_height_m=max_height_m, xtol=xtol)
    return out


def critical_thesis_variable(name: str, lo: float, hi: float, formulation: str = DEFAULT_FORMULATION, *,
                             grid: int = 32, xtol: float = DEFAULT_XTOL, **fixed: float) -> float | None:
    """The value of one tuneable variable at which the bump starts to roll the unit over.

    Scans ``name`` from ``lo`` to ``hi`` (the others fixed at ``fixed`` or their standard
    values, the bump at ``dz``) and returns the first value where the unit rolls over:
    for example the highest centre of gravity (``rG_z``) that survives the bump, or the
    largest lateral offset (``Gdisp_x``). The scan has ``grid`` steps; the crossing is then
    narrowed to ``xtol`` in the variable's own units [m or kg].

    Returns
    -------
    float or None
        The crossing; ``lo`` if the unit already rolls over there; None if it survives
        the whole range.
    """
    check_formulation(formulation)
    if name not in THESIS_STANDARD and name not in CONDITION_VARIABLES:
        raise InputError(name, f"unknown variable; expected one of {', '.join([*THESIS_STANDARD, *CONDITION_VARIABLES])}")
    if name in fixed:
        raise InputError(name, "is the variable being solved for; do not fix it too")
    lo, hi = float(lo), float(hi)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        raise InputError("lo", "the range must be finite")

    def margin(values):
        arrays = thesis_arrays(**{name: values}, **fixed)
        return impact_state(**arrays, formulation=formulation)["excess"]

    value, found = first_crossing(margin, lo, hi, xtol=xtol, grid=grid)
    return float(value) if bool(found) else None
