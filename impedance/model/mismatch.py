"""Model mismatch: a second robot model whose inertial parameters differ.

The plant's model is never edited: :func:`perturbed_model` copies the
Pinocchio model, changes the copy's link inertias, and wraps it in a new
:class:`~impedance.model.robot.RobotModel`. Use it for the controller's belief
(scaled masses and inertias) or for the plant (an unmodelled tip payload).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .._validate import as_number, check_magnitude
from ..bounds import MAX_SCALE, MIN_SCALE
from ..errors import InvalidInputError
from .robot import RobotModel

__all__ = ["perturbed_model"]


def perturbed_model(
    model: RobotModel,
    *,
    mass_scale: float = 1.0,
    inertia_scale: float = 1.0,
    payload: float = 0.0,
) -> RobotModel:
    """A copy of ``model`` with every link's mass multiplied by ``mass_scale``,
    its rotational inertia about its centre of mass by ``inertia_scale``
    (centres of mass unchanged), and a point mass ``payload`` [kg] added at the
    end-effector frame's origin. The identity perturbation returns an equal
    model (tested). The copy keeps ``model``'s :attr:`~RobotModel.spec`: its
    kinematics and geometry are the same robot's."""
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
