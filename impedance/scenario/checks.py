"""The checks of scenario values: each ``check(value, where)`` returns the
value (converted) or raises :class:`~impedance.errors.ScenarioError` naming
``where``, the dotted key. :func:`number`, :func:`integer` and :func:`choice`
are the shared checks of :mod:`impedance._params` (which the classes that
own parameters use too); the others check the forms a scenario writes a
value in (a vector, a gain as scalar, diagonal or matrix, a torque limit...),
which the builder then hands to those classes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .._params import Choice, Integer, Number
from .._validate import as_string, quote
from ..bounds import MAX_MAGNITUDE
from ..errors import ScenarioError

__all__ = [
    "actuator_limit",
    "axes",
    "boolean",
    "choice",
    "gain",
    "integer",
    "joint_gain",
    "limit",
    "names",
    "number",
    "number_or_vector",
    "points",
    "scenario_check",
    "string",
    "vector",
    "vector_or_default",
]

Check = Callable[[Any, str], Any]


def scenario_check(check: Callable[..., Any]) -> Check:
    """A check of :mod:`impedance._params` raising :class:`ScenarioError`."""

    def checked(value: Any, where: str) -> Any:
        return check(value, where, error=ScenarioError)

    return checked


def number(lo: float | None = None, hi: float | None = None, *, strict_lo: bool = False) -> Check:
    """A finite number in the given range, and at most
    :data:`~impedance.bounds.MAX_MAGNITUDE` in magnitude (:class:`~impedance._params.Number`)."""
    return scenario_check(Number(lo, hi, strict_lo))


def integer(lo: int, hi: int) -> Check:
    """An integer in ``[lo, hi]``."""
    return scenario_check(Integer(lo, hi))


def choice(*options: Any) -> Check:
    """One of ``options``."""
    return scenario_check(Choice(options))


def string(value: Any, where: str) -> str:
    return as_string(value, where, error=ScenarioError)


def vector(
    size: int | None = None, bound: float | None = None
) -> Callable[[Any, str], list[float]]:
    """A list of numbers (each within ``±bound`` where given); ``size=None``
    means the task dimension (checked later)."""
    entry = number(None if bound is None else -bound, bound)

    def check(value: Any, where: str) -> list[float]:
        if not isinstance(value, list) or not value:
            raise ScenarioError(f"{where}: expected a list of numbers, got {quote(value)}")
        out = [entry(v, f"{where}[{i}]") for i, v in enumerate(value)]
        if size is not None and len(out) != size:
            raise ScenarioError(f"{where}: expected {size} numbers, got {len(out)}")
        return out

    return check


def gain(value: Any, where: str) -> float | list:
    """A scalar (s I), a diagonal (list) or a matrix (list of rows)."""
    if isinstance(value, list) and value and isinstance(value[0], list):
        return [vector()(row, f"{where}[{i}]") for i, row in enumerate(value)]
    if isinstance(value, list):
        return vector()(value, where)
    return number()(value, where)


def axes(value: Any, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
        raise ScenarioError(
            f"{where}: expected a list of axis names like ['x', 'y'], got {quote(value)}"
        )
    return value


def names(value: Any, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
        raise ScenarioError(f"{where}: expected a list of joint names, got {quote(value)}")
    return value


def boolean(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(f"{where}: expected true or false, got {quote(value)}")
    return value


def limit(value: Any, where: str) -> float | list[float]:
    """A torque limit: a number >= 0 for every joint, or one per joint (checked
    against n later); 0 is no limit (a scenario is JSON, which has no inf)."""
    values = value if isinstance(value, list) else [value]
    if not values:
        raise ScenarioError(f"{where}: expected a number or one number per joint, got []")
    for i, v in enumerate(values):
        label = f"{where}[{i}]" if isinstance(value, list) else where
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v <= MAX_MAGNITUDE:
            raise ScenarioError(
                f"{label}: expected a finite number >= 0 and <= {MAX_MAGNITUDE:g} (0: no limit), "
                f"got {quote(v)}"
            )
    return [float(v) for v in values] if isinstance(value, list) else float(value)


def actuator_limit(value: Any, where: str) -> str | float | list[float]:
    """The plant's effort limit (``limits.torque``): ``"model"`` (the URDF's),
    ``"none"``, or a :func:`limit` (0: that joint unlimited, all 0: none)."""
    if isinstance(value, str):
        if value not in ("model", "none"):
            raise ScenarioError(
                f'{where}: expected "model", "none", a number or one number per joint [N m], '
                f"got {quote(value)}"
            )
        return value
    return limit(value, where)


def vector_or_default(value: Any, where: str) -> list[float]:
    """A list of numbers, or ``[]`` for "the default" (documented per key)."""
    if value == []:
        return []
    return vector()(value, where)


def joint_gain(value: Any, where: str) -> float | list[float]:
    """A scalar (every joint) or one number per joint (checked against n later)."""
    if isinstance(value, list):
        return vector()(value, where)
    return number(0.0)(value, where)


def number_or_vector(value: Any, where: str) -> float | list[float]:
    """A scalar (every axis), or one number per task axis (checked against m later)."""
    return vector()(value, where) if isinstance(value, list) else number()(value, where)


def points(value: Any, where: str) -> list[list[float]]:
    """A list of points, each a list of numbers (their length is the task's, checked later)."""
    if not isinstance(value, list) or not value:
        raise ScenarioError(
            f"{where}: expected a list of points (lists of numbers), got {quote(value)}"
        )
    return [vector()(point, f"{where}[{i}]") for i, point in enumerate(value)]
