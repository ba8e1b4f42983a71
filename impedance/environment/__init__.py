"""What the robot meets: the contact models (the paper's bilateral spring,
eq. 5, and a unilateral plane with Kelvin–Voigt or Hunt–Crossley normal laws
and regularised Coulomb friction), unmeasured disturbances, and the force
sensor through which the controller sees the contact.

Independent of the control layer: a controller knows none of these
parameters; it measures the force they produce.
"""

from .. import _exports
from .contact import Contact as Contact
from .contact import LinearContact as LinearContact
from .disturbance import BandLimitedDisturbance as BandLimitedDisturbance
from .disturbance import Disturbance as Disturbance
from .disturbance import NoDisturbance as NoDisturbance
from .disturbance import RotatingDisturbance as RotatingDisturbance
from .friction import RegularisedCoulomb as RegularisedCoulomb
from .normal_law import HuntCrossley as HuntCrossley
from .normal_law import KelvinVoigt as KelvinVoigt
from .normal_law import NormalLaw as NormalLaw
from .plane import UnilateralPlane as UnilateralPlane
from .sensor import Reading as Reading
from .sensor import SensorModel as SensorModel
from .sensor import SensorState as SensorState
from .sensor import SensorStep as SensorStep

_exports.define_all(globals())
