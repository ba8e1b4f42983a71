"""A circle (or a helix) in space, with an approach before it and a leave after it.

The trajectory kind ``circle`` (3-D) has four phases, at the strictly
increasing ``times = [t₀, t₁, t₂, t₃]`` [s], and two rest points
``points = [p_from, p_to]`` [m]::

    t < t₀         at rest at p_from
    [t₀, t₁]       approach: the rest-to-rest septic move from p_from to P(0)
    [t₁, t₂]       circling: P(φ(t)), φ from 0 to Φ = 2π laps
    [t₂, t₃]       leave: the septic move from P(Φ) to p_to
    t > t₃         at rest at p_to

    P(φ) = c + ρ (cos φ u + sin φ v) + h φ a

with the ``centre`` ``c`` [m], ``radius`` ``ρ`` [m], ``axis`` ``a`` (the
plane's unit normal; the sense of rotation is right-handed about it),
``u`` the unit projection of ``start_direction`` on the plane (``φ = 0``),
``v = a × u``, and the ``pitch`` ``h`` [m/rad] (0: a circle; otherwise a
helix that advances ``2π h`` along ``a`` per lap). The angle runs at the
constant rate ``Ω = Φ / (T - T_r)`` (``T = t₂ - t₁``) between a spin-up and a
spin-down of ``ramp`` ``T_r`` [s] each, whose rate is ``Ω s(τ / T_r)`` with
the septic ``s`` of :mod:`impedance.model.waypoints`; so the angle, like the
approach and the leave, starts and ends at rest with zero acceleration and
jerk, and the whole trajectory is C³ (LSODA keeps its order through the
phase changes). Spin-up angle ``Ω T_r / 2`` (``∫₀¹ s = 1/2``).

It is the nominal path of a tool that wipes a circle on a sphere (a circle
of latitude) or travels along and around a cylinder (a helix about its axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import as_number, as_vector, readonly
from ..bounds import MAX_ACCELERATION, MAX_SPEED
from ..errors import InvalidInputError
from .trajectory import TrajectoryPoint
from .waypoints import WaypointTrajectory

__all__ = ["CircleTrajectory"]


def _spin(x: Any) -> tuple[Any, Any, Any]:
    """``(S(x), s(x), s'(x))`` of the septic ``s`` and its integral ``S`` from 0."""
    S = x**5 * (7.0 + x * (-14.0 + x * (10.0 - 2.5 * x)))
    s = x**4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)))
    ds = 140.0 * x**3 * (1.0 - x) ** 3
    return S, s, ds


