"""What the robot meets: the contact model (eq. 5), unmeasured disturbances,
and the force sensor through which the controller sees the contact.

Independent of the control layer: a controller knows none of these
parameters; it measures the force they produce.
"""

from .contact import Contact, LinearContact
from .disturbance import BandLimitedDisturbance, Disturbance, NoDisturbance, RotatingDisturbance
from .sensor import Reading, SensorModel, SensorState, SensorStep

__all__ = [
    "BandLimitedDisturbance",
    "Contact",
    "Disturbance",
    "LinearContact",
    "NoDisturbance",
    "Reading",
    "RotatingDisturbance",
    "SensorModel",
    "SensorState",
    "SensorStep",
]
