"""A package's ``__all__``, derived from what its ``__init__`` re-exports.

Each package's ``__init__.py`` names each public name once, in its import::

    from .gains import AdaptiveGains as AdaptiveGains   # the typing spec's re-export
    from .adaptive import *                             # a sub-package's names

and ends with ``_exports.define_all(globals())``. The ``X as X`` form is what
type checkers read as an explicit re-export (mypy, pyright; also under
``--strict``); ``define_all`` sets the run-time ``__all__`` from the same
imports. It is set by a call, not an assignment, so type checkers do not
mistake it for a literal ``__all__`` (which would hide every name it lacks).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping, MutableMapping
from types import FunctionType

__all__ = ["define_all", "public_names"]


def public_names(namespace: Mapping[str, object]) -> list[str]:
    """The public names of the package whose ``__init__`` globals are ``namespace``.

    A name is public when it does not start with ``_`` and comes from the
    package: one of its direct modules or sub-packages exports it (lists it in
    its ``__all__``) and gives the same object, or it is a class or function
    defined in the ``__init__`` itself. Names imported for the ``__init__``'s
    own use from elsewhere (``Path``, an error class) are not.
    """
    package = str(namespace["__name__"])
    children = [
        module
        for name, module in list(sys.modules.items())
        if name.startswith(f"{package}.") and "." not in name[len(package) + 1 :]
    ]

    def from_package(name: str, value: object) -> bool:
        if isinstance(value, type | FunctionType) and value.__module__ == package:
            return True
        return any(
            name in getattr(child, "__all__", ()) and getattr(child, name) is value
            for child in children
        )

    return sorted(
        name
        for name, value in namespace.items()
        if not name.startswith("_") and from_package(name, value)
    )


def define_all(namespace: MutableMapping[str, object]) -> None:
    """Set the package's ``__all__`` to its :func:`public_names`."""
    namespace["__all__"] = public_names(namespace)
