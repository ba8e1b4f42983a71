"""A redundant task (m < n): the posture torque in the null space.

The map (*) of :mod:`impedance.control.operational` with the posture task's
``τ₀`` (:class:`~impedance.control.posture.PostureTask`): ``Nᵀ τ₀`` moves the
``n - m`` free directions of joint motion and no task row. Evaluated by
:func:`~impedance.control.operational.operational_torque` (one ``M⁻¹``, one
Cholesky solve), damped when damping is on. Records ``cond_J`` and
``damping``; its parameters are the posture task's (and the damping's).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...model.robot import RobotModel
from ..operational import SingularityDamping, operational_torque
from ..posture import PostureTask
from .base import TaskStrategy

__all__ = ["RedundantTask"]


class RedundantTask(TaskStrategy):
    """(*) with m < n and ``τ₀`` from ``posture`` (module docstring)."""

    names = ("cond_J", "damping")

    def __init__(
        self, model: RobotModel, posture: PostureTask, damping: SingularityDamping
    ) -> None:
        super().__init__(model, damping)
        self._posture = posture

    def task_torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        damping = self.damping_at(J)
        model, posture = self._model, self._posture
        h = model.nonlinear_effects(q, dq)
        M = model.mass_matrix(q) if posture.inertia_weighted else None
        tau0 = posture.torque(q, dq, M, h)
        return operational_torque(model.inverse_mass_matrix(q), h, J, drift, u0, f, tau0, damping)

    def parameters(self) -> dict[str, Any]:
        return {"posture": self._posture.as_dict(), **super().parameters()}
