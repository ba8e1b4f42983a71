"""Baseline controllers with a fixed target impedance: classical (eq. 4) and
force-tracking. They share the adaptive controller's torque map."""

from .classical import ClassicalImpedanceController, ImpedanceLawOutput
from .force_tracking import ForceTrackingImpedanceController, ForceTrackingLawOutput

__all__ = [
    "ClassicalImpedanceController",
    "ForceTrackingImpedanceController",
    "ForceTrackingLawOutput",
    "ImpedanceLawOutput",
]
