"""The scene's still parts: background, camera, grid, the arm from its visual
geometry, the paths, the markers, the wall, the force arrow and the legend.

Nodes (paths relative to the visualizer's root ``/meshcat``):

``arm/visuals/<geometry>``
    the robot's visual geometry, through Pinocchio's ``MeshcatVisualizer``
    (:class:`CompactVisualizer`: a mesh file is drawn simplified and binary,
    :mod:`._meshes`);
``tip``
    a small sphere on the end-effector frame (the task point ``r``);
``trace``
    the tip's actual path over the whole run (a line strip);
``path``
    the desired path ``r_d`` over the whole run (a line strip);
``marker``
    a sphere at ``r_d(t)``;
``wall``
    the constraint: a thin box through the rest point ``r_e(t)``; for a
    spatial (three-axis) task with a contact surface, a translucent slab whose
    top face is the surface (through the rest path's centre, normal to the
    stiffest direction of ``K_e``), still;
``force_arrow``
    the contact force ``f(t)`` on the tip: a ``shaft`` (cylinder) and a
    ``head`` (cone), scaled so the arrow is ``force_scale * |f|`` long;
``legend``
    a text label ``"force arrow: <scale> m per N"`` below the scene.

``trace``, ``path``, ``marker`` and ``force_arrow`` are drawn a little
(:data:`OVERLAY_LIFT` of the scene's size) towards the viewer, so that the
arm does not hide them; ``tip`` and the arm are exact.

Their colours are chosen against the robot's own (:func:`choose_palette`):
the tip's trace is red, the desired path green and the force purple unless
the robot has a link of that hue (example-robot-data's double pendulum has a
red, a green and a blue link), and the caption names the colours drawn.
"""

from __future__ import annotations

import colorsys
import warnings
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from ._framing import CAMERA_FOV_DEG, Framing, legend_text
from ._meshcat import MeshcatVisualizer, meshcat, mg
from ._meshes import MeshObject, compact_mesh, mesh_file
from ._primitives import Plane, hex_color, label_png, line, pose, unit

__all__ = [
    "NODE_NAMES",
    "OVERLAY_LIFT",
    "CompactVisualizer",
    "Palette",
    "choose_palette",
    "draw_arm",
    "draw_arrow",
    "draw_legend",
    "draw_paths",
    "draw_slab",
    "draw_wall",
    "set_up_view",
]

NODE_NAMES = ("arm", "tip", "trace", "path", "marker", "wall", "force_arrow", "legend")
"""The scene's nodes, relative to the visualizer's root ``/meshcat``."""

OVERLAY_LIFT = 0.05
"""The paths, the marker and the force arrow are drawn this fraction of the scene's
size towards the viewer, in front of the arm (the ``tip`` node is exact)."""

# Colours (RGB 0..1), by the name the caption gives them. The first choice of
# each role avoids the paper arm's link colours (blue, orange).
RGB = tuple[float, float, float]
GREEN: RGB = (0.17, 0.63, 0.17)
RED: RGB = (0.84, 0.15, 0.16)
PURPLE: RGB = (0.58, 0.40, 0.74)
COLOURS: dict[str, RGB] = {
    "red": RED,
    "green": GREEN,
    "purple": PURPLE,
    "magenta": (0.85, 0.10, 0.75),
    "cyan": (0.05, 0.75, 0.80),
    "gold": (0.90, 0.70, 0.05),
    "black": (0.08, 0.08, 0.08),
}
CHOICES = {
    "trace": ("red", "magenta", "gold", "black"),
    "desired": ("green", "cyan", "gold", "black"),
    "force": ("purple", "magenta", "cyan", "gold", "black"),
}
"""The colours each role may take, in order of preference."""
HUE_APART = 25.0
"""Two saturated colours at least this far apart in hue [deg] tell apart."""
WALL_GREY = (0.45, 0.45, 0.50)
_BACKGROUND_TOP = [0.98, 0.98, 0.98]
_BACKGROUND_BOTTOM = [0.82, 0.82, 0.84]
_FRONT_SIDE = 0  # three.js FrontSide


