"""A fixed-base robot loaded into Pinocchio, seen through one task-space point.

:class:`RobotModel` evaluates the terms of the paper's eq. (1)-(3) at a state
``(q, dq)``: the joint-space dynamics ``M, C, G``, the task Jacobian ``J`` and
its time derivative ``J_dot``, the tip position ``r`` and velocity ``r_dot``,
and (via :func:`operational_space`) the operational-space terms ``M_r, C_r, G_r``.

Conventions

* ``r`` is the position [m] of the end-effector frame's origin in the world
  frame, restricted to the chosen ``task_axes`` (default ``("x", "y")``).
* ``J`` [m/rad] is made of the same rows of the frame Jacobian expressed in
  ``LOCAL_WORLD_ALIGNED`` (the frame's origin, world axes), so ``r_dot = J dq``.
* ``C`` is Pinocchio's ``computeCoriolisMatrix``, built from the Christoffel
  symbols of ``M``; this is what makes ``M_dot - 2C`` skew-symmetric
  (the paper's Property 2).
* A task-space force ``f`` [N] is the force the environment exerts on the tip,
  world axes (paper eq. (1)); it enters the joints as ``J^T f``.

The Pinocchio model is never modified after loading, and the evaluator owns its
``pinocchio.Data``. Returned arrays are fresh copies: Pinocchio's buffers are
overwritten by the next call. A ``RobotModel`` is not thread-safe (one ``Data``);
give each thread or process its own (it pickles by rebuilding).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dgesdd as _dgesdd
from scipy.linalg.lapack import dgesv as _dgesv

from ._validate import as_vector
from .errors import (
    InvalidInputError,
    ModelLoadError,
    SingularConfigurationError,
    UnknownFrameError,
    WorkspaceError,
)
from .resources import PAPER_URDF, urdf_dir

__all__ = [
    "JointSpaceTerms",
    "OperationalSpaceTerms",
    "RobotModel",
    "operational_space",
]

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

PAPER_GRAVITY = (0.0, -9.81, 0.0)
"""Gravity of the paper's Section 5 [m/s^2], world frame: 9.81 along -y."""


@dataclass(frozen=True, slots=True)
class JointSpaceTerms:
    """Eq. (1)-(2) evaluated at one state. Shapes: n joints, m task axes."""

    q: np.ndarray
    """Joint positions [rad], (n,)."""
    dq: np.ndarray
    """Joint velocities [rad/s], (n,)."""
    M: np.ndarray
    """Joint-space inertia matrix [kg m^2], (n, n), symmetric positive definite."""
    C: np.ndarray
    """Coriolis/centrifugal matrix (Christoffel symbols) [kg m^2/s], (n, n)."""
    G: np.ndarray
    """Generalised gravity torque [N m], (n,)."""
    J: np.ndarray
    """Task Jacobian [m/rad], (m, n): ``r_dot = J dq``."""
    J_dot: np.ndarray
    """Time derivative of ``J`` along ``dq`` [m/(rad s)], (m, n)."""
    r: np.ndarray
    """Tip position, world frame, task axes [m], (m,)."""
    r_dot: np.ndarray
    """Tip velocity, world frame, task axes [m/s], (m,)."""


@dataclass(frozen=True, slots=True)
class OperationalSpaceTerms:
    """The operational-space dynamics of eq. (3) (square ``J``, m = n).

    ``M_r r_ddot + C_r r_dot + G_r = J^{-T} tau + f``. The paper prints
    ``C_r q_dot``; with ``C_r`` as defined the product is ``C_r r_dot``
    (SPEC-NOTES, eq. (3)).
    """

    J_inv: np.ndarray
    """Inverse task Jacobian [rad/m], (n, n)."""
    M_r: np.ndarray
    """``J^{-T} M J^{-1}`` [kg], (n, n)."""
    C_r: np.ndarray
    """``J^{-T} (M d(J^{-1})/dt + C J^{-1})`` [kg/s], (n, n), with
    ``d(J^{-1})/dt = -J^{-1} J_dot J^{-1}``."""
    G_r: np.ndarray
    """``J^{-T} G`` [N], (n,)."""
    condition: float
    """2-norm condition number of ``J``."""


