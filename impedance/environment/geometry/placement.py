"""Where a surface's shape sits in the world: a rigid placement, checked once.

A :class:`Placement` maps the shape's frame to the world: a point ``x`` of the
shape's frame is ``rotation @ x + position`` in world axes. ``rotation`` is a
proper rotation (orthonormal to 1e-9, determinant +1); it may be given as a
3 x 3 matrix, or built with :meth:`Placement.from_axis`, which turns the
shape's z axis (a cylinder's or capsule's axis, a half-space's normal) onto a
world direction (the shortest rotation from the world's z).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import coal
import numpy as np

from ..._validate import as_vector, readonly
from ...bounds import MAX_LENGTH, safe_norm
from ...errors import InvalidInputError

__all__ = ["ORTHONORMAL_TOLERANCE", "Placement"]

ORTHONORMAL_TOLERANCE = 1e-9
"""Largest entry of ``RᵀR - I`` accepted in a rotation (a matrix typed with
ten digits passes; a scaled or sheared one does not)."""

KEY = "environment.pose"


@dataclass(frozen=True, eq=False)
class Placement:
    """The shape frame's ``position`` [m] (3,) and ``rotation`` (3, 3) in the world.

    Both are read-only copies; the default is the identity (the shape at the
    world's origin, its axes the world's).
    """

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self) -> None:
        position = as_vector(self.position, 3, f"{KEY}.position [m]")
        if safe_norm(position) > MAX_LENGTH:
            raise InvalidInputError(
                f"{KEY}.position [m]: {position.tolist()} is more than {MAX_LENGTH:g} m from "
                "the origin"
            )
        rotation = np.array(self.rotation, dtype=float)
        if rotation.shape != (3, 3) or not np.all(np.isfinite(rotation)):
            raise InvalidInputError(
                f"{KEY}.rotation: expected a finite 3 x 3 rotation matrix, got shape "
                f"{rotation.shape}"
            )
        error = np.max(np.abs(rotation.T @ rotation - np.eye(3)))
        if not error <= ORTHONORMAL_TOLERANCE or np.linalg.det(rotation) < 0.0:
            raise InvalidInputError(
                f"{KEY}.rotation: not a proper rotation (|RᵀR - I| = {error:.3g}, det = "
                f"{np.linalg.det(rotation):.3g}); give an orthonormal matrix with "
                "determinant +1, or an axis (Placement.from_axis)"
            )
        object.__setattr__(self, "position", readonly(position))
        object.__setattr__(self, "rotation", readonly(rotation))

    @classmethod
    def from_axis(cls, position: Any, axis: Any = (0.0, 0.0, 1.0)) -> Placement:
        """The placement at ``position`` [m] whose z axis is the unit vector along
        ``axis`` (world axes; any length > 0): the shortest rotation from the
        world's z for an axis pointing up, that after a half-turn about x for
        one pointing down."""
        a = as_vector(axis, 3, f"{KEY}.axis")
        length = safe_norm(a)
        if not length > 0.0:
            raise InvalidInputError(f"{KEY}.axis: a zero vector has no direction")
        z = a / length
        if z[2] >= 0.0:
            return cls(position, _onto(z))
        # Pointing down: a half-turn about x (e_z to -e_z), after the rotation onto
        # the mirrored axis, which points up (Rodrigues stays well conditioned).
        flip = np.diag([1.0, -1.0, -1.0])
        return cls(position, flip @ _onto(flip @ z))

    def transform(self) -> coal.Transform3s:
        """This placement as a new coal transform."""
        return coal.Transform3s(np.array(self.rotation), np.array(self.position))

    def to_world(self, x: np.ndarray) -> np.ndarray:
        """Points ``x`` (..., 3) of the shape's frame in world axes [m]."""
        return np.asarray(x) @ self.rotation.T + self.position

    def as_dict(self) -> dict[str, Any]:
        return {"position": self.position.tolist(), "rotation": self.rotation.tolist()}


def _onto(z: np.ndarray) -> np.ndarray:
    """The shortest rotation taking e_z onto the unit vector ``z`` (z[2] >= 0):
    Rodrigues' formula about ``e_z × z``."""
    v = np.array([-z[1], z[0], 0.0])
    skew = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + skew + skew @ skew / (1.0 + z[2])
