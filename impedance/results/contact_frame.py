"""A run's contact force in the surface's own frame: normal and tangential.

For a run on a unilateral surface, :func:`contact_frame` splits the recorded
contact force ``f`` [N] at every sample along the surface's outward unit
normal ``n`` there::

    f_n = nᵀ f           the normal force [N] (>= 0: the surface only pushes)
    f_t = f - f_n n      the tangential (friction) force [N], in the tangent plane

so that ``f = f_n n + f_t`` to round-off (tested). On a plane
(``environment.kind = "plane"``) ``n`` is the plane's constant normal and the
contact point the tip's projection on the plane; on a surface of any convex
shape (``"surface"``) ``n`` and the contact point are those of the surface
point nearest the tool at each sample, from the shape the result records
(:func:`surface_geometry`). The paper's bilateral spring has no surface:
``None``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..environment.geometry import Placement, SurfaceGeometry, make_shape
from ..errors import InvalidInputError

__all__ = ["ContactFrame", "SurfacePoints", "contact_frame", "surface_geometry", "surface_points"]


class ContactFrame(NamedTuple):
    """The contact force of a run in the surface's frame, one row a sample."""

    normal: np.ndarray
    """The outward unit normal at each sample (N, m), the run's task axes."""
    f_n: np.ndarray
    """Normal force [N] (N,)."""
    f_t: np.ndarray
    """Tangential force [N] (N, m), perpendicular to ``normal``."""
    point: np.ndarray
    """The surface point nearest the tool [m] (N, m): the contact point in contact."""
    penetration: np.ndarray
    """How deep the tool is in the material [m] (N,), 0 apart."""

    @property
    def f_t_norm(self) -> np.ndarray:
        """``|f_t|`` [N] (N,)."""
        return np.linalg.norm(self.f_t, axis=1)


def surface_geometry(environment: Mapping[str, Any]) -> SurfaceGeometry | None:
    """The surface a result's ``environment`` records (``kind = "surface"``),
    or ``None`` (another contact, or a mesh whose file is gone)."""
    if environment.get("kind") != "surface":
        return None
    try:
        spec = environment["shape"]
        if spec["kind"] == "mesh" and not Path(spec.get("source", "")).is_file():
            return None  # the mesh file is not there any more
        shape = make_shape(
            spec["kind"],
            radius=spec.get("radius", 0.0),
            length=spec.get("length", 0.0),
            size=spec.get("size", ()),
            mesh=spec.get("source", ""),
        )
        pose = environment["pose"]
        placement = Placement(pose["position"], pose["rotation"])
        return SurfaceGeometry(shape, placement, environment.get("tool_radius", 0.0))
    except (InvalidInputError, KeyError, TypeError):
        return None


class SurfacePoints(NamedTuple):
    """The surface at each of N points ``x`` (:func:`surface_points`)."""

    normal: np.ndarray
    """Outward unit normal at the nearest surface point, (N, m)."""
    point: np.ndarray
    """The nearest surface point [m], (N, m)."""
    gap: np.ndarray
    """Signed distance of ``x`` from the surface [m] (N,), negative inside."""


def surface_points(
    x: np.ndarray, r_e: np.ndarray, environment: Mapping[str, Any]
) -> SurfacePoints | None:
    """The normal, nearest point and signed gap of the surface its
    ``environment`` records at the points ``x`` [m] (N, m); ``r_e`` [m] (N, m)
    is a plane's recorded point. ``None`` without a surface, or for a record it
    cannot rebuild."""
    kind = environment.get("kind")
    if kind == "plane":
        n = np.asarray(environment["normal"], dtype=float)
        n = n / np.linalg.norm(n)
        gap = (x - r_e) @ n
        return SurfacePoints(np.broadcast_to(n, x.shape).copy(), x - gap[:, None] * n, gap)
    if kind == "surface":
        surface = surface_geometry(environment)
        if surface is None:
            return None
        answers = [surface.query(p) for p in x]
        return SurfacePoints(
            np.array([a.normal for a in answers]),
            np.array([a.point for a in answers]),
            np.array([a.gap for a in answers]),
        )
    return None


def contact_frame(
    r: np.ndarray, r_e: np.ndarray, f: np.ndarray, environment: Mapping[str, Any]
) -> ContactFrame | None:
    """The contact force ``f`` [N] (N, m) of a run with tip positions ``r`` and
    the surface's recorded point ``r_e`` [m] (N, m) in the frame of the surface
    its ``environment`` records (module docstring); ``None`` without a surface."""
    at = surface_points(r, r_e, environment)
    if at is None:
        return None
    f_n = np.einsum("ij,ij->i", f, at.normal)
    return ContactFrame(
        at.normal, f_n, f - f_n[:, None] * at.normal, at.point, np.maximum(-at.gap, 0.0)
    )
