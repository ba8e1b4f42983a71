"""The controllers a scenario can name, by ``controller.kind``: a registry.

Each :class:`ControllerEntry` says which scenario tables the controller reads
(only those are required when it is chosen) and builds it from the validated
scenario data and the controller's robot model. :func:`register` adds one;
the three of this package are registered below.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..control.adaptive.controller import AdaptiveImpedanceController
from ..control.adaptive.free_space import OutOfContact
from ..control.adaptive.gains import AdaptiveGains
from ..control.baselines.classical import ClassicalImpedanceController
from ..control.baselines.force_tracking import ForceTrackingImpedanceController
from ..control.controller import TaskSpaceController
from ..errors import InvalidInputError
from ..model.robot import RobotModel

__all__ = ["CONTROLLERS", "ControllerEntry", "controller_kinds", "register"]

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


def controller_kinds() -> tuple[str, ...]:
    """The registered kinds, in registration order."""
    return tuple(CONTROLLERS)


def _adaptive(data: Mapping[str, Any], model: RobotModel) -> TaskSpaceController:
    gains = AdaptiveGains.create(model.task_dim, **data["gains"])
    option = data["controller"].get("adaptation", {})
    out_of_contact = OutOfContact(
        option.get("out_of_contact", "adapt"),
        option.get("force_threshold", 0.5),
        option.get("leakage", 1.0),
    )
    return AdaptiveImpedanceController(model, gains, out_of_contact)


def _classical(data: Mapping[str, Any], model: RobotModel) -> TaskSpaceController:
    impedance = data["controller"]["impedance"]
    return ClassicalImpedanceController(model, **impedance, f_d=data["force"]["desired"])


def _force_tracking(data: Mapping[str, Any], model: RobotModel) -> TaskSpaceController:
    impedance, tracking = data["controller"]["impedance"], data["controller"]["force_tracking"]
    return ForceTrackingImpedanceController(
        model,
        **impedance,
        f_d=data["force"]["desired"],
        K_I=tracking["K_I"],
        normal=tracking["normal"],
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
