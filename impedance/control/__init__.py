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

from .adaptive import (
    AdaptiveGains,
    AdaptiveImpedanceController,
    AdaptiveLawOutput,
    AdaptiveState,
    LyapunovDesign,
    adaptive_law,
    design_from_Q,
    recover_Q,
)
from .baselines import ClassicalImpedanceController, ForceTrackingImpedanceController
from .controller import DEFAULT_MAX_CONDITION, TaskSpaceController
from .force_sensor import ForceSensor
from .loop import ControlLoop
from .operational import (
    OperationalTerms,
    SingularityDamping,
    operational_terms,
    operational_torque,
    torque_bound,
)
from .orientation import OrientationImpedance
from .output import ControlOutput, Kinematics, LawOutput
from .posture import PostureTask
from .step import Command, Measurement, StepState, TorqueLimits
from .torque_map import joint_torque

__all__ = [
    "DEFAULT_MAX_CONDITION",
    "AdaptiveGains",
    "AdaptiveImpedanceController",
    "AdaptiveLawOutput",
    "AdaptiveState",
    "ClassicalImpedanceController",
    "Command",
    "ControlLoop",
    "ControlOutput",
    "ForceSensor",
    "ForceTrackingImpedanceController",
    "Kinematics",
    "LawOutput",
    "LyapunovDesign",
    "Measurement",
    "OperationalTerms",
    "OrientationImpedance",
    "PostureTask",
    "SingularityDamping",
    "StepState",
    "TaskSpaceController",
    "TorqueLimits",
    "adaptive_law",
    "design_from_Q",
    "joint_torque",
    "operational_terms",
    "operational_torque",
    "recover_Q",
    "torque_bound",
]
