"""What the robot meets: the contact models (the paper's bilateral spring,
eq. 5, and a unilateral plane with Kelvin–Voigt or Hunt–Crossley normal laws
and regularised Coulomb friction), unmeasured disturbances, and the force
sensor through which the controller sees the contact.

Independent of the control layer: a controller knows none of these
parameters; it measures the force they produce.
"""

from .contact import Contact, LinearContact
from .disturbance import BandLimitedDisturbance, Disturbance, NoDisturbance, RotatingDisturbance
from .friction import RegularisedCoulomb
from .normal_law import HuntCrossley, KelvinVoigt, NormalLaw
from .plane import UnilateralPlane
from .sensor import Reading, SensorModel, SensorState, SensorStep

__all__ = [
    "BandLimitedDisturbance",
    "Contact",
    "Disturbance",
    "HuntCrossley",
    "KelvinVoigt",
    "LinearContact",
    "NoDisturbance",
    "NormalLaw",
    "Reading",
    "RegularisedCoulomb",
    "RotatingDisturbance",
    "SensorModel",
    "SensorState",
    "SensorStep",
    "UnilateralPlane",
]
