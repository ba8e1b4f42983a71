"""The rotational rows of a pose task: a fixed orientation impedance.

A pose task (:mod:`impedance.model.task`) has three angular rows after the
translation rows. The translation rows carry the task-space law (the paper's
adaptive law, or a baseline); the angular rows a fixed rotational spring and
damper toward a constant target orientation ``R_d``::

    u_ω = K_R e_R - D_R ω,      e_R = log3(R_d Rᵀ)   (world axes)

``ω = J_ω q̇`` [rad/s] is the frame's angular velocity (world axes), ``K_R``
[1/s^2] and ``D_R`` [1/s] are per-axis (diagonal, world axes) or full
symmetric positive definite matrices, ``e_R`` [rad] the SO(3) log error of
:func:`~impedance.model.orientation.orientation_error` (correct near pi, no
quaternion sign flip). With an exact model the angular rows obey
``ω̇ = u_ω``: for small errors ``ë_R + D_R ė_R + K_R e_R = 0``, e.g.
``K_R = ω_R²``, ``D_R = 2 ω_R`` for a critically damped rotation at ``ω_R``
[rad/s]. The target is constant (``ω_d = ω̇_d = 0``).

**Following a surface** (``follow``, a
:class:`~impedance.control.surface_following.SurfaceFollowing`; scenario key
``[orientation] follow_surface = true``): the target is then ``R_d(f, ṙ)``,
``R_d`` turned so that the tool axis points against the normal the measured
contact force gives, and ``R_d`` itself out of contact (``f = 0``); still
``ω_d = 0``. With ``normal_time_constant > 0`` the normal is low-passed
through three states of the controller (the task's, after the law's). The
controller still only measures ``f`` (and ``q, q̇``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_matrix, check_positive_definite, readonly
from ..errors import GainsError
from ..model.orientation import check_rotation, orientation_error, rpy_from_rotation
from .surface_following import SurfaceFollowing

__all__ = [
    "DEFAULT_FOLLOW_SURFACE",
    "DEFAULT_ORIENTATION_DAMPING",
    "DEFAULT_ORIENTATION_STIFFNESS",
    "OrientationImpedance",
]

DEFAULT_ORIENTATION_STIFFNESS = 100.0
"""``K_R`` [1/s^2] when none is given (``[orientation] stiffness``): ``ω_R² I`` at
``ω_R = 10`` rad/s."""
DEFAULT_ORIENTATION_DAMPING = 20.0
"""``D_R`` [1/s] when none is given (``[orientation] damping``): ``2 ω_R I``,
critically damped with :data:`DEFAULT_ORIENTATION_STIFFNESS`."""
DEFAULT_FOLLOW_SURFACE = False
"""``[orientation] follow_surface`` when not given: the constant target ``R_d``
(:attr:`OrientationImpedance.follow` ``None``)."""


@dataclass(frozen=True, eq=False)
class OrientationImpedance:
    """``u_ω = K_R log3(R_d Rᵀ) - D_R ω`` (module docstring)."""

    target: np.ndarray
    """``R_d``: the target rotation, frame axes in world axes, (3, 3)."""
    stiffness: Any = DEFAULT_ORIENTATION_STIFFNESS
    """``K_R`` [1/s^2]: a scalar, 3 per-axis values (world axes) or a 3 x 3 matrix."""
    damping: Any = DEFAULT_ORIENTATION_DAMPING
    """``D_R`` [1/s]: likewise."""
    follow: SurfaceFollowing | None = None
    """Follow the surface the measured force gives (``None``: the constant ``R_d``)."""

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "target", readonly(check_rotation(self.target, "orientation target"))
        )
        for name, unit in (("stiffness", "[1/s^2]"), ("damping", "[1/s]")):
            matrix = as_matrix(
                getattr(self, name), 3, f"orientation {name} {unit}", error=GainsError
            )
            check_positive_definite(matrix, f"orientation {name} {unit}", error=GainsError)
            object.__setattr__(self, name, readonly(matrix))
        if self.follow is not None and not isinstance(self.follow, SurfaceFollowing):
            raise GainsError(
                f"orientation follow: expected a SurfaceFollowing or None, got {self.follow!r}"
            )

    def acceleration(
        self,
        R: np.ndarray,
        omega: np.ndarray,
        f: np.ndarray | None = None,
        dr: np.ndarray | None = None,
        z: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(u_ω [rad/s^2], e_R [rad])`` at frame rotation ``R`` and angular
        velocity ``omega`` [rad/s]; with :attr:`follow`, toward the target at the
        measured force ``f`` [N] and tip velocity ``dr`` [m/s] (x, y, z), or at
        the normal filter's state ``z`` [N] when it has one. No validation (hot path)."""
        e_R = orientation_error(self.target_at(f, dr, z), R)
        return self.stiffness @ e_R - self.damping @ omega, e_R

    def target_at(
        self, f: np.ndarray | None, dr: np.ndarray | None, z: np.ndarray | None = None
    ) -> np.ndarray:
        """The target ``R_d`` (3, 3) at the measured force ``f`` [N] and tip
        velocity ``dr`` [m/s]: :attr:`target`, or the followed one (from the
        normal filter's state ``z`` [N] (3,) when given)."""
        if self.follow is None:
            return self.target
        if z is not None:
            return self.follow.filtered_target(self.target, z)
        if f is None or dr is None:
            return self.target
        return self.follow.target(self.target, f, dr)

    def targets(self, f: np.ndarray, dr: np.ndarray, z: np.ndarray | None = None) -> np.ndarray:
        """:meth:`target_at` at every sample of a run (``f``, ``dr``, ``z``: (N, 3)): (N, 3, 3)."""
        if self.follow is None:
            return np.broadcast_to(self.target, (len(f), 3, 3))
        return self.follow.targets(self.target, f, dr, z)

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly parameters (stored with results); ``target_rpy`` [rad] too."""
        return {
            "target": self.target.tolist(),
            "target_rpy": rpy_from_rotation(self.target).tolist(),
            "stiffness": self.stiffness.tolist(),
            "damping": self.damping.tolist(),
            **({} if self.follow is None else {"follow_surface": self.follow.as_dict()}),
        }
