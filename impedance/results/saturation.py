"""When a run asked for the impossible: :class:`SaturationRecord`.

The plant's actuators saturate at the robot's effort limits
(:mod:`impedance.sim.actuators`); its joints should not exceed their velocity
limits (the URDF's ``velocity``, reported, not enforced: the simulated arm
has no drive to stop it). A run records, per joint:

* the **effort limit** [N m] applied and the fraction of the run it was
  saturated at: of the control instants (sampled mode: every torque the plant
  got) or of the result's samples (continuous mode: the adaptive solver's
  steps are not instants of the controller), with the first such time [s];
* the **peak** ``max |tau_commanded| / limit`` over the result's samples
  (above 1: saturated);
* the **velocity** peak ``max |dq| / limit`` and the first sample time [s]
  above the limit.

The record is stored in the result's ``stats["saturation"]`` (JSON, so a
saved result keeps it: :func:`saturation_of`); the torques the law commanded
at a saturated run's samples are its diagnostic ``tau_commanded`` beside
``saturated`` (1 where joint i's limit acted), its ``tau`` the torque the
joints got. :meth:`SaturationRecord.warning` is the command line's one line
per run; :meth:`SaturationRecord.cell` the tables' ``saturated`` column.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..signals import SignalSpec

__all__ = [
    "SATURATION_DIAGNOSTICS",
    "SaturationRecord",
    "saturation_cell",
    "saturation_of",
    "saturation_record",
]

SATURATION_DIAGNOSTICS = {
    "tau_commanded": SignalSpec(
        "N m", "the torque commanded, before the actuators saturate", "joint"
    ),
    "saturated": SignalSpec("", "the joint's actuator saturated (1) or not (0)", "joint"),
}
"""What a run whose actuators saturated records beside the law's diagnostics
(its ``tau`` is the torque the joints got)."""


def _listed(values: Any) -> list[float | None] | None:
    if values is None:
        return None
    return [float(v) if math.isfinite(float(v)) else None for v in values]


@dataclass(frozen=True)
class SaturationRecord:
    """Per-joint actuator saturation and velocity-limit excess of one run (lists
    of one entry per joint; ``None`` for a joint without that limit, or a time
    that never came)."""

    joints: list[str]
    """The joints' names."""
    effort_limit: list[float | None] | None
    """The effort limits applied [N m] (``None``: no limit at all)."""
    fraction: list[float]
    """Fraction of the instants (or samples, ``counted_over``) saturated."""
    first_time: list[float | None]
    """First time [s] joint i saturated."""
    peak: list[float | None]
    """``max |tau_commanded_i| / limit_i`` over the samples."""
    velocity_limit: list[float | None] | None
    """The URDF's velocity limits [rad/s] (``None``: none declared)."""
    velocity_peak: list[float | None]
    """``max |dq_i| / limit_i`` over the samples."""
    velocity_first_time: list[float | None]
    """First sample time [s] with ``|dq_i| > limit_i``."""
    counted_over: str = "samples"
    """``"control instants"`` (sampled mode) or ``"samples"``."""
    on_saturation: str = "warn"
    """What a saturation does (``limits.on_saturation``)."""

    @property
    def saturated(self) -> bool:
        """Whether any actuator saturated."""
        return any(x > 0.0 for x in self.fraction)

    @property
    def velocity_exceeded(self) -> bool:
        """Whether any joint exceeded its velocity limit at a sample."""
        return any(t is not None for t in self.velocity_first_time)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SaturationRecord:
        return cls(**{k: data[k] for k in cls.__dataclass_fields__ if k in data})

    def warning(self, name: str) -> str | None:
        """One line saying what the run ``name`` asked for beyond its limits, or
        ``None`` when it stayed within them."""
        parts = []
        for j, share in enumerate(self.fraction):
            if share > 0.0:
                limit = (self.effort_limit or [None] * len(self.fraction))[j]
                parts.append(
                    f"joint {j + 1} ({self.joints[j]}) saturated at {limit:.4g} N m for "
                    f"{100 * share:.3g} % of the {self.counted_over} from t = "
                    f"{self.first_time[j]:.4g} s (peak {self.peak[j]:.3g} x the limit)"
                )
        for j, when in enumerate(self.velocity_first_time):
            if when is not None:
                parts.append(
                    f"joint {j + 1} ({self.joints[j]}) exceeded its velocity limit from t = "
                    f"{when:.4g} s (peak {self.velocity_peak[j]:.3g} x the limit)"
                )
        if not parts:
            return None
        return f"warning: run {name!r} asked for more than the robot can: " + "; ".join(parts)

    def cell(self) -> str:
        """The tables' ``saturated`` column: ``no``, or each saturated joint with
        its fraction of the run (``j2 12 %``), and ``v`` for a velocity excess."""
        parts = [
            f"j{j + 1} {100 * share:.3g} %" for j, share in enumerate(self.fraction) if share > 0
        ]
        parts += [f"j{j + 1} v" for j, w in enumerate(self.velocity_first_time) if w is not None]
        return ", ".join(parts) or "no"


