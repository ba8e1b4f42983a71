"""Adaptive impedance control of constrained robots (Huang, Ge & Lee), on Pinocchio.

The main entry points::

    import impedance
    result = impedance.simulate(impedance.load_scenario("paper"))
    result.metrics(); result.plot("position"); result.save("out/paper")

See the README for the map from the paper's equations to the code.
"""

from .baselines import ClassicalImpedanceController, ForceTrackingImpedanceController
from .control_law import ControlOutput, LawOutput, TaskSpaceController
from .controller import AdaptiveImpedanceController, AdaptiveState, adaptive_law
from .environment import (
    BandLimitedDisturbance,
    LinearContact,
    NoDisturbance,
    RotatingDisturbance,
)
from .errors import (
    GainsError,
    ImpedanceError,
    InvalidInputError,
    ModelLoadError,
    OutputError,
    ScenarioError,
    SimulationError,
    SingularConfigurationError,
    UnknownFrameError,
    WorkspaceError,
)
from .gains import AdaptiveGains
from .lyapunov import LyapunovDesign, design_from_Q, recover_Q
from .mismatch import perturbed_model
from .result import Metrics, SimulationResult, metrics_table
from .robot import JointSpaceTerms, OperationalSpaceTerms, RobotModel, operational_space
from .scenario import Scenario, list_scenarios, load_scenario
from .simulate import ClosedLoop, Problem, SimulationOptions, check_trajectory, simulate
from .trajectory import (
    CallableTrajectory,
    CosineTrajectory,
    TrajectoryPoint,
    paper_constraint,
    paper_desired,
    paper_desired_as_printed,
)

__version__ = "0.1.0"

__all__ = [
    "AdaptiveGains",
    "AdaptiveImpedanceController",
    "AdaptiveState",
    "BandLimitedDisturbance",
    "CallableTrajectory",
    "ClassicalImpedanceController",
    "ClosedLoop",
    "ControlOutput",
    "CosineTrajectory",
    "ForceTrackingImpedanceController",
    "GainsError",
    "ImpedanceError",
    "InvalidInputError",
    "JointSpaceTerms",
    "LawOutput",
    "LinearContact",
    "LyapunovDesign",
    "Metrics",
    "ModelLoadError",
    "NoDisturbance",
    "OperationalSpaceTerms",
    "OutputError",
    "Problem",
    "RobotModel",
    "RotatingDisturbance",
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "SimulationOptions",
    "SimulationResult",
    "SingularConfigurationError",
    "TaskSpaceController",
    "TrajectoryPoint",
    "UnknownFrameError",
    "WorkspaceError",
    "adaptive_law",
    "check_trajectory",
    "design_from_Q",
    "list_scenarios",
    "load_scenario",
    "metrics_table",
    "operational_space",
    "paper_constraint",
    "paper_desired",
    "paper_desired_as_printed",
    "perturbed_model",
    "recover_Q",
    "simulate",
]
