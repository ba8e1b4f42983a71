"""A fixed-base robot loaded into Pinocchio, seen through one task frame.

:class:`RobotModel` evaluates the terms of the paper's eq. (1)-(3) at a state
``(q, dq)``: the joint-space dynamics ``M, C, G``, the task Jacobian ``J`` and
its time derivative ``dJ``, the tip position ``r`` and velocity ``dr``, and
(via :func:`~impedance.model.terms.operational_space`) the operational-space
terms ``M_r, C_r, G_r`` of a square task. It knows the robot's joint limits
and its reference posture (the SRDF ``default`` of an example-robot-data
robot), and solves inverse kinematics for square, redundant and pose tasks.

Conventions

* The task is a :class:`~impedance.model.task.TaskSpace`: the frame's
  translation along ``task_axes`` (``task="position"``, default axes
  ``("x", "y")``), or its whole pose (``task="pose"``: translation along x, y,
  z, then orientation).
* ``r`` is the position [m] of the end-effector frame's origin in the world
  frame, restricted to the task's translation axes; ``task_dim`` is its
  dimension (the dimension of every task vector of the laws: ``r_d``, ``f``).
* ``J`` is made of the task's rows of the frame Jacobian expressed in
  ``LOCAL_WORLD_ALIGNED`` (the frame's origin, world axes): translation rows
  [m/rad], so ``dr = J[:task_dim] dq``, then, for a pose, angular rows
  [rad/rad] giving the frame's angular velocity in world axes. It has
  ``task_rows`` rows (``m``; ``m <= n``).
* ``C`` is Pinocchio's ``computeCoriolisMatrix``, built from the Christoffel
  symbols of ``M``; this is what makes ``dM - 2C`` skew-symmetric
  (the paper's Property 2).
* A task-space force ``f`` [N] is the force the environment exerts on the tip,
  world axes (paper eq. (1)); it enters the joints as ``J^T f``.

The Pinocchio model is never modified after loading, and the evaluator owns its
``pinocchio.Data``. Returned arrays are fresh copies: Pinocchio's buffers are
overwritten by the next call. A ``RobotModel`` is not thread-safe (one ``Data``);
give each thread or process its own (it pickles by rebuilding). Its
:attr:`~RobotModel.spec` records how it was loaded, so a result can load it again.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from .._native import captured_stderr
from .._validate import as_number, as_vector, check_magnitude, quote
from ..bounds import MAX_GRAVITY
from ..errors import (
    InvalidInputError,
    ModelLoadError,
    UnknownFrameError,
    WorkspaceError,
)
from ..resources import PAPER_URDF, urdf_dir
from . import example_robots
from . import inverse_kinematics as ik
from .orientation import check_rotation
from .paper import PAPER_FRAME, PAPER_GRAVITY
from .spec import RobotSpec
from .task import TaskSpace
from .terms import (
    JointSpaceTerms,
    OperationalSpaceTerms,
    check_invertible,
    condition,
    operational_space,
    singular_values,
)

__all__ = ["RobotModel"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class RobotModel:
    """A fixed-base Pinocchio model with one end-effector frame and task axes.

    Parameters
    ----------
    pin_model:
        A fixed-base model whose joints all have ``nq == nv``. It is copied; the
        copy is never modified after construction (gravity is set on it here).
    frame:
        Name of the end-effector frame whose origin is the task point ``r``.
    task_axes:
        World translation components that form ``r``, e.g. ``("x", "y")``;
        ``None``: ``("x", "y")`` for a position task, ``("x", "y", "z")`` for a pose.
    gravity:
        Gravity vector [m/s^2] in the world frame; ``None`` keeps the model's.
    max_condition:
        Largest condition number of ``J`` accepted where ``J^{-1}`` is needed.
    name:
        A label for messages and results.
    source:
        How the model was loaded, ``(kind, name, locked joints)`` of
        :class:`~impedance.model.spec.RobotSpec`; the loaders set it. A model
        built directly is recorded as ``("model", name, ())``.
    task:
        ``"position"`` (the frame's translation along ``task_axes``) or
        ``"pose"`` (translation and orientation, m = 6). Needs m <= n.
    reference_posture:
        The robot's reference joint positions [rad] (the SRDF ``default`` of an
        example-robot-data robot; the loaders set it), the posture task's
        default rest posture. ``None``: Pinocchio's neutral configuration, each
        joint outside its limits moved to the nearest limit. It must lie within
        the joint limits.
    """

    def __init__(
        self,
        pin_model: pin.Model,
        frame: str,
        task_axes: Sequence[str] | None = None,
        gravity: Sequence[float] | np.ndarray | None = None,
        *,
        max_condition: float = 1e6,
        name: str | None = None,
        source: tuple[str, str, tuple[str, ...]] | None = None,
        task: str = "position",
        reference_posture: Sequence[float] | np.ndarray | None = None,
    ) -> None:
        if not isinstance(pin_model, pin.Model):
            raise InvalidInputError(
                f"pin_model: expected a pinocchio.Model, got {type(pin_model).__name__}"
            )
        if not isinstance(frame, str):
            raise InvalidInputError(f"frame: expected a frame name (str), got {frame!r}")
        model = pin.Model(pin_model)
        bad = [
            f"{model.names[i]} (nq={j.nq}, nv={j.nv})"
            for i, j in enumerate(model.joints)
            if i > 0 and j.nq != j.nv
        ]
        if bad:
            raise ModelLoadError(
                f"joints with nq != nv are not supported: {', '.join(bad)}. In URDF use "
                "'revolute' joints with wide limits instead of 'continuous'."
            )
        if model.nv == 0:
            raise ModelLoadError("the model has no joints (nv = 0)")
        if not model.existFrame(frame):
            frames = [f.name for f in model.frames]
            raise UnknownFrameError(
                f"frame {frame!r} is not in model {name or model.name!r}{_nearest(frame, frames)}; "
                f"its frames are: {', '.join(frames)}"
            )
        self._task = TaskSpace.create(task, task_axes, model.nv, robot=name or model.name)
        self._axes = self._task.axes
        if gravity is not None:
            g = as_vector(gravity, 3, "gravity [m/s^2]")
            check_magnitude(g, "gravity [m/s^2]", bound=MAX_GRAVITY, bound_name="MAX_GRAVITY")
            model.gravity = pin.Motion(g, np.zeros(3))
        self._max_condition = as_number(max_condition, "max_condition", low=1.0, strict_low=True)
        self._model = model
        self._data = model.createData()
        self._frame_name = frame
        self._frame_id = model.getFrameId(frame)
        self._rows = self._task.translation_rows
        task_rows = self._task.row_index()
        self._jacobian_rows = (task_rows, None) if model.nv == 1 else task_rows
        """The task rows of a fresh 6 x n frame Jacobian: a slice where possible,
        for a view (an index array would copy, at 1 us a call on the hot path).
        With one joint, Pinocchio's bindings return that Jacobian as a vector (6,),
        so the index also restores its column."""
        self._pose = self._task.is_pose
        self._translation = slice(0, self._task.translation_dim)
        self._zero_v = np.zeros(model.nv)
        self._zero_v.flags.writeable = False
        self._name = name or model.name
        self._source = source if source is not None else ("model", self._name, ())
        self._lower = _readonly(model.lowerPositionLimit.copy())
        self._upper = _readonly(model.upperPositionLimit.copy())
        bad_limits = [
            self._model.names[i + 1]
            for i in range(model.nv)
            if not self._lower[i] <= self._upper[i]
        ]
        if bad_limits:
            raise ModelLoadError(
                f"{self._name}: joints {bad_limits} have a lower position limit above the upper one"
            )
        if reference_posture is None:  # the neutral posture, moved into the limits where outside
            posture = np.clip(pin.neutral(model), self._lower, self._upper)
        else:
            posture = as_vector(
                reference_posture, model.nv, f"{self._name}: reference_posture [rad]"
            )
        self._reference_posture = _readonly(np.asarray(posture, dtype=float).copy())
        self.check_limits(self._reference_posture, "reference_posture [rad]")

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        frame: str,
        task_axes: Sequence[str] | None = None,
        gravity: Sequence[float] | None = None,
        *,
        locked_joints: Sequence[str] = (),
        **kwargs: Any,
    ) -> RobotModel:
        """Load a fixed-base URDF (no floating root joint); ``locked_joints``
        are removed (held at their neutral position, ``pinocchio.buildReducedModel``)."""
        if not isinstance(path, str | Path):
            raise InvalidInputError(f"path: expected a URDF file path, got {path!r}")
        path = Path(path)
        if not path.is_file():
            raise ModelLoadError(f"URDF file not found: {path}")
        native = captured_stderr()  # urdfdom prints its own report to stderr
        try:
            with native:
                model = pin.buildModelFromUrdf(str(path))
        except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
            raise ModelLoadError(f"could not parse URDF {path}: {exc}{native.detail()}") from exc
        locked = _names(locked_joints, "locked_joints")
        model = _lock(model, locked, pin.neutral(model), str(path))
        kwargs.setdefault("name", path.stem)
        source = ("urdf", _urdf_name(path), locked)
        return cls(model, frame, task_axes, gravity, source=source, **kwargs)

    @staticmethod
    def example_robot_data_names() -> tuple[str, ...]:
        """The robots ``example-robot-data`` can load by name (its own list, on this machine)."""
        return example_robots.robot_names()

    @classmethod
    def paper_arm(cls, **kwargs: Any) -> RobotModel:
        """The two-link planar arm of the paper's Section 5 (``urdf/planar_2link.urdf``):
        frame ``tip``, task axes (x, y), gravity 9.81 m/s^2 along -y."""
        kwargs.setdefault("gravity", PAPER_GRAVITY)
        return cls.from_urdf(urdf_dir() / PAPER_URDF, PAPER_FRAME, ("x", "y"), **kwargs)

    @classmethod
    def from_example_robot_data(
        cls,
        robot: str,
        frame: str,
        task_axes: Sequence[str] | None = None,
        gravity: Sequence[float] | None = None,
        *,
        locked_joints: Sequence[str] = (),
        **kwargs: Any,
    ) -> RobotModel:
        """Load a robot of ``example-robot-data`` by name, e.g.
        ``RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y", "z"))``
        or ``RobotModel.from_example_robot_data("panda", "panda_hand_tcp", task="pose",
        locked_joints=["panda_finger_joint1", "panda_finger_joint2"])``.

        ``locked_joints`` are held at the robot's reference posture ``q0`` (its SRDF
        ``default`` where it has one), which also becomes the model's
        :attr:`reference_posture` (without the locked joints). ``task_axes``
        defaults as in the constructor. An unknown robot raises
        :class:`ModelLoadError` naming the nearest known names.
        """
        if not isinstance(robot, str):
            raise InvalidInputError(f"robot: expected an example-robot-data name, got {robot!r}")
        known = cls.example_robot_data_names()
        if robot not in known:
            near = difflib.get_close_matches(robot, known, n=3, cutoff=0.5)
            hint = f"; did you mean {' or '.join(repr(n) for n in near)}?" if near else ""
            raise ModelLoadError(
                f"example_robot_data = {robot!r} is not a robot of example-robot-data{hint} "
                f"Its robots: {', '.join(known)}"
            )
        loaded = example_robots.load_model(robot)  # model and SRDF posture, no meshes
        locked = _names(locked_joints, "locked_joints")
        q0 = loaded.q0
        model = _lock(loaded.model, locked, q0, robot)
        kept = [loaded.model.idx_qs[loaded.model.getJointId(j)] for j in model.names[1:]]
        kwargs.setdefault("name", robot)
        kwargs.setdefault("reference_posture", q0[kept] if model.nq == model.nv else None)
        source = ("example_robot_data", robot, locked)
        return cls(model, frame, task_axes, gravity, source=source, **kwargs)

    @classmethod
    def from_spec(cls, spec: RobotSpec, **kwargs: Any) -> RobotModel:
        """Load the robot a :class:`~impedance.model.spec.RobotSpec` records.

        Raises :class:`ModelLoadError` for a model that was built in Python (it
        has no description to load) or whose joints differ from the spec's.
        """
        if not isinstance(spec, RobotSpec):
            raise InvalidInputError(f"spec: expected a RobotSpec, got {type(spec).__name__}")
        common = {"locked_joints": spec.locked_joints, "task": spec.task, **kwargs}
        if spec.source == "urdf":
            bundled = urdf_dir() / spec.name
            path = bundled if bundled.is_file() else Path(spec.name)
            robot = cls.from_urdf(path, spec.frame, spec.task_axes, spec.gravity, **common)
        elif spec.source == "example_robot_data":
            robot = cls.from_example_robot_data(
                spec.name, spec.frame, spec.task_axes, spec.gravity, **common
            )
        else:
            raise ModelLoadError(
                f"robot {spec.name!r} was built from a Pinocchio model in Python and has no "
                "description to load again; pass the RobotModel itself"
            )
        if spec.joint_names and robot.joint_names != spec.joint_names:
            raise ModelLoadError(
                f"the robot loaded from {spec.name!r} has joints {list(robot.joint_names)}, "
                f"not the recorded {list(spec.joint_names)}: its description changed"
            )
        return robot

    def __reduce__(self) -> tuple[Any, ...]:
        return (
            _rebuild,
            (
                self._model,
                self._frame_name,
                self._axes,
                self.gravity.tolist(),
                self._max_condition,
                self._name,
                self._source,
                self._task.kind,
                self._reference_posture.tolist(),
            ),
        )

    # ---------------------------------------------------------------- properties
    @property
    def pin_model(self) -> pin.Model:
        """The underlying Pinocchio model. Do not modify it."""
        return self._model

    @property
    def name(self) -> str:
        return self._name

    @property
    def nq(self) -> int:
        """Number of joints n (nq = nv)."""
        return self._model.nv

    @property
    def task_dim(self) -> int:
        """Dimension of ``r`` and of the laws' task vectors: the task's translation
        axes (m for a position task, 3 for a pose)."""
        return len(self._axes)

    @property
    def task_axes(self) -> tuple[str, ...]:
        return self._axes

    @property
    def task(self) -> TaskSpace:
        """The task space: its kind and translation axes."""
        return self._task

    @property
    def task_rows(self) -> int:
        """Rows m of the task Jacobian: ``task_dim``, plus 3 for a pose."""
        return self._task.dim

    @property
    def lower_limits(self) -> np.ndarray:
        """Lower joint position limits [rad] (the URDF's), read-only, (n,)."""
        return self._lower

    @property
    def upper_limits(self) -> np.ndarray:
        """Upper joint position limits [rad] (the URDF's), read-only, (n,)."""
        return self._upper

    @property
    def reference_posture(self) -> np.ndarray:
        """The robot's reference joint positions [rad], read-only (constructor)."""
        return self._reference_posture

    @property
    def frame(self) -> str:
        """Name of the end-effector frame."""
        return self._frame_name

    @property
    def gravity(self) -> np.ndarray:
        """Gravity [m/s^2], world frame (a copy)."""
        return self._model.gravity.linear.copy()

    @property
    def max_condition(self) -> float:
        return self._max_condition

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self._model.names[1:])

    @property
    def spec(self) -> RobotSpec:
        """How this robot was loaded (typed metadata, stored with every result)."""
        kind, name, locked = self._source
        return RobotSpec(
            source=kind,  # type: ignore[arg-type]
            name=name,
            frame=self._frame_name,
            task_axes=self._axes,
            gravity=tuple(self.gravity.tolist()),
            locked_joints=locked,
            joint_names=self.joint_names,
            task=self._task.kind,
        )

    def __repr__(self) -> str:
        task = "" if not self._pose else ", task='pose'"
        return (
            f"RobotModel(name={self._name!r}, n={self.nq}, frame={self._frame_name!r}, "
            f"task_axes={self._axes}{task}, gravity={self.gravity.tolist()})"
        )

    def same_robot(self, other: RobotModel) -> bool:
        """True when ``other`` has the same Pinocchio model (kinematics, inertias,
        gravity), end-effector frame and task axes, so it computes the same values."""
        return (
            isinstance(other, RobotModel)
            and self._frame_name == other._frame_name
            and self._task == other._task
            and self._model == other._model
        )

    # ---------------------------------------------------------------- validation
    def check_q(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new finite vector of length n, or :class:`InvalidInputError`."""
        return as_vector(q, self.nq, f"{self._name}: {name}")

    def check_r(self, r, name: str = "r [m]") -> np.ndarray:
        """``r`` as a new finite vector of length m, or :class:`InvalidInputError`."""
        return as_vector(r, self.task_dim, f"{self._name}: {name}")

    def limit_violations(self, q) -> list[str]:
        """The joints of ``q`` [rad] outside their limits, each as
        ``"name = value rad < lower"`` (or ``> upper``); empty when within."""
        q = np.asarray(q, dtype=float)
        out = []
        for i in np.flatnonzero((q < self._lower) | (q > self._upper)):
            side = (
                f"< lower limit {self._lower[i]:.6g}"
                if q[i] < self._lower[i]
                else (f"> upper limit {self._upper[i]:.6g}")
            )
            out.append(f"{self._model.names[int(i) + 1]} = {q[i]:.6g} rad {side}")
        return out

    def check_limits(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new vector of length n within the joint limits, or
        :class:`InvalidInputError` naming the joints outside them."""
        q = self.check_q(q, name)
        bad = self.limit_violations(q)
        if bad:
            raise InvalidInputError(
                f"{self._name}: {name} is outside the joint limits: {'; '.join(bad)}. "
                "Choose joint positions within the robot's limits "
                f"(lower {np.round(self._lower, 4).tolist()}, upper "
                f"{np.round(self._upper, 4).tolist()} rad)"
            )
        return q

    # --------------------------------------------------------------- evaluation
    def terms(self, q, dq) -> JointSpaceTerms:
        """``M, C, G, J, dJ, r, dr`` at ``(q, dq)`` (eqs. 1-2)."""
        q = self.check_q(q)
        dq = self.check_q(dq, "dq [rad/s]")
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.computeJointJacobiansTimeVariation(model, data, q, dq)
        pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._jacobian_rows]
        dJ = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)[self._jacobian_rows]
        r = data.oMf[fid].translation[rows]
        M = pin.crba(model, data, q)  # the Python binding returns it symmetric
        C = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        G = pin.computeGeneralizedGravity(model, data, q).copy()
        dr = J[self._translation] @ dq
        return JointSpaceTerms(q=q, dq=dq, M=M, C=C, G=G, J=J, dJ=dJ, r=r, dr=dr)

    def operational_terms(self, q, dq) -> OperationalSpaceTerms:
        """``M_r, C_r, G_r`` of eq. (3) at ``(q, dq)``; needs m = n and a regular ``J``."""
        return operational_space(self.terms(q, dq), max_condition=self._max_condition)

    def forward_kinematics(self, q) -> np.ndarray:
        """Tip position ``r = Phi(q)`` [m] (eq. 2), world frame, task axes."""
        return self._fk(self.check_q(q))

    def jacobian(self, q) -> np.ndarray:
        """Task Jacobian ``J(q)``, (m, n): [m/rad] translation rows, then [rad/rad]
        angular rows for a pose."""
        q = self.check_q(q)
        J6 = pin.computeFrameJacobian(self._model, self._data, q, self._frame_id, _LWA)
        return J6[self._jacobian_rows]

    def kinematics(
        self, q, dq
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(r, dr, J, dJ @ dq, R)``: what a task-space controller needs, in one pass.

        ``r`` [m], ``dr`` [m/s] are the frame origin's position and velocity on the
        translation axes, ``J`` the task Jacobian (m rows), ``dJ @ dq`` (m,) the
        frame's classical acceleration at zero joint acceleration (linear [m/s^2],
        then for a pose angular [rad/s^2]), ``R`` the frame's rotation (3, 3),
        frame axes in world axes. No validation: the caller passes float arrays
        of length n.
        """
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.forwardKinematics(model, data, q, dq, self._zero_v)
        placement = pin.updateFramePlacement(model, data, fid)
        acceleration = pin.getFrameClassicalAcceleration(model, data, fid, _LWA)
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        if self._pose:
            drift = acceleration.vector
            return placement.translation, J[:3] @ dq, J, drift, placement.rotation
        r = placement.translation[rows]
        return r, J @ dq, J, acceleration.linear[rows], placement.rotation

    def kinematics_batch(
        self, q: np.ndarray, dq: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`kinematics` at every sample of ``q, dq`` (N, n): arrays
        ``r`` (N, m_t), ``dr`` (N, m_t), ``J`` (N, m, n), ``dJ @ dq`` (N, m) and
        ``R`` (N, 3, 3), with ``m_t`` = :attr:`task_dim` and m = :attr:`task_rows`."""
        N, m_t, m = len(q), self.task_dim, self.task_rows
        r, dr = np.empty((N, m_t)), np.empty((N, m_t))
        J, drift = np.empty((N, m, self.nq)), np.empty((N, m))
        R = np.empty((N, 3, 3))
        for k in range(N):
            r[k], dr[k], J[k], drift[k], R[k] = self.kinematics(q[k], dq[k])
        return r, dr, J, drift, R

    def frame_rotation(self, q) -> np.ndarray:
        """The task frame's rotation at ``q`` [rad]: frame axes in world axes, (3, 3)."""
        pin.framesForwardKinematics(self._model, self._data, self.check_q(q))
        return self._data.oMf[self._frame_id].rotation.copy()

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)`` [kg m^2] (CRBA), symmetric. No validation (hot path)."""
        return pin.crba(self._model, self._data, q)

    def inverse_mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)^-1`` [1/(kg m^2)], Pinocchio's ``computeMinverse`` (an ABA-like
        recursion, no generic inverse), symmetric. No validation (hot path)."""
        return pin.computeMinverse(self._model, self._data, q)

    def nonlinear_effects(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``C(q, dq) dq + G(q)`` [N m] (RNEA at zero acceleration). No validation."""
        return pin.nonLinearEffects(self._model, self._data, q, dq)

    def rnea(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """``M ddq + C dq + G`` [N m] (RNEA). No validation: the hot-path twin of
        :meth:`inverse_dynamics` for float arrays of length n."""
        return pin.rnea(self._model, self._data, q, dq, ddq).copy()

    def aba(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under joint torque ``tau`` (ABA), no contact.
        No validation: the hot-path twin of :meth:`forward_dynamics`."""
        return pin.aba(self._model, self._data, q, dq, tau).copy()

    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(r, J)`` at ``q`` in one pass: ``r`` on the translation axes, ``J``
        all m task rows. No validation (hot path)."""
        model, data, fid = self._model, self._data, self._frame_id
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        return pin.updateFramePlacement(model, data, fid).translation[self._rows], J

    def _fk(self, q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(self._model, self._data, q)
        return self._data.oMf[self._frame_id].translation[self._rows]

    def inverse_dynamics(self, q, dq, ddq) -> np.ndarray:
        """Joint torque [N m] that produces ``ddq`` at ``(q, dq)`` with no contact (RNEA):
        ``M ddq + C dq + G``."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return self.rnea(q, dq, self.check_q(ddq, "ddq [rad/s^2]"))

    def forward_dynamics(self, q, dq, tau, f=None) -> np.ndarray:
        """Joint acceleration [rad/s^2] from eq. (1), ``M ddq + C dq + G = tau + J^T f``
        (ABA), with ``f`` [N] the task-space force on the tip (world axes)."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        tau = self.check_q(tau, "tau [N m]")
        if f is not None:
            tau = tau + self.jacobian(q)[self._translation].T @ self.check_r(f, "f [N]")
        return self.aba(q, dq, tau)

    def kinetic_energy(self, q, dq) -> float:
        """``0.5 dq^T M dq`` [J]."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return float(pin.computeKineticEnergy(self._model, self._data, q, dq))

    def potential_energy(self, q) -> float:
        """Gravitational potential energy [J], zero at the world origin's height."""
        return float(pin.computePotentialEnergy(self._model, self._data, self.check_q(q)))

    # -------------------------------------------------------------- singularity
    def condition_number(self, q) -> float:
        """2-norm condition number of ``J(q)`` (inf at a singularity)."""
        return condition(singular_values(self.jacobian(q)))

    def manipulability(self, q) -> float:
        """Yoshikawa's manipulability ``sqrt(det(J J^T))`` [m^m/rad^m]; 0 at a singularity."""
        J = self.jacobian(q)
        return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))

    def check_invertible(self, q) -> float:
        """Condition number of ``J(q)``; :class:`SingularConfigurationError` above
        ``max_condition``."""
        q = self.check_q(q)
        return check_invertible(self.jacobian(q), q, max_condition=self._max_condition)

    # ---------------------------------------------------------------------- IK
    def inverse_kinematics(
        self,
        r,
        elbow: int = +1,
        *,
        q_guess=None,
        orientation=None,
        rest=None,
        tol: float = 1e-12,
        max_iter: int | None = None,
        posture_tol: float = ik.POSTURE_TOLERANCE,
        inertia_weighted: bool = False,
    ) -> np.ndarray:
        """Joint positions [rad] that put the task frame at ``r`` [m] (and, for a
        pose task, at the rotation ``orientation``, a 3 x 3 matrix).

        * Square position task (m = n, the paper's arm): ``elbow`` (+1 or -1)
          selects the solution by the sign of the last joint angle: for the
          planar arm, +1 is the elbow solution with ``q2 > 0``
          (docs/paper-reading.md). Solved by damped Newton iterations
          (:mod:`impedance.model.inverse_kinematics`) from a fan of seeds (or
          from ``q_guess``); angles are wrapped to [-pi, pi).
        * Redundant (m < n) or pose tasks: damped Newton from ``q_guess``
          (default ``rest``), the redundancy resolved towards ``rest`` (default
          :attr:`reference_posture`) in joint angles, or with
          ``inertia_weighted`` through the dynamically consistent null space
          (:func:`~impedance.model.inverse_kinematics.posture_newton`, to
          ``posture_tol`` [rad]): the posture where a posture task of that
          weighting is at rest. ``elbow`` is not used. The solution must lie
          within the joint limits.

        Raises :class:`WorkspaceError` when no solution reaches the target to
        ``tol`` ([m], and [rad] for the orientation).
        """
        square = self.task_dim == self.nq and not self._pose
        if elbow not in (1, -1) or isinstance(elbow, bool):
            raise InvalidInputError(f"elbow must be +1 or -1, got {elbow!r}")
        target = self.check_r(r)
        if self._pose:
            if orientation is None:
                raise InvalidInputError(
                    f"{self._name}: a pose task's inverse kinematics needs the target "
                    "orientation (a 3 x 3 rotation matrix)"
                )
            R_d = check_rotation(orientation, "orientation")
        elif orientation is not None:
            raise InvalidInputError(
                f"{self._name}: orientation given for a position task (task "
                f"{self._task.describe()}); it has no orientation rows"
            )
        if square:
            starts = (
                [self.check_q(q_guess, "q_guess [rad]")]
                if q_guess is not None
                else ik.seeds(self.nq, elbow)
            )
            q, miss = ik.solve(
                self.position_and_jacobian,
                self._fk,
                target,
                elbow,
                starts,
                tol,
                100 if max_iter is None else max_iter,
            )
            if q is None:
                raise WorkspaceError(
                    f"{self._name}: no inverse-kinematics solution with elbow={elbow:+d} "
                    f"reaches r = {target.tolist()} [m] (closest miss {miss:.3g} m). The "
                    "point is outside the workspace or on its boundary."
                )
            return q
        rest_q = self._reference_posture if rest is None else self.check_q(rest, "rest [rad]")
        start = rest_q if q_guess is None else self.check_q(q_guess, "q_guess [rad]")
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows

        def residual(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
            placement = pin.updateFramePlacement(model, data, fid)
            err = target - placement.translation[rows]
            if self._pose:
                err = np.concatenate([err, pin.log3(R_d @ placement.rotation.T)])
            return err, J

        q, miss = ik.posture_newton(
            residual,
            self.inverse_mass_matrix if inertia_weighted else None,
            start,
            rest_q,
            tol,
            200 if max_iter is None else max_iter,
            posture_tol=posture_tol,
        )
        what = f"r = {target.tolist()} [m]" + (" with the given orientation" if self._pose else "")
        if not miss <= tol:
            raise WorkspaceError(
                f"{self._name}: inverse kinematics from the rest posture does not reach {what} "
                f"(closest miss {miss:.3g}). The point is outside the workspace, on its "
                "boundary, or far from the rest posture: move the target or the rest posture."
            )
        bad = self.limit_violations(q)
        if bad:
            raise WorkspaceError(
                f"{self._name}: the inverse-kinematics solution nearest the rest posture for "
                f"{what} is outside the joint limits ({'; '.join(bad)}); move the target, or "
                "choose a rest posture nearer to it."
            )
        return q


def _nearest(name: str, names: Sequence[str]) -> str:
    """``"; did you mean 'x'?"`` for the names closest to ``name``, or ``""``."""
    near = difflib.get_close_matches(name, list(names), n=2, cutoff=0.6)
    return f" (did you mean {' or '.join(repr(n) for n in near)}?)" if near else ""


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _names(value: Any, name: str) -> tuple[str, ...]:
    """``value`` as a tuple of distinct joint names, or :class:`InvalidInputError`."""
    names = tuple(value) if isinstance(value, list | tuple) else None
    if names is None or not all(isinstance(v, str) for v in names):
        raise InvalidInputError(f"{name}: expected a list of joint names, got {quote(value)}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise InvalidInputError(f"{name}: names {repeated} more than once; name each joint once")
    return names


def _lock(model: pin.Model, locked: tuple[str, ...], q_ref: np.ndarray, where: str) -> pin.Model:
    """``model`` without the joints ``locked`` (held at ``q_ref``), or unchanged."""
    if not locked:
        return model
    names = list(model.names)[1:]
    unknown = [j for j in locked if j not in names]
    if unknown:
        hints = "".join(_nearest(j, names) for j in unknown)
        raise ModelLoadError(
            f"locked_joints: {unknown} not among the joints of {where}{hints}; its joints are: "
            f"{names}. Name joints to lock from that list"
        )
    ids = [model.getJointId(j) for j in locked]
    return pin.buildReducedModel(model, ids, q_ref)


def _urdf_name(path: Path) -> str:
    """A bundled URDF's file name (portable across machines), else the absolute path."""
    resolved = path.resolve()
    bundled = urdf_dir().resolve() / resolved.name
    return resolved.name if bundled == resolved else str(resolved)


def _rebuild(
    model, frame, axes, gravity, max_condition, name, source, task="position", posture=None
) -> RobotModel:
    return RobotModel(
        model,
        frame,
        axes,
        gravity,
        max_condition=max_condition,
        name=name,
        source=source,
        task=task,
        reference_posture=posture,
    )
