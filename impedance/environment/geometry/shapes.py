"""The shapes a surface can have, each checked once and built as a coal geometry.

A shape is described in its own frame (the surface's pose places it in the
world, :class:`~impedance.environment.geometry.placement.Placement`):

* :class:`HalfSpace`: the material is ``z <= 0``, outward normal +z;
* :class:`Sphere`: a ball of ``radius`` centred at the origin;
* :class:`Cylinder`: ``radius`` about the z axis, from ``z = -length/2`` to ``+length/2``;
* :class:`Box`: centred, edges ``size`` (3 full lengths) along x, y, z;
* :class:`Capsule`: within ``radius`` of the segment of ``length`` on the z axis;
* :class:`ConvexMesh`: the convex hull of its ``vertices`` (k, 3).

All lengths are in metres.

:meth:`Shape.signed_distance` gives, for a point ``x`` of the shape's frame,
its signed distance to the surface (negative inside the material) and the
outward unit normal at the nearest surface point, so that the nearest point
is ``x - d n``. The primitives answer in closed form, exact inside the
material as well as outside; a :class:`ConvexMesh` answers exactly too, with
its deepest face plane inside and its nearest face, edge or corner outside
(:mod:`~impedance.environment.geometry.convex_mesh`: coal's GJK answers to
round-off, at a fraction of its cost along a path; docs/benchmark.md).

Why not coal for every shape: coal's ball-against-primitive answers are
exact while the ball's centre is outside the solid, but with the centre
inside they take the wrong feature (measured with coal 3.0.3: a point 1 mm
inside a cylinder's cap, 5 cm from its side, is reported 5 cm deep along the
radius; a point 5 mm under a box's top face is given the normal of a side
face; on a cylinder's axis the normal is zero), and its generic GJK/EPA path
is 1e-8 m accurate at 20 us a query. A point tool (radius 0) in contact is
always inside. :meth:`Shape.coal` builds the coal geometry all the same: the
MuJoCo and viewer geometry, and the tests' second opinion where coal is
exact (a convex mesh's GJK distance outside: ``CoalPointQuery``).

A shape is immutable and validated: a size that is not a finite number > 0
raises :class:`~impedance.errors.InvalidInputError` naming the scenario key
(``environment.shape.<name>``).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

import coal
import numpy as np

from ..._validate import as_number, as_vector, readonly
from ...bounds import MAX_LENGTH
from ...errors import InvalidInputError
from .convex_mesh import GJK_TOLERANCE, PointQuery, Polytope, Vec3

__all__ = [
    "GJK_TOLERANCE",
    "SHAPE_KINDS",
    "Box",
    "Capsule",
    "ConvexMesh",
    "Cylinder",
    "HalfSpace",
    "PointQuery",
    "Shape",
    "Sphere",
]

KEY = "environment.shape"
"""Scenario key of a surface's shape: what error messages name."""


def _size(value: Any, name: str) -> float:
    """A finite length > 0 [m], at most :data:`~impedance.bounds.MAX_LENGTH`."""
    return as_number(value, f"{KEY}.{name} [m]", low=0.0, strict_low=True, high=MAX_LENGTH)


class Shape(ABC):
    """A convex solid (or the half-space) in its own frame; the material is inside."""

    kind: ClassVar[str]
    """The shape's name, as a scenario gives it (``environment.shape.kind``)."""

    @abstractmethod
    def coal(self) -> coal.CollisionGeometry:
        """A new coal geometry of this shape (its own object: coal's are mutable)."""

    @abstractmethod
    def as_dict(self) -> dict[str, Any]:
        """The shape's parameters, JSON-friendly (``kind`` and its sizes)."""

    @abstractmethod
    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        """``(d, n)`` for the point ``x = (x, y, z)`` of the shape's frame [m]
        (floats: a query costs microseconds, which NumPy's per-call overhead on
        3-vectors would multiply): the signed distance to the surface (< 0
        inside) and the outward unit normal at the nearest surface point
        ``x - d n``."""


_EZ: Vec3 = (0.0, 0.0, 1.0)


def _unit(x: float, y: float, z: float, fallback: Vec3 = _EZ) -> tuple[float, Vec3]:
    """``(|v|, v / |v|)`` of ``v = (x, y, z)``, or ``(0, fallback)`` for ``v = 0``
    (where the direction is not defined: a ball's centre, a cylinder's axis)."""
    length = math.sqrt(x * x + y * y + z * z)
    if length > 0.0:
        return length, (x / length, y / length, z / length)
    return 0.0, fallback


