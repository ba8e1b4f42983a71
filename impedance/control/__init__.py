"""Controllers: the shared interface and torque map of Section 4, the paper's
adaptive scheme (:mod:`~impedance.control.adaptive`) and the fixed-impedance
baselines (:mod:`~impedance.control.baselines`); for redundant and spatial
arms the operational-space torque map (:mod:`~impedance.control.operational`),
the posture task and the orientation impedance; the discrete-time API
(:meth:`TaskSpaceController.step`, :class:`ControlLoop`, torque limits, a
wrist sensor's convention: :mod:`~impedance.control.step`).

Independent of the environment layer: a controller measures the contact force
and knows none of the contact's parameters.
"""

from .. import _exports
from .adaptive import *  # noqa: F403
from .baselines import *  # noqa: F403
from .controller import DEFAULT_MAX_CONDITION as DEFAULT_MAX_CONDITION
from .controller import TaskSpaceController as TaskSpaceController
from .force_sensor import ForceSensor as ForceSensor
from .loop import ControlLoop as ControlLoop
from .operational import OperationalTerms as OperationalTerms
from .operational import SingularityDamping as SingularityDamping
from .operational import operational_terms as operational_terms
from .operational import operational_torque as operational_torque
from .operational import operational_torque_square as operational_torque_square
from .operational import torque_bound as torque_bound
from .orientation import OrientationImpedance as OrientationImpedance
from .output import ControlOutput as ControlOutput
from .output import Kinematics as Kinematics
from .output import LawOutput as LawOutput
from .posture import PostureTask as PostureTask
from .step import Command as Command
from .step import Measurement as Measurement
from .step import StepState as StepState
from .step import TorqueLimits as TorqueLimits
from .surface_following import SurfaceFollowing as SurfaceFollowing

_exports.define_all(globals())
