"""The contact point's path on the surface against the desired one:
:func:`surface_path_figure`.

The path is drawn in two coordinates [m] of the surface itself, from the
shape's frame (the result's ``environment.pose``: ``x_local = Rᵀ (x - p)``):

* a plane (``environment.kind = "plane"``) or a half-space: coordinates in
  the plane; for the half-space its frame's ``x, y``; for a plane, ``u`` the
  world axis least aligned with the normal ``n``, projected on the plane, and
  ``v = n × u``, from the plane's recorded point ``r_e(t)`` (it may translate);
* a sphere of radius ``R``: the azimuthal equidistant map about its pole (the
  shape's ``+z`` axis), ``(R θ cos φ, R θ sin φ)`` with ``θ`` the polar angle
  and ``φ`` the azimuth: the distance from the pole is the arc length on the
  sphere and the map is regular at the pole, where a tool pressing on top
  of the sphere works (latitude and longitude are not: the azimuth of a
  point near the pole is undefined);
* a cylinder of radius ``R``: the side unrolled, the position ``z`` along its
  axis and the arc ``R φ`` around it (``φ`` from the frame's ``+x``,
  unwrapped along the path, so a path around the pipe does not jump at
  ±180°); the map is an isometry of the side.

Other shapes (box, capsule, mesh) have no such chart: the figure does not
apply. A 2-D task's surface is a line, drawn in the task plane by
:func:`~impedance.plotting.path.path_figure`: this figure is of 3-D tasks.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from .contact import contact_frame_of, note_no_contact
from .layout import LEGEND_COLUMN, WIDTH, finish, single_axes
from .protocol import RunLike, check_run
from .style import ACTUAL, REFERENCE, figure_title

__all__ = [
    "HELD",
    "STILL",
    "SurfaceChart",
    "has_surface_path",
    "surface_chart",
    "surface_path_figure",
]

CHARTED = ("halfspace", "sphere", "cylinder")
"""The shapes of ``environment.kind = "surface"`` with a chart (and every plane)."""


STILL = 1e-9
"""A desired path on the surface that spans less than this [m] is a point held."""
HELD: dict[str, Any] = {
    "color": REFERENCE["color"],
    "alpha": REFERENCE["alpha"],
    "markersize": 16,
    "zorder": REFERENCE["zorder"],
}
"""A held desired point: a wide light disc beneath the contact point's path."""


class SurfaceChart(NamedTuple):
    """Two coordinates on a surface, of points on it."""

    kind: str
    """``"plane"``, ``"halfspace"``, ``"sphere"`` or ``"cylinder"``."""
    labels: tuple[str, str]
    """The axis labels, with units."""
    description: str
    """What the coordinates are, for the title."""
    rotation: np.ndarray
    """The shape frame's axes in world axes (3, 3), columns (the plane's ``u, v, n``)."""
    position: np.ndarray | None
    """The frame's origin [m] (3,); ``None``: the plane's recorded point ``r_e(t)``."""
    radius: float
    """The sphere's or the cylinder's radius [m] (0 otherwise)."""

    def coordinates(self, points: np.ndarray, r_e: np.ndarray) -> np.ndarray:
        """``points`` [m] (N, 3) on the surface as the chart's coordinates [m]
        (N, 2); ``r_e`` (N, 3) the plane's recorded points (read for a plane only).
        nan rows stay nan."""
        origin = r_e if self.position is None else self.position
        local = (np.asarray(points, dtype=float) - origin) @ self.rotation
        x, y, z = local[:, 0], local[:, 1], local[:, 2]
        if self.kind in ("plane", "halfspace"):
            return np.column_stack([x, y])
        azimuth = np.arctan2(y, x)
        if self.kind == "sphere":
            polar = np.arctan2(np.hypot(x, y), z)
            arc = self.radius * polar
            return np.column_stack([arc * np.cos(azimuth), arc * np.sin(azimuth)])
        shown = ~np.isnan(azimuth)
        azimuth[shown] = np.unwrap(azimuth[shown])
        return np.column_stack([z, self.radius * azimuth])


def _environment(run: Any) -> dict[str, Any]:
    environment = getattr(run, "environment", None)
    return environment if isinstance(environment, dict) else {}


def _plane_axes(normal: np.ndarray) -> np.ndarray:
    """``(u, v, n)`` as columns: ``u`` the world axis least aligned with ``n``,
    projected on the plane; ``v = n × u``."""
    n = normal / np.linalg.norm(normal)
    axis = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = axis - (axis @ n) * n
    u /= np.linalg.norm(u)
    return np.column_stack([u, np.cross(n, u), n])


