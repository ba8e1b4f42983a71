"""The contact protocol, and the paper's contact of eq. (5): what the
environment pushes on the tip with.

The contact acts on the plant and is what the controller measures; forces are
the forces the environment exerts on the tip [N], world axes. Besides the
paper's bilateral spring (:class:`LinearContact`) the environment layer has a
surface that only pushes (:class:`~impedance.environment.plane.UnilateralPlane`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validate import as_matrix, check_magnitude, check_positive_definite, readonly
from ..errors import InvalidInputError
from ..model.trajectory import Trajectory, trajectory_position

__all__ = ["Contact", "LinearContact", "describe_trajectory"]


@runtime_checkable
class Contact(Protocol):
    """A contact model: the force [N] on the tip at time(s) ``t`` [s], tip
    position(s) ``r`` [m] and velocity(ies) ``dr`` [m/s], of ``dim``
    components; the constraint's rest position ``r_e(t)`` [m] (what results
    record and the viewer draws); ``as_dict`` describes it (JSON-friendly).

    A contact whose force switches (``unilateral`` true: a surface that only
    pushes) also gives a signed ``gap(t, r, dr)`` [m], negative exactly while
    the surface pushes, whose zeros are the only points where the force is not
    smooth; the simulator locates them as events and, between two of them,
    integrates ``force(t, r, dr, touching)`` on one smooth branch (``touching``
    true or false). ``touching=None`` is the physical force. A contact that is
    always engaged and smooth (eq. 5) has ``unilateral`` false, ignores
    ``touching`` and has no events (its ``gap`` is never called).
    """

    @property
    def dim(self) -> int: ...

    @property
    def unilateral(self) -> bool: ...

    def force(
        self, t: float | np.ndarray, r: np.ndarray, dr: np.ndarray, touching: Any = None
    ) -> np.ndarray: ...

    def gap(self, t: float | np.ndarray, r: np.ndarray, dr: np.ndarray) -> Any: ...

    def rest_position(self, t: float | np.ndarray) -> np.ndarray: ...

    def as_dict(self) -> dict[str, Any]: ...


@dataclass(frozen=True, eq=False)
class LinearContact:
    """Eq. (5): ``f = K_e (r_e(t) - r)``, a linear spring to a moving rest point.

    ``stiffness`` ``K_e`` [N/m] is a scalar (``K_e I``), a diagonal or an m x m
    symmetric positive definite matrix; ``rest`` is the trajectory ``r_e(t)``.
    As in the paper the spring acts in every direction (bilateral contact): it
    pulls as readily as it pushes, never switches, and has no events.
    """

    stiffness: np.ndarray
    rest: Trajectory

    unilateral = False
    """The spring never switches: no contact events."""

    def __post_init__(self) -> None:
        if not isinstance(self.rest, Trajectory):
            raise InvalidInputError(f"rest must be a Trajectory, got {type(self.rest).__name__}")
        K_e = as_matrix(self.stiffness, self.rest.dim, "K_e [N/m]")
        check_magnitude(K_e, "K_e [N/m]")
        check_positive_definite(K_e, "K_e [N/m]")
        object.__setattr__(self, "stiffness", readonly(K_e))

    @property
    def dim(self) -> int:
        return self.rest.dim

    def force(
        self, t: float | np.ndarray, r: np.ndarray, dr: Any = None, touching: Any = None
    ) -> np.ndarray:
        """Contact force on the tip [N] at time(s) ``t`` and tip position(s) ``r`` [m];
        it does not depend on the velocity ``dr`` or on ``touching``."""
        return (trajectory_position(self.rest, t) - r) @ self.stiffness.T

    def gap(self, t: float | np.ndarray, r: np.ndarray, dr: Any = None) -> Any:
        """Always in contact: ``-inf`` (never called by the simulator, which
        reads ``unilateral``)."""
        return np.full(np.shape(r)[:-1], -np.inf)

    def rest_position(self, t: float | np.ndarray) -> np.ndarray:
        """The spring's rest point ``r_e(t)`` [m]."""
        return self.rest.evaluate(t).p

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "linear_spring", "stiffness": K_e, "rest": r_e(t)}`` (JSON-friendly)."""
        return {
            "kind": "linear_spring",
            "stiffness": self.stiffness.tolist(),
            "rest": describe_trajectory(self.rest),
        }


def describe_trajectory(trajectory: Trajectory) -> dict[str, Any]:
    """A trajectory's ``as_dict()``, or ``{"kind": <its class name>}`` when it has none."""
    describe = getattr(trajectory, "as_dict", None)
    return describe() if callable(describe) else {"kind": type(trajectory).__name__}
