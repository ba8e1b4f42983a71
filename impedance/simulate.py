"""Closed-loop simulation: the plant, the environment and the controller.

The simulated state is ``y = [q, q_dot, x_c]``: the plant's joint positions
[rad] and velocities [rad/s] and the controller's own state ``x_c``
(for the adaptive law, :class:`~impedance.controller.AdaptiveState`). The plant is eq. (1) with the
contact force of eq. (5) and the unmeasured disturbance::

    M(q) q_ddot + C q_dot + G = tau + J^T (f + f_tilde),   f = K_e (r_e(t) - r)

evaluated by Pinocchio's ABA on the plant's own :class:`RobotModel` (the
controller may hold a different one). The controller sees ``(q, q_dot)``, the
measured ``f`` and the reference, never ``f_tilde``.

Two modes (``[simulation] mode``):

* ``"continuous"``: the controller is part of the ODE right-hand side, which
  :func:`scipy.integrate.solve_ivp` integrates over the whole horizon;
* ``"sampled"``: the controller runs every ``control_period`` seconds with a
  zero-order hold on ``tau``; its state advances by a forward-Euler step (as
  a digital implementation would), and the plant is integrated between samples.
  Only this mode models an imperfect sensor (:mod:`impedance.sensor`: noise,
  bias, low-pass filter, measurement delay), advanced once per control instant.

The right-hand side never mutates anything the next call reads: adaptive
solvers evaluate it at trial points that they may reject.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from .baselines import ClassicalImpedanceController, ForceTrackingImpedanceController
from .control_law import Kinematics, TaskSpaceController
from .controller import AdaptiveImpedanceController
from .environment import (
    BandLimitedDisturbance,
    Disturbance,
    LinearContact,
    NoDisturbance,
    RotatingDisturbance,
)
from .errors import (
    ImpedanceError,
    InvalidInputError,
    ScenarioError,
    SimulationError,
    SingularConfigurationError,
    WorkspaceError,
)
from .gains import AdaptiveGains
from .mismatch import perturbed_model
from .result import SimulationResult
from .robot import RobotModel, singular_values
from .sensor import Reading, SensorModel
from .trajectory import CosineTrajectory, Trajectory, TrajectoryPoint

__all__ = ["ClosedLoop", "Problem", "SimulationOptions", "check_trajectory", "simulate"]


METHODS = ("auto", "RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
"""``simulation.method`` values: ``"auto"`` or a :func:`scipy.integrate.solve_ivp` method."""
IMPLICIT_METHODS = ("Radau", "BDF", "LSODA")
"""Methods that use the right-hand side's Jacobian (:meth:`ClosedLoop.jacobian`)."""
_FD_STEP = float(np.sqrt(np.finfo(float).eps))
"""Relative forward-difference step of the Jacobian (about 1.5e-8)."""


