"""What a scenario key is, and how a table of them is checked.

A table of the schema (:mod:`impedance.scenario.schema`) maps each name to a
:class:`Key` (its check, default and meaning) or to a nested table.
:func:`derived` makes the keys that a class of a lower layer owns from its
fields (:func:`~impedance._params.param`), so that their default, check and
meaning are written once, beside the field; :func:`check_table` checks a
table's values against its keys, fills the defaults and rejects unknown keys.
"""

from __future__ import annotations

import copy
import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

from .._params import params, scenario_table
from .._validate import quote
from ..errors import ScenarioError
from .checks import scenario_check

__all__ = ["REQUIRED", "Key", "check_table", "derived"]


@dataclass(frozen=True)
class Key:
    """One scenario key: its checker, default (``REQUIRED`` if none) and meaning."""

    check: Callable[[Any, str], Any]
    default: Any
    doc: str


REQUIRED = object()
"""The default of a key that must be given."""


def derived(cls: Any, table: str, **written: Key) -> dict[str, Key]:
    """The keys of scenario ``table`` that the dataclass ``cls`` owns: each
    field's :func:`~impedance._params.param` (default, check, meaning and
    unit, written once beside the field), its check raising :class:`ScenarioError`;
    ``written``: keys of fields that are not params (a vector of the task's
    size), placed in field order."""
    field_of = {spec.key: name for name, spec in params(cls).items()}
    owned = {field_of[spec.key]: (key, spec) for key, spec in scenario_table(cls, table).items()}
    out: dict[str, Key] = {}
    for field in fields(cls):
        if field.name in owned:
            key, spec = owned[field.name]
            out[key] = Key(scenario_check(spec.check), spec.default, spec.description)
        elif field.name in written:
            out[field.name] = written[field.name]
    return out


def check_table(
    data: Mapping[str, Any], schema: dict[str, Any], where: str, optional: set[str]
) -> dict[str, Any]:
    """``data``, the table at the dotted ``where`` (``""``: the whole
    scenario), checked against ``schema`` with its nested tables, defaults
    filled (a new dict); a table in ``optional`` needs none of its required
    keys. Raises :class:`ScenarioError` naming the key (and, for an unknown
    one, the nearest valid key)."""
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where or 'scenario'}: expected a table, got {quote(data)}")
    unknown = [k for k in data if k not in schema]
    if unknown:
        key = unknown[0]
        near = difflib.get_close_matches(key, list(schema), n=1, cutoff=0.5)
        hint = f"; did you mean {near[0]!r}?" if near else f"; valid keys: {sorted(schema)}"
        raise ScenarioError(f"unknown key {_join(where, key)!r}{hint}")
    out: dict[str, Any] = {}
    lenient = where in optional
    for key, spec in schema.items():
        path = _join(where, key)
        if isinstance(spec, dict):
            out[key] = check_table(data.get(key, {}), spec, path, optional)
        elif key in data and not (data[key] is None and spec.default is None):
            out[key] = spec.check(data[key], path)
        elif spec.default is REQUIRED:
            if not lenient:
                raise ScenarioError(f"missing key {path!r} ({spec.doc})")
        else:
            out[key] = copy.deepcopy(spec.default)
    return out


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
