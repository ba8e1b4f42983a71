"""A square task (m = n): the paper's two-link arm, or the UR5's pose rows.

``J`` is invertible away from singularities and there is no null space
(``N = 0``): the map (*) of :mod:`impedance.control.operational` is evaluated as
``τ = M J⁻¹ (u₀ - J̇ q̇) + h - Jᵀ f``
(:func:`~impedance.control.operational.operational_torque_square`, one LU
solve). With damping on, a sample inside the damping band (``λ² > 0``) takes the
damped form (:func:`~impedance.control.operational.operational_torque`); outside
it the torque is the undamped one, bit for bit.

The paper's task (translation only, damping off) records no diagnostics and no
parameters: its stored results keep their fields.
"""

from __future__ import annotations

import numpy as np

from ...model.robot import RobotModel
from ..operational import SingularityDamping, operational_torque, operational_torque_square
from ..output import Kinematics
from .base import TaskStrategy

__all__ = ["SquareTask"]


class SquareTask(TaskStrategy):
    """(*) with m = n (module docstring)."""

    def __init__(self, model: RobotModel, damping: SingularityDamping) -> None:
        super().__init__(model, damping)
        self.names = ("cond_J", "damping") if damping.enabled else ()
        # The compiled kernel, compiled or loaded from numba's cache now (a few ms),
        # not in the first step; C-contiguous float arrays, as on the hot path.
        eye, zero = np.eye(model.nq), np.zeros(model.nq)
        operational_torque_square(eye, zero, eye, zero, zero, zero[: model.task_dim])

    def task_torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        model = self._model
        if self._damped:
            damping = self.damping_at(J)
            if damping > 0.0:
                h = model.nonlinear_effects(q, dq)
                Minv = model.inverse_mass_matrix(q)
                return operational_torque(Minv, h, J, drift, u0, f, None, damping)
        M = model.mass_matrix(q)
        return operational_torque_square(M, model.nonlinear_effects(q, dq), J, drift, u0, f)

    def torque_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        kinematics: Kinematics,
        u0: np.ndarray,
        f: np.ndarray,
        state: np.ndarray | None = None,
    ) -> np.ndarray:
        """:meth:`torque` at every sample of a run: undamped, the square form over
        the run in one compiled call (the same arithmetic, sample by sample). A
        square task has no states (``state`` unused)."""
        if self._damped or not len(q):  # λ² sample by sample
            return super().torque_batch(q, dq, kinematics, u0, f)
        model = self._model
        M = np.array([model.mass_matrix(x) for x in q])
        h = np.array([model.nonlinear_effects(x, v) for x, v in zip(q, dq, strict=True)])
        return operational_torque_square(M, h, kinematics.J, kinematics.drift, u0, f)
