"""A robot's joint position limits, and the check of a posture against them.

:class:`JointLimits` holds the lower and upper position limits [rad] of a
Pinocchio model's joints (the URDF's, read-only) and their names, refuses a
lower limit above the upper one, and names the joints a posture puts outside
(:meth:`~JointLimits.violations`), for
:meth:`RobotModel.limit_violations <impedance.model.robot.RobotModel.limit_violations>`
and :meth:`~impedance.model.robot.RobotModel.check_limits`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError, ModelLoadError

__all__ = ["JointLimits"]


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Position limits [rad] of n joints, read-only arrays (n,), and their names."""

    lower: np.ndarray
    upper: np.ndarray
    names: tuple[str, ...]

    @classmethod
    def of(cls, model: pin.Model, robot: str) -> JointLimits:
        """The limits of ``model``'s joints (all with ``nq == nv``, copied); a joint
        whose lower limit is above its upper one raises :class:`ModelLoadError`
        naming ``robot``."""
        lower = _readonly(model.lowerPositionLimit.copy())
        upper = _readonly(model.upperPositionLimit.copy())
        names = tuple(model.names[1:])
        bad_limits = [names[i] for i in range(model.nv) if not lower[i] <= upper[i]]
        if bad_limits:
            raise ModelLoadError(
                f"{robot}: joints {bad_limits} have a lower position limit above the upper one"
            )
        return cls(lower, upper, names)

    def violations(self, q: np.ndarray) -> list[str]:
        """The joints of ``q`` [rad] outside their limits, each as
        ``"name = value rad < lower limit ..."`` (or ``> upper limit ...``);
        empty when within."""
        q = np.asarray(q, dtype=float)
        out = []
        for i in np.flatnonzero((q < self.lower) | (q > self.upper)):
            side = (
                f"< lower limit {self.lower[i]:.6g}"
                if q[i] < self.lower[i]
                else (f"> upper limit {self.upper[i]:.6g}")
            )
            out.append(f"{self.names[int(i)]} = {q[i]:.6g} rad {side}")
        return out

    def check(self, q: np.ndarray, name: str, robot: str) -> np.ndarray:
        """``q`` [rad] when within the limits, else :class:`InvalidInputError`
        naming ``robot``, the argument ``name`` and the joints outside them."""
        bad = self.violations(q)
        if bad:
            raise InvalidInputError(
                f"{robot}: {name} is outside the joint limits: {'; '.join(bad)}. "
                "Choose joint positions within the robot's limits "
                f"(lower {np.round(self.lower, 4).tolist()}, upper "
                f"{np.round(self.upper, 4).tolist()} rad)"
            )
        return q


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a
