"""Model mismatch: a second robot model whose inertial parameters differ.

The plant's model is never edited: :func:`perturbed_model` copies the
Pinocchio model, changes the copy's link inertias, and wraps it in a new
:class:`~impedance.model.robot.RobotModel`. Use it for the controller's belief
(scaled masses and inertias) or for the plant (an unmodelled tip payload).

:class:`Mismatch` is the scenario's ``[mismatch]`` table: its fields are the
table's keys (:func:`~impedance._params.param`: default, check, meaning and
unit written once, the scenario schema made from them), and it makes both
models (:meth:`Mismatch.plant_model`, :meth:`Mismatch.controller_model`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._params import Number, check_fields, param
from .._validate import as_number, check_magnitude
from ..bounds import MAX_SCALE, MIN_SCALE
from ..errors import InvalidInputError
from .robot import RobotModel

__all__ = ["Mismatch", "perturbed_model"]


@dataclass(frozen=True)
class Mismatch:
    """The ``[mismatch]`` table: the controller's model scales the plant's link
    masses and inertias, the plant carries a payload the controller does not
    know. The default is no mismatch."""

    mass_scale: float = param(
        1.0,
        Number(MIN_SCALE, MAX_SCALE),
        "controller's link masses / plant's",
        key="mismatch.mass_scale",
    )
    inertia_scale: float = param(
        1.0,
        Number(MIN_SCALE, MAX_SCALE),
        "controller's inertias / plant's",
        key="mismatch.inertia_scale",
    )
    payload: float = param(
        0.0,
        Number(0.0, MAX_SCALE),
        "unmodelled tip payload on the plant",
        unit="[kg]",
        key="mismatch.payload",
    )

    def __post_init__(self) -> None:
        check_fields(self)

    def plant_model(self, nominal: RobotModel) -> RobotModel:
        """The simulated robot: ``nominal`` with the :attr:`payload` at its tip."""
        return perturbed_model(nominal, payload=self.payload)

    def controller_model(self, nominal: RobotModel) -> RobotModel:
        """The controller's robot: ``nominal`` with its link masses and inertias
        scaled (no payload)."""
        return perturbed_model(
            nominal, mass_scale=self.mass_scale, inertia_scale=self.inertia_scale
        )


def perturbed_model(
    model: RobotModel,
    *,
    mass_scale: float = Mismatch.mass_scale,
    inertia_scale: float = Mismatch.inertia_scale,
    payload: float = Mismatch.payload,
) -> RobotModel:
    """A copy of ``model`` with every link's mass multiplied by ``mass_scale``,
    its rotational inertia about its centre of mass by ``inertia_scale``
    (centres of mass unchanged), and a point mass ``payload`` [kg] added at the
    end-effector frame's origin; the defaults, :class:`Mismatch`'s, perturb
    nothing. The identity perturbation returns an equal model (tested). The
    copy keeps ``model``'s :attr:`~RobotModel.spec`: its kinematics and
    geometry are the same robot's."""
    mass_scale = as_number(mass_scale, "mass_scale", low=0.0, strict_low=True)
    inertia_scale = as_number(inertia_scale, "inertia_scale", low=0.0, strict_low=True)
    payload = as_number(payload, "payload", low=0.0, unit="[kg]")
    for name, scale in (("mass_scale", mass_scale), ("inertia_scale", inertia_scale)):
        if not MIN_SCALE <= scale <= MAX_SCALE:
            raise InvalidInputError(
                f"{name}: must be within [{MIN_SCALE:g}, {MAX_SCALE:g}] "
                f"(impedance.bounds.MIN_SCALE, MAX_SCALE), got {scale:g}"
            )
    check_magnitude(payload, "payload [kg]", bound=MAX_SCALE, bound_name="MAX_SCALE")
    pm = pin.Model(model.pin_model)
    for i in range(1, pm.njoints):
        inertia = pm.inertias[i]
        pm.inertias[i] = pin.Inertia(
            inertia.mass * mass_scale, inertia.lever.copy(), inertia.inertia * inertia_scale
        )
    if payload > 0.0:
        frame = pm.frames[pm.getFrameId(model.frame)]
        point = pin.Inertia(payload, frame.placement.translation.copy(), np.zeros((3, 3)))
        pm.inertias[frame.parentJoint] = pm.inertias[frame.parentJoint] + point
    identity = mass_scale == 1.0 and inertia_scale == 1.0 and payload == 0.0
    label = f"mass x{mass_scale:g}, inertia x{inertia_scale:g}, payload {payload:g} kg"
    spec = model.spec
    return RobotModel(
        pm,
        model.frame,
        model.task_axes,
        model.gravity,
        max_condition=model.max_condition,
        name=model.name if identity else f"{model.name} ({label})",
        source=(spec.source, spec.name, spec.locked_joints),
        task=model.task.kind,
        reference_posture=model.reference_posture,
    )
