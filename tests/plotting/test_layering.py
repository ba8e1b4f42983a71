"""The plotting layer never imports the results layer (or anything above it):
it draws RunLike objects, and SimulationResult.plot calls down into it.

Importing ``impedance.plotting`` runs the package root, which imports
everything, so ``sys.modules`` after a plain import says nothing. Two checks
instead: every import statement of impedance/plotting/*.py, resolved to an
absolute module name (static); and a child process that imports the plotting
modules with the package root replaced by a bare package object (dynamic).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import impedance

PLOTTING = Path(impedance.__file__).resolve().parent / "plotting"
ALLOWED = (
    "impedance.plotting",
    "impedance.errors",
    "impedance.io",
    "impedance.resources",
    "impedance._validate",
    "impedance.signals",
    "impedance._version",
)
"""What the plotting layer may import of the package (pyproject's import-linter
layers: plotting sits beside model, above the base modules)."""


def imported_modules(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``path``, functions included."""
    package = "impedance.plotting"
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found.extend((node.lineno, alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            if node.module:
                found.append((node.lineno, module))
            # `from .. import results` names the module in the alias
            found.extend((node.lineno, f"{module}.{alias.name}") for alias in node.names)
    return found


def test_the_resolver_sees_relative_imports(tmp_path):
    """The static check must catch both spellings of the forbidden import."""
    sample = tmp_path / "sample.py"
    sample.write_text(
        "from ..results.result import SimulationResult\n"
        "from .. import results\n"
        "def f():\n    import impedance.results\n"
        "from .style import task_symbol\n"
    )
    names = [name for _, name in imported_modules(sample)]
    assert "impedance.results.result" in names
    assert "impedance.results" in names
    assert names.count("impedance.results") == 2
    assert "impedance.plotting.style" in names


def test_plotting_modules_import_nothing_above_them():
    files = sorted(PLOTTING.glob("*.py"))
    assert {p.name for p in files} >= {"figures.py", "overlay.py", "paper.py", "protocol.py"}
    bad = []
    for path in files:
        for line, name in imported_modules(path):
            if name == "impedance" or (
                name.startswith("impedance.")
                and not any(name == a or name.startswith(a + ".") for a in ALLOWED)
            ):
                bad.append(f"{path.name}:{line} imports {name}")
    assert bad == []


def test_plotting_imports_without_the_results_layer():
    code = f"""
import importlib, importlib.util, sys, types
spec = importlib.util.find_spec("impedance")
root = types.ModuleType("impedance")
root.__path__ = list(spec.submodule_search_locations)
sys.modules["impedance"] = root  # the package without its __init__
for name in ("figures", "overlay", "paper", "protocol", "save", "style"):
    importlib.import_module("impedance.plotting." + name)
import impedance.plotting
loaded = sorted(m for m in sys.modules if m.startswith("impedance."))
assert "impedance.plotting.figures" in loaded, loaded
bad = [m for m in loaded if not m.startswith({ALLOWED!r})]
assert not bad, bad
"""
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
