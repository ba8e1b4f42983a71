"""A controller evaluated over a run: many samples, or many states at one sample.

The simulator integrates one state at a time (:meth:`TaskSpaceController._compute
<impedance.control.controller.TaskSpaceController._compute>`); what it needs
besides, and what a result recomputes after a run, evaluates the same law on
stacks of arrays:

* :meth:`RunEvaluation.compute_states`: k controller states at one plant state
  (the closed loop's Jacobian, :meth:`impedance.sim.closed_loop.ClosedLoop.jacobian`);
* :meth:`RunEvaluation.compute_batch`: every sample of a run (the recorded
  torque and diagnostics, :mod:`impedance.sim.outputs`), with
  :meth:`RunEvaluation.kinematics_batch` and
  :meth:`RunEvaluation.task_diagnostics` (the torque map's own records).

The controller's flat state is the law's, then the task's (the normal filter of
a pose task that follows a surface: :mod:`impedance.control.surface_following`):
the law sees its slice, the task its own, and ``dstate`` joins their
derivatives (:meth:`RunEvaluation._joined`). A task without states takes the
one-call path, as before the filter existed.

:class:`RunEvaluation` is a base of
:class:`~impedance.control.controller.TaskSpaceController`, which provides what
it reads (:class:`_Controller`).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from ..model.robot import RobotModel
from ..model.trajectory import TrajectoryPoint
from .output import Kinematics, LawOutput
from .tasks.base import TaskStrategy

__all__ = ["RunEvaluation"]


class _Controller(Protocol):
    """What :class:`RunEvaluation` reads of the controller it is a base of."""

    _model: RobotModel
    _task: TaskStrategy
    _task_states: int

    def law(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        dr: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> LawOutput: ...

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics: ...

    def _split(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]: ...

    @staticmethod
    def _joined(law: Any, dtask: np.ndarray) -> Any: ...


class RunEvaluation:
    """The controller's law over a run or over many states (module docstring)."""

    def _split(self: _Controller, states: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """The law's and the task's parts of a flat state, or of rows of them
        (last axis); the task's is ``None`` when it has no states."""
        k = self._task_states
        if not k:
            return states, None
        return states[..., :-k], states[..., -k:]  # the task's are the last

    @staticmethod
    def _joined(law: Any, dtask: np.ndarray) -> Any:
        """The law's output with ``dstate`` the law's then the task's state derivative."""
        return law._replace(dstate=np.concatenate((law.dstate, dtask), axis=-1))

    def compute_states(
        self: _Controller,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: tuple[np.ndarray, ...],
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` at one plant state ``(q, dq)`` (measured ``f``, its
        ``kinematics``) for k controller ``states`` (k, state_size): the torques
        (k, n) and the law's output (k, ...). The torque map is affine in ``u_0``:
        its factorisation is shared by the k torques (what the closed loop's
        Jacobian needs: :meth:`impedance.sim.closed_loop.ClosedLoop.jacobian`)."""
        k = len(states)

        def rows(a: np.ndarray) -> np.ndarray:
            return np.broadcast_to(a, (k, *np.shape(a)))

        reference_rows = TrajectoryPoint(*(rows(a) for a in reference))
        r, dr, J, drift, R = kinematics
        x, z = self._split(states)
        law = self.law(reference_rows, rows(r), rows(dr), rows(f), x)
        tau = self._task.torques(q, dq, J, drift, R, law.u0, f, z)
        if z is None:
            return tau, law
        return tau, self._joined(law, self._task.derivative(dq, J, f, z))

    def task_diagnostics(
        self: _Controller,
        kinematics: Kinematics,
        f: np.ndarray | None = None,
        states: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """The torque map's diagnostics over a run (:data:`TASK_DIAGNOSTICS`,
        those of :attr:`diagnostic_specs`) from the controller model's kinematics
        and the measured force ``f`` [N] (N, m) (read by a task that follows a
        surface), and the run's controller ``states`` (N, state_size): a task
        with states (the normal's filter) reads its own slice of them."""
        task_states = None if states is None else self._split(states)[1]
        return self._task.diagnostics(kinematics, f, task_states)

    def kinematics_batch(self: _Controller, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """The controller model's kinematics at every sample of a run (N, n)."""
        return Kinematics(*self._model.kinematics_batch(q, dq))

    def compute_batch(
        self: _Controller,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: Kinematics | None = None,
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` over a run (a leading sample axis N): the torques (N, n)
        and the law's output (one vectorised call of :meth:`law`). ``kinematics`` is
        :meth:`kinematics_batch` of the same ``q, dq``, when the caller has it."""
        kin = self.kinematics_batch(q, dq) if kinematics is None else kinematics
        x, z = self._split(states)
        law = self.law(reference, kin.r, kin.dr, f, x)
        tau = self._task.torque_batch(q, dq, kin, law.u0, f, z)
        if z is None:
            return tau, law
        return tau, self._joined(law, self._task.derivative_batch(dq, kin, f, z))
