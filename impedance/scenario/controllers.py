"""The controllers a scenario can name, by ``controller.kind``: a registry.

Each :class:`ControllerEntry` says which scenario tables the controller reads
(only those are required when it is chosen) and builds it from the validated
scenario data and the controller's robot model. :func:`register` adds one;
the three of this package are registered below, and two ablations of the
adaptive law (docs/baselines.md): ``adaptive-frozen`` (no estimate adapts:
the law with the constant gains ``A_hat0, B_hat0, c_hat0``) and
``adaptive-c-only`` (only ``c_hat`` adapts, eq. 21). An ablation runs only
when named: :func:`controller_kinds` lists it unless asked not to,
``impedance compare``'s default leaves it out.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._params import scenario_arguments
from ..control.adaptive.controller import AdaptiveImpedanceController
from ..control.adaptive.free_space import OutOfContact
from ..control.adaptive.gains import ADAPTED_ESTIMATES, AdaptiveGains
from ..control.baselines.classical import ClassicalImpedanceController
from ..control.baselines.force_tracking import ForceTrackingImpedanceController
from ..control.controller import TaskSpaceController
from ..control.operational import SingularityDamping
from ..control.orientation import OrientationImpedance
from ..control.posture import PostureTask
from ..control.step import TorqueLimits
from ..control.surface_following import SurfaceFollowing
from ..errors import InvalidInputError, ScenarioError
from ..model.orientation import rotation_from_rpy
from ..model.robot import RobotModel

__all__ = [
    "CONTROLLERS",
    "ControllerEntry",
    "controller_kinds",
    "register",
    "task_options",
    "torque_limits",
]

Builder = Callable[[Mapping[str, Any], RobotModel], TaskSpaceController]


@dataclass(frozen=True)
class ControllerEntry:
    """How a scenario builds one kind of controller."""

    kind: str
    """The ``controller.kind`` value, e.g. ``"adaptive"``."""
    tables: tuple[str, ...]
    """The scenario tables it reads (dotted), whose required keys it needs."""
    build: Builder
    """``build(data, model)``: the controller from the validated scenario data."""
    description: str
    """One line for listings and messages."""
    ablation_of: str = ""
    """The kind this one is an ablation of (a part of its law switched off),
    or ``""``; an ablation is left out of ``impedance compare``'s default."""


CONTROLLERS: dict[str, ControllerEntry] = {}
"""Every registered controller, by kind, in registration order."""


def register(entry: ControllerEntry) -> ControllerEntry:
    """Add ``entry`` to :data:`CONTROLLERS` (its kind must be new)."""
    if not isinstance(entry, ControllerEntry):
        raise InvalidInputError(f"register: expected a ControllerEntry, got {entry!r}")
    if entry.kind in CONTROLLERS:
        raise InvalidInputError(f"a controller of kind {entry.kind!r} is already registered")
    CONTROLLERS[entry.kind] = entry
    return entry


def controller_kinds(ablations: bool = True) -> tuple[str, ...]:
    """The registered kinds, in registration order; ``ablations=False`` leaves
    out the ablations (:attr:`ControllerEntry.ablation_of`)."""
    return tuple(k for k, entry in CONTROLLERS.items() if ablations or not entry.ablation_of)


def task_options(data: Mapping[str, Any], model: RobotModel) -> dict[str, Any]:
    """The torque map's options every controller takes (``posture``,
    ``orientation``, ``damping``) from the tables ``[posture]``,
    ``[orientation]`` and ``[controller.singularity]``; :class:`ScenarioError`
    naming the key for a value that does not fit ``model``."""
    posture, orientation = data["posture"], data["orientation"]
    try:
        posture_task = PostureTask.create(
            model,
            rest=posture["rest"] or None,
            stiffness=posture["stiffness"],
            damping=posture["damping"],
            inertia_weighted=posture["inertia_weighted"],
            compensate=posture["compensate"],
        )
    except InvalidInputError as exc:
        raise ScenarioError(f"[posture]: {exc}") from None
    impedance = None
    rpy = orientation["target_rpy"]
    follow = surface_following(orientation, model, data.get("simulation"))
    if model.task.is_pose:
        if not rpy:
            raise ScenarioError(
                "orientation.target_rpy: robot.task = 'pose' needs the target orientation "
                "of the task frame as [roll, pitch, yaw] [rad] (world x, y, z axes)"
            )
        try:
            impedance = OrientationImpedance(
                rotation_from_rpy(rpy, "orientation.target_rpy [rad]"),
                orientation["stiffness"],
                orientation["damping"],
                follow,
            )
        except InvalidInputError as exc:
            raise ScenarioError(f"[orientation]: {exc}") from None
    elif rpy:
        raise ScenarioError(
            f"orientation.target_rpy is set but robot.task = 'position' ({model.task.describe()}): "
            "a position task has no orientation rows; set robot.task = 'pose' or remove it"
        )
    singularity = data["controller"]["singularity"]
    try:
        damping = SingularityDamping(**scenario_arguments(SingularityDamping, data))
    except InvalidInputError as exc:
        raise ScenarioError(f"[controller.singularity]: {exc}") from None
    return {
        "posture": posture_task,
        "orientation": impedance,
        "damping": damping,
        "limits": torque_limits(data, model),
        "max_condition": singularity["max_condition"],
    }


