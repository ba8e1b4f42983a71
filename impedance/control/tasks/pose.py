"""A pose task (m = 6): the orientation impedance on the angular rows.

The law commands the three translation rows; the
:class:`~impedance.control.orientation.OrientationImpedance` gives the angular
rows' ``u_ω = K_R e_R - D_R ω`` (``ω = J_ω q̇``, the last three rows of ``J``).
The six rows then go through the map of the arm's shape, chosen once: a
:class:`~impedance.control.tasks.square.SquareTask` (n = 6, the UR5) or a
:class:`~impedance.control.tasks.redundant.RedundantTask` (n > 6, the Panda:
the posture torque in the null space). The contact force acts on the
translation rows only. Records ``cond_J``, ``damping`` and ``e_R``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...model.orientation import orientation_error_batch
from ...model.robot import RobotModel
from ..operational import SingularityDamping
from ..orientation import OrientationImpedance
from ..output import Kinematics
from .base import TaskStrategy

__all__ = ["PoseTask"]


class PoseTask(TaskStrategy):
    """The angular rows from ``orientation``, all six rows through ``rows``
    (a square or a redundant task of the same model; module docstring)."""

    names = ("cond_J", "damping", "e_R")

    def __init__(
        self,
        model: RobotModel,
        orientation: OrientationImpedance,
        rows: TaskStrategy,
        damping: SingularityDamping,
    ) -> None:
        super().__init__(model, damping)
        self._orientation = orientation
        self._rows = rows

    def task_torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        return self._rows.task_torque(q, dq, J, drift, u0, f)

    def torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        R: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        u_omega, _ = self._orientation.acceleration(R, J[3:] @ dq)
        return self._rows.task_torque(q, dq, J, drift, np.concatenate((u0, u_omega)), f)

    def torques(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        R: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        u_omega, _ = self._orientation.acceleration(R, J[3:] @ dq)
        angular = np.broadcast_to(u_omega, (len(u0), 3))  # the same rows for every state
        return self._rows.task_torque(q, dq, J, drift, np.concatenate((u0, angular), axis=1), f)

    def diagnostics(self, kinematics: Kinematics) -> dict[str, np.ndarray]:
        out = super().diagnostics(kinematics)
        out["e_R"] = orientation_error_batch(self._orientation.target, kinematics.R)
        return out

    def parameters(self) -> dict[str, Any]:
        return {**self._rows.parameters(), "orientation": self._orientation.as_dict()}
