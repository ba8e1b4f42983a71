"""What a robot is, checked once: the base of :class:`~impedance.model.robot.RobotModel`.

A :class:`RobotDescription` holds the validated, frozen description of a
fixed-base robot seen through one task frame: its Pinocchio model (a private
copy, gravity set on it, never modified afterwards), the task frame, the task
(a :class:`~impedance.model.task.TaskSpace`), gravity, the joint limits
(:mod:`~impedance.model.joint_limits`), the actuators' effort and velocity
limits (:mod:`~impedance.model.actuator_limits`), the reference posture, the largest
condition number of ``J`` accepted, its name and where it was loaded from
(:attr:`~RobotDescription.spec`). It answers what describes the robot (its
properties, :meth:`~RobotDescription.same_robot`) and checks a joint vector or a
task vector against it (:meth:`~RobotDescription.check_q`,
:meth:`~RobotDescription.check_r`, :meth:`~RobotDescription.check_limits`).
It evaluates nothing: :class:`~impedance.model.robot.RobotModel` adds the
evaluator (the robot's one ``pinocchio.Data``), the dynamic terms, inverse
kinematics and the loaders.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .._validate import as_number, as_vector, check_magnitude
from ..bounds import MAX_GRAVITY
from ..errors import InvalidInputError
from .actuator_limits import ActuatorLimits
from .joint_limits import JointLimits
from .loading import Source, check_structure
from .spec import RobotSpec
from .task import TaskSpace

__all__ = ["RobotDescription"]


class RobotDescription:
    """A fixed-base robot's model, task frame, task, limits and posture, validated.

    The parameters are :class:`~impedance.model.robot.RobotModel`'s (documented
    there); a bad one raises :class:`~impedance.errors.InvalidInputError` (or
    :class:`~impedance.errors.ModelLoadError` for a model's structure, joint
    limits and frame) naming it.
    """

    def __init__(
        self,
        pin_model: pin.Model,
        frame: str,
        task_axes: Sequence[str] | None = None,
        gravity: Sequence[float] | np.ndarray | None = None,
        *,
        max_condition: float = 1e6,
        name: str | None = None,
        source: Source | None = None,
        task: str = "position",
        reference_posture: Sequence[float] | np.ndarray | None = None,
    ) -> None:
        if not isinstance(pin_model, pin.Model):
            raise InvalidInputError(
                f"pin_model: expected a pinocchio.Model, got {type(pin_model).__name__}"
            )
        if not isinstance(frame, str):
            raise InvalidInputError(f"frame: expected a frame name (str), got {frame!r}")
        model = pin.Model(pin_model)
        check_structure(model, frame, name or model.name)
        self._task = TaskSpace.create(task, task_axes, model.nv, robot=name or model.name)
        self._axes = self._task.axes
        if gravity is not None:
            g = as_vector(gravity, 3, "gravity [m/s^2]")
            check_magnitude(g, "gravity [m/s^2]", bound=MAX_GRAVITY, bound_name="MAX_GRAVITY")
            model.gravity = pin.Motion(g, np.zeros(3))
        self._max_condition = as_number(max_condition, "max_condition", low=1.0, strict_low=True)
        self._model = model
        self._frame_name = frame
        self._name = name or model.name
        self._source = source if source is not None else ("model", self._name, ())
        self._limits = JointLimits.of(model, self._name)
        self._actuators = ActuatorLimits.of(model, self._name)
        if reference_posture is None:  # the neutral posture, moved into the limits where outside
            posture = np.clip(pin.neutral(model), self._limits.lower, self._limits.upper)
        else:
            posture = as_vector(
                reference_posture, model.nv, f"{self._name}: reference_posture [rad]"
            )
        self._reference_posture = np.asarray(posture, dtype=float).copy()
        self._reference_posture.flags.writeable = False
        self.check_limits(self._reference_posture, "reference_posture [rad]")

    # ---------------------------------------------------------------- properties
    @property
    def pin_model(self) -> pin.Model:
        """The underlying Pinocchio model. Do not modify it."""
        return self._model

    @property
    def name(self) -> str:
        return self._name

    @property
    def nq(self) -> int:
        """Number of joints n (nq = nv)."""
        return self._model.nv

    @property
    def task_dim(self) -> int:
        """Dimension of ``r`` and of the laws' task vectors: the task's translation
        axes (m for a position task, 3 for a pose)."""
        return len(self._axes)

    @property
    def task_axes(self) -> tuple[str, ...]:
        return self._axes

    @property
    def task(self) -> TaskSpace:
        """The task space: its kind and translation axes."""
        return self._task

    @property
    def task_rows(self) -> int:
        """Rows m of the task Jacobian: ``task_dim``, plus 3 for a pose."""
        return self._task.dim

    @property
    def lower_limits(self) -> np.ndarray:
        """Lower joint position limits [rad] (the URDF's), read-only, (n,)."""
        return self._limits.lower

    @property
    def upper_limits(self) -> np.ndarray:
        """Upper joint position limits [rad] (the URDF's), read-only, (n,)."""
        return self._limits.upper

    @property
    def effort_limit(self) -> np.ndarray | None:
        """Joint effort limits [N m] (the URDF's), read-only (n,); ``None`` when
        the model declares none (``inf`` for a joint without one)."""
        return self._actuators.effort

    @property
    def velocity_limit(self) -> np.ndarray | None:
        """Joint velocity limits [rad/s] (the URDF's), read-only (n,); ``None``
        when the model declares none (``inf`` for a joint without one)."""
        return self._actuators.velocity

    @property
    def actuator_limits(self) -> ActuatorLimits:
        """The effort and velocity limits together."""
        return self._actuators

    @property
    def reference_posture(self) -> np.ndarray:
        """The robot's reference joint positions [rad], read-only (constructor)."""
        return self._reference_posture

    @property
    def frame(self) -> str:
        """Name of the end-effector frame."""
        return self._frame_name

    @property
    def gravity(self) -> np.ndarray:
        """Gravity [m/s^2], world frame (a copy)."""
        return self._model.gravity.linear.copy()

    @property
    def max_condition(self) -> float:
        return self._max_condition

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self._model.names[1:])

    @property
    def spec(self) -> RobotSpec:
        """How this robot was loaded (typed metadata, stored with every result)."""
        kind, name, locked = self._source
        return RobotSpec(
            source=kind,  # type: ignore[arg-type]
            name=name,
            frame=self._frame_name,
            task_axes=self._axes,
            gravity=tuple(self.gravity.tolist()),
            locked_joints=locked,
            joint_names=self.joint_names,
            task=self._task.kind,
        )

    def __repr__(self) -> str:
        task = "" if not self._task.is_pose else ", task='pose'"
        return (
            f"{type(self).__name__}(name={self._name!r}, n={self.nq}, "
            f"frame={self._frame_name!r}, task_axes={self._axes}{task}, "
            f"gravity={self.gravity.tolist()})"
        )

    def same_robot(self, other: RobotDescription) -> bool:
        """True when ``other`` has the same Pinocchio model (kinematics, inertias,
        gravity), end-effector frame and task axes, so it computes the same values."""
        return (
            isinstance(other, RobotDescription)
            and self._frame_name == other._frame_name
            and self._task == other._task
            and self._model == other._model
        )

    # ---------------------------------------------------------------- validation
    def check_q(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new finite vector of length n, or :class:`InvalidInputError`."""
        return as_vector(q, self.nq, f"{self._name}: {name}")

    def check_r(self, r, name: str = "r [m]") -> np.ndarray:
        """``r`` as a new finite vector of length m, or :class:`InvalidInputError`."""
        return as_vector(r, self.task_dim, f"{self._name}: {name}")

    def limit_violations(self, q) -> list[str]:
        """The joints of ``q`` [rad] outside their limits, each as
        ``"name = value rad < lower"`` (or ``> upper``); empty when within."""
        return self._limits.violations(q)

    def check_limits(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new vector of length n within the joint limits, or
        :class:`InvalidInputError` naming the joints outside them."""
        return self._limits.check(self.check_q(q, name), name, self._name)
