"""The package loads its names when first used (impedance/__init__.py, PEP 562),
and the command line imports what a command needs when it runs: importing
``impedance`` or ``impedance.cli``, ``impedance list`` and ``impedance --help``
load none of NumPy, SciPy, Pinocchio, numba or matplotlib. Their times are
measured in ``make bench`` (benchmarks/bench_paper.py), not here."""

from __future__ import annotations

import ast
import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

import impedance

HEAVY = ("numpy", "scipy", "pinocchio", "numba", "matplotlib", "meshcat")
"""Modules a light command must not import."""


_EXITING = "from impedance.cli import main\ntry:\n    main({args})\nexcept SystemExit:\n    pass"
"""A command that ends by SystemExit (argparse's help and version)."""


def _modules_after(code: str) -> set[str]:
    """The top-level modules loaded after running ``code`` in a fresh interpreter."""
    script = f"{code}\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))"
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=True
    )
    return {name.split(".")[0] for name in json.loads(proc.stdout.splitlines()[-1])}


@pytest.mark.parametrize(
    "code",
    [
        "import impedance",
        "import impedance.cli",
        "from impedance import __version__, ScenarioError",
        _EXITING.format(args="['--help']"),
        "from impedance.cli import main\nmain(['list'])",
        _EXITING.format(args="['--version']"),
    ],
    ids=["import", "import-cli", "errors", "help", "list", "version"],
)
def test_light_paths_import_nothing_heavy(code):
    loaded = _modules_after(code)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_a_name_loads_its_sub_package_on_first_use():
    loaded = _modules_after("import impedance\nimpedance.RobotModel")
    assert {"numpy", "pinocchio"} <= loaded


def test_every_public_name_resolves_to_its_sub_packages_object():
    for module, names in impedance._EXPORTS.items():
        sub = importlib.import_module(f"impedance.{module}")
        for name in names:
            assert getattr(impedance, name) is getattr(sub, name), name
    assert sorted(impedance.__all__) == sorted([*impedance._HOME, "__version__"])
    assert set(impedance.__all__) <= set(dir(impedance))


def test_the_type_checking_imports_are_the_exports():
    """The ``if TYPE_CHECKING:`` block (for mypy and editors) names the same
    names from the same sub-packages as ``_EXPORTS``."""
    source = Path(impedance.__file__).read_text(encoding="utf-8")
    (block,) = [
        node
        for node in ast.parse(source).body
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"
    ]
    imported = {
        node.module: tuple(alias.name for alias in node.names)
        for node in block.body
        if isinstance(node, ast.ImportFrom)
    }
    assert imported == impedance._EXPORTS


def test_sub_packages_are_attributes_without_an_import():
    """``import impedance; impedance.model.RobotModel`` works, as when the package
    imported its sub-packages eagerly."""
    loaded = _modules_after(
        "import impedance\nassert impedance.model.RobotModel is impedance.RobotModel\n"
        "assert impedance.viewer.write_html\nassert impedance.studies.compare"
    )
    assert "pinocchio" in loaded
    for name in impedance._MODULES:
        module = getattr(impedance, name)
        assert module.__name__ == f"impedance.{name}"


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="module 'impedance' has no attribute 'simulat'"):
        impedance.simulat  # noqa: B018
    assert not hasattr(impedance, "RobotModle")


def test_star_import_gives_every_name():
    space: dict[str, object] = {}
    exec("from impedance import *", space)
    assert set(impedance.__all__) <= set(space)


def test_cli_executor_choices_are_the_sweeps():
    from impedance.cli import EXECUTOR_CHOICES
    from impedance.studies.sweeps import EXECUTORS

    assert EXECUTOR_CHOICES == EXECUTORS


def test_the_version_flag(capsys):
    from impedance.cli import main

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out == f"impedance {impedance.__version__}\n"
    assert json.dumps(impedance.__version__)  # a plain string
