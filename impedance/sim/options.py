"""How a run is integrated: horizon, sampling, control timing and solver settings."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import as_choice, as_number
from ..errors import InvalidInputError

__all__ = ["IMPLICIT_METHODS", "METHODS", "MODES", "SimulationOptions"]

METHODS = ("auto", "RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
"""``simulation.method`` values: ``"auto"`` or a :func:`scipy.integrate.solve_ivp` method."""
IMPLICIT_METHODS = ("Radau", "BDF", "LSODA")
"""Methods that use the right-hand side's Jacobian (:meth:`ClosedLoop.jacobian`)."""
MODES = ("continuous", "sampled")
"""``simulation.mode`` values."""


@dataclass(frozen=True)
class SimulationOptions:
    """How to integrate. Times in seconds."""

    horizon: float = 10.0
    """End time [s] (the run starts at 0)."""
    sample_period: float = 5e-3
    """Spacing of the result's samples [s]. 200 Hz resolves the paper's signals
    (the fastest, the 5 rad/s disturbance, gets 250 samples a period); each
    sample costs one kinematics and one RNEA pass to reconstruct."""
    mode: str = "continuous"
    """``"continuous"`` or ``"sampled"`` (zero-order hold at ``control_period``)."""
    control_period: float = 1e-3
    """Controller period in sampled mode [s]."""
    method: str = "auto"
    """A :func:`scipy.integrate.solve_ivp` method, or ``"auto"``: ``"LSODA"`` in
    continuous mode (it switches to a stiff method when large adaptation gains
    make the loop stiff, and took a third of RK45's evaluations on the
    paper run), ``"RK45"`` in sampled mode (restarted at every hold interval,
    where a one-step method needs a single step). See :meth:`solver`."""
    rtol: float = 5e-8
    """Relative tolerance; with ``atol`` it keeps the paper runs' tip positions
    within 1e-7 m of a 100x tighter solution (tested)."""
    atol: float = 1e-10
    """Absolute tolerance."""

    def __post_init__(self) -> None:
        units = {"horizon": "[s]", "sample_period": "[s]", "control_period": "[s]"}
        for name in ("horizon", "sample_period", "control_period", "rtol", "atol"):
            value = as_number(
                getattr(self, name),
                f"simulation.{name}",
                low=0.0,
                strict_low=True,
                unit=units.get(name, ""),
            )
            object.__setattr__(self, name, value)
        as_choice(self.mode, "simulation.mode", MODES)
        as_choice(self.method, "simulation.method", METHODS)
        if self.sample_period > self.horizon:
            raise InvalidInputError(
                f"simulation.sample_period {self.sample_period} s exceeds the horizon "
                f"{self.horizon} s"
            )
        if self.mode == "sampled":
            ratio = self.sample_period / self.control_period
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InvalidInputError(
                    f"sampled mode records at control instants: simulation.sample_period "
                    f"({self.sample_period} s) must be a whole multiple of "
                    f"simulation.control_period ({self.control_period} s)"
                )

    def solver(self) -> str:
        """The :func:`~scipy.integrate.solve_ivp` method used (``"auto"`` resolved)."""
        if self.method != "auto":
            return self.method
        return "LSODA" if self.mode == "continuous" else "RK45"

    def sample_times(self) -> np.ndarray:
        """The result's time grid [s]: 0, sample_period, ..., horizon."""
        count = round(self.horizon / self.sample_period)
        return np.linspace(0.0, count * self.sample_period, count + 1)
