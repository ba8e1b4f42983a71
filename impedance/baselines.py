"""Baseline controllers to compare the adaptive scheme against.

Both realise a target impedance through the same torque map as the adaptive
controller (:mod:`impedance.control_law`), so with an exact model the closed
loop is exactly the impedance below.

Classical impedance control, eq. (4) (with the SPEC-NOTES fix ``f_d`` for the
printed ``f_d dot``), constant ``M_m, D_m, K_m``::

    f_d - f = M_m (r_ddot_d - r_ddot) + D_m (r_dot_d - r_dot) + K_m (r_d - r)

Solved for ``r_ddot`` this is ``u_0 = r_ddot_d + A e_dot + B e - c`` with
``A = M_m^{-1} D_m``, ``B = M_m^{-1} K_m``, ``c = M_m^{-1} (f_d - f)``. With the
contact (5) the error obeys ``M_m e_ddot + D_m e_dot + (K_m + K_e) e =
f_d - K_e (r_e - r_d)``: when ``r_e - r_d`` is constant (the paper's scenario)
``e`` settles at ``(K_m + K_e)^{-1} (f_d - K_e (r_e - r_d))``, neither the
desired position nor the desired force.

Force-tracking impedance (after Seraji & Colbaugh 1997 and Jung, Hsia &
Bonitz 2004): along the constraint normal ``n`` the stiffness term is replaced
by an integral of the force error, along the tangent the position impedance
stays. With ``N = n n^T``, ``T = I - N`` and ``z = int (f_d - f) dt``::

    M_m e_ddot + D_m e_dot + K_m T e = (f_d - f) + K_I N z

i.e. ``A = M_m^{-1} D_m``, ``B = M_m^{-1} K_m T``,
``c = M_m^{-1} ((f_d - f) + K_I N z)``. Along ``n`` (for a scalar impedance
``m, d`` and a contact stiffness ``k_e``) the force loop has the characteristic
polynomial ``m s^3 + d s^2 + k_e s + K_I k_e``: stable for ``0 < K_I < d / m``,
and then the normal force error goes to zero.
"""

from __future__ import annotations

import numpy as np

from ._validate import as_matrix, as_vector, check_positive_definite, readonly
from .control_law import LawOutput, TaskSpaceController
from .errors import GainsError
from .robot import RobotModel
from .trajectory import TrajectoryPoint

__all__ = ["ClassicalImpedanceController", "ForceTrackingImpedanceController"]


class ClassicalImpedanceController(TaskSpaceController):
    """Classical impedance control, eq. (4), with constant ``M_m`` [kg],
    ``D_m`` [N s/m], ``K_m`` [N/m] (scalars broadcast to ``s I``) and the
    desired contact force ``f_d`` [N]. No state of its own."""

    name = "classical"

    def __init__(self, model: RobotModel, M_m=1.0, D_m=20.0, K_m=400.0, *, f_d) -> None:
        super().__init__(model)
        m = self.dim
        M_m = as_matrix(M_m, m, "M_m [kg]", error=GainsError)
        check_positive_definite(M_m, "M_m [kg]", error=GainsError)
        D_m = as_matrix(D_m, m, "D_m [N s/m]", error=GainsError)
        check_positive_definite(D_m, "D_m [N s/m]", symmetric=False, error=GainsError)
        K_m = as_matrix(K_m, m, "K_m [N/m]", error=GainsError)
        check_positive_definite(K_m, "K_m [N/m]", symmetric=False, error=GainsError)
        self.M_m, self.D_m, self.K_m = readonly(M_m), readonly(D_m), readonly(K_m)
        self.f_d = readonly(as_vector(f_d, m, "f_d [N]", error=GainsError))
        M_inv = np.linalg.inv(M_m)
        self._A = readonly(M_inv @ D_m)
        self._B = readonly(M_inv @ self._stiffness())
        self._M_inv = readonly(M_inv)

    def _stiffness(self) -> np.ndarray:
        """The stiffness acting on ``e``: all of ``K_m``."""
        return self.K_m

    @property
    def state_size(self) -> int:
        return 0

    def initial_state(self, e0, de0) -> np.ndarray:
        return np.zeros(self.state_size)

    def _offset(self, force_error: np.ndarray, state: np.ndarray) -> np.ndarray:
        """``M_m c``: the force the impedance must balance [N]."""
        return force_error

    def law(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        r_dot: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> LawOutput:
        e = reference.p - r
        de = reference.v - r_dot
        force_error = self.f_d - f
        c = self._offset(force_error, state) @ self._M_inv.T
        u0 = reference.a + de @ self._A.T + e @ self._B.T - c
        A = np.broadcast_to(self._A, (*e.shape[:-1], *self._A.shape))
        B = np.broadcast_to(self._B, A.shape)
        zeros = np.zeros_like(e)
        state_dot = self._state_rate(force_error)
        return LawOutput(u0, e, de, zeros, A, B, c, zeros, zeros, state_dot)

    def _state_rate(self, force_error: np.ndarray) -> np.ndarray:
        """Time derivative of the controller state: none."""
        return force_error[..., :0]


class ForceTrackingImpedanceController(ClassicalImpedanceController):
    """Force-tracking impedance: classical impedance along the tangent, an
    integral of the force error along the unit ``normal`` with gain ``K_I``
    [1/s] (stable for ``0 < K_I < D_m / M_m`` along the normal). State:
    ``z = int (f_d - f) dt`` [N s], starting at zero."""

    name = "force-tracking"

    def __init__(
        self, model: RobotModel, M_m=1.0, D_m=20.0, K_m=400.0, *, f_d, K_I=5.0, normal
    ) -> None:
        n = as_vector(normal, model.task_dim, "normal", error=GainsError)
        length = float(np.linalg.norm(n))
        if not length > 0.0:
            raise GainsError("normal must be a nonzero vector")
        if not (np.isfinite(K_I) and K_I > 0.0):
            raise GainsError(f"K_I must be > 0 [1/s], got {K_I!r}")
        n = n / length
        self.normal = readonly(n)
        self.K_I = float(K_I)
        self._N = readonly(np.outer(n, n))
        super().__init__(model, M_m, D_m, K_m, f_d=f_d)

    def _stiffness(self) -> np.ndarray:
        return self.K_m @ (np.eye(self.dim) - self._N)

    @property
    def state_size(self) -> int:
        return self.dim

    def _offset(self, force_error: np.ndarray, state: np.ndarray) -> np.ndarray:
        return force_error + self.K_I * (state @ self._N.T)

    def _state_rate(self, force_error: np.ndarray) -> np.ndarray:
        """``z_dot = f_d - f``."""
        return force_error