@dataclass(frozen=True)
class HalfSpace(Shape):
    """The half-space ``z <= 0`` of its frame: a plane with its outward normal +z."""

    kind: ClassVar[str] = "halfspace"

    def coal(self) -> coal.CollisionGeometry:
        return coal.Halfspace(np.array([0.0, 0.0, 1.0]), 0.0)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": self.kind}

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        return x[2], _EZ


@dataclass(frozen=True)
class Sphere(Shape):
    """A ball of ``radius`` [m] centred at the frame's origin."""

    radius: float
    kind: ClassVar[str] = "sphere"

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _size(self.radius, "radius"))

    def coal(self) -> coal.CollisionGeometry:
        return coal.Sphere(self.radius)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "radius": self.radius}

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        length, n = _unit(*x)
        return length - self.radius, n


@dataclass(frozen=True)
class Cylinder(Shape):
    """A solid cylinder of ``radius`` [m] about the frame's z axis, ``length`` [m]
    long, centred (its flat caps at ``z = ±length/2``)."""

    radius: float
    length: float
    kind: ClassVar[str] = "cylinder"

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _size(self.radius, "radius"))
        object.__setattr__(self, "length", _size(self.length, "length"))

    def coal(self) -> coal.CollisionGeometry:
        return coal.Cylinder(self.radius, self.length)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "radius": self.radius, "length": self.length}

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        rho, (ux, uy, _) = _unit(x[0], x[1], 0.0, (1.0, 0.0, 0.0))
        up = 1.0 if x[2] >= 0.0 else -1.0
        side = rho - self.radius  # beyond the side (> 0) or under it
        cap = abs(x[2]) - self.length / 2  # beyond a cap (> 0) or under it
        if side > 0.0 and cap > 0.0:  # nearest the rim
            return _unit(side * ux, side * uy, up * cap)
        if side >= cap:  # the side is nearer (inside) or the only one crossed
            return side, (ux, uy, 0.0)
        return cap, (0.0, 0.0, up)


@dataclass(frozen=True)
class Box(Shape):
    """A box with edges ``size = (a, b, c)`` [m] along x, y, z, centred."""

    size: np.ndarray
    kind: ClassVar[str] = "box"

    def __post_init__(self) -> None:
        size = as_vector(self.size, 3, f"{KEY}.size [m]")
        for axis, value in zip("xyz", size, strict=True):
            _size(value, f"size ({axis})")
        object.__setattr__(self, "size", readonly(size))
        object.__setattr__(self, "_half", tuple((size / 2).tolist()))

    def coal(self) -> coal.CollisionGeometry:
        return coal.Box(*self.size.tolist())

    def as_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "size": self.size.tolist()}

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        hx, hy, hz = self._half  # type: ignore[attr-defined]
        x0, y0, z0 = x
        # Outside: to the point clamped into the box (on a face, an edge or a corner).
        bx = x0 - hx if x0 > hx else (x0 + hx if x0 < -hx else 0.0)
        by = y0 - hy if y0 > hy else (y0 + hy if y0 < -hy else 0.0)
        bz = z0 - hz if z0 > hz else (z0 + hz if z0 < -hz else 0.0)
        if bx or by or bz:
            return _unit(bx, by, bz)
        # Inside: to the nearest face.
        dx, dy, dz = hx - abs(x0), hy - abs(y0), hz - abs(z0)
        if dx <= dy and dx <= dz:
            return -dx, (1.0 if x0 >= 0.0 else -1.0, 0.0, 0.0)
        if dy <= dz:
            return -dy, (0.0, 1.0 if y0 >= 0.0 else -1.0, 0.0)
        return -dz, (0.0, 0.0, 1.0 if z0 >= 0.0 else -1.0)


@dataclass(frozen=True)
class Capsule(Shape):
    """The points within ``radius`` [m] of the segment of ``length`` [m] on the
    frame's z axis, centred (a cylinder with hemispherical caps)."""

    radius: float
    length: float
    kind: ClassVar[str] = "capsule"

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _size(self.radius, "radius"))
        object.__setattr__(self, "length", _size(self.length, "length"))

    def coal(self) -> coal.CollisionGeometry:
        return coal.Capsule(self.radius, self.length)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "radius": self.radius, "length": self.length}

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        h = self.length / 2
        length, n = _unit(x[0], x[1], x[2] - min(max(x[2], -h), h))
        return length - self.radius, n


