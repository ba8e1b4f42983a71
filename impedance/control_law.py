"""Task-space impedance controllers: the part every controller here shares.

Every controller in this package commands a task acceleration of the form::

    u_0 = r_ddot_d + A_hat (r_dot_d - r_dot) + B_hat (r_d - r) - c_hat

and maps it to joint torque with the control law of Section 4 (with the
SPEC-NOTES reading of eq. 3)::

    tau = J^T (M_r u_0 + C_r r_dot + G_r - f)                                (*)

They differ only in how ``A_hat, B_hat, c_hat`` are produced: adapted (the
paper's scheme), constant (classical impedance, eq. 4), or with an integral of
the force error. A subclass implements :meth:`TaskSpaceController.law`, a plain
function of arrays that broadcasts over leading axes.

Algebraically (*) equals ``M J^{-1} (u_0 - J_dot q_dot) + C q_dot + G - J^T f``,
i.e. inverse dynamics (RNEA) at ``q_ddot* = J^{-1}(u_0 - J_dot q_dot)`` minus
``J^T f``; that form is what :meth:`TaskSpaceController.compute` evaluates (no
inverse of ``M``, one linear solve with ``J``). With an exact model and a
measured ``f`` the closed loop is ``r_ddot = u_0``.

A controller holds no mutable state: its evolving state is a flat vector that
the simulator integrates with the plant, and :meth:`compute` is a pure function
of its inputs (the robot model's Pinocchio ``Data`` is scratch space, never
read before it is written).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv

from .errors import InvalidInputError, SingularConfigurationError
from .robot import RobotModel
from .trajectory import TrajectoryPoint

__all__ = ["ControlOutput", "Kinematics", "LawOutput", "TaskSpaceController"]


class Kinematics(NamedTuple):
    """What the torque map needs of the robot's kinematics, over a run (N, ...)."""

    r: np.ndarray
    """Tip position [m], (N, m)."""
    r_dot: np.ndarray
    """Tip velocity [m/s], (N, m)."""
    J: np.ndarray
    """Task Jacobian [m/rad], (N, m, n)."""
    drift: np.ndarray
    """``J_dot q_dot`` [m/s^2], (N, m)."""


class LawOutput(NamedTuple):
    """What a controller's task-space law computes (shapes (..., m) or (..., m, m))."""

    u0: np.ndarray
    """Commanded task acceleration u_0 [m/s^2]."""
    e: np.ndarray
    """Position error r_d - r [m]."""
    de: np.ndarray
    """Velocity error r_dot_d - r_dot [m/s]."""
    varpi: np.ndarray
    """Adaptation signal varpi = P_1^T xi + P_2^T xi_dot (zero for fixed laws)."""
    A_hat: np.ndarray
    """Damping-like parameter of u_0 [1/s] (eq. 22 when adapted)."""
    B_hat: np.ndarray
    """Stiffness-like parameter of u_0 [1/s^2] (eq. 23 when adapted)."""
    c_hat: np.ndarray
    """Offset of u_0 [m/s^2] (eq. 21 when adapted)."""
    e_m: np.ndarray
    """Reference-model error e_m [m], eq. (8) (zero for laws without one)."""
    de_m: np.ndarray
    """Its rate e_m_dot [m/s] (zero for laws without one)."""
    state_dot: np.ndarray
    """Time derivative of the flat controller state, (..., state_size)."""


class ControlOutput(NamedTuple):
    """One evaluation of a controller."""

    tau: np.ndarray
    """Joint torque [N m], (n,)."""
    law: LawOutput
    """Task-space quantities: u_0, e, e_dot, varpi, A_hat, B_hat, c_hat, and
    the state derivative."""

    @property
    def state_dot(self) -> np.ndarray:
        """Time derivative of the controller state, (state_size,)."""
        return self.law.state_dot