@dataclass(frozen=True)
class SimulationOptions:
    """How to integrate. Times in seconds."""

    horizon: float = 10.0
    """End time [s] (the run starts at 0)."""
    sample_period: float = 5e-3
    """Spacing of the result's samples [s]. 200 Hz resolves the paper's signals
    (the fastest, the 5 rad/s disturbance, gets 250 samples a period); each
    sample costs one kinematics and one RNEA pass to reconstruct."""
    mode: str = "continuous"
    """``"continuous"`` or ``"sampled"`` (zero-order hold at ``control_period``)."""
    control_period: float = 1e-3
    """Controller period in sampled mode [s]."""
    method: str = "auto"
    """A :func:`scipy.integrate.solve_ivp` method, or ``"auto"``: ``"LSODA"`` in
    continuous mode (it switches to a stiff method when large adaptation gains
    make the loop stiff, and took a third of RK45's evaluations on the
    paper run), ``"RK45"`` in sampled mode (restarted at every hold interval,
    where a one-step method needs a single step). See :meth:`solver`."""
    rtol: float = 5e-8
    """Relative tolerance; with ``atol`` it keeps the paper runs' tip positions
    within 1e-7 m of a 100x tighter solution (tested)."""
    atol: float = 1e-10

    def __post_init__(self) -> None:
        for name in ("horizon", "sample_period", "control_period", "rtol", "atol"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and np.isfinite(value) and value > 0):
                raise InvalidInputError(f"simulation.{name} must be > 0, got {value!r}")
        if self.mode not in ("continuous", "sampled"):
            raise InvalidInputError(
                f"simulation.mode must be 'continuous' or 'sampled', got {self.mode!r}"
            )
        if self.method not in METHODS:
            raise InvalidInputError(
                f"simulation.method must be one of {list(METHODS)}, got {self.method!r}"
            )
        if self.sample_period > self.horizon:
            raise InvalidInputError(
                f"simulation.sample_period {self.sample_period} s exceeds the horizon "
                f"{self.horizon} s"
            )
        if self.mode == "sampled":
            ratio = self.sample_period / self.control_period
            if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
                raise InvalidInputError(
                    f"sampled mode records at control instants: sample_period "
                    f"({self.sample_period} s) must be a whole multiple of control_period "
                    f"({self.control_period} s)"
                )

    def solver(self) -> str:
        """The :func:`~scipy.integrate.solve_ivp` method used (``"auto"`` resolved)."""
        if self.method != "auto":
            return self.method
        return "LSODA" if self.mode == "continuous" else "RK45"

    def sample_times(self) -> np.ndarray:
        """The result's time grid [s]: 0, sample_period, ..., horizon."""
        count = round(self.horizon / self.sample_period)
        return np.linspace(0.0, count * self.sample_period, count + 1)


@dataclass(frozen=True, eq=False)
class Problem:
    """Everything one run needs, as objects. Build from a scenario with
    :meth:`from_scenario`, or directly (e.g. with a user trajectory)."""

    plant: RobotModel
    """The simulated robot."""
    controller: TaskSpaceController
    """The controller, with its own model of the robot."""
    desired: Trajectory
    """r_d(t) [m]."""
    contact: LinearContact
    """Eq. (5), with the constraint's rest point r_e(t)."""
    f_d: np.ndarray
    """Desired contact force [N] (used for the force error; the law of
    Section 4 does not take it as an input)."""
    disturbance: Disturbance | None = None
    """Unmeasured f_tilde(t) [N]; ``None``: :class:`NoDisturbance` of the task's dimension."""
    options: SimulationOptions = field(default_factory=SimulationOptions)
    initial_offset: np.ndarray | None = None
    """r(0) - r_d(0) [m]; the arm starts at rest. Default zero."""
    elbow: int = 1
    """Initial inverse-kinematics solution by the sign of the last joint."""
    scenario: dict[str, Any] = field(default_factory=lambda: {"name": "custom"})
    """A JSON-serialisable description, stored with the result."""
    sensor: SensorModel | None = None
    """What the controller measures in sampled mode (noise, bias, filter, delay);
    ``None``: the plant's ``q``, ``q_dot`` and ``f`` exactly. Continuous mode
    takes only an ideal sensor."""

    def __post_init__(self) -> None:
        m = self.plant.task_dim
        if self.disturbance is None:
            object.__setattr__(self, "disturbance", NoDisturbance(m))
        for name, obj in (
            ("desired", self.desired),
            ("contact", self.contact),
            ("disturbance", self.disturbance),
        ):
            if obj.dim != m:
                raise InvalidInputError(f"{name} has dimension {obj.dim}, the task has {m}")
        if self.controller.model.task_dim != m or self.controller.model.nq != self.plant.nq:
            raise InvalidInputError("the controller's robot model does not match the plant's")
        object.__setattr__(self, "f_d", self.plant.check_r(self.f_d, "f_d [N]"))
        offset = np.zeros(m) if self.initial_offset is None else self.initial_offset
        object.__setattr__(self, "initial_offset", self.plant.check_r(offset, "initial offset"))
        if self.elbow not in (1, -1):
            raise InvalidInputError(f"elbow must be +1 or -1, got {self.elbow!r}")
        if self.sensor is not None:
            if not isinstance(self.sensor, SensorModel) or self.sensor.dim != m:
                raise InvalidInputError(f"sensor must be a SensorModel of dimension {m}")
            self.sensor.require_sampled(self.options.mode)

    @classmethod
    def from_scenario(cls, scenario) -> Problem:
        """Build the objects a :class:`~impedance.scenario.Scenario` describes."""
        d = scenario.data
        robot = d["robot"]
        urdf = scenario.urdf_path()

        def load() -> RobotModel:
            return RobotModel.from_urdf(urdf, robot["frame"], robot["task_axes"], robot["gravity"])

        nominal = load()
        mismatch = d["mismatch"]
        plant = perturbed_model(nominal, payload=mismatch["payload"])
        belief = perturbed_model(
            nominal, mass_scale=mismatch["mass_scale"], inertia_scale=mismatch["inertia_scale"]
        )
        return cls(
            plant=plant,
            controller=_controller(d, belief),
            desired=_trajectory(d["desired"]),
            contact=LinearContact(
                d["environment"]["stiffness"], _trajectory(d["environment"]["rest"])
            ),
            f_d=np.array(d["force"]["desired"]),
            disturbance=_disturbance(d["disturbance"], plant.task_dim),
            options=SimulationOptions(**d["simulation"]),
            initial_offset=np.array(d["initial"]["offset"]),
            elbow=d["initial"]["elbow"],
            scenario=d,
            sensor=SensorModel(dim=plant.task_dim, **d["sensor"]),
        )

    def initial_state(self) -> np.ndarray:
        """``y(0) = [q0, 0, x_c(0)]`` with ``r(0) = r_d(0) + offset``, the arm at rest."""
        ref = self.desired.evaluate(0.0)
        q0 = self.plant.inverse_kinematics(ref.p + self.initial_offset, self.elbow)
        self.plant.check_invertible(q0)
        dq0 = np.zeros(self.plant.nq)
        r0 = self.plant.forward_kinematics(q0)
        xc0 = self.controller.initial_state(ref.p - r0, ref.v)
        return np.concatenate([q0, dq0, xc0])


