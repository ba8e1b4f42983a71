"""Comparing a package run with an independent implementation's
(``benchmarks/plain_numpy.py``, ``benchmarks/plain_arms.py``), field by field.

Both integrate the same ODE at the same solver settings, but in different
arithmetic (other expressions, other BLAS calls): an adaptive step accepted by
one and rejected by the other after a change of CPU moves them apart by a
local error bound, so the comparison is case 3 of tests/support/tolerance.py,
at the integrator's accuracy."""

from __future__ import annotations

import numpy as np

from tests.support.tolerance import assert_integrated_close


def field_of(run, field: str) -> np.ndarray:
    """A result attribute, or a controller diagnostic such as ``A_hat``."""
    diagnostics = getattr(run, "diagnostics", None)
    if diagnostics is not None and field in diagnostics:
        return np.asarray(diagnostics[field])
    return np.asarray(getattr(run, field))


def assert_field_matches(
    package, plain, field: str, rtol: float, atol: float, *, samples: int | None = None
) -> None:
    """``package``'s ``field`` has ``plain``'s shape and is within the integrated
    tolerance of it (:func:`~tests.support.tolerance.integrated` at the runs'
    ``rtol``, ``atol``). With ``samples``, only the first that many of the package's
    samples are compared (``plain`` ran a shorter horizon)."""
    ours, theirs = field_of(package, field), field_of(plain, field)
    if samples is not None:
        ours = ours[:samples]
    assert_integrated_close(ours, theirs, rtol, atol, name=field)
