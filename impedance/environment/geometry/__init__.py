"""Surfaces of any convex shape: coal geometry placed in the world, and the
tool's signed distance, contact point and normal against it.

* :mod:`~impedance.environment.geometry.shapes`: the shapes (half-space, sphere,
  cylinder, box, capsule, convex mesh), validated, built as coal geometries;
* :mod:`~impedance.environment.geometry.convex_mesh`: a point against a convex
  mesh, exactly (its nearest face, edge or corner; the deepest face plane inside);
* :mod:`~impedance.environment.geometry.placement`: a shape's pose in the world;
* :mod:`~impedance.environment.geometry.mesh_file`: a convex mesh from a file
  or from points, checked convex;
* :mod:`~impedance.environment.geometry.surface`: the tool (a ball of radius
  ``r`` at the task frame) against a placed shape: :class:`SurfaceGeometry`.
"""

from ... import _exports
from .make import make_shape as make_shape
from .mesh_file import CONVEX_TOLERANCE as CONVEX_TOLERANCE
from .mesh_file import convex_hull as convex_hull
from .mesh_file import load_convex_mesh as load_convex_mesh
from .placement import Placement as Placement
from .shapes import GJK_TOLERANCE as GJK_TOLERANCE
from .shapes import SHAPE_KINDS as SHAPE_KINDS
from .shapes import Box as Box
from .shapes import Capsule as Capsule
from .shapes import ConvexMesh as ConvexMesh
from .shapes import Cylinder as Cylinder
from .shapes import HalfSpace as HalfSpace
from .shapes import PointQuery as PointQuery
from .shapes import Shape as Shape
from .shapes import Sphere as Sphere
from .surface import SurfaceGeometry as SurfaceGeometry
from .surface import SurfacePoint as SurfacePoint

_exports.define_all(globals())
