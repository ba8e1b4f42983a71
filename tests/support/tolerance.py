"""How closely a test may compare numbers that were not computed by the same
arithmetic in the same process: the rule of docs/testing.md, as functions.

Three cases, each with the tolerance it allows:

1. **The same arithmetic in the same process** (a cached value against a fresh
   one, a step against a replay of it, a saved array read back): equality, bit
   for bit. Both sides round alike on any machine.
2. **One evaluation by two implementations** (Pinocchio's ``M(q)`` against the
   closed form, a compiled kernel against NumPy): :func:`evaluated`, a few
   hundred units of round-off of the quantity's scale. A CPU, a BLAS kernel or
   a compiler changes which way each operation rounds, not how much.
3. **An integrated trajectory against one computed elsewhere** (a stored
   fixture, an independent implementation, another engine): :func:`integrated`,
   from the integrator's own accuracy, ``factor · (rtol · scale + atol)``. An
   adaptive integrator's step sequence depends on round-off (LSODA's stiffness
   switch, a step accepted on one machine and rejected on another), so two
   machines can differ by a local error bound, not by an ulp: measured, the
   paper scenario's format-1 fixtures are 8e-12 from a fresh run with NumPy's
   AVX2 kernels and numba's host CPU switched off, and 1.2e-9 on another
   x86-64 machine, against ``rtol · scale`` = 1.5e-7 rad.

``.ci/run`` reruns the tests marked ``numerics`` (the ones of cases 2 and 3)
with ``NPY_DISABLE_CPU_FEATURES`` and ``NUMBA_CPU_NAME=generic``, so a tolerance
that holds on one CPU only fails there.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EPS", "INTEGRATION_FACTOR", "assert_integrated_close", "evaluated", "integrated"]

EPS = float(np.finfo(float).eps)
"""Double precision's unit round-off, 2.2e-16."""

INTEGRATION_FACTOR = 10.0
"""How many local error bounds two machines' runs may differ by: a global error
of a stable, well-resolved run stays within a few local bounds (the paper runs:
within 1e-2 of one), and 10 leaves room for it."""


def scale_of(values) -> float:
    """The quantity's scale: its largest absolute value, at least 1 (a signal
    that stays near zero is compared against the unit of its field)."""
    array = np.asarray(values, dtype=float)
    return max(float(np.max(np.abs(array))) if array.size else 0.0, 1.0)


def evaluated(scale: float, operations: float = 100.0) -> float:
    """Absolute tolerance for one evaluation of a quantity of size ``scale`` by
    two implementations: ``operations`` roundings of ``eps · scale`` each (the
    error of a sum of that many terms, or of a short chain of products)."""
    return float(operations) * EPS * float(scale)


def integrated(reference, rtol: float, atol: float, factor: float = INTEGRATION_FACTOR) -> float:
    """Absolute tolerance for an integrated signal (``reference``, any shape)
    against one integrated on another machine or by another implementation at
    the solver tolerances ``rtol``, ``atol``: ``factor · (rtol · scale + atol)``,
    ``scale`` from :func:`scale_of`."""
    return float(factor) * (float(rtol) * scale_of(reference) + float(atol))


def assert_integrated_close(
    actual, desired, rtol: float, atol: float, *, name: str = "", factor: float = INTEGRATION_FACTOR
) -> None:
    """``actual`` equals ``desired`` within :func:`integrated`'s tolerance (and
    has its shape); the message names the field and both numbers."""
    actual, desired = np.asarray(actual, dtype=float), np.asarray(desired, dtype=float)
    assert actual.shape == desired.shape, f"{name}: shape {actual.shape} != {desired.shape}"
    tolerance = integrated(desired, rtol, atol, factor)
    diff = float(np.max(np.abs(actual - desired))) if desired.size else 0.0
    assert diff <= tolerance, f"{name}: max difference {diff:.3g} > tolerance {tolerance:.3g}"
