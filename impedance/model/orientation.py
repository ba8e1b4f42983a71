"""The orientation error of a pose task, on SO(3): :func:`orientation_error`.

For a frame of rotation ``R`` (frame axes in world axes) and a target
rotation ``R_d``, the error is the rotation vector [rad] of ``R_d Rᵀ``::

    e_R = log3(R_d Rᵀ)                        (world axes, |e_R| in [0, pi])

the axis-angle of the rotation that takes the frame onto its target, in world
axes, so that it sits beside the angular rows of the ``LOCAL_WORLD_ALIGNED``
Jacobian (``ω = J_ω q̇``, world axes). For small errors ``ė_R ≈ ω_d - ω``,
and a stiffness on ``e_R`` with a damping on ``ω_d - ω`` is a rotational
spring and damper (:mod:`impedance.control.orientation`).

Why the matrix logarithm (Pinocchio's ``log3``) and not a quaternion
difference: ``R`` and ``R_d`` are rotation matrices, which have no sign; a
quaternion ``q`` and ``-q`` are the same rotation, and an error formed from
quaternion components flips sign when one of them crosses ``w = 0`` (the
frame or the target turned by pi from the reference). ``log3`` depends on
the matrices only, is continuous wherever the error's angle is below pi, and
Pinocchio's implementation stays accurate up to pi (the axis is then taken
from the symmetric part of ``R_d Rᵀ``). At exactly pi the axis sign is a
choice (both rotations by pi are the same): the error's magnitude is pi
either way.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from .._validate import as_vector
from ..errors import InvalidInputError

__all__ = [
    "check_rotation",
    "orientation_error",
    "orientation_error_batch",
    "rotation_from_rpy",
    "rpy_from_rotation",
]

ORTHONORMAL_TOLERANCE = 1e-9
"""Largest ``|Rᵀ R - I|`` (entrywise) accepted for a rotation matrix."""


def orientation_error(R_d: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``log3(R_d Rᵀ)`` [rad], world axes (module docstring). No validation:
    the hot path of a pose task; :func:`check_rotation` checks a matrix."""
    return pin.log3(R_d @ R.T)


def orientation_error_batch(R_d: np.ndarray, R: np.ndarray) -> np.ndarray:
    """:func:`orientation_error` at every sample of ``R`` (N, 3, 3): (N, 3) [rad]."""
    out = np.empty((len(R), 3))
    for k, R_k in enumerate(R):
        out[k] = pin.log3(R_d @ R_k.T)
    return out


def rotation_from_rpy(rpy: Any, name: str = "rpy [rad]") -> np.ndarray:
    """The rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` of ``rpy = (roll, pitch, yaw)``
    [rad] (fixed world axes x, then y, then z; Pinocchio's ``rpyToMatrix``)."""
    return np.asarray(pin.rpy.rpyToMatrix(as_vector(rpy, 3, name)), dtype=float)


def rpy_from_rotation(R: np.ndarray) -> np.ndarray:
    """``(roll, pitch, yaw)`` [rad] of a rotation matrix, inverse of :func:`rotation_from_rpy`."""
    return np.asarray(pin.rpy.matrixToRpy(check_rotation(R)), dtype=float)


def check_rotation(R: Any, name: str = "rotation") -> np.ndarray:
    """``R`` as a new 3 x 3 rotation matrix (orthonormal, determinant +1), or
    :class:`InvalidInputError`."""
    try:
        M = np.array(R, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name}: expected a 3 x 3 rotation matrix, got {R!r}") from None
    if M.shape != (3, 3) or not np.all(np.isfinite(M)):
        raise InvalidInputError(f"{name}: expected a finite 3 x 3 matrix, got shape {M.shape}")
    if np.max(np.abs(M.T @ M - np.eye(3))) > ORTHONORMAL_TOLERANCE or np.linalg.det(M) <= 0.0:
        raise InvalidInputError(
            f"{name}: not a rotation matrix (orthonormal with determinant +1): {M.tolist()}"
        )
    return M
