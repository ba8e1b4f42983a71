"""A robot's actuator limits: the effort and velocity limits its description declares.

A URDF gives every revolute joint an ``effort`` [N m] and a ``velocity``
[rad/s] limit; Pinocchio reads them into ``model.effortLimit`` and
``model.velocityLimit``. :class:`ActuatorLimits` holds them, read-only, with
``inf`` for a joint that declares none: a URDF's ``effort="0"`` (the ROS
convention for "not given"), or the largest float a model built in code
carries. :meth:`ActuatorLimits.of` returns ``None`` when no joint declares a
limit of that kind, so a robot without limits says so instead of pretending
to an infinite one.

The Panda's URDF declares ``[87 87 87 87 12 12 12]`` N m and ``[2.175 2.175
2.175 2.175 2.61 2.61 2.61]`` rad/s, the UR5's ``[150 150 150 28 28 28]`` N m
and ``[3.15 3.15 3.15 3.2 3.2 3.2]`` rad/s, the paper's arm 1000 N m and 1000
rad/s per joint (never reached: its runs' torques stay below 40 N m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._validate import readonly
from ..errors import ModelLoadError

__all__ = ["UNDECLARED_ABOVE", "ActuatorLimits"]

UNDECLARED_ABOVE = 1e300
"""A limit above this (Pinocchio's default for a joint without one, 1.8e308)
counts as not declared, as does 0."""


@dataclass(frozen=True, eq=False)
class ActuatorLimits:
    """Per-joint limits, read-only (n,): ``effort`` [N m] and ``velocity``
    [rad/s], each ``None`` when no joint declares one (``inf`` for a joint
    without one when others have theirs)."""

    effort: np.ndarray | None
    velocity: np.ndarray | None

    @classmethod
    def of(cls, model: pin.Model, robot: str) -> ActuatorLimits:
        """The limits ``model`` declares (copied). A negative or NaN limit raises
        :class:`ModelLoadError` naming ``robot`` and the joints."""
        names = tuple(model.names[1:])
        return cls(
            _declared(model.effortLimit, "effort", "N m", names, robot),
            _declared(model.velocityLimit, "velocity", "rad/s", names, robot),
        )

    def as_dict(self) -> dict[str, list[float | None] | None]:
        """JSON-friendly: ``None`` for a kind no joint declares, and ``None`` for
        a joint without one (JSON has no infinity)."""
        return {
            "effort": _listed(self.effort),
            "velocity": _listed(self.velocity),
        }


def _declared(
    values: np.ndarray, kind: str, unit: str, names: tuple[str, ...], robot: str
) -> np.ndarray | None:
    limits = np.array(values, dtype=float)
    bad = [names[i] for i in range(len(limits)) if not limits[i] >= 0.0]
    if bad:
        raise ModelLoadError(
            f"{robot}: joints {bad} have a negative or NaN {kind} limit [{unit}] in the model; "
            "fix the URDF's <limit> (0 means none)"
        )
    undeclared = (limits == 0.0) | (limits > UNDECLARED_ABOVE)
    if np.all(undeclared):
        return None
    limits[undeclared] = np.inf
    return readonly(limits)


def _listed(limits: np.ndarray | None) -> list[float | None] | None:
    if limits is None:
        return None
    return [float(x) if np.isfinite(x) else None for x in limits]
