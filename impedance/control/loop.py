"""A controller in a fixed-rate loop, with its state held for you: :class:`ControlLoop`.

::

    loop = ControlLoop(controller, reference=trajectory, period=1e-3)
    while running:                      # every 1 ms, on the robot's clock
        q, dq, f = robot.read()         # f: on the tip by the environment, world axes
        robot.command(loop(t, q, dq, f))

The first call resets the controller from what it measures (``e(0)``, the
initial state: :meth:`TaskSpaceController.reset
<impedance.control.controller.TaskSpaceController.reset>`); every call is one
:meth:`~impedance.control.controller.TaskSpaceController.step` of ``period``,
the same code the sampled simulation runs. ``loop.command`` is the last
:class:`~impedance.control.step.Command` (its diagnostics), ``loop.state``
the state the next call starts from.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import as_number
from ..errors import InvalidInputError
from .controller import TaskSpaceController
from .step import Command, Measurement, StepState

__all__ = ["ControlLoop"]


class ControlLoop:
    """``tau = loop(t, q, dq, f)``: a controller stepped at a fixed ``period`` [s].

    ``reference`` is a trajectory (anything with ``evaluate(t)``, evaluated at
    each call's ``t``) or a fixed point (a ``TrajectoryPoint``, a ``(p, v, a)``
    tuple, an object with ``position, velocity, acceleration``). ``t`` [s] must
    increase from call to call; the controller's state advances by ``period``
    per call whatever the clock says (a late call is the previous torque held
    longer, as on a real robot). ``tau0`` [N m] is the torque applied before the
    first call (where the rate limit starts; ``None``: no limit on the first).
    """

    def __init__(
        self,
        controller: TaskSpaceController,
        reference: Any,
        period: float,
        *,
        tau0: Any = None,
    ) -> None:
        if not isinstance(controller, TaskSpaceController):
            raise InvalidInputError(
                f"ControlLoop: controller must be a TaskSpaceController, got "
                f"{type(controller).__name__}"
            )
        self.controller = controller
        self.reference = reference
        self.period = as_number(period, "period [s]", low=0.0, strict_low=True)
        self._tau0 = tau0
        self.state: StepState | None = None
        """The state the next call starts from (``None`` before the first)."""
        self.command: Command | None = None
        """The last call's :class:`Command` (torque, next state, diagnostics)."""
        self._t: float | None = None

    def reset(self) -> None:
        """Forget the state: the next call resets the controller again."""
        self.state, self.command, self._t = None, None, None

    def __call__(self, t: float, q: Any, dq: Any, f: Any) -> np.ndarray:
        """The torque [N m] to apply until the next call, from the measured
        ``q`` [rad], ``dq`` [rad/s] and ``f`` [N] at ``t`` [s]."""
        t = as_number(t, "t [s]")
        if self._t is not None and not t > self._t:
            raise InvalidInputError(
                f"ControlLoop: t = {t} s does not follow the previous call's {self._t} s; "
                "call loop.reset() to start again"
            )
        measurement = Measurement(q, dq, f)
        reference = self.reference
        state = self.state
        if state is None:
            state = self.controller.reset(measurement, reference, t, self._tau0)
        else:
            state = state._replace(t=t)
        command = self.controller.step(state, measurement, reference, self.period)
        self.state, self.command, self._t = command.state, command, t
        return command.tau
