"""Adaptive impedance control of constrained robots (Huang, Ge & Lee), on Pinocchio.

The main entry points::

    import impedance
    result = impedance.simulate(impedance.load_scenario("paper"))
    result.metrics(); result.plot("position"); result.save("out/paper")

The package is layered, bottom up (docs/architecture.md): ``model`` (robot,
trajectories) and ``plotting``; ``environment`` (contact, disturbances,
sensor) and ``control`` (the torque map, the adaptive law, the baselines);
``results``; ``sim``; ``scenario``; ``studies`` (compare, sweeps) and
``viewer``; ``cli``. This module re-exports the public names of the lower
layers; the studies and the viewer are imported on their own
(``impedance.studies``, ``impedance.viewer``).
"""

from ._version import __version__
from .control import (
    AdaptiveGains,
    AdaptiveImpedanceController,
    AdaptiveLawOutput,
    AdaptiveState,
    ClassicalImpedanceController,
    ControlOutput,
    ForceTrackingImpedanceController,
    LawOutput,
    LyapunovDesign,
    TaskSpaceController,
    adaptive_law,
    design_from_Q,
    recover_Q,
)
from .environment import (
    BandLimitedDisturbance,
    LinearContact,
    NoDisturbance,
    RotatingDisturbance,
    SensorModel,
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
from .model import (
    CallableTrajectory,
    CosineTrajectory,
    JointSpaceTerms,
    OperationalSpaceTerms,
    RobotModel,
    RobotSpec,
    TrajectoryPoint,
    operational_space,
    paper_constraint,
    paper_desired,
    paper_desired_as_printed,
    perturbed_model,
)
from .results import Diagnostics, Metrics, SimulationResult, metrics_table
from .scenario import Scenario, build_problem, list_scenarios, load_scenario, simulate
from .sim import ClosedLoop, Problem, SimulationOptions, check_trajectory

__all__ = [
    "AdaptiveGains",
    "AdaptiveImpedanceController",
    "AdaptiveLawOutput",
    "AdaptiveState",
    "BandLimitedDisturbance",
    "CallableTrajectory",
    "ClassicalImpedanceController",
    "ClosedLoop",
    "ControlOutput",
    "CosineTrajectory",
    "Diagnostics",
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
    "RobotSpec",
    "RotatingDisturbance",
    "Scenario",
    "ScenarioError",
    "SensorModel",
    "SimulationError",
    "SimulationOptions",
    "SimulationResult",
    "SingularConfigurationError",
    "TaskSpaceController",
    "TrajectoryPoint",
    "UnknownFrameError",
    "WorkspaceError",
    "__version__",
    "adaptive_law",
    "build_problem",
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
