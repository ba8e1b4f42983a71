"""The triangles of a COLLADA (``.dae``) file and the colour of each: :func:`read_collada`.

Enough of COLLADA 1.4/1.5 for the robots' visual meshes (example-robot-data's
Panda and UR5): the visual scene's node tree (``matrix``, ``translate``,
``rotate``, ``scale``, ``instance_node``), ``instance_geometry`` with its
``bind_material``, meshes of ``triangles``, ``polylist`` or ``polygons``
(polygons split into fans), and each material's diffuse colour (an effect's
``phong``, ``blinn``, ``lambert`` or ``constant``; a textured one has none).
The positions are in the file's own axes scaled to metres (``asset/unit``),
as Pinocchio's mesh loader reads them; the caller checks the two agree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelLoadError

__all__ = ["ColladaMesh", "read_collada"]

_PROFILES = ("phong", "blinn", "lambert", "constant")


@dataclass(frozen=True)
class ColladaMesh:
    """A COLLADA file's triangles in one mesh."""

    vertices: np.ndarray
    """Positions [m], (N, 3) float64."""
    triangles: np.ndarray
    """Vertex indices, (M, 3) int64, counter-clockwise seen from outside."""
    material: np.ndarray
    """Index into ``colours`` of each triangle, (M,) int64."""
    colours: np.ndarray
    """RGBA (0..1) of each material, (K, 4); NaN where the file gives none (a texture)."""


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(element: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in element if _local(c.tag) == name]


def _child(element: ET.Element | None, name: str) -> ET.Element | None:
    if element is None:
        return None
    return next((c for c in element if _local(c.tag) == name), None)


def _floats(text: str | None) -> np.ndarray:
    return np.array((text or "").split(), dtype=float)


def _ints(text: str | None) -> np.ndarray:
    return np.array((text or "").split(), dtype=np.int64)


def _ref(url: str | None) -> str:
    return (url or "").lstrip("#")


def _rotation(axis_angle: np.ndarray) -> np.ndarray:
    x, y, z, degrees = axis_angle
    n = np.linalg.norm([x, y, z])
    out = np.eye(4)
    if n == 0.0:
        return out
    x, y, z = x / n, y / n, z / n
    a = np.radians(degrees)
    c, s, t = np.cos(a), np.sin(a), 1.0 - np.cos(a)
    out[:3, :3] = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
    return out


def _node_transform(node: ET.Element) -> np.ndarray:
    """The node's local transform, its transform elements applied in order."""
    out = np.eye(4)
    for element in node:
        kind = _local(element.tag)
        if kind == "matrix":
            out = out @ _floats(element.text).reshape(4, 4)
        elif kind == "translate":
            step = np.eye(4)
            step[:3, 3] = _floats(element.text)
            out = out @ step
        elif kind == "rotate":
            out = out @ _rotation(_floats(element.text))
        elif kind == "scale":
            out = out @ np.diag(np.r_[_floats(element.text), 1.0])
    return out