def surface_following(
    orientation: Mapping[str, Any], model: RobotModel, simulation: Mapping[str, Any] | None = None
) -> Any:
    """The ``[orientation]`` table's :class:`SurfaceFollowing` (``follow_surface =
    true``; a pose task with the axes x, y, z), else ``None``; :class:`ScenarioError`
    naming the key: also for a ``normal_time_constant`` on a position task, or
    shorter than ``simulation.control_period`` in sampled mode (``simulation``:
    the ``[simulation]`` table, when the caller has it)."""
    time_constant = orientation.get("normal_time_constant", 0.0)
    if time_constant and not model.task.is_pose:
        raise ScenarioError(
            f"orientation.normal_time_constant = {time_constant:g} s is set but robot.task = "
            f"'position' ({model.task.describe()}): it filters the normal a pose task's "
            "follow_surface turns the tool to; set robot.task = 'pose' or remove it"
        )
    if not orientation["follow_surface"]:
        return None
    if not model.task.is_pose or tuple(model.task.axes) != ("x", "y", "z"):
        raise ScenarioError(
            "orientation.follow_surface = true needs robot.task = 'pose' with task_axes x, y, z "
            f"(it turns the tool's orientation), got {model.task.describe()}; set robot.task = "
            "'pose' or follow_surface = false"
        )
    try:
        follow = SurfaceFollowing(
            **scenario_arguments(SurfaceFollowing, {"orientation": orientation})
        )
        if simulation is not None and simulation["mode"] == "sampled" and follow.filtered:
            follow.check_period(simulation["control_period"], "simulation.control_period")
    except InvalidInputError as exc:
        raise ScenarioError(f"[orientation]: {exc}") from None
    return follow


def torque_limits(data: Mapping[str, Any], model: RobotModel) -> TorqueLimits | None:
    """The ``[limits]`` table for ``model``'s joints (0: no limit); ``None``
    when neither limit is set."""
    limits = data.get("limits", {})
    values = []
    for key in ("controller_torque", "torque_rate"):
        value = np.asarray(limits.get(key, 0.0), dtype=float)
        values.append(None if not np.any(value > 0.0) else np.where(value > 0.0, value, np.inf))
    if all(value is None for value in values):
        return None
    try:
        return TorqueLimits(model.nq, *values)
    except InvalidInputError as exc:  # TorqueLimits names its torque limits.torque
        raise ScenarioError(
            str(exc).replace("limits.torque ", "limits.controller_torque ")
        ) from None


def _adaptive(
    data: Mapping[str, Any], model: RobotModel, adapting: tuple[str, ...] = ADAPTED_ESTIMATES
) -> TaskSpaceController:
    """The adaptive law of ``[gains]``, adapting the estimates ``adapting``
    (:attr:`AdaptiveGains.adapting`; the others held at their initial values)."""
    gains = AdaptiveGains.create(model.task_dim, **data["gains"], adapting=adapting)
    out_of_contact = OutOfContact(**scenario_arguments(OutOfContact, data))
    return AdaptiveImpedanceController(model, gains, out_of_contact, **task_options(data, model))


def _classical(data: Mapping[str, Any], model: RobotModel) -> TaskSpaceController:
    impedance = data["controller"]["impedance"]
    return ClassicalImpedanceController(
        model, **impedance, f_d=data["force"]["desired"], **task_options(data, model)
    )


def _force_tracking(data: Mapping[str, Any], model: RobotModel) -> TaskSpaceController:
    impedance, tracking = data["controller"]["impedance"], data["controller"]["force_tracking"]
    return ForceTrackingImpedanceController(
        model,
        **impedance,
        f_d=data["force"]["desired"],
        K_I=tracking["K_I"],
        normal=tracking["normal"],
        contact_force=tracking["contact_force"],
        **task_options(data, model),
    )


register(ControllerEntry("adaptive", ("gains",), _adaptive, "the paper's scheme (eqs. 8, 21-23)"))
register(
    ControllerEntry(
        "classical", ("controller.impedance",), _classical, "impedance control, eq. (4)"
    )
)
register(
    ControllerEntry(
        "force-tracking",
        ("controller.impedance", "controller.force_tracking"),
        _force_tracking,
        "impedance with an integral of the normal force error",
    )
)
register(
    ControllerEntry(
        "adaptive-frozen",
        ("gains",),
        functools.partial(_adaptive, adapting=()),
        "ablation: the adaptive law with A_hat, B_hat, c_hat held at their initial values",
        ablation_of="adaptive",
    )
)
register(
    ControllerEntry(
        "adaptive-c-only",
        ("gains",),
        functools.partial(_adaptive, adapting=("c_hat",)),
        "ablation: the adaptive law with only c_hat adapting (A_hat, B_hat held)",
        ablation_of="adaptive",
    )
)
