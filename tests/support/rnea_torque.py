"""The control law as inverse dynamics: the oracle of the operational-space torque map.

The package evaluates every task's torque in operational form
(impedance/control/operational.py, its equation (*))::

    τ = Jᵀ (Λ u₀ + μ + p - f) + Nᵀ τ₀

Written as inverse dynamics instead, with the dynamically consistent inverse
``J̄ = M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹`` and ``N = I - J̄ J``::

    τ = RNEA(q, q̇, q̈*) + Nᵀ (τ₀ - h) - Jᵀ f,      q̈* = J̄ (u₀ - J̇ q̇),  h = C q̇ + G

(since ``M J̄ = Jᵀ Λ`` and ``Jᵀ Λ J M⁻¹ h = h - Nᵀ h``). For a square task
(m = n) ``J̄ = J⁻¹`` and ``N = 0``: ``τ = RNEA(q, q̇, J⁻¹ (u₀ - J̇ q̇)) - Jᵀ f``,
the paper's reading of Section 4's law, which the package evaluated for the
paper's task until the operational form replaced it.

Here it is computed by other arithmetic than the package's: Pinocchio's RNEA
(the checked ``RobotModel.rnea``), ``M`` from CRBA, NumPy's LU solves; nothing
of impedance.control. Compare with tolerances from tests/support/tolerance.py
(case 2: one evaluation by two implementations).

Not a test module: import it as ``from tests.support.rnea_torque import ...``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from impedance.model.robot import RobotModel

__all__ = ["OracleTorque", "rnea_torque"]


class OracleTorque(NamedTuple):
    """The oracle's torque and the scale of its terms (for the tolerance)."""

    tau: np.ndarray
    """``τ`` [N m], (n,)."""
    scale: float
    """The largest entry of the terms summed (``RNEA``, ``Nᵀ (τ₀ - h)``, ``Jᵀ f``) [N m],
    times the condition number of the system solved for ``q̈*`` (``J``, or ``J M⁻¹ Jᵀ``):
    the size of the round-off two evaluations may differ by, in units of ``eps``."""


def rnea_torque(
    robot: RobotModel,
    q: np.ndarray,
    dq: np.ndarray,
    u0: np.ndarray,
    f: np.ndarray,
    tau0: np.ndarray | None = None,
) -> OracleTorque:
    """The torque map (module docstring) at ``(q [rad], dq [rad/s])`` for a task
    acceleration ``u0`` on every task row (m,), the force ``f`` [N] on the first
    ``len(f)`` rows (the translation) and the posture torque ``tau0`` [N m]
    (``None``: zero; it has no effect on a square task)."""
    terms = robot.terms(q, dq)
    J, M = terms.J, terms.M
    m, n = J.shape
    drift = terms.dJ @ dq
    contact = J[: len(f)].T @ f
    if m == n:  # the paper's form: J̄ = J⁻¹, N = 0
        ddq = np.linalg.solve(J, u0 - drift)
        inertial = robot.rnea(q, dq, ddq)
        cond = np.linalg.cond(J)
        return OracleTorque(inertial - contact, cond * _largest(inertial, contact))
    Minv_JT = np.linalg.solve(M, J.T)
    inverse = J @ Minv_JT  # Λ⁻¹ = J M⁻¹ Jᵀ
    J_bar = np.linalg.solve(inverse, Minv_JT.T).T  # M⁻¹ Jᵀ Λ (Λ symmetric)
    ddq = J_bar @ (u0 - drift)
    inertial = robot.rnea(q, dq, ddq)
    h = robot.rnea(q, dq, np.zeros(n))
    null = (np.eye(n) - J_bar @ J).T @ ((np.zeros(n) if tau0 is None else tau0) - h)
    cond = np.linalg.cond(inverse) * np.linalg.cond(M)
    return OracleTorque(inertial + null - contact, cond * _largest(inertial, null, contact))


def _largest(*parts: np.ndarray) -> float:
    return max(float(np.max(np.abs(p))) for p in parts)
