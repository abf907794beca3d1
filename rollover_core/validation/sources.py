"""Which sources the validation covers, and their hash.

docs/validation.md records the hash of the physics it validates; a test recomputes it, so
that the document cannot outlive a change to the model. The sources are the modules that
define what the validation runs, found by following their imports from the validation's
own modules: the records, the analytic model, the conditions, the statics and the
simulation's drop, not the assessment, the command line or the service. Package
``__init__`` files are not followed: they only gather names.
"""

from __future__ import annotations

import ast
import hashlib
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parent.parent
ENTRY_MODULES = ("rollover_core.validation.engine", "rollover_core.validation.compare",
                 "rollover_core.validation.diagnosis")


def _path(module: str) -> Path:
    parts = module.split(".")[1:]
    candidate = PACKAGE_ROOT.joinpath(*parts).with_suffix(".py")
    return candidate if candidate.exists() else PACKAGE_ROOT.joinpath(*parts, "__init__.py")


def _is_module(module: str) -> bool:
    parts = module.split(".")[1:]
    return PACKAGE_ROOT.joinpath(*parts).with_suffix(".py").exists() or PACKAGE_ROOT.joinpath(*parts, "__init__.py").exists()


def _imports(module: str) -> set[str]:
    """The rollover_core modules that ``module`` imports from (or itself imports)."""
    path = _path(module)
    package = module.rsplit(".", 1)[0] if path.name != "__init__.py" else module
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("rollover_core"):
                continue
            for alias in node.names:
                # "from . import dynamics" names a module; "from .run import X" a name in one.
                named = f"{target}.{alias.name}"
                found.add(named if _is_module(named) else target)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name.startswith("rollover_core"))
    return {name for name in found if name != "rollover_core"}


def physics_sources() -> list[str]:
    """The covered source files, relative to the repository root, sorted."""
    seen, todo = set(), list(ENTRY_MODULES)
    while todo:
        module = todo.pop()
        if module in seen:
            continue
        seen.add(module)
        todo.extend(_imports(module) - seen)
    root = PACKAGE_ROOT.parent
    return sorted(str(_path(module).relative_to(root)) for module in seen
                  if _path(module).name != "__init__.py")


def physics_hash() -> str:
    """SHA-256 over the covered files' paths and contents."""
    digest = hashlib.sha256()
    root = PACKAGE_ROOT.parent
    for name in physics_sources():
        digest.update(name.encode("utf-8") + b"\0")
        digest.update((root / name).read_bytes() + b"\0")
    return digest.hexdigest()
