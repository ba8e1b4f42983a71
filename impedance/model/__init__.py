"""The robot and what it is asked to do: the Pinocchio model seen through one
task frame (its translation or its pose, :mod:`~impedance.model.task`), the
dynamic terms of eqs. (1)-(3), the orientation error, trajectories, model
mismatch.

The lowest physical layer: it imports nothing of the package but the
errors, validators and data folders.
"""

from .mismatch import perturbed_model
from .orientation import orientation_error, rotation_from_rpy
from .paper import PAPER_GRAVITY, paper_constraint, paper_desired, paper_desired_as_printed
from .robot import RobotModel
from .spec import RobotSpec
from .task import TaskSpace
from .terms import (
    JointSpaceTerms,
    OperationalSpaceTerms,
    check_invertible,
    operational_space,
    singular_values,
)
from .trajectory import CallableTrajectory, CosineTrajectory, Trajectory, TrajectoryPoint

__all__ = [
    "PAPER_GRAVITY",
    "CallableTrajectory",
    "CosineTrajectory",
    "JointSpaceTerms",
    "OperationalSpaceTerms",
    "RobotModel",
    "RobotSpec",
    "TaskSpace",
    "Trajectory",
    "TrajectoryPoint",
    "check_invertible",
    "operational_space",
    "orientation_error",
    "paper_constraint",
    "paper_desired",
    "paper_desired_as_printed",
    "perturbed_model",
    "rotation_from_rpy",
    "singular_values",
]
