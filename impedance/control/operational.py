"""Operational-space terms for any task with m <= n, and the torque map they give.

For an arm with n joints and a task Jacobian ``J`` (m x n, m <= n) the
operational-space terms are Khatib's (docs/paper-reading.md, "Redundant and
spatial arms")::

    Λ  = (J M⁻¹ Jᵀ)⁻¹                    task-space inertia      (the paper's M_r)
    J̄  = M⁻¹ Jᵀ Λ                        dynamically consistent inverse of J
    μ  = Λ (J M⁻¹ C q̇ - J̇ q̇)             (the paper's C_r ṙ)
    p  = J̄ᵀ G                            (the paper's G_r)
    N  = I - J̄ J                         null-space projector

and every controller's torque is::

    τ = Jᵀ (Λ u₀ + μ + p - f) + Nᵀ τ₀                                         (*)

with ``τ₀`` a posture torque (:mod:`impedance.control.posture`). ``J J̄ = I``
and ``J M⁻¹ Nᵀ = 0``: ``Nᵀ τ₀`` adds no task acceleration, so with an exact
model and a measured ``f`` the closed loop is ``r̈ = u₀`` whatever ``τ₀``.
With m = n, ``Λ = J⁻ᵀ M J⁻¹``, ``N = 0`` and (*) is the paper's law
``τ = Jᵀ (M_r u₀ + C_r ṙ + G_r - f)`` (Section 4; ``M_r = Λ``).

Near a singularity ``J M⁻¹ Jᵀ`` loses rank and ``Λ`` blows up. The damped
inverse ``Λ_λ = (J M⁻¹ Jᵀ + λ² I)⁻¹`` caps it; :class:`SingularityDamping`
sets ``λ²`` from the smallest singular value ``σ`` of ``J``::

    λ² = λ²_max (1 - (σ/ε)²)   for σ < ε,      λ² = 0   otherwise,

so the law is exact (``λ = 0``) outside the band ``σ < ε`` and the damping
grows continuously inside it (Nakamura & Hanafusa 1986; Chiaverini 1997). ``λ²``
adds to ``J M⁻¹ Jᵀ``, whose eigenvalues are inverse apparent masses: it is in
[1/kg] on translation rows ([1/(kg m²)] on a pose's angular rows), and
``1/λ²_max`` is the largest apparent mass the law will command. With damping
the task torque is bounded: writing ``A = J M^{-1/2}``,
``Jᵀ Λ_λ = M^{1/2} Aᵀ (A Aᵀ + λ² I)⁻¹`` and ``|Aᵀ (A Aᵀ + λ² I)⁻¹| <= 1/(2λ)``,
so::

    |τ| <= |M|^{1/2} |u₀ - J̇ q̇| / (2λ) + κ(M)^{1/2} |h - τ₀| + |J| |f| + |τ₀|  (**)

(``h = C q̇ + G``, ``κ`` the condition number; :func:`torque_bound`). Inside the
band the damped law no longer gives ``r̈ = u₀`` exactly, and ``Nᵀ τ₀`` leaks
into the task: that is the price of the bounded torque.

Three evaluations of the same equations:

* :func:`operational_terms` computes each term as written above (for tests,
  notebooks and inspection);
* :func:`operational_torque` evaluates (*) on the hot path without forming
  ``J̄`` or ``N``: ``τ = Jᵀ (Λ a - f) + τ₀`` with ``a = u₀ - J̇ q̇ + J M⁻¹ (h - τ₀)``,
  since ``Λ J M⁻¹ h - Λ J̇ q̇ = μ + p`` and ``Jᵀ Λ J M⁻¹ τ₀ = Jᵀ J̄ᵀ τ₀``: one
  ``M⁻¹`` from Pinocchio (``computeMinverse``) and one m x m Cholesky solve;
* :func:`operational_torque_square` evaluates (*) for a square, undamped task
  (m = n, ``λ = 0``; the paper's arm, the UR5's pose). ``J`` is invertible,
  so ``Jᵀ Λ = Jᵀ J⁻ᵀ M J⁻¹ = M J⁻¹``, ``Jᵀ Λ J M⁻¹ h = h`` and ``N = 0``::

      τ = Jᵀ Λ (u₀ - J̇ q̇ + J M⁻¹ h) - Jᵀ f = M J⁻¹ (u₀ - J̇ q̇) + h - Jᵀ f    (*)

  with no ``M⁻¹`` and no ``Λ``: ``M`` (CRBA), ``h`` and one LU solve with
  ``J`` (compiled: :mod:`impedance.control.square_kernel`). It is still (*),
  not a second law.

Tests show the three agree, and agree with inverse dynamics (RNEA) at
``q̈* = J⁻¹ (u₀ - J̇ q̇)`` minus ``Jᵀ f``, the paper's reading of (*) for m = n.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from scipy.linalg.lapack import dposv as _dposv

from .._params import Number, check_fields, param
from ..errors import GainsError, SingularConfigurationError
from .square_kernel import compile_kernels, square_torque_rows, square_torque_run

__all__ = [
    "OperationalTerms",
    "SingularityDamping",
    "operational_terms",
    "operational_torque",
    "operational_torque_square",
    "torque_bound",
]


_KEY = "controller.singularity."
"""The scenario table of the damping; its keys, defaults and checks are the
fields' (:func:`~impedance._params.param`), which the scenario schema reads."""


