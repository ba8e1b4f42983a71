"""A robot's URDF as a MuJoCo model whose dynamics are the package's.

:func:`mujoco_model` builds the model of :class:`~impedance.sim.mujoco_plant.MujocoPlant`
(``[plant] engine = "mujoco"``) and :func:`mujoco_terms` evaluates its ``M`` and
bias forces. **The model** is the robot's own URDF (the bundled file, or the one
example-robot-data loads) through MuJoCo's URDF importer, with what makes its
dynamics the package's:

* ``<compiler fusestatic="false" discardvisual="true" balanceinertia="false"/>``:
  a massless fixed link (the paper's ``tip``, a tool frame) is kept as a body,
  the inertias are the URDF's;
* ``<visual>`` and ``<collision>`` elements removed (their meshes' ``package://``
  URIs mean nothing to MuJoCo; the dynamics need none);
* joints the robot locks (the Panda's fingers) become fixed joints at the
  locked position, as Pinocchio's ``buildReducedModel`` holds them;
* gravity set from the robot (MuJoCo's default is ``-z``; the paper's ``-y``);
  joint limits, joint damping, armature and friction loss off (the package's
  plant has none: a run that leaves the joint limits fails, named, instead).

Then ``M`` (``mj_fullM``) and the bias forces ``C q̇ + G`` (``qfrc_bias``)
equal Pinocchio's to round-off on the paper's arm, the Panda and the UR5
(tested to 1e-9 relative).

**A unilateral plane** (``environment.kind = "plane"``) becomes a real MuJoCo
contact: a plane geom through the surface (shifted by the radius of a 1 mm
sphere geom on the tip, :data:`TIP_RADIUS`, so that the sphere touches where
the tip point does), ``condim = 1`` (frictionless) and its soft-contact
parameters set from the scenario's ``K_e``, ``D_e``. MuJoCo's contact force on
one contact row is ``f = (K imp δ + B δ̇ - a₀)/(A + R)`` with ``R = (1 - imp)/imp
Â``, ``K = k/imp²``, ``B = b/imp`` for the direct form ``solref = (-k, -b)``
and a constant impedance ``imp`` (``solimp = (imp, imp, ...)``), ``δ`` the
penetration, ``a₀`` the contact point's unconstrained acceleration, ``A = J
M⁻¹ Jᵀ`` and ``Â`` MuJoCo's approximation of it at ``qpos0``
(``body_invweight0``). So::

    f = (k δ + b δ̇ - imp a₀) / ((1 - imp) Â + imp A)

and with ``k = K_e Â``, ``b = D_e Â`` and ``imp`` at MuJoCo's floor 1e-4
(:data:`CONTACT_IMPEDANCE`) it is the package's Kelvin–Voigt ``K_e δ + D_e δ̇``
to a relative ``imp (A/Â - 1)`` plus ``imp a₀/Â`` (1e-4 and a few mN here;
measured on ``stiff_wall_impact``: README). It is unilateral like the
package's law (the solver never pulls). Friction is MuJoCo's own cone, not the
package's regularised Coulomb: :func:`check_plane` refuses a plane with
``mu > 0``, a Hunt–Crossley law and a moving plane.

``import mujoco`` happens when a model is built (:func:`import_mujoco`; an
optional extra: ``pip install 'impedance[mujoco]'``).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from ..environment.normal_law import KelvinVoigt
from ..environment.plane import UnilateralPlane
from ..environment.surface_contact import UnilateralSurface
from ..errors import InvalidInputError, ModelLoadError, OptionalDependencyError
from ..model import example_robots
from ..model.robot import RobotModel
from ..resources import urdf_dir
from .mujoco_surface import SURFACE_GEOM, TOOL_GEOM, add_surface, check_contact_laws

__all__ = [
    "CONTACT_IMPEDANCE",
    "TIP_RADIUS",
    "MujocoRobot",
    "check_plane",
    "import_mujoco",
    "mujoco_model",
    "mujoco_terms",
]

TIP_RADIUS = 1e-3
"""Radius [m] of the sphere geom on the tip that touches a MuJoCo plane."""
CONTACT_IMPEDANCE = 1e-4
"""MuJoCo's constraint impedance ``imp`` for the plane (its floor, ``mjMINIMP``):
the smaller, the closer MuJoCo's soft contact is to a Kelvin–Voigt spring (module docstring)."""

