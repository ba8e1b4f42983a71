"""A robot's visual geometry, for drawing it: :func:`visual_geometry`.

Read from the same description as the robot itself (its
:class:`~impedance.model.spec.RobotSpec`): the URDF's ``<visual>`` elements,
or example-robot-data's visual model, with the same joints locked.
"""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin

from ..errors import ModelLoadError
from ..resources import urdf_dir
from . import example_robots
from .spec import RobotSpec

__all__ = ["visual_geometry"]


def visual_geometry(spec: RobotSpec, model: pin.Model) -> pin.GeometryModel:
    """The visual :class:`pinocchio.GeometryModel` of the robot ``spec`` names,
    placed on ``model`` (the robot's Pinocchio model, locked joints removed).

    Raises :class:`ModelLoadError` when the description cannot be read, or for
    a robot built from a Pinocchio model in Python (it has no description).
    """
    if spec.source == "urdf":
        bundled = urdf_dir() / spec.name
        path = bundled if bundled.is_file() else Path(spec.name)
        try:
            return pin.buildGeomFromUrdf(
                model, str(path), pin.GeometryType.VISUAL, package_dirs=[str(path.parent)]
            )
        except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
            raise ModelLoadError(f"could not read the visual geometry of {path}: {exc}") from exc
    if spec.source == "example_robot_data":
        robot = example_robots.load_model(spec.name)
        geometry = example_robots.load_visual_geometry(spec.name, robot.model)
        if spec.locked_joints:
            ids = [robot.model.getJointId(j) for j in spec.locked_joints]
            _, geometry = pin.buildReducedModel(robot.model, geometry, ids, robot.q0)
        return geometry
    raise ModelLoadError(
        f"robot {spec.name!r} was built from a Pinocchio model in Python: it has no "
        "visual description to draw"
    )
