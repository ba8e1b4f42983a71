"""Parameters written once: a dataclass field's default, unit, meaning, check
and scenario key, side by side (:func:`param`).

A class that owns parameters of a scenario declares each as::

    horizon: float = param(10.0, Number(0.0, strict_low=True), "", unit="[s]",
                           key="simulation.horizon")

which is a :func:`dataclasses.field` whose ``metadata`` holds a :class:`Param`.
Its ``__post_init__`` calls :func:`check_fields` (every field's check, with
the unit in the message and the class's own error), and the scenario schema
(:mod:`impedance.scenario.schema`) reads :func:`scenario_table` to make the
keys of a table: the same default and check (raising
:class:`~impedance.errors.ScenarioError`), its documentation ``doc`` followed
by the unit. :func:`scenario_arguments` takes a class's arguments back out of
validated scenario data by the same keys. The checks are the package's shared
validators (:mod:`impedance._validate`) as small callable objects
(:class:`Number`, :class:`Integer`, :class:`Choice`), so a check is data that
reads the same in both places.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ._validate import Error, as_choice, as_integer, as_number
from .bounds import MAX_MAGNITUDE
from .errors import InvalidInputError

__all__ = [
    "PARAM",
    "Choice",
    "Integer",
    "Number",
    "Param",
    "check_fields",
    "param",
    "params",
    "scenario_arguments",
    "scenario_table",
]

PARAM = "impedance.param"
"""The key of a field's ``metadata`` that holds its :class:`Param`."""


@dataclass(frozen=True)
class Number:
    """A finite real number in ``[low, high]`` (``(low, high]`` with
    ``strict_low``), and at most :data:`~impedance.bounds.MAX_MAGNITUDE` in
    magnitude (so that no product of two overflows)."""

    low: float | None = None
    high: float | None = None
    strict_low: bool = False

    def __call__(
        self, value: Any, where: str, *, error: Error = InvalidInputError, unit: str = ""
    ) -> float:
        number = as_number(
            value,
            where,
            low=self.low,
            high=self.high,
            strict_low=self.strict_low,
            unit=unit,
            error=error,
        )
        if abs(number) > MAX_MAGNITUDE:
            low = (
                f"{'>' if self.strict_low else '>='} {self.low:g}"
                if self.low is not None
                else f">= {-MAX_MAGNITUDE:g}"
            )
            suffix = f" {unit}" if unit else ""
            raise error(
                f"{where}: must be {low} and <= {MAX_MAGNITUDE:g}{suffix} "
                f"(impedance.bounds.MAX_MAGNITUDE), got {number:g}"
            )
        return number


@dataclass(frozen=True)
class Integer:
    """An integer (not a bool) in ``[low, high]``."""

    low: int | None = None
    high: int | None = None

    def __call__(
        self, value: Any, where: str, *, error: Error = InvalidInputError, unit: str = ""
    ) -> int:
        return as_integer(value, where, low=self.low, high=self.high, error=error)


@dataclass(frozen=True)
class Choice:
    """One of ``options``."""

    options: tuple[Any, ...]

    def __call__(
        self, value: Any, where: str, *, error: Error = InvalidInputError, unit: str = ""
    ) -> Any:
        return as_choice(value, where, self.options, error=error)


Check = Callable[..., Any]
"""``check(value, where, *, error, unit)``: the value, converted, or ``error``
naming ``where`` (with ``unit`` in the message where given)."""


@dataclass(frozen=True)
class Param:
    """One parameter: its scenario key, default, check, meaning and unit."""

    key: str
    """The dotted scenario key, e.g. ``"simulation.horizon"`` (names it in messages)."""
    default: Any
    check: Check
    doc: str
    """What it is, for the schema and ``impedance show`` (the unit follows)."""
    unit: str = ""
    """E.g. ``"[s]"``; ``""`` for a pure number or a choice."""

    @property
    def description(self) -> str:
        """``doc`` and ``unit``, as the scenario schema documents the key."""
        return f"{self.doc} {self.unit}".strip()


def param(default: Any, check: Check, doc: str, *, unit: str = "", key: str) -> Any:
    """A dataclass field with ``default`` whose :class:`Param` (``metadata[PARAM]``)
    holds the rest. Typed ``Any`` so that ``x: float = param(...)`` type-checks."""
    return dataclasses.field(
        default=default, metadata={PARAM: Param(key, default, check, doc, unit)}
    )


def params(cls: Any) -> dict[str, Param]:
    """The :class:`Param` of every field of the dataclass ``cls`` that has one,
    by field name, in field order."""
    return {f.name: f.metadata[PARAM] for f in dataclasses.fields(cls) if PARAM in f.metadata}


def check_fields(obj: Any, *, error: Error = InvalidInputError) -> None:
    """Run every parameter's check on the (frozen) dataclass ``obj``, naming
    the scenario key and unit, and store the converted values (e.g. an
    ``int`` given for a float becomes a ``float``)."""
    for name, spec in params(type(obj)).items():
        value = spec.check(getattr(obj, name), spec.key, error=error, unit=spec.unit)
        object.__setattr__(obj, name, value)


def scenario_table(cls: Any, table: str) -> dict[str, Param]:
    """The parameters of ``cls`` whose keys are in the scenario table ``table``
    (dotted, e.g. ``"controller.adaptation"``), by their key there."""
    prefix = f"{table}."
    return {
        spec.key[len(prefix) :]: spec
        for spec in params(cls).values()
        if spec.key.startswith(prefix) and "." not in spec.key[len(prefix) :]
    }


def scenario_arguments(cls: Any, data: Mapping[str, Any]) -> dict[str, Any]:
    """The keyword arguments of ``cls`` from validated scenario ``data`` (nested
    tables), by each parameter's key; a key the data lacks is left out (its
    field's default applies)."""
    out: dict[str, Any] = {}
    for name, spec in params(cls).items():
        node: Any = data
        for part in spec.key.split("."):
            node = node.get(part, _MISSING) if isinstance(node, Mapping) else _MISSING
        if node is not _MISSING:
            out[name] = node
    return out


_MISSING = object()