_COMPILER = (
    '<mujoco><compiler fusestatic="false" discardvisual="true" balanceinertia="false"/></mujoco>'
)
_INTEGRATORS = {"RK4": "mjINT_RK4", "Euler": "mjINT_EULER", "implicitfast": "mjINT_IMPLICITFAST"}


def import_mujoco() -> Any:
    """The ``mujoco`` module, or :class:`OptionalDependencyError` saying how to install it."""
    try:
        import mujoco
    except ImportError as exc:
        raise OptionalDependencyError(
            f"the MuJoCo plant (plant.engine = 'mujoco') needs MuJoCo, which is not installed "
            f"({exc}): pip install 'impedance[mujoco]'"
        ) from None
    return mujoco


@dataclass(frozen=True, eq=False)
class MujocoRobot:
    """A robot in MuJoCo: its model, and how its joints map to the package's."""

    model: Any
    """The compiled ``mujoco.MjModel``."""
    qpos: np.ndarray
    """``qpos`` (and ``qvel``) index of each of the package's joints, in its order (n,)."""
    tip: int
    """The MuJoCo body of the task frame."""


def _urdf_text(robot: RobotModel) -> str:
    """The URDF the robot was loaded from."""
    spec = robot.spec
    if spec.source == "urdf":
        bundled = urdf_dir() / spec.name
        path = bundled if bundled.is_file() else spec.name
        return Path(path).read_text(encoding="utf-8")
    if spec.source == "example_robot_data":
        return Path(example_robots.urdf_file(spec.name)).read_text(encoding="utf-8")
    raise ModelLoadError(
        f"robot {spec.name!r} was built from a Pinocchio model in Python: MuJoCo needs its "
        "URDF (load it with RobotModel.from_urdf or from_example_robot_data)"
    )


def _locked_positions(robot: RobotModel) -> dict[str, float]:
    """The position each locked joint is held at (Pinocchio's reduced model's)."""
    spec = robot.spec
    if not spec.locked_joints:
        return {}
    if spec.source == "example_robot_data":
        loaded = example_robots.load_model(spec.name)
        model = loaded.model
        return {
            name: float(loaded.q0[model.idx_qs[model.getJointId(name)]])
            for name in spec.locked_joints
        }
    return dict.fromkeys(spec.locked_joints, 0.0)  # the neutral posture


def _xyz_rpy(element: ET.Element | None) -> tuple[np.ndarray, np.ndarray]:
    if element is None:
        return np.zeros(3), np.zeros(3)
    xyz = np.array([float(v) for v in element.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in element.get("rpy", "0 0 0").split()])
    return xyz, rpy


