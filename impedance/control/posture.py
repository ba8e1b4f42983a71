"""The posture task of a redundant arm: the torque ``τ₀`` the null space carries.

With m < n task rows the task leaves ``n - m`` directions of joint motion free
(the null space of ``J``). The torque map (:mod:`impedance.control.operational`)
adds ``Nᵀ τ₀``, which changes no task acceleration; :class:`PostureTask`
makes ``τ₀`` a joint-space PD toward a rest posture ``q_rest`` (the robot's
SRDF ``default`` where it has one)::

    x₀ = K_p (q_rest - q) - K_d q̇                          [N m] or [rad/s^2]
    τ₀ =   x₀ + (C q̇ + G)        joint-space PD, compensated (the default;
                                  K_p [N m/rad], K_d [N m s/rad])
    τ₀ = M x₀ + (C q̇ + G)        inertia-weighted (K_p [1/s^2], K_d [1/s])

and without ``compensate`` the ``C q̇ + G`` term is left out.

Why the compensation (not in the notes' formula, docs/paper-reading.md): the
torque map compensates gravity and Coriolis only through ``μ + p``, i.e. in
the task directions. With ``τ₀ = M x₀`` alone the joint acceleration is
``q̈ = J̄ (u₀ - J̇ q̇) + N (x₀ - M⁻¹ h)``: the null space falls under gravity
and the posture sags until the PD balances ``N M⁻¹ G``. With ``h`` added the
null space follows the PD alone: ``q̈ = J̄ (u₀ - J̇ q̇) + N M⁻¹ x₀``, or, inertia-
weighted, ``q̈ = J̄ (u₀ - J̇ q̇) + N x₀`` (then ``τ = M q̈* + h``: the dynamically
consistent inverse dynamics), whose gains are rates: ``K_p = ω²``, ``K_d = 2 ζ ω``.

Where the posture settles: at ``N M⁻¹ (q_rest - q) = 0``, i.e. ``q_rest - q``
in the range of ``Jᵀ``, the posture nearest ``q_rest`` in joint angles on the
task's self-motion manifold (joint-space PD); or at ``N (q_rest - q) = 0``,
nearest in the inertia metric (inertia-weighted). The inertia metric makes
self-motions of little inertia cheap: on the Panda's pose task (one null-space
dimension, mostly joints 1 and 3 counter-rotating) its resting posture swings
by 1.9 rad in joint 1 over one lap of ``sims/panda_plane.toml``, against
0.10 rad for the joint-space PD. Hence the default. The initial state's inverse
kinematics starts the arm at the resting posture of the weighting chosen.

A square task (m = n) has no null space (``N = 0``): its posture task is not
applied by the torque map; its rest posture is still where the initial state's
inverse kinematics starts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_vector, readonly
from ..errors import GainsError, InvalidInputError
from ..model.robot import RobotModel

__all__ = ["DEFAULT_POSTURE_DAMPING", "DEFAULT_POSTURE_STIFFNESS", "PostureTask"]

DEFAULT_POSTURE_STIFFNESS = 10.0
"""``K_p`` [N m/rad] when none is given (joint-space PD)."""
DEFAULT_POSTURE_DAMPING = 5.0
"""``K_d`` [N m s/rad] when none is given (joint-space PD)."""


@dataclass(frozen=True, eq=False)
class PostureTask:
    """Joint-space PD toward ``rest`` (module docstring); build with :meth:`create`."""

    rest: np.ndarray
    """``q_rest`` [rad], (n,), within the joint limits."""
    stiffness: np.ndarray
    """``K_p`` per joint, (n,): [N m/rad], or [1/s^2] inertia-weighted."""
    damping: np.ndarray
    """``K_d`` per joint, (n,): [N m s/rad], or [1/s] inertia-weighted."""
    inertia_weighted: bool = False
    """``τ₀ = x₀`` (False) or ``τ₀ = M x₀`` (True), plus the compensation."""
    compensate: bool = True
    """Add ``C q̇ + G`` to ``τ₀`` (the null space then follows the PD exactly)."""

    @classmethod
    def create(
        cls,
        model: RobotModel,
        rest: Any = None,
        stiffness: Any = DEFAULT_POSTURE_STIFFNESS,
        damping: Any = DEFAULT_POSTURE_DAMPING,
        *,
        inertia_weighted: bool = False,
        compensate: bool = True,
    ) -> PostureTask:
        """The posture task of ``model``: ``rest`` [rad] defaults to the model's
        :attr:`~impedance.model.robot.RobotModel.reference_posture` and must have
        n entries within the joint limits; gains are scalars or one per joint,
        ``>= 0``. Raises :class:`InvalidInputError` (:class:`GainsError` for the
        gains) naming the argument."""
        if not isinstance(model, RobotModel):
            raise InvalidInputError(f"model must be a RobotModel, got {type(model).__name__}")
        n = model.nq
        if rest is None:
            q_rest = model.reference_posture.copy()
        else:
            try:
                q_rest = as_vector(rest, n, "rest [rad]")
            except InvalidInputError as exc:
                raise InvalidInputError(
                    f"posture rest: {model.name} has n = {n} joints ({', '.join(model.joint_names)}"
                    f"): give {n} joint positions [rad] ({exc})"
                ) from None
            model.check_limits(q_rest, "posture rest [rad]")
        for flag, name in ((inertia_weighted, "inertia_weighted"), (compensate, "compensate")):
            if not isinstance(flag, bool):
                raise InvalidInputError(f"posture {name}: expected true or false, got {flag!r}")
        units = ("[1/s^2]", "[1/s]") if inertia_weighted else ("[N m/rad]", "[N m s/rad]")
        gains = []
        for value, name, unit in zip(
            (stiffness, damping), ("stiffness", "damping"), units, strict=True
        ):
            gain = as_vector(
                np.broadcast_to(value, (n,)) if np.ndim(value) == 0 else value,
                n,
                f"posture {name} {unit}",
                error=GainsError,
            )
            if np.any(gain < 0.0):
                raise GainsError(f"posture {name} {unit}: must be >= 0, got {gain.tolist()}")
            gains.append(readonly(gain))
        return cls(readonly(q_rest), gains[0], gains[1], inertia_weighted, compensate)

    def torque(
        self, q: np.ndarray, dq: np.ndarray, M: np.ndarray | None, h: np.ndarray
    ) -> np.ndarray:
        """``τ₀`` [N m] at ``(q, dq)`` given ``M`` (``None`` when not inertia-weighted)
        and ``h = C q̇ + G``. No validation (hot path)."""
        x0 = self.stiffness * (self.rest - q) - self.damping * dq
        tau0 = M @ x0 if self.inertia_weighted else x0
        return tau0 + h if self.compensate else tau0

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly parameters (stored with results)."""
        return {
            "rest": self.rest.tolist(),
            "stiffness": self.stiffness.tolist(),
            "damping": self.damping.tolist(),
            "inertia_weighted": self.inertia_weighted,
            "compensate": self.compensate,
        }
