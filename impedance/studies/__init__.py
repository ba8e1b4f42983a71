"""Studies of many runs: several controllers on one scenario
(:mod:`~impedance.studies.comparison`) and parameter sweeps
(:mod:`~impedance.studies.sweeps`)."""

from .. import _exports
from .comparison import Comparison as Comparison
from .comparison import check_controllers as check_controllers
from .comparison import compare as compare
from .sweeps import *  # noqa: F403

_exports.define_all(globals())
