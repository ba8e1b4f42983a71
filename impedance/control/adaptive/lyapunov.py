"""Design of the Lyapunov matrix P of Theorem 1 (eq. 11).

The error system (10) has the state matrix ``M_x = [[0, I], [-B_m, -A_m]]``.
Theorem 1 asks for a symmetric positive definite ``P = [[P_0, P_1], [P_1^T, P_2]]``
with ``P M_x + M_x^T P = -Q`` and ``Q`` positive definite; the adaptation laws
(21)-(23) use only the blocks ``P_1`` and ``P_2``.

* :func:`design_from_Q` solves eq. (11) for ``P`` given ``Q`` (scipy).
* :func:`recover_Q` checks given ``P_1, P_2`` (as printed in a paper) by
  completing ``P_0`` and recovering ``Q``. For the paper's ``A_m = 20 I``,
  ``B_m = 400 I``, ``P_1 = 1.25 I``, ``P_2 = 6.56 I`` it gives
  ``P_0 = 2649 I`` and ``Q = diag(1000, 259.9)`` per axis (docs/paper-reading.md).

The paper prints ``P_1`` in both off-diagonal blocks; for a symmetric ``P`` the
lower one is ``P_1^T`` (equal for the diagonal gains of Section 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from ..._validate import as_matrix, check_positive_definite, readonly
from ...bounds import MAX_DERIVED, MAX_MAGNITUDE
from ...errors import GainsError

__all__ = ["LyapunovDesign", "design_from_Q", "error_state_matrix", "recover_Q"]


@dataclass(frozen=True, slots=True)
class LyapunovDesign:
    """A solution of eq. (11): ``P M_x + M_x^T P = -Q``, both ``P`` and ``Q``
    symmetric positive definite. Blocks are m x m."""

    P: np.ndarray
    Q: np.ndarray
    M_x: np.ndarray

    @property
    def dim(self) -> int:
        return self.P.shape[0] // 2

    @property
    def P_0(self) -> np.ndarray:
        return self.P[: self.dim, : self.dim]

    @property
    def P_1(self) -> np.ndarray:
        return self.P[: self.dim, self.dim :]

    @property
    def P_2(self) -> np.ndarray:
        return self.P[self.dim :, self.dim :]

    def residual(self) -> float:
        """``max |P M_x + M_x^T P + Q|``: zero for an exact solution of eq. (11)."""
        return float(np.max(np.abs(self.P @ self.M_x + self.M_x.T @ self.P + self.Q)))


def error_state_matrix(A_m, B_m, *, dim: int | None = None) -> np.ndarray:
    """``M_x = [[0, I], [-B_m, -A_m]]`` of eq. (10), 2m x 2m. Scalars broadcast to
    ``s I`` of size ``dim`` (default: the size of a non-scalar argument, else 1)."""
    A_m, B_m = _pair(A_m, B_m, dim)
    m = A_m.shape[0]
    return np.block([[np.zeros((m, m)), np.eye(m)], [-B_m, -A_m]])


def design_from_Q(A_m, B_m, Q, *, dim: int | None = None) -> LyapunovDesign:
    """Solve eq. (11) for ``P`` given a symmetric positive definite ``Q`` (2m x 2m;
    a scalar or a length-2m vector gives a diagonal ``Q``).

    Raises :class:`GainsError` when ``Q`` is not positive definite, when ``M_x``
    is not Hurwitz (then no positive definite ``P`` exists), or when the
    solution is not positive definite.
    """
    if dim is None and np.ndim(A_m) == 0 and np.ndim(B_m) == 0 and np.ndim(Q) >= 1:
        dim = np.shape(Q)[0] // 2
    M_x = error_state_matrix(A_m, B_m, dim=dim)
    Q = as_matrix(Q, M_x.shape[0], "Q", error=GainsError, bound=MAX_MAGNITUDE)
    check_positive_definite(Q, "Q", error=GainsError)
    eig = np.linalg.eigvals(M_x)
    if np.max(eig.real) >= 0.0:
        raise GainsError(
            f"the reference model (8) is not asymptotically stable: M_x has an eigenvalue "
            f"with real part {np.max(eig.real):.6g} >= 0; choose A_m, B_m positive definite"
        )
    # scipy solves a X + X a^H = q; with a = M_x^T this is eq. (11).
    P = scipy.linalg.solve_continuous_lyapunov(M_x.T, -Q)
    P = 0.5 * (P + P.T)
    check_positive_definite(P, "P (solution of eq. 11)", error=GainsError)
    return LyapunovDesign(P=readonly(P), Q=readonly(Q.copy()), M_x=readonly(M_x))


def recover_Q(A_m, B_m, P_1, P_2, P_0=None, *, dim: int | None = None) -> LyapunovDesign:
    """Check given ``P_1, P_2`` against eq. (11) and return the full design.

    With ``P = [[P_0, P_1], [P_1^T, P_2]]`` eq. (11) gives, block by block,
    ``Q_11 = P_1 B_m + B_m^T P_1^T``,
    ``Q_12 = P_1 A_m + B_m^T P_2 - P_0``,
    ``Q_22 = P_2 A_m + A_m^T P_2 - P_1 - P_1^T``.
    ``P_0`` does not enter the adaptation laws, so Theorem 1 holds when *some*
    symmetric ``P_0`` makes both ``P`` and ``Q`` positive definite. By default
    ``P_0`` is completed as the symmetric part of ``X = P_1 A_m + B_m^T P_2``,
    the symmetric ``P_0`` that makes ``Q_12`` smallest (zero, i.e. ``Q`` block
    diagonal, when ``X`` is symmetric, as for the paper's diagonal gains); if
    that fails, the smallest eigenvalue of ``P`` and ``Q`` (a concave function
    of ``P_0``) is maximised over ``P_0`` from there. Pass the ``P_0`` of a
    design to recover its ``Q`` exactly. Raises :class:`GainsError` unless
    ``P_2`` is symmetric and both ``P`` and ``Q`` are positive definite.
    """
    A_m, B_m = _pair(A_m, B_m, dim, P_1, P_2)
    m = A_m.shape[0]
    P_1 = as_matrix(P_1, m, "P_1", error=GainsError, bound=MAX_MAGNITUDE)
    P_2 = as_matrix(P_2, m, "P_2", error=GainsError, bound=MAX_MAGNITUDE)
    check_positive_definite(P_2, "P_2", error=GainsError)
    M_x = error_state_matrix(A_m, B_m)
    if P_0 is None:
        P_0 = _complete_P_0(P_1, P_2, M_x)
    else:
        P_0 = as_matrix(P_0, m, "P_0", error=GainsError, bound=MAX_DERIVED)
    P, Q = _P_and_Q(P_0, P_1, P_2, M_x)
    check_positive_definite(P, "P = [[P_0, P_1], [P_1^T, P_2]]", error=GainsError)
    try:
        check_positive_definite(Q, "Q", error=GainsError)
    except GainsError as exc:
        raise GainsError(
            f"P_1 = {P_1.tolist()}, P_2 = {P_2.tolist()} do not satisfy Theorem 1 with "
            f"A_m = {A_m.tolist()}, B_m = {B_m.tolist()}: the recovered {exc}. Design P from "
            "a positive definite Q with impedance.design_from_Q instead."
        ) from None
    return LyapunovDesign(P=readonly(P), Q=readonly(Q), M_x=readonly(M_x))


def _P_and_Q(P_0, P_1, P_2, M_x) -> tuple[np.ndarray, np.ndarray]:
    P = np.block([[P_0, P_1], [P_1.T, P_2]])
    Q = -(P @ M_x + M_x.T @ P)
    return P, 0.5 * (Q + Q.T)


def _complete_P_0(P_1: np.ndarray, P_2: np.ndarray, M_x: np.ndarray) -> np.ndarray:
    """A symmetric ``P_0`` making ``P`` and ``Q`` positive definite, if one is found."""
    m = P_1.shape[0]
    B_m, A_m = -M_x[m:, :m], -M_x[m:, m:]
    X = P_1 @ A_m + B_m.T @ P_2
    start = 0.5 * (X + X.T)
    P, Q = _P_and_Q(start, P_1, P_2, M_x)
    scale_P, scale_Q = np.linalg.norm(P, 2), np.linalg.norm(Q, 2)

    def margin(P_0: np.ndarray) -> float:
        P, Q = _P_and_Q(P_0, P_1, P_2, M_x)
        return min(np.linalg.eigvalsh(P)[0] / scale_P, np.linalg.eigvalsh(Q)[0] / scale_Q)

    if margin(start) > 0.0:
        return start
    rows, cols = np.triu_indices(m)

    def to_matrix(v: np.ndarray) -> np.ndarray:
        S = np.zeros((m, m))
        S[rows, cols] = v
        return S + np.triu(S, 1).T

    # The margin is relative to P's and Q's norms: 1e-6 of it is far below any
    # margin a design has (measured 4e-4 to 1e-2 on random full-Q designs, the
    # same to three digits as with 1e-12 and four times the iterations; 0.1 s
    # a search instead of up to 0.6 s).
    step = 0.1 * max(np.abs(start).max(), scale_P)
    v0 = start[rows, cols]
    simplex = np.vstack([v0, v0 + step * np.eye(len(v0))])
    best = scipy.optimize.minimize(
        lambda v: -margin(to_matrix(v)),
        v0,
        method="Nelder-Mead",
        options={
            "initial_simplex": simplex,
            "xatol": 1e-6 * step,
            "fatol": 1e-6,
            "maxiter": 1000,
        },
    )
    return to_matrix(best.x) if -best.fun > 0.0 else start


def _pair(A_m, B_m, dim: int | None, *others) -> tuple[np.ndarray, np.ndarray]:
    """``A_m, B_m`` as m x m matrices; m is ``dim`` or the size of the first
    non-scalar among ``A_m, B_m, *others`` (1 when all are scalars)."""
    if dim is None:
        sizes = [np.shape(v)[0] for v in (A_m, B_m, *others) if np.ndim(v) >= 1]
        dim = sizes[0] if sizes else 1
    return (
        as_matrix(A_m, dim, "A_m", error=GainsError, bound=MAX_MAGNITUDE),
        as_matrix(B_m, dim, "B_m", error=GainsError, bound=MAX_MAGNITUDE),
    )
