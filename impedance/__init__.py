"""Adaptive impedance control of constrained robots (Huang, Ge & Lee), on Pinocchio."""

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
from .robot import JointSpaceTerms, OperationalSpaceTerms, RobotModel, operational_space

__version__ = "0.1.0"

__all__ = [
    "GainsError",
    "ImpedanceError",
    "InvalidInputError",
    "JointSpaceTerms",
    "ModelLoadError",
    "OperationalSpaceTerms",
    "OutputError",
    "RobotModel",
    "ScenarioError",
    "SimulationError",
    "SingularConfigurationError",
    "UnknownFrameError",
    "WorkspaceError",
    "operational_space",
]
