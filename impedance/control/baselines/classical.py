"""Classical impedance control, eq. (4), to compare the adaptive scheme against.

With ``f_d`` for the printed ``ḟ_d`` (docs/paper-reading.md) and constant
``M_m, D_m, K_m``::

    f_d - f = M_m (r̈_d - r̈) + D_m (dr_d - dr) + K_m (r_d - r)

Solved for ``r̈`` this is ``u_0 = r̈_d + A ė + B e - c`` with
``A = M_m^{-1} D_m``, ``B = M_m^{-1} K_m``, ``c = M_m^{-1} (f_d - f)``. Through
the shared torque map, with an exact model the closed loop is exactly this
impedance. With the contact (5) the error obeys ``M_m ë + D_m ė + (K_m + K_e) e
= f_d - K_e (r_e - r_d)``: when ``r_e - r_d`` is constant (the paper's scenario)
``e`` settles at ``(K_m + K_e)^{-1} (f_d - K_e (r_e - r_d))``, neither the
desired position nor the desired force.
"""

from __future__ import annotations

from typing import Any, ClassVar, NamedTuple

import numpy as np

from ..._validate import as_matrix, as_vector, check_positive_definite, readonly
from ...errors import GainsError
from ...model.robot import RobotModel
from ...model.trajectory import TrajectoryPoint
from ...signals import SignalSpec
from ..controller import TaskSpaceController
from ..output import LawOutput

__all__ = [
    "DEFAULT_TARGET_DAMPING",
    "DEFAULT_TARGET_MASS",
    "DEFAULT_TARGET_STIFFNESS",
    "ClassicalImpedanceController",
    "ImpedanceLawOutput",
]

DEFAULT_TARGET_MASS = 1.0
"""``M_m`` [kg] of eq. (4) when none is given (``[controller.impedance] M_m``)."""
DEFAULT_TARGET_DAMPING = 20.0
"""``D_m`` [N s/m] when none is given: with the default mass and stiffness, in free
space ``ω = √(K_m / M_m) = 20`` rad/s at the damping ratio ``D_m / (2 √(K_m M_m)) = 0.5``."""
DEFAULT_TARGET_STIFFNESS = 400.0
"""``K_m`` [N/m] when none is given."""


class ImpedanceLawOutput(NamedTuple):
    """What a fixed-impedance law computes (shapes (..., m))."""

    u0: np.ndarray
    """Commanded task acceleration u_0 [m/s^2]."""
    e: np.ndarray
    """Position error r_d - r [m]."""
    de: np.ndarray
    """Velocity error dr_d - dr [m/s]."""
    c: np.ndarray
    """Offset of u_0, ``M_m^{-1}`` times the force the impedance balances [m/s^2]."""
    dstate: np.ndarray
    """Time derivative of the controller state (empty for classical impedance)."""


class ClassicalImpedanceController(TaskSpaceController):
    """Classical impedance control, eq. (4), with constant ``M_m`` [kg],
    ``D_m`` [N s/m], ``K_m`` [N/m] (scalars broadcast to ``s I``) and the
    desired contact force ``f_d`` [N]. No state of its own. ``options`` are the
    torque map's (``posture``, ``orientation``, ``damping``:
    :class:`~impedance.control.controller.TaskSpaceController`)."""

    name = "classical"

    DIAGNOSTICS: ClassVar[dict[str, SignalSpec]] = {
        "u0": SignalSpec("m/s^2", "commanded task acceleration", "task"),
        "c": SignalSpec("m/s^2", "impedance offset M_m⁻¹ (f_d − f)", "task"),
    }

    def __init__(
        self,
        model: RobotModel,
        M_m=DEFAULT_TARGET_MASS,
        D_m=DEFAULT_TARGET_DAMPING,
        K_m=DEFAULT_TARGET_STIFFNESS,
        *,
        f_d,
        **options: Any,
    ) -> None:
        super().__init__(model, **options)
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
    def law_state_size(self) -> int:
        return 0

    def initial_law_state(self, e0: Any, de0: Any) -> np.ndarray:
        """Zero (the force integral of force-tracking starts at zero); checks the errors."""
        self._model.check_r(e0, "e(0) [m]")
        self._model.check_r(de0, "de(0) [m/s]")
        return np.zeros(self.law_state_size)

    def _offset(self, force_error: np.ndarray, state: np.ndarray) -> np.ndarray:
        """``M_m c``: the force the impedance must balance [N]."""
        return force_error

    def _terms(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        dr: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``u_0, e, de, c`` and the force error ``f_d - f``."""
        e = reference.p - r
        de = reference.v - dr
        force_error = self.f_d - f
        c = self._offset(force_error, state) @ self._M_inv.T
        u0 = reference.a + de @ self._A.T + e @ self._B.T - c
        return u0, e, de, c, force_error

    def law(self, reference, r, dr, f, state) -> LawOutput:
        u0, e, de, c, force_error = self._terms(reference, r, dr, f, state)
        return ImpedanceLawOutput(u0, e, de, c, force_error[..., :0])

    def parameters(self) -> dict[str, Any]:
        return {
            "M_m": self.M_m.tolist(),
            "D_m": self.D_m.tolist(),
            "K_m": self.K_m.tolist(),
            "f_d": self.f_d.tolist(),
        }
