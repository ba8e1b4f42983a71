"""Each parameter stored once in ``meta.json``: the controller's parameters and
the contact's description point into the scenario instead of repeating it.

A run records its controller's constants (``controller_parameters``: e.g.
``Q_a`` as the 2 x 2 matrix ``[[1.5, 0], [0, 1.5]]``) and its contact
(``environment``: the stiffness as a matrix) beside the scenario that
produced them, where the same numbers stand in the scenario's form
(``gains.Q_a = 1.5``, ``environment.stiffness = 150``). On saving,
:func:`to_references` replaces every number or list of numbers that a
scenario key reproduces exactly (as written, as ``s I`` or ``diag(s)`` of
the matrix's size, or as one ``s`` per axis of the vector's) by a reference
``{"$scenario": "gains.Q_a", "shape": [2, 2]}`` (the recorded value's shape:
``[m, m]`` a matrix, ``[m]`` a vector, ``[]`` as written); on loading,
:func:`from_references` computes the values back. A value no key reproduces
(``P_0`` completed from ``P_1, P_2``; a posture's default rest posture; a run
of a hand-made Problem, whose scenario holds no parameters) is stored as it
is. The replacement is checked when it is made: the loaded value equals the
recorded one (``==``, so ``-0.0`` and ``0.0`` alike), and a folder without
references (format 2 as written before) loads unchanged.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

__all__ = ["MARK", "from_references", "to_references"]

MARK = "$scenario"
"""The key of a reference: the dotted scenario key whose value it stands for."""

ALIASES = {"f_d": ("force.desired",)}
"""Parameters named differently from their scenario key."""


def _leaves(table: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    for key, value in table.items():
        if isinstance(value, Mapping):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _numeric(value: Any) -> bool:
    """A number, or a (nested) non-empty list of numbers."""
    if isinstance(value, list):
        return bool(value) and all(_numeric(v) for v in value)
    return _is_number(value)


def _expand(value: Any, shape: list[int]) -> Any:
    """A scenario value in the recorded ``shape``: ``[m, m]`` from a number
    (``s I``), a list (``diag``) or the matrix; ``[m]`` from a number (once per
    axis) or the list; ``[]`` as written."""
    if len(shape) == 2 and not (isinstance(value, list) and value and isinstance(value[0], list)):
        size = shape[0]
        diagonal = [value] * size if _is_number(value) else list(value)
        return [[diagonal[i] if i == j else 0.0 for j in range(size)] for i in range(size)]
    if len(shape) == 1 and _is_number(value):
        return [value] * shape[0]
    return value


def _shape(recorded: Any) -> list[int]:
    """The shape of a recorded value: ``[m, m]``, ``[m]``, or ``[]`` (other)."""
    if isinstance(recorded, list) and recorded and isinstance(recorded[0], list):
        size = len(recorded)
        square = all(isinstance(row, list) and len(row) == size for row in recorded)
        return [size, size] if square else []
    if isinstance(recorded, list):
        return [len(recorded)]
    return []


def _candidates(path: str, keys: Mapping[str, Any], root: str) -> list[str]:
    """Scenario keys that may hold the value at ``path`` (dotted, inside a
    description rooted at scenario table ``root``, or ``""``): the same path
    under ``root`` first, then any key with the same last name, or an alias."""
    leaf = path.rpartition(".")[2]
    exact = f"{root}.{path}" if root else path
    same = [k for k in keys if k.rpartition(".")[2] == leaf and k != exact]
    ordered = ([exact] if exact in keys else []) + sorted(same, key=lambda k: -len(k))
    return ordered + [k for k in ALIASES.get(leaf, ()) if k in keys]


def to_references(
    description: Mapping[str, Any], scenario: Mapping[str, Any], root: str = ""
) -> dict[str, Any]:
    """``description`` (JSON) with every numeric value that a key of
    ``scenario`` reproduces replaced by a reference to it (module docstring);
    ``root`` is the scenario table the description mirrors, if any."""
    keys = dict(_leaves(scenario)) if isinstance(scenario, Mapping) else {}

    def replace(node: Mapping[str, Any], prefix: str) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name, value in node.items():
            path = f"{prefix}{name}"
            if isinstance(value, Mapping) and MARK not in value:
                out[name] = replace(value, f"{path}.")
                continue
            out[name] = value
            if not _numeric(value):
                continue
            shape = _shape(value)
            for key in _candidates(path, keys, root):
                if _numeric(keys[key]) and _expand(keys[key], shape) == value:
                    out[name] = {MARK: key, "shape": shape} if shape else {MARK: key}
                    break
        return out

    return replace(description, "")


def from_references(description: Any, scenario: Mapping[str, Any]) -> Any:
    """``description`` with its references (:func:`to_references`) computed
    from ``scenario``; one whose key the scenario lacks stays as it is."""
    if not isinstance(description, Mapping):
        return description
    if MARK in description:
        node: Any = scenario
        for part in str(description[MARK]).split("."):
            if not isinstance(node, Mapping) or part not in node:
                return dict(description)
            node = node[part]
        shape = description.get("shape", [])
        return _expand(node, [int(n) for n in shape] if isinstance(shape, list) else [])
    return {name: from_references(value, scenario) for name, value in description.items()}