@dataclass(frozen=True)
class SingularityDamping:
    """The damped inverse's schedule (module docstring): ``λ²`` from the
    smallest singular value ``σ`` of ``J``.

    ``threshold`` ``ε`` [m/rad] is where damping starts (``σ < ε``); 0 turns
    damping off (the paper's law, exact everywhere). ``max_damping``
    ``λ²_max`` [1/kg] is the damping at ``σ = 0``; ``1/λ²_max`` is the
    largest apparent mass [kg] commanded. Both 0 by default.
    """

    threshold: float = param(
        0.0,
        Number(0.0),
        "damp below this smallest singular value of J; 0 = off",
        unit="[m/rad]",
        key=_KEY + "threshold",
    )
    """``ε`` [m/rad]: the smallest singular value of ``J`` below which the inverse is damped."""
    max_damping: float = param(
        0.0, Number(0.0), "lambda^2 at a singularity", unit="[1/kg]", key=_KEY + "max_damping"
    )
    """``λ²_max`` [1/kg]: the damping added to ``J M⁻¹ Jᵀ`` at a singularity."""

    def __post_init__(self) -> None:
        check_fields(self, error=GainsError)  # each field's check, naming its scenario key
        if (self.threshold > 0.0) != (self.max_damping > 0.0):
            raise GainsError(
                f"singularity damping: threshold ({self.threshold:g} m/rad) and max_damping "
                f"({self.max_damping:g} 1/kg) must both be positive (damping on) or both 0 (off)"
            )

    @property
    def enabled(self) -> bool:
        """Whether the inverse is ever damped."""
        return self.threshold > 0.0

    def at(self, sigma_min: float) -> float:
        """``λ²`` [1/kg] at the smallest singular value ``sigma_min`` of ``J``."""
        if not sigma_min < self.threshold:
            return 0.0
        ratio = sigma_min / self.threshold
        return self.max_damping * (1.0 - ratio * ratio)

    def as_dict(self) -> dict[str, Any]:
        return {"threshold": self.threshold, "max_damping": self.max_damping}


