"""Shared cases of the contact-event tests: the paper's arm with its controller
off (zero torque), falling under gravity onto a horizontal floor.

:class:`Passive` is a controller that commands no torque: the arm is a double
pendulum. :func:`falling_problem` drops it from rest with its tip at
``START`` onto the plane ``y = FLOOR`` (outward normal +y).
"""

from __future__ import annotations

from typing import Any, ClassVar, NamedTuple

import numpy as np

from impedance.control.controller import TaskSpaceController
from impedance.environment import HuntCrossley, KelvinVoigt, RegularisedCoulomb, UnilateralPlane
from impedance.model.robot import RobotModel
from impedance.model.trajectory import CosineTrajectory
from impedance.sim.options import SimulationOptions
from impedance.sim.problem import Problem

START = (0.45, 0.3)
"""Tip position at rest when released [m]."""
FLOOR = 0.05
"""Height of the floor [m] (the tip falls about 0.25 m before touching)."""


class PassiveOutput(NamedTuple):
    u0: np.ndarray
    e: np.ndarray
    de: np.ndarray
    dstate: np.ndarray


class Passive(TaskSpaceController):
    """The controller off: zero joint torque, no state."""

    name = "passive"
    DIAGNOSTICS: ClassVar[dict[str, Any]] = {}

    @property
    def law_state_size(self) -> int:
        return 0

    def initial_law_state(self, e0, de0) -> np.ndarray:
        return np.zeros(0)

    def law(self, reference, r, dr, f, state) -> PassiveOutput:
        zero = np.zeros_like(np.asarray(r, dtype=float))
        return PassiveOutput(zero, reference.p - r, reference.v - dr, zero[..., :0])

    def _compute(self, t, q, dq, f, reference, state, kinematics=None):
        out = super()._compute(t, q, dq, f, reference, state, kinematics)
        return out._replace(tau=np.zeros_like(out.tau))

    def compute_batch(self, q, dq, f, reference, states, kinematics=None):
        tau, law = super().compute_batch(q, dq, f, reference, states, kinematics)
        return np.zeros_like(tau), law


def floor(law=None, *, mu: float = 0.0) -> UnilateralPlane:
    """The floor ``y = FLOOR``: a lossless 2e4 N/m Kelvin–Voigt plane by default."""
    law = KelvinVoigt(2e4) if law is None else law
    friction = RegularisedCoulomb(mu, 1e-3) if mu > 0.0 else None
    return UnilateralPlane(np.array([0.0, FLOOR]), np.array([0.0, 1.0]), law, friction)


def falling_problem(contact=None, **options: Any) -> Problem:
    """The passive arm released at rest with its tip at :data:`START`."""
    arm = RobotModel.paper_arm()
    still = CosineTrajectory(offset=np.array(START), amplitude=np.zeros(2))
    settings = {"horizon": 1.0, "sample_period": 5e-3, **options}
    return Problem(
        plant=arm,
        controller=Passive(arm),
        desired=still,
        contact=floor() if contact is None else contact,
        f_d=np.zeros(2),
        options=SimulationOptions(**settings),
        scenario={"name": "falling arm"},
    )


__all__ = ["FLOOR", "START", "HuntCrossley", "Passive", "falling_problem", "floor"]
