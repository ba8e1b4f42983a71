"""The cache of simplified meshes: one ``.npz`` per mesh file and settings.

The folder is ``$IMPEDANCE_CACHE_DIR/meshes`` when that variable is set, else
``$XDG_CACHE_HOME/impedance/meshes``, else ``~/.cache/impedance/meshes``
(:func:`cache_dir`). An entry is named by the SHA-256 of the mesh file's bytes
and the settings that made it (:func:`cache_key`), so an edited file or a new
setting makes a new entry and nothing is ever stale. The cache only saves
time: a folder that cannot be made or written, or an entry that cannot be read
or does not hold a valid mesh, is passed over and the mesh made again
(:func:`load` returns ``None``, :func:`store` returns ``False``).
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from ._mesh_simplify import CompactMesh

__all__ = ["cache_dir", "cache_key", "load", "store"]

FORMAT = 1
"""Version of the entries' layout (part of every key)."""


def cache_dir() -> Path:
    """The folder of the mesh cache (not created here)."""
    own = os.environ.get("IMPEDANCE_CACHE_DIR")
    if own:
        return Path(own) / "meshes"
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "impedance" / "meshes"


def cache_key(content: bytes, settings: str) -> str:
    """The entry name of a mesh file's ``content`` made with ``settings``."""
    digest = hashlib.sha256()
    digest.update(f"impedance-mesh/{FORMAT}/{settings}\n".encode())
    digest.update(content)
    return digest.hexdigest()


def _entry(key: str) -> Path:
    return cache_dir() / f"{key}.npz"


def _valid(mesh: CompactMesh) -> bool:
    n, m = len(mesh.positions), len(mesh.triangles)
    groups = mesh.groups
    return (
        mesh.positions.ndim == 2
        and mesh.positions.shape[1] == 3
        and mesh.triangles.ndim == 2
        and mesh.triangles.shape[1] == 3
        and n > 0
        and m > 0
        and int(mesh.triangles.max()) < n
        and groups.ndim == 2
        and groups.shape[1] == 3
        and int(groups[:, 1].sum()) == m
        and bool(np.all(groups[:, 2] >= 0))
        and bool(np.all(groups[:, 2] < len(mesh.colours)))
        and mesh.colours.ndim == 2
        and mesh.colours.shape[1] == 4
        and mesh.origin.shape == (3,)
        and np.isfinite(mesh.step)
        and mesh.step > 0.0
        and bool(np.all(np.isfinite(mesh.origin)))
    )


def load(key: str) -> CompactMesh | None:
    """The cached mesh of ``key``, or ``None`` (absent, unreadable or invalid)."""
    try:
        with np.load(_entry(key), allow_pickle=False) as data:
            mesh = CompactMesh(
                positions=data["positions"].astype(np.int16, copy=False),
                triangles=data["triangles"].astype(np.uint32, copy=False),
                groups=data["groups"].astype(np.int64, copy=False),
                colours=data["colours"].astype(float, copy=False),
                origin=data["origin"].astype(float, copy=False),
                step=float(data["step"]),
            )
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile):
        return None
    return mesh if _valid(mesh) else None


def store(key: str, mesh: CompactMesh) -> bool:
    """Write ``mesh`` under ``key`` (atomically); whether it was written."""
    target = _entry(key)
    tmp: str | None = None
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".tmp-", suffix=".npz")
        with os.fdopen(fd, "wb") as fh:
            np.savez(
                fh,
                positions=mesh.positions,
                triangles=mesh.triangles,
                groups=mesh.groups,
                colours=mesh.colours,
                origin=mesh.origin,
                step=np.float64(mesh.step),
            )
        os.replace(tmp, target)
        tmp = None
        return True
    except OSError:
        return False
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
