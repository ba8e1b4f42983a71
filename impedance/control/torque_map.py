"""The control law of Section 4 as a map from a task acceleration to joint torque.

Every controller in this package commands a task acceleration ``u_0`` and
maps it to joint torque with (the reading of eq. 3 in docs/paper-reading.md)::

    tau = J^T (M_r u_0 + C_r dr + G_r - f)                                  (*)

Algebraically (*) equals ``M J^{-1} (u_0 - dJ dq) + C dq + G - J^T f``, i.e.
inverse dynamics (RNEA) at ``ddq* = J^{-1}(u_0 - dJ dq)`` minus ``J^T f``:
that is the form evaluated here (no inverse of ``M``, one linear solve with
``J``). With an exact model and a measured ``f`` the closed loop is
``r̈ = u_0`` (tested to 1e-9).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv

from ..errors import SingularConfigurationError

__all__ = ["joint_torque", "joint_torque_batch"]

Rnea = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def joint_torque(
    rnea: Rnea,
    q: np.ndarray,
    dq: np.ndarray,
    J: np.ndarray,
    drift: np.ndarray,
    u0: np.ndarray,
    f: np.ndarray,
) -> np.ndarray:
    """(*) at one sample: ``rnea(q, dq, J^{-1}(u_0 - drift)) - J^T f`` [N m].

    ``rnea`` is the controller model's inverse dynamics, ``drift = dJ dq``
    [m/s^2], ``f`` [N] the measured force on the tip. Raises
    :class:`SingularConfigurationError` when ``J`` is exactly singular.
    """
    # LAPACK directly: numpy.linalg.solve's wrapper costs 5x the solve.
    ddq_star, info = _dgesv(J, u0 - drift)[2:]
    if info != 0:
        raise _singular(q)
    return rnea(q, dq, ddq_star) - J.T @ f


def joint_torque_batch(
    rnea: Rnea,
    q: np.ndarray,
    dq: np.ndarray,
    J: np.ndarray,
    drift: np.ndarray,
    u0: np.ndarray,
    f: np.ndarray,
) -> np.ndarray:
    """(*) over a leading sample axis N: the torques (N, n)."""
    try:
        ddq_star = np.linalg.solve(J, (u0 - drift)[..., None])[..., 0]
    except np.linalg.LinAlgError:
        raise _singular(q) from None
    inertial = np.array([rnea(*args) for args in zip(q, dq, ddq_star, strict=True)])
    return inertial - (np.swapaxes(J, -1, -2) @ f[..., None])[..., 0]


def _singular(q: np.ndarray) -> SingularConfigurationError:
    return SingularConfigurationError(
        f"task Jacobian singular at q = {np.asarray(q).tolist()} [rad]: the control law "
        "cannot invert it; keep the trajectory away from the workspace boundary"
    )
