"""The controller interface: a task-space law around the shared torque map.

Every controller here commands, on the task's translation rows::

    u_0 = r̈_d + A_hat (dr_d - dr) + B_hat (r_d - r) - c_hat

and maps it to joint torque with the control law of Section 4, extended to
any task with m <= n rows (docs/paper-reading.md, "Redundant and spatial
arms"; :mod:`impedance.control.operational`)::

    tau = J^T (Λ u_0 + μ + p - f) + N^T tau_0

Controllers differ only in how ``A_hat, B_hat, c_hat`` are produced: adapted
(the paper's scheme, :mod:`impedance.control.adaptive`), constant (classical
impedance, eq. 4) or with an integral of the force error
(:mod:`impedance.control.baselines`). What the map adds to a law is the task's,
chosen once when the controller is built (:mod:`impedance.control.tasks`):
nothing for a square position task (the paper's), the posture torque ``tau_0``
in a redundant task's null space, an orientation impedance on a pose's angular
rows; and the damped inverse near singularities (:class:`SingularityDamping`).

A subclass implements :meth:`TaskSpaceController.law`, a plain function of
arrays that broadcasts over leading axes, its state's length
(:attr:`~TaskSpaceController.law_state_size`) and start
(:meth:`~TaskSpaceController.initial_law_state`), and names what it records in
:attr:`~TaskSpaceController.DIAGNOSTICS`. The controller's state is the law's
followed by the task's (:attr:`TaskStrategy.state_size
<impedance.control.tasks.base.TaskStrategy.state_size>`: the three states of a
surface-following pose task's normal filter, else none): the law sees its own
slice, the task its own, and ``dstate`` joins their derivatives. A
controller holds no mutable state: its state is a flat vector that the
simulator integrates with the plant, and :meth:`compute` is a pure function
of its inputs (the robot model's Pinocchio ``Data`` is scratch space, never
read before it is written). Two interfaces
share the law: continuous time (:meth:`~TaskSpaceController.compute`, for an
ODE integrator) and discrete time (:meth:`~TaskSpaceController.reset`,
:meth:`~TaskSpaceController.step`: a real loop's and the sampled simulation's
call; :mod:`impedance.control.step`). The public methods check their inputs
(:mod:`impedance.control.checks`); the simulator calls the unchecked
``_compute`` and ``_step``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from .._validate import as_number
from ..errors import InvalidInputError
from ..model.robot import RobotModel
from ..model.trajectory import TrajectoryPoint
from ..signals import SignalSpec
from .checks import DEFAULT_MAX_CONDITION, check_conditioning, check_finite_output
from .force_sensor import ForceSensor, as_force_sensor
from .operational import SingularityDamping
from .orientation import OrientationImpedance
from .output import ControlOutput, LawOutput
from .posture import PostureTask
from .run_evaluation import RunEvaluation
from .step import (
    Command,
    StepState,
    TorqueLimits,
    as_limits,
    as_measurement,
    as_reference,
    as_step_state,
    checked_vector,
)
from .tasks.base import TASK_DIAGNOSTICS, TaskStrategy
from .tasks.choice import choose_task, task_options

__all__ = ["DEFAULT_MAX_CONDITION", "TASK_DIAGNOSTICS", "TaskSpaceController"]


class TaskSpaceController(RunEvaluation, ABC):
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
        options = task_options(model, posture, orientation, damping)
        self._limits = as_limits(limits, model.nq)
        self._force_sensor = as_force_sensor(force_sensor)
        self._max_condition = as_number(max_condition, "max_condition", low=1.0, strict_low=True)
        self._task_axes = model.task.translation_rows
        self._force_sizes = self.dim if force_sensor is None else (3, 6)
        """The lengths a measured ``f`` may have: the task's, or a sensor's 3 or 6."""
        self._unlimited = np.zeros(model.nq, dtype=bool)
        self._unlimited.flags.writeable = False
        self._posture, self._orientation, self._damping = options
        self._task: TaskStrategy = choose_task(model, options)
        """The task's torque map, diagnostics and parameters: chosen once, here."""
        self._task_states = self._task.state_size
        """The task's states (after the law's in the flat state): 0 but for a filter."""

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
        return {**self.DIAGNOSTICS, **{name: TASK_DIAGNOSTICS[name] for name in self._task.names}}

    @property
    def dim(self) -> int:
        """Task dimension m."""
        return self._model.task_dim

    @property
    @abstractmethod
    def law_state_size(self) -> int:
        """Length of the law's state (the first entries of the flat state)."""

    @abstractmethod
    def initial_law_state(self, e0: Any, de0: Any) -> np.ndarray:
        """The law's state at t = 0, given the initial errors e(0) [m], de(0) [m/s]."""

    @property
    def state_size(self) -> int:
        """Length of the controller's flat state vector: the law's, then the
        task's (:attr:`task_state_size`)."""
        return self.law_state_size + self._task_states

    @property
    def task_state_size(self) -> int:
        """The task's states after the law's: 3 for a pose task whose followed
        normal is filtered (:mod:`impedance.control.surface_following`), else 0."""
        return self._task_states

    def initial_state(self, e0: Any, de0: Any) -> np.ndarray:
        """The controller state at t = 0, given the initial errors e(0) [m],
        de(0) [m/s]: :meth:`initial_law_state`, then the task's (zero: the
        normal filter starts as out of contact)."""
        x = self.initial_law_state(e0, de0)
        if not self._task_states:
            return x
        return np.concatenate((x, np.zeros(self._task_states)))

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
        out = self._task.parameters()
        if self._limits is not None:
            out["limits"] = self._limits.as_dict()
        return out

    def compute(
        self, t: float, q: Any, dq: Any, f: Any, reference: Any, state: Any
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
        Checks every input (:class:`InvalidInputError` naming it), cond(J) and a
        finite result (:class:`SingularConfigurationError`; :mod:`~impedance.control.checks`).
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
        check_finite_output(q, out.tau, out.dstate)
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
        """:meth:`compute` without any check (the simulator's hot path); ``kinematics``
        is the controller model's ``kinematics(q, dq)`` when the caller has it."""
        r, dr, J, drift, R = self._model.kinematics(q, dq) if kinematics is None else kinematics
        x, z = self._split(state)
        law = self.law(reference, r, dr, f, x)
        tau = self._task.torque(q, dq, J, drift, R, law.u0, f, z)
        if z is None:
            return ControlOutput(tau, law)
        return ControlOutput(tau, self._joined(law, self._task.derivative(dq, J, f, z)))

    def reset(self, measurement: Any, reference: Any, t: float = 0.0, tau: Any = None) -> StepState:
        """The controller's state at ``t`` [s]: :meth:`initial_state` of ``e(0) =
        r_d - r``, ``de(0) = dr_d - dr`` from the controller model's kinematics at
        the ``measurement`` (a :class:`~impedance.control.step.Measurement` or a
        ``(q, dq, f)``; ``f`` unused). ``reference`` as in :meth:`compute`; ``tau``
        [N m], optional, the torque applied before ``t`` (the rate limit's start;
        ``None``: the first step is not rate limited)."""
        t = as_number(t, "t [s]")
        n = self._model.nq
        measured = as_measurement(measurement, n, self._force_sizes)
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
        environment**, in **world axes**, on the task's axes (eq. 1); with a
        :class:`~impedance.control.force_sensor.ForceSensor` (``force_sensor=``),
        the sensor's reading in its frame (3 forces or a 6-entry wrench).
        Checks as :meth:`compute` does.
        """
        n = self._model.nq
        state = as_step_state(state, self.state_size, n)
        dt = as_number(dt, "dt [s]", low=0.0, strict_low=True)
        if self._task_states:
            self._task.check_period(dt)  # the normal filter's forward Euler: dt <= τ
        measured = as_measurement(measurement, n, self._force_sizes)
        point = as_reference(reference, self.dim, state.t)
        kinematics = self._model.kinematics(measured.q, measured.dq)
        command = self._step(state, *measured, point, dt, kinematics)
        check_finite_output(measured.q, command.tau_requested, command.law.dstate)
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

    def check_period(self, dt: float) -> None:
        """Refuse a control period ``dt`` [s] that the task's states cannot be
        stepped at by forward Euler (:class:`InvalidInputError` naming
        ``orientation.normal_time_constant``: a filter's period must be <= its
        time constant); :meth:`step` checks it, as does a sampled problem."""
        self._task.check_period(dt)

    def _check_conditioning(self, q: np.ndarray, J: np.ndarray) -> None:
        """cond(J) <= :attr:`max_condition` unless damped (:mod:`~impedance.control.checks`)."""
        if not self._damping.enabled:
            check_conditioning(q, J, self._max_condition)

    def warm_up(self) -> None:
        """Evaluate the law once, on one sample and on a run of two, at the
        model's reference posture: a law with compiled (numba) code compiles it
        here, or loads it from numba's cache, instead of in the first step.
        The controllers that have such code call it when constructed (a square
        task's compiled torque map is loaded when the controller is built)."""
        q = np.array(self._model.reference_posture, dtype=float)
        r, dr = self._model.kinematics(q, np.zeros_like(q))[:2]
        m = self.dim
        point = TrajectoryPoint(r.copy(), np.zeros(m), np.zeros(m))
        x = np.array(self.initial_law_state(np.zeros(m), np.zeros(m)), dtype=float)
        self.law(point, r, dr, np.zeros(m), x)
        rows = TrajectoryPoint(*(np.tile(a, (2, 1)) for a in point))
        self.law(
            rows, np.tile(r, (2, 1)), np.tile(dr, (2, 1)), np.zeros((2, m)), np.tile(x, (2, 1))
        )
