"""The meshcat scene of one run: :func:`build_scene`, which frames the run
(:mod:`._framing`), draws its still parts (:mod:`._nodes`) and records its
animation (:mod:`._animation`), and the :class:`Scene` it returns.

Everything is drawn under the visualizer's root ``/meshcat`` in the robot's
world frame (metres). Task-space vectors (``r_d``, ``r_e``, ``f``) have only the
task axes; the other world coordinates of points are those of the tip at the
first sample (zero for the paper's planar arm), of forces zero. A spatial task
(three axes) is seen from above the side (:data:`SPATIAL_ELEVATION_DEG`), its
contact surface drawn as a translucent slab and its paths where they are. The robot is
the one the result records (:attr:`SimulationResult.robot
<impedance.results.result.SimulationResult.robot>`), the wall's direction
comes from its ``environment``: the viewer never reads the scenario.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError, ModelLoadError
from ..model.geometry import visual_geometry
from ..model.robot import RobotModel
from ..results.contact_frame import surface_geometry
from ..results.result import SimulationResult
from ._animation import Frames, animate, frames_in_contact
from ._framing import (
    AXES,
    SPATIAL_ELEVATION_DEG,
    ViewFrame,
    frame_scene,
    legend_text,
    plane_normal,
    view_frame,
    wall_direction,
)
from ._input import DEFAULT_FPS, check_force_scale, check_fps, load_result, robot_of
from ._meshcat import Animation, meshcat
from ._nodes import (
    NODE_NAMES,
    OVERLAY_LIFT,
    choose_palette,
    draw_arm,
    draw_arrow,
    draw_legend,
    draw_paths,
    draw_slab,
    draw_wall,
    set_up_view,
)
from ._primitives import interp
from ._recorder import RecordingWindow
from ._surface import contact_marks, draw_contact_mark, draw_surface, wall_offset

__all__ = ["MAX_FRAMES", "MAX_LINE_POINTS", "SLAB_THICKNESS", "Scene", "build_scene"]

MAX_FRAMES = 200_000
"""Largest number of animation frames (horizon x fps) accepted."""
MAX_LINE_POINTS = 4000
"""Line strips (``path``, ``trace``) keep at most this many points of the run."""
SLAB_THICKNESS = 0.01
"""Depth [m] of the slab drawn under a spatial task's contact surface."""


@dataclass(eq=False)
class Scene:
    """A run drawn into a meshcat visualizer, with its animation.

    ``nodes`` maps each of :data:`NODE_NAMES` to its meshcat path (e.g.
    ``"wall" -> "/meshcat/wall"``); ``arm_nodes`` maps each visual geometry
    (e.g. ``"tip_0"``) to its path. Frame ``k`` of the animation shows time
    ``frame_times[k]`` (``t[0] + k / fps``; the last one clipped to the run's
    end), with the run's signals linearly interpolated there (``q_frames``
    holds ``q``).
    """

    visualizer: meshcat.Visualizer
    result: SimulationResult
    robot: RobotModel
    fps: float
    frame_times: np.ndarray
    q_frames: np.ndarray
    animation: Animation
    view: ViewFrame
    force_scale: float
    """Length of the force arrow per newton [m/N]."""
    nodes: dict[str, str]
    arm_nodes: dict[str, str]
    head_length: float
    """Length of the force arrow's head [m]."""

    @property
    def window(self) -> Any:
        """The visualizer's window (a :class:`RecordingWindow` unless given)."""
        return self.visualizer.window

    @property
    def n_frames(self) -> int:
        """Number of animation frames."""
        return len(self.frame_times)

    @property
    def duration(self) -> float:
        """Length of the animation [s]: the time of its last frame, ``(n_frames - 1) / fps``."""
        return (self.n_frames - 1) / self.fps

    @property
    def legend(self) -> str:
        """The text of the legend label."""
        return legend_text(self.force_scale)

    def html(self) -> str:
        """The self-contained HTML player (needs the default recording window)."""
        if not isinstance(self.window, RecordingWindow):
            raise InvalidInputError("Scene.html() needs a scene built on a RecordingWindow")
        return self.visualizer.static_html()


