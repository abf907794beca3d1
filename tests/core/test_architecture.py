"""The import contracts (pyproject.toml, [tool.importlinter]) and docs/CORE_API.md's list of
what the service imports from the core."""

import ast
import pathlib
import re

from importlinter import configuration
from importlinter.application.use_cases import lint_imports

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_import_contracts_are_kept(capsys):
    # Layers: app above rollover_core, inside the core the assessment above the simulation,
    # the uncertainty and the kernel; and no cycle between sibling modules of the core.
    configuration.configure()
    kept = lint_imports(config_filename=str(ROOT / "pyproject.toml"), cache_dir=None, no_logo=True,
                        is_debug_mode=True)
    assert kept, capsys.readouterr().out


def imports_from_the_core(folder: pathlib.Path) -> set[str]:
    """Every ``module.name`` (``module`` for a plain import) that files under ``folder``
    import from rollover_core."""
    found = set()
    for path in folder.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "rollover_core":
                found.update(f"{node.module}.{alias.name}" for alias in node.names)
            elif isinstance(node, ast.Import):
                found.update(alias.name for alias in node.names if alias.name.split(".")[0] == "rollover_core")
    return found


def listed_in_core_api() -> set[str]:
    """The imports of docs/CORE_API.md's first code block, written as Python."""
    text = (ROOT / "docs" / "CORE_API.md").read_text()
    block = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    listed = set()
    for node in ast.walk(ast.parse(block)):
        if isinstance(node, ast.ImportFrom):
            listed.update(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            listed.update(alias.name for alias in node.names)
    return listed


def test_core_api_lists_exactly_what_the_service_imports_from_the_core():
    used, listed = imports_from_the_core(ROOT / "app"), listed_in_core_api()
    assert used, "the scan found no import of the core"
    assert used - listed == set(), "imported by app/ but not in docs/CORE_API.md"
    assert listed - used == set(), "in docs/CORE_API.md but not imported by app/"