def _clash(a: RGB, b: RGB) -> bool:
    """Whether ``a`` and ``b`` look alike: saturated ones of near hues (within
    :data:`HUE_APART`), or two greys of near lightness."""
    ha, sa, va = colorsys.rgb_to_hsv(*a)
    hb, sb, vb = colorsys.rgb_to_hsv(*b)
    if sa > 0.35 and va > 0.25 and sb > 0.35 and vb > 0.25:
        apart = abs(ha - hb) * 360.0
        return min(apart, 360.0 - apart) < HUE_APART
    return (sa <= 0.35 or va <= 0.25) and (sb <= 0.35 or vb <= 0.25) and abs(va - vb) < 0.25


@dataclass(frozen=True)
class Palette:
    """The colour name of each overlay (keys of :data:`COLOURS`)."""

    trace: str = "red"
    desired: str = "green"
    force: str = "purple"

    def rgb(self, role: str) -> RGB:
        return COLOURS[getattr(self, role)]


def choose_palette(robot_colours: Iterable[Any]) -> Palette:
    """For each role (trace, desired path, force arrow) the first colour of
    :data:`CHOICES` that looks like none of ``robot_colours`` (RGB or RGBA,
    0..1) nor a colour already chosen; the last choice when all do."""
    taken: list[RGB] = [(float(c[0]), float(c[1]), float(c[2])) for c in robot_colours]
    chosen: dict[str, str] = {}
    for role, options in CHOICES.items():
        pick = next(
            (name for name in options if not any(_clash(COLOURS[name], c) for c in taken)),
            options[-1],
        )
        chosen[role] = pick
        taken.append(COLOURS[pick])
    return Palette(**chosen)


def set_up_view(vis: meshcat.Visualizer, framing: Framing) -> None:
    """Background, root placement, grid behind the plane, camera on the view normal."""
    view, reach = framing.view, framing.reach
    vis["/Background"].set_property("top_color", _BACKGROUND_TOP)
    vis["/Background"].set_property("bottom_color", _BACKGROUND_BOTTOM)
    root_T = view.root_transform()
    vis.set_transform(root_T)
    grid_T = pose(view.rotation, -0.05 * reach * view.normal)
    vis["/Grid"].set_transform(root_T @ grid_T)
    vis["/Axes"].set_property("visible", False)  # its z axis would point at the camera
    vis["/Cameras/default"].set_transform(np.eye(4))
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", CAMERA_FOV_DEG)
    camera.set_property("position", [0.0, 0.0, view.distance])


class CompactVisualizer(MeshcatVisualizer):
    """Pinocchio's meshcat visualizer, drawing each visual mesh file as a
    :class:`~._meshes.MeshObject` (simplified, cached, binary) in its materials'
    colours, or the geometry's own colour where it overrides them; primitives as
    Pinocchio draws them. A mesh file that cannot be read raises
    :class:`~impedance.errors.ModelLoadError` (Pinocchio would only warn)."""

    def loadViewerGeometryObject(
        self, geometry_object: pin.GeometryObject, geometry_type: Any, color: Any = None
    ) -> None:
        if geometry_type is not pin.GeometryType.VISUAL or mesh_file(geometry_object) is None:
            super().loadViewerGeometryObject(geometry_object, geometry_type, color)
            return
        rgba = np.asarray(geometry_object.meshColor if color is None else color, dtype=float)
        obj = MeshObject(
            compact_mesh(geometry_object),
            rgba,
            override=color is not None or bool(geometry_object.overrideMaterial),
        )
        self.viewer[self.getViewerNodeName(geometry_object, geometry_type)].set_object(obj)


def draw_arm(
    vis: meshcat.Visualizer, model: pin.Model, geometry: pin.GeometryModel, q0: np.ndarray
) -> tuple[Any, dict[str, str]]:
    """The robot's visual geometry at ``q0`` under ``arm``; the Pinocchio
    visualizer and each geometry's node path."""
    viz = CompactVisualizer(model, None, geometry)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # get_image checks, unsupported shapes
        viz.initViewer(viewer=vis)
        viz.loadViewerModel(rootNodeName="arm")
    viz.display(q0)
    nodes = {
        g.name: vis[viz.getViewerNodeName(g, pin.GeometryType.VISUAL)].path.lower()
        for g in geometry.geometryObjects
    }
    return viz, nodes