def surface_chart(run: Any) -> SurfaceChart | None:
    """The chart of the surface ``run`` records (module docstring), or ``None``:
    no surface, a 2-D task, or a shape without a chart."""
    environment = _environment(run)
    if getattr(run, "task_dim", None) != 3:
        return None
    kind = environment.get("kind")
    if kind == "plane":
        axes = _plane_axes(np.asarray(environment["normal"], dtype=float))
        labels = ("u, in the plane [m]", "v = n × u [m]")
        return SurfaceChart("plane", labels, "in the plane", axes, None, 0.0)
    shape = environment.get("shape") or {}
    if kind != "surface" or shape.get("kind") not in CHARTED:
        return None
    pose = environment["pose"]
    rotation = np.asarray(pose["rotation"], dtype=float)
    position = np.asarray(pose["position"], dtype=float)
    radius = float(shape.get("radius", 0.0))
    if shape["kind"] == "halfspace":
        labels = ("x of the half-space's frame [m]", "y [m]")
        return SurfaceChart("halfspace", labels, "in the plane", rotation, position, 0.0)
    if shape["kind"] == "sphere":
        labels = ("R θ cos φ [m]", "R θ sin φ [m]")
        what = "sphere, equidistant map about its pole"
        return SurfaceChart("sphere", labels, what, rotation, position, radius)
    labels = ("z, along the axis [m]", "R φ, around [m]")
    return SurfaceChart("cylinder", labels, "cylinder unrolled", rotation, position, radius)


def has_surface_path(run: Any) -> bool:
    """True when ``run`` recorded a contact on a surface with a chart (a 3-D task)."""
    return surface_chart(run) is not None and getattr(run, "contact_intervals", None) is not None


def surface_path_figure(result: RunLike, title: str | None = None) -> Figure:
    """The contact point [m] (the surface point nearest the tool, the run's
    ``contact_frame()``) over the samples in contact, solid (first and last
    marked ``o``, ``s``), against the desired path projected on the surface
    (the surface point nearest ``r_d``, ``equilibrium_contact_frame()``) over
    the samples where ``r_d`` lies in the material (wide, light; a wide disc
    when it is held at one point): where a controller that tracks ``r_d``
    touches, the adaptive law's equilibrium. A run that never touched says so.
    In the surface's chart (:func:`surface_chart`), equal axes. Raises
    :class:`InvalidInputError` for a run without a charted surface."""
    check_run(result, "surface_path_figure")
    chart = surface_chart(result)
    frame = contact_frame_of(result)
    desired = contact_frame_of(result, "equilibrium_contact_frame")
    if chart is None or frame is None or desired is None:
        raise InvalidInputError(
            f"surface_path_figure: {result.name!r} has no contact on a plane, half-space, "
            "sphere or cylinder of a 3-D task (no chart for its surface)"
        )
    state = getattr(result, "contact_state", None)
    touching = frame.penetration > 0.0 if state is None else np.asarray(state, dtype=bool)
    r_e = np.asarray(result.r_e, dtype=float)
    run_points = np.where(touching[:, None], frame.point, np.nan)
    wanted_points = np.where((desired.penetration > 0.0)[:, None], desired.point, np.nan)
    path = chart.coordinates(run_points, r_e)
    nominal = chart.coordinates(wanted_points, r_e)
    fig = Figure(figsize=(WIDTH + LEGEND_COLUMN, WIDTH * 0.8))
    ax = single_axes(fig)
    wanted = nominal[~np.isnan(nominal[:, 0])]
    if wanted.size and float(np.max(np.ptp(wanted, axis=0))) < STILL:
        # a desired point held still: a wide line through one point draws nothing
        ax.plot(*wanted[0], "o", label="desired $r_d$ (held)", **HELD)
    else:
        ax.plot(nominal[:, 0], nominal[:, 1], label="desired $r_d$ on the surface", **REFERENCE)
    ax.plot(path[:, 0], path[:, 1], color="C0", label="contact point", **ACTUAL)
    shown = np.flatnonzero(~np.isnan(path[:, 0]))
    if shown.size:
        first, last = path[shown[0]], path[shown[-1]]
        ax.plot(*first, "o", color="C0", markersize=6, label="first contact")
        ax.plot(*last, "s", color="C0", markersize=6, label="last contact")
    ax.set_xlabel(chart.labels[0])
    ax.set_ylabel(chart.labels[1])
    everything = np.vstack([path, nominal])
    everything = everything[~np.isnan(everything[:, 0])]
    if everything.size:
        _equal_limits(ax, everything.min(axis=0), everything.max(axis=0))
    note_no_contact(result, [ax])
    what = f"contact point on the surface ({chart.description})"
    return finish(fig, [ax], figure_title(result, what, title), xlabel=None)


def _equal_limits(ax: Any, low: np.ndarray, high: np.ndarray) -> None:
    """Limits around ``[low, high]`` (padded 8 %, at least a millimetre) widened
    along one axis to the axes box's aspect: equal scales that fill the box."""
    pad = 0.08 * max(float(np.max(high - low)), 1e-3)
    centre, half = (low + high) / 2, (high - low) / 2 + pad
    box = ax.get_position()
    width, height = ax.figure.get_size_inches()
    aspect = (box.width * width) / (box.height * height)  # x inches per y inch
    if half[0] < aspect * half[1]:
        half[0] = aspect * half[1]
    else:
        half[1] = half[0] / aspect
    ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
    ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
    ax.set_aspect("equal")
