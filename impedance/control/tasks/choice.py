"""Which task strategy a controller uses: chosen once, from its task's shape.

* a position task with m = n: :class:`~.square.SquareTask` (the paper's task;
  it adds nothing);
* a position task with m < n: :class:`~.redundant.RedundantTask` (the posture
  torque in the null space);
* a pose task (m = 6): :class:`~.pose.PoseTask` (the orientation impedance on
  the angular rows) around a :class:`~.square.SquareTask` when n = 6 (the UR5)
  or a :class:`~.redundant.RedundantTask` when n > 6 (the Panda).

:func:`task_options` checks and completes the options a controller is given
for its task (the posture, the orientation impedance, the damping) first.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from ...errors import InvalidInputError
from ...model.robot import RobotModel
from ..operational import SingularityDamping
from ..orientation import OrientationImpedance
from ..posture import PostureTask
from .base import TaskStrategy
from .pose import PoseTask
from .redundant import RedundantTask
from .square import SquareTask

__all__ = ["TaskOptions", "choose_task", "task_options"]


class TaskOptions(NamedTuple):
    """A controller's task options, checked and with their defaults (:func:`task_options`)."""

    posture: PostureTask
    """The null-space posture task (applied by a redundant task)."""
    orientation: OrientationImpedance | None
    """A pose task's orientation impedance (``None`` for a position task)."""
    damping: SingularityDamping
    """The damped inverse's schedule (off by default)."""


def task_options(model: RobotModel, posture: Any, orientation: Any, damping: Any) -> TaskOptions:
    """The task options of a controller of ``model``, checked: ``orientation``
    required by a pose task and refused by a position task, ``posture``
    (default: :meth:`PostureTask.create` of ``model``) of the model's n joints,
    ``damping`` a :class:`SingularityDamping` (default: off). Raises
    :class:`InvalidInputError` naming the argument and what to give."""
    task = model.task
    if task.is_pose and not isinstance(orientation, OrientationImpedance):
        raise InvalidInputError(
            f"{model.name}: a pose task needs an orientation impedance for its angular rows "
            f"(orientation=OrientationImpedance(...); in a scenario the [orientation] table), "
            f"got {orientation!r}"
        )
    if not task.is_pose and orientation is not None:
        raise InvalidInputError(
            f"{model.name}: orientation given for a position task ({task.describe()}): it "
            "has no angular rows; use task = 'pose' for a full pose"
        )
    if posture is None:
        posture = PostureTask.create(model)
    if not isinstance(posture, PostureTask) or posture.rest.shape != (model.nq,):
        raise InvalidInputError(
            f"posture must be a PostureTask of {model.nq} joints, got {posture!r}"
        )
    damping = SingularityDamping() if damping is None else damping
    if not isinstance(damping, SingularityDamping):
        raise InvalidInputError(f"damping must be a SingularityDamping, got {damping!r}")
    return TaskOptions(posture, orientation, damping)


def choose_task(model: RobotModel, options: TaskOptions) -> TaskStrategy:
    """The strategy of ``model``'s task (module docstring), with ``options``
    from :func:`task_options` (:class:`InvalidInputError` for a pose task
    without an orientation impedance)."""
    posture, orientation, damping = options
    square = model.task_rows == model.nq
    rows: TaskStrategy = (
        SquareTask(model, damping) if square else RedundantTask(model, posture, damping)
    )
    if not model.task.is_pose:
        return rows
    if orientation is None:
        raise InvalidInputError(f"{model.name}: a pose task needs an orientation impedance")
    return PoseTask(model, orientation, rows, damping)
