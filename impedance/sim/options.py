"""How a run is integrated: horizon, sampling, control timing and solver
settings (:class:`SimulationOptions`, whose fields are the scenario's
``[simulation]`` and ``[plant]`` keys)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import bounds
from .._params import Choice, Integer, Number, check_fields, param
from ..errors import InvalidInputError

__all__ = [
    "ENGINES",
    "HOLDS",
    "IMPLICIT_METHODS",
    "METHODS",
    "MODES",
    "PHYSICS_INTEGRATORS",
    "SimulationOptions",
]

METHODS = ("auto", "RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
"""``simulation.method`` values: ``"auto"`` or a :func:`scipy.integrate.solve_ivp` method."""
IMPLICIT_METHODS = ("Radau", "BDF", "LSODA")
"""Methods that use the right-hand side's Jacobian (:meth:`ClosedLoop.jacobian`)."""
MODES = ("continuous", "sampled")
"""``simulation.mode`` values."""
HOLDS = ("heun", "rk4", "adaptive")
"""``simulation.hold`` values: how the sampled mode integrates the plant over a
hold (:mod:`impedance.sim.hold`)."""
ENGINES = ("pinocchio", "mujoco")
"""``plant.engine`` values: the package's plant, or MuJoCo's (sampled mode)."""
PHYSICS_INTEGRATORS = ("RK4", "Euler", "implicitfast")
"""``plant.integrator`` values: MuJoCo's integrator for its physics steps."""

_SIM, _PLANT = "simulation.", "plant."
"""The scenario tables of the options: ``[simulation]`` and ``[plant]``."""