def draw_paths(
    vis: meshcat.Visualizer,
    trace: np.ndarray,
    path: np.ndarray,
    reach: float,
    lift: np.ndarray,
    palette: Palette = Palette(),
) -> None:
    """The tip's trace (over the desired path), the desired path, the tip
    sphere and the desired-point marker, in the ``palette``'s colours."""
    trace_rgb, desired_rgb = palette.rgb("trace"), palette.rgb("desired")
    vis["trace"].set_object(line(trace + 1.1 * lift, trace_rgb))
    vis["path"].set_object(line(path + lift, desired_rgb))
    vis["tip"].set_object(
        mg.Sphere(0.008 * reach), mg.MeshLambertMaterial(color=hex_color(trace_rgb))
    )
    vis["marker"].set_object(
        mg.Sphere(0.015 * reach), mg.MeshLambertMaterial(color=hex_color(desired_rgb))
    )


def draw_wall(vis: meshcat.Visualizer, direction: np.ndarray, framing: Framing) -> np.ndarray:
    """A thin translucent box along ``direction``, past the view's edges;
    returns its rotation (x along the wall, y across it in the plane)."""
    view = framing.view
    across = unit(np.cross(view.normal, direction))
    if across is None:
        across = unit(view.up - (view.up @ direction) * direction)
        if across is None:
            across = unit(view.right - (view.right @ direction) * direction)
    assert across is not None
    rotation = np.column_stack([direction, across, np.cross(direction, across)])
    length = 8.0 * max(view.half_width, view.half_height)
    vis["wall"].set_object(
        mg.Box([length, 0.012 * framing.reach, 0.08 * framing.reach]),
        mg.MeshLambertMaterial(color=hex_color(WALL_GREY), opacity=0.55, transparent=True),
    )
    return rotation


def draw_slab(
    vis: meshcat.Visualizer, normal: np.ndarray, size: float, thickness: float
) -> np.ndarray:
    """The translucent slab of a surface with unit ``normal``: ``size`` square,
    ``thickness`` deep below its top face [m]; returns its rotation (z along the
    normal). The caller places it (its centre half the thickness below the surface)."""
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    u = unit(np.cross(helper, normal))
    assert u is not None  # helper is the axis least aligned with the normal
    rotation = np.column_stack([u, np.cross(normal, u), normal])
    vis["wall"].set_object(
        mg.Box([size, size, thickness]),
        mg.MeshLambertMaterial(color=hex_color(WALL_GREY), opacity=0.35, transparent=True),
    )
    return rotation


def draw_arrow(
    vis: meshcat.Visualizer,
    reach: float,
    palette: Palette = Palette(),
) -> float:
    """The force arrow's unit shaft and head (scaled per frame), in the
    ``palette``'s force colour; the head's length [m]."""
    head_length, head_radius, shaft_radius = 0.05 * reach, 0.018 * reach, 0.006 * reach
    material = mg.MeshLambertMaterial(color=hex_color(palette.rgb("force")))
    vis["force_arrow/shaft"].set_object(mg.Cylinder(1.0, shaft_radius), material)
    vis["force_arrow/head"].set_object(
        mg.Cylinder(head_length, radiusTop=0.0, radiusBottom=head_radius), material
    )
    return head_length


def draw_legend(vis: meshcat.Visualizer, framing: Framing) -> str:
    """The arrow's scale as a text label in the view's lower-left corner; its text."""
    view = framing.view
    text = legend_text(framing.force_scale)
    png, aspect = label_png(text)
    height = framing.label_height
    width = height * aspect
    vis["legend"].set_object(
        mg.Mesh(
            Plane(width, height),
            mg.MeshBasicMaterial(
                map=mg.ImageTexture(mg.PngImage(png)), transparent=True, side=_FRONT_SIDE
            ),
        )
    )
    left, bottom = framing.label_corner
    center = (
        (left + width / 2) * view.right
        + (bottom + height / 2) * view.up
        + framing.depth * view.normal
    )
    vis["legend"].set_transform(pose(view.rotation, center))
    return text
