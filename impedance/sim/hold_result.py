"""What one hold of the sampled plant gives back, and why a hold can fail.

:class:`Hold` is the plant's answer over ``[t_k, t_k + T]`` (the state
reached, the contact state and events, the derivatives spent, why it failed:
the message beside a :class:`HoldFailure`); :class:`Rejected` is a fixed-step
pass a :class:`Guard` refused (no hold is built for it); :class:`HoldBudgetError`
ends an error-controlled hold that spends more than its budget of derivatives
(:func:`budgeted`). Both plants build them: the package's
(:class:`~impedance.sim.hold.PinocchioPlant`) and MuJoCo's
(:class:`~impedance.sim.mujoco_plant.MujocoPlant`).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from .closed_loop import PlantSample

__all__ = ["Guard", "Hold", "HoldBudgetError", "HoldFailure", "Rejected", "budgeted"]


class Guard(enum.Enum):
    """Why a fixed-step pass over a hold was refused (module docstring)."""

    STIFF = enum.auto()
    """A step's ``h |λ|`` exceeded the method's limit: more steps, or the adaptive solver."""
    SWITCH = enum.auto()
    """A unilateral contact's gap crossed or came near zero: the event-locating solver."""
    NON_FINITE = enum.auto()
    """A derivative or the state reached is not finite: the hold fails."""


class HoldFailure(enum.Enum):
    """Why a hold could not be integrated (:attr:`Hold.reason`, beside its message)."""

    NON_FINITE = enum.auto()
    """The state (or a derivative) became non-finite."""
    SOLVER = enum.auto()
    """The error-controlled (or event-locating) solver failed; its message says why."""
    ENGINE = enum.auto()
    """Another engine's plant (MuJoCo's) failed; its message says why."""


class Rejected(NamedTuple):
    """A fixed-step pass a guard refused."""

    guard: Guard
    stiffness: float
    """The largest ``h |λ|`` the pass estimated (for :attr:`Guard.STIFF`, the refused one)."""
    nfev: int


class HoldBudgetError(Exception):
    """A hold took more than :data:`~impedance.sim.hold.MAX_HOLD_EVALUATIONS` derivatives."""


def budgeted(fun: Any, budget: int) -> Any:
    """``fun`` raising :class:`HoldBudgetError` on its ``budget + 1``-th call."""
    calls = 0

    def counted(t: float, y: np.ndarray) -> np.ndarray:
        nonlocal calls
        calls += 1
        if calls > budget:
            raise HoldBudgetError(
                f"the plant is too stiff to integrate over a hold at t = {t:.6g} s (more than "
                f"{budget} derivative evaluations): lower the gains or the initial estimates, "
                "or shorten simulation.control_period"
            )
        return fun(t, y)

    return counted


class Hold(NamedTuple):
    """One hold of the plant, from ``t_k`` to ``t_k + T``."""

    y: np.ndarray
    """``[q, dq]`` at the end of the hold."""
    touching: bool
    """The contact state at the end (a bilateral contact: always ``False``)."""
    switches: Sequence[tuple[float, bool]]
    """The contact events inside the hold: their time [s] and the state after them."""
    nfev: int
    """Plant right-hand sides evaluated."""
    failure: str | None
    """Why the hold could not be integrated, for the user, or ``None``."""
    located: bool = False
    """A contact switch was near: the event-locating solver took the hold."""
    stiff: bool = False
    """Too stiff for the most fixed steps (:data:`~impedance.sim.hold.MAX_FIXED_STEPS`):
    the error-controlled solver took it."""
    refined: bool = False
    """The fixed step was divided (a stiff stretch:
    :data:`~impedance.sim.hold.STIFFNESS_LIMIT`)."""
    stiffness: float = 0.0
    """The largest ``h |λ|`` the fixed-step stages estimated over the hold."""
    sample: PlantSample | None = None
    """The plant's :class:`~impedance.sim.closed_loop.PlantSample` at the end
    state when the hold computed it (Heun's last stage, on the hold's branch):
    the next control instant's kinematics and force."""
    reason: HoldFailure | None = None
    """Why it failed, beside :attr:`failure` (``None`` with ``failure`` set: another
    engine's plant, :attr:`HoldFailure.ENGINE`)."""
