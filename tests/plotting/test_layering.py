"""The plotting layer never loads the results layer (or anything above it): it
draws RunLike objects, and SimulationResult.plot calls down into it.

``make lint``'s import-linter checks every import statement of the package
against pyproject's layers contract (function-local imports included), so this
file does not repeat that. What import-linter cannot see is what running the
code loads: ``importlib.import_module``, plugins, a module some dependency
imports back. Since the package root is lazy (PEP 562), importing
``impedance.plotting`` runs the root without loading anything else, so the
modules loaded by importing every plotting module are exactly the plotting
layer's own dependencies.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import impedance

ROOT = Path(impedance.__file__).resolve().parent
PLOTTING = ROOT / "plotting"


def allowed_below(layer_module: str) -> set[str]:
    """The package's modules ``layer_module`` may import, read from pyproject's
    ``layers`` contract: its own layer's module and every layer below."""
    config = tomllib.loads((ROOT.parent / "pyproject.toml").read_text(encoding="utf-8"))
    contracts = config["tool"]["importlinter"]["contracts"]
    (layers,) = [c["layers"] for c in contracts if c["id"] == "layers"]
    rows = [re.split(r"\s*[|:]\s*", row.strip()) for row in layers]
    (index,) = [i for i, row in enumerate(rows) if layer_module in row]
    return {layer_module} | {name for row in rows[index + 1 :] for name in row}


def test_the_allowed_modules_come_from_the_contract():
    allowed = allowed_below("plotting")
    assert {"plotting", "errors", "io", "_validate"} <= allowed
    assert not {"model", "results", "sim", "scenario", "cli"} & allowed


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_plotting_loads_nothing_above_it():
    modules = sorted(p.stem for p in PLOTTING.glob("*.py") if p.stem != "__init__")
    assert {"figures", "overlay", "paper", "protocol", "save", "style"} <= set(modules)
    code = (
        "import importlib, json, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module('impedance.plotting.' + name)\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('impedance.'))))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    loaded = json.loads(done.stdout.splitlines()[-1])
    assert "impedance.plotting.figures" in loaded
    allowed = allowed_below("plotting")
    assert [m for m in loaded if m.split(".")[1] not in allowed] == []
