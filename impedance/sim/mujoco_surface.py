"""A surface of any convex shape in the MuJoCo plant: the same geometry as geoms.

For ``[environment] kind = "surface"``
(:class:`~impedance.environment.surface_contact.UnilateralSurface`) the MuJoCo
model gets the shape as a geom in the world, placed and turned as the
scenario places it, and the tool as a sphere geom of the tool's radius on the
task frame's body; the contact's soft parameters are the plane's
(:func:`~impedance.sim.mujoco_robot.mujoco_model`: ``solref = (-K_e Â, -D_e
Â)``, ``imp`` at MuJoCo's floor), so MuJoCo's normal force is the package's
Kelvin–Voigt law up to its impedance terms. The shapes map one to one: a
sphere, a cylinder (size: radius, half-length), a box (half-edges), a capsule
(radius, half-length of its segment), a half-space (a plane geom), a convex
mesh (a mesh asset: MuJoCo collides its convex hull, which is the mesh).

What MuJoCo cannot carry is refused with a package error naming the key
(:func:`check_surface`): a Hunt–Crossley law (``environment.law``), friction
(``environment.friction.mu``: MuJoCo's cone is not the package's regularised
Coulomb law) and a point tool (``environment.shape.tool_radius = 0``: MuJoCo
needs a sphere to collide; the package's point would need the shape shrunk
by the sphere's radius, which for a box or a cylinder is not a shape of the
same kind).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..environment.geometry import Box, Capsule, ConvexMesh, Cylinder, HalfSpace, Sphere
from ..environment.normal_law import KelvinVoigt
from ..environment.surface_contact import UnilateralSurface
from ..errors import InvalidInputError

__all__ = ["SURFACE_GEOM", "TOOL_GEOM", "add_surface", "check_contact_laws", "check_surface"]

SURFACE_GEOM = "impedance_surface"
"""Name of the surface's geom."""
TOOL_GEOM = "impedance_tip"
"""Name of the tool's sphere geom (the plane's tip sphere has the same name)."""


def check_contact_laws(law: Any, friction: Any, what: str) -> None:
    """:class:`InvalidInputError` naming the key when a unilateral contact's
    normal ``law`` or ``friction`` is not what MuJoCo models as the package
    does (``what``: "plane" or "surface", for the message)."""
    if not isinstance(law, KelvinVoigt):
        raise InvalidInputError(
            f"environment.law: the MuJoCo plant's {what} contact is Kelvin-Voigt (MuJoCo's "
            f"soft contact with solref = (-K_e, -D_e)), not {type(law).__name__}; use "
            "law = 'kelvin_voigt' or the pinocchio engine"
        )
    if friction is not None:
        raise InvalidInputError(
            f"environment.friction.mu: the MuJoCo plant's {what} is frictionless (MuJoCo's "
            "friction cone is not the package's regularised Coulomb law); set it to 0 or use "
            "the pinocchio engine"
        )


def check_surface(surface: UnilateralSurface) -> None:
    """:class:`InvalidInputError` naming the key of what MuJoCo does not model
    as the package does (module docstring)."""
    check_contact_laws(surface.law, surface.friction, "surface")
    if not surface.geometry.tool_radius > 0.0:
        raise InvalidInputError(
            "environment.shape.tool_radius: MuJoCo collides a sphere with the surface, not "
            "a point; give the tool a radius > 0 (e.g. 0.01 m) or use the pinocchio engine"
        )


def add_surface(mujoco: Any, spec: Any, frame: Any, surface: UnilateralSurface) -> None:
    """The surface's geom in the world and the tool's sphere on ``frame`` (a
    body of ``spec``), both frictionless (``condim = 1``)."""
    tool = frame.add_geom()
    tool.type = mujoco.mjtGeom.mjGEOM_SPHERE
    tool.size = [surface.geometry.tool_radius, 0.0, 0.0]
    tool.density = 0.0  # no mass: the arm's inertia is the URDF's
    tool.condim = 1
    tool.name = TOOL_GEOM
    placement, shape = surface.geometry.placement, surface.geometry.shape
    geom = spec.worldbody.add_geom()
    geom.name = SURFACE_GEOM
    geom.condim = 1
    geom.pos = placement.position
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(placement.rotation).ravel())
    geom.quat = quat
    types = mujoco.mjtGeom
    if isinstance(shape, Sphere):
        geom.type, geom.size = types.mjGEOM_SPHERE, [shape.radius, 0.0, 0.0]
    elif isinstance(shape, Cylinder):
        geom.type, geom.size = types.mjGEOM_CYLINDER, [shape.radius, shape.length / 2, 0.0]
    elif isinstance(shape, Capsule):
        geom.type, geom.size = types.mjGEOM_CAPSULE, [shape.radius, shape.length / 2, 0.0]
    elif isinstance(shape, Box):
        geom.type, geom.size = types.mjGEOM_BOX, (shape.size / 2).tolist()
    elif isinstance(shape, HalfSpace):
        geom.type, geom.size = types.mjGEOM_PLANE, [0.0, 0.0, 1.0]
    else:
        assert isinstance(shape, ConvexMesh)
        mesh = spec.add_mesh()
        mesh.name = "impedance_surface_mesh"
        mesh.uservert = shape.vertices.ravel().tolist()
        mesh.userface = shape.triangles.ravel().tolist()
        geom.type, geom.meshname = types.mjGEOM_MESH, mesh.name
