"""A fixed-base robot loaded into Pinocchio, seen through one task frame.

:class:`RobotModel` is a frozen, validated model: a Pinocchio model (never
modified after loading), its task frame and task (a
:class:`~impedance.model.task.TaskSpace`: the frame's translation along
``task_axes``, or its whole pose), joint limits and reference posture (the SRDF
``default`` of an example-robot-data robot). It evaluates the terms of the
paper's eqs. (1)-(3) at a state ``(q, dq)`` (``M, C, G``, ``J``, ``dJ``, ``r``,
``dr``; ``M_r, C_r, G_r`` of a square task) and solves inverse kinematics.
Its parts: the description it is built on (its base class
:class:`~impedance.model.description.RobotDescription`: the checked model,
frame, task, limits and posture, their properties and the checks of ``q`` and
``r``), loading (:mod:`~impedance.model.loading`), the evaluators (one
:class:`~impedance.model.evaluator.Evaluator`, the only owner of the robot's
``pinocchio.Data``; its module states the conventions of ``r``, ``J``, ``C``),
the IK front end (:func:`impedance.model.inverse_kinematics.inverse_kinematics`).
A task-space force ``f`` [N] is the force the environment exerts on the tip,
world axes (eq. (1)); it enters the joints as ``J^T f``.

Public entry points validate their inputs (``rnea`` and ``aba`` are the checked
:meth:`~RobotModel.inverse_dynamics` and :meth:`~RobotModel.forward_dynamics`);
the hot paths (``kinematics``, ``kinematics_batch``, ``position_and_jacobian``,
``mass_matrix``, ``inverse_mass_matrix``, ``nonlinear_effects`` and the
simulator's and controllers' ``_rnea`` and ``_aba``) take float arrays of
length n and check nothing. Returned arrays are fresh copies. A ``RobotModel``
is not thread-safe (one ``Data``); give each thread or process its own (it
pickles by rebuilding). Its :attr:`~RobotModel.spec` records how it was
loaded, so a result can load it again.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError, ModelLoadError
from ..resources import PAPER_URDF, urdf_dir
from . import example_robots
from . import inverse_kinematics as ik
from .description import RobotDescription
from .evaluator import Evaluator, Kinematics
from .loading import LoadedModel, Source, load_example_robot_data, load_spec, load_urdf
from .paper import PAPER_FRAME, PAPER_GRAVITY
from .spec import RobotSpec
from .terms import (
    JointSpaceTerms,
    OperationalSpaceTerms,
    check_invertible,
    condition,
    operational_space,
    singular_values,
)

__all__ = ["RobotModel"]


class RobotModel(RobotDescription):
    """A fixed-base Pinocchio model with one end-effector frame and task axes.

    Its description (the properties, :meth:`same_robot`, :meth:`check_q`,
    :meth:`check_r`, :meth:`limit_violations`, :meth:`check_limits`) is its base's,
    :class:`~impedance.model.description.RobotDescription`, which checks these parameters.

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
        source: Source | None = None,
        task: str = "position",
        reference_posture: Sequence[float] | np.ndarray | None = None,
    ) -> None:
        super().__init__(
            pin_model,
            frame,
            task_axes,
            gravity,
            max_condition=max_condition,
            name=name,
            source=source,
            task=task,
            reference_posture=reference_posture,
        )
        self._evaluator = Evaluator(self._model, self._model.getFrameId(frame), self._task)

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
        return cls._from_loaded(load_urdf(path, locked_joints), frame, task_axes, gravity, kwargs)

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
        """Load a robot of ``example-robot-data`` by name, e.g. ``("panda",
        "panda_hand_tcp", task="pose", locked_joints=["panda_finger_joint1",
        "panda_finger_joint2"])``. ``locked_joints`` are held at the robot's SRDF
        reference posture, which becomes :attr:`reference_posture` (without them);
        an unknown robot raises :class:`ModelLoadError` naming the nearest names."""
        loaded = load_example_robot_data(robot, locked_joints)
        return cls._from_loaded(loaded, frame, task_axes, gravity, kwargs)

    @classmethod
    def from_spec(cls, spec: RobotSpec, **kwargs: Any) -> RobotModel:
        """Load the robot a :class:`~impedance.model.spec.RobotSpec` records.

        Raises :class:`ModelLoadError` for a model that was built in Python (it
        has no description to load) or whose joints differ from the spec's.
        """
        if not isinstance(spec, RobotSpec):
            raise InvalidInputError(f"spec: expected a RobotSpec, got {type(spec).__name__}")
        common = {"locked_joints": spec.locked_joints, "task": spec.task, **kwargs}
        loaded = load_spec(spec, common.pop("locked_joints"))
        robot = cls._from_loaded(loaded, spec.frame, spec.task_axes, spec.gravity, common)
        if spec.joint_names and robot.joint_names != spec.joint_names:
            raise ModelLoadError(
                f"the robot loaded from {spec.name!r} has joints {list(robot.joint_names)}, "
                f"not the recorded {list(spec.joint_names)}: its description changed"
            )
        return robot

    @classmethod
    def _from_loaded(
        cls, loaded: LoadedModel, frame: str, task_axes: Any, gravity: Any, kwargs: dict[str, Any]
    ) -> RobotModel:
        """The robot of a loader's result; ``kwargs`` (the constructor's keywords)
        override its name and reference posture."""
        kwargs.setdefault("name", loaded.name)
        kwargs.setdefault("reference_posture", loaded.reference_posture)
        return cls(loaded.model, frame, task_axes, gravity, source=loaded.source, **kwargs)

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

    # ------------------------------------------------- evaluation, checked inputs
    def terms(self, q, dq) -> JointSpaceTerms:
        """``M, C, G, J, dJ, r, dr`` at ``(q, dq)`` (eqs. 1-2)."""
        q = self.check_q(q)
        return self._evaluator.terms(q, self.check_q(dq, "dq [rad/s]"))

    def operational_terms(self, q, dq) -> OperationalSpaceTerms:
        """``M_r, C_r, G_r`` of eq. (3) at ``(q, dq)``; needs m = n and a regular ``J``."""
        return operational_space(self.terms(q, dq), max_condition=self._max_condition)

    def forward_kinematics(self, q) -> np.ndarray:
        """Tip position ``r = Phi(q)`` [m] (eq. 2), world frame, task axes."""
        return self._evaluator.position(self.check_q(q))

    def jacobian(self, q) -> np.ndarray:
        """Task Jacobian ``J(q)``, (m, n): [m/rad] translation rows, then [rad/rad]
        angular rows for a pose."""
        return self._evaluator.jacobian(self.check_q(q))

    def frame_rotation(self, q) -> np.ndarray:
        """The task frame's rotation at ``q`` [rad]: frame axes in world axes, (3, 3)."""
        return self._evaluator.frame_rotation(self.check_q(q))

    def inverse_dynamics(self, q, dq, ddq) -> np.ndarray:
        """Joint torque [N m] that produces ``ddq`` at ``(q, dq)`` with no contact (RNEA):
        ``M ddq + C dq + G``."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return self._rnea(q, dq, self.check_q(ddq, "ddq [rad/s^2]"))

    def forward_dynamics(self, q, dq, tau, f=None) -> np.ndarray:
        """Joint acceleration [rad/s^2] from eq. (1), ``M ddq + C dq + G = tau + J^T f``
        (ABA), with ``f`` [N] the task-space force on the tip (world axes)."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        tau = self.check_q(tau, "tau [N m]")
        if f is not None:
            J = self._evaluator.jacobian(q)
            tau = tau + J[: self.task_dim].T @ self.check_r(f, "f [N]")
        return self._aba(q, dq, tau)

    rnea = inverse_dynamics
    aba = forward_dynamics

    def kinetic_energy(self, q, dq) -> float:
        """``0.5 dq^T M dq`` [J]."""
        q, dq = self.check_q(q), self.check_q(dq, "dq [rad/s]")
        return self._evaluator.kinetic_energy(q, dq)

    def potential_energy(self, q) -> float:
        """Gravitational potential energy [J], zero at the world origin's height."""
        return self._evaluator.potential_energy(self.check_q(q))

    # ------------------------------------------------------- hot paths, unchecked
    def kinematics(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """``(r [m], dr [m/s], J, dJ @ dq, R)`` in one pass, unchecked: what a
        task-space controller needs (:meth:`.evaluator.Evaluator.kinematics`)."""
        return self._evaluator.kinematics(q, dq)

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """:meth:`kinematics` at every sample of ``q, dq`` (N, n), unchecked: ``r``, ``dr``
        (N, :attr:`task_dim`), ``J`` (N, m, n), ``dJ @ dq`` (N, m), ``R`` (N, 3, 3)."""
        return self._evaluator.kinematics_batch(q, dq)

    def position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(r, J)`` at ``q`` in one pass (translation axes, all m rows), unchecked."""
        return self._evaluator.position_and_jacobian(q)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)`` [kg m^2] (CRBA), symmetric. No validation (hot path)."""
        return self._evaluator.mass_matrix(q)

    def inverse_mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """``M(q)^-1`` [1/(kg m^2)] (``computeMinverse``), symmetric. No validation."""
        return self._evaluator.inverse_mass_matrix(q)

    def nonlinear_effects(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``C(q, dq) dq + G(q)`` [N m] (RNEA at zero acceleration). No validation."""
        return self._evaluator.nonlinear_effects(q, dq)

    def _rnea(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """``M ddq + C dq + G`` [N m] (RNEA): :meth:`inverse_dynamics` unchecked."""
        return self._evaluator.rnea(q, dq, ddq)

    def _aba(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under ``tau`` [N m] (ABA), no contact:
        :meth:`forward_dynamics` unchecked."""
        return self._evaluator.aba(q, dq, tau)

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
        return check_invertible(self._evaluator.jacobian(q), q, max_condition=self._max_condition)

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

        A square position task (m = n, the paper's arm) takes the solution whose
        last joint angle has the sign ``elbow`` (+1 or -1; for the planar arm +1
        is ``q2 > 0``, docs/paper-reading.md), from a fan of seeds or ``q_guess``.
        A redundant (m < n) or pose task is solved from ``q_guess`` (default
        ``rest``), the redundancy resolved towards ``rest`` (default
        :attr:`reference_posture`) in joint angles, or with ``inertia_weighted``
        in the dynamically consistent null space, to ``posture_tol`` [rad]; the
        solution must lie within the joint limits. How:
        :func:`impedance.model.inverse_kinematics.inverse_kinematics`.

        Raises :class:`WorkspaceError` when no solution reaches the target to
        ``tol`` ([m], and [rad] for the orientation).
        """
        return ik.inverse_kinematics(
            self,
            self._evaluator,
            r,
            elbow,
            q_guess=q_guess,
            orientation=orientation,
            rest=rest,
            tol=tol,
            max_iter=max_iter,
            posture_tol=posture_tol,
            inertia_weighted=inertia_weighted,
        )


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
