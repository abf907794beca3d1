"""Validation of the drop against an independent multibody engine (MuJoCo).

An optional extra: ``pip install .[validation]``. :mod:`.engine` builds the MuJoCo model
of a drop from the same records (a trailer type, a cargo of one box or several items, a
drop, a heel or slope) and never calls the project's kernel or simulation; :mod:`.compare`
puts it beside them; :mod:`.sources` names the physics the validation covers and hashes
it. ``make validate`` (bench/validate.py) runs the matrix and writes docs/validation.md.
"""

try:
    import mujoco  # noqa: F401
except ImportError as missing:  # pragma: no cover - depends on the installation
    raise ImportError("rollover_core.validation needs MuJoCo: pip install '.[validation]'") from missing

from .compare import STANDARD, STIFF, TYRES, Comparison, Tyres, compare, convergence_study, critical_drop_m
from .engine import DropCase, EngineResult, EngineSettings, engine_version, mujoco_drop, static_loads
from .sources import physics_hash, physics_sources

__all__ = [
    "STANDARD",
    "STIFF",
    "TYRES",
    "Comparison",
    "DropCase",
    "EngineResult",
    "EngineSettings",
    "Tyres",
    "compare",
    "convergence_study",
    "critical_drop_m",
    "engine_version",
    "mujoco_drop",
    "physics_hash",
    "physics_sources",
    "static_loads",
]
