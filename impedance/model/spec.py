"""How a robot was loaded: the typed record every result keeps of its robot.

A :class:`RobotSpec` names the robot's description (a URDF file, or a robot
of ``example-robot-data``), the joints locked out of it, the task frame, the
task's kind (``"position"`` or ``"pose"``, :mod:`impedance.model.task`) and
axes and the gravity vector: enough to load the same robot again
(:meth:`RobotModel.from_spec <impedance.model.robot.RobotModel.from_spec>`),
so that a saved run replays on the robot it ran on. Its ``joint_names`` let a
reader check that what it loaded is that robot.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from .._validate import as_choice, as_string, as_vector
from ..errors import InvalidInputError
from .task import AXES, TASK_KINDS, check_task_axes

__all__ = ["AXES", "SOURCES", "RobotSpec", "check_task_axes"]

Source = Literal["urdf", "example_robot_data", "model"]

SOURCES: tuple[str, ...] = ("urdf", "example_robot_data", "model")
"""Where a robot comes from: a URDF file, example-robot-data by name, or a
Pinocchio model built in Python (which cannot be loaded again from its spec)."""


@dataclass(frozen=True)
class RobotSpec:
    """The typed metadata of a robot (see the module docstring)."""

    source: Source
    """``"urdf"``, ``"example_robot_data"`` or ``"model"``."""
    name: str
    """The URDF: a bundled file name (``urdf/``) or an absolute path; the
    example-robot-data name; or the model's name."""
    frame: str
    """The task frame, whose origin is the task point ``r``."""
    task_axes: tuple[str, ...]
    """World axes that form ``r``, e.g. ``("x", "y")``."""
    gravity: tuple[float, float, float]
    """Gravity [m/s^2], world frame."""
    locked_joints: tuple[str, ...] = ()
    """Joints removed from the description (held at their reference position)."""
    joint_names: tuple[str, ...] = ()
    """The model's joints after locking, in order (n of them)."""
    task: str = "position"
    """The task's kind: ``"position"`` (the translation along ``task_axes``) or
    ``"pose"`` (translation and orientation). Results written before the kind
    existed were all position tasks."""

    def __post_init__(self) -> None:
        as_choice(self.source, "robot source", SOURCES)
        as_choice(self.task, "robot task", TASK_KINDS)
        as_string(self.name, "robot name")
        as_string(self.frame, "robot frame")
        if isinstance(self.task_axes, str):
            raise InvalidInputError(
                f"robot task_axes: expected a list of names, got the string {self.task_axes!r}"
            )
        try:
            axes = check_task_axes(self.task_axes)
        except InvalidInputError as exc:
            raise InvalidInputError(f"robot {exc}") from None
        object.__setattr__(self, "task_axes", axes)
        for field_name in ("locked_joints", "joint_names"):
            value = getattr(self, field_name)
            if isinstance(value, str) or not all(isinstance(v, str) for v in value):
                raise InvalidInputError(
                    f"robot {field_name}: expected a list of names, got {value!r}"
                )
            object.__setattr__(self, field_name, tuple(value))
        gravity = as_vector(self.gravity, 3, "robot gravity [m/s^2]")
        object.__setattr__(self, "gravity", tuple(float(g) for g in gravity))

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return len(self.joint_names)

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly copy (lists for tuples)."""
        return {
            "source": self.source,
            "name": self.name,
            "frame": self.frame,
            "task_axes": list(self.task_axes),
            "gravity": list(self.gravity),
            "locked_joints": list(self.locked_joints),
            "joint_names": list(self.joint_names),
            "task": self.task,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> RobotSpec:
        """The spec :meth:`as_dict` wrote; :class:`InvalidInputError` naming what is wrong."""
        if not isinstance(data, Mapping):
            raise InvalidInputError(f"robot: expected a table, got {data!r}")
        required = ("source", "name", "frame", "task_axes", "gravity")
        missing = [key for key in required if key not in data]
        if missing:
            raise InvalidInputError(f"robot: missing {', '.join(missing)}")
        known = {*required, "locked_joints", "joint_names", "task"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InvalidInputError(f"robot: unknown key(s) {', '.join(unknown)}")
        return cls(**{key: data[key] for key in data})
