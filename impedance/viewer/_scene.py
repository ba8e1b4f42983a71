"""The meshcat scene of one run: the arm from its URDF, the constraint, the paths,
the contact force, and their animation over the run.

Everything is drawn under the visualizer's root ``/meshcat`` in the robot's
world frame (metres). Nodes (paths relative to ``/meshcat``):

``arm/visuals/<geometry>``
    the URDF's visual geometry, through Pinocchio's ``MeshcatVisualizer``
    (``pin.buildGeomFromUrdf(..., pin.GeometryType.VISUAL)``), animated with
    the placements ``oMg`` of the run's ``q(t)``;
``tip``
    a small sphere on the end-effector frame (the task point ``r``), animated;
``trace``
    the tip's actual path over the whole run (a line strip, from ``q``);
``path``
    the desired path ``r_d`` over the whole run (a line strip);
``marker``
    a sphere at ``r_d(t)``, animated;

``wall``
    the constraint: a thin box through the rest point ``r_e(t)``, animated
    (see :func:`wall_direction` for its direction);
``force_arrow``
    the contact force ``f(t)`` on the tip: a group at the tip turned along
    ``f``, with a ``shaft`` (cylinder) and a ``head`` (cone) scaled so the
    arrow is ``force_scale * |f|`` long; the scale is written on ``legend``;
``legend``
    a text label ``"force arrow: <scale> m per N"`` below the scene.

``trace``, ``path``, ``marker`` and ``force_arrow`` are drawn a little
(:data:`OVERLAY_LIFT` of the scene's size) towards the viewer, so that the arm
does not hide them; ``tip`` and the arm are exact.

Task-space vectors (``r_d``, ``r_e``, ``f``) have only the task axes; the
other world coordinates of points are those of the tip at the first sample
(zero for the paper's planar arm), of forces zero.

The view (:class:`ViewFrame`) shows the task plane face-on with gravity down
the screen. meshcat's orbit camera always looks at the viewer's origin with the
viewer's +z up, so rather than moving the camera target (which meshcat 0.3.2's
Python API cannot do), the root ``/meshcat`` is placed by a rigid transform
that maps the scene's centre to the viewer's origin, "screen right" to +x,
"screen up" to +z and "towards the viewer" to -y; the camera sits on the
viewer's -y axis (``/Cameras/default`` identity, the camera object's position
``[0, 0, distance]`` in meshcat's ``rotated`` frame). ``/Grid`` and ``/Axes``
are moved along, so the grid lies behind the task plane and the axes mark the
robot's world origin and directions.
"""

from __future__ import annotations

import io
import math
import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from .._validate import as_matrix, as_number
from ..errors import ImpedanceError, InvalidInputError, ModelLoadError
from ..result import SimulationResult
from ..robot import RobotModel
from ._meshcat import Animation, meshcat, mg
from ._recorder import RecordingWindow

__all__ = [
    "DEFAULT_FPS",
    "NODE_NAMES",
    "Scene",
    "ViewFrame",
    "build_scene",
    "load_result",
    "view_frame",
    "wall_direction",
]

DEFAULT_FPS = 30.0
"""Frame rate [1/s] of the playback when none is given."""
MAX_FPS = 1000.0
"""Largest accepted frame rate [1/s]."""
MAX_FRAMES = 200_000
"""Largest number of animation frames (horizon x fps) accepted."""
MAX_LINE_POINTS = 4000
"""Line strips (``path``, ``trace``) keep at most this many points of the run."""

CAMERA_FOV_DEG = 30.0
"""Vertical field of view set on meshcat's default camera [deg] (meshcat's own 75
exaggerates perspective in a face-on view)."""

OVERLAY_LIFT = 0.05
"""The paths, the marker and the force arrow are drawn this fraction of the scene's
size towards the viewer, in front of the arm (the ``tip`` node is exact)."""

NODE_NAMES = ("arm", "tip", "trace", "path", "marker", "wall", "force_arrow", "legend")
"""The scene's nodes, relative to the visualizer's root ``/meshcat``."""

