"""The dynamic terms of eqs. (1)-(3) at one state, and the conditioning of ``J``.

* :class:`JointSpaceTerms`: ``M, C, G, J, dJ, r, dr`` (eqs. 1-2), from
  :meth:`~impedance.model.robot.RobotModel.terms`;
* :func:`operational_space`: ``M_r, C_r, G_r`` of eq. (3) for a square ``J``;
* :func:`singular_values`, :func:`condition`, :func:`condition_number`,
  :func:`check_invertible`: how far ``J`` is from a singularity.

Time derivatives are written ``d<name>`` throughout the package: ``dq`` is
``q̇``, ``dJ`` is ``J̇``, ``ddq`` is ``q̈`` (docs/architecture.md, "Names").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dgesdd as _dgesdd

from ..errors import InvalidInputError, SingularConfigurationError

__all__ = [
    "JointSpaceTerms",
    "OperationalSpaceTerms",
    "check_invertible",
    "condition",
    "condition_number",
    "operational_space",
    "singular_values",
]


@dataclass(frozen=True, slots=True)
class JointSpaceTerms:
    """Eq. (1)-(2) evaluated at one state. Shapes: n joints, m task axes."""

    q: np.ndarray
    """Joint positions [rad], (n,)."""
    dq: np.ndarray
    """Joint velocities [rad/s], (n,)."""
    M: np.ndarray
    """Joint-space inertia matrix [kg m^2], (n, n), symmetric positive definite."""
    C: np.ndarray
    """Coriolis/centrifugal matrix (Christoffel symbols) [kg m^2/s], (n, n)."""
    G: np.ndarray
    """Generalised gravity torque [N m], (n,)."""
    J: np.ndarray
    """Task Jacobian [m/rad], (m, n): ``dr = J dq``."""
    dJ: np.ndarray
    """Time derivative of ``J`` along ``dq`` [m/(rad s)], (m, n)."""
    r: np.ndarray
    """Tip position, world frame, task axes [m], (m,)."""
    dr: np.ndarray
    """Tip velocity, world frame, task axes [m/s], (m,)."""


@dataclass(frozen=True, slots=True)
class OperationalSpaceTerms:
    """The operational-space dynamics of eq. (3) (square ``J``, m = n).

    ``M_r r̈ + C_r ṙ + G_r = J^{-T} tau + f``. The paper prints ``C_r q̇``; with
    ``C_r`` as defined the product is ``C_r ṙ`` (docs/paper-reading.md, eq. 3).
    """

    J_inv: np.ndarray
    """Inverse task Jacobian [rad/m], (n, n)."""
    M_r: np.ndarray
    """``J^{-T} M J^{-1}`` [kg], (n, n)."""
    C_r: np.ndarray
    """``J^{-T} (M d(J^{-1})/dt + C J^{-1})`` [kg/s], (n, n), with
    ``d(J^{-1})/dt = -J^{-1} dJ J^{-1}``."""
    G_r: np.ndarray
    """``J^{-T} G`` [N], (n,)."""
    condition: float
    """2-norm condition number of ``J``."""


def operational_space(
    terms: JointSpaceTerms, *, max_condition: float = 1e6
) -> OperationalSpaceTerms:
    """Eq. (3): operational-space ``M_r, C_r, G_r`` from joint-space ``terms``.

    Raises :class:`InvalidInputError` when ``J`` is not square and
    :class:`SingularConfigurationError` when its condition number exceeds
    ``max_condition``.
    """
    J = terms.J
    if J.shape[0] != J.shape[1]:
        raise InvalidInputError(
            f"operational_space: needs a square task Jacobian (m = n), got J of shape {J.shape}; "
            "choose as many task axes as the robot has joints"
        )
    cond = check_invertible(J, terms.q, max_condition=max_condition)
    J_inv = np.linalg.inv(J)
    J_inv_T = J_inv.T
    dJ_inv = -J_inv @ terms.dJ @ J_inv
    return OperationalSpaceTerms(
        J_inv=J_inv,
        M_r=J_inv_T @ terms.M @ J_inv,
        C_r=J_inv_T @ (terms.M @ dJ_inv + terms.C @ J_inv),
        G_r=J_inv_T @ terms.G,
        condition=cond,
    )


def singular_values(J: np.ndarray) -> np.ndarray:
    """Singular values of ``J``, descending; NaN when the decomposition fails.
    LAPACK's ``dgesdd`` directly: on small matrices ``numpy.linalg.svd``'s
    wrapper costs more than the decomposition (this runs once per solver step)."""
    _, sigma, _, info = _dgesdd(J, compute_uv=0)
    return sigma if info == 0 else np.full(min(J.shape), np.nan)


def condition(sigma: np.ndarray) -> float:
    """The 2-norm condition number from descending singular values (inf when singular)."""
    return float(sigma[0] / sigma[-1]) if sigma[-1] > 0.0 else float("inf")


def condition_number(J: np.ndarray) -> float:
    """The 2-norm condition number of ``J`` [1] (inf when singular): what
    ``condition(singular_values(J))`` gives, in closed form for a 2 x 2 ``J``
    (a planar task; a controller checks it every step) and by the SVD otherwise.

    For ``J = [[a, b], [c, d]]`` with ``ad - bc > 0`` (else negate the second
    row: the same singular values), ``σ₁ + σ₂ = hypot(a + d, b - c)``,
    ``σ₁ - σ₂ = hypot(a - d, b + c)`` and ``σ₁ σ₂ = ad - bc``, so
    ``σ₁ / σ₂ = σ₁² / (ad - bc)``: no subtraction of nearly equal numbers at
    any conditioning (tested against the SVD from cond = 1 to 1e12)."""
    if J.shape != (2, 2):
        return condition(singular_values(J))
    a, b, c, d = J.ravel().tolist()
    det = a * d - b * c
    if det == 0.0:
        return float("inf")
    if det < 0.0:  # (a NaN entry propagates to the result)
        d, c = -d, -c  # a reflection: the same singular values, a positive determinant
    sigma_1 = 0.5 * (math.hypot(a + d, b - c) + math.hypot(a - d, b + c))
    return sigma_1 * sigma_1 / abs(det)


def check_invertible(J: np.ndarray, q: np.ndarray, *, max_condition: float = 1e6) -> float:
    """The condition number of square ``J`` at ``q``; raise when it exceeds ``max_condition``."""
    sigma = singular_values(J)
    cond = condition(sigma)
    if not cond <= max_condition:
        raise SingularConfigurationError(
            f"task Jacobian is singular or nearly so at q = {np.round(q, 6).tolist()} [rad]: "
            f"condition number {cond:.3g} > {max_condition:.3g} "
            f"(smallest singular value {sigma[-1]:.3g} m/rad). The arm is (nearly) stretched "
            "out or folded; move the trajectory away from the workspace boundary."
        )
    return cond
