"""Margins and the safe / critical / unsafe category of a trailer with its cargo at a site.

``assess(trailer, cargo, criteria, site)`` returns one frozen :class:`Verdict`;
:func:`dump_verdict` and :func:`load_verdict` turn it into JSON values and back. The
modules: :mod:`.run` orchestrates, :mod:`.types` holds the inputs and the verdict,
:mod:`.rules` the decision rules, :mod:`.words` every sentence, :mod:`.evaluation` one
cargo's physics, :mod:`.envelope` the envelope, :mod:`.worst_case` the CG tolerances'
worst case, :mod:`.route` the towing run and :mod:`.curves` the pictures' data.
"""

from .curves import (
    HEEL_SCAN_DEG,
    SIMULATION_SAMPLES,
    SPEED_SCAN_KMH,
    conditions_of,
    resolved_conditions,
    drop_heights,
    phi2_against,
    tilt_curve,
)
from .envelope import CARGO_LIMIT_FIELDS, ENVELOPE_RANGES, ENVELOPE_RESOLUTION, cargo_limit, envelope
from .evaluation import load_checks, side_results, unit_statics
from .route import TOWING_SPEEDS_KMH
from .run import assess
from .types import *  # noqa: F403 - the verdict's types are the package's own
from .types import __all__ as _types
from .worst_case import worst_case_inputs

__all__ = [
    *_types,
    "CARGO_LIMIT_FIELDS", "ENVELOPE_RANGES", "ENVELOPE_RESOLUTION", "HEEL_SCAN_DEG", "SIMULATION_SAMPLES",
    "SPEED_SCAN_KMH", "TOWING_SPEEDS_KMH", "assess", "cargo_limit", "conditions_of", "drop_heights", "envelope",
    "resolved_conditions",
    "load_checks", "phi2_against", "side_results", "tilt_curve", "unit_statics", "worst_case_inputs",
]
