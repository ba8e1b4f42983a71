"""What a driver (continuous or sampled) hands back: the sampled states and how it went."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..environment.sensor import Reading

__all__ = ["ContactTrace", "Integration", "SaturationCount", "TorqueRecord"]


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


class TorqueRecord(NamedTuple):
    """What the torque limits did at the record times (sampled mode with
    ``[limits]``): the torque applied, the law's, and where they differ."""

    tau: np.ndarray
    """The torque applied to the plant [N m], (N, n)."""
    requested: np.ndarray
    """The law's torque before the limits [N m], (N, n)."""
    limited: np.ndarray
    """Whether a limit changed joint i's torque, (N, n) bool."""

    def until(self, count: int) -> TorqueRecord:
        return TorqueRecord(*(a[:count] for a in self))


class SaturationCount(NamedTuple):
    """What the actuators' saturation did at the control instants of a sampled
    run (every instant, not only the record's)."""

    instants: int
    """Control instants whose command went to the actuators (with ``on_saturation =
    "error"``, the last one stopped the run instead)."""
    saturated: np.ndarray
    """Instants at which joint i's command exceeded its effort limit, (n,) int."""
    first: np.ndarray
    """The first such instant's time [s] per joint, NaN if none, (n,)."""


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
    torque: TorqueRecord | None = None
    """The applied and requested torques (sampled mode with torque limits), else
    ``None`` (the torque is the law's, recomputed from the states)."""
    force: np.ndarray | None = None
    """The contact force on the plant at ``t`` [N], (N, m), when the plant
    engine computes it (a MuJoCo contact), else ``None`` (the contact model's)."""
    saturation: SaturationCount | None = None
    """The saturation at every control instant (sampled mode with effort
    limits), else ``None`` (counted on the record's samples)."""

    def until(self, count: int, failure: str | None) -> Integration:
        """The first ``count`` records, with ``failure``."""
        t_last = float(self.t[count - 1]) if count else 0.0
        return Integration(
            self.t[:count],
            self.Y[:count],
            None if self.measured is None else Reading(*(a[:count] for a in self.measured)),
            self.stats,
            failure,
            None if self.contact is None else self.contact.until(count, t_last),
            None if self.torque is None else self.torque.until(count),
            None if self.force is None else self.force[:count],
            self.saturation,
        )