class TaskSpaceController(ABC):
    """Base of the controllers: the torque map (*) around a task-space law.

    ``model`` is the controller's model of the robot (it may differ from the
    plant's); the law inverts ``J``, so it needs as many task axes as joints.
    """

    name: str = "task-space"

    def __init__(self, model: RobotModel) -> None:
        if not isinstance(model, RobotModel):
            raise InvalidInputError(f"model must be a RobotModel, got {type(model).__name__}")
        if model.task_dim != model.nq:
            raise InvalidInputError(
                f"the control law inverts J: it needs as many task axes as joints, "
                f"got m={model.task_dim}, n={model.nq}"
            )
        self._model = model

    @property
    def model(self) -> RobotModel:
        return self._model

    @property
    def dim(self) -> int:
        """Task dimension m."""
        return self._model.task_dim

    @property
    @abstractmethod
    def state_size(self) -> int:
        """Length of the controller's flat state vector."""

    @abstractmethod
    def initial_state(self, e0, de0) -> np.ndarray:
        """The controller state at t = 0, given the initial errors e(0) [m], e_dot(0) [m/s]."""

    @abstractmethod
    def law(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        r_dot: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> LawOutput:
        """The task-space law: ``u_0`` and the state derivative from the reference,
        the measured tip position [m], velocity [m/s] and contact force [N], and
        the controller state. Broadcasts over leading axes."""

    def compute(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        state: np.ndarray,
        kinematics: tuple[np.ndarray, ...] | None = None,
    ) -> ControlOutput:
        """Joint torque, state derivative and diagnostics at one instant.

        ``q`` [rad], ``dq`` [rad/s] are the measured joint state, ``f`` [N] the
        measured contact force on the tip, ``reference`` the desired
        ``(r_d, r_dot_d, r_ddot_d)`` at ``t`` [s], ``state`` the controller state.
        The laws are time-invariant: ``t`` enters only through ``reference``.
        ``kinematics`` is the controller model's ``kinematics(q, dq)``, when
        the caller has it already (the simulator shares it with an identical plant).
        """
        r, r_dot, J, drift = self._model.kinematics(q, dq) if kinematics is None else kinematics
        law = self.law(reference, r, r_dot, f, state)
        return ControlOutput(self._torque(q, dq, J, drift, law.u0, f), law)

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """The controller model's kinematics at every sample of a run (N, n)."""
        return Kinematics(*self._model.kinematics_batch(q, dq))

    def compute_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: Kinematics | None = None,
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` over a run: arrays with a leading sample axis N.

        ``kinematics`` is :meth:`kinematics_batch` of the same ``q, dq``, when
        the caller has it already. Returns the torques (N, n) and the law's
        output, evaluated by the same :meth:`law` in one vectorised call.
        """
        kin = self.kinematics_batch(q, dq) if kinematics is None else kinematics
        law = self.law(reference, kin.r, kin.r_dot, f, states)
        return self._torque(q, dq, kin.J, kin.drift, law.u0, f), law

    def _torque(self, q, dq, J, drift, u0, f) -> np.ndarray:
        """(*) as ``RNEA(q, q_dot, J^{-1}(u_0 - J_dot q_dot)) - J^T f``, for one
        sample or a leading sample axis."""
        rnea = self._model.rnea
        if q.ndim == 1:  # LAPACK directly: numpy.linalg.solve's wrapper costs 5x the solve
            ddq_star, info = _dgesv(J, u0 - drift)[2:]
            if info != 0:
                raise _singular(q)
            return rnea(q, dq, ddq_star) - J.T @ f
        try:
            ddq_star = np.linalg.solve(J, (u0 - drift)[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise _singular(q) from None
        inertial = np.array([rnea(*args) for args in zip(q, dq, ddq_star, strict=True)])
        return inertial - (np.swapaxes(J, -1, -2) @ f[..., None])[..., 0]


def _singular(q: np.ndarray) -> SingularConfigurationError:
    return SingularConfigurationError(
        f"task Jacobian singular at q = {np.asarray(q).tolist()} [rad]: the control law "
        "cannot invert it; keep the trajectory away from the workspace boundary"
    )