@dataclass(frozen=True, eq=False)
class CircleTrajectory:
    """Approach, circle (or helix), leave (module docstring). ``times`` [s] (4,)
    strictly increasing; ``points`` [m] (2, 3); ``centre`` [m] (3,); ``radius``
    [m] > 0; ``axis`` and ``start_direction`` nonzero 3-vectors, not parallel;
    ``laps`` > 0; ``ramp`` [s] > 0 with ``2 ramp <= t₂ - t₁``; ``pitch`` [m/rad]."""

    times: Any
    points: Any
    centre: Any
    radius: float
    axis: Any
    start_direction: Any
    laps: float
    ramp: float
    pitch: float = 0.0
    _frame: tuple[np.ndarray, np.ndarray, np.ndarray] = field(init=False, repr=False)
    _floats: tuple[tuple[float, ...], ...] = field(init=False, repr=False)
    _rate: float = field(init=False, repr=False)
    _span: tuple[float, float] = field(init=False, repr=False)
    _moves: tuple[WaypointTrajectory, WaypointTrajectory] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        times = as_vector(self.times, 4, "circle times [s]")
        if np.any(np.diff(times) <= 0.0):
            raise InvalidInputError(
                "circle times: [approach start, circling start, circling end, leave end] [s] "
                f"must be strictly increasing, got {times.tolist()}"
            )
        points = np.array(self.points, dtype=float) if _is_2x3(self.points) else None
        if points is None or not np.all(np.isfinite(points)):
            raise InvalidInputError(
                "circle points: [[x, y, z] approached from, [x, y, z] left to] [m], two finite "
                f"points, got {self.points!r}"
            )
        centre = as_vector(self.centre, 3, "circle centre [m]")
        radius = as_number(self.radius, "circle radius", low=0.0, strict_low=True, unit="[m]")
        axis = _unit(self.axis, "circle axis")
        start = as_vector(self.start_direction, 3, "circle start_direction")
        u = start - (start @ axis) * axis
        if not float(np.linalg.norm(u)) > 1e-9 * max(float(np.linalg.norm(start)), 1e-300):
            raise InvalidInputError(
                f"circle start_direction: {start.tolist()} is along the axis {axis.tolist()}; "
                "give a direction in the circle's plane (where the angle is 0)"
            )
        u = u / np.linalg.norm(u)
        laps = as_number(self.laps, "circle laps", low=0.0, strict_low=True)
        ramp = as_number(self.ramp, "circle ramp", low=0.0, strict_low=True, unit="[s]")
        pitch = as_number(self.pitch, "circle pitch", unit="[m/rad]")
        duration = float(times[2] - times[1])
        if 2.0 * ramp > duration:
            raise InvalidInputError(
                f"circle ramp: 2 ramp = {2 * ramp:g} s must fit in the circling time "
                f"times[2] - times[1] = {duration:g} s"
            )
        rate = 2.0 * math.pi * laps / (duration - ramp)
        _check_speed(rate, ramp, radius, pitch)
        for name, value in (
            ("times", times),
            ("points", points),
            ("centre", centre),
            ("axis", axis),
            ("start_direction", start),
        ):
            object.__setattr__(self, name, readonly(value))
        for name, number in (("radius", radius), ("laps", laps), ("ramp", ramp), ("pitch", pitch)):
            object.__setattr__(self, name, number)
        object.__setattr__(self, "_frame", (u, np.cross(axis, u), axis))
        object.__setattr__(
            self, "_floats", tuple(tuple(x.tolist()) for x in (*self._frame, centre))
        )
        object.__setattr__(self, "_rate", rate)
        object.__setattr__(self, "_span", (float(times[1]), float(times[2])))
        end = self._on_circle(2.0 * math.pi * laps, 0.0, 0.0).p
        begin = self._on_circle(0.0, 0.0, 0.0).p
        approach = WaypointTrajectory(times[:2], np.array([points[0], begin]))
        leave = WaypointTrajectory(times[2:], np.array([end, points[1]]))
        object.__setattr__(self, "_moves", (approach, leave))

    @property
    def dim(self) -> int:
        return 3

    @property
    def rate(self) -> float:
        """``Ω`` [rad/s]: the angular rate between the spin-up and the spin-down."""
        return self._rate

    def angle(self, t: Any) -> tuple[Any, Any, Any]:
        """``(φ [rad], φ̇ [rad/s], φ̈ [rad/s²])`` at ``t`` [s] (clamped to the circling)."""
        t1, t2 = float(self.times[1]), float(self.times[2])
        rate, ramp = self._rate, self.ramp
        tau = np.clip(np.asarray(t, dtype=float) - t1, 0.0, t2 - t1)
        up = np.minimum(tau, ramp) / ramp
        down = np.clip((tau - (t2 - t1 - ramp)) / ramp, 0.0, 1.0)
        S_up, s_up, ds_up = _spin(up)
        S_dn, s_dn, ds_dn = _spin(1.0 - down)
        cruise = np.clip(tau - ramp, 0.0, t2 - t1 - 2.0 * ramp)
        rising = tau < ramp
        falling = down > 0.0
        phi = rate * (ramp * S_up + cruise) + np.where(falling, rate * ramp * (0.5 - S_dn), 0.0)
        dphi = rate * np.where(rising, s_up, np.where(falling, s_dn, 1.0))
        ddphi = rate / ramp * np.where(rising, ds_up, np.where(falling, -ds_dn, 0.0))
        return phi, dphi, ddphi

    def _on_circle(self, phi: Any, dphi: Any, ddphi: Any) -> TrajectoryPoint:
        u, v, a = self._frame
        phi, dphi, ddphi = (np.asarray(x, dtype=float)[..., None] for x in (phi, dphi, ddphi))
        cos, sin = np.cos(phi), np.sin(phi)
        radial = cos * u + sin * v
        tangent = self.radius * (-sin * u + cos * v) + self.pitch * a
        p = self.centre + self.radius * radial + self.pitch * phi * a
        return TrajectoryPoint(
            p, dphi * tangent, ddphi * tangent - dphi * dphi * self.radius * radial
        )

    def evaluate(self, t: float | np.ndarray) -> TrajectoryPoint:
        t1, t2 = self._span
        approach, leave = self._moves
        if isinstance(t, float):  # the simulator's hot path: one phase
            if t <= t1:
                return approach.evaluate(t)
            if t >= t2:
                return leave.evaluate(t)
            return self._point(t)
        when = np.asarray(t, dtype=float)
        first, circling, last = (
            approach.evaluate(when),
            self._on_circle(*self.angle(when)),
            leave.evaluate(when),
        )
        before = (when <= t1)[..., None]
        after = (when >= t2)[..., None]
        return TrajectoryPoint(
            *(
                np.where(before, a, np.where(after, c, b))
                for a, b, c in zip(first, circling, last, strict=True)
            )
        )

    def _point(self, t: float) -> TrajectoryPoint:
        """The point at ``t`` [s] strictly inside the circling, in Python floats
        (the simulator's hot path; the same arithmetic as :meth:`angle`)."""
        t1, t2 = self._span
        rate, ramp = self._rate, self.ramp
        tau, duration = t - t1, t2 - t1
        if tau < ramp:
            x = tau / ramp
            S, s, ds = _spin(x)
            phi, dphi, ddphi = rate * ramp * S, rate * s, rate / ramp * ds
        elif tau > duration - ramp:
            x = (duration - tau) / ramp
            S, s, ds = _spin(x)
            phi = rate * (ramp * 0.5 + duration - 2.0 * ramp) + rate * ramp * (0.5 - S)
            dphi, ddphi = rate * s, -rate / ramp * ds
        else:
            phi, dphi, ddphi = rate * (ramp * 0.5 + tau - ramp), rate, 0.0
        (ux, uy, uz), (vx, vy, vz), (ax, ay, az), (cx, cy, cz) = self._floats
        radius, pitch = self.radius, self.pitch
        cos, sin = math.cos(phi), math.sin(phi)
        # :meth:`_on_circle`'s arithmetic, an axis at a time in floats (NumPy's
        # overhead on 3-vectors would be most of the cost): the same bits.
        rx, ry, rz = cos * ux + sin * vx, cos * uy + sin * vy, cos * uz + sin * vz
        tx = radius * (-sin * ux + cos * vx) + pitch * ax
        ty = radius * (-sin * uy + cos * vy) + pitch * ay
        tz = radius * (-sin * uz + cos * vz) + pitch * az
        lift, bend = pitch * phi, dphi * dphi * radius
        return TrajectoryPoint(
            np.array(
                (
                    cx + radius * rx + lift * ax,
                    cy + radius * ry + lift * ay,
                    cz + radius * rz + lift * az,
                )
            ),
            np.array((dphi * tx, dphi * ty, dphi * tz)),
            np.array((ddphi * tx - bend * rx, ddphi * ty - bend * ry, ddphi * tz - bend * rz)),
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            "kind": "circle",
            "times": self.times.tolist(),
            "points": self.points.tolist(),
            "centre": self.centre.tolist(),
            "radius": self.radius,
            "axis": self.axis.tolist(),
            "start_direction": self.start_direction.tolist(),
            "laps": self.laps,
            "ramp": self.ramp,
            "pitch": self.pitch,
        }


