"""Sampled mode: the controller runs every ``control_period`` seconds through
its discrete-time API (:meth:`TaskSpaceController.step
<impedance.control.controller.TaskSpaceController.step>`: the torque, held
over the period, and a forward-Euler step of its state, with the optional
torque limits), and the plant is integrated over each hold under that torque
saturated at the actuators' effort limits (:mod:`impedance.sim.actuators`: every
instant's saturation counted, or with ``on_saturation = "error"`` the run stopped).

This is the loop a user writes around a real robot, with the package's
plant in the robot's place (:class:`~impedance.sim.hold.PinocchioPlant`, a
fixed-step RK4 by default, or MuJoCo's: ``[plant] engine = "mujoco"``). Only
this mode models an imperfect sensor (:mod:`impedance.environment.sensor`:
noise, bias, low-pass filter, measurement delay), advanced once per control
instant. With a unilateral contact a hold whose contact state may change is
integrated piecewise between contact events (:mod:`impedance.sim.hold`), so a
contact shorter than one control period is located like any other.

One record passes from plant to controller at each instant: the plant's
:class:`~impedance.sim.closed_loop.PlantSample` (its Jacobian, contact force
and, plant and controller being one robot, the controller's kinematics),
from the hold that reached the instant (Heun's last stage) or computed there
once, and handed on to the next hold's first stage. The outputs are written
into arrays allocated before the loop; the reference is evaluated at every
control instant at once where that gives its per-instant values
(:func:`reference_block`). The loop checks one thing per hold for
finiteness, the state the hold reached (through which a non-finite force or
torque shows); only when that fails does it look for which.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from .._validate import all_finite
from ..control.step import StepState
from ..environment.sensor import Reading
from ..errors import ImpedanceError, SingularConfigurationError
from ..model.trajectory import Trajectory, TrajectoryPoint
from .actuators import exceeds, saturate, saturation_failure
from .closed_loop import ClosedLoop, PlantSample
from .hold import PinocchioPlant, hold_failure
from .hold_result import Hold
from .integration import ContactTrace, Integration, SaturationCount, TorqueRecord

__all__ = ["SampledPlant", "reference_block", "run_sampled"]

BLOCK_CHECK_STRIDE = 64
""":func:`reference_block` compares the block with the trajectory's own
per-instant evaluation at every this many instants (and the last)."""


class SampledPlant(Protocol):
    """A plant the sampled driver can advance: the package's (Pinocchio) or MuJoCo's."""

    engine: str

    def measure(self, t: float, y: np.ndarray) -> np.ndarray:
        """The contact force [N] on the tip at ``(t, y = [q, dq])``."""
        ...

    def advance(
        self,
        t: float,
        y: np.ndarray,
        tau: np.ndarray,
        T: float,
        touching: bool,
        start: Any = None,
    ) -> Hold:
        """``[q, dq]`` after ``T`` [s] under the held ``tau`` [N m]; ``start``: the
        plant's :class:`PlantSample` at ``(t, y)`` when the driver has it (a plant
        may ignore it)."""
        ...

    def describe(self) -> dict[str, Any]: ...


def reference_block(desired: Trajectory, times: np.ndarray) -> TrajectoryPoint | None:
    """``desired`` at every time of ``times`` (N,) at once, as rows (N, m), when
    that is what the per-instant evaluation ``desired.evaluate(t)`` gives: the
    block is compared with it bit for bit at every :data:`BLOCK_CHECK_STRIDE`-th
    time and the last (NaN equal to NaN). ``None`` when the trajectory refuses an
    array of times, or its rows differ (another arithmetic: a vectorised cosine
    that is not the C library's), so that the loop evaluates it per instant."""
    try:
        block = desired.evaluate(times)
        rows = TrajectoryPoint(*(np.asarray(a, dtype=float) for a in block))
    except Exception:  # any refusal means: evaluate per instant
        return None
    shape = (len(times), desired.dim)
    if any(a.shape != shape for a in rows):
        return None
    checked = [*range(0, len(times), BLOCK_CHECK_STRIDE), len(times) - 1]
    for k in checked:
        try:
            point = desired.evaluate(float(times[k]))
        except Exception:
            return None
        for row, value in zip(rows, point, strict=True):
            if not np.array_equal(row[k], np.asarray(value, dtype=float), equal_nan=True):
                return None
    return rows


def run_sampled(loop: ClosedLoop, y0: np.ndarray, plant: SampledPlant | None = None) -> Integration:
    """The sampled-data loop. At each control instant ``t_k = k T`` the sensor
    (its state, :class:`~impedance.environment.sensor.SensorState`, advanced here) reads the
    plant, the controller's ``_step`` (the unchecked core of ``step``) gives the
    torque and its next state, and ``plant`` (default: the package's own,
    :class:`PinocchioPlant`) integrates the hold. Returns the states and the
    controller's readings at the record instants."""
    p = loop.p
    plant = PinocchioPlant(loop) if plant is None else plant
    opts = p.options
    T = opts.control_period
    steps = round(opts.horizon / T)
    stride = round(opts.sample_period / T)
    n, m = loop.n, p.plant.task_dim
    controller = p.controller
    step = controller._step
    limits, force_sensor = controller.limits, controller.force_sensor
    contact, desired = p.contact, p.desired
    unilateral = loop.unilateral
    pinocchio = plant.engine == "pinocchio"
    own_force = not pinocchio
    """The plant computes its contact force (MuJoCo's): record it with the states."""
    block = reference_block(desired, np.arange(steps + 1) * T)
    points = None if block is None else list(map(TrajectoryPoint, *block))
    """The reference at every control instant (rows of the block, as points)."""
    y = y0[: 2 * n].copy()
    state = StepState(y0[2 * n :].copy(), 0.0, None)
    records = steps // stride + 1
    Y = np.empty((records, len(y0)))
    measured = Reading(np.empty((records, n)), np.empty((records, n)), np.empty((records, m)))
    touched = np.empty(records, dtype=bool)
    forces = np.empty((records, m)) if own_force else None
    torque = None
    if limits is not None:
        torque = TorqueRecord(
            np.empty((records, n)), np.empty((records, n)), np.empty((records, n), bool)
        )
    recorded = 0
    nfev = located = refined = stiff = 0
    failure = None
    sensor = p.sensor if p.sensor is not None and not p.sensor.ideal else None
    if sensor is not None:
        noise = sensor.noise(steps + 1)
        sensed = sensor.initial_state(y0[:n], y0[n : 2 * n], plant.measure(0.0, y))
    touching = bool(unilateral and loop.gap(0.0, y0) < 0.0)
    touching0 = touching
    switches: list[tuple[float, bool]] = []
    sample: PlantSample | None = None
    """The plant's record at this instant's state: the hold's end (or ``None``)."""
    effort = loop.effort
    stop = p.actuators.on_saturation == "error"
    saturated = np.zeros(n, dtype=np.int64)
    first = np.full(n, np.nan)
    instants = 0
    """Control instants whose command went to the actuators (the saturation's count)."""
    for k in range(steps + 1):
        t_k = k * T
        q, dq = y[:n], y[n:]
        try:
            if pinocchio and (sample is None or unilateral):
                if sample is not None and sample.kinematics is not None:  # the physical force
                    kinematics = sample.kinematics
                    f = contact.force(t_k, kinematics[0], kinematics[1])
                    sample = PlantSample(t_k, sample.J, f, kinematics)
                else:
                    sample = loop.sample(t_k, y)
            f = plant.measure(t_k, y) if sample is None else sample.f
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s the contact model failed: {exc}"
            break
        if sensor is None:
            q_read, dq_read, f_read = q, dq, f
        else:
            (q_read, dq_read, f_read), sensed = sensor.step(sensed, T, q, dq, f, noise[k])
        held = sample.kinematics if sample is not None else None
        own = held if q_read is q and dq_read is dq else None
        f_step = f_read
        if force_sensor is not None:  # what a wrist sensor would read (the step converts it back)
            f_step = force_sensor.from_world(p.plant.task.to_world(f_read), _rotation(p, q, held))
        reference = desired.evaluate(t_k) if points is None else points[k]
        try:
            command = step(state, q_read, dq_read, f_step, reference, T, own)
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s: {exc}"
            if isinstance(exc, SingularConfigurationError):  # the undamped law's cond(J) check
                loop.singular_at = t_k
            break
        if k % stride == 0:
            i = recorded
            Y[i, : 2 * n] = y
            Y[i, 2 * n :] = state.x
            measured.q[i], measured.dq[i], measured.f[i] = q_read, dq_read, f_read
            touched[i] = touching
            if forces is not None:
                forces[i] = f
            if torque is not None:
                torque.tau[i], torque.requested[i] = command.tau, command.tau_requested
                torque.limited[i] = command.limited
            recorded += 1
        if k == steps:
            failure = _not_finite(loop, t_k, f, command)  # the last output is not applied
            if failure is not None and k % stride == 0:
                recorded -= 1
            break
        tau = command.tau
        if effort is not None and exceeds(tau, effort):  # the actuators saturate
            tau = saturate(tau, effort)
            over = tau != command.tau
            saturated += over
            first[over & np.isnan(first)] = t_k
            if stop:
                failure = saturation_failure(p.plant.joint_names, t_k, command.tau, effort)
                instants += 1
                break  # the instant that asked for too much is the last (when recorded)
        instants += 1
        hold = plant.advance(t_k, y, tau, T, touching, None if unilateral else sample)
        nfev += hold.nfev
        located += hold.located
        stiff += hold.stiff
        refined += hold.refined
        switches.extend(hold.switches)
        touching = hold.touching
        if hold.failure is not None:  # the first of what the loop did not check, else the hold's
            failure = _not_finite(loop, t_k, f, command, state, T)
            if failure is not None and k % stride == 0:
                recorded -= 1  # the instant whose force or output failed is not recorded
            if failure is None:
                failure = hold_failure(loop, t_k, hold.failure)
            break
        y, sample = hold.y, hold.sample
        state = command.state
    t = np.arange(recorded) * opts.sample_period
    stats: dict[str, Any] = {
        "mode": "sampled",
        "engine": plant.engine,
        **plant.describe(),
        "control_period": T,
        "nfev": int(nfev),
        "refined_holds": int(refined),
        "stiff_holds": int(stiff),
        "status": 0 if failure is None else -1,
        "solver_message": failure or "ok",
    }
    trace = None
    if unilateral:
        stats["contact_events"] = len(switches)
        stats["located_holds"] = int(located)
        events = np.array([(ts, float(s)) for ts, s in switches]).reshape(-1, 2)
        trace = ContactTrace(touched[:recorded].copy(), events, touching0)
    return Integration(
        t,
        Y[:recorded],
        Reading(*(a[:recorded] for a in measured)),
        stats,
        failure,
        trace,
        None if torque is None else torque.until(recorded),
        None if forces is None else forces[:recorded],
        None if effort is None else SaturationCount(instants, saturated, first),
    )


def _not_finite(
    loop: ClosedLoop,
    t_k: float,
    f: np.ndarray,
    command: Any,
    state: StepState | None = None,
    T: float = 0.0,
) -> str | None:
    """Why the control instant ``t_k`` [s] failed, when it did: the contact force
    ``f`` there, the controller's ``state`` it started from (the previous
    instant's output) or its ``command`` not finite; else ``None``. The loop
    looks only when a hold failed (a non-finite force or torque makes the
    state it reaches non-finite)."""
    if not all_finite(f):
        return f"at t = {t_k:.6g} s {loop.force_problem(t_k, f)}"
    if state is not None and not all_finite(state.x):
        return f"the controller's output became non-finite at t = {t_k - T:.6g} s"
    if not (all_finite(command.tau) and all_finite(command.law.dstate)):
        return f"the controller's output became non-finite at t = {t_k:.6g} s"
    return None


def _rotation(p: Any, q: np.ndarray, kinematics: Any) -> np.ndarray:
    """The plant's task frame rotation at ``q``."""
    return kinematics[4] if kinematics is not None else p.plant.frame_rotation(q)
