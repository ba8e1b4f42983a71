"""What every task strategy shares: the interface, the damping and its diagnostics.

A :class:`TaskStrategy` turns the law's task acceleration ``u₀`` (the
translation rows) into joint torque with the operational-space map (*) of
:mod:`impedance.control.operational`::

    τ = Jᵀ (Λ u₀ + μ + p - f) + Nᵀ τ₀

A controller chooses one strategy when it is built
(:func:`~impedance.control.tasks.choice.choose_task`), from its task:

* :class:`~impedance.control.tasks.square.SquareTask`: m = n (the paper's arm),
  no null space;
* :class:`~impedance.control.tasks.redundant.RedundantTask`: m < n, the
  posture torque ``τ₀`` in the null space;
* :class:`~impedance.control.tasks.pose.PoseTask`: a pose's three angular rows
  from an orientation impedance, then one of the two above for all m rows.

Each strategy owns what it adds: its torque for one sample (:meth:`TaskStrategy.torque`)
and for k controller states at one plant state (:meth:`TaskStrategy.torques`), the
diagnostics it records (:attr:`TaskStrategy.names`, :meth:`TaskStrategy.diagnostics`)
and its parameters (:meth:`TaskStrategy.parameters`). The singularity damping
(:class:`~impedance.control.operational.SingularityDamping`) is shared: every
strategy damps the inverse when it is on, and then records ``cond_J`` and
``damping``. The strategies hold constants only (like the controllers).

A strategy may have states of its own (:attr:`TaskStrategy.state_size`: a
pose task's normal filter, :mod:`impedance.control.surface_following`): the
controller keeps them after the law's in its flat state, passes them to
:meth:`~TaskStrategy.torque` (``state``) and integrates
:meth:`~TaskStrategy.derivative`. Without states (every other task) ``state``
is ``None``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from ...model.robot import RobotModel
from ...model.terms import condition, singular_values
from ...signals import SignalSpec
from ..operational import SingularityDamping
from ..output import Kinematics

__all__ = ["TASK_DIAGNOSTICS", "TaskStrategy"]

TASK_DIAGNOSTICS: dict[str, SignalSpec] = {
    "cond_J": SignalSpec("", "condition number of J", "scalar"),
    "damping": SignalSpec("1/kg", "singularity damping λ²", "scalar"),
    "e_R": SignalSpec("rad", "orientation error log3(R_d Rᵀ)", "vector"),
    "tool_axis": SignalSpec("", "tool axis R ê (world)", "vector"),
    "tool_axis_d": SignalSpec("", "tool axis target R_d ê (world)", "vector"),
}
"""What a task strategy may record besides the law (:attr:`TaskStrategy.names`):
``cond_J`` and ``damping`` for a redundant or pose task, or with damping on,
``e_R`` for a pose task, ``tool_axis`` and ``tool_axis_d`` for one that follows
a surface. The paper's square, undamped task records none of them
(its results keep their fields)."""


class TaskStrategy(ABC):
    """The torque map of one kind of task (module docstring), for ``model``'s
    task, with the damped inverse's schedule ``damping``. No validation: the
    controller checks its arguments before it chooses a strategy."""

    names: tuple[str, ...]
    """The diagnostics it records (keys of :data:`TASK_DIAGNOSTICS`), in order."""
    state_size: int = 0
    """Its own states (after the law's in the controller's flat state)."""

    def __init__(self, model: RobotModel, damping: SingularityDamping) -> None:
        self._model = model
        self._damping = damping
        self._damped = damping.enabled

    @abstractmethod
    def task_torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        J: np.ndarray,
        drift: np.ndarray,
        u0: np.ndarray,
        f: np.ndarray,
    ) -> np.ndarray:
        """(*) [N m] for a task acceleration ``u0`` on **every** task row, (m,),
        or k of them (k, m) at the same state (then (k, n) torques): ``q``
        [rad], ``dq`` [rad/s], ``J`` (m, n), ``drift = J̇ q̇`` (m,), ``f`` [N]
        on the translation rows."""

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
        """The joint torque (n,) [N m] of one sample for the law's ``u0`` (m_t,)
        on the translation rows; ``R`` is the task frame's rotation (3, 3),
        ``state`` the task's own (:attr:`state_size`; ``None`` without). A
        position task's rows are all translation rows."""
        return self.task_torque(q, dq, J, drift, u0, f)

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
        """:meth:`torque` for k controller states at one plant state: ``u0``
        (k, m_t), the task's ``state`` (k, state_size) or ``None``, the torques
        (k, n). The map is affine in ``u0``: the k torques share its factorisation."""
        return self.task_torque(q, dq, J, drift, u0, f)

    def derivative(
        self, dq: np.ndarray, J: np.ndarray, f: np.ndarray, state: np.ndarray
    ) -> np.ndarray:
        """The task's state derivative at one plant state (``dq`` [rad/s], ``J``,
        the measured ``f`` [N]) for its ``state`` (state_size,) or k of them
        (k, state_size). Only a strategy with states has one."""
        raise NotImplementedError(f"{type(self).__name__} has no state")

    def derivative_batch(
        self, dq: np.ndarray, kinematics: Kinematics, f: np.ndarray, state: np.ndarray
    ) -> np.ndarray:
        """:meth:`derivative` at every sample of a run (N, ...)."""
        raise NotImplementedError(f"{type(self).__name__} has no state")

    def check_period(self, dt: float) -> None:  # noqa: B027 (a no-op by default)
        """Refuse a control period ``dt`` [s] its states' forward Euler cannot
        take (a package error naming the parameter); nothing to refuse without states."""

    def damping_at(self, J: np.ndarray) -> float:
        """``λ²`` [1/kg] at ``J`` (0 with damping off: no SVD then)."""
        return self._damping.at(singular_values(J)[-1]) if self._damped else 0.0

    def diagnostics(
        self,
        kinematics: Kinematics,
        f: np.ndarray | None = None,
        state: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """:attr:`names` over a run, from the controller model's kinematics (and
        the measured force ``f`` [N] (N, m) and the task's states (N,
        state_size), which a pose task that follows a surface reads): ``cond_J``
        and ``damping`` from the singular values of each ``J``."""
        if not self.names:
            return {}
        sigma = np.array([singular_values(J) for J in kinematics.J])
        return {
            "cond_J": np.array([condition(s) for s in sigma]),
            "damping": np.array([self._damping.at(s[-1]) for s in sigma]),
        }

    def parameters(self) -> dict[str, Any]:
        """Its parameters that apply, JSON-friendly: ``singularity`` with damping on."""
        return {"singularity": self._damping.as_dict()} if self._damped else {}

    def torque_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        kinematics: Kinematics,
        u0: np.ndarray,
        f: np.ndarray,
        state: np.ndarray | None = None,
    ) -> np.ndarray:
        """:meth:`torque` at every sample of a run (N plant states): the torques
        (N, n); ``state`` the task's states (N, state_size) or ``None``."""
        samples = zip(q, dq, kinematics.J, kinematics.drift, kinematics.R, u0, f, strict=True)
        if state is None:
            torques = [self.torque(*sample) for sample in samples]
        else:
            torques = [
                self.torque(q_k, dq_k, J_k, drift_k, R_k, u0_k, f_k, z_k)
                for (q_k, dq_k, J_k, drift_k, R_k, u0_k, f_k), z_k in zip(
                    samples, state, strict=True
                )
            ]
        return np.array(torques).reshape(len(q), self._model.nq)
