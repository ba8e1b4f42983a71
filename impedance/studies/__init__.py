"""Studies of many runs: several controllers on one scenario
(:mod:`~impedance.studies.comparison`) and parameter sweeps
(:mod:`~impedance.studies.sweeps`)."""

from .comparison import Comparison, check_controllers, compare
from .sweeps import SweepPlan, SweepResult, plan_sweep, run_sweep, sweep

__all__ = [
    "Comparison",
    "SweepPlan",
    "SweepResult",
    "check_controllers",
    "compare",
    "plan_sweep",
    "run_sweep",
    "sweep",
]
