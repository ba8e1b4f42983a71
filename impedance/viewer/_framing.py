"""How a run is framed: the face-on view of the task plane, the wall's
direction, the scene's size and the force arrow's scale.

meshcat's orbit camera always looks at the viewer's origin with the viewer's
+z up, so rather than moving the camera target (which meshcat 0.3.2's Python
API cannot do), the root ``/meshcat`` is placed by a rigid transform
(:meth:`ViewFrame.root_transform`) that maps the scene's centre to the
viewer's origin, "screen right" to +x, "screen up" to +z and "towards the
viewer" to -y; the camera sits on the viewer's -y axis.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_matrix
from ..errors import InvalidInputError
from ._primitives import unit

__all__ = [
    "AXES",
    "CAMERA_FOV_DEG",
    "SPATIAL_ELEVATION_DEG",
    "Framing",
    "ViewFrame",
    "frame_scene",
    "legend_text",
    "nice_scale",
    "plane_normal",
    "view_frame",
    "wall_direction",
]

AXES = {"x": 0, "y": 1, "z": 2}
CAMERA_FOV_DEG = 30.0
"""Vertical field of view set on meshcat's default camera [deg] (meshcat's own 75
exaggerates perspective in a face-on view)."""
SPATIAL_ELEVATION_DEG = 30.0
"""A spatial (three-axis) task is seen from this far above the side view [deg], so
that a path on a near-horizontal surface is an ellipse, not a line."""


@dataclass(frozen=True)
class ViewFrame:
    """How the scene faces the viewer. Vectors are unit vectors of the robot's world
    frame; lengths in metres."""

    right: np.ndarray
    """World direction shown to the right of the screen."""
    up: np.ndarray
    """World direction shown up the screen (against gravity when it lies in the plane)."""
    normal: np.ndarray
    """World direction towards the viewer (``right x up``)."""
    center: np.ndarray
    """World point at the centre of the view."""
    half_width: float
    """Half the width of the framed region [m]."""
    half_height: float
    """Half the height of the framed region [m]."""

    @property
    def rotation(self) -> np.ndarray:
        """Columns ``right, up, normal``: view coordinates to world."""
        return np.column_stack([self.right, self.up, self.normal])

    @property
    def distance(self) -> float:
        """Camera distance [m] that frames the region in a window at least as wide as high."""
        half = max(self.half_width, self.half_height)
        return half / math.tan(math.radians(CAMERA_FOV_DEG) / 2.0)

    def root_transform(self) -> np.ndarray:
        """The 4x4 placement of ``/meshcat`` in the viewer: world ``right`` to the
        viewer's +x, ``up`` to +z, ``normal`` to -y, ``center`` to the origin."""
        to_viewer = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
        R = to_viewer @ self.rotation.T
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = -R @ self.center
        return T


