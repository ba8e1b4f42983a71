"""Comparing a package run with an independent implementation's
(``benchmarks/plain_numpy.py``, ``benchmarks/plain_arms.py``), field by field."""

from __future__ import annotations

import numpy as np


def assert_field_matches(package, plain, field: str, tolerance: float) -> None:
    """``package``'s ``field`` (a result attribute, or a controller diagnostic
    such as ``A_hat``) has ``plain``'s shape and is within ``tolerance`` of it."""
    ours = package.diagnostics[field] if field in package.diagnostics else getattr(package, field)
    theirs = getattr(plain, field)
    assert np.shape(ours) == np.shape(theirs), field
    diff = np.max(np.abs(ours - theirs))
    assert diff < tolerance, f"{field}: max difference {diff:.3g}"
