"""What an HTML player holds: :func:`player_stats` reads a page back.

For the tests and the benchmarks: the page's size, the size of meshcat's
viewer in it, how many scene commands it replays, how many mesh buffers it
embeds and their bytes, the animation's bytes, and the nodes that draw a
mesh embedded for another node.
"""

from __future__ import annotations

import base64
import json
import re
from typing import Any, NamedTuple

import numpy as np
import umsgpack

from ..errors import InvalidInputError

__all__ = ["MeshBuffer", "PlayerStats", "mesh_buffers", "player_stats"]

_COMMANDS = re.compile(r"var commands = \[\n(.*?)\n  \];", re.S)
_SHARED = re.compile(r"var shared = (\[.*?\]);\n")


class MeshBuffer(NamedTuple):
    """One mesh geometry embedded in a player."""

    path: str
    """The node that draws it, e.g. ``"/meshcat/arm/visuals/panda_link0_0"``."""
    n_vertices: int
    n_triangles: int
    n_bytes: int
    """Bytes of its binary arrays."""
    vertices: np.ndarray
    """Its vertices in the node's frame [m], (N, 3)."""
    colours: list[int]
    """Its materials' colours, 0xRRGGBB."""


class PlayerStats(NamedTuple):
    """The make-up of one HTML player (sizes in bytes of the page's UTF-8 text)."""

    n_bytes: int
    n_commands: int
    command_bytes: int
    """The scene commands as embedded (base64)."""
    mesh_bytes: int
    """The mesh buffers' binary arrays (before base64)."""
    animation_bytes: int
    """The ``set_animation`` command (msgpack, before base64)."""
    meshes: list[MeshBuffer]
    shared: list[tuple[str, str]]
    """``(node, node whose mesh it draws)``."""


def _array(entry: dict[str, Any], dtype: str) -> np.ndarray:
    return np.frombuffer(entry["array"].data, dtype=dtype)


_DTYPES = {"Int16Array": "<i2", "Uint16Array": "<u2", "Uint32Array": "<u4", "Float32Array": "<f4"}


def mesh_buffers(command: dict[str, Any]) -> list[MeshBuffer]:
    """The binary mesh geometries of one decoded ``set_object`` command (none for
    primitives, meshcat's own mesh files or an emptied shared geometry)."""
    obj = command.get("object", {})
    if obj.get("object", {}).get("type") != "Mesh":
        return []  # lines (the paths) and points carry binary arrays too
    matrix = np.array(obj.get("object", {}).get("matrix", np.eye(4).ravel()), float)
    transform = matrix.reshape(4, 4).T  # three.js matrices are column-major
    colours = [int(m.get("color", 0)) for m in obj.get("materials", [])]
    out = []
    for geometry in obj.get("geometries", []):
        data = geometry.get("data", {})
        position = data.get("attributes", {}).get("position")
        if not isinstance(position, dict) or not isinstance(position.get("array"), umsgpack.Ext):
            continue
        dtype = _DTYPES.get(str(position.get("type")))
        if dtype is None:
            continue
        local = _array(position, dtype).astype(float).reshape(-1, 3)
        vertices = local @ transform[:3, :3].T + transform[:3, 3]
        index = data.get("index")
        n_bytes = len(position["array"].data)
        if isinstance(index, dict) and isinstance(index.get("array"), umsgpack.Ext):
            n_triangles = len(index["array"].data) // np.dtype(_DTYPES[index["type"]]).itemsize // 3
            n_bytes += len(index["array"].data)
        else:
            n_triangles = len(vertices) // 3
        out.append(
            MeshBuffer(command["path"], len(vertices), n_triangles, n_bytes, vertices, colours)
        )
    return out


def player_stats(page: str) -> PlayerStats:
    """The make-up of the HTML player ``page`` (as :func:`~._recorder.player_html` writes it)."""
    if not isinstance(page, str):
        raise InvalidInputError(f"page: expected the player's HTML text, got {type(page).__name__}")
    block, shared = _COMMANDS.search(page), _SHARED.search(page)
    if block is None or shared is None:
        raise InvalidInputError("page: not an impedance HTML player (no scene commands in it)")
    lines = [line.strip().strip(",").strip('"') for line in block.group(1).splitlines()]
    lines = [line for line in lines if line]
    meshes: list[MeshBuffer] = []
    animation = 0
    for line in lines:
        packed = base64.b64decode(line)
        command = umsgpack.unpackb(packed)
        if command.get("type") == "set_animation":
            animation += len(packed)
        elif command.get("type") == "set_object":
            meshes.extend(mesh_buffers(command))
    return PlayerStats(
        n_bytes=len(page.encode()),
        n_commands=len(lines),
        command_bytes=sum(len(line) for line in lines),
        mesh_bytes=sum(m.n_bytes for m in meshes),
        animation_bytes=animation,
        meshes=meshes,
        shared=[(a, b) for a, b in json.loads(shared.group(1))],
    )
