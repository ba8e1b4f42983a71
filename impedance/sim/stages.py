"""The fixed-step hold's vector arithmetic, compiled by numba.

A hold of the sampled mode moves ``y = [q, dq]`` (a few entries) through a
handful of stage updates; NumPy's dispatch of each operation is, on vectors
this short, the whole cost. These kernels do a stage update, or the step's
stiffness estimate, in one call each. ``NUMBA_DISABLE_JIT=1`` runs them as plain Python.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["axpy", "rk4_step", "stiffness_estimate", "trapezoid"]


@numba.njit(cache=True, nogil=True)
def axpy(y: np.ndarray, h: float, k: np.ndarray) -> np.ndarray:
    """``y + h k``, a new array (a stage's state, or an Euler predictor)."""
    out = np.empty_like(y)
    for i in range(y.shape[0]):
        out[i] = y[i] + h * k[i]
    return out


@numba.njit(cache=True, nogil=True)
def trapezoid(y: np.ndarray, half: float, k1: np.ndarray, k2: np.ndarray) -> np.ndarray:
    """``y + (h/2) (k1 + k2)`` with ``half = h/2``: Heun's (the explicit
    trapezoidal rule's) step, a new array."""
    out = np.empty_like(y)
    for i in range(y.shape[0]):
        out[i] = y[i] + half * (k1[i] + k2[i])
    return out


@numba.njit(cache=True, nogil=True)
def rk4_step(
    y: np.ndarray, h: float, k1: np.ndarray, k2: np.ndarray, k3: np.ndarray, k4: np.ndarray
) -> np.ndarray:
    """``y + (h/6) (k1 + 2 k2 + 2 k3 + k4)``: the classical RK4 step, a new array."""
    out = np.empty_like(y)
    sixth = h / 6.0
    for i in range(y.shape[0]):
        out[i] = y[i] + sixth * (k1[i] + k4[i] + 2.0 * (k2[i] + k3[i]))
    return out


@numba.njit(cache=True, nogil=True)
def stiffness_estimate(k1: np.ndarray, k2: np.ndarray, k3: np.ndarray, scale: float) -> float:
    """``scale |k3 - k2| / |k2 - k1|``: a step's ``h |λ|`` from three
    derivatives whose states differ by ``k3 - k2 ≈ (h / scale) Jf (k2 - k1)``
    (module :mod:`impedance.sim.hold`); 0 when ``k2 = k1``, NaN when a
    derivative is not finite."""
    spread = 0.0
    change = 0.0
    for i in range(k1.shape[0]):
        d1 = k2[i] - k1[i]
        d2 = k3[i] - k2[i]
        spread += d1 * d1
        change += d2 * d2
    if not (math.isfinite(spread) and math.isfinite(change)):
        return math.nan
    if spread == 0.0:
        return 0.0
    return scale * math.sqrt(change / spread)