def _controller(d: dict[str, Any], model: RobotModel) -> TaskSpaceController:
    spec = d["controller"]
    kind = spec["kind"]
    if kind == "adaptive":
        return AdaptiveImpedanceController(
            model, AdaptiveGains.create(model.task_dim, **d["gains"])
        )
    impedance = spec["impedance"]
    f_d = d["force"]["desired"]
    if kind == "classical":
        return ClassicalImpedanceController(model, **impedance, f_d=f_d)
    tracking = spec["force_tracking"]
    return ForceTrackingImpedanceController(
        model, **impedance, f_d=f_d, K_I=tracking["K_I"], normal=tracking["normal"]
    )


def _trajectory(spec: dict[str, Any]) -> Trajectory:
    return CosineTrajectory(
        offset=spec["offset"], amplitude=spec["amplitude"], omega=spec["omega"], phase=spec["phase"]
    )


def _disturbance(spec: dict[str, Any], dim: int) -> Disturbance:
    kind = spec["kind"]
    if kind == "none":
        return NoDisturbance(dim)
    if kind == "rotating":
        if dim != 2:
            raise ScenarioError(f"disturbance.kind 'rotating' needs a planar task, got m={dim}")
        return RotatingDisturbance(spec["amplitude"], spec["omega"])
    return BandLimitedDisturbance(
        bound=spec["bound"],
        cutoff=spec["cutoff"],
        seed=spec["seed"],
        dim=dim,
        components=spec["components"],
    )


