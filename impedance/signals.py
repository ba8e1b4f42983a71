"""What a named time series holds: its unit, label and shape kind.

Used by the result container for the plant's signals and by every controller
for the diagnostics it records, so that both are described the same way
(CSV headers, plot labels, ``meta.json``).

Shape kinds, for ``N`` samples, ``n`` joints and ``m`` task axes:
``"time"`` (N,), ``"scalar"`` (N,), ``"joint"`` (N, n), ``"task"`` (N, m),
``"task_matrix"`` (N, m, m), ``"vector"`` (N, k) for any other length ``k``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["KINDS", "SignalSpec", "expected_shape"]

Kind = Literal["time", "scalar", "joint", "task", "task_matrix", "vector"]

KINDS: tuple[str, ...] = ("time", "scalar", "joint", "task", "task_matrix", "vector")
"""Every shape kind of :class:`SignalSpec`."""


@dataclass(frozen=True, slots=True)
class SignalSpec:
    """The unit, label and shape kind of one time series."""

    unit: str
    """SI unit, e.g. ``"m/s"``; ``""`` for a quantity whose unit depends on the gains."""
    label: str
    """Human-readable name, e.g. ``"tip position"``."""
    kind: Kind
    """Shape kind (see the module docstring)."""

    def as_dict(self) -> dict[str, str]:
        return {"unit": self.unit, "label": self.label, "kind": self.kind}


def expected_shape(kind: str, N: int, n: int, m: int, k: int | None = None) -> tuple[int, ...]:
    """The array shape of a signal of ``kind``: ``k`` is the length of a ``"vector"``."""
    shapes: dict[str, tuple[int, ...]] = {
        "time": (N,),
        "scalar": (N,),
        "joint": (N, n),
        "task": (N, m),
        "task_matrix": (N, m, m),
    }
    if kind == "vector":
        if k is None:
            raise ValueError("a 'vector' signal needs its length k")
        return (N, k)
    return shapes[kind]