def _dynamics_urdf(robot: RobotModel) -> str:
    """The URDF for MuJoCo's importer (module docstring): no geometry, locked
    joints fixed at their positions, the compiler element inside ``<robot>``."""
    root = ET.fromstring(_urdf_text(robot))
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    locked = _locked_positions(robot)
    for joint in root.iter("joint"):
        name = joint.get("name")
        if name not in locked:
            continue
        xyz, rpy = _xyz_rpy(joint.find("origin"))
        axis_element = joint.find("axis")
        axis_text = axis_element.get("xyz") if axis_element is not None else None
        axis = np.array([float(v) for v in (axis_text or "1 0 0").split()])
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)
        value = locked[name]
        if joint.get("type") == "prismatic":
            motion = pin.SE3(np.eye(3), axis * value)
        else:
            motion = pin.SE3(
                pin.AngleAxis(value, axis / np.linalg.norm(axis)).matrix(), np.zeros(3)
            )
        fixed = placement * motion
        for tag in (
            "origin",
            "axis",
            "limit",
            "dynamics",
            "mimic",
            "calibration",
            "safety_controller",
        ):
            for element in joint.findall(tag):
                joint.remove(element)
        origin = ET.SubElement(joint, "origin")
        origin.set("xyz", " ".join(repr(float(v)) for v in fixed.translation))
        origin.set("rpy", " ".join(repr(float(v)) for v in pin.rpy.matrixToRpy(fixed.rotation)))
        joint.set("type", "fixed")
    for joint in root.iter("joint"):  # a mimic of a joint that is now fixed would not compile
        for element in joint.findall("mimic"):
            joint.remove(element)
    text = ET.tostring(root, encoding="unicode")
    return re.sub(r"(<robot[^>]*>)", r"\1" + _COMPILER, text, count=1)


def mujoco_model(
    robot: RobotModel,
    *,
    timestep: float = 1e-4,
    integrator: str = "RK4",
    plane: UnilateralPlane | None = None,
    surface: UnilateralSurface | None = None,
) -> MujocoRobot:
    """``robot`` in MuJoCo (module docstring): the same URDF, gravity,
    no limits, damping, armature or friction loss; with ``plane``, its plane
    geom and the tip's sphere; with ``surface``, its shape's geom and the
    tool's sphere (:mod:`~impedance.sim.mujoco_surface`); contacts are off
    without either."""
    mujoco = import_mujoco()
    xml = _dynamics_urdf(robot)
    try:
        spec = mujoco.MjSpec.from_string(xml)
        frame = spec.body(robot.frame)
        if frame is None:
            raise ModelLoadError(
                f"MuJoCo's model of {robot.name!r} has no body {robot.frame!r}: the task frame "
                "must be a URDF link"
            )
        if plane is not None:
            _add_plane(mujoco, spec, frame, robot, plane)
        if surface is not None:
            add_surface(mujoco, spec, frame, surface)
        model = spec.compile()
    except (ValueError, RuntimeError, TypeError) as exc:  # MuJoCo's compiler errors
        raise ModelLoadError(f"MuJoCo could not load {robot.name!r} from its URDF: {exc}") from None
    model.opt.gravity[:] = robot.gravity
    model.opt.timestep = timestep
    model.opt.integrator = getattr(mujoco.mjtIntegrator, _INTEGRATORS[integrator])
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_LIMIT
    contact = plane if plane is not None else surface
    if contact is None:
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    names = [model.joint(i).name for i in range(model.njnt)]
    missing = [name for name in robot.joint_names if name not in names]
    if missing or model.nq != robot.nq or model.nv != robot.nq:
        raise ModelLoadError(
            f"MuJoCo's model of {robot.name!r} has joints {names} (nq = {model.nq}), not the "
            f"package's {list(robot.joint_names)}"
        )
    qpos = np.array([model.jnt_qposadr[names.index(name)] for name in robot.joint_names])
    tip = int(model.body(robot.frame).id)
    _carry_inertias(mujoco, model, robot, names)
    if contact is not None:
        geoms = (TOOL_GEOM, "impedance_plane" if plane is not None else SURFACE_GEOM)
        _set_contact(model, contact.law, tip, geoms)
    return MujocoRobot(model, qpos, tip)


