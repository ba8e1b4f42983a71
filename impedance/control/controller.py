"""The controller interface: a task-space law around the shared torque map.

Every controller here commands::

    u_0 = r̈_d + A_hat (dr_d - dr) + B_hat (r_d - r) - c_hat

and maps it to joint torque with the control law of Section 4
(:mod:`impedance.control.torque_map`). Controllers differ only in how
``A_hat, B_hat, c_hat`` are produced: adapted (the paper's scheme,
:mod:`impedance.control.adaptive`), constant (classical impedance, eq. 4) or
with an integral of the force error (:mod:`impedance.control.baselines`).

A subclass implements :meth:`TaskSpaceController.law`, a plain function of
arrays that broadcasts over leading axes, and names what it records in
:attr:`~TaskSpaceController.DIAGNOSTICS` (fields of its law output).

A controller holds no mutable state: its evolving state is a flat vector that
the simulator integrates with the plant, and :meth:`compute` is a pure function
of its inputs (the robot model's Pinocchio ``Data`` is scratch space, never
read before it is written).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import InvalidInputError
from ..model.robot import RobotModel
from ..model.trajectory import TrajectoryPoint
from ..signals import SignalSpec
from .output import ControlOutput, Kinematics, LawOutput
from .torque_map import joint_torque, joint_torque_batch

__all__ = ["TaskSpaceController"]


class TaskSpaceController(ABC):
    """Base of the controllers: the torque map around a task-space law.

    ``model`` is the controller's model of the robot (it may differ from the
    plant's); the law inverts ``J``, so it needs as many task axes as joints.
    """

    name: ClassVar[str] = "task-space"
    """The controller's kind, as a scenario names it (``controller.kind``)."""

    DIAGNOSTICS: ClassVar[Mapping[str, SignalSpec]] = {}
    """What :meth:`diagnostics` records: fields of the law's output by name,
    with unit, label and shape kind. Every controller records ``u0``."""

    def __init__(self, model: RobotModel) -> None:
        if not isinstance(model, RobotModel):
            raise InvalidInputError(f"model must be a RobotModel, got {type(model).__name__}")
        if model.task_dim != model.nq:
            raise InvalidInputError(
                f"the control law inverts J: it needs as many task axes as joints, "
                f"got m={model.task_dim}, n={model.nq}"
            )
        self._model = model

    @property
    def model(self) -> RobotModel:
        return self._model

    @property
    def dim(self) -> int:
        """Task dimension m."""
        return self._model.task_dim

    @property
    @abstractmethod
    def state_size(self) -> int:
        """Length of the controller's flat state vector."""

    @abstractmethod
    def initial_state(self, e0: Any, de0: Any) -> np.ndarray:
        """The controller state at t = 0, given the initial errors e(0) [m], de(0) [m/s]."""

    @abstractmethod
    def law(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        dr: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> LawOutput:
        """The task-space law: ``u_0`` and the state derivative from the reference,
        the measured tip position [m], velocity [m/s] and contact force [N], and
        the controller state. Broadcasts over leading axes."""

    def diagnostics(self, law: LawOutput) -> dict[str, np.ndarray]:
        """The law output's :attr:`DIAGNOSTICS` fields, by name."""
        return {name: getattr(law, name) for name in self.DIAGNOSTICS}

    def parameters(self) -> dict[str, Any]:
        """The controller's constant parameters, JSON-friendly (stored with results)."""
        return {}

    def compute(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        state: np.ndarray,
        kinematics: tuple[np.ndarray, ...] | None = None,
    ) -> ControlOutput:
        """Joint torque, state derivative and diagnostics at one instant.

        ``q`` [rad], ``dq`` [rad/s] are the measured joint state, ``f`` [N] the
        measured contact force on the tip, ``reference`` the desired
        ``(r_d, dr_d, ddr_d)`` at ``t`` [s], ``state`` the controller state.
        The laws are time-invariant: ``t`` enters only through ``reference``.
        ``kinematics`` is the controller model's ``kinematics(q, dq)``, when
        the caller has it already (the simulator shares it with an identical plant).
        """
        r, dr, J, drift = self._model.kinematics(q, dq) if kinematics is None else kinematics
        law = self.law(reference, r, dr, f, state)
        return ControlOutput(joint_torque(self._model.rnea, q, dq, J, drift, law.u0, f), law)

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """The controller model's kinematics at every sample of a run (N, n)."""
        return Kinematics(*self._model.kinematics_batch(q, dq))

    def compute_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: Kinematics | None = None,
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` over a run: arrays with a leading sample axis N.

        ``kinematics`` is :meth:`kinematics_batch` of the same ``q, dq``, when
        the caller has it already. Returns the torques (N, n) and the law's
        output, evaluated by the same :meth:`law` in one vectorised call.
        """
        kin = self.kinematics_batch(q, dq) if kinematics is None else kinematics
        law = self.law(reference, kin.r, kin.dr, f, states)
        tau = joint_torque_batch(self._model.rnea, q, dq, kin.J, kin.drift, law.u0, f)
        return tau, law
