"""Sampled mode: the controller runs every ``control_period`` seconds through
its discrete-time API (:meth:`TaskSpaceController.step
<impedance.control.controller.TaskSpaceController.step>`: the torque, held
over the period, and a forward-Euler step of its state, with the optional
torque limits), and the plant is integrated over each hold.

This is the loop a user writes around a real robot, with the package's
plant in the robot's place (:class:`~impedance.sim.hold.PinocchioPlant`, a
fixed-step RK4 by default, or MuJoCo's: ``[plant] engine = "mujoco"``). Only
this mode models an imperfect sensor (:mod:`impedance.environment.sensor`:
noise, bias, low-pass filter, measurement delay), advanced once per control
instant. With a unilateral contact a hold whose contact state may change is
integrated piecewise between contact events (:mod:`impedance.sim.hold`), so a
contact shorter than one control period is located like any other.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from .._validate import all_finite
from ..control.step import StepState
from ..environment.sensor import Reading
from ..errors import ImpedanceError
from .closed_loop import ClosedLoop
from .hold import Hold, PinocchioPlant, hold_failure
from .integration import ContactTrace, Integration, TorqueRecord

__all__ = ["SampledPlant", "run_sampled"]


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
        start: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Hold:
        """``[q, dq]`` after ``T`` [s] under the held ``tau`` [N m]."""
        ...

    def describe(self) -> dict[str, Any]: ...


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
    n = loop.n
    controller = p.controller
    limits, force_sensor = controller.limits, controller.force_sensor
    contact, desired = p.contact, p.desired
    # The plant's kinematics serve the controller too (same robot, measuring its true state).
    share = loop.shared_kinematics and plant.engine == "pinocchio"
    y = y0[: 2 * n].copy()
    state = StepState(y0[2 * n :].copy(), 0.0, None)
    records: list[np.ndarray] = []
    readings: list[Reading] = []
    torques: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    forces: list[np.ndarray] = []
    own_force = plant.engine != "pinocchio"
    """The plant computes its contact force (MuJoCo's): record it with the states."""
    nfev = located = refined = stiff = 0
    failure = None
    sensor = p.sensor if p.sensor is not None and not p.sensor.ideal else None
    if sensor is not None:
        noise = sensor.noise(steps + 1)
        sensed = sensor.initial_state(y0[:n], y0[n : 2 * n], plant.measure(0.0, y))
    touching = bool(loop.unilateral and loop.gap(0.0, y0) < 0.0)
    touching0, states, switches = touching, [], []
    end: tuple[Any, np.ndarray] | None = None
    """What the last hold computed at the state it reached (its kinematics and force)."""
    for k in range(steps + 1):
        t_k = k * T
        q, dq = y[:n], y[n:]
        kinematics = None
        if share:
            kinematics = end[0] if end is not None else loop._kinematics(q, dq)
        try:
            if end is not None and not loop.unilateral:
                f = end[1]  # a bilateral contact: the hold's force is the physical one
            elif kinematics is not None:
                f = contact.force(t_k, kinematics[0], kinematics[1])
            else:
                f = plant.measure(t_k, y)
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s the contact model failed: {exc}"
            break
        if not all_finite(f):
            failure = f"at t = {t_k:.6g} s {loop.force_problem(t_k, f)}"
            break
        if sensor is None:
            reading = Reading(q, dq, f)
        else:
            reading, sensed = sensor.step(sensed, T, q, dq, f, noise[k])
        own = kinematics if reading.q is q and reading.dq is dq else None
        measured_f = reading.f
        if force_sensor is not None:  # what a wrist sensor would read (the step converts it back)
            measured_f = force_sensor.from_world(
                p.plant.task.to_world(reading.f), _rotation(p, q, kinematics)
            )
        try:
            command = controller._step(
                state, reading.q, reading.dq, measured_f, desired.evaluate(t_k), T, own
            )
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s: {exc}"
            break
        if not (all_finite(command.tau) and all_finite(command.law.dstate)):
            failure = f"the controller's output became non-finite at t = {t_k:.6g} s"
            break  # integrating a NaN torque would not return
        if k % stride == 0:
            records.append(np.concatenate((y, state.x)))
            readings.append(reading)
            states.append(touching)
            if own_force:
                forces.append(f)
            if limits is not None:
                torques.append((command.tau, command.tau_requested, command.limited))
        if k == steps:
            break
        start = None if kinematics is None or loop.unilateral else (kinematics[2], f)
        hold = plant.advance(t_k, y, command.tau, T, touching, start)
        nfev += hold.nfev
        located += hold.located
        stiff += hold.stiff
        refined += hold.refined
        switches.extend(hold.switches)
        touching = hold.touching
        if hold.failure is not None:
            failure = hold_failure(loop, t_k, hold.failure or "non-finite state")
            break
        y, end = hold.y, hold.end
        state = command.state
    t = np.arange(len(records)) * opts.sample_period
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
    if loop.unilateral:
        stats["contact_events"] = len(switches)
        stats["located_holds"] = int(located)
        events = np.array([(ts, float(s)) for ts, s in switches]).reshape(-1, 2)
        trace = ContactTrace(np.array(states, dtype=bool), events, touching0)
    Y = np.array(records).reshape(-1, len(y0))
    m = p.plant.task_dim
    measured = Reading(
        *(
            np.array([getattr(reading, name) for reading in readings]).reshape(-1, size)
            for name, size in (("q", n), ("dq", n), ("f", m))
        )
    )
    torque = None
    if limits is not None:
        torque = (
            TorqueRecord(
                *(np.array(column).reshape(-1, n) for column in zip(*torques, strict=True))
            )
            if torques
            else TorqueRecord(np.zeros((0, n)), np.zeros((0, n)), np.zeros((0, n), bool))
        )
    force = np.array(forces).reshape(-1, m) if own_force else None
    return Integration(t, Y, measured, stats, failure, trace, torque, force)


def _rotation(p: Any, q: np.ndarray, kinematics: Any) -> np.ndarray:
    """The plant's task frame rotation at ``q``."""
    return kinematics[4] if kinematics is not None else p.plant.frame_rotation(q)
