"""The adaptive impedance controller of Section 4.

Control law (Section 4, with the SPEC-NOTES reading of eq. 3)::

    tau = J^T (M_r u_0 + C_r r_dot + G_r - f)                                (*)
    u_0 = r_ddot_d + A_hat (r_dot_d - r_dot) + B_hat (r_d - r) - c_hat

Algebraically (*) equals ``M J^{-1} (u_0 - J_dot q_dot) + C q_dot + G - J^T f``,
i.e. inverse dynamics (RNEA) at ``q_ddot* = J^{-1}(u_0 - J_dot q_dot)`` minus
``J^T f``; this form is what :meth:`AdaptiveImpedanceController.compute` evaluates
(no matrix inverse of ``M``, one linear solve with ``J``). With an exact model
and a measured ``f`` the closed loop is ``r_ddot = u_0`` and the error obeys
eq. (7).

Reference model (8): ``e_m_ddot + A_m e_m_dot + B_m e_m = 0``.

Adaptation laws, PI type, with ``xi = e - e_m`` and
``varpi = P_1^T xi + P_2^T xi_dot``::

    c_hat = c_hat(0) - Q_c (int varpi + varpi)                               (21)
    A_hat = A_hat(0) + Q_a (int varpi e_dot^T + varpi e_dot^T)               (22)
    B_hat = B_hat(0) + Q_b (int varpi e^T + varpi e^T)                       (23)

The controller's evolving state is therefore ``(e_m, e_m_dot, int varpi,
int varpi e_dot^T, int varpi e^T)`` (SPEC-NOTES): a flat vector of length
``3m + 2m^2`` that the simulator integrates with the plant. The controller holds
no mutable state: :meth:`compute` is a pure function of its inputs (its robot
model's Pinocchio ``Data`` is scratch space, never read before written).

:func:`adaptive_law` is the task-space part (eqs. 8, 21-23 and ``u_0``) as a
plain function of arrays; it broadcasts over leading axes, so a whole run's
diagnostics are recomputed from its states in one vectorised call.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .errors import InvalidInputError, SingularConfigurationError
from .gains import AdaptiveGains
from .robot import RobotModel
from .trajectory import TrajectoryPoint

__all__ = [
    "AdaptiveImpedanceController",
    "AdaptiveLawOutput",
    "AdaptiveState",
    "ControlOutput",
    "adaptive_law",
]


class AdaptiveState(NamedTuple):
    """Named views into the controller state vector (leading axes allowed)."""

    e_m: np.ndarray
    """Reference-model error e_m [m], (..., m)."""
    de_m: np.ndarray
    """Its rate e_m_dot [m/s], (..., m)."""
    int_varpi: np.ndarray
    """``int varpi dt``, (..., m)."""
    int_varpi_de: np.ndarray
    """``int varpi e_dot^T dt``, (..., m, m)."""
    int_varpi_e: np.ndarray
    """``int varpi e^T dt``, (..., m, m)."""

    @staticmethod
    def size(m: int) -> int:
        """Length of the flat state for task dimension m."""
        return 3 * m + 2 * m * m

    @classmethod
    def view(cls, x: np.ndarray, m: int) -> AdaptiveState:
        """Views (no copies) into a flat state ``x`` of shape (..., 3m + 2m^2)."""
        lead = x.shape[:-1]
        mm = m * m
        return cls(
            e_m=x[..., 0:m],
            de_m=x[..., m : 2 * m],
            int_varpi=x[..., 2 * m : 3 * m],
            int_varpi_de=x[..., 3 * m : 3 * m + mm].reshape(*lead, m, m),
            int_varpi_e=x[..., 3 * m + mm :].reshape(*lead, m, m),
        )

    def flat(self) -> np.ndarray:
        """The flat vector (..., 3m + 2m^2)."""
        lead = self.e_m.shape[:-1]
        return np.concatenate(
            [
                self.e_m,
                self.de_m,
                self.int_varpi,
                self.int_varpi_de.reshape(*lead, -1),
                self.int_varpi_e.reshape(*lead, -1),
            ],
            axis=-1,
        )


class AdaptiveLawOutput(NamedTuple):
    """What :func:`adaptive_law` computes (shapes (..., m) or (..., m, m))."""

    u0: np.ndarray
    """Commanded task acceleration u_0 [m/s^2]."""
    e: np.ndarray
    """Position error r_d - r [m]."""
    de: np.ndarray
    """Velocity error r_dot_d - r_dot [m/s]."""
    varpi: np.ndarray
    """Adaptation signal varpi = P_1^T xi + P_2^T xi_dot."""
    A_hat: np.ndarray
    """Eq. (22) [1/s]."""
    B_hat: np.ndarray
    """Eq. (23) [1/s^2]."""
    c_hat: np.ndarray
    """Eq. (21) [m/s^2]."""
    state_dot: np.ndarray
    """Time derivative of the flat controller state."""


class ControlOutput(NamedTuple):
    """One evaluation of the controller."""

    tau: np.ndarray
    """Joint torque [N m], (n,)."""
    state_dot: np.ndarray
    """Time derivative of the controller state, (3m + 2m^2,)."""
    law: AdaptiveLawOutput
    """Task-space quantities: u_0, e, e_dot, varpi, A_hat, B_hat, c_hat."""


def adaptive_law(
    gains: AdaptiveGains,
    reference: TrajectoryPoint,
    r: np.ndarray,
    r_dot: np.ndarray,
    state: np.ndarray,
) -> AdaptiveLawOutput:
    """The task-space part of the controller: ``u_0``, eqs. (8) and (21)-(23).

    ``reference`` holds ``r_d, r_dot_d, r_ddot_d``; ``r`` [m], ``r_dot`` [m/s]
    are the measured tip position and velocity; ``state`` is the flat
    controller state. All broadcast over leading axes.
    """
    g = gains
    m = g.dim
    s = AdaptiveState.view(state, m)
    e = reference.p - r
    de = reference.v - r_dot
    varpi = (e - s.e_m) @ g.P_1 + (de - s.de_m) @ g.P_2  # P_1^T xi + P_2^T xi_dot
    outer_de = varpi[..., :, None] * de[..., None, :]  # varpi e_dot^T
    outer_e = varpi[..., :, None] * e[..., None, :]  # varpi e^T
    c_hat = g.c_hat0 - (s.int_varpi + varpi) @ g.Q_c.T  # (21)
    A_hat = g.A_hat0 + g.Q_a @ (s.int_varpi_de + outer_de)  # (22)
    B_hat = g.B_hat0 + g.Q_b @ (s.int_varpi_e + outer_e)  # (23)
    u0 = reference.a + (A_hat @ de[..., None] + B_hat @ e[..., None])[..., 0] - c_hat
    dde_m = -(s.de_m @ g.A_m.T + s.e_m @ g.B_m.T)  # (8)
    state_dot = AdaptiveState(s.de_m, dde_m, varpi, outer_de, outer_e).flat()
    return AdaptiveLawOutput(u0, e, de, varpi, A_hat, B_hat, c_hat, state_dot)


class AdaptiveImpedanceController:
    """Adaptive impedance control of a constrained robot (Huang, Ge & Lee, Section 4).

    Parameters
    ----------
    model:
        The controller's model of the robot (it may differ from the plant's).
        Needs a square task Jacobian (as many task axes as joints).
    gains:
        :class:`~impedance.gains.AdaptiveGains` of the model's task dimension.
    """

    def __init__(self, model: RobotModel, gains: AdaptiveGains) -> None:
        if not isinstance(model, RobotModel):
            raise InvalidInputError(f"model must be a RobotModel, got {type(model).__name__}")
        if not isinstance(gains, AdaptiveGains):
            raise InvalidInputError(f"gains must be AdaptiveGains, got {type(gains).__name__}")
        if model.task_dim != model.nq:
            raise InvalidInputError(
                f"the control law inverts J: it needs as many task axes as joints, "
                f"got m={model.task_dim}, n={model.nq}"
            )
        if gains.dim != model.task_dim:
            raise InvalidInputError(
                f"gains are for task dimension {gains.dim}, the model's is {model.task_dim}"
            )
        self._model = model
        self._gains = gains

    @property
    def model(self) -> RobotModel:
        return self._model

    @property
    def gains(self) -> AdaptiveGains:
        return self._gains

    @property
    def state_size(self) -> int:
        """Length of the controller's flat state vector, 3m + 2m^2."""
        return AdaptiveState.size(self._gains.dim)

    def initial_state(self, e0, de0) -> np.ndarray:
        """SPEC-NOTES: ``e_m(0) = e(0)``, ``e_m_dot(0) = e_dot(0)``, integrals zero."""
        m = self._gains.dim
        e0 = self._model.check_r(e0, "e(0) [m]")
        de0 = self._model.check_r(de0, "e_dot(0) [m/s]")
        zeros = np.zeros((m, m))
        return AdaptiveState(e0, de0, np.zeros(m), zeros, zeros).flat()

    def view(self, state: np.ndarray) -> AdaptiveState:
        """Named views into a flat controller state (or a run of them)."""
        return AdaptiveState.view(np.asarray(state), self._gains.dim)

    def compute(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        state: np.ndarray,
    ) -> ControlOutput:
        """Joint torque, state derivative and diagnostics at one instant.

        ``q`` [rad], ``dq`` [rad/s] are the measured joint state, ``f`` [N] the
        measured contact force on the tip, ``reference`` the desired
        ``(r_d, r_dot_d, r_ddot_d)`` at ``t`` [s], ``state`` the controller state.
        The law is time-invariant: ``t`` enters only through ``reference``.
        """
        r, r_dot, J, drift = self._model.kinematics(q, dq)
        law = adaptive_law(self._gains, reference, r, r_dot, state)
        return ControlOutput(self._torque(q, dq, J, drift, law.u0, f), law.state_dot, law)

    def compute_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
    ) -> tuple[np.ndarray, AdaptiveLawOutput]:
        """:meth:`compute` over a run: arrays with a leading sample axis N.

        Returns the torques (N, n) and the task-space law output, evaluated by
        the same :func:`adaptive_law` in one vectorised call.
        """
        N, m = len(q), self._gains.dim
        r, r_dot = np.empty((N, m)), np.empty((N, m))
        J, drift = np.empty((N, m, self._model.nq)), np.empty((N, m))
        for k in range(N):
            r[k], r_dot[k], J[k], drift[k] = self._model.kinematics(q[k], dq[k])
        law = adaptive_law(self._gains, reference, r, r_dot, states)
        return self._torque(q, dq, J, drift, law.u0, f), law

    def _torque(self, q, dq, J, drift, u0, f) -> np.ndarray:
        """The control law ``tau = RNEA(q, q_dot, J^{-1}(u_0 - J_dot q_dot)) - J^T f``,
        for one sample or a leading sample axis."""
        try:
            ddq_star = np.linalg.solve(J, (u0 - drift)[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise SingularConfigurationError(
                f"task Jacobian singular at q = {np.asarray(q).tolist()} [rad]"
            ) from None
        rnea = self._model.rnea
        if q.ndim == 1:
            inertial = rnea(q, dq, ddq_star)
        else:
            inertial = np.array([rnea(*args) for args in zip(q, dq, ddq_star, strict=True)])
        return inertial - (np.swapaxes(J, -1, -2) @ f[..., None])[..., 0]
