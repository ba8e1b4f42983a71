"""A scenario's surface of any convex shape: ``[environment] kind = "surface"``.

The table ``[environment.shape]`` names the shape and its sizes [m]
(:mod:`impedance.environment.geometry.shapes`)::

    [environment]
    kind = "surface"
    stiffness = 5000.0            # K_e [N/m], and law, damping, exponent, friction as for a plane
    rest = { offset = [0.5, 0.0, 0.1] }   # where the shape's frame is [m] (a fixed point)

    [environment.shape]
    kind = "sphere"               # halfspace | sphere | cylinder | box | capsule | mesh
    radius = 0.15                 # sphere, cylinder, capsule [m]
    length = 0.0                  # cylinder, capsule: along the shape's axis [m]
    size = []                     # box: its three edges [m]
    mesh = ""                     # mesh: a file (relative to the scenario's folder)
    axis = [0.0, 0.0, 1.0]        # the shape's z axis in the world (a cylinder's axis)
    tool_radius = 0.0             # the tool: a ball of this radius at the task frame [m]

The contact is :class:`~impedance.environment.surface_contact.UnilateralSurface`
with the plane's normal laws and friction; the task must have the three
translation axes ``x, y, z``. A size the shape refuses, a mesh file that is
missing or not convex, a moving ``rest`` and an unknown shape raise
:class:`~impedance.errors.ScenarioError` naming the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..environment.friction import RegularisedCoulomb
from ..environment.geometry import SHAPE_KINDS, Placement, Shape, SurfaceGeometry, make_shape
from ..environment.normal_law import NormalLaw
from ..environment.surface_contact import UnilateralSurface
from ..errors import InvalidInputError, ScenarioError
from ..model.trajectory import Trajectory

__all__ = ["SURFACE_SHAPES", "surface_contact"]

SURFACE_SHAPES = tuple(SHAPE_KINDS)
"""``environment.shape.kind`` values."""


def surface_contact(
    spec: Mapping[str, Any],
    rest: Trajectory,
    law: NormalLaw,
    friction: RegularisedCoulomb | None,
    source: Path | None = None,
) -> UnilateralSurface:
    """The surface of the ``[environment]`` table ``spec`` (its ``shape`` table),
    placed at ``rest``'s fixed point; ``source`` is the scenario file (a mesh
    path is relative to its folder)."""
    table = spec["shape"]
    point = rest.evaluate(np.array([0.0, 1.0, 10.0, 100.0])).p
    if rest.dim != 3 or np.any(point != point[0]):
        raise ScenarioError(
            "environment.rest: a surface's frame is a fixed point in space (x, y, z) [m], got "
            f"a {'moving' if rest.dim == 3 else f'{rest.dim}-D'} one; give rest.offset = "
            "[x, y, z] with zero amplitude"
        )
    try:
        shape = _shape(table, source)
        placement = Placement.from_axis(point[0], table["axis"])
        return UnilateralSurface(
            SurfaceGeometry(shape, placement, table["tool_radius"]), law, friction
        )
    except InvalidInputError as exc:
        raise ScenarioError(str(exc)) from None


def _shape(table: Mapping[str, Any], source: Path | None) -> Shape:
    kind = table["kind"]
    if kind == "":
        raise ScenarioError(
            "missing key 'environment.shape.kind' (kind 'surface': one of "
            f"{', '.join(SURFACE_SHAPES)})"
        )
    mesh: Path | str = ""
    if table["mesh"]:
        mesh = Path(table["mesh"])
        if not mesh.is_absolute() and source is not None:
            mesh = source.parent / mesh
    return make_shape(
        kind, radius=table["radius"], length=table["length"], size=table["size"], mesh=mesh
    )
