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

The names are loaded when first used (PEP 562): ``import impedance`` and the
command line's ``impedance list`` or ``--help`` do not import NumPy, SciPy,
Pinocchio or matplotlib until a name that needs them is asked for.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._version import __version__

if TYPE_CHECKING:  # the same names, for type checkers and editors
    from .control import (
        AdaptiveGains,
        AdaptiveImpedanceController,
        AdaptiveLawOutput,
        AdaptiveState,
        ClassicalImpedanceController,
        Command,
        ControlLoop,
        ControlOutput,
        ForceSensor,
        ForceTrackingImpedanceController,
        LawOutput,
        LyapunovDesign,
        Measurement,
        StepState,
        TaskSpaceController,
        TorqueLimits,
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
        OptionalDependencyError,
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
    from .results import (
        Diagnostics,
        Metrics,
        SimulationResult,
        metrics_table,
    )
    from .scenario import (
        Scenario,
        build_problem,
        list_scenarios,
        load_scenario,
        simulate,
    )
    from .sim import (
        ClosedLoop,
        Problem,
        SimulationOptions,
        check_trajectory,
    )

_EXPORTS: dict[str, tuple[str, ...]] = {
    # sub-package: the public names it gives this module
    "control": (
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
        "LawOutput",
        "LyapunovDesign",
        "Measurement",
        "StepState",
        "TaskSpaceController",
        "TorqueLimits",
        "adaptive_law",
        "design_from_Q",
        "recover_Q",
    ),
    "environment": (
        "BandLimitedDisturbance",
        "LinearContact",
        "NoDisturbance",
        "RotatingDisturbance",
        "SensorModel",
    ),
    "errors": (
        "GainsError",
        "ImpedanceError",
        "InvalidInputError",
        "ModelLoadError",
        "OptionalDependencyError",
        "OutputError",
        "ScenarioError",
        "SimulationError",
        "SingularConfigurationError",
        "UnknownFrameError",
        "WorkspaceError",
    ),
    "model": (
        "CallableTrajectory",
        "CosineTrajectory",
        "JointSpaceTerms",
        "OperationalSpaceTerms",
        "RobotModel",
        "RobotSpec",
        "TrajectoryPoint",
        "operational_space",
        "paper_constraint",
        "paper_desired",
        "paper_desired_as_printed",
        "perturbed_model",
    ),
    "results": (
        "Diagnostics",
        "Metrics",
        "SimulationResult",
        "metrics_table",
    ),
    "scenario": (
        "Scenario",
        "build_problem",
        "list_scenarios",
        "load_scenario",
        "simulate",
    ),
    "sim": (
        "ClosedLoop",
        "Problem",
        "SimulationOptions",
        "check_trajectory",
    ),
}
_HOME = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
    "AdaptiveGains",
    "AdaptiveImpedanceController",
    "AdaptiveLawOutput",
    "AdaptiveState",
    "BandLimitedDisturbance",
    "CallableTrajectory",
    "ClassicalImpedanceController",
    "ClosedLoop",
    "Command",
    "ControlLoop",
    "ControlOutput",
    "CosineTrajectory",
    "Diagnostics",
    "ForceSensor",
    "ForceTrackingImpedanceController",
    "GainsError",
    "ImpedanceError",
    "InvalidInputError",
    "JointSpaceTerms",
    "LawOutput",
    "LinearContact",
    "LyapunovDesign",
    "Measurement",
    "Metrics",
    "ModelLoadError",
    "NoDisturbance",
    "OperationalSpaceTerms",
    "OptionalDependencyError",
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
    "StepState",
    "TaskSpaceController",
    "TorqueLimits",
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
"""Every public name; tests/test_lazy_imports.py checks it against _EXPORTS."""


_MODULES = (
    "cli",
    "control",
    "environment",
    "errors",
    "io",
    "model",
    "plotting",
    "resources",
    "results",
    "scenario",
    "signals",
    "sim",
    "studies",
    "viewer",
)
"""The sub-packages and modules reachable as attributes (``impedance.model``)
without an import of their own, as when this module imported them all."""


def __getattr__(name: str) -> Any:
    """Import the sub-package that defines ``name`` on first use (PEP 562)."""
    if name in _MODULES:
        return importlib.import_module(f".{name}", __name__)
    module = _HOME.get(name)
    if module is None:
        raise AttributeError(f"module 'impedance' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # later lookups do not come here
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, *_MODULES})
