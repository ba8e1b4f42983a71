"""The tool against a placed shape: signed distance, contact point and normal.

The tool is a ball of radius ``r`` >= 0 [m] centred at the task frame's
origin ``p`` (world axes; ``r = 0``: a point). For a :class:`Shape` placed by
a :class:`Placement`, :meth:`SurfaceGeometry.query` answers (the shape's
closed form, or a convex mesh's nearest face, edge or corner:
:meth:`~impedance.environment.geometry.shapes.Shape.signed_distance`)::

    g = dist(p, S) - r          signed: negative when the ball penetrates [m]
    x = the point of S's surface nearest the ball's centre           [m]
    n = the outward unit normal of S at x (from the material to the tool)

so that the ball's point nearest the surface is ``p - r n`` and, away from
edges, ``∂g/∂p = nᵀ`` (the gradient of the signed distance is the normal:
tested by finite differences). These are the inputs of a normal law
(``δ = -g``) and of friction in the tangent plane ``I - n nᵀ``. Where the
normal is not defined (the centre on the shape's medial axis: a ball's
centre, a cylinder's axis), one of the candidates is returned.

A :class:`SurfaceGeometry` owns its scratch (a convex mesh's last nearest
feature), as a Pinocchio ``Data``: one per thread, never shared. A query
costs a few microseconds (``make bench``: ``benchmarks/bench_contact_query.py``).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..._validate import as_number, as_vector
from ...bounds import MAX_LENGTH
from ...errors import InvalidInputError
from .placement import Placement
from .shapes import ConvexMesh, PointQuery, Shape

__all__ = ["SurfaceGeometry", "SurfacePoint"]


class SurfacePoint(NamedTuple):
    """One distance query's answer (world axes)."""

    gap: float
    """Signed distance [m] from the tool's ball to the surface: > 0 apart, < 0 penetrating."""
    point: np.ndarray
    """The surface point nearest the tool [m] (3,): the contact point in contact."""
    normal: np.ndarray
    """Outward unit normal of the surface at ``point`` (3,), towards the tool."""


class SurfaceGeometry:
    """A tool ball of ``tool_radius`` [m] against ``shape`` placed by ``placement``.

    ``shape`` is a :class:`~impedance.environment.geometry.shapes.Shape`;
    ``placement`` a :class:`Placement` (default: the identity). Raises
    :class:`InvalidInputError` for a wrong type or a radius < 0 or not finite.
    """

    def __init__(
        self, shape: Shape, placement: Placement | None = None, tool_radius: float = 0.0
    ) -> None:
        if not isinstance(shape, Shape):
            raise InvalidInputError(
                f"environment.shape: expected a Shape (Sphere, Cylinder, ...), got {shape!r}"
            )
        placement = Placement() if placement is None else placement
        if not isinstance(placement, Placement):
            raise InvalidInputError(
                f"environment.pose: expected a Placement, got {type(placement).__name__}"
            )
        self._shape = shape
        self._placement = placement
        self._tool_radius = as_number(
            tool_radius, "environment.tool_radius [m]", low=0.0, high=MAX_LENGTH
        )
        self._rows = tuple(tuple(row) for row in placement.rotation.tolist())
        self._origin = tuple(placement.position.tolist())
        self._distance = (
            PointQuery(shape).signed_distance
            if isinstance(shape, ConvexMesh)
            else shape.signed_distance
        )

    @property
    def shape(self) -> Shape:
        return self._shape

    @property
    def placement(self) -> Placement:
        return self._placement

    @property
    def tool_radius(self) -> float:
        """Radius of the tool's ball [m] (0: a point)."""
        return self._tool_radius

    def query(self, p: Any) -> SurfacePoint:
        """Gap, contact point and normal for the tool centred at ``p`` [m] (3,)."""
        return self._query(as_vector(p, 3, "p [m] (the tool's centre)"))

    def _query(self, p: np.ndarray) -> SurfacePoint:
        """:meth:`query` without the check (``p`` a float array (3,))."""
        px, py, pz = p.tolist()  # Python floats: NumPy scalars' arithmetic is slower
        distance, (nx, ny, nz) = self._distance_normal(px, py, pz)
        normal = np.array((nx, ny, nz))
        point = np.array((px - distance * nx, py - distance * ny, pz - distance * nz))
        return SurfacePoint(distance - self._tool_radius, point, normal)

    def _gap_normal(
        self, px: float, py: float, pz: float
    ) -> tuple[float, tuple[float, float, float]]:
        """``(g [m], n)`` for the tool centred at ``(px, py, pz)`` [m], in Python
        floats (the contact force's hot path: no arrays, no contact point)."""
        distance, normal = self._distance_normal(px, py, pz)
        return distance - self._tool_radius, normal

    def _distance_normal(
        self, px: float, py: float, pz: float
    ) -> tuple[float, tuple[float, float, float]]:
        """The centre's signed distance to the shape [m] and the outward normal
        (world axes), the rotation's rows by hand: NumPy's overhead on
        3-vectors would be most of the cost."""
        (a, b, c), (d, e, f), (g, h, i) = self._rows
        ox, oy, oz = self._origin
        x, y, z = px - ox, py - oy, pz - oz
        distance, (u, v, w) = self._distance(
            (a * x + d * y + g * z, b * x + e * y + h * z, c * x + f * y + i * z)
        )
        return distance, (a * u + b * v + c * w, d * u + e * v + f * w, g * u + h * v + i * w)

    def gap(self, p: Any) -> float:
        """The signed distance alone [m] (:meth:`query`'s ``gap``)."""
        return self.query(p).gap

    def as_dict(self) -> dict[str, Any]:
        """The shape, its placement and the tool's radius, JSON-friendly."""
        return {
            "shape": self._shape.as_dict(),
            "pose": self._placement.as_dict(),
            "tool_radius": self._tool_radius,
        }

    def __repr__(self) -> str:
        return (
            f"SurfaceGeometry({self._shape!r}, position={self._placement.position.tolist()}, "
            f"tool_radius={self._tool_radius:g})"
        )
