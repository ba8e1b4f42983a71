"""Input checks shared by the package: numbers, integers, choices, shapes,
finiteness, positive definiteness.

Every check takes the ``name`` to put in its message and the ``error`` class
to raise (an :class:`~impedance.errors.InvalidInputError` subclass: scenario
loading passes :class:`~impedance.errors.ScenarioError`, gains pass
:class:`~impedance.errors.GainsError`), so one rule gives one message wherever
it is checked.
"""

from __future__ import annotations

import difflib
import math
import numbers
import os
import reprlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .bounds import MAX_MAGNITUDE, nesting_depth
from .errors import InvalidInputError

__all__ = [
    "all_finite",
    "as_choice",
    "as_integer",
    "as_matrix",
    "as_number",
    "as_path",
    "as_string",
    "as_vector",
    "check_magnitude",
    "check_positive_definite",
    "quote",
    "readonly",
]

FloatArray = np.ndarray
Error = type[InvalidInputError]


def _bounds_text(low: float | None, high: float | None, strict_low: bool) -> str:
    """``" and >= 0 and <= 1"``-style text for the finite bounds that are given
    (an infinite one bounds nothing a finite number could break)."""
    bounds = [f"{'>' if strict_low else '>='} {low:g}"] if _finite(low) else []
    bounds += [f"<= {high:g}"] if _finite(high) else []
    return "".join(" and " + b for b in bounds)


def _finite(bound: float | None) -> bool:
    return bound is not None and math.isfinite(bound)