def _triangulate(primitive: ET.Element, kind: str, offset: int, stride: int) -> np.ndarray:
    """A primitive's triangles (vertex indices, (M, 3)); polygons split into fans."""
    if kind == "polygons":
        polygons = [_ints(p.text)[offset::stride] for p in _children(primitive, "p")]
    else:
        corners = _ints(_child(primitive, "p").text)[offset::stride]  # type: ignore[union-attr]
        if kind == "triangles":
            return corners[: len(corners) // 3 * 3].reshape(-1, 3)
        counts = _ints(_child(primitive, "vcount").text)  # type: ignore[union-attr]
        if len(counts) and np.all(counts == 3) and 3 * len(counts) == len(corners):
            return corners.reshape(-1, 3)
        polygons = np.split(corners, np.cumsum(counts)[:-1]) if len(counts) else []
    fans = [
        np.column_stack([np.full(len(p) - 2, p[0]), p[1:-1], p[2:]])
        for p in polygons
        if len(p) >= 3
    ]
    return np.vstack(fans) if fans else np.zeros((0, 3), dtype=np.int64)


class _Reader:
    def __init__(self, root: ET.Element) -> None:
        self.by_id = {e.get("id"): e for e in root.iter() if e.get("id") is not None}
        unit = _child(_child(root, "asset"), "unit")
        self.metres = float(unit.get("meter", "1")) if unit is not None else 1.0
        self.vertices: list[np.ndarray] = []
        self.triangles: list[np.ndarray] = []
        self.material: list[np.ndarray] = []
        self.colour_of: dict[str, int] = {}
        self.colours: list[tuple[float, float, float, float]] = []
        self.n_vertices = 0

    def colour(self, material_id: str) -> int:
        """The index of material ``material_id``'s colour (NaN when it has none)."""
        if material_id not in self.colour_of:
            rgba = (np.nan,) * 4
            material = self.by_id.get(material_id)
            effect = self.by_id.get(_ref(_child(material, "instance_effect").get("url")))  # type: ignore[union-attr]
            technique = _child(_child(effect, "profile_COMMON"), "technique")
            for profile in _PROFILES:
                shading = _child(technique, profile)
                colour = _child(
                    _child(shading, "diffuse" if profile != "constant" else "emission"), "color"
                )
                if colour is not None:
                    values = _floats(colour.text)
                    rgba = tuple(float(v) for v in np.r_[values, 1.0, 1.0, 1.0, 1.0][:4])  # type: ignore[assignment]
                    break
            self.colour_of[material_id] = len(self.colours)
            self.colours.append(rgba)
        return self.colour_of[material_id]

    def source(self, source_id: str) -> np.ndarray:
        source = self.by_id[source_id]
        if _local(source.tag) == "vertices":
            position = next(
                i for i in _children(source, "input") if i.get("semantic") == "POSITION"
            )
            return self.source(_ref(position.get("source")))
        values = _floats(_child(source, "float_array").text)  # type: ignore[union-attr]
        accessor = _child(_child(source, "technique_common"), "accessor")
        stride = int(accessor.get("stride", "3")) if accessor is not None else 3
        return values[: len(values) // stride * stride].reshape(-1, stride)[:, :3]

    def geometry(self, geometry: ET.Element, transform: np.ndarray, bound: dict[str, str]) -> None:
        mesh = _child(geometry, "mesh")
        if mesh is None:
            return
        for primitive in mesh:
            kind = _local(primitive.tag)
            if kind not in ("triangles", "polylist", "polygons"):
                continue
            inputs = _children(primitive, "input")
            stride = 1 + max(int(i.get("offset", "0")) for i in inputs)
            vertex = next(i for i in inputs if i.get("semantic") == "VERTEX")
            offset = int(vertex.get("offset", "0"))
            positions = self.source(_ref(vertex.get("source")))
            triangles = _triangulate(primitive, kind, offset, stride)
            if not len(triangles):
                continue
            symbol = primitive.get("material", "")
            colour = self.colour(bound.get(symbol, symbol))
            world = positions @ transform[:3, :3].T + transform[:3, 3]
            self.vertices.append(world * self.metres)
            self.triangles.append(triangles + self.n_vertices)
            self.material.append(np.full(len(triangles), colour))
            self.n_vertices += len(positions)

    def node(self, node: ET.Element, parent: np.ndarray, depth: int = 0) -> None:
        if depth > 64:
            raise ValueError("nodes nested more than 64 deep (a cycle of instance_node?)")
        transform = parent @ _node_transform(node)
        for element in node:
            kind = _local(element.tag)
            if kind == "node":
                self.node(element, transform, depth + 1)
            elif kind == "instance_node":
                self.node(self.by_id[_ref(element.get("url"))], transform, depth + 1)
            elif kind == "instance_geometry":
                bound = {
                    m.get("symbol", ""): _ref(m.get("target"))
                    for m in element.iter()
                    if _local(m.tag) == "instance_material"
                }
                self.geometry(self.by_id[_ref(element.get("url"))], transform, bound)


def read_collada(path: str | Path) -> ColladaMesh:
    """The triangles of the COLLADA file ``path``, each with its material's colour.

    Raises :class:`ModelLoadError` naming the file when it cannot be read or holds
    no triangles.
    """
    try:
        root = ET.parse(path).getroot()
        reader = _Reader(root)
        scene = _child(_child(root, "scene"), "instance_visual_scene")
        if scene is not None:
            visual = reader.by_id[_ref(scene.get("url"))]
        else:
            library = _child(root, "library_visual_scenes")
            visual = _children(library, "visual_scene")[0]  # type: ignore[arg-type]
        for node in _children(visual, "node"):
            reader.node(node, np.eye(4))
    except (OSError, ET.ParseError, KeyError, IndexError, ValueError, AttributeError) as exc:
        raise ModelLoadError(f"cannot read the COLLADA mesh {path}: {exc!r}") from exc
    if not reader.triangles:
        raise ModelLoadError(f"the COLLADA mesh {path} holds no triangles")
    triangles = np.vstack(reader.triangles)
    vertices = np.vstack(reader.vertices)
    if triangles.min() < 0 or triangles.max() >= len(vertices):
        raise ModelLoadError(f"the COLLADA mesh {path} indexes vertices it does not have")
    return ColladaMesh(
        vertices=vertices,
        triangles=triangles,
        material=np.concatenate(reader.material),
        colours=np.array(reader.colours, dtype=float).reshape(-1, 4),
    )
