"""Everything one run needs, as validated objects: :class:`Problem`.

Build one directly (e.g. with a user trajectory), or from a scenario with
:func:`impedance.scenario.build_problem`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..control.controller import TaskSpaceController
from ..environment.contact import Contact
from ..environment.disturbance import Disturbance, NoDisturbance
from ..environment.sensor import SensorModel
from ..errors import InvalidInputError, WorkspaceError
from ..model.robot import RobotModel
from ..model.trajectory import Trajectory
from .actuators import Actuators
from .options import SimulationOptions

__all__ = ["DEFAULT_ELBOW", "Problem"]

DEFAULT_ELBOW = 1
""":attr:`Problem.elbow` (``[initial] elbow``) when none is given."""


@dataclass(frozen=True, eq=False)
class Problem:
    """The plant, the controller, the reference and the environment of one run."""

    plant: RobotModel
    """The simulated robot."""
    controller: TaskSpaceController
    """The controller, with its own model of the robot."""
    desired: Trajectory
    """r_d(t) [m]."""
    contact: Contact
    """The contact model, e.g. eq. (5) with the constraint's rest point r_e(t)."""
    f_d: np.ndarray
    """Desired contact force [N] (used for the force error; the law of
    Section 4 does not take it as an input)."""
    disturbance: Disturbance = None  # type: ignore[assignment]  # filled in below
    """Unmeasured f_tilde(t) [N]; ``None`` gives :class:`NoDisturbance` of the
    task's dimension."""
    options: SimulationOptions = field(default_factory=SimulationOptions)
    initial_offset: np.ndarray | None = None
    """r(0) - r_d(0) [m]; the arm starts at rest. Default zero."""
    elbow: int = DEFAULT_ELBOW
    """Initial inverse-kinematics solution by the sign of the last joint (a square
    position task only; other tasks start from the posture task's rest posture)."""
    scenario: dict[str, Any] = field(default_factory=lambda: {"name": "custom"})
    """A JSON-serialisable description, stored with the result."""
    sensor: SensorModel | None = None
    """What the controller measures in sampled mode (noise, bias, filter, delay);
    ``None``: the plant's ``q``, ``dq`` and ``f`` exactly. Continuous mode
    takes only an ideal sensor."""
    actuators: Actuators = None  # type: ignore[assignment]  # filled in below
    """The plant's effort limits and what a saturation does; ``None`` gives the
    plant model's own (:meth:`Actuators.of`: its URDF's, or none)."""

    def __post_init__(self) -> None:
        for name, kind in (
            ("plant", RobotModel),
            ("controller", TaskSpaceController),
            ("desired", Trajectory),
            ("contact", Contact),
            ("options", SimulationOptions),
        ):
            if not isinstance(getattr(self, name), kind):
                raise InvalidInputError(
                    f"Problem.{name}: expected a {kind.__name__}, got "
                    f"{type(getattr(self, name)).__name__}"
                )
        m = self.plant.task_dim
        if self.disturbance is None:
            object.__setattr__(self, "disturbance", NoDisturbance(m))
        if not isinstance(self.disturbance, Disturbance):
            kind = type(self.disturbance).__name__
            raise InvalidInputError(f"Problem.disturbance: expected a Disturbance, got {kind}")
        for name, obj in (
            ("desired", self.desired),
            ("contact", self.contact),
            ("disturbance", self.disturbance),
        ):
            if obj.dim != m:
                raise InvalidInputError(f"{name} has dimension {obj.dim}, the task has {m}")
        if self.controller.model.task_dim != m or self.controller.model.nq != self.plant.nq:
            raise InvalidInputError("the controller's robot model does not match the plant's")
        object.__setattr__(self, "f_d", self.plant.check_r(self.f_d, "f_d [N]"))
        offset = np.zeros(m) if self.initial_offset is None else self.initial_offset
        object.__setattr__(self, "initial_offset", self.plant.check_r(offset, "initial offset"))
        if self.elbow not in (1, -1) or isinstance(self.elbow, bool):
            raise InvalidInputError(f"elbow must be +1 or -1, got {self.elbow!r}")
        if not isinstance(self.scenario, dict):
            raise InvalidInputError(f"Problem.scenario: expected a dict, got {self.scenario!r}")
        if self.options.mode == "sampled":  # the controller's states' forward Euler
            self.controller.check_period(self.options.control_period)
        if self.sensor is not None:
            if not isinstance(self.sensor, SensorModel) or self.sensor.dim != m:
                raise InvalidInputError(f"sensor must be a SensorModel of dimension {m}")
            self.sensor.require_sampled(self.options.mode)
        if self.actuators is None:
            object.__setattr__(self, "actuators", Actuators.of(self.plant))
        if not isinstance(self.actuators, Actuators):
            kind = type(self.actuators).__name__
            raise InvalidInputError(f"Problem.actuators: expected an Actuators, got {kind}")
        self.actuators.check(self.plant.nq)

    @property
    def name(self) -> str:
        """The scenario's name (``"custom"`` when it has none)."""
        return str(self.scenario.get("name", "custom"))

    def ik_options(self) -> dict[str, Any]:
        """What inverse kinematics needs besides the point, for this task: nothing
        for a square position task (the elbow picks the solution), else the
        posture task's rest posture (start and null-space target) and, for a
        pose, the orientation impedance's target."""
        plant, controller = self.plant, self.controller
        if plant.task_rows == plant.nq and not plant.task.is_pose:
            return {}
        orientation = controller.orientation
        return {
            "rest": controller.posture.rest,
            "orientation": None if orientation is None else orientation.target,
            "inertia_weighted": controller.posture.inertia_weighted,
        }

    def initial_state(self) -> np.ndarray:
        """``y(0) = [q0, 0, x_c(0)]`` with ``r(0) = r_d(0) + offset``, the arm at rest
        (for a redundant task at the posture where the posture task is at rest,
        for a pose at the orientation target; :meth:`ik_options`)."""
        ref = self.desired.evaluate(0.0)
        target = ref.p + self.initial_offset
        q0 = self.plant.inverse_kinematics(target, self.elbow, **self.ik_options())
        self.plant.check_invertible(q0)
        outside = self.plant.limit_violations(q0)
        if outside:
            raise WorkspaceError(
                f"the initial posture for r(0) = {target.tolist()} [m] is outside the joint "
                f"limits: {'; '.join(outside)}; move the start of the trajectory"
            )
        dq0 = np.zeros(self.plant.nq)
        r0 = self.plant.forward_kinematics(q0)
        xc0 = self.controller.initial_state(ref.p - r0, ref.v)
        return np.concatenate([q0, dq0, xc0])
