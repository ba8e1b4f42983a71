"""Closed-loop simulation: the problem, the right-hand sides, the path check,
the continuous and sampled drivers, and :func:`run`, which returns a
:class:`~impedance.results.result.SimulationResult`."""

from .closed_loop import ClosedLoop
from .driver import run
from .options import IMPLICIT_METHODS, METHODS, MODES, SimulationOptions
from .path_check import check_trajectory
from .problem import Problem

__all__ = [
    "IMPLICIT_METHODS",
    "METHODS",
    "MODES",
    "ClosedLoop",
    "Problem",
    "SimulationOptions",
    "check_trajectory",
    "run",
]
