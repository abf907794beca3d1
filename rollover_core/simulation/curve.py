"""The simulated ϕ2 against bump height for a trailer type with its cargo (sec. 2.9)."""

from __future__ import annotations

from ..bump import check_bump_heights
from ..conditions import LEVEL, Conditions, mirrored_field, resolved_for
from ..errors import InputError
from ..unit import Cargo, TrailerType, assemble_unit
from .run import ContactLaw, simulate_bump

# The assessment names sides by where the ground drops; the simulation by the pivot.
PIVOT_OF_SIDE = {"left": "A", "right": "B"}


def trailer_contact(trailer: TrailerType) -> ContactLaw:
    """The trailer type's tyre stiffness and damping per running-gear set (eq. 27, 34)."""
    return ContactLaw(stiffness_n_per_m=trailer.tyre_stiffness_n_per_m,
                      damping_ns_per_m=trailer.tyre_damping_ns_per_m)


def tilt_curve(trailer: TrailerType, cargo: Cargo, bump_heights_m, side: str = "right",
               conditions: Conditions = LEVEL, **options) -> dict:
    """Largest simulated tilt against bump height, on the trailer's own tyres.

    The multibody counterpart of :func:`rollover_core.assessment.curves.tilt_curve` for one side:
    each height is one run of :func:`simulate_bump` (a few milliseconds each).

    Parameters
    ----------
    bump_heights_m : array_like
        Drops of the ground [m], each at least 0.
    side : {"left", "right"}
        Where the ground drops: under A (left) or B (right).
    conditions : Conditions
        Heel, slope, turn and wind, pushing toward the side the ground drops under (as the
        assessment takes them); the simulation's gravity is their effective field.
    **options
        Passed to :func:`rollover_core.simulation.simulate` (``run_length_s``, ``solver``).

    Returns
    -------
    dict
        ``bump_height_m``, ``phi2_deg`` (largest tilt over the run; 90.0 where it rolls
        over) and ``rollover`` as lists.
    """
    if side not in PIVOT_OF_SIDE:
        raise InputError("side", "must be 'left' or 'right'")
    heights = check_bump_heights(bump_heights_m)
    unit = assemble_unit(trailer, cargo)
    contact = trailer_contact(trailer)
    resolved = resolved_for(conditions, trailer, cargo, unit)
    if not resolved.is_level:
        field = resolved.field_toward_b
        options = {**options, "field": field if side == "right" else mirrored_field(field)}
    runs = [simulate_bump(unit, float(d), contact=contact, side=PIVOT_OF_SIDE[side], **options) for d in heights]
    return {
        "bump_height_m": heights.tolist(),
        "phi2_deg": [90.0 if run.rollover else min(run.phi2_deg, 90.0) for run in runs],
        "rollover": [bool(run.rollover) for run in runs],
    }