def check_trajectory(
    model: RobotModel,
    trajectory: Trajectory,
    times: np.ndarray,
    elbow: int = 1,
    *,
    resolution: float = 1e-3,
) -> np.ndarray:
    """Joint path along ``trajectory`` at ``times`` by inverse kinematics with
    continuation.

    Raises :class:`WorkspaceError` at the first time the point cannot be
    reached with the given elbow, and :class:`SingularConfigurationError` at
    the first time ``J`` is too ill-conditioned to invert. Between the last
    good sample and the first bad one the time is found by bisection to
    ``resolution`` [s]; the message names it.
    """
    times = np.asarray(times, dtype=float)
    path = np.empty((len(times), model.nq))
    q = None
    for k, t in enumerate(times):
        guess = q
        if k > 1:  # linear extrapolation (angles wrapped): Newton then needs fewer steps
            guess = q + (np.mod(q - path[k - 2] + np.pi, 2.0 * np.pi) - np.pi)
        q_next, problem = _path_point(model, trajectory, float(t), elbow, guess)
        if problem is not None:
            if k > 0:  # bisect (t_good, t_bad] with continuation from the good side
                good, bad = float(times[k - 1]), float(t)
                while bad - good > resolution:
                    middle = 0.5 * (good + bad)
                    q_mid, problem_mid = _path_point(model, trajectory, middle, elbow, q)
                    if problem_mid is None:
                        good, q = middle, q_mid
                    else:
                        bad, problem = middle, problem_mid
                t = bad
            kind, what, detail = problem
            p = trajectory.evaluate(float(t)).p
            raise kind(f"the trajectory {what} at t = {t:.6g} s, r = {p.tolist()} [m]: {detail}")
        q = path[k] = q_next
    return path


def _path_point(model: RobotModel, trajectory: Trajectory, t: float, elbow: int, q_guess):
    """``(q, None)`` at time ``t``, or ``(None, (error class, what, detail))``."""
    p = trajectory.evaluate(t).p
    q = None
    if q_guess is not None:
        with contextlib.suppress(WorkspaceError):
            q = model.inverse_kinematics(p, elbow, q_guess=q_guess)
    if q is None:
        try:
            q = model.inverse_kinematics(p, elbow)
        except WorkspaceError as exc:
            return None, (WorkspaceError, "leaves the workspace", exc)
    try:
        model.check_invertible(q)
    except SingularConfigurationError as exc:
        return None, (SingularConfigurationError, "crosses a singularity", exc)
    return q, None


