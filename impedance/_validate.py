"""Input checks shared by the package: numbers, shapes, finiteness, positive definiteness."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from .errors import InvalidInputError

FloatArray = np.ndarray


def as_number(
    value: Any,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    strict_low: bool = False,
    unit: str = "",
    error: type[InvalidInputError] = InvalidInputError,
) -> float:
    """``value`` as a finite float, or ``error`` naming ``name``: a real number
    (not a bool), ``>= low`` (``> low`` with ``strict_low``) and ``<= high``
    where given. ``unit`` (e.g. ``"[m/N]"``) goes into the messages."""
    suffix = f" {unit}" if unit else ""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise error(f"{name}: expected a number{suffix}, got {value!r}")
    number = float(value)
    above = low is None or (number > low if strict_low else number >= low)
    if not (math.isfinite(number) and above and (high is None or number <= high)):
        bounds = [f"{'>' if strict_low else '>='} {low:g}"] if low is not None else []
        bounds += [f"<= {high:g}"] if high is not None else []
        limits = "".join(" and " + b for b in bounds)
        raise error(f"{name}: must be finite{limits}{suffix}, got {number}")
    return number


def as_vector(
    value: Any,
    size: int,
    name: str,
    *,
    error: type[InvalidInputError] = InvalidInputError,
) -> FloatArray:
    """``value`` as a new finite float vector of length ``size``, or ``error``."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise error(f"{name}: expected {size} numbers, got {value!r} ({exc})") from None
    if arr.ndim == 0 and size == 1:
        arr = arr.reshape(1)
    if arr.shape != (size,):
        raise error(f"{name}: expected shape ({size},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{name}: must be finite, got {arr.tolist()}")
    return arr


def as_matrix(
    value: Any,
    size: int,
    name: str,
    *,
    error: type[InvalidInputError] = InvalidInputError,
) -> FloatArray:
    """``value`` as a finite ``size x size`` float matrix. A scalar ``s`` becomes
    ``s * I`` and a vector of length ``size`` becomes a diagonal matrix."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise error(f"{name}: expected a scalar or a {size}x{size} matrix ({exc})") from None
    if arr.ndim == 0 and np.isfinite(arr):
        arr = float(arr) * np.eye(size)
    elif arr.shape == (size,):
        arr = np.diag(arr)
    if not np.all(np.isfinite(arr)):
        raise error(f"{name}: must be finite, got {arr.tolist()}")
    if arr.shape != (size, size):
        raise error(
            f"{name}: expected a scalar, a length-{size} diagonal or a {size}x{size} "
            f"matrix, got shape {arr.shape}"
        )
    return arr


def check_positive_definite(
    matrix: FloatArray,
    name: str,
    *,
    symmetric: bool = True,
    error: type[InvalidInputError] = InvalidInputError,
) -> None:
    """Raise ``error`` unless ``matrix`` is positive definite.

    With ``symmetric`` the matrix must also be symmetric (to 1e-12 relative);
    otherwise only its symmetric part must be positive definite
    (``xᵀ A x > 0`` for all ``x != 0``).
    """
    scale = max(1.0, float(np.max(np.abs(matrix))))
    if symmetric and not np.allclose(matrix, matrix.T, rtol=0.0, atol=1e-12 * scale):
        raise error(f"{name} must be symmetric, got {matrix.tolist()}")
    eig = np.linalg.eigvalsh(0.5 * (matrix + matrix.T))
    if eig[0] <= 0.0:
        raise error(
            f"{name} must be positive definite; its smallest eigenvalue "
            f"{'' if symmetric else '(of the symmetric part) '}is {eig[0]:.6g}. "
            f"Got {matrix.tolist()}"
        )


def readonly(arr: FloatArray) -> FloatArray:
    """Mark ``arr`` read-only and return it."""
    arr.flags.writeable = False
    return arr
