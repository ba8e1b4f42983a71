"""Robots of ``example-robot-data``, loaded by name: their kinematic and
inertial model, reference posture and visual geometry.

``example_robot_data.load(name)`` builds a ``RobotWrapper``: the model, and
both geometry models with every mesh read (and the collision pairs set up
from the SRDF), which for the Panda takes most of a second (the benchmark
page). A controller needs only the model and the SRDF's reference posture,
the viewer only the visual geometry; :func:`load_model` and
:func:`load_visual_geometry` read just those, from the files the robot's
loader names (its ``path``, ``urdf_filename``, ``srdf_filename``,
``ref_posture`` class attributes), and fall back to
``example_robot_data.load`` for loaders of another kind (SDF
descriptions). Models are cached per name (the cache hands out copies).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from os.path import join
from typing import Any

import numpy as np
import pinocchio as pin

from ..errors import ModelLoadError

__all__ = ["ExampleRobot", "load_model", "load_visual_geometry", "robot_names", "urdf_file"]


@dataclass(frozen=True)
class ExampleRobot:
    """One robot of example-robot-data: its model and reference posture."""

    name: str
    model: pin.Model
    """The Pinocchio model (a copy: the caller may keep it)."""
    q0: np.ndarray
    """The reference posture [rad]: the SRDF's ``ref_posture`` (for the Panda and
    the UR robots, ``default``; zeros where the loader names none)."""


def robot_names() -> tuple[str, ...]:
    """The robots example-robot-data can load by name, sorted."""
    return tuple(sorted(_robots()))


def load_model(name: str) -> ExampleRobot:
    """The model and reference posture of the robot ``name`` (no meshes read).
    Raises :class:`ModelLoadError` when it cannot be loaded."""
    model, q0 = _cached_model(name)
    return ExampleRobot(name, pin.Model(model), q0.copy())


def urdf_file(name: str) -> str:
    """The URDF file of the robot ``name`` (another engine loads the same
    description: MuJoCo's importer). Raises :class:`ModelLoadError` for a robot
    described otherwise (SDF)."""
    files = _files(name)
    if files is None:
        raise ModelLoadError(f"example-robot-data describes {name!r} without a URDF file")
    return files[0]


def load_visual_geometry(name: str, model: pin.Model) -> pin.GeometryModel:
    """The visual geometry of the robot ``name`` on ``model`` (the robot's full
    model, before any joints are locked): a copy of the one read once per
    process (reading the meshes costs 0.4 s for the UR5, 0.6 s for the Panda).
    Raises :class:`ModelLoadError`, also when ``model`` is not that robot's."""
    geometry = _cached_visual_geometry(name)
    if model.njoints != _cached_model(name)[0].njoints:
        raise ModelLoadError(
            f"the visual geometry of {name!r} is placed on its full model "
            f"({_cached_model(name)[0].njoints} joints), not on a model of {model.njoints}"
        )
    return geometry.copy()


@functools.cache
def _cached_visual_geometry(name: str) -> pin.GeometryModel:
    files = _files(name)
    try:
        if files is None:
            return _wrapper(name).visual_model
        urdf, package_dirs, _ = files
        return pin.buildGeomFromUrdf(
            _cached_model(name)[0], urdf, pin.GeometryType.VISUAL, package_dirs=package_dirs
        )
    except ModelLoadError:
        raise
    except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
        raise ModelLoadError(f"could not read the visual geometry of {name!r}: {exc}") from exc


def _robots() -> dict[str, Any]:
    import example_robot_data  # lazy: its import loads every robot's loader

    return dict(example_robot_data.robots_loader.ROBOTS)


@functools.cache
def _cached_model(name: str) -> tuple[pin.Model, np.ndarray]:
    files = _files(name)
    try:
        if files is None:
            wrapper = _wrapper(name)
            return pin.Model(wrapper.model), np.asarray(wrapper.q0, dtype=float).copy()
        urdf, _, srdf = files
        loader = _robots()[name]
        root = pin.JointModelFreeFlyer() if loader.free_flyer else None
        model = pin.buildModelFromUrdf(urdf) if root is None else pin.buildModelFromUrdf(urdf, root)
        if srdf is None:
            return model, pin.neutral(model)
        from example_robot_data.utils import readParamsFromSrdf  # lazy, as above

        q0 = readParamsFromSrdf(model, srdf, False, loader.has_rotor_parameters, loader.ref_posture)
        return model, np.asarray(q0, dtype=float).copy()
    except ModelLoadError:
        raise
    except Exception as exc:  # Pinocchio and the loaders raise many kinds
        raise ModelLoadError(f"example-robot-data could not load {name!r}: {exc}") from exc


def _files(name: str) -> tuple[str, list[str], str | None] | None:
    """``(urdf path, package dirs, srdf path or None)`` of a URDF robot's loader,
    or ``None`` for a loader of another kind."""
    robots = _robots()
    if name not in robots:
        raise ModelLoadError(f"{name!r} is not a robot of example-robot-data")
    loader = robots[name]
    if not loader.urdf_filename or loader.sdf_filename:
        return None
    from example_robot_data.utils import getModelPath  # lazy, as above

    relative = join(loader.path, loader.urdf_subpath, loader.urdf_filename)
    model_path = loader.model_path or getModelPath(relative, False)
    srdf = None
    if loader.srdf_filename:
        srdf = join(model_path, loader.path, loader.srdf_subpath, loader.srdf_filename)
    return join(model_path, relative), [join(model_path, "../..")], srdf


def _wrapper(name: str) -> Any:
    import example_robot_data  # lazy, as above

    try:
        return example_robot_data.load(name)
    except Exception as exc:
        raise ModelLoadError(f"example-robot-data could not load {name!r}: {exc}") from exc