def operational_space(
    terms: JointSpaceTerms, *, max_condition: float = 1e6
) -> OperationalSpaceTerms:
    """Eq. (3): operational-space ``M_r, C_r, G_r`` from joint-space ``terms``.

    Raises :class:`InvalidInputError` when ``J`` is not square and
    :class:`SingularConfigurationError` when its condition number exceeds
    ``max_condition``.
    """
    J = terms.J
    if J.shape[0] != J.shape[1]:
        raise InvalidInputError(
            f"operational_space: needs a square task Jacobian (m = n), got J of shape {J.shape}; "
            "choose as many task axes as the robot has joints"
        )
    condition = check_invertible(J, terms.q, max_condition=max_condition)
    J_inv = np.linalg.inv(J)
    J_inv_T = J_inv.T
    dJ_inv = -J_inv @ terms.J_dot @ J_inv
    return OperationalSpaceTerms(
        J_inv=J_inv,
        M_r=J_inv_T @ terms.M @ J_inv,
        C_r=J_inv_T @ (terms.M @ dJ_inv + terms.C @ J_inv),
        G_r=J_inv_T @ terms.G,
        condition=condition,
    )


def singular_values(J: np.ndarray) -> np.ndarray:
    """Singular values of ``J``, descending; NaN when the decomposition fails.
    LAPACK's ``dgesdd`` directly: on small matrices ``numpy.linalg.svd``'s
    wrapper costs more than the decomposition (this runs once per solver step)."""
    _, sigma, _, info = _dgesdd(J, compute_uv=0)
    return sigma if info == 0 else np.full(min(J.shape), np.nan)


def _condition(sigma: np.ndarray) -> float:
    """The 2-norm condition number from descending singular values (inf when singular)."""
    return float(sigma[0] / sigma[-1]) if sigma[-1] > 0.0 else float("inf")


def check_invertible(J: np.ndarray, q: np.ndarray, *, max_condition: float = 1e6) -> float:
    """The condition number of square ``J`` at ``q``; raise when it exceeds ``max_condition``."""
    sigma = singular_values(J)
    condition = _condition(sigma)
    if not condition <= max_condition:
        raise SingularConfigurationError(
            f"task Jacobian is singular or nearly so at q = {np.round(q, 6).tolist()} [rad]: "
            f"condition number {condition:.3g} > {max_condition:.3g} "
            f"(smallest singular value {sigma[-1]:.3g} m/rad). The arm is (nearly) stretched "
            "out or folded; move the trajectory away from the workspace boundary."
        )
    return condition


