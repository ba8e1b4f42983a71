"""A surface that only pushes: a plane with a unilateral normal law and friction.

The plane passes through ``p₀(t)`` (a trajectory: it may translate, like the
paper's rest point) with the constant outward unit normal ``n`` (out of the
material, towards free space). With the tip at ``r`` [m] moving at ``ṙ``
[m/s]::

    g = nᵀ (r - p₀(t))          signed distance to the plane [m]
    δ = -g,  δ̇ = -nᵀ (ṙ - ṗ₀(t))  penetration and its rate
    f_n = law(δ, δ̇) >= 0          (normal_law: Kelvin–Voigt or Hunt–Crossley)
    v_t = (I - n nᵀ)(ṙ - ṗ₀(t))   slip velocity along the surface
    f = f_n n + f_t(f_n, v_t)     (friction: regularised Coulomb)

``f`` is the force the surface exerts on the tip, world axes, of the task's
dimension (a line in the plane for the 2-D paper arm, a plane for a 3-D
task). The controller measures ``f`` and knows none of these parameters.

For the simulator the contact offers a signed :meth:`UnilateralPlane.gap`
whose sign is the contact state (negative: the surface pushes) and whose
zeros are the only points where ``f`` is not smooth: they are located as
events, and between two events the force is integrated on one smooth
branch (``touching``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import as_vector, readonly
from ..bounds import safe_norm
from ..errors import InvalidInputError
from ..model.trajectory import CosineTrajectory, Trajectory
from .contact import describe_trajectory
from .friction import RegularisedCoulomb, check_surface_laws
from .normal_law import NormalLaw

__all__ = ["UnilateralPlane", "constant_normal"]

_NORMAL_SAMPLES = np.linspace(0.0, 100.0, 257)
"""Times [s] at which a normal given as a trajectory is checked to be constant."""


def constant_normal(normal: Any, dim: int) -> np.ndarray:
    """``normal`` (a vector, or a trajectory that must not change) as a unit
    vector of length ``dim``. Raises :class:`InvalidInputError` naming
    ``environment.normal`` for a zero length or a normal that moves: a moving
    plane translates with its point, it does not turn."""
    key = "environment.normal"
    if isinstance(normal, Trajectory):
        if normal.dim != dim:
            raise InvalidInputError(f"{key}: dimension {normal.dim}, the task has {dim}")
        if isinstance(normal, CosineTrajectory):
            moving = np.any(normal.amplitude * normal.omega != 0.0)
            samples = normal.evaluate(0.0).p[None, :]
        else:
            points = normal.evaluate(_NORMAL_SAMPLES)
            samples = points.p
            moving = np.any(points.v != 0.0) or np.any(points.p != points.p[0])
        if moving:
            raise InvalidInputError(
                f"{key}: a moving plane translates with its point r_e(t) "
                "(environment.rest); its normal must be constant, got a normal that changes "
                "with time (give a fixed vector, or a trajectory with zero amplitude)"
            )
        normal = samples[0]
    n = as_vector(normal, dim, f"{key} (outward unit normal)")
    length = safe_norm(n)  # [1e308, 1e308] has a length; np.linalg.norm says inf
    if not length > 1e-12:
        raise InvalidInputError(
            f"{key}: the outward normal must be a nonzero vector, got {n.tolist()} (length "
            f"{length:g})"
        )
    return readonly(n / length)


@dataclass(frozen=True, eq=False)
class UnilateralPlane:
    """A plane through ``rest`` ``p₀(t)`` with outward normal ``normal``, normal
    law ``law`` (:class:`~impedance.environment.normal_law.KelvinVoigt` or
    :class:`~impedance.environment.normal_law.HuntCrossley`) and optional
    ``friction`` (:class:`~impedance.environment.friction.RegularisedCoulomb`;
    ``None``: frictionless). ``rest`` may be a fixed point (a vector). The
    normal is normalised here; see the module docstring for the equations."""

    rest: Trajectory
    normal: np.ndarray
    law: NormalLaw
    friction: RegularisedCoulomb | None = None
    _fixed: float | None = field(init=False, repr=False, default=None)
    """``nᵀ p₀`` [m] when the plane does not move (the hot path skips ``rest``)."""

    unilateral = True
    """The force switches where :meth:`gap` crosses zero (the simulator's events)."""

    def __post_init__(self) -> None:
        rest = self.rest
        if not isinstance(rest, Trajectory):
            point = np.atleast_1d(np.asarray(rest, dtype=float))
            rest = CosineTrajectory(offset=point, amplitude=np.zeros(point.shape))
            as_vector(point, rest.dim, "environment.rest (the plane's point) [m]")
        object.__setattr__(self, "rest", rest)
        object.__setattr__(self, "normal", constant_normal(self.normal, rest.dim))
        check_surface_laws(self.law, self.friction, NormalLaw)
        if isinstance(rest, CosineTrajectory) and not np.any(rest.amplitude * rest.omega):
            object.__setattr__(self, "_fixed", float(rest.evaluate(0.0).p @ self.normal))

    @property
    def dim(self) -> int:
        return self.rest.dim

    @property
    def fixed(self) -> bool:
        """The plane does not move: its point is a fixed vector or a cosine
        trajectory of zero amplitude or frequency (the normal is constant)."""
        return self._fixed is not None

    def _relative(self, t: Any, r: np.ndarray, dr: np.ndarray):
        """``(δ, δ̇, ṙ - ṗ₀)``: penetration [m], its rate [m/s], the relative velocity."""
        point = self.rest.evaluate(t)
        n = self.normal
        velocity = dr - point.v
        return (point.p - r) @ n, -(velocity @ n), velocity

    def force(self, t: Any, r: np.ndarray, dr: np.ndarray, touching: Any = None) -> np.ndarray:
        """The force on the tip [N] at time(s) ``t`` [s], tip position(s) ``r`` [m] and
        velocity(ies) ``dr`` [m/s]. ``touching`` ``None``: the physical, clamped law;
        ``True``/``False`` (or an array of them): the smooth branch of that contact
        state (the unclamped law, or zero), as the simulator integrates it between events."""
        if r.ndim == 1:
            return self._force_one(t, r, dr, touching)
        with np.errstate(all="ignore"):  # a non-finite force is the caller's to report
            return self._force_many(t, r, dr, touching)

    def _force_many(self, t: Any, r: np.ndarray, dr: np.ndarray, touching: Any) -> np.ndarray:
        delta, ddelta, velocity = self._relative(t, r, dr)
        if touching is None:
            f_n = self.law.force(delta, ddelta)
        else:
            f_n = np.where(touching, self.law.branch(delta, ddelta), 0.0)
        n = self.normal
        f = np.multiply.outer(f_n, n)
        if self.friction is not None and self.friction.mu > 0.0:
            slip = velocity + np.multiply.outer(ddelta, n)  # (I - n nᵀ)(ṙ - ṗ₀)
            f = f + self.friction.force(f_n, slip)
        return f

    def _force_one(self, t: float, r: np.ndarray, dr: np.ndarray, touching: Any) -> np.ndarray:
        """:meth:`force` at one instant, in float arithmetic (the simulator's hot path)."""
        n = self.normal
        if self._fixed is None:
            point = self.rest.evaluate(t)
            depth, velocity = float((point.p - r) @ n), dr - point.v
        else:
            depth, velocity = self._fixed - float(r @ n), dr
        rate = -float(velocity @ n)
        if touching is None:
            f_n = self.law.force(depth, rate)
        else:
            f_n = self.law.branch(depth, rate) if touching else 0.0
        if not (math.isfinite(f_n) and math.isfinite(rate)):  # the simulator stops on it
            return np.full(self.dim, math.nan)
        friction = self.friction
        if friction is None or friction.mu == 0.0 or f_n == 0.0:
            return f_n * n
        slip = velocity + rate * n
        speed = math.sqrt(float(slip @ slip) + friction.speed * friction.speed)
        return f_n * n - (friction.mu * f_n / speed) * slip

    def gap(self, t: Any, r: np.ndarray, dr: np.ndarray) -> Any:
        """The signed contact function [m]: negative exactly where the surface
        pushes, positive apart; without damping the distance ``g = nᵀ(r - p₀)``.
        Its zeros are the events of the simulator."""
        if r.ndim == 1 and self._fixed is not None:
            n = self.normal
            return -self.law.contact(self._fixed - float(r @ n), -float(dr @ n))
        delta, ddelta, _ = self._relative(t, r, dr)
        if r.ndim == 1:
            delta, ddelta = float(delta), float(ddelta)
        return -self.law.contact(delta, ddelta)

    def penetration(self, t: Any, r: np.ndarray) -> Any:
        """``δ = max(0, -nᵀ(r - p₀(t)))`` [m]."""
        return np.maximum((self.rest.evaluate(t).p - r) @ self.normal, 0.0)

    def rest_position(self, t: Any) -> np.ndarray:
        """The plane's point ``p₀(t)`` [m] (what results record as ``r_e``)."""
        return self.rest.evaluate(t).p

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "plane", "normal", "rest", "law", "friction"}`` (JSON-friendly)."""
        return {
            "kind": "plane",
            "normal": self.normal.tolist(),
            "rest": describe_trajectory(self.rest),
            "law": self.law.as_dict(),
            "friction": None if self.friction is None else self.friction.as_dict(),
        }
