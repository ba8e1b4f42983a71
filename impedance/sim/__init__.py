"""Closed-loop simulation: the problem, the right-hand sides, the path check,
the continuous and sampled drivers, the sampled mode's plants (the package's,
:class:`PinocchioPlant`, and MuJoCo's, :class:`MujocoPlant`), and
:func:`run`, which returns a :class:`~impedance.results.result.SimulationResult`."""

from .closed_loop import ClosedLoop
from .driver import run
from .hold import PinocchioPlant
from .mujoco_plant import MujocoPlant
from .options import ENGINES, HOLDS, IMPLICIT_METHODS, METHODS, MODES, SimulationOptions
from .path_check import check_trajectory
from .problem import Problem

__all__ = [
    "ENGINES",
    "HOLDS",
    "IMPLICIT_METHODS",
    "METHODS",
    "MODES",
    "ClosedLoop",
    "MujocoPlant",
    "PinocchioPlant",
    "Problem",
    "SimulationOptions",
    "check_trajectory",
    "run",
]