@dataclass(frozen=True, eq=False)
class ConvexMesh(Shape):
    """The convex hull of ``vertices`` (k, 3) [m], as triangles ``triangles``
    (t, 3) of vertex indices, each ordered counter-clockwise seen from outside
    (:func:`~impedance.environment.geometry.mesh_file.convex_hull` makes both;
    :func:`~impedance.environment.geometry.mesh_file.load_convex_mesh` reads a
    file). ``source`` names where it came from (a file, for messages)."""

    vertices: np.ndarray
    triangles: np.ndarray
    source: str = "vertices"
    kind: ClassVar[str] = "mesh"
    polytope: Polytope = field(init=False, repr=False)
    """Its faces, edges and corners, for :class:`PointQuery` (built once)."""

    def __post_init__(self) -> None:
        vertices = np.asarray(self.vertices, dtype=float)
        triangles = np.asarray(self.triangles)
        if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) < 4:
            raise InvalidInputError(
                f"{KEY}.mesh ({self.source}): expected 4 or more vertices (k, 3), got shape "
                f"{vertices.shape}"
            )
        if not np.all(np.isfinite(vertices)) or np.max(np.abs(vertices)) > MAX_LENGTH:
            raise InvalidInputError(
                f"{KEY}.mesh ({self.source}): vertices must be finite and within "
                f"{MAX_LENGTH:g} m of the origin"
            )
        if (
            triangles.ndim != 2
            or triangles.shape[1] != 3
            or len(triangles) < 4
            or not np.issubdtype(triangles.dtype, np.integer)
            or triangles.min() < 0
            or triangles.max() >= len(vertices)
        ):
            raise InvalidInputError(
                f"{KEY}.mesh ({self.source}): triangles must be 4 or more rows of 3 vertex "
                f"indices below {len(vertices)}, got shape {triangles.shape}"
            )
        object.__setattr__(self, "vertices", readonly(vertices.copy()))
        object.__setattr__(self, "triangles", readonly(triangles.astype(np.int64)))
        a, b, c = (self.vertices[self.triangles[:, i]] for i in range(3))
        normals = np.cross(b - a, c - a)
        areas = np.linalg.norm(normals, axis=1, keepdims=True)
        if not np.all(areas > 0.0):
            raise InvalidInputError(
                f"{KEY}.mesh ({self.source}): {int(np.sum(areas == 0.0))} triangles have no area"
            )
        normals = normals / areas
        object.__setattr__(self, "_face_normals", readonly(normals))
        object.__setattr__(self, "_face_offsets", readonly(np.einsum("ij,ij->i", normals, a)))
        polytope = Polytope(
            self.vertices,
            self.triangles,
            self._face_normals,  # type: ignore[attr-defined]
            self._face_offsets,  # type: ignore[attr-defined]
            f"{KEY}.mesh ({self.source})",
        )
        object.__setattr__(self, "polytope", polytope)

    def coal(self) -> coal.CollisionGeometry:
        points = coal.StdVec_Vec3s()
        points.extend(list(self.vertices))
        faces = coal.StdVec_Triangle()
        faces.extend([coal.Triangle(*map(int, t)) for t in self.triangles])
        return coal.Convex(points, faces)

    def face_distance(self, x: Vec3) -> tuple[float, np.ndarray]:
        """The largest height of ``x`` over the face planes and that face's
        outward normal: the signed distance when ``x`` is inside (height <= 0);
        outside only a lower bound (the nearest point may be on an edge)."""
        heights = self._face_normals @ x - self._face_offsets  # type: ignore[attr-defined]
        face = int(np.argmax(heights))
        return float(heights[face]), self._face_normals[face]  # type: ignore[attr-defined]

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        return PointQuery(self).signed_distance(x)

    def as_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "source": self.source,
            "vertices": len(self.vertices),
            "triangles": len(self.triangles),
        }


SHAPE_KINDS: dict[str, type[Shape]] = {
    cls.kind: cls for cls in (HalfSpace, Sphere, Cylinder, Box, Capsule, ConvexMesh)
}
"""Every shape by its scenario name."""