class OperationalTerms(NamedTuple):
    """The operational-space terms at one state (module docstring), m task rows, n joints."""

    Lambda: np.ndarray
    """``Λ = (J M⁻¹ Jᵀ + λ² I)⁻¹`` [kg] (translation rows), (m, m)."""
    J_bar: np.ndarray
    """``J̄ = M⁻¹ Jᵀ Λ`` [rad/m], (n, m)."""
    mu: np.ndarray
    """``μ = Λ (J M⁻¹ C q̇ - J̇ q̇)`` [N], (m,)."""
    p: np.ndarray
    """``p = J̄ᵀ G`` [N], (m,)."""
    N: np.ndarray
    """``N = I - J̄ J``, (n, n)."""
    damping: float
    """``λ²`` [1/kg] used (0: the exact terms)."""


def operational_terms(
    M: np.ndarray,
    C: np.ndarray,
    G: np.ndarray,
    J: np.ndarray,
    dJ: np.ndarray,
    dq: np.ndarray,
    damping: float = 0.0,
) -> OperationalTerms:
    """``Λ, J̄, μ, p, N`` from the joint-space terms, each as its definition
    reads (a Cholesky factorisation of ``M`` for ``M⁻¹``, and of ``J M⁻¹ Jᵀ + λ² I``
    for ``Λ``). ``M`` [kg m^2] (n, n), ``C`` (n, n), ``G`` [N m] (n,), ``J``
    and ``dJ`` (m, n), ``dq`` [rad/s] (n,), ``damping`` ``λ²`` [1/kg].

    Raises :class:`SingularConfigurationError` when ``J M⁻¹ Jᵀ + λ² I`` is
    singular to working precision (condition number above 1e16: ``J`` rank
    deficient and no damping)."""
    m = J.shape[0]
    M_factor = cho_factor(M, lower=True)
    Minv_JT = cho_solve(M_factor, J.T)  # M⁻¹ Jᵀ (n, m)
    inverse = J @ Minv_JT + damping * np.eye(m)  # Λ⁻¹
    try:
        Lambda_factor = cho_factor(inverse, lower=True)
        pivots = np.abs(np.diag(Lambda_factor[0]))
        if not pivots.min() > 1e-8 * pivots.max():  # cond(Λ⁻¹) > 1e16: numerically singular
            raise np.linalg.LinAlgError
    except np.linalg.LinAlgError:
        raise SingularConfigurationError(
            "J M⁻¹ Jᵀ is singular: the task Jacobian has lost rank; damp the inverse "
            "(SingularityDamping) or keep the task away from the singularity"
        ) from None
    Lambda = cho_solve(Lambda_factor, np.eye(m))
    Lambda = 0.5 * (Lambda + Lambda.T)
    J_bar = Minv_JT @ Lambda
    mu = Lambda @ (J @ cho_solve(M_factor, C @ dq) - dJ @ dq)
    p = J_bar.T @ G
    N = np.eye(M.shape[0]) - J_bar @ J
    return OperationalTerms(Lambda, J_bar, mu, p, N, float(damping))


def operational_torque(
    Minv: np.ndarray,
    h: np.ndarray,
    J: np.ndarray,
    drift: np.ndarray,
    u0: np.ndarray,
    f: np.ndarray,
    tau0: np.ndarray | None,
    damping: float,
) -> np.ndarray:
    """(*) at one sample, without forming ``J̄`` or ``N`` (module docstring) [N m].

    ``Minv`` is ``M⁻¹`` (n, n), ``h = C q̇ + G`` [N m], ``J`` (m, n), ``drift``
    ``= J̇ q̇`` (m,), ``u0`` the commanded task acceleration (m,), ``f`` [N]
    the measured force on the translation rows (its first ``len(f)`` rows), ``tau0``
    the posture torque [N m] or ``None`` (zero), ``damping`` ``λ²`` [1/kg].
    ``u0`` may also be k accelerations (k, m) at the same state: the torques
    (k, n) then share one factorisation (the closed loop's Jacobian needs them).
    No validation (hot path); raises :class:`SingularConfigurationError` when the
    Cholesky factorisation of ``J M⁻¹ Jᵀ + λ² I`` fails (at an exact singularity
    rounding may let it pass with an enormous torque: damp the inverse).
    """
    JMinv = J @ Minv
    inverse = JMinv @ J.T  # Λ⁻¹ = J M⁻¹ Jᵀ
    if damping:
        inverse.flat[:: len(inverse) + 1] += damping
    a = u0 - (drift - JMinv @ (h if tau0 is None else h - tau0))
    # LAPACK directly (a Cholesky solve): scipy.linalg.solve's checks cost 5x the solve.
    y, info = _dposv(inverse, a.T, lower=1)[1:]
    if info != 0:
        raise SingularConfigurationError(
            "J M⁻¹ Jᵀ is singular: the task Jacobian has lost rank; damp the inverse "
            "(SingularityDamping) or keep the task away from the singularity"
        )
    y[: f.shape[0]] -= f if y.ndim == 1 else f[:, None]
    tau = (J.T @ y).T
    return tau if tau0 is None else tau + tau0


