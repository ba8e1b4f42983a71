"""The adaptive impedance controller of Section 4 (Huang, Ge & Lee).

The task-space law (the torque map is shared, see :mod:`impedance.control_law`)::

    u_0 = r_ddot_d + A_hat (r_dot_d - r_dot) + B_hat (r_d - r) - c_hat

Substituted into the control law it gives the closed loop (7),
``e_ddot + A_hat e_dot + B_hat e = c_hat``.

Reference model (8): ``e_m_ddot + A_m e_m_dot + B_m e_m = 0``.

Adaptation laws, PI type, with ``xi = e - e_m`` and
``varpi = P_1^T xi + P_2^T xi_dot``::

    c_hat = c_hat(0) - Q_c (int varpi + varpi)                               (21)
    A_hat = A_hat(0) + Q_a (int varpi e_dot^T + varpi e_dot^T)               (22)
    B_hat = B_hat(0) + Q_b (int varpi e^T + varpi e^T)                       (23)

The controller's evolving state is therefore ``(e_m, e_m_dot, int varpi,
int varpi e_dot^T, int varpi e^T)`` (SPEC-NOTES): a flat vector of length
``3m + 2m^2`` that the simulator integrates with the plant.

:func:`adaptive_law` is the task-space part (eqs. 8, 21-23 and ``u_0``) as a
plain function of arrays; it broadcasts over leading axes, so a whole run's
diagnostics are recomputed from its states in one vectorised call.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .control_law import LawOutput, TaskSpaceController
from .errors import InvalidInputError
from .gains import AdaptiveGains
from .robot import RobotModel
from .trajectory import TrajectoryPoint

__all__ = ["AdaptiveImpedanceController", "AdaptiveState", "adaptive_law"]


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


def adaptive_law(
    gains: AdaptiveGains,
    reference: TrajectoryPoint,
    r: np.ndarray,
    r_dot: np.ndarray,
    state: np.ndarray,
) -> LawOutput:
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
    reference_model_dot = state[..., : 2 * m] @ g.M_x.T  # (8): d/dt [e_m, e_m_dot]
    lead = e.shape[:-1]
    state_dot = np.concatenate(
        (reference_model_dot, varpi, outer_de.reshape(*lead, -1), outer_e.reshape(*lead, -1)),
        axis=-1,
    )
    return LawOutput(u0, e, de, varpi, A_hat, B_hat, c_hat, s.e_m, s.de_m, state_dot)


class AdaptiveImpedanceController(TaskSpaceController):
    """Adaptive impedance control of a constrained robot (Huang, Ge & Lee, Section 4).

    Parameters
    ----------
    model:
        The controller's model of the robot (it may differ from the plant's).
        Needs a square task Jacobian (as many task axes as joints).
    gains:
        :class:`~impedance.gains.AdaptiveGains` of the model's task dimension.
    """

    name = "adaptive"

    def __init__(self, model: RobotModel, gains: AdaptiveGains) -> None:
        super().__init__(model)
        if not isinstance(gains, AdaptiveGains):
            raise InvalidInputError(f"gains must be AdaptiveGains, got {type(gains).__name__}")
        if gains.dim != model.task_dim:
            raise InvalidInputError(
                f"gains are for task dimension {gains.dim}, the model's is {model.task_dim}"
            )
        self._gains = gains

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

    def law(self, reference, r, r_dot, f, state) -> LawOutput:
        """:func:`adaptive_law`; the measured force enters only the torque map."""
        return adaptive_law(self._gains, reference, r, r_dot, state)
