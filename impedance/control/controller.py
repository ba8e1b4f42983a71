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

Two interfaces share the law (module :mod:`impedance.control.step`):

* continuous time, :meth:`TaskSpaceController.compute`: the torque and the
  state derivative ``dstate`` at one instant, for an ODE integrator (the
  continuous simulation integrates ``dstate`` with the plant);
* discrete time, :meth:`TaskSpaceController.reset` and
  :meth:`TaskSpaceController.step`: the torque to hold over one control
  period and the next state (forward Euler), with the optional torque limits;
  what a real 1 kHz loop calls, and what the sampled simulation calls.

The public methods check their inputs (shapes, finiteness, a singular
Jacobian) and raise package errors naming the argument; the simulator calls
the unchecked ``_compute`` and ``_step`` on its hot path.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from .._validate import all_finite, as_number
from ..errors import InvalidInputError, SingularConfigurationError
from ..model.orientation import orientation_error_batch
from ..model.robot import RobotModel
from ..model.terms import condition, condition_number, singular_values
from ..model.trajectory import TrajectoryPoint
from ..signals import SignalSpec
from .force_sensor import ForceSensor
from .operational import SingularityDamping, operational_torque
from .orientation import OrientationImpedance
from .output import ControlOutput, Kinematics, LawOutput
from .posture import PostureTask
from .step import (
    Command,
    StepState,
    TorqueLimits,
    as_measurement,
    as_reference,
    as_step_state,
    checked_vector,
)
from .torque_map import joint_torque, joint_torque_batch

__all__ = ["DEFAULT_MAX_CONDITION", "TASK_DIAGNOSTICS", "TaskSpaceController"]

