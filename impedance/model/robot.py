"""A fixed-base robot loaded into Pinocchio, seen through one task-space point.

:class:`RobotModel` evaluates the terms of the paper's eq. (1)-(3) at a state
``(q, dq)``: the joint-space dynamics ``M, C, G``, the task Jacobian ``J`` and
its time derivative ``dJ``, the tip position ``r`` and velocity ``dr``, and
(via :func:`~impedance.model.terms.operational_space`) the operational-space
terms ``M_r, C_r, G_r``.

Conventions

* ``r`` is the position [m] of the end-effector frame's origin in the world
  frame, restricted to the chosen ``task_axes`` (default ``("x", "y")``).
* ``J`` [m/rad] is made of the same rows of the frame Jacobian expressed in
  ``LOCAL_WORLD_ALIGNED`` (the frame's origin, world axes), so ``dr = J dq``.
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

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from .._native import captured_stderr
from .._validate import as_number, as_vector
from ..errors import (
    InvalidInputError,
    ModelLoadError,
    UnknownFrameError,
    WorkspaceError,
)
from ..resources import PAPER_URDF, urdf_dir
from . import inverse_kinematics as ik
from .paper import PAPER_FRAME, PAPER_GRAVITY
from .spec import RobotSpec, check_task_axes
from .terms import (
    JointSpaceTerms,
    OperationalSpaceTerms,
    check_invertible,
    condition,
    operational_space,
    singular_values,
)

__all__ = ["RobotModel"]

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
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
        World translation components that form ``r``, e.g. ``("x", "y")``.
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
    """

    def __init__(
        self,
        pin_model: pin.Model,
        frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | np.ndarray | None = None,
        *,
        max_condition: float = 1e6,
        name: str | None = None,
        source: tuple[str, str, tuple[str, ...]] | None = None,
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
            frames = ", ".join(f.name for f in model.frames)
            raise UnknownFrameError(
                f"frame {frame!r} is not in model {model.name!r}; its frames are: {frames}"
            )
        self._axes = _check_task_axes(task_axes, model.nv)
        if gravity is not None:
            g = as_vector(gravity, 3, "gravity [m/s^2]")
            model.gravity = pin.Motion(g, np.zeros(3))
        self._max_condition = as_number(max_condition, "max_condition", low=1.0, strict_low=True)
        self._model = model
        self._data = model.createData()
        self._frame_name = frame
        self._frame_id = model.getFrameId(frame)
        self._rows = np.array([_AXIS_INDEX[a] for a in self._axes])
        first = int(self._rows[0])
        consecutive = np.array_equal(self._rows, np.arange(first, first + len(self._rows)))
        task_rows: Any = slice(first, first + len(self._rows)) if consecutive else self._rows
        self._jacobian_rows = (task_rows, None) if model.nv == 1 else task_rows
        """The task rows of a fresh 6 x n frame Jacobian: a slice where possible,
        for a view (an index array would copy, at 1 us a call on the hot path).
        With one joint, Pinocchio's bindings return that Jacobian as a vector (6,),
        so the index also restores its column."""
        self._zero_v = np.zeros(model.nv)
        self._zero_v.flags.writeable = False
        self._name = name or model.name
        self._source = source if source is not None else ("model", self._name, ())

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        frame: str,
        task_axes: Sequence[str] = ("x", "y"),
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
        task_axes: Sequence[str],
        gravity: Sequence[float] | None = None,
        *,
        locked_joints: Sequence[str] = (),
        **kwargs: Any,
    ) -> RobotModel:
        """Load a robot of ``example-robot-data`` by name, e.g.
        ``RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y", "z"))``;
        ``locked_joints`` are held at the robot's reference posture ``q0``."""
        import example_robot_data  # lazy: its import loads every robot's loader

        if not isinstance(robot, str):
            raise InvalidInputError(f"robot: expected an example-robot-data name, got {robot!r}")
        try:
            wrapper = example_robot_data.load(robot)
        except Exception as exc:
            raise ModelLoadError(f"example-robot-data could not load {robot!r}: {exc}") from exc
        locked = _names(locked_joints, "locked_joints")
        model = _lock(wrapper.model, locked, np.asarray(wrapper.q0), robot)
        kwargs.setdefault("name", robot)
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
        common = {"locked_joints": spec.locked_joints, **kwargs}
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
        """Task-space dimension m."""
        return len(self._axes)

    @property
    def task_axes(self) -> tuple[str, ...]:
        return self._axes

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
        )

    def __repr__(self) -> str:
        return (
            f"RobotModel(name={self._name!r}, n={self.nq}, frame={self._frame_name!r}, "
            f"task_axes={self._axes}, gravity={self.gravity.tolist()})"
        )

    def same_robot(self, other: RobotModel) -> bool:
        """True when ``other`` has the same Pinocchio model (kinematics, inertias,
        gravity), end-effector frame and task axes, so it computes the same values."""
        return (
            isinstance(other, RobotModel)
            and self._frame_name == other._frame_name
            and self._axes == other._axes
            and self._model == other._model
        )

    # ---------------------------------------------------------------- validation
    def check_q(self, q, name: str = "q [rad]") -> np.ndarray:
        """``q`` as a new finite vector of length n, or :class:`InvalidInputError`."""
        return as_vector(q, self.nq, f"{self._name}: {name}")

    def check_r(self, r, name: str = "r [m]") -> np.ndarray:
        """``r`` as a new finite vector of length m, or :class:`InvalidInputError`."""
        return as_vector(r, self.task_dim, f"{self._name}: {name}")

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
        return JointSpaceTerms(q=q, dq=dq, M=M, C=C, G=G, J=J, dJ=dJ, r=r, dr=J @ dq)

    def operational_terms(self, q, dq) -> OperationalSpaceTerms:
        """``M_r, C_r, G_r`` of eq. (3) at ``(q, dq)``; needs m = n and a regular ``J``."""
        return operational_space(self.terms(q, dq), max_condition=self._max_condition)

    def forward_kinematics(self, q) -> np.ndarray:
        """Tip position ``r = Phi(q)`` [m] (eq. 2), world frame, task axes."""
        return self._fk(self.check_q(q))

    def jacobian(self, q) -> np.ndarray:
        """Task Jacobian ``J(q)`` [m/rad], (m, n)."""
        q = self.check_q(q)
        J6 = pin.computeFrameJacobian(self._model, self._data, q, self._frame_id, _LWA)
        return J6[self._jacobian_rows]

    def kinematics(self, q, dq) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(r, dr, J, dJ @ dq)``: what a task-space controller needs, in one pass.

        ``dJ @ dq`` [m/s^2] is the tip's classical acceleration at zero joint
        acceleration. No validation: the caller passes float arrays of length n.
        """
        model, data, fid, rows = self._model, self._data, self._frame_id, self._rows
        pin.forwardKinematics(model, data, q, dq, self._zero_v)
        r = pin.updateFramePlacement(model, data, fid).translation[rows]
        drift = pin.getFrameClassicalAcceleration(model, data, fid, _LWA).linear[rows]
        J = pin.computeFrameJacobian(model, data, q, fid, _LWA)[self._jacobian_rows]
        return r, J @ dq, J, drift

    def kinematics_batch(
        self, q: np.ndarray, dq: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`kinematics` at every sample of ``q, dq`` (N, n): arrays
        ``r`` (N, m), ``dr`` (N, m), ``J`` (N, m, n) and ``dJ @ dq`` (N, m)."""
        N, m = len(q), self.task_dim
        r, dr = np.empty((N, m)), np.empty((N, m))
        J, drift = np.empty((N, m, self.nq)), np.empty((N, m))
        for k in range(N):
            r[k], dr[k], J[k], drift[k] = self.kinematics(q[k], dq[k])
        return r, dr, J, drift

    def rnea(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """``M ddq + C dq + G`` [N m] (RNEA). No validation: the hot-path twin of
        :meth:`inverse_dynamics` for float arrays of length n."""
        return pin.rnea(self._model, self._data, q, dq, ddq).copy()

    def aba(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under joint torque ``tau`` (ABA), no contact.
        No validation: the hot-path twin of :meth:`forward_dynamics`."""
        return pin.aba(self._model, self._data, q, dq, tau).copy()

    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(r, J)`` at ``q`` in one pass. No validation (hot path)."""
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
            tau = tau + self.jacobian(q).T @ self.check_r(f, "f [N]")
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
        tol: float = 1e-12,
        max_iter: int = 100,
    ) -> np.ndarray:
        """Joint positions [rad] that put the tip at ``r`` [m] (square task, m = n).

        ``elbow`` (+1 or -1) selects the solution by the sign of the last joint
        angle: for the planar arm, +1 is the elbow solution with ``q2 > 0``
        (docs/paper-reading.md). Solved by damped Newton iterations
        (:mod:`impedance.model.inverse_kinematics`) from a fan of seeds (or
        from ``q_guess``); angles are wrapped to [-pi, pi). Raises
        :class:`WorkspaceError` when no solution of that elbow reaches ``r`` to
        ``tol`` [m].
        """
        if self.task_dim != self.nq:
            raise InvalidInputError(
                f"inverse_kinematics needs as many task axes as joints, got m={self.task_dim}, "
                f"n={self.nq}"
            )
        if elbow not in (1, -1) or isinstance(elbow, bool):
            raise InvalidInputError(f"elbow must be +1 or -1, got {elbow!r}")
        target = self.check_r(r)
        if q_guess is not None:
            starts = [self.check_q(q_guess, "q_guess [rad]")]
        else:
            starts = ik.seeds(self.nq, elbow)
        q, miss = ik.solve(
            self.position_and_jacobian, self._fk, target, elbow, starts, tol, max_iter
        )
        if q is None:
            raise WorkspaceError(
                f"{self._name}: no inverse-kinematics solution with elbow={elbow:+d} reaches "
                f"r = {target.tolist()} [m] (closest miss {miss:.3g} m). The point is "
                "outside the workspace or on its boundary."
            )
        return q


def _check_task_axes(task_axes: Sequence[str], n: int) -> tuple[str, ...]:
    axes = check_task_axes(task_axes)
    if len(axes) > n:
        raise InvalidInputError(
            f"task_axes {axes} has {len(axes)} axes but the robot has only {n} joints"
        )
    return axes


def _names(value: Any, name: str) -> tuple[str, ...]:
    if isinstance(value, str) or not all(isinstance(v, str) for v in value):
        raise InvalidInputError(f"{name}: expected a list of joint names, got {value!r}")
    return tuple(value)


def _lock(model: pin.Model, locked: tuple[str, ...], q_ref: np.ndarray, where: str) -> pin.Model:
    """``model`` without the joints ``locked`` (held at ``q_ref``), or unchanged."""
    if not locked:
        return model
    names = list(model.names)[1:]
    unknown = [j for j in locked if j not in names]
    if unknown:
        raise ModelLoadError(f"locked_joints: {unknown} not among the joints of {where}: {names}")
    ids = [model.getJointId(j) for j in locked]
    return pin.buildReducedModel(model, ids, q_ref)


def _urdf_name(path: Path) -> str:
    """A bundled URDF's file name (portable across machines), else the absolute path."""
    resolved = path.resolve()
    bundled = urdf_dir().resolve() / resolved.name
    return resolved.name if bundled == resolved else str(resolved)


def _rebuild(model, frame, axes, gravity, max_condition, name, source) -> RobotModel:
    return RobotModel(
        model, frame, axes, gravity, max_condition=max_condition, name=name, source=source
    )