class ClosedLoop:
    """The plant + environment + controller right-hand sides of one problem:
    :meth:`rhs` and :meth:`jacobian` of ``y = [q, q_dot, x_c]`` in continuous
    mode (usable with any integrator), :meth:`plant_rhs` under a held torque.

    ``errors`` collects, for the failure message only, the package errors met
    at trial points (a trajectory returning NaN, an exactly singular J): the
    right-hand side then returns NaN, and the solver stops with a failure if
    it cannot step around them. Nothing the dynamics reads is ever mutated.
    """

    def __init__(self, problem: Problem) -> None:
        self.p = problem
        self.n = problem.plant.nq
        self.errors: list[str] = []
        self.shared_kinematics = problem.plant.same_robot(problem.controller.model)
        """Plant and controller models are identical: one kinematics pass serves both."""
        # The right-hand side's callees, bound once (it runs thousands of times a run).
        self._kinematics = problem.controller.model.kinematics
        self._contact_force = problem.contact.force
        self._reference = problem.desired.evaluate
        self._compute = problem.controller.compute

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = self.n
        return y[..., :n], y[..., n : 2 * n], y[..., 2 * n :]

    def plant_acceleration(
        self, t: float, q: np.ndarray, dq: np.ndarray, tau: np.ndarray, J, f
    ) -> np.ndarray:
        """Eq. (1) with ``f + f_tilde`` on the tip (ABA)."""
        return self.p.plant.aba(q, dq, tau + J.T @ (f + self.p.disturbance.force(t)))

    def contact(self, t: float, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Plant tip Jacobian and contact force f = K_e (r_e(t) - r) (eq. 5)."""
        r, J = self.p.plant.position_and_jacobian(q)
        return J, self.p.contact.force(t, r)

    def _tip(self, t: float, q: np.ndarray, dq: np.ndarray):
        """``(controller kinematics or None, plant J, contact f)`` at ``(t, q, dq)``:
        the controller's kinematics when they are the plant's (else it computes its own)."""
        if self.shared_kinematics:
            kinematics = self._kinematics(q, dq)
            return kinematics, kinematics[2], self._contact_force(t, kinematics[0])
        return None, *self.contact(t, q)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """Continuous mode: d/dt [q, q_dot, x_c]."""
        n = self.n
        q, dq, xc = y[:n], y[n : 2 * n], y[2 * n :]
        kinematics, J, f = self._tip(t, q, dq)
        try:
            out = self._compute(t, q, dq, f, self._reference(t), xc, kinematics)
        except ImpedanceError as exc:
            if not self.errors:
                self.errors.append(f"at t = {t:.6g} s: {exc}")
            return np.full_like(y, np.nan)
        ddq = self.plant_acceleration(t, q, dq, out.tau, J, f)
        return np.concatenate((dq, ddq, out.state_dot))

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """``d rhs / d y`` by forward differences, for the implicit solvers
        (LSODA's stiff mode, BDF, Radau), which would otherwise difference the
        right-hand side column by column themselves.

        Each plant column (``q``, ``q_dot``) costs one right-hand side. The
        controller-state columns share everything that does not depend on
        ``x_c`` (kinematics, contact force, reference) and evaluate the
        controller for all of them in one batched call; the laws here are
        affine in ``x_c``, so those columns are exact up to rounding.
        """
        n, p = self.n, self.p
        f0 = self.rhs(t, y)
        size = len(y)
        jac = np.empty((size, size))
        for j in range(2 * n):
            h = _FD_STEP * max(1.0, abs(y[j]))
            shifted = y.copy()
            shifted[j] += h
            jac[:, j] = (self.rhs(t, shifted) - f0) / h
        q, dq, xc = self.split(y)
        k = len(xc)
        if k == 0:
            return jac
        steps = _FD_STEP * np.maximum(1.0, np.abs(xc))
        kinematics, J, f = self._tip(t, q, dq)
        if kinematics is None:
            kinematics = p.controller.model.kinematics(q, dq)

        def rows(a: np.ndarray) -> np.ndarray:
            return np.broadcast_to(a, (k, *np.shape(a)))

        try:  # errors at trial points: as in rhs (recorded there), NaN for the solver
            tau, law = p.controller.compute_batch(
                rows(q),
                rows(dq),
                rows(f),
                TrajectoryPoint(*(rows(a) for a in self._reference(t))),
                xc + np.diag(steps),
                Kinematics(*(rows(a) for a in kinematics)),
            )
        except ImpedanceError:
            return np.full((size, size), np.nan)
        ddq = np.array([self.plant_acceleration(t, q, dq, tau_i, J, f) for tau_i in tau])
        jac[:n, 2 * n :] = 0.0  # d q / dt = q_dot
        jac[n : 2 * n, 2 * n :] = (ddq - f0[n : 2 * n]).T / steps
        jac[2 * n :, 2 * n :] = (law.state_dot - f0[2 * n :]).T / steps
        return jac

    def plant_rhs(self, tau: np.ndarray) -> Callable[[float, np.ndarray], np.ndarray]:
        """Sampled mode: d/dt [q, q_dot] under a held torque."""

        def rhs(t: float, y: np.ndarray) -> np.ndarray:
            q, dq = y[: self.n], y[self.n :]
            J, f = self.contact(t, q)
            return np.concatenate((dq, self.plant_acceleration(t, q, dq, tau, J, f)))

        return rhs

    def singularity_event(self, t: float, y: np.ndarray) -> float:
        """Crosses zero when cond(J) exceeds the plant's ``max_condition``."""
        sigma = singular_values(self.p.plant.position_and_jacobian(y[: self.n])[1])
        return float(sigma[-1] / sigma[0] - 1.0 / self.p.plant.max_condition)


def simulate(problem, *, check_path: bool = True) -> SimulationResult:
    """Run one closed-loop simulation.

    ``problem`` is a :class:`Problem`, a :class:`~impedance.scenario.Scenario`,
    a bundled scenario name, a TOML path or a scenario dict. With
    ``check_path`` the desired trajectory is first checked for reachability
    and singularities (:func:`check_trajectory`, every 50 ms, the first bad
    time refined to 1 ms).

    Raises :class:`SimulationError` when the solver fails, the state becomes
    non-finite or the arm reaches a singularity mid-run; its ``result`` is
    the run up to the last good sample, marked incomplete.
    """
    from .scenario import Scenario, load_scenario

    start = time.perf_counter()
    if isinstance(problem, str | Path | dict):
        problem = load_scenario(problem)
    if isinstance(problem, Scenario):
        problem = problem.build()
    if not isinstance(problem, Problem):
        raise InvalidInputError(f"simulate: expected a Problem or scenario, got {problem!r}")
    opts = problem.options
    if check_path:
        check_times = np.arange(0.0, opts.horizon + 1e-12, max(0.05, opts.sample_period))
        check_trajectory(problem.plant, problem.desired, check_times, problem.elbow)
    loop = ClosedLoop(problem)
    y0 = problem.initial_state()
    if opts.mode == "continuous":
        t, Y, stats, failure = _run_continuous(loop, y0)
        measured = None
    else:
        t, Y, measured, stats, failure = _run_sampled(loop, y0)
    if failure is None and not np.all(np.isfinite(Y)):
        failure = "the state became non-finite"
    if failure is not None:
        good = np.all(np.isfinite(Y), axis=1)
        last = int(np.argmin(good)) if not good.all() else len(t)
        t, Y = t[:last], Y[:last]
        if measured is not None:
            measured = Reading(*(a[:last] for a in measured))
    result = _assemble(loop, t, Y, stats, failure, start, measured)
    if failure is not None:
        t_fail = float(t[-1]) if len(t) else 0.0
        raise SimulationError(
            f"simulation of {problem.scenario.get('name', 'custom')!r} stopped after "
            f"t = {t_fail:.6g} s: {failure}",
            t_fail=t_fail,
            result=result,
        )
    return result


def _run_continuous(loop: ClosedLoop, y0: np.ndarray):
    opts = loop.p.options
    grid = opts.sample_times()

    def event(t: float, y: np.ndarray) -> float:
        return loop.singularity_event(t, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = -1  # type: ignore[attr-defined]
    method = opts.solver()
    implicit = {"jac": loop.jacobian} if method in IMPLICIT_METHODS else {}
    sol = solve_ivp(
        loop.rhs,
        (0.0, grid[-1]),
        y0,
        method=method,
        t_eval=grid,
        rtol=opts.rtol,
        atol=opts.atol,
        events=event,
        **implicit,
    )
    stats = {
        "mode": "continuous",
        "method": method,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "nfev": int(sol.nfev),
        "njev": int(sol.njev),
        "nlu": int(sol.nlu),
        "status": int(sol.status),
        "solver_message": str(sol.message),
    }
    failure = None
    if sol.status == 1:
        t_event = float(sol.t_events[0][0])
        failure = (
            f"the arm reached a singularity at t = {t_event:.6g} s (cond(J) > "
            f"{loop.p.plant.max_condition:.3g})"
        )
    elif sol.status != 0:
        cause = f" ({loop.errors[0]})" if loop.errors else ""
        failure = f"the solver failed: {sol.message}{cause}"
    Y = sol.y.T
    if len(Y):  # the known initial state, not its interpolant (LSODA's differs by rounding)
        Y[0] = y0
    return sol.t, Y, stats, failure


def _run_sampled(loop: ClosedLoop, y0: np.ndarray):
    """The sampled-data loop. At each control instant ``t_k = k T`` the sensor
    (its state, :class:`~impedance.sensor.SensorState`, advanced here) reads the
    plant, the controller computes ``tau``, held over ``[t_k, t_k + T]`` while
    the plant is integrated, and its state takes a forward-Euler step. Returns
    the states and the controller's readings at the record instants."""
    p = loop.p
    opts = p.options
    method = opts.solver()
    T = opts.control_period
    steps = round(opts.horizon / T)
    stride = round(opts.sample_period / T)
    n = loop.n
    x = y0.copy()
    records: list[np.ndarray] = []
    readings: list[Reading] = []
    nfev = 0
    failure = None
    sensor = p.sensor
    if sensor is not None:
        noise = sensor.noise(steps + 1)
        q0, dq0, _ = loop.split(y0)
        sensed = sensor.initial_state(q0, dq0, loop.contact(0.0, q0)[1])
    for k in range(steps + 1):
        t_k = k * T
        q, dq, xc = loop.split(x)
        _, f = loop.contact(t_k, q)
        if sensor is None:
            reading = Reading(q, dq, f)
        else:
            reading, sensed = sensor.step(sensed, T, q, dq, f, noise[k])
        try:
            out = p.controller.compute(t_k, *reading, p.desired.evaluate(t_k), xc)
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s: {exc}"
            break
        if not (np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.state_dot))):
            failure = f"the controller's output became non-finite at t = {t_k:.6g} s"
            break  # integrating a NaN torque would not return
        if k % stride == 0:
            records.append(x.copy())
            readings.append(reading)
        if k == steps:
            break
        sol = solve_ivp(
            loop.plant_rhs(out.tau),
            (t_k, t_k + T),
            x[: 2 * n],
            method=method,
            rtol=opts.rtol,
            atol=opts.atol,
            first_step=(t_k + T) - t_k,  # the hold: no initial-step search (still error-controlled)
        )
        nfev += sol.nfev
        if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])):
            failure = f"the solver failed at t = {t_k:.6g} s: {sol.message}"
            break
        x = np.concatenate((sol.y[:, -1], xc + T * out.state_dot))
    t = np.arange(len(records)) * opts.sample_period
    stats = {
        "mode": "sampled",
        "method": method,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "control_period": T,
        "nfev": int(nfev),
        "status": 0 if failure is None else -1,
        "solver_message": failure or "ok",
    }
    Y = np.array(records).reshape(-1, len(y0))
    m = p.plant.task_dim
    measured = Reading(
        *(
            np.array([getattr(reading, name) for reading in readings]).reshape(-1, size)
            for name, size in (("q", n), ("dq", n), ("f", m))
        )
    )
    return t, Y, measured, stats, failure