def _is_2x3(value: Any) -> bool:
    try:
        return np.shape(np.array(value, dtype=float)) == (2, 3)
    except (TypeError, ValueError):
        return False


def _unit(value: Any, name: str) -> np.ndarray:
    vector = as_vector(value, 3, name)
    length = float(np.linalg.norm(vector))
    if not (math.isfinite(length) and length > 0.0):
        raise InvalidInputError(f"{name}: must be a nonzero vector, got {vector.tolist()}")
    return vector / length


def _check_speed(rate: float, ramp: float, radius: float, pitch: float) -> None:
    """Refuse a circle whose speed ``Ω √(ρ² + h²)`` or acceleration (centripetal
    ``ρ Ω²`` and the spin-up's ``(35/16) Ω/T_r √(ρ² + h²)``, bounded by their sum)
    exceeds :data:`~impedance.bounds.MAX_SPEED` / :data:`~impedance.bounds.MAX_ACCELERATION`."""
    arm = math.hypot(radius, pitch)
    speed = rate * arm
    acceleration = radius * rate * rate + 2.1875 * rate / ramp * arm
    if speed > MAX_SPEED or acceleration > MAX_ACCELERATION:
        raise InvalidInputError(
            f"circle: {speed:.3g} m/s and up to {acceleration:.3g} m/s^2, beyond {MAX_SPEED:g} m/s "
            f"or {MAX_ACCELERATION:g} m/s^2 (impedance.bounds.MAX_SPEED, MAX_ACCELERATION): "
            "fewer laps, a longer circling time or ramp"
        )
