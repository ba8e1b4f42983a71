"""The robot and what it is asked to do: the Pinocchio model seen through one
task frame (its translation or its pose, :mod:`~impedance.model.task`), the
dynamic terms of eqs. (1)-(3), the orientation error, trajectories, model
mismatch.

The lowest physical layer: it imports nothing of the package but the
errors, validators and data folders.
"""

from .. import _exports
from .mismatch import perturbed_model as perturbed_model
from .orientation import orientation_error as orientation_error
from .orientation import rotation_from_rpy as rotation_from_rpy
from .paper import PAPER_GRAVITY as PAPER_GRAVITY
from .paper import paper_constraint as paper_constraint
from .paper import paper_desired as paper_desired
from .paper import paper_desired_as_printed as paper_desired_as_printed
from .robot import RobotModel as RobotModel
from .spec import RobotSpec as RobotSpec
from .task import TaskSpace as TaskSpace
from .terms import JointSpaceTerms as JointSpaceTerms
from .terms import OperationalSpaceTerms as OperationalSpaceTerms
from .terms import check_invertible as check_invertible
from .terms import operational_space as operational_space
from .terms import singular_values as singular_values
from .trajectory import CallableTrajectory as CallableTrajectory
from .trajectory import CosineTrajectory as CosineTrajectory
from .trajectory import Trajectory as Trajectory
from .trajectory import TrajectoryPoint as TrajectoryPoint

_exports.define_all(globals())
