"""The contact model of eq. (5): what the environment pushes on the tip with.

The contact acts on the plant and is what the controller measures; forces are
the forces the environment exerts on the tip [N], world axes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validate import as_matrix, check_positive_definite, readonly
from ..errors import InvalidInputError
from ..model.trajectory import Trajectory

__all__ = ["Contact", "LinearContact"]


@runtime_checkable
class Contact(Protocol):
    """A contact model: the force [N] on the tip at time(s) ``t`` and tip
    position(s) ``r`` [m], of ``dim`` components; the constraint's rest
    position ``r_e(t)`` [m] (what results record and the viewer draws);
    ``as_dict`` describes it (JSON-friendly)."""

    @property
    def dim(self) -> int: ...

    def force(self, t: float | np.ndarray, r: np.ndarray) -> np.ndarray: ...

    def rest_position(self, t: float | np.ndarray) -> np.ndarray: ...

    def as_dict(self) -> dict[str, Any]: ...


@dataclass(frozen=True, eq=False)
class LinearContact:
    """Eq. (5): ``f = K_e (r_e(t) - r)``, a linear spring to a moving rest point.

    ``stiffness`` ``K_e`` [N/m] is a scalar (``K_e I``), a diagonal or an m x m
    symmetric positive definite matrix; ``rest`` is the trajectory ``r_e(t)``.
    As in the paper the spring acts in every direction (bilateral contact).
    """

    stiffness: np.ndarray
    rest: Trajectory

    def __post_init__(self) -> None:
        if not isinstance(self.rest, Trajectory):
            raise InvalidInputError(f"rest must be a Trajectory, got {type(self.rest).__name__}")
        K_e = as_matrix(self.stiffness, self.rest.dim, "K_e [N/m]")
        check_positive_definite(K_e, "K_e [N/m]")
        object.__setattr__(self, "stiffness", readonly(K_e))

    @property
    def dim(self) -> int:
        return self.rest.dim

    def force(self, t: float | np.ndarray, r: np.ndarray) -> np.ndarray:
        """Contact force on the tip [N] at time(s) ``t`` and tip position(s) ``r`` [m]."""
        return (self.rest.evaluate(t).p - r) @ self.stiffness.T

    def rest_position(self, t: float | np.ndarray) -> np.ndarray:
        """The spring's rest point ``r_e(t)`` [m]."""
        return self.rest.evaluate(t).p

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "linear_spring", "stiffness": K_e, "rest": r_e(t)}`` (JSON-friendly)."""
        describe = getattr(self.rest, "as_dict", None)
        return {
            "kind": "linear_spring",
            "stiffness": self.stiffness.tolist(),
            "rest": describe() if callable(describe) else {"kind": type(self.rest).__name__},
        }
