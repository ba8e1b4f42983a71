"""What a driver (continuous or sampled) hands back: the sampled states and how it went."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..environment.sensor import Reading

__all__ = ["ContactTrace", "Integration"]


class ContactTrace(NamedTuple):
    """The contact state of a run with a unilateral contact, from its events."""

    touching: np.ndarray
    """The contact state at each record time, (N,) bool."""
    switches: np.ndarray
    """Every contact event, in order: its time [s] and the state after it (1.0:
    in contact, 0.0: apart), (K, 2)."""
    initial: bool
    """The contact state at t = 0."""

    def until(self, count: int, t_last: float) -> ContactTrace:
        """The trace of the first ``count`` records, with the events up to ``t_last`` [s]."""
        keep = self.switches[:, 0] <= t_last if len(self.switches) else slice(0)
        return ContactTrace(self.touching[:count], self.switches[keep], self.initial)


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
    contact: ContactTrace | None = None
    """The contact events and states (a unilateral contact), else ``None``."""
