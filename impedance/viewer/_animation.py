"""The scene's moving parts: one meshcat animation frame per ``1/fps`` of the
run, with the arm's geometry, the tip, the desired point, the wall and the
force arrow at the run's signals interpolated there. On a unilateral surface
the wall turns :data:`CONTACT_COLOR` in the frames that overlap a contact
interval (so a bounce shorter than a frame still shows)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from ._meshcat import Animation, meshcat
from ._nodes import WALL_GREY
from ._primitives import EPS, frame_with_y, pose, translation

__all__ = ["CONTACT_COLOR", "Frames", "animate", "frames_in_contact"]

CONTACT_COLOR = (0.90, 0.42, 0.08)
"""The wall's colour (RGB 0..1) while the tip touches it."""


_TINY = 1e-6
"""meshcat cannot scale to zero: the smallest scale drawn."""


@dataclass(frozen=True)
class Frames:
    """What each animation frame shows, world coordinates [m] and forces [N]."""

    q: np.ndarray
    """Joint positions at each frame, (K, n)."""
    desired: np.ndarray
    """The desired point ``r_d`` in the world, lifted towards the viewer, (K, 3)."""
    rest: np.ndarray
    """The wall's rest point ``r_e`` in the world, (K, 3)."""
    force: np.ndarray
    """The contact force in world axes, (K, 3)."""
    contact: np.ndarray | None = None
    """In contact during each frame (:func:`frames_in_contact`), (K,) bool; ``None``:
    a contact without events (the wall keeps its colour)."""
    marks: tuple[np.ndarray, np.ndarray] | None = None
    """On a curved surface, the contact point [m] and the outward normal at each
    frame, two (K, 3) arrays: the contact mark shows them in the frames in
    contact; ``None``: no mark."""


def frames_in_contact(times: np.ndarray, intervals: np.ndarray, fps: float) -> np.ndarray:
    """For each frame time [s], whether a contact interval ``[start, end]`` [s]
    overlaps the frame's slot ``[t - 1/(2 fps), t + 1/(2 fps)]``, (K,) bool."""
    half = 0.5 / fps
    spans = np.asarray(intervals, dtype=float).reshape(-1, 2)
    times = np.asarray(times, dtype=float)[:, None]
    return np.any((spans[:, 0] <= times + half) & (spans[:, 1] >= times - half), axis=1)


def _set_pose(frame: Any, transform: np.ndarray) -> None:
    """``frame.set_transform(transform)`` for a rigid ``transform``: the same position
    and quaternion tracks (x, y, z, w with w >= 0), the quaternion from Pinocchio
    instead of meshcat's eigen-decomposition (a third of the build's time). The
    node keeps the scale its first transform gave it (a mesh's ``meshScale``)."""
    xyzw = pin.Quaternion(transform[:3, :3]).coeffs()
    if xyzw[3] < 0.0:
        xyzw = -xyzw
    clip = frame.get_clip()
    clip.set_property(frame.current_frame, "position", "vector3", transform[:3, 3].tolist())
    clip.set_property(frame.current_frame, "quaternion", "quaternion", xyzw.tolist())


def animate(
    vis: meshcat.Visualizer,
    model: pin.Model,
    geometry: pin.GeometryModel,
    arm_nodes: dict[str, str],
    viz_names: dict[str, str],
    frame_id: int,
    frames: Frames,
    *,
    fps: float,
    lift: np.ndarray,
    force_scale: float,
    head_length: float,
    wall_rotation: np.ndarray,
    normal: np.ndarray,
    up: np.ndarray,
    arrow_to_tip: bool = False,
) -> Animation:
    """Record the animation into ``vis`` (played once, from the start) and return it.
    With ``arrow_to_tip`` the force arrow ends at the tip instead of starting there
    (a spatial task's tool would hide an arrow pushing into it)."""
    data, gdata = model.createData(), geometry.createData()
    ids = {name: geometry.getGeometryId(name) for name in arm_nodes}
    animation = Animation(default_framerate=fps)
    direction = up.copy()
    for k, q in enumerate(frames.q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        tip = data.oMf[frame_id].translation.copy()
        magnitude = float(np.linalg.norm(frames.force[k]))
        if magnitude > EPS:
            direction = frames.force[k] / magnitude
        length = magnitude * force_scale
        head = min(1.0, length / head_length)
        shaft = max(length - head_length, 0.0)
        with animation.at_frame(vis, k) as frame:
            for name, gid in ids.items():
                _set_pose(frame[viz_names[name]], gdata.oMg[gid].homogeneous)
            _set_pose(frame["tip"], translation(tip))
            _set_pose(frame["marker"], translation(frames.desired[k]))
            _set_pose(frame["wall"], pose(wall_rotation, frames.rest[k]))
            base = tip + lift - (length * direction if arrow_to_tip else 0.0)
            _set_pose(frame["force_arrow"], pose(frame_with_y(direction, normal), base))
            frame["force_arrow/shaft"].set_property(
                "scale", "vector3", [1.0, max(shaft, _TINY), 1.0]
            )
            frame["force_arrow/shaft"].set_property("position", "vector3", [0.0, shaft / 2, 0.0])
            h = max(head, _TINY)
            frame["force_arrow/head"].set_property("scale", "vector3", [h, h, h])
            frame["force_arrow/head"].set_property(
                "position", "vector3", [0.0, shaft + head * head_length / 2, 0.0]
            )
            if frames.contact is not None:
                color = CONTACT_COLOR if frames.contact[k] else WALL_GREY
                frame["wall/<object>"].set_property("material.color", "color", list(color))
            if frames.marks is not None:
                touching = frames.contact is None or bool(frames.contact[k])
                point, outward = frames.marks[0][k], frames.marks[1][k]
                _set_pose(frame["contact_mark"], pose(frame_with_y(outward, normal), point))
                size = 1.0 if touching else _TINY
                frame["contact_mark"].set_property("scale", "vector3", [size, size, size])
    vis.set_animation(animation, play=True, repetitions=1)
    return animation
