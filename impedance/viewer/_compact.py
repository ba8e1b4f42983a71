"""What makes the recorded scene small: animation tracks as binary arrays, and each
mesh embedded once.

* :func:`compact_animation`: meshcat lowers an animation track as a list of
  ``{"time", "value"}`` maps (float64, with their keys spelt out each frame);
  three.js also reads a track as flat ``times`` and ``values`` arrays, which are
  sent here as float32 binary (three.js keeps tracks in float32 anyway). A track
  whose value never changes keeps its first and last keys.
* :func:`share_meshes`: a mesh whose geometry (vertices, indices, groups) is
  the same as an earlier node's (the Panda's two fingers are one file) is
  recorded with an empty geometry, and the pair (node, earlier node) listed;
  the player then gives the node the earlier node's three.js geometry.
"""

from __future__ import annotations

import hashlib
from typing import Any, NamedTuple

import numpy as np
import umsgpack

__all__ = ["TRACK_DTYPE", "SharedScene", "compact_animation", "share_meshes", "track_arrays"]

TRACK_DTYPE = np.float32
"""The type of the tracks' times and values (three.js's own)."""
_FLOAT32 = 0x17  # msgpack extension code of a Float32Array in meshcat's viewer
_SHARED_MIN_BYTES = 1024
"""Geometries with less binary data than this are not worth sharing."""


def _float32(values: np.ndarray) -> umsgpack.Ext:
    return umsgpack.Ext(_FLOAT32, np.ascontiguousarray(values, dtype="<f4").tobytes())


def _compact_track(track: dict[str, Any]) -> dict[str, Any]:
    keys = track.get("keys")
    if not isinstance(keys, list) or not keys:
        return track
    try:
        times = np.array([k["time"] for k in keys], dtype=float)
        values = np.array([np.ravel(k["value"]) for k in keys], dtype=float)
    except (KeyError, TypeError, ValueError):
        return track  # not numbers (a colour as a string?): leave it as meshcat made it
    if len(keys) > 2 and np.all(values == values[0]):
        times, values = times[[0, -1]], values[[0, -1]]
    out = {k: v for k, v in track.items() if k != "keys"}
    out["times"] = _float32(times)
    out["values"] = _float32(values.ravel())
    return out


def compact_animation(command: dict[str, Any]) -> dict[str, Any]:
    """A lowered ``set_animation`` command with every track's keys as float32
    ``times`` (frame numbers) and ``values`` arrays (in place; returned)."""
    for entry in command.get("animations", []):
        clip = entry.get("clip", {})
        clip["tracks"] = [_compact_track(t) for t in clip.get("tracks", [])]
    return command


def track_arrays(track: dict[str, Any], every_frame: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """A decoded track's ``(frames, values)``: (K,) frame numbers, (K, d) values, from
    either form (meshcat's keys or :func:`compact_animation`'s arrays). With
    ``every_frame`` the values at every frame from the first key's to the last's
    (a constant track's two keys become one value per frame)."""
    if "times" in track:
        frames = np.frombuffer(track["times"].data, dtype="<f4").astype(float)
        values = np.frombuffer(track["values"].data, dtype="<f4").astype(float)
        values = values.reshape(len(frames), -1)
    else:
        keys = track["keys"]
        frames = np.array([k["time"] for k in keys], dtype=float)
        values = np.array([np.ravel(k["value"]) for k in keys], dtype=float)
        values = values.reshape(len(keys), -1)
    if every_frame and len(frames):
        every = np.arange(round(frames[0]), round(frames[-1]) + 1, dtype=float)
        values = np.column_stack([np.interp(every, frames, column) for column in values.T])
        frames = every
    return frames, values


class SharedScene(NamedTuple):
    """Scene commands with each mesh geometry embedded once."""

    commands: list[bytes]
    """The commands, msgpack-encoded, in replay order."""
    shared: list[tuple[str, str]]
    """``(node path, path of the node whose geometry it takes)``."""


def _binary_bytes(value: Any) -> int:
    if isinstance(value, umsgpack.Ext):
        return len(value.data)
    if isinstance(value, dict):
        return sum(_binary_bytes(v) for v in value.values())
    if isinstance(value, list):
        return sum(_binary_bytes(v) for v in value)
    return 0


def _single_mesh_geometry(command: dict[str, Any]) -> dict[str, Any] | None:
    obj = command.get("object", {})
    geometries = obj.get("geometries", [])
    if obj.get("object", {}).get("type") != "Mesh" or len(geometries) != 1:
        return None
    geometry = geometries[0]
    if geometry.get("type") != "BufferGeometry":
        return None
    return geometry if _binary_bytes(geometry.get("data")) >= _SHARED_MIN_BYTES else None


def share_meshes(commands: list[bytes]) -> SharedScene:
    """``commands`` with every mesh geometry after its first copy emptied, and the
    list of nodes that take an earlier node's geometry."""
    first: dict[bytes, str] = {}
    out: list[bytes] = []
    shared: list[tuple[str, str]] = []
    for packed in commands:
        command = umsgpack.unpackb(packed)
        geometry = _single_mesh_geometry(command) if command.get("type") == "set_object" else None
        if geometry is None:
            out.append(packed)
            continue
        key = hashlib.sha256(umsgpack.packb(geometry["data"])).digest()
        path = command["path"]
        if key not in first:
            first[key] = path
            out.append(packed)
            continue
        geometry["data"] = {"attributes": {}}
        shared.append((path, first[key]))
        out.append(umsgpack.packb(command))
    return SharedScene(out, shared)
