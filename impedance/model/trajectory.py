"""Task-space trajectories with analytic first and second derivatives.

A trajectory maps time ``t`` [s] to a :class:`TrajectoryPoint` (position [m],
velocity [m/s], acceleration [m/s^2]). Every trajectory accepts a scalar time
(arrays of shape (m,)) or an array of N times (arrays of shape (N, m)), so the
simulator evaluates one point on its hot path and whole runs vectorised. The
paper's trajectories are in :mod:`impedance.model.paper`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

from .._validate import as_vector, readonly
from ..bounds import MAX_ACCELERATION, MAX_SPEED
from ..errors import InvalidInputError

__all__ = [
    "CallableTrajectory",
    "CosineTrajectory",
    "Trajectory",
    "TrajectoryPoint",
    "trajectory_position",
]


class TrajectoryPoint(NamedTuple):
    """Position [m], velocity [m/s] and acceleration [m/s^2]; (m,) or (N, m)."""

    p: np.ndarray
    """Position [m]."""
    v: np.ndarray
    """Velocity [m/s]."""
    a: np.ndarray
    """Acceleration [m/s^2]."""


@runtime_checkable
class Trajectory(Protocol):
    """Anything with a task dimension and an ``evaluate(t)``."""

    @property
    def dim(self) -> int: ...

    def evaluate(self, t: float | np.ndarray) -> TrajectoryPoint: ...


@dataclass(frozen=True, eq=False)
class CosineTrajectory:
    """``p(t) = offset + amplitude * cos(omega t + phase)``, per axis.

    ``offset``, ``amplitude`` [m] are length-m vectors; ``omega`` [rad/s] and
    ``phase`` [rad] scalars or length-m vectors. A zero amplitude gives a fixed
    point.
    """

    offset: np.ndarray
    amplitude: np.ndarray
    omega: Any = 0.0
    """[rad/s], a scalar or one per axis (stored as a vector)."""
    phase: Any = 0.0
    """[rad], a scalar or one per axis (stored as a vector)."""
    _rates: tuple[np.ndarray, np.ndarray] = field(init=False, repr=False)
    """``-amplitude omega`` and ``-amplitude omega^2``, the derivatives' factors."""
    _common_angle: tuple[bool, float, float] = field(init=False, repr=False)
    """``(True, omega, phase)`` when every axis shares them (the angle is then one
    float and a point costs four array operations), else ``(False, 0, 0)``."""

    def __post_init__(self) -> None:
        m = _length(self.offset) or 1
        for name in ("offset", "amplitude", "omega", "phase"):
            value = getattr(self, name)
            value = [value] * m if _length(value) == 0 else value  # a scalar: on every axis
            object.__setattr__(self, name, readonly(as_vector(value, m, f"trajectory {name}")))
        _check_rates(self.amplitude, self.omega)
        velocity = readonly(-self.amplitude * self.omega)
        object.__setattr__(self, "_rates", (velocity, readonly(velocity * self.omega)))
        common = bool(np.all(self.omega == self.omega[0]) and np.all(self.phase == self.phase[0]))
        angle = (float(self.omega[0]), float(self.phase[0])) if common else (0.0, 0.0)
        object.__setattr__(self, "_common_angle", (common, *angle))

    @property
    def dim(self) -> int:
        return self.offset.shape[0]

    def evaluate(self, t: float | np.ndarray) -> TrajectoryPoint:
        common, omega, phase = self._common_angle
        if isinstance(t, float) and common:  # the simulator's hot path
            angle = omega * t + phase
            cos, sin = math.cos(angle), math.sin(angle)
        else:  # per-axis angles; arrays of times give one row per time
            if not isinstance(t, float):
                t = np.asarray(t, dtype=float)[..., None]
            angle = self.omega * t + self.phase
            cos, sin = np.cos(angle), np.sin(angle)
        velocity, acceleration = self._rates
        return TrajectoryPoint(
            self.offset + self.amplitude * cos, velocity * sin, acceleration * cos
        )

    def position(self, t: float | np.ndarray) -> np.ndarray:
        """``evaluate(t).p`` alone [m] (a contact's rest point needs no derivative):
        the same numbers, a third of the work on the simulator's hot path."""
        common, omega, phase = self._common_angle
        if isinstance(t, float) and common:
            return self.offset + self.amplitude * math.cos(omega * t + phase)
        return self.evaluate(t).p

    def as_dict(self) -> dict:
        return {
            "kind": "cosine",
            "offset": self.offset.tolist(),
            "amplitude": self.amplitude.tolist(),
            "omega": self.omega.tolist(),
            "phase": self.phase.tolist(),
        }


