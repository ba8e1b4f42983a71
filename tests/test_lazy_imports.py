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

PACKAGE = Path(impedance.__file__).resolve().parent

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
@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_light_paths_import_nothing_heavy(code):
    loaded = _modules_after(code)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_name_loads_its_sub_package_on_first_use():
    loaded = _modules_after("import impedance\nimpedance.RobotModel")
    assert {"numpy", "pinocchio"} <= loaded


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_light_lookups_skip_the_controllers():
    """A name is looked for bottom layer first: an environment name and a
    probe of a private name (IPython's, pickle's) do not load the controllers'
    numba, and the probe loads no sub-package at all."""
    loaded = _modules_after("import impedance\nimpedance.LinearContact")
    assert "numpy" in loaded
    assert "numba" not in loaded
    probed = _modules_after("import impedance\nassert not hasattr(impedance, '_repr_html_')")
    assert not probed & set(HEAVY), sorted(probed & set(HEAVY))


def test_every_public_name_resolves_to_its_sub_packages_object():
    names = []
    for module in impedance._REEXPORTED:
        sub = importlib.import_module(f"impedance.{module}")
        for name in sub.__all__:
            assert getattr(impedance, name) is getattr(sub, name), name
        names.extend(sub.__all__)
    assert len(names) == len(set(names)), "a name exported by two sub-packages"
    assert impedance.__all__ == sorted([*names, "__version__"])
    assert {"AdaptiveGains", "simulate", "ScenarioError", "RobotModel"} <= set(impedance.__all__)
    assert set(impedance.__all__) <= set(dir(impedance))


def test_the_type_checking_imports_are_the_reexported_modules():
    """The ``if TYPE_CHECKING:`` block (for mypy and editors) star-imports the
    modules whose names ``__getattr__`` gives, and nothing else."""
    source = Path(impedance.__file__).read_text(encoding="utf-8")
    (block,) = [
        node
        for node in ast.parse(source).body
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"
    ]
    assert all(isinstance(node, ast.ImportFrom) for node in block.body)
    assert {(node.level, node.module) for node in block.body} == {
        (1, module) for module in impedance._REEXPORTED
    }
    assert all([alias.name for alias in node.names] == ["*"] for node in block.body)


INITS = sorted(PACKAGE.rglob("__init__.py"))


def _listings(init: Path) -> tuple[list[str], list[str], list[str], bool]:
    """What ``init`` names: its ``X as X`` re-exports, the other public names it
    imports from its own modules, the sub-packages it star-imports, and whether
    it assigns ``__all__``."""
    exports, others, stars, literal_all = [], [], [], False
    for node in ast.parse(init.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign | ast.AnnAssign | ast.AugAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            literal_all |= any(getattr(t, "id", "") == "__all__" for t in targets)
        if not isinstance(node, ast.ImportFrom) or not node.level:
            continue
        for alias in node.names:
            if alias.name == "*":
                stars.append(str(node.module))
            elif alias.asname == alias.name:
                exports.append(alias.name)
            elif node.level == 1 and not (alias.asname or alias.name).startswith("_"):
                others.append(alias.asname or alias.name)  # from the package's own module
    return exports, others, stars, literal_all


def test_no_public_name_is_listed_twice():
    """Each public name is written once in the package's ``__init__`` files:
    re-exported ``X as X`` by the package that takes it from a module, star-
    imported (``from .sub import *``) by the packages above. No ``__init__``
    types a literal ``__all__`` (it is derived, impedance/_exports.py)."""
    seen: dict[str, list[str]] = {}
    for init in INITS:
        exports, others, _, literal_all = _listings(init)
        assert not literal_all, f"{init}: __all__ is derived by _exports.define_all"
        for name in [*exports, *others]:
            seen.setdefault(name, []).append(str(init.relative_to(PACKAGE.parent)))
    twice = {name: files for name, files in seen.items() if len(files) > 1}
    assert twice == {}
    assert seen["AdaptiveGains"] == ["impedance/control/adaptive/__init__.py"]


def test_the_listing_scanner_sees_a_repeated_name(tmp_path):
    """The scan above catches a name imported again, a literal ``__all__`` and a star."""
    init = tmp_path / "__init__.py"
    init.write_text(
        "from .gains import AdaptiveGains as AdaptiveGains\nfrom .law import adaptive_law\n"
        "from .adaptive import *\n__all__ = ['AdaptiveGains']\n"
    )
    assert _listings(init) == (["AdaptiveGains"], ["adaptive_law"], ["adaptive"], True)


@pytest.mark.parametrize("init", INITS[1:], ids=lambda p: str(p.parent.relative_to(PACKAGE)))
def test_a_sub_packages_all_is_what_its_init_lists(init):
    """A sub-package's ``__all__`` is its ``X as X`` re-exports, the ``__all__`` of
    the sub-packages it star-imports and the functions it defines, and every
    name of it is that package's object."""
    package = ".".join(init.parent.relative_to(PACKAGE.parent).parts)
    module = importlib.import_module(package)
    exports, _, stars, _ = _listings(init)
    starred = [n for s in stars for n in importlib.import_module(f"{package}.{s}").__all__]
    defined = [
        node.name
        for node in ast.parse(init.read_text(encoding="utf-8")).body
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and not node.name.startswith("_")
    ]
    assert sorted(module.__all__) == sorted({*exports, *starred, *defined})
    assert module.__all__ == sorted(module.__all__)


def test_exports_skip_what_an_init_imports_for_itself():
    """``impedance.viewer`` imports Path, an error class and helpers for its own
    functions: none of them is exported; its functions are."""
    import impedance.viewer

    assert {"write_html", "show", "play_live", "DEFAULT_FPS", "build_scene"} <= set(
        impedance.viewer.__all__
    )
    assert not {"Path", "Any", "annotations", "InvalidInputError", "SimulationResult"} & set(
        impedance.viewer.__all__
    )


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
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
