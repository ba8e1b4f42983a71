"""A surface of any convex shape that only pushes: the plane's laws on coal geometry.

The same contact as :class:`~impedance.environment.plane.UnilateralPlane`,
with the plane's signed distance replaced by the tool's signed distance to a
placed shape (:class:`~impedance.environment.geometry.surface.SurfaceGeometry`:
a sphere, cylinder, box, capsule, convex mesh or half-space, the tool a ball
of radius ``r`` at the task frame). At the tip position ``r`` [m] (3,) and
velocity ``ṙ`` [m/s], with ``(g, x, n)`` the gap, the nearest surface point
and the outward normal there::

    δ = -g,  δ̇ = -nᵀ ṙ            penetration and its rate (∂g/∂r = nᵀ; the surface is fixed)
    f_n = law(δ, δ̇) >= 0           (normal_law: Kelvin–Voigt or Hunt–Crossley)
    v_t = (I - n nᵀ) ṙ              slip velocity in the tangent plane at x
    f = f_n n + f_t(f_n, v_t)      (friction: regularised Coulomb)

For a half-space placed at the plane's point with its normal this is the
plane's force to round-off (tested). The task must have three translation
axes (``x, y, z``): the shapes are solids in space.

As for the plane, :meth:`UnilateralSurface.gap` is the signed contact
function whose zeros the simulator locates as events, and ``touching``
selects the smooth branch integrated between them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from .friction import RegularisedCoulomb, check_surface_laws
from .geometry.surface import SurfaceGeometry, SurfacePoint
from .normal_law import NormalLaw

__all__ = ["UnilateralSurface"]


@dataclass(frozen=True, eq=False)
class UnilateralSurface:
    """``geometry`` (a :class:`SurfaceGeometry`: shape, placement, tool radius)
    with the normal law ``law`` and optional ``friction`` (``None``:
    frictionless); see the module docstring for the equations."""

    geometry: SurfaceGeometry
    law: NormalLaw
    friction: RegularisedCoulomb | None = None

    unilateral = True
    """The force switches where :meth:`gap` crosses zero (the simulator's events)."""

    def __post_init__(self) -> None:
        if not isinstance(self.geometry, SurfaceGeometry):
            raise InvalidInputError(
                f"environment.shape: expected a SurfaceGeometry, got {type(self.geometry).__name__}"
            )
        check_surface_laws(self.law, self.friction, NormalLaw)

    @property
    def dim(self) -> int:
        return 3

    def contact_point(self, r: np.ndarray) -> SurfacePoint:
        """The gap [m], nearest surface point [m] and outward normal at the tip
        position ``r`` [m] (3,) (what a contact record holds)."""
        return self.geometry._query(np.asarray(r, dtype=float))

    def force(self, t: Any, r: np.ndarray, dr: np.ndarray, touching: Any = None) -> np.ndarray:
        """The force on the tip [N] at tip position(s) ``r`` [m] and velocity(ies)
        ``dr`` [m/s] (``t`` [s] unused: the surface is fixed). ``touching`` as for
        :meth:`UnilateralPlane.force <impedance.environment.plane.UnilateralPlane.force>`:
        ``None`` the clamped law, ``True``/``False`` (or an array of them) the
        smooth branch of that contact state."""
        r = np.asarray(r, dtype=float)
        dr = np.asarray(dr, dtype=float)
        if r.ndim == 1:
            return self._force_one(r, dr, touching)
        states = np.broadcast_to(np.asarray(touching, dtype=object), r.shape[:-1])
        return np.array(
            [
                self._force_one(ri, dri, None if touching is None else states[i])
                for i, (ri, dri) in enumerate(zip(r, dr, strict=True))
            ]
        ).reshape(r.shape)

    def _force_one(self, r: np.ndarray, dr: np.ndarray, touching: Any) -> np.ndarray:
        """The force at one tip position and velocity, in Python floats (the hot
        path: NumPy's overhead on 3-vectors would be most of the cost)."""
        gap, (nx, ny, nz) = self.geometry._gap_normal(*r.tolist())
        vx, vy, vz = dr.tolist()
        rate = -(vx * nx + vy * ny + vz * nz)
        if touching is None:
            f_n = self.law.force(-gap, rate)
        else:
            f_n = self.law.branch(-gap, rate) if touching else 0.0
        if not (math.isfinite(f_n) and math.isfinite(rate)):  # the simulator stops on it
            return np.full(3, math.nan)
        friction = self.friction
        if friction is None or friction.mu == 0.0 or f_n == 0.0:
            return np.array((f_n * nx, f_n * ny, f_n * nz))
        sx, sy, sz = vx + rate * nx, vy + rate * ny, vz + rate * nz  # (I - n nᵀ) ṙ
        eps = friction.speed
        k = friction.mu * f_n / math.sqrt(sx * sx + sy * sy + sz * sz + eps * eps)
        return np.array((f_n * nx - k * sx, f_n * ny - k * sy, f_n * nz - k * sz))

    def gap(self, t: Any, r: np.ndarray, dr: np.ndarray) -> Any:
        """The signed contact function [m]: negative exactly where the surface
        pushes; without damping the gap ``g``. Its zeros are the simulator's events."""
        r = np.asarray(r, dtype=float)
        dr = np.asarray(dr, dtype=float)
        if r.ndim == 1:
            g, (nx, ny, nz) = self.geometry._gap_normal(*r.tolist())
            vx, vy, vz = dr.tolist()
            return -self.law.contact(-g, -(vx * nx + vy * ny + vz * nz))
        return np.array([self.gap(t, ri, dri) for ri, dri in zip(r, dr, strict=True)])

    def penetration(self, t: Any, r: np.ndarray) -> Any:
        """``δ = max(0, -g)`` [m] at tip position(s) ``r``."""
        r = np.asarray(r, dtype=float)
        if r.ndim == 1:
            return max(0.0, -self.geometry._gap_normal(*r.tolist())[0])
        return np.array([max(0.0, -self.geometry._gap_normal(*ri.tolist())[0]) for ri in r])

    def rest_position(self, t: Any) -> np.ndarray:
        """The shape frame's origin [m] at time(s) ``t`` (what results record as
        ``r_e``: the surface does not move)."""
        origin = self.geometry.placement.position
        return np.broadcast_to(origin, (*np.shape(t), 3)).copy()

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "surface", "shape", "pose", "tool_radius", "law", "friction"}``."""
        return {
            "kind": "surface",
            **self.geometry.as_dict(),
            "law": self.law.as_dict(),
            "friction": None if self.friction is None else self.friction.as_dict(),
        }