# Colours (RGB 0..1). Avoid the URDF's link colours (blue, orange) so each
# element can be told apart on screen.
_GREEN = (0.17, 0.63, 0.17)
_RED = (0.84, 0.15, 0.16)
_PURPLE = (0.58, 0.40, 0.74)
_WALL_GREY = (0.45, 0.45, 0.50)
_LEGEND_TEXT = (40, 40, 40)
_BACKGROUND_TOP = [0.98, 0.98, 0.98]
_BACKGROUND_BOTTOM = [0.82, 0.82, 0.84]

_AXES = {"x": 0, "y": 1, "z": 2}
_EPS = 1e-12
_FRONT_SIDE = 0  # three.js FrontSide


def _hex(rgb: tuple[float, float, float]) -> int:
    r, g, b = (round(255 * c) for c in rgb)
    return (r << 16) | (g << 8) | b


def _unit(v: np.ndarray) -> np.ndarray | None:
    n = float(np.linalg.norm(v))
    return v / n if n > _EPS else None


# ------------------------------------------------------------------ input
def load_result(result_or_dir: Any) -> SimulationResult:
    """``result_or_dir`` as a :class:`SimulationResult`: a result is returned as it
    is, a folder is read with :meth:`SimulationResult.load` (a path to the
    folder's ``result.npz`` or ``meta.json`` is taken as the folder).

    Raises :class:`InvalidInputError` for anything else, and
    :class:`~impedance.errors.OutputError` (from ``load``) for a folder that holds
    no result.
    """
    if isinstance(result_or_dir, SimulationResult):
        return result_or_dir
    if isinstance(result_or_dir, str | os.PathLike):
        path = Path(result_or_dir)
        if path.is_file() and path.name in ("result.npz", "meta.json"):
            path = path.parent
        return SimulationResult.load(path)
    raise InvalidInputError(
        "expected a SimulationResult or the folder of a saved result, got "
        f"{type(result_or_dir).__name__} {result_or_dir!r}"
    )


def check_fps(fps: Any) -> float:
    """``fps`` as a float in (0, :data:`MAX_FPS`], else :class:`InvalidInputError`."""
    return as_number(fps, "fps", low=0.0, strict_low=True, high=MAX_FPS, unit="frames per second")


def _check_force_scale(force_scale: Any) -> float | None:
    if force_scale is None:
        return None
    return as_number(force_scale, "force_scale", low=0.0, strict_low=True, unit="[m/N]")


def _robot_of(result: SimulationResult) -> tuple[RobotModel, Path]:
    """The run's robot (from its scenario's ``robot`` table) and its URDF."""
    from ..scenario import Scenario

    robot = result.scenario.get("robot")
    if not isinstance(robot, dict) or "urdf" not in robot:
        raise InvalidInputError(
            f"cannot draw this run: its scenario ({result.scenario.get('name', '?')!r}) does "
            "not name the robot's URDF (no robot.urdf); the viewer needs a run made from a "
            "scenario"
        )
    # Only robot.urdf is needed: not re-validating the whole scenario keeps results
    # saved under an older scenario schema viewable.
    try:
        urdf = Scenario(data=result.scenario).urdf_path()
    except (ImpedanceError, KeyError, TypeError) as exc:
        raise InvalidInputError(
            f"cannot draw this run: bad robot.urdf in its scenario: {exc}"
        ) from exc
    model = RobotModel.from_urdf(
        urdf,
        robot.get("frame", "tip"),
        robot.get("task_axes", list(result.task_axes)),
        robot.get("gravity"),
    )
    if model.nq != result.n_joints or model.task_dim != result.task_dim:
        raise InvalidInputError(
            f"cannot draw this run: its robot {urdf} has {model.nq} joints and "
            f"{model.task_dim} task axes, the run has {result.n_joints} and {result.task_dim}"
        )
    return model, urdf


# ------------------------------------------------------------------ geometry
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


