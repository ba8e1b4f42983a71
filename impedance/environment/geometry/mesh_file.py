"""A convex surface from a mesh file, or from points: read, hulled and checked.

:func:`load_convex_mesh` reads a mesh file (STL, OBJ, DAE, ... through coal's
loader, the one Pinocchio reads robot meshes with), takes the convex hull of
its vertices (:func:`convex_hull`, SciPy's Qhull) and refuses a mesh that is
not convex: a vertex farther than :data:`CONVEX_TOLERANCE` (relative to the
mesh's size) inside its own hull means the surface has a dent the contact
model, which works on the hull, would not see. A missing, empty or unreadable
file raises :class:`~impedance.errors.InvalidInputError` naming the file and
the key ``environment.shape.mesh``.
"""

from __future__ import annotations

import os
from pathlib import Path

import coal
import numpy as np
from scipy.spatial import ConvexHull, QhullError

from ...errors import InvalidInputError
from .shapes import ConvexMesh

__all__ = ["CONVEX_TOLERANCE", "convex_hull", "load_convex_mesh"]

CONVEX_TOLERANCE = 1e-6
"""Largest depth of a vertex inside the hull, relative to the mesh's largest
extent, that still counts as on the surface (a mesh written with float32
vertices is convex to about 1e-7 of its size)."""

KEY = "environment.shape.mesh"
_NOISE = ("From file:", "in function:", "at line:", "message:", "Hint:")
"""Lines of coal's loader messages that locate its own source, not the problem."""


def convex_hull(points: np.ndarray, source: str = "vertices") -> ConvexMesh:
    """The convex hull of ``points`` (k, 3) [m] as a :class:`ConvexMesh` (its
    triangles counter-clockwise seen from outside). Points that span no volume
    (fewer than 4, all on a plane) raise :class:`InvalidInputError`."""
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or len(points) < 4:
        raise InvalidInputError(f"{KEY} ({source}): expected 4 or more points (k, 3)")
    if not np.all(np.isfinite(points)):
        raise InvalidInputError(f"{KEY} ({source}): the points are not all finite")
    try:
        hull = ConvexHull(points)
    except QhullError as exc:
        raise InvalidInputError(
            f"{KEY} ({source}): the points span no volume (all on a plane or a line): "
            f"{str(exc).splitlines()[0]}"
        ) from None
    used = np.unique(hull.simplices)
    index = np.full(len(points), -1)
    index[used] = np.arange(len(used))
    triangles = index[hull.simplices]
    vertices = points[used]
    # Qhull's facets are unordered: turn each so that its normal points outward.
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    outward = np.einsum("ij,ij->i", np.cross(b - a, c - a), hull.equations[:, :3]) > 0.0
    triangles[~outward] = triangles[~outward][:, [0, 2, 1]]
    return ConvexMesh(vertices, triangles, source)


def load_convex_mesh(path: str | os.PathLike[str], scale: float = 1.0) -> ConvexMesh:
    """The convex mesh in the file ``path`` (its vertices times ``scale``), or
    :class:`InvalidInputError` naming the file: missing, empty, not a mesh, or
    not convex (a vertex inside its hull, :data:`CONVEX_TOLERANCE`)."""
    file = Path(path)
    where = f"{KEY} ({file})"
    if not file.is_file():
        raise InvalidInputError(f"{where}: no such file; give the path of a mesh file")
    if file.stat().st_size == 0:
        raise InvalidInputError(f"{where}: the file is empty")
    try:
        mesh = coal.MeshLoader().load(str(file), np.full(3, float(scale)))
        vertices = np.array(mesh.vertices(), dtype=float)
    except (RuntimeError, ValueError) as exc:  # coal's loader (assimp) raises ValueError
        lines = [line for line in str(exc).splitlines() if line and not line.startswith(_NOISE)]
        reason = lines[-1] if lines else type(exc).__name__
        raise InvalidInputError(
            f"{where}: not a mesh coal can read ({reason}); give an STL, OBJ or DAE file"
        ) from None
    if len(vertices) == 0:
        raise InvalidInputError(f"{where}: the file holds no vertices")
    hull = convex_hull(vertices, str(file))
    extent = float(np.max(np.ptp(vertices, axis=0)))
    depth = _depth_inside(hull, vertices)
    if depth > CONVEX_TOLERANCE * extent:
        raise InvalidInputError(
            f"{where}: not convex: a vertex lies {depth:.3g} m inside the mesh's convex hull "
            f"(the mesh is {extent:.3g} m across); the contact model needs a convex surface "
            "(split the part into convex pieces, or use its hull)"
        )
    return hull


def _depth_inside(hull: ConvexMesh, points: np.ndarray) -> float:
    """The largest distance [m] of ``points`` inside ``hull`` from its surface
    (0 for points on it): a convex mesh has every vertex on its hull."""
    v = hull.vertices
    a, b, c = (v[hull.triangles[:, i]] for i in range(3))
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, a)
    # Signed distance of each point to each face's plane (negative inside); a
    # point's distance to the surface is the largest of these.
    heights = points @ normals.T - offsets
    return float(max(0.0, -np.min(np.max(heights, axis=1))))