class RobotModel:
    """A fixed-base Pinocchio model with one end-effector frame and task axes.

    Parameters
    ----------
    pin_model:
        A fixed-base model whose joints all have ``nq == nv``. It is copied; the
        copy is never modified after construction (gravity is set on it here).
    frame:
        Name of the end-effector frame whose origin is the task point ``r``.
    task_axes:
        World translation components that form ``r``, e.g. ``("x", "y")``.
    gravity:
        Gravity vector [m/s^2] in the world frame; ``None`` keeps the model's.
    max_condition:
        Largest condition number of ``J`` accepted where ``J^{-1}`` is needed.
    name:
        A label for messages and results.
    """

    def __init__(
        self,
        pin_model: pin.Model,
        frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | None = None,
        *,
        max_condition: float = 1e6,
        name: str | None = None,
    ) -> None:
        model = pin.Model(pin_model)
        bad = [
            f"{model.names[i]} (nq={j.nq}, nv={j.nv})"
            for i, j in enumerate(model.joints)
            if i > 0 and j.nq != j.nv
        ]
        if bad:
            raise ModelLoadError(
                f"joints with nq != nv are not supported: {', '.join(bad)}. In URDF use "
                "'revolute' joints with wide limits instead of 'continuous'."
            )
        if model.nv == 0:
            raise ModelLoadError("the model has no joints (nv = 0)")
        if not model.existFrame(frame):
            frames = ", ".join(f.name for f in model.frames)
            raise UnknownFrameError(
                f"frame {frame!r} is not in model {model.name!r}; its frames are: {frames}"
            )
        self._axes = _check_task_axes(task_axes, model.nv)
        if gravity is not None:
            g = as_vector(gravity, 3, "gravity [m/s^2]")
            model.gravity = pin.Motion(g, np.zeros(3))
        if not (isinstance(max_condition, int | float) and max_condition > 1.0):
            raise InvalidInputError(f"max_condition must be a number > 1, got {max_condition!r}")
        self._model = model
        self._data = model.createData()
        self._frame_name = frame
        self._frame_id = model.getFrameId(frame)
        self._rows = np.array([_AXIS_INDEX[a] for a in self._axes])
        first = int(self._rows[0])
        consecutive = np.array_equal(self._rows, np.arange(first, first + len(self._rows)))
        task_rows = slice(first, first + len(self._rows)) if consecutive else self._rows
        self._jacobian_rows = (task_rows, None) if model.nv == 1 else task_rows
        """The task rows of a fresh 6 x n frame Jacobian: a slice where possible,
        for a view (an index array would copy, at 1 us a call on the hot path).
        With one joint, Pinocchio's bindings return that Jacobian as a vector (6,),
        so the index also restores its column."""
        self._zero_v = np.zeros(model.nv)
        self._zero_v.flags.writeable = False
        self._max_condition = float(max_condition)
        self._name = name or model.name

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | None = None,
        **kwargs,
    ) -> RobotModel:
        """Load a fixed-base URDF (no floating root joint)."""
        path = Path(path)
        if not path.is_file():
            raise ModelLoadError(f"URDF file not found: {path}")
        try:
            model = pin.buildModelFromUrdf(str(path))
        except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
            raise ModelLoadError(f"could not parse URDF {path}: {exc}") from exc
        kwargs.setdefault("name", path.stem)
        return cls(model, frame, task_axes, gravity, **kwargs)

    @classmethod
    def paper_arm(cls, **kwargs) -> RobotModel:
        """The two-link planar arm of the paper's Section 5 (``urdf/planar_2link.urdf``):
        frame ``tip``, task axes (x, y), gravity 9.81 m/s^2 along -y."""
        kwargs.setdefault("gravity", PAPER_GRAVITY)
        return cls.from_urdf(urdf_dir() / PAPER_URDF, "tip", ("x", "y"), **kwargs)

    @classmethod
    def from_example_robot_data(
        cls,
        robot: str,
        frame: str,
        task_axes: Sequence[str],
        gravity: Sequence[float] | None = None,
        **kwargs,
    ) -> RobotModel:
        """Load a robot of ``example-robot-data`` by name, e.g.
        ``RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y", "z"))``."""
        import example_robot_data

        try:
            wrapper = example_robot_data.load(robot)
        except Exception as exc:
            raise ModelLoadError(f"example-robot-data could not load {robot!r}: {exc}") from exc
        kwargs.setdefault("name", robot)
        return cls(wrapper.model, frame, task_axes, gravity, **kwargs)

    def __reduce__(self):
        return (
            _rebuild,
            (
                self._model,
                self._frame_name,
                self._axes,
                self.gravity.tolist(),
                self._max_condition,
                self._name,
            ),
        )

    # ---------------------------------------------------------------- properties
    @property
    def pin_model(self) -> pin.Model:
        """The underlying Pinocchio model. Do not modify it."""
        return self._model

    @property
    def name(self) -> str:
        return self._name

    @property
    def nq(self) -> int:
        """Number of joints n (nq = nv)."""
        return self._model.nv

    @property
    def task_dim(self) -> int:
        """Task-space dimension m."""
        return len(self._axes)

    @property
    def task_axes(self) -> tuple[str, ...]:
        return self._axes

    @property
    def frame(self) -> str:
        """Name of the end-effector frame."""
        return self._frame_name

    @property
    def gravity(self) -> np.ndarray:
        """Gravity [m/s^2], world frame (a copy)."""
        return self._model.gravity.linear.copy()

    @property
    def max_condition(self) -> float:
        return self._max_condition

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self._model.names[1:])

    def __repr__(self) -> str:
        return (
            f"RobotModel(name={self._name!r}, n={self.nq}, frame={self._frame_name!r}, "
            f"task_axes={self._axes}, gravity={self.gravity.tolist()})"
        )

    def same_robot(self, other: RobotModel) -> bool:
        """True when ``other`` has the same Pinocchio model (kinematics, inertias,
        gravity), end-effector frame and task axes, so it computes the same values."""
        return (
            isinstance(other, RobotModel)
            and self._frame_name == other._frame_name
            and self._axes == other._axes
            and self._model == other._model
        )

    # ---------------------------------------------------------------- validation
    def check_q(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new finite vector of length n, or :class:`InvalidInputError`."""
        return as_vector(q, self.nq, f"{self._name}: {name}")

    def check_r(self, r, name: str = "r [m]") -> np.ndarray:
        """``r`` as a new finite vector of length m, or :class:`InvalidInputError`."""
        return as_vector(r, self.task_dim, f"{self._name}: {name}")

    # --------------------------------------------------------------- evaluation
    def terms(self, q, dq) -> JointSpaceTerms:
        """``M, C, G, J, J_dot, r, r_dot`` at ``(q, dq)`` (eqs. 1-2)."""
        q = self.check_q(q)
        dq = self.check_q(dq, "dq [rad/s]")
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.computeJointJacobiansTimeVariation(model, data, q, dq)
        pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._jacobian_rows]
        J_dot = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)[self._jacobian_rows]
        r = data.oMf[fid].translation[rows]
        M = pin.crba(model, data, q)  # the Python binding returns it symmetric
        C = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        G = pin.computeGeneralizedGravity(model, data, q).copy()
        return JointSpaceTerms(q=q, dq=dq, M=M, C=C, G=G, J=J, J_dot=J_dot, r=r, r_dot=J @ dq)

    def operational_terms(self, q, dq) -> OperationalSpaceTerms:
        """``M_r, C_r, G_r`` of eq. (3) at ``(q, dq)``; needs m = n and a regular ``J``."""
        return operational_space(self.terms(q, dq), max_condition=self._max_condition)

    def forward_kinematics(self, q) -> np.ndarray:
        """Tip position ``r = Phi(q)`` [m] (eq. 2), world frame, task axes."""
        return self._fk(self.check_q(q))

    def jacobian(self, q) -> np.ndarray:
        """Task Jacobian ``J(q)`` [m/rad], (m, n)."""
        q = self.check_q(q)
        J6 = pin.computeFrameJacobian(self._model, self._data, q, self._frame_id, _LWA)
        return J6[self._jacobian_rows]

    def kinematics(self, q, dq) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(r, r_dot, J, J_dot @ dq)``: what a task-space controller needs, in one pass.

        ``J_dot @ dq`` [m/s^2] is the tip's classical acceleration at zero joint
        acceleration. No validation: the caller passes float arrays of length n.
        """
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.forwardKinematics(model, data, q, dq, self._zero_v)
        r = pin.updateFramePlacement(model, data, fid).translation[rows]
        drift = pin.getFrameClassicalAcceleration(model, data, fid, _LWA).linear[rows]
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        return r, J @ dq, J, drift

    def kinematics_batch(
        self, q: np.ndarray, dq: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`kinematics` at every sample of ``q, dq`` (N, n): arrays
        ``r`` (N, m), ``r_dot`` (N, m), ``J`` (N, m, n) and ``J_dot @ dq`` (N, m)."""
        N, m = len(q), self.task_dim
        r, r_dot = np.empty((N, m)), np.empty((N, m))
        J, drift = np.empty((N, m, self.nq)), np.empty((N, m))
        for k in range(N):
            r[k], r_dot[k], J[k], drift[k] = self.kinematics(q[k], dq[k])
        return r, r_dot, J, drift

    def rnea(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """``M ddq + C dq + G`` [N m] (RNEA). No validation: the hot-path twin of
        :meth:`inverse_dynamics` for float arrays of length n."""
        return pin.rnea(self._model, self._data, q, dq, ddq).copy()

    def aba(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under joint torque ``tau`` (ABA), no contact.
        No validation: the hot-path twin of :meth:`forward_dynamics`."""
        return pin.aba(self._model, self._data, q, dq, tau).copy()

    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(r, J)`` at ``q`` in one pass. No validation (hot path)."""
        model, data, fid = self._model, self._data, self._frame_id
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        return pin.updateFramePlacement(model, data, fid).translation[self._rows], J

    def _fk(self, q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(self._model, self._data, q)
        return self._data.oMf[self._frame_id].translation[self._rows]

    def inverse_dynamics(self, q, dq, ddq) -> np.ndarray:
        """Joint torque [N m] that produces ``ddq`` at ``(q, dq)`` with no contact (RNEA):
        ``M ddq + C dq + G``."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return self.rnea(q, dq, self.check_q(ddq, "ddq [rad/s^2]"))

    def forward_dynamics(self, q, dq, tau, f=None) -> np.ndarray:
        """Joint acceleration [rad/s^2] from eq. (1), ``M ddq + C dq + G = tau + J^T f``
        (ABA), with ``f`` [N] the task-space force on the tip (world axes)."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        tau = self.check_q(tau, "tau [N m]")
        if f is not None:
            tau = tau + self.jacobian(q).T @ self.check_r(f, "f [N]")
        return self.aba(q, dq, tau)

    def kinetic_energy(self, q, dq) -> float:
        """``0.5 dq^T M dq`` [J]."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return float(pin.computeKineticEnergy(self._model, self._data, q, dq))

    def potential_energy(self, q) -> float:
        """Gravitational potential energy [J], zero at the world origin's height."""
        return float(pin.computePotentialEnergy(self._model, self._data, self.check_q(q)))

    # -------------------------------------------------------------- singularity
    def condition_number(self, q) -> float:
        """2-norm condition number of ``J(q)`` (inf at a singularity)."""
        return _condition(singular_values(self.jacobian(q)))

    def manipulability(self, q) -> float:
        """Yoshikawa's manipulability ``sqrt(det(J J^T))`` [m^m/rad^m]; 0 at a singularity."""
        J = self.jacobian(q)
        return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))

    def check_invertible(self, q) -> float:
        """Condition number of ``J(q)``; :class:`SingularConfigurationError` above
        ``max_condition``."""
        q = self.check_q(q)
        return check_invertible(self.jacobian(q), q, max_condition=self._max_condition)

    # ---------------------------------------------------------------------- IK
    def inverse_kinematics(
        self,
        r,
        elbow: int = +1,
        *,
        q_guess=None,
        tol: float = 1e-12,
        max_iter: int = 100,
    ) -> np.ndarray:
        """Joint positions [rad] that put the tip at ``r`` [m] (square task, m = n).

        ``elbow`` (+1 or -1) selects the solution by the sign of the last joint
        angle: for the planar arm, +1 is the elbow solution with ``q2 > 0`` of
        SPEC-NOTES. Solved by damped Newton iterations from a fan of seeds (or
        from ``q_guess``); angles are wrapped to [-pi, pi). Raises
        :class:`WorkspaceError` when no solution of that elbow reaches ``r`` to
        ``tol`` [m].
        """
        if self.task_dim != self.nq:
            raise InvalidInputError(
                f"inverse_kinematics needs as many task axes as joints, got m={self.task_dim}, "
                f"n={self.nq}"
            )
        if elbow not in (1, -1):
            raise InvalidInputError(f"elbow must be +1 or -1, got {elbow!r}")
        target = self.check_r(r)
        if q_guess is not None:
            seeds = [self.check_q(q_guess, "q_guess [rad]")]
        else:
            seeds = [
                np.r_[np.full(self.nq - 1, theta), elbow * 1.0]
                for theta in np.linspace(-np.pi, np.pi, 8, endpoint=False)
            ]
        best_error = np.inf
        for seed in seeds:
            q, error = self._newton_ik(target, seed, tol, max_iter)
            best_error = min(best_error, error)
            if error <= tol and np.sign(q[-1]) == elbow:
                return q
        raise WorkspaceError(
            f"{self._name}: no inverse-kinematics solution with elbow={elbow:+d} reaches "
            f"r = {target.tolist()} [m] (closest miss {best_error:.3g} m). The point is "
            "outside the workspace or on its boundary."
        )

    def _newton_ik(
        self, target: np.ndarray, q: np.ndarray, tol: float, max_iter: int
    ) -> tuple[np.ndarray, float]:
        q = q.copy()
        regulariser = 1e-10 * np.eye(self.nq)
        for _ in range(max_iter):
            r, J = self.position_and_jacobian(q)
            err = target - r
            if math.sqrt(err @ err) <= tol:
                break
            # Damped Gauss-Newton, each joint's step clipped to 0.5 rad (LAPACK
            # directly: this runs at every point of a trajectory check).
            step, info = _dgesv(J.T @ J + regulariser, J.T @ err)[2:]
            if info != 0:
                break
            q += np.maximum(np.minimum(step, 0.5), -0.5)
        q = np.mod(q + np.pi, 2.0 * np.pi) - np.pi
        err = target - self._fk(q)
        return q, math.sqrt(err @ err)


def _check_task_axes(task_axes: Sequence[str], n: int) -> tuple[str, ...]:
    if isinstance(task_axes, str):
        task_axes = tuple(task_axes)
    axes = tuple(task_axes)
    if not axes or any(a not in _AXIS_INDEX for a in axes) or len(set(axes)) != len(axes):
        raise InvalidInputError(
            f"task_axes must be distinct names among 'x', 'y', 'z', got {task_axes!r}"
        )
    if len(axes) > n:
        raise InvalidInputError(
            f"task_axes {axes} has {len(axes)} axes but the robot has only {n} joints"
        )
    return axes


def _rebuild(model, frame, axes, gravity, max_condition, name) -> RobotModel:
    return RobotModel(model, frame, axes, gravity, max_condition=max_condition, name=name)