def trajectory_position(trajectory: Trajectory, t: float | np.ndarray) -> np.ndarray:
    """``trajectory.evaluate(t).p`` [m], through the trajectory's ``position(t)``
    where it has one (:meth:`CosineTrajectory.position`)."""
    position = getattr(trajectory, "position", None)
    return position(t) if callable(position) else trajectory.evaluate(t).p


def _check_rates(amplitude: np.ndarray, omega: np.ndarray) -> None:
    """Refuse a peak speed ``|a omega|`` or acceleration ``|a| omega^2`` above
    :data:`~impedance.bounds.MAX_SPEED` / :data:`~impedance.bounds.MAX_ACCELERATION`
    (Python floats: a product that overflows is ``inf``, and refused)."""
    for axis, (a, w) in enumerate(zip(amplitude.tolist(), omega.tolist(), strict=True)):
        speed, acceleration = abs(a) * abs(w), abs(a) * w * w
        if speed > MAX_SPEED or acceleration > MAX_ACCELERATION:
            raise InvalidInputError(
                f"trajectory omega, amplitude: on axis {axis} the peak speed |amplitude omega| = "
                f"{speed:.3g} m/s and acceleration |amplitude| omega^2 = {acceleration:.3g} m/s^2 "
                f"must stay <= {MAX_SPEED:g} m/s and <= {MAX_ACCELERATION:g} m/s^2 "
                "(impedance.bounds.MAX_SPEED, MAX_ACCELERATION): lower omega or the amplitude"
            )


def _length(value: Any) -> int | None:
    """The length of a sequence, 0 for a scalar (anything without a shape), None
    when ``value`` has no shape (a ragged list): ``as_vector`` then says why."""
    try:
        shape = np.shape(value)
    except ValueError:
        return None
    return shape[0] if shape else 0


class CallableTrajectory:
    """A trajectory from user functions of time: position, velocity, acceleration.

    Each function takes a scalar ``t`` [s] and returns a length-``dim`` array.
    The derivatives must be supplied (no finite differences are taken); the
    constructor checks them against central differences at a few times and
    raises :class:`InvalidInputError` when they disagree, which catches a
    wrong sign or factor early. Array times are evaluated point by point.
    """

    def __init__(
        self,
        position: Callable[[float], np.ndarray],
        velocity: Callable[[float], np.ndarray],
        acceleration: Callable[[float], np.ndarray],
        *,
        dim: int | None = None,
        check_times: tuple[float, ...] = (0.0, 0.37, 1.3),
        name: str = "callable",
    ) -> None:
        self._functions = (position, velocity, acceleration)
        p0 = np.atleast_1d(np.asarray(position(0.0), dtype=float))
        self._dim = p0.shape[0] if dim is None else dim
        self.name = name
        self._check(check_times)

    @property
    def dim(self) -> int:
        return self._dim

    def _point(self, t: float) -> TrajectoryPoint:
        return TrajectoryPoint(
            *(
                as_vector(fn(t), self._dim, f"trajectory {self.name} {label}({t})")
                for fn, label in zip(self._functions, ("p", "v", "a"), strict=True)
            )
        )

    def evaluate(self, t: float | np.ndarray) -> TrajectoryPoint:
        t = np.asarray(t, dtype=float)
        if t.ndim == 0:
            return self._point(float(t))
        points = [self._point(float(ti)) for ti in t.ravel()]
        shape = (*t.shape, self._dim)
        return TrajectoryPoint(
            *(np.array(arrs).reshape(shape) for arrs in zip(*points, strict=True))
        )

    def _check(self, times: tuple[float, ...]) -> None:
        h = 1e-5  # central difference: truncation ~h^2 |p'''|, rounding ~1e-16/h
        for t in times:
            for k, label in ((0, "velocity"), (1, "acceleration")):
                fd = (self._point(t + h)[k] - self._point(t - h)[k]) / (2 * h)
                exact = self._point(t)[k + 1]
                scale = 1.0 + float(np.max(np.abs(exact)))
                if not np.allclose(fd, exact, rtol=0.0, atol=1e-5 * scale):
                    raise InvalidInputError(
                        f"trajectory {self.name}: the {label} function disagrees with the "
                        f"derivative of the {'position' if k == 0 else 'velocity'} at t={t} s: "
                        f"given {exact.tolist()}, finite difference {fd.tolist()}"
                    )
