"""A pose task (m = 6): the orientation impedance on the angular rows.

The law commands the three translation rows; the
:class:`~impedance.control.orientation.OrientationImpedance` gives the angular
rows' ``u_ω = K_R e_R - D_R ω`` (``ω = J_ω q̇``, the last three rows of ``J``).
The six rows then go through the map of the arm's shape, chosen once: a
:class:`~impedance.control.tasks.square.SquareTask` (n = 6, the UR5) or a
:class:`~impedance.control.tasks.redundant.RedundantTask` (n > 6, the Panda:
the posture torque in the null space). The contact force acts on the
translation rows only. Records ``cond_J``, ``damping`` and ``e_R``; a task
that follows the surface (the impedance's ``follow``) aims at the target the
measured force and the tip velocity ``J_v q̇`` give, and records the tool axis
and its target too (``tool_axis``, ``tool_axis_d``, world axes). With the
normal filtered (``normal_time_constant > 0``) the task has three states, the
filter's ``z`` [N]: the target is the one ``z`` gives, ``dz/dt = (f_c - z) / τ``
(:mod:`impedance.control.surface_following`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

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

    names: tuple[str, ...] = ("cond_J", "damping", "e_R")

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
        follow = orientation.follow
        self._follow = follow is not None
        if self._follow:
            self.names = (*PoseTask.names, "tool_axis", "tool_axis_d")
        self._filter = follow if follow is not None and follow.filtered else None
        """The followed normal's filter (``None``: the stateless target)."""
        self.state_size = 0 if self._filter is None else self._filter.state_size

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
        state: np.ndarray | None = None,
    ) -> np.ndarray:
        u_omega, _ = self._angular(R, J, dq, f, state)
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
        state: np.ndarray | None = None,
    ) -> np.ndarray:
        if state is None:
            u_omega, _ = self._angular(R, J, dq, f)
            angular = np.broadcast_to(u_omega, (len(u0), 3))  # the same rows for every state
        else:  # the target depends on the filter's state: once per distinct one
            # (a Jacobian's rows differ in one state each: most share the filter's)
            seen: dict[bytes, np.ndarray] = {}
            angular = np.empty((len(state), 3))
            for i, z in enumerate(state):
                key = z.tobytes()
                if key not in seen:
                    seen[key] = self._angular(R, J, dq, f, z)[0]
                angular[i] = seen[key]
        return self._rows.task_torque(q, dq, J, drift, np.concatenate((u0, angular), axis=1), f)

    def _angular(
        self,
        R: np.ndarray,
        J: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        z: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The angular rows' ``u_ω`` and ``e_R`` (following: at ``f`` and ``J_v q̇``,
        or at the filter's state ``z`` [N])."""
        if z is not None:
            return self._orientation.acceleration(R, J[3:] @ dq, z=z)
        if self._follow:
            return self._orientation.acceleration(R, J[3:] @ dq, f, J[:3] @ dq)
        return self._orientation.acceleration(R, J[3:] @ dq)

    def derivative(
        self, dq: np.ndarray, J: np.ndarray, f: np.ndarray, state: np.ndarray
    ) -> np.ndarray:
        """``dz/dt = (f_c(f, J_v q̇) - z) / τ`` [N/s] (the normal's filter)."""
        if self._filter is None:
            return super().derivative(dq, J, f, state)
        return self._filter.filter_derivative(f, J[:3] @ dq, state)

    def derivative_batch(
        self, dq: np.ndarray, kinematics: Kinematics, f: np.ndarray, state: np.ndarray
    ) -> np.ndarray:
        if self._filter is None:
            return super().derivative_batch(dq, kinematics, f, state)
        dr = np.einsum("nij,nj->ni", kinematics.J[:, :3], dq)
        return self._filter.filter_derivative(f, dr, state)

    def check_period(self, dt: float) -> None:
        """Forward Euler of the filter is stable and monotone for ``dt <= τ``."""
        if self._filter is not None:
            self._filter.check_period(dt)

    def diagnostics(
        self,
        kinematics: Kinematics,
        f: np.ndarray | None = None,
        state: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        out = super().diagnostics(kinematics, f, state)
        orientation, follow = self._orientation, self._orientation.follow
        if follow is None or f is None:
            out["e_R"] = orientation_error_batch(orientation.target, kinematics.R)
            return out
        targets = orientation.targets(f, kinematics.dr, state if self._filter else None)
        out["e_R"] = np.array(
            [pin.log3(T @ R.T) for T, R in zip(targets, kinematics.R, strict=True)]
        ).reshape(-1, 3)
        out["tool_axis"] = kinematics.R @ follow.tool_axis
        out["tool_axis_d"] = targets @ follow.tool_axis
        return out

    def parameters(self) -> dict[str, Any]:
        return {**self._rows.parameters(), "orientation": self._orientation.as_dict()}
