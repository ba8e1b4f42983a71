"""Baseline controllers with a fixed target impedance: classical (eq. 4) and
force-tracking. They share the adaptive controller's torque map."""

from ... import _exports
from .classical import ClassicalImpedanceController as ClassicalImpedanceController
from .classical import ImpedanceLawOutput as ImpedanceLawOutput
from .force_tracking import ForceTrackingImpedanceController as ForceTrackingImpedanceController
from .force_tracking import ForceTrackingLawOutput as ForceTrackingLawOutput

_exports.define_all(globals())
