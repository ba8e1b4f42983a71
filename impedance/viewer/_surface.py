"""A curved surface in the player: the shape itself, and the contact point and
normal while the tool touches it.

A result of ``[environment] kind = "surface"`` records its shape, pose and
tool radius; :func:`~impedance.results.contact_frame.surface_geometry`
rebuilds the :class:`~impedance.environment.geometry.surface.SurfaceGeometry`
from that record, and :func:`draw_surface` draws it translucent in the ``wall`` node, so that the
wall's contact colour applies to it. :func:`contact_marks` gives, at each
animation frame, the surface point nearest the tool and the outward normal
there (the animation shows them in the frames in contact).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..environment.geometry import (
    Box,
    Capsule,
    ConvexMesh,
    Cylinder,
    HalfSpace,
    Sphere,
    SurfaceGeometry,
    convex_hull,
)
from ._meshcat import meshcat
from ._nodes import WALL_GREY
from ._primitives import hex_color

__all__ = ["contact_marks", "draw_contact_mark", "draw_surface", "wall_offset"]

mg = meshcat.geometry

HALF_SPACE_SIZE = 0.6
"""Side of the square slab that stands for a half-space [m]."""
HALF_SPACE_DEPTH = 0.02
"""Its thickness below the surface [m]."""
_Y_TO_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
"""meshcat's cylinder lies along its y axis; the shapes' along z: turn y onto z."""


def draw_surface(vis: meshcat.Visualizer, surface: SurfaceGeometry) -> np.ndarray:
    """Draw ``surface``'s shape in the ``wall`` node (translucent grey, in its
    own frame) and return the rotation the wall node takes (the shape's, with
    meshcat's cylinder axis turned onto the shape's z)."""
    shape, rotation = surface.shape, surface.placement.rotation
    material = mg.MeshLambertMaterial(color=hex_color(WALL_GREY), opacity=0.45, transparent=True)
    geometry: Any
    if isinstance(shape, Sphere):
        geometry = mg.Sphere(shape.radius)
    elif isinstance(shape, Cylinder):
        geometry = mg.Cylinder(shape.length, shape.radius)
        rotation = rotation @ _Y_TO_Z
    elif isinstance(shape, Box):
        geometry = mg.Box(shape.size.tolist())
    elif isinstance(shape, HalfSpace):
        geometry = mg.Box([HALF_SPACE_SIZE, HALF_SPACE_SIZE, HALF_SPACE_DEPTH])
    else:  # a capsule (meshcat has none) or a convex mesh: triangles
        hull = _capsule_hull(shape) if isinstance(shape, Capsule) else shape
        assert isinstance(hull, ConvexMesh)
        geometry = mg.TriangularMeshGeometry(hull.vertices, hull.triangles)
    vis["wall"].set_object(geometry, material)
    return rotation


def wall_offset(surface: SurfaceGeometry) -> np.ndarray:
    """Where the wall node sits [m]: the shape's origin (a half-space's slab
    half its depth under the surface)."""
    placement = surface.placement
    if isinstance(surface.shape, HalfSpace):
        return placement.position - 0.5 * HALF_SPACE_DEPTH * placement.rotation[:, 2]
    return placement.position


def _capsule_hull(capsule: Capsule, segments: int = 24) -> ConvexMesh:
    """A capsule as the hull of rings of points on its two caps."""
    angles = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    points = []
    for polar in np.linspace(0.0, np.pi / 2, 7):
        ring = capsule.radius * np.sin(polar)
        height = capsule.radius * np.cos(polar)
        for sign in (1.0, -1.0):
            z = sign * (capsule.length / 2 + height)
            points.extend([[ring * np.cos(a), ring * np.sin(a), z] for a in angles])
    return convex_hull(np.unique(np.round(points, 12), axis=0))


def contact_marks(surface: SurfaceGeometry, tips: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The surface point nearest the tool [m] and the outward normal there, at
    each of the tool positions ``tips`` (K, 3) [m]: two (K, 3) arrays."""
    answers = [surface.query(tip) for tip in tips]
    return np.array([a.point for a in answers]), np.array([a.normal for a in answers])


def draw_contact_mark(
    vis: meshcat.Visualizer, reach: float, rgb: tuple[float, float, float]
) -> None:
    """The contact mark: a dot at the contact point and a stick along the
    normal (its y axis), ``reach``-relative sizes, posed per frame."""
    material = mg.MeshLambertMaterial(color=hex_color(rgb))
    length = 0.12 * reach
    vis["contact_mark/point"].set_object(mg.Sphere(0.012 * reach), material)
    vis["contact_mark/normal"].set_object(mg.Cylinder(length, 0.004 * reach), material)
    vis["contact_mark/normal"].set_transform(
        np.array([[1.0, 0, 0, 0], [0, 1.0, 0, length / 2], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])
    )
