"""A wrist force/torque sensor's convention, and the law's.

The law takes ``f``: the force **on the tip by the environment**, in **world
axes**, on the task's translation axes (eq. 1; docs/architecture.md,
"Frames"). A wrist F/T sensor (an ATI Mini45 on a Franka, a UR's built-in
one) reports a wrench in **its own frame**, and most report the force the
**tool exerts on the environment** (what the tool pushes with). The two
differ by a rotation and, for the second, a sign::

    f_world = s R R_s f_sensor,       s = -1 (the sensor measures the tool on the
                                            environment) or +1 (the environment on the tool)

with ``R`` the task frame's rotation (frame axes in world axes, from the
controller's kinematics at the measured ``q``) and ``R_s`` the sensor's
mounting: its axes in the task frame's axes. A rigid tool passes the same
force vector from the tip to the wrist; only the moment changes with the
point, and the law uses no moment, so a wrench's last three entries (the
torque) are dropped. The law then takes the world force's task axes (a
planar task's ``x, y``; its third component is carried by the arm's
structure, as a plane's normal load is for the paper's arm).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import all_finite, as_choice, as_matrix, as_vector, quote, readonly
from ..errors import InvalidInputError
from ..model.orientation import check_rotation

__all__ = ["CONVENTIONS", "ForceSensor", "as_force_sensor"]

CONVENTIONS = ("tool_on_environment", "environment_on_tool")
"""What a sensor reports: the force the tool exerts on the environment (most
wrist sensors, and ``s = -1``), or the force on the tool (``s = +1``)."""


@dataclass(frozen=True, eq=False)
class ForceSensor:
    """A wrist F/T sensor: its mounting ``rotation`` ``R_s`` (its axes in the
    task frame's axes, 3 x 3; default: aligned) and what it ``measures``
    (:data:`CONVENTIONS`). Give it to a controller (``force_sensor=``) and its
    :meth:`~impedance.control.controller.TaskSpaceController.step` takes the
    sensor's reading as ``measurement.f`` (3 forces, or a 6-entry wrench,
    force first, in the sensor frame)."""

    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    """``R_s``: the sensor frame's axes in the task frame's axes."""
    measures: str = "tool_on_environment"
    """One of :data:`CONVENTIONS`."""

    def __post_init__(self) -> None:
        rotation = check_rotation(self.rotation, "ForceSensor.rotation")
        object.__setattr__(self, "rotation", readonly(rotation))
        as_choice(self.measures, "ForceSensor.measures", CONVENTIONS)

    @property
    def sign(self) -> float:
        """``s`` of the module docstring."""
        return -1.0 if self.measures == "tool_on_environment" else 1.0

    def to_world(self, reading: np.ndarray, R: np.ndarray) -> np.ndarray:
        """The force on the tip by the environment [N], world axes (3,), from the
        sensor's ``reading`` (3 forces or a 6-entry wrench [N; N m], sensor frame)
        and the task frame's rotation ``R`` (3, 3)."""
        size = 6 if np.shape(reading) == (6,) else 3
        where = "ForceSensor.to_world: reading (3 forces or a 6-entry wrench)"
        reading = _vector(reading, size, where)
        R = _rotation(R, "ForceSensor.to_world: R")
        return self.sign * (R @ (self.rotation @ reading[:3]))

    def from_world(self, f_world: np.ndarray, R: np.ndarray) -> np.ndarray:
        """What the sensor reads [N], sensor frame (3,), for the force ``f_world``
        [N] on the tip by the environment in world axes (3,): the inverse of
        :meth:`to_world` (a simulated sensor, and the round trip's test)."""
        f_world = _vector(f_world, 3, "ForceSensor.from_world: f_world [N]")
        R = _rotation(R, "ForceSensor.from_world: R")
        return self.sign * (self.rotation.T @ (R.T @ f_world))

    def as_dict(self) -> dict[str, object]:
        return {"rotation": self.rotation.tolist(), "measures": self.measures}


def as_force_sensor(force_sensor: Any) -> ForceSensor | None:
    """``force_sensor`` checked as a controller's option: a :class:`ForceSensor` or ``None``."""
    if force_sensor is not None and not isinstance(force_sensor, ForceSensor):
        raise InvalidInputError(f"force_sensor must be a ForceSensor or None, got {force_sensor!r}")
    return force_sensor


def _rotation(R: Any, name: str) -> np.ndarray:
    """``R`` as a finite 3 x 3 float matrix (the task frame's rotation), or
    :class:`InvalidInputError` naming ``name``; a float64 3 x 3 array (the
    controller's kinematics, at every control step) is only checked finite."""
    if type(R) is np.ndarray and R.dtype == np.float64 and R.shape == (3, 3):
        if not all_finite(R.reshape(9)):
            raise InvalidInputError(f"{name}: must be finite, got {quote(R.tolist())}")
        return R
    try:
        matrix_like = not isinstance(R, bool) and np.ndim(R) == 2
    except ValueError:  # ragged
        matrix_like = False
    if not matrix_like:
        raise InvalidInputError(f"{name}: expected the task frame's 3 x 3 rotation, got {quote(R)}")
    return as_matrix(R, 3, name)


def _vector(value: Any, size: int, name: str) -> np.ndarray:
    """``value`` as a finite float vector of length ``size`` (:func:`as_vector`);
    a float64 array of that shape (every control step) is only checked finite."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (size,):
        if not all_finite(value):
            raise InvalidInputError(f"{name}: must be finite, got {quote(value.tolist())}")
        return value
    return as_vector(value, size, name)
