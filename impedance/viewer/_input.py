"""What the viewer takes: a result (or its folder), the frame rate, the arrow
scale, and the robot the run was made on (from the result's typed
:class:`~impedance.model.spec.RobotSpec`, checked against the run)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from .._validate import as_number
from ..errors import InvalidInputError, ModelLoadError
from ..model.robot import RobotModel
from ..results.result import SimulationResult

__all__ = ["DEFAULT_FPS", "MAX_FPS", "check_force_scale", "check_fps", "load_result", "robot_of"]

DEFAULT_FPS = 30.0
"""Frame rate [1/s] of the playback when none is given."""
MAX_FPS = 1000.0
"""Largest accepted frame rate [1/s]."""


def load_result(result_or_dir: Any) -> SimulationResult:
    """``result_or_dir`` as a :class:`SimulationResult`: a result is returned as it
    is, a folder is read with :meth:`SimulationResult.load` (a path to the
    folder's ``result.npz`` or ``meta.json`` is taken as the folder).

    Raises :class:`InvalidInputError` for anything else, and
    :class:`~impedance.errors.OutputError` (from ``load``) for a folder that holds
    no result.
    """
    if isinstance(result_or_dir, SimulationResult):
        return result_or_dir
    if isinstance(result_or_dir, str | os.PathLike):
        path = Path(result_or_dir)
        if path.is_file() and path.name in ("result.npz", "meta.json"):
            path = path.parent
        return SimulationResult.load(path)
    raise InvalidInputError(
        "expected a SimulationResult or the folder of a saved result, got "
        f"{type(result_or_dir).__name__} {result_or_dir!r}"
    )


def check_fps(fps: Any) -> float:
    """``fps`` as a float in (0, :data:`MAX_FPS`], else :class:`InvalidInputError`."""
    return as_number(fps, "fps", low=0.0, strict_low=True, high=MAX_FPS, unit="frames per second")


def check_force_scale(force_scale: Any) -> float | None:
    """``force_scale`` [m/N] as a positive float, or ``None`` (choose one)."""
    if force_scale is None:
        return None
    return as_number(force_scale, "force_scale", low=0.0, strict_low=True, unit="[m/N]")


def robot_of(result: SimulationResult) -> RobotModel:
    """The robot the run was made on, loaded again from its
    :attr:`~SimulationResult.robot` spec and checked against the run's joints
    and task axes. Raises :class:`InvalidInputError` when the run records no
    robot or a robot that does not fit it."""
    spec = result.robot
    if spec is None:
        raise InvalidInputError(
            f"cannot draw {result.name!r}: the run records no robot (result.robot is None); "
            "the viewer draws runs made by impedance.simulate"
        )
    try:
        model = RobotModel.from_spec(spec)
    except ModelLoadError as exc:
        raise InvalidInputError(f"cannot draw {result.name!r}: {exc}") from exc
    if model.nq != result.n_joints or model.task_dim != result.task_dim:
        raise InvalidInputError(
            f"cannot draw {result.name!r}: its robot {spec.name!r} has {model.nq} joints and "
            f"{model.task_dim} task axes, the run has {result.n_joints} and {result.task_dim}"
        )
    return model