def saturation_record(
    t: np.ndarray,
    tau_commanded: np.ndarray,
    effort: np.ndarray | None,
    dq: np.ndarray,
    velocity: np.ndarray | None,
    joints: Sequence[str],
    *,
    counts: tuple[int, np.ndarray, np.ndarray] | None = None,
    on_saturation: str = "warn",
) -> SaturationRecord:
    """The record of a run with samples at ``t`` [s] (N,): the commanded torques
    ``tau_commanded`` [N m] and joint velocities ``dq`` [rad/s] (N, n), the effort
    and velocity limits (n,) (``inf``: that joint unlimited; ``None``: none).
    ``counts``: ``(instants, per-joint count, per-joint first time)`` of the
    control instants (sampled mode), else the samples are counted."""
    n = tau_commanded.shape[1]
    nan = np.full(n, np.nan)
    fraction, first, peak = np.zeros(n), nan.copy(), nan.copy()
    if effort is not None:
        over = np.abs(tau_commanded) > effort
        if len(t):
            with np.errstate(divide="ignore", invalid="ignore"):
                peak = np.max(np.abs(tau_commanded), axis=0) / effort
            peak[np.isinf(effort)] = np.nan
        if counts is not None:
            instants, count, first = counts
            fraction = count / max(instants, 1)
        elif len(t):
            fraction = over.mean(axis=0)
            first = np.where(over.any(axis=0), t[np.argmax(over, axis=0)], np.nan)
    v_peak, v_first = nan.copy(), nan.copy()
    if velocity is not None and len(t):
        fast = np.abs(dq) > velocity
        v_peak = np.max(np.abs(dq), axis=0) / velocity
        v_peak[np.isinf(velocity)] = np.nan
        v_first = np.where(fast.any(axis=0), t[np.argmax(fast, axis=0)], np.nan)
    return SaturationRecord(
        joints=list(joints),
        effort_limit=_listed(effort),
        fraction=[float(x) for x in fraction],
        first_time=_listed(first) or [],
        peak=_listed(peak) or [],
        velocity_limit=_listed(velocity),
        velocity_peak=_listed(v_peak) or [],
        velocity_first_time=_listed(v_first) or [],
        counted_over="control instants" if counts is not None else "samples",
        on_saturation=on_saturation,
    )


def saturation_of(run: Any) -> SaturationRecord | None:
    """The saturation record a result (or anything with ``stats``) holds, or
    ``None`` (a run of a robot without limits, or saved before records)."""
    data = getattr(run, "stats", {}).get("saturation")
    return None if not isinstance(data, Mapping) else SaturationRecord.from_dict(data)


def saturation_cell(run: Any) -> str:
    """The tables' ``saturated`` cell of a run (:meth:`SaturationRecord.cell`;
    ``""`` without a record)."""
    record = saturation_of(run)
    return "" if record is None else record.cell()
