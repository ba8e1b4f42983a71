"""Inverse kinematics by damped Gauss-Newton steps, and its front end.

* A square position task (m = n, the paper's arm): :func:`solve` from a fan
  of seeds (:func:`seeds`), the solution chosen by the sign of the last joint.
* Any other task (redundant, m < n, or a pose): :func:`posture_newton` from
  the rest posture, with the task error as a residual and the redundancy
  resolved towards the rest posture in a metric ``W``: the Euclidean one
  (``W = I``: the posture nearest the rest posture in joint angles,
  ``(I - J⁺ J)(q_rest - q) = 0``) or the inertia ``W = M`` (the dynamically
  consistent ``N (q_rest - q) = 0``, ``N = I - J̄ J``, ``J̄ = M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹``).
  Either fixed point is where the posture task of
  :mod:`impedance.control.posture` of the same weighting is at rest, so a run
  that starts there has no null-space transient.

The solvers are plain functions of the robot's kinematics (passed in as
callables). :func:`inverse_kinematics` is the front end of
:meth:`RobotModel.inverse_kinematics <impedance.model.robot.RobotModel.inverse_kinematics>`
(and, through it, of the initial state and the path check): it checks the
inputs with the robot's validators (an :class:`IKRobot`), chooses the solver and
raises :class:`~impedance.errors.WorkspaceError` for a target it cannot reach.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv
from scipy.linalg.lapack import dposv as _dposv

from ..errors import InvalidInputError, WorkspaceError
from .orientation import check_rotation
from .task import TaskSpace

__all__ = [
    "MAX_JOINT_STEP",
    "POSTURE_TOLERANCE",
    "IKRobot",
    "TaskKinematics",
    "inverse_kinematics",
    "newton",
    "posture_newton",
    "seeds",
    "solve",
]

MAX_JOINT_STEP = 0.5
"""Largest change of one joint in one Newton step [rad]."""

POSTURE_TOLERANCE = 1e-9
""":func:`posture_newton` stops when the null-space step towards the rest posture
is below this [rad] (and the task error below its tolerance)."""

PositionAndJacobian = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
Position = Callable[[np.ndarray], np.ndarray]
Residual = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
InverseMetric = Callable[[np.ndarray], np.ndarray]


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


def posture_newton(
    residual: Residual,
    inverse_metric: InverseMetric | None,
    q: np.ndarray,
    rest: np.ndarray,
    tol: float,
    max_iter: int,
    *,
    posture_tol: float = POSTURE_TOLERANCE,
) -> tuple[np.ndarray, float]:
    """Damped Newton from ``q`` [rad] on ``residual(q) = (err, J)``: each step
    ``J̄ err + N (rest - q)`` (module docstring), each joint's step clipped to
    :data:`MAX_JOINT_STEP`; ``J̄ = W⁻¹ Jᵀ (J W⁻¹ Jᵀ)⁻¹`` and ``N = I - J̄ J`` from
    ``inverse_metric(q) = W⁻¹`` (``None``: ``W = I``). This is the Gauss-Newton
    step of ``min ½ |q - rest|²_W`` subject to the task (the KKT system with
    ``W`` frozen): the task error converges quadratically, the null-space part
    linearly (the constraint's curvature is left out), so once the null-space
    step is below ``posture_tol`` only task steps are taken.
    ``err`` is the task error (m,), zero at the solution (target minus position
    [m], then for a pose the orientation error [rad]), ``J`` its Jacobian
    (m, n). Stops when ``|err| <= tol`` and the null-space step is at most
    ``posture_tol`` [rad]. Returns the joint angles (not wrapped: joint limits
    say which angles are valid) and the final ``|err|``."""
    q = np.array(q, dtype=float)
    m = None
    miss = math.inf
    for _ in range(max_iter):
        err, J = residual(q)
        miss = math.sqrt(err @ err)
        m = len(err) if m is None else m
        JM = J if inverse_metric is None else J @ inverse_metric(q)
        # Λ = (J M⁻¹ Jᵀ)⁻¹ applied to [err, J (rest - q)] in one Cholesky solve. No
        # ridge: a damped N would not be a null-space projector, and its leak into the
        # task (ridge x Λ J (rest - q)) would floor the error. A singular J ends the search.
        away = rest - q
        rhs = np.column_stack([err, J @ away])
        solved, info = _dposv(JM @ J.T, rhs, lower=1)[1:]
        if info != 0:
            break
        task_step = JM.T @ solved[:, 0]  # J̄ err
        null_step = away - JM.T @ solved[:, 1]  # N (rest - q)
        resolved = math.sqrt(null_step @ null_step) <= posture_tol
        if miss <= tol and resolved:
            break
        step = task_step if resolved else task_step + null_step
        q += np.maximum(np.minimum(step, MAX_JOINT_STEP), -MAX_JOINT_STEP)
    err, _ = residual(q)
    return q, math.sqrt(err @ err)


class TaskKinematics(Protocol):
    """The unchecked kinematics the front end calls (an
    :class:`~impedance.model.evaluator.Evaluator` has them)."""

    def position(self, q: np.ndarray) -> np.ndarray: ...
    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...
    def task_error(
        self, q: np.ndarray, target: np.ndarray, rotation: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]: ...
    def inverse_mass_matrix(self, q: np.ndarray) -> np.ndarray: ...


class IKRobot(Protocol):
    """What the front end asks of the robot (a
    :class:`~impedance.model.robot.RobotModel` has it): its label, sizes, task,
    reference posture, validators and joint limits."""

    @property
    def name(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def task_dim(self) -> int: ...
    @property
    def task(self) -> TaskSpace: ...
    @property
    def reference_posture(self) -> np.ndarray: ...
    def check_q(self, q: Any, name: str = ...) -> np.ndarray: ...
    def check_r(self, r: Any, name: str = ...) -> np.ndarray: ...
    def limit_violations(self, q: Any) -> list[str]: ...


def inverse_kinematics(
    robot: IKRobot,
    kinematics: TaskKinematics,
    r: Any,
    elbow: int = +1,
    *,
    q_guess: Any = None,
    orientation: Any = None,
    rest: Any = None,
    tol: float = 1e-12,
    max_iter: int | None = None,
    posture_tol: float = POSTURE_TOLERANCE,
    inertia_weighted: bool = False,
) -> np.ndarray:
    """Joint positions [rad] that put ``robot``'s task frame at ``r`` [m] (and, for
    a pose task, at the rotation ``orientation``, a 3 x 3 matrix), computed with
    ``kinematics`` (the robot's evaluator); the inputs are checked with the
    robot's validators. The front end of
    :meth:`RobotModel.inverse_kinematics <impedance.model.robot.RobotModel.inverse_kinematics>`.

    * Square position task (m = n, the paper's arm): ``elbow`` (+1 or -1)
      selects the solution by the sign of the last joint angle: for the
      planar arm, +1 is the elbow solution with ``q2 > 0``
      (docs/paper-reading.md). Solved by :func:`solve` (``max_iter`` default
      100) from :func:`seeds` (or from ``q_guess``); angles are wrapped to
      [-pi, pi).
    * Redundant (m < n) or pose tasks: damped Newton from ``q_guess``
      (default ``rest``), the redundancy resolved towards ``rest`` (default
      ``robot.reference_posture``) in joint angles, or with
      ``inertia_weighted`` through the dynamically consistent null space
      (:func:`posture_newton`, ``max_iter`` default 200, to ``posture_tol``
      [rad]): the posture where a posture task of that weighting is at rest.
      ``elbow`` is checked but not used. The solution must lie within the
      joint limits.

    Raises :class:`~impedance.errors.WorkspaceError` when no solution reaches
    the target to ``tol`` ([m], and [rad] for the orientation).
    """
    name, pose = robot.name, robot.task.is_pose
    square = robot.task_dim == robot.nq and not pose
    if elbow not in (1, -1) or isinstance(elbow, bool):
        raise InvalidInputError(f"elbow must be +1 or -1, got {elbow!r}")
    target = robot.check_r(r)
    R_d = None
    if pose:
        if orientation is None:
            raise InvalidInputError(
                f"{name}: a pose task's inverse kinematics needs the target "
                "orientation (a 3 x 3 rotation matrix)"
            )
        R_d = check_rotation(orientation, "orientation")
    elif orientation is not None:
        raise InvalidInputError(
            f"{name}: orientation given for a position task (task "
            f"{robot.task.describe()}); it has no orientation rows"
        )
    if square:
        starts = (
            [robot.check_q(q_guess, "q_guess [rad]")]
            if q_guess is not None
            else seeds(robot.nq, elbow)
        )
        q, miss = solve(
            kinematics.position_and_jacobian,
            kinematics.position,
            target,
            elbow,
            starts,
            tol,
            100 if max_iter is None else max_iter,
        )
        if q is None:
            raise WorkspaceError(
                f"{name}: no inverse-kinematics solution with elbow={elbow:+d} "
                f"reaches r = {target.tolist()} [m] (closest miss {miss:.3g} m). The "
                "point is outside the workspace or on its boundary."
            )
        return q
    rest_q = robot.reference_posture if rest is None else robot.check_q(rest, "rest [rad]")
    start = rest_q if q_guess is None else robot.check_q(q_guess, "q_guess [rad]")
    q, miss = posture_newton(
        lambda q: kinematics.task_error(q, target, R_d),
        kinematics.inverse_mass_matrix if inertia_weighted else None,
        start,
        rest_q,
        tol,
        200 if max_iter is None else max_iter,
        posture_tol=posture_tol,
    )
    what = f"r = {target.tolist()} [m]" + (" with the given orientation" if pose else "")
    if not miss <= tol:
        raise WorkspaceError(
            f"{name}: inverse kinematics from the rest posture does not reach {what} "
            f"(closest miss {miss:.3g}). The point is outside the workspace, on its "
            "boundary, or far from the rest posture: move the target or the rest posture."
        )
    bad = robot.limit_violations(q)
    if bad:
        raise WorkspaceError(
            f"{name}: the inverse-kinematics solution nearest the rest posture for "
            f"{what} is outside the joint limits ({'; '.join(bad)}); move the target, or "
            "choose a rest posture nearer to it."
        )
    return q
