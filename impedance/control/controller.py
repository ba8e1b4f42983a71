"""The controller interface: a task-space law around the shared torque map.

Every controller here commands, on the task's translation rows::

    u_0 = r̈_d + A_hat (dr_d - dr) + B_hat (r_d - r) - c_hat

and maps it to joint torque with the control law of Section 4, extended to
any task with m <= n rows (docs/paper-reading.md, "Redundant and spatial
arms")::

    tau = J^T (Λ u_0 + μ + p - f) + N^T tau_0

Controllers differ only in how ``A_hat, B_hat, c_hat`` are produced: adapted
(the paper's scheme, :mod:`impedance.control.adaptive`), constant (classical
impedance, eq. 4) or with an integral of the force error
(:mod:`impedance.control.baselines`). What the base adds, for every law:

* a pose task's angular rows: a fixed orientation impedance
  (:class:`~impedance.control.orientation.OrientationImpedance`) gives their
  ``u_0``;
* a redundant task's null space: the posture torque ``tau_0``
  (:class:`~impedance.control.posture.PostureTask`, by default toward the
  robot's reference posture);
* near a singularity, the damped inverse of
  :class:`~impedance.control.operational.SingularityDamping` (off by default).

Which form evaluates the torque, at each sample: with a square ``J`` (m = n)
and no damping at that sample, the paper's form
(:func:`~impedance.control.torque_map.joint_torque`: RNEA at
``J^{-1}(u_0 - J̇ q̇)`` minus ``J^T f``), which keeps the paper's runs
bit-for-bit what they were; otherwise the operational form
(:func:`~impedance.control.operational.operational_torque`). Both are the
same equation (tested to round-off).

A subclass implements :meth:`TaskSpaceController.law`, a plain function of
arrays that broadcasts over leading axes, and names what it records in
:attr:`~TaskSpaceController.DIAGNOSTICS` (fields of its law output).

A controller holds no mutable state: its evolving state is a flat vector that
the simulator integrates with the plant, and :meth:`compute` is a pure function
of its inputs (the robot model's Pinocchio ``Data`` is scratch space, never
read before it is written).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import InvalidInputError
from ..model.orientation import orientation_error_batch
from ..model.robot import RobotModel
from ..model.terms import condition, singular_values
from ..model.trajectory import TrajectoryPoint
from ..signals import SignalSpec
from .operational import SingularityDamping, operational_torque
from .orientation import OrientationImpedance
from .output import ControlOutput, Kinematics, LawOutput
from .posture import PostureTask
from .torque_map import joint_torque, joint_torque_batch

__all__ = ["TASK_DIAGNOSTICS", "TaskSpaceController"]

TASK_DIAGNOSTICS: dict[str, SignalSpec] = {
    "cond_J": SignalSpec("", "condition number of J", "scalar"),
    "damping": SignalSpec("1/kg", "singularity damping λ²", "scalar"),
    "e_R": SignalSpec("rad", "orientation error log3(R_d Rᵀ)", "vector"),
}
"""What the torque map records besides the law (:meth:`TaskSpaceController.task_diagnostics`):
``cond_J`` and ``damping`` whenever the operational form can be used (a
redundant or pose task, or damping on), ``e_R`` for a pose task. The paper's
square, undamped task records none of them (its results are those of before)."""


class TaskSpaceController(ABC):
    """Base of the controllers: the torque map around a task-space law.

    ``model`` is the controller's model of the robot (it may differ from the
    plant's); its task has m <= n rows (:mod:`impedance.model.task`).
    ``posture`` (a :class:`PostureTask`; default: toward the model's reference
    posture with its default gains) drives a redundant task's null space;
    ``orientation`` (an :class:`OrientationImpedance`) is required by a pose
    task and refused by a position task; ``damping`` (a
    :class:`SingularityDamping`, default off) damps the inverse near
    singularities.
    """

    name: ClassVar[str] = "task-space"
    """The controller's kind, as a scenario names it (``controller.kind``)."""

    DIAGNOSTICS: ClassVar[Mapping[str, SignalSpec]] = {}
    """What :meth:`diagnostics` records: fields of the law's output by name,
    with unit, label and shape kind. Every controller records ``u0``."""

    def __init__(
        self,
        model: RobotModel,
        *,
        posture: PostureTask | None = None,
        orientation: OrientationImpedance | None = None,
        damping: SingularityDamping | None = None,
    ) -> None:
        if not isinstance(model, RobotModel):
            raise InvalidInputError(f"model must be a RobotModel, got {type(model).__name__}")
        self._model = model
        task = model.task
        if task.is_pose and not isinstance(orientation, OrientationImpedance):
            raise InvalidInputError(
                f"{model.name}: a pose task needs an orientation impedance for its angular rows "
                f"(orientation=OrientationImpedance(...); in a scenario the [orientation] table), "
                f"got {orientation!r}"
            )
        if not task.is_pose and orientation is not None:
            raise InvalidInputError(
                f"{model.name}: orientation given for a position task ({task.describe()}): it "
                "has no angular rows; use task = 'pose' for a full pose"
            )
        if posture is None:
            posture = PostureTask.create(model)
        if not isinstance(posture, PostureTask) or posture.rest.shape != (model.nq,):
            raise InvalidInputError(
                f"posture must be a PostureTask of {model.nq} joints, got {posture!r}"
            )
        damping = SingularityDamping() if damping is None else damping
        if not isinstance(damping, SingularityDamping):
            raise InvalidInputError(f"damping must be a SingularityDamping, got {damping!r}")
        self._orientation = orientation
        self._posture = posture
        self._damping = damping
        self._square = task.dim == model.nq
        self._paper_form = self._square and not task.is_pose and not damping.enabled
        """The paper's task: square, translation only, never damped (RNEA form always)."""
        self._null_space = not self._square
        self._pose = task.is_pose
        self._translation = slice(0, task.translation_dim)

    @property
    def model(self) -> RobotModel:
        return self._model

    @property
    def posture(self) -> PostureTask:
        """The posture task (applied to a redundant task's null space)."""
        return self._posture

    @property
    def orientation(self) -> OrientationImpedance | None:
        """The orientation impedance of a pose task (``None`` for a position task)."""
        return self._orientation

    @property
    def damping(self) -> SingularityDamping:
        """The damped inverse's schedule."""
        return self._damping

    @property
    def diagnostic_specs(self) -> dict[str, SignalSpec]:
        """Everything a run of this controller records: :attr:`DIAGNOSTICS` (the
        law's) and the torque map's (:data:`TASK_DIAGNOSTICS`) that apply."""
        return {**self.DIAGNOSTICS, **{name: TASK_DIAGNOSTICS[name] for name in self._task_names()}}

    def _task_names(self) -> tuple[str, ...]:
        if self._paper_form:
            return ()
        return ("cond_J", "damping", "e_R") if self._pose else ("cond_J", "damping")

    @property
    def dim(self) -> int:
        """Task dimension m."""
        return self._model.task_dim

    @property
    @abstractmethod
    def state_size(self) -> int:
        """Length of the controller's flat state vector."""

    @abstractmethod
    def initial_state(self, e0: Any, de0: Any) -> np.ndarray:
        """The controller state at t = 0, given the initial errors e(0) [m], de(0) [m/s]."""

    @abstractmethod
    def law(
        self,
        reference: TrajectoryPoint,
        r: np.ndarray,
        dr: np.ndarray,
        f: np.ndarray,
        state: np.ndarray,
    ) -> LawOutput:
        """The task-space law: ``u_0`` and the state derivative from the reference,
        the measured tip position [m], velocity [m/s] and contact force [N], and
        the controller state. Broadcasts over leading axes."""

    def diagnostics(self, law: LawOutput) -> dict[str, np.ndarray]:
        """The law output's :attr:`DIAGNOSTICS` fields, by name."""
        return {name: getattr(law, name) for name in self.DIAGNOSTICS}

    def parameters(self) -> dict[str, Any]:
        """The controller's constant parameters, JSON-friendly (stored with results)."""
        return {}

    def task_parameters(self) -> dict[str, Any]:
        """The torque map's parameters that apply, JSON-friendly: ``posture`` (a
        redundant task), ``orientation`` (a pose task), ``singularity`` (damping on)."""
        out: dict[str, Any] = {}
        if self._null_space:
            out["posture"] = self._posture.as_dict()
        if self._orientation is not None:
            out["orientation"] = self._orientation.as_dict()
        if self._damping.enabled:
            out["singularity"] = self._damping.as_dict()
        return out

    def compute(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        state: np.ndarray,
        kinematics: tuple[np.ndarray, ...] | None = None,
    ) -> ControlOutput:
        """Joint torque, state derivative and diagnostics at one instant.

        ``q`` [rad], ``dq`` [rad/s] are the measured joint state, ``f`` [N] the
        measured contact force on the tip, ``reference`` the desired
        ``(r_d, dr_d, ddr_d)`` at ``t`` [s], ``state`` the controller state.
        The laws are time-invariant: ``t`` enters only through ``reference``.
        ``kinematics`` is the controller model's ``kinematics(q, dq)``, when
        the caller has it already (the simulator shares it with an identical plant).
        """
        r, dr, J, drift, R = self._model.kinematics(q, dq) if kinematics is None else kinematics
        law = self.law(reference, r, dr, f, state)
        if self._paper_form:
            return ControlOutput(joint_torque(self._model.rnea, q, dq, J, drift, law.u0, f), law)
        return ControlOutput(self._torque(q, dq, J, drift, R, law.u0, f), law)

    def _torque(self, q, dq, J, drift, R, u0, f) -> np.ndarray:
        """The torque of one sample beyond the paper's task (module docstring);
        ``u0`` (m_t,), or (k, m_t) for k torques at the same state."""
        damping = self._damping.at(singular_values(J)[-1]) if self._damping.enabled else 0.0
        if self._pose:
            u_omega, _ = self._orientation.acceleration(R, J[3:] @ dq)  # type: ignore[union-attr]
            if u0.ndim > 1:  # k accelerations at one state: the same angular rows for each
                u_omega = np.broadcast_to(u_omega, (*u0.shape[:-1], 3))
            u0 = np.concatenate((u0, u_omega), axis=-1)
        model = self._model
        if self._square and damping == 0.0:
            if self._pose:  # the contact force acts on the translation rows only
                f = np.concatenate((f, np.zeros(3)))
            if u0.ndim == 1:
                return joint_torque(model.rnea, q, dq, J, drift, u0, f)
            return np.array([joint_torque(model.rnea, q, dq, J, drift, u, f) for u in u0])
        h = model.nonlinear_effects(q, dq)
        tau0 = None
        if self._null_space:
            posture = self._posture
            M = model.mass_matrix(q) if posture.inertia_weighted else None
            tau0 = posture.torque(q, dq, M, h)
        return operational_torque(model.inverse_mass_matrix(q), h, J, drift, u0, f, tau0, damping)

    def compute_states(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: tuple[np.ndarray, ...],
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` at one plant state ``(q, dq)`` (measured ``f``, its
        ``kinematics``) for k controller ``states`` (k, state_size): the torques
        (k, n) and the law's output (k, ...). The torque map is affine in ``u_0``:
        its factorisation is shared by the k torques (what the closed loop's
        Jacobian needs: :meth:`impedance.sim.closed_loop.ClosedLoop.jacobian`)."""
        k = len(states)

        def rows(a: np.ndarray) -> np.ndarray:
            return np.broadcast_to(a, (k, *np.shape(a)))

        reference_rows = TrajectoryPoint(*(rows(a) for a in reference))
        if self._paper_form:  # as compute_batch on k copies of the state (the paper's runs)
            kinematics_rows = Kinematics(*(rows(a) for a in kinematics))
            return self.compute_batch(
                rows(q), rows(dq), rows(f), reference_rows, states, kinematics_rows
            )
        r, dr, J, drift, R = kinematics
        law = self.law(reference_rows, rows(r), rows(dr), rows(f), states)
        return self._torque(q, dq, J, drift, R, law.u0, f), law

    def task_diagnostics(self, kinematics: Kinematics) -> dict[str, np.ndarray]:
        """The torque map's diagnostics over a run (:data:`TASK_DIAGNOSTICS`,
        those of :attr:`diagnostic_specs`) from the controller model's kinematics."""
        names = self._task_names()
        if not names:
            return {}
        sigma = np.array([singular_values(J) for J in kinematics.J])
        out = {
            "cond_J": np.array([condition(s) for s in sigma]),
            "damping": np.array([self._damping.at(s[-1]) for s in sigma]),
        }
        if self._pose:
            out["e_R"] = orientation_error_batch(self._orientation.target, kinematics.R)  # type: ignore[union-attr]
        return out

    def kinematics_batch(self, q: np.ndarray, dq: np.ndarray) -> Kinematics:
        """The controller model's kinematics at every sample of a run (N, n)."""
        return Kinematics(*self._model.kinematics_batch(q, dq))

    def compute_batch(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        states: np.ndarray,
        kinematics: Kinematics | None = None,
    ) -> tuple[np.ndarray, LawOutput]:
        """:meth:`compute` over a run: arrays with a leading sample axis N.

        ``kinematics`` is :meth:`kinematics_batch` of the same ``q, dq``, when
        the caller has it already. Returns the torques (N, n) and the law's
        output, evaluated by the same :meth:`law` in one vectorised call.
        """
        kin = self.kinematics_batch(q, dq) if kinematics is None else kinematics
        law = self.law(reference, kin.r, kin.dr, f, states)
        if self._paper_form:
            tau = joint_torque_batch(self._model.rnea, q, dq, kin.J, kin.drift, law.u0, f)
            return tau, law
        samples = zip(q, dq, kin.J, kin.drift, kin.R, law.u0, f, strict=True)
        return np.array([self._torque(*sample) for sample in samples]), law