def view_frame(task_axes: tuple[str, ...], gravity: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(right, up, normal)`` world unit vectors of the face-on view.

    With two task axes the view looks at their plane: ``up`` is minus gravity
    projected onto the plane (the second task axis if that is zero), ``right``
    the in-plane direction normal to ``up`` with a positive component along the
    task axis least aligned with ``up``. Otherwise ``up`` is minus gravity (world
    z if none) and ``right`` the world axis least aligned with it, made normal.
    ``normal = right x up`` points to the viewer. Paper: x-y with gravity -y gives
    right = x, up = y, viewer on +z.
    """
    axes = [np.eye(3)[_AXES[a]] for a in task_axes]
    g = np.asarray(gravity, dtype=float)
    if len(axes) == 2:
        plane_normal = np.cross(axes[0], axes[1])
        up = _unit(-(g - (g @ plane_normal) * plane_normal)) if np.any(g) else None
        if up is None:
            up = axes[1]
        candidates = axes
    else:
        up = _unit(-g)
        if up is None:
            up = np.array([0.0, 0.0, 1.0])
        candidates = list(np.eye(3))
    pick = min(candidates, key=lambda a: abs(a @ up))
    right = _unit(pick - (pick @ up) * up)
    assert right is not None  # the least aligned of two or three orthogonal axes
    normal = np.cross(right, up)
    return right, up, normal


def wall_direction(scenario: dict[str, Any], embed_vector: Any, view: tuple) -> np.ndarray:
    """The world unit vector along the constraint surface (the wall's long side).

    1. The rest trajectory's amplitude ``environment.rest.amplitude`` when nonzero:
       the rest point moves along the surface (paper: (-0.1, -0.1), the line
       x - y + 0.25 = 0).
    2. Else, for an anisotropic stiffness ``K_e``, its softest eigenvector: the
       surface lies across the stiffest direction (the surface normal).
    3. Else screen right.

    With a single task axis the wall is across that axis (screen right or up,
    whichever is normal to it). ``embed_vector`` maps a task vector to the world.
    """
    right, up, _ = view
    env = scenario.get("environment", {}) if isinstance(scenario, dict) else {}
    axes = scenario.get("robot", {}).get("task_axes", []) if isinstance(scenario, dict) else []
    if len(axes) == 1:
        axis = np.eye(3)[_AXES[axes[0]]]
        return right if abs(right @ axis) < abs(up @ axis) else up
    try:
        amplitude = np.asarray(env.get("rest", {}).get("amplitude"), dtype=float)
        d = _unit(embed_vector(amplitude))
        if d is not None:
            return d
    except (TypeError, ValueError):
        pass
    try:
        K = as_matrix(env.get("stiffness"), len(axes), "environment.stiffness")
        K = 0.5 * (K + K.T)
        w, V = np.linalg.eigh(K)
        if w[-1] - w[0] > 1e-9 * max(abs(w[-1]), 1.0):
            d = _unit(embed_vector(V[:, 0]))
            if d is not None:
                return d
    except (TypeError, ValueError, np.linalg.LinAlgError):
        pass
    return right


def _nice_scale(raw: float) -> float:
    """The largest 1, 2 or 5 x 10^k not above ``raw``."""
    exponent = math.floor(math.log10(raw))
    for mantissa in (5.0, 2.0, 1.0):
        value = mantissa * 10.0**exponent
        if value <= raw * (1 + 1e-12):
            return value
    return 10.0**exponent  # pragma: no cover - mantissa 1 always fits


def _legend_text(force_scale: float) -> str:
    return f"force arrow: {force_scale:.6g} m per N"


def _interp(t_new: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear interpolation of the columns of ``y`` (N, k) at ``t_new``."""
    if len(t) == 1:
        return np.repeat(y[:1], len(t_new), axis=0)
    return np.column_stack([np.interp(t_new, t, y[:, j]) for j in range(y.shape[1])])


def _translation(p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _frame_with_y(u: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """A rotation whose y column is ``u`` (meshcat cylinders lie along y)."""
    a = _unit(np.cross(u, normal))
    if a is None:
        a = _unit(np.cross(u, [1.0, 0.0, 0.0]))
        if a is None:
            a = _unit(np.cross(u, [0.0, 1.0, 0.0]))
    assert a is not None
    return np.column_stack([a, u, np.cross(a, u)])


class _Plane(mg.Geometry):
    """three.js ``PlaneGeometry`` (``width`` along x, ``height`` along y, facing +z);
    meshcat 0.3.2 has no class for it."""

    def __init__(self, width: float, height: float) -> None:
        super().__init__()
        self.width = width
        self.height = height

    def lower(self, object_data: Any) -> dict[str, Any]:
        return {
            "uuid": self.uuid,
            "type": "PlaneGeometry",
            "width": self.width,
            "height": self.height,
        }


def _line(points: np.ndarray, rgb: tuple[float, float, float]) -> mg.Line:
    return mg.Line(
        mg.PointsGeometry(np.ascontiguousarray(points.T, dtype=np.float32)),
        mg.LineBasicMaterial(color=_hex(rgb)),
    )


def _label_png(text: str, px: int = 64) -> tuple[bytes, float]:
    """``text`` rendered dark on transparent, as PNG bytes, and its width/height ratio."""
    from PIL import Image, ImageDraw, ImageFont

    try:
        font: Any = ImageFont.load_default(size=px)
    except (TypeError, OSError):  # pragma: no cover - Pillow without FreeType
        font = ImageFont.load_default()
    left, top, right, bottom = font.getbbox(text)
    pad = px // 4
    width, height = int(right - left) + 2 * pad, int(bottom - top) + 2 * pad
    image = Image.new("RGBA", (width, height), (255, 255, 255, 0))
    ImageDraw.Draw(image).text((pad - left, pad - top), text, font=font, fill=(*_LEGEND_TEXT, 255))
    out = io.BytesIO()
    image.save(out, format="PNG")
    return out.getvalue(), width / height


# ------------------------------------------------------------------- scene
@dataclass(eq=False)
class Scene:
    """A run drawn into a meshcat visualizer, with its animation.

    ``nodes`` maps each of :data:`NODE_NAMES` to its meshcat path (e.g.
    ``"wall" -> "/meshcat/wall"``); ``arm_nodes`` maps each URDF visual
    geometry (e.g. ``"tip_0"``) to its path. Frame ``k`` of the animation shows
    time ``frame_times[k]`` (``t[0] + k / fps``; the last one clipped to the
    run's end), with the run's signals linearly interpolated there
    (``q_frames`` holds ``q``).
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
    urdf: Path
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
        return _legend_text(self.force_scale)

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
    """
    result = load_result(result)
    fps = check_fps(fps)
    force_scale = _check_force_scale(force_scale)
    t = result.t
    n_frames = round((t[-1] - t[0]) * fps) + 1
    if n_frames > MAX_FRAMES:
        raise InvalidInputError(
            f"fps = {fps:g} over the run's {t[-1] - t[0]:g} s makes {n_frames} frames, more "
            f"than {MAX_FRAMES}; lower fps"
        )
    robot, urdf = _robot_of(result)
    if isinstance(window, meshcat.Visualizer):
        vis = window
    else:
        vis = meshcat.Visualizer(window=RecordingWindow() if window is None else window)

    model = robot.pin_model
    data = model.createData()
    try:
        gmodel = pin.buildGeomFromUrdf(
            model, str(urdf), pin.GeometryType.VISUAL, package_dirs=[str(urdf.parent)]
        )
    except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
        raise ModelLoadError(f"could not read the visual geometry of {urdf}: {exc}") from exc
    gdata = gmodel.createData()
    frame_id = model.getFrameId(robot.frame)
    rows = np.array([_AXES[a] for a in robot.task_axes])

    frame_times = np.minimum(t[0] + np.arange(n_frames) / fps, t[-1])
    q_frames = _interp(frame_times, t, result.q)
    r_d = _interp(frame_times, t, result.r_d)
    r_e = _interp(frame_times, t, result.r_e)
    f = _interp(frame_times, t, result.f)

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

    # --------------------------------------------------------- the view
    right, up, normal = view_frame(robot.task_axes, robot.gravity)
    stride = max(1, math.ceil(result.n_samples / MAX_LINE_POINTS))
    line_idx = np.unique(np.r_[np.arange(0, result.n_samples, stride), result.n_samples - 1])
    trace = np.array([tip_of(q) for q in result.q[line_idx]])
    path = np.array([embed(v) for v in result.r_d[line_idx]])
    rest = np.array([embed(v) for v in result.r_e[line_idx]])
    joints = []
    for q in q_frames:
        pin.forwardKinematics(model, data, q)
        joints.extend(oMi.translation.copy() for oMi in data.oMi)
    points = np.vstack([trace, path, rest, np.array(joints)])
    uv = np.column_stack([points @ right, points @ up])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    size = float(max(hi - lo)) if len(uv) else 0.0
    reach = max(size, 0.05)  # the scene's size [m]: sets marker, arrow and label sizes
    if force_scale is None:
        f_max = float(np.max(np.linalg.norm(result.f, axis=1)))
        force_scale = _nice_scale(reach / 3.0 / f_max) if f_max > 0 else 0.01
    arrow_tips = trace + np.array([embed_vector(v) for v in result.f[line_idx]]) * force_scale
    uv = np.vstack([uv, np.column_stack([arrow_tips @ right, arrow_tips @ up])])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    margin = 0.06 * reach + 0.03
    label_height = 0.05 * reach
    lo = lo - margin
    hi = hi + margin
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

    # ---------------------------------------------------- viewer set-up
    vis["/Background"].set_property("top_color", _BACKGROUND_TOP)
    vis["/Background"].set_property("bottom_color", _BACKGROUND_BOTTOM)
    root_T = view.root_transform()
    vis.set_transform(root_T)
    grid_T = _pose(view.rotation, -0.05 * reach * normal)
    vis["/Grid"].set_transform(root_T @ grid_T)
    vis["/Axes"].set_property("visible", False)  # its z axis would point at the camera
    vis["/Cameras/default"].set_transform(np.eye(4))
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", CAMERA_FOV_DEG)
    camera.set_property("position", [0.0, 0.0, view.distance])

    # --------------------------------------------------------------- arm
    from pinocchio.visualize import MeshcatVisualizer

    viz = MeshcatVisualizer(model, None, gmodel)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # get_image checks, unsupported shapes
        viz.initViewer(viewer=vis)
        viz.loadViewerModel(rootNodeName="arm")
    viz.display(q_frames[0])
    arm_nodes = {
        g.name: vis[viz.getViewerNodeName(g, pin.GeometryType.VISUAL)].path.lower()
        for g in gmodel.geometryObjects
    }

    # ------------------------------------------------------- static parts
    s = reach
    lift = OVERLAY_LIFT * s * normal
    vis["trace"].set_object(_line(trace + 1.1 * lift, _RED))  # over the desired path
    vis["path"].set_object(_line(path + lift, _GREEN))
    vis["tip"].set_object(mg.Sphere(0.008 * s), mg.MeshLambertMaterial(color=_hex(_RED)))
    vis["marker"].set_object(mg.Sphere(0.015 * s), mg.MeshLambertMaterial(color=_hex(_GREEN)))

    d = wall_direction(result.scenario, embed_vector, (right, up, normal))
    n_w = _unit(np.cross(normal, d))
    if n_w is None:
        n_w = _unit(up - (up @ d) * d)
        if n_w is None:
            n_w = _unit(right - (right @ d) * d)
    assert n_w is not None
    wall_R = np.column_stack([d, n_w, np.cross(d, n_w)])
    wall_length = 8.0 * max(view.half_width, view.half_height)  # past the view's edges
    vis["wall"].set_object(
        mg.Box([wall_length, 0.012 * s, 0.08 * s]),
        mg.MeshLambertMaterial(color=_hex(_WALL_GREY), opacity=0.55, transparent=True),
    )

    head_length, head_radius, shaft_radius = 0.05 * s, 0.018 * s, 0.006 * s
    arrow_material = mg.MeshLambertMaterial(color=_hex(_PURPLE))
    vis["force_arrow/shaft"].set_object(mg.Cylinder(1.0, shaft_radius), arrow_material)
    vis["force_arrow/head"].set_object(
        mg.Cylinder(head_length, radiusTop=0.0, radiusBottom=head_radius), arrow_material
    )

    legend = _legend_text(force_scale)
    png, aspect = _label_png(legend)
    label_w = label_height * aspect
    vis["legend"].set_object(
        mg.Mesh(
            _Plane(label_w, label_height),
            mg.MeshBasicMaterial(
                map=mg.ImageTexture(mg.PngImage(png)), transparent=True, side=_FRONT_SIDE
            ),
        )
    )
    label_center = (
        (lo[0] + 0.5 * margin + label_w / 2) * right
        + (label_bottom + label_height / 2) * up
        + depth * normal
    )
    vis["legend"].set_transform(_pose(view.rotation, label_center))

    # --------------------------------------------------------- animation
    animation = Animation(default_framerate=fps)
    geometry_ids = {name: gmodel.getGeometryId(name) for name in arm_nodes}
    arm_rel = {
        name: viz.getViewerNodeName(gmodel.geometryObjects[gid], pin.GeometryType.VISUAL)
        for name, gid in geometry_ids.items()
    }
    direction = up.copy()
    tiny = 1e-6
    for k, q in enumerate(q_frames):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pin.updateGeometryPlacements(model, data, gmodel, gdata)
        tip = data.oMf[frame_id].translation.copy()
        f3 = embed_vector(f[k])
        magnitude = float(np.linalg.norm(f3))
        if magnitude > _EPS:
            direction = f3 / magnitude
        length = magnitude * force_scale
        head = min(1.0, length / head_length)
        shaft = max(length - head_length, 0.0)
        with animation.at_frame(vis, k) as frame:
            for name, gid in geometry_ids.items():
                frame[arm_rel[name]].set_transform(gdata.oMg[gid].homogeneous)
            frame["tip"].set_transform(_translation(tip))
            frame["marker"].set_transform(_translation(embed(r_d[k]) + lift))
            frame["wall"].set_transform(_pose(wall_R, embed(r_e[k])))
            arrow_R = _frame_with_y(direction, normal)
            frame["force_arrow"].set_transform(_pose(arrow_R, tip + lift))
            frame["force_arrow/shaft"].set_property(
                "scale", "vector3", [1.0, max(shaft, tiny), 1.0]
            )
            frame["force_arrow/shaft"].set_property("position", "vector3", [0.0, shaft / 2, 0.0])
            h = max(head, tiny)
            frame["force_arrow/head"].set_property("scale", "vector3", [h, h, h])
            frame["force_arrow/head"].set_property(
                "position", "vector3", [0.0, shaft + head * head_length / 2, 0.0]
            )
    vis.set_animation(animation, play=True, repetitions=1)

    window = vis.window
    if isinstance(window, RecordingWindow):
        name = result.name
        window.title = f"impedance: {name}"
        window.caption = (
            f"{name}: {t[-1] - t[0]:g} s at {fps:g} fps"
            f"{'' if result.complete else ' (incomplete run)'}\n"
            "arm: URDF visuals; red: tip trace; green: desired path and r_d(t);\n"
            f"grey: constraint through r_e(t); purple: {legend}\n"
            "Open Controls > Animations to play, pause or scrub."
        )
    root = vis.path.lower()
    nodes = {name: f"{root}/{name}" for name in NODE_NAMES}
    return Scene(
        visualizer=vis,
        result=result,
        robot=robot,
        fps=fps,
        frame_times=frame_times,
        q_frames=q_frames,
        animation=animation,
        view=view,
        force_scale=force_scale,
        nodes=nodes,
        arm_nodes=arm_nodes,
        urdf=urdf,
        head_length=head_length,
    )
