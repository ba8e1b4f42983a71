"""MuJoCo as the plant of the sampled mode (``[plant] engine = "mujoco"``).

The controller runs through the same discrete-time step as with the
package's plant (:func:`impedance.sim.sampled.run_sampled`); between two
control instants MuJoCo steps the arm at its own physics step
(``plant.timestep``, default 0.1 ms: 10 steps per 1 ms hold, integrator
``plant.integrator``, default RK4) under the held torque (``qfrc_applied``).
The arm is the robot's own URDF in MuJoCo, its dynamics the package's
(:func:`~impedance.sim.mujoco_robot.mujoco_model`; how, and what is changed:
:mod:`~impedance.sim.mujoco_robot`).

**The paper's contact** (the bilateral spring, eq. 5) and the disturbance are
external forces: at every stage of MuJoCo's integrator (its passive-force
callback ``mjcb_passive``), ``J_tipᵀ (f + f̃)`` with ``f`` the package's contact
law at the tip's position and velocity (from MuJoCo's own kinematics) is
added to ``qfrc_passive``. With the RK4 integrator and the physics step equal
to the package's RK4 step (``simulation.hold_steps = control_period /
plant.timestep``) the two plants integrate the same equations by the same
method: their tips agree to 1e-9 m over the paper's run (tested to 1e-6 m).

**A unilateral plane** (``environment.kind = "plane"``) is a real MuJoCo
contact, a plane geom touched by a sphere on the tip with its soft-contact
parameters set from ``K_e``, ``D_e`` (:mod:`~impedance.sim.mujoco_robot`: it
is the package's Kelvin–Voigt law to about 1e-4 relative and a few mN); the measured force is
MuJoCo's contact force along the plane's normal. A plane with ``mu > 0``, a
Hunt–Crossley law or a moving plane are refused
(:func:`~impedance.sim.mujoco_robot.check_plane`). Contact switches are seen
at the physics step (0.1 ms), not located to rounding as the package's events
are.

``import mujoco`` happens when a MuJoCo plant is built (an optional extra:
``pip install 'impedance[mujoco]'``). MuJoCo's passive-force callback is one
per process: a process runs one MuJoCo plant's hold at a time (the sweeps'
workers are processes). The model's names (:class:`MujocoRobot`,
:func:`mujoco_model`, :func:`mujoco_terms`, ...) are importable from here too.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..environment.contact import LinearContact
from ..environment.disturbance import NoDisturbance
from ..environment.plane import UnilateralPlane
from ..environment.surface_contact import UnilateralSurface
from ..errors import InvalidInputError
from .closed_loop import ClosedLoop
from .hold_result import Hold
from .mujoco_robot import (
    CONTACT_IMPEDANCE,
    TIP_RADIUS,
    MujocoRobot,
    check_plane,
    import_mujoco,
    mujoco_model,
    mujoco_terms,
)
from .mujoco_surface import TOOL_GEOM, check_surface

__all__ = [
    "CONTACT_IMPEDANCE",
    "TIP_RADIUS",
    "MujocoPlant",
    "MujocoRobot",
    "import_mujoco",
    "mujoco_model",
    "mujoco_terms",
]


class MujocoPlant:
    """The sampled driver's plant, stepped by MuJoCo (module docstring)."""

    engine = "mujoco"

    def __init__(self, loop: ClosedLoop) -> None:
        problem = loop.p
        opts = problem.options
        contact = problem.contact
        plane = surface = None
        if isinstance(contact, UnilateralPlane):
            plane = contact
            check_plane(plane)
        elif isinstance(contact, UnilateralSurface):
            surface = contact
            check_surface(surface)
        elif not isinstance(contact, LinearContact):
            raise InvalidInputError(
                f"the MuJoCo plant models the paper's spring, a plane and a surface, not a "
                f"{type(contact).__name__}"
            )
        self._mujoco = import_mujoco()
        self.robot = mujoco_model(
            problem.plant,
            timestep=opts.physics_step,
            integrator=opts.physics_integrator,
            plane=plane,
            surface=surface,
        )
        self.loop = loop
        self._data = self._mujoco.MjData(self.robot.model)
        self._steps = opts.physics_substeps
        self._settings = {
            "physics_step": opts.physics_step,
            "physics_steps": self._steps,
            "integrator": opts.physics_integrator,
        }
        self._axes = problem.plant.task.translation_rows
        unilateral = plane is not None or surface is not None
        self._external = not unilateral or not isinstance(problem.disturbance, NoDisturbance)
        """Forces the package applies at each stage: the spring, and the disturbance."""
        self._jacobian = np.zeros((3, self.robot.model.nv))
        self._plane = plane if plane is not None else surface
        """The unilateral contact MuJoCo resolves (``None``: the package's spring)."""
        self._tool_geom = self.robot.model.geom(TOOL_GEOM).id if self._plane is not None else -1
        self._error: str | None = None

    def describe(self) -> dict[str, Any]:
        return dict(self._settings)

    def _load(self, t: float, y: np.ndarray) -> None:
        n, index, data = self.loop.n, self.robot.qpos, self._data
        data.time = t
        data.qpos[index] = y[:n]
        data.qvel[index] = y[n:]

    def _state(self) -> np.ndarray:
        index, data = self.robot.qpos, self._data
        return np.concatenate((data.qpos[index], data.qvel[index]))

    def _passive(self, model: Any, data: Any) -> None:
        """``mjcb_passive``: add ``J_tipᵀ (f + f̃)`` at this stage's state and time."""
        try:
            mujoco, p = self._mujoco, self.loop.p
            jacobian = self._jacobian
            mujoco.mj_jacBody(model, data, jacobian, None, self.robot.tip)
            J = jacobian[self._axes]
            r = data.xpos[self.robot.tip][self._axes]
            force = np.zeros(len(self._axes))
            if self._plane is None:
                force = p.contact.force(data.time, r, J @ data.qvel)
            force = force + p.disturbance.force(float(data.time))
            data.qfrc_passive[:] += J.T @ force
        except Exception as exc:  # an exception must not cross MuJoCo's C callback
            if self._error is None:
                self._error = f"at t = {data.time:.6g} s the contact model failed: {exc}"
            data.qfrc_passive[:] = np.nan

    def measure(self, t: float, y: np.ndarray) -> np.ndarray:
        """The contact force [N] on the tip at ``(t, y)``: the package's spring
        law, or MuJoCo's contact force with the plane (along its normal)."""
        if self._plane is None:
            n = self.loop.n
            return self.loop.contact(t, y[:n], y[n:])[1]
        mujoco, model, data = self._mujoco, self.robot.model, self._data
        self._load(t, y)
        mujoco.mj_forward(model, data)
        return self._plane_force()

    def _plane_force(self) -> np.ndarray:
        """MuJoCo's contact force on the tip [N], task axes: each contact's normal
        force along its frame's normal, turned to point from the surface to the tip."""
        mujoco, model, data = self._mujoco, self.robot.model, self._data
        assert self._plane is not None
        wrench = np.zeros(6)
        force = np.zeros(3)
        tip_geom = self._tool_geom
        for i in range(data.ncon):
            mujoco.mj_contactForce(model, data, i, wrench)
            contact = data.contact[i]
            normal = np.array(contact.frame[:3])  # from geom1 to geom2
            if contact.geom1 == tip_geom:
                normal = -normal
            force += abs(wrench[0]) * normal
        return force[self._axes]

    def advance(
        self,
        t: float,
        y: np.ndarray,
        tau: np.ndarray,
        T: float,
        touching: bool,
        start: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Hold:
        """``[q, dq]`` after ``T`` [s] of MuJoCo physics steps under ``tau`` [N m]."""
        mujoco, model, data = self._mujoco, self.robot.model, self._data
        self._load(t, y)
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[self.robot.qpos] = tau
        switches: list[tuple[float, bool]] = []
        h = T / self._steps
        if self._external:
            mujoco.set_mjcb_passive(self._passive)
        try:
            for i in range(self._steps):
                data.time = t + i * h  # no drift over a run of 10^5 steps
                mujoco.mj_step(model, data)
                if self._plane is not None:  # the contact state at this step's start
                    now = data.ncon > 0
                    if now != touching:
                        switches.append((t + i * h, now))
                        touching = now
        finally:
            if self._external:
                mujoco.set_mjcb_passive(None)
        failure = self._error
        out = self._state()
        if failure is None and not np.isfinite(out).all():
            failure = "MuJoCo's state became non-finite"
        return Hold(out, touching, switches, self._steps, failure)
