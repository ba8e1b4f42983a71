"""What a driver (continuous or sampled) hands back: the sampled states and how it went."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..environment.sensor import Reading

__all__ = ["Integration"]


class Integration(NamedTuple):
    """The states at the record times, before the outputs are reconstructed."""

    t: np.ndarray
    """Record times [s], (N,)."""
    Y: np.ndarray
    """States ``[q, dq, x_c]`` at ``t``, (N, 2n + k)."""
    measured: Reading | None
    """What the controller measured at ``t`` (sampled mode), else ``None``: the
    plant's own state and contact force."""
    stats: dict[str, Any]
    """Solver statistics (JSON-serialisable)."""
    failure: str | None
    """Why the run stopped early, or ``None``."""
