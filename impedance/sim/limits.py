"""Joint limits, checked at every sample of a run: :func:`first_limit_crossing`.

The joint limits are part of the robot model (the URDF's, see
:attr:`RobotModel.lower_limits <impedance.model.robot.RobotModel.lower_limits>`).
A simulated arm has no joint stops, so a run whose joints leave their limits
is not a run of that robot: :func:`impedance.sim.run` cuts it at the last
sample within the limits and fails with a
:class:`~impedance.errors.SimulationError` naming the joint, the time and the
value.
"""

from __future__ import annotations

import numpy as np

from ..model.robot import RobotModel

__all__ = ["first_limit_crossing"]


def first_limit_crossing(model: RobotModel, t: np.ndarray, q: np.ndarray) -> tuple[int, str] | None:
    """The first sample of ``q`` (N, n) [rad] at times ``t`` [s] with a joint
    outside its limits, and what to say about it; ``None`` when every sample is
    within them."""
    outside = np.any((q < model.lower_limits) | (q > model.upper_limits), axis=1)
    if not outside.any():
        return None
    k = int(np.argmax(outside))
    crossed = "; ".join(model.limit_violations(q[k]))
    return k, (
        f"a joint left its limits at t = {t[k]:.6g} s ({crossed}). The robot model's "
        "joint limits (its URDF's) hold at every sample: keep the trajectory nearer the "
        "rest posture, stiffen the posture task ([posture] stiffness, damping), or choose "
        "a rest posture farther from the limit"
    )