def build_scene(
    result: SimulationResult | str | os.PathLike[str],
    window: Any = None,
    *,
    fps: float = DEFAULT_FPS,
    force_scale: float | None = None,
) -> Scene:
    """Draw a run into meshcat and send its animation.

    ``result`` is a :class:`SimulationResult` or a result folder. ``window`` is
    where meshcat commands go: ``None`` for an in-process
    :class:`RecordingWindow` (no server, no port), a meshcat window object
    (anything with ``send(command)``), or a ``meshcat.Visualizer``. ``fps`` is
    the animation's frame rate (frames at ``round(t * fps)``, so it lasts the
    run's horizon); ``force_scale`` the force arrow's length per newton [m/N]
    (default: a 1-2-5 value that makes the largest force about a third of the
    scene's height).

    Raises :class:`~impedance.errors.ModelLoadError` naming the file when a mesh
    file of the robot's visual geometry is missing or unreadable (a robot drawn
    with primitives only, like the paper's arm, needs none).
    """
    result = load_result(result)
    fps = check_fps(fps)
    force_scale = check_force_scale(force_scale)
    t = result.t
    n_frames = round((t[-1] - t[0]) * fps) + 1
    if n_frames > MAX_FRAMES:
        raise InvalidInputError(
            f"fps = {fps:g} over the run's {t[-1] - t[0]:g} s makes {n_frames} frames, more "
            f"than {MAX_FRAMES}; lower fps"
        )
    robot = robot_of(result)
    model = robot.pin_model
    try:
        geometry = visual_geometry(result.robot, model)  # type: ignore[arg-type]
    except ModelLoadError as exc:
        raise ModelLoadError(
            f"cannot draw {result.name!r}: {exc} (the robot's mesh files must be where its "
            "description names them)"
        ) from exc
    if isinstance(window, meshcat.Visualizer):
        vis = window
    else:
        vis = meshcat.Visualizer(window=RecordingWindow() if window is None else window)

    data = model.createData()
    frame_id = model.getFrameId(robot.frame)
    rows = np.array([AXES[a] for a in robot.task_axes])
    frame_times = np.minimum(t[0] + np.arange(n_frames) / fps, t[-1])
    q_frames = interp(frame_times, t, result.q)

    def tip_of(q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[frame_id].translation.copy()

    base = tip_of(result.q[0])

    def embed(v: np.ndarray) -> np.ndarray:
        p = base.copy()
        p[rows] = v
        return p

    def embed_vector(v: np.ndarray) -> np.ndarray:
        out = np.zeros(3)
        out[rows] = v
        return out

    spatial = len(robot.task_axes) == 3
    axes = view_frame(robot.task_axes, robot.gravity, SPATIAL_ELEVATION_DEG if spatial else 0.0)
    stride = max(1, math.ceil(result.n_samples / MAX_LINE_POINTS))
    line_idx = np.unique(np.r_[np.arange(0, result.n_samples, stride), result.n_samples - 1])
    trace = np.array([tip_of(q) for q in result.q[line_idx]])
    path = np.array([embed(v) for v in result.r_d[line_idx]])
    rest = np.array([embed(v) for v in result.r_e[line_idx]])
    joints: list[np.ndarray] = []
    for q in q_frames:
        pin.forwardKinematics(model, data, q)
        joints.extend(oMi.translation.copy() for oMi in data.oMi)
    if spatial:  # the meshes reach well past the joints: frame their bounding boxes
        joints.extend(_mesh_corners(model, geometry, q_frames[:: max(1, len(q_frames) // 8)]))
    points = np.vstack([trace, path, rest, np.array(joints)])
    forces = np.array([embed_vector(v) for v in result.f[line_idx]])
    framing = frame_scene(points, trace, forces, axes, force_scale)
    view, reach = framing.view, framing.reach
    lift = (0.0 if spatial else OVERLAY_LIFT * reach) * view.normal

    set_up_view(vis, framing)
    viz, arm_nodes = draw_arm(vis, model, geometry, q_frames[0])
    palette = choose_palette(g.meshColor for g in geometry.geometryObjects)
    draw_paths(vis, trace, path, reach, lift, palette)
    curved = surface_geometry(result.environment) if spatial else None
    surface = plane_normal(result.environment, len(rows)) if spatial else None
    marks = None
    if curved is not None:  # a shape of coal geometry, in its pose, and the contact mark
        wall_rotation = draw_surface(vis, curved)
        wall_at = np.repeat(wall_offset(curved)[rows][None, :], len(frame_times), axis=0)
        draw_contact_mark(vis, reach, palette.rgb("force"))
        marks = contact_marks(curved, interp(frame_times, t, result.r))
    elif surface is None:
        direction = wall_direction(result.environment, robot.task_axes, embed_vector, axes)
        wall_rotation = draw_wall(vis, direction, framing)
        wall_at = interp(frame_times, t, result.r_e)
    else:  # a slab under the surface, through the centre of the rest path, still
        normal = embed_vector(surface)
        extent = float(np.max(np.ptp(rest, axis=0)))
        size = max(3.0 * extent, 0.25 * reach)
        wall_rotation = draw_slab(vis, normal, size, SLAB_THICKNESS)
        centre = rest.mean(axis=0) - 0.5 * SLAB_THICKNESS * normal
        wall_at = np.repeat(centre[rows][None, :], len(frame_times), axis=0)
    head_length = draw_arrow(vis, reach, palette)
    legend = draw_legend(vis, framing)

    frames = Frames(
        q=q_frames,
        desired=np.array([embed(v) for v in interp(frame_times, t, result.r_d)]) + lift,
        rest=np.array([embed(v) for v in wall_at]),
        force=np.array([embed_vector(v) for v in interp(frame_times, t, result.f)]),
        contact=None
        if result.contact_intervals is None
        else frames_in_contact(frame_times, result.contact_intervals, fps),
        marks=marks,
    )
    viz_names = {
        g.name: viz.getViewerNodeName(g, pin.GeometryType.VISUAL) for g in geometry.geometryObjects
    }
    animation = animate(
        vis,
        model,
        geometry,
        arm_nodes,
        viz_names,
        frame_id,
        frames,
        fps=fps,
        lift=lift,
        force_scale=framing.force_scale,
        head_length=head_length,
        wall_rotation=wall_rotation,
        normal=view.normal,
        up=view.up,
        arrow_to_tip=spatial,
    )

    if isinstance(vis.window, RecordingWindow):
        name = result.name
        vis.window.title = f"impedance: {name}"
        vis.window.time_origin = float(t[0])
        vis.window.caption = (
            f"{name}: {t[-1] - t[0]:g} s at {fps:g} fps"
            f"{'' if result.complete else ' (incomplete run)'}\n"
            f"arm: visual geometry; {palette.trace}: tip trace; "
            f"{palette.desired}: desired path and r_d(t);\n"
            f"grey: constraint through r_e(t); {palette.force}: {legend}\n"
            "Open Controls > Animations to play, pause or scrub."
        )
    root = vis.path.lower()
    return Scene(
        visualizer=vis,
        result=result,
        robot=robot,
        fps=fps,
        frame_times=frame_times,
        q_frames=q_frames,
        animation=animation,
        view=view,
        force_scale=framing.force_scale,
        nodes={
            name: f"{root}/{name}"
            for name in NODE_NAMES + (("contact_mark",) if marks is not None else ())
        },
        arm_nodes=arm_nodes,
        head_length=head_length,
    )


def _mesh_corners(
    model: pin.Model, geometry: pin.GeometryModel, postures: np.ndarray
) -> list[np.ndarray]:
    """The world corners of every mesh's bounding box at each of ``postures``."""
    data, gdata = model.createData(), geometry.createData()
    boxes = []
    for g in geometry.geometryObjects:
        shape = g.geometry
        if not hasattr(shape, "computeLocalAABB"):
            continue
        shape.computeLocalAABB()
        lo, hi = shape.aabb_local.min_ * g.meshScale, shape.aabb_local.max_ * g.meshScale
        corners = np.array(
            [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
        )
        boxes.append((geometry.getGeometryId(g.name), corners))
    out: list[np.ndarray] = []
    for q in postures:
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        for gid, corners in boxes:
            placement = gdata.oMg[gid]
            out.extend(corners @ placement.rotation.T + placement.translation)
    return out