def as_number(
    value: Any,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    strict_low: bool = False,
    unit: str = "",
    error: Error = InvalidInputError,
) -> float:
    """``value`` as a finite float, or ``error`` naming ``name``: a real number
    (not a bool), ``>= low`` (``> low`` with ``strict_low``) and ``<= high``
    where given. ``unit`` (e.g. ``"[m/N]"``) goes into the messages."""
    suffix = f" {unit}" if unit else ""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise error(f"{name}: expected a number{suffix}, got {_quote(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer of hundreds of digits
        limits = _bounds_text(low, high, strict_low)
        digits = f"of {_digits(value)} digits " if isinstance(value, int) else ""
        raise error(
            f"{name}: must be finite{limits}{suffix}, got an integer {digits}"
            "(beyond the largest float)"
        ) from None
    above = low is None or (number > low if strict_low else number >= low)
    if not (math.isfinite(number) and above and (high is None or number <= high)):
        limits = _bounds_text(low, high, strict_low)
        raise error(f"{name}: must be finite{limits}{suffix}, got {number}")
    return number


def as_integer(
    value: Any,
    name: str,
    *,
    low: int | None = None,
    high: int | None = None,
    error: Error = InvalidInputError,
) -> int:
    """``value`` as an ``int`` (a bool is not one) ``>= low`` and ``<= high``
    where given, or ``error``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise error(f"{name}: expected an integer, got {_quote(value)}")
    number = int(value)
    below, above = low is not None and number < low, high is not None and number > high
    if below or above:
        side = f">= {low}" if below else f"<= {high:_}"
        both = f"; it works from {low} to {high:_}" if low is not None and high is not None else ""
        raise error(f"{name}: expected an integer {side}, got {_quote(value)}{both}")
    return number


def _digits(value: int) -> int:
    """The number of decimal digits of ``value`` (without converting it to text,
    which Python refuses past 4300 digits)."""
    return int(abs(value).bit_length() * math.log10(2)) + 1


def check_magnitude(
    value: Any,
    name: str,
    *,
    bound: float = MAX_MAGNITUDE,
    bound_name: str = "MAX_MAGNITUDE",
    error: Error = InvalidInputError,
) -> None:
    """Raise ``error`` naming ``name`` unless every entry of the finite
    ``value`` (a number or an array) is at most ``bound`` in magnitude (by
    default :data:`~impedance.bounds.MAX_MAGNITUDE`, so that no product of two
    accepted numbers overflows)."""
    largest = float(np.max(np.abs(value))) if np.size(value) else 0.0
    if largest > bound:
        raise error(
            f"{name}: must be at most {bound:g} in magnitude (impedance.bounds.{bound_name}), "
            f"got {largest:g}"
        )


def as_choice(
    value: Any, name: str, options: Sequence[Any], *, error: Error = InvalidInputError
) -> Any:
    """``value`` if it is one of ``options``, else ``error`` naming the nearest option."""
    # A bool is not the integer it equals: True must not pass as the choice 1.
    if not isinstance(value, bool) and any(value == o and not isinstance(o, bool) for o in options):
        return value
    near = difflib.get_close_matches(str(value), [str(o) for o in options], n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    raise error(f"{name}: must be one of {list(options)}, got {_quote(value)}{hint}")


def as_string(value: Any, name: str, *, error: Error = InvalidInputError) -> str:
    """``value`` if it is a ``str``, else ``error``."""
    if not isinstance(value, str):
        raise error(f"{name}: expected a string, got {_quote(value)}")
    return value


def as_path(value: Any, name: str, *, error: Error = InvalidInputError) -> Path:
    """``value`` (a ``str`` or ``os.PathLike``, not empty) as a :class:`~pathlib.Path`,
    else ``error`` naming ``name``."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str) or not value:
        raise error(f"{name}: expected a file or folder path, got {_quote(value)}")
    return Path(value)


def as_vector(
    value: Any,
    size: int,
    name: str,
    *,
    error: Error = InvalidInputError,
) -> FloatArray:
    """``value`` as a new finite float vector of length ``size`` (of real numbers:
    not strings or bools), or ``error``."""
    _check_real(value, name, error)
    try:
        arr = np.array(value, dtype=float)
    except OverflowError:
        raise error(f"{name}: must be finite, got an integer beyond the largest float") from None
    except (TypeError, ValueError) as exc:
        raise error(f"{name}: expected {size} numbers, got {_quote(value)} ({exc})") from None
    if arr.ndim == 0 and size == 1:
        arr = arr.reshape(1)
    if arr.shape != (size,):
        raise error(f"{name}: expected shape ({size},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{name}: must be finite, got {_quote(arr.tolist())}")
    return arr


def as_matrix(
    value: Any,
    size: int,
    name: str,
    *,
    error: Error = InvalidInputError,
    bound: float | None = None,
) -> FloatArray:
    """``value`` as a finite ``size x size`` float matrix. A scalar ``s`` becomes
    ``s * I`` and a vector of length ``size`` becomes a diagonal matrix. With
    ``bound``, every entry is at most that in magnitude (:func:`check_magnitude`)."""
    if isinstance(value, bool) or value is None:
        raise error(f"{name}: expected a scalar or a {size}x{size} matrix, got {_quote(value)}")
    _check_real(value, name, error)
    try:
        arr = np.array(value, dtype=float)
    except OverflowError:
        raise error(f"{name}: must be finite, got an integer beyond the largest float") from None
    except (TypeError, ValueError) as exc:
        raise error(
            f"{name}: expected a scalar or a {size}x{size} matrix, got {_quote(value)} ({exc})"
        ) from None
    if arr.ndim == 0 and np.isfinite(arr):
        arr = float(arr) * np.eye(size)
    elif arr.shape == (size,):
        arr = np.diag(arr)
    if not np.all(np.isfinite(arr)):
        raise error(f"{name}: must be finite, got {_quote(arr.tolist())}")
    if arr.shape != (size, size):
        raise error(
            f"{name}: expected a scalar, a length-{size} diagonal or a {size}x{size} "
            f"matrix, got shape {arr.shape}"
        )
    if bound is not None:
        check_magnitude(arr, name, bound=bound, error=error)
    return arr


def check_positive_definite(
    matrix: FloatArray,
    name: str,
    *,
    symmetric: bool = True,
    error: Error = InvalidInputError,
) -> None:
    """Raise ``error`` unless ``matrix`` is positive definite.

    With ``symmetric`` the matrix must also be symmetric (to 1e-12 relative);
    otherwise only its symmetric part must be positive definite
    (``xᵀ A x > 0`` for all ``x != 0``).
    """
    scale = max(1.0, float(np.max(np.abs(matrix))))
    if symmetric and not np.allclose(matrix, matrix.T, rtol=0.0, atol=1e-12 * scale):
        raise error(f"{name} must be symmetric, got {_quote(matrix.tolist())}")
    eig = np.linalg.eigvalsh(0.5 * (matrix + matrix.T))
    if eig[0] <= 0.0:
        raise error(
            f"{name} must be positive definite; its smallest eigenvalue "
            f"{'' if symmetric else '(of the symmetric part) '}is {eig[0]:.6g}. "
            f"Got {_quote(matrix.tolist())}"
        )


def _check_real(value: Any, name: str, error: Error) -> None:
    """Raise ``error`` unless ``value`` is made of real numbers (NumPy would turn
    the strings ``"1.5"`` and the bools ``True`` into floats)."""
    try:
        kind = np.asarray(value).dtype.kind
    except (TypeError, ValueError):  # ragged: let the conversion say what is wrong
        return
    if kind not in "iuf":
        raise error(f"{name}: expected real numbers, got {_quote(value)}")


def all_finite(x: FloatArray) -> bool:
    """Whether every entry of the 1-D float array ``x`` is finite:
    ``np.isfinite(x).all()`` at a sixth of its cost on the hot paths' short
    vectors. A NaN or infinite entry makes the sum NaN or infinite (Python
    floats: no overflow warning), so a finite sum settles it; only a sum that
    overflowed (entries near 1e308) asks NumPy."""
    return math.isfinite(sum(x.tolist())) or bool(np.isfinite(x).all())


def readonly(arr: FloatArray) -> FloatArray:
    """Mark ``arr`` read-only and return it."""
    arr.flags.writeable = False
    return arr


MAX_QUOTE = 80
"""At most this many characters of a bad value are quoted in a message."""


class _ShortRepr(reprlib.Repr):
    def repr_int(self, x: int, level: int) -> str:
        if x.bit_length() > 1000:  # repr refuses past 4300 digits
            return f"<an integer of {_digits(x)} digits>"
        return super().repr_int(x, level)


_SHORT = _ShortRepr()
_SHORT.maxlevel = 4
_SHORT.maxother = _SHORT.maxstring = MAX_QUOTE
"""A ``repr`` that stops at a depth: a value nested thousands deep, or an
integer too long for ``repr``, still quotes in a few characters."""


def quote(value: Any) -> str:
    """``repr(value)``, cut to :data:`MAX_QUOTE` characters; a value nested
    deeper than a few levels, or an integer of more digits than ``repr``
    allows, quoted by a depth-limited ``repr`` (no recursion)."""
    try:
        deep = nesting_depth(value, stop=_SHORT.maxlevel) >= _SHORT.maxlevel
        text = _SHORT.repr(value) if deep else repr(value)
    except ValueError:  # an integer too long for repr
        text = _SHORT.repr(value)
    return text if len(text) <= MAX_QUOTE else text[: MAX_QUOTE - 3] + "..."


_quote = quote
