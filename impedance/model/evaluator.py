"""Pinocchio's algorithms on one robot model, seen through one task frame.

An :class:`Evaluator` owns a ``pinocchio.Data`` made for one ``pinocchio.Model``
and evaluates, at a state ``(q, dq)``, the terms of the paper's eqs. (1)-(2):
the joint-space dynamics ``M, C, G``, the task Jacobian ``J`` and its time
derivative ``dJ``, the tip position ``r`` and velocity ``dr``, the inverse and
forward dynamics (RNEA, ABA), the energies, and the task error that inverse
kinematics drives to zero. Pinocchio's rule: algorithms never change the
model; each evaluator owns its data. Nothing here validates (these are the hot
paths): the caller passes float arrays of length n.
:class:`~impedance.model.robot.RobotModel` holds one evaluator and checks the
inputs of its public entry points.

Conventions

* The task is a :class:`~impedance.model.task.TaskSpace`: the frame's
  translation along ``task_axes`` (a position task), or its whole pose
  (translation along x, y, z, then orientation).
* ``r`` is the position [m] of the task frame's origin in the world frame,
  restricted to the task's translation axes (``task_dim`` of them).
* ``J`` is made of the task's rows of the frame Jacobian expressed in
  ``LOCAL_WORLD_ALIGNED`` (the frame's origin, world axes): translation rows
  [m/rad], so ``dr = J[:task_dim] dq``, then, for a pose, angular rows
  [rad/rad] giving the frame's angular velocity in world axes (m rows, m <= n).
* ``C`` is Pinocchio's ``computeCoriolisMatrix``, built from the Christoffel
  symbols of ``M``; this is what makes ``dM - 2C`` skew-symmetric
  (the paper's Property 2).

Returned arrays are fresh: Pinocchio's buffers are overwritten by the next
call, so what a caller keeps is a copy (or a new array Pinocchio's bindings
made). An evaluator is not thread-safe (one ``Data``): give each thread its own.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .task import TaskSpace
from .terms import JointSpaceTerms

__all__ = ["Evaluator", "Kinematics"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

Kinematics = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""``(r, dr, J, dJ @ dq, R)`` of :meth:`Evaluator.kinematics`."""


