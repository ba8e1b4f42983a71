"""The plant's actuators: the effort limit they saturate at (:class:`Actuators`).

A real joint drive cannot deliver more than its rated torque: whatever the
controller commands, the joint gets ``clip(tau, -limit, limit)`` [N m]. The
plant applies that saturation in both modes and on both engines: in
continuous mode inside the right-hand side
(:meth:`~impedance.sim.closed_loop.ClosedLoop.rhs`), in sampled mode to the
held torque before the plant (Pinocchio's or MuJoCo's) integrates the hold
(:func:`~impedance.sim.sampled.run_sampled`). The controller is not told (its
state adapts to what the saturation causes, as it would on the robot).

The limits are by default the robot's own (its URDF's ``effort``,
:attr:`RobotModel.effort_limit <impedance.model.robot.RobotModel.effort_limit>`):
``Actuators.of(plant)``. The paper's arm declares 1000 N m per joint, never
reached (its torques stay below 40 N m), so its runs are those without limits,
bit for bit.

``on_saturation`` says what a run does when the command exceeds a limit:
``"warn"`` (the default) saturates and records it (the result's saturation
record, :mod:`impedance.results.saturation`; one warning line per run on the
command line), ``"error"`` stops the run there with a
:class:`~impedance.errors.SimulationError` naming the joint, the time and the
torque, its partial result kept and marked incomplete.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from .._validate import readonly
from ..errors import InvalidInputError
from ..model.robot import RobotModel

__all__ = ["ON_SATURATION", "Actuators", "exceeds", "saturate", "saturation_failure"]

ON_SATURATION = ("warn", "error")
"""``limits.on_saturation`` values (module docstring)."""


@dataclass(frozen=True, eq=False)
class Actuators:
    """Per-joint effort limits [N m], (n,) read-only (``inf``: that joint
    unlimited), or ``None`` for no limit at all; and what a saturation does."""

    effort: np.ndarray | None
    """``|tau_i| <= effort_i`` [N m] of the torque the plant applies, or ``None``."""
    on_saturation: str = "warn"
    """``"warn"`` or ``"error"`` (module docstring)."""
    source: str = "model"
    """Where the limits come from, for the record: ``"model"`` (the URDF's),
    ``"scenario"`` (numbers given) or ``"none"``."""

    def __post_init__(self) -> None:
        if self.on_saturation not in ON_SATURATION:
            raise InvalidInputError(
                f"limits.on_saturation: expected one of {list(ON_SATURATION)}, "
                f"got {self.on_saturation!r}"
            )
        if self.effort is None:
            return
        effort = np.array(self.effort, dtype=float)
        if effort.ndim != 1 or not len(effort):
            raise InvalidInputError(
                f"limits.torque [N m]: expected one limit per joint, got shape {effort.shape}"
            )
        if not np.all(effort > 0.0):  # also NaN
            raise InvalidInputError(
                f"limits.torque [N m]: every limit must be > 0 (inf: that joint unlimited), "
                f"got {effort.tolist()}"
            )
        object.__setattr__(self, "effort", None if np.all(np.isinf(effort)) else readonly(effort))

    @classmethod
    def of(cls, plant: RobotModel, on_saturation: str = "warn") -> Actuators:
        """The limits ``plant``'s description declares (``None`` without any)."""
        return cls(plant.effort_limit, on_saturation, "model")

    def check(self, n: int) -> Actuators:
        """``self``, its limits checked against the plant's ``n`` joints."""
        if self.effort is not None and len(self.effort) != n:
            raise InvalidInputError(
                f"limits.torque [N m]: {len(self.effort)} limits for a robot of {n} joints; "
                "give one number for every joint or one per joint"
            )
        return self


@numba.njit(cache=True, nogil=True)
def exceeds(tau: np.ndarray, effort: np.ndarray) -> bool:
    """Whether any ``|tau_i| > effort_i`` (one compiled call: the hot loops ask
    this of every torque and clip only when it says so)."""
    for i in range(tau.shape[0]):  # noqa: SIM110 (a loop numba compiles, no generator)
        if abs(tau[i]) > effort[i]:
            return True
    return False


def saturate(tau: np.ndarray, effort: np.ndarray) -> np.ndarray:
    """``clip(tau, -effort, effort)`` [N m], a new array: what the joints get."""
    return np.clip(tau, -effort, effort)


def saturation_failure(
    names: tuple[str, ...], t: float, tau: np.ndarray, effort: np.ndarray
) -> str:
    """Why a run with ``limits.on_saturation = "error"`` stops at ``t`` [s]: the
    first joint whose command ``tau`` [N m] exceeds its limit ``effort``."""
    j = int(np.argmax(np.abs(tau) > effort))
    return (
        f"joint {j + 1} ({names[j]}) was commanded {tau[j]:.6g} N m at t = {t:.6g} s, beyond "
        f'its effort limit of {effort[j]:.6g} N m (limits.on_saturation = "error"); lower the '
        'gains or the demand, or set limits.on_saturation = "warn" to let the actuator saturate'
    )
