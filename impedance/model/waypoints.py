"""A task-space trajectory through waypoints, at rest at each one.

Between consecutive waypoints ``(t_k, p_k)`` and ``(t_{k+1}, p_{k+1})`` the
point moves on the septic (minimum-snap) rest-to-rest profile::

    p(t) = p_k + (p_{k+1} - p_k) s(τ),   τ = (t - t_k) / (t_{k+1} - t_k),
    s(τ) = 35 τ⁴ - 84 τ⁵ + 70 τ⁶ - 20 τ⁷

which starts and ends with zero velocity, acceleration and jerk, so the
trajectory is three times continuously differentiable and at rest at every
waypoint (peak speed 35/16 of the mean). The closed loop's right-hand side
contains ``r̈_d``; with a continuous jerk it stays smooth enough that the
integrator keeps its order through the waypoints (a quintic's jerk steps
cost LSODA a fifth more evaluations on ``sims/approach_press_slide.toml``). Two equal
consecutive points hold still; before ``t_0`` and after the last time the
point rests at the first and the last waypoint. It describes motions that a
single cosine cannot: approach a surface, press, hold, slide, leave.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import check_magnitude, readonly
from ..bounds import MAX_ACCELERATION, MAX_SPEED, safe_norm
from ..errors import InvalidInputError
from .trajectory import TrajectoryPoint

__all__ = ["WaypointTrajectory"]


@dataclass(frozen=True, eq=False)
class WaypointTrajectory:
    """Rest-to-rest septic moves through ``points`` [m] (K, m) at
    ``times`` [s] (K,), strictly increasing (see the module docstring)."""

    times: np.ndarray
    points: np.ndarray
    _times_list: list[float] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        try:
            times = np.array(self.times, dtype=float)
            points = np.array(self.points, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(
                f"waypoints: times and points must be numbers ({exc})"
            ) from None
        if times.ndim != 1 or len(times) < 1:
            raise InvalidInputError(f"waypoints.times: expected a list of times [s], got {times!r}")
        if points.ndim != 2 or points.shape[0] != len(times) or points.shape[1] < 1:
            raise InvalidInputError(
                f"waypoints.points: expected one point per time, shape ({len(times)}, m), got "
                f"{points.shape}"
            )
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(points))):
            raise InvalidInputError("waypoints: times and points must be finite")
        if np.any(np.diff(times) <= 0.0):
            raise InvalidInputError(
                f"waypoints.times: must be strictly increasing, got {times.tolist()}"
            )
        _check_moves(times, points)
        object.__setattr__(self, "times", readonly(times))
        object.__setattr__(self, "points", readonly(points))
        object.__setattr__(self, "_times_list", times.tolist())

    @property
    def dim(self) -> int:
        return self.points.shape[1]

    def evaluate(self, t: float | np.ndarray) -> TrajectoryPoint:
        if isinstance(t, float):  # the simulator's hot path: scalar arithmetic
            times = self._times_list
            k = bisect.bisect_right(times, t) - 1
            if k < 0 or k >= len(times) - 1:
                p = self.points[0 if k < 0 else -1]
                zero = np.zeros(self.dim)
                return TrajectoryPoint(p.copy(), zero, zero.copy())
            duration = times[k + 1] - times[k]
            tau = (t - times[k]) / duration
            s = tau**4 * (35.0 + tau * (-84.0 + tau * (70.0 - 20.0 * tau)))
            ds = 140.0 * tau**3 * (1.0 - tau) ** 3 / duration
            dds = 420.0 * tau**2 * (1.0 - tau) ** 2 * (1.0 - 2.0 * tau) / (duration * duration)
            step = self.points[k + 1] - self.points[k]
            return TrajectoryPoint(self.points[k] + step * s, step * ds, step * dds)
        when = np.asarray(t, dtype=float)
        return self._segment(np.searchsorted(self.times, when, side="right") - 1, when)

    def _segment(self, k: Any, t: Any) -> TrajectoryPoint:
        """The point at ``t`` in segment ``k`` (``-1``: before the first waypoint)."""
        last = len(self.times) - 1
        k = np.clip(k, 0, max(last - 1, 0))
        start, end = self.points[k], self.points[np.minimum(k + 1, last)]
        t0 = self.times[k]
        duration = np.where(k < last, self.times[np.minimum(k + 1, last)] - t0, 1.0)
        tau = np.clip((t - t0) / duration, 0.0, 1.0)
        tau = np.asarray(tau)[..., None]
        duration = np.asarray(duration)[..., None]
        s = tau**4 * (35.0 + tau * (-84.0 + tau * (70.0 - 20.0 * tau)))
        ds = 140.0 * tau**3 * (1.0 - tau) ** 3
        dds = 420.0 * tau**2 * (1.0 - tau) ** 2 * (1.0 - 2.0 * tau)
        step = end - start
        return TrajectoryPoint(start + step * s, step * ds / duration, step * dds / duration**2)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": "waypoints", "times": self.times.tolist(), "points": self.points.tolist()}


PEAK_SPEED = 35.0 / 16.0
"""The septic profile's peak speed, in units of the mean speed ``|Δp| / T``."""
PEAK_ACCELERATION = 7.513
"""Its peak acceleration, in units of ``|Δp| / T²`` (``s''`` at ``τ = 0.2764``: 84√5/25)."""


def _check_moves(times: np.ndarray, points: np.ndarray) -> None:
    """Refuse a move whose peak speed or acceleration exceeds
    :data:`~impedance.bounds.MAX_SPEED` / :data:`~impedance.bounds.MAX_ACCELERATION`
    (a step between waypoints 1e-300 s apart), computed in Python floats (an
    overflowing quotient is ``inf``, and refused)."""
    check_magnitude(times, "waypoints.times [s]")
    check_magnitude(points, "waypoints.points [m]")
    t, p = times.tolist(), points.tolist()
    for k in range(len(t) - 1):
        duration = t[k + 1] - t[k]
        step = safe_norm(b - a for a, b in zip(p[k], p[k + 1], strict=True))
        speed = PEAK_SPEED * step / duration
        acceleration = PEAK_ACCELERATION * step / duration / duration
        if speed > MAX_SPEED or acceleration > MAX_ACCELERATION:
            raise InvalidInputError(
                f"waypoints: the move from t = {t[k]:g} s to {t[k + 1]:g} s peaks at "
                f"{speed:.3g} m/s and {acceleration:.3g} m/s^2, beyond {MAX_SPEED:g} m/s or "
                f"{MAX_ACCELERATION:g} m/s^2 (impedance.bounds.MAX_SPEED, MAX_ACCELERATION): "
                "give the move more time"
            )
