"""A shape from its kind and sizes, as a scenario table or a result records it.

:func:`make_shape` is the one place that turns ``kind`` (one of
:data:`~impedance.environment.geometry.shapes.SHAPE_KINDS`) and the sizes
[m] into a :class:`~impedance.environment.geometry.shapes.Shape`; the
scenario builder (``[environment.shape]``) and a loaded result (its recorded
``environment``) both call it.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from ...errors import InvalidInputError
from .mesh_file import load_convex_mesh
from .shapes import SHAPE_KINDS, Box, Capsule, Cylinder, HalfSpace, Shape, Sphere

__all__ = ["make_shape"]


def make_shape(
    kind: str,
    *,
    radius: float = 0.0,
    length: float = 0.0,
    size: Sequence[float] = (),
    mesh: str | os.PathLike[str] = "",
) -> Shape:
    """The shape ``kind`` with the sizes it reads (``radius`` and ``length``
    [m] for a sphere, cylinder or capsule, the box's edges ``size`` [m], a
    convex ``mesh`` file); :class:`InvalidInputError` naming
    ``environment.shape`` for an unknown kind or a size the shape refuses."""
    if kind == "halfspace":
        return HalfSpace()
    if kind == "sphere":
        return Sphere(radius)
    if kind == "cylinder":
        return Cylinder(radius, length)
    if kind == "capsule":
        return Capsule(radius, length)
    if kind == "box":
        return Box(np.asarray(size, dtype=float))
    if kind == "mesh":
        if not str(mesh):
            raise InvalidInputError(
                "missing key 'environment.shape.mesh' (shape 'mesh': a mesh file)"
            )
        return load_convex_mesh(mesh)
    raise InvalidInputError(
        f"environment.shape.kind: {kind!r} is not a shape; one of {', '.join(SHAPE_KINDS)}"
    )