class Evaluator:
    """Pinocchio's algorithms on ``model`` at the frame ``frame_id`` for ``task``.

    ``model`` is not copied and never modified: the caller keeps it unchanged
    (a :class:`~impedance.model.robot.RobotModel` passes its private copy). The
    evaluator creates its own ``pinocchio.Data`` and shares it with no one.
    """

    __slots__ = (
        "_data",
        "_frame_id",
        "_jacobian_rows",
        "_model",
        "_pose",
        "_rows",
        "_task",
        "_translation",
        "_zero_v",
    )

    def __init__(self, model: pin.Model, frame_id: int, task: TaskSpace) -> None:
        self._model = model
        self._data = model.createData()
        self._frame_id = frame_id
        self._task = task
        self._rows = task.translation_rows
        task_rows = task.row_index()
        self._jacobian_rows = (task_rows, None) if model.nv == 1 else task_rows
        """The task rows of a fresh 6 x n frame Jacobian: a slice where possible,
        for a view (an index array would copy, at 1 us a call on the hot path).
        With one joint, Pinocchio's bindings return that Jacobian as a vector (6,),
        so the index also restores its column."""
        self._pose = task.is_pose
        self._translation = slice(0, task.translation_dim)
        self._zero_v = np.zeros(model.nv)
        self._zero_v.flags.writeable = False

    def terms(self, q: np.ndarray, dq: np.ndarray) -> JointSpaceTerms:
        """``M, C, G, J, dJ, r, dr`` at ``(q, dq)`` (eqs. 1-2); ``q, dq`` are kept
        in the result, so pass arrays the caller does not change."""
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.computeJointJacobiansTimeVariation(model, data, q, dq)
        pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._jacobian_rows]
        dJ = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)[self._jacobian_rows]
        r = data.oMf[fid].translation[rows]
        M = pin.crba(model, data, q)  # the Python binding returns it symmetric
        C = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        G = pin.computeGeneralizedGravity(model, data, q).copy()
        dr = J[self._translation] @ dq
        return JointSpaceTerms(q=q, dq=dq, M=M, C=C, G=G, J=J, dJ=dJ, r=r, dr=dr)

    def position(self, q: np.ndarray) -> np.ndarray:
        """Tip position ``r = Phi(q)`` [m] (eq. 2), world frame, translation axes."""
        pin.framesForwardKinematics(self._model, self._data, q)
        return self._data.oMf[self._frame_id].translation[self._rows]

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """Task Jacobian ``J(q)``, (m, n)."""
        J6 = pin.computeFrameJacobian(self._model, self._data, q, self._frame_id, _LWA)
        return J6[self._jacobian_rows]

    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(r, J)`` at ``q`` in one pass: ``r`` on the translation axes, ``J``
        all m task rows."""
        model, data, fid = self._model, self._data, self._frame_id
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        return pin.updateFramePlacement(model, data, fid).translation[self._rows], J

    def kinematics(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """``(r, dr, J, dJ @ dq, R)``: what a task-space controller needs, in one pass.

        ``r`` [m], ``dr`` [m/s] are the frame origin's position and velocity on the
        translation axes, ``J`` the task Jacobian (m rows), ``dJ @ dq`` (m,) the
        frame's classical acceleration at zero joint acceleration (linear [m/s^2],
        then for a pose angular [rad/s^2]), ``R`` the frame's rotation (3, 3),
        frame axes in world axes.
        """
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.forwardKinematics(model, data, q, dq, self._zero_v)
        placement = pin.updateFramePlacement(model, data, fid)
        acceleration = pin.getFrameClassicalAcceleration(model, data, fid, _LWA)
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        if self._pose:
            drift = acceleration.vector
            return placement.translation, J[:3] @ dq, J, drift, placement.rotation
        r = placement.translation[rows]
        return r, J @ dq, J, acceleration.linear[rows], placement.rotation

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """:meth:`kinematics` at every sample of ``q, dq`` (N, n): arrays
        ``r`` (N, m_t), ``dr`` (N, m_t), ``J`` (N, m, n), ``dJ @ dq`` (N, m) and
        ``R`` (N, 3, 3), with ``m_t`` the translation axes and m the task rows."""
        N, m_t, m = len(q), self._task.translation_dim, self._task.dim
        r, dr = np.empty((N, m_t)), np.empty((N, m_t))
        J, drift = np.empty((N, m, self._model.nv)), np.empty((N, m))
        R = np.empty((N, 3, 3))
        for k in range(N):
            r[k], dr[k], J[k], drift[k], R[k] = self.kinematics(q[k], dq[k])
        return r, dr, J, drift, R

    def frame_rotation(self, q: np.ndarray) -> np.ndarray:
        """The task frame's rotation at ``q`` [rad]: frame axes in world axes, (3, 3)."""
        pin.framesForwardKinematics(self._model, self._data, q)
        return self._data.oMf[self._frame_id].rotation.copy()

    def task_error(
        self, q: np.ndarray, target: np.ndarray, rotation: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(err, J)`` at ``q``, the residual inverse kinematics drives to zero:
        ``err`` the ``target`` position [m] minus the tip's, then, given the target
        ``rotation`` of a pose task (``None`` for a position task),
        ``log3(rotation R^T)`` [rad] (from the frame's rotation ``R``, world axes);
        ``J`` the task Jacobian."""
        model, data, fid = self._model, self._data, self._frame_id
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        placement = pin.updateFramePlacement(model, data, fid)
        err = target - placement.translation[self._rows]
        if rotation is not None:
            err = np.concatenate([err, pin.log3(rotation @ placement.rotation.T)])
        return err, J

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)`` [kg m^2] (CRBA), symmetric."""
        return pin.crba(self._model, self._data, q)

    def inverse_mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)^-1`` [1/(kg m^2)], Pinocchio's ``computeMinverse`` (an ABA-like
        recursion, no generic inverse), symmetric."""
        return pin.computeMinverse(self._model, self._data, q)

    def nonlinear_effects(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``C(q, dq) dq + G(q)`` [N m] (RNEA at zero acceleration)."""
        return pin.nonLinearEffects(self._model, self._data, q, dq)

    def rnea(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """``M ddq + C dq + G`` [N m] (RNEA)."""
        return pin.rnea(self._model, self._data, q, dq, ddq).copy()

    def aba(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under joint torque ``tau`` [N m] (ABA), no contact."""
        return pin.aba(self._model, self._data, q, dq, tau).copy()

    def kinetic_energy(self, q: np.ndarray, dq: np.ndarray) -> float:
        """``0.5 dq^T M dq`` [J]."""
        return float(pin.computeKineticEnergy(self._model, self._data, q, dq))

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy [J], zero at the world origin's height."""
        return float(pin.computePotentialEnergy(self._model, self._data, q))
