"""Adaptive impedance control of constrained robots (Huang, Ge & Lee), on Pinocchio.

The main entry points::

    import impedance
    result = impedance.simulate(impedance.load_scenario("paper"))
    result.metrics(); result.plot("position"); result.save("out/paper")

The package is layered, bottom up (docs/architecture.md): ``model`` (robot,
trajectories) and ``plotting``; ``environment`` (contact, disturbances,
sensor) and ``control`` (the torque map, the adaptive law, the baselines);
``results``; ``sim``; ``scenario``; ``studies`` (compare, sweeps) and
``viewer``; ``cli``. This module re-exports the public names of the lower
layers (each sub-package's ``__all__``, :data:`_REEXPORTED`); the studies and
the viewer are imported on their own (``impedance.studies``, ``impedance.viewer``).

The names are loaded when first used (PEP 562): ``import impedance`` and the
command line's ``impedance list`` or ``--help`` do not import NumPy, SciPy,
Pinocchio or matplotlib until a name that needs them is asked for.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._version import __version__ as __version__

if TYPE_CHECKING:  # the same names, for type checkers and editors
    from .control import *  # noqa: F403
    from .environment import *  # noqa: F403
    from .errors import *  # noqa: F403
    from .model import *  # noqa: F403
    from .results import *  # noqa: F403
    from .scenario import *  # noqa: F403
    from .sim import *  # noqa: F403

_REEXPORTED = ("errors", "model", "environment", "control", "results", "sim", "scenario")
"""The modules whose public names (each one's ``__all__``, the one list of them)
this module gives. A name is looked for in this order, bottom layer first, so it
loads its own module and those before it: the lighter layers, or ones its own
imports anyway (``environment`` costs 26 ms beside ``control``'s 1 s of numba).
tests/test_lazy_imports.py checks that the ``TYPE_CHECKING`` block star-imports
these modules and that no name is in two of them."""

_MODULES = (
    "cli",
    "control",
    "environment",
    "errors",
    "io",
    "model",
    "plotting",
    "resources",
    "results",
    "scenario",
    "signals",
    "sim",
    "studies",
    "viewer",
)
"""The sub-packages and modules reachable as attributes (``impedance.model``)
without an import of their own, as when this module imported them all."""


def _module(name: str) -> Any:
    return importlib.import_module(f".{name}", __name__)


def _public_names() -> list[str]:
    """``__all__``: the :data:`_REEXPORTED` modules' names (importing them all)."""
    return sorted({"__version__", *(n for m in _REEXPORTED for n in _module(m).__all__)})


def _find(name: str) -> Any:
    """The object the first of :data:`_REEXPORTED` that exports ``name`` gives."""
    for module in map(_module, _REEXPORTED):
        if name in module.__all__:
            return getattr(module, name)
    raise AttributeError(f"module 'impedance' has no attribute {name!r}")


def __getattr__(name: str) -> Any:
    """Import what ``name`` needs on first use (PEP 562): a module of
    :data:`_MODULES`, a public name, or ``__all__`` (every re-exported module,
    as ``from impedance import *`` would)."""
    if name in _MODULES:
        return _module(name)
    if name == "__all__":
        value = _public_names()
    elif name.startswith("_"):  # a probe (IPython's, pickle's) imports nothing
        raise AttributeError(f"module 'impedance' has no attribute {name!r}")
    else:
        value = _find(name)
    globals()[name] = value  # later lookups do not come here
    return value


def __dir__() -> list[str]:
    """The module's attributes and every public name (importing the sub-packages)."""
    return sorted({*globals(), *_public_names(), *_MODULES})
