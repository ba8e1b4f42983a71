"""A sweep's grid from the command line: ``--grid key=v1,v2,...``."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ...errors import ScenarioError
from ...scenario.scenario import parse_value

__all__ = ["parse_grid"]


def _finite(value: Any) -> bool:
    """False when ``value`` is, or holds (in nested lists and tables), nan or inf."""
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    return True


def _split_values(text: str) -> list[str]:
    """Split ``text`` at the commas outside brackets and quotes: ``1,[2, 3],"a,b"``
    gives ``["1", "[2, 3]", '"a,b"']``."""
    parts, depth, quote, start = [], 0, "", 0
    for i, char in enumerate(text):
        if quote:
            quote = "" if char == quote else quote
        elif char in "\"'":
            quote = char
        elif char in "[{":
            depth += 1
        elif char in "]}":
            depth -= 1
        elif char == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts]


def parse_grid(items: Sequence[str]) -> dict[str, list[Any]]:
    """``["key=v1,v2,...", ...]`` (the command line's ``--grid``) as a grid dict.

    Values parse like ``--set`` values (:func:`~impedance.scenario.parse_value`);
    commas inside brackets or quotes do not split (``sensor.bias=[0, 0],[1, -1]``).
    Raises :class:`ScenarioError` for a missing ``=``, an empty value, a key
    given twice or a value that is not finite (``nan``, ``inf``).
    """
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ScenarioError(
                f"--grid expects key=v1,v2,... (e.g. mismatch.mass_scale=0.5,1,2), got {item!r}"
            )
        if key in grid:
            raise ScenarioError(f"--grid {key} given twice; list all its values in one --grid")
        values = _split_values(text)
        if not any(values):
            raise ScenarioError(f"--grid {key}= has no values; give key=v1,v2,...")
        if not all(values):
            raise ScenarioError(f"--grid {item!r}: empty value (two commas in a row?)")
        parsed = [parse_value(v) for v in values]
        bad = [v for v in parsed if not _finite(v)]
        if bad:
            raise ScenarioError(
                f"--grid {key}: values must be finite numbers, got {bad[0]!r} (nan or inf)"
            )
        grid[key] = parsed
    return grid
