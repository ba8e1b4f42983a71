"""What a controller takes from the robot and gives back, as named values.

* :class:`Kinematics`: the controller model's tip kinematics over a run;
* :class:`LawOutput`: what every task-space law returns (``u0``, the errors,
  the state derivative ``dstate``); each law returns its own named tuple with
  these fields and its diagnostics;
* :class:`ControlOutput`: one evaluation of a controller, torque and law.
"""

from __future__ import annotations

import warnings
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

__all__ = ["ControlOutput", "Kinematics", "LawOutput"]


class Kinematics(NamedTuple):
    """What the torque map needs of the robot's kinematics, over a run (N, ...):
    :meth:`RobotModel.kinematics_batch <impedance.model.robot.RobotModel.kinematics_batch>`.
    ``m_t`` translation axes, m task rows (``m_t + 3`` for a pose)."""

    r: np.ndarray
    """Tip position [m], (N, m_t)."""
    dr: np.ndarray
    """Tip velocity [m/s], (N, m_t)."""
    J: np.ndarray
    """Task Jacobian [m/rad; rad/rad for a pose's angular rows], (N, m, n)."""
    drift: np.ndarray
    """``dJ dq`` [m/s^2; rad/s^2], (N, m)."""
    R: np.ndarray
    """The task frame's rotation, frame axes in world axes, (N, 3, 3)."""


@runtime_checkable
class LawOutput(Protocol):
    """The fields every controller's law output has (shapes (..., m))."""

    @property
    def u0(self) -> np.ndarray:
        """Commanded task acceleration u_0 [m/s^2]."""
        ...

    @property
    def e(self) -> np.ndarray:
        """Position error r_d - r [m]."""
        ...

    @property
    def de(self) -> np.ndarray:
        """Velocity error dr_d - dr [m/s]."""
        ...

    @property
    def dstate(self) -> np.ndarray:
        """Time derivative of the flat controller state, (..., state_size)."""
        ...


class ControlOutput(NamedTuple):
    """One evaluation of a controller."""

    tau: np.ndarray
    """Joint torque [N m], (n,)."""
    law: Any
    """The law's output (a :class:`LawOutput`): u_0, the errors, the
    controller's diagnostics and the state derivative."""

    @property
    def dstate(self) -> np.ndarray:
        """Time derivative of the controller state, (state_size,)."""
        return self.law.dstate

    @property
    def state_dot(self) -> np.ndarray:
        """Deprecated name of :attr:`dstate` (time derivatives are ``d<name>``)."""
        warnings.warn(
            "ControlOutput.state_dot is deprecated; use ControlOutput.dstate",
            DeprecationWarning,
            stacklevel=2,
        )
        return self.law.dstate
