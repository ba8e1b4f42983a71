"""Convex meshes the geometry tests build: a subdivided icosahedron's vertices."""

from __future__ import annotations

import numpy as np

from impedance.environment.geometry import convex_hull

__all__ = ["icosphere"]


def icosphere(radius: float, subdivisions: int) -> np.ndarray:
    """Vertices of a subdivided icosahedron on a sphere of ``radius`` [m]
    (its hull has 20 · 4^subdivisions triangles)."""
    t = (1 + 5**0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t]]
    v += [[0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    points = np.array(v, dtype=float)
    for _ in range(subdivisions):
        hull = convex_hull(points)
        tri = hull.vertices[hull.triangles]
        mids = np.concatenate([(tri[:, i] + tri[:, (i + 1) % 3]) / 2 for i in range(3)])
        points = np.unique(np.round(np.concatenate([hull.vertices, mids]), 12), axis=0)
        points /= np.linalg.norm(points, axis=1, keepdims=True)
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    return radius * points
