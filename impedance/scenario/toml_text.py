"""A scenario as TOML text, every key resolved: :func:`scenario_toml` (``impedance show``).

The text lists every key of :data:`~impedance.scenario.schema.SCHEMA` that
the scenario holds, in the schema's order, with the defaults filled in and
each key's meaning and unit as a comment; loading it gives the same scenario.
A relative URDF path that is not a bundled file is written absolute, so the
text works from any folder.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from .._version import __version__
from ..resources import urdf_dir
from .controllers import CONTROLLERS
from .scenario import Scenario
from .schema import SCHEMA, Key

__all__ = ["scenario_toml"]

COMMENT_COLUMN = 32
"""Comments start at this column (as in the bundled files), or after the value."""


def scenario_toml(scenario: Scenario) -> str:
    """``scenario`` as TOML text (see the module docstring); ends with a newline."""
    data: dict[str, Any] = json.loads(json.dumps(scenario.data))  # a copy to edit
    robot = data["robot"]
    if robot["urdf"] and not (urdf_dir() / robot["urdf"]).is_file():  # a bundled name stays one
        data["robot"]["urdf"] = str(scenario.urdf_path().resolve())
    kind = data["controller"]["kind"]
    used = set(CONTROLLERS[kind].tables) if kind in CONTROLLERS else set()
    unused = {t for entry in CONTROLLERS.values() for t in entry.tables} - used
    origin = f" from {scenario.source}" if scenario.source else ""
    lines = [
        f"# Scenario {scenario.name!r}{origin}, resolved by impedance {__version__}:",
        "# every key, defaults filled in, units in the comments. Edit it to start a new one.",
    ]
    _table(lines, data, SCHEMA, "", unused, kind)
    return "\n".join(lines).rstrip("\n") + "\n"


def _table(
    lines: list[str],
    data: Mapping[str, Any],
    schema: Mapping[str, Any],
    where: str,
    unused: set[str],
    kind: str,
) -> None:
    """The keys of one table, then its sub-tables (TOML needs that order)."""
    for key, spec in schema.items():
        if isinstance(spec, Key):
            if data.get(key) is not None:
                lines.append(_line(f"{key} = {_value(data[key])}", spec.doc))
            elif key in data:  # an optional key left out (TOML has no null)
                lines.append(f"# {key}: not set ({spec.doc})")
    for key, spec in schema.items():
        if isinstance(spec, Mapping):
            path = f"{where}.{key}" if where else key
            lines.append("")
            lines.append(f"[{path}]")
            if path in unused:
                lines.append(f"# not read by the {kind!r} controller")
            _table(lines, data.get(key, {}), spec, path, unused, kind)


def _line(text: str, comment: str) -> str:
    return f"{text.ljust(COMMENT_COLUMN - 1)} # {comment}" if comment else text


def _value(value: Any) -> str:
    """A TOML value: strings, booleans, integers, floats, lists of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"no TOML form for {type(value).__name__}")  # pragma: no cover
