"""A robot's visual meshes, small, cached and drawn as binary meshcat geometry.

:func:`compact_mesh` turns a geometry object's mesh file (``.dae``, ``.stl``,
``.obj``) into a :class:`~._mesh_simplify.CompactMesh`: a COLLADA file's
triangles come with their materials' colours (:func:`~._collada.read_collada`,
checked against the triangles Pinocchio loaded: the same bounding box), any
other file's from Pinocchio's own geometry (assimp through coal) in the
geometry's colour; then simplified and quantised (:mod:`._mesh_simplify`), once
per file content and settings (:mod:`._mesh_cache`). :class:`MeshObject` is a
meshcat object of such a mesh: int16 positions and uint16/uint32 indices sent
as binary arrays, one Phong material per colour; three.js computes the
normals when it loads it.
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import umsgpack

from ..errors import ModelLoadError
from . import _mesh_cache
from ._collada import read_collada
from ._mesh_simplify import CELL, CompactMesh, quantise, simplify
from ._meshcat import mg

__all__ = ["MESH_SUFFIXES", "MeshObject", "compact_mesh", "mesh_file"]

MESH_SUFFIXES = (".dae", ".stl", ".obj")
"""The mesh files meshcat (and so the viewer) draws."""
_BBOX_TOL = 1e-5
"""Largest difference [m, relative to the mesh's size] between the bounding box of a
COLLADA file read here and Pinocchio's (else Pinocchio's triangles are used)."""
_INT16, _UINT16, _UINT32 = 0x13, 0x14, 0x16  # msgpack extension codes of meshcat's viewer


def mesh_file(geometry: pin.GeometryObject) -> Path | None:
    """The mesh file a geometry object is drawn from, or ``None`` (a primitive)."""
    path = geometry.meshPath
    if not path or Path(path).suffix.lower() not in MESH_SUFFIXES:
        return None
    return Path(path)


def _pinocchio_triangles(geometry: pin.GeometryObject) -> tuple[np.ndarray, np.ndarray] | None:
    """The (vertices [m] in the file's units, triangles) Pinocchio loaded, if any."""
    shape = geometry.geometry
    if not hasattr(shape, "tri_indices") or not getattr(shape, "num_tris", 0):
        return None
    scale = np.asarray(geometry.meshScale, dtype=float)
    vertices = np.asarray(shape.vertices(), dtype=float) / np.where(scale == 0.0, 1.0, scale)
    triangles = np.array(
        [[t[0], t[1], t[2]] for t in (shape.tri_indices(k) for k in range(shape.num_tris))],
        dtype=np.int64,
    )
    return vertices, triangles


def _agrees(vertices: np.ndarray, reference: np.ndarray) -> bool:
    lo, hi = reference.min(axis=0), reference.max(axis=0)
    size = max(float(np.max(hi - lo)), 1e-9)
    gap = max(np.abs(vertices.min(axis=0) - lo).max(), np.abs(vertices.max(axis=0) - hi).max())
    return bool(gap <= _BBOX_TOL * size)


def make_compact(geometry: pin.GeometryObject, path: Path, cell: float) -> CompactMesh:
    """Read, simplify and quantise one mesh (no cache)."""
    loaded = _pinocchio_triangles(geometry)
    if path.suffix.lower() == ".dae":
        try:
            dae = read_collada(path)
        except ModelLoadError:
            dae = None
        if dae is not None and (loaded is None or _agrees(dae.vertices, loaded[0])):
            vertices, triangles, material = simplify(
                dae.vertices, dae.triangles, dae.material, cell
            )
            return quantise(vertices, triangles, material, dae.colours)
    if loaded is None:
        raise ModelLoadError(
            f"cannot draw the visual geometry {geometry.name!r}: Pinocchio loaded no "
            f"triangles from its mesh file {path}"
        )
    vertices, triangles = loaded
    vertices, triangles, material = simplify(
        vertices, triangles, np.zeros(len(triangles), dtype=np.int64), cell
    )
    return quantise(vertices, triangles, material, np.full((1, 4), np.nan))


def compact_mesh(geometry: pin.GeometryObject, cell: float = CELL) -> CompactMesh:
    """The small mesh of ``geometry``'s mesh file, from the cache when it holds it.

    Raises :class:`ModelLoadError` naming the geometry and the file when the file
    is missing or unreadable (or when it has no triangles to draw).
    """
    path = mesh_file(geometry)
    if path is None:
        raise ModelLoadError(f"the visual geometry {geometry.name!r} has no mesh file")
    try:
        content = path.read_bytes()
    except OSError as exc:
        raise ModelLoadError(
            f"cannot draw the visual geometry {geometry.name!r}: its mesh file {path} "
            f"cannot be read ({exc.strerror or exc}); reinstall the robot's description "
            "or fix the URDF's <mesh filename>"
        ) from exc
    key = _mesh_cache.cache_key(content, f"{path.suffix.lower()};cell={cell!r}")
    mesh = _mesh_cache.load(key)
    if mesh is None:
        mesh = make_compact(geometry, path, cell)
        _mesh_cache.store(key, mesh)
    return mesh


def _colour_int(rgba: np.ndarray) -> int:
    r, g, b = (round(255 * float(np.clip(c, 0.0, 1.0))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


class MeshObject(mg.Object):
    """A meshcat ``Mesh`` of a :class:`CompactMesh`: the materials' own colours, or
    ``rgba`` (0..1) where a material has none or ``override`` is set."""

    def __init__(self, mesh: CompactMesh, rgba: np.ndarray, override: bool = False) -> None:
        self.uuid = str(uuid.uuid1())
        self.mesh = mesh
        self.rgba = np.asarray(rgba, dtype=float)
        self.override = override

    def _materials(self) -> list[dict[str, Any]]:
        out = []
        for colour in self.mesh.colours:
            rgba = self.rgba if self.override or np.isnan(colour).any() else colour
            opacity = float(rgba[3]) if len(rgba) > 3 else 1.0
            material = mg.MeshPhongMaterial(color=_colour_int(rgba), opacity=opacity)
            out.append(material.lower({}))
        return out

    def lower(self) -> dict[str, Any]:
        mesh = self.mesh
        big = len(mesh.positions) > 0xFFFF
        index = mesh.triangles.astype(np.uint32 if big else np.uint16)
        geometry_id = str(uuid.uuid1())
        materials = self._materials()
        s, (x, y, z) = mesh.step, mesh.origin
        matrix = [s, 0.0, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0, 0.0, s, 0.0, x, y, z, 1.0]
        data: dict[str, Any] = {
            "attributes": {
                "position": {
                    "itemSize": 3,
                    "type": "Int16Array",
                    "array": umsgpack.Ext(_INT16, mesh.positions.astype("<i2").tobytes()),
                    "normalized": False,
                }
            },
            "index": {
                "itemSize": 1,
                "type": "Uint32Array" if big else "Uint16Array",
                "array": umsgpack.Ext(
                    _UINT32 if big else _UINT16, index.astype("<u4" if big else "<u2").tobytes()
                ),
            },
        }
        if len(materials) > 1:
            data["groups"] = [
                {"start": int(3 * first), "count": int(3 * count), "materialIndex": int(k)}
                for first, count, k in mesh.groups
            ]
        return {
            "metadata": {"version": 4.5, "type": "Object"},
            "geometries": [{"uuid": geometry_id, "type": "BufferGeometry", "data": data}],
            "materials": materials,
            "object": {
                "uuid": self.uuid,
                "type": "Mesh",
                "geometry": geometry_id,
                "material": [m["uuid"] for m in materials]
                if len(materials) > 1
                else materials[0]["uuid"],
                "matrix": matrix,
            },
        }
