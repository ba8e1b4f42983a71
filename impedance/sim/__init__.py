"""Closed-loop simulation: the problem, the right-hand sides, the path check,
the continuous and sampled drivers, the sampled mode's plants (the package's,
:class:`PinocchioPlant`, and MuJoCo's, :class:`MujocoPlant`), and
:func:`run`, which returns a :class:`~impedance.results.result.SimulationResult`."""

from .. import _exports
from .actuators import Actuators as Actuators
from .closed_loop import ClosedLoop as ClosedLoop
from .driver import run as run
from .hold import PinocchioPlant as PinocchioPlant
from .mujoco_plant import MujocoPlant as MujocoPlant
from .options import ENGINES as ENGINES
from .options import HOLDS as HOLDS
from .options import IMPLICIT_METHODS as IMPLICIT_METHODS
from .options import METHODS as METHODS
from .options import MODES as MODES
from .options import SimulationOptions as SimulationOptions
from .path_check import check_trajectory as check_trajectory
from .problem import Problem as Problem

_exports.define_all(globals())