def operational_torque_square(
    M: np.ndarray,
    h: np.ndarray,
    J: np.ndarray,
    drift: np.ndarray,
    u0: np.ndarray,
    f: np.ndarray,
) -> np.ndarray:
    """(*) for a square, undamped task (m = n, ``λ = 0``), as
    ``τ = M J⁻¹ (u₀ - J̇ q̇) + h - Jᵀ f`` (module docstring) [N m].

    ``M`` (n, n) [kg m^2], ``h = C q̇ + G`` [N m], ``J`` (n, n), ``drift =
    J̇ q̇`` (n,), ``u0`` the commanded task acceleration (n,), or k of them
    (k, n) at the same state (they share the LU factorisation of ``J``),
    ``f`` [N] the measured force on the translation rows (its first ``len(f)``
    rows). Over a run, every argument has a leading sample axis N (``M`` is
    then (N, n, n)) and the torques are (N, n). No validation (hot path);
    raises :class:`SingularConfigurationError` when ``J`` is exactly singular
    (near a singularity it returns an enormous torque: the controller's cond(J)
    check, or damping, is the guard).
    """
    compile_kernels()  # the first call of a process only
    if M.ndim == 3:  # a run: one state per sample
        tau = np.empty(drift.shape)
        if square_torque_run(M, h, J, drift, u0, f, tau) >= 0:
            raise _singular()
        return tau
    rows = u0.reshape(1, -1) if u0.ndim == 1 else u0
    tau = np.empty((rows.shape[0], J.shape[1]))
    if not square_torque_rows(M, h, J, drift, rows, f, tau):
        raise _singular()
    return tau[0] if u0.ndim == 1 else tau


def _singular() -> SingularConfigurationError:
    return SingularConfigurationError(
        "the task Jacobian is singular: the control law cannot invert it; keep the "
        "trajectory away from the workspace boundary, or damp the inverse (SingularityDamping)"
    )


def torque_bound(
    M: np.ndarray,
    J: np.ndarray,
    drift: np.ndarray,
    u0: np.ndarray,
    h: np.ndarray,
    f: np.ndarray,
    tau0: np.ndarray | None,
    damping: float,
) -> float:
    """The bound (**) of the module docstring on ``|τ|`` [N m] (2-norms) for a
    damping ``λ² > 0``: what the damped torque map cannot exceed at this state."""
    if not damping > 0.0:
        return float("inf")
    eig = np.linalg.eigvalsh(M)
    tau0 = np.zeros_like(h) if tau0 is None else tau0
    return float(
        np.sqrt(eig[-1]) * np.linalg.norm(u0 - drift) / (2.0 * np.sqrt(damping))
        + np.sqrt(eig[-1] / eig[0]) * np.linalg.norm(h - tau0)
        + np.linalg.norm(J[: f.shape[0]], 2) * np.linalg.norm(f)
        + np.linalg.norm(tau0)
    )
