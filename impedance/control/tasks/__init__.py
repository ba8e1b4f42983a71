"""The task strategies of :class:`~impedance.control.controller.TaskSpaceController`:
how a square, a redundant and a pose task turn the law's ``u₀`` into joint
torque, each chosen once when the controller is built
(:func:`~impedance.control.tasks.choice.choose_task`)."""

from ... import _exports
from .base import TASK_DIAGNOSTICS as TASK_DIAGNOSTICS
from .base import TaskStrategy as TaskStrategy
from .choice import TaskOptions as TaskOptions
from .choice import choose_task as choose_task
from .choice import task_options as task_options
from .pose import PoseTask as PoseTask
from .redundant import RedundantTask as RedundantTask
from .square import SquareTask as SquareTask

_exports.define_all(globals())