def _assemble(
    loop: ClosedLoop,
    t: np.ndarray,
    Y: np.ndarray,
    stats: dict,
    failure: str | None,
    start: float,
    measured: Reading | None = None,
) -> SimulationResult:
    """Every output of the result from the sampled states, the controller's
    quantities recomputed by the controller itself from what it measured
    (``measured``, the sensor's readings in sampled mode; the true state and
    force otherwise). ``stats["wall_time_s"]`` is the time since ``start``
    (checks, integration and outputs)."""
    p = loop.p
    q, dq, xc = loop.split(Y)
    N, m = len(t), p.plant.task_dim
    plant_kinematics = Kinematics(*p.plant.kinematics_batch(q, dq))
    r, dr = plant_kinematics.r, plant_kinematics.r_dot
    # The controller's too when it measures the true state of the same robot: computed once.
    shared = measured is None and p.plant.same_robot(p.controller.model)
    kinematics = plant_kinematics if shared else None
    f = p.contact.force(t, r)
    ref = p.desired.evaluate(t)
    if measured is None:
        measured = Reading(q, dq, f)
    tau, law = p.controller.compute_batch(*measured, ref, xc, kinematics)
    stats["wall_time_s"] = time.perf_counter() - start
    return SimulationResult(
        t=t,
        q=q,
        dq=dq,
        tau=tau,
        r=r,
        dr=dr,
        r_d=ref.p,
        dr_d=ref.v,
        r_e=p.contact.rest.evaluate(t).p,
        f=f,
        f_d=np.broadcast_to(p.f_d, (N, m)).copy(),
        f_dist=p.disturbance.force(t),
        e=ref.p - r,
        de=ref.v - dr,
        e_m=law.e_m,
        de_m=law.de_m,
        varpi=law.varpi,
        A_hat=law.A_hat,
        B_hat=law.B_hat,
        c_hat=law.c_hat,
        u0=law.u0,
        scenario=p.scenario,
        stats=stats,
        complete=failure is None,
        message=failure or "",
    )