@dataclass(frozen=True)
class SimulationOptions:
    """How to integrate. Times in seconds.

    Every field is a :func:`~impedance._params.param`: its default, check,
    unit and scenario key (``[simulation]``, and ``[plant]`` for the engine)
    are written here once; the scenario schema's ``[simulation]`` and
    ``[plant]`` tables are made from them."""

    horizon: float = param(10.0, Number(0.0, strict_low=True), "", unit="[s]", key=_SIM + "horizon")
    """End time [s] (the run starts at 0)."""
    sample_period: float = param(
        5e-3,
        Number(0.0, strict_low=True),
        "result sampling",
        unit="[s]",
        key=_SIM + "sample_period",
    )
    """Spacing of the result's samples [s]. 200 Hz resolves the paper's signals
    (the fastest, the 5 rad/s disturbance, gets 250 samples a period); each
    sample costs one kinematics and one RNEA pass to reconstruct."""
    mode: str = param("continuous", Choice(MODES), "controller timing", key=_SIM + "mode")
    """``"continuous"`` or ``"sampled"`` (zero-order hold at ``control_period``)."""
    control_period: float = param(
        1e-3, Number(0.0, strict_low=True), "sampled mode", unit="[s]", key=_SIM + "control_period"
    )
    """Controller period in sampled mode [s]."""
    hold: str = param(
        "rk4",
        Choice(HOLDS),
        "sampled mode: the plant over a hold, fixed-step rk4 or heun (2nd order, faster) "
        "or adaptive (method, rtol, atol)",
        key=_SIM + "hold",
    )
    """Sampled mode: the plant over a hold by a fixed-step ``"rk4"`` or
    ``"heun"`` (second order, faster; the holds where a unilateral
    contact may switch by the event-locating solver), or ``"adaptive"``:
    ``method`` at ``rtol``, ``atol`` on every hold (what the sampled mode did
    before; the accuracy of each in :mod:`impedance.sim.hold`, the speed on the
    benchmark page)."""
    hold_steps: int = param(
        1,
        Integer(1, bounds.MAX_STEPS_PER_HOLD),
        "sampled mode, hold = rk4 or heun: steps per control period",
        key=_SIM + "hold_steps",
    )
    """Sampled mode, a fixed-step hold: steps per control period."""
    method: str = param("auto", Choice(METHODS), "solve_ivp method, or auto", key=_SIM + "method")
    """A :func:`scipy.integrate.solve_ivp` method, or ``"auto"``: ``"LSODA"`` in
    continuous mode (it switches to a stiff method when large adaptation gains
    make the loop stiff, and took a third of RK45's evaluations on the
    paper run), ``"RK45"`` in sampled mode, for the holds the adaptive solver
    takes (``hold = "adaptive"``, and the fixed-step hold's located ones),
    restarted at every hold interval, where a one-step method needs a single
    step. See :meth:`solver`."""
    rtol: float = param(5e-8, Number(bounds.MIN_TOLERANCE), "relative tolerance", key=_SIM + "rtol")
    """Relative tolerance; with ``atol`` it keeps the paper runs' tip positions
    within 1e-7 m of a 100x tighter solution (tested)."""
    atol: float = param(
        1e-10, Number(bounds.MIN_TOLERANCE), "absolute tolerance", key=_SIM + "atol"
    )
    """Absolute tolerance."""
    engine: str = param(
        "pinocchio",
        Choice(ENGINES),
        "the plant: pinocchio, or mujoco (sampled mode)",
        key=_PLANT + "engine",
    )
    """Sampled mode: the plant, the package's own (``"pinocchio"``) or
    ``"mujoco"`` (:mod:`impedance.sim.mujoco_plant`, ``pip install 'impedance[mujoco]'``)."""
    physics_step: float = param(
        1e-4,
        Number(0.0, strict_low=True),
        "mujoco: physics step, divides control_period",
        unit="[s]",
        key=_PLANT + "timestep",
    )
    """``engine = "mujoco"``: MuJoCo's physics step [s] (a whole fraction of
    ``control_period``)."""
    physics_integrator: str = param(
        "RK4", Choice(PHYSICS_INTEGRATORS), "mujoco: its integrator", key=_PLANT + "integrator"
    )
    """``engine = "mujoco"``: MuJoCo's integrator (``PHYSICS_INTEGRATORS``)."""

    def __post_init__(self) -> None:
        check_fields(self)  # each field's own check, naming its key and unit
        physics = self.physics_step
        if self.engine != "pinocchio" and self.mode != "sampled":
            raise InvalidInputError(
                f"plant.engine = {self.engine!r} steps its plant between control instants: "
                'it needs simulation.mode = "sampled"'
            )
        if self.engine == "mujoco":
            ratio = self.control_period / physics
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InvalidInputError(
                    f"plant.timestep ({physics} s) must divide simulation.control_period "
                    f"({self.control_period} s) a whole number of times"
                )
        if self.sample_period > self.horizon:
            raise InvalidInputError(
                f"simulation.sample_period {self.sample_period} s exceeds the horizon "
                f"{self.horizon} s"
            )
        self._check_counts()
        if self.mode == "sampled":
            ratio = self.sample_period / self.control_period
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InvalidInputError(
                    f"sampled mode records at control instants: simulation.sample_period "
                    f"({self.sample_period} s) must be a whole multiple of "
                    f"simulation.control_period ({self.control_period} s)"
                )

    def _check_counts(self) -> None:
        """Refuse a run whose sample, step or physics-step counts exceed the
        bounds of :mod:`impedance.bounds`, naming the keys (before any work)."""
        samples = self.horizon / self.sample_period + 1.0
        if samples > bounds.MAX_SAMPLES:
            raise InvalidInputError(
                f"simulation.horizon / simulation.sample_period = {samples:.3g} samples exceeds "
                f"{bounds.MAX_SAMPLES:_} (impedance.bounds.MAX_SAMPLES): lengthen "
                f"simulation.sample_period to >= {self.horizon / (bounds.MAX_SAMPLES - 1):.3g} s "
                "or shorten the horizon"
            )
        if self.mode != "sampled":
            return
        steps = self.horizon / self.control_period
        if steps > bounds.MAX_CONTROL_STEPS:
            raise InvalidInputError(
                f"simulation.horizon / simulation.control_period = {steps:.3g} control steps "
                f"exceeds {bounds.MAX_CONTROL_STEPS:_} (impedance.bounds.MAX_CONTROL_STEPS): "
                f"lengthen simulation.control_period to >= "
                f"{self.horizon / bounds.MAX_CONTROL_STEPS:.3g} s or shorten the horizon"
            )
        fixed = steps * self.hold_steps
        if self.hold != "adaptive" and fixed > bounds.MAX_FIXED_STEPS_TOTAL:
            raise InvalidInputError(
                f"simulation.hold_steps = {self.hold_steps} over {steps:.3g} control steps is "
                f"{fixed:.3g} plant steps, more than {bounds.MAX_FIXED_STEPS_TOTAL:_} "
                "(impedance.bounds.MAX_FIXED_STEPS_TOTAL): lower simulation.hold_steps"
            )
        physics = self.horizon / self.physics_step
        if self.engine == "mujoco" and physics > bounds.MAX_PHYSICS_STEPS:
            raise InvalidInputError(
                f"simulation.horizon / plant.timestep = {physics:.3g} physics steps exceeds "
                f"{bounds.MAX_PHYSICS_STEPS:_} (impedance.bounds.MAX_PHYSICS_STEPS): lengthen "
                "plant.timestep or shorten the horizon"
            )

    def solver(self) -> str:
        """The :func:`~scipy.integrate.solve_ivp` method used (``"auto"`` resolved)."""
        if self.method != "auto":
            return self.method
        return "LSODA" if self.mode == "continuous" else "RK45"

    @property
    def physics_substeps(self) -> int:
        """``engine = "mujoco"``: physics steps per control period."""
        return max(1, round(self.control_period / self.physics_step))

    def sample_times(self) -> np.ndarray:
        """The result's time grid [s]: 0, sample_period, ..., horizon."""
        count = round(self.horizon / self.sample_period)
        return np.linspace(0.0, count * self.sample_period, count + 1)
