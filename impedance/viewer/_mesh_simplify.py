"""A visual mesh made small for the HTML player: vertex clustering and quantisation.

:func:`simplify` merges the vertices that fall in one cell of a grid
(:data:`CELL` = 1.5 mm by default: the look of a robot link is kept, its
lettering and fillets smaller than a cell are not), drops the triangles that
collapse and the ones left twice, and gives every triangle its material.
:func:`quantise` stores the positions as int16 steps of a uniform grid over the
mesh's bounding box (a step of ``half size / 32767``, about 10 um on a 0.6 m
link), so that a vertex takes 6 bytes and an index 2 (4 past 65 535 vertices).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CELL", "CompactMesh", "quantise", "simplify"]

CELL = 1.5e-3
"""Side of the vertex-clustering grid [m]."""
_INT16 = 32767


@dataclass(frozen=True)
class CompactMesh:
    """A triangle mesh ready to embed: quantised positions, indices, materials.

    The position of vertex ``i`` is ``origin + step * positions[i]`` [m] in the
    mesh file's frame. Triangles are sorted by material: ``groups[k]`` is the
    ``(first triangle, number of triangles, material)`` of the ``k``-th run.
    """

    positions: np.ndarray
    """Quantised positions, (N, 3) int16."""
    triangles: np.ndarray
    """Vertex indices, (M, 3) uint32, sorted by material."""
    groups: np.ndarray
    """(first triangle, count, material index) of each run, (G, 3) int64."""
    colours: np.ndarray
    """RGBA (0..1) of each material, (K, 4); NaN: the geometry's own colour."""
    origin: np.ndarray
    """The grid's origin [m], (3,)."""
    step: float
    """The grid's step [m]."""

    @property
    def vertices(self) -> np.ndarray:
        """The positions [m], (N, 3) float64."""
        return self.origin + self.step * self.positions.astype(float)

    @property
    def material(self) -> np.ndarray:
        """The material index of each triangle, (M,)."""
        return np.repeat(self.groups[:, 2], self.groups[:, 1])


def simplify(
    vertices: np.ndarray,
    triangles: np.ndarray,
    material: np.ndarray,
    cell: float = CELL,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertex clustering on a grid of ``cell`` [m]: each cell's vertices become their
    mean; triangles whose corners fall in fewer than three cells are dropped, as
    is a triangle with the same corners and material as an earlier one. Returns
    ``(vertices (N', 3), triangles (M', 3), material (M',))``; a ``cell`` of 0
    only removes the unused vertices."""
    vertices = np.asarray(vertices, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    material = np.asarray(material, dtype=np.int64)
    if cell > 0.0:
        keys = np.floor(vertices / cell).astype(np.int64)
        _, cluster = np.unique(keys, axis=0, return_inverse=True)
        cluster = cluster.ravel()
    else:
        cluster = np.arange(len(vertices))
    n = int(cluster.max()) + 1 if len(cluster) else 0
    count = np.bincount(cluster, minlength=n).astype(float)
    merged = (
        np.column_stack(
            [np.bincount(cluster, weights=vertices[:, i], minlength=n) for i in range(3)]
        )
        / np.maximum(count, 1.0)[:, None]
    )
    corners = cluster[triangles]
    keep = (
        (corners[:, 0] != corners[:, 1])
        & (corners[:, 1] != corners[:, 2])
        & (corners[:, 0] != corners[:, 2])
    )
    corners, material = corners[keep], material[keep]
    signature = np.column_stack([np.sort(corners, axis=1), material])
    _, first = np.unique(signature, axis=0, return_index=True)
    first.sort()
    corners, material = corners[first], material[first]
    used, compact = np.unique(corners, return_inverse=True)
    return merged[used], compact.reshape(-1, 3), material


def quantise(
    vertices: np.ndarray, triangles: np.ndarray, material: np.ndarray, colours: np.ndarray
) -> CompactMesh:
    """The mesh on an int16 grid over its bounding box, triangles sorted by
    material and materials of the same colour merged."""
    colours = np.asarray(colours, dtype=float).reshape(-1, 4)
    key = np.where(np.isnan(colours), -1.0, colours)
    unique, merged = np.unique(key, axis=0, return_inverse=True)
    unique = np.where(unique < 0.0, np.nan, unique)
    material = merged.ravel()[material] if len(material) else material
    order = np.argsort(material, kind="stable")
    triangles, material = triangles[order], material[order]
    used, start, count = np.unique(material, return_index=True, return_counts=True)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    origin = (lo + hi) / 2.0
    half = float(np.max(hi - lo)) / 2.0
    step = half / _INT16 if half > 0.0 else 1.0
    positions = np.clip(np.rint((vertices - origin) / step), -_INT16, _INT16).astype(np.int16)
    return CompactMesh(
        positions=positions,
        triangles=triangles.astype(np.uint32),
        groups=np.column_stack([start, count, used]).astype(np.int64),
        colours=unique,
        origin=origin,
        step=step,
    )