def view_frame(
    task_axes: tuple[str, ...], gravity: np.ndarray, elevation_deg: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(right, up, normal)`` world unit vectors of the face-on view, tilted
    ``elevation_deg`` about ``right`` (the viewer raised, looking down).

    With two task axes the view looks at their plane: ``up`` is minus gravity
    projected onto the plane (the second task axis if that is zero), ``right``
    the in-plane direction normal to ``up`` with a positive component along the
    task axis least aligned with ``up``. Otherwise ``up`` is minus gravity (world
    z if none) and ``right`` the world axis least aligned with it, made normal.
    ``normal = right x up`` points to the viewer. Paper: x-y with gravity -y gives
    right = x, up = y, viewer on +z.
    """
    axes = [np.eye(3)[AXES[a]] for a in task_axes]
    g = np.asarray(gravity, dtype=float)
    if len(axes) == 2:
        plane_normal = np.cross(axes[0], axes[1])
        up = unit(-(g - (g @ plane_normal) * plane_normal)) if np.any(g) else None
        if up is None:
            up = axes[1]
        candidates = axes
    else:
        up = unit(-g)
        if up is None:
            up = np.array([0.0, 0.0, 1.0])
        candidates = list(np.eye(3))
    pick = min(candidates, key=lambda a: abs(a @ up))
    right = unit(pick - (pick @ up) * up)
    assert right is not None  # the least aligned of two or three orthogonal axes
    normal = np.cross(right, up)
    if elevation_deg:
        c, s = math.cos(math.radians(elevation_deg)), math.sin(math.radians(elevation_deg))
        up, normal = c * up - s * normal, c * normal + s * up
    return right, up, normal


def plane_normal(environment: Mapping[str, Any], dim: int) -> np.ndarray | None:
    """The unit normal of a contact surface in task coordinates: the stiffest
    eigenvector of the result's contact stiffness ``K_e`` when one direction is
    much stiffer than the others (10 times), else ``None``."""
    try:
        K = as_matrix(environment.get("stiffness"), dim, "environment.stiffness")
        w, V = np.linalg.eigh(0.5 * (K + K.T))
    except (InvalidInputError, TypeError, ValueError, AttributeError, np.linalg.LinAlgError):
        return None
    if dim < 2 or not w[-1] > 10.0 * abs(w[-2]):
        return None
    return V[:, -1]


def wall_direction(
    environment: Mapping[str, Any],
    task_axes: tuple[str, ...],
    embed_vector: Any,
    view: tuple[np.ndarray, ...],
) -> np.ndarray:
    """The world unit vector along the constraint surface (the wall's long side),
    from the result's ``environment`` (the contact model's description).

    0. A plane's outward ``normal`` (a unilateral surface): the wall lies
       across it, in the view's plane.
    1. The rest trajectory's amplitude ``rest.amplitude`` when nonzero: the
       rest point moves along the surface (paper: (-0.1, -0.1), the line
       x - y + 0.25 = 0).
    2. Else, for an anisotropic stiffness ``K_e``, its softest eigenvector: the
       surface lies across the stiffest direction (the surface normal).
    3. Else screen right.

    With a single task axis the wall is across that axis (screen right or up,
    whichever is normal to it). ``embed_vector`` maps a task vector to the world.
    """
    right, up, _ = view
    if len(task_axes) == 1:
        axis = np.eye(3)[AXES[task_axes[0]]]
        return right if abs(right @ axis) < abs(up @ axis) else up
    rest = environment.get("rest", {}) if isinstance(environment, Mapping) else {}
    normal = environment.get("normal") if isinstance(environment, Mapping) else None
    if normal is not None:  # a plane: along the surface, in the view
        n = unit(embed_vector(np.asarray(normal, dtype=float)))
        across = None if n is None else unit(np.cross(view[2], n))
        if across is not None:
            return across
    try:
        amplitude = np.asarray(rest.get("amplitude"), dtype=float)
        d = unit(embed_vector(amplitude))
        if d is not None:
            return d
    except (TypeError, ValueError, AttributeError):
        pass
    try:
        K = as_matrix(environment.get("stiffness"), len(task_axes), "environment.stiffness")
        K = 0.5 * (K + K.T)
        w, V = np.linalg.eigh(K)
        if w[-1] - w[0] > 1e-9 * max(abs(w[-1]), 1.0):
            d = unit(embed_vector(V[:, 0]))
            if d is not None:
                return d
    except (InvalidInputError, TypeError, ValueError, AttributeError, np.linalg.LinAlgError):
        pass
    return right


def nice_scale(raw: float) -> float:
    """The largest 1, 2 or 5 x 10^k not above ``raw``."""
    exponent = math.floor(math.log10(raw))
    for mantissa in (5.0, 2.0, 1.0):
        value = mantissa * 10.0**exponent
        if value <= raw * (1 + 1e-12):
            return value
    return 10.0**exponent  # pragma: no cover - mantissa 1 always fits


def legend_text(force_scale: float) -> str:
    return f"force arrow: {force_scale:.6g} m per N"


@dataclass(frozen=True)
class Framing:
    """The view of a run and the sizes derived from it [m]."""

    view: ViewFrame
    reach: float
    """The scene's size: sets the marker, arrow and label sizes."""
    force_scale: float
    """Length of the force arrow per newton [m/N]."""
    label_height: float
    """Height of the legend label."""
    label_corner: tuple[float, float]
    """Lower-left corner of the legend, in view coordinates (right, up)."""
    depth: float
    """Mean distance of the scene's points along the view normal."""


def frame_scene(
    points: np.ndarray,
    arrow_base: np.ndarray,
    forces: np.ndarray,
    axes: tuple[np.ndarray, np.ndarray, np.ndarray],
    force_scale: float | None,
) -> Framing:
    """Frame ``points`` (k, 3) and the force arrows ``forces`` (j, 3) [N] drawn
    from ``arrow_base`` (j, 3), seen along ``axes = (right, up, normal)``.
    ``force_scale`` [m/N]: ``None`` picks a 1-2-5 value that makes the largest
    force about a third of the scene's size."""
    right, up, normal = axes
    uv = np.column_stack([points @ right, points @ up])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    size = float(max(hi - lo)) if len(uv) else 0.0
    reach = max(size, 0.05)
    if force_scale is None:
        f_max = float(np.max(np.linalg.norm(forces, axis=1))) if len(forces) else 0.0
        force_scale = nice_scale(reach / 3.0 / f_max) if f_max > 0 else 0.01
    tips = arrow_base + forces * force_scale
    uv = np.vstack([uv, np.column_stack([tips @ right, tips @ up])])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    margin = 0.06 * reach + 0.03
    label_height = 0.05 * reach
    lo, hi = lo - margin, hi + margin
    label_bottom = lo[1] - label_height
    lo[1] = label_bottom - 0.5 * margin
    mid = 0.5 * (lo + hi)
    depth = float(np.mean(points @ normal))
    view = ViewFrame(
        right=right,
        up=up,
        normal=normal,
        center=mid[0] * right + mid[1] * up + depth * normal,
        half_width=float(hi[0] - lo[0]) / 2.0,
        half_height=float(hi[1] - lo[1]) / 2.0,
    )
    corner = (float(lo[0] + 0.5 * margin), float(label_bottom))
    return Framing(view, reach, float(force_scale), label_height, corner, depth)
