"""The safety checks of the public calls: cond(J) and a finite output.

:meth:`TaskSpaceController.compute <impedance.control.controller.TaskSpaceController.compute>`
and :meth:`~impedance.control.controller.TaskSpaceController.step` refuse a
Jacobian whose condition number is above the controller's ``max_condition``
(unless the inverse is damped) and a torque or state derivative that is not
finite: what a real loop must not apply. The simulator's unchecked ``_compute``
skips the first; ``_step`` keeps it (a real loop's safety check).
"""

from __future__ import annotations

import numpy as np

from .._validate import all_finite
from ..errors import SingularConfigurationError
from ..model.terms import condition_number

__all__ = ["DEFAULT_MAX_CONDITION", "check_conditioning", "check_finite_output"]

DEFAULT_MAX_CONDITION = 1e3
"""The largest condition number of ``J`` that :meth:`TaskSpaceController.compute
<impedance.control.controller.TaskSpaceController.compute>` and ``step`` accept
without damping (above it they raise
:class:`~impedance.errors.SingularConfigurationError`). On the paper's
arm cond(J) = 1e3 is 0.3 degrees from the stretched elbow (q2 = 5e-3 rad), where the
law's torque for a 1 m/s^2 task acceleration is already some 10^3 times its
value at the paper's postures (cond(J) <= 2.8 along its run; the Panda's and
the UR5's scenarios stay below 10). Damping on (``SingularityDamping``)
replaces the check: the damped inverse bounds the torque instead."""


def check_conditioning(q: np.ndarray, J: np.ndarray, max_condition: float) -> None:
    """:class:`SingularConfigurationError` when cond(J) > ``max_condition`` at
    ``q`` [rad] (the caller skips the check when the inverse is damped)."""
    cond = condition_number(J)
    if not cond <= max_condition:
        raise SingularConfigurationError(
            f"the task Jacobian is (nearly) singular at q = {np.round(q, 6).tolist()} [rad]: "
            f"cond(J) = {cond:.3g} > max_condition {max_condition:.3g}, where the "
            "law's torque grows without bound. Stop the arm, move it away from the "
            "singularity, or damp the inverse ([controller.singularity], SingularityDamping)"
        )


def check_finite_output(q: np.ndarray, tau: np.ndarray, dstate: np.ndarray) -> None:
    """:class:`SingularConfigurationError` when the torque ``tau`` [N m] or the
    state derivative ``dstate`` at ``q`` [rad] is not finite."""
    if not (all_finite(tau) and all_finite(dstate)):
        raise SingularConfigurationError(
            f"the law's torque or state derivative is not finite at q = "
            f"{np.round(q, 6).tolist()} [rad] (tau = {tau.tolist()} N m): do not apply it"
        )