def _carry_inertias(mujoco: Any, model: Any, robot: RobotModel, names: list[str]) -> None:
    """Give MuJoCo's bodies the plant's inertias, not the URDF's: each joint's
    body takes Pinocchio's inertia of that joint (its link and the links fixed
    to it, a payload included: :func:`~impedance.model.mismatch.perturbed_model`),
    and those fixed links none, so a plant-side mismatch is carried exactly as
    the Pinocchio plant applies it. The body frames are the URDF's link frames
    in both. MuJoCo's derived constants are computed again (``mj_setConst``)."""
    pm = robot.pin_model
    joint_body = {}
    for j in range(1, pm.njoints):
        body = int(model.jnt_bodyid[names.index(pm.names[j])])
        joint_body[body] = j
        inertia = pm.inertias[j]
        moments, axes = np.linalg.eigh(0.5 * (inertia.inertia + inertia.inertia.T))
        if np.linalg.det(axes) < 0.0:
            axes[:, 0] = -axes[:, 0]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(axes).ravel())
        model.body_mass[body] = inertia.mass
        model.body_ipos[body] = inertia.lever
        model.body_iquat[body] = quat
        model.body_inertia[body] = np.maximum(moments, 0.0)
    for body in range(1, model.nbody):  # links fixed to a moving one: in its inertia now
        if model.body_jntnum[body] > 0:
            continue
        ancestor = int(model.body_parentid[body])
        while ancestor > 0 and ancestor not in joint_body:
            ancestor = int(model.body_parentid[ancestor])
        if ancestor in joint_body:
            model.body_mass[body] = 0.0
            model.body_inertia[body] = 0.0
    mujoco.mj_setConst(model, mujoco.MjData(model))


def _add_plane(
    mujoco: Any, spec: Any, frame: Any, robot: RobotModel, plane: UnilateralPlane
) -> None:
    """The plane geom (normal along its z axis) and the tip's sphere."""
    sphere = frame.add_geom()
    sphere.type = mujoco.mjtGeom.mjGEOM_SPHERE
    sphere.size = [TIP_RADIUS, 0.0, 0.0]
    sphere.density = 0.0  # no mass: the arm's inertia is the URDF's
    sphere.condim = 1
    sphere.name = TOOL_GEOM
    normal = robot.task.to_world(plane.normal)
    point = robot.task.to_world(plane.rest_position(0.0)) - TIP_RADIUS * normal
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, normal)
    geom = spec.worldbody.add_geom()
    geom.type = mujoco.mjtGeom.mjGEOM_PLANE
    geom.size = [0.0, 0.0, 1.0]
    geom.pos = point
    geom.quat = quat
    geom.condim = 1
    geom.name = "impedance_plane"


def _set_contact(model: Any, law: Any, tip: int, names: tuple[str, str]) -> None:
    """``solref = (-K_e Â, -D_e Â)`` and ``solimp = (imp, imp, ...)`` on both geoms."""
    assert isinstance(law, KelvinVoigt)  # check_plane and check_surface refused the others
    approx = float(model.body_invweight0[tip, 0])  # Â: the world body adds nothing
    for name in names:
        geom = model.geom(name).id
        model.geom_solref[geom] = (-law.stiffness * approx, -law.damping * approx)
        model.geom_solimp[geom] = (CONTACT_IMPEDANCE, CONTACT_IMPEDANCE, 1e-3, 0.5, 2.0)


def mujoco_terms(
    robot: MujocoRobot, q: np.ndarray, dq: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's ``M`` [kg m^2] (``mj_fullM``) and bias forces ``C q̇ + G`` [N m]
    (``qfrc_bias``) at ``(q, dq)``, in the package's joint order."""
    mujoco = import_mujoco()
    model, index = robot.model, robot.qpos
    data = mujoco.MjData(model)
    data.qpos[index] = q
    data.qvel[index] = dq
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    return M[np.ix_(index, index)], data.qfrc_bias[index].copy()


def check_plane(plane: UnilateralPlane) -> None:
    """:class:`InvalidInputError` for a plane MuJoCo does not model as the package does."""
    check_contact_laws(plane.law, plane.friction, "plane")
    if not plane.fixed:
        raise InvalidInputError(
            "the MuJoCo plant's plane is fixed in the world: a moving plane "
            "(environment.rest with an amplitude) needs the pinocchio engine"
        )
