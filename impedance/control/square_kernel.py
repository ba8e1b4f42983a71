"""The square task's torque arithmetic, compiled by numba and written index by index.

With a square, invertible task Jacobian (m = n) the operational-space torque
map (:mod:`impedance.control.operational`, its equation (*)) reads
``τ = M J⁻¹ (u₀ - J̇ q̇) + h - Jᵀ f``; :func:`square_torque_rows` evaluates it
for k task accelerations at one state with one LU factorisation of ``J``
(partial pivoting, as LAPACK's ``dgetrf``), :func:`square_torque_run` at every
state of a run. On the paper's 2 x 2 arrays
NumPy's and SciPy's per-call overheads (a LAPACK solve through SciPy's wrapper
alone costs 3 us) would be most of the cost; the kernel does the whole map
in about 1 us. ``NUMBA_DISABLE_JIT=1`` runs the same code as plain Python.
One signature each (:mod:`impedance.control.kernel_types`): one compiled version,
compiled (or loaded from numba's cache) by :func:`compile_kernels` on first use.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import types

from .kernel_types import IN1, IN2, IN3, OUT2, compiler

__all__ = [
    "SQUARE_TORQUE_ROWS",
    "SQUARE_TORQUE_RUN",
    "compile_kernels",
    "square_torque_rows",
    "square_torque_run",
]

SQUARE_TORQUE_ROWS = types.boolean(IN2, IN1, IN2, IN1, IN2, IN1, OUT2)
""":func:`square_torque_rows`' one signature."""
SQUARE_TORQUE_RUN = types.int64(IN3, IN2, IN3, IN2, IN2, IN2, OUT2)
""":func:`square_torque_run`'s one signature."""


@numba.njit(cache=True, nogil=True)
def square_torque_rows(M, h, J, drift, u0, f, out):
    """``out[i] = M J⁻¹ (u0[i] - drift) + h - J[:len(f)]ᵀ f`` for every row ``i``.

    ``M`` (n, n) [kg m^2], ``h = C q̇ + G`` (n,) [N m], ``J`` (n, n), ``drift =
    J̇ q̇`` (n,), ``u0`` (k, n) task accelerations, ``f`` (m_f,) [N] the force on
    the first ``m_f <= n`` task rows, ``out`` (k, n) receives the torques [N m].
    Returns False, leaving ``out`` unfinished, when ``J`` is exactly singular
    (a zero pivot: LAPACK's ``info > 0``); True otherwise. No other check.
    """
    n = J.shape[0]
    lu = J.copy()
    pivots = np.empty(n, dtype=np.int64)
    for c in range(n):  # LU with partial pivoting: P J = L U, L unit lower, in lu
        p = c
        largest = abs(lu[c, c])
        for i in range(c + 1, n):
            if abs(lu[i, c]) > largest:
                largest = abs(lu[i, c])
                p = i
        if largest == 0.0:
            return False
        pivots[c] = p
        if p != c:
            for j in range(n):
                lu[c, j], lu[p, j] = lu[p, j], lu[c, j]
        for i in range(c + 1, n):
            lu[i, c] /= lu[c, c]
            for j in range(c + 1, n):
                lu[i, j] -= lu[i, c] * lu[c, j]
    base = np.empty(n)  # h - Jᵀ f, shared by the k rows
    for i in range(n):
        b = h[i]
        for j in range(f.shape[0]):
            b -= J[j, i] * f[j]
        base[i] = b
    y = np.empty(n)
    for row in range(u0.shape[0]):
        for i in range(n):
            y[i] = u0[row, i] - drift[i]
        for c in range(n):  # y <- P y
            p = pivots[c]
            if p != c:
                y[c], y[p] = y[p], y[c]
        for i in range(n):  # L z = P y
            for j in range(i):
                y[i] -= lu[i, j] * y[j]
        for i in range(n - 1, -1, -1):  # U x = z: x = J⁻¹ (u0 - drift) [rad/s^2]
            for j in range(i + 1, n):
                y[i] -= lu[i, j] * y[j]
            y[i] /= lu[i, i]
        for i in range(n):
            t = base[i]
            for j in range(n):
                t += M[i, j] * y[j]
            out[row, i] = t
    return True


@numba.njit(cache=True, nogil=True)
def square_torque_run(M, h, J, drift, u0, f, out):
    """:func:`square_torque_rows` at each of N states of a run, one task
    acceleration each: ``M`` (N, n, n), ``h`` (N, n), ``J`` (N, n, n), ``drift``
    (N, n), ``u0`` (N, n), ``f`` (N, m_f), ``out`` (N, n). Returns the index of
    the first state whose ``J`` is exactly singular, or -1."""
    for k in range(M.shape[0]):
        if not square_torque_rows(M[k], h[k], J[k], drift[k], u0[k : k + 1], f[k], out[k : k + 1]):
            return k
    return -1


compile_kernels = compiler(
    (square_torque_rows, SQUARE_TORQUE_ROWS), (square_torque_run, SQUARE_TORQUE_RUN)
)
"""Compile the kernels for their signatures, or load them from numba's cache
(once a process): called before their first use."""
