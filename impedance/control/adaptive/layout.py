"""Where each quantity sits in the adaptive law's flat vectors: one definition,
read by the named views (:class:`~impedance.control.adaptive.state.AdaptiveState`,
:func:`~impedance.control.adaptive.law.adaptive_law`'s output) and by the
compiled kernel (:mod:`impedance.control.adaptive.kernel`).

For task dimension m:

* the controller **state** ``x_c``: ``e_m`` (m), ``de_m`` (m), ``∫ϖ`` (m),
  ``∫ϖ ėᵀ`` (m x m, row-major), ``∫ϖ eᵀ`` (m x m): ``3m + 2m²`` entries;
* the kernel's **output**: ``u_0, e, de, ϖ`` (m each), ``Â, B̂`` (m x m each,
  row-major), ``ĉ`` (m), then the state derivative (``3m + 2m²``).

The functions are compiled by numba (so the kernel can call them) and run as
plain Python under ``NUMBA_DISABLE_JIT=1``; :func:`state_layout` and
:func:`output_layout` cache their values for Python callers.
"""

from __future__ import annotations

import functools

import numba

__all__ = ["output_layout", "output_offsets", "state_layout", "state_offsets"]


@numba.njit(cache=True)
def state_offsets(m: int) -> tuple[int, int, int, int, int, int]:
    """Start of ``e_m, de_m, ∫ϖ, ∫ϖ ėᵀ, ∫ϖ eᵀ`` in the state, and its length."""
    return 0, m, 2 * m, 3 * m, 3 * m + m * m, 3 * m + 2 * m * m


@numba.njit(cache=True)
def output_offsets(m: int) -> tuple[int, int, int, int, int, int, int, int, int]:
    """Start of ``u_0, e, de, ϖ, Â, B̂, ĉ, dstate`` in the kernel's output, and its length."""
    state_size = 3 * m + 2 * m * m
    c_hat = 4 * m + 2 * m * m
    return 0, m, 2 * m, 3 * m, 4 * m, 4 * m + m * m, c_hat, c_hat + m, c_hat + m + state_size


@functools.cache
def state_layout(m: int) -> tuple[int, ...]:
    """:func:`state_offsets` as a cached Python tuple."""
    return tuple(int(v) for v in state_offsets(m))


@functools.cache
def output_layout(m: int) -> tuple[int, ...]:
    """:func:`output_offsets` as a cached Python tuple."""
    return tuple(int(v) for v in output_offsets(m))
