"""Inverse kinematics of a square task (m = n) by damped Gauss-Newton steps.

Plain functions of the robot's kinematics (passed in as callables), used by
:meth:`RobotModel.inverse_kinematics <impedance.model.robot.RobotModel.inverse_kinematics>`
and, through it, by the initial state and the path check.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv

__all__ = ["MAX_JOINT_STEP", "newton", "seeds"]

MAX_JOINT_STEP = 0.5
"""Largest change of one joint in one Newton step [rad]."""

PositionAndJacobian = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
Position = Callable[[np.ndarray], np.ndarray]


def seeds(n: int, elbow: int, count: int = 8) -> list[np.ndarray]:
    """A fan of starting points: every joint but the last at one of ``count``
    angles around the circle, the last at ``elbow`` (+1 or -1) rad."""
    return [
        np.r_[np.full(n - 1, theta), elbow * 1.0]
        for theta in np.linspace(-np.pi, np.pi, count, endpoint=False)
    ]


def newton(
    position_and_jacobian: PositionAndJacobian,
    position: Position,
    target: np.ndarray,
    q: np.ndarray,
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray, float]:
    """Damped Gauss-Newton from ``q`` towards the tip position ``target`` [m]:
    ``(J^T J + 1e-10 I) step = J^T (target - r)``, each joint's step clipped to
    :data:`MAX_JOINT_STEP`. Returns the joint angles wrapped to [-pi, pi) and
    their distance to ``target`` [m]."""
    q = q.copy()
    regulariser = 1e-10 * np.eye(len(q))
    for _ in range(max_iter):
        r, J = position_and_jacobian(q)
        err = target - r
        if math.sqrt(err @ err) <= tol:
            break
        # LAPACK directly: this runs at every point of a trajectory check.
        step, info = _dgesv(J.T @ J + regulariser, J.T @ err)[2:]
        if info != 0:
            break
        q += np.maximum(np.minimum(step, MAX_JOINT_STEP), -MAX_JOINT_STEP)
    q = np.mod(q + np.pi, 2.0 * np.pi) - np.pi
    err = target - position(q)
    return q, math.sqrt(err @ err)


def solve(
    position_and_jacobian: PositionAndJacobian,
    position: Position,
    target: np.ndarray,
    elbow: int,
    starts: Sequence[np.ndarray],
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray | None, float]:
    """The first solution from ``starts`` that reaches ``target`` to ``tol`` [m]
    with the last joint's sign equal to ``elbow``, and the closest miss [m]
    (``None`` when no start gives one)."""
    best_error = math.inf
    for start in starts:
        q, error = newton(position_and_jacobian, position, target, start, tol, max_iter)
        best_error = min(best_error, error)
        if error <= tol and np.sign(q[-1]) == elbow:
            return q, error
    return None, best_error