DEFAULT_MAX_CONDITION = 1e3
"""The largest condition number of ``J`` that :meth:`TaskSpaceController.compute`
and :meth:`~TaskSpaceController.step` accept without damping (above it they
raise :class:`~impedance.errors.SingularConfigurationError`). On the paper's
arm cond(J) = 1e3 is 0.3 degrees from the stretched elbow (q2 = 5e-3 rad), where the
law's torque for a 1 m/s^2 task acceleration is already some 10^3 times its
value at the paper's postures (cond(J) <= 2.8 along its run; the Panda's and
the UR5's scenarios stay below 10). Damping on (``SingularityDamping``)
replaces the check: the damped inverse bounds the torque instead."""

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
    singularities. The discrete-time API's options: ``limits`` (a
    :class:`~impedance.control.step.TorqueLimits`, default none) saturates and
    rate-limits the torque in :meth:`step`; ``force_sensor`` (a
    :class:`~impedance.control.force_sensor.ForceSensor`) makes :meth:`step`
    take a wrist sensor's reading as its force; ``max_condition`` (default
    :data:`DEFAULT_MAX_CONDITION`) is the largest cond(J) that :meth:`compute`
    and :meth:`step` accept without damping.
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
        limits: TorqueLimits | None = None,
        force_sensor: ForceSensor | None = None,
        max_condition: float = DEFAULT_MAX_CONDITION,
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
        if limits is not None and (not isinstance(limits, TorqueLimits) or limits.dim != model.nq):
            raise InvalidInputError(
                f"limits must be TorqueLimits of {model.nq} joints (or None), got {limits!r}"
            )
        if force_sensor is not None and not isinstance(force_sensor, ForceSensor):
            raise InvalidInputError(
                f"force_sensor must be a ForceSensor or None, got {force_sensor!r}"
            )
        self._max_condition = as_number(max_condition, "max_condition", low=1.0, strict_low=True)
        self._limits = limits if limits is not None and limits.active else None
        self._force_sensor = force_sensor
        self._task_axes = model.task.translation_rows
        self._unlimited = np.zeros(model.nq, dtype=bool)
        self._unlimited.flags.writeable = False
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
    def limits(self) -> TorqueLimits | None:
        """The torque limits :meth:`step` applies (``None``: none)."""
        return self._limits

    @property
    def force_sensor(self) -> ForceSensor | None:
        """The wrist sensor whose readings :meth:`step` takes (``None``: the law's ``f``)."""
        return self._force_sensor

    @property
    def max_condition(self) -> float:
        """The largest cond(J) :meth:`compute` and :meth:`step` accept undamped."""
        return self._max_condition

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
        """The torque map's and the step's parameters that apply, JSON-friendly:
        ``posture`` (a redundant task), ``orientation`` (a pose task),
        ``singularity`` (damping on), ``limits`` (torque limits set). A run
        records them with :meth:`parameters` (``controller_parameters``)."""
        out: dict[str, Any] = {}
        if self._null_space:
            out["posture"] = self._posture.as_dict()
        if self._orientation is not None:
            out["orientation"] = self._orientation.as_dict()
        if self._damping.enabled:
            out["singularity"] = self._damping.as_dict()
        if self._limits is not None:
            out["limits"] = self._limits.as_dict()
        return out

    def compute(
        self,
        t: float,
        q: Any,
        dq: Any,
        f: Any,
        reference: Any,
        state: Any,
    ) -> ControlOutput:
        """Joint torque, state derivative and diagnostics at one instant (the
        continuous-time interface; for a loop at a fixed rate use :meth:`step`).

        ``q`` [rad], ``dq`` [rad/s] are the measured joint state, ``f`` [N] the
        measured contact force on the tip by the environment (world task axes),
        ``reference`` the desired ``(r_d, dr_d, ddr_d)`` at ``t`` [s] (a
        :class:`TrajectoryPoint`, a ``(p, v, a)`` tuple, an object with those
        arrays or ``position, velocity, acceleration``, or a trajectory,
        evaluated at ``t``), ``state`` the controller state (:attr:`state_size`).
        The laws are time-invariant: ``t`` enters only through ``reference``.

        Checks every input (:class:`InvalidInputError` naming it) and, without
        damping, that cond(J) is at most :attr:`max_condition`
        (:class:`SingularConfigurationError`); a non-finite result raises too.
        """
        t = as_number(t, "t [s]")
        n, m = self._model.nq, self.dim
        q = checked_vector(q, n, "q [rad]")
        dq = checked_vector(dq, n, "dq [rad/s]")
        f = checked_vector(f, m, "f [N]")
        reference = as_reference(reference, m, t)
        state = checked_vector(state, self.state_size, "state (the controller state)")
        kinematics = self._model.kinematics(q, dq)
        self._check_conditioning(q, kinematics[2])
        out = self._compute(t, q, dq, f, reference, state, kinematics)
        self._check_output(q, out.tau, out.dstate)
        return out

    def _compute(
        self,
        t: float,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        state: np.ndarray,
        kinematics: tuple[np.ndarray, ...] | None = None,
    ) -> ControlOutput:
        """:meth:`compute` without any check (the simulator's hot path): float
        arrays of the right lengths. ``kinematics`` is the controller model's
        ``kinematics(q, dq)``, when the caller has it already (the simulator
        shares it with an identical plant)."""
        r, dr, J, drift, R = self._model.kinematics(q, dq) if kinematics is None else kinematics
        law = self.law(reference, r, dr, f, state)
        if self._paper_form:
            return ControlOutput(joint_torque(self._model._rnea, q, dq, J, drift, law.u0, f), law)
        return ControlOutput(self._torque(q, dq, J, drift, R, law.u0, f), law)

    # ------------------------------------------------------------ discrete time
    def reset(self, measurement: Any, reference: Any, t: float = 0.0, tau: Any = None) -> StepState:
        """The controller's state at ``t`` [s] for the measured state: ``e(0) =
        r_d - r``, ``de(0) = dr_d - dr`` from the controller model's kinematics at
        ``measurement.q, measurement.dq``, then :meth:`initial_state`.

        ``measurement`` is a :class:`~impedance.control.step.Measurement`, a
        ``(q, dq, f)`` tuple or an object with ``q, dq, f`` (``f`` is not used
        here); ``reference`` as in :meth:`compute` (a trajectory is evaluated at
        ``t``); ``tau`` [N m], optional, the torque applied before ``t`` (the rate
        limit's start; ``None``: the first step is not rate limited).
        """
        t = as_number(t, "t [s]")
        n = self._model.nq
        measured = as_measurement(measurement, n, self._force_sizes())
        point = as_reference(reference, self.dim, t)
        r, dr = self._model.kinematics(measured.q, measured.dq)[:2]
        x = self.initial_state(point.p - r, point.v - dr)
        previous = None if tau is None else checked_vector(tau, n, "tau [N m]").copy()
        return StepState(np.array(x, dtype=float), t, previous)

    def step(self, state: StepState, measurement: Any, reference: Any, dt: float) -> Command:
        """One control step of period ``dt`` [s]: the torque to hold over
        ``[t_k, t_k + dt]`` and the next state (module :mod:`impedance.control.step`)::

            tau_k = J^T (Λ u_0 + μ + p - f) + N^T tau_0      the law at t_k (Section 4)
            x_k+1 = x_k + dt * dx_c(t_k)                      forward Euler, as the sampled mode
            tau_k = the limits applied (``limits``: rate, then saturation)

        ``state`` is what :meth:`reset` or the previous ``Command.state`` returned;
        ``measurement`` the measured ``(q [rad], dq [rad/s], f [N])`` at ``t_k``;
        ``reference`` the desired point at ``t_k`` (as in :meth:`compute`; a
        trajectory is evaluated at ``state.t``).

        **Force convention**: ``f`` is the force on the tip **by the
        environment**, in **world axes**, on the task's axes (eq. 1). A wrist
        F/T sensor reports the opposite (the tool's force on the environment) in
        its own frame: give the controller a
        :class:`~impedance.control.force_sensor.ForceSensor` (``force_sensor=``)
        and pass the sensor's reading (3 forces or a 6-entry wrench, sensor
        frame) as ``f``; it is converted with the task frame's rotation at ``q``.

        Checks every input and raises :class:`InvalidInputError` naming it; a
        cond(J) above :attr:`max_condition` without damping raises
        :class:`SingularConfigurationError`; a non-finite torque raises.
        """
        n = self._model.nq
        state = as_step_state(state, self.state_size, n)
        dt = as_number(dt, "dt [s]", low=0.0, strict_low=True)
        measured = as_measurement(measurement, n, self._force_sizes())
        point = as_reference(reference, self.dim, state.t)
        kinematics = self._model.kinematics(measured.q, measured.dq)
        command = self._step(state, *measured, point, dt, kinematics)
        self._check_output(measured.q, command.tau_requested, command.law.dstate)
        return command

    def _step(
        self,
        state: StepState,
        q: np.ndarray,
        dq: np.ndarray,
        f: np.ndarray,
        reference: TrajectoryPoint,
        dt: float,
        kinematics: tuple[np.ndarray, ...] | None = None,
    ) -> Command:
        """:meth:`step` without the input checks: the sampled simulation's call,
        and the public method's after its checks (one code path). It keeps the
        conditioning check (:attr:`max_condition`): a real loop's safety check."""
        if kinematics is None:
            kinematics = self._model.kinematics(q, dq)
        self._check_conditioning(q, kinematics[2])
        if self._force_sensor is not None:  # the sensor's reading to the law's convention
            f = self._force_sensor.to_world(f, kinematics[4])[self._task_axes]
        out = self._compute(state.t, q, dq, f, reference, state.x, kinematics)
        tau = out.tau
        if self._limits is None:
            limited = self._unlimited
        else:
            tau, limited = self._limits.apply(tau, state.tau, dt)
        x = state.x + dt * out.law.dstate
        return Command(tau, StepState(x, state.t + dt, tau), out.law, out.tau, limited)

    def _force_sizes(self) -> int | tuple[int, ...]:
        """The lengths a measured ``f`` may have: the task's, or a sensor's 3 or 6."""
        return self.dim if self._force_sensor is None else (3, 6)

    def _check_conditioning(self, q: np.ndarray, J: np.ndarray) -> None:
        """:class:`SingularConfigurationError` when cond(J) > :attr:`max_condition`
        and the inverse is not damped."""
        if self._damping.enabled:
            return
        cond = condition_number(J)
        if not cond <= self._max_condition:
            raise SingularConfigurationError(
                f"the task Jacobian is (nearly) singular at q = {np.round(q, 6).tolist()} [rad]: "
                f"cond(J) = {cond:.3g} > max_condition {self._max_condition:.3g}, where the "
                "law's torque grows without bound. Stop the arm, move it away from the "
                "singularity, or damp the inverse ([controller.singularity], SingularityDamping)"
            )

    def _check_output(self, q: np.ndarray, tau: np.ndarray, dstate: np.ndarray) -> None:
        if not (all_finite(tau) and all_finite(dstate)):
            raise SingularConfigurationError(
                f"the law's torque or state derivative is not finite at q = "
                f"{np.round(q, 6).tolist()} [rad] (tau = {tau.tolist()} N m): do not apply it"
            )

    def warm_up(self) -> None:
        """Evaluate the law once, on one sample and on a run of two, at the
        model's reference posture: a law with compiled (numba) code compiles it
        here, or loads it from numba's cache, instead of in the first step.
        The controllers that have such code call it when constructed."""
        q = np.array(self._model.reference_posture, dtype=float)
        r, dr = self._model.kinematics(q, np.zeros_like(q))[:2]
        m = self.dim
        point = TrajectoryPoint(r.copy(), np.zeros(m), np.zeros(m))
        x = np.array(self.initial_state(np.zeros(m), np.zeros(m)), dtype=float)
        self.law(point, r, dr, np.zeros(m), x)
        rows = TrajectoryPoint(*(np.tile(a, (2, 1)) for a in point))
        self.law(
            rows, np.tile(r, (2, 1)), np.tile(dr, (2, 1)), np.zeros((2, m)), np.tile(x, (2, 1))
        )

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
                return joint_torque(model._rnea, q, dq, J, drift, u0, f)
            return np.array([joint_torque(model._rnea, q, dq, J, drift, u, f) for u in u0])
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
            tau = joint_torque_batch(self._model._rnea, q, dq, kin.J, kin.drift, law.u0, f)
            return tau, law
        samples = zip(q, dq, kin.J, kin.drift, kin.R, law.u0, f, strict=True)
        return np.array([self._torque(*sample) for sample in samples]), law
